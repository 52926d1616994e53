//! Excitation from a recorded elevation (MODEL.md §11; WEC-Sim's `elevationImport`): the
//! **excitation impulse response** route. (The other route, the record's Fourier
//! decomposition into components, is [`wec_waves::elevation`]; feed its components to
//! [`WaveInput::Components`].)
//!
//! The excitation impulse response of DOF `d` is the inverse transform of `Γ_d(ω, β)`
//! (time factor `e^{iωt}`, `Γ(−ω) = conj Γ(ω)`) (11.2):
//!
//! `K_d(τ) = (1/2π) ∫ Γ_d(ω) e^{iωτ} dω = (1/π) ∫₀^{ω_c} Re[Γ_d(ω) e^{iωτ}] dω`,
//!
//! band-limited at `ω_c` and **non-causal** (the body feels the wave before its crest
//! reaches the reference point), and the excitation is the convolution with the record
//! (11.3): `f_e,d(t_n) = h Σ_{|m| ≤ M} K_d(m h) η(t_n − m h)`, `M h` the half-width.
//!
//! On the record's grid this sum is exact for the band-limited pair (Poisson summation,
//! `ω_c < π/h`) up to the truncation at `|τ| > M h` (reported: [`ExcitationKernel::tail`])
//! and the `ω` quadrature (composite Simpson with ≥ 16 points per oscillation of `e^{iωτ}`
//! at `τ = M h`). `η` is taken as zero outside the record, so the first and last `M h`
//! seconds of the force lack part of the kernel: start the record at least `M h` before
//! the run (and end it `M h` after). Components of the record above `ω_c` see `Γ = 0`.

use wec_hydro::Hydrodynamics;
use wec_waves::elevation::ElevationRecord;

use crate::error::TimeError;
use crate::excitation::{RecordedExcitation, WaveInput};

/// Sampled excitation impulse responses `K_d(m h)`, `|m| ≤ M` (module docs).
#[derive(Clone, Debug, PartialEq)]
pub struct ExcitationKernel {
    step: f64,
    half: usize,
    omega_cut: f64,
    /// `[d][m + M]`.
    k: Vec<Vec<f64>>,
}

impl ExcitationKernel {
    /// `K_d(τ)` of `hydro` for heading `heading` [rad] at `τ = m step`, `|m| ≤ M =
    /// round(half_width / step)`, with `Γ` integrated up to `omega_cut` [rad/s] (within the
    /// data's range and below the Nyquist frequency `π/step`).
    pub fn compute(
        hydro: &dyn Hydrodynamics,
        heading: f64,
        step: f64,
        half_width: f64,
        omega_cut: f64,
    ) -> Result<Self, TimeError> {
        if !(step.is_finite() && step > 0.0) {
            return Err(TimeError::out_of_range(
                "kernel step",
                step,
                "a finite number > 0 s",
            ));
        }
        if !(half_width.is_finite() && half_width >= step) {
            return Err(TimeError::out_of_range(
                "kernel half_width",
                half_width,
                &format!("a finite number ≥ the step {step} s"),
            ));
        }
        let (_, hi) = hydro.omega_range();
        let nyq = std::f64::consts::PI / step;
        if !(omega_cut.is_finite() && omega_cut > 0.0 && omega_cut <= hi && omega_cut < nyq) {
            return Err(TimeError::out_of_range(
                "kernel omega_cut",
                omega_cut,
                &format!("0 < ω_c ≤ {hi} rad/s (the data) and < π/step = {nyq:.4} rad/s (Nyquist)"),
            ));
        }
        if !heading.is_finite() {
            return Err(TimeError::out_of_range("heading", heading, "finite (rad)"));
        }
        let half = (half_width / step).round() as usize;
        let n = hydro.n_dofs();
        // Simpson on [0, ω_c]: ≥ 16 points per 2π/τ_max, even number of intervals.
        let tau_max = half as f64 * step;
        let mut nw =
            ((16.0 * omega_cut * tau_max / std::f64::consts::TAU).ceil() as usize).max(200);
        nw += nw % 2;
        if nw > 2_000_000 {
            return Err(TimeError::out_of_range(
                "kernel half_width × omega_cut",
                tau_max * omega_cut,
                "at most ~8·10⁵ rad (a kernel of a few hundred seconds)",
            ));
        }
        let dw = omega_cut / nw as f64;
        let gam: Vec<_> = (0..=nw)
            .map(|i| hydro.excitation(i as f64 * dw, heading))
            .collect();
        let weight = |i: usize| {
            (if i == 0 || i == nw {
                1.0
            } else if i % 2 == 1 {
                4.0
            } else {
                2.0
            }) * dw
                / 3.0
        };
        let mut k = vec![vec![0.0; 2 * half + 1]; n];
        for m in 0..=2 * half {
            let tau = (m as f64 - half as f64) * step;
            // e^{iωτ} by rotation (exact enough over ≤ 2·10⁶ steps: re-seeded every 256).
            let rot = num_complex::Complex64::from_polar(1.0, dw * tau);
            let mut e = num_complex::Complex64::new(1.0, 0.0);
            let mut acc = vec![0.0; n];
            for (i, g) in gam.iter().enumerate() {
                if i % 256 == 0 {
                    e = num_complex::Complex64::from_polar(1.0, i as f64 * dw * tau);
                }
                let w = weight(i);
                for d in 0..n {
                    acc[d] += w * (g[d] * e).re;
                }
                e *= rot;
            }
            for d in 0..n {
                k[d][m] = acc[d] / std::f64::consts::PI;
            }
        }
        Ok(ExcitationKernel {
            step,
            half,
            omega_cut,
            k,
        })
    }

    /// Sample step `h` [s].
    pub fn step(&self) -> f64 {
        self.step
    }

    /// Half-width `M h` [s].
    pub fn half_width(&self) -> f64 {
        self.half as f64 * self.step
    }

    /// Band limit `ω_c` [rad/s].
    pub fn omega_cut(&self) -> f64 {
        self.omega_cut
    }

    /// `K_d(m h)` for `m = −M … M` [N/(m·s)].
    pub fn samples(&self, d: usize) -> &[f64] {
        &self.k[d]
    }

    /// Largest `|K|` at the two ends of the window relative to the largest `|K|`, over the
    /// DOFs: the truncation indicator (small when the window holds the kernel).
    pub fn tail(&self) -> f64 {
        let mut worst = 0.0f64;
        for k in &self.k {
            let peak = k.iter().fold(0.0f64, |a, x| a.max(x.abs()));
            if peak > 0.0 {
                let end = k[0].abs().max(k[k.len() - 1].abs());
                worst = worst.max(end / peak);
            }
        }
        worst
    }

    /// The excitation of `record` (11.3) as a [`WaveInput::Record`], with the record's
    /// Fourier components up to `ω_c` for its frequency content. The record's step must equal
    /// the kernel's, and it needs at least 8 samples.
    pub fn excite(&self, record: &ElevationRecord) -> Result<WaveInput, TimeError> {
        let h = record.step();
        if (h - self.step).abs() > 1e-9 * self.step {
            return Err(TimeError::out_of_range(
                "elevation record step",
                h,
                &format!("equal to the kernel step {} s", self.step),
            ));
        }
        let eta = record.elevation();
        let nr = eta.len();
        if nr < 8 {
            return Err(TimeError::out_of_range(
                "elevation record rows",
                nr,
                "at least 8 for the excitation impulse response",
            ));
        }
        let half = self.half as i64;
        let force: Vec<Vec<f64>> = self
            .k
            .iter()
            .map(|k| {
                (0..nr as i64)
                    .map(|nn| {
                        let lo = (nn - (nr as i64 - 1)).max(-half);
                        let hi = nn.min(half);
                        let mut s = 0.0;
                        for m in lo..=hi {
                            s += k[(m + half) as usize] * eta[(nn - m) as usize];
                        }
                        h * s
                    })
                    .collect()
            })
            .collect();
        let components = record
            .fourier_components(Some(self.omega_cut))
            .map_err(|e| TimeError::Invalid(format!("elevation record: {e}")))?
            .components;
        Ok(WaveInput::Record(Box::new(RecordedExcitation {
            components,
            start: record.start(),
            step: h,
            force,
        })))
    }
}
