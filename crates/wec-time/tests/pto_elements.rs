//! PTO elements (MODEL.md §10): force saturation (10.1), Kelvin–Voigt end stops (10.2) and
//! declutching (10.3), each against a closed form on a mass–spring without radiation and
//! with its energy balance.

mod common;

use common::{zero, Oscillator};
use wec_time::{
    Averaging, Declutched, EndStop, LinearPto, MemoryFunctions, MemoryOptions, PtoSet, Saturated,
    Simulation, SimulationConfig, SimulationResult, WaveInput,
};

fn run(
    osc: &Oscillator,
    pto: &dyn wec_time::Pto,
    dt: f64,
    duration: f64,
    x0: f64,
    v0: f64,
) -> SimulationResult {
    let mem = MemoryFunctions::compute(osc, &MemoryOptions::default()).unwrap();
    let cfg = SimulationConfig {
        dt,
        duration,
        initial_position: Some(vec![x0]),
        initial_velocity: Some(vec![v0]),
        averaging: Averaging::From(0.0),
        ..Default::default()
    };
    let sim = Simulation::with_memory(osc, &mem, &WaveInput::Calm, &cfg).unwrap();
    sim.run(pto).unwrap()
}

fn last(r: &SimulationResult) -> (f64, f64) {
    let ts = &r.series;
    let q = ts.len() - 1;
    (ts.position[0][q], ts.velocity[0][q])
}

/// A free mass on a saturated spring `F = −clamp(K_p x, ±F_max)`: harmonic for
/// `|x| < x_s = F_max/K_p`, constant force beyond. Closed form from x = 0 at speed v₀:
/// `t₁ = asin(ω x_s / v₀)/ω` to reach `x_s`, then `t₂ = m v_s / F_max` to stop at
/// `X = x_s + m v_s²/(2F_max)`, `v_s² = v₀² − ω² x_s²`; period `4(t₁ + t₂)`. The motion is
/// periodic and the energy conserved: after one period the state returns to (0, v₀).
#[test]
fn saturated_spring_period_and_amplitude() {
    let (m, kp, fmax, v0) = (1.0e5, 4.0e5, 1.0e5, 2.0);
    let osc = Oscillator::new(m, 0.0, 0.0, 0.0, zero);
    let w = (kp / m).sqrt();
    let xs = fmax / kp;
    let vs = (v0 * v0 - w * w * xs * xs).sqrt();
    let (t1, t2) = ((w * xs / v0).asin() / w, m * vs / fmax);
    let x_max = xs + m * vs * vs / (2.0 * fmax);
    let period = 4.0 * (t1 + t2);
    let mut errs = Vec::new();
    for dt in [0.01, 0.005] {
        // Whole steps per period: run exactly one period (the step is adjusted slightly).
        let steps = (period / dt).round();
        let dt = period / steps;
        let pto =
            Saturated::new(Box::new(LinearPto::single(0.0, kp).unwrap()), &[1.0], fmax).unwrap();
        let r = run(&osc, &pto, dt, period, 0.0, v0);
        let (x, v) = last(&r);
        let xm = r.series.position[0].iter().fold(0.0f64, |a, &b| a.max(b));
        let fm = r.series.pto_force[0]
            .iter()
            .fold(0.0f64, |a, &b| a.max(b.abs()));
        assert!(fm <= fmax * (1.0 + 1e-12), "force {fm} above {fmax}");
        let e = (x.abs() / x_max).max((v - v0).abs() / v0);
        eprintln!(
            "dt = {dt:.5}: after one period x = {x:.3e} m, v − v0 = {:.3e} m/s; max x {xm:.6} vs {x_max:.6} m",
            v - v0
        );
        assert!((xm - x_max).abs() < 2.0 * v0 * dt * dt, "{xm} vs {x_max}");
        errs.push(e);
    }
    // The force has a kink at |x| = x_s inside a step (four crossings a period), which costs
    // RK4 its order there: the error falls at least like dt (measured ≈ dt^1.4).
    eprintln!("errors {errs:?}");
    assert!(errs[0] / errs[1] > 1.7, "{errs:?}");
    assert!(errs[1] < 1e-5, "{errs:?}");
}

/// Saturated damper on a mass–spring in free decay: |F| ≤ F_max throughout, and the energy
/// the PTO absorbs (solver's PTO energy) is the mechanical energy lost.
#[test]
fn saturated_damper_energy_balance() {
    let (m, k, c, fmax) = (2.0e5, 3.0e5, 1.0e6, 2.0e4);
    let osc = Oscillator::new(m, k, 0.0, 0.0, zero);
    let pto = Saturated::new(Box::new(LinearPto::single(c, 0.0).unwrap()), &[1.0], fmax).unwrap();
    let r = run(&osc, &pto, 0.01, 20.0, 1.0, 0.0);
    let (x, v) = last(&r);
    let lost = 0.5 * k - (0.5 * m * v * v + 0.5 * k * x * x);
    let w = r.summary.mean_pto_power * r.summary.duration;
    let fm = r.series.pto_force[0]
        .iter()
        .fold(0.0f64, |a, &b| a.max(b.abs()));
    eprintln!("lost {lost:.6e} J, PTO {w:.6e} J, max |F| {fm:.6e} N");
    assert!(fm <= fmax * (1.0 + 1e-12));
    // Saturated most of the time: it is a Coulomb damper of level F_max, whose amplitude falls
    // by 2F_max/k per half cycle (here 0.133 m): most of the 1.5e5 J is gone in 20 s.
    assert!(lost > 0.5 * 0.5 * k, "{lost}");
    assert!((lost - w).abs() < 1e-6 * lost, "{lost} vs {w}");
}

/// A free mass bouncing between two Kelvin–Voigt stops of restitution e: after each impact
/// the speed is exactly e times the speed before (closed form of the linear contact), so
/// after 3 impacts it is e³v₀; the impacts are counted; the energy lost is what the stops
/// dissipated.
#[test]
fn end_stops_restitution_impacts_and_energy() {
    let (m, v0, e) = (1.0e5, 1.0, 0.6);
    let osc = Oscillator::new(m, 0.0, 0.0, 0.0, zero);
    let ks = 400.0 * m; // ω_s = 20 rad/s, contact ≈ 0.16 s
    let mut errs = Vec::new();
    for dt in [0.002, 0.001] {
        let stop = EndStop::with_restitution(&[1.0], -0.5, 0.5, ks, e, m).unwrap();
        stop.check_step(dt, m).unwrap();
        let set = PtoSet::new(1).with("stop", stop).unwrap();
        // Impacts at ≈ 0.5 s, 2.3 s, 5.3 s; at 6 s the mass flies towards the lower stop.
        let r = run(&osc, &set, dt, 6.0, 0.0, v0);
        let (_, v) = last(&r);
        let impacts = EndStop::impacts_in(&r.series, "end_stop_penetration").unwrap();
        assert_eq!(impacts, 3);
        assert_eq!(
            EndStop::all_impacts(&r.series),
            [("stop.end_stop_penetration".to_string(), 3)]
        );
        let err = (v + e.powi(3) * v0).abs() / v0;
        let dissipated = r.final_pto_state[0];
        let work = r.final_pto_state[set.work_state(0)];
        let lost = 0.5 * m * (v0 * v0 - v * v);
        eprintln!(
            "dt = {dt}: v_end = {v:.6} (e³v₀ = {:.6}), impacts {impacts}, lost {lost:.6e} J, \
             dissipated {dissipated:.6e} J, stop work {work:.6e} J",
            -e.powi(3) * v0
        );
        errs.push([
            err,
            (work - lost).abs() / lost,
            (dissipated - lost).abs() / lost,
        ]);
    }
    eprintln!("errors (speed, work balance, dissipation balance) {errs:?}");
    // The damping force switches on at contact inside a step (a jump c_s v₀), so RK4 is
    // first order there: every error at least halves with the step.
    for q in 0..3 {
        assert!(errs[0][q] / errs[1][q] > 1.7, "{q}: {errs:?}");
    }
    assert!(
        errs[1][0] < 2e-3 && errs[1][1] < 1e-5 && errs[1][2] < 1e-4,
        "{errs:?}"
    );
}

#[test]
fn end_stop_refusals() {
    let e = EndStop::new(&[1.0], -0.5, -0.1, 1e6, 0.0)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("end stop upper = -0.1") && e.contains("equilibrium"),
        "{e}"
    );
    let e = EndStop::new(&[1.0], 0.0, 1.0, 1e6, 0.0)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("end stop lower = 0") && e.contains("equilibrium"),
        "{e}"
    );
    assert!(EndStop::new(&[1.0], -1.0, 1.0, 0.0, 0.0).is_err());
    assert!(EndStop::with_restitution(&[1.0], -1.0, 1.0, 1e6, 1.5, 1e3).is_err());
    let s = EndStop::new(&[1.0], -1.0, 1.0, 1e8, 0.0).unwrap();
    let e = s.check_step(0.1, 1e3).unwrap_err().to_string();
    assert!(
        e.contains("dt = 0.1") && e.contains("end-stop contact"),
        "{e}"
    );
    assert!(Saturated::new(Box::new(LinearPto::single(1.0, 0.0).unwrap()), &[1.0], 0.0).is_err());
    assert!(Declutched::new(Box::new(LinearPto::single(1.0, 0.0).unwrap()), &[1.0], -1.0).is_err());
}

/// Declutching with `x_on = 0` on a mass–spring: the damper acts on the outward strokes only.
/// From x = 0 at speed v₀ the damped outward motion stops at `t* = atan(ω_d/(ζω))/ω_d`,
/// `X = (v₀/ω_d) e^{−ζωt*} sin(ω_d t*)`; the free return reaches x = 0 at speed `ωX` a quarter
/// period `π/(2ω)` later. So every half cycle multiplies the speed at the centre by
/// `r = ωX/v₀`. The energy lost is the PTO energy; `x_on` beyond the stroke is the plain PTO
/// (bit-identical motion).
#[test]
fn declutching_closed_form_and_energy() {
    let (m, k, c, v0) = (1.0e5, 4.0e5, 8.0e4, 1.0);
    let osc = Oscillator::new(m, k, 0.0, 0.0, zero);
    let w = (k / m).sqrt();
    let zeta = c / (2.0 * (k * m).sqrt());
    let wd = w * (1.0 - zeta * zeta).sqrt();
    let ts = (wd / (zeta * w)).atan() / wd;
    let xm = v0 / wd * (-zeta * w * ts).exp() * (wd * ts).sin();
    let r_half = w * xm / v0;
    let half = ts + std::f64::consts::PI / (2.0 * w);
    let mut errs = Vec::new();
    for dt in [0.004, 0.002] {
        let n_half = 4.0;
        let steps = (n_half * half / dt).round();
        let dt = n_half * half / steps;
        let pto =
            Declutched::new(Box::new(LinearPto::single(c, 0.0).unwrap()), &[1.0], 0.0).unwrap();
        let r = run(&osc, &pto, dt, n_half * half, 0.0, v0);
        let (x, v) = last(&r);
        let v_exact = v0 * r_half.powi(4);
        let err = (x.abs() * w + (v - v_exact).abs()) / v0;
        let lost = 0.5 * m * v0 * v0 - (0.5 * m * v * v + 0.5 * k * x * x);
        let wp = r.summary.mean_pto_power * r.summary.duration;
        let free = r.final_pto_state[0];
        eprintln!(
            "dt = {dt:.5}: after 4 half cycles x = {x:.3e}, v = {v:.6} (exact {v_exact:.6}); \
             lost {lost:.6e} J, PTO {wp:.6e} J; declutched {free:.4} s of {:.4} (exact {:.4})",
            n_half * half,
            n_half * std::f64::consts::PI / (2.0 * w)
        );
        assert!((lost - wp).abs() < 1e-6 * lost, "{lost} vs {wp}");
        assert!((free - n_half * std::f64::consts::PI / (2.0 * w)).abs() < 2.0 * n_half * dt);
        errs.push(err);
    }
    eprintln!("errors {errs:?}");
    // The damper engages at x = 0 inside a step (a force jump c v): first order.
    assert!(errs[1] < 5e-3 && errs[0] / errs[1] > 1.7, "{errs:?}");

    // x_on beyond any stroke: the plain PTO, bit for bit.
    let plain = LinearPto::single(c, 0.0).unwrap();
    let decl = Declutched::new(Box::new(plain.clone()), &[1.0], 1e9).unwrap();
    let a = run(&osc, &plain, 0.01, 10.0, 0.0, v0);
    let b = run(&osc, &decl, 0.01, 10.0, 0.0, v0);
    assert_eq!(a.series.position, b.series.position);
    assert_eq!(a.series.velocity, b.series.velocity);
}

/// A PtoSet with a Coulomb member and a linear member on the hemisphere in a regular wave:
/// the same run as the one Coulomb PTO with that linear part built in (same forces, same
/// numbers), the members' mean powers add up to the total, and the linear member's is
/// `⟨C ξ'²⟩` from the recorded velocities (trapezoid, to its sampling error).
#[test]
fn pto_set_with_a_coulomb_member_splits_the_power() {
    use wec_hydro::Hemisphere;
    use wec_time::CoulombPto;
    let hemi = Hemisphere::new(5.0, 1025.0, 9.81).unwrap();
    let mem = MemoryFunctions::compute(&hemi, &MemoryOptions::default()).unwrap();
    let wave = WaveInput::regular(1.0, 2.0 * std::f64::consts::PI / 8.0, 0.0);
    let cfg = SimulationConfig {
        duration: 300.0,
        ..Default::default()
    };
    let sim = Simulation::with_memory(&hemi, &mem, &wave, &cfg).unwrap();
    let (c, phi) = (1.0e5, 5.0e4);
    let lin = LinearPto::single(c, 0.0).unwrap();
    let one = CoulombPto::single(phi, 1.0)
        .unwrap()
        .with_linear(lin.clone())
        .unwrap();
    let set = PtoSet::new(1)
        .with("damper", lin)
        .unwrap()
        .with("coulomb", CoulombPto::single(phi, 1.0).unwrap())
        .unwrap();
    let r1 = sim.run(&one).unwrap();
    let rs = sim.run(&set).unwrap();
    assert_eq!(r1.series.position, rs.series.position);
    assert_eq!(r1.summary.mean_pto_power, rs.summary.mean_pto_power);
    let p = set.mean_powers(&rs).unwrap();
    let total = rs.summary.mean_pto_power;
    assert!((p[0] + p[1] - total).abs() < 1e-12 * total);
    let ts = &rs.series;
    let i0 = ts
        .time
        .iter()
        .position(|&t| (t - rs.summary.averaging_start).abs() < 1e-9)
        .unwrap();
    let v = &ts.velocity[0][i0..];
    let mut acc = 0.0;
    for q in 0..v.len() - 1 {
        acc += 0.5 * c * (v[q] * v[q] + v[q + 1] * v[q + 1]) * cfg.dt;
    }
    let p_lin = acc / (rs.summary.averaging_end - rs.summary.averaging_start);
    eprintln!("members {p:?} W, total {total:.6e} W, <C v²> {p_lin:.6e} W");
    // Trapezoid on 0.1-s samples against the RK4 work integral: O(dt²) of a smooth motion
    // (measured 8e-6 here; the stops' kinks are where it is largest).
    assert!((p[0] / p_lin - 1.0).abs() < 1e-4, "{} vs {p_lin}", p[0]);
    assert!(p[1] > 0.0);
}
