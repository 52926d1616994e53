//! Error type of the `wec-waves` crate.
//!
//! Every error names the offending field, the value received and the allowed range, so that a
//! caller (e.g. the CLI) can print it as is.

use thiserror::Error;

/// Errors returned by the validated constructors and the `try_` functions of this crate.
#[derive(Debug, Error)]
pub enum WavesError {
    /// A numeric parameter is outside its allowed range (or is NaN / infinite).
    #[error("invalid {field} = {value}: must be {allowed}")]
    InvalidParameter {
        /// Name of the field or argument, e.g. `"hs"` or `"omega[3]"`.
        field: String,
        /// The value received.
        value: f64,
        /// Human-readable allowed range, e.g. `"finite and > 0 m"`.
        allowed: String,
    },
    /// A value outside its allowed range (the shared check of [`crate::range`]).
    #[error(transparent)]
    Range(#[from] crate::range::RangeError),
    /// A tabulated spectrum is structurally invalid (too few points, non-increasing ω, …).
    #[error("invalid tabulated spectrum: {0}")]
    InvalidTable(String),
    /// A line of a CSV spectrum file could not be parsed.
    #[error("CSV line {line}: {message}")]
    Csv {
        /// 1-based line number in the input.
        line: usize,
        /// What is wrong with that line.
        message: String,
    },
    /// A job refused up front because it would exceed a resource limit (memory, size); the
    /// message gives the estimate and the limit.
    #[error("{0}")]
    Resource(String),
    /// Reading a file or stream failed.
    #[error("I/O error reading {what}: {source}")]
    Io {
        /// What was being read (a path or "reader").
        what: String,
        /// The underlying error.
        #[source]
        source: std::io::Error,
    },
}

impl WavesError {
    /// Shorthand for [`WavesError::InvalidParameter`].
    pub fn invalid(field: impl Into<String>, value: f64, allowed: impl Into<String>) -> Self {
        WavesError::InvalidParameter {
            field: field.into(),
            value,
            allowed: allowed.into(),
        }
    }
}

/// Checks that `value` is finite and strictly positive ([`crate::range::positive`], with the
/// unit in the allowed range).
pub(crate) fn require_positive(field: &str, value: f64, unit: &str) -> Result<f64, WavesError> {
    crate::range::positive(field, value)
        .map_err(|e| WavesError::invalid(field, value, format!("{} {unit}", e.allowed)))
}

/// Checks that `value` is finite and non-negative ([`crate::range::non_negative`]).
pub(crate) fn require_non_negative(field: &str, value: f64, unit: &str) -> Result<f64, WavesError> {
    crate::range::non_negative(field, value)
        .map_err(|e| WavesError::invalid(field, value, format!("{} {unit}", e.allowed)))
}
