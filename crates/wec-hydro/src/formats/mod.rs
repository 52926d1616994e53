//! Readers and writers of the BEM file formats users bring (issue 10).
//!
//! * [`netcdf`]: Capytaine datasets, NetCDF classic (CDF-1/CDF-2) and NetCDF-4 (HDF5).
//! * [`bemio`]: WEC-Sim BEMIO `.h5` files.

pub mod bemio;
pub mod netcdf;
