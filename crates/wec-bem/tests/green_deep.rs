//! Deep-water wave integral and Green function: fixture, direct integration, free-surface
//! condition, radiation condition.

use num_complex::Complex64;
use std::f64::consts::PI;
use wec_bem::green::{wave_integral, wave_integral_quadrature, DeepWaterGreen};

/// Rows `R, V, F, F_R, F_V, residue` of tests/data/green_wave_deep.csv.
fn fixture() -> Vec<[f64; 6]> {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/data/green_wave_deep.csv"
    );
    let text = std::fs::read_to_string(path).expect("fixture readable");
    text.lines()
        .filter(|l| !l.starts_with('#') && !l.starts_with('R'))
        .map(|l| {
            let v: Vec<f64> = l.split(',').map(|x| x.trim().parse().unwrap()).collect();
            [v[0], v[1], v[2], v[3], v[4], v[5]]
        })
        .collect()
}

/// Gauss–Legendre nodes/weights on [-1, 1] (Golub–Welsch-free Newton iteration), test copy.
fn gauss(n: usize) -> Vec<(f64, f64)> {
    (0..n)
        .map(|i| {
            let mut t = (PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
            let mut dp = 1.0;
            for _ in 0..100 {
                let (mut p0, mut p1) = (1.0, t);
                for k in 2..=n {
                    let kf = k as f64;
                    let p2 = ((2.0 * kf - 1.0) * t * p1 - (kf - 1.0) * p0) / kf;
                    p0 = p1;
                    p1 = p2;
                }
                dp = n as f64 * (t * p1 - p0) / (t * t - 1.0);
                let dt = p1 / dp;
                t -= dt;
                if dt.abs() < 1e-16 {
                    break;
                }
            }
            (t, 2.0 / ((1.0 - t * t) * dp * dp))
        })
        .collect()
}

/// `∫_a^b f` by composite 16-point Gauss–Legendre with panels no wider than `width`.
fn integrate(a: f64, b: f64, width: f64, f: &dyn Fn(f64) -> f64) -> f64 {
    let nodes = gauss(16);
    let n = ((b - a) / width).ceil().max(1.0) as usize;
    let h = (b - a) / n as f64;
    let mut s = 0.0;
    for i in 0..n {
        let m = a + (i as f64 + 0.5) * h;
        for &(x, w) in &nodes {
            s += w * 0.5 * h * f(m + 0.5 * h * x);
        }
    }
    s
}

/// Direct numerical integration of the defining integrals (independent of the library):
/// `F = ∫_0^2 (g(k) − g(1))/(k − 1) dk + ∫_2^∞ g(k)/(k − 1) dk`, `g = e^{kV} J0(kR)`
/// (the principal value of `∫_0^2 dk/(k−1)` vanishes), and likewise for
/// `F_R = −PV ∫ k e^{kV} J1(kR)/(k − 1) dk`. Needs `V < 0`; the tail is cut where
/// `e^{kV} < e^{−40}`.
fn direct(r: f64, v: f64) -> (f64, f64) {
    assert!(v < 0.0);
    let g = |k: f64| (k * v).exp() * puruspe::Jn(0, k * r);
    let h = |k: f64| -k * (k * v).exp() * puruspe::Jn(1, k * r);
    let (g1, h1) = (g(1.0), h(1.0));
    let near_f = integrate(0.0, 1.0, 0.05, &|k| (g(k) - g1) / (k - 1.0))
        + integrate(1.0, 2.0, 0.05, &|k| (g(k) - g1) / (k - 1.0));
    let near_r = integrate(0.0, 1.0, 0.05, &|k| (h(k) - h1) / (k - 1.0))
        + integrate(1.0, 2.0, 0.05, &|k| (h(k) - h1) / (k - 1.0));
    let kmax = 2.0 + 45.0 / (-v);
    let width = (PI / r.max(1e-9)).min(0.5);
    let tail_f = integrate(2.0, kmax, width, &|k| g(k) / (k - 1.0));
    let tail_r = integrate(2.0, kmax, width, &|k| h(k) / (k - 1.0));
    (near_f + tail_f, near_r + tail_r)
}

/// Error of `got` against `want` relative to `max(|want|, scale)`.
fn rel(got: f64, want: f64, scale: f64) -> f64 {
    (got - want).abs() / want.abs().max(scale)
}

/// Natural size of F (and F_V) at (R, V): its non-oscillatory part ~1/D plus the amplitude
/// π e^V √(2/(πR)) of the wave term (the value itself passes through zero).
fn scale_f(r: f64, v: f64) -> f64 {
    let d = (r * r + v * v).sqrt();
    1.0 / d + PI * v.exp() * (2.0 / (PI * r.max(1.0))).sqrt()
}

/// Natural size of F_R.
fn scale_fr(r: f64, v: f64) -> f64 {
    let d = (r * r + v * v).sqrt();
    1.0 / (d * d) + PI * v.exp() * (2.0 / (PI * r.max(1.0))).sqrt()
}

#[test]
fn wave_integral_matches_mpmath_fixture() {
    let rows = fixture();
    assert!(rows.len() > 150);
    let (mut wf, mut wr, mut wv, mut wres) = (0.0_f64, 0.0_f64, 0.0_f64, 0.0_f64);
    let (mut qf, mut qr) = (0.0_f64, 0.0_f64);
    for row in &rows {
        let [r, v, f, f_r, f_v, res] = *row;
        let got = wave_integral(r, v);
        let (sf, sr) = (scale_f(r, v), scale_fr(r, v));
        let e = [
            rel(got.f, f, sf),
            rel(got.f_r, f_r, sr),
            rel(got.f_v, f_v, sf),
        ];
        if e.iter().any(|x| *x > 2e-8) {
            println!(
                "R={r} V={v}: F {} vs {f}, F_R {} vs {f_r}, F_V {} vs {f_v}  errs {e:?}",
                got.f, got.f_r, got.f_v
            );
        }
        if r == 0.01 && (v == -4.0 || v == -8.0) {
            // Suspect fixture rows (see `fixture_rows_near_axis_checked_by_direct_integration`).
            continue;
        }
        wf = wf.max(e[0]);
        wr = wr.max(e[1]);
        wv = wv.max(e[2]);
        let residue = PI * v.exp() * puruspe::Jn(0, r);
        wres = wres.max(rel(residue, res, 1e-12));
        if r == 0.01 && (v == -4.0 || v == -8.0) {
            continue;
        }
        let q = wave_integral_quadrature(r, v);
        qf = qf.max(rel(q.f, f, sf));
        qr = qr.max(rel(q.f_r, f_r, sr));
    }
    println!("fast:       worst err F {wf:.2e}, F_R {wr:.2e}, F_V {wv:.2e}; residue {wres:.2e}");
    println!("quadrature: worst err F {qf:.2e}, F_R {qr:.2e}");
    // 6-point Lagrange on a 0.1 grid: ~0.005 h^6 |f^(6)| inside, ~0.02 h^6 |f^(6)| in the
    // one-sided edge cells (|f^(6)| ~ 1 for the e^V and Bessel factors).
    assert!(wf < 5e-8 && wr < 5e-8 && wv < 5e-8, "{wf:e} {wr:e} {wv:e}");
    assert!(qf < 1e-11 && qr < 1e-11, "{qf:e} {qr:e}");
    assert!(wres < 1e-10);
}

#[test]
fn fixture_rows_near_axis_checked_by_direct_integration() {
    // The fixture's values at R = 0.01, V = −4 and −8 disagree with this library by 7e-5 and
    // 1.3e-8; they also disagree with the fixture's own R = 0 values (F(0, V) = −e^V Ei(−V))
    // by far more than F_R allows (|F(0.01) − F(0)| ≤ ½ max|F_RR| R² ≈ 1e-6).
    // Direct integration decides: it agrees with the library.
    for &(r, v, fixture_f) in &[
        (0.01, -4.0, -0.359620044271863),
        (0.01, -8.0, -0.147730833357707),
    ] {
        let (f, f_r) = direct(r, v);
        let got = wave_integral(r, v);
        println!("R={r} V={v}: direct F {f:.15} F_R {f_r:.6e}, library F {:.15} F_R {:.6e}, fixture F {fixture_f}", got.f, got.f_r);
        assert!((got.f - f).abs() < 1e-9 && (got.f_r - f_r).abs() < 1e-9);
    }
    let on_axis = wave_integral(0.0, -4.0).f;
    assert!((on_axis - -0.359552007863621).abs() < 1e-12, "{on_axis}");
}

#[test]
fn wave_integral_matches_direct_integration_beyond_the_fixture_grid() {
    let rs = [
        0.02, 0.7, 2.5, 2.95, 3.05, 4.2, 9.3, 17.0, 29.0, 31.0, 45.0, 150.0, 400.0,
    ];
    let vs = [-0.002, -0.02, -0.7, -3.3, -11.0, -25.0, -29.9, -31.0, -40.0];
    let (mut wf, mut wr) = (0.0_f64, 0.0_f64);
    let mut n = 0;
    for &r in &rs {
        for &v in &vs {
            if r / (-v) > 3000.0 {
                continue; // keeps the brute-force tail integration cheap
            }
            let (f, f_r) = direct(r, v);
            let got = wave_integral(r, v);
            let (ef, er) = (
                rel(got.f, f, scale_f(r, v)),
                rel(got.f_r, f_r, scale_fr(r, v)),
            );
            if ef > 1e-8 || er > 1e-8 {
                println!(
                    "R={r} V={v}: F {} vs {f} ({ef:.1e}), F_R {} vs {f_r} ({er:.1e})",
                    got.f, got.f_r
                );
            }
            wf = wf.max(ef);
            wr = wr.max(er);
            n += 1;
        }
    }
    println!("direct integration, {n} points: worst err F {wf:.2e}, F_R {wr:.2e}");
    assert!(wf < 5e-8 && wr < 5e-8);
}

#[test]
fn green_function_satisfies_free_surface_condition() {
    // ∂G/∂z − K G = 0 on z = 0 for the full G (Rankine pair + wave part), checked both with
    // the analytic z-derivative and with a central finite difference.
    for &k in &[0.05, 0.4, 2.0] {
        let g = DeepWaterGreen::new(k).unwrap();
        for &(r, zeta) in &[
            (0.3, -0.2),
            (1.0, -1.0),
            (4.0, -0.5),
            (7.5, -3.0),
            (40.0, -0.1),
            (0.05, -6.0),
        ] {
            let at = |z: f64| g.total(r, z, zeta);
            let g0 = at(0.0);
            let h = 1e-4 * (1.0 / k).min(r.hypot(zeta));
            let fd = (at(h).value - at(-h).value) / (2.0 * h);
            let scale = (k * g0.value).norm().max(1.0 / r.hypot(zeta).powi(2));
            let res_analytic = (g0.d_dz - k * g0.value).norm() / scale;
            let res_fd = (fd - k * g0.value).norm() / scale;
            println!("K={k} r={r} ζ={zeta}: |G_z − KG|/scale analytic {res_analytic:.1e}, FD {res_fd:.1e}");
            assert!(res_analytic < 1e-8, "{res_analytic}");
            // FD error O(h²) ≈ 1e-8 relative, plus rounding 1e-16/1e-4
            assert!(res_fd < 1e-6, "{res_fd}");
        }
    }
}

#[test]
fn derivatives_match_finite_differences() {
    let k = 0.7;
    let g = DeepWaterGreen::new(k).unwrap();
    let mut worst = 0.0_f64;
    for &(r, z, zeta) in &[
        (0.2, -0.1, -0.3),
        (2.0, -1.0, -0.5),
        (4.4, -0.05, -0.02),
        (30.0, -2.0, -1.0),
        (45.0, -0.01, -0.02),
        (0.5, -20.0, -25.0),
    ] {
        let w = g.wave_part(r, z, zeta);
        let h = 1e-5;
        let dr =
            (g.wave_part(r + h, z, zeta).value - g.wave_part(r - h, z, zeta).value) / (2.0 * h);
        let dz =
            (g.wave_part(r, z + h, zeta).value - g.wave_part(r, z - h, zeta).value) / (2.0 * h);
        let scale = w.d_dr.norm().max(w.d_dz.norm()).max(k * k * 1e-3);
        let e = ((dr - w.d_dr).norm() / scale).max((dz - w.d_dz).norm() / scale);
        worst = worst.max(e);
        assert!(e < 1e-5, "r={r} z={z} ζ={zeta}: {e}");
    }
    println!("derivatives vs FD: worst {worst:.1e}");
}

#[test]
fn radiation_condition_exp_plus_i_omega_t() {
    // With exp(+iωt) the wave part must be outgoing, ~ −2πiK e^V H0^(2)(Kr) ∝ e^{−iKr}:
    // ∂G/∂r + iK G → 0 while ∂G/∂r − iK G does not.
    let k = 1.3;
    let g = DeepWaterGreen::new(k).unwrap();
    let (z, zeta) = (-0.3, -0.5);
    for &kr in &[200.0, 400.0, 1500.0] {
        let r = kr / k;
        let w = g.wave_part(r, z, zeta);
        let out = (w.d_dr + Complex64::i() * k * w.value).norm() / (k * w.value.norm());
        let inc = (w.d_dr - Complex64::i() * k * w.value).norm() / (k * w.value.norm());
        println!("KR={kr}: outgoing residual {out:.2e}, incoming residual {inc:.2e}");
        // the non-oscillatory 1/D part decays faster than the wave (~1/√(KR)) by 1/√(KR)
        assert!(out < 1.5 / kr.sqrt() && inc > 1.5);
        // Against the asymptote: G_w + 2πiK e^V H0^(2) is the non-oscillatory −2K/D + O(D^-2).
        let v = k * (z + zeta);
        let h2 = Complex64::new(puruspe::Jn(0, kr), -puruspe::Yn(0, kr));
        let rest = w.value + Complex64::i() * 2.0 * PI * k * v.exp() * h2;
        let d = (kr * kr + v * v).sqrt();
        assert!(
            (rest - Complex64::new(-2.0 * k / d, 0.0)).norm() < 2.0 * k * 2.0 / (d * d),
            "{rest}"
        );
    }
}

#[test]
fn deep_water_green_is_send_sync_and_rejects_bad_k() {
    fn assert_send_sync<T: Send + Sync>() {}
    assert_send_sync::<DeepWaterGreen>();
    for bad in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        let e = DeepWaterGreen::new(bad).unwrap_err().to_string();
        assert!(e.contains("k") && e.contains("> 0"), "{e}");
    }
    assert!(DeepWaterGreen::from_omega(-1.0, 9.81)
        .unwrap_err()
        .to_string()
        .contains("omega"));
    let g = DeepWaterGreen::from_omega(2.0, 9.81).unwrap();
    assert!((g.k() - 4.0 / 9.81).abs() < 1e-15);
}

/// Struve H0(x) = (2/π) ∫_0^{π/2} sin(x cos θ) dθ (test-side quadrature).
fn struve_h0(x: f64) -> f64 {
    let width = (0.5 / x.max(1.0)).min(0.2);
    2.0 / PI * integrate(0.0, PI / 2.0, width, &|t| (x * t.cos()).sin())
}

/// Ei(x) = γ + ln x + Σ xⁿ/(n·n!) for 0 < x ≤ 40 (test-side series).
fn ei(x: f64) -> f64 {
    let (mut term, mut sum) = (1.0, 0.0);
    for n in 1..400 {
        term *= x / n as f64;
        sum += term / n as f64;
        if term / (n as f64) < 1e-18 * sum {
            break;
        }
    }
    0.577_215_664_901_532_9 + x.ln() + sum
}

#[test]
fn closed_forms_on_the_free_surface_and_on_the_axis() {
    // V = 0: F(R, 0) = −(π/2)[H0(R) + Y0(R)]
    let mut worst = 0.0_f64;
    for &r in &[
        0.001, 0.05, 0.5, 2.9, 3.1, 7.0, 18.5, 29.95, 30.05, 33.0, 150.0,
    ] {
        let want = -PI / 2.0 * (struve_h0(r) + puruspe::Yn(0, r));
        let got = wave_integral(r, 0.0);
        let got_m = wave_integral(r, -1e-13); // V → 0⁻ is continuous
        let s = scale_f(r, 0.0);
        worst = worst.max(rel(got.f, want, s)).max(rel(got_m.f, want, s));
    }
    println!("V = 0 against Struve/Bessel closed form: worst {worst:.1e}");
    assert!(worst < 5e-8);
    // R = 0: F(0, V) = −e^V Ei(−V), F_R = 0
    let mut worst = 0.0_f64;
    for &v in &[
        -1e-5_f64, -0.02, -0.7, -2.5, -9.0, -17.0, -29.0, -31.0, -40.0,
    ] {
        let want = -v.exp() * ei(-v);
        let got = wave_integral(0.0, v);
        let near = wave_integral(1e-9, v);
        worst = worst
            .max(rel(got.f, want, 1.0 / -v))
            .max(rel(near.f, want, 1.0 / -v));
        assert_eq!(got.f_r, 0.0);
        // F_R → −R/(D(D − V)) · (1 + O(D)) near the axis: ≈ R/(2V²)
        let lead_r = -1e-9 / (2.0 * v * v);
        assert!(
            (near.f_r - lead_r).abs() < 1e-8 + 0.5 * lead_r.abs(),
            "{} {lead_r}",
            near.f_r
        );
    }
    println!("R = 0 against −e^V Ei(−V): worst {worst:.1e}");
    assert!(worst < 5e-8);
}

#[test]
fn logarithmic_singularity_at_the_origin() {
    // F = −e^V [ln((D − V)/2) + γ + D] + O(D² ln D) (series of Y0 and of ∫e^s/√(R²+s²)ds).
    for &d in &[1e-3, 1e-6, 1e-10] {
        for &theta in &[0.0, 0.4, 1.0, 1.5, PI / 2.0] {
            let (r, v) = (d * f64::sin(theta), -d * f64::cos(theta));
            let w = wave_integral(r, v);
            let lead = -v.exp() * (((d - v) / 2.0).ln() + 0.577_215_664_901_532_9 + d);
            let tol = 5.0 * d * d * (1.0 + d.ln().abs()) + 5e-8;
            assert!(
                (w.f - lead).abs() < tol,
                "D={d} θ={theta}: {} vs {lead}",
                w.f
            );
            // F_R ≈ −R/(D(D − V)) (from the logarithm) + O(1)
            let lead_r = -r / (d * (d - v));
            assert!(
                (w.f_r - lead_r).abs() < 2.0,
                "D={d} θ={theta}: {} vs {lead_r}",
                w.f_r
            );
        }
    }
}

/// The residue factors `π e^V J0(R)`, `−π e^V J1(R)` that the fast path interpolates from its
/// tables (same stencil as `F`) against the Bessel functions, over both tables' regions and
/// across the far-field switch. 6-point Lagrange on steps 0.1 (Cartesian) and 0.05 × 1/64
/// (polar): about 0.005 h^6 max|f^(6)| inside a cell, 0.02 h^6 in the one-sided edge cells,
/// with |f^(6)| ≲ 1 for e^V and J0, J1 — below 3e-8 absolute (the function is ≤ π).
#[test]
fn tabulated_residue_factors_match_bessel_functions() {
    let mut worst = (0.0_f64, 0.0_f64);
    let mut n = 0;
    for i in 0..=400 {
        for j in 0..=200 {
            let r = i as f64 * 0.0797 + 1e-3;
            let v = -(j as f64 * 0.1613 + 1e-3);
            if r.hypot(v) > 31.0 {
                continue;
            }
            let w = wave_integral(r, v);
            let ej0 = PI * v.exp() * puruspe::Jn(0, r);
            let ej1 = -PI * v.exp() * puruspe::Jn(1, r);
            worst.0 = worst.0.max((w.residue - ej0).abs());
            worst.1 = worst.1.max((w.residue_r - ej1).abs());
            assert!((w.residue_v - w.residue).abs() == 0.0);
            n += 1;
        }
    }
    println!(
        "{n} points: worst |π e^V J0| error {:.2e}, |π e^V J1| {:.2e}",
        worst.0, worst.1
    );
    assert!(worst.0 < 3e-8 && worst.1 < 3e-8, "{worst:?}");
}
