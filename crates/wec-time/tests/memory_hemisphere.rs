//! Memory functions (3.51) of the analytic heaving hemisphere (chapter Exercise 3.1,
//! Table 3.1) and of tabulated data (issue 3, "Done when").

mod common;

use wec_hydro::hemisphere::Hemisphere;
use wec_time::memory::AddedMassInfinity;
use wec_time::{MemoryFunctions, MemoryOptions, WarningKind};

fn ka_grid(h: &Hemisphere, lo: f64, hi: f64, n: usize) -> Vec<f64> {
    (0..n)
        .map(|i| h.omega_from_ka(lo * (hi / lo).powf(i as f64 / (n - 1) as f64)))
        .collect()
}

/// The memory function rebuilds the hemisphere's A and B within 1 % for ka ∈ [0.1, 5].
#[test]
fn hemisphere_memory_rebuilds_a_and_b_within_one_percent() {
    let h = Hemisphere::new(5.0, 1025.0, 9.81).unwrap();
    let m = MemoryFunctions::compute(&h, &MemoryOptions::default()).unwrap();
    assert!(m.warnings().is_empty(), "{:?}", m.warnings());
    assert_eq!(m.added_mass_infinite_source(), &AddedMassInfinity::Model);
    let d = m.diagnostics().clone();
    // B ∝ ω⁻⁷ beyond ka = 5: cut where B < 10⁻⁵ of its peak, tail negligible.
    assert!(d.tail_fraction < 1e-4, "{d:?}");
    // "The memory effect decays rapidly … a few tens of seconds" (§3.7.2).
    assert!(d.decay_time > 3.0 && d.decay_time < 30.0, "{d:?}");
    assert!(
        d.suggested_window >= d.decay_time && d.suggested_window <= 40.0,
        "{d:?}"
    );
    assert!(d.window_error_bound <= 1e-3);
    let ws = ka_grid(&h, 0.1, 5.0, 120);
    let e = m.compare(&h, &ws, d.suggested_window);
    eprintln!("suggested window {} s: {e:?}", d.suggested_window);
    assert!(e.added_mass_error < 0.01 && e.damping_error < 0.01, "{e:?}");
    // With a long window the errors are those of the quadrature and of the table itself.
    let e60 = m.compare(&h, &ws, 60.0);
    assert!(
        e60.added_mass_error < 1e-3 && e60.damping_error < 1e-3,
        "{e60:?}"
    );
    // A window far too short is visible in the diagnostics.
    let e3 = m.compare(&h, &ws, 3.0);
    assert!(e3.damping_error > 0.05, "{e3:?}");
}

/// g(0) = (2/π) ∫ B dω and the sampled g against an independent fine trapezoidal sum.
#[test]
fn hemisphere_memory_matches_direct_quadrature() {
    let h = Hemisphere::new(5.0, 1025.0, 9.81).unwrap();
    let m = MemoryFunctions::compute(&h, &MemoryOptions::default()).unwrap();
    let dw = 1e-3;
    let wmax = 15.0;
    let k = (wmax / dw) as usize;
    let b: Vec<f64> = (0..=k).map(|i| h.damping_heave(i as f64 * dw)).collect();
    let g_direct = |s: f64| -> f64 {
        let mut acc = 0.0;
        for (i, bi) in b.iter().enumerate() {
            let w = if i == 0 || i == k { 0.5 } else { 1.0 };
            acc += w * bi * (i as f64 * dw * s).cos();
        }
        2.0 / std::f64::consts::PI * acc * dw
    };
    let g0 = g_direct(0.0);
    let ts = [0.0, 0.5, 1.0, 2.0, 3.7, 6.0, 10.0];
    let g = m.eval(&ts);
    for (t, gt) in ts.iter().zip(&g) {
        let e = (gt[(0, 0)] - g_direct(*t)).abs() / g0;
        assert!(
            e < 1e-5,
            "t = {t}: {} vs {} ({e:e})",
            gt[(0, 0)],
            g_direct(*t)
        );
    }
}

/// Tabulated data that stop before B has decayed: a warning with numbers, a power-law tail,
/// A(∞) estimated from (3.48) (with a warning) close to the analytic A*(∞) = 0.5.
#[test]
fn tabulated_data_warn_when_damping_has_not_decayed() {
    let h = Hemisphere::new(5.0, 1025.0, 9.81).unwrap();
    let omega: Vec<f64> = (1..=40).map(|i| 0.05 * i as f64).collect(); // to 2 rad/s, ka = 2.04
    let table = common::tabulate(&h, &omega, false);
    let m = MemoryFunctions::compute(&table, &MemoryOptions::default()).unwrap();
    let w: Vec<_> = m
        .warnings()
        .iter()
        .filter(|w| w.kind == WarningKind::DampingNotDecayed)
        .collect();
    assert_eq!(w.len(), 1, "{:?}", m.warnings());
    eprintln!("{}", w[0]);
    assert!(w[0].message.contains("2.0000 rad/s") && w[0].message.contains('%'));
    let d = m.diagnostics();
    assert!(d.b_end_ratio > 0.3, "{d:?}");
    assert!(d.tail_exponents[0].is_some() && d.omega_cut > 2.0, "{d:?}");
    assert!(m
        .warnings()
        .iter()
        .any(|w| w.kind == WarningKind::AddedMassInfinityEstimated));
    let AddedMassInfinity::Estimated { spread } = m.added_mass_infinite_source() else {
        panic!("A(∞) should be estimated")
    };
    let a_inf_star = m.added_mass_infinite()[(0, 0)] / h.mass();
    eprintln!("A*(∞) estimated {a_inf_star:.4} (spread {spread:.4})");
    assert!((a_inf_star - 0.5).abs() < 0.03, "{a_inf_star}");

    // Data to ω = 6 rad/s (ka = 18): B has decayed to 0.1 % of its peak; no warning, and
    // A(∞) from the data is used.
    let omega: Vec<f64> = (1..=120).map(|i| 0.05 * i as f64).collect();
    let table = common::tabulate(&h, &omega, true);
    let m = MemoryFunctions::compute(&table, &MemoryOptions::default()).unwrap();
    assert!(m.warnings().is_empty(), "{:?}", m.warnings());
    let ws: Vec<f64> = (0..100)
        .map(|i| h.omega_from_ka(0.1 * 50f64.powf(i as f64 / 99.0)))
        .collect();
    let e = m.compare(&table, &ws, m.diagnostics().suggested_window);
    assert!(e.added_mass_error < 0.01 && e.damping_error < 0.01, "{e:?}");
}
