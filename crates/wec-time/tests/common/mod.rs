//! Synthetic models for the tests.
#![allow(dead_code)]

use nalgebra::{DMatrix, DVector};
use num_complex::Complex64;
use wec_hydro::{BodyInfo, Depth, Dof, Hydrodynamics, Mode};

/// A one-DOF heave oscillator with given mass, restoring stiffness, constant added mass and
/// damping `B(ω) = b(ω)` (A(ω) = A(∞) constant: only valid for `b ≡ 0` or when A is not
/// compared), excitation `Γ = gamma` real.
pub struct Oscillator {
    pub mass: f64,
    pub stiffness: f64,
    pub added_mass: f64,
    pub gamma: f64,
    pub b: fn(f64) -> f64,
    dofs: Vec<Dof>,
    bodies: Vec<BodyInfo>,
}

impl Oscillator {
    pub fn new(mass: f64, stiffness: f64, added_mass: f64, gamma: f64, b: fn(f64) -> f64) -> Self {
        Oscillator {
            mass,
            stiffness,
            added_mass,
            gamma,
            b,
            dofs: vec![Dof::new(0, Mode::Heave)],
            bodies: vec![BodyInfo::named("osc")],
        }
    }
}

fn m1(x: f64) -> DMatrix<f64> {
    DMatrix::from_element(1, 1, x)
}

impl Hydrodynamics for Oscillator {
    fn dofs(&self) -> &[Dof] {
        &self.dofs
    }
    fn bodies(&self) -> &[BodyInfo] {
        &self.bodies
    }
    fn density(&self) -> f64 {
        1025.0
    }
    fn gravity(&self) -> f64 {
        9.81
    }
    fn depth(&self) -> Depth {
        Depth::Infinite
    }
    fn omega_range(&self) -> (f64, f64) {
        (0.0, f64::INFINITY)
    }
    fn added_mass(&self, _omega: f64) -> DMatrix<f64> {
        m1(self.added_mass)
    }
    fn radiation_damping(&self, omega: f64) -> DMatrix<f64> {
        m1((self.b)(omega))
    }
    fn added_mass_infinite(&self) -> Option<DMatrix<f64>> {
        Some(m1(self.added_mass))
    }
    fn excitation(&self, _omega: f64, _heading: f64) -> DVector<Complex64> {
        DVector::from_element(1, Complex64::new(self.gamma, 0.0))
    }
    fn hydrostatic_stiffness(&self) -> DMatrix<f64> {
        m1(self.stiffness)
    }
    fn mass(&self) -> DMatrix<f64> {
        m1(self.mass)
    }
}

pub fn zero(_w: f64) -> f64 {
    0.0
}

/// Tabulate a model at `omega` into a [`wec_hydro::HydroData`] (without A(∞) when
/// `with_a_inf` is false).
pub fn tabulate(h: &dyn Hydrodynamics, omega: &[f64], with_a_inf: bool) -> wec_hydro::HydroData {
    wec_hydro::HydroData {
        bodies: h.bodies().to_vec(),
        dofs: h.dofs().to_vec(),
        omega: omega.to_vec(),
        added_mass: omega.iter().map(|&w| h.added_mass(w)).collect(),
        radiation_damping: omega.iter().map(|&w| h.radiation_damping(w)).collect(),
        headings: vec![0.0],
        excitation: vec![omega.iter().map(|&w| h.excitation(w, 0.0)).collect()],
        added_mass_infinite: if with_a_inf {
            h.added_mass_infinite()
        } else {
            None
        },
        added_mass_zero: None,
        hydrostatic_stiffness: h.hydrostatic_stiffness(),
        mass: h.mass(),
        density: h.density(),
        gravity: h.gravity(),
        depth: h.depth(),
        source: "tabulated for a test".into(),
    }
    .validated()
    .expect("valid table")
}
