//! `wec figures ex3_3`: Exercise 3.3 (MODEL.md §6, Fig. 3.12) drawn from the physics in
//! `wec_case::ex3_3` (the two-body model, its optimum and the BEM float coefficients).

use anyhow::Result;
use wec_case::ex3_3::{table, Resolution, Row};

use super::FigureOptions;
use super::T_STAR;
use crate::plot::{colour, FigureOutput, Legend, LinePlot, Marker, Series, Stroke};

/// The figure `ex3_3`: optimal d/a, C* and P/P_max against T*, plus the float's A11*, B11*
/// (the chapter's Fig. 3.13, whose numbers it does not print).
pub fn build(opts: &FigureOptions) -> Result<Vec<FigureOutput>> {
    let (n, res) = if opts.quick {
        (12, Resolution::coarse())
    } else {
        (111, Resolution::standard())
    };
    let ts: Vec<f64> = (0..n)
        .map(|i| 3.0 + 11.0 * i as f64 / (n - 1) as f64)
        .collect();
    let rows = table(&ts, res)?;
    let col = |f: fn(&Row) -> f64| rows.iter().map(f).collect::<Vec<f64>>();
    let x = col(|r| r.t_star);
    let finite: Vec<&Row> = rows.iter().filter(|r| r.d_over_a.is_finite()).collect();
    let mut pd = LinePlot::new(
        "Ex. 3.3 — optimal draught of body 2 (none finite below the float's resonance: d = ∞)",
        T_STAR,
        "d/a",
    );
    pd.x_range = Some((x[0], x[x.len() - 1]));
    pd.y_range = Some((0.0, 25.0));
    let (reach, short): (Vec<&Row>, Vec<&Row>) = finite.iter().partition(|r| r.reaches_bound);
    pd.series.push(
        Series::line(
            "optimal d/a (P = Pₘₐₓ)",
            reach.iter().map(|r| r.t_star).collect(),
            reach.iter().map(|r| r.d_over_a).collect(),
        )
        .with_colour(0)
        .with_column("optimal d/a (P = Pₘₐₓ)"),
    );
    if !short.is_empty() {
        pd.series.push(
            Series::points(
                "best admissible d/a (P < Pₘₐₓ)",
                short.iter().map(|r| r.t_star).collect(),
                short.iter().map(|r| r.d_over_a).collect(),
            )
            .with_colour(3)
            .with_column("best admissible d/a (P < Pₘₐₓ)"),
        );
    }
    let mut pc = LinePlot::new(
        "Ex. 3.3 — optimal PTO damping",
        T_STAR,
        "log₁₀ C*,  C* = C/(ρ√(a⁵g))",
    );
    pc.series.push(
        Series::line("optimal C*", x.clone(), col(|r| r.c_star.log10()))
            .with_colour(1)
            .with_column("log₁₀ C* (optimal)"),
    );
    pc.legend = Legend::None;
    let mut pp = LinePlot::new("Ex. 3.3 — power at the optimum", T_STAR, "P/Pₘₐₓ");
    pp.y_range = Some((0.0, 1.05));
    pp.series.push(
        Series::line(
            "two bodies, optimal d and C",
            x.clone(),
            col(|r| r.power_ratio),
        )
        .with_colour(colour::POWER)
        .with_column("P/Pₘₐₓ, two bodies, optimal d and C"),
    );
    pp.series.push(
        Series::line(
            "float on a fixed reference, optimal C",
            x.clone(),
            col(|r| r.fixed_ratio),
        )
        .with_colour(2)
        .with_stroke(Stroke::Dashed)
        .with_column("P/Pₘₐₓ, float on a fixed reference, optimal C"),
    );
    let mut pa = LinePlot::new(
        "Ex. 3.3 float (BEM) — cf. Fig. 3.13",
        T_STAR,
        "A11* = A11/(ρπa³),  B11* = B11/(ρπa³ω)",
    );
    pa.series.push(
        Series::line("A11*", x.clone(), col(|r| r.a11_star))
            .with_colour(colour::ADDED_MASS)
            .with_column("A11* = A11/(ρπa³)"),
    );
    pa.series.push(
        Series::line("B11*", x.clone(), col(|r| r.b11_star))
            .with_colour(colour::DAMPING)
            .with_stroke(Stroke::Dashed)
            .with_column("B11* = B11/(ρπa³ω)"),
    );
    // Haskind (3.81) from the BEM's excitation: open circles on every few points, so that the
    // B11* curve stays visible underneath when the data are consistent.
    let every = (x.len() / 25).max(1);
    pa.series.push(
        Series::line(
            "B11* from Fₑ₁ (Haskind)",
            x,
            rows.iter()
                .map(|r| r.b11_star * (1.0 + r.haskind))
                .collect(),
        )
        .with_colour(colour::HASKIND)
        .with_stroke(Stroke::None)
        .with_marker(Marker::OpenCircle, every)
        .with_column("B11* from Fₑ₁ (Haskind)"),
    );
    Ok(vec![
        FigureOutput {
            stem: "ex3_3".into(),
            panels: vec![pd, pc, pp],
            size: (900, 1400),
        },
        FigureOutput::single("ex3_3_coefficients", pa),
    ])
}
