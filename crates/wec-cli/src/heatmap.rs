//! Heat maps of binned values (the power matrix of a sweep, IEC TS 62600-100 layout: Hs
//! rows upwards × Te columns), with the value written in each bin, a colour bar, and
//! contour lines of a second field (the occurrence), on the plot layer's font, ticks and
//! supersampled PNG ([`crate::plot`]).
//!
//! Contours are traced by marching squares over the bin centres with linear interpolation
//! along the edges (a few dozen lines, so no contouring crate).

use anyhow::{anyhow, Result};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, VPos};

use crate::plot::{ensure_font, fmt_fixed, linear_ticks, png_supersampled, text_style};

/// A heat map with optional contours.
#[derive(Clone, Debug)]
pub struct HeatMap {
    /// Title above the axes.
    pub title: String,
    /// x-axis label (columns).
    pub x_label: String,
    /// y-axis label (rows).
    pub y_label: String,
    /// Label of the colour bar.
    pub value_label: String,
    /// Column edges (ascending).
    pub x_edges: Vec<f64>,
    /// Row edges (ascending, drawn upwards).
    pub y_edges: Vec<f64>,
    /// Values `[row][column]`, `None` for an empty bin (left blank).
    pub values: Vec<Vec<Option<f64>>>,
    /// Scale of the values written in the bins (e.g. 1e-3 for W → kW) and their decimals.
    pub text_scale: (f64, usize),
    /// A field `[row][column]` at the bin centres to contour, its levels and a note on them.
    pub contours: Option<(Vec<Vec<f64>>, Vec<f64>, String)>,
    /// Bins drawn grey with a cross (e.g. failed runs), `[row][column]`, and their note.
    pub marked: Option<(Vec<Vec<bool>>, String)>,
    /// Pixel size.
    pub size: (u32, u32),
}

/// The viridis colour map, sampled at 9 stops and interpolated linearly, at `t ∈ [0, 1]`.
fn viridis(t: f64) -> RGBColor {
    const STOPS: [(u8, u8, u8); 9] = [
        (68, 1, 84),
        (71, 44, 122),
        (59, 81, 139),
        (44, 113, 142),
        (33, 144, 141),
        (39, 173, 129),
        (92, 200, 99),
        (170, 220, 50),
        (253, 231, 37),
    ];
    let t = if t.is_finite() {
        t.clamp(0.0, 1.0)
    } else {
        0.0
    };
    let x = t * (STOPS.len() - 1) as f64;
    let i = (x.floor() as usize).min(STOPS.len() - 2);
    let f = x - i as f64;
    let (a, b) = (STOPS[i], STOPS[i + 1]);
    let mix = |p: u8, q: u8| (p as f64 + f * (q as f64 - p as f64)).round() as u8;
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

/// Segments of the contour at `level` of `f` on the grid `(xs[j], ys[i])` (marching squares).
pub fn contour_segments(
    f: &[Vec<f64>],
    xs: &[f64],
    ys: &[f64],
    level: f64,
) -> Vec<((f64, f64), (f64, f64))> {
    let mut out = Vec::new();
    let lerp = |p: (f64, f64, f64), q: (f64, f64, f64)| -> (f64, f64) {
        let t = if q.2 != p.2 {
            (level - p.2) / (q.2 - p.2)
        } else {
            0.5
        };
        (p.0 + t * (q.0 - p.0), p.1 + t * (q.1 - p.1))
    };
    for i in 0..ys.len().saturating_sub(1) {
        for j in 0..xs.len().saturating_sub(1) {
            // Corners anticlockwise from bottom-left.
            let c = [
                (xs[j], ys[i], f[i][j]),
                (xs[j + 1], ys[i], f[i][j + 1]),
                (xs[j + 1], ys[i + 1], f[i + 1][j + 1]),
                (xs[j], ys[i + 1], f[i + 1][j]),
            ];
            let inside: Vec<bool> = c.iter().map(|p| p.2 >= level).collect();
            // Crossing points on the four edges (edge k from corner k to k + 1).
            let mut pts = Vec::new();
            for k in 0..4 {
                let (p, q) = (c[k], c[(k + 1) % 4]);
                if inside[k] != inside[(k + 1) % 4] {
                    pts.push(lerp(p, q));
                }
            }
            match pts.len() {
                2 => out.push((pts[0], pts[1])),
                4 => {
                    // Saddle: pair by the centre's side.
                    let centre = c.iter().map(|p| p.2).sum::<f64>() / 4.0;
                    if (centre >= level) == inside[0] {
                        out.push((pts[0], pts[1]));
                        out.push((pts[2], pts[3]));
                    } else {
                        out.push((pts[0], pts[3]));
                        out.push((pts[1], pts[2]));
                    }
                }
                _ => {}
            }
        }
    }
    out
}

impl HeatMap {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>, s: f64) -> Result<()> {
        ensure_font();
        let err = |e: DrawingAreaErrorKind<DB::ErrorType>| anyhow!("drawing the heat map: {e:?}");
        root.fill(&WHITE).map_err(err)?;
        let (w, h) = root.dim_in_pixel();
        let (w, h) = (w as f64, h as f64);
        let (left, right, top, bottom) = (80.0 * s, 150.0 * s, 56.0 * s, 78.0 * s);
        let (x0, x1, y0, y1) = (left, w - right, top, h - bottom);
        let (xa, xb) = (self.x_edges[0], *self.x_edges.last().unwrap_or(&1.0));
        let (ya, yb) = (self.y_edges[0], *self.y_edges.last().unwrap_or(&1.0));
        let px = |x: f64| x0 + (x - xa) / (xb - xa) * (x1 - x0);
        let py = |y: f64| y1 - (y - ya) / (yb - ya) * (y1 - y0);
        let ip = |x: f64, y: f64| (x.round() as i32, y.round() as i32);
        let vmax = self
            .values
            .iter()
            .flatten()
            .flatten()
            .fold(0.0f64, |m, &v| m.max(v));
        let vmax = if vmax > 0.0 { vmax } else { 1.0 };
        let black = RGBColor(30, 30, 30);
        let grid = RGBColor(225, 225, 225);
        // Bins.
        for (i, row) in self.values.iter().enumerate() {
            for (j, v) in row.iter().enumerate() {
                let (bx0, bx1) = (px(self.x_edges[j]), px(self.x_edges[j + 1]));
                let (by0, by1) = (py(self.y_edges[i + 1]), py(self.y_edges[i]));
                let r = [ip(bx0, by0), ip(bx1, by1)];
                match v {
                    Some(v) => {
                        let c = viridis(v / vmax);
                        root.draw(&Rectangle::new(r, c.filled())).map_err(err)?;
                        let (cw, ch) = (bx1 - bx0, by1 - by0);
                        let size = (ch * 0.42).min(12.0 * s);
                        let text = fmt_fixed(v * self.text_scale.0, self.text_scale.1);
                        if cw >= size * 0.62 * text.chars().count() as f64 && size >= 6.0 * s {
                            let lum = 0.299 * c.0 as f64 + 0.587 * c.1 as f64 + 0.114 * c.2 as f64;
                            let tc = if lum > 140.0 { black } else { WHITE };
                            root.draw(&Text::new(
                                text,
                                ip(0.5 * (bx0 + bx1), 0.5 * (by0 + by1)),
                                text_style(size, tc, HPos::Center, VPos::Center),
                            ))
                            .map_err(err)?;
                        }
                    }
                    None if self
                        .marked
                        .as_ref()
                        .is_some_and(|(m, _)| m.get(i).and_then(|r| r.get(j)) == Some(&true)) =>
                    {
                        root.draw(&Rectangle::new(r, RGBColor(200, 200, 200).filled()))
                            .map_err(err)?;
                        let st = RGBColor(120, 120, 120).stroke_width(s.round().max(1.0) as u32);
                        root.draw(&PathElement::new(vec![r[0], r[1]], st))
                            .map_err(err)?;
                        root.draw(&PathElement::new(
                            vec![(r[0].0, r[1].1), (r[1].0, r[0].1)],
                            st,
                        ))
                        .map_err(err)?;
                    }
                    None => {
                        root.draw(&Rectangle::new(r, grid.stroke_width(1)))
                            .map_err(err)?;
                    }
                }
            }
        }
        // Contours.
        let mut note = None;
        if let Some((field, levels, label)) = &self.contours {
            let xc: Vec<f64> = self
                .x_edges
                .windows(2)
                .map(|e| 0.5 * (e[0] + e[1]))
                .collect();
            let yc: Vec<f64> = self
                .y_edges
                .windows(2)
                .map(|e| 0.5 * (e[0] + e[1]))
                .collect();
            for (k, &lv) in levels.iter().enumerate() {
                let width = (1.0 + k as f64) * s;
                for (a, b) in contour_segments(field, &xc, &yc, lv) {
                    root.draw(&PathElement::new(
                        vec![ip(px(a.0), py(a.1)), ip(px(b.0), py(b.1))],
                        RGBColor(220, 30, 30).stroke_width(width.round().max(1.0) as u32),
                    ))
                    .map_err(err)?;
                }
            }
            note = Some(label.clone());
        }
        // Frame and ticks.
        root.draw(&Rectangle::new(
            [ip(x0, y0), ip(x1, y1)],
            black.stroke_width(s.round() as u32),
        ))
        .map_err(err)?;
        let fs = 13.0 * s;
        let xt = linear_ticks(xa, xb, 10);
        for (x, l) in xt.at.iter().zip(&xt.labels) {
            if *x < xa - 1e-9 || *x > xb + 1e-9 {
                continue;
            }
            root.draw(&PathElement::new(
                vec![ip(px(*x), y1), ip(px(*x), y1 + 5.0 * s)],
                black.stroke_width(s.round() as u32),
            ))
            .map_err(err)?;
            root.draw(&Text::new(
                l.clone(),
                ip(px(*x), y1 + 8.0 * s),
                text_style(fs, black, HPos::Center, VPos::Top),
            ))
            .map_err(err)?;
        }
        let yt = linear_ticks(ya, yb, 8);
        for (y, l) in yt.at.iter().zip(&yt.labels) {
            if *y < ya - 1e-9 || *y > yb + 1e-9 {
                continue;
            }
            root.draw(&PathElement::new(
                vec![ip(x0 - 5.0 * s, py(*y)), ip(x0, py(*y))],
                black.stroke_width(s.round() as u32),
            ))
            .map_err(err)?;
            root.draw(&Text::new(
                l.clone(),
                ip(x0 - 8.0 * s, py(*y)),
                text_style(fs, black, HPos::Right, VPos::Center),
            ))
            .map_err(err)?;
        }
        root.draw(&Text::new(
            self.x_label.clone(),
            ip(0.5 * (x0 + x1), y1 + 30.0 * s),
            text_style(fs * 1.1, black, HPos::Center, VPos::Top),
        ))
        .map_err(err)?;
        root.draw(&Text::new(
            self.y_label.clone(),
            ip(x0, y0 - 8.0 * s),
            text_style(fs * 1.1, black, HPos::Right, VPos::Bottom),
        ))
        .map_err(err)?;
        root.draw(&Text::new(
            self.title.clone(),
            ip(0.5 * (x0 + x1), 12.0 * s),
            text_style(fs * 1.2, black, HPos::Center, VPos::Top),
        ))
        .map_err(err)?;
        if let Some(n) = note {
            root.draw(&Text::new(
                n,
                ip(x0, h - 8.0 * s),
                text_style(fs * 0.95, RGBColor(200, 25, 25), HPos::Left, VPos::Bottom),
            ))
            .map_err(err)?;
        }
        if let Some((_, n)) = &self.marked {
            root.draw(&Text::new(
                n.clone(),
                ip(x1, h - 8.0 * s),
                text_style(fs * 0.95, RGBColor(90, 90, 90), HPos::Right, VPos::Bottom),
            ))
            .map_err(err)?;
        }
        // Colour bar.
        let (cx0, cx1) = (x1 + 24.0 * s, x1 + 44.0 * s);
        let n = 120;
        for k in 0..n {
            let t0 = k as f64 / n as f64;
            let t1 = (k + 1) as f64 / n as f64;
            let (ya_, yb_) = (y1 - t1 * (y1 - y0), y1 - t0 * (y1 - y0));
            root.draw(&Rectangle::new(
                [ip(cx0, ya_), ip(cx1, yb_ + 1.0)],
                viridis(0.5 * (t0 + t1)).filled(),
            ))
            .map_err(err)?;
        }
        root.draw(&Rectangle::new(
            [ip(cx0, y0), ip(cx1, y1)],
            black.stroke_width(s.round() as u32),
        ))
        .map_err(err)?;
        let vt = linear_ticks(0.0, vmax * self.text_scale.0, 6);
        for (v, l) in vt.at.iter().zip(&vt.labels) {
            let t = v / (vmax * self.text_scale.0);
            if !(0.0..=1.0 + 1e-9).contains(&t) {
                continue;
            }
            let y = y1 - t * (y1 - y0);
            root.draw(&PathElement::new(
                vec![ip(cx1, y), ip(cx1 + 5.0 * s, y)],
                black.stroke_width(s.round() as u32),
            ))
            .map_err(err)?;
            root.draw(&Text::new(
                l.clone(),
                ip(cx1 + 8.0 * s, y),
                text_style(fs, black, HPos::Left, VPos::Center),
            ))
            .map_err(err)?;
        }
        root.draw(&Text::new(
            self.value_label.clone(),
            ip(cx0 - 4.0 * s, y0 - 8.0 * s),
            text_style(fs * 1.05, black, HPos::Left, VPos::Bottom),
        ))
        .map_err(err)?;
        Ok(())
    }

    /// The PNG image.
    pub fn to_png(&self) -> Result<Vec<u8>> {
        png_supersampled(self.size, |root, k| self.draw(root, k))
    }

    /// The SVG document.
    pub fn to_svg(&self) -> Result<String> {
        let mut svg = String::new();
        {
            let root = SVGBackend::with_string(&mut svg, self.size).into_drawing_area();
            self.draw(&root, 1.0)?;
            root.present()
                .map_err(|e| anyhow!("rendering SVG: {e:?}"))?;
        }
        Ok(svg)
    }
}

/// The heat map of a sweep's power matrix (kW in the bins) with the occurrence (% of the
/// year) as contours at the 1–2–5 levels between a twentieth of its maximum and its maximum.
pub fn power_matrix(r: &wec_case::sweep::SweepResult, size: (u32, u32)) -> HeatMap {
    let pm = &r.power_matrix;
    // The occurrence of every cell, failed or not.
    let occ: Vec<Vec<f64>> = pm
        .occurrence
        .iter()
        .enumerate()
        .map(|(i, row)| {
            row.iter()
                .enumerate()
                .map(|(j, x)| {
                    let f = pm.failed.get(i).and_then(|r| r.get(j)).copied().flatten();
                    100.0 * (x.unwrap_or(0.0) + f.unwrap_or(0.0))
                })
                .collect()
        })
        .collect();
    let marked: Vec<Vec<bool>> = pm
        .failed
        .iter()
        .map(|row| row.iter().map(|x| x.is_some()).collect())
        .collect();
    let any_failed = marked.iter().flatten().any(|&b| b);
    let max = occ.iter().flatten().fold(0.0f64, |m, &v| m.max(v));
    let mut levels: Vec<f64> = [0.1, 0.2, 0.5, 1.0, 2.0, 5.0, 10.0, 20.0, 50.0]
        .into_iter()
        .filter(|&l| l < max && l >= max / 20.0)
        .collect();
    levels.truncate(4);
    let note = if levels.is_empty() {
        String::new()
    } else {
        format!(
            "red: occurrence contours at {} % of the year",
            levels
                .iter()
                .map(|l| fmt_fixed(*l, if *l < 1.0 { 1 } else { 0 }))
                .collect::<Vec<_>>()
                .join(", ")
        )
    };
    let title = match (&r.meta.title, r.maep_kwh) {
        (Some(t), Some(e)) => format!("{t}: MAEP {} MWh per year", fmt_fixed(e / 1000.0, 0)),
        (Some(t), None) => t.clone(),
        (None, Some(e)) => format!(
            "Power matrix: MAEP {} MWh per year",
            fmt_fixed(e / 1000.0, 0)
        ),
        (None, None) => "Power matrix".into(),
    };
    HeatMap {
        title,
        x_label: "energy period Te (s)".into(),
        y_label: "Hs (m)".into(),
        value_label: "mean power (kW)".into(),
        x_edges: pm.te_edges.clone(),
        y_edges: pm.hs_edges.clone(),
        values: pm.mean_power.clone(),
        text_scale: (1e-3, 0),
        contours: (!levels.is_empty()).then_some((occ, levels, note)),
        marked: any_failed.then(|| {
            (
                marked,
                format!(
                    "grey: runs failed ({} % of the year)",
                    fmt_fixed(100.0 * r.failed_weight, 1)
                ),
            )
        }),
        size,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn contour_of_a_plane_is_a_straight_line() {
        // f = x on a 3 × 3 grid: the level 0.5 crosses every row at x = 0.5.
        let xs = [0.0, 1.0, 2.0];
        let ys = [0.0, 1.0, 2.0];
        let f: Vec<Vec<f64>> = ys.iter().map(|_| xs.to_vec()).collect();
        let seg = contour_segments(&f, &xs, &ys, 0.5);
        assert_eq!(seg.len(), 2);
        for (a, b) in seg {
            assert!((a.0 - 0.5).abs() < 1e-12 && (b.0 - 0.5).abs() < 1e-12);
        }
    }
}
