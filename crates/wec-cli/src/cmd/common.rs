//! Flag groups shared by `wec freq` and `wec time`: the body, the waves and the linear PTO.

use std::path::PathBuf;

use anyhow::{bail, Context, Result};
use clap::{Args, ValueEnum};
use serde_json::{json, Value};
use wec_hydro::hemisphere::Hemisphere;
use wec_hydro::{HydroData, Hydrodynamics, Mode};
use wec_waves::components::{discretise, Discretisation, WaveComponents};
use wec_waves::spectrum::{Bretschneider, Jonswap, PiersonMoskowitz, Spectrum, Tabulated};

use crate::util::{finite, non_negative, positive};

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
    /// Use `--hydro` data even when the import checks call them unusable.
    #[arg(long, requires = "hydro")]
    pub force: bool,
    /// The mode of body 1 that the PTO drives when `--hydro` holds several DOFs (surge, sway,
    /// heave, roll, pitch or yaw); the model keeps that one DOF, as the chapter's heaving body.
    #[arg(long, default_value = "heave", requires = "hydro")]
    pub mode: String,
    /// Water density ρ [kg/m³] (hemisphere only; a data file carries its own).
    #[arg(long, default_value_t = wec_waves::SEA_WATER_DENSITY, allow_hyphen_values = true)]
    pub density: f64,
}

/// A hydrodynamic model chosen on the command line.
pub enum Body {
    /// The analytic hemisphere.
    Hemisphere(Hemisphere),
    /// Tabulated data read from a file.
    Data(Box<HydroData>),
}

impl Body {
    /// The model behind the trait.
    pub fn hydro(&self) -> &dyn Hydrodynamics {
        match self {
            Body::Hemisphere(h) => h,
            Body::Data(d) => d.as_ref(),
        }
    }

    /// The hemisphere radius, if the body is the hemisphere.
    pub fn radius(&self) -> Option<f64> {
        match self {
            Body::Hemisphere(h) => Some(h.radius()),
            Body::Data(_) => None,
        }
    }

    /// JSON description (for provenance in outputs).
    pub fn describe(&self) -> Value {
        match self {
            Body::Hemisphere(h) => {
                json!({"kind": "hemisphere", "radius": h.radius(), "density": h.density()})
            }
            Body::Data(d) => {
                json!({"kind": "data", "source": d.source, "density": d.density, "dofs": d.n()})
            }
        }
    }
}

impl BodyArgs {
    /// Build the body; `radius_override` replaces `--radius` (used by sizing optimisations).
    pub fn build(&self, radius_override: Option<f64>) -> Result<Body> {
        if let Some(path) = &self.hydro {
            let opts = wec_hydro::formats::ReadOptions {
                force: self.force,
                ..Default::default()
            };
            let d = wec_hydro::formats::read(path, &opts)
                .with_context(|| format!("--hydro {}", path.display()))?;
            let Some(mode) = Mode::parse(&self.mode) else {
                bail!(
                    "--mode = '{}' is not allowed: expected surge, sway, heave, roll, pitch or yaw",
                    self.mode
                );
            };
            let one = d.select_dofs(|dof| dof.body == 0 && dof.mode == mode);
            if one.n() != 1 {
                bail!(
                    "--hydro {}: the data have no {} DOF of the first body",
                    path.display(),
                    mode
                );
            }
            return Ok(Body::Data(Box::new(one)));
        }
        let density = positive("--density", self.density)?;
        let radius = match radius_override.or(self.radius) {
            Some(r) => positive("--radius", r)?,
            None => bail!("give --radius R (hemisphere radius in m) or --hydro FILE"),
        };
        Ok(Body::Hemisphere(Hemisphere::new(
            radius,
            density,
            wec_waves::GRAVITY,
        )?))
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

/// A sea state chosen on the command line.
pub enum Sea {
    /// A regular wave.
    Regular {
        /// Angular frequency ω [rad/s].
        omega: f64,
        /// Amplitude A_w [m].
        amplitude: f64,
    },
    /// An irregular sea and its discretisation.
    Irregular {
        /// The spectrum.
        spectrum: Box<dyn Spectrum>,
        /// Its seeded components.
        components: WaveComponents,
    },
}

impl WaveArgs {
    /// True when an irregular sea was asked for.
    pub fn is_irregular(&self) -> bool {
        self.spectrum.is_some()
    }

    fn need(flag: &str, v: Option<f64>, what: &str) -> Result<f64> {
        match v {
            Some(x) => positive(flag, x),
            None => bail!("{flag} is required for {what}"),
        }
    }

    /// The spectrum, when irregular.
    pub fn spectrum(&self) -> Result<Option<Box<dyn Spectrum>>> {
        let Some(kind) = self.spectrum else {
            return Ok(None);
        };
        let s: Box<dyn Spectrum> = match kind {
            SpectrumKind::Pm => {
                let hs = Self::need("--hs", self.hs, "--spectrum pm")?;
                let te = Self::need("--te", self.te, "--spectrum pm")?;
                Box::new(PiersonMoskowitz::new(hs, te)?)
            }
            SpectrumKind::Bretschneider => {
                let hs = Self::need("--hs", self.hs, "--spectrum bretschneider")?;
                let tp = Self::need("--tp", self.tp, "--spectrum bretschneider")?;
                Box::new(Bretschneider::new(hs, tp)?)
            }
            SpectrumKind::Jonswap => {
                let hs = Self::need("--hs", self.hs, "--spectrum jonswap")?;
                let tp = Self::need("--tp", self.tp, "--spectrum jonswap")?;
                let gamma = finite("--gamma", self.gamma)?;
                Box::new(Jonswap::new(hs, tp, gamma, 0.07, 0.09)?)
            }
            SpectrumKind::Table => {
                let Some(path) = &self.spectrum_file else {
                    bail!("--spectrum-file is required for --spectrum table");
                };
                Box::new(
                    Tabulated::from_csv_path(path)
                        .with_context(|| format!("--spectrum-file {}", path.display()))?,
                )
            }
        };
        Ok(Some(s))
    }

    /// The discretisation: the chapter's rule or the user's band.
    pub fn discretisation(&self) -> Result<Discretisation> {
        match (self.omega_min, self.omega_max, self.components) {
            (Some(lo), Some(hi), Some(n)) => {
                non_negative("--omega-min", lo)?;
                positive("--omega-max", hi)?;
                Ok(Discretisation::band(lo, hi, n)?)
            }
            _ => Ok(Discretisation::chapter()),
        }
    }

    /// Build the sea state.
    pub fn sea(&self) -> Result<Sea> {
        if let Some(spectrum) = self.spectrum()? {
            let components = discretise(spectrum.as_ref(), &self.discretisation()?, self.seed);
            return Ok(Sea::Irregular {
                spectrum,
                components,
            });
        }
        let t = Self::need(
            "--period",
            self.period,
            "a regular wave (or give --spectrum)",
        )?;
        let a = Self::need("--amplitude", self.amplitude, "a regular wave")?;
        Ok(Sea::Regular {
            omega: std::f64::consts::TAU / t,
            amplitude: a,
        })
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
    /// The damping in N·s/m, if given (C* needs the hemisphere radius and density).
    pub fn damping(&self, body: &Body) -> Result<Option<f64>> {
        if let Some(c) = self.damping {
            return Ok(Some(non_negative("--damping", c)?));
        }
        if let Some(cs) = self.damping_star {
            let cs = non_negative("--damping-star", cs)?;
            let Body::Hemisphere(h) = body else {
                bail!("--damping-star needs the hemisphere (--radius); give --damping instead");
            };
            return Ok(Some(cs * h.c_star_scale()));
        }
        Ok(None)
    }

    /// The stiffness K [N/m].
    pub fn stiffness(&self) -> Result<f64> {
        finite("--stiffness", self.stiffness)
    }
}
