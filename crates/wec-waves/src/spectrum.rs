//! Wave variance-density spectra `S(ω)` [m²·s/rad] and sea-state statistics
//! (MODEL.md §1; the chapter's (3.57)–(3.58) and section 3.7.2).
//!
//! Moments `m_n = ∫ ωⁿ S(ω) dω` give `Hs = 4√m0`, the energy period `Te = 2π m₋₁/m0` and the
//! power per metre of crest `ρ g ∫ c_g S dω` (deep water `ρ g² m₋₁ / 2`).
//!
//! All integrals use [`crate::quadrature::integrate_half_line`]: adaptive Gauss–Kronrod 7/15
//! in `ln ω` with the tail `[50 rad/s, ∞)` mapped by `ω = 50/t` (so an `ω⁻⁵` tail is a smooth
//! `t³`), to a relative tolerance of [`MOMENT_REL_TOL`].

use std::f64::consts::{PI, TAU};
use std::io::BufRead;
use std::path::Path;

use crate::dispersion::group_velocity;
use crate::error::{require_positive, WavesError};
use crate::quadrature::integrate_half_line;
use crate::Depth;

/// Relative tolerance of the spectral quadratures (moments, power, JONSWAP normalisation).
pub const MOMENT_REL_TOL: f64 = 1e-12;

/// A one-sided wave variance-density spectrum in angular frequency.
pub trait Spectrum: Send + Sync {
    /// Variance density `S(ω)` [m²·s/rad] at angular frequency `ω` [rad/s]; 0 for `ω ≤ 0`.
    fn density(&self, omega: f64) -> f64;

    /// One-line human-readable description (type and parameters with units).
    fn describe(&self) -> String;

    /// Interval `[ω_lo, ω_hi]` [rad/s] outside which the density is exactly zero
    /// (default `[0, ∞)`). Integrals are clipped to it.
    fn support(&self) -> (f64, f64) {
        (0.0, f64::INFINITY)
    }

    /// Frequencies [rad/s] where the density has kinks (e.g. table nodes, the JONSWAP peak);
    /// quadrature panels are aligned with them. Default: none.
    fn breakpoints(&self) -> Vec<f64> {
        Vec::new()
    }
}

impl<T: Spectrum + ?Sized> Spectrum for Box<T> {
    fn density(&self, omega: f64) -> f64 {
        (**self).density(omega)
    }
    fn describe(&self) -> String {
        (**self).describe()
    }
    fn support(&self) -> (f64, f64) {
        (**self).support()
    }
    fn breakpoints(&self) -> Vec<f64> {
        (**self).breakpoints()
    }
}

impl<T: Spectrum + ?Sized> Spectrum for std::sync::Arc<T> {
    fn density(&self, omega: f64) -> f64 {
        (**self).density(omega)
    }
    fn describe(&self) -> String {
        (**self).describe()
    }
    fn support(&self) -> (f64, f64) {
        (**self).support()
    }
    fn breakpoints(&self) -> Vec<f64> {
        (**self).breakpoints()
    }
}

// ---------------------------------------------------------------------------------------------
// Pierson–Moskowitz, chapter form
// ---------------------------------------------------------------------------------------------

/// Coefficient 262.6 of the chapter's Pierson–Moskowitz form (3.58 of 3.7.2).
pub const PM_ALPHA: f64 = 262.6;
/// Coefficient 1052 of the chapter's Pierson–Moskowitz form (3.58 of 3.7.2).
pub const PM_BETA: f64 = 1052.0;

/// Pierson–Moskowitz spectrum in the chapter's form (MODEL.md §1, section 3.7.2, eq. (3.58)
/// there): `S(ω) = 262.6 Hs² Te⁻⁴ ω⁻⁵ exp(−1052 Te⁻⁴ ω⁻⁴)`.
///
/// Analytically `m0 = 262.6 Hs² / (4·1052)` and `m₋₁ = (262.6/4) Hs² Te 1052^{-5/4} Γ(5/4)`,
/// so this form gives back `4√m0 = 0.999239 Hs` (0.076 % low: 262.6 is not the exact
/// `1051.97/4 = 262.99`) and `2π m₋₁/m0 = 0.999993 Te` (1052 is `(2πΓ(5/4))⁴ = 1051.97`
/// rounded). The peak is at `ω_p = (0.8·1052)^{1/4} / Te = 5.3861/Te`, i.e. `Tp = 1.16655 Te`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PiersonMoskowitz {
    /// Nominal significant wave height `Hs` [m].
    pub hs: f64,
    /// Nominal energy period `Te` [s].
    pub te: f64,
}

impl PiersonMoskowitz {
    /// Validated constructor: `hs` and `te` finite and > 0.
    pub fn new(hs: f64, te: f64) -> Result<Self, WavesError> {
        require_positive("hs", hs, "m")?;
        require_positive("te", te, "s")?;
        Ok(Self { hs, te })
    }

    /// Exact peak frequency `ω_p = (4·1052/5)^{1/4} / Te` [rad/s] of this form.
    pub fn peak_omega(&self) -> f64 {
        (0.8 * PM_BETA).powf(0.25) / self.te
    }
}

impl Spectrum for PiersonMoskowitz {
    fn density(&self, omega: f64) -> f64 {
        if omega <= 0.0 || omega.is_nan() {
            return 0.0;
        }
        let te4 = self.te.powi(4);
        let w4 = omega.powi(4);
        PM_ALPHA * self.hs * self.hs / (te4 * w4 * omega) * (-PM_BETA / (te4 * w4)).exp()
    }
    fn describe(&self) -> String {
        format!(
            "Pierson-Moskowitz (chapter form 262.6 Hs^2 Te^-4 w^-5 exp(-1052 Te^-4 w^-4)): Hs = {} m, Te = {} s",
            self.hs, self.te
        )
    }
}

// ---------------------------------------------------------------------------------------------
// Bretschneider
// ---------------------------------------------------------------------------------------------

/// Bretschneider (two-parameter Pierson–Moskowitz) spectrum in `Hs`, `Tp`:
/// `S(ω) = (5/16) Hs² ω_p⁴ ω⁻⁵ exp(−(5/4)(ω_p/ω)⁴)`, `ω_p = 2π/Tp`.
///
/// Exactly `4√m0 = Hs`; `Te = Γ(5/4)(4/5)^{1/4} Tp = 0.857223 Tp`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bretschneider {
    /// Significant wave height `Hs` [m].
    pub hs: f64,
    /// Peak period `Tp` [s].
    pub tp: f64,
}

impl Bretschneider {
    /// Validated constructor: `hs` and `tp` finite and > 0.
    pub fn new(hs: f64, tp: f64) -> Result<Self, WavesError> {
        require_positive("hs", hs, "m")?;
        require_positive("tp", tp, "s")?;
        Ok(Self { hs, tp })
    }

    /// Peak frequency `ω_p = 2π/Tp` [rad/s].
    pub fn peak_omega(&self) -> f64 {
        TAU / self.tp
    }
}

/// `(5/16) Hs² ω_p⁴ ω⁻⁵ exp(−(5/4)(ω_p/ω)⁴)`, 0 for `ω ≤ 0`.
fn bretschneider_density(hs: f64, wp: f64, omega: f64) -> f64 {
    if omega <= 0.0 || omega.is_nan() {
        return 0.0;
    }
    let r4 = (wp / omega).powi(4);
    5.0 / 16.0 * hs * hs * r4 / omega * (-1.25 * r4).exp()
}

impl Spectrum for Bretschneider {
    fn density(&self, omega: f64) -> f64 {
        bretschneider_density(self.hs, self.peak_omega(), omega)
    }
    fn describe(&self) -> String {
        format!("Bretschneider: Hs = {} m, Tp = {} s", self.hs, self.tp)
    }
}

// ---------------------------------------------------------------------------------------------
// JONSWAP
// ---------------------------------------------------------------------------------------------

/// JONSWAP spectrum: the Bretschneider shape times the peak enhancement
/// `γ^r`, `r = exp(−(ω − ω_p)² / (2 σ² ω_p²))`, `σ = σ_a` for `ω ≤ ω_p`, `σ_b` above,
/// scaled by a constant `C` computed numerically at construction so that `4√m0 = Hs`
/// exactly (to the quadrature tolerance [`MOMENT_REL_TOL`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Jonswap {
    hs: f64,
    tp: f64,
    gamma: f64,
    sigma_a: f64,
    sigma_b: f64,
    norm: f64,
}

impl Jonswap {
    /// Default peak enhancement factor γ = 3.3.
    pub const DEFAULT_GAMMA: f64 = 3.3;
    /// Default width below the peak σ_a = 0.07.
    pub const DEFAULT_SIGMA_A: f64 = 0.07;
    /// Default width above the peak σ_b = 0.09.
    pub const DEFAULT_SIGMA_B: f64 = 0.09;

    /// Validated constructor: `hs` [m], `tp` [s] finite and > 0; `gamma` in [1, 50];
    /// `sigma_a`, `sigma_b` in (0, 1].
    pub fn new(
        hs: f64,
        tp: f64,
        gamma: f64,
        sigma_a: f64,
        sigma_b: f64,
    ) -> Result<Self, WavesError> {
        require_positive("hs", hs, "m")?;
        require_positive("tp", tp, "s")?;
        if !(gamma.is_finite() && (1.0..=50.0).contains(&gamma)) {
            return Err(WavesError::invalid("gamma", gamma, "in [1, 50]"));
        }
        for (name, s) in [("sigma_a", sigma_a), ("sigma_b", sigma_b)] {
            if !(s.is_finite() && s > 0.0 && s <= 1.0) {
                return Err(WavesError::invalid(name, s, "in (0, 1]"));
            }
        }
        let mut j = Self {
            hs,
            tp,
            gamma,
            sigma_a,
            sigma_b,
            norm: 1.0,
        };
        let m0 = spectral_moment(&j, 0, 0.0, f64::INFINITY);
        j.norm = hs * hs / (16.0 * m0);
        Ok(j)
    }

    /// JONSWAP with the default shape γ = 3.3, σ_a = 0.07, σ_b = 0.09.
    pub fn standard(hs: f64, tp: f64) -> Result<Self, WavesError> {
        Self::new(
            hs,
            tp,
            Self::DEFAULT_GAMMA,
            Self::DEFAULT_SIGMA_A,
            Self::DEFAULT_SIGMA_B,
        )
    }

    /// JONSWAP with the given γ and the default widths.
    pub fn with_gamma(hs: f64, tp: f64, gamma: f64) -> Result<Self, WavesError> {
        Self::new(hs, tp, gamma, Self::DEFAULT_SIGMA_A, Self::DEFAULT_SIGMA_B)
    }

    /// Significant wave height `Hs` [m].
    pub fn hs(&self) -> f64 {
        self.hs
    }
    /// Peak period `Tp` [s].
    pub fn tp(&self) -> f64 {
        self.tp
    }
    /// Peak enhancement factor γ [-].
    pub fn gamma(&self) -> f64 {
        self.gamma
    }
    /// Relative peak width below the peak σ_a [-].
    pub fn sigma_a(&self) -> f64 {
        self.sigma_a
    }
    /// Relative peak width above the peak σ_b [-].
    pub fn sigma_b(&self) -> f64 {
        self.sigma_b
    }
    /// Normalisation constant `C` [-] multiplying the Bretschneider shape (≈ 1 − 0.287 ln γ,
    /// the approximation of Goda/DNV).
    pub fn normalisation(&self) -> f64 {
        self.norm
    }
    /// Peak frequency `ω_p = 2π/Tp` [rad/s].
    pub fn peak_omega(&self) -> f64 {
        TAU / self.tp
    }
}

impl Spectrum for Jonswap {
    fn density(&self, omega: f64) -> f64 {
        if omega <= 0.0 || omega.is_nan() {
            return 0.0;
        }
        let wp = self.peak_omega();
        let sigma = if omega <= wp {
            self.sigma_a
        } else {
            self.sigma_b
        };
        let d = (omega - wp) / (sigma * wp);
        let r = (-0.5 * d * d).exp();
        self.norm * bretschneider_density(self.hs, wp, omega) * self.gamma.powf(r)
    }
    fn describe(&self) -> String {
        format!(
            "JONSWAP: Hs = {} m, Tp = {} s, gamma = {}, sigma_a = {}, sigma_b = {}",
            self.hs, self.tp, self.gamma, self.sigma_a, self.sigma_b
        )
    }
    fn breakpoints(&self) -> Vec<f64> {
        // σ changes at the peak: the second derivative jumps there.
        vec![self.peak_omega()]
    }
}

// ---------------------------------------------------------------------------------------------
// Tabulated
// ---------------------------------------------------------------------------------------------

/// A spectrum given by `(ω_i, S_i)` nodes, linearly interpolated, zero outside `[ω_0, ω_N]`.
#[derive(Clone, Debug, PartialEq)]
pub struct Tabulated {
    omega: Vec<f64>,
    density: Vec<f64>,
}

impl Tabulated {
    /// Validated constructor: at least 2 nodes, equal lengths, `ω` finite, ≥ 0 and strictly
    /// increasing [rad/s], `S` finite and ≥ 0 [m²·s/rad].
    pub fn new(omega: Vec<f64>, density: Vec<f64>) -> Result<Self, WavesError> {
        if omega.len() != density.len() {
            return Err(WavesError::InvalidTable(format!(
                "{} frequencies but {} densities",
                omega.len(),
                density.len()
            )));
        }
        if omega.len() < 2 {
            return Err(WavesError::InvalidTable(format!(
                "{} node(s); at least 2 are needed",
                omega.len()
            )));
        }
        for (i, (&w, &s)) in omega.iter().zip(&density).enumerate() {
            if !(w.is_finite() && w >= 0.0) {
                return Err(WavesError::invalid(
                    format!("omega[{i}]"),
                    w,
                    "finite and >= 0 rad/s",
                ));
            }
            if i > 0 && w <= omega[i - 1] {
                return Err(WavesError::invalid(
                    format!("omega[{i}]"),
                    w,
                    format!(
                        "> omega[{}] = {} (strictly increasing)",
                        i - 1,
                        omega[i - 1]
                    ),
                ));
            }
            if !(s.is_finite() && s >= 0.0) {
                return Err(WavesError::invalid(
                    format!("density[{i}]"),
                    s,
                    "finite and >= 0 m^2 s/rad",
                ));
            }
        }
        Ok(Self { omega, density })
    }

    /// Builds from `(ω, S)` pairs (same rules as [`Tabulated::new`]).
    pub fn from_pairs(pairs: &[(f64, f64)]) -> Result<Self, WavesError> {
        Self::new(
            pairs.iter().map(|p| p.0).collect(),
            pairs.iter().map(|p| p.1).collect(),
        )
    }

    /// Samples another spectrum at the given frequencies.
    pub fn sample(spectrum: &dyn Spectrum, omega: &[f64]) -> Result<Self, WavesError> {
        Self::new(
            omega.to_vec(),
            omega.iter().map(|&w| spectrum.density(w)).collect(),
        )
    }

    /// Parses a two-column text table `omega [rad/s], S [m^2 s/rad]`.
    ///
    /// Columns are separated by a comma, semicolon, tab or spaces. Empty lines and text after
    /// `#` are ignored; one header line (a first data line whose fields are not numbers) is
    /// allowed. Errors name the 1-based line number.
    pub fn from_csv_reader<R: std::io::Read>(reader: R) -> Result<Self, WavesError> {
        let reader = std::io::BufReader::new(reader);
        let mut omega = Vec::new();
        let mut density = Vec::new();
        let mut seen_first = false;
        for (idx, line) in reader.lines().enumerate() {
            let lineno = idx + 1;
            let line = line.map_err(|e| WavesError::Io {
                what: format!("line {lineno}"),
                source: e,
            })?;
            let content = line.split('#').next().unwrap_or("").trim();
            let content = content.trim_start_matches('\u{feff}');
            if content.is_empty() {
                continue;
            }
            let fields: Vec<&str> = content
                .split([',', ';', '\t', ' '])
                .map(str::trim)
                .filter(|f| !f.is_empty())
                .collect();
            let first_data_line = !seen_first;
            seen_first = true;
            let parsed: Vec<Result<f64, _>> = fields.iter().map(|f| f.parse::<f64>()).collect();
            if first_data_line && parsed.iter().all(|p| p.is_err()) {
                continue; // header
            }
            if fields.len() != 2 {
                return Err(WavesError::Csv {
                    line: lineno,
                    message: format!("expected 2 columns (omega, S), found {}", fields.len()),
                });
            }
            let mut vals = [0.0; 2];
            for (c, (p, f)) in parsed.iter().zip(&fields).enumerate() {
                let name = if c == 0 { "omega" } else { "S" };
                match p {
                    Ok(v) if v.is_finite() => vals[c] = *v,
                    _ => {
                        return Err(WavesError::Csv {
                            line: lineno,
                            message: format!(
                                "column {} ({name}): '{f}' is not a finite number",
                                c + 1
                            ),
                        })
                    }
                }
            }
            let [w, s] = vals;
            if w < 0.0 {
                return Err(WavesError::Csv {
                    line: lineno,
                    message: format!("omega = {w} must be >= 0 rad/s"),
                });
            }
            if let Some(&prev) = omega.last() {
                if w <= prev {
                    return Err(WavesError::Csv {
                        line: lineno,
                        message: format!(
                            "omega = {w} must be > previous omega = {prev} (strictly increasing)"
                        ),
                    });
                }
            }
            if s < 0.0 {
                return Err(WavesError::Csv {
                    line: lineno,
                    message: format!("S = {s} must be >= 0 m^2 s/rad"),
                });
            }
            omega.push(w);
            density.push(s);
        }
        Self::new(omega, density)
    }

    /// Reads [`Tabulated::from_csv_reader`] from a file (bounded by [`crate::files::read_text`]).
    pub fn from_csv_path(path: impl AsRef<Path>) -> Result<Self, WavesError> {
        let path = path.as_ref();
        let text = crate::files::read_text(path).map_err(|e| WavesError::Io {
            what: path.display().to_string(),
            source: e,
        })?;
        Self::from_csv_reader(text.as_bytes())
    }

    /// Node frequencies [rad/s].
    pub fn omega(&self) -> &[f64] {
        &self.omega
    }
    /// Node densities [m²·s/rad].
    pub fn densities(&self) -> &[f64] {
        &self.density
    }
}

impl Spectrum for Tabulated {
    fn density(&self, omega: f64) -> f64 {
        let w = &self.omega;
        let n = w.len();
        if omega.is_nan() || omega < w[0] || omega > w[n - 1] {
            return 0.0;
        }
        // First node strictly above omega (index ≥ 1 unless omega == w[0]).
        let j = w.partition_point(|&x| x <= omega);
        if j == 0 {
            return self.density[0];
        }
        if j >= n {
            return self.density[n - 1];
        }
        let (w0, w1) = (w[j - 1], w[j]);
        let (s0, s1) = (self.density[j - 1], self.density[j]);
        let t = (omega - w0) / (w1 - w0);
        s0 + t * (s1 - s0)
    }
    fn describe(&self) -> String {
        format!(
            "tabulated: {} nodes, omega {} .. {} rad/s",
            self.omega.len(),
            self.omega[0],
            self.omega[self.omega.len() - 1]
        )
    }
    fn support(&self) -> (f64, f64) {
        (self.omega[0], self.omega[self.omega.len() - 1])
    }
    fn breakpoints(&self) -> Vec<f64> {
        self.omega.clone()
    }
}

// ---------------------------------------------------------------------------------------------
// Moments and statistics
// ---------------------------------------------------------------------------------------------

/// `∫ w(ω) S(ω) dω` over `[omega_min, omega_max]` ∩ support, `0 ≤ omega_min ≤ omega_max ≤ ∞`,
/// by adaptive Gauss–Kronrod (see the module doc) to relative tolerance [`MOMENT_REL_TOL`].
///
/// Returns `NaN` for NaN limits, `omega_min < 0` or `omega_min > omega_max`.
pub fn spectral_integral(
    s: &dyn Spectrum,
    weight: &dyn Fn(f64) -> f64,
    omega_min: f64,
    omega_max: f64,
) -> f64 {
    if omega_min.is_nan() || omega_max.is_nan() || omega_min < 0.0 || omega_min > omega_max {
        return f64::NAN;
    }
    let (lo, hi) = s.support();
    let a = omega_min.max(lo);
    let b = omega_max.min(hi);
    if a >= b {
        return 0.0;
    }
    let f = |w: f64| weight(w) * s.density(w);
    integrate_half_line(&f, a, b, &s.breakpoints(), MOMENT_REL_TOL, 0.0).value
}

/// Spectral moment `m_n = ∫ ωⁿ S(ω) dω` [m²·(rad/s)ⁿ] over `[omega_min, omega_max]` [rad/s]
/// (use `0.0, f64::INFINITY` for the whole spectrum; MODEL.md §1).
///
/// Quadrature: adaptive Gauss–Kronrod 7/15 in `ln ω`, tail mapped to `(0, 1]`, relative
/// tolerance [`MOMENT_REL_TOL`]. Moments that diverge (e.g. `m4` of an `ω⁻⁵` tail to ∞) return
/// a large, meaningless number: give a finite `omega_max` for those. `NaN` for invalid limits.
pub fn spectral_moment(s: &dyn Spectrum, n: i32, omega_min: f64, omega_max: f64) -> f64 {
    spectral_integral(s, &|w: f64| w.powi(n), omega_min, omega_max)
}

/// Validating form of [`spectral_moment`]: `omega_min` finite and ≥ 0, `omega_max` >
/// `omega_min` (may be ∞).
pub fn try_spectral_moment(
    s: &dyn Spectrum,
    n: i32,
    omega_min: f64,
    omega_max: f64,
) -> Result<f64, WavesError> {
    if !(omega_min.is_finite() && omega_min >= 0.0) {
        return Err(WavesError::invalid(
            "omega_min",
            omega_min,
            "finite and >= 0 rad/s",
        ));
    }
    if omega_max.is_nan() || omega_max <= omega_min {
        return Err(WavesError::invalid(
            "omega_max",
            omega_max,
            format!("> omega_min = {omega_min} rad/s"),
        ));
    }
    Ok(spectral_moment(s, n, omega_min, omega_max))
}

/// Significant wave height `Hs = 4 √m0` [m] over the whole spectrum (MODEL.md §1).
pub fn significant_wave_height(s: &dyn Spectrum) -> f64 {
    4.0 * spectral_moment(s, 0, 0.0, f64::INFINITY).sqrt()
}

/// Energy period `Te = 2π m₋₁ / m0` [s] over the whole spectrum (MODEL.md §1).
pub fn energy_period(s: &dyn Spectrum) -> f64 {
    let m0 = spectral_moment(s, 0, 0.0, f64::INFINITY);
    let m_1 = spectral_moment(s, -1, 0.0, f64::INFINITY);
    TAU * m_1 / m0
}

/// Peak period `Tp = 2π / ω_p` [s], `ω_p = argmax S` found numerically: a scan of 4000
/// log-spaced points (plus the breakpoints) over the support (an unbounded support is
/// searched in [0.001, 100] rad/s), refined by golden-section search to ~1e-10 relative.
/// `NaN` if the spectrum is zero everywhere on the search range.
pub fn peak_period(s: &dyn Spectrum) -> f64 {
    TAU / peak_omega(s)
}

/// Peak frequency `ω_p = argmax S(ω)` [rad/s] (see [`peak_period`] for the method).
pub fn peak_omega(s: &dyn Spectrum) -> f64 {
    let (lo, hi) = s.support();
    let lo = if lo > 0.0 { lo } else { 1e-3 };
    let hi = if hi.is_finite() { hi } else { 100.0 };
    if hi.is_nan() || hi <= lo {
        return f64::NAN;
    }
    let n = 4000;
    let mut grid: Vec<f64> = (0..=n)
        .map(|i| lo * (hi / lo).powf(i as f64 / n as f64))
        .collect();
    grid.extend(s.breakpoints().into_iter().filter(|&w| w >= lo && w <= hi));
    grid.sort_by(|a, b| a.total_cmp(b));
    grid.dedup();
    let (imax, smax) = grid
        .iter()
        .enumerate()
        .map(|(i, &w)| (i, s.density(w)))
        .fold(
            (0, f64::NEG_INFINITY),
            |acc, x| if x.1 > acc.1 { x } else { acc },
        );
    if smax.is_nan() || smax <= 0.0 {
        return f64::NAN;
    }
    let mut a = grid[imax.saturating_sub(1)];
    let mut b = grid[(imax + 1).min(grid.len() - 1)];
    // Golden-section search for the maximum in [a, b].
    let r = 0.5 * (5f64.sqrt() - 1.0);
    let mut c = b - r * (b - a);
    let mut d = a + r * (b - a);
    let (mut fc, mut fd) = (s.density(c), s.density(d));
    for _ in 0..200 {
        if (b - a) <= 1e-11 * b {
            break;
        }
        if fc >= fd {
            b = d;
            d = c;
            fd = fc;
            c = b - r * (b - a);
            fc = s.density(c);
        } else {
            a = c;
            c = d;
            fc = fd;
            d = a + r * (b - a);
            fd = s.density(d);
        }
    }
    let w = 0.5 * (a + b);
    // Never return something worse than the best grid point (e.g. a kink at a node).
    if s.density(w) >= smax {
        w
    } else {
        grid[imax]
    }
}

/// Wave power per metre of crest of an irregular sea, `P = ρ g ∫ c_g(ω) S(ω) dω` [W/m]
/// (MODEL.md §1); deep water `ρ g² m₋₁ / 2`. `density` is ρ [kg/m³], `g` [m/s²].
pub fn wave_power_per_metre(s: &dyn Spectrum, depth: Depth, density: f64, g: f64) -> f64 {
    let cg = |w: f64| group_velocity(w, depth, g);
    density * g * spectral_integral(s, &cg, 0.0, f64::INFINITY)
}

/// Deep-water power per metre `ρ g² m₋₁ / 2` [W/m] in closed form from `Hs` [m] and
/// `Te` [s]: `m₋₁ = Te Hs² / (32π)`, so `P = ρ g² Te Hs² / (64π)`.
pub fn deep_water_power_from_hs_te(hs: f64, te: f64, density: f64, g: f64) -> f64 {
    density * g * g * te * hs * hs / (64.0 * PI)
}
