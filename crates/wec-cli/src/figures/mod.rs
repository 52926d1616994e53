//! The chapter's figures: each entry computes its data with the library crates and returns
//! plots; `wec figures` renders them as PNG, SVG and CSV.

use anyhow::Result;

use crate::plot::FigureOutput;

pub mod ex3_3;
mod fig3_08_09;
mod fig3_20_demo;

/// Options shared by all figures.
#[derive(Clone, Copy, Debug, Default)]
pub struct FigureOptions {
    /// Coarser grids and shorter runs for smoke tests.
    pub quick: bool,
}

/// One entry of the registry: an id (file stem prefix), a caption and the builder.
pub struct FigureSpec {
    /// Identifier, e.g. `fig3_08`.
    pub id: &'static str,
    /// What it shows.
    pub caption: &'static str,
    /// Compute and lay out the figure(s).
    pub build: fn(&FigureOptions) -> Result<Vec<FigureOutput>>,
}

/// Every figure `wec figures` knows, in chapter order.
pub fn registry() -> Vec<FigureSpec> {
    vec![FigureSpec {
        id: "fig3_08",
        caption: "Figs 3.8–3.9: hemisphere P/Pmax and |X|/Aw versus T* for C* = 0.5, 1, 2 (K = 0)",
        build: fig3_08_09::build,
    },
    FigureSpec {
        id: "ex3_3",
        caption: "Exercise 3.3: two-body heaving converter — optimal d/a, C* and P/Pmax versus T* (BEM float coefficients)",
        build: ex3_3::build,
    },
    FigureSpec {
        id: "fig3_20_demo",
        caption: "Demonstration in the layout of Fig. 3.20: constant Coulomb damping, regular wave — dξ/dt, fe and ξ (wec-time stick–slip)",
        build: fig3_20_demo::build,
    }]
}
