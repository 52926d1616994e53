//! The §3.7 hydraulic PTO under the limits of optimal control (issue 16, Build 3): its force
//! is set by the accumulators' pressures, so its "optimal control" is the best latching
//! factor R and machine parameter G (`wec_case::structured::best_hydraulic`), bounded by the
//! constrained optimum of the same limits (pseudo-spectral, `ControlProblem`). Hemisphere
//! a = 5 m, regular wave A = 0.667 m, T = 9 s (the chapter's §3.7.6 case; bound 315 kW).

use wec_case::structured::best_hydraulic;
use wec_freq::control::{ControlOptions, ControlProblem, PtoLimits};
use wec_freq::Device;
use wec_hydro::Hemisphere;
use wec_time::hydraulic::{GSearch, HydraulicConfig, ThermalOptions};
use wec_time::{
    Averaging, MemoryFunctions, MemoryOptions, Simulation, SimulationConfig, WaveInput,
};
use wec_waves::components::WaveComponents;

#[test]
fn hydraulic_best_parameters_under_a_stroke_limit_are_bounded_by_the_optimum() {
    let h = Hemisphere::new(5.0, 1025.0, 9.81).unwrap();
    let mem = MemoryFunctions::compute(&h, &MemoryOptions::default()).unwrap();
    let w = std::f64::consts::TAU / 9.0;
    let a = 0.667;
    let wave = WaveInput::regular(a, w, 0.0);
    let dt = 0.1;
    let cfg = SimulationConfig {
        dt,
        duration: 900.0,
        averaging: Averaging::From(300.0),
        record_every: (300.0 / dt) as usize,
        ..Default::default()
    };
    let sim = Simulation::with_memory(&h, &mem, &wave, &cfg).unwrap();
    let base = HydraulicConfig::chapter_3_7_6(1e-6, 1.0, 3.45).unwrap();
    let search = GSearch {
        g_lo: 0.3e-6,
        g_hi: 30e-6,
        rel_tol: 1e-2,
    };
    let dev = Device::single(&h, 0.0, 0.0);
    let sea = WaveComponents::regular(a, w, 0.0);
    let rs = [1.0, 4.0, 16.0];
    for (name, lim) in [
        ("no limit", PtoLimits::default()),
        (
            "stroke 1 m",
            PtoLimits {
                max_stroke: Some(1.0),
                ..Default::default()
            },
        ),
    ] {
        let opt = ControlProblem::new(
            &dev,
            &sea,
            &ControlOptions {
                harmonics: Some(20),
                limits: lim.clone(),
                ..Default::default()
            },
        )
        .unwrap()
        .solve()
        .unwrap()
        .power_mechanical;
        let t = std::time::Instant::now();
        let best = best_hydraulic(
            &sim,
            &base,
            &lim,
            &rs,
            &search,
            &ThermalOptions::default(),
            opt,
        )
        .unwrap();
        for b in best.iter().flatten() {
            eprintln!(
                "{name}: R = {}, G = {:.3e} s/kg: P = {:.2} kW ({:.3} of the optimum {:.2} kW), \
                 max |x| = {:.3} m, R Sc p1max = {:.3e} N, held {:.3}, {} evaluations",
                b.latching_r,
                b.control_g,
                b.summary.mean_power / 1e3,
                b.summary.mean_power / opt,
                opt / 1e3,
                b.summary.max_displacement,
                b.force_bound_n,
                b.summary.held_fraction,
                b.evaluations
            );
            assert!(b.summary.mean_power <= opt * (1.0 + 1e-3));
            if let Some(s) = lim.max_stroke {
                assert!(b.summary.max_displacement <= s);
            }
        }
        eprintln!("{name}: {:.1} s", t.elapsed().as_secs_f64());
    }
}
