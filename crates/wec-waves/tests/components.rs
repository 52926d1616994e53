//! Tests of wave components, the chapter's discretisation and seeded phases (MODEL.md §4,
//! (3.59)–(3.62), section 3.7.2).

use proptest::prelude::*;
use std::f64::consts::TAU;
use wec_waves::components::*;
use wec_waves::dispersion::phase_velocity;
use wec_waves::rng::{random_phases, Xoshiro256StarStar};
use wec_waves::spectrum::{
    spectral_moment, wave_power_per_metre, Bretschneider, PiersonMoskowitz, Spectrum,
};
use wec_waves::{Depth, WavesError, GRAVITY};

#[test]
fn chapter_discretisation() {
    let d = Discretisation::chapter();
    assert_eq!(d.count, 225);
    assert_eq!(d.delta_omega, 0.01);
    let w = d.frequencies();
    assert_eq!(w.len(), 225);
    assert!((w[0] - 0.244_948_974_278_317_8).abs() < 1e-15);
    assert!((w[224] - (0.1 * 6f64.sqrt() + 2.24)).abs() < 1e-13);
    assert!((w[224] - 2.484_948_974).abs() < 1e-9);
    for p in w.windows(2) {
        assert!((p[1] - p[0] - 0.01).abs() < 1e-14);
    }
    // Band edges: the components are interval midpoints.
    assert!((d.omega_min() - (0.1 * 6f64.sqrt() - 0.005)).abs() < 1e-15);
    assert!((d.omega_max() - (0.1 * 6f64.sqrt() + 2.245)).abs() < 1e-13);
}

#[test]
fn band_midpoints_and_errors() {
    let d = Discretisation::band(0.2, 2.2, 200).unwrap();
    assert!((d.delta_omega - 0.01).abs() < 1e-15);
    let w = d.frequencies();
    assert!((w[0] - 0.205).abs() < 1e-15);
    assert!((w[199] - 2.195).abs() < 1e-13);
    assert!((d.omega_min() - 0.2).abs() < 1e-15 && (d.omega_max() - 2.2).abs() < 1e-13);

    let field = |e: WavesError| match e {
        WavesError::InvalidParameter { field, .. } => field,
        other => panic!("{other:?}"),
    };
    assert_eq!(
        field(Discretisation::band(-0.1, 2.0, 10).unwrap_err()),
        "omega_min"
    );
    assert_eq!(
        field(Discretisation::band(1.0, 1.0, 10).unwrap_err()),
        "omega_max"
    );
    assert_eq!(
        field(Discretisation::band(1.0, f64::NAN, 10).unwrap_err()),
        "omega_max"
    );
    assert_eq!(
        field(Discretisation::band(0.1, 2.0, 0).unwrap_err()),
        "count"
    );
    assert_eq!(
        field(Discretisation::new(0.0, 0.01, 10).unwrap_err()),
        "omega_start"
    );
    assert_eq!(
        field(Discretisation::new(0.3, -0.01, 10).unwrap_err()),
        "delta_omega"
    );
    assert_eq!(
        field(Discretisation::new(0.001, 0.01, 10).unwrap_err()),
        "omega_start"
    );
    assert_eq!(
        Discretisation::new(0.1 * 6f64.sqrt(), 0.01, 225).unwrap(),
        Discretisation::chapter()
    );
}

/// Σ A_i²/2 is the midpoint rule for m0 over the band (3.59): its error is bounded by
/// (b − a) Δω² max|S''| / 24, with max|S''| estimated by central differences.
#[test]
fn variance_approximates_band_m0() {
    let spectra: Vec<Box<dyn Spectrum>> = vec![
        Box::new(PiersonMoskowitz::new(1.5, 11.0).unwrap()),
        Box::new(PiersonMoskowitz::new(2.0, 7.0).unwrap()),
        Box::new(Bretschneider::new(3.0, 9.0).unwrap()),
    ];
    let d = Discretisation::chapter();
    for s in &spectra {
        let c = discretise(s.as_ref(), &d, 1);
        let (a, b) = (d.omega_min(), d.omega_max());
        let m0_band = spectral_moment(s.as_ref(), 0, a, b);
        let h = 1e-3;
        let s2max = (0..=((b - a) / h) as usize)
            .map(|i| {
                let w = a + i as f64 * h;
                ((s.density(w + h) - 2.0 * s.density(w) + s.density(w - h)) / (h * h)).abs()
            })
            .fold(0.0, f64::max);
        let bound = (b - a) * d.delta_omega.powi(2) * s2max / 24.0;
        let err = (c.variance() - m0_band).abs();
        assert!(err <= bound, "{}: err {err} > bound {bound}", s.describe());
        assert!(err / m0_band < 1e-3);
        // Amplitudes follow (3.60).
        for (w, a) in c.omega.iter().zip(&c.amplitude) {
            assert_eq!(*a, (2.0 * s.density(*w) * 0.01).sqrt());
        }
    }
    // PM Hs = 1.5 m, Te = 11 s on the chapter grid: the band holds all but
    // 1052 Te⁻⁴ ω_max⁻⁴ ≈ 0.19 % of m0 (closed form of the PM tail), so the discrete Hs is
    // 0.99924 · √(1 − 0.0019) · 1.5 ≈ 1.4975 m.
    let pm = PiersonMoskowitz::new(1.5, 11.0).unwrap();
    let c = discretise(&pm, &d, 7);
    let m0 = spectral_moment(&pm, 0, 0.0, f64::INFINITY);
    let tail_fraction = -(-1052.0 / (11f64.powi(4) * d.omega_max().powi(4))).exp_m1();
    let expected = 4.0 * (m0 * (1.0 - tail_fraction)).sqrt();
    assert!((c.significant_wave_height() - expected).abs() / expected < 2e-4);
    assert!((c.significant_wave_height() - 1.4975).abs() < 5e-4);
}

#[test]
fn discrete_power_matches_spectral_power() {
    let s = Bretschneider::new(2.0, 8.0).unwrap();
    let d = Discretisation::band(0.05, 6.0, 4000).unwrap();
    let c = discretise(&s, &d, 3);
    for depth in [Depth::Infinite, Depth::Finite(20.0)] {
        let pd = c.power_per_metre(depth, 1025.0, GRAVITY);
        let pc = wave_power_per_metre(&s, depth, 1025.0, GRAVITY);
        // Missing tail above 6 rad/s: ∝ ω⁻⁵·ω⁻¹ → ~(0.785/6)⁵ ≈ 4e-5 of the total.
        assert!((pd - pc).abs() / pc < 1e-4, "{pd} vs {pc}");
    }
}

#[test]
fn regular_wave_elevation() {
    let (a, w, p) = (0.667, TAU / 9.0, 0.3);
    let c = WaveComponents::regular(a, w, p);
    assert_eq!(c.len(), 1);
    assert!(!c.is_empty());
    for i in 0..50 {
        let t = 0.37 * i as f64;
        assert!((c.elevation(t) - a * (w * t + p).cos()).abs() < 1e-15);
        assert_eq!(
            c.elevation_at(0.0, 0.0, t, Depth::Infinite, GRAVITY),
            c.elevation(t)
        );
    }
    assert!((c.variance() - 0.5 * a * a).abs() < 1e-16);
    // Time average of η² over one period (trapezoid on a periodic function: exact to rounding
    // with > 2 samples per period for a pure cosine²) equals the variance.
    let n = 64;
    let period = TAU / w;
    let mean_sq: f64 = (0..n)
        .map(|i| c.elevation(period * i as f64 / n as f64).powi(2))
        .sum::<f64>()
        / n as f64;
    assert!((mean_sq - c.variance()).abs() < 1e-14);
    // Travelling wave: η(x, t) = η(0, t − x/c_p) in the direction of propagation.
    for depth in [Depth::Infinite, Depth::Finite(12.0)] {
        let cp = phase_velocity(w, depth, GRAVITY);
        for heading in [0.0, 0.7] {
            let c = WaveComponents::regular(a, w, p).with_heading(heading);
            let (x, y) = (25.0 * heading.cos(), 25.0 * heading.sin());
            let t = 3.1;
            let e1 = c.elevation_at(x, y, t, depth, GRAVITY);
            let e0 = c.elevation(t - 25.0 / cp);
            assert!((e1 - e0).abs() < 1e-12, "{e1} vs {e0}");
            // Perpendicular to the heading nothing changes.
            let (xp, yp) = (-10.0 * heading.sin(), 10.0 * heading.cos());
            assert!((c.elevation_at(xp, yp, t, depth, GRAVITY) - c.elevation(t)).abs() < 1e-12);
        }
    }
    assert!(WaveComponents::try_regular(1.0, 0.5, 0.0).is_ok());
    assert!(WaveComponents::try_regular(-1.0, 0.5, 0.0).is_err());
    assert!(WaveComponents::try_regular(1.0, 0.0, 0.0).is_err());
    assert!(WaveComponents::try_regular(1.0, 0.5, f64::NAN).is_err());
}

#[test]
fn components_validation() {
    let ok = WaveComponents::new(
        vec![0.5, 0.6],
        vec![1.0, 0.5],
        vec![0.0, 1.0],
        vec![0.1, 0.1],
        0.0,
    );
    assert!(ok.is_ok());
    let e = WaveComponents::new(
        vec![0.5, 0.6],
        vec![1.0],
        vec![0.0, 1.0],
        vec![0.1, 0.1],
        0.0,
    )
    .unwrap_err();
    assert!(e.to_string().contains("amplitude.len()"), "{e}");
    let e = WaveComponents::new(
        vec![0.5, -0.6],
        vec![1.0, 1.0],
        vec![0.0, 1.0],
        vec![0.1, 0.1],
        0.0,
    )
    .unwrap_err();
    assert!(e.to_string().contains("omega[1]"), "{e}");
    let e =
        WaveComponents::new(vec![0.5], vec![1.0], vec![0.0], vec![0.1], f64::INFINITY).unwrap_err();
    assert!(e.to_string().contains("heading"), "{e}");
}

#[test]
fn seeded_phases_are_reproducible() {
    let s = PiersonMoskowitz::new(2.0, 9.0).unwrap();
    let d = Discretisation::chapter();
    let a = discretise(&s, &d, 12345);
    let b = discretise(&s, &d, 12345);
    let c = discretise(&s, &d, 12346);
    assert_eq!(a.phase.len(), 225);
    // Bit-identical for the same seed.
    assert!(a
        .phase
        .iter()
        .zip(&b.phase)
        .all(|(x, y)| x.to_bits() == y.to_bits()));
    assert_eq!(a, b);
    // A different seed changes (essentially) every phase.
    let same = a.phase.iter().zip(&c.phase).filter(|(x, y)| x == y).count();
    assert_eq!(same, 0);
    assert!(a.phase.iter().all(|&p| (0.0..TAU).contains(&p)));
    // Amplitudes do not depend on the seed.
    assert_eq!(a.amplitude, c.amplitude);
    // Phases are those of the documented generator: φ_i = 2π · (u64_i >> 11) · 2⁻⁵³.
    let mut r = Xoshiro256StarStar::seed_from_u64(12345);
    for &p in &a.phase {
        let u = (r.next_u64() >> 11) as f64 / (1u64 << 53) as f64;
        assert_eq!(p.to_bits(), (TAU * u).to_bits());
    }
    assert_eq!(random_phases(12345, 225), a.phase);
    // Sample mean of 225 uniform phases: π ± 5σ, σ = 2π/√(12·225) = 0.121.
    let mean = a.phase.iter().sum::<f64>() / 225.0;
    assert!((mean - std::f64::consts::PI).abs() < 5.0 * TAU / (12.0f64 * 225.0).sqrt());
}

/// Seeding: the state is four successive SplitMix64 outputs of the seed (the seeding
/// recommended by the xoshiro authors). Seed 42 then gives these first outputs, which agree
/// with those published by independent implementations of the same seeding.
#[test]
fn splitmix_seeding_vector() {
    let mut r = Xoshiro256StarStar::seed_from_u64(42);
    assert_eq!(r.next_u64(), 1_546_998_764_402_558_742);
    assert_eq!(r.next_u64(), 6_990_951_692_964_543_102);
    assert_eq!(r.next_u64(), 12_544_586_762_248_559_009);
}

#[test]
fn discretise_with_given_phases() {
    let s = Bretschneider::new(1.0, 7.0).unwrap();
    let d = Discretisation::band(0.3, 2.0, 5).unwrap();
    let phases = [0.0, 1.0, 2.0, 3.0, 4.0];
    let c = discretise_with_phases(&s, &d, &phases).unwrap();
    assert_eq!(c.phase, phases.to_vec());
    assert_eq!(c.delta_omega, vec![d.delta_omega; 5]);
    let expected: f64 = (0..5)
        .map(|i| c.amplitude[i] * (c.omega[i] * 2.5 + phases[i]).cos())
        .sum();
    assert!((c.elevation(2.5) - expected).abs() < 1e-15);
    assert!(discretise_with_phases(&s, &d, &phases[..4]).is_err());
    assert!(discretise_with_phases(&s, &d, &[0.0, 1.0, f64::NAN, 3.0, 4.0]).is_err());
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]
    #[test]
    fn prop_phases_in_range_and_seed_dependent(seed in any::<u64>()) {
        let p = random_phases(seed, 32);
        prop_assert!(p.iter().all(|&x| (0.0..TAU).contains(&x)));
        prop_assert_eq!(&p, &random_phases(seed, 32));
        prop_assert_ne!(p, random_phases(seed.wrapping_add(1), 32));
    }

    #[test]
    fn prop_band_covers_interval(a in 0.0f64..2.0, width in 0.01f64..5.0, n in 1usize..500) {
        let d = Discretisation::band(a, a + width, n).unwrap();
        prop_assert!((d.omega_min() - a).abs() < 1e-12);
        prop_assert!((d.omega_max() - (a + width)).abs() < 1e-11);
        prop_assert_eq!(d.frequencies().len(), n);
    }
}

/// An elevation file read from disk (relative path of a temporary file) and refused when a
/// row breaks the equal steps; the error names the line.
#[test]
fn elevation_record_file_round_trip() {
    use wec_waves::elevation::ElevationRecord;
    let dir = std::env::temp_dir().join(format!("wec-elev-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let good = dir.join("eta.csv");
    std::fs::write(
        &good,
        "# t [s], eta [m]\nt,eta\n0.0,0.1\n0.5,0.2\n1.0,-0.1\n1.5,0.0\n",
    )
    .unwrap();
    let r = ElevationRecord::read(&good).unwrap();
    assert_eq!((r.len(), r.step(), r.end()), (4, 0.5, 1.5));
    let bad = dir.join("bad.csv");
    std::fs::write(&bad, "0.0 0.1\n0.5 0.2\n1.1 -0.1\n").unwrap();
    let e = ElevationRecord::read(&bad).unwrap_err().to_string();
    assert!(
        e.contains("line 3") && e.contains("unequal time step"),
        "{e}"
    );
    let e = ElevationRecord::read(dir.join("missing.csv"))
        .unwrap_err()
        .to_string();
    assert!(e.contains("missing.csv"), "{e}");
    std::fs::remove_dir_all(&dir).ok();
}
