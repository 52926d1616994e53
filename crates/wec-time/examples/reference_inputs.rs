//! Inputs and `wec` numbers for the independent reference integrator of
//! `bench/reference/` (issue 12 item 4): the §3.7.5 hydraulic case (hemisphere a = 5 m, PM
//! Hs = 1.5 m, Te = 11 s, the chapter's 225 components, 2 hours), with the gas charge of the
//! Θ iteration at dt = 0.1 s held fixed, at dt = 0.1, 0.05 and 0.025 s.
//!
//! Writes into DIR: `case.json` (the constants, `wec`'s mean absorbed power at each dt and its
//! CPU time per 2-h run at dt = 0.1 s) and, per dt, `g_<dt>.f64` (the memory function at
//! `k dt` over the window) and `fe_<dt>.f64` (the excitation force at `k dt`, every step),
//! raw little-endian `f64`.
//! With a third argument, a comma-separated list of finer steps (e.g. `0.0015625,0.00078125`),
//! it also writes for each the memory function `g_<dt>.f64` (no `wec` run) and once the wave
//! components `components.f64` (ω_i, then |F_i|, then arg F_i, 3 × 225 values), from which
//! the reference synthesises its own excitation at those steps (the equal-accuracy
//! comparison of `bench/reference/run.py --fine`).
//! Run: `cargo run --release -p wec-time --example reference_inputs -- DIR [reps [fine]]`.

use std::io::Write;

use wec_hydro::hemisphere::Hemisphere;
use wec_hydro::Hydrodynamics;
use wec_time::hydraulic::{run_hydraulic, run_once, HydraulicConfig, HydraulicPto};
use wec_time::{
    Averaging, MemoryFunctions, MemoryOptions, Simulation, SimulationConfig, WaveInput,
};
use wec_waves::components::{discretise, Discretisation};
use wec_waves::spectrum::PiersonMoskowitz;

/// CPU time of this (single-threaded) process [s] from the scheduler's run time of the thread
/// (Linux `/proc/thread-self/schedstat`, nanoseconds), or NaN elsewhere.
fn cpu_time() -> f64 {
    std::fs::read_to_string("/proc/thread-self/schedstat")
        .ok()
        .and_then(|s| s.split_whitespace().next()?.parse::<f64>().ok())
        .map_or(f64::NAN, |ns| ns * 1e-9)
}

fn write_f64(path: &std::path::Path, v: &[f64]) {
    let mut buf = Vec::with_capacity(8 * v.len());
    for x in v {
        buf.extend_from_slice(&x.to_le_bytes());
    }
    std::fs::write(path, buf).expect("write");
}

fn main() {
    let mut args = std::env::args().skip(1);
    let dir = std::path::PathBuf::from(args.next().expect("usage: reference_inputs DIR [reps]"));
    let reps: usize = args.next().and_then(|s| s.parse().ok()).unwrap_or(5);
    let fine_arg = args.next();
    let fine: Vec<String> = fine_arg
        .iter()
        .flat_map(|s| s.split(','))
        .map(|x| x.trim().to_string())
        .filter(|x| !x.is_empty())
        .collect();
    std::fs::create_dir_all(&dir).expect("create DIR");
    let h = Hemisphere::new(5.0, 1025.0, 9.81).unwrap();
    let mem = MemoryFunctions::compute(&h, &MemoryOptions::default()).unwrap();
    let pm = PiersonMoskowitz::new(1.5, 11.0).unwrap();
    let wave = WaveInput::Components(discretise(&pm, &Discretisation::chapter(), 1));
    let hyd = HydraulicConfig::chapter_3_7_5();
    let cfg = |dt: f64, record_every: usize| SimulationConfig {
        dt,
        duration: 7200.0,
        averaging: Averaging::From(0.0),
        record_every,
        ..Default::default()
    };
    let sim = Simulation::with_memory(&h, &mem, &wave, &cfg(0.1, usize::MAX)).unwrap();
    let run = run_hydraulic(&sim, &hyd, 0, 1, &Default::default()).unwrap();
    let charge = run.pto.charge;
    let vol1 = run.pto.initial_vol1;
    let pto = HydraulicPto::new(hyd, charge, vol1).unwrap();
    // CPU per 2-h run at dt = 0.1 s (after one warm-up), nothing recorded.
    let warm = run_once(&sim, &pto).unwrap().1;
    let (rhs, events) = (warm.rhs_evaluations, warm.summary.events);
    let event_forces = warm.event_force_evaluations;
    let mut cpu = Vec::new();
    for _ in 0..reps {
        let c0 = cpu_time();
        std::hint::black_box(run_once(&sim, &pto).unwrap());
        cpu.push(cpu_time() - c0);
    }
    cpu.sort_by(f64::total_cmp);
    let cpu_median = cpu[cpu.len() / 2];
    let mut powers = Vec::new();
    for (tag, dt) in [("0.1", 0.1), ("0.05", 0.05), ("0.025", 0.025)] {
        let s = Simulation::with_memory(&h, &mem, &wave, &cfg(dt, 1)).unwrap();
        let (sum, res) = run_once(&s, &pto).unwrap();
        powers.push(format!("\"{tag}\": {:.15e}", sum.mean_power));
        let nw = (s.memory_window() / dt).round() as usize;
        let times: Vec<f64> = (0..=nw).map(|k| k as f64 * dt).collect();
        let g: Vec<f64> = mem.eval(&times).iter().map(|m| m[(0, 0)]).collect();
        write_f64(&dir.join(format!("g_{tag}.f64")), &g);
        write_f64(
            &dir.join(format!("fe_{tag}.f64")),
            &res.series.excitation[0],
        );
    }
    for tag in &fine {
        let dt: f64 = tag.parse().expect("a finer step [s]");
        // The window of `wec` (that of the coarse steps).
        let window = sim.memory_window();
        let nw = (window / dt).round() as usize;
        let times: Vec<f64> = (0..=nw).map(|k| k as f64 * dt).collect();
        let g: Vec<f64> = mem.eval(&times).iter().map(|m| m[(0, 0)]).collect();
        write_f64(&dir.join(format!("g_{tag}.f64")), &g);
    }
    if fine_arg.is_some() {
        let forces = wec_time::excitation::component_forces(&h, &wave);
        let omega = wave.components().map_or(Vec::new(), |c| c.omega.clone());
        let mut comp = omega.clone();
        comp.extend(forces.iter().map(|f| f[0].norm()));
        comp.extend(forces.iter().map(|f| f[0].arg()));
        write_f64(&dir.join("components.f64"), &comp);
    }
    let a = &hyd.accumulators;
    let mass = Hydrodynamics::mass(&h)[(0, 0)] + mem.added_mass_infinite()[(0, 0)];
    let json = format!(
        "{{\n  \"mass_total\": {mass:.17e},\n  \"stiffness\": {:.17e},\n  \"ram_area\": {},\n  \
         \"control_g\": {:e},\n  \"m1\": {},\n  \"m2\": {},\n  \"v0\": {},\n  \"gamma\": {},\n  \
         \"gas_constant\": {},\n  \"theta1\": {:.17e},\n  \"theta2\": {:.17e},\n  \
         \"vol1\": {vol1:.17e},\n  \"duration\": 7200.0,\n  \"wec_mean_power\": {{{}}},\n  \
         \"wec_cpu_per_run_s\": {cpu_median:.6e},\n  \"wec_cpu_runs_s\": [{}],\n  \
         \"wec_rhs_per_run\": {rhs},\n  \"wec_event_forces_per_run\": {event_forces},\n  \"wec_events_per_run\": {events},\n  \
         \"thermal_runs\": {}\n}}\n",
        Hydrodynamics::hydrostatic_stiffness(&h)[(0, 0)],
        hyd.ram_area,
        hyd.machine.control_g().unwrap(),
        a.m1,
        a.m2,
        a.v0,
        a.gas.gamma,
        a.gas.gas_constant,
        charge.theta1,
        charge.theta2,
        powers.join(", "),
        cpu.iter()
            .map(|c| format!("{c:.6e}"))
            .collect::<Vec<_>>()
            .join(", "),
        run.thermal.history.len(),
    );
    std::fs::File::create(dir.join("case.json"))
        .and_then(|mut f| f.write_all(json.as_bytes()))
        .expect("write case.json");
    print!("{json}");
}
