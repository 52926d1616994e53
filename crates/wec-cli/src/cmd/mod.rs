//! Subcommands: each module has its clap arguments and a `run` returning a [`crate::Report`].

pub mod bem;
pub mod common;
pub mod convert;
pub mod figures;
pub mod freq;
pub mod hydraulic;
pub mod hydro;
pub mod plot;
pub mod report;
pub mod run;
pub mod sweep;
pub mod time;
