//! Benchmarks of the hydraulic PTO (issue 4), hemisphere a = 5 m, dt = 0.1 s:
//! - `run_2h`: the 2-hour §3.7.5 run (Hs = 1.5 m, Te = 11 s, the chapter's 225-component PM),
//!   one integration with the converged gas charge, convolution and state-space radiation,
//!   against a constant-Φ Coulomb PTO of the same mean force (the cost of the gas model);
//! - `run_2h_thermal`: the same with the temperature iteration (what one case of a study costs);
//! - `fig3_22_24_grid`: the whole (R, G) grid of Figs 3.22–3.24: Te = 7, 9, 11 s, Hs = 2 m,
//!   30 min, R ∈ {1, 2, 4, 8, 16}, 12 values of G from 0.3e-6 to 20e-6 s/kg (180 cases, each
//!   with its temperature iteration), in parallel on all cores.

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion};
use wec_hydro::hemisphere::Hemisphere;
use wec_time::hydraulic::{grid_r_g, run_hydraulic, HydraulicConfig, ThermalOptions};
use wec_time::{
    Averaging, CoulombPto, MemoryFunctions, MemoryOptions, RadiationMethod, Simulation,
    SimulationConfig, WaveInput,
};
use wec_waves::{discretise, Discretisation, PiersonMoskowitz};

fn pm(hs: f64, te: f64, seed: u64) -> WaveInput {
    let s = PiersonMoskowitz::new(hs, te).unwrap();
    WaveInput::Components(discretise(&s, &Discretisation::chapter(), seed))
}

fn config(duration: f64, radiation: RadiationMethod) -> SimulationConfig {
    SimulationConfig {
        duration,
        radiation,
        averaging: Averaging::From(0.0),
        record_every: 1_000_000,
        ..Default::default()
    }
}

fn bench(c: &mut Criterion) {
    let h = Hemisphere::new(5.0, 1025.0, 9.81).unwrap();
    let mem = MemoryFunctions::compute(&h, &MemoryOptions::default()).unwrap();
    let cfg = HydraulicConfig::chapter_3_7_5();
    let wave = pm(1.5, 11.0, 1);
    let mut g = c.benchmark_group("hydraulic");
    g.sample_size(10);
    for (name, method) in [
        ("convolution", RadiationMethod::Convolution),
        ("state_space", RadiationMethod::StateSpace),
    ] {
        let sim = Simulation::with_memory(&h, &mem, &wave, &config(7200.0, method)).unwrap();
        let run = run_hydraulic(&sim, &cfg, 0, 1, &ThermalOptions::default()).unwrap();
        let pto = run.pto.clone();
        let coulomb = CoulombPto::single(run.summary.force_mean, 1.0).unwrap();
        g.bench_function(format!("run_2h/{name}"), |b| {
            b.iter(|| black_box(sim.run(&pto).unwrap().final_pto_state[1]))
        });
        g.bench_function(format!("run_2h_constant_coulomb/{name}"), |b| {
            b.iter(|| black_box(sim.run(&coulomb).unwrap().summary.mean_pto_power))
        });
        g.bench_function(format!("run_2h_thermal/{name}"), |b| {
            b.iter(|| {
                black_box(
                    run_hydraulic(&sim, &cfg, 0, 1, &ThermalOptions::default())
                        .unwrap()
                        .summary
                        .mean_power,
                )
            })
        });
    }
    let sims: Vec<Simulation> = [7.0, 9.0, 11.0]
        .iter()
        .map(|&te| {
            Simulation::with_memory(
                &h,
                &mem,
                &pm(2.0, te, 1),
                &config(1800.0, RadiationMethod::Convolution),
            )
            .unwrap()
        })
        .collect();
    let base = HydraulicConfig::chapter_3_7_6(1e-6, 1.0, 3.45).unwrap();
    let rs = [1.0, 2.0, 4.0, 8.0, 16.0];
    let gs: Vec<f64> = (0..12)
        .map(|k| 0.3e-6 * (20.0f64 / 0.3).powf(k as f64 / 11.0))
        .collect();
    g.bench_function("fig3_22_24_grid", |b| {
        b.iter(|| {
            for s in &sims {
                black_box(grid_r_g(s, &base, &rs, &gs, &ThermalOptions::default(), None).unwrap());
            }
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
