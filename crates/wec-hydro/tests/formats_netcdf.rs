//! The Capytaine NetCDF reader and writer on real files written by Capytaine (see
//! `data/bem-formats/README.md`): the truncated cylinder (classic CDF-2, 525 ω, and the same
//! mesh as NetCDF-4/HDF5), and the RM3 two-body device (classic), which is also in
//! `data/rm3` from WAMIT. The sign/time convention is proved on physics (module doc of
//! `wec_hydro::formats::netcdf`), the RM3 agrees with WAMIT in heave, and write → read is exact.

use std::f64::consts::PI;
use std::path::{Path, PathBuf};

use wec_hydro::checks::{haskind_check, HeadingCoverage};
use wec_hydro::formats::netcdf::{
    capytaine_nc_bytes, read_capytaine_nc, read_capytaine_nc_bytes, write_capytaine_nc,
};
use wec_hydro::wamit::read_wamit;
use wec_hydro::{Depth, Dof, HydroData, HydroError, Mode};

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}
fn cylinder_classic() -> HydroData {
    read_capytaine_nc(&repo().join("data/bem-formats/capytaine/cylinder_hydrodynamics.nc"))
        .expect("classic cylinder reads")
}
fn cylinder_nc4() -> HydroData {
    read_capytaine_nc(&repo().join("data/bem-formats/capytaine/cylinder_netcdf4.nc"))
        .expect("NetCDF-4 cylinder reads")
}
fn rm3_capytaine() -> HydroData {
    read_capytaine_nc(&repo().join("data/rm3/rm3_capytaine_hydrodynamics.nc")).expect("RM3 reads")
}
fn idx(d: &HydroData, body: usize, mode: Mode) -> usize {
    d.dofs
        .iter()
        .position(|&x| x == Dof::new(body, mode))
        .expect("dof present")
}

#[test]
fn cylinder_classic_holds_six_dofs_environment_and_drops_the_unsolved_row() {
    let d = cylinder_classic();
    assert_eq!(d.n(), 6);
    assert_eq!(d.bodies.len(), 1);
    assert_eq!(d.bodies[0].name, "floating_cylinder");
    // 525 frequencies 0.04..21 rad/s; the first is NaN-filled (unsolved) in the file.
    assert_eq!(d.omega.len(), 524);
    assert!((d.omega[0] - 0.08).abs() < 1e-12 && (d.omega[523] - 21.0).abs() < 1e-12);
    assert!(d.source.contains("dropped 1 frequencies"), "{}", d.source);
    assert!(d.source.contains("CDF-2"), "{}", d.source);
    assert_eq!(d.depth, Depth::Finite(50.0));
    assert_eq!((d.density, d.gravity), (1000.0, 9.81));
    assert_eq!(d.headings, vec![0.0]);
    // Values as xarray prints them (float64, exact in the file).
    let h = idx(&d, 0, Mode::Heave);
    let k = d
        .omega
        .iter()
        .position(|&w| (w - 1.0).abs() < 1e-9)
        .unwrap();
    assert_eq!(d.added_mass[k][(h, h)], 96.8268426051834);
    assert_eq!(d.radiation_damping[k][(h, h)], 6.204402861800908);
    assert_eq!(d.hydrostatic_stiffness[(h, h)], 3764.5580858992635);
    assert!((d.mass[(h, h)] - 241.76061102105).abs() < 1e-9);
}

/// The two cylinder files come from the same mesh and method (Capytaine 2.x with the scipy
/// engine, Capytaine 3.0 with netCDF4); at their common frequencies they agree to ~1e-5
/// (solver version differences), bounded here by 1e-4.
#[test]
fn cylinder_netcdf4_agrees_with_the_classic_file_and_has_its_geometry() {
    let a = cylinder_classic();
    let b = cylinder_nc4();
    assert_eq!(b.omega, vec![1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0]);
    assert_eq!(b.headings.len(), 2);
    assert!((b.headings[1] - PI / 4.0).abs() < 1e-12);
    assert!(b.source.contains("NetCDF-4") && b.source.contains("3.0.0"));
    let body = &b.bodies[0];
    assert_eq!(body.name, "floating_cylinder");
    assert!((body.centre_of_buoyancy.unwrap()[2] + 0.315).abs() < 1e-12);
    assert!((body.volume.unwrap() - 0.2417606110210527).abs() < 1e-15);
    assert_eq!(body.centre_of_gravity, Some([0.0; 3]));
    let mut worst = 0.0f64;
    for (kb, &w) in b.omega.iter().enumerate() {
        let ka = a.omega.iter().position(|&x| (x - w).abs() < 1e-9).unwrap();
        for i in 0..6 {
            for (ta, tb) in [
                (&a.added_mass, &b.added_mass),
                (&a.radiation_damping, &b.radiation_damping),
            ] {
                let scale = ta[ka][(i, i)].abs().max(1e-3);
                worst = worst.max((ta[ka][(i, i)] - tb[kb][(i, i)]).abs() / scale);
            }
            let (ea, eb) = (a.excitation[0][ka][i], b.excitation[0][kb][i]);
            worst = worst.max((ea - eb).norm() / ea.norm().max(1e-3));
        }
    }
    println!("cylinder classic vs NetCDF-4: worst relative difference {worst:.2e}");
    assert!(worst < 1e-4, "{worst}");
}

/// The convention, on physics, for one body at index `body` sitting on the z axis:
/// low-frequency heave excitation → +ρgS = C₃₃ (real, positive), low-frequency surge
/// excitation leads the elevation by +90° in exp(+iωt), and B_jj ≥ 0 everywhere (to the
/// BEM's noise where B → 0 at high frequency, kr > 5: the cylinder has B₃₃ = −4.8e-3 =
/// −1.7e-4 of the peak at 15.3 rad/s; bound 1e-3 of the peak).
fn assert_convention(d: &HydroData, body: usize, heave_tol: f64, omega_max: f64, name: &str) {
    let (h, s) = (idx(d, body, Mode::Heave), idx(d, body, Mode::Surge));
    let g3 = d.excitation[0][0][h];
    let c33 = d.hydrostatic_stiffness[(h, h)];
    println!(
        "{name}: omega {:.3}: Gamma3 = {g3:.6}, C33 = {c33:.6}, surge phase {:.3} deg",
        d.omega[0],
        d.excitation[0][0][s].arg().to_degrees()
    );
    assert!(
        (g3.re / c33 - 1.0).abs() < heave_tol,
        "{name}: {g3} vs {c33}"
    );
    assert!(g3.im.abs() < heave_tol * c33, "{name}: {g3}");
    let phase = d.excitation[0][0][s].arg().to_degrees();
    assert!((phase - 90.0).abs() < 2.0, "{name}: surge phase {phase}");
    // B ≥ 0 in the heave and surge of this body (the sign of B). Other DOFs of real files
    // can dip below zero where the BEM struggles (the RM3 spar's roll, B₁₀,₁₀ = −3.9e4 at
    // 2.04 rad/s, beside its thin plate): printed, not asserted.
    for i in [h, s] {
        let peak = d
            .radiation_damping
            .iter()
            .map(|m| m[(i, i)])
            .fold(0.0f64, f64::max);
        let low = d
            .radiation_damping
            .iter()
            .map(|m| m[(i, i)])
            .fold(0.0f64, f64::min);
        println!("{name}: DOF {i}: min B / peak B = {:.2e}", low / peak);
        for (k, m) in d.radiation_damping.iter().enumerate() {
            if d.omega[k] > omega_max {
                continue;
            }
            assert!(
                m[(i, i)] >= -1e-3 * peak,
                "{name}: B[{i}{i}] = {} at omega {}",
                m[(i, i)],
                d.omega[k]
            );
        }
    }
    let mut most_negative = (0.0f64, 0, 0.0);
    for (k, m) in d.radiation_damping.iter().enumerate() {
        for i in 0..d.n() {
            if m[(i, i)] < most_negative.0 {
                most_negative = (m[(i, i)], i, d.omega[k]);
            }
        }
    }
    println!("{name}: most negative diagonal B (any DOF): {most_negative:?}");
}

#[test]
fn capytaine_convention_holds_on_every_file() {
    // Lowest frequencies: kr = 0.08²·0.35/9.81 ≈ 2e-4 (cylinder), ω = 0.02 (RM3): the
    // heave force is hydrostatic to O(kr), 1e-3 here.
    // B ≥ 0 on the whole cylinder file (its lid removes the irregular frequencies); on the
    // RM3 (no lid) up to 2.1 rad/s (T ≥ 3 s), below the float's first irregular frequency
    // (ω² ≈ g (j₀₁/a) coth(j₀₁ d/a) with a = 10 m, d ≈ 2 m: ω ≈ 2.3 rad/s); above it the
    // file has B₁₁ = −11 % of the peak at 3.34 rad/s.
    assert_convention(
        &cylinder_classic(),
        0,
        1e-3,
        f64::INFINITY,
        "cylinder classic",
    );
    assert_convention(&rm3_capytaine(), 0, 1e-3, 2.1, "RM3 float");
    // The RM3 spar: Γ₉(0.02 rad/s) = 0.983 C₉₉ — 1.7 % off, the thin reaction plate again
    // (see rm3_capytaine_agrees_with_wamit_in_heave); bound 2 %.
    assert_convention(&rm3_capytaine(), 1, 2e-2, 2.1, "RM3 spar");
    // NetCDF-4: lowest ω = 1 rad/s, k = 0.10 /m, draught T = 0.63 m: the heave force is
    // hydrostatic only to O(kT) (e^{−kT} = 0.94; the file has Γ₃/C₃₃ = 0.913), bound 10 %;
    // the phase and B ≥ 0 are checked as for the others, and the values against the
    // classic file to 1e-4 (cylinder_netcdf4_agrees_with_the_classic_file…).
    assert_convention(&cylinder_nc4(), 0, 0.1, f64::INFINITY, "cylinder NetCDF-4");
}

/// Haskind (3.40) in heave of the axisymmetric cylinder in 50 m of water, over the band
/// where B is not negligible (B ≥ 1 % of its peak): Capytaine's radiation and diffraction
/// solutions on this mesh agree to 1.2 % of the peak (worst at ω = 3.56 rad/s, just above
/// the peak of B); bound 2 %.
#[test]
fn cylinder_haskind_in_heave() {
    let d = cylinder_classic().select_dofs(|x| x.mode == Mode::Heave);
    let peak = d
        .radiation_damping
        .iter()
        .map(|m| m[(0, 0)])
        .fold(0.0, f64::max);
    let band: Vec<f64> = d
        .omega
        .iter()
        .zip(&d.radiation_damping)
        .filter(|(_, b)| b[(0, 0)] > 0.01 * peak)
        .map(|(&w, _)| w)
        .collect();
    let r = haskind_check(&d, &band, &HeadingCoverage::Axisymmetric { heading: 0.0 }).unwrap();
    let (mut wk, mut wr) = (0, 0.0f64);
    for (k, &x) in r.residual[0].iter().enumerate() {
        if x.abs() > wr {
            (wk, wr) = (k, x.abs());
        }
    }
    println!(
        "cylinder Haskind heave, {} frequencies in [{:.2}, {:.2}]: worst {:.2e} at omega {:.2}",
        band.len(),
        band[0],
        band[band.len() - 1],
        r.worst,
        band[wk]
    );
    assert!(r.worst < 2e-2, "{}", r.worst);
}

/// RM3: Capytaine (its own meshes, deep water) against WAMIT v7.2 (data/rm3), heave over
/// T = 3–25 s. The float agrees: A₃₃ 1.8 %, B₃₃ 2.3 %, |F₃| 0.9 % of each peak — different
/// meshes and codes (WAMIT with irregular-frequency removal); bound 3 %. The spar does NOT
/// agree (A₉₉ +25 %, B₉₉ up to 2×, |F₉| +30 %): its reaction plate is a 30 m disc only 0.1 m
/// thick, which the thin-body limitation of Capytaine's default (indirect) method on that mesh
/// does not resolve; WAMIT's low-frequency A₉₉ = 9.0e6 kg is the thin-disc value ρD³/3 =
/// 9.0e6 kg, Capytaine's 11.6e6 kg is not. The spar numbers are printed, and the disc value
/// is asserted for WAMIT only, so that a regression in either reader still shows.
#[test]
fn rm3_capytaine_agrees_with_wamit_in_heave() {
    let c = rm3_capytaine();
    let w = read_wamit(&repo().join("data/rm3/rm3")).unwrap();
    assert_eq!(c.depth, Depth::Infinite);
    assert_eq!(c.bodies.len(), 2);
    assert_eq!(
        (c.bodies[0].name.as_str(), c.bodies[1].name.as_str()),
        ("rm3_float", "rm3_spar")
    );
    assert_eq!(c.n(), 12);
    use wec_hydro::Hydrodynamics;
    let band: Vec<f64> = c
        .omega
        .iter()
        .copied()
        .filter(|&x| (2.0 * PI / 25.0..=2.0 * PI / 3.0).contains(&x))
        .collect();
    for body in 0..2 {
        let (ic, iw) = (idx(&c, body, Mode::Heave), idx(&w, body, Mode::Heave));
        let mut worst = [0.0f64; 3];
        let mut peak = [0.0f64; 3];
        for &x in &band {
            let vals_c = [
                c.added_mass(x)[(ic, ic)],
                c.radiation_damping(x)[(ic, ic)],
                c.excitation(x, 0.0)[ic].norm(),
            ];
            let vals_w = [
                w.added_mass(x)[(iw, iw)],
                w.radiation_damping(x)[(iw, iw)],
                w.excitation(x, 0.0)[iw].norm(),
            ];
            for q in 0..3 {
                peak[q] = peak[q].max(vals_w[q].abs());
                worst[q] = worst[q].max((vals_c[q] - vals_w[q]).abs());
            }
        }
        let rel: Vec<f64> = (0..3).map(|q| worst[q] / peak[q]).collect();
        println!(
            "RM3 {} heave, Capytaine vs WAMIT, T = 3-25 s: A33 {:.2e}, B33 {:.2e}, |F3| {:.2e} of peak",
            c.bodies[body].name, rel[0], rel[1], rel[2]
        );
        if body == 0 {
            for (q, r) in rel.iter().enumerate() {
                assert!(*r < 0.03, "float quantity {q}: {r}");
            }
        }
    }
    // Thin disc of diameter D = 30 m: A = ρD³/3 (deeply submerged, low frequency).
    let disc = 1000.0 * 30f64.powi(3) / 3.0;
    let s = idx(&w, 1, Mode::Heave);
    let a = w.added_mass(0.3)[(s, s)];
    println!("WAMIT spar A99(0.3 rad/s) = {a:.4e} kg, thin disc {disc:.4e} kg");
    assert!((a / disc - 1.0).abs() < 0.02, "{a}");
}

#[test]
fn write_then_read_is_exact() {
    for d in [rm3_capytaine(), cylinder_nc4()] {
        let mut d = d;
        d.added_mass_infinite = Some(d.added_mass.last().unwrap() * 0.9);
        d.added_mass_zero = Some(d.added_mass[0].clone() * 1.1);
        let dir = std::env::temp_dir().join(format!("wec-nc-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("roundtrip.nc");
        write_capytaine_nc(&d, &path).unwrap();
        let back = read_capytaine_nc(&path).unwrap();
        std::fs::remove_file(&path).ok();
        assert_eq!(back.dofs, d.dofs);
        assert_eq!(
            back.bodies.iter().map(|b| &b.name).collect::<Vec<_>>(),
            d.bodies.iter().map(|b| &b.name).collect::<Vec<_>>()
        );
        assert_eq!(back.omega, d.omega);
        assert_eq!(back.headings, d.headings);
        assert_eq!(back.added_mass, d.added_mass);
        assert_eq!(back.radiation_damping, d.radiation_damping);
        assert_eq!(back.excitation, d.excitation);
        assert_eq!(back.added_mass_infinite, d.added_mass_infinite);
        assert_eq!(back.added_mass_zero, d.added_mass_zero);
        assert_eq!(back.hydrostatic_stiffness, d.hydrostatic_stiffness);
        assert_eq!(back.mass, d.mass);
        assert_eq!(
            (back.density, back.gravity, back.depth),
            (d.density, d.gravity, d.depth)
        );
    }
}

#[test]
fn wrong_format_and_missing_file_are_clear_errors() {
    let e = read_capytaine_nc(&repo().join("data/rm3/rm3.hst")).unwrap_err();
    assert!(matches!(e, HydroError::Parse { .. }), "{e}");
    assert!(e.to_string().contains("rm3.hst"), "{e}");
    let e = read_capytaine_nc(&repo().join("data/rm3/no-such.nc")).unwrap_err();
    assert!(matches!(e, HydroError::Io { .. }), "{e}");
    // A valid NetCDF file that is not a Capytaine dataset.
    let e = read_capytaine_nc_bytes(
        b"CDF\x01\0\0\0\0\0\0\0\0\0\0\0\0\0\0\0\0\0\0\0\0\0\0\0\0\0\0\0\0".to_vec(),
        "empty.nc",
    )
    .unwrap_err();
    assert!(e.to_string().contains("empty.nc"), "{e}");
}

/// Deterministic xorshift, so a failing input can be reproduced from the seed.
fn xorshift(state: &mut u64) -> u64 {
    *state ^= *state << 13;
    *state ^= *state >> 7;
    *state ^= *state << 17;
    *state
}

/// Mutated and truncated files: never a panic (the unguarded decoder is called), never an
/// unbounded allocation or hang. `WEC_FUZZ_CASES` raises the count (100 000 for the long
/// documented run; 1500 per seed file in CI).
#[test]
fn mutated_files_never_panic() {
    let cases: usize = std::env::var("WEC_FUZZ_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(1500);
    let small = {
        let mut d = rm3_capytaine();
        d.omega.truncate(4);
        d.added_mass.truncate(4);
        d.radiation_damping.truncate(4);
        d.excitation[0].truncate(4);
        capytaine_nc_bytes(&d).unwrap()
    };
    let nc4 = std::fs::read(repo().join("data/bem-formats/capytaine/cylinder_netcdf4.nc")).unwrap();
    for (seed_name, seed) in [("classic", small), ("netcdf4", nc4)] {
        let mut rng = 0x9E37_79B9_7F4A_7C15u64 ^ seed.len() as u64;
        let mut ok = 0;
        for case in 0..cases {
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
                    // Overwrite a 4- or 8-byte word with an extreme value (sizes, offsets).
                    let p = (xorshift(&mut rng) as usize) % (bytes.len() - 8);
                    let v = [u64::MAX, 0x7FFF_FFFF, 0xFFFF_FFFF, 1 << 40][case % 4];
                    let w = if case % 2 == 0 { 4 } else { 8 };
                    bytes[p..p + w].copy_from_slice(&v.to_be_bytes()[8 - w..]);
                }
                _ => {
                    let p = (xorshift(&mut rng) as usize) % bytes.len();
                    bytes[p] ^= 1 << (xorshift(&mut rng) % 8);
                }
            }
            let name = format!("{seed_name}-case{case}.nc");
            if read_capytaine_nc_bytes(bytes, &name).is_ok() {
                ok += 1;
            }
        }
        println!("{seed_name}: {cases} mutated files, {ok} still read (the mutation hit padding or a value)");
    }
}

/// Every Capytaine file of the shared data set (cubes and OSWEC: two bodies, ten headings,
/// 4 MB each, not copied into the repository). Run with
/// `WEC_SHARED_DATA=<dir of bem-formats and rm3> cargo test --release -p wec-hydro --test
/// formats_netcdf -- --ignored`.
#[test]
#[ignore = "needs the shared data set (WEC_SHARED_DATA)"]
fn every_shared_capytaine_file_reads() {
    let Some(dir) = std::env::var_os("WEC_SHARED_DATA").map(PathBuf::from) else {
        panic!("set WEC_SHARED_DATA to the folder holding bem-formats/ and rm3/");
    };
    for (rel, bodies, n, headings, heave_tol) in [
        (
            "bem-formats/cylinder/capytaine/outputs/cylinder_hydrodynamics.nc",
            1,
            6,
            1,
            1e-3,
        ),
        (
            "bem-formats/cylinder/capytaine/cylinder_netcdf4.nc",
            1,
            6,
            2,
            0.1,
        ),
        (
            "bem-formats/cubes/capytaine/outputs/cubes_hydrodynamics.nc",
            2,
            12,
            10,
            2e-2,
        ),
        (
            "bem-formats/oswec/capytaine/outputs/oswec_hydrodynamics.nc",
            2,
            12,
            10,
            2e-2,
        ),
        ("rm3/rm3_capytaine_hydrodynamics.nc", 2, 12, 1, 1e-3),
    ] {
        let d = read_capytaine_nc(&dir.join(rel)).unwrap_or_else(|e| panic!("{rel}: {e}"));
        println!(
            "{rel}: bodies {:?}, {} DOFs, {} omegas {:.3}..{:.3}, {} headings, depth {:?}; {}",
            d.bodies.iter().map(|b| &b.name).collect::<Vec<_>>(),
            d.n(),
            d.omega.len(),
            d.omega[0],
            d.omega[d.omega.len() - 1],
            d.headings.len(),
            d.depth,
            d.source
        );
        assert_eq!(
            (d.bodies.len(), d.n(), d.headings.len()),
            (bodies, n, headings)
        );
        assert_convention(&d, 0, heave_tol, 2.0, rel);
    }
}

/// The excitation parts read apart (`read_capytaine_nc_with`): Froude–Krylov plus
/// diffraction equals the stored total to rounding (Capytaine sums them in float64), the
/// parts are conjugated like the total (the heave FK force tends to +ρgS with zero phase at
/// low frequency, where diffraction vanishes), and a file our writer made, which keeps only
/// the total, names the missing variable.
#[test]
fn excitation_parts_read_apart_add_up_to_the_total() {
    use wec_hydro::formats::netcdf::read_capytaine_nc_with;
    use wec_hydro::wamit::ExcitationKind;
    let path = repo().join("data/bem-formats/capytaine/cylinder_hydrodynamics.nc");
    let total = read_capytaine_nc(&path).unwrap();
    let fk = read_capytaine_nc_with(&path, ExcitationKind::FroudeKrylov).unwrap();
    let sc = read_capytaine_nc_with(&path, ExcitationKind::Scattering).unwrap();
    assert_eq!(fk.omega, total.omega);
    let scale = total.excitation[0]
        .iter()
        .flat_map(|v| v.iter().map(|x| x.norm()))
        .fold(0.0, f64::max);
    for (w, t) in total.excitation[0].iter().enumerate() {
        let err = (t - &fk.excitation[0][w] - &sc.excitation[0][w])
            .iter()
            .map(|x| x.norm())
            .fold(0.0, f64::max);
        assert!(err <= 1e-12 * scale, "omega {}: {err}", total.omega[w]);
    }
    let h = idx(&total, 0, Mode::Heave);
    let c33 = total.hydrostatic_stiffness[(h, h)];
    let f3 = fk.excitation[0][0][h];
    assert!(
        (f3.re - c33).abs() < 0.05 * c33 && f3.im.abs() < 0.05 * c33,
        "{f3} vs {c33}"
    );
    assert!(sc.excitation[0][0][h].norm() < 0.05 * c33);

    let dir = std::env::temp_dir().join(format!("wec-nc-parts-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let ours = dir.join("total_only.nc");
    write_capytaine_nc(&total, &ours).unwrap();
    let err = read_capytaine_nc_with(&ours, ExcitationKind::Scattering).unwrap_err();
    assert!(err.to_string().contains("diffraction_force"), "{err}");
    std::fs::remove_dir_all(&dir).ok();
}
