//! The chapter's statements about the heaving hemisphere in the frequency domain
//! (MODEL.md §2–4, Figs 3.8–3.9, Exercises 3.1–3.2), as tests.

use nalgebra::{DMatrix, DVector};
use num_complex::Complex64;
use proptest::prelude::*;
use wec_freq::{max_power_axisymmetric_heave, optim, resonant_size, Device, FreqError, LinearPto};
use wec_hydro::hemisphere::{added_mass_star, Hemisphere};
use wec_hydro::{BodyInfo, Depth, Dof, HydroData, Hydrodynamics, Mode};
use wec_waves::components::WaveComponents;

const G: f64 = 9.81;
const RHO: f64 = 1025.0;

fn hemi(a: f64) -> Hemisphere {
    Hemisphere::new(a, RHO, G).unwrap()
}

/// The resonance of the free hemisphere (K = 0): ka (2/3)(1 + A*(ka)) = 1, i.e.
/// ω²(m + A) = ρgS (3.34) in dimensionless form.
fn resonance_ka() -> f64 {
    optim::brent_root(
        |ka| ka * 2.0 / 3.0 * (1.0 + added_mass_star(ka)) - 1.0,
        0.2,
        3.0,
        1e-14,
    )
    .unwrap()
}

#[test]
fn resonance_near_t_star_6_1_where_c_star_0_510_reaches_p_max() {
    let ka = resonance_ka();
    let t_star = std::f64::consts::TAU / ka.sqrt();
    assert!((t_star - 6.1).abs() < 0.05, "resonance T* = {t_star}");
    let h = hemi(5.0);
    let omega = h.omega_from_t_star(t_star);
    let dev = Device::single(&h, 0.0, 0.0);
    let c_opt = dev.optimal_damping(omega, 0).unwrap();
    let c_star = c_opt / h.c_star_scale();
    // The chapter prints C* = 0.510; Table 3.1 is given to 4 decimals.
    assert!(
        (c_star - 0.510).abs() < 0.003,
        "C*_opt at resonance = {c_star}"
    );
    // With C* = 0.510, the peak of P/P_max over T* is 1 to within the C* rounding.
    let dev = Device::single(&h, 0.510 * h.c_star_scale(), 0.0);
    let peak = (0..2001)
        .map(|i| {
            let ts = 5.0 + 2.0 * i as f64 / 2000.0;
            let w = h.omega_from_t_star(ts);
            let p = dev.respond(w, 1.0).unwrap().power;
            (p / dev.power_max(w, 1.0).unwrap().unwrap(), ts)
        })
        .fold((0.0, 0.0), |a, b| if b.0 > a.0 { b } else { a });
    assert!(peak.0 > 0.9999, "peak P/Pmax = {}", peak.0);
    assert!((peak.1 - 6.1).abs() < 0.1, "peak at T* = {}", peak.1);
}

#[test]
fn reactive_optimum_is_exactly_p_max_and_matches_3_34_3_35() {
    let h = hemi(5.0);
    for &t in &[5.0, 7.0, 9.0, 12.0] {
        let omega = std::f64::consts::TAU / t;
        let dev = Device::single(&h, 0.0, 0.0);
        let (c, k) = dev.optimal_reactive(omega, 0).unwrap();
        let b = h.radiation_damping(omega)[(0, 0)];
        let m_a = h.mass() + h.added_mass(omega)[(0, 0)];
        let k_expected = omega * omega * m_a - h.hydrostatic_stiffness()[(0, 0)];
        assert!((c - b).abs() <= 1e-12 * b, "C = {c} vs B = {b}");
        assert!(
            (k - k_expected).abs() <= 1e-9 * k_expected.abs().max(1.0),
            "K = {k} vs {k_expected}"
        );
        let dev = Device::single(&h, c, k);
        let p = dev.respond(omega, 1.0).unwrap().power;
        let pmax = dev.power_max(omega, 1.0).unwrap().unwrap();
        assert!((p - pmax).abs() <= 1e-12 * pmax, "P = {p}, Pmax = {pmax}");
        // (3.41): P_max = ρ g³ A²/(4ω³) in deep water, from Haskind (3.40).
        let p41 = max_power_axisymmetric_heave(&h, omega, 1.0);
        assert!(
            (pmax - p41).abs() <= 1e-12 * p41,
            "(3.37) {pmax} vs (3.41) {p41}"
        );
    }
}

#[test]
fn c_opt_for_fixed_k_is_the_closed_form_and_a_maximum() {
    let h = hemi(5.0);
    for &(t, k) in &[(6.0, 0.0), (9.0, 0.0), (9.0, -2e5), (4.0, 3e5)] {
        let omega = std::f64::consts::TAU / t;
        let dev = Device::single(&h, 0.0, k);
        let c = dev.optimal_damping(omega, 0).unwrap();
        let b = h.radiation_damping(omega)[(0, 0)];
        let m_a = h.mass() + h.added_mass(omega)[(0, 0)];
        let s = h.hydrostatic_stiffness()[(0, 0)] + k;
        let closed = (b * b + (omega * m_a - s / omega).powi(2)).sqrt();
        assert!(
            (c - closed).abs() <= 1e-11 * closed,
            "C_opt {c} vs {closed}"
        );
        let power = |c: f64| Device::single(&h, c, k).respond(omega, 1.0).unwrap().power;
        let p0 = power(c);
        assert!(power(c * 1.01) < p0 && power(c * 0.99) < p0);
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(400))]
    /// P ≤ P_max for every C ≥ 0, K and ω (3.31: P = P_max − (B/2)|U − F/2B|²).
    #[test]
    fn power_never_exceeds_p_max(
        c_star in 0.0f64..20.0,
        k_rel in -2.0f64..2.0,
        t_star in 1.0f64..40.0,
        a in 0.5f64..20.0,
    ) {
        let h = hemi(a);
        let k = k_rel * h.hydrostatic_stiffness()[(0, 0)];
        let dev = Device::single(&h, c_star * h.c_star_scale(), k);
        let omega = h.omega_from_t_star(t_star);
        let p = dev.respond(omega, 1.0).unwrap().power;
        let pmax = dev.power_max(omega, 1.0).unwrap().unwrap();
        prop_assert!(p <= pmax * (1.0 + 1e-12), "P = {} > Pmax = {}", p, pmax);
    }
}

#[test]
fn exercise_3_1_resonant_radius_for_9_s() {
    let omega = std::f64::consts::TAU / 9.0;
    let (a, c) = resonant_size(
        |r| Hemisphere::new(r, RHO, G).map_err(|e| FreqError::Invalid(e.to_string())),
        omega,
        0.0,
        0.1,
        1000.0,
    )
    .unwrap();
    let ka = omega * omega * a / G;
    assert!((ka - resonance_ka()).abs() < 1e-9, "ka = {ka}");
    let h = hemi(a);
    let b = h.radiation_damping(omega)[(0, 0)];
    assert!((c - b).abs() < 1e-9 * b);
    let dev = Device::single(&h, c, 0.0);
    let p = dev.respond(omega, 1.0).unwrap().power;
    let pmax = dev.power_max(omega, 1.0).unwrap().unwrap();
    assert!((p / pmax - 1.0).abs() < 1e-9);
}

#[test]
fn exercise_3_2_extra_mass_brings_resonance() {
    // a = 7 m: free resonance at T = 5.16 s (chapter); at T = 8 s a submerged mass is needed.
    let h = hemi(7.0);
    let ka = resonance_ka();
    let t_res = std::f64::consts::TAU / (ka * G / 7.0).sqrt();
    assert!((t_res - 5.16).abs() < 0.01, "free resonance {t_res} s");
    let omega = std::f64::consts::TAU / 8.0;
    let dev = Device::single(&h, 0.0, 0.0);
    let (m1, c) = dev.optimal_extra_mass(omega, 0, 0).unwrap();
    let m_a = h.mass() + h.added_mass(omega)[(0, 0)];
    let expected = h.hydrostatic_stiffness()[(0, 0)] / (omega * omega) - m_a;
    assert!(
        (m1 - expected).abs() < 1e-8 * expected,
        "m1 + A1 = {m1} vs {expected}"
    );
    let mut d = Device::single(&h, c, 0.0);
    d.extra_mass[(0, 0)] = m1;
    let p = d.respond(omega, 1.0).unwrap().power;
    let pmax = d.power_max(omega, 1.0).unwrap().unwrap();
    assert!((p / pmax - 1.0).abs() < 1e-9);
}

#[test]
fn irregular_power_is_the_sum_of_component_powers() {
    let h = hemi(5.0);
    let dev = Device::single(&h, 4e5, 0.0);
    let w = [0.5, 0.8, 1.1];
    let a = [0.3, 0.7, 0.2];
    let sea = WaveComponents {
        omega: w.to_vec(),
        amplitude: a.to_vec(),
        phase: vec![0.0; 3],
        delta_omega: vec![0.01; 3],
        heading: 0.0,
    };
    let total = dev.irregular_power(&sea).unwrap().power;
    let sum: f64 = w
        .iter()
        .zip(&a)
        .map(|(&w, &a)| dev.respond(w, a).unwrap().power)
        .sum();
    assert!((total - sum).abs() <= 1e-12 * sum);
    // Linearity: power scales with the square of the amplitudes.
    let mut sea2 = sea.clone();
    sea2.amplitude.iter_mut().for_each(|x| *x *= 3.0);
    let total2 = dev.irregular_power(&sea2).unwrap().power;
    assert!((total2 / total - 9.0).abs() < 1e-12);
    let (c, p) = dev.optimal_damping_irregular(&sea, 0).unwrap();
    for f in [0.9, 1.1] {
        let mut d = dev.clone();
        d.ptos[0].damping = c * f;
        assert!(d.irregular_power(&sea).unwrap().power < p);
    }
}

/// A two-DOF heave model (two bodies) built from simple, consistent numbers.
fn two_body() -> HydroData {
    let omega: Vec<f64> = (1..=300).map(|i| 0.01 * i as f64).collect();
    let m = |a: f64, b: f64, c: f64| DMatrix::from_row_slice(2, 2, &[a, b, b, c]);
    HydroData {
        bodies: vec![BodyInfo::named("float"), BodyInfo::named("spar")],
        dofs: vec![Dof::new(0, Mode::Heave), Dof::new(1, Mode::Heave)],
        added_mass: omega
            .iter()
            .map(|&w| m(1e5 + 2e4 / (1.0 + w), -1e4, 3e5))
            .collect(),
        radiation_damping: omega
            .iter()
            .map(|&w| {
                m(
                    5e4 * w * (-w).exp(),
                    -5e3 * w * (-w).exp(),
                    1e4 * w * (-w).exp(),
                )
            })
            .collect(),
        headings: vec![0.0],
        excitation: vec![omega
            .iter()
            .map(|&w| {
                DVector::from_vec(vec![
                    Complex64::new(3e5 * (-0.3 * w).exp(), 1e4 * w),
                    Complex64::new(5e4 * (-w).exp(), -2e3),
                ])
            })
            .collect()],
        omega,
        added_mass_infinite: None,
        added_mass_zero: None,
        hydrostatic_stiffness: m(3e5, 0.0, 5e4),
        mass: m(2e5, 0.0, 4e5),
        density: RHO,
        gravity: G,
        depth: Depth::Infinite,
        source: "synthetic two-body".into(),
    }
    .validated()
    .unwrap()
}

#[test]
fn relative_pto_optimum_beats_a_brute_force_search() {
    let data = two_body();
    let omega = 1.1;
    let mut dev = Device::new(&data);
    dev.ptos.push(LinearPto::between("pto", 2, 0, 1, 0.0, 0.0));
    let (c, k) = dev.optimal_reactive(omega, 0).unwrap();
    let power = |c: f64, k: f64| {
        let mut d = dev.clone();
        d.ptos[0].damping = c;
        d.ptos[0].stiffness = k;
        d.respond(omega, 1.0).unwrap().power
    };
    let p_opt = power(c, k);
    for i in -5..=5 {
        for j in -5..=5 {
            let p = power(
                c * (1.0 + 0.1 * i as f64),
                k + 0.1 * j as f64 * k.abs().max(1e4),
            );
            assert!(p <= p_opt * (1.0 + 1e-12), "({i},{j}): {p} > {p_opt}");
        }
    }
    // Fixed K = 0: the closed form against Brent on the power.
    let c0 = {
        let mut d = dev.clone();
        d.ptos[0].stiffness = 0.0;
        d.optimal_damping(omega, 0).unwrap()
    };
    let (lnc, _) = optim::brent_min(|x| -power(x.exp(), 0.0), 0.0, 30.0, 1e-10);
    assert!((lnc.exp() / c0 - 1.0).abs() < 1e-5, "{} vs {c0}", lnc.exp());
    // The optimum never exceeds the all-DOF bound.
    let pmax = dev.power_max(omega, 1.0).unwrap().unwrap();
    assert!(p_opt <= pmax * (1.0 + 1e-12));
}

#[test]
fn bad_input_is_an_error_not_a_panic() {
    let h = hemi(5.0);
    let dev = Device::single(&h, 1e5, 0.0);
    assert!(dev.respond(-1.0, 1.0).is_err());
    assert!(dev.respond(f64::NAN, 1.0).is_err());
    assert!(dev.respond(1.0, f64::NAN).is_err());
    let bad = Device::single(&h, -1.0, 0.0);
    assert!(bad.validate().is_err());
    let data = two_body();
    let dev = Device::single(&data, 1e5, 0.0);
    assert!(matches!(
        dev.respond(10.0, 1.0),
        Err(FreqError::OutsideData { .. })
    ));
}
