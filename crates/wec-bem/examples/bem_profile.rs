//! Profile one whole-mesh solve: `cargo run --release -p wec-bem --example bem_profile -- MESH.gdf DOF OMEGAS [none|x|y|xy]`
//! (prints the solver's timing; set WEC_BEM_PROFILE=1 for the per-phase CPU times).
use std::path::Path;
use wec_bem::geometry::{prepare_file, MeshOptions, SymmetryChoice};
use wec_bem::{solve, Body, Problem, SolverOptions};
use wec_hydro::Mode;

fn main() {
    let a: Vec<String> = std::env::args().collect();
    let sym = SymmetryChoice::parse(a.get(4).map_or("none", |s| s.as_str())).unwrap();
    let opts = MeshOptions {
        symmetry: sym,
        ..Default::default()
    };
    let m = prepare_file(Path::new(&a[1]), &opts).unwrap();
    let (mode, centre) = match a[2].as_str() {
        "pitch" => (Mode::Pitch, wec_bem::Point::new(0.0, 0.0, -9.0)),
        _ => (Mode::Heave, wec_bem::Point::new(0.0, 0.0, 0.0)),
    };
    let mut body = Body::new("b", m.mesh.part.clone())
        .with_modes(&[mode])
        .with_rotation_centre(centre);
    if let Some(l) = m.lid {
        body = body.with_lid(l);
    }
    let p = Problem {
        bodies: vec![body],
        symmetry: m.mesh.symmetry,
    };
    let om: Vec<f64> = a[3].split(',').map(|x| x.parse().unwrap()).collect();
    let o = SolverOptions {
        density: 1000.0,
        gravity: 9.81,
        ..Default::default()
    };
    let r = solve(&p, &om, &o).unwrap();
    println!("{:?}", r.timing);
    if let Some(ai) = &r.hydro.added_mass_infinite {
        println!("A_inf {:.12e}", ai[(0, 0)]);
    }
    let h = &r.hydro;
    for (i, w) in om.iter().enumerate() {
        println!(
            "omega {w} A {:.12e} B {:.12e}",
            h.added_mass[i][(0, 0)],
            h.radiation_damping[i][(0, 0)]
        );
    }
}
