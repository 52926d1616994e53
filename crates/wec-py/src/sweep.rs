//! `wec.sweep`: the sea-state sweep of `wec_case::sweep` (power matrix, MAEP, capture
//! length) on a case, whole or one shard `K/N` (cells with `index % N = K − 1`), and the
//! merge of shards, which the library makes bit-identical to the single run. The Dask door
//! (`python/wec/_sweep.py`) runs one shard per task.

use std::path::Path;
use std::sync::atomic::{AtomicUsize, Ordering};

use pyo3::prelude::*;
use wec_case::sweep::{
    merge, Columns, Optimize, SeaStateTable, Shard, Sweep, SweepOptions, SweepResult,
};

use crate::case::PyCase;
use crate::{interruptible, value_error};

/// Run the sweep of `case` over the sea states of `csv_text` (columns found by their default
/// names: hs, te or tp, weight, gamma), all cells or shard `(k, n)`; returns the
/// `SweepResult` as JSON text (what `wec sweep --out` writes). `progress(cells_done)` is
/// called as cells finish.
#[pyfunction]
#[pyo3(signature = (case, csv_text=None, case_source=None, optimize=None, width=None, rated_power=None, seeds=None, shard=None, progress=None))]
#[allow(clippy::too_many_arguments)]
pub fn sweep_run(
    py: Python<'_>,
    case: &PyCase,
    csv_text: Option<String>,
    case_source: Option<(std::path::PathBuf, String)>,
    optimize: Option<String>,
    width: Option<f64>,
    rated_power: Option<f64>,
    seeds: Option<usize>,
    shard: Option<(usize, usize)>,
    progress: Option<Py<PyAny>>,
) -> PyResult<String> {
    let shard = match shard {
        None => None,
        Some((k, n)) => Some(Shard::parse(&format!("{k}/{n}")).map_err(value_error)?),
    };
    let case = case.case.clone();
    interruptible(py, move || {
        // The case file's [sweep] table: its grid (when no sea states are given) and the
        // defaults of the settings, as `wec sweep` takes them.
        let from_case = match &case_source {
            Some((path, text)) => SeaStateTable::from_case_text(path, text)?,
            None => None,
        };
        let cs = from_case
            .as_ref()
            .map(|(_, s)| s.clone())
            .unwrap_or_default();
        let options = SweepOptions {
            optimize: match optimize.as_deref() {
                Some(o) => Some(Optimize::parse(o)?),
                None => cs.optimize,
            },
            width: width.or(cs.width),
            rated_power: rated_power.or(cs.rated_power),
            seeds: seeds.or(cs.seeds).unwrap_or(1),
            ..Default::default()
        };
        let sweep = Sweep::new(&case, &options)?;
        let table = match (&csv_text, from_case) {
            (Some(t), _) => {
                SeaStateTable::from_csv_text(Path::new("sea_states"), t, &Columns::default(), None)?
            }
            (None, Some((t, _))) => t,
            (None, None) => {
                return Err(wec_case::CaseError::Invalid(
                    "no sea states: give sea_states, or a [sweep] table in the case".into(),
                ))
            }
        };
        let done = AtomicUsize::new(0);
        let on_done = |_: &wec_case::sweep::CellResult| {
            let n = done.fetch_add(1, Ordering::Relaxed) + 1;
            if let Some(cb) = &progress {
                Python::attach(|py| {
                    if let Err(e) = cb.call1(py, (n,)) {
                        e.write_unraisable(py, None);
                    }
                });
            }
        };
        let r = sweep.run(&table, shard, Vec::new(), Some(&on_done))?;
        serde_json::to_string(&r).map_err(|e| wec_case::CaseError::Invalid(e.to_string()))
    })
}

/// Merge shard results (JSON texts of [`sweep_run`]) into the single run's result. The
/// shards ran on cases rebuilt from absolute paths; `case` (the local case) names the case
/// in the result as a local run would (the only field that depends on where it ran).
#[pyfunction]
#[pyo3(signature = (parts, case=None))]
pub fn sweep_merge(parts: Vec<String>, case: Option<&PyCase>) -> PyResult<String> {
    let parts: Vec<SweepResult> = parts
        .iter()
        .enumerate()
        .map(|(k, p)| {
            serde_json::from_str(p).map_err(|e| {
                value_error(format!("merge: part {} is not a sweep result: {e}", k + 1))
            })
        })
        .collect::<PyResult<_>>()?;
    let mut r = crate::Guard::run(|| merge(parts))?;
    if let Some(c) = case {
        r.meta.case = c.case.path.as_ref().map(|p| p.display().to_string());
    }
    serde_json::to_string(&r).map_err(value_error)
}
