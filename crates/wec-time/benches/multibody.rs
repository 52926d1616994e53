//! Benchmark of the multi-body time domain (issue 6): the RM3 two-body point absorber (real
//! WAMIT data, float and spar in heave, masses ρV, relative PTO C = 1.2e6 N s/m) in a 2-hour
//! irregular sea (Pierson–Moskowitz Hs = 2.5 m, Tp = 8 s, the chapter's 225 components,
//! 72 000 steps of 0.1 s), with the convolution and with the state-space radiation, with and
//! without body-to-body coupling. `memory` is the 2×2 memory-function matrix (3.83); `setup+run`
//! adds the excitation synthesis and radiation kernels; `run` is the integration alone.
//!
//! `cargo bench -p wec-time --bench multibody`

use std::hint::black_box;
use std::path::Path;

use criterion::{criterion_group, criterion_main, Criterion};
use wec_hydro::wamit::read_wamit;
use wec_hydro::{HydroData, Mode};
use wec_time::{
    LinearPto, MemoryFunctions, MemoryOptions, RadiationMethod, Simulation, SimulationConfig,
    WaveInput,
};
use wec_waves::components::{discretise, Discretisation};
use wec_waves::spectrum::Bretschneider;

/// RM3 heave–heave data; `coupling = false` zeroes the float–spar entries.
fn rm3(coupling: bool) -> HydroData {
    let prefix = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../data/rm3/rm3");
    let mut d = read_wamit(&prefix)
        .expect("RM3 WAMIT data")
        .select_dofs(|dof| dof.mode == Mode::Heave);
    if !coupling {
        let off = |m: &mut nalgebra::DMatrix<f64>| {
            m[(0, 1)] = 0.0;
            m[(1, 0)] = 0.0;
        };
        d.added_mass.iter_mut().for_each(off);
        d.radiation_damping.iter_mut().for_each(off);
        d.added_mass_infinite.iter_mut().for_each(off);
    }
    d
}

fn bench(c: &mut Criterion) {
    let spectrum = Bretschneider::new(2.5, 8.0).unwrap();
    let wave = WaveInput::Components(discretise(&spectrum, &Discretisation::chapter(), 1));
    let pto = LinearPto::relative(2, 0, 1, 1.2e6, 0.0).unwrap();
    let mut g = c.benchmark_group("rm3_two_body_2h");
    g.sample_size(10);
    for coupling in [true, false] {
        let h = rm3(coupling);
        let tag = if coupling { "coupled" } else { "uncoupled" };
        g.bench_function(format!("{tag}/memory"), |b| {
            b.iter(|| black_box(MemoryFunctions::compute(&h, &MemoryOptions::default()).unwrap()))
        });
        let mem = MemoryFunctions::compute(&h, &MemoryOptions::default()).unwrap();
        for (name, method) in [
            ("convolution", RadiationMethod::Convolution),
            ("state_space", RadiationMethod::StateSpace),
        ] {
            let cfg = SimulationConfig {
                duration: 7200.0,
                ramp: Some(100.0),
                radiation: method,
                ..Default::default()
            };
            let sim = Simulation::with_memory(&h, &mem, &wave, &cfg).unwrap();
            g.bench_function(format!("{tag}/{name}/run"), |b| {
                b.iter(|| black_box(sim.run(&pto).unwrap().summary.mean_pto_power))
            });
            g.bench_function(format!("{tag}/{name}/setup+run"), |b| {
                b.iter(|| {
                    let s = Simulation::with_memory(&h, &mem, &wave, &cfg).unwrap();
                    black_box(s.run(&pto).unwrap().summary.mean_pto_power)
                })
            });
        }
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
