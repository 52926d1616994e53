//! Quadratic viscous drag (MODEL.md §9): energy balance of a free decay in the time domain,
//! and the frequency-domain equivalent linearisation (9.2)–(9.3) against the time domain on
//! the RM3 float and spar (WAMIT data) in regular and irregular waves.

#![allow(clippy::needless_range_loop)]

mod common;

use std::path::Path;

use common::{zero, Oscillator};
use num_complex::Complex64;
use wec_freq::drag::{DragLinearisationOptions, DragSpec, LinearisationKind, QuadraticDrag};
use wec_freq::multibody::{AssemblyBuilder, BodySpec, MultiBody};
use wec_hydro::wamit::read_wamit;
use wec_hydro::Mode;
use wec_time::{
    Averaging, DragForce, LinearPto, MemoryFunctions, MemoryOptions, PtoSet, Simulation,
    SimulationConfig, WaveInput,
};
use wec_waves::components::{discretise, Discretisation};
use wec_waves::spectrum::PiersonMoskowitz;

/// Free decay of a mass–spring (no radiation) with quadratic drag: the mechanical energy lost,
/// `E(0) − E(T)`, equals the drag work `∫ −F_d ξ' dt` integrated by the solver, to RK4's
/// order (the error falls ≈ 16× when dt halves); the PtoSet's own work integral of the drag
/// member agrees with the solver's PTO energy to rounding.
#[test]
fn free_decay_with_drag_dissipates_the_drag_work() {
    let (m, k) = (2.0e5, 3.0e5);
    let osc = Oscillator::new(m, k, 0.0, 0.0, zero);
    let mem = MemoryFunctions::compute(&osc, &MemoryOptions::default()).unwrap();
    let x0 = 2.0;
    let spec = DragSpec::new(0, 1.0, 50.0).without_wave_velocity();
    let term = QuadraticDrag::new(&osc, &spec).unwrap();
    let mut errors = Vec::new();
    for dt in [0.1, 0.05] {
        let cfg = SimulationConfig {
            dt,
            duration: 60.0,
            initial_position: Some(vec![x0]),
            averaging: Averaging::From(0.0),
            ..Default::default()
        };
        let sim = Simulation::with_memory(&osc, &mem, &WaveInput::Calm, &cfg).unwrap();
        let drag =
            DragForce::new(&osc, std::slice::from_ref(&term), &WaveInput::Calm, None).unwrap();
        let set = PtoSet::new(1).with("drag", drag.clone()).unwrap();
        let r = sim.run(&drag).unwrap();
        let rs = sim.run(&set).unwrap();
        let ts = &r.series;
        let last = ts.len() - 1;
        let (x, v) = (ts.position[0][last], ts.velocity[0][last]);
        let e0 = 0.5 * k * x0 * x0;
        let e1 = 0.5 * m * v * v + 0.5 * k * x * x;
        let w_drag = r.summary.mean_pto_power * r.summary.duration;
        let w_set = rs.final_pto_state[set.work_state(0)];
        assert!(
            (w_set - w_drag).abs() <= 1e-12 * w_drag,
            "{w_set} vs {w_drag}"
        );
        // The drag took most of the energy (a meaningful test), and the balance closes.
        assert!(w_drag > 0.9 * e0, "{w_drag} of {e0}");
        let err = (e0 - e1 - w_drag).abs() / e0;
        eprintln!("dt = {dt}: E0 = {e0:.6e} J, E(T) = {e1:.6e} J, W_drag = {w_drag:.6e} J, relative imbalance {err:.2e}");
        errors.push(err);
    }
    // RK4's own energy error of the oscillator, (ω dt)⁶/144 per step (×3 margin, as in the
    // stick–slip tests); global error ∝ dt⁴.
    for (err, dt) in errors.iter().zip([0.1, 0.05]) {
        let wh = (k / m).sqrt() * dt;
        let tol = 3.0 * (60.0 / dt) * wh.powi(6) / 144.0;
        assert!(*err < tol, "dt = {dt}: {err} > {tol}");
    }
    assert!(errors[0] / errors[1] > 10.0, "not fourth order: {errors:?}");
}

/// The wave velocity seen by the drag element is the linear-theory velocity of the run's
/// components at the term's point (deep water: `e^{kz}` decay), with the excitation's ramp.
#[test]
fn drag_element_uses_the_run_wave_kinematics() {
    let osc = Oscillator::new(1.0e5, 1.0e5, 0.0, 1.0e5, zero);
    let (a, w, ph) = (1.5, 0.8, 0.4);
    let wave = WaveInput::regular(a, w, ph);
    let spec = DragSpec::new(0, 1.0, 10.0).at([0.0, 0.0, -4.0]);
    let term = QuadraticDrag::new(&osc, &spec).unwrap();
    let drag = DragForce::new(&osc, std::slice::from_ref(&term), &wave, Some(20.0)).unwrap();
    let kz = w * w / 9.81 * -4.0;
    for &t in &[25.0, 31.7] {
        let uw = -a * w * kz.exp() * (w * t + ph).sin();
        assert!((drag.wave_velocity(0, t) - uw).abs() < 1e-12);
        let mut f = [0.0];
        use wec_time::Pto;
        drag.smooth_force(t, &[0.0], &[0.3], &[], &mut f);
        let vr = 0.3 - uw;
        assert!((f[0] + term.coefficient() * vr.abs() * vr).abs() < 1e-9);
    }
    // A run too long to tabulate (8·10⁸ half steps) keeps the direct sum instead of
    // allocating gigabytes, with the same velocities.
    let long = SimulationConfig {
        duration: 4.0e7,
        ramp: Some(20.0),
        ..Default::default()
    };
    let big = DragForce::for_run(&osc, std::slice::from_ref(&term), &wave, &long).unwrap();
    let tab = SimulationConfig {
        duration: 100.0,
        ramp: Some(20.0),
        ..Default::default()
    };
    let small = DragForce::for_run(&osc, std::slice::from_ref(&term), &wave, &tab).unwrap();
    for &t in &[0.0, 7.35, 25.0, 31.7, 99.95] {
        assert!((big.wave_velocity(0, t) - drag.wave_velocity(0, t)).abs() < 1e-12);
        assert!((small.wave_velocity(0, t) - drag.wave_velocity(0, t)).abs() < 1e-11);
    }
    // Ramp: half way through, half the velocity.
    let t = 10.0;
    let uw = -a * w * kz.exp() * (w * t + ph).sin();
    assert!((drag.wave_velocity(0, t) - 0.5 * uw).abs() < 1e-12);
}

fn rm3() -> (wec_freq::multibody::Assembly, f64) {
    let d = read_wamit(&Path::new(env!("CARGO_MANIFEST_DIR")).join("../../data/rm3/rm3")).unwrap();
    let mut b = AssemblyBuilder::new();
    let s = b.data_source(d);
    b.body(BodySpec::new("float", s, 0, &[Mode::Heave]))
        .body(BodySpec::new("spar", s, 1, &[Mode::Heave]));
    (b.build().unwrap(), 1.2e6)
}

/// RM3 drag settings (docs/validation.md, "Viscous drag"): C_d = 1 on the float (A = π·10²
/// m², wave velocity at z = −2 m) and on the heave plate (A = π·15² m², at z = −30 m),
/// relative to the wave particle velocity (`waves`) or on the body velocity alone.
fn rm3_drag(a: &wec_freq::multibody::Assembly, waves: bool) -> Vec<QuadraticDrag> {
    let pi = std::f64::consts::PI;
    let spec = |dof, area, z| {
        let s = DragSpec::new(dof, 1.0, area).at([0.0, 0.0, z]);
        if waves {
            s
        } else {
            s.without_wave_velocity()
        }
    };
    vec![
        QuadraticDrag::new(a, &spec(0, pi * 100.0, -2.0)).unwrap(),
        QuadraticDrag::new(a, &spec(1, pi * 225.0, -30.0)).unwrap(),
    ]
}

struct Compare {
    p_nodrag: f64,
    p_td: f64,
    p_fd: f64,
    x_td: [f64; 2],
    x_fd: [f64; 2],
}

fn run_rm3(wave: &WaveInput, duration: f64, waves: bool) -> Compare {
    let (asm, c) = rm3();
    let drag = rm3_drag(&asm, waves);
    let sea = wave.components().unwrap().clone();
    // Frequency domain.
    let mut mb = MultiBody::new(asm.clone());
    mb.ptos.push(
        asm.relative_pto("pto", "float", "spar", Mode::Heave, c, 0.0)
            .unwrap(),
    );
    let fd = mb
        .device()
        .respond_with_drag(&drag, &sea, &DragLinearisationOptions::default())
        .unwrap();
    let p_nodrag = mb
        .device()
        .respond_with_drag(&[], &sea, &DragLinearisationOptions::default())
        .unwrap()
        .power;
    let regular = fd.kind == LinearisationKind::DescribingFunction;
    eprintln!(
        "FD: {} iterations, B_eq = {:?} kg/s, |V_r| or σ = {:?} m/s",
        fd.iterations, fd.equivalent_damping, fd.relative_velocity
    );
    // Time domain.
    let mem = MemoryFunctions::compute(&asm, &MemoryOptions::default()).unwrap();
    let cfg = SimulationConfig {
        duration,
        ..Default::default()
    };
    let sim = Simulation::with_memory(&asm, &mem, wave, &cfg).unwrap();
    let set = |d: DragForce| {
        PtoSet::new(2)
            .with("pto", LinearPto::relative(2, 0, 1, c, 0.0).unwrap())
            .unwrap()
            .with("drag", d)
            .unwrap()
    };
    let set_direct = set(DragForce::new(&asm, &drag, wave, cfg.ramp).unwrap());
    let set = set(DragForce::for_run(&asm, &drag, wave, &cfg).unwrap());
    let r = sim.run(&set).unwrap();
    let p = set.mean_powers(&r).unwrap();
    // The tabulated wave velocity (for_run) is the direct sum to round-off.
    let rd = sim.run(&set_direct).unwrap();
    let pd = set_direct.mean_powers(&rd).unwrap();
    assert!((pd[0] / p[0] - 1.0).abs() < 1e-9, "{pd:?} vs {p:?}");
    let ts = &r.series;
    let i0 = ts
        .time
        .iter()
        .position(|&t| t >= r.summary.averaging_start - 1e-9)
        .unwrap();
    let mut x_td = [0.0; 2];
    for d in 0..2 {
        let xs = &ts.position[d][i0..];
        let ts_ = &ts.time[i0..];
        x_td[d] = if regular {
            // First-harmonic amplitude over the whole periods of the window (trapezoid).
            let w = sea.omega[0];
            let mut acc = Complex64::new(0.0, 0.0);
            for q in 0..xs.len() - 1 {
                let e0 = Complex64::from_polar(xs[q], -w * ts_[q]);
                let e1 = Complex64::from_polar(xs[q + 1], -w * ts_[q + 1]);
                acc += (e0 + e1) * (0.5 * (ts_[q + 1] - ts_[q]));
            }
            2.0 * acc.norm() / (ts_[ts_.len() - 1] - ts_[0])
        } else {
            let mean = xs.iter().sum::<f64>() / xs.len() as f64;
            (xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / xs.len() as f64).sqrt()
        };
    }
    eprintln!(
        "TD: averaging {:.1}–{:.1} s, PTO {:.4e} W, drag {:.4e} W (FD drag {:.4e} W)",
        r.summary.averaging_start,
        r.summary.averaging_end,
        p[0],
        p[1],
        fd.drag_power.iter().sum::<f64>()
    );
    Compare {
        p_nodrag,
        p_td: p[0],
        p_fd: fd.power,
        x_td,
        x_fd: [fd.displacement_size[0], fd.displacement_size[1]],
    }
}

fn report(what: &str, c: &Compare) {
    let ep = c.p_fd / c.p_td - 1.0;
    let ex: Vec<f64> = (0..2).map(|d| c.x_fd[d] / c.x_td[d] - 1.0).collect();
    eprintln!(
        "{what}: P without drag {:.4} kW; P_TD = {:.4} kW, P_FD = {:.4} kW ({:+.2} %); float {:.4} vs {:.4} m ({:+.2} %), \
         spar {:.4} vs {:.4} m ({:+.2} %)",
        c.p_nodrag / 1e3,
        c.p_td / 1e3,
        c.p_fd / 1e3,
        100.0 * ep,
        c.x_td[0],
        c.x_fd[0],
        100.0 * ex[0],
        c.x_td[1],
        c.x_fd[1],
        100.0 * ex[1]
    );
    assert!(ep.abs() < 0.03, "{what}: power {ep}");
    for e in ex {
        assert!(e.abs() < 0.03, "{what}: motion {e}");
    }
}

/// Regular waves H = 2.5 m, T = 8 s and T = 4 s (near the float's heave resonance, where
/// drag matters most): describing function (9.2) vs the time domain.
#[test]
fn rm3_drag_regular_fd_matches_td() {
    for period in [8.0, 4.0] {
        let wave = WaveInput::regular(1.25, 2.0 * std::f64::consts::PI / period, 0.0);
        for waves in [true, false] {
            let c = run_rm3(&wave, 400.0, waves);
            report(
                &format!("regular T = {period} s, relative to waves: {waves}"),
                &c,
            );
        }
    }
}

/// Irregular sea, Pierson–Moskowitz (chapter form) Hs = 2.5 m, Te = 8 s, the chapter's
/// 225 components, seed 1: stochastic linearisation (9.3) vs the time domain over one
/// repeat period 2π/Δω.
#[test]
fn rm3_drag_irregular_fd_matches_td() {
    let pm = PiersonMoskowitz::new(2.5, 8.0).unwrap();
    let wave = WaveInput::Components(discretise(&pm, &Discretisation::chapter(), 1));
    for waves in [true, false] {
        let c = run_rm3(&wave, 1000.0, waves);
        report(&format!("irregular, relative to waves: {waves}"), &c);
    }
}

/// A rotational DOF: the RM3 float alone in pitch (WAMIT hydrostatics; mass ρV at the
/// centre of gravity (0, 0, −0.72 m) with WEC-Sim's RM3 inertia I_yy = 2.0907·10⁷ kg·m²), a
/// rotational damper 10⁸ N·m·s/rad to the ground, drag on a drag centre 8 m from the pitch
/// axis moving along x (lever L = 8 m, n = x̂, wave velocity at (0, 0, −2 m)), C_d = 1,
/// A = 40 m²; regular wave H = 2.5 m, T = 6 s. FD describing function vs TD.
#[test]
fn rm3_float_pitch_drag_fd_matches_td() {
    let d = read_wamit(&Path::new(env!("CARGO_MANIFEST_DIR")).join("../../data/rm3/rm3")).unwrap();
    let mut b = AssemblyBuilder::new();
    let s = b.data_source(d);
    let mut float = BodySpec::new("float", s, 0, &[Mode::Pitch]);
    float.mass = wec_freq::multibody::BodyMass::Rigid {
        mass: 1000.0 * 725.8333,
        centre_of_gravity: [0.0, 0.0, -0.72],
        inertia: [
            [2.0907e7, 0.0, 0.0],
            [0.0, 2.0907e7, 0.0],
            [0.0, 0.0, 3.7085e7],
        ],
    };
    b.body(float);
    let asm = b.build().unwrap();
    let c = 1.0e8;
    let mut spec = DragSpec::new(0, 1.0, 40.0).at([0.0, 0.0, -2.0]);
    spec.lever = Some(8.0);
    spec.direction = Some([1.0, 0.0, 0.0]);
    let drag = vec![QuadraticDrag::new(&asm, &spec).unwrap()];
    let wave = WaveInput::regular(1.25, 2.0 * std::f64::consts::PI / 6.0, 0.0);
    let sea = wave.components().unwrap().clone();
    let mut mb = MultiBody::new(asm.clone());
    mb.ptos
        .push(asm.ground_pto("pto", "float", Mode::Pitch, c, 0.0).unwrap());
    let fd = mb
        .device()
        .respond_with_drag(&drag, &sea, &DragLinearisationOptions::default())
        .unwrap();
    let p_nodrag = mb.device().respond(sea.omega[0], 1.25).unwrap().power;
    let mem = MemoryFunctions::compute(&asm, &MemoryOptions::default()).unwrap();
    let cfg = SimulationConfig {
        duration: 400.0,
        ..Default::default()
    };
    let sim = Simulation::with_memory(&asm, &mem, &wave, &cfg).unwrap();
    let set = PtoSet::new(1)
        .with("pto", LinearPto::single(c, 0.0).unwrap())
        .unwrap()
        .with("drag", DragForce::new(&asm, &drag, &wave, None).unwrap())
        .unwrap();
    let r = sim.run(&set).unwrap();
    let p = set.mean_powers(&r).unwrap();
    let ts = &r.series;
    let i0 = ts
        .time
        .iter()
        .position(|&t| t >= r.summary.averaging_start - 1e-9)
        .unwrap();
    let w = sea.omega[0];
    let (xs, tt) = (&ts.position[0][i0..], &ts.time[i0..]);
    let mut acc = Complex64::new(0.0, 0.0);
    for q in 0..xs.len() - 1 {
        acc += (Complex64::from_polar(xs[q], -w * tt[q])
            + Complex64::from_polar(xs[q + 1], -w * tt[q + 1]))
            * (0.5 * (tt[q + 1] - tt[q]));
    }
    let x_td = 2.0 * acc.norm() / (tt[tt.len() - 1] - tt[0]);
    let (ep, ex) = (fd.power / p[0] - 1.0, fd.displacement_size[0] / x_td - 1.0);
    eprintln!(
        "pitch: P without drag {:.4} kW; P_TD = {:.4} kW, P_FD = {:.4} kW ({:+.2} %); pitch {:.5} vs \
         {:.5} rad ({:+.2} %); B_eq = {:.4e} kg/s, |V_r| = {:.4} m/s",
        p_nodrag / 1e3,
        p[0] / 1e3,
        fd.power / 1e3,
        100.0 * ep,
        x_td,
        fd.displacement_size[0],
        100.0 * ex,
        fd.equivalent_damping[0],
        fd.relative_velocity[0]
    );
    assert!(ep.abs() < 0.03 && ex.abs() < 0.03, "{ep} {ex}");
}
