//! `--hydro FILE` accepts every readable format: the cylinder of data/bem-formats from WAMIT
//! (`.out`, `.1` or the prefix), NEMOH (directory or `Nemoh.cal`), AQWA and Capytaine NetCDF gives the same
//! maximum power |F|²/(8B) (3.37) per unit density.

mod common;
use common::{assert_error, json_of};

fn data(p: &str) -> String {
    format!("{}/../../data/bem-formats/{p}", env!("CARGO_MANIFEST_DIR"))
}

#[test]
fn freq_reads_every_text_format() {
    let opt = [
        "--period",
        "2",
        "--amplitude",
        "0.05",
        "--optimize",
        "damping",
        "--json",
    ];
    let mut per_rho = Vec::new();
    for (p, rho) in [
        ("cylinder/wamit/cyl.out", 1000.0),
        ("cylinder/wamit/cyl.1", 1000.0),
        ("cylinder/wamit/cyl", 1000.0),
        ("cylinder/nemoh-v2.3", 1000.0),
        ("cylinder/nemoh-v3.0.2/Nemoh.cal", 1000.0),
        ("cylinder/aqwa/cylinder.AH1", 1025.0),
        // Depth 50 m instead of 3 m: at ω = 3.14 rad/s kh > 3 at both depths.
        ("capytaine/cylinder_hydrodynamics.nc", 1000.0),
    ] {
        let f = data(p);
        let v = json_of(&[&["freq", "--hydro", f.as_str()][..], &opt[..]].concat());
        let pmax = v["power_max"].as_f64().unwrap();
        per_rho.push((p, pmax / rho));
    }
    let (_, reference) = per_rho[0];
    for (p, x) in &per_rho {
        // |F|²/B per ρ: the codes' heave agrees within ~2 % at T = 2 s (ω = 3.14 rad/s);
        // AQWA's g = 9.807 adds 0.06 %.
        assert!(
            (x / reference - 1.0).abs() < 0.04,
            "{p}: P_max/rho {x} vs WAMIT {reference}"
        );
    }
}

#[test]
fn unreadable_hydro_files_exit_2_naming_the_file() {
    let opt = ["--period", "2", "--amplitude", "0.05", "--json"];
    let dir = data("cylinder");
    assert_error(
        &[&["freq", "--hydro", dir.as_str()][..], &opt[..]].concat(),
        "without Nemoh.cal",
    );
    let missing = data("cylinder/wamit/none.out");
    assert_error(
        &[&["freq", "--hydro", missing.as_str()][..], &opt[..]].concat(),
        "none",
    );
}
