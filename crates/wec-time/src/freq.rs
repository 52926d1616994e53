//! Frequency-domain power of a linear PTO for the same wave components, for comparison with
//! a time-domain run (MODEL.md §2, §4, §6; (3.18), (3.30), (3.63)–(3.64), (3.74)–(3.77)).
//!
//! For each component `(ω_i, F_i)` with `F_i = Γ(ω_i, β) A_i e^{iφ_i}` the response is
//! `X_i = Z(ω_i)⁻¹ F_i`, `Z = −ω²(M + A(ω)) + iω(B(ω) + C) + (K_h + K)` (the project's one
//! impedance, [`wec_freq::impedance_matrix`]), and the mean PTO
//! power is `P = ½ Σ_i ω_i² Re(X_iᴴ C X_i)` — (3.30) for one component, (3.63) for many,
//! (3.77) for a PTO between two bodies.

use nalgebra::{DMatrix, DVector};
use num_complex::Complex64;
use wec_hydro::Hydrodynamics;

use crate::error::TimeError;

/// Coefficients of one component frozen at its frequency (so that a run can compute the
/// power for any linear PTO without the model).
#[derive(Clone, Debug, PartialEq)]
pub struct FrequencyPoint {
    /// ω [rad/s].
    pub omega: f64,
    /// Complex excitation amplitude `F_i` [N, N·m].
    pub force: DVector<Complex64>,
    /// `A(ω)` (n × n).
    pub added_mass: DMatrix<f64>,
    /// `B(ω)` (n × n).
    pub damping: DMatrix<f64>,
}

impl FrequencyPoint {
    /// Evaluate the model at `omega` with the complex force `force`.
    pub fn new(hydro: &dyn Hydrodynamics, omega: f64, force: DVector<Complex64>) -> Self {
        FrequencyPoint {
            omega,
            force,
            added_mass: hydro.added_mass(omega),
            damping: hydro.radiation_damping(omega),
        }
    }

    /// Complex displacement amplitude `X = Z⁻¹ F` (3.18, 3.74–3.75) for body mass `mass`,
    /// restoring matrix `stiffness` (hydrostatic plus any extra) and the PTO `(c, k)`.
    pub fn response(
        &self,
        mass: &DMatrix<f64>,
        stiffness: &DMatrix<f64>,
        c: &DMatrix<f64>,
        k: &DMatrix<f64>,
    ) -> Result<DVector<Complex64>, TimeError> {
        let w = self.omega;
        let z = wec_freq::impedance_matrix(
            w,
            &(mass + &self.added_mass),
            &(&self.damping + c),
            &(stiffness + k),
        );
        z.lu().solve(&self.force).ok_or_else(|| {
            TimeError::Invalid(format!(
                "the frequency-domain system is singular at ω = {w} rad/s"
            ))
        })
    }

    /// Mean PTO power `½ ω² Re(Xᴴ C X)` [W] of this component.
    pub fn power(
        &self,
        mass: &DMatrix<f64>,
        stiffness: &DMatrix<f64>,
        c: &DMatrix<f64>,
        k: &DMatrix<f64>,
    ) -> Result<f64, TimeError> {
        let x = self.response(mass, stiffness, c, k)?;
        let n = x.len();
        let mut p = Complex64::new(0.0, 0.0);
        for i in 0..n {
            for j in 0..n {
                p += x[i].conj() * c[(i, j)] * x[j];
            }
        }
        Ok(0.5 * self.omega * self.omega * p.re)
    }
}

/// Mean power (3.30)/(3.63) of the linear PTO `(c, k)` summed over `points`.
pub fn frequency_domain_power(
    points: &[FrequencyPoint],
    mass: &DMatrix<f64>,
    stiffness: &DMatrix<f64>,
    c: &DMatrix<f64>,
    k: &DMatrix<f64>,
) -> Result<f64, TimeError> {
    let mut p = 0.0;
    for pt in points {
        p += pt.power(mass, stiffness, c, k)?;
    }
    Ok(p)
}

/// Mean power of a linear PTO for the components of `wave` on `hydro` (body mass and
/// hydrostatics of the model): (3.30) for a regular wave, (3.63) for several components.
pub fn linear_pto_power(
    hydro: &dyn Hydrodynamics,
    wave: &crate::excitation::WaveInput,
    c: &DMatrix<f64>,
    k: &DMatrix<f64>,
) -> Result<f64, TimeError> {
    wave.validate()?;
    let forces = crate::excitation::component_forces(hydro, wave);
    let omegas = wave.components().map_or(Vec::new(), |c| c.omega.clone());
    let pts: Vec<FrequencyPoint> = omegas
        .iter()
        .zip(forces)
        .map(|(&w, f)| FrequencyPoint::new(hydro, w, f))
        .collect();
    frequency_domain_power(&pts, &hydro.mass(), &hydro.hydrostatic_stiffness(), c, k)
}
