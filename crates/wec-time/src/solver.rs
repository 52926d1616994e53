//! The Cummins integrator (MODEL.md §5–7; chapter (3.43), (3.52), (3.82)–(3.85), (3.92)).
//!
//! Equation of motion for the `n` DOFs (3.52):
//! `(M + A(∞)) ξ'' = f_e(t) − ∫₀^T g(s) ξ'(t − s) ds − K_h ξ + f_PTO`,
//! with the body at rest before `t = 0`.
//!
//! # Time stepping
//! Fixed step `h` (default 0.1 s), classical **fourth-order Runge–Kutta** on the state
//! `(ξ, ξ', z_PTO, ζ_radiation, energy integrators)`. Within a step `[t_n, t_n + h]` every
//! input is a smooth function of `τ = t − t_n`, so RK4 keeps its order; non-smooth PTO
//! behaviour is confined to events located inside the step (below).
//!
//! # Convolution quadrature (order 4)
//! The memory integral at `t = t_n + τ` is split at `t_n`:
//! * **history** `H_n(τ) = ∫₀^T g(u + τ) ξ'(t_n − u) du` over the stored grid velocities:
//!   trapezoidal rule (step `h`, window `T = N h`) **plus the Euler–Maclaurin end correction**
//!   `(h²/12)[g'(τ) ξ'_n − g(τ) ξ''_n]` at `u = 0`, which makes it fourth order for smooth
//!   motion (the far end is negligible when `g(T) ≈ 0`). The `ξ''` term, `−(h²/12) g(0) ξ''`
//!   to this order, is moved to the left-hand side as a mass correction:
//!   `M_eff = M + A(∞) − (h²/12) g(0)`. `H_n` is computed at `τ = 0, h/2, h` and
//!   interpolated quadratically for event sub-steps. Only `τ = h/2, h` need dot products
//!   (two of length `N + 1` per DOF pair and step): the trapezoidal sum at `τ = 0` of step
//!   `n + 1` is the one at `τ = h` of step `n` plus the four end terms
//!   `(h/2)[g(0) ξ'_{n+1} + g(h) ξ'_n − g(Nh) ξ'_{n+1−N} − g((N+1)h) ξ'_{n−N}]` (the same
//!   products `g(jh) ξ'_{n+1−j}`, only the end weights differ).
//! * **current step** `∫₀^τ g(s) ξ'(t − s) ds = g(0) (ξ(t) − ξ_n) + g''(0) τ³ ξ'_n / 6 +
//!   O(τ⁴)` (`g'(0) = 0`): a spring-like term in the current position, exact when the body is
//!   held still.
//!
//! The effective impedance seen by the solver is the reconstruction of
//! [`crate::memory::MemoryFunctions::impedance`] (same rule), so its diagnostics apply.
//!
//! # State-space radiation
//! Alternatively ([`RadiationMethod::StateSpace`]) the memory force is the output of the
//! fitted state-space model ([`crate::state_space`]) whose states are integrated with the
//! rest.
//!
//! # Exact stick–slip (Coulomb element of the PTO, (3.92))
//! Three modes: *free* (no Coulomb element), *slip* in direction `s = ±1` (the Coulomb force
//! is `−s Φ d`, smooth within the mode) and *stick* (the stroke velocity `dᵀξ'` is held at
//! exactly zero by the constraint force `λ d`, `λ = −dᵀM_eff⁻¹F / dᵀM_eff⁻¹d`; for one DOF
//! the body does not move at all and `f_h = −λ` is the hydrodynamic force of (3.92) plus the
//! smooth PTO force). Events:
//! * **stop** — in slip, `s dᵀξ'` reaches 0: the stroke velocity is set to exactly 0 and the
//!   holding force is computed; if `|f_h| ≤ R Φ` the mode becomes stick, otherwise the body
//!   reverses at once (slip in the direction of `f_h`);
//! * **release** — in stick, `|f_h| − R Φ` reaches 0: slip in the direction of `f_h`.
//!
//! An event is detected at the end of a step (or at its midpoint from the RK4 stages).
//!
//! # Event location
//! The event is located in two stages.
//! 1. On the **dense output** of the sub-step's RK4 stages,
//!    `y(θ) = y₀ + σ[b₁(θ) k₁ + b₂(θ)(k₂ + k₃) + b₄(θ) k₄]` with
//!    `b₁ = θ − 3θ²/2 + 2θ³/3`, `b₂ = θ² − 2θ³/3`, `b₄ = −θ²/2 + 2θ³/3` (third order
//!    uniformly in θ, equal to the RK4 step at θ = 1): the Illinois (modified regula falsi)
//!    method on the event function along it, stopped when its step in θ is below
//!    `max(10⁻¹⁰ h/σ, 10⁻⁹)`. For a stop the event function `s dᵀξ'(θ)` is a cubic in θ and
//!    costs no right-hand side; for a release each value costs one evaluation of the forces
//!    (not of the whole right-hand side) at the interpolated state.
//! 2. **Exact trials**, each one RK4 step of length θσ from the start of the sub-step, by
//!    Newton steps from that zero with the dense output's slope (then the secant of the
//!    trials), aimed `½·10⁻¹⁰ h` past the zero; the bracket of trials on either side is kept
//!    (a step leaving it falls back to regula falsi). A release is accepted on the first
//!    trial past the zero by at most `10⁻¹⁰ h` (the slip it starts then has a force at least
//!    `RΦ`, so it cannot stop again at once). A stop is accepted on the first trial within
//!    `10⁻⁶ h` ([`STOP_TOLERANCE`]) of it on either side: the stroke velocity is then set to
//!    exactly zero, and a stop located `δ` late or early leaves a state error of order
//!    `ξ'' δ²` (the stroke moves `½ ξ'' δ²` in that time), `10⁻¹⁴` of a stroke at these
//!    tolerances. A trial past the zero is needed for a release, not for a stop.
//!
//! A stop costs ≈ 5 right-hand sides (mostly one or two trials of 3), a release ≈ 12 (force
//! evaluations and trials) on the §3.7.5 case, against ≈ 27 for the Illinois method on trial
//! steps alone. Integration then restarts from the event in the new mode. There is therefore
//! no chattering (a mode persists until its own event) and no creep while held (the held
//! coordinate is never integrated). At most 16 events per step are processed (a warning is
//! issued beyond).
//!
//! # Divergence detection
//! An unstable model (a negative total stiffness, reactive control without a stabilising
//! term, negative damping) grows exponentially; instead of running on to `10¹⁵⁰ m` the run
//! stops with [`TimeError::Diverged`]. Every [`DIVERGENCE_CHECK_EVERY`] steps (and at the
//! end) the mechanical energy of the bodies
//! `E = ½ ξ'ᵀ (M + A(∞)) ξ' + ½ max(0, ξᵀ K ξ)` (K: hydrostatic, extra restoring and, for a
//! linear PTO, its spring) is compared with the energy the waves could have delivered: no
//! velocity history absorbs more than `P_max = Σ_i ⅛ F_iᴴ B(ω_i)⁻¹ F_i` on average ((3.37)
//! for each component and DOF combination; B's eigenvalues below 10⁻⁹ of the largest are
//! raised to that level), so for a passive PTO (dampers, positive springs, Coulomb, gas
//! springs) `E(t) ≤ E(0) + P_max (t + T)` up to the start-up transient, which
//! `T = window + 2π/ω_min` covers. The run is stopped when `E` exceeds
//! [`DIVERGENCE_MARGIN`] times that bound: a margin of 10 in amplitude that a stable run
//! never uses, while an exponentially growing one crosses it within a few e-folding times.
//! The error names the step, the time, the energy, the bound, the largest displacement and
//! the likely cause (a negative eigenvalue of the total stiffness; else the net energy the
//! PTO has supplied; else the time step). Components whose force lies along a direction of
//! zero damping (artificial data, `B = 0`) make the bound infinite: no detection.
//!
//! # Bookkeeping
//! The absorbed power (3.28) `(f_e + f_r − K_h ξ) · ξ'`, the PTO power (3.29)
//! `−f_PTO · ξ'` and the time held are integrated with the states, so the means over the
//! averaging window are exact integrals (to the order of the scheme).
//!
//! For the energy audit ([`EnergyAudit`]) the excitation work `∫ f_e · ξ' dt` and the
//! radiation memory work `∫ f_m · ξ' dt` (`f_m` the memory force of (3.52) as the solver
//! applies it: the convolution with its current-step part and mass correction, or the
//! state-space output) are integrated the same way, from `t = 0`. Multiplying (3.52) by `ξ'`
//! gives `d/dt [½ ξ'ᵀ(M + A(∞) + M_PTO)ξ' + ½ ξᵀ K ξ] = (f_e − f_m + f_PTO) · ξ'`
//! (`K` = hydrostatic + extra restoring) when the matrices are symmetric. Tabulated data are
//! reciprocal only to their accuracy (RM3's WAMIT `A(∞)` float–spar coupling: 6·10⁻⁴): the
//! antisymmetric parts' work `∫ ξ'ᵀ[½(A − Aᵀ) ξ'' + ½(K − Kᵀ) ξ] dt` is integrated as a
//! sixth integrator, the energies use the symmetric parts, and
//! [`EnergyAudit::residual`] measures only the integrator's error: `O(h⁴)` for smooth
//! motion, lower where forces are not smooth within a step.

use nalgebra::DMatrix;

use wec_hydro::Hydrodynamics;

use crate::error::{positive, TimeError, Warning, WarningKind};
use crate::excitation::{component_forces, ExcitationSeries, WaveInput};
use crate::freq::{frequency_domain_power, FrequencyPoint};
use crate::memory::{MemoryDiagnostics, MemoryFunctions, MemoryOptions};
use crate::output::{
    EnergyAudit, Event, EventKind, PositionStatistics, SimulationResult, Summary, TimeSeries,
};
use crate::pto::Pto;
use crate::state_space::{FitOptions, Pole, StateSpaceRadiation};

/// Steps between two divergence checks (module docs, "Divergence detection").
pub const DIVERGENCE_CHECK_EVERY: usize = 16;

/// Margin over the wave-energy bound beyond which a run is declared diverged (module docs).
pub const DIVERGENCE_MARGIN: f64 = 100.0;

/// Upper bound of the mean power the wave components can deliver to the bodies [W]:
/// `Σ_i ⅛ F_iᴴ B(ω_i)⁻¹ F_i` ((3.37) for several DOFs), with `B`'s eigenvalues below
/// `10⁻⁹` of its largest raised to that level; infinite when a force acts where `B = 0`.
pub fn wave_power_bound(points: &[FrequencyPoint]) -> f64 {
    let mut p = 0.0;
    for pt in points {
        let n = pt.force.len();
        if pt.force.iter().all(|z| z.norm_sqr() == 0.0) {
            continue;
        }
        let b = DMatrix::from_fn(n, n, |i, j| 0.5 * (pt.damping[(i, j)] + pt.damping[(j, i)]));
        let e = b.symmetric_eigen();
        let lmax = e.eigenvalues.iter().fold(0.0f64, |a, &x| a.max(x));
        if !(lmax > 0.0 && lmax.is_finite()) {
            return f64::INFINITY;
        }
        let floor = 1e-9 * lmax;
        for j in 0..n {
            let u = e.eigenvectors.column(j);
            let (mut re, mut im) = (0.0, 0.0);
            for i in 0..n {
                re += u[i] * pt.force[i].re;
                im += u[i] * pt.force[i].im;
            }
            p += (re * re + im * im) / (8.0 * e.eigenvalues[j].max(floor));
        }
    }
    p
}

/// How the radiation memory force is computed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RadiationMethod {
    /// Direct convolution over a finite window (fourth-order quadrature, module docs).
    Convolution,
    /// Fitted state-space model ([`crate::state_space`]).
    StateSpace,
}

/// Choice of the averaging window for the summary statistics.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Averaging {
    /// Start after the ramp and the longer of one memory window and a quarter of the run (at
    /// most 300 s: the start-up transient); the window is then shortened to a whole number of
    /// periods for a regular wave, or of the repeat period `2π/Δω` for equally spaced
    /// components (so that (3.63)'s orthogonality holds exactly over the window).
    Auto,
    /// From the given time [s] to the end of the run, exactly.
    From(f64),
    /// As [`Averaging::Auto`] but starting no earlier than the given time [s] (e.g. after a
    /// transient): the window is the largest whole number of repeat periods that fits.
    WholePeriodsAfter(f64),
}

/// Settings of a run.
#[derive(Clone, Debug, PartialEq)]
pub struct SimulationConfig {
    /// Time step [s] (default 0.1 s, the chapter's).
    pub dt: f64,
    /// Duration [s]; rounded to a whole number of steps.
    pub duration: f64,
    /// Radiation model.
    pub radiation: RadiationMethod,
    /// Convolution window [s]; `None`: the suggested window of the memory functions.
    pub memory_window: Option<f64>,
    /// Ramp-in duration [s] of the excitation (`½(1 − cos(πt/T_r))`); `None`: no ramp.
    pub ramp: Option<f64>,
    /// Initial positions ξ(0) (length n); `None`: zero.
    pub initial_position: Option<Vec<f64>>,
    /// Initial velocities ξ'(0) (length n); `None`: zero.
    pub initial_velocity: Option<Vec<f64>>,
    /// Averaging window of the summary.
    pub averaging: Averaging,
    /// Record every k-th step (≥ 1).
    pub record_every: usize,
    /// Extra mass matrix added to the body (e.g. a submerged body rigidly attached, Ex. 3.2).
    pub additional_mass: Option<DMatrix<f64>>,
    /// Extra restoring matrix (e.g. moorings) [N/m, …].
    pub additional_stiffness: Option<DMatrix<f64>>,
    /// Memory-function settings (used when the memory functions are computed here).
    pub memory: MemoryOptions,
    /// State-space fit settings.
    pub state_space: FitOptions,
    /// First time [s] of the position statistics of the summary
    /// ([`crate::output::PositionStatistics`]; e.g. the end of the ramp).
    pub statistics_from: f64,
}

impl Default for SimulationConfig {
    fn default() -> Self {
        SimulationConfig {
            dt: 0.1,
            duration: 600.0,
            radiation: RadiationMethod::Convolution,
            memory_window: None,
            ramp: None,
            initial_position: None,
            initial_velocity: None,
            averaging: Averaging::Auto,
            record_every: 1,
            additional_mass: None,
            additional_stiffness: None,
            memory: MemoryOptions::default(),
            state_space: FitOptions::default(),
            statistics_from: 0.0,
        }
    }
}

#[derive(Clone, Debug)]
struct ConvKernel {
    nw: usize,
    pairs: Vec<(usize, usize)>,
    /// Per pair, weights `h w_k g(kh + ch)` for c = ½, 1, one kernel of length `N + 1`
    /// after the other: `[(2c − 1) (N + 1) + k]`.
    w: Vec<Vec<f64>>,
    /// Per pair, `(h/2) [g(0), g(h), g(Nh), g((N + 1)h)]`: the end terms by which the
    /// history at `τ = 0` of step `n + 1` differs from that at `τ = h` of step `n` (module
    /// docs), so that only two dot products per step are needed.
    ends: Vec<[f64; 4]>,
    /// `(h²/12) G'(ch) + (ch)³ G''(0)/6`, row-major n×n, for c = 0, ½, 1.
    corr: [Vec<f64>; 3],
    g0: Vec<f64>,
}

#[derive(Clone, Debug)]
struct SsKernel {
    /// (input DOF, output DOF, pole, state offset)
    blocks: Vec<(usize, usize, Pole, usize)>,
    order: usize,
    /// Output matrix C (n × order, row-major).
    c_out: Vec<f64>,
}

#[derive(Clone, Debug)]
enum Radiation {
    Convolution(ConvKernel),
    StateSpace(SsKernel),
}

/// A prepared simulation: model matrices, radiation kernels and excitation synthesised for
/// one wave input and time grid. [`Simulation::run`] takes `&self`, so one `Simulation` can
/// run many PTOs (in parallel) without recomputing anything.
#[derive(Clone, Debug)]
pub struct Simulation {
    n: usize,
    labels: Vec<String>,
    rotational: Vec<bool>,
    dt: f64,
    steps: usize,
    mass: DMatrix<f64>,
    stiffness: DMatrix<f64>,
    hydrostatic: DMatrix<f64>,
    a_inf: DMatrix<f64>,
    rad: Radiation,
    excitation: ExcitationSeries,
    points: Vec<FrequencyPoint>,
    avg_start_step: usize,
    record_every: usize,
    x0: Vec<f64>,
    v0: Vec<f64>,
    warnings: Vec<Warning>,
    memory_diagnostics: MemoryDiagnostics,
    window: f64,
    state_space: Option<StateSpaceRadiation>,
    omega_max: f64,
    /// `P_max` of [`wave_power_bound`] [W].
    wave_power_bound: f64,
    /// Transient allowance `T` of the divergence bound [s].
    divergence_offset: f64,
    /// First time of the position statistics [s].
    statistics_from: f64,
}

fn check_matrix(name: &str, m: &DMatrix<f64>, n: usize) -> Result<(), TimeError> {
    if m.nrows() != n || m.ncols() != n {
        return Err(TimeError::Invalid(format!(
            "{name} is {}×{} for {n} DOFs",
            m.nrows(),
            m.ncols()
        )));
    }
    if m.iter().any(|x| !x.is_finite()) {
        return Err(TimeError::Invalid(format!("{name} has non-finite entries")));
    }
    Ok(())
}

fn check_vec(name: &str, v: &Option<Vec<f64>>, n: usize) -> Result<Vec<f64>, TimeError> {
    match v {
        None => Ok(vec![0.0; n]),
        Some(v) => {
            if v.len() != n {
                return Err(TimeError::Invalid(format!(
                    "{name} has {} entries for {n} DOFs",
                    v.len()
                )));
            }
            for (i, &x) in v.iter().enumerate() {
                if !x.is_finite() {
                    return Err(TimeError::out_of_range(
                        &format!("{name}[{i}]"),
                        x,
                        "a finite number",
                    ));
                }
            }
            Ok(v.clone())
        }
    }
}

impl Simulation {
    /// Prepare a run: compute the memory functions of `hydro` (with `config.memory`), then
    /// as [`Simulation::with_memory`].
    pub fn new(
        hydro: &dyn Hydrodynamics,
        wave: &WaveInput,
        config: &SimulationConfig,
    ) -> Result<Self, TimeError> {
        let memory = MemoryFunctions::compute(hydro, &config.memory)?;
        Self::with_memory(hydro, &memory, wave, config)
    }

    /// Prepare a run with precomputed memory functions (reuse them across wave inputs).
    ///
    /// Errors: `dt ≤ 0` or not finite; `duration` not positive; a duration shorter than the
    /// memory window; `dt` too coarse for the shortest wave period present (`ω_max dt > 1`,
    /// fewer than 2π steps per period — refused; `ω_max dt > 0.5` gives a warning);
    /// NaN anywhere in the input; mismatched sizes.
    pub fn with_memory(
        hydro: &dyn Hydrodynamics,
        memory: &MemoryFunctions,
        wave: &WaveInput,
        config: &SimulationConfig,
    ) -> Result<Self, TimeError> {
        let n = hydro.n_dofs();
        if memory.n() != n {
            return Err(TimeError::Invalid(format!(
                "memory functions are for {} DOFs, the model has {n}",
                memory.n()
            )));
        }
        let dt = positive("dt", config.dt)?;
        let duration = positive("duration", config.duration)?;
        if config.record_every == 0 {
            return Err(TimeError::out_of_range("record_every", 0, "an integer ≥ 1"));
        }
        wave.validate()?;
        let mut warnings: Vec<Warning> = memory.warnings().to_vec();
        let steps_f = duration / dt;
        if steps_f > 5.0e8 {
            return Err(TimeError::out_of_range(
                "duration / dt",
                steps_f,
                "at most 5·10⁸ steps",
            ));
        }
        let steps = steps_f.round().max(1.0) as usize;
        crate::output::check_run_memory(steps, n, config.record_every)?;
        if (steps as f64 * dt - duration).abs() > 1e-9 * duration {
            warnings.push(Warning::new(
                WarningKind::DurationRounded,
                format!(
                    "duration {duration} s is not a whole number of steps of {dt} s; running {steps} \
                     steps ({} s)",
                    steps as f64 * dt
                ),
            ));
        }
        let duration = steps as f64 * dt;
        let omega_max = wave.omega_max();
        if omega_max * dt > 1.0 {
            return Err(TimeError::out_of_range(
                "dt",
                dt,
                &format!(
                    "≤ {:.4} s: the shortest wave period present is {:.3} s (ω = {:.4} rad/s) and \
                     at least 2π steps per period are needed (ω dt ≤ 1; ω dt ≤ 0.5 recommended)",
                    1.0 / omega_max,
                    std::f64::consts::TAU / omega_max,
                    omega_max
                ),
            ));
        }
        if omega_max * dt > 0.5 {
            warnings.push(Warning::new(
                WarningKind::CoarseStep,
                format!(
                    "dt = {dt} s gives only {:.1} steps per shortest wave period ({:.3} s); \
                     ≥ 12.6 steps (ω dt ≤ 0.5) are recommended for 4th-order accuracy",
                    std::f64::consts::TAU / (omega_max * dt),
                    std::f64::consts::TAU / omega_max
                ),
            ));
        }
        let x0 = check_vec("initial_position", &config.initial_position, n)?;
        let v0 = check_vec("initial_velocity", &config.initial_velocity, n)?;
        if let Some(r) = config.ramp {
            if !(r.is_finite() && r >= 0.0) {
                return Err(TimeError::out_of_range("ramp", r, "a finite number ≥ 0 s"));
            }
        }
        let statistics_from = config.statistics_from;
        if !(statistics_from.is_finite() && statistics_from >= 0.0) {
            return Err(TimeError::out_of_range(
                "statistics_from",
                statistics_from,
                "a finite number ≥ 0 s",
            ));
        }
        let mut mass = hydro.mass();
        check_matrix("mass", &mass, n)?;
        if let Some(extra) = &config.additional_mass {
            check_matrix("additional_mass", extra, n)?;
            mass += extra;
        }
        let hydrostatic = hydro.hydrostatic_stiffness();
        check_matrix("hydrostatic stiffness", &hydrostatic, n)?;
        let mut stiffness = hydrostatic.clone();
        if let Some(extra) = &config.additional_stiffness {
            check_matrix("additional_stiffness", extra, n)?;
            stiffness += extra;
        }
        let a_inf = memory.added_mass_infinite().clone();
        let diag = memory.diagnostics().clone();

        // Radiation kernel.
        let suggested = diag.suggested_window;
        let window = match config.memory_window {
            Some(w) => {
                positive("memory window", w)?;
                if w < suggested {
                    warnings.push(Warning::new(
                        WarningKind::WindowShort,
                        format!(
                            "memory window {w} s is shorter than the suggested {suggested} s (the \
                             memory function decays in {:.1} s); truncating there changes B(ω) and \
                             ω(A − A(∞)) by up to ∫_T^∞|g| — see the reconstruction diagnostics",
                            diag.decay_time
                        ),
                    ));
                }
                w
            }
            None => suggested,
        };
        let (rad, state_space) = match config.radiation {
            RadiationMethod::Convolution => {
                if duration < window {
                    return Err(TimeError::out_of_range(
                        "duration",
                        duration,
                        &format!("≥ the memory window {window} s"),
                    ));
                }
                let nw_f = (window / dt).round().max(1.0);
                check_convolution_cost(steps, nw_f, memory.active_pairs().len(), n, dt)?;
                let nw = nw_f as usize;
                let mut s = Vec::with_capacity(3 * (nw + 1));
                for k in 0..=nw {
                    for c in [0.0, 0.5, 1.0] {
                        s.push((k as f64 + c) * dt);
                    }
                }
                let g = memory.eval(&s);
                let pairs = memory.active_pairs().to_vec();
                let w: Vec<Vec<f64>> = pairs
                    .iter()
                    .map(|&(i, j)| {
                        (0..2 * (nw + 1))
                            .map(|q| {
                                let (c, k) = (1 + q / (nw + 1), q % (nw + 1));
                                let tw = if k == 0 || k == nw { 0.5 } else { 1.0 };
                                dt * tw * g[3 * k + c][(i, j)]
                            })
                            .collect()
                    })
                    .collect();
                let ends = pairs
                    .iter()
                    .map(|&(i, j)| {
                        [
                            g[0][(i, j)],
                            g[2][(i, j)],
                            g[3 * nw][(i, j)],
                            g[3 * nw + 2][(i, j)],
                        ]
                        .map(|x| 0.5 * dt * x)
                    })
                    .collect();
                let gd = memory.eval_derivative(&[0.0, 0.5 * dt, dt]);
                let g2 = memory.second_derivative_at_zero();
                let mut corr: [Vec<f64>; 3] =
                    [vec![0.0; n * n], vec![0.0; n * n], vec![0.0; n * n]];
                for (c, cc) in corr.iter_mut().enumerate() {
                    let tau = 0.5 * c as f64 * dt;
                    for i in 0..n {
                        for j in 0..n {
                            cc[i * n + j] =
                                dt * dt / 12.0 * gd[c][(i, j)] + tau * tau * tau / 6.0 * g2[(i, j)];
                        }
                    }
                }
                let g0m = &g[0];
                let g0 = (0..n * n).map(|q| g0m[(q / n, q % n)]).collect();
                (
                    Radiation::Convolution(ConvKernel {
                        nw,
                        pairs,
                        w,
                        ends,
                        corr,
                        g0,
                    }),
                    None,
                )
            }
            RadiationMethod::StateSpace => {
                let ss = StateSpaceRadiation::fit(memory, &config.state_space)?;
                warnings.extend(ss.warnings.iter().cloned());
                if !ss.stable {
                    return Err(TimeError::Fit(
                        "the fitted model has an unstable pole".into(),
                    ));
                }
                if ss.max_pole * dt > 2.5 {
                    return Err(TimeError::out_of_range(
                        "dt",
                        dt,
                        &format!(
                            "≤ {:.4} s for the state-space radiation model (fastest pole |p| = {:.3} \
                             1/s; RK4 needs |p| dt < 2.78)",
                            2.5 / ss.max_pole,
                            ss.max_pole
                        ),
                    ));
                }
                let mut blocks = Vec::new();
                let mut off = 0;
                for (input, output, pole) in ss.blocks() {
                    let o = match pole {
                        Pole::Real { .. } => 1,
                        Pole::Pair { .. } => 2,
                    };
                    blocks.push((input, output, pole, off));
                    off += o;
                }
                let mut c_out = vec![0.0; n * off];
                for &(_, out, pole, o) in &blocks {
                    match pole {
                        Pole::Real { r, .. } => c_out[out * off + o] = r,
                        Pole::Pair { cr, ci, .. } => {
                            c_out[out * off + o] = cr;
                            c_out[out * off + o + 1] = ci;
                        }
                    }
                }
                (
                    Radiation::StateSpace(SsKernel {
                        blocks,
                        order: off,
                        c_out,
                    }),
                    Some(ss),
                )
            }
        };

        // Excitation.
        let forces = component_forces(hydro, wave);
        for (i, f) in forces.iter().enumerate() {
            if f.len() != n || f.iter().any(|x| !(x.re.is_finite() && x.im.is_finite())) {
                return Err(TimeError::Invalid(format!(
                    "excitation of component {i} is not a finite vector of length {n}"
                )));
            }
        }
        let omegas = wave.components().map_or(Vec::new(), |c| c.omega.clone());
        let excitation = match wave {
            WaveInput::Record(r) => ExcitationSeries::from_record(n, r, dt, steps, config.ramp)?,
            _ => ExcitationSeries::new(n, &forces, &omegas, dt, steps, config.ramp),
        };
        let points: Vec<FrequencyPoint> = omegas
            .iter()
            .zip(&forces)
            .map(|(&w, f)| FrequencyPoint::new(hydro, w, f.clone()))
            .collect();

        // Averaging window.
        let avg_start = match config.averaging {
            Averaging::From(t0) => {
                if !(t0.is_finite() && t0 >= 0.0 && t0 < duration) {
                    return Err(TimeError::out_of_range(
                        "averaging start",
                        t0,
                        &format!("0 ≤ t < duration = {duration} s"),
                    ));
                }
                t0
            }
            Averaging::Auto | Averaging::WholePeriodsAfter(_) => {
                let t_min = match config.averaging {
                    Averaging::WholePeriodsAfter(t0) => {
                        if !(t0.is_finite() && t0 >= 0.0 && t0 < duration) {
                            return Err(TimeError::out_of_range(
                                "averaging start",
                                t0,
                                &format!("0 ≤ t < duration = {duration} s"),
                            ));
                        }
                        t0
                    }
                    // Skip the ramp and the start-up transient: the longer of one memory
                    // window and a quarter of the run (at most 300 s).
                    _ => (config.ramp.unwrap_or(0.0) + window.max((0.25 * duration).min(300.0)))
                        .min(0.5 * duration),
                };
                let repeat = if omegas.len() == 1 {
                    Some(std::f64::consts::TAU / omegas[0])
                } else if omegas.len() > 1 {
                    let d0 = omegas[1] - omegas[0];
                    let equal = d0 > 0.0
                        && omegas
                            .windows(2)
                            .all(|w| ((w[1] - w[0]) - d0).abs() <= 1e-9 * d0.abs().max(1e-300));
                    if equal {
                        Some(std::f64::consts::TAU / d0)
                    } else {
                        None
                    }
                } else {
                    None
                };
                match repeat {
                    Some(tp) => {
                        let k = ((duration - t_min) / tp).floor();
                        if k >= 1.0 {
                            duration - k * tp
                        } else {
                            if omegas.len() > 1 {
                                warnings.push(Warning::new(
                                    WarningKind::AveragingWindow,
                                    format!(
                                        "the averaging window {:.1} s is shorter than the repeat \
                                         period 2π/Δω = {tp:.1} s of the components: means carry a \
                                         sampling error (run longer for an exact comparison with \
                                         (3.63))",
                                        duration - t_min
                                    ),
                                ));
                            }
                            t_min
                        }
                    }
                    None => t_min,
                }
            }
        };
        let avg_start_step = ((avg_start / dt).round() as usize).min(steps - 1);

        let wave_power_bound = wave_power_bound(&points);
        let omega_min = omegas.iter().copied().fold(f64::INFINITY, f64::min);
        let divergence_offset = window
            + if omega_min.is_finite() {
                std::f64::consts::TAU / omega_min
            } else {
                0.0
            };

        let labels = hydro.dof_labels();
        let rotational = hydro.dofs().iter().map(|d| d.mode.is_rotation()).collect();
        Ok(Simulation {
            n,
            labels,
            rotational,
            dt,
            steps,
            mass,
            stiffness,
            hydrostatic,
            a_inf,
            rad,
            excitation,
            points,
            avg_start_step,
            record_every: config.record_every,
            x0,
            v0,
            warnings,
            memory_diagnostics: diag,
            window,
            state_space,
            omega_max,
            wave_power_bound,
            divergence_offset,
            statistics_from,
        })
    }

    /// Upper bound `P_max` [W] of the mean power the waves can deliver to the bodies
    /// ([`wave_power_bound`]; used by the divergence detection).
    pub fn wave_power_bound(&self) -> f64 {
        self.wave_power_bound
    }

    /// Warnings of the set-up.
    pub fn warnings(&self) -> &[Warning] {
        &self.warnings
    }

    /// Number of steps.
    pub fn steps(&self) -> usize {
        self.steps
    }

    /// Time step [s].
    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// Convolution window [s] (the suggested one when not set).
    pub fn memory_window(&self) -> f64 {
        self.window
    }

    /// Diagnostics of the memory functions used.
    pub fn memory_diagnostics(&self) -> &MemoryDiagnostics {
        &self.memory_diagnostics
    }

    /// The state-space fit, when that radiation method was chosen.
    pub fn state_space(&self) -> Option<&StateSpaceRadiation> {
        self.state_space.as_ref()
    }

    /// Highest wave frequency present [rad/s].
    pub fn omega_max(&self) -> f64 {
        self.omega_max
    }

    /// Start of the averaging window [s].
    pub fn averaging_start(&self) -> f64 {
        self.avg_start_step as f64 * self.dt
    }

    /// Frequency-domain power (3.30)/(3.63) of the wave components for the linear PTO
    /// `(c, k)` with this run's mass and stiffness [W].
    pub fn frequency_domain_power(
        &self,
        c: &DMatrix<f64>,
        k: &DMatrix<f64>,
    ) -> Result<f64, TimeError> {
        check_matrix("PTO damping", c, self.n)?;
        check_matrix("PTO stiffness", k, self.n)?;
        frequency_domain_power(&self.points, &self.mass, &self.stiffness, c, k)
    }

    /// Run with the PTO `pto`.
    pub fn run(&self, pto: &dyn Pto) -> Result<SimulationResult, TimeError> {
        let mut r = Runner::new(self, pto)?;
        r.run()
    }
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum Contact {
    Free,
    Slip(f64),
    Stick,
}

struct Coul {
    d: Vec<f64>,
    r: f64,
    md: Vec<f64>,
    dmd: f64,
}

const MAX_EVENTS: usize = 16;

/// Tolerance of a located stop, as a fraction of the time step (module docs, "Event
/// location"): the state error it leaves is second order in it.
const STOP_TOLERANCE: f64 = 1e-6;

struct Runner<'a> {
    sim: &'a Simulation,
    pto: &'a dyn Pto,
    n: usize,
    m: usize,
    len: usize,
    minv: Vec<f64>,
    kh: Vec<f64>,
    khyd: Vec<f64>,
    ainf: Vec<f64>,
    mcorr: Vec<f64>,
    /// `M + A(∞)` (+ the PTO's added mass), row-major, for the divergence check.
    meff: Vec<f64>,
    /// Restoring matrix of the divergence check (hydrostatic + extra + linear PTO spring).
    kdiv: Vec<f64>,
    /// Antisymmetric parts `½(X − Xᵀ)` of `M + A(∞) + M_PTO` and of `K` (row-major), for the
    /// non-reciprocal work of the energy audit; `None` when both are symmetric.
    anti: Option<(Vec<f64>, Vec<f64>)>,
    coul: Option<Coul>,
    hist: Vec<Vec<f64>>,
    hpos: usize,
    htab: [Vec<f64>; 3],
    /// The history dot products at `τ = h` of the previous step (per DOF, without the end
    /// correction): the start of this step's history at `τ = 0`.
    hprev: Vec<f64>,
    /// The velocities leaving the window this step, `ξ'_{n−N−1}`.
    vold: Vec<f64>,
    x_n: Vec<f64>,
    step: usize,
    fe: Vec<f64>,
    mem: Vec<f64>,
    fs: Vec<f64>,
    f: Vec<f64>,
    a: Vec<f64>,
    fc: Vec<f64>,
    // Results of the last derivative evaluation.
    lambda: f64,
    phi: f64,
    p_abs: f64,
    p_pto: f64,
    k: [Vec<f64>; 4],
    yt: Vec<f64>,
    bufs: [Vec<f64>; 4],
    /// The stages of the last full RK4 sub-step (its dense output, module docs).
    kd: [Vec<f64>; 4],
    /// Right-hand-side evaluations so far ([`SimulationResult::rhs_evaluations`]).
    rhs_calls: u64,
    /// Evaluations of the forces only, for an event function
    /// ([`SimulationResult::event_force_evaluations`]).
    event_rhs_calls: u64,
    events: usize,
    event_log: Vec<Event>,
    event_warned: bool,
    warnings: Vec<Warning>,
}

impl<'a> Runner<'a> {
    fn new(sim: &'a Simulation, pto: &'a dyn Pto) -> Result<Self, TimeError> {
        let n = sim.n;
        if pto.n_dofs() != n {
            return Err(TimeError::Invalid(format!(
                "the PTO is for {} DOFs, the model has {n}",
                pto.n_dofs()
            )));
        }
        let m = pto.n_states();
        let z0 = pto.initial_state();
        if z0.len() != m {
            return Err(TimeError::Invalid(format!(
                "the PTO declares {m} states but its initial state has {}",
                z0.len()
            )));
        }
        let r = match &sim.rad {
            Radiation::Convolution(_) => 0,
            Radiation::StateSpace(s) => s.order,
        };
        // Energy integrators (module docs, "Bookkeeping"): non-reciprocal work, excitation
        // work, radiation memory work, absorbed energy, PTO work, time held.
        let len = 2 * n + m + r + 6;
        let mut meff = &sim.mass + &sim.a_inf;
        if let Some(extra) = pto.added_mass() {
            check_matrix("PTO added mass", &extra, n)?;
            meff += extra;
        }
        let flat = |m: &DMatrix<f64>| (0..n * n).map(|q| m[(q / n, q % n)]).collect::<Vec<_>>();
        let meff_flat = flat(&meff);
        let mut kdiv = flat(&sim.stiffness);
        if let Some((_, kp)) = pto.linear_coefficients() {
            check_matrix("PTO stiffness", &kp, n)?;
            for q in 0..n * n {
                kdiv[q] += kp[(q / n, q % n)];
            }
        }
        let mut mcorr = vec![0.0; n * n];
        if let Radiation::Convolution(c) = &sim.rad {
            for q in 0..n * n {
                mcorr[q] = sim.dt * sim.dt / 12.0 * c.g0[q];
                meff[(q / n, q % n)] -= mcorr[q];
            }
        }
        let inv = meff
            .clone()
            .try_inverse()
            .ok_or_else(|| TimeError::Invalid("the mass matrix M + A(∞) is singular".into()))?;
        if inv.iter().any(|x| !x.is_finite()) {
            return Err(TimeError::Invalid(
                "the mass matrix M + A(∞) is singular".into(),
            ));
        }
        let minv = flat(&inv);
        let kh_flat = flat(&sim.stiffness);
        let antisym = |a: &[f64]| -> Vec<f64> {
            (0..n * n)
                .map(|q| 0.5 * (a[q] - a[(q % n) * n + q / n]))
                .collect()
        };
        let (am, ak) = (antisym(&meff_flat), antisym(&kh_flat));
        let anti = (am.iter().chain(&ak).any(|&x| x != 0.0)).then_some((am, ak));
        let coul = match pto.coulomb() {
            None => None,
            Some(e) => {
                e.validate(n)?;
                let md: Vec<f64> = (0..n)
                    .map(|i| (0..n).map(|j| minv[i * n + j] * e.direction[j]).sum())
                    .collect();
                let dmd: f64 = (0..n).map(|i| e.direction[i] * md[i]).sum();
                if dmd.is_nan() || dmd <= 0.0 {
                    return Err(TimeError::Invalid(
                        "the Coulomb direction has no positive effective inertia".into(),
                    ));
                }
                Some(Coul {
                    d: e.direction,
                    r: e.release_factor,
                    md,
                    dmd,
                })
            }
        };
        let nw = match &sim.rad {
            Radiation::Convolution(c) => c.nw,
            Radiation::StateSpace(_) => 0,
        };
        let mut warnings = Vec::new();
        if let Some((_, kp)) = pto.linear_coefficients() {
            // Highest undamped natural frequency with the PTO spring, vs dt.
            let kt = &sim.stiffness + &kp;
            let a = &inv * kt;
            let wmax = a
                .complex_eigenvalues()
                .iter()
                .map(|z| z.norm().sqrt())
                .fold(0.0, f64::max);
            if wmax * sim.dt > 0.5 {
                warnings.push(Warning::new(
                    WarningKind::CoarseStep,
                    format!(
                        "dt = {} s gives only {:.1} steps per natural period ({:.3} s) of the body \
                         with its PTO spring",
                        sim.dt,
                        std::f64::consts::TAU / (wmax * sim.dt),
                        std::f64::consts::TAU / wmax
                    ),
                ));
            }
        }
        Ok(Runner {
            sim,
            pto,
            n,
            m,
            len,
            minv,
            kh: flat(&sim.stiffness),
            khyd: flat(&sim.hydrostatic),
            ainf: flat(&sim.a_inf),
            mcorr,
            anti,
            meff: meff_flat,
            kdiv,
            coul,
            hist: vec![vec![0.0; 2 * (nw + 1)]; n],
            hpos: 0,
            htab: [vec![0.0; n], vec![0.0; n], vec![0.0; n]],
            hprev: vec![0.0; n],
            vold: vec![0.0; n],
            x_n: vec![0.0; n],
            step: 0,
            fe: vec![0.0; n],
            mem: vec![0.0; n],
            fs: vec![0.0; n],
            f: vec![0.0; n],
            a: vec![0.0; n],
            fc: vec![0.0; n],
            lambda: 0.0,
            phi: 0.0,
            p_abs: 0.0,
            p_pto: 0.0,
            k: [
                vec![0.0; len],
                vec![0.0; len],
                vec![0.0; len],
                vec![0.0; len],
            ],
            yt: vec![0.0; len],
            bufs: [
                vec![0.0; len],
                vec![0.0; len],
                vec![0.0; len],
                vec![0.0; len],
            ],
            kd: [
                vec![0.0; len],
                vec![0.0; len],
                vec![0.0; len],
                vec![0.0; len],
            ],
            rhs_calls: 0,
            event_rhs_calls: 0,
            events: 0,
            event_log: Vec::new(),
            event_warned: false,
            warnings,
        })
    }

    /// Push ξ'_n into the history and compute H_n at τ = 0, h/2, h.
    fn begin_step(&mut self, y: &[f64]) {
        let n = self.n;
        self.x_n.copy_from_slice(&y[..n]);
        let Radiation::Convolution(c) = &self.sim.rad else {
            return;
        };
        let len = c.nw + 1;
        // Double-length ring buffer: the window is always hist[pos .. pos + len].
        self.hpos = if self.hpos == 0 {
            len - 1
        } else {
            self.hpos - 1
        };
        for j in 0..n {
            let v = y[n + j];
            // The slot now reused holds the velocity leaving the window, ξ'_{n−N−1}.
            self.vold[j] = self.hist[j][self.hpos];
            self.hist[j][self.hpos] = v;
            self.hist[j][self.hpos + len] = v;
        }
        for t in self.htab.iter_mut() {
            t.iter_mut().for_each(|x| *x = 0.0);
        }
        // H(0) of this step is H(h) of the last one plus the end terms (module docs):
        // Σ_k h w_k g(kh) ξ'_{n−k} − Σ_k h w_k g((k+1)h) ξ'_{n−1−k}
        //   = (h/2)[g(0) ξ'_n + g(h) ξ'_{n−1} − g(Nh) ξ'_{n−N} − g((N+1)h) ξ'_{n−N−1}].
        let nw = c.nw;
        for (p, &(i, j)) in c.pairs.iter().enumerate() {
            let w = &c.w[p];
            let e = &c.ends[p];
            let hj = &self.hist[j][self.hpos..self.hpos + len];
            self.htab[0][i] += e[0] * hj[0] + e[1] * hj[1] - e[2] * hj[nw] - e[3] * self.vold[j];
            if i == j {
                let (a1, a2) = dot2(w, hj);
                self.htab[1][i] += a1;
                self.htab[2][i] += a2;
            } else {
                let hi = &self.hist[i][self.hpos..self.hpos + len];
                // One pass over the kernel for both histories (the same sums as two
                // `dot2` calls, the kernel loaded once).
                let ((a1, a2), (b1, b2)) = dot2x2(w, hj, hi);
                self.htab[1][i] += a1;
                self.htab[2][i] += a2;
                self.htab[0][j] +=
                    e[0] * hi[0] + e[1] * hi[1] - e[2] * hi[nw] - e[3] * self.vold[i];
                self.htab[1][j] += b1;
                self.htab[2][j] += b2;
            }
        }
        for i in 0..n {
            self.htab[0][i] += self.hprev[i];
            self.hprev[i] = self.htab[2][i];
        }
        for (cc, tab) in c.corr.iter().zip(self.htab.iter_mut()) {
            for i in 0..n {
                let mut s = 0.0;
                for j in 0..n {
                    s += cc[i * n + j] * y[n + j];
                }
                tab[i] += s;
            }
        }
    }

    /// The forces of the right-hand side at `t_n + tau` (excitation, memory force without
    /// the mass correction, smooth PTO force, Coulomb level and, in stick, the holding
    /// force): all an event function needs. Returns whether a single DOF is held.
    fn forces(&mut self, tau: f64, y: &[f64], mode: Contact) -> bool {
        let n = self.n;
        let m = self.m;
        let sim = self.sim;
        let h = sim.dt;
        let t = self.step as f64 * h + tau;
        let x = &y[..n];
        let v = &y[n..2 * n];
        let z = &y[2 * n..2 * n + m];
        sim.excitation.at(self.step, tau, &mut self.fe);
        match &sim.rad {
            Radiation::Convolution(c) => {
                let th = tau / h;
                let l0 = 2.0 * (th - 0.5) * (th - 1.0);
                let lh = -4.0 * th * (th - 1.0);
                let l1 = 2.0 * th * (th - 0.5);
                for i in 0..n {
                    let mut s = l0 * self.htab[0][i] + lh * self.htab[1][i] + l1 * self.htab[2][i];
                    for j in 0..n {
                        s += c.g0[i * n + j] * (x[j] - self.x_n[j]);
                    }
                    self.mem[i] = s;
                }
            }
            Radiation::StateSpace(s) => {
                // mem = C ζ (dense n × r output matrix; sums in registers).
                let r = s.order;
                let zeta = &y[2 * n + m..2 * n + m + r];
                for i in 0..n {
                    let row = &s.c_out[i * r..(i + 1) * r];
                    let mut acc = 0.0;
                    for (cq, zq) in row.iter().zip(zeta) {
                        acc += cq * zq;
                    }
                    self.mem[i] = acc;
                }
            }
        }
        self.pto.smooth_force(t, x, v, z, &mut self.fs);
        for i in 0..n {
            let mut s = self.fe[i] - self.mem[i] + self.fs[i];
            for j in 0..n {
                s -= self.kh[i * n + j] * x[j];
            }
            self.f[i] = s;
        }
        let mut stick_one = false;
        if self.coul.is_none() || mode == Contact::Free {
            for q in 0..n {
                self.fc[q] = 0.0;
            }
        }
        if let Some(c) = &self.coul {
            self.phi = self.pto.coulomb_level(t, z).max(0.0);
            match mode {
                Contact::Free => {}
                Contact::Slip(s) => {
                    for i in 0..n {
                        self.fc[i] = -s * self.phi * c.d[i];
                        self.f[i] += self.fc[i];
                    }
                }
                Contact::Stick => {
                    if n == 1 {
                        self.lambda = -self.f[0] / c.d[0];
                        stick_one = true;
                    } else {
                        let mut dmf = 0.0;
                        for i in 0..n {
                            let mut s = 0.0;
                            for j in 0..n {
                                s += self.minv[i * n + j] * self.f[j];
                            }
                            dmf += c.d[i] * s;
                        }
                        self.lambda = -dmf / c.dmd;
                    }
                    for i in 0..n {
                        self.fc[i] = self.lambda * c.d[i];
                        self.f[i] += self.fc[i];
                    }
                }
            }
        }
        stick_one
    }

    /// Right-hand side at `t_n + tau`; also sets the auxiliary quantities.
    fn deriv(&mut self, tau: f64, y: &[f64], mode: Contact, dy: &mut [f64]) {
        self.rhs_calls += 1;
        let stick_one = self.forces(tau, y, mode);
        let n = self.n;
        let m = self.m;
        let sim = self.sim;
        let h = sim.dt;
        let t = self.step as f64 * h + tau;
        let x = &y[..n];
        let v = &y[n..2 * n];
        let z = &y[2 * n..2 * n + m];
        if stick_one {
            self.a[0] = 0.0;
        } else {
            for i in 0..n {
                let mut s = 0.0;
                for j in 0..n {
                    s += self.minv[i * n + j] * self.f[j];
                }
                self.a[i] = s;
            }
        }
        // A plain loop: for the typical n of 1–12, memcpy calls cost more than the copy.
        #[allow(clippy::manual_memcpy)]
        for i in 0..n {
            dy[i] = v[i];
            dy[n + i] = self.a[i];
        }
        self.pto
            .state_derivative(t, x, v, z, &mut dy[2 * n..2 * n + m]);
        if let Radiation::StateSpace(s) = &sim.rad {
            let zeta = &y[2 * n + m..2 * n + m + s.order];
            let dz = &mut dy[2 * n + m..2 * n + m + s.order];
            for &(input, _, pole, off) in &s.blocks {
                let u = v[input];
                match pole {
                    Pole::Real { p, .. } => dz[off] = p * zeta[off] + u,
                    Pole::Pair { alpha, beta, .. } => {
                        dz[off] = alpha * zeta[off] + beta * zeta[off + 1] + 2.0 * u;
                        dz[off + 1] = -beta * zeta[off] + alpha * zeta[off + 1];
                    }
                }
            }
        }
        // Memory force including the mass correction, and powers.
        let mut p_pto = 0.0;
        let mut p_abs = 0.0;
        let mut p_exc = 0.0;
        let mut p_rad = 0.0;
        for i in 0..n {
            let mut mc = 0.0;
            let mut ia = 0.0;
            let mut kx = 0.0;
            for j in 0..n {
                mc += self.mcorr[i * n + j] * self.a[j];
                ia += self.ainf[i * n + j] * self.a[j];
                kx += self.khyd[i * n + j] * x[j];
            }
            self.mem[i] -= mc;
            p_pto -= (self.fs[i] + self.fc[i]) * v[i];
            p_abs += (self.fe[i] - self.mem[i] - ia - kx) * v[i];
            p_exc += self.fe[i] * v[i];
            p_rad += self.mem[i] * v[i];
        }
        self.p_pto = p_pto;
        self.p_abs = p_abs;
        let l = self.len;
        dy[l - 6] = match &self.anti {
            None => 0.0,
            Some((am, ak)) => {
                let mut p = 0.0;
                for i in 0..n {
                    for j in 0..n {
                        p += v[i] * (am[i * n + j] * self.a[j] + ak[i * n + j] * x[j]);
                    }
                }
                p
            }
        };
        dy[l - 5] = p_exc;
        dy[l - 4] = p_rad;
        dy[l - 3] = p_abs;
        dy[l - 2] = p_pto;
        dy[l - 1] = if mode == Contact::Stick { 1.0 } else { 0.0 };
    }

    /// One RK4 step of length `sigma` from `(tau, y0)` into `out`; `k1_ready` when `self.k[0]`
    /// already holds the derivative at `(tau, y0)` (and, for a full sub-step, the holding
    /// force of the last derivative evaluation is that at `(tau, y0)`). Returns the event
    /// function of `mode` at the start (meaningful only when that derivative was the last
    /// evaluated) and its minimum over the midpoint stages (for detection).
    fn rk4(
        &mut self,
        tau: f64,
        sigma: f64,
        y0: &[f64],
        mode: Contact,
        k1_ready: bool,
        out: &mut [f64],
    ) -> (f64, f64) {
        let mut k = std::mem::take(&mut self.k);
        let mut yt = std::mem::take(&mut self.yt);
        let mut mid_event = f64::INFINITY;
        if !k1_ready {
            self.deriv(tau, y0, mode, &mut k[0]);
        }
        let start_event = self.event_value(y0, mode);
        let hs = 0.5 * sigma;
        for q in 0..self.len {
            yt[q] = y0[q] + hs * k[0][q];
        }
        self.deriv(tau + hs, &yt, mode, &mut k[1]);
        mid_event = mid_event.min(self.event_value(&yt, mode));
        for q in 0..self.len {
            yt[q] = y0[q] + hs * k[1][q];
        }
        self.deriv(tau + hs, &yt, mode, &mut k[2]);
        mid_event = mid_event.min(self.event_value(&yt, mode));
        for q in 0..self.len {
            yt[q] = y0[q] + sigma * k[2][q];
        }
        self.deriv(tau + sigma, &yt, mode, &mut k[3]);
        let s6 = sigma / 6.0;
        for q in 0..self.len {
            out[q] = y0[q] + s6 * (k[0][q] + 2.0 * (k[1][q] + k[2][q]) + k[3][q]);
        }
        self.k = k;
        self.yt = yt;
        (start_event, mid_event)
    }

    /// Event function of `mode` at the state `y` (positive: no event). For stick it uses the
    /// holding force of the last derivative evaluation (which must be at `y`).
    fn event_value(&self, y: &[f64], mode: Contact) -> f64 {
        match (mode, &self.coul) {
            (Contact::Slip(s), Some(c)) => {
                s * (0..self.n).map(|i| c.d[i] * y[self.n + i]).sum::<f64>()
            }
            (Contact::Stick, Some(c)) => c.r * self.phi - self.lambda.abs(),
            _ => f64::INFINITY,
        }
    }

    /// Event function at the end state `y` of a trial (evaluates the holding force for stick).
    fn event_at(&mut self, tau: f64, y: &[f64], mode: Contact) -> f64 {
        if mode == Contact::Stick {
            self.event_rhs_calls += 1;
            self.forces(tau, y, mode);
        }
        self.event_value(y, mode)
    }

    /// Set the stroke velocity to exactly zero (M_eff-orthogonal projection for n > 1).
    fn zero_stroke(&self, y: &mut [f64]) {
        let n = self.n;
        let c = self.coul.as_ref().expect("Coulomb element");
        if n == 1 {
            y[1] = 0.0;
        } else {
            let u: f64 = (0..n).map(|i| c.d[i] * y[n + i]).sum();
            let f = u / c.dmd;
            for i in 0..n {
                y[n + i] -= f * c.md[i];
            }
        }
    }

    /// Mode after the stroke has stopped (or at t = 0 with zero stroke velocity).
    fn mode_after_stop(&mut self, tau: f64, y: &[f64]) -> Contact {
        self.event_rhs_calls += 1;
        self.forces(tau, y, Contact::Stick);
        let c = self.coul.as_ref().expect("Coulomb element");
        if self.lambda.abs() <= c.r * self.phi {
            Contact::Stick
        } else {
            Contact::Slip(if self.lambda < 0.0 { 1.0 } else { -1.0 })
        }
    }

    /// The dense output of the last full RK4 sub-step (stages in `self.kd`) from `y0` over
    /// `sigma`, at the fraction `theta` of it, into `out` (module docs, "Event location").
    fn dense(&self, sigma: f64, theta: f64, y0: &[f64], out: &mut [f64]) {
        let (b1, b2, b4) = dense_weights(theta);
        let [k1, k2, k3, k4] = &self.kd;
        for q in 0..self.len {
            out[q] = y0[q] + sigma * (b1 * k1[q] + b2 * (k2[q] + k3[q]) + b4 * k4[q]);
        }
    }

    /// Locate the first zero of the event function of `mode` in `(0, θ_hi]` of the sub-step
    /// `(τ, σ)` from `ystart` (module docs, "Event location"): `f_lo > 0` is its value at the
    /// start, `f_hi ≤ 0` at `θ_hi`, where the state is `yhi`. On return `yhi` holds the state
    /// of the accepted trial (the event function ≤ 0 there, at most the tolerance past the
    /// zero) and the returned value is its θ.
    #[allow(clippy::too_many_arguments)]
    fn locate(
        &mut self,
        tau: f64,
        sigma: f64,
        ystart: &[f64],
        mode: Contact,
        (mut th_lo, mut f_lo): (f64, f64),
        (mut th_hi, mut f_hi): (f64, f64),
        yhi: &mut [f64],
        ytry: &mut [f64],
    ) -> f64 {
        let h = self.sim.dt;
        let tol = 1e-10 * h / sigma;
        let tol_stop = STOP_TOLERANCE * h / sigma;
        // 1. The zero of the event function along the dense output: Illinois, stopped on
        //    the step in θ. For slip the event function is linear in the state, a cubic in
        //    θ; for stick each value needs one right-hand side at the interpolated state.
        let slip = match (mode, &self.coul) {
            (Contact::Slip(s), Some(c)) => {
                let n = self.n;
                let dot = |k: &[f64]| s * (0..n).map(|i| c.d[i] * k[n + i]).sum::<f64>();
                let [k1, k2, k3, k4] = &self.kd;
                Some([dot(k1), dot(k2) + dot(k3), dot(k4)])
            }
            _ => None,
        };
        let g_dense = |this: &mut Self, th: f64, ybuf: &mut [f64]| -> f64 {
            match slip {
                Some([c1, c23, c4]) => {
                    let (b1, b2, b4) = dense_weights(th);
                    f_lo + sigma * (b1 * c1 + b2 * c23 + b4 * c4)
                }
                None => {
                    this.dense(sigma, th, ystart, ybuf);
                    this.event_at(tau + th * sigma, ybuf, mode)
                }
            }
        };
        let (mut a_lo, mut ga_lo, mut a_hi, mut ga_hi) = (th_lo, f_lo, th_hi, f_hi);
        let mut guess = None;
        if th_hi < 1.0 {
            // The upper end was found by a half step: the dense output's value there.
            ga_hi = g_dense(self, a_hi, ytry);
        }
        if ga_lo > 0.0 && ga_hi <= 0.0 {
            let mut side = 0i32;
            let mut last: Option<(f64, f64)> = None;
            let mut slope = (ga_hi - ga_lo) / (a_hi - a_lo);
            let mut th = a_lo;
            for _ in 0..60 {
                let mut next = if ga_hi < 0.0 {
                    (a_lo * ga_hi - a_hi * ga_lo) / (ga_hi - ga_lo)
                } else {
                    a_hi
                };
                if !(next > a_lo && next <= a_hi) {
                    next = 0.5 * (a_lo + a_hi);
                }
                let step = (next - th).abs();
                th = next;
                let g = g_dense(self, th, ytry);
                if let Some((tp, gp)) = last {
                    if tp != th {
                        slope = (g - gp) / (th - tp);
                    }
                }
                last = Some((th, g));
                if g > 0.0 {
                    a_lo = th;
                    ga_lo = g;
                    if side == 1 {
                        ga_hi *= 0.5;
                    }
                    side = 1;
                } else {
                    a_hi = th;
                    ga_hi = g;
                    if side == -1 {
                        ga_lo *= 0.5;
                    }
                    side = -1;
                }
                if step <= tol.max(1e-9) || a_hi - a_lo <= tol || g == 0.0 {
                    break;
                }
            }
            if let Some([c1, c23, c4]) = slip {
                let (d1, d2, d4) = dense_weight_slopes(th);
                slope = sigma * (d1 * c1 + d2 * c23 + d4 * c4);
            }
            guess = Some((th, slope));
        }
        // 2. Exact trials (one RK4 step from the start of the sub-step each), Newton steps
        //    with the slope of the dense output (then the secant of the trials) aimed half
        //    the tolerance past the zero; stop on a trial past the zero by at most the
        //    tolerance, or a bracket narrower than it. The bracket is kept: a step that
        //    leaves it falls back to regula falsi.
        let (mut th, mut slope) = guess.unwrap_or_else(|| {
            let th = (th_lo * f_hi - th_hi * f_lo) / (f_hi - f_lo);
            (th, (f_hi - f_lo) / (th_hi - th_lo))
        });
        let mut last: Option<(f64, f64)> = None;
        for _ in 0..80 {
            if !(th > th_lo && th < th_hi) {
                th = if f_lo > 0.0 && f_hi < 0.0 {
                    (th_lo * f_hi - th_hi * f_lo) / (f_hi - f_lo)
                } else {
                    0.5 * (th_lo + th_hi)
                };
                if !(th > th_lo && th < th_hi) {
                    th = 0.5 * (th_lo + th_hi);
                }
            }
            self.rk4(tau, th * sigma, ystart, mode, true, ytry);
            let f = self.event_at(tau + th * sigma, ytry, mode);
            if let Some((tp, fp)) = last {
                if tp != th && f != fp {
                    slope = (f - fp) / (th - tp);
                }
            }
            last = Some((th, f));
            let newton = if slope < 0.0 && slope.is_finite() {
                Some(th - f / slope)
            } else {
                None
            };
            let past = f <= 0.0;
            if past {
                th_hi = th;
                f_hi = f;
                yhi.copy_from_slice(ytry);
            } else {
                th_lo = th;
                f_lo = f;
            }
            let dist = newton.map_or(f64::INFINITY, |r| (th - r).abs());
            // A stop may be accepted on either side of the zero: the stroke velocity is
            // then set to zero, so the error is second order in the distance (module docs).
            let done = match mode {
                Contact::Slip(_) => dist <= tol_stop,
                _ => past && dist <= tol,
            };
            if done {
                if !past {
                    yhi.copy_from_slice(ytry);
                }
                return th;
            }
            if th_hi - th_lo <= tol {
                break;
            }
            th = newton.map_or(f64::NAN, |r| r + 0.5 * tol);
        }
        th_hi
    }

    /// Advance from t_n to t_n + h (k[0] holds the derivative at the start).
    fn advance(&mut self, y: &mut Vec<f64>, mode: &mut Contact) {
        let h = self.sim.dt;
        let mut tau = 0.0;
        let mut first = true;
        let mut bufs = std::mem::take(&mut self.bufs);
        let [yend, ytry, yhi, _] = &mut bufs;
        let ystart = y;
        let mut n_events = 0;
        loop {
            let sigma = h - tau;
            if sigma <= 1e-12 * h {
                break;
            }
            let (f_lo, mid) = self.rk4(tau, sigma, ystart, *mode, first, yend);
            first = false;
            if *mode == Contact::Free || n_events >= MAX_EVENTS {
                if n_events >= MAX_EVENTS && !self.event_warned {
                    self.event_warned = true;
                    self.warnings.push(Warning::new(
                        WarningKind::EventLimit,
                        format!(
                            "more than {MAX_EVENTS} stick–slip events in the step at t = {:.3} s; \
                             the rest of the step was integrated without event detection",
                            self.step as f64 * h
                        ),
                    ));
                }
                std::mem::swap(ystart, yend);
                break;
            }
            // The stages of this sub-step: its dense output for the event location.
            for (d, k) in self.kd.iter_mut().zip(&self.k) {
                d.copy_from_slice(k);
            }
            // Detection at the end, or at the midpoint when the stages show an event.
            let f_end = self.event_at(tau + sigma, yend, *mode);
            let mut hi = None;
            if f_end <= 0.0 {
                yhi.copy_from_slice(yend);
                hi = Some((1.0, f_end));
            } else if mid <= 0.0 {
                // k[0] still holds the derivative at (τ, y_start).
                self.rk4(tau, 0.5 * sigma, ystart, *mode, true, ytry);
                let f_mid = self.event_at(tau + 0.5 * sigma, ytry, *mode);
                if f_mid <= 0.0 {
                    yhi.copy_from_slice(ytry);
                    hi = Some((0.5, f_mid));
                }
            }
            let Some(hi) = hi else {
                std::mem::swap(ystart, yend);
                break;
            };
            let th_hi = self.locate(tau, sigma, ystart, *mode, (0.0, f_lo), hi, yhi, ytry);
            n_events += 1;
            self.events += 1;
            tau += th_hi * sigma;
            std::mem::swap(ystart, yhi);
            let kind = match *mode {
                Contact::Slip(_) => {
                    self.zero_stroke(ystart);
                    *mode = self.mode_after_stop(tau, ystart);
                    if *mode == Contact::Stick {
                        EventKind::Stop
                    } else {
                        EventKind::Reversal
                    }
                }
                Contact::Stick => {
                    self.event_at(tau, ystart, Contact::Stick);
                    *mode = Contact::Slip(if self.lambda < 0.0 { 1.0 } else { -1.0 });
                    EventKind::Release
                }
                Contact::Free => unreachable!("no events without a Coulomb element"),
            };
            if self.event_log.len() < 1_000_000 {
                let c = self.coul.as_ref().expect("Coulomb element");
                let stroke = (0..self.n).map(|i| c.d[i] * ystart[i]).sum();
                self.event_log.push(Event {
                    time: self.step as f64 * h + tau,
                    kind,
                    stroke,
                    force: -self.lambda,
                    level: self.phi,
                });
            }
        }
        if *mode == Contact::Stick {
            self.zero_stroke(ystart);
        }
        self.bufs = bufs;
    }

    /// The bodies' energies of the energy audit (module docs, "Bookkeeping"): kinetic
    /// `½ ξ'ᵀ (M + A(∞) + M_PTO) ξ'` and potential `½ ξᵀ (K_h + K_extra) ξ` [J].
    fn body_energies(&self, y: &[f64]) -> (f64, f64) {
        let n = self.n;
        let (mut kin, mut pot) = (0.0, 0.0);
        for i in 0..n {
            for j in 0..n {
                kin += y[n + i] * self.meff[i * n + j] * y[n + j];
                pot += y[i] * self.kh[i * n + j] * y[j];
            }
        }
        (0.5 * kin, 0.5 * pot)
    }

    /// `½ ξ'ᵀ M_eff ξ' + ½ max(0, ξᵀ K ξ)` [J] (module docs, "Divergence detection").
    fn mechanical_energy(&self, y: &[f64]) -> f64 {
        let n = self.n;
        let (mut kin, mut pot) = (0.0, 0.0);
        for i in 0..n {
            for j in 0..n {
                kin += y[n + i] * self.meff[i * n + j] * y[n + j];
                pot += y[i] * self.kdiv[i * n + j] * y[j];
            }
        }
        0.5 * (kin + pot.max(0.0))
    }

    /// Stop the run with [`TimeError::Diverged`] when the mechanical energy at `step`
    /// exceeds the margin over the wave-energy bound.
    fn check_divergence(&self, step: usize, y: &[f64], e0: f64) -> Result<(), TimeError> {
        let sim = self.sim;
        let t = step as f64 * sim.dt;
        let energy = self.mechanical_energy(y);
        let bound = e0 + sim.wave_power_bound * (t + sim.divergence_offset);
        if energy.is_nan() || energy <= DIVERGENCE_MARGIN * bound {
            return Ok(());
        }
        let n = self.n;
        let (mut q, mut xmax) = (0, 0.0f64);
        for i in 0..n {
            if y[i].abs() > xmax {
                xmax = y[i].abs();
                q = i;
            }
        }
        Err(TimeError::Diverged {
            step,
            t,
            energy,
            bound,
            margin: DIVERGENCE_MARGIN,
            displacement: y[q],
            dof: format!(
                "{}, {}",
                sim.labels[q],
                if sim.rotational[q] { "rad" } else { "m" }
            ),
            cause: self.divergence_cause(y),
        })
    }

    /// The likely cause of a divergence, in words with numbers.
    fn divergence_cause(&self, y: &[f64]) -> String {
        let n = self.n;
        let sim = self.sim;
        let k = DMatrix::from_fn(n, n, |i, j| {
            0.5 * (self.kdiv[i * n + j] + self.kdiv[j * n + i])
        });
        let e = k.symmetric_eigen();
        let (mut jmin, mut lmin) = (0, f64::INFINITY);
        for (j, &l) in e.eigenvalues.iter().enumerate() {
            if l < lmin {
                lmin = l;
                jmin = j;
            }
        }
        let linear_pto = self.pto.linear_coefficients().is_some();
        if lmin < 0.0 {
            let u = e.eigenvectors.column(jmin);
            let mut parts: Vec<(f64, usize)> = (0..n).map(|i| (u[i].abs(), i)).collect();
            parts.sort_by(|a, b| b.0.total_cmp(&a.0));
            let along: Vec<String> = parts
                .iter()
                .filter(|(a, _)| *a > 0.1)
                .map(|&(_, i)| format!("{} {:+.3}", sim.labels[i], u[i]))
                .collect();
            let what = if linear_pto {
                "hydrostatic + extra restoring + PTO stiffness"
            } else {
                "hydrostatic + extra restoring"
            };
            return format!(
                "the total stiffness ({what}) has a negative eigenvalue {lmin:.4e} N/m (N·m/rad \
                 for rotations) along [{}]: the system is statically unstable and no damping \
                 can hold it (make the total stiffness positive, e.g. a less negative PTO \
                 stiffness)",
                along.join(", ")
            );
        }
        let w_pto = y[self.len - 2];
        if w_pto < 0.0 {
            return format!(
                "the PTO has supplied {:.4e} J net to the bodies: reactive control or negative \
                 damping without a stabilising term",
                -w_pto
            );
        }
        format!(
            "a numerical instability: the time step dt = {} s may be too large for the fastest              dynamics of the model",
            sim.dt
        )
    }

    fn run(&mut self) -> Result<SimulationResult, TimeError> {
        let sim = self.sim;
        let n = self.n;
        let m = self.m;
        let h = sim.dt;
        let mut y = vec![0.0; self.len];
        y[..n].copy_from_slice(&sim.x0);
        y[n..2 * n].copy_from_slice(&sim.v0);
        let z0 = self.pto.initial_state();
        y[2 * n..2 * n + m].copy_from_slice(&z0);
        for (i, &q) in z0.iter().enumerate() {
            if !q.is_finite() {
                return Err(TimeError::out_of_range(
                    &format!("PTO initial state {i}"),
                    q,
                    "a finite number",
                ));
            }
        }
        self.pto
            .check_state(0.0, &z0)
            .map_err(|message| TimeError::PtoState { t: 0.0, message })?;

        // Recording.
        let nrec = sim.steps / sim.record_every + 2;
        let mut ts = TimeSeries {
            dof_labels: sim.labels.clone(),
            rotational: sim.rotational.clone(),
            pto_state_names: self.pto.state_names(),
            pto_output_names: self.pto.output_names(),
            ..Default::default()
        };
        let nout = ts.pto_output_names.len();
        if ts.pto_state_names.len() != m {
            return Err(TimeError::Invalid(format!(
                "the PTO names {} states but declares {m}",
                ts.pto_state_names.len()
            )));
        }
        for s in [
            &mut ts.position,
            &mut ts.velocity,
            &mut ts.acceleration,
            &mut ts.excitation,
            &mut ts.radiation_memory,
            &mut ts.pto_force,
        ] {
            *s = vec![Vec::with_capacity(nrec); n];
        }
        ts.pto_states = vec![Vec::with_capacity(nrec); m];
        ts.pto_outputs = vec![Vec::with_capacity(nrec); nout];
        let mut outbuf = vec![0.0; nout];

        // Initial mode.
        self.step = 0;
        self.begin_step(&y);
        let mut mode = match &self.coul {
            None => Contact::Free,
            Some(c) => {
                let u: f64 = (0..n).map(|i| c.d[i] * y[n + i]).sum();
                if u != 0.0 {
                    Contact::Slip(u.signum())
                } else {
                    self.mode_after_stop(0.0, &y)
                }
            }
        };
        let l = self.len;
        let mut acc_start = [0.0; 3];
        let mut stats = (0.0f64, 0.0f64, 0usize);
        let mut max_x = vec![0.0f64; n];
        let mut max_v = vec![0.0f64; n];
        let e0 = self.mechanical_energy(&y);
        let (kin0, pot0) = self.body_energies(&y);
        let mut z_start = y[2 * n..2 * n + m].to_vec();
        let mut z_max = vec![f64::NEG_INFINITY; m];
        let mut stroke_max = [0.0f64; 2];
        // Position statistics (Welford; `PositionStatistics`).
        let mut ps_count = 0usize;
        let mut ps_mean = vec![0.0f64; n];
        let mut ps_co = vec![0.0f64; n * n];
        let mut ps_delta = vec![0.0f64; n];
        for step in 0..=sim.steps {
            self.step = step;
            crate::progress::report(step, sim.steps);
            if step > 0 {
                self.begin_step(&y);
            }
            let mut k0 = std::mem::take(&mut self.k[0]);
            self.deriv(0.0, &y, mode, &mut k0);
            self.k[0] = k0;
            if step == sim.avg_start_step {
                acc_start.copy_from_slice(&y[l - 3..]);
                z_start.copy_from_slice(&y[2 * n..2 * n + m]);
            }
            let t = step as f64 * h;
            if t >= sim.statistics_from - 1e-9 {
                ps_count += 1;
                let kf = ps_count as f64;
                for i in 0..n {
                    ps_delta[i] = y[i] - ps_mean[i];
                    ps_mean[i] += ps_delta[i] / kf;
                }
                for i in 0..n {
                    for j in 0..n {
                        ps_co[i * n + j] += ps_delta[i] * (y[j] - ps_mean[j]);
                    }
                }
            }
            if step >= sim.avg_start_step {
                stats.0 += self.p_pto;
                stats.1 += self.p_pto * self.p_pto;
                stats.2 += 1;
                for i in 0..n {
                    max_x[i] = max_x[i].max(y[i].abs());
                    max_v[i] = max_v[i].max(y[n + i].abs());
                }
                for (q, zq) in z_max.iter_mut().enumerate() {
                    *zq = zq.max(y[2 * n + q]);
                }
                if let Some(c) = &self.coul {
                    let (mut sx, mut sv) = (0.0, 0.0);
                    for i in 0..n {
                        sx += c.d[i] * y[i];
                        sv += c.d[i] * y[n + i];
                    }
                    stroke_max[0] = stroke_max[0].max(sx.abs());
                    stroke_max[1] = stroke_max[1].max(sv.abs());
                }
            }
            if step % sim.record_every == 0 || step == sim.steps {
                ts.time.push(t);
                for i in 0..n {
                    ts.position[i].push(y[i]);
                    ts.velocity[i].push(y[n + i]);
                    ts.acceleration[i].push(self.a[i]);
                    ts.excitation[i].push(self.fe[i]);
                    ts.radiation_memory[i].push(self.mem[i]);
                    ts.pto_force[i].push(self.fs[i] + self.fc[i]);
                }
                ts.pto_power.push(self.p_pto);
                ts.absorbed_power.push(self.p_abs);
                ts.held.push(mode == Contact::Stick);
                for (q, s) in ts.pto_states.iter_mut().enumerate() {
                    s.push(y[2 * n + q]);
                }
                if nout > 0 {
                    self.pto
                        .outputs(t, &y[..n], &y[n..2 * n], &y[2 * n..2 * n + m], &mut outbuf);
                    for (q, s) in ts.pto_outputs.iter_mut().enumerate() {
                        s.push(outbuf[q]);
                    }
                }
            }
            if step == sim.steps {
                break;
            }
            self.advance(&mut y, &mut mode);
            let t1 = (step + 1) as f64 * h;
            if let Some(q) = y.iter().position(|x| !x.is_finite()) {
                let what = if q < n {
                    format!("position of {}", sim.labels[q])
                } else if q < 2 * n {
                    format!("velocity of {}", sim.labels[q - n])
                } else if q < 2 * n + m {
                    format!("PTO state {}", ts.pto_state_names[q - 2 * n])
                } else {
                    "a radiation or energy state".to_string()
                };
                return Err(TimeError::NonFinite { t: t1, what });
            }
            self.pto
                .check_state(t1, &y[2 * n..2 * n + m])
                .map_err(|message| TimeError::PtoState { t: t1, message })?;
            if (step + 1) % DIVERGENCE_CHECK_EVERY == 0 || step + 1 == sim.steps {
                self.check_divergence(step + 1, &y, e0)?;
            }
        }
        let t0 = sim.avg_start_step as f64 * h;
        let t_end = sim.steps as f64 * h;
        let span = t_end - t0;
        let mean_abs = (y[l - 3] - acc_start[0]) / span;
        let mean_pto = (y[l - 2] - acc_start[1]) / span;
        let held = (y[l - 1] - acc_start[2]) / span;
        let cnt = stats.2.max(1) as f64;
        let mean_s = stats.0 / cnt;
        let var = (stats.1 / cnt - mean_s * mean_s).max(0.0);
        let fd = match self.pto.linear_coefficients() {
            Some((c, k)) if !sim.points.is_empty() => Some(sim.frequency_domain_power(&c, &k)?),
            _ => None,
        };
        let mut warnings = sim.warnings.clone();
        warnings.append(&mut self.warnings);
        let (kin1, pot1) = self.body_energies(&y);
        let energy = EnergyAudit {
            non_reciprocal_work: y[l - 6],
            excitation_work: y[l - 5],
            radiation_work: y[l - 4],
            absorbed_work: y[l - 3],
            pto_work: y[l - 2],
            kinetic_energy: [kin0, kin1],
            potential_energy: [pot0, pot1],
        };
        Ok(SimulationResult {
            series: ts,
            summary: Summary {
                dt: h,
                steps: sim.steps,
                duration: t_end,
                averaging_start: t0,
                averaging_end: t_end,
                mean_pto_power: mean_pto,
                mean_absorbed_power: mean_abs,
                pto_power_std: var.sqrt(),
                max_displacement: max_x,
                max_velocity: max_v,
                held_fraction: held,
                events: self.events,
                frequency_domain_power: fd,
                position_statistics: PositionStatistics {
                    from: sim.statistics_from,
                    samples: ps_count,
                    covariance: (0..n * n)
                        .map(|q| {
                            let (i, j) = (q / n, q % n);
                            0.5 * (ps_co[i * n + j] + ps_co[j * n + i]) / ps_count.max(1) as f64
                        })
                        .collect(),
                    mean: ps_mean,
                },
            },
            warnings,
            final_pto_state: y[2 * n..2 * n + m].to_vec(),
            averaging_start_pto_state: z_start,
            pto_state_max: z_max,
            coulomb_stroke_max: self.coul.as_ref().map(|_| stroke_max),
            events: std::mem::take(&mut self.event_log),
            energy,
            rhs_evaluations: self.rhs_calls,
            event_force_evaluations: self.event_rhs_calls,
        })
    }
}

/// Weights `(b₁, b₂ = b₃, b₄)` of the classical RK4 stages in its dense output at the
/// fraction θ of the step, `y(θ) = y₀ + σ Σ b_i(θ) k_i` (third order uniformly in θ,
/// `b(1) = (1/6, 1/3, 1/6)`; module docs, "Event location").
#[inline]
fn dense_weights(th: f64) -> (f64, f64, f64) {
    let (t2, t3) = (th * th, th * th * th);
    (
        th - 1.5 * t2 + (2.0 / 3.0) * t3,
        t2 - (2.0 / 3.0) * t3,
        -0.5 * t2 + (2.0 / 3.0) * t3,
    )
}

/// Derivatives `d b_i / dθ` of [`dense_weights`].
#[inline]
fn dense_weight_slopes(th: f64) -> (f64, f64, f64) {
    let t2 = th * th;
    (
        1.0 - 3.0 * th + 2.0 * t2,
        2.0 * th - 2.0 * t2,
        -th + 2.0 * t2,
    )
}

/// Two dot products `Σ_k w_c[k] h[k]`, c = 0, 1 (kernels stored one after the other, each
/// of length `h.len()`), eight accumulators per kernel in a fixed summation order
/// (vectorisable and bit-reproducible). On x86-64 CPUs with AVX the same arithmetic is
/// compiled for 256-bit registers and chosen at run time: separate multiplies and adds (no
/// fused multiply–add), so both paths round alike and give the same bits; AVX does two
/// kernels' eight lanes in four registers, twice the throughput of the baseline SSE2.
#[inline]
fn dot2(w: &[f64], hv: &[f64]) -> (f64, f64) {
    #[cfg(target_arch = "x86_64")]
    {
        if std::arch::is_x86_feature_detected!("avx") {
            // SAFETY: the one requirement of calling a function compiled with
            // `target_feature(enable = "avx")` is that the CPU has AVX, checked just above.
            return unsafe { dot2_avx(w, hv) };
        }
    }
    dot2_lanes(w, hv)
}

/// [`dot2`] in AVX registers: lanes 0–3 and 4–7 of each kernel's eight accumulators in two
/// 256-bit registers, the same multiplies and adds lane by lane as [`dot2_lanes`] (the
/// compiler's own vectorisation of that loop interleaved the two kernels in 128-bit
/// registers with shuffles), then the same final sums.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx")]
fn dot2_avx(w: &[f64], hv: &[f64]) -> (f64, f64) {
    let ((a, b), _) = dotn_avx::<1>(w, [hv, hv]);
    (a, b)
}

/// [`dot2x2`] in AVX registers (as [`dot2_avx`], both histories in one pass).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx")]
fn dot2x2_avx(w: &[f64], hv: &[f64], hu: &[f64]) -> ((f64, f64), (f64, f64)) {
    dotn_avx::<2>(w, [hv, hu])
}

/// The two kernels of `w` against the first `H` (1 or 2) of the histories `h`, eight lanes
/// per sum as [`dot2_lanes`] (same bits); the second result is zero when `H = 1`.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx")]
fn dotn_avx<const H: usize>(w: &[f64], h: [&[f64]; 2]) -> ((f64, f64), (f64, f64)) {
    use std::arch::x86_64::{
        __m256d, _mm256_add_pd, _mm256_loadu_pd, _mm256_mul_pd, _mm256_setzero_pd, _mm256_storeu_pd,
    };
    const L: usize = 8;
    let len = h[0].len();
    assert!(w.len() >= 2 * len && h[1].len() == len);
    let k0 = len - len % L;
    let (w0, w1) = (&w[..len], &w[len..2 * len]);
    // acc[hist][kernel][half]
    let mut acc: [[[__m256d; 2]; 2]; 2] = [[[_mm256_setzero_pd(); 2]; 2]; 2];
    let mut k = 0;
    while k < k0 {
        // SAFETY: k + 8 ≤ k0 ≤ len, the length of w0, w1 and every history (checked above).
        unsafe {
            let p0 = _mm256_loadu_pd(w0.as_ptr().add(k));
            let p1 = _mm256_loadu_pd(w0.as_ptr().add(k + 4));
            let q0 = _mm256_loadu_pd(w1.as_ptr().add(k));
            let q1 = _mm256_loadu_pd(w1.as_ptr().add(k + 4));
            for (hh, ah) in h.iter().zip(acc.iter_mut()).take(H) {
                let x0 = _mm256_loadu_pd(hh.as_ptr().add(k));
                let x1 = _mm256_loadu_pd(hh.as_ptr().add(k + 4));
                ah[0][0] = _mm256_add_pd(ah[0][0], _mm256_mul_pd(p0, x0));
                ah[0][1] = _mm256_add_pd(ah[0][1], _mm256_mul_pd(p1, x1));
                ah[1][0] = _mm256_add_pd(ah[1][0], _mm256_mul_pd(q0, x0));
                ah[1][1] = _mm256_add_pd(ah[1][1], _mm256_mul_pd(q1, x1));
            }
        }
        k += L;
    }
    let mut out = [[0.0f64; 2]; 2];
    for (hi, ah) in acc.iter().enumerate().take(H) {
        for (c, ac2) in ah.iter().enumerate() {
            let mut ac = [0.0f64; L];
            // SAFETY: `ac` holds eight f64, two stores of four.
            unsafe {
                _mm256_storeu_pd(ac.as_mut_ptr(), ac2[0]);
                _mm256_storeu_pd(ac.as_mut_ptr().add(4), ac2[1]);
            }
            let mut s = ((ac[0] + ac[4]) + (ac[1] + ac[5])) + ((ac[2] + ac[6]) + (ac[3] + ac[7]));
            let wc = if c == 0 { w0 } else { w1 };
            for j in k0..len {
                s += wc[j] * h[hi][j];
            }
            out[hi][c] = s;
        }
    }
    ((out[0][0], out[0][1]), (out[1][0], out[1][1]))
}

/// The arithmetic of [`dot2`].
#[inline(always)]
fn dot2_lanes(w: &[f64], hv: &[f64]) -> (f64, f64) {
    const L: usize = 8;
    let len = hv.len();
    let (w0, w1) = w.split_at(len);
    let mut a = [[0.0f64; L]; 2];
    let ch = hv.chunks_exact(L);
    let tail = ch.remainder();
    for ((x, p), q) in ch.zip(w0.chunks_exact(L)).zip(w1.chunks_exact(L)) {
        for l in 0..L {
            a[0][l] += p[l] * x[l];
            a[1][l] += q[l] * x[l];
        }
    }
    let mut out = [0.0f64; 2];
    let k0 = len - tail.len();
    for c in 0..2 {
        let ac = &a[c];
        let mut s = ((ac[0] + ac[4]) + (ac[1] + ac[5])) + ((ac[2] + ac[6]) + (ac[3] + ac[7]));
        let wc = &w[c * len..(c + 1) * len];
        for (k, x) in tail.iter().enumerate() {
            s += wc[k0 + k] * x;
        }
        out[c] = s;
    }
    (out[0], out[1])
}

/// [`dot2`] of one kernel pair against two histories `hv` and `hu` in one pass (the kernel
/// is loaded once; each of the four sums is accumulated exactly as [`dot2`] does, so the
/// results are the same bits as two calls).
#[inline]
fn dot2x2(w: &[f64], hv: &[f64], hu: &[f64]) -> ((f64, f64), (f64, f64)) {
    #[cfg(target_arch = "x86_64")]
    {
        if std::arch::is_x86_feature_detected!("avx") {
            // SAFETY: as in `dot2`, the CPU's AVX support is checked just above.
            return unsafe { dot2x2_avx(w, hv, hu) };
        }
    }
    dot2x2_lanes(w, hv, hu)
}

/// The arithmetic of [`dot2x2`]: that of [`dot2_lanes`] for both histories at once.
#[inline(always)]
fn dot2x2_lanes(w: &[f64], hv: &[f64], hu: &[f64]) -> ((f64, f64), (f64, f64)) {
    const L: usize = 8;
    let len = hv.len();
    debug_assert_eq!(hu.len(), len);
    let (w0, w1) = w.split_at(len);
    let mut a = [[0.0f64; L]; 4];
    let k0 = len - len % L;
    for (((x, y), p), q) in hv[..k0]
        .chunks_exact(L)
        .zip(hu[..k0].chunks_exact(L))
        .zip(w0.chunks_exact(L))
        .zip(w1.chunks_exact(L))
    {
        for l in 0..L {
            a[0][l] += p[l] * x[l];
            a[1][l] += q[l] * x[l];
            a[2][l] += p[l] * y[l];
            a[3][l] += q[l] * y[l];
        }
    }
    let mut out = [0.0f64; 4];
    for (c, o) in out.iter_mut().enumerate() {
        let ac = &a[c];
        let mut s = ((ac[0] + ac[4]) + (ac[1] + ac[5])) + ((ac[2] + ac[6]) + (ac[3] + ac[7]));
        let wc = &w[(c % 2) * len..(c % 2 + 1) * len];
        let h = if c < 2 { hv } else { hu };
        for k in k0..len {
            s += wc[k] * h[k];
        }
        *o = s;
    }
    ((out[0], out[1]), (out[2], out[3]))
}

/// Largest number of multiply-adds of the radiation convolution of one run
/// (`steps × window samples × 3 × active DOF pairs`): 10¹³, hours at a nanosecond each.
pub const MAX_CONVOLUTION_WORK: f64 = 1e13;

/// Refuse a convolution that would not finish or not fit: its kernel (three samples per step
/// of the window, an n × n matrix each, kept twice) within the memory limit and its work
/// within [`MAX_CONVOLUTION_WORK`]; the message names `dt` and the remedies.
fn check_convolution_cost(
    steps: usize,
    window_samples: f64,
    pairs: usize,
    n: usize,
    dt: f64,
) -> Result<(), TimeError> {
    let samples = 3.0 * (window_samples + 1.0);
    let bytes = samples * (2.0 * (n * n) as f64 * 8.0 + 64.0);
    wec_waves::limits::check_memory(
        "the radiation convolution kernel",
        if bytes.is_finite() && bytes < u64::MAX as f64 {
            bytes as u64
        } else {
            u64::MAX
        },
        &format!("{window_samples:.0} window samples at dt = {dt} s, {n} DOFs"),
    )
    .map_err(|e| TimeError::Invalid(e.to_string()))?;
    let work = steps as f64 * samples * pairs.max(1) as f64;
    if work > MAX_CONVOLUTION_WORK {
        return Err(TimeError::out_of_range(
            "dt",
            dt,
            &format!(
                "a time step whose convolution finishes: {steps} steps × {window_samples:.0} \
                 memory-window samples × 3 × {} DOF pairs = {work:.2e} multiply-adds, above the \
                 limit of {MAX_CONVOLUTION_WORK:.0e} (hours); use a larger dt, a shorter \
                 memory window or radiation = state-space",
                pairs.max(1)
            ),
        ));
    }
    Ok(())
}

#[cfg(test)]
mod dot_tests {
    use super::*;

    /// The fused, the AVX and the baseline dot products give the same bits, for lengths with
    /// and without a tail of fewer than eight samples.
    #[test]
    fn dot_paths_agree_bit_for_bit() {
        for len in [1usize, 7, 8, 9, 421, 843] {
            let f = |k: usize, a: f64| ((k as f64) * a).sin() * (1.0 + 1e-3 * k as f64);
            let w: Vec<f64> = (0..2 * len).map(|k| f(k, 0.37)).collect();
            let hv: Vec<f64> = (0..len).map(|k| f(k, 1.13)).collect();
            let hu: Vec<f64> = (0..len).map(|k| f(k, 0.71) - 0.2).collect();
            let a = dot2_lanes(&w, &hv);
            let b = dot2_lanes(&w, &hu);
            let bits = |p: (f64, f64)| (p.0.to_bits(), p.1.to_bits());
            let (x, y) = dot2x2_lanes(&w, &hv, &hu);
            assert_eq!((bits(x), bits(y)), (bits(a), bits(b)), "len {len}");
            assert_eq!(bits(dot2(&w, &hv)), bits(a), "len {len}");
            let (x, y) = dot2x2(&w, &hv, &hu);
            assert_eq!((bits(x), bits(y)), (bits(a), bits(b)), "len {len}");
            // A sum of a few terms, checked against the plain one to rounding.
            let plain: f64 = hv.iter().zip(&w[..len]).map(|(x, y)| x * y).sum();
            assert!(
                (a.0 - plain).abs() <= 1e-12 * plain.abs().max(1.0),
                "len {len}"
            );
        }
    }
}
