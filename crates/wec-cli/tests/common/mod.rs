//! Helpers shared by the end-to-end tests: run the built `wec` binary and check its output.

// Each test file uses its own subset of these helpers.
#![allow(dead_code)]

use std::process::{Command, Output};

use serde_json::Value;

/// Run `wec` with `args`.
pub fn wec(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_wec"))
        .args(args)
        .output()
        .expect("run wec")
}

/// Run `wec`, require success and exactly one JSON object on stdout, and return it.
pub fn json_of(args: &[&str]) -> Value {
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

/// Require exit code 2, a message on stderr that contains `needle`, and no panic.
pub fn assert_error(args: &[&str], needle: &str) {
    let out = wec(args);
    assert_eq!(out.status.code(), Some(2), "wec {args:?} should exit 2");
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains(needle),
        "stderr of {args:?} should mention '{needle}': {err}"
    );
    assert!(!err.contains("panicked"), "panic in {args:?}: {err}");
}
