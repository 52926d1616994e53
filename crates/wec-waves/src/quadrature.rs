//! Globally adaptive Gauss–Kronrod (7/15-point) quadrature used for spectral moments and
//! spectral integrals (MODEL.md §1: `m_n = ∫ ωⁿ S(ω) dω`, power `ρ g ∫ c_g S dω`).
//!
//! [`integrate`] works on finite intervals. [`integrate_half_line`] integrates over
//! `[a, b]` with `0 ≤ a < b ≤ ∞` by splitting it into up to three kinds of pieces:
//! a linear piece near 0, logarithmic pieces `u = ln ω` in the body (wave spectra are
//! peaked and span decades, so panels of equal width in `ln ω` resolve them evenly), and a
//! tail `[c, ∞)` mapped by `ω = c / t`, `t ∈ (0, 1]` (a spectral tail `∝ ω⁻⁵` becomes a smooth
//! power of `t`). All pieces share one global error budget: the segment with the largest error
//! estimate `|K15 − G7|` is bisected until the summed estimate is below
//! `max(abs_tol, rel_tol·|I|)`. Nodes are interior, so endpoint singularities such as `ω⁻¹` at
//! `ω = 0` are never evaluated.

/// Kronrod abscissae on [-1, 1] (positive half, descending; index 7 is the centre).
/// Odd indices are also the 7-point Gauss–Legendre nodes.
const XGK: [f64; 8] = [
    0.991_455_371_120_812_6,
    0.949_107_912_342_758_5,
    0.864_864_423_359_769_1,
    0.741_531_185_599_394_4,
    0.586_087_235_467_691_1,
    0.405_845_151_377_397_2,
    0.207_784_955_007_898_5,
    0.0,
];
/// Kronrod weights matching [`XGK`].
const WGK: [f64; 8] = [
    0.022_935_322_010_529_22,
    0.063_092_092_629_978_55,
    0.104_790_010_322_250_2,
    0.140_653_259_715_525_9,
    0.169_004_726_639_267_9,
    0.190_350_578_064_785_4,
    0.204_432_940_075_298_9,
    0.209_482_141_084_727_8,
];
/// 7-point Gauss–Legendre weights for the nodes XGK[1], XGK[3], XGK[5], XGK[7].
const WG: [f64; 4] = [
    0.129_484_966_168_869_7,
    0.279_705_391_489_276_7,
    0.381_830_050_505_118_9,
    0.417_959_183_673_469_4,
];

/// One Gauss–Kronrod 15 / Gauss 7 panel on `[a, b]`: `(K15, |K15 − G7|)`.
fn gk15(f: &dyn Fn(f64) -> f64, a: f64, b: f64) -> (f64, f64) {
    let c = 0.5 * (a + b);
    let h = 0.5 * (b - a);
    let fc = f(c);
    let mut k = WGK[7] * fc;
    let mut g = WG[3] * fc;
    for j in 0..7 {
        let dx = h * XGK[j];
        let s = f(c - dx) + f(c + dx);
        k += WGK[j] * s;
        if j % 2 == 1 {
            g += WG[j / 2] * s;
        }
    }
    (k * h, ((k - g) * h).abs())
}

/// Result of an adaptive integration.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Quadrature {
    /// Estimate of the integral.
    pub value: f64,
    /// Sum over segments of `|K15 − G7|`: a (pessimistic) bound on the error of `value`.
    pub error: f64,
    /// Number of segments used.
    pub segments: usize,
}

/// One piece of the integration range: integrand (in its own variable), limits, and number
/// of initial panels.
type Piece<'a> = (&'a dyn Fn(f64) -> f64, f64, f64, usize);

struct Seg {
    piece: usize,
    a: f64,
    b: f64,
    value: f64,
    error: f64,
}

/// Maximum number of segments before giving up (returns the best estimate).
const MAX_SEGMENTS: usize = 20_000;

/// Adaptive integration of several pieces `(g_i, a_i, b_i, panels_i)`, each split first into
/// `panels_i` equal panels, with one global error budget.
fn adapt(pieces: &[Piece<'_>], rel_tol: f64, abs_tol: f64) -> Quadrature {
    let mut segs: Vec<Seg> = Vec::new();
    for (i, &(g, a, b, n)) in pieces.iter().enumerate() {
        let n = n.max(1);
        for j in 0..n {
            let x0 = a + (b - a) * j as f64 / n as f64;
            let x1 = if j + 1 == n {
                b
            } else {
                a + (b - a) * (j + 1) as f64 / n as f64
            };
            let (value, error) = gk15(g, x0, x1);
            segs.push(Seg {
                piece: i,
                a: x0,
                b: x1,
                value,
                error,
            });
        }
    }
    loop {
        let total: f64 = segs.iter().map(|s| s.value).sum();
        let err: f64 = segs.iter().map(|s| s.error).sum();
        if !total.is_finite() || !err.is_finite() {
            return Quadrature {
                value: total,
                error: err,
                segments: segs.len(),
            };
        }
        if err <= abs_tol.max(rel_tol * total.abs()) || segs.len() >= MAX_SEGMENTS {
            return Quadrature {
                value: total,
                error: err,
                segments: segs.len(),
            };
        }
        // Bisect the worst segment.
        let (iw, _) = segs.iter().enumerate().fold((0, -1.0), |acc, (i, s)| {
            if s.error > acc.1 {
                (i, s.error)
            } else {
                acc
            }
        });
        let s = segs.swap_remove(iw);
        let m = 0.5 * (s.a + s.b);
        if m <= s.a || m >= s.b {
            // Cannot split further in floating point: accept this segment as is.
            segs.push(Seg { error: 0.0, ..s });
            continue;
        }
        let g = pieces[s.piece].0;
        let (v1, e1) = gk15(g, s.a, m);
        let (v2, e2) = gk15(g, m, s.b);
        segs.push(Seg {
            piece: s.piece,
            a: s.a,
            b: m,
            value: v1,
            error: e1,
        });
        segs.push(Seg {
            piece: s.piece,
            a: m,
            b: s.b,
            value: v2,
            error: e2,
        });
    }
}

/// Integrates `f` over the finite interval `[a, b]` (any order) by adaptive Gauss–Kronrod
/// 7/15 to `max(abs_tol, rel_tol·|I|)`, starting from `panels` equal panels.
pub fn integrate(
    f: &dyn Fn(f64) -> f64,
    a: f64,
    b: f64,
    panels: usize,
    rel_tol: f64,
    abs_tol: f64,
) -> Quadrature {
    if a == b {
        return Quadrature {
            value: 0.0,
            error: 0.0,
            segments: 0,
        };
    }
    if !(a.is_finite() && b.is_finite()) {
        return Quadrature {
            value: f64::NAN,
            error: f64::NAN,
            segments: 0,
        };
    }
    adapt(&[(f, a, b, panels)], rel_tol, abs_tol)
}

/// Default lower end of the logarithmic body when the interval starts at 0 [rad/s].
const LOG_BODY_START: f64 = 1e-2;
/// Default start of the mapped tail when the interval extends to ∞ [rad/s].
const TAIL_START: f64 = 50.0;
/// Initial panel width in `ln ω`.
const LOG_PANEL: f64 = 0.25;

/// Integrates `f(ω)` over `[a, b]`, `0 ≤ a < b ≤ ∞` (see the module doc for the splitting);
/// `breaks` are interior points where `f` has kinks (e.g. nodes of a tabulated spectrum):
/// panels are aligned with them so the integrand is smooth inside each panel.
///
/// Returns `NaN` for `a < 0`, NaN limits or `a > b`.
pub fn integrate_half_line(
    f: &dyn Fn(f64) -> f64,
    a: f64,
    b: f64,
    breaks: &[f64],
    rel_tol: f64,
    abs_tol: f64,
) -> Quadrature {
    let nan = Quadrature {
        value: f64::NAN,
        error: f64::NAN,
        segments: 0,
    };
    if a.is_nan() || b.is_nan() || a < 0.0 || a > b || a == f64::INFINITY {
        return nan;
    }
    if a == b {
        return Quadrature {
            value: 0.0,
            error: 0.0,
            segments: 0,
        };
    }
    // Interior break points, sorted and deduplicated.
    let mut pts: Vec<f64> = breaks
        .iter()
        .copied()
        .filter(|&x| x.is_finite() && x > a && x < b)
        .collect();
    pts.sort_by(|x, y| x.total_cmp(y));
    pts.dedup();

    // Lower linear piece [0, w1] if a == 0.
    let first = if a == 0.0 {
        let w1 = pts
            .first()
            .copied()
            .unwrap_or(f64::INFINITY)
            .min(LOG_BODY_START)
            .min(if b.is_finite() { b } else { f64::INFINITY });
        Some(w1)
    } else {
        None
    };
    // Upper tail [w2, ∞) if b == ∞.
    let tail = if b == f64::INFINITY {
        let lo = first.unwrap_or(a);
        let w2 = pts.last().copied().unwrap_or(lo).max(TAIL_START).max(lo);
        Some(w2)
    } else {
        None
    };

    // Log-body nodes: start, breaks within, end.
    let body_lo = first.unwrap_or(a);
    let body_hi = tail.unwrap_or(b);
    let mut nodes = vec![body_lo];
    nodes.extend(pts.iter().copied().filter(|&x| x > body_lo && x < body_hi));
    if body_hi > body_lo {
        nodes.push(body_hi);
    }

    let lin = |w: f64| f(w);
    let logf = |u: f64| {
        let w = u.exp();
        f(w) * w
    };
    let w2 = tail.unwrap_or(1.0);
    let tailf = |t: f64| {
        let w = w2 / t;
        f(w) * w2 / (t * t)
    };

    let mut pieces: Vec<Piece<'_>> = Vec::new();
    if let Some(w1) = first {
        if w1 > 0.0 {
            pieces.push((&lin, 0.0, w1, 4));
        }
    }
    for pair in nodes.windows(2) {
        let (u0, u1) = (pair[0].ln(), pair[1].ln());
        if u1 > u0 {
            let n = ((u1 - u0) / LOG_PANEL).ceil() as usize;
            pieces.push((&logf, u0, u1, n.clamp(1, 400)));
        }
    }
    if tail.is_some() {
        pieces.push((&tailf, 0.0, 1.0, 4));
    }
    adapt(&pieces, rel_tol, abs_tol)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The Kronrod rule is exact for polynomials of degree ≤ 22, the Gauss rule for ≤ 13:
    /// this proves the tabulated constants to rounding.
    #[test]
    fn gk15_exact_for_polynomials() {
        for deg in 0..=22 {
            let f = |x: f64| x.powi(deg);
            let c = 0.5;
            let h = 0.5;
            let mut k = WGK[7] * f(c);
            let mut g = WG[3] * f(c);
            for j in 0..7 {
                let s = f(c - h * XGK[j]) + f(c + h * XGK[j]);
                k += WGK[j] * s;
                if j % 2 == 1 {
                    g += WG[j / 2] * s;
                }
            }
            let exact = 1.0 / (deg as f64 + 1.0);
            assert!((k * h - exact).abs() < 1e-15, "K15 deg {deg}");
            if deg <= 13 {
                assert!((g * h - exact).abs() < 1e-15, "G7 deg {deg}");
            }
        }
    }

    #[test]
    fn finite_interval() {
        let q = integrate(&|x: f64| x.sin(), 0.0, std::f64::consts::PI, 1, 1e-13, 0.0);
        assert!((q.value - 2.0).abs() < 1e-13);
        let q = integrate(&|x: f64| 1.0 / x.sqrt(), 0.0, 1.0, 1, 1e-10, 0.0);
        assert!((q.value - 2.0).abs() < 1e-9, "{q:?}");
    }

    #[test]
    fn half_line_power_tails() {
        // ∫₀^∞ e^{-ω} dω = 1; ∫₁^∞ ω⁻⁵ dω = 1/4; ∫₀^∞ ω e^{-ω²} = 1/2.
        let q = integrate_half_line(&|w: f64| (-w).exp(), 0.0, f64::INFINITY, &[], 1e-13, 0.0);
        assert!((q.value - 1.0).abs() < 1e-13, "{q:?}");
        let q = integrate_half_line(&|w: f64| w.powi(-5), 1.0, f64::INFINITY, &[], 1e-13, 0.0);
        assert!((q.value - 0.25).abs() < 1e-13, "{q:?}");
        let q = integrate_half_line(
            &|w: f64| w * (-w * w).exp(),
            0.0,
            f64::INFINITY,
            &[],
            1e-13,
            0.0,
        );
        assert!((q.value - 0.5).abs() < 1e-13, "{q:?}");
        // A kinked integrand with breaks: |ω − 1| on [0, 3] = 1/2 + 2 = 5/2.
        let q = integrate_half_line(&|w: f64| (w - 1.0).abs(), 0.0, 3.0, &[1.0], 1e-14, 0.0);
        assert!((q.value - 2.5).abs() < 1e-13, "{q:?}");
        assert!(q.segments < 200);
        assert!(integrate_half_line(&|w: f64| w, -1.0, 1.0, &[], 1e-12, 0.0)
            .value
            .is_nan());
    }
}
