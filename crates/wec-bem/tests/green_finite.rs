//! Finite-depth Green function: mpmath fixture (John's integral form), the two
//! representations across R = 2h, boundary conditions, deep-water limit, radiation.

use num_complex::Complex64;
use wec_bem::green::{DeepWaterGreen, FiniteDepthGreen};

/// Rows `Kh, R, z, ζ, k0, G_real, π N(k0)/D'(k0), PV ∫ N/D` (h = 1).
fn fixture() -> Vec<[f64; 8]> {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/data/green_finite_depth.csv"
    );
    let text = std::fs::read_to_string(path).expect("fixture readable");
    text.lines()
        .filter(|l| !l.starts_with('#') && !l.starts_with("Kh"))
        .map(|l| {
            let v: Vec<f64> = l.split(',').map(|x| x.trim().parse().unwrap()).collect();
            [v[0], v[1], v[2], v[3], v[4], v[5], v[6], v[7]]
        })
        .collect()
}

#[test]
fn finite_depth_matches_mpmath_fixture() {
    let rows = fixture();
    assert_eq!(rows.len(), 100);
    let h = 1.0;
    let (mut wg, mut wpv, mut wres, mut wk0) = (0.0_f64, 0.0_f64, 0.0_f64, 0.0_f64);
    let mut cache: Option<(f64, FiniteDepthGreen)> = None;
    for row in &rows {
        let [kh, r, z, zeta, k0, g_real, pi_res, pv] = *row;
        if cache.as_ref().map(|c| c.0) != Some(kh) {
            cache = Some((kh, FiniteDepthGreen::new(kh / h, h).unwrap()));
        }
        let g = &cache.as_ref().unwrap().1;
        wk0 = wk0.max((g.wavenumber() - k0).abs() / k0);
        let total = g.total(r, z, zeta);
        let r1 = (r * r + (z + zeta).powi(2)).sqrt();
        // eval() excludes 1/r, 1/r1 and 1/r2: the fixture's PV integral is eval + 1/r1.
        let pv_got = g.eval(r, z, zeta).value.re + 1.0 / r1;
        let eg = (total.value.re - g_real).abs() / g_real.abs();
        let epv = (pv_got - pv).abs() / pv.abs().max(1.0);
        // exp(+iωt): Im G = −π N(k0)/D'(k0)
        let eres = (total.value.im + pi_res).abs() / pi_res.abs();
        if eg > 1e-8 || epv > 1e-8 {
            println!("Kh={kh} R={r} z={z} ζ={zeta}: G {} vs {g_real} ({eg:.1e}), PV {pv_got} vs {pv} ({epv:.1e})", total.value.re);
        }
        wg = wg.max(eg);
        wpv = wpv.max(epv);
        wres = wres.max(eres);
    }
    println!("finite depth fixture: worst rel err G_real {wg:.2e}, PV integral {wpv:.2e} (rel. to max(|PV|,1)), residue {wres:.2e}, k0 {wk0:.1e}");
    assert!(wk0 < 1e-14);
    assert!(wres < 1e-12);
    assert!(wg < 5e-8 && wpv < 5e-8);
}

#[test]
fn integral_form_and_eigenfunction_series_agree_at_two_depths() {
    // eval switches from the tabulated integral form to John's series at R = 2h.
    for &(k, h) in &[
        (0.2, 1.0),
        (1.0, 1.0),
        (5.0, 1.0),
        (0.05, 30.0),
        (0.5, 12.0),
    ] {
        let g = FiniteDepthGreen::new(k, h).unwrap();
        for &(z, zeta) in &[(-0.05, -0.02), (-0.5, -0.3), (-0.9, -0.95), (0.0, -0.6)] {
            let (z, zeta) = (z * h, zeta * h);
            let a = g.eval(2.0 * h * (1.0 - 1e-13), z, zeta);
            let b = g.eval(2.0 * h * (1.0 + 1e-13), z, zeta);
            let scale = a.value.norm().max(1.0 / h);
            let dscale = a.d_dr.norm().max(a.d_dz.norm()).max(1.0 / (h * h));
            let e = (a.value - b.value).norm() / scale;
            let ed = ((a.d_dr - b.d_dr).norm() / dscale).max((a.d_dz - b.d_dz).norm() / dscale);
            println!(
                "K={k} h={h} z={z} ζ={zeta}: |series − integral| {e:.1e}, derivatives {ed:.1e}"
            );
            assert!(e < 5e-8 && ed < 5e-7, "{e} {ed}");
        }
    }
}

#[test]
fn boundary_conditions_free_surface_and_sea_bed() {
    for &(k, h) in &[(0.3, 1.0), (2.0, 1.0), (0.1, 20.0)] {
        let g = FiniteDepthGreen::new(k, h).unwrap();
        for &(r, zeta) in &[(0.3, -0.4), (1.1, -0.1), (3.0, -0.7), (0.05, -0.5)] {
            let (r, zeta) = (r * h, zeta * h);
            // free surface: ∂G/∂z − K G = 0 at z = 0
            let s = g.total(r, 0.0, zeta);
            let scale = (k * s.value).norm().max(s.d_dz.norm());
            let fs = (s.d_dz - k * s.value).norm() / scale;
            // sea bed: ∂G/∂z = 0 at z = −h (analytic derivative and one-sided FD)
            let b = g.total(r, -h, zeta);
            let bscale = b.d_dr.norm().max(b.value.norm() / h);
            let bed = b.d_dz.norm() / bscale;
            let dz = 1e-4 * h;
            let fd = (-3.0 * b.value + 4.0 * g.total(r, -h + dz, zeta).value
                - g.total(r, -h + 2.0 * dz, zeta).value)
                / (2.0 * dz);
            let bed_fd = fd.norm() / bscale;
            println!("K={k} h={h} r={r} ζ={zeta}: free surface {fs:.1e}, bed {bed:.1e} (FD {bed_fd:.1e})");
            assert!(
                fs < 1e-6 && bed < 1e-6 && bed_fd < 1e-5,
                "{fs} {bed} {bed_fd}"
            );
        }
    }
}

#[test]
fn derivatives_match_finite_differences() {
    let g = FiniteDepthGreen::new(0.8, 3.0).unwrap();
    for &(r, z, zeta) in &[
        (0.4, -0.2, -0.5),
        (2.0, -1.5, -0.3),
        (5.9, -0.1, -0.05),
        (7.0, -2.0, -2.5),
        (15.0, -0.5, -1.0),
    ] {
        let w = g.eval(r, z, zeta);
        let d = 1e-5;
        let dr = (g.eval(r + d, z, zeta).value - g.eval(r - d, z, zeta).value) / (2.0 * d);
        let dz = (g.eval(r, z + d, zeta).value - g.eval(r, z - d, zeta).value) / (2.0 * d);
        let scale = w.d_dr.norm().max(w.d_dz.norm()).max(0.01);
        let e = ((dr - w.d_dr).norm() / scale).max((dz - w.d_dz).norm() / scale);
        println!("r={r} z={z} ζ={zeta}: derivative vs FD {e:.1e}");
        assert!(e < 1e-5, "{e}");
    }
}

#[test]
fn tends_to_deep_water_as_depth_grows() {
    let k = 1.0;
    let deep = DeepWaterGreen::new(k).unwrap();
    let pts = [(0.5, -0.2, -0.4), (2.0, -0.1, -0.6), (4.0, -1.0, -0.5)];
    let mut prev = f64::INFINITY;
    for &kh in &[1.0, 2.0, 4.0, 8.0, 16.0, 32.0] {
        let g = FiniteDepthGreen::new(k, kh / k).unwrap();
        let mut worst = 0.0_f64;
        for &(r, z, zeta) in &pts {
            let a = g.total(r, z, zeta).value;
            let b = deep.total(r, z, zeta).value;
            worst = worst.max((a - b).norm() / b.norm());
        }
        println!("Kh = {kh}: max |G_h − G_∞|/|G_∞| = {worst:.2e}");
        assert!(worst < prev);
        prev = worst;
    }
    assert!(prev < 2e-5, "{prev}");
}

#[test]
fn roots_and_radiation_condition() {
    let (k, h) = (0.7, 2.5);
    let g = FiniteDepthGreen::new(k, h).unwrap();
    let k0 = g.wavenumber();
    assert!((k0 * (k0 * h).tanh() - k).abs() < 1e-14);
    for (n, kn) in g.evanescent_wavenumbers().into_iter().enumerate() {
        let x = kn * h;
        let n = (n + 1) as f64;
        assert!(x > (n - 0.5) * std::f64::consts::PI && x < n * std::f64::consts::PI);
        assert!((k + kn * x.tan()).abs() < 1e-10 * (1.0 + kn * x.tan().abs()));
    }
    // outgoing H0^(2)(k0 R) with exp(+iωt): ∂G/∂r + i k0 G → 0
    for &kr in &[300.0, 1200.0] {
        let r = kr / k0;
        let w = g.total(r, -0.4, -1.0);
        let out = (w.d_dr + Complex64::i() * k0 * w.value).norm() / (k0 * w.value.norm());
        let inc = (w.d_dr - Complex64::i() * k0 * w.value).norm() / (k0 * w.value.norm());
        assert!(out < 1.0 / kr && inc > 1.5, "{out} {inc}");
    }
}

#[test]
fn finite_depth_green_is_send_sync_and_rejects_bad_input() {
    fn assert_send_sync<T: Send + Sync + Clone>() {}
    assert_send_sync::<FiniteDepthGreen>();
    let e = FiniteDepthGreen::new(1.0, -2.0).unwrap_err().to_string();
    assert!(e.contains("h (water depth)") && e.contains("-2"), "{e}");
    let e = FiniteDepthGreen::new(f64::NAN, 2.0)
        .unwrap_err()
        .to_string();
    assert!(e.contains("k (ω²/g)"), "{e}");
    assert!(FiniteDepthGreen::new(10.0, 100.0).is_err());
}

/// Composite 16-point Gauss–Legendre, panels no wider than `width` (test copy).
fn integrate(a: f64, b: f64, width: f64, f: &dyn Fn(f64) -> f64) -> f64 {
    let n16 = 16;
    let nodes: Vec<(f64, f64)> = (0..n16)
        .map(|i| {
            let mut t = (std::f64::consts::PI * (i as f64 + 0.75) / (n16 as f64 + 0.5)).cos();
            let mut dp = 1.0;
            for _ in 0..100 {
                let (mut p0, mut p1) = (1.0, t);
                for k in 2..=n16 {
                    let kf = k as f64;
                    let p2 = ((2.0 * kf - 1.0) * t * p1 - (kf - 1.0) * p0) / kf;
                    p0 = p1;
                    p1 = p2;
                }
                dp = n16 as f64 * (t * p1 - p0) / (t * t - 1.0);
                let dt = p1 / dp;
                t -= dt;
                if dt.abs() < 1e-16 {
                    break;
                }
            }
            (t, 2.0 / ((1.0 - t * t) * dp * dp))
        })
        .collect();
    let n = ((b - a) / width).ceil().max(1.0) as usize;
    let h = (b - a) / n as f64;
    (0..n)
        .map(|i| {
            let m = a + (i as f64 + 0.5) * h;
            nodes
                .iter()
                .map(|&(x, w)| w * 0.5 * h * f(m + 0.5 * h * x))
                .sum::<f64>()
        })
        .sum()
}

/// John's integral evaluated directly from N and D as written in the fixture header
/// (independent of the library's image decomposition): returns `(PV ∫ N/D dμ, π N(k0)/D'(k0))`.
fn john_direct(k: f64, h: f64, k0: f64, r: f64, z: f64, zeta: f64) -> (f64, f64) {
    let n = |mu: f64| {
        2.0 * (mu + k)
            * (-mu * h).exp()
            * (mu * (z + h)).cosh()
            * (mu * (zeta + h)).cosh()
            * puruspe::Jn(0, mu * r)
    };
    let d = |mu: f64| mu * (mu * h).sinh() - k * (mu * h).cosh();
    let dprime = |mu: f64| (mu * h).sinh() + mu * h * (mu * h).cosh() - k * h * (mu * h).sinh();
    let res = n(k0) / dprime(k0);
    let f = |mu: f64| n(mu) / d(mu);
    let width = (0.25 / h)
        .min(std::f64::consts::PI / r.max(1e-9))
        .min(0.25 * k0);
    // PV: subtract the pole on [0, 2k0] (PV ∫_0^{2k0} dμ/(μ − k0) = 0)
    let near = integrate(0.0, k0, width, &|mu| f(mu) - res / (mu - k0))
        + integrate(k0, 2.0 * k0, width, &|mu| f(mu) - res / (mu - k0));
    let vmax = [
        z + zeta,
        z - zeta - 2.0 * h,
        zeta - z - 2.0 * h,
        -z - zeta - 4.0 * h,
    ]
    .into_iter()
    .fold(f64::NEG_INFINITY, f64::max);
    let mu_max = 2.0 * k0 + 40.0 / (-vmax);
    let tail = integrate(2.0 * k0, mu_max, width, &f);
    (near + tail, std::f64::consts::PI * res)
}

#[test]
fn finite_depth_matches_direct_integration_beyond_the_fixture() {
    let mut worst = 0.0_f64;
    let mut n = 0;
    for &h in &[1.0, 7.0] {
        for &kh in &[0.005, 0.05, 0.7, 3.0, 7.9, 8.1, 40.0] {
            let k = kh / h;
            let g = FiniteDepthGreen::new(k, h).unwrap();
            let k0 = g.wavenumber();
            for &rr in &[0.01, 0.4, 1.5, 1.99, 2.01, 6.0] {
                for &(zz, zzeta) in &[(-0.1, -0.05), (-0.3, -0.9), (-0.99, -0.97), (-0.5, -0.5)] {
                    let (r, z, zeta) = (rr * h, zz * h, zzeta * h);
                    let (pv, pires) = john_direct(k, h, k0, r, z, zeta);
                    let r1 = (r * r + (z + zeta).powi(2)).sqrt();
                    let got = g.eval(r, z, zeta).value;
                    let pv_got = got.re + 1.0 / r1;
                    // relative to the size of the terms the integral is made of (≥ 1/h)
                    let scale = pv.abs().max(1.0 / h).max(pires.abs());
                    let e = ((pv_got - pv).abs() / scale).max((got.im + pires).abs() / scale);
                    if e > 1e-8 {
                        println!("h={h} Kh={kh} R={r} z={z} ζ={zeta}: PV {pv_got} vs {pv}, Im {} vs {} ({e:.1e})", got.im, -pires);
                    }
                    worst = worst.max(e);
                    n += 1;
                }
            }
        }
    }
    println!(
        "finite depth vs direct integration of John's integral, {n} points: worst {worst:.2e}"
    );
    assert!(worst < 5e-8, "{worst}");
}

#[test]
fn shared_across_threads_gives_identical_results() {
    use rayon::prelude::*;
    let g = FiniteDepthGreen::new(0.4, 6.0).unwrap();
    let pts: Vec<(f64, f64, f64)> = (0..200)
        .map(|i| {
            (
                0.07 * i as f64,
                -0.01 * (i % 50) as f64 - 0.01,
                -0.02 * (i % 37) as f64 - 0.05,
            )
        })
        .collect();
    let serial: Vec<_> = pts.iter().map(|&(r, z, s)| g.eval(r, z, s)).collect();
    let parallel: Vec<_> = pts
        .par_iter()
        .map(|&(r, z, s)| g.clone().eval(r, z, s))
        .collect();
    assert_eq!(serial, parallel);
}
