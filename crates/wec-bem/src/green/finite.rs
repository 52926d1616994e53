//! Finite-depth free-surface Green function (water depth `h`, sea bed `z = −h`),
//! `exp(+iωt)` convention.
//!
//! # Formulation
//! John's (1950) integral form, as in `tests/data/green_finite_depth.csv`, with `K = ω²/g`,
//! `k0` the real root of `k0 tanh(k0 h) = K`, `R` the horizontal distance (m):
//!
//! ```text
//!   G = 1/r + 1/r2 + PV ∫_0^∞ N(μ)/D(μ) dμ − iπ N(k0)/D'(k0)
//!   N = 2(μ + K) e^{−μh} cosh(μ(z+h)) cosh(μ(ζ+h)) J0(μR),  D = μ sinh μh − K cosh μh
//!   r = |x − ξ|,  r2 = √(R² + (z + ζ + 2h)²)   (image about the sea bed)
//! ```
//! The sign of the imaginary part is fixed by `exp(+iωt)` exactly as in deep water
//! ([`super::deep`]): far away `G ≈ −π N(k0)/D'(k0)·[Y0(k0R) + iJ0(k0R)]/J0(k0R)`, an
//! outgoing `H0^(2)(k0R)` wave. It tends to the deep-water function as `h → ∞`.
//!
//! **What [`FiniteDepthGreen::eval`] returns**: `G − 1/r − 1/r1 − 1/r2`, i.e. the fixture's
//! `G` with the free-surface image `r1 = |x − ξ'| = √(R² + (z+ζ)²)` removed as well, so
//! that the solver adds the *same three Rankine terms* it integrates exactly over panels:
//! `1/r` (source), `1/r1` (free-surface image, as in deep water) and `1/r2` (sea-bed image).
//! What remains has only the logarithmic singularity of the deep-water `2K F` at
//! `R = z + ζ = 0`.
//!
//! # Method
//! Expanding the cosh products, `N/D = J0(μR) q(μ) Σ_{j=1}^{4} e^{μ v_j}` with
//! `q = (μ + K)/((μ − K) − (μ + K) e^{−2μh})` and
//! `v_1 = z+ζ, v_2 = z−ζ−2h, v_3 = ζ−z−2h, v_4 = −z−ζ−4h` (all in `[−4h, 0]`). Splitting
//! `q = 1 + 2K/(μ − K) + E(μ)`, `E = (μ+K)² e^{−2μh} / ((μ−K)[(μ−K) − (μ+K)e^{−2μh}])`,
//! gives, with the deep-water wave integral `F` of [`super::deep`],
//!
//! ```text
//!   PV ∫ N/D dμ = Σ_j [ 1/√(R² + v_j²) + 2K F(KR, K v_j) + Ψ(R, v_j) ],
//!   Ψ(R, v) = PV ∫_0^∞ e^{μv} J0(μR) E(μ) dμ ,
//!   π N(k0)/D'(k0) = π c0 J0(k0 R) Σ_j e^{k0 v_j},   c0 = (k0 + K)² / (2K + 2h(k0² − K²)).
//! ```
//! `E` decays like `e^{−2μh}` and has simple poles at `K` (residue `−2K`) and `k0`
//! (residue `c0`), so `Ψ` is smooth (analytic) for `v ∈ [−4h, 0]`: no singularity is left.
//! * `R < 2h`: `Ψ`, `∂Ψ/∂R`, `∂Ψ/∂v` are tabulated per `(K, h)` in `new` on a uniform grid
//!   (`Δ = h/10`, refined to `0.1/k0` when `k0 h < 8`) and interpolated with 6 × 6-point
//!   Lagrange polynomials. Node values: composite 16-point Gauss–Legendre quadrature on
//!   `[0, μ_max]` with breakpoints at both poles; the principal values are taken by
//!   subtracting `ρ_p g(p)/(μ − p)` and adding back `ρ_p g(p) ln((μ_max − p)/p)`.
//! * `R ≥ 2h`: John's eigenfunction series
//!   `G = −π c0 Σ_j e^{k0 v_j} [Y0(k0R) + iJ0(k0R)]
//!        + 4 Σ_{n≥1} (k_n² + K²)/(h(k_n² + K²) − K) cos(k_n(z+h)) cos(k_n(ζ+h)) K0(k_n R)`,
//!   `K = −k_n tan(k_n h)`, `k_n h ∈ ((n−½)π, nπ)` (bracketed, safeguarded Newton), truncated
//!   when `k_n R > 40`, minus the three Rankine terms.
//!
//! Accuracy (tests `green_finite`): against the 100 mpmath values of
//! `tests/data/green_finite_depth.csv` (h = 1, K h = 0.2 … 5) the worst relative error of
//! `G_real` is 5e-9, of the principal-value integral 1.5e-8 (relative to max(|PV|, 1)), of
//! the residue 2e-14; against direct numerical integration of John's integral from `N` and
//! `D` at 336 further points (K h = 0.005 … 40, R/h = 0.01 … 6, points near the surface and
//! the bed) the worst error is 1.4e-8 (relative to max(|PV|, 1/h, π N(k0)/D'(k0))); the two
//! representations agree across `R = 2h` to ≤ 4e-9. `G_h → G_∞` as `h` grows (relative
//! difference 6e-6 at K h = 32).
//!
//! Reciprocity `G(x, ξ) = G(ξ, x)`: the derivative with respect to the source depth `ζ` is
//! `eval(r, ζ, z).d_dz`.

use num_complex::Complex64;
use std::f64::consts::PI;
use std::sync::Arc;

use super::deep::{bessel_j0, bessel_j1, bessel_y0, bessel_y1, eval_core_with, init_tables};
use super::quad::gauss_legendre;
use super::{GreenError, GreenTerm};

/// Finite-depth Green function for `K = ω²/g` and depth `h`; tables built once in
/// [`FiniteDepthGreen::new`] and shared (`Arc`) by clones. `Send + Sync`.
#[derive(Clone, Debug)]
pub struct FiniteDepthGreen {
    k: f64,
    h: f64,
    k0: f64,
    c0: f64,
    /// Evanescent wavenumbers `k_n` and coefficients `4(k_n² + K²)/(h(k_n² + K²) − K)`.
    evanescent: Arc<Vec<(f64, f64)>>,
    table: Arc<PsiTable>,
}

#[derive(Debug)]
struct PsiTable {
    /// grid step in R and v (m)
    step: f64,
    n_r: usize,
    n_v: usize,
    /// `[Ψ, Ψ_R, Ψ_v]` at `(i_R, j_v)`, `v = −j·step`, row-major in `i_R`.
    data: Vec<[f64; 3]>,
}

/// Where the eigenfunction series takes over, in units of `h`.
const R_FAR_OVER_H: f64 = 2.0;
/// Largest `K h` accepted (beyond, the finite-depth function equals the deep-water one
/// to far below double precision in its wave part, and the tables would grow needlessly).
const KH_MAX: f64 = 700.0;

/// Real root `x` of `x tanh x = kh`.
fn propagating_root(kh: f64) -> f64 {
    let f = |x: f64| x * x.tanh() - kh;
    let (mut lo, mut hi) = (kh.min(kh.sqrt()), kh + 1.0);
    let mut x = if kh < 1.0 { kh.sqrt() } else { kh };
    for _ in 0..200 {
        let fx = f(x);
        if fx > 0.0 {
            hi = x;
        } else {
            lo = x;
        }
        let c = 1.0 / x.cosh();
        let dfx = x.tanh() + x * c * c;
        let mut xn = x - fx / dfx;
        if !(xn > lo && xn < hi) {
            xn = 0.5 * (lo + hi);
        }
        if (xn - x).abs() <= 1e-16 * x {
            x = xn;
            break;
        }
        x = xn;
    }
    x
}

/// Root `x ∈ ((n−½)π, nπ)` of `x sin x + kh cos x = 0` (i.e. `kh = −x tan x`).
fn evanescent_root(n: usize, kh: f64) -> f64 {
    let g = |x: f64| x * x.sin() + kh * x.cos();
    let (mut lo, mut hi) = ((n as f64 - 0.5) * PI, n as f64 * PI);
    let glo = g(lo);
    let mut x = 0.5 * (lo + hi);
    for _ in 0..200 {
        let gx = g(x);
        if (gx > 0.0) == (glo > 0.0) {
            lo = x;
        } else {
            hi = x;
        }
        let dg = x.sin() + x * x.cos() - kh * x.sin();
        let mut xn = x - gx / dg;
        if !(xn > lo && xn < hi) {
            xn = 0.5 * (lo + hi);
        }
        if (xn - x).abs() <= 4e-16 * x {
            x = xn;
            break;
        }
        x = xn;
    }
    x
}

/// `E(μ)` of the module documentation.
#[inline]
fn e_fun(mu: f64, k: f64, h: f64) -> f64 {
    let e2 = (-2.0 * mu * h).exp();
    let p = mu + k;
    p * p * e2 / ((mu - k) * ((mu - k) - p * e2))
}

impl PsiTable {
    fn build(k: f64, h: f64, k0: f64, c0: f64) -> Self {
        use rayon::prelude::*;
        let kh_eff = k0 * h;
        // The pole terms of Ψ (scale 1/k0) have amplitude ~ K e^{−2Kh}: negligible on the
        // h/10 grid once k0 h ≥ 8; below, the grid resolves them.
        let step = if kh_eff < 8.0 {
            (h / 10.0).min(0.1 / k0)
        } else {
            h / 10.0
        };
        let r_max = R_FAR_OVER_H * h;
        let n_r = ((r_max / step).ceil() as usize + 1).max(6);
        let n_v = ((4.0 * h / step).ceil() as usize + 1).max(6);
        // μ quadrature: breakpoints at 0, the poles, μ_max (E ~ e^{−2μh} < e^{−40} beyond
        // 20/h); panels ≤ π/R_max wide (a quarter period of J0(μR) per node pair; the
        // nearest complex singularities of E, ±i k_1, are ≥ π/(2h) off the axis).
        let (p1, p2) = (k.min(k0), k.max(k0));
        let mu_max = (20.0 / h).max(1.2 * p2 + 2.0 / h);
        let width = PI / r_max;
        let (gx, gw) = gauss_legendre(16);
        let mut mus = Vec::new();
        let mut ws = Vec::new();
        // Breakpoints at the poles keep the nodes away from them; two poles closer than
        // 1e-3 panel widths (deep water: k0 − K ≈ 2K e^{−2Kh}) share one breakpoint, so that
        // no node comes closer than ~0.005 panel widths to either.
        let mut breaks = vec![0.0, p1];
        if p2 - p1 > 1e-3 * width {
            breaks.push(p2);
        }
        breaks.push(mu_max);
        for seg in breaks.windows(2) {
            let (a, b) = (seg[0], seg[1]);
            let n = ((b - a) / width).ceil().max(1.0) as usize;
            let hh = (b - a) / n as f64;
            for i in 0..n {
                let m = a + (i as f64 + 0.5) * hh;
                for (x, w) in gx.iter().zip(&gw) {
                    mus.push(m + 0.5 * hh * x);
                    ws.push(0.5 * hh * w);
                }
            }
        }
        let es: Vec<f64> = mus.iter().map(|&m| e_fun(m, k, h)).collect();
        let decay: Vec<f64> = mus.iter().map(|&m| (-m * step).exp()).collect();
        // Poles p with residues ρ_p; correction factor ln((μ_max − p)/p) − Σ w/(μ − p).
        let mut poles = vec![(k, -2.0 * k)];
        if k0 != k {
            poles.push((k0, c0));
        } else {
            poles[0].1 += c0;
        }
        let poles: Vec<(f64, f64, f64)> = poles
            .into_iter()
            .map(|(p, rho)| {
                let q: f64 = mus.iter().zip(&ws).map(|(m, w)| w / (m - p)).sum();
                (p, rho, ((mu_max - p) / p).ln() - q)
            })
            .collect();
        let data: Vec<Vec<[f64; 3]>> = (0..n_r)
            .into_par_iter()
            .map(|i| {
                let r = i as f64 * step;
                let j0: Vec<f64> = mus.iter().map(|&m| bessel_j0(m * r)).collect();
                let j1: Vec<f64> = mus.iter().map(|&m| bessel_j1(m * r)).collect();
                let mut col = Vec::with_capacity(n_v);
                // w E(μ) e^{μv}, stepped down in v by the factor e^{−μ Δ}
                let mut wee: Vec<f64> = ws.iter().zip(&es).map(|(w, e)| w * e).collect();
                for j in 0..n_v {
                    let v = -(j as f64) * step;
                    if j > 0 {
                        for (x, d) in wee.iter_mut().zip(&decay) {
                            *x *= d;
                        }
                    }
                    let (mut s0, mut sr, mut sv) = (0.0, 0.0, 0.0);
                    for idx in 0..mus.len() {
                        let (m, a) = (mus[idx], wee[idx]);
                        s0 += a * j0[idx];
                        sr -= a * m * j1[idx];
                        sv += a * m * j0[idx];
                    }
                    for &(p, rho, corr) in &poles {
                        let ev = (p * v).exp();
                        let (pj0, pj1) = (bessel_j0(p * r), bessel_j1(p * r));
                        s0 += rho * corr * ev * pj0;
                        sr -= rho * corr * p * ev * pj1;
                        sv += rho * corr * p * ev * pj0;
                    }
                    col.push([s0, sr, sv]);
                }
                col
            })
            .collect();
        PsiTable {
            step,
            n_r,
            n_v,
            data: data.into_iter().flatten().collect(),
        }
    }

    /// `[Ψ, Ψ_R, Ψ_v]` at `(R, v)`, `0 ≤ R ≤ 2h`, `−4h ≤ v ≤ 0`.
    #[inline]
    fn eval(&self, r: f64, v: f64) -> [f64; 3] {
        let (i0, wr) = stencil(r / self.step, self.n_r);
        let (j0, wv) = stencil((-v / self.step).max(0.0), self.n_v);
        let mut out = [0.0; 3];
        for (a, wa) in wr.iter().enumerate() {
            let base = (i0 + a) * self.n_v + j0;
            let row = &self.data[base..base + 6];
            let mut acc = [0.0; 3];
            for (b, wb) in wv.iter().enumerate() {
                for c in 0..3 {
                    acc[c] += wb * row[b][c];
                }
            }
            for c in 0..3 {
                out[c] += wa * acc[c];
            }
        }
        out
    }
}

/// 6-point Lagrange stencil at grid coordinate `u` (node spacing 1) on `n ≥ 6` nodes.
#[inline(always)]
fn stencil(u: f64, n: usize) -> (usize, [f64; 6]) {
    let i = (u as usize).saturating_sub(2).min(n - 6);
    let s = u - i as f64;
    let d = [s, s - 1.0, s - 2.0, s - 3.0, s - 4.0, s - 5.0];
    let p01 = d[0] * d[1];
    let p012 = p01 * d[2];
    let p0123 = p012 * d[3];
    let p45 = d[4] * d[5];
    let p345 = d[3] * p45;
    let p2345 = d[2] * p345;
    (
        i,
        [
            d[1] * p2345 * (-1.0 / 120.0),
            d[0] * p2345 * (1.0 / 24.0),
            p01 * p345 * (-1.0 / 12.0),
            p012 * p45 * (1.0 / 12.0),
            p0123 * d[5] * (-1.0 / 24.0),
            p0123 * d[4] * (1.0 / 120.0),
        ],
    )
}

/// `1/ρ` with `ρ = √(R² + w²)`, and its derivatives in `R` and `w`.
#[inline]
fn inv_dist(r: f64, w: f64) -> (f64, f64, f64) {
    let q = 1.0 / (r * r + w * w).sqrt();
    let q3 = q * q * q;
    (q, -r * q3, -w * q3)
}

impl FiniteDepthGreen {
    /// Green function for `k = ω²/g` (rad/m, the *deep-water* wavenumber) and water depth
    /// `h` (m). Solves the dispersion relation and builds the tables (a few ms to ~0.1 s).
    ///
    /// Errors: `k` or `h` not finite and positive, or `k h > 700`.
    pub fn new(k: f64, h: f64) -> Result<Self, GreenError> {
        if !(k.is_finite() && k > 0.0) {
            return Err(GreenError::InvalidParameter {
                name: "k (ω²/g)",
                value: k,
                allowed: "finite and > 0 rad/m",
            });
        }
        if !(h.is_finite() && h > 0.0) {
            return Err(GreenError::InvalidParameter {
                name: "h (water depth)",
                value: h,
                allowed: "finite and > 0 m",
            });
        }
        if k * h > KH_MAX {
            return Err(GreenError::InvalidParameter {
                name: "k·h (ω²h/g)",
                value: k * h,
                allowed: "≤ 700 (use DeepWaterGreen: the depth no longer matters)",
            });
        }
        init_tables();
        let kh = k * h;
        let k0 = propagating_root(kh) / h;
        let c0 = (k0 + k).powi(2) / (2.0 * k + 2.0 * h * (k0 * k0 - k * k));
        // Enough evanescent modes for k_n R > 40 at R = 2h.
        let n_modes = (40.0 / (PI * R_FAR_OVER_H) + 2.0).ceil() as usize;
        let evanescent = (1..=n_modes)
            .map(|n| {
                let kn = evanescent_root(n, kh) / h;
                let s = kn * kn + k * k;
                (kn, 4.0 * s / (h * s - k))
            })
            .collect();
        let table = PsiTable::build(k, h, k0, c0);
        Ok(Self {
            k,
            h,
            k0,
            c0,
            evanescent: Arc::new(evanescent),
            table: Arc::new(table),
        })
    }

    /// `K = ω²/g` (rad/m).
    pub fn k(&self) -> f64 {
        self.k
    }

    /// Water depth `h` (m).
    pub fn depth(&self) -> f64 {
        self.h
    }

    /// The finite-depth wavenumber `k0`, root of `k0 tanh(k0 h) = ω²/g` (rad/m).
    pub fn wavenumber(&self) -> f64 {
        self.k0
    }

    /// The first `n` evanescent wavenumbers `k_n`, roots of `ω²/g = −k_n tan(k_n h)` (rad/m).
    pub fn evanescent_wavenumbers(&self) -> Vec<f64> {
        self.evanescent.iter().map(|e| e.0).collect()
    }

    /// `G − 1/r − 1/r1 − 1/r2` (1/m) and its derivatives with respect to the field point's
    /// `r` and `z` (1/m²); `r ≥ 0` horizontal distance, `−h ≤ z, ζ ≤ 0` (values outside are
    /// clamped to the fluid). See the module documentation for the exact formulation.
    pub fn eval(&self, r: f64, z: f64, zeta: f64) -> GreenTerm {
        let h = self.h;
        let r = r.abs();
        let z = z.clamp(-h, 0.0);
        let zeta = zeta.clamp(-h, 0.0);
        if r >= R_FAR_OVER_H * h {
            return self.eval_series(r, z, zeta);
        }
        let k = self.k;
        let k2 = 2.0 * k;
        let kk2 = k2 * k;
        let vs = [
            z + zeta,
            z - zeta - 2.0 * h,
            zeta - z - 2.0 * h,
            -z - zeta - 4.0 * h,
        ];
        let sg = [1.0, 1.0, -1.0, -1.0];
        let (mut val, mut dr, mut dz) = (0.0, 0.0, 0.0);
        let (mut esum, mut edz) = (0.0, 0.0);
        let kr = k * r;
        let (kj0, kj1) = (bessel_j0(kr), bessel_j1(kr));
        for j in 0..4 {
            let v = vs[j];
            let d = eval_core_with(kr, k * v, kj0, kj1);
            let [p, p_r, p_v] = self.table.eval(r, v);
            val += k2 * d.f + p;
            dr += kk2 * d.f_r + p_r;
            dz += sg[j] * (kk2 * d.f_v + p_v);
            if j > 0 {
                let (q, q_r, q_w) = inv_dist(r, v);
                val += q;
                dr += q_r;
                dz += sg[j] * q_w;
            }
            let e = (self.k0 * v).exp();
            esum += e;
            edz += sg[j] * self.k0 * e;
        }
        let k0r = self.k0 * r;
        let (j0, j1) = (bessel_j0(k0r), bessel_j1(k0r));
        let pc = PI * self.c0;
        GreenTerm {
            value: Complex64::new(val, -pc * j0 * esum),
            d_dr: Complex64::new(dr, pc * self.k0 * j1 * esum),
            d_dz: Complex64::new(dz, -pc * j0 * edz),
        }
    }

    /// The full Green function `G` (1/m) with its `r`, `z` derivatives (1/m²).
    pub fn total(&self, r: f64, z: f64, zeta: f64) -> GreenTerm {
        let mut g = self.eval(r, z, zeta);
        let (v, dr, dz) = self.rankine(r, z, zeta);
        g.value += v;
        g.d_dr += dr;
        g.d_dz += dz;
        g
    }

    /// `1/r + 1/r1 + 1/r2` and derivatives (the terms excluded from [`Self::eval`]).
    fn rankine(&self, r: f64, z: f64, zeta: f64) -> (f64, f64, f64) {
        let (a, ar, az) = inv_dist(r, z - zeta);
        let (b, br, bz) = inv_dist(r, z + zeta);
        let (c, cr, cz) = inv_dist(r, z + zeta + 2.0 * self.h);
        (a + b + c, ar + br + cr, az + bz + cz)
    }

    /// John's eigenfunction series minus the three Rankine terms (`R ≥ 2h`).
    fn eval_series(&self, r: f64, z: f64, zeta: f64) -> GreenTerm {
        let h = self.h;
        let k0 = self.k0;
        let vs = [
            z + zeta,
            z - zeta - 2.0 * h,
            zeta - z - 2.0 * h,
            -z - zeta - 4.0 * h,
        ];
        let sg = [1.0, 1.0, -1.0, -1.0];
        let (mut esum, mut edz) = (0.0, 0.0);
        for j in 0..4 {
            let e = (k0 * vs[j]).exp();
            esum += e;
            edz += sg[j] * k0 * e;
        }
        let x = k0 * r;
        let (j0, j1, y0, y1) = (bessel_j0(x), bessel_j1(x), bessel_y0(x), bessel_y1(x));
        let pc = PI * self.c0;
        let mut val = Complex64::new(-pc * esum * y0, -pc * esum * j0);
        let mut dr = Complex64::new(pc * esum * k0 * y1, pc * esum * k0 * j1);
        let mut dz = Complex64::new(-pc * edz * y0, -pc * edz * j0);
        let (mut sv, mut sr, mut sz) = (0.0, 0.0, 0.0);
        for &(kn, cn) in self.evanescent.iter() {
            let xn = kn * r;
            if xn > 45.0 {
                break;
            }
            let (k0n, k1n) = (puruspe::Kn(0, xn), puruspe::Kn(1, xn));
            let (cz, cs) = ((kn * (z + h)).cos(), (kn * (zeta + h)).cos());
            sv += cn * cz * cs * k0n;
            sr -= cn * cz * cs * kn * k1n;
            sz -= cn * kn * (kn * (z + h)).sin() * cs * k0n;
        }
        let (q, q_r, q_z) = self.rankine(r, z, zeta);
        val += sv - q;
        dr += sr - q_r;
        dz += sz - q_z;
        GreenTerm {
            value: val,
            d_dr: dr,
            d_dz: dz,
        }
    }
}
