//! `wec run CASE.toml`: a multi-body case file, frequency or time domain (MODEL.md §6;
//! (3.74)–(3.77), (3.63), (3.84)–(3.85)). Schema: `docs/case-file.md`.

use std::path::PathBuf;

use anyhow::{Context, Result};
use clap::{Args, ValueEnum};
use serde_json::{json, Value};
use wec_case::Domain;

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
        case.set_coupling(c == OnOff::On);
    }
    match (a.domain, &case.domain) {
        (Some(DomainArg::Frequency), _) => case.use_frequency_domain()?,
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
    // The series are recorded only for `[analysis] csv` (or where the statistics need them).
    if let Domain::Time(ts) = &mut case.domain {
        let csv = ts.csv().is_some();
        *ts = ts.clone().with_series(csv);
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
    if let Some(o) = &results.control {
        if let Some(path) = &a.out {
            crate::util::write_atomic(path, &super::freq::control_csv(&case, o))
                .with_context(|| format!("--out {}", path.display()))?;
        }
    }
    let mut s = wec_case::summary::summary(&case, &results)?;
    if let (Some(out), Some(Value::Object(c))) = (&a.out, s.json.get_mut("control")) {
        c.insert("out".into(), json!(out.display().to_string()));
    }
    let mut r = Report::new(s.json, s.text);
    for w in s.warnings {
        r.warn(w);
    }
    Ok(r)
}
