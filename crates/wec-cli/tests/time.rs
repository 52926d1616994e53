//! End-to-end tests of `wec time` and `wec hydro hemisphere --irf` (issue 3 CLI contract).

mod common;

use common::{assert_error, json_of, wec};

#[test]
fn time_regular_linear_contract_and_agreement_with_330() {
    let v = json_of(&[
        "time",
        "--radius",
        "5",
        "--period",
        "9",
        "--amplitude",
        "1",
        "--damping-star",
        "1",
        "--duration",
        "400",
        "--json",
    ]);
    for key in [
        "mean_power",
        "mean_absorbed_power",
        "power_std",
        "max_displacement",
        "steps",
        "dt",
        "duration",
        "frequency_domain_power",
    ] {
        assert!(v.get(key).is_some(), "missing key {key}: {v}");
    }
    assert_eq!(v["steps"].as_u64(), Some(4000));
    assert_eq!(v["dt"].as_f64(), Some(0.1));
    let p = v["mean_power"].as_f64().unwrap();
    let fd = v["frequency_domain_power"].as_f64().unwrap();
    assert!((p / fd - 1.0).abs() < 5e-3, "{p} vs {fd}");
}

#[test]
fn time_irregular_state_space_and_csv() {
    let dir = std::env::temp_dir().join(format!("wec-time-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let csv = dir.join("series.csv");
    let v = json_of(&[
        "time",
        "--radius",
        "5",
        "--spectrum",
        "pm",
        "--hs",
        "2",
        "--te",
        "9",
        "--damping-star",
        "1",
        "--duration",
        "1800",
        "--radiation",
        "state-space",
        "--seed",
        "3",
        "--out",
        csv.to_str().unwrap(),
        "--record-every",
        "10",
        "--json",
    ]);
    assert_eq!(v["radiation"], "state-space");
    assert!(v["state_space"]["stable"].as_bool().unwrap());
    let p = v["mean_power"].as_f64().unwrap();
    let fd = v["frequency_domain_power"].as_f64().unwrap();
    // Averaged over two repeat periods 2π/Δω: the sampling error is gone, not the numerics.
    assert!((p / fd - 1.0).abs() < 0.01, "{p} vs {fd}");
    let text = std::fs::read_to_string(&csv).unwrap();
    assert!(text.starts_with("time_s,heave_m,heave_velocity_m_per_s,"));
    assert_eq!(text.lines().count(), 1 + 1801);
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn time_coulomb_latching_reports_holds() {
    let v = json_of(&[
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
        "5e4",
        "--latching-r",
        "4",
        "--duration",
        "300",
        "--json",
    ]);
    assert!(v["frequency_domain_power"].is_null());
    let held = v["held_fraction"].as_f64().unwrap();
    assert!(held > 0.05 && held < 0.5, "{held}");
    assert!(v["events"].as_u64().unwrap() > 10);
    let (p, pa) = (
        v["mean_power"].as_f64().unwrap(),
        v["mean_absorbed_power"].as_f64().unwrap(),
    );
    assert!((pa / p - 1.0).abs() < 5e-3, "{p} vs {pa}");
}

#[test]
fn time_bad_input_exits_2_with_the_flag_named() {
    let base = [
        "time",
        "--radius",
        "5",
        "--period",
        "9",
        "--amplitude",
        "1",
        "--damping-star",
        "1",
    ];
    let with = |extra: &[&'static str]| -> Vec<&'static str> {
        base.iter().copied().chain(extra.iter().copied()).collect()
    };
    assert_error(&with(&["--dt", "0"]), "--dt = 0");
    assert_error(&with(&["--dt", "-0.1"]), "--dt = -0.1");
    assert_error(&with(&["--dt", "NaN"]), "--dt = NaN");
    assert_error(&with(&["--duration", "10"]), "memory window");
    assert_error(&with(&["--memory", "0"]), "--memory = 0");
    assert_error(&with(&["--average-from", "1e9"]), "--average-from");
    assert_error(
        &[
            "time",
            "--radius",
            "5",
            "--period",
            "2",
            "--amplitude",
            "1",
            "--damping-star",
            "1",
            "--dt",
            "0.4",
        ],
        "shortest wave period present is 2.000 s",
    );
    assert_error(
        &[
            "time",
            "--radius",
            "5",
            "--period",
            "9",
            "--amplitude",
            "1",
            "--pto",
            "coulomb",
        ],
        "--force",
    );
    assert_error(
        &[
            "time",
            "--radius",
            "5",
            "--period",
            "9",
            "--amplitude",
            "1",
            "--pto",
            "coulomb",
            "--force",
            "1e5",
            "--latching-r",
            "0.5",
        ],
        "--latching-r = 0.5",
    );
    assert_error(
        &["time", "--radius", "5", "--period", "9", "--amplitude", "1"],
        "--damping",
    );
    // A coarse (but accepted) step warns on stderr.
    let out = wec(&[
        "time",
        "--radius",
        "5",
        "--period",
        "4",
        "--amplitude",
        "1",
        "--damping-star",
        "1",
        "--dt",
        "0.4",
    ]);
    assert!(out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("warning: dt = 0.4 s gives only"));
}

#[test]
fn hydro_hemisphere_irf_reports_reconstruction_errors() {
    let v = json_of(&["hydro", "hemisphere", "--radius", "5", "--irf", "--json"]);
    let errors: Vec<&String> = v
        .as_object()
        .unwrap()
        .keys()
        .filter(|k| k.contains("error"))
        .collect();
    assert!(errors.len() >= 2, "{errors:?}");
    assert!(v["added_mass_error"].as_f64().unwrap() < 0.01);
    assert!(v["damping_error"].as_f64().unwrap() < 0.01);
    let g = v["memory_function"].as_array().unwrap();
    assert_eq!(g.len(), v["time"].as_array().unwrap().len());
    assert!(g[0].as_f64().unwrap() > 0.0);
}
