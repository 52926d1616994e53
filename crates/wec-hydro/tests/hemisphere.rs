//! The analytic heaving hemisphere against the chapter's Table 3.1 (MODEL.md §3).

use std::f64::consts::PI;

use wec_hydro::hemisphere::{
    added_mass_star_large_asymptote, added_mass_star_small_asymptote, damping_star_large_asymptote,
    damping_star_small_asymptote, KA_LARGE_SWITCH, KA_SMALL_SWITCH, TABLE_ADDED_MASS_STAR,
    TABLE_DAMPING_STAR, TABLE_KA,
};
use wec_hydro::{added_mass_star, damping_star, Dof, Hemisphere, HydroError, Hydrodynamics};

/// Table 3.1 transcribed independently of the library constants (one line per node:
/// ka, A*, B*), checked against the chapter text value by value.
const TABLE_3_1: &str = "
0 0.8310 0
0.05 0.8764 0.1036
0.1 0.8627 0.1816
0.2 0.7938 0.2793
0.3 0.7157 0.3254
0.4 0.6452 0.3410
0.5 0.5861 0.3391
0.6 0.5381 0.3271
0.7 0.4999 0.3098
0.8 0.4698 0.2899
0.9 0.4464 0.2691
1.0 0.4284 0.2484
1.2 0.4047 0.2096
1.4 0.3924 0.1756
1.6 0.3871 0.1469
1.8 0.3864 0.1229
2.0 0.3884 0.1031
2.5 0.3988 0.0674
3.0 0.4111 0.0452
4.0 0.4322 0.0219
5.0 0.4471 0.0116
6.0 0.4574 0.0066
7.0 0.4647 0.0040
8.0 0.4700 0.0026
9.0 0.4740 0.0017
10.0 0.4771 0.0012
";

fn table() -> Vec<(f64, f64, f64)> {
    TABLE_3_1
        .lines()
        .filter(|l| !l.trim().is_empty())
        .map(|l| {
            let v: Vec<f64> = l.split_whitespace().map(|x| x.parse().unwrap()).collect();
            (v[0], v[1], v[2])
        })
        .collect()
}

#[test]
fn library_constants_match_the_transcription() {
    let t = table();
    assert_eq!(t.len(), 26);
    assert_eq!(TABLE_KA.len(), 26);
    for (i, &(ka, a, b)) in t.iter().enumerate() {
        assert_eq!(TABLE_KA[i], ka);
        assert_eq!(TABLE_ADDED_MASS_STAR[i], a);
        assert_eq!(TABLE_DAMPING_STAR[i], b);
    }
}

#[test]
fn table_reproduced_at_every_node_to_four_decimals() {
    for (ka, a, b) in table() {
        let (ai, bi) = (added_mass_star(ka), damping_star(ka));
        assert!((ai - a).abs() < 0.5e-4, "A*({ka}) = {ai}, table {a}");
        assert!((bi - b).abs() < 0.5e-4, "B*({ka}) = {bi}, table {b}");
        // In fact exact to round-off: the interpolant passes through the nodes.
        assert!((ai - a).abs() < 1e-12 && (bi - b).abs() < 1e-12);
    }
    assert_eq!(added_mass_star(f64::INFINITY), 0.5);
    assert_eq!(damping_star(f64::INFINITY), 0.0);
    assert!((added_mass_star(1e8) - 0.5).abs() < 1e-8);
    assert!(damping_star(1e4) < 1e-14);
    assert!(added_mass_star(-1.0).is_nan() && damping_star(f64::NAN).is_nan());
}

/// Relative differences `asymptote/table − 1` at the table nodes where the printed formula
/// is meant to hold (edge node included).
fn overlaps() -> Vec<(&'static str, f64, f64, f64)> {
    let mut out = Vec::new();
    for (ka, a, b) in table() {
        if ka <= 0.1 {
            out.push(("A* small", ka, added_mass_star_small_asymptote(ka), a));
        }
        if ka >= 8.0 {
            out.push(("A* large", ka, added_mass_star_large_asymptote(ka), a));
        }
        if ka > 0.0 && ka <= 0.2 {
            out.push(("B* small", ka, damping_star_small_asymptote(ka), b));
        }
        if ka >= 5.0 {
            out.push(("B* large", ka, damping_star_large_asymptote(ka), b));
        }
    }
    out
}

#[test]
fn asymptotes_agree_with_table_where_they_overlap() {
    for (name, ka, asym, tab) in overlaps() {
        let rel = asym / tab - 1.0;
        println!(
            "{name:9} ka = {ka:5}: asymptote {asym:.6}, table {tab:.4}, rel {:+.3} %, abs {:+.1e}",
            100.0 * rel,
            asym - tab
        );
        if name == "B* large" && (ka == 6.0 || ka == 7.0) {
            // The three-term large-ka damping formula bulges above the (smooth) table here:
            // +4.9 % at ka = 6 and +4.5 % at ka = 7, well beyond the table's rounding
            // (±5e-5). Reported, not hidden: assert the measured size of the disagreement.
            assert!(rel > 0.003 && rel < 0.06, "{name} at {ka}: {rel}");
            assert!((asym - tab).abs() > 0.5e-4);
        } else if name == "B* large" {
            // At ka = 5, 8, 9, 10 the table has 2–3 significant digits (rounding 0.4–4 %):
            // agreement within the rounding is all the table can show.
            assert!(
                (asym - tab).abs() <= 0.5e-4,
                "{name} at {ka}: {}",
                asym - tab
            );
        } else {
            assert!(rel.abs() < 0.003, "{name} at {ka}: {:.3} %", 100.0 * rel);
        }
    }
}

/// Derivative from one side by a second-order one-sided difference.
fn one_sided(f: &dyn Fn(f64) -> f64, x: f64, h: f64) -> f64 {
    (-3.0 * f(x) + 4.0 * f(x + h) - f(x + 2.0 * h)) / (2.0 * h)
}

#[test]
fn value_and_slope_continuous_across_switch_points_and_nodes() {
    let fs: [(&str, &dyn Fn(f64) -> f64); 2] = [
        ("A*", &|k| added_mass_star(k)),
        ("B*", &|k| damping_star(k)),
    ];
    // The asymptote switch points and every spline node.
    let mut points: Vec<f64> = vec![KA_SMALL_SWITCH, KA_LARGE_SWITCH];
    points.extend(TABLE_KA[2..TABLE_KA.len() - 1].iter());
    for (name, f) in fs {
        for &x in &points {
            let h = 1e-4 * x;
            let fx = f(x);
            let dl = one_sided(f, x, -h);
            let dr = one_sided(f, x, h);
            let scale = fx.abs().max(1e-3);
            let slope_scale = dl.abs().max(dr.abs()).max(scale / x);
            // Value: a step eps = 1e-9 x either side moves f by about |f'| eps; a jump would
            // not shrink with eps.
            let eps = 1e-9 * x;
            for side in [-eps, eps] {
                assert!(
                    (f(x + side) - fx).abs() < 2.0 * slope_scale * eps + 1e-14 * scale,
                    "{name} value jump at {x}"
                );
            }
            // Slope: second-order one-sided differences with h = 1e-4 x; their truncation
            // error (~ h² f'''/3) is far below 1e-5 of the slope scale for these pieces.
            assert!(
                (dl - dr).abs() < 1e-5 * slope_scale,
                "{name} slope jump at ka = {x}: left {dl}, right {dr}"
            );
        }
    }
}

#[test]
fn interpolant_follows_the_asymptotes_between_nodes() {
    // Between the table nodes inside the asymptotes' own ranges the spline stays within
    // 0.1 % of the formulas. (For A* on [0.05, 0.1] it sags up to 6.5e-4 below the formula,
    // ten times the formula's node error; the Kramers–Kronig check sides with the spline,
    // see tests/checks.rs and the doc of `added_mass_star`.)
    for i in 0..=20 {
        let ka = 0.05 + 0.05 * i as f64 / 20.0;
        let rel = added_mass_star(ka) / added_mass_star_small_asymptote(ka) - 1.0;
        assert!(rel.abs() < 1e-3, "A* at {ka}: {rel}");
        let ka = 0.05 + 0.15 * i as f64 / 20.0;
        let rel = damping_star(ka) / damping_star_small_asymptote(ka) - 1.0;
        assert!(rel.abs() < 1e-3, "B* at {ka}: {rel}");
        let ka = 8.0 + 2.0 * i as f64 / 20.0;
        let rel = added_mass_star(ka) / added_mass_star_large_asymptote(ka) - 1.0;
        assert!(rel.abs() < 5e-4, "A* at {ka}: {rel}");
    }
}

#[test]
fn hemisphere_model_coefficients() {
    let (a, rho, g) = (5.0, 1025.0, 9.81);
    let h = Hemisphere::new(a, rho, g).unwrap();
    let m = rho * 2.0 / 3.0 * PI * a.powi(3);
    assert!((h.mass() - m).abs() < 1e-9 * m);
    assert!((h.stiffness() - rho * g * PI * a * a).abs() < 1e-6);
    assert_eq!(h.dofs(), &[Dof::heave()]);
    assert_eq!(h.depth(), wec_waves::Depth::Infinite);
    assert_eq!(h.omega_range(), (0.0, f64::INFINITY));
    assert!((h.c_star_scale() - rho * a.powf(2.5) * g.sqrt()).abs() < 1e-9);
    for (ka, astar, bstar) in table().into_iter().skip(1) {
        let w = h.omega_from_ka(ka);
        assert!((h.ka(w) - ka).abs() < 1e-13 * ka);
        let am = h.added_mass(w)[(0, 0)];
        let b = h.radiation_damping(w)[(0, 0)];
        assert!((am / m - astar).abs() < 1e-12);
        assert!((b / (m * w) - bstar).abs() < 1e-12);
        // Haskind in deep water (3.40): |Γ|² = 2ρg³B/ω³; zero phase.
        let e = h.excitation(w, 0.7)[0];
        assert_eq!(e.im, 0.0);
        let hask = 2.0 * rho * g.powi(3) * b / w.powi(3);
        assert!((e.re * e.re / hask - 1.0).abs() < 1e-12, "{ka}");
    }
    assert!((h.added_mass_infinite().unwrap()[(0, 0)] - 0.5 * m).abs() < 1e-9);
    assert!((Hydrodynamics::mass(&h)[(0, 0)] - m).abs() < 1e-9);
    assert!((h.hydrostatic_stiffness()[(0, 0)] - h.stiffness()).abs() < 1e-9);
    // Long-wave limit of the excitation: ρ g S_cs (Froude–Krylov), exactly at ω = 0.
    let fk = rho * g * PI * a * a;
    assert!((h.excitation(0.0, 0.0)[0].re / fk - 1.0).abs() < 1e-12);
    assert!((h.excitation(1e-3, 0.0)[0].re / fk - 1.0).abs() < 1e-4);
    // T* = T √(g/a) ⇒ ka = (2π/T*)².
    let t_star = 6.1;
    assert!((h.ka(h.omega_from_t_star(t_star)) - (2.0 * PI / t_star).powi(2)).abs() < 1e-12);
}

#[test]
fn hemisphere_rejects_bad_parameters() {
    for (r, d, g, field) in [
        (0.0, 1025.0, 9.81, "radius"),
        (-1.0, 1025.0, 9.81, "radius"),
        (f64::NAN, 1025.0, 9.81, "radius"),
        (5.0, 0.0, 9.81, "density"),
        (5.0, f64::INFINITY, 9.81, "density"),
        (5.0, 1025.0, -9.81, "gravity"),
    ] {
        match Hemisphere::new(r, d, g) {
            Err(HydroError::OutOfRange {
                field: f, allowed, ..
            }) => {
                assert_eq!(f, field);
                assert!(allowed.contains("> 0"));
            }
            other => panic!("expected OutOfRange for {field}, got {other:?}"),
        }
    }
}
