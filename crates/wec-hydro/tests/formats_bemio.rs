//! The BEMIO `.h5` reader and writer on the real OES Task 10 sphere written by WEC-Sim's
//! BEMIO (MATLAB, from WAMIT; `data/bem-formats/bemio/sphere.h5`): normalisation and array
//! order undone, the convention proved on physics, the sphere (centre on the waterline: its
//! wetted half is a hemisphere) against Hulme's hemisphere, and write → read.

use std::f64::consts::PI;
use std::path::{Path, PathBuf};

use wec_hydro::checks::{haskind_check, HeadingCoverage};
use wec_hydro::formats::bemio::{
    bemio_h5_bytes, read_bemio_h5, read_bemio_h5_bytes, write_bemio_h5,
};
use wec_hydro::{Depth, Dof, Hemisphere, HydroData, HydroError, Mode};

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}
fn sphere() -> HydroData {
    read_bemio_h5(&repo().join("data/bem-formats/bemio/sphere.h5")).expect("sphere reads")
}
const H: usize = 2;
const S: usize = 0;

#[test]
fn sphere_reads_with_bemio_normalisation_undone() {
    let d = sphere();
    assert_eq!(d.n(), 6);
    assert_eq!(d.dofs[H], Dof::new(0, Mode::Heave));
    assert_eq!(d.bodies[0].name, "sphere");
    assert_eq!(d.omega.len(), 240);
    assert!((d.omega[0] - 0.05).abs() < 1e-6);
    assert_eq!(d.depth, Depth::Finite(200.0));
    assert_eq!((d.density, d.gravity), (1000.0, 9.81));
    assert_eq!(d.headings, vec![0.0]);
    assert!(d.source.contains("WAMIT"), "{}", d.source);
    // Stored values (h5py): A/ρ = 218.797, B/(ρω) = 0.7833665, Re X/(ρg) = 78.4085,
    // C/(ρg) = 78.531, disp_vol 261.724.
    let rho = 1000.0;
    assert!((d.added_mass[0][(H, H)] - 218.797 * rho).abs() < 1e-6);
    let w0 = d.omega[0];
    assert!((d.radiation_damping[0][(H, H)] - 0.7833665 * rho * w0).abs() < 1e-6);
    assert!((d.excitation[0][0][H].re - 78.4085 * rho * 9.81).abs() < 1e-6);
    assert!((d.hydrostatic_stiffness[(H, H)] - 78.531 * rho * 9.81).abs() < 1e-6);
    assert!((d.added_mass_infinite.as_ref().unwrap()[(H, H)] - 130.8768 * rho).abs() < 1e-6);
    // Mass: ρV on the translations (BEMIO stores none).
    assert!((d.mass[(H, H)] - 261.724 * rho).abs() < 1e-6);
    assert_eq!(d.mass[(3, 3)], 0.0);
    assert_eq!(d.bodies[0].centre_of_gravity, Some([0.0, 0.0, -2.0]));
    assert_eq!(d.bodies[0].reference_point, [0.0, 0.0, -2.0]);
}

/// The convention on physics: heave excitation → +ρgS = C₃₃ as ω → 0 (kr = 0.05²·5/9.81 =
/// 1.3e-3 at the lowest ω: hydrostatic to ~1e-3, bound 2e-3), surge leads the elevation by
/// +90° (exp(+iωt)), B₁₁, B₃₃ ≥ 0 for ka ≤ 10 (beyond, where B → 0, the file dips to
/// −4e-3 of the peak at 12 rad/s, ka = 73: WAMIT's noise), and Haskind (3.40) in heave over the band where B₃₃ ≥ 1 %
/// of its peak, against WAMIT's own consistency (≤ 1 %).
#[test]
fn sphere_convention_on_physics() {
    let d = sphere();
    let g3 = d.excitation[0][0][H];
    let c33 = d.hydrostatic_stiffness[(H, H)];
    let phase = d.excitation[0][0][S].arg().to_degrees();
    println!("sphere: Gamma3(0.05) = {g3:.3}, C33 = {c33:.3}, surge phase {phase:.3} deg");
    assert!((g3.re / c33 - 1.0).abs() < 2e-3, "{g3} vs {c33}");
    assert!((phase - 90.0).abs() < 2.0, "{phase}");
    for i in [S, H] {
        let peak = d
            .radiation_damping
            .iter()
            .map(|m| m[(i, i)])
            .fold(0.0, f64::max);
        for (k, m) in d.radiation_damping.iter().enumerate() {
            let w = d.omega[k];
            if w * w * 5.0 / 9.81 <= 10.0 {
                assert!(
                    m[(i, i)] >= -1e-4 * peak,
                    "B[{i}{i}] = {} at {w}",
                    m[(i, i)]
                );
            }
        }
    }
    let h = d.select_dofs(|x| x.mode == Mode::Heave);
    let peak = h
        .radiation_damping
        .iter()
        .map(|m| m[(0, 0)])
        .fold(0.0, f64::max);
    let band: Vec<f64> = h
        .omega
        .iter()
        .zip(&h.radiation_damping)
        .filter(|(_, b)| b[(0, 0)] > 0.01 * peak)
        .map(|(&w, _)| w)
        .collect();
    let r = haskind_check(&h, &band, &HeadingCoverage::Axisymmetric { heading: 0.0 }).unwrap();
    println!(
        "sphere Haskind heave over {} frequencies: worst {:.2e}",
        band.len(),
        r.worst
    );
    assert!(r.worst < 1e-2, "{}", r.worst);
}

/// The sphere of radius 5 m with its centre on the waterline has a hemisphere as wetted
/// surface: A₃₃ and B₃₃ against Hulme's hemisphere (wec_hydro::Hemisphere, deep water) for
/// kh ≥ 3 (depth 200 m: finite-depth effects below e^{−6}) and ka ≤ 10 (Table 3.1's range).
/// WAMIT's panel mesh gives A₃₃ to 4.4e-4 and B₃₃ to 1.4e-3 of the peak; bound 5e-3.
#[test]
fn sphere_is_hulmes_hemisphere() {
    let d = sphere();
    let hemi = Hemisphere::new(5.0, 1000.0, 9.81).unwrap();
    let (mut wa, mut wb, mut pa, mut pb) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
    for (k, &w) in d.omega.iter().enumerate() {
        if w * w / 9.81 * 200.0 < 3.0 || hemi.ka(w) > 10.0 {
            continue;
        }
        let (a, b) = (hemi.added_mass_heave(w), hemi.damping_heave(w));
        pa = pa.max(a);
        pb = pb.max(b);
        wa = wa.max((d.added_mass[k][(H, H)] - a).abs());
        wb = wb.max((d.radiation_damping[k][(H, H)] - b).abs());
    }
    println!(
        "sphere vs Hulme hemisphere: A33 {:.2e}, B33 {:.2e} of peak",
        wa / pa,
        wb / pb
    );
    assert!(wa / pa < 5e-3 && wb / pb < 5e-3, "{} {}", wa / pa, wb / pb);
    // And the hydrostatics: C33 = ρgπa², V = (2/3)πa³ (mesh: 0.03 %).
    assert!((d.hydrostatic_stiffness[(H, H)] / (1000.0 * 9.81 * PI * 25.0) - 1.0).abs() < 1e-3);
    assert!((d.bodies[0].volume.unwrap() / (2.0 / 3.0 * PI * 125.0) - 1.0).abs() < 1e-3);
}

fn assert_close(a: f64, b: f64, what: &str) {
    // Normalising by ρ, ρω, ρg and back costs at most a few ulps.
    assert!(
        (a - b).abs() <= 4.0 * f64::EPSILON * a.abs().max(b.abs()),
        "{what}: {a} vs {b}"
    );
}

#[test]
fn write_then_read_gives_the_same_numbers() {
    let d = sphere();
    let dir = std::env::temp_dir().join(format!("wec-h5-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("roundtrip.h5");
    write_bemio_h5(&d, &path).unwrap();
    let back = read_bemio_h5(&path).unwrap();
    std::fs::remove_file(&path).ok();
    assert_eq!(back.dofs, d.dofs);
    assert_eq!(back.omega, d.omega);
    assert_eq!(back.headings, d.headings);
    assert_eq!(
        (back.density, back.gravity, back.depth),
        (d.density, d.gravity, d.depth)
    );
    assert_eq!(back.bodies, d.bodies);
    for k in 0..d.omega.len() {
        for i in 0..6 {
            for j in 0..6 {
                assert_close(back.added_mass[k][(i, j)], d.added_mass[k][(i, j)], "A");
                assert_close(
                    back.radiation_damping[k][(i, j)],
                    d.radiation_damping[k][(i, j)],
                    "B",
                );
            }
            let (x, y) = (back.excitation[0][k][i], d.excitation[0][k][i]);
            assert_close(x.re, y.re, "Re X");
            assert_close(x.im, y.im, "Im X");
        }
    }
    for i in 0..6 {
        for j in 0..6 {
            assert_close(
                back.hydrostatic_stiffness[(i, j)],
                d.hydrostatic_stiffness[(i, j)],
                "C",
            );
            let (a, b) = (
                back.added_mass_infinite.as_ref().unwrap(),
                d.added_mass_infinite.as_ref().unwrap(),
            );
            assert_close(a[(i, j)], b[(i, j)], "Ainf");
        }
    }
    assert_eq!(back.mass, d.mass);
}

#[test]
fn infinite_depth_and_partial_dofs_are_written_as_bemio_expects() {
    let mut d = sphere().select_dofs(|x| x.mode == Mode::Heave);
    d.depth = Depth::Infinite;
    let bytes = bemio_h5_bytes(&d, None).unwrap();
    let back = read_bemio_h5_bytes(bytes, "heave-only.h5").unwrap();
    assert_eq!(back.depth, Depth::Infinite);
    assert_eq!(back.n(), 6);
    // The heave entries carry over; the missing modes are zero.
    assert_close(back.added_mass[3][(H, H)], d.added_mass[3][(0, 0)], "A33");
    assert_eq!(back.added_mass[3][(0, 0)], 0.0);
}

#[test]
fn wrong_format_is_a_clear_error() {
    let e = read_bemio_h5(&repo().join("data/rm3/rm3_capytaine_hydrodynamics.nc")).unwrap_err();
    assert!(matches!(e, HydroError::Parse { .. }), "{e}");
    assert!(
        e.to_string().contains("rm3_capytaine_hydrodynamics.nc"),
        "{e}"
    );
    // A NetCDF-4 file is HDF5 but not BEMIO.
    let e =
        read_bemio_h5(&repo().join("data/bem-formats/capytaine/cylinder_netcdf4.nc")).unwrap_err();
    assert!(e.to_string().contains("simulation_parameters"), "{e}");
}

fn xorshift(state: &mut u64) -> u64 {
    *state ^= *state << 13;
    *state ^= *state >> 7;
    *state ^= *state << 17;
    *state
}

/// Mutated and truncated files never panic (unguarded decoder), hang or allocate without
/// bound. Seeds: a small file from our writer (4 frequencies) and the real MATLAB-written
/// sphere (2 MB, fewer cases). `WEC_FUZZ_CASES` scales the count.
#[test]
fn mutated_files_never_panic() {
    let cases: usize = std::env::var("WEC_FUZZ_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(1500);
    let small = {
        let mut d = sphere();
        d.omega.truncate(4);
        d.added_mass.truncate(4);
        d.radiation_damping.truncate(4);
        d.excitation[0].truncate(4);
        bemio_h5_bytes(&d, None).unwrap()
    };
    let real = std::fs::read(repo().join("data/bem-formats/bemio/sphere.h5")).unwrap();
    for (seed_name, seed, n) in [("writer", small, cases), ("matlab", real, cases / 10)] {
        let mut rng = 0x2545_F491_4F6C_DD1Du64 ^ seed.len() as u64;
        let mut ok = 0;
        for case in 0..n {
            let mut bytes = seed.clone();
            match xorshift(&mut rng) % 4 {
                0 => bytes.truncate((xorshift(&mut rng) as usize) % seed.len()),
                1 => {
                    for _ in 0..1 + xorshift(&mut rng) % 8 {
                        let p = (xorshift(&mut rng) as usize) % bytes.len();
                        bytes[p] = xorshift(&mut rng) as u8;
                    }
                }
                2 => {
                    let p = (xorshift(&mut rng) as usize) % (bytes.len() - 8);
                    let v = [u64::MAX, 0x7FFF_FFFF, 0xFFFF_FFFF, 1 << 40][case % 4];
                    bytes[p..p + 8].copy_from_slice(&v.to_le_bytes());
                }
                _ => {
                    let p = (xorshift(&mut rng) as usize) % bytes.len();
                    bytes[p] ^= 1 << (xorshift(&mut rng) % 8);
                }
            }
            if read_bemio_h5_bytes(bytes, &format!("{seed_name}-case{case}.h5")).is_ok() {
                ok += 1;
            }
        }
        println!("{seed_name}: {n} mutated files, {ok} still read");
    }
}
