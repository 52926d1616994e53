//! `[control] kind = "optimal"` in case files (issue 16): bad tables name the file, line and
//! key; an optimal-control case runs through `wec_case::run::run` like any other, cell after
//! cell (as a sweep over sea states does); the two-body RM3-like relative PTO and drag.

use std::path::Path;

use wec_case::file::parse;
use wec_waves::SeaState;

const HEAD: &str = r#"[hydro.h]
hemisphere = { radius = 5.0 }

[[body]]
name = "buoy"
hydro = "h"

[[pto]]
name = "p"
body = "buoy"
"#;

const REGULAR: &str = r#"
[waves]
kind = "regular"
period = 9.0
amplitude = 1.0
"#;

fn error_of(text: &str) -> String {
    match parse(Path::new("case.toml"), text) {
        Ok(_) => panic!("should fail:\n{text}"),
        Err(e) => e.to_string(),
    }
}

fn assert_err(text: &str, line: usize, needle: &str) {
    let e = error_of(text);
    assert!(
        e.contains(&format!("case.toml:{line}:")),
        "line {line}: {e}"
    );
    assert!(e.contains(needle), "'{needle}': {e}");
}

#[test]
fn bad_control_tables_name_the_line_and_key() {
    let c = |body: &str| format!("{HEAD}\n[control]\n{body}\n{REGULAR}");
    assert_err(
        &c("kind = \"mpc\""),
        12,
        "kind = 'mpc' is not one of optimal",
    );
    assert_err(
        &c("kind = \"optimal\"\nmax_stroke = -1.0"),
        12,
        "max_stroke = -1",
    );
    assert_err(
        &c("kind = \"optimal\"\nmax_force = nan"),
        12,
        "max_force = NaN",
    );
    assert_err(&c("kind = \"optimal\"\nharmonics = 0"), 12, "harmonics = 0");
    assert_err(
        &c("kind = \"optimal\"\ncollocation = 1000000000"),
        12,
        "collocation = 1000000000",
    );
    assert_err(
        &c("kind = \"optimal\"\nbogus = 1"),
        14,
        "unknown field `bogus`",
    );
    assert_err(
        &c("kind = \"optimal\"\nobjective = \"electrical\""),
        12,
        "needs a drive_train",
    );
    assert_err(
        &c("kind = \"optimal\"\ndrive_train = { gear_ratio = 0.0 }"),
        12,
        "gear_ratio = 0",
    );
    // A PTO law of its own conflicts with the control; the error points at the PTO.
    let with_pto = |extra: &str| {
        format!(
            "{}{extra}\n[control]\nkind = \"optimal\"\n{REGULAR}",
            HEAD.trim_end()
        )
    };
    assert_err(
        &with_pto("\ndamping = 1e5"),
        8,
        "damping and stiffness do not apply",
    );
    assert_err(
        &with_pto("\noptimize = \"damping\""),
        8,
        "optimize does not apply",
    );
    assert_err(
        &with_pto("\nkind = \"coulomb\"\nforce = 1e5"),
        8,
        "cannot be combined with [control]",
    );
}

#[test]
fn infeasible_limits_are_an_error_naming_them() {
    let t = format!(
        "{HEAD}\n[control]\nkind = \"optimal\"\nmax_force = 1e4\nmax_stroke = 0.1\n{REGULAR}"
    );
    let mut case = parse(Path::new("case.toml"), &t).unwrap();
    let e = wec_case::run(&mut case, None).unwrap_err().to_string();
    assert!(e.contains("infeasible"), "{e}");
    assert!(e.contains("max_force = 10000 and max_stroke = 0.1"), "{e}");
}

/// A sweep over sea states calls `run` per cell on a modified copy of the case: the optimal
/// control follows each wave, and unconstrained equals the reactive P_max of each.
#[test]
fn optimal_case_runs_cell_by_cell_through_run() {
    let t = format!("{HEAD}\n[control]\nkind = \"optimal\"\nmax_stroke = 1.5\n{REGULAR}");
    let base = parse(Path::new("case.toml"), &t).unwrap();
    let mut last = None;
    for period in [6.0, 9.0, 12.0] {
        let mut cell = base.clone();
        cell.sea = SeaState::regular(period, 1.0, 0.0).unwrap();
        let r = wec_case::run(&mut cell, None).unwrap();
        let o = r.control.as_ref().unwrap();
        assert!((o.period() - period).abs() < 1e-9);
        assert!(r.stats.stroke_amplitude[0] <= 1.5 * (1.0 + 1e-6));
        assert!(r.stats.power[0] > 0.0);
        assert!(r.stats.power[0] <= o.unconstrained_w.unwrap() * (1.0 + 1e-9));
        assert_eq!(r.stats.power[0], o.solution.power_mechanical);
        last = Some(r.stats.power[0]);
    }
    assert!(last.is_some());
}

/// Two bodies with a relative PTO and a mooring spring (the structure of RM3): the control
/// of the relative force, unconstrained, equals the frequency-domain reactive optimum of the
/// same case (`optimize = "damping,stiffness"`, Thévenin (3.34)–(3.35) on the stroke).
#[test]
fn relative_pto_unconstrained_equals_the_reactive_optimum() {
    let bodies = r#"[hydro.a]
hemisphere = { radius = 5.0 }

[hydro.b]
hemisphere = { radius = 3.0 }

[[body]]
name = "float"
hydro = "a"

[[body]]
name = "plate"
hydro = "b"

[[mooring]]
body = "plate"
stiffness = 2e5
damping = 1e4
"#;
    let ctl = format!(
        "{bodies}\n[[pto]]\nname = \"p\"\nbetween = [\"float\", \"plate\"]\n\n[control]\nkind = \"optimal\"\n{REGULAR}"
    );
    let react = format!(
        "{bodies}\n[[pto]]\nname = \"p\"\nbetween = [\"float\", \"plate\"]\noptimize = \"damping,stiffness\"\n{REGULAR}"
    );
    let mut a = parse(Path::new("a.toml"), &ctl).unwrap();
    let mut b = parse(Path::new("b.toml"), &react).unwrap();
    let ra = wec_case::run(&mut a, None).unwrap();
    let rb = wec_case::run(&mut b, None).unwrap();
    let (pa, pb) = (ra.stats.power[0], rb.stats.power[0]);
    assert!((pa / pb - 1.0).abs() < 1e-6, "optimal {pa}, reactive {pb}");
}

/// Drag on the body velocity: the control is optimal for the linearised drag; its replay
/// with the true quadratic drag in the time domain is reported (within a few per cent of the
/// linearised power for this mild drag).
#[test]
fn drag_is_linearised_and_replayed() {
    let t = format!(
        "{HEAD}\n[[drag]]\nbody = \"buoy\"\ndrag_coefficient = 1.0\narea = 78.5\nwave_velocity = false\n\n[control]\nkind = \"optimal\"\nmax_stroke = 1.0\n{REGULAR}\n[analysis]\ndomain = \"time\"\ndt = 0.02\nduration = 300.0\nramp = 20.0\naverage_from = 200.0\n"
    );
    let mut case = parse(Path::new("case.toml"), &t).unwrap();
    let r = wec_case::run(&mut case, None).unwrap();
    let o = r.control.as_ref().unwrap();
    let b = o.drag_equivalent_damping.as_ref().unwrap();
    assert!(b[0] > 0.0);
    let rp = o.replay.as_ref().unwrap();
    eprintln!(
        "drag: B_eq = {:.4e} kg/s, FD {:.6e} W, TD {:.6e} W (ratio {:.4}), drag power FD {:.4e} TD {:?}",
        b[0],
        rp.frequency_domain_w,
        rp.mean_power_w,
        rp.ratio,
        o.drag_power.unwrap(),
        r.stats.drag_power
    );
    assert!((rp.ratio - 1.0).abs() < 0.05, "{}", rp.ratio);
    // The drag term with the wave velocity is refused with the key to change.
    let t2 = t.replace("wave_velocity = false\n", "");
    let mut case = parse(Path::new("case.toml"), &t2).unwrap();
    let e = wec_case::run(&mut case, None).unwrap_err().to_string();
    assert!(e.contains("wave_velocity = false"), "{e}");
}
