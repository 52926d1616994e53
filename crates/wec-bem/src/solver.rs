//! The radiation–diffraction solver: constant-strength source panels, collocation at the
//! panel centroids (MODEL.md §2, §6; the chapter's (3.17)–(3.24)).
//!
//! # Formulation (potential, "direct")
//! Green's second identity for the exterior potential, with `G = 1/|x − ξ| + G₁` the
//! free-surface Green function ([`crate::green`]; `G₁` the image and wave terms) and `n` the
//! normal out of the body into the water, gives on the wetted surface `S`
//!
//! `2π φ(x) − PV ∫_S φ(ξ) ∂G(x, ξ)/∂n_ξ dS = −∫_S G(x, ξ) ∂φ/∂n(ξ) dS`.
//!
//! Constant `φ` and `∂φ/∂n` per panel and collocation at the centroids give the dense complex
//! system `(2π I − D) φ = −S v`, `S_ij = ∫_{P_j} G(x_i, ξ) dS`,
//! `D_ij = ∫_{P_j} ∂G(x_i, ξ)/∂n_ξ dS`. For the Rankine terms `D_ij` is the solid angle of
//! panel `j` (or of its mirror image in z = 0) seen from `x_i`, and `S_ij` the exact source
//! integral ([`crate::rankine`]); the wave term is integrated by Gauss rules of 1, 4 or 9
//! points chosen by the distance to the image panel and by `K ρ` (ρ the panel radius). This
//! potential formulation converges as O(h²) on flat-panel meshes (the source formulation, used
//! by NEMOH/Capytaine, only as O(h): for a sphere in unbounded fluid the added-mass error
//! relative to the polyhedron is 2.3 %, 0.59 %, 0.26 % at 128, 512, 1152 panels against
//! 10 %, 5.2 %, 2.6 % with sources).
//!
//! * Radiation, DOF `j`, unit velocity: `v = n_j` (generalised normal, `(x − x_r) × n` for
//!   rotations about the body's rotation centre `x_r`), potential `ψ_j`, and (3.17) with
//!   `F_r = iωρ ∫ψ_j n_i dS U_j = −(iω A_ij + B_ij) U_j`:
//!   `A_ij = −ρ Re ∫ ψ_j n_i dS`, `B_ij = ωρ Im ∫ ψ_j n_i dS`.
//! * Incident wave of unit amplitude and heading β (time factor `exp(+iωt)`):
//!   `φ_I = (i g/ω) e^{kz} exp(−ik(x cos β + y sin β))` (deep water); elevation
//!   `exp(iωt − ik·x)`, phase 0 at the origin.
//! * Excitation (3.21)–(3.23): `Γ_i = iωρ ∫ (φ_I + φ_D) n_i dS`, Froude–Krylov plus diffraction,
//!   with `∂φ_D/∂n = −∂φ_I/∂n`. The Haskind relation (3.24)
//!   `Γ_i = iωρ ∫ (φ_I n_i − ψ_i ∂φ_I/∂n) dS` gives an independent estimate from the
//!   radiation potentials ([`BemResults::haskind`]).
//! * Limits: `ω → ∞` (`φ = 0` on z = 0: image with negative sign, no wave term) gives
//!   `A(∞)`; `ω → 0` in deep water (`φ_z = 0`: positive image) gives `A(0)`. In deep water
//!   both take their Rankine matrices from the one pass over the exact panel integrals that
//!   serves every frequency (direct term minus or plus the mirror), and without symmetry
//!   they are solved in real arithmetic.
//!
//! # Irregular frequencies
//! At the eigenfrequencies of the interior (sloshing) problem — `ψ = 0` on the hull,
//! `ψ_z = Kψ` on the interior free surface — the integral equation above is singular
//! ("irregular frequencies", first near ka ≈ 2.5 for the hemisphere). With a lid (a panel set
//! covering the interior free surface, [`Body::lid`]) the interior Green identity
//! `∫_S [G ∂φ/∂n − φ ∂G/∂n_ξ] dS = 0`, valid for every point inside the body, is imposed as
//! well at the lid centroids, and the over-determined system is solved by least squares
//! (Householder QR). The interior eigenfunction does not vanish on the interior free surface
//! (it would then vanish identically), so these equations remove the null space: an extended
//! boundary-integral method in the family of Schenck's CHIEF and of the lid methods of
//! Ohmatsu (1975) and Lee, Newman & Zhu (1996). It needs no integration on the lid itself,
//! only points on it.
//!
//! # Symmetry
//! See [`crate::symmetry`]: matrices are assembled for the stored part only against every
//! image of it (`|𝒢| N²` entries instead of `|𝒢|² N²`), the system splits into `|𝒢|` systems
//! of size `N` (one per group character; a DFT over the sectors for rotations), each solved by
//! a dense LU (faer, in place).
//!
//! # Large meshes without symmetry
//! By default from [`COMPRESSED_MIN_PANELS`] panels ([`LinearSolver::Auto`]), or on request
//! ([`LinearSolver::Compressed`], `WEC_BEM_SOLVER=compressed`), the same matrices are
//! stored as H-matrices with adaptive cross approximation and the system is solved by LSMR
//! ([`crate::compressed`]): the same entries and the same least-squares problem, to the
//! tolerances of [`AcaOptions`] (the tests compare both routes to 1e-4 on a barge, a thin
//! flap and a hemisphere; measured differences are 1e-10–1.2e-7). A defect found on a thin
//! flap (ACA blind to the coupling of the plate's two faces; 10–84 % off at 3 840 panels)
//! is fixed by a sampled check of every low-rank block ([`crate::compressed`]).
//! [`LinearSolver::Auto`] also takes this route for a smaller mesh without symmetry whose
//! dense solve would exceed the memory limit.

use std::f64::consts::PI;
use std::time::Instant;

use faer::linalg::lu::partial_pivoting::{factor, solve as lusolve};
use faer::reborrow::ReborrowMut;
use faer::{Mat, MatMut, Par};
use nalgebra::{DMatrix, DVector, Matrix3};
use num_complex::Complex64 as C;
use rayon::prelude::*;
use wec_hydro::{BodyInfo, Dof, HydroData, Mode};
use wec_waves::Depth;

use crate::compressed::{self, AcaOptions};
use crate::error::{require_positive, BemError};
use crate::green::{DeepWaterGreen, FiniteDepthGreen};
use crate::hydrostatics::{hydrostatics, rigid_body_mass, Hydrostatics};
use crate::mesh::{Mesh, Panel, Point};
use crate::symmetry::{SymmetricMesh, Symmetry};

/// One floating body: its wetted surface and what is known about its mass.
#[derive(Clone, Debug)]
pub struct Body {
    /// Name, used in DOF labels ("float_heave") when there are several bodies.
    pub name: String,
    /// Wetted surface — the part stored for the problem's [`Symmetry`].
    pub mesh: Mesh,
    /// Lid: panels covering the interior free surface (z = 0 inside the waterline; same
    /// symmetry), whose centroids carry the extra equations of irregular-frequency removal.
    pub lid: Option<Mesh>,
    /// Active modes of this body.
    pub modes: Vec<Mode>,
    /// Point about which rotations and moments are taken [m]; default the origin, on the
    /// free surface.
    pub rotation_centre: Point,
    /// Mass [kg]; default the displaced mass ρV (free floating).
    pub mass: Option<f64>,
    /// Centre of gravity [m]; default the centre of buoyancy.
    pub centre_of_gravity: Option<Point>,
    /// Inertia tensor about the centre of gravity [kg m²]; default that of the displaced
    /// water about its centre (homogeneous submerged volume).
    pub inertia: Option<Matrix3<f64>>,
}

impl Body {
    /// A body with all six modes, rotations about the origin, mass from displacement.
    pub fn new(name: &str, mesh: Mesh) -> Self {
        Body {
            name: name.to_string(),
            mesh,
            lid: None,
            modes: Mode::ALL.to_vec(),
            rotation_centre: Point::zeros(),
            mass: None,
            centre_of_gravity: None,
            inertia: None,
        }
    }

    /// The same body with only `modes` active.
    pub fn with_modes(mut self, modes: &[Mode]) -> Self {
        self.modes = modes.to_vec();
        self
    }

    /// The same body with an interior free-surface lid (irregular-frequency removal).
    pub fn with_lid(mut self, lid: Mesh) -> Self {
        self.lid = Some(lid);
        self
    }

    /// The same body with rotations about `c` [m].
    pub fn with_rotation_centre(mut self, c: Point) -> Self {
        self.rotation_centre = c;
        self
    }
}

/// A radiation–diffraction problem: bodies and the symmetry of the whole configuration.
#[derive(Clone, Debug)]
pub struct Problem {
    /// The bodies; their meshes are the parts stored for `symmetry`.
    pub bodies: Vec<Body>,
    /// Symmetry of all bodies together.
    pub symmetry: Symmetry,
}

/// Physical and numerical settings of a run.
#[derive(Clone, Debug, PartialEq)]
pub struct SolverOptions {
    /// Water density ρ [kg/m³].
    pub density: f64,
    /// Gravitational acceleration g [m/s²].
    pub gravity: f64,
    /// Water depth.
    pub depth: Depth,
    /// Wave headings β [rad] for diffraction and excitation (direction of propagation,
    /// from the x axis towards y).
    pub headings: Vec<f64>,
    /// Compute A(∞) (one extra Rankine-only solve).
    pub infinite_frequency: bool,
    /// Compute A(0) (deep water only; one extra Rankine-only solve).
    pub zero_frequency: bool,
    /// Solve the diffraction problems (excitation); radiation only when false.
    pub diffraction: bool,
}

impl Default for SolverOptions {
    fn default() -> Self {
        SolverOptions {
            density: wec_waves::SEA_WATER_DENSITY,
            gravity: wec_waves::GRAVITY,
            depth: Depth::Infinite,
            headings: vec![0.0],
            infinite_frequency: true,
            zero_frequency: false,
            diffraction: true,
        }
    }
}

/// Everything a run produces.
#[derive(Clone, Debug)]
pub struct BemResults {
    /// The coefficients, ready for `wec-freq`/`wec-time` (excitation = FK + diffraction).
    pub hydro: HydroData,
    /// Froude–Krylov part of the excitation `[heading][frequency]` [N/m, N m/m].
    pub froude_krylov: Vec<Vec<DVector<C>>>,
    /// Diffraction part of the excitation `[heading][frequency]`.
    pub diffraction: Vec<Vec<DVector<C>>>,
    /// Excitation from the Haskind relation (3.24) `[heading][frequency]`.
    pub haskind: Vec<Vec<DVector<C>>>,
    /// Hydrostatics of each body.
    pub hydrostatics: Vec<Hydrostatics>,
    /// Number of wetted panels of the whole configuration (all images counted).
    pub n_panels: usize,
    /// Number of lid points (irregular-frequency removal) of the whole configuration.
    pub n_lid_panels: usize,
    /// Unknowns per independent linear system (panels of the stored part).
    pub block_size: usize,
    /// Wall-clock time of the frequency loop divided by the number of frequencies [s].
    pub seconds_per_frequency: f64,
    /// Breakdown of the run time.
    pub timing: Timing,
}

/// A Rankine image of the source: `ξ ↦ (ξ, η, ±ζ + shift)`, with a weight.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Image {
    flip: bool,
    shift: f64,
    pub(crate) weight: f64,
}

impl Image {
    /// The image of a point.
    #[inline]
    pub(crate) fn point(&self, p: &Point) -> Point {
        Point::new(p.x, p.y, if self.flip { -p.z } else { p.z } + self.shift)
    }

    /// The image of a panel (a flipped image keeps the mirrored normal).
    pub(crate) fn panel(&self, p: &Panel) -> Panel {
        let mut q = if self.flip { p.mirrored_z() } else { *p };
        if self.shift != 0.0 {
            for v in &mut q.vertices {
                v.z += self.shift;
            }
            q.centroid.z += self.shift;
        }
        q
    }
}

/// Images integrated exactly at a finite frequency (the terms the Green functions of
/// [`crate::green`] exclude): the free-surface mirror, and in depth `h` the sea-bed mirror.
pub(crate) fn wave_images(depth: Depth) -> Vec<Image> {
    let mut v = vec![Image {
        flip: true,
        shift: 0.0,
        weight: 1.0,
    }];
    if let Depth::Finite(h) = depth {
        v.push(Image {
            flip: true,
            shift: -2.0 * h,
            weight: 1.0,
        });
    }
    v
}

/// Images of the limit `ω → ∞` (`φ = 0` on z = 0): the negative free-surface mirror; in
/// depth `h` (`φ_z = 0` on z = −h) the alternating series generated by the two reflections,
/// truncated after `2 n_max` images (its terms decay like dipoles, `(size / (n h))³`).
fn infinite_frequency_images(depth: Depth, n_max: usize) -> Vec<Image> {
    match depth {
        Depth::Infinite => vec![Image {
            flip: true,
            shift: 0.0,
            weight: -1.0,
        }],
        Depth::Finite(h) => {
            // Reflections S: z ↦ −z (weight −1) and B: z ↦ −2h − z (weight +1). Words
            // alternate: S, B S, S B S, …, and B, S B, B S B, …
            let mut out = Vec::new();
            for start_with_s in [true, false] {
                let (mut flip, mut shift, mut weight) = (false, 0.0, 1.0);
                let mut use_s = start_with_s;
                for _ in 0..n_max {
                    // Apply the reflection to the current map z ↦ (flip ? −z : z) + shift.
                    let (c, w) = if use_s { (0.0, -1.0) } else { (-2.0 * h, 1.0) };
                    // R(z) = c − z (mirror about c/2): R ∘ m (z) = c − m(z).
                    flip = !flip;
                    shift = c - shift;
                    weight *= w;
                    out.push(Image {
                        flip,
                        shift,
                        weight,
                    });
                    use_s = !use_s;
                }
            }
            out
        }
    }
}

/// Free-surface kernel of one solve.
#[derive(Clone, Debug)]
pub(crate) enum Kernel {
    /// Rankine images only (the limits ω → 0, ω → ∞, or unbounded fluid).
    Rankine,
    /// Deep water at a finite frequency.
    Deep(DeepWaterGreen),
    /// Depth `h` so large (`Kh > 600`) that the wave term is the deep-water one; the
    /// sea-bed image, integrated with the Rankine terms, is subtracted again here.
    DeepBed(DeepWaterGreen, f64),
    /// Finite depth at a finite frequency.
    Finite(FiniteDepthGreen),
}

/// Gauss points and weights of one panel.
type GaussRule = Vec<(Point, f64)>;

/// Wave terms `(G, ∂G/∂r, ∂G/∂ζ)` of a pair and of the exchanged pair.
type WavePair = ([C; 3], [C; 3]);

/// Panels of the whole configuration and the symmetry bookkeeping.
pub(crate) struct Geometry {
    symmetry: Symmetry,
    order: usize,
    /// Wetted panels (unknowns) per block.
    pub(crate) nb: usize,
    /// Lid points per block.
    pub(crate) nl: usize,
    /// `images[k][j]` = group element `k` applied to stored wetted panel `j`.
    pub(crate) images: Vec<Vec<Panel>>,
    /// Collocation points: stored wetted-panel centroids, then stored lid centroids.
    pub(crate) field: Vec<Point>,
    /// Body of each stored wetted panel.
    owner: Vec<usize>,
    /// Character table `chars[χ][g]`.
    chars: Vec<Vec<C>>,
    /// Gauss points `(point, weight)` of `images[k][j]` for the rules of order 1, 2, 3.
    pub(crate) gauss: Vec<Vec<[GaussRule; 3]>>,
    /// Index of the inverse of each group element.
    inverse: Vec<usize>,
}

impl Geometry {
    fn n_full(&self) -> usize {
        self.order * self.nb
    }
    /// Full wetted panel `f = g·nb + i` and its body.
    fn full(&self, f: usize) -> (&Panel, usize) {
        let (g, i) = (f / self.nb, f % self.nb);
        (&self.images[g][i], self.owner[i])
    }
}

/// CPU time of the calling thread [s] (Linux `/proc/thread-self/schedstat`; 0 elsewhere), for
/// the `WEC_BEM_PROFILE` lines: on a shared machine wall times mislead.
pub(crate) fn thread_cpu() -> f64 {
    std::fs::read_to_string("/proc/thread-self/schedstat")
        .ok()
        .and_then(|s| s.split_whitespace().next()?.parse::<f64>().ok())
        .map_or(0.0, |ns| ns * 1e-9)
}

/// CPU time of the whole process [s] (user + system, Linux `/proc/self/stat`, 10 ms ticks
/// assumed; 0 elsewhere), for the `WEC_BEM_PROFILE` lines of phases run on several threads.
pub(crate) fn process_cpu() -> f64 {
    std::fs::read_to_string("/proc/self/stat")
        .ok()
        .and_then(|s| {
            // Fields after the command name in parentheses: utime and stime are 14 and 15.
            let rest = &s[s.rfind(')')? + 2..];
            let f: Vec<&str> = rest.split_whitespace().collect();
            Some((f.get(11)?.parse::<f64>().ok()? + f.get(12)?.parse::<f64>().ok()?) * 0.01)
        })
        .unwrap_or(0.0)
}

/// Whether `WEC_BEM_PROFILE` asks for per-phase profile lines on stderr.
pub(crate) fn profiling() -> bool {
    std::env::var_os("WEC_BEM_PROFILE").is_some()
}

/// One profile line on stderr (a full or closed stderr is ignored: eprintln! would panic).
pub(crate) fn profile_line(s: &str) {
    use std::io::Write;
    let _ = writeln!(std::io::stderr(), "{s}");
}

/// Dense complex matrices kept between the frequencies one worker solves (the influence
/// matrices and the LU copy of their square part): a fresh allocation of that size is
/// zeroed page by page by the operating system (18 % of the CPU time of a 2156-panel run).
/// Dropped with the frequency loop.
#[derive(Default)]
struct Workspace {
    bufs: Vec<Mat<C>>,
}

impl Workspace {
    /// A matrix of the given shape with unspecified contents (every entry is written by
    /// the caller).
    fn take(&mut self, rows: usize, cols: usize) -> Mat<C> {
        match self
            .bufs
            .iter()
            .position(|m| m.nrows() == rows && m.ncols() == cols)
        {
            Some(k) => self.bufs.swap_remove(k),
            None => Mat::<C>::zeros(rows, cols),
        }
    }

    /// Keep a matrix for the next frequency (at most four).
    fn give(&mut self, m: Mat<C>) {
        if self.bufs.len() < 4 && m.nrows() * m.ncols() > 0 {
            self.bufs.push(m);
        }
    }
}

/// Real Rankine matrices (image sign +1) per group element, reused at every frequency.
struct RankineCache {
    s: Vec<Mat<f64>>,
    d: Vec<Mat<f64>>,
}

/// Largest number of frequencies of one [`solve`] (a run of more would take hours with no
/// end in sight; split the list into several runs).
pub const MAX_FREQUENCIES: usize = 2000;
/// Largest number of wave headings of one [`solve`].
pub const MAX_HEADINGS: usize = 360;

/// Solve the radiation (all active DOFs) and diffraction (all headings) problems at the
/// angular frequencies `omegas` [rad/s] (any order; output ascending), in parallel over
/// frequencies.
///
/// Errors: an invalid mesh (open, inward normals, above the water, outside the stored
/// symmetric region), a frequency ≤ 0 or non-finite, duplicated frequencies, more than
/// [`MAX_FREQUENCIES`] frequencies or [`MAX_HEADINGS`] headings, invalid options, or a
/// singular system.
pub fn solve(
    problem: &Problem,
    omegas: &[f64],
    options: &SolverOptions,
) -> Result<BemResults, BemError> {
    solve_with_progress(problem, omegas, options, &|_, _| {})
}

/// As [`solve`], calling `progress(done, total)` after each frequency is solved (from the
/// worker threads, in completion order), so that a long run can show it is moving.
pub fn solve_with_progress(
    problem: &Problem,
    omegas: &[f64],
    options: &SolverOptions,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<BemResults, BemError> {
    solve_with_solver(
        problem,
        omegas,
        options,
        LinearSolver::from_env()?,
        progress,
    )
}

/// Smallest number of wetted panels (without symmetry) from which [`LinearSolver::Auto`]
/// takes the compressed route: from about there it is faster than the dense LU (measured
/// with one thread, one frequency: a 3 068-panel barge 4.0 s of CPU against 6.2 s, a
/// 2 912-panel flap 5.3 s against 5.9 s; docs/performance.md) and far smaller in memory.
pub const COMPRESSED_MIN_PANELS: usize = 3000;

/// The linear algebra of a solve.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum LinearSolver {
    /// The compressed route for a problem without symmetry of at least
    /// [`COMPRESSED_MIN_PANELS`] wetted panels, or whose dense solve would exceed the memory
    /// limit; [`LinearSolver::Dense`] otherwise (and always with symmetry).
    Auto,
    /// Dense influence matrices, LU (least squares through LU + Woodbury, or QR, with a lid).
    Dense,
    /// H-matrices with adaptive cross approximation and LSMR ([`crate::compressed`]);
    /// meshes without symmetry only (a symmetric problem is solved densely).
    Compressed(AcaOptions),
}

impl LinearSolver {
    /// [`LinearSolver::Auto`], unless the environment variable `WEC_BEM_SOLVER` is `dense`
    /// or `compressed` (benchmarks).
    pub fn from_env() -> Result<LinearSolver, BemError> {
        match std::env::var("WEC_BEM_SOLVER") {
            Err(_) => Ok(LinearSolver::Auto),
            Ok(v) => match v.as_str() {
                "" | "auto" => Ok(LinearSolver::Auto),
                "dense" => Ok(LinearSolver::Dense),
                "compressed" => {
                    // Optional tuning for benchmarks: WEC_BEM_ACA = "leaf,eta,aca_tol,lsmr_tol".
                    let mut o = AcaOptions::default();
                    if let Ok(t) = std::env::var("WEC_BEM_ACA") {
                        let v: Vec<f64> = t.split(',').filter_map(|x| x.parse().ok()).collect();
                        if v.len() == 4 {
                            o.leaf_size = v[0] as usize;
                            o.eta = v[1];
                            o.aca_tolerance = v[2];
                            o.solver_tolerance = v[3];
                        }
                    }
                    Ok(LinearSolver::Compressed(o))
                }
                other => Err(BemError::out_of_range(
                    "WEC_BEM_SOLVER",
                    other,
                    "auto, dense or compressed",
                )),
            },
        }
    }

    /// The tolerances of the compressed route for `problem`, or `None` for the dense one.
    /// `n_omega` frequencies (for the memory estimate of the dense route).
    fn resolve(&self, problem: &Problem, n_omega: usize) -> Option<AcaOptions> {
        match *self {
            _ if problem.symmetry.order() != 1 => None,
            LinearSolver::Dense => None,
            LinearSolver::Compressed(o) => Some(o),
            LinearSolver::Auto => {
                let nb: usize = problem.bodies.iter().map(|b| b.mesh.n_panels()).sum();
                (nb >= COMPRESSED_MIN_PANELS || check_memory(problem, n_omega).is_err())
                    .then(AcaOptions::default)
            }
        }
    }
}

/// The matrices shared by every frequency of a run (one per run: the size difference of
/// the variants does not matter).
#[allow(clippy::large_enum_variant)]
enum Backend<'a> {
    /// Dense Rankine matrices.
    Dense(RankineCache),
    /// Compressed Rankine part over the block structure.
    Compressed {
        st: compressed::Structure,
        rankine: compressed::RankineH,
        entries: compressed::Entries<'a>,
        aca: AcaOptions,
    },
}

/// As [`solve_with_progress`], with the linear algebra chosen by `solver`.
pub fn solve_with_solver(
    problem: &Problem,
    omegas: &[f64],
    options: &SolverOptions,
    solver: LinearSolver,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<BemResults, BemError> {
    if omegas.len() > MAX_FREQUENCIES {
        return Err(BemError::out_of_range(
            "omega",
            format!("{} frequencies", omegas.len()),
            &format!(
                "at most {MAX_FREQUENCIES} frequencies per run (split the list into several runs)"
            ),
        ));
    }
    if options.headings.len() > MAX_HEADINGS {
        return Err(BemError::out_of_range(
            "headings",
            format!("{} headings", options.headings.len()),
            &format!("at most {MAX_HEADINGS} headings per run"),
        ));
    }
    let opts = validate_options(options)?;
    let mut omega: Vec<f64> = Vec::with_capacity(omegas.len());
    for (i, &w) in omegas.iter().enumerate() {
        if !(w.is_finite() && w > 0.0) {
            return Err(BemError::out_of_range(
                &format!("omega[{i}]"),
                w,
                "a finite angular frequency > 0 rad/s",
            ));
        }
        omega.push(w);
    }
    if omega.is_empty() {
        return Err(BemError::out_of_range(
            "omega",
            "[]",
            "at least one frequency",
        ));
    }
    omega.sort_by(f64::total_cmp);
    if let Some(w) = omega.windows(2).find(|w| w[0] == w[1]) {
        return Err(BemError::out_of_range(
            "omega",
            format!("{} (repeated)", w[0]),
            "distinct frequencies",
        ));
    }

    let t_start = Instant::now();
    let c_start = process_cpu();
    // The deep-water tables of the Green function are built once per process (≈ 0.1 s).
    crate::green::deep::init_tables();
    let t_green = t_start.elapsed().as_secs_f64();
    check_above_sea_bed(problem, opts.depth)?;
    let aca = solver.resolve(problem, omega.len());
    let concurrent = omega.len().min(rayon::current_num_threads()).max(1);
    if aca.is_none() {
        check_memory(problem, omega.len())?;
    }
    let (geo, hyd) = build_geometry(problem)?;
    let dofs = dof_list(problem)?;
    let normals = generalised_normals(&geo, problem, &dofs);
    let n_rhs = dofs.len()
        + if opts.diffraction {
            opts.headings.len()
        } else {
            0
        };
    // In deep water the A(∞) Rankine matrices come out of the same pass over the exact
    // integrals (direct term minus the mirror instead of plus).
    let split = opts.infinite_frequency && opts.depth == Depth::Infinite;
    let mut inf_cache = None;
    let backend = match aca {
        None => {
            let (cache, minus) =
                rankine_split(&geo, &wave_images(opts.depth), geo.nb + geo.nl, split);
            inf_cache = minus;
            Backend::Dense(cache)
        }
        Some(aca) => {
            let st = compressed::Structure::new(&geo, geo.nb + geo.nl, &aca);
            check_memory_compressed(&geo, &st, concurrent, n_rhs)?;
            let entries = compressed::Entries::new(&geo, &wave_images(opts.depth));
            let rankine = compressed::RankineH::new(&st, &entries, true);
            Backend::Compressed {
                st,
                rankine,
                entries,
                aca,
            }
        }
    };
    let t_setup = t_start.elapsed().as_secs_f64() - t_green;
    if profiling() {
        profile_line(&format!(
            "setup {t_setup:.4} s (process CPU {:.2} s, tables included)",
            process_cpu() - c_start
        ));
    }

    // The limits first (their matrices are freed before the frequencies' larger ones).
    let t_limits = Instant::now();
    let c_limits = process_cpu();
    let added_mass_infinite = if opts.infinite_frequency {
        Some(match (&backend, inf_cache.take()) {
            (Backend::Dense(_), Some(cache)) => {
                limit_added_mass_cached(&geo, &normals, &cache, opts.density)?
            }
            _ => limit_added_mass(
                &geo,
                &normals,
                &infinite_frequency_images(opts.depth, 24),
                opts.density,
                aca,
            )?,
        })
    } else {
        None
    };
    let added_mass_zero = if opts.zero_frequency && opts.depth == Depth::Infinite {
        // ω → 0 in deep water: the positive mirror, the Rankine part of every frequency.
        Some(match &backend {
            Backend::Dense(cache) => limit_added_mass_cached(&geo, &normals, cache, opts.density)?,
            _ => limit_added_mass(
                &geo,
                &normals,
                &wave_images(Depth::Infinite),
                opts.density,
                aca,
            )?,
        })
    } else {
        None
    };
    let t_limits = t_limits.elapsed().as_secs_f64();
    if profiling() {
        profile_line(&format!(
            "limits {t_limits:.4} s (process CPU {:.2} s)",
            process_cpu() - c_limits
        ));
    }

    let t0 = Instant::now();
    let par_inner = omega.len() < rayon::current_num_threads();
    let done = std::sync::atomic::AtomicUsize::new(0);
    let total = omega.len();
    let per_freq: Vec<FreqResult> = omega
        .par_iter()
        .map_init(Workspace::default, |ws, &w| {
            let r = solve_frequency(&geo, &backend, &normals, &dofs, w, &opts, par_inner, ws);
            let k = done.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1;
            progress(k, total);
            r
        })
        .collect::<Result<_, _>>()?;
    let seconds_per_frequency = t0.elapsed().as_secs_f64() / omega.len() as f64;
    let timing = Timing {
        green_tables: t_green,
        setup: t_setup,
        per_frequency: seconds_per_frequency,
        limits: t_limits,
        total: t_start.elapsed().as_secs_f64(),
    };
    assemble_results(
        problem,
        &geo,
        hyd,
        dofs,
        omega,
        per_freq,
        added_mass_infinite,
        added_mass_zero,
        &opts,
        timing,
    )
}

/// Estimated peak bytes of the dense matrices of a solve with `order` symmetry blocks of
/// `nb` wetted panels and `nl` lid points each, `concurrent` frequencies in flight at once:
/// the real Rankine cache `2·order·(nb+nl)·nb` `f64`, and per frequency the complex influence
/// matrices and their character blocks `4·order·(nb+nl)·nb` plus the factorised systems
/// `2·order·nb²` `Complex64` (16 bytes). The estimate of the dominant arrays only; the
/// geometry, right-hand sides and results add O(panels).
pub fn memory_estimate(order: usize, nb: usize, nl: usize, concurrent: usize) -> u64 {
    let (o, nb, nr, c) = (order as u64, nb as u64, (nb + nl) as u64, concurrent as u64);
    let cache = 2u64
        .saturating_mul(o)
        .saturating_mul(nr)
        .saturating_mul(nb)
        .saturating_mul(8);
    let per_freq = 4u64
        .saturating_mul(o)
        .saturating_mul(nr)
        .saturating_mul(nb)
        .saturating_add(2u64.saturating_mul(o).saturating_mul(nb).saturating_mul(nb))
        .saturating_mul(16);
    cache.saturating_add(per_freq.saturating_mul(c.max(1)))
}

/// In finite depth `h` every wetted vertex must lie above the sea bed, `z > −h` (a body
/// through the bottom has no meaning for the Green function of MODEL.md §5).
fn check_above_sea_bed(problem: &Problem, depth: Depth) -> Result<(), BemError> {
    let Depth::Finite(h) = depth else {
        return Ok(());
    };
    for body in &problem.bodies {
        let z_min = body
            .mesh
            .vertices
            .iter()
            .map(|p| p.z)
            .fold(f64::INFINITY, f64::min);
        if z_min <= -h {
            return Err(BemError::out_of_range(
                "depth",
                h,
                &format!(
                    "deeper than body '{}', which reaches z = {z_min} m (the sea bed is at z = −{h} m)",
                    body.name
                ),
            ));
        }
    }
    Ok(())
}

/// Refuse a problem whose [`memory_estimate`] exceeds the memory limit
/// ([`wec_waves::limits`]), before the geometry or any matrix is built (the stored meshes
/// give the block sizes: `nb` wetted panels and `nl` lid panels per symmetry block).
fn check_memory(problem: &Problem, n_omega: usize) -> Result<(), BemError> {
    let order = problem.symmetry.order();
    let nb: usize = problem.bodies.iter().map(|b| b.mesh.n_panels()).sum();
    let nl: usize = problem
        .bodies
        .iter()
        .map(|b| b.lid.as_ref().map_or(0, |l| l.n_panels()))
        .sum();
    let concurrent = n_omega.min(rayon::current_num_threads()).max(1);
    let bytes = memory_estimate(order, nb, nl, concurrent);
    wec_waves::limits::check_memory(
        &format!(
            "the BEM solve of {} wetted panels ({order} symmetry block(s) of {nb}, {nl} lid \
             points each)",
            order * nb
        ),
        bytes,
        &format!(
            "dense influence matrices, {concurrent} frequency solve(s) in parallel; without \
             symmetry (symmetry none) the default solver takes the compressed route, which \
             needs far less"
        ),
    )
    .map_err(|e| BemError::Resource(e.to_string()))
}

/// Refuse a compressed solve whose [`compressed::memory_estimate`] exceeds the memory
/// limit, before any matrix is built (the block structure is known from the geometry).
fn check_memory_compressed(
    geo: &Geometry,
    st: &compressed::Structure,
    concurrent: usize,
    n_rhs: usize,
) -> Result<(), BemError> {
    let bytes = compressed::memory_estimate(st, concurrent, n_rhs);
    wec_waves::limits::check_memory(
        &format!(
            "the compressed BEM solve of {} wetted panels and {} lid points",
            geo.nb, geo.nl
        ),
        bytes,
        &format!(
            "H-matrices: {} near-field entries, low-rank blocks at rank {}, {concurrent} \
             frequency solve(s) in parallel",
            st.near_entries(),
            compressed::TYPICAL_RANK
        ),
    )
    .map_err(|e| BemError::Resource(e.to_string()))
}

/// Wall-clock times of a run [s].
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Timing {
    /// Building the deep-water Green-function tables (once per process; 0 when already built).
    pub green_tables: f64,
    /// Mesh checks, hydrostatics and the frequency-independent Rankine matrices.
    pub setup: f64,
    /// The frequency loop divided by the number of frequencies.
    pub per_frequency: f64,
    /// The A(∞) / A(0) solves.
    pub limits: f64,
    /// Everything.
    pub total: f64,
}

fn validate_options(o: &SolverOptions) -> Result<SolverOptions, BemError> {
    require_positive("density", o.density)?;
    require_positive("gravity", o.gravity)?;
    match o.depth {
        Depth::Infinite => {}
        Depth::Finite(h) => {
            require_positive("depth", h)?;
        }
    }
    if let Some((i, b)) = o.headings.iter().enumerate().find(|(_, b)| !b.is_finite()) {
        return Err(BemError::out_of_range(
            &format!("headings[{i}]"),
            b,
            "a finite angle in rad",
        ));
    }
    if o.diffraction && o.headings.is_empty() {
        return Err(BemError::out_of_range(
            "headings",
            "[]",
            "at least one heading when diffraction is solved",
        ));
    }
    Ok(o.clone())
}

/// Check the meshes and lay out the panels.
pub(crate) fn build_geometry(problem: &Problem) -> Result<(Geometry, Vec<Hydrostatics>), BemError> {
    let symmetry = problem.symmetry.validated()?;
    if problem.bodies.is_empty() {
        return Err(BemError::out_of_range("bodies", 0, "at least one body"));
    }
    let order = symmetry.order();
    let mut base: Vec<Panel> = Vec::new();
    let mut owner = Vec::new();
    let mut lid_points: Vec<Point> = Vec::new();
    let mut union = Mesh::default();
    let mut hyd = Vec::new();
    for (b, body) in problem.bodies.iter().enumerate() {
        if body.mesh.n_panels() == 0 {
            return Err(BemError::Mesh(format!(
                "body '{}' has no panels",
                body.name
            )));
        }
        let part = SymmetricMesh {
            part: body.mesh.clone(),
            symmetry,
        };
        part.check_region()
            .map_err(|e| BemError::Mesh(format!("body '{}': {e}", body.name)))?;
        let panels = body
            .mesh
            .panels()
            .map_err(|e| BemError::Mesh(format!("body '{}': {e}", body.name)))?;
        let full = part.full();
        union = union.joined(&full);
        hyd.push(
            hydrostatics(&full.panels()?)
                .map_err(|e| BemError::Mesh(format!("body '{}': {e}", body.name)))?,
        );
        base.extend_from_slice(&panels);
        owner.extend(std::iter::repeat_n(b, panels.len()));
    }
    // The union of all bodies must be closed below the waterline with outward normals.
    union
        .check(&[])
        .map_err(|e| BemError::Mesh(format!("wetted surface of all bodies: {e}")))?;
    for body in &problem.bodies {
        if let Some(l) = &body.lid {
            let panels = l
                .panels()
                .map_err(|e| BemError::Mesh(format!("lid of body '{}': {e}", body.name)))?;
            for (i, p) in panels.iter().enumerate() {
                if p.normal.z.abs() < 0.99 || p.corners().iter().any(|v| v.z > 1e-9) {
                    return Err(BemError::Mesh(format!(
                        "lid panel {i} of body '{}' must be horizontal and not above z = 0 \
                         (normal ({:.3}, {:.3}, {:.3}))",
                        body.name, p.normal.x, p.normal.y, p.normal.z
                    )));
                }
            }
            // Only the centroids are used (collocation points): they must lie in the stored
            // region; their images under the symmetry give the whole lid.
            let tol = 1e-6 * l.size().max(1e-300);
            if let Some(p) = panels
                .iter()
                .find(|p| !symmetry.in_fundamental_region(&p.centroid, tol))
            {
                return Err(BemError::Mesh(format!(
                    "lid of body '{}': the panel centroid ({:.4}, {:.4}, {:.4}) lies outside \
                     the region stored for the symmetry {symmetry:?}",
                    body.name, p.centroid.x, p.centroid.y, p.centroid.z
                )));
            }
            lid_points.extend(panels.iter().map(|p| p.centroid));
        }
    }
    let nb = base.len();
    let nl = lid_points.len();
    let images: Vec<Vec<Panel>> = (0..order)
        .map(|k| {
            let q = symmetry.element(k);
            base.iter().map(|p| p.transformed(&q)).collect()
        })
        .collect();
    let gauss = images
        .iter()
        .map(|v| {
            v.iter()
                .map(|p| [p.gauss_points(1), p.gauss_points(2), p.gauss_points(3)])
                .collect()
        })
        .collect();
    let mut field: Vec<Point> = base.iter().map(|p| p.centroid).collect();
    field.extend(lid_points);
    Ok((
        Geometry {
            symmetry,
            order,
            nb,
            nl,
            images,
            field,
            owner,
            chars: (0..order)
                .map(|chi| (0..order).map(|g| symmetry.character(chi, g)).collect())
                .collect(),
            gauss,
            inverse: (0..order)
                .map(|k| match symmetry {
                    Symmetry::Rotation(n) => (n - k) % n,
                    _ => k,
                })
                .collect(),
        },
        hyd,
    ))
}

fn dof_list(problem: &Problem) -> Result<Vec<Dof>, BemError> {
    let mut dofs = Vec::new();
    for (b, body) in problem.bodies.iter().enumerate() {
        let mut modes = body.modes.clone();
        modes.sort();
        modes.dedup();
        dofs.extend(modes.into_iter().map(|m| Dof::new(b, m)));
    }
    if dofs.is_empty() {
        return Err(BemError::out_of_range(
            "modes",
            "none",
            "at least one active degree of freedom",
        ));
    }
    Ok(dofs)
}

/// Generalised normals `n_d` on every full wetted panel (0 on other bodies), one vector per DOF.
fn generalised_normals(geo: &Geometry, problem: &Problem, dofs: &[Dof]) -> Vec<Vec<f64>> {
    dofs.iter()
        .map(|dof| {
            let xr = problem.bodies[dof.body].rotation_centre;
            (0..geo.n_full())
                .map(|f| {
                    let (p, b) = geo.full(f);
                    if b != dof.body {
                        return 0.0;
                    }
                    let m = dof.mode.index();
                    if m < 3 {
                        p.normal[m]
                    } else {
                        (p.centroid - xr).cross(&p.normal)[m - 3]
                    }
                })
                .collect()
        })
        .collect()
}

/// Solid angle of a panel seen from `x` (the double-layer integral `∫ ∂(1/r)/∂n_ξ dS`), by
/// a point dipole far away.
#[inline]
pub(crate) fn solid_angle(p: &Panel, x: &Point) -> f64 {
    let r = x - p.centroid;
    let d2 = r.norm_squared();
    if d2 > (crate::rankine::ONE_POINT_RATIO * p.radius).powi(2) {
        p.area * p.normal.dot(&r) / (d2 * d2.sqrt())
    } else {
        crate::rankine::solid_angle(p, x, p.normal.dot(&r))
    }
}

/// Rankine matrices `(S_k, D_k)` (real) of every group element for the images `images`.
fn rankine_matrices(geo: &Geometry, images: &[Image], rows: usize) -> RankineCache {
    rankine_split(geo, images, rows, false).0
}

/// The Rankine matrices of [`rankine_matrices`]; with `split`, also `(S_k, D_k)` of the
/// direct term minus the images (`1/|x − ξ| − Σ w/|x − ξ_img|`, first `nb` rows used): in deep
/// water the image of the finite-frequency kernel is the `+1` free-surface mirror and that
/// of `A(∞)` the `−1` mirror, so one pass over the exact integrals serves both. Each entry
/// takes the potential and the solid angle of a panel and of its images in one pass
/// ([`crate::rankine::source_and_solid_angle`], far-field Gauss points from [`Geometry`]).
fn rankine_split(
    geo: &Geometry,
    images: &[Image],
    rows: usize,
    split: bool,
) -> (RankineCache, Option<RankineCache>) {
    use crate::rankine::source_and_solid_angle;
    let nb = geo.nb;
    let parts: Vec<_> = (0..geo.order)
        .into_par_iter()
        .map(|k| {
            let mut s = Mat::<f64>::zeros(rows, nb);
            let mut d = Mat::<f64>::zeros(rows, nb);
            let (mut s2, mut d2) = if split {
                (Mat::<f64>::zeros(nb, nb), Mat::<f64>::zeros(nb, nb))
            } else {
                (Mat::<f64>::zeros(0, 0), Mat::<f64>::zeros(0, 0))
            };
            for j in 0..nb {
                let src = &geo.images[k][j];
                let g2 = &geo.gauss[k][j][1];
                let imgs: Vec<(Panel, GaussRule, f64)> = images
                    .iter()
                    .map(|im| {
                        let pts = g2.iter().map(|&(q, w)| (im.point(&q), w)).collect();
                        (im.panel(src), pts, im.weight)
                    })
                    .collect();
                for (i, x) in geo.field[..rows].iter().enumerate() {
                    let (s0, mut d0) = source_and_solid_angle(src, g2, x);
                    if k == 0 && i == j {
                        d0 = 0.0; // principal value; the jump 2π is added by `assemble`
                    }
                    let (mut si, mut di) = (0.0, 0.0);
                    for (p, pts, w) in &imgs {
                        let (a, b) = source_and_solid_angle(p, pts, x);
                        si += w * a;
                        di += w * b;
                    }
                    s[(i, j)] = s0 + si;
                    d[(i, j)] = d0 + di;
                    if split && i < nb {
                        s2[(i, j)] = s0 - si;
                        d2[(i, j)] = d0 - di;
                    }
                }
            }
            ((s, d), (s2, d2))
        })
        .collect();
    let (plus, minus): (Vec<_>, Vec<_>) = parts.into_iter().unzip();
    let (s, d) = plus.into_iter().unzip();
    let minus = split.then(|| {
        let (s, d) = minus.into_iter().unzip();
        RankineCache { s, d }
    });
    (RankineCache { s, d }, minus)
}

/// Gauss order (1, 2 or 3) for the wave term of a source panel of radius `rho` whose
/// centroid's mirror image in z = 0 is at distance `d` from the field point; `k` the
/// wavenumber. The wave term is singular only at the image point (logarithmically), and
/// oscillates on the scale 1/k.
#[inline]
pub(crate) fn wave_order(d: f64, rho: f64, k: f64) -> usize {
    let kr = k * rho;
    if d < 2.5 * rho || kr > 1.0 {
        3
    } else if d < 5.0 * rho || kr > 0.4 {
        2
    } else {
        1
    }
}

/// Distance from `x` to the mirror image in z = 0 of `c`.
#[inline]
pub(crate) fn image_distance(x: &Point, c: &Point) -> f64 {
    let (dx, dy, dz) = (x.x - c.x, x.y - c.y, x.z + c.z);
    (dx * dx + dy * dy + dz * dz).sqrt()
}

/// Wave term `(G, ∂G/∂r, ∂G/∂ζ)` at horizontal distance `r` for a field point at depth `z`
/// and a source at depth `zeta`, and the same for the field and source exchanged (the
/// wave terms are reciprocal: `G(x, ξ) = G(ξ, x)`).
#[inline]
fn wave_terms(kernel: &Kernel, r: f64, z: f64, zeta: f64) -> WavePair {
    match kernel {
        Kernel::Deep(g) => {
            // G_w depends on z + ζ: ∂/∂ζ = ∂/∂z, and the exchange changes nothing.
            let t = g.wave_part(r, z, zeta);
            let v = [t.value, t.d_dr, t.d_dz];
            (v, v)
        }
        Kernel::Finite(g) => {
            // ∂G/∂ζ (r, z, ζ) = ∂G/∂z (r, ζ, z).
            let t = g.eval(r, z, zeta);
            let u = g.eval(r, zeta, z);
            ([t.value, t.d_dr, u.d_dz], [u.value, u.d_dr, t.d_dz])
        }
        Kernel::DeepBed(g, h) => {
            let t = g.wave_part(r, z, zeta);
            let w = z + zeta + 2.0 * h;
            let q2 = r * r + w * w;
            let inv = q2.sqrt().recip();
            let q3 = inv * inv * inv;
            let v = [t.value - inv, t.d_dr + r * q3, t.d_dz + w * q3];
            (v, v)
        }
        Kernel::Rankine => unreachable!("no wave term"),
    }
}

/// Add the wave term of source panel `src` (Gauss points `pts`) seen from `x` to `(S, D)`.
#[inline]
pub(crate) fn add_wave(
    kernel: &Kernel,
    src: &Panel,
    pts: &[(Point, f64)],
    x: &Point,
    sv: &mut C,
    dv: &mut C,
) {
    for &(q, w) in pts {
        let (dx, dy) = (x.x - q.x, x.y - q.y);
        let r = (dx * dx + dy * dy).sqrt();
        let (t, _) = wave_terms(kernel, r, x.z, q.z);
        accumulate(&t, dx, dy, r, src, w, sv, dv);
    }
}

/// `S += w G`, `D += w ∂G/∂n_ξ` from the wave terms `t = (G, ∂G/∂r, ∂G/∂ζ)` with
/// `(dx, dy) = (x − ξ)_h`: the horizontal source derivative is `−∂/∂r` along `(x − ξ)_h`.
#[allow(clippy::too_many_arguments)]
#[inline]
fn accumulate(t: &[C; 3], dx: f64, dy: f64, r: f64, src: &Panel, w: f64, sv: &mut C, dv: &mut C) {
    let n = src.normal;
    let radial = if r > 1e-12 * src.radius {
        (dx * n.x + dy * n.y) / r
    } else {
        0.0
    };
    *sv += t[0] * w;
    *dv += (t[2] * n.z - t[1] * radial) * w;
}

/// The matrices `(S_k, A_k)` of every group element: `A = 2π I − D` on the wetted rows,
/// `−D` on the lid rows (included when `with_lid`). `rankine` holds the Rankine part
/// (for the images of the kernel), the wave part is added here.
///
/// Between wetted panels far enough apart for the one-point rule, the wave term at the
/// centroids is reciprocal, `(i, j, k) ↔ (j, i, k⁻¹)`, so only half of those pairs are
/// evaluated (when the table fits in memory).
fn assemble(
    geo: &Geometry,
    rankine: &RankineCache,
    kernel: &Kernel,
    with_lid: bool,
    parallel: bool,
    ws: Option<&mut Workspace>,
) -> Vec<(Mat<C>, Mat<C>)> {
    let nb = geo.nb;
    let nr = if with_lid { nb + geo.nl } else { nb };
    let kw = match kernel {
        Kernel::Rankine => None,
        Kernel::Deep(g) | Kernel::DeepBed(g, _) => Some(g.k()),
        Kernel::Finite(g) => Some(g.wavenumber()),
    };
    let base = &geo.images[0];
    // One-point decision for wetted pairs, symmetric in (i, j): the larger radius.
    let one_point = |k: usize, i: usize, j: usize, kw: f64| -> bool {
        let src = &geo.images[k][j];
        let rho = src.radius.max(base[i].radius);
        wave_order(image_distance(&geo.field[i], &src.centroid), rho, kw) == 1
    };
    let canonical = |k: usize, i: usize, j: usize| i < j || (i == j && k <= geo.inverse[k]);
    if let (Some(kw), 1, false) = (kw, geo.order, parallel) {
        let mut own = Workspace::default();
        let ws = ws.unwrap_or(&mut own);
        return vec![assemble_plain_reciprocal(geo, rankine, kernel, nr, kw, ws)];
    }
    // Reciprocal table of one-point wave terms: forward and exchanged triples (kept small;
    // without symmetry and with few frequencies the plain path is used).
    let use_table = kw.is_some() && geo.order > 1 && geo.order * nb * nb <= 1 << 18;
    let table: Vec<Vec<Option<WavePair>>> = match kw {
        Some(kw) if use_table => (0..geo.order)
            .into_par_iter()
            .map(|k| {
                let mut t = vec![None; nb * nb];
                for i in 0..nb {
                    let x = &geo.field[i];
                    for j in 0..nb {
                        if canonical(k, i, j) && one_point(k, i, j, kw) {
                            let c = &geo.images[k][j].centroid;
                            let (dx, dy) = (x.x - c.x, x.y - c.y);
                            let r = (dx * dx + dy * dy).sqrt();
                            t[i * nb + j] = Some(wave_terms(kernel, r, x.z, c.z));
                        }
                    }
                }
                t
            })
            .collect(),
        _ => Vec::new(),
    };
    let one = |k: usize| {
        let mut s = Mat::<C>::zeros(nr, nb);
        let mut a = Mat::<C>::zeros(nr, nb);
        for j in 0..nb {
            let src = &geo.images[k][j];
            for (i, x) in geo.field[..nr].iter().enumerate() {
                let mut sv = C::new(rankine.s[k][(i, j)], 0.0);
                let mut dv = C::new(rankine.d[k][(i, j)], 0.0);
                if let Some(kw) = kw {
                    let c = &src.centroid;
                    if i < nb && use_table && one_point(k, i, j, kw) {
                        let t = if canonical(k, i, j) {
                            table[k][i * nb + j].expect("computed").0
                        } else {
                            table[geo.inverse[k]][j * nb + i].expect("computed").1
                        };
                        let (dx, dy) = (x.x - c.x, x.y - c.y);
                        let r = (dx * dx + dy * dy).sqrt();
                        accumulate(&t, dx, dy, r, src, src.area, &mut sv, &mut dv);
                    } else {
                        let rho = if i < nb {
                            src.radius.max(base[i].radius)
                        } else {
                            src.radius
                        };
                        let order = wave_order(image_distance(x, c), rho, kw);
                        add_wave(
                            kernel,
                            src,
                            &geo.gauss[k][j][order - 1],
                            x,
                            &mut sv,
                            &mut dv,
                        );
                    }
                }
                s[(i, j)] = sv;
                a[(i, j)] = if k == 0 && i == j { 2.0 * PI - dv } else { -dv };
            }
        }
        (s, a)
    };
    (0..geo.order).into_par_iter().map(one).collect()
}

/// [`assemble`] without symmetry, sequentially: each one-point pair of wetted panels is
/// evaluated once and fills both `(i, j)` and `(j, i)` (reciprocity of the wave term).
fn assemble_plain_reciprocal(
    geo: &Geometry,
    rankine: &RankineCache,
    kernel: &Kernel,
    nr: usize,
    kw: f64,
    ws: &mut Workspace,
) -> (Mat<C>, Mat<C>) {
    let nb = geo.nb;
    let p = &geo.images[0];
    // Every entry is written once, its Rankine part plus its wave term, either at its own
    // visit or, for a one-point pair, at the visit of the exchanged pair; `d` holds −D (the
    // sign of A = 2π I − D; negation is exact).
    let (rs, rd) = (&rankine.s[0], &rankine.d[0]);
    let mut s = ws.take(nr, nb);
    let mut d = ws.take(nr, nb);
    // Tiles of TILE × TILE entries, so that the exchanged entries (j, i) written with (i, j)
    // stay in cache.
    const TILE: usize = 32;
    for j0 in (0..nb).step_by(TILE) {
        for i0 in (0..nr).step_by(TILE) {
            for j in j0..(j0 + TILE).min(nb) {
                let src = &p[j];
                for i in i0..(i0 + TILE).min(nr) {
                    let x = &geo.field[i];
                    let (mut sv, mut dv) = (C::new(0.0, 0.0), C::new(0.0, 0.0));
                    let rho = if i < nb {
                        src.radius.max(p[i].radius)
                    } else {
                        src.radius
                    };
                    let order = wave_order(image_distance(x, &src.centroid), rho, kw);
                    if i < nb && i != j && order == 1 {
                        if i > j {
                            continue; // filled from (j, i)
                        }
                        let c = &src.centroid;
                        let (dx, dy) = (x.x - c.x, x.y - c.y);
                        let r = (dx * dx + dy * dy).sqrt();
                        let (fwd, exch) = wave_terms(kernel, r, x.z, c.z);
                        accumulate(&fwd, dx, dy, r, src, src.area, &mut sv, &mut dv);
                        let (mut sv2, mut dv2) = (C::new(0.0, 0.0), C::new(0.0, 0.0));
                        accumulate(&exch, -dx, -dy, r, &p[i], p[i].area, &mut sv2, &mut dv2);
                        s[(j, i)] = C::new(rs[(j, i)], 0.0) + sv2;
                        d[(j, i)] = C::new(-rd[(j, i)], 0.0) - dv2;
                    } else {
                        add_wave(
                            kernel,
                            src,
                            &geo.gauss[0][j][order - 1],
                            x,
                            &mut sv,
                            &mut dv,
                        );
                    }
                    s[(i, j)] = C::new(rs[(i, j)], 0.0) + sv;
                    d[(i, j)] = C::new(-rd[(i, j)], 0.0) - dv;
                }
            }
        }
    }
    // A = 2π I − D on the wetted rows, −D on the lid rows.
    for i in 0..nb {
        d[(i, i)] += 2.0 * PI;
    }
    (s, d)
}

/// One factored block: LU (square) or QR (with lid rows), and `Ŝ_χ`.
enum BlockSolver {
    Lu(Mat<C>, Vec<usize>, Vec<usize>),
    Qr(faer::linalg::solvers::Qr<C>),
    /// Least squares through the LU of the square part, see [`LuLeastSquares`].
    LuLs(Box<LuLeastSquares>),
}

/// Least-squares solution of `[A_B; A_L] x ≈ [b_B; b_L]` (`A_B` square, `n × n`; `A_L`
/// the `m` lid rows) from the LU of `A_B`: with `y = A_B x` and `Z = A_B^{−H} A_Lᴴ`
/// (`n × m`), the normal equations become `(I + Z Zᴴ) y = b_B + Z b_L`, solved with the
/// Woodbury identity `y = u − Z (I + Zᴴ Z)⁻¹ Zᴴ u`, `u = b_B + Z b_L`. Cost: one LU of size
/// `n` and `m` extra triangular solves instead of a QR of the `(n + m) × n` matrix, about a
/// third of the time for `m ≈ n/8`. Used when `A_B` is well enough conditioned (pivot ratio
/// > 1e-9; the exact irregular frequency of a fine mesh falls back to QR).
struct LuLeastSquares {
    lu: Mat<C>,
    p: Vec<usize>,
    pi: Vec<usize>,
    z: Mat<C>,
    m_lu: Mat<C>,
    mp: Vec<usize>,
    mpi: Vec<usize>,
}

impl LuLeastSquares {
    fn new(a: &Mat<C>, par: Par, ws: &mut Workspace) -> Option<LuLeastSquares> {
        let n = a.ncols();
        let m = a.nrows() - n;
        let mut lu = ws.take(n, n);
        lu.copy_from(a.subrows(0, n));
        let Some((p, pi)) = lu_in_place_ratio(lu.as_mut(), par, 1e-9) else {
            ws.give(lu);
            return None;
        };
        // Z = A_B^{-H} A_L^H.
        let mut z = a.subrows(n, m).adjoint().to_owned();
        {
            let perm = unsafe { faer::perm::PermRef::new_unchecked(&p, &pi, n) };
            let mut mem =
                faer::dyn_stack::MemBuffer::new(lusolve::solve_transpose_in_place_scratch::<
                    usize,
                    C,
                >(n, m, par));
            let stack = faer::dyn_stack::MemStack::new(&mut mem);
            lusolve::solve_transpose_in_place_with_conj(
                lu.as_ref(),
                lu.as_ref(),
                perm,
                faer::Conj::Yes,
                z.as_mut(),
                par,
                stack,
            );
        }
        let mut m_lu = z.adjoint() * &z;
        for i in 0..m {
            m_lu[(i, i)] += C::new(1.0, 0.0);
        }
        let (mp, mpi) = lu_in_place_ratio(m_lu.as_mut(), Par::Seq, 1e-14)?;
        Some(LuLeastSquares {
            lu,
            p,
            pi,
            z,
            m_lu,
            mp,
            mpi,
        })
    }

    fn solve(&self, b: &Mat<C>) -> Mat<C> {
        let n = self.lu.nrows();
        let m = self.z.ncols();
        let mut u = b.subrows(0, n).to_owned() + &self.z * b.subrows(n, m);
        let mut w = self.z.adjoint() * &u;
        lu_solve(&self.m_lu, &self.mp, &self.mpi, &mut w);
        u -= &self.z * &w;
        lu_solve(&self.lu, &self.p, &self.pi, &mut u);
        u
    }
}

/// Solve in place with an LU from [`lu_in_place`].
fn lu_solve(lu: &Mat<C>, p: &[usize], pi: &[usize], b: &mut Mat<C>) {
    let n = lu.nrows();
    let perm = unsafe { faer::perm::PermRef::new_unchecked(p, pi, n) };
    let mut mem = faer::dyn_stack::MemBuffer::new(lusolve::solve_in_place_scratch::<usize, C>(
        n,
        b.ncols(),
        Par::Seq,
    ));
    let stack = faer::dyn_stack::MemStack::new(&mut mem);
    lusolve::solve_in_place(lu.as_ref(), lu.as_ref(), perm, b.as_mut(), Par::Seq, stack);
}

/// A factored block system: per character, the factored `Â_χ` and `Ŝ_χ`.
struct Factored {
    blocks: Vec<Option<(BlockSolver, Mat<C>)>>,
}

/// Combine the group-element matrices into character blocks and factor those `needed` marks.
fn factor_blocks(
    geo: &Geometry,
    mats: Vec<(Mat<C>, Mat<C>)>,
    needed: &[bool],
    par: Par,
    ws: Option<&mut Workspace>,
) -> Result<Factored, BemError> {
    let order = geo.order;
    let factor = |s: Mat<C>,
                  mut a: Mat<C>,
                  par: Par,
                  ws: Option<&mut Workspace>|
     -> Result<(BlockSolver, Mat<C>), BemError> {
        check_finite(&a)?;
        if a.nrows() == a.ncols() {
            let (p, pi) = lu_in_place(a.as_mut(), par)?;
            Ok((BlockSolver::Lu(a, p, pi), s))
        } else {
            if a.ncols() >= 48 {
                let mut own = Workspace::default();
                let ws = ws.unwrap_or(&mut own);
                if let Some(ls) = LuLeastSquares::new(&a, par, ws) {
                    ws.give(a);
                    return Ok((BlockSolver::LuLs(Box::new(ls)), s));
                }
            }
            let qr = a.qr();
            let r = qr.R();
            let n = r.ncols();
            let big = (0..n).map(|i| r[(i, i)].norm()).fold(0.0, f64::max);
            if (0..n).any(|i| !(r[(i, i)].norm() > 1e-13 * big)) {
                return Err(BemError::Solver("rank-deficient influence matrix".into()));
            }
            Ok((BlockSolver::Qr(qr), s))
        }
    };
    if order == 1 {
        let (s, a) = mats.into_iter().next().expect("one element");
        return Ok(Factored {
            blocks: vec![Some(factor(s, a, par, ws)?)],
        });
    }
    let (nr, nb) = (mats[0].0.nrows(), mats[0].0.ncols());
    let (s_hat, a_hat) = character_blocks(geo, &mats, needed);
    drop(mats);
    let blocks = s_hat
        .into_par_iter()
        .zip(a_hat)
        .map(|(s, a)| match (s, a) {
            (Some(s), Some(a)) => factor(s, a, Par::Seq, None).map(Some),
            _ => Ok(None),
        })
        .collect::<Result<Vec<_>, BemError>>()?;
    debug_assert!(blocks
        .iter()
        .flatten()
        .all(|b| b.1.nrows() == nr && b.1.ncols() == nb));
    Ok(Factored { blocks })
}

/// `M̂_χ = Σ_k χ(k) M_k` for the `S` and `A` matrices of every needed character. For an
/// `n`-fold rotation this is an (unnormalised inverse) DFT over the group index, done with
/// an FFT for every matrix entry: `O(n log n)` instead of `O(n²)` per entry.
#[allow(clippy::type_complexity)]
fn character_blocks(
    geo: &Geometry,
    mats: &[(Mat<C>, Mat<C>)],
    needed: &[bool],
) -> (Vec<Option<Mat<C>>>, Vec<Option<Mat<C>>>) {
    let order = geo.order;
    let (nr, nb) = (mats[0].0.nrows(), mats[0].0.ncols());
    let alloc = |_| Mat::<C>::zeros(nr, nb);
    let mut s_hat: Vec<Mat<C>> = (0..order).map(alloc).collect();
    let mut a_hat: Vec<Mat<C>> = (0..order).map(alloc).collect();
    if let Symmetry::Rotation(n) = geo.symmetry {
        let fft = rustfft::FftPlanner::<f64>::new().plan_fft_inverse(n);
        let mut buf = vec![C::new(0.0, 0.0); n];
        let mut scratch = vec![C::new(0.0, 0.0); fft.get_inplace_scratch_len()];
        for j in 0..nb {
            for i in 0..nr {
                for (which, out) in [(0usize, &mut s_hat), (1, &mut a_hat)] {
                    for (k, m) in mats.iter().enumerate() {
                        buf[k] = if which == 0 { m.0[(i, j)] } else { m.1[(i, j)] };
                    }
                    fft.process_with_scratch(&mut buf, &mut scratch);
                    for (l, o) in out.iter_mut().enumerate() {
                        o[(i, j)] = buf[l];
                    }
                }
            }
        }
    } else {
        for chi in 0..order {
            if !needed[chi] {
                continue;
            }
            for (k, (sk, ak)) in mats.iter().enumerate() {
                let c = geo.chars[chi][k];
                for j in 0..nb {
                    for i in 0..nr {
                        s_hat[chi][(i, j)] += c * sk[(i, j)];
                        a_hat[chi][(i, j)] += c * ak[(i, j)];
                    }
                }
            }
        }
    }
    let keep = |v: Vec<Mat<C>>| {
        v.into_iter()
            .zip(needed)
            .map(|(m, &n)| if n { Some(m) } else { None })
            .collect()
    };
    (keep(s_hat), keep(a_hat))
}

fn check_finite(a: &Mat<C>) -> Result<(), BemError> {
    let bad = (0..a.ncols())
        .any(|j| (0..a.nrows()).any(|i| !(a[(i, j)].re.is_finite() && a[(i, j)].im.is_finite())));
    if bad {
        Err(BemError::Solver(
            "non-finite influence coefficient (a collocation point on another panel?)".into(),
        ))
    } else {
        Ok(())
    }
}

/// [`lu_in_place`] returning `None` when a pivot is below `ratio` times the largest.
fn lu_in_place_ratio(
    mut a: MatMut<'_, C>,
    par: Par,
    ratio: f64,
) -> Option<(Vec<usize>, Vec<usize>)> {
    let (p, pi) = lu_in_place(a.rb_mut(), par).ok()?;
    let n = a.nrows();
    let big = (0..n).map(|i| a[(i, i)].norm()).fold(0.0, f64::max);
    if (0..n).all(|i| a[(i, i)].norm() > ratio * big) {
        Some((p, pi))
    } else {
        None
    }
}

/// Dense LU with partial pivoting, in place (faer); returns the row permutation.
fn lu_in_place(mut a: MatMut<'_, C>, par: Par) -> Result<(Vec<usize>, Vec<usize>), BemError> {
    let n = a.nrows();
    let mut perm = vec![0usize; n];
    let mut perm_inv = vec![0usize; n];
    let mut mem = faer::dyn_stack::MemBuffer::new(factor::lu_in_place_scratch::<usize, C>(
        n,
        n,
        par,
        Default::default(),
    ));
    let stack = faer::dyn_stack::MemStack::new(&mut mem);
    factor::lu_in_place(
        a.rb_mut(),
        &mut perm,
        &mut perm_inv,
        par,
        stack,
        Default::default(),
    );
    let big = (0..n).map(|i| a[(i, i)].norm()).fold(0.0, f64::max);
    if (0..n).any(|i| !(a[(i, i)].norm() > 1e-13 * big)) {
        return Err(BemError::Solver("singular influence matrix".into()));
    }
    Ok((perm, perm_inv))
}

impl Factored {
    /// Hand the large matrices back to `ws` for the next frequency.
    fn recycle(self, ws: &mut Workspace) {
        for (solver, s) in self.blocks.into_iter().flatten() {
            match solver {
                BlockSolver::Lu(lu, _, _) => ws.give(lu),
                BlockSolver::LuLs(ls) => ws.give(ls.lu),
                BlockSolver::Qr(_) => {}
            }
            ws.give(s);
        }
    }

    /// Potentials on every full wetted panel for the projected normal velocities `proj`
    /// (from [`project`]): `φ_g = Σ_χ χ(g) φ̂_χ` (an inverse DFT for rotations).
    fn solve(&self, geo: &Geometry, proj: &[Mat<C>]) -> Vec<Vec<C>> {
        let nb = geo.nb;
        let order = geo.order;
        let nr = proj[0].ncols();
        let mut hats: Vec<Option<Mat<C>>> = Vec::with_capacity(order);
        for (chi, block) in self.blocks.iter().enumerate() {
            let Some((solver, s)) = block else {
                hats.push(None);
                continue;
            };
            // Right-hand side −Ŝ v̂.
            let mut b = s * &proj[chi];
            for j in 0..b.ncols() {
                for i in 0..b.nrows() {
                    b[(i, j)] = -b[(i, j)];
                }
            }
            let x = match solver {
                BlockSolver::Lu(lu, p, pi) => {
                    let perm = unsafe { faer::perm::PermRef::new_unchecked(p, pi, nb) };
                    let mut mem = faer::dyn_stack::MemBuffer::new(
                        lusolve::solve_in_place_scratch::<usize, C>(nb, nr, Par::Seq),
                    );
                    let stack = faer::dyn_stack::MemStack::new(&mut mem);
                    lusolve::solve_in_place(
                        lu.as_ref(),
                        lu.as_ref(),
                        perm,
                        b.as_mut(),
                        Par::Seq,
                        stack,
                    );
                    b
                }
                BlockSolver::Qr(qr) => {
                    use faer::linalg::solvers::SolveLstsq;
                    qr.solve_lstsq(&b)
                }
                BlockSolver::LuLs(ls) => ls.solve(&b),
            };
            hats.push(Some(x));
        }
        let mut phi = vec![vec![C::new(0.0, 0.0); geo.n_full()]; nr];
        if let Symmetry::Rotation(n) = geo.symmetry {
            let fft = rustfft::FftPlanner::<f64>::new().plan_fft_inverse(n);
            let mut buf = vec![C::new(0.0, 0.0); n];
            let mut scratch = vec![C::new(0.0, 0.0); fft.get_inplace_scratch_len()];
            for (r, out) in phi.iter_mut().enumerate() {
                for i in 0..nb {
                    for (l, b) in buf.iter_mut().enumerate() {
                        *b = hats[l].as_ref().map_or(C::new(0.0, 0.0), |x| x[(i, r)]);
                    }
                    fft.process_with_scratch(&mut buf, &mut scratch);
                    for (g, b) in buf.iter().enumerate() {
                        out[g * nb + i] = *b;
                    }
                }
            }
        } else {
            for (chi, x) in hats.iter().enumerate() {
                let Some(x) = x else { continue };
                for (r, out) in phi.iter_mut().enumerate() {
                    for g in 0..order {
                        let c = geo.chars[chi][g];
                        for i in 0..nb {
                            out[g * nb + i] += c * x[(i, r)];
                        }
                    }
                }
            }
        }
        phi
    }
}

/// The right-hand sides projected on every character, `v̂_χ = (1/|𝒢|) Σ_g χ(g)* v_g`
/// (an `nb × R` matrix per χ), and which characters they excite.
fn project(geo: &Geometry, rhs: &[Vec<C>]) -> (Vec<Mat<C>>, Vec<bool>) {
    let nb = geo.nb;
    let order = geo.order;
    let inv = 1.0 / order as f64;
    let scale = rhs
        .iter()
        .flat_map(|v| v.iter().map(|x| x.norm()))
        .fold(0.0, f64::max)
        .max(1e-300);
    let mut out: Vec<Mat<C>> = (0..order).map(|_| Mat::<C>::zeros(nb, rhs.len())).collect();
    if let Symmetry::Rotation(n) = geo.symmetry {
        // v̂_l = (1/n) Σ_g e^{−2πi l g/n} v_g: a forward DFT over the sectors.
        let fft = rustfft::FftPlanner::<f64>::new().plan_fft_forward(n);
        let mut buf = vec![C::new(0.0, 0.0); n];
        let mut scratch = vec![C::new(0.0, 0.0); fft.get_inplace_scratch_len()];
        for (r, vr) in rhs.iter().enumerate() {
            for i in 0..nb {
                for (g, b) in buf.iter_mut().enumerate() {
                    *b = vr[g * nb + i];
                }
                fft.process_with_scratch(&mut buf, &mut scratch);
                for (l, o) in out.iter_mut().enumerate() {
                    o[(i, r)] = buf[l] * inv;
                }
            }
        }
    } else {
        for (chi, v) in out.iter_mut().enumerate() {
            for (r, vr) in rhs.iter().enumerate() {
                for g in 0..order {
                    let c = geo.chars[chi][g].conj() * inv;
                    for i in 0..nb {
                        v[(i, r)] += c * vr[g * nb + i];
                    }
                }
            }
        }
    }
    let needed = out
        .iter()
        .map(|v| {
            (0..v.ncols())
                .flat_map(|j| (0..nb).map(move |i| (i, j)))
                .any(|(i, j)| v[(i, j)].norm() > 1e-12 * scale)
        })
        .collect();
    (out, needed)
}

struct FreqResult {
    added_mass: DMatrix<f64>,
    damping: DMatrix<f64>,
    fk: Vec<DVector<C>>,
    diff: Vec<DVector<C>>,
    haskind: Vec<DVector<C>>,
}

/// A regular incident wave of unit amplitude.
struct Wave {
    omega: f64,
    /// Wavenumber [rad/m] (finite-depth root of the dispersion relation).
    k: f64,
    g: f64,
    depth: Depth,
}

impl Wave {
    /// Incident potential `φ_I = (i g/ω) Z(z) exp(−ik(x cos β + y sin β))` and its gradient at
    /// `x` for heading `beta`: `Z = e^{kz}` in deep water, `cosh k(z+h)/cosh kh` in depth `h`
    /// (written with decaying exponentials so that large `kh` does not overflow).
    fn incident(&self, x: &Point, beta: f64) -> (C, [C; 3]) {
        let (sb, cb) = beta.sin_cos();
        let k = self.k;
        let phase = -k * (x.x * cb + x.y * sb);
        let e = (k * x.z).exp();
        let (z, dz) = match self.depth {
            Depth::Infinite => (e, k * e),
            Depth::Finite(h) => {
                let b = (-2.0 * k * (x.z + h)).exp();
                let d = 1.0 + (-2.0 * k * h).exp();
                (e * (1.0 + b) / d, k * e * (1.0 - b) / d)
            }
        };
        let c = C::from_polar(self.g / self.omega, phase);
        let phi = C::new(0.0, z) * c;
        let ik = C::new(0.0, -k);
        (phi, [phi * ik * cb, phi * ik * sb, C::new(0.0, dz) * c])
    }
}

#[allow(clippy::too_many_arguments)]
fn solve_frequency(
    geo: &Geometry,
    backend: &Backend<'_>,
    normals: &[Vec<f64>],
    dofs: &[Dof],
    omega: f64,
    opts: &SolverOptions,
    par_inner: bool,
    ws: &mut Workspace,
) -> Result<FreqResult, BemError> {
    let g = opts.gravity;
    let rho = opts.density;
    let kinf = omega * omega / g;
    let bad = |e: crate::green::GreenError| BemError::out_of_range("omega", omega, &e.to_string());
    let (kernel, k) = match opts.depth {
        Depth::Infinite => (Kernel::Deep(DeepWaterGreen::new(kinf).map_err(bad)?), kinf),
        Depth::Finite(h) if kinf * h > 600.0 => (
            Kernel::DeepBed(DeepWaterGreen::new(kinf).map_err(bad)?, h),
            kinf,
        ),
        Depth::Finite(h) => {
            let green = FiniteDepthGreen::new(kinf, h).map_err(bad)?;
            let k0 = green.wavenumber();
            (Kernel::Finite(green), k0)
        }
    };
    let wave = Wave {
        omega,
        k,
        g,
        depth: opts.depth,
    };
    let nd = dofs.len();
    let nf = geo.n_full();
    // Right-hand sides: radiation then diffraction.
    let mut rhs: Vec<Vec<C>> = normals
        .iter()
        .map(|n| n.iter().map(|&x| C::new(x, 0.0)).collect())
        .collect();
    let headings: &[f64] = if opts.diffraction {
        &opts.headings
    } else {
        &[]
    };
    // Incident wave on every panel: φ_I at the 2×2 Gauss points (Froude–Krylov) and the
    // panel mean of ∂φ_I/∂n (the constant-panel boundary condition of diffraction, and
    // Haskind's integrand).
    let mut dphi_dn: Vec<Vec<C>> = Vec::new();
    let mut phi_pts: Vec<Vec<Vec<(Point, f64, C)>>> = Vec::new();
    for &beta in headings {
        let mut dn = Vec::with_capacity(nf);
        let mut pts = Vec::with_capacity(nf);
        for f in 0..nf {
            let p = geo.full(f).0;
            let mut mean = C::new(0.0, 0.0);
            let gp: Vec<(Point, f64, C)> = geo.gauss[f / geo.nb][f % geo.nb][1]
                .iter()
                .map(|&(q, w)| {
                    let (phi, grad) = wave.incident(&q, beta);
                    mean +=
                        (grad[0] * p.normal.x + grad[1] * p.normal.y + grad[2] * p.normal.z) * w;
                    (q, w, phi)
                })
                .collect();
            dn.push(mean / p.area);
            pts.push(gp);
        }
        rhs.push(dn.iter().map(|x| -x).collect());
        dphi_dn.push(dn);
        phi_pts.push(pts);
    }
    let profile = std::env::var_os("WEC_BEM_PROFILE").is_some();
    let phi = match backend {
        Backend::Dense(cache) => {
            let (proj, needed) = project(geo, &rhs);
            let (t0, c0) = (Instant::now(), thread_cpu());
            let mats = assemble(geo, cache, &kernel, geo.nl > 0, par_inner, Some(&mut *ws));
            let (t1, c1) = (Instant::now(), thread_cpu());
            let par = if par_inner { Par::rayon(0) } else { Par::Seq };
            let fac = factor_blocks(geo, mats, &needed, par, Some(&mut *ws))?;
            let (t2, c2) = (Instant::now(), thread_cpu());
            let phi = fac.solve(geo, &proj);
            fac.recycle(ws);
            let (t3, c3) = (Instant::now(), thread_cpu());
            if profile {
                profile_line(&format!(
                    "omega {omega:.3} assemble {:?} factor {:?} solve {:?} (CPU of this thread: \
                     {:.4} s, {:.4} s, {:.4} s)",
                    t1 - t0,
                    t2 - t1,
                    t3 - t2,
                    c1 - c0,
                    c2 - c1,
                    c3 - c2
                ));
            }
            phi
        }
        Backend::Compressed {
            st,
            rankine,
            entries,
            aca,
        } => {
            let t0 = Instant::now();
            let mats = compressed::FreqMatrices::new(
                geo,
                st,
                rankine,
                entries,
                &kernel,
                aca.aca_tolerance,
                par_inner,
            );
            let t1 = Instant::now();
            let pe = |i: usize, j: usize| compressed::a_entry(geo, entries, &kernel, i, j);
            let (phi, stats) = compressed::solve(&mats, &pe, &rhs, aca, par_inner)?;
            if profile {
                use std::io::Write;
                let _ = writeln!(
                    std::io::stderr(),
                    "omega {omega:.3} compress {:?} solve {:?} ({} iterations, {} MB, rank <= {}, near {:.1} %)",
                    t1 - t0,
                    t1.elapsed(),
                    stats.iterations,
                    (stats.stored + rankine.stored()) * 16 / 1_000_000,
                    stats.max_rank,
                    100.0 * st.near_entries() as f64 / st.entries() as f64
                );
            }
            phi
        }
    };

    let area: Vec<f64> = (0..nf).map(|f| geo.full(f).0.area).collect();
    let integrate = |v: &[C], i: usize| -> C {
        let n = &normals[i];
        (0..nf).map(|f| v[f] * (n[f] * area[f])).sum()
    };
    let mut a = DMatrix::zeros(nd, nd);
    let mut b = DMatrix::zeros(nd, nd);
    for j in 0..nd {
        for i in 0..nd {
            let val = integrate(&phi[j], i);
            a[(i, j)] = -rho * val.re;
            b[(i, j)] = omega * rho * val.im;
        }
    }
    let iwr = C::new(0.0, omega * rho);
    let mut fk = Vec::new();
    let mut diff = Vec::new();
    let mut haskind = Vec::new();
    for h in 0..headings.len() {
        let pd = &phi[nd + h];
        let mut f_fk = DVector::zeros(nd);
        let mut f_d = DVector::zeros(nd);
        let mut f_h = DVector::zeros(nd);
        for i in 0..nd {
            // Froude–Krylov with a 2×2 Gauss rule per panel; the rotational normal
            // (x − x_r) × n varies over the panel.
            let m = dofs[i].mode.index();
            let mut s = C::new(0.0, 0.0);
            for (f, &n) in normals[i].iter().enumerate() {
                let (p, b) = geo.full(f);
                if b != dofs[i].body {
                    continue;
                }
                for &(q, w, pq) in &phi_pts[h][f] {
                    let nq = if m < 3 {
                        n
                    } else {
                        n + ((q - p.centroid).cross(&p.normal))[m - 3]
                    };
                    s += pq * (nq * w);
                }
            }
            f_fk[i] = iwr * s;
            f_d[i] = iwr * integrate(pd, i);
            let hk: C = (0..nf).map(|f| phi[i][f] * dphi_dn[h][f] * area[f]).sum();
            f_h[i] = f_fk[i] - iwr * hk;
        }
        fk.push(f_fk);
        diff.push(f_d);
        haskind.push(f_h);
    }
    Ok(FreqResult {
        added_mass: a,
        damping: b,
        fk,
        diff,
        haskind,
    })
}

/// Added mass of a Rankine-only problem whose matrices are `cache` (first `nb` rows used):
/// `A(∞)` from [`rankine_split`]'s second cache, `A(0)` in deep water from the first. Without
/// symmetry in real arithmetic (the system is real: a real LU costs a quarter of a complex
/// one); with symmetry through the complex character blocks.
fn limit_added_mass_cached(
    geo: &Geometry,
    normals: &[Vec<f64>],
    cache: &RankineCache,
    rho: f64,
) -> Result<DMatrix<f64>, BemError> {
    let nd = normals.len();
    let nf = geo.n_full();
    let phi: Vec<Vec<f64>> = if geo.order == 1 {
        let nb = geo.nb;
        let (s, d) = (&cache.s[0], &cache.d[0]);
        let mut a = Mat::<f64>::from_fn(nb, nb, |i, j| {
            if i == j {
                2.0 * PI - d[(i, j)]
            } else {
                -d[(i, j)]
            }
        });
        if (0..nb).any(|j| (0..nb).any(|i| !a[(i, j)].is_finite())) {
            return Err(BemError::Solver(
                "non-finite influence coefficient (a collocation point on another panel?)".into(),
            ));
        }
        let v = Mat::<f64>::from_fn(nb, nd, |i, r| normals[r][i]);
        let mut b = s.subrows(0, nb) * &v;
        let par = Par::rayon(0);
        let mut perm = vec![0usize; nb];
        let mut perm_inv = vec![0usize; nb];
        {
            let mut mem = faer::dyn_stack::MemBuffer::new(
                factor::lu_in_place_scratch::<usize, f64>(nb, nb, par, Default::default()),
            );
            let stack = faer::dyn_stack::MemStack::new(&mut mem);
            factor::lu_in_place(
                a.as_mut(),
                &mut perm,
                &mut perm_inv,
                par,
                stack,
                Default::default(),
            );
        }
        let big = (0..nb).map(|i| a[(i, i)].abs()).fold(0.0, f64::max);
        if (0..nb).any(|i| !(a[(i, i)].abs() > 1e-13 * big)) {
            return Err(BemError::Solver("singular influence matrix".into()));
        }
        let perm = unsafe { faer::perm::PermRef::new_unchecked(&perm, &perm_inv, nb) };
        let mut mem = faer::dyn_stack::MemBuffer::new(
            lusolve::solve_in_place_scratch::<usize, f64>(nb, nd, Par::Seq),
        );
        let stack = faer::dyn_stack::MemStack::new(&mut mem);
        lusolve::solve_in_place(a.as_ref(), a.as_ref(), perm, b.as_mut(), Par::Seq, stack);
        // φ = −A⁻¹ S v.
        (0..nd)
            .map(|r| (0..nb).map(|i| -b[(i, r)]).collect())
            .collect()
    } else {
        let rhs: Vec<Vec<C>> = normals
            .iter()
            .map(|n| n.iter().map(|&x| C::new(x, 0.0)).collect())
            .collect();
        let (proj, needed) = project(geo, &rhs);
        let mats = assemble(geo, cache, &Kernel::Rankine, false, true, None);
        let fac = factor_blocks(geo, mats, &needed, Par::rayon(0), None)?;
        fac.solve(geo, &proj)
            .into_iter()
            .map(|p| p.into_iter().map(|z| z.re).collect())
            .collect()
    };
    let mut a = DMatrix::zeros(nd, nd);
    for j in 0..nd {
        for i in 0..nd {
            let v: f64 = (0..nf)
                .map(|f| phi[j][f] * normals[i][f] * geo.full(f).0.area)
                .sum();
            a[(i, j)] = -rho * v;
        }
    }
    Ok(a)
}

/// Added mass of a Rankine-only problem with the given images: `A(∞)`, `A(0)`, or the
/// unbounded-fluid added mass (no image).
fn limit_added_mass(
    geo: &Geometry,
    normals: &[Vec<f64>],
    images: &[Image],
    rho: f64,
    aca: Option<AcaOptions>,
) -> Result<DMatrix<f64>, BemError> {
    let rhs: Vec<Vec<C>> = normals
        .iter()
        .map(|n| n.iter().map(|&x| C::new(x, 0.0)).collect())
        .collect();
    let phi = if let Some(aca) = aca {
        // No lid rows in the limits (no irregular frequencies).
        let st = compressed::Structure::new(geo, geo.nb, &aca);
        let entries = compressed::Entries::new(geo, images);
        let rankine = compressed::RankineH::new(&st, &entries, true);
        let mats = compressed::FreqMatrices::new(
            geo,
            &st,
            &rankine,
            &entries,
            &Kernel::Rankine,
            aca.aca_tolerance,
            true,
        );
        let pe = |i: usize, j: usize| compressed::a_entry(geo, &entries, &Kernel::Rankine, i, j);
        compressed::solve(&mats, &pe, &rhs, &aca, true)?.0
    } else {
        let (proj, needed) = project(geo, &rhs);
        let rankine = rankine_matrices(geo, images, geo.nb);
        let mats = assemble(geo, &rankine, &Kernel::Rankine, false, true, None);
        let fac = factor_blocks(geo, mats, &needed, Par::rayon(0), None)?;
        fac.solve(geo, &proj)
    };
    let nd = normals.len();
    let nf = geo.n_full();
    let mut a = DMatrix::zeros(nd, nd);
    for j in 0..nd {
        for i in 0..nd {
            let v: f64 = (0..nf)
                .map(|f| phi[j][f].re * normals[i][f] * geo.full(f).0.area)
                .sum();
            a[(i, j)] = -rho * v;
        }
    }
    Ok(a)
}

#[allow(clippy::too_many_arguments)]
fn assemble_results(
    problem: &Problem,
    geo: &Geometry,
    hyd: Vec<Hydrostatics>,
    dofs: Vec<Dof>,
    omega: Vec<f64>,
    per_freq: Vec<FreqResult>,
    added_mass_infinite: Option<DMatrix<f64>>,
    added_mass_zero: Option<DMatrix<f64>>,
    opts: &SolverOptions,
    timing: Timing,
) -> Result<BemResults, BemError> {
    let nd = dofs.len();
    let (rho, g) = (opts.density, opts.gravity);
    let mut bodies = Vec::new();
    let mut stiff = DMatrix::zeros(nd, nd);
    let mut mass = DMatrix::zeros(nd, nd);
    let mut full_c = Vec::new();
    let mut full_m = Vec::new();
    for (b, body) in problem.bodies.iter().enumerate() {
        let h = &hyd[b];
        let m = body.mass.unwrap_or_else(|| h.displaced_mass(rho));
        let cog = body.centre_of_gravity.unwrap_or(h.centre_of_buoyancy);
        let inertia = body
            .inertia
            .unwrap_or_else(|| h.displaced_inertia(rho, h.centre_of_buoyancy));
        full_c.push(h.stiffness(rho, g, m, cog, body.rotation_centre)?);
        full_m.push(rigid_body_mass(m, cog, inertia, body.rotation_centre));
        let c = body.rotation_centre;
        bodies.push(BodyInfo {
            name: body.name.clone(),
            volume: Some(h.volume),
            centre_of_gravity: Some([cog.x, cog.y, cog.z]),
            centre_of_buoyancy: Some([
                h.centre_of_buoyancy.x,
                h.centre_of_buoyancy.y,
                h.centre_of_buoyancy.z,
            ]),
            reference_point: [c.x, c.y, c.z],
        });
    }
    for (i, di) in dofs.iter().enumerate() {
        for (j, dj) in dofs.iter().enumerate() {
            if di.body == dj.body {
                stiff[(i, j)] = full_c[di.body][(di.mode.index(), dj.mode.index())];
                mass[(i, j)] = full_m[di.body][(di.mode.index(), dj.mode.index())];
            }
        }
    }
    let nh = if opts.diffraction {
        opts.headings.len()
    } else {
        0
    };
    let mut excitation = vec![Vec::new(); nh];
    let mut fk = vec![Vec::new(); nh];
    let mut diff = vec![Vec::new(); nh];
    let mut haskind = vec![Vec::new(); nh];
    let mut a = Vec::new();
    let mut b = Vec::new();
    for r in per_freq {
        a.push(r.added_mass);
        b.push(r.damping);
        for h in 0..nh {
            excitation[h].push(&r.fk[h] + &r.diff[h]);
            fk[h].push(r.fk[h].clone());
            diff[h].push(r.diff[h].clone());
            haskind[h].push(r.haskind[h].clone());
        }
    }
    let n_lid = geo.nl * geo.order;
    let n_panels = geo.n_full();
    let hydro = HydroData {
        bodies,
        dofs,
        omega,
        added_mass: a,
        radiation_damping: b,
        headings: if opts.diffraction {
            opts.headings.clone()
        } else {
            vec![]
        },
        excitation,
        added_mass_infinite,
        added_mass_zero,
        hydrostatic_stiffness: stiff,
        mass,
        density: rho,
        gravity: g,
        depth: opts.depth,
        source: format!(
            "wec-bem {}: constant-panel potential formulation, {} panels, {} lid points, symmetry {:?}",
            env!("CARGO_PKG_VERSION"),
            n_panels,
            n_lid,
            geo.symmetry
        ),
    }
    .validated()
    .map_err(|e| BemError::Solver(e.to_string()))?;
    Ok(BemResults {
        hydro,
        froude_krylov: fk,
        diffraction: diff,
        haskind,
        hydrostatics: hyd,
        n_panels,
        n_lid_panels: n_lid,
        block_size: geo.nb,
        seconds_per_frequency: timing.per_frequency,
        timing,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::generate::Axisymmetric;

    /// A sphere of radius 1 far below the surface, meshed `nt × np`, with rotational symmetry.
    fn sphere_problem(nt: usize, np: usize) -> Problem {
        let zc = -100.0;
        let profile: Vec<[f64; 2]> = (0..=np)
            .map(|k| {
                let t = PI * k as f64 / np as f64;
                if k == 0 || k == np {
                    [0.0, zc + t.cos()]
                } else {
                    [t.sin(), zc + t.cos()]
                }
            })
            .collect();
        let sym = Symmetry::Rotation(nt);
        let mesh = Axisymmetric::new(profile, nt)
            .unwrap()
            .mesh(sym)
            .unwrap()
            .part;
        let body = Body::new("sphere", mesh)
            .with_modes(&[Mode::Surge, Mode::Heave])
            .with_rotation_centre(Point::new(0.0, 0.0, zc));
        Problem {
            bodies: vec![body],
            symmetry: sym,
        }
    }

    /// Potential flow past a translating sphere in unbounded fluid: A = ρV/2 in every
    /// direction. Relative to the polyhedron's own volume the error falls as h² (the
    /// formulation's order); measured heave 2.3 %, 0.59 % and surge 4.6 %, 1.2 % at 16×8 and
    /// 32×16.
    #[test]
    fn sphere_in_unbounded_fluid_converges_quadratically() {
        let mut errs = Vec::new();
        for (nt, np) in [(16, 8), (32, 16)] {
            let problem = sphere_problem(nt, np);
            let (geo, hyd) = build_geometry(&problem).unwrap();
            let dofs = dof_list(&problem).unwrap();
            let normals = generalised_normals(&geo, &problem, &dofs);
            let a = limit_added_mass(&geo, &normals, &[], 1.0, None).unwrap();
            let half_v = 0.5 * hyd[0].volume;
            let e_heave = a[(1, 1)] / half_v - 1.0;
            let e_surge = a[(0, 0)] / half_v - 1.0;
            assert!(
                a[(0, 1)].abs() < 1e-10 * half_v,
                "surge–heave coupling {}",
                a[(0, 1)]
            );
            println!("{nt}x{np}: heave {e_heave:.5}, surge {e_surge:.5}");
            errs.push(e_heave.abs().max(e_surge.abs()));
        }
        assert!(errs[0] < 0.05, "{errs:?}");
        let ratio = errs[0] / errs[1];
        assert!(
            ratio > 3.0,
            "convergence ratio {ratio} (h² gives 4): {errs:?}"
        );
    }

    /// [`LinearSolver::Auto`]: compressed for a mesh without symmetry from
    /// [`COMPRESSED_MIN_PANELS`] panels, dense below it and with any symmetry; the explicit
    /// choices are kept (compressed only without symmetry).
    #[test]
    fn auto_routes_by_size_and_symmetry() {
        use crate::mesh::generate::rectangular_box;
        let problem = |nx: usize, symmetry: Symmetry| {
            let mesh = rectangular_box(10.0, 5.0, 2.0, nx, nx / 2, nx / 4).unwrap();
            let mesh = crate::symmetry::SymmetricMesh::from_full(&mesh, symmetry)
                .unwrap()
                .part;
            Problem {
                bodies: vec![Body::new("barge", mesh)],
                symmetry,
            }
        };
        let (small, large) = (problem(24, Symmetry::None), problem(64, Symmetry::None));
        let sym = problem(64, Symmetry::MirrorXY);
        let n = |p: &Problem| p.bodies[0].mesh.n_panels();
        assert!(n(&small) < COMPRESSED_MIN_PANELS && n(&large) >= COMPRESSED_MIN_PANELS);
        let auto = LinearSolver::Auto;
        assert_eq!(auto.resolve(&small, 1), None);
        assert_eq!(auto.resolve(&large, 1), Some(AcaOptions::default()));
        assert_eq!(auto.resolve(&sym, 1), None);
        assert_eq!(LinearSolver::Dense.resolve(&large, 1), None);
        let tight = AcaOptions {
            aca_tolerance: 1e-8,
            ..Default::default()
        };
        let comp = LinearSolver::Compressed(tight);
        assert_eq!(comp.resolve(&small, 1), Some(tight));
        assert_eq!(comp.resolve(&sym, 1), None);
    }
}
