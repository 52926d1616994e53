//! Exploratory runs of the hydraulic PTO in the library solver; `--ignored --nocapture`.

mod hydraulic_support;

use hydraulic_support::*;
use wec_hydro::hemisphere::Hemisphere;
use wec_time::hydraulic::{run_hydraulic, HydraulicConfig, RunSummary, ThermalOptions};
use wec_time::{
    Averaging, MemoryFunctions, MemoryOptions, Simulation, SimulationConfig, WaveInput,
};

fn line(tag: &str, s: &RunSummary, scale: f64) {
    println!(
        "{tag}: P={:.3} Pm={:.3} sd={:.2}% p1={:.1} p2={:.1} T=({:.1},{:.1}) held={:.3} xmax={:.2} bal={:.1e}",
        s.mean_power / scale,
        s.machine_power / scale,
        100.0 * s.machine_power_std / s.machine_power,
        s.p1_mean / 1e5,
        s.p2_mean / 1e5,
        s.t1_mean,
        s.t2_mean,
        s.held_fraction,
        s.max_displacement,
        s.energy_balance_error
    );
}

#[test]
#[ignore]
fn solver_vs_reference() {
    let h = Hemisphere::new(5.0, 1025.0, 9.81).unwrap();
    let mem = MemoryFunctions::compute(&h, &MemoryOptions::default()).unwrap();
    println!("memory window {:?}", mem.diagnostics().suggested_window);
    let cfg = HydraulicConfig::chapter_3_7_5();
    let waves = pm_sea(1.5, 11.0, 1);
    let sc = SimulationConfig {
        duration: 7200.0,
        averaging: Averaging::From(0.0),
        record_every: 72000,
        ..Default::default()
    };
    let sim =
        Simulation::with_memory(&h, &mem, &WaveInput::Components(waves.clone()), &sc).unwrap();
    let t = std::time::Instant::now();
    let run = run_hydraulic(&sim, &cfg, 0, 1, &ThermalOptions::default()).unwrap();
    println!(
        "{} iterations in {:?}",
        run.thermal.history.len(),
        t.elapsed()
    );
    line("solver 3.7.5", &run.summary, 2.25e3);
    println!(
        "solver pto power {:.4} vs mine {:.4}",
        run.result.summary.mean_pto_power / 2.25e3,
        run.summary.mean_power / 2.25e3
    );
    let t = std::time::Instant::now();
    let (s, _) = wec_time::hydraulic::run_once(&sim, &run.pto).unwrap();
    println!("one run {:?}", t.elapsed());
    line("solver 3.7.5 rerun", &s, 2.25e3);
    let r = simulate(
        &h,
        &waves,
        RefPto::Hydraulic {
            config: cfg,
            charge: run.pto.charge,
            vol1: run.pto.initial_vol1,
        },
        &RefSettings::default(),
    )
    .unwrap();
    println!(
        "reference: P={:.3} Pm={:.3} sd={:.2}% p1={:.1} p2={:.1} held={:.3}",
        r.mean_power / 2.25e3,
        r.machine_power / 2.25e3,
        100.0 * r.machine_power_std / r.machine_power,
        r.p1_mean / 1e5,
        r.p2_mean / 1e5,
        r.held_fraction
    );
    // Regular latching.
    let w = wec_waves::WaveComponents::regular(0.667, 2.0 * std::f64::consts::PI / 9.0, 0.0);
    for &(rr, g) in &[(1.0, 0.86e-6), (16.0, 7.7e-6)] {
        let cfg = HydraulicConfig::chapter_3_7_6(g, rr, 3.45).unwrap();
        let sc = SimulationConfig {
            duration: 2100.0,
            averaging: Averaging::From(300.0),
            record_every: 3000,
            ..Default::default()
        };
        let sim =
            Simulation::with_memory(&h, &mem, &WaveInput::Components(w.clone()), &sc).unwrap();
        let run = run_hydraulic(&sim, &cfg, 0, 1, &ThermalOptions::default()).unwrap();
        line(&format!("solver R={rr}"), &run.summary, 1e3);
        let set = RefSettings {
            duration: 2100.0,
            warmup: 300.0,
            ..Default::default()
        };
        let r = simulate(
            &h,
            &w,
            RefPto::Hydraulic {
                config: cfg,
                charge: run.pto.charge,
                vol1: run.pto.initial_vol1,
            },
            &set,
        )
        .unwrap();
        println!(
            "reference R={rr}: P={:.3} Pm={:.3} p1={:.1} p2={:.1} held={:.3}",
            r.mean_power / 1e3,
            r.machine_power / 1e3,
            r.p1_mean / 1e5,
            r.p2_mean / 1e5,
            r.held_fraction
        );
    }
}

#[test]
#[ignore]
fn solver_convergence() {
    let h = Hemisphere::new(5.0, 1025.0, 9.81).unwrap();
    let mem = MemoryFunctions::compute(&h, &MemoryOptions::default()).unwrap();
    let cfg = HydraulicConfig::chapter_3_7_5();
    let waves = WaveInput::Components(pm_sea(1.5, 11.0, 1));
    for &(dt, rad, win) in &[
        (0.1, wec_time::RadiationMethod::Convolution, None),
        (0.05, wec_time::RadiationMethod::Convolution, None),
        (0.025, wec_time::RadiationMethod::Convolution, None),
        (0.2, wec_time::RadiationMethod::Convolution, None),
        (0.1, wec_time::RadiationMethod::StateSpace, None),
        (0.1, wec_time::RadiationMethod::Convolution, Some(8.0)),
        (0.1, wec_time::RadiationMethod::Convolution, Some(30.0)),
        (0.1, wec_time::RadiationMethod::Convolution, Some(60.0)),
    ] {
        let sc = SimulationConfig {
            dt,
            duration: 7200.0,
            averaging: Averaging::From(0.0),
            record_every: 1_000_000,
            radiation: rad,
            memory_window: win,
            ..Default::default()
        };
        let sim = Simulation::with_memory(&h, &mem, &waves, &sc).unwrap();
        let t = std::time::Instant::now();
        let run = run_hydraulic(&sim, &cfg, 0, 1, &ThermalOptions::default()).unwrap();
        let el = t.elapsed() / run.thermal.history.len() as u32;
        line(
            &format!("dt={dt} {rad:?} win={win:?} ({el:?}/run)"),
            &run.summary,
            2.25e3,
        );
    }
    let w = WaveInput::regular(0.667, 2.0 * std::f64::consts::PI / 9.0, 0.0);
    for &(rr, g) in &[(1.0, 0.86e-6), (16.0, 7.7e-6)] {
        let cfg = HydraulicConfig::chapter_3_7_6(g, rr, 3.45).unwrap();
        for &dt in &[0.2, 0.1, 0.05, 0.025] {
            let sc = SimulationConfig {
                dt,
                duration: 2100.0,
                averaging: Averaging::From(300.0),
                record_every: (300.0 / dt).round() as usize,
                ..Default::default()
            };
            let sim = Simulation::with_memory(&h, &mem, &w, &sc).unwrap();
            let run = run_hydraulic(&sim, &cfg, 0, 1, &ThermalOptions::default()).unwrap();
            line(&format!("R={rr} dt={dt}"), &run.summary, 1e3);
        }
    }
}

/// CPU time (user + system) of this thread group [s], from /proc (Linux only).
fn cpu_time() -> f64 {
    let s = std::fs::read_to_string("/proc/self/stat").unwrap_or_default();
    let f: Vec<&str> = s
        .rsplit(')')
        .next()
        .unwrap_or("")
        .split_whitespace()
        .collect();
    let ut: f64 = f.get(11).and_then(|x| x.parse().ok()).unwrap_or(0.0);
    let st: f64 = f.get(12).and_then(|x| x.parse().ok()).unwrap_or(0.0);
    (ut + st) / 100.0
}

#[test]
#[ignore]
fn cpu_cost() {
    let h = Hemisphere::new(5.0, 1025.0, 9.81).unwrap();
    let mem = MemoryFunctions::compute(&h, &MemoryOptions::default()).unwrap();
    let cfg = HydraulicConfig::chapter_3_7_5();
    let waves = WaveInput::Components(pm_sea(1.5, 11.0, 1));
    for rad in [
        wec_time::RadiationMethod::Convolution,
        wec_time::RadiationMethod::StateSpace,
    ] {
        let sc = SimulationConfig {
            duration: 7200.0,
            averaging: Averaging::From(0.0),
            record_every: 1_000_000,
            radiation: rad,
            ..Default::default()
        };
        let sim = Simulation::with_memory(&h, &mem, &waves, &sc).unwrap();
        let run = run_hydraulic(&sim, &cfg, 0, 1, &ThermalOptions::default()).unwrap();
        let coul = wec_time::CoulombPto::single(run.summary.force_mean, 1.0).unwrap();
        let n = 20;
        let c0 = cpu_time();
        for _ in 0..n {
            std::hint::black_box(sim.run(&run.pto).unwrap());
        }
        let c1 = cpu_time();
        for _ in 0..n {
            std::hint::black_box(sim.run(&coul).unwrap());
        }
        let c2 = cpu_time();
        println!(
            "{rad:?}: hydraulic {:.1} ms CPU per 2-h run, constant Coulomb {:.1} ms",
            (c1 - c0) / n as f64 * 1e3,
            (c2 - c1) / n as f64 * 1e3
        );
    }
}
