//! The one sea-state specification of the workspace (MODEL.md §1, §4): a regular wave, or an
//! irregular sea given by a spectrum (the chapter's Pierson–Moskowitz in (Hs, Te),
//! Bretschneider in (Hs, Tp), JONSWAP, or a tabulated S(ω)) discretised into seeded
//! components (3.59)–(3.60). Every front door (`wec freq`, `wec time`, case files) and every
//! solver (frequency domain, time domain) takes its waves from a [`SeaState`].
//!
//! A [`SeaState`] is validated when it is built ([`SeaState::regular`],
//! [`SeaState::irregular`]); afterwards its values are known to be in range.

use std::sync::Arc;

use crate::components::{discretise, Discretisation, WaveComponents};
use crate::dispersion::regular_wave_power;
use crate::error::WavesError;
use crate::range::{finite, wave_height, wave_period};
use crate::spectrum::{Bretschneider, Jonswap, PiersonMoskowitz, Spectrum, Tabulated};
use crate::Depth;

/// A spectrum family and its parameters, before validation.
#[derive(Clone, Debug)]
pub enum SpectrumSpec {
    /// The chapter's Pierson–Moskowitz form in (Hs [m], Te [s]) (MODEL.md §1).
    PiersonMoskowitz {
        /// Significant wave height [m].
        hs: f64,
        /// Energy period [s].
        te: f64,
    },
    /// Pierson–Moskowitz/Bretschneider in (Hs [m], Tp [s]).
    Bretschneider {
        /// Significant wave height [m].
        hs: f64,
        /// Peak period [s].
        tp: f64,
    },
    /// JONSWAP in (Hs [m], Tp [s], γ), σ = 0.07 / 0.09.
    Jonswap {
        /// Significant wave height [m].
        hs: f64,
        /// Peak period [s].
        tp: f64,
        /// Peak enhancement γ (≥ 1).
        gamma: f64,
    },
    /// A tabulated S(ω) [m² s/rad].
    Table(Tabulated),
}

impl SpectrumSpec {
    /// The validated spectrum.
    pub fn build(&self) -> Result<Arc<dyn Spectrum>, WavesError> {
        // Sea-state parameters in the range where the outputs stay finite.
        match self {
            SpectrumSpec::PiersonMoskowitz { hs, te } => {
                wave_height("hs", *hs)?;
                wave_period("te", *te)?;
            }
            SpectrumSpec::Bretschneider { hs, tp } | SpectrumSpec::Jonswap { hs, tp, .. } => {
                wave_height("hs", *hs)?;
                wave_period("tp", *tp)?;
            }
            SpectrumSpec::Table(_) => {}
        }
        Ok(match self {
            SpectrumSpec::PiersonMoskowitz { hs, te } => Arc::new(PiersonMoskowitz::new(*hs, *te)?),
            SpectrumSpec::Bretschneider { hs, tp } => Arc::new(Bretschneider::new(*hs, *tp)?),
            SpectrumSpec::Jonswap { hs, tp, gamma } => {
                Arc::new(Jonswap::new(*hs, *tp, *gamma, 0.07, 0.09)?)
            }
            SpectrumSpec::Table(t) => Arc::new(t.clone()),
        })
    }
}

/// The waves of a run: regular, or an irregular sea and its seeded components.
#[derive(Clone)]
pub enum SeaState {
    /// A regular wave `η = A cos(ωt)` at the reference point.
    Regular {
        /// Angular frequency ω [rad/s] (> 0).
        omega: f64,
        /// Amplitude A_w [m] (> 0).
        amplitude: f64,
        /// Heading β [rad].
        heading: f64,
    },
    /// An irregular sea.
    Irregular {
        /// The spectrum.
        spectrum: Arc<dyn Spectrum>,
        /// Its discretisation.
        discretisation: Discretisation,
        /// Seed of the random phases.
        seed: u64,
        /// The seeded components (3.59)–(3.62), heading applied.
        components: WaveComponents,
    },
}

impl std::fmt::Debug for SeaState {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.describe())
    }
}

impl SeaState {
    /// A regular wave of period `period` [s] (> 0) and amplitude `amplitude` [m] (> 0) at
    /// heading `heading` [rad] (finite); fields are named `period`, `amplitude`, `heading` in
    /// errors.
    pub fn regular(period: f64, amplitude: f64, heading: f64) -> Result<Self, WavesError> {
        let period = wave_period("period", period)?;
        Ok(SeaState::Regular {
            omega: std::f64::consts::TAU / period,
            amplitude: wave_height("amplitude", amplitude)?,
            heading: finite("heading", heading)?,
        })
    }

    /// An irregular sea: `spectrum` discretised by `discretisation` with phases seeded by
    /// `seed` (3.59)–(3.60), at heading `heading` [rad].
    pub fn irregular(
        spectrum: &SpectrumSpec,
        discretisation: Discretisation,
        seed: u64,
        heading: f64,
    ) -> Result<Self, WavesError> {
        let heading = finite("heading", heading)?;
        let spectrum = spectrum.build()?;
        let components = discretise(spectrum.as_ref(), &discretisation, seed).with_heading(heading);
        components.validate()?;
        Ok(SeaState::Irregular {
            spectrum,
            discretisation,
            seed,
            components,
        })
    }

    /// True for a regular wave.
    pub fn is_regular(&self) -> bool {
        matches!(self, SeaState::Regular { .. })
    }

    /// Heading β [rad].
    pub fn heading(&self) -> f64 {
        match self {
            SeaState::Regular { heading, .. } => *heading,
            SeaState::Irregular { components, .. } => components.heading,
        }
    }

    /// The wave components (a regular wave is one component of phase 0), heading applied.
    pub fn components(&self) -> WaveComponents {
        match self {
            SeaState::Regular {
                omega,
                amplitude,
                heading,
            } => WaveComponents::regular(*amplitude, *omega, 0.0).with_heading(*heading),
            SeaState::Irregular { components, .. } => components.clone(),
        }
    }

    /// The component frequencies [rad/s].
    pub fn frequencies(&self) -> Vec<f64> {
        match self {
            SeaState::Regular { omega, .. } => vec![*omega],
            SeaState::Irregular { components, .. } => components.omega.clone(),
        }
    }

    /// One-line description with units.
    pub fn describe(&self) -> String {
        match self {
            SeaState::Regular {
                omega, amplitude, ..
            } => format!(
                "regular wave T = {:.4} s, A_w = {amplitude} m",
                std::f64::consts::TAU / omega
            ),
            SeaState::Irregular {
                spectrum,
                components,
                seed,
                ..
            } => format!(
                "{} ({} components, seed {seed})",
                spectrum.describe(),
                components.len()
            ),
        }
    }

    /// Incident wave power per metre of crest [W/m]: `½ ρ g A² c_g` for a regular wave
    /// (MODEL.md §1), `ρ g ∫ S(ω) c_g(ω) dω` for a sea.
    pub fn power_per_metre(&self, depth: Depth, density: f64, gravity: f64) -> f64 {
        match self {
            SeaState::Regular {
                omega, amplitude, ..
            } => regular_wave_power(*amplitude, *omega, depth, density, gravity),
            SeaState::Irregular { spectrum, .. } => {
                crate::spectrum::wave_power_per_metre(spectrum.as_ref(), depth, density, gravity)
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn regular_is_validated_and_one_component() {
        let s = SeaState::regular(2.0, 0.5, 0.0).unwrap();
        let c = s.components();
        assert_eq!(c.omega, vec![std::f64::consts::PI]);
        assert_eq!(c.amplitude, vec![0.5]);
        let e = SeaState::regular(-1.0, 0.5, 0.0).unwrap_err().to_string();
        assert!(e.contains("period = -1"), "{e}");
        assert!(SeaState::regular(1.0, 0.0, 0.0).is_err());
    }

    #[test]
    fn irregular_matches_discretise() {
        let spec = SpectrumSpec::PiersonMoskowitz { hs: 2.0, te: 8.0 };
        let s = SeaState::irregular(&spec, Discretisation::chapter(), 3, 0.5).unwrap();
        let pm = PiersonMoskowitz::new(2.0, 8.0).unwrap();
        let direct = discretise(&pm, &Discretisation::chapter(), 3).with_heading(0.5);
        assert_eq!(s.components(), direct);
        assert!(SeaState::irregular(
            &SpectrumSpec::Bretschneider { hs: -1.0, tp: 8.0 },
            Discretisation::chapter(),
            1,
            0.0
        )
        .is_err());
    }
}
