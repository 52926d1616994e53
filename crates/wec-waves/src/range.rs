//! The one range check of the workspace: every crate validates its numeric inputs with these
//! functions, so that every "out of range" message has the same form — the field, the value
//! received and the allowed range — whichever crate or front door (flags, case file) it comes
//! from.
//!
//! It lives in `wec-waves` because that is the lowest crate of the workspace (every other crate
//! depends on it); a separate crate for five functions and one error type would add a build
//! unit without adding a boundary.
//!
//! ```
//! use wec_waves::range::{positive, RangeError};
//! assert_eq!(positive("dt", 0.1).unwrap(), 0.1);
//! let e: RangeError = positive("dt", -1.0).unwrap_err();
//! assert_eq!(e.to_string(), "dt = -1 is out of range: expected a finite number > 0");
//! ```

use thiserror::Error;

/// A value outside its allowed range: names the field, the value and the range.
#[derive(Clone, Debug, PartialEq, Eq, Error)]
#[error("{field} = {value} is out of range: expected {allowed}")]
pub struct RangeError {
    /// Name of the field, flag or key (e.g. `"dt"`, `"--dt"`, `"pto 'float' damping"`).
    pub field: String,
    /// The value received, formatted.
    pub value: String,
    /// The allowed range in words (e.g. `"a finite number > 0"`).
    pub allowed: String,
}

impl RangeError {
    /// An error for `field = value`, allowed `allowed`.
    pub fn new(field: &str, value: impl std::fmt::Display, allowed: &str) -> Self {
        RangeError {
            field: field.to_string(),
            value: value.to_string(),
            allowed: allowed.to_string(),
        }
    }

    /// The same error with the field renamed (e.g. a library field to a CLI flag).
    pub fn renamed(mut self, field: &str) -> Self {
        self.field = field.to_string();
        self
    }
}

/// A finite number `> 0`.
pub fn positive(field: &str, v: f64) -> Result<f64, RangeError> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(RangeError::new(field, v, "a finite number > 0"))
    }
}

/// Longest wave period accepted [s]: 10⁵ s (a day and more; beyond every sea, swell or
/// tide), so that wave power, wavelength and capture width stay finite numbers.
pub const MAX_WAVE_PERIOD: f64 = 1e5;
/// Smallest and largest wave amplitude or height accepted [m]: 1 µm to 10 km (outside, the
/// powers under- or overflow to 0/0 or ∞).
pub const WAVE_HEIGHT_RANGE: (f64, f64) = (1e-6, 1e4);

/// A wave period [s]: finite, `> 0` and at most [`MAX_WAVE_PERIOD`].
pub fn wave_period(field: &str, v: f64) -> Result<f64, RangeError> {
    if v.is_finite() && v > 0.0 && v <= MAX_WAVE_PERIOD {
        Ok(v)
    } else {
        Err(RangeError::new(
            field,
            v,
            &format!("a wave period > 0 and <= {MAX_WAVE_PERIOD:e} s"),
        ))
    }
}

/// A wave amplitude or height [m] within [`WAVE_HEIGHT_RANGE`].
pub fn wave_height(field: &str, v: f64) -> Result<f64, RangeError> {
    let (lo, hi) = WAVE_HEIGHT_RANGE;
    if v.is_finite() && (lo..=hi).contains(&v) {
        Ok(v)
    } else {
        Err(RangeError::new(
            field,
            v,
            &format!("a wave amplitude or height from {lo:e} to {hi:e} m"),
        ))
    }
}

/// A finite number `≥ 0`.
pub fn non_negative(field: &str, v: f64) -> Result<f64, RangeError> {
    if v.is_finite() && v >= 0.0 {
        Ok(v)
    } else {
        Err(RangeError::new(field, v, "a finite number >= 0"))
    }
}

/// Any finite number.
pub fn finite(field: &str, v: f64) -> Result<f64, RangeError> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(RangeError::new(field, v, "a finite number"))
    }
}

/// A finite number `≥ lo`.
pub fn at_least(field: &str, v: f64, lo: f64) -> Result<f64, RangeError> {
    if v.is_finite() && v >= lo {
        Ok(v)
    } else {
        Err(RangeError::new(
            field,
            v,
            &format!("a finite number >= {lo}"),
        ))
    }
}

/// A finite number in the closed interval `[lo, hi]`.
pub fn in_range(field: &str, v: f64, lo: f64, hi: f64) -> Result<f64, RangeError> {
    if v.is_finite() && v >= lo && v <= hi {
        Ok(v)
    } else {
        Err(RangeError::new(
            field,
            v,
            &format!("a finite number from {lo} to {hi}"),
        ))
    }
}

/// An integer `≥ lo`.
pub fn count_at_least(field: &str, v: usize, lo: usize) -> Result<usize, RangeError> {
    if v >= lo {
        Ok(v)
    } else {
        Err(RangeError::new(field, v, &format!("an integer >= {lo}")))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn messages_name_field_value_and_range() {
        assert_eq!(positive("a", 1.5), Ok(1.5));
        assert!(positive("a", 0.0).is_err());
        assert!(positive("a", f64::INFINITY).is_err());
        assert_eq!(non_negative("b", 0.0), Ok(0.0));
        assert_eq!(
            non_negative("b", -2.0).unwrap_err().to_string(),
            "b = -2 is out of range: expected a finite number >= 0"
        );
        assert!(finite("c", f64::NAN).is_err());
        assert_eq!(at_least("r", 1.0, 1.0), Ok(1.0));
        assert!(at_least("r", 0.5, 1.0).is_err());
        assert_eq!(in_range("x", 2.0, 1.0, 3.0), Ok(2.0));
        assert_eq!(
            in_range("x", 4.0, 1.0, 3.0).unwrap_err().to_string(),
            "x = 4 is out of range: expected a finite number from 1 to 3"
        );
        assert!(count_at_least("k", 0, 1).is_err());
        assert_eq!(
            positive("dt", -1.0)
                .unwrap_err()
                .renamed("--dt")
                .to_string(),
            "--dt = -1 is out of range: expected a finite number > 0"
        );
    }
}
