//! Free-surface Green functions of linear water-wave theory, `exp(+iωt)` convention
//! (spec/MODEL.md §0), for the boundary-element solver.
//!
//! * [`e1()`]: the complex exponential integral `E1(z)`.
//! * [`deep`]: deep water, [`DeepWaterGreen`] and the dimensionless wave integral
//!   [`wave_integral`] `F(R, V) = PV ∫_0^∞ e^{kV} J0(kR)/(k − 1) dk`.
//! * [`finite`]: finite depth `h`, [`FiniteDepthGreen`] (John's integral / eigenfunction forms).
//!
//! All evaluators return a [`GreenTerm`]: the value and its derivatives with respect to the
//! field point's horizontal distance `r` and height `z`. Each module's documentation states
//! exactly which Rankine terms are *excluded* (the solver integrates those analytically over
//! panels) and the constant factors. The structs are `Copy`/`Clone`, `Send + Sync`; the
//! deep-water table is global (`OnceLock`), the finite-depth tables are built per
//! `(ω, h)` in [`FiniteDepthGreen::new`] and shared read-only.

pub mod deep;
pub mod e1;
pub mod finite;
mod quad;

pub use deep::{wave_integral, wave_integral_quadrature, DeepWaterGreen, WaveIntegral};
pub use e1::e1;
pub use finite::FiniteDepthGreen;

use num_complex::Complex64;

/// A Green-function term at one field/source pair: value (1/m) and derivatives with respect to
/// the field point's horizontal distance `r` and vertical coordinate `z` (1/m²).
///
/// The gradient with respect to the field point `x` is
/// `∇G = d_dr · (x − ξ)_h / r + d_dz · e_z` (`(x − ξ)_h` the horizontal separation).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GreenTerm {
    /// `G` (1/m).
    pub value: Complex64,
    /// `∂G/∂r` (1/m²).
    pub d_dr: Complex64,
    /// `∂G/∂z` at fixed source depth `ζ` (1/m²).
    pub d_dz: Complex64,
}

/// Invalid parameters of a Green function.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum GreenError {
    /// A parameter is outside its allowed range.
    #[error("invalid {name} = {value}: must be {allowed}")]
    InvalidParameter {
        /// The parameter's name.
        name: &'static str,
        /// The offending value.
        value: f64,
        /// The allowed range.
        allowed: &'static str,
    },
}
