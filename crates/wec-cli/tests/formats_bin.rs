//! The binary formats through the CLI: `wec freq` and `wec time` straight from the OES
//! sphere's BEMIO file (heave, mass ρV from `disp_vol`), and `wec convert` to a complete
//! BEMIO file (with the radiation IRF and state space) and to Capytaine NetCDF.

mod common;
use common::{json_of, wec};

fn data(p: &str) -> String {
    format!("{}/../../data/{p}", env!("CARGO_MANIFEST_DIR"))
}

/// The sphere's wetted half is a hemisphere of radius 5 m: at resonance-free T = 8 s the
/// optimum power |F|²/(8B) (3.37) from the file equals the deep-water axisymmetric bound
/// ρg³A²/(4ω³) (3.41) to the file's Haskind consistency: 6.5e-5 at 8 s (the worst over the
/// band is 5.3e-3), bound 1e-3.
#[test]
fn freq_and_time_run_from_the_bemio_file() {
    let h5 = data("bem-formats/bemio/sphere.h5");
    let v = json_of(&[
        "freq",
        "--hydro",
        &h5,
        "--period",
        "8",
        "--amplitude",
        "1",
        "--optimize",
        "damping",
        "--json",
    ]);
    let pmax = v["power_max"].as_f64().unwrap();
    let w = 2.0 * std::f64::consts::PI / 8.0;
    let bound = 1000.0 * 9.81f64.powi(3) / (4.0 * w.powi(3));
    println!("sphere.h5 at T = 8 s: P_max {pmax:.1} W, bound {bound:.1} W");
    assert!((pmax / bound - 1.0).abs() < 1e-3, "{pmax} vs {bound}");
    let t = json_of(&[
        "time",
        "--hydro",
        &h5,
        "--period",
        "8",
        "--amplitude",
        "1",
        "--duration",
        "60",
        "--dt",
        "0.05",
        "--damping",
        "1e5",
        "--json",
    ]);
    assert!(t.is_object());
}

#[test]
fn convert_writes_complete_bemio_and_netcdf_files() {
    let dir = std::env::temp_dir().join(format!("wec-cli-fbin-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let out = dir.join("sphere.h5");
    let o = wec(&[
        "convert",
        &data("bem-formats/bemio/sphere.h5"),
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let irf = wec_hydro::formats::bemio::read_bemio_radiation_irf(&out).unwrap();
    assert!(
        irf.is_some(),
        "the converted BEMIO file has no radiation IRF"
    );
    // The Capytaine RM3 is refused by the import checks (its spar has negative damping,
    // see docs/validation.md); the cylinder converts.
    let nc = dir.join("cylinder.nc");
    let src = data("bem-formats/capytaine/cylinder_hydrodynamics.nc");
    let o = wec(&["convert", &src, nc.to_str().unwrap()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let back = wec_hydro::formats::netcdf::read_capytaine_nc(&nc).unwrap();
    let orig = wec_hydro::formats::netcdf::read_capytaine_nc(std::path::Path::new(&src)).unwrap();
    assert_eq!(back.added_mass, orig.added_mass);
    assert_eq!(back.excitation, orig.excitation);
    std::fs::remove_dir_all(&dir).ok();
}
