//! CPU-time measurement of the 2-hour benchmark cases (complements `benches/cummins.rs` on a
//! loaded machine: process CPU time from /proc/self/stat is not inflated by waiting for a
//! core). Run: `cargo run --release -p wec-time --example timing`.

use std::time::Instant;

use wec_hydro::hemisphere::Hemisphere;
use wec_time::{
    CoulombPto, LinearPto, MemoryFunctions, MemoryOptions, Pto, RadiationMethod, Simulation,
    SimulationConfig, WaveInput,
};
use wec_waves::components::{discretise, Discretisation};
use wec_waves::spectrum::PiersonMoskowitz;

/// User + system CPU time of this process [s] (Linux), or NaN elsewhere.
fn cpu_time() -> f64 {
    let Ok(s) = std::fs::read_to_string("/proc/self/stat") else {
        return f64::NAN;
    };
    let after = &s[s.rfind(')').map_or(0, |i| i + 2)..];
    let f: Vec<&str> = after.split_whitespace().collect();
    let tick = 100.0; // USER_HZ
    let ut: f64 = f.get(11).and_then(|x| x.parse().ok()).unwrap_or(f64::NAN);
    let st: f64 = f.get(12).and_then(|x| x.parse().ok()).unwrap_or(f64::NAN);
    (ut + st) / tick
}

fn measure(name: &str, reps: usize, mut f: impl FnMut()) {
    f();
    let c0 = cpu_time();
    let mut best = f64::INFINITY;
    for _ in 0..reps {
        let t = Instant::now();
        f();
        best = best.min(t.elapsed().as_secs_f64());
    }
    let cpu = (cpu_time() - c0) / reps as f64;
    println!(
        "{name:32} CPU {:7.2} ms/run   best wall {:7.2} ms",
        1e3 * cpu,
        1e3 * best
    );
}

fn main() {
    let h = Hemisphere::new(5.0, 1025.0, 9.81).unwrap();
    let mem = MemoryFunctions::compute(&h, &MemoryOptions::default()).unwrap();
    let pm = PiersonMoskowitz::new(2.0, 9.0).unwrap();
    let wave = WaveInput::Components(discretise(&pm, &Discretisation::chapter(), 1));
    let linear = LinearPto::single(h.c_star_scale(), 0.0).unwrap();
    let coulomb = CoulombPto::single(1.0e5, 1.0).unwrap();
    let reps = 40;
    for (name, method) in [
        ("convolution", RadiationMethod::Convolution),
        ("state_space", RadiationMethod::StateSpace),
    ] {
        let cfg = SimulationConfig {
            duration: 7200.0,
            radiation: method,
            ..Default::default()
        };
        let sim = Simulation::with_memory(&h, &mem, &wave, &cfg).unwrap();
        for (pname, pto) in [("linear", &linear as &dyn Pto), ("coulomb", &coulomb)] {
            measure(&format!("{name}/run/{pname}"), reps, || {
                std::hint::black_box(sim.run(pto).unwrap());
            });
        }
        measure(&format!("{name}/setup"), reps, || {
            std::hint::black_box(Simulation::with_memory(&h, &mem, &wave, &cfg).unwrap());
        });
    }
    measure("memory_functions", 10, || {
        std::hint::black_box(MemoryFunctions::compute(&h, &MemoryOptions::default()).unwrap());
    });
}
