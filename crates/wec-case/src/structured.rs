//! Structured controllers under the limits of optimal control, and their gap to the
//! constrained optimum (issue 16, Build 2; MODEL.md §12 on §2, §3.7.6, §10).
//!
//! One PTO along a stroke direction `d` in a periodic sea ([`wec_freq::control`]), the same
//! [`PtoLimits`] (force, stroke, velocity) for every controller:
//!
//! | kind | law | parameters | evaluated in |
//! |---|---|---|---|
//! | `damping` | `u = −C ẏ` | C | frequency domain (exact for a linear law; [`ControlProblem::best_damping`]) |
//! | `pi` | `u = −C ẏ − K y` | C, K | frequency domain ([`ControlProblem::best_pi`]) |
//! | `saturated-pi` | `u = clip(−C ẏ − K y, ±F_max)` (10.1) | C, K | time domain (Cummins (3.52), [`wec_time::Saturated`]) |
//! | `latching` | `u = −C ẏ` (clipped at F_max) while moving; at each stop `ẏ = 0` the stroke is held until the holding force exceeds `F_r ≤ F_max` (3.92, §3.7.6) | C, F_r | time domain ([`wec_time::CoulombPto`] with release factor, saturated) |
//! | `declutching` | `u = −C ẏ` (clipped) except on the return strokes beyond `x_on`, where `u = 0` (10.3) | C, x_on | time domain ([`wec_time::Declutched`]) |
//! | `optimal` | the pseudo-spectral optimum ([`ControlProblem::solve`]) | — | frequency domain |
//!
//! The three non-linear laws are evaluated by the time-domain solver, not by harmonic balance:
//! a clipped or switched force has every odd harmonic and the latch's stick phase has no
//! describing function of fixed shape, while the Cummins solver evaluates the true law (its
//! mean power agrees with the frequency domain to ~10⁻⁴ for linear and open-loop forces,
//! docs/validation.md). The force limit is met by construction (the clip; a latch's holding
//! force is at most `F_r ≤ F_max`), the stroke and velocity limits by the search: a law whose
//! run exceeds them (on the recorded samples of the averaging window) is infeasible.
//!
//! **Latching** is the toolkit's latching PTO: a Coulomb element of level `Φ = F_r/R` with
//! release factor `R` = [`LATCH_RELEASE_FACTOR`] (a stopped stroke is held until the force
//! needed to hold it exceeds `RΦ = F_r`, then released; the small dry friction `Φ` while
//! sliding is part of the PTO and counts in its power) in parallel with the damper `C`. The
//! latching duration per half-cycle follows from `F_r` and is reported
//! ([`ControllerResult::held_fraction`] × T/2 for a regular wave). **Declutching** switches
//! the damper off while the stroke returns towards the centre from beyond `x_on`
//! ([`ControllerResult::declutched_fraction`] of the time).
//!
//! **Search** (written here: a bounded 2-D search over a handful of smooth parameters needs no
//! optimiser crate): both parameters mapped to `[0, 1]` (ln C over `[c₀/100, 100 c₀]` with
//! `c₀` the reactive damping `Im Z_s/ω` at the dominant frequency; K over `±2|K*|`; ln F_r over
//! `[10⁻³, 1] F_hi`; x_on over `[0, 1.2 max|y_free|]`), a 7 × 7 grid, then three cycles of
//! golden-section line searches along each coordinate around the best point, the bracket
//! halved each cycle. The grid is seeded with the best law of the simpler family the
//! family contains (frequency domain): saturated PI with the best linear PI law (unchanged by
//! the clip when it stays below the force limit), latching with the best damper and the
//! smallest release force, declutching with the best damper and x_on beyond the stroke. The searched objective is the mean power minus a penalty
//! `10 P_ref Σ max(0, m/L − 1)` for each exceeded limit; the result is the best *feasible*
//! law evaluated. A local search, not a proof of optimality; the constrained optimum bounds
//! every law from above (tests: `crates/wec-case/tests/structured.rs`).
//!
//! Not modelled here: several PTOs (the time-domain laws act on one stroke), mooring dampers
//! and drag in the time-domain evaluation, and a power limit for the time-domain laws.

use nalgebra::DMatrix;
use rayon::prelude::*;
use serde::Serialize;
use std::sync::OnceLock;

use wec_freq::control::{
    ControlOptions, ControlProblem, ControlSolution, LinearLaw, StructuredResult,
};
use wec_freq::Device;
use wec_time::{
    Averaging, CoulombPto, Declutched, LinearPto, MemoryFunctions, Pto, Saturated, Simulation,
    SimulationConfig, WaveInput,
};
use wec_waves::components::WaveComponents;

use crate::error::CaseError;

type Result<T> = std::result::Result<T, CaseError>;

/// Release factor `R` of the latching PTO: Coulomb level `Φ = F_r/R` (module docs).
pub const LATCH_RELEASE_FACTOR: f64 = 1000.0;
/// Points per parameter of the initial grid of a 2-D search.
pub const GRID_POINTS: usize = 7;
/// Golden-section cycles (each: one line search per parameter) after the grid.
pub const SEARCH_CYCLES: usize = 3;
/// Golden-section steps of each line search (bracket × 0.618¹⁰ ≈ 0.008).
pub const GOLDEN_STEPS: usize = 10;
/// Penalty weight of an exceeded limit, in units of the unconstrained optimum per relative
/// excess.
pub const PENALTY: f64 = 10.0;

/// A controller family.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum ControllerKind {
    /// Damping only, `u = −C ẏ`.
    Damping,
    /// Damping and stiffness, `u = −C ẏ − K y`.
    Pi,
    /// PI clipped at the force limit.
    SaturatedPi,
    /// Damping with latching at the stroke's stops.
    Latching,
    /// Damping declutched on the return strokes beyond `x_on`.
    Declutching,
    /// The pseudo-spectral optimum.
    Optimal,
}

impl ControllerKind {
    /// Every kind, in the order of [`compare`]'s table.
    pub const ALL: [ControllerKind; 6] = [
        ControllerKind::Damping,
        ControllerKind::Pi,
        ControllerKind::SaturatedPi,
        ControllerKind::Latching,
        ControllerKind::Declutching,
        ControllerKind::Optimal,
    ];

    /// The kind's name (`damping`, `pi`, `saturated-pi`, `latching`, `declutching`,
    /// `optimal`).
    pub fn name(self) -> &'static str {
        match self {
            ControllerKind::Damping => "damping",
            ControllerKind::Pi => "pi",
            ControllerKind::SaturatedPi => "saturated-pi",
            ControllerKind::Latching => "latching",
            ControllerKind::Declutching => "declutching",
            ControllerKind::Optimal => "optimal",
        }
    }

    /// The kind of a name ([`ControllerKind::name`]); `None` if unknown.
    pub fn parse(s: &str) -> Option<Self> {
        Self::ALL.iter().copied().find(|k| k.name() == s)
    }

    /// Whether the kind is evaluated in the time domain.
    pub fn time_domain(self) -> bool {
        matches!(
            self,
            ControllerKind::SaturatedPi | ControllerKind::Latching | ControllerKind::Declutching
        )
    }
}

/// The parameters of a structured law (those of its kind are `Some`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct LawParameters {
    /// Damping C [N·s/m].
    pub damping: Option<f64>,
    /// Stiffness K [N/m] (negative: reactive).
    pub stiffness: Option<f64>,
    /// Latch release force F_r \[N\].
    pub release_force: Option<f64>,
    /// Declutching engagement stroke x_on \[m\].
    pub engage_within: Option<f64>,
}

/// One controller's best law under the limits.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ControllerResult {
    /// The family.
    pub kind: ControllerKind,
    /// Mean power absorbed by the PTO (3.29) \[W\].
    pub power_w: f64,
    /// The best law's parameters.
    pub parameters: LawParameters,
    /// Largest |PTO force| over the period (FD fine grid) or averaging window (TD) \[N\].
    pub force_max_n: f64,
    /// Largest |stroke| \[m\].
    pub stroke_max_m: f64,
    /// Largest |stroke velocity| [m/s].
    pub velocity_max_m_s: f64,
    /// `"frequency"` or `"time"`.
    pub domain: &'static str,
    /// Laws evaluated (interior-point iterations for `optimal`).
    pub evaluations: usize,
    /// Fraction of the averaging window the stroke is held (latching).
    pub held_fraction: Option<f64>,
    /// Fraction of the averaging window the clutch is open (declutching).
    pub declutched_fraction: Option<f64>,
    /// `power_w` over the constrained optimum's (set by [`compare`]).
    pub fraction_of_optimum: Option<f64>,
}

/// A time-domain evaluation of one law.
#[derive(Clone, Debug, PartialEq)]
pub struct TdEvaluation {
    /// Mean PTO power over the averaging window \[W\].
    pub power_w: f64,
    /// Largest |PTO force| on the recorded samples of the window \[N\].
    pub force_max_n: f64,
    /// Largest |stroke| \[m\].
    pub stroke_max_m: f64,
    /// Largest |stroke velocity| [m/s].
    pub velocity_max_m_s: f64,
    /// Fraction of the window held (latching).
    pub held_fraction: f64,
    /// Fraction of the window declutched (declutching; 0 otherwise).
    pub declutched_fraction: f64,
}

/// A structured-controller study: the frequency-domain problem and a prepared time-domain
/// simulation of the same device and periodic sea.
pub struct Structured<'a> {
    device: &'a Device<'a>,
    problem: ControlProblem,
    sim: Simulation,
    direction: Vec<f64>,
    /// Reactive damping `Im Z_s/ω` and stiffness `−Re Z_s` at the dominant frequency.
    c_ref: f64,
    k_ref: f64,
    /// Release-force scale: the force limit, else 3 × the Thévenin excitation amplitude.
    f_hi: f64,
    /// Largest |stroke| with no PTO force (FD) \[m\].
    free_stroke: f64,
    p_ref: f64,
    /// Least PTO stiffness of a saturated PI law: −0.95 × the restoring stiffness along the
    /// stroke (hydrostatic plus moorings; the time domain refuses a negative total).
    k_min: f64,
    search: SearchOptions,
    /// The frequency-domain searches, done once (they seed the time-domain ones).
    best_pi: OnceLock<Option<StructuredResult>>,
    best_damping: OnceLock<Option<StructuredResult>>,
}

/// Effort of a 2-D search (module docs).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct SearchOptions {
    /// Points per parameter of the initial grid (≥ 2).
    pub grid: usize,
    /// Golden-section cycles after the grid.
    pub cycles: usize,
    /// Golden-section steps per line search.
    pub golden_steps: usize,
}

impl Default for SearchOptions {
    fn default() -> Self {
        SearchOptions {
            grid: GRID_POINTS,
            cycles: SEARCH_CYCLES,
            golden_steps: GOLDEN_STEPS,
        }
    }
}

impl<'a> Structured<'a> {
    /// Set up the study for the single PTO of `device` in the periodic `sea` with `options`
    /// (limits, harmonics of the optimum), the time domain with `memory` and `config` (its
    /// ramp and averaging as given; `None`: [`default_config`]).
    pub fn new(
        device: &'a Device<'a>,
        memory: &MemoryFunctions,
        sea: &WaveComponents,
        options: &ControlOptions,
        config: Option<SimulationConfig>,
    ) -> Result<Self> {
        if device.ptos.len() != 1 {
            return Err(CaseError::Invalid(format!(
                "structured controllers act on one PTO; the device has {}",
                device.ptos.len()
            )));
        }
        if device.mooring_damping.iter().any(|&x| x != 0.0) {
            return Err(CaseError::Invalid(
                "structured controllers: mooring dampers are not modelled in their time-domain evaluation".into(),
            ));
        }
        if options.limits.max_power.is_some() {
            return Err(CaseError::Invalid(
                "structured controllers: max_power is not supported (force, stroke and velocity limits are)".into(),
            ));
        }
        let problem = ControlProblem::new(device, sea, options)?;
        let sea = problem.sea().clone();
        let direction: Vec<f64> = device.ptos[0].direction.iter().copied().collect();
        let config = match config {
            Some(c) => c,
            None => default_config(&sea)?,
        };
        let config = SimulationConfig {
            additional_mass: device
                .extra_mass
                .iter()
                .any(|&x| x != 0.0)
                .then(|| device.extra_mass.clone()),
            additional_stiffness: device
                .mooring_stiffness
                .iter()
                .any(|&x| x != 0.0)
                .then(|| device.mooring_stiffness.clone()),
            record_every: 1,
            ..config
        };
        let sim = Simulation::with_memory(
            device.hydro,
            memory,
            &WaveInput::Components(sea.clone()),
            &config,
        )?;
        // Dominant component of the sea.
        let (mut wd, mut ad) = (sea.omega[0], 0.0);
        for (&w, &a) in sea.omega.iter().zip(&sea.amplitude) {
            if a > ad {
                (wd, ad) = (w, a);
            }
        }
        let (zs, _) = device.thevenin(wd, 1.0, 0)?;
        let c_ref = (zs.im / wd).abs().max(zs.norm() / wd * 1e-3);
        let k_ref = zs.re.abs().max(c_ref * wd);
        let free = problem.evaluate(&vec![nalgebra::DVector::zeros(1); problem.harmonics()]);
        let free_stroke = free.stroke_max[0];
        // Thévenin force amplitude along the PTO: |Z_s| |Y_oc|, summed over the components.
        let mut fe = 0.0;
        for (&w, &a) in sea.omega.iter().zip(&sea.amplitude) {
            let (z, y) = device.thevenin(w, a, 0)?;
            fe += (z * y).norm();
        }
        let f_hi = options.limits.max_force.unwrap_or(3.0 * fe);
        let p_ref = problem.unconstrained_power().abs().max(1e-30);
        let dm = DMatrix::from_column_slice(direction.len(), 1, &direction);
        let kt = device.hydro.hydrostatic_stiffness() + &device.mooring_stiffness;
        let dd = (dm.transpose() * &dm)[(0, 0)];
        let k_min = -0.95 * ((dm.transpose() * kt * &dm)[(0, 0)] / (dd * dd)).max(0.0);
        Ok(Structured {
            k_min,
            search: SearchOptions::default(),
            best_pi: OnceLock::new(),
            best_damping: OnceLock::new(),
            device,
            problem,
            sim,
            direction,
            c_ref,
            k_ref,
            f_hi,
            free_stroke,
            p_ref,
        })
    }

    /// Set the effort of the 2-D searches (`grid` at least 2).
    pub fn with_search(mut self, search: SearchOptions) -> Result<Self> {
        if search.grid < 2 {
            return Err(CaseError::Invalid(format!(
                "search grid = {} is not allowed: expected at least 2 points",
                search.grid
            )));
        }
        self.search = search;
        Ok(self)
    }

    /// [`ControlProblem::best_pi`], computed once.
    fn fd_pi(&self) -> Option<&StructuredResult> {
        self.best_pi.get_or_init(|| self.problem.best_pi()).as_ref()
    }

    /// [`ControlProblem::best_damping`], computed once.
    fn fd_damping(&self) -> Option<&StructuredResult> {
        self.best_damping
            .get_or_init(|| self.problem.best_damping())
            .as_ref()
    }

    /// The frequency-domain problem (its sea, basis and limits).
    pub fn problem(&self) -> &ControlProblem {
        &self.problem
    }

    /// The time-domain simulation the non-linear laws are run in.
    pub fn simulation(&self) -> &Simulation {
        &self.sim
    }

    fn limits(&self) -> &wec_freq::control::PtoLimits {
        self.problem.limits()
    }

    /// The time-domain PTO of a law (module docs); errors name the parameter.
    pub fn pto(&self, kind: ControllerKind, p: &LawParameters) -> Result<Box<dyn Pto>> {
        let n = self.direction.len();
        let d = DMatrix::from_column_slice(n, 1, &self.direction);
        let dd = &d * d.transpose();
        let c = p.damping.unwrap_or(0.0);
        let k = p.stiffness.unwrap_or(0.0);
        let linear = LinearPto::new(&dd * c, &dd * k)?;
        let fmax = self.limits().max_force;
        let sat = |inner: Box<dyn Pto>| -> Result<Box<dyn Pto>> {
            Ok(match fmax {
                Some(f) => Box::new(Saturated::new(inner, &self.direction, f)?),
                None => inner,
            })
        };
        match kind {
            ControllerKind::Damping | ControllerKind::Pi | ControllerKind::SaturatedPi => {
                sat(Box::new(linear))
            }
            ControllerKind::Latching => {
                let fr = p.release_force.unwrap_or(0.0);
                if !(fr.is_finite() && fr > 0.0) {
                    return Err(CaseError::Invalid(format!(
                        "release_force = {fr} is not allowed: expected a finite number > 0 N"
                    )));
                }
                let mut pto =
                    CoulombPto::on_dof(n, 0, fr / LATCH_RELEASE_FACTOR, LATCH_RELEASE_FACTOR)?;
                pto.element.direction = self.direction.clone();
                pto.element.validate(n)?;
                sat(Box::new(pto.with_linear(linear)?))
            }
            ControllerKind::Declutching => {
                let x_on = p.engage_within.unwrap_or(0.0);
                Ok(Box::new(Declutched::new(
                    sat(Box::new(linear))?,
                    &self.direction,
                    x_on,
                )?))
            }
            ControllerKind::Optimal => Err(CaseError::Invalid(
                "the optimal control is not a structured law".into(),
            )),
        }
    }

    /// A run that diverges counts as infeasible in a search (infinite violation).
    fn evaluate_or_diverged(&self, kind: ControllerKind, z: [f64; 2]) -> Result<TdEvaluation> {
        match self.evaluate_td(kind, &self.law_at(kind, z)) {
            Err(CaseError::Time(wec_time::TimeError::Diverged { .. })) => Ok(TdEvaluation {
                power_w: f64::NEG_INFINITY,
                force_max_n: f64::INFINITY,
                stroke_max_m: f64::INFINITY,
                velocity_max_m_s: f64::INFINITY,
                held_fraction: 0.0,
                declutched_fraction: 0.0,
            }),
            other => other,
        }
    }

    /// Run a law in the time domain and measure it over the averaging window.
    pub fn evaluate_td(&self, kind: ControllerKind, p: &LawParameters) -> Result<TdEvaluation> {
        let pto = self.pto(kind, p)?;
        let r = self.sim.run(pto.as_ref())?;
        let s = &r.series;
        let (t0, t1) = (r.summary.averaging_start, r.summary.averaging_end);
        let (mut fm, mut sm, mut vm) = (0.0f64, 0.0f64, 0.0f64);
        for j in 0..s.time.len() {
            let t = s.time[j];
            if t < t0 - 1e-9 || t > t1 + 1e-9 {
                continue;
            }
            let (mut f, mut y, mut v) = (0.0, 0.0, 0.0);
            for (i, &di) in self.direction.iter().enumerate() {
                f += di * s.pto_force[i][j];
                y += di * s.position[i][j];
                v += di * s.velocity[i][j];
            }
            let dd: f64 = self.direction.iter().map(|x| x * x).sum();
            fm = fm.max((f / dd).abs());
            sm = sm.max(y.abs());
            vm = vm.max(v.abs());
        }
        let declutched_fraction = if kind == ControllerKind::Declutching {
            let i = r.final_pto_state.len() - 1;
            (r.final_pto_state[i] - r.averaging_start_pto_state[i]) / (t1 - t0)
        } else {
            0.0
        };
        Ok(TdEvaluation {
            power_w: r.summary.mean_pto_power,
            force_max_n: fm,
            stroke_max_m: sm,
            velocity_max_m_s: vm,
            held_fraction: r.summary.held_fraction,
            declutched_fraction,
        })
    }

    /// Relative excess of the measured maxima over the limits, summed (0: feasible).
    fn violation(&self, e: &TdEvaluation) -> f64 {
        let l = self.limits();
        let ex = |lim: Option<f64>, v: f64| lim.map_or(0.0, |l| (v / l - 1.0).max(0.0));
        // The clip meets the force limit exactly; 1e-9 absorbs the rounding.
        ex(l.max_force.map(|f| f * (1.0 + 1e-9)), e.force_max_n)
            + ex(l.max_stroke, e.stroke_max_m)
            + ex(l.max_velocity, e.velocity_max_m_s)
    }

    /// The parameters of a time-domain family at the unit-square point `z`.
    fn law_at(&self, kind: ControllerKind, z: [f64; 2]) -> LawParameters {
        let lc = (self.c_ref / 100.0).ln() + z[0] * (1e4f64).ln();
        let c = lc.exp();
        match kind {
            ControllerKind::SaturatedPi => LawParameters {
                damping: Some(c),
                stiffness: Some({
                    let lo = (-2.0 * self.k_ref).max(self.k_min);
                    lo + (2.0 * self.k_ref - lo) * z[1]
                }),
                ..Default::default()
            },
            ControllerKind::Latching => LawParameters {
                damping: Some(c),
                release_force: Some(self.f_hi * (1e-3f64).powf(1.0 - z[1])),
                ..Default::default()
            },
            ControllerKind::Declutching => LawParameters {
                damping: Some(c),
                engage_within: Some(1.2 * self.free_stroke * z[1]),
                ..Default::default()
            },
            _ => LawParameters::default(),
        }
    }

    /// Unit-square coordinate of ln C.
    fn z_of_damping(&self, c: f64) -> f64 {
        ((c / (self.c_ref / 100.0)).ln() / (1e4f64).ln()).clamp(0.0, 1.0)
    }

    /// The seed of a family's search: saturated PI from the best linear PI law, latching
    /// (smallest release force) and declutching (x_on beyond the stroke) from the best damper.
    fn seed(&self, kind: ControllerKind) -> Option<[f64; 2]> {
        match kind {
            ControllerKind::SaturatedPi => self.fd_pi().map(|r| {
                let lo = (-2.0 * self.k_ref).max(self.k_min);
                let zk = (r.law.stiffness - lo) / (2.0 * self.k_ref - lo);
                [self.z_of_damping(r.law.damping), zk.clamp(0.0, 1.0)]
            }),
            ControllerKind::Latching => self
                .fd_damping()
                .map(|r| [self.z_of_damping(r.law.damping), 0.0]),
            ControllerKind::Declutching => self
                .fd_damping()
                .map(|r| [self.z_of_damping(r.law.damping), 1.0]),
            _ => None,
        }
    }

    /// The best law of a time-domain family under the limits (module docs: grid, then
    /// golden-section cycles). `None` if no evaluated law is feasible.
    pub fn search_td(&self, kind: ControllerKind) -> Result<Option<ControllerResult>> {
        if !kind.time_domain() {
            return Err(CaseError::Invalid(format!(
                "{} is not a time-domain family",
                kind.name()
            )));
        }
        let mut count = 0usize;
        let mut best: Option<(f64, LawParameters, TdEvaluation)> = None;
        let mut best_pen = (f64::NEG_INFINITY, [0.5, 0.5]);
        let record = |z: [f64; 2],
                      e: &TdEvaluation,
                      best: &mut Option<(f64, LawParameters, TdEvaluation)>,
                      best_pen: &mut (f64, [f64; 2])|
         -> f64 {
            let v = self.violation(e);
            let pen = e.power_w - PENALTY * self.p_ref * v;
            if pen > best_pen.0 {
                *best_pen = (pen, z);
            }
            if v == 0.0 && e.power_w.is_finite() && best.as_ref().is_none_or(|b| e.power_w > b.0) {
                *best = Some((e.power_w, self.law_at(kind, z), e.clone()));
            }
            pen
        };
        // Grid (in parallel: one simulation, many PTOs), plus the seed: the simpler family's
        // best law inside this one (module docs).
        let n = self.search.grid;
        let mut pts: Vec<[f64; 2]> = (0..n * n)
            .map(|i| {
                [
                    (i / n) as f64 / (n - 1) as f64,
                    (i % n) as f64 / (n - 1) as f64,
                ]
            })
            .collect();
        pts.extend(self.seed(kind));
        let evals: Vec<Result<TdEvaluation>> = pts
            .par_iter()
            .map(|&z| self.evaluate_or_diverged(kind, z))
            .collect();
        for (z, e) in pts.iter().zip(evals) {
            count += 1;
            record(*z, &e?, &mut best, &mut best_pen);
        }
        // Golden-section cycles along each coordinate.
        let g = 0.5 * (5f64.sqrt() - 1.0);
        let mut h = 1.0 / (n - 1) as f64;
        for _ in 0..self.search.cycles {
            for dim in 0..2 {
                let z0 = best_pen.1;
                let (mut a, mut b) = ((z0[dim] - h).max(0.0), (z0[dim] + h).min(1.0));
                let at = |x: f64| {
                    let mut z = z0;
                    z[dim] = x;
                    z
                };
                let mut x1 = b - g * (b - a);
                let mut x2 = a + g * (b - a);
                let z1 = at(x1);
                let z2 = at(x2);
                let e1 = self.evaluate_or_diverged(kind, z1)?;
                let e2 = self.evaluate_or_diverged(kind, z2)?;
                count += 2;
                let mut f1 = record(z1, &e1, &mut best, &mut best_pen);
                let mut f2 = record(z2, &e2, &mut best, &mut best_pen);
                for _ in 0..self.search.golden_steps {
                    if f1 >= f2 {
                        b = x2;
                        x2 = x1;
                        f2 = f1;
                        x1 = b - g * (b - a);
                        let z = at(x1);
                        let e = self.evaluate_or_diverged(kind, z)?;
                        f1 = record(z, &e, &mut best, &mut best_pen);
                    } else {
                        a = x1;
                        x1 = x2;
                        f1 = f2;
                        x2 = a + g * (b - a);
                        let z = at(x2);
                        let e = self.evaluate_or_diverged(kind, z)?;
                        f2 = record(z, &e, &mut best, &mut best_pen);
                    }
                    count += 1;
                }
            }
            h *= 0.5;
        }
        Ok(best.map(|(p, params, e)| ControllerResult {
            kind,
            power_w: p,
            parameters: params,
            force_max_n: e.force_max_n,
            stroke_max_m: e.stroke_max_m,
            velocity_max_m_s: e.velocity_max_m_s,
            domain: "time",
            evaluations: count,
            held_fraction: (kind == ControllerKind::Latching).then_some(e.held_fraction),
            declutched_fraction: (kind == ControllerKind::Declutching)
                .then_some(e.declutched_fraction),
            fraction_of_optimum: None,
        }))
    }

    fn fd_result(
        kind: ControllerKind,
        law: Option<LinearLaw>,
        s: &ControlSolution,
        n: usize,
    ) -> ControllerResult {
        let mx = |v: &[f64]| v.iter().copied().fold(0.0f64, f64::max);
        ControllerResult {
            kind,
            power_w: s.power_mechanical,
            parameters: LawParameters {
                damping: law.map(|l| l.damping),
                stiffness: law
                    .filter(|_| kind == ControllerKind::Pi)
                    .map(|l| l.stiffness),
                ..Default::default()
            },
            force_max_n: mx(&s.force_max),
            stroke_max_m: mx(&s.stroke_max),
            velocity_max_m_s: mx(&s.velocity_max),
            domain: "frequency",
            evaluations: n,
            held_fraction: None,
            declutched_fraction: None,
            fraction_of_optimum: None,
        }
    }

    /// The best law of `kind` under the limits (`None`: no feasible law found; for `optimal`
    /// infeasible limits are an error naming them).
    pub fn best(&self, kind: ControllerKind) -> Result<Option<ControllerResult>> {
        Ok(match kind {
            ControllerKind::Damping => self
                .fd_damping()
                .map(|r| Self::fd_result(kind, Some(r.law), &r.solution, r.evaluations)),
            ControllerKind::Pi => self
                .fd_pi()
                .map(|r| Self::fd_result(kind, Some(r.law), &r.solution, r.evaluations)),
            ControllerKind::Optimal => {
                let s = self.problem.solve()?;
                Some(Self::fd_result(kind, None, &s, s.iterations as usize))
            }
            _ => self.search_td(kind)?,
        })
    }

    /// The device of the study.
    pub fn device(&self) -> &Device<'a> {
        self.device
    }
}

/// The best law of each of `kinds` and their fraction of the constrained optimum (solved
/// too if not among `kinds`): `(results in the order of kinds, the optimum)`. A kind with no
/// feasible law is left out of the results.
pub fn compare(
    study: &Structured<'_>,
    kinds: &[ControllerKind],
) -> Result<(Vec<ControllerResult>, ControllerResult)> {
    let opt = study
        .best(ControllerKind::Optimal)?
        .expect("the optimum exists or is an error");
    let mut out = Vec::new();
    for &k in kinds {
        let r = if k == ControllerKind::Optimal {
            Some(opt.clone())
        } else {
            study.best(k)?
        };
        if let Some(mut r) = r {
            r.fraction_of_optimum = Some(r.power_w / opt.power_w);
            out.push(r);
        }
    }
    Ok((out, opt))
}

/// Default time-domain settings of a structured-controller study in `sea`: step
/// `min(0.05 s, 0.1/ω_max)`, ramp 20 s; a regular wave: 300 s averaged over whole periods
/// after 150 s; several components: one repeat period `2π/ω₀` averaged after 200 s.
pub fn default_config(sea: &WaveComponents) -> Result<SimulationConfig> {
    let w_max = sea.omega.iter().copied().fold(0.0f64, f64::max);
    let dt = 0.05f64.min(0.1 / w_max);
    if sea.len() == 1 {
        return Ok(SimulationConfig {
            dt,
            duration: 300.0,
            ramp: Some(20.0),
            averaging: Averaging::WholePeriodsAfter(150.0),
            ..Default::default()
        });
    }
    let w0 = sea.omega.iter().copied().fold(f64::INFINITY, f64::min);
    // Common spacing: the smallest gap (the sea is periodic, checked by ControlProblem).
    let mut dw = w0;
    for w in sea.omega.windows(2) {
        let g = (w[1] - w[0]).abs();
        if g > 0.0 {
            dw = dw.min(g);
        }
    }
    let period = std::f64::consts::TAU / dw;
    Ok(SimulationConfig {
        dt,
        duration: 200.0 + period + 2.0 * dt,
        ramp: Some(20.0),
        averaging: Averaging::WholePeriodsAfter(200.0),
        ..Default::default()
    })
}

/// The structured controllers of a one-PTO case with `[control]` (its limits and harmonics)
/// in its sea made periodic ([`crate::control::periodic_components`]).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct CaseComparison {
    /// The best law of each kind asked for (kinds with no feasible law left out).
    pub controllers: Vec<ControllerResult>,
    /// The constrained optimum.
    pub optimal: ControllerResult,
    /// Kinds with no feasible law among those evaluated.
    pub infeasible: Vec<ControllerKind>,
    /// Period of the control `2π/ω₀` \[s\].
    pub period_s: f64,
    /// Set-up warnings (re-discretised sea; a structured law above the optimum: too few
    /// harmonics for the optimum).
    pub warnings: Vec<String>,
}

/// Compare `kinds` on the one-PTO `case` (module docs; [`compare`]). Errors: no `[control]`,
/// several PTOs, `[[drag]]`, mooring dampers, a power limit, infeasible limits (naming them).
pub fn compare_case(case: &crate::Case, kinds: &[ControllerKind]) -> Result<CaseComparison> {
    let Some(spec) = &case.control else {
        return Err(CaseError::Invalid("the case has no [control]".into()));
    };
    if !case.drag.is_empty() {
        return Err(CaseError::Invalid(
            "structured controllers: [[drag]] is not modelled in their time-domain evaluation"
                .into(),
        ));
    }
    let (sea, note) = crate::control::periodic_components(&case.sea)?;
    let dev = crate::run::device(case);
    let mem = crate::run::memory_functions(case)?;
    let st = Structured::new(&dev, &mem, &sea, &spec.options, None)?;
    let mut warnings: Vec<String> = note.into_iter().collect();
    warnings.extend(st.problem().warnings().iter().cloned());
    let (controllers, optimal) = compare(&st, kinds)?;
    let infeasible = kinds
        .iter()
        .copied()
        .filter(|k| !controllers.iter().any(|r| r.kind == *k))
        .collect();
    for r in &controllers {
        if r.power_w > optimal.power_w * (1.0 + 1e-3) {
            warnings.push(format!(
                "{} ({:.6e} W) is above the optimum of {} harmonics ({:.6e} W): the optimum needs more harmonics (--harmonics)",
                r.kind.name(),
                r.power_w,
                st.problem().harmonics(),
                optimal.power_w
            ));
        }
    }
    Ok(CaseComparison {
        controllers,
        optimal,
        infeasible,
        period_s: std::f64::consts::TAU / fundamental(st.problem()),
        warnings,
    })
}

/// Fundamental ω₀ of a problem's basis [rad/s].
fn fundamental(p: &ControlProblem) -> f64 {
    let n = p.harmonics();
    let s = p.evaluate(&vec![nalgebra::DVector::zeros(p.n_ptos()); n]);
    s.fundamental
}

/// The §3.7 hydraulic PTO's best parameters under the limits (issue 16, Build 3): for each
/// latching factor `R`, the machine's control parameter `G` maximising the mean absorbed
/// power by Brent's method in `ln G` ([`wec_time::hydraulic::brent_maximize`] over
/// `search`'s bracket) with the penalty of [`PENALTY`] × `p_ref` per relative excess of the
/// largest excursion over the stroke limit and of the force bound `R S_c p1_max` over the
/// force limit. The machine cannot apply an arbitrary force (it is set by the
/// accumulators' pressures, `Φ = S_c (p1 − p2)`, and the holding force at a stop is at most
/// `RΦ`), so its "optimal control" is the best `(R, G)`: compare its power with the
/// constrained optimum of the same limits ([`ControlProblem::solve`]), which bounds it.
#[derive(Clone, Debug, PartialEq)]
pub struct HydraulicBest {
    /// Latching release factor R.
    pub latching_r: f64,
    /// Machine control parameter G [s/kg].
    pub control_g: f64,
    /// The run at the best feasible (R, G).
    pub summary: wec_time::hydraulic::RunSummary,
    /// `R S_c p1_max`: no PTO force on the buoy exceeds it \[N\].
    pub force_bound_n: f64,
    /// Evaluations of the search over G.
    pub evaluations: usize,
}

/// [`HydraulicBest`] per `R` of `rs` (in parallel; `None` where no evaluated `G` met the
/// limits), the PTO on heave DOF 0 of the one-DOF `sim`.
pub fn best_hydraulic(
    sim: &Simulation,
    base: &wec_time::hydraulic::HydraulicConfig,
    limits: &wec_freq::control::PtoLimits,
    rs: &[f64],
    search: &wec_time::hydraulic::GSearch,
    thermal: &wec_time::hydraulic::ThermalOptions,
    p_ref: f64,
) -> Result<Vec<Option<HydraulicBest>>> {
    rs.par_iter()
        .map(|&r| -> Result<Option<HydraulicBest>> {
            let sc = base.ram_area;
            let mut best: Option<HydraulicBest> = None;
            let mut evals = 0usize;
            let m = wec_time::hydraulic::brent_maximize(
                |lg| {
                    let g = lg.exp();
                    let s = wec_time::hydraulic::hydraulic_power(sim, base, g, r, thermal)?;
                    evals += 1;
                    let fb = r * sc * s.p1_max;
                    let ex = |lim: Option<f64>, v: f64| lim.map_or(0.0, |l| (v / l - 1.0).max(0.0));
                    let v = ex(limits.max_stroke, s.max_displacement)
                        + ex(limits.max_force, fb)
                        + ex(limits.max_velocity, s.max_velocity);
                    if v == 0.0
                        && best
                            .as_ref()
                            .is_none_or(|b| s.mean_power > b.summary.mean_power)
                    {
                        best = Some(HydraulicBest {
                            latching_r: r,
                            control_g: g,
                            summary: s,
                            force_bound_n: fb,
                            evaluations: 0,
                        });
                    }
                    Ok(s.mean_power - PENALTY * p_ref * v)
                },
                search.g_lo.ln(),
                search.g_hi.ln(),
                // Brent's tolerance is relative to |ln G|: the same relative step in G.
                search.rel_tol / search.g_lo.ln().abs().max(search.g_hi.ln().abs()).max(1.0),
                60,
            )?;
            let _ = m;
            Ok(best.map(|mut b| {
                b.evaluations = evals;
                b
            }))
        })
        .collect()
}
