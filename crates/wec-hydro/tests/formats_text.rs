//! The text readers (NEMOH v2.3, v3.0.2, AQWA, WAMIT via the dispatcher) on real files of the
//! same cylinder (r = 0.35 m, draught 0.63 m, depth 3 m; data/bem-formats/README.md):
//! each reader's sign and time convention proved on physics, and the codes against each other.

use std::f64::consts::PI;
use std::path::{Path, PathBuf};

use wec_hydro::checks::{haskind_check, HeadingCoverage};
use wec_hydro::formats::{detect, read, read_checked, Format, ReadOptions};
use wec_hydro::{HydroData, Hydrodynamics};

fn data(p: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../data/bem-formats")
        .join(p)
}

fn load(p: &str) -> HydroData {
    read(&data(p), &ReadOptions::default()).unwrap_or_else(|e| panic!("{p}: {e}"))
}

const CYLINDERS: [&str; 4] = [
    "cylinder/wamit/cyl.out",
    "cylinder/nemoh-v2.3",
    "cylinder/nemoh-v3.0.2/Nemoh.cal",
    "cylinder/aqwa/cylinder.AH1",
];

#[test]
fn formats_are_detected() {
    assert_eq!(
        detect(&data("cylinder/wamit/cyl.out")).unwrap(),
        Format::Wamit
    );
    assert_eq!(
        detect(&data("cylinder/wamit/cyl.1")).unwrap(),
        Format::Wamit
    );
    assert_eq!(detect(&data("cylinder/wamit/cyl")).unwrap(), Format::Wamit);
    assert_eq!(detect(&data("cylinder/nemoh-v2.3")).unwrap(), Format::Nemoh);
    assert_eq!(
        detect(&data("cylinder/nemoh-v3.0.2/Nemoh.cal")).unwrap(),
        Format::Nemoh
    );
    assert_eq!(
        detect(&data("cylinder/aqwa/cylinder.AH1")).unwrap(),
        Format::Aqwa
    );
    let e = detect(&data("cylinder")).unwrap_err().to_string();
    assert!(e.contains("without Nemoh.cal"), "{e}");
    let e = detect(&data("nothing-here")).unwrap_err().to_string();
    assert!(e.contains("nothing-here"), "{e}");
}

/// Waterplane area of the cylinder, πr², r = 0.35 m.
const S: f64 = PI * 0.35 * 0.35;

#[test]
fn low_frequency_heave_excitation_is_rho_g_s_in_phase() {
    // ω → 0: the wave is a slow rise of the level; the force is the hydrostatic ρgS·η, in
    // phase with the elevation. Magnitude within 0.5 % at ω = 0.04 rad/s (kh ~ 0.02).
    for p in CYLINDERS {
        let d = load(p);
        let h = d.nearest_heading(0.0);
        let e = d.excitation[h][0][2];
        let rgs = d.density * d.gravity * S;
        assert!(d.omega[0] < 0.05, "{p}: first omega {}", d.omega[0]);
        assert!(
            (e.norm() / rgs - 1.0).abs() < 5e-3,
            "{p}: |F3| {} vs rho g S {rgs}",
            e.norm()
        );
        assert!(e.arg().abs() < 1e-3, "{p}: heave phase {}", e.arg());
    }
}

#[test]
fn surge_excitation_leads_the_elevation_by_a_quarter_period() {
    // Long waves: F1 = ρV(1 + C_a)·(fluid acceleration) + FK; the acceleration of
    // η = Re(e^{iωt}) leads η by π/2 in the exp(+iωt) convention. A wrong time convention
    // gives −π/2.
    for p in CYLINDERS {
        let d = load(p);
        let h = d.nearest_heading(0.0);
        let k = d.omega.iter().position(|&w| w >= 0.5).unwrap();
        let e = d.excitation[h][k][0];
        assert!(
            (e.arg() - PI / 2.0).abs() < 0.01,
            "{p}: surge phase {} at omega = {}",
            e.arg(),
            d.omega[k]
        );
    }
}

#[test]
fn haskind_heave_and_positive_damping_below_the_irregular_frequencies() {
    // Axisymmetric body, finite depth: B33 = ωk|Γ3|²/(2ρg²D(kh)) (3.40), a consistency test
    // of each code's radiation and diffraction solutions on one mesh, below the first
    // irregular frequency (~8 rad/s for this cylinder): 0.3–6 rad/s. Measured worst
    // residuals (relative to the peak B33): WAMIT 0.23 %, AQWA 0.85 %, NEMOH 3.0.2 1.3 %,
    // NEMOH 2.3 3.3 % (at 4.6 rad/s); the bound 5 % is above all four, and a time-convention
    // or ρ/g error would be O(1).
    for p in CYLINDERS {
        let d = load(p);
        let w: Vec<f64> = d
            .omega
            .iter()
            .copied()
            .filter(|&w| (0.3..=6.0).contains(&w))
            .collect();
        let heave = d.select_dofs(|x| x.mode == wec_hydro::Mode::Heave);
        let r = haskind_check(&heave, &w, &HeadingCoverage::Axisymmetric { heading: 0.0 }).unwrap();
        let k = (0..w.len())
            .max_by(|&a, &b| r.residual[0][a].abs().total_cmp(&r.residual[0][b].abs()))
            .unwrap();
        eprintln!("{p}: Haskind worst {:.4} at omega = {}", r.worst, w[k]);
        assert!(
            r.worst < 0.05,
            "{p}: Haskind worst {} at omega = {}",
            r.worst,
            w[k]
        );
        for &x in &w {
            let b = d.radiation_damping(x);
            for i in 0..3 {
                assert!(
                    b[(i, i)] >= -1e-6 * b[(2, 2)].abs().max(1.0),
                    "{p}: B{i}{i} = {} at {x}",
                    b[(i, i)]
                );
            }
        }
    }
}

/// Complex excitation and A, B of every code (NEMOH 2.3, 3.0.2, AQWA, Capytaine) against
/// WAMIT's, per unit density (AQWA used ρ = 1025, g = 9.807; the others 1000, 9.81), at
/// frequencies away from irregular ones.
#[test]
fn the_codes_agree_on_the_cylinder() {
    let wamit = load("cylinder/wamit/cyl.out");
    // Tolerance from the mesh differences: NEMOH and Capytaine use the same low-order mesh
    // (cylinder.dat), AQWA its own, WAMIT its geometry file cyl.gdf. The three low-order codes
    // agree with each other within ~1 % (2 % in B33 near 6 rad/s) and all sit 3–4.3 % above
    // WAMIT in B11, 2–2.6 % in A11 (measured, 1–6 rad/s; table in docs/validation.md). 5 %
    // covers that spread without hiding a factor (ρ, ω, 2π) or a convention error (O(1)).
    let tol = 0.05;
    // Capytaine's run is at depth 50 m, the others at 3 m: compare it where both depths are
    // deep water for the waves (kh > 3 at 3 m from ω ≈ 3.2 rad/s; tanh(kh) > 0.995).
    let mut sets: Vec<(&str, Vec<f64>)> = CYLINDERS[1..]
        .iter()
        .map(|&p| (p, vec![0.5, 1.0, 2.0, 3.0, 5.0]))
        .collect();
    sets.push((
        "capytaine/cylinder_hydrodynamics.nc",
        vec![3.5, 4.0, 5.0, 6.0],
    ));
    for (p, omegas) in &sets {
        let d = load(p);
        let rho = d.density / wamit.density;
        let g = d.gravity / wamit.gravity;
        for &w in omegas {
            let (a, b) = (d.added_mass(w) / rho, d.radiation_damping(w) / rho);
            let (aw, bw) = (wamit.added_mass(w), wamit.radiation_damping(w));
            for (i, j) in [(0, 0), (2, 2), (4, 4), (0, 4)] {
                let sc = aw[(i, j)].abs();
                assert!(
                    (a[(i, j)] - aw[(i, j)]).abs() < tol * sc,
                    "{p}: A{}{} {} vs WAMIT {} at {w}",
                    i + 1,
                    j + 1,
                    a[(i, j)],
                    aw[(i, j)]
                );
            }
            for i in [0, 2] {
                let sc = bw[(i, i)].abs().max(0.05 * bw[(2, 2)].abs());
                assert!(
                    (b[(i, i)] - bw[(i, i)]).abs() < tol * sc,
                    "{p}: B{}{} {} vs WAMIT {} at {w}",
                    i + 1,
                    i + 1,
                    b[(i, i)],
                    bw[(i, i)]
                );
            }
            let e = d.excitation(w, 0.0).map(|c| c / (rho * g));
            let ew = wamit.excitation(w, 0.0);
            for i in [0, 2, 4] {
                assert!(
                    (e[i] - ew[i]).norm() < tol * ew[i].norm(),
                    "{p}: F{} {} vs WAMIT {} at {w}",
                    i + 1,
                    e[i],
                    ew[i]
                );
            }
        }
    }
}

#[test]
fn nemoh_reads_bodies_points_and_hydrostatics() {
    let d = load("cylinder/nemoh-v3.0.2");
    assert_eq!(d.n(), 6);
    assert_eq!(d.bodies[0].name, "cylinder");
    assert_eq!(d.depth, wec_waves::Depth::Finite(3.0));
    assert!((d.hydrostatic_stiffness[(2, 2)] - 3764.562).abs() < 1e-3);
    assert!((d.bodies[0].volume.unwrap() - 0.2417605).abs() < 1e-9);
    assert_eq!(d.bodies[0].centre_of_buoyancy.unwrap()[2], -0.315);
    assert!((d.mass[(2, 2)] - 241.7605).abs() < 1e-9, "v3 'Mass' line");
    assert_eq!(d.mass[(4, 4)], 0.0, "NEMOH has no inertia");
    assert_eq!(d.omega.len(), 525);
}

#[test]
fn aqwa_reads_limits_and_drops_the_repeated_heading() {
    let d = load("cylinder/aqwa/cylinder.AH1");
    assert_eq!(d.headings.len(), 2, "-180 and 180 are one heading");
    assert_eq!(d.density, 1025.0);
    let ainf = d.added_mass_infinite.as_ref().unwrap();
    let a0 = d.added_mass_zero.as_ref().unwrap();
    assert!((ainf[(2, 2)] - 85.189).abs() < 1e-9);
    assert!((a0[(2, 2)] - 149.07).abs() < 1e-9);
    // The table ends (10.5 rad/s) near its high-frequency limit.
    let last = d.added_mass.last().unwrap()[(2, 2)];
    assert!(
        (last - ainf[(2, 2)]).abs() < 0.1 * ainf[(2, 2)],
        "A33({}) = {last}",
        d.omega.last().unwrap()
    );
}

fn copy_dir(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for e in std::fs::read_dir(from).unwrap() {
        let e = e.unwrap();
        let t = to.join(e.file_name());
        if e.path().is_dir() {
            copy_dir(&e.path(), &t);
        } else {
            std::fs::copy(e.path(), t).unwrap();
        }
    }
}

#[test]
fn flipped_damping_is_refused_unless_forced() {
    // A NEMOH directory whose heave damping has the wrong sign at every frequency.
    let tmp = std::env::temp_dir().join(format!("wec-nemoh-flip-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&tmp);
    copy_dir(&data("cylinder/nemoh-v2.3"), &tmp);
    let rc = tmp.join("Results/RadiationCoefficients.tec");
    let text = std::fs::read_to_string(&rc).unwrap();
    let mut zone = 0;
    let out: Vec<String> = text
        .lines()
        .map(|l| {
            if l.starts_with("Zone") {
                zone += 1;
                return l.to_string();
            }
            let mut t: Vec<String> = l.split_whitespace().map(String::from).collect();
            if zone == 3 && t.len() == 13 {
                // B33 is column 1 + 2·2 + 1 = 6 (0-based) of the heave zone.
                let v: f64 = t[6].parse().unwrap();
                t[6] = format!("{:.7E}", -v.abs() - 1.0);
                return t.join(" ");
            }
            l.to_string()
        })
        .collect();
    std::fs::write(&rc, out.join("\n")).unwrap();
    let e = read(&tmp, &ReadOptions::default()).unwrap_err().to_string();
    assert!(
        e.contains("negative radiation damping in heave") && e.contains("--force"),
        "{e}"
    );
    let (d, report) = read_checked(
        &tmp,
        &ReadOptions {
            force: true,
            ..Default::default()
        },
    )
    .unwrap();
    assert!(d.radiation_damping[10][(2, 2)] < 0.0);
    assert_eq!(report.refusals.len(), 1);
    std::fs::remove_dir_all(&tmp).unwrap();
}

#[test]
fn real_files_pass_the_import_checks_with_warnings_only() {
    for p in CYLINDERS {
        let (_, r) = read_checked(&data(p), &ReadOptions::default()).unwrap();
        assert!(r.refusals.is_empty(), "{p}: {:?}", r.refusals);
        let h = &r.details["haskind"];
        assert!(h["per_dof"]["heave"].as_f64().unwrap() < 0.5, "{p}: {h}");
    }
}

/// Largest |x − y| / scale over paired values, scale = the largest |y| of the set.
fn worst_rel(x: &[f64], y: &[f64]) -> f64 {
    let sc = y.iter().fold(0.0f64, |a, v| a.max(v.abs())).max(1e-300);
    x.iter()
        .zip(y)
        .map(|(a, b)| (a - b).abs() / sc)
        .fold(0.0, f64::max)
}

#[test]
fn wamit_writer_round_trip_to_the_files_precision() {
    // NEMOH 3.0.2 data (6 DOFs, no A(∞)) and AQWA (ρ = 1025, A(0), A(∞), two headings):
    // write WAMIT .1/.3/.hst/.mmx/.out, read back with the same ρ. WAMIT prints 7
    // significant digits (half an ulp: 5e-7 relative); B = B̄ρω also carries the rounding of
    // the printed period, so B agrees to 1e-6 of the table's largest value, the rest to 5e-7.
    let tmp = std::env::temp_dir().join(format!("wec-wamit-write-{}", std::process::id()));
    std::fs::create_dir_all(&tmp).unwrap();
    for p in ["cylinder/nemoh-v3.0.2", "cylinder/aqwa/cylinder.AH1"] {
        let d = load(p);
        let prefix = tmp.join("cyl");
        wec_hydro::formats::write(&d, &prefix.with_extension("out"), Format::Wamit).unwrap();
        let opts = ReadOptions {
            density: Some(d.density),
            gravity: Some(d.gravity),
            ..Default::default()
        };
        let back =
            wec_hydro::formats::read_unchecked(&prefix.with_extension("out"), &opts).unwrap();
        assert_eq!(back.n(), d.n());
        assert_eq!(back.headings.len(), d.headings.len());
        assert_eq!(back.depth, d.depth);
        let w = worst_rel(&back.omega, &d.omega);
        assert!(w < 5e-7, "{p}: omega {w}");
        let flat = |m: &[nalgebra::DMatrix<f64>]| {
            m.iter().flat_map(|x| x.iter().copied()).collect::<Vec<_>>()
        };
        for (name, x, y) in [
            ("A", flat(&back.added_mass), flat(&d.added_mass)),
            (
                "B",
                flat(&back.radiation_damping),
                flat(&d.radiation_damping),
            ),
            (
                "C",
                back.hydrostatic_stiffness.iter().copied().collect(),
                d.hydrostatic_stiffness.iter().copied().collect(),
            ),
            (
                "M",
                back.mass.iter().copied().collect(),
                d.mass.iter().copied().collect(),
            ),
        ] {
            let r = worst_rel(&x, &y);
            let tol = if name == "B" { 1e-6 } else { 5e-7 };
            assert!(r < tol, "{p}: {name} round trip {r}");
        }
        let ex = |d: &HydroData| {
            d.excitation
                .iter()
                .flatten()
                .flat_map(|v| v.iter().flat_map(|c| [c.re, c.im]))
                .collect::<Vec<_>>()
        };
        let r = worst_rel(&ex(&back), &ex(&d));
        assert!(r < 5e-7, "{p}: excitation round trip {r}");
        assert_eq!(
            back.added_mass_infinite.is_some(),
            d.added_mass_infinite.is_some()
        );
        if let (Some(a), Some(b)) = (&back.added_mass_infinite, &d.added_mass_infinite) {
            let r = worst_rel(
                &a.iter().copied().collect::<Vec<_>>(),
                &b.iter().copied().collect::<Vec<_>>(),
            );
            assert!(r < 5e-7, "{p}: A(inf) {r}");
        }
        assert_eq!(back.bodies[0].name, d.bodies[0].name);
        let v = (back.bodies[0].volume.unwrap() / d.bodies[0].volume.unwrap() - 1.0).abs();
        assert!(v < 1e-5, "{p}: volume {v}");
    }
    std::fs::remove_dir_all(&tmp).unwrap();
}
