//! `wec run CASE.toml`: the JSON contract, one-body cases equal to `wec freq`, the RM3
//! examples, and bad case files (file:line in the message, exit code 2).

mod common;

use common::{json_of, wec};

use std::path::{Path, PathBuf};

use serde_json::Value;

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("wec-run-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn write_case(name: &str, text: &str) -> PathBuf {
    let p = scratch(name).join("case.toml");
    std::fs::write(&p, text).unwrap();
    p
}

fn assert_case_error(case: &Path, line: Option<usize>, needle: &str) {
    let out = wec(&["run", case.to_str().unwrap(), "--json"]);
    assert_eq!(out.status.code(), Some(2), "should exit 2");
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains(needle),
        "stderr should mention '{needle}': {err}"
    );
    if let Some(l) = line {
        let tag = format!("case.toml:{l}:");
        assert!(err.contains(&tag), "stderr should name {tag}: {err}");
    }
    assert!(!err.contains("panicked"), "panic: {err}");
    assert!(out.stdout.is_empty(), "no JSON on error");
}

const HEMI: &str = r#"
[hydro.h]
hemisphere = { radius = 5.0 }

[[body]]
name = "buoy"
hydro = "h"

[[pto]]
name = "pto"
body = "buoy"
damping = 40000.0
"#;

#[test]
fn one_body_regular_case_equals_wec_freq_exactly() {
    let case = write_case(
        "onebody-reg",
        &format!("{HEMI}\n[waves]\nkind = \"regular\"\nperiod = 9.0\namplitude = 1.0\n"),
    );
    let r = json_of(&["run", case.to_str().unwrap(), "--json"]);
    let f = json_of(&[
        "freq",
        "--radius",
        "5",
        "--period",
        "9",
        "--amplitude",
        "1",
        "--damping",
        "40000",
        "--json",
    ]);
    assert_eq!(r["analysis"], "frequency");
    assert_eq!(r["ptos"]["pto"]["mean_power"], f["power"]);
    assert_eq!(
        r["bodies"]["buoy"]["heave_amplitude"],
        f["displacement_amplitude"]
    );
    assert_eq!(
        r["ptos"]["pto"]["relative_amplitude"],
        f["displacement_amplitude"]
    );
}

#[test]
fn one_body_irregular_case_equals_wec_freq_exactly() {
    let case = write_case(
        "onebody-irr",
        &format!("{HEMI}\n[waves]\nkind = \"irregular\"\nspectrum = \"pm\"\nhs = 2.0\nte = 9.0\n"),
    );
    let r = json_of(&["run", case.to_str().unwrap(), "--json"]);
    let f = json_of(&[
        "freq",
        "--radius",
        "5",
        "--spectrum",
        "pm",
        "--hs",
        "2",
        "--te",
        "9",
        "--damping",
        "40000",
        "--json",
    ]);
    assert_eq!(r["ptos"]["pto"]["mean_power"], f["power"]);
    assert_eq!(r["bodies"]["buoy"]["heave_std"], f["displacement_std"]);
}

#[test]
fn one_body_optimised_damping_equals_wec_freq() {
    let text = HEMI.replace("damping = 40000.0", "optimize = \"damping\"");
    let case = write_case(
        "onebody-opt",
        &format!("{text}\n[waves]\nkind = \"regular\"\nperiod = 9.0\namplitude = 1.0\n"),
    );
    let r = json_of(&["run", case.to_str().unwrap(), "--json"]);
    let f = json_of(&[
        "freq",
        "--radius",
        "5",
        "--period",
        "9",
        "--amplitude",
        "1",
        "--optimize",
        "damping",
        "--json",
    ]);
    assert_eq!(r["ptos"]["pto"]["damping"], f["damping"]);
    assert_eq!(r["ptos"]["pto"]["mean_power"], f["power"]);
}

#[test]
fn rm3_examples_in_the_frequency_domain() {
    let ex = repo().join("examples/rm3-regular.toml");
    let on = json_of(&[
        "run",
        ex.to_str().unwrap(),
        "--domain",
        "frequency",
        "--json",
    ]);
    let off = json_of(&[
        "run",
        ex.to_str().unwrap(),
        "--domain",
        "frequency",
        "--coupling",
        "off",
        "--json",
    ]);
    for v in [&on, &off] {
        assert_eq!(v["analysis"], "frequency");
        for body in ["float", "spar"] {
            assert!(v["bodies"][body]["heave_amplitude"].as_f64().unwrap() > 0.0);
            assert!(v["bodies"][body]["heave_std"].as_f64().unwrap() > 0.0);
        }
        let p = v["ptos"]["pto"]["mean_power"].as_f64().unwrap();
        // Below the two-body bound? At least below the wave power over 10 diameters.
        assert!(p > 1e5 && p < 4.8e4 * 200.0, "{p}");
        assert!(v["ptos"]["pto"]["relative_amplitude"].as_f64().unwrap() > 0.5);
    }
    assert_eq!(on["coupling"], true);
    assert_eq!(off["coupling"], false);
    let (p_on, p_off) = (
        on["ptos"]["pto"]["mean_power"].as_f64().unwrap(),
        off["ptos"]["pto"]["mean_power"].as_f64().unwrap(),
    );
    assert!(
        (p_on - p_off).abs() > 1e-3 * p_on,
        "coupling changes the answer"
    );
    let irr = repo().join("examples/rm3-irregular.toml");
    let v = json_of(&[
        "run",
        irr.to_str().unwrap(),
        "--domain",
        "frequency",
        "--json",
    ]);
    assert!(v["ptos"]["pto"]["mean_power"].as_f64().unwrap() > 0.0);
    assert!(v["waves"]["spectrum"].as_str().unwrap().len() > 3);
}

// ---------------------------------------------------------------------------------------------
// Bad input.

fn rm3_case(extra_body: &str, pto_between: &str) -> String {
    let prefix = repo().join("data/rm3/rm3");
    format!(
        r#"[hydro.rm3]
wamit = "{}"
density = 1000.0

[[body]]
name = "float"
hydro = "rm3"
{extra_body}

[[body]]
name = "spar"
hydro = "rm3"

[[pto]]
name = "pto"
between = {pto_between}
damping = 1.2e6

[waves]
kind = "regular"
height = 2.5
period = 8.0
"#,
        prefix.display()
    )
}

#[test]
fn unknown_key_is_an_error_with_its_line() {
    let text = rm3_case("colour = \"red\"", r#"["float", "spar"]"#);
    let case = write_case("unknown-key", &text);
    assert_case_error(&case, Some(8), "unknown field `colour`");
}

#[test]
fn pto_between_unknown_bodies() {
    let case = write_case("pto-unknown", &rm3_case("", r#"["float", "buoy"]"#));
    // The [[pto]] table starts at line 14.
    assert_case_error(&case, Some(14), "no body named 'buoy'");
}

#[test]
fn missing_body_and_missing_source_body() {
    // A case without the spar body: the PTO refers to a body that is not defined.
    let text = rm3_case("", r#"["float", "spar"]"#)
        .replace("[[body]]\nname = \"spar\"\nhydro = \"rm3\"\n", "");
    let case = write_case("missing-body", &text);
    assert_case_error(&case, None, "no body named 'spar'");
    // A body that is not in the WAMIT run.
    let text = rm3_case("", r#"["float", "spar"]"#).replace("name = \"spar\"", "name = \"plate\"");
    let case = write_case("missing-source-body", &text);
    assert_case_error(&case, Some(10), "say which with source_body");
}

#[test]
fn singular_mass_matrix() {
    let zero = "mass_matrix = [[0,0,0,0,0,0],[0,0,0,0,0,0],[0,0,0,0,0,0],[0,0,0,0,0,0],[0,0,0,0,0,0],[0,0,0,0,0,0]]";
    let case = write_case("singular", &rm3_case(zero, r#"["float", "spar"]"#));
    assert_case_error(&case, Some(5), "singular");
    // A rotation without a moment of inertia.
    let rot = "modes = [\"heave\", \"pitch\"]\nmass = 725833.0";
    let case = write_case("singular-rot", &rm3_case(rot, r#"["float", "spar"]"#));
    assert_case_error(&case, Some(5), "singular");
}

#[test]
fn wamit_file_with_a_short_line() {
    let dir = scratch("short-wamit");
    for e in ["1", "3", "hst", "mmx", "out", "cfg"] {
        let mut t = std::fs::read_to_string(repo().join(format!("data/rm3/rm3.{e}"))).unwrap();
        if e == "1" {
            let mut lines: Vec<String> = t.lines().map(String::from).collect();
            lines[499] = lines[499]
                .split_whitespace()
                .take(3)
                .collect::<Vec<_>>()
                .join(" ");
            t = lines.join("\n");
        }
        std::fs::write(dir.join(format!("rm3.{e}")), t).unwrap();
    }
    let text = rm3_case("", r#"["float", "spar"]"#)
        .replace(&repo().join("data/rm3/rm3").display().to_string(), "rm3");
    let case = dir.join("case.toml");
    std::fs::write(&case, text).unwrap();
    let out = wec(&["run", case.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("case.toml:1:"), "{err}");
    assert!(
        err.contains("rm3.1:500:") && err.contains("expected 5 columns"),
        "{err}"
    );
}

#[test]
fn wrong_values_name_field_and_range() {
    let text = rm3_case("", r#"["float", "spar"]"#).replace("period = 8.0", "period = -8.0");
    let case = write_case("neg-period", &text);
    assert_case_error(&case, Some(19), "period = -8 is out of range");
    let text = rm3_case("", r#"["float", "spar"]"#).replace("density = 1000.0\n", "");
    let case = write_case("no-density", &text);
    assert_case_error(&case, Some(1), "density is required");
    let text = rm3_case("modes = [\"bob\"]", r#"["float", "spar"]"#);
    let case = write_case("bad-mode", &text);
    assert_case_error(&case, Some(5), "mode 'bob'");
    let out = wec(&["run", "/nonexistent/case.toml"]);
    assert_eq!(out.status.code(), Some(2));
}

// ---------------------------------------------------------------------------------------------
// Time domain against frequency domain (3.74–3.77 vs 3.84–3.85).

fn num(v: &Value, path: &[&str]) -> f64 {
    let mut x = v;
    for k in path {
        x = &x[*k];
    }
    x.as_f64()
        .unwrap_or_else(|| panic!("{path:?} missing in {v}"))
}

/// The shipped regular-wave example: power within 0.5 %, first-harmonic amplitudes within
/// 0.5 %, with and without body-to-body coupling.
#[test]
fn rm3_regular_time_domain_matches_frequency_domain() {
    let ex = repo().join("examples/rm3-regular.toml");
    let ex = ex.to_str().unwrap();
    for c in ["on", "off"] {
        let td = json_of(&["run", ex, "--coupling", c, "--json"]);
        let fd = json_of(&[
            "run",
            ex,
            "--coupling",
            c,
            "--domain",
            "frequency",
            "--json",
        ]);
        assert_eq!(td["analysis"], "time");
        let (pt, pf) = (
            num(&td, &["ptos", "pto", "mean_power"]),
            num(&fd, &["ptos", "pto", "mean_power"]),
        );
        assert!(
            (pt / pf - 1.0).abs() < 5e-3,
            "coupling {c}: TD {pt} FD {pf}"
        );
        for b in ["float", "spar"] {
            let (xt, xf) = (
                num(&td, &["bodies", b, "heave_amplitude"]),
                num(&fd, &["bodies", b, "heave_amplitude"]),
            );
            assert!((xt / xf - 1.0).abs() < 5e-3, "{b}: TD {xt} FD {xf}");
        }
        let (rt, rf) = (
            num(&td, &["ptos", "pto", "relative_amplitude"]),
            num(&fd, &["ptos", "pto", "relative_amplitude"]),
        );
        assert!((rt / rf - 1.0).abs() < 5e-3, "relative: TD {rt} FD {rf}");
        println!("coupling {c}: TD {pt:.1} W, FD {pf:.1} W");
    }
}

/// A 2-hour irregular run (the shipped irregular example lengthened): power within 1 %,
/// convolution and state space, with and without coupling.
#[test]
fn rm3_two_hour_irregular_time_domain_matches_frequency_domain() {
    let text = std::fs::read_to_string(repo().join("examples/rm3-irregular.toml"))
        .unwrap()
        .replace(
            "\"../data/rm3/rm3\"",
            &format!("\"{}\"", repo().join("data/rm3/rm3").display()),
        )
        .replace("duration = 400.0", "duration = 7200.0");
    for radiation in ["convolution", "state-space"] {
        let t = text.replace(
            "radiation = \"convolution\"",
            &format!("radiation = \"{radiation}\""),
        );
        let case = write_case(&format!("irr2h-{radiation}"), &t);
        let case = case.to_str().unwrap();
        for c in ["on", "off"] {
            let td = json_of(&["run", case, "--coupling", c, "--json"]);
            let fd = json_of(&[
                "run",
                case,
                "--coupling",
                c,
                "--domain",
                "frequency",
                "--json",
            ]);
            let (pt, pf) = (
                num(&td, &["ptos", "pto", "mean_power"]),
                num(&fd, &["ptos", "pto", "mean_power"]),
            );
            assert!(
                (pt / pf - 1.0).abs() < 1e-2,
                "{radiation}, coupling {c}: TD {pt} FD {pf}"
            );
            let (st, sf) = (
                num(&td, &["bodies", "float", "heave_std"]),
                num(&fd, &["bodies", "float", "heave_std"]),
            );
            assert!((st / sf - 1.0).abs() < 2e-2, "std: TD {st} FD {sf}");
            println!("{radiation}, coupling {c}: TD {pt:.1} W, FD {pf:.1} W");
        }
    }
}

/// The Exercise 3.3 example at its optimal draught: the optimal damping gives the
/// axisymmetric heave bound ρg³A²/(4ω³) (3.41) to within the BEM's Haskind consistency.
#[test]
fn ex33_example_reaches_the_power_bound() {
    let ex = repo().join("examples/ex33.toml");
    let v = json_of(&["run", ex.to_str().unwrap(), "--json"]);
    let w = std::f64::consts::TAU / 8.0;
    let p_max = 1000.0 * 9.81f64.powi(3) / (4.0 * w.powi(3));
    let p = num(&v, &["ptos", "pto", "mean_power"]);
    assert!((p / p_max - 1.0).abs() < 5e-3, "P/Pmax = {}", p / p_max);
}

/// A one-body time-domain case equals `wec time` exactly (regular and irregular).
#[test]
fn one_body_time_domain_case_equals_wec_time_exactly() {
    let reg = write_case(
        "onebody-td-reg",
        &format!(
            "{HEMI}\n[waves]\nkind = \"regular\"\nperiod = 9.0\namplitude = 1.0\n\n[analysis]\n\
             domain = \"time\"\ndt = 0.1\nduration = 400.0\nramp = 50.0\n"
        ),
    );
    let r = json_of(&["run", reg.to_str().unwrap(), "--json"]);
    let t = json_of(&[
        "time",
        "--radius",
        "5",
        "--period",
        "9",
        "--amplitude",
        "1",
        "--damping",
        "40000",
        "--duration",
        "400",
        "--ramp",
        "50",
        "--json",
    ]);
    assert_eq!(r["ptos"]["pto"]["mean_power"], t["mean_power"]);
    assert_eq!(r["time_domain"]["averaging_start"], t["averaging_start"]);
    let irr = write_case(
        "onebody-td-irr",
        &format!(
            "{HEMI}\n[waves]\nkind = \"irregular\"\nspectrum = \"pm\"\nhs = 2.0\nte = 9.0\n\n\
             [analysis]\ndomain = \"time\"\nradiation = \"state-space\"\nduration = 900.0\n\
             ramp = 50.0\n"
        ),
    );
    let r = json_of(&["run", irr.to_str().unwrap(), "--json"]);
    let t = json_of(&[
        "time",
        "--radius",
        "5",
        "--spectrum",
        "pm",
        "--hs",
        "2",
        "--te",
        "9",
        "--damping",
        "40000",
        "--radiation",
        "state-space",
        "--duration",
        "900",
        "--ramp",
        "50",
        "--json",
    ]);
    assert_eq!(r["ptos"]["pto"]["mean_power"], t["mean_power"]);
}

/// Moorings: a spring to the ground acts as the PTO stiffness of `wec freq` (same DOF), and
/// a mooring damper dissipates without counting as PTO power, in both domains.
#[test]
fn moorings_in_both_domains() {
    let spring = write_case(
        "mooring-spring",
        &format!(
            "{HEMI}\n[[mooring]]\nbody = \"buoy\"\nstiffness = 2.0e5\n\n[waves]\nkind = \
             \"regular\"\nperiod = 9.0\namplitude = 1.0\n"
        ),
    );
    let r = json_of(&["run", spring.to_str().unwrap(), "--json"]);
    let f = json_of(&[
        "freq",
        "--radius",
        "5",
        "--period",
        "9",
        "--amplitude",
        "1",
        "--damping",
        "40000",
        "--stiffness",
        "200000",
        "--json",
    ]);
    assert_eq!(r["ptos"]["pto"]["mean_power"], f["power"]);
    let damped = format!(
        "{HEMI}\n[[mooring]]\nbody = \"buoy\"\ndamping = 3.0e4\n\n[waves]\nkind = \
         \"regular\"\nperiod = 9.0\namplitude = 1.0\n\n[analysis]\ndomain = \"time\"\n\
         duration = 600.0\nramp = 50.0\n"
    );
    let case = write_case("mooring-damper", &damped);
    let td = json_of(&["run", case.to_str().unwrap(), "--json"]);
    let fd = json_of(&[
        "run",
        case.to_str().unwrap(),
        "--domain",
        "frequency",
        "--json",
    ]);
    let (pt, pf) = (
        num(&td, &["ptos", "pto", "mean_power"]),
        num(&fd, &["ptos", "pto", "mean_power"]),
    );
    assert!((pt / pf - 1.0).abs() < 5e-3, "TD {pt} FD {pf}");
    // The damper takes its share: ½ω²(C + C_m)|X|² is the total, C/(C + C_m) of it the PTO's.
    let x = num(&fd, &["bodies", "buoy", "heave_amplitude"]);
    let w = std::f64::consts::TAU / 9.0;
    let p_pto = 0.5 * w * w * 4.0e4 * x * x;
    assert!((pf / p_pto - 1.0).abs() < 1e-12, "{pf} vs {p_pto}");
}

/// Two PTOs on one body: each PTO's time-domain power (from the recorded series) matches its
/// frequency-domain power.
#[test]
fn per_pto_power_with_two_ptos() {
    let text = format!(
        "{HEMI}\n[[pto]]\nname = \"second\"\nbody = \"buoy\"\ndamping = 1.0e5\nstiffness = \
         -2.0e4\n\n[waves]\nkind = \"regular\"\nperiod = 8.0\namplitude = 1.0\n\n[analysis]\n\
         domain = \"time\"\nduration = 600.0\nramp = 50.0\n"
    );
    let case = write_case("two-ptos", &text);
    let td = json_of(&["run", case.to_str().unwrap(), "--json"]);
    let fd = json_of(&[
        "run",
        case.to_str().unwrap(),
        "--domain",
        "frequency",
        "--json",
    ]);
    for p in ["pto", "second"] {
        let (pt, pf) = (
            num(&td, &["ptos", p, "mean_power"]),
            num(&fd, &["ptos", p, "mean_power"]),
        );
        assert!((pt / pf - 1.0).abs() < 5e-3, "{p}: TD {pt} FD {pf}");
    }
    let ratio =
        num(&fd, &["ptos", "second", "mean_power"]) / num(&fd, &["ptos", "pto", "mean_power"]);
    assert!(
        (ratio - 2.5).abs() < 1e-9,
        "powers in the ratio of the dampings: {ratio}"
    );
}

/// `examples/hemisphere-bem.toml` (the hemisphere meshed and solved by the case) runs through
/// the CLI and is within the BEM's discretisation error of `wec freq` on Hulme's hemisphere
/// (the same optimised damper; 64 × 16 panels: 0.13 % measured, 1.5 % bound as in
/// wec-case's bem_case tests); its `hydro.bem` provenance names the mesh and the cache. Run on
/// a copy in a scratch directory so the cache is not written into the source tree.
#[test]
fn hemisphere_bem_example_runs_and_matches_the_analytic_hemisphere() {
    let text = std::fs::read_to_string(repo().join("examples/hemisphere-bem.toml")).unwrap();
    let case = write_case("hemi-bem", &text);
    let r = json_of(&["run", case.to_str().unwrap(), "--json"]);
    let f = json_of(&[
        "freq",
        "--radius",
        "5",
        "--period",
        "9",
        "--amplitude",
        "1",
        "--optimize",
        "damping",
        "--json",
    ]);
    let pb = r["ptos"]["pto"]["mean_power"].as_f64().unwrap();
    let pa = f["power"].as_f64().unwrap();
    assert!((pb / pa - 1.0).abs() < 0.015, "{pb} vs {pa}");
    let prov = r["hydro"]["bem"].as_str().unwrap();
    assert!(
        prov.contains("hemisphere a = 5 m") && prov.contains("cached in"),
        "{prov}"
    );
    // The rerun reads the cache and prints the same numbers.
    let again = json_of(&["run", case.to_str().unwrap(), "--json"]);
    assert_eq!(again["ptos"], r["ptos"]);
    assert!(again["hydro"]["bem"]
        .as_str()
        .unwrap()
        .contains("read from the cache"));
}
