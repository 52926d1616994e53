//! The time-domain part of BEMIO files (`wec_time::bemio`): our radiation IRF of the OES
//! sphere against the IRF WEC-Sim's BEMIO stored in the same file, the state-space
//! realisation against the fitted memory function, the excitation IRF transformed back to
//! Γ(ω), and a full BEMIO file written and read back.

use std::path::{Path, PathBuf};

use nalgebra::DVector;
use num_complex::Complex64;
use wec_hydro::formats::bemio::{read_bemio_h5, read_bemio_radiation_irf};
use wec_hydro::{HydroData, Mode};
use wec_time::bemio::{bemio_time_domain, excitation_irf, write_bemio_h5, BemioOptions};

fn sphere_path() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../data/bem-formats/bemio/sphere.h5")
}
fn heave(d: &HydroData) -> HydroData {
    d.select_dofs(|x| x.mode == Mode::Heave)
}

/// g₃₃(t) from our memory functions (Filon quadrature of (3.51), power-law tail beyond
/// 12 rad/s) against BEMIO's `radiation_damping/impulse_response_fun/K` (trapezoidal on an
/// interpolated grid, cut at the last frequency), both from the same B₃₃(ω): they agree to
/// 2.9e-4 of the peak of g (at t = 3 s); bound 1e-3. The difference is quadrature and tail.
#[test]
fn sphere_radiation_irf_matches_bemio() {
    let d = read_bemio_h5(&sphere_path()).unwrap();
    let (t_b, k_b) = read_bemio_radiation_irf(&sphere_path())
        .unwrap()
        .expect("IRF in file");
    let (_, td) = bemio_time_domain(
        &heave(&d),
        &BemioOptions {
            fit: None,
            ..Default::default()
        },
    )
    .unwrap();
    let dt = td.radiation_time[1];
    let peak = k_b.iter().map(|m| m[(2, 2)].abs()).fold(0.0, f64::max);
    let mut worst = (0.0f64, 0.0);
    for (s, &t) in t_b.iter().enumerate() {
        if t > 40.0 {
            break;
        }
        let k = (t / dt).round() as usize;
        if (k as f64 * dt - t).abs() > 1e-9 || k >= td.radiation_time.len() {
            continue;
        }
        let diff = (td.radiation_irf[k][(0, 0)] - k_b[s][(2, 2)]).abs() / peak;
        if diff > worst.0 {
            worst = (diff, t);
        }
    }
    println!(
        "sphere g33 vs BEMIO's K33 (t <= 40 s): worst {:.2e} of the peak at t = {:.2} s",
        worst.0, worst.1
    );
    assert!(worst.0 < 1e-3, "{worst:?}");
}

/// The block-diagonal realisation reproduces each pair's fitted memory function:
/// `C e^{At} B = Σ r_k e^{p_k t}` to round-off, and its R² against g is near 1.
#[test]
fn state_space_realisation_is_the_fit() {
    let d = heave(&read_bemio_h5(&sphere_path()).unwrap());
    let mem = wec_time::MemoryFunctions::compute(&d, &Default::default()).unwrap();
    let fit = wec_time::StateSpaceRadiation::fit(&mem, &Default::default()).unwrap();
    let (_, td) = bemio_time_domain(&d, &BemioOptions::default()).unwrap();
    let p = td.state_space.as_ref().unwrap()[0][0].as_ref().unwrap();
    println!(
        "sphere heave: order {}, R2 {:.6}, converged {}",
        p.a.nrows(),
        p.r2,
        p.converged
    );
    assert!(p.r2 > 0.999, "{}", p.r2);
    for &t in &[0.0, 0.5, 1.3, 4.0, 10.0] {
        let e = (p.a.clone() * t).exp();
        let y = (p.c.transpose() * e * &p.b)[(0, 0)];
        let want = fit.fits[0].memory(t);
        assert!(
            (y - want).abs() <= 1e-9 * want.abs().max(1.0),
            "t = {t}: {y} vs {want}"
        );
    }
}

/// The excitation IRF transformed back, `∫ f(t) e^{−iωt} dt` over [−T, T], returns Γ(ω) at
/// mid-band frequencies to 1.0e-3 of max |Γ| (trapezoidal rules both ways, the window
/// truncation); bound 5e-3: the definition and the sign of the phase (our exp(+iωt)) are
/// consistent.
#[test]
fn excitation_irf_transforms_back_to_the_excitation() {
    let d = heave(&read_bemio_h5(&sphere_path()).unwrap());
    let dt = 0.02;
    let m = (60.0 / dt) as i64;
    let times: Vec<f64> = (-m..=m).map(|k| k as f64 * dt).collect();
    let f = excitation_irf(&d, &times);
    let gmax = d.excitation[0]
        .iter()
        .map(|v| v[0].norm())
        .fold(0.0, f64::max);
    let mut worst = 0.0f64;
    for &w in &[0.5, 1.0, 1.5, 2.0, 3.0] {
        let k = d.omega.iter().position(|&x| (x - w).abs() < 1e-3).unwrap();
        let mut g = Complex64::new(0.0, 0.0);
        for (s, &t) in times.iter().enumerate() {
            let wt = if s == 0 || s == times.len() - 1 {
                0.5
            } else {
                1.0
            };
            g += Complex64::from_polar(wt * dt * f[0][s][0], -d.omega[k] * t);
        }
        worst = worst.max((g - d.excitation[0][k][0]).norm() / gmax);
    }
    println!("excitation IRF back-transform: worst {worst:.2e} of max |Gamma|");
    assert!(worst < 5e-3, "{worst}");
}

/// A full file: coefficients, radiation IRF, state space and excitation IRF; read back,
/// the coefficients are unchanged and the IRF in the file is ours.
#[test]
fn full_bemio_file_round_trip() {
    let d = read_bemio_h5(&sphere_path()).unwrap();
    let dir = std::env::temp_dir().join(format!("wec-time-h5-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("sphere-wec.h5");
    write_bemio_h5(&d, &path, &BemioOptions::default()).unwrap();
    let back = read_bemio_h5(&path).unwrap();
    let (t, k) = read_bemio_radiation_irf(&path).unwrap().unwrap();
    std::fs::remove_file(&path).ok();
    assert_eq!(back.omega, d.omega);
    let rel = |a: f64, b: f64| (a - b).abs() <= 4.0 * f64::EPSILON * a.abs().max(b.abs());
    assert!(rel(back.added_mass[10][(2, 2)], d.added_mass[10][(2, 2)]));
    let (_, td) = bemio_time_domain(
        &d,
        &BemioOptions {
            fit: None,
            ..Default::default()
        },
    )
    .unwrap();
    assert_eq!(t, td.radiation_time);
    for s in [0, 10, 100] {
        assert!(rel(k[s][(2, 2)], td.radiation_irf[s][(2, 2)]));
    }
    let v: DVector<f64> = td.excitation_irf[0][td.excitation_time.len() / 2].clone();
    assert_eq!(v.len(), 6);
}
