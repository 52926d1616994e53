//! One entry point for every hydrodynamic-data file format: [`detect`], [`read`], [`write`].
//!
//! | [`Format`] | read | write | recognised by |
//! |---|---|---|---|
//! | [`Format::HydroJson`] | yes | yes | `.json`, or a file starting with `{` |
//! | [`Format::Wamit`] | yes | yes (`.1 .3 .hst`) | a prefix with `prefix.1`, or any of `.out .1 .3 .3fk .3sc .hst .mmx .cfg .frc .pot`; first line `WAMIT` |
//! | [`Format::Nemoh`] | yes | no | a directory holding `Nemoh.cal`, or `Nemoh.cal` itself |
//! | [`Format::Aqwa`] | yes | no | `.AH1` / `.LIS` |
//! | [`Format::CapytaineNetcdf`] | yes ([`netcdf`]) | yes (CDF-2) | magic `CDF\x01`, `CDF\x02`; `\x89HDF` with `.nc` |
//! | [`Format::BemioH5`] | yes ([`bemio`]) | yes (coefficients here; with the IRFs and state space through `wec_time::bemio`, as `wec convert` does) | magic `\x89HDF` (`.h5`) |
//!
//! Magic bytes decide over the extension (a NetCDF file named `.json` is read as NetCDF).
//! Every reader converts to this crate's conventions (SI units, time factor `exp(+iωt)`,
//! phases relative to the incident-wave elevation at the origin; MODEL.md §0), and every file
//! read through [`read`] passes the import checks of [`crate::import`]: data that are unusable
//! (non-finite values, negative diagonal damping beyond noise) are refused unless
//! [`ReadOptions::force`] is set.

pub mod aqwa;
pub mod bemio;
pub mod nemoh;
pub mod netcdf;
pub(crate) mod text;
pub mod wamit_writer;

use std::fmt;
use std::io::Read;
use std::path::{Path, PathBuf};

use crate::data::HydroData;
use crate::error::HydroError;
use crate::import::{import_checks, ImportReport};
use crate::wamit::{read_wamit_with, ExcitationKind, WamitOptions};

/// A hydrodynamic-data file format.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Format {
    /// This crate's HydroData JSON ([`crate::io`]).
    HydroJson,
    /// WAMIT numeric outputs `prefix.1`, `.3`, `.hst` (+ `.out`, `.mmx`, `.cfg`) ([`crate::wamit`]).
    Wamit,
    /// A NEMOH v2/v3 working directory ([`nemoh`]).
    Nemoh,
    /// ANSYS AQWA `.AH1` (+ `.LIS`) ([`aqwa`]).
    Aqwa,
    /// Capytaine's xarray dataset as NetCDF (classic or NetCDF-4).
    CapytaineNetcdf,
    /// WEC-Sim BEMIO HDF5.
    BemioH5,
}

impl Format {
    /// Short name, as `wec convert --to` and `wec hydro show` spell it.
    pub fn name(self) -> &'static str {
        match self {
            Format::HydroJson => "json",
            Format::Wamit => "wamit",
            Format::Nemoh => "nemoh",
            Format::Aqwa => "aqwa",
            Format::CapytaineNetcdf => "nc",
            Format::BemioH5 => "h5",
        }
    }

    /// The format of a short name (`json`, `wamit`, `nemoh`, `aqwa`, `nc`, `h5`).
    pub fn parse(s: &str) -> Option<Format> {
        [
            Format::HydroJson,
            Format::Wamit,
            Format::Nemoh,
            Format::Aqwa,
            Format::CapytaineNetcdf,
            Format::BemioH5,
        ]
        .into_iter()
        .find(|f| f.name() == s)
    }

    /// Whether the reader of this format honours [`ReadOptions::excitation`] (reads the
    /// Froude–Krylov and scattering parts apart, where the files hold them). The other
    /// readers give the total excitation whatever is asked.
    pub fn has_excitation_parts(self) -> bool {
        matches!(
            self,
            Format::Wamit | Format::Nemoh | Format::CapytaineNetcdf
        )
    }

    /// The format [`write`] uses for an output path, from its extension: `.json`, `.nc`,
    /// `.h5`, `.out`/`.1` or none (WAMIT); `None` for any other extension (callers say how
    /// to give the format).
    pub fn for_output(path: &Path) -> Option<Format> {
        match extension(path).as_deref() {
            Some("json") => Some(Format::HydroJson),
            Some("nc") => Some(Format::CapytaineNetcdf),
            Some("h5") => Some(Format::BemioH5),
            Some("out" | "1") | None => Some(Format::Wamit),
            Some(_) => None,
        }
    }

    /// Formats [`write`] can produce.
    pub fn writable() -> &'static [Format] {
        &[
            Format::HydroJson,
            Format::Wamit,
            Format::CapytaineNetcdf,
            Format::BemioH5,
        ]
    }
}

impl fmt::Display for Format {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// Options of [`read`].
#[derive(Clone, Debug, PartialEq, Default)]
pub struct ReadOptions {
    /// Water density ρ [kg/m³] for formats that do not carry it (WAMIT; default 1000). Giving
    /// it for a format that carries its own ρ is an error unless the two agree.
    pub density: Option<f64>,
    /// Override of g [m/s²] for WAMIT (default: the `.out` header).
    pub gravity: Option<f64>,
    /// Which excitation to take where a file set holds several (total, Froude–Krylov,
    /// scattering).
    pub excitation: ExcitationKind,
    /// Accept data the import checks call unusable (the report still lists the problems).
    pub force: bool,
}

const WAMIT_EXTENSIONS: [&str; 10] = [
    "out", "1", "3", "3fk", "3sc", "hst", "mmx", "cfg", "frc", "pot",
];

fn extension(path: &Path) -> Option<String> {
    path.extension()
        .and_then(|e| e.to_str())
        .map(|e| e.to_ascii_lowercase())
}

/// The WAMIT prefix of a path: `run.out`, `run.1`, … → `run`; `run` as given otherwise.
pub fn wamit_prefix(path: &Path) -> PathBuf {
    match extension(path) {
        Some(e) if WAMIT_EXTENSIONS.contains(&e.as_str()) => path.with_extension(""),
        _ => path.to_path_buf(),
    }
}

fn with_ext(prefix: &Path, ext: &str) -> PathBuf {
    let mut s = prefix.as_os_str().to_owned();
    s.push(".");
    s.push(ext);
    PathBuf::from(s)
}

fn magic(path: &Path) -> Option<Vec<u8>> {
    let meta = std::fs::metadata(path).ok()?;
    if !meta.is_file() {
        return None;
    }
    let mut buf = Vec::new();
    std::fs::File::open(path)
        .ok()?
        .take(512)
        .read_to_end(&mut buf)
        .ok()?;
    Some(buf)
}

/// The format of `path`, by magic bytes, then extension, then neighbouring files.
///
/// Errors name the path and say what was looked for when nothing matches.
pub fn detect(path: &Path) -> Result<Format, HydroError> {
    let unknown = |why: &str| {
        HydroError::Parse {
        file: path.display().to_string(),
        line: 0,
        message: format!(
            "{why}: not a recognised hydrodynamic data file (HydroData .json, WAMIT .out/.1/prefix, \
             NEMOH directory or Nemoh.cal, AQWA .AH1, Capytaine .nc, BEMIO .h5)"
        ),
    }
    };
    if path.is_dir() {
        if path.join("Nemoh.cal").exists()
            || std::fs::read_dir(path).is_ok_and(|d| {
                d.filter_map(|e| e.ok())
                    .any(|e| e.file_name().eq_ignore_ascii_case("nemoh.cal"))
            })
        {
            return Ok(Format::Nemoh);
        }
        return Err(unknown("a directory without Nemoh.cal"));
    }
    let ext = extension(path);
    if let Some(head) = magic(path) {
        if head.starts_with(b"CDF\x01")
            || head.starts_with(b"CDF\x02")
            || head.starts_with(b"CDF\x05")
        {
            return Ok(Format::CapytaineNetcdf);
        }
        if head.starts_with(b"\x89HDF\r\n\x1a\n") {
            return Ok(match ext.as_deref() {
                Some("nc" | "nc4" | "cdf" | "netcdf") => Format::CapytaineNetcdf,
                _ => Format::BemioH5,
            });
        }
        let text = String::from_utf8_lossy(&head);
        let t = text.trim_start_matches('\u{feff}').trim_start();
        if t.starts_with('{') {
            return Ok(Format::HydroJson);
        }
        let first = t.lines().next().unwrap_or("");
        if first.contains("WAMIT") {
            return Ok(Format::Wamit);
        }
        if t.starts_with("--- Environment")
            || path
                .file_name()
                .is_some_and(|n| n.eq_ignore_ascii_case("nemoh.cal"))
        {
            return Ok(Format::Nemoh);
        }
        if t.lines().take(4).any(|l| l.contains("AQWA")) {
            return Ok(Format::Aqwa);
        }
    }
    match ext.as_deref() {
        Some("json") => return Ok(Format::HydroJson),
        Some("ah1" | "lis") => return Ok(Format::Aqwa),
        Some("nc" | "nc4" | "cdf") => return Ok(Format::CapytaineNetcdf),
        Some("h5" | "hdf5") => return Ok(Format::BemioH5),
        Some(e) if WAMIT_EXTENSIONS.contains(&e) => return Ok(Format::Wamit),
        _ => {}
    }
    if with_ext(path, "1").exists() {
        return Ok(Format::Wamit);
    }
    if !path.exists() {
        return Err(HydroError::Io {
            file: path.display().to_string(),
            source: std::io::Error::new(
                std::io::ErrorKind::NotFound,
                "no such file, directory or WAMIT prefix (prefix.1)",
            ),
        });
    }
    Err(unknown("unknown content"))
}

/// Read any supported file without the import checks (see [`read`]).
pub fn read_unchecked(path: &Path, opts: &ReadOptions) -> Result<HydroData, HydroError> {
    let format = detect(path)?;
    let own_density = |d: &HydroData| -> Result<(), HydroError> {
        match opts.density {
            Some(r) if (r - d.density).abs() > 1e-9 * d.density => Err(HydroError::out_of_range(
                "density",
                r,
                &format!(
                    "{} carries its own density {} kg/m^3; remove the override",
                    path.display(),
                    d.density
                ),
            )),
            _ => Ok(()),
        }
    };
    let data = match format {
        Format::HydroJson => {
            let d = crate::io::read_hydro_json(path)?;
            own_density(&d)?;
            d
        }
        Format::Wamit => read_wamit_with(
            &wamit_prefix(path),
            &WamitOptions {
                density: opts.density.unwrap_or(1000.0),
                gravity: opts.gravity,
                period_kind: None,
                excitation: opts.excitation,
            },
        )?,
        Format::Nemoh => {
            let d = nemoh::read_nemoh(path, opts.excitation)?;
            own_density(&d)?;
            d
        }
        Format::Aqwa => {
            let d = aqwa::read_aqwa(path)?;
            own_density(&d)?;
            d
        }
        Format::CapytaineNetcdf => {
            let d = netcdf::read_capytaine_nc_with(path, opts.excitation)?;
            own_density(&d)?;
            d
        }
        Format::BemioH5 => {
            let d = bemio::read_bemio_h5(path)?;
            own_density(&d)?;
            d
        }
    };
    Ok(data)
}

/// Read any supported file and run the import checks: returns the data and the report, or
/// an error when the checks call the data unusable and `opts.force` is not set.
pub fn read_checked(
    path: &Path,
    opts: &ReadOptions,
) -> Result<(HydroData, ImportReport), HydroError> {
    let data = read_unchecked(path, opts)?;
    let report = import_checks(&data);
    if !opts.force {
        if let Some(reason) = report.refusal() {
            return Err(HydroError::Invalid(format!(
                "{}: {reason} (override with --force)",
                path.display()
            )));
        }
    }
    Ok((data, report))
}

/// Read any supported file (format from [`detect`]) into a [`HydroData`], checked on import.
pub fn read(path: &Path, opts: &ReadOptions) -> Result<HydroData, HydroError> {
    read_checked(path, opts).map(|(d, _)| d)
}

/// The files that [`write`] would write for `data` at `path` in `format`, as (path, bytes):
/// one file, or WAMIT's five (`prefix.1 .3 .hst .mmx .out`). For callers with their own
/// all-or-nothing file handling (the CLI).
pub fn encode(
    data: &HydroData,
    path: &Path,
    format: Format,
) -> Result<Vec<(PathBuf, Vec<u8>)>, HydroError> {
    match format {
        Format::HydroJson => {
            let v = crate::io::to_json_value(data)?;
            let mut s = serde_json::to_string(&v)
                .map_err(|e| HydroError::Invalid(format!("serialisation: {e}")))?;
            s.push('\n');
            Ok(vec![(path.to_path_buf(), s.into_bytes())])
        }
        Format::Wamit => {
            let prefix = wamit_prefix(path);
            let name = prefix
                .file_name()
                .map(|s| s.to_string_lossy().to_string())
                .unwrap_or_else(|| "wec".into());
            let texts = wamit_writer::wamit_texts(data, &name)?;
            Ok(["1", "3", "hst", "mmx", "out"]
                .iter()
                .zip(texts)
                .map(|(e, t)| (with_ext(&prefix, e), t.into_bytes()))
                .collect())
        }
        Format::CapytaineNetcdf => Ok(vec![(
            path.to_path_buf(),
            netcdf::capytaine_nc_bytes(data)?,
        )]),
        // Coefficients only: the radiation IRF and state space need wec-time
        // (`wec_time::bemio`, used by `wec convert`).
        Format::BemioH5 => Ok(vec![(
            path.to_path_buf(),
            bemio::bemio_h5_bytes(data, None)?,
        )]),
        Format::Nemoh | Format::Aqwa => Err(HydroError::Parse {
            file: path.display().to_string(),
            line: 0,
            message: format!("writing {format} is not supported; writable: json, wamit, nc, h5"),
        }),
    }
}

/// Write `data` to `path` in `format`. Each file is written to a temporary file in the same
/// directory and renamed into place, so no reader sees a half-written file; for WAMIT's
/// three files, nothing is renamed until all three are written.
pub fn write(data: &HydroData, path: &Path, format: Format) -> Result<(), HydroError> {
    match format {
        Format::HydroJson => crate::io::write_hydro_json(data, path),
        Format::Wamit => wamit_writer::write_wamit(data, &wamit_prefix(path)),
        Format::CapytaineNetcdf => netcdf::write_capytaine_nc(data, path),
        Format::BemioH5 => bemio::write_bemio_h5(data, path),
        Format::Nemoh | Format::Aqwa => Err(HydroError::Parse {
            file: path.display().to_string(),
            line: 0,
            message: format!("writing {format} is not supported; writable: json, wamit, nc, h5"),
        }),
    }
}
