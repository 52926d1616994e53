//! Time-domain replay of frequency-domain optimal controls (issue 16): the optimal PTO force
//! of `wec_freq::control`, played open loop through the Cummins solver (3.52) with radiation
//! memory, reproduces the frequency-domain mean power within 1 % and the motion's extremes.
//! Hemisphere a = 5 m, T = 9 s, A = 1 m (Ex. 3.1), and a periodic Pierson–Moskowitz sea.

use wec_freq::control::{ControlOptions, ControlProblem, PtoLimits};
use wec_freq::Device;
use wec_hydro::Hemisphere;
use wec_time::{
    Averaging, MemoryFunctions, MemoryOptions, PrescribedForcePto, Simulation, SimulationConfig,
    WaveInput,
};
use wec_waves::components::{discretise, Discretisation, WaveComponents};
use wec_waves::spectrum::PiersonMoskowitz;

fn replay(
    h: &Hemisphere,
    mem: &MemoryFunctions,
    sea: &WaveComponents,
    limits: PtoLimits,
    cfg: &SimulationConfig,
) -> (f64, f64, f64, f64) {
    let dev = Device::single(h, 0.0, 0.0);
    let pr = ControlProblem::new(
        &dev,
        sea,
        &ControlOptions {
            limits,
            ..Default::default()
        },
    )
    .unwrap();
    let s = pr.solve().unwrap();
    let pto = PrescribedForcePto::from_control(&s, pr.pto_directions(), cfg.ramp).unwrap();
    let wave = WaveInput::Components(sea.clone());
    let r = Simulation::with_memory(h, mem, &wave, cfg)
        .unwrap()
        .run(&pto)
        .unwrap();
    (
        s.power_mechanical,
        r.summary.mean_pto_power,
        s.stroke_max[0],
        r.summary.max_displacement[0],
    )
}

#[test]
fn regular_wave_optimal_force_replays_within_one_percent() {
    let h = Hemisphere::new(5.0, 1025.0, 9.81).unwrap();
    let mem = MemoryFunctions::compute(&h, &MemoryOptions::default()).unwrap();
    let w = std::f64::consts::TAU / 9.0;
    let sea = WaveComponents::regular(1.0, w, 0.0);
    // 10 harmonics up to 7 rad/s: dt = 0.02 s keeps ω_max dt = 0.14.
    let cfg = SimulationConfig {
        dt: 0.02,
        duration: 400.0,
        ramp: Some(20.0),
        averaging: Averaging::WholePeriodsAfter(250.0),
        ..Default::default()
    };
    for (name, lim) in [
        ("unconstrained", PtoLimits::default()),
        (
            "stroke 1 m",
            PtoLimits {
                max_stroke: Some(1.0),
                ..Default::default()
            },
        ),
        (
            "force 200 kN",
            PtoLimits {
                max_force: Some(2.0e5),
                ..Default::default()
            },
        ),
    ] {
        let (pf, pt, xf, xt) = replay(&h, &mem, &sea, lim, &cfg);
        eprintln!(
            "{name}: FD {pf:.6e} W, TD {pt:.6e} W (ratio {:.5}); max |x| FD {xf:.4} m, TD {xt:.4} m",
            pt / pf
        );
        assert!((pt / pf - 1.0).abs() < 0.01, "{name}: {pt} vs {pf}");
        assert!((xt / xf - 1.0).abs() < 0.01, "{name}: {xt} vs {xf}");
    }
}

#[test]
fn irregular_sea_stroke_limited_optimal_force_replays_within_one_percent() {
    let h = Hemisphere::new(5.0, 1025.0, 9.81).unwrap();
    let mem = MemoryFunctions::compute(&h, &MemoryOptions::default()).unwrap();
    // Components at k·Δω: repeat period 2π/Δω = 157 s.
    let dw = 0.04;
    let d = Discretisation::new(dw, dw, 50).unwrap();
    let sea = discretise(&PiersonMoskowitz::new(2.0, 8.0).unwrap(), &d, 3);
    let period = std::f64::consts::TAU / dw;
    let cfg = SimulationConfig {
        dt: 0.05,
        duration: 200.0 + period,
        ramp: Some(20.0),
        averaging: Averaging::From(200.0),
        ..Default::default()
    };
    let lim = PtoLimits {
        max_stroke: Some(1.0),
        ..Default::default()
    };
    let (pf, pt, xf, xt) = replay(&h, &mem, &sea, lim, &cfg);
    eprintln!(
        "irregular, stroke 1 m: FD {pf:.6e} W, TD {pt:.6e} W (ratio {:.5}); max |x| FD {xf:.4}, \
         TD {xt:.4}",
        pt / pf
    );
    assert!((pt / pf - 1.0).abs() < 0.01);
    assert!((xt / xf - 1.0).abs() < 0.01);
}
