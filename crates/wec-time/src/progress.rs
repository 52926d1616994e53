//! Progress of long time-domain runs (issue 11: "progress on long jobs so nothing looks
//! hung"): a process-wide reporter, set once by a front end (the CLI sets one that writes to
//! a terminal's stderr), called by the solver every 65 536 steps of a run of at least
//! [`MIN_STEPS`] steps and once at its end. Without a reporter nothing happens.
//!
//! A global instead of a field of [`crate::SimulationConfig`]: the callback is a property of
//! the process's user interface, not of the model, and every library entry point that runs
//! the solver (cases, hydraulic iterations, sweeps) then reports without threading it through.

use std::sync::OnceLock;

/// Runs shorter than this many steps do not report.
pub const MIN_STEPS: usize = 1 << 18;

type Reporter = Box<dyn Fn(usize, usize) + Send + Sync>;

static REPORTER: OnceLock<Reporter> = OnceLock::new();

/// Install the reporter `f(step, total_steps)`; only the first call takes effect (returns
/// `false` for a later one).
pub fn set_reporter(f: impl Fn(usize, usize) + Send + Sync + 'static) -> bool {
    REPORTER.set(Box::new(f)).is_ok()
}

/// Report `step` of `total` if a reporter is installed and the run is long.
pub(crate) fn report(step: usize, total: usize) {
    if total >= MIN_STEPS && (step.is_multiple_of(1 << 16) || step == total) {
        if let Some(f) = REPORTER.get() {
            f(step, total);
        }
    }
}
