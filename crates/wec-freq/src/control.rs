//! Pseudo-spectral optimal control with force, stroke and velocity limits (MODEL.md §12, on
//! §2, §6; issue 16), and structured (damping, PI) controllers under the same limits.
//!
//! # Formulation
//!
//! Over one repeat period `T = 2π/ω₀` of the wave every signal is a truncated Fourier series
//! on the harmonics `ω_k = k ω₀`, `k = 1 … K` (zero mean). The unknowns are the complex
//! amplitudes `U_k` (length m, one per PTO) of the forces the PTOs apply along their directions
//! `e_p` (the columns of `E`, n × m). With linear hydrodynamics (the impedance `Z₀(ω)` of the
//! [`Device`] with every PTO law removed, (3.18), (3.74)) the motion is affine in `U`:
//!
//! `X_k = Z₀(ω_k)⁻¹ (F_e,k + E U_k)`, stroke `Y_k = Eᵀ X_k = Y_oc,k + H_k U_k`,
//! `H_k = Eᵀ Z₀(ω_k)⁻¹ E`, velocity `V_k = iω_k Y_k`,
//!
//! and the mean power absorbed by the PTOs (3.29), `P̄ = −½ Σ_k Re(U_kᴴ V_k)`, is a quadratic
//! function of the real and imaginary parts of the `U_k`:
//!
//! `−P̄ = ½ Σ_k [ U_kᴴ G_k U_k + Re(U_kᴴ iω_k Y_oc,k) ]`, `G_k = ½ iω_k (H_k − H_kᴴ)` (Hermitian).
//!
//! **Convexity.** `H − Hᴴ = Eᵀ Z₀⁻¹ (Z₀ᴴ − Z₀) Z₀⁻ᴴ E = −2iω Eᵀ Z₀⁻¹ B_t Z₀⁻ᴴ E` with the
//! total damping `B_t = B(ω) + B_m (+ drive-train friction)`, so `G_k = ω_k² Eᵀ Z₀⁻¹ B_t Z₀⁻ᴴ E`
//! is positive semi-definite whenever `B_t` is: maximising mean power is a **convex** QP. For
//! one DOF `G = ω²B/|Z₀|² > 0`, and the unconstrained optimum `U = −iωY_oc/(2G)` gives
//! `P̄ = |F_e|²/(8B)` — the reactive-control result (3.34)–(3.37). Tabulated BEM damping may be
//! slightly indefinite (a mesh too coarse for the highest harmonics, irregular frequencies);
//! each `G_k` is checked: negative eigenvalues down to `−10⁻²` of the largest eigenvalue over
//! all harmonics are clipped to zero with a warning naming the frequency
//! ([`ControlProblem::warnings`]; WecOptTool likewise raises B to a minimum), larger ones are
//! an error naming the frequency.
//!
//! The limits `|u_p(t_j)| ≤ F`, `|y_p(t_j)| ≤ S`, `|ẏ_p(t_j)| ≤ V` are imposed at `N_c`
//! equally spaced collocation points `t_j = jT/N_c` (default `N_c = 4K`); each is a pair of
//! linear inequalities in the Fourier coefficients.
//!
//! **Losses** ([`DriveTrain`]): a gear (ratio `N`, rad/m), generator torque constant `k_t`
//! (N·m/A), winding resistance `R` (Ω), shaft inertia `J` (kg·m²) and viscous friction `b`
//! (N·m·s/rad). The decision variable is then the generator force `u_g = N τ_g`; inertia and
//! friction act on the stroke as the mass `N²J` and damping `N²b` (added to `Z₀`, keeping the QP
//! convex), and the electrical power is `P_e = −u_g ẏ − R (u_g / (N k_t))²`: the winding loss
//! adds `½ α Σ|U_k|²`, `α = R/(N k_t)²`, to `−P̄`. Force limits apply to `u_g`.
//!
//! # Solver
//!
//! The QP is solved by the interior-point solver of the `clarabel` crate (pure Rust, conic
//! and QP, actively maintained; see docs/dependencies.md for what else was tried). Variables are
//! scaled by the excitation force along the PTOs and each constraint row by its limit. On
//! primal infeasibility the constraint kinds are re-solved in subsets to name the smallest
//! combination that cannot be met ([`FreqError::Infeasible`]).
//!
//! **In the CLI and case files** (`wec freq --control optimal`, `[control]`, wired by
//! `wec_case::control`): `power` =
//! [`ControlSolution::power_mechanical`] (or `objective_w`), `displacement_amplitude` = the
//! largest `displacement_max`, and `control: {kind: "optimal", objective_w, iterations,
//! constraints_active: {force, stroke, velocity, power} (= `active`), force_max_n (= max of
//! `force_max`), stroke_max_m (= max of `stroke_max`)}`; the time series for `--out` from
//! [`ControlSolution::force_series`] / [`ControlSolution::displacement_series`] over
//! [`ControlSolution::period`]. A `--spectrum` sea must be discretised on multiples of its
//! Δω (e.g. `Discretisation::new(Δω, Δω, n)`), else [`ControlProblem::new`] refuses it.
//!
//! Quadratic drag on the body velocity enters through an energy-equivalent linear damper
//! iterated to a fixed point around the optimal motion ([`solve_with_drag`]).
//!
//! # Instantaneous-power limit
//!
//! `|u_g(t_j) ẏ(t_j)| ≤ P` ([`PtoLimits::max_power`]) is bilinear in the unknowns, hence not
//! convex. With the scales `F_s V_s = P` and `ũ = u/F_s`, `ṽ = ẏ/V_s`, `σ = ũ + ṽ`,
//! `δ = ũ − ṽ`, the product is a difference of convex functions, `ũṽ = σ²/4 − δ²/4`. The
//! **convex–concave procedure** (sequential convex programming) replaces the concave part by
//! its tangent at the current iterate (σ₀, δ₀):
//!
//! `ũṽ ≤ 1  ⇐  (σ/2)² ≤ 1 − δ₀²/4 + δ₀δ/2`,  `−ũṽ ≤ 1  ⇐  (δ/2)² ≤ 1 − σ₀²/4 + σ₀σ/2`,
//!
//! each a 3-dimensional second-order cone `(a + 1, 2w, a − 1)` (`w² ≤ a`). The restriction is
//! an *inner* approximation tight at the iterate, so every convex subproblem (a conic QP for
//! clarabel) contains the current iterate: each iterate meets the limit and the objective
//! never decreases, without a trust region (a linearisation of the product itself would need
//! one and would accept infeasible steps). The feasible start is the best of five boxes
//! `|u_g| ≤ √(P r)`, `|ẏ| ≤ √(P/r)` (linear limits, inside the power limit), r = 10^{−2…2}
//! times the force/velocity ratio of the optimum without the power limit. Iterations stop when
//! the objective gains less than [`CCP_TOLERANCE`] of itself ([`CCP_MAX_ITERATIONS`], else
//! [`FreqError::NotConverged`]); with [`ControlOptions::refine`] the fine-grid points where
//! `|u_g ẏ|` exceeds P are added and the iteration continues. The result is a local optimum of
//! the non-convex problem; [`ControlSolution::convex_iterations`] counts the subproblems. When
//! the optimum of the other limits already meets the power limit it is returned as it is.
//!
//! # Data band
//!
//! Tabulated hydrodynamic data cover `[ω_lo, ω_hi]`. The basis holds the harmonics
//! `k_first ≤ k ≤ K` inside it, `k_first = ⌈ω_lo/ω₀⌉`: the repeat period of an irregular
//! sea (2π/Δω, minutes) puts its lowest harmonics below any BEM run. They carry no wave
//! component, so their unconstrained optimum is zero force and leaving them out is exact
//! without limits; with limits it restricts the control to the data band (a lower bound on
//! the optimum over all harmonics, stated in a warning). Wave components outside the band
//! are left out with their share of the sea's energy `Σa²` stated; above
//! [`MAX_ENERGY_OUTSIDE_DATA`] (1 %) it is an error naming the share and the data range.
//! No extrapolation of A, B or F_e outside the data is made.
//!
//! Not modelled here: a mean (zero-frequency) force or offset, drag on the relative wave
//! velocity and other non-linear terms.

// Dense small-matrix loops read best with explicit indices.
#![allow(clippy::needless_range_loop)]

use std::time::Instant;

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettingsBuilder, DefaultSolver, IPSolver, NonnegativeConeT, SecondOrderConeT,
    SolverStatus, SupportedConeT,
};
use nalgebra::{DMatrix, DVector};
use num_complex::Complex64;
use wec_waves::components::WaveComponents;

use crate::{out_of_range, Device, FreqError};

/// Limits on every PTO, enforced at the collocation points (`None`: unlimited).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct PtoLimits {
    /// Largest |PTO force| [N or N·m].
    pub max_force: Option<f64>,
    /// Largest |stroke| `|eᵀξ|` [m or rad].
    pub max_stroke: Option<f64>,
    /// Largest |stroke velocity| [m/s or rad/s].
    pub max_velocity: Option<f64>,
    /// Largest |instantaneous PTO power| `|u_g(t) ẏ(t)|` \[W\] (generator force times stroke
    /// velocity, either sign: a rating limits the power flowing both ways). Bilinear and
    /// non-convex: solved by sequential convex programming (module docs).
    pub max_power: Option<f64>,
}

impl PtoLimits {
    /// Each given limit finite and > 0 (errors name the field: `max_force`, `max_stroke`,
    /// `max_velocity`, `max_power`).
    pub fn validate(&self) -> Result<(), FreqError> {
        for (name, v) in [
            ("max_force", self.max_force),
            ("max_stroke", self.max_stroke),
            ("max_velocity", self.max_velocity),
            ("max_power", self.max_power),
        ] {
            if let Some(v) = v {
                if !(v.is_finite() && v > 0.0) {
                    return Err(out_of_range(name, v, "a finite number > 0"));
                }
            }
        }
        Ok(())
    }
}

/// Drive train and generator of every PTO (see the module docs).
#[derive(Clone, Debug, PartialEq)]
pub struct DriveTrain {
    /// Gear ratio N: shaft speed per stroke velocity [rad/m] (> 0).
    pub gear_ratio: f64,
    /// Generator torque constant k_t [N·m/A] (> 0).
    pub torque_constant: f64,
    /// Winding resistance R \[Ω\] (≥ 0).
    pub winding_resistance: f64,
    /// Shaft inertia J [kg·m²] (≥ 0).
    pub inertia: f64,
    /// Shaft viscous friction b [N·m·s/rad] (≥ 0).
    pub friction: f64,
}

impl DriveTrain {
    /// A lossless, massless drive train (N = k_t = 1, R = J = b = 0).
    pub fn ideal() -> Self {
        DriveTrain {
            gear_ratio: 1.0,
            torque_constant: 1.0,
            winding_resistance: 0.0,
            inertia: 0.0,
            friction: 0.0,
        }
    }

    /// Winding-loss coefficient `α = R/(N k_t)²` [W/N²]: mean loss `α ⟨u_g²⟩`.
    pub fn loss_coefficient(&self) -> f64 {
        self.winding_resistance / (self.gear_ratio * self.torque_constant).powi(2)
    }

    /// `gear_ratio`, `torque_constant` finite and > 0; `winding_resistance`, `inertia`,
    /// `friction` finite and ≥ 0 (errors name the field).
    pub fn validate(&self) -> Result<(), FreqError> {
        let pos = |n: &str, v: f64| {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(out_of_range(n, v, "a finite number > 0"))
            }
        };
        let nonneg = |n: &str, v: f64| {
            if v.is_finite() && v >= 0.0 {
                Ok(())
            } else {
                Err(out_of_range(n, v, "a finite number >= 0"))
            }
        };
        pos("gear_ratio", self.gear_ratio)?;
        pos("torque_constant", self.torque_constant)?;
        nonneg("winding_resistance", self.winding_resistance)?;
        nonneg("inertia", self.inertia)?;
        nonneg("friction", self.friction)
    }
}

/// What is maximised.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Objective {
    /// Mean mechanical power into the generators, `−⟨u_g ẏ⟩` (3.29) \[W\].
    #[default]
    Mechanical,
    /// Mean electrical power, mechanical minus winding loss \[W\].
    Electrical,
}

/// Settings of an optimal-control problem.
#[derive(Clone, Debug, PartialEq)]
pub struct ControlOptions {
    /// Fundamental ω₀ [rad/s]; `None`: the regular wave's frequency, or for several
    /// components their common spacing (every component must be a multiple of ω₀).
    pub fundamental: Option<f64>,
    /// Number of harmonics K; `None`: 10 for a regular wave (odd harmonics carry the clipped
    /// shapes), else the highest component's index; capped by the hydrodynamic data range.
    pub harmonics: Option<usize>,
    /// Number of collocation points per period; `None`: 4K (at least 16).
    pub collocation: Option<usize>,
    /// Limits applied to every PTO.
    pub limits: PtoLimits,
    /// Drive train of every PTO; `None`: ideal.
    pub drive_train: Option<DriveTrain>,
    /// Objective.
    pub objective: Objective,
    /// Where the force limit applies when there is a drive train: `false` (default) on the
    /// generator force `u_g`, `true` on the force on the body `u_g − N²J ÿ − N²b ẏ` (as
    /// WecOptTool's `force_on_wec`). The same without a drive train.
    pub force_limit_on_body: bool,
    /// Refine the collocation: after each solve, add the points of a 16 N_c grid where a
    /// limit is exceeded by more than 10⁻⁶ of it and solve again (at most 20 rounds), so the
    /// limits hold between the collocation points too. `false`: limits at the N_c points only
    /// (as WecOptTool does).
    pub refine: bool,
}

impl Default for ControlOptions {
    fn default() -> Self {
        ControlOptions {
            fundamental: None,
            harmonics: None,
            collocation: None,
            limits: PtoLimits::default(),
            drive_train: None,
            objective: Objective::Mechanical,
            force_limit_on_body: false,
            refine: true,
        }
    }
}

impl ControlOptions {
    /// The settings on their own: the limits and drive train ([`PtoLimits::validate`],
    /// [`DriveTrain::validate`]), `harmonics` 1 to [`MAX_HARMONICS`], `collocation` 3 to
    /// [`MAX_COLLOCATION`], a given `fundamental` finite and > 0. What depends on the sea and
    /// the data (harmonics inside the data, collocation > 2K, memory) is checked by
    /// [`ControlProblem::new`].
    pub fn validate(&self) -> Result<(), FreqError> {
        self.limits.validate()?;
        if let Some(d) = &self.drive_train {
            d.validate()?;
        }
        if let Some(w) = self.fundamental {
            crate::require_positive("fundamental", w)?;
        }
        if let Some(k) = self.harmonics {
            if k == 0 || k > MAX_HARMONICS {
                return Err(out_of_range(
                    "harmonics",
                    k as f64,
                    &format!("1 to {MAX_HARMONICS}"),
                ));
            }
        }
        if let Some(c) = self.collocation {
            if !(3..=MAX_COLLOCATION).contains(&c) {
                return Err(out_of_range(
                    "collocation",
                    c as f64,
                    &format!("3 to {MAX_COLLOCATION} (more than 2 per harmonic)"),
                ));
            }
        }
        Ok(())
    }
}

/// Largest share of a sea's energy `Σ a²` that may lie outside the hydrodynamic data: those
/// components are left out with a warning; more is an error (module docs, "Data band").
pub const MAX_ENERGY_OUTSIDE_DATA: f64 = 0.01;

/// Largest number of harmonics K of a control problem.
pub const MAX_HARMONICS: usize = 2000;
/// Largest number of collocation points per period.
pub const MAX_COLLOCATION: usize = 100_000;

/// Relative excess of `|u_g ẏ|` over the power limit tolerated before the limit counts as
/// violated (fine grid; also the test of whether the power limit binds at all).
pub const POWER_TOL: f64 = 1e-6;
/// Relative objective gain below which the sequential convex iterations of a power limit
/// stop.
pub const CCP_TOLERANCE: f64 = 1e-7;
/// Most sequential convex iterations of a power-limited problem.
pub const CCP_MAX_ITERATIONS: u32 = 300;

/// A signal of every PTO that a limit applies to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Signal {
    /// The force the force limit applies to (generator, or on the body).
    LimitedForce,
    /// The generator force u_g.
    GeneratorForce,
    /// The stroke y.
    Stroke,
    /// The stroke velocity ẏ.
    Velocity,
}

/// The linearisation point of the power cuts: generator force and stroke velocity per PTO at
/// the cut times, and the scales `F_s V_s = P` of the normalised bilinear limit.
struct PowerCuts {
    times: Vec<f64>,
    u0: Vec<Vec<f64>>,
    v0: Vec<Vec<f64>>,
    fs: f64,
    vs: f64,
}

impl PowerCuts {
    fn around(pr: &ControlProblem, x: &ControlSolution, times: &[f64], fs: f64, vs: f64) -> Self {
        let vel = pr.signal_amplitudes(Signal::Velocity, &x.force);
        PowerCuts {
            times: times.to_vec(),
            u0: series(&pr.omega, &x.force, times),
            v0: series(&pr.omega, &vel, times),
            fs,
            vs,
        }
    }
}

/// Push the times of the local peaks of `|sig|` above `l (1 + 10⁻⁶)` (periodic signal).
fn peaks_above(sig: &[f64], l: f64, t: &[f64], out: &mut Vec<f64>) {
    let n = sig.len();
    for j in 0..n {
        let a = sig[j].abs();
        if a > l * (1.0 + POWER_TOL)
            && a >= sig[(j + n - 1) % n].abs()
            && a >= sig[(j + 1) % n].abs()
        {
            out.push(t[j]);
        }
    }
}

/// Which limits hold with equality somewhere over the period (to 10⁻⁵ relative).
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct ActiveConstraints {
    /// The force limit.
    pub force: bool,
    /// The stroke limit.
    pub stroke: bool,
    /// The velocity limit.
    pub velocity: bool,
    /// The instantaneous-power limit.
    pub power: bool,
}

/// A periodic control and the motion it produces (optimal or structured).
#[derive(Clone, Debug, PartialEq)]
pub struct ControlSolution {
    /// Fundamental ω₀ [rad/s]; period `2π/ω₀`.
    pub fundamental: f64,
    /// Harmonic frequencies `ω_k = kω₀` [rad/s].
    pub omega: Vec<f64>,
    /// PTO (generator) force amplitudes `U_k` \[N\], per harmonic, length m.
    pub force: Vec<DVector<Complex64>>,
    /// Stroke amplitudes `Y_k = EᵀX_k` \[m\], per harmonic.
    pub stroke: Vec<DVector<Complex64>>,
    /// DOF displacement amplitudes `X_k` [m, rad], per harmonic.
    pub displacement: Vec<DVector<Complex64>>,
    /// Mean mechanical power into the generators `−⟨u_g·ẏ⟩` \[W\].
    pub power_mechanical: f64,
    /// Mean power absorbed from the waves at the bodies (adds drive-train friction) \[W\].
    pub power_absorbed: f64,
    /// Mean electrical power (mechanical minus winding loss) \[W\].
    pub power_electrical: f64,
    /// The objective's value \[W\].
    pub objective_w: f64,
    /// Largest |force| per PTO over the period (fine grid of 16 N_c points) \[N\].
    pub force_max: Vec<f64>,
    /// Largest |force| per PTO where the force limit applies (the generator force, or the
    /// force on the body with [`ControlOptions::force_limit_on_body`]) \[N\].
    pub force_limited_max: Vec<f64>,
    /// Largest |stroke| per PTO \[m\].
    pub stroke_max: Vec<f64>,
    /// Largest |stroke velocity| per PTO [m/s].
    pub velocity_max: Vec<f64>,
    /// Largest |displacement| per DOF [m, rad].
    pub displacement_max: Vec<f64>,
    /// Largest |instantaneous power| `|u_g ẏ|` per PTO over the period (fine grid) \[W\].
    pub power_peak: Vec<f64>,
    /// Active limits (judged on the fine grid).
    pub active: ActiveConstraints,
    /// Interior-point iterations, summed over every QP/SOCP solved (0 for a structured
    /// controller).
    pub iterations: u32,
    /// Sequential convex iterations of a power-limited problem (module docs): convex
    /// subproblems solved after the feasible start; 0 without a power limit or when the
    /// power limit is not active at the optimum of the other limits.
    pub convex_iterations: u32,
    /// Wall time of the QP solve \[s\] (set-up excluded).
    pub solve_time_s: f64,
}

impl ControlSolution {
    /// Period `2π/ω₀` \[s\].
    pub fn period(&self) -> f64 {
        std::f64::consts::TAU / self.fundamental
    }

    /// PTO forces at times `t` \[s\]: `u_p(t) = Σ_k Re(U_{p,k} e^{iω_k t})`; `[pto][time]`.
    pub fn force_series(&self, t: &[f64]) -> Vec<Vec<f64>> {
        series(&self.omega, &self.force, t)
    }

    /// Strokes at times `t` \[s\]; `[pto][time]`.
    pub fn stroke_series(&self, t: &[f64]) -> Vec<Vec<f64>> {
        series(&self.omega, &self.stroke, t)
    }

    /// DOF displacements at times `t` \[s\]; `[dof][time]`.
    pub fn displacement_series(&self, t: &[f64]) -> Vec<Vec<f64>> {
        series(&self.omega, &self.displacement, t)
    }
}

fn series(omega: &[f64], amp: &[DVector<Complex64>], t: &[f64]) -> Vec<Vec<f64>> {
    let m = amp.first().map_or(0, |a| a.len());
    (0..m)
        .map(|p| {
            t.iter()
                .map(|&t| {
                    omega
                        .iter()
                        .zip(amp)
                        .map(|(&w, a)| (a[p] * Complex64::from_polar(1.0, w * t)).re)
                        .sum()
                })
                .collect()
        })
        .collect()
}

/// A closed-loop linear controller `u = −C ẏ − K y` on every PTO (the same C, K on each).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LinearLaw {
    /// Damping C [N·s/m].
    pub damping: f64,
    /// Stiffness K [N/m] (negative: reactive).
    pub stiffness: f64,
}

/// Result of a structured-controller search.
#[derive(Clone, Debug, PartialEq)]
pub struct StructuredResult {
    /// The best law found.
    pub law: LinearLaw,
    /// Its periodic response.
    pub solution: ControlSolution,
    /// Number of laws evaluated.
    pub evaluations: usize,
}

/// A pseudo-spectral optimal-control problem: a device in a periodic sea (module docs).
pub struct ControlProblem {
    omega: Vec<f64>,
    /// n × n LU-solvable impedances Z₀(ω_k), with drive train.
    z0: Vec<DMatrix<Complex64>>,
    e: DMatrix<f64>,
    fe: Vec<DVector<Complex64>>,
    h: Vec<DMatrix<Complex64>>,
    y_oc: Vec<DVector<Complex64>>,
    collocation: usize,
    limits: PtoLimits,
    alpha: f64,
    friction: f64,
    inertia: f64,
    force_on_body: bool,
    objective: Objective,
    fundamental: f64,
    /// Per-harmonic Hermitian G_k (clipped).
    g: Vec<DMatrix<Complex64>>,
    /// Phase table on the fine grid of 16 N_c points per period.
    fine_phase: Vec<Complex64>,
    fine_t: Vec<f64>,
    refine: bool,
    warnings: Vec<String>,
    /// Scale of the unknowns: the excitation force along the PTOs (1 N in calm water) \[N\].
    fscale: f64,
    /// The wave components inside the data band (the sea of the problem).
    sea: WaveComponents,
    /// Share of the sea's energy Σa² outside the data band (left out).
    energy_outside: f64,
}

impl ControlProblem {
    /// Set up the problem for `device` (its PTO directions; their C and K are replaced by the
    /// control) in the periodic sea `sea` (its heading overrides the device's).
    pub fn new(
        device: &Device,
        sea: &WaveComponents,
        options: &ControlOptions,
    ) -> Result<Self, FreqError> {
        device.validate()?;
        options.validate()?;
        let dt = options
            .drive_train
            .clone()
            .unwrap_or_else(DriveTrain::ideal);
        dt.validate()?;
        sea.validate()
            .map_err(|e| FreqError::Invalid(format!("sea state: {e}")))?;
        let m = device.ptos.len();
        if m == 0 {
            return Err(FreqError::Invalid(
                "optimal control needs at least one PTO".into(),
            ));
        }
        if sea.is_empty() {
            return Err(FreqError::Invalid("the sea state has no components".into()));
        }
        let n = device.n();
        // The fundamental.
        let w0 = match options.fundamental {
            Some(w) => crate::require_positive("fundamental", w)?,
            None if sea.len() == 1 => sea.omega[0],
            None => {
                let d = sea.delta_omega[0];
                if d.is_nan() || d <= 0.0 {
                    return Err(FreqError::Invalid(
                        "give the fundamental: the components have no spacing".into(),
                    ));
                }
                d
            }
        };
        // Component → harmonic index.
        let mut idx = Vec::with_capacity(sea.len());
        for &w in &sea.omega {
            let r = w / w0;
            let k = r.round();
            if k < 1.0 || (r - k).abs() > 1e-6 * r.max(1.0) {
                return Err(FreqError::Invalid(format!(
                    "wave component omega = {w} rad/s is not a multiple of the fundamental \
                     {w0} rad/s: optimal control needs a periodic sea (components at k·ω₀)"
                )));
            }
            idx.push(k as usize);
        }
        // The harmonics inside the hydrodynamic data, k_first..=k_data (module docs, "Data
        // band"): wave components outside them are dropped with their share of the sea's
        // energy stated, refused above MAX_ENERGY_OUTSIDE_DATA.
        let (lo, hi) = device.hydro.omega_range();
        let k_data = ((hi * (1.0 + 1e-9)) / w0).floor().min(1e6) as usize;
        let k_first = ((lo * (1.0 - 1e-9)) / w0).ceil().clamp(1.0, 1e6) as usize;
        let energy: f64 = sea.amplitude.iter().map(|a| a * a).sum();
        let inside = |k: usize| k >= k_first && k <= k_data;
        let outside: f64 = idx
            .iter()
            .zip(&sea.amplitude)
            .filter(|(&k, _)| !inside(k))
            .map(|(_, a)| a * a)
            .sum();
        let energy_outside = if energy > 0.0 { outside / energy } else { 0.0 };
        let mut warnings = Vec::new();
        if idx.iter().any(|&k| !inside(k)) {
            let (wlo, whi) = (sea.omega[0], sea.omega[sea.len() - 1]);
            let (wlo, whi) = (wlo.min(whi), wlo.max(whi));
            if energy_outside > MAX_ENERGY_OUTSIDE_DATA || idx.iter().all(|&k| !inside(k)) {
                return Err(FreqError::Invalid(format!(
                    "{:.3} % of the sea's energy (components {wlo:.4} to {whi:.4} rad/s) lies outside the hydrodynamic data ({lo} to {hi} rad/s); at most {} % is dropped: give data covering the sea, or a sea within the data",
                    100.0 * energy_outside,
                    100.0 * MAX_ENERGY_OUTSIDE_DATA
                )));
            }
            warnings.push(format!(
                "optimal control: {:.4} % of the sea's energy lies outside the hydrodynamic data ({lo} to {hi} rad/s): those components are left out",
                100.0 * energy_outside
            ));
        }
        let kept: Vec<usize> = (0..sea.len()).filter(|&c| inside(idx[c])).collect();
        let sea = WaveComponents {
            omega: kept.iter().map(|&c| sea.omega[c]).collect(),
            amplitude: kept.iter().map(|&c| sea.amplitude[c]).collect(),
            phase: kept.iter().map(|&c| sea.phase[c]).collect(),
            delta_omega: kept.iter().map(|&c| sea.delta_omega[c]).collect(),
            heading: sea.heading,
        };
        let idx: Vec<usize> = kept.iter().map(|&c| idx[c]).collect();
        let kmax_wave = *idx.iter().max().unwrap();
        if k_first > 1 {
            warnings.push(format!(
                "optimal control: harmonics 1 to {} of omega_0 = {w0:.6} rad/s lie below the hydrodynamic data ({lo} rad/s) and carry no wave: the control uses harmonics {k_first} to K only",
                k_first - 1
            ));
        }
        let nh = match options.harmonics {
            Some(k) => {
                if k < kmax_wave {
                    return Err(out_of_range(
                        "harmonics",
                        k as f64,
                        &format!(">= {kmax_wave} (the highest wave component's harmonic)"),
                    ));
                }
                k
            }
            None if sea.len() == 1 => 10.max(kmax_wave).min(k_data.max(kmax_wave)),
            None => kmax_wave,
        };
        if nh == 0 || nh > MAX_HARMONICS {
            return Err(out_of_range(
                "harmonics",
                nh as f64,
                &format!("1 to {MAX_HARMONICS}"),
            ));
        }
        if nh as f64 * w0 > hi * (1.0 + 1e-9) {
            return Err(FreqError::Invalid(format!(
                "harmonics {} to {} rad/s are outside the hydrodynamic data ({lo} to {hi} rad/s)",
                k_first as f64 * w0,
                nh as f64 * w0
            )));
        }
        let nc = options.collocation.unwrap_or((4 * nh).max(16));
        if nc < 2 * nh + 1 || nc > MAX_COLLOCATION {
            return Err(out_of_range(
                "collocation",
                nc as f64,
                &format!(
                    "{} to {MAX_COLLOCATION} (more than 2 per harmonic)",
                    2 * nh + 1
                ),
            ));
        }
        // The dense constraint rows (two per limit kind, PTO and collocation point, 2mK
        // numbers each) and the fine grid's phase table (16 N_c × K complex numbers).
        // (A power limit: two 3-row cones per PTO and point, counted as three kinds.)
        let kinds = [
            options.limits.max_force,
            options.limits.max_stroke,
            options.limits.max_velocity,
        ]
        .iter()
        .filter(|l| l.is_some())
        .count() as u64
            + 3 * options.limits.max_power.is_some() as u64;
        let (nh64, nc64, m64) = (nh as u64, nc as u64, m as u64);
        let bytes = (2 * kinds * m64 * nc64)
            .saturating_mul(2 * m64 * nh64)
            .saturating_mul(8 * 2)
            .saturating_add((16 * nc64).saturating_mul(nh64).saturating_mul(16));
        wec_waves::limits::check_memory(
            "the optimal-control problem",
            bytes,
            &format!("{nh} harmonics, {nc} collocation points, {m} PTOs"),
        )
        .map_err(|e| FreqError::Invalid(e.to_string()))?;
        let fine_t = fine_times(w0, 16 * nc);
        // The device without PTO laws, plus the drive train.
        let mut dev = device.clone();
        let n2 = dt.gear_ratio * dt.gear_ratio;
        for p in dev.ptos.iter_mut() {
            p.damping = n2 * dt.friction;
            p.stiffness = 0.0;
            let eet = &p.direction * p.direction.transpose();
            dev.extra_mass += eet * (n2 * dt.inertia);
        }
        dev.heading = sea.heading;
        let e = DMatrix::from_fn(n, m, |i, j| device.ptos[j].direction[i]);
        let ec = e.map(Complex64::from);
        let nk = nh + 1 - k_first;
        let mut fe = vec![DVector::<Complex64>::zeros(n); nk];
        for (c, &k) in idx.iter().enumerate() {
            let g = dev.excitation(sea.omega[c]);
            let a = Complex64::from_polar(sea.amplitude[c], sea.phase[c]);
            fe[k - k_first] += g * a;
        }
        let mut omega = Vec::with_capacity(nh);
        let mut z0 = Vec::with_capacity(nh);
        let mut h = Vec::with_capacity(nh);
        let mut y_oc = Vec::with_capacity(nh);
        let mut g = Vec::with_capacity(nh);
        for k in k_first..=nh {
            let w = k as f64 * w0;
            let z = dev.impedance(w);
            let lu = z.clone().lu();
            let ze = lu.solve(&ec).ok_or(FreqError::Singular(w))?;
            let zf = lu.solve(&fe[k - k_first]).ok_or(FreqError::Singular(w))?;
            let hk = ec.transpose() * ze;
            let yk = ec.transpose() * zf;
            if hk.iter().chain(yk.iter()).any(|v| !v.is_finite()) {
                return Err(FreqError::Singular(w));
            }
            let gk = (&hk - hk.adjoint()) * Complex64::new(0.0, 0.5 * w);
            omega.push(w);
            z0.push(z);
            h.push(hk);
            y_oc.push(yk);
            g.push(gk);
        }
        let (g, clip_warnings) = clip_psd_all(g, &omega)?;
        warnings.extend(clip_warnings);
        // Scale of the forces: the excitation along the PTOs (or 1 N in calm water).
        let fscale = {
            let s: f64 = h
                .iter()
                .zip(&y_oc)
                .map(|(h, y): (&DMatrix<Complex64>, &DVector<Complex64>)| {
                    let f = h.clone().lu().solve(y).unwrap_or_else(|| y.clone());
                    f.norm_squared()
                })
                .sum::<f64>()
                .sqrt();
            if s.is_finite() && s > 0.0 {
                s
            } else {
                1.0
            }
        };
        let fine_phase = phase_table(&fine_t, &omega);
        Ok(ControlProblem {
            fscale,
            warnings,
            omega,
            z0,
            e,
            fe,
            h,
            y_oc,
            collocation: nc,
            limits: options.limits.clone(),
            alpha: match options.objective {
                Objective::Electrical => dt.loss_coefficient(),
                Objective::Mechanical => 0.0,
            },
            friction: n2 * dt.friction,
            inertia: n2 * dt.inertia,
            force_on_body: options.force_limit_on_body,
            objective: options.objective,
            fundamental: w0,
            g,
            fine_phase,
            sea,
            energy_outside,
            fine_t,
            refine: options.refine,
        })
    }

    /// Signals at the times of a phase table (`table[j·K + k] = e^{iω_k t_j}`); `[row][time]`.
    fn table_series(&self, amp: &[DVector<Complex64>], table: &[Complex64]) -> Vec<Vec<f64>> {
        let nh = self.harmonics();
        let m = amp.first().map_or(0, |a| a.len());
        let nt = table.len() / nh.max(1);
        (0..m)
            .map(|p| {
                // Only the harmonics present (a linear law in a regular wave has one): the
                // same sums in the same order, exact zeros left out.
                let nz: Vec<usize> = (0..nh)
                    .filter(|&k| amp[k][p] != Complex64::new(0.0, 0.0))
                    .collect();
                (0..nt)
                    .map(|j| {
                        let row = &table[j * nh..(j + 1) * nh];
                        nz.iter().map(|&k| (amp[k][p] * row[k]).re).sum()
                    })
                    .collect()
            })
            .collect()
    }

    /// The limited force at harmonic k as an affine map of the generator force:
    /// `U_lim = D_k U_g + c_k`; on the body `D_k = I + z_k H_k`, `c_k = z_k Y_oc,k` with
    /// `z_k = ω_k² N²J − iω_k N²b`; on the generator `D = I`, `c = 0`.
    fn limited_force_map(&self, k: usize) -> (DMatrix<Complex64>, DVector<Complex64>) {
        let m = self.n_ptos();
        let eye = DMatrix::<Complex64>::identity(m, m);
        if !self.force_on_body {
            return (eye, DVector::zeros(m));
        }
        let w = self.omega[k];
        let z = Complex64::new(w * w * self.inertia, -w * self.friction);
        (eye + &self.h[k] * z, &self.y_oc[k] * z)
    }

    fn limited_force(&self, force: &[DVector<Complex64>]) -> Vec<DVector<Complex64>> {
        force
            .iter()
            .enumerate()
            .map(|(k, u)| {
                let (d, c) = self.limited_force_map(k);
                d * u + c
            })
            .collect()
    }

    /// Warnings of the set-up (e.g. negative BEM damping clipped at a harmonic).
    pub fn warnings(&self) -> &[String] {
        &self.warnings
    }

    /// The limits of the problem.
    pub fn limits(&self) -> &PtoLimits {
        &self.limits
    }

    /// Number of harmonics in the basis (`K − k_first + 1`, [`Self::harmonic_range`]).
    pub fn harmonics(&self) -> usize {
        self.omega.len()
    }

    /// The lowest and highest harmonic indices `(k_first, K)` of the basis: `ω_k = kω₀` for
    /// `k_first ≤ k ≤ K` (module docs, "Data band"; `k_first = 1` unless ω₀ lies below the
    /// hydrodynamic data).
    pub fn harmonic_range(&self) -> (usize, usize) {
        let k = |w: f64| (w / self.fundamental).round() as usize;
        (
            self.omega.first().map_or(1, |&w| k(w)),
            self.omega.last().map_or(0, |&w| k(w)),
        )
    }

    /// The wave components the problem uses: the sea's, less those outside the hydrodynamic
    /// data (module docs, "Data band").
    pub fn sea(&self) -> &WaveComponents {
        &self.sea
    }

    /// Share of the sea's energy `Σ a²` outside the hydrodynamic data, left out (0 to
    /// [`MAX_ENERGY_OUTSIDE_DATA`]).
    pub fn energy_outside_data(&self) -> f64 {
        self.energy_outside
    }

    /// Number of collocation points per period.
    pub fn collocation(&self) -> usize {
        self.collocation
    }

    /// Number of PTOs m.
    pub fn n_ptos(&self) -> usize {
        self.e.ncols()
    }

    /// The PTO directions `e_p` (columns of E), each of length n.
    pub fn pto_directions(&self) -> Vec<Vec<f64>> {
        (0..self.e.ncols())
            .map(|j| self.e.column(j).iter().copied().collect())
            .collect()
    }

    /// The unconstrained optimum of the objective in closed form, harmonic by harmonic:
    /// `Σ_k ⅛ c_kᴴ (G_k + αI)⁻¹ c_k`, `c_k = iω_k Y_oc,k`; for one DOF without losses
    /// `Σ_k |F_e,k|²/(8B)` (3.37) \[W\].
    pub fn unconstrained_power(&self) -> f64 {
        let m = self.n_ptos();
        let mut p = 0.0;
        for k in 0..self.harmonics() {
            let c = self.y_oc[k].map(|y| y * Complex64::new(0.0, self.omega[k]));
            let gk =
                &self.g[k] + DMatrix::<Complex64>::identity(m, m) * Complex64::from(self.alpha);
            // min ½(Uᴴ G U + Re(Uᴴ c)) → G U = −c/2, value −⅛ cᴴ G⁻¹ c.
            if let Some(u) = gk.lu().solve(&c) {
                let s: Complex64 = c.iter().zip(u.iter()).map(|(a, b)| a.conj() * b).sum();
                if s.re.is_finite() {
                    p += 0.125 * s.re;
                }
            }
        }
        p
    }

    /// Evaluate a given periodic PTO force (amplitudes `U_k`, per harmonic, length m).
    pub fn evaluate(&self, force: &[DVector<Complex64>]) -> ControlSolution {
        let m = self.n_ptos();
        let nh = self.harmonics();
        let mut stroke = Vec::with_capacity(nh);
        let mut disp = Vec::with_capacity(nh);
        let ec = self.e.map(Complex64::from);
        let mut p_mech = 0.0;
        let mut loss = 0.0;
        let mut fric = 0.0;
        for k in 0..nh {
            let u = &force[k];
            let y = &self.y_oc[k] + &self.h[k] * u;
            let rhs = &self.fe[k] + &ec * u;
            let x = self.z0[k]
                .clone()
                .lu()
                .solve(&rhs)
                .unwrap_or_else(|| DVector::zeros(rhs.len()));
            let w = self.omega[k];
            let iw = Complex64::new(0.0, w);
            for p in 0..m {
                p_mech -= 0.5 * (u[p].conj() * iw * y[p]).re;
                loss += 0.5 * u[p].norm_sqr();
                fric += 0.5 * w * w * y[p].norm_sqr();
            }
            stroke.push(y);
            disp.push(x);
        }
        let dt_loss = match self.objective {
            Objective::Electrical => self.alpha * loss,
            Objective::Mechanical => 0.0,
        };
        let p_elec = p_mech - dt_loss;
        let objective_w = match self.objective {
            Objective::Mechanical => p_mech,
            Objective::Electrical => p_elec,
        };
        let mut sol = ControlSolution {
            fundamental: self.fundamental,
            omega: self.omega.clone(),
            force: force.to_vec(),
            stroke,
            displacement: disp,
            power_mechanical: p_mech,
            power_absorbed: p_mech + self.friction * fric,
            power_electrical: p_elec,
            objective_w,
            force_max: vec![],
            force_limited_max: vec![],
            stroke_max: vec![],
            velocity_max: vec![],
            displacement_max: vec![],
            power_peak: vec![],
            active: ActiveConstraints::default(),
            iterations: 0,
            convex_iterations: 0,
            solve_time_s: 0.0,
        };
        let vel: Vec<DVector<Complex64>> = sol
            .stroke
            .iter()
            .zip(&sol.omega)
            .map(|(y, &w)| y * Complex64::new(0.0, w))
            .collect();
        let fine = &self.fine_phase;
        sol.force_max = abs_max(&self.table_series(&sol.force, fine));
        let lim_force = self.limited_force(&sol.force);
        sol.force_limited_max = abs_max(&self.table_series(&lim_force, fine));
        sol.stroke_max = abs_max(&self.table_series(&sol.stroke, fine));
        sol.velocity_max = abs_max(&self.table_series(&vel, fine));
        sol.displacement_max = abs_max(&self.table_series(&sol.displacement, fine));
        let fs = self.table_series(&sol.force, fine);
        let vs = self.table_series(&vel, fine);
        sol.power_peak = fs
            .iter()
            .zip(&vs)
            .map(|(f, v)| {
                f.iter()
                    .zip(v)
                    .fold(0.0f64, |a, (f, v)| a.max((f * v).abs()))
            })
            .collect();
        // Active limits, judged on the fine grid (the constraints hold there after refinement).
        let hit = |lim: Option<f64>, v: &[f64]| {
            lim.is_some_and(|l| v.iter().any(|&x| x >= l * (1.0 - 1e-5)))
        };
        sol.active = ActiveConstraints {
            force: hit(self.limits.max_force, &sol.force_limited_max),
            stroke: hit(self.limits.max_stroke, &sol.stroke_max),
            velocity: hit(self.limits.max_velocity, &sol.velocity_max),
            power: hit(self.limits.max_power, &sol.power_peak),
        };
        sol
    }

    /// Solve the constrained optimum (module docs). Errors: [`FreqError::Infeasible`] naming
    /// the limits that cannot be met together; [`FreqError::Invalid`] if the solver fails;
    /// [`FreqError::NotConverged`] if the sequential convex iterations of a power limit do not
    /// settle.
    pub fn solve(&self) -> Result<ControlSolution, FreqError> {
        let kinds = [
            self.limits.max_force.is_some(),
            self.limits.max_stroke.is_some(),
            self.limits.max_velocity.is_some(),
        ];
        let lin = self.linear_limits(&self.limits, kinds);
        let mut extra = Vec::new();
        let mut s = match self.solve_refined(&lin, None, &mut extra)? {
            Ok(s) => s,
            Err(()) => return Err(self.explain_infeasible(kinds)),
        };
        if let Some(pmax) = self.limits.max_power {
            if s.power_peak.iter().any(|&p| p > pmax * (1.0 + POWER_TOL)) {
                s = self.solve_power_limited(pmax, &lin, s, kinds)?;
            }
        }
        Ok(s)
    }

    /// The limits of `limits` selected by `kinds` (force, stroke, velocity) as signal limits.
    fn linear_limits(&self, limits: &PtoLimits, kinds: [bool; 3]) -> Vec<(Signal, f64)> {
        let mut v = Vec::new();
        for (on, sig, lim) in [
            (kinds[0], Signal::LimitedForce, limits.max_force),
            (kinds[1], Signal::Stroke, limits.max_stroke),
            (kinds[2], Signal::Velocity, limits.max_velocity),
        ] {
            if let (true, Some(l)) = (on, lim) {
                v.push((sig, l));
            }
        }
        v
    }

    /// Solve with the linear limits `lin` (and the power cuts, if any) at the collocation
    /// points plus `extra` times; with refinement, add the fine-grid points where a linear
    /// limit is exceeded to `extra` and solve again (at most 20 rounds). Iterations and
    /// solve times are summed. `Ok(Err(()))` when primal infeasible.
    #[allow(clippy::type_complexity)]
    fn solve_refined(
        &self,
        lin: &[(Signal, f64)],
        cuts: Option<&PowerCuts>,
        extra: &mut Vec<f64>,
    ) -> Result<Result<ControlSolution, ()>, FreqError> {
        let mut iterations = 0;
        let mut time = 0.0;
        for _round in 0..20 {
            let mut s = match self.solve_with(lin, extra, cuts)? {
                Ok(s) => s,
                Err(()) => return Ok(Err(())),
            };
            iterations += s.iterations;
            time += s.solve_time_s;
            s.iterations = iterations;
            s.solve_time_s = time;
            if !self.refine {
                return Ok(Ok(s));
            }
            let new = self.violations(&s, lin);
            if new.is_empty() {
                return Ok(Ok(s));
            }
            extra.extend(new);
        }
        Err(FreqError::Invalid(
            "the collocation refinement did not settle in 20 rounds; give more collocation points"
                .into(),
        ))
    }

    /// The instantaneous-power limit `|u_g ẏ| ≤ P` by the convex–concave procedure (module
    /// docs): a feasible start inside the box `|u_g| ≤ √(P r)`, `|ẏ| ≤ √(P/r)` (the best of
    /// five ratios r around the unlimited optimum's), then convex restrictions of the
    /// bilinear limit around the current iterate (second-order cones), each solved to
    /// optimality, until the objective gains less than [`CCP_TOLERANCE`] of itself; the power
    /// limit is then refined on the fine grid like the linear ones (new points restart the
    /// iteration from the current iterate, or from the box start if that is infeasible).
    fn solve_power_limited(
        &self,
        pmax: f64,
        lin: &[(Signal, f64)],
        free: ControlSolution,
        kinds: [bool; 3],
    ) -> Result<ControlSolution, FreqError> {
        let mut iterations = free.iterations;
        let mut time = free.solve_time_s;
        // Feasible start: the box inside the power limit, best of a few aspect ratios.
        let fmax = free.force_max.iter().copied().fold(0.0f64, f64::max);
        let vmax = free.velocity_max.iter().copied().fold(0.0f64, f64::max);
        let r0 = if fmax > 0.0 && vmax > 0.0 {
            fmax / vmax
        } else {
            1.0
        };
        let mut start: Option<ControlSolution> = None;
        for f in [1.0, 0.1, 10.0, 0.01, 100.0] {
            let r = r0 * f;
            let mut lim = lin.to_vec();
            lim.push((Signal::GeneratorForce, (pmax * r).sqrt()));
            lim.push((Signal::Velocity, (pmax / r).sqrt()));
            let mut extra = Vec::new();
            if let Ok(s) = self.solve_refined(&lim, None, &mut extra)? {
                iterations += s.iterations;
                time += s.solve_time_s;
                if start.as_ref().is_none_or(|b| s.objective_w > b.objective_w) {
                    start = Some(s);
                }
            }
        }
        let Some(box_start) = start else {
            let mut e = self.explain_infeasible(kinds);
            if let FreqError::Infeasible {
                constraints,
                detail,
            } = &mut e
            {
                *constraints = format!("max_power = {pmax} and {constraints}");
                if constraints.ends_with(" and ") {
                    constraints.truncate(constraints.len() - 5);
                }
                *detail = format!(
                    "no force within the power limit's boxes |u| <= sqrt(P r), |v| <= sqrt(P / r) \
                     (r over four decades) meets the other limits; {detail}"
                );
            }
            return Err(e);
        };
        // Scales of the normalised force and velocity, F_s V_s = P.
        let fs = (pmax * r0).sqrt();
        let vs = pmax / fs;
        let mut times = fine_times(self.fundamental, self.collocation);
        let mut x = box_start.clone();
        let mut extra = Vec::new();
        let mut convex = 0u32;
        for _round in 0..20 {
            let mut change = f64::INFINITY;
            let mut converged = false;
            while convex < CCP_MAX_ITERATIONS {
                let cuts = PowerCuts::around(self, &x, &times, fs, vs);
                let s = match self.solve_refined(lin, Some(&cuts), &mut extra)? {
                    Ok(s) => s,
                    // The restriction around a point that violates a new cut can be empty:
                    // start again from the box, feasible everywhere on the fine grid.
                    Err(()) if x != box_start => {
                        x = box_start.clone();
                        continue;
                    }
                    Err(()) => {
                        return Err(FreqError::Invalid(
                            "the power-limited control lost feasibility at its feasible start \
                             (numerical trouble); give more collocation points"
                                .into(),
                        ))
                    }
                };
                convex += 1;
                iterations += s.iterations;
                time += s.solve_time_s;
                change = (s.objective_w - x.objective_w) / s.objective_w.abs().max(1e-300);
                x = s;
                if change.abs() <= CCP_TOLERANCE {
                    converged = true;
                    break;
                }
            }
            if !converged {
                return Err(FreqError::NotConverged {
                    what: "the power-limited optimal control (sequential convex programming)"
                        .into(),
                    iterations: CCP_MAX_ITERATIONS as usize,
                    change,
                    tolerance: CCP_TOLERANCE,
                    detail: format!("objective {:.6e} W", x.objective_w),
                });
            }
            let new = if self.refine {
                self.power_violations(&x, pmax)
            } else {
                vec![]
            };
            if new.is_empty() {
                x.iterations = iterations;
                x.solve_time_s = time;
                x.convex_iterations = convex;
                return Ok(x);
            }
            times.extend(new);
        }
        Err(FreqError::Invalid(
            "the collocation refinement of the power limit did not settle in 20 rounds; give \
             more collocation points"
                .into(),
        ))
    }

    /// Amplitudes of a signal per harmonic for the generator forces `force`.
    fn signal_amplitudes(
        &self,
        sig: Signal,
        force: &[DVector<Complex64>],
    ) -> Vec<DVector<Complex64>> {
        (0..self.harmonics())
            .map(|k| {
                let (d, c) = self.signal_map(sig, k);
                d * &force[k] + c
            })
            .collect()
    }

    /// A signal at harmonic k as an affine map of the generator force: `S_k = D_k U_k + c_k`.
    fn signal_map(&self, sig: Signal, k: usize) -> (DMatrix<Complex64>, DVector<Complex64>) {
        let m = self.n_ptos();
        let iw = Complex64::new(0.0, self.omega[k]);
        match sig {
            Signal::GeneratorForce => (DMatrix::identity(m, m), DVector::zeros(m)),
            Signal::LimitedForce => self.limited_force_map(k),
            Signal::Stroke => (self.h[k].clone(), self.y_oc[k].clone()),
            Signal::Velocity => (&self.h[k] * iw, &self.y_oc[k] * iw),
        }
    }

    /// Times of the fine grid where a linear limit is exceeded (local peaks of the excess).
    fn violations(&self, s: &ControlSolution, lin: &[(Signal, f64)]) -> Vec<f64> {
        let mut out = Vec::new();
        for &(sig, l) in lin {
            let amp = self.signal_amplitudes(sig, &s.force);
            for sig in self.table_series(&amp, &self.fine_phase) {
                peaks_above(&sig, l, &self.fine_t, &mut out);
            }
        }
        out
    }

    /// Times of the fine grid where `|u_g ẏ|` exceeds `pmax` (local peaks of the excess).
    fn power_violations(&self, s: &ControlSolution, pmax: f64) -> Vec<f64> {
        let f = self.table_series(&s.force, &self.fine_phase);
        let v = self.table_series(
            &self.signal_amplitudes(Signal::Velocity, &s.force),
            &self.fine_phase,
        );
        let mut out = Vec::new();
        for (f, v) in f.iter().zip(&v) {
            let p: Vec<f64> = f.iter().zip(v).map(|(a, b)| a * b).collect();
            peaks_above(&p, pmax, &self.fine_t, &mut out);
        }
        out
    }

    fn explain_infeasible(&self, kinds: [bool; 3]) -> FreqError {
        let names = ["max_force", "max_stroke", "max_velocity"];
        let vals = [
            self.limits.max_force,
            self.limits.max_stroke,
            self.limits.max_velocity,
        ];
        // Smallest subset of the given limits that is infeasible on its own.
        let mut best: Option<[bool; 3]> = None;
        for mask in 1u32..8 {
            let sub = [mask & 1 != 0, mask & 2 != 0, mask & 4 != 0];
            if (0..3).any(|i| sub[i] && !kinds[i]) {
                continue;
            }
            let size = sub.iter().filter(|&&b| b).count();
            if best.is_some_and(|b| b.iter().filter(|&&x| x).count() <= size) {
                continue;
            }
            let lin = self.linear_limits(&self.limits, sub);
            if matches!(self.solve_with(&lin, &[], None), Ok(Err(()))) {
                best = Some(sub);
            }
        }
        let sub = best.unwrap_or(kinds);
        let list: Vec<String> = (0..3)
            .filter(|&i| sub[i])
            .map(|i| format!("{} = {}", names[i], vals[i].unwrap_or(f64::NAN)))
            .collect();
        // What the wave does with no PTO force, for the message.
        let free = self.evaluate(&vec![DVector::zeros(self.n_ptos()); self.harmonics()]);
        FreqError::Infeasible {
            constraints: list.join(" and "),
            detail: format!(
                "with zero PTO force the largest stroke is {:.4} m and velocity {:.4} m/s; \
                 holding the motion within the limits needs more force than allowed",
                free.stroke_max.iter().fold(0.0f64, |a, &b| a.max(b)),
                free.velocity_max.iter().fold(0.0f64, |a, &b| a.max(b))
            ),
        }
    }

    /// The constraint row of a signal of PTO p at time t: `s_p(t) = row·x + c0` for the scaled
    /// unknowns x (blocks of 2m per harmonic, `[Re U_k; Im U_k] / fscale`).
    fn signal_row(
        &self,
        maps: &[(DMatrix<Complex64>, DVector<Complex64>)],
        p: usize,
        t: f64,
        fscale: f64,
    ) -> (Vec<f64>, f64) {
        let m = self.n_ptos();
        let mut row = vec![0.0; 2 * m * self.harmonics()];
        let mut c0 = 0.0;
        for (k, (d, c)) in maps.iter().enumerate() {
            let ph = Complex64::from_polar(1.0, self.omega[k] * t);
            let o = 2 * m * k;
            // s = Re(S e^{iωt}) = Re S cos − Im S sin, S = D U + c.
            c0 += (c[p] * ph).re;
            for j in 0..m {
                let dp = d[(p, j)] * ph;
                row[o + j] = dp.re * fscale;
                row[o + m + j] = -dp.im * fscale;
            }
        }
        (row, c0)
    }

    /// Solve with the signal limits `lin` at the collocation points and `extra` times, and
    /// the power cuts if any; `Ok(Err(()))` when primal infeasible.
    #[allow(clippy::type_complexity)]
    fn solve_with(
        &self,
        lin: &[(Signal, f64)],
        extra: &[f64],
        cuts: Option<&PowerCuts>,
    ) -> Result<Result<ControlSolution, ()>, FreqError> {
        let m = self.n_ptos();
        let nh = self.harmonics();
        let nv = 2 * m * nh;
        let fscale = self.fscale;
        // Objective: x = [Re U_k; Im U_k] / fscale per harmonic, blocks of 2m.
        let mut pd = DMatrix::<f64>::zeros(nv, nv);
        let mut q = vec![0.0; nv];
        for k in 0..nh {
            let gk = &self.g[k];
            let o = 2 * m * k;
            for i in 0..m {
                for j in 0..m {
                    let gr = gk[(i, j)].re + if i == j { self.alpha } else { 0.0 };
                    let gi = gk[(i, j)].im;
                    pd[(o + i, o + j)] = gr;
                    pd[(o + m + i, o + m + j)] = gr;
                    pd[(o + i, o + m + j)] = -gi;
                    pd[(o + m + i, o + j)] = gi;
                }
            }
            let iw = Complex64::new(0.0, self.omega[k]);
            for i in 0..m {
                let c = iw * self.y_oc[k][i];
                q[o + i] = 0.5 * c.re;
                q[o + m + i] = 0.5 * c.im;
            }
        }
        // Scale: P_x = fscale² P, q_x = fscale q, then divide by pscale.
        let mut pscale = 0.0f64;
        for v in pd.iter() {
            pscale = pscale.max((v * fscale * fscale).abs());
        }
        for v in &q {
            pscale = pscale.max((v * fscale).abs());
        }
        if !(pscale.is_finite() && pscale > 0.0) {
            pscale = 1.0;
        }
        let pd = pd * (fscale * fscale / pscale);
        let q: Vec<f64> = q.iter().map(|v| v * fscale / pscale).collect();
        // Linear limits at the collocation points: c0 + row·x ≤ lim and −c0 − row·x ≤ lim,
        // each row scaled by 1/lim.
        let mut tc = fine_times(self.fundamental, self.collocation);
        tc.extend_from_slice(extra);
        let mut rows: Vec<Vec<f64>> = Vec::new();
        let mut b: Vec<f64> = Vec::new();
        let maps: Vec<Vec<_>> = lin
            .iter()
            .map(|&(sig, _)| (0..nh).map(|k| self.signal_map(sig, k)).collect())
            .collect();
        for p in 0..m {
            for &t in &tc {
                for (maps, &(_, lim)) in maps.iter().zip(lin) {
                    let (row, c0) = self.signal_row(maps, p, t, fscale);
                    let r: Vec<f64> = row.iter().map(|v| v / lim).collect();
                    rows.push(r.clone());
                    b.push(1.0 - c0 / lim);
                    rows.push(r.iter().map(|v| -v).collect());
                    b.push(1.0 + c0 / lim);
                }
            }
        }
        let n_lin = rows.len();
        // Power cuts: per PTO and cut time two 3-dimensional second-order cones (module docs).
        if let Some(cuts) = cuts {
            let fm: Vec<_> = (0..nh)
                .map(|k| self.signal_map(Signal::GeneratorForce, k))
                .collect();
            let vm: Vec<_> = (0..nh)
                .map(|k| self.signal_map(Signal::Velocity, k))
                .collect();
            for p in 0..m {
                for (j, &t) in cuts.times.iter().enumerate() {
                    let (ru, cu) = self.signal_row(&fm, p, t, fscale);
                    let (rv, cv) = self.signal_row(&vm, p, t, fscale);
                    // Normalised ũ = u/F_s, ṽ = v/V_s; sum σ = ũ + ṽ, difference δ = ũ − ṽ.
                    let (u0, v0) = (cuts.u0[p][j] / cuts.fs, cuts.v0[p][j] / cuts.vs);
                    let sr: Vec<f64> = ru
                        .iter()
                        .zip(&rv)
                        .map(|(a, c)| a / cuts.fs + c / cuts.vs)
                        .collect();
                    let dr: Vec<f64> = ru
                        .iter()
                        .zip(&rv)
                        .map(|(a, c)| a / cuts.fs - c / cuts.vs)
                        .collect();
                    let sc = cu / cuts.fs + cv / cuts.vs;
                    let dc = cu / cuts.fs - cv / cuts.vs;
                    // ũṽ ≤ 1: (σ/2)² ≤ a, a = 1 − δ₀²/4 + δ₀δ/2 (the concave −δ²/4 by its
                    // tangent at δ₀); −ũṽ ≤ 1: (δ/2)² ≤ 1 − σ₀²/4 + σ₀σ/2. Each w² ≤ a as
                    // the cone (a + 1, 2w, a − 1).
                    for (w_row, w_c, a_row, a_c0, z0) in
                        [(&sr, sc, &dr, dc, u0 - v0), (&dr, dc, &sr, sc, u0 + v0)]
                    {
                        let a_c = 1.0 - 0.25 * z0 * z0 + 0.5 * z0 * a_c0;
                        let a_r: Vec<f64> = a_row.iter().map(|v| 0.5 * z0 * v).collect();
                        // Cone slack = b − A x.
                        rows.push(a_r.iter().map(|v| -v).collect());
                        b.push(a_c + 1.0);
                        rows.push(w_row.iter().map(|v| -v).collect());
                        b.push(w_c);
                        rows.push(a_r.iter().map(|v| -v).collect());
                        b.push(a_c - 1.0);
                    }
                }
            }
        }
        let n_soc = (rows.len() - n_lin) / 3;
        let p_csc = dense_to_csc_upper(&pd);
        let a_csc = rows_to_csc(&rows, nv);
        let mut cones: Vec<SupportedConeT<f64>> = Vec::new();
        if n_lin > 0 {
            cones.push(NonnegativeConeT(n_lin));
        }
        cones.extend((0..n_soc).map(|_| SecondOrderConeT(3)));
        let settings = DefaultSettingsBuilder::default()
            .verbose(false)
            .max_iter(200)
            .build()
            .map_err(|e| FreqError::Invalid(format!("solver settings: {e}")))?;
        let start = Instant::now();
        let mut solver = DefaultSolver::new(&p_csc, &q, &a_csc, &b, &cones, settings)
            .map_err(|e| FreqError::Invalid(format!("QP set-up failed: {e}")))?;
        solver.solve();
        let elapsed = start.elapsed().as_secs_f64();
        let st = solver.solution.status;
        match st {
            SolverStatus::Solved | SolverStatus::AlmostSolved => {}
            SolverStatus::PrimalInfeasible | SolverStatus::AlmostPrimalInfeasible => {
                return Ok(Err(()))
            }
            other => {
                return Err(FreqError::Invalid(format!(
                    "the optimal-control QP did not converge: {other:?}"
                )))
            }
        }
        let x = &solver.solution.x;
        let force: Vec<DVector<Complex64>> = (0..nh)
            .map(|k| {
                let o = 2 * m * k;
                DVector::from_fn(m, |p, _| Complex64::new(x[o + p], x[o + m + p]) * fscale)
            })
            .collect();
        let mut sol = self.evaluate(&force);
        sol.iterations = solver.solution.iterations;
        sol.solve_time_s = elapsed;
        Ok(Ok(sol))
    }

    /// Closed-loop response of the linear law `u = −C ẏ − K y` on every PTO, harmonic by
    /// harmonic: `Y_k = (I + H_k Z_p)⁻¹ Y_oc,k`, `Z_p = K + iω_k C`. `None` if singular.
    pub fn linear_law(&self, law: LinearLaw) -> Option<ControlSolution> {
        let m = self.n_ptos();
        let mut force = Vec::with_capacity(self.harmonics());
        for k in 0..self.harmonics() {
            let zp = Complex64::new(law.stiffness, self.omega[k] * law.damping);
            let a = DMatrix::<Complex64>::identity(m, m) + &self.h[k] * zp;
            let y = a.lu().solve(&self.y_oc[k])?;
            force.push(y.map(|v| -zp * v));
        }
        Some(self.evaluate(&force))
    }

    fn feasible(&self, s: &ControlSolution, slack: f64) -> bool {
        let ok = |lim: Option<f64>, v: &[f64]| {
            lim.is_none_or(|l| v.iter().all(|&x| x <= l * (1.0 + slack)))
        };
        ok(self.limits.max_force, &s.force_limited_max)
            && ok(self.limits.max_stroke, &s.stroke_max)
            && ok(self.limits.max_velocity, &s.velocity_max)
            && ok(self.limits.max_power, &s.power_peak)
    }

    /// The best damping-only law (`K = 0`) that respects the limits (judged on the fine
    /// grid), by a scan of 201 values of `ln C` over 10⁻⁴…10⁴ × `|Z_s|/ω` of the dominant
    /// harmonic, then 7 rescans each zoomed 50× around the best feasible value. A grid
    /// search, not a proof of optimality; `None` if no damping is feasible.
    pub fn best_damping(&self) -> Option<StructuredResult> {
        self.structured_search(false)
    }

    /// The best PI law (damping and stiffness) that respects the limits: a 41 × 41 scan of
    /// `(ln C, K)` (K within ±3 × max(|Re Z_s|, |Z_s|)), then 7 rescans each zoomed 10×
    /// around the best feasible point. `None` if no law is feasible.
    pub fn best_pi(&self) -> Option<StructuredResult> {
        self.structured_search(true)
    }

    fn structured_search(&self, with_k: bool) -> Option<StructuredResult> {
        // Reference scales from the dominant harmonic of the first PTO.
        let kd = (0..self.harmonics())
            .max_by(|&a, &b| {
                self.y_oc[a][0]
                    .norm()
                    .partial_cmp(&self.y_oc[b][0].norm())
                    .unwrap()
            })
            .unwrap_or(0);
        let w = self.omega[kd];
        let zs = Complex64::new(1.0, 0.0) / self.h[kd][(0, 0)];
        let c0 = (zs.norm() / w).max(1e-9);
        let k0 = zs.re.abs().max(c0 * w);
        let mut evals = 0usize;
        let mut best: Option<(f64, LinearLaw, ControlSolution)> = None;
        let mut try_law = |law: LinearLaw, best: &mut Option<(f64, LinearLaw, ControlSolution)>| {
            evals += 1;
            if let Some(s) = self.linear_law(law) {
                if self.feasible(&s, 1e-9) && best.as_ref().is_none_or(|b| s.objective_w > b.0) {
                    *best = Some((s.objective_w, law, s));
                }
            }
        };
        let (lc_lo, lc_hi) = ((c0 * 1e-4).ln(), (c0 * 1e4).ln());
        let nc = if with_k { 41 } else { 201 };
        let nk = if with_k { 41 } else { 1 };
        let (mut klo, mut khi) = (-3.0 * k0, 3.0 * k0);
        let (mut clo, mut chi) = (lc_lo, lc_hi);
        for round in 0..8 {
            for i in 0..nc {
                let lc = clo + (chi - clo) * i as f64 / (nc - 1) as f64;
                for j in 0..nk {
                    let k = if with_k {
                        klo + (khi - klo) * j as f64 / (nk - 1) as f64
                    } else {
                        0.0
                    };
                    try_law(
                        LinearLaw {
                            damping: lc.exp(),
                            stiffness: k,
                        },
                        &mut best,
                    );
                }
            }
            let (_, law, _) = best.as_ref()?;
            let dc = (chi - clo) / (nc - 1) as f64 * 2.0;
            let lc = law.damping.ln();
            clo = lc - dc;
            chi = lc + dc;
            if with_k {
                let dk = (khi - klo) / (nk - 1) as f64 * 2.0;
                klo = law.stiffness - dk;
                khi = law.stiffness + dk;
            }
            let _ = round;
        }
        let (_, law, solution) = best?;
        Some(StructuredResult {
            law,
            solution,
            evaluations: evals,
        })
    }
}

/// Eigen-decomposition of a Hermitian m × m matrix through its real 2m × 2m embedding
/// `[[Gr, −Gi], [Gi, Gr]]` (same eigenvalues, each twice).
fn hermitian_eigen(g: &DMatrix<Complex64>) -> nalgebra::SymmetricEigen<f64, nalgebra::Dyn> {
    let m = g.nrows();
    let emb = DMatrix::from_fn(2 * m, 2 * m, |i, j| {
        let z = g[(i % m, j % m)];
        match (i < m, j < m) {
            (true, true) | (false, false) => z.re,
            (true, false) => -z.im,
            (false, true) => z.im,
        }
    });
    ((&emb + emb.transpose()) * 0.5).symmetric_eigen()
}

/// Make every `G_k` positive semi-definite (module docs): negative eigenvalues down to
/// `−10⁻² max_k λ_max(G_k)` are clipped to zero with a warning naming the frequency; larger
/// ones are an error (the damping data are not physical).
fn clip_psd_all(
    g: Vec<DMatrix<Complex64>>,
    omega: &[f64],
) -> Result<(Vec<DMatrix<Complex64>>, Vec<String>), FreqError> {
    let eig: Vec<_> = g.iter().map(hermitian_eigen).collect();
    let gmax = eig
        .iter()
        .flat_map(|e| e.eigenvalues.iter().copied())
        .fold(0.0f64, f64::max);
    let mut warnings = Vec::new();
    let mut out = Vec::with_capacity(g.len());
    for ((gk, e), &w) in g.into_iter().zip(eig).zip(omega) {
        let lmin = e.eigenvalues.iter().copied().fold(f64::INFINITY, f64::min);
        if lmin >= 0.0 {
            out.push(gk);
            continue;
        }
        if lmin < -1e-2 * gmax || gmax <= 0.0 {
            return Err(FreqError::Invalid(format!(
                "the damping seen by the PTOs is indefinite at omega = {w} rad/s (eigenvalue {lmin:e}, largest over the harmonics {gmax:e}): mean power is not concave; check the radiation damping data"
            )));
        }
        warnings.push(format!(
            "omega = {w:.6} rad/s: negative radiation damping seen by the PTOs (eigenvalue {lmin:.3e}, {:.1e} of the largest) clipped to zero",
            -lmin / gmax
        ));
        let m = gk.nrows();
        let clipped = e.eigenvalues.map(|v| v.max(0.0));
        let r = &e.eigenvectors * DMatrix::from_diagonal(&clipped) * e.eigenvectors.transpose();
        out.push(DMatrix::from_fn(m, m, |i, j| {
            Complex64::new(r[(i, j)], r[(m + i, j)])
        }));
    }
    Ok((out, warnings))
}

fn phase_table(t: &[f64], omega: &[f64]) -> Vec<Complex64> {
    let mut v = Vec::with_capacity(t.len() * omega.len());
    for &t in t {
        for &w in omega {
            v.push(Complex64::from_polar(1.0, w * t));
        }
    }
    v
}

fn abs_max(v: &[Vec<f64>]) -> Vec<f64> {
    v.iter()
        .map(|s| s.iter().fold(0.0f64, |a, x| a.max(x.abs())))
        .collect()
}

fn fine_times(w0: f64, n: usize) -> Vec<f64> {
    let t = std::f64::consts::TAU / w0;
    (0..n).map(|j| t * j as f64 / n as f64).collect()
}

fn dense_to_csc_upper(p: &DMatrix<f64>) -> CscMatrix<f64> {
    let n = p.ncols();
    let mut colptr = vec![0usize];
    let mut rowval = Vec::new();
    let mut nzval = Vec::new();
    for j in 0..n {
        for i in 0..=j {
            let v = 0.5 * (p[(i, j)] + p[(j, i)]);
            if v != 0.0 {
                rowval.push(i);
                nzval.push(v);
            }
        }
        colptr.push(rowval.len());
    }
    CscMatrix::new(n, n, colptr, rowval, nzval)
}

fn rows_to_csc(rows: &[Vec<f64>], n: usize) -> CscMatrix<f64> {
    let mut colptr = vec![0usize];
    let mut rowval = Vec::new();
    let mut nzval = Vec::new();
    for j in 0..n {
        for (i, r) in rows.iter().enumerate() {
            if r[j] != 0.0 {
                rowval.push(i);
                nzval.push(r[j]);
            }
        }
        colptr.push(rowval.len());
    }
    CscMatrix::new(rows.len(), n, colptr, rowval, nzval)
}

/// Result of [`solve_with_drag`].
#[derive(Clone, Debug, PartialEq)]
pub struct DragControl {
    /// The optimal control of the linearised system.
    pub solution: ControlSolution,
    /// Equivalent linear damping of each drag term on its relative velocity, `B_eq` [kg/s].
    pub equivalent_damping: Vec<f64>,
    /// Fixed-point iterations done.
    pub iterations: usize,
}

/// Optimal control with quadratic drag (MODEL.md §9) by equivalent linearisation around the
/// optimal motion (§12): each term's drag is replaced by the damper `L² B_eq` on its DOF with
/// the energy-equivalent `B_eq = k ⟨|v_r|³⟩/⟨v_r²⟩` (`k = ½ρC_dA`, `v_r = L ξ'_d` over one
/// period of the optimal motion, on the fine grid), the QP is solved again, and
/// `B_eq ← B_eq + ½(B_new − B_eq)` until `max |B_new − B_eq|/B_new ≤ tolerance` (at most
/// `max_iterations`, else [`FreqError::NotConverged`]). The control is optimal for the
/// linearised system; replay it with the drag force in the time domain to see how close the
/// non-linear power is (`crates/wec-time/tests/control_replay.rs`). Terms that include the
/// wave particle velocity are refused (their excitation share is not modelled here).
pub fn solve_with_drag(
    device: &Device,
    sea: &WaveComponents,
    options: &ControlOptions,
    drags: &[crate::drag::QuadraticDrag],
    tolerance: f64,
    max_iterations: usize,
) -> Result<DragControl, FreqError> {
    crate::require_positive("tolerance", tolerance)?;
    if let Some(t) = drags.iter().find(|t| t.includes_wave_velocity()) {
        return Err(FreqError::Invalid(format!(
            "drag term '{}' includes the wave velocity: optimal control linearises drag on the \
             body velocity only (use DragSpec::without_wave_velocity)",
            t.label()
        )));
    }
    let mut b = vec![0.0; drags.len()];
    let mut change = f64::INFINITY;
    for it in 1..=max_iterations.max(1) {
        let mut dev = device.clone();
        for (t, &bq) in drags.iter().zip(&b) {
            let l = t.lever();
            dev.mooring_damping[(t.dof(), t.dof())] += l * l * bq;
        }
        let pr = ControlProblem::new(&dev, sea, options)?;
        let sol = pr.solve()?;
        let nt = 16 * pr.collocation();
        let times = fine_times(pr.fundamental, nt);
        change = 0.0;
        let mut new_b = Vec::with_capacity(drags.len());
        for (t, &bq) in drags.iter().zip(&b) {
            let vel: Vec<DVector<Complex64>> = sol
                .displacement
                .iter()
                .zip(&sol.omega)
                .map(|(x, &w)| DVector::from_element(1, x[t.dof()] * Complex64::new(0.0, w)))
                .collect();
            let v = &series(&sol.omega, &vel, &times)[0];
            let l = t.lever();
            let (m3, m2) = v.iter().fold((0.0, 0.0), |(a, c), &vi| {
                let vr = (l * vi).abs();
                (a + vr * vr * vr, c + vr * vr)
            });
            let target = if m2 > 0.0 {
                t.coefficient() * m3 / m2
            } else {
                0.0
            };
            if target > 0.0 {
                change = f64::max(change, (target - bq).abs() / target);
            }
            new_b.push(bq + 0.5 * (target - bq));
        }
        if change <= tolerance {
            return Ok(DragControl {
                solution: sol,
                equivalent_damping: b,
                iterations: it,
            });
        }
        b = new_b;
    }
    Err(FreqError::NotConverged {
        what: "optimal control with linearised drag".into(),
        iterations: max_iterations,
        change,
        tolerance,
        detail: format!("B_eq = {b:?} kg/s"),
    })
}
