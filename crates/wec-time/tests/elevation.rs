//! Wave input by a recorded elevation (MODEL.md §11): the excitation impulse response route
//! (11.2)–(11.3) and the Fourier route (11.1) against the spectral route, on a synthetic
//! record made from seeded components.

use wec_hydro::Hemisphere;
use wec_time::{
    Averaging, ExcitationKernel, LinearPto, MemoryFunctions, MemoryOptions, Simulation,
    SimulationConfig, SimulationResult, WaveInput,
};
use wec_waves::components::{discretise, Discretisation};
use wec_waves::elevation::ElevationRecord;
use wec_waves::spectrum::PiersonMoskowitz;

fn max_abs(v: &[f64]) -> f64 {
    v.iter().fold(0.0f64, |a, x| a.max(x.abs()))
}

fn max_diff(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()))
}

/// The hemisphere (a = 5 m) with a damper in a Pierson–Moskowitz sea (Hs = 2 m, Te = 9 s,
/// 215 components on the grid k·2π/600 s, seed 7). The record: 6000 samples at 0.1 s from
/// t = −100 s (so it holds the kernel's ±60 s around the whole 400-s run).
#[test]
fn recorded_elevation_both_routes_match_the_spectral_route() {
    let hemi = Hemisphere::new(5.0, 1025.0, 9.81).unwrap();
    let (h, n_rec, t0) = (0.1, 6000, -100.0);
    let dw = std::f64::consts::TAU / (h * n_rec as f64);
    let pm = PiersonMoskowitz::new(2.0, 9.0).unwrap();
    let d = Discretisation::new(24.0 * dw, dw, 215).unwrap();
    let waves = discretise(&pm, &d, 7);
    let record = ElevationRecord::from_components(&waves, t0, h, n_rec).unwrap();

    let omega_cut = 4.0;
    let kernel = ExcitationKernel::compute(&hemi, 0.0, h, 60.0, omega_cut).unwrap();
    eprintln!(
        "kernel: ±{} s, ω_c = {omega_cut} rad/s, tail |K(±L)|/max|K| = {:.2e}",
        kernel.half_width(),
        kernel.tail()
    );
    let by_kernel = kernel.excite(&record).unwrap();
    let fourier = record.fourier_components(Some(omega_cut)).unwrap();
    assert!(fourier.dropped_variance < 1e-20);
    let by_fourier = WaveInput::Components(fourier.components);
    let spectral = WaveInput::Components(waves.clone());

    let mem = MemoryFunctions::compute(&hemi, &MemoryOptions::default()).unwrap();
    let cfg = SimulationConfig {
        duration: 400.0,
        averaging: Averaging::From(100.0),
        ..Default::default()
    };
    let pto = LinearPto::single(2.0e5, 0.0).unwrap();
    let run = |w: &WaveInput| -> SimulationResult {
        Simulation::with_memory(&hemi, &mem, w, &cfg)
            .unwrap()
            .run(&pto)
            .unwrap()
    };
    let (rs, rf, rk) = (run(&spectral), run(&by_fourier), run(&by_kernel));
    let fe_scale = max_abs(&rs.series.excitation[0]);
    let x_scale = max_abs(&rs.series.position[0]);
    let fe_f = max_diff(&rf.series.excitation[0], &rs.series.excitation[0]) / fe_scale;
    let fe_k = max_diff(&rk.series.excitation[0], &rs.series.excitation[0]) / fe_scale;
    let x_f = max_diff(&rf.series.position[0], &rs.series.position[0]) / x_scale;
    let x_k = max_diff(&rk.series.position[0], &rs.series.position[0]) / x_scale;
    let p = rs.summary.mean_pto_power;
    let p_f = rf.summary.mean_pto_power / p - 1.0;
    let p_k = rk.summary.mean_pto_power / p - 1.0;
    eprintln!(
        "spectral: P = {:.4} kW, max|f_e| = {fe_scale:.4e} N, max|x| = {x_scale:.4} m",
        p / 1e3
    );
    eprintln!("Fourier route: excitation {fe_f:.2e}, motion {x_f:.2e}, power {p_f:+.2e}");
    eprintln!("kernel route:  excitation {fe_k:.2e}, motion {x_k:.2e}, power {p_k:+.2e}");
    // Fourier: the record's components are the seeded ones (periodic record): rounding only.
    assert!(fe_f < 1e-9 && x_f < 1e-9 && p_f.abs() < 1e-9);
    // Kernel: truncation at ±60 s (the kernel's end value is the indicator; the discrete
    // convolution itself is exact for the band-limited pair) and the ω quadrature.
    let tol = kernel.tail();
    assert!(tol < 1e-3, "kernel window too short: tail {tol}");
    assert!(
        fe_k < tol && x_k < tol && p_k.abs() < tol,
        "{fe_k} {x_k} {p_k}"
    );
}

#[test]
fn recorded_excitation_refusals() {
    let hemi = Hemisphere::new(5.0, 1025.0, 9.81).unwrap();
    let kernel = ExcitationKernel::compute(&hemi, 0.0, 0.1, 20.0, 3.0).unwrap();
    let wave = wec_waves::components::WaveComponents::regular(1.0, 0.7, 0.0);
    // A record at another step.
    let r2 = ElevationRecord::from_components(&wave, 0.0, 0.2, 100).unwrap();
    let e = kernel.excite(&r2).unwrap_err().to_string();
    assert!(e.contains("elevation record step = 0.2"), "{e}");
    // A run longer than the record.
    let r = ElevationRecord::from_components(&wave, 0.0, 0.1, 1000).unwrap();
    let w = kernel.excite(&r).unwrap();
    let mem = MemoryFunctions::compute(&hemi, &MemoryOptions::default()).unwrap();
    let cfg = SimulationConfig {
        duration: 200.0,
        ..Default::default()
    };
    let e = Simulation::with_memory(&hemi, &mem, &w, &cfg)
        .unwrap_err()
        .to_string();
    assert!(e.contains("duration = 200") && e.contains("99.9"), "{e}");
    // Cut-off above the Nyquist frequency or the data.
    assert!(ExcitationKernel::compute(&hemi, 0.0, 1.0, 20.0, 4.0).is_err());
}
