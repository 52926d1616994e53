//! BEM inside a case (`wec_case::bem`): bodies given by a generated geometry or a mesh file
//! are solved by `wec-bem` when the case is read, and the run matches the same device from
//! analytic or another code's coefficients to the BEM's discretisation error; the solution is
//! cached and reused bit for bit; several bodies are solved together with their interaction;
//! bad meshes are refused naming the case line.

use std::path::{Path, PathBuf};

use wec_case::file::{load, parse};
use wec_case::run;

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn tmpdir(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("wec-bem-case-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn power(text: &str, at: &Path) -> (f64, f64) {
    let mut case = parse(at, text).unwrap_or_else(|e| panic!("{e}"));
    let r = run(&mut case, None).unwrap();
    (r.stats.power[0], r.stats.amplitude[0])
}

const WAVE: &str = r#"
[[pto]]
name = "pto"
body = "buoy"
mode = "heave"
damping = 8.0e5

[waves]
kind = "regular"
amplitude = 1.0
period = 9.0

[analysis]
domain = "frequency"
"#;

/// The hemisphere (a = 5 m, 64 × 16 graded panels) from the BEM against Hulme's analytic
/// coefficients (Table 3.1 interpolated): docs/validation.md puts the BEM's A and B within
/// 1.2 % of Hulme up to ka = 5 at this resolution; at ka = 0.25 (T = 9 s) the power of a
/// damper, which depends on A, B and |Γ| to first order, agrees to 0.13 % (measured).
/// Bound 1.5 %: the coefficient error, not a tuned margin.
#[test]
fn hemisphere_geometry_case_matches_the_analytic_hemisphere() {
    let dir = tmpdir("hemi");
    let at = dir.join("case.toml");
    let bem = format!(
        "[[body]]\nname = \"buoy\"\ngeometry = {{ kind = \"hemisphere\", radius = 5.0 }}\n\
         [bem]\ndensity = 1025.0\ngravity = 9.81\ncache = false\n{WAVE}"
    );
    let analytic = format!(
        "[hydro.h]\nhemisphere = {{ radius = 5.0 }}\ndensity = 1025.0\ngravity = 9.81\n\
         [[body]]\nname = \"buoy\"\nhydro = \"h\"\n{WAVE}"
    );
    let (pb, xb) = power(&bem, &at);
    let (pa, xa) = power(&analytic, &at);
    assert!((pb / pa - 1.0).abs() < 0.015, "power {pb} vs {pa}");
    assert!((xb / xa - 1.0).abs() < 0.015, "amplitude {xb} vs {xa}");
    assert!(
        !dir.read_dir().unwrap().any(|_| true),
        "cache = false wrote a file"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// The cross-code cylinder from its NEMOH half mesh (depth 3 m) against the same case on
/// WAMIT's coefficients (`file = cyl.out`): `wec bem` on this mesh agrees with WAMIT to
/// 0.1–0.3 % in A33, B33 and |F3| (docs/validation.md, cross-code table), so the power of a
/// damper at ω = 2 rad/s (a frequency of WAMIT's grid) agrees to 1 %.
#[test]
fn cylinder_mesh_case_matches_the_wamit_case() {
    let dir = tmpdir("cyl");
    let at = dir.join("case.toml");
    let data = repo().join("data/bem-formats/cylinder");
    let tail = r#"
[[pto]]
name = "pto"
body = "buoy"
mode = "heave"
damping = 30.0

[waves]
kind = "regular"
amplitude = 0.05
period = 3.141592653589793

[analysis]
domain = "frequency"
"#;
    let bem = format!(
        "[[body]]\nname = \"buoy\"\nmesh = \"{}\"\n[bem]\ndepth = 3.0\ndensity = 1000.0\n\
         gravity = 9.81\ncache = false\n{tail}",
        data.join("mesh/cylinder.dat").display()
    );
    let wamit = format!(
        "[hydro.cyl]\nfile = \"{}\"\ndensity = 1000.0\n[[body]]\nname = \"buoy\"\nhydro = \"cyl\"\n{tail}",
        data.join("wamit/cyl.out").display()
    );
    let (pb, xb) = power(&bem, &at);
    let (pw, xw) = power(&wamit, &at);
    assert!((pb / pw - 1.0).abs() < 0.01, "power {pb} vs {pw}");
    assert!((xb / xw - 1.0).abs() < 0.01, "amplitude {xb} vs {xw}");
    let _ = std::fs::remove_dir_all(&dir);
}

/// A rerun reads the cache beside the case (no second solve) and gives the same numbers bit
/// for bit; a changed setting (panels) is a different key.
#[test]
fn the_solution_is_cached_beside_the_case_and_reused_exactly() {
    let dir = tmpdir("cache");
    let at = dir.join("buoy.toml");
    let text = |panels: usize| {
        format!(
            "[[body]]\nname = \"buoy\"\ngeometry = {{ kind = \"hemisphere\", radius = 5.0 }}\n\
             [bem]\npanels = {panels}\n{WAVE}"
        )
    };
    std::fs::write(&at, text(32)).unwrap();
    let mut first = load(&at).unwrap();
    assert!(
        first.sources["bem"].contains("solved, cached in"),
        "{}",
        first.sources["bem"]
    );
    let caches = |d: &Path| -> Vec<PathBuf> {
        let mut v: Vec<PathBuf> = d
            .read_dir()
            .unwrap()
            .map(|e| e.unwrap().path())
            .filter(|p| p.to_string_lossy().contains(".bem-"))
            .collect();
        v.sort();
        v
    };
    assert_eq!(caches(&dir).len(), 1);
    let mut second = load(&at).unwrap();
    assert!(
        second.sources["bem"].contains("read from the cache"),
        "{}",
        second.sources["bem"]
    );
    let a = run(&mut first, None).unwrap().stats;
    let b = run(&mut second, None).unwrap().stats;
    assert_eq!(a.power[0].to_bits(), b.power[0].to_bits());
    assert_eq!(a.amplitude[0].to_bits(), b.amplitude[0].to_bits());
    std::fs::write(&at, text(40)).unwrap();
    let third = load(&at).unwrap();
    assert!(third.sources["bem"].contains("solved, cached in"));
    assert_eq!(caches(&dir).len(), 2);
    // A damaged cache file is solved again, not trusted.
    for p in caches(&dir) {
        std::fs::write(&p, "{ not json").unwrap();
    }
    let fourth = load(&at).unwrap();
    assert!(fourth.sources["bem"].contains("solved, cached in"));
    let _ = std::fs::remove_dir_all(&dir);
}

/// Two hemispheres 30 m apart solved together: the interaction is in the data (off-diagonal
/// added mass and damping, reciprocal to the solver's accuracy, (3.21)), and each body's own
/// damping differs from the isolated body's by the interaction.
#[test]
fn two_bodies_are_solved_together_with_their_interaction() {
    let dir = tmpdir("two");
    let at = dir.join("case.toml");
    let text = r#"
[[body]]
name = "a"
geometry = { kind = "hemisphere", radius = 5.0 }
position = [-15.0, 0.0]

[[body]]
name = "b"
geometry = { kind = "hemisphere", radius = 5.0 }
position = [15.0, 0.0]

[[pto]]
name = "pa"
body = "a"
damping = 4.0e5

[[pto]]
name = "pb"
body = "b"
damping = 4.0e5

[waves]
kind = "regular"
amplitude = 1.0
period = 7.0

[bem]
panels = 32
cache = false
"#;
    use wec_hydro::Hydrodynamics;
    let case = parse(&at, text).unwrap_or_else(|e| panic!("{e}"));
    let w = std::f64::consts::TAU / 7.0;
    let asm = &case.system.assembly;
    let (a, b) = (asm.added_mass(w), asm.radiation_damping(w));
    assert_eq!(a.shape(), (2, 2));
    // Interaction: off-diagonal terms of a few per cent of the diagonal at 30 m (kd ≈ 2.5).
    assert!(b[(0, 1)].abs() > 1e-3 * b[(0, 0)], "B = {b}");
    // Reciprocity (3.21): A_ij = A_ji, B_ij = B_ji to the solver's round-off on the panel
    // integrals (measured 1e-9 relative; bound 1e-6 of the diagonal).
    assert!((a[(0, 1)] - a[(1, 0)]).abs() < 1e-6 * a[(0, 0)], "A = {a}");
    assert!((b[(0, 1)] - b[(1, 0)]).abs() < 1e-6 * b[(0, 0)], "B = {b}");
    // The mirror-image bodies have equal diagonal terms.
    assert!((a[(0, 0)] / a[(1, 1)] - 1.0).abs() < 1e-6, "A = {a}");
    // Alone, the body's damping differs by the interaction.
    let alone = r#"
[[body]]
name = "a"
geometry = { kind = "hemisphere", radius = 5.0 }
position = [-15.0, 0.0]

[waves]
kind = "regular"
amplitude = 1.0
period = 7.0

[bem]
panels = 32
cache = false
"#;
    let single = parse(&at, alone).unwrap_or_else(|e| panic!("{e}"));
    let b1 = single.system.assembly.radiation_damping(w)[(0, 0)];
    assert!(
        (b[(0, 0)] / b1 - 1.0).abs() > 1e-3,
        "{} vs alone {b1}",
        b[(0, 0)]
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// A mesh that is not closed is refused when the case is read, naming the file, the line of
/// the body and the body.
#[test]
fn an_open_mesh_is_refused_naming_the_line() {
    let dir = tmpdir("open");
    let at = dir.join("case.toml");
    // One triangle below the water: not a closed wetted surface.
    let stl = dir.join("open.stl");
    std::fs::write(
        &stl,
        "solid s\nfacet normal 0 0 -1\nouter loop\nvertex 0 0 -1\nvertex 1 0 -1\nvertex 0 1 -1\n\
         endloop\nendfacet\nendsolid s\n",
    )
    .unwrap();
    let text = format!(
        "title = \"open\"\n\n[[body]]\nname = \"flap\"\nmesh = \"{}\"\n{WAVE}",
        stl.display()
    )
    .replace("body = \"buoy\"", "body = \"flap\"");
    let e = parse(&at, &text)
        .err()
        .expect("an open mesh is refused")
        .to_string();
    assert!(
        e.contains("case.toml:3") && e.contains("body 'flap'"),
        "{e}"
    );
    assert!(!dir.read_dir().unwrap().any(|p| p
        .unwrap()
        .path()
        .to_string_lossy()
        .contains(".bem-")));
    let _ = std::fs::remove_dir_all(&dir);
}
