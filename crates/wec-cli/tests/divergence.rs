//! Diverging time-domain runs end with a clear error and exit code 2, not a "successful"
//! result of 10¹⁵⁰ m (issue 11, reproducer 2).

mod common;

use std::path::{Path, PathBuf};

use common::wec;

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn write_case(name: &str, text: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("wec-div-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    let p = d.join("case.toml");
    std::fs::write(&p, text).unwrap();
    p
}

/// Exit 2, nothing on stdout, no panic, and every needle in the message.
fn assert_diverges(args: &[&str], needles: &[&str]) -> String {
    let out = wec(args);
    let err = String::from_utf8_lossy(&out.stderr).to_string();
    assert_eq!(
        out.status.code(),
        Some(2),
        "wec {args:?} should exit 2: {err}"
    );
    assert!(out.stdout.is_empty(), "no result on stdout for {args:?}");
    assert!(!err.contains("panicked"), "panic in {args:?}: {err}");
    for n in needles {
        assert!(
            err.contains(n),
            "stderr of {args:?} should mention '{n}': {err}"
        );
    }
    err
}

#[test]
fn negative_total_stiffness_of_a_linear_pto_is_an_error() {
    // K_h = ρgπa² = 7.90e5 N/m with a PTO spring of −1e6 N/m.
    assert_diverges(
        &[
            "time",
            "--radius",
            "5",
            "--period",
            "9",
            "--amplitude",
            "1",
            "--damping",
            "1e5",
            "--stiffness",
            "-1e6",
            "--duration",
            "600",
            "--json",
        ],
        &["stiffness", "negative", "-2.1026e5"],
    );
}

#[test]
fn rm3_with_the_frequency_domain_reactive_optimum_in_the_time_domain_is_an_error() {
    let text = std::fs::read_to_string(repo().join("examples/rm3-regular.toml")).unwrap();
    let wamit = repo().join("data/rm3/rm3");
    let text = text
        .replace(
            "damping = 1.2e6               # N s/m",
            "optimize = \"damping,stiffness\"",
        )
        .replace(
            "\"../data/rm3/rm3\"",
            &format!("{:?}", wamit.to_str().unwrap()),
        );
    assert!(
        text.contains("optimize = \"damping,stiffness\"") && text.contains("domain = \"time\"")
    );
    let case = write_case("rm3-reactive", &text);
    assert_diverges(
        &["run", case.to_str().unwrap(), "--json"],
        &["stiffness", "negative"],
    );
}

#[test]
fn negative_hydrostatic_stiffness_is_an_error() {
    let case = write_case(
        "neg-hst",
        r#"
[hydro.h]
hemisphere = { radius = 5.0 }

[[body]]
name = "buoy"
hydro = "h"
hydrostatic_stiffness = [[0, 0, 0, 0, 0, 0], [0, 0, 0, 0, 0, 0], [0, 0, -2.0e5, 0, 0, 0],
                         [0, 0, 0, 0, 0, 0], [0, 0, 0, 0, 0, 0], [0, 0, 0, 0, 0, 0]]

[[pto]]
name = "pto"
body = "buoy"
damping = 40000.0

[waves]
kind = "regular"
height = 2.0
period = 9.0

[analysis]
domain = "time"
duration = 600.0
"#,
    );
    assert_diverges(
        &["run", case.to_str().unwrap(), "--json"],
        &["stiffness", "negative"],
    );
}
