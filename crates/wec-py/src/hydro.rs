//! [`HydroData`] to and from a dict of numpy arrays in Capytaine's dataset layout, which the
//! pure-Python part (`wec/_hydro.py`) turns into an `xarray.Dataset`.
//!
//! | key | shape | meaning |
//! |---|---|---|
//! | `omega` | `(nω,)` | ω [rad/s] |
//! | `dof_names` | `n` strings | Capytaine's DOF names: `Heave` (one body) or `body__Heave` |
//! | `body_names` | strings | bodies in index order |
//! | `added_mass`, `radiation_damping` | `(nω, n, n)` `[ω, radiating j, influenced i]` | A_ij, B_ij (3.17): force on i from motion of j |
//! | `wave_direction` | `(nβ,)` | β [rad] |
//! | `excitation_force` (and `Froude_Krylov_force`, `diffraction_force` where known) | `(nω, nβ, n)` complex | Γ_i(ω, β) per unit amplitude (3.61), in Capytaine's `exp(−iωt)` |
//! | `hydrostatic_stiffness`, `inertia_matrix` | `(n, n)` `[influenced i, radiating j]` | C (3.9), M |
//! | `added_mass_infinite_frequency`, `added_mass_zero_frequency` | `(n, n)` `[radiating, influenced]`, optional | A(∞), A(0) (3.48) |
//! | `rho`, `g`, `water_depth` | floats | ρ [kg/m³], g [m/s²], h [m] (`inf`: deep water) |
//! | `wavenumber` | `(nω,)` | k from the dispersion relation ω² = g k tanh k h (MODEL.md §1) |
//! | `rotation_center`, `center_of_mass`, `center_of_buoyancy` | `(nbodies, 3)` [m], NaN where unknown | [`BodyInfo`] |
//! | `displaced_volume` | `(nbodies,)` [m³], NaN where unknown | |
//! | `source` | string | provenance |
//!
//! **Convention** (MODEL.md §0): this crate's complex amplitudes use `exp(+iωt)`, Capytaine's
//! `exp(−iωt)`, with the same phase reference (the incident elevation at the origin) and the
//! same β; the conversion is the complex conjugate of every excitation value, as in
//! `wec_hydro::formats::netcdf`. A, B, C and M are real and carry over unchanged.
//!
//! Only conversion happens here: the data entering from Python pass the same checks as a
//! file read by `wec_hydro::formats::read` ([`HydroData::validated`],
//! `wec_hydro::validate::check_data` and the import checks).

use std::path::Path;

use nalgebra::{DMatrix, DVector};
use num_complex::Complex64;
use numpy::ndarray::{Array1, Array2, Array3};
use numpy::{IntoPyArray, PyReadonlyArray1, PyReadonlyArray2, PyReadonlyArray3};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use wec_hydro::formats::{self, Format, ReadOptions};
use wec_hydro::wamit::ExcitationKind;
use wec_hydro::{BodyInfo, Depth, Dof, HydroData, Mode};

use crate::{value_error, Guard};

/// Excitation `[heading][frequency]` vectors, as in [`HydroData::excitation`].
pub type Excitation = Vec<Vec<DVector<Complex64>>>;

/// Capytaine's capitalised mode name (`Heave`).
fn mode_title(mode: Mode) -> String {
    let name = mode.name();
    let mut c = name.chars();
    match c.next() {
        Some(f) => f.to_ascii_uppercase().to_string() + c.as_str(),
        None => String::new(),
    }
}

/// Capytaine's DOF names of `data`: the bare mode for one body, `body__Mode` for several.
pub fn dof_names(data: &HydroData) -> Vec<String> {
    data.dofs
        .iter()
        .map(|d| {
            if data.bodies.len() <= 1 {
                mode_title(d.mode)
            } else {
                let body = data
                    .bodies
                    .get(d.body)
                    .map(|b| b.name.clone())
                    .unwrap_or_else(|| format!("body{}", d.body));
                format!("{body}__{}", mode_title(d.mode))
            }
        })
        .collect()
}

fn excitation_array(exc: &Excitation, nw: usize, n: usize) -> Array3<Complex64> {
    let nb = exc.len();
    Array3::from_shape_fn((nw, nb, n), |(w, b, i)| exc[b][w][i].conj())
}

fn point_rows(bodies: &[BodyInfo], f: impl Fn(&BodyInfo) -> Option<[f64; 3]>) -> Array2<f64> {
    Array2::from_shape_fn((bodies.len(), 3), |(b, k)| {
        f(&bodies[b]).map_or(f64::NAN, |p| p[k])
    })
}

/// The dict of the module doc for `data`, with the Froude–Krylov and diffraction parts where
/// known.
pub fn to_dict<'py>(
    py: Python<'py>,
    data: &HydroData,
    froude_krylov: Option<&Excitation>,
    diffraction: Option<&Excitation>,
) -> PyResult<Bound<'py, PyDict>> {
    let n = data.n();
    let nw = data.omega.len();
    let d = PyDict::new(py);
    d.set_item(
        "omega",
        Array1::from_vec(data.omega.clone()).into_pyarray(py),
    )?;
    d.set_item("dof_names", PyList::new(py, dof_names(data))?)?;
    d.set_item(
        "body_names",
        PyList::new(py, data.bodies.iter().map(|b| b.name.clone()))?,
    )?;
    let table = |t: &[DMatrix<f64>]| Array3::from_shape_fn((nw, n, n), |(w, j, i)| t[w][(i, j)]);
    d.set_item("added_mass", table(&data.added_mass).into_pyarray(py))?;
    d.set_item(
        "radiation_damping",
        table(&data.radiation_damping).into_pyarray(py),
    )?;
    d.set_item(
        "wave_direction",
        Array1::from_vec(data.headings.clone()).into_pyarray(py),
    )?;
    d.set_item(
        "excitation_force",
        excitation_array(&data.excitation, nw, n).into_pyarray(py),
    )?;
    for (key, part) in [
        ("Froude_Krylov_force", froude_krylov),
        ("diffraction_force", diffraction),
    ] {
        if let Some(p) = part {
            d.set_item(key, excitation_array(p, nw, n).into_pyarray(py))?;
        }
    }
    let square = |m: &DMatrix<f64>| Array2::from_shape_fn((n, n), |(i, j)| m[(i, j)]);
    d.set_item(
        "hydrostatic_stiffness",
        square(&data.hydrostatic_stiffness).into_pyarray(py),
    )?;
    d.set_item("inertia_matrix", square(&data.mass).into_pyarray(py))?;
    // [radiating, influenced], as the NetCDF writer stores them.
    let rad_inf = |m: &DMatrix<f64>| Array2::from_shape_fn((n, n), |(j, i)| m[(i, j)]);
    if let Some(m) = &data.added_mass_infinite {
        d.set_item("added_mass_infinite_frequency", rad_inf(m).into_pyarray(py))?;
    }
    if let Some(m) = &data.added_mass_zero {
        d.set_item("added_mass_zero_frequency", rad_inf(m).into_pyarray(py))?;
    }
    d.set_item("rho", data.density)?;
    d.set_item("g", data.gravity)?;
    d.set_item("water_depth", data.depth.finite().unwrap_or(f64::INFINITY))?;
    let k: Vec<f64> = data
        .omega
        .iter()
        .map(|&w| wec_waves::dispersion::wavenumber(w, data.depth, data.gravity))
        .collect();
    d.set_item("wavenumber", Array1::from_vec(k).into_pyarray(py))?;
    d.set_item(
        "rotation_center",
        point_rows(&data.bodies, |b| Some(b.reference_point)).into_pyarray(py),
    )?;
    d.set_item(
        "center_of_mass",
        point_rows(&data.bodies, |b| b.centre_of_gravity).into_pyarray(py),
    )?;
    d.set_item(
        "center_of_buoyancy",
        point_rows(&data.bodies, |b| b.centre_of_buoyancy).into_pyarray(py),
    )?;
    d.set_item(
        "displaced_volume",
        Array1::from_iter(data.bodies.iter().map(|b| b.volume.unwrap_or(f64::NAN)))
            .into_pyarray(py),
    )?;
    d.set_item("source", data.source.clone())?;
    Ok(d)
}

/// Read any file `wec` reads (format detected as `wec hydro show` does), with the import
/// checks; the Froude–Krylov and diffraction parts too where the format keeps them apart.
#[pyfunction]
#[pyo3(signature = (path, density=None, gravity=None, force=false))]
pub fn read_hydro<'py>(
    py: Python<'py>,
    path: std::path::PathBuf,
    density: Option<f64>,
    gravity: Option<f64>,
    force: bool,
) -> PyResult<Bound<'py, PyDict>> {
    let opts = ReadOptions {
        density,
        gravity,
        force,
        ..Default::default()
    };
    let (data, parts) = py.detach(|| {
        Guard::run(|| -> Result<_, String> {
            let format = formats::detect(&path).map_err(|e| e.to_string())?;
            let data = formats::read(&path, &opts)
                .map_err(|e| format!("reading {}: {e}", path.display()))?;
            let part = |kind| {
                let o = ReadOptions {
                    excitation: kind,
                    ..opts.clone()
                };
                formats::read_unchecked(&path, &o)
                    .ok()
                    .filter(|d| d.omega == data.omega && d.headings == data.headings)
                    .map(|d| d.excitation)
            };
            let parts = if format.has_excitation_parts() {
                part(ExcitationKind::FroudeKrylov).zip(part(ExcitationKind::Scattering))
            } else {
                None
            };
            Ok((data, parts))
        })
    })?;
    let (fk, sc) = match &parts {
        Some((a, b)) => (Some(a), Some(b)),
        None => (None, None),
    };
    to_dict(py, &data, fk, sc)
}

/// A required item of the dict.
fn item<'py>(d: &Bound<'py, PyDict>, key: &str) -> PyResult<Bound<'py, PyAny>> {
    d.get_item(key)?
        .ok_or_else(|| value_error(format!("the dataset has no {key}")))
}

/// An optional item (absent or None).
fn opt_item<'py>(d: &Bound<'py, PyDict>, key: &str) -> PyResult<Option<Bound<'py, PyAny>>> {
    Ok(d.get_item(key)?.filter(|v| !v.is_none()))
}

fn shape_err(key: &str, got: &[usize], want: &[usize]) -> PyErr {
    value_error(format!(
        "{key} has shape {got:?}; expected {want:?} (omega, DOFs, wave directions of the dataset)"
    ))
}

fn matrices(d: &Bound<'_, PyDict>, key: &str, nw: usize, n: usize) -> PyResult<Vec<DMatrix<f64>>> {
    let v = item(d, key)?;
    let a: PyReadonlyArray3<f64> = v
        .extract()
        .map_err(|_| value_error(format!("{key} must be a 3-D array of floats")))?;
    let a = a.as_array();
    if a.shape() != [nw, n, n] {
        return Err(shape_err(key, a.shape(), &[nw, n, n]));
    }
    Ok((0..nw)
        .map(|w| DMatrix::from_fn(n, n, |i, j| a[(w, j, i)]))
        .collect())
}

/// An `(n, n)` matrix; `influenced_first`: stored `[influenced, radiating]`, else the reverse.
fn matrix(
    v: &Bound<'_, PyAny>,
    key: &str,
    n: usize,
    influenced_first: bool,
) -> PyResult<DMatrix<f64>> {
    let a: PyReadonlyArray2<f64> = v
        .extract()
        .map_err(|_| value_error(format!("{key} must be a 2-D array of floats")))?;
    let a = a.as_array();
    if a.shape() != [n, n] {
        return Err(shape_err(key, a.shape(), &[n, n]));
    }
    Ok(DMatrix::from_fn(n, n, |i, j| {
        if influenced_first {
            a[(i, j)]
        } else {
            a[(j, i)]
        }
    }))
}

fn excitation(
    v: &Bound<'_, PyAny>,
    key: &str,
    nw: usize,
    nb: usize,
    n: usize,
) -> PyResult<Excitation> {
    let a: PyReadonlyArray3<Complex64> = v
        .extract()
        .map_err(|_| value_error(format!("{key} must be a 3-D array of complex numbers")))?;
    let a = a.as_array();
    if a.shape() != [nw, nb, n] {
        return Err(shape_err(key, a.shape(), &[nw, nb, n]));
    }
    Ok((0..nb)
        .map(|b| {
            (0..nw)
                .map(|w| DVector::from_fn(n, |i, _| a[(w, b, i)].conj()))
                .collect()
        })
        .collect())
}

fn vector(d: &Bound<'_, PyDict>, key: &str) -> PyResult<Vec<f64>> {
    let a: PyReadonlyArray1<f64> = item(d, key)?
        .extract()
        .map_err(|_| value_error(format!("{key} must be a 1-D array of floats")))?;
    Ok(a.as_array().to_vec())
}

fn float(d: &Bound<'_, PyDict>, key: &str) -> PyResult<f64> {
    item(d, key)?
        .extract()
        .map_err(|_| value_error(format!("{key} must be a number")))
}

/// Bodies and DOFs from Capytaine's DOF names (`Heave`, `body__Heave`); bodies in order of
/// first appearance, a bare mode belonging to the one body `single`.
fn parse_dofs(names: &[String], single: &str) -> PyResult<(Vec<BodyInfo>, Vec<Dof>)> {
    let mut bodies: Vec<BodyInfo> = Vec::new();
    let mut dofs = Vec::new();
    for name in names {
        let (body, mode) = match name.rsplit_once("__") {
            Some((b, m)) => (b.to_string(), m),
            None => (single.to_string(), name.as_str()),
        };
        let mode = Mode::parse(&mode.trim().to_ascii_lowercase()).ok_or_else(|| {
            value_error(format!(
                "DOF name {name:?}: expected Surge, Sway, Heave, Roll, Pitch or Yaw, optionally prefixed by 'body__'"
            ))
        })?;
        let b = match bodies.iter().position(|x| x.name == body) {
            Some(b) => b,
            None => {
                bodies.push(BodyInfo::named(&body));
                bodies.len() - 1
            }
        };
        let dof = Dof::new(b, mode);
        if dofs.contains(&dof) {
            return Err(value_error(format!("DOF {name:?} appears twice")));
        }
        dofs.push(dof);
    }
    Ok((bodies, dofs))
}

/// [`HydroData`] from the dict of the module doc, checked as a file read would be.
pub fn from_dict(d: &Bound<'_, PyDict>) -> PyResult<HydroData> {
    let names: Vec<String> = item(d, "dof_names")?
        .extract()
        .map_err(|_| value_error("dof_names must be a list of strings"))?;
    let single: String = match opt_item(d, "body_name")? {
        Some(v) => v
            .extract()
            .map_err(|_| value_error("body_name must be a string"))?,
        None => "body".into(),
    };
    let (mut bodies, dofs) = parse_dofs(&names, &single)?;
    let n = dofs.len();
    let omega = vector(d, "omega")?;
    let nw = omega.len();
    let headings = vector(d, "wave_direction")?;
    let nb = headings.len();
    let added_mass = matrices(d, "added_mass", nw, n)?;
    let radiation_damping = matrices(d, "radiation_damping", nw, n)?;
    let exc = excitation(&item(d, "excitation_force")?, "excitation_force", nw, nb, n)?;
    let opt_matrix = |key: &str, influenced_first: bool| -> PyResult<Option<DMatrix<f64>>> {
        opt_item(d, key)?
            .map(|v| matrix(&v, key, n, influenced_first))
            .transpose()
    };
    let zeros = || DMatrix::zeros(n, n);
    let hydrostatic_stiffness = opt_matrix("hydrostatic_stiffness", true)?.unwrap_or_else(zeros);
    let mass = opt_matrix("inertia_matrix", true)?.unwrap_or_else(zeros);
    let h = float(d, "water_depth")?;
    let depth = if h == f64::INFINITY {
        Depth::Infinite
    } else if h.is_finite() && h > 0.0 {
        Depth::Finite(h)
    } else {
        return Err(value_error(format!(
            "water_depth = {h}: must be > 0 m or inf (deep water)"
        )));
    };
    let density = float(d, "rho")?;
    let gravity = float(d, "g")?;
    for (name, v) in [("rho", density), ("g", gravity)] {
        if !(v.is_finite() && v > 0.0) {
            return Err(value_error(format!(
                "{name} = {v}: must be a finite number > 0"
            )));
        }
    }
    if let Some(v) = opt_item(d, "rotation_center")? {
        let a: PyReadonlyArray2<f64> = v
            .extract()
            .map_err(|_| value_error("rotation_center must be a 2-D array (body, xyz)"))?;
        let a = a.as_array();
        if a.shape() == [bodies.len(), 3] {
            for (b, body) in bodies.iter_mut().enumerate() {
                body.reference_point = [a[(b, 0)], a[(b, 1)], a[(b, 2)]];
            }
        }
    }
    let source: String = match opt_item(d, "source")? {
        Some(v) => v.extract().unwrap_or_default(),
        None => String::new(),
    };
    let data = HydroData {
        bodies,
        dofs,
        omega,
        added_mass,
        radiation_damping,
        headings,
        excitation: exc,
        added_mass_infinite: opt_matrix("added_mass_infinite_frequency", false)?,
        added_mass_zero: opt_matrix("added_mass_zero_frequency", false)?,
        hydrostatic_stiffness,
        mass,
        density,
        gravity,
        depth,
        source: if source.is_empty() {
            "xarray dataset (Python)".into()
        } else {
            source
        },
    };
    let data = data.validated().map_err(value_error)?;
    wec_hydro::validate::check_data(&data).map_err(value_error)?;
    Ok(data)
}

/// Write the dict of the module doc to `path` (`format`: json, wamit, nc, h5; default from
/// the extension, as `wec convert`). Written to a temporary file and renamed into place.
#[pyfunction]
#[pyo3(signature = (data, path, format=None, force=false))]
pub fn write_hydro(
    py: Python<'_>,
    data: &Bound<'_, PyDict>,
    path: std::path::PathBuf,
    format: Option<String>,
    force: bool,
) -> PyResult<()> {
    let data = from_dict(data)?;
    let format = match format {
        Some(f) => match Format::parse(&f) {
            Some(f) if Format::writable().contains(&f) => f,
            _ => {
                return Err(value_error(format!(
                    "format = '{f}' is not allowed: expected json, wamit, nc or h5"
                )))
            }
        },
        None => Format::for_output(&path).ok_or_else(|| {
            value_error(format!(
                "{}: cannot tell the output format from '.{}': give format='json', 'wamit', 'nc' or 'h5'",
                path.display(),
                path.extension().unwrap_or_default().to_string_lossy()
            ))
        })?,
    };
    if !force {
        if let Some(reason) = wec_hydro::import::import_checks(&data).refusal() {
            return Err(value_error(format!(
                "{}: {reason} (override with force=True)",
                path.display()
            )));
        }
    }
    Ok(py.detach(|| Guard::run(|| write(&data, &path, format)))?)
}

fn write(data: &HydroData, path: &Path, format: Format) -> Result<(), String> {
    if format == Format::BemioH5 {
        // The complete BEMIO file (radiation IRF, state space, excitation IRF), as wec convert.
        let (data, td) = wec_time::bemio::bemio_time_domain(data, &Default::default())
            .map_err(|e| format!("impulse responses for {}: {e}", path.display()))?;
        let bytes = formats::bemio::bemio_h5_bytes(&data, Some(&td)).map_err(|e| e.to_string())?;
        wec_waves::files::write_file(path, &bytes)
            .map_err(|e| format!("writing {}: {e}", path.display()))
    } else {
        formats::write(data, path, format).map_err(|e| e.to_string())
    }
}
