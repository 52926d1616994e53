//! Deep-water free-surface Green function (exp(+iωt) convention).
//!
//! # Formulation
//! For a unit source at `ξ = (ξ, η, ζ)` and a field point `x = (x, y, z)`, both in the fluid
//! (`z, ζ ≤ 0`, `z` up, free surface `z = 0`), horizontal distance `r`, wavenumber
//! `K = ω²/g` (rad/m), the potential of a pulsating source in deep water is
//!
//! ```text
//!   G(x, ξ) = 1/|x − ξ| + 1/|x − ξ'| + G_w(r, z + ζ),       ξ' = (ξ, η, −ζ)
//!   G_w     = 2K [ F(R, V) − iπ e^{V} J0(R) ],                R = K r,  V = K (z + ζ)
//!   F(R, V) = PV ∫_0^∞ e^{kV} J0(kR) / (k − 1) dk           (dimensionless)
//! ```
//!
//! Derivation: the Rankine pair plus `2K PV∫ e^{k(z+ζ)} J0(kr)/(k − K) dk` satisfies Laplace's
//! equation, the linearised free-surface condition `∂G/∂z − K G = 0` on `z = 0` and decays
//! with depth (Wehausen & Laitone 1960, eq. 13.17; the substitution `k → Kk` gives the
//! dimensionless `F`). The principal value leaves the radiation condition open; it is fixed
//! by the time factor: with `exp(+iωt)` (spec/MODEL.md §0, chapter §3.2) an outgoing wave is
//! `exp(i(ωt − Kr))`, i.e. `H0^(2)(Kr) = J0 − iY0`. Far away `F ≈ −π e^{V} Y0(R)`, so
//! `G_w ≈ −2πK e^{V} (Y0 + iJ0) = −2πiK e^{V} H0^(2)(R)`: the imaginary part must be
//! `−2πK e^{V} J0(R)`. (With `exp(−iωt)` it would be `+`.) Both properties are checked in
//! `tests/green_deep.rs` (finite-difference free-surface condition; far field against
//! `H0^(2)`).
//!
//! Derivatives (field point; the source derivatives follow from symmetry, `∂/∂ζ = ∂/∂z`):
//!
//! ```text
//!   ∂G_w/∂r = 2K² [ F_R + iπ e^{V} J1(R) ]
//!   ∂G_w/∂z = 2K² [ F_V − iπ e^{V} J0(R) ],   F_V = F + 1/√(R² + V²)
//! ```
//! The identity for `F_V` follows from `∫_0^∞ e^{kV} J0(kR) dk = 1/√(R² + V²)`.
//!
//! # Method for `F` and `F_R` (fast path, [`wave_integral`])
//! The only singularity of `F` is the logarithm at the origin, whose coefficient is exactly
//! `−e^{V} J0(R)` (from the series of `Y0` and of `∫ e^s/√(R²+s²)ds`); so
//! `G_s = F + e^{V} J0(R) ln(D − V)` (`D = √(R² + V²)`) is an analytic function of `R`, `V`
//! and `D`, and so is `H_s = ∂G_s/∂R`. These two are tabulated once per process (`OnceLock`,
//! ≈ 0.1 s on two cores) and interpolated with 6 × 6-point Lagrange polynomials:
//! * `D < 3`: polar table in `D` (step 0.05) and `t = tan(θ/2) = R/(D − V)` (step 1/64),
//!   θ the angle from the downward vertical — `D` is a coordinate there, so the `D`-terms
//!   of `G_s` are smooth;
//! * `3 ≤ D ≤ 30`: Cartesian table in `R` and `−V` (step 0.1, 301 × 301 nodes), where `F`
//!   and `F_R` are smooth themselves and are tabulated directly;
//! * `D > 30`: the far-field expansion
//!   `F = −π e^{V} Y0(R) − Σ_{n≥0} n! P_n(−V/D)/D^{n+1}`, optimally truncated (error
//!   ~ e^{−D}); the oscillatory term is dropped for `R < 2`, where it is below 1e-13 and
//!   its logarithm at R = 0 is spurious.
//!
//! Then `F = G_s − e^{V} J0 ln(D − V)`, `F_R = H_s + e^{V} J1 ln(D − V) − e^{V} J0 R/(D(D − V))`
//! (polar region), `F_V = F + 1/D`. Both tables also hold the smooth factors `e^{V} J0(R)`
//! and `e^{V} J1(R)` of the logarithm and of the residue term, interpolated with the same
//! stencil weights as `G_s` (one stencil for four values instead of two Bessel functions
//! and an exponential per point; their interpolation error, ≲ 1e-8 absolute, is of the size
//! of the table's own).
//! Node values come from the one-dimensional integral representation
//! `F = −π e^{V} Y0(R) − e^{V} ∫_0^∞ e^{−u}/√(R²+u²) du − ∫_0^{−V} e^{s+V}/√(R²+s²) ds`
//! (obtained by integrating `∂_V(e^{−V}F) = e^{−V}/D` down from the free surface, with
//! `F(R, 0) = −(π/2)[H0(R) + Y0(R)]` and `(π/2)(H0 − Y0)(R) = ∫_0^∞ e^{−u}/√(R²+u²) du`),
//! by composite Gauss–Legendre quadrature ([`wave_integral_quadrature`], ~1e-13), and on the
//! axis `F(0, V) = −e^{V} Ei(−V)`.
//!
//! Accuracy (tests `green_deep`), errors relative to the local size of the function
//! (`max(|F|, 1/D + π e^V √(2/(πR)))`, and `1/D²` instead of `1/D` for `F_R`):
//! against the mpmath values of `tests/data/green_wave_deep.csv`, worst 1.5e-8 (F, F_V) and
//! 1.6e-8 (F_R); against direct numerical integration of the `k`-integrals at 108 further
//! points (R up to 400, V from −0.002 to −40), worst 1.2e-8 / 1.7e-8. Two fixture rows
//! (R = 0.01, V = −4 and −8) are off by 7e-5 and 1.3e-8; direct integration confirms this
//! module there (test `fixture_rows_near_axis_checked_by_direct_integration`).

use num_complex::Complex64;
use std::f64::consts::PI;
use std::sync::OnceLock;

use super::e1::{e1, EULER_GAMMA};
use super::quad::Gl;
use super::{GreenError, GreenTerm};

/// Dimensionless wave integral `F(R, V)` and its first derivatives.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WaveIntegral {
    /// `F(R, V) = PV ∫_0^∞ e^{kV} J0(kR)/(k − 1) dk`.
    pub f: f64,
    /// `∂F/∂R = −PV ∫_0^∞ k e^{kV} J1(kR)/(k − 1) dk`.
    pub f_r: f64,
    /// `∂F/∂V = F + 1/√(R² + V²)`.
    pub f_v: f64,
    /// The residue term `π e^{V} J0(R)` (its sign in `G` is set by the time convention:
    /// `G_w = 2K [F − iπ e^V J0]` for `exp(+iωt)`).
    pub residue: f64,
    /// `∂/∂R [π e^{V} J0(R)] = −π e^{V} J1(R)`.
    pub residue_r: f64,
    /// `∂/∂V [π e^{V} J0(R)] = π e^{V} J0(R)`.
    pub residue_v: f64,
}

/// Everything the fast evaluator computes at one point (shared with the finite-depth code).
#[derive(Clone, Copy, Debug)]
pub(crate) struct DeepEval {
    pub f: f64,
    pub f_r: f64,
    pub f_v: f64,
    /// `e^{V} J0(R)`.
    pub ej0: f64,
    /// `e^{V} J1(R)`.
    pub ej1: f64,
}

/// Outer radius `D` of the tables; beyond it the far-field series is used.
const D_FAR: f64 = 30.0;

/// Polar table (near the origin): `D ∈ [0, 3.2]`, `t ∈ [0, 1]`.
const D_POLAR: f64 = 3.0;
const NP_D: usize = 65;
const NP_T: usize = 65;
const HP_D: f64 = 0.05;
const HP_T: f64 = 1.0 / (NP_T - 1) as f64;

/// Cartesian table: `R ∈ [0, 30]`, `a = −V ∈ [0, 30]`.
const NC: usize = 301;
const HC: f64 = D_FAR / (NC - 1) as f64;

struct DeepTable {
    /// `[G_s, H_s, e^V J0(R), e^V J1(R)]` at polar node `(i_D, j_t)`, row-major in `i_D`.
    polar: Vec<[f64; 4]>,
    /// `[F, F_R, e^V J0(R), e^V J1(R)]` at Cartesian node `(i_R, j_a)`, row-major in `i_R`
    /// (`F` itself is smooth where this table is used, `D ≥ 3`; the nodes within
    /// 3·HC of the origin, never in a stencil of that region, hold `G_s`, `H_s`).
    cart: Vec<[f64; 4]>,
}

static TABLE: OnceLock<DeepTable> = OnceLock::new();

fn table() -> &'static DeepTable {
    TABLE.get_or_init(build_table)
}

/// Forces the construction of the global tables (≈ 0.1 s, once per process). Called by
/// [`DeepWaterGreen::new`]; exposed so that a solver can pay the cost up front.
pub fn init_tables() {
    let _ = table();
}

/// `[G_s, H_s]` from `(F, F_R)` at `(R, a)`.
fn smooth_parts(r: f64, a: f64, f: f64, f_r: f64) -> [f64; 4] {
    let d = (r * r + a * a).sqrt();
    let ea = (-a).exp();
    let lg = (d + a).ln();
    let j0 = bessel_j0(r);
    let j1 = bessel_j1(r);
    let t_over_d = if r == 0.0 { 0.0 } else { r / (d * (d + a)) };
    [
        f + ea * j0 * lg,
        f_r - ea * j1 * lg + ea * j0 * t_over_d,
        ea * j0,
        ea * j1,
    ]
}

/// A Cartesian node: `[F, F_R, e^V J0, e^V J1]` (or the smooth parts next to the origin).
fn cart_node(r: f64, a: f64, f: f64, f_r: f64) -> [f64; 4] {
    if r * r + a * a <= (3.0 * HC) * (3.0 * HC) {
        return smooth_parts(r, a, f, f_r);
    }
    let ea = (-a).exp();
    [f, f_r, ea * bessel_j0(r), ea * bessel_j1(r)]
}

fn polar_node(i: usize, j: usize, gl: &Gl) -> [f64; 4] {
    let d = i as f64 * HP_D;
    let t = j as f64 * HP_T;
    let sin_t = 2.0 * t / (1.0 + t * t);
    if i == 0 {
        // Limits at the origin: G_s → ln 2 − γ, H_s → −sin θ, e^V J0 → 1, e^V J1 → 0.
        return [std::f64::consts::LN_2 - EULER_GAMMA, -sin_t, 1.0, 0.0];
    }
    let cos_t = (1.0 - t * t) / (1.0 + t * t);
    let r = d * sin_t;
    let a = d * cos_t;
    let (f, f_r) = if j == 0 {
        (f_on_axis(a), 0.0)
    } else {
        quadrature_f(r, a, gl)
    };
    smooth_parts(r, a, f, f_r)
}

/// One column `R = i·h` of the Cartesian table, by cumulative quadrature in `a` of
/// `∂_V(e^{−V}F) = e^{−V}/D` (and of its `R`-derivative).
fn cart_column(i: usize, gl: &Gl) -> Vec<[f64; 4]> {
    let r = i as f64 * HC;
    let mut col = Vec::with_capacity(NC);
    if i == 0 {
        col.push([0.0; 4]); // the origin: never used by a stencil
        for j in 1..NC {
            let a = j as f64 * HC;
            col.push(cart_node(0.0, a, f_on_axis(a), 0.0));
        }
        return col;
    }
    // F(R, 0) and F_R(R, 0)
    let y0 = bessel_y0(r);
    let y1 = bessel_y1(r);
    let f0 = -PI * y0 - int_upper(r, 0, gl);
    let fr0 = PI * y1 + int_upper(r, 1, gl) / r;
    // c0(a) = ∫_0^a e^{s}/√(R²+s²) ds, c1(a) = ∫_0^a s e^{s}/√(R²+s²) ds, accumulated.
    let (mut c0, mut c1) = (0.0, 0.0);
    let mut a_prev = 0.0;
    for j in 0..NC {
        let a = j as f64 * HC;
        if a > 0.0 {
            if a <= 1.0 {
                // near s = 0 use s = R sinh w (removes the logarithmic near-singularity)
                let (w0, w1) = ((a_prev / r).asinh(), (a / r).asinh());
                c0 += gl.composite(w0, w1, 0.5, |w| (r * w.sinh()).exp());
                c1 += gl.composite(w0, w1, 0.5, |w| {
                    let s = r * w.sinh();
                    s.exp() * s
                });
            } else {
                c0 += gl.integrate(a_prev, a, |s| s.exp() / (r * r + s * s).sqrt());
                c1 += gl.integrate(a_prev, a, |s| s.exp() * s / (r * r + s * s).sqrt());
            }
        }
        let ea = (-a).exp();
        let d = (r * r + a * a).sqrt();
        let f = ea * (f0 - c0);
        let f_r = ea * (fr0 - c1 / r) + a / (r * d);
        col.push(cart_node(r, a, f, f_r));
        a_prev = a;
    }
    col
}

fn build_table() -> DeepTable {
    use rayon::prelude::*;
    let polar: Vec<Vec<[f64; 4]>> = (0..NP_D)
        .into_par_iter()
        .map(|i| {
            let gl = Gl::new(16);
            (0..NP_T).map(|j| polar_node(i, j, &gl)).collect()
        })
        .collect();
    let cart: Vec<Vec<[f64; 4]>> = (0..NC)
        .into_par_iter()
        .map(|i| cart_column(i, &Gl::new(16)))
        .collect();
    DeepTable {
        polar: polar.into_iter().flatten().collect(),
        cart: cart.into_iter().flatten().collect(),
    }
}

#[inline]
pub(crate) fn bessel_j0(x: f64) -> f64 {
    puruspe::Jn(0, x)
}
#[inline]
pub(crate) fn bessel_j1(x: f64) -> f64 {
    puruspe::Jn(1, x)
}
#[inline]
pub(crate) fn bessel_y0(x: f64) -> f64 {
    puruspe::Yn(0, x)
}
#[inline]
pub(crate) fn bessel_y1(x: f64) -> f64 {
    puruspe::Yn(1, x)
}

/// `F(0, −a) = −e^{−a} Ei(a)` (exponential integral of the pole at k = 1).
fn f_on_axis(a: f64) -> f64 {
    // E1(−a + i0) = −Ei(a) − iπ.
    (-a).exp() * e1(Complex64::new(-a, 0.0)).re
}

/// `∫_0^a e^{s−a} s^p / √(R² + s²) ds`, `p ∈ {0, 1}`, `R > 0`.
fn int_lower(r: f64, a: f64, p: i32, gl: &Gl) -> f64 {
    if a <= 0.0 {
        return 0.0;
    }
    let s1 = a.min(1.0);
    let w1 = (s1 / r).asinh();
    // s = R sinh w, ds/√(R² + s²) = dw
    let part1 = gl.composite(0.0, w1, 0.5, |w| {
        let s = r * w.sinh();
        (s - a).exp() * s.powi(p)
    });
    let part2 = gl.composite(s1, a, 1.0, |s| {
        (s - a).exp() * s.powi(p) / (r * r + s * s).sqrt()
    });
    part1 + part2
}

/// `∫_0^∞ e^{−u} u^p / √(R² + u²) du`, `p ∈ {0, 1}`, `R > 0`.
fn int_upper(r: f64, p: i32, gl: &Gl) -> f64 {
    let w1 = (1.0 / r).asinh();
    let part1 = gl.composite(0.0, w1, 0.5, |w| {
        let u = r * w.sinh();
        (-u).exp() * u.powi(p)
    });
    let part2 = gl.composite(1.0, 45.0, 1.0, |u| {
        (-u).exp() * u.powi(p) / (r * r + u * u).sqrt()
    });
    part1 + part2
}

/// `(F, F_R)` at `R > 0`, `V = −a ≤ 0` from the one-dimensional integral representation.
fn quadrature_f(r: f64, a: f64, gl: &Gl) -> (f64, f64) {
    let ea = (-a).exp();
    let d = (r * r + a * a).sqrt();
    let f = -PI * ea * bessel_y0(r) - ea * int_upper(r, 0, gl) - int_lower(r, a, 0, gl);
    let f_r = PI * ea * bessel_y1(r) + ea * int_upper(r, 1, gl) / r - int_lower(r, a, 1, gl) / r
        + a / (r * d);
    (f, f_r)
}

/// Slow reference evaluation of `F`, `∂F/∂R`, `∂F/∂V` by composite Gauss–Legendre
/// quadrature of the one-dimensional representation given in the module documentation
/// (about 10⁴ function evaluations; accurate to ~1e-13). `R ≥ 0`, `V ≤ 0`, not both zero;
/// used to build the table and for checks.
pub fn wave_integral_quadrature(r: f64, v: f64) -> WaveIntegral {
    let r = r.abs();
    let a = (-v).max(0.0);
    let d = (r * r + a * a).sqrt();
    let (f, f_r) = if r == 0.0 {
        (f_on_axis(a), 0.0)
    } else {
        quadrature_f(r, a, &Gl::new(16))
    };
    let ea = (-a).exp();
    WaveIntegral {
        f,
        f_r,
        f_v: f + 1.0 / d,
        residue: PI * ea * bessel_j0(r),
        residue_r: -PI * ea * bessel_j1(r),
        residue_v: PI * ea * bessel_j0(r),
    }
}

/// 6-point Lagrange stencil on a uniform grid of `n` nodes with spacing `h` starting at 0:
/// returns the first node index and the weights.
#[inline(always)]
fn stencil(x: f64, h: f64, n: usize) -> (usize, [f64; 6]) {
    // A product instead of a division (`1/h` is a constant after inlining).
    let u = x * (1.0 / h);
    let i = (u as usize).saturating_sub(2).min(n - 6);
    let s = u - i as f64;
    let d = [s, s - 1.0, s - 2.0, s - 3.0, s - 4.0, s - 5.0];
    let p01 = d[0] * d[1];
    let p012 = p01 * d[2];
    let p0123 = p012 * d[3];
    let p45 = d[4] * d[5];
    let p345 = d[3] * p45;
    let p2345 = d[2] * p345;
    let w = [
        d[1] * p2345 * (-1.0 / 120.0),
        d[0] * p2345 * (1.0 / 24.0),
        p01 * p345 * (-1.0 / 12.0),
        p012 * p45 * (1.0 / 12.0),
        p0123 * d[5] * (-1.0 / 24.0),
        p0123 * d[4] * (1.0 / 120.0),
    ];
    (i, w)
}

/// The four tabulated values at one point, from one 6 × 6 stencil (weights shared by all
/// four; the inner loop is a 4-wide multiply-add).
#[inline(always)]
fn interpolate(
    data: &[[f64; 4]],
    (x, hx, nx): (f64, f64, usize),
    (y, hy, ny): (f64, f64, usize),
) -> [f64; 4] {
    let (i0, wx) = stencil(x, hx, nx);
    let (j0, wy) = stencil(y, hy, ny);
    let mut out = [0.0; 4];
    for (k, wxk) in wx.iter().enumerate() {
        let base = (i0 + k) * ny + j0;
        let row = &data[base..base + 6];
        let mut acc = [0.0; 4];
        for (l, wyl) in wy.iter().enumerate() {
            for c in 0..4 {
                acc[c] += wyl * row[l][c];
            }
        }
        for c in 0..4 {
            out[c] += wxk * acc[c];
        }
    }
    out
}

/// Far-field expansion for `D > 30`.
#[inline]
fn far_field(r: f64, a: f64, d: f64, j0: f64, j1: f64) -> DeepEval {
    let c = a / d;
    let inv_d = 1.0 / d;
    // term_n = n!/D^{n+1}
    let mut term = inv_d;
    let (mut p_prev, mut p) = (0.0, 1.0); // P_{n-1}, P_n
    let mut dp = 0.0; // P_n'
    let mut s = 0.0;
    let mut sr = 0.0; // Σ n! P'_{n+1}/D^{n+2}
    let nmax = (d as usize).min(60);
    let mut n = 0usize;
    loop {
        let nf = n as f64;
        // P'_{n+1} = (n+1) P_n + c P'_n
        let dp_next = (nf + 1.0) * p + c * dp;
        s += term * p;
        sr += term * inv_d * dp_next;
        let next_term = term * (nf + 1.0) * inv_d;
        if n >= nmax || next_term * (nf + 2.0) * (nf + 3.0) < 1e-17 * inv_d * inv_d {
            break;
        }
        let p_next = ((2.0 * nf + 1.0) * c * p - nf * p_prev) / (nf + 1.0);
        p_prev = p;
        p = p_next;
        dp = dp_next;
        term = next_term;
        n += 1;
    }
    let mut f = -s;
    let mut f_r = (r * inv_d) * sr;
    let (mut ej0, mut ej1) = (0.0, 0.0);
    if a < 700.0 {
        let ea = (-a).exp();
        ej0 = ea * j0;
        ej1 = ea * j1;
        if r >= 2.0 {
            f -= PI * ea * bessel_y0(r);
            f_r += PI * ea * bessel_y1(r);
        }
    }
    DeepEval {
        f,
        f_r,
        f_v: f + inv_d,
        ej0,
        ej1,
    }
}

/// Fast evaluation of `F`, `F_R`, `F_V` and of `e^V J0(R)`, `e^V J1(R)`: in the tables'
/// region the last two are interpolated with the same stencil as `F` (no Bessel function
/// or exponential evaluated; interpolation error ≲ 1e-8, like that of `F`, test
/// `green_deep::tabulated_residue_factors_match_bessel_functions`).
#[inline]
pub(crate) fn eval_core(r: f64, v: f64) -> DeepEval {
    let r = r.abs();
    let a = (-v).max(0.0);
    let d = (r * r + a * a).sqrt();
    if d > D_FAR || d == 0.0 {
        return eval_core_with(r, v, bessel_j0(r), bessel_j1(r));
    }
    from_tables(r, a, d, None)
}

/// The tabulated part of [`eval_core`] and [`eval_core_with`] for `0 < d ≤ D_FAR`: the
/// polar table near the origin (`d < D_POLAR`, its logarithmic singularity `e^V J0 ln(d + a)`
/// taken out), the Cartesian one beyond. The residue factors `e^V J0`, `e^V J1` are the
/// tables' own unless `given` (the caller's Bessel values; the same four-lane interpolation
/// runs either way, so both routes cost the same and give the same `f`, `f_r` bits).
#[inline(always)]
fn from_tables(r: f64, a: f64, d: f64, given: Option<(f64, f64)>) -> DeepEval {
    let tab = table();
    if d < D_POLAR {
        let t = r / (d + a);
        let [g, h, e0, e1] = interpolate(&tab.polar, (d, HP_D, NP_D), (t, HP_T, NP_T));
        let (ej0, ej1) = given.unwrap_or((e0, e1));
        let lg = (d + a).ln();
        let f = g - ej0 * lg;
        DeepEval {
            f,
            f_r: h + ej1 * lg - ej0 * t / d,
            f_v: f + 1.0 / d,
            ej0,
            ej1,
        }
    } else {
        let [f, f_r, e0, e1] = interpolate(&tab.cart, (r, HC, NC), (a, HC, NC));
        let (ej0, ej1) = given.unwrap_or((e0, e1));
        DeepEval {
            f,
            f_r,
            f_v: f + 1.0 / d,
            ej0,
            ej1,
        }
    }
}

/// As [`eval_core`], with `R ≥ 0` and the Bessel values `J0(R)`, `J1(R)` supplied by the
/// caller (the finite-depth function shares them between its four images).
#[inline]
pub(crate) fn eval_core_with(r: f64, v: f64, j0: f64, j1: f64) -> DeepEval {
    let a = (-v).max(0.0);
    let d = (r * r + a * a).sqrt();
    if d > D_FAR {
        return far_field(r, a, d, j0, j1);
    }
    if d == 0.0 {
        return DeepEval {
            f: f64::INFINITY,
            f_r: f64::NAN,
            f_v: f64::INFINITY,
            ej0: 1.0,
            ej1: 0.0,
        };
    }
    let ea = (-a).exp();
    from_tables(r, a, d, Some((ea * j0, ea * j1)))
}

/// Fast evaluation of the dimensionless wave integral `F(R, V)`, its derivatives and the
/// residue term `π e^V J0(R)` with its derivatives (module documentation: tables +
/// far-field expansion; error ≲ 2e-8 of the function's local size).
///
/// `R ≥ 0` (its absolute value is used), `V ≤ 0` (a positive `V` — a point above the free
/// surface, typically from rounding at the waterline — is clamped to 0).
/// At `(R, V) = (0, 0)` the integral diverges logarithmically: `f = +∞`, `f_r = NaN`.
pub fn wave_integral(r: f64, v: f64) -> WaveIntegral {
    let e = eval_core(r, v);
    WaveIntegral {
        f: e.f,
        f_r: e.f_r,
        f_v: e.f_v,
        residue: PI * e.ej0,
        residue_r: -PI * e.ej1,
        residue_v: PI * e.ej0,
    }
}

/// Deep-water Green function for wavenumber `K = ω²/g` (rad/m), `exp(+iωt)` convention.
///
/// Cheap to copy and share (`Send + Sync`); the interpolation table is global and built once.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DeepWaterGreen {
    k: f64,
}

impl DeepWaterGreen {
    /// Green function for the deep-water wavenumber `k = ω²/g` in rad/m (`0 < k < ∞`).
    pub fn new(k: f64) -> Result<Self, GreenError> {
        if !(k.is_finite() && k > 0.0) {
            return Err(GreenError::InvalidParameter {
                name: "k (deep-water wavenumber ω²/g)",
                value: k,
                allowed: "finite and > 0 rad/m",
            });
        }
        init_tables();
        Ok(Self { k })
    }

    /// Green function for angular frequency `omega` (rad/s) and gravity `g` (m/s²).
    pub fn from_omega(omega: f64, g: f64) -> Result<Self, GreenError> {
        if !(omega.is_finite() && omega > 0.0) {
            return Err(GreenError::InvalidParameter {
                name: "omega",
                value: omega,
                allowed: "finite and > 0 rad/s",
            });
        }
        if !(g.is_finite() && g > 0.0) {
            return Err(GreenError::InvalidParameter {
                name: "g",
                value: g,
                allowed: "finite and > 0 m/s²",
            });
        }
        Self::new(omega * omega / g)
    }

    /// The wavenumber `K = ω²/g` (rad/m).
    pub fn k(&self) -> f64 {
        self.k
    }

    /// Wave part `G_w = 2K [F(Kr, K(z+ζ)) − iπ e^{K(z+ζ)} J0(Kr)]` (1/m) and its derivatives
    /// with respect to the field point's `r` and `z` (1/m²). `r ≥ 0` horizontal distance
    /// (m), `z`, `ζ ≤ 0` the field and source depths (m). The full Green function is
    /// `1/|x − ξ| + 1/|x − ξ'| + G_w` ([`Self::total`]).
    #[inline]
    pub fn wave_part(&self, r: f64, z: f64, zeta: f64) -> GreenTerm {
        let k = self.k;
        let e = eval_core(k * r, k * (z + zeta));
        let k2 = 2.0 * k;
        let kk2 = k2 * k;
        GreenTerm {
            value: Complex64::new(k2 * e.f, -k2 * PI * e.ej0),
            d_dr: Complex64::new(kk2 * e.f_r, kk2 * PI * e.ej1),
            d_dz: Complex64::new(kk2 * e.f_v, -kk2 * PI * e.ej0),
        }
    }

    /// Full Green function `G = 1/|x − ξ| + 1/|x − ξ'| + G_w` (1/m) with its `r`- and
    /// `z`-derivatives (1/m²); point evaluation, for checks and far interactions.
    pub fn total(&self, r: f64, z: f64, zeta: f64) -> GreenTerm {
        let mut g = self.wave_part(r, z, zeta);
        let (v, dr, dz) = rankine_pair(r, z, zeta);
        g.value += v;
        g.d_dr += dr;
        g.d_dz += dz;
        g
    }
}

/// `1/|x−ξ| + 1/|x−ξ'|` and its `r`, `z` derivatives.
pub(crate) fn rankine_pair(r: f64, z: f64, zeta: f64) -> (f64, f64, f64) {
    let d1 = z - zeta;
    let d2 = z + zeta;
    let q1 = 1.0 / (r * r + d1 * d1).sqrt();
    let q2 = 1.0 / (r * r + d2 * d2).sqrt();
    let (c1, c2) = (q1 * q1 * q1, q2 * q2 * q2);
    (q1 + q2, -r * (c1 + c2), -d1 * c1 - d2 * c2)
}
