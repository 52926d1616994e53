//! Exponential integral `E1(z)` of a complex argument.
//!
//! `E1(z) = ∫_z^∞ e^{-t}/t dt` on the principal branch: the cut runs along the negative real
//! axis and the sign of a zero imaginary part selects the side, so that
//! `E1(-x ± i0) = -Ei(x) ∓ iπ` for `x > 0` (this is what the free-surface Green functions need
//! when the integration path passes a pole on either side).
//!
//! Method (all regions use only elementary operations, no tables):
//! * `|z| ≤ 2`, or `Re z < 0` with `|Im z| < 3` and `|z| ≤ 40`: the convergent series
//!   `E1(z) = -γ - ln z - Σ_{n≥1} (-z)^n / (n·n!)` (no cancellation in the left half-plane,
//!   at most a factor e² lost on the right);
//! * `Re z < 0`, `|Im z| < 3`, `|z| > 40`: the asymptotic series
//!   `E1(z) ~ e^{-z}/z Σ (-1)^n n!/z^n`, optimally truncated (error ~ e^{-|z|}), plus the
//!   Stokes term `-iπ sgn(Im z)` that the series misses near the cut;
//! * elsewhere: the continued fraction `E1(z) = e^{-z} / (z + 1 - 1²/(z + 3 - 2²/(z + 5 - …)))`
//!   evaluated by the modified Lentz algorithm.
//!
//! Accuracy against the 1014 mpmath points of `tests/data/exp1_complex.csv`: see the test
//! `green_e1::e1_matches_mpmath_fixture` (worst relative error ≈ 2e-15).

use num_complex::Complex64;

/// Below this |Im z| (and for Re z < 0) the series, or near the cut the asymptotic series,
/// is used; above it the continued fraction.
const IM_SERIES: f64 = 3.0;

/// Euler–Mascheroni constant γ.
pub const EULER_GAMMA: f64 = 0.577_215_664_901_532_9;

/// Exponential integral `E1(z)` for complex `z ≠ 0`, principal branch (cut along the negative
/// real axis; `Im z = +0` is the upper side, `Im z = -0` the lower side).
///
/// Dimensionless. Returns `∞` at `z = 0` and may overflow to `∞` for `Re z < -709`.
pub fn e1(z: Complex64) -> Complex64 {
    let r = z.norm();
    if r == 0.0 {
        return Complex64::new(f64::INFINITY, 0.0);
    }
    if r <= 2.0 || (z.re < 0.0 && z.im.abs() < IM_SERIES && r <= 40.0) {
        series(z)
    } else if z.re < 0.0 && z.im.abs() < IM_SERIES {
        asymptotic(z)
    } else {
        (-z).exp() * exp_e1_cf(z)
    }
}

/// Scaled exponential integral `e^{z} E1(z)` (dimensionless), useful where `E1` alone would
/// overflow or underflow. Same branch conventions as [`e1`].
pub fn exp_e1(z: Complex64) -> Complex64 {
    let r = z.norm();
    if r == 0.0 {
        return Complex64::new(f64::INFINITY, 0.0);
    }
    if r <= 2.0 || (z.re < 0.0 && z.im.abs() < IM_SERIES && r <= 40.0) {
        z.exp() * series(z)
    } else if z.re < 0.0 && z.im.abs() < IM_SERIES {
        asymptotic_scaled(z) + z.exp() * stokes(z)
    } else {
        exp_e1_cf(z)
    }
}

/// Convergent power series.
fn series(z: Complex64) -> Complex64 {
    // Σ_{n≥1} (-1)^{n+1} z^n / (n n!)
    let mut term = z; // (-1)^{n+1} z^n / n!  for n = 1
    let mut sum = z;
    let mut n = 1.0_f64;
    loop {
        n += 1.0;
        term = -term * z / n;
        let add = term / n;
        sum += add;
        if add.norm() <= 1e-17 * sum.norm() || n > 500.0 {
            break;
        }
    }
    -EULER_GAMMA - z.ln() + sum
}

/// `e^{z} E1(z)` by its asymptotic series, optimally truncated.
fn asymptotic_scaled(z: Complex64) -> Complex64 {
    let inv = 1.0 / z;
    let mut term = Complex64::new(1.0, 0.0);
    let mut sum = term;
    let mut prev = f64::INFINITY;
    let mut n = 0.0_f64;
    loop {
        n += 1.0;
        let next = -term * n * inv;
        let m = next.norm();
        if m >= prev || m <= 1e-17 {
            break;
        }
        prev = m;
        term = next;
        sum += term;
    }
    sum * inv
}

/// The contribution `-iπ sgn(Im z)` missed by the asymptotic series close to the cut.
fn stokes(z: Complex64) -> Complex64 {
    let s = if z.im.is_sign_negative() { 1.0 } else { -1.0 };
    Complex64::new(0.0, s * std::f64::consts::PI)
}

fn asymptotic(z: Complex64) -> Complex64 {
    (-z).exp() * asymptotic_scaled(z) + stokes(z)
}

/// `e^{z} E1(z)` by the continued fraction (modified Lentz).
fn exp_e1_cf(z: Complex64) -> Complex64 {
    const TINY: f64 = 1e-300;
    let one = Complex64::new(1.0, 0.0);
    let mut b = z + 1.0;
    let mut c = Complex64::new(1.0 / TINY, 0.0);
    let mut d = one / b;
    let mut h = d;
    for i in 1..20_000 {
        let an = -((i * i) as f64);
        b += 2.0;
        d = one / (d * an + b);
        c = b + c.inv() * an;
        if c.norm() < TINY {
            c = Complex64::new(TINY, 0.0);
        }
        let del = c * d;
        h *= del;
        if (del - 1.0).norm() < 1e-16 {
            break;
        }
    }
    h
}
