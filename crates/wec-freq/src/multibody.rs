//! Several rigid bodies and degrees of freedom (MODEL.md §6; chapter §3.6, (3.68)–(3.85)).
//!
//! An [`Assembly`] puts `N` bodies together into one [`Hydrodynamics`] model over their
//! active DOFs, whatever the source of each body's coefficients (a WAMIT run or a
//! [`HydroData`] that covers several interacting bodies, the analytic hemisphere, …):
//!
//! * every body picks its active modes (the rest are held fixed; the coefficients of the
//!   remaining DOFs still contain the diffraction by the fixed ones);
//! * its 6 × 6 rigid-body mass matrix is stated about any point and moved to the point about
//!   which the hydrodynamic source takes rotations ([`BodyMass`]);
//! * its hydrostatic stiffness comes from the source or is replaced;
//! * bodies of one source interact through the off-diagonal blocks of `A(ω)`, `B(ω)` and
//!   `A(∞)` (3.72), hence of the memory functions (3.82)–(3.83); with
//!   [`AssemblyBuilder::coupling`]`(false)` those blocks are dropped (WEC-Sim's default), and
//!   bodies of different sources never interact.
//!
//! The result feeds [`crate::Device`] (frequency domain, the general form of (3.74)–(3.75))
//! and the time-domain solver of `wec-time` (3.84)–(3.85) alike. PTOs on the relative motion of
//! two bodies are [`crate::LinearPto::between`] two assembly DOFs (3.70); see
//! [`Assembly::relative_pto`] and [`Assembly::ground_pto`].

use std::sync::Arc;

use nalgebra::{DMatrix, DVector, Matrix3, Matrix6};
use num_complex::Complex64;
use wec_hydro::{BodyInfo, Depth, Dof, HydroData, Hydrodynamics, Mode};

use crate::{FreqError, LinearPto};

/// The rigid-body mass of one body.
#[derive(Clone, Debug, PartialEq)]
pub enum BodyMass {
    /// Take the source's mass matrix (e.g. ρV from WAMIT's `.mmx`, or the hemisphere's
    /// `ρ (2/3)π a³`).
    FromHydro,
    /// A point mass `m` [kg] on the translations; zero rotational inertia (only valid when
    /// no rotation of the body is active).
    Scalar(f64),
    /// Mass [kg] at a centre of gravity [m] (global frame) with the inertia tensor [kg·m²]
    /// about that centre; moved to the body's reference point (see [`rigid_body_mass`]).
    Rigid {
        /// Mass [kg].
        mass: f64,
        /// Centre of gravity [m].
        centre_of_gravity: [f64; 3],
        /// Inertia tensor about the centre of gravity [kg·m²], row-major 3 × 3.
        inertia: [[f64; 3]; 3],
    },
    /// A full 6 × 6 mass matrix [kg, kg·m, kg·m²] stated about `about` [m] (global frame),
    /// moved to the body's reference point by `Tᵀ M T` (see [`shift_mass_matrix`]).
    Matrix {
        /// The matrix, row-major, modes surge … yaw.
        matrix: Box<[[f64; 6]; 6]>,
        /// The point it is stated about [m].
        about: [f64; 3],
    },
}

/// The 6 × 6 rigid-body mass matrix about `reference` [m] of a body of mass `m` [kg] with
/// centre of gravity `cg` [m] and inertia tensor `inertia_cg` [kg·m²] about `cg`:
/// `M = [[m I, −m [r]×], [m [r]×, I_cg − m [r]×²]]`, `r = cg − reference` (parallel-axis
/// theorem; Newton–Euler equations about a point that is not the centre of mass).
pub fn rigid_body_mass(
    m: f64,
    cg: [f64; 3],
    inertia_cg: [[f64; 3]; 3],
    reference: [f64; 3],
) -> Matrix6<f64> {
    let mut about_cg = Matrix6::zeros();
    for i in 0..3 {
        about_cg[(i, i)] = m;
        for j in 0..3 {
            about_cg[(3 + i, 3 + j)] = inertia_cg[i][j];
        }
    }
    shift_mass_matrix(&about_cg, cg, reference)
}

/// Move a 6 × 6 mass matrix stated about point `p` [m] to point `r` [m]: with the rigid
/// motion `(u_r, θ)` at `r`, the point `p` moves by `u_p = u_r + θ × (p − r)`, i.e.
/// `x_p = T x_r`, `T = [[I, −[d]×], [0, I]]`, `d = p − r`; kinetic energy gives
/// `M_r = Tᵀ M_p T`.
pub fn shift_mass_matrix(m_p: &Matrix6<f64>, p: [f64; 3], r: [f64; 3]) -> Matrix6<f64> {
    let d = [p[0] - r[0], p[1] - r[1], p[2] - r[2]];
    let skew = Matrix3::new(0.0, -d[2], d[1], d[2], 0.0, -d[0], -d[1], d[0], 0.0);
    let mut t = Matrix6::identity();
    for i in 0..3 {
        for j in 0..3 {
            t[(i, 3 + j)] = -skew[(i, j)];
        }
    }
    t.transpose() * m_p * t
}

/// One body of an [`Assembly`].
#[derive(Clone, Debug, PartialEq)]
pub struct BodySpec {
    /// Name used in outputs and to refer to the body (unique).
    pub name: String,
    /// Index of the hydrodynamic source ([`AssemblyBuilder::source`]).
    pub source: usize,
    /// Index of the body within that source (WAMIT: body `N` has index `N − 1`).
    pub source_body: usize,
    /// Active modes (at least one); the others are held fixed.
    pub modes: Vec<Mode>,
    /// Rigid-body mass.
    pub mass: BodyMass,
    /// Replacement 6 × 6 hydrostatic stiffness [N/m, N, N·m/rad] about the reference point,
    /// row-major; `None`: the source's.
    pub hydrostatic_stiffness: Option<[[f64; 6]; 6]>,
}

impl BodySpec {
    /// A body `name` that is body `source_body` of source `source`, active in `modes`, with
    /// the source's mass and hydrostatics.
    pub fn new(name: &str, source: usize, source_body: usize, modes: &[Mode]) -> Self {
        BodySpec {
            name: name.to_string(),
            source,
            source_body,
            modes: modes.to_vec(),
            mass: BodyMass::FromHydro,
            hydrostatic_stiffness: None,
        }
    }
}

/// Builder of an [`Assembly`].
#[derive(Default)]
pub struct AssemblyBuilder {
    sources: Vec<Arc<dyn Hydrodynamics>>,
    bodies: Vec<BodySpec>,
    coupling: bool,
}

impl AssemblyBuilder {
    /// An empty builder; body-to-body coupling on.
    pub fn new() -> Self {
        AssemblyBuilder {
            sources: Vec::new(),
            bodies: Vec::new(),
            coupling: true,
        }
    }

    /// Add a hydrodynamic source; returns its index. A [`HydroData`] is best added with
    /// [`AssemblyBuilder::data_source`] (only the DOFs used are then kept).
    pub fn source(&mut self, h: Arc<dyn Hydrodynamics>) -> usize {
        self.sources.push(h);
        self.sources.len() - 1
    }

    /// Add a tabulated source; at [`AssemblyBuilder::build`] it is reduced to the DOFs the
    /// bodies use (cheaper interpolation). Returns its index.
    pub fn data_source(&mut self, d: HydroData) -> usize {
        self.source(Arc::new(d))
    }

    /// Add a body.
    pub fn body(&mut self, b: BodySpec) -> &mut Self {
        self.bodies.push(b);
        self
    }

    /// Keep (`true`, default) or drop the hydrodynamic coupling between bodies.
    pub fn coupling(&mut self, on: bool) -> &mut Self {
        self.coupling = on;
        self
    }

    /// Check everything and build.
    pub fn build(&self) -> Result<Assembly, FreqError> {
        if self.bodies.is_empty() {
            return Err(FreqError::Invalid("the assembly has no bodies".into()));
        }
        let s0 = self
            .sources
            .first()
            .ok_or_else(|| FreqError::Invalid("the assembly has no hydrodynamic source".into()))?;
        let (rho, g, depth) = (s0.density(), s0.gravity(), s0.depth());
        for (k, s) in self.sources.iter().enumerate() {
            if (s.density() - rho).abs() > 1e-9 * rho
                || (s.gravity() - g).abs() > 1e-9 * g
                || s.depth() != depth
            {
                return Err(FreqError::Invalid(format!(
                    "hydrodynamic source {} has density {} kg/m^3, gravity {} m/s^2, depth {:?}; \
                     source 1 has {rho}, {g}, {depth:?}: all sources must agree",
                    k + 1,
                    s.density(),
                    s.gravity(),
                    s.depth()
                )));
            }
        }
        let mut names = std::collections::HashSet::new();
        let mut used = std::collections::HashSet::new();
        let mut map = Vec::new();
        let mut dofs = Vec::new();
        let mut bodies = Vec::new();
        for (bi, b) in self.bodies.iter().enumerate() {
            if !names.insert(b.name.clone()) {
                return Err(FreqError::Invalid(format!(
                    "two bodies are named '{}'",
                    b.name
                )));
            }
            let src = self.sources.get(b.source).ok_or_else(|| {
                FreqError::Invalid(format!(
                    "body '{}': no hydrodynamic source {} (there are {})",
                    b.name,
                    b.source + 1,
                    self.sources.len()
                ))
            })?;
            if !used.insert((b.source, b.source_body)) {
                return Err(FreqError::Invalid(format!(
                    "body '{}': body {} of source {} is already used by another body",
                    b.name,
                    b.source_body + 1,
                    b.source + 1
                )));
            }
            if b.modes.is_empty() {
                return Err(FreqError::Invalid(format!(
                    "body '{}' has no active mode",
                    b.name
                )));
            }
            let info = src.bodies().get(b.source_body).ok_or_else(|| {
                FreqError::Invalid(format!(
                    "body '{}': its source has {} bodies, not {}",
                    b.name,
                    src.bodies().len(),
                    b.source_body + 1
                ))
            })?;
            for &m in &b.modes {
                let d = Dof::new(b.source_body, m);
                let k = src.dof_index(d).ok_or_else(|| {
                    FreqError::Invalid(format!(
                        "body '{}': its hydrodynamic source has no {} DOF",
                        b.name, m
                    ))
                })?;
                if dofs.contains(&Dof::new(bi, m)) {
                    return Err(FreqError::Invalid(format!(
                        "body '{}': mode {m} listed twice",
                        b.name
                    )));
                }
                map.push((b.source, k));
                dofs.push(Dof::new(bi, m));
            }
            let mut info = info.clone();
            info.name = b.name.clone();
            bodies.push(info);
        }
        let n = dofs.len();
        // Mass and hydrostatics.
        let mass0: Vec<DMatrix<f64>> = self.sources.iter().map(|s| s.mass()).collect();
        let hst0: Vec<DMatrix<f64>> = self
            .sources
            .iter()
            .map(|s| s.hydrostatic_stiffness())
            .collect();
        let mut mass = DMatrix::zeros(n, n);
        let mut hst = DMatrix::zeros(n, n);
        for i in 0..n {
            for j in 0..n {
                let (bi, bj) = (dofs[i].body, dofs[j].body);
                let (si, ki) = map[i];
                let (sj, kj) = map[j];
                if bi == bj {
                    let spec = &self.bodies[bi];
                    let (mi, mj) = (dofs[i].mode.index(), dofs[j].mode.index());
                    mass[(i, j)] = match &spec.mass {
                        BodyMass::FromHydro => mass0[si][(ki, kj)],
                        other => body_mass_matrix(other, bodies[bi].reference_point)[(mi, mj)],
                    };
                    hst[(i, j)] = match &spec.hydrostatic_stiffness {
                        None => hst0[si][(ki, kj)],
                        Some(c) => c[mi][mj],
                    };
                } else if si == sj {
                    // Mass never couples bodies; hydrostatics may (WAMIT lists none).
                    hst[(i, j)] = hst0[si][(ki, kj)];
                }
            }
        }
        for (bi, spec) in self.bodies.iter().enumerate() {
            check_mass(spec, &dofs, &mass, bi)?;
        }
        let (mut lo, mut hi) = (0.0f64, f64::INFINITY);
        for s in &self.sources {
            let (a, b) = s.omega_range();
            lo = lo.max(a);
            hi = hi.min(b);
        }
        if lo > hi {
            return Err(FreqError::Invalid(format!(
                "the hydrodynamic sources share no frequency range (the intersection is empty: \
                 {lo} > {hi} rad/s)"
            )));
        }
        Ok(Assembly {
            sources: self.sources.clone(),
            map,
            dofs,
            bodies,
            mass,
            hydrostatics: hst,
            coupling: self.coupling,
            density: rho,
            gravity: g,
            depth,
            omega_range: (lo, hi),
        })
    }
}

fn body_mass_matrix(m: &BodyMass, reference: [f64; 3]) -> Matrix6<f64> {
    match m {
        BodyMass::FromHydro => Matrix6::zeros(),
        BodyMass::Scalar(x) => {
            let mut r = Matrix6::zeros();
            for i in 0..3 {
                r[(i, i)] = *x;
            }
            r
        }
        BodyMass::Rigid {
            mass,
            centre_of_gravity,
            inertia,
        } => rigid_body_mass(*mass, *centre_of_gravity, *inertia, reference),
        BodyMass::Matrix { matrix, about } => {
            let mp = Matrix6::from_fn(|i, j| matrix[i][j]);
            shift_mass_matrix(&mp, *about, reference)
        }
    }
}

/// The mass of a body over its active DOFs must be finite, symmetric and positive definite.
fn check_mass(
    spec: &BodySpec,
    dofs: &[Dof],
    mass: &DMatrix<f64>,
    body: usize,
) -> Result<(), FreqError> {
    let idx: Vec<usize> = (0..dofs.len()).filter(|&i| dofs[i].body == body).collect();
    let sub = DMatrix::from_fn(idx.len(), idx.len(), |i, j| mass[(idx[i], idx[j])]);
    let scale = sub.iter().fold(0.0f64, |a, x| a.max(x.abs()));
    let modes: Vec<&str> = idx.iter().map(|&i| dofs[i].mode.name()).collect();
    let fail = |why: &str| {
        FreqError::Invalid(format!(
            "body '{}': the mass matrix over its active modes ({}) is {why}",
            spec.name,
            modes.join(", ")
        ))
    };
    if sub.iter().any(|x| !x.is_finite()) {
        return Err(fail("not finite"));
    }
    if scale == 0.0 {
        return Err(fail("singular (all zero)"));
    }
    let asym = (0..idx.len())
        .flat_map(|i| (0..idx.len()).map(move |j| (i, j)))
        .map(|(i, j)| (sub[(i, j)] - sub[(j, i)]).abs())
        .fold(0.0f64, f64::max);
    if asym > 1e-9 * scale {
        return Err(fail("not symmetric"));
    }
    // Positive definite with a relative margin (a zero rotational inertia fails here).
    let chol = sub.clone().cholesky();
    let ok = chol.is_some_and(|c| {
        let l = c.l();
        (0..idx.len()).all(|i| l[(i, i)] * l[(i, i)] > 1e-12 * scale)
    });
    if !ok {
        return Err(fail(
            "singular or not positive definite (a rotation needs its moment of inertia)",
        ));
    }
    Ok(())
}

/// `N` bodies over their active DOFs as one [`Hydrodynamics`] model (see the module docs).
#[derive(Clone)]
pub struct Assembly {
    sources: Vec<Arc<dyn Hydrodynamics>>,
    /// For each assembly DOF: (source, DOF index in that source).
    map: Vec<(usize, usize)>,
    dofs: Vec<Dof>,
    bodies: Vec<BodyInfo>,
    mass: DMatrix<f64>,
    hydrostatics: DMatrix<f64>,
    coupling: bool,
    density: f64,
    gravity: f64,
    depth: Depth,
    omega_range: (f64, f64),
}

impl std::fmt::Debug for Assembly {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Assembly")
            .field("dofs", &self.dof_labels())
            .field("coupling", &self.coupling)
            .finish()
    }
}

impl Assembly {
    /// Whether bodies of one source interact hydrodynamically.
    pub fn coupling(&self) -> bool {
        self.coupling
    }

    /// The same assembly with body-to-body coupling switched on or off.
    pub fn with_coupling(&self, on: bool) -> Assembly {
        Assembly {
            coupling: on,
            ..self.clone()
        }
    }

    /// Index of body `name`.
    pub fn body_index(&self, name: &str) -> Option<usize> {
        self.bodies.iter().position(|b| b.name == name)
    }

    /// Assembly DOF index of mode `mode` of body `name`, or an error naming what is missing.
    pub fn dof_of(&self, name: &str, mode: Mode) -> Result<usize, FreqError> {
        let b = self.body_index(name).ok_or_else(|| {
            FreqError::Invalid(format!(
                "no body named '{name}' (bodies: {})",
                self.bodies
                    .iter()
                    .map(|b| b.name.as_str())
                    .collect::<Vec<_>>()
                    .join(", ")
            ))
        })?;
        self.dof_index(Dof::new(b, mode)).ok_or_else(|| {
            FreqError::Invalid(format!(
                "body '{name}' is not free in {mode} (not an active mode)"
            ))
        })
    }

    /// A linear PTO on the relative motion `ξ_a − ξ_b` of mode `mode` of bodies `a` and `b`
    /// (3.70): damping `c` [N·s/m], stiffness `k` [N/m].
    pub fn relative_pto(
        &self,
        name: &str,
        a: &str,
        b: &str,
        mode: Mode,
        c: f64,
        k: f64,
    ) -> Result<LinearPto, FreqError> {
        if a == b {
            return Err(FreqError::Invalid(format!(
                "PTO '{name}' connects body '{a}' to itself"
            )));
        }
        let i = self.dof_of(a, mode)?;
        let j = self.dof_of(b, mode)?;
        Ok(LinearPto::between(name, self.n_dofs(), i, j, c, k))
    }

    /// A linear PTO between mode `mode` of body `a` and the ground (3.12).
    pub fn ground_pto(
        &self,
        name: &str,
        a: &str,
        mode: Mode,
        c: f64,
        k: f64,
    ) -> Result<LinearPto, FreqError> {
        let i = self.dof_of(a, mode)?;
        Ok(LinearPto::on_dof(name, self.n_dofs(), i, c, k))
    }

    fn gather(&self, f: impl Fn(&dyn Hydrodynamics) -> DMatrix<f64>) -> DMatrix<f64> {
        let per: Vec<DMatrix<f64>> = self.sources.iter().map(|s| f(s.as_ref())).collect();
        self.pick(&per)
    }

    fn pick(&self, per: &[DMatrix<f64>]) -> DMatrix<f64> {
        let n = self.dofs.len();
        DMatrix::from_fn(n, n, |i, j| {
            let (si, ki) = self.map[i];
            let (sj, kj) = self.map[j];
            if si != sj || (!self.coupling && self.dofs[i].body != self.dofs[j].body) {
                0.0
            } else {
                per[si][(ki, kj)]
            }
        })
    }
}

impl Hydrodynamics for Assembly {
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
        self.depth
    }
    fn omega_range(&self) -> (f64, f64) {
        self.omega_range
    }
    fn added_mass(&self, omega: f64) -> DMatrix<f64> {
        self.gather(|s| s.added_mass(omega))
    }
    fn radiation_damping(&self, omega: f64) -> DMatrix<f64> {
        self.gather(|s| s.radiation_damping(omega))
    }
    fn added_mass_infinite(&self) -> Option<DMatrix<f64>> {
        let per: Option<Vec<DMatrix<f64>>> = self
            .sources
            .iter()
            .map(|s| s.added_mass_infinite())
            .collect();
        per.map(|p| self.pick(&p))
    }
    fn excitation(&self, omega: f64, heading: f64) -> DVector<Complex64> {
        let per: Vec<DVector<Complex64>> = self
            .sources
            .iter()
            .map(|s| s.excitation(omega, heading))
            .collect();
        DVector::from_fn(self.dofs.len(), |i, _| {
            let (s, k) = self.map[i];
            per[s][k]
        })
    }
    fn hydrostatic_stiffness(&self) -> DMatrix<f64> {
        let n = self.dofs.len();
        DMatrix::from_fn(n, n, |i, j| {
            if !self.coupling && self.dofs[i].body != self.dofs[j].body {
                0.0
            } else {
                self.hydrostatics[(i, j)]
            }
        })
    }
    fn mass(&self) -> DMatrix<f64> {
        self.mass.clone()
    }
}

/// The [`HydroData`] transform that drops body-to-body hydrodynamic coupling: every entry of
/// `A(ω)`, `B(ω)`, `A(0)`, `A(∞)` and the hydrostatic stiffness between DOFs of different
/// bodies is set to zero (the excitation, which already contains the other bodies'
/// diffraction, is kept). WEC-Sim's default; compare with the coupled model (3.72–3.75).
pub fn without_body_coupling(d: &HydroData) -> HydroData {
    let dofs = d.dofs.clone();
    let zero = |m: &DMatrix<f64>| {
        DMatrix::from_fn(m.nrows(), m.ncols(), |i, j| {
            if dofs[i].body == dofs[j].body {
                m[(i, j)]
            } else {
                0.0
            }
        })
    };
    HydroData {
        added_mass: d.added_mass.iter().map(zero).collect(),
        radiation_damping: d.radiation_damping.iter().map(zero).collect(),
        added_mass_infinite: d.added_mass_infinite.as_ref().map(zero),
        added_mass_zero: d.added_mass_zero.as_ref().map(zero),
        hydrostatic_stiffness: zero(&d.hydrostatic_stiffness),
        source: format!("{} (body-to-body coupling dropped)", d.source),
        ..d.clone()
    }
}

/// Mooring (or any linear connection to the ground) on one DOF: `f = −K ξ − C ξ'`.
#[derive(Clone, Debug, PartialEq)]
pub struct Mooring {
    /// Assembly DOF index.
    pub dof: usize,
    /// Stiffness [N/m or N·m/rad] (≥ 0).
    pub stiffness: f64,
    /// Damping [N·s/m or N·m·s/rad] (≥ 0).
    pub damping: f64,
}

/// A ready-to-solve linear multi-body system: the assembly plus PTOs and moorings.
#[derive(Clone, Debug)]
pub struct MultiBody {
    /// The bodies and their hydrodynamics.
    pub assembly: Assembly,
    /// Linear PTOs (relative or to the ground).
    pub ptos: Vec<LinearPto>,
    /// Mooring stiffness matrix (n × n).
    pub mooring_stiffness: DMatrix<f64>,
    /// Mooring damping matrix (n × n).
    pub mooring_damping: DMatrix<f64>,
    /// Wave heading β [rad].
    pub heading: f64,
}

impl MultiBody {
    /// A system with no PTO and no mooring.
    pub fn new(assembly: Assembly) -> Self {
        let n = assembly.n_dofs();
        MultiBody {
            assembly,
            ptos: Vec::new(),
            mooring_stiffness: DMatrix::zeros(n, n),
            mooring_damping: DMatrix::zeros(n, n),
            heading: 0.0,
        }
    }

    /// Add a mooring (checked: DOF in range, finite, non-negative).
    pub fn add_mooring(&mut self, m: &Mooring) -> Result<(), FreqError> {
        let n = self.assembly.n_dofs();
        if m.dof >= n {
            return Err(FreqError::Invalid(format!(
                "mooring on DOF {} of {n}",
                m.dof
            )));
        }
        for (field, v) in [
            ("mooring stiffness", m.stiffness),
            ("mooring damping", m.damping),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(FreqError::OutOfRange {
                    field: field.into(),
                    value: v.to_string(),
                    allowed: "a finite number >= 0".into(),
                });
            }
        }
        self.mooring_stiffness[(m.dof, m.dof)] += m.stiffness;
        self.mooring_damping[(m.dof, m.dof)] += m.damping;
        Ok(())
    }

    /// The frequency-domain [`crate::Device`] of this system.
    pub fn device(&self) -> crate::Device<'_> {
        let mut d = crate::Device::new(&self.assembly);
        d.mooring_stiffness = self.mooring_stiffness.clone();
        d.mooring_damping = self.mooring_damping.clone();
        d.ptos = self.ptos.clone();
        d.heading = self.heading;
        d
    }

    /// The same system with body-to-body coupling on or off.
    pub fn with_coupling(&self, on: bool) -> MultiBody {
        MultiBody {
            assembly: self.assembly.with_coupling(on),
            ..self.clone()
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parallel_axis_theorem() {
        // A point mass 2 kg at (0, 0, -3) about the origin: I_xx = I_yy = m z² = 18.
        let m = rigid_body_mass(2.0, [0.0, 0.0, -3.0], [[0.0; 3]; 3], [0.0; 3]);
        assert!((m[(3, 3)] - 18.0).abs() < 1e-12);
        assert!((m[(4, 4)] - 18.0).abs() < 1e-12);
        assert_eq!(m[(5, 5)], 0.0);
        // Surge–pitch coupling m z_g: F_x = m (ü + θ̈_y z_g) → M[0,4] = m z_g = −6.
        assert!((m[(0, 4)] + 6.0).abs() < 1e-12);
        assert!((m[(4, 0)] + 6.0).abs() < 1e-12);
        assert!((m[(1, 3)] - 6.0).abs() < 1e-12);
        // Shifting there and back is the identity.
        let back = shift_mass_matrix(&m, [0.0; 3], [1.0, 2.0, 3.0]);
        let again = shift_mass_matrix(&back, [1.0, 2.0, 3.0], [0.0; 3]);
        assert!((again - m).abs().max() < 1e-9);
    }
}
