//! Figs 3.8 and 3.9: the heaving hemisphere with a linear damper (K = 0) in regular waves —
//! P/P_max (3.30, 3.37) and |X|/A_w (3.18) against T* = T√(g/a) for C* = 0.5, 1, 2 (3.67).

use anyhow::Result;
use wec_freq::Device;
use wec_hydro::hemisphere::Hemisphere;

use super::FigureOptions;
use super::T_STAR;
use crate::plot::{colour, fmt_fixed, FigureOutput, LinePlot, Series, Stroke};

/// One curve family of Figs 3.8–3.9: C* and, over T*, P/P_max and |X|/A_w.
pub struct Curve {
    /// Dimensionless damping C* (3.67).
    pub c_star: f64,
    /// T* = T√(g/a).
    pub t_star: Vec<f64>,
    /// P/P_max (3.30, 3.37).
    pub power_ratio: Vec<f64>,
    /// |X|/A_w.
    pub displacement: Vec<f64>,
}

/// The curves of Figs 3.8–3.9 at `n` values of T* in [4, 12].
pub fn curves(n: usize) -> Result<Vec<Curve>> {
    // The dimensionless results do not depend on a or ρ; a = 5 m, sea water.
    let h = Hemisphere::new(5.0, wec_waves::SEA_WATER_DENSITY, wec_waves::GRAVITY)?;
    let mut out = Vec::new();
    for c_star in [0.5, 1.0, 2.0] {
        let dev = Device::single(&h, c_star * h.c_star_scale(), 0.0);
        let (mut ts, mut ps, mut xs) = (Vec::new(), Vec::new(), Vec::new());
        for i in 0..n {
            let t_star = 4.0 + 8.0 * i as f64 / (n - 1) as f64;
            let omega = h.omega_from_t_star(t_star);
            let r = dev.respond(omega, 1.0)?;
            let p_max = dev.power_max(omega, 1.0)?.unwrap_or(f64::NAN);
            ts.push(t_star);
            ps.push(r.power / p_max);
            xs.push(r.displacement[0].norm());
        }
        out.push(Curve {
            c_star,
            t_star: ts,
            power_ratio: ps,
            displacement: xs,
        });
    }
    Ok(out)
}

/// Build both figures.
pub fn build(opts: &FigureOptions) -> Result<Vec<FigureOutput>> {
    let n = if opts.quick { 81 } else { 401 };
    let data = curves(n)?;
    let mut p = LinePlot::new(
        "Fig. 3.8 — heaving hemisphere, linear damper (K = 0): absorbed power",
        T_STAR,
        "P/Pₘₐₓ",
    );
    p.x_range = Some((4.0, 12.0));
    p.y_range = Some((0.0, 1.05));
    let mut x = LinePlot::new(
        "Fig. 3.9 — heaving hemisphere, linear damper (K = 0): displacement amplitude",
        T_STAR,
        "|X|/Aw",
    );
    x.x_range = Some((4.0, 12.0));
    for (
        i,
        Curve {
            c_star: c,
            t_star: ts,
            power_ratio: ps,
            displacement: xs,
        },
    ) in data.into_iter().enumerate()
    {
        let label = format!("C* = {}", fmt_fixed(c, 1));
        // Distinguishable in black and white too: one dash pattern per curve.
        let stroke = [Stroke::Solid, Stroke::Dashed, Stroke::DashDot][i % 3];
        p.series.push(
            Series::line(&label, ts.clone(), ps)
                .with_colour(colour::family(i))
                .with_stroke(stroke)
                .with_column(format!("P/Pₘₐₓ, C* = {}", fmt_fixed(c, 1))),
        );
        x.series.push(
            Series::line(&label, ts, xs)
                .with_colour(colour::family(i))
                .with_stroke(stroke)
                .with_column(format!("|X|/Aw, C* = {}", fmt_fixed(c, 1))),
        );
    }
    Ok(vec![
        FigureOutput::single("fig3_08", p),
        FigureOutput::single("fig3_09", x),
    ])
}
