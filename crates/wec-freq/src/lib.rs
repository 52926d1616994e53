//! Frequency-domain model of wave energy converters with linear PTOs (MODEL.md §2, §4, §6).
//!
//! A [`Device`] is any [`Hydrodynamics`] model (n DOFs of N bodies) with extra masses,
//! moorings and a list of linear PTOs, each acting along a direction `e` in DOF space: on
//! one DOF against the ground (`e` a unit vector) or on the relative motion of two bodies
//! (`e = e_i − e_j`, MODEL.md §6 (3.70)). The complex amplitudes solve
//!
//! `Z(ω) X = Γ(ω, β) A_w`,
//! `Z(ω) = −ω² (M + M_x + A(ω)) + iω (B(ω) + B_m + Σ_p C_p e_p e_pᵀ) + (C_h + K_m + Σ_p K_p e_p e_pᵀ)`,
//!
//! the n-DOF form of (3.18) and (3.74–3.75). Each PTO absorbs `P_p = ½ ω² C_p |e_pᵀ X|²` (3.30,
//! 3.77).
//!
//! Optimal control of one PTO uses its Thévenin equivalent: with that PTO removed, the
//! relative displacement `y = e_pᵀX` obeys `y = y_oc Z_s / (Z_s + Z_p)` with the source
//! impedance `Z_s = 1 / (e_pᵀ Z₀⁻¹ e_p)` and the PTO impedance `Z_p = K_p + iωC_p`. The power
//! `½ ω Im(Z_p) |y|²` is largest for `Z_p = −conj(Z_s)`, i.e. `K = −Re Z_s`, `C = Im Z_s / ω`
//! — for one heaving body exactly (3.34–3.35) — and, with K fixed,
//! `C = |Z_s + K| / ω`, the `C_opt` of MODEL.md §2.

#![warn(missing_docs)]

use nalgebra::{DMatrix, DVector};
use num_complex::Complex64;
use thiserror::Error;
use wec_hydro::Hydrodynamics;
use wec_waves::components::WaveComponents;
use wec_waves::dispersion::{regular_wave_power, wavenumber};

pub mod control;
pub mod drag;
pub mod multibody;
pub mod optim;

/// Errors of the frequency-domain model.
#[derive(Debug, Error)]
pub enum FreqError {
    /// A parameter outside its allowed range.
    #[error("{field} = {value} is out of range: {allowed}")]
    OutOfRange {
        /// Field or flag name.
        field: String,
        /// Value given.
        value: String,
        /// Allowed range in words.
        allowed: String,
    },
    /// A frequency outside the range of the hydrodynamic data.
    #[error("omega = {omega} rad/s is outside the hydrodynamic data ({lo} to {hi} rad/s)")]
    OutsideData {
        /// Requested frequency.
        omega: f64,
        /// Lowest tabulated frequency.
        lo: f64,
        /// Highest tabulated frequency.
        hi: f64,
    },
    /// The impedance matrix is singular (an undamped, unrestrained DOF at this frequency).
    #[error("the system is singular at omega = {0} rad/s (a DOF without damping or restoring)")]
    Singular(f64),
    /// Inconsistent sizes or references.
    #[error("{0}")]
    Invalid(String),
    /// An iteration (e.g. the drag linearisation, MODEL.md §9) did not converge.
    #[error(
        "{what} did not converge in {iterations} iterations: relative change {change:.3e} > \
         tolerance {tolerance:.1e} ({detail})"
    )]
    NotConverged {
        /// What was iterated.
        what: String,
        /// Iterations done.
        iterations: usize,
        /// The last relative change.
        change: f64,
        /// The tolerance asked for.
        tolerance: f64,
        /// The state at the end (numbers).
        detail: String,
    },
    /// Control limits that no PTO force can meet together ([`control`]).
    #[error("infeasible control limits: {constraints} cannot be met together ({detail})")]
    Infeasible {
        /// The limits, e.g. `"max_force = 1000 and max_stroke = 0.1"`.
        constraints: String,
        /// What the wave does without control, in words.
        detail: String,
    },
}

fn out_of_range(field: &str, value: f64, allowed: &str) -> FreqError {
    FreqError::OutOfRange {
        field: field.into(),
        value: value.to_string(),
        allowed: allowed.into(),
    }
}

impl From<wec_waves::RangeError> for FreqError {
    fn from(e: wec_waves::RangeError) -> Self {
        FreqError::OutOfRange {
            field: e.field,
            value: e.value,
            allowed: e.allowed,
        }
    }
}

fn require_positive(field: &str, v: f64) -> Result<f64, FreqError> {
    Ok(wec_waves::range::positive(field, v)?)
}

/// A linear PTO `f = −C ẏ − K y` acting along `direction` in DOF space, `y = eᵀ ξ`
/// (3.12, 3.70). The reaction `−e f` is applied to all DOFs of `e`.
#[derive(Clone, Debug, PartialEq)]
pub struct LinearPto {
    /// Name used in outputs.
    pub name: String,
    /// The direction `e` (length n): a unit vector for a PTO to the ground, `e_i − e_j`
    /// between two bodies.
    pub direction: DVector<f64>,
    /// Damping C [N·s/m or N·m·s/rad].
    pub damping: f64,
    /// Stiffness K [N/m or N·m/rad]; may be negative (reactive control).
    pub stiffness: f64,
}

/// The impedance matrix (3.18; (3.74)–(3.75) for several bodies)
/// `Z(ω) = −ω² M + iω C + K` [N/m, N, N·m/rad], with `M` the total inertia (body, extra and
/// added mass A(ω)), `C` the total linear damping (radiation B(ω), PTOs, moorings) and `K` the
/// total stiffness (hydrostatic, PTOs, moorings). The one impedance of the project: the
/// frequency domain ([`Device::impedance`]) and the time domain's frequency-domain comparison
/// (`wec_time::freq`) both call it.
pub fn impedance_matrix(
    omega: f64,
    mass: &DMatrix<f64>,
    damping: &DMatrix<f64>,
    stiffness: &DMatrix<f64>,
) -> DMatrix<Complex64> {
    let w2 = omega * omega;
    DMatrix::from_fn(mass.nrows(), mass.ncols(), |i, j| {
        Complex64::new(
            stiffness[(i, j)] - w2 * mass[(i, j)],
            omega * damping[(i, j)],
        )
    })
}

/// The damping and stiffness matrices `(Σ C_p e_p e_pᵀ, Σ K_p e_p e_pᵀ)` (n × n) of a set of
/// linear PTOs (3.12, 3.70), leaving out the PTO of index `skip` if given.
pub fn pto_matrices(
    ptos: &[LinearPto],
    n: usize,
    skip: Option<usize>,
) -> (DMatrix<f64>, DMatrix<f64>) {
    let mut c = DMatrix::zeros(n, n);
    let mut k = DMatrix::zeros(n, n);
    for (i, p) in ptos.iter().enumerate() {
        if Some(i) == skip {
            continue;
        }
        let eet = &p.direction * p.direction.transpose();
        c += &eet * p.damping;
        k += &eet * p.stiffness;
    }
    (c, k)
}

impl LinearPto {
    /// A PTO between DOF `dof` (0-based, of `n`) and the ground.
    pub fn on_dof(name: &str, n: usize, dof: usize, damping: f64, stiffness: f64) -> Self {
        let mut e = DVector::zeros(n);
        e[dof] = 1.0;
        LinearPto {
            name: name.into(),
            direction: e,
            damping,
            stiffness,
        }
    }

    /// A PTO on the relative motion `ξ_i − ξ_j` of two DOFs (3.70).
    pub fn between(name: &str, n: usize, i: usize, j: usize, damping: f64, stiffness: f64) -> Self {
        let mut e = DVector::zeros(n);
        e[i] = 1.0;
        e[j] = -1.0;
        LinearPto {
            name: name.into(),
            direction: e,
            damping,
            stiffness,
        }
    }
}

/// The frequency-domain model: hydrodynamics plus extra mass, moorings and linear PTOs.
#[derive(Clone)]
pub struct Device<'a> {
    /// Hydrodynamic model (coefficients, mass, hydrostatics).
    pub hydro: &'a dyn Hydrodynamics,
    /// Extra rigid mass/inertia added to the body mass matrix (n × n), e.g. the submerged
    /// mass `m1 + A1` of Exercise 3.2 [kg].
    pub extra_mass: DMatrix<f64>,
    /// Mooring (or any external) stiffness (n × n).
    pub mooring_stiffness: DMatrix<f64>,
    /// Mooring (or any external) linear damping (n × n).
    pub mooring_damping: DMatrix<f64>,
    /// Linear PTOs.
    pub ptos: Vec<LinearPto>,
    /// Wave heading β [rad].
    pub heading: f64,
}

/// Response of one PTO at one frequency.
#[derive(Clone, Debug, PartialEq)]
pub struct PtoResponse {
    /// Complex amplitude of the PTO stroke `y = eᵀX` [m or rad].
    pub displacement: Complex64,
    /// Complex PTO force `−(K + iωC) y` [N].
    pub force: Complex64,
    /// Mean absorbed power `½ ω² C |y|²` [W] (3.30, 3.77).
    pub power: f64,
}

/// The complex response at one frequency for a regular wave of amplitude `amplitude`.
#[derive(Clone, Debug, PartialEq)]
pub struct Response {
    /// Angular frequency ω [rad/s].
    pub omega: f64,
    /// Wave amplitude A_w [m].
    pub amplitude: f64,
    /// Excitation force amplitudes `F_e = Γ A_w` [N] (3.18).
    pub excitation: DVector<Complex64>,
    /// Displacement amplitudes X [m, rad].
    pub displacement: DVector<Complex64>,
    /// Velocity amplitudes `U = iωX` [m/s, rad/s].
    pub velocity: DVector<Complex64>,
    /// Per-PTO results, in the order of [`Device::ptos`].
    pub ptos: Vec<PtoResponse>,
    /// Total mean absorbed power Σ P_p [W].
    pub power: f64,
}

impl<'a> Device<'a> {
    /// A device with no PTO, no mooring and no extra mass.
    pub fn new(hydro: &'a dyn Hydrodynamics) -> Self {
        let n = hydro.n_dofs();
        Device {
            hydro,
            extra_mass: DMatrix::zeros(n, n),
            mooring_stiffness: DMatrix::zeros(n, n),
            mooring_damping: DMatrix::zeros(n, n),
            ptos: Vec::new(),
            heading: 0.0,
        }
    }

    /// Number of DOFs.
    pub fn n(&self) -> usize {
        self.hydro.n_dofs()
    }

    /// A device with one PTO on DOF 0 against the ground: the single heaving body of (3.18).
    pub fn single(hydro: &'a dyn Hydrodynamics, damping: f64, stiffness: f64) -> Self {
        let mut d = Device::new(hydro);
        let n = d.n();
        d.ptos
            .push(LinearPto::on_dof("pto", n, 0, damping, stiffness));
        d
    }

    /// Check sizes and parameters.
    pub fn validate(&self) -> Result<(), FreqError> {
        let n = self.n();
        let sq = |m: &DMatrix<f64>| m.nrows() == n && m.ncols() == n;
        if !(sq(&self.extra_mass) && sq(&self.mooring_stiffness) && sq(&self.mooring_damping)) {
            return Err(FreqError::Invalid(format!(
                "extra mass and mooring matrices must be {n}×{n}"
            )));
        }
        for p in &self.ptos {
            if p.direction.len() != n {
                return Err(FreqError::Invalid(format!(
                    "PTO '{}' has a direction of length {} for {n} DOFs",
                    p.name,
                    p.direction.len()
                )));
            }
            if !(p.damping.is_finite() && p.damping >= 0.0) {
                return Err(out_of_range(
                    &format!("PTO '{}' damping", p.name),
                    p.damping,
                    "a finite number >= 0",
                ));
            }
            if !p.stiffness.is_finite() {
                return Err(out_of_range(
                    &format!("PTO '{}' stiffness", p.name),
                    p.stiffness,
                    "a finite number",
                ));
            }
        }
        Ok(())
    }

    fn check_omega(&self, omega: f64) -> Result<(), FreqError> {
        require_positive("omega", omega)?;
        let (lo, hi) = self.hydro.omega_range();
        let slack = 1e-9 * hi.min(1e9);
        if omega < lo - slack || omega > hi + slack {
            return Err(FreqError::OutsideData { omega, lo, hi });
        }
        Ok(())
    }

    /// The impedance without the PTOs listed in `skip` (indices).
    fn impedance_skipping(&self, omega: f64, skip: Option<usize>) -> DMatrix<Complex64> {
        let a = self.hydro.added_mass(omega);
        let b = self.hydro.radiation_damping(omega);
        let m = self.hydro.mass() + &self.extra_mass + a;
        let (cp, kp) = pto_matrices(&self.ptos, self.n(), skip);
        let c = b + &self.mooring_damping + cp;
        let k = self.hydro.hydrostatic_stiffness() + &self.mooring_stiffness + kp;
        impedance_matrix(omega, &m, &c, &k)
    }

    /// The impedance matrix `Z(ω)` (see the crate docs; (3.18), (3.74–3.75)).
    pub fn impedance(&self, omega: f64) -> DMatrix<Complex64> {
        self.impedance_skipping(omega, None)
    }

    /// Excitation force per unit amplitude Γ(ω, β) [N/m].
    pub fn excitation(&self, omega: f64) -> DVector<Complex64> {
        self.hydro.excitation(omega, self.heading)
    }

    /// Response to a regular wave of amplitude `amplitude` [m] at frequency `omega` [rad/s].
    pub fn respond(&self, omega: f64, amplitude: f64) -> Result<Response, FreqError> {
        self.check_omega(omega)?;
        if !(amplitude.is_finite() && amplitude >= 0.0) {
            return Err(out_of_range("amplitude", amplitude, "a finite number >= 0"));
        }
        let z = self.impedance(omega);
        let fe = self.excitation(omega) * Complex64::from(amplitude);
        let x = solve(z, &fe).ok_or(FreqError::Singular(omega))?;
        Ok(self.response_from(omega, amplitude, fe, x))
    }

    fn response_from(
        &self,
        omega: f64,
        amplitude: f64,
        fe: DVector<Complex64>,
        x: DVector<Complex64>,
    ) -> Response {
        let iw = Complex64::new(0.0, omega);
        let velocity = x.map(|v| v * iw);
        let ptos: Vec<PtoResponse> = self
            .ptos
            .iter()
            .map(|p| {
                let y: Complex64 = p
                    .direction
                    .iter()
                    .zip(x.iter())
                    .map(|(e, xi)| xi * *e)
                    .sum();
                PtoResponse {
                    displacement: y,
                    force: -(Complex64::new(p.stiffness, omega * p.damping)) * y,
                    power: 0.5 * omega * omega * p.damping * y.norm_sqr(),
                }
            })
            .collect();
        let power = ptos.iter().map(|p| p.power).sum();
        Response {
            omega,
            amplitude,
            excitation: fe,
            displacement: x,
            velocity,
            ptos,
            power,
        }
    }

    /// Upper bound of the mean power over all linear controls of all DOFs:
    /// `P_max = ⅛ F_eᴴ B⁻¹ F_e` [W]; for one DOF `|F_e|²/(8B)` (3.37). Returns `None` when B
    /// is singular (e.g. a DOF that radiates no waves).
    pub fn power_max(&self, omega: f64, amplitude: f64) -> Result<Option<f64>, FreqError> {
        self.check_omega(omega)?;
        let b = self.hydro.radiation_damping(omega).map(Complex64::from);
        let fe = self.excitation(omega) * Complex64::from(amplitude);
        Ok(solve(b, &fe).map(|y| {
            let s: Complex64 = fe.iter().zip(y.iter()).map(|(f, v)| f.conj() * v).sum();
            0.125 * s.re
        }))
    }

    /// Thévenin equivalent seen by PTO `p`: the source impedance `Z_s` and the open-circuit
    /// stroke `y_oc` (per the device's excitation at amplitude `amplitude`).
    pub fn thevenin(
        &self,
        omega: f64,
        amplitude: f64,
        p: usize,
    ) -> Result<(Complex64, Complex64), FreqError> {
        self.check_omega(omega)?;
        let pto = self
            .ptos
            .get(p)
            .ok_or_else(|| FreqError::Invalid(format!("no PTO with index {p}")))?;
        let z0 = self.impedance_skipping(omega, Some(p));
        let e = pto.direction.map(Complex64::from);
        let fe = self.excitation(omega) * Complex64::from(amplitude);
        let lu = z0.lu();
        let ze = lu.solve(&e).ok_or(FreqError::Singular(omega))?;
        let zf = lu.solve(&fe).ok_or(FreqError::Singular(omega))?;
        let s: Complex64 = e.iter().zip(ze.iter()).map(|(a, b)| a * b).sum();
        let y_oc: Complex64 = e.iter().zip(zf.iter()).map(|(a, b)| a * b).sum();
        if s.norm() == 0.0 {
            return Err(FreqError::Singular(omega));
        }
        Ok((Complex64::new(1.0, 0.0) / s, y_oc))
    }

    /// The damping of PTO `p` that maximises its power at `omega` with its stiffness fixed:
    /// `C = |Z_s + K| / ω` (the `C_opt` of MODEL.md §2). Returns the damping [N·s/m].
    pub fn optimal_damping(&self, omega: f64, p: usize) -> Result<f64, FreqError> {
        let (zs, _) = self.thevenin(omega, 1.0, p)?;
        let k = self.ptos[p].stiffness;
        Ok((zs + k).norm() / omega)
    }

    /// The reactive optimum of PTO `p`: `K = −Re Z_s`, `C = Im Z_s / ω`; for one heaving body
    /// `C = B` and `K = ω²(m + A) − ρgS` (3.34–3.35). Returns `(C, K)`.
    pub fn optimal_reactive(&self, omega: f64, p: usize) -> Result<(f64, f64), FreqError> {
        let (zs, _) = self.thevenin(omega, 1.0, p)?;
        if zs.im <= 0.0 {
            return Err(FreqError::Invalid(format!(
                "PTO {p} sees no radiation damping at omega = {omega} rad/s: no optimum"
            )));
        }
        Ok((zs.im / omega, -zs.re))
    }

    /// Mean power of the linear system in an irregular sea (3.63–3.64):
    /// `P = Σ_i P(ω_i; A_i)`, the sum over the components of their regular-wave powers [W].
    pub fn irregular_power(&self, sea: &WaveComponents) -> Result<IrregularPower, FreqError> {
        let mut per_pto = vec![0.0; self.ptos.len()];
        let mut variance = DVector::<f64>::zeros(self.n());
        for (&w, &a) in sea.omega.iter().zip(&sea.amplitude) {
            let r = self.respond(w, a)?;
            for (acc, p) in per_pto.iter_mut().zip(&r.ptos) {
                *acc += p.power;
            }
            for (v, x) in variance.iter_mut().zip(r.displacement.iter()) {
                *v += 0.5 * x.norm_sqr();
            }
        }
        Ok(IrregularPower {
            power: per_pto.iter().sum(),
            per_pto,
            displacement_std: variance.map(f64::sqrt),
        })
    }

    /// The damping of PTO `p` that maximises the irregular-sea mean power (3.63), searched by
    /// Brent's method on `ln C` over `[C_lo, C_hi]` = `[1e-3, 1e3] ×` the regular-wave optimum
    /// at the sea's energy-weighted mean frequency. Returns `(C, P)`.
    pub fn optimal_damping_irregular(
        &self,
        sea: &WaveComponents,
        p: usize,
    ) -> Result<(f64, f64), FreqError> {
        if p >= self.ptos.len() {
            return Err(FreqError::Invalid(format!("no PTO with index {p}")));
        }
        if sea.omega.is_empty() {
            return Err(FreqError::Invalid("the sea state has no components".into()));
        }
        let m0: f64 = sea.amplitude.iter().map(|a| a * a).sum();
        let wbar = sea
            .omega
            .iter()
            .zip(&sea.amplitude)
            .map(|(w, a)| w * a * a)
            .sum::<f64>()
            / m0.max(f64::MIN_POSITIVE);
        let c0 = self.optimal_damping(wbar, p)?.max(1e-6);
        let mut dev = self.clone();
        let mut err = None;
        let (lnc, neg) = optim::brent_min(
            |lnc| {
                dev.ptos[p].damping = lnc.exp();
                match dev.irregular_power(sea) {
                    Ok(r) => -r.power,
                    Err(e) => {
                        err.get_or_insert(e);
                        f64::INFINITY
                    }
                }
            },
            (c0 * 1e-3).ln(),
            (c0 * 1e3).ln(),
            1e-7,
        );
        if let Some(e) = err {
            return Err(e);
        }
        Ok((lnc.exp(), -neg))
    }
}

/// Mean power and motion statistics in an irregular sea.
#[derive(Clone, Debug, PartialEq)]
pub struct IrregularPower {
    /// Total mean absorbed power [W] (3.63).
    pub power: f64,
    /// Per PTO [W].
    pub per_pto: Vec<f64>,
    /// Standard deviation of each DOF's displacement, `√(Σ |X_i|²/2)` [m, rad].
    pub displacement_std: DVector<f64>,
}

/// Solve `z x = f` by LU; `None` when singular or not finite.
fn solve(z: DMatrix<Complex64>, f: &DVector<Complex64>) -> Option<DVector<Complex64>> {
    if z.nrows() == 1 {
        let d = z[(0, 0)];
        return (d.norm() > 0.0)
            .then(|| f.map(|v| v / d))
            .filter(|x| x[0].is_finite());
    }
    z.lu()
        .solve(f)
        .filter(|x| x.iter().all(|v| v.re.is_finite() && v.im.is_finite()))
}

/// Energy flux per metre of crest of a regular wave [W/m] (MODEL.md §1), for the device's
/// water depth, density and gravity.
pub fn wave_power_per_metre(hydro: &dyn Hydrodynamics, omega: f64, amplitude: f64) -> f64 {
    regular_wave_power(
        amplitude,
        omega,
        hydro.depth(),
        hydro.density(),
        hydro.gravity(),
    )
}

/// Capture (absorption) width `L = P / P_wave` [m] (3.38).
pub fn capture_width(hydro: &dyn Hydrodynamics, power: f64, omega: f64, amplitude: f64) -> f64 {
    power / wave_power_per_metre(hydro, omega, amplitude)
}

/// Largest capture width of an axisymmetric body in heave, `L_max = 1/k = λ/2π` [m] (3.42).
pub fn max_capture_width_heave(hydro: &dyn Hydrodynamics, omega: f64) -> f64 {
    1.0 / wavenumber(omega, hydro.depth(), hydro.gravity())
}

/// Largest mean power of an axisymmetric heaving body, `P_max = ρ g² D A_w² / (4 ω k)` [W]
/// (3.41); deep water `ρ g³ A_w² / (4ω³)`.
pub fn max_power_axisymmetric_heave(hydro: &dyn Hydrodynamics, omega: f64, amplitude: f64) -> f64 {
    let g = hydro.gravity();
    let k = wavenumber(omega, hydro.depth(), g);
    let d = wec_waves::dispersion::depth_factor(k, hydro.depth());
    hydro.density() * g * g * d * amplitude * amplitude / (4.0 * omega * k)
}

/// The size parameter `s` (e.g. a hemisphere's radius) in `[lo, hi]` at which a body built by
/// `make(s)` resonates at `omega` with PTO 0 of stiffness `stiffness` and no damping (the
/// real part of the source impedance vanishes, (3.34)); then `C = Im Z_s/ω` gives `P = P_max`
/// (3.35). Returns `(s, C)`. Exercise 3.1.
pub fn resonant_size<H: Hydrodynamics>(
    make: impl Fn(f64) -> Result<H, FreqError>,
    omega: f64,
    stiffness: f64,
    lo: f64,
    hi: f64,
) -> Result<(f64, f64), FreqError> {
    require_positive("omega", omega)?;
    let re_zs = |s: f64| -> Result<f64, FreqError> {
        let h = make(s)?;
        let d = Device::single(&h, 0.0, stiffness);
        Ok((d.thevenin(omega, 1.0, 0)?.0 + stiffness).re)
    };
    let mut err = None;
    let s = optim::brent_root(
        |s| match re_zs(s) {
            Ok(v) => v,
            Err(e) => {
                err.get_or_insert(e);
                f64::NAN
            }
        },
        lo,
        hi,
        1e-10 * hi,
    );
    if let Some(e) = err {
        return Err(e);
    }
    let s = s.ok_or_else(|| {
        FreqError::Invalid(format!(
            "no size in [{lo}, {hi}] resonates at omega = {omega} rad/s"
        ))
    })?;
    let h = make(s)?;
    let c = Device::single(&h, 0.0, stiffness).optimal_damping(omega, 0)?;
    Ok((s, c))
}

impl Device<'_> {
    /// The extra rigid mass on DOF `dof` (≥ 0) and the damping of PTO `p` that together
    /// maximise the power at `omega` (Exercise 3.2): the mass that makes `Re(Z_s) + K = 0`
    /// (resonance), then `C = Im Z_s / ω`. When even zero extra mass is too heavy
    /// (`Re Z_s + K < 0`), the mass is 0 and C is the fixed-K optimum. Returns `(M, C)`.
    pub fn optimal_extra_mass(
        &self,
        omega: f64,
        p: usize,
        dof: usize,
    ) -> Result<(f64, f64), FreqError> {
        if dof >= self.n() {
            return Err(FreqError::Invalid(format!("no DOF with index {dof}")));
        }
        let k = self
            .ptos
            .get(p)
            .ok_or_else(|| FreqError::Invalid(format!("no PTO with index {p}")))?
            .stiffness;
        let with_mass = |m: f64| {
            let mut d = self.clone();
            d.extra_mass[(dof, dof)] += m;
            d
        };
        let f = |m: f64| -> Result<f64, FreqError> {
            Ok((with_mass(m).thevenin(omega, 1.0, p)?.0 + k).re)
        };
        let f0 = f(0.0)?;
        if f0 <= 0.0 {
            return Ok((0.0, with_mass(0.0).optimal_damping(omega, p)?));
        }
        // Upper bracket: grow until the real part changes sign.
        let mut hi = self.hydro.mass()[(dof, dof)].abs().max(1.0);
        let mut tries = 0;
        while f(hi)? > 0.0 {
            hi *= 4.0;
            tries += 1;
            if tries > 60 {
                return Err(FreqError::Invalid("no extra mass brings resonance".into()));
            }
        }
        let mut err = None;
        let m = optim::brent_root(
            |m| match f(m) {
                Ok(v) => v,
                Err(e) => {
                    err.get_or_insert(e);
                    f64::NAN
                }
            },
            0.0,
            hi,
            1e-12 * hi,
        );
        if let Some(e) = err {
            return Err(e);
        }
        let m = m.ok_or_else(|| FreqError::Invalid("no extra mass brings resonance".into()))?;
        Ok((m, with_mass(m).optimal_damping(omega, p)?))
    }
}
