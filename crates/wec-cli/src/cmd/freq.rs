//! `wec freq`: frequency-domain response and power of a heaving body (MODEL.md §2, §4). The
//! flags build a one-body [`wec_case::Case`] that `wec_case` runs; this module formats.

use anyhow::{bail, Context, Result};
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
    #[command(flatten)]
    pub control: ControlArgs,
}

/// Optimal control of the PTO force (MODEL.md §12, `wec_freq::control`).
#[derive(Args, Debug, Clone)]
pub struct ControlArgs {
    /// `optimal`: the PTO force that maximises the mean power under the limits (pseudo-spectral
    /// QP over one wave period; an irregular sea on a periodic grid), instead of a linear law.
    /// `damping`, `pi`: the best linear law under the limits (frequency domain);
    /// `saturated-pi`, `latching`, `declutching`: the best law of that family under the limits
    /// (time-domain runs, a 2-D bounded search; seconds), each with its gap to the optimum.
    #[arg(long, value_enum)]
    pub control: Option<ControlKind>,
    /// With `--control`: the best law of every controller family (damping, pi, saturated-pi,
    /// latching, declutching) and the optimum under the same limits, as `controllers` in
    /// --json and a table.
    #[arg(long, requires = "control")]
    pub compare_controllers: bool,
    /// Largest |PTO force| [N] (> 0), with `--control optimal`.
    #[arg(long, requires = "control", allow_hyphen_values = true)]
    pub max_force: Option<f64>,
    /// Largest |stroke| [m] (> 0), with `--control optimal`.
    #[arg(long, requires = "control", allow_hyphen_values = true)]
    pub max_stroke: Option<f64>,
    /// Largest |stroke velocity| [m/s] (> 0), with `--control optimal`.
    #[arg(long, requires = "control", allow_hyphen_values = true)]
    pub max_velocity: Option<f64>,
    /// Largest |instantaneous PTO power| |force x stroke velocity| [W] (> 0), with `--control
    /// optimal` (non-convex: sequential convex programming; `control.convex_iterations`).
    #[arg(long, requires = "control", allow_hyphen_values = true)]
    pub max_power: Option<f64>,
    /// Number of harmonics K of the control (default: 10 for a regular wave, within the data).
    #[arg(long, requires = "control")]
    pub harmonics: Option<usize>,
    /// Write one period of the optimal force, stroke, velocity and displacement as CSV.
    #[arg(long, requires = "control")]
    pub out: Option<std::path::PathBuf>,
    /// Replay the optimal force open loop in the time domain (Cummins solver, radiation
    /// memory): step min(0.1 s, 0.15/omega_K), ramp 20 s, 200 s of transient, then whole
    /// periods over at least 100 s; adds `replay_power` and `replay_ratio` (to the
    /// frequency-domain power). Costs a time-domain run (milliseconds to seconds).
    #[arg(long, requires = "control")]
    pub replay: bool,
}

/// Values of `--control`.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum ControlKind {
    /// Pseudo-spectral optimal control under force, stroke and velocity limits.
    Optimal,
    /// Damping only, u = -C v.
    Damping,
    /// Damping and stiffness, u = -C v - K y.
    Pi,
    /// PI clipped at the force limit (time domain).
    SaturatedPi,
    /// Damping with latching at the stops (time domain).
    Latching,
    /// Damping declutched on the return strokes (time domain).
    Declutching,
}

impl ControlKind {
    fn structured(self) -> wec_case::structured::ControllerKind {
        use wec_case::structured::ControllerKind as K;
        match self {
            ControlKind::Optimal => K::Optimal,
            ControlKind::Damping => K::Damping,
            ControlKind::Pi => K::Pi,
            ControlKind::SaturatedPi => K::SaturatedPi,
            ControlKind::Latching => K::Latching,
            ControlKind::Declutching => K::Declutching,
        }
    }
}

/// Library field names of the control settings and their flags.
const CONTROL_FLAGS: [(&str, &str); 5] = [
    ("max_force", "--max-force"),
    ("max_stroke", "--max-stroke"),
    ("max_velocity", "--max-velocity"),
    ("max_power", "--max-power"),
    ("harmonics", "--harmonics"),
];

impl ControlArgs {
    /// The control of the flags, if `--control` is given.
    pub fn spec(&self) -> Option<wec_case::ControlSpec> {
        self.control?;
        Some(wec_case::ControlSpec {
            options: wec_freq::control::ControlOptions {
                harmonics: self.harmonics,
                limits: wec_freq::control::PtoLimits {
                    max_force: self.max_force,
                    max_stroke: self.max_stroke,
                    max_velocity: self.max_velocity,
                    max_power: self.max_power,
                },
                ..Default::default()
            },
        })
    }
}

/// The one-body case of the flags, its coefficients chosen (the flags door of `wec freq`).
pub fn case(a: &FreqArgs) -> Result<(wec_case::Case, single::OneBody)> {
    if let Some(spec) = a.control.spec() {
        return controlled_case(a, spec);
    }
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

/// The one-body case of `--control optimal`: the PTO without a law of its own.
fn controlled_case(
    a: &FreqArgs,
    spec: wec_case::ControlSpec,
) -> Result<(wec_case::Case, single::OneBody)> {
    for (given, flag) in [
        (a.optimize.is_some(), "--optimize"),
        (a.pto.damping.is_some(), "--damping"),
        (a.pto.damping_star.is_some(), "--damping-star"),
        (a.pto.stiffness != 0.0, "--stiffness"),
    ] {
        if given {
            bail!("{flag} does not apply with --control optimal (the optimal control sets the PTO force)");
        }
    }
    let sea = a.waves.sea()?;
    let body = a.body.build(None)?;
    let def = PtoDef {
        kind: PtoKind::Linear,
        ..Default::default()
    };
    let mut case = body
        .case(def, 0.0, 0.0, sea, Domain::Frequency)
        .map_err(|e| flag_names(e, &FLAGS))?;
    single::set_extra_mass(&mut case, a.extra_mass).map_err(|e| flag_names(e, &FLAGS))?;
    single::set_control(&mut case, spec).map_err(|e| flag_names(e, &CONTROL_FLAGS))?;
    Ok((case, body))
}

/// Run `wec freq`.
pub fn run(a: &FreqArgs) -> Result<Report> {
    let (mut case, body) = case(a)?;
    if let Some(kind) = a.control.control {
        if kind != ControlKind::Optimal {
            return structured(a, kind, &case, &body);
        }
        return optimal(a, &mut case, &body);
    }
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

/// `--control optimal`: the case's optimal control, run by `wec_case::run` as a case file's.
fn optimal(a: &FreqArgs, case: &mut wec_case::Case, body: &single::OneBody) -> Result<Report> {
    let mut res = wec_case::run(case, None).map_err(|e| flag_names(e, &CONTROL_FLAGS))?;
    let o = res
        .control
        .as_mut()
        .expect("a controlled case has a control outcome");
    let replay_settings = if a.control.replay {
        Some(wec_case::control::replay(case, o).context("--replay")?)
    } else {
        None
    };
    let o = &*o;
    let s = &o.solution;
    let power = res.stats.power[0];
    let x = res.stats.amplitude[0];
    let flux = wec_case::run::wave_power(case);
    let c = wec_case::control::json(case, o);
    let active: Vec<&str> = [
        (s.active.force, "force"),
        (s.active.stroke, "stroke"),
        (s.active.velocity, "velocity"),
        (s.active.power, "power"),
    ]
    .iter()
    .filter(|(b, _)| *b)
    .map(|(_, n)| *n)
    .collect();
    let mut text = format!(
        "optimal control over T = {:.4} s ({} harmonics, {} collocation points, {} iterations{})\n\
         P = {power:.6e} W (unconstrained optimum {}), largest |X| = {x:.6} m, largest |force| = {:.6e} N, largest |power| = {:.6e} W\n\
         active limits: {}\n\
         wave power = {flux:.6e} W/m, capture width = {:.4} m\n",
        o.period(),
        o.harmonics,
        o.collocation,
        s.iterations,
        if s.convex_iterations > 0 {
            format!(", {} sequential convex", s.convex_iterations)
        } else {
            String::new()
        },
        o.unconstrained_w
            .map(|p| format!("{p:.6e} W"))
            .unwrap_or("n/a".into()),
        s.force_max.first().copied().unwrap_or(0.0),
        s.power_peak.first().copied().unwrap_or(0.0),
        if active.is_empty() {
            "none".to_string()
        } else {
            active.join(", ")
        },
        power / flux,
    );
    if let (Some(rp), Some(ts)) = (&o.replay, &replay_settings) {
        text.push_str(&format!(
            "time-domain replay (dt = {:.4} s, {:.1} s, averaged from {:.1} s): P = {:.6e} W, {:.6} of the frequency domain's\n",
            ts.dt(),
            ts.duration(),
            ts.average_from().unwrap_or(0.0),
            rp.mean_power_w,
            rp.ratio
        ));
    }
    if let Some(path) = &a.control.out {
        let bytes = control_csv(case, o);
        crate::util::write_atomic(path, &bytes)
            .with_context(|| format!("--out {}", path.display()))?;
        text.push_str(&format!(
            "one period of the optimal control written to {}\n",
            path.display()
        ));
    }
    let mut json = json!({
        "radius": body.radius(),
        "power": power,
        "displacement_amplitude": x,
        "displacement_std": res.stats.std[0],
        "stroke_max": res.stats.stroke_amplitude[0],
        "power_max": o.unconstrained_w,
        "capture_width": power / flux,
        "wave_power_per_metre": flux,
        "control": c,
        "replay_power": o.replay.as_ref().map(|r| r.mean_power_w),
        "replay_ratio": o.replay.as_ref().map(|r| r.ratio),
        "replay_settings": replay_settings.as_ref().map(|ts| json!({
            "dt": ts.dt(),
            "duration": ts.duration(),
            "ramp": ts.ramp(),
            "average_from": ts.average_from(),
        })),
        "out": a.control.out.as_ref().map(|p| p.display().to_string()),
        "inputs": {"body": body.describe(), "waves": a.waves.describe()},
    });
    insert_regular_wave(&mut json, &case.sea);
    if let (serde_json::Value::Object(m), SeaState::Irregular { spectrum, .. }) =
        (&mut json, &case.sea)
    {
        m.insert("spectrum".into(), json!(spectrum.describe()));
        m.insert("components".into(), json!(o.sea.len()));
    }
    let mut warnings = o.warnings.clone();
    if a.control.compare_controllers {
        let cmp = compare_all(case)?;
        text.push_str(&comparison_text(&cmp));
        if let serde_json::Value::Object(m) = &mut json {
            m.insert("controllers".into(), json!(cmp.controllers));
        }
        warnings.extend(cmp.warnings.into_iter().filter(|w| !o.warnings.contains(w)));
    }
    let mut r = Report::new(json, text);
    for w in &warnings {
        r.warn(w.clone());
    }
    Ok(r)
}

fn compare_all(case: &wec_case::Case) -> Result<wec_case::structured::CaseComparison> {
    wec_case::structured::compare_case(case, &wec_case::structured::ControllerKind::ALL)
        .map_err(|e| flag_names(e, &CONTROL_FLAGS))
        .context("--compare-controllers")
}

/// The table of `--compare-controllers`.
fn comparison_text(c: &wec_case::structured::CaseComparison) -> String {
    let mut s = String::from(
        "controllers under the same limits (P, fraction of the optimum, parameters, largest |force|, |stroke|):\n",
    );
    for r in &c.controllers {
        s.push_str(&format!(
            "  {:13} P = {:.6e} W ({:.4}) {} |F| = {:.4e} N, |y| = {:.4} m [{} domain]\n",
            r.kind.name(),
            r.power_w,
            r.fraction_of_optimum.unwrap_or(f64::NAN),
            law_text(&r.parameters),
            r.force_max_n,
            r.stroke_max_m,
            r.domain
        ));
    }
    for k in &c.infeasible {
        s.push_str(&format!("  {:13} no feasible law found\n", k.name()));
    }
    s
}

fn law_text(p: &wec_case::structured::LawParameters) -> String {
    let mut v = Vec::new();
    if let Some(c) = p.damping {
        v.push(format!("C = {c:.4e} N s/m"));
    }
    if let Some(k) = p.stiffness {
        v.push(format!("K = {k:.4e} N/m"));
    }
    if let Some(f) = p.release_force {
        v.push(format!("F_r = {f:.4e} N"));
    }
    if let Some(x) = p.engage_within {
        v.push(format!("x_on = {x:.4} m"));
    }
    if v.is_empty() {
        "-".into()
    } else {
        v.join(", ")
    }
}

/// `--control damping|pi|saturated-pi|latching|declutching`: the best law of the family
/// under the limits and its gap to the optimum (`wec_case::structured`).
fn structured(
    a: &FreqArgs,
    kind: ControlKind,
    case: &wec_case::Case,
    body: &single::OneBody,
) -> Result<Report> {
    for (given, flag) in [
        (a.control.out.is_some(), "--out"),
        (a.control.replay, "--replay"),
    ] {
        if given {
            bail!("{flag} applies to --control optimal only");
        }
    }
    let k = kind.structured();
    let cmp = if a.control.compare_controllers {
        compare_all(case)?
    } else {
        wec_case::structured::compare_case(case, &[k]).map_err(|e| flag_names(e, &CONTROL_FLAGS))?
    };
    let Some(r) = cmp.controllers.iter().find(|r| r.kind == k) else {
        bail!(
            "--control {}: no law of this family meets the limits (searched over its bounded parameters)",
            k.name()
        );
    };
    let flux = wec_case::run::wave_power(case);
    let lim = case
        .control
        .as_ref()
        .map(|c| c.options.limits.clone())
        .unwrap_or_default();
    let mut text = format!(
        "{} control under the limits (best law found, {} evaluations in the {} domain)\n\
         {}\n\
         P = {:.6e} W = {:.4} of the optimum {:.6e} W, largest |force| = {:.6e} N, largest |stroke| = {:.6} m\n\
         wave power = {flux:.6e} W/m, capture width = {:.4} m\n",
        k.name(),
        r.evaluations,
        r.domain,
        law_text(&r.parameters),
        r.power_w,
        r.fraction_of_optimum.unwrap_or(f64::NAN),
        cmp.optimal.power_w,
        r.force_max_n,
        r.stroke_max_m,
        r.power_w / flux,
    );
    if a.control.compare_controllers {
        text.push_str(&comparison_text(&cmp));
    }
    let mut control = json!(r);
    if let serde_json::Value::Object(m) = &mut control {
        m.insert("optimal_w".into(), json!(cmp.optimal.power_w));
        m.insert("max_force".into(), json!(lim.max_force));
        m.insert("max_stroke".into(), json!(lim.max_stroke));
        m.insert("max_velocity".into(), json!(lim.max_velocity));
        m.insert("period_s".into(), json!(cmp.period_s));
    }
    let mut json = json!({
        "radius": body.radius(),
        "power": r.power_w,
        "displacement_amplitude": r.stroke_max_m,
        "stroke_max": r.stroke_max_m,
        "capture_width": r.power_w / flux,
        "wave_power_per_metre": flux,
        "control": control,
        "controllers": a.control.compare_controllers.then(|| json!(cmp.controllers)),
        "inputs": {"body": body.describe(), "waves": a.waves.describe()},
    });
    insert_regular_wave(&mut json, &case.sea);
    let mut rep = Report::new(json, text);
    for w in &cmp.warnings {
        rep.warn(w.clone());
    }
    Ok(rep)
}

/// One period of an optimal control as CSV (header line, then one row per time).
pub fn control_csv(case: &wec_case::Case, o: &wec_case::control::ControlOutcome) -> Vec<u8> {
    let (names, cols) = o.series(case, o.default_points());
    let mut s = names.join(",");
    s.push('\n');
    let rows = cols.first().map_or(0, |c| c.len());
    for j in 0..rows {
        let row: Vec<String> = cols.iter().map(|c| format!("{:e}", c[j])).collect();
        s.push_str(&row.join(","));
        s.push('\n');
    }
    s.into_bytes()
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

/// The `period`, `omega` and `amplitude` keys of a regular wave, added to a JSON object.
fn insert_regular_wave(json: &mut serde_json::Value, sea: &SeaState) {
    if let (
        serde_json::Value::Object(m),
        SeaState::Regular {
            omega, amplitude, ..
        },
    ) = (json, sea)
    {
        m.insert("period".into(), json!(std::f64::consts::TAU / omega));
        m.insert("omega".into(), json!(omega));
        m.insert("amplitude".into(), json!(amplitude));
    }
}
