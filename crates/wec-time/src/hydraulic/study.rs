//! Control studies (chapter §3.7.5–3.7.6): the 1-D optimisation of the control parameter `G`
//! for a given latching factor `R` (Fig. 3.17), and parallel grids over `(R, G)`
//! (Figs 3.22–3.24) and over `(Φ/Hs, Te)` (Fig. 3.15).
//!
//! The functions here are generic over the simulation: they take a closure that runs one case
//! and returns its result, so that they can be driven by any PTO and any sea state. Grids run
//! in parallel with rayon; their output order is the input order whatever the thread count, so
//! a seeded study is reproducible.

use rayon::prelude::*;
use std::sync::atomic::{AtomicUsize, Ordering};

use super::error::HydraulicError;

/// Result of a 1-D maximisation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Maximum {
    /// The maximising argument.
    pub x: f64,
    /// The maximum value.
    pub value: f64,
    /// Number of function evaluations.
    pub evaluations: usize,
}

/// Maximise `f` on `[lo, hi]` by Brent's method (golden-section search with parabolic
/// interpolation; Brent 1973, ch. 5), to a relative tolerance `rel_tol` in `x`.
///
/// `f` must be unimodal on the interval for the result to be the global maximum; errors of
/// `f` are propagated.
pub fn brent_maximize<F>(
    mut f: F,
    lo: f64,
    hi: f64,
    rel_tol: f64,
    max_evaluations: usize,
) -> Result<Maximum, HydraulicError>
where
    F: FnMut(f64) -> Result<f64, HydraulicError>,
{
    if !(lo.is_finite() && hi.is_finite() && lo < hi) {
        return Err(HydraulicError::out_of_range(
            "optimiser bracket",
            format!("[{lo}, {hi}]"),
            "finite lo < hi",
        ));
    }
    if !(rel_tol.is_finite() && rel_tol > 0.0) {
        return Err(HydraulicError::out_of_range(
            "optimiser tolerance",
            rel_tol,
            "a finite number > 0",
        ));
    }
    // Brent's minimiser (shared with the frequency-domain optimisations) on g = −f; the
    // first error of f stops the search and is returned.
    let mut evaluations = 0usize;
    let mut first_error = None;
    let tol = rel_tol * lo.abs().max(hi.abs()).max(f64::MIN_POSITIVE);
    let (x, g) = wec_freq::optim::brent_min(
        |x| {
            if first_error.is_some() || evaluations >= max_evaluations {
                return f64::INFINITY;
            }
            evaluations += 1;
            match f(x) {
                Ok(v) => -v,
                Err(e) => {
                    first_error = Some(e);
                    f64::INFINITY
                }
            }
        },
        lo,
        hi,
        tol,
    );
    if let Some(e) = first_error {
        return Err(e);
    }
    Ok(Maximum {
        x,
        value: -g,
        evaluations,
    })
}

/// Maximise `f(G)` over `G ∈ [g_lo, g_hi]` [s/kg] in `ln G` (the optimum of Figs 3.17 and
/// 3.22–3.24 spans a decade), to a relative tolerance `rel_tol` in `G`.
pub fn optimize_control_g<F>(
    mut f: F,
    g_lo: f64,
    g_hi: f64,
    rel_tol: f64,
) -> Result<Maximum, HydraulicError>
where
    F: FnMut(f64) -> Result<f64, HydraulicError>,
{
    if !(g_lo > 0.0 && g_hi > g_lo && g_hi.is_finite()) {
        return Err(HydraulicError::out_of_range(
            "control-g bracket",
            format!("[{g_lo}, {g_hi}]"),
            "0 < lo < hi s/kg",
        ));
    }
    let m = brent_maximize(|lg| f(lg.exp()), g_lo.ln(), g_hi.ln(), rel_tol, 60)?;
    Ok(Maximum {
        x: m.x.exp(),
        value: m.value,
        evaluations: m.evaluations,
    })
}

/// Progress of a study: `(cases done, cases in total)`; called from worker threads.
pub type Progress<'a> = &'a (dyn Fn(usize, usize) + Sync);

/// Evaluate `f(a_i, b_j)` on the grid `a × b` in parallel (rayon), reporting progress after
/// each case. The result is row-major, `out[i][j] = f(a[i], b[j])`, independent of the
/// thread count. The first error stops nothing else but is returned.
pub fn par_grid<A, B, T, F>(
    a: &[A],
    b: &[B],
    f: F,
    progress: Option<Progress<'_>>,
) -> Result<Vec<Vec<T>>, HydraulicError>
where
    A: Sync,
    B: Sync,
    T: Send,
    F: Fn(&A, &B) -> Result<T, HydraulicError> + Sync,
{
    let total = a.len() * b.len();
    let done = AtomicUsize::new(0);
    let flat: Vec<Result<T, HydraulicError>> = (0..total)
        .into_par_iter()
        .map(|k| {
            let r = f(&a[k / b.len()], &b[k % b.len()]);
            let n = done.fetch_add(1, Ordering::Relaxed) + 1;
            if let Some(p) = progress {
                p(n, total);
            }
            r
        })
        .collect();
    let mut out: Vec<Vec<T>> = Vec::with_capacity(a.len());
    let mut it = flat.into_iter();
    for _ in 0..a.len() {
        let mut row = Vec::with_capacity(b.len());
        for _ in 0..b.len() {
            row.push(it.next().expect("grid size")?);
        }
        out.push(row);
    }
    Ok(out)
}

/// Evaluate `f(x_i)` for every `x_i` in parallel, in input order, with progress.
pub fn par_map<A, T, F>(
    xs: &[A],
    f: F,
    progress: Option<Progress<'_>>,
) -> Result<Vec<T>, HydraulicError>
where
    A: Sync,
    T: Send,
    F: Fn(&A) -> Result<T, HydraulicError> + Sync,
{
    let total = xs.len();
    let done = AtomicUsize::new(0);
    xs.par_iter()
        .map(|x| {
            let r = f(x);
            let n = done.fetch_add(1, Ordering::Relaxed) + 1;
            if let Some(p) = progress {
                p(n, total);
            }
            r
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn brent_finds_a_parabola_maximum() {
        let m = brent_maximize(|x| Ok(3.0 - (x - 1.3).powi(2)), 0.0, 5.0, 1e-8, 100).unwrap();
        assert!((m.x - 1.3).abs() < 1e-6, "{m:?}");
        assert!((m.value - 3.0).abs() < 1e-12);
        assert!(m.evaluations < 30);
    }

    #[test]
    fn optimize_g_in_log_space() {
        // Maximum of x·exp(−x/x0) at x = x0.
        let x0 = 2.5e-6;
        let m = optimize_control_g(|g| Ok(g * (-g / x0).exp()), 1e-7, 1e-4, 1e-6).unwrap();
        assert!((m.x / x0 - 1.0).abs() < 1e-4, "{m:?}");
    }

    #[test]
    fn grid_is_ordered_and_complete() {
        let a = [1.0, 2.0, 3.0];
        let b = [10.0, 20.0];
        let count = AtomicUsize::new(0);
        let prog = |_: usize, total: usize| {
            assert_eq!(total, 6);
            count.fetch_add(1, Ordering::Relaxed);
        };
        let g = par_grid(&a, &b, |x, y| Ok(x * y), Some(&prog)).unwrap();
        assert_eq!(
            g,
            vec![vec![10.0, 20.0], vec![20.0, 40.0], vec![30.0, 60.0]]
        );
        assert_eq!(count.load(Ordering::Relaxed), 6);
    }

    #[test]
    fn bad_brackets_are_errors() {
        assert!(brent_maximize(Ok, 1.0, 1.0, 1e-6, 10).is_err());
        assert!(optimize_control_g(Ok, -1.0, 1.0, 1e-6).is_err());
    }
}

// ---------------------------------------------------------------------------------------------
// Studies on the Cummins solver
// ---------------------------------------------------------------------------------------------

use super::circuit::HydraulicConfig;
use super::results::RunSummary;
use super::run::run_hydraulic;
use super::thermal::ThermalOptions;
use crate::pto::CoulombPto;
use crate::solver::Simulation;

/// The best control parameter `G` for one latching factor `R` (Fig. 3.17).
#[derive(Clone, Debug)]
pub struct ControlOptimum {
    /// Latching release factor `R`.
    pub r: f64,
    /// Maximising control parameter `G` [s/kg].
    pub g: f64,
    /// The run at `G` (mean power, pressures, excursion, …).
    pub summary: RunSummary,
    /// Number of runs of the optimiser (each with its own temperature iteration).
    pub evaluations: usize,
}

/// Search bracket and tolerance of the optimisation of `G`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GSearch {
    /// Lower end of the bracket [s/kg].
    pub g_lo: f64,
    /// Upper end of the bracket [s/kg].
    pub g_hi: f64,
    /// Relative tolerance on `G`.
    pub rel_tol: f64,
}

impl Default for GSearch {
    /// `G ∈ [0.1, 50] × 10⁻⁶ s/kg` (the chapter's optima span 0.6–7.7 × 10⁻⁶), to 0.2 %.
    fn default() -> Self {
        GSearch {
            g_lo: 0.1e-6,
            g_hi: 50e-6,
            rel_tol: 2e-3,
        }
    }
}

/// Mean absorbed power [W] of the hydraulic PTO `base` with control parameter `g` and
/// release factor `r` in `sim` (single heave DOF), after the temperature iteration.
pub fn hydraulic_power(
    sim: &Simulation,
    base: &HydraulicConfig,
    g: f64,
    r: f64,
    thermal: &ThermalOptions,
) -> Result<RunSummary, HydraulicError> {
    let cfg = base.with_control_g(g)?.with_latching(r)?;
    Ok(run_hydraulic(sim, &cfg, 0, 1, thermal)?.summary)
}

/// For latching factor `r`, the `G` maximising the mean absorbed power (Brent in `ln G`).
pub fn optimize_g_for_r(
    sim: &Simulation,
    base: &HydraulicConfig,
    r: f64,
    search: &GSearch,
    thermal: &ThermalOptions,
) -> Result<ControlOptimum, HydraulicError> {
    let m = optimize_control_g(
        |g| Ok(hydraulic_power(sim, base, g, r, thermal)?.mean_power),
        search.g_lo,
        search.g_hi,
        search.rel_tol,
    )?;
    let summary = hydraulic_power(sim, base, m.x, r, thermal)?;
    Ok(ControlOptimum {
        r,
        g: m.x,
        summary,
        evaluations: m.evaluations + 1,
    })
}

/// [`optimize_g_for_r`] for every `R` in `rs`, in parallel, in input order.
pub fn optimize_g_over_r(
    sim: &Simulation,
    base: &HydraulicConfig,
    rs: &[f64],
    search: &GSearch,
    thermal: &ThermalOptions,
    progress: Option<Progress<'_>>,
) -> Result<Vec<ControlOptimum>, HydraulicError> {
    par_map(
        rs,
        |&r| optimize_g_for_r(sim, base, r, search, thermal),
        progress,
    )
}

/// The grid of runs over `(R, G)` (Figs 3.22–3.24): `out[i][j]` is the run at `rs[i]`,
/// `gs[j]`, computed in parallel.
pub fn grid_r_g(
    sim: &Simulation,
    base: &HydraulicConfig,
    rs: &[f64],
    gs: &[f64],
    thermal: &ThermalOptions,
    progress: Option<Progress<'_>>,
) -> Result<Vec<Vec<RunSummary>>, HydraulicError> {
    par_grid(
        rs,
        gs,
        |&r, &g| hydraulic_power(sim, base, g, r, thermal),
        progress,
    )
}

/// One point of the constant-force study of Fig. 3.15.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CoulombPoint {
    /// Coulomb force Φ [N].
    pub force: f64,
    /// Mean absorbed power `P̄` [W] (3.93–3.94).
    pub mean_power: f64,
    /// Mean pumped flow per unit ram area, i.e. mean `|ξ'|` [m/s] (`q/Sc`, §3.7.5).
    pub mean_speed: f64,
    /// Fraction of time held.
    pub held_fraction: f64,
    /// Largest `|ξ|` [m].
    pub max_displacement: f64,
}

/// The constant-Φ Coulomb study (Fig. 3.15): for every simulation `sims[i]` (e.g. one sea
/// state per `Te`) and force `forces[j]` [N], the run with [`CoulombPto`] of level Φ and
/// release factor `r`, in parallel. `out[i][j]`.
pub fn coulomb_grid(
    sims: &[Simulation],
    forces: &[f64],
    r: f64,
    progress: Option<Progress<'_>>,
) -> Result<Vec<Vec<CoulombPoint>>, HydraulicError> {
    par_grid(
        sims,
        forces,
        |sim, &phi| {
            let pto = CoulombPto::single(phi, r)?;
            let res = sim.run(&pto)?;
            let s = &res.summary;
            // P̄ = Φ mean|ξ'| exactly (3.93), so the mean speed follows from the exact P̄.
            let mean_speed = if phi > 0.0 {
                s.mean_pto_power / phi
            } else {
                f64::NAN
            };
            Ok(CoulombPoint {
                force: phi,
                mean_power: s.mean_pto_power,
                mean_speed,
                held_fraction: s.held_fraction,
                max_displacement: s.max_displacement[0],
            })
        },
        progress,
    )
}
