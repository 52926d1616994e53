//! Summary of a run of the hydraulic PTO (chapter §3.7.4–3.7.6, Eqs 3.93–3.94).
//!
//! [`RunRecorder`] is fed one [`HydraulicSample`] per time step and integrates, by the
//! trapezoidal rule between consecutive samples, the absorbed power `P(t) = Φ |ξ'|` (3.93)
//! (plus the loss power `k q³` when `k > 0`), the machine power `P_m = (p1 − p2) q_m`, the gas
//! pressures and temperatures, and the fraction of time the buoy is held. The time averages are
//! (3.94), `P̄ = Δt⁻¹ ∫ P dt` over the recorded window.

use super::circuit::HydraulicConfig;
use super::error::HydraulicError;
use super::gas::GasCharge;
use super::thermal::GasAverages;

/// The state of the buoy and the circuit at one instant.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HydraulicSample {
    /// Time [s].
    pub t: f64,
    /// Heave displacement ξ [m].
    pub displacement: f64,
    /// Heave velocity ξ' [m/s].
    pub velocity: f64,
    /// HP gas volume `V1` [m³].
    pub vol1: f64,
    /// Whether the buoy is held (valves closed, stick phase) at this instant.
    pub held: bool,
}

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

#[derive(Clone, Copy, Debug, Default)]
struct Point {
    t: f64,
    p_abs: f64,
    p_loss: f64,
    p_m: f64,
    p1: f64,
    p2: f64,
    t1: f64,
    t2: f64,
    q: f64,
    q_m: f64,
    held: f64,
}

/// Integrates the time averages of a run from its samples.
#[derive(Clone, Debug)]
pub struct RunRecorder {
    config: HydraulicConfig,
    charge: GasCharge,
    first: Option<(f64, f64)>,
    prev: Option<Point>,
    last_vol1: f64,
    sums: [f64; 11],
    max_disp: f64,
    max_vel: f64,
    p1_max: f64,
}

impl RunRecorder {
    /// A recorder for the circuit `config` charged with `charge`.
    pub fn new(config: HydraulicConfig, charge: GasCharge) -> Self {
        RunRecorder {
            config,
            charge,
            first: None,
            prev: None,
            last_vol1: f64::NAN,
            sums: [0.0; 11],
            max_disp: 0.0,
            max_vel: 0.0,
            p1_max: 0.0,
        }
    }

    /// Check a gas volume against exhaustion and the pressure limit.
    pub fn check_gas(&self, t: f64, vol1: f64) -> Result<(), HydraulicError> {
        check_gas(&self.config, &self.charge, t, vol1)
    }

    /// Add the sample at the end of the next step (samples must be in increasing time).
    pub fn push(&mut self, s: &HydraulicSample) -> Result<(), HydraulicError> {
        self.check_gas(s.t, s.vol1)?;
        let c = &self.config;
        let acc = &c.accumulators;
        let (p1, p2) = acc.pressures(&self.charge, s.vol1);
        let (t1, t2) = acc.temperatures(&self.charge, s.vol1);
        let phi = c.ram_area * (p1 - p2).max(0.0);
        let q = c.ram_flow(s.velocity);
        let q_m = c.machine.flow(c.ram_area, p1 - p2);
        let p_loss = c.loss_k * q * q * q;
        let pt = Point {
            t: s.t,
            p_abs: phi * s.velocity.abs() + p_loss,
            p_loss,
            p_m: (p1 - p2).max(0.0) * q_m,
            p1,
            p2,
            t1,
            t2,
            q,
            q_m,
            held: if s.held { 1.0 } else { 0.0 },
        };
        if let Some(prev) = self.prev {
            let h = s.t - prev.t;
            if h.is_nan() || h <= 0.0 {
                return Err(HydraulicError::Solver(format!(
                    "samples out of order: t = {} after t = {}",
                    s.t, prev.t
                )));
            }
            let a = [
                prev.p_abs,
                prev.p_loss,
                prev.p_m,
                prev.p_m * prev.p_m,
                prev.p1,
                prev.p2,
                prev.t1,
                prev.t2,
                prev.q,
                prev.q_m,
                prev.held,
            ];
            let b = [
                pt.p_abs,
                pt.p_loss,
                pt.p_m,
                pt.p_m * pt.p_m,
                pt.p1,
                pt.p2,
                pt.t1,
                pt.t2,
                pt.q,
                pt.q_m,
                pt.held,
            ];
            for k in 0..11 {
                self.sums[k] += 0.5 * h * (a[k] + b[k]);
            }
        } else {
            self.first = Some((s.t, s.vol1));
        }
        self.prev = Some(pt);
        self.last_vol1 = s.vol1;
        self.max_disp = self.max_disp.max(s.displacement.abs());
        self.max_vel = self.max_vel.max(s.velocity.abs());
        self.p1_max = self.p1_max.max(p1);
        Ok(())
    }

    /// The summary of the samples pushed so far (at least two are needed).
    pub fn finish(&self) -> Result<RunSummary, HydraulicError> {
        let (t0, vol1_0) = self
            .first
            .ok_or_else(|| HydraulicError::Solver("no samples recorded".into()))?;
        let prev = self.prev.expect("prev set with first");
        let dur = prev.t - t0;
        if dur.is_nan() || dur <= 0.0 {
            return Err(HydraulicError::Solver(
                "at least two samples are needed for a summary".into(),
            ));
        }
        let m: Vec<f64> = self.sums.iter().map(|s| s / dur).collect();
        let acc = &self.config.accumulators;
        let du = acc.stored_energy(&self.charge, self.last_vol1)
            - acc.stored_energy(&self.charge, vol1_0);
        let (p_abs, p_loss, p_m) = (m[0], m[1], m[2]);
        let var = (m[3] - p_m * p_m).max(0.0);
        Ok(RunSummary {
            duration: dur,
            mean_power: p_abs,
            loss_power: p_loss,
            machine_power: p_m,
            machine_power_std: var.sqrt(),
            p1_mean: m[4],
            p2_mean: m[5],
            p1_max: self.p1_max,
            t1_mean: m[6],
            t2_mean: m[7],
            force_mean: self.config.ram_area * (m[4] - m[5]),
            ram_flow_mean: m[8],
            machine_flow_mean: m[9],
            max_displacement: self.max_disp,
            max_velocity: self.max_vel,
            held_fraction: m[10],
            stored_energy_change: du,
            energy_balance_error: if p_abs > 0.0 {
                (p_abs - p_loss - p_m - du / dur) / p_abs
            } else {
                0.0
            },
            control_g: self.config.machine.control_g(),
        })
    }
}

/// Error if the HP gas volume `vol1` [m³] leaves `(0, V0)` or a pressure exceeds the limit.
pub fn check_gas(
    config: &HydraulicConfig,
    charge: &GasCharge,
    t: f64,
    vol1: f64,
) -> Result<(), HydraulicError> {
    let acc = &config.accumulators;
    let (p1, p2) = acc.pressures(charge, vol1);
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
