//! End-to-end tests of `wec bem`: the issue-5 JSON contract, HydroData output readable by
//! `wec freq --hydro`, symmetry options, mesh files and bad input (exit code 2).

use std::path::PathBuf;
use std::process::{Command, Output};

use serde_json::Value;

fn wec(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_wec"))
        .args(args)
        .output()
        .expect("run wec")
}

fn json_of(args: &[&str]) -> Value {
    let out = wec(args);
    assert!(
        out.status.success(),
        "wec {args:?} failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let s = String::from_utf8(out.stdout).unwrap();
    assert_eq!(s.trim().lines().count(), 1, "exactly one JSON line: {s}");
    serde_json::from_str(s.trim()).expect("valid JSON")
}

fn assert_usage_error(args: &[&str], needle: &str) {
    let out = wec(args);
    assert_eq!(out.status.code(), Some(2), "wec {args:?} should exit 2");
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains(needle),
        "stderr of {args:?} should mention '{needle}': {err}"
    );
    assert!(!err.contains("panicked"), "panic in {args:?}: {err}");
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("wec-cli-bem-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d.join(name)
}

/// The contract of issue 5 for a heaving hemisphere, A* against Table 3.1 within 1 %
/// (ka = 1: A* = 0.4284, B* = 0.2484).
#[test]
fn bem_contract_hemisphere() {
    let a: f64 = 2.0;
    let omega = (9.81 / a).sqrt(); // ka = 1
    let v = json_of(&[
        "bem",
        "--body",
        "hemisphere",
        "--radius",
        "2",
        "--omega",
        &format!("{omega},{}", 1.5 * omega),
        "--density",
        "1000",
        "--json",
    ]);
    for key in [
        "omega",
        "dofs",
        "added_mass",
        "radiation_damping",
        "excitation_re",
        "excitation_im",
        "n_panels",
    ] {
        assert!(v.get(key).is_some(), "missing {key}");
    }
    let dofs: Vec<&str> = v["dofs"]
        .as_array()
        .unwrap()
        .iter()
        .map(|d| d.as_str().unwrap())
        .collect();
    assert_eq!(dofs, ["surge", "sway", "heave", "roll", "pitch", "yaw"]);
    assert_eq!(v["omega"].as_array().unwrap().len(), 2);
    assert_eq!(v["added_mass"][0].as_array().unwrap().len(), 6);
    assert_eq!(v["excitation_re"][0].as_array().unwrap().len(), 6);
    let m = 1000.0 * 2.0 / 3.0 * std::f64::consts::PI * a.powi(3);
    let a33 = v["added_mass"][0][2][2].as_f64().unwrap() / m;
    let b33 = v["radiation_damping"][0][2][2].as_f64().unwrap() / (m * omega);
    assert!((a33 / 0.4284 - 1.0).abs() < 0.01, "A* = {a33}");
    assert!((b33 / 0.2484 - 1.0).abs() < 0.01, "B* = {b33}");
    assert!(v["n_panels"].as_u64().unwrap() > 100);
}

/// `--out` writes HydroData that `wec freq --hydro` reads.
#[test]
fn bem_out_feeds_wec_freq() {
    let out = tmp("cyl.json");
    let p = out.to_str().unwrap();
    let _ = json_of(&[
        "bem",
        "--body",
        "cylinder",
        "--radius",
        "1",
        "--draft",
        "1",
        "--panels",
        "24",
        "--dofs",
        "heave",
        "--omega",
        "1,1.5,2,2.5,3",
        "--out",
        p,
        "--json",
    ]);
    let f = wec(&[
        "freq",
        "--hydro",
        p,
        "--period",
        "3",
        "--amplitude",
        "1",
        "--optimize",
        "damping",
        "--json",
    ]);
    assert!(f.status.success(), "{}", String::from_utf8_lossy(&f.stderr));
}

/// A box with two mirror planes equals the full box; an exported mesh read back equals the
/// generated one.
#[test]
fn bem_symmetry_options_and_mesh_round_trip() {
    let base = [
        "bem",
        "--body",
        "box",
        "--length",
        "2",
        "--width",
        "1",
        "--draft",
        "0.6",
        "--panels",
        "8",
        "--omega",
        "2",
        "--heading",
        "30",
        "--json",
    ];
    let full = json_of(&[&base[..], &["--symmetry", "none"]].concat());
    let sym = json_of(&[&base[..], &["--symmetry", "mirror-xy"]].concat());
    let a = &full["added_mass"][0];
    let b = &sym["added_mass"][0];
    for i in 0..6 {
        for j in 0..6 {
            let (x, y) = (a[i][j].as_f64().unwrap(), b[i][j].as_f64().unwrap());
            assert!(
                (x - y).abs() < 1e-6 * (1.0 + x.abs()),
                "A[{i}][{j}] {x} vs {y}"
            );
        }
    }
    let gdf = tmp("box.gdf");
    let g = gdf.to_str().unwrap();
    let _ = json_of(&[&base[..], &["--symmetry", "none", "--export-mesh", g]].concat());
    let m = json_of(&[
        "bem",
        "--mesh",
        g,
        "--omega",
        "2",
        "--heading",
        "30",
        "--json",
    ]);
    let c = &m["added_mass"][0];
    for i in 0..6 {
        let (x, y) = (a[i][i].as_f64().unwrap(), c[i][i].as_f64().unwrap());
        assert!(
            (x - y).abs() < 1e-6 * (1.0 + x.abs()),
            "A[{i}][{i}] {x} vs {y}"
        );
    }
}

#[test]
fn bem_bad_input_exits_2() {
    assert_usage_error(
        &[
            "bem",
            "--body",
            "hemisphere",
            "--radius",
            "1",
            "--omega",
            "0",
        ],
        "--omega",
    );
    assert_usage_error(
        &[
            "bem",
            "--body",
            "hemisphere",
            "--radius",
            "-1",
            "--omega",
            "1",
        ],
        "radius",
    );
    assert_usage_error(&["bem", "--body", "hemisphere", "--omega", "1"], "--radius");
    assert_usage_error(
        &["bem", "--mesh", "/nonexistent/x.gdf", "--omega", "1"],
        "/nonexistent/x.gdf",
    );
    // An unreadable (malformed) file.
    let bad = tmp("bad.gdf");
    std::fs::write(&bad, "title\n1 9.81\n0 0\n1\n0 0 0 1 0\n").unwrap();
    assert_usage_error(
        &["bem", "--mesh", bad.to_str().unwrap(), "--omega", "1"],
        "bad.gdf",
    );
    // An open mesh: one panel.
    let open = tmp("open.gdf");
    std::fs::write(&open, "t\n1 9.81\n0 0\n1\n0 0 -1\n1 0 -1\n1 1 -1\n0 1 -1\n").unwrap();
    assert_usage_error(
        &["bem", "--mesh", open.to_str().unwrap(), "--omega", "1"],
        "not closed",
    );
    // Inward normals and panels above the water: a box exported, then edited.
    let gdf = tmp("b.gdf");
    let g = gdf.to_str().unwrap();
    let _ = json_of(&[
        "bem",
        "--body",
        "box",
        "--length",
        "1",
        "--width",
        "1",
        "--draft",
        "1",
        "--panels",
        "8",
        "--symmetry",
        "none",
        "--export-mesh",
        g,
        "--json",
    ]);
    let text = std::fs::read_to_string(&gdf).unwrap();
    let mut lines: Vec<String> = text.lines().map(String::from).collect();
    // Reverse each panel's vertex order (4 lines per panel after the 4 header lines).
    let body: Vec<String> = lines.split_off(4);
    let mut flipped = lines.clone();
    for p in body.chunks(4) {
        flipped.extend(p.iter().rev().cloned());
    }
    let inward = tmp("inward.gdf");
    std::fs::write(&inward, flipped.join("\n")).unwrap();
    assert_usage_error(
        &["bem", "--mesh", inward.to_str().unwrap(), "--omega", "1"],
        "into the body",
    );
    let raised: Vec<String> = text
        .lines()
        .enumerate()
        .map(|(i, l)| {
            if i < 4 {
                l.to_string()
            } else {
                let v: Vec<f64> = l.split_whitespace().map(|x| x.parse().unwrap()).collect();
                format!("{} {} {}", v[0], v[1], v[2] + 0.2)
            }
        })
        .collect();
    let above = tmp("above.gdf");
    std::fs::write(&above, raised.join("\n")).unwrap();
    assert_usage_error(
        &["bem", "--mesh", above.to_str().unwrap(), "--omega", "1"],
        "above the free surface",
    );
    // The same mesh clipped at the waterline is fine.
    let _ = json_of(&[
        "bem",
        "--mesh",
        above.to_str().unwrap(),
        "--clip",
        "--omega",
        "1",
        "--json",
    ]);
}
