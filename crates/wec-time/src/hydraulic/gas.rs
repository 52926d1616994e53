//! Isentropic gas accumulators (MODEL.md §7; chapter §3.7.3, Eqs 3.90–3.91).
//!
//! Two accumulators — high pressure (HP, index 1) and low pressure (LP, index 2) — hold fixed
//! gas masses `m1`, `m2` in a constant total gas volume `V0 = m1 v1 + m2 v2` (the liquid is
//! incompressible and the walls rigid). The gas is perfect and its compression isentropic
//! during a sea state, `p_i = Θ_i v_i^{−γ}` (the chapter's `Π_i = v_i^{−γ} Θ_i`), with `v_i` the
//! specific volume [m³/kg] and `Θ_i` [Pa (m³/kg)^γ] fixed by the specific entropy `s_i`.
//! Temperatures follow from the ideal-gas law `T_i = p_i v_i / R`.
//!
//! The state variable used throughout the module is the HP gas volume `V1 = m1 v1` [m³]; the
//! LP gas volume is `V2 = V0 − V1`.

use super::error::{positive, HydraulicError};

/// Specific-heat ratio `γ = c_p / c_v` of nitrogen (diatomic perfect gas), 1.4.
pub const GAMMA_NITROGEN: f64 = 1.4;

/// Specific gas constant of nitrogen, `R = R_u / M = 8.314 / 0.028013 ≈ 296.8` J/(kg K).
pub const R_NITROGEN: f64 = 296.8;

/// Default target for the time-averaged gas temperatures, 300 K (chapter §3.7.5).
pub const DEFAULT_GAS_TEMPERATURE: f64 = 300.0;

/// Perfect-gas properties of the accumulator gas.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GasProperties {
    /// Specific-heat ratio `γ = c_p / c_v` (> 1).
    pub gamma: f64,
    /// Specific gas constant `R` [J/(kg K)] (> 0).
    pub gas_constant: f64,
}

impl Default for GasProperties {
    /// Nitrogen: γ = 1.4, R = 296.8 J/(kg K).
    fn default() -> Self {
        GasProperties {
            gamma: GAMMA_NITROGEN,
            gas_constant: R_NITROGEN,
        }
    }
}

impl GasProperties {
    /// Check `γ > 1` and `R > 0`.
    pub fn validate(&self) -> Result<(), HydraulicError> {
        if !(self.gamma.is_finite() && self.gamma > 1.0) {
            return Err(HydraulicError::out_of_range(
                "gas-gamma",
                self.gamma,
                "a finite number > 1 (1.4 for nitrogen)",
            ));
        }
        positive("gas-constant", self.gas_constant)?;
        Ok(())
    }
}

/// Entropy constants `Θ1`, `Θ2` [Pa (m³/kg)^γ] of the HP and LP gas (`p_i = Θ_i v_i^{−γ}`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GasCharge {
    /// HP entropy constant `Θ1`.
    pub theta1: f64,
    /// LP entropy constant `Θ2`.
    pub theta2: f64,
}

/// The pair of accumulators: gas masses, total gas volume and gas properties.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Accumulators {
    /// HP gas mass `m1` [kg].
    pub m1: f64,
    /// LP gas mass `m2` [kg].
    pub m2: f64,
    /// Total gas volume `V0 = m1 v1 + m2 v2` [m³].
    pub v0: f64,
    /// Gas properties (nitrogen by default).
    pub gas: GasProperties,
}

/// A gas state of both accumulators.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GasState {
    /// HP pressure `p1` [Pa].
    pub p1: f64,
    /// LP pressure `p2` [Pa].
    pub p2: f64,
    /// HP gas volume `V1 = m1 v1` [m³].
    pub vol1: f64,
    /// LP gas volume `V2 = V0 − V1` [m³].
    pub vol2: f64,
}

impl Accumulators {
    /// Validated accumulators; masses and volume must be finite and `> 0`.
    pub fn new(m1: f64, m2: f64, v0: f64, gas: GasProperties) -> Result<Self, HydraulicError> {
        positive("gas-mass-hp", m1)?;
        positive("gas-mass-lp", m2)?;
        positive("gas-volume", v0)?;
        gas.validate()?;
        Ok(Accumulators { m1, m2, v0, gas })
    }

    /// LP gas volume `V2 = V0 − V1` [m³].
    #[inline]
    pub fn lp_volume(&self, vol1: f64) -> f64 {
        self.v0 - vol1
    }

    /// Gas pressures `(p1, p2)` [Pa] at HP gas volume `vol1` [m³]: `p_i = Θ_i (V_i/m_i)^{−γ}`
    /// (3.91). A non-positive volume gives an infinite pressure.
    #[inline]
    pub fn pressures(&self, charge: &GasCharge, vol1: f64) -> (f64, f64) {
        let vol2 = self.v0 - vol1;
        let p = |theta: f64, m: f64, vol: f64| {
            if vol > 0.0 {
                theta * (vol / m).powf(-self.gas.gamma)
            } else {
                f64::INFINITY
            }
        };
        (
            p(charge.theta1, self.m1, vol1),
            p(charge.theta2, self.m2, vol2),
        )
    }

    /// Full gas state at HP gas volume `vol1` [m³].
    pub fn state(&self, charge: &GasCharge, vol1: f64) -> GasState {
        let (p1, p2) = self.pressures(charge, vol1);
        GasState {
            p1,
            p2,
            vol1,
            vol2: self.v0 - vol1,
        }
    }

    /// Gas temperatures `(T1, T2)` [K] from the ideal-gas law `T_i = p_i v_i / R`.
    #[inline]
    pub fn temperatures(&self, charge: &GasCharge, vol1: f64) -> (f64, f64) {
        let (p1, p2) = self.pressures(charge, vol1);
        let vol2 = self.v0 - vol1;
        let r = self.gas.gas_constant;
        (p1 * vol1 / (self.m1 * r), p2 * vol2 / (self.m2 * r))
    }

    /// Internal energy stored in the gas above absolute zero, `U = Σ p_i V_i / (γ − 1)` [J]
    /// (perfect gas, `U = m c_v T`). Isentropic work balance: `dU/dt = (p1 − p2)(q − q_m)`,
    /// since `dV1/dt = −(q − q_m)` (3.90) and `dU_i = −p_i dV_i`.
    #[inline]
    pub fn stored_energy(&self, charge: &GasCharge, vol1: f64) -> f64 {
        let (p1, p2) = self.pressures(charge, vol1);
        (p1 * vol1 + p2 * (self.v0 - vol1)) / (self.gas.gamma - 1.0)
    }

    /// Stiffness of the pressure difference with respect to the HP gas volume,
    /// `d(p1 − p2)/dV1 = −γ (p1/V1 + p2/V2)` [Pa/m³] (isentropic).
    pub fn pressure_stiffness(&self, charge: &GasCharge, vol1: f64) -> f64 {
        let (p1, p2) = self.pressures(charge, vol1);
        -self.gas.gamma * (p1 / vol1 + p2 / (self.v0 - vol1))
    }

    /// The gas state with pressure difference `dp = p1 − p2` [Pa] and temperatures
    /// `t1`, `t2` [K]: the positive root of `R T1 m1 / p1 + R T2 m2 / p2 = V0`, `p1 = p2 + dp`.
    ///
    /// With `a_i = R T_i m_i` this is `V0 p2² + (V0 dp − a1 − a2) p2 − a2 dp = 0`, solved in
    /// the cancellation-free form.
    pub fn state_at(&self, dp: f64, t1: f64, t2: f64) -> Result<GasState, HydraulicError> {
        if !(dp.is_finite() && dp >= 0.0) {
            return Err(HydraulicError::out_of_range(
                "pressure difference p1 - p2",
                dp,
                "a finite number ≥ 0 Pa",
            ));
        }
        positive("gas-temperature (HP)", t1)?;
        positive("gas-temperature (LP)", t2)?;
        let r = self.gas.gas_constant;
        let a1 = r * t1 * self.m1;
        let a2 = r * t2 * self.m2;
        let b = self.v0 * dp - a1 - a2;
        let s = (b * b + 4.0 * self.v0 * a2 * dp).sqrt();
        let p2 = if b >= 0.0 {
            if dp == 0.0 {
                // b ≥ 0 with dp = 0 only if a1 + a2 ≤ 0, excluded above.
                (a1 + a2) / self.v0
            } else {
                2.0 * a2 * dp / (b + s)
            }
        } else {
            (-b + s) / (2.0 * self.v0)
        };
        let p1 = p2 + dp;
        let vol1 = a1 / p1;
        Ok(GasState {
            p1,
            p2,
            vol1,
            vol2: self.v0 - vol1,
        })
    }

    /// Entropy constants that put the gas at `state`: `Θ_i = p_i (V_i/m_i)^γ`.
    pub fn charge_for(&self, state: &GasState) -> GasCharge {
        let g = self.gas.gamma;
        GasCharge {
            theta1: state.p1 * (state.vol1 / self.m1).powf(g),
            theta2: state.p2 * (state.vol2 / self.m2).powf(g),
        }
    }

    /// Smallest total gas volume [m³] that holds both gas masses at temperature `t` [K]
    /// without either pressure exceeding `p_max` [Pa]: `(m1 + m2) R T / p_max`.
    pub fn min_volume(&self, t: f64, p_max: f64) -> f64 {
        (self.m1 + self.m2) * self.gas.gas_constant * t / p_max
    }
}
