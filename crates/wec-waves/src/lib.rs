//! Linear water waves for wave energy conversion (MODEL.md §1, §4).
//!
//! Conventions (MODEL.md §0): time factor `exp(+iωt)`, `z` up with `z = 0` the still free
//! surface, SI units throughout (m, s, rad/s, kg/m³).
//!
//! Modules: [`dispersion`] (ω² = g k tanh kh, D(kh), c_p, c_g, regular-wave energy flux),
//! [`spectrum`] (the [`Spectrum`] trait, Pierson–Moskowitz in the chapter's form,
//! Bretschneider, JONSWAP, tabulated/CSV, moments, Hs, Te, Tp, power per metre),
//! [`components`] (discrete components, the chapter's 225-component grid, seeded
//! realisations), [`elevation`] (recorded elevation and its Fourier decomposition),
//! [`kinematics`] (particle velocity below the surface), [`rng`] (xoshiro256** seeded by
//! SplitMix64), [`quadrature`] (adaptive Gauss–Kronrod used for the moments), [`sea`] (the one
//! sea-state specification of the workspace), [`range`] (the one range check shared by all
//! crates), [`files`] (bounded input reading, safe output writing), [`limits`] (the memory
//! budget) and [`error`].

#![warn(missing_docs)]

pub mod components;
pub mod dispersion;
pub mod elevation;
pub mod error;
pub mod files;
pub mod kinematics;
pub mod limits;
pub mod quadrature;
pub mod range;
pub mod rng;
pub mod sea;
pub mod spectrum;

pub use components::{discretise, discretise_with_phases, Discretisation, WaveComponents};
pub use error::WavesError;
pub use range::RangeError;
pub use sea::{SeaState, SpectrumSpec};
pub use spectrum::{Bretschneider, Jonswap, PiersonMoskowitz, Spectrum, Tabulated};

/// Standard gravitational acceleration used by the chapter, g = 9.81 m/s² (MODEL.md §0).
pub const GRAVITY: f64 = 9.81;

/// Density of sea water used by default, ρ = 1025 kg/m³ (MODEL.md §0).
pub const SEA_WATER_DENSITY: f64 = 1025.0;

/// Water depth `h` [m]: infinite (deep water) or a finite positive depth.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Depth {
    /// Deep water, `kh → ∞`.
    Infinite,
    /// Finite depth `h` in metres (> 0).
    Finite(f64),
}

impl Depth {
    /// `Some(h)` for finite depth, `None` for deep water.
    pub fn finite(self) -> Option<f64> {
        match self {
            Depth::Infinite => None,
            Depth::Finite(h) => Some(h),
        }
    }
}
