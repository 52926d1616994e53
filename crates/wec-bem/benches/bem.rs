//! Criterion benchmarks of the BEM solver on the heaving hemisphere (one frequency, heave
//! radiation and head-sea diffraction, lid on): rotational symmetry at 1024 and 2304 panels,
//! and the whole 256- and 1024-panel meshes. `cargo bench -p wec-bem --bench bem`.

use criterion::{criterion_group, criterion_main, Criterion};
use wec_bem::mesh::generate::hemisphere_graded;
use wec_bem::{solve, Body, Problem, SolverOptions, Symmetry};
use wec_hydro::Mode;

fn problem(n: usize, sym: Symmetry) -> Problem {
    let ax = hemisphere_graded(1.0, n, n / 4, 0.6).unwrap();
    let body = Body::new("h", ax.mesh(sym).unwrap().part)
        .with_modes(&[Mode::Heave])
        .with_lid(ax.lid(0.0, n.div_ceil(24).max(2), sym).unwrap().part);
    Problem {
        bodies: vec![body],
        symmetry: sym,
    }
}

fn bench(c: &mut Criterion) {
    let opts = SolverOptions {
        density: 1000.0,
        gravity: 9.81,
        infinite_frequency: false,
        ..Default::default()
    };
    let omega = [(9.81f64).sqrt()]; // ka = 1
    let mut g = c.benchmark_group("hemisphere_one_frequency");
    g.sample_size(10);
    for n in [64, 96] {
        let p = problem(n, Symmetry::Rotation(n));
        g.bench_function(format!("rotation_{}_panels", n * n / 4), |b| {
            b.iter(|| solve(&p, &omega, &opts).unwrap())
        });
    }
    for n in [32, 64] {
        let p = problem(n, Symmetry::None);
        g.bench_function(format!("full_{}_panels", n * n / 4), |b| {
            b.iter(|| solve(&p, &omega, &opts).unwrap())
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
