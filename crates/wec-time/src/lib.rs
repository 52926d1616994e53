//! Time-domain simulation of wave energy converters (MODEL.md §4–5, §7; chapter §3.4–3.5,
//! §3.7): radiation memory functions (3.51) and their state-space fits, excitation synthesis
//! (3.61–3.62), the Cummins integrator (3.52) for `n` DOFs, and power take-off models with
//! exact stick–slip (Coulomb damping and latching, (3.92)).
//!
//! ```text
//! MemoryFunctions::compute(&hydro, &MemoryOptions)      g_ij(t), A(∞), diagnostics
//!   → Simulation::with_memory(&hydro, &memory, &WaveInput, &SimulationConfig)
//!   → Simulation::run(&dyn Pto) → SimulationResult { series, summary, warnings }
//! ```
//!
//! * [`memory`] — memory functions (3.51), reconstruction of A and B (3.48–3.49);
//! * [`state_space`] — vector-fitted state-space radiation;
//! * [`excitation`] — wave input and excitation synthesis (3.62);
//! * [`elevation`] — excitation of a recorded elevation by the excitation impulse response
//!   (MODEL.md §11);
//! * [`pto`] — the [`Pto`] trait, [`LinearPto`], [`CoulombPto`], [`PrescribedForcePto`];
//! * [`drag`] — quadratic viscous drag as a force element (MODEL.md §9);
//! * [`elements`] — force saturation, end stops, declutching (MODEL.md §10);
//! * [`compose`] — [`PtoSet`]: several PTOs / force elements with their own powers;
//! * [`solver`] — the integrator, stick–slip events;
//! * [`output`] — time series, CSV, summary statistics;
//! * [`freq`] — frequency-domain power (3.30)/(3.63) for comparison;
//! * [`hydraulic`] — the hydraulic PTO of §3.7.

#![warn(missing_docs)]
// Dense small-matrix loops read best with explicit indices.
#![allow(clippy::needless_range_loop)]

pub mod bemio;
pub mod compose;
pub mod drag;
pub mod elements;
pub mod elevation;
pub mod error;
pub mod excitation;
pub mod freq;
pub mod memory;
pub mod output;
pub mod progress;
pub mod pto;
pub mod solver;
pub mod state_space;

pub mod hydraulic;

pub use compose::PtoSet;
pub use drag::DragForce;
pub use elements::{Declutched, EndStop, Saturated};
pub use elevation::ExcitationKernel;
pub use error::{TimeError, Warning, WarningKind};
pub use excitation::{RecordedExcitation, WaveInput};
pub use memory::{MemoryFunctions, MemoryOptions};
pub use output::{
    EnergyAudit, Event, EventKind, PositionStatistics, SimulationResult, Summary, TimeSeries,
};
pub use pto::{CoulombElement, CoulombPto, LinearPto, NoPto, PrescribedForcePto, Pto};
pub use solver::{Averaging, RadiationMethod, Simulation, SimulationConfig};
pub use state_space::{FitOptions, StateSpaceRadiation};
