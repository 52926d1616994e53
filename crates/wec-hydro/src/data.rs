//! [`HydroData`]: tabulated hydrodynamic coefficients over frequency.

use nalgebra::{DMatrix, DVector};
use num_complex::Complex64;
use wec_waves::Depth;

use crate::dof::{BodyInfo, Dof};
use crate::error::HydroError;
use crate::model::Hydrodynamics;

/// Hydrodynamic coefficients of `N` bodies tabulated at frequencies `omega` (ascending).
///
/// Between nodes every matrix entry is interpolated by a monotone piecewise-cubic Hermite
/// interpolant (Fritsch–Carlson slopes): C¹, exact at the nodes and free of the overshoot a
/// cubic spline shows near the sharp peaks of B(ω). Outside `[ω₀, ω_last]` the end values are
/// held; callers check [`Hydrodynamics::omega_range`] first.
#[derive(Clone, Debug, PartialEq)]
pub struct HydroData {
    /// Bodies, in index order.
    pub bodies: Vec<BodyInfo>,
    /// Active degrees of freedom, in matrix order (`n` of them).
    pub dofs: Vec<Dof>,
    /// Angular frequencies ω [rad/s], strictly ascending.
    pub omega: Vec<f64>,
    /// Added mass A(ω), one `n × n` matrix per frequency.
    pub added_mass: Vec<DMatrix<f64>>,
    /// Radiation damping B(ω), one `n × n` matrix per frequency.
    pub radiation_damping: Vec<DMatrix<f64>>,
    /// Wave headings β [rad] of the excitation data.
    pub headings: Vec<f64>,
    /// Excitation per unit amplitude Γ(ω, β): `excitation[heading][frequency]`, length-`n`.
    pub excitation: Vec<Vec<DVector<Complex64>>>,
    /// A(∞), if known.
    pub added_mass_infinite: Option<DMatrix<f64>>,
    /// A(0), if known.
    pub added_mass_zero: Option<DMatrix<f64>>,
    /// Hydrostatic stiffness, `n × n`.
    pub hydrostatic_stiffness: DMatrix<f64>,
    /// Rigid-body mass matrix, `n × n`.
    pub mass: DMatrix<f64>,
    /// Water density ρ [kg/m³].
    pub density: f64,
    /// Gravity g [m/s²].
    pub gravity: f64,
    /// Water depth.
    pub depth: Depth,
    /// Where the data came from (file, solver and its settings), for provenance.
    pub source: String,
}

impl HydroData {
    /// Number of active DOFs.
    pub fn n(&self) -> usize {
        self.dofs.len()
    }

    /// Check sizes, ordering and finiteness; returns the data unchanged when consistent.
    pub fn validated(self) -> Result<Self, HydroError> {
        let n = self.dofs.len();
        let nw = self.omega.len();
        if n == 0 {
            return Err(HydroError::Invalid("no degrees of freedom".into()));
        }
        if nw == 0 {
            return Err(HydroError::Invalid("no frequencies".into()));
        }
        if self
            .omega
            .windows(2)
            .any(|w| w[1].partial_cmp(&w[0]) != Some(std::cmp::Ordering::Greater))
            || self.omega[0].is_nan()
            || self.omega[0] <= 0.0
        {
            return Err(HydroError::Invalid(
                "frequencies must be positive and strictly ascending".into(),
            ));
        }
        let sq = |m: &DMatrix<f64>| m.nrows() == n && m.ncols() == n;
        if self.added_mass.len() != nw || self.radiation_damping.len() != nw {
            return Err(HydroError::Invalid(format!(
                "{} frequencies but {} added-mass and {} damping matrices",
                nw,
                self.added_mass.len(),
                self.radiation_damping.len()
            )));
        }
        if !self
            .added_mass
            .iter()
            .chain(&self.radiation_damping)
            .all(sq)
            || !sq(&self.hydrostatic_stiffness)
            || !sq(&self.mass)
        {
            return Err(HydroError::Invalid(format!("matrices must be {n}×{n}")));
        }
        if self.excitation.len() != self.headings.len()
            || self
                .excitation
                .iter()
                .any(|e| e.len() != nw || e.iter().any(|v| v.len() != n))
        {
            return Err(HydroError::Invalid(
                "excitation must be [heading][frequency] vectors of length n".into(),
            ));
        }
        let finite = self
            .added_mass
            .iter()
            .chain(&self.radiation_damping)
            .all(|m| m.iter().all(|x| x.is_finite()));
        if !finite {
            return Err(HydroError::Invalid(
                "non-finite added mass or damping".into(),
            ));
        }
        Ok(self)
    }

    /// Index of the stored heading nearest to `heading` [rad] (angles compared modulo 2π).
    pub fn nearest_heading(&self, heading: f64) -> usize {
        let d = |b: f64| {
            let x = (b - heading).rem_euclid(std::f64::consts::TAU);
            x.min(std::f64::consts::TAU - x)
        };
        (0..self.headings.len())
            .min_by(|&i, &j| d(self.headings[i]).total_cmp(&d(self.headings[j])))
            .unwrap_or(0)
    }

    /// Keep only the DOFs for which `keep` is true (rows and columns of every matrix).
    pub fn select_dofs(&self, keep: impl Fn(Dof) -> bool) -> HydroData {
        let idx: Vec<usize> = (0..self.n()).filter(|&i| keep(self.dofs[i])).collect();
        let sub =
            |m: &DMatrix<f64>| DMatrix::from_fn(idx.len(), idx.len(), |i, j| m[(idx[i], idx[j])]);
        let subv = |v: &DVector<Complex64>| DVector::from_fn(idx.len(), |i, _| v[idx[i]]);
        HydroData {
            bodies: self.bodies.clone(),
            dofs: idx.iter().map(|&i| self.dofs[i]).collect(),
            omega: self.omega.clone(),
            added_mass: self.added_mass.iter().map(sub).collect(),
            radiation_damping: self.radiation_damping.iter().map(sub).collect(),
            headings: self.headings.clone(),
            excitation: self
                .excitation
                .iter()
                .map(|e| e.iter().map(subv).collect())
                .collect(),
            added_mass_infinite: self.added_mass_infinite.as_ref().map(sub),
            added_mass_zero: self.added_mass_zero.as_ref().map(sub),
            hydrostatic_stiffness: sub(&self.hydrostatic_stiffness),
            mass: sub(&self.mass),
            density: self.density,
            gravity: self.gravity,
            depth: self.depth,
            source: self.source.clone(),
        }
    }

    /// Interpolation weights at `omega`: the interval index and the Hermite basis.
    fn locate(&self, omega: f64) -> Locate {
        let w = &self.omega;
        let last = w.len() - 1;
        if w.len() == 1 || omega <= w[0] {
            return Locate::Node(0);
        }
        if omega >= w[last] {
            return Locate::Node(last);
        }
        let k = w.partition_point(|&x| x <= omega) - 1;
        Locate::Between(k, (omega - w[k]) / (w[k + 1] - w[k]))
    }

    /// Interpolate a tabulated real sequence `f(ω_i)` (given by index) at `omega`.
    fn interp_scalar(&self, loc: &Locate, f: &dyn Fn(usize) -> f64) -> f64 {
        match *loc {
            Locate::Node(i) => f(i),
            Locate::Between(k, t) => {
                let h = self.omega[k + 1] - self.omega[k];
                let (y0, y1) = (f(k), f(k + 1));
                let d0 = pchip_slope(&self.omega, f, k);
                let d1 = pchip_slope(&self.omega, f, k + 1);
                hermite(t, h, y0, y1, d0, d1)
            }
        }
    }

    fn interp_matrix(&self, table: &[DMatrix<f64>], omega: f64) -> DMatrix<f64> {
        let loc = self.locate(omega);
        let n = self.n();
        DMatrix::from_fn(n, n, |i, j| self.interp_scalar(&loc, &|k| table[k][(i, j)]))
    }
}

enum Locate {
    Node(usize),
    Between(usize, f64),
}

/// Cubic Hermite on `[0, 1]` with interval length `h`.
fn hermite(t: f64, h: f64, y0: f64, y1: f64, d0: f64, d1: f64) -> f64 {
    let t2 = t * t;
    let t3 = t2 * t;
    (2.0 * t3 - 3.0 * t2 + 1.0) * y0
        + (t3 - 2.0 * t2 + t) * h * d0
        + (-2.0 * t3 + 3.0 * t2) * y1
        + (t3 - t2) * h * d1
}

/// Fritsch–Carlson (PCHIP) slope at node `k` of the sequence `f` on grid `x`.
fn pchip_slope(x: &[f64], f: &dyn Fn(usize) -> f64, k: usize) -> f64 {
    let n = x.len();
    let delta = |i: usize| (f(i + 1) - f(i)) / (x[i + 1] - x[i]);
    if n < 2 {
        return 0.0;
    }
    if n == 2 {
        return delta(0);
    }
    if k == 0 || k == n - 1 {
        // One-sided three-point estimate, limited to keep monotonicity.
        let (h0, h1, d0, d1) = if k == 0 {
            (x[1] - x[0], x[2] - x[1], delta(0), delta(1))
        } else {
            (
                x[n - 1] - x[n - 2],
                x[n - 2] - x[n - 3],
                delta(n - 2),
                delta(n - 3),
            )
        };
        let d = ((2.0 * h0 + h1) * d0 - h0 * d1) / (h0 + h1);
        if d.signum() != d0.signum() {
            0.0
        } else if d0.signum() != d1.signum() && d.abs() > 3.0 * d0.abs() {
            3.0 * d0
        } else {
            d
        }
    } else {
        let (dl, dr) = (delta(k - 1), delta(k));
        if dl * dr <= 0.0 {
            0.0
        } else {
            let (hl, hr) = (x[k] - x[k - 1], x[k + 1] - x[k]);
            let (w1, w2) = (2.0 * hr + hl, hr + 2.0 * hl);
            (w1 + w2) / (w1 / dl + w2 / dr)
        }
    }
}

impl Hydrodynamics for HydroData {
    fn dofs(&self) -> &[Dof] {
        &self.dofs
    }
    fn bodies(&self) -> &[BodyInfo] {
        &self.bodies
    }
    fn density(&self) -> f64 {
        self.density
    }
    fn gravity(&self) -> f64 {
        self.gravity
    }
    fn depth(&self) -> Depth {
        self.depth
    }
    fn omega_range(&self) -> (f64, f64) {
        (self.omega[0], *self.omega.last().unwrap_or(&self.omega[0]))
    }
    fn added_mass(&self, omega: f64) -> DMatrix<f64> {
        self.interp_matrix(&self.added_mass, omega)
    }
    fn radiation_damping(&self, omega: f64) -> DMatrix<f64> {
        self.interp_matrix(&self.radiation_damping, omega)
    }
    fn added_mass_infinite(&self) -> Option<DMatrix<f64>> {
        self.added_mass_infinite.clone()
    }
    /// Interpolates real and imaginary parts separately at the nearest stored heading.
    fn excitation(&self, omega: f64, heading: f64) -> DVector<Complex64> {
        let h = self.nearest_heading(heading);
        let e = &self.excitation[h];
        let loc = self.locate(omega);
        DVector::from_fn(self.n(), |i, _| {
            Complex64::new(
                self.interp_scalar(&loc, &|k| e[k][i].re),
                self.interp_scalar(&loc, &|k| e[k][i].im),
            )
        })
    }
    fn hydrostatic_stiffness(&self) -> DMatrix<f64> {
        self.hydrostatic_stiffness.clone()
    }
    fn mass(&self) -> DMatrix<f64> {
        self.mass.clone()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dof::Mode;

    fn table(f: impl Fn(f64) -> f64) -> HydroData {
        let omega: Vec<f64> = (1..=40).map(|i| 0.1 * i as f64).collect();
        let m = |x: f64| DMatrix::from_element(1, 1, x);
        HydroData {
            bodies: vec![BodyInfo::named("b")],
            dofs: vec![Dof::new(0, Mode::Heave)],
            added_mass: omega.iter().map(|&w| m(f(w))).collect(),
            radiation_damping: omega.iter().map(|&w| m(2.0 * f(w))).collect(),
            headings: vec![0.0],
            excitation: vec![omega
                .iter()
                .map(|&w| DVector::from_element(1, Complex64::new(f(w), -f(w))))
                .collect()],
            omega,
            added_mass_infinite: None,
            added_mass_zero: None,
            hydrostatic_stiffness: m(1.0),
            mass: m(1.0),
            density: 1025.0,
            gravity: 9.81,
            depth: Depth::Infinite,
            source: "test".into(),
        }
        .validated()
        .unwrap()
    }

    #[test]
    fn interpolation_is_exact_at_nodes_and_accurate_between() {
        let d = table(|w| (-w).exp() * w);
        for &w in &d.omega {
            assert_eq!(d.added_mass(w)[(0, 0)], (-w).exp() * w);
        }
        // PCHIP is O(h^3) here: h = 0.1, error well below 1e-3 of the scale.
        let mut worst = 0.0f64;
        for i in 0..300 {
            let w = 0.1 + 3.9 * i as f64 / 299.0;
            let exact = (-w).exp() * w;
            worst = worst.max((d.added_mass(w)[(0, 0)] - exact).abs());
        }
        assert!(worst < 2e-4, "worst interpolation error {worst}");
        let e = d.excitation(1.234, 0.0)[0];
        assert!((e.re + e.im).abs() < 1e-15);
    }

    #[test]
    fn interpolation_preserves_monotone_data() {
        let d = table(|w| if w < 2.0 { 0.0 } else { 1.0 });
        for i in 0..400 {
            let v = d.added_mass(0.1 + 3.9 * i as f64 / 399.0)[(0, 0)];
            assert!((-1e-15..=1.0 + 1e-15).contains(&v), "overshoot {v}");
        }
    }

    #[test]
    fn validation_rejects_unsorted_frequencies() {
        let mut d = table(|w| w);
        d.omega.swap(3, 4);
        assert!(d.validated().is_err());
    }

    #[test]
    fn select_dofs_keeps_rows_and_columns() {
        let d = table(|w| w);
        let s = d.select_dofs(|dof| dof.mode == Mode::Heave);
        assert_eq!(s.n(), 1);
        let none = d.select_dofs(|_| false);
        assert_eq!(none.n(), 0);
    }
}
