//! Frequency-domain benchmarks: a 10 000-frequency response sweep of the heaving hemisphere
//! and one irregular-sea damping optimisation (225 components, Brent on ln C).

use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;
use wec_freq::Device;
use wec_hydro::hemisphere::Hemisphere;
use wec_waves::components::{discretise, Discretisation};
use wec_waves::spectrum::PiersonMoskowitz;

fn bench(c: &mut Criterion) {
    let h = Hemisphere::new(5.0, 1025.0, 9.81).unwrap();
    let dev = Device::single(&h, 2e5, 0.0);
    c.bench_function("sweep_10000_frequencies", |b| {
        b.iter(|| {
            let mut acc = 0.0;
            for i in 0..10_000 {
                let w = 0.1 + 3.0 * i as f64 / 9_999.0;
                acc += dev.respond(black_box(w), 1.0).unwrap().power;
            }
            acc
        })
    });
    let pm = PiersonMoskowitz::new(2.0, 9.0).unwrap();
    let sea = discretise(&pm, &Discretisation::chapter(), 1);
    c.bench_function("irregular_optimal_damping_225", |b| {
        b.iter(|| dev.optimal_damping_irregular(black_box(&sea), 0).unwrap())
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
