//! Bad case files: each error names the file, the line of the item at fault and the key.

use std::path::Path;

use wec_case::file::parse;

const HEAD: &str = r#"[hydro.h]
hemisphere = { radius = 5.0 }

[[body]]
name = "buoy"
hydro = "h"
"#;

const REGULAR: &str = r#"
[waves]
kind = "regular"
period = 9.0
amplitude = 1.0
"#;

const TIME: &str = r#"
[analysis]
domain = "time"
duration = 600.0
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
fn pto_on_an_inactive_dof() {
    let t = format!("{HEAD}\n[[pto]]\nname = \"p\"\nbody = \"buoy\"\nmode = \"pitch\"\ndamping = 1.0\n{REGULAR}");
    assert_err(&t, 8, "pitch");
}

#[test]
fn gas_volume_that_cannot_hold_the_charge() {
    let t = format!(
        "{HEAD}\n[[pto]]\nname = \"h\"\nkind = \"hydraulic\"\nbody = \"buoy\"\nram_area = 0.01767\n\
         gas_mass_hp = 150.0\ngas_mass_lp = 30.0\ngas_volume = 0.05\ncontrol_g = 0.6e-6\n{REGULAR}{TIME}"
    );
    assert_err(&t, 8, "gas_volume = 0.05 m³ is too small");
}

#[test]
fn nonlinear_pto_needs_the_time_domain() {
    let t = format!(
        "{HEAD}\n[[pto]]\nname = \"c\"\nkind = \"coulomb\"\nbody = \"buoy\"\nforce = 1e5\n{REGULAR}"
    );
    assert_err(&t, 8, "needs [analysis] domain = \"time\"");
}

#[test]
fn keys_of_another_kind_and_bad_values() {
    let t = format!(
        "{HEAD}\n[[pto]]\nname = \"p\"\nbody = \"buoy\"\ndamping = 1.0\nforce = 3.0\n{REGULAR}"
    );
    assert_err(&t, 8, "force does not apply to kind = \"linear\"");
    let t = format!(
        "{HEAD}\n[[pto]]\nname = \"c\"\nkind = \"latching\"\nbody = \"buoy\"\nforce = 1e5\nlatching_r = 0.5\n{REGULAR}{TIME}"
    );
    assert_err(&t, 8, "latching_r = 0.5");
    let t = format!("{HEAD}\n[[pto]]\nname = \"p\"\nkind = \"magic\"\nbody = \"buoy\"\n{REGULAR}");
    assert_err(&t, 8, "kind = 'magic'");
    let t = format!(
        "{HEAD}\n[[pto]]\nname = \"h\"\nkind = \"hydraulic\"\nbody = \"buoy\"\nram_area = -1.0\n\
         gas_mass_hp = 150.0\ngas_mass_lp = 30.0\ngas_volume = 5.0\ncontrol_g = 0.6e-6\n{REGULAR}{TIME}"
    );
    assert_err(&t, 8, "ram_area = -1");
}

#[test]
fn two_nonlinear_ptos_are_refused() {
    let t = format!(
        "{HEAD}\n[[pto]]\nname = \"a\"\nkind = \"coulomb\"\nbody = \"buoy\"\nforce = 1e5\n\
         \n[[pto]]\nname = \"b\"\nkind = \"coulomb\"\nbody = \"buoy\"\nforce = 1e5\n{REGULAR}{TIME}"
    );
    assert_err(&t, 8, "one nonlinear");
}

#[test]
fn a_valid_case_resolves() {
    let t = format!("{HEAD}\n[[pto]]\nname = \"p\"\nbody = \"buoy\"\ndamping = 4e4\n{REGULAR}");
    let mut case = parse(Path::new("case.toml"), &t).unwrap();
    let r = wec_case::run(&mut case, None).unwrap();
    assert!(r.stats.power[0] > 0.0);
    assert_eq!(r.stats.extra[0].kind, "linear");
}
