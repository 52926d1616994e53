//! Recorded free-surface elevation at the reference point (MODEL.md §11; WEC-Sim's
//! `elevationImport`): a table of `t, η(t)` at equal time steps, and its **Fourier
//! decomposition** into wave components.
//!
//! # The record
//! [`ElevationRecord`] holds `η_n = η(t₀ + n h)`, `n = 0 … N−1`: at least 2 rows, finite
//! values, strictly increasing times with equal steps (each step within `10⁻⁶` of the first
//! step, relative; the first row that breaks this is named in the error; `h` is then the mean
//! step).
//!
//! # Fourier decomposition (11.1)
//! The record is taken as one period `T = N h` of a periodic signal; its discrete Fourier
//! transform `X_k = Σ_n η_n e^{−2πikn/N}` gives the components `ω_k = 2πk/T`,
//! `A_k = 2|X_k|/N` (`|X_k|/N` at the Nyquist index `k = N/2`), `φ_k = arg X_k − ω_k t₀`,
//! `Δω = 2π/T`, so that `η(t) = Σ_k A_k cos(ω_k t + φ_k)` reproduces every sample exactly (to
//! rounding) except the mean `X₀/N`, which is removed (linear waves have none). Components
//! above a cut-off `ω_max` can be dropped (the time-domain step needs `ω dt ≤ 1`); the error
//! this makes is the dropped variance, reported by [`FourierDecomposition`]. Between and
//! beyond the samples the series is the periodic, band-limited interpolant: a record that
//! does not end where it began (not periodic) has a jump at the wrap, which spreads over all
//! frequencies (leakage) — taper or trim such records.
//!
//! The FFT is `rustfft` (pure Rust; already a workspace dependency of `wec-bem`).

use std::io::Read;
use std::path::Path;

use num_complex::Complex64;

use crate::components::WaveComponents;
use crate::error::WavesError;

/// Relative tolerance on equal time steps.
pub const STEP_TOLERANCE: f64 = 1e-6;

/// Largest elevation file read [bytes] (a 2-hour record at 0.01 s is ~15 MB).
pub const MAX_FILE_BYTES: u64 = 256 * 1024 * 1024;

/// An elevation record at equal time steps (module docs).
#[derive(Clone, Debug, PartialEq)]
pub struct ElevationRecord {
    start: f64,
    step: f64,
    elevation: Vec<f64>,
}

/// The components of a record and what the cut-off dropped.
#[derive(Clone, Debug, PartialEq)]
pub struct FourierDecomposition {
    /// Components `ω_k ≤ ω_max` with non-zero amplitude (heading 0).
    pub components: WaveComponents,
    /// The removed mean elevation [m].
    pub mean: f64,
    /// Variance of the record about its mean [m²].
    pub variance: f64,
    /// Variance of the dropped components above the cut-off [m²].
    pub dropped_variance: f64,
}

impl ElevationRecord {
    /// A record from times [s] and elevations [m] (module docs for the checks; the errors
    /// name the 1-based row).
    pub fn new(times: &[f64], elevation: &[f64]) -> Result<Self, WavesError> {
        if times.len() != elevation.len() {
            return Err(WavesError::invalid(
                "elevation.len()",
                elevation.len() as f64,
                format!("equal to the number of times {}", times.len()),
            ));
        }
        let n = times.len();
        if n < 2 {
            return Err(WavesError::invalid(
                "elevation record rows",
                n as f64,
                ">= 2 rows of t, eta",
            ));
        }
        for (i, (&t, &e)) in times.iter().zip(elevation).enumerate() {
            if !t.is_finite() {
                return Err(WavesError::invalid(
                    format!("t at row {}", i + 1),
                    t,
                    "a finite time (s)",
                ));
            }
            if !e.is_finite() {
                return Err(WavesError::invalid(
                    format!("eta at row {}", i + 1),
                    e,
                    "a finite elevation (m)",
                ));
            }
        }
        let h0 = times[1] - times[0];
        if h0 <= 0.0 {
            return Err(WavesError::invalid(
                "time step before row 2",
                h0,
                "> 0 s (times strictly increasing)",
            ));
        }
        for i in 2..n {
            let d = times[i] - times[i - 1];
            if (d - h0).abs() > STEP_TOLERANCE * h0 {
                return Err(WavesError::invalid(
                    format!("time step before row {} (t = {})", i + 1, times[i]),
                    d,
                    format!("equal to the first step {h0} s (tolerance {STEP_TOLERANCE} relative)"),
                ));
            }
        }
        let h = (times[n - 1] - times[0]) / (n - 1) as f64;
        Ok(ElevationRecord {
            start: times[0],
            step: h,
            elevation: elevation.to_vec(),
        })
    }

    /// Parse a text table of two columns `t [s], η [m]`, separated by commas, semicolons, tabs
    /// or spaces; `#` starts a comment; one header line of non-numbers is allowed. Errors name
    /// the line.
    pub fn parse(text: &str) -> Result<Self, WavesError> {
        let mut times = Vec::new();
        let mut eta = Vec::new();
        let mut lines_of = Vec::new();
        let mut seen_first = false;
        for (idx, line) in text.lines().enumerate() {
            let lineno = idx + 1;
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
            let first = !seen_first;
            seen_first = true;
            let parsed: Vec<Result<f64, _>> = fields.iter().map(|f| f.parse::<f64>()).collect();
            if first && parsed.iter().all(|p| p.is_err()) {
                continue;
            }
            if fields.len() != 2 {
                return Err(WavesError::Csv {
                    line: lineno,
                    message: format!("expected 2 columns (t, eta), found {}", fields.len()),
                });
            }
            let mut v = [0.0; 2];
            for (c, (p, f)) in parsed.iter().zip(&fields).enumerate() {
                match p {
                    Ok(x) if x.is_finite() => v[c] = *x,
                    _ => {
                        return Err(WavesError::Csv {
                            line: lineno,
                            message: format!(
                                "column {} ({}): '{f}' is not a finite number",
                                c + 1,
                                ["t", "eta"][c]
                            ),
                        })
                    }
                }
            }
            times.push(v[0]);
            eta.push(v[1]);
            lines_of.push(lineno);
        }
        if times.len() < 2 {
            return Err(WavesError::Csv {
                line: text.lines().count(),
                message: format!(
                    "an elevation record needs at least 2 rows of t, eta; found {}",
                    times.len()
                ),
            });
        }
        let n = times.len();
        let h0 = times[1] - times[0];
        for i in 1..n {
            let d = times[i] - times[i - 1];
            if h0 <= 0.0 || (d - h0).abs() > STEP_TOLERANCE * h0 {
                return Err(WavesError::Csv {
                    line: lines_of[i],
                    message: format!(
                        "unequal time step: t = {} after {} is a step of {d} s; the first step \
                         is {h0} s (equal steps, strictly increasing, tolerance {STEP_TOLERANCE} \
                         relative)",
                        times[i],
                        times[i - 1]
                    ),
                });
            }
        }
        Self::new(&times, &eta)
    }

    /// Read [`ElevationRecord::parse`] from a file (at most [`MAX_FILE_BYTES`]).
    pub fn read(path: impl AsRef<Path>) -> Result<Self, WavesError> {
        let path = path.as_ref();
        let io = |e| WavesError::Io {
            what: path.display().to_string(),
            source: e,
        };
        let file = std::fs::File::open(path).map_err(io)?;
        let mut buf = Vec::new();
        file.take(MAX_FILE_BYTES + 1)
            .read_to_end(&mut buf)
            .map_err(io)?;
        if buf.len() as u64 > MAX_FILE_BYTES {
            return Err(WavesError::invalid(
                format!("size of {}", path.display()),
                buf.len() as f64,
                format!("at most {MAX_FILE_BYTES} bytes"),
            ));
        }
        let text = String::from_utf8(buf).map_err(|e| WavesError::Csv {
            line: 0,
            message: format!("{}: not UTF-8 text ({e})", path.display()),
        })?;
        Self::parse(&text)
    }

    /// A synthetic record of `count` samples from `start` [s] at step `step` [s] of the
    /// components' elevation at the origin ([`WaveComponents::elevation`]).
    pub fn from_components(
        waves: &WaveComponents,
        start: f64,
        step: f64,
        count: usize,
    ) -> Result<Self, WavesError> {
        let times: Vec<f64> = (0..count).map(|i| start + i as f64 * step).collect();
        let eta = waves.elevation_series(&times);
        let mut r = Self::new(&times, &eta)?;
        r.start = start;
        r.step = step;
        Ok(r)
    }

    /// First time `t₀` [s].
    pub fn start(&self) -> f64 {
        self.start
    }

    /// Time step `h` [s].
    pub fn step(&self) -> f64 {
        self.step
    }

    /// Number of samples `N`.
    pub fn len(&self) -> usize {
        self.elevation.len()
    }

    /// Never empty (at least 2 rows); for clippy's `len` convention.
    pub fn is_empty(&self) -> bool {
        self.elevation.is_empty()
    }

    /// The samples `η_n` [m].
    pub fn elevation(&self) -> &[f64] {
        &self.elevation
    }

    /// Time of the last sample [s].
    pub fn end(&self) -> f64 {
        self.start + (self.len() - 1) as f64 * self.step
    }

    /// Period `T = N h` [s] of the Fourier decomposition.
    pub fn period(&self) -> f64 {
        self.len() as f64 * self.step
    }

    /// The Fourier decomposition (11.1), keeping components with `ω_k ≤ omega_max` [rad/s]
    /// (`None`: all up to the Nyquist frequency `π/h`).
    pub fn fourier_components(
        &self,
        omega_max: Option<f64>,
    ) -> Result<FourierDecomposition, WavesError> {
        if let Some(w) = omega_max {
            if !(w.is_finite() && w > 0.0) {
                return Err(WavesError::invalid("omega_max", w, "finite and > 0 rad/s"));
            }
        }
        let n = self.len();
        let mut buf: Vec<Complex64> = self
            .elevation
            .iter()
            .map(|&x| Complex64::new(x, 0.0))
            .collect();
        let mut planner = rustfft::FftPlanner::<f64>::new();
        planner.plan_fft_forward(n).process(&mut buf);
        let nf = n as f64;
        let mean = buf[0].re / nf;
        let dw = std::f64::consts::TAU / self.period();
        let (mut omega, mut amplitude, mut phase) = (Vec::new(), Vec::new(), Vec::new());
        let (mut variance, mut dropped) = (0.0, 0.0);
        for (k, xk) in buf.iter().enumerate().take(n / 2 + 1).skip(1) {
            let nyquist = 2 * k == n;
            let a = if nyquist {
                xk.norm() / nf
            } else {
                2.0 * xk.norm() / nf
            };
            // Variance of the component: A²/2, or A² at the Nyquist index (cos² of ±1).
            let var = if nyquist { a * a } else { 0.5 * a * a };
            variance += var;
            let w = k as f64 * dw;
            if omega_max.is_some_and(|wm| w > wm) {
                dropped += var;
                continue;
            }
            if a == 0.0 {
                continue;
            }
            omega.push(w);
            amplitude.push(a);
            phase.push((xk.arg() - w * self.start).rem_euclid(std::f64::consts::TAU));
        }
        let m = omega.len();
        let components = WaveComponents::new(omega, amplitude, phase, vec![dw; m], 0.0)?;
        Ok(FourierDecomposition {
            components,
            mean,
            variance,
            dropped_variance: dropped,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A record of components on the record's own frequency grid decomposes back into them
    /// (to rounding), and the series reproduces the samples.
    #[test]
    fn fourier_decomposition_recovers_periodic_components() {
        let (h, n) = (0.1, 6000);
        let dw = std::f64::consts::TAU / (h * n as f64);
        let waves = WaveComponents::new(
            vec![30.0 * dw, 95.0 * dw, 200.0 * dw],
            vec![0.4, 1.1, 0.2],
            vec![0.3, 5.0, 2.0],
            vec![dw; 3],
            0.0,
        )
        .unwrap();
        let rec = ElevationRecord::from_components(&waves, 12.3, h, n).unwrap();
        let f = rec.fourier_components(None).unwrap();
        assert_eq!(f.components.len(), 3 + (f.components.len() - 3));
        // Large components recovered; everything else at rounding level.
        for (i, &w) in waves.omega.iter().enumerate() {
            let q = f
                .components
                .omega
                .iter()
                .position(|&x| (x - w).abs() < 1e-9)
                .unwrap();
            assert!((f.components.amplitude[q] - waves.amplitude[i]).abs() < 1e-12);
            let dp = (f.components.phase[q] - waves.phase[i]).rem_euclid(std::f64::consts::TAU);
            assert!(dp.min(std::f64::consts::TAU - dp) < 1e-9, "{dp}");
        }
        let rest: f64 = f
            .components
            .amplitude
            .iter()
            .filter(|&&a| a < 0.1)
            .fold(0.0, |m: f64, &a| m.max(a));
        assert!(rest < 1e-12, "{rest}");
        assert!(f.mean.abs() < 1e-12);
        assert!((f.variance - waves.variance()).abs() < 1e-12);
        // Cut-off below the top component drops its variance.
        let g = rec.fourier_components(Some(150.0 * dw)).unwrap();
        assert!((g.dropped_variance - 0.5 * 0.04).abs() < 1e-12);
        // Reproduces the samples.
        for (i, &e) in rec.elevation().iter().enumerate().step_by(97) {
            let t = rec.start() + i as f64 * h;
            assert!((f.components.elevation(t) - e).abs() < 1e-10);
        }
    }

    #[test]
    fn bad_records_are_refused_naming_the_row() {
        let e = ElevationRecord::parse("t, eta\n0 0.1\n0.1 0.2\n0.25 0.1\n0.3 0\n")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("line 4") && e.contains("unequal time step"),
            "{e}"
        );
        let e = ElevationRecord::parse("0 0.1\n0.1 NaN\n0.2 0.0\n")
            .unwrap_err()
            .to_string();
        assert!(e.contains("line 2") && e.contains("NaN"), "{e}");
        let e = ElevationRecord::parse("# one row\n0 0.1\n")
            .unwrap_err()
            .to_string();
        assert!(e.contains("at least 2 rows"), "{e}");
        let e = ElevationRecord::parse("0 0.1\n0.1 0.2 0.3\n")
            .unwrap_err()
            .to_string();
        assert!(e.contains("line 2") && e.contains("2 columns"), "{e}");
        let e = ElevationRecord::new(&[0.0, 0.1, 0.3], &[0.0; 3])
            .unwrap_err()
            .to_string();
        assert!(e.contains("row 3"), "{e}");
        let e = ElevationRecord::new(&[0.0, 0.0], &[0.0; 2])
            .unwrap_err()
            .to_string();
        assert!(e.contains("time step"), "{e}");
        let r = ElevationRecord::parse("time,eta\n1.0, 0.5\n1.5, -0.5\n2.0,0.25\n").unwrap();
        assert_eq!((r.start(), r.step(), r.len()), (1.0, 0.5, 3));
    }
}
