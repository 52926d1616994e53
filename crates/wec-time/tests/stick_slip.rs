//! Exact stick–slip of Coulomb-type PTOs (issue 4 item 2; MODEL.md §7, (3.92)).

mod common;

use common::{zero, Oscillator};
use wec_hydro::hemisphere::Hemisphere;
use wec_time::{
    Averaging, CoulombPto, EventKind, MemoryFunctions, MemoryOptions, Simulation, SimulationConfig,
    WaveInput,
};

/// Free vibration of a mass–spring with Coulomb friction: turning points
/// `x_n = (−1)ⁿ (X₀ − 2nΦ/k)` at `t_n = nπ/ω`, until `|x_n| ≤ Φ/k`, then held for ever.
#[test]
fn coulomb_oscillator_decays_exactly_and_stays_still() {
    let (m, k, phi) = (2.0e5, 3.0e5, 1.0e4);
    let osc = Oscillator::new(m, k, 0.0, 0.0, zero);
    let mem = MemoryFunctions::compute(&osc, &MemoryOptions::default()).unwrap();
    let x0 = 10.5 * phi / k;
    let omega = (k / m).sqrt();
    let cfg = SimulationConfig {
        duration: 60.0,
        initial_position: Some(vec![x0]),
        averaging: Averaging::From(0.0),
        ..Default::default()
    };
    let sim = Simulation::with_memory(&osc, &mem, &WaveInput::Calm, &cfg).unwrap();
    let r = sim.run(&CoulombPto::single(phi, 1.0).unwrap()).unwrap();
    // Initial state is at rest with |k x0| > Φ: slips at once (no event), then 5 turning
    // points: 4 reversals and a final stop at x = −0.5 Φ/k.
    let kinds: Vec<EventKind> = r.events.iter().map(|e| e.kind).collect();
    assert_eq!(
        kinds,
        [
            EventKind::Reversal,
            EventKind::Reversal,
            EventKind::Reversal,
            EventKind::Reversal,
            EventKind::Stop
        ]
    );
    for (i, e) in r.events.iter().enumerate() {
        let nn = (i + 1) as f64;
        let x_exact = (-1f64).powi(i as i32 + 1) * (x0 - 2.0 * nn * phi / k);
        let t_exact = nn * std::f64::consts::PI / omega;
        // RK4's amplitude error is (ω dt)⁶/144 per step (|R(iωh)| = 1 − (ωh)⁶/144 + …);
        // allow three times that, accumulated over the steps so far.
        let wh = omega * cfg.dt;
        let tol = 3.0 * (t_exact / cfg.dt) * wh.powi(6) / 144.0 * x0 + 1e-12;
        assert!(
            (e.stroke - x_exact).abs() < tol,
            "{i}: {} vs {x_exact} (tol {tol:e})",
            e.stroke
        );
        // … and its phase error (ω dt)⁵/120 per step.
        let tol_t = 3.0 * (t_exact / cfg.dt) * wh.powi(5) / 120.0 / omega + 1e-9;
        assert!(
            (e.time - t_exact).abs() < tol_t,
            "{i}: {} vs {t_exact}",
            e.time
        );
        assert!((e.force + k * e.stroke).abs() < 1e-6 * k * x0);
    }
    // Held for ever afterwards: position bit-identical, velocity exactly zero.
    let ts = &r.series;
    let t_stop = r.events[4].time;
    let first = ts.time.iter().position(|&t| t > t_stop).unwrap();
    let xs = ts.position[0][first];
    for q in first..ts.len() {
        assert_eq!(ts.position[0][q].to_bits(), xs.to_bits());
        assert_eq!(ts.velocity[0][q], 0.0);
        assert!(ts.held[q]);
    }
    // Energy: k x0²/2 − k x_s²/2 dissipated by the PTO.
    let e_pto = r.summary.mean_pto_power * r.summary.duration;
    let e_exact = 0.5 * k * (x0 * x0 - xs * xs);
    // Up to RK4's own energy loss, 2 (ω dt)⁶/144 per step (×3 margin).
    let wh = omega * cfg.dt;
    let tol = 6.0 * (t_stop / cfg.dt) * wh.powi(6) / 144.0;
    assert!(
        (e_pto / e_exact - 1.0).abs() < tol,
        "{e_pto} vs {e_exact} (tol {tol:e})"
    );
}

/// Latching (R > 1) of the hemisphere (a = 5 m) in a regular wave (Aw = 0.667 m, T = 9 s, the
/// setting of §3.7.6): while held the position is bit-identical and the velocity exactly
/// zero although the memory force keeps changing; every release happens when |f_h| = R Φ and
/// in the direction of f_h; every stop holds only when |f_h| ≤ R Φ.
#[test]
fn latching_holds_exactly_and_releases_at_r_phi() {
    let (phi, r_fac) = (5.0e4, 4.0);
    let h = Hemisphere::new(5.0, 1025.0, 9.81).unwrap();
    let mem = MemoryFunctions::compute(&h, &MemoryOptions::default()).unwrap();
    let cfg = SimulationConfig {
        duration: 200.0,
        ..Default::default()
    };
    let wave = WaveInput::regular(0.667, 2.0 * std::f64::consts::PI / 9.0, 0.0);
    let sim = Simulation::with_memory(&h, &mem, &wave, &cfg).unwrap();
    let r = sim.run(&CoulombPto::single(phi, r_fac).unwrap()).unwrap();
    let releases: Vec<_> = r
        .events
        .iter()
        .filter(|e| e.kind == EventKind::Release)
        .collect();
    assert!(releases.len() > 20, "{} releases", releases.len());
    for e in &releases {
        assert!(
            (e.force.abs() / (r_fac * phi) - 1.0).abs() < 1e-8,
            "release at {e:?}"
        );
    }
    for e in r.events.iter().filter(|e| e.kind == EventKind::Stop) {
        assert!(e.force.abs() <= r_fac * phi * (1.0 + 1e-12));
    }
    let ts = &r.series;
    let mut held_samples = 0;
    for q in 1..ts.len() {
        if ts.held[q] && ts.held[q - 1] {
            held_samples += 1;
            assert_eq!(ts.position[0][q].to_bits(), ts.position[0][q - 1].to_bits());
            assert_eq!(ts.velocity[0][q], 0.0);
        }
        // First sample after a release moves in the direction of the force that released.
        if ts.held[q - 1] && !ts.held[q] {
            let e = releases
                .iter()
                .rev()
                .find(|e| e.time <= ts.time[q])
                .unwrap();
            assert_eq!(ts.velocity[0][q].signum(), e.force.signum());
        }
    }
    assert!(held_samples > 100);
    assert!(r.summary.held_fraction > 0.1 && r.summary.held_fraction < 0.9);
    // Energy balance: absorbed = PTO (+ change of kinetic energy, small over 200 s).
    let s = &r.summary;
    assert!((s.mean_absorbed_power / s.mean_pto_power - 1.0).abs() < 5e-3);
}

/// Hemisphere a = 5 m with Coulomb damping and latching in a regular wave (the setting of
/// §3.7.6): the mean power converges as dt → 0.
#[test]
fn stick_slip_power_converges_with_dt() {
    let h = Hemisphere::new(5.0, 1025.0, 9.81).unwrap();
    let mem = MemoryFunctions::compute(&h, &MemoryOptions::default()).unwrap();
    let wave = WaveInput::regular(0.667, 2.0 * std::f64::consts::PI / 9.0, 0.0);
    for &(phi, r_fac) in &[(1.5e5, 1.0), (5.0e4, 4.0)] {
        let mut p = Vec::new();
        for &dt in &[0.2, 0.1, 0.05, 0.025, 0.0125] {
            let cfg = SimulationConfig {
                dt,
                duration: 360.0,
                memory_window: Some(20.0),
                averaging: Averaging::From(180.0),
                ..Default::default()
            };
            let sim = Simulation::with_memory(&h, &mem, &wave, &cfg).unwrap();
            let r = sim.run(&CoulombPto::single(phi, r_fac).unwrap()).unwrap();
            eprintln!("Φ = {phi:e}, R = {r_fac}, dt = {dt}: P = {:.8e} W, held {:.4}, events {}, bal {:.2e}", r.summary.mean_pto_power, r.summary.held_fraction, r.summary.events, r.summary.mean_absorbed_power / r.summary.mean_pto_power - 1.0);
            p.push(r.summary.mean_pto_power);
        }
        let d: Vec<f64> = p.windows(2).map(|w| (w[1] - w[0]).abs()).collect();
        let orders: Vec<f64> = d.windows(2).map(|w| (w[0] / w[1]).log2()).collect();
        eprintln!("differences {d:?}, observed orders {orders:?}");
        // Errors against the finest step shrink with dt; at the default 0.1 s below 10⁻⁴.
        let pref = p[p.len() - 1];
        let err: Vec<f64> = p[..3].iter().map(|x| (x / pref - 1.0).abs()).collect();
        assert!(err[0] > err[1] && err[1] > err[2], "{err:?}");
        assert!(err[1] < 1e-4, "{err:?}");
        assert!(
            d[0] > 3.0 * d[1],
            "first refinement gains less than 3×: {d:?}"
        );
    }
}
