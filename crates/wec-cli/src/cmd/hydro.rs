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
    /// What a hydrodynamic data file holds (any readable format: HydroData JSON, WAMIT,
    /// NEMOH, AQWA, Capytaine .nc) and the checks on import, in SI units and this project's
    /// convention (exp(+iωt), phases relative to the elevation at the origin).
    Show(ShowArgs),
}

/// Arguments of `wec hydro show`.
#[derive(Args, Debug)]
pub struct ShowArgs {
    /// The file (WAMIT: `.out`, `.1` or the prefix; NEMOH: the directory or `Nemoh.cal`).
    pub file: std::path::PathBuf,
    /// Water density ρ [kg/m³] of a WAMIT file (WAMIT files carry none; default 1000).
    #[arg(long, allow_hyphen_values = true)]
    pub density: Option<f64>,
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
        HydroCommand::Show(a) => show(a),
    }
}

fn show(a: &ShowArgs) -> Result<Report> {
    use wec_hydro::formats::{detect, read_checked, ReadOptions};
    if let Some(r) = a.density {
        positive("--density", r)?;
    }
    let format = detect(&a.file)?;
    // Show reads even data the checks would refuse, and reports why.
    let opts = ReadOptions {
        density: a.density,
        force: true,
        ..Default::default()
    };
    let (d, checks) = read_checked(&a.file, &opts)?;
    let mut v = wec_hydro::io::to_json_value(&d)?;
    let names: Vec<String> = d.bodies.iter().map(|b| b.name.clone()).collect();
    if let serde_json::Value::Object(m) = &mut v {
        let info = m.remove("bodies");
        m.remove("version");
        m.insert("format".into(), json!(format.name()));
        m.insert("bodies".into(), json!(names));
        m.insert("body_info".into(), info.unwrap_or(json!(null)));
        m.insert("checks".into(), checks.to_json());
    }
    let labels: Vec<String> = d
        .dofs
        .iter()
        .map(|&x| wec_hydro::dof::dof_label(&d.bodies, x))
        .collect();
    let (w0, w1) = d.omega_range();
    let mut text = format!(
        "{} ({})\n  source: {}\n  bodies: {}\n  DOFs ({}): {}\n  omega: {} frequencies, {:.6} … {:.6} rad/s (T {:.3} … {:.3} s)\n  headings [deg]: {}\n  depth: {}\n  density: {} kg/m^3, gravity: {} m/s^2\n  A(inf): {}, A(0): {}\n",
        a.file.display(),
        format,
        d.source,
        names.join(", "),
        d.n(),
        labels.join(", "),
        d.omega.len(),
        w0,
        w1,
        std::f64::consts::TAU / w1,
        std::f64::consts::TAU / w0,
        d.headings
            .iter()
            .map(|b| format!("{:.3}", b.to_degrees()))
            .collect::<Vec<_>>()
            .join(", "),
        match d.depth {
            wec_waves::Depth::Infinite => "infinite".to_string(),
            wec_waves::Depth::Finite(h) => format!("{h} m"),
        },
        d.density,
        d.gravity,
        if d.added_mass_infinite.is_some() { "yes" } else { "no" },
        if d.added_mass_zero.is_some() { "yes" } else { "no" },
    );
    if checks.refusals.is_empty() {
        text.push_str("  checks: usable\n");
    } else {
        for r in &checks.refusals {
            text.push_str(&format!(
                "  UNUSABLE (commands refuse it without --force): {r}\n"
            ));
        }
    }
    let mut r = Report::new(v, text);
    for w in &checks.warnings {
        r.warn(w.clone());
    }
    Ok(r)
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
