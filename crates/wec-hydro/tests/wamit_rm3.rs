//! The WAMIT reader on the real RM3 two-body data (WEC-Sim's WAMIT v7.2 run; see
//! `data/rm3/README.md` at the repository root): header facts, the undoing of the nondimensionalisation,
//! reciprocity (3.73), Haskind per body (3.80–3.81), and clear errors on malformed files.

use std::f64::consts::PI;
use std::path::{Path, PathBuf};

use wec_hydro::wamit::{
    read_excitation, read_out, read_period_kind, read_radiation, read_wamit, read_wamit_with,
    ExcitationKind, PeriodKind, Scales, WamitOptions,
};
use wec_hydro::{Dof, HydroData, HydroError, Hydrodynamics, Mode};

const RHO: f64 = 1000.0;
const G: f64 = 9.81;
/// Float heave (mode 3) and spar heave (mode 9), 0-based.
const F3: usize = 2;
const S9: usize = 8;

fn data_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../data/rm3")
}

fn rm3() -> HydroData {
    read_wamit(&data_dir().join("rm3")).expect("RM3 reads")
}

/// The band of wave periods 3–25 s (ω ≈ 0.25–2.1 rad/s) that carries the energy of the seas
/// the RM3 is designed for.
fn in_band(w: f64) -> bool {
    (2.0 * PI / 25.0..=2.0 * PI / 3.0).contains(&w)
}

#[test]
fn rm3_header_bodies_volumes_centres() {
    let out = read_out(&data_dir().join("rm3.out")).unwrap();
    assert_eq!(out.bodies.len(), 2);
    assert_eq!(out.gravity, 9.81);
    assert_eq!(out.length_scale, 1.0);
    assert_eq!(out.depth, wec_hydro::Depth::Infinite);
    let (f, s) = (&out.bodies[0], &out.bodies[1]);
    assert_eq!((f.name.as_str(), s.name.as_str()), ("float", "spar"));
    // README: 725.833 and 886.687 m^3 (printed to 6 digits).
    assert!((f.volume() - 725.833).abs() < 2e-3, "{}", f.volume());
    assert!((s.volume() - 886.687).abs() < 3e-3, "{}", s.volume());
    // Centres of gravity z = -0.72 and -21.29 m (the body origins, global frame).
    assert_eq!(f.origin, [0.0, 0.0, -0.72]);
    assert!((f.centre_of_gravity.unwrap()[2] + 0.72).abs() < 1e-12);
    assert!((s.centre_of_gravity.unwrap()[2] + 21.29).abs() < 1e-12);
    // Centres of buoyancy: body-local −0.572734 and 5.686012 m shifted by the origins.
    assert!((f.centre_of_buoyancy.unwrap()[2] + 1.292734).abs() < 1e-9);
    assert!((s.centre_of_buoyancy.unwrap()[2] + 15.603988).abs() < 1e-9);
    let d = rm3();
    assert_eq!(d.bodies[1].reference_point, [0.0, 0.0, -21.29]);
    assert_eq!(d.dof_labels()[S9], "spar_heave");
}

#[test]
fn rm3_frequencies_and_special_rows() {
    let d = rm3();
    assert_eq!(d.n(), 12);
    assert_eq!(d.omega.len(), 260);
    // ω = 0.02 … 5.20 in steps of 0.02, recovered from periods printed to 7 digits (and
    // computed by WAMIT in single precision: ~1e-6 relative).
    for (i, &w) in d.omega.iter().enumerate() {
        let expect = 0.02 * (i + 1) as f64;
        assert!((w - expect).abs() < 3e-6 * expect, "omega[{i}] = {w}");
    }
    assert_eq!(d.headings, vec![0.0]);
    let a0 = d.added_mass_zero.as_ref().expect("A(0) from PER = -1");
    let ainf = d.added_mass_infinite.as_ref().expect("A(inf) from PER = 0");
    // The file's values (Abar x rho, L = 1).
    assert!((a0[(F3, F3)] - 1.984842e3 * RHO).abs() < 1e-6 * a0[(F3, F3)]);
    assert!((ainf[(F3, F3)] - 1.232838e3 * RHO).abs() < 1e-6 * ainf[(F3, F3)]);
    // The lowest tabulated frequency lies close to A(0), the highest approaches A(inf).
    let a_lo = d.added_mass[0][(F3, F3)];
    assert!((a_lo - a0[(F3, F3)]).abs() < 0.01 * a0[(F3, F3)], "{a_lo}");
    let a_hi = d.added_mass[259][(S9, S9)];
    assert!(
        (a_hi - ainf[(S9, S9)]).abs() < 0.02 * ainf[(S9, S9)],
        "{a_hi}"
    );
}

#[test]
fn rm3_dimensional_values_follow_wamit_scaling() {
    let d = rm3();
    // First rows of rm3.1 at PER = 314.1593 s (ω = 0.02): 3 3 1.988329E+03 1.660938E+00.
    let w = d.omega[0];
    assert!((d.added_mass[0][(F3, F3)] - 1.988329e3 * RHO).abs() < 1e-3);
    assert!((d.radiation_damping[0][(F3, F3)] - 1.660938 * RHO * w).abs() < 1e-9);
    // rm3.3 first block: mode 3, Re 2.854265E+02, Im 7.423486E-05, times rho g (m = 2).
    let x = d.excitation[0][0][F3];
    assert!((x.re - 2.854265e2 * RHO * G).abs() < 1e-6 * x.re);
    assert!((x.im - 7.423486e-5 * RHO * G).abs() < 1e-3);
    // Long waves: heave excitation → ρ g S (the hydrostatic force) and C33 = ρ g S, S the
    // water-plane area π(10² − 3²) of the float annulus and π 3² of the spar column.
    let c = &d.hydrostatic_stiffness;
    let s_float = PI * (10.0f64.powi(2) - 3.0f64.powi(2));
    let s_spar = PI * 3.0f64.powi(2);
    assert!((c[(F3, F3)] / (RHO * G * s_float) - 1.0).abs() < 5e-3);
    assert!((c[(S9, S9)] / (RHO * G * s_spar) - 1.0).abs() < 5e-3);
    assert!((x.re / c[(F3, F3)] - 1.0).abs() < 1e-3);
    // Mass from the .mmx: rho V on the translations.
    assert!((d.mass[(F3, F3)] - RHO * 725.8333).abs() < 1.0);
    assert!((d.mass[(S9, S9)] - RHO * 886.6873).abs() < 1.0);
}

/// Reciprocity (3.73) on the heave pair and over all pairs, in the RM3 band: the
/// asymmetry of a panel solution measures its discretisation error.
#[test]
fn rm3_reciprocity() {
    let d = rm3();
    let mut worst_a = 0.0f64;
    let mut worst_b = 0.0f64;
    for (k, &w) in d.omega.iter().enumerate() {
        if !in_band(w) {
            continue;
        }
        let (a, b) = (&d.added_mass[k], &d.radiation_damping[k]);
        worst_a =
            worst_a.max((a[(F3, S9)] - a[(S9, F3)]).abs() / (a[(F3, F3)] * a[(S9, S9)]).sqrt());
        worst_b =
            worst_b.max((b[(F3, S9)] - b[(S9, F3)]).abs() / (b[(F3, F3)] * b[(S9, S9)]).sqrt());
    }
    println!("heave-pair asymmetry in band: A {worst_a:.2e}, B {worst_b:.2e}");
    // Measured 5.9e-4 and 5.2e-3: below the 1 % to which Haskind holds (the same mesh error).
    assert!(worst_a < 1e-2 && worst_b < 1e-2, "A {worst_a}, B {worst_b}");
    // Zero and infinite frequency rows, heave pair.
    for m in [
        d.added_mass_zero.as_ref().unwrap(),
        d.added_mass_infinite.as_ref().unwrap(),
    ] {
        let r = (m[(F3, S9)] - m[(S9, F3)]).abs() / (m[(F3, F3)] * m[(S9, S9)]).sqrt();
        assert!(r < 1e-2, "{r}");
    }
}

/// Haskind (3.81), deep water, axisymmetric bodies, heading 0: `B_ii = ω³|Γ_i|²/(2ρg³)` for
/// the float's and the spar's heave (each in the presence of the other).
#[test]
fn rm3_haskind_float_and_spar_within_one_percent() {
    let d = rm3();
    for (dof, name) in [(F3, "float"), (S9, "spar")] {
        let mut worst = (0.0f64, 0.0);
        for (k, &w) in d.omega.iter().enumerate() {
            if !in_band(w) {
                continue;
            }
            let b = d.radiation_damping[k][(dof, dof)];
            let x = d.excitation[0][k][dof].norm();
            let bh = w.powi(3) * x * x / (2.0 * RHO * G.powi(3));
            let r = (bh / b - 1.0).abs();
            if r > worst.0 {
                worst = (r, w);
            }
        }
        println!(
            "Haskind {name}: worst {:.3e} at omega {:.2}",
            worst.0, worst.1
        );
        assert!(worst.0 < 0.01, "{name}: {:?}", worst);
    }
}

#[test]
fn rm3_froude_krylov_plus_scattering_is_total() {
    let prefix = data_dir().join("rm3");
    let opts = |k| WamitOptions {
        excitation: k,
        ..WamitOptions::default()
    };
    let t = read_wamit_with(&prefix, &opts(ExcitationKind::Total)).unwrap();
    let fk = read_wamit_with(&prefix, &opts(ExcitationKind::FroudeKrylov)).unwrap();
    let sc = read_wamit_with(&prefix, &opts(ExcitationKind::Scattering)).unwrap();
    let mut worst = 0.0f64;
    for k in 0..t.omega.len() {
        // The parts can exceed the total (they cancel), so scale by the largest of the three.
        let scale = [&t, &fk, &sc]
            .iter()
            .flat_map(|d| d.excitation[0][k].iter().map(|x| x.norm()))
            .fold(0.0, f64::max);
        for i in 0..12 {
            let e = t.excitation[0][k][i] - fk.excitation[0][k][i] - sc.excitation[0][k][i];
            worst = worst.max(e.norm() / scale);
        }
    }
    // Seven printed digits (half an ulp 5e-7 relative) on each of three numbers.
    assert!(worst < 2e-6, "{worst}");
}

#[test]
fn rm3_heave_only_selection() {
    let d = rm3().select_dofs(|dof| dof.mode == Mode::Heave);
    assert_eq!(
        d.dofs,
        vec![Dof::new(0, Mode::Heave), Dof::new(1, Mode::Heave)]
    );
    let a = d.added_mass(1.0);
    let full = rm3().added_mass(1.0);
    assert_eq!(a[(0, 1)], full[(F3, S9)]);
    assert_eq!(d.dof_labels(), vec!["float_heave", "spar_heave"]);
}

#[test]
fn period_convention_from_cfg() {
    assert_eq!(
        read_period_kind(&data_dir().join("rm3.cfg")).unwrap(),
        PeriodKind::Period
    );
    let dir = scratch("cfg");
    let p = dir.join("x.cfg");
    std::fs::write(&p, "IPERIN=2\nIPEROUT=2   (frequencies)\n").unwrap();
    assert_eq!(read_period_kind(&p).unwrap(), PeriodKind::RadianFrequency);
    std::fs::write(&p, "IPEROUT=7\n").unwrap();
    let e = read_period_kind(&p).unwrap_err();
    assert!(matches!(e, HydroError::Parse { line: 1, .. }), "{e}");
    // A .1 in radian frequencies: ω = 0 is zero frequency, ω = −1 infinite frequency.
    let one = dir.join("w.1");
    std::fs::write(&one, " 0.0  3 3 2.0\n -1.0  3 3 1.0\n 0.5  3 3 1.5 0.25\n").unwrap();
    let s = Scales {
        period_kind: PeriodKind::RadianFrequency,
        ..Scales::default()
    };
    let r = read_radiation(&one, &s, None).unwrap();
    assert_eq!(r.n_modes, 6);
    assert_eq!(r.omega, vec![0.5]);
    assert_eq!(r.added_mass_zero.unwrap()[(2, 2)], 2.0 * RHO);
    assert_eq!(r.added_mass_infinite.unwrap()[(2, 2)], 1.0 * RHO);
    assert_eq!(r.damping[0][(2, 2)], 0.25 * RHO * 0.5);
}

// ---------------------------------------------------------------------------------------------
// Malformed files.

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("wec-wamit-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Copy the RM3 files into a scratch dir, applying `edit` to the file with extension `ext`.
fn broken_copy(name: &str, ext: &str, edit: impl Fn(&str) -> String) -> PathBuf {
    let dir = scratch(name);
    for e in ["1", "3", "hst", "mmx", "cfg", "out"] {
        let src = std::fs::read_to_string(data_dir().join(format!("rm3.{e}"))).unwrap();
        let text = if e == ext { edit(&src) } else { src };
        std::fs::write(dir.join(format!("rm3.{e}")), text).unwrap();
    }
    dir.join("rm3")
}

/// Replace line `n` (1-based) of `text` by `f(line)`.
fn edit_line(text: &str, n: usize, f: impl Fn(&str) -> String) -> String {
    text.lines()
        .enumerate()
        .map(|(k, l)| if k + 1 == n { f(l) } else { l.to_string() })
        .collect::<Vec<_>>()
        .join("\n")
}

fn expect_parse(r: Result<HydroData, HydroError>, file_end: &str, line: usize, needle: &str) {
    match r {
        Err(HydroError::Parse {
            file,
            line: l,
            message,
        }) => {
            assert!(file.ends_with(file_end), "file {file}");
            assert_eq!(l, line, "{message}");
            assert!(message.contains(needle), "message: {message}");
        }
        other => panic!("expected a parse error, got {other:?}"),
    }
}

#[test]
fn short_line_in_dot1_names_file_and_line() {
    // Line 400 is a finite-frequency row: drop its damping column.
    let p = broken_copy("short1", "1", |t| {
        edit_line(t, 400, |l| {
            let toks: Vec<&str> = l.split_whitespace().collect();
            toks[..4].join(" ")
        })
    });
    let r = read_wamit(&p);
    expect_parse(r, "rm3.1", 400, "expected 5 columns");
}

#[test]
fn bad_number_and_bad_mode_in_dot1() {
    let p = broken_copy("badnum", "1", |t| edit_line(t, 10, |l| l.replace("E", "Q")));
    expect_parse(read_wamit(&p), "rm3.1", 10, "not a number");
    let p = broken_copy("badmode", "1", |t| {
        edit_line(t, 5, |_| " 3.141593E+02    13     1  1.0 1.0".into())
    });
    expect_parse(
        read_wamit(&p),
        "rm3.1",
        5,
        "exceeds the 12 rigid-body modes",
    );
}

#[test]
fn short_line_in_dot3_and_hst() {
    let p = broken_copy("short3", "3", |t| {
        edit_line(t, 77, |l| {
            let toks: Vec<&str> = l.split_whitespace().collect();
            toks[..5].join(" ")
        })
    });
    expect_parse(read_wamit(&p), "rm3.3", 77, "expected 7 columns");
    let p = broken_copy("shorthst", "hst", |t| edit_line(t, 3, |_| "  1  2".into()));
    expect_parse(read_wamit(&p), "rm3.hst", 3, "expected 3 columns");
}

#[test]
fn missing_file_is_an_io_error_naming_it() {
    let dir = scratch("missing");
    let e = read_wamit(&dir.join("nothing")).unwrap_err();
    match e {
        HydroError::Io { file, .. } => assert!(file.ends_with("nothing.1"), "{file}"),
        other => panic!("{other:?}"),
    }
    // Excitation alone: modes beyond the declared count are an error with the line.
    let p = dir.join("x.3");
    std::fs::write(&p, "  6.28 0.0 7 1 0 1 0\n").unwrap();
    let e = read_excitation(&p, &Scales::default(), 6).unwrap_err();
    assert!(matches!(e, HydroError::Parse { line: 1, .. }), "{e}");
}

/// The same identities through `wec_hydro::checks` (its scalings: asymmetry over √(S_ii S_jj)
/// with S the largest diagonal over ω and A(∞); Haskind residual over each DOF's peak).
#[test]
fn rm3_identities_through_the_checks_module() {
    use wec_hydro::checks::{haskind_check, symmetry_check, HeadingCoverage};
    let d = rm3().select_dofs(|dof| dof.mode == Mode::Heave);
    let s = symmetry_check(&d, &d.omega).unwrap();
    println!("heave-pair reciprocity, all frequencies and A(inf): {s:?}");
    assert!(s.worst < 1e-2, "{s:?}");
    let band: Vec<f64> = d.omega.iter().copied().filter(|&w| in_band(w)).collect();
    let h = haskind_check(&d, &band, &HeadingCoverage::from_data(&d)).unwrap();
    println!(
        "Haskind, heave of float and spar, T = 3-25 s: worst {:.2e}",
        h.worst
    );
    assert!(h.worst < 1e-2, "{}", h.worst);
}

/// The import checks accept the RM3 set as written by WAMIT: the spar's yaw radiates nothing
/// (an axisymmetric body), its B is round-off of either sign (|B| ≤ 2e-11 against a pitch peak
/// of ≈ 1e9 N·m·s/rad), which the positivity check must not take for a sign error; the real
/// DOFs are still checked (the Capytaine RM3 file, whose spar is unresolved, stays refused in
/// formats_netcdf.rs).
#[test]
fn import_checks_accept_the_rm3_set_with_a_non_radiating_yaw() {
    let opts = wec_hydro::formats::ReadOptions {
        density: Some(RHO),
        ..Default::default()
    };
    let (_, report) = wec_hydro::formats::read_checked(&data_dir().join("rm3.out"), &opts)
        .unwrap_or_else(|e| panic!("{e}"));
    assert!(report.refusal().is_none(), "{:?}", report.refusal());
}
