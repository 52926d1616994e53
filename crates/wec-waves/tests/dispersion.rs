//! Tests of the linear dispersion relation and derived quantities (MODEL.md §1).

use proptest::prelude::*;
use wec_waves::dispersion::*;
use wec_waves::{Depth, WavesError, GRAVITY, SEA_WATER_DENSITY};

const G: f64 = GRAVITY;

fn rel_residual(omega: f64, k: f64, h: f64) -> f64 {
    (omega * omega - G * k * (k * h).tanh()).abs() / (omega * omega)
}

/// Residual ≤ 1e-12 over kh ∈ [1e-6, 1e3]: pick kh and h, set ω from the exact relation, solve
/// back and check both the residual and the recovered k.
#[test]
fn residual_over_kh_range() {
    for &h in &[0.5, 10.0, 50.0, 1000.0] {
        for i in 0..=360 {
            let kh = 10f64.powf(-6.0 + 9.0 * i as f64 / 360.0);
            let k_true = kh / h;
            let omega = (G * k_true * kh.tanh()).sqrt();
            let k = wavenumber(omega, Depth::Finite(h), G);
            assert!(
                rel_residual(omega, k, h) <= 1e-12,
                "h={h} kh={kh}: residual {}",
                rel_residual(omega, k, h)
            );
            // Conditioning: dk/k = dω/ω · 2/(1 + 2kh/sinh 2kh) ≤ 2 ulp-level error amplification.
            assert!(((k - k_true) / k_true).abs() <= 1e-12, "h={h} kh={kh}");
        }
    }
}

#[test]
fn residual_over_omega_range() {
    for &h in &[0.01, 1.0, 20.0, 200.0, 5000.0] {
        for i in 0..=300 {
            let omega = 10f64.powf(-3.0 + (20f64.log10() + 3.0) * i as f64 / 300.0);
            let k = wavenumber(omega, Depth::Finite(h), G);
            assert!(k > 0.0 && k.is_finite());
            assert!(rel_residual(omega, k, h) <= 1e-12, "h={h} omega={omega}");
        }
    }
}

#[test]
fn deep_water_limit() {
    for &omega in &[0.01, 0.3, 1.0, 2.5, 20.0] {
        let k_deep = wavenumber(omega, Depth::Infinite, G);
        assert_eq!(k_deep, omega * omega / G);
        // Very deep finite water: kh > 20, tanh(kh) == 1 in f64.
        let h = 40.0 * G / (omega * omega);
        let k = wavenumber(omega, Depth::Finite(h), G);
        assert!(((k - k_deep) / k_deep).abs() < 1e-15);
        // Depth::Finite(∞) is deep water.
        assert_eq!(wavenumber(omega, Depth::Finite(f64::INFINITY), G), k_deep);
    }
}

/// Shallow water: k = ω/√(gh) · (1 + kh²/6 + …) → relative error ≈ (kh)²/6.
#[test]
fn shallow_water_limit() {
    let h = 1.0;
    for &omega in &[1e-6, 1e-4, 1e-3, 1e-2] {
        let k = wavenumber(omega, Depth::Finite(h), G);
        let k_shallow = omega / (G * h).sqrt();
        let kh = k * h;
        let rel = (k - k_shallow) / k_shallow;
        // tanh x = x − x³/3 ⇒ k ≈ k_s (1 + (kh)²/6); check to the next order.
        assert!(
            (rel - kh * kh / 6.0).abs() <= (kh.powi(4) * 0.1).max(1e-15),
            "{rel}"
        );
    }
}

#[test]
fn zero_and_negative_frequency() {
    assert_eq!(wavenumber(0.0, Depth::Infinite, G), 0.0);
    assert_eq!(wavenumber(0.0, Depth::Finite(10.0), G), 0.0);
    assert_eq!(
        wavenumber(-1.3, Depth::Finite(10.0), G),
        wavenumber(1.3, Depth::Finite(10.0), G)
    );
    assert_eq!(
        group_velocity(0.0, Depth::Finite(10.0), G),
        (G * 10.0).sqrt()
    );
    assert_eq!(
        phase_velocity(0.0, Depth::Finite(10.0), G),
        (G * 10.0).sqrt()
    );
    assert_eq!(group_velocity(0.0, Depth::Infinite, G), f64::INFINITY);
}

#[test]
fn try_wavenumber_errors_name_the_field() {
    let e = try_wavenumber(-1.0, Depth::Infinite, G).unwrap_err();
    assert!(matches!(&e, WavesError::InvalidParameter { field, .. } if field == "omega"));
    assert!(e.to_string().contains("omega") && e.to_string().contains("-1"));
    let e = try_wavenumber(f64::NAN, Depth::Infinite, G).unwrap_err();
    assert!(matches!(&e, WavesError::InvalidParameter { field, .. } if field == "omega"));
    let e = try_wavenumber(1.0, Depth::Finite(0.0), G).unwrap_err();
    assert!(matches!(&e, WavesError::InvalidParameter { field, .. } if field == "depth"));
    let e = try_wavenumber(1.0, Depth::Finite(f64::NAN), G).unwrap_err();
    assert!(matches!(&e, WavesError::InvalidParameter { field, .. } if field == "depth"));
    let e = try_wavenumber(1.0, Depth::Infinite, -9.81).unwrap_err();
    assert!(matches!(&e, WavesError::InvalidParameter { field, .. } if field == "g"));
    assert_eq!(try_wavenumber(0.0, Depth::Finite(3.0), G).unwrap(), 0.0);
    assert_eq!(
        try_wavenumber(2.0, Depth::Finite(3.0), G).unwrap(),
        wavenumber(2.0, Depth::Finite(3.0), G)
    );
}

#[test]
fn depth_factor_limits() {
    assert_eq!(depth_factor(0.3, Depth::Infinite), 1.0);
    assert_eq!(depth_factor_kh(f64::INFINITY), 1.0);
    assert_eq!(depth_factor_kh(0.0), 0.0);
    // kh = 1e3 and beyond: no inf/inf, D = 1 to rounding.
    for &kh in &[25.0, 100.0, 1e3, 1e6, 1e300] {
        let d = depth_factor_kh(kh);
        assert!((d - 1.0).abs() < 1e-15, "kh={kh}: D={d}");
    }
    // Shallow: D = 2kh (1 − 2(kh)²/3·… ) → D/(2kh) → 1 with error O((kh)²).
    for &kh in &[1e-8, 1e-5, 1e-3] {
        let d = depth_factor_kh(kh);
        assert!((d / (2.0 * kh) - 1.0).abs() < kh * kh, "kh={kh}");
    }
    // A mid value against a direct evaluation.
    let kh = 0.7f64;
    let direct = (1.0 + 2.0 * kh / (2.0 * kh).sinh()) * kh.tanh();
    assert!((depth_factor_kh(kh) - direct).abs() < 1e-15);
    assert!((depth_factor(0.07, Depth::Finite(10.0)) - direct).abs() < 1e-15);
    // D rises monotonically from 0 to a maximum above 1 (≈ 1.2 near kh ≈ 1.2) then decays to 1.
    let dmax = (1..2000)
        .map(|i| depth_factor_kh(i as f64 * 0.005))
        .fold(0.0, f64::max);
    assert!(dmax > 1.0 && dmax < 1.25, "{dmax}");
}

#[test]
fn velocities_deep_and_shallow() {
    let omega = 0.8;
    let cp = phase_velocity(omega, Depth::Infinite, G);
    let cg = group_velocity(omega, Depth::Infinite, G);
    assert!((cp - G / omega).abs() < 1e-14 * cp);
    assert!((cg - 0.5 * cp).abs() < 1e-14 * cp);
    // Shallow water: c_g ≈ c_p ≈ √(gh).
    let h = 0.5;
    let w = 1e-3;
    let c0 = (G * h).sqrt();
    assert!((group_velocity(w, Depth::Finite(h), G) / c0 - 1.0).abs() < 1e-6);
    assert!((phase_velocity(w, Depth::Finite(h), G) / c0 - 1.0).abs() < 1e-6);
    assert!(
        (angular_frequency(
            wavenumber(1.1, Depth::Finite(7.0), G),
            Depth::Finite(7.0),
            G
        ) - 1.1)
            .abs()
            < 1e-14
    );
    // Wavelength of a 10 s deep-water wave: gT²/2π = 156.13 m.
    let l = wavelength(2.0 * std::f64::consts::PI / 10.0, Depth::Infinite, G);
    assert!((l - G * 100.0 / (2.0 * std::f64::consts::PI)).abs() < 1e-10);
}

/// Group velocity against a centred finite difference of ω(k): c_g = dω/dk.
#[test]
fn group_velocity_is_domega_dk() {
    for &h in &[2.0, 15.0, 100.0] {
        for &omega in &[0.2, 0.7, 1.5, 3.0] {
            let d = Depth::Finite(h);
            let k = wavenumber(omega, d, G);
            let dk = 1e-5 * k;
            let fd =
                (angular_frequency(k + dk, d, G) - angular_frequency(k - dk, d, G)) / (2.0 * dk);
            let cg = group_velocity(omega, d, G);
            // central difference error ~ (dk)² ω''' / 6 ≈ 1e-10 relative, plus rounding ~ 1e-11.
            assert!(
                (fd - cg).abs() / cg < 1e-8,
                "h={h} omega={omega}: {fd} vs {cg}"
            );
        }
    }
}

#[test]
fn deep_water_energy_flux() {
    let rho = SEA_WATER_DENSITY;
    for &(a, omega) in &[
        (1.0, 2.0 * std::f64::consts::PI / 9.0),
        (0.667, 0.7),
        (2.5, 1.3),
    ] {
        let p = regular_wave_power(a, omega, Depth::Infinite, rho, G);
        let expected = rho * G * G * a * a / (4.0 * omega);
        assert!((p - expected).abs() <= 1e-14 * expected);
    }
    // In terms of the period: P = ρ g² Aw² T / (8π); Aw = 0.667 m, T = 9 s (the chapter's
    // regular-wave case of 3.7.6) gives 15.715 kW/m with ρ = 1025 kg/m³.
    let p = regular_wave_power(
        0.667,
        2.0 * std::f64::consts::PI / 9.0,
        Depth::Infinite,
        rho,
        G,
    );
    let expected = rho * G * G * 0.667f64.powi(2) * 9.0 / (8.0 * std::f64::consts::PI);
    assert!((p - expected).abs() / expected < 1e-14);
    assert!((p - 15.715e3).abs() < 1.0, "{p}");
    // Very deep finite water gives the same flux.
    let pf = regular_wave_power(1.0, 1.0, Depth::Finite(1e4), rho, G);
    let pd = regular_wave_power(1.0, 1.0, Depth::Infinite, rho, G);
    assert!((pf - pd).abs() / pd < 1e-14);
    // Shallow water: P → ½ ρ g A² √(gh).
    let ps = regular_wave_power(1.0, 1e-4, Depth::Finite(2.0), rho, G);
    let expected = 0.5 * rho * G * (G * 2.0f64).sqrt();
    assert!((ps / expected - 1.0).abs() < 1e-7);
}

proptest! {
    #[test]
    fn prop_residual(log_omega in -3.0f64..1.301, log_h in -2.0f64..4.0) {
        let omega = 10f64.powf(log_omega);
        let h = 10f64.powf(log_h);
        let k = wavenumber(omega, Depth::Finite(h), G);
        prop_assert!(k > 0.0);
        prop_assert!(rel_residual(omega, k, h) <= 1e-12);
        // Finite-depth k is never below the deep-water k (tanh < 1) and exceeds the shallow
        // estimate ω/√(gh) (tanh x < x).
        prop_assert!(k >= omega * omega / G * (1.0 - 1e-15));
        prop_assert!(k >= omega / (G * h).sqrt() * (1.0 - 1e-15));
    }

    #[test]
    fn prop_cg_le_cp(log_omega in -2.0f64..1.3, log_h in -1.0f64..3.0) {
        let omega = 10f64.powf(log_omega);
        let d = Depth::Finite(10f64.powf(log_h));
        let cg = group_velocity(omega, d, G);
        let cp = phase_velocity(omega, d, G);
        prop_assert!(cg <= cp * (1.0 + 1e-14));
        prop_assert!(cg >= 0.5 * cp * (1.0 - 1e-14));
    }
}
