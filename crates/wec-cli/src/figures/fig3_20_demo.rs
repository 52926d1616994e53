//! A demonstration in the layout of Fig. 3.20: the hemisphere (a = 5 m) with Coulomb damping
//! of constant force Φ in the regular wave of §3.7.6 (A_w = 0.667 m, T = 9 s), computed by the
//! `wec-time` Cummins solver with exact stick–slip (3.52), (3.92). Above: ξ' and 10 f_e (MN);
//! below: ξ. (The chapter's Fig. 3.20 uses the hydraulic PTO, whose Φ follows the gas
//! pressures; a constant Φ shows the same stick–slip mechanics.)

use anyhow::Result;
use wec_hydro::hemisphere::Hemisphere;
use wec_time::{
    CoulombPto, MemoryFunctions, MemoryOptions, Simulation, SimulationConfig, WaveInput,
};

use super::FigureOptions;
use crate::plot::{FigureOutput, Legend, LinePlot, Series, Stroke};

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
    let fe: Vec<f64> = keep
        .iter()
        .map(|&k| 10.0 * ts.excitation[0][k] / 1e6)
        .collect();
    let x: Vec<f64> = keep.iter().map(|&k| ts.position[0][k]).collect();
    let p_kw = r.summary.mean_pto_power / 1e3;
    let mut top = LinePlot::new(
        &format!(
            "Coulomb damping Φ = {:.0} kN, R = 1, Aw = 0.667 m, T = 9 s: P = {p_kw:.1} kW",
            FORCE / 1e3
        ),
        "t (s)",
        "dξ/dt (m/s), 10 × fe (MN)",
    );
    top.legend = Legend::UpperRight;
    top.series
        .push(Series::line("dξ/dt (m/s)", t.clone(), v).with_colour(0));
    top.series.push(
        Series::line("10 × fe (MN)", t.clone(), fe)
            .with_colour(1)
            .with_stroke(Stroke::Dashed),
    );
    let mut bottom = LinePlot::new("", "t (s)", "ξ (m)");
    bottom.legend = Legend::None;
    bottom
        .series
        .push(Series::line("ξ (m)", t, x).with_colour(0));
    Ok(vec![FigureOutput {
        stem: "fig3_20_demo".into(),
        panels: vec![top, bottom],
        size: (900, 800),
    }])
}
