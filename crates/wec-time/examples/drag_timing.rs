//! CPU time of viscous drag in a 2-hour RM3 run (docs/performance.md, "Viscous drag"): the
//! float and spar in heave with a relative linear PTO, the chapter's 225-component PM
//! (Hs = 2.5 m, Te = 8 s), 72 000 steps of 0.1 s, without and with quadratic drag on both
//! bodies (relative to the waves). Run: `cargo run --release -p wec-time --example drag_timing`.

use std::path::Path;
use std::time::Instant;

use wec_freq::drag::{DragSpec, QuadraticDrag};
use wec_freq::multibody::{AssemblyBuilder, BodySpec};
use wec_hydro::wamit::read_wamit;
use wec_hydro::Mode;
use wec_time::{
    DragForce, LinearPto, MemoryFunctions, MemoryOptions, Pto, PtoSet, Simulation,
    SimulationConfig, WaveInput,
};
use wec_waves::components::{discretise, Discretisation};
use wec_waves::spectrum::PiersonMoskowitz;

/// User + system CPU time of this process [s] (Linux /proc/self/stat), or NaN elsewhere.
fn cpu_time() -> f64 {
    let Ok(s) = std::fs::read_to_string("/proc/self/stat") else {
        return f64::NAN;
    };
    let after = &s[s.rfind(')').map_or(0, |i| i + 2)..];
    let f: Vec<&str> = after.split_whitespace().collect();
    let field = |i: usize| {
        f.get(i)
            .and_then(|x| x.parse::<f64>().ok())
            .unwrap_or(f64::NAN)
    };
    (field(11) + field(12)) / 100.0
}

fn main() {
    let d = read_wamit(&Path::new(env!("CARGO_MANIFEST_DIR")).join("../../data/rm3/rm3"))
        .expect("RM3 data");
    let mut b = AssemblyBuilder::new();
    let s = b.data_source(d);
    b.body(BodySpec::new("float", s, 0, &[Mode::Heave]))
        .body(BodySpec::new("spar", s, 1, &[Mode::Heave]));
    let asm = b.build().expect("assembly");
    let pm = PiersonMoskowitz::new(2.5, 8.0).expect("spectrum");
    let wave = WaveInput::Components(discretise(&pm, &Discretisation::chapter(), 1));
    let mem = MemoryFunctions::compute(&asm, &MemoryOptions::default()).expect("memory");
    let cfg = SimulationConfig {
        duration: 7200.0,
        ..Default::default()
    };
    let sim = Simulation::with_memory(&asm, &mem, &wave, &cfg).expect("simulation");
    let pi = std::f64::consts::PI;
    let terms = vec![
        QuadraticDrag::new(
            &asm,
            &DragSpec::new(0, 1.0, pi * 100.0).at([0.0, 0.0, -2.0]),
        )
        .expect("drag"),
        QuadraticDrag::new(
            &asm,
            &DragSpec::new(1, 1.0, pi * 225.0).at([0.0, 0.0, -30.0]),
        )
        .expect("drag"),
    ];
    let pto = LinearPto::relative(2, 0, 1, 1.2e6, 0.0).expect("pto");
    let t0 = Instant::now();
    let direct = DragForce::new(&asm, &terms, &wave, cfg.ramp).expect("drag force");
    let t1 = Instant::now();
    let tabulated = DragForce::for_run(&asm, &terms, &wave, &cfg).expect("drag force");
    let t2 = Instant::now();
    let set = |d: DragForce| {
        PtoSet::new(2)
            .with("pto", pto.clone())
            .expect("set")
            .with("drag", d)
            .expect("set")
    };
    let (sd, st) = (set(direct), set(tabulated));
    let cases: [(&str, &dyn Pto); 3] = [
        ("linear PTO", &pto),
        ("+ drag (direct sum)", &sd),
        ("+ drag (tabulated)", &st),
    ];
    let reps = 3;
    println!(
        "drag element set-up: new {:.2} ms, for_run {:.2} ms",
        1e3 * (t1 - t0).as_secs_f64(),
        1e3 * (t2 - t1).as_secs_f64()
    );
    for (name, p) in cases {
        sim.run(p).expect("run");
        let c0 = cpu_time();
        for _ in 0..reps {
            sim.run(p).expect("run");
        }
        println!(
            "{name:20} CPU {:8.1} ms/run",
            1e3 * (cpu_time() - c0) / reps as f64
        );
    }
}
