//! Bad input gives clear errors or warnings (issue 3, "Done when"), and the CSV output.

mod common;

use wec_hydro::hemisphere::Hemisphere;
use wec_time::{
    CoulombPto, LinearPto, MemoryFunctions, MemoryOptions, Simulation, SimulationConfig, TimeError,
    WarningKind, WaveInput,
};

fn setup() -> (Hemisphere, MemoryFunctions) {
    let h = Hemisphere::new(5.0, 1025.0, 9.81).unwrap();
    let m = MemoryFunctions::compute(&h, &MemoryOptions::default()).unwrap();
    (h, m)
}

fn err(cfg: &SimulationConfig, wave: &WaveInput) -> String {
    let (h, m) = setup();
    match Simulation::with_memory(&h, &m, wave, cfg) {
        Ok(_) => panic!("expected an error for {cfg:?}"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn bad_time_steps_and_durations_are_refused() {
    let wave = WaveInput::regular(1.0, 1.0, 0.0);
    for dt in [0.0, -0.1, f64::NAN, f64::INFINITY] {
        let e = err(
            &SimulationConfig {
                dt,
                ..Default::default()
            },
            &wave,
        );
        assert!(e.starts_with("dt = ") && e.contains("> 0"), "{e}");
    }
    let e = err(
        &SimulationConfig {
            duration: f64::NAN,
            ..Default::default()
        },
        &wave,
    );
    assert!(e.contains("duration = NaN"), "{e}");
    // Shorter than the memory window (16.5 s suggested here).
    let e = err(
        &SimulationConfig {
            duration: 10.0,
            ..Default::default()
        },
        &wave,
    );
    assert!(
        e.contains("duration = 10") && e.contains("memory window 16.5 s"),
        "{e}"
    );
    let e = err(
        &SimulationConfig {
            duration: 10.0,
            memory_window: Some(12.0),
            ..Default::default()
        },
        &wave,
    );
    assert!(e.contains("memory window 12 s"), "{e}");
}

/// dt too coarse for the shortest wave period present: refused when ω dt > 1 (fewer than
/// 2π steps per period), a warning when ω dt > 0.5.
#[test]
fn coarse_time_step_is_refused_or_warned() {
    let (h, m) = setup();
    let wave = WaveInput::regular(1.0, 2.5, 0.0);
    let e = err(
        &SimulationConfig {
            dt: 0.5,
            ..Default::default()
        },
        &wave,
    );
    assert!(
        e.contains("dt = 0.5") && e.contains("shortest wave period present is 2.513 s"),
        "{e}"
    );
    let sim = Simulation::with_memory(
        &h,
        &m,
        &wave,
        &SimulationConfig {
            dt: 0.3,
            ..Default::default()
        },
    )
    .unwrap();
    assert!(
        sim.warnings()
            .iter()
            .any(|w| w.kind == WarningKind::CoarseStep),
        "{:?}",
        sim.warnings()
    );
    let sim = Simulation::with_memory(&h, &m, &wave, &SimulationConfig::default()).unwrap();
    assert!(sim.warnings().is_empty(), "{:?}", sim.warnings());
}

#[test]
fn nan_inputs_are_refused() {
    let (h, m) = setup();
    let cfg = SimulationConfig::default();
    for wave in [
        WaveInput::regular(f64::NAN, 1.0, 0.0),
        WaveInput::regular(1.0, f64::NAN, 0.0),
        WaveInput::regular(1.0, 1.0, f64::NAN),
        WaveInput::regular(1.0, -1.0, 0.0),
    ] {
        let e = Simulation::with_memory(&h, &m, &wave, &cfg).unwrap_err();
        assert!(matches!(e, TimeError::OutOfRange { .. }), "{e}");
    }
    let wave = WaveInput::regular(1.0, 1.0, 0.0);
    let e = Simulation::with_memory(
        &h,
        &m,
        &wave,
        &SimulationConfig {
            initial_position: Some(vec![f64::NAN]),
            ..Default::default()
        },
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("initial_position[0] = NaN"), "{e}");
    let e = Simulation::with_memory(
        &h,
        &m,
        &wave,
        &SimulationConfig {
            ramp: Some(f64::NAN),
            ..Default::default()
        },
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("ramp = NaN"), "{e}");
    // A PTO for the wrong number of DOFs.
    let sim = Simulation::with_memory(&h, &m, &wave, &cfg).unwrap();
    let e = sim
        .run(&LinearPto::diagonal(&[1.0, 1.0], &[0.0, 0.0]).unwrap())
        .unwrap_err();
    assert!(e.to_string().contains("2 DOFs"), "{e}");
    // Memory options.
    let bad = MemoryOptions {
        horizon: f64::NAN,
        ..Default::default()
    };
    assert!(MemoryFunctions::compute(&h, &bad)
        .unwrap_err()
        .to_string()
        .contains("horizon"));
}

#[test]
fn short_memory_window_warns_with_numbers() {
    let (h, m) = setup();
    let cfg = SimulationConfig {
        memory_window: Some(5.0),
        ..Default::default()
    };
    let sim = Simulation::with_memory(&h, &m, &WaveInput::regular(1.0, 1.0, 0.0), &cfg).unwrap();
    let w = sim
        .warnings()
        .iter()
        .find(|w| w.kind == WarningKind::WindowShort)
        .unwrap();
    assert!(
        w.message.contains("5 s") && w.message.contains("16.5 s"),
        "{w}"
    );
}

#[test]
fn csv_has_units_in_column_names_and_one_row_per_sample() {
    let (h, m) = setup();
    let cfg = SimulationConfig {
        duration: 30.0,
        record_every: 10,
        ..Default::default()
    };
    let sim = Simulation::with_memory(&h, &m, &WaveInput::regular(1.0, 1.0, 0.0), &cfg).unwrap();
    let r = sim.run(&CoulombPto::single(1e5, 1.0).unwrap()).unwrap();
    let mut buf = Vec::new();
    r.series.write_csv(&mut buf).unwrap();
    let text = String::from_utf8(buf).unwrap();
    let mut lines = text.lines();
    let header = lines.next().unwrap();
    assert_eq!(
        header,
        "time_s,heave_m,heave_velocity_m_per_s,heave_acceleration_m_per_s2,heave_excitation_N,\
         heave_radiation_memory_N,heave_pto_force_N,pto_power_W,absorbed_power_W,held"
    );
    let rows: Vec<&str> = lines.collect();
    assert_eq!(rows.len(), 31); // t = 0, 1, …, 30 s
    let last: Vec<f64> = rows[30].split(',').map(|x| x.parse().unwrap()).collect();
    assert_eq!(last[0], 30.0);
    assert_eq!(last[1], r.series.position[0][30]);
    assert_eq!(last[7], r.series.pto_power[30]);
}
