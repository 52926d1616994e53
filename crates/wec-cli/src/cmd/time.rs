//! `wec time`: time-domain (Cummins) simulation of a floating body (MODEL.md §4–5, §7;
//! chapter (3.52), (3.61)–(3.62), (3.92)) with a linear or Coulomb-type PTO; and the memory
//! function report behind `wec hydro hemisphere --irf`.

use anyhow::{bail, Context, Result};
use clap::{Args, ValueEnum};
use serde_json::{json, Value};
use wec_hydro::Hydrodynamics;
use wec_time::memory::MemoryFunctions;
use wec_time::{
    Averaging, CoulombPto, LinearPto, MemoryOptions, Pto, RadiationMethod, Simulation,
    SimulationConfig, WaveInput,
};

use super::common::{Body, BodyArgs, PtoArgs, Sea, WaveArgs};
use crate::report::Report;
use crate::util::{non_negative, positive};

/// Radiation model of the run.
#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum RadiationArg {
    /// Direct convolution with the memory function over a finite window.
    Convolution,
    /// Vector-fitted state-space model of the radiation impedance.
    StateSpace,
}

/// PTO family.
#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum PtoKind {
    /// Linear damper and spring `−C ξ' − K ξ` (`--damping`/`--damping-star`, `--stiffness`).
    Linear,
    /// Coulomb damping `−Φ sign(ξ')` of constant `--force Φ`, held while `|f_h| ≤ R Φ`
    /// (`--latching-r R`, default 1).
    Coulomb,
    /// The hydraulic PTO of §3.7: ram, gas accumulators, q_m = G Sc Φ (`--ram-area`,
    /// `--gas-mass-hp`, `--gas-mass-lp`, `--gas-volume`, `--control-g`); `--latching-r` applies.
    Hydraulic,
}

/// Arguments of `wec time`.
#[derive(Args, Debug)]
pub struct TimeArgs {
    #[command(flatten)]
    pub body: BodyArgs,
    #[command(flatten)]
    pub waves: WaveArgs,
    #[command(flatten)]
    pub linear: PtoArgs,
    #[command(flatten)]
    pub hydraulic: super::hydraulic::HydraulicArgs,
    /// PTO family.
    #[arg(long = "pto", value_enum, default_value_t = PtoKind::Linear)]
    pub pto_kind: PtoKind,
    /// Coulomb force level Φ [N] (`--pto coulomb`, ≥ 0).
    #[arg(long, allow_hyphen_values = true)]
    pub force: Option<f64>,
    /// Latching release factor R ≥ 1 (`--pto coulomb`; 1 = plain Coulomb damping).
    #[arg(long, default_value_t = 1.0, allow_hyphen_values = true)]
    pub latching_r: f64,
    /// Simulated duration [s].
    #[arg(long, default_value_t = 600.0, allow_hyphen_values = true)]
    pub duration: f64,
    /// Time step [s] (the chapter's 0.1 s by default).
    #[arg(long, default_value_t = 0.1, allow_hyphen_values = true)]
    pub dt: f64,
    /// Radiation model.
    #[arg(long, value_enum, default_value_t = RadiationArg::Convolution)]
    pub radiation: RadiationArg,
    /// Convolution window [s]; default: the suggested window of the memory function.
    #[arg(long, allow_hyphen_values = true)]
    pub memory: Option<f64>,
    /// Ramp-in duration of the excitation [s] (half cosine); default none.
    #[arg(long, allow_hyphen_values = true)]
    pub ramp: Option<f64>,
    /// Earliest start of the averaging window [s]; the window is shortened to whole periods
    /// (regular wave) or repeat periods 2π/Δω (equally spaced components). Default: after the
    /// ramp and the longer of one memory window and a quarter of the run (≤ 300 s).
    #[arg(long, allow_hyphen_values = true)]
    pub average_from: Option<f64>,
    /// Write the time series as CSV (columns with units).
    #[arg(long)]
    pub out: Option<std::path::PathBuf>,
    /// Record every k-th step in the CSV (≥ 1).
    #[arg(long, default_value_t = 1)]
    pub record_every: usize,
}

/// The wave input of a sea state of the shared flags.
pub fn wave_input(sea: &Sea) -> WaveInput {
    match sea {
        Sea::Regular { omega, amplitude } => WaveInput::regular(*amplitude, *omega, 0.0),
        Sea::Irregular { components, .. } => WaveInput::Components(components.clone()),
    }
}

/// Build the linear or Coulomb PTO of the flags for `n` DOFs (acting on DOF 0, heave of
/// the hemisphere).
pub fn build_pto(a: &TimeArgs, body: &Body, n: usize) -> Result<Box<dyn Pto>> {
    let on_dof0 = |c: f64, k: f64| -> Result<LinearPto> {
        let mut cv = vec![0.0; n];
        let mut kv = vec![0.0; n];
        cv[0] = c;
        kv[0] = k;
        Ok(LinearPto::diagonal(&cv, &kv)?)
    };
    Ok(match a.pto_kind {
        PtoKind::Linear => {
            if a.force.is_some() {
                bail!("--force is for --pto coulomb");
            }
            let Some(c) = a.linear.damping(body)? else {
                bail!("give --damping C or --damping-star C* for the linear PTO (or --pto coulomb --force PHI)");
            };
            Box::new(on_dof0(c, a.linear.stiffness()?)?)
        }
        PtoKind::Coulomb => {
            let Some(phi) = a.force else {
                bail!("--force PHI (Coulomb force level in N) is required for --pto coulomb");
            };
            let phi = non_negative("--force", phi)?;
            let mut p = CoulombPto::on_dof(n, 0, phi, a.latching_r).map_err(|e| {
                anyhow::anyhow!("{}", e.to_string().replace("latching-r", "--latching-r"))
            })?;
            let c = a.linear.damping(body)?.unwrap_or(0.0);
            let k = a.linear.stiffness()?;
            if c != 0.0 || k != 0.0 {
                p = p.with_linear(on_dof0(c, k)?)?;
            }
            Box::new(p)
        }
        PtoKind::Hydraulic => bail!("the hydraulic PTO is run by `wec time --pto hydraulic`"),
    })
}

/// Validated step, duration and radiation settings shared by every PTO kind.
pub struct RunSettings {
    /// Time step [s].
    pub dt: f64,
    /// Simulated duration [s].
    pub duration: f64,
    /// Convolution window [s], if given.
    pub memory_window: Option<f64>,
    /// Ramp-in time [s], if given.
    pub ramp: Option<f64>,
}

impl TimeArgs {
    /// Check `--dt`, `--duration`, `--record-every`, `--memory` and `--ramp`.
    pub fn settings(&self) -> Result<RunSettings> {
        if self.record_every == 0 {
            bail!("--record-every = 0 is out of range: expected an integer >= 1");
        }
        Ok(RunSettings {
            dt: positive("--dt", self.dt)?,
            duration: positive("--duration", self.duration)?,
            memory_window: self.memory.map(|m| positive("--memory", m)).transpose()?,
            ramp: self.ramp.map(|r| non_negative("--ramp", r)).transpose()?,
        })
    }
}

/// Run `wec time`.
pub fn run(a: &TimeArgs) -> Result<Report> {
    if a.pto_kind == PtoKind::Hydraulic {
        return super::hydraulic::run(a, &a.hydraulic);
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
    let averaging = match a.average_from {
        Some(t) => Averaging::WholePeriodsAfter(non_negative("--average-from", t)?),
        None => Averaging::Auto,
    };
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
        record_every: a.record_every,
        ..Default::default()
    };
    let n = hydro.n_dofs();
    let pto = build_pto(a, &body, n)?;
    let memory = MemoryFunctions::compute(hydro, &cfg.memory).context("memory functions")?;
    let sim = Simulation::with_memory(hydro, &memory, &wave, &cfg).map_err(flag_names)?;
    let res = sim.run(pto.as_ref()).context("time-domain run")?;
    let s = &res.summary;
    if let Some(path) = &a.out {
        let mut buf = Vec::new();
        res.series.write_csv(&mut buf)?;
        crate::util::write_atomic(path, &buf)
            .with_context(|| format!("--out {}", path.display()))?;
    }
    let max_disp: Value = if n == 1 {
        json!(s.max_displacement[0])
    } else {
        json!(s.max_displacement)
    };
    let ss = sim.state_space().map(|f| {
        json!({"order": f.order, "fit_error": f.fit_error, "stable": f.stable,
               "max_pole": f.max_pole})
    });
    let d = sim.memory_diagnostics();
    let fd_text = s
        .frequency_domain_power
        .map(|p| {
            format!(
                "frequency-domain power (3.30/3.63) of the same components = {p:.6e} W \
                 (time/frequency = {:.6})\n",
                s.mean_pto_power / p
            )
        })
        .unwrap_or_default();
    let text = format!(
        "{} on {} DOF(s), {}, {} steps of {} s ({} s), radiation {:?} (memory window {} s)\n\
         averaged over [{:.2}, {:.2}] s:\n\
         mean PTO power (3.29) = {:.6e} W, mean absorbed power (3.28) = {:.6e} W, \
         std of PTO power = {:.6e} W\n\
         largest excursion = {} m, held fraction = {:.4}, stick-slip events = {}\n{fd_text}",
        pto.describe(),
        n,
        match &sea {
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
        },
        s.steps,
        s.dt,
        s.duration,
        cfg.radiation,
        sim.memory_window(),
        s.averaging_start,
        s.averaging_end,
        s.mean_pto_power,
        s.mean_absorbed_power,
        s.pto_power_std,
        s.max_displacement
            .iter()
            .map(|x| format!("{x:.6}"))
            .collect::<Vec<_>>()
            .join(", "),
        s.held_fraction,
        s.events,
    );
    let mut report = Report::new(
        json!({
            "mean_power": s.mean_pto_power,
            "mean_absorbed_power": s.mean_absorbed_power,
            "power_std": s.pto_power_std,
            "max_displacement": max_disp,
            "steps": s.steps,
            "dt": s.dt,
            "duration": s.duration,
            "frequency_domain_power": s.frequency_domain_power,
            "averaging_start": s.averaging_start,
            "averaging_end": s.averaging_end,
            "held_fraction": s.held_fraction,
            "events": s.events,
            "radiation": match a.radiation {
                RadiationArg::Convolution => "convolution",
                RadiationArg::StateSpace => "state-space",
            },
            "memory_window": sim.memory_window(),
            "memory_decay_time": d.decay_time,
            "memory_suggested_window": d.suggested_window,
            "state_space": ss,
            "pto": pto.describe(),
            "out": a.out.as_ref().map(|p| p.display().to_string()),
            "inputs": {"body": body.describe(), "waves": a.waves.describe()},
        }),
        text,
    );
    for w in &res.warnings {
        report.warn(w.message.clone());
    }
    Ok(report)
}

/// Library errors name the library fields; map those that are CLI flags.
fn flag_names(e: wec_time::TimeError) -> anyhow::Error {
    let s = e.to_string();
    let s = if let Some(rest) = s.strip_prefix("dt = ") {
        format!("--dt = {rest}")
    } else if let Some(rest) = s.strip_prefix("duration = ") {
        format!("--duration = {rest}")
    } else if let Some(rest) = s.strip_prefix("memory window = ") {
        format!("--memory = {rest}")
    } else if let Some(rest) = s.strip_prefix("averaging start = ") {
        format!("--average-from = {rest}")
    } else {
        s
    };
    anyhow::anyhow!(s)
}

/// The memory function g_r(t) (3.51) of a model and the reconstruction of A(ω) and B(ω) by
/// (3.48)–(3.49) over the suggested window at the frequencies `omegas` (JSON and text).
pub fn irf_report(hydro: &dyn Hydrodynamics, omegas: &[f64], band: &str) -> Result<Report> {
    let m = MemoryFunctions::compute(hydro, &MemoryOptions::default())?;
    let d = m.diagnostics().clone();
    let window = d.suggested_window;
    let e = m.compare(hydro, omegas, window);
    let rec = m.reconstruct(omegas, window);
    // g sampled every 0.1 s over the horizon.
    let step = (0.1 / m.sample_dt()).round().max(1.0) as usize;
    let times: Vec<f64> = m.times().into_iter().step_by(step).collect();
    let g: Vec<f64> = m.samples(0, 0).into_iter().step_by(step).collect();
    let mut text = format!(
        "memory function g_r(t) = (2/π) ∫ B cos(ωt) dω (3.51): cut-off ω = {:.3} rad/s, Δω = {:.2e} \
         rad/s, neglected tail {:.2e} of ∫|B|\n\
         decay time (|g| < 1 % of max) = {:.2} s, suggested window = {} s (window error bound {:.2e})\n\
         reconstruction over {band} with the suggested window: max relative error of A = {:.3e} \
         (at ω = {:.4}), of B = {:.3e} (at ω = {:.4})\n\
         {:>8} {:>14}\n",
        d.omega_cut,
        d.d_omega,
        d.tail_fraction,
        d.decay_time,
        window,
        d.window_error_bound,
        e.added_mass_error,
        e.added_mass_worst_omega,
        e.damping_error,
        e.damping_worst_omega,
        "t [s]",
        "g_r [kg/s^2]"
    );
    for (t, gv) in times.iter().zip(&g).step_by(5) {
        text.push_str(&format!("{t:>8.2} {gv:>14.6e}\n"));
    }
    let mut report = Report::new(
        json!({
            "time": times,
            "memory_function": g,
            "omega_cut": d.omega_cut,
            "d_omega": d.d_omega,
            "tail_fraction": d.tail_fraction,
            "decay_time": d.decay_time,
            "suggested_window": window,
            "window_error_bound": d.window_error_bound,
            "added_mass_infinite": m.added_mass_infinite()[(0, 0)],
            "reconstruction_band": band,
            "reconstruction_omega": omegas,
            "reconstructed_added_mass": rec.added_mass.iter().map(|a| a[(0, 0)]).collect::<Vec<_>>(),
            "reconstructed_damping": rec.damping.iter().map(|b| b[(0, 0)]).collect::<Vec<_>>(),
            "added_mass_error": e.added_mass_error,
            "damping_error": e.damping_error,
            "added_mass_error_omega": e.added_mass_worst_omega,
            "damping_error_omega": e.damping_worst_omega,
        }),
        text,
    );
    for w in m.warnings() {
        report.warn(w.message.clone());
    }
    Ok(report)
}
