//! The BEM tables of `docs/validation.md` (issue 5), printed as Markdown:
//! `cargo run --release -p wec-bem --example validation`.
//!
//! 1. Heaving hemisphere against Hulme's Table 3.1 at every node, two meshes.
//! 2. Convergence under refinement (uniform meshes, lid on): A*(0), A*(∞), worst errors.
//! 3. Irregular frequency of the hemisphere with and without the lid.
//! 4. Identities for two bodies in six DOFs: symmetry of A and B, Haskind.
//! 5. Finite depth tending to deep water.
//! 6. Exercise 3.3: volume, A11*, B11* for T* = 2 … 16, A22 against 0.6897πρb³.

use std::f64::consts::PI;

use wec_bem::mesh::generate::{
    hemisphere, hemisphere_graded, vertical_cylinder, Axisymmetric, ConicalFloat,
};
use wec_bem::{solve, BemResults, Body, Point, Problem, SolverOptions, Symmetry};
use wec_hydro::hemisphere::{TABLE_ADDED_MASS_STAR, TABLE_DAMPING_STAR, TABLE_KA};
use wec_hydro::{Depth, Mode};

const G: f64 = 9.81;
const RHO: f64 = 1000.0;

fn hemi_problem(ax: &Axisymmetric, lid_rings: usize) -> Problem {
    let sym = Symmetry::Rotation(ax.n_theta);
    let mut b = Body::new("hemisphere", ax.mesh(sym).unwrap().part).with_modes(&[Mode::Heave]);
    if lid_rings > 0 {
        b = b.with_lid(ax.lid(0.0, lid_rings, sym).unwrap().part);
    }
    Problem {
        bodies: vec![b],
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

fn stars(r: &BemResults, i: usize) -> (f64, f64) {
    let m = RHO * 2.0 / 3.0 * PI;
    let w = r.hydro.omega[i];
    (
        r.hydro.added_mass[i][(0, 0)] / m,
        r.hydro.radiation_damping[i][(0, 0)] / (m * w),
    )
}

fn main() {
    let ka: Vec<f64> = TABLE_KA[1..].to_vec();
    let omega: Vec<f64> = ka.iter().map(|k| (k * G).sqrt()).collect();

    // 1. Table 3.1.
    let meshes = [
        (
            "64 × 16 graded (CLI default, 1024 panels)",
            hemisphere_graded(1.0, 64, 16, 0.6).unwrap(),
            3,
        ),
        (
            "96 × 36 uniform (test mesh, 3456 panels)",
            hemisphere(1.0, 96, 36).unwrap(),
            10,
        ),
    ];
    let runs: Vec<BemResults> = meshes
        .iter()
        .map(|(_, ax, rings)| solve(&hemi_problem(ax, *rings), &omega, &opts()).unwrap())
        .collect();
    println!("### Heaving hemisphere against Table 3.1 (lid on, rotational symmetry)\n");
    println!(
        "| ka | A* Table 3.1 | A* (a) | err % | A* (b) | err % | B* Table 3.1 | B* (a) | err % | B* (b) | err % | Haskind/direct abs(Γ) (b) |"
    );
    println!("|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|");
    for (i, &k) in ka.iter().enumerate() {
        let (ar, br) = (TABLE_ADDED_MASS_STAR[i + 1], TABLE_DAMPING_STAR[i + 1]);
        let (a1, b1) = stars(&runs[0], i);
        let (a2, b2) = stars(&runs[1], i);
        let hk = runs[1].haskind[0][i][0].norm() / runs[1].hydro.excitation[0][i][0].norm();
        println!(
            "| {k} | {ar:.4} | {a1:.4} | {:+.2} | {a2:.4} | {:+.2} | {br:.4} | {b1:.4} | {:+.2} | {b2:.4} | {:+.2} | {hk:.4} |",
            100.0 * (a1 / ar - 1.0),
            100.0 * (a2 / ar - 1.0),
            100.0 * (b1 / br - 1.0),
            100.0 * (b2 / br - 1.0)
        );
    }
    println!("\n(a) {}; (b) {}.\n", meshes[0].0, meshes[1].0);

    // 2. Convergence.
    println!("### Convergence under refinement (uniform meshes n_θ × n_φ, lid on)\n");
    println!("| mesh | panels | A*(0) (0.8310) | A*(∞) (0.5) | max err A* ka ≤ 3 [%] | max err B* ka ≤ 3 [%] | max err A*, B* 3 < ka ≤ 5 [%] | ms/freq (2 threads) |");
    println!("|---|---:|---:|---:|---:|---:|---|---:|");
    for (nt, np) in [(16, 6), (32, 12), (48, 18), (64, 24), (96, 36), (128, 48)] {
        let ax = hemisphere(1.0, nt, np).unwrap();
        let r = solve(&hemi_problem(&ax, np / 2 + 1), &omega, &opts()).unwrap();
        let m = RHO * 2.0 / 3.0 * PI;
        let (mut ea, mut eb, mut ha, mut hb) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
        for (i, &k) in ka.iter().enumerate() {
            if k > 5.0 {
                continue;
            }
            let (a, b) = stars(&r, i);
            let da = (a / TABLE_ADDED_MASS_STAR[i + 1] - 1.0).abs() * 100.0;
            let db = (b / TABLE_DAMPING_STAR[i + 1] - 1.0).abs() * 100.0;
            if k <= 3.0 {
                ea = ea.max(da);
                eb = eb.max(db);
            } else {
                ha = ha.max(da);
                hb = hb.max(db);
            }
        }
        println!(
            "| {nt} × {np} | {} | {:.4} | {:.4} | {ea:.2} | {eb:.2} | {ha:.2}, {hb:.2} | {:.1} |",
            r.n_panels,
            r.hydro.added_mass_zero.as_ref().unwrap()[(0, 0)] / m,
            r.hydro.added_mass_infinite.as_ref().unwrap()[(0, 0)] / m,
            1e3 * r.seconds_per_frequency
        );
    }

    // 3. Irregular frequency.
    println!("\n### First irregular frequency of the hemisphere (32 × 12), with and without lid\n");
    println!("| ka | A* no lid | B* no lid | A* lid | B* lid |");
    println!("|---:|---:|---:|---:|---:|");
    let kas: Vec<f64> = (0..11).map(|i| 2.2 + 0.06 * i as f64).collect();
    let om: Vec<f64> = kas.iter().map(|k| (k * G).sqrt()).collect();
    let ax = hemisphere(1.0, 32, 12).unwrap();
    let o = SolverOptions {
        diffraction: false,
        ..opts()
    };
    let no = solve(&hemi_problem(&ax, 0), &om, &o).unwrap();
    let yes = solve(&hemi_problem(&ax, 3), &om, &o).unwrap();
    for (i, k) in kas.iter().enumerate() {
        let (a0, b0) = stars(&no, i);
        let (a1, b1) = stars(&yes, i);
        println!("| {k:.2} | {a0:.4} | {b0:.4} | {a1:.4} | {b1:.4} |");
    }

    // 4. Identities.
    println!("\n### Identities: a cylinder off the origin and a hemisphere, 12 DOFs\n");
    let c = vertical_cylinder(1.0, 1.5, 24, 6, 4).unwrap();
    let m1 = c
        .mesh(Symmetry::None)
        .unwrap()
        .part
        .translated(Point::new(1.0, 0.5, 0.0));
    let m2 = hemisphere(0.7, 24, 8)
        .unwrap()
        .mesh(Symmetry::None)
        .unwrap()
        .part
        .translated(Point::new(-2.5, 0.0, 0.0));
    let problem = Problem {
        bodies: vec![Body::new("cyl", m1), Body::new("hemi", m2)],
        symmetry: Symmetry::None,
    };
    let om = [1.0, 2.0, 3.0];
    let r = solve(
        &problem,
        &om,
        &SolverOptions {
            density: RHO,
            gravity: G,
            headings: vec![0.0, 30f64.to_radians()],
            ..Default::default()
        },
    )
    .unwrap();
    println!("| ω [rad/s] | max‖A − Aᵀ‖/max‖A‖ | max‖B − Bᵀ‖/max‖B‖ | min diag B / max‖B‖ | max Haskind/direct − 1 (forces > 5 % of max) |");
    println!("|---:|---:|---:|---:|---:|");
    for (i, w) in om.iter().enumerate() {
        let a = &r.hydro.added_mass[i];
        let b = &r.hydro.radiation_damping[i];
        let sa = (a - a.transpose()).amax() / a.amax();
        let sb = (b - b.transpose()).amax() / b.amax();
        let mind = (0..12).map(|d| b[(d, d)]).fold(f64::INFINITY, f64::min) / b.amax();
        let mut hk: f64 = 0.0;
        for h in 0..2 {
            let e = &r.hydro.excitation[h][i];
            let k = &r.haskind[h][i];
            let big = e.iter().map(|x| x.norm()).fold(0.0, f64::max);
            for d in 0..12 {
                if e[d].norm() > 0.05 * big {
                    hk = hk.max((k[d] - e[d]).norm() / e[d].norm());
                }
            }
        }
        println!(
            "| {w} | {sa:.2e} | {sb:.2e} | {mind:.2e} | {:.2} % |",
            100.0 * hk
        );
    }

    // 5. Finite depth.
    println!(
        "\n### Finite depth → deep water (cylinder a = 1, T = 1, surge + heave, ω = 2, 3 rad/s)\n"
    );
    println!("| h | K h at ω = 2 | max relative difference of A, B, Γ from deep water |");
    println!("|---:|---:|---:|");
    let c = vertical_cylinder(1.0, 1.0, 24, 4, 4).unwrap();
    let sym = Symmetry::Rotation(24);
    let problem = Problem {
        bodies: vec![
            Body::new("cyl", c.mesh(sym).unwrap().part).with_modes(&[Mode::Surge, Mode::Heave])
        ],
        symmetry: sym,
    };
    let om = [2.0, 3.0];
    let base = |depth| SolverOptions {
        density: RHO,
        gravity: G,
        depth,
        ..Default::default()
    };
    let deep = solve(&problem, &om, &base(Depth::Infinite)).unwrap();
    for h in [1.5, 2.0, 4.0, 8.0, 16.0, 32.0] {
        let r = solve(&problem, &om, &base(Depth::Finite(h))).unwrap();
        let mut d: f64 = 0.0;
        for i in 0..om.len() {
            let rel =
                |x: &nalgebra::DMatrix<f64>, y: &nalgebra::DMatrix<f64>| (x - y).amax() / y.amax();
            d = d.max(rel(&r.hydro.added_mass[i], &deep.hydro.added_mass[i]));
            d = d.max(rel(
                &r.hydro.radiation_damping[i],
                &deep.hydro.radiation_damping[i],
            ));
            let e = &deep.hydro.excitation[0][i];
            let big = e.iter().map(|x| x.norm()).fold(0.0, f64::max);
            let diff = (&r.hydro.excitation[0][i] - e)
                .iter()
                .map(|x| x.norm())
                .fold(0.0, f64::max);
            d = d.max(diff / big);
        }
        println!("| {h} | {:.1} | {d:.2e} |", 4.0 / G * h);
    }

    // 6. Exercise 3.3.
    println!("\n### Exercise 3.3 float (a = 1, b = 0.4, c = 1, 60° cone; body 2 to d)\n");
    let f = ConicalFloat::exercise_3_3(1.0);
    println!(
        "Exact submerged volume {:.4} a³ (chapter: 3.031 a³); mesh of 64 panels around: {:.4} a³.\n",
        f.volume(),
        f.closed(64, 8, 6, 10).unwrap().mesh(Symmetry::None).unwrap().part.check(&[]).unwrap().volume
    );
    let tstar: Vec<f64> = (2..=16).map(|t| t as f64).collect();
    let om: Vec<f64> = tstar.iter().map(|t| 2.0 * PI / t * G.sqrt()).collect();
    let mut cols = Vec::new();
    for (nt, d) in [(32, 6.0), (48, 6.0), (48, 12.0)] {
        let h = 2.0 * PI / nt as f64;
        let n = |l: f64| ((l / h).ceil() as usize).max(2);
        let cone = (f.a - f.b).hypot(f.bottom_depth() - f.c);
        let sym = Symmetry::Rotation(nt);
        let float = f.wetted(nt, n(f.c), n(cone)).unwrap();
        let column = f
            .inner_cylinder(d, nt, n(d - f.bottom_depth()) / 2 + 2, n(f.b))
            .unwrap();
        let outline = Axisymmetric::new(
            vec![
                [1.0, 0.0],
                [1.0, -f.c],
                [f.b, -f.bottom_depth()],
                [f.b, -d],
                [0.0, -d],
            ],
            nt,
        )
        .unwrap();
        let problem = Problem {
            bodies: vec![
                Body::new("float", float.mesh(sym).unwrap().part)
                    .with_modes(&[Mode::Heave])
                    .with_lid(outline.lid(0.0, 3, sym).unwrap().part),
                Body::new("column", column.mesh(sym).unwrap().part).with_modes(&[Mode::Heave]),
            ],
            symmetry: sym,
        };
        let r = solve(
            &problem,
            &om,
            &SolverOptions {
                density: RHO,
                gravity: G,
                diffraction: false,
                ..Default::default()
            },
        )
        .unwrap();
        cols.push((nt, d, r));
    }
    println!("| T* | ka | A11* {0} | B11* {0} | A11* {1} | B11* {1} | A11* {2} | B11* {2} | A22/(πρb³) {2} |",
        "(32, d=6a)", "(48, d=6a)", "(48, d=12a)");
    println!("|---:|---:|---:|---:|---:|---:|---:|---:|---:|");
    let scale = RHO * PI;
    for (k, t) in tstar.iter().enumerate() {
        // ω ascending in the results ↔ T* descending.
        let i = tstar.len() - 1 - k;
        let mut line = format!("| {t} | {:.3} |", (2.0 * PI / t).powi(2));
        for (_, _, r) in &cols {
            let w = r.hydro.omega[i];
            line += &format!(
                " {:.4} | {:.4} |",
                r.hydro.added_mass[i][(0, 0)] / scale,
                r.hydro.radiation_damping[i][(0, 0)] / (scale * w)
            );
        }
        let r = &cols[2].2;
        line += &format!(
            " {:.4} |",
            r.hydro.added_mass[i][(1, 1)] / (scale * f.b.powi(3))
        );
        println!("{line}");
    }
    for (nt, d, r) in &cols {
        println!(
            "\nA22/(πρb³) with {nt} panels around, d = {d}a: {:.4} … {:.4} over T* (0.6897 for the semi-infinite cylinder); {} panels.",
            (0..om.len()).map(|i| r.hydro.added_mass[i][(1, 1)]).fold(f64::INFINITY, f64::min) / (scale * f.b.powi(3)),
            (0..om.len()).map(|i| r.hydro.added_mass[i][(1, 1)]).fold(0.0, f64::max) / (scale * f.b.powi(3)),
            r.n_panels
        );
    }
}
