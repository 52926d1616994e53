//! Errors of the hydrodynamics crate.

use thiserror::Error;

/// An error building, reading or checking hydrodynamic data.
#[derive(Debug, Error)]
pub enum HydroError {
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
    /// Inconsistent data (mismatched sizes, unsorted frequencies, …).
    #[error("invalid hydrodynamic data: {0}")]
    Invalid(String),
    /// A malformed input file; names the file and the line (1-based).
    #[error("{file}:{line}: {message}")]
    Parse {
        /// File path as given.
        file: String,
        /// 1-based line number (0 when the whole file is at fault).
        line: usize,
        /// What is wrong.
        message: String,
    },
    /// An I/O failure on a named file.
    #[error("{file}: {source}")]
    Io {
        /// File path as given.
        file: String,
        /// Underlying error.
        #[source]
        source: std::io::Error,
    },
}

impl HydroError {
    /// Shorthand for [`HydroError::OutOfRange`].
    pub fn out_of_range(field: &str, value: impl std::fmt::Display, allowed: &str) -> Self {
        HydroError::OutOfRange {
            field: field.to_string(),
            value: value.to_string(),
            allowed: allowed.to_string(),
        }
    }
}

impl From<wec_waves::RangeError> for HydroError {
    fn from(e: wec_waves::RangeError) -> Self {
        HydroError::OutOfRange {
            field: e.field,
            value: e.value,
            allowed: e.allowed,
        }
    }
}

/// Check that `value` is finite and strictly positive ([`wec_waves::range::positive`]).
pub fn require_positive(field: &str, value: f64) -> Result<f64, HydroError> {
    Ok(wec_waves::range::positive(field, value)?)
}
