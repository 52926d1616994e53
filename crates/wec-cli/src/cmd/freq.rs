//! `wec freq`: frequency-domain response and power of a heaving body (MODEL.md §2, §4). The
//! flags build a one-body [`wec_case::Case`] that `wec_case` runs; this module formats.

use anyhow::{bail, Result};
use clap::Args;
use serde_json::json;
use wec_case::single::{self, OneBodyOptimize};
use wec_case::{Domain, PtoDef, PtoKind, PtoOptimize};
use wec_waves::SeaState;

use super::common::{BodyArgs, PtoArgs, WaveArgs, FLAGS};
use crate::report::Report;
use crate::util::flag_names;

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

impl Optimize {
    fn name(self) -> &'static str {
        match self {
            Optimize::DampingStiffness => "damping,stiffness",
            Optimize::RadiusDamping => "radius,damping",
            Optimize::ExtraMassDamping => "extra-mass,damping",
            Optimize::Damping => "damping",
        }
    }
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

/// The one-body case of the flags, its coefficients chosen (the flags door of `wec freq`).
pub fn case(a: &FreqArgs) -> Result<(wec_case::Case, single::OneBody)> {
    let optimize = a.optimize.as_deref().map(parse_optimize).transpose()?;
    let stiffness = wec_waves::range::finite("--stiffness", a.pto.stiffness)?;
    let sea = a.waves.sea()?;
    if let (SeaState::Irregular { .. }, Some(o)) = (&sea, optimize) {
        if o != Optimize::Damping {
            bail!(
                "--optimize = '{}' is not available for irregular seas: expected damping",
                o.name()
            );
        }
    }
    // Sizing first: it decides the body.
    let mut radius_opt = None;
    if let (Some(Optimize::RadiusDamping), SeaState::Regular { omega, .. }) = (optimize, &sea) {
        if a.body.hydro.is_some() {
            bail!("--optimize radius,damping needs the analytic hemisphere, not --hydro");
        }
        let density = wec_waves::range::positive("--density", a.body.density)?;
        radius_opt = Some(single::resonant_radius(*omega, stiffness, density)?);
    }
    let body = a.body.build(radius_opt)?;
    let (pto_opt, damping) = match optimize {
        None => {
            let Some(c) = a.pto.damping(&body)? else {
                if sea.is_regular() {
                    bail!("give --damping C, --damping-star C* or --optimize ({OPTIMIZE_VALUES})");
                }
                bail!("give --damping C, --damping-star C* or --optimize damping");
            };
            (None, c)
        }
        Some(Optimize::Damping) | Some(Optimize::RadiusDamping) => {
            (Some(OneBodyOptimize::Pto(PtoOptimize::Damping)), 0.0)
        }
        Some(Optimize::DampingStiffness) => (
            Some(OneBodyOptimize::Pto(PtoOptimize::DampingStiffness)),
            0.0,
        ),
        Some(Optimize::ExtraMassDamping) => (Some(OneBodyOptimize::ExtraMassDamping), 0.0),
    };
    let def = PtoDef {
        kind: PtoKind::Linear,
        optimize: match pto_opt {
            Some(OneBodyOptimize::Pto(o)) => Some(o),
            _ => None,
        },
        ..Default::default()
    };
    let mut case = body
        .case(def, damping, stiffness, sea, Domain::Frequency)
        .map_err(|e| flag_names(e, &FLAGS))?;
    single::set_extra_mass(&mut case, a.extra_mass).map_err(|e| flag_names(e, &FLAGS))?;
    wec_case::run::choose_pto_coefficients(&mut case)?;
    if pto_opt == Some(OneBodyOptimize::ExtraMassDamping) {
        single::optimise_extra_mass(&mut case)?;
    }
    Ok((case, body))
}

/// Run `wec freq`.
pub fn run(a: &FreqArgs) -> Result<Report> {
    let (case, body) = case(a)?;
    if case.sea.is_regular() {
        regular(a, &case, &body)
    } else {
        irregular(a, &case, &body)
    }
}

fn regular(a: &FreqArgs, case: &wec_case::Case, body: &single::OneBody) -> Result<Report> {
    let r = single::regular(case)?;
    let (omega, amplitude) = (r.omega, r.amplitude);
    let c_star = body.as_hemisphere().map(|h| r.damping / h.c_star_scale());
    let period = std::f64::consts::TAU / omega;
    let x = r.displacement_amplitude;
    let text = format!(
        "omega = {omega:.6} rad/s (T = {period:.4} s), A_w = {amplitude} m{}\n\
         PTO damping C = {:.6e} N s/m{}, stiffness K = {:.6e} N/m, extra mass = {:.6e} kg\n\
         |X| = {x:.6} m (|X|/A_w = {:.6})\n\
         P = {:.6e} W, P_max = {}, P/P_max = {}\n\
         wave power = {:.6e} W/m, capture width = {:.4} m (L_max = 1/k = {:.4} m)\n",
        body.radius()
            .map(|r| format!(", radius a = {r:.6} m"))
            .unwrap_or_default(),
        r.damping,
        c_star
            .map(|c| format!(" (C* = {c:.4})"))
            .unwrap_or_default(),
        r.stiffness,
        r.extra_mass,
        x / amplitude,
        r.power,
        r.power_max
            .map(|p| format!("{p:.6e} W"))
            .unwrap_or("n/a".into()),
        r.power_max
            .map(|p| format!("{:.6}", r.power / p))
            .unwrap_or("n/a".into()),
        r.wave_power_per_metre,
        r.capture_width,
        r.max_capture_width,
    );
    Ok(Report::new(
        json!({
            "radius": body.radius(),
            "period": period,
            "omega": omega,
            "amplitude": amplitude,
            "damping": r.damping,
            "damping_star": c_star,
            "stiffness": r.stiffness,
            "extra_mass": r.extra_mass,
            "displacement_amplitude": x,
            "power": r.power,
            "power_max": r.power_max,
            "capture_width": r.capture_width,
            "max_capture_width": r.max_capture_width,
            "wave_power_per_metre": r.wave_power_per_metre,
            "optimize": a.optimize,
            "inputs": {"body": body.describe(), "waves": a.waves.describe()},
        }),
        text,
    ))
}

fn irregular(a: &FreqArgs, case: &wec_case::Case, body: &single::OneBody) -> Result<Report> {
    let SeaState::Irregular {
        spectrum,
        components,
        ..
    } = &case.sea
    else {
        unreachable!("irregular branch")
    };
    let s = wec_case::run::frequency(case)?;
    let flux = wec_case::run::wave_power(case);
    let pto = &case.system.ptos[0];
    let extra_mass = case.extra_mass.as_ref().map_or(0.0, |m| m[(0, 0)]);
    let power = s.power[0];
    let text = format!(
        "{} discretised into {} components ({:.4}..{:.4} rad/s)\n\
         PTO damping C = {:.6e} N s/m, K = {:.6e} N/m\n\
         mean power P = {:.6e} W, heave std = {:.4} m, wave power = {flux:.6e} W/m, capture width = {:.4} m\n",
        spectrum.describe(),
        components.len(),
        components.omega.first().copied().unwrap_or(f64::NAN),
        components.omega.last().copied().unwrap_or(f64::NAN),
        pto.damping,
        pto.stiffness,
        power,
        s.std[0],
        power / flux,
    );
    Ok(Report::new(
        json!({
            "radius": body.radius(),
            "spectrum": spectrum.describe(),
            "components": components.len(),
            "damping": pto.damping,
            "stiffness": pto.stiffness,
            "extra_mass": extra_mass,
            "power": power,
            "displacement_std": s.std[0],
            "wave_power_per_metre": flux,
            "capture_width": power / flux,
            "optimize": a.optimize,
            "inputs": {"body": body.describe(), "waves": a.waves.describe()},
        }),
        text,
    ))
}
