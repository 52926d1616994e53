//! The hydraulic PTO of §3.7 (MODEL.md §7) as the front doors give it: plain parameters
//! ([`HydraulicParams`]) validated once into a [`HydraulicSpec`] by the circuit's own
//! constructors in `wec-time`.

use wec_time::hydraulic::{GSearch, HydraulicConfig, HydraulicError, MachineLaw};

use crate::model::HydraulicSpec;

/// The machine law of the hydraulic circuit (3.89), (3.97), §3.7.3.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Machine {
    /// Controlled machine `q_m = G Sc² (p1 − p2)` with G [s/kg].
    Controlled(f64),
    /// Pelton turbine `q_m = ((p1 − p2)/K_t)^{1/2}` with K_t [kg/m⁷].
    Pelton(f64),
    /// Motor at fixed speed `q_m = λ_m Ω`: displacement λ_m [m³/rad], speed Ω [rad/s].
    Motor(f64, f64),
}

/// The hydraulic PTO's parameters as given (units as in the case file).
#[derive(Clone, Debug, PartialEq)]
pub struct HydraulicParams {
    /// Ram area Sc [m²].
    pub ram_area: f64,
    /// HP gas mass m1 [kg].
    pub gas_mass_hp: f64,
    /// LP gas mass m2 [kg].
    pub gas_mass_lp: f64,
    /// Total gas volume V0 [m³].
    pub gas_volume: f64,
    /// The machine law.
    pub machine: Machine,
    /// Latching release factor R (≥ 1).
    pub latching_r: f64,
    /// Target mean gas temperature [K].
    pub gas_temperature: f64,
    /// Gas pressure limit [bar].
    pub max_pressure_bar: f64,
    /// Pressure-loss coefficient k of (3.88) [Pa s²/m⁶].
    pub loss_k: f64,
    /// Fluid inertia I of (3.88) [kg/m⁴].
    pub fluid_inertia: f64,
    /// Optimise G over this bracket [s/kg].
    pub optimize_g: Option<(f64, f64)>,
}

/// The default bracket of the G optimisation [s/kg].
pub fn default_g_range() -> (f64, f64) {
    let d = GSearch::default();
    (d.g_lo, d.g_hi)
}

/// The names the hydraulic circuit gives its fields in errors (`wec-time`'s, which are the
/// `wec time` flag names without dashes).
pub const FIELDS: [&str; 14] = [
    "ram-area",
    "gas-mass-hp",
    "gas-mass-lp",
    "gas-volume",
    "control-g-range",
    "control-g",
    "latching-r",
    "gas-temperature",
    "max-pressure",
    "loss-k",
    "fluid-inertia",
    "pelton-kt",
    "motor-displacement",
    "motor-speed",
];

/// Rename the hydraulic field names at the start of a message or after `": "` with `to`
/// (e.g. to CLI flags `--gas-volume` or case-file keys `gas_volume`).
pub fn rename_fields(msg: &str, to: impl Fn(&str) -> String) -> String {
    let mut s = msg.to_string();
    for f in FIELDS {
        let pat = format!("{f} = ");
        if s.starts_with(&pat)
            || s.contains(&format!(": {pat}"))
            || s.contains(&format!("allowed: {pat}"))
        {
            s = s.replace(&pat, &format!("{} = ", to(f)));
        }
        let pat = format!("{f} >");
        if s.contains(&pat) {
            s = s.replace(&pat, &format!("{} >", to(f)));
        }
    }
    s
}

impl HydraulicParams {
    /// Validate into a [`HydraulicSpec`] (errors name the circuit's fields, see [`FIELDS`]).
    pub fn build(&self) -> Result<HydraulicSpec, HydraulicError> {
        let g0 = match self.machine {
            Machine::Controlled(g) => g,
            _ => 1e-6,
        };
        let mut config = HydraulicConfig::new(
            self.ram_area,
            self.gas_mass_hp,
            self.gas_mass_lp,
            self.gas_volume,
            g0,
        )?;
        match self.machine {
            Machine::Controlled(_) => {}
            Machine::Pelton(kt) => config = config.with_machine(MachineLaw::Pelton { kt })?,
            Machine::Motor(displacement, speed) => {
                config = config.with_machine(MachineLaw::Motor {
                    displacement,
                    speed,
                })?
            }
        }
        wec_waves::range::positive("max-pressure", self.max_pressure_bar)?;
        config = config
            .with_latching(self.latching_r)?
            .with_gas_temperature(self.gas_temperature)?
            .with_max_pressure(self.max_pressure_bar * 1e5)?;
        if self.loss_k != 0.0 || self.fluid_inertia != 0.0 {
            config = config.with_losses(self.loss_k, self.fluid_inertia)?;
        }
        if let Some((lo, hi)) = self.optimize_g {
            wec_waves::range::positive("control-g-range LO", lo)?;
            wec_waves::range::positive("control-g-range HI", hi)?;
            if lo >= hi {
                return Err(HydraulicError::out_of_range(
                    "control-g-range",
                    format!("{lo},{hi}"),
                    "LO < HI",
                ));
            }
        }
        Ok(HydraulicSpec {
            config,
            optimize_g: self.optimize_g,
        })
    }
}
