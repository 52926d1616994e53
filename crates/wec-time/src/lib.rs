//! wec-time (under construction)

pub mod hydraulic;
