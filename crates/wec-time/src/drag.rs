//! Quadratic viscous drag in the time domain (MODEL.md §9, (9.1)), as a force element
//! behind the [`Pto`] trait.
//!
//! [`DragForce`] applies the terms `L F_d = −L ½ρC_dA |L ξ'_d − u_w(t)| (L ξ'_d − u_w(t))` of
//! [`wec_freq::drag::QuadraticDrag`] (one validated description shared with the
//! frequency-domain linearisation). The wave particle velocity `u_w(t)` at each term's
//! point is synthesised from **the same components as the excitation** (linear theory,
//! finite depth: [`wec_waves::kinematics`]) with the same ramp, so build it with the
//! `WaveInput` and `SimulationConfig` of the run ([`DragForce::new`]).
//!
//! Used alone as the run's PTO, the solver's PTO power is the power the drag takes from the
//! bodies; with a real PTO, combine them with [`crate::PtoSet`], which integrates each
//! member's work separately. The force is `C¹` in the velocity, so RK4 keeps its order.
//!
//! `u_w(t) = Σ_i |û_i| cos(ω_i t + ψ_i)` is summed directly over the components by
//! [`DragForce::new`] (one cosine per component and term per right-hand-side evaluation:
//! ~20× the cost of a 2-DOF run with 225 components). [`DragForce::for_run`] tabulates it
//! once on the half-step grid `t = k h/2` of the run — where RK4 evaluates it — by the
//! three-term recurrence `c_{k+1} = 2 cos(ω_i h/2) c_k − c_{k−1}` of the excitation
//! synthesis (`crate::excitation::cosine_series`, re-seeded from `cos` every 512 samples,
//! round-off ~10⁻¹²), and falls back to the direct sum off the grid (events).

use wec_freq::drag::QuadraticDrag;
use wec_hydro::Hydrodynamics;

use crate::error::TimeError;
use crate::excitation::WaveInput;
use crate::pto::Pto;

/// Per term: the wave-velocity components (ω, amplitude, phase) at its point.
#[derive(Clone, Debug, PartialEq)]
struct Kinematics {
    omega: Vec<f64>,
    amplitude: Vec<f64>,
    phase: Vec<f64>,
}

/// Quadratic drag on one or more DOFs (module docs).
#[derive(Clone, Debug, PartialEq)]
pub struct DragForce {
    n: usize,
    terms: Vec<QuadraticDrag>,
    kin: Vec<Kinematics>,
    ramp: Option<f64>,
    /// Tabulated `u_w` (without ramp) at `t = k δ`: `(δ, [term][k])`.
    table: Option<(f64, Vec<Vec<f64>>)>,
}

/// Largest table [samples over all terms] (400 MB); longer runs use the direct sum.
const MAX_TABLE: f64 = 5.0e7;

impl DragForce {
    /// Drag terms `terms` on a model of `hydro.n_dofs()` DOFs, with the wave velocity of
    /// `wave` (the run's `WaveInput`) ramped in over `ramp` [s] like the excitation (pass the
    /// run's `SimulationConfig::ramp`).
    pub fn new(
        hydro: &dyn Hydrodynamics,
        terms: &[QuadraticDrag],
        wave: &WaveInput,
        ramp: Option<f64>,
    ) -> Result<Self, TimeError> {
        wave.validate()?;
        let n = hydro.n_dofs();
        if let Some(r) = ramp {
            if !(r.is_finite() && r >= 0.0) {
                return Err(TimeError::out_of_range("ramp", r, "a finite number ≥ 0 s"));
            }
        }
        let mut kin = Vec::with_capacity(terms.len());
        for t in terms {
            if t.dof() >= n {
                return Err(TimeError::Invalid(format!(
                    "drag term on DOF {} for a model of {n} DOFs",
                    t.dof()
                )));
            }
            let mut k = Kinematics {
                omega: Vec::new(),
                amplitude: Vec::new(),
                phase: Vec::new(),
            };
            if let (Some(c), true) = (wave.components(), t.includes_wave_velocity()) {
                for i in 0..c.len() {
                    let u = t.wave_velocity_transfer(c.omega[i], c.heading)
                        * num_complex::Complex64::from_polar(c.amplitude[i], c.phase[i]);
                    if u.norm() > 0.0 {
                        k.omega.push(c.omega[i]);
                        k.amplitude.push(u.norm());
                        k.phase.push(u.arg());
                    }
                }
            }
            kin.push(k);
        }
        Ok(DragForce {
            n,
            terms: terms.to_vec(),
            kin,
            ramp,
            table: None,
        })
    }

    /// As [`DragForce::new`] for a run with `config` (its ramp), with `u_w` tabulated on the
    /// run's half-step grid up to `config.duration` (module docs; at most 5·10⁷ samples over
    /// all terms, beyond which — a run of ~10⁷ steps — it keeps the direct sum).
    pub fn for_run(
        hydro: &dyn Hydrodynamics,
        terms: &[QuadraticDrag],
        wave: &WaveInput,
        config: &crate::SimulationConfig,
    ) -> Result<Self, TimeError> {
        let mut d = Self::new(hydro, terms, wave, config.ramp)?;
        let h = crate::error::positive("dt", config.dt)?;
        let duration = crate::error::positive("duration", config.duration)?;
        let delta = 0.5 * h;
        let len_f = (duration / delta).ceil() + 3.0;
        let with_waves = d.kin.iter().filter(|k| !k.omega.is_empty()).count();
        if with_waves == 0 || len_f * with_waves as f64 > MAX_TABLE {
            // Nothing to tabulate, or a table too large for memory: the direct sum.
            return Ok(d);
        }
        let len = len_f as usize;
        let tables = d
            .kin
            .iter()
            .map(|k| {
                if k.omega.is_empty() {
                    return Vec::new();
                }
                crate::excitation::cosine_series(&k.amplitude, &k.omega, &k.phase, 0.0, delta, len)
            })
            .collect();
        d.table = Some((delta, tables));
        Ok(d)
    }

    /// The drag terms.
    pub fn terms(&self) -> &[QuadraticDrag] {
        &self.terms
    }

    /// Undisturbed wave velocity `u_w(t)` [m/s] along the direction of term `q` at its point
    /// (including the ramp).
    pub fn wave_velocity(&self, q: usize, t: f64) -> f64 {
        if let Some((delta, tab)) = &self.table {
            let u = t / delta;
            let k = u.round();
            if (u - k).abs() <= 1e-7 && k >= 0.0 && (k as usize) < tab[q].len() {
                return tab[q][k as usize] * self.ramp_factor(t);
            }
        }
        let k = &self.kin[q];
        let mut s = 0.0;
        for i in 0..k.omega.len() {
            s += k.amplitude[i] * (k.omega[i] * t + k.phase[i]).cos();
        }
        s * self.ramp_factor(t)
    }

    fn ramp_factor(&self, t: f64) -> f64 {
        match self.ramp {
            Some(tr) if t < tr => {
                if t <= 0.0 {
                    0.0
                } else {
                    0.5 * (1.0 - (std::f64::consts::PI * t / tr).cos())
                }
            }
            _ => 1.0,
        }
    }
}

impl Pto for DragForce {
    fn n_dofs(&self) -> usize {
        self.n
    }
    fn describe(&self) -> String {
        let parts: Vec<String> = self
            .terms
            .iter()
            .map(|t| {
                format!(
                    "{}: ½ρC_dA = {:.4e} kg/m, L = {} m{}",
                    t.label(),
                    t.coefficient(),
                    t.lever(),
                    if t.includes_wave_velocity() {
                        ", relative to the waves"
                    } else {
                        ""
                    }
                )
            })
            .collect();
        format!("quadratic drag ({})", parts.join("; "))
    }
    fn smooth_force(&self, t: f64, _x: &[f64], v: &[f64], _z: &[f64], force: &mut [f64]) {
        force.iter_mut().for_each(|f| *f = 0.0);
        for (q, term) in self.terms.iter().enumerate() {
            let uw = if self.kin[q].omega.is_empty() {
                0.0
            } else {
                self.wave_velocity(q, t)
            };
            force[term.dof()] += term.force(v[term.dof()], uw);
        }
    }
}
