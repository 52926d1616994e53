//! PTO elements that modify or add to a PTO (MODEL.md §10): force saturation, end stops and
//! declutching. Each is a [`Pto`] (combine them with [`crate::PtoSet`]) and acts along a
//! **stroke direction** `d` (length `n`; stroke `s = dᵀξ`, stroke velocity `u = dᵀξ'`; a
//! force `F` along the stroke puts `F d` on the DOFs): `[1]` for one DOF, `e_i − e_j` for the
//! relative motion of two bodies (3.70), as [`crate::CoulombElement`].
//!
//! * [`Saturated`] — `|F_PTO| ≤ F_max` (10.1) around any PTO;
//! * [`EndStop`] — a stroke limit modelled as a stiff **Kelvin–Voigt spring–damper** (10.2),
//!   with the energy it dissipates integrated and its impacts counted;
//! * [`Declutched`] — a PTO whose force is switched off (declutched: the body moves freely)
//!   by a state-feedback law (10.3), the dual of latching (which holds the body still).
//!
//! These are written here rather than taken from a crate: they are a few lines of force
//! law each on top of this crate's `Pto` trait.

use nalgebra::DMatrix;

use crate::error::TimeError;
use crate::output::TimeSeries;
use crate::pto::{CoulombElement, Pto};

/// Checked stroke direction: length `n`, finite, not all zero; returns `(d, dᵀd)`.
fn stroke_direction(what: &str, d: &[f64], n: usize) -> Result<(Vec<f64>, f64), TimeError> {
    if d.len() != n {
        return Err(TimeError::Invalid(format!(
            "{what}: stroke direction has {} entries for {n} DOFs",
            d.len()
        )));
    }
    if d.iter().any(|x| !x.is_finite()) || d.iter().all(|&x| x == 0.0) {
        return Err(TimeError::Invalid(format!(
            "{what}: stroke direction {d:?} must be finite and not all zero"
        )));
    }
    let dd = d.iter().map(|x| x * x).sum();
    Ok((d.to_vec(), dd))
}

#[inline]
fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// Unit stroke direction on DOF `dof` of `n`.
pub fn dof_direction(n: usize, dof: usize) -> Result<Vec<f64>, TimeError> {
    if dof >= n {
        return Err(TimeError::out_of_range(
            "dof",
            dof,
            &format!("0 ≤ dof < {n}"),
        ));
    }
    let mut d = vec![0.0; n];
    d[dof] = 1.0;
    Ok(d)
}

/// Relative stroke direction `e_i − e_j` of two distinct DOFs of `n` (3.70).
pub fn relative_direction(n: usize, i: usize, j: usize) -> Result<Vec<f64>, TimeError> {
    if i >= n || j >= n || i == j {
        return Err(TimeError::Invalid(format!(
            "a relative stroke needs two distinct DOF indices below {n} (got {i} and {j})"
        )));
    }
    let mut d = vec![0.0; n];
    d[i] = 1.0;
    d[j] = -1.0;
    Ok(d)
}

// ---------------------------------------------------------------------------------------
// Saturation
// ---------------------------------------------------------------------------------------

/// Force saturation (10.1): the inner PTO's force along the stroke, `F = dᵀf/dᵀd`, is clipped
/// to `|F| ≤ F_max` (the part of `f` not along `d`, if any, is kept). With a Coulomb element
/// in the inner PTO, its level is capped at `F_max` and the smooth part at `F_max − Φ`, so
/// that `|F| ≤ F_max` while the stroke slides; while it is held, the holding force is the
/// constraint force `≤ R Φ` of (3.92) (so `R = 1` keeps the bound).
pub struct Saturated {
    inner: Box<dyn Pto>,
    f_max: f64,
    d: Vec<f64>,
    dd: f64,
}

impl Saturated {
    /// Saturate `inner` at `f_max` [N or N·m] (> 0) along stroke direction `direction`.
    pub fn new(inner: Box<dyn Pto>, direction: &[f64], f_max: f64) -> Result<Self, TimeError> {
        if !(f_max.is_finite() && f_max > 0.0) {
            return Err(TimeError::out_of_range(
                "max_force",
                f_max,
                "a finite number > 0 N",
            ));
        }
        let (d, dd) = stroke_direction("force saturation", direction, inner.n_dofs())?;
        Ok(Saturated {
            inner,
            f_max,
            d,
            dd,
        })
    }

    /// The limit `F_max` [N].
    pub fn max_force(&self) -> f64 {
        self.f_max
    }
}

impl Pto for Saturated {
    fn n_dofs(&self) -> usize {
        self.inner.n_dofs()
    }
    fn describe(&self) -> String {
        format!(
            "{} saturated at {:.6e} N",
            self.inner.describe(),
            self.f_max
        )
    }
    fn n_states(&self) -> usize {
        self.inner.n_states()
    }
    fn state_names(&self) -> Vec<String> {
        self.inner.state_names()
    }
    fn initial_state(&self) -> Vec<f64> {
        self.inner.initial_state()
    }
    fn smooth_force(&self, t: f64, x: &[f64], v: &[f64], z: &[f64], force: &mut [f64]) {
        self.inner.smooth_force(t, x, v, z, force);
        let limit = if self.inner.coulomb().is_some() {
            (self.f_max - self.coulomb_level(t, z)).max(0.0)
        } else {
            self.f_max
        };
        let f = dot(&self.d, force) / self.dd;
        let fc = f.clamp(-limit, limit);
        if fc != f {
            for (fi, di) in force.iter_mut().zip(&self.d) {
                *fi += (fc - f) * di;
            }
        }
    }
    fn coulomb(&self) -> Option<CoulombElement> {
        self.inner.coulomb()
    }
    fn coulomb_level(&self, t: f64, z: &[f64]) -> f64 {
        self.inner.coulomb_level(t, z).min(self.f_max)
    }
    fn state_derivative(&self, t: f64, x: &[f64], v: &[f64], z: &[f64], dz: &mut [f64]) {
        self.inner.state_derivative(t, x, v, z, dz)
    }
    fn check_state(&self, t: f64, z: &[f64]) -> Result<(), String> {
        self.inner.check_state(t, z)
    }
    fn added_mass(&self) -> Option<DMatrix<f64>> {
        self.inner.added_mass()
    }
    fn output_names(&self) -> Vec<String> {
        self.inner.output_names()
    }
    fn outputs(&self, t: f64, x: &[f64], v: &[f64], z: &[f64], out: &mut [f64]) {
        self.inner.outputs(t, x, v, z, out)
    }
}

// ---------------------------------------------------------------------------------------
// End stops
// ---------------------------------------------------------------------------------------

/// End stops on the stroke `s = dᵀξ` at `lower < 0 < upper` (the equilibrium `s = 0` lies
/// between them), each a Kelvin–Voigt spring–damper (10.2): with the penetration
/// `δ = s − upper > 0` or `δ = s − lower < 0`, the stroke force is
/// `F = −k_s δ − c_s u` while `δ ≠ 0` and 0 otherwise.
///
/// For a free mass `m` striking the stop at speed `v₀` this gives the exact restitution
/// `e = exp(−ζπ/√(1 − ζ²))`, `ζ = c_s / (2√(k_s m))`, and a contact time `π/ω_d`,
/// `ω_d = √(k_s/m) √(1 − ζ²)` (the linear model pulls briefly before separation, as it
/// must to give a velocity-independent `e`). [`EndStop::with_restitution`] sets `c_s` from
/// `e`. The RK4 step must resolve the contact: `ω_s dt ≤ 0.5` recommended,
/// [`EndStop::check_step`] refuses `ω_s dt > 1`.
///
/// Internal state: the energy dissipated in the stops `∫ c_s u² dt` over contact [J]
/// (`end_stop_dissipated_J`). Output: the penetration δ [m] (`end_stop_penetration`), from
/// which [`EndStop::count_impacts`] counts the impacts.
#[derive(Clone, Debug, PartialEq)]
pub struct EndStop {
    d: Vec<f64>,
    lower: f64,
    upper: f64,
    stiffness: f64,
    damping: f64,
}

impl EndStop {
    /// End stops at `lower < 0 < upper` [m or rad] on the stroke along `direction`, stiffness
    /// `k_s > 0` [N/m], damping `c_s ≥ 0` [N·s/m].
    pub fn new(
        direction: &[f64],
        lower: f64,
        upper: f64,
        stiffness: f64,
        damping: f64,
    ) -> Result<Self, TimeError> {
        let (d, _) = stroke_direction("end stop", direction, direction.len())?;
        for (name, v) in [("lower", lower), ("upper", upper)] {
            if !v.is_finite() {
                return Err(TimeError::out_of_range(
                    &format!("end stop {name}"),
                    v,
                    "a finite number (m or rad)",
                ));
            }
        }
        if upper <= 0.0 {
            return Err(TimeError::out_of_range(
                "end stop upper",
                upper,
                "> 0: the stop must lie beyond the equilibrium position (stroke 0)",
            ));
        }
        if lower >= 0.0 {
            return Err(TimeError::out_of_range(
                "end stop lower",
                lower,
                "< 0: the stop must lie beyond the equilibrium position (stroke 0)",
            ));
        }
        if !(stiffness.is_finite() && stiffness > 0.0) {
            return Err(TimeError::out_of_range(
                "end stop stiffness",
                stiffness,
                "a finite number > 0 N/m",
            ));
        }
        if !(damping.is_finite() && damping >= 0.0) {
            return Err(TimeError::out_of_range(
                "end stop damping",
                damping,
                "a finite number ≥ 0 N·s/m",
            ));
        }
        Ok(EndStop {
            d,
            lower,
            upper,
            stiffness,
            damping,
        })
    }

    /// As [`EndStop::new`] with the damping that gives restitution `e ∈ (0, 1]` for an impact
    /// of effective mass `mass` [kg] (> 0; e.g. `M + A(∞)` of the DOF):
    /// `ζ = −ln e / √(π² + ln² e)`, `c_s = 2ζ√(k_s m)`.
    pub fn with_restitution(
        direction: &[f64],
        lower: f64,
        upper: f64,
        stiffness: f64,
        restitution: f64,
        mass: f64,
    ) -> Result<Self, TimeError> {
        if !(restitution.is_finite() && restitution > 0.0 && restitution <= 1.0) {
            return Err(TimeError::out_of_range(
                "end stop restitution",
                restitution,
                "0 < e ≤ 1",
            ));
        }
        if !(mass.is_finite() && mass > 0.0) {
            return Err(TimeError::out_of_range(
                "end stop mass",
                mass,
                "a finite number > 0 kg",
            ));
        }
        let zeta = zeta_of_restitution(restitution);
        let ks = if stiffness.is_finite() && stiffness > 0.0 {
            stiffness
        } else {
            return Err(TimeError::out_of_range(
                "end stop stiffness",
                stiffness,
                "a finite number > 0 N/m",
            ));
        };
        Self::new(direction, lower, upper, ks, 2.0 * zeta * (ks * mass).sqrt())
    }

    /// Stroke limits `(lower, upper)`.
    pub fn limits(&self) -> (f64, f64) {
        (self.lower, self.upper)
    }

    /// `(k_s, c_s)`.
    pub fn coefficients(&self) -> (f64, f64) {
        (self.stiffness, self.damping)
    }

    /// Penetration δ of stroke `s` (0 between the stops).
    #[inline]
    pub fn penetration(&self, s: f64) -> f64 {
        if s > self.upper {
            s - self.upper
        } else if s < self.lower {
            s - self.lower
        } else {
            0.0
        }
    }

    /// Refuse a time step that does not resolve the contact of effective mass `mass` [kg]:
    /// `ω_s dt > 1`, `ω_s = √(k_s/m)`.
    pub fn check_step(&self, dt: f64, mass: f64) -> Result<(), TimeError> {
        let ws = (self.stiffness / mass).sqrt();
        if (ws * dt).is_nan() || ws * dt > 1.0 {
            return Err(TimeError::out_of_range(
                "dt",
                dt,
                &format!(
                    "≤ {:.4e} s to resolve the end-stop contact (ω_s = √(k_s/m) = {ws:.4} rad/s, \
                     contact time {:.4e} s; ω_s dt ≤ 0.5 recommended)",
                    1.0 / ws,
                    std::f64::consts::PI / ws
                ),
            ));
        }
        Ok(())
    }

    /// Number of impacts in a recorded penetration series (the `end_stop_penetration` output
    /// column): entries into contact from free travel (and a start in contact). Exact when
    /// every contact spans recorded samples, i.e. record every step and a step that resolves
    /// the contact ([`EndStop::check_step`]).
    pub fn count_impacts(penetration: &[f64]) -> usize {
        let mut count = 0;
        let mut prev = 0.0f64;
        for &p in penetration {
            if p != 0.0 && (prev == 0.0 || prev.signum() != p.signum()) {
                count += 1;
            }
            prev = p;
        }
        count
    }

    /// Impacts counted in the first output column of `series` whose name ends with
    /// `name_suffix` (e.g. `"end_stop_penetration"`, or `"stop.end_stop_penetration"` for the
    /// member `stop` of a [`crate::PtoSet`], where names are prefixed); `None` without one.
    pub fn impacts_in(series: &TimeSeries, name_suffix: &str) -> Option<usize> {
        let q = series
            .pto_output_names
            .iter()
            .position(|s| s.ends_with(name_suffix))?;
        Some(Self::count_impacts(&series.pto_outputs[q]))
    }

    /// Impacts of every end stop recorded in `series`: `(column name, impacts)` for each
    /// output column ending with `end_stop_penetration`.
    pub fn all_impacts(series: &TimeSeries) -> Vec<(String, usize)> {
        series
            .pto_output_names
            .iter()
            .zip(&series.pto_outputs)
            .filter(|(n, _)| n.ends_with("end_stop_penetration"))
            .map(|(n, p)| (n.clone(), Self::count_impacts(p)))
            .collect()
    }
}

/// Damping ratio of a Kelvin–Voigt contact with restitution `e` (10.2).
pub fn zeta_of_restitution(e: f64) -> f64 {
    let l = e.ln();
    -l / (std::f64::consts::PI * std::f64::consts::PI + l * l).sqrt()
}

impl Pto for EndStop {
    fn n_dofs(&self) -> usize {
        self.d.len()
    }
    fn describe(&self) -> String {
        format!(
            "end stops at {} / {} (k_s = {:.4e} N/m, c_s = {:.4e} N·s/m)",
            self.lower, self.upper, self.stiffness, self.damping
        )
    }
    fn n_states(&self) -> usize {
        1
    }
    fn state_names(&self) -> Vec<String> {
        vec!["end_stop_dissipated_J".into()]
    }
    fn smooth_force(&self, _t: f64, x: &[f64], v: &[f64], _z: &[f64], force: &mut [f64]) {
        let delta = self.penetration(dot(&self.d, x));
        let f = if delta != 0.0 {
            -self.stiffness * delta - self.damping * dot(&self.d, v)
        } else {
            0.0
        };
        for (fi, di) in force.iter_mut().zip(&self.d) {
            *fi = f * di;
        }
    }
    fn state_derivative(&self, _t: f64, x: &[f64], v: &[f64], _z: &[f64], dz: &mut [f64]) {
        let delta = self.penetration(dot(&self.d, x));
        dz[0] = if delta != 0.0 {
            let u = dot(&self.d, v);
            self.damping * u * u
        } else {
            0.0
        };
    }
    fn output_names(&self) -> Vec<String> {
        vec!["end_stop_penetration".into()]
    }
    fn outputs(&self, _t: f64, x: &[f64], _v: &[f64], _z: &[f64], out: &mut [f64]) {
        out[0] = self.penetration(dot(&self.d, x));
    }
}

// ---------------------------------------------------------------------------------------
// Declutching
// ---------------------------------------------------------------------------------------

/// Declutching control (10.3): the inner PTO's force is applied (clutch engaged) except
/// while the stroke returns towards the centre from beyond `x_on`:
/// declutched ⇔ `s u < 0` and `|s| > x_on` (`s = dᵀξ`, `u = dᵀξ'`).
///
/// The body then moves freely near the ends of its stroke on the way back and the PTO takes
/// hold for the rest of the cycle — the dual of latching, which holds it still at the ends.
/// `x_on = 0`: the PTO acts only on the outward strokes; `x_on` beyond the largest stroke:
/// the inner PTO unchanged. The inner PTO's states keep evolving while declutched. The
/// inner PTO must not have a Coulomb element (its level cannot see the stroke). Extra state:
/// the time declutched [s] (`declutched_s`); extra output `engaged` (1 or 0).
pub struct Declutched {
    inner: Box<dyn Pto>,
    d: Vec<f64>,
    x_on: f64,
}

impl Declutched {
    /// Declutch `inner` on the stroke along `direction` with engagement stroke `x_on ≥ 0`.
    pub fn new(inner: Box<dyn Pto>, direction: &[f64], x_on: f64) -> Result<Self, TimeError> {
        if !(x_on.is_finite() && x_on >= 0.0) {
            return Err(TimeError::out_of_range(
                "declutch engage_within",
                x_on,
                "a finite number ≥ 0 (m or rad)",
            ));
        }
        if inner.coulomb().is_some() {
            return Err(TimeError::Invalid(
                "declutching of a PTO with a Coulomb element is not supported (its level cannot \
                 depend on the stroke); use a smooth PTO"
                    .into(),
            ));
        }
        let (d, _) = stroke_direction("declutching", direction, inner.n_dofs())?;
        Ok(Declutched { inner, d, x_on })
    }

    /// Whether the clutch is engaged at positions `x` and velocities `v` (10.3).
    #[inline]
    pub fn engaged(&self, x: &[f64], v: &[f64]) -> bool {
        let s = dot(&self.d, x);
        let u = dot(&self.d, v);
        !(s * u < 0.0 && s.abs() > self.x_on)
    }
}

impl Pto for Declutched {
    fn n_dofs(&self) -> usize {
        self.inner.n_dofs()
    }
    fn describe(&self) -> String {
        format!(
            "{} declutched on return strokes beyond {}",
            self.inner.describe(),
            self.x_on
        )
    }
    fn n_states(&self) -> usize {
        self.inner.n_states() + 1
    }
    fn state_names(&self) -> Vec<String> {
        let mut v = self.inner.state_names();
        v.push("declutched_s".into());
        v
    }
    fn initial_state(&self) -> Vec<f64> {
        let mut v = self.inner.initial_state();
        v.push(0.0);
        v
    }
    fn smooth_force(&self, t: f64, x: &[f64], v: &[f64], z: &[f64], force: &mut [f64]) {
        if self.engaged(x, v) {
            let m = self.inner.n_states();
            self.inner.smooth_force(t, x, v, &z[..m], force);
        } else {
            force.iter_mut().for_each(|f| *f = 0.0);
        }
    }
    fn state_derivative(&self, t: f64, x: &[f64], v: &[f64], z: &[f64], dz: &mut [f64]) {
        let m = self.inner.n_states();
        self.inner.state_derivative(t, x, v, &z[..m], &mut dz[..m]);
        dz[m] = if self.engaged(x, v) { 0.0 } else { 1.0 };
    }
    fn check_state(&self, t: f64, z: &[f64]) -> Result<(), String> {
        self.inner.check_state(t, &z[..self.inner.n_states()])
    }
    fn added_mass(&self) -> Option<DMatrix<f64>> {
        self.inner.added_mass()
    }
    fn output_names(&self) -> Vec<String> {
        let mut v = self.inner.output_names();
        v.push("engaged".into());
        v
    }
    fn outputs(&self, t: f64, x: &[f64], v: &[f64], z: &[f64], out: &mut [f64]) {
        let m = self.inner.n_states();
        let no = out.len() - 1;
        self.inner.outputs(t, x, v, &z[..m], &mut out[..no]);
        out[no] = if self.engaged(x, v) { 1.0 } else { 0.0 };
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::pto::{CoulombPto, LinearPto};

    #[test]
    fn relative_saturation_is_equal_and_opposite() {
        let inner = LinearPto::relative(2, 0, 1, 1.0e5, 0.0).unwrap();
        let d = relative_direction(2, 0, 1).unwrap();
        let s = Saturated::new(Box::new(inner), &d, 3.0e4).unwrap();
        let mut f = [0.0; 2];
        s.smooth_force(0.0, &[0.0, 0.0], &[1.0, 0.2], &[], &mut f);
        assert_eq!(f, [-3.0e4, 3.0e4]);
        s.smooth_force(0.0, &[0.0, 0.0], &[0.1, -0.05], &[], &mut f);
        assert!((f[0] + 1.5e4).abs() < 1e-9 && (f[1] - 1.5e4).abs() < 1e-9);
        // A Coulomb PTO saturated below its level: level F_max, no smooth force left.
        let c = Saturated::new(
            Box::new(CoulombPto::single(5.0e4, 1.0).unwrap()),
            &[1.0],
            2.0e4,
        )
        .unwrap();
        assert_eq!(c.coulomb_level(0.0, &[]), 2.0e4);
        // End stop on a relative stroke: equal and opposite, zero between the stops.
        let e = EndStop::new(&d, -0.5, 0.5, 1.0e6, 1.0e3).unwrap();
        let mut g = [0.0; 2];
        e.smooth_force(0.0, &[0.7, 0.1], &[0.3, 0.1], &[], &mut g);
        assert!((g[0] + (1.0e6 * 0.1 + 1.0e3 * 0.2)).abs() < 1e-6 && g[0] == -g[1]);
        e.smooth_force(0.0, &[0.3, 0.1], &[0.3, 0.1], &[], &mut g);
        assert_eq!(g, [0.0, 0.0]);
        assert_eq!(
            EndStop::count_impacts(&[0.0, 0.1, 0.2, 0.0, -0.1, 0.1, 0.0]),
            3
        );
        assert!((zeta_of_restitution(1.0)).abs() < 1e-15);
    }
}
