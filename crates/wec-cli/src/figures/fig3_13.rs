//! Fig. 3.13: added mass and radiation damping in heave of the float of Exercise 3.3
//! (Fig. 3.12; MODEL.md §6), computed with the project's BEM solver, against
//! T* = T√(g/a) ∈ [2, 16].
//!
//! The chapter's definition (3.86) is used: `A11* = A11/(ρπa³)`, `B11* = B11/(ρπa³ω)`
//! (MODEL.md §6 writes `ρa³` without the π; the chapter's equation has it).
//!
//! Geometry: the float's wetted wall (r = a, to c = a) and 60° cone (to b = 0.4a), with body 2
//! — the column of radius b through the float — present and fixed, its wall and flat bottom
//! down to `d = 6a`. The float's radiation problem "sees" the column's wall, so the column is
//! part of the mesh; its own heave is solved too and `A22` is reported in the CSV beside the
//! semi-infinite cylinder's 0.6897πρb³. Irregular frequencies are removed with a lid on the
//! interior free surface r < a, z = 0.

use std::f64::consts::PI;

use anyhow::{Context, Result};
use wec_bem::mesh::generate::{Axisymmetric, ConicalFloat};
use wec_bem::{solve, Body, Problem, SolverOptions, Symmetry};
use wec_hydro::{Depth, Mode};

use super::FigureOptions;
use super::T_STAR;
use crate::plot::{colour, Axis, FigureOutput, LinePlot, RefLine, Series, Stroke};

/// Depth of body 2's bottom in units of a.
const D_OVER_A: f64 = 6.0;

/// The coefficients of Fig. 3.13 at the periods `t_star` (T√(g/a)), for panels `n_theta`
/// around: `(A11*, B11*, A22/(πρb³))` per period.
pub fn coefficients(t_star: &[f64], n_theta: usize) -> Result<Vec<(f64, f64, f64)>> {
    let (a, rho, g) = (1.0, 1000.0, 9.81);
    let f = ConicalFloat::exercise_3_3(a);
    let h = 2.0 * PI * a / n_theta as f64;
    let n = |l: f64| ((l / h).ceil() as usize).max(2);
    let cone = (f.a - f.b).hypot(f.bottom_depth() - f.c);
    let d = D_OVER_A * a;
    let sym = Symmetry::Rotation(n_theta);
    let float = f.wetted(n_theta, n(f.c), n(cone))?;
    // The column's wall gets coarser panels with depth: the flow there is weak.
    let column = f.inner_cylinder(d, n_theta, n(d - f.bottom_depth()) / 2 + 2, n(f.b))?;
    let outline = Axisymmetric::new(
        vec![
            [a, 0.0],
            [a, -f.c],
            [f.b, -f.bottom_depth()],
            [f.b, -d],
            [0.0, -d],
        ],
        n_theta,
    )?;
    let lid = outline.lid(0.0, n(a) / 2 + 1, sym)?.part;
    let problem = Problem {
        bodies: vec![
            Body::new("float", float.mesh(sym)?.part)
                .with_modes(&[Mode::Heave])
                .with_lid(lid),
            Body::new("column", column.mesh(sym)?.part).with_modes(&[Mode::Heave]),
        ],
        symmetry: sym,
    };
    let omega: Vec<f64> = t_star
        .iter()
        .map(|t| 2.0 * PI / t * (g / a).sqrt())
        .collect();
    let opts = SolverOptions {
        density: rho,
        gravity: g,
        depth: Depth::Infinite,
        headings: vec![0.0],
        infinite_frequency: false,
        zero_frequency: false,
        diffraction: false,
    };
    let r = solve(&problem, &omega, &opts).context("BEM solution of the Ex. 3.3 float")?;
    let scale = rho * PI * a.powi(3);
    let a22_scale = PI * rho * f.b.powi(3);
    // The solver returns ascending ω, i.e. descending T*.
    let mut out: Vec<(f64, f64, f64)> = (0..omega.len())
        .map(|i| {
            let w = r.hydro.omega[i];
            (
                r.hydro.added_mass[i][(0, 0)] / scale,
                r.hydro.radiation_damping[i][(0, 0)] / (scale * w),
                r.hydro.added_mass[i][(1, 1)] / a22_scale,
            )
        })
        .collect();
    let ascending_t = t_star.windows(2).all(|w| w[1] > w[0]);
    if ascending_t {
        out.reverse();
    }
    Ok(out)
}

/// Build the figure: A11*, B11* above; the column's A22/(πρb³) below, against the
/// semi-infinite cylinder's 0.6897 (its own scale: on the top panel it would leave half the
/// range empty).
pub fn build(opts: &FigureOptions) -> Result<Vec<FigureOutput>> {
    let (n_t, n_theta) = if opts.quick { (15, 16) } else { (57, 32) };
    let t_star: Vec<f64> = (0..n_t)
        .map(|i| 2.0 + 14.0 * i as f64 / (n_t - 1) as f64)
        .collect();
    let c = coefficients(&t_star, n_theta)?;
    let mut p = LinePlot::new(
        "Fig. 3.13 — Ex. 3.3 float in heave (BEM, wec-bem)",
        T_STAR,
        "A11* = A11/(ρπa³),  B11* = B11/(ρπa³ω)",
    );
    p.x_range = Some((2.0, 16.0));
    p.series.push(
        Series::line("A11*", t_star.clone(), c.iter().map(|x| x.0).collect())
            .with_colour(colour::ADDED_MASS)
            .with_column("A11* = A11/(ρπa³)"),
    );
    p.series.push(
        Series::line("B11*", t_star.clone(), c.iter().map(|x| x.1).collect())
            .with_colour(colour::DAMPING)
            .with_stroke(Stroke::Dashed)
            .with_column("B11* = B11/(ρπa³ω)"),
    );
    let mut q = LinePlot::new(
        "the fixed column (body 2) in the same computation",
        T_STAR,
        "A22/(πρb³)",
    );
    q.x_range = Some((2.0, 16.0));
    q.series.push(
        Series::line("A22/(πρb³), BEM", t_star, c.iter().map(|x| x.2).collect())
            .with_colour(colour::ADDED_MASS)
            .with_column("A22/(πρb³)"),
    );
    q.ref_lines.push(RefLine {
        label: "semi-infinite cylinder, 0.6897".into(),
        y: 0.6897,
        axis: Axis::Left,
        colour: colour::REFERENCE,
        stroke: Stroke::Dashed,
    });
    Ok(vec![FigureOutput {
        stem: "fig3_13".into(),
        panels: vec![p, q],
        size: (900, 900),
    }])
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Coarse mesh: B11 ≥ 0 (at T* = 3, ka = 4.4, it is ~e^{−2Kc}, below the mesh's
    /// resolution), A11 > 0, A22 near the semi-infinite cylinder's value.
    #[test]
    fn float_coefficients_are_physical() {
        let c = coefficients(&[3.0, 6.0, 14.0], 16).unwrap();
        for (t, x) in [3.0, 6.0, 14.0].iter().zip(&c) {
            println!(
                "T* = {t}: A11* = {:.4}, B11* = {:.4}, A22/(πρb³) = {:.4}",
                x.0, x.1, x.2
            );
            let floor = if *t < 4.0 { -1e-3 } else { 1e-3 };
            assert!(x.1 > floor, "B11* at T* = {t}: {}", x.1);
            assert!(x.0 > 0.0, "A11* at T* = {t}: {}", x.0);
            assert!(
                (x.2 / 0.6897 - 1.0).abs() < 0.06,
                "A22 at T* = {t}: {}",
                x.2
            );
        }
    }
}
