//! Several force elements acting together as one [`Pto`] (MODEL.md §5, §9–§10): a
//! [`PtoSet`] sums the members' forces and integrates **each member's work** as an extra
//! state, so that a device with, say, a hydraulic PTO, an end stop and viscous drag reports
//! the power of each (3.29: `P_k = −f_k · ξ'`).
//!
//! The solver supports one Coulomb (stick–slip) element per run, so at most one member may
//! have one. That member's work integral holds its smooth part only; its Coulomb part is the
//! run's total PTO power minus the members' smooth powers ([`PtoSet::mean_powers`] does the
//! subtraction).

use nalgebra::DMatrix;

use crate::error::TimeError;
use crate::output::SimulationResult;
use crate::pto::{CoulombElement, Pto};

/// Forces of several PTOs / force elements on the same `n` DOFs (module docs).
pub struct PtoSet {
    n: usize,
    names: Vec<String>,
    members: Vec<Box<dyn Pto>>,
    offsets: Vec<usize>,
    n_member_states: usize,
    coulomb: Option<usize>,
}

impl std::fmt::Debug for PtoSet {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("PtoSet")
            .field("n", &self.n)
            .field("members", &self.names)
            .finish()
    }
}

/// Stack buffer size for the members' forces (larger models allocate).
const STACK: usize = 24;

impl PtoSet {
    /// An empty set for `n` DOFs (zero force until members are added).
    pub fn new(n: usize) -> Self {
        PtoSet {
            n,
            names: Vec::new(),
            members: Vec::new(),
            offsets: Vec::new(),
            n_member_states: 0,
            coulomb: None,
        }
    }

    /// Add member `pto` named `name` (unique, used as the prefix of its state and output
    /// columns). Errors: another DOF count, a repeated name, or a second Coulomb element.
    pub fn push(&mut self, name: &str, pto: Box<dyn Pto>) -> Result<(), TimeError> {
        if pto.n_dofs() != self.n {
            return Err(TimeError::Invalid(format!(
                "PTO '{name}' is for {} DOFs, the set for {}",
                pto.n_dofs(),
                self.n
            )));
        }
        if self.names.iter().any(|x| x == name) {
            return Err(TimeError::Invalid(format!("two PTOs are named '{name}'")));
        }
        if pto.coulomb().is_some() {
            if let Some(k) = self.coulomb {
                return Err(TimeError::Invalid(format!(
                    "PTOs '{}' and '{name}' both have a Coulomb (stick–slip) element; the \
                     solver handles one per run",
                    self.names[k]
                )));
            }
            self.coulomb = Some(self.members.len());
        }
        self.offsets.push(self.n_member_states);
        self.n_member_states += pto.n_states();
        self.names.push(name.to_string());
        self.members.push(pto);
        Ok(())
    }

    /// [`PtoSet::push`] by value, for chaining.
    pub fn with(mut self, name: &str, pto: impl Pto + 'static) -> Result<Self, TimeError> {
        self.push(name, Box::new(pto))?;
        Ok(self)
    }

    /// Member names, in order.
    pub fn names(&self) -> &[String] {
        &self.names
    }

    /// Number of members.
    pub fn len(&self) -> usize {
        self.members.len()
    }

    /// `true` without members.
    pub fn is_empty(&self) -> bool {
        self.members.is_empty()
    }

    /// Index in the PTO state vector of member `k`'s work integral `W_k = ∫ −f_k · ξ' dt` [J].
    pub fn work_state(&self, k: usize) -> usize {
        self.n_member_states + k
    }

    /// Index of the first state of member `k` in the PTO state vector.
    pub fn state_offset(&self, k: usize) -> usize {
        self.offsets[k]
    }

    /// Mean power [W] of each member over the run's averaging window, from the recorded work
    /// integrals (the Coulomb member's includes its Coulomb part: the total PTO power minus
    /// the others). Needs a recorded sample at the averaging start (`record_every` dividing
    /// its step, e.g. 1).
    pub fn mean_powers(&self, result: &SimulationResult) -> Result<Vec<f64>, TimeError> {
        let ts = &result.series;
        let s = &result.summary;
        let t0 = s.averaging_start;
        let i0 = ts
            .time
            .iter()
            .position(|&t| (t - t0).abs() <= 1e-9 * t0.abs().max(1.0))
            .ok_or_else(|| {
                TimeError::Invalid(format!(
                    "no recorded sample at the averaging start t = {t0} s (record every step)"
                ))
            })?;
        let last = ts.time.len() - 1;
        let span = s.averaging_end - t0;
        let mut p: Vec<f64> = (0..self.len())
            .map(|k| {
                let w = &ts.pto_states[self.work_state(k)];
                (w[last] - w[i0]) / span
            })
            .collect();
        if let Some(c) = self.coulomb {
            let others: f64 = p.iter().sum();
            p[c] += s.mean_pto_power - others;
        }
        Ok(p)
    }

    fn member_force(&self, k: usize, t: f64, x: &[f64], v: &[f64], z: &[f64], f: &mut [f64]) {
        let m = &self.members[k];
        let o = self.offsets[k];
        m.smooth_force(t, x, v, &z[o..o + m.n_states()], f);
    }
}

impl Pto for PtoSet {
    fn n_dofs(&self) -> usize {
        self.n
    }
    fn describe(&self) -> String {
        let parts: Vec<String> = self
            .names
            .iter()
            .zip(&self.members)
            .map(|(n, m)| format!("{n}: {}", m.describe()))
            .collect();
        format!("{} force elements ({})", self.len(), parts.join("; "))
    }
    fn n_states(&self) -> usize {
        self.n_member_states + self.members.len()
    }
    fn state_names(&self) -> Vec<String> {
        let mut v = Vec::with_capacity(self.n_states());
        for (n, m) in self.names.iter().zip(&self.members) {
            v.extend(m.state_names().into_iter().map(|s| format!("{n}.{s}")));
        }
        v.extend(self.names.iter().map(|n| format!("{n}.work_J")));
        v
    }
    fn initial_state(&self) -> Vec<f64> {
        let mut v = Vec::with_capacity(self.n_states());
        for m in &self.members {
            v.extend(m.initial_state());
        }
        v.extend(std::iter::repeat_n(0.0, self.members.len()));
        v
    }
    fn smooth_force(&self, t: f64, x: &[f64], v: &[f64], z: &[f64], force: &mut [f64]) {
        let n = self.n;
        force.iter_mut().for_each(|f| *f = 0.0);
        let mut stack = [0.0; STACK];
        let mut heap = Vec::new();
        let buf: &mut [f64] = if n <= STACK {
            &mut stack[..n]
        } else {
            heap.resize(n, 0.0);
            &mut heap
        };
        for k in 0..self.members.len() {
            self.member_force(k, t, x, v, z, buf);
            for i in 0..n {
                force[i] += buf[i];
            }
        }
    }
    fn coulomb(&self) -> Option<CoulombElement> {
        self.coulomb.and_then(|k| self.members[k].coulomb())
    }
    fn coulomb_level(&self, t: f64, z: &[f64]) -> f64 {
        match self.coulomb {
            Some(k) => {
                let m = &self.members[k];
                let o = self.offsets[k];
                m.coulomb_level(t, &z[o..o + m.n_states()])
            }
            None => 0.0,
        }
    }
    fn state_derivative(&self, t: f64, x: &[f64], v: &[f64], z: &[f64], dz: &mut [f64]) {
        let n = self.n;
        let mut stack = [0.0; STACK];
        let mut heap = Vec::new();
        let buf: &mut [f64] = if n <= STACK {
            &mut stack[..n]
        } else {
            heap.resize(n, 0.0);
            &mut heap
        };
        for (k, m) in self.members.iter().enumerate() {
            let o = self.offsets[k];
            let ns = m.n_states();
            m.state_derivative(t, x, v, &z[o..o + ns], &mut dz[o..o + ns]);
            self.member_force(k, t, x, v, z, buf);
            let p: f64 = (0..n).map(|i| -buf[i] * v[i]).sum();
            dz[self.n_member_states + k] = p;
        }
    }
    fn check_state(&self, t: f64, z: &[f64]) -> Result<(), String> {
        for (k, m) in self.members.iter().enumerate() {
            let o = self.offsets[k];
            m.check_state(t, &z[o..o + m.n_states()])
                .map_err(|e| format!("{}: {e}", self.names[k]))?;
        }
        Ok(())
    }
    fn added_mass(&self) -> Option<DMatrix<f64>> {
        let mut acc: Option<DMatrix<f64>> = None;
        for m in &self.members {
            if let Some(a) = m.added_mass() {
                acc = Some(match acc {
                    None => a,
                    Some(b) => b + a,
                });
            }
        }
        acc
    }
    fn output_names(&self) -> Vec<String> {
        let mut v = Vec::new();
        for (n, m) in self.names.iter().zip(&self.members) {
            v.extend(m.output_names().into_iter().map(|s| format!("{n}.{s}")));
        }
        v
    }
    fn outputs(&self, t: f64, x: &[f64], v: &[f64], z: &[f64], out: &mut [f64]) {
        let mut q = 0;
        for (k, m) in self.members.iter().enumerate() {
            let o = self.offsets[k];
            let no = m.output_names().len();
            m.outputs(t, x, v, &z[o..o + m.n_states()], &mut out[q..q + no]);
            q += no;
        }
    }
    fn linear_coefficients(&self) -> Option<(DMatrix<f64>, DMatrix<f64>)> {
        let mut c = DMatrix::zeros(self.n, self.n);
        let mut k = DMatrix::zeros(self.n, self.n);
        for m in &self.members {
            let (cm, km) = m.linear_coefficients()?;
            c += cm;
            k += km;
        }
        Some((c, k))
    }
}
