//! The compressed iterative solver (H-matrices with ACA, LSMR; `wec_bem::compressed`)
//! against the dense LU solver on the same whole meshes (issue 12): with the default
//! tolerances (ACA ε = 1e-6 per block, LSMR 1e-8 on the normal-equation residual) the
//! coefficients agree to a few 1e-6 of their scale. The test tolerance, 1e-4, is what the
//! two tolerances allow with margin: the error of φ is at most about cond(A) · (ε + tol),
//! and cond(A) of this second-kind equation with lid rows is of order 10–100.

use wec_bem::mesh::generate::{hemisphere, lid_from_waterline, rectangular_box, thin_plate};
use wec_bem::{
    solve_with_solver, BemResults, Body, LinearSolver, Mesh, Problem, SolverOptions, Symmetry,
};
use wec_hydro::{Depth, Mode};

fn compare(problem: &Problem, omega: &[f64], opts: &SolverOptions) -> (f64, f64, f64, f64) {
    let none = |_: usize, _: usize| {};
    let dense = solve_with_solver(problem, omega, opts, LinearSolver::Dense, &none).unwrap();
    let comp = solve_with_solver(
        problem,
        omega,
        opts,
        LinearSolver::Compressed(Default::default()),
        &none,
    )
    .unwrap();
    errors(&dense, &comp)
}

/// Largest differences relative to each quantity's largest magnitude over all frequencies:
/// added mass, damping, excitation, A(∞).
fn errors(d: &BemResults, c: &BemResults) -> (f64, f64, f64, f64) {
    let (hd, hc) = (&d.hydro, &c.hydro);
    let rel_mats = |a: &[nalgebra::DMatrix<f64>], b: &[nalgebra::DMatrix<f64>]| {
        let scale = a.iter().map(|m| m.amax()).fold(0.0, f64::max);
        a.iter()
            .zip(b)
            .map(|(x, y)| (x - y).amax())
            .fold(0.0, f64::max)
            / scale
    };
    let ea = rel_mats(&hd.added_mass, &hc.added_mass);
    let eb = rel_mats(&hd.radiation_damping, &hc.radiation_damping);
    let mut scale = 0.0f64;
    let mut diff = 0.0f64;
    for (xd, xc) in hd.excitation.iter().zip(&hc.excitation) {
        for (a, b) in xd.iter().zip(xc) {
            scale = scale.max(a.iter().map(|z| z.norm()).fold(0.0, f64::max));
            diff = diff.max((a - b).iter().map(|z| z.norm()).fold(0.0, f64::max));
        }
    }
    let einf = match (&hd.added_mass_infinite, &hc.added_mass_infinite) {
        (Some(a), Some(b)) => (a - b).amax() / a.amax(),
        _ => 0.0,
    };
    (ea, eb, diff / scale, einf)
}

fn whole(mesh: Mesh, lid: Option<Mesh>, modes: &[Mode]) -> Problem {
    let mut body = Body::new("body", mesh).with_modes(modes);
    if let Some(l) = lid {
        body = body.with_lid(l);
    }
    Problem {
        bodies: vec![body],
        symmetry: Symmetry::None,
    }
}

/// A box barge 4 × 2 × 1 m (632 panels, lid), six DOF, two headings, deep water, across the
/// irregular-frequency range of the box (first near K ≈ 1.6 /m).
#[test]
fn compressed_matches_dense_on_a_box_barge_with_lid() {
    let mesh = rectangular_box(4.0, 2.0, 1.0, 20, 10, 6).unwrap();
    let lid = lid_from_waterline(&mesh, 4).unwrap();
    let problem = whole(mesh, Some(lid), &Mode::ALL);
    let opts = SolverOptions {
        density: 1000.0,
        gravity: 9.81,
        headings: vec![0.0, 0.7],
        ..Default::default()
    };
    let omega = [1.0, 2.5, 4.0, 6.0];
    let (ea, eb, ef, einf) = compare(&problem, &omega, &opts);
    println!("box: A {ea:.2e}, B {eb:.2e}, F {ef:.2e}, A(inf) {einf:.2e}");
    assert!(ea < 1e-4 && eb < 1e-4 && ef < 1e-4 && einf < 1e-4);
}

/// The hemisphere without symmetry (32 × 12 panels, lid) in finite depth h = 3 m: the
/// finite-depth kernel and its sea-bed image through the compressed route.
#[test]
fn compressed_matches_dense_on_a_hemisphere_in_finite_depth() {
    let h = hemisphere(1.0, 32, 12).unwrap();
    let mesh = h.mesh(Symmetry::None).unwrap().part;
    let lid = h.lid(0.0, 7, Symmetry::None).unwrap().part;
    let problem = whole(mesh, Some(lid), &[Mode::Surge, Mode::Heave, Mode::Pitch]);
    let opts = SolverOptions {
        density: 1000.0,
        gravity: 9.81,
        depth: Depth::Finite(3.0),
        headings: vec![0.3],
        ..Default::default()
    };
    let (ea, eb, ef, einf) = compare(&problem, &[0.8, 2.0, 4.5], &opts);
    println!("hemisphere h = 3 m: A {ea:.2e}, B {eb:.2e}, F {ef:.2e}, A(inf) {einf:.2e}");
    assert!(ea < 1e-4 && eb < 1e-4 && ef < 1e-4 && einf < 1e-4);
}

/// The OSWEC-like thin flap of the whole-mesh benchmark (bench/capytaine/whole.py: 18 m
/// wide, 1.8 m thick, 9 m draught, pitch about the bottom edge; 28 × 14 panels a face,
/// 896 panels, lid), surge and pitch, head seas. Before ACA's sampled check the compressed
/// route lost the coupling of the plate's two faces in blocks of the double-layer kernel
/// (`compressed::aca`) and was 3 % off in B55 here (10–84 % at 3840 panels).
#[test]
fn compressed_matches_dense_on_a_thin_flap() {
    let mesh = thin_plate(18.0, 1.8, 9.0, 28, 14).unwrap();
    let lid = lid_from_waterline(&mesh, 2).unwrap();
    let body = Body::new("flap", mesh)
        .with_modes(&[Mode::Surge, Mode::Pitch])
        .with_lid(lid)
        .with_rotation_centre(wec_bem::mesh::Point::new(0.0, 0.0, -9.0));
    let problem = Problem {
        bodies: vec![body],
        symmetry: Symmetry::None,
    };
    let opts = SolverOptions {
        density: 1000.0,
        gravity: 9.81,
        headings: vec![0.0],
        ..Default::default()
    };
    let (ea, eb, ef, einf) = compare(&problem, &[0.6, 1.0, 1.6], &opts);
    println!("flap: A {ea:.2e}, B {eb:.2e}, F {ef:.2e}, A(inf) {einf:.2e}");
    assert!(ea < 1e-4 && eb < 1e-4 && ef < 1e-4 && einf < 1e-4);
}
