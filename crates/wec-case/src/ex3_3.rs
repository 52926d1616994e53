//! Exercise 3.3 (MODEL.md §6, Fig. 3.12): the heaving two-body axisymmetric converter — its
//! physics, shared by `wec figures ex3_3`, the example data and the tests.
//!
//! Body 1 is the conical float (outer radius a, wall to draught c = a, cone of semi-angle
//! 60° to the inner radius b = 0.4a, submerged volume 3.031a³); body 2 a long cylinder of
//! radius b through it, flat bottom at depth d. With d large, `F_e,2 = 0`, `B22 = 0`,
//! `A12 = B12 = 0` and `A22 = 0.6897πρb³`; a linear damper C between the bodies (K = 0).
//! The frequency-domain equations (3.74)–(3.75) reduce to
//!
//! `[−ω²(m1 + A11) + iω(B11 + C) + ρgS1] X1 − iωC X2 = F_e,1`,
//! `[−ω²(m2 + A22) + iωC + ρgS2] X2 − iωC X1 = 0`,
//!
//! with `S1 = π(a² − b²)`, `S2 = πb²`, `m1 = ρ·3.031a³` and, body 2 floating freely,
//! `m2 = ρπb²d` (its displaced water). The power is `P = ½ω²C|X1 − X2|²` (3.77).
//!
//! Body 1 sees the damper in series with body 2, i.e. a load impedance `Z_L` with
//! `1/Z_L = 1/(iωC) + 1/R`, `R = ρgS2 − ω²(m2 + A22)`. The power is the largest possible,
//! `P_max = |F_e,1|²/(8B11)` (3.37), when `Z_L = x + iy` with `x = ω²(m1 + A11) − ρgS1`,
//! `y = ωB11`: then `R = (x² + y²)/x` and `C = (x² + y²)/(ωy)`, hence
//! `d = (ρgS2 − ω²A22 − R)/(ρS2ω²)`. This optimum exists only when that d is a real
//! draught (≥ the float's bottom depth, body 2 must pass through the float); otherwise the
//! best d is the shortest one and C its Thévenin optimum. In dimensionless form
//! `d/a` and `C* = C/(ρa^{5/2}g^{1/2})` (3.67) depend on T* = T√(g/a) only.
//!
//! A11, B11 and F_e,1 come from the project's BEM solver (`wec_bem`) on the two-body
//! configuration of Fig. 3.12 (the float's wetted wall and cone, body 2's wall and bottom at
//! a depth `D_BEM`), irregular frequencies removed by a lid.

use std::f64::consts::PI;

use nalgebra::{DMatrix, DVector};
use num_complex::Complex64;
use wec_bem::mesh::generate::{Axisymmetric, ConicalFloat};
use wec_bem::{solve, Body, Problem, SolverOptions, Symmetry};
use wec_freq::multibody::{AssemblyBuilder, BodyMass, BodySpec, MultiBody};
use wec_freq::optim::brent_min;
use wec_hydro::{BodyInfo, Depth, Dof, HydroData, Hydrodynamics, Mode};

use crate::error::CaseError;

type Result<T> = std::result::Result<T, CaseError>;

/// Attach a context to a BEM error.
fn bem<T>(r: std::result::Result<T, wec_bem::BemError>, what: &str) -> Result<T> {
    r.map_err(|e| CaseError::Invalid(format!("{what}: {e}")))
}

/// Added mass of a semi-infinite circular cylinder moving along its axis, over `πρb³`
/// (the chapter's value, MODEL.md §6).
pub const A22_COEFFICIENT: f64 = 0.6897;

/// Depth of body 2's bottom in the BEM computation of the float's coefficients, over a.
pub const D_BEM: f64 = 6.0;

/// Water density of the (dimensionless) study [kg/m³]; the results depend neither on it,
/// nor on g, nor on `a`.
pub const RHO: f64 = 1000.0;
/// Gravity of the study [m/s²].
pub const G: f64 = 9.81;

/// Mesh resolution of the BEM run.
#[derive(Clone, Copy, Debug)]
pub struct Resolution {
    /// Panels around.
    pub n_theta: usize,
    /// Panels on the float's outer wall.
    pub n_wall: usize,
    /// Panels on the cone.
    pub n_cone: usize,
    /// Panels on body 2's wall (from the cone's tip to D_BEM).
    pub n_column: usize,
    /// Panels on body 2's bottom.
    pub n_bottom: usize,
    /// Radial panels of the lid.
    pub n_lid: usize,
}

impl Resolution {
    /// The figure's mesh.
    pub fn standard() -> Self {
        Resolution {
            n_theta: 32,
            n_wall: 10,
            n_cone: 8,
            n_column: 24,
            n_bottom: 5,
            n_lid: 8,
        }
    }
    /// A coarse mesh for quick runs and tests.
    pub fn coarse() -> Self {
        Resolution {
            n_theta: 16,
            n_wall: 5,
            n_cone: 4,
            n_column: 12,
            n_bottom: 3,
            n_lid: 4,
        }
    }
}

/// The Ex. 3.3 float's heave coefficients from the BEM, for radius `a` [m] at `omegas`
/// [rad/s]: a [`HydroData`] over the two heave DOFs (float, column) of the configuration of
/// Fig. 3.12 with body 2's bottom at `d_bem` [m].
pub fn float_hydro(a: f64, d_bem: f64, omegas: &[f64], res: Resolution) -> Result<HydroData> {
    let geom = ConicalFloat::exercise_3_3(a);
    let sym = Symmetry::Rotation(res.n_theta);
    let float = bem(
        geom.wetted(res.n_theta, res.n_wall, res.n_cone),
        "Ex. 3.3 float mesh",
    )?;
    let column = bem(
        geom.inner_cylinder(d_bem, res.n_theta, res.n_column, res.n_bottom),
        "Ex. 3.3 column mesh",
    )?;
    // The lid covers the interior water plane of the union, the disc r < a at z = 0.
    let outline = bem(
        Axisymmetric::new(
            vec![
                [a, 0.0],
                [a, -geom.c],
                [geom.b, -geom.bottom_depth()],
                [geom.b, -d_bem],
                [0.0, -d_bem],
            ],
            res.n_theta,
        ),
        "Ex. 3.3 lid outline",
    )?;
    let lid = bem(outline.lid(0.0, res.n_lid, sym), "Ex. 3.3 lid")?.part;
    let problem = Problem {
        bodies: vec![
            Body::new("float", bem(float.mesh(sym), "Ex. 3.3 float mesh")?.part)
                .with_modes(&[Mode::Heave])
                .with_lid(lid),
            Body::new("column", bem(column.mesh(sym), "Ex. 3.3 column mesh")?.part)
                .with_modes(&[Mode::Heave]),
        ],
        symmetry: sym,
    };
    let opts = SolverOptions {
        density: RHO,
        gravity: G,
        depth: Depth::Infinite,
        headings: vec![0.0],
        infinite_frequency: true,
        zero_frequency: false,
        diffraction: true,
    };
    Ok(bem(
        solve(&problem, omegas, &opts),
        "BEM solution of the Ex. 3.3 float",
    )?
    .hydro)
}

/// The exercise's two-body model built on the float's coefficients `float` (DOF 0 of a
/// [`HydroData`] from [`float_hydro`] or any other source): `A22 = 0.6897πρb³`, `B22 = 0`,
/// no coupling, `F_e,2 = 0`, body 2 of draught `d` [m] with `m2 = ρπb²d`.
pub struct TwoBody {
    /// Outer radius a [m].
    pub a: f64,
    /// The 2-DOF coefficients (float heave, body-2 heave) with the exercise's simplifications.
    pub hydro: HydroData,
}

impl TwoBody {
    /// From the float's tabulated coefficients (its heave must be DOF 0).
    pub fn new(a: f64, float: &HydroData) -> Result<Self> {
        let geom = ConicalFloat::exercise_3_3(a);
        let (rho, g) = (float.density, float.gravity);
        let b = geom.b;
        let a22 = A22_COEFFICIENT * PI * rho * b.powi(3);
        let d2 = |x11: f64, x22: f64| DMatrix::from_row_slice(2, 2, &[x11, 0.0, 0.0, x22]);
        let nw = float.omega.len();
        let hydro = HydroData {
            bodies: vec![BodyInfo::named("float"), BodyInfo::named("column")],
            dofs: vec![Dof::new(0, Mode::Heave), Dof::new(1, Mode::Heave)],
            omega: float.omega.clone(),
            added_mass: float
                .added_mass
                .iter()
                .map(|m| d2(m[(0, 0)], a22))
                .collect(),
            radiation_damping: float
                .radiation_damping
                .iter()
                .map(|m| d2(m[(0, 0)], 0.0))
                .collect(),
            headings: float.headings.clone(),
            excitation: float
                .excitation
                .iter()
                .map(|h| {
                    h.iter()
                        .map(|v| DVector::from_vec(vec![v[0], Complex64::new(0.0, 0.0)]))
                        .collect()
                })
                .collect(),
            added_mass_infinite: float
                .added_mass_infinite
                .as_ref()
                .map(|m| d2(m[(0, 0)], a22)),
            added_mass_zero: None,
            hydrostatic_stiffness: d2(rho * g * PI * (a * a - b * b), rho * g * PI * b * b),
            mass: d2(rho * geom.volume(), 0.0),
            density: rho,
            gravity: g,
            depth: float.depth,
            source: format!("Ex. 3.3 two-body model on {}", float.source),
        }
        .validated()?;
        if nw == 0 {
            return Err(CaseError::Invalid("Ex. 3.3: no frequencies".into()));
        }
        Ok(TwoBody { a, hydro })
    }

    /// Mass of body 2 of draught `d` [m]: `m2 = ρπb²d` [kg] (free floating).
    pub fn m2(&self, d: f64) -> f64 {
        let b = 0.4 * self.a;
        self.hydro.density * PI * b * b * d
    }

    /// The shortest admissible draught of body 2: the depth of the float's cone tip [m].
    pub fn d_min(&self) -> f64 {
        ConicalFloat::exercise_3_3(self.a).bottom_depth()
    }

    /// The system with body 2 of draught `d` [m] and damping `c` [N·s/m].
    pub fn system(&self, d: f64, c: f64) -> Result<MultiBody> {
        let mut b = AssemblyBuilder::new();
        let s = b.data_source(self.hydro.clone());
        let mut float = BodySpec::new("float", s, 0, &[Mode::Heave]);
        float.mass = BodyMass::Scalar(self.hydro.mass[(0, 0)]);
        let mut col = BodySpec::new("column", s, 1, &[Mode::Heave]);
        col.mass = BodyMass::Scalar(self.m2(d));
        b.body(float).body(col);
        let asm = b.build()?;
        let pto = asm.relative_pto("pto", "float", "column", Mode::Heave, c, 0.0)?;
        let mut m = MultiBody::new(asm);
        m.ptos.push(pto);
        Ok(m)
    }

    /// Power [W] per unit wave amplitude² at `omega` for draught `d` and damping `c`.
    pub fn power(&self, omega: f64, d: f64, c: f64) -> Result<f64> {
        Ok(self.system(d, c)?.device().respond(omega, 1.0)?.power)
    }

    /// `P_max = |F_e,1|²/(8B11)` (3.37) per unit amplitude² [W].
    pub fn power_max(&self, omega: f64) -> f64 {
        let fe = self.hydro.excitation(omega, 0.0)[0].norm_sqr();
        fe / (8.0 * self.hydro.radiation_damping(omega)[(0, 0)])
    }

    /// The unconstrained optimum (P = P_max) from the closed form of the module docs:
    /// `(d, C)` [m, N·s/m], whatever the sign of d.
    pub fn closed_form(&self, omega: f64) -> (f64, f64) {
        let (rho, g) = (self.hydro.density, self.hydro.gravity);
        let b = 0.4 * self.a;
        let s2 = PI * b * b;
        let a11 = self.hydro.added_mass(omega)[(0, 0)];
        let b11 = self.hydro.radiation_damping(omega)[(0, 0)];
        let m1 = self.hydro.mass[(0, 0)];
        let c1 = self.hydro.hydrostatic_stiffness[(0, 0)];
        let a22 = self.hydro.added_mass(omega)[(1, 1)];
        let x = omega * omega * (m1 + a11) - c1;
        let y = omega * b11;
        let r = (x * x + y * y) / x;
        let c = (x * x + y * y) / (omega * y);
        let d = (rho * g * s2 - omega * omega * a22 - r) / (rho * s2 * omega * omega);
        (d, c)
    }

    /// The best draught in `[d_min, d_max]` and damping at `omega`: the closed form when it
    /// is admissible, else a search over d (Brent on ln d after a scan) with the Thévenin
    /// damping `C = |Z_s|/ω` at each d. When the power still increases at `d_max` the answer
    /// is the limit `d = ∞` (body 2 a fixed reference) with its best damping.
    pub fn optimum(&self, omega: f64, d_max: f64) -> Result<Optimum> {
        let d_min = self.d_min();
        let (d0, c0) = self.closed_form(omega);
        let p_max = self.power_max(omega);
        if d0.is_finite() && d0 >= d_min && d0 <= d_max {
            let p = self.power(omega, d0, c0)?;
            return Ok(Optimum {
                d: d0,
                c: c0,
                power: p,
                power_max: p_max,
                reaches_bound: true,
            });
        }
        let best_c = |d: f64| -> Result<(f64, f64)> {
            let sys = self.system(d, 0.0)?;
            let c = sys.device().optimal_damping(omega, 0)?;
            Ok((c, self.power(omega, d, c)?))
        };
        let (lo, hi) = (d_min.ln(), d_max.ln());
        let n = 40;
        let mut best = (lo, f64::NEG_INFINITY);
        for k in 0..=n {
            let x = lo + (hi - lo) * k as f64 / n as f64;
            let p = best_c(x.exp())?.1;
            if p > best.1 {
                best = (x, p);
            }
        }
        let step = (hi - lo) / n as f64;
        let (a, b) = ((best.0 - step).max(lo), (best.0 + step).min(hi));
        let mut err = None;
        let (x, _) = brent_min(
            |x| match best_c(x.exp()) {
                Ok((_, p)) => -p,
                Err(e) => {
                    err.get_or_insert(e);
                    f64::INFINITY
                }
            },
            a,
            b,
            1e-9,
        );
        if let Some(e) = err {
            return Err(e);
        }
        let d = x.exp();
        if d > 0.99 * d_max {
            // The power still grows with d at the end of the range: the supremum is the limit
            // d → ∞, body 2 becoming a fixed reference (not attained by a finite column).
            let (c, p) = self.fixed_reference(omega)?;
            return Ok(Optimum {
                d: f64::INFINITY,
                c,
                power: p,
                power_max: p_max,
                reaches_bound: false,
            });
        }
        let (c, p) = best_c(d)?;
        Ok(Optimum {
            d,
            c,
            power: p,
            power_max: p_max,
            reaches_bound: false,
        })
    }

    /// The float alone reacting on a fixed reference (body 2 held still, the limit
    /// d → ∞ of a rigidly held column): its best damping and power per unit amplitude².
    pub fn fixed_reference(&self, omega: f64) -> Result<(f64, f64)> {
        // Body 2 held still: the float alone with a PTO to the ground.
        let mut b = AssemblyBuilder::new();
        let s = b.data_source(self.hydro.clone());
        let mut float = BodySpec::new("float", s, 0, &[Mode::Heave]);
        float.mass = BodyMass::Scalar(self.hydro.mass[(0, 0)]);
        b.body(float);
        let asm = b.build()?;
        let pto = asm.ground_pto("pto", "float", Mode::Heave, 0.0, 0.0)?;
        let mut m = MultiBody::new(asm);
        m.ptos.push(pto);
        let c = m.device().optimal_damping(omega, 0)?;
        m.ptos[0].damping = c;
        Ok((c, m.device().respond(omega, 1.0)?.power))
    }
}

/// The optimum at one frequency.
#[derive(Clone, Copy, Debug)]
pub struct Optimum {
    /// Draught of body 2 [m] (∞: the supremum is the fixed-reference limit).
    pub d: f64,
    /// PTO damping [N·s/m].
    pub c: f64,
    /// Power per unit amplitude² [W/m²].
    pub power: f64,
    /// `P_max` per unit amplitude² [W/m²] (3.37).
    pub power_max: f64,
    /// True when the closed-form optimum `P = P_max` is admissible.
    pub reaches_bound: bool,
}

/// One row of the Ex. 3.3 answer.
#[derive(Clone, Copy, Debug)]
pub struct Row {
    /// T* = T√(g/a).
    pub t_star: f64,
    /// A11* = A11/(ρπa³) (3.86).
    pub a11_star: f64,
    /// B11* = B11/(ρπa³ω) (3.86).
    pub b11_star: f64,
    /// Optimal d/a (∞ when no finite draught is best: body 2 as a fixed reference).
    pub d_over_a: f64,
    /// Optimal C* = C/(ρa^{5/2}g^{1/2}) (3.67).
    pub c_star: f64,
    /// P/P_max at the optimum.
    pub power_ratio: f64,
    /// P/P_max of the float on a fixed reference with its best damping.
    pub fixed_ratio: f64,
    /// Whether P = P_max is reached.
    pub reaches_bound: bool,
    /// Haskind check of the BEM data: `ω³|F_e1|²/(2ρg³B11) − 1` (3.81).
    pub haskind: f64,
}

/// The Ex. 3.3 table over `t_star` (dimensionless; computed at a = 1 m).
pub fn table(t_star: &[f64], res: Resolution) -> Result<Vec<Row>> {
    let a = 1.0;
    let omegas: Vec<f64> = t_star
        .iter()
        .map(|t| 2.0 * PI / t * (G / a).sqrt())
        .collect();
    let float = float_hydro(a, D_BEM * a, &omegas, res)?;
    let model = TwoBody::new(a, &float.select_dofs(|d| d.body == 0))?;
    let scale = RHO * a.powf(2.5) * G.sqrt();
    let mut rows = Vec::new();
    for (&ts, &w) in t_star.iter().zip(&omegas) {
        let o = model.optimum(w, 200.0 * a)?;
        let (_, pf) = model.fixed_reference(w)?;
        let a11 = model.hydro.added_mass(w)[(0, 0)];
        let b11 = model.hydro.radiation_damping(w)[(0, 0)];
        let fe = model.hydro.excitation(w, 0.0)[0].norm();
        rows.push(Row {
            t_star: ts,
            a11_star: a11 / (RHO * PI * a.powi(3)),
            b11_star: b11 / (RHO * PI * a.powi(3) * w),
            d_over_a: o.d / a,
            c_star: o.c / scale,
            power_ratio: o.power / o.power_max,
            fixed_ratio: pf / o.power_max,
            reaches_bound: o.reaches_bound,
            haskind: w.powi(3) * fe * fe / (2.0 * RHO * G.powi(3) * b11) - 1.0,
        });
    }
    Ok(rows)
}

/// Radius [m] of the shipped example `examples/ex33.toml`.
pub const EXAMPLE_RADIUS: f64 = 5.0;

/// Frequencies [rad/s] of the example's data: T* = 3 … 14 in steps of 0.1 for radius `a`.
pub fn example_omegas(a: f64) -> Vec<f64> {
    (0..=110)
        .map(|i| 2.0 * PI / (3.0 + 0.1 * i as f64) * (G / a).sqrt())
        .collect()
}

/// The exercise's two-body coefficients for radius `a` [m] at `omegas` (the content of
/// `examples/data/ex33-a5.json` for a = 5 m): float heave from the BEM, body 2 with
/// `A22 = 0.6897πρb³`, `B22 = 0`, no coupling, `F_e,2 = 0`; the mass of body 2 is left zero
/// (the case file sets `m2 = ρπb²d`).
pub fn example_hydro(a: f64, omegas: &[f64]) -> Result<HydroData> {
    let float = float_hydro(a, D_BEM * a, omegas, Resolution::standard())?;
    let mut h = TwoBody::new(a, &float.select_dofs(|d| d.body == 0))?.hydro;
    h.source = format!(
        "Exercise 3.3 (wec figures ex3_3): float of radius {a} m from the BEM (body 2 at depth \
         {} m), A22 = 0.6897 pi rho b^3, B22 = A12 = B12 = 0, F_e2 = 0",
        D_BEM * a
    );
    Ok(h)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn model() -> TwoBody {
        let ts: Vec<f64> = (0..8).map(|i| 4.0 + 1.5 * i as f64).collect();
        let w: Vec<f64> = ts.iter().map(|t| 2.0 * PI / t * G.sqrt()).collect();
        let f = float_hydro(1.0, D_BEM, &w, Resolution::coarse()).unwrap();
        TwoBody::new(1.0, &f.select_dofs(|d| d.body == 0)).unwrap()
    }

    #[test]
    fn closed_form_reaches_the_bound_and_is_a_maximum() {
        let m = model();
        let mut any = false;
        for &w in &m.hydro.omega.clone() {
            let (d, c) = m.closed_form(w);
            if d < m.d_min() {
                continue;
            }
            any = true;
            let p = m.power(w, d, c).unwrap();
            let pm = m.power_max(w);
            assert!(
                (p / pm - 1.0).abs() < 1e-9,
                "omega {w}: P/Pmax = {}",
                p / pm
            );
            for (dd, cc) in [(d * 1.05, c), (d / 1.05, c), (d, c * 1.05), (d, c / 1.05)] {
                assert!(m.power(w, dd, cc).unwrap() < p);
            }
        }
        assert!(any, "no admissible closed-form optimum in the range");
    }

    #[test]
    fn numerical_search_agrees_with_the_closed_form() {
        let m = model();
        for &w in &m.hydro.omega.clone() {
            let (d0, _) = m.closed_form(w);
            let o = m.optimum(w, 200.0).unwrap();
            assert!(o.power <= o.power_max * (1.0 + 1e-9));
            if o.reaches_bound {
                assert!((o.d - d0).abs() < 1e-12 * d0);
            } else {
                // Constrained: the best is at the shortest draught (d0 below it).
                assert!(d0 < m.d_min() || d0 > 200.0);
                assert!(o.power < o.power_max);
            }
        }
    }

    /// The Ex. 3.3 answer at the figure's resolution (for docs/ex3_3.md):
    /// `cargo test --release -p wec-case --lib ex3_3_table -- --ignored --nocapture`.
    #[test]
    #[ignore = "prints the full table (about a minute)"]
    fn ex3_3_table() {
        // WEC_EX33_TSTAR="7.6,7.7,7.8" overrides the T* list.
        let ts: Vec<f64> = match std::env::var("WEC_EX33_TSTAR") {
            Ok(s) => s.split(',').map(|x| x.trim().parse().unwrap()).collect(),
            Err(_) => (0..23).map(|i| 3.0 + 0.5 * i as f64).collect(),
        };
        println!("| T* | A11* | B11* | d/a | C* | P/Pmax | P/Pmax fixed ref. | bound | Haskind |");
        for r in table(&ts, Resolution::standard()).unwrap() {
            println!(
                "| {:.1} | {:.4} | {:.4} | {:.3} | {:.4} | {:.4} | {:.4} | {} | {:+.1e} |",
                r.t_star,
                r.a11_star,
                r.b11_star,
                r.d_over_a,
                r.c_star,
                r.power_ratio,
                r.fixed_ratio,
                r.reaches_bound,
                r.haskind
            );
        }
    }

    /// The float's coefficients do not depend on the (large) draught of body 2 (the
    /// exercise's assumption), and satisfy Haskind (3.81) where the float radiates.
    #[test]
    fn float_coefficients_independent_of_d_and_haskind() {
        let ts = [11.0, 8.0, 6.0];
        let w: Vec<f64> = ts.iter().map(|t| 2.0 * PI / t * G.sqrt()).collect();
        let f6 = float_hydro(1.0, 6.0, &w, Resolution::coarse()).unwrap();
        let f9 = float_hydro(1.0, 9.0, &w, Resolution::coarse()).unwrap();
        for k in 0..w.len() {
            let (a6, a9) = (f6.added_mass[k][(0, 0)], f9.added_mass[k][(0, 0)]);
            let (b6, b9) = (
                f6.radiation_damping[k][(0, 0)],
                f9.radiation_damping[k][(0, 0)],
            );
            assert!((a6 / a9 - 1.0).abs() < 1e-2, "A11: {a6} vs {a9}");
            assert!((b6 / b9 - 1.0).abs() < 1e-2, "B11: {b6} vs {b9}");
            let fe = f6.excitation[0][k][0].norm();
            let bh = w[k].powi(3) * fe * fe / (2.0 * RHO * G.powi(3));
            assert!(
                (bh / b6 - 1.0).abs() < 1e-2,
                "Haskind at T* = {}: {}",
                ts[k],
                bh / b6
            );
        }
    }

    fn example_json() -> std::path::PathBuf {
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/data/ex33-a5.json")
    }

    /// Regenerate `examples/data/ex33-a5.json` and print the example's optimum:
    /// `cargo test --release -p wec-case --lib write_example -- --ignored --nocapture`.
    #[test]
    #[ignore = "writes examples/data/ex33-a5.json"]
    fn write_example() {
        let a = EXAMPLE_RADIUS;
        let h = example_hydro(a, &example_omegas(a)).unwrap();
        wec_hydro::io::write_hydro_json(&h, &example_json()).unwrap();
        let m = TwoBody { a, hydro: h };
        let w = 2.0 * PI / 8.0;
        let o = m.optimum(w, 200.0 * a).unwrap();
        println!(
            "a = {a} m, T = 8 s (T* = {:.4}): d = {:.4} m, m2 = {:.6e} kg, C = {:.6e} N s/m, \
             P = {:.6e} W/m^2, Pmax = {:.6e}",
            8.0 * (G / a).sqrt(),
            o.d,
            m.m2(o.d),
            o.c,
            o.power,
            o.power_max
        );
    }

    /// The shipped example data are what the code computes (spot check of 3 frequencies).
    #[test]
    fn shipped_example_json_is_reproduced() {
        let shipped = wec_hydro::io::read_hydro_json(&example_json()).unwrap();
        let a = EXAMPLE_RADIUS;
        let all = example_omegas(a);
        let pick = [all[0], all[55], all[110]];
        let fresh = example_hydro(a, &pick).unwrap();
        for (k, &w) in fresh.omega.iter().enumerate() {
            let j = shipped
                .omega
                .iter()
                .position(|&x| (x - w).abs() < 1e-12 * w)
                .unwrap();
            for (x, y) in [
                (fresh.added_mass[k][(0, 0)], shipped.added_mass[j][(0, 0)]),
                (
                    fresh.radiation_damping[k][(0, 0)],
                    shipped.radiation_damping[j][(0, 0)],
                ),
                (fresh.excitation[0][k][0].re, shipped.excitation[0][j][0].re),
                (fresh.excitation[0][k][0].im, shipped.excitation[0][j][0].im),
            ] {
                assert!((x - y).abs() <= 1e-9 * x.abs().max(y.abs()), "{x} vs {y}");
            }
        }
        assert_eq!(shipped.added_mass[0][(1, 1)], fresh.added_mass[0][(1, 1)]);
    }

    /// How good are the exercise's simplifications at the optimum? The full two-body BEM
    /// (body 2's bottom at the optimal d, its excitation, radiation and coupling included)
    /// with the simplified model's optimal (d, C):
    /// `cargo test --release -p wec-case --lib full_bem_at_optimum -- --ignored --nocapture`.
    #[test]
    #[ignore = "prints a comparison for docs/ex3_3.md"]
    fn full_bem_at_optimum() {
        let ts = [7.9, 8.0, 9.0, 10.0, 11.0, 12.0, 14.0];
        let w: Vec<f64> = ts.iter().map(|t| 2.0 * PI / t * G.sqrt()).collect();
        let f = float_hydro(1.0, D_BEM, &w, Resolution::standard()).unwrap();
        let m = TwoBody::new(1.0, &f.select_dofs(|d| d.body == 0)).unwrap();
        for (&t, &wk) in ts.iter().zip(&w) {
            let o = m.optimum(wk, 200.0).unwrap();
            let full = float_hydro(1.0, o.d, &[wk], Resolution::standard()).unwrap();
            let mut b = AssemblyBuilder::new();
            let s = b.data_source(full.clone());
            let mut fl = BodySpec::new("float", s, 0, &[Mode::Heave]);
            fl.mass = BodyMass::Scalar(m.hydro.mass[(0, 0)]);
            let mut col = BodySpec::new("column", s, 1, &[Mode::Heave]);
            col.mass = BodyMass::Scalar(m.m2(o.d));
            b.body(fl).body(col);
            let asm = b.build().unwrap();
            let pto = asm
                .relative_pto("pto", "float", "column", Mode::Heave, o.c, 0.0)
                .unwrap();
            let mut sys = MultiBody::new(asm);
            sys.ptos.push(pto);
            let p = sys.device().respond(wk, 1.0).unwrap().power;
            let copt = sys.device().optimal_damping(wk, 0).unwrap();
            sys.ptos[0].damping = copt;
            let p2 = sys.device().respond(wk, 1.0).unwrap().power;
            let a22 = full.added_mass[0][(1, 1)] / (RHO * PI * 0.4f64.powi(3));
            let fe2 = full.excitation[0][0][1].norm() / full.excitation[0][0][0].norm();
            println!(
                "T* {t}: d/a {:.3}, P/Pmax simplified 1, full BEM {:.4} (re-optimised C: {:.4}), \
                 A22/(pi rho b^3) {:.4}, |Fe2/Fe1| {:.4}, |A12/A11| {:.4}",
                o.d,
                p / o.power_max,
                p2 / o.power_max,
                a22,
                fe2,
                (full.added_mass[0][(0, 1)] / full.added_mass[0][(0, 0)]).abs()
            );
        }
    }

    #[test]
    fn body_two_mass_is_its_displacement() {
        let m = model();
        assert!((m.m2(10.0) - RHO * PI * 0.16 * 10.0).abs() < 1e-9);
        assert!((m.hydro.mass[(0, 0)] / (RHO * 3.031) - 1.0).abs() < 1e-3);
    }
}
