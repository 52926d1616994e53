//! The analytic heaving hemisphere in deep water (MODEL.md §3; the chapter's Exercise 3.1,
//! Table 3.1 and (3.66)–(3.67), from Hulme 1982).
//!
//! A hemisphere of radius `a` floats with its centre on the still water line and heaves in
//! deep water. Its dimensionless coefficients (3.66)
//!
//! ```text
//! A*(ka) = A(ω) / ((2/3)π ρ a³),     B*(ka) = B(ω) / ((2/3)π ρ a³ ω),     ka = ω² a / g,
//! ```
//!
//! are tabulated by the chapter (Table 3.1) at 26 values of `ka` in `[0, 10]`, with
//! `A*(∞) = 1/2`, `B*(∞) = 0`, and four asymptotic formulas (MODEL.md §3):
//!
//! ```text
//! A* = 0.8310 − 0.75 ka ln(ka) − 1.266 ka − 1.433 (ka)²                (ka < 0.1)
//! A* = 0.5 − 0.1875 (ka)⁻¹ − 0.44101 (ka)⁻² + 0.2608 (ka)⁻³              (ka > 8)
//! B* = 0.75 π ka − 5.979 (ka)² + 5.903 (ka)³                             (ka < 0.2)
//! B* = 13.5 (ka)⁻⁴ − 6.75 (ka)⁻⁵ − 122.5 (ka)⁻⁶                           (ka > 5)
//! ```
//!
//! [`added_mass_star`] and [`damping_star`] join them into functions of `ka ∈ [0, ∞]`, and
//! [`Hemisphere`] turns them into a one-DOF [`Hydrodynamics`] model.
//!
//! # Measured agreement of the asymptotes with the table
//! (relative difference `asymptote/table − 1` at the table nodes inside or on the edge of the
//! stated ranges; see the test `asymptotes_agree_with_table_where_they_overlap`):
//!
//! | formula | nodes | worst |
//! |---|---|---|
//! | A*, ka < 0.1 | 0, 0.05, 0.1 | 0.007 % (0.05: +5.7e-5 absolute, just over the 4-decimal rounding) |
//! | A*, ka > 8 | 8, 9, 10 | 0.039 % (ka = 8) |
//! | B*, ka < 0.2 | 0.05, 0.1, 0.2 | 0.073 % (ka = 0.1) |
//! | B*, ka > 5 | 5 … 10 | **4.9 % at ka = 6, 4.5 % at ka = 7** (3.2e-4 and 1.8e-4 absolute: beyond the table's rounding); within the rounding (≤ 5e-5 absolute) at 5, 8, 9, 10 |
//!
//! So the large-ka damping asymptote does *not* agree with the table to 0.3 % on `5 < ka < 8`;
//! the table is smooth there (its log–log slope is −3.1…−3.3) while the three-term formula
//! bulges. At `ka ≥ 5` the table carries only 2–3 significant digits, so 0.3 % is below its
//! resolution anyway. The interpolant below therefore uses the table wherever it exists.

use std::f64::consts::PI;
use std::sync::OnceLock;

use nalgebra::{DMatrix, DVector};
use num_complex::Complex64;
use wec_waves::Depth;

use crate::dof::{BodyInfo, Dof};
use crate::error::HydroError;
use crate::model::Hydrodynamics;

/// The `ka` nodes of the chapter's Table 3.1 (`∞` excluded; `A*(∞) = 0.5`, `B*(∞) = 0`).
pub const TABLE_KA: [f64; 26] = [
    0.0, 0.05, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0, 1.2, 1.4, 1.6, 1.8, 2.0, 2.5, 3.0,
    4.0, 5.0, 6.0, 7.0, 8.0, 9.0, 10.0,
];

/// `A*(ka)` of Table 3.1 at [`TABLE_KA`] (dimensionless added mass (3.66)).
pub const TABLE_ADDED_MASS_STAR: [f64; 26] = [
    0.8310, 0.8764, 0.8627, 0.7938, 0.7157, 0.6452, 0.5861, 0.5381, 0.4999, 0.4698, 0.4464, 0.4284,
    0.4047, 0.3924, 0.3871, 0.3864, 0.3884, 0.3988, 0.4111, 0.4322, 0.4471, 0.4574, 0.4647, 0.4700,
    0.4740, 0.4771,
];

/// `B*(ka)` of Table 3.1 at [`TABLE_KA`] (dimensionless radiation damping (3.66)).
pub const TABLE_DAMPING_STAR: [f64; 26] = [
    0.0, 0.1036, 0.1816, 0.2793, 0.3254, 0.3410, 0.3391, 0.3271, 0.3098, 0.2899, 0.2691, 0.2484,
    0.2096, 0.1756, 0.1469, 0.1229, 0.1031, 0.0674, 0.0452, 0.0219, 0.0116, 0.0066, 0.0040, 0.0026,
    0.0017, 0.0012,
];

/// `A*(∞) = 1/2` (Table 3.1).
pub const ADDED_MASS_STAR_INFINITE: f64 = 0.5;

/// Below this `ka` (the first non-zero table node) the small-`ka` asymptotes are used.
pub const KA_SMALL_SWITCH: f64 = 0.05;
/// Above this `ka` (the last table node) the large-`ka` asymptotes of `A*` and `B*` are used.
pub const KA_LARGE_SWITCH: f64 = 10.0;

/// Small-`ka` asymptote of `A*` as printed (MODEL.md §3, "for ka < 0.1"); `0.8310` at 0.
pub fn added_mass_star_small_asymptote(ka: f64) -> f64 {
    let l = if ka > 0.0 { ka * ka.ln() } else { 0.0 };
    0.8310 - 0.75 * l - 1.266 * ka - 1.433 * ka * ka
}

/// Large-`ka` asymptote of `A*` as printed (MODEL.md §3, "for ka > 8").
pub fn added_mass_star_large_asymptote(ka: f64) -> f64 {
    let r = 1.0 / ka;
    0.5 - 0.1875 * r - 0.44101 * r * r + 0.2608 * r * r * r
}

/// Small-`ka` asymptote of `B*` as printed (MODEL.md §3, "for ka < 0.2").
pub fn damping_star_small_asymptote(ka: f64) -> f64 {
    ka * (0.75 * PI - 5.979 * ka + 5.903 * ka * ka)
}

/// Large-`ka` asymptote of `B*` as printed (MODEL.md §3, "for ka > 5").
pub fn damping_star_large_asymptote(ka: f64) -> f64 {
    let r = 1.0 / ka;
    let r4 = r * r * r * r;
    r4 * (13.5 - 6.75 * r - 122.5 * r * r)
}

/// Clamped cubic spline through `(x_i, y_i)` with prescribed end slopes: C² inside.
struct Spline {
    x: Vec<f64>,
    y: Vec<f64>,
    /// Slopes dy/dx at the nodes.
    m: Vec<f64>,
}

impl Spline {
    /// Solve the C² conditions for the node slopes (tridiagonal, Thomas algorithm):
    /// `m_{i−1}/h_{i−1} + 2 m_i (1/h_{i−1} + 1/h_i) + m_{i+1}/h_i = 3(δ_{i−1}/h_{i−1} + δ_i/h_i)`.
    fn clamped(x: Vec<f64>, y: Vec<f64>, s0: f64, s1: f64) -> Spline {
        let n = x.len();
        let mut m = vec![0.0; n];
        m[0] = s0;
        m[n - 1] = s1;
        if n > 2 {
            let h: Vec<f64> = x.windows(2).map(|w| w[1] - w[0]).collect();
            let d: Vec<f64> = (0..n - 1).map(|i| (y[i + 1] - y[i]) / h[i]).collect();
            // Unknowns m_1 … m_{n−2}.
            let k = n - 2;
            let mut diag = vec![0.0; k];
            let mut sup = vec![0.0; k];
            let mut sub = vec![0.0; k];
            let mut rhs = vec![0.0; k];
            for j in 0..k {
                let i = j + 1;
                sub[j] = 1.0 / h[i - 1];
                diag[j] = 2.0 * (1.0 / h[i - 1] + 1.0 / h[i]);
                sup[j] = 1.0 / h[i];
                rhs[j] = 3.0 * (d[i - 1] / h[i - 1] + d[i] / h[i]);
            }
            rhs[0] -= sub[0] * s0;
            rhs[k - 1] -= sup[k - 1] * s1;
            for j in 1..k {
                let w = sub[j] / diag[j - 1];
                diag[j] -= w * sup[j - 1];
                rhs[j] -= w * rhs[j - 1];
            }
            m[k] = rhs[k - 1] / diag[k - 1];
            for j in (0..k - 1).rev() {
                m[j + 1] = (rhs[j] - sup[j] * m[j + 2]) / diag[j];
            }
        }
        Spline { x, y, m }
    }

    /// Value and derivative at `t` inside `[x_0, x_last]` (clamped to it).
    fn eval(&self, t: f64) -> (f64, f64) {
        let n = self.x.len();
        let i = self.x.partition_point(|&v| v <= t).clamp(1, n - 1) - 1;
        let h = self.x[i + 1] - self.x[i];
        let s = (t - self.x[i]) / h;
        let (y0, y1, m0, m1) = (self.y[i], self.y[i + 1], self.m[i], self.m[i + 1]);
        let s2 = s * s;
        let s3 = s2 * s;
        let v = (2.0 * s3 - 3.0 * s2 + 1.0) * y0
            + (s3 - 2.0 * s2 + s) * h * m0
            + (-2.0 * s3 + 3.0 * s2) * y1
            + (s3 - s2) * h * m1;
        let dv = ((6.0 * s2 - 6.0 * s) * (y0 - y1)) / h
            + (3.0 * s2 - 4.0 * s + 1.0) * m0
            + (3.0 * s2 - 2.0 * s) * m1;
        (v, dv)
    }
}

/// The assembled interpolant: end corrections and the interior splines.
struct Tables {
    /// Correction amplitudes `δ` of the end pieces (through the switch node).
    da_small: f64,
    da_large: f64,
    db_small: f64,
    db_large: f64,
    /// A*(u), u = ln ka, on [ln 0.05, ln 10].
    a: Spline,
    /// ln B*(u) on [ln 0.05, ln 10].
    b: Spline,
}

/// Exponents of the end corrections: one order beyond the last printed term.
const A_SMALL_POW: i32 = 2;
const A_LARGE_POW: i32 = 4;
const B_SMALL_POW: i32 = 4;
const B_LARGE_POW: i32 = 7;

fn tables() -> &'static Tables {
    static T: OnceLock<Tables> = OnceLock::new();
    T.get_or_init(|| {
        let n = TABLE_KA.len();
        let (k0, k1) = (KA_SMALL_SWITCH, KA_LARGE_SWITCH);
        let (b0, b1) = (TABLE_DAMPING_STAR[1], TABLE_DAMPING_STAR[n - 1]);
        let mut t = Tables {
            da_small: TABLE_ADDED_MASS_STAR[1] - added_mass_star_small_asymptote(k0),
            da_large: TABLE_ADDED_MASS_STAR[n - 1] - added_mass_star_large_asymptote(k1),
            db_small: b0 - damping_star_small_asymptote(k0),
            db_large: b1 - damping_star_large_asymptote(k1),
            a: Spline::clamped(vec![0.0, 1.0], vec![0.0, 0.0], 0.0, 0.0),
            b: Spline::clamped(vec![0.0, 1.0], vec![0.0, 0.0], 0.0, 0.0),
        };
        // End slopes in u = ln ka: d/du = ka d/dka, taken from the corrected asymptotes.
        let (_, da0) = a_small(&t, k0);
        let (_, da1) = a_large(&t, k1);
        let (_, db0) = b_small(&t, k0);
        let (_, db1) = b_large(&t, k1);
        t.a = Spline::clamped(
            TABLE_KA[1..].iter().map(|k| k.ln()).collect(),
            TABLE_ADDED_MASS_STAR[1..].to_vec(),
            k0 * da0,
            k1 * da1,
        );
        t.b = Spline::clamped(
            TABLE_KA[1..].iter().map(|k| k.ln()).collect(),
            TABLE_DAMPING_STAR[1..].iter().map(|b| b.ln()).collect(),
            k0 * db0 / b0,
            k1 * db1 / b1,
        );
        t
    })
}

/// Corrected small-ka A*: value and d/dka.
fn a_small(t: &Tables, ka: f64) -> (f64, f64) {
    let r = ka / KA_SMALL_SWITCH;
    let c = t.da_small * r.powi(A_SMALL_POW);
    let dc = t.da_small * A_SMALL_POW as f64 * r.powi(A_SMALL_POW - 1) / KA_SMALL_SWITCH;
    let dl = if ka > 0.0 {
        -0.75 * (ka.ln() + 1.0)
    } else {
        f64::INFINITY
    };
    (
        added_mass_star_small_asymptote(ka) + c,
        dl - 1.266 - 2.866 * ka + dc,
    )
}

/// Corrected large-ka A*: value and d/dka.
fn a_large(t: &Tables, ka: f64) -> (f64, f64) {
    let r = 1.0 / ka;
    let q = KA_LARGE_SWITCH * r;
    let c = t.da_large * q.powi(A_LARGE_POW);
    let dc = -(A_LARGE_POW as f64) * c * r;
    let d = r * r * (0.1875 + 2.0 * 0.44101 * r - 3.0 * 0.2608 * r * r);
    (added_mass_star_large_asymptote(ka) + c, d + dc)
}

/// Corrected small-ka B*: value and d/dka.
fn b_small(t: &Tables, ka: f64) -> (f64, f64) {
    let r = ka / KA_SMALL_SWITCH;
    let c = t.db_small * r.powi(B_SMALL_POW);
    let dc = t.db_small * B_SMALL_POW as f64 * r.powi(B_SMALL_POW - 1) / KA_SMALL_SWITCH;
    let d = 0.75 * PI - 2.0 * 5.979 * ka + 3.0 * 5.903 * ka * ka;
    (damping_star_small_asymptote(ka) + c, d + dc)
}

/// Corrected large-ka B*: value and d/dka.
fn b_large(t: &Tables, ka: f64) -> (f64, f64) {
    let r = 1.0 / ka;
    let q = KA_LARGE_SWITCH * r;
    let c = t.db_large * q.powi(B_LARGE_POW);
    let dc = -(B_LARGE_POW as f64) * c * r;
    let r5 = r.powi(5);
    let d = r5 * (-4.0 * 13.5 + 5.0 * 6.75 * r + 6.0 * 122.5 * r * r);
    (damping_star_large_asymptote(ka) + c, d + dc)
}

/// Dimensionless added mass `A*(ka) = A / ((2/3)πρa³)` of the heaving hemisphere in deep
/// water (3.66, Table 3.1), for any `ka ≥ 0` (`ka = +∞` gives `A*(∞) = 0.5`; negative or NaN
/// `ka` gives NaN).
///
/// # Interpolant
/// * `0.05 ≤ ka ≤ 10`: a C² cubic spline through the 25 table nodes in the variable
///   `u = ln ka`. The table is close to uniformly spaced in `ln ka` (Δu = 0.1…0.7), and the
///   function flattens to constants at both ends in `u`. The spline is clamped: its end slopes
///   are those of the end pieces below.
/// * `ka < 0.05`: the small-`ka` asymptote plus `δ·(ka/0.05)²`, with `δ = −5.7e-5` chosen so
///   that the piece passes through the table value at 0.05 (the printed formula is 5.7e-5
///   above it); the correction is one order beyond the `ka` term and keeps `A*(0) = 0.8310`
///   and the `ka ln ka` behaviour, whose `ka`-slope is unbounded at 0 (no polynomial spline
///   in `ka` could follow it).
/// * `ka > 10`: the large-`ka` asymptote plus `δ·(10/ka)⁴` (`δ = −7e-7`), through the table
///   value at 10, tending to 0.5.
///
/// Why not use the small-`ka` formula up to its stated limit 0.1? Between the nodes 0.05 and
/// 0.1 the spline lies up to 5.7e-4 below the formula, and the Kramers–Kronig relation
/// (3.26) computed from `B*` sides with the spline (the KK residual of `A` over
/// `ka ∈ [0.05, 10]` is 3.9e-4 of `A(0)` this way, 1.2e-3 with the formula on [0, 0.1]).
///
/// The result reproduces Table 3.1 exactly at every node (to round-off), and is continuous
/// with a continuous first derivative for `ka > 0` — at the switch points 0.05 and 10 by
/// construction (equal values, clamped slopes). Its `ka`-derivative grows like
/// `−0.75 ln ka` as `ka → 0`, as the physics does; `dA/dω` stays continuous and → 0.
/// The large-`ka` asymptotes are used only beyond the table, because at `5 < ka < 8` the
/// damping asymptote disagrees with the table by up to 4.9 % (module doc).
pub fn added_mass_star(ka: f64) -> f64 {
    if ka.is_nan() || ka < 0.0 {
        return f64::NAN;
    }
    if ka == f64::INFINITY {
        return ADDED_MASS_STAR_INFINITE;
    }
    let t = tables();
    if ka < KA_SMALL_SWITCH {
        a_small(t, ka).0
    } else if ka > KA_LARGE_SWITCH {
        a_large(t, ka).0
    } else {
        t.a.eval(ka.ln()).0
    }
}

/// Dimensionless radiation damping `B*(ka) = B / ((2/3)πρa³ω)` of the heaving hemisphere in
/// deep water (3.66, Table 3.1), for any `ka ≥ 0` (`B*(0) = 0`, `B*(∞) = 0`; negative or NaN
/// `ka` gives NaN).
///
/// # Interpolant
/// * `0.05 ≤ ka ≤ 10`: a C² cubic spline of `ln B*` in `u = ln ka` through the 25 table
///   nodes. Both asymptotes are straight lines in these variables (`B* ≈ 0.75π ka` and
///   `B* ≈ 13.5 ka⁻⁴`), so the spline has little curvature to resolve, and `B* = exp(…)` is
///   positive everywhere. Clamped with the end slopes of the pieces below.
/// * `ka < 0.05`: the small-`ka` asymptote plus `δ·(ka/0.05)⁴` (`δ ≈ −1e-7`), through the table
///   value at 0.05.
/// * `ka > 10`: the large-`ka` asymptote plus `δ·(10/ka)⁷` (`δ = 4.0e-5`, i.e. 3.4 % of the
///   value at ka = 10, fading like `ka⁻³` relative to the leading term), through the table
///   value at 10.
///
/// Exact at every table node, continuous with a continuous first derivative everywhere
/// (including at the switch points 0.05 and 10), C² between them.
pub fn damping_star(ka: f64) -> f64 {
    if ka.is_nan() || ka < 0.0 {
        return f64::NAN;
    }
    if ka == f64::INFINITY {
        return 0.0;
    }
    let t = tables();
    if ka < KA_SMALL_SWITCH {
        b_small(t, ka).0
    } else if ka > KA_LARGE_SWITCH {
        b_large(t, ka).0
    } else {
        t.b.eval(ka.ln()).0.exp()
    }
}

/// `B*(ka)/ka`, finite at `ka = 0` where it tends to `0.75π` (used for the excitation).
fn damping_star_over_ka(ka: f64) -> f64 {
    if ka < KA_SMALL_SWITCH {
        let t = tables();
        let r = ka / KA_SMALL_SWITCH;
        0.75 * PI - 5.979 * ka
            + 5.903 * ka * ka
            + t.db_small * r.powi(B_SMALL_POW - 1) / KA_SMALL_SWITCH
    } else {
        damping_star(ka) / ka
    }
}

/// The heaving hemisphere of radius `a` floating with its centre on the still water line in
/// deep water (MODEL.md §3, Fig. 3.7), as a one-DOF heave [`Hydrodynamics`] model.
///
/// * `A(ω) = A*(ka) (2/3)πρa³`, `B(ω) = B*(ka) (2/3)πρa³ ω`, `ka = ω²a/g` (3.66);
/// * `A(∞) = 0.5 (2/3)πρa³`; mass `m = ρ (2/3)πa³` (freely floating: mass = displaced mass);
/// * hydrostatic stiffness `ρ g π a²` (3.9, `S_cs = πa²`);
/// * excitation per unit amplitude from the Haskind relation in deep water (3.40, MODEL.md §2),
///   `|Γ|² = 2ρg³B/ω³`, with **zero phase** (real and positive: in phase with the wave
///   elevation at the origin, the body's centre). Haskind gives only the modulus; zero phase
///   is exact in the long-wave limit, where the excitation is the hydrostatic (Froude–Krylov)
///   force `ρ g S_cs η` — indeed `|Γ| → ρ g π a²` as `ω → 0` here. At finite frequency the
///   true phase of the hemisphere's force differs; for one body this changes no amplitude,
///   power or capture width, only the phase of the response relative to the wave.
///
/// Heading-independent (axisymmetric). Frequencies are used as `|ω|` (the coefficients are
/// even in ω, `B ≥ 0`); a NaN frequency gives NaN.
#[derive(Clone, Debug, PartialEq)]
pub struct Hemisphere {
    radius: f64,
    density: f64,
    gravity: f64,
    dofs: Vec<Dof>,
    bodies: Vec<BodyInfo>,
}

impl Hemisphere {
    /// A hemisphere of radius `radius` \[m\] in water of density `density` [kg/m³] under
    /// gravity `gravity` [m/s²]; each must be finite and > 0.
    pub fn new(radius: f64, density: f64, gravity: f64) -> Result<Self, HydroError> {
        for (field, v, unit) in [
            ("radius", radius, "m"),
            ("density", density, "kg/m^3"),
            ("gravity", gravity, "m/s^2"),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(HydroError::out_of_range(
                    field,
                    v,
                    &format!("a finite number > 0 {unit}"),
                ));
            }
        }
        let volume = 2.0 / 3.0 * PI * radius.powi(3);
        let body = BodyInfo {
            name: "hemisphere".into(),
            volume: Some(volume),
            centre_of_gravity: None,
            // Centroid of a hemisphere: 3a/8 below the flat face.
            centre_of_buoyancy: Some([0.0, 0.0, -3.0 * radius / 8.0]),
            reference_point: [0.0, 0.0, 0.0],
        };
        Ok(Hemisphere {
            radius,
            density,
            gravity,
            dofs: vec![Dof::heave()],
            bodies: vec![body],
        })
    }

    /// Radius `a` \[m\].
    pub fn radius(&self) -> f64 {
        self.radius
    }

    /// Dimensionless frequency `ka = ω² a / g` in deep water (MODEL.md §3).
    pub fn ka(&self, omega: f64) -> f64 {
        omega * omega * self.radius / self.gravity
    }

    /// Angular frequency `ω = √(ka g / a)` [rad/s] for a given `ka ≥ 0` (NaN if negative).
    pub fn omega_from_ka(&self, ka: f64) -> f64 {
        (ka * self.gravity / self.radius).sqrt()
    }

    /// Angular frequency [rad/s] for a dimensionless period `T* = T √(g/a)` (MODEL.md §3):
    /// `ω = 2π/T = (2π/T*) √(g/a)`, so that `ka = (2π/T*)²`. Meant for `T* > 0`; other
    /// values give a non-physical (negative, infinite or NaN) result, never a panic.
    pub fn omega_from_t_star(&self, t_star: f64) -> f64 {
        2.0 * PI / t_star * (self.gravity / self.radius).sqrt()
    }

    /// Scale of the dimensionless PTO damping (3.67): `C* = C / (ρ a^{5/2} g^{1/2})`; returns
    /// `ρ a^{5/2} g^{1/2}` [kg/s].
    pub fn c_star_scale(&self) -> f64 {
        self.density * self.radius.powf(2.5) * self.gravity.sqrt()
    }

    /// Body mass `m = ρ (2/3)π a³` \[kg\], also the scale of `A*` and `B*/ω` (3.66).
    ///
    /// Note: this inherent method shadows [`Hydrodynamics::mass`] (the `1 × 1` matrix) in
    /// method-call syntax on a `Hemisphere`; call `Hydrodynamics::mass(&h)` for the matrix.
    pub fn mass(&self) -> f64 {
        self.density * 2.0 / 3.0 * PI * self.radius.powi(3)
    }

    /// Hydrostatic heave stiffness `ρ g S_cs = ρ g π a²` [N/m] (3.9).
    pub fn stiffness(&self) -> f64 {
        self.density * self.gravity * PI * self.radius * self.radius
    }

    /// Water-plane area `S_cs = π a²` \[m²\].
    pub fn waterplane_area(&self) -> f64 {
        PI * self.radius * self.radius
    }

    /// Heave added mass `A(ω) = A*(ka)·(2/3)πρa³` \[kg\] (3.66).
    pub fn added_mass_heave(&self, omega: f64) -> f64 {
        added_mass_star(self.ka(omega)) * self.mass()
    }

    /// Heave radiation damping `B(ω) = B*(ka)·(2/3)πρa³·|ω|` [kg/s] (3.66).
    pub fn damping_heave(&self, omega: f64) -> f64 {
        damping_star(self.ka(omega)) * self.mass() * omega.abs()
    }

    /// Modulus of the heave excitation per unit amplitude [N/m], from Haskind in deep water
    /// (3.40): `|Γ| = √(2ρg³B/ω³) = ρ g a² √((4π/3) B*(ka)/ka)`, which tends to `ρ g π a²` as
    /// `ω → 0`.
    pub fn excitation_heave(&self, omega: f64) -> f64 {
        let ka = self.ka(omega);
        let r = damping_star_over_ka(ka);
        self.density * self.gravity * self.radius * self.radius * (4.0 * PI / 3.0 * r).sqrt()
    }
}

impl Hydrodynamics for Hemisphere {
    fn dofs(&self) -> &[Dof] {
        &self.dofs
    }
    fn bodies(&self) -> &[BodyInfo] {
        &self.bodies
    }
    fn density(&self) -> f64 {
        self.density
    }
    fn gravity(&self) -> f64 {
        self.gravity
    }
    fn depth(&self) -> Depth {
        Depth::Infinite
    }
    fn omega_range(&self) -> (f64, f64) {
        (0.0, f64::INFINITY)
    }
    fn added_mass(&self, omega: f64) -> DMatrix<f64> {
        DMatrix::from_element(1, 1, self.added_mass_heave(omega))
    }
    fn radiation_damping(&self, omega: f64) -> DMatrix<f64> {
        DMatrix::from_element(1, 1, self.damping_heave(omega))
    }
    fn added_mass_infinite(&self) -> Option<DMatrix<f64>> {
        Some(DMatrix::from_element(
            1,
            1,
            ADDED_MASS_STAR_INFINITE * Hemisphere::mass(self),
        ))
    }
    /// Heading-independent, zero phase (see the type's doc).
    fn excitation(&self, omega: f64, _heading: f64) -> DVector<Complex64> {
        DVector::from_element(1, Complex64::new(self.excitation_heave(omega), 0.0))
    }
    fn hydrostatic_stiffness(&self) -> DMatrix<f64> {
        DMatrix::from_element(1, 1, self.stiffness())
    }
    fn mass(&self) -> DMatrix<f64> {
        DMatrix::from_element(1, 1, Hemisphere::mass(self))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spline_reproduces_cubic() {
        let x: Vec<f64> = vec![0.0, 0.3, 1.0, 1.5, 2.7, 3.0];
        let f = |t: f64| 1.0 - 2.0 * t + 0.5 * t * t - 0.2 * t * t * t;
        let df = |t: f64| -2.0 + t - 0.6 * t * t;
        let s = Spline::clamped(
            x.clone(),
            x.iter().map(|&t| f(t)).collect(),
            df(0.0),
            df(3.0),
        );
        for i in 0..=60 {
            let t = 3.0 * i as f64 / 60.0;
            let (v, d) = s.eval(t);
            assert!((v - f(t)).abs() < 1e-12, "{t}: {v} vs {}", f(t));
            assert!((d - df(t)).abs() < 1e-11);
        }
    }
}
