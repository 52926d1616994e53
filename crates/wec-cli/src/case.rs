//! Case files for `wec run CASE.toml` (schema in `docs/case-file.md`).
//!
//! A case describes hydrodynamic sources, bodies (active modes, masses, hydrostatics), PTOs
//! between two bodies or to the ground, moorings, the waves and the analysis (frequency or
//! time domain). Parsing is strict: unknown keys, wrong types, unknown bodies or modes and
//! physically invalid values are errors naming the case file and the line. Paths inside a
//! case file are relative to the case file.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use anyhow::{anyhow, bail, Context, Result};
use serde::Deserialize;
use serde_json::Value;
use toml::Spanned;
use wec_freq::multibody::{AssemblyBuilder, BodyMass, BodySpec, Mooring, MultiBody};
use wec_hydro::hemisphere::Hemisphere;
use wec_hydro::wamit::{read_wamit_with, ExcitationKind, WamitOptions};
use wec_hydro::{Dof, HydroData, Hydrodynamics, Mode};
use wec_waves::components::{discretise, Discretisation, WaveComponents};
use wec_waves::spectrum::{Bretschneider, Jonswap, PiersonMoskowitz, Spectrum, Tabulated};

// ---------------------------------------------------------------------------------------------
// The TOML schema (deny_unknown_fields everywhere).

#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
struct CaseToml {
    title: Option<String>,
    #[serde(default)]
    hydro: BTreeMap<String, Spanned<HydroToml>>,
    #[serde(default)]
    body: Vec<Spanned<BodyToml>>,
    #[serde(default)]
    pto: Vec<Spanned<PtoToml>>,
    #[serde(default)]
    mooring: Vec<Spanned<MooringToml>>,
    waves: Option<Spanned<WavesToml>>,
    analysis: Option<Spanned<AnalysisToml>>,
}

#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
struct HydroToml {
    /// WAMIT output prefix (`dir/rm3` for `dir/rm3.1`, `.3`, `.hst`, `.out`, …).
    wamit: Option<String>,
    /// HydroData JSON file (`wec bem --out`).
    json: Option<String>,
    /// The analytic heaving hemisphere.
    hemisphere: Option<HemisphereToml>,
    density: Option<f64>,
    gravity: Option<f64>,
    /// WAMIT excitation: "total" (.3), "froude-krylov" (.3fk), "scattering" (.3sc).
    excitation: Option<String>,
}

#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
struct HemisphereToml {
    radius: f64,
}

#[derive(Deserialize, Debug, Clone)]
#[serde(untagged)]
enum SourceBodyToml {
    Index(i64),
    Name(String),
}

#[derive(Deserialize, Debug, Clone)]
#[serde(untagged)]
enum InertiaToml {
    Diagonal([f64; 3]),
    Full([[f64; 3]; 3]),
}

#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
struct BodyToml {
    name: String,
    hydro: String,
    source_body: Option<SourceBodyToml>,
    modes: Option<Vec<String>>,
    mass: Option<f64>,
    centre_of_gravity: Option<[f64; 3]>,
    inertia: Option<InertiaToml>,
    mass_matrix: Option<[[f64; 6]; 6]>,
    mass_about: Option<[f64; 3]>,
    hydrostatic_stiffness: Option<[[f64; 6]; 6]>,
}

#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
struct PtoToml {
    name: String,
    between: Option<Vec<String>>,
    body: Option<String>,
    mode: Option<String>,
    damping: Option<f64>,
    stiffness: Option<f64>,
    optimize: Option<String>,
}

#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
struct MooringToml {
    body: String,
    mode: Option<String>,
    stiffness: Option<f64>,
    damping: Option<f64>,
}

#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
struct WavesToml {
    kind: String,
    period: Option<f64>,
    amplitude: Option<f64>,
    height: Option<f64>,
    heading: Option<f64>,
    spectrum: Option<String>,
    hs: Option<f64>,
    te: Option<f64>,
    tp: Option<f64>,
    gamma: Option<f64>,
    file: Option<String>,
    components: Option<usize>,
    omega_min: Option<f64>,
    omega_max: Option<f64>,
    seed: Option<u64>,
}

#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
struct AnalysisToml {
    domain: String,
    coupling: Option<bool>,
    dt: Option<f64>,
    duration: Option<f64>,
    ramp: Option<f64>,
    radiation: Option<String>,
    csv: Option<String>,
}

// ---------------------------------------------------------------------------------------------
// The resolved case.

/// How a PTO's coefficients are chosen before the run.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PtoOptimize {
    /// The damping that maximises its power with its stiffness fixed (MODEL.md §2 `C_opt`; an
    /// irregular sea: the best constant C for the sea state, (3.63)).
    Damping,
    /// The reactive optimum (C, K) (3.34–3.35), regular waves only.
    DampingStiffness,
}

/// The waves of a case.
pub enum Waves {
    /// A regular wave.
    Regular {
        /// ω [rad/s].
        omega: f64,
        /// Amplitude A_w [m].
        amplitude: f64,
    },
    /// An irregular sea.
    Irregular {
        /// The spectrum.
        spectrum: Box<dyn Spectrum>,
        /// Its discretisation into seeded components.
        components: WaveComponents,
    },
}

/// The radiation force model of a time-domain run.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Radiation {
    /// Direct convolution with the memory functions (3.43), (3.82).
    Convolution,
    /// A state-space fit of the memory functions.
    StateSpace,
}

/// Time-domain settings.
#[derive(Clone, Debug)]
pub struct TimeSettings {
    /// Time step [s].
    pub dt: f64,
    /// Duration [s].
    pub duration: f64,
    /// Ramp of the excitation [s] (statistics are taken after it).
    pub ramp: f64,
    /// Radiation model.
    pub radiation: Radiation,
    /// Optional CSV of the time series (path resolved against the case file).
    pub csv: Option<PathBuf>,
}

/// Frequency or time domain.
#[derive(Clone, Debug)]
pub enum Domain {
    /// Frequency domain (3.74–3.77, (3.63)).
    Frequency,
    /// Time domain (3.84–3.85).
    Time(TimeSettings),
}

/// A fully resolved, validated case.
pub struct Case {
    /// The case file.
    pub path: PathBuf,
    /// Title, if given.
    pub title: Option<String>,
    /// The linear system (assembly, PTOs, moorings, heading).
    pub system: MultiBody,
    /// Per PTO: how to choose its coefficients (in PTO order).
    pub optimize: Vec<Option<PtoOptimize>>,
    /// The waves.
    pub waves: Waves,
    /// The analysis.
    pub domain: Domain,
    /// Body-to-body hydrodynamic coupling.
    pub coupling: bool,
    /// Provenance of the hydrodynamic sources.
    pub sources: Value,
}

/// Line (1-based) of a byte offset in `text`.
fn line_of(text: &str, offset: usize) -> usize {
    text[..offset.min(text.len())].matches('\n').count() + 1
}

/// Error context "CASE:LINE: …" for a spanned item.
struct Ctx<'a> {
    file: &'a Path,
    text: &'a str,
}

impl Ctx<'_> {
    fn at<T>(&self, s: &Spanned<T>) -> String {
        format!(
            "{}:{}",
            self.file.display(),
            line_of(self.text, s.span().start)
        )
    }
    fn err<T>(&self, s: &Spanned<T>, msg: impl std::fmt::Display) -> anyhow::Error {
        anyhow!("{}: {msg}", self.at(s))
    }
    fn file_err(&self, msg: impl std::fmt::Display) -> anyhow::Error {
        anyhow!("{}: {msg}", self.file.display())
    }
}

fn parse_mode(s: &str) -> Result<Mode> {
    Mode::parse(s)
        .ok_or_else(|| anyhow!("mode '{s}' is not one of surge, sway, heave, roll, pitch, yaw"))
}

fn positive(field: &str, v: f64) -> Result<f64> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        bail!("{field} = {v} is out of range: expected a finite number > 0")
    }
}

fn non_negative(field: &str, v: f64) -> Result<f64> {
    if v.is_finite() && v >= 0.0 {
        Ok(v)
    } else {
        bail!("{field} = {v} is out of range: expected a finite number >= 0")
    }
}

fn finite(field: &str, v: f64) -> Result<f64> {
    if v.is_finite() {
        Ok(v)
    } else {
        bail!("{field} = {v} is out of range: expected a finite number")
    }
}

/// A loaded hydrodynamic source.
enum Source {
    Model(Arc<dyn Hydrodynamics>),
    Data(Box<HydroData>),
}

impl Source {
    fn hydro(&self) -> &dyn Hydrodynamics {
        match self {
            Source::Model(m) => m.as_ref(),
            Source::Data(d) => d.as_ref(),
        }
    }
}

/// Read and resolve a case file.
pub fn load(path: &Path) -> Result<Case> {
    let text = std::fs::read_to_string(path)
        .with_context(|| format!("cannot read the case file {}", path.display()))?;
    parse(path, &text)
}

/// Resolve a case from its text (`path` locates relative paths and names errors).
pub fn parse(path: &Path, text: &str) -> Result<Case> {
    let cx = Ctx { file: path, text };
    let raw: CaseToml = toml::from_str(text).map_err(|e| {
        let line = e.span().map(|s| line_of(text, s.start));
        match line {
            Some(l) => anyhow!("{}:{l}: {}", path.display(), e.message().trim()),
            None => anyhow!("{}: {}", path.display(), e.message().trim()),
        }
    })?;
    let base = path.parent().unwrap_or(Path::new("."));
    let resolve = |p: &str| -> PathBuf {
        let p = Path::new(p);
        if p.is_absolute() {
            p.to_path_buf()
        } else {
            base.join(p)
        }
    };

    // Hydrodynamic sources.
    if raw.hydro.is_empty() {
        return Err(cx.file_err(
            "no [hydro.NAME] table: give at least one hydrodynamic source (wamit, json or hemisphere)",
        ));
    }
    let mut sources: BTreeMap<String, (Source, String)> = BTreeMap::new();
    let mut provenance = serde_json::Map::new();
    for (name, h) in &raw.hydro {
        let hv = h.get_ref();
        let kinds = [
            hv.wamit.is_some(),
            hv.json.is_some(),
            hv.hemisphere.is_some(),
        ]
        .iter()
        .filter(|&&b| b)
        .count();
        if kinds != 1 {
            return Err(cx.err(
                h,
                format!("hydro '{name}': give exactly one of wamit = PREFIX, json = FILE, hemisphere = {{ radius = R }}"),
            ));
        }
        let where_ = cx.at(h);
        let (src, desc) = if let Some(prefix) = &hv.wamit {
            let Some(rho) = hv.density else {
                return Err(cx.err(
                    h,
                    format!("hydro '{name}': density is required for a WAMIT source (WAMIT's outputs are nondimensional)"),
                ));
            };
            let rho = positive(&format!("hydro '{name}' density"), rho)
                .map_err(|e| anyhow!("{where_}: {e}"))?;
            let excitation = match hv.excitation.as_deref() {
                None | Some("total") => ExcitationKind::Total,
                Some("froude-krylov") => ExcitationKind::FroudeKrylov,
                Some("scattering") => ExcitationKind::Scattering,
                Some(o) => {
                    return Err(cx.err(
                        h,
                        format!("hydro '{name}': excitation = '{o}' is not one of total, froude-krylov, scattering"),
                    ))
                }
            };
            let gravity = hv
                .gravity
                .map(|g| positive(&format!("hydro '{name}' gravity"), g))
                .transpose()
                .map_err(|e| anyhow!("{where_}: {e}"))?;
            let p = resolve(prefix);
            let d = read_wamit_with(
                &p,
                &WamitOptions {
                    density: rho,
                    gravity,
                    period_kind: None,
                    excitation,
                },
            )
            .map_err(|e| anyhow!("{where_}: hydro '{name}': {e}"))?;
            let desc = d.source.clone();
            (Source::Data(Box::new(d)), desc)
        } else if let Some(file) = &hv.json {
            if hv.density.is_some() || hv.gravity.is_some() || hv.excitation.is_some() {
                return Err(cx.err(
                    h,
                    format!("hydro '{name}': a HydroData JSON file carries its own density and gravity (remove density/gravity/excitation)"),
                ));
            }
            let p = resolve(file);
            let d = wec_hydro::io::read_hydro_json(&p)
                .map_err(|e| anyhow!("{where_}: hydro '{name}': {e}"))?;
            let desc = format!("HydroData JSON {} ({})", p.display(), d.source);
            (Source::Data(Box::new(d)), desc)
        } else {
            let hemi = hv.hemisphere.as_ref().expect("checked above");
            if hv.excitation.is_some() {
                return Err(cx.err(
                    h,
                    format!("hydro '{name}': excitation applies to WAMIT sources only"),
                ));
            }
            let rho = hv.density.unwrap_or(wec_waves::SEA_WATER_DENSITY);
            let g = hv.gravity.unwrap_or(wec_waves::GRAVITY);
            let m = Hemisphere::new(hemi.radius, rho, g)
                .map_err(|e| anyhow!("{where_}: hydro '{name}': hemisphere {e}"))?;
            let desc = format!(
                "analytic hemisphere, radius {} m, density {rho} kg/m^3, g = {g} m/s^2",
                hemi.radius
            );
            (Source::Model(Arc::new(m)), desc)
        };
        provenance.insert(name.clone(), Value::from(desc.clone()));
        sources.insert(name.clone(), (src, desc));
    }

    // Bodies: resolve source bodies and modes.
    if raw.body.is_empty() {
        return Err(cx.file_err("no [[body]]: a case needs at least one body"));
    }
    struct Resolved {
        source: String,
        source_body: usize,
        modes: Vec<Mode>,
        mass: BodyMass,
        hst: Option<[[f64; 6]; 6]>,
    }
    let mut resolved: Vec<(String, Resolved)> = Vec::new();
    for b in &raw.body {
        let bv = b.get_ref();
        let e = |m: String| cx.err(b, format!("body '{}': {m}", bv.name));
        if bv.name.trim().is_empty() {
            return Err(cx.err(b, "a body needs a non-empty name"));
        }
        if resolved.iter().any(|(n, _)| n == &bv.name) {
            return Err(e("a body with this name is already defined".into()));
        }
        let Some((src, _)) = sources.get(&bv.hydro) else {
            return Err(e(format!(
                "hydro = '{}' is not a [hydro.NAME] of this case (defined: {})",
                bv.hydro,
                sources.keys().cloned().collect::<Vec<_>>().join(", ")
            )));
        };
        let hb = src.hydro().bodies();
        let names: Vec<&str> = hb.iter().map(|x| x.name.as_str()).collect();
        let source_body = match &bv.source_body {
            Some(SourceBodyToml::Index(i)) => {
                if *i < 1 || *i as usize > hb.len() {
                    return Err(e(format!(
                        "source_body = {i} is out of range: 1 to {} (bodies of hydro '{}': {})",
                        hb.len(),
                        bv.hydro,
                        names.join(", ")
                    )));
                }
                *i as usize - 1
            }
            Some(SourceBodyToml::Name(n)) => {
                names.iter().position(|x| x == n).ok_or_else(|| {
                    e(format!(
                        "source_body = '{n}' is not a body of hydro '{}' (bodies: {})",
                        bv.hydro,
                        names.join(", ")
                    ))
                })?
            }
            None => match names.iter().position(|x| *x == bv.name) {
                Some(i) => i,
                None if hb.len() == 1 => 0,
                None => {
                    return Err(e(format!(
                        "hydro '{}' has several bodies ({}); say which with source_body",
                        bv.hydro,
                        names.join(", ")
                    )))
                }
            },
        };
        let modes: Vec<Mode> = match &bv.modes {
            None => vec![Mode::Heave],
            Some(v) => v
                .iter()
                .map(|s| parse_mode(s))
                .collect::<Result<_>>()
                .map_err(|x| e(x.to_string()))?,
        };
        if modes.is_empty() {
            return Err(e(
                "modes is empty: give at least one of surge, sway, heave, roll, pitch, yaw".into(),
            ));
        }
        let finite6 = |m: &[[f64; 6]; 6], what: &str| -> Result<()> {
            if m.iter().flatten().all(|x| x.is_finite()) {
                Ok(())
            } else {
                Err(e(format!("{what} has a non-finite entry")))
            }
        };
        let mass = if let Some(mm) = &bv.mass_matrix {
            if bv.mass.is_some() || bv.inertia.is_some() || bv.centre_of_gravity.is_some() {
                return Err(e("give either mass_matrix (and mass_about) or mass/centre_of_gravity/inertia, not both".into()));
            }
            finite6(mm, "mass_matrix")?;
            let about = bv.mass_about.unwrap_or(hb[source_body].reference_point);
            BodyMass::Matrix {
                matrix: Box::new(*mm),
                about,
            }
        } else {
            if bv.mass_about.is_some() {
                return Err(e("mass_about needs mass_matrix".into()));
            }
            match bv.mass {
                None => {
                    if bv.inertia.is_some() || bv.centre_of_gravity.is_some() {
                        return Err(e("inertia and centre_of_gravity need mass".into()));
                    }
                    BodyMass::FromHydro
                }
                Some(m) => {
                    let m = positive("mass", m).map_err(|x| e(x.to_string()))?;
                    if bv.inertia.is_none() && bv.centre_of_gravity.is_none() {
                        BodyMass::Scalar(m)
                    } else {
                        let inertia = match &bv.inertia {
                            None => [[0.0; 3]; 3],
                            Some(InertiaToml::Diagonal(d)) => {
                                [[d[0], 0.0, 0.0], [0.0, d[1], 0.0], [0.0, 0.0, d[2]]]
                            }
                            Some(InertiaToml::Full(f)) => *f,
                        };
                        if inertia.iter().flatten().any(|x| !x.is_finite()) {
                            return Err(e("inertia has a non-finite entry".into()));
                        }
                        let cg = bv
                            .centre_of_gravity
                            .or(hb[source_body].centre_of_gravity)
                            .unwrap_or(hb[source_body].reference_point);
                        BodyMass::Rigid {
                            mass: m,
                            centre_of_gravity: cg,
                            inertia,
                        }
                    }
                }
            }
        };
        if let Some(c) = &bv.hydrostatic_stiffness {
            finite6(c, "hydrostatic_stiffness")?;
        }
        resolved.push((
            bv.name.clone(),
            Resolved {
                source: bv.hydro.clone(),
                source_body,
                modes,
                mass,
                hst: bv.hydrostatic_stiffness,
            },
        ));
    }

    // Reduce tabulated sources to the DOFs used, then assemble.
    let mut builder = AssemblyBuilder::new();
    let mut source_index: BTreeMap<String, usize> = BTreeMap::new();
    for (name, (src, _)) in &sources {
        let used: Vec<Dof> = resolved
            .iter()
            .filter(|(_, r)| &r.source == name)
            .flat_map(|(_, r)| r.modes.iter().map(move |&m| Dof::new(r.source_body, m)))
            .collect();
        if used.is_empty() {
            continue;
        }
        let k = match src {
            Source::Model(m) => builder.source(m.clone()),
            Source::Data(d) => builder.data_source(d.select_dofs(|dof| used.contains(&dof))),
        };
        source_index.insert(name.clone(), k);
    }
    for (name, r) in &resolved {
        builder.body(BodySpec {
            name: name.clone(),
            source: source_index[&r.source],
            source_body: r.source_body,
            modes: r.modes.clone(),
            mass: r.mass.clone(),
            hydrostatic_stiffness: r.hst,
        });
    }

    // Analysis (coupling is needed to build).
    let (domain, coupling) = match &raw.analysis {
        None => (Domain::Frequency, true),
        Some(a) => {
            let av = a.get_ref();
            let e = |m: String| cx.err(a, format!("[analysis]: {m}"));
            let coupling = av.coupling.unwrap_or(true);
            match av.domain.as_str() {
                "frequency" => {
                    for (k, v) in [
                        ("dt", av.dt.is_some()),
                        ("duration", av.duration.is_some()),
                        ("ramp", av.ramp.is_some()),
                        ("radiation", av.radiation.is_some()),
                        ("csv", av.csv.is_some()),
                    ] {
                        if v {
                            return Err(e(format!("{k} applies to domain = \"time\" only")));
                        }
                    }
                    (Domain::Frequency, coupling)
                }
                "time" => {
                    let dt = positive("dt", av.dt.unwrap_or(0.1)).map_err(|x| e(x.to_string()))?;
                    let duration = positive(
                        "duration",
                        av.duration.ok_or_else(|| {
                            e("duration [s] is required for domain = \"time\"".into())
                        })?,
                    )
                    .map_err(|x| e(x.to_string()))?;
                    let ramp = non_negative("ramp", av.ramp.unwrap_or(0.0))
                        .map_err(|x| e(x.to_string()))?;
                    if ramp >= duration {
                        return Err(e(format!(
                            "ramp = {ramp} s must be shorter than duration = {duration} s"
                        )));
                    }
                    if dt > duration / 10.0 {
                        return Err(e(format!(
                            "dt = {dt} s is out of range: at most duration/10 = {} s",
                            duration / 10.0
                        )));
                    }
                    let radiation = match av.radiation.as_deref() {
                        None | Some("convolution") => Radiation::Convolution,
                        Some("state-space") => Radiation::StateSpace,
                        Some(o) => {
                            return Err(e(format!(
                                "radiation = '{o}' is not one of convolution, state-space"
                            )))
                        }
                    };
                    (
                        Domain::Time(TimeSettings {
                            dt,
                            duration,
                            ramp,
                            radiation,
                            csv: av.csv.as_deref().map(resolve),
                        }),
                        coupling,
                    )
                }
                o => return Err(e(format!("domain = '{o}' is not one of frequency, time"))),
            }
        }
    };
    builder.coupling(coupling);
    let assembly = builder.build().map_err(|err| {
        // Point at the body the message names, else at the first body.
        let msg = err.to_string();
        let at = raw
            .body
            .iter()
            .find(|b| msg.contains(&format!("'{}'", b.get_ref().name)))
            .unwrap_or(&raw.body[0]);
        cx.err(at, msg)
    })?;
    let mut system = MultiBody::new(assembly);

    // PTOs.
    let mut optimize = Vec::new();
    let mut pto_names: Vec<String> = Vec::new();
    for p in &raw.pto {
        let pv = p.get_ref();
        let e = |m: String| cx.err(p, format!("PTO '{}': {m}", pv.name));
        if pv.name.trim().is_empty() {
            return Err(cx.err(p, "a PTO needs a non-empty name"));
        }
        if pto_names.contains(&pv.name) {
            return Err(e("a PTO with this name is already defined".into()));
        }
        pto_names.push(pv.name.clone());
        let mode =
            parse_mode(pv.mode.as_deref().unwrap_or("heave")).map_err(|x| e(x.to_string()))?;
        let damping =
            non_negative("damping", pv.damping.unwrap_or(0.0)).map_err(|x| e(x.to_string()))?;
        let stiffness =
            finite("stiffness", pv.stiffness.unwrap_or(0.0)).map_err(|x| e(x.to_string()))?;
        let opt = match pv.optimize.as_deref() {
            None => None,
            Some("damping") => Some(PtoOptimize::Damping),
            Some("damping,stiffness") | Some("stiffness,damping") => {
                Some(PtoOptimize::DampingStiffness)
            }
            Some(o) => {
                return Err(e(format!(
                    "optimize = '{o}' is not one of \"damping\", \"damping,stiffness\""
                )))
            }
        };
        if opt.is_none() && pv.damping.is_none() {
            return Err(e("give damping [N s/m] or optimize = \"damping\"".into()));
        }
        let lp = match (&pv.between, &pv.body) {
            (Some(b), None) => {
                if b.len() != 2 {
                    return Err(e(format!("between needs two body names, got {}", b.len())));
                }
                system
                    .assembly
                    .relative_pto(&pv.name, &b[0], &b[1], mode, damping, stiffness)
                    .map_err(|x| e(x.to_string()))?
            }
            (None, Some(b)) => system
                .assembly
                .ground_pto(&pv.name, b, mode, damping, stiffness)
                .map_err(|x| e(x.to_string()))?,
            _ => return Err(e("give either between = [\"A\", \"B\"] (relative motion) or body = \"A\" (to the ground)".into())),
        };
        system.ptos.push(lp);
        optimize.push(opt);
    }
    for m in &raw.mooring {
        let mv = m.get_ref();
        let e = |x: String| cx.err(m, format!("mooring on '{}': {x}", mv.body));
        let mode =
            parse_mode(mv.mode.as_deref().unwrap_or("heave")).map_err(|x| e(x.to_string()))?;
        let dof = system
            .assembly
            .dof_of(&mv.body, mode)
            .map_err(|x| e(x.to_string()))?;
        system
            .add_mooring(&Mooring {
                dof,
                stiffness: mv.stiffness.unwrap_or(0.0),
                damping: mv.damping.unwrap_or(0.0),
            })
            .map_err(|x| e(x.to_string()))?;
    }

    // Waves.
    let Some(w) = &raw.waves else {
        return Err(cx.file_err("no [waves] table"));
    };
    let wv = w.get_ref();
    let e = |m: String| cx.err(w, format!("[waves]: {m}"));
    let heading_deg = finite("heading", wv.heading.unwrap_or(0.0)).map_err(|x| e(x.to_string()))?;
    system.heading = heading_deg.to_radians();
    let need = |name: &str, v: Option<f64>| -> Result<f64> {
        match v {
            Some(x) => positive(name, x).map_err(|x| e(x.to_string())),
            None => Err(e(format!("{name} is required for kind = \"{}\"", wv.kind))),
        }
    };
    let waves = match wv.kind.as_str() {
        "regular" => {
            for (k, v) in [
                ("spectrum", wv.spectrum.is_some()),
                ("hs", wv.hs.is_some()),
                ("te", wv.te.is_some()),
                ("tp", wv.tp.is_some()),
                ("gamma", wv.gamma.is_some()),
                ("file", wv.file.is_some()),
                ("components", wv.components.is_some()),
                ("omega_min", wv.omega_min.is_some()),
                ("omega_max", wv.omega_max.is_some()),
                ("seed", wv.seed.is_some()),
            ] {
                if v {
                    return Err(e(format!("{k} applies to kind = \"irregular\" only")));
                }
            }
            let t = need("period", wv.period)?;
            let amplitude = match (wv.amplitude, wv.height) {
                (Some(a), None) => need("amplitude", Some(a))?,
                (None, Some(h)) => need("height", Some(h))? / 2.0,
                _ => {
                    return Err(e(
                        "give exactly one of amplitude [m] or height [m] (H = 2 A)".into(),
                    ))
                }
            };
            Waves::Regular {
                omega: std::f64::consts::TAU / t,
                amplitude,
            }
        }
        "irregular" => {
            for (k, v) in [
                ("period", wv.period.is_some()),
                ("amplitude", wv.amplitude.is_some()),
                ("height", wv.height.is_some()),
            ] {
                if v {
                    return Err(e(format!("{k} applies to kind = \"regular\" only")));
                }
            }
            let kind = wv.spectrum.as_deref().unwrap_or("pm");
            let spectrum: Box<dyn Spectrum> = match kind {
                "pm" => {
                    let hs = need("hs", wv.hs)?;
                    match (wv.te, wv.tp) {
                        (Some(te), None) => Box::new(
                            PiersonMoskowitz::new(hs, need("te", Some(te))?).map_err(|x| e(x.to_string()))?,
                        ),
                        (None, Some(tp)) => Box::new(
                            Bretschneider::new(hs, need("tp", Some(tp))?).map_err(|x| e(x.to_string()))?,
                        ),
                        _ => return Err(e("spectrum = \"pm\" needs exactly one of te (energy period, the chapter's form) or tp (peak period) [s]".into())),
                    }
                }
                "jonswap" => {
                    let hs = need("hs", wv.hs)?;
                    let tp = need("tp", wv.tp)?;
                    let gamma =
                        finite("gamma", wv.gamma.unwrap_or(3.3)).map_err(|x| e(x.to_string()))?;
                    Box::new(Jonswap::new(hs, tp, gamma, 0.07, 0.09).map_err(|x| e(x.to_string()))?)
                }
                "table" => {
                    let Some(f) = &wv.file else {
                        return Err(e("spectrum = \"table\" needs file = \"S.csv\" (omega [rad/s], S [m^2 s/rad])".into()));
                    };
                    let p = resolve(f);
                    Box::new(
                        Tabulated::from_csv_path(&p)
                            .map_err(|x| e(format!("{}: {x}", p.display())))?,
                    )
                }
                o => {
                    return Err(e(format!(
                        "spectrum = '{o}' is not one of pm, jonswap, table"
                    )))
                }
            };
            let disc = match (wv.omega_min, wv.omega_max, wv.components) {
                (None, None, None) => Discretisation::chapter(),
                (Some(lo), Some(hi), Some(n)) => {
                    Discretisation::band(lo, hi, n).map_err(|x| e(x.to_string()))?
                }
                _ => return Err(e("give all of omega_min, omega_max and components, or none (the chapter's 225 components from 0.1 sqrt(6) rad/s, step 0.01)".into())),
            };
            let components = discretise(spectrum.as_ref(), &disc, wv.seed.unwrap_or(1))
                .with_heading(system.heading);
            Waves::Irregular {
                spectrum,
                components,
            }
        }
        o => return Err(e(format!("kind = '{o}' is not one of regular, irregular"))),
    };

    // Frequencies inside the data.
    let (lo, hi) = system.assembly.omega_range();
    let check = |w: f64| -> Result<()> {
        if w < lo * (1.0 - 1e-9) || w > hi * (1.0 + 1e-9) {
            Err(e(format!(
                "wave frequency {w:.6} rad/s lies outside the hydrodynamic data ({lo} to {hi} rad/s)"
            )))
        } else {
            Ok(())
        }
    };
    match &waves {
        Waves::Regular { omega, .. } => check(*omega)?,
        Waves::Irregular { components, .. } => {
            for &w in &components.omega {
                check(w)?;
            }
        }
    }
    if matches!(waves, Waves::Irregular { .. })
        && optimize.contains(&Some(PtoOptimize::DampingStiffness))
    {
        return Err(cx.file_err(
            "optimize = \"damping,stiffness\" needs a regular wave (use optimize = \"damping\" in an irregular sea)",
        ));
    }
    Ok(Case {
        path: path.to_path_buf(),
        title: raw.title,
        system,
        optimize,
        waves,
        domain,
        coupling,
        sources: Value::Object(provenance),
    })
}
