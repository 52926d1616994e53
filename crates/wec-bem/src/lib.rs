//! Boundary-element solver for the radiation and diffraction of floating bodies
//! (MODEL.md §2, §3, §6; the chapter's coefficients A(ω), B(ω), Γ(ω, β) of (3.17)–(3.24)).
//!
//! * [`mesh`]: panel meshes, generators (hemisphere, cylinder, annulus, the Exercise 3.3 float,
//!   boxes and plates), file formats (STL, WAMIT `.gdf`, NEMOH), checks and clipping;
//! * [`geometry`]: generated bodies and mesh files prepared for the solver (resolution,
//!   symmetry, lid): the meshing policy every front door shares;
//! * [`hydrostatics`]: volume, centre of buoyancy, waterplane, 6×6 stiffness, mass;
//! * [`rankine`]: exact integrals of `1/r` and its gradient over flat panels;
//! * [`symmetry`]: mirror planes and rotational symmetry (block-circulant matrices);
//! * [`compressed`]: H-matrices (adaptive cross approximation) and LSMR for whole meshes;
//! * [`solver`]: the constant-panel source-distribution solver producing a
//!   [`wec_hydro::HydroData`].

#![warn(missing_docs)]
// `!(x > 0.0)` is used on purpose: it also rejects NaN.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

pub mod compressed;
pub mod error;
pub mod geometry;
pub mod green;
pub mod hydrostatics;
pub mod mesh;
pub mod rankine;
pub mod solver;
pub mod symmetry;

/// The version of this crate (`CARGO_PKG_VERSION`): part of every cache key of BEM results
/// (e.g. the case library's `<case>.bem-<key>.json`), with [`SOLVER_REVISION`].
pub const VERSION: &str = env!("CARGO_PKG_VERSION");

/// Revision of the solver's numbers within one crate [`VERSION`]: part of every cache key of
/// BEM results, so that a cached solution is not reused after the numbers changed.
///
/// **Bump it** (by one) in any change that alters the coefficients [`solve`] returns for
/// the same inputs beyond round-off in the last bits — quadrature rules, Green-function
/// tabulation or series, panel integrals, the linear solver's tolerance or method, the
/// irregular-frequency lid, symmetry handling, default options. A change that only makes
/// the solver faster and returns the same numbers (to the tests' tolerances of a pure
/// reordering, ~1e-12 relative) need not bump it; when in doubt, bump.
pub const SOLVER_REVISION: u32 = 2;

pub use error::BemError;
pub use mesh::{Face, Mesh, Panel, Point};
pub use solver::{
    solve, solve_with_solver, BemResults, Body, LinearSolver, Problem, SolverOptions, Timing,
};
pub use symmetry::{SymmetricMesh, Symmetry};
