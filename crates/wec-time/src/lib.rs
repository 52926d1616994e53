//! Time-domain simulation of wave energy converters (MODEL.md §4–5, §7; chapter §3.4–3.5,
//! §3.7): radiation memory functions (3.51) and their state-space fits, excitation synthesis
//! (3.61–3.62), the Cummins integrator (3.52) for `n` DOFs, and power take-off models with
//! exact stick–slip (Coulomb damping and latching, (3.92)).
//!
//! Entry points: [`pto::Pto`] (the PTO trait; [`pto::LinearPto`], [`pto::CoulombPto`]).

pub mod error;
pub mod pto;

pub mod hydraulic;

pub use error::{TimeError, Warning, WarningKind};
pub use pto::{CoulombElement, CoulombPto, LinearPto, NoPto, Pto};
