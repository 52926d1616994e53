//! The hydraulic circuit as a [`Pto`] of the Cummins solver (MODEL.md §7; chapter §3.7.4–3.7.6).
//!
//! Force decomposition (see [`crate::pto`]):
//! - Coulomb element on the heave DOF with level `Φ = Sc (p1 − p2)` (state dependent) and
//!   release factor `R` (3.92, §3.7.6);
//! - smooth part: the pressure losses `−k Sc³ ξ'|ξ'|` of (3.88) (zero by default);
//! - added mass: the fluid inertia `I Sc²` of (3.88) (zero by default). The fluid column moves
//!   with the buoy whenever the buoy moves and is still when the buoy is held, where the
//!   acceleration is zero anyway, so a constant added mass is exact.
//!
//! Internal states `z` (integrated by the solver with the body):
//!
//! | index | state | unit | derivative |
//! |---|---|---|---|
//! | 0 | HP gas volume `V1` | m³ | `V1' = q_m − Sc |ξ'|` (3.90) |
//! | 1 | HP pressure `p1` | Pa | `−γ p1 V1' / V1` |
//! | 2 | LP pressure `p2` | Pa | `+γ p2 V1' / V2`, `V2 = V0 − V1` |
//! | 3 | absorbed energy `∫ Φ |ξ'| dt` (+ losses) | J | (3.93) |
//! | 4 | machine energy `∫ P_m dt` | J | `(p1 − p2) q_m` |
//! | 5 | `∫ P_m² dt` | W² s | for σ(P_m) |
//! | 6, 7 | `∫ p1 dt`, `∫ p2 dt` | Pa s | |
//! | 8, 9 | `∫ T1 dt`, `∫ T2 dt` | K s | `T_i = p_i v_i / R` |
//! | 10 | pumped volume `∫ q dt` | m³ | `Sc |ξ'|` |
//! | 11 | loss energy `∫ k q³ dt` | J | |
//!
//! The pressures are carried as states, integrated from the differential form of the
//! isentrope `p_i v_i^γ = Θ_i` (`dp_i/p_i = −γ dV_i/V_i`), rather than evaluated as
//! `Θ_i v_i^{−γ}`: this avoids two `powf` per right-hand side (half the cost of a run) and is
//! exact to the integrator's order — `p_i V_i^γ` stays constant to 3e-7 relative over a
//! 2-hour run at dt = 0.1 s (2e-8 at 0.05 s: fourth order), and the energy identity `dU/dt = (p1 − p2)(q − q_m)` holds identically for
//! `U = Σ p_i V_i/(γ − 1)`. The quadrature states make the run's time averages exact to the
//! integrator's order (no sampling error at stick–slip events); [`HydraulicPto::summary`]
//! turns two snapshots of `z` into a [`RunSummary`].

use nalgebra::DMatrix;

use super::circuit::HydraulicConfig;
use super::error::HydraulicError;
use super::gas::{GasCharge, GasState};
use super::results::{check_gas, check_gas_pressures, RunSummary};
use crate::error::TimeError;
use crate::pto::{CoulombElement, Pto};

/// Number of internal states of [`HydraulicPto`].
pub const HYDRAULIC_STATES: usize = 12;

/// Index of the HP gas volume `V1` [m³] in the internal state vector.
pub const STATE_VOL1: usize = 0;
/// Index of the HP pressure `p1` [Pa].
pub const STATE_P1: usize = 1;
/// Index of the LP pressure `p2` [Pa].
pub const STATE_P2: usize = 2;
/// Index of the absorbed energy `∫ P dt` [J] (3.93).
pub const STATE_ABSORBED_ENERGY: usize = 3;
/// Index of the machine energy `∫ P_m dt` [J].
pub const STATE_MACHINE_ENERGY: usize = 4;

/// Statistics of the body motion over an averaging window (from the solver).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct MotionStats {
    /// Fraction of the window the stroke is held.
    pub held_fraction: f64,
    /// Largest `|ξ|` [m].
    pub max_displacement: f64,
    /// Largest `|ξ'|` [m/s].
    pub max_velocity: f64,
}

/// The hydraulic PTO of Fig. 3.14 acting along a stroke direction `d` of an `n`-DOF model:
/// one DOF (heave, `d = e_k`) or the relative motion of two bodies (`d = e_i − e_j`, (3.70)).
/// The ram velocity is `u = dᵀξ'` and its force `Sc (p1 − p2)` (plus losses) acts as `f d`.
#[derive(Clone, Debug, PartialEq)]
pub struct HydraulicPto {
    /// Circuit parameters.
    pub config: HydraulicConfig,
    /// Entropy constants Θ1, Θ2.
    pub charge: GasCharge,
    /// HP gas volume at `t = 0` [m³].
    pub initial_vol1: f64,
    n: usize,
    dof: usize,
    d: Vec<f64>,
}

impl HydraulicPto {
    /// The PTO on a single-DOF (heave) model, charged with `charge`, starting from HP gas
    /// volume `initial_vol1` [m³] (must lie in `(0, V0)` with both pressures below the limit).
    pub fn new(
        config: HydraulicConfig,
        charge: GasCharge,
        initial_vol1: f64,
    ) -> Result<Self, HydraulicError> {
        Self::on_dof(1, 0, config, charge, initial_vol1)
    }

    /// The PTO starting from a gas state (e.g. [`super::Accumulators::state_at`]); the charge is
    /// the one that puts the gas at that state.
    pub fn from_state(config: HydraulicConfig, state: &GasState) -> Result<Self, HydraulicError> {
        let charge = config.accumulators.charge_for(state);
        Self::new(config, charge, state.vol1)
    }

    /// The PTO acting on DOF `dof` of an `n`-DOF model.
    pub fn on_dof(
        n: usize,
        dof: usize,
        config: HydraulicConfig,
        charge: GasCharge,
        initial_vol1: f64,
    ) -> Result<Self, HydraulicError> {
        let d = crate::elements::dof_direction(n, dof)?;
        Self::along(&d, config, charge, initial_vol1)
    }

    /// The PTO acting along the stroke direction `direction` (length `n`, finite, not all
    /// zero): `e_k` for DOF k, `e_i − e_j` between two bodies (3.70).
    pub fn along(
        direction: &[f64],
        config: HydraulicConfig,
        charge: GasCharge,
        initial_vol1: f64,
    ) -> Result<Self, HydraulicError> {
        config.validate()?;
        let n = direction.len();
        crate::pto::CoulombElement {
            direction: direction.to_vec(),
            release_factor: config.latching_r,
        }
        .validate(n)?;
        let dof = direction
            .iter()
            .position(|&x| x != 0.0)
            .expect("validated: not all zero");
        for (f, v) in [("theta1", charge.theta1), ("theta2", charge.theta2)] {
            super::error::positive(f, v)?;
        }
        let v0 = config.accumulators.v0;
        if !(initial_vol1 > 0.0 && initial_vol1 < v0) {
            return Err(HydraulicError::out_of_range(
                "initial HP gas volume",
                initial_vol1,
                &format!("0 < V1 < gas-volume = {v0} m³"),
            ));
        }
        check_gas(&config, &charge, 0.0, initial_vol1)?;
        Ok(HydraulicPto {
            config,
            charge,
            initial_vol1,
            n,
            dof,
            d: direction.to_vec(),
        })
    }

    /// The first DOF index the ram acts on (the DOF itself for a one-DOF stroke).
    pub fn dof(&self) -> usize {
        self.dof
    }

    /// The stroke direction `d`.
    pub fn direction(&self) -> &[f64] {
        &self.d
    }

    /// Stroke velocity `u = dᵀξ'`.
    #[inline]
    fn stroke_velocity(&self, v: &[f64]) -> f64 {
        self.d.iter().zip(v).map(|(a, b)| a * b).sum()
    }

    /// The time averages between two snapshots `(t, z)` of the internal state (e.g. the end
    /// of a warm-up and the end of the run), with the body statistics of the same window
    /// from the solver.
    pub fn summary(
        &self,
        (t0, z0): (f64, &[f64]),
        (t1, z1): (f64, &[f64]),
        motion: &MotionStats,
    ) -> Result<RunSummary, HydraulicError> {
        if z0.len() != HYDRAULIC_STATES || z1.len() != HYDRAULIC_STATES {
            return Err(HydraulicError::Solver(format!(
                "hydraulic PTO state has {} / {} entries, expected {HYDRAULIC_STATES}",
                z0.len(),
                z1.len()
            )));
        }
        let dur = t1 - t0;
        if dur.is_nan() || dur <= 0.0 {
            return Err(HydraulicError::out_of_range(
                "averaging window",
                dur,
                "a duration > 0 s",
            ));
        }
        let m = |i: usize| (z1[i] - z0[i]) / dur;
        let du = self.stored_energy(z1) - self.stored_energy(z0);
        let (p_abs, p_m, p_loss) = (m(3), m(4), m(11));
        let var = (m(5) - p_m * p_m).max(0.0);
        let (p1, p2) = (m(6), m(7));
        let q = m(10);
        Ok(RunSummary {
            duration: dur,
            mean_power: p_abs,
            loss_power: p_loss,
            machine_power: p_m,
            machine_power_std: var.sqrt(),
            p1_mean: p1,
            p2_mean: p2,
            p1_max: f64::NAN,
            t1_mean: m(8),
            t2_mean: m(9),
            force_mean: self.config.ram_area * (p1 - p2),
            ram_flow_mean: q,
            machine_flow_mean: q + (z1[STATE_VOL1] - z0[STATE_VOL1]) / dur,
            max_displacement: motion.max_displacement,
            max_velocity: motion.max_velocity,
            held_fraction: motion.held_fraction,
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

impl HydraulicPto {
    /// Gas internal energy `U = (p1 V1 + p2 V2)/(γ − 1)` [J] of a state vector.
    pub fn stored_energy(&self, z: &[f64]) -> f64 {
        let a = &self.config.accumulators;
        (z[STATE_P1] * z[STATE_VOL1] + z[STATE_P2] * (a.v0 - z[STATE_VOL1])) / (a.gas.gamma - 1.0)
    }

    /// Relative drift of the isentropes `p_i V_i^γ` of a state vector from the charge
    /// (largest of the two; 3e-7 after a 2-hour run at dt = 0.1 s).
    pub fn isentrope_drift(&self, z: &[f64]) -> f64 {
        let a = &self.config.accumulators;
        let (p1, p2) = a.pressures(&self.charge, z[STATE_VOL1]);
        ((z[STATE_P1] - p1) / p1)
            .abs()
            .max(((z[STATE_P2] - p2) / p2).abs())
    }
}

impl Pto for HydraulicPto {
    fn n_dofs(&self) -> usize {
        self.n
    }

    fn describe(&self) -> String {
        let c = &self.config;
        let a = &c.accumulators;
        let law = match c.machine {
            super::MachineLaw::Controlled { g } => format!("q_m = G Sc Φ, G = {g:.4e} s/kg"),
            super::MachineLaw::Pelton { kt } => format!("Pelton K_t = {kt:.4e} kg/m^7"),
            super::MachineLaw::Motor {
                displacement,
                speed,
            } => format!("motor λ_m = {displacement:.4e} m^3/rad at {speed} rad/s"),
        };
        format!(
            "hydraulic PTO Sc = {} m^2, m1 = {} kg, m2 = {} kg, V0 = {} m^3, {law}, R = {}",
            c.ram_area, a.m1, a.m2, a.v0, c.latching_r
        )
    }

    fn n_states(&self) -> usize {
        HYDRAULIC_STATES
    }

    fn state_names(&self) -> Vec<String> {
        [
            "hp_gas_volume_m3",
            "p1_Pa",
            "p2_Pa",
            "absorbed_energy_J",
            "machine_energy_J",
            "machine_power_sq_integral_W2s",
            "p1_integral_Pa_s",
            "p2_integral_Pa_s",
            "t1_integral_K_s",
            "t2_integral_K_s",
            "pumped_volume_m3",
            "loss_energy_J",
        ]
        .iter()
        .map(|s| s.to_string())
        .collect()
    }

    fn initial_state(&self) -> Vec<f64> {
        let mut z = vec![0.0; HYDRAULIC_STATES];
        let (p1, p2) = self
            .config
            .accumulators
            .pressures(&self.charge, self.initial_vol1);
        z[STATE_VOL1] = self.initial_vol1;
        z[STATE_P1] = p1;
        z[STATE_P2] = p2;
        z
    }

    fn smooth_force(&self, _t: f64, _x: &[f64], v: &[f64], _z: &[f64], force: &mut [f64]) {
        force.iter_mut().for_each(|f| *f = 0.0);
        if self.config.loss_k > 0.0 {
            let f = self.config.loss_force(self.stroke_velocity(v));
            for (fi, di) in force.iter_mut().zip(&self.d) {
                *fi = f * di;
            }
        }
    }

    fn coulomb(&self) -> Option<CoulombElement> {
        Some(CoulombElement {
            direction: self.d.clone(),
            release_factor: self.config.latching_r,
        })
    }

    fn coulomb_level(&self, _t: f64, z: &[f64]) -> f64 {
        (self.config.ram_area * (z[STATE_P1] - z[STATE_P2])).max(0.0)
    }

    fn state_derivative(&self, _t: f64, _x: &[f64], v: &[f64], z: &[f64], dz: &mut [f64]) {
        let c = &self.config;
        let acc = &c.accumulators;
        let vol1 = z[STATE_VOL1];
        let vol2 = acc.v0 - vol1;
        let (p1, p2) = (z[STATE_P1], z[STATE_P2]);
        let dp = p1 - p2;
        let u = self.stroke_velocity(v);
        let q = c.ram_flow(u);
        let qm = c.machine.flow(c.ram_area, dp);
        let pm = dp.max(0.0) * qm;
        let loss = c.loss_k * q * q * q;
        let r = acc.gas.gas_constant;
        let dv1 = qm - q;
        let g = acc.gas.gamma;
        dz[0] = dv1;
        dz[1] = -g * p1 * dv1 / vol1;
        dz[2] = g * p2 * dv1 / vol2;
        dz[3] = c.ram_area * dp.max(0.0) * u.abs() + loss;
        dz[4] = pm;
        dz[5] = pm * pm;
        dz[6] = p1;
        dz[7] = p2;
        dz[8] = p1 * vol1 / (acc.m1 * r);
        dz[9] = p2 * vol2 / (acc.m2 * r);
        dz[10] = q;
        dz[11] = loss;
    }

    fn check_state(&self, t: f64, z: &[f64]) -> Result<(), String> {
        let c = &self.config;
        let (p1, p2) = (z[STATE_P1], z[STATE_P2]);
        check_gas_pressures(c, t, z[STATE_VOL1], p1, p2).map_err(|e| e.to_string())?;
        if !(p1.is_finite() && p2.is_finite()) || p1 > c.max_pressure || p2 > c.max_pressure {
            return Err(format!(
                "gas pressures {:.1} / {:.1} bar at t = {t:.1} s exceed the limit {} bar                  (gas-volume = {} m³ too small for the pressures reached)",
                p1 / 1e5,
                p2 / 1e5,
                c.max_pressure / 1e5,
                c.accumulators.v0
            ));
        }
        Ok(())
    }

    fn added_mass(&self) -> Option<DMatrix<f64>> {
        let mi = self.config.fluid_added_mass();
        if mi > 0.0 {
            Some(DMatrix::from_fn(self.n, self.n, |i, j| {
                mi * self.d[i] * self.d[j]
            }))
        } else {
            None
        }
    }

    fn output_names(&self) -> Vec<String> {
        [
            "p1_bar",
            "p2_bar",
            "coulomb_force_N",
            "machine_flow_m3_s",
            "machine_power_W",
            "t1_K",
            "t2_K",
        ]
        .iter()
        .map(|s| s.to_string())
        .collect()
    }

    fn outputs(&self, _t: f64, _x: &[f64], _v: &[f64], z: &[f64], out: &mut [f64]) {
        let c = &self.config;
        let a = &c.accumulators;
        let vol1 = z[STATE_VOL1];
        let (p1, p2) = (z[STATE_P1], z[STATE_P2]);
        let r = a.gas.gas_constant;
        let (t1, t2) = (p1 * vol1 / (a.m1 * r), p2 * (a.v0 - vol1) / (a.m2 * r));
        let qm = c.machine.flow(c.ram_area, p1 - p2);
        out[0] = p1 / 1e5;
        out[1] = p2 / 1e5;
        out[2] = c.ram_area * (p1 - p2).max(0.0);
        out[3] = qm;
        out[4] = (p1 - p2).max(0.0) * qm;
        out[5] = t1;
        out[6] = t2;
    }
}

impl From<HydraulicError> for TimeError {
    fn from(e: HydraulicError) -> Self {
        match e {
            HydraulicError::Time(t) => t,
            HydraulicError::OutOfRange {
                field,
                value,
                allowed,
            } => TimeError::OutOfRange {
                field,
                value,
                allowed,
            },
            other => TimeError::Invalid(other.to_string()),
        }
    }
}
