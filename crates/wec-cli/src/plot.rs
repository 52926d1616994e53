//! Line plots rendered to PNG and SVG with an embedded font (no system font library), and the
//! CSV of the data behind them.

use std::fmt::Write as _;
use std::path::Path;

use anyhow::{anyhow, Result};
use plotters::coord::Shift;
use plotters::prelude::*;

/// The embedded DejaVu Sans (Bitstream Vera licence, see `assets/DejaVuSans-LICENSE.txt`).
static FONT: &[u8] = include_bytes!("../assets/DejaVuSans.ttf");

/// Register the embedded font under the family name used by every plot (idempotent).
fn ensure_font() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        // The bytes are a valid TTF shipped with the crate; failure would be a build defect.
        let _ = plotters::style::register_font("sans-serif", FontStyle::Normal, FONT);
    });
}

/// How a series is drawn.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Stroke {
    /// Continuous line.
    Solid,
    /// Dashed line.
    Dashed,
    /// Markers only.
    Points,
}

/// One curve: label, data and drawing style.
#[derive(Clone, Debug)]
pub struct Series {
    /// Legend text (empty: no legend entry).
    pub label: String,
    /// Abscissae.
    pub x: Vec<f64>,
    /// Ordinates (same length as `x`).
    pub y: Vec<f64>,
    /// Drawing style.
    pub stroke: Stroke,
    /// Palette index (colour); `None` picks by position.
    pub colour: Option<usize>,
}

impl Series {
    /// A solid line.
    pub fn line(label: impl Into<String>, x: Vec<f64>, y: Vec<f64>) -> Self {
        Series {
            label: label.into(),
            x,
            y,
            stroke: Stroke::Solid,
            colour: None,
        }
    }

    /// Change the stroke.
    pub fn with_stroke(mut self, stroke: Stroke) -> Self {
        self.stroke = stroke;
        self
    }

    /// Fix the colour by palette index.
    pub fn with_colour(mut self, c: usize) -> Self {
        self.colour = Some(c);
        self
    }
}

/// Where the legend goes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Legend {
    /// Upper right corner.
    UpperRight,
    /// Upper left corner.
    UpperLeft,
    /// Lower right corner.
    LowerRight,
    /// No legend.
    None,
}

/// A 2-D line chart.
#[derive(Clone, Debug)]
pub struct LinePlot {
    /// Caption above the chart (empty for none).
    pub title: String,
    /// Horizontal axis label.
    pub x_label: String,
    /// Vertical axis label.
    pub y_label: String,
    /// Fixed horizontal range; `None` fits the data.
    pub x_range: Option<(f64, f64)>,
    /// Fixed vertical range; `None` fits the data with a margin.
    pub y_range: Option<(f64, f64)>,
    /// The curves.
    pub series: Vec<Series>,
    /// Legend position.
    pub legend: Legend,
}

impl LinePlot {
    /// An empty plot with labels.
    pub fn new(title: &str, x_label: &str, y_label: &str) -> Self {
        LinePlot {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            x_range: None,
            y_range: None,
            series: Vec::new(),
            legend: Legend::UpperRight,
        }
    }

    fn ranges(&self) -> ((f64, f64), (f64, f64)) {
        let finite = |v: &f64| v.is_finite();
        let xs = self
            .series
            .iter()
            .flat_map(|s| s.x.iter().copied().filter(finite));
        let ys = self
            .series
            .iter()
            .flat_map(|s| s.y.iter().copied().filter(finite));
        let span = |it: &mut dyn Iterator<Item = f64>| {
            let (lo, hi) = it.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
                (a.min(v), b.max(v))
            });
            if lo.is_finite() && hi.is_finite() {
                if hi > lo {
                    (lo, hi)
                } else {
                    (lo - 0.5 * lo.abs().max(1.0), hi + 0.5 * hi.abs().max(1.0))
                }
            } else {
                (0.0, 1.0)
            }
        };
        let x = self.x_range.unwrap_or_else(|| span(&mut xs.into_iter()));
        let y = self.y_range.unwrap_or_else(|| {
            let (lo, hi) = span(&mut ys.into_iter());
            let m = 0.05 * (hi - lo);
            (lo - m, hi + m)
        });
        (x, y)
    }

    /// Draw into a drawing area of any backend.
    pub fn draw<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>) -> Result<()> {
        ensure_font();
        let ((x0, x1), (y0, y1)) = self.ranges();
        let err = |e: DrawingAreaErrorKind<DB::ErrorType>| anyhow!("plot rendering failed: {e:?}");
        let mut builder = ChartBuilder::on(area);
        builder
            .margin(12)
            .x_label_area_size(48)
            .y_label_area_size(72);
        if !self.title.is_empty() {
            builder.caption(&self.title, ("sans-serif", 20));
        }
        let mut chart = builder.build_cartesian_2d(x0..x1, y0..y1).map_err(err)?;
        chart
            .configure_mesh()
            .disable_mesh()
            .x_desc(&self.x_label)
            .y_desc(&self.y_label)
            .axis_desc_style(("sans-serif", 18))
            .label_style(("sans-serif", 14))
            .draw()
            .map_err(err)?;
        for (i, s) in self.series.iter().enumerate() {
            let colour = palette(s.colour.unwrap_or(i));
            let pts: Vec<(f64, f64)> =
                s.x.iter()
                    .zip(&s.y)
                    .filter(|(x, y)| x.is_finite() && y.is_finite())
                    .map(|(&x, &y)| (x, y))
                    .collect();
            let style = ShapeStyle::from(&colour).stroke_width(2);
            let anno = match s.stroke {
                Stroke::Solid => chart
                    .draw_series(LineSeries::new(pts, style))
                    .map_err(err)?,
                Stroke::Dashed => chart
                    .draw_series(DashedLineSeries::new(pts, 8, 5, style))
                    .map_err(err)?,
                Stroke::Points => chart
                    .draw_series(pts.into_iter().map(|p| Circle::new(p, 3, style.filled())))
                    .map_err(err)?,
            };
            if !s.label.is_empty() {
                anno.label(s.label.clone())
                    .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 24, y)], style));
            }
        }
        let pos = match self.legend {
            Legend::UpperRight => Some(SeriesLabelPosition::UpperRight),
            Legend::UpperLeft => Some(SeriesLabelPosition::UpperLeft),
            Legend::LowerRight => Some(SeriesLabelPosition::LowerRight),
            Legend::None => None,
        };
        if let Some(pos) = pos {
            if self.series.iter().any(|s| !s.label.is_empty()) {
                chart
                    .configure_series_labels()
                    .position(pos)
                    .label_font(("sans-serif", 15))
                    .background_style(WHITE.mix(0.85))
                    .border_style(BLACK)
                    .draw()
                    .map_err(err)?;
            }
        }
        Ok(())
    }

    /// The data behind the plot as CSV: one block of columns per series
    /// (`<label> <x label>`, `<label> <y label>`), rows padded with empty cells.
    pub fn to_csv(&self) -> String {
        let mut out = String::new();
        let names: Vec<String> = self
            .series
            .iter()
            .enumerate()
            .flat_map(|(i, s)| {
                let l = if s.label.is_empty() {
                    format!("series{}", i + 1)
                } else {
                    s.label.clone()
                };
                [
                    csv_field(&format!("{l}: {}", self.x_label)),
                    csv_field(&format!("{l}: {}", self.y_label)),
                ]
            })
            .collect();
        let _ = writeln!(out, "{}", names.join(","));
        let rows = self.series.iter().map(|s| s.x.len()).max().unwrap_or(0);
        for r in 0..rows {
            let cells: Vec<String> = self
                .series
                .iter()
                .flat_map(|s| match (s.x.get(r), s.y.get(r)) {
                    (Some(x), Some(y)) => [format!("{x}"), format!("{y}")],
                    _ => [String::new(), String::new()],
                })
                .collect();
            let _ = writeln!(out, "{}", cells.join(","));
        }
        out
    }
}

fn csv_field(s: &str) -> String {
    if s.contains([',', '"', '\n']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

/// A colour-blind-safe palette (Okabe–Ito), cycled.
pub fn palette(i: usize) -> RGBColor {
    const P: [RGBColor; 8] = [
        RGBColor(0, 0, 0),
        RGBColor(0, 114, 178),
        RGBColor(213, 94, 0),
        RGBColor(0, 158, 115),
        RGBColor(204, 121, 167),
        RGBColor(230, 159, 0),
        RGBColor(86, 180, 233),
        RGBColor(120, 120, 120),
    ];
    P[i % P.len()]
}

/// A figure: one or more plots stacked vertically, saved as `<stem>.png`, `<stem>.svg` and
/// `<stem>.csv` (one CSV per panel, `<stem>_<k>.csv`, when there are several panels).
#[derive(Clone, Debug)]
pub struct FigureOutput {
    /// File stem, e.g. `fig3_08`.
    pub stem: String,
    /// Panels, top to bottom.
    pub panels: Vec<LinePlot>,
    /// Pixel size (width, height).
    pub size: (u32, u32),
}

impl FigureOutput {
    /// A single-panel figure of the default size.
    pub fn single(stem: &str, plot: LinePlot) -> Self {
        FigureOutput {
            stem: stem.into(),
            panels: vec![plot],
            size: (900, 640),
        }
    }

    /// Render PNG, SVG and CSV files into `dir` (which must exist).
    pub fn write_into(&self, dir: &Path) -> Result<Vec<String>> {
        let mut files = Vec::new();
        let png = dir.join(format!("{}.png", self.stem));
        {
            let root = BitMapBackend::new(&png, self.size).into_drawing_area();
            self.draw_panels(&root)?;
            root.present()
                .map_err(|e| anyhow!("writing {}: {e:?}", png.display()))?;
        }
        files.push(format!("{}.png", self.stem));
        let mut svg = String::new();
        {
            let root = SVGBackend::with_string(&mut svg, self.size).into_drawing_area();
            self.draw_panels(&root)?;
            root.present()
                .map_err(|e| anyhow!("rendering SVG: {e:?}"))?;
        }
        std::fs::write(dir.join(format!("{}.svg", self.stem)), svg)?;
        files.push(format!("{}.svg", self.stem));
        if self.panels.len() == 1 {
            std::fs::write(
                dir.join(format!("{}.csv", self.stem)),
                self.panels[0].to_csv(),
            )?;
            files.push(format!("{}.csv", self.stem));
        } else {
            for (k, p) in self.panels.iter().enumerate() {
                let name = format!("{}_{}.csv", self.stem, k + 1);
                std::fs::write(dir.join(&name), p.to_csv())?;
                files.push(name);
            }
        }
        Ok(files)
    }

    fn draw_panels<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<()> {
        root.fill(&WHITE)
            .map_err(|e| anyhow!("plot rendering failed: {e:?}"))?;
        let areas = root.split_evenly((self.panels.len().max(1), 1));
        for (p, a) in self.panels.iter().zip(areas.iter()) {
            p.draw(a)?;
        }
        Ok(())
    }
}
