//! `wec`: wave energy converter modelling from the command line.
//!
//! Every subcommand accepts `--json` and then prints exactly one JSON object on stdout.
//! Errors go to stderr with exit code 2.

use std::process::ExitCode;

use clap::{Parser, Subcommand};

mod cmd;
mod figures;
mod plot;
mod report;
mod util;

use report::Report;

/// Wave energy converter modelling: hydrodynamics, frequency and time domain, figures.
#[derive(Parser, Debug)]
#[command(name = "wec", version, about, long_about = None)]
struct Cli {
    /// Print exactly one JSON object on stdout instead of text.
    #[arg(long, global = true)]
    json: bool,
    #[command(subcommand)]
    command: Command,
}

// Parsed once per run: the size difference between variants is irrelevant.
#[allow(clippy::large_enum_variant)]
#[derive(Subcommand, Debug)]
enum Command {
    /// Hydrodynamic coefficients (analytic heaving hemisphere, …).
    #[command(subcommand)]
    Hydro(cmd::hydro::HydroCommand),
    /// Frequency-domain response and power of a heaving body (regular or irregular waves).
    Freq(cmd::freq::FreqArgs),
    /// Regenerate the chapter's figures (PNG, SVG and the CSV behind each).
    Figures(cmd::figures::FiguresArgs),
    /// Run a case file (bodies, PTOs, moorings, waves; frequency or time domain).
    Run(cmd::run::RunArgs),
    /// Time-domain (Cummins) simulation: radiation memory, linear or Coulomb/latching PTO.
    Time(cmd::time::TimeArgs),
    /// Boundary-element solver: added mass, damping and excitation of any floating body.
    Bem(cmd::bem::BemArgs),
    /// Convert hydrodynamic data between formats (WAMIT, NEMOH, AQWA, Capytaine .nc, JSON → JSON, WAMIT, .nc).
    Convert(cmd::convert::ConvertArgs),
    /// Plot a file the tool writes (time series, hydrodynamic data, tables) as PNG or SVG.
    Plot(cmd::plot::PlotArgs),
}

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(c) => c,
        Err(e) => {
            // Help and version are not errors; everything else is a usage error (exit 2).
            let code = if e.use_stderr() { 2 } else { 0 };
            let _ = e.print();
            return ExitCode::from(code);
        }
    };
    let result: anyhow::Result<Report> = match &cli.command {
        Command::Hydro(c) => cmd::hydro::run(c),
        Command::Freq(a) => cmd::freq::run(a),
        Command::Figures(a) => cmd::figures::run(a),
        Command::Run(a) => cmd::run::run(a),
        Command::Time(a) => cmd::time::run(a),
        Command::Bem(a) => cmd::bem::run(a),
        Command::Convert(a) => cmd::convert::run(a),
        Command::Plot(a) => cmd::plot::run(a),
    };
    match result {
        Ok(report) => {
            report.print(cli.json);
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::from(2)
        }
    }
}
