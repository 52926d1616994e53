//! The faster time-domain path (issue 12: two history dot products per step instead of three,
//! the Filon sums of the memory function by interleaved rotations, the stick–slip events
//! located on the RK4 dense output first) against the numbers of the solver before it, on
//! the §3.7.5 hydraulic case with a fixed gas charge.
//!
//! The pinned values are those of `wec time --radius 5 --spectrum pm --hs 1.5 --te 11
//! --duration 7200 --pto hydraulic --ram-area 0.01767 --gas-mass-hp 150 --gas-mass-lp 30
//! --gas-volume 5.17 --control-g 0.6e-6` on 2026-12-17 (commit ce63266): the charge Θ1, Θ2
//! and initial HP gas volume of its accepted run (JSON and the first CSV row) and that run's
//! mean absorbed power. The new path must reproduce it to 1e-6 relative, and the change must
//! be far below the discretisation error (dt = 0.1 s against dt = 0.05 s).

use wec_hydro::hemisphere::Hemisphere;
use wec_time::hydraulic::{run_once, GasCharge, HydraulicConfig, HydraulicPto};
use wec_time::{
    Averaging, MemoryFunctions, MemoryOptions, Simulation, SimulationConfig, WaveInput,
};
use wec_waves::components::{discretise, Discretisation};
use wec_waves::spectrum::PiersonMoskowitz;

const THETA1: f64 = 12721.224817387927;
const THETA2: f64 = 39817.61806897668;
const VOL1: f64 = 1.1586676263366864;
/// Mean absorbed power [W] of that run before the change.
const P_BEFORE: f64 = 22046.76528793398;

#[test]
fn fixed_charge_2h_run_agrees_with_the_solver_before_to_1e_6() {
    let h = Hemisphere::new(5.0, 1025.0, 9.81).unwrap();
    let mem = MemoryFunctions::compute(&h, &MemoryOptions::default()).unwrap();
    let pm = PiersonMoskowitz::new(1.5, 11.0).unwrap();
    let wave = WaveInput::Components(discretise(&pm, &Discretisation::chapter(), 1));
    let pto = HydraulicPto::new(
        HydraulicConfig::chapter_3_7_5(),
        GasCharge {
            theta1: THETA1,
            theta2: THETA2,
        },
        VOL1,
    )
    .unwrap();
    let power = |dt: f64| {
        let cfg = SimulationConfig {
            dt,
            duration: 7200.0,
            averaging: Averaging::From(0.0),
            record_every: usize::MAX,
            ..Default::default()
        };
        let sim = Simulation::with_memory(&h, &mem, &wave, &cfg).unwrap();
        let (summary, result) = run_once(&sim, &pto).unwrap();
        println!(
            "dt = {dt} s: {} right-hand sides, {} force evaluations for events, {} events",
            result.rhs_evaluations, result.event_force_evaluations, result.summary.events
        );
        summary.mean_power
    };
    let p1 = power(0.1);
    let p2 = power(0.05);
    let change = (p1 - P_BEFORE).abs() / P_BEFORE;
    let discretisation = (p1 - p2).abs() / p2;
    println!("P(0.1) = {p1:.12e} W, before {P_BEFORE:.12e} W: change {change:.2e}; P(0.05) = {p2:.12e} W: dt error {discretisation:.2e}");
    assert!(change <= 1e-6, "change {change:.3e}");
    assert!(
        change <= 1e-2 * discretisation,
        "change {change:.3e} against the dt error {discretisation:.3e}"
    );
}
