//! End-to-end tests of `wec report` (issue 15, build 3): the report of each kind of case is one
//! self-contained HTML file whose data block holds the plots the CLI reports; a failing case
//! or a refused output exits 2 and writes nothing. The page itself is opened in Chromium by
//! tests/browser (scripts/test-all.sh).

mod common;

use std::path::{Path, PathBuf};

use common::{assert_error, json_of};
use serde_json::Value;

fn tmp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("wec-report-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn repo(rel: &str) -> String {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .join(rel)
        .to_str()
        .unwrap()
        .to_string()
}

/// The page's data block, parsed.
fn page_data(html: &str) -> Value {
    let start = html
        .find(r#"<script type="application/json" id="wec-data">"#)
        .expect("data block");
    let body = &html[start..];
    let body = &body[body.find('>').unwrap() + 1..];
    let end = body.find("</script>").unwrap();
    serde_json::from_str(&body[..end].replace("<\\/", "</")).expect("data block is JSON")
}

/// Nothing in the page points outside it: no external scripts, styles, fonts or images.
fn assert_self_contained(html: &str) {
    let lower = html.to_ascii_lowercase();
    for needle in [
        "<script src",
        "<link ",
        "@import",
        "@font-face",
        "<img ",
        "<iframe",
    ] {
        assert!(!lower.contains(needle), "the page contains '{needle}'");
    }
    assert_eq!(
        html.matches("<script").count(),
        html.matches("</script>").count()
    );
    // The licences of the vendored code travel with it.
    assert!(html.contains("Copyright (c) 2022 Leon Sorokin"));
    assert!(html.contains("three.js authors"));
}

fn traces(data: &Value) -> Vec<(String, usize)> {
    data["charts"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| {
            (
                c["id"].as_str().unwrap().to_string(),
                c["series"].as_array().unwrap().len(),
            )
        })
        .collect()
}

#[test]
fn rm3_irregular_report_is_self_contained_and_complete() {
    let dir = tmp("rm3");
    let out = dir.join("rm3.html");
    let j = json_of(&[
        "--json",
        "report",
        &repo("examples/rm3-irregular.toml"),
        "--out",
        out.to_str().unwrap(),
    ]);
    let html = std::fs::read_to_string(&out).unwrap();
    assert_eq!(j["bytes"].as_u64().unwrap() as usize, html.len());
    assert_self_contained(&html);
    // The inputs: the case file text (escaped) and the provenance of the WAMIT data.
    assert!(html.contains("spectrum = &quot;pm&quot;"));
    assert!(html.contains("rm3"));
    let data = page_data(&html);
    let t = traces(&data);
    let get = |id: &str| t.iter().find(|(k, _)| k == id).map(|(_, n)| *n);
    assert_eq!(get("motion"), Some(3), "η and two heaves: {t:?}");
    assert_eq!(get("spectra"), Some(4), "S(ω), η, two heaves: {t:?}");
    assert_eq!(get("excitation0"), Some(2));
    for (id, n) in &t {
        assert_eq!(j["charts"][id].as_u64(), Some(*n as u64), "{id}");
    }
    assert_eq!(data["bodies"].as_array().unwrap().len(), 2);
    // 4001 samples of a 400 s run at dt = 0.1 s: written whole, the animation at every step.
    assert_eq!(data["time_x"].as_array().unwrap().len(), 4001);
    assert_eq!(data["anim"]["t"].as_array().unwrap().len(), 4001);
    // 225 wave components for the free surface.
    assert_eq!(data["waves"]["lines"].as_array().unwrap().len(), 225);
    // The summary carries the run's numbers (the same JSON as `wec run`).
    let run = json_of(&["--json", "run", &repo("examples/rm3-irregular.toml")]);
    let p = run["ptos"]["pto"]["mean_power"].as_f64().unwrap();
    // Shown with 6 significant digits (RM3 absorbs about 130 kW here: no decimals).
    assert!((1e5..1e6).contains(&p), "{p}");
    let shown = format!("<td class=\"num\">{:.0}</td>", (p / 10.0).round() * 10.0);
    assert!(html.contains(&shown), "{shown}");
}

#[test]
fn long_hydraulic_run_is_decimated_and_shows_the_pressures() {
    let dir = tmp("hemi");
    let out = dir.join("hemi.html");
    let j = json_of(&[
        "--json",
        "report",
        &repo("examples/hemisphere-hydraulic.toml"),
        "--out",
        out.to_str().unwrap(),
    ]);
    let html = std::fs::read_to_string(&out).unwrap();
    assert_self_contained(&html);
    let data = page_data(&html);
    // 72 001 samples → 2 000 buckets of min and max.
    assert_eq!(data["time_x"].as_array().unwrap().len(), 4000);
    let charts = data["charts"].as_array().unwrap();
    let motion = charts.iter().find(|c| c["id"] == "motion").unwrap();
    assert_eq!(motion["decimated"], true);
    assert_eq!(motion["samples"], 72001);
    assert!(
        charts.iter().any(|c| c["series"]
            .as_array()
            .unwrap()
            .iter()
            .any(|s| s["label"] == "p1_bar")),
        "the HP accumulator pressure is plotted"
    );
    assert!(data["anim"]["t"].as_array().unwrap().len() <= 6000);
    // A few hundred kB of data beside the 0.6 MB of libraries.
    let bytes = j["bytes"].as_u64().unwrap();
    assert!(bytes < 2_500_000, "{bytes} bytes");
}

#[test]
fn report_of_a_case_on_wec_bem_data_draws_its_mesh() {
    let dir = tmp("bem");
    let json = dir.join("cyl.json");
    let gdf = dir.join("cyl.gdf");
    let omegas: Vec<String> = (0..29)
        .map(|i| format!("{:.2}", 0.2 + 0.1 * i as f64))
        .collect();
    json_of(&[
        "--json",
        "bem",
        "--body",
        "cylinder",
        "--radius",
        "3",
        "--draft",
        "4",
        "--panels",
        "16",
        "--omega",
        &omegas.join(","),
        "--out",
        json.to_str().unwrap(),
        "--export-mesh",
        gdf.to_str().unwrap(),
    ]);
    let case = dir.join("cyl.toml");
    std::fs::write(
        &case,
        "title = \"cylinder from wec bem\"\n[hydro.bem]\njson = \"cyl.json\"\n\
         [[body]]\nname = \"cyl\"\nhydro = \"bem\"\n\
         [[pto]]\nname = \"pto\"\nbody = \"cyl\"\nmode = \"heave\"\ndamping = 5e4\n\
         [waves]\nkind = \"irregular\"\nspectrum = \"pm\"\nhs = 1.0\ntp = 7.0\n\
         [analysis]\ndomain = \"time\"\ndt = 0.1\nduration = 200.0\nramp = 50.0\n",
    )
    .unwrap();
    let out = dir.join("cyl.html");
    let j = json_of(&[
        "--json",
        "report",
        case.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--mesh",
        &format!("cyl={}", gdf.display()),
    ]);
    assert_eq!(j["bodies"][0], "cyl");
    let html = std::fs::read_to_string(&out).unwrap();
    let data = page_data(&html);
    let body = &data["bodies"][0];
    assert!(body["shape"].as_str().unwrap().starts_with("mesh "));
    // The mesh's vertices: a cylinder of radius 3 m and draft 4 m.
    let pos: Vec<f64> = body["positions"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect();
    let rmax = pos.chunks(3).map(|p| p[0].hypot(p[1])).fold(0.0, f64::max);
    let zmin = pos.chunks(3).map(|p| p[2]).fold(0.0, f64::min);
    assert!(
        (rmax - 3.0).abs() < 1e-5 && (zmin + 4.0).abs() < 1e-5,
        "{rmax} {zmin}"
    );
    // Without --mesh: the stand-in cylinder from C33 and the volume, close to the real one
    // (the polygonal mesh has a slightly smaller waterplane and volume).
    let out2 = dir.join("cyl2.html");
    json_of(&[
        "--json",
        "report",
        case.to_str().unwrap(),
        "--out",
        out2.to_str().unwrap(),
    ]);
    let data2 = page_data(&std::fs::read_to_string(&out2).unwrap());
    let shape = data2["bodies"][0]["shape"].as_str().unwrap();
    assert!(shape.starts_with("equivalent cylinder"), "{shape}");
    let pos2: Vec<f64> = data2["bodies"][0]["positions"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect();
    let r2 = pos2.chunks(3).map(|p| p[0].hypot(p[1])).fold(0.0, f64::max);
    let z2 = pos2.chunks(3).map(|p| p[2]).fold(0.0, f64::min);
    assert!(
        (r2 - 3.0).abs() < 0.1 && (z2 + 4.0).abs() < 0.1,
        "{r2} {z2}"
    );
}

#[test]
fn failing_case_or_refused_output_writes_nothing() {
    let dir = tmp("bad");
    let out = dir.join("r.html");
    let o = out.to_str().unwrap();
    // A case that fails: a wave frequency (4π rad/s) above the data (to 5.2 rad/s).
    let case = dir.join("bad.toml");
    let text = std::fs::read_to_string(repo("examples/rm3-regular.toml"))
        .unwrap()
        .replace("../data/rm3/rm3", &repo("data/rm3/rm3"))
        .replace("period = 8.0", "period = 0.5");
    std::fs::write(&case, text).unwrap();
    assert_error(
        &["report", case.to_str().unwrap(), "--out", o],
        "outside the hydrodynamic data",
    );
    assert!(!out.exists(), "no file after a failing case");
    assert_error(&["report", "no-such-case.toml", "--out", o], "no-such-case");
    assert!(!out.exists());
    // --mesh naming a body the case does not have.
    assert_error(
        &[
            "report",
            &repo("examples/rm3-irregular.toml"),
            "--out",
            o,
            "--mesh",
            "buoy=x.gdf",
        ],
        "no body 'buoy'",
    );
    assert_error(
        &[
            "report",
            &repo("examples/rm3-irregular.toml"),
            "--out",
            o,
            "--mesh",
            "float",
        ],
        "BODY=FILE",
    );
    assert!(!out.exists());
    // Never clobber a file that is not a report, nor the case file.
    let precious = dir.join("notes.txt");
    std::fs::write(&precious, "keep me").unwrap();
    assert_error(
        &[
            "report",
            &repo("examples/rm3-irregular.toml"),
            "--out",
            precious.to_str().unwrap(),
        ],
        "not an HTML file",
    );
    assert_eq!(std::fs::read_to_string(&precious).unwrap(), "keep me");
    assert_error(
        &[
            "report",
            case.to_str().unwrap(),
            "--out",
            case.to_str().unwrap(),
        ],
        "is the case file",
    );
    assert_error(
        &[
            "report",
            &repo("examples/rm3-irregular.toml"),
            "--out",
            dir.to_str().unwrap(),
        ],
        "not a regular file",
    );
}

/// A case that meshes its body itself (`geometry = {...}`, solved by the case's BEM) in the
/// frequency domain: the page draws the mesh that was solved, has the coefficient plots, no
/// time series, and animates one period of the steady motion.
#[test]
fn report_of_a_bem_case_draws_the_solved_mesh() {
    let dir = tmp("bemcase");
    let text = std::fs::read_to_string(repo("examples/hemisphere-bem.toml"))
        .unwrap()
        .replace("panels = 64 ", "panels = 16 ");
    assert!(text.contains("panels = 16"));
    let case = dir.join("hemisphere-bem.toml");
    std::fs::write(&case, text).unwrap();
    let out = dir.join("h.html");
    let j = json_of(&[
        "--json",
        "report",
        case.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    let data = page_data(&std::fs::read_to_string(&out).unwrap());
    assert!(data["time_x"].is_null(), "no time series");
    // The animation: one period of the steady motion ξ = |X| cos(ωt + arg X), 48 frames.
    let run = json_of(&["--json", "run", case.to_str().unwrap()]);
    let (amp, phase) = (
        run["bodies"]["buoy"]["heave_amplitude"].as_f64().unwrap(),
        run["bodies"]["buoy"]["heave_phase_deg"]
            .as_f64()
            .unwrap()
            .to_radians(),
    );
    let anim = &data["anim"];
    assert_eq!(anim["periodic"], true);
    assert_eq!(anim["t"].as_array().unwrap().len(), 49);
    let t12 = anim["t"][12].as_f64().unwrap();
    let h12 = anim["bodies"][0]["heave"][12].as_f64().unwrap();
    let omega = std::f64::consts::TAU / 9.0;
    assert!((t12 - 9.0 / 4.0).abs() < 1e-5, "a quarter period: {t12}");
    assert!((h12 - amp * (omega * t12 + phase).cos()).abs() < 1e-5 * amp);
    let ids: Vec<&str> = data["charts"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c["id"].as_str().unwrap())
        .collect();
    assert_eq!(ids, ["added_mass0", "damping0", "excitation0"], "{j}");
    let body = &data["bodies"][0];
    assert!(
        body["shape"].as_str().unwrap().contains("BEM solved"),
        "{}",
        body["shape"]
    );
    // The solved hemisphere: radius 5 m, down to z = −5 m, waterline at z = 0.
    let pos: Vec<f64> = body["positions"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect();
    let rmax = pos.chunks(3).map(|p| p[0].hypot(p[1])).fold(0.0, f64::max);
    let (zmin, zmax) = pos
        .chunks(3)
        .fold((0.0_f64, -1.0_f64), |(a, b), p| (a.min(p[2]), b.max(p[2])));
    assert!((rmax - 5.0).abs() < 1e-4 && (zmin + 5.0).abs() < 1e-3 && zmax.abs() < 1e-9);
}
