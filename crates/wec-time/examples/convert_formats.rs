//! Convert hydrodynamic data between the binary formats, for the Python format checks
//! (`tests/python/test_formats.py`) and for users without the CLI's `wec convert`:
//!
//! ```text
//! cargo run --release -p wec-time --example convert_formats -- IN OUT
//! ```
//!
//! `IN`: a Capytaine dataset (`.nc`, classic or NetCDF-4), a BEMIO file (`.h5`) or HydroData
//! JSON (`.json`); `OUT`: `.nc` (Capytaine layout, CDF-2), `.h5` (BEMIO, with the radiation
//! IRF, state-space fit and excitation IRF) or `.json`. Exit code 2 and a message on bad
//! input; OUT is written only on success.

use std::path::Path;
use std::process::ExitCode;

use wec_hydro::formats::{bemio, netcdf};
use wec_hydro::{read_hydro_json, write_hydro_json, HydroData};

fn ext(p: &Path) -> String {
    p.extension()
        .map(|e| e.to_string_lossy().to_ascii_lowercase())
        .unwrap_or_default()
}

fn run(input: &Path, output: &Path) -> Result<(), String> {
    let data: HydroData = match ext(input).as_str() {
        "nc" => netcdf::read_capytaine_nc(input).map_err(|e| e.to_string())?,
        "h5" => bemio::read_bemio_h5(input).map_err(|e| e.to_string())?,
        "json" => read_hydro_json(input).map_err(|e| e.to_string())?,
        e => {
            return Err(format!(
                "{}: unknown input extension '{e}' (nc, h5, json)",
                input.display()
            ))
        }
    };
    match ext(output).as_str() {
        "nc" => netcdf::write_capytaine_nc(&data, output).map_err(|e| e.to_string()),
        "h5" => wec_time::bemio::write_bemio_h5(&data, output, &Default::default())
            .map_err(|e| e.to_string()),
        "json" => write_hydro_json(&data, output).map_err(|e| e.to_string()),
        e => Err(format!(
            "{}: unknown output extension '{e}' (nc, h5, json)",
            output.display()
        )),
    }
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().collect();
    if args.len() != 3 {
        {
            use std::io::Write as _;
            let _ = writeln!(
                std::io::stderr(),
                "usage: convert_formats IN OUT   (IN: .nc .h5 .json; OUT: .nc .h5 .json)"
            );
        }
        return ExitCode::from(2);
    }
    match run(Path::new(&args[1]), Path::new(&args[2])) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            {
                use std::io::Write as _;
                let _ = writeln!(std::io::stderr(), "convert_formats: {e}");
            }
            ExitCode::from(2)
        }
    }
}
