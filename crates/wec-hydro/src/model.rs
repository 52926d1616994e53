//! The [`Hydrodynamics`] trait: what every model needs to know about the bodies.

use nalgebra::{DMatrix, DVector};
use num_complex::Complex64;
use wec_waves::Depth;

use crate::dof::{dof_label, BodyInfo, Dof};

/// Linear hydrodynamics of `N` bodies over `n` active degrees of freedom.
///
/// All matrices are `n × n` in the order of [`Hydrodynamics::dofs`]; units are SI with
/// translations in m and rotations in rad (so added mass is kg, kg·m or kg·m²). Time factor
/// `exp(+iωt)` (MODEL.md §0): the radiation force on DOF `i` is
/// `F_r,i = Σ_j (ω² A_ij − iω B_ij) X_j` (3.17, 3.72–3.73).
pub trait Hydrodynamics: Send + Sync {
    /// The active degrees of freedom, in matrix order.
    fn dofs(&self) -> &[Dof];

    /// The bodies (names, volumes, reference points).
    fn bodies(&self) -> &[BodyInfo];

    /// Water density ρ [kg/m³].
    fn density(&self) -> f64;

    /// Gravitational acceleration g [m/s²].
    fn gravity(&self) -> f64;

    /// Water depth.
    fn depth(&self) -> Depth;

    /// Closed interval `[ω_min, ω_max]` [rad/s] on which the coefficients are known;
    /// an analytic model returns `(0, ∞)`.
    fn omega_range(&self) -> (f64, f64);

    /// Added mass `A(ω)` [kg, kg·m, kg·m²] (3.17).
    fn added_mass(&self, omega: f64) -> DMatrix<f64>;

    /// Radiation damping `B(ω)` [kg/s, …] (3.17); symmetric, diagonal ≥ 0.
    fn radiation_damping(&self, omega: f64) -> DMatrix<f64>;

    /// Infinite-frequency added mass `A(∞)` (3.48), if known.
    fn added_mass_infinite(&self) -> Option<DMatrix<f64>>;

    /// Complex excitation force per unit wave amplitude `Γ(ω, β)` [N/m, N·m/m] for a
    /// wave of heading β [rad], phase relative to the wave elevation at the origin (3.61).
    fn excitation(&self, omega: f64, heading: f64) -> DVector<Complex64>;

    /// Hydrostatic stiffness matrix [N/m, N·m/rad, …]; for heave `ρ g S_cs` (3.9).
    fn hydrostatic_stiffness(&self) -> DMatrix<f64>;

    /// Rigid-body mass matrix [kg, kg·m, kg·m²] of the active DOFs.
    fn mass(&self) -> DMatrix<f64>;

    /// Number of active DOFs `n`.
    fn n_dofs(&self) -> usize {
        self.dofs().len()
    }

    /// Output labels of the DOFs (`"heave"` for one body, `"float_heave"` for several).
    fn dof_labels(&self) -> Vec<String> {
        self.dofs()
            .iter()
            .map(|&d| dof_label(self.bodies(), d))
            .collect()
    }

    /// Index of a DOF in matrix order.
    fn dof_index(&self, dof: Dof) -> Option<usize> {
        self.dofs().iter().position(|&d| d == dof)
    }
}
