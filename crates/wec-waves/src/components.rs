//! Discrete wave components: regular waves and seeded realisations of an irregular sea
//! (MODEL.md §4; the chapter's (3.59)–(3.62) and section 3.7.2).
//!
//! The elevation at the reference point is `η(t) = Σ A_i cos(ω_i t + φ_i)` (3.62 with
//! `Γ = 1`); in complex form (time factor `exp(+iωt)`, MODEL.md §0) the complex amplitude of
//! component `i` is `A_i e^{iφ_i}`.

use crate::dispersion::{group_velocity, wavenumber};
use crate::error::{require_positive, WavesError};
use crate::rng::random_phases;
use crate::spectrum::Spectrum;
use crate::Depth;

/// A set of linear wave components all travelling towards `heading`.
#[derive(Clone, Debug, PartialEq)]
pub struct WaveComponents {
    /// Angular frequencies `ω_i` [rad/s] (interval midpoints `ω̂_i` of (3.60)).
    pub omega: Vec<f64>,
    /// Amplitudes `A_i = √(2 S(ω̂_i) Δω_i)` [m] (3.59–3.60).
    pub amplitude: Vec<f64>,
    /// Phases `φ_i` [rad] at `t = 0` (the `α_i` of (3.61)–(3.62)).
    pub phase: Vec<f64>,
    /// Interval widths `Δω_i` [rad/s]; 0 for a regular wave (a single spectral line).
    pub delta_omega: Vec<f64>,
    /// Propagation direction β [rad], measured from the +x axis (0 = waves travelling
    /// towards +x).
    pub heading: f64,
}

impl WaveComponents {
    /// A single regular wave `η = A cos(ωt + φ)`: amplitude [m], `omega` [rad/s], `phase`
    /// [rad]; `delta_omega = [0]`, heading 0. Not validated: see [`Self::validate`].
    pub fn regular(amplitude: f64, omega: f64, phase: f64) -> Self {
        Self {
            omega: vec![omega],
            amplitude: vec![amplitude],
            phase: vec![phase],
            delta_omega: vec![0.0],
            heading: 0.0,
        }
    }

    /// Validated regular wave: `amplitude ≥ 0` m, `omega > 0` rad/s, `phase` finite.
    pub fn try_regular(amplitude: f64, omega: f64, phase: f64) -> Result<Self, WavesError> {
        let w = Self::regular(amplitude, omega, phase);
        w.validate()?;
        Ok(w)
    }

    /// Validated construction from the component vectors (see [`Self::validate`]).
    pub fn new(
        omega: Vec<f64>,
        amplitude: Vec<f64>,
        phase: Vec<f64>,
        delta_omega: Vec<f64>,
        heading: f64,
    ) -> Result<Self, WavesError> {
        let w = Self {
            omega,
            amplitude,
            phase,
            delta_omega,
            heading,
        };
        w.validate()?;
        Ok(w)
    }

    /// Checks equal lengths, `ω_i` finite and > 0, `A_i` finite and ≥ 0, `φ_i` finite,
    /// `Δω_i` finite and ≥ 0, heading finite.
    pub fn validate(&self) -> Result<(), WavesError> {
        let n = self.omega.len();
        for (name, len) in [
            ("amplitude", self.amplitude.len()),
            ("phase", self.phase.len()),
            ("delta_omega", self.delta_omega.len()),
        ] {
            if len != n {
                return Err(WavesError::invalid(
                    format!("{name}.len()"),
                    len as f64,
                    format!("equal to omega.len() = {n}"),
                ));
            }
        }
        for i in 0..n {
            let w = self.omega[i];
            if !(w.is_finite() && w > 0.0) {
                return Err(WavesError::invalid(
                    format!("omega[{i}]"),
                    w,
                    "finite and > 0 rad/s",
                ));
            }
            let a = self.amplitude[i];
            if !(a.is_finite() && a >= 0.0) {
                return Err(WavesError::invalid(
                    format!("amplitude[{i}]"),
                    a,
                    "finite and >= 0 m",
                ));
            }
            let p = self.phase[i];
            if !p.is_finite() {
                return Err(WavesError::invalid(
                    format!("phase[{i}]"),
                    p,
                    "finite (rad)",
                ));
            }
            let d = self.delta_omega[i];
            if !(d.is_finite() && d >= 0.0) {
                return Err(WavesError::invalid(
                    format!("delta_omega[{i}]"),
                    d,
                    "finite and >= 0 rad/s",
                ));
            }
        }
        if !self.heading.is_finite() {
            return Err(WavesError::invalid("heading", self.heading, "finite (rad)"));
        }
        Ok(())
    }

    /// Returns the same components with propagation direction `heading` [rad].
    pub fn with_heading(mut self, heading: f64) -> Self {
        self.heading = heading;
        self
    }

    /// Number of components.
    pub fn len(&self) -> usize {
        self.omega.len()
    }

    /// `true` if there are no components.
    pub fn is_empty(&self) -> bool {
        self.omega.is_empty()
    }

    /// Free-surface elevation at the reference point `η(t) = Σ A_i cos(ω_i t + φ_i)` [m]
    /// (3.62 with Γ = 1), `t` in s.
    pub fn elevation(&self, t: f64) -> f64 {
        self.omega
            .iter()
            .zip(&self.amplitude)
            .zip(&self.phase)
            .map(|((&w, &a), &p)| a * (w * t + p).cos())
            .sum()
    }

    /// Elevation at each time of `times` [s] (see [`Self::elevation`]).
    pub fn elevation_series(&self, times: &[f64]) -> Vec<f64> {
        times.iter().map(|&t| self.elevation(t)).collect()
    }

    /// Elevation at horizontal position `(x, y)` [m] and time `t` [s] for waves travelling
    /// towards `heading`: `η = Σ A_i cos(ω_i t − k_i (x cos β + y sin β) + φ_i)`, with `k_i`
    /// from the dispersion relation (time factor `exp(+iωt)`, MODEL.md §0). Equal to
    /// [`Self::elevation`] at the origin.
    pub fn elevation_at(&self, x: f64, y: f64, t: f64, depth: Depth, g: f64) -> f64 {
        let xi = x * self.heading.cos() + y * self.heading.sin();
        self.omega
            .iter()
            .zip(&self.amplitude)
            .zip(&self.phase)
            .map(|((&w, &a), &p)| a * (w * t - wavenumber(w, depth, g) * xi + p).cos())
            .sum()
    }

    /// Variance of the elevation `Σ A_i² / 2` [m²] (the discrete `m0`, (3.59)).
    pub fn variance(&self) -> f64 {
        self.amplitude.iter().map(|a| 0.5 * a * a).sum()
    }

    /// `4 √(Σ A_i²/2)` [m]: the significant wave height of the discrete sea.
    pub fn significant_wave_height(&self) -> f64 {
        4.0 * self.variance().sqrt()
    }

    /// Energy flux per metre of crest `Σ ½ ρ g A_i² c_g(ω_i)` [W/m] (MODEL.md §1 applied to
    /// each component; `density` ρ [kg/m³], `g` [m/s²]).
    pub fn power_per_metre(&self, depth: Depth, density: f64, g: f64) -> f64 {
        self.omega
            .iter()
            .zip(&self.amplitude)
            .map(|(&w, &a)| 0.5 * density * g * a * a * group_velocity(w, depth, g))
            .sum()
    }
}

/// An equally spaced set of component frequencies: `ω_i = omega_start + i·delta_omega`,
/// `i = 0..count`, each the midpoint of an interval of width `delta_omega`
/// (MODEL.md §4, (3.59)–(3.60)).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Discretisation {
    /// First component frequency (midpoint of the first interval) [rad/s].
    pub omega_start: f64,
    /// Interval width `Δω` [rad/s].
    pub delta_omega: f64,
    /// Number of components.
    pub count: usize,
}

impl Discretisation {
    /// The chapter's discretisation (section 3.7.2): 225 components, `Δω = 0.01` rad/s,
    /// `ω_i = 0.1√6 + i·0.01`, i = 0..224, i.e. from 0.244949 to 2.484949 rad/s
    /// (the irrational start avoids a periodic series).
    pub fn chapter() -> Self {
        Self {
            omega_start: 0.1 * 6f64.sqrt(),
            delta_omega: 0.01,
            count: 225,
        }
    }

    /// Validated constructor: `omega_start > 0`, `delta_omega > 0` [rad/s], `count ≥ 1`,
    /// and the first interval `[ω_0 − Δω/2, ω_0 + Δω/2]` must not extend below 0.
    pub fn new(omega_start: f64, delta_omega: f64, count: usize) -> Result<Self, WavesError> {
        require_positive("omega_start", omega_start, "rad/s")?;
        require_positive("delta_omega", delta_omega, "rad/s")?;
        check_count(count)?;
        if omega_start < 0.5 * delta_omega {
            return Err(WavesError::invalid(
                "omega_start",
                omega_start,
                format!(">= delta_omega/2 = {} rad/s", 0.5 * delta_omega),
            ));
        }
        Ok(Self {
            omega_start,
            delta_omega,
            count,
        })
    }

    /// `count` equal intervals over `[omega_min, omega_max]` [rad/s], components at their
    /// midpoints: `Δω = (ω_max − ω_min)/count`, `ω_i = ω_min + (i + ½) Δω`.
    /// Needs `0 ≤ omega_min < omega_max`, both finite, `count ≥ 1`.
    pub fn band(omega_min: f64, omega_max: f64, count: usize) -> Result<Self, WavesError> {
        if !(omega_min.is_finite() && omega_min >= 0.0) {
            return Err(WavesError::invalid(
                "omega_min",
                omega_min,
                "finite and >= 0 rad/s",
            ));
        }
        if !(omega_max.is_finite() && omega_max > omega_min) {
            return Err(WavesError::invalid(
                "omega_max",
                omega_max,
                format!("finite and > omega_min = {omega_min} rad/s"),
            ));
        }
        check_count(count)?;
        let d = (omega_max - omega_min) / count as f64;
        Ok(Self {
            omega_start: omega_min + 0.5 * d,
            delta_omega: d,
            count,
        })
    }

    /// Bytes a realisation of `count` components takes: five `f64` arrays (ω, amplitude,
    /// phase, Δω and the generated phases), the estimate [`crate::limits::check_memory`]
    /// compares with the memory limit.
    pub fn memory_estimate(count: usize) -> u64 {
        crate::limits::bytes_for(count as u64, 5 * 8)
    }

    /// Component frequencies `ω_i = omega_start + i·delta_omega` [rad/s].
    pub fn frequencies(&self) -> Vec<f64> {
        (0..self.count)
            .map(|i| self.omega_start + i as f64 * self.delta_omega)
            .collect()
    }

    /// Lower edge of the band `ω_0 − Δω/2` [rad/s].
    pub fn omega_min(&self) -> f64 {
        self.omega_start - 0.5 * self.delta_omega
    }

    /// Upper edge of the band `ω_{N−1} + Δω/2` [rad/s].
    pub fn omega_max(&self) -> f64 {
        self.omega_start + (self.count as f64 - 0.5) * self.delta_omega
    }

    /// Repeat period `2π/Δω` [s] of a series on a grid commensurate with `Δω` (not reached
    /// by the chapter's grid, whose frequencies are `0.1√6 + i·0.01`).
    pub fn nominal_repeat_period(&self) -> f64 {
        std::f64::consts::TAU / self.delta_omega
    }
}

/// `count ≥ 1` and its arrays within the memory limit.
fn check_count(count: usize) -> Result<(), WavesError> {
    if count == 0 {
        return Err(WavesError::invalid("count", 0.0, ">= 1"));
    }
    crate::limits::check_memory(
        &format!("{count} wave components"),
        Discretisation::memory_estimate(count),
        "5 arrays of 8-byte numbers per component",
    )
}

/// Discretises `spectrum` on `d` with amplitudes `A_i = √(2 S(ω_i) Δω)` (3.60) and phases
/// uniform in `[0, 2π)` from [`crate::rng::Xoshiro256StarStar`] seeded with `seed` (the same
/// seed gives bit-identical phases on every platform). Heading 0.
///
/// `d` is expected valid (use its constructors); a negative density gives a NaN amplitude.
pub fn discretise(spectrum: &dyn Spectrum, d: &Discretisation, seed: u64) -> WaveComponents {
    let phases = random_phases(seed, d.count);
    build(spectrum, d, phases)
}

/// As [`discretise`] with given phases [rad]; `phases.len()` must equal `d.count`.
pub fn discretise_with_phases(
    spectrum: &dyn Spectrum,
    d: &Discretisation,
    phases: &[f64],
) -> Result<WaveComponents, WavesError> {
    if phases.len() != d.count {
        return Err(WavesError::invalid(
            "phases.len()",
            phases.len() as f64,
            format!("equal to the number of components {}", d.count),
        ));
    }
    if let Some((i, &p)) = phases.iter().enumerate().find(|(_, p)| !p.is_finite()) {
        return Err(WavesError::invalid(
            format!("phases[{i}]"),
            p,
            "finite (rad)",
        ));
    }
    Ok(build(spectrum, d, phases.to_vec()))
}

fn build(spectrum: &dyn Spectrum, d: &Discretisation, phase: Vec<f64>) -> WaveComponents {
    let omega = d.frequencies();
    let amplitude = omega
        .iter()
        .map(|&w| (2.0 * spectrum.density(w) * d.delta_omega).sqrt())
        .collect();
    WaveComponents {
        omega,
        amplitude,
        phase,
        delta_omega: vec![d.delta_omega; d.count],
        heading: 0.0,
    }
}
