//! Divergence detection (issue 11, reproducer 2; solver docs "Divergence detection"): unstable
//! models stop with `TimeError::Diverged` naming the step, the energy and the likely cause,
//! while stable runs — including reactive control at the optimum — stay below the bound
//! without using its margin.

use wec_hydro::hemisphere::Hemisphere;
use wec_hydro::Hydrodynamics;
use wec_time::{
    LinearPto, MemoryFunctions, MemoryOptions, Simulation, SimulationConfig, TimeError, WaveInput,
};

const RHO: f64 = 1025.0;
const G: f64 = 9.81;

fn hemisphere() -> (Hemisphere, MemoryFunctions) {
    let h = Hemisphere::new(5.0, RHO, G).unwrap();
    let mem = MemoryFunctions::compute(&h, &MemoryOptions::default()).unwrap();
    (h, mem)
}

fn regular_sim(h: &Hemisphere, mem: &MemoryFunctions, period: f64) -> Simulation {
    let w = std::f64::consts::TAU / period;
    let cfg = SimulationConfig {
        duration: 600.0,
        ..Default::default()
    };
    Simulation::with_memory(h, mem, &WaveInput::regular(1.0, w, 0.0), &cfg).unwrap()
}

/// For one heaving axisymmetric body in deep water the bound ⅛|F|²/B is the chapter's
/// P_max = ρg³A²/(4ω³) (3.37, 3.41–3.42; Haskind's relation in the analytic data).
#[test]
fn wave_power_bound_of_the_hemisphere_is_the_deep_water_maximum() {
    let (h, mem) = hemisphere();
    for period in [6.0, 9.0, 12.0] {
        let sim = regular_sim(&h, &mem, period);
        let w = std::f64::consts::TAU / period;
        let p_max = RHO * G.powi(3) / (4.0 * w.powi(3));
        let rel = sim.wave_power_bound() / p_max - 1.0;
        // Hulme's tabulated A*, B* and the Haskind-derived excitation agree to ~1e-3.
        eprintln!("T = {period} s: bound / P_max - 1 = {rel:e}");
        assert!(rel.abs() < 5e-3, "T = {period} s: {rel:e}");
    }
}

#[test]
fn negative_total_stiffness_stops_early_naming_the_cause() {
    let (h, mem) = hemisphere();
    let sim = regular_sim(&h, &mem, 9.0);
    // The reproducer of issue 11: K_h = ρgπa² ≈ 7.9e5 N/m, PTO spring −1e6 N/m.
    let err = sim.run(&LinearPto::single(1e5, -1e6).unwrap()).unwrap_err();
    let TimeError::Diverged {
        step,
        t,
        energy,
        bound,
        margin,
        displacement,
        ref cause,
        ..
    } = err
    else {
        panic!("expected Diverged, got {err}")
    };
    assert!(energy > margin * bound && bound > 0.0);
    assert!(step > 0 && (t - step as f64 * 0.1).abs() < 1e-9);
    // Stopped while the numbers still mean something (today's run reached 3e150 m).
    assert!(displacement.abs() < 1e3, "{displacement}");
    let k_total = h.stiffness() - 1e6;
    assert!(cause.contains("negative eigenvalue"), "{cause}");
    assert!(
        cause.contains(&format!("{k_total:.4e}")),
        "{cause} should give {k_total:.4e}"
    );
    let msg = err.to_string();
    eprintln!("{msg}");
    assert!(msg.contains(&format!("step {step}")), "{msg}");
}

#[test]
fn negative_damping_names_the_energy_supplied_by_the_pto() {
    let (h, mem) = hemisphere();
    let sim = regular_sim(&h, &mem, 9.0);
    // C = −3 B(ω): total damping negative, the PTO feeds the motion.
    let w = std::f64::consts::TAU / 9.0;
    let b = h.radiation_damping(w)[(0, 0)];
    let err = sim
        .run(
            &LinearPto::new(
                nalgebra::DMatrix::from_element(1, 1, -3.0 * b),
                nalgebra::DMatrix::zeros(1, 1),
            )
            .unwrap(),
        )
        .unwrap_err();
    match err {
        TimeError::Diverged { ref cause, .. } => {
            assert!(cause.contains("the PTO has supplied"), "{cause}")
        }
        e => panic!("expected Diverged, got {e}"),
    }
}

/// Optimal reactive control (C = B(ω), K = ω²(m + A(ω)) − K_h < 0 at T = 12 s) is the most
/// energetic stable case: the mechanical energy stays below the bound E(0) + P_max (t + T)
/// with no margin at all, and the run is not stopped.
#[test]
fn optimal_reactive_control_stays_below_the_bound_without_margin() {
    let (h, mem) = hemisphere();
    let period = 12.0;
    let w = std::f64::consts::TAU / period;
    let cfg = SimulationConfig {
        duration: 600.0,
        ramp: Some(30.0),
        ..Default::default()
    };
    let sim = Simulation::with_memory(&h, &mem, &WaveInput::regular(1.0, w, 0.0), &cfg).unwrap();
    let b = h.radiation_damping(w)[(0, 0)];
    let a = h.added_mass(w)[(0, 0)];
    let k = w * w * (h.mass() + a) - h.stiffness();
    assert!(k < 0.0);
    let r = sim.run(&LinearPto::single(b, k).unwrap()).unwrap();
    // Near P_max (3.37).
    let p_max = sim.wave_power_bound();
    assert!(r.summary.mean_pto_power > 0.9 * p_max);
    let m_eff = h.mass() + mem.added_mass_infinite()[(0, 0)];
    let offset = sim.memory_window() + period;
    let ts = &r.series;
    let mut worst = 0.0f64;
    for q in 0..ts.len() {
        let (x, v) = (ts.position[0][q], ts.velocity[0][q]);
        let e = 0.5 * (m_eff * v * v + ((h.stiffness() + k) * x * x).max(0.0));
        worst = worst.max(e / (p_max * (ts.time[q] + offset)));
    }
    eprintln!("max E / bound = {worst:.3}");
    assert!(worst < 1.0, "E / bound reached {worst}");
}
