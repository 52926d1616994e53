//! Throughput of the dispersion solver, spectral moments and discretisation.

use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;
use wec_waves::components::{discretise, Discretisation};
use wec_waves::dispersion::wavenumber;
use wec_waves::spectrum::{spectral_moment, Jonswap, PiersonMoskowitz};
use wec_waves::{Depth, GRAVITY};

fn benches(c: &mut Criterion) {
    c.bench_function("wavenumber finite depth, 1000 frequencies", |b| {
        b.iter(|| {
            let mut s = 0.0;
            for i in 1..=1000 {
                s += wavenumber(black_box(0.005 * i as f64), Depth::Finite(30.0), GRAVITY);
            }
            s
        })
    });
    let pm = PiersonMoskowitz::new(2.0, 9.0).unwrap();
    c.bench_function("PM m0 to 1e-12", |b| {
        b.iter(|| spectral_moment(black_box(&pm), 0, 0.0, f64::INFINITY))
    });
    c.bench_function("JONSWAP construction (normalisation)", |b| {
        b.iter(|| Jonswap::standard(black_box(2.0), 10.0).unwrap())
    });
    c.bench_function("discretise chapter grid", |b| {
        b.iter(|| discretise(black_box(&pm), &Discretisation::chapter(), 1))
    });
}

criterion_group!(waves, benches);
criterion_main!(waves);
