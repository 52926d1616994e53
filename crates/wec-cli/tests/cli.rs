//! End-to-end tests of the `wec` binary: the JSON contracts and the bad-input behaviour.

mod common;

use common::{assert_error, json_of};

#[test]
fn hydro_hemisphere_contract_and_table_values() {
    let v = json_of(&[
        "hydro",
        "hemisphere",
        "--radius",
        "5",
        "--ka",
        "0.5,1,2",
        "--json",
    ]);
    for key in [
        "ka",
        "omega",
        "added_mass_star",
        "damping_star",
        "added_mass",
        "radiation_damping",
        "excitation_per_amplitude",
    ] {
        assert_eq!(v[key].as_array().map(|a| a.len()), Some(3), "key {key}");
    }
    let a = v["added_mass_star"][1].as_f64().unwrap();
    let b = v["damping_star"][1].as_f64().unwrap();
    assert!(
        (a - 0.4284).abs() < 5e-5 && (b - 0.2484).abs() < 5e-5,
        "{a} {b}"
    );
    // SI: A = A* (2/3) π ρ a³.
    let m = 2.0 / 3.0 * std::f64::consts::PI * 1025.0 * 125.0;
    assert!((v["added_mass"][1].as_f64().unwrap() / (a * m) - 1.0).abs() < 1e-12);
}

#[test]
fn freq_contract_keys() {
    let v = json_of(&[
        "freq",
        "--radius",
        "5",
        "--period",
        "9",
        "--amplitude",
        "1",
        "--damping-star",
        "1",
        "--json",
    ]);
    for key in [
        "radius",
        "period",
        "omega",
        "damping",
        "stiffness",
        "extra_mass",
        "displacement_amplitude",
        "power",
        "power_max",
        "capture_width",
        "wave_power_per_metre",
    ] {
        assert!(v.get(key).is_some(), "missing key {key}");
    }
    assert!(v["power"].as_f64().unwrap() <= v["power_max"].as_f64().unwrap());
    let v = json_of(&[
        "freq",
        "--radius",
        "5",
        "--spectrum",
        "pm",
        "--hs",
        "2",
        "--te",
        "9",
        "--optimize",
        "damping",
        "--json",
    ]);
    assert!(v["damping"].as_f64().unwrap() > 0.0 && v["power"].as_f64().unwrap() > 0.0);
}

#[test]
fn optimisations_reach_p_max() {
    for opt in ["damping,stiffness", "radius,damping", "extra-mass,damping"] {
        let radius = if opt == "extra-mass,damping" {
            "7"
        } else {
            "5"
        };
        let period = if opt == "extra-mass,damping" {
            "8"
        } else {
            "9"
        };
        let v = json_of(&[
            "freq",
            "--radius",
            radius,
            "--period",
            period,
            "--amplitude",
            "1",
            "--optimize",
            opt,
            "--json",
        ]);
        let p = v["power"].as_f64().unwrap();
        let pmax = v["power_max"].as_f64().unwrap();
        assert!(
            (p / pmax - 1.0).abs() < 1e-6,
            "{opt}: P/Pmax = {}",
            p / pmax
        );
    }
}

#[test]
fn bad_input_exits_2_with_a_message_naming_the_flag() {
    assert_error(
        &["hydro", "hemisphere", "--radius", "-1", "--ka", "1"],
        "--radius",
    );
    assert_error(
        &["hydro", "hemisphere", "--radius", "0", "--ka", "1"],
        "--radius",
    );
    assert_error(
        &["hydro", "hemisphere", "--radius", "5", "--ka", ""],
        "--ka",
    );
    assert_error(
        &["hydro", "hemisphere", "--radius", "5", "--ka", "1,x"],
        "--ka",
    );
    assert_error(
        &["hydro", "hemisphere", "--radius", "NaN", "--ka", "1"],
        "--radius",
    );
    assert_error(
        &[
            "hydro",
            "hemisphere",
            "--radius",
            "5",
            "--ka",
            "1",
            "--density",
            "-3",
        ],
        "--density",
    );
    let base = [
        "freq",
        "--radius",
        "5",
        "--amplitude",
        "1",
        "--damping",
        "1e5",
    ];
    assert_error(&[&base[..], &["--period", "0"]].concat(), "--period");
    assert_error(&[&base[..], &["--period", "-9"]].concat(), "--period");
    assert_error(
        &[
            "freq",
            "--radius",
            "5",
            "--period",
            "9",
            "--amplitude",
            "nan",
            "--damping",
            "1",
        ],
        "--amplitude",
    );
    assert_error(
        &[
            "freq",
            "--radius",
            "5",
            "--period",
            "9",
            "--amplitude",
            "1",
            "--optimize",
            "colour",
        ],
        "--optimize",
    );
    assert_error(&["freq", "--radius", "5", "--bogus-flag"], "--bogus-flag");
    assert_error(
        &[
            "freq",
            "--radius",
            "5",
            "--spectrum",
            "pm",
            "--hs",
            "-2",
            "--te",
            "9",
            "--damping",
            "1",
        ],
        "hs",
    );
}

#[test]
fn figures_are_written_all_or_nothing() {
    let dir = std::env::temp_dir().join(format!("wec-cli-test-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let d = dir.to_str().unwrap();
    // An unknown figure fails before anything is written.
    assert_error(&["figures", "--out", d, "--only", "fig9_99"], "fig9_99");
    assert!(std::fs::read_dir(&dir).map(|r| r.count()).unwrap_or(0) == 0);
    let v = json_of(&[
        "figures", "--quick", "--out", d, "--only", "fig3_08", "--json",
    ]);
    let files: Vec<String> = v["files"]
        .as_array()
        .unwrap()
        .iter()
        .map(|f| f.as_str().unwrap().to_string())
        .collect();
    for f in [
        "fig3_08.png",
        "fig3_08.svg",
        "fig3_08.csv",
        "fig3_09.png",
        "fig3_09.csv",
    ] {
        assert!(files.iter().any(|x| x == f), "missing {f}");
        let meta = std::fs::metadata(dir.join(f)).unwrap();
        assert!(meta.len() > 100, "{f} is too small");
    }
    let csv = std::fs::read_to_string(dir.join("fig3_08.csv")).unwrap();
    assert!(
        csv.starts_with(
            "T* = T√(g/a),\"P/Pₘₐₓ, C* = 0.5\",\"P/Pₘₐₓ, C* = 1.0\",\"P/Pₘₐₓ, C* = 2.0\"\n"
        ),
        "{}",
        &csv[..80]
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn negative_list_values_are_range_errors() {
    assert_error(
        &["hydro", "hemisphere", "--radius", "5", "--ka", "-1,2"],
        "--ka",
    );
    assert_error(
        &["hydro", "hemisphere", "--radius", "5", "--period", "9,-2"],
        "--period",
    );
}

#[test]
fn negative_numbers_in_exponent_form_reach_the_range_check() {
    assert_error(
        &[
            "freq",
            "--radius",
            "5",
            "--period",
            "9",
            "--amplitude",
            "1",
            "--damping",
            "-1e-6",
        ],
        "--damping",
    );
    assert_error(
        &["hydro", "hemisphere", "--radius", "-5e-1", "--ka", "1"],
        "--radius",
    );
}

/// A six-DOF `wec bem --out` file drives the heave DOF in `wec freq --hydro` (`--mode`
/// defaults to heave) and gives the analytic hemisphere's optimum to the BEM's accuracy.
#[test]
fn six_dof_bem_data_drive_the_heave_mode() {
    let dir = std::env::temp_dir().join(format!("wec-cli-mode-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("hemi.json");
    let f = file.to_str().unwrap();
    let omega = "0.6,0.65,0.7,0.75,0.8";
    json_of(&[
        "bem",
        "--body",
        "hemisphere",
        "--radius",
        "5",
        "--omega",
        omega,
        "--out",
        f,
        "--json",
    ]);
    let opt = [
        "--period",
        "9",
        "--amplitude",
        "1",
        "--optimize",
        "damping",
        "--json",
    ];
    let bem = json_of(&[&["freq", "--hydro", f][..], &opt[..]].concat());
    let exact = json_of(&[&["freq", "--radius", "5"][..], &opt[..]].concat());
    let (pb, pe) = (
        bem["power"].as_f64().unwrap(),
        exact["power"].as_f64().unwrap(),
    );
    assert!(
        (pb / pe - 1.0).abs() < 0.02,
        "BEM {pb} W vs analytic {pe} W"
    );
    let pmax = bem["power_max"].as_f64().unwrap();
    let pmax_exact = exact["power_max"].as_f64().unwrap();
    assert!(
        (pmax / pmax_exact - 1.0).abs() < 0.02,
        "P_max {pmax} vs {pmax_exact}"
    );
    assert_error(
        &[&["freq", "--hydro", f, "--mode", "twist"][..], &opt[..]].concat(),
        "--mode",
    );
    let _ = std::fs::remove_dir_all(&dir);
}
