//! Acceptance tests of the BEM solver (issue 5): the heaving hemisphere against Hulme's
//! Table 3.1, convergence, identities (symmetry of A and B, B ≥ 0, Haskind), symmetries,
//! finite depth → deep water, several bodies, bad input. Meshes are kept small (CI budget);
//! the larger studies are in `examples/` and `docs/validation.md`.

use std::f64::consts::PI;

use wec_bem::mesh::generate::{hemisphere, vertical_cylinder, Axisymmetric, ConicalFloat};
use wec_bem::{solve, BemError, Body, Mesh, Point, Problem, SolverOptions, Symmetry};
use wec_hydro::hemisphere::{TABLE_ADDED_MASS_STAR, TABLE_DAMPING_STAR, TABLE_KA};
use wec_hydro::{Depth, Mode};

const G: f64 = 9.81;
const RHO: f64 = 1000.0;

/// Largest modulus of a complex vector.
fn cmax(v: &nalgebra::DVector<num_complex::Complex64>) -> f64 {
    v.iter().map(|x| x.norm()).fold(0.0, f64::max)
}

fn table(ka: f64) -> (f64, f64) {
    let i = TABLE_KA
        .iter()
        .position(|&k| (k - ka).abs() < 1e-12)
        .expect("a Table 3.1 node");
    (TABLE_ADDED_MASS_STAR[i], TABLE_DAMPING_STAR[i])
}

/// Heaving hemisphere of radius 1 with rotational symmetry, optionally with a lid.
fn hemisphere_problem(n_theta: usize, n_phi: usize, lid: bool) -> Problem {
    let h = hemisphere(1.0, n_theta, n_phi).unwrap();
    let sym = Symmetry::Rotation(n_theta);
    let mut body = Body::new("hemisphere", h.mesh(sym).unwrap().part).with_modes(&[Mode::Heave]);
    if lid {
        body = body.with_lid(h.lid(0.0, n_phi / 2 + 1, sym).unwrap().part);
    }
    Problem {
        bodies: vec![body],
        symmetry: sym,
    }
}

fn opts() -> SolverOptions {
    SolverOptions {
        density: RHO,
        gravity: G,
        zero_frequency: true,
        ..Default::default()
    }
}

/// Table 3.1 within 1 % for ka ∈ [0.1, 3] and within 2 % up to ka = 5 with the irregular
/// frequencies removed (lid), at the 96 × 36 mesh (3456 panels; 64 × 24 already meets the
/// table tolerances, but its direct excitation at ka = 5 is 2.4 % off Haskind's); A*(0) and
/// A*(∞) within 1 %.
/// Haskind's excitation agrees with the direct one within 2 %.
#[test]
fn heaving_hemisphere_matches_table_3_1() {
    let ka = [0.1, 0.3, 0.6, 1.0, 1.6, 2.0, 2.5, 3.0, 4.0, 5.0];
    let omega: Vec<f64> = ka.iter().map(|k| (k * G).sqrt()).collect();
    let r = solve(&hemisphere_problem(96, 36, true), &omega, &opts()).unwrap();
    let m = RHO * 2.0 / 3.0 * PI;
    for (i, &k) in ka.iter().enumerate() {
        let (a_ref, b_ref) = table(k);
        let a = r.hydro.added_mass[i][(0, 0)] / m;
        let b = r.hydro.radiation_damping[i][(0, 0)] / (m * omega[i]);
        let tol = if k <= 3.0 { 0.01 } else { 0.02 };
        assert!(
            (a / a_ref - 1.0).abs() < tol,
            "ka = {k}: A* = {a} vs {a_ref}"
        );
        assert!(
            (b / b_ref - 1.0).abs() < tol,
            "ka = {k}: B* = {b} vs {b_ref}"
        );
        let direct = r.hydro.excitation[0][i][0];
        let haskind = r.haskind[0][i][0];
        assert!(
            (haskind - direct).norm() < 0.02 * direct.norm(),
            "ka = {k}: Haskind {haskind} vs direct {direct}"
        );
        // Axisymmetric body in deep water (3.40): B = ω³|Γ|²/(2ρg³).
        let b_haskind = omega[i].powi(3) * direct.norm_sqr() / (2.0 * RHO * G.powi(3));
        let b_direct = r.hydro.radiation_damping[i][(0, 0)];
        assert!((b_haskind / b_direct - 1.0).abs() < 0.03, "ka = {k}");
    }
    let a0 = r.hydro.added_mass_zero.as_ref().unwrap()[(0, 0)] / m;
    let ainf = r.hydro.added_mass_infinite.as_ref().unwrap()[(0, 0)] / m;
    assert!((a0 / 0.8310 - 1.0).abs() < 0.01, "A*(0) = {a0}");
    assert!((ainf / 0.5 - 1.0).abs() < 0.01, "A*(∞) = {ainf}");
    assert_eq!(r.n_panels, 96 * 36);
}

/// Refinement: the error of A*(∞) falls by ≈ 4 per halving of the panel size (O(h²)), and
/// A*, B* at ka = 1 converge monotonically to the table.
#[test]
fn hemisphere_converges_under_refinement() {
    let omega = [G.sqrt()];
    let m = RHO * 2.0 / 3.0 * PI;
    let (a_ref, b_ref) = table(1.0);
    let mut e_inf = Vec::new();
    let mut e_a = Vec::new();
    let mut e_b = Vec::new();
    for (nt, np) in [(16, 6), (32, 12), (64, 24)] {
        let o = SolverOptions {
            diffraction: false,
            ..opts()
        };
        let r = solve(&hemisphere_problem(nt, np, false), &omega, &o).unwrap();
        e_inf.push((r.hydro.added_mass_infinite.as_ref().unwrap()[(0, 0)] / m - 0.5).abs());
        e_a.push((r.hydro.added_mass[0][(0, 0)] / m - a_ref).abs());
        e_b.push((r.hydro.radiation_damping[0][(0, 0)] / (m * omega[0]) - b_ref).abs());
    }
    for w in e_inf.windows(2) {
        let ratio = w[0] / w[1];
        assert!(ratio > 3.0 && ratio < 5.5, "A*(∞) errors {e_inf:?}");
    }
    assert!(e_a[0] > e_a[1] && e_a[1] > e_a[2], "{e_a:?}");
    assert!(e_b[0] > e_b[1] && e_b[1] > e_b[2], "{e_b:?}");
}

fn six_dof_options() -> SolverOptions {
    SolverOptions {
        density: RHO,
        gravity: G,
        headings: vec![0.0, 30f64.to_radians()],
        ..Default::default()
    }
}

/// The same hemisphere meshed in full, with one and two mirror planes and with rotational
/// symmetry gives the same coefficients (all 6 DOFs, oblique heading, with a lid).
#[test]
fn full_mirror_and_rotational_symmetry_agree() {
    let h = hemisphere(1.0, 16, 5).unwrap();
    let omega = [1.5, 3.0];
    let run = |sym: Symmetry| {
        let body = Body::new("h", h.mesh(sym).unwrap().part)
            .with_lid(h.lid(0.0, 3, sym).unwrap().part)
            .with_rotation_centre(Point::new(0.0, 0.0, -0.2));
        solve(
            &Problem {
                bodies: vec![body],
                symmetry: sym,
            },
            &omega,
            &six_dof_options(),
        )
        .unwrap()
    };
    let full = run(Symmetry::None);
    let scale_a = full.hydro.added_mass[0].amax();
    let scale_f = cmax(&full.hydro.excitation[0][0]);
    for sym in [
        Symmetry::MirrorY,
        Symmetry::MirrorX,
        Symmetry::MirrorXY,
        Symmetry::Rotation(16),
        Symmetry::Rotation(8),
    ] {
        let r = run(sym);
        assert_eq!(r.n_panels, full.n_panels, "{sym:?}");
        for i in 0..omega.len() {
            let da = (&r.hydro.added_mass[i] - &full.hydro.added_mass[i]).amax();
            let db = (&r.hydro.radiation_damping[i] - &full.hydro.radiation_damping[i]).amax();
            assert!(
                da < 1e-9 * scale_a && db < 1e-9 * scale_a,
                "{sym:?}: {da} {db}"
            );
            for h in 0..2 {
                let df = cmax(&(&r.hydro.excitation[h][i] - &full.hydro.excitation[h][i]));
                assert!(df < 1e-9 * scale_f, "{sym:?}: heading {h}: {df}");
            }
        }
        let dinf = (r.hydro.added_mass_infinite.as_ref().unwrap()
            - full.hydro.added_mass_infinite.as_ref().unwrap())
        .amax();
        assert!(dinf < 1e-9 * scale_a);
    }
}

/// A truncated cylinder off the origin (so every coupling is non-zero) and a second body:
/// A and B symmetric, diag B ≥ 0, Haskind = direct excitation within 2 %.
#[test]
fn identities_for_two_bodies_in_six_dof() {
    let c = vertical_cylinder(1.0, 1.5, 16, 4, 3).unwrap();
    let m1 = c
        .mesh(Symmetry::None)
        .unwrap()
        .part
        .translated(Point::new(1.0, 0.5, 0.0));
    let m2 = hemisphere(0.7, 16, 5)
        .unwrap()
        .mesh(Symmetry::None)
        .unwrap()
        .part
        .translated(Point::new(-2.5, 0.0, 0.0));
    let problem = Problem {
        bodies: vec![Body::new("cyl", m1), Body::new("hemi", m2)],
        symmetry: Symmetry::None,
    };
    let omega = [1.0, 2.0, 3.0];
    let r = solve(&problem, &omega, &six_dof_options()).unwrap();
    assert_eq!(r.hydro.n(), 12);
    assert_eq!(r.hydro.dofs[7].body, 1);
    for (i, w) in omega.iter().enumerate() {
        let a = &r.hydro.added_mass[i];
        let b = &r.hydro.radiation_damping[i];
        let (sa, sb) = (a.amax(), b.amax());
        // The discrete operator is not exactly symmetric: asymmetry is a discretisation error.
        assert!(
            (a - a.transpose()).amax() < 0.02 * sa,
            "A asymmetric at ω = {}",
            w
        );
        assert!(
            (b - b.transpose()).amax() < 0.02 * sb,
            "B asymmetric at ω = {}",
            w
        );
        for d in 0..12 {
            assert!(b[(d, d)] > -1e-6 * sb, "B[{d}][{d}] = {}", b[(d, d)]);
        }
        for h in 0..2 {
            let e = &r.hydro.excitation[h][i];
            let k = &r.haskind[h][i];
            let scale = cmax(e);
            for d in 0..12 {
                // Compare where the force is not negligible against the largest component.
                if e[d].norm() > 0.05 * scale {
                    assert!(
                        (k[d] - e[d]).norm() < 0.02 * e[d].norm(),
                        "ω = {}, heading {h}, dof {d}: Haskind {} vs {}",
                        w,
                        k[d],
                        e[d]
                    );
                }
            }
        }
    }
    // Hydrostatics of the cylinder: C33 = ρ g S.
    let s = 8.0 * (2.0 * PI / 16.0).sin(); // polygonal waterplane
    assert!((r.hydro.hydrostatic_stiffness[(2, 2)] - RHO * G * s).abs() < 1e-6 * RHO * G * s);
}

/// Finite-depth coefficients tend to the deep-water ones as h grows.
#[test]
fn finite_depth_tends_to_deep_water() {
    let c = vertical_cylinder(1.0, 1.0, 16, 3, 3).unwrap();
    let sym = Symmetry::Rotation(16);
    let problem = Problem {
        bodies: vec![
            Body::new("cyl", c.mesh(sym).unwrap().part).with_modes(&[Mode::Surge, Mode::Heave])
        ],
        symmetry: sym,
    };
    // K a = 0.4 and 0.9: K h = 0.8 … 18 over the depths below.
    let omega = [2.0, 3.0];
    let base = |depth| SolverOptions {
        density: RHO,
        gravity: G,
        depth,
        ..Default::default()
    };
    let deep = solve(&problem, &omega, &base(Depth::Infinite)).unwrap();
    let mut prev = f64::INFINITY;
    for h in [2.0, 6.0, 20.0] {
        let r = solve(&problem, &omega, &base(Depth::Finite(h))).unwrap();
        let mut diff: f64 = 0.0;
        for i in 0..omega.len() {
            let a = (&r.hydro.added_mass[i] - &deep.hydro.added_mass[i]).amax()
                / deep.hydro.added_mass[i].amax();
            let b = (&r.hydro.radiation_damping[i] - &deep.hydro.radiation_damping[i]).amax()
                / deep.hydro.radiation_damping[i].amax();
            let f = cmax(&(&r.hydro.excitation[0][i] - &deep.hydro.excitation[0][i]))
                / cmax(&deep.hydro.excitation[0][i]);
            diff = diff.max(a).max(b).max(f);
        }
        assert!(diff < prev, "h = {h}: {diff} not below {prev}");
        prev = diff;
    }
    assert!(prev < 0.01, "h = 20: relative difference {prev}");
    // A(∞) with the sea-bed image series tends to the deep-water A(∞) as well.
    let r = solve(&problem, &omega, &base(Depth::Finite(20.0))).unwrap();
    let (a, b) = (
        r.hydro.added_mass_infinite.unwrap(),
        deep.hydro.added_mass_infinite.unwrap(),
    );
    assert!((a - &b).amax() < 2e-3 * b.amax());
}

/// The float of Exercise 3.3 with the long cylinder of body 2 through it: submerged volume
/// 3.031 a³, A22 beside the semi-infinite cylinder's 0.6897 π ρ b³, B11 ≥ 0.
#[test]
fn exercise_3_3_two_body_device() {
    let a = 1.0;
    let f = ConicalFloat::exercise_3_3(a);
    let nt = 24;
    let sym = Symmetry::Rotation(nt);
    let float = f.wetted(nt, 6, 5).unwrap();
    let d = 10.0 * a;
    let inner = f.inner_cylinder(d, nt, 30, 4).unwrap();
    let lid = f
        .closed(nt, 6, 5, 6)
        .unwrap()
        .lid(0.0, 3, sym)
        .unwrap()
        .part;
    let problem = Problem {
        bodies: vec![
            Body::new("float", float.mesh(sym).unwrap().part)
                .with_modes(&[Mode::Heave])
                .with_lid(lid),
            Body::new("spar", inner.mesh(sym).unwrap().part).with_modes(&[Mode::Heave]),
        ],
        symmetry: sym,
    };
    let tstar = [4.0, 8.0];
    let omega: Vec<f64> = tstar
        .iter()
        .map(|t| 2.0 * PI / t * (G / a).sqrt())
        .collect();
    let r = solve(&problem, &omega, &opts()).unwrap();
    assert!((r.hydrostatics[0].volume - f.volume() * polygon_factor(nt)).abs() < 1e-9);
    assert!((f.volume() - 3.031).abs() < 5e-4);
    let b = 0.4 * a;
    let a22_ref = 0.6897 * PI * RHO * b.powi(3);
    for i in 0..omega.len() {
        let a22 = r.hydro.added_mass[i][(1, 1)];
        assert!(
            (a22 / a22_ref - 1.0).abs() < 0.05,
            "A22 = {a22} vs {a22_ref}"
        );
        assert!(r.hydro.radiation_damping[i][(0, 0)] > 0.0);
    }
}

/// Area factor of a regular n-gon inscribed in a circle.
fn polygon_factor(n: usize) -> f64 {
    let t = 2.0 * PI / n as f64;
    t.sin() / t
}

#[test]
fn bad_input_gives_clear_errors() {
    let h = hemisphere(1.0, 8, 3).unwrap();
    let mesh = h.mesh(Symmetry::None).unwrap().part;
    let plain = |m: Mesh| Problem {
        bodies: vec![Body::new("b", m)],
        symmetry: Symmetry::None,
    };
    let o = SolverOptions::default();
    // A frequency ≤ 0.
    let e = solve(&plain(mesh.clone()), &[1.0, 0.0], &o).unwrap_err();
    assert!(matches!(e, BemError::OutOfRange { .. }), "{e}");
    assert!(e.to_string().contains("omega[1]"), "{e}");
    // Inward normals.
    let e = solve(&plain(mesh.flipped()), &[1.0], &o).unwrap_err();
    assert!(
        e.to_string().contains("into the body") || e.to_string().contains("volume"),
        "{e}"
    );
    // An open mesh: drop the bottom triangles.
    let mut open = mesh.clone();
    open.faces.truncate(open.faces.len() - 8);
    let e = solve(&plain(open), &[1.0], &o).unwrap_err();
    assert!(e.to_string().contains("not closed"), "{e}");
    // Panels above the water.
    let e = solve(
        &plain(mesh.translated(Point::new(0.0, 0.0, 0.3))),
        &[1.0],
        &o,
    )
    .unwrap_err();
    assert!(e.to_string().contains("above the free surface"), "{e}");
    // A sector that is not the stored part of its symmetry.
    let e = solve(
        &Problem {
            bodies: vec![Body::new("b", mesh.clone())],
            symmetry: Symmetry::Rotation(8),
        },
        &[1.0],
        &o,
    )
    .unwrap_err();
    assert!(e.to_string().contains("outside the region"), "{e}");
    // Bad options.
    let e = solve(
        &plain(mesh),
        &[1.0],
        &SolverOptions {
            density: -1.0,
            ..Default::default()
        },
    )
    .unwrap_err();
    assert!(e.to_string().contains("density"), "{e}");
    let _ = Axisymmetric::new(vec![[1.0, 0.0], [1.0, 0.5]], 8).unwrap_err();
}
