//! Heaving hemisphere against Table 3.1 (Hulme 1982): `cargo run --release -p wec-bem
//! --example hemisphere -- [n_theta] [n_phi] [lid]`.

use wec_bem::mesh::generate::hemisphere;
use wec_bem::{solve, Body, Problem, SolverOptions, Symmetry};
use wec_hydro::hemisphere::{TABLE_ADDED_MASS_STAR, TABLE_DAMPING_STAR, TABLE_KA};
use wec_hydro::Mode;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let n_theta: usize = args.get(1).and_then(|s| s.parse().ok()).unwrap_or(32);
    let n_phi: usize = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(12);
    let with_lid = args.get(3).is_some_and(|s| s == "lid");
    let a = 1.0;
    let g = 9.81;
    let rho = 1000.0;
    let body = hemisphere(a, n_theta, n_phi).unwrap();
    let sym = Symmetry::Rotation(n_theta);
    let mut b = Body::new("hemisphere", body.mesh(sym).unwrap().part).with_modes(&[Mode::Heave]);
    if with_lid {
        b = b.with_lid(body.lid(0.0, n_phi.max(2) / 2 + 1, sym).unwrap().part);
    }
    let problem = Problem {
        bodies: vec![b],
        symmetry: sym,
    };
    let ka: Vec<f64> = TABLE_KA[1..].to_vec();
    let omega: Vec<f64> = ka.iter().map(|k| (k * g / a).sqrt()).collect();
    let opts = SolverOptions {
        density: rho,
        gravity: g,
        zero_frequency: true,
        ..Default::default()
    };
    let r = solve(&problem, &omega, &opts).unwrap();
    let m = rho * 2.0 / 3.0 * std::f64::consts::PI * a.powi(3);
    println!(
        "panels {} (+{} lid), {:.2} ms/frequency",
        r.n_panels,
        r.n_lid_panels,
        1e3 * r.seconds_per_frequency
    );
    println!(
        "A*(0) = {:.4} (0.8310), A*(inf) = {:.4} (0.5)",
        r.hydro.added_mass_zero.as_ref().unwrap()[(0, 0)] / m,
        r.hydro.added_mass_infinite.as_ref().unwrap()[(0, 0)] / m
    );
    println!(
        "{:>6} {:>8} {:>8} {:>7} {:>8} {:>8} {:>7} {:>9} {:>10} {:>10}",
        "ka", "A*", "Hulme", "err%", "B*", "Hulme", "err%", "Hask/dir", "B*(|Γ|dir)", "B*(|Γ|Hsk)"
    );
    for (i, &k) in ka.iter().enumerate() {
        let w = omega[i];
        let am = r.hydro.added_mass[i][(0, 0)] / m;
        let bm = r.hydro.radiation_damping[i][(0, 0)] / (m * w);
        let ea = 100.0 * (am / TABLE_ADDED_MASS_STAR[i + 1] - 1.0);
        let eb = 100.0 * (bm / TABLE_DAMPING_STAR[i + 1] - 1.0);
        let hd = r.haskind[0][i][0].norm() / r.hydro.excitation[0][i][0].norm();
        let bh = |f: f64| w.powi(3) * f * f / (2.0 * rho * g.powi(3)) / (m * w);
        let b_dir = bh(r.hydro.excitation[0][i][0].norm());
        let b_hsk = bh(r.haskind[0][i][0].norm());
        println!(
            "{k:6.2} {am:8.4} {:8.4} {ea:7.2} {bm:8.4} {:8.4} {eb:7.2} {hd:9.4} {b_dir:10.4} {b_hsk:10.4}",
            TABLE_ADDED_MASS_STAR[i + 1],
            TABLE_DAMPING_STAR[i + 1]
        );
    }
}
