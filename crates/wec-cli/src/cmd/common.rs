//! Flag groups shared by `wec freq` and `wec time`: the body, the waves and the linear PTO.
//! They only parse; the model is built by `wec_case` ([`wec_case::single::OneBody`],
//! [`wec_waves::SeaState`]), which validates and names its fields, renamed here to flags.

use std::path::PathBuf;

use anyhow::{bail, Context, Result};
use clap::{Args, ValueEnum};
use serde_json::{json, Value};
use wec_case::single::OneBody;
use wec_hydro::Mode;
use wec_waves::components::Discretisation;
use wec_waves::{SeaState, SpectrumSpec};

use crate::util::flag_names;

/// Library field names of the body, waves and PTO and their flags.
pub const FLAGS: [(&str, &str); 17] = [
    ("radius", "--radius"),
    ("density", "--density"),
    ("period", "--period"),
    ("amplitude", "--amplitude"),
    ("hs", "--hs"),
    ("te", "--te"),
    ("tp", "--tp"),
    ("gamma", "--gamma"),
    ("omega_min", "--omega-min"),
    ("omega_max", "--omega-max"),
    ("count", "--components"),
    ("damping", "--damping"),
    ("stiffness", "--stiffness"),
    ("extra mass", "--extra-mass"),
    ("force", "--force"),
    ("latching-r", "--latching-r"),
    ("heading", "--heading"),
];

/// The floating body: the analytic hemisphere of `--radius`, or tabulated data `--hydro FILE`.
#[derive(Args, Debug, Clone)]
pub struct BodyArgs {
    /// Hemisphere radius a [m] (> 0).
    #[arg(long, allow_hyphen_values = true)]
    pub radius: Option<f64>,
    /// Hydrodynamic data instead of the analytic hemisphere, any format `wec hydro show`
    /// reads: HydroData JSON (`wec bem --out`), WAMIT (`run.out`, `run.1` or the prefix `run`;
    /// ρ = 1000 kg/m³), a NEMOH directory or its `Nemoh.cal`, AQWA `.AH1`. Checked on import.
    #[arg(long, conflicts_with = "radius")]
    pub hydro: Option<PathBuf>,
    /// Use `--hydro` data even when the import checks call them unusable (`--force` is the
    /// Coulomb force level of `wec time --pto coulomb`).
    #[arg(long, requires = "hydro")]
    pub force_hydro: bool,
    /// The mode of body 1 that the PTO drives when `--hydro` holds several DOFs (surge, sway,
    /// heave, roll, pitch or yaw; default heave); the model keeps that one DOF, as the
    /// chapter's heaving body. The analytic hemisphere heaves only.
    #[arg(long, requires = "hydro")]
    pub mode: Option<String>,
    /// Water density ρ [kg/m³] (hemisphere only; a data file carries its own).
    #[arg(long, default_value_t = wec_waves::SEA_WATER_DENSITY, allow_hyphen_values = true)]
    pub density: f64,
}

impl BodyArgs {
    /// Build the body; `radius_override` replaces `--radius` (used by sizing optimisations).
    pub fn build(&self, radius_override: Option<f64>) -> Result<OneBody> {
        if let Some(path) = &self.hydro {
            let opts = wec_hydro::formats::ReadOptions {
                force: self.force_hydro,
                ..Default::default()
            };
            let d = wec_hydro::formats::read(path, &opts).map_err(|e| {
                anyhow::anyhow!(
                    "--hydro {}: {}",
                    path.display(),
                    e.to_string()
                        .replace("(override with --force)", "(override with --force-hydro)")
                )
            })?;
            let name = self.mode.as_deref().unwrap_or("heave");
            let Some(mode) = Mode::parse(name) else {
                bail!(
                    "--mode = '{name}' is not allowed: expected surge, sway, heave, roll, pitch or yaw"
                );
            };
            // The file's mass is the model's here: check it (the rest was checked on reading).
            let one = d.select_dofs(|dof| dof.body == 0 && dof.mode == mode);
            if one.n() == 1 {
                wec_hydro::validate::check_mass(&one)
                    .with_context(|| format!("--hydro {}", path.display()))?;
            }
            return OneBody::data(&d, mode).with_context(|| format!("--hydro {}", path.display()));
        }
        if let Some(m) = &self.mode {
            bail!("--mode = '{m}' needs --hydro FILE: the analytic hemisphere heaves only");
        }
        let Some(radius) = radius_override.or(self.radius) else {
            wec_waves::range::positive("--density", self.density)?;
            bail!("give --radius R (hemisphere radius in m) or --hydro FILE");
        };
        OneBody::hemisphere(radius, self.density).map_err(|e| flag_names(e, &FLAGS))
    }
}

/// Spectrum families accepted by `--spectrum`.
#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum SpectrumKind {
    /// The chapter's Pierson–Moskowitz in (Hs, Te) (MODEL.md §1).
    Pm,
    /// Pierson–Moskowitz/Bretschneider in (Hs, Tp).
    Bretschneider,
    /// JONSWAP in (Hs, Tp, γ).
    Jonswap,
    /// Tabulated from a two-column CSV (`--spectrum-file`).
    Table,
}

/// The waves: regular (`--period`, `--amplitude`) or irregular (`--spectrum …`).
#[derive(Args, Debug, Clone)]
pub struct WaveArgs {
    /// Regular-wave period T [s] (> 0).
    #[arg(long, conflicts_with = "spectrum", allow_hyphen_values = true)]
    pub period: Option<f64>,
    /// Regular-wave amplitude A_w [m] (> 0).
    #[arg(long, conflicts_with = "spectrum", allow_hyphen_values = true)]
    pub amplitude: Option<f64>,
    /// Irregular sea: spectrum family.
    #[arg(long, value_enum)]
    pub spectrum: Option<SpectrumKind>,
    /// Significant wave height Hs [m].
    #[arg(long, allow_hyphen_values = true)]
    pub hs: Option<f64>,
    /// Energy period Te [s] (`--spectrum pm`).
    #[arg(long, allow_hyphen_values = true)]
    pub te: Option<f64>,
    /// Peak period Tp [s] (`bretschneider`, `jonswap`).
    #[arg(long, allow_hyphen_values = true)]
    pub tp: Option<f64>,
    /// JONSWAP peak enhancement γ (≥ 1).
    #[arg(long, default_value_t = 3.3, allow_hyphen_values = true)]
    pub gamma: f64,
    /// Two-column CSV of ω [rad/s] and S(ω) [m²·s/rad] (`--spectrum table`).
    #[arg(long)]
    pub spectrum_file: Option<PathBuf>,
    /// Lowest component frequency [rad/s]; with `--omega-max` and `--components` replaces the
    /// chapter's discretisation (225 components, Δω = 0.01 rad/s from 0.1√6 rad/s).
    #[arg(long, requires_all = ["omega_max", "components"], allow_hyphen_values = true)]
    pub omega_min: Option<f64>,
    /// Highest component frequency [rad/s].
    #[arg(long, requires_all = ["omega_min", "components"], allow_hyphen_values = true)]
    pub omega_max: Option<f64>,
    /// Number of components.
    #[arg(long, requires_all = ["omega_min", "omega_max"])]
    pub components: Option<usize>,
    /// Seed of the random phases (irregular seas).
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
}

impl WaveArgs {
    fn need(flag: &str, v: Option<f64>, what: &str) -> Result<f64> {
        v.with_context(|| format!("{flag} is required for {what}"))
    }

    /// Build the sea state (validated by [`SeaState`]; errors name the flags).
    pub fn sea(&self) -> Result<SeaState> {
        let Some(kind) = self.spectrum else {
            let t = Self::need(
                "--period",
                self.period,
                "a regular wave (or give --spectrum)",
            )?;
            let a = Self::need("--amplitude", self.amplitude, "a regular wave")?;
            return SeaState::regular(t, a, 0.0).map_err(|e| flag_names(e, &FLAGS));
        };
        let spec = match kind {
            SpectrumKind::Pm => SpectrumSpec::PiersonMoskowitz {
                hs: Self::need("--hs", self.hs, "--spectrum pm")?,
                te: Self::need("--te", self.te, "--spectrum pm")?,
            },
            SpectrumKind::Bretschneider => SpectrumSpec::Bretschneider {
                hs: Self::need("--hs", self.hs, "--spectrum bretschneider")?,
                tp: Self::need("--tp", self.tp, "--spectrum bretschneider")?,
            },
            SpectrumKind::Jonswap => SpectrumSpec::Jonswap {
                hs: Self::need("--hs", self.hs, "--spectrum jonswap")?,
                tp: Self::need("--tp", self.tp, "--spectrum jonswap")?,
                gamma: self.gamma,
            },
            SpectrumKind::Table => {
                let Some(path) = &self.spectrum_file else {
                    bail!("--spectrum-file is required for --spectrum table");
                };
                SpectrumSpec::Table(
                    wec_waves::Tabulated::from_csv_path(path)
                        .with_context(|| format!("--spectrum-file {}", path.display()))?,
                )
            }
        };
        let disc = match (self.omega_min, self.omega_max, self.components) {
            (Some(lo), Some(hi), Some(n)) => {
                Discretisation::band(lo, hi, n).map_err(|e| flag_names(e, &FLAGS))?
            }
            _ => Discretisation::chapter(),
        };
        SeaState::irregular(&spec, disc, self.seed, 0.0).map_err(|e| flag_names(e, &FLAGS))
    }

    /// JSON description of the wave inputs (provenance).
    pub fn describe(&self) -> Value {
        json!({
            "period": self.period, "amplitude": self.amplitude,
            "spectrum": self.spectrum.map(|s| format!("{s:?}").to_lowercase()),
            "hs": self.hs, "te": self.te, "tp": self.tp, "gamma": self.gamma,
            "omega_min": self.omega_min, "omega_max": self.omega_max,
            "components": self.components, "seed": self.seed,
        })
    }
}

/// The linear PTO: damping C (or C*) and stiffness K.
#[derive(Args, Debug, Clone)]
pub struct PtoArgs {
    /// PTO damping C [N·s/m] (≥ 0).
    #[arg(long, conflicts_with = "damping_star", allow_hyphen_values = true)]
    pub damping: Option<f64>,
    /// Dimensionless PTO damping C* = C/(ρ a^{5/2} g^{1/2}) (3.67); hemisphere only.
    #[arg(long, allow_hyphen_values = true)]
    pub damping_star: Option<f64>,
    /// PTO stiffness K [N/m] (may be negative: reactive control).
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
    pub stiffness: f64,
}

impl PtoArgs {
    /// The damping in N·s/m, if given (C* needs the hemisphere's radius and density, (3.67)).
    pub fn damping(&self, body: &OneBody) -> Result<Option<f64>> {
        if let Some(c) = self.damping {
            return Ok(Some(wec_waves::range::non_negative("--damping", c)?));
        }
        if let Some(cs) = self.damping_star {
            let cs = wec_waves::range::non_negative("--damping-star", cs)?;
            let Some(h) = body.as_hemisphere() else {
                bail!("--damping-star needs the hemisphere (--radius); give --damping instead");
            };
            return Ok(Some(cs * h.c_star_scale()));
        }
        Ok(None)
    }
}
