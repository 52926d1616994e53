//! The hydraulic PTO in the solver: exact holding, machine-law options, losses and fluid
//! inertia, energy bookkeeping and run-time errors (MODEL.md §7; (3.88)–(3.94)).

use wec_hydro::hemisphere::Hemisphere;
use wec_time::hydraulic::{
    run_hydraulic, run_once, HydraulicConfig, HydraulicError, HydraulicPto, MachineLaw,
    ThermalOptions,
};
use wec_time::{
    Averaging, MemoryFunctions, MemoryOptions, Pto, Simulation, SimulationConfig, TimeError,
    WaveInput,
};
use wec_waves::{discretise, Discretisation, PiersonMoskowitz};

fn setup(wave: &WaveInput, duration: f64, record_every: usize) -> Simulation {
    let h = Hemisphere::new(5.0, 1025.0, 9.81).unwrap();
    let m = MemoryFunctions::compute(&h, &MemoryOptions::default()).unwrap();
    let cfg = SimulationConfig {
        duration,
        averaging: Averaging::From(0.0),
        record_every,
        ..Default::default()
    };
    Simulation::with_memory(&h, &m, wave, &cfg).unwrap()
}

fn regular() -> WaveInput {
    WaveInput::regular(0.667, 2.0 * std::f64::consts::PI / 9.0, 0.0)
}

/// While held the buoy does not move at all (bit-identical position), the valves are closed
/// and the gas drains through the machine, so Φ = Sc (p1 − p2) falls; the buoy is released
/// only when |f_h| > R Φ.
#[test]
fn held_buoy_is_exactly_still_while_the_pressure_falls() {
    let sim = setup(&regular(), 900.0, 1);
    let cfg = HydraulicConfig::chapter_3_7_6(7.7e-6, 16.0, 3.45).unwrap();
    let acc = cfg.accumulators;
    let st = acc.state_at(56e5, 300.0, 300.0).unwrap();
    let pto = HydraulicPto::from_state(cfg, &st).unwrap();
    let res = sim.run(&pto).unwrap();
    let ts = &res.series;
    let iphi = ts
        .pto_output_names
        .iter()
        .position(|n| n == "coulomb_force_N")
        .unwrap();
    let (mut held_pairs, mut falls) = (0, 0);
    for k in 1..ts.len() {
        if ts.held[k] && ts.held[k - 1] {
            held_pairs += 1;
            assert_eq!(
                ts.position[0][k],
                ts.position[0][k - 1],
                "creep at t = {}",
                ts.time[k]
            );
            assert_eq!(ts.velocity[0][k], 0.0);
            if ts.pto_outputs[iphi][k] < ts.pto_outputs[iphi][k - 1] {
                falls += 1;
            }
            // Gas volume grows by the machine flow only (valves closed): V1' = q_m > 0.
            assert!(ts.pto_states[0][k] > ts.pto_states[0][k - 1]);
            // Holding force within R Φ.
            let fh = -ts.pto_force[0][k];
            assert!(fh.abs() <= 16.0 * ts.pto_outputs[iphi][k] * (1.0 + 1e-9));
        }
    }
    assert!(held_pairs > 1000, "{held_pairs}");
    assert_eq!(falls, held_pairs);
    assert!(res.summary.held_fraction > 0.3);
}

/// Energy: P̄ = P̄_m + P̄_loss + ΔU/Δt for every machine law, with losses and fluid inertia;
/// and the solver's own PTO power equals the PTO's absorbed-energy state.
#[test]
fn energy_balance_for_every_option() {
    let sim = setup(&regular(), 1200.0, 12000);
    let base = HydraulicConfig::chapter_3_7_6(0.86e-6, 1.0, 3.45).unwrap();
    let cases = [
        ("controlled", base),
        (
            "pelton",
            base.with_machine(MachineLaw::pelton_from_nozzle(2.2e-4, 0.9, 1000.0).unwrap())
                .unwrap(),
        ),
        (
            "motor",
            base.with_machine(MachineLaw::Motor {
                displacement: 1.0e-5,
                speed: 100.0,
            })
            .unwrap(),
        ),
        ("losses", base.with_losses(2.0e8, 0.0).unwrap()),
        ("inertia", base.with_losses(0.0, 5.0e4).unwrap()),
        ("latching R = 4", base.with_latching(4.0).unwrap()),
    ];
    for (name, cfg) in cases {
        let run = run_hydraulic(&sim, &cfg, 0, 1, &ThermalOptions::default())
            .unwrap_or_else(|e| panic!("{name}: {e}"));
        let s = &run.summary;
        println!(
            "{name}: P = {:.2} kW, Pm = {:.2} kW, loss = {:.3} kW, p1 = {:.1} bar, balance {:.1e}",
            s.mean_power / 1e3,
            s.machine_power / 1e3,
            s.loss_power / 1e3,
            s.p1_mean / 1e5,
            s.energy_balance_error
        );
        assert!(
            s.energy_balance_error.abs() < 1e-3,
            "{name}: {}",
            s.energy_balance_error
        );
        let solver = run.result.summary.mean_pto_power;
        assert!(
            (solver - s.mean_power).abs() < 1e-4 * s.mean_power,
            "{name}: solver {solver} vs PTO {}",
            s.mean_power
        );
        if name == "losses" {
            assert!(s.loss_power > 0.0);
        } else {
            assert_eq!(s.loss_power, 0.0);
        }
    }
}

/// The fluid inertia of (3.88) is an added mass I Sc² on the moving buoy.
#[test]
fn fluid_inertia_is_an_added_mass() {
    let cfg = HydraulicConfig::chapter_3_7_5()
        .with_losses(0.0, 3.0e6)
        .unwrap();
    let st = cfg.accumulators.state_at(100e5, 300.0, 300.0).unwrap();
    let pto = HydraulicPto::from_state(cfg, &st).unwrap();
    let m = pto.added_mass().unwrap();
    assert!((m[(0, 0)] - 3.0e6 * 0.01767f64.powi(2)).abs() < 1e-9);
    let none = HydraulicPto::from_state(HydraulicConfig::chapter_3_7_5(), &st).unwrap();
    assert!(none.added_mass().is_none());
}

/// A gas volume that holds the gas at the start but not at the pressures a rough sea drives
/// stops the run with an error naming the gas volume, the pressure and the limit.
#[test]
fn gas_volume_too_small_for_the_pressures_reached() {
    let s = PiersonMoskowitz::new(4.0, 11.0).unwrap();
    let w = WaveInput::Components(discretise(&s, &Discretisation::chapter(), 1));
    let sim = setup(&w, 1800.0, 18000);
    let cfg = HydraulicConfig::new(0.01767, 150.0, 30.0, 0.2, 0.6e-6).unwrap();
    let e = run_hydraulic(&sim, &cfg, 0, 1, &ThermalOptions::default()).unwrap_err();
    let msg = e.to_string();
    println!("{msg}");
    assert!(
        matches!(e, HydraulicError::Time(TimeError::PtoState { .. })),
        "{e:?}"
    );
    assert!(
        msg.contains("gas-volume = 0.2") && msg.contains("1000 bar"),
        "{msg}"
    );
    // Upfront: a volume that cannot hold the gas below the limit at all.
    let e = HydraulicConfig::new(0.01767, 150.0, 30.0, 0.15, 0.6e-6).unwrap_err();
    assert!(
        matches!(e, HydraulicError::GasVolumeTooSmall { .. }),
        "{e:?}"
    );
    // A start outside (0, V0).
    let cfg = HydraulicConfig::chapter_3_7_5();
    let st = cfg.accumulators.state_at(100e5, 300.0, 300.0).unwrap();
    let charge = cfg.accumulators.charge_for(&st);
    assert!(HydraulicPto::new(cfg, charge, 6.0).is_err());
    assert!(HydraulicPto::new(cfg, charge, -1.0).is_err());
}

/// The same run twice gives bit-identical results.
#[test]
fn runs_are_reproducible() {
    let sim = setup(&regular(), 600.0, 6000);
    let cfg = HydraulicConfig::chapter_3_7_6(2e-6, 4.0, 3.45).unwrap();
    let st = cfg.accumulators.state_at(60e5, 300.0, 300.0).unwrap();
    let pto = HydraulicPto::from_state(cfg, &st).unwrap();
    let (a, _) = run_once(&sim, &pto).unwrap();
    let (b, _) = run_once(&sim, &pto).unwrap();
    assert_eq!(a, b);
}

/// The pressures are integrated as states from dp/p = −γ dV/V: after a 2-hour irregular run
/// they still lie on the isentropes p_i v_i^γ = Θ_i of the charge, to the integration error
/// (fourth order: halving dt divides the drift by about 16).
#[test]
fn pressure_states_stay_on_the_isentropes() {
    let s = PiersonMoskowitz::new(1.5, 11.0).unwrap();
    let w = WaveInput::Components(discretise(&s, &Discretisation::chapter(), 2));
    let h = Hemisphere::new(5.0, 1025.0, 9.81).unwrap();
    let m = MemoryFunctions::compute(&h, &MemoryOptions::default()).unwrap();
    let cfg = HydraulicConfig::chapter_3_7_5();
    let st = cfg.accumulators.state_at(110e5, 300.0, 300.0).unwrap();
    let pto = HydraulicPto::from_state(cfg, &st).unwrap();
    assert!(pto.isentrope_drift(&pto.initial_state()) < 1e-15);
    let drift: Vec<f64> = [0.1, 0.05]
        .iter()
        .map(|&dt| {
            let c = SimulationConfig {
                dt,
                duration: 7200.0,
                averaging: Averaging::From(0.0),
                record_every: 1_000_000,
                ..Default::default()
            };
            let sim = Simulation::with_memory(&h, &m, &w, &c).unwrap();
            pto.isentrope_drift(&sim.run(&pto).unwrap().final_pto_state)
        })
        .collect();
    println!(
        "isentrope drift after 2 h at dt = 0.1, 0.05 s: {:.2e}, {:.2e}",
        drift[0], drift[1]
    );
    assert!(drift[0] < 1e-5, "{drift:?}");
    assert!(drift[1] < drift[0] / 8.0, "{drift:?}");
}
