//! Optimal control through the doors (issue 16): `wec freq --control optimal` (hemisphere,
//! `--hydro`, `--spectrum`), `[control] kind = "optimal"` in a case file for `wec run` (the
//! same numbers bit for bit), `--out` series, the time-domain replay, infeasible limits.

mod common;

use std::path::{Path, PathBuf};

use common::{assert_error, json_of, wec};
use serde_json::Value;

fn repo(p: &str) -> String {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .join(p)
        .to_str()
        .unwrap()
        .to_string()
}

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("wec-control-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

const EX31: [&str; 7] = ["freq", "--radius", "5", "--period", "9", "--amplitude", "1"];

fn freq(extra: &[&str]) -> Value {
    let mut args: Vec<&str> = EX31.to_vec();
    args.extend_from_slice(extra);
    args.push("--json");
    json_of(&args)
}

fn num(v: &Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("not a number: {v}"))
}

/// Ex. 3.1 unconstrained: the optimum is the chapter's reactive control, P = P_max ≈ 711 kW
/// at |X| ≈ 7.13 m (to the QP's tolerance), as `--optimize damping,stiffness` gives it.
#[test]
fn unconstrained_optimum_is_exercise_3_1_reactive_control() {
    let j = freq(&["--control", "optimal"]);
    let reactive = freq(&["--optimize", "damping,stiffness"]);
    let p = num(&j["power"]);
    let pmax = num(&reactive["power_max"]);
    assert!((p / pmax - 1.0).abs() < 1e-7, "P = {p}, P_max = {pmax}");
    assert!((p / 1e3 - 711.0).abs() < 1.0, "P = {p}");
    let x = num(&j["displacement_amplitude"]);
    assert!(
        (x / num(&reactive["displacement_amplitude"]) - 1.0).abs() < 1e-5,
        "|X| = {x}"
    );
    assert!((x - 7.13).abs() < 0.01, "|X| = {x}");
    let c = &j["control"];
    assert_eq!(c["kind"], "optimal");
    for k in ["force", "stroke", "velocity"] {
        assert_eq!(c["constraints_active"][k], false, "{k}");
    }
    assert_eq!(c["objective_w"], j["power"]);
    assert!((num(&c["unconstrained_w"]) / pmax - 1.0).abs() < 1e-12);
    assert_eq!(c["stroke_max_m"], j["displacement_amplitude"]);
}

/// A 1 m stroke limit: active, the largest |x| is the limit, the power lies between the
/// single-harmonic bound `½|F_e|ωS − ½Bω²S²` and P_max, and is at least that of the best
/// linear damper that keeps the stroke within 1 m (`--damping` at the C where |X| = 1 m:
/// |X| falls with C, so the largest feasible C is found by bisection through the CLI).
#[test]
fn stroke_limit_of_one_metre_is_active() {
    let j = freq(&["--control", "optimal", "--max-stroke", "1"]);
    let c = &j["control"];
    assert_eq!(c["constraints_active"]["stroke"], true);
    assert_eq!(c["constraints_active"]["force"], false);
    let x = num(&j["displacement_amplitude"]);
    assert!((x - 1.0).abs() < 1e-4, "|x|max = {x}");
    let p = num(&j["power"]);
    let pmax = num(&c["unconstrained_w"]);
    assert!(p < pmax);
    // Brute force over the damping-only family: the smallest C with |X| <= 1 m maximises the
    // damper's power among the feasible ones (P = ½ ω² C |X|², |X| decreasing in C above
    // the C where the power peaks). Bisection on ln C over 1e4 .. 1e8 N s/m.
    let (mut lo, mut hi) = (1e4f64.ln(), 1e8f64.ln());
    for _ in 0..30 {
        let mid = 0.5 * (lo + hi);
        let c = format!("{}", mid.exp());
        let r = freq(&["--damping", &c]);
        if num(&r["displacement_amplitude"]) > 1.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let damper = freq(&["--damping", &format!("{}", hi.exp())]);
    assert!(num(&damper["displacement_amplitude"]) <= 1.0);
    let pd = num(&damper["power"]);
    eprintln!("stroke 1 m: optimal {p:.6e} W, best feasible damper {pd:.6e} W, P_max {pmax:.6e} W");
    assert!(p >= pd, "optimal {p} < damper {pd}");
}

/// Infeasible limits: a clear error naming both limits, exit 2, no output file.
#[test]
fn infeasible_limits_exit_2_naming_the_constraints() {
    let d = scratch("infeasible");
    let out = d.join("o.csv");
    let mut args: Vec<&str> = EX31.to_vec();
    let o = out.to_str().unwrap().to_string();
    args.extend_from_slice(&[
        "--control",
        "optimal",
        "--max-stroke",
        "0.1",
        "--max-force",
        "1e4",
        "--out",
        &o,
    ]);
    assert_error(&args, "infeasible");
    let err = String::from_utf8_lossy(&wec(&args).stderr).to_string();
    assert!(err.contains("--max-stroke = 0.1"), "{err}");
    assert!(err.contains("--max-force = 10000"), "{err}");
    assert!(!out.exists());
    // Bad limits are refused by the control's own check, named by their flag.
    let mut bad: Vec<&str> = EX31.to_vec();
    bad.extend_from_slice(&["--control", "optimal", "--max-force", "-1"]);
    assert_error(&bad, "--max-force = -1");
    let mut bad: Vec<&str> = EX31.to_vec();
    bad.extend_from_slice(&["--control", "optimal", "--damping", "1e5"]);
    assert_error(&bad, "--damping does not apply with --control optimal");
    let mut bad: Vec<&str> = EX31.to_vec();
    bad.extend_from_slice(&["--max-stroke", "1"]);
    let out = wec(&bad);
    assert_eq!(out.status.code(), Some(2));
}

const CASE: &str = r#"
[hydro.h]
hemisphere = { radius = 5.0 }

[[body]]
name = "body"
hydro = "h"

[[pto]]
name = "pto"
body = "body"

[control]
kind = "optimal"
max_stroke = 1.0

[waves]
kind = "regular"
period = 9.0
amplitude = 1.0
"#;

/// The case-file door gives the freq door's numbers bit for bit, and `--out` writes one
/// period of the optimal force and motion.
#[test]
fn case_file_door_equals_freq_door_bit_for_bit() {
    let d = scratch("doors");
    let case = d.join("case.toml");
    std::fs::write(&case, CASE).unwrap();
    let out = d.join("series.csv");
    let r = json_of(&[
        "run",
        case.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--json",
    ]);
    let f = freq(&["--control", "optimal", "--max-stroke", "1"]);
    assert_eq!(r["ptos"]["pto"]["mean_power"], f["power"]);
    assert_eq!(r["ptos"]["pto"]["kind"], "optimal");
    assert_eq!(
        r["bodies"]["body"]["heave_amplitude"],
        f["displacement_amplitude"]
    );
    assert_eq!(r["bodies"]["body"]["heave_std"], f["displacement_std"]);
    let mut rc = r["control"].clone();
    let mut fc = f["control"].clone();
    rc.as_object_mut().unwrap().remove("out");
    fc.as_object_mut().unwrap().remove("out");
    assert_eq!(rc, fc);
    for k in [
        "objective_w",
        "iterations",
        "constraints_active",
        "force_max_n",
        "stroke_max_m",
    ] {
        assert!(!rc[k].is_null(), "{k}");
    }
    let text = std::fs::read_to_string(&out).unwrap();
    let mut lines = text.lines();
    assert_eq!(
        lines.next().unwrap(),
        "time,pto.force,pto.stroke,pto.velocity,heave.displacement"
    );
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 320);
    let fmax = rows.iter().map(|r| r[1].abs()).fold(0.0, f64::max);
    let xmax = rows.iter().map(|r| r[4].abs()).fold(0.0, f64::max);
    assert!(fmax <= num(&r["control"]["force_max_n"]) * (1.0 + 1e-12));
    assert!(fmax >= num(&r["control"]["force_max_n"]) * 0.99);
    assert!(xmax <= 1.0 + 1e-4, "{xmax}");
    // --out without [control] is refused.
    let plain = d.join("plain.toml");
    std::fs::write(
        &plain,
        CASE.replace("[control]\nkind = \"optimal\"\nmax_stroke = 1.0\n", "")
            .replace("body = \"body\"\n", "body = \"body\"\ndamping = 1e5\n"),
    )
    .unwrap();
    assert_error(
        &[
            "run",
            plain.to_str().unwrap(),
            "--out",
            d.join("x.csv").to_str().unwrap(),
        ],
        "--out applies to a case with [control]",
    );
}

/// Tabulated data: unconstrained, the optimal control equals the reactive optimum of the same
/// data (`--optimize damping,stiffness`); with a stroke limit it is active.
#[test]
fn hydro_file_door() {
    let data = repo("examples/data/ex33-a5.json");
    let base = [
        "freq",
        "--hydro",
        &data,
        "--period",
        "8",
        "--amplitude",
        "1",
        "--json",
    ];
    let with = |extra: &[&str]| {
        let mut a: Vec<&str> = base.to_vec();
        a.extend_from_slice(extra);
        json_of(&a)
    };
    let free = with(&["--control", "optimal"]);
    let reactive = with(&["--optimize", "damping,stiffness"]);
    let p = num(&free["power"]);
    assert!((p / num(&reactive["power"]) - 1.0).abs() < 1e-6, "{p}");
    let lim = with(&["--control", "optimal", "--max-stroke", "1"]);
    assert_eq!(lim["control"]["constraints_active"]["stroke"], true);
    assert!(num(&lim["power"]) < p);
}

/// An irregular sea off the periodic grid is re-discretised on k·Δω (with a warning);
/// unconstrained, the power is the sum of the per-component optima (3.37), which is
/// `unconstrained_w`.
#[test]
fn spectrum_door() {
    let mut a: Vec<&str> = vec![
        "freq",
        "--radius",
        "5",
        "--spectrum",
        "pm",
        "--hs",
        "1.5",
        "--te",
        "9",
        "--omega-min",
        "0.3",
        "--omega-max",
        "1.5",
        "--components",
        "24",
        "--control",
        "optimal",
    ];
    a.push("--json");
    let j = json_of(&a);
    let c = &j["control"];
    assert!((num(&j["power"]) / num(&c["unconstrained_w"]) - 1.0).abs() < 1e-6);
    assert_eq!(j["components"], 25);
    assert_eq!(c["harmonics"], 30);
    assert!((num(&c["period_s"]) - std::f64::consts::TAU / 0.05).abs() < 1e-9);
    assert!(j["warnings"][0]
        .as_str()
        .unwrap()
        .contains("re-discretised on the periodic grid"));
    a.pop();
    a.extend_from_slice(&["--max-force", "1e5", "--json"]);
    let l = json_of(&a);
    assert_eq!(l["control"]["constraints_active"]["force"], true);
    assert!(num(&l["control"]["force_max_n"]) <= 1e5 * (1.0 + 1e-6));
    assert!(num(&l["power"]) < num(&j["power"]));
}

/// The shipped example: the optimal force replayed open loop through the Cummins solver
/// gives the frequency-domain mean power within 1 %; the replay is reported.
#[test]
fn time_domain_replay_of_the_example_within_one_percent() {
    let r = json_of(&["run", &repo("examples/hemisphere-optimal.toml"), "--json"]);
    assert_eq!(r["analysis"], "time");
    let rp = &r["control"]["replay"];
    let ratio = num(&rp["ratio"]);
    eprintln!("replay ratio {ratio}");
    assert!((ratio - 1.0).abs() < 0.01, "{ratio}");
    assert_eq!(rp["mean_power_w"], r["ptos"]["pto"]["mean_power"]);
    assert_eq!(r["control"]["constraints_active"]["stroke"], true);
    // The largest |x| of the replayed motion, after the transient, is the limit.
    let x = num(&r["bodies"]["body"]["heave_amplitude"]);
    assert!((x - 1.0).abs() < 0.01, "{x}");
}

/// The RM3 WAMIT data through `--hydro` (the float's heave): accepted although the spar's yaw
/// damping is BEM noise of either sign (~10⁻¹¹, a negligible DOF, not a sign error); the
/// unconstrained optimal control equals the reactive optimum, a 1 m stroke limit is active.
#[test]
fn rm3_wamit_door() {
    let data = repo("data/rm3/rm3.out");
    let base = [
        "freq",
        "--hydro",
        &data,
        "--period",
        "8",
        "--amplitude",
        "1",
        "--json",
    ];
    let with = |extra: &[&str]| {
        let mut a: Vec<&str> = base.to_vec();
        a.extend_from_slice(extra);
        json_of(&a)
    };
    let reactive = with(&["--optimize", "damping,stiffness"]);
    let free = with(&["--control", "optimal"]);
    let p = num(&free["power"]);
    assert!((p / num(&reactive["power"]) - 1.0).abs() < 1e-6, "{p}");
    let lim = with(&["--control", "optimal", "--max-stroke", "1"]);
    assert_eq!(lim["control"]["constraints_active"]["stroke"], true);
    assert!(num(&lim["power"]) < p);
}

/// `wec freq --control optimal --replay`: the optimal force replayed open loop through the
/// Cummins solver (settings of `wec_case::control::replay_settings`, stated in the JSON)
/// reproduces the frequency-domain mean power within 1 % — the analytic hemisphere with a
/// 1 m stroke limit (Ex. 3.1's wave), the re-discretised PM sea with a force limit, and the
/// RM3 float from its WAMIT data with a stroke limit. Without `--replay` there is none.
#[test]
fn freq_door_replay_within_one_percent() {
    let rm3 = repo("data/rm3/rm3.out");
    let cases: [&[&str]; 3] = [
        &[
            "freq",
            "--radius",
            "5",
            "--period",
            "9",
            "--amplitude",
            "1",
            "--max-stroke",
            "1",
        ],
        &[
            "freq",
            "--radius",
            "5",
            "--spectrum",
            "pm",
            "--hs",
            "1.5",
            "--te",
            "9",
            "--omega-min",
            "0.3",
            "--omega-max",
            "1.5",
            "--components",
            "24",
            "--max-force",
            "1e5",
        ],
        &[
            "freq",
            "--hydro",
            &rm3,
            "--period",
            "8",
            "--amplitude",
            "1",
            "--max-stroke",
            "1",
        ],
    ];
    for base in cases {
        let mut a: Vec<&str> = base.to_vec();
        a.extend_from_slice(&["--control", "optimal", "--json"]);
        let plain = json_of(&a);
        assert!(plain["replay_power"].is_null());
        a.push("--replay");
        let j = json_of(&a);
        assert_eq!(j["power"], plain["power"]);
        let ratio = num(&j["replay_ratio"]);
        eprintln!("{base:?}: replay ratio {ratio}");
        assert!((ratio - 1.0).abs() < 0.01, "{base:?}: {ratio}");
        assert!((num(&j["replay_power"]) / num(&j["power"]) - ratio).abs() < 1e-12);
        assert_eq!(j["control"]["replay"]["ratio"], j["replay_ratio"]);
        let ts = &j["replay_settings"];
        assert_eq!(num(&ts["ramp"]), 20.0);
        assert_eq!(num(&ts["average_from"]), 220.0);
        let omega_top = num(&j["control"]["harmonics"]) * std::f64::consts::TAU
            / num(&j["control"]["period_s"]);
        assert!(num(&ts["dt"]) * omega_top <= 0.15 + 1e-12);
    }
    // --replay needs --control.
    let mut bad: Vec<&str> = EX31.to_vec();
    bad.extend_from_slice(&["--damping", "1e5", "--replay"]);
    assert_eq!(wec(&bad).status.code(), Some(2));
}

/// `--max-power` / `max_power`: the instantaneous-power limit through both doors (the same
/// numbers bit for bit), active at 300 kW in Ex. 3.1's wave with the sequential convex
/// iterations and the peak |u ẏ| reported; the replay of the power-limited force within 1 %;
/// a bad value is refused by its flag's name.
#[test]
fn max_power_through_both_doors() {
    let f = freq(&["--control", "optimal", "--max-power", "3e5", "--replay"]);
    let c = &f["control"];
    assert_eq!(c["constraints_active"]["power"], true);
    assert_eq!(c["constraints_active"]["stroke"], false);
    assert_eq!(num(&c["max_power"]), 3e5);
    assert!(num(&c["convex_iterations"]) >= 1.0);
    let peak = num(&c["power_peak_w"]);
    assert!(
        (3e5 * (1.0 - 1e-5)..=3e5 * (1.0 + 1e-6)).contains(&peak),
        "{peak}"
    );
    let p = num(&f["power"]);
    assert!(p < 3e5 && p < num(&c["unconstrained_w"]), "{p}");
    assert!((num(&f["replay_ratio"]) - 1.0).abs() < 0.01);
    let d = scratch("max-power");
    let case = d.join("case.toml");
    std::fs::write(&case, CASE.replace("max_stroke = 1.0", "max_power = 3e5")).unwrap();
    let r = json_of(&["run", case.to_str().unwrap(), "--json"]);
    assert_eq!(r["ptos"]["pto"]["mean_power"], f["power"]);
    let mut fc = f["control"].clone();
    let mut rc = r["control"].clone();
    for m in [&mut fc, &mut rc] {
        let o = m.as_object_mut().unwrap();
        o.remove("out");
        o.remove("replay");
    }
    assert_eq!(rc, fc);
    let mut bad: Vec<&str> = EX31.to_vec();
    bad.extend_from_slice(&["--control", "optimal", "--max-power", "0"]);
    assert_error(&bad, "--max-power = 0");
}

/// Tabulated data with an irregular sea (issue 16): the chapter's band re-discretised on
/// k·0.0389 rad/s puts the first harmonic below the cylinder's WAMIT data (0.04 rad/s), which
/// used to fail. The basis now starts at k = 2 (`harmonic_range`, with a warning), nothing of
/// the sea is outside, the unconstrained power is the closed form, and the optimal force
/// replayed in the time domain (memory functions from the same data) gives the
/// frequency-domain power within 1 %, also with a force limit. The RM3 data (from 0.02
/// rad/s) keep k = 1.
#[test]
fn tabulated_data_with_an_irregular_sea() {
    let cyl = repo("data/bem-formats/cylinder/wamit/cyl.out");
    let rm3 = repo("data/rm3/rm3.out");
    let run = |hydro: &str, extra: &[&str]| {
        let mut a = vec![
            "freq",
            "--hydro",
            hydro,
            "--spectrum",
            "pm",
            "--hs",
            "0.3",
            "--te",
            "3",
            "--control",
            "optimal",
            "--replay",
            "--json",
        ];
        a.extend_from_slice(extra);
        json_of(&a)
    };
    let free = run(&cyl, &[]);
    let c = &free["control"];
    assert_eq!(c["harmonic_range"], serde_json::json!([2, 64]));
    assert_eq!(c["harmonics"], 63);
    assert_eq!(num(&c["sea_energy_outside_data"]), 0.0);
    assert!(free["warnings"]
        .as_array()
        .unwrap()
        .iter()
        .any(|w| w.as_str().unwrap().contains("below the hydrodynamic data")));
    assert!((num(&free["power"]) / num(&c["unconstrained_w"]) - 1.0).abs() < 1e-6);
    let lim = run(&cyl, &["--max-force", "300"]);
    assert_eq!(lim["control"]["constraints_active"]["force"], true);
    for j in [&free, &lim] {
        let r = num(&j["replay_ratio"]);
        eprintln!("cylinder: P = {:.6e} W, replay ratio {r}", num(&j["power"]));
        assert!((r - 1.0).abs() < 0.01, "{r}");
    }
    let r = run(&rm3, &["--max-stroke", "0.5"]);
    assert_eq!(r["control"]["harmonic_range"], serde_json::json!([1, 64]));
    assert!((num(&r["replay_ratio"]) - 1.0).abs() < 0.01);
}

/// Structured controllers through `wec freq` (issue 16, Build 2): `--control saturated-pi`
/// under a force limit gives the best clipped PI law, below the optimum of the same limits (40
/// harmonics) and within the limit; `--compare-controllers` lists every family with its fraction of the
/// optimum, the optimum itself at 1; options of the optimum only are refused with exit 2.
#[test]
fn structured_controllers_and_comparison_table() {
    let v = freq(&[
        "--control",
        "saturated-pi",
        "--max-force",
        "2e5",
        "--harmonics",
        "40",
    ]);
    let c = &v["control"];
    assert_eq!(c["kind"], "saturated-pi");
    assert_eq!(c["domain"], "time");
    let p = num(&v["power"]);
    let opt = num(&c["optimal_w"]);
    assert!(p > 0.0 && p <= opt * (1.0 + 1e-3), "{p} vs {opt}");
    assert!(num(&c["force_max_n"]) <= 2e5 * (1.0 + 1e-9));
    assert!(num(&c["parameters"]["damping"]) > 0.0);
    let t = freq(&[
        "--control",
        "optimal",
        "--max-force",
        "2e5",
        "--compare-controllers",
    ]);
    let rows = t["controllers"].as_array().unwrap();
    let kinds: Vec<&str> = rows.iter().map(|r| r["kind"].as_str().unwrap()).collect();
    assert_eq!(
        kinds,
        [
            "damping",
            "pi",
            "saturated-pi",
            "latching",
            "declutching",
            "optimal"
        ]
    );
    let last = rows.last().unwrap();
    assert_eq!(num(&last["fraction_of_optimum"]), 1.0);
    assert_eq!(num(&last["power_w"]), num(&t["power"]));
    // The default 10 harmonics under-resolve the bang-bang optimum (86.4 kW with 40, 84.9
    // with 10): the saturated PI law (86.3 kW) is above it (a warning says so).
    let sat = rows.iter().find(|r| r["kind"] == "saturated-pi").unwrap();
    assert!((num(&sat["power_w"]) / p - 1.0).abs() < 1e-3);
    assert!(num(&sat["fraction_of_optimum"]) > 1.0);
    let mut args: Vec<&str> = EX31.to_vec();
    args.extend_from_slice(&["--control", "latching", "--max-force", "2e5", "--replay"]);
    assert_error(&args, "--replay");
}
