//! Throughput of the wave parts of the Green functions (value + gradient) on random
//! field/source pairs typical of a 1000-panel mesh: panel centroids on a hemisphere of
//! radius a = 5 m (z ≤ 0), K a = 1 (K = 0.2 rad/m); finite depth h = 2a and h = 1.2a.
//! Run: `cargo bench -p wec-bem --bench green`. Each iteration evaluates 10⁴ pairs.

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use std::hint::black_box;
use wec_bem::green::{DeepWaterGreen, FiniteDepthGreen};

/// xorshift64* — deterministic pairs without a dependency.
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// 10⁴ pairs `(r, z, ζ)` of points on the wetted hemisphere of radius `a`.
fn pairs(a: f64, n: usize) -> Vec<(f64, f64, f64)> {
    let mut rng = Rng(0x9E37_79B9_7F4A_7C15);
    let mut point = || {
        // uniform on the lower hemisphere
        let z = -rng.next();
        let phi = 2.0 * std::f64::consts::PI * rng.next();
        let s = (1.0 - z * z).sqrt();
        (a * s * phi.cos(), a * s * phi.sin(), a * z)
    };
    (0..n)
        .map(|_| {
            let (x1, y1, z1) = point();
            let (x2, y2, z2) = point();
            ((x1 - x2).hypot(y1 - y2), z1, z2)
        })
        .collect()
}

fn bench(c: &mut Criterion) {
    let a = 5.0;
    let k = 1.0 / a;
    let pts = pairs(a, 10_000);
    let mut group = c.benchmark_group("green_wave_part");
    group.throughput(Throughput::Elements(pts.len() as u64));

    let deep = DeepWaterGreen::new(k).unwrap();
    group.bench_function("deep_water", |b| {
        b.iter(|| {
            let mut acc = 0.0;
            for &(r, z, zeta) in &pts {
                let g = deep.wave_part(black_box(r), z, zeta);
                acc += g.value.re + g.d_dr.im + g.d_dz.re;
            }
            acc
        })
    });

    for &h in &[2.0 * a, 1.2 * a] {
        let fd = FiniteDepthGreen::new(k, h).unwrap();
        group.bench_function(format!("finite_depth_h{h}"), |b| {
            b.iter(|| {
                let mut acc = 0.0;
                for &(r, z, zeta) in &pts {
                    let g = fd.eval(black_box(r), z, zeta);
                    acc += g.value.re + g.d_dr.im + g.d_dz.re;
                }
                acc
            })
        });
    }
    group.finish();

    let mut setup = c.benchmark_group("green_setup");
    setup.sample_size(10);
    // table size grows with k0 h up to k0 h = 8 (grid step 0.1/k0), then drops to h/10
    for &kh in &[2.0, 7.9] {
        setup.bench_function(format!("finite_depth_new_Kh{kh}"), |b| {
            b.iter(|| FiniteDepthGreen::new(black_box(k), kh / k).unwrap())
        });
    }
    setup.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
