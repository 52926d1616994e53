//! Power take-off (PTO) models for the Cummins solver (MODEL.md §2, §5, §7; (3.12), (3.52),
//! (3.92)).
//!
//! A PTO acts on the `n` active DOFs of the model with a force vector made of two parts:
//!
//! * a **smooth part** `f_s(t, ξ, ξ', z)` (linear damper and spring, quadratic losses, …),
//!   integrated as an ordinary right-hand side; and
//! * an optional **Coulomb part** along a stroke direction `d` (length `n`; the stroke
//!   velocity is `u = dᵀξ'`): while the stroke slides it is `−Φ(t, z) sign(u) d` with a
//!   level `Φ ≥ 0` that may depend on the PTO's internal state `z` (the hydraulic PTO:
//!   `Φ = Sc (p1 − p2)`, §7); once `u` reaches zero the stroke is **held exactly still**
//!   while the force needed to hold it, `|f_h|`, stays `≤ R Φ`, and is released in the
//!   direction of `f_h` when it exceeds `R Φ` (3.92; `R = 1` plain Coulomb damping, `R > 1`
//!   latching, §3.7.6). For one DOF and `d = [1]`, `f_h` is the chapter's hydrodynamic force
//!   (3.92) plus the smooth PTO force; for several DOFs it is the constraint force that keeps
//!   `dᵀξ' = 0` (the other DOFs keep moving). The solver locates these events inside the
//!   time step (see [`crate::solver`]).
//!
//! Internal states `z` (gas volumes, energy integrators, …) are integrated by the solver
//! alongside the body states with the same fourth-order scheme; the PTO only supplies their
//! derivatives. All methods take `&self`: a PTO is a pure description, its evolving state is
//! `z`, so one PTO can be run in parallel on many simulations.
//!
//! Power bookkeeping is done by the solver: the PTO power is `P_PTO = −f_PTO · ξ'` (3.29;
//! `Φ |u|` for the Coulomb part, (3.93)), integrated exactly over the step.

use nalgebra::DMatrix;

use crate::error::TimeError;

/// The Coulomb (dry-friction) element of a PTO: stroke direction and release factor.
#[derive(Clone, Debug, PartialEq)]
pub struct CoulombElement {
    /// Stroke direction `d` (length `n`, not all zero; unit-free). The stroke velocity is
    /// `u = dᵀξ'` and the Coulomb force on the DOFs is `−Φ sign(u) d`. Heave of a single
    /// body: `[1.0]`; relative heave of bodies 1 and 2: `[1.0, −1.0]` (3.70).
    pub direction: Vec<f64>,
    /// Release factor `R ≥ 1`: a held stroke is released when `|f_h| > R Φ` (3.92, §3.7.6).
    pub release_factor: f64,
}

impl CoulombElement {
    /// Coulomb element on DOF `dof` of `n` (direction the unit vector `e_dof`), release
    /// factor `r` (≥ 1).
    pub fn on_dof(n: usize, dof: usize, r: f64) -> Result<Self, TimeError> {
        if dof >= n {
            return Err(TimeError::out_of_range(
                "coulomb dof",
                dof,
                &format!("0 ≤ dof < {n}"),
            ));
        }
        let mut d = vec![0.0; n];
        d[dof] = 1.0;
        let e = CoulombElement {
            direction: d,
            release_factor: r,
        };
        e.validate(n)?;
        Ok(e)
    }

    /// Check the length of `d` against `n`, that `d` is finite and non-zero, and `R ≥ 1`.
    pub fn validate(&self, n: usize) -> Result<(), TimeError> {
        if self.direction.len() != n {
            return Err(TimeError::Invalid(format!(
                "Coulomb direction has {} entries for {n} DOFs",
                self.direction.len()
            )));
        }
        if self.direction.iter().any(|x| !x.is_finite()) || self.direction.iter().all(|&x| x == 0.0)
        {
            return Err(TimeError::Invalid(
                "Coulomb direction must be finite and not all zero".into(),
            ));
        }
        let r = self.release_factor;
        if !(r.is_finite() && r >= 1.0) {
            return Err(TimeError::out_of_range(
                "latching-r",
                r,
                "a finite number ≥ 1 (R = 1: plain Coulomb damping)",
            ));
        }
        Ok(())
    }
}

/// A power take-off model (see the module documentation for the force decomposition).
///
/// Slices: `x` = positions ξ [m or rad] and `v` = velocities ξ' [m/s or rad/s] of the `n`
/// DOFs in the model's order; `z` = the PTO's internal states (length [`Pto::n_states`]).
/// Forces are generalised forces [N or N·m] on the DOFs.
pub trait Pto: Send + Sync {
    /// Number of DOFs `n` this PTO is built for (checked against the model).
    fn n_dofs(&self) -> usize;

    /// Short description for reports (e.g. `"linear C = 4.0e4 kg/s, K = 0"`).
    fn describe(&self) -> String;

    /// Number of internal states `z` integrated alongside the body.
    fn n_states(&self) -> usize {
        0
    }

    /// Names of the internal states with units, for CSV columns (e.g. `"hp_gas_volume_m3"`).
    fn state_names(&self) -> Vec<String> {
        (0..self.n_states())
            .map(|i| format!("pto_state{i}"))
            .collect()
    }

    /// Internal states at `t = 0`.
    fn initial_state(&self) -> Vec<f64> {
        vec![0.0; self.n_states()]
    }

    /// Smooth part of the PTO force: **overwrite** `force` (length `n`) with `f_s(t, ξ, ξ', z)`.
    /// Must be continuous in `v` (Coulomb-type discontinuities go in [`Pto::coulomb`]).
    fn smooth_force(&self, t: f64, x: &[f64], v: &[f64], z: &[f64], force: &mut [f64]);

    /// The Coulomb element, if any (queried once, at the start of a run).
    fn coulomb(&self) -> Option<CoulombElement> {
        None
    }

    /// Coulomb force level `Φ(t, z) ≥ 0` [N] (only called when [`Pto::coulomb`] is `Some`;
    /// negative values are treated as 0).
    fn coulomb_level(&self, _t: f64, _z: &[f64]) -> f64 {
        0.0
    }

    /// Write `dz/dt` (length [`Pto::n_states`]) at `(t, ξ, ξ', z)`. While the stroke is held,
    /// `v` has zero stroke component exactly.
    fn state_derivative(&self, _t: f64, _x: &[f64], _v: &[f64], _z: &[f64], _dz: &mut [f64]) {}

    /// Check an internal state after each step (e.g. gas volumes positive, pressure limits);
    /// an `Err(message)` stops the run with [`TimeError::PtoState`].
    fn check_state(&self, _t: f64, _z: &[f64]) -> Result<(), String> {
        Ok(())
    }

    /// A constant mass matrix [kg, …] the PTO adds to the body (e.g. the fluid inertia
    /// `I Sc²` of the hydraulic circuit, (3.88)); `None` for none.
    fn added_mass(&self) -> Option<DMatrix<f64>> {
        None
    }

    /// Names (with units) of extra output columns, e.g. `["p1_bar", "machine_power_W"]`.
    fn output_names(&self) -> Vec<String> {
        Vec::new()
    }

    /// Write the extra outputs (length = `output_names().len()`) at a recorded sample.
    fn outputs(&self, _t: f64, _x: &[f64], _v: &[f64], _z: &[f64], _out: &mut [f64]) {}

    /// For a linear PTO `f = −C ξ' − K ξ`: its `(C, K)` (`n × n`), so that the run can report
    /// the frequency-domain power (3.30)/(3.63) for comparison; `None` otherwise.
    fn linear_coefficients(&self) -> Option<(DMatrix<f64>, DMatrix<f64>)> {
        None
    }
}

/// Linear PTO `f_PTO = −C ξ' − K ξ` (3.12; several DOFs and relative motion (3.70)): the
/// matrix form, over all DOFs, of a set of the project's linear PTOs
/// ([`wec_freq::LinearPto`], one direction with its C and K each; [`LinearPto::from_ptos`]).
#[derive(Clone, Debug, PartialEq)]
pub struct LinearPto {
    /// Damping matrix `C` [kg/s, …], `n × n`.
    pub damping: DMatrix<f64>,
    /// Stiffness matrix `K` [N/m, …], `n × n` (may be negative: reactive control).
    pub stiffness: DMatrix<f64>,
}

impl LinearPto {
    /// From full `C` and `K` matrices (both `n × n`, finite).
    pub fn new(damping: DMatrix<f64>, stiffness: DMatrix<f64>) -> Result<Self, TimeError> {
        let n = damping.nrows();
        if damping.ncols() != n || stiffness.nrows() != n || stiffness.ncols() != n {
            return Err(TimeError::Invalid(format!(
                "PTO matrices must be square and equal in size (C is {}×{}, K is {}×{})",
                damping.nrows(),
                damping.ncols(),
                stiffness.nrows(),
                stiffness.ncols()
            )));
        }
        if damping
            .iter()
            .chain(stiffness.iter())
            .any(|x| !x.is_finite())
        {
            return Err(TimeError::Invalid("PTO C and K must be finite".into()));
        }
        Ok(LinearPto { damping, stiffness })
    }

    /// The matrices `(Σ C_p e_p e_pᵀ, Σ K_p e_p e_pᵀ)` of linear PTOs on `n` DOFs (the same
    /// sum the frequency domain uses, [`wec_freq::pto_matrices`]), plus an extra damping
    /// matrix (moorings; `None` for none).
    pub fn from_ptos(
        ptos: &[wec_freq::LinearPto],
        n: usize,
        extra_damping: Option<&DMatrix<f64>>,
    ) -> Result<Self, TimeError> {
        let (mut c, k) = wec_freq::pto_matrices(ptos, n, None);
        if let Some(d) = extra_damping {
            c += d;
        }
        Self::new(c, k)
    }

    /// Single-DOF PTO: damping `c` [kg/s] (≥ 0) and spring `k` [N/m] (any sign).
    pub fn single(c: f64, k: f64) -> Result<Self, TimeError> {
        Self::diagonal(&[c], &[k])
    }

    /// Independent damper `c[i]` and spring `k[i]` on each DOF.
    pub fn diagonal(c: &[f64], k: &[f64]) -> Result<Self, TimeError> {
        if c.len() != k.len() {
            return Err(TimeError::Invalid(format!(
                "{} damping values but {} stiffness values",
                c.len(),
                k.len()
            )));
        }
        for (i, &ci) in c.iter().enumerate() {
            if !(ci.is_finite() && ci >= 0.0) {
                return Err(TimeError::out_of_range(
                    &format!("pto damping[{i}]"),
                    ci,
                    "a finite number ≥ 0 kg/s",
                ));
            }
        }
        let n = c.len();
        Self::new(
            DMatrix::from_fn(n, n, |i, j| if i == j { c[i] } else { 0.0 }),
            DMatrix::from_fn(n, n, |i, j| if i == j { k[i] } else { 0.0 }),
        )
    }

    /// PTO between DOFs `i` and `j` of `n` acting on the relative motion `ξ_i − ξ_j` (3.70):
    /// `f_i = −C(ξ_i' − ξ_j') − K(ξ_i − ξ_j)`, `f_j = −f_i`.
    pub fn relative(n: usize, i: usize, j: usize, c: f64, k: f64) -> Result<Self, TimeError> {
        if i >= n || j >= n || i == j {
            return Err(TimeError::Invalid(format!(
                "relative PTO needs two distinct DOF indices below {n} (got {i} and {j})"
            )));
        }
        let mut cm = DMatrix::zeros(n, n);
        let mut km = DMatrix::zeros(n, n);
        for (m, val) in [(&mut cm, c), (&mut km, k)] {
            m[(i, i)] = val;
            m[(j, j)] = val;
            m[(i, j)] = -val;
            m[(j, i)] = -val;
        }
        Self::new(cm, km)
    }
}

impl Pto for LinearPto {
    fn n_dofs(&self) -> usize {
        self.damping.nrows()
    }
    fn describe(&self) -> String {
        if self.damping.nrows() == 1 {
            format!(
                "linear PTO C = {:.6e} kg/s, K = {:.6e} N/m",
                self.damping[(0, 0)],
                self.stiffness[(0, 0)]
            )
        } else {
            format!("linear PTO ({} DOFs)", self.damping.nrows())
        }
    }
    fn smooth_force(&self, _t: f64, x: &[f64], v: &[f64], _z: &[f64], force: &mut [f64]) {
        let n = force.len();
        // Column-major storage: entry (i, j) at i + j n.
        let c = self.damping.as_slice();
        let k = self.stiffness.as_slice();
        for i in 0..n {
            let mut s = 0.0;
            for j in 0..n {
                s += c[i + j * n] * v[j] + k[i + j * n] * x[j];
            }
            force[i] = -s;
        }
    }
    fn linear_coefficients(&self) -> Option<(DMatrix<f64>, DMatrix<f64>)> {
        Some((self.damping.clone(), self.stiffness.clone()))
    }
}

/// Coulomb-type PTO of constant force level Φ (MODEL.md §7, the study of Fig. 3.15), with
/// optional latching factor `R` (§3.7.6) and an optional linear part.
#[derive(Clone, Debug, PartialEq)]
pub struct CoulombPto {
    /// Force level Φ [N] (≥ 0).
    pub force: f64,
    /// The stroke direction and release factor.
    pub element: CoulombElement,
    /// Optional linear part `−C ξ' − K ξ` acting in addition.
    pub linear: Option<LinearPto>,
}

impl CoulombPto {
    /// Coulomb damper `−Φ sign(ξ')` on a single DOF, release factor `r` (1 = plain Coulomb).
    pub fn single(force: f64, r: f64) -> Result<Self, TimeError> {
        Self::on_dof(1, 0, force, r)
    }

    /// Coulomb damper on DOF `dof` of `n`.
    pub fn on_dof(n: usize, dof: usize, force: f64, r: f64) -> Result<Self, TimeError> {
        if !(force.is_finite() && force >= 0.0) {
            return Err(TimeError::out_of_range(
                "force",
                force,
                "a finite number ≥ 0 N",
            ));
        }
        Ok(CoulombPto {
            force,
            element: CoulombElement::on_dof(n, dof, r)?,
            linear: None,
        })
    }

    /// Add a linear part (must have the same number of DOFs).
    pub fn with_linear(mut self, linear: LinearPto) -> Result<Self, TimeError> {
        if linear.n_dofs() != self.element.direction.len() {
            return Err(TimeError::Invalid(format!(
                "linear part has {} DOFs, Coulomb element {}",
                linear.n_dofs(),
                self.element.direction.len()
            )));
        }
        self.linear = Some(linear);
        Ok(self)
    }
}

impl Pto for CoulombPto {
    fn n_dofs(&self) -> usize {
        self.element.direction.len()
    }
    fn describe(&self) -> String {
        format!(
            "Coulomb PTO Φ = {:.6e} N, R = {}",
            self.force, self.element.release_factor
        )
    }
    fn smooth_force(&self, t: f64, x: &[f64], v: &[f64], z: &[f64], force: &mut [f64]) {
        match &self.linear {
            Some(l) => l.smooth_force(t, x, v, z, force),
            None => force.iter_mut().for_each(|f| *f = 0.0),
        }
    }
    fn coulomb(&self) -> Option<CoulombElement> {
        Some(self.element.clone())
    }
    fn coulomb_level(&self, _t: f64, _z: &[f64]) -> f64 {
        self.force
    }
}

/// A PTO that plays a prescribed periodic force, independent of the motion (open loop): on
/// channel `c` along direction `d_c` (length n), `f_c(t) = r(t) Σ_k Re(F_{c,k} e^{iω_k t})`
/// with the optional ramp `r(t) = ½(1 − cos(πt/T_r))` for `t < T_r` (the excitation's ramp,
/// [`crate::SimulationConfig::ramp`]), 1 after. The force on the DOFs is `Σ_c d_c f_c(t)`.
/// Used to replay the force of a frequency-domain optimal control (wec-freq's `control`).
#[derive(Clone, Debug, PartialEq)]
pub struct PrescribedForcePto {
    /// Number of DOFs n.
    pub n: usize,
    /// Direction of each channel (length n each).
    pub directions: Vec<Vec<f64>>,
    /// Angular frequencies ω_k [rad/s].
    pub omega: Vec<f64>,
    /// Complex amplitudes `F_{c,k}` [N or N·m]: `[channel][harmonic]`.
    pub amplitudes: Vec<Vec<num_complex::Complex64>>,
    /// Ramp duration T_r [s]; `None`: none.
    pub ramp: Option<f64>,
}

impl PrescribedForcePto {
    /// Validated construction: every direction of length `n` and finite, amplitudes of the
    /// length of `omega`, frequencies finite and ≥ 0, ramp > 0.
    pub fn new(
        n: usize,
        directions: Vec<Vec<f64>>,
        omega: Vec<f64>,
        amplitudes: Vec<Vec<num_complex::Complex64>>,
        ramp: Option<f64>,
    ) -> Result<Self, TimeError> {
        if directions.len() != amplitudes.len() {
            return Err(TimeError::Invalid(format!(
                "{} force directions for {} force channels",
                directions.len(),
                amplitudes.len()
            )));
        }
        for d in &directions {
            if d.len() != n || d.iter().any(|x| !x.is_finite()) {
                return Err(TimeError::Invalid(format!(
                    "a prescribed-force direction must have {n} finite entries"
                )));
            }
        }
        for a in &amplitudes {
            if a.len() != omega.len() || a.iter().any(|z| !(z.re.is_finite() && z.im.is_finite())) {
                return Err(TimeError::Invalid(format!(
                    "prescribed-force amplitudes must be {} finite complex numbers",
                    omega.len()
                )));
            }
        }
        if let Some(w) = omega.iter().find(|w| !(w.is_finite() && **w >= 0.0)) {
            return Err(TimeError::out_of_range(
                "omega",
                w,
                "a finite number ≥ 0 rad/s",
            ));
        }
        if let Some(r) = ramp {
            crate::error::positive("ramp", r)?;
        }
        Ok(PrescribedForcePto {
            n,
            directions,
            omega,
            amplitudes,
            ramp,
        })
    }

    /// The force of an optimal control (wec-freq's `control::ControlSolution`, one channel per
    /// PTO along `directions`, e.g. `ControlProblem::pto_directions`).
    pub fn from_control(
        solution: &wec_freq::control::ControlSolution,
        directions: Vec<Vec<f64>>,
        ramp: Option<f64>,
    ) -> Result<Self, TimeError> {
        let n = directions.first().map_or(0, |d| d.len());
        let m = directions.len();
        let amplitudes = (0..m)
            .map(|p| solution.force.iter().map(|f| f[p]).collect())
            .collect();
        Self::new(n, directions, solution.omega.clone(), amplitudes, ramp)
    }

    /// The force of channel `c` at time `t` [s] (ramp included).
    pub fn channel_force(&self, c: usize, t: f64) -> f64 {
        let f: f64 = self
            .omega
            .iter()
            .zip(&self.amplitudes[c])
            .map(|(&w, a)| a.re * (w * t).cos() - a.im * (w * t).sin())
            .sum();
        match self.ramp {
            Some(tr) if t < tr => f * 0.5 * (1.0 - (std::f64::consts::PI * t / tr).cos()),
            _ => f,
        }
    }
}

impl Pto for PrescribedForcePto {
    fn n_dofs(&self) -> usize {
        self.n
    }
    fn describe(&self) -> String {
        format!(
            "prescribed periodic force ({} channels, {} harmonics)",
            self.directions.len(),
            self.omega.len()
        )
    }
    fn smooth_force(&self, t: f64, _x: &[f64], _v: &[f64], _z: &[f64], force: &mut [f64]) {
        force.iter_mut().for_each(|f| *f = 0.0);
        for (c, d) in self.directions.iter().enumerate() {
            let fc = self.channel_force(c, t);
            for (f, di) in force.iter_mut().zip(d) {
                *f += di * fc;
            }
        }
    }
}

/// No PTO (free-floating body): zero force.
#[derive(Clone, Debug, PartialEq)]
pub struct NoPto {
    /// Number of DOFs.
    pub n: usize,
}

impl Pto for NoPto {
    fn n_dofs(&self) -> usize {
        self.n
    }
    fn describe(&self) -> String {
        "no PTO".into()
    }
    fn smooth_force(&self, _t: f64, _x: &[f64], _v: &[f64], _z: &[f64], force: &mut [f64]) {
        force.iter_mut().for_each(|f| *f = 0.0);
    }
    fn linear_coefficients(&self) -> Option<(DMatrix<f64>, DMatrix<f64>)> {
        Some((
            DMatrix::zeros(self.n, self.n),
            DMatrix::zeros(self.n, self.n),
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn linear_relative_pto_is_equal_and_opposite() {
        let p = LinearPto::relative(2, 0, 1, 3.0, 5.0).unwrap();
        let mut f = [0.0; 2];
        p.smooth_force(0.0, &[1.0, 0.5], &[2.0, -1.0], &[], &mut f);
        // f1 = −3·3 − 5·0.5 = −11.5
        assert_eq!(f, [-11.5, 11.5]);
    }

    #[test]
    fn bad_pto_parameters_are_rejected() {
        assert!(CoulombPto::single(1.0, 0.5).is_err());
        assert!(CoulombPto::single(-1.0, 1.0).is_err());
        assert!(CoulombPto::single(f64::NAN, 1.0).is_err());
        assert!(LinearPto::single(-1.0, 0.0).is_err());
        assert!(LinearPto::relative(2, 0, 0, 1.0, 1.0).is_err());
        let e = CoulombPto::single(1.0, 0.9).unwrap_err().to_string();
        assert!(e.contains("latching-r") && e.contains("0.9"), "{e}");
    }
}
