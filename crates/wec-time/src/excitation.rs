//! Wave excitation in the time domain (MODEL.md §4; chapter (3.61)–(3.62)).
//!
//! For wave components `(ω_i, A_i, φ_i)` travelling towards β the excitation on DOF `d` is
//! `f_e,d(t) = Σ_i Re[Γ_d(ω_i, β) A_i e^{i(ω_i t + φ_i)}] = Σ_i |F_di| cos(ω_i t + ψ_di)`
//! (3.62; the phase of Γ adds to φ_i).
//!
//! # Synthesis cost
//! The series is synthesised once per run on the solver grid `t_k = k h` by
//! [`cosine_series`], the three-term recurrence `u_{k+1} = 2 cos(ω_i h) u_k − u_{k−1}` for
//! every component (no cosine), shared with the tabulated wave velocities of
//! [`crate::drag`]: three flops per component and sample, in blocks of four samples by four
//! components held in registers, re-synchronised from `cos` every 512 samples so that the
//! round-off (which grows like `k ε / sin(ω_i h)`) stays below ~10⁻¹¹ of the amplitude.
//! Values between grid points (RK4 half-steps, events) come from the 8-point Lagrange
//! interpolant on the neighbouring grid samples: relative error ≈ 10⁻³ (ω h)⁸, i.e. below
//! 2·10⁻⁸ for `ω h ≤ 0.25` (the chapter's spectrum at h = 0.1 s).
//!
//! # Ramp
//! An optional ramp `r(t) = ½ (1 − cos(π t / T_r))` for `t < T_r` multiplies the force.

use nalgebra::DVector;
use num_complex::Complex64;
use wec_hydro::Hydrodynamics;
use wec_waves::components::WaveComponents;

use crate::error::TimeError;

/// The incident waves of a run: the time-domain *realisation* of a sea, not a second way to
/// specify one. The one specification is [`wec_waves::SeaState`] (regular wave, spectrum and
/// discretisation, seed); a run takes its seeded components ([`WaveInput::from`] a
/// `&SeaState`, i.e. `SeaState::components`), or the Fourier components and excitation
/// samples of a measured elevation record ([`crate::elevation`]), or calm water for free
/// decay. Nothing here validates or describes a sea: the components arrive validated.
#[derive(Clone, Debug, PartialEq)]
pub enum WaveInput {
    /// No waves: free motion from the initial conditions.
    Calm,
    /// Linear wave components (a regular wave is a single component); see
    /// [`wec_waves::components`].
    Components(WaveComponents),
    /// An excitation force given as samples, made from an elevation record by the
    /// excitation impulse response ([`crate::elevation`], MODEL.md §11). Its
    /// [`RecordedExcitation::components`] (the record's Fourier components) give the
    /// frequency content (time-step check, frequency-domain comparison, wave kinematics).
    Record(Box<RecordedExcitation>),
}

/// Excitation force samples `f_e,d(t₀ + k h)` [N, N·m] with the Fourier components of the
/// elevation record they came from (built by [`crate::elevation::ExcitationKernel::excite`]).
#[derive(Clone, Debug, PartialEq)]
pub struct RecordedExcitation {
    /// The record's Fourier components (MODEL.md (11.1)), cut at the kernel's `ω_c`.
    pub components: WaveComponents,
    /// Time of the first sample [s].
    pub start: f64,
    /// Sample step [s].
    pub step: f64,
    /// Force samples per DOF, `force[d][k]` [N, N·m] (at least 8 per DOF).
    pub force: Vec<Vec<f64>>,
}

impl RecordedExcitation {
    /// Time of the last sample [s].
    pub fn end(&self) -> f64 {
        self.start + (self.force.first().map_or(1, |f| f.len()) - 1) as f64 * self.step
    }

    /// `f_e,d(t)` by 8-point Lagrange interpolation of the samples (one-sided at the ends).
    pub fn at(&self, d: usize, t: f64) -> f64 {
        let f = &self.force[d];
        let n = f.len();
        let u = (t - self.start) / self.step;
        let j0 = (u.floor() as i64 - 3).clamp(0, n as i64 - 8) as usize;
        let theta = u - (j0 + 3) as f64;
        let w = lagrange8(theta);
        w.iter().enumerate().map(|(j, wj)| wj * f[j0 + j]).sum()
    }
}

impl From<&wec_waves::SeaState> for WaveInput {
    /// The realisation of a sea state: its seeded components (3.59)–(3.62), heading applied
    /// (a regular wave is one component).
    fn from(sea: &wec_waves::SeaState) -> Self {
        WaveInput::Components(sea.components())
    }
}

impl WaveInput {
    /// A regular wave `η = A cos(ωt + φ)` at heading 0: amplitude [m], ω [rad/s], φ [rad].
    pub fn regular(amplitude: f64, omega: f64, phase: f64) -> Self {
        WaveInput::Components(WaveComponents::regular(amplitude, omega, phase))
    }

    /// The components (`None` for calm water).
    pub fn components(&self) -> Option<&WaveComponents> {
        match self {
            WaveInput::Calm => None,
            WaveInput::Components(c) => Some(c),
            WaveInput::Record(r) => Some(&r.components),
        }
    }

    /// Check the components: finite, `ω > 0`, amplitudes ≥ 0, equal lengths.
    pub fn validate(&self) -> Result<(), TimeError> {
        if let WaveInput::Record(r) = self {
            if !(r.step.is_finite() && r.step > 0.0 && r.start.is_finite()) {
                return Err(TimeError::out_of_range(
                    "excitation record step",
                    r.step,
                    "a finite number > 0 s",
                ));
            }
            for (d, f) in r.force.iter().enumerate() {
                if f.len() < 8 || f.len() != r.force[0].len() {
                    return Err(TimeError::Invalid(format!(
                        "excitation record: DOF {d} has {} samples (at least 8, equal for all)",
                        f.len()
                    )));
                }
                if let Some(k) = f.iter().position(|x| !x.is_finite()) {
                    return Err(TimeError::out_of_range(
                        &format!("excitation record DOF {d} sample {k}"),
                        f[k],
                        "a finite force",
                    ));
                }
            }
        }
        if let Some(c) = self.components() {
            let m = c.omega.len();
            if c.amplitude.len() != m || c.phase.len() != m {
                return Err(TimeError::Invalid(format!(
                    "wave components: {} frequencies, {} amplitudes, {} phases",
                    m,
                    c.amplitude.len(),
                    c.phase.len()
                )));
            }
            for i in 0..m {
                let (w, a, p) = (c.omega[i], c.amplitude[i], c.phase[i]);
                if !(w.is_finite() && w > 0.0) {
                    return Err(TimeError::out_of_range(
                        &format!("omega[{i}]"),
                        w,
                        "a finite number > 0 rad/s",
                    ));
                }
                if !(a.is_finite() && a >= 0.0) {
                    return Err(TimeError::out_of_range(
                        &format!("amplitude[{i}]"),
                        a,
                        "a finite number ≥ 0 m",
                    ));
                }
                if !p.is_finite() {
                    return Err(TimeError::out_of_range(
                        &format!("phase[{i}]"),
                        p,
                        "a finite number (rad)",
                    ));
                }
            }
            if !c.heading.is_finite() {
                return Err(TimeError::out_of_range(
                    "heading",
                    c.heading,
                    "a finite number (rad)",
                ));
            }
        }
        Ok(())
    }

    /// Highest frequency present [rad/s] (0 for calm water).
    pub fn omega_max(&self) -> f64 {
        self.components()
            .map_or(0.0, |c| c.omega.iter().copied().fold(0.0, f64::max))
    }
}

/// Complex excitation amplitudes `F_i = Γ(ω_i, β) A_i e^{iφ_i}` [N, N·m] of each component.
pub fn component_forces(hydro: &dyn Hydrodynamics, wave: &WaveInput) -> Vec<DVector<Complex64>> {
    match wave.components() {
        None => Vec::new(),
        Some(c) => (0..c.omega.len())
            .map(|i| {
                let g = hydro.excitation(c.omega[i], c.heading);
                let e = Complex64::from_polar(c.amplitude[i], c.phase[i]);
                g.map(|x| x * e)
            })
            .collect(),
    }
}

const PAD: usize = 4;
/// Samples between two re-seeds of the recurrence of [`cosine_series`] from `cos`.
pub(crate) const RESYNC: usize = 512;

/// Excitation sampled on the solver grid, with interpolation in between.
#[derive(Clone, Debug)]
pub(crate) struct ExcitationSeries {
    n: usize,
    h: f64,
    /// Row-major `[(k + PAD) * n + d]` for `t = k h`, `k = −PAD ..= steps + PAD`.
    data: Vec<f64>,
    ramp: Option<f64>,
    /// `f_e` at `t = (k + ½) h`, `k = 0 ..= steps`, from the interpolant.
    half: Vec<f64>,
}

/// `s_q = Σ_i a_i cos(ω_i (t₀ + q δ) + φ_i)` for `q = 0 .. len` (module docs, "Synthesis
/// cost"): the recurrence `u_{q+1} = 2 cos(ω_i δ) u_q − u_{q−1}` per component, re-seeded
/// from `cos` every [`RESYNC`] samples; components in lanes of four (zero-padded) and samples
/// in blocks of four, each block's sums kept in registers. Written out rather than taken
/// from an FFT: the components need not be commensurate with the grid (the chapter's start
/// at 0.1√6 rad/s is irrational), and the recurrence costs three flops per component and
/// sample with no transform length to round to.
pub(crate) fn cosine_series(
    amp: &[f64],
    omega: &[f64],
    phase: &[f64],
    t0: f64,
    delta: f64,
    len: usize,
) -> Vec<f64> {
    const L: usize = 4;
    let m = amp.len().min(omega.len()).min(phase.len());
    let chunks = m.div_ceil(L);
    let lane = |v: &[f64], c: usize| -> [f64; L] {
        std::array::from_fn(|l| v.get(c * L + l).copied().unwrap_or(0.0))
    };
    let a: Vec<[f64; L]> = (0..chunks).map(|c| lane(&amp[..m], c)).collect();
    let w: Vec<[f64; L]> = (0..chunks).map(|c| lane(&omega[..m], c)).collect();
    let ph: Vec<[f64; L]> = (0..chunks).map(|c| lane(&phase[..m], c)).collect();
    let c2: Vec<[f64; L]> = w
        .iter()
        .map(|wc| std::array::from_fn(|l| 2.0 * (wc[l] * delta).cos()))
        .collect();
    // u_{q−1} and u_q per component.
    let mut u0 = vec![[0.0f64; L]; chunks];
    let mut u1 = vec![[0.0f64; L]; chunks];
    let mut out = vec![0.0; len];
    let mut q = 0;
    while q < len {
        if q % RESYNC == 0 {
            // Re-seed u_{q−1}, u_q from cos; s_q directly.
            let t = t0 + q as f64 * delta;
            let mut s = 0.0;
            for c in 0..chunks {
                for l in 0..L {
                    u0[c][l] = a[c][l] * (w[c][l] * (t - delta) + ph[c][l]).cos();
                    u1[c][l] = a[c][l] * (w[c][l] * t + ph[c][l]).cos();
                    s += u1[c][l];
                }
            }
            out[q] = s;
            q += 1;
            continue;
        }
        // Up to four samples q .. q + B − 1 before the next re-seed or the end.
        let b = L.min(len - q).min(RESYNC - q % RESYNC);
        let mut acc = [[0.0f64; L]; L];
        if b == L {
            for ((cc, x0), x1) in c2.iter().zip(u0.iter_mut()).zip(u1.iter_mut()) {
                let (mut p, mut u) = (*x0, *x1);
                for accj in acc.iter_mut() {
                    let nx: [f64; L] = std::array::from_fn(|l| cc[l] * u[l] - p[l]);
                    for l in 0..L {
                        accj[l] += nx[l];
                    }
                    p = u;
                    u = nx;
                }
                *x0 = p;
                *x1 = u;
            }
        } else {
            for ((cc, x0), x1) in c2.iter().zip(u0.iter_mut()).zip(u1.iter_mut()) {
                let (mut p, mut u) = (*x0, *x1);
                for accj in acc.iter_mut().take(b) {
                    let nx: [f64; L] = std::array::from_fn(|l| cc[l] * u[l] - p[l]);
                    for l in 0..L {
                        accj[l] += nx[l];
                    }
                    p = u;
                    u = nx;
                }
                *x0 = p;
                *x1 = u;
            }
        }
        for (j, accj) in acc.iter().take(b).enumerate() {
            out[q + j] = (accj[0] + accj[1]) + (accj[2] + accj[3]);
        }
        q += b;
    }
    out
}

/// Lagrange weights of nodes `j = −3..=4` at the fractional position `theta`.
fn lagrange8(theta: f64) -> [f64; 8] {
    let mut w = [0.0; 8];
    for (a, wa) in w.iter_mut().enumerate() {
        let ja = a as f64 - 3.0;
        let mut p = 1.0;
        for b in 0..8 {
            if b != a {
                let jb = b as f64 - 3.0;
                p *= (theta - jb) / (ja - jb);
            }
        }
        *wa = p;
    }
    w
}

impl ExcitationSeries {
    /// `f_e` at `t = k h`, `k = −PAD ..= steps + PAD`, interpolated from a recorded
    /// excitation, which must cover `[0, steps h]` (and have `n` DOFs).
    pub(crate) fn from_record(
        n: usize,
        rec: &RecordedExcitation,
        h: f64,
        steps: usize,
        ramp: Option<f64>,
    ) -> Result<Self, TimeError> {
        if rec.force.len() != n {
            return Err(TimeError::Invalid(format!(
                "the excitation record has {} DOFs, the model {n}",
                rec.force.len()
            )));
        }
        let t_end = steps as f64 * h;
        let slack = 1e-6 * rec.step;
        if rec.start > slack || rec.end() < t_end - slack {
            return Err(TimeError::out_of_range(
                "duration",
                t_end,
                &format!(
                    "within the excitation record, which covers t = {} … {} s (the run needs \
                     0 … {t_end} s)",
                    rec.start,
                    rec.end()
                ),
            ));
        }
        let len = steps + 1 + 2 * PAD;
        let mut data = vec![0.0; len * n];
        for k in 0..len {
            let t = (k as f64 - PAD as f64) * h;
            for d in 0..n {
                data[k * n + d] = rec.at(d, t);
            }
        }
        Ok(Self::from_data(n, h, steps, data, ramp))
    }

    fn from_data(n: usize, h: f64, steps: usize, data: Vec<f64>, ramp: Option<f64>) -> Self {
        let w = lagrange8(0.5);
        let mut half = vec![0.0; (steps + 1) * n];
        for k in 0..=steps {
            let k0 = k + PAD - 3;
            for d in 0..n {
                let mut s = 0.0;
                for (j, wj) in w.iter().enumerate() {
                    s += wj * data[(k0 + j) * n + d];
                }
                half[k * n + d] = s;
            }
        }
        ExcitationSeries {
            n,
            h,
            data,
            half,
            ramp,
        }
    }

    /// Synthesise `f_e` at `t = k h`, `k = −PAD ..= steps + PAD`.
    pub(crate) fn new(
        n: usize,
        forces: &[DVector<Complex64>],
        omega: &[f64],
        h: f64,
        steps: usize,
        ramp: Option<f64>,
    ) -> Self {
        let len = steps + 1 + 2 * PAD;
        let mut data = vec![0.0; len * n];
        for d in 0..n {
            let amp: Vec<f64> = forces.iter().map(|f| f[d].norm()).collect();
            let psi: Vec<f64> = forces.iter().map(|f| f[d].arg()).collect();
            let series = cosine_series(&amp, omega, &psi, -(PAD as f64) * h, h, len);
            for (k, v) in series.into_iter().enumerate() {
                data[k * n + d] = v;
            }
        }
        // Half-step values from the 8-point interpolant, once.
        let w = lagrange8(0.5);
        let mut half = vec![0.0; (steps + 1) * n];
        for k in 0..=steps {
            let k0 = k + PAD - 3;
            for d in 0..n {
                let mut s = 0.0;
                for (j, wj) in w.iter().enumerate() {
                    s += wj * data[(k0 + j) * n + d];
                }
                half[k * n + d] = s;
            }
        }
        ExcitationSeries {
            n,
            h,
            data,
            half,
            ramp,
        }
    }

    #[inline]
    fn ramp_factor(&self, t: f64) -> f64 {
        match self.ramp {
            Some(tr) if t < tr => {
                if t <= 0.0 {
                    0.0
                } else {
                    0.5 * (1.0 - (std::f64::consts::PI * t / tr).cos())
                }
            }
            _ => 1.0,
        }
    }

    /// `f_e(t_step + τ)` for `0 ≤ τ ≤ h` into `out` (length n).
    #[inline]
    pub(crate) fn at(&self, step: usize, tau: f64, out: &mut [f64]) {
        let n = self.n;
        let t = step as f64 * self.h + tau;
        let r = self.ramp_factor(t);
        if tau == 0.0 {
            let base = (step + PAD) * n;
            for d in 0..n {
                out[d] = r * self.data[base + d];
            }
            return;
        }
        if tau == self.h {
            let base = (step + 1 + PAD) * n;
            for d in 0..n {
                out[d] = r * self.data[base + d];
            }
            return;
        }
        if tau == 0.5 * self.h {
            let base = step * n;
            for d in 0..n {
                out[d] = r * self.half[base + d];
            }
            return;
        }
        let w = lagrange8(tau / self.h);
        // Nodes step−3 ..= step+4 → indices (step − 3 + PAD) ..
        let k0 = step + PAD - 3;
        for d in 0..n {
            let mut s = 0.0;
            for (j, wj) in w.iter().enumerate() {
                s += wj * self.data[(k0 + j) * n + d];
            }
            out[d] = r * s;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn recurrence_matches_direct_sum_and_interpolation_is_accurate() {
        let omega: Vec<f64> = (0..225)
            .map(|i| 0.1 * 6f64.sqrt() + 0.01 * i as f64)
            .collect();
        let forces: Vec<DVector<Complex64>> = omega
            .iter()
            .enumerate()
            .map(|(i, _)| {
                DVector::from_element(
                    1,
                    Complex64::from_polar(1.0 + 0.01 * i as f64, 0.37 * i as f64),
                )
            })
            .collect();
        let h = 0.1;
        let steps = 20_000;
        let s = ExcitationSeries::new(1, &forces, &omega, h, steps, None);
        let direct = |t: f64| -> f64 {
            omega
                .iter()
                .zip(&forces)
                .map(|(w, f)| f[0].norm() * (w * t + f[0].arg()).cos())
                .sum()
        };
        let scale: f64 = forces.iter().map(|f| f[0].norm()).sum();
        let mut out = [0.0];
        let mut worst_node = 0.0f64;
        let mut worst_mid = 0.0f64;
        for k in (0..steps).step_by(37) {
            s.at(k, 0.0, &mut out);
            worst_node = worst_node.max((out[0] - direct(k as f64 * h)).abs() / scale);
            s.at(k, 0.5 * h, &mut out);
            worst_mid = worst_mid.max((out[0] - direct((k as f64 + 0.5) * h)).abs() / scale);
            s.at(k, 0.173 * h, &mut out);
            worst_mid = worst_mid.max((out[0] - direct((k as f64 + 0.173) * h)).abs() / scale);
        }
        assert!(worst_node < 1e-11, "node error {worst_node}");
        // ω_max h = 0.249: bound 1e-3 (ωh)^8 ≈ 1.5e-8.
        assert!(worst_mid < 2e-8, "interpolation error {worst_mid}");
    }

    /// Every sample of [`cosine_series`] — the blocks of four, the partial blocks before a
    /// re-seed and at the end, a component count that is not a multiple of four — against
    /// the direct sum of cosines.
    #[test]
    fn cosine_series_matches_the_direct_sum_at_every_sample() {
        for (m, len) in [(1usize, 3usize), (7, 1030), (13, 2 * RESYNC + 5)] {
            let omega: Vec<f64> = (0..m).map(|i| 0.3 + 0.11 * i as f64).collect();
            let amp: Vec<f64> = (0..m).map(|i| 1.0 + 0.5 * i as f64).collect();
            let phase: Vec<f64> = (0..m).map(|i| 0.7 * i as f64 - 1.0).collect();
            let (t0, delta) = (-0.35, 0.05);
            let s = cosine_series(&amp, &omega, &phase, t0, delta, len);
            assert_eq!(s.len(), len);
            let scale: f64 = amp.iter().sum();
            for (q, v) in s.iter().enumerate() {
                let t = t0 + q as f64 * delta;
                let d: f64 = (0..m)
                    .map(|i| amp[i] * (omega[i] * t + phase[i]).cos())
                    .sum();
                assert!((v - d).abs() < 1e-12 * scale, "m {m}, q {q}: {v} vs {d}");
            }
        }
    }
}
