//! `wec run CASE.toml`: a multi-body case file, frequency or time domain (MODEL.md §6;
//! (3.74)–(3.77), (3.63), (3.84)–(3.85)). Schema: `docs/case-file.md`.

use std::path::PathBuf;

use anyhow::{Context, Result};
use clap::{Args, ValueEnum};
use nalgebra::DMatrix;
use serde_json::{json, Map, Value};
use wec_freq::{wave_power_per_metre, Device};
use wec_hydro::Hydrodynamics;
use wec_time::{
    Averaging, MemoryFunctions, RadiationMethod, Simulation, SimulationConfig, WaveInput,
};
use wec_waves::components::WaveComponents;

use crate::case::{self, Case, Domain, PtoOptimize, Radiation, Waves};
use crate::report::Report;

/// Override of the case's body-to-body coupling.
#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum OnOff {
    /// Keep the off-diagonal blocks of A, B (and memory functions).
    On,
    /// Drop them.
    Off,
}

/// Arguments of `wec run`.
#[derive(Args, Debug)]
pub struct RunArgs {
    /// The case file (TOML; see docs/case-file.md). Paths inside it are relative to it.
    pub case: PathBuf,
    /// Override `[analysis] coupling`: body-to-body hydrodynamic coupling on or off.
    #[arg(long, value_enum)]
    pub coupling: Option<OnOff>,
    /// Override `[analysis] domain`: `frequency` solves the same case in the frequency
    /// domain (the time settings are then unused); `time` needs them in the case.
    #[arg(long, value_enum)]
    pub domain: Option<DomainArg>,
}

/// Values of `--domain`.
#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum DomainArg {
    /// Frequency domain.
    Frequency,
    /// Time domain (the case must give `[analysis] duration`, …).
    Time,
}

/// Per-DOF and per-PTO statistics of a run.
pub struct Stats {
    /// Per assembly DOF: amplitude (regular: first harmonic; irregular: 2σ) [m, rad].
    pub amplitude: Vec<f64>,
    /// Per DOF: standard deviation [m, rad].
    pub std: Vec<f64>,
    /// Per DOF: phase of the first harmonic relative to the wave elevation at the origin
    /// [deg] (regular waves only).
    pub phase_deg: Vec<Option<f64>>,
    /// Per PTO: mean power [W].
    pub power: Vec<f64>,
    /// Per PTO: stroke amplitude (regular: first harmonic; irregular: 2σ) [m, rad].
    pub stroke_amplitude: Vec<f64>,
    /// Per PTO: stroke standard deviation [m, rad].
    pub stroke_std: Vec<f64>,
}

/// Run `wec run`.
pub fn run(a: &RunArgs) -> Result<Report> {
    let mut case = case::load(&a.case)?;
    if let Some(c) = a.coupling {
        case.coupling = c == OnOff::On;
        case.system = case.system.with_coupling(case.coupling);
    }
    match (a.domain, &case.domain) {
        (Some(DomainArg::Frequency), _) => case.domain = Domain::Frequency,
        (Some(DomainArg::Time), Domain::Frequency) => anyhow::bail!(
            "--domain time: {} has no time-domain settings ([analysis] domain = \"time\", duration, dt, ramp)",
            a.case.display()
        ),
        _ => {}
    }
    choose_pto_coefficients(&mut case)?;
    let (stats, extra) = match &case.domain {
        Domain::Frequency => (frequency(&case)?, Map::new()),
        Domain::Time(_) => time(&case)?,
    };
    let warnings: Vec<String> = extra
        .get("time_domain")
        .and_then(|t| t.get("warnings"))
        .and_then(|w| w.as_array())
        .map(|a| {
            a.iter()
                .filter_map(|x| x.as_str().map(String::from))
                .collect()
        })
        .unwrap_or_default();
    let mut r = report(&case, &stats, extra);
    for w in warnings {
        r.warn(w);
    }
    Ok(r)
}

/// Apply the `optimize` settings of the PTOs, in order (each given the ones before it).
pub fn choose_pto_coefficients(case: &mut Case) -> Result<()> {
    for p in 0..case.system.ptos.len() {
        let Some(opt) = case.optimize[p] else {
            continue;
        };
        let name = case.system.ptos[p].name.clone();
        let ctx = || format!("optimising PTO '{name}'");
        let dev = case.system.device();
        let (c, k) = match (&case.waves, opt) {
            (Waves::Regular { omega, .. }, PtoOptimize::Damping) => (
                dev.optimal_damping(*omega, p).with_context(ctx)?,
                dev.ptos[p].stiffness,
            ),
            (Waves::Regular { omega, .. }, PtoOptimize::DampingStiffness) => {
                dev.optimal_reactive(*omega, p).with_context(ctx)?
            }
            (Waves::Irregular { components, .. }, PtoOptimize::Damping) => (
                dev.optimal_damping_irregular(components, p)
                    .with_context(ctx)?
                    .0,
                dev.ptos[p].stiffness,
            ),
            (Waves::Irregular { .. }, PtoOptimize::DampingStiffness) => {
                anyhow::bail!("PTO '{name}': optimize = \"damping,stiffness\" needs a regular wave")
            }
        };
        case.system.ptos[p].damping = c;
        case.system.ptos[p].stiffness = k;
    }
    Ok(())
}

/// The frequency-domain statistics (3.74)–(3.77) for a regular wave, (3.63) for a sea.
pub fn frequency(case: &Case) -> Result<Stats> {
    let dev: Device<'_> = case.system.device();
    dev.validate()?;
    let n = dev.n();
    let np = dev.ptos.len();
    match &case.waves {
        Waves::Regular { omega, amplitude } => {
            let r = dev.respond(*omega, *amplitude)?;
            let amp: Vec<f64> = r.displacement.iter().map(|x| x.norm()).collect();
            Ok(Stats {
                std: amp.iter().map(|x| x / 2f64.sqrt()).collect(),
                phase_deg: r
                    .displacement
                    .iter()
                    .map(|x| Some(x.arg().to_degrees()))
                    .collect(),
                amplitude: amp,
                power: r.ptos.iter().map(|p| p.power).collect(),
                stroke_amplitude: r.ptos.iter().map(|p| p.displacement.norm()).collect(),
                stroke_std: r
                    .ptos
                    .iter()
                    .map(|p| p.displacement.norm() / 2f64.sqrt())
                    .collect(),
            })
        }
        Waves::Irregular { components, .. } => {
            // Power and DOF spread exactly as `wec freq` computes them (3.63–3.64).
            let ip = dev.irregular_power(components)?;
            let mut stroke_var = vec![0.0; np];
            for (&w, &amp) in components.omega.iter().zip(&components.amplitude) {
                let r = dev.respond(w, amp)?;
                for (v, p) in stroke_var.iter_mut().zip(&r.ptos) {
                    *v += 0.5 * p.displacement.norm_sqr();
                }
            }
            let std: Vec<f64> = (0..n).map(|i| ip.displacement_std[i]).collect();
            let sstd: Vec<f64> = stroke_var.iter().map(|v| v.sqrt()).collect();
            Ok(Stats {
                amplitude: std.iter().map(|s| 2.0 * s).collect(),
                phase_deg: vec![None; n],
                std,
                power: ip.per_pto.clone(),
                stroke_amplitude: sstd.iter().map(|s| 2.0 * s).collect(),
                stroke_std: sstd,
            })
        }
    }
}

/// The JSON contract: `{"bodies": {NAME: {"heave_amplitude", "heave_std", …}}, "ptos":
/// {NAME: {"mean_power", "relative_amplitude", …}}, "analysis": "frequency"|"time", …}`.
fn report(case: &Case, s: &Stats, extra: Map<String, Value>) -> Report {
    let asm = &case.system.assembly;
    let dofs = asm.dofs().to_vec();
    let mut bodies = Map::new();
    for (bi, b) in asm.bodies().iter().enumerate() {
        let mut o = Map::new();
        for (i, d) in dofs.iter().enumerate() {
            if d.body != bi {
                continue;
            }
            let m = d.mode.name();
            o.insert(format!("{m}_amplitude"), json!(s.amplitude[i]));
            o.insert(format!("{m}_std"), json!(s.std[i]));
            if let Some(p) = s.phase_deg[i] {
                o.insert(format!("{m}_phase_deg"), json!(p));
            }
        }
        bodies.insert(b.name.clone(), Value::Object(o));
    }
    let mut ptos = Map::new();
    for (p, pto) in case.system.ptos.iter().enumerate() {
        ptos.insert(
            pto.name.clone(),
            json!({
                "mean_power": s.power[p],
                "relative_amplitude": s.stroke_amplitude[p],
                "relative_std": s.stroke_std[p],
                "damping": pto.damping,
                "stiffness": pto.stiffness,
            }),
        );
    }
    let total: f64 = s.power.iter().sum();
    let (analysis, domain_json) = match &case.domain {
        Domain::Frequency => ("frequency", Value::Null),
        Domain::Time(t) => (
            "time",
            json!({"dt": t.dt, "duration": t.duration, "ramp": t.ramp,
                   "radiation": format!("{:?}", t.radiation).to_lowercase()}),
        ),
    };
    let (waves_json, wave_text) = match &case.waves {
        Waves::Regular { omega, amplitude } => {
            let flux = wave_power_per_metre(asm, *omega, *amplitude);
            (
                json!({"kind": "regular", "period": std::f64::consts::TAU / omega, "omega": omega,
                       "amplitude": amplitude, "heading_deg": case.system.heading.to_degrees(),
                       "wave_power_per_metre": flux}),
                format!(
                    "regular wave T = {:.4} s, A_w = {amplitude} m ({flux:.6e} W/m)",
                    std::f64::consts::TAU / omega
                ),
            )
        }
        Waves::Irregular {
            spectrum,
            components,
        } => {
            let flux = wec_waves::spectrum::wave_power_per_metre(
                spectrum.as_ref(),
                asm.depth(),
                asm.density(),
                asm.gravity(),
            );
            (
                json!({"kind": "irregular", "spectrum": spectrum.describe(),
                       "components": components.len(),
                       "heading_deg": case.system.heading.to_degrees(),
                       "wave_power_per_metre": flux}),
                format!(
                    "{} in {} components ({flux:.6e} W/m)",
                    spectrum.describe(),
                    components.len()
                ),
            )
        }
    };
    let mut text = String::new();
    if let Some(t) = &case.title {
        text.push_str(&format!("{t}\n"));
    }
    text.push_str(&format!(
        "{analysis} domain, {wave_text}, body-to-body coupling {}\n",
        if case.coupling { "on" } else { "off" }
    ));
    let amp_word = match case.waves {
        Waves::Regular { .. } => "amplitude",
        Waves::Irregular { .. } => "2 sigma",
    };
    for i in 0..dofs.len() {
        text.push_str(&format!(
            "  {:<20} {amp_word} {:.6}, std {:.6}\n",
            asm.dof_labels()[i],
            s.amplitude[i],
            s.std[i]
        ));
    }
    for (p, pto) in case.system.ptos.iter().enumerate() {
        text.push_str(&format!(
            "  PTO {:<16} C = {:.6e}, K = {:.6e}: mean power {:.6e} W, stroke {amp_word} {:.6}\n",
            pto.name, pto.damping, pto.stiffness, s.power[p], s.stroke_amplitude[p]
        ));
    }
    text.push_str(&format!("  total mean power {total:.6e} W\n"));
    let mut json = json!({
        "case": case.path.display().to_string(),
        "title": case.title,
        "analysis": analysis,
        "coupling": case.coupling,
        "bodies": Value::Object(bodies),
        "ptos": Value::Object(ptos),
        "total_power": total,
        "dof_labels": asm.dof_labels(),
        "waves": waves_json,
        "time": domain_json,
        "hydro": case.sources.clone(),
    });
    if let Value::Object(m) = &mut json {
        for (k, v) in extra {
            m.insert(k, v);
        }
    }
    Report::new(json, text)
}

/// The time-domain run (3.84)–(3.85) on the `wec-time` Cummins solver: the assembly's
/// n-DOF memory-function matrix (its off-diagonal blocks present or dropped with the
/// coupling switch), all linear PTOs (relative ones along `e_i − e_j`, (3.70)) and mooring
/// dampers as one damping/stiffness matrix pair, moorings' springs as extra stiffness.
///
/// Statistics: mean PTO power over the solver's averaging window (as `wec time`: after the
/// ramp and the longer of one memory window and a quarter of the run (≤ 300 s), shortened to
/// whole wave periods or whole repeat periods `2π/Δω`); in a regular wave the
/// amplitudes are first harmonics at the wave frequency over the last whole wave periods
/// after the ramp, in a sea `2σ`; standard deviations over all samples after the ramp.
pub fn time(case: &Case) -> Result<(Stats, Map<String, Value>)> {
    let Domain::Time(ts) = &case.domain else {
        anyhow::bail!("not a time-domain case");
    };
    let sys = &case.system;
    let asm = &sys.assembly;
    let n = asm.n_dofs();
    let (components, omega_reg) = match &case.waves {
        Waves::Regular { omega, amplitude } => (
            WaveComponents::regular(*amplitude, *omega, 0.0).with_heading(sys.heading),
            Some(*omega),
        ),
        Waves::Irregular { components, .. } => (components.clone(), None),
    };
    let mut c = DMatrix::<f64>::zeros(n, n);
    let mut k = DMatrix::<f64>::zeros(n, n);
    for p in &sys.ptos {
        let eet = &p.direction * p.direction.transpose();
        c += &eet * p.damping;
        k += &eet * p.stiffness;
    }
    let mooring_damped = sys.mooring_damping.iter().any(|&x| x != 0.0);
    c += &sys.mooring_damping;
    let pto = wec_time::LinearPto::new(c, k)?;
    let config = SimulationConfig {
        dt: ts.dt,
        duration: ts.duration,
        radiation: match ts.radiation {
            Radiation::Convolution => RadiationMethod::Convolution,
            Radiation::StateSpace => RadiationMethod::StateSpace,
        },
        ramp: (ts.ramp > 0.0).then_some(ts.ramp),
        // As `wec time`: after the ramp and the start-up transient, whole (repeat) periods.
        averaging: Averaging::Auto,
        additional_stiffness: sys
            .mooring_stiffness
            .iter()
            .any(|&x| x != 0.0)
            .then(|| sys.mooring_stiffness.clone()),
        ..SimulationConfig::default()
    };
    let memory = MemoryFunctions::compute(asm, &config.memory).context("memory functions")?;
    let sim = Simulation::with_memory(asm, &memory, &WaveInput::Components(components), &config)
        .context("setting up the time-domain run")?;
    let res = sim.run(&pto).context("time-domain run")?;
    let series = &res.series;
    let t = &series.time;
    let (a0, a1) = (res.summary.averaging_start, res.summary.averaging_end);
    // Per-PTO power: the solver's exact integral when it is the only dissipator, else the
    // trapezoid of −f_p·ξ' over the recorded samples of the same window.
    let strokes: Vec<(Vec<f64>, Vec<f64>)> = sys
        .ptos
        .iter()
        .map(|p| {
            let proj = |v: &Vec<Vec<f64>>| -> Vec<f64> {
                (0..t.len())
                    .map(|s| (0..n).map(|i| p.direction[i] * v[i][s]).sum())
                    .collect()
            };
            (proj(&series.position), proj(&series.velocity))
        })
        .collect();
    let power: Vec<f64> = if sys.ptos.len() == 1 && !mooring_damped {
        vec![res.summary.mean_pto_power]
    } else {
        sys.ptos
            .iter()
            .zip(&strokes)
            .map(|(p, (y, u))| {
                let f: Vec<f64> = (0..t.len())
                    .map(|s| (p.damping * u[s] + p.stiffness * y[s]) * u[s])
                    .collect();
                window_mean(t, &f, a0, a1)
            })
            .collect()
    };
    let after = |v: &[f64]| -> Vec<f64> {
        t.iter()
            .zip(v)
            .filter(|(&ti, _)| ti >= ts.ramp - 1e-9)
            .map(|(_, &x)| x)
            .collect()
    };
    let std_of = |v: &[f64]| std_dev(&after(v));
    let std: Vec<f64> = (0..n).map(|i| std_of(&series.position[i])).collect();
    let stroke_std: Vec<f64> = strokes.iter().map(|(y, _)| std_of(y)).collect();
    let (amplitude, phase_deg, stroke_amplitude, harmonic_window) = match omega_reg {
        Some(w) => {
            let period = std::f64::consts::TAU / w;
            let end = *t.last().unwrap_or(&0.0);
            let whole = ((end - ts.ramp) / period).floor();
            if whole < 1.0 {
                anyhow::bail!(
                    "the run has less than one wave period ({period:.4} s) after the ramp: \
                     lengthen duration"
                );
            }
            let start = end - whole * period;
            let h = |v: &[f64]| first_harmonic(t, v, w, start, end);
            let amp: Vec<(f64, f64)> = (0..n).map(|i| h(&series.position[i])).collect();
            (
                amp.iter().map(|a| a.0).collect::<Vec<_>>(),
                amp.iter()
                    .map(|a| Some(a.1.to_degrees()))
                    .collect::<Vec<_>>(),
                strokes.iter().map(|(y, _)| h(y).0).collect::<Vec<_>>(),
                Some((start, end)),
            )
        }
        None => (
            std.iter().map(|s| 2.0 * s).collect(),
            vec![None; n],
            stroke_std.iter().map(|s| 2.0 * s).collect(),
            None,
        ),
    };
    if let Some(path) = &ts.csv {
        series
            .write_csv_file(path)
            .with_context(|| format!("writing {}", path.display()))?;
    }
    let mut extra = Map::new();
    extra.insert(
        "time_domain".into(),
        json!({
            "averaging_start": a0,
            "averaging_end": a1,
            "harmonic_window": harmonic_window.map(|(a, b)| vec![a, b]),
            "memory_window": sim.memory_window(),
            "steps": res.summary.steps,
            "mean_absorbed_power": res.summary.mean_absorbed_power,
            "frequency_domain_power": res.summary.frequency_domain_power,
            "warnings": res.warnings.iter().map(|w| w.message.clone()).collect::<Vec<_>>(),
            "csv": ts.csv.as_ref().map(|p| p.display().to_string()),
        }),
    );
    Ok((
        Stats {
            amplitude,
            std,
            phase_deg,
            power,
            stroke_amplitude,
            stroke_std,
        },
        extra,
    ))
}

/// Population standard deviation.
fn std_dev(v: &[f64]) -> f64 {
    if v.is_empty() {
        return f64::NAN;
    }
    let m = v.iter().sum::<f64>() / v.len() as f64;
    (v.iter().map(|x| (x - m) * (x - m)).sum::<f64>() / v.len() as f64).sqrt()
}

/// Value at `x` of the linear interpolant of `(t, f)` (`t` ascending).
fn lerp(t: &[f64], f: &[f64], x: f64) -> f64 {
    let k = t.partition_point(|&s| s <= x).clamp(1, t.len() - 1);
    let (t0, t1) = (t[k - 1], t[k]);
    let r = if t1 > t0 { (x - t0) / (t1 - t0) } else { 0.0 };
    f[k - 1] + r * (f[k] - f[k - 1])
}

/// `∫_a^b f dt` by the trapezoid rule on the samples, the partial end intervals by linear
/// interpolation.
fn trapezoid(t: &[f64], f: &[f64], a: f64, b: f64) -> f64 {
    if t.len() < 2 || b <= a {
        return 0.0;
    }
    let mut xs = vec![a];
    let mut ys = vec![lerp(t, f, a)];
    for (&ti, &fi) in t.iter().zip(f) {
        if ti > a && ti < b {
            xs.push(ti);
            ys.push(fi);
        }
    }
    xs.push(b);
    ys.push(lerp(t, f, b));
    xs.windows(2)
        .zip(ys.windows(2))
        .map(|(x, y)| 0.5 * (x[1] - x[0]) * (y[0] + y[1]))
        .sum()
}

/// Mean of `f` over `[a, b]`.
fn window_mean(t: &[f64], f: &[f64], a: f64, b: f64) -> f64 {
    trapezoid(t, f, a, b) / (b - a)
}

/// First-harmonic amplitude and phase [rad] of `f` at `omega` over `[a, b]` (a whole number
/// of periods): `X = (2/(b − a)) ∫ f e^{−iωt} dt`, so that `f ≈ Re(X e^{iωt})`.
fn first_harmonic(t: &[f64], f: &[f64], omega: f64, a: f64, b: f64) -> (f64, f64) {
    let fc: Vec<f64> = t
        .iter()
        .zip(f)
        .map(|(&s, &x)| x * (omega * s).cos())
        .collect();
    let fs: Vec<f64> = t
        .iter()
        .zip(f)
        .map(|(&s, &x)| -x * (omega * s).sin())
        .collect();
    let scale = 2.0 / (b - a);
    let x = num_complex::Complex64::new(
        scale * trapezoid(t, &fc, a, b),
        scale * trapezoid(t, &fs, a, b),
    );
    (x.norm(), x.arg())
}
