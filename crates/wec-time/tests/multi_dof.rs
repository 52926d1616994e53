//! Several DOFs (MODEL.md §6; (3.70), (3.74)–(3.77), (3.82)–(3.85)): coupled radiation
//! memory, a PTO on the relative motion, and a Coulomb element on the relative stroke.

mod common;

use common::Coupled;
use nalgebra::DMatrix;
use wec_time::{
    Averaging, CoulombElement, FitOptions, LinearPto, MemoryFunctions, MemoryOptions, Pto,
    RadiationMethod, Simulation, SimulationConfig, StateSpaceRadiation, WaveInput,
};
use wec_waves::components::{discretise, Discretisation};
use wec_waves::spectrum::PiersonMoskowitz;

#[test]
fn coupled_memory_functions_and_state_space() {
    let m = Coupled::new();
    let mem = MemoryFunctions::compute(&m, &MemoryOptions::default()).unwrap();
    assert_eq!(mem.active_pairs(), &[(0, 0), (0, 1), (1, 1)]);
    let ws: Vec<f64> = (0..100)
        .map(|i| m.hemi.omega_from_ka(0.1 * 50f64.powf(i as f64 / 99.0)))
        .collect();
    let e = mem.compare(&m, &ws, mem.diagnostics().suggested_window);
    assert!(e.added_mass_error < 0.01 && e.damping_error < 0.01, "{e:?}");
    // g_01 = 0.3 g_hemi exactly (linearity of (3.51)).
    let g00 = mem.samples(0, 0);
    let g01 = mem.samples(1, 0);
    for (a, b) in g00.iter().zip(&g01) {
        assert!((b - 0.3 * a).abs() <= 1e-12 * g00[0]);
    }
    let ss = StateSpaceRadiation::fit(&mem, &FitOptions::default()).unwrap();
    assert!(ss.stable && ss.fit_error < 2e-3, "{:?}", ss.fit_error);
    assert_eq!(ss.fits.len(), 3);
}

/// Time domain against frequency domain (3.74)–(3.77) for a PTO between the two DOFs plus a
/// damper on DOF 0, irregular sea, convolution and state space.
#[test]
fn relative_pto_power_matches_frequency_domain() {
    let m = Coupled::new();
    let mem = MemoryFunctions::compute(&m, &MemoryOptions::default()).unwrap();
    let pm = PiersonMoskowitz::new(2.0, 9.0).unwrap();
    let wave = WaveInput::Components(discretise(&pm, &Discretisation::chapter(), 5));
    let c = m.hemi.c_star_scale();
    let rel = LinearPto::relative(2, 0, 1, c, 0.2 * m.hemi.stiffness()).unwrap();
    let pto = LinearPto::new(
        &rel.damping + DMatrix::from_row_slice(2, 2, &[0.5 * c, 0.0, 0.0, 0.0]),
        rel.stiffness.clone(),
    )
    .unwrap();
    for method in [RadiationMethod::Convolution, RadiationMethod::StateSpace] {
        let cfg = SimulationConfig {
            duration: 3600.0,
            radiation: method,
            ..Default::default()
        };
        let sim = Simulation::with_memory(&m, &mem, &wave, &cfg).unwrap();
        let r = sim.run(&pto).unwrap();
        let s = &r.summary;
        let fd = s.frequency_domain_power.unwrap();
        let e = s.mean_pto_power / fd - 1.0;
        let bal = s.mean_absorbed_power / s.mean_pto_power - 1.0;
        eprintln!(
            "{method:?}: P = {:.6e}, (3.77) = {fd:.6e}, error {e:+.2e}, balance {bal:+.2e}",
            s.mean_pto_power
        );
        assert!(e.abs() < 0.01, "{method:?}: {e}");
        assert!(bal.abs() < 5e-3, "{bal}");
        assert_eq!(r.series.dof_labels, ["float_heave", "spar_heave"]);
    }
}

/// A Coulomb element on the relative stroke ξ0 − ξ1 (d = [1, −1]): while held, the relative
/// velocity is zero (to rounding) and the relative position constant, while both bodies keep
/// moving together; the energy balances.
#[test]
fn relative_coulomb_holds_the_relative_stroke() {
    struct RelCoulomb(f64);
    impl Pto for RelCoulomb {
        fn n_dofs(&self) -> usize {
            2
        }
        fn describe(&self) -> String {
            "relative Coulomb".into()
        }
        fn smooth_force(&self, _t: f64, _x: &[f64], _v: &[f64], _z: &[f64], f: &mut [f64]) {
            f.iter_mut().for_each(|q| *q = 0.0);
        }
        fn coulomb(&self) -> Option<CoulombElement> {
            Some(CoulombElement {
                direction: vec![1.0, -1.0],
                release_factor: 2.0,
            })
        }
        fn coulomb_level(&self, _t: f64, _z: &[f64]) -> f64 {
            self.0
        }
    }
    let m = Coupled::new();
    let mem = MemoryFunctions::compute(&m, &MemoryOptions::default()).unwrap();
    let wave = WaveInput::regular(1.0, 0.8, 0.0);
    let cfg = SimulationConfig {
        duration: 300.0,
        averaging: Averaging::From(100.0),
        ..Default::default()
    };
    let sim = Simulation::with_memory(&m, &mem, &wave, &cfg).unwrap();
    let r = sim.run(&RelCoulomb(4.0e4)).unwrap();
    let ts = &r.series;
    let mut held_pairs = 0;
    let mut moved_while_held = 0.0f64;
    for q in 1..ts.len() {
        let u = ts.velocity[0][q] - ts.velocity[1][q];
        if ts.held[q] {
            assert!(
                u.abs() < 1e-12,
                "relative velocity {u} while held at t = {}",
                ts.time[q]
            );
            if ts.held[q - 1] {
                held_pairs += 1;
                let dr = (ts.position[0][q] - ts.position[1][q])
                    - (ts.position[0][q - 1] - ts.position[1][q - 1]);
                assert!(dr.abs() < 1e-12, "relative stroke moved by {dr} while held");
                moved_while_held =
                    moved_while_held.max((ts.position[0][q] - ts.position[0][q - 1]).abs());
            }
        }
    }
    assert!(held_pairs > 50, "{held_pairs}");
    assert!(
        moved_while_held > 1e-3,
        "the bodies should move together while held"
    );
    // Energy: ∫(P_abs − P_PTO) dt over the window equals the change of kinetic energy
    // ½ ξ'ᵀ M ξ' (3.28–3.29).
    let s = &r.summary;
    let ke = |q: usize| {
        0.5 * (m.mass[0] * ts.velocity[0][q].powi(2) + m.mass[1] * ts.velocity[1][q].powi(2))
    };
    let q0 = ts
        .time
        .iter()
        .position(|&t| t >= s.averaging_start - 1e-9)
        .unwrap();
    let q1 = ts.len() - 1;
    let span = s.averaging_end - s.averaging_start;
    let lhs = (s.mean_absorbed_power - s.mean_pto_power) * span;
    let dke = ke(q1) - ke(q0);
    let e_pto = s.mean_pto_power * span;
    eprintln!("∫(P_abs − P_PTO) = {lhs:.6e} J, ΔKE = {dke:.6e} J, ∫P_PTO = {e_pto:.6e} J");
    assert!((lhs - dke).abs() < 1e-3 * e_pto, "{lhs} vs {dke}");
}
