//! The time-domain part of a BEMIO `.h5` file: radiation impulse-response functions, their
//! state-space fit and the excitation impulse-response function (MODEL.md §4–5; chapter
//! (3.47)–(3.52), (3.61)).
//!
//! `wec_hydro::formats::bemio` encodes the file; this crate depends on `wec-hydro`, not the
//! other way round, so the IRFs are computed here with the one memory-function model of the
//! project ([`MemoryFunctions`], (3.51)) and the one state-space fit
//! ([`StateSpaceRadiation`]) and handed to the writer as a [`BemioTimeDomain`].
//!
//! * Radiation IRF `K_ij(t) = g_ij(t) = (2/π) ∫₀^∞ B_ij(ω) cos(ωt) dω` at the memory
//!   functions' samples (default 0–100 s every 0.05 s).
//! * State space: each fitted pair's poles and residues realised as block-diagonal
//!   `A`, `B`, `C` (real pole `p`, residue `r`: `A = p`, `B = 1`, `C = r`; pair `α ± iβ` with
//!   residue `c' + ic''`: `A = [[α, β], [−β, α]]`, `B = [2, 0]ᵀ`, `C = [c', c'']`, so that
//!   `C e^{At} B = 2e^{αt}(c' cos βt − c'' sin βt)`), `D = 0`; `R²` of the fitted `g` on the
//!   samples; `converged` when the pair's frequency-domain fit error meets the tolerance.
//!   The symmetric pair `(j, i)` gets the same realisation.
//! * Excitation IRF: with `Γ(ω) = ∫ f(t) e^{−iωt} dt` (our `exp(+iωt)`) and `Γ(−ω) = Γ̄(ω)`,
//!   `f(t) = (1/π) ∫₀^{ω_N} [Re Γ cos ωt − Im Γ sin ωt] dω`, trapezoidal on the tabulated
//!   frequencies (as BEMIO's `excitationIRF` does), for `t ∈ [−T, T]`. It is not causal
//!   (the excitation responds to the elevation at the origin, which the incident wave
//!   reaches after it has passed the body's upwave side).
//!
//! A(∞) missing from the data is filled with the memory functions' estimate (3.48) before
//! writing, so that `added_mass/inf_freq` is the value the IRF is consistent with.

use std::path::Path;

use nalgebra::{DMatrix, DVector};
use wec_hydro::formats::bemio::{write_bemio_h5_with, BemioTimeDomain, PairRealisation};
use wec_hydro::{HydroData, HydroError};

use crate::error::TimeError;
use crate::memory::{MemoryFunctions, MemoryOptions};
use crate::state_space::{FitOptions, Pole, StateSpaceRadiation};

/// Settings of [`bemio_time_domain`].
#[derive(Clone, Debug, PartialEq)]
pub struct BemioOptions {
    /// Memory-function settings (IRF horizon and step).
    pub memory: MemoryOptions,
    /// State-space fit settings; `None`: no state space in the file.
    pub fit: Option<FitOptions>,
    /// Half-length `T` [s] of the excitation IRF window `[−T, T]`; 0: none.
    pub excitation_half_length: f64,
}

impl Default for BemioOptions {
    fn default() -> Self {
        BemioOptions {
            memory: MemoryOptions::default(),
            fit: Some(FitOptions::default()),
            excitation_half_length: 50.0,
        }
    }
}

fn hydro_err(e: HydroError) -> TimeError {
    match e {
        HydroError::Io { file, source } => TimeError::Io { file, source },
        e => TimeError::Invalid(e.to_string()),
    }
}

/// Realise one pair's poles and residues (module doc).
pub fn realise(modes: &[Pole]) -> (DMatrix<f64>, DVector<f64>, DVector<f64>) {
    let order: usize = modes
        .iter()
        .map(|m| match m {
            Pole::Real { .. } => 1,
            Pole::Pair { .. } => 2,
        })
        .sum();
    let mut a = DMatrix::zeros(order, order);
    let mut b = DVector::zeros(order);
    let mut c = DVector::zeros(order);
    let mut k = 0;
    for m in modes {
        match *m {
            Pole::Real { p, r } => {
                a[(k, k)] = p;
                b[k] = 1.0;
                c[k] = r;
                k += 1;
            }
            Pole::Pair {
                alpha,
                beta,
                cr,
                ci,
            } => {
                a[(k, k)] = alpha;
                a[(k, k + 1)] = beta;
                a[(k + 1, k)] = -beta;
                a[(k + 1, k + 1)] = alpha;
                b[k] = 2.0;
                c[k] = cr;
                c[k + 1] = ci;
                k += 2;
            }
        }
    }
    (a, b, c)
}

/// Excitation IRF `f(t)` (module doc) of `data` at `times` [s]: `[heading][time]` vectors.
pub fn excitation_irf(data: &HydroData, times: &[f64]) -> Vec<Vec<DVector<f64>>> {
    let w = &data.omega;
    let n = data.n();
    data.excitation
        .iter()
        .map(|per_w| {
            times
                .iter()
                .map(|&t| {
                    let mut f = DVector::zeros(n);
                    for k in 0..w.len().saturating_sub(1) {
                        let h = w[k + 1] - w[k];
                        for i in 0..n {
                            let term = |q: usize| {
                                let (g, x) = (per_w[q][i], w[q] * t);
                                g.re * x.cos() - g.im * x.sin()
                            };
                            f[i] += 0.5 * h * (term(k) + term(k + 1));
                        }
                    }
                    f / std::f64::consts::PI
                })
                .collect()
        })
        .collect()
}

/// The IRFs and state-space fit of `data` for its BEMIO file, and `data` with A(∞) filled
/// in from the memory functions when it was unknown.
pub fn bemio_time_domain(
    data: &HydroData,
    opts: &BemioOptions,
) -> Result<(HydroData, BemioTimeDomain), TimeError> {
    let memory = MemoryFunctions::compute(data, &opts.memory)?;
    let n = data.n();
    let times = memory.times();
    let mut irf = vec![DMatrix::zeros(n, n); times.len()];
    for i in 0..n {
        for j in 0..n {
            for (k, v) in memory.samples(i, j).into_iter().enumerate() {
                irf[k][(i, j)] = v;
            }
        }
    }
    let state_space = match &opts.fit {
        None => None,
        Some(fit_opts) => {
            let ss = StateSpaceRadiation::fit(&memory, fit_opts)?;
            let mut grid: Vec<Vec<Option<PairRealisation>>> = vec![vec![None; n]; n];
            for fit in &ss.fits {
                let (i, j) = fit.pair;
                let (a, b, c) = realise(&fit.modes);
                let g = memory.samples(i, j);
                let mean = g.iter().sum::<f64>() / g.len().max(1) as f64;
                let (mut res, mut tot) = (0.0, 0.0);
                for (t, gv) in times.iter().zip(&g) {
                    res += (fit.memory(*t) - gv).powi(2);
                    tot += (gv - mean).powi(2);
                }
                let r2 = if tot > 0.0 { 1.0 - res / tot } else { 1.0 };
                let p = PairRealisation {
                    a,
                    b,
                    c,
                    d: 0.0,
                    r2,
                    converged: fit.fit_error <= fit_opts.tolerance,
                };
                grid[j][i] = Some(p.clone());
                grid[i][j] = Some(p);
            }
            Some(grid)
        }
    };
    let excitation_time: Vec<f64> = if opts.excitation_half_length > 0.0 {
        let dt = memory.sample_dt();
        let m = (opts.excitation_half_length / dt).round() as i64;
        (-m..=m).map(|k| k as f64 * dt).collect()
    } else {
        Vec::new()
    };
    let excitation_irf = if excitation_time.is_empty() {
        Vec::new()
    } else {
        excitation_irf(data, &excitation_time)
    };
    let mut out = data.clone();
    if out.added_mass_infinite.is_none() {
        out.added_mass_infinite = Some(memory.added_mass_infinite().clone());
    }
    Ok((
        out,
        BemioTimeDomain {
            radiation_time: times,
            radiation_irf: irf,
            radiation_omega: data.omega.clone(),
            state_space,
            excitation_time,
            excitation_irf,
        },
    ))
}

/// Write `data` as a BEMIO `.h5` file with radiation IRF, state-space fit and excitation IRF
/// (the layout WEC-Sim's `readBEMIOH5` and HydroChrono read), atomically.
pub fn write_bemio_h5(data: &HydroData, path: &Path, opts: &BemioOptions) -> Result<(), TimeError> {
    let (data, td) = bemio_time_domain(data, opts)?;
    write_bemio_h5_with(&data, Some(&td), path).map_err(hydro_err)
}
