//! Multi-body frequency domain (MODEL.md §6, (3.68)–(3.77)) on the real RM3 WAMIT data and
//! on the analytic hemisphere.

use std::f64::consts::PI;
use std::path::Path;
use std::sync::Arc;

use num_complex::Complex64;
use wec_freq::multibody::{
    without_body_coupling, Assembly, AssemblyBuilder, BodyMass, BodySpec, MultiBody,
};
use wec_freq::Device;
use wec_hydro::wamit::read_wamit;
use wec_hydro::{Hemisphere, HydroData, Hydrodynamics, Mode};

fn rm3_data() -> HydroData {
    read_wamit(&Path::new(env!("CARGO_MANIFEST_DIR")).join("../../data/rm3/rm3")).unwrap()
}

/// The RM3 set-up: both bodies free in heave only, masses ρV (WAMIT's .mmx), PTO damping
/// 1.2e6 N s/m between float and spar.
fn rm3(coupling: bool) -> MultiBody {
    let mut b = AssemblyBuilder::new();
    let s = b.data_source(rm3_data());
    b.body(BodySpec::new("float", s, 0, &[Mode::Heave]))
        .body(BodySpec::new("spar", s, 1, &[Mode::Heave]))
        .coupling(coupling);
    let a = b.build().unwrap();
    let pto = a
        .relative_pto("pto", "float", "spar", Mode::Heave, 1.2e6, 0.0)
        .unwrap();
    let mut m = MultiBody::new(a);
    m.ptos.push(pto);
    m
}

#[test]
fn rm3_regular_wave_numbers_with_and_without_coupling() {
    let w = 2.0 * PI / 8.0;
    for coupling in [true, false] {
        let sys = rm3(coupling);
        let r = sys.device().respond(w, 1.25).unwrap();
        println!(
            "coupling {coupling}: |X_float| {:.4} m, |X_spar| {:.4} m, |rel| {:.4} m, P {:.1} kW",
            r.displacement[0].norm(),
            r.displacement[1].norm(),
            r.ptos[0].displacement.norm(),
            r.power / 1e3
        );
    }
}

/// The assembly reproduces the chapter's two-body equations (3.74)–(3.75) written out with
/// the coefficients of the data.
#[test]
fn two_body_equations_written_out() {
    let d = rm3_data();
    let sys = rm3(true);
    let (c, k) = (1.2e6, 0.0);
    let (rho, g) = (1000.0, 9.81);
    for &w in &[0.4, 0.785, 1.3, 2.0] {
        let idx = |i| [2usize, 8][i];
        let a = d.added_mass(w);
        let b = d.radiation_damping(w);
        let fe = d.excitation(w, 0.0);
        let (a11, a22, a12, a21) = (a[(2, 2)], a[(8, 8)], a[(2, 8)], a[(8, 2)]);
        let (b11, b22, b12, b21) = (b[(2, 2)], b[(8, 8)], b[(2, 8)], b[(8, 2)]);
        let m1 = rho * 725.8333;
        let m2 = rho * 886.6873;
        let (s1, s2) = (
            d.hydrostatic_stiffness[(2, 2)] / (rho * g),
            d.hydrostatic_stiffness[(8, 8)] / (rho * g),
        );
        let cplx = Complex64::new;
        let z11 = cplx(-w * w * (m1 + a11) + rho * g * s1 + k, w * (b11 + c));
        let z12 = cplx(-w * w * a12 - k, w * (b12 - c));
        let z21 = cplx(-w * w * a21 - k, w * (b21 - c));
        let z22 = cplx(-w * w * (m2 + a22) + rho * g * s2 + k, w * (b22 + c));
        let det = z11 * z22 - z12 * z21;
        let x1 = (fe[idx(0)] * z22 - z12 * fe[idx(1)]) / det;
        let x2 = (z11 * fe[idx(1)] - z21 * fe[idx(0)]) / det;
        let r = sys.device().respond(w, 1.0).unwrap();
        let rel = ((r.displacement[0] - x1).norm() + (r.displacement[1] - x2).norm()) / x1.norm();
        assert!(rel < 1e-6, "omega {w}: {rel}");
        // Power (3.77).
        let p = 0.5 * c * w * w * (x1 - x2).norm_sqr();
        assert!((r.ptos[0].power - p).abs() < 1e-6 * p);
    }
}

/// Energy balance of the linear system: the power the waves deliver, ½ Re(U^H F_e), is the
/// PTO power plus the radiated power ½ U^H B U. Exact for reciprocal coefficients
/// (A = Aᵀ: an antisymmetric part of A would do work), so the RM3 data are symmetrised here;
/// with the raw data the imbalance is of the order of their asymmetry (~1e-4).
#[test]
fn energy_balance_with_and_without_coupling() {
    let mut d = rm3_data().select_dofs(|dof| dof.mode == Mode::Heave);
    let sym = |m: &nalgebra::DMatrix<f64>| (m + m.transpose()) * 0.5;
    d.added_mass = d.added_mass.iter().map(sym).collect();
    d.radiation_damping = d.radiation_damping.iter().map(sym).collect();
    for coupling in [true, false] {
        let mut b = AssemblyBuilder::new();
        let s = b.data_source(d.clone());
        b.body(BodySpec::new("float", s, 0, &[Mode::Heave]))
            .body(BodySpec::new("spar", s, 1, &[Mode::Heave]))
            .coupling(coupling);
        let a = b.build().unwrap();
        let pto = a
            .relative_pto("pto", "float", "spar", Mode::Heave, 1.2e6, 0.0)
            .unwrap();
        let mut sys = MultiBody::new(a);
        sys.ptos.push(pto);
        let dev = sys.device();
        for &w in &[0.3, 0.6, 0.785, 1.1, 1.7] {
            let r = dev.respond(w, 1.0).unwrap();
            let b = sys.assembly.radiation_damping(w);
            let u = &r.velocity;
            let delivered: f64 = 0.5
                * u.iter()
                    .zip(r.excitation.iter())
                    .map(|(u, f)| (u.conj() * f).re)
                    .sum::<f64>();
            let mut radiated = 0.0;
            for i in 0..2 {
                for j in 0..2 {
                    radiated += 0.5 * (u[i].conj() * u[j] * b[(i, j)]).re;
                }
            }
            let bal = (delivered - radiated - r.power).abs() / delivered.abs().max(r.power);
            assert!(bal < 1e-9, "coupling {coupling}, omega {w}: {bal}");
        }
    }
}

#[test]
fn dropping_coupling_equals_the_hydrodata_transform() {
    let d = rm3_data().select_dofs(|dof| dof.mode == Mode::Heave);
    let dec = without_body_coupling(&d);
    assert_eq!(dec.added_mass[50][(0, 1)], 0.0);
    assert_eq!(dec.radiation_damping[50][(1, 0)], 0.0);
    assert_eq!(dec.added_mass_infinite.as_ref().unwrap()[(0, 1)], 0.0);
    let mut b = AssemblyBuilder::new();
    let s = b.data_source(dec);
    b.body(BodySpec::new("float", s, 0, &[Mode::Heave]))
        .body(BodySpec::new("spar", s, 1, &[Mode::Heave]));
    let via_data = b.build().unwrap();
    let via_switch: Assembly = rm3(false).assembly;
    for &w in &[0.5, 1.0, 1.5] {
        assert_eq!(via_data.added_mass(w), via_switch.added_mass(w));
        assert_eq!(
            via_data.radiation_damping(w),
            via_switch.radiation_damping(w)
        );
        assert_eq!(via_data.excitation(w, 0.0), via_switch.excitation(w, 0.0));
    }
    assert_eq!(
        via_data.added_mass_infinite(),
        via_switch.added_mass_infinite()
    );
    // The coupled model does have the off-diagonal blocks.
    let coupled = rm3(true).assembly;
    assert!(coupled.added_mass(1.0)[(0, 1)].abs() > 1e3);
}

/// The damping the Thévenin optimum gives at a frequency is a maximum of the PTO power.
#[test]
fn optimal_relative_damping_is_a_maximum() {
    let w = 2.0 * PI / 8.0;
    let mut sys = rm3(true);
    let c = sys.device().optimal_damping(w, 0).unwrap();
    let p = |c: f64, sys: &mut MultiBody| {
        sys.ptos[0].damping = c;
        sys.device().respond(w, 1.25).unwrap().power
    };
    let p0 = p(c, &mut sys);
    assert!(p(c * 1.02, &mut sys) < p0 && p(c / 1.02, &mut sys) < p0);
    println!(
        "RM3 optimal relative damping at T = 8 s: {c:.4e} N s/m, P = {:.1} kW",
        p0 / 1e3
    );
}

/// One body from the hemisphere through the assembly gives exactly the single-body device.
#[test]
fn one_body_assembly_is_exactly_the_single_body_device() {
    let h = Hemisphere::new(5.0, 1025.0, 9.81).unwrap();
    let mut b = AssemblyBuilder::new();
    let s = b.source(Arc::new(h.clone()));
    b.body(BodySpec::new("buoy", s, 0, &[Mode::Heave]));
    let a = b.build().unwrap();
    let pto = a.ground_pto("pto", "buoy", Mode::Heave, 4e4, 0.0).unwrap();
    let mut sys = MultiBody::new(a);
    sys.ptos.push(pto);
    let single = Device::single(&h, 4e4, 0.0);
    for &w in &[0.5, 0.9, 1.4] {
        let r1 = sys.device().respond(w, 1.0).unwrap();
        let r0 = single.respond(w, 1.0).unwrap();
        assert_eq!(r1.displacement, r0.displacement);
        assert_eq!(r1.power, r0.power);
    }
}

#[test]
fn bad_assemblies_are_clear_errors() {
    let d = rm3_data();
    let build = |spec: BodySpec| {
        let mut b = AssemblyBuilder::new();
        let s = b.data_source(d.clone());
        let mut spec = spec;
        spec.source = s;
        b.body(spec);
        b.build().map(|_| ()).unwrap_err().to_string()
    };
    // A rotation with only a scalar mass: singular mass matrix.
    let mut s = BodySpec::new("float", 0, 0, &[Mode::Heave, Mode::Pitch]);
    s.mass = BodyMass::Scalar(7.26e5);
    let e = build(s);
    assert!(e.contains("float") && e.contains("singular"), "{e}");
    let mut s = BodySpec::new("float", 0, 0, &[Mode::Heave]);
    s.mass = BodyMass::Scalar(0.0);
    assert!(build(s).contains("singular"));
    // Body 3 of a two-body source.
    let e = build(BodySpec::new("x", 0, 2, &[Mode::Heave]));
    assert!(e.contains("2 bodies"), "{e}");
    // PTO to an unknown body.
    let a = rm3(true).assembly;
    let e = a
        .relative_pto("p", "float", "buoy", Mode::Heave, 1.0, 0.0)
        .unwrap_err()
        .to_string();
    assert!(e.contains("no body named 'buoy'"), "{e}");
    let e = a
        .relative_pto("p", "float", "spar", Mode::Surge, 1.0, 0.0)
        .unwrap_err()
        .to_string();
    assert!(e.contains("not free in surge"), "{e}");
}
