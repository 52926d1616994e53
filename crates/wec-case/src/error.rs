//! The error type of the case library.

use std::path::PathBuf;

use thiserror::Error;

/// An error building or running a case.
///
/// Errors in a case file carry the file and, where the item is known, its line
/// ([`CaseError::Input`]); errors of the physics crates pass through unchanged so that they
/// keep naming the field, the value and the allowed range.
#[derive(Debug, Error)]
pub enum CaseError {
    /// Invalid input in a case file, at `file:line` (`line` 0: the whole file).
    #[error("{}{}: {message}", file.display(), line.map(|l| format!(":{l}")).unwrap_or_default())]
    Input {
        /// The case file.
        file: PathBuf,
        /// 1-based line of the item at fault, if known.
        line: Option<usize>,
        /// What is wrong (names the key, the value and the allowed values or range).
        message: String,
    },
    /// Invalid input outside a file (e.g. a case built from command-line values).
    #[error("{0}")]
    Invalid(String),
    /// A value out of range (the shared range check).
    #[error(transparent)]
    Range(#[from] wec_waves::RangeError),
    /// Waves.
    #[error(transparent)]
    Waves(#[from] wec_waves::WavesError),
    /// Hydrodynamic data.
    #[error(transparent)]
    Hydro(#[from] wec_hydro::HydroError),
    /// Frequency-domain model.
    #[error(transparent)]
    Freq(#[from] wec_freq::FreqError),
    /// Time-domain model.
    #[error(transparent)]
    Time(#[from] wec_time::TimeError),
    /// The hydraulic PTO.
    #[error(transparent)]
    Hydraulic(#[from] wec_time::hydraulic::HydraulicError),
    /// An error with what was being done when it happened.
    #[error("{context}: {source}")]
    Context {
        /// What was being done.
        context: String,
        /// The error.
        #[source]
        source: Box<CaseError>,
    },
}

impl CaseError {
    /// An error with context (e.g. `"memory functions"`).
    pub fn context(self, context: impl Into<String>) -> Self {
        CaseError::Context {
            context: context.into(),
            source: Box::new(self),
        }
    }
}

/// A rule of `wec_hydro::validate` about the settings of a case (coverage of the sea state,
/// total stiffness) as a case error without the "invalid hydrodynamic data" prefix: the data
/// are fine, the settings are not.
pub fn settings_error(e: wec_hydro::HydroError) -> CaseError {
    match e {
        wec_hydro::HydroError::Invalid(m) => CaseError::Invalid(m),
        other => CaseError::Hydro(other),
    }
}

/// Add context to a result.
pub trait Context<T> {
    /// Wrap the error with `context`.
    fn ctx(self, context: impl FnOnce() -> String) -> Result<T, CaseError>;
}

impl<T, E: Into<CaseError>> Context<T> for Result<T, E> {
    fn ctx(self, context: impl FnOnce() -> String) -> Result<T, CaseError> {
        self.map_err(|e| e.into().context(context()))
    }
}
