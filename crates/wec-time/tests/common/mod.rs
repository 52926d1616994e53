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

/// Two coupled heave DOFs: the hemisphere's `A(ω) − A(∞)`, `A(∞)` and `B(ω)` times the
/// symmetric positive-definite matrix `W` (scaling both by the same matrix keeps them a
/// Kramers–Kronig pair), excitation `Γ_hemi · e`, masses and stiffnesses per DOF.
pub struct Coupled {
    pub hemi: wec_hydro::hemisphere::Hemisphere,
    pub w: DMatrix<f64>,
    pub e: [f64; 2],
    pub mass: [f64; 2],
    pub stiffness: [f64; 2],
    dofs: Vec<Dof>,
    bodies: Vec<BodyInfo>,
}

impl Coupled {
    pub fn new() -> Self {
        let hemi = wec_hydro::hemisphere::Hemisphere::new(5.0, 1025.0, 9.81).unwrap();
        let m = hemi.mass();
        let k = hemi.stiffness();
        Coupled {
            hemi,
            w: DMatrix::from_row_slice(2, 2, &[1.0, 0.3, 0.3, 0.7]),
            e: [1.0, 0.6],
            mass: [m, 0.8 * m],
            stiffness: [k, 1.3 * k],
            dofs: vec![Dof::new(0, Mode::Heave), Dof::new(1, Mode::Heave)],
            bodies: vec![BodyInfo::named("float"), BodyInfo::named("spar")],
        }
    }
}

impl Hydrodynamics for Coupled {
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
    fn added_mass(&self, omega: f64) -> DMatrix<f64> {
        &self.w * self.hemi.added_mass(omega)[(0, 0)]
    }
    fn radiation_damping(&self, omega: f64) -> DMatrix<f64> {
        &self.w * self.hemi.radiation_damping(omega)[(0, 0)]
    }
    fn added_mass_infinite(&self) -> Option<DMatrix<f64>> {
        Some(&self.w * self.hemi.added_mass_infinite().unwrap()[(0, 0)])
    }
    fn excitation(&self, omega: f64, heading: f64) -> DVector<Complex64> {
        let g = self.hemi.excitation(omega, heading)[0];
        DVector::from_fn(2, |i, _| g * self.e[i])
    }
    fn hydrostatic_stiffness(&self) -> DMatrix<f64> {
        DMatrix::from_fn(2, 2, |i, j| if i == j { self.stiffness[i] } else { 0.0 })
    }
    fn mass(&self) -> DMatrix<f64> {
        DMatrix::from_fn(2, 2, |i, j| if i == j { self.mass[i] } else { 0.0 })
    }
}
