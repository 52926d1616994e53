//! Results of a run: recorded time series, CSV output and summary statistics
//! (MODEL.md §2, §5, §7; (3.28), (3.29), (3.30), (3.63), (3.93)–(3.94)).

use std::io::Write;

use crate::error::{TimeError, Warning};

/// Recorded time series (one sample every `record_every` steps).
///
/// Per-DOF series are indexed `[dof][sample]`. Units: positions m (rad for rotations),
/// velocities m/s (rad/s), accelerations m/s² (rad/s²), forces N (N·m), power W.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct TimeSeries {
    /// DOF labels (`"heave"`, `"float_heave"`, …).
    pub dof_labels: Vec<String>,
    /// True for rotational DOFs (roll, pitch, yaw).
    pub rotational: Vec<bool>,
    /// Times [s].
    pub time: Vec<f64>,
    /// Positions ξ.
    pub position: Vec<Vec<f64>>,
    /// Velocities ξ'.
    pub velocity: Vec<Vec<f64>>,
    /// Accelerations ξ''.
    pub acceleration: Vec<Vec<f64>>,
    /// Excitation force f_e (3.62).
    pub excitation: Vec<Vec<f64>>,
    /// Radiation memory force `∫ g(t−τ) ξ'(τ) dτ` (enters (3.52) with a minus sign).
    pub radiation_memory: Vec<Vec<f64>>,
    /// Total PTO force f_PTO (smooth + Coulomb/holding force).
    pub pto_force: Vec<Vec<f64>>,
    /// Instantaneous PTO power `−f_PTO · ξ'` (3.29, 3.93) [W].
    pub pto_power: Vec<f64>,
    /// Instantaneous absorbed power `(f_e + f_r − f_hydrostatic) · ξ'` (3.28) [W].
    pub absorbed_power: Vec<f64>,
    /// True where the Coulomb stroke is held still (stick phase).
    pub held: Vec<bool>,
    /// Names of the PTO internal states (with units).
    pub pto_state_names: Vec<String>,
    /// PTO internal states `[state][sample]`.
    pub pto_states: Vec<Vec<f64>>,
    /// Names of the PTO extra outputs (with units).
    pub pto_output_names: Vec<String>,
    /// PTO extra outputs `[output][sample]`.
    pub pto_outputs: Vec<Vec<f64>>,
}

fn units(rot: bool) -> (&'static str, &'static str, &'static str, &'static str) {
    if rot {
        ("rad", "rad_per_s", "rad_per_s2", "Nm")
    } else {
        ("m", "m_per_s", "m_per_s2", "N")
    }
}

impl TimeSeries {
    /// Number of samples.
    pub fn len(&self) -> usize {
        self.time.len()
    }

    /// True when nothing was recorded.
    pub fn is_empty(&self) -> bool {
        self.time.is_empty()
    }

    /// CSV column names, with units: `time_s`, `heave_m`, `heave_velocity_m_per_s`,
    /// `heave_acceleration_m_per_s2`, `heave_excitation_N`, `heave_radiation_memory_N`,
    /// `heave_pto_force_N`, …, `pto_power_W`, `absorbed_power_W`, `held`, then the PTO's
    /// state and output names.
    pub fn column_names(&self) -> Vec<String> {
        let mut c = vec!["time_s".to_string()];
        for (l, &r) in self.dof_labels.iter().zip(&self.rotational) {
            let (p, v, a, f) = units(r);
            c.push(format!("{l}_{p}"));
            c.push(format!("{l}_velocity_{v}"));
            c.push(format!("{l}_acceleration_{a}"));
            c.push(format!("{l}_excitation_{f}"));
            c.push(format!("{l}_radiation_memory_{f}"));
            c.push(format!("{l}_pto_force_{f}"));
        }
        c.push("pto_power_W".into());
        c.push("absorbed_power_W".into());
        c.push("held".into());
        c.extend(self.pto_state_names.iter().cloned());
        c.extend(self.pto_output_names.iter().cloned());
        c
    }

    /// Write the series as CSV (header [`TimeSeries::column_names`], one row per sample,
    /// full `f64` round-trip precision).
    pub fn write_csv<W: Write>(&self, mut w: W) -> Result<(), TimeError> {
        let io = |e| TimeError::Io {
            file: "writer".into(),
            source: e,
        };
        writeln!(w, "{}", self.column_names().join(",")).map_err(io)?;
        let mut line = String::new();
        for k in 0..self.len() {
            line.clear();
            line.push_str(&format!("{}", self.time[k]));
            for d in 0..self.dof_labels.len() {
                for s in [
                    &self.position,
                    &self.velocity,
                    &self.acceleration,
                    &self.excitation,
                    &self.radiation_memory,
                    &self.pto_force,
                ] {
                    line.push_str(&format!(",{}", s[d][k]));
                }
            }
            line.push_str(&format!(
                ",{},{},{}",
                self.pto_power[k],
                self.absorbed_power[k],
                u8::from(self.held[k])
            ));
            for s in self.pto_states.iter().chain(&self.pto_outputs) {
                line.push_str(&format!(",{}", s[k]));
            }
            writeln!(w, "{line}").map_err(io)?;
        }
        Ok(())
    }

    /// Write the CSV to `path` by the output-file policy of [`wec_waves::files`] (a regular
    /// file is replaced atomically; devices and FIFOs are written in place).
    pub fn write_csv_file(&self, path: &std::path::Path) -> Result<(), TimeError> {
        let mut buf = Vec::new();
        self.write_csv(&mut buf)?;
        wec_waves::files::write_file(path, &buf).map_err(|e| TimeError::Io {
            file: path.display().to_string(),
            source: e,
        })
    }
}

/// Estimated bytes of the arrays of a run of `steps` steps of an `n_dofs` model recording
/// every `record_every`-th step: the precomputed excitation at whole and half steps
/// (`2·(steps + 1)·n` `f64`) and the recorded [`TimeSeries`] (`steps/record_every + 2`
/// samples of `4 + 6·n` columns; PTO state and output columns, unknown before the run, add a
/// few more). The dominant arrays only, so a refusal is never a false alarm.
pub fn run_memory_estimate(steps: usize, n_dofs: usize, record_every: usize) -> u64 {
    let (s, n) = (steps as u64, n_dofs as u64);
    let excitation = 2u64.saturating_mul(s.saturating_add(1)).saturating_mul(n);
    let samples = s / record_every.max(1) as u64 + 2;
    let recorded = samples.saturating_mul(4 + 6 * n);
    excitation.saturating_add(recorded).saturating_mul(8)
}

/// Refuse a run whose [`run_memory_estimate`] exceeds the memory limit
/// ([`wec_waves::limits`]), before anything is allocated for it.
pub(crate) fn check_run_memory(
    steps: usize,
    n_dofs: usize,
    record_every: usize,
) -> Result<(), TimeError> {
    wec_waves::limits::check_memory(
        &format!(
            "a time-domain run of {steps} steps ({n_dofs} DOF(s), recording every {record_every})"
        ),
        run_memory_estimate(steps, n_dofs, record_every),
        "excitation and recorded series, 8 bytes per number; a larger time step or record \
         interval, or a shorter duration, needs less",
    )
    .map_err(|e| TimeError::Resource(e.to_string()))
}

/// Summary statistics of a run over the averaging window `[averaging_start, averaging_end]`.
#[derive(Clone, Debug, PartialEq)]
pub struct Summary {
    /// Time step [s].
    pub dt: f64,
    /// Number of steps.
    pub steps: usize,
    /// Simulated duration [s] (`steps · dt`).
    pub duration: f64,
    /// Start of the averaging window [s].
    pub averaging_start: f64,
    /// End of the averaging window [s].
    pub averaging_end: f64,
    /// Mean PTO power (3.29, 3.93–3.94) [W]: exact integral of `−f_PTO · ξ'` over the window
    /// (integrated with the states), divided by its length.
    pub mean_pto_power: f64,
    /// Mean absorbed power (3.28) [W], same quadrature.
    pub mean_absorbed_power: f64,
    /// Standard deviation of the instantaneous PTO power over the recorded samples in the
    /// window [W].
    pub pto_power_std: f64,
    /// Largest |ξ| per DOF over the recorded samples in the window [m or rad].
    pub max_displacement: Vec<f64>,
    /// Largest |ξ'| per DOF over the recorded samples in the window [m/s or rad/s].
    pub max_velocity: Vec<f64>,
    /// Fraction of the window during which the Coulomb stroke was held.
    pub held_fraction: f64,
    /// Number of stick–slip events (stops and releases) in the whole run.
    pub events: usize,
    /// Frequency-domain power (3.30) / (3.63) of the same components for a linear PTO [W]
    /// (`None` for a non-linear PTO or calm water).
    pub frequency_domain_power: Option<f64>,
    /// Mean and covariance of the positions over every step end from
    /// [`crate::SimulationConfig::statistics_from`] (whatever `record_every`).
    pub position_statistics: PositionStatistics,
}

/// Mean and covariance of the positions ξ over the step ends `t_k = k h ≥ from` (every step,
/// whatever is recorded), accumulated by the solver with Welford's update
/// (`δ = ξ_k − ξ̄_{k−1}`, `ξ̄_k = ξ̄_{k−1} + δ/k`, `C += δ (ξ_k − ξ̄_k)ᵀ`): the population
/// statistics of the samples, as [`TimeSeries`] at `record_every = 1` would give them.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct PositionStatistics {
    /// First time included [s].
    pub from: f64,
    /// Number of step ends included.
    pub samples: usize,
    /// Mean position per DOF [m or rad].
    pub mean: Vec<f64>,
    /// Population covariance `Σ_k (ξ_k − ξ̄)(ξ_k − ξ̄)ᵀ / samples`, row-major n × n
    /// (symmetric) [m², m·rad, rad²].
    pub covariance: Vec<f64>,
}

impl PositionStatistics {
    /// Population standard deviation of the coordinate `dᵀξ` (a DOF: `d = e_i`; a relative
    /// stroke: `e_i − e_j`), `√(dᵀ C d)` [m or rad]; NaN without samples.
    pub fn std_along(&self, d: &[f64]) -> f64 {
        let n = self.mean.len();
        if self.samples == 0 || d.len() != n {
            return f64::NAN;
        }
        let mut v = 0.0;
        for i in 0..n {
            for j in 0..n {
                v += d[i] * self.covariance[i * n + j] * d[j];
            }
        }
        v.max(0.0).sqrt()
    }

    /// Population standard deviation of DOF `i` [m or rad]; NaN without samples.
    pub fn std(&self, i: usize) -> f64 {
        let n = self.mean.len();
        if self.samples == 0 || i >= n {
            return f64::NAN;
        }
        self.covariance[i * n + i].max(0.0).sqrt()
    }
}

/// Kind of a stick–slip event.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum EventKind {
    /// The stroke velocity reached zero and the stroke is held (`|f_h| ≤ R Φ`).
    Stop,
    /// The stroke velocity reached zero and the motion reversed at once (`|f_h| > R Φ`).
    Reversal,
    /// A held stroke was released (`|f_h|` reached `R Φ`).
    Release,
}

/// A located stick–slip event.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Event {
    /// Time [s] (located inside the step to 10⁻¹⁰ dt).
    pub time: f64,
    /// What happened.
    pub kind: EventKind,
    /// Stroke position `dᵀξ` at the event [m or rad].
    pub stroke: f64,
    /// Force on the stroke `f_h` (3.92) at the event [N] (after the event for a stop).
    pub force: f64,
    /// Coulomb level Φ at the event [N].
    pub level: f64,
}

/// The energy audit of a whole run, from `t = 0` to its end (solver module docs,
/// "Bookkeeping"): every work integral integrated with the states by the same RK4 steps.
///
/// Balance (3.52 multiplied by `ξ'`): `W_e − W_r − W_a − W_PTO = ΔE_kin + ΔE_pot`, where
/// `W_PTO` holds everything the PTO forces take (dissipated, converted, or stored in PTO
/// springs, gas and end stops) and `W_r` the radiated energy (with state-space radiation
/// also the energy still held in its states).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct EnergyAudit {
    /// Work of the antisymmetric parts of `M + A(∞) + M_PTO` and `K` (non-reciprocal data)
    /// `W_a = ∫ ξ'ᵀ[½(A − Aᵀ) ξ'' + ½(K − Kᵀ) ξ] dt` [J] (0 for symmetric matrices).
    pub non_reciprocal_work: f64,
    /// Work of the excitation force `W_e = ∫ f_e · ξ' dt` [J].
    pub excitation_work: f64,
    /// Work of the bodies on the radiation memory force `W_r = ∫ f_m · ξ' dt` [J].
    pub radiation_work: f64,
    /// Absorbed energy `∫ (f_e + f_r − K_h ξ) · ξ' dt` (3.28) [J].
    pub absorbed_work: f64,
    /// Energy taken by the PTO forces `W_PTO = ∫ −f_PTO · ξ' dt` (3.29) [J].
    pub pto_work: f64,
    /// Kinetic energy `½ ξ'ᵀ (M + A(∞) + M_PTO) ξ'` at the start and the end [J].
    pub kinetic_energy: [f64; 2],
    /// Potential energy `½ ξᵀ (K_h + K_extra) ξ` at the start and the end [J].
    pub potential_energy: [f64; 2],
}

impl EnergyAudit {
    /// Change of the bodies' kinetic plus potential energy over the run [J].
    pub fn mechanical_change(&self) -> f64 {
        self.kinetic_energy[1] - self.kinetic_energy[0] + self.potential_energy[1]
            - self.potential_energy[0]
    }

    /// `W_e − W_r − W_a − W_PTO − ΔE_kin − ΔE_pot` [J]: zero but for the integrator's
    /// error.
    pub fn residual(&self) -> f64 {
        self.excitation_work
            - self.radiation_work
            - self.non_reciprocal_work
            - self.pto_work
            - self.mechanical_change()
    }
}

/// Everything a run returns.
#[derive(Clone, Debug)]
pub struct SimulationResult {
    /// Recorded series.
    pub series: TimeSeries,
    /// Summary statistics.
    pub summary: Summary,
    /// Warnings of the set-up and the run (with numbers).
    pub warnings: Vec<Warning>,
    /// Final PTO internal states.
    pub final_pto_state: Vec<f64>,
    /// PTO internal states at the start of the averaging window (whatever `record_every`).
    pub averaging_start_pto_state: Vec<f64>,
    /// Largest value of each PTO internal state at the step ends of the averaging window
    /// (e.g. the largest HP pressure of the hydraulic PTO, whatever `record_every`).
    pub pto_state_max: Vec<f64>,
    /// For a PTO with a Coulomb element along `d`: the largest `|dᵀξ|` [m, rad] and
    /// `|dᵀξ'|` [m/s, rad/s] of its stroke at the step starts of the averaging window
    /// (whatever `record_every`); `None` without a Coulomb element.
    pub coulomb_stroke_max: Option<[f64; 2]>,
    /// Stick–slip events in time order (at most the first 10⁶ are kept).
    pub events: Vec<Event>,
    /// The energy audit of the whole run.
    pub energy: EnergyAudit,
    /// Right-hand-side evaluations of the run (the solver's unit of cost: four per RK4 step,
    /// plus those of the event location).
    pub rhs_evaluations: u64,
    /// Evaluations of the forces alone for an event function (the holding force against
    /// the release level while held): cheaper than a right-hand side.
    pub event_force_evaluations: u64,
}
