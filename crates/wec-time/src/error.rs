//! Errors and warnings of the time-domain crate.

use thiserror::Error;

/// An error setting up or running a time-domain simulation.
#[derive(Debug, Error)]
pub enum TimeError {
    /// A parameter outside its allowed range; names the field, the value and the range.
    #[error("{field} = {value} is out of range: {allowed}")]
    OutOfRange {
        /// Name of the field or flag.
        field: String,
        /// The value given, formatted.
        value: String,
        /// The allowed range, in words.
        allowed: String,
    },
    /// Inconsistent input (mismatched sizes, a PTO for the wrong number of DOFs, …).
    #[error("invalid input: {0}")]
    Invalid(String),
    /// The integration produced a non-finite value (diverged).
    #[error("simulation diverged at t = {t} s: {what} is not finite")]
    NonFinite {
        /// Time [s] at which it was detected.
        t: f64,
        /// The quantity that is not finite.
        what: String,
    },
    /// The run grew without bound: the bodies' mechanical energy exceeded the divergence
    /// bound (a margin over the energy the waves could have delivered, see
    /// [`crate::solver`], "Divergence detection"); the run was stopped.
    #[error(
        "simulation diverged at step {step} (t = {t:.6} s): the mechanical energy of the bodies, \
         {energy:.4e} J, exceeds {margin}× the energy the waves could have delivered by then \
         plus the initial energy ({bound:.4e} J); the largest displacement is {displacement:.4e} \
         ({dof}); likely cause: {cause}"
    )]
    Diverged {
        /// Step index at which the bound was found exceeded.
        step: usize,
        /// Time [s] of that step.
        t: f64,
        /// Mechanical energy `½ ξ'ᵀ(M + A(∞))ξ' + ½ max(0, ξᵀKξ)` [J] at that step.
        energy: f64,
        /// The energy the waves could have delivered plus the initial energy [J].
        bound: f64,
        /// The margin over `bound` that was exceeded.
        margin: f64,
        /// The largest |displacement| [m or rad] at that step.
        displacement: f64,
        /// The DOF with that displacement and its unit (`"heave, m"`).
        dof: String,
        /// The likely cause, in words, with numbers.
        cause: String,
    },
    /// The PTO reported an invalid internal state (e.g. a negative gas volume).
    #[error("PTO state invalid at t = {t} s: {message}")]
    PtoState {
        /// Time [s].
        t: f64,
        /// The PTO's message.
        message: String,
    },
    /// The state-space fit of the radiation memory failed.
    #[error("state-space radiation fit failed: {0}")]
    Fit(String),
    /// Writing an output failed.
    #[error("{file}: {source}")]
    Io {
        /// File path as given (or "writer").
        file: String,
        /// Underlying error.
        #[source]
        source: std::io::Error,
    },
    /// A run refused before allocating because it exceeds a resource limit (memory); the
    /// message gives the estimate and the limit.
    #[error("{0}")]
    Resource(String),
}

impl TimeError {
    /// Shorthand for [`TimeError::OutOfRange`].
    pub fn out_of_range(field: &str, value: impl std::fmt::Display, allowed: &str) -> Self {
        TimeError::OutOfRange {
            field: field.to_string(),
            value: value.to_string(),
            allowed: allowed.to_string(),
        }
    }
}

impl From<wec_waves::RangeError> for TimeError {
    fn from(e: wec_waves::RangeError) -> Self {
        TimeError::OutOfRange {
            field: e.field,
            value: e.value,
            allowed: e.allowed,
        }
    }
}

/// Check that `value` is finite and strictly positive ([`wec_waves::range::positive`]).
pub fn positive(field: &str, value: f64) -> Result<f64, TimeError> {
    Ok(wec_waves::range::positive(field, value)?)
}

/// Check that `value` is finite ([`wec_waves::range::finite`]).
pub fn finite(field: &str, value: f64) -> Result<f64, TimeError> {
    Ok(wec_waves::range::finite(field, value)?)
}

/// What a [`Warning`] is about, for programmatic checks.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum WarningKind {
    /// B(ω) has not decayed at the last known frequency: the memory function depends on the
    /// assumed tail.
    DampingNotDecayed,
    /// A(∞) was not given and was estimated from (3.48).
    AddedMassInfinityEstimated,
    /// The convolution window is shorter than the suggested one.
    WindowShort,
    /// The memory function has not decayed within the computed horizon.
    MemoryNotDecayed,
    /// The time step resolves the shortest wave period (or a system frequency) poorly.
    CoarseStep,
    /// The duration is not a whole number of time steps (it was rounded).
    DurationRounded,
    /// The state-space fit did not reach the requested accuracy.
    FitInaccurate,
    /// The averaging window could not be made a whole number of repeat periods.
    AveragingWindow,
    /// Too many stick–slip events in one step (the step was finished without further events).
    EventLimit,
}

/// A warning: the run proceeds, but the user should know (with numbers).
#[derive(Clone, Debug, PartialEq)]
pub struct Warning {
    /// Category.
    pub kind: WarningKind,
    /// Human-readable message with the numbers that triggered it.
    pub message: String,
}

impl Warning {
    /// A warning of `kind` with `message`.
    pub fn new(kind: WarningKind, message: impl Into<String>) -> Self {
        Warning {
            kind,
            message: message.into(),
        }
    }
}

impl std::fmt::Display for Warning {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.message)
    }
}
