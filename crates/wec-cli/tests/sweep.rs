//! `wec sweep`: each cell equals `wec run` of its sea state, three shards merged equal the
//! single run byte for byte, `--resume` completes a partial result, and bad sea-state input
//! exits 2 naming the row and writes nothing.

mod common;

use common::{assert_error, json_of, wec};

use std::path::{Path, PathBuf};

use serde_json::Value;

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("wec-sweep-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// examples/rm3-sweep.toml with its WAMIT path absolute (so the copy runs from anywhere) and
/// its `[waves]` hs, te and seed replaced.
fn rm3_case(dir: &Path, waves: Option<(f64, f64, u64)>) -> PathBuf {
    let text = std::fs::read_to_string(repo().join("examples/rm3-sweep.toml")).unwrap();
    let wamit = repo().join("data/rm3/rm3");
    let mut text = text.replace("\"../data/rm3/rm3\"", &format!("{:?}", s(&wamit)));
    if let Some((hs, te, seed)) = waves {
        let mut out = String::new();
        let mut in_waves = false;
        for line in text.lines() {
            if line.starts_with('[') {
                in_waves = line.starts_with("[waves]");
            }
            let key = line.split('=').next().unwrap_or("").trim();
            let line = match (in_waves, key) {
                (true, "hs") => format!("hs = {hs:?}"),
                (true, "te") => format!("te = {te:?}"),
                (true, "seed") => format!("seed = {seed}"),
                _ => line.to_string(),
            };
            out.push_str(&line);
            out.push('\n');
        }
        text = out;
    }
    let p = dir.join(format!(
        "case-{}.toml",
        waves.map(|w| w.2).unwrap_or_default()
    ));
    std::fs::write(&p, text).unwrap();
    p
}

fn clusters() -> PathBuf {
    repo().join("data/sites/pacwave_cluster_32.csv")
}

fn sweep_args<'a>(case: &'a str, csv: &'a str) -> Vec<&'a str> {
    vec![
        "sweep",
        case,
        "--sea-states",
        csv,
        "--hs",
        "Hm0",
        "--te",
        "Te",
        "--weight",
        "weights",
        "--quiet",
    ]
}

#[test]
fn each_cell_equals_wec_run_of_its_sea_state() {
    let dir = scratch("cells");
    let case = rm3_case(&dir, None);
    let csv = clusters();
    let mut args = sweep_args(s(&case), s(&csv));
    args.push("--json");
    let r = json_of(&args);
    let cells = r["cells"].as_array().unwrap();
    assert_eq!(cells.len(), 32);
    assert!(r["maep_kwh"].as_f64().unwrap() > 0.0);
    for c in cells.iter().step_by(7) {
        let one = rm3_case(
            &dir,
            Some((
                c["hs"].as_f64().unwrap(),
                c["te"].as_f64().unwrap(),
                c["seed"].as_u64().unwrap(),
            )),
        );
        let run = json_of(&["run", s(&one), "--json"]);
        assert_eq!(run["ptos"]["pto"]["mean_power"], c["pto_power"][0], "{c}");
        assert_eq!(run["ptos"]["pto"]["damping"], c["settings"]["pto.damping"]);
        assert_eq!(run["waves"]["wave_power_per_metre"], c["energy_flux"]);
    }
}

#[test]
fn three_shards_merged_equal_the_single_run_byte_for_byte() {
    let dir = scratch("shards");
    let case = rm3_case(&dir, None);
    let csv = clusters();
    let single = dir.join("single.json");
    let mut args = sweep_args(s(&case), s(&csv));
    args.extend(["--rated-power", "3e5", "--out", s(&single)]);
    assert!(wec(&args).status.success());
    let mut parts = Vec::new();
    for k in 1..=3 {
        let p = dir.join(format!("part{k}.json"));
        let shard = format!("{k}/3");
        let mut a = sweep_args(s(&case), s(&csv));
        a.extend(["--rated-power", "3e5", "--shard", &shard, "--out", s(&p)]);
        let out = wec(&a);
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        parts.push(p);
    }
    let merged = dir.join("merged.json");
    let mut a = vec!["sweep", "merge"];
    a.extend(parts.iter().map(|p| s(p)));
    a.extend(["--out", s(&merged)]);
    let out = wec(&a);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert_eq!(
        std::fs::read(&merged).unwrap(),
        std::fs::read(&single).unwrap()
    );
    // The heat map of the result, PNG and SVG.
    for ext in ["png", "svg"] {
        let img = dir.join(format!("matrix.{ext}"));
        let out = wec(&["plot", s(&single), "--out", s(&img)]);
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let bytes = std::fs::read(&img).unwrap();
        if ext == "png" {
            assert_eq!(&bytes[1..4], b"PNG");
        } else {
            assert!(String::from_utf8_lossy(&bytes).contains("<svg"));
        }
    }
    // Two parts only: incomplete, with a warning, no MAEP.
    let m2 = dir.join("m2.json");
    let out = wec(&[
        "sweep",
        "merge",
        s(&parts[0]),
        s(&parts[2]),
        "--out",
        s(&m2),
        "--json",
    ]);
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["complete"], false);
    assert!(v["maep_kwh"].is_null());
    // --resume over a shard's file completes it into the single run.
    let resumed = dir.join("resumed.json");
    std::fs::copy(&parts[1], &resumed).unwrap();
    let mut a = sweep_args(s(&case), s(&csv));
    a.extend(["--rated-power", "3e5", "--resume", "--out", s(&resumed)]);
    assert!(wec(&a).status.success());
    assert_eq!(
        std::fs::read(&resumed).unwrap(),
        std::fs::read(&single).unwrap()
    );
    // --resume refuses the file of another sweep.
    let mut a = sweep_args(s(&case), s(&csv));
    a.extend(["--rated-power", "4e5", "--resume", "--out", s(&resumed)]);
    assert_error(&a, "another sweep");
}

#[test]
fn bad_sea_states_exit_2_naming_the_row_and_write_nothing() {
    let dir = scratch("bad");
    let case = rm3_case(&dir, None);
    let out = dir.join("out.json");
    let cases: [(&str, &str); 5] = [
        ("hs,te,weight\n1,8,0.5\n-2,9,0.5\n", ":3: Hs = -2"),
        ("height,te\n1,8\n", "no significant wave height (Hs) column"),
        ("hs,te\n1,8\n1,70\n", "row 3"),
        ("hs,te\n1,8\n1,abc\n", ":3: column 'te' = 'abc'"),
        ("hs,te,weight\n1,8,-1\n", "weight = -1"),
    ];
    for (i, (text, needle)) in cases.iter().enumerate() {
        let f = dir.join(format!("seas{i}.csv"));
        std::fs::write(&f, text).unwrap();
        assert_error(
            &[
                "sweep",
                s(&case),
                "--sea-states",
                s(&f),
                "--out",
                s(&out),
                "--quiet",
            ],
            needle,
        );
        assert!(!out.exists(), "no output after an error ({needle})");
    }
    // Weights not summing to 1: a warning, normalised.
    let f = dir.join("hours.csv");
    std::fs::write(&f, "hs,te,hours\n1,8,100\n2,9,300\n").unwrap();
    let o = wec(&[
        "sweep",
        s(&case),
        "--sea-states",
        s(&f),
        "--json",
        "--quiet",
    ]);
    assert!(o.status.success());
    assert!(String::from_utf8_lossy(&o.stderr).contains("normalised"));
    let v: Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["cells"][0]["weight"], 0.25);
    // A record whose bins hold nothing.
    let rec = repo().join("data/sites/hindcast_1995_first10days.csv");
    assert_error(
        &[
            "sweep",
            s(&case),
            "--record",
            s(&rec),
            "--hs-bins",
            "20:30:1",
            "--te-bins",
            "4:20:1",
            "--out",
            s(&out),
        ],
        "every bin is empty",
    );
    assert!(!out.exists());
    assert_error(
        &[
            "sweep",
            s(&case),
            "--record",
            s(&rec),
            "--hs-bins",
            "0:1:0.3",
            "--te-bins",
            "4:20:1",
        ],
        "whole number",
    );
    assert_error(
        &["sweep", s(&case), "--sea-states", s(&f), "--shard", "4/3"],
        "--shard",
    );
}

#[test]
fn the_case_file_grid_and_a_binned_record() {
    let dir = scratch("grid");
    let case = rm3_case(&dir, None);
    // The [sweep] grid of the example: 20 x 20.
    let r = json_of(&["sweep", s(&case), "--json", "--quiet"]);
    assert_eq!(r["cells"].as_array().unwrap().len(), 400);
    let pm = &r["power_matrix"];
    assert_eq!(pm["hs_edges"].as_array().unwrap().len(), 21);
    assert_eq!(pm["mean_power"].as_array().unwrap().len(), 20);
    // A record binned: the power matrix takes the bins.
    let rec = repo().join("data/sites/hindcast_1995_first10days.csv");
    let r = json_of(&[
        "sweep",
        s(&case),
        "--record",
        s(&rec),
        "--hs-bins",
        "0:7:0.5",
        "--te-bins",
        "3:23:1",
        "--json",
        "--quiet",
    ]);
    assert_eq!(r["power_matrix"]["hs_edges"].as_array().unwrap().len(), 15);
    let total: f64 = r["cells"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c["weight"].as_f64().unwrap())
        .sum();
    assert!((total - 1.0).abs() < 1e-12);
}
