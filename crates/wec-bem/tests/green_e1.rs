//! E1(z) against the mpmath fixture (tests/data/exp1_complex.csv, 1013 points).

use num_complex::Complex64;
use wec_bem::green::e1;
use wec_bem::green::e1::exp_e1;

fn fixture() -> Vec<[f64; 4]> {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/exp1_complex.csv");
    let text = std::fs::read_to_string(path).expect("fixture readable");
    text.lines()
        .filter(|l| !l.starts_with('#') && !l.starts_with("re_z"))
        .map(|l| {
            let v: Vec<f64> = l.split(',').map(|x| x.trim().parse().unwrap()).collect();
            [v[0], v[1], v[2], v[3]]
        })
        .collect()
}

#[test]
fn e1_matches_mpmath_fixture() {
    let rows = fixture();
    assert!(rows.len() > 1000);
    let mut worst = (0.0_f64, [0.0; 4]);
    let mut n_subnormal = 0;
    for row in &rows {
        let z = Complex64::new(row[0], row[1]);
        let want = Complex64::new(row[2], row[3]);
        let got = e1(z);
        // Values below the smallest normal double (|E1| < 2.2e-308, reached at Re z ≈ 700)
        // carry fewer than 53 bits in the fixture itself: compare them with an absolute
        // tolerance of a few subnormal ulps instead.
        if want.norm() < f64::MIN_POSITIVE {
            n_subnormal += 1;
            assert!((got - want).norm() < 1e-320, "z = {z}: {got} vs {want}");
            continue;
        }
        let err = (got - want).norm() / want.norm();
        if err > worst.0 {
            worst = (err, *row);
        }
    }
    println!("E1: {n_subnormal} subnormal values compared absolutely");
    println!(
        "E1: {} points, worst relative error {:.3e} at z = {} + {}i",
        rows.len(),
        worst.0,
        worst.1[0],
        worst.1[1]
    );
    // Double precision with the series' e² cancellation at |z| = 2 costs ~1 digit.
    assert!(worst.0 < 1e-13, "worst relative error {:e}", worst.0);
}

#[test]
fn e1_branch_sides_and_scaled_form() {
    // E1(−x ± i0) = −Ei(x) ∓ iπ
    for &x in &[0.5, 3.0, 25.0, 60.0] {
        let up = e1(Complex64::new(-x, 0.0));
        let down = e1(Complex64::new(-x, -0.0));
        assert!(
            (up.im + std::f64::consts::PI).abs() < 1e-12,
            "upper side at {x}: {up}"
        );
        assert!(
            (down.im - std::f64::consts::PI).abs() < 1e-12,
            "lower side at {x}: {down}"
        );
        assert!((up.re - down.re).abs() <= 1e-14 * up.re.abs());
    }
    // Scaled form agrees with e^z E1(z) where both are representable.
    for &(re, im) in &[
        (3.0, 4.0),
        (-50.0, 1.0),
        (-5.0, 20.0),
        (0.5, -0.2),
        (100.0, 0.0),
    ] {
        let z = Complex64::new(re, im);
        let a = exp_e1(z);
        let b = z.exp() * e1(z);
        assert!((a - b).norm() <= 1e-13 * b.norm(), "{z}: {a} vs {b}");
    }
    // Large |z| on the right: e^z E1(z) → 1/z.
    let z = Complex64::new(1e6, 1e6);
    assert!((exp_e1(z) * z - 1.0).norm() < 1e-6);
}

#[test]
fn e1_continuous_across_method_boundaries() {
    // Points straddling the switches between series, asymptotic series and continued
    // fraction: E1(z + δ) − E1(z) must equal ∫ E1' = −∫ e^{−t}/t dt ≈ −δ e^{−m}/m (midpoint m).
    let pts = [
        (-20.0, 3.0),
        (-39.0, 3.0),
        (-40.0, 1.0),
        (-45.0, 3.0),
        (2.0, 0.0),
        (-1.0, 1.7320508),
    ];
    for &(re, im) in &pts {
        for d in [Complex64::new(1e-4, 0.0), Complex64::new(0.0, 1e-4)] {
            let z = Complex64::new(re, im) - d * 0.5;
            let m = z + d * 0.5;
            let lhs = e1(z + d) - e1(z);
            let rhs = -d * (-m).exp() / m;
            assert!(
                (lhs - rhs).norm() <= 1e-7 * rhs.norm(),
                "at {m}: {lhs} vs {rhs}"
            );
        }
    }
}
