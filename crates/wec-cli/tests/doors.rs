//! One model, several doors: the shipped hydraulic and latching examples (`wec run`) give
//! exactly the numbers of the equivalent `wec time` flags, and so does a Coulomb PTO.

mod common;

use std::path::{Path, PathBuf};

use common::json_of;
use serde_json::Value;

fn example(name: &str) -> String {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../examples")
        .join(name)
        .to_str()
        .unwrap()
        .to_string()
}

fn scratch_case(name: &str, text: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("wec-doors-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    let p = d.join("case.toml");
    std::fs::write(&p, text).unwrap();
    p
}

/// The hydraulic keys of `wec time --pto hydraulic` against the PTO of `wec run`, bit for bit.
fn same_hydraulic(run: &Value, pto: &str, time: &Value) {
    let p = &run["ptos"][pto];
    assert_eq!(p["kind"], "hydraulic");
    assert_eq!(p["mean_power"], time["mean_power"]);
    assert_eq!(p["mean_machine_power"], time["machine_power"]);
    assert_eq!(p["p1_mean_bar"], time["p1_mean_bar"]);
    assert_eq!(p["p2_mean_bar"], time["p2_mean_bar"]);
    assert_eq!(p["held_fraction"], time["held_fraction"]);
    assert_eq!(p["events"], time["events"]);
    assert_eq!(
        run["time_domain"]["averaging_start"],
        time["averaging_start"]
    );
    assert_eq!(run["time_domain"]["steps"], time["steps"]);
}

#[test]
fn hemisphere_hydraulic_example_equals_wec_time() {
    let r = json_of(&["run", &example("hemisphere-hydraulic.toml"), "--json"]);
    let t = json_of(&[
        "time",
        "--radius",
        "5",
        "--spectrum",
        "pm",
        "--hs",
        "1.5",
        "--te",
        "11",
        "--duration",
        "7200",
        "--pto",
        "hydraulic",
        "--ram-area",
        "0.01767",
        "--gas-mass-hp",
        "150",
        "--gas-mass-lp",
        "30",
        "--gas-volume",
        "5.17",
        "--control-g",
        "0.6e-6",
        "--json",
    ]);
    same_hydraulic(&r, "hydraulic", &t);
    // The §3.7.5 numbers of docs/validation.md (seed 1): P = 2.2047e4 W, 115.2 / 6.66 bar.
    let p = r["ptos"]["hydraulic"]["mean_power"].as_f64().unwrap();
    assert!((p / 2.2047e4 - 1.0).abs() < 1e-4, "{p}");
}

#[test]
fn hemisphere_latching_example_equals_wec_time() {
    let r = json_of(&["run", &example("hemisphere-latching.toml"), "--json"]);
    let t = json_of(&[
        "time",
        "--radius",
        "5",
        "--period",
        "9",
        "--amplitude",
        "0.667",
        "--duration",
        "2100",
        "--average-from",
        "300",
        "--pto",
        "hydraulic",
        "--ram-area",
        "0.0314",
        "--gas-mass-hp",
        "100",
        "--gas-mass-lp",
        "20",
        "--gas-volume",
        "3.45",
        "--latching-r",
        "16",
        "--control-g",
        "7.9e-6",
        "--json",
    ]);
    same_hydraulic(&r, "latching", &t);
    assert!(r["ptos"]["latching"]["held_fraction"].as_f64().unwrap() > 0.1);
}

#[test]
fn coulomb_case_equals_wec_time_coulomb() {
    let case = scratch_case(
        "coulomb",
        r#"
[hydro.h]
hemisphere = { radius = 5.0 }

[[body]]
name = "buoy"
hydro = "h"

[[pto]]
name = "friction"
kind = "latching"
body = "buoy"
force = 1e5
latching_r = 3.0

[waves]
kind = "regular"
period = 9.0
amplitude = 0.667

[analysis]
domain = "time"
duration = 600.0
"#,
    );
    let r = json_of(&["run", case.to_str().unwrap(), "--json"]);
    let t = json_of(&[
        "time",
        "--radius",
        "5",
        "--period",
        "9",
        "--amplitude",
        "0.667",
        "--pto",
        "coulomb",
        "--force",
        "1e5",
        "--latching-r",
        "3",
        "--json",
    ]);
    let p = &r["ptos"]["friction"];
    assert_eq!(p["kind"], "latching");
    assert_eq!(p["mean_power"], t["mean_power"]);
    assert_eq!(p["held_fraction"], t["held_fraction"]);
    assert_eq!(p["events"], t["events"]);
    assert!(t["events"].as_u64().unwrap() > 10);
}
