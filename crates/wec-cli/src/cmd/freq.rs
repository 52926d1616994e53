//! `wec freq`: frequency-domain response and power of a heaving body (MODEL.md §2, §4).

use anyhow::{bail, Result};
use clap::Args;
use serde_json::json;
use wec_freq::{
    capture_width, max_capture_width_heave, resonant_size, wave_power_per_metre, Device, FreqError,
};
use wec_hydro::hemisphere::Hemisphere;

use super::common::{Body, BodyArgs, PtoArgs, Sea, WaveArgs};
use crate::report::Report;
use crate::util::non_negative;

/// What `--optimize` may choose.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Optimize {
    /// The damping C for the given K (MODEL.md §2, C_opt).
    Damping,
    /// The reactive optimum (C, K) of (3.34–3.35).
    DampingStiffness,
    /// The hemisphere radius resonating at the period, then C = B (Exercise 3.1).
    RadiusDamping,
    /// The extra rigid mass m1 + A1 and C (Exercise 3.2).
    ExtraMassDamping,
}

const OPTIMIZE_VALUES: &str = "damping, damping,stiffness, radius,damping, extra-mass,damping";

fn parse_optimize(s: &str) -> Result<Optimize> {
    let norm: Vec<&str> = s.split(',').map(str::trim).collect();
    Ok(match norm.as_slice() {
        ["damping"] => Optimize::Damping,
        ["damping", "stiffness"] | ["stiffness", "damping"] => Optimize::DampingStiffness,
        ["radius", "damping"] | ["damping", "radius"] => Optimize::RadiusDamping,
        ["extra-mass", "damping"] | ["damping", "extra-mass"] => Optimize::ExtraMassDamping,
        _ => bail!("--optimize = '{s}' is not allowed: expected one of {OPTIMIZE_VALUES}"),
    })
}

/// Arguments of `wec freq`.
#[derive(Args, Debug)]
pub struct FreqArgs {
    #[command(flatten)]
    pub body: BodyArgs,
    #[command(flatten)]
    pub waves: WaveArgs,
    #[command(flatten)]
    pub pto: PtoArgs,
    /// Extra rigid mass on the heave DOF, m1 + A1 [kg] (Exercise 3.2).
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
    pub extra_mass: f64,
    /// Optimise: `damping`, `damping,stiffness`, `radius,damping` or `extra-mass,damping`.
    #[arg(long, allow_hyphen_values = true)]
    pub optimize: Option<String>,
}

/// Run `wec freq`.
pub fn run(a: &FreqArgs) -> Result<Report> {
    let optimize = a.optimize.as_deref().map(parse_optimize).transpose()?;
    let extra_mass = non_negative("--extra-mass", a.extra_mass)?;
    let stiffness = a.pto.stiffness()?;
    if a.waves.is_irregular() {
        return irregular(a, optimize, extra_mass, stiffness);
    }
    let sea = a.waves.sea()?;
    let Sea::Regular { omega, amplitude } = sea else {
        unreachable!("regular branch")
    };
    // Sizing first: it decides the body.
    let mut radius_opt = None;
    if optimize == Some(Optimize::RadiusDamping) {
        if a.body.hydro.is_some() {
            bail!("--optimize radius,damping needs the analytic hemisphere, not --hydro");
        }
        let density = crate::util::positive("--density", a.body.density)?;
        let (r, _) = resonant_size(
            |r| {
                Hemisphere::new(r, density, wec_waves::GRAVITY)
                    .map_err(|e| FreqError::Invalid(e.to_string()))
            },
            omega,
            stiffness,
            1e-3,
            1e4,
        )?;
        radius_opt = Some(r);
    }
    let body = a.body.build(radius_opt)?;
    let hydro = body.hydro();
    let mut dev = Device::single(hydro, 0.0, stiffness);
    dev.extra_mass[(0, 0)] = extra_mass;
    match optimize {
        None => {
            let Some(c) = a.pto.damping(&body)? else {
                bail!("give --damping C, --damping-star C* or --optimize ({OPTIMIZE_VALUES})");
            };
            dev.ptos[0].damping = c;
        }
        Some(Optimize::Damping) | Some(Optimize::RadiusDamping) => {
            dev.ptos[0].damping = dev.optimal_damping(omega, 0)?;
        }
        Some(Optimize::DampingStiffness) => {
            let (c, k) = dev.optimal_reactive(omega, 0)?;
            dev.ptos[0].damping = c;
            dev.ptos[0].stiffness = k;
        }
        Some(Optimize::ExtraMassDamping) => {
            let (m, c) = dev.optimal_extra_mass(omega, 0, 0)?;
            dev.extra_mass[(0, 0)] += m;
            dev.ptos[0].damping = c;
        }
    }
    dev.validate()?;
    let r = dev.respond(omega, amplitude)?;
    let p_max = dev.power_max(omega, amplitude)?;
    let p_wave = wave_power_per_metre(hydro, omega, amplitude);
    let width = capture_width(hydro, r.power, omega, amplitude);
    let x = r.displacement[0].norm();
    let pto = &dev.ptos[0];
    let c_star = body.radius().map(|_| match &body {
        Body::Hemisphere(h) => pto.damping / h.c_star_scale(),
        Body::Data(_) => f64::NAN,
    });
    let period = std::f64::consts::TAU / omega;
    let text = format!(
        "omega = {omega:.6} rad/s (T = {period:.4} s), A_w = {amplitude} m{}\n\
         PTO damping C = {:.6e} N s/m{}, stiffness K = {:.6e} N/m, extra mass = {:.6e} kg\n\
         |X| = {x:.6} m (|X|/A_w = {:.6})\n\
         P = {:.6e} W, P_max = {}, P/P_max = {}\n\
         wave power = {p_wave:.6e} W/m, capture width = {width:.4} m (L_max = 1/k = {:.4} m)\n",
        body.radius()
            .map(|r| format!(", radius a = {r:.6} m"))
            .unwrap_or_default(),
        pto.damping,
        c_star
            .map(|c| format!(" (C* = {c:.4})"))
            .unwrap_or_default(),
        pto.stiffness,
        dev.extra_mass[(0, 0)],
        x / amplitude,
        r.power,
        p_max.map(|p| format!("{p:.6e} W")).unwrap_or("n/a".into()),
        p_max
            .map(|p| format!("{:.6}", r.power / p))
            .unwrap_or("n/a".into()),
        max_capture_width_heave(hydro, omega),
    );
    Ok(Report::new(
        json!({
            "radius": body.radius(),
            "period": period,
            "omega": omega,
            "amplitude": amplitude,
            "damping": pto.damping,
            "damping_star": c_star,
            "stiffness": pto.stiffness,
            "extra_mass": dev.extra_mass[(0, 0)],
            "displacement_amplitude": x,
            "power": r.power,
            "power_max": p_max,
            "capture_width": width,
            "max_capture_width": max_capture_width_heave(hydro, omega),
            "wave_power_per_metre": p_wave,
            "optimize": a.optimize,
            "inputs": {"body": body.describe(), "waves": a.waves.describe()},
        }),
        text,
    ))
}

fn irregular(
    a: &FreqArgs,
    optimize: Option<Optimize>,
    extra_mass: f64,
    stiffness: f64,
) -> Result<Report> {
    let body = a.body.build(None)?;
    let hydro = body.hydro();
    let Sea::Irregular {
        spectrum,
        components,
    } = a.waves.sea()?
    else {
        unreachable!("irregular branch")
    };
    let mut dev = Device::single(hydro, 0.0, stiffness);
    dev.extra_mass[(0, 0)] = extra_mass;
    match optimize {
        None => {
            let Some(c) = a.pto.damping(&body)? else {
                bail!("give --damping C, --damping-star C* or --optimize damping");
            };
            dev.ptos[0].damping = c;
        }
        Some(Optimize::Damping) => {
            let (c, _) = dev.optimal_damping_irregular(&components, 0)?;
            dev.ptos[0].damping = c;
        }
        Some(o) => bail!(
            "--optimize = '{}' is not available for irregular seas: expected damping",
            match o {
                Optimize::DampingStiffness => "damping,stiffness",
                Optimize::RadiusDamping => "radius,damping",
                Optimize::ExtraMassDamping => "extra-mass,damping",
                Optimize::Damping => "damping",
            }
        ),
    }
    dev.validate()?;
    let p = dev.irregular_power(&components)?;
    let depth = hydro.depth();
    let flux = wec_waves::spectrum::wave_power_per_metre(
        spectrum.as_ref(),
        depth,
        hydro.density(),
        hydro.gravity(),
    );
    let text = format!(
        "{} discretised into {} components ({:.4}..{:.4} rad/s)\n\
         PTO damping C = {:.6e} N s/m, K = {:.6e} N/m\n\
         mean power P = {:.6e} W, heave std = {:.4} m, wave power = {flux:.6e} W/m, capture width = {:.4} m\n",
        spectrum.describe(),
        components.len(),
        components.omega.first().copied().unwrap_or(f64::NAN),
        components.omega.last().copied().unwrap_or(f64::NAN),
        dev.ptos[0].damping,
        dev.ptos[0].stiffness,
        p.power,
        p.displacement_std[0],
        p.power / flux,
    );
    Ok(Report::new(
        json!({
            "radius": body.radius(),
            "spectrum": spectrum.describe(),
            "components": components.len(),
            "damping": dev.ptos[0].damping,
            "stiffness": dev.ptos[0].stiffness,
            "extra_mass": extra_mass,
            "power": p.power,
            "displacement_std": p.displacement_std[0],
            "wave_power_per_metre": flux,
            "capture_width": p.power / flux,
            "optimize": a.optimize,
            "inputs": {"body": body.describe(), "waves": a.waves.describe()},
        }),
        text,
    ))
}
