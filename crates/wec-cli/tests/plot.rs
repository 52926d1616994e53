//! End-to-end tests of `wec plot` (issue 15, build 2): every output kind gives a decodable
//! image of the reported size with its series drawn; bad input exits 2 and writes nothing.

mod common;

use std::path::{Path, PathBuf};

use common::{assert_error, json_of};

fn tmp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("wec-plot-{}-{name}", std::process::id()));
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

/// Decode a PNG: (width, height, RGB bytes).
fn decode(path: &Path) -> (u32, u32, Vec<u8>) {
    let dec = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(path).unwrap()));
    let mut reader = dec.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).unwrap();
    assert_eq!(info.color_type, png::ColorType::Rgb);
    buf.truncate(info.buffer_size());
    (info.width, info.height, buf)
}

/// Pixels within a small distance of `c`.
fn count_colour(rgb: &[u8], c: [u8; 3]) -> usize {
    rgb.chunks(3)
        .filter(|p| (0..3).all(|k| (p[k] as i32 - c[k] as i32).abs() <= 12))
        .count()
}

/// The plot's size and PNG agree, the image is not blank.
fn check_png(out: &Path, v: &serde_json::Value) -> Vec<u8> {
    let (w, h, rgb) = decode(out);
    assert_eq!(
        [w as u64, h as u64],
        [
            v["size"][0].as_u64().unwrap(),
            v["size"][1].as_u64().unwrap()
        ]
    );
    let ink = rgb.chunks(3).filter(|p| p.iter().any(|&b| b < 200)).count();
    let frac = ink as f64 / (w * h) as f64;
    assert!(frac > 0.01 && frac < 0.5, "ink fraction {frac}");
    rgb
}

#[test]
fn time_series_csv_of_a_hydraulic_run() {
    let dir = tmp("ts");
    let csv = dir.join("run.csv");
    json_of(&[
        "time",
        "--radius",
        "5",
        "--spectrum",
        "pm",
        "--hs",
        "1.5",
        "--te",
        "11",
        "--duration",
        "300",
        "--pto",
        "hydraulic",
        "--ram-area",
        "0.01767",
        "--gas-mass-hp",
        "150",
        "--gas-mass-lp",
        "30",
        "--gas-volume",
        "5.17",
        "--control-g",
        "0.6e-6",
        "--out",
        csv.to_str().unwrap(),
        "--json",
    ]);
    let out = dir.join("run.png");
    let v = json_of(&[
        "plot",
        csv.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(v["kind"], "time series");
    let panels: Vec<&str> = v["panels"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| p.as_str().unwrap())
        .collect();
    for want in [
        "motions (m)",
        "velocities (m/s)",
        "forces (N)",
        "powers (W)",
        "p1 (bar)",
        "p2 (bar)",
    ] {
        assert!(panels.contains(&want), "{want} missing from {panels:?}");
    }
    let rgb = check_png(&out, &v);
    // p₁ is drawn in its colour (Okabe–Ito reddish purple), the velocity in blue.
    assert!(count_colour(&rgb, [204, 121, 167]) > 100, "no p1 trace");
    assert!(count_colour(&rgb, [0, 114, 178]) > 100, "no velocity trace");
    // --only picks columns; SVG by extension.
    let svg = dir.join("p.svg");
    let v = json_of(&[
        "plot",
        csv.to_str().unwrap(),
        "--only",
        "p1_bar,p2_bar",
        "--out",
        svg.to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(v["series"], 2);
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(text.trim_start().starts_with("<svg"), "{}", &text[..60]);
    // Replotting over its own earlier image is allowed.
    json_of(&[
        "plot",
        csv.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--json",
    ]);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn hydrodynamic_data_json_with_rao() {
    let dir = tmp("hydro");
    let out = dir.join("ex33.png");
    let v = json_of(&[
        "plot",
        &repo("examples/data/ex33-a5.json"),
        "--only",
        "float",
        "--rao",
        "--out",
        out.to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(v["kind"], "hydrodynamic data");
    let panels: Vec<&str> = v["panels"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| p.as_str().unwrap())
        .collect();
    assert_eq!(panels.len(), 7, "{panels:?}");
    assert!(panels[0].starts_with("added mass A (kg)"));
    assert!(panels.contains(&"|X|/A"));
    check_png(&out, &v);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn wamit_and_capytaine_files_with_couplings() {
    let dir = tmp("formats");
    let out = dir.join("rm3.svg");
    // Two heave DOFs and their coupling: 3 series on A.
    let v = json_of(&[
        "plot",
        &repo("data/rm3/rm3.out"),
        "--only",
        "heave",
        "--out",
        out.to_str().unwrap(),
        "--json",
    ]);
    assert!(v["series"].as_u64().unwrap() >= 3 * 2 + 2 * 2, "{v}");
    let out = dir.join("rm3nc.png");
    let v = json_of(&[
        "plot",
        &repo("data/rm3/rm3_capytaine_hydrodynamics.nc"),
        "--only",
        "heave",
        "--out",
        out.to_str().unwrap(),
        "--json",
    ]);
    check_png(&out, &v);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn any_csv_with_an_x_column() {
    let dir = tmp("table");
    let csv = dir.join("t.csv");
    std::fs::write(
        &csv,
        "T* = T√(g/a),\"P/Pₘₐₓ, C* = 1\",x\n4,0.1,1\n5,0.5,2\n6,1.0,\n",
    )
    .unwrap();
    let out = dir.join("t.png");
    let v = json_of(&[
        "plot",
        csv.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(v["kind"], "table");
    assert_eq!(v["series"], 2);
    check_png(&out, &v);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn bad_input_exits_2_and_writes_nothing() {
    let dir = tmp("bad");
    let out = dir.join("x.png");
    let o = out.to_str().unwrap();
    assert_error(
        &[
            "plot",
            dir.join("missing.csv").to_str().unwrap(),
            "--out",
            o,
        ],
        "no such file",
    );
    let bad = dir.join("bad.csv");
    std::fs::write(&bad, "time_s,heave_m\n0,1\n1,abc\n").unwrap();
    assert_error(
        &["plot", bad.to_str().unwrap(), "--out", o],
        "'abc' is not a number",
    );
    let ragged = dir.join("ragged.csv");
    std::fs::write(&ragged, "time_s,heave_m\n0,1,2\n").unwrap();
    assert_error(&["plot", ragged.to_str().unwrap(), "--out", o], "3 fields");
    let json = dir.join("bad.json");
    std::fs::write(&json, "{\"not\": \"hydro\"}").unwrap();
    assert_error(&["plot", json.to_str().unwrap(), "--out", o], "bad.json");
    let unknown = dir.join("data.xyz");
    std::fs::write(&unknown, "1 2 3").unwrap();
    assert_error(
        &["plot", unknown.to_str().unwrap(), "--out", o],
        "not a recognised hydrodynamic data file",
    );
    let good = dir.join("good.csv");
    std::fs::write(&good, "x,y\n0,1\n1,2\n").unwrap();
    assert_error(
        &[
            "plot",
            good.to_str().unwrap(),
            "--out",
            dir.join("x.jpg").to_str().unwrap(),
        ],
        ".png or .svg",
    );
    assert_error(
        &["plot", good.to_str().unwrap(), "--only", "zzz", "--out", o],
        "no column matches",
    );
    assert_error(
        &["plot", good.to_str().unwrap(), "--width", "10", "--out", o],
        "--width",
    );
    assert!(!out.exists(), "an image was written on bad input");
    // Never clobber: the input itself, a file that is not an image, a directory.
    let notes = dir.join("notes.png");
    std::fs::write(&notes, "my notes").unwrap();
    assert_error(
        &[
            "plot",
            good.to_str().unwrap(),
            "--out",
            notes.to_str().unwrap(),
        ],
        "refusing to replace",
    );
    assert_eq!(std::fs::read_to_string(&notes).unwrap(), "my notes");
    let sub = dir.join("sub.png");
    std::fs::create_dir_all(&sub).unwrap();
    assert_error(
        &[
            "plot",
            good.to_str().unwrap(),
            "--out",
            sub.to_str().unwrap(),
        ],
        "not a regular file",
    );
    let same = dir.join("same.svg");
    std::fs::write(&same, "<svg></svg>").unwrap();
    assert_error(
        &[
            "plot",
            same.to_str().unwrap(),
            "--out",
            same.to_str().unwrap(),
        ],
        "is the input file",
    );
    let leftovers: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().to_string())
        .filter(|n| n.contains(".tmp-"))
        .collect();
    assert!(leftovers.is_empty(), "temporary files left: {leftovers:?}");
    let _ = std::fs::remove_dir_all(&dir);
}
