//! End-to-end tests of `wec time --pto hydraulic` and `--pto coulomb` (issue 4 CLI contract).

mod common;

use common::{assert_error, json_of};

const REGULAR: [&str; 6] = ["--radius", "5", "--period", "9", "--amplitude", "0.667"];
const LATCHING: [&str; 8] = [
    "--pto",
    "hydraulic",
    "--ram-area",
    "0.0314",
    "--gas-mass-hp",
    "100",
    "--gas-mass-lp",
    "20",
];

fn args<'a>(parts: &[&[&'a str]]) -> Vec<&'a str> {
    let mut v = vec!["time"];
    for p in parts {
        v.extend_from_slice(p);
    }
    v
}

/// The §3.7.5 case: the JSON contract, the chapter's P/Hs² within 5 % (one seed; the 8-seed
/// mean is in wec-time's tests), energy balance and gas temperatures.
#[test]
fn hydraulic_contract_section_3_7_5() {
    let v = json_of(&args(&[
        &[
            "--radius",
            "5",
            "--spectrum",
            "pm",
            "--hs",
            "1.5",
            "--te",
            "11",
        ],
        &[
            "--duration",
            "7200",
            "--pto",
            "hydraulic",
            "--ram-area",
            "0.01767",
        ],
        &[
            "--gas-mass-hp",
            "150",
            "--gas-mass-lp",
            "30",
            "--gas-volume",
            "5.17",
        ],
        &["--control-g", "0.6e-6", "--json"],
    ]));
    for k in [
        "mean_power",
        "machine_power",
        "machine_power_std_ratio",
        "p1_mean_bar",
        "p2_mean_bar",
        "max_displacement",
        "held_fraction",
        "control_g",
    ] {
        assert!(v[k].is_number(), "{k} missing: {v}");
    }
    let p = v["mean_power"].as_f64().unwrap() / 2.25e3;
    assert!((p / 10.21 - 1.0).abs() < 0.05, "P/Hs² = {p}");
    assert!(v["energy_balance_error"].as_f64().unwrap().abs() < 0.01);
    assert!((v["t1_mean"].as_f64().unwrap() - 300.0).abs() <= 0.5);
    assert!((v["control_g"].as_f64().unwrap() - 0.6e-6).abs() < 1e-15);
    assert!(v["p1_mean_bar"].as_f64().unwrap() > v["p2_mean_bar"].as_f64().unwrap());
}

/// `--optimize control-g` for latching R = 16 in the regular wave finds the chapter's
/// G ≈ 7.7e-6 s/kg (within 5 %); the CSV has the gas columns.
#[test]
fn hydraulic_optimize_control_g_and_csv() {
    let dir = std::env::temp_dir().join(format!("wec-hyd-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let csv = dir.join("run.csv");
    let csv_s = csv.to_str().unwrap();
    let v = json_of(&args(&[
        &REGULAR,
        &["--duration", "2100", "--average-from", "300"],
        &LATCHING,
        &[
            "--gas-volume",
            "3.45",
            "--latching-r",
            "16",
            "--optimize",
            "control-g",
        ],
        &["--out", csv_s, "--record-every", "10", "--json"],
    ]));
    let g = v["control_g"].as_f64().unwrap();
    assert!((g / 7.7e-6 - 1.0).abs() < 0.05, "G_opt = {g}");
    assert!(v["mean_power"].as_f64().unwrap() < 316.4e3);
    assert!(v["optimization"]["evaluations"].as_u64().unwrap() > 3);
    let text = std::fs::read_to_string(&csv).unwrap();
    let header = text.lines().next().unwrap();
    for col in [
        "time_s",
        "heave_m",
        "held",
        "hp_gas_volume_m3",
        "p1_bar",
        "machine_power_W",
    ] {
        assert!(header.split(',').any(|c| c == col), "{col} not in {header}");
    }
    // 21 001 steps recorded every 10th (+ the last).
    assert_eq!(text.lines().count(), 1 + 2101);
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn coulomb_force_flag() {
    let v = json_of(&args(&[
        &REGULAR,
        &[
            "--duration",
            "600",
            "--pto",
            "coulomb",
            "--force",
            "2.5e5",
            "--json",
        ],
    ]));
    assert!(v["mean_power"].as_f64().unwrap() > 0.0);
    assert!(v["held_fraction"].as_f64().unwrap() > 0.0);
}

#[test]
fn hydraulic_bad_input_exits_2_naming_the_flag() {
    let base = args(&[&REGULAR, &["--duration", "300"], &LATCHING]);
    let with = |extra: &[&'static str]| {
        let mut v = base.clone();
        v.extend_from_slice(extra);
        v
    };
    assert_error(
        &with(&["--gas-volume", "3.45", "--control-g", "-0.000001"]),
        "--control-g = -0.000001",
    );
    assert_error(
        &with(&["--gas-volume", "3.45", "--control-g", "0"]),
        "--control-g = 0",
    );
    assert_error(
        &with(&[
            "--gas-volume",
            "3.45",
            "--control-g",
            "1e-6",
            "--latching-r",
            "0.5",
        ]),
        "--latching-r = 0.5",
    );
    assert_error(
        &with(&["--gas-volume", "-1", "--control-g", "1e-6"]),
        "--gas-volume = -1",
    );
    assert_error(
        &with(&["--gas-volume", "0.05", "--control-g", "1e-6"]),
        "--gas-volume = 0.05 m³ is too small",
    );
    assert_error(&with(&["--control-g", "1e-6"]), "--gas-volume is required");
    let mut neg = args(&[&REGULAR, &["--duration", "300", "--pto", "hydraulic"]]);
    neg.extend_from_slice(&[
        "--ram-area",
        "0.0314",
        "--gas-mass-hp",
        "-100",
        "--gas-mass-lp",
        "20",
        "--gas-volume",
        "3.45",
        "--control-g",
        "1e-6",
    ]);
    assert_error(&neg, "--gas-mass-hp = -100");
    // A gas volume that holds the gas at the start but not at the pressures the sea drives.
    let rough = [
        "time",
        "--radius",
        "5",
        "--spectrum",
        "pm",
        "--hs",
        "4",
        "--te",
        "11",
        "--duration",
        "1800",
        "--pto",
        "hydraulic",
        "--ram-area",
        "0.01767",
        "--gas-mass-hp",
        "150",
        "--gas-mass-lp",
        "30",
        "--gas-volume",
        "0.2",
        "--control-g",
        "0.6e-6",
    ];
    assert_error(&rough, "gas-volume = 0.2 m³ is too small");
}
