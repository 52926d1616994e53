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

fn shape(v: &serde_json::Value) -> Vec<usize> {
    let mut s = Vec::new();
    let mut x = v;
    while let Some(a) = x.as_array() {
        s.push(a.len());
        match a.first() {
            Some(f) => x = f,
            None => break,
        }
    }
    s
}

#[test]
fn hydro_show_contract() {
    for (p, format, nw, nb) in [
        ("cylinder/wamit/cyl.out", "wamit", 525, 1),
        ("cylinder/nemoh-v2.3", "nemoh", 525, 1),
        ("cylinder/aqwa/cylinder.AH1", "aqwa", 50, 2),
        ("capytaine/cylinder_netcdf4.nc", "nc", 8, 2),
    ] {
        let f = data(p);
        let v = json_of(&["hydro", "show", f.as_str(), "--json"]);
        assert_eq!(v["format"], format, "{p}");
        assert_eq!(v["bodies"].as_array().unwrap().len(), 1, "{p}");
        assert_eq!(v["dofs"].as_array().unwrap().len(), 6, "{p}");
        assert_eq!(v["dofs"][2]["mode"], "heave", "{p}");
        assert_eq!(shape(&v["omega"]), vec![nw], "{p}");
        assert_eq!(shape(&v["headings"]), vec![nb], "{p}");
        assert_eq!(shape(&v["added_mass"]), vec![nw, 6, 6], "{p}");
        assert_eq!(shape(&v["radiation_damping"]), vec![nw, 6, 6], "{p}");
        assert_eq!(shape(&v["excitation_re"]), vec![nb, nw, 6], "{p}");
        assert_eq!(shape(&v["excitation_im"]), vec![nb, nw, 6], "{p}");
        assert!(v["density"].as_f64().unwrap() >= 1000.0, "{p}");
        assert!(v["depth"].is_number() || v["depth"] == "infinite", "{p}");
        assert!(v["checks"]["haskind"].is_object(), "{p}");
        assert!(
            v["checks"]["refusals"].as_array().unwrap().is_empty(),
            "{p}"
        );
    }
}

fn tmpdir(tag: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("wec-convert-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn flat(v: &serde_json::Value, out: &mut Vec<f64>) {
    match v {
        serde_json::Value::Array(a) => a.iter().for_each(|x| flat(x, out)),
        serde_json::Value::Number(n) => out.push(n.as_f64().unwrap()),
        _ => {}
    }
}

fn worst_rel(a: &serde_json::Value, b: &serde_json::Value) -> f64 {
    let (mut x, mut y) = (Vec::new(), Vec::new());
    flat(a, &mut x);
    flat(b, &mut y);
    assert_eq!(x.len(), y.len());
    let sc = y.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    x.iter()
        .zip(&y)
        .map(|(p, q)| (p - q).abs() / sc)
        .fold(0.0, f64::max)
}

/// `wec bem` → JSON → WAMIT and NetCDF → back: the same numbers to each file's precision
/// (WAMIT's 7 digits; NetCDF's float64 exactly).
#[test]
fn bem_output_round_trips_through_every_writer() {
    let dir = tmpdir("rt");
    let json = dir.join("hemi.json");
    let j = json.to_str().unwrap();
    json_of(&[
        "bem",
        "--body",
        "hemisphere",
        "--radius",
        "2",
        "--omega",
        "0.8,1.2,1.6,2.0",
        "--out",
        j,
        "--json",
    ]);
    let orig = json_of(&["hydro", "show", j, "--json"]);
    for (out, tol) in [("hemi.out", 1e-6), ("hemi.nc", 1e-15)] {
        let o = dir.join(out);
        let o = o.to_str().unwrap();
        let density = orig["density"].as_f64().unwrap().to_string();
        let c = json_of(&["convert", j, o, "--json"]);
        assert!(!c["written"].as_array().unwrap().is_empty());
        let back = json_of(&["hydro", "show", o, "--density", &density, "--json"]);
        for key in [
            "omega",
            "added_mass",
            "radiation_damping",
            "excitation_re",
            "excitation_im",
            "hydrostatic_stiffness",
        ] {
            let r = worst_rel(&back[key], &orig[key]);
            assert!(r < tol, "{out}: {key} differs by {r}");
        }
    }
    for ext in ["1", "3", "hst", "mmx", "out"] {
        assert!(dir.join(format!("hemi.{ext}")).is_file(), "hemi.{ext}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn convert_writes_nothing_on_failure() {
    let dir = tmpdir("fail");
    let out = dir.join("x.json");
    let o = out.to_str().unwrap();
    let missing = data("cylinder/nowhere.AH1");
    assert_error(&["convert", missing.as_str(), o], "nowhere");
    let nemoh = data("cylinder/nemoh-v2.3");
    assert_error(&["convert", nemoh.as_str(), o, "--to", "nemoh"], "--to");
    assert_error(
        &[
            "convert",
            nemoh.as_str(),
            dir.join("x.txt").to_str().unwrap(),
        ],
        "--to",
    );
    assert!(
        std::fs::read_dir(&dir).unwrap().next().is_none(),
        "nothing written"
    );
    // And a real conversion, NEMOH → JSON, keeps the values.
    json_of(&["convert", nemoh.as_str(), o, "--json"]);
    let a = json_of(&["hydro", "show", o, "--json"]);
    let b = json_of(&["hydro", "show", nemoh.as_str(), "--json"]);
    assert_eq!(worst_rel(&a["added_mass"], &b["added_mass"]), 0.0);
    let _ = std::fs::remove_dir_all(&dir);
}

/// `wec bem` on the NEMOH/Capytaine mesh of the cylinder (depth 3 m) against WAMIT's
/// coefficients read from data/bem-formats: the same 5 % bound as the other codes in
/// wec-hydro's cross-code test (measured: 0.1–0.3 % in A33, B33, A11, B11, |F3| at 2–3 rad/s;
/// docs/validation.md "Cross-code: the cylinder").
#[test]
fn wec_bem_on_the_cylinder_mesh_agrees_with_wamit() {
    let dir = tmpdir("cyl");
    let out = dir.join("cyl.json");
    let o = out.to_str().unwrap();
    let mesh = data("cylinder/mesh/cylinder.dat");
    json_of(&[
        "bem",
        "--mesh",
        mesh.as_str(),
        "--omega",
        "2,3",
        "--depth",
        "3",
        "--density",
        "1000",
        "--gravity",
        "9.81",
        "--out",
        o,
        "--json",
    ]);
    let bem = json_of(&["hydro", "show", o, "--json"]);
    let wamit = json_of(&[
        "hydro",
        "show",
        data("cylinder/wamit/cyl.out").as_str(),
        "--json",
    ]);
    let womega: Vec<f64> = wamit["omega"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    for (k, w) in [2.0f64, 3.0].iter().enumerate() {
        // WAMIT's grid holds 2 and 3 rad/s to 1e-6.
        let kw = womega.iter().position(|x| (x - w).abs() < 1e-4).unwrap();
        for (key, i, j) in [
            ("added_mass", 2, 2),
            ("radiation_damping", 2, 2),
            ("added_mass", 0, 0),
            ("radiation_damping", 0, 0),
        ] {
            let b = bem[key][k][i][j].as_f64().unwrap();
            let a = wamit[key][kw][i][j].as_f64().unwrap();
            assert!(
                (b / a - 1.0).abs() < 0.05,
                "{key}[{i}][{j}] at {w}: wec bem {b} vs WAMIT {a}"
            );
        }
        let f = |v: &serde_json::Value, k: usize| {
            (v["excitation_re"][0][k][2].as_f64().unwrap().powi(2)
                + v["excitation_im"][0][k][2].as_f64().unwrap().powi(2))
            .sqrt()
        };
        assert!(
            (f(&bem, k) / f(&wamit, kw) - 1.0).abs() < 0.05,
            "|F3| at {w}"
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// `wec bem` on the very mesh WAMIT solved (`cyl.gdf`, 1344 low-order panels, its z = 0
/// interior free-surface panels taken as the lid, as WAMIT's IRR = 1 uses them; header lines
/// with trailing labels "ULEN GRAV", as Rhino writes them) against WAMIT's own coefficients at
/// ω = 2 rad/s, depth 3 m. Same mesh, same constant-panel method: the difference is only the
/// evaluation of the influence integrals and of the finite-depth Green function (measured
/// 0.002 % in A33, 0.007 % in B33); bound 0.1 %.
#[test]
fn wec_bem_on_wamits_own_gdf_reproduces_wamit() {
    let bem = json_of(&[
        "bem",
        "--mesh",
        data("cylinder/wamit/cyl.gdf").as_str(),
        "--omega",
        "2",
        "--depth",
        "3",
        "--density",
        "1000",
        "--gravity",
        "9.81",
        "--dofs",
        "heave",
        "--json",
    ]);
    let wamit = json_of(&[
        "hydro",
        "show",
        data("cylinder/wamit/cyl.out").as_str(),
        "--json",
    ]);
    let womega: Vec<f64> = wamit["omega"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    let kw = womega.iter().position(|x| (x - 2.0).abs() < 1e-4).unwrap();
    for key in ["added_mass", "radiation_damping"] {
        let b = bem[key][0][0][0].as_f64().unwrap();
        let a = wamit[key][kw][2][2].as_f64().unwrap();
        assert!(
            (b / a - 1.0).abs() < 1e-3,
            "{key}: wec bem {b} vs WAMIT {a}"
        );
    }
}
