//! Quadratic viscous drag (MODEL.md §9) and its equivalent linearisation in the frequency
//! domain.
//!
//! # The drag term
//! One [`QuadraticDrag`] acts on one DOF `d` of the model. Its *drag centre* moves with the
//! velocity `L ξ'_d` along the unit direction `n` (`L = 1` and `n` the axis of the mode for
//! a translation; for a rotation `L` [m] is the lever arm from the rotation axis to the drag
//! centre and `n` the direction in which that centre moves, perpendicular to the axis and
//! the arm — e.g. a flap pitching about a hinge at its foot, drag centre `L` above the
//! hinge, `n = x̂`). With the undisturbed wave particle velocity `u_w = n · u(p)` at the
//! point `p` ([`wec_waves::kinematics`]; or `u_w = 0` when the term ignores the waves) the
//! relative velocity is `v_r = L ξ'_d − u_w` and (9.1)
//!
//! `F_d = −½ ρ C_d A |v_r| v_r`, generalised force on DOF `d`: `L F_d` [N or N·m].
//!
//! `A` [m²] is the area projected on the plane normal to `n`. For a rotation, `½ρC_dA L³`
//! is the usual `½ρC_d ∫ |r|³ dA` of a strip integral lumped at one radius.
//!
//! # Equivalent linearisation
//! The drag is replaced by a linear damper `B_eq` on the relative velocity,
//! `F_d ≈ −B_eq v_r`, i.e. `L² B_eq` added to the damping of DOF `d` and `L B_eq û_w` to its
//! excitation, with
//! * a **regular** wave (one component) — the describing function (first harmonic of
//!   `|v| v` for `v = V cos θ`): `B_eq = (8/3π) ½ρC_dA |V_r|` (9.2);
//! * an **irregular** sea — the stochastic (Gaussian) linearisation, minimising the mean
//!   square error for a Gaussian `v_r`: `B_eq = √(8/π) ½ρC_dA σ_vr`,
//!   `σ_vr² = Σ_i ½ |V_r,i|²` (9.3).
//!
//! Both give a linearised mean dissipation `½ B_eq |V_r|²` (resp. `B_eq σ²`) equal to the mean
//! of `½ρC_dA |v_r|³` for the assumed sinusoidal (Gaussian) `v_r`. `V_r` depends on `B_eq`,
//! so [`Device::respond_with_drag`] iterates `B ← B + α (B_new(B) − B)` from `B = 0` until
//! `max_terms |B_new − B| / B_new ≤ tolerance` ([`DragLinearisationOptions`]); with
//! `α = ½` the iteration contracts by at least ½ per step for any drag (the undamped map
//! has slope in (−1, 0)), and a run that does not reach the tolerance is refused with the
//! numbers ([`FreqError::NotConverged`]).

use nalgebra::DVector;
use num_complex::Complex64;
use wec_hydro::{Depth, Hydrodynamics, Mode};
use wec_waves::components::WaveComponents;
use wec_waves::kinematics::{validate_point, velocity_transfer};

use crate::{out_of_range, solve, Device, FreqError};

/// The user's description of one drag term (plain data; checked by [`QuadraticDrag::new`]).
#[derive(Clone, Debug, PartialEq)]
pub struct DragSpec {
    /// Model DOF index `d` (0-based, in the order of [`Hydrodynamics::dofs`]).
    pub dof: usize,
    /// Drag coefficient `C_d` (≥ 0, dimensionless).
    pub drag_coefficient: f64,
    /// Projected area `A` [m²] (≥ 0).
    pub area: f64,
    /// Lever arm `L` [m] of a rotational DOF (required, > 0); must be `None` (or 1) for a
    /// translation.
    pub lever: Option<f64>,
    /// Unit direction `n` of the drag-centre velocity (normalised here). `None`: the mode's
    /// axis for a translation; required for a rotation.
    pub direction: Option<[f64; 3]>,
    /// Point `p` [m] where the wave velocity is evaluated (in the water, `z ≤ 0`). `None`: the
    /// body's reference point with `z` capped at 0.
    pub point: Option<[f64; 3]>,
    /// `true`: drag on the velocity relative to the undisturbed wave particle velocity;
    /// `false`: on the body velocity alone.
    pub wave_velocity: bool,
}

impl DragSpec {
    /// Drag on translational DOF `dof` with coefficient `cd` and area `area` [m²], relative to
    /// the wave particle velocity at the body's reference point.
    pub fn new(dof: usize, cd: f64, area: f64) -> Self {
        DragSpec {
            dof,
            drag_coefficient: cd,
            area,
            lever: None,
            direction: None,
            point: None,
            wave_velocity: true,
        }
    }

    /// The same term with the wave velocity evaluated at `point` [m].
    pub fn at(mut self, point: [f64; 3]) -> Self {
        self.point = Some(point);
        self
    }

    /// The same term on the body velocity alone (`u_w = 0`).
    pub fn without_wave_velocity(mut self) -> Self {
        self.wave_velocity = false;
        self
    }
}

/// A validated quadratic drag term (see the module docs). Build with [`QuadraticDrag::new`].
#[derive(Clone, Debug, PartialEq)]
pub struct QuadraticDrag {
    dof: usize,
    coefficient: f64,
    lever: f64,
    direction: [f64; 3],
    point: [f64; 3],
    wave_velocity: bool,
    depth: Depth,
    gravity: f64,
    label: String,
}

impl QuadraticDrag {
    /// Check `spec` against the model `hydro` (DOF in range, `C_d ≥ 0`, `A ≥ 0`, lever and
    /// direction as the mode requires, point in the water) and take ρ, g and the depth from
    /// `hydro`.
    pub fn new(hydro: &dyn Hydrodynamics, spec: &DragSpec) -> Result<Self, FreqError> {
        let n = hydro.n_dofs();
        let dof = *hydro.dofs().get(spec.dof).ok_or_else(|| {
            out_of_range(
                "drag dof",
                spec.dof as f64,
                &format!("an active DOF index 0 ≤ dof < {n}"),
            )
        })?;
        let labels = hydro.dof_labels();
        let label = labels[spec.dof].clone();
        for (field, v, unit) in [
            ("drag_coefficient", spec.drag_coefficient, ""),
            ("area", spec.area, " m^2"),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(out_of_range(
                    &format!("drag {label} {field}"),
                    v,
                    &format!("a finite number >= 0{unit}"),
                ));
            }
        }
        let rotation = dof.mode.is_rotation();
        let lever = match (rotation, spec.lever) {
            (false, None) => 1.0,
            (false, Some(1.0)) => 1.0,
            (false, Some(l)) => {
                return Err(out_of_range(
                    &format!("drag {label} lever"),
                    l,
                    "not set for a translation (the drag centre moves with the body)",
                ))
            }
            (true, Some(l)) if l.is_finite() && l > 0.0 => l,
            (true, Some(l)) => {
                return Err(out_of_range(
                    &format!("drag {label} lever"),
                    l,
                    "a finite number > 0 m (arm from the rotation axis to the drag centre)",
                ))
            }
            (true, None) => {
                return Err(FreqError::Invalid(format!(
                    "drag on {label}: a rotational DOF needs the lever arm L [m] and the \
                     direction n of the drag-centre velocity"
                )))
            }
        };
        let direction = match (spec.direction, dof.mode) {
            (Some(d), _) => {
                let norm = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
                if !(norm.is_finite() && norm > 0.0) {
                    return Err(FreqError::Invalid(format!(
                        "drag on {label}: direction {d:?} is not a finite non-zero vector"
                    )));
                }
                [d[0] / norm, d[1] / norm, d[2] / norm]
            }
            (None, Mode::Surge) => [1.0, 0.0, 0.0],
            (None, Mode::Sway) => [0.0, 1.0, 0.0],
            (None, Mode::Heave) => [0.0, 0.0, 1.0],
            (None, _) => {
                return Err(FreqError::Invalid(format!(
                    "drag on {label}: a rotational DOF needs the direction n of the drag-centre \
                     velocity"
                )))
            }
        };
        let depth = hydro.depth();
        let point = match spec.point {
            Some(p) => p,
            None => {
                let r = hydro
                    .bodies()
                    .get(dof.body)
                    .map_or([0.0; 3], |b| b.reference_point);
                [r[0], r[1], r[2].min(0.0)]
            }
        };
        let point = validate_point(point, depth).map_err(|e| {
            FreqError::Invalid(format!("drag on {label}: wave-velocity point: {e}"))
        })?;
        Ok(QuadraticDrag {
            dof: spec.dof,
            coefficient: 0.5 * hydro.density() * spec.drag_coefficient * spec.area,
            lever,
            direction,
            point,
            wave_velocity: spec.wave_velocity,
            depth,
            gravity: hydro.gravity(),
            label,
        })
    }

    /// Model DOF index `d`.
    pub fn dof(&self) -> usize {
        self.dof
    }

    /// `k = ½ ρ C_d A` [kg/m] (9.1).
    pub fn coefficient(&self) -> f64 {
        self.coefficient
    }

    /// Lever arm `L` [m] (1 for a translation).
    pub fn lever(&self) -> f64 {
        self.lever
    }

    /// Unit direction `n` of the drag-centre velocity.
    pub fn direction(&self) -> [f64; 3] {
        self.direction
    }

    /// Point `p` [m] where the wave velocity is taken.
    pub fn point(&self) -> [f64; 3] {
        self.point
    }

    /// Whether the drag acts on the velocity relative to the waves.
    pub fn includes_wave_velocity(&self) -> bool {
        self.wave_velocity
    }

    /// Label of the DOF (e.g. `"float_heave"`).
    pub fn label(&self) -> &str {
        &self.label
    }

    /// Complex wave velocity `û_w = n · û(p)` [m/s per m of elevation at the origin] of a
    /// component `omega` [rad/s] travelling towards `heading` [rad]; 0 when the term ignores
    /// the waves.
    pub fn wave_velocity_transfer(&self, omega: f64, heading: f64) -> Complex64 {
        if !self.wave_velocity {
            return Complex64::new(0.0, 0.0);
        }
        let u = velocity_transfer(omega, heading, self.point, self.depth, self.gravity);
        u[0] * self.direction[0] + u[1] * self.direction[1] + u[2] * self.direction[2]
    }

    /// The generalised drag force `L F_d = −L k |v_r| v_r` [N or N·m] for the DOF velocity
    /// `velocity` [m/s or rad/s] and the wave velocity `wave_velocity` [m/s] (9.1).
    #[inline]
    pub fn force(&self, velocity: f64, wave_velocity: f64) -> f64 {
        let vr = self.lever * velocity - wave_velocity;
        -self.lever * self.coefficient * vr.abs() * vr
    }
}

/// Settings of the equivalent-linearisation iteration (module docs).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DragLinearisationOptions {
    /// Stop when `max |B_new − B| / B_new ≤ tolerance` over the terms (default 1e-9).
    pub tolerance: f64,
    /// Refuse after this many iterations (default 500).
    pub max_iterations: usize,
    /// Relaxation factor `α ∈ (0, 1]` (default ½).
    pub relaxation: f64,
}

impl Default for DragLinearisationOptions {
    fn default() -> Self {
        DragLinearisationOptions {
            tolerance: 1e-9,
            max_iterations: 500,
            relaxation: 0.5,
        }
    }
}

/// Which linearisation was used.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LinearisationKind {
    /// Regular wave: describing function (9.2).
    DescribingFunction,
    /// Irregular sea: stochastic (Gaussian) linearisation (9.3).
    Stochastic,
}

/// The converged linearised response (frequency domain, with drag).
#[derive(Clone, Debug, PartialEq)]
pub struct LinearisedDrag {
    /// Describing function or stochastic.
    pub kind: LinearisationKind,
    /// `B_eq` of each term [kg/s] (on the relative velocity of the drag centre).
    pub equivalent_damping: Vec<f64>,
    /// Relative-velocity amplitude `|V_r|` (regular) or standard deviation `σ_vr`
    /// (irregular) of each term [m/s].
    pub relative_velocity: Vec<f64>,
    /// Mean power each term takes from the body, `⟨−L F_d ξ'_d⟩` [W] (less than its
    /// dissipation `⟨k|v_r|³⟩` by the work the waves do through it).
    pub drag_power: Vec<f64>,
    /// Complex displacements `X_i` [m, rad] per wave component.
    pub displacement: Vec<DVector<Complex64>>,
    /// Displacement amplitude `|X|` (regular) or standard deviation `√(Σ|X_i|²/2)` (irregular)
    /// of each DOF [m, rad].
    pub displacement_size: DVector<f64>,
    /// Mean power of each linear PTO of the device [W] (3.30, 3.63).
    pub pto_power: Vec<f64>,
    /// Total PTO power [W].
    pub power: f64,
    /// Iterations used.
    pub iterations: usize,
    /// Final relative change of `B_eq`.
    pub change: f64,
}

impl Device<'_> {
    /// The response of the device to `sea` with the quadratic drag terms `drag` replaced by
    /// their equivalent linear dampers, iterated to convergence (module docs; (9.2) for one
    /// component, (9.3) for several). Errors: a frequency outside the data, a singular system,
    /// a drag term for another model size, or no convergence within `options`.
    pub fn respond_with_drag(
        &self,
        drag: &[QuadraticDrag],
        sea: &WaveComponents,
        options: &DragLinearisationOptions,
    ) -> Result<LinearisedDrag, FreqError> {
        self.validate()?;
        let n = self.n();
        if sea.is_empty() {
            return Err(FreqError::Invalid("the sea state has no components".into()));
        }
        let opt = *options;
        if !(opt.tolerance.is_finite() && opt.tolerance > 0.0) {
            return Err(out_of_range("drag tolerance", opt.tolerance, "> 0"));
        }
        if !(opt.relaxation.is_finite() && opt.relaxation > 0.0 && opt.relaxation <= 1.0) {
            return Err(out_of_range("drag relaxation", opt.relaxation, "0 < α ≤ 1"));
        }
        for t in drag {
            if t.dof >= n {
                return Err(FreqError::Invalid(format!(
                    "drag term on DOF {} for a model of {n} DOFs",
                    t.dof
                )));
            }
        }
        let m = sea.len();
        let kind = if m == 1 {
            LinearisationKind::DescribingFunction
        } else {
            LinearisationKind::Stochastic
        };
        // Per component: impedance without drag, excitation, wave velocities.
        let mut z0 = Vec::with_capacity(m);
        let mut f0 = Vec::with_capacity(m);
        let mut uw = Vec::with_capacity(m);
        for i in 0..m {
            let w = sea.omega[i];
            self.check_omega(w)?;
            let eta = Complex64::from_polar(sea.amplitude[i], sea.phase[i]);
            z0.push(self.impedance(w));
            f0.push(self.excitation(w) * eta);
            uw.push(
                drag.iter()
                    .map(|t| t.wave_velocity_transfer(w, self.heading) * eta)
                    .collect::<Vec<_>>(),
            );
        }
        let nt = drag.len();
        let solve_all = |b: &[f64]| -> Result<Vec<DVector<Complex64>>, FreqError> {
            (0..m)
                .map(|i| {
                    let w = sea.omega[i];
                    let mut z = z0[i].clone();
                    let mut f = f0[i].clone();
                    for (q, t) in drag.iter().enumerate() {
                        let l = t.lever;
                        z[(t.dof, t.dof)] += Complex64::new(0.0, w * l * l * b[q]);
                        f[t.dof] += uw[i][q] * (l * b[q]);
                    }
                    solve(z, &f).ok_or(FreqError::Singular(w))
                })
                .collect()
        };
        let rel_velocity = |x: &[DVector<Complex64>]| -> Vec<f64> {
            drag.iter()
                .enumerate()
                .map(|(q, t)| {
                    let s: f64 = (0..m)
                        .map(|i| {
                            let u = Complex64::new(0.0, sea.omega[i]) * x[i][t.dof];
                            (u * t.lever - uw[i][q]).norm_sqr()
                        })
                        .sum();
                    match kind {
                        LinearisationKind::DescribingFunction => s.sqrt(),
                        LinearisationKind::Stochastic => (0.5 * s).sqrt(),
                    }
                })
                .collect()
        };
        let gain = match kind {
            LinearisationKind::DescribingFunction => 8.0 / (3.0 * std::f64::consts::PI),
            LinearisationKind::Stochastic => (8.0 / std::f64::consts::PI).sqrt(),
        };
        let mut b = vec![0.0; nt];
        let mut x = solve_all(&b)?;
        let mut iterations = 0;
        let mut change;
        loop {
            let v = rel_velocity(&x);
            let b_new: Vec<f64> = drag
                .iter()
                .zip(&v)
                .map(|(t, v)| gain * t.coefficient * v)
                .collect();
            change = b
                .iter()
                .zip(&b_new)
                .map(|(o, nw)| {
                    let d = (nw - o).abs();
                    if d == 0.0 {
                        0.0
                    } else {
                        d / nw.abs().max(o.abs())
                    }
                })
                .fold(0.0, f64::max);
            if change <= opt.tolerance {
                break;
            }
            if iterations >= opt.max_iterations {
                return Err(FreqError::NotConverged {
                    what: "quadratic-drag linearisation".into(),
                    iterations,
                    change,
                    tolerance: opt.tolerance,
                    detail: format!(
                        "B_eq = {:?} kg/s, target {:?} kg/s",
                        b.iter().map(|x| format!("{x:.6e}")).collect::<Vec<_>>(),
                        b_new.iter().map(|x| format!("{x:.6e}")).collect::<Vec<_>>()
                    ),
                });
            }
            for (o, nw) in b.iter_mut().zip(&b_new) {
                *o += opt.relaxation * (nw - *o);
            }
            x = solve_all(&b)?;
            iterations += 1;
        }
        let relative_velocity = rel_velocity(&x);
        let drag_power = drag
            .iter()
            .enumerate()
            .map(|(q, t)| {
                (0..m)
                    .map(|i| {
                        let u = Complex64::new(0.0, sea.omega[i]) * x[i][t.dof];
                        let vr = u * t.lever - uw[i][q];
                        0.5 * t.lever * b[q] * (vr * u.conj()).re
                    })
                    .sum()
            })
            .collect();
        let pto_power: Vec<f64> = self
            .ptos
            .iter()
            .map(|p| {
                (0..m)
                    .map(|i| {
                        let y: Complex64 = p
                            .direction
                            .iter()
                            .zip(x[i].iter())
                            .map(|(e, xi)| xi * *e)
                            .sum();
                        0.5 * sea.omega[i] * sea.omega[i] * p.damping * y.norm_sqr()
                    })
                    .sum()
            })
            .collect();
        let displacement_size = DVector::from_fn(n, |d, _| {
            let s: f64 = x.iter().map(|xi| xi[d].norm_sqr()).sum();
            match kind {
                LinearisationKind::DescribingFunction => s.sqrt(),
                LinearisationKind::Stochastic => (0.5 * s).sqrt(),
            }
        });
        Ok(LinearisedDrag {
            kind,
            equivalent_damping: b,
            relative_velocity,
            drag_power,
            displacement: x,
            displacement_size,
            power: pto_power.iter().sum(),
            pto_power,
            iterations,
            change,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use wec_hydro::Hemisphere;
    use wec_waves::components::{discretise, Discretisation};
    use wec_waves::spectrum::PiersonMoskowitz;

    fn hemi() -> Hemisphere {
        Hemisphere::new(5.0, 1025.0, 9.81).unwrap()
    }

    /// The converged describing-function damper satisfies (9.2) with the response it
    /// produces, and the energy balance of the linearised system closes: wave power in
    /// `½ Re(U* F_e)` = PTO + radiated `½ B |U|²` + drag `drag_power`.
    #[test]
    fn describing_function_fixed_point_and_energy_balance() {
        let h = hemi();
        let dev = Device::single(&h, 2.0e5, 0.0);
        let w = 2.0 * std::f64::consts::PI / 7.0;
        let sea = WaveComponents::regular(1.0, w, 0.3);
        for waves in [false, true] {
            let mut spec = DragSpec::new(0, 1.5, 78.5).at([0.0, 0.0, -1.0]);
            spec.wave_velocity = waves;
            let d = QuadraticDrag::new(&h, &spec).unwrap();
            let r = dev
                .respond_with_drag(
                    std::slice::from_ref(&d),
                    &sea,
                    &DragLinearisationOptions::default(),
                )
                .unwrap();
            assert_eq!(r.kind, LinearisationKind::DescribingFunction);
            let x = r.displacement[0][0];
            let u = Complex64::new(0.0, w) * x;
            let uw = d.wave_velocity_transfer(w, 0.0) * Complex64::from_polar(1.0, 0.3);
            let vr = (u - uw).norm();
            let b = 8.0 / (3.0 * std::f64::consts::PI) * d.coefficient() * vr;
            assert!((r.equivalent_damping[0] - b).abs() < 1e-8 * b, "{r:?}");
            // Energy balance with the equivalent system.
            let fe = h.excitation(w, 0.0)[0] * Complex64::from_polar(1.0, 0.3);
            let fdrag_exc = uw * b;
            let delivered = 0.5 * (u.conj() * (fe + fdrag_exc)).re;
            let radiated = 0.5 * h.radiation_damping(w)[(0, 0)] * u.norm_sqr();
            let drag_body = 0.5 * b * u.norm_sqr();
            let lhs = delivered;
            let rhs = r.power + radiated + drag_body;
            assert!((lhs - rhs).abs() < 1e-9 * lhs, "{lhs} vs {rhs}");
            // drag_power = body-side drag power ½ B Re((U − U_w) U*).
            let dp = 0.5 * b * ((u - uw) * u.conj()).re;
            assert!((r.drag_power[0] - dp).abs() < 1e-9 * dp.abs().max(1.0));
        }
    }

    /// Stochastic linearisation (9.3): the fixed point holds with σ from all components; no
    /// drag gives the plain irregular-sea response (3.63).
    #[test]
    fn stochastic_fixed_point_and_no_drag_limit() {
        let h = hemi();
        let dev = Device::single(&h, 2.0e5, 0.0);
        let pm = PiersonMoskowitz::new(2.0, 9.0).unwrap();
        let sea = discretise(&pm, &Discretisation::chapter(), 3);
        let d =
            QuadraticDrag::new(&h, &DragSpec::new(0, 1.0, 78.5).without_wave_velocity()).unwrap();
        let r = dev
            .respond_with_drag(
                std::slice::from_ref(&d),
                &sea,
                &DragLinearisationOptions::default(),
            )
            .unwrap();
        assert_eq!(r.kind, LinearisationKind::Stochastic);
        let var: f64 = (0..sea.len())
            .map(|i| 0.5 * (sea.omega[i] * r.displacement[i][0].norm()).powi(2))
            .sum();
        let b = (8.0 / std::f64::consts::PI).sqrt() * d.coefficient() * var.sqrt();
        assert!((r.equivalent_damping[0] - b).abs() < 1e-8 * b);
        let plain = dev.irregular_power(&sea).unwrap();
        let none = dev
            .respond_with_drag(&[], &sea, &DragLinearisationOptions::default())
            .unwrap();
        assert!((none.power - plain.power).abs() < 1e-9 * plain.power);
        assert!(r.power < plain.power);
    }

    #[test]
    fn refusals_name_the_numbers() {
        let h = hemi();
        let dev = Device::single(&h, 2.0e5, 0.0);
        let d = QuadraticDrag::new(&h, &DragSpec::new(0, 1.0, 78.5)).unwrap();
        let sea = WaveComponents::regular(1.0, 0.8, 0.0);
        let opts = DragLinearisationOptions {
            max_iterations: 2,
            ..Default::default()
        };
        let e = dev
            .respond_with_drag(&[d], &sea, &opts)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("did not converge in 2 iterations") && e.contains("tolerance 1.0e-9"),
            "{e}"
        );
        let bad = |s: DragSpec| QuadraticDrag::new(&h, &s).unwrap_err().to_string();
        assert!(bad(DragSpec::new(3, 1.0, 1.0)).contains("drag dof"));
        assert!(bad(DragSpec::new(0, -1.0, 1.0)).contains("drag_coefficient = -1"));
        assert!(bad(DragSpec::new(0, 1.0, f64::NAN)).contains("area = NaN"));
        assert!(bad(DragSpec::new(0, 1.0, 1.0).at([0.0, 0.0, 1.0])).contains("point z"));
        let mut s = DragSpec::new(0, 1.0, 1.0);
        s.lever = Some(2.0);
        assert!(bad(s).contains("lever"));
    }
}
