//! Writer of WAMIT numeric outputs (in progress).

use std::path::Path;

use crate::{HydroData, HydroError};

/// Write `data` as WAMIT files `prefix.1`, `.3`, `.hst`, `.mmx` and a `.out` header.
pub fn write_wamit(_data: &HydroData, prefix: &Path) -> Result<(), HydroError> {
    Err(HydroError::Parse {
        file: prefix.display().to_string(),
        line: 0,
        message: "writing WAMIT files is not available yet".into(),
    })
}
