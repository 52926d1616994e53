//! HydroData JSON: round trips, validation errors, atomic writes; tabulation of a model.

use std::f64::consts::PI;
use std::fs;
use std::path::PathBuf;

use nalgebra::{DMatrix, DVector};
use num_complex::Complex64;
use wec_hydro::io::{from_json_value, to_json_value, FORMAT_VERSION};
use wec_hydro::{
    read_hydro_json, write_hydro_json, BodyInfo, Depth, Dof, Hemisphere, HydroData, HydroError,
    Hydrodynamics, Mode,
};

/// A fresh scratch directory under the system temp dir, removed by the guard.
struct Scratch(PathBuf);

impl Scratch {
    fn new(tag: &str) -> Scratch {
        let d = std::env::temp_dir().join(format!("wec-hydro-io-{}-{tag}", std::process::id()));
        let _ = fs::remove_dir_all(&d);
        fs::create_dir_all(&d).unwrap();
        Scratch(d)
    }
    fn path(&self, name: &str) -> PathBuf {
        self.0.join(name)
    }
    fn entries(&self) -> Vec<String> {
        let mut v: Vec<String> = fs::read_dir(&self.0)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = fs::remove_dir_all(&self.0);
    }
}

/// Two bodies, four DOFs, finite depth, three headings, awkward numbers.
fn synthetic() -> HydroData {
    let dofs = vec![
        Dof::new(0, Mode::Surge),
        Dof::new(0, Mode::Heave),
        Dof::new(0, Mode::Pitch),
        Dof::new(1, Mode::Heave),
    ];
    let n = dofs.len();
    let omega: Vec<f64> = (1..=7).map(|i| 0.3 * i as f64 + 1e-3 / 3.0).collect();
    let m = |w: f64, s: f64| {
        DMatrix::from_fn(n, n, |i, j| {
            s * (1.0 + w) / (1.0 + (i + j) as f64) + 1e-17 * w
        })
    };
    let headings = vec![0.0, PI / 3.0, -2.0];
    HydroData {
        bodies: vec![
            BodyInfo {
                name: "float".into(),
                volume: Some(3.031 * 125.0),
                centre_of_gravity: Some([0.0, 0.0, -1.25]),
                centre_of_buoyancy: None,
                reference_point: [0.0, 0.0, 0.0],
            },
            BodyInfo::named("spar"),
        ],
        dofs,
        added_mass: omega.iter().map(|&w| m(w, 1.2345e5)).collect(),
        radiation_damping: omega.iter().map(|&w| m(w * w, 6.789e4)).collect(),
        excitation: headings
            .iter()
            .map(|&b| {
                omega
                    .iter()
                    .map(|&w| {
                        DVector::from_fn(n, |i, _| {
                            Complex64::from_polar(1e5 * w, b + i as f64 / 7.0)
                        })
                    })
                    .collect()
            })
            .collect(),
        headings,
        added_mass_infinite: Some(m(0.0, 1e5)),
        added_mass_zero: None,
        hydrostatic_stiffness: DMatrix::from_diagonal(&DVector::from_vec(vec![
            0.0, 7.9e5, 1.1e7, 1.2e4,
        ])),
        mass: DMatrix::from_diagonal(&DVector::from_vec(vec![3.9e5, 3.9e5, 2.0e7, 1.5e5])),
        density: 1025.0,
        gravity: 9.81,
        depth: Depth::Finite(42.5),
        omega,
        source: "synthetic test data, \"quoted\" ünïcode".into(),
    }
    .validated()
    .unwrap()
}

#[test]
fn write_read_round_trip_is_exact() {
    let dir = Scratch::new("roundtrip");
    let h = Hemisphere::new(5.0, 1025.0, 9.81).unwrap();
    let om: Vec<f64> = (1..=40).map(|i| 0.05 * i as f64).collect();
    let hemi = HydroData::sample(&h, &om, &[0.0]).unwrap();
    for (name, data) in [("hemi.json", hemi), ("two.json", synthetic())] {
        let p = dir.path(name);
        write_hydro_json(&data, &p).unwrap();
        let back = read_hydro_json(&p).unwrap();
        assert_eq!(back, data, "{name}");
        // The value API round-trips too.
        let v = to_json_value(&data).unwrap();
        assert_eq!(v["version"], FORMAT_VERSION);
        assert_eq!(from_json_value(v).unwrap(), data);
    }
    // Overwriting replaces the file; no temporary files are left behind.
    write_hydro_json(&synthetic(), &dir.path("hemi.json")).unwrap();
    assert_eq!(
        read_hydro_json(&dir.path("hemi.json")).unwrap(),
        synthetic()
    );
    assert_eq!(
        dir.entries(),
        vec!["hemi.json".to_string(), "two.json".to_string()]
    );
    let text = fs::read_to_string(dir.path("two.json")).unwrap();
    assert!(text.starts_with("{\n  \"format\": \"wec-hydro\",\n  \"version\": 1,\n"));
    assert!(text.contains("\"depth\": 42.5"));
}

#[test]
fn sampled_hemisphere_matches_the_model() {
    let h = Hemisphere::new(5.0, 1025.0, 9.81).unwrap();
    let om: Vec<f64> = (1..=30).map(|i| 0.1 * i as f64).collect();
    let d = HydroData::sample(&h, &om, &[0.0, 1.0]).unwrap();
    assert_eq!(d.dofs, h.dofs());
    assert_eq!(d.depth, Depth::Infinite);
    assert_eq!(
        d.added_mass_zero.as_ref().unwrap()[(0, 0)],
        0.8310 * h.mass()
    );
    assert_eq!(d.added_mass_infinite, h.added_mass_infinite());
    for (i, &w) in om.iter().enumerate() {
        assert_eq!(d.added_mass[i], h.added_mass(w));
        assert_eq!(d.radiation_damping[i], h.radiation_damping(w));
        assert_eq!(d.excitation[1][i], h.excitation(w, 1.0));
        assert_eq!(d.added_mass(w), h.added_mass(w));
    }
    // Between nodes the PCHIP table follows the model (h = 0.1 rad/s; B peaks near 1.5).
    let worst = (0..200)
        .map(|i| 0.1 + 2.9 * i as f64 / 199.0)
        .map(|w| (d.radiation_damping(w)[(0, 0)] - h.radiation_damping(w)[(0, 0)]).abs())
        .fold(0.0, f64::max);
    let peak = om
        .iter()
        .map(|&w| h.radiation_damping(w)[(0, 0)])
        .fold(0.0, f64::max);
    assert!(worst < 5e-3 * peak, "{}", worst / peak);
    for bad in [vec![], vec![1.0, 0.5], vec![0.0, 1.0], vec![f64::NAN]] {
        assert!(matches!(
            HydroData::sample(&h, &bad, &[0.0]),
            Err(HydroError::OutOfRange { .. })
        ));
    }
    assert!(HydroData::sample(&h, &om, &[]).is_err());
}

fn expect_parse(text: &str, needle: &str) -> (usize, String) {
    let dir = Scratch::new(&format!("bad-{}", needle.len()));
    let p = dir.path("bad.json");
    fs::write(&p, text).unwrap();
    match read_hydro_json(&p) {
        Err(HydroError::Parse {
            file,
            line,
            message,
        }) => {
            assert!(file.ends_with("bad.json"));
            assert!(
                message.contains(needle),
                "message {message:?} lacks {needle:?}"
            );
            let shown = HydroError::Parse {
                file: file.clone(),
                line,
                message: message.clone(),
            }
            .to_string();
            assert!(shown.contains("bad.json"));
            (line, message)
        }
        other => panic!("expected a parse error containing {needle:?}, got {other:?}"),
    }
}

#[test]
fn reading_reports_the_file_and_what_is_wrong() {
    let dir = Scratch::new("errors");
    let good = {
        let p = dir.path("g.json");
        write_hydro_json(&synthetic(), &p).unwrap();
        fs::read_to_string(&p).unwrap()
    };
    // Missing file.
    match read_hydro_json(&dir.path("nope.json")) {
        Err(HydroError::Io { file, .. }) => assert!(file.ends_with("nope.json")),
        other => panic!("{other:?}"),
    }
    // Syntax error: line reported.
    let truncated = &good[..good.len() / 2];
    let (line, _) = expect_parse(truncated, "EOF");
    assert!(line > 1);
    // Version and format.
    expect_parse(
        &good.replace("\"version\": 1", "\"version\": 2"),
        "unsupported version 2",
    );
    expect_parse(&good.replace("\"wec-hydro\"", "\"other\""), "format");
    // Unknown key (typo), bad mode, bad body index, bad depth.
    expect_parse(&good.replace("\"headings\"", "\"headinsg\""), "headinsg");
    expect_parse(&good.replace("\"pitch\"", "\"pitchh\""), "dofs[2].mode");
    expect_parse(&good.replace("{\"body\":1", "{\"body\":5"), "dofs[3].body");
    expect_parse(&good.replace("\"depth\": 42.5", "\"depth\": -1"), "depth");
    expect_parse(
        &good.replace("\"depth\": 42.5", "\"depth\": \"deep\""),
        "depth",
    );
    // Wrong matrix size: the key is named and the line points at it.
    let v: serde_json::Value = serde_json::from_str(&good).unwrap();
    let mut v2 = v.clone();
    v2["mass"][1].as_array_mut().unwrap().pop();
    let text = format!("{{\n{}\n}}", {
        let o = v2.as_object().unwrap();
        o.iter()
            .map(|(k, x)| format!("  \"{k}\": {x}"))
            .collect::<Vec<_>>()
            .join(",\n")
    });
    let (line, msg) = expect_parse(&text, "mass[1] has 3 entries, expected 4");
    let mass_line = 1 + text
        .lines()
        .position(|l| l.starts_with("  \"mass\""))
        .unwrap();
    assert_eq!(line, mass_line, "{msg}");
    // Unsorted frequencies (HydroData::validated).
    let mut v3 = v.clone();
    v3["omega"][0] = serde_json::json!(100.0);
    match from_json_value(v3) {
        Err(HydroError::Invalid(m)) => assert!(m.contains("ascending")),
        other => panic!("{other:?}"),
    }
}

#[test]
fn writing_refuses_non_finite_values_and_leaves_no_partial_file() {
    let dir = Scratch::new("write");
    let mut d = synthetic();
    d.radiation_damping[3][(0, 1)] = f64::NAN;
    let p = dir.path("x.json");
    match write_hydro_json(&d, &p) {
        Err(HydroError::Invalid(m)) => assert!(m.contains("radiation_damping[3][0][1]"), "{m}"),
        other => panic!("{other:?}"),
    }
    let mut d = synthetic();
    d.excitation[2][6][3] = Complex64::new(f64::INFINITY, 0.0);
    assert!(matches!(
        write_hydro_json(&d, &p),
        Err(HydroError::Invalid(_))
    ));
    assert!(dir.entries().is_empty());
    // Unwritable destination: an I/O error naming the path, nothing left behind.
    let missing = dir.path("no/such/dir/x.json");
    match write_hydro_json(&synthetic(), &missing) {
        Err(HydroError::Io { file, .. }) => assert!(file.ends_with("x.json")),
        other => panic!("{other:?}"),
    }
    assert!(dir.entries().is_empty());
}
