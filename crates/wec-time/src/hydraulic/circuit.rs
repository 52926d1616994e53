//! The hydraulic circuit of Fig. 3.14 (MODEL.md §7; chapter §3.7.3–3.7.6, Eqs 3.87–3.97).
//!
//! A double-acting ram of area `Sc` is driven by the buoy; rectifying valves send the pumped
//! flow `q = Sc |ξ'|` into the HP accumulator and draw the same flow from the LP accumulator,
//! whatever the direction of motion. The hydraulic machine (motor or Pelton turbine) passes
//! the flow `q_m` from HP to LP. With the HP gas volume `V1` as state,
//! `dV1/dt = −(q − q_m)` — the chapter's continuity equation `q − q_m = −m1 dv1/dt` (3.90).
//!
//! The ram pressure difference while moving is (3.88) `Δp = p1 − p2 + k q² + I dq/dt`, so the
//! force on the buoy is `f_PTO = −sign(ξ') Sc Δp`
//! `= −sign(ξ') [Φ + k Sc³ ξ'²] − I Sc² ξ''` with the Coulomb force `Φ = Sc (p1 − p2)`: the
//! fluid inertia `I` acts as an added mass `I Sc²` on the buoy while it moves, as the chapter
//! notes after (3.91). With `k = I = 0` (the chapter's choice in §3.7.4–3.7.6) the PTO is a
//! pure Coulomb damper `−Φ sign(ξ')`. While the buoy is still (valves closed, `q = 0`), it is
//! held until the hydrodynamic force (3.92) exceeds `R Φ` in magnitude (latching, §3.7.6;
//! `R = 1` is plain Coulomb damping).

use super::error::{non_negative, positive, HydraulicError};
use super::gas::{Accumulators, GasCharge, GasProperties, DEFAULT_GAS_TEMPERATURE};

/// Default pressure limit of the gas, 1000 bar [Pa]: a run whose gas pressure exceeds it
/// stops with [`HydraulicError::GasExhausted`].
pub const DEFAULT_MAX_PRESSURE: f64 = 1.0e8;

/// Flow law of the hydraulic machine between the accumulators; `q_m` [m³/s] as a function
/// of `p1 − p2` [Pa]. Every law passes no flow when `p1 ≤ p2` (no reverse flow).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum MachineLaw {
    /// The chapter's control law (3.96–3.97): `q_m = G Sc Φ = G Sc² (p1 − p2)`,
    /// `G` [s/kg] (> 0); then the machine power is `P_m = G Sc² (p1 − p2)²`.
    Controlled {
        /// Control parameter `G` [s/kg].
        g: f64,
    },
    /// Pelton turbine with a fixed nozzle (3.89): `q_m = ((p1 − p2)/K_t)^{1/2}`,
    /// `K_t` [kg/m⁷] (> 0). By Bernoulli through a nozzle of effective area `A_n` and
    /// efficiency `η_n`, `K_t = ρ_w / (2 η_n A_n²)`; see [`MachineLaw::pelton_from_nozzle`].
    Pelton {
        /// Turbine constant `K_t` [kg/m⁷].
        kt: f64,
    },
    /// Hydraulic motor at a fixed rotational speed: `q_m = λ_m Ω` (§3.7.3), displacement
    /// `λ_m` [m³/rad] and speed `Ω` [rad/s] (both > 0).
    Motor {
        /// Displacement `λ_m` [m³/rad].
        displacement: f64,
        /// Rotational speed `Ω` [rad/s].
        speed: f64,
    },
}

impl MachineLaw {
    /// Pelton law from the nozzle: `K_t = ρ_w / (2 η_n A_n²)` (3.89), nozzle area `A_n` [m²],
    /// nozzle efficiency `η_n` ∈ (0, 1], liquid density `ρ_w` [kg/m³].
    pub fn pelton_from_nozzle(
        nozzle_area: f64,
        efficiency: f64,
        liquid_density: f64,
    ) -> Result<Self, HydraulicError> {
        positive("nozzle-area", nozzle_area)?;
        positive("liquid-density", liquid_density)?;
        if !(efficiency.is_finite() && efficiency > 0.0 && efficiency <= 1.0) {
            return Err(HydraulicError::out_of_range(
                "nozzle-efficiency",
                efficiency,
                "0 < efficiency ≤ 1",
            ));
        }
        Ok(MachineLaw::Pelton {
            kt: liquid_density / (2.0 * efficiency * nozzle_area * nozzle_area),
        })
    }

    /// Check the law's parameters (`G > 0`, `K_t > 0`, `λ_m > 0`, `Ω > 0`).
    pub fn validate(&self) -> Result<(), HydraulicError> {
        match *self {
            MachineLaw::Controlled { g } => {
                positive("control-g", g)?;
            }
            MachineLaw::Pelton { kt } => {
                positive("pelton-kt", kt)?;
            }
            MachineLaw::Motor {
                displacement,
                speed,
            } => {
                positive("motor-displacement", displacement)?;
                positive("motor-speed", speed)?;
            }
        }
        Ok(())
    }

    /// Machine flow `q_m` [m³/s] at pressure difference `dp = p1 − p2` [Pa] for ram area
    /// `sc` [m²] (3.89, 3.97).
    #[inline]
    pub fn flow(&self, sc: f64, dp: f64) -> f64 {
        if dp <= 0.0 {
            return 0.0;
        }
        match *self {
            MachineLaw::Controlled { g } => g * sc * sc * dp,
            MachineLaw::Pelton { kt } => (dp / kt).sqrt(),
            MachineLaw::Motor {
                displacement,
                speed,
            } => displacement * speed,
        }
    }

    /// The control parameter `G` [s/kg] of the linear law, `None` for the others.
    pub fn control_g(&self) -> Option<f64> {
        match *self {
            MachineLaw::Controlled { g } => Some(g),
            _ => None,
        }
    }
}

/// Parameters of the hydraulic PTO (everything but the entropy constants, which
/// [`super::thermal`] chooses so that the mean gas temperatures hit
/// [`HydraulicConfig::gas_temperature`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HydraulicConfig {
    /// Ram (cylinder) cross-section `Sc` [m²]; the piston-rod area is neglected (§3.7.3).
    pub ram_area: f64,
    /// HP/LP accumulators: gas masses `m1`, `m2` [kg], total gas volume `V0` [m³], gas.
    pub accumulators: Accumulators,
    /// Flow law of the machine.
    pub machine: MachineLaw,
    /// Latching release factor `R ≥ 1` (§3.7.6): a still buoy is released when
    /// `|f_h| > R Φ`; `R = 1` is plain Coulomb damping.
    pub latching_r: f64,
    /// Pressure-loss coefficient `k` of (3.88) [Pa s²/m⁶] (≥ 0; default 0 as the chapter).
    pub loss_k: f64,
    /// Fluid-inertia coefficient `I` of (3.88) [kg/m⁴] (≥ 0; default 0 as the chapter).
    pub inertia_i: f64,
    /// Target for the time-averaged gas temperatures [K] (default 300 K).
    pub gas_temperature: f64,
    /// Gas pressure limit [Pa] (default 1000 bar); exceeding it is an error.
    pub max_pressure: f64,
}

impl HydraulicConfig {
    /// A circuit with the chapter's control law `q_m = G Sc² (p1 − p2)` (3.97), nitrogen,
    /// no losses, no fluid inertia, `R = 1`, 300 K, 1000 bar limit.
    ///
    /// `ram_area` Sc [m²], `m1`, `m2` [kg], `v0` [m³], `control_g` G [s/kg].
    pub fn new(
        ram_area: f64,
        m1: f64,
        m2: f64,
        v0: f64,
        control_g: f64,
    ) -> Result<Self, HydraulicError> {
        let cfg = HydraulicConfig {
            ram_area,
            accumulators: Accumulators {
                m1,
                m2,
                v0,
                gas: GasProperties::default(),
            },
            machine: MachineLaw::Controlled { g: control_g },
            latching_r: 1.0,
            loss_k: 0.0,
            inertia_i: 0.0,
            gas_temperature: DEFAULT_GAS_TEMPERATURE,
            max_pressure: DEFAULT_MAX_PRESSURE,
        };
        cfg.validate()?;
        Ok(cfg)
    }

    /// The circuit of §3.7.5 (Fig. 3.16): Sc = 0.01767 m² (0.15 m bore), G = 0.6e-6 s/kg,
    /// m1 = 150 kg, m2 = 30 kg, V0 = 5.17 m³.
    pub fn chapter_3_7_5() -> Self {
        HydraulicConfig::new(0.01767, 150.0, 30.0, 5.17, 0.6e-6).expect("valid constants")
    }

    /// The circuit of §3.7.6 (Figs 3.17–3.26): Sc = 0.0314 m², m1 = 100 kg, m2 = 20 kg, with
    /// release factor `r` and control parameter `g` [s/kg]. The chapter does not state V0;
    /// `v0` [m³] is the caller's choice (docs/validation.md uses 3.45 m³, the §3.7.5 ratio
    /// V0/(m1 + m2) = 5.17/180 m³/kg).
    pub fn chapter_3_7_6(g: f64, r: f64, v0: f64) -> Result<Self, HydraulicError> {
        HydraulicConfig::new(0.0314, 100.0, 20.0, v0, g)?.with_latching(r)
    }

    /// Set the latching release factor `R ≥ 1`.
    pub fn with_latching(mut self, r: f64) -> Result<Self, HydraulicError> {
        self.latching_r = r;
        self.validate()?;
        Ok(self)
    }

    /// Replace the machine law.
    pub fn with_machine(mut self, machine: MachineLaw) -> Result<Self, HydraulicError> {
        self.machine = machine;
        self.validate()?;
        Ok(self)
    }

    /// Set the circuit losses `k` [Pa s²/m⁶] and fluid inertia `I` [kg/m⁴] of (3.88).
    pub fn with_losses(mut self, k: f64, inertia: f64) -> Result<Self, HydraulicError> {
        self.loss_k = k;
        self.inertia_i = inertia;
        self.validate()?;
        Ok(self)
    }

    /// Set the target mean gas temperature [K].
    pub fn with_gas_temperature(mut self, t: f64) -> Result<Self, HydraulicError> {
        self.gas_temperature = t;
        self.validate()?;
        Ok(self)
    }

    /// Set the gas pressure limit [Pa].
    pub fn with_max_pressure(mut self, p_max: f64) -> Result<Self, HydraulicError> {
        self.max_pressure = p_max;
        self.validate()?;
        Ok(self)
    }

    /// Set the gas properties (γ, R).
    pub fn with_gas(mut self, gas: GasProperties) -> Result<Self, HydraulicError> {
        self.accumulators.gas = gas;
        self.validate()?;
        Ok(self)
    }

    /// Set the control parameter `G` [s/kg] of the linear law (3.97), replacing the machine
    /// law by [`MachineLaw::Controlled`].
    pub fn with_control_g(self, g: f64) -> Result<Self, HydraulicError> {
        self.with_machine(MachineLaw::Controlled { g })
    }

    /// Check every parameter; the error names the field (CLI flag name), the value and the
    /// allowed range. Includes the gas-volume check `V0 > (m1 + m2) R T / p_max`.
    pub fn validate(&self) -> Result<(), HydraulicError> {
        positive("ram-area", self.ram_area)?;
        let a = &self.accumulators;
        positive("gas-mass-hp", a.m1)?;
        positive("gas-mass-lp", a.m2)?;
        positive("gas-volume", a.v0)?;
        a.gas.validate()?;
        self.machine.validate()?;
        if !(self.latching_r.is_finite() && self.latching_r >= 1.0) {
            return Err(HydraulicError::out_of_range(
                "latching-r",
                self.latching_r,
                "a finite number ≥ 1 (1 = plain Coulomb damping)",
            ));
        }
        non_negative("loss-k", self.loss_k)?;
        non_negative("fluid-inertia", self.inertia_i)?;
        positive("gas-temperature", self.gas_temperature)?;
        positive("max-pressure", self.max_pressure)?;
        let needed = a.min_volume(self.gas_temperature, self.max_pressure);
        if a.v0 <= needed {
            return Err(HydraulicError::GasVolumeTooSmall {
                v0: a.v0,
                m1: a.m1,
                m2: a.m2,
                temperature: self.gas_temperature,
                needed,
                p_max_bar: self.max_pressure / 1e5,
            });
        }
        Ok(())
    }

    /// Coulomb force `Φ = Sc (p1 − p2)` [N] at HP gas volume `vol1` [m³] (§3.7.4);
    /// zero if `p1 ≤ p2`.
    #[inline]
    pub fn coulomb_force(&self, charge: &GasCharge, vol1: f64) -> f64 {
        let (p1, p2) = self.accumulators.pressures(charge, vol1);
        (self.ram_area * (p1 - p2)).max(0.0)
    }

    /// Machine flow `q_m` [m³/s] at HP gas volume `vol1` [m³] (3.89, 3.97).
    #[inline]
    pub fn machine_flow(&self, charge: &GasCharge, vol1: f64) -> f64 {
        let (p1, p2) = self.accumulators.pressures(charge, vol1);
        self.machine.flow(self.ram_area, p1 - p2)
    }

    /// Ram flow `q = Sc |ξ'|` [m³/s] for buoy velocity `velocity` [m/s] (rectifying valves).
    #[inline]
    pub fn ram_flow(&self, velocity: f64) -> f64 {
        self.ram_area * velocity.abs()
    }

    /// Rate of change of the HP gas volume, `dV1/dt = q_m − q` [m³/s] (3.90).
    #[inline]
    pub fn dvol1_dt(&self, charge: &GasCharge, vol1: f64, velocity: f64) -> f64 {
        self.machine_flow(charge, vol1) - self.ram_flow(velocity)
    }

    /// The velocity-dependent part of the force on a moving buoy beyond the Coulomb force:
    /// `−sign(ξ') k Sc³ ξ'²` [N] (pressure losses of (3.88)).
    #[inline]
    pub fn loss_force(&self, velocity: f64) -> f64 {
        let sc = self.ram_area;
        -self.loss_k * sc * sc * sc * velocity * velocity.abs()
    }

    /// Added mass of the fluid column on a moving buoy, `I Sc²` [kg] (3.88).
    #[inline]
    pub fn fluid_added_mass(&self) -> f64 {
        self.inertia_i * self.ram_area * self.ram_area
    }

    /// Instantaneous machine power `P_m = (p1 − p2) q_m` [W] (§3.7.5).
    #[inline]
    pub fn machine_power(&self, charge: &GasCharge, vol1: f64) -> f64 {
        let (p1, p2) = self.accumulators.pressures(charge, vol1);
        let dp = p1 - p2;
        dp.max(0.0) * self.machine.flow(self.ram_area, dp)
    }
}
