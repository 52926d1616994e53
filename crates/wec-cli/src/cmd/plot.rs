//! `wec plot FILE --out IMAGE`: a picture of any file the tool writes.
//!
//! - a time-series CSV (`wec time --out`, `wec run` with `csv`): one panel per kind — wave
//!   elevation, motions, velocities, forces, powers, gas pressures, temperatures — against t;
//!   rotations and translations on two axes;
//! - hydrodynamic data in any format `wec_hydro::formats` reads (HydroData JSON from
//!   `wec bem`, WAMIT `.out`/`.1`/prefix, NEMOH, AQWA `.AH1`, Capytaine `.nc`): A(ω) with A(∞) marked, B(ω), |Γ(ω)| and the
//!   phase of Γ at the heading nearest 0, and the memory function g(t) (3.51), per DOF;
//!   `--rao` adds the frequency-domain response |X|/A and power per A² of one DOF with a
//!   linear damper (MODEL.md §2);
//! - any other CSV with an x column first and one column per series (e.g. the CSVs that
//!   `wec figures` writes beside each figure): one panel.
//!
//! A sweep / power matrix heat map is not there yet: the tool has no sweep output to plot.
//!
//! The image is PNG or SVG by the extension of `--out`; it is computed in full before
//! anything is written, then written atomically; an existing file is replaced only when it
//! is itself an image of that type (never the input, a directory or a device).

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use anyhow::{bail, Context, Result};
use clap::Args;
use serde_json::json;
use wec_hydro::dof::dof_label;
use wec_hydro::HydroData;

use crate::plot::{colour, Axis, FigureOutput, LinePlot, RefLine, Series, Stroke};
use crate::report::Report;
use crate::util::{non_negative, write_atomic};

/// Arguments of `wec plot`.
#[derive(Args, Debug)]
pub struct PlotArgs {
    /// The file to plot: a time-series CSV, any CSV with the x column first, hydrodynamic
    /// data (HydroData `.json`, WAMIT `.out`/`.1`/prefix, NEMOH, AQWA `.AH1`, Capytaine `.nc`),
    /// or a sweep result (`wec sweep --out FILE.json`: the power-matrix heat map).
    pub file: PathBuf,
    /// Output image: `.png` or `.svg`.
    #[arg(long)]
    pub out: PathBuf,
    /// Only these series: CSV column names or DOF labels (comma-separated; a name matches
    /// when it contains the text given).
    #[arg(long, value_delimiter = ',')]
    pub only: Vec<String>,
    /// Hydrodynamic data: add the response amplitude |X|/A and the power per A² of the first
    /// selected DOF with a linear damper (see `--damping`).
    #[arg(long)]
    pub rao: bool,
    /// Damping C [N·s/m] of the damper for `--rao`; default: the optimal C at each ω
    /// (C = |Z_s|, MODEL.md §2).
    #[arg(long, allow_hyphen_values = true)]
    pub damping: Option<f64>,
    /// Image width in pixels (400–4000).
    #[arg(long, default_value_t = 1000)]
    pub width: u32,
}

/// What kind of image the output is.
#[derive(Clone, Copy, Debug, PartialEq)]
enum ImageKind {
    Png,
    Svg,
}

fn image_kind(out: &Path) -> Result<ImageKind> {
    match out
        .extension()
        .and_then(|e| e.to_str())
        .map(|e| e.to_ascii_lowercase())
        .as_deref()
    {
        Some("png") => Ok(ImageKind::Png),
        Some("svg") => Ok(ImageKind::Svg),
        _ => bail!(
            "--out {}: the image type is chosen by the extension, expected .png or .svg",
            out.display()
        ),
    }
}

/// Refuse outputs that would clobber something that is not an image of this kind.
fn check_output(out: &Path, input: &Path, kind: ImageKind) -> Result<()> {
    if let (Ok(a), Ok(b)) = (out.canonicalize(), input.canonicalize()) {
        if a == b {
            bail!("--out {} is the input file", out.display());
        }
    }
    let Ok(meta) = std::fs::symlink_metadata(out) else {
        return Ok(());
    };
    if !meta.is_file() {
        bail!(
            "--out {}: exists and is not a regular file (a directory, link or device is never replaced)",
            out.display()
        );
    }
    let head = std::fs::read(out).unwrap_or_default();
    let is_image = match kind {
        ImageKind::Png => head.starts_with(b"\x89PNG\r\n\x1a\n"),
        ImageKind::Svg => {
            let text = String::from_utf8_lossy(&head[..head.len().min(512)]).to_string();
            text.trim_start().starts_with("<svg") || text.trim_start().starts_with("<?xml")
        }
    };
    if !is_image {
        bail!(
            "--out {}: exists and is not a {} image; refusing to replace it",
            out.display(),
            if kind == ImageKind::Png { "PNG" } else { "SVG" }
        );
    }
    Ok(())
}

/// Run `wec plot`.
pub fn run(a: &PlotArgs) -> Result<Report> {
    let kind = image_kind(&a.out)?;
    if !(400..=4000).contains(&a.width) {
        bail!(
            "--width = {} is out of range: expected an integer in [400, 4000]",
            a.width
        );
    }
    if let Some(c) = a.damping {
        non_negative("--damping", c)?;
    }
    check_output(&a.out, &a.file, kind)?;
    let ext = a
        .file
        .extension()
        .and_then(|e| e.to_str())
        .map(|e| e.to_ascii_lowercase())
        .unwrap_or_default();
    if ext == "json" {
        if let Some(r) = read_sweep(&a.file) {
            return sweep_heat_map(&r, a, kind);
        }
    }
    let mut notes = Vec::new();
    let (figure, what) = match ext.as_str() {
        "csv" => {
            if !a.file.is_file() {
                bail!("{}: no such file", a.file.display());
            }
            let text = std::fs::read_to_string(&a.file)
                .with_context(|| format!("reading {}", a.file.display()))?;
            let table = parse_csv(&text).with_context(|| format!("{}", a.file.display()))?;
            if table.names.first().map(String::as_str) == Some("time_s") {
                (time_series(&table, a)?, "time series")
            } else {
                (generic_csv(&table, a)?, "table")
            }
        }
        _ => {
            let (hydro, n) = read_hydro(&a.file)?;
            notes = n;
            (hydro_figure(&hydro, a)?, "hydrodynamic data")
        }
    };
    let n_series: usize = figure.panels.iter().map(|p| p.series.len()).sum();
    let bytes = match kind {
        ImageKind::Png => figure.to_png()?,
        ImageKind::Svg => figure.to_svg()?.into_bytes(),
    };
    write_atomic(&a.out, &bytes)?;
    let panels: Vec<String> = figure.panels.iter().map(|p| p.y_label.clone()).collect();
    let mut report = Report::new(
        json!({
            "input": a.file.display().to_string(),
            "kind": what,
            "out": a.out.display().to_string(),
            "panels": panels,
            "series": n_series,
            "bytes": bytes.len(),
            "size": [figure.size.0, figure.size.1],
        }),
        format!(
            "{} ({what}): {} panels, {n_series} series → {} ({} bytes)\n",
            a.file.display(),
            figure.panels.len(),
            a.out.display(),
            bytes.len()
        ),
    );
    for n in notes {
        report.warn(n);
    }
    Ok(report)
}

/// A sweep result, if `path` is one (JSON with `meta`, `cells` and `power_matrix`).
fn read_sweep(path: &std::path::Path) -> Option<wec_case::sweep::SweepResult> {
    let text = wec_waves::files::read_text(path).ok()?;
    if !text.contains("\"power_matrix\"") {
        return None;
    }
    let r: wec_case::sweep::SweepResult = serde_json::from_str(&text).ok()?;
    // The aggregates from the cells, by this version's rules.
    Some(wec_case::sweep::SweepResult::assemble(r.meta, r.cells))
}

/// `wec plot SWEEP.json`: the power matrix as a heat map with occurrence contours.
fn sweep_heat_map(
    r: &wec_case::sweep::SweepResult,
    a: &PlotArgs,
    kind: ImageKind,
) -> Result<Report> {
    let h = (a.width as f64 * 0.7).round() as u32;
    let map = crate::heatmap::power_matrix(r, (a.width, h));
    let bytes = match kind {
        ImageKind::Png => map.to_png()?,
        ImageKind::Svg => map.to_svg()?.into_bytes(),
    };
    write_atomic(&a.out, &bytes)?;
    Ok(Report::new(
        json!({
            "input": a.file.display().to_string(),
            "kind": "sweep power matrix",
            "out": a.out.display().to_string(),
            "bytes": bytes.len(),
            "size": [a.width, h],
            "rows": map.y_edges.len() - 1,
            "columns": map.x_edges.len() - 1,
        }),
        format!(
            "{} (sweep power matrix, {} x {} bins) → {} ({} bytes)\n",
            a.file.display(),
            map.y_edges.len() - 1,
            map.x_edges.len() - 1,
            a.out.display(),
            bytes.len()
        ),
    ))
}

/// A numeric table read from a CSV.
struct Table {
    names: Vec<String>,
    /// Columns; empty or non-numeric cells are NaN.
    columns: Vec<Vec<f64>>,
}

/// Split one CSV line into fields (RFC 4180 quoting).
fn split_csv_line(line: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut cur = String::new();
    let mut quoted = false;
    let mut chars = line.chars().peekable();
    while let Some(c) = chars.next() {
        match (c, quoted) {
            ('"', true) if chars.peek() == Some(&'"') => {
                cur.push('"');
                chars.next();
            }
            ('"', _) => quoted = !quoted,
            (',', false) => out.push(std::mem::take(&mut cur)),
            _ => cur.push(c),
        }
    }
    out.push(cur);
    out
}

fn parse_csv(text: &str) -> Result<Table> {
    let mut lines = text.lines().filter(|l| !l.trim().is_empty());
    let Some(header) = lines.next() else {
        bail!("the file is empty");
    };
    let names: Vec<String> = split_csv_line(header)
        .into_iter()
        .map(|s| s.trim().to_string())
        .collect();
    if names.len() < 2 {
        bail!("a CSV to plot needs a header with at least two columns (x and one series)");
    }
    let mut columns = vec![Vec::new(); names.len()];
    for (k, line) in lines.enumerate() {
        let cells = split_csv_line(line);
        if cells.len() != names.len() {
            bail!(
                "line {}: {} fields, the header has {}",
                k + 2,
                cells.len(),
                names.len()
            );
        }
        for (c, cell) in columns.iter_mut().zip(&cells) {
            let t = cell.trim();
            c.push(if t.is_empty() {
                f64::NAN
            } else {
                t.parse::<f64>()
                    .map_err(|_| anyhow::anyhow!("line {}: '{t}' is not a number", k + 2))?
            });
        }
    }
    if columns[0].is_empty() {
        bail!("no data rows below the header");
    }
    Ok(Table { names, columns })
}

fn selected(name: &str, only: &[String]) -> bool {
    only.is_empty() || only.iter().any(|o| name.contains(o.as_str()))
}

/// The kind of a time-series column, from its unit suffix (`TimeSeries::column_names`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
enum Kind {
    Elevation,
    Motion,
    Velocity,
    Acceleration,
    Force,
    Power,
    Pressure,
    Temperature,
    Other,
}

impl Kind {
    fn title(self) -> &'static str {
        match self {
            Kind::Elevation => "wave elevation",
            Kind::Motion => "motions",
            Kind::Velocity => "velocities",
            Kind::Acceleration => "accelerations",
            Kind::Force => "forces",
            Kind::Power => "powers",
            Kind::Pressure => "gas pressures",
            Kind::Temperature => "gas temperatures",
            Kind::Other => "other",
        }
    }
}

/// Column name → (kind, quantity, unit, is rotational); `None` for bookkeeping columns
/// (integrals, energies, the held flag) which are plotted only when asked for by `--only`.
fn classify(name: &str) -> (Option<Kind>, String, &'static str, bool) {
    const UNITS: [(&str, &str, bool); 16] = [
        ("_rad_per_s2", "rad/s²", true),
        ("_m_per_s2", "m/s²", false),
        ("_rad_per_s", "rad/s", true),
        ("_m_per_s", "m/s", false),
        ("_m3_s", "m³/s", false),
        ("_m3", "m³", false),
        ("_W2s", "W²·s", false),
        ("_Pa_s", "Pa·s", false),
        ("_K_s", "K·s", false),
        ("_rad", "rad", true),
        ("_Nm", "N·m", true),
        ("_bar", "bar", false),
        ("_Pa", "Pa", false),
        ("_m", "m", false),
        ("_N", "N", false),
        ("_W", "W", false),
    ];
    let extra: [(&str, &str, bool); 2] = [("_J", "J", false), ("_K", "K", false)];
    for (suffix, unit, rot) in UNITS.iter().chain(extra.iter()) {
        if let Some(q) = name.strip_suffix(suffix) {
            let quantity = q.replace('_', " ");
            let kind = if name.contains("integral") || name.contains("energy") {
                None
            } else if name.contains("elevation") || name.starts_with("eta") {
                Some(Kind::Elevation)
            } else {
                match *unit {
                    "m" | "rad" => Some(Kind::Motion),
                    "m/s" | "rad/s" => Some(Kind::Velocity),
                    "m/s²" | "rad/s²" => Some(Kind::Acceleration),
                    "N" | "N·m" => Some(Kind::Force),
                    "W" => Some(Kind::Power),
                    "bar" => Some(Kind::Pressure),
                    "K" => Some(Kind::Temperature),
                    _ => None,
                }
            };
            return (kind, quantity, unit, *rot);
        }
    }
    (None, name.replace('_', " "), "", false)
}

/// The colour of a time-series column: one per quantity where the figures have one.
fn column_colour(name: &str, k: usize) -> usize {
    if name.contains("elevation") {
        colour::P2
    } else if name.contains("velocity") {
        colour::VELOCITY
    } else if name.contains("excitation") {
        colour::EXCITATION
    } else if name.starts_with("p1") || name.starts_with("t1") {
        colour::P1
    } else if name.starts_with("p2") || name.starts_with("t2") {
        colour::P2
    } else if name.starts_with("machine_power") {
        colour::MACHINE_POWER
    } else {
        colour::family(k)
    }
}

/// The panels of a time-series CSV: one per kind of column, against t (long series are
/// reduced to their per-pixel extremes by the plot layer).
fn time_series(t: &Table, a: &PlotArgs) -> Result<FigureOutput> {
    let time = &t.columns[0];
    let mut panels: BTreeMap<Kind, Vec<usize>> = BTreeMap::new();
    for (i, name) in t.names.iter().enumerate().skip(1) {
        let (kind, _, _, _) = classify(name);
        // Without --only: what a reader wants first (no accelerations, no bookkeeping).
        let kind = match kind {
            Some(k) if a.only.is_empty() && k == Kind::Acceleration => continue,
            Some(k) => k,
            None if !a.only.is_empty() => Kind::Other,
            None => continue,
        };
        // Gas pressures are written in bar (outputs) and Pa (states): keep the bar ones.
        if name.ends_with("_Pa") && t.names.iter().any(|n| n == &name.replace("_Pa", "_bar")) {
            continue;
        }
        if selected(name, &a.only) {
            panels.entry(kind).or_default().push(i);
        }
    }
    if panels.is_empty() {
        bail!(
            "--only {}: no column matches; columns: {}",
            a.only.join(","),
            t.names[1..].join(", ")
        );
    }
    // Gas pressures and temperatures differ tenfold between accumulators: one panel each,
    // so that neither is a flat line on the other's scale.
    let mut groups: Vec<(Kind, Vec<usize>)> = Vec::new();
    for (kind, cols) in panels {
        if matches!(kind, Kind::Pressure | Kind::Temperature) {
            groups.extend(cols.into_iter().map(|c| (kind, vec![c])));
        } else {
            groups.push((kind, cols));
        }
    }
    let mut plots = Vec::new();
    for (kind, cols) in &groups {
        let units: Vec<(&'static str, bool)> = cols
            .iter()
            .map(|&i| {
                let (_, _, u, r) = classify(&t.names[i]);
                (u, r)
            })
            .collect();
        let left_unit = units
            .iter()
            .find(|u| !u.1)
            .or(units.first())
            .map(|u| u.0)
            .unwrap_or("");
        let title = if plots.is_empty() {
            a.file.display().to_string()
        } else {
            String::new()
        };
        // A panel of its own is named by its quantity ("p1 (bar)").
        let y_label = if cols.len() == 1 && matches!(kind, Kind::Pressure | Kind::Temperature) {
            format!("{} ({left_unit})", classify(&t.names[cols[0]]).1)
        } else {
            format!("{} ({left_unit})", kind.title())
        };
        let mut p = LinePlot::new(&title, "t (s)", &y_label);
        let mut used: Vec<usize> = Vec::new();
        for (k, &i) in cols.iter().enumerate() {
            let (_, q, u, _) = classify(&t.names[i]);
            // The quantity's colour, unless taken in this panel: then the next free one.
            let mut c = column_colour(&t.names[i], k);
            while used.contains(&c) {
                c = colour::family(c + 1);
            }
            used.push(c);
            let mut s = Series::line(q.clone(), time.clone(), t.columns[i].clone())
                .with_colour(c)
                .with_column(t.names[i].clone());
            if u != left_unit {
                s = s.on_right();
                p.y2_label = format!("{} ({u})", kind.title());
            }
            p.series.push(s);
        }
        plots.push(p);
    }
    let n = plots.len() as u32;
    Ok(FigureOutput {
        stem: "plot".into(),
        panels: plots,
        size: (a.width, (a.width * 3 / 10).max(260) * n + 40),
    })
}

fn generic_csv(t: &Table, a: &PlotArgs) -> Result<FigureOutput> {
    let mut p = LinePlot::new("", &t.names[0], "");
    let cols: Vec<usize> = (1..t.names.len())
        .filter(|&i| selected(&t.names[i], &a.only))
        .collect();
    if cols.is_empty() {
        bail!(
            "--only {}: no column matches; columns: {}",
            a.only.join(","),
            t.names[1..].join(", ")
        );
    }
    if cols.len() == 1 {
        p.y_label = t.names[cols[0]].clone();
    }
    for (k, &i) in cols.iter().enumerate() {
        p.series.push(
            Series::line(
                t.names[i].clone(),
                t.columns[0].clone(),
                t.columns[i].clone(),
            )
            .with_colour(colour::family(k)),
        );
    }
    Ok(FigureOutput {
        stem: "plot".into(),
        panels: vec![p],
        size: (a.width, a.width * 2 / 3),
    })
}

/// Read hydrodynamic data in any format `wec_hydro::formats` knows, with its import checks
/// run but never refusing (a plot is how one looks at doubtful data): their warnings and
/// refusals are returned for the report.
fn read_hydro(path: &Path) -> Result<(HydroData, Vec<String>)> {
    let opts = wec_hydro::formats::ReadOptions {
        force: true,
        ..Default::default()
    };
    let (data, report) = wec_hydro::formats::read_checked(path, &opts)?;
    let mut notes = report.warnings;
    notes.extend(
        report
            .refusals
            .into_iter()
            .map(|r| format!("{r} (plotted anyway)")),
    );
    Ok((data, notes))
}

/// Units of A, B and Γ for a DOF pair: `(A, B, Γ)`.
fn pair_units(rot_i: bool, rot_j: bool) -> (&'static str, &'static str, &'static str) {
    match (rot_i, rot_j) {
        (false, false) => ("kg", "kg/s", "N/m"),
        (true, true) => ("kg·m²", "kg·m²/s", "N·m/m"),
        _ => ("kg·m", "kg·m/s", "N·m/m"),
    }
}

fn hydro_figure(h: &HydroData, a: &PlotArgs) -> Result<FigureOutput> {
    if h.omega.is_empty() {
        bail!("the hydrodynamic data have no frequencies");
    }
    let labels: Vec<String> = h.dofs.iter().map(|d| dof_label(&h.bodies, *d)).collect();
    // Pairs to draw: the diagonal of the selected DOFs with any non-zero data, and with
    // --only also the couplings among them ("float_heave,spar_heave" gives 3 pairs).
    let active = |i: usize| {
        h.added_mass.iter().any(|m| m[(i, i)] != 0.0)
            || h.radiation_damping.iter().any(|m| m[(i, i)] != 0.0)
    };
    let dofs: Vec<usize> = (0..h.n())
        .filter(|&i| active(i) && selected(&labels[i], &a.only))
        .collect();
    if dofs.is_empty() {
        bail!(
            "--only {}: no DOF with data matches; DOFs: {}",
            a.only.join(","),
            labels.join(", ")
        );
    }
    const MAX_DOFS: usize = 8;
    if dofs.len() > MAX_DOFS && a.only.is_empty() {
        bail!(
            "{} DOFs with data ({}): choose up to {MAX_DOFS} with --only",
            dofs.len(),
            labels.join(", ")
        );
    }
    let mut pairs: Vec<(usize, usize)> = dofs.iter().map(|&i| (i, i)).collect();
    if !a.only.is_empty() {
        for (x, &i) in dofs.iter().enumerate() {
            for &j in &dofs[x + 1..] {
                if h.added_mass.iter().any(|m| m[(i, j)] != 0.0) {
                    pairs.push((i, j));
                }
            }
        }
    }
    let rot = |i: usize| h.dofs[i].mode.is_rotation();
    let name = |i: usize, j: usize| {
        if i == j {
            labels[i].replace('_', " ")
        } else {
            format!(
                "{}–{}",
                labels[i].replace('_', " "),
                labels[j].replace('_', " ")
            )
        }
    };
    // Translational pairs on the left axis, rotational (other units) on the right.
    let left_is = |i: usize, j: usize| !rot(i) && !rot(j);
    let any_left = pairs.iter().any(|&(i, j)| left_is(i, j));
    let on_left = |i: usize, j: usize| left_is(i, j) || !any_left;
    let mixed = pairs.iter().any(|&(i, j)| !on_left(i, j));
    let right_units = pairs
        .iter()
        .find(|&&(i, j)| !on_left(i, j))
        .map(|&(i, j)| pair_units(rot(i), rot(j)));
    let left_units = pairs
        .iter()
        .find(|&&(i, j)| on_left(i, j))
        .map(|&(i, j)| pair_units(rot(i), rot(j)))
        .unwrap_or(("kg", "kg/s", "N/m"));
    let w = &h.omega;
    let x_label = "ω (rad/s)";
    let mut pa = LinePlot::new(
        &format!("{}: {}", a.file.display(), h.source),
        x_label,
        &format!("added mass A ({})", left_units.0),
    );
    let mut pb = LinePlot::new(
        "",
        x_label,
        &format!("radiation damping B ({})", left_units.1),
    );
    if mixed {
        pa.y2_label = format!("A ({})", right_units.map(|u| u.0).unwrap_or(""));
        pb.y2_label = format!("B ({})", right_units.map(|u| u.1).unwrap_or(""));
    }
    for (k, &(i, j)) in pairs.iter().enumerate() {
        let c = colour::family(k);
        let stroke = if i == j {
            Stroke::Solid
        } else {
            Stroke::Dashed
        };
        let side = |s: Series| if on_left(i, j) { s } else { s.on_right() };
        pa.series.push(side(
            Series::line(
                name(i, j),
                w.clone(),
                h.added_mass.iter().map(|m| m[(i, j)]).collect(),
            )
            .with_colour(c)
            .with_stroke(stroke),
        ));
        pb.series.push(side(
            Series::line(
                name(i, j),
                w.clone(),
                h.radiation_damping.iter().map(|m| m[(i, j)]).collect(),
            )
            .with_colour(c)
            .with_stroke(stroke),
        ));
        if let Some(ainf) = &h.added_mass_infinite {
            pa.ref_lines.push(RefLine {
                label: format!("A(∞) {}", name(i, j)),
                y: ainf[(i, j)],
                axis: if on_left(i, j) {
                    Axis::Left
                } else {
                    Axis::Right
                },
                colour: c,
                stroke: Stroke::Dotted,
            });
        }
    }
    let mut panels = vec![pa, pb];
    if !h.headings.is_empty() && !h.excitation.is_empty() {
        let hd = h.nearest_heading(0.0);
        let beta = h.headings[hd].to_degrees();
        let mut pg = LinePlot::new(
            &format!(
                "excitation at heading β = {}°",
                crate::plot::fmt_fixed(beta, 0)
            ),
            x_label,
            &format!("|Γ| ({})", left_units.2),
        );
        if mixed {
            pg.y2_label = format!("|Γ| ({})", right_units.map(|u| u.2).unwrap_or(""));
        }
        let mut pp = LinePlot::new("", x_label, "phase of Γ (°)");
        for (k, &i) in dofs.iter().enumerate() {
            let c = colour::family(k);
            let g: Vec<_> = h.excitation[hd].iter().map(|v| v[i]).collect();
            let s = Series::line(name(i, i), w.clone(), g.iter().map(|z| z.norm()).collect())
                .with_colour(c);
            pg.series.push(if on_left(i, i) { s } else { s.on_right() });
            // The phase wraps at ±180°: break the line there instead of drawing the jump.
            let mut px = Vec::new();
            let mut py: Vec<f64> = Vec::new();
            for (&wk, z) in w.iter().zip(&g) {
                let ph = z.arg().to_degrees();
                if py.last().is_some_and(|l| (ph - l).abs() > 180.0) {
                    px.push(wk);
                    py.push(f64::NAN);
                }
                px.push(wk);
                py.push(ph);
            }
            pp.series
                .push(Series::line(name(i, i), px, py).with_colour(c));
        }
        pp.y_range = Some((-180.0, 180.0));
        panels.push(pg);
        panels.push(pp);
    }
    // The memory function of the diagonal pairs (3.51), when the data allow it.
    if let Ok(m) = wec_time::MemoryFunctions::compute(h, &wec_time::MemoryOptions::default()) {
        let times = m.times();
        let step = (times.len() / 2000).max(1);
        let t: Vec<f64> = times.iter().copied().step_by(step).collect();
        let mut pk = LinePlot::new(
            "memory function g(t) = (2/π) ∫ B(ω) cos ωt dω (3.51)",
            "t (s)",
            &format!("g ({}²)", left_units.1),
        );
        if mixed {
            pk.y2_label = format!("g ({}²)", right_units.map(|u| u.1).unwrap_or(""));
        }
        // Up to a few decay times (|g| < 1 % of its maximum), not the whole horizon.
        let decay = m.diagnostics().decay_time;
        if decay.is_finite() && decay > 0.0 {
            pk.x_range = Some((0.0, (4.0 * decay).min(m.horizon())));
        }
        for (k, &(i, j)) in pairs.iter().enumerate() {
            if !m.active_pairs().contains(&(i.min(j), i.max(j))) {
                continue;
            }
            let g: Vec<f64> = m.samples(i, j).into_iter().step_by(step).collect();
            let s = Series::line(name(i, j), t.clone(), g)
                .with_colour(colour::family(k))
                .with_stroke(if i == j {
                    Stroke::Solid
                } else {
                    Stroke::Dashed
                });
            pk.series.push(if on_left(i, j) { s } else { s.on_right() });
        }
        if !pk.series.is_empty() {
            panels.push(pk);
        }
    }
    if a.rao {
        panels.extend(rao_panels(h, dofs[0], a.damping)?);
    }
    let n = panels.len() as u32;
    Ok(FigureOutput {
        stem: "plot".into(),
        panels,
        size: (a.width, (a.width * 3 / 10).max(260) * n + 40),
    })
}

/// |X|/A and P/A² of DOF `dof` alone (the others held) with a linear damper, against ω.
fn rao_panels(h: &HydroData, dof: usize, damping: Option<f64>) -> Result<Vec<LinePlot>> {
    let one = h.select_dofs(|d| d == h.dofs[dof]);
    let label = dof_label(&h.bodies, h.dofs[dof]).replace('_', " ");
    let mut xs = Vec::new();
    let mut ps = Vec::new();
    let mut bound = Vec::new();
    for &w in &h.omega {
        let mut dev = wec_freq::Device::single(&one, 0.0, 0.0);
        dev.ptos[0].damping = match damping {
            Some(c) => c,
            None => dev.optimal_damping(w, 0)?,
        };
        let r = dev.respond(w, 1.0)?;
        xs.push(r.displacement[0].norm());
        ps.push(r.power / 1e3);
        bound.push(dev.power_max(w, 1.0)?.map(|p| p / 1e3).unwrap_or(f64::NAN));
    }
    let how = match damping {
        Some(c) => format!("damper C = {} N·s/m", crate::plot::fmt_fixed(c, 0)),
        None => "optimal damper C(ω)".to_string(),
    };
    let mut px = LinePlot::new(
        &format!("{label} alone with a linear {how} (MODEL.md §2)"),
        "ω (rad/s)",
        "|X|/A",
    );
    px.series.push(
        Series::line(format!("|X|/A {label}"), h.omega.clone(), xs)
            .with_colour(colour::DISPLACEMENT),
    );
    let mut pp = LinePlot::new("", "ω (rad/s)", "P/A² (kW/m²)");
    pp.series.push(
        Series::line(format!("P/A² {label}"), h.omega.clone(), ps).with_colour(colour::POWER),
    );
    pp.series.push(
        Series::line("Pₘₐₓ/A² = |Γ|²/(8B) (3.37)", h.omega.clone(), bound)
            .with_colour(colour::REFERENCE)
            .with_stroke(Stroke::Dashed),
    );
    Ok(vec![px, pp])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn csv_lines_split_with_quotes() {
        assert_eq!(
            split_csv_line("a,\"b, c\",\"d \"\"e\"\"\""),
            vec!["a", "b, c", "d \"e\""]
        );
    }

    #[test]
    fn columns_are_classified_by_their_units() {
        assert_eq!(classify("heave_m").0, Some(Kind::Motion));
        assert_eq!(classify("pitch_rad").0, Some(Kind::Motion));
        assert!(classify("pitch_rad").3);
        assert_eq!(classify("heave_velocity_m_per_s").0, Some(Kind::Velocity));
        assert_eq!(classify("heave_velocity_m_per_s").2, "m/s");
        assert_eq!(
            classify("heave_acceleration_m_per_s2").0,
            Some(Kind::Acceleration)
        );
        assert_eq!(classify("heave_pto_force_N").0, Some(Kind::Force));
        assert_eq!(classify("pto_power_W").0, Some(Kind::Power));
        assert_eq!(classify("p1_bar").0, Some(Kind::Pressure));
        assert_eq!(classify("t1_K").0, Some(Kind::Temperature));
        assert_eq!(classify("wave_elevation_m").0, Some(Kind::Elevation));
        assert_eq!(classify("absorbed_energy_J").0, None);
        assert_eq!(classify("p1_integral_Pa_s").0, None);
        assert_eq!(classify("held").0, None);
    }
}
