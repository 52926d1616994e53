//! `wec._wec`: the Rust half of the Python package `wec` (PyO3, stable ABI `abi3-py39`).
//!
//! This crate only converts: Python values in, a library call (wec-hydro, wec-bem, wec-case,
//! wec-freq, wec-time), numpy arrays and dicts out. Every model value is checked where it
//! enters the model by the libraries' own checks, so a bad value gives the same message as the
//! CLI. The user-facing API, its docstrings and the xarray datasets are in the pure-Python
//! package `python/wec/`.
//!
//! Behaviour at the boundary:
//! * errors of the libraries become `ValueError` with the library's message (the text `wec`
//!   prints after `error:`);
//! * nothing panics across the FFI: every library call runs inside [`Guard::run`], which turns
//!   a panic into a `RuntimeError` naming it as a bug;
//! * long calls release the GIL (`Python::detach`) and check for Ctrl-C between steps where
//!   the library offers a progress hook.

#![warn(missing_docs)]

use std::fmt::Display;
use std::panic::{catch_unwind, AssertUnwindSafe};

use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;

pub mod bem;
pub mod case;
pub mod hydro;
pub mod sweep;

/// A `ValueError` with `message` (bad input: the library's message).
pub fn value_error(message: impl Display) -> PyErr {
    PyValueError::new_err(message.to_string())
}

/// A failure inside a library call: bad input (an error value) or a bug (a panic, caught).
#[derive(Debug)]
pub enum Failure {
    /// The library refused the input; its message.
    Input(String),
    /// A panic inside the library, caught before it reached Python; its message.
    Panic(String),
}

impl From<Failure> for PyErr {
    fn from(f: Failure) -> PyErr {
        match f {
            Failure::Input(m) => PyValueError::new_err(m),
            Failure::Panic(m) => PyRuntimeError::new_err(format!(
                "internal error in wec (a bug, please report it): {m}"
            )),
        }
    }
}

impl Display for Failure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Failure::Input(m) | Failure::Panic(m) => f.write_str(m),
        }
    }
}

/// Runs library code with panics caught.
pub struct Guard;

impl Guard {
    /// Run `f`, turning its error into [`Failure::Input`] and a panic into [`Failure::Panic`].
    pub fn run<T, E: Display>(f: impl FnOnce() -> Result<T, E>) -> Result<T, Failure> {
        match catch_unwind(AssertUnwindSafe(f)) {
            Ok(Ok(v)) => Ok(v),
            Ok(Err(e)) => Err(Failure::Input(e.to_string())),
            Err(p) => Err(Failure::Panic(
                p.downcast_ref::<&str>()
                    .map(|s| s.to_string())
                    .or_else(|| p.downcast_ref::<String>().cloned())
                    .unwrap_or_else(|| "panic".into()),
            )),
        }
    }
}

/// Run `f` on a worker thread with the GIL released, waking every 50 ms to let Python handle
/// signals: Ctrl-C (KeyboardInterrupt) returns at once. The library calls have no cancellation
/// hook, so an interrupted worker finishes its computation in the background and its result
/// is dropped.
pub fn interruptible<T, E>(
    py: Python<'_>,
    f: impl FnOnce() -> Result<T, E> + Send + 'static,
) -> PyResult<T>
where
    T: Send + 'static,
    E: Display,
{
    use std::sync::mpsc::{channel, RecvTimeoutError};
    use std::time::Duration;
    let (tx, rx) = channel();
    std::thread::Builder::new()
        .name("wec-worker".into())
        .stack_size(64 << 20)
        .spawn(move || {
            let _ = tx.send(Guard::run(f));
        })
        .map_err(|e| PyRuntimeError::new_err(format!("cannot start a worker thread: {e}")))?;
    // A Mutex makes the receiver shareable with the GIL-free closure (never contended).
    let rx = std::sync::Mutex::new(rx);
    let wait = || {
        let guard = rx.lock().unwrap_or_else(|p| p.into_inner());
        guard.recv_timeout(Duration::from_millis(50))
    };
    loop {
        match py.detach(wait) {
            Ok(r) => return r.map_err(PyErr::from),
            Err(RecvTimeoutError::Timeout) => py.check_signals()?,
            Err(RecvTimeoutError::Disconnected) => {
                return Err(PyRuntimeError::new_err(
                    "internal error in wec: the worker thread ended without a result",
                ))
            }
        }
    }
}

/// The extension module `wec._wec`.
#[pymodule]
fn _wec(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add_function(wrap_pyfunction!(hydro::read_hydro, m)?)?;
    m.add_function(wrap_pyfunction!(hydro::write_hydro, m)?)?;
    m.add_class::<case::PyCase>()?;
    m.add_class::<bem::PyBody>()?;
    m.add_function(wrap_pyfunction!(bem::mesh_generated, m)?)?;
    m.add_function(wrap_pyfunction!(bem::mesh_file, m)?)?;
    m.add_function(wrap_pyfunction!(bem::mesh_arrays, m)?)?;
    m.add_function(wrap_pyfunction!(bem::bem, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::sweep_run, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::sweep_merge, m)?)?;
    Ok(())
}
