//! State-space approximation of the radiation convolution (MODEL.md §5; an alternative to
//! the convolution of (3.52)).
//!
//! # Method: vector fitting of the radiation impedance
//! For each active DOF pair the impedance `K_ij(iω) = B_ij(ω) + iω(A_ij(ω) − A_ij(∞)) =
//! ∫₀^∞ g_ij(s) e^{−iωs} ds` (3.47) is fitted by a strictly proper rational function
//! `Σ_k r_k/(s − p_k)` (`K → 0` as `ω → ∞`) by **vector fitting** (Gustavsen & Semlyen,
//! IEEE Trans. Power Delivery 14, 1999): starting from complex-pair poles spread over the
//! band (`p = −β/100 ± iβ`), each iteration solves the linearised least-squares problem
//! `Σ c_k φ_k(s) − K(s) Σ c̃_k φ_k(s) ≈ K(s)` (real basis `φ` for conjugate pairs), takes the
//! zeros of `σ(s) = 1 + Σ c̃_k φ_k(s)` as the new poles (eigenvalues of `A − b c̃ᵀ`) and
//! reflects any unstable pole into the left half plane; after the iterations the residues
//! are solved for with the poles fixed. The data are `K` rebuilt from the sampled memory
//! function ([`crate::memory::MemoryFunctions::impedance`], full horizon) on a uniform grid
//! up to the frequency where B falls below 0.1 % of its peak (at least 4 ω_peak).
//!
//! The order is raised (2, 4, …, `max_order`) until the fit error
//! `max_ω |K_fit − K| / max_ω |K|` is below `tolerance`. Every pole has a negative real part
//! (stable by construction); the report also gives the largest `|p|` (which limits the RK4
//! step: `|p| dt < 2.78`) and the time-domain error of `g_fit(t) = Σ r_k e^{p_k t}`.
//!
//! # Realisation
//! A real pole `p` with residue `r`: `ζ' = p ζ + u`, output `r ζ`. A pair `α ± iβ` with
//! residue `c' + i c''`: `ζ₁' = α ζ₁ + β ζ₂ + 2u`, `ζ₂' = −β ζ₁ + α ζ₂`, output
//! `c' ζ₁ + c'' ζ₂`. The input `u` is the velocity of DOF `j`, the output adds to the memory
//! force on DOF `i` (and a second copy with `i ↔ j` for an off-diagonal pair).

use nalgebra::{DMatrix, DVector};
use num_complex::Complex64;

use crate::error::{TimeError, Warning, WarningKind};
use crate::memory::MemoryFunctions;

/// Settings of the state-space fit.
#[derive(Clone, Debug, PartialEq)]
pub struct FitOptions {
    /// Largest order tried (even, ≥ 2).
    pub max_order: usize,
    /// Target relative fit error `max |K_fit − K| / max |K|`.
    pub tolerance: f64,
    /// Upper frequency of the fit [rad/s]; `None`: automatic.
    pub omega_max: Option<f64>,
    /// Number of fit frequencies.
    pub points: usize,
    /// Pole-relocation iterations per order.
    pub iterations: usize,
}

impl Default for FitOptions {
    fn default() -> Self {
        FitOptions {
            max_order: 20,
            tolerance: 2e-3,
            omega_max: None,
            points: 300,
            iterations: 12,
        }
    }
}

/// One pole (real or complex pair) with its residue.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Pole {
    /// Real pole `p` [1/s] and residue `r`.
    Real {
        /// Pole.
        p: f64,
        /// Residue.
        r: f64,
    },
    /// Complex pair `α ± iβ` (β > 0) and residue `c' + i c''` of the pole `α + iβ`.
    Pair {
        /// Real part α [1/s] (< 0).
        alpha: f64,
        /// Imaginary part β [rad/s].
        beta: f64,
        /// Real part of the residue.
        cr: f64,
        /// Imaginary part of the residue.
        ci: f64,
    },
}

impl Pole {
    fn order(&self) -> usize {
        match self {
            Pole::Real { .. } => 1,
            Pole::Pair { .. } => 2,
        }
    }
    fn response(&self, s: Complex64) -> Complex64 {
        match *self {
            Pole::Real { p, r } => Complex64::new(r, 0.0) / (s - p),
            Pole::Pair {
                alpha,
                beta,
                cr,
                ci,
            } => {
                let p = Complex64::new(alpha, beta);
                let r = Complex64::new(cr, ci);
                r / (s - p) + r.conj() / (s - p.conj())
            }
        }
    }
    fn impulse(&self, t: f64) -> f64 {
        match *self {
            Pole::Real { p, r } => r * (p * t).exp(),
            Pole::Pair {
                alpha,
                beta,
                cr,
                ci,
            } => 2.0 * (alpha * t).exp() * (cr * (beta * t).cos() - ci * (beta * t).sin()),
        }
    }
    fn magnitude(&self) -> f64 {
        match *self {
            Pole::Real { p, .. } => p.abs(),
            Pole::Pair { alpha, beta, .. } => alpha.hypot(beta),
        }
    }
}

/// Fit of one DOF pair.
#[derive(Clone, Debug, PartialEq)]
pub struct PairFit {
    /// DOF indices `(i, j)`, `i ≤ j`.
    pub pair: (usize, usize),
    /// Poles and residues.
    pub modes: Vec<Pole>,
    /// Number of states (order).
    pub order: usize,
    /// Relative frequency-domain error `max |K_fit − K| / max |K|`.
    pub fit_error: f64,
    /// Relative time-domain error `max |g_fit − g| / max |g|` over the memory horizon.
    pub impulse_error: f64,
}

impl PairFit {
    /// Fitted impedance `K_fit(iω)`.
    pub fn impedance(&self, omega: f64) -> Complex64 {
        let s = Complex64::new(0.0, omega);
        self.modes.iter().map(|m| m.response(s)).sum()
    }
    /// Fitted memory function `g_fit(t)`.
    pub fn memory(&self, t: f64) -> f64 {
        self.modes.iter().map(|m| m.impulse(t)).sum()
    }
}

/// State-space model of the radiation memory force of all DOF pairs.
#[derive(Clone, Debug, PartialEq)]
pub struct StateSpaceRadiation {
    /// Number of DOFs.
    pub n: usize,
    /// Fits of the active pairs.
    pub fits: Vec<PairFit>,
    /// Total number of states (off-diagonal pairs count twice).
    pub order: usize,
    /// All poles in the open left half plane.
    pub stable: bool,
    /// Largest pole magnitude `|p|` [1/s].
    pub max_pole: f64,
    /// Largest relative fit error over the pairs.
    pub fit_error: f64,
    /// Warnings (fit not reaching the tolerance).
    pub warnings: Vec<Warning>,
}

#[derive(Clone, Copy, Debug)]
enum Basis {
    Real(f64),
    Pair(f64, f64),
}

fn basis_values(poles: &[Basis], s: Complex64, out: &mut Vec<Complex64>) {
    out.clear();
    for b in poles {
        match *b {
            Basis::Real(p) => out.push(Complex64::new(1.0, 0.0) / (s - p)),
            Basis::Pair(a, be) => {
                let p = Complex64::new(a, be);
                let x = Complex64::new(1.0, 0.0) / (s - p);
                let y = Complex64::new(1.0, 0.0) / (s - p.conj());
                out.push(x + y);
                out.push(Complex64::new(0.0, 1.0) * (x - y));
            }
        }
    }
}

/// Least squares with column scaling (SVD).
fn lstsq(a: DMatrix<f64>, b: DVector<f64>) -> Option<DVector<f64>> {
    let mut a = a;
    let nc = a.ncols();
    let mut scale = vec![1.0; nc];
    for (j, sc) in scale.iter_mut().enumerate() {
        let nrm = a.column(j).norm();
        if nrm > 0.0 {
            *sc = 1.0 / nrm;
            a.column_mut(j).scale_mut(*sc);
        }
    }
    let svd = a.svd(true, true);
    let x = svd.solve(&b, 1e-13).ok()?;
    Some(DVector::from_fn(nc, |j, _| x[j] * scale[j]))
}

fn fit_scalar(
    s: &[Complex64],
    f: &[Complex64],
    order: usize,
    w_lo: f64,
    w_hi: f64,
    iterations: usize,
) -> Option<(Vec<Pole>, f64)> {
    let npairs = order / 2;
    let mut poles: Vec<Basis> = (0..npairs)
        .map(|k| {
            let b = if npairs == 1 {
                0.5 * (w_lo + w_hi)
            } else {
                w_lo + (w_hi - w_lo) * k as f64 / (npairs - 1) as f64
            };
            Basis::Pair(-b / 100.0, b)
        })
        .collect();
    let ns = s.len();
    let mut phi = Vec::new();
    let fmax = f.iter().map(|x| x.norm()).fold(0.0, f64::max);
    let mut best: Option<(Vec<Pole>, f64)> = None;
    for it in 0..=iterations {
        // Residues with the current poles (to measure the error) …
        let nb: usize = poles
            .iter()
            .map(|b| match b {
                Basis::Real(_) => 1,
                Basis::Pair(..) => 2,
            })
            .sum();
        let mut a = DMatrix::zeros(2 * ns, nb);
        let mut rhs = DVector::zeros(2 * ns);
        for k in 0..ns {
            basis_values(&poles, s[k], &mut phi);
            for (j, v) in phi.iter().enumerate() {
                a[(k, j)] = v.re;
                a[(ns + k, j)] = v.im;
            }
            rhs[k] = f[k].re;
            rhs[ns + k] = f[k].im;
        }
        let c = lstsq(a, rhs)?;
        let mut modes = Vec::new();
        let mut j = 0;
        for b in &poles {
            match *b {
                Basis::Real(p) => {
                    modes.push(Pole::Real { p, r: c[j] });
                    j += 1;
                }
                Basis::Pair(al, be) => {
                    modes.push(Pole::Pair {
                        alpha: al,
                        beta: be,
                        cr: c[j],
                        ci: c[j + 1],
                    });
                    j += 2;
                }
            }
        }
        let err = s
            .iter()
            .zip(f)
            .map(|(&sk, &fk)| (modes.iter().map(|m| m.response(sk)).sum::<Complex64>() - fk).norm())
            .fold(0.0, f64::max)
            / fmax;
        if best.as_ref().is_none_or(|b| err < b.1) {
            best = Some((modes, err));
        }
        if it == iterations {
            break;
        }
        // … then relocate the poles: Σ c φ − f Σ c̃ φ ≈ f.
        let mut a = DMatrix::zeros(2 * ns, 2 * nb);
        let mut rhs = DVector::zeros(2 * ns);
        for k in 0..ns {
            basis_values(&poles, s[k], &mut phi);
            for (j, v) in phi.iter().enumerate() {
                a[(k, j)] = v.re;
                a[(ns + k, j)] = v.im;
                let fv = -f[k] * v;
                a[(k, nb + j)] = fv.re;
                a[(ns + k, nb + j)] = fv.im;
            }
            rhs[k] = f[k].re;
            rhs[ns + k] = f[k].im;
        }
        let x = lstsq(a, rhs)?;
        let ct = x.rows(nb, nb).into_owned();
        // H = A − b c̃ᵀ.
        let mut h = DMatrix::zeros(nb, nb);
        let mut bvec = DVector::zeros(nb);
        let mut j = 0;
        for b in &poles {
            match *b {
                Basis::Real(p) => {
                    h[(j, j)] = p;
                    bvec[j] = 1.0;
                    j += 1;
                }
                Basis::Pair(al, be) => {
                    h[(j, j)] = al;
                    h[(j, j + 1)] = be;
                    h[(j + 1, j)] = -be;
                    h[(j + 1, j + 1)] = al;
                    bvec[j] = 2.0;
                    j += 2;
                }
            }
        }
        h -= &bvec * ct.transpose();
        let ev = h.complex_eigenvalues();
        let mut new_poles = Vec::new();
        let mut reals = Vec::new();
        for z in ev.iter() {
            let re = if z.re > 0.0 { -z.re } else { z.re };
            let re = if re == 0.0 { -1e-6 * w_hi } else { re };
            if z.im.abs() <= 1e-9 * z.norm().max(1e-300) {
                reals.push(re);
            } else if z.im > 0.0 {
                new_poles.push(Basis::Pair(re, z.im));
            }
        }
        for r in reals {
            new_poles.push(Basis::Real(r));
        }
        let nb_new: usize = new_poles
            .iter()
            .map(|b| match b {
                Basis::Real(_) => 1,
                Basis::Pair(..) => 2,
            })
            .sum();
        if nb_new != nb
            || new_poles.iter().any(|b| match *b {
                Basis::Real(p) => !p.is_finite(),
                Basis::Pair(a, b) => !(a.is_finite() && b.is_finite()),
            })
        {
            break;
        }
        poles = new_poles;
    }
    best
}

impl StateSpaceRadiation {
    /// Fit every active pair of `memory` (see the module documentation).
    pub fn fit(memory: &MemoryFunctions, opts: &FitOptions) -> Result<Self, TimeError> {
        if opts.max_order < 2 || opts.max_order > 60 {
            return Err(TimeError::out_of_range(
                "state-space max_order",
                opts.max_order,
                "an integer in 2..=60",
            ));
        }
        if !(opts.tolerance.is_finite() && opts.tolerance > 0.0) {
            return Err(TimeError::out_of_range(
                "state-space tolerance",
                opts.tolerance,
                "a finite number > 0",
            ));
        }
        if opts.points < 20 {
            return Err(TimeError::out_of_range(
                "state-space points",
                opts.points,
                "an integer ≥ 20",
            ));
        }
        let d = memory.diagnostics();
        let w_hi = match opts.omega_max {
            Some(w) if w.is_finite() && w > 0.0 => w,
            Some(w) => {
                return Err(TimeError::out_of_range(
                    "state-space omega_max",
                    w,
                    "a finite number > 0 rad/s",
                ))
            }
            None => {
                // Where max |B| on the grid falls below 0.1 % of the peak beyond the peak.
                let ws: Vec<f64> = (1..=400).map(|k| d.omega_cut * k as f64 / 400.0).collect();
                let rec = memory.reconstruct(&ws, memory.horizon());
                let mut top = ws[ws.len() - 1];
                for (k, &w) in ws.iter().enumerate().rev() {
                    if w < d.omega_peak {
                        break;
                    }
                    let b = rec.damping[k].iter().fold(0.0f64, |a, x| a.max(x.abs()));
                    if b > 1e-3 * d.b_peak {
                        top = w;
                        break;
                    }
                }
                top.max(4.0 * d.omega_peak).min(d.omega_cut)
            }
        };
        let w_lo = w_hi / opts.points as f64;
        let ws: Vec<f64> = (0..opts.points)
            .map(|k| w_lo + (w_hi - w_lo) * k as f64 / (opts.points - 1) as f64)
            .collect();
        let k_all = memory.impedance(&ws, memory.horizon());
        let s: Vec<Complex64> = ws.iter().map(|&w| Complex64::new(0.0, w)).collect();
        let times = memory.times();
        let mut fits = Vec::new();
        let mut warnings = Vec::new();
        for &(i, j) in memory.active_pairs() {
            let f: Vec<Complex64> = k_all.iter().map(|m| m[(i, j)]).collect();
            let g = memory.samples(i, j);
            let gmax = g.iter().fold(0.0f64, |a, x| a.max(x.abs()));
            let mut chosen: Option<(Vec<Pole>, f64)> = None;
            let mut order = 2;
            while order <= opts.max_order {
                if let Some((modes, err)) =
                    fit_scalar(&s, &f, order, w_lo.max(0.05 * w_hi), w_hi, opts.iterations)
                {
                    let better = chosen.as_ref().is_none_or(|c| err < c.1);
                    if better {
                        chosen = Some((modes, err));
                    }
                    if err <= opts.tolerance {
                        break;
                    }
                }
                order += 2;
            }
            let (modes, err) = chosen.ok_or_else(|| {
                TimeError::Fit(format!("least squares failed for pair ({i}, {j})"))
            })?;
            let impulse_error = times
                .iter()
                .zip(&g)
                .map(|(&t, &gt)| (modes.iter().map(|m| m.impulse(t)).sum::<f64>() - gt).abs())
                .fold(0.0, f64::max)
                / gmax.max(f64::MIN_POSITIVE);
            let ord = modes.iter().map(|m| m.order()).sum();
            if err > opts.tolerance {
                let li = &memory.labels()[i];
                let lj = &memory.labels()[j];
                warnings.push(Warning::new(
                    WarningKind::FitInaccurate,
                    format!(
                        "state-space fit of K_{li},{lj} reaches a relative error of {:.3} % with \
                         order {ord} (target {:.3} %, max order {})",
                        100.0 * err,
                        100.0 * opts.tolerance,
                        opts.max_order
                    ),
                ));
            }
            fits.push(PairFit {
                pair: (i, j),
                modes,
                order: ord,
                fit_error: err,
                impulse_error,
            });
        }
        let order = fits
            .iter()
            .map(|f| {
                if f.pair.0 == f.pair.1 {
                    f.order
                } else {
                    2 * f.order
                }
            })
            .sum();
        let stable = fits.iter().all(|f| {
            f.modes.iter().all(|m| match *m {
                Pole::Real { p, .. } => p < 0.0,
                Pole::Pair { alpha, .. } => alpha < 0.0,
            })
        });
        let max_pole = fits
            .iter()
            .flat_map(|f| f.modes.iter().map(|m| m.magnitude()))
            .fold(0.0, f64::max);
        let fit_error = fits.iter().map(|f| f.fit_error).fold(0.0, f64::max);
        Ok(StateSpaceRadiation {
            n: memory.n(),
            fits,
            order,
            stable,
            max_pole,
            fit_error,
            warnings,
        })
    }

    /// Flattened blocks for the integrator: (input DOF, output DOF, mode).
    pub(crate) fn blocks(&self) -> Vec<(usize, usize, Pole)> {
        let mut out = Vec::new();
        for f in &self.fits {
            let (i, j) = f.pair;
            for m in &f.modes {
                out.push((j, i, *m));
                if i != j {
                    out.push((i, j, *m));
                }
            }
        }
        out
    }
}
