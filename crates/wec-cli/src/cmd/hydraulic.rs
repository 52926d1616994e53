//! `wec time --pto hydraulic …`: the hydraulic PTO of §3.7 (MODEL.md §7) — ram, rectifying
//! valves, HP/LP gas accumulators, machine flow q_m = G Sc² (p1 − p2) (3.97), Coulomb damping
//! with latching (R ≥ 1), the Θ iteration to the target gas temperature, and the optimisation
//! of the control parameter G.

use std::io::IsTerminal;

use anyhow::{bail, Context, Result};
use clap::{Args, ValueEnum};
use serde_json::json;
use wec_time::hydraulic::{
    optimize_control_g, run_hydraulic, GSearch, HydraulicConfig, HydraulicError, HydraulicRun,
    ThermalOptions,
};
use wec_time::{
    Averaging, MemoryFunctions, RadiationMethod, Simulation, SimulationConfig, TimeSeries,
};

use super::common::Sea;
use super::time::{wave_input, RadiationArg, RunSettings, TimeArgs};
use crate::report::Report;
use crate::util::{non_negative, positive};

/// What `--optimize` may optimise.
#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum OptimizeArg {
    /// The control parameter G of q_m = G Sc² (p1 − p2), maximising the mean absorbed power.
    ControlG,
}

/// Flags of the hydraulic PTO (`--pto hydraulic`).
#[derive(Args, Debug, Clone)]
pub struct HydraulicArgs {
    /// Ram (cylinder) cross-section Sc [m²] (`--pto hydraulic`; §3.7.5: 0.01767, §3.7.6: 0.0314).
    #[arg(long, allow_hyphen_values = true)]
    pub ram_area: Option<f64>,
    /// Gas mass in the high-pressure accumulator m1 [kg].
    #[arg(long, allow_hyphen_values = true)]
    pub gas_mass_hp: Option<f64>,
    /// Gas mass in the low-pressure accumulator m2 [kg].
    #[arg(long, allow_hyphen_values = true)]
    pub gas_mass_lp: Option<f64>,
    /// Total gas volume V0 = m1 v1 + m2 v2 [m³].
    #[arg(long, allow_hyphen_values = true)]
    pub gas_volume: Option<f64>,
    /// Control parameter G [s/kg] of q_m = G Sc² (p1 − p2) (3.97); the starting point is not
    /// needed with `--optimize control-g`.
    #[arg(long, allow_hyphen_values = true)]
    pub control_g: Option<f64>,
    /// Target of the time-averaged gas temperatures [K] (nitrogen, R = 296.8 J/(kg K)).
    #[arg(long, default_value_t = 300.0, allow_hyphen_values = true)]
    pub gas_temperature: f64,
    /// Gas pressure limit [bar]; a run that exceeds it stops with an error.
    #[arg(long, default_value_t = 1000.0, allow_hyphen_values = true)]
    pub max_pressure: f64,
    /// Optimise a parameter (Brent's method in ln G).
    #[arg(long, value_enum)]
    pub optimize: Option<OptimizeArg>,
    /// Bracket of `--optimize control-g` as `LO,HI` [s/kg] (default 1e-7,5e-5).
    #[arg(long, value_delimiter = ',', allow_hyphen_values = true)]
    pub control_g_range: Vec<f64>,
}

fn need(flag: &str, v: Option<f64>) -> Result<f64> {
    match v {
        Some(x) => Ok(x),
        None => bail!("{flag} is required for --pto hydraulic"),
    }
}

/// Library errors name the fields by their flag names without the dashes; add them.
fn flagged(e: HydraulicError) -> anyhow::Error {
    const FLAGS: [&str; 10] = [
        "ram-area",
        "gas-mass-hp",
        "gas-mass-lp",
        "gas-volume",
        "control-g",
        "latching-r",
        "gas-temperature",
        "max-pressure",
        "loss-k",
        "fluid-inertia",
    ];
    let mut s = e.to_string();
    for f in FLAGS {
        if s.starts_with(&format!("{f} = ")) || s.contains(&format!(": {f} = ")) {
            s = s.replacen(&format!("{f} = "), &format!("--{f} = "), 1);
        }
    }
    if s.starts_with("dt = ") || s.starts_with("duration = ") {
        s = format!("--{s}");
    }
    anyhow::anyhow!(s)
}

/// Every k-th sample of a series (for `--record-every` in the CSV).
fn decimate(ts: &TimeSeries, k: usize) -> TimeSeries {
    let idx: Vec<usize> = (0..ts.len())
        .filter(|&i| i % k == 0 || i + 1 == ts.len())
        .collect();
    let pick = |v: &Vec<f64>| idx.iter().map(|&i| v[i]).collect::<Vec<f64>>();
    let pick2 = |v: &Vec<Vec<f64>>| v.iter().map(pick).collect::<Vec<_>>();
    TimeSeries {
        dof_labels: ts.dof_labels.clone(),
        rotational: ts.rotational.clone(),
        time: pick(&ts.time),
        position: pick2(&ts.position),
        velocity: pick2(&ts.velocity),
        acceleration: pick2(&ts.acceleration),
        excitation: pick2(&ts.excitation),
        radiation_memory: pick2(&ts.radiation_memory),
        pto_force: pick2(&ts.pto_force),
        pto_power: pick(&ts.pto_power),
        absorbed_power: pick(&ts.absorbed_power),
        held: idx.iter().map(|&i| ts.held[i]).collect(),
        pto_state_names: ts.pto_state_names.clone(),
        pto_states: pick2(&ts.pto_states),
        pto_output_names: ts.pto_output_names.clone(),
        pto_outputs: pick2(&ts.pto_outputs),
    }
}

/// Run `wec time --pto hydraulic`.
pub fn run(a: &TimeArgs, h: &HydraulicArgs) -> Result<Report> {
    if a.force.is_some() {
        bail!("--force is for --pto coulomb (the hydraulic PTO's force is Sc (p1 − p2))");
    }
    if a.linear.damping.is_some() || a.linear.damping_star.is_some() {
        bail!("--damping/--damping-star are for --pto linear or coulomb, not --pto hydraulic");
    }
    let body = a.body.build(None)?;
    let hydro = body.hydro();
    let sea = a.waves.sea()?;
    let wave = wave_input(&sea);
    let RunSettings {
        dt,
        duration,
        memory_window,
        ramp,
    } = a.settings()?;
    // The Θ iteration starts every run at its own mean gas state, so the default window is the
    // whole run; `--average-from` behaves as for the other PTOs.
    let averaging = match a.average_from {
        Some(t) => Averaging::WholePeriodsAfter(non_negative("--average-from", t)?),
        None => Averaging::From(0.0),
    };
    let mut config = HydraulicConfig::new(
        need("--ram-area", h.ram_area)?,
        need("--gas-mass-hp", h.gas_mass_hp)?,
        need("--gas-mass-lp", h.gas_mass_lp)?,
        need("--gas-volume", h.gas_volume)?,
        match (h.control_g, h.optimize) {
            (Some(g), _) => g,
            (None, Some(OptimizeArg::ControlG)) => 1e-6,
            (None, None) => {
                bail!("--control-g is required for --pto hydraulic (or --optimize control-g)")
            }
        },
    )
    .map_err(flagged)?;
    config = config
        .with_latching(a.latching_r)
        .and_then(|c| c.with_gas_temperature(h.gas_temperature))
        .and_then(|c| {
            positive("--max-pressure", h.max_pressure)
                .map_err(|e| HydraulicError::out_of_range("max-pressure", e, "> 0 bar"))?;
            c.with_max_pressure(h.max_pressure * 1e5)
        })
        .map_err(flagged)?;
    let n = hydro.n_dofs();
    let cfg = SimulationConfig {
        dt,
        duration,
        radiation: match a.radiation {
            RadiationArg::Convolution => RadiationMethod::Convolution,
            RadiationArg::StateSpace => RadiationMethod::StateSpace,
        },
        memory_window,
        ramp,
        averaging,
        // Every step: the summary needs the state at the start of the averaging window; the
        // CSV is decimated to --record-every.
        record_every: 1,
        ..Default::default()
    };
    let memory = MemoryFunctions::compute(hydro, &cfg.memory).context("memory functions")?;
    let sim = Simulation::with_memory(hydro, &memory, &wave, &cfg)
        .map_err(|e| flagged(HydraulicError::Time(e)))?;
    let thermal = ThermalOptions::default();
    let mut optimisation = None;
    let run: HydraulicRun = match h.optimize {
        None => run_hydraulic(&sim, &config, 0, n, &thermal).map_err(flagged)?,
        Some(OptimizeArg::ControlG) => {
            let (lo, hi) = match h.control_g_range.as_slice() {
                [] => {
                    let d = GSearch::default();
                    (d.g_lo, d.g_hi)
                }
                [lo, hi] => (
                    positive("--control-g-range LO", *lo)?,
                    positive("--control-g-range HI", *hi)?,
                ),
                other => bail!(
                    "--control-g-range takes two values LO,HI (got {})",
                    other.len()
                ),
            };
            if lo >= hi {
                bail!("--control-g-range = {lo},{hi} is out of range: expected LO < HI");
            }
            let tty = std::io::stderr().is_terminal();
            let mut count = 0usize;
            let m = optimize_control_g(
                |g| {
                    let c = config.with_control_g(g)?;
                    let p = run_hydraulic(&sim, &c, 0, n, &thermal)?.summary.mean_power;
                    count += 1;
                    if tty {
                        eprint!(
                            "\rwec time: optimising control-g: run {count:3}, G = {g:.4e} s/kg, P = {:.4e} W   ",
                            p
                        );
                    }
                    Ok(p)
                },
                lo,
                hi,
                2e-3,
            )
            .map_err(flagged)?;
            if tty {
                eprintln!();
            }
            optimisation = Some(json!({"parameter": "control-g", "range": [lo, hi],
                "evaluations": m.evaluations, "optimum": m.x, "rel_tol": 2e-3}));
            config = config.with_control_g(m.x).map_err(flagged)?;
            run_hydraulic(&sim, &config, 0, n, &thermal).map_err(flagged)?
        }
    };
    let s = &run.summary;
    if let Some(path) = &a.out {
        let mut buf = Vec::new();
        decimate(&run.result.series, a.record_every).write_csv(&mut buf)?;
        crate::util::write_atomic(path, &buf)
            .with_context(|| format!("--out {}", path.display()))?;
    }
    let g = config.machine.control_g().unwrap_or(f64::NAN);
    let th = &run.thermal;
    let waves = match &sea {
        Sea::Regular { omega, amplitude } => format!(
            "regular wave T = {:.4} s, A_w = {amplitude} m",
            std::f64::consts::TAU / omega
        ),
        Sea::Irregular {
            spectrum,
            components,
        } => format!(
            "{} ({} components, seed {})",
            spectrum.describe(),
            components.len(),
            a.waves.seed
        ),
    };
    let rs = &run.result.summary;
    let text = format!(
        "{}\n{waves}, {} steps of {} s, averaged over [{:.1}, {:.1}] s\n\
         mean absorbed power P (3.93–3.94) = {:.6e} W, mean machine power P_m = {:.6e} W \
         (σ(P_m)/P_m = {:.2} %)\n\
         mean p1 = {:.2} bar, mean p2 = {:.2} bar, mean gas temperatures {:.2} K (HP), {:.2} K \
         (LP); Θ iteration: {} runs{}\n\
         largest excursion = {:.4} m, held fraction = {:.4}, control G = {:.4e} s/kg, R = {}\n\
         energy balance (P − P_m − ΔU/Δt)/P = {:.2e}\n",
        run.pto_describe(),
        rs.steps,
        rs.dt,
        rs.averaging_start,
        rs.averaging_end,
        s.mean_power,
        s.machine_power,
        100.0 * s.machine_power_std_ratio(),
        s.p1_mean / 1e5,
        s.p2_mean / 1e5,
        s.t1_mean,
        s.t2_mean,
        th.history.len(),
        if th.converged {
            ""
        } else {
            " (not converged to 0.5 K; best run accepted)"
        },
        s.max_displacement,
        s.held_fraction,
        g,
        config.latching_r,
        s.energy_balance_error,
    );
    let mut report = Report::new(
        json!({
            "mean_power": s.mean_power,
            "machine_power": s.machine_power,
            "machine_power_std_ratio": s.machine_power_std_ratio(),
            "p1_mean_bar": s.p1_mean / 1e5,
            "p2_mean_bar": s.p2_mean / 1e5,
            "max_displacement": s.max_displacement,
            "held_fraction": s.held_fraction,
            "control_g": g,
            "latching_r": config.latching_r,
            "t1_mean": s.t1_mean,
            "t2_mean": s.t2_mean,
            "p1_max_bar": s.p1_max / 1e5,
            "ram_flow_mean": s.ram_flow_mean,
            "machine_flow_mean": s.machine_flow_mean,
            "stored_energy_change": s.stored_energy_change,
            "energy_balance_error": s.energy_balance_error,
            "theta1": th.charge.theta1,
            "theta2": th.charge.theta2,
            "thermal_iterations": th.history.len(),
            "thermal_converged": th.converged,
            "optimization": optimisation,
            "steps": rs.steps,
            "dt": rs.dt,
            "duration": rs.duration,
            "averaging_start": rs.averaging_start,
            "averaging_end": rs.averaging_end,
            "events": rs.events,
            "pto": run.pto_describe(),
            "out": a.out.as_ref().map(|p| p.display().to_string()),
            "inputs": {"body": body.describe(), "waves": a.waves.describe()},
        }),
        text,
    );
    for w in &run.result.warnings {
        report.warn(w.message.clone());
    }
    Ok(report)
}

trait Describe {
    fn pto_describe(&self) -> String;
}

impl Describe for HydraulicRun {
    fn pto_describe(&self) -> String {
        use wec_time::Pto;
        self.pto.describe()
    }
}
