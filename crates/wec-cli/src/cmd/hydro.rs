//! `wec hydro …`: hydrodynamic coefficients.

use anyhow::{bail, Result};
use clap::{Args, Subcommand};
use serde_json::json;
use wec_hydro::hemisphere::Hemisphere;
use wec_hydro::Hydrodynamics;

use crate::report::Report;
use crate::util::{positive, positive_list};

/// `wec hydro` subcommands.
#[derive(Subcommand, Debug)]
pub enum HydroCommand {
    /// The analytic heaving hemisphere in deep water (Hulme; chapter Table 3.1, MODEL.md §3).
    Hemisphere(HemisphereArgs),
}

/// Arguments of `wec hydro hemisphere`.
#[derive(Args, Debug)]
pub struct HemisphereArgs {
    /// Radius a [m] (> 0).
    #[arg(long, allow_hyphen_values = true)]
    pub radius: f64,
    /// Dimensionless frequencies ka = ω²a/g (comma-separated, > 0).
    #[arg(long, conflicts_with_all = ["omega", "period"], allow_hyphen_values = true)]
    pub ka: Option<String>,
    /// Angular frequencies ω [rad/s] (comma-separated, > 0).
    #[arg(long, conflicts_with_all = ["ka", "period"], allow_hyphen_values = true)]
    pub omega: Option<String>,
    /// Wave periods T [s] (comma-separated, > 0).
    #[arg(long, conflicts_with_all = ["ka", "omega"], allow_hyphen_values = true)]
    pub period: Option<String>,
    /// Water density ρ [kg/m³].
    #[arg(long, default_value_t = wec_waves::SEA_WATER_DENSITY, allow_hyphen_values = true)]
    pub density: f64,
    /// Print the memory function g_r(t) (3.51) and the reconstruction error of A and B
    /// (3.48–3.49) over ka ∈ [0.1, 5] instead of the coefficients.
    #[arg(long, conflicts_with_all = ["ka", "omega", "period"])]
    pub irf: bool,
}

/// Run a `wec hydro` subcommand.
pub fn run(cmd: &HydroCommand) -> Result<Report> {
    match cmd {
        HydroCommand::Hemisphere(a) => hemisphere(a),
    }
}

fn hemisphere(a: &HemisphereArgs) -> Result<Report> {
    let radius = positive("--radius", a.radius)?;
    let density = positive("--density", a.density)?;
    let h = Hemisphere::new(radius, density, wec_waves::GRAVITY)?;
    let g = wec_waves::GRAVITY;
    if a.irf {
        let omegas: Vec<f64> = (0..200)
            .map(|i| (0.1 * 50f64.powf(i as f64 / 199.0) * g / radius).sqrt())
            .collect();
        return super::time::irf_report(&h, &omegas, "ka ∈ [0.1, 5]");
    }
    let omega: Vec<f64> = match (&a.ka, &a.omega, &a.period) {
        (Some(s), None, None) => positive_list("--ka", s)?
            .into_iter()
            .map(|ka| (ka * g / radius).sqrt())
            .collect(),
        (None, Some(s), None) => positive_list("--omega", s)?,
        (None, None, Some(s)) => positive_list("--period", s)?
            .into_iter()
            .map(|t| std::f64::consts::TAU / t)
            .collect(),
        _ => bail!("give exactly one of --ka, --omega or --period"),
    };
    let ka: Vec<f64> = omega.iter().map(|&w| w * w * radius / g).collect();
    let a_star: Vec<f64> = ka
        .iter()
        .map(|&k| wec_hydro::hemisphere::added_mass_star(k))
        .collect();
    let b_star: Vec<f64> = ka
        .iter()
        .map(|&k| wec_hydro::hemisphere::damping_star(k))
        .collect();
    let added: Vec<f64> = omega.iter().map(|&w| h.added_mass(w)[(0, 0)]).collect();
    let damping: Vec<f64> = omega
        .iter()
        .map(|&w| h.radiation_damping(w)[(0, 0)])
        .collect();
    let exc: Vec<f64> = omega
        .iter()
        .map(|&w| h.excitation(w, 0.0)[0].norm())
        .collect();
    let mut text = format!(
        "Heaving hemisphere a = {radius} m, rho = {density} kg/m^3 (deep water, Hulme 1982)\n\
         {:>10} {:>10} {:>8} {:>8} {:>13} {:>13} {:>13}\n",
        "ka", "omega", "A*", "B*", "A [kg]", "B [kg/s]", "|Gamma| [N/m]"
    );
    for i in 0..omega.len() {
        text.push_str(&format!(
            "{:>10.4} {:>10.4} {:>8.4} {:>8.4} {:>13.5e} {:>13.5e} {:>13.5e}\n",
            ka[i], omega[i], a_star[i], b_star[i], added[i], damping[i], exc[i]
        ));
    }
    Ok(Report::new(
        json!({
            "radius": radius,
            "density": density,
            "gravity": g,
            "ka": ka,
            "omega": omega,
            "added_mass_star": a_star,
            "damping_star": b_star,
            "added_mass": added,
            "radiation_damping": damping,
            "excitation_per_amplitude": exc,
        }),
        text,
    ))
}
