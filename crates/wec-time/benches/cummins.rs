//! Benchmarks of the Cummins solver (issue 3): a 2-hour sea state (72 000 steps at 0.1 s),
//! the chapter's 225-component PM spectrum (Hs = 2 m, Te = 9 s), hemisphere a = 5 m, linear
//! PTO, with the convolution and with the state-space radiation. `setup+run` includes the
//! excitation synthesis and the radiation kernels (memory functions precomputed), `run` only
//! the integration (what a PTO parameter sweep pays per point).

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion};
use wec_hydro::hemisphere::Hemisphere;
use wec_time::{
    CoulombPto, LinearPto, MemoryFunctions, MemoryOptions, RadiationMethod, Simulation,
    SimulationConfig, WaveInput,
};
use wec_waves::components::{discretise, Discretisation};
use wec_waves::spectrum::PiersonMoskowitz;

fn bench(c: &mut Criterion) {
    let h = Hemisphere::new(5.0, 1025.0, 9.81).unwrap();
    let mem = MemoryFunctions::compute(&h, &MemoryOptions::default()).unwrap();
    let pm = PiersonMoskowitz::new(2.0, 9.0).unwrap();
    let wave = WaveInput::Components(discretise(&pm, &Discretisation::chapter(), 1));
    let pto = LinearPto::single(h.c_star_scale(), 0.0).unwrap();
    let coulomb = CoulombPto::single(1.0e5, 1.0).unwrap();
    let mut g = c.benchmark_group("cummins_2h");
    g.sample_size(10);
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
        g.bench_function(format!("{name}/run"), |b| {
            b.iter(|| black_box(sim.run(&pto).unwrap().summary.mean_pto_power))
        });
        g.bench_function(format!("{name}/run_coulomb"), |b| {
            b.iter(|| black_box(sim.run(&coulomb).unwrap().summary.mean_pto_power))
        });
        g.bench_function(format!("{name}/setup+run"), |b| {
            b.iter(|| {
                let sim = Simulation::with_memory(&h, &mem, &wave, &cfg).unwrap();
                black_box(sim.run(&pto).unwrap().summary.mean_pto_power)
            })
        });
    }
    g.bench_function("memory_functions", |b| {
        b.iter(|| black_box(MemoryFunctions::compute(&h, &MemoryOptions::default()).unwrap()))
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
