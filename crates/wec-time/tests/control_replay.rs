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

/// Structured controllers under a force limit (Ex. 3.1 hemisphere, 200 kN): the optimal
/// control (QP) against the best linear PI law that respects the limit (frequency domain),
/// the best damping-only law, and the best *saturated* PI law `u = clip(−Cẏ − Ky, ±F_max)`
/// found by a brute-force grid of time-domain runs (wec_time::Saturated around a linear PTO;
/// it is non-linear, so only the time domain evaluates it). The optimum (40 harmonics) must
/// beat every one of them; the gaps are printed for docs/validation.md.
#[test]
fn force_limited_optimum_beats_saturated_pi_grid() {
    use wec_time::{LinearPto, Saturated};
    let h = Hemisphere::new(5.0, 1025.0, 9.81).unwrap();
    let mem = MemoryFunctions::compute(&h, &MemoryOptions::default()).unwrap();
    let w = std::f64::consts::TAU / 9.0;
    let sea = WaveComponents::regular(1.0, w, 0.0);
    let fmax = 2.0e5;
    let dev = Device::single(&h, 0.0, 0.0);
    let pr = ControlProblem::new(
        &dev,
        &sea,
        &ControlOptions {
            limits: PtoLimits {
                max_force: Some(fmax),
                ..Default::default()
            },
            ..Default::default()
        },
    )
    .unwrap();
    // A clipped (square-wave-like) force has every odd harmonic: the 10-harmonic optimum
    // (8.49e4 W) is *below* the best saturated PI law; with 40 harmonics (8.64e4 W) it is
    // above (convergence in K: 8.27, 8.49, 8.61, 8.64, 8.65, 8.66 ×1e4 W for K = 5 … 160).
    let opt = ControlProblem::new(
        &dev,
        &sea,
        &ControlOptions {
            harmonics: Some(40),
            limits: PtoLimits {
                max_force: Some(fmax),
                ..Default::default()
            },
            ..Default::default()
        },
    )
    .unwrap()
    .solve()
    .unwrap()
    .power_mechanical;
    let pi = pr.best_pi().unwrap();
    let damp = pr.best_damping().unwrap();
    let unconstrained = pr.unconstrained_power();
    let wave = WaveInput::Components(sea.clone());
    let cfg = SimulationConfig {
        dt: 0.05,
        duration: 300.0,
        ramp: Some(20.0),
        averaging: Averaging::WholePeriodsAfter(150.0),
        ..Default::default()
    };
    let sim = Simulation::with_memory(&h, &mem, &wave, &cfg).unwrap();
    let run = |c: f64, k: f64| -> f64 {
        let inner = LinearPto::single(c, k).unwrap();
        let sat = Saturated::new(Box::new(inner), &[1.0], fmax).unwrap();
        sim.run(&sat).unwrap().summary.mean_pto_power
    };
    let (c_opt, k_opt) = dev.optimal_reactive(w, 0).unwrap();
    let (best, runs) = grid_search_pi(c_opt, k_opt, 9, &run);
    eprintln!(
        "force limit {fmax:e} N: optimal {opt:.5e} W; saturated PI (TD grid, {runs} runs) \
         {:.5e} W at C = {:.4e}, K = {:.4e} ({:.1} % of optimal); linear PI {:.5e} W ({:.1} %); \
         damping only {:.5e} W ({:.1} %); unconstrained {unconstrained:.5e} W",
        best.0,
        best.1,
        best.2,
        100.0 * best.0 / opt,
        pi.solution.power_mechanical,
        100.0 * pi.solution.power_mechanical / opt,
        damp.solution.power_mechanical,
        100.0 * damp.solution.power_mechanical / opt,
    );
    // The TD mean power has ~1e-4 relative error (replay test).
    assert!(opt >= best.0 * (1.0 + 1e-3));
    assert!(opt >= pi.solution.power_mechanical * (1.0 - 1e-7));
    assert!(best.0 >= pi.solution.power_mechanical * (1.0 - 1e-2));
}

/// Optimal control with quadratic drag on the body velocity (MODEL.md §9; issue 16 item 3):
/// the control is optimised on the energy-equivalent linearisation (`solve_with_drag`), then
/// replayed through the Cummins solver with the true drag force `−½ρC_dA|ξ'|ξ'` acting
/// (wec_time::DragForce in a PtoSet). Reported: how close the time-domain power of the
/// control and the drag dissipation are to the frequency-domain ones.
#[test]
fn optimal_control_with_linearised_drag_replays_with_true_drag() {
    use wec_freq::control::solve_with_drag;
    use wec_freq::drag::{DragSpec, QuadraticDrag};
    use wec_time::{DragForce, PtoSet};
    let h = Hemisphere::new(5.0, 1025.0, 9.81).unwrap();
    let mem = MemoryFunctions::compute(&h, &MemoryOptions::default()).unwrap();
    let w = std::f64::consts::TAU / 9.0;
    let sea = WaveComponents::regular(1.0, w, 0.0);
    let dev = Device::single(&h, 0.0, 0.0);
    let cfg = SimulationConfig {
        dt: 0.02,
        duration: 400.0,
        ramp: Some(20.0),
        averaging: Averaging::WholePeriodsAfter(250.0),
        ..Default::default()
    };
    let wave = WaveInput::Components(sea.clone());
    // C_d = 1 on the waterplane disc (π a²), a 1 m stroke limit.
    let drag = QuadraticDrag::new(
        &h,
        &DragSpec::new(0, 1.0, std::f64::consts::PI * 25.0).without_wave_velocity(),
    )
    .unwrap();
    let opts = ControlOptions {
        limits: PtoLimits {
            max_stroke: Some(1.0),
            ..Default::default()
        },
        ..Default::default()
    };
    let r = solve_with_drag(&dev, &sea, &opts, std::slice::from_ref(&drag), 1e-6, 100).unwrap();
    let s = &r.solution;
    // Frequency-domain drag dissipation of the linearised damper: B_eq ⟨ξ'²⟩.
    let v2: f64 = s
        .stroke
        .iter()
        .zip(&s.omega)
        .map(|(y, &w)| 0.5 * (w * y[0].norm()).powi(2))
        .sum();
    let fd_drag = r.equivalent_damping[0] * v2;
    let no_drag = ControlProblem::new(&dev, &sea, &opts)
        .unwrap()
        .solve()
        .unwrap()
        .power_mechanical;
    let pto = PrescribedForcePto::from_control(s, vec![vec![1.0]], cfg.ramp).unwrap();
    let set = PtoSet::new(1)
        .with("control", pto)
        .unwrap()
        .with(
            "drag",
            DragForce::new(&h, &[drag], &wave, cfg.ramp).unwrap(),
        )
        .unwrap();
    let res = Simulation::with_memory(&h, &mem, &wave, &cfg)
        .unwrap()
        .run(&set)
        .unwrap();
    let p = set.mean_powers(&res).unwrap();
    eprintln!(
        "drag C_d = 1, stroke 1 m: B_eq = {:.4e} kg/s after {} iterations; FD control power \
         {:.6e} W (without drag {no_drag:.6e}), TD {:.6e} W (ratio {:.5}); drag dissipation FD \
         {fd_drag:.5e} W, TD {:.5e} W; max |x| FD {:.4} m, TD {:.4} m",
        r.equivalent_damping[0],
        r.iterations,
        s.power_mechanical,
        p[0],
        p[0] / s.power_mechanical,
        p[1],
        s.stroke_max[0],
        res.summary.max_displacement[0]
    );
    assert!(s.power_mechanical < no_drag);
    // Measured 9e-4 (control power) and 2e-3 (drag dissipation): the linearisation error
    // (the true drag force has harmonics the equivalent damper has not).
    assert!((p[0] / s.power_mechanical - 1.0).abs() < 5e-3);
    assert!((p[1] / fd_drag - 1.0).abs() < 1e-2);
}

/// A PI law saturated at the power limit: `u = −(Cẏ + Ky)`, scaled down to `u P/|u ẏ|` where
/// `|u ẏ| > P`, so `|u ẏ| ≤ P` at every instant (continuous in the state).
struct PowerSaturatedPi {
    c: f64,
    k: f64,
    pmax: f64,
}

impl wec_time::Pto for PowerSaturatedPi {
    fn n_dofs(&self) -> usize {
        1
    }
    fn describe(&self) -> String {
        format!(
            "PI C = {:e}, K = {:e} saturated at |u v| = {:e} W",
            self.c, self.k, self.pmax
        )
    }
    fn smooth_force(&self, _t: f64, x: &[f64], v: &[f64], _z: &[f64], force: &mut [f64]) {
        let u = -(self.c * v[0] + self.k * x[0]);
        let p = (u * v[0]).abs();
        force[0] = if p > self.pmax { u * self.pmax / p } else { u };
    }
}

/// The instantaneous-power limit (issue 16, Build 1; Ex. 3.1 hemisphere, 300 kW): the
/// sequential-convex optimum against a brute-force time-domain search over the
/// power-saturated PI law `u = −(Cẏ + Ky)` scaled to `|u ẏ| ≤ P` (a structured family that
/// meets the limit at every instant — damping only is the K = 0 line; non-linear, so only
/// the time domain evaluates it): the optimum (10 harmonics; 20 give 2.7696e5 W against
/// 2.5202e5 W) must beat or equal its best. The optimal force replayed open loop reproduces
/// the frequency-domain power within 1 %.
#[test]
fn power_limited_optimum_beats_power_saturated_pi_grid_and_replays() {
    let h = Hemisphere::new(5.0, 1025.0, 9.81).unwrap();
    let mem = MemoryFunctions::compute(&h, &MemoryOptions::default()).unwrap();
    let w = std::f64::consts::TAU / 9.0;
    let sea = WaveComponents::regular(1.0, w, 0.0);
    let pmax = 3.0e5;
    let dev = Device::single(&h, 0.0, 0.0);
    let solve = |k: usize| {
        let pr = ControlProblem::new(
            &dev,
            &sea,
            &ControlOptions {
                harmonics: Some(k),
                limits: PtoLimits {
                    max_power: Some(pmax),
                    ..Default::default()
                },
                ..Default::default()
            },
        )
        .unwrap();
        let s = pr.solve().unwrap();
        (pr, s)
    };
    let (pr, s) = solve(10);
    let wave = WaveInput::Components(sea.clone());
    let cfg = SimulationConfig {
        dt: 0.02,
        duration: 250.0,
        ramp: Some(20.0),
        averaging: Averaging::WholePeriodsAfter(150.0),
        ..Default::default()
    };
    let sim = Simulation::with_memory(&h, &mem, &wave, &cfg).unwrap();
    let run = |c: f64, k: f64| -> f64 {
        sim.run(&PowerSaturatedPi { c, k, pmax })
            .unwrap()
            .summary
            .mean_pto_power
    };
    let (c_opt, k_opt) = dev.optimal_reactive(w, 0).unwrap();
    let (best, runs) = grid_search_pi(c_opt, k_opt, 7, &run);
    let damper = run(dev.optimal_damping(w, 0).unwrap(), 0.0);
    let pto = PrescribedForcePto::from_control(&s, pr.pto_directions(), cfg.ramp).unwrap();
    let replay = sim.run(&pto).unwrap();
    let ratio = replay.summary.mean_pto_power / s.power_mechanical;
    eprintln!(
        "max_power {pmax:e} W: optimal (10 harmonics) {:.6e} W after {} convex iterations \
         ({} interior-point, {:.3} s); power-saturated PI \
         (TD grid, {runs} runs) best {:.6e} W at C = {:.4e}, K = {:.4e} ({:.1} % of optimal); \
         optimal damper {damper:.6e} W (never saturated); replay {:.6e} W (ratio {ratio:.5})",
        s.power_mechanical,
        s.convex_iterations,
        s.iterations,
        s.solve_time_s,
        best.0,
        best.1,
        best.2,
        100.0 * best.0 / s.power_mechanical,
        replay.summary.mean_pto_power,
    );
    assert!(s.active.power);
    // The TD mean power has ~1e-4 relative error (replay tests).
    assert!(
        s.power_mechanical >= best.0 * (1.0 + 1e-3),
        "{} < {}",
        s.power_mechanical,
        best.0
    );
    assert!((ratio - 1.0).abs() < 0.01, "{ratio}");
}

/// Brute-force search of a PI law (C, K) by mean power `run(C, K)`: an `n` × `n` grid around
/// the unconstrained reactive law (C*, K*) — C from C*/3 to 30 C* (log-spaced), K from 1.2 K*
/// to −0.6 K* (K* < 0) — then a second `n` × `n` grid one cell around the best point.
/// Returns ((P, C, K) of the best, the number of runs).
fn grid_search_pi(
    c_opt: f64,
    k_opt: f64,
    n: usize,
    mut run: impl FnMut(f64, f64) -> f64,
) -> ((f64, f64, f64), usize) {
    let mut best = (f64::NEG_INFINITY, 0.0, 0.0);
    let (mut lc0, mut lc1) = ((c_opt / 3.0).ln(), (c_opt * 30.0).ln());
    let (mut k0, mut k1) = (1.2 * k_opt, -0.6 * k_opt);
    let mut runs = 0;
    for _round in 0..2 {
        for i in 0..n {
            let c = (lc0 + (lc1 - lc0) * i as f64 / (n - 1) as f64).exp();
            for j in 0..n {
                let k = k0 + (k1 - k0) * j as f64 / (n - 1) as f64;
                let p = run(c, k);
                runs += 1;
                if p > best.0 {
                    best = (p, c, k);
                }
            }
        }
        let dlc = (lc1 - lc0) / (n - 1) as f64;
        let dk = (k1 - k0) / (n - 1) as f64;
        lc0 = best.1.ln() - dlc;
        lc1 = best.1.ln() + dlc;
        k0 = best.2 - dk;
        k1 = best.2 + dk;
    }
    (best, runs)
}
