//! `wec convert IN OUT [--to FORMAT]`: hydrodynamic data from any readable format to any
//! writable one (wec_hydro::formats). OUT is written only when reading, the import checks and
//! encoding all succeeded, and then all-or-nothing (one file renamed into place, or WAMIT's
//! five files staged and moved together).

use std::path::PathBuf;

use anyhow::{anyhow, bail, Context, Result};
use clap::Args;
use serde_json::json;
use wec_hydro::formats::{self, Format, ReadOptions};

use crate::report::Report;
use crate::util::{write_atomic, Staging};

/// Arguments of `wec convert`.
#[derive(Args, Debug)]
pub struct ConvertArgs {
    /// Input: any format `wec hydro show` reads.
    pub input: PathBuf,
    /// Output file (WAMIT: the prefix, or `prefix.out`).
    pub output: PathBuf,
    /// Output format: json, wamit, nc or h5 (default: from OUT's extension: .json, .nc,
    /// .h5, .out/.1 or no extension = wamit).
    #[arg(long)]
    pub to: Option<String>,
    /// Water density ρ [kg/m³] of a WAMIT input (WAMIT files carry none; default 1000).
    #[arg(long, allow_hyphen_values = true)]
    pub density: Option<f64>,
    /// Convert even when the import checks call the input unusable.
    #[arg(long)]
    pub force: bool,
}

fn output_format(a: &ConvertArgs) -> Result<Format> {
    if let Some(t) = &a.to {
        return match Format::parse(t) {
            Some(f) if Format::writable().contains(&f) => Ok(f),
            _ => bail!("--to = '{t}' is not allowed: expected json, wamit, nc or h5"),
        };
    }
    Format::for_output(&a.output).ok_or_else(|| {
        anyhow!(
            "{}: cannot tell the output format from '.{}': give --to json, wamit, nc or h5",
            a.output.display(),
            a.output.extension().unwrap_or_default().to_string_lossy()
        )
    })
}

/// Run `wec convert`.
pub fn run(a: &ConvertArgs) -> Result<Report> {
    let to = output_format(a)?;
    if let Some(r) = a.density {
        crate::util::positive("--density", r)?;
    }
    let from = formats::detect(&a.input)?;
    let opts = ReadOptions {
        density: a.density,
        force: a.force,
        ..Default::default()
    };
    let (data, checks) = formats::read_checked(&a.input, &opts)
        .with_context(|| format!("reading {}", a.input.display()))?;
    let files = if to == Format::BemioH5 {
        // The complete BEMIO file: radiation IRF, state-space fit and excitation IRF
        // (wec_time::bemio) with the coefficients.
        let (data, td) = wec_time::bemio::bemio_time_domain(&data, &Default::default())
            .with_context(|| format!("impulse responses for {}", a.output.display()))?;
        let bytes = wec_hydro::formats::bemio::bemio_h5_bytes(&data, Some(&td))
            .with_context(|| format!("converting to {to}"))?;
        vec![(a.output.clone(), bytes)]
    } else {
        formats::encode(&data, &a.output, to).with_context(|| format!("converting to {to}"))?
    };
    let written: Vec<String> = files.iter().map(|(p, _)| p.display().to_string()).collect();
    if files.len() == 1 {
        let (p, bytes) = &files[0];
        write_atomic(p, bytes)?;
    } else {
        let dir = files[0]
            .0
            .parent()
            .filter(|p| !p.as_os_str().is_empty())
            .map_or_else(|| PathBuf::from("."), PathBuf::from);
        let staging = Staging::new(&dir)?;
        for (p, bytes) in &files {
            let name = p
                .file_name()
                .ok_or_else(|| anyhow!("{}: not a file name", p.display()))?;
            std::fs::write(staging.path().join(name), bytes)
                .with_context(|| format!("writing {}", p.display()))?;
        }
        staging.commit()?;
    }
    let text = format!(
        "{} ({from}) -> {} ({to}): {} DOFs, {} frequencies, {} headings\n",
        a.input.display(),
        written.join(", "),
        data.n(),
        data.omega.len(),
        data.headings.len()
    );
    let mut r = Report::new(
        json!({"input": a.input.display().to_string(), "from": from.name(), "to": to.name(),
               "written": written, "dofs": data.n(), "frequencies": data.omega.len(),
               "headings": data.headings.len(), "checks": checks.to_json()}),
        text,
    );
    for w in checks.warnings {
        r.warn(format!("{}: {w}", a.input.display()));
    }
    Ok(r)
}
