//! The case library: the one model of a `wec` run.
//!
//! A [`Case`] is a validated description of a device in waves — hydrodynamic sources, bodies
//! and their active DOFs, PTOs (linear, Coulomb/latching, hydraulic) on any DOF or between two
//! bodies, moorings, the sea state ([`wec_waves::SeaState`]) and the analysis (frequency or
//! time domain). It comes from a case file ([`file::load`], strict TOML with file:line errors)
//! or is built in code ([`single`] for the one-body commands `wec freq` and `wec time`).
//! [`run::run`] runs it into plain results that the front doors only format, so that the same
//! input gives the same numbers whichever door it came through.
//!
//! ```text
//! file::load(path) | single::OneBody::case(..)   → Case (validated)
//!   → run::run(&mut case, progress)              → Results { stats, time, control }
//! ```

#![warn(missing_docs)]

pub mod audit;
pub mod bem;
pub mod control;
pub mod error;
pub mod ex3_3;
pub mod file;
pub mod hydraulic;
pub mod model;
pub mod run;
pub mod single;
pub mod stats;
pub mod structured;
pub mod summary;
pub mod sweep;
pub mod view;

pub use error::CaseError;
pub use model::{
    Case, ControlSpec, Domain, DragTerm, EndStopSpec, HydraulicSpec, HydroSource, PtoDef,
    PtoElements, PtoKind, PtoOptimize, Radiation, TimeSettings,
};
pub use run::{run, Results, Stats, TimeRun};
