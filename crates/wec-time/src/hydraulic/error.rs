//! Errors of the hydraulic power take-off (MODEL.md §7).

use thiserror::Error;

/// An error configuring or running the hydraulic PTO of §3.7.
///
/// Every variant names the offending field (or accumulator), the value and the allowed
/// range, so that the CLI can print it as is.
#[derive(Debug, Error)]
pub enum HydraulicError {
    /// A parameter outside its allowed range.
    #[error("{field} = {value} is out of range: {allowed}")]
    OutOfRange {
        /// Name of the field (the CLI flag names are used where one exists).
        field: String,
        /// The value given, formatted.
        value: String,
        /// The allowed range, in words.
        allowed: String,
    },
    /// The total gas volume cannot hold the gas masses at the target temperature without
    /// exceeding the pressure limit (ideal gas, `V_i = m_i R T / p_i`).
    #[error(
        "gas-volume = {v0} m³ is too small for gas masses {m1} kg (HP) + {m2} kg (LP) at \
         {temperature} K: the gas needs more than {needed:.4} m³ to stay below the pressure \
         limit {p_max_bar} bar (allowed: gas-volume > {needed:.4} m³)"
    )]
    GasVolumeTooSmall {
        /// The total gas volume V0 given [m³].
        v0: f64,
        /// HP gas mass [kg].
        m1: f64,
        /// LP gas mass [kg].
        m2: f64,
        /// Gas temperature used for the check [K].
        temperature: f64,
        /// Smallest admissible V0 [m³].
        needed: f64,
        /// Pressure limit [bar].
        p_max_bar: f64,
    },
    /// During a run the gas of one accumulator was compressed beyond the pressure limit
    /// (or its volume reached zero): V0 is too small for the pressures the sea state drives.
    #[error(
        "the {which} accumulator reached {pressure_bar:.1} bar (gas volume {volume:.4} m³) at \
         t = {time:.1} s, above the pressure limit {p_max_bar} bar: gas-volume = {v0} m³ is too \
         small for gas masses {m1} kg + {m2} kg at the pressures reached (allowed: a larger \
         gas-volume, larger gas masses, or a higher max-pressure)"
    )]
    GasExhausted {
        /// `"HP"` or `"LP"`.
        which: &'static str,
        /// Time of the event [s].
        time: f64,
        /// Gas pressure reached [bar] (infinite when the gas volume reached zero).
        pressure_bar: f64,
        /// Gas volume of that accumulator [m³].
        volume: f64,
        /// Total gas volume [m³].
        v0: f64,
        /// HP gas mass [kg].
        m1: f64,
        /// LP gas mass [kg].
        m2: f64,
        /// Pressure limit [bar].
        p_max_bar: f64,
    },
    /// The iteration on the entropy constants Θ_i did not bring the mean gas temperatures
    /// within tolerance of the target.
    #[error(
        "gas temperature iteration did not converge in {iterations} iterations: mean \
         temperatures {t1:.2} K (HP) and {t2:.2} K (LP), target {target} K ± {tolerance} K"
    )]
    ThermalNotConverged {
        /// Iterations done.
        iterations: usize,
        /// Last mean HP temperature [K].
        t1: f64,
        /// Last mean LP temperature [K].
        t2: f64,
        /// Target temperature [K].
        target: f64,
        /// Tolerance [K].
        tolerance: f64,
    },
    /// An inconsistency reported by the hydraulic bookkeeping (samples out of order, …).
    #[error("{0}")]
    Solver(String),
    /// An error of the time-domain solver the PTO runs in.
    #[error(transparent)]
    Time(#[from] crate::error::TimeError),
}

impl HydraulicError {
    /// Shorthand for [`HydraulicError::OutOfRange`].
    pub fn out_of_range(field: &str, value: impl std::fmt::Display, allowed: &str) -> Self {
        HydraulicError::OutOfRange {
            field: field.to_string(),
            value: value.to_string(),
            allowed: allowed.to_string(),
        }
    }
}

impl From<wec_waves::RangeError> for HydraulicError {
    fn from(e: wec_waves::RangeError) -> Self {
        HydraulicError::OutOfRange {
            field: e.field,
            value: e.value,
            allowed: e.allowed,
        }
    }
}

/// `value` finite and `> 0` ([`wec_waves::range::positive`]).
pub(crate) fn positive(field: &str, value: f64) -> Result<f64, HydraulicError> {
    Ok(wec_waves::range::positive(field, value)?)
}

/// `value` finite and `≥ 0` ([`wec_waves::range::non_negative`]).
pub(crate) fn non_negative(field: &str, value: f64) -> Result<f64, HydraulicError> {
    Ok(wec_waves::range::non_negative(field, value)?)
}
