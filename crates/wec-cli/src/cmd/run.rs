//! `wec run CASE.toml`: a multi-body case file, frequency or time domain (MODEL.md §6;
//! (3.74)–(3.77), (3.63), (3.84)–(3.85)). Schema: `docs/case-file.md`.

use std::path::PathBuf;

use anyhow::{Context, Result};
use clap::{Args, ValueEnum};
use serde_json::{json, Map, Value};
use wec_case::{Case, Domain, Stats, TimeRun};
use wec_hydro::Hydrodynamics;
use wec_waves::SeaState;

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
    /// With `[control]`: write one period of the optimal PTO forces, strokes, velocities and
    /// DOF displacements as CSV (the time-domain series of a time-domain case go to
    /// `[analysis] csv`).
    #[arg(long)]
    pub out: Option<PathBuf>,
}

/// Values of `--domain`.
#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum DomainArg {
    /// Frequency domain.
    Frequency,
    /// Time domain (the case must give `[analysis] duration`, …).
    Time,
}

/// Run `wec run`.
pub fn run(a: &RunArgs) -> Result<Report> {
    let mut case = wec_case::file::load(&a.case)?;
    if let Some(c) = a.coupling {
        case.coupling = c == OnOff::On;
        case.system = case.system.with_coupling(case.coupling);
    }
    match (a.domain, &case.domain) {
        (Some(DomainArg::Frequency), _) => {
            case.domain = Domain::Frequency;
            case.check()?;
        }
        (Some(DomainArg::Time), Domain::Frequency) => anyhow::bail!(
            "--domain time: {} has no time-domain settings ([analysis] domain = \"time\", duration, dt, ramp)",
            a.case.display()
        ),
        _ => {}
    }
    if a.out.is_some() && case.control.is_none() {
        anyhow::bail!(
            "--out applies to a case with [control] (one period of the optimal control); {} has none (time-domain series go to [analysis] csv)",
            a.case.display()
        );
    }
    let results = wec_case::run(&mut case, None)?;
    if let (Some(tr), Domain::Time(ts)) = (&results.time, &case.domain) {
        if let Some(path) = ts.csv() {
            let mut buf = Vec::new();
            tr.result.series.write_csv(&mut buf)?;
            crate::util::write_atomic(path, &buf)
                .with_context(|| format!("writing {}", path.display()))?;
        }
    }
    let mut extra = match &results.time {
        None => Map::new(),
        Some(tr) => time_json(&case, tr)?,
    };
    if let Some(o) = &results.control {
        if let Some(path) = &a.out {
            crate::util::write_atomic(path, &super::freq::control_csv(&case, o))
                .with_context(|| format!("--out {}", path.display()))?;
        }
        let mut c = wec_case::control::json(&case, o);
        if let Value::Object(m) = &mut c {
            m.insert(
                "out".into(),
                json!(a.out.as_ref().map(|p| p.display().to_string())),
            );
        }
        extra.insert("control".into(), c);
    }
    let mut r = report(&case, &results.stats, extra);
    if let Some(o) = &results.control {
        for w in &o.warnings {
            r.warn(w.clone());
        }
        let s = &o.solution;
        r.text.push_str(&format!(
            "  optimal control over T = {:.4} s ({} harmonics): objective {:.6e} W (unconstrained {}), largest |force| {:.6e} N, largest |stroke| {:.6} m, active limits: force {}, stroke {}, velocity {}\n",
            o.period(),
            o.harmonics,
            s.objective_w,
            o.unconstrained_w.map(|p| format!("{p:.6e} W")).unwrap_or("n/a".into()),
            s.force_max.iter().copied().fold(0.0f64, f64::max),
            s.stroke_max.iter().copied().fold(0.0f64, f64::max),
            s.active.force,
            s.active.stroke,
            s.active.velocity,
        ));
        if let Some(rp) = &o.replay {
            r.text.push_str(&format!(
                "  time-domain replay of the optimal force: {:.6e} W ({:.4} of the frequency domain's {:.6e} W)\n",
                rp.mean_power_w, rp.ratio, rp.frequency_domain_w
            ));
        }
    }
    if let Some(tr) = &results.time {
        for w in &tr.result.warnings {
            r.warn(w.message.clone());
        }
    }
    Ok(r)
}

/// The `time_domain` object of the JSON.
pub(crate) fn time_json(case: &Case, tr: &TimeRun) -> Result<Map<String, Value>> {
    let res = &tr.result;
    let harmonic_window = match case.sea {
        SeaState::Regular { .. } => Some(wec_case::run::harmonic_window(case, tr)?),
        SeaState::Irregular { .. } => None,
    };
    let mut extra = Map::new();
    extra.insert(
        "time_domain".into(),
        json!({
            "averaging_start": res.summary.averaging_start,
            "averaging_end": res.summary.averaging_end,
            "harmonic_window": harmonic_window.map(|(a, b)| vec![a, b]),
            "memory_window": tr.memory_window,
            "steps": res.summary.steps,
            "mean_absorbed_power": res.summary.mean_absorbed_power,
            "frequency_domain_power": res.summary.frequency_domain_power,
            "warnings": res.warnings.iter().map(|w| w.message.clone()).collect::<Vec<_>>(),
            "csv": tr.settings.csv().map(|p| p.display().to_string()),
        }),
    );
    Ok(extra)
}

/// The JSON contract: `{"bodies": {NAME: {"heave_amplitude", "heave_std", …}}, "ptos":
/// {NAME: {"mean_power", "relative_amplitude", …}}, "analysis": "frequency"|"time", …}`.
pub(crate) fn report(case: &Case, s: &Stats, extra: Map<String, Value>) -> Report {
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
        let mut o = json!({
            "kind": s.extra[p].kind,
            "mean_power": s.power[p],
            "relative_amplitude": s.stroke_amplitude[p],
            "relative_std": s.stroke_std[p],
            "damping": pto.damping,
            "stiffness": pto.stiffness,
        });
        if let (Value::Object(m), Value::Object(x)) = (&mut o, json!(s.extra[p])) {
            for (k, v) in x {
                if !v.is_null() {
                    m.insert(k, v);
                }
            }
        }
        ptos.insert(pto.name.clone(), o);
    }
    let total: f64 = s.power.iter().sum();
    let (analysis, domain_json) = match &case.domain {
        Domain::Frequency => ("frequency", Value::Null),
        Domain::Time(t) => (
            "time",
            json!({"dt": t.dt(), "duration": t.duration(), "ramp": t.ramp(),
                   "radiation": format!("{:?}", t.radiation()).to_lowercase()}),
        ),
    };
    let flux = wec_case::run::wave_power(case);
    let (waves_json, wave_text) = match &case.sea {
        SeaState::Regular {
            omega, amplitude, ..
        } => (
            json!({"kind": "regular", "period": std::f64::consts::TAU / omega, "omega": omega,
                       "amplitude": amplitude, "heading_deg": case.system.heading.to_degrees(),
                       "wave_power_per_metre": flux}),
            format!(
                "regular wave T = {:.4} s, A_w = {amplitude} m ({flux:.6e} W/m)",
                std::f64::consts::TAU / omega
            ),
        ),
        SeaState::Irregular {
            spectrum,
            components,
            ..
        } => (
            json!({"kind": "irregular", "spectrum": spectrum.describe(),
                       "components": components.len(),
                       "heading_deg": case.system.heading.to_degrees(),
                       "wave_power_per_metre": flux}),
            format!(
                "{} in {} components ({flux:.6e} W/m)",
                spectrum.describe(),
                components.len()
            ),
        ),
    };
    let mut text = String::new();
    if let Some(t) = &case.title {
        text.push_str(&format!("{t}\n"));
    }
    text.push_str(&format!(
        "{analysis} domain, {wave_text}, body-to-body coupling {}\n",
        if case.coupling { "on" } else { "off" }
    ));
    let amp_word = if case.sea.is_regular() {
        "amplitude"
    } else {
        "2 sigma"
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
    if let Some(d) = s.drag_power {
        text.push_str(&format!("  mean power taken by drag {d:.6e} W\n"));
    }
    let mut json = json!({
        "case": case.path.as_ref().map(|p| p.display().to_string()),
        "title": case.title,
        "analysis": analysis,
        "coupling": case.coupling,
        "bodies": Value::Object(bodies),
        "ptos": Value::Object(ptos),
        "total_power": total,
        "dof_labels": asm.dof_labels(),
        "waves": waves_json,
        "time": domain_json,
        "hydro": json!(case.sources),
    });
    if let Value::Object(m) = &mut json {
        for (k, v) in extra {
            m.insert(k, v);
        }
        if let Some(d) = s.drag_power {
            m.insert("drag_power".into(), json!(d));
        }
    }
    Report::new(json, text)
}
