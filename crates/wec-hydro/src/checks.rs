//! Identity checks of hydrodynamic coefficients (MODEL.md §2, §6; the chapter's (3.24)–(3.27)
//! and (3.39)–(3.40)), usable on any [`Hydrodynamics`] model — the analytic hemisphere, a
//! [`HydroData`] table read from a file, or the output of the project's BEM solver.
//!
//! * **Haskind** (3.39)–(3.40): the radiation damping follows from the excitation,
//!   `B_jj = ωk/(4πρg²D(kh)) ∫_{−π}^{π} |Γ_j(β)|² dβ`, for an axisymmetric heaving body
//!   `B = ωk|Γ|²/(2ρg²D(kh))`: [`haskind_damping_from_excitation`],
//!   [`haskind_damping_from_headings`], [`haskind_excitation_from_damping`], and the report
//!   [`haskind_check`].
//! * **Kramers–Kronig** (3.26)–(3.27): causality links `A` and `B`,
//!   `A(ω) − A(∞) = (2/π) ⨍₀^∞ B(y)/(y² − ω²) dy` and
//!   `B(ω) = −(2/π) ⨍₀^∞ y² (A(y) − A(∞))/(y² − ω²) dy`: [`kramers_kronig_added_mass`],
//!   [`kramers_kronig_damping`].
//! * **Reciprocity** `A_ij = A_ji`, `B_ij = B_ji` (3.72–3.73): [`symmetry_check`]; and
//!   **passivity** `B_jj ≥ 0`, `B ⪰ 0`: [`damping_positivity_check`].
//!
//! Every check validates its inputs and returns a [`HydroError`] naming the bad argument.

use std::f64::consts::PI;

use nalgebra::DMatrix;
use wec_waves::dispersion::{depth_factor, validate_depth, wavenumber};
use wec_waves::Depth;

use crate::data::HydroData;
use crate::dof::{Dof, Mode};
use crate::error::{require_positive, HydroError};
use crate::model::Hydrodynamics;

fn check_depth(depth: Depth) -> Result<Depth, HydroError> {
    validate_depth(depth).map_err(|_| {
        HydroError::out_of_range(
            "depth",
            format!("{depth:?}"),
            "Depth::Infinite or Depth::Finite(h) with h > 0 m",
        )
    })
}

fn require_non_negative(field: &str, v: f64) -> Result<f64, HydroError> {
    Ok(wec_waves::range::non_negative(field, v)?)
}

/// `ωk / (2ρg²D(kh))` [1/(kg·s)…]: the factor of the axisymmetric Haskind relation (3.40).
fn haskind_factor(omega: f64, density: f64, gravity: f64, depth: Depth) -> Result<f64, HydroError> {
    require_positive("omega", omega)?;
    require_positive("density", density)?;
    require_positive("gravity", gravity)?;
    let depth = check_depth(depth)?;
    let k = wavenumber(omega, depth, gravity);
    let d = depth_factor(k, depth);
    Ok(omega * k / (2.0 * density * gravity * gravity * d))
}

/// Radiation damping [kg/s] of an axisymmetric heaving body from the modulus of its
/// excitation per unit amplitude `|Γ|` [N/m], by the Haskind relation (3.40, MODEL.md §2):
/// `B = ωk|Γ|² / (2ρg²D(kh))`, `k` from the dispersion relation and `D(kh)` the depth factor
/// (`D = 1`, `k = ω²/g` in deep water, giving `B = ω³|Γ|²/(2ρg³)`).
///
/// `omega` [rad/s], `density` [kg/m³] and `gravity` [m/s²] must be finite and > 0,
/// `excitation_abs` finite and ≥ 0, a finite depth > 0 m.
pub fn haskind_damping_from_excitation(
    omega: f64,
    excitation_abs: f64,
    density: f64,
    gravity: f64,
    depth: Depth,
) -> Result<f64, HydroError> {
    let f = haskind_factor(omega, density, gravity, depth)?;
    let e = require_non_negative("excitation_abs", excitation_abs)?;
    Ok(f * e * e)
}

/// Inverse of [`haskind_damping_from_excitation`]: `|Γ| = √(2ρg²D(kh) B / (ωk))` [N/m] for
/// an axisymmetric heaving body of radiation damping `damping` [kg/s] (finite, ≥ 0).
pub fn haskind_excitation_from_damping(
    omega: f64,
    damping: f64,
    density: f64,
    gravity: f64,
    depth: Depth,
) -> Result<f64, HydroError> {
    let f = haskind_factor(omega, density, gravity, depth)?;
    let b = require_non_negative("damping", damping)?;
    Ok((b / f).sqrt())
}

/// `∫_{−π}^{π} f(β) dβ` from samples `values[i] = f(headings[i])` of a 2π-periodic function
/// \[rad\]: the headings are reduced modulo 2π and sorted, and the periodic trapezoidal rule
/// is applied (node weight = half the sum of the gaps to its neighbours, wrapping round).
/// On equally spaced headings this is exact for trigonometric polynomials of degree < N, so
/// spectrally accurate for smooth `|Γ(β)|²`. One heading gives `2π f(β₀)` (an
/// axisymmetric, heading-independent quantity).
///
/// Errors: empty or mismatched inputs, non-finite values, or two headings equal modulo 2π.
pub fn heading_integral(headings: &[f64], values: &[f64]) -> Result<f64, HydroError> {
    let w = heading_weights(headings)?;
    if values.len() != headings.len() {
        return Err(HydroError::Invalid(format!(
            "{} headings but {} values",
            headings.len(),
            values.len()
        )));
    }
    if let Some(i) = values.iter().position(|v| !v.is_finite()) {
        return Err(HydroError::out_of_range(
            &format!("values[{i}]"),
            values[i],
            "a finite number",
        ));
    }
    Ok(w.iter().zip(values).map(|(a, b)| a * b).sum())
}

/// Periodic-trapezoid weights of [`heading_integral`], in the order of `headings`.
fn heading_weights(headings: &[f64]) -> Result<Vec<f64>, HydroError> {
    let n = headings.len();
    if n == 0 {
        return Err(HydroError::out_of_range(
            "headings",
            "[]",
            "at least one heading",
        ));
    }
    if let Some(i) = headings.iter().position(|h| !h.is_finite()) {
        return Err(HydroError::out_of_range(
            &format!("headings[{i}]"),
            headings[i],
            "a finite angle in rad",
        ));
    }
    let tau = 2.0 * PI;
    let mut idx: Vec<(f64, usize)> = headings
        .iter()
        .enumerate()
        .map(|(i, &h)| (h.rem_euclid(tau), i))
        .collect();
    idx.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut w = vec![0.0; n];
    if n == 1 {
        w[0] = tau;
        return Ok(w);
    }
    for k in 0..n {
        let prev = if k == 0 {
            idx[n - 1].0 - tau
        } else {
            idx[k - 1].0
        };
        let next = if k == n - 1 {
            idx[0].0 + tau
        } else {
            idx[k + 1].0
        };
        let (gl, gr) = (idx[k].0 - prev, next - idx[k].0);
        if gl <= 1e-12 || gr <= 1e-12 {
            return Err(HydroError::Invalid(format!(
                "headings[{}] = {} repeats another heading modulo 2π",
                idx[k].1, headings[idx[k].1]
            )));
        }
        w[idx[k].1] = 0.5 * (gl + gr);
    }
    Ok(w)
}

/// Radiation damping [kg/s, kg·m²/s, …] of any DOF from its excitation moduli at several
/// headings, by the general Haskind relation (3.39, MODEL.md §2):
/// `B_jj = ωk / (4πρg²D(kh)) ∫_{−π}^{π} |Γ_j(β)|² dβ`, the integral by [`heading_integral`]
/// (the headings must cover the whole circle; see [`HeadingCoverage`] for symmetric bodies).
pub fn haskind_damping_from_headings(
    omega: f64,
    headings: &[f64],
    excitation_abs: &[f64],
    density: f64,
    gravity: f64,
    depth: Depth,
) -> Result<f64, HydroError> {
    let f = haskind_factor(omega, density, gravity, depth)?;
    let sq: Vec<f64> = excitation_abs.iter().map(|e| e * e).collect();
    Ok(f / (2.0 * PI) * heading_integral(headings, &sq)?)
}

/// Which headings of a model's excitation represent `∫_{−π}^{π} |Γ_j(β)|² dβ` in
/// [`haskind_check`].
#[derive(Clone, Debug, PartialEq)]
pub enum HeadingCoverage {
    /// All bodies axisymmetric about the `z` axis (reference points on it): one heading
    /// `β₀` suffices. `|Γ|` is heading-independent in heave (and yaw, where it vanishes),
    /// `∝ |cos β|` in surge and pitch, `∝ |sin β|` in sway and roll, so the integral is
    /// `2π|Γ(β₀)|²`, `π|Γ(β₀)|²/cos²β₀` or `π|Γ(β₀)|²/sin²β₀`; a DOF whose factor vanishes at
    /// `β₀` (e.g. sway at β₀ = 0) is skipped. Heave gives (3.40).
    Axisymmetric {
        /// The heading β₀ \[rad\] at which the excitation is read.
        heading: f64,
    },
    /// Headings \[rad\] covering the whole circle (3.39).
    FullCircle(Vec<f64>),
    /// Bodies symmetric about the `x–z` plane: headings in `[0, π]` \[rad\] are mirrored to
    /// `−β` (`|Γ_j(−β)| = |Γ_j(β)|` for every mode), then integrated over the circle.
    MirrorXz(Vec<f64>),
}

impl HeadingCoverage {
    /// The natural choice for tabulated data: one stored heading ⇒ axisymmetric; headings
    /// all in `[0, π]` ⇒ mirrored; otherwise the full circle.
    pub fn from_data(data: &HydroData) -> HeadingCoverage {
        let h = &data.headings;
        if h.len() == 1 {
            HeadingCoverage::Axisymmetric { heading: h[0] }
        } else if h.iter().all(|&b| (-1e-9..=PI + 1e-9).contains(&b)) {
            HeadingCoverage::MirrorXz(h.clone())
        } else {
            HeadingCoverage::FullCircle(h.clone())
        }
    }
}

/// Result of [`haskind_check`]: per checked DOF and frequency, the model's `B_jj` and the
/// Haskind value from its excitation.
#[derive(Clone, Debug, PartialEq)]
pub struct HaskindReport {
    /// Frequencies [rad/s].
    pub omega: Vec<f64>,
    /// The DOFs checked (all, except those [`HeadingCoverage::Axisymmetric`] must skip).
    pub dof: Vec<Dof>,
    /// The model's damping `B_jj(ω)`: `damping[d][i]` for `dof[d]`, `omega[i]`.
    pub damping: Vec<Vec<f64>>,
    /// The Haskind damping (3.39)/(3.40) from the model's excitation, same layout.
    pub haskind_damping: Vec<Vec<f64>>,
    /// `(B_Haskind − B) / scale_d`, where `scale_d = max_ω max(|B|, |B_Haskind|)` for that
    /// DOF (relative to the DOF's peak rather than the local value, which → 0 at both ends
    /// of the frequency range); 0 where both vanish.
    pub residual: Vec<Vec<f64>>,
    /// `max |residual|`.
    pub worst: f64,
}

/// Validate a frequency list against a model's range.
fn check_omegas(model: &dyn Hydrodynamics, omega: &[f64]) -> Result<(), HydroError> {
    if omega.is_empty() {
        return Err(HydroError::out_of_range(
            "omega",
            "[]",
            "at least one frequency",
        ));
    }
    let (lo, hi) = model.omega_range();
    for (i, &w) in omega.iter().enumerate() {
        if !(w.is_finite() && w > 0.0 && w >= lo && w <= hi) {
            return Err(HydroError::out_of_range(
                &format!("omega[{i}]"),
                w,
                &format!("a finite frequency > 0 rad/s inside the model's range [{lo}, {hi}]"),
            ));
        }
    }
    Ok(())
}

/// Haskind check (3.39)–(3.40) of every DOF of `model` at the frequencies `omega` [rad/s]:
/// compares `B_jj(ω)` with `ωk/(4πρg²D) ∫|Γ_j(β)|² dβ` from the model's own excitation, the
/// heading integral as chosen by `coverage`. Uses the model's density, gravity and depth.
///
/// The relation holds exactly for exact coefficients; for a BEM result it measures the
/// consistency of the radiation and diffraction solutions (typically 1e-3…1e-2).
pub fn haskind_check(
    model: &dyn Hydrodynamics,
    omega: &[f64],
    coverage: &HeadingCoverage,
) -> Result<HaskindReport, HydroError> {
    check_omegas(model, omega)?;
    let (rho, g, depth) = (model.density(), model.gravity(), model.depth());
    let dofs = model.dofs().to_vec();
    // Headings and weights of the integral ∫|Γ|² dβ, with per-DOF factors for the
    // axisymmetric case.
    let (headings, weights): (Vec<f64>, Vec<f64>) = match coverage {
        HeadingCoverage::Axisymmetric { heading } => {
            if !heading.is_finite() {
                return Err(HydroError::out_of_range(
                    "heading",
                    heading,
                    "a finite angle in rad",
                ));
            }
            (vec![*heading], vec![1.0])
        }
        HeadingCoverage::FullCircle(h) => (h.clone(), heading_weights(h)?),
        HeadingCoverage::MirrorXz(h) => {
            let mut all = h.clone();
            for &b in h {
                let r = b.rem_euclid(2.0 * PI);
                if r > 1e-9 && (r - PI).abs() > 1e-9 && (r - 2.0 * PI).abs() > 1e-9 {
                    all.push(-b);
                }
            }
            let w = heading_weights(&all)?;
            (all, w)
        }
    };
    // Per-DOF factor turning Σ w |Γ(β)|² into ∫|Γ|² dβ (1 except for the axisymmetric case).
    let dof_factor = |d: Dof| -> Option<f64> {
        match coverage {
            HeadingCoverage::Axisymmetric { heading } => {
                let (s, c) = heading.sin_cos();
                match d.mode {
                    Mode::Heave | Mode::Yaw => Some(2.0 * PI),
                    Mode::Surge | Mode::Pitch if c * c > 1e-6 => Some(PI / (c * c)),
                    Mode::Sway | Mode::Roll if s * s > 1e-6 => Some(PI / (s * s)),
                    _ => None,
                }
            }
            _ => Some(1.0),
        }
    };
    let checked: Vec<(usize, Dof, f64)> = dofs
        .iter()
        .enumerate()
        .filter_map(|(i, &d)| dof_factor(d).map(|f| (i, d, f)))
        .collect();
    let nd = checked.len();
    let mut damping = vec![Vec::with_capacity(omega.len()); nd];
    let mut haskind = vec![Vec::with_capacity(omega.len()); nd];
    for &w in omega {
        let f = haskind_factor(w, rho, g, depth)? / (2.0 * PI);
        let b = model.radiation_damping(w);
        let ex: Vec<_> = headings.iter().map(|&h| model.excitation(w, h)).collect();
        for (d, &(i, _, factor)) in checked.iter().enumerate() {
            let integral: f64 = ex
                .iter()
                .zip(&weights)
                .map(|(e, wt)| wt * e[i].norm_sqr())
                .sum::<f64>()
                * factor;
            damping[d].push(b[(i, i)]);
            haskind[d].push(f * integral);
        }
    }
    let mut residual = Vec::with_capacity(nd);
    let mut worst = 0.0f64;
    for d in 0..nd {
        let scale = damping[d]
            .iter()
            .chain(&haskind[d])
            .fold(0.0f64, |m, v| m.max(v.abs()));
        let r: Vec<f64> = damping[d]
            .iter()
            .zip(&haskind[d])
            .map(|(b, h)| if scale > 0.0 { (h - b) / scale } else { 0.0 })
            .collect();
        worst = r.iter().fold(worst, |m, v| m.max(v.abs()));
        residual.push(r);
    }
    Ok(HaskindReport {
        omega: omega.to_vec(),
        dof: checked.iter().map(|c| c.1).collect(),
        damping,
        haskind_damping: haskind,
        residual,
        worst,
    })
}

// ---------------------------------------------------------------------------------------
// Kramers–Kronig
// ---------------------------------------------------------------------------------------

/// Gauss–Legendre nodes and weights on `[−1, 1]` (Newton iteration on the roots of `P_n`).
fn gauss_legendre(n: usize) -> (Vec<f64>, Vec<f64>) {
    let mut x = vec![0.0; n];
    let mut w = vec![0.0; n];
    for i in 0..n.div_ceil(2) {
        let mut z = (PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
        let mut dp = 1.0;
        for _ in 0..100 {
            let (mut p0, mut p1) = (1.0, z);
            for k in 2..=n {
                let p2 = ((2 * k - 1) as f64 * z * p1 - (k - 1) as f64 * p0) / k as f64;
                p0 = p1;
                p1 = p2;
            }
            dp = n as f64 * (z * p1 - p0) / (z * z - 1.0);
            let dz = p1 / dp;
            z -= dz;
            if dz.abs() < 1e-16 {
                break;
            }
        }
        x[i] = -z;
        x[n - 1 - i] = z;
        w[i] = 2.0 / ((1.0 - z * z) * dp * dp);
        w[n - 1 - i] = w[i];
    }
    (x, w)
}

/// Quadrature settings of the Kramers–Kronig integrals.
#[derive(Clone, Debug, PartialEq)]
pub struct KramersKronigOptions {
    /// Gauss–Legendre points per panel (2…64).
    pub gauss_points: usize,
    /// Geometric panels per decade of frequency (1…1000).
    pub panels_per_decade: usize,
    /// Extra panel breakpoints [rad/s], e.g. the nodes of tabulated data, where the
    /// interpolant's second derivative jumps.
    pub breakpoints: Vec<f64>,
}

impl Default for KramersKronigOptions {
    /// 8 points per panel, 32 panels per decade, no extra breakpoints: quadrature error
    /// below 1e-7 relative on the hemisphere (tested by refinement).
    fn default() -> Self {
        KramersKronigOptions {
            gauss_points: 8,
            panels_per_decade: 32,
            breakpoints: Vec::new(),
        }
    }
}

/// Result of a Kramers–Kronig check: the model's coefficient and its reconstruction from
/// the other one, at each frequency.
#[derive(Clone, Debug, PartialEq)]
pub struct KramersKronigReport {
    /// Frequencies [rad/s].
    pub omega: Vec<f64>,
    /// DOFs, in matrix order.
    pub dofs: Vec<Dof>,
    /// The model's coefficient at `omega` (`A` for [`kramers_kronig_added_mass`], `B` for
    /// [`kramers_kronig_damping`]).
    pub data: Vec<DMatrix<f64>>,
    /// Its Kramers–Kronig reconstruction (3.26)–(3.27).
    pub reconstructed: Vec<DMatrix<f64>>,
    /// `A(∞)` used.
    pub added_mass_infinite: DMatrix<f64>,
    /// True when the model gave no `A(∞)` and it was estimated as the mean over `omega` of
    /// `A(ω) − (2/π)⨍B/(y²−ω²)` (least squares); the residual then excludes a constant.
    pub infinite_estimated: bool,
    /// `max |reconstructed − data|_ij / √(S_ii S_jj)` with `S_ii = max_ω |data_ii|`.
    pub worst_relative_to_max: f64,
    /// `max |reconstructed − data|_ij / √(R_ii R_jj)` with `R_ii` the range
    /// `max_ω data_ii − min_ω data_ii` over the checked frequencies.
    pub worst_relative_to_range: f64,
}

impl KramersKronigReport {
    /// `reconstructed − data` at frequency index `i`.
    pub fn residual(&self, i: usize) -> DMatrix<f64> {
        &self.reconstructed[i] - &self.data[i]
    }
}

/// Which function is integrated: `B(y)` or `y²(A(y) − A∞)`.
enum Integrand<'a> {
    Damping,
    AddedMass(&'a DMatrix<f64>),
}

/// The integrand extended to all `y ≥ 0` beyond the model's frequency range (tail models
/// documented at [`kramers_kronig_added_mass`] and [`kramers_kronig_damping`]).
struct Extended<'a> {
    model: &'a dyn Hydrodynamics,
    kind: Integrand<'a>,
    lo: f64,
    hi: f64,
    /// Power-law exponent per entry of the damping above `hi`.
    high_exp: Vec<f64>,
    n: usize,
}

impl Extended<'_> {
    fn raw(&self, y: f64) -> Vec<f64> {
        match self.kind {
            Integrand::Damping => self.model.radiation_damping(y).as_slice().to_vec(),
            Integrand::AddedMass(ainf) => {
                let a = self.model.added_mass(y) - ainf;
                a.iter().map(|v| v * y * y).collect()
            }
        }
    }

    fn eval(&self, y: f64) -> Vec<f64> {
        if y >= self.lo && y <= self.hi {
            return self.raw(y);
        }
        match self.kind {
            Integrand::Damping => {
                if y < self.lo {
                    // Linear ramp from B(lo) down to B(0) = 0.
                    self.raw(self.lo).iter().map(|b| b * y / self.lo).collect()
                } else {
                    self.raw(self.hi)
                        .iter()
                        .zip(&self.high_exp)
                        .map(|(b, q)| b * (self.hi / y).powf(*q))
                        .collect()
                }
            }
            Integrand::AddedMass(_) => {
                if y < self.lo {
                    // A held at A(lo): f = y² (A(lo) − A∞).
                    let r = (y / self.lo).powi(2);
                    self.raw(self.lo).iter().map(|v| v * r).collect()
                } else {
                    // A − A∞ ∝ y⁻² ⇒ f constant.
                    self.raw(self.hi)
                }
            }
        }
    }
}

/// Build the extension; the damping's high-frequency exponent per entry is the log–log
/// slope between `0.9 hi` and `hi`, clamped to [2, 12], or 4 where the two values do not
/// have the same sign.
fn extended<'a>(model: &'a dyn Hydrodynamics, kind: Integrand<'a>) -> Extended<'a> {
    let (lo, hi) = model.omega_range();
    let n = model.n_dofs();
    let mut high_exp = vec![4.0; n * n];
    if hi.is_finite() {
        if let Integrand::Damping = kind {
            let h0 = (0.9 * hi).max(lo);
            if h0 < hi {
                let (b0, b1) = (model.radiation_damping(h0), model.radiation_damping(hi));
                for (k, e) in high_exp.iter_mut().enumerate() {
                    let (p, q) = (b0.as_slice()[k], b1.as_slice()[k]);
                    if p * q > 0.0 {
                        *e = (-(q / p).ln() / (hi / h0).ln()).clamp(2.0, 12.0);
                    }
                }
            }
        }
    }
    Extended {
        model,
        kind,
        lo,
        hi,
        high_exp,
        n,
    }
}

/// `PV ∫₀^∞ f(y)/(y² − ω²) dy` for each target ω, entry-wise for a matrix-valued `f`.
///
/// Quadrature: the singularity is subtracted on `[0, Y]`,
/// `⨍₀^Y f/(y²−ω²) = ∫₀^Y (f(y) − f(ω))/(y²−ω²) dy + f(ω) ln((Y−ω)/(Y+ω))/(2ω)`,
/// whose integrand is regular at `y = ω`; it is integrated by Gauss–Legendre on geometric
/// panels from `ω_min/16` to `Y = 16 ω_max` (plus `[0, ω_min/16]`, the model's range ends and
/// the extra breakpoints), the panel holding ω split there. Beyond `Y`, `y = Y/t` maps
/// `[Y, ∞)` to `t ∈ (0, 1]`, integrated on 5 geometric panels (no singularity there).
fn pv_integrals(
    f: &Extended,
    targets: &[f64],
    opts: &KramersKronigOptions,
) -> Result<Vec<Vec<f64>>, HydroError> {
    if !(2..=64).contains(&opts.gauss_points) {
        return Err(HydroError::out_of_range(
            "gauss_points",
            opts.gauss_points,
            "2..=64",
        ));
    }
    if !(1..=1000).contains(&opts.panels_per_decade) {
        return Err(HydroError::out_of_range(
            "panels_per_decade",
            opts.panels_per_decade,
            "1..=1000",
        ));
    }
    if let Some(i) = opts.breakpoints.iter().position(|b| !b.is_finite()) {
        return Err(HydroError::out_of_range(
            &format!("breakpoints[{i}]"),
            opts.breakpoints[i],
            "a finite frequency in rad/s",
        ));
    }
    let (gx, gw) = gauss_legendre(opts.gauss_points);
    let tmin = targets.iter().cloned().fold(f64::INFINITY, f64::min);
    let tmax = targets.iter().cloned().fold(0.0, f64::max);
    let (ya, yb) = (tmin / 16.0, 16.0 * tmax);
    let m = (opts.panels_per_decade as f64 * (yb / ya).log10()).ceil() as usize;
    let mut br: Vec<f64> = (0..=m)
        .map(|i| ya * (yb / ya).powf(i as f64 / m as f64))
        .collect();
    br.push(0.0);
    for &b in opts.breakpoints.iter().chain([f.lo, f.hi].iter()) {
        if b > 0.0 && b < yb {
            br.push(b);
        }
    }
    br.sort_by(|a, b| a.total_cmp(b));
    br.dedup_by(|a, b| (*a - *b).abs() <= 1e-12 * b.abs().max(1e-300));
    let y_end = *br.last().unwrap_or(&yb);
    let nn = f.n * f.n;

    // Fixed nodes on [0, Y], with cached f.
    struct Node {
        y: f64,
        w: f64,
        panel: usize,
        f: Vec<f64>,
    }
    let mut nodes = Vec::new();
    for p in 0..br.len() - 1 {
        let (a, b) = (br[p], br[p + 1]);
        for (x, w) in gx.iter().zip(&gw) {
            let y = 0.5 * (a + b) + 0.5 * (b - a) * x;
            nodes.push(Node {
                y,
                w: 0.5 * (b - a) * w,
                panel: p,
                f: f.eval(y),
            });
        }
    }
    // Tail nodes y = Y/t on t-panels [1/32, 1/16], …, [1/2, 1] and [0, 1/32].
    let tb = [0.0, 1.0 / 32.0, 1.0 / 16.0, 1.0 / 8.0, 0.25, 0.5, 1.0];
    let mut tail = Vec::new();
    for p in 0..tb.len() - 1 {
        let (a, b) = (tb[p], tb[p + 1]);
        for (x, w) in gx.iter().zip(&gw) {
            let t = 0.5 * (a + b) + 0.5 * (b - a) * x;
            tail.push((t, 0.5 * (b - a) * w, f.eval(y_end / t)));
        }
    }

    let mut out = Vec::with_capacity(targets.len());
    for &w in targets {
        let fw = f.eval(w);
        let w2 = w * w;
        let mut sum = vec![0.0; nn];
        // The panel strictly containing ω (if any) is replaced by its two halves.
        let split = (0..br.len() - 1).find(|&p| br[p] < w && w < br[p + 1]);
        for nd in nodes.iter().filter(|nd| Some(nd.panel) != split) {
            let c = nd.w / (nd.y * nd.y - w2);
            for k in 0..nn {
                sum[k] += c * (nd.f[k] - fw[k]);
            }
        }
        if let Some(p) = split {
            for (a, b) in [(br[p], w), (w, br[p + 1])] {
                for (x, gwi) in gx.iter().zip(&gw) {
                    let y = 0.5 * (a + b) + 0.5 * (b - a) * x;
                    let fy = f.eval(y);
                    let c = 0.5 * (b - a) * gwi / (y * y - w2);
                    for k in 0..nn {
                        sum[k] += c * (fy[k] - fw[k]);
                    }
                }
            }
        }
        let log = ((y_end - w) / (y_end + w)).ln() / (2.0 * w);
        for k in 0..nn {
            sum[k] += fw[k] * log;
        }
        for (t, wt, ft) in &tail {
            let c = wt * y_end / (y_end * y_end - w2 * t * t);
            for k in 0..nn {
                sum[k] += c * ft[k];
            }
        }
        out.push(sum);
    }
    Ok(out)
}

fn to_matrix(n: usize, v: &[f64]) -> DMatrix<f64> {
    DMatrix::from_column_slice(n, n, v)
}

/// Worst residuals relative to the per-entry max and range scales (see the report fields).
fn worst_residuals(data: &[DMatrix<f64>], rec: &[DMatrix<f64>]) -> (f64, f64) {
    let n = data[0].nrows();
    let mut smax = vec![0.0f64; n];
    let mut vmin = vec![f64::INFINITY; n];
    let mut vmax = vec![f64::NEG_INFINITY; n];
    for d in data {
        for i in 0..n {
            let v = d[(i, i)];
            smax[i] = smax[i].max(v.abs());
            vmin[i] = vmin[i].min(v);
            vmax[i] = vmax[i].max(v);
        }
    }
    let range: Vec<f64> = (0..n).map(|i| vmax[i] - vmin[i]).collect();
    let (mut wm, mut wr) = (0.0f64, 0.0f64);
    for (d, r) in data.iter().zip(rec) {
        for i in 0..n {
            for j in 0..n {
                let e = (r[(i, j)] - d[(i, j)]).abs();
                let sm = (smax[i] * smax[j]).sqrt();
                let sr = (range[i] * range[j]).sqrt();
                if sm > 0.0 {
                    wm = wm.max(e / sm);
                }
                if sr > 0.0 {
                    wr = wr.max(e / sr);
                }
            }
        }
    }
    (wm, wr)
}

/// Kramers–Kronig reconstruction of the added mass from the damping (3.26, MODEL.md §2):
/// `A(ω) = A(∞) + (2/π) ⨍₀^∞ B(y)/(y² − ω²) dy`, entry-wise, at the frequencies `omega`
/// [rad/s] (inside the model's range), compared with the model's `A(ω)`.
///
/// Principal value by singularity subtraction and panel Gauss–Legendre (see
/// [`KramersKronigOptions`]; quadrature error ≪ 1e-6 relative with the defaults).
/// Outside a finite frequency range `[ω_lo, ω_hi]` (tabulated data) `B` is extended by a
/// linear ramp `B(ω_lo)·y/ω_lo` to `B(0) = 0` and by a power law `B(ω_hi)(ω_hi/y)^q`, `q`
/// the local log–log slope at `ω_hi` clamped to [2, 12] (4 where undefined); the tails' share
/// is small when the data cover the peak of `B`. If the model has no `A(∞)`, it is estimated
/// (see [`KramersKronigReport::infinite_estimated`]).
pub fn kramers_kronig_added_mass(
    model: &dyn Hydrodynamics,
    omega: &[f64],
    opts: &KramersKronigOptions,
) -> Result<KramersKronigReport, HydroError> {
    check_omegas(model, omega)?;
    let n = model.n_dofs();
    let ext = extended(model, Integrand::Damping);
    let integrals = pv_integrals(&ext, omega, opts)?;
    let data: Vec<DMatrix<f64>> = omega.iter().map(|&w| model.added_mass(w)).collect();
    let kk: Vec<DMatrix<f64>> = integrals
        .iter()
        .map(|v| to_matrix(n, v) * (2.0 / PI))
        .collect();
    let (ainf, estimated) = match model.added_mass_infinite() {
        Some(a) if a.nrows() == n && a.ncols() == n => (a, false),
        _ => {
            let mut s = DMatrix::zeros(n, n);
            for (d, k) in data.iter().zip(&kk) {
                s += d - k;
            }
            (s / omega.len() as f64, true)
        }
    };
    let reconstructed: Vec<DMatrix<f64>> = kk.iter().map(|k| k + &ainf).collect();
    let (wm, wr) = worst_residuals(&data, &reconstructed);
    Ok(KramersKronigReport {
        omega: omega.to_vec(),
        dofs: model.dofs().to_vec(),
        data,
        reconstructed,
        added_mass_infinite: ainf,
        infinite_estimated: estimated,
        worst_relative_to_max: wm,
        worst_relative_to_range: wr,
    })
}

/// Kramers–Kronig reconstruction of the damping from the added mass (3.27, MODEL.md §2):
/// `B(ω) = −(2/π) ⨍₀^∞ y² (A(y) − A(∞)) / (y² − ω²) dy` — the companion of (3.26), derived
/// from the causality of `B + iω(A − A(∞)) = ∫₀^∞ g_r(s) e^{−iωs} ds` (3.47); the integral
/// converges because `A − A(∞) = O(y⁻²)`.
///
/// Same quadrature as [`kramers_kronig_added_mass`]. Needs `A(∞)`: the model's, or else the
/// estimate of [`kramers_kronig_added_mass`] (flagged). Outside a finite range `A` is held at
/// `A(ω_lo)` below and continued as `A(∞) + (A(ω_hi) − A(∞))(ω_hi/y)²` above.
pub fn kramers_kronig_damping(
    model: &dyn Hydrodynamics,
    omega: &[f64],
    opts: &KramersKronigOptions,
) -> Result<KramersKronigReport, HydroError> {
    check_omegas(model, omega)?;
    let n = model.n_dofs();
    let (ainf, estimated) = match model.added_mass_infinite() {
        Some(a) if a.nrows() == n && a.ncols() == n => (a, false),
        _ => (
            kramers_kronig_added_mass(model, omega, opts)?.added_mass_infinite,
            true,
        ),
    };
    let ext = extended(model, Integrand::AddedMass(&ainf));
    let integrals = pv_integrals(&ext, omega, opts)?;
    let data: Vec<DMatrix<f64>> = omega.iter().map(|&w| model.radiation_damping(w)).collect();
    let reconstructed: Vec<DMatrix<f64>> = integrals
        .iter()
        .map(|v| to_matrix(n, v) * (-2.0 / PI))
        .collect();
    let (wm, wr) = worst_residuals(&data, &reconstructed);
    Ok(KramersKronigReport {
        omega: omega.to_vec(),
        dofs: model.dofs().to_vec(),
        data,
        reconstructed,
        added_mass_infinite: ainf,
        infinite_estimated: estimated,
        worst_relative_to_max: wm,
        worst_relative_to_range: wr,
    })
}

// ---------------------------------------------------------------------------------------
// Reciprocity and passivity
// ---------------------------------------------------------------------------------------

/// Where the worst value of a check occurred.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Location {
    /// Frequency [rad/s].
    pub omega: f64,
    /// Row DOF.
    pub row: Dof,
    /// Column DOF.
    pub col: Dof,
}

/// Result of [`symmetry_check`].
#[derive(Clone, Debug, PartialEq)]
pub struct SymmetryReport {
    /// `max |A_ij − A_ji| / √(S_ii S_jj)`, `S_ii = max_ω |A_ii|` (also over `A(∞)`).
    pub worst_added_mass: f64,
    /// The same for `B`.
    pub worst_damping: f64,
    /// `max(worst_added_mass, worst_damping)`.
    pub worst: f64,
    /// Where `worst` occurred (`None` for a single DOF or a perfectly symmetric model).
    pub at: Option<Location>,
}

/// Reciprocity check `A_ij = A_ji`, `B_ij = B_ji` (3.72–3.73, MODEL.md §6) at the
/// frequencies `omega` [rad/s]: the worst relative asymmetry, each entry scaled by the
/// geometric mean of the two diagonal magnitudes (dimensionally consistent across
/// translations and rotations).
pub fn symmetry_check(
    model: &dyn Hydrodynamics,
    omega: &[f64],
) -> Result<SymmetryReport, HydroError> {
    check_omegas(model, omega)?;
    let n = model.n_dofs();
    let dofs = model.dofs().to_vec();
    let a: Vec<DMatrix<f64>> = omega.iter().map(|&w| model.added_mass(w)).collect();
    let b: Vec<DMatrix<f64>> = omega.iter().map(|&w| model.radiation_damping(w)).collect();
    let ainf = model.added_mass_infinite();
    let mut at = None;
    let mut worst = 0.0f64;
    let mut check = |ms: &[DMatrix<f64>], ws: &[f64]| -> f64 {
        let mut s = vec![0.0f64; n];
        for m in ms {
            for (i, si) in s.iter_mut().enumerate() {
                *si = si.max(m[(i, i)].abs());
            }
        }
        let mut wq = 0.0f64;
        for (m, &w) in ms.iter().zip(ws) {
            for i in 0..n {
                for j in i + 1..n {
                    let e = (m[(i, j)] - m[(j, i)]).abs();
                    let sc = (s[i] * s[j]).sqrt();
                    let r = if sc > 0.0 {
                        e / sc
                    } else if e > 0.0 {
                        f64::INFINITY
                    } else {
                        0.0
                    };
                    if r > wq {
                        wq = r;
                    }
                    if r > worst {
                        worst = r;
                        at = Some(Location {
                            omega: w,
                            row: dofs[i],
                            col: dofs[j],
                        });
                    }
                }
            }
        }
        wq
    };
    let mut a_all = a.clone();
    let mut w_all = omega.to_vec();
    if let Some(m) = ainf.filter(|m| m.nrows() == n && m.ncols() == n) {
        a_all.push(m);
        w_all.push(f64::INFINITY);
    }
    let worst_added_mass = check(&a_all, &w_all);
    let worst_damping = check(&b, omega);
    Ok(SymmetryReport {
        worst_added_mass,
        worst_damping,
        worst,
        at,
    })
}

/// A negative diagonal damping found by [`damping_positivity_check`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PositivityViolation {
    /// Frequency [rad/s].
    pub omega: f64,
    /// The DOF.
    pub dof: Dof,
    /// `B_jj(ω)` [kg/s, …], below `−tolerance · max_ω |B_jj|`.
    pub value: f64,
}

/// A DOF's damping peak below this fraction of the largest peak of its kind is negligible
/// ([`damping_positivity_check`]).
pub const NEGLIGIBLE_DAMPING: f64 = 1e-6;

/// Result of [`damping_positivity_check`].
#[derive(Clone, Debug, PartialEq)]
pub struct PositivityReport {
    /// `min_{ω, j} B_jj(ω) / max_ω |B_jj|` (≥ 0 for passive data; 0 where a DOF has no
    /// damping at all).
    pub min_diagonal_relative: f64,
    /// `min_ω λ_min(B_sym(ω)) / max_{ω,j} |B_jj|`, `B_sym = (B + Bᵀ)/2`: radiated power
    /// `½ω² Uᴴ B U ≥ 0` for every motion requires `B ⪰ 0` (MODEL.md §2, (3.30)).
    pub min_eigenvalue_relative: f64,
    /// Diagonal entries below `−tolerance` of their DOF's peak.
    pub violations: Vec<PositivityViolation>,
}

/// Passivity check of the damping at `omega` [rad/s]: every `B_jj ≥ 0` (3.17, MODEL.md §2)
/// within `tolerance` (relative to the DOF's peak `max_ω |B_jj|`, finite and ≥ 0), and the
/// smallest eigenvalue of the symmetric part of `B`.
///
/// A DOF whose peak is below [`NEGLIGIBLE_DAMPING`] of the largest peak of its kind
/// (translations or rotations) radiates nothing to speak of (the yaw of an axisymmetric
/// spar: BEM noise of 10⁻¹¹ either sign); its reference is that floor instead, so its noise
/// is not read as a sign error.
pub fn damping_positivity_check(
    model: &dyn Hydrodynamics,
    omega: &[f64],
    tolerance: f64,
) -> Result<PositivityReport, HydroError> {
    check_omegas(model, omega)?;
    let tol = require_non_negative("tolerance", tolerance)?;
    let n = model.n_dofs();
    let dofs = model.dofs().to_vec();
    let b: Vec<DMatrix<f64>> = omega.iter().map(|&w| model.radiation_damping(w)).collect();
    let mut s = vec![0.0f64; n];
    for m in &b {
        for (i, si) in s.iter_mut().enumerate() {
            *si = si.max(m[(i, i)].abs());
        }
    }
    let smax = s.iter().cloned().fold(0.0, f64::max);
    // The floor of negligible damping, per kind.
    let kind_max = |rot: bool| -> f64 {
        (0..n)
            .filter(|&i| dofs[i].mode.is_rotation() == rot)
            .map(|i| s[i])
            .fold(0.0, f64::max)
    };
    let (tmax, rmax) = (kind_max(false), kind_max(true));
    let reference: Vec<f64> = (0..n)
        .map(|i| {
            let k = if dofs[i].mode.is_rotation() {
                rmax
            } else {
                tmax
            };
            s[i].max(NEGLIGIBLE_DAMPING * k)
        })
        .collect();
    let mut min_diag = f64::INFINITY;
    let mut min_eig = f64::INFINITY;
    let mut violations = Vec::new();
    for (m, &w) in b.iter().zip(omega) {
        for i in 0..n {
            let r = if s[i] > 0.0 { m[(i, i)] / s[i] } else { 0.0 };
            min_diag = min_diag.min(r);
            if m[(i, i)] < -tol * reference[i] {
                violations.push(PositivityViolation {
                    omega: w,
                    dof: dofs[i],
                    value: m[(i, i)],
                });
            }
        }
        let sym = (m + m.transpose()) * 0.5;
        let lmin = sym.symmetric_eigenvalues().min();
        min_eig = min_eig.min(if smax > 0.0 { lmin / smax } else { 0.0 });
    }
    Ok(PositivityReport {
        min_diagonal_relative: min_diag,
        min_eigenvalue_relative: min_eig,
        violations,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gauss_legendre_integrates_polynomials_exactly() {
        for n in [2, 3, 8, 13] {
            let (x, w) = gauss_legendre(n);
            for p in 0..2 * n {
                let q: f64 = x.iter().zip(&w).map(|(x, w)| w * x.powi(p as i32)).sum();
                let exact = if p % 2 == 1 {
                    0.0
                } else {
                    2.0 / (p as f64 + 1.0)
                };
                assert!((q - exact).abs() < 1e-14, "n={n} p={p}: {q} vs {exact}");
            }
        }
    }

    #[test]
    fn periodic_trapezoid_is_exact_for_trigonometric_polynomials() {
        let h: Vec<f64> = (0..12).map(|i| -PI + PI * i as f64 / 6.0).collect();
        let v: Vec<f64> = h
            .iter()
            .map(|b| 1.0 + b.cos().powi(2) + (3.0 * b).sin())
            .collect();
        let q = heading_integral(&h, &v).unwrap();
        assert!((q - 3.0 * PI).abs() < 1e-13, "{q}");
        assert!(heading_integral(&[0.0, 2.0 * PI], &[1.0, 1.0]).is_err());
        assert!(heading_integral(&[], &[]).is_err());
    }
}
