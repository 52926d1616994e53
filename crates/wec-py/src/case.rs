//! `wec.Case`: the one validated model of a run ([`wec_case::Case`]) from a case file, TOML
//! text or a dict, run by [`wec_case::run::run`] into the summary of `wec run --json`
//! ([`wec_case::summary`], shared with the CLI) and the time series as numpy arrays.

use std::path::{Path, PathBuf};

use numpy::ndarray::{Array1, Array2};
use numpy::IntoPyArray;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use wec_case::Domain;
use wec_hydro::Hydrodynamics;
use wec_time::output::TimeSeries;

use crate::{interruptible, value_error};

/// A validated case (Python class `wec._wec.Case`; the public face is `wec.Case`).
#[pyclass(name = "Case", module = "wec._wec", frozen)]
pub struct PyCase {
    /// The model; cloned for each run so that the object stays as loaded.
    pub case: wec_case::Case,
}

/// The case of a TOML text; `path` locates the relative paths inside it and names it in
/// errors (a file that need not exist: `<dir>/<string>`).
pub fn parse(path: &Path, text: &str) -> PyResult<wec_case::Case> {
    let (path, text) = (path.to_path_buf(), text.to_string());
    crate::Guard::run(|| wec_case::file::parse(&path, &text)).map_err(PyErr::from)
}

/// TOML text from the JSON text of a dict (`serde_json` → `toml`): the case-file schema is
/// the one door, so a dict is checked exactly as a file.
fn toml_of_json(json: &str) -> PyResult<String> {
    let v: serde_json::Value =
        serde_json::from_str(json).map_err(|e| value_error(format!("case dict: {e}")))?;
    if !v.is_object() {
        return Err(value_error("a case dict must be a mapping of tables"));
    }
    let t: toml::Value = serde_json::from_value(v)
        .map_err(|e| value_error(format!("case dict: not representable in TOML: {e}")))?;
    toml::to_string(&t)
        .map_err(|e| value_error(format!("case dict: not representable in TOML: {e}")))
}

fn series_dict<'py>(py: Python<'py>, s: &TimeSeries) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    // `[row][sample]` in the library; `(sample, row)` here, time first as in a table.
    let nt = s.time.len();
    let cols = |rows: &Vec<Vec<f64>>| -> Array2<f64> {
        Array2::from_shape_fn((nt, rows.len()), |(t, i)| {
            rows[i].get(t).copied().unwrap_or(f64::NAN)
        })
    };
    d.set_item("time", Array1::from_vec(s.time.clone()).into_pyarray(py))?;
    d.set_item("dof_labels", PyList::new(py, &s.dof_labels)?)?;
    d.set_item("rotational", PyList::new(py, &s.rotational)?)?;
    for (k, v) in [
        ("position", &s.position),
        ("velocity", &s.velocity),
        ("acceleration", &s.acceleration),
        ("excitation", &s.excitation),
        ("radiation_memory", &s.radiation_memory),
        ("pto_force", &s.pto_force),
        ("pto_states", &s.pto_states),
        ("pto_outputs", &s.pto_outputs),
    ] {
        d.set_item(k, cols(v).into_pyarray(py))?;
    }
    d.set_item(
        "pto_power",
        Array1::from_vec(s.pto_power.clone()).into_pyarray(py),
    )?;
    d.set_item(
        "absorbed_power",
        Array1::from_vec(s.absorbed_power.clone()).into_pyarray(py),
    )?;
    d.set_item(
        "held",
        Array1::from_iter(s.held.iter().copied()).into_pyarray(py),
    )?;
    d.set_item("pto_state_names", PyList::new(py, &s.pto_state_names)?)?;
    d.set_item("pto_output_names", PyList::new(py, &s.pto_output_names)?)?;
    Ok(d)
}

#[pymethods]
impl PyCase {
    /// Load a case file (paths inside it are relative to it).
    #[staticmethod]
    fn from_file(path: PathBuf) -> PyResult<Self> {
        let case = crate::Guard::run(|| wec_case::file::load(&path))?;
        Ok(PyCase { case })
    }

    /// A case from TOML text; relative paths inside it are relative to `base` (a directory).
    #[staticmethod]
    fn from_toml(text: &str, base: PathBuf) -> PyResult<Self> {
        Ok(PyCase {
            case: parse(&base.join("<string>"), text)?,
        })
    }

    /// A case from the JSON text of a dict in the case-file schema.
    #[staticmethod]
    fn from_json(json: &str, base: PathBuf) -> PyResult<Self> {
        let text = toml_of_json(json)?;
        Ok(PyCase {
            case: parse(&base.join("<dict>"), &text)?,
        })
    }

    /// TOML text of the JSON text of a dict (what `from_json` parses).
    #[staticmethod]
    fn toml_of_json(json: &str) -> PyResult<String> {
        toml_of_json(json)
    }

    /// The case's title, if any.
    #[getter]
    fn title(&self) -> Option<String> {
        self.case.title.clone()
    }

    /// `"frequency"` or `"time"`.
    #[getter]
    fn domain(&self) -> &'static str {
        match self.case.domain {
            Domain::Frequency => "frequency",
            Domain::Time(_) => "time",
        }
    }

    /// The labels of the active DOFs (`float_heave`).
    #[getter]
    fn dof_labels(&self) -> Vec<String> {
        self.case.system.assembly.dof_labels()
    }

    /// A copy with the overrides of `wec run`: `coupling` (`--coupling on|off`) and
    /// `domain` (`--domain frequency|time`).
    #[pyo3(signature = (coupling=None, domain=None))]
    fn with_overrides(&self, coupling: Option<bool>, domain: Option<&str>) -> PyResult<Self> {
        let mut case = self.case.clone();
        if let Some(c) = coupling {
            case.set_coupling(c);
        }
        match (domain, &case.domain) {
            (None, _) | (Some("time"), Domain::Time(_)) => {}
            (Some("frequency"), _) => {
                crate::Guard::run(|| case.use_frequency_domain())?;
            }
            (Some("time"), Domain::Frequency) => {
                return Err(value_error(
                    "domain = 'time': the case has no time-domain settings ([analysis] domain = \"time\", duration, dt, ramp)",
                ))
            }
            (Some(d), _) => {
                return Err(value_error(format!(
                    "domain = '{d}' is not allowed: expected 'frequency' or 'time'"
                )))
            }
        }
        Ok(PyCase { case })
    }

    /// Run the case (GIL released; Ctrl-C interrupts the wait). Returns a dict: `summary`
    /// (the JSON text of `wec run --json`), `text`, `warnings` and `series` (time domain:
    /// a dict of numpy arrays; else None). `progress(evaluation, g, power)` is called during
    /// an optimisation of the hydraulic control G.
    #[pyo3(signature = (progress=None))]
    fn run<'py>(
        &self,
        py: Python<'py>,
        progress: Option<Py<PyAny>>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let case = self.case.clone();
        let (summary, results) = interruptible(py, move || {
            let mut case = case;
            let mut hook = |count: usize, g: f64, p: f64| {
                if let Some(cb) = &progress {
                    Python::attach(|py| {
                        if let Err(e) = cb.call1(py, (count, g, p)) {
                            e.write_unraisable(py, None);
                        }
                    });
                }
            };
            let results = wec_case::run(&mut case, Some(&mut hook))?;
            if let (Some(tr), Domain::Time(ts)) = (&results.time, &case.domain) {
                if let Some(path) = ts.csv() {
                    tr.result.series.write_csv_file(path)?;
                }
            }
            let s = wec_case::summary::summary(&case, &results)?;
            Ok::<_, wec_case::CaseError>((s, results))
        })?;
        let d = PyDict::new(py);
        d.set_item("summary", summary.json.to_string())?;
        d.set_item("text", summary.text)?;
        d.set_item("warnings", PyList::new(py, summary.warnings)?)?;
        match &results.time {
            Some(tr) => d.set_item("series", series_dict(py, &tr.result.series)?)?,
            None => d.set_item("series", py.None())?,
        }
        Ok(d)
    }
}
