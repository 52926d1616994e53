//! Errors of the boundary-element crate.

use thiserror::Error;

/// An error building a mesh, reading a mesh file or setting up a BEM problem.
#[derive(Debug, Error)]
pub enum BemError {
    /// A parameter outside its allowed range; names the field, the value and the range.
    #[error("{field} = {value} is out of range: {allowed}")]
    OutOfRange {
        /// Name of the field or option.
        field: String,
        /// The value given, formatted.
        value: String,
        /// The allowed range, in words.
        allowed: String,
    },
    /// A required setting is missing or a setting does not apply; the message names it.
    #[error("{0}")]
    Input(String),
    /// A mesh that cannot be used (open, inward-facing, above the water, degenerate, …).
    #[error("invalid mesh: {0}")]
    Mesh(String),
    /// A malformed mesh file; names the file and the 1-based line (0 = whole file).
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
    /// A problem refused before allocating because it exceeds a resource limit (memory); the
    /// message gives the estimate and the limit.
    #[error("{0}")]
    Resource(String),
    /// The linear system could not be solved (singular matrix, non-finite entries).
    #[error("solver failure: {0}")]
    Solver(String),
}

impl BemError {
    /// Shorthand for [`BemError::OutOfRange`].
    pub fn out_of_range(field: &str, value: impl std::fmt::Display, allowed: &str) -> Self {
        BemError::OutOfRange {
            field: field.to_string(),
            value: value.to_string(),
            allowed: allowed.to_string(),
        }
    }
}

impl From<wec_waves::RangeError> for BemError {
    fn from(e: wec_waves::RangeError) -> Self {
        BemError::OutOfRange {
            field: e.field,
            value: e.value,
            allowed: e.allowed,
        }
    }
}

/// `value` if finite and strictly positive ([`wec_waves::range::positive`]).
pub fn require_positive(field: &str, value: f64) -> Result<f64, BemError> {
    Ok(wec_waves::range::positive(field, value)?)
}

/// `value` if at least `min` ([`wec_waves::range::count_at_least`]).
pub fn require_count(field: &str, value: usize, min: usize) -> Result<usize, BemError> {
    Ok(wec_waves::range::count_at_least(field, value, min)?)
}
