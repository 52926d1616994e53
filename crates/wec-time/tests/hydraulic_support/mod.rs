//! An independent reference integrator for one heaving body with a Coulomb-type PTO
//! (constant Φ or the hydraulic circuit), used to cross-check the library solver.
//!
//! Method: Cummins (3.52) with the radiation convolution `μ(t) = ∫₀^W g_r(s) ξ'(t−s) ds` by
//! the trapezoidal rule on the step grid (`dt`), `g_r` from (3.51) by Simpson's rule in ω.
//! Over a step μ is linear in t between its grid values; the end value depends on the end
//! velocity, so each step is a predictor (linear extrapolation of μ) followed by two
//! corrections. Inside a step the body, the HP gas volume and the quadratures of every
//! time average are integrated by RK4 on `ns` substeps, with exact event handling:
//! a zero crossing of ξ' is located on the cubic Hermite interpolant of the substep and
//! the integration restarts from it; a held body is released at the root of
//! `|f_h| − RΦ`, located by bisection. While held, ξ and ξ' = 0 are exact.
//!
//! Test-only: slow and simple, written separately from the library code on purpose.

#![allow(dead_code)]

use std::f64::consts::PI;

use wec_hydro::hemisphere::Hemisphere;
use wec_time::hydraulic::{GasCharge, HydraulicConfig, HydraulicError};
use wec_waves::WaveComponents;

/// The PTO of a reference run.
#[derive(Clone, Copy, Debug)]
pub enum RefPto {
    /// Constant Coulomb force Φ [N] with release factor R.
    Coulomb { force: f64, r: f64 },
    /// The hydraulic circuit with a given charge and initial HP gas volume.
    Hydraulic {
        config: HydraulicConfig,
        charge: GasCharge,
        vol1: f64,
    },
}

/// Time averages of a reference run.
#[derive(Clone, Copy, Debug, Default)]
pub struct RefSummary {
    pub duration: f64,
    pub mean_power: f64,
    pub machine_power: f64,
    pub machine_power_std: f64,
    pub p1_mean: f64,
    pub p2_mean: f64,
    pub t1_mean: f64,
    pub t2_mean: f64,
    pub held_fraction: f64,
    pub max_displacement: f64,
    pub stored_energy_change: f64,
    pub energy_balance_error: f64,
    pub ram_flow_mean: f64,
}

/// Settings.
#[derive(Clone, Copy, Debug)]
pub struct RefSettings {
    pub dt: f64,
    pub substeps: usize,
    pub memory: f64,
    pub duration: f64,
    /// Averages start at this time [s].
    pub warmup: f64,
    /// Upper limit of the ω integral of g_r (3.51) [rad/s]; `None`: ka = 60.
    pub omega_max: Option<f64>,
    /// Crude events for a what-if study: stops and releases only at substep ends.
    pub naive_events: bool,
}

impl Default for RefSettings {
    fn default() -> Self {
        RefSettings {
            dt: 0.1,
            substeps: 2,
            memory: 40.0,
            duration: 7200.0,
            warmup: 0.0,
            omega_max: None,
            naive_events: false,
        }
    }
}

/// Memory function g_r(k dt), k = 0..=n, by Simpson in ω up to ka = 60.
pub fn memory_kernel(h: &Hemisphere, dt: f64, window: f64, omega_max: Option<f64>) -> Vec<f64> {
    let n = (window / dt).round() as usize;
    let w_max = omega_max.unwrap_or_else(|| h.omega_from_ka(60.0));
    let m = 24000usize; // even
    let dw = w_max / m as f64;
    let b: Vec<f64> = (0..=m).map(|i| h.damping_heave(i as f64 * dw)).collect();
    (0..=n)
        .map(|k| {
            let s = k as f64 * dt;
            let mut acc = 0.0;
            for (i, &bi) in b.iter().enumerate() {
                let wgt = if i == 0 || i == m {
                    1.0
                } else if i % 2 == 1 {
                    4.0
                } else {
                    2.0
                };
                acc += wgt * bi * (i as f64 * dw * s).cos();
            }
            2.0 / PI * acc * dw / 3.0
        })
        .collect()
}

struct Excitation {
    amp: Vec<f64>,
    omega: Vec<f64>,
    phase: Vec<f64>,
    /// f_e on the grid of spacing `hgrid`.
    grid: Vec<f64>,
    hgrid: f64,
}

impl Excitation {
    fn new(h: &Hemisphere, waves: &WaveComponents, hgrid: f64, t_end: f64) -> Self {
        let amp: Vec<f64> = waves
            .omega
            .iter()
            .zip(&waves.amplitude)
            .map(|(&w, &a)| h.excitation_heave(w) * a)
            .collect();
        let n = (t_end / hgrid).ceil() as usize + 4;
        // Phasor recurrence z_i(t + h) = z_i(t) e^{iω_i h}, re-seeded every 256 points.
        let mut grid = vec![0.0; n + 1];
        let mut re = vec![0.0; amp.len()];
        let mut im = vec![0.0; amp.len()];
        let (cr, ci): (Vec<f64>, Vec<f64>) = waves
            .omega
            .iter()
            .map(|&w| ((w * hgrid).cos(), (w * hgrid).sin()))
            .unzip();
        for (j, g) in grid.iter_mut().enumerate() {
            if j % 256 == 0 {
                let t = j as f64 * hgrid;
                for i in 0..amp.len() {
                    let th = waves.omega[i] * t + waves.phase[i];
                    re[i] = amp[i] * th.cos();
                    im[i] = amp[i] * th.sin();
                }
            }
            *g = re.iter().sum();
            for i in 0..amp.len() {
                let r = re[i] * cr[i] - im[i] * ci[i];
                im[i] = re[i] * ci[i] + im[i] * cr[i];
                re[i] = r;
            }
        }
        Excitation {
            amp,
            omega: waves.omega.clone(),
            phase: waves.phase.clone(),
            grid,
            hgrid,
        }
    }

    fn at(&self, t: f64) -> f64 {
        let x = t / self.hgrid;
        let j = x.round();
        if (x - j).abs() < 1e-9 && j >= 0.0 && (j as usize) < self.grid.len() {
            return self.grid[j as usize];
        }
        self.amp
            .iter()
            .zip(&self.omega)
            .zip(&self.phase)
            .map(|((a, w), p)| a * (w * t + p).cos())
            .sum()
    }
}

// State: ξ, ξ', V1, E_abs, E_m, E_m², ∫p1, ∫p2, ∫T1, ∫T2, ∫q, t_held.
const NY: usize = 12;
type Y = [f64; NY];

#[derive(Clone, Copy, PartialEq, Debug)]
enum Mode {
    Slip(f64),
    Held,
}

struct Model<'a> {
    mass: f64,
    stiff: f64,
    exc: &'a Excitation,
    pto: RefPto,
    /// μ(t) = mu0 + (t − t0) mu_slope on the current step.
    mu0: f64,
    t0: f64,
    mu_slope: f64,
    naive: bool,
}

impl Model<'_> {
    fn mu(&self, t: f64) -> f64 {
        self.mu0 + (t - self.t0) * self.mu_slope
    }
    fn phi_r(&self, vol1: f64) -> (f64, f64) {
        match self.pto {
            RefPto::Coulomb { force, r } => (force, r),
            RefPto::Hydraulic { config, charge, .. } => {
                (config.coulomb_force(&charge, vol1), config.latching_r)
            }
        }
    }
    fn f_h(&self, t: f64, y: &Y) -> f64 {
        self.exc.at(t) - self.stiff * y[0] - self.mu(t)
    }
    fn rhs(&self, t: f64, y: &Y, mode: Mode) -> Y {
        let mut d = [0.0; NY];
        let v = if mode == Mode::Held { 0.0 } else { y[1] };
        let (phi, _) = self.phi_r(y[2]);
        match mode {
            Mode::Slip(s) => {
                d[0] = v;
                d[1] = (self.f_h(t, y) - s * phi) / self.mass;
            }
            Mode::Held => {
                d[11] = 1.0;
            }
        }
        d[3] = phi * v.abs();
        if let RefPto::Hydraulic { config, charge, .. } = self.pto {
            let acc = &config.accumulators;
            let (p1, p2) = acc.pressures(&charge, y[2]);
            let (t1, t2) = acc.temperatures(&charge, y[2]);
            let q = config.ram_flow(v);
            let qm = config.machine.flow(config.ram_area, p1 - p2);
            d[2] = qm - q;
            let pm = (p1 - p2).max(0.0) * qm;
            d[4] = pm;
            d[5] = pm * pm;
            d[6] = p1;
            d[7] = p2;
            d[8] = t1;
            d[9] = t2;
            d[10] = q;
        }
        d
    }
    fn rk4(&self, t: f64, y: &Y, h: f64, mode: Mode) -> Y {
        let add = |a: &Y, b: &Y, s: f64| {
            let mut o = *a;
            for i in 0..NY {
                o[i] += s * b[i];
            }
            o
        };
        let k1 = self.rhs(t, y, mode);
        let k2 = self.rhs(t + 0.5 * h, &add(y, &k1, 0.5 * h), mode);
        let k3 = self.rhs(t + 0.5 * h, &add(y, &k2, 0.5 * h), mode);
        let k4 = self.rhs(t + h, &add(y, &k3, h), mode);
        let mut o = *y;
        for i in 0..NY {
            o[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
        if mode == Mode::Held {
            o[1] = 0.0;
        }
        o
    }

    /// Mode at a point where the body is still (ξ' = 0): held or slipping towards f_h.
    fn mode_at_rest(&self, t: f64, y: &Y) -> Mode {
        let (phi, r) = self.phi_r(y[2]);
        let fh = self.f_h(t, y);
        if fh.abs() <= r * phi {
            Mode::Held
        } else {
            Mode::Slip(fh.signum())
        }
    }

    /// Advance from (t, y, mode) by h with event handling.
    fn advance(&self, mut t: f64, mut y: Y, mut mode: Mode, h: f64) -> (Y, Mode) {
        let t_end = t + h;
        let mut guard = 0;
        while t_end - t > 1e-12 {
            guard += 1;
            assert!(guard < 100, "event loop at t = {t}");
            let hh = t_end - t;
            match mode {
                Mode::Slip(s) => {
                    let y1 = self.rk4(t, &y, hh, mode);
                    if y1[1] * s > 0.0 {
                        y = y1;
                        t = t_end;
                    } else if self.naive {
                        y = y1;
                        y[1] = 0.0;
                        t = t_end;
                        mode = self.mode_at_rest(t, &y);
                    } else {
                        // Root of ξ' on the cubic Hermite interpolant.
                        let a0 = self.rhs(t, &y, mode)[1];
                        let a1 = self.rhs(t_end, &y1, mode)[1];
                        let (v0, v1) = (y[1], y1[1]);
                        let herm = |x: f64| {
                            let x2 = x * x;
                            let x3 = x2 * x;
                            (2.0 * x3 - 3.0 * x2 + 1.0) * v0
                                + (x3 - 2.0 * x2 + x) * hh * a0
                                + (-2.0 * x3 + 3.0 * x2) * v1
                                + (x3 - x2) * hh * a1
                        };
                        let (mut lo, mut hi) = (0.0, 1.0);
                        for _ in 0..60 {
                            let mid = 0.5 * (lo + hi);
                            if herm(mid) * s > 0.0 {
                                lo = mid;
                            } else {
                                hi = mid;
                            }
                        }
                        let te = t + hi * hh;
                        if te - t > 1e-12 {
                            y = self.rk4(t, &y, te - t, mode);
                        }
                        y[1] = 0.0;
                        t = te;
                        mode = self.mode_at_rest(t, &y);
                        if let Mode::Slip(s2) = mode {
                            if s2 == s {
                                // Numerical graze: keep moving the same way.
                                mode = Mode::Slip(s);
                            }
                        }
                    }
                }
                Mode::Held => {
                    let y1 = self.rk4(t, &y, hh, mode);
                    let release = |tt: f64, yy: &Y| {
                        let (phi, r) = self.phi_r(yy[2]);
                        self.f_h(tt, yy).abs() - r * phi
                    };
                    if release(t_end, &y1) <= 0.0 {
                        y = y1;
                        t = t_end;
                    } else if self.naive {
                        y = y1;
                        t = t_end;
                        mode = Mode::Slip(self.f_h(t, &y).signum());
                    } else {
                        let (mut lo, mut hi) = (0.0, hh);
                        for _ in 0..50 {
                            let mid = 0.5 * (lo + hi);
                            let ym = self.rk4(t, &y, mid, mode);
                            if release(t + mid, &ym) > 0.0 {
                                hi = mid;
                            } else {
                                lo = mid;
                            }
                        }
                        if hi > 1e-12 {
                            y = self.rk4(t, &y, hi, mode);
                        }
                        t += hi;
                        mode = Mode::Slip(self.f_h(t, &y).signum());
                    }
                }
            }
        }
        (y, mode)
    }
}

/// Run the reference model of the hemisphere `h` in `waves`.
pub fn simulate(
    h: &Hemisphere,
    waves: &WaveComponents,
    pto: RefPto,
    set: &RefSettings,
) -> Result<RefSummary, HydraulicError> {
    let dt = set.dt;
    let ns = set.substeps.max(1);
    let hs = dt / ns as f64;
    let kernel = memory_kernel(h, dt, set.memory, set.omega_max);
    let nk = kernel.len();
    let exc = Excitation::new(h, waves, 0.5 * hs, set.duration + dt);
    let mass = h.mass() + 0.5 * h.mass();
    let mut model = Model {
        mass,
        stiff: h.stiffness(),
        exc: &exc,
        pto,
        mu0: 0.0,
        t0: 0.0,
        mu_slope: 0.0,
        naive: set.naive_events,
    };
    let nsteps = (set.duration / dt).round() as usize;
    let nwarm = (set.warmup / dt).round() as usize;
    let mut vhist: Vec<f64> = Vec::with_capacity(nsteps + 1);
    let mut y: Y = [0.0; NY];
    if let RefPto::Hydraulic { vol1, .. } = pto {
        y[2] = vol1;
    }
    vhist.push(0.0);
    let mut mode = Mode::Held;
    let mut mu_prev = 0.0;
    let mut mu_now = 0.0;
    let mut y_warm = y;
    let mut max_disp: f64 = 0.0;
    let hist_part = |vh: &Vec<f64>, n1: usize| -> f64 {
        // Σ over k ≥ 1 of trapezoid weights × g_k v_{n1−k}.
        let mut acc = 0.0;
        let kmax = (nk - 1).min(n1);
        for k in 1..=kmax {
            let w = if k == nk - 1 { 0.5 } else { 1.0 };
            acc += w * kernel[k] * vh[n1 - k];
        }
        acc * dt
    };
    for n in 0..nsteps {
        let t = n as f64 * dt;
        let hist = hist_part(&vhist, n + 1);
        let mut mu_next = 2.0 * mu_now - mu_prev;
        let mut out = (y, mode);
        for _ in 0..3 {
            model.mu0 = mu_now;
            model.t0 = t;
            model.mu_slope = (mu_next - mu_now) / dt;
            let (mut yy, mut md) = (y, mode);
            for j in 0..ns {
                let (a, b) = model.advance(t + j as f64 * hs, yy, md, hs);
                yy = a;
                md = b;
            }
            out = (yy, md);
            mu_next = hist + 0.5 * dt * kernel[0] * yy[1];
        }
        y = out.0;
        mode = out.1;
        if let RefPto::Hydraulic { config, charge, .. } = pto {
            wec_time::hydraulic::check_gas(&config, &charge, t + dt, y[2])?;
        }
        vhist.push(y[1]);
        mu_prev = mu_now;
        mu_now = mu_next;
        if n + 1 == nwarm {
            y_warm = y;
        }
        if n + 1 > nwarm {
            max_disp = max_disp.max(y[0].abs());
        }
    }
    let dur = (nsteps - nwarm) as f64 * dt;
    let d = |i: usize| (y[i] - y_warm[i]) / dur;
    let mut s = RefSummary {
        duration: dur,
        mean_power: d(3),
        machine_power: d(4),
        machine_power_std: (d(5) - d(4) * d(4)).max(0.0).sqrt(),
        p1_mean: d(6),
        p2_mean: d(7),
        t1_mean: d(8),
        t2_mean: d(9),
        ram_flow_mean: d(10),
        held_fraction: d(11),
        max_displacement: max_disp,
        ..Default::default()
    };
    if let RefPto::Hydraulic { config, charge, .. } = pto {
        let acc = &config.accumulators;
        s.stored_energy_change =
            acc.stored_energy(&charge, y[2]) - acc.stored_energy(&charge, y_warm[2]);
        s.energy_balance_error =
            (s.mean_power - s.machine_power - s.stored_energy_change / dur) / s.mean_power;
    }
    Ok(s)
}

/// The hydraulic run with the Θ iteration of the library (thermal.rs) around the reference
/// integrator.
pub fn run_hydraulic(
    h: &Hemisphere,
    waves: &WaveComponents,
    config: HydraulicConfig,
    set: &RefSettings,
    opts: &wec_time::hydraulic::ThermalOptions,
) -> Result<wec_time::hydraulic::ThermalSolution<RefSummary>, HydraulicError> {
    wec_time::hydraulic::solve_gas_charge(
        &config.accumulators,
        config.gas_temperature,
        opts,
        |charge, init| {
            let s = simulate(
                h,
                waves,
                RefPto::Hydraulic {
                    config,
                    charge: *charge,
                    vol1: init.vol1,
                },
                set,
            )?;
            Ok((
                wec_time::hydraulic::GasAverages {
                    t1_mean: s.t1_mean,
                    t2_mean: s.t2_mean,
                    dp_mean: s.p1_mean - s.p2_mean,
                },
                s,
            ))
        },
    )
}

/// The chapter's PM sea (225 components) with a seed.
pub fn pm_sea(hs: f64, te: f64, seed: u64) -> WaveComponents {
    let pm = wec_waves::PiersonMoskowitz::new(hs, te).unwrap();
    wec_waves::discretise(&pm, &wec_waves::Discretisation::chapter(), seed)
}
