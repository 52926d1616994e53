//! A demonstration in the layout of Fig. 3.20: the hemisphere (a = 5 m) with Coulomb damping
//! of constant force Φ in the regular wave of §3.7.6 (A_w = 0.667 m, T = 9 s), computed by the
//! `wec-time` Cummins solver with exact stick–slip (3.52), (3.92). Above: ξ' and f_e (MN);
//! below: ξ. (The chapter's Fig. 3.20 uses the hydraulic PTO, whose Φ follows the gas
//! pressures; a constant Φ shows the same stick–slip mechanics.)

use anyhow::Result;
use wec_hydro::hemisphere::Hemisphere;
use wec_time::{
    CoulombPto, MemoryFunctions, MemoryOptions, Simulation, SimulationConfig, WaveInput,
};

use super::fig3_15_26::kinematics_panels;
use super::FigureOptions;
use crate::plot::{fmt_fixed, FigureOutput};

/// Coulomb force level of the demonstration [N].
pub const FORCE: f64 = 1.5e5;

/// Build the figure.
pub fn build(opts: &FigureOptions) -> Result<Vec<FigureOutput>> {
    let h = Hemisphere::new(5.0, wec_waves::SEA_WATER_DENSITY, wec_waves::GRAVITY)?;
    let mem = MemoryFunctions::compute(&h, &MemoryOptions::default())?;
    let period = 9.0;
    let wave = WaveInput::regular(0.667, std::f64::consts::TAU / period, 0.0);
    let duration = if opts.quick { 150.0 } else { 300.0 };
    let cfg = SimulationConfig {
        duration,
        ..Default::default()
    };
    let sim = Simulation::with_memory(&h, &mem, &wave, &cfg)?;
    let r = sim.run(&CoulombPto::single(FORCE, 1.0)?)?;
    let ts = &r.series;
    // The last five periods.
    let t0 = duration - 5.0 * period;
    let keep: Vec<usize> = (0..ts.len()).filter(|&k| ts.time[k] >= t0).collect();
    let t: Vec<f64> = keep.iter().map(|&k| ts.time[k]).collect();
    let v: Vec<f64> = keep.iter().map(|&k| ts.velocity[0][k]).collect();
    let fe: Vec<f64> = keep.iter().map(|&k| ts.excitation[0][k] / 1e6).collect();
    let x: Vec<f64> = keep.iter().map(|&k| ts.position[0][k]).collect();
    let p_kw = r.summary.mean_pto_power / 1e3;
    // The layout and colours of Figs 3.20–3.21.
    let title = format!(
        "Coulomb damping Φ = {} kN, R = 1, Aw = 0.667 m, T = 9 s: P = {} kW",
        fmt_fixed(FORCE / 1e3, 0),
        fmt_fixed(p_kw, 1)
    );
    let panels = kinematics_panels(&title, &t, v, fe, x, "");
    Ok(vec![FigureOutput {
        stem: "fig3_20_demo".into(),
        panels,
        size: (900, 800),
    }])
}
