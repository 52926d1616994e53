//! Summary of a run of the hydraulic PTO (chapter §3.7.4–3.7.6, Eqs 3.93–3.94): the time
//! averages `P̄ = Δt⁻¹ ∫ P dt` (3.94) of the absorbed power `P(t) = Φ |ξ'|` (3.93), of the
//! machine power `P_m = (p1 − p2) q_m`, of the gas pressures and temperatures, and the
//! extremes; filled by [`super::HydraulicPto::summary`] from the PTO's quadrature states.

use super::circuit::HydraulicConfig;
use super::error::HydraulicError;
use super::gas::GasCharge;
use super::thermal::GasAverages;

/// Time averages and extremes of a run.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RunSummary {
    /// Averaging window length `Δt = t_f − t_0` [s].
    pub duration: f64,
    /// Mean power absorbed from the buoy `P̄` [W] (3.93–3.94); with losses `k > 0` it
    /// includes the loss power.
    pub mean_power: f64,
    /// Mean power dissipated by the circuit losses `k q³` [W] (0 when `k = 0`).
    pub loss_power: f64,
    /// Mean power to the hydraulic machine `P̄_m` [W], `P_m = (p1 − p2) q_m`.
    pub machine_power: f64,
    /// Standard deviation of `P_m(t)` [W].
    pub machine_power_std: f64,
    /// Mean HP pressure [Pa].
    pub p1_mean: f64,
    /// Mean LP pressure [Pa].
    pub p2_mean: f64,
    /// Largest HP pressure [Pa].
    pub p1_max: f64,
    /// Mean HP gas temperature [K].
    pub t1_mean: f64,
    /// Mean LP gas temperature [K].
    pub t2_mean: f64,
    /// Mean Coulomb force `Φ̄ = Sc (p̄1 − p̄2)` [N].
    pub force_mean: f64,
    /// Mean ram flow `q̄` [m³/s].
    pub ram_flow_mean: f64,
    /// Mean machine flow `q̄_m` [m³/s].
    pub machine_flow_mean: f64,
    /// Largest excursion `max |ξ|` [m].
    pub max_displacement: f64,
    /// Largest speed `max |ξ'|` [m/s].
    pub max_velocity: f64,
    /// Fraction of the window the buoy is held (stick or latched).
    pub held_fraction: f64,
    /// Change of the gas internal energy over the window `ΔU` [J].
    pub stored_energy_change: f64,
    /// Energy-balance residual `(P̄ − P̄_loss − P̄_m − ΔU/Δt) / P̄` (0 for an exact integration).
    pub energy_balance_error: f64,
    /// Control parameter `G` [s/kg] of the linear machine law, if that law is used.
    pub control_g: Option<f64>,
}

impl RunSummary {
    /// `σ(P_m) / P̄_m`.
    pub fn machine_power_std_ratio(&self) -> f64 {
        self.machine_power_std / self.machine_power
    }

    /// The gas averages the temperature iteration needs.
    pub fn gas_averages(&self) -> GasAverages {
        GasAverages {
            t1_mean: self.t1_mean,
            t2_mean: self.t2_mean,
            dp_mean: self.p1_mean - self.p2_mean,
        }
    }
}

/// Error if the HP gas volume `vol1` [m³] leaves `(0, V0)` or a pressure exceeds the limit.
pub fn check_gas(
    config: &HydraulicConfig,
    charge: &GasCharge,
    t: f64,
    vol1: f64,
) -> Result<(), HydraulicError> {
    let (p1, p2) = config.accumulators.pressures(charge, vol1);
    check_gas_pressures(config, t, vol1, p1, p2)
}

/// As [`check_gas`] for given pressures `p1`, `p2` [Pa] (the states of the run, which follow
/// the isentropes to ~10⁻⁷; no `powf`, so it can run after every step).
pub fn check_gas_pressures(
    config: &HydraulicConfig,
    t: f64,
    vol1: f64,
    p1: f64,
    p2: f64,
) -> Result<(), HydraulicError> {
    let acc = &config.accumulators;
    let err = |which, p: f64, vol| HydraulicError::GasExhausted {
        which,
        time: t,
        pressure_bar: p / 1e5,
        volume: vol,
        v0: acc.v0,
        m1: acc.m1,
        m2: acc.m2,
        p_max_bar: config.max_pressure / 1e5,
    };
    if !vol1.is_finite() {
        return Err(HydraulicError::Solver(format!(
            "non-finite HP gas volume {vol1} at t = {t} s"
        )));
    }
    if p1.is_nan() || p1 > config.max_pressure {
        return Err(err("HP", p1, vol1));
    }
    if p2.is_nan() || p2 > config.max_pressure {
        return Err(err("LP", p2, acc.v0 - vol1));
    }
    Ok(())
}
