//! Running a [`Case`]: the choice of the PTO coefficients, the frequency-domain response
//! (3.74)–(3.77), (3.63) and the time-domain run (3.84)–(3.85) with every PTO kind, into
//! plain results ([`Stats`], [`TimeRun`]) that the front doors only format.

use nalgebra::DMatrix;
use serde::Serialize;
use wec_freq::Device;
use wec_hydro::Hydrodynamics;
use wec_time::hydraulic::{
    optimize_control_g, run_hydraulic_along, run_hydraulic_in_set, HydraulicRun, RunSummary,
    ThermalOptions, ThermalSolution,
};
use wec_time::memory::MemoryDiagnostics;
use wec_time::{
    Averaging, CoulombPto, Declutched, EndStop, LinearPto, MemoryFunctions, PrescribedForcePto,
    Pto, PtoSet, RadiationMethod, Saturated, Simulation, SimulationConfig, SimulationResult,
    WaveInput,
};
use wec_waves::SeaState;

use crate::control::{ControlOutcome, Replay};
use crate::error::{CaseError, Context};
use crate::model::{Case, Domain, PtoKind, PtoOptimize, Radiation, TimeSettings};
use crate::stats::{first_harmonic, std_dev, window_mean};

type Result<T> = std::result::Result<T, CaseError>;

/// Per-PTO results beyond the linear ones (time domain), by kind.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct PtoExtra {
    /// `linear`, `coulomb`, `latching` or `hydraulic`.
    pub kind: String,
    /// Hydraulic: mean machine power P_m [W].
    pub mean_machine_power: Option<f64>,
    /// Hydraulic: mean HP pressure [bar].
    pub p1_mean_bar: Option<f64>,
    /// Hydraulic: mean LP pressure [bar].
    pub p2_mean_bar: Option<f64>,
    /// Coulomb/latching/hydraulic: fraction of the run the stroke is held.
    pub held_fraction: Option<f64>,
    /// Coulomb/latching/hydraulic: stick–slip events.
    pub events: Option<usize>,
    /// End stops: impacts counted.
    pub end_stop_impacts: Option<usize>,
}

/// Per-DOF and per-PTO statistics of a run.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Stats {
    /// Per assembly DOF: amplitude (regular: first harmonic; irregular: 2σ) [m, rad].
    pub amplitude: Vec<f64>,
    /// Per DOF: standard deviation [m, rad].
    pub std: Vec<f64>,
    /// Per DOF: phase of the first harmonic relative to the wave elevation at the origin
    /// [deg] (regular waves only).
    pub phase_deg: Vec<Option<f64>>,
    /// Per PTO: mean power [W].
    pub power: Vec<f64>,
    /// Per PTO: stroke amplitude (regular: first harmonic; irregular: 2σ) [m, rad].
    pub stroke_amplitude: Vec<f64>,
    /// Per PTO: stroke standard deviation [m, rad].
    pub stroke_std: Vec<f64>,
    /// Per PTO: kind and nonlinear results.
    pub extra: Vec<PtoExtra>,
    /// Mean power the drag terms take from the bodies [W] (with `[[drag]]`).
    pub drag_power: Option<f64>,
}

/// Apply the `optimize` settings of the PTOs, in order (each given the ones before it).
pub fn choose_pto_coefficients(case: &mut Case) -> Result<()> {
    for p in 0..case.system.ptos.len() {
        let Some(opt) = case.ptos[p].optimize else {
            continue;
        };
        let name = case.system.ptos[p].name.clone();
        let ctx = || format!("optimising PTO '{name}'");
        let dev = device(case);
        let (c, k) = match (&case.sea, opt) {
            (SeaState::Regular { omega, .. }, PtoOptimize::Damping) => (
                dev.optimal_damping(*omega, p).ctx(ctx)?,
                dev.ptos[p].stiffness,
            ),
            (SeaState::Regular { omega, .. }, PtoOptimize::DampingStiffness) => {
                dev.optimal_reactive(*omega, p).ctx(ctx)?
            }
            (SeaState::Irregular { components, .. }, PtoOptimize::Damping) => (
                dev.optimal_damping_irregular(components, p).ctx(ctx)?.0,
                dev.ptos[p].stiffness,
            ),
            (SeaState::Irregular { .. }, PtoOptimize::DampingStiffness) => {
                return Err(CaseError::Invalid(format!(
                    "PTO '{name}': optimize = \"damping,stiffness\" needs a regular wave"
                )))
            }
        };
        case.system.ptos[p].damping = c;
        case.system.ptos[p].stiffness = k;
    }
    Ok(())
}

/// The frequency-domain [`Device`] of a case (its system plus the extra mass).
pub fn device(case: &Case) -> Device<'_> {
    let mut d = case.system.device();
    if let Some(m) = &case.extra_mass {
        d.extra_mass = m.clone();
    }
    d
}

/// The frequency-domain statistics (3.74)–(3.77) for a regular wave, (3.63) for a sea.
pub fn frequency(case: &Case) -> Result<Stats> {
    let dev = device(case);
    dev.validate()?;
    let n = dev.n();
    let np = dev.ptos.len();
    let extra = vec![
        PtoExtra {
            kind: "linear".into(),
            ..Default::default()
        };
        np
    ];
    if !case.drag.is_empty() {
        return frequency_with_drag(case, &dev, extra);
    }
    match &case.sea {
        SeaState::Regular {
            omega, amplitude, ..
        } => {
            let r = dev.respond(*omega, *amplitude)?;
            let amp: Vec<f64> = r.displacement.iter().map(|x| x.norm()).collect();
            Ok(Stats {
                std: amp.iter().map(|x| x / 2f64.sqrt()).collect(),
                phase_deg: r
                    .displacement
                    .iter()
                    .map(|x| Some(x.arg().to_degrees()))
                    .collect(),
                amplitude: amp,
                power: r.ptos.iter().map(|p| p.power).collect(),
                stroke_amplitude: r.ptos.iter().map(|p| p.displacement.norm()).collect(),
                stroke_std: r
                    .ptos
                    .iter()
                    .map(|p| p.displacement.norm() / 2f64.sqrt())
                    .collect(),
                extra,
                drag_power: None,
            })
        }
        SeaState::Irregular { components, .. } => {
            // Power and DOF spread as (3.63–3.64).
            let ip = dev.irregular_power(components)?;
            let mut stroke_var = vec![0.0; np];
            for (&w, &amp) in components.omega.iter().zip(&components.amplitude) {
                let r = dev.respond(w, amp)?;
                for (v, p) in stroke_var.iter_mut().zip(&r.ptos) {
                    *v += 0.5 * p.displacement.norm_sqr();
                }
            }
            let std: Vec<f64> = (0..n).map(|i| ip.displacement_std[i]).collect();
            let sstd: Vec<f64> = stroke_var.iter().map(|v| v.sqrt()).collect();
            Ok(Stats {
                amplitude: std.iter().map(|s| 2.0 * s).collect(),
                phase_deg: vec![None; n],
                std,
                power: ip.per_pto.clone(),
                stroke_amplitude: sstd.iter().map(|s| 2.0 * s).collect(),
                stroke_std: sstd,
                extra,
                drag_power: None,
            })
        }
    }
}

/// The frequency domain with quadratic drag: the drag terms replaced by their equivalent
/// linear dampers (describing function in a regular wave, stochastic linearisation in a sea,
/// MODEL.md §9), iterated to convergence (`wec_freq::drag`).
fn frequency_with_drag(case: &Case, dev: &Device<'_>, extra: Vec<PtoExtra>) -> Result<Stats> {
    let terms: Vec<_> = case.drag.iter().map(|d| d.term.clone()).collect();
    let components = case.sea.components();
    let r = dev.respond_with_drag(
        &terms,
        &components,
        &wec_freq::drag::DragLinearisationOptions::default(),
    )?;
    let n = dev.n();
    let regular = case.sea.is_regular();
    let stroke_size: Vec<f64> = dev
        .ptos
        .iter()
        .map(|p| {
            let var: f64 = r
                .displacement
                .iter()
                .map(|x| {
                    let y: num_complex::Complex64 = p
                        .direction
                        .iter()
                        .zip(x.iter())
                        .map(|(e, xi)| xi * *e)
                        .sum();
                    y.norm_sqr()
                })
                .sum();
            if regular {
                var.sqrt()
            } else {
                (0.5 * var).sqrt()
            }
        })
        .collect();
    let size: Vec<f64> = (0..n).map(|i| r.displacement_size[i]).collect();
    let (amplitude, std, stroke_amplitude, stroke_std, phase_deg) = if regular {
        (
            size.clone(),
            size.iter().map(|x| x / 2f64.sqrt()).collect(),
            stroke_size.clone(),
            stroke_size.iter().map(|x| x / 2f64.sqrt()).collect(),
            r.displacement[0]
                .iter()
                .map(|x| Some(x.arg().to_degrees()))
                .collect(),
        )
    } else {
        (
            size.iter().map(|s| 2.0 * s).collect(),
            size.clone(),
            stroke_size.iter().map(|s| 2.0 * s).collect(),
            stroke_size.clone(),
            vec![None; n],
        )
    };
    Ok(Stats {
        amplitude,
        std,
        phase_deg,
        power: r.pto_power.clone(),
        stroke_amplitude,
        stroke_std,
        extra,
        drag_power: Some(r.drag_power.iter().sum()),
    })
}

/// The state-space fit of a run, summarised.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct StateSpaceSummary {
    /// Model order.
    pub order: usize,
    /// Fit error.
    pub fit_error: f64,
    /// Whether every pole is stable.
    pub stable: bool,
    /// Largest pole real part.
    pub max_pole: f64,
}

/// The G optimisation of a hydraulic PTO.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct GOptimisation {
    /// The bracket [s/kg].
    pub range: [f64; 2],
    /// Runs evaluated.
    pub evaluations: usize,
    /// The optimum G [s/kg].
    pub optimum: f64,
    /// Relative tolerance in G.
    pub rel_tol: f64,
}

/// A hydraulic PTO's run (§3.7): summary, temperature iteration and the accepted control.
#[derive(Clone, Debug)]
pub struct HydraulicOutcome {
    /// Index of the PTO in the case.
    pub pto: usize,
    /// Time averages (3.93)–(3.94).
    pub summary: RunSummary,
    /// The Θ iteration.
    pub thermal: ThermalSolution<()>,
    /// Description of the PTO of the accepted run.
    pub description: String,
    /// The control parameter G of the accepted run [s/kg] (NaN for other machine laws).
    pub control_g: f64,
    /// Latching release factor R.
    pub latching_r: f64,
    /// The G optimisation, if asked for.
    pub optimisation: Option<GOptimisation>,
    /// Index of the PTO's first internal state in the run's PTO state vector (0 when it ran
    /// alone, its member offset in a set of force elements).
    pub state_offset: usize,
    /// Gas internal energy `U = (p1 V1 + p2 V2)/(γ − 1)` at `t = 0` and at the end of the
    /// accepted run [J] (the stored energy of the circuit, (3.93)–(3.94)).
    pub gas_energy: [f64; 2],
}

/// A finished time-domain run of a case.
#[derive(Clone, Debug)]
pub struct TimeRun {
    /// The solver's result (series, summary, warnings).
    pub result: SimulationResult,
    /// The convolution window used [s].
    pub memory_window: f64,
    /// Memory-function diagnostics.
    pub memory_diagnostics: MemoryDiagnostics,
    /// The state-space fit, if used.
    pub state_space: Option<StateSpaceSummary>,
    /// Description of the PTO the solver ran.
    pub pto_description: String,
    /// The hydraulic PTO's results, if the case has one.
    pub hydraulic: Option<HydraulicOutcome>,
    /// The time settings of the run.
    pub settings: TimeSettings,
    /// Whether mooring dampers were part of the solver's linear PTO.
    pub mooring_damped: bool,
    /// Per PTO, its mean power from its own work integral, when the PTOs ran as a set of
    /// force elements (saturation, declutching, end stops).
    pub member_powers: Option<Vec<f64>>,
    /// Per PTO, the impacts on its end stops (if it has them).
    pub end_stop_impacts: Vec<Option<usize>>,
    /// Mean power the drag terms take from the bodies [W], with `[[drag]]`.
    pub drag_power: Option<f64>,
}

/// Progress of an optimisation: (evaluation, parameter, value).
pub type Progress<'a> = &'a mut dyn FnMut(usize, f64, f64);

/// Run the time domain (3.84)–(3.85) on the `wec-time` Cummins solver: the assembly's n-DOF
/// memory-function matrix, all linear PTO parts (relative ones along `e_i − e_j`, (3.70))
/// and mooring dampers as one damping/stiffness pair, moorings' springs as extra stiffness,
/// and the case's nonlinear PTO (Coulomb/latching (3.92) or hydraulic §3.7) if any.
///
/// Averaging: as [`Averaging::Auto`] (after the ramp and the start-up transient, whole
/// periods), from `average_from` if given; a hydraulic PTO averages from t = 0 by default
/// (every run of its Θ iteration starts at its own mean gas state).
pub fn simulate(case: &Case, progress: Option<Progress<'_>>) -> Result<TimeRun> {
    simulate_shared(case, None, progress)
}

/// The memory functions (3.51) a time-domain run of `case` uses: they depend on the bodies
/// and their hydrodynamics only, not on the waves or the PTOs, so a sweep computes them once
/// and passes them to [`simulate_shared`] for every sea state.
pub fn memory_functions(case: &Case) -> Result<MemoryFunctions> {
    MemoryFunctions::compute(&case.system.assembly, &SimulationConfig::default().memory)
        .ctx(|| "memory functions".into())
}

/// As [`simulate`], with the memory functions given (from [`memory_functions`] of a case with
/// the same bodies) instead of computed: the same numbers, bit for bit.
pub fn simulate_shared(
    case: &Case,
    memory: Option<&MemoryFunctions>,
    progress: Option<Progress<'_>>,
) -> Result<TimeRun> {
    let Domain::Time(ts) = &case.domain else {
        return Err(CaseError::Invalid("not a time-domain case".into()));
    };
    let sys = &case.system;
    let asm = &sys.assembly;
    let n = asm.n_dofs();
    let nonlinear = (0..case.ptos.len()).find(|&p| case.ptos[p].kind != PtoKind::Linear);
    let hydraulic = nonlinear.filter(|&p| matches!(case.ptos[p].kind, PtoKind::Hydraulic(_)));
    let (mut c, k) = wec_freq::pto_matrices(&sys.ptos, n, None);
    let mooring_damped = sys.mooring_damping.iter().any(|&x| x != 0.0);
    c += &sys.mooring_damping;
    let linear_active = c.iter().chain(k.iter()).any(|&x| x != 0.0);
    let elements = case.ptos.iter().any(|p| p.elements.any()) || !case.drag.is_empty();
    // A hydraulic PTO with linear PTOs or dampers also runs as a set of force elements.
    let set_run = elements || (hydraulic.is_some() && linear_active);
    let config = sim_config(case, ts, hydraulic.is_some(), set_run);
    check_total_stiffness(case, &k)?;
    let computed;
    let memory = match memory {
        Some(m) => m,
        None => {
            computed =
                MemoryFunctions::compute(asm, &config.memory).ctx(|| "memory functions".into())?;
            &computed
        }
    };
    let wave = WaveInput::from(&case.sea);
    let sim = Simulation::with_memory(asm, memory, &wave, &config)?;
    let state_space = sim.state_space().map(|f| StateSpaceSummary {
        order: f.order,
        fit_error: f.fit_error,
        stable: f.stable,
        max_pole: f.max_pole,
    });
    let direction = |p: usize| -> Vec<f64> { sys.ptos[p].direction.iter().copied().collect() };
    let np = sys.ptos.len();
    let mut member_powers = None;
    let mut end_stop_impacts = vec![None; np];
    let mut drag_power = None;
    let (result, pto_description, hydraulic) = match nonlinear.map(|p| (p, &case.ptos[p].kind)) {
        Some((p, PtoKind::Hydraulic(spec))) if elements || linear_active => {
            // The hydraulic PTO with the other PTOs, drag, end stops and dampers, as one set
            // of force elements in every run of its Θ iteration.
            let build = |h: wec_time::hydraulic::HydraulicPto| {
                pto_set(case, &wave, ts, Some(h))
                    .map(|set| (set, p))
                    .map_err(|e| wec_time::TimeError::Invalid(e.to_string()))
            };
            let (run, outcome, set) =
                hydraulic_run_in_set(&sim, spec, p, &direction(p), progress, &build)?;
            let r = run.result;
            let mut out = set_outputs(case, &set, &r)?;
            // The hydraulic PTO's power is its own (3.93) over its averaging window.
            out.0[p] = outcome.summary.mean_power;
            (member_powers, drag_power, end_stop_impacts) = (Some(out.0), out.1, out.2);
            (r, set.describe(), Some(outcome))
        }
        _ if elements => {
            let set = pto_set(case, &wave, ts, None)?;
            let r = sim.run(&set).ctx(|| "time-domain run".into())?;
            let out = set_outputs(case, &set, &r)?;
            (member_powers, drag_power, end_stop_impacts) = (Some(out.0), out.1, out.2);
            (r, set.describe(), None)
        }
        None => {
            let pto = LinearPto::new(c, k)?;
            let r = sim.run(&pto).ctx(|| "time-domain run".into())?;
            (r, pto.describe(), None)
        }
        Some((p, PtoKind::Coulomb { force, latching_r })) => {
            let mut pto = coulomb(direction(p), *force, *latching_r)?;
            if linear_active {
                pto = pto.with_linear(LinearPto::new(c, k)?)?;
            }
            let r = sim.run(&pto).ctx(|| "time-domain run".into())?;
            (r, pto.describe(), None)
        }
        Some((p, PtoKind::Hydraulic(spec))) => {
            let (run, outcome) = hydraulic_run(&sim, spec, p, &direction(p), progress)?;
            let d = outcome.description.clone();
            (run.result, d, Some(outcome))
        }
        Some((_, PtoKind::Linear)) => unreachable!("filtered"),
    };
    Ok(TimeRun {
        result,
        memory_window: sim.memory_window(),
        memory_diagnostics: sim.memory_diagnostics().clone(),
        state_space,
        pto_description,
        hydraulic,
        settings: ts.clone(),
        mooring_damped,
        member_powers,
        end_stop_impacts,
        drag_power,
    })
}

/// What a run of the case's [`pto_set`] gives per PTO: its mean power from its own work
/// integral, the drag's mean power, and each PTO's end-stop impacts.
type SetOutputs = (Vec<f64>, Option<f64>, Vec<Option<usize>>);

/// The [`SetOutputs`] of the run `r` of `set` (made by [`pto_set`] for `case`).
fn set_outputs(case: &Case, set: &PtoSet, r: &SimulationResult) -> Result<SetOutputs> {
    let sys = &case.system;
    let np = sys.ptos.len();
    let powers = set.mean_powers(r)?;
    let drag = set
        .names()
        .iter()
        .position(|x| x == DRAG)
        .map(|k| powers[k]);
    let impacts = (0..np)
        .map(|p| {
            case.ptos[p].elements.end_stop.and_then(|_| {
                wec_time::EndStop::impacts_in(
                    &r.series,
                    &format!("{}{END_STOP}.end_stop_penetration", sys.ptos[p].name),
                )
            })
        })
        .collect();
    Ok((powers[..np].to_vec(), drag, impacts))
}

/// The solver settings of a time-domain case: its step, duration, ramp, radiation model and
/// window, averaging (a hydraulic PTO from t = 0), what is recorded (every step when the PTOs
/// run as a set of elements, only the first and last samples when the caller needs no series
/// ([`TimeSettings::series`]), else every `record_every`-th step), the extra mass and the
/// mooring springs.
fn sim_config(case: &Case, ts: &TimeSettings, hydraulic: bool, elements: bool) -> SimulationConfig {
    let sys = &case.system;
    let averaging = match (ts.average_from(), hydraulic) {
        (Some(t), _) => Averaging::WholePeriodsAfter(t),
        (None, true) => Averaging::From(0.0),
        (None, false) => Averaging::Auto,
    };
    SimulationConfig {
        dt: ts.dt(),
        duration: ts.duration(),
        radiation: match ts.radiation() {
            Radiation::Convolution => RadiationMethod::Convolution,
            Radiation::StateSpace => RadiationMethod::StateSpace,
        },
        memory_window: ts.memory_window(),
        ramp: (ts.ramp() > 0.0).then_some(ts.ramp()),
        averaging,
        // Force elements compute their powers from the recorded series; every other summary
        // (the hydraulic one included) comes from the solver's own states, and the
        // statistics of [`time_stats`] from its position statistics, except the first
        // harmonics of a regular wave and the sampled powers of several linear PTOs.
        record_every: if elements {
            1
        } else if !ts.series() && !stats_need_series(case, hydraulic) {
            usize::MAX
        } else {
            ts.record_every()
        },
        statistics_from: ts.ramp(),
        additional_mass: case.extra_mass.clone(),
        additional_stiffness: sys
            .mooring_stiffness
            .iter()
            .any(|&x| x != 0.0)
            .then(|| sys.mooring_stiffness.clone()),
        ..SimulationConfig::default()
    }
}

/// Whether [`time_stats`] needs the recorded series of a case run without force elements:
/// the first harmonics of a regular wave, or the powers of linear PTOs sampled from the
/// series (several PTOs, or mooring dampers, without a hydraulic PTO). Otherwise the
/// solver's summary has all it needs, and a caller without use for the series
/// ([`TimeSettings::with_series`]) records none.
fn stats_need_series(case: &Case, hydraulic: bool) -> bool {
    let sys = &case.system;
    matches!(case.sea, SeaState::Regular { .. })
        || (!hydraulic && (sys.ptos.len() > 1 || sys.mooring_damping.iter().any(|&x| x != 0.0)))
}

/// The time domain's stability rule of every door ([`wec_hydro::validate::check_total_stiffness`]):
/// on each DOF the hydrostatic stiffness plus the PTO springs `k_pto` (n × n, chosen
/// coefficients) and the mooring springs must not be negative.
fn check_total_stiffness(case: &Case, k_pto: &DMatrix<f64>) -> Result<()> {
    let sys = &case.system;
    let asm = &sys.assembly;
    let n = asm.n_dofs();
    let extra: Vec<f64> = (0..n)
        .map(|i| k_pto[(i, i)] + sys.mooring_stiffness[(i, i)])
        .collect();
    wec_hydro::validate::check_total_stiffness(
        &asm.hydrostatic_stiffness(),
        &extra,
        &asm.dof_labels(),
    )
    .map_err(crate::error::settings_error)
}

/// Replay an optimal control in the time domain (3.52): each PTO's optimal force, played
/// open loop along its direction ([`PrescribedForcePto`], ramped with the excitation), the
/// mooring dampers and the drag force, in the periodic sea the control was solved for; each
/// PTO's mean power from its own work integral. Sets `outcome.replay`.
/// `memory`: the case's memory functions if already computed (a sweep shares them).
pub fn simulate_control(
    case: &Case,
    outcome: &mut ControlOutcome,
    memory: Option<&MemoryFunctions>,
) -> Result<TimeRun> {
    let Domain::Time(ts) = &case.domain else {
        return Err(CaseError::Invalid("not a time-domain case".into()));
    };
    let sys = &case.system;
    let asm = &sys.assembly;
    let n = asm.n_dofs();
    let config = sim_config(case, ts, false, true);
    check_total_stiffness(case, &DMatrix::zeros(n, n))?;
    let computed;
    let memory = match memory {
        Some(m) => m,
        None => {
            computed =
                MemoryFunctions::compute(asm, &config.memory).ctx(|| "memory functions".into())?;
            &computed
        }
    };
    let wave = WaveInput::Components(outcome.sea.clone());
    let sim = Simulation::with_memory(asm, memory, &wave, &config)?;
    let state_space = sim.state_space().map(|f| StateSpaceSummary {
        order: f.order,
        fit_error: f.fit_error,
        stable: f.stable,
        max_pole: f.max_pole,
    });
    let np = sys.ptos.len();
    let mut set = PtoSet::new(n);
    let s = &outcome.solution;
    for (p, lp) in sys.ptos.iter().enumerate() {
        let amps = vec![s.force.iter().map(|f| f[p]).collect()];
        let pto = PrescribedForcePto::new(
            n,
            vec![outcome.directions[p].clone()],
            s.omega.clone(),
            amps,
            config.ramp,
        )?;
        set.push(&lp.name, Box::new(pto))?;
    }
    if !case.drag.is_empty() {
        let terms: Vec<_> = case.drag.iter().map(|d| d.term.clone()).collect();
        set.push(
            DRAG,
            Box::new(wec_time::DragForce::new(asm, &terms, &wave, config.ramp)?),
        )?;
    }
    let mooring_damped = sys.mooring_damping.iter().any(|&x| x != 0.0);
    if mooring_damped {
        set.push(
            "moorings",
            Box::new(LinearPto::new(
                sys.mooring_damping.clone(),
                DMatrix::zeros(n, n),
            )?),
        )?;
    }
    let r = sim
        .run(&set)
        .ctx(|| "time-domain replay of the optimal control".into())?;
    let powers = set.mean_powers(&r)?;
    let member_powers = powers[..np].to_vec();
    let drag_power = set
        .names()
        .iter()
        .position(|x| x == DRAG)
        .map(|k| powers[k]);
    let total: f64 = member_powers.iter().sum();
    outcome.replay = Some(Replay {
        mean_power_w: total,
        frequency_domain_w: s.power_mechanical,
        ratio: total / s.power_mechanical,
    });
    Ok(TimeRun {
        result: r,
        memory_window: sim.memory_window(),
        memory_diagnostics: sim.memory_diagnostics().clone(),
        state_space,
        pto_description: set.describe(),
        hydraulic: None,
        settings: ts.clone(),
        mooring_damped,
        member_powers: Some(member_powers),
        end_stop_impacts: vec![None; np],
        drag_power,
    })
}

/// Name of the drag member in a [`PtoSet`].
pub(crate) const DRAG: &str = "drag";

/// Suffix of the end-stop member of a PTO in a [`PtoSet`].
pub(crate) const END_STOP: &str = "_end_stop";

/// A Coulomb element of force `force` and release factor `r` along `direction`.
fn coulomb(direction: Vec<f64>, force: f64, r: f64) -> Result<CoulombPto> {
    let n = direction.len();
    let mut pto = CoulombPto::on_dof(n, 0, force, r)?;
    pto.element.direction = direction;
    pto.element.validate(n)?;
    Ok(pto)
}

/// The PTOs of a case as a set of force elements (each with its own work integral): every
/// PTO along its direction, wrapped in declutching (10.3) and saturation (10.1) as given,
/// its end stops (10.2) as a member of their own, the drag force and the mooring dampers.
/// Member `p` is the case's PTO `p`. A hydraulic PTO is `hydraulic` (the one of the current
/// run of its Θ iteration); it takes no saturation or declutching (its force is its
/// circuit's), end stops it does.
fn pto_set(
    case: &Case,
    wave: &WaveInput,
    ts: &TimeSettings,
    hydraulic: Option<wec_time::hydraulic::HydraulicPto>,
) -> Result<PtoSet> {
    let mut hydraulic = hydraulic;
    let sys = &case.system;
    let n = sys.assembly.n_dofs();
    let mut set = PtoSet::new(n);
    for (p, lp) in sys.ptos.iter().enumerate() {
        let dir: Vec<f64> = lp.direction.iter().copied().collect();
        let linear = LinearPto::from_ptos(std::slice::from_ref(lp), n, None)?;
        let has_linear = lp.damping != 0.0 || lp.stiffness != 0.0;
        let mut base: Box<dyn Pto> = match &case.ptos[p].kind {
            PtoKind::Linear => Box::new(linear),
            PtoKind::Coulomb { force, latching_r } => {
                let mut c = coulomb(dir.clone(), *force, *latching_r)?;
                if has_linear {
                    c = c.with_linear(linear)?;
                }
                Box::new(c)
            }
            PtoKind::Hydraulic(_) => {
                let el = &case.ptos[p].elements;
                if el.max_force.is_some() || el.declutch_within.is_some() {
                    return Err(CaseError::Invalid(format!(
                        "PTO '{}': max_force and declutch_within do not apply to a hydraulic \
                         PTO (its force is set by its circuit); end stops do",
                        lp.name
                    )));
                }
                let Some(h) = hydraulic.take() else {
                    return Err(CaseError::Invalid(format!(
                        "PTO '{}': only one hydraulic PTO per case",
                        lp.name
                    )));
                };
                if has_linear {
                    return Err(CaseError::Invalid(format!(
                        "PTO '{}': a hydraulic PTO takes no damping or stiffness of its own \
                         (add a second PTO on the same stroke)",
                        lp.name
                    )));
                }
                Box::new(h)
            }
        };
        let el = &case.ptos[p].elements;
        if let Some(x) = el.declutch_within {
            base = Box::new(Declutched::new(base, &dir, x)?);
        }
        if let Some(f) = el.max_force {
            base = Box::new(Saturated::new(base, &dir, f)?);
        }
        set.push(&lp.name, base)?;
    }
    for (p, lp) in sys.ptos.iter().enumerate() {
        if let Some(es) = &case.ptos[p].elements.end_stop {
            let dir: Vec<f64> = lp.direction.iter().copied().collect();
            set.push(
                &format!("{}{END_STOP}", lp.name),
                Box::new(EndStop::new(
                    &dir,
                    es.lower,
                    es.upper,
                    es.stiffness,
                    es.damping,
                )?),
            )?;
        }
    }
    if !case.drag.is_empty() {
        let terms: Vec<_> = case.drag.iter().map(|d| d.term.clone()).collect();
        set.push(
            DRAG,
            Box::new(wec_time::DragForce::new(
                &sys.assembly,
                &terms,
                wave,
                (ts.ramp() > 0.0).then_some(ts.ramp()),
            )?),
        )?;
    }
    if sys.mooring_damping.iter().any(|&x| x != 0.0) {
        set.push(
            "moorings",
            Box::new(LinearPto::new(
                sys.mooring_damping.clone(),
                DMatrix::zeros(n, n),
            )?),
        )?;
    }
    Ok(set)
}

/// Build the set of force elements around a hydraulic PTO (`(set, its index)`).
type SetBuilder<'a> = dyn Fn(
        wec_time::hydraulic::HydraulicPto,
    ) -> std::result::Result<(PtoSet, usize), wec_time::TimeError>
    + 'a;

/// As [`hydraulic_run`], the hydraulic PTO in the set `build` makes (other PTOs, drag, end
/// stops, dampers acting at the same time), its G optimised with the whole set.
fn hydraulic_run_in_set(
    sim: &Simulation,
    spec: &crate::model::HydraulicSpec,
    p: usize,
    direction: &[f64],
    progress: Option<Progress<'_>>,
    build: &SetBuilder<'_>,
) -> Result<(HydraulicRun, HydraulicOutcome, PtoSet)> {
    let thermal = ThermalOptions::default();
    let (config, optimisation) = choose_g(spec, progress, |c| {
        run_hydraulic_in_set(sim, c, direction, &thermal, build).map(|r| r.run.summary.mean_power)
    })?;
    let r = run_hydraulic_in_set(sim, &config, direction, &thermal, build)?;
    let offset = r.set.state_offset(r.member);
    let outcome = outcome_of(&r.run, &config, p, optimisation, offset);
    Ok((r.run, outcome, r.set))
}

/// The control G of a hydraulic PTO: its configuration as given, or with the G that
/// maximises `power(config)` in the bracket of `optimize_g` (Brent's method in ln G,
/// relative tolerance 2·10⁻³).
fn choose_g(
    spec: &crate::model::HydraulicSpec,
    progress: Option<Progress<'_>>,
    mut power: impl FnMut(
        &wec_time::hydraulic::HydraulicConfig,
    ) -> std::result::Result<f64, wec_time::hydraulic::HydraulicError>,
) -> Result<(wec_time::hydraulic::HydraulicConfig, Option<GOptimisation>)> {
    let mut config = spec.config;
    let mut optimisation = None;
    if let Some((lo, hi)) = spec.optimize_g {
        let mut count = 0usize;
        let mut progress = progress;
        let rel_tol = 2e-3;
        let m = optimize_control_g(
            |g| {
                let pw = power(&config.with_control_g(g)?)?;
                count += 1;
                if let Some(f) = progress.as_mut() {
                    f(count, g, pw);
                }
                Ok(pw)
            },
            lo,
            hi,
            rel_tol,
        )?;
        optimisation = Some(GOptimisation {
            range: [lo, hi],
            evaluations: m.evaluations,
            optimum: m.x,
            rel_tol,
        });
        config = config.with_control_g(m.x)?;
    }
    Ok((config, optimisation))
}

/// The [`HydraulicOutcome`] of an accepted hydraulic run (its states from `offset`).
fn outcome_of(
    run: &HydraulicRun,
    config: &wec_time::hydraulic::HydraulicConfig,
    p: usize,
    optimisation: Option<GOptimisation>,
    offset: usize,
) -> HydraulicOutcome {
    let end = &run.result.final_pto_state[offset..offset + wec_time::hydraulic::HYDRAULIC_STATES];
    HydraulicOutcome {
        pto: p,
        summary: run.summary,
        thermal: run.thermal.clone(),
        description: run.pto.describe(),
        control_g: config.machine.control_g().unwrap_or(f64::NAN),
        latching_r: config.latching_r,
        optimisation,
        state_offset: offset,
        gas_energy: [
            run.pto.stored_energy(&run.pto.initial_state()),
            run.pto.stored_energy(end),
        ],
    }
}

fn hydraulic_run(
    sim: &Simulation,
    spec: &crate::model::HydraulicSpec,
    p: usize,
    direction: &[f64],
    progress: Option<Progress<'_>>,
) -> Result<(HydraulicRun, HydraulicOutcome)> {
    let thermal = ThermalOptions::default();
    let (config, optimisation) = choose_g(spec, progress, |c| {
        run_hydraulic_along(sim, c, direction, &thermal).map(|r| r.summary.mean_power)
    })?;
    let run = run_hydraulic_along(sim, &config, direction, &thermal)?;
    let outcome = outcome_of(&run, &config, p, optimisation, 0);
    Ok((run, outcome))
}

/// Statistics of a time-domain run.
///
/// Mean PTO power over the solver's averaging window: the solver's exact integral when one
/// PTO is the only dissipator, else the trapezoid of `−f_p·ẏ_p` over the recorded samples of
/// the same window for each linear PTO, the rest of the solver's integral for the nonlinear
/// one; the hydraulic PTO's absorbed power is its own (3.93)–(3.94). In a regular wave the
/// amplitudes are first harmonics at the wave frequency over the last whole wave periods
/// after the ramp, in a sea `2σ`; standard deviations over all samples after the ramp.
pub fn time_stats(case: &Case, run: &TimeRun) -> Result<Stats> {
    let sys = &case.system;
    let n = sys.assembly.n_dofs();
    let res = &run.result;
    let series = &res.series;
    let t = &series.time;
    let ramp = run.settings.ramp();
    let (a0, a1) = (res.summary.averaging_start, res.summary.averaging_end);
    let strokes: Vec<(Vec<f64>, Vec<f64>)> = sys
        .ptos
        .iter()
        .map(|p| {
            let proj = |v: &Vec<Vec<f64>>| -> Vec<f64> {
                (0..t.len())
                    .map(|s| (0..n).map(|i| p.direction[i] * v[i][s]).sum())
                    .collect()
            };
            (proj(&series.position), proj(&series.velocity))
        })
        .collect();
    let linear_power = |p: usize| -> f64 {
        let lp = &sys.ptos[p];
        let (y, u) = &strokes[p];
        let f: Vec<f64> = (0..t.len())
            .map(|s| (lp.damping * u[s] + lp.stiffness * y[s]) * u[s])
            .collect();
        window_mean(t, &f, a0, a1)
    };
    let np = sys.ptos.len();
    let nonlinear = (0..np).find(|&p| case.ptos[p].kind != PtoKind::Linear);
    let power: Vec<f64> = if let Some(mp) = &run.member_powers {
        mp.clone()
    } else if let Some(h) = &run.hydraulic {
        (0..np)
            .map(|p| {
                if p == h.pto {
                    h.summary.mean_power
                } else {
                    0.0
                }
            })
            .collect()
    } else if np == 1 && !run.mooring_damped {
        vec![res.summary.mean_pto_power]
    } else if let Some(q) = nonlinear {
        // The solver's integral is exact; the linear PTOs' and dampers' shares are sampled.
        let mut rest = res.summary.mean_pto_power;
        let mut out = vec![0.0; np];
        for p in (0..np).filter(|&p| p != q) {
            out[p] = linear_power(p);
            rest -= out[p];
        }
        if run.mooring_damped {
            let md = &sys.mooring_damping;
            let f: Vec<f64> = (0..t.len())
                .map(|s| {
                    let v: Vec<f64> = (0..n).map(|i| series.velocity[i][s]).collect();
                    (0..n)
                        .flat_map(|i| (0..n).map(move |j| (i, j)))
                        .map(|(i, j)| v[i] * md[(i, j)] * v[j])
                        .sum()
                })
                .collect();
            rest -= window_mean(t, &f, a0, a1);
        }
        out[q] = rest;
        out
    } else {
        (0..np).map(linear_power).collect()
    };
    let after = |v: &[f64]| -> Vec<f64> {
        t.iter()
            .zip(v)
            .filter(|(&ti, _)| ti >= ramp - 1e-9)
            .map(|(_, &x)| x)
            .collect()
    };
    let std_of = |v: &[f64]| std_dev(&after(v));
    // The solver's position statistics over every step after the ramp, whenever the sea is
    // irregular: a summary must not depend on what a door chose to record (every step, every
    // k-th, only the ends — `wec run` records nothing without `csv`, Python keeps the series),
    // and the moments cover every step. A regular wave's first harmonics (and a run too
    // short for moments) use the recorded series, which every door then records alike.
    let regular = matches!(case.sea, SeaState::Regular { .. });
    let recorded = regular || res.summary.steps < 2;
    if regular && t.len() <= 2 && res.summary.steps >= 2 {
        return Err(CaseError::Invalid(
            "the first harmonics of a regular wave need the recorded series".into(),
        ));
    }
    let moments = &res.summary.position_statistics;
    let std: Vec<f64> = (0..n)
        .map(|i| {
            if recorded {
                std_of(&series.position[i])
            } else {
                moments.std(i)
            }
        })
        .collect();
    let stroke_std: Vec<f64> = if recorded {
        strokes.iter().map(|(y, _)| std_of(y)).collect()
    } else {
        sys.ptos
            .iter()
            .map(|p| {
                let d: Vec<f64> = p.direction.iter().copied().collect();
                moments.std_along(&d)
            })
            .collect()
    };
    let (amplitude, phase_deg, stroke_amplitude) = match &case.sea {
        SeaState::Regular { omega, .. } => {
            let w = *omega;
            let (start, end) = harmonic_window(case, run)?;
            let h = |v: &[f64]| first_harmonic(t, v, w, start, end);
            let amp: Vec<(f64, f64)> = (0..n).map(|i| h(&series.position[i])).collect();
            (
                amp.iter().map(|a| a.0).collect::<Vec<_>>(),
                amp.iter()
                    .map(|a| Some(a.1.to_degrees()))
                    .collect::<Vec<_>>(),
                strokes.iter().map(|(y, _)| h(y).0).collect::<Vec<_>>(),
            )
        }
        SeaState::Irregular { .. } => (
            std.iter().map(|s| 2.0 * s).collect(),
            vec![None; n],
            stroke_std.iter().map(|s| 2.0 * s).collect(),
        ),
    };
    let extra = (0..np)
        .map(|p| {
            let kind = case.ptos[p].kind.name().to_string();
            match (&run.hydraulic, &case.ptos[p].kind) {
                (Some(h), _) if h.pto == p => PtoExtra {
                    kind,
                    mean_machine_power: Some(h.summary.machine_power),
                    p1_mean_bar: Some(h.summary.p1_mean / 1e5),
                    p2_mean_bar: Some(h.summary.p2_mean / 1e5),
                    held_fraction: Some(h.summary.held_fraction),
                    events: Some(res.summary.events),
                    end_stop_impacts: None,
                },
                (_, PtoKind::Coulomb { .. }) => PtoExtra {
                    kind,
                    held_fraction: Some(res.summary.held_fraction),
                    events: Some(res.summary.events),
                    ..Default::default()
                },
                _ => PtoExtra {
                    kind,
                    ..Default::default()
                },
            }
        })
        .zip(&run.end_stop_impacts)
        .map(|(mut x, &i)| {
            x.end_stop_impacts = i;
            x
        })
        .collect();
    Ok(Stats {
        amplitude,
        std,
        phase_deg,
        power,
        stroke_amplitude,
        stroke_std,
        extra,
        drag_power: run.drag_power,
    })
}

/// The window `[start, end]` of the first harmonics in a regular wave: the last whole wave
/// periods after the ramp.
pub fn harmonic_window(case: &Case, run: &TimeRun) -> Result<(f64, f64)> {
    let SeaState::Regular { omega, .. } = &case.sea else {
        return Err(CaseError::Invalid("harmonics need a regular wave".into()));
    };
    let t = &run.result.series.time;
    let period = std::f64::consts::TAU / omega;
    let end = *t.last().unwrap_or(&0.0);
    let whole = ((end - run.settings.ramp()) / period).floor();
    if whole < 1.0 {
        return Err(CaseError::Invalid(format!(
            "the run has less than one wave period ({period:.4} s) after the ramp: lengthen duration"
        )));
    }
    Ok((end - whole * period, end))
}

/// The results of [`run`].
#[derive(Clone, Debug)]
pub struct Results {
    /// Per-DOF and per-PTO statistics.
    pub stats: Stats,
    /// The time-domain run, for a time-domain case.
    pub time: Option<TimeRun>,
    /// The optimal control, for a case with `[control]` (its replay set in the time domain).
    pub control: Option<ControlOutcome>,
}

/// Choose the PTO coefficients and run the case in its domain.
pub fn run(case: &mut Case, progress: Option<Progress<'_>>) -> Result<Results> {
    run_shared(case, None, progress)
}

/// As [`run`], with the time domain's memory functions given ([`simulate_shared`]).
pub fn run_shared(
    case: &mut Case,
    memory: Option<&MemoryFunctions>,
    progress: Option<Progress<'_>>,
) -> Result<Results> {
    if case.control.is_some() {
        let mut outcome = crate::control::solve(case)?;
        return match &case.domain {
            Domain::Frequency => Ok(Results {
                stats: crate::control::stats(case, &outcome),
                time: None,
                control: Some(outcome),
            }),
            Domain::Time(_) => {
                let tr = simulate_control(case, &mut outcome, memory)?;
                let mut stats = time_stats(case, &tr)?;
                for x in &mut stats.extra {
                    x.kind = "optimal".into();
                }
                // As in the frequency domain: the largest |displacement| and |stroke| (over
                // the averaging window) of the multi-harmonic motion.
                let series = &tr.result.series;
                let a0 = tr.result.summary.averaging_start;
                let peak = |v: &[f64]| -> f64 {
                    v.iter()
                        .zip(&series.time)
                        .filter(|(_, &t)| t >= a0 - 1e-9)
                        .fold(0.0f64, |m, (x, _)| m.max(x.abs()))
                };
                for (i, a) in stats.amplitude.iter_mut().enumerate() {
                    *a = peak(&series.position[i]);
                }
                for (p, a) in stats.stroke_amplitude.iter_mut().enumerate() {
                    let d = &outcome.directions[p];
                    let y: Vec<f64> = (0..series.time.len())
                        .map(|j| {
                            d.iter()
                                .enumerate()
                                .map(|(i, e)| e * series.position[i][j])
                                .sum()
                        })
                        .collect();
                    *a = peak(&y);
                }
                Ok(Results {
                    stats,
                    time: Some(tr),
                    control: Some(outcome),
                })
            }
        };
    }
    choose_pto_coefficients(case)?;
    match &case.domain {
        Domain::Frequency => Ok(Results {
            stats: frequency(case)?,
            time: None,
            control: None,
        }),
        Domain::Time(_) => {
            let tr = simulate_shared(case, memory, progress)?;
            Ok(Results {
                stats: time_stats(case, &tr)?,
                time: Some(tr),
                control: None,
            })
        }
    }
}

/// Incident wave power per metre of crest of the case's sea [W/m] (MODEL.md §1).
pub fn wave_power(case: &Case) -> f64 {
    let asm = &case.system.assembly;
    case.sea
        .power_per_metre(asm.depth(), asm.density(), asm.gravity())
}
