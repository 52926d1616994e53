//! Linear dispersion relation and the quantities derived from it (MODEL.md §1, the chapter's
//! Chapter 2 background used in (3.38)–(3.42)).
//!
//! All functions take the angular frequency `ω` [rad/s], the water depth as a [`Depth`] and the
//! gravitational acceleration `g` [m/s²] (normally [`crate::GRAVITY`]).
//!
//! The plain functions never panic: they return `NaN` for invalid input (NaN frequency,
//! `g ≤ 0`, depth `h ≤ 0` or NaN). Since the dispersion relation is even in `ω`, a negative
//! `ω` is treated as `|ω|`. [`try_wavenumber`] validates instead and returns a [`WavesError`]
//! naming the bad argument. `Depth::Finite(f64::INFINITY)` is treated as deep water.

use std::f64::consts::PI;

use crate::error::{require_non_negative, require_positive, WavesError};
use crate::Depth;

/// Above this dimensionless deep-water wavenumber `y = ω²h/g` we have `tanh(y) == 1` in `f64`
/// (1 − tanh y ≈ 2e^{−2y} < 2⁻⁵³ for y > 18.7), so `kh = y` solves the relation exactly in
/// floating point.
const DEEP_Y: f64 = 20.0;

/// The finite depth `h` [m], `None` for deep water (also for `Finite(+∞)`), `Some(NaN)` for an
/// invalid depth so that it propagates.
fn effective_depth(depth: Depth) -> Option<f64> {
    match depth {
        Depth::Infinite => None,
        Depth::Finite(h) if h == f64::INFINITY => None,
        Depth::Finite(h) if h > 0.0 => Some(h),
        Depth::Finite(_) => Some(f64::NAN),
    }
}

/// Validates a depth: `Finite(h)` needs `h > 0` (not NaN); `+∞` is accepted (= deep water).
pub fn validate_depth(depth: Depth) -> Result<Depth, WavesError> {
    match depth {
        Depth::Infinite => Ok(depth),
        Depth::Finite(h) if h > 0.0 => Ok(depth),
        Depth::Finite(h) => Err(WavesError::invalid(
            "depth",
            h,
            "> 0 m (or Depth::Infinite)",
        )),
    }
}

/// Solves `x tanh x = y` for `x = kh ≥ 0` given `y = ω²h/g ≥ 0`.
///
/// Initial guess: the explicit approximation of Fenton & McKee (1990),
/// `x₀ = y · coth(y^{3/4})^{2/3}`, accurate to about 1.5 % over the whole range (it tends to
/// `√y` in shallow and to `y` in deep water); then Newton iterations on `f(x) = x tanh x − y`
/// until the step is below a few ulps (normally 2–4 iterations).
fn solve_kh(y: f64) -> f64 {
    if y.is_nan() {
        return f64::NAN;
    }
    if y <= 0.0 {
        return 0.0;
    }
    if y >= DEEP_Y {
        return y;
    }
    let mut x = y / y.powf(0.75).tanh().powf(2.0 / 3.0);
    for _ in 0..50 {
        let t = x.tanh();
        let f = x * t - y;
        let fp = t + x * (1.0 - t * t);
        let dx = f / fp;
        x -= dx;
        if dx.abs() <= 4.0 * f64::EPSILON * x {
            break;
        }
    }
    x
}

/// Wavenumber `k` [rad/m] solving the linear dispersion relation `ω² = g k tanh(k h)`
/// (MODEL.md §1); deep water `k = ω²/g`.
///
/// Robust for `kh` from 0 to ∞ with a relative residual of a few ulps (≤ 1e-12 is tested).
/// Returns `0` for `ω = 0`, uses `|ω|` for negative `ω`, and returns `NaN` for invalid input
/// (see the module doc); use [`try_wavenumber`] to get an error instead.
pub fn wavenumber(omega: f64, depth: Depth, g: f64) -> f64 {
    let w = omega.abs();
    if w.is_nan() || !(g > 0.0 && g.is_finite()) {
        return f64::NAN;
    }
    if w == 0.0 {
        return match effective_depth(depth) {
            Some(h) if h.is_nan() => f64::NAN,
            _ => 0.0,
        };
    }
    match effective_depth(depth) {
        None => w * w / g,
        Some(h) => solve_kh(w * w * h / g) / h,
    }
}

/// Validating form of [`wavenumber`]: `omega` must be finite and ≥ 0 rad/s, `g` finite and
/// > 0 m/s², and a finite depth > 0 m.
pub fn try_wavenumber(omega: f64, depth: Depth, g: f64) -> Result<f64, WavesError> {
    require_non_negative("omega", omega, "rad/s")?;
    require_positive("g", g, "m/s^2")?;
    validate_depth(depth)?;
    Ok(wavenumber(omega, depth, g))
}

/// Angular frequency `ω = √(g k tanh(kh))` [rad/s] of a wave of wavenumber `k` [rad/m]: the
/// inverse of [`wavenumber`] (MODEL.md §1). `NaN` for invalid input.
pub fn angular_frequency(k: f64, depth: Depth, g: f64) -> f64 {
    if k.is_nan() || k < 0.0 || !(g > 0.0 && g.is_finite()) {
        return f64::NAN;
    }
    match effective_depth(depth) {
        None => (g * k).sqrt(),
        Some(h) => (g * k * (k * h).tanh()).sqrt(),
    }
}

/// Wavelength `λ = 2π/k` [m] of a wave of angular frequency `ω` [rad/s] (∞ for `ω = 0`).
pub fn wavelength(omega: f64, depth: Depth, g: f64) -> f64 {
    2.0 * PI / wavenumber(omega, depth, g)
}

/// `x / sinh x`, evaluated without overflow or `inf/inf` for large `|x|` and equal to 1 at 0.
fn x_over_sinh(x: f64) -> f64 {
    let ax = x.abs();
    if ax.is_nan() {
        f64::NAN
    } else if ax == 0.0 {
        1.0
    } else if ax == f64::INFINITY {
        0.0
    } else if ax > 40.0 {
        // x/sinh x = 2x e^{-x} / (1 - e^{-2x}); e^{-80} is far below 1 ulp of 1.
        2.0 * (ax.ln() - ax).exp()
    } else {
        x / x.sinh()
    }
}

/// Depth factor `D(kh) = (1 + 2kh / sinh 2kh) · tanh(kh)` as a function of `kh`
/// (MODEL.md §1, used in the Haskind relation (3.39)–(3.41)).
///
/// `D → 1` in deep water and `D ≈ 2kh` as `kh → 0`; stable for any `kh ≥ 0` including `+∞`.
pub fn depth_factor_kh(kh: f64) -> f64 {
    if kh == f64::INFINITY {
        return 1.0;
    }
    (1.0 + x_over_sinh(2.0 * kh)) * kh.tanh()
}

/// Depth factor `D(kh) = (1 + 2kh / sinh 2kh) · tanh(kh)` for wavenumber `k` [rad/m] and the
/// given depth (MODEL.md §1); exactly 1 for [`Depth::Infinite`].
pub fn depth_factor(k: f64, depth: Depth) -> f64 {
    match effective_depth(depth) {
        None => {
            if k.is_nan() {
                f64::NAN
            } else {
                1.0
            }
        }
        Some(h) => depth_factor_kh(k * h),
    }
}

/// Ratio `n = c_g / c_p = ½ (1 + 2kh / sinh 2kh)` as a function of `kh` (MODEL.md §1):
/// ½ in deep water, 1 in shallow water.
pub fn group_to_phase_ratio_kh(kh: f64) -> f64 {
    0.5 * (1.0 + x_over_sinh(2.0 * kh))
}

/// Phase velocity `c_p = ω / k` [m/s] (MODEL.md §1); deep water `g/ω`.
///
/// At `ω = 0` returns the long-wave limit `√(g h)` (∞ in deep water).
pub fn phase_velocity(omega: f64, depth: Depth, g: f64) -> f64 {
    let w = omega.abs();
    let k = wavenumber(w, depth, g);
    if k.is_nan() {
        return f64::NAN;
    }
    if w == 0.0 {
        return match effective_depth(depth) {
            None => f64::INFINITY,
            Some(h) => (g * h).sqrt(),
        };
    }
    match effective_depth(depth) {
        None => g / w,
        Some(_) => w / k,
    }
}

/// Group velocity `c_g = (ω / 2k)(1 + 2kh / sinh 2kh)` [m/s] (MODEL.md §1); deep water
/// `g / (2ω)`.
///
/// At `ω = 0` returns the long-wave limit `√(g h)` (∞ in deep water).
pub fn group_velocity(omega: f64, depth: Depth, g: f64) -> f64 {
    let w = omega.abs();
    let k = wavenumber(w, depth, g);
    if k.is_nan() {
        return f64::NAN;
    }
    if w == 0.0 {
        return match effective_depth(depth) {
            None => f64::INFINITY,
            Some(h) => (g * h).sqrt(),
        };
    }
    match effective_depth(depth) {
        None => 0.5 * g / w,
        Some(h) => w / k * group_to_phase_ratio_kh(k * h),
    }
}

/// Energy flux per unit crest length of a regular wave of amplitude `Aw` [m] (MODEL.md §1,
/// denominator of the capture width (3.38)):
/// `P = ½ ρ g Aw² c_g` [W/m]; in deep water `P = ρ g² Aw² / (4ω)`.
///
/// `density` is ρ [kg/m³] (e.g. [`crate::SEA_WATER_DENSITY`]).
pub fn regular_wave_power(amplitude: f64, omega: f64, depth: Depth, density: f64, g: f64) -> f64 {
    0.5 * density * g * amplitude * amplitude * group_velocity(omega, depth, g)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::GRAVITY;

    #[test]
    fn solve_kh_residual_unit() {
        for i in 0..=400 {
            let y = 10f64.powf(-12.0 + 16.0 * i as f64 / 400.0);
            let x = solve_kh(y);
            let r = (x * x.tanh() - y).abs() / y;
            assert!(r <= 1e-14, "y = {y}: residual {r}");
        }
    }

    #[test]
    fn x_over_sinh_continuity_at_switch() {
        let a = x_over_sinh(40.0);
        let b = x_over_sinh(40.0 + 1e-9);
        assert!((a - b).abs() / a < 1e-8);
        assert_eq!(x_over_sinh(f64::INFINITY), 0.0);
        assert_eq!(x_over_sinh(0.0), 1.0);
    }

    #[test]
    fn invalid_inputs_give_nan_not_panic() {
        assert!(wavenumber(f64::NAN, Depth::Infinite, GRAVITY).is_nan());
        assert!(wavenumber(1.0, Depth::Finite(-1.0), GRAVITY).is_nan());
        assert!(wavenumber(1.0, Depth::Finite(f64::NAN), GRAVITY).is_nan());
        assert!(wavenumber(1.0, Depth::Infinite, 0.0).is_nan());
        assert!(group_velocity(1.0, Depth::Finite(0.0), GRAVITY).is_nan());
    }
}
