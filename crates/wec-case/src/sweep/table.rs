//! Tables of sea states: a CSV list (columns named by the user), a scatter diagram binned
//! from a time-series record, or a grid from a case file's `[sweep]` table.
//!
//! Every cell is an irregular sea given by (Hs, Te or Tp, γ) and the spectrum family that
//! turns it into S(ω) ([`CellSpectrum`]); the other period follows from the family
//! (MODEL.md §1):
//!
//! | family | given | the other period |
//! |---|---|---|
//! | Pierson–Moskowitz, the chapter's form in (Hs, Te) | Te | `Tp = 2π Te / (0.8·1052)^{1/4} = 1.16655 Te` |
//! | Bretschneider (Hs, Tp) | Tp | `Te = Γ(5/4)(4/5)^{1/4} Tp = 0.857223 Tp` |
//! | JONSWAP (Hs, Tp, γ), σ = 0.07/0.09 | Tp (or Te) | `Te = 2π m₋₁/m₀` of the spectrum, computed (0.9 Tp near γ = 3.3) |
//!
//! The rule: a Te with no γ is the chapter's Pierson–Moskowitz; a Tp with no γ is
//! Bretschneider; any γ (a column, or a default γ) makes the cell JONSWAP.
//!
//! The CSV reader is a small hand-written one (numeric tables; quoted fields and `#` comment
//! lines understood) so that the case library needs no CSV crate.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};
use wec_waves::spectrum::{energy_period, Jonswap, PM_BETA};
use wec_waves::SpectrumSpec;

use crate::error::CaseError;

type Result<T> = std::result::Result<T, CaseError>;

/// `Tp/Te` of the chapter's Pierson–Moskowitz form: `2π / (0.8·1052)^{1/4}` (= 1.16655).
pub fn pm_tp_over_te() -> f64 {
    std::f64::consts::TAU / (0.8 * PM_BETA).powf(0.25)
}

/// `Te/Tp` of the Bretschneider spectrum: `Γ(5/4)(4/5)^{1/4}` (= 0.857223).
pub fn bretschneider_te_over_tp() -> f64 {
    // Γ(5/4) to double precision.
    0.906_402_477_055_477_f64 * 0.8f64.powf(0.25)
}

/// `Te/Tp` of JONSWAP with peak enhancement `gamma` (σ = 0.07/0.09), computed from the
/// spectrum's moments (it is independent of Hs and Tp).
pub fn jonswap_te_over_tp(gamma: f64) -> Result<f64> {
    let j = Jonswap::with_gamma(1.0, 1.0, gamma)?;
    Ok(energy_period(&j))
}

/// The spectrum family of a cell.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum CellSpectrum {
    /// The chapter's Pierson–Moskowitz form in (Hs, Te).
    PiersonMoskowitz,
    /// Bretschneider in (Hs, Tp).
    Bretschneider,
    /// JONSWAP in (Hs, Tp, γ).
    Jonswap,
}

/// One sea state of a sweep.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Cell {
    /// Position in the table (0-based); the cell's seed derives from it and the case seed.
    pub index: usize,
    /// Significant wave height Hs [m].
    pub hs: f64,
    /// Energy period Te [s] (given, or converted by the family's rule).
    pub te: f64,
    /// Peak period Tp [s] (given, or converted by the family's rule).
    pub tp: f64,
    /// Fraction of the year f (normalised so that the table sums to 1).
    pub weight: f64,
    /// Peak enhancement γ (JONSWAP).
    pub gamma: Option<f64>,
    /// Wave heading [deg] (default: the case's).
    pub heading_deg: Option<f64>,
    /// The spectrum family.
    pub spectrum: CellSpectrum,
    /// The line of the source file the cell came from (for messages).
    pub row: Option<usize>,
}

impl Cell {
    /// A cell from Hs [m] and Te [s]: the chapter's Pierson–Moskowitz without γ, JONSWAP
    /// with `gamma` (Tp from the spectrum's Te/Tp).
    pub fn from_te(index: usize, hs: f64, te: f64, gamma: Option<f64>) -> Result<Self> {
        let (spectrum, tp) = match gamma {
            None => (CellSpectrum::PiersonMoskowitz, te * pm_tp_over_te()),
            Some(g) => (CellSpectrum::Jonswap, te / jonswap_te_over_tp(g)?),
        };
        Ok(Cell {
            index,
            hs,
            te,
            tp,
            weight: 1.0,
            gamma,
            heading_deg: None,
            spectrum,
            row: None,
        })
    }

    /// A cell from Hs [m] and Tp [s]: Bretschneider without γ, JONSWAP with `gamma`.
    pub fn from_tp(index: usize, hs: f64, tp: f64, gamma: Option<f64>) -> Result<Self> {
        let (spectrum, te) = match gamma {
            None => (CellSpectrum::Bretschneider, tp * bretschneider_te_over_tp()),
            Some(g) => (CellSpectrum::Jonswap, tp * jonswap_te_over_tp(g)?),
        };
        Ok(Cell {
            index,
            hs,
            te,
            tp,
            weight: 1.0,
            gamma,
            heading_deg: None,
            spectrum,
            row: None,
        })
    }

    /// The spectrum of the cell, as a case file's `[waves]` would give it.
    pub fn spectrum_spec(&self) -> SpectrumSpec {
        match self.spectrum {
            CellSpectrum::PiersonMoskowitz => SpectrumSpec::PiersonMoskowitz {
                hs: self.hs,
                te: self.te,
            },
            CellSpectrum::Bretschneider => SpectrumSpec::Bretschneider {
                hs: self.hs,
                tp: self.tp,
            },
            CellSpectrum::Jonswap => SpectrumSpec::Jonswap {
                hs: self.hs,
                tp: self.tp,
                gamma: self.gamma.unwrap_or(Jonswap::DEFAULT_GAMMA),
            },
        }
    }

    /// `row N` or `cell N` for messages.
    pub fn label(&self) -> String {
        match self.row {
            Some(r) => format!("row {r}"),
            None => format!("cell {}", self.index),
        }
    }
}

/// Which column holds the period, and whether it is Te or Tp.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum PeriodColumn {
    /// Energy period Te [s].
    Te(String),
    /// Peak period Tp [s].
    Tp(String),
}

/// Column names of a sea-state CSV or a record (`None`: found by the default names,
/// case-insensitive: `hs`/`hm0`/`significant_wave_height*`, `te`/`energy_period*`,
/// `tp`/`peak_period*`, `weight`/`weights`/`probability`/`frequency`/`hours`,
/// `gamma`, `direction`/`mean_wave_direction*`).
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Columns {
    /// Significant wave height [m].
    pub hs: Option<String>,
    /// The period column (Te preferred when both are found by default names).
    pub period: Option<PeriodColumn>,
    /// Weight (fraction of the year) or hours; normalised to sum to 1.
    pub weight: Option<String>,
    /// Peak enhancement γ (JONSWAP).
    pub gamma: Option<String>,
    /// Wave direction [deg] (used as the heading when `use_direction`).
    pub direction: Option<String>,
    /// Use the direction column as the cells' heading.
    pub use_direction: bool,
}

/// Bin edges `lo, lo + step, …, hi` from `a:b:step`.
#[derive(Clone, Debug, PartialEq)]
pub struct Bins {
    /// The edges (ascending, at least two).
    pub edges: Vec<f64>,
}

impl Bins {
    /// Parse `a:b:step` (`a < b`, `step > 0`, `(b − a)/step` a whole number to 1e-9, at most
    /// 10 000 bins); `field` names the flag in errors.
    pub fn parse(field: &str, s: &str) -> Result<Self> {
        let parts: Vec<&str> = s.split(':').collect();
        let bad = |m: &str| CaseError::Invalid(format!("{field} = '{s}': {m}"));
        if parts.len() != 3 {
            return Err(bad("expected a:b:step (e.g. 0:8:0.5)"));
        }
        let v: Vec<f64> = parts
            .iter()
            .map(|p| p.trim().parse::<f64>())
            .collect::<std::result::Result<_, _>>()
            .map_err(|_| bad("a, b and step must be numbers"))?;
        Self::range(field, v[0], v[1], v[2])
    }

    /// Edges from `lo` to `hi` by `step` (see [`Bins::parse`]).
    pub fn range(field: &str, lo: f64, hi: f64, step: f64) -> Result<Self> {
        let bad = |m: String| CaseError::Invalid(format!("{field}: {m}"));
        if !(lo.is_finite() && hi.is_finite() && lo < hi) {
            return Err(bad(format!("from = {lo} must be below to = {hi}")));
        }
        if !(step.is_finite() && step > 0.0) {
            return Err(bad(format!("step = {step} must be > 0")));
        }
        let n = (hi - lo) / step;
        let nr = n.round();
        if (n - nr).abs() > 1e-9 * nr.max(1.0) || nr < 1.0 {
            return Err(bad(format!(
                "({hi} - {lo}) / {step} = {n} is not a whole number of bins"
            )));
        }
        if nr > 10_000.0 {
            return Err(bad(format!("{nr} bins: at most 10000")));
        }
        let n = nr as usize;
        Ok(Bins {
            edges: (0..=n).map(|i| lo + i as f64 * step).collect(),
        })
    }

    /// The centres of the bins.
    pub fn centres(&self) -> Vec<f64> {
        self.edges.windows(2).map(|w| 0.5 * (w[0] + w[1])).collect()
    }

    /// The bin of `x`: `[e_i, e_{i+1})`, the last bin closed; `None` outside.
    pub fn bin(&self, x: f64) -> Option<usize> {
        bin_of(&self.edges, x)
    }
}

/// The bin of `x` among `edges` (`[e_i, e_{i+1})`, the last closed).
pub fn bin_of(edges: &[f64], x: f64) -> Option<usize> {
    let n = edges.len();
    if n < 2 || !(x >= edges[0] && x <= edges[n - 1]) {
        return None;
    }
    Some(edges.partition_point(|&e| e <= x).clamp(1, n - 1) - 1)
}

/// A list of sea states to sweep, with the bin edges of its power matrix if it came binned.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SeaStateTable {
    /// The cells, `cells[i].index == i`.
    pub cells: Vec<Cell>,
    /// Hs bin edges [m] of the power matrix, if the table defines them.
    pub hs_edges: Option<Vec<f64>>,
    /// Te bin edges [s] of the power matrix, if the table defines them.
    pub te_edges: Option<Vec<f64>>,
    /// Where the table came from (one line).
    pub source: String,
    /// Warnings (normalised weights, dropped records, …).
    pub warnings: Vec<String>,
}

/// A parsed CSV: header names and rows of fields with their line numbers.
struct CsvTable {
    header: Vec<String>,
    rows: Vec<(usize, Vec<String>)>,
}

/// Split one CSV line (commas; double-quoted fields with `""` escapes).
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
            (',', false) => out.push(std::mem::take(&mut cur).trim().to_string()),
            _ => cur.push(c),
        }
    }
    out.push(cur.trim().to_string());
    out
}

fn parse_csv(file: &Path, text: &str) -> Result<CsvTable> {
    let err = |line: Option<usize>, message: String| CaseError::Input {
        file: file.to_path_buf(),
        line,
        message,
    };
    let mut lines = text
        .lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l.trim_end_matches('\r')))
        .filter(|(_, l)| !l.trim().is_empty() && !l.trim_start().starts_with('#'));
    let Some((_, head)) = lines.next() else {
        return Err(err(None, "the file is empty (no header line)".into()));
    };
    let header = split_csv_line(head.trim_start_matches('\u{feff}'));
    let mut rows = Vec::new();
    for (n, l) in lines {
        let f = split_csv_line(l);
        if f.len() != header.len() {
            return Err(err(
                Some(n),
                format!(
                    "{} fields, the header has {} ({})",
                    f.len(),
                    header.len(),
                    header.join(",")
                ),
            ));
        }
        rows.push((n, f));
    }
    if rows.is_empty() {
        return Err(err(None, "no data rows after the header".into()));
    }
    Ok(CsvTable { header, rows })
}

impl CsvTable {
    /// The index of the column `name` (exact, then case-insensitive), or of the first column
    /// matching one of the default names.
    fn find(
        &self,
        file: &Path,
        what: &str,
        name: Option<&str>,
        defaults: &[&str],
        prefixes: &[&str],
    ) -> Result<Option<usize>> {
        if let Some(n) = name {
            let i = self
                .header
                .iter()
                .position(|h| h == n)
                .or_else(|| self.header.iter().position(|h| h.eq_ignore_ascii_case(n)));
            return match i {
                Some(i) => Ok(Some(i)),
                None => Err(CaseError::Input {
                    file: file.to_path_buf(),
                    line: None,
                    message: format!(
                        "no column '{n}' for {what}; the columns are: {}",
                        self.header.join(", ")
                    ),
                }),
            };
        }
        let lower: Vec<String> = self.header.iter().map(|h| h.to_ascii_lowercase()).collect();
        Ok(lower
            .iter()
            .position(|h| defaults.contains(&h.as_str()))
            .or_else(|| {
                lower
                    .iter()
                    .position(|h| prefixes.iter().any(|p| h.starts_with(p)))
            }))
    }

    fn number(&self, file: &Path, line: usize, fields: &[String], col: usize) -> Result<f64> {
        let s = &fields[col];
        s.parse::<f64>()
            .ok()
            .filter(|x| x.is_finite())
            .ok_or_else(|| CaseError::Input {
                file: file.to_path_buf(),
                line: Some(line),
                message: format!(
                    "column '{}' = '{s}' is not a finite number",
                    self.header[col]
                ),
            })
    }
}

/// The resolved columns of a table.
struct Resolved {
    hs: usize,
    period: (usize, bool), // (column, is_te)
    weight: Option<usize>,
    gamma: Option<usize>,
    direction: Option<usize>,
}

fn resolve(file: &Path, t: &CsvTable, c: &Columns) -> Result<Resolved> {
    let missing = |what: &str, flag: &str| CaseError::Input {
        file: file.to_path_buf(),
        line: None,
        message: format!(
            "no {what} column: name it with {flag} COL (the columns are: {})",
            t.header.join(", ")
        ),
    };
    let hs = t
        .find(
            file,
            "Hs",
            c.hs.as_deref(),
            &["hs", "hm0", "h_s"],
            &["significant_wave_height"],
        )?
        .ok_or_else(|| missing("significant wave height (Hs)", "--hs"))?;
    let period = match &c.period {
        Some(PeriodColumn::Te(n)) => (t.find(file, "Te", Some(n), &[], &[])?.unwrap_or(0), true),
        Some(PeriodColumn::Tp(n)) => (t.find(file, "Tp", Some(n), &[], &[])?.unwrap_or(0), false),
        None => {
            if let Some(i) = t.find(file, "Te", None, &["te", "t_e"], &["energy_period"])? {
                (i, true)
            } else if let Some(i) = t.find(file, "Tp", None, &["tp", "t_p"], &["peak_period"])? {
                (i, false)
            } else {
                return Err(missing("period (Te or Tp)", "--te or --tp"));
            }
        }
    };
    let weight = t.find(
        file,
        "the weight",
        c.weight.as_deref(),
        &[
            "weight",
            "weights",
            "probability",
            "frequency",
            "hours",
            "occurrence",
        ],
        &[],
    )?;
    let gamma = t.find(file, "gamma", c.gamma.as_deref(), &["gamma"], &[])?;
    let direction = if c.use_direction || c.direction.is_some() {
        t.find(
            file,
            "the direction",
            c.direction.as_deref(),
            &["direction", "dir"],
            &["mean_wave_direction"],
        )?
    } else {
        None
    };
    if c.use_direction && direction.is_none() {
        return Err(missing("direction", "--direction"));
    }
    Ok(Resolved {
        hs,
        period,
        weight,
        gamma,
        direction,
    })
}

/// Normalise weights to sum 1 (a warning when they did not sum to 1 within 1e-6).
fn normalise(file: &Path, cells: &mut [Cell], warnings: &mut Vec<String>) -> Result<()> {
    let sum: f64 = cells.iter().map(|c| c.weight).sum();
    if !(sum > 0.0 && sum.is_finite()) {
        return Err(CaseError::Input {
            file: file.to_path_buf(),
            line: None,
            message: format!("the weights sum to {sum}: they must sum to a positive number"),
        });
    }
    if (sum - 1.0).abs() > 1e-6 {
        warnings.push(format!(
            "{}: the weights sum to {sum}, not 1: normalised to fractions of the year",
            file.display()
        ));
        for c in cells.iter_mut() {
            c.weight /= sum;
        }
    }
    Ok(())
}

/// Hs > 0 and period > 0, naming the row.
fn check_row(file: &Path, line: usize, what: &str, v: f64, col: &str) -> Result<f64> {
    if v > 0.0 && v.is_finite() {
        Ok(v)
    } else {
        Err(CaseError::Input {
            file: file.to_path_buf(),
            line: Some(line),
            message: format!("{what} = {v} (column '{col}') must be > 0"),
        })
    }
}

impl SeaStateTable {
    /// A list of sea states from CSV text (`file` names errors): one cell a row, the columns
    /// chosen by `columns`; `gamma` (if given) makes rows without a γ column JONSWAP.
    /// Errors name the file and line: a missing column, a value that is not a number,
    /// Hs ≤ 0, a period ≤ 0, a negative weight. Weights not summing to 1 are normalised
    /// with a warning; without a weight column every row weighs the same.
    pub fn from_csv_text(
        file: &Path,
        text: &str,
        columns: &Columns,
        gamma: Option<f64>,
    ) -> Result<Self> {
        let t = parse_csv(file, text)?;
        let r = resolve(file, &t, columns)?;
        let mut cells = Vec::with_capacity(t.rows.len());
        for (line, f) in &t.rows {
            let line = *line;
            let hs = check_row(
                file,
                line,
                "Hs",
                t.number(file, line, f, r.hs)?,
                &t.header[r.hs],
            )?;
            let (pc, is_te) = r.period;
            let per = check_row(
                file,
                line,
                if is_te { "Te" } else { "Tp" },
                t.number(file, line, f, pc)?,
                &t.header[pc],
            )?;
            let g = match r.gamma {
                Some(gc) => Some(t.number(file, line, f, gc)?),
                None => gamma,
            };
            let at = |e: CaseError| CaseError::Input {
                file: file.to_path_buf(),
                line: Some(line),
                message: e.to_string(),
            };
            let mut cell = if is_te {
                Cell::from_te(cells.len(), hs, per, g).map_err(at)?
            } else {
                Cell::from_tp(cells.len(), hs, per, g).map_err(at)?
            };
            if let Some(wc) = r.weight {
                let w = t.number(file, line, f, wc)?;
                if w < 0.0 {
                    return Err(CaseError::Input {
                        file: file.to_path_buf(),
                        line: Some(line),
                        message: format!("weight = {w} (column '{}') must be >= 0", t.header[wc]),
                    });
                }
                cell.weight = w;
            }
            if let Some(dc) = r.direction {
                cell.heading_deg = Some(t.number(file, line, f, dc)?);
            }
            cell.row = Some(line);
            cells.push(cell);
        }
        let mut warnings = Vec::new();
        if r.weight.is_none() {
            let w = 1.0 / cells.len() as f64;
            for c in &mut cells {
                c.weight = w;
            }
            warnings.push(format!(
                "{}: no weight column: every sea state weighs 1/{}",
                file.display(),
                cells.len()
            ));
        }
        normalise(file, &mut cells, &mut warnings)?;
        Ok(SeaStateTable {
            source: format!(
                "{} ({} sea states, Hs from '{}', {} from '{}'{})",
                file.display(),
                cells.len(),
                t.header[r.hs],
                if r.period.1 { "Te" } else { "Tp" },
                t.header[r.period.0],
                r.weight
                    .map(|w| format!(", weight from '{}'", t.header[w]))
                    .unwrap_or_default()
            ),
            cells,
            hs_edges: None,
            te_edges: None,
            warnings,
        })
    }

    /// As [`SeaStateTable::from_csv_text`], reading `path` (bounded, as every input).
    pub fn from_csv_path(path: &Path, columns: &Columns, gamma: Option<f64>) -> Result<Self> {
        let text = read(path)?;
        Self::from_csv_text(path, &text, columns, gamma)
    }

    /// A scatter diagram binned from a time-series record (one sea state a row: Hs and Te
    /// or Tp, e.g. an hourly hindcast): the occurrence of each (Hs, Te) bin counted and
    /// normalised, one cell at each bin centre that has records (cells at (Hs, Te) centres:
    /// the chapter's Pierson–Moskowitz, or JONSWAP with `gamma`). A record Tp is converted
    /// to Te by the family's rule (Bretschneider 0.857223 Tp, or JONSWAP's ratio with
    /// `gamma`). Records outside the bins are dropped with a warning; a record with Hs ≤ 0
    /// or a period ≤ 0 is an error naming its line; no record in any bin is an error.
    pub fn from_record_text(
        file: &Path,
        text: &str,
        columns: &Columns,
        hs_bins: &Bins,
        te_bins: &Bins,
        gamma: Option<f64>,
    ) -> Result<Self> {
        let t = parse_csv(file, text)?;
        let r = resolve(file, &t, columns)?;
        let ratio = match gamma {
            None => bretschneider_te_over_tp(),
            Some(g) => jonswap_te_over_tp(g)?,
        };
        let nh = hs_bins.edges.len() - 1;
        let nt = te_bins.edges.len() - 1;
        let mut count = vec![vec![0.0f64; nt]; nh];
        let mut dropped = 0usize;
        let mut total = 0.0;
        for (line, f) in &t.rows {
            let line = *line;
            let hs = check_row(
                file,
                line,
                "Hs",
                t.number(file, line, f, r.hs)?,
                &t.header[r.hs],
            )?;
            let (pc, is_te) = r.period;
            let per = check_row(
                file,
                line,
                if is_te { "Te" } else { "Tp" },
                t.number(file, line, f, pc)?,
                &t.header[pc],
            )?;
            let te = if is_te { per } else { per * ratio };
            let w = match r.weight {
                Some(wc) => {
                    let w = t.number(file, line, f, wc)?;
                    if w < 0.0 {
                        return Err(CaseError::Input {
                            file: file.to_path_buf(),
                            line: Some(line),
                            message: format!("weight = {w} must be >= 0"),
                        });
                    }
                    w
                }
                None => 1.0,
            };
            match (hs_bins.bin(hs), te_bins.bin(te)) {
                (Some(i), Some(j)) => {
                    count[i][j] += w;
                    total += w;
                }
                _ => dropped += 1,
            }
        }
        if total <= 0.0 {
            return Err(CaseError::Input {
                file: file.to_path_buf(),
                line: None,
                message: format!(
                    "no record falls in the bins (Hs {} to {} m, Te {} to {} s): every bin is empty",
                    hs_bins.edges[0],
                    hs_bins.edges[nh],
                    te_bins.edges[0],
                    te_bins.edges[nt]
                ),
            });
        }
        let mut warnings = Vec::new();
        if dropped > 0 {
            warnings.push(format!(
                "{}: {dropped} of {} records lie outside the bins (Hs {} to {} m, Te {} to {} s) and were dropped",
                file.display(),
                t.rows.len(),
                hs_bins.edges[0],
                hs_bins.edges[nh],
                te_bins.edges[0],
                te_bins.edges[nt]
            ));
        }
        let (hc, tc) = (hs_bins.centres(), te_bins.centres());
        let mut cells = Vec::new();
        for i in 0..nh {
            for j in 0..nt {
                if count[i][j] > 0.0 {
                    let mut c = Cell::from_te(cells.len(), hc[i], tc[j], gamma)?;
                    c.weight = count[i][j] / total;
                    cells.push(c);
                }
            }
        }
        Ok(SeaStateTable {
            source: format!(
                "{} binned: {} records, {} occupied of {}x{} bins (Hs {}:{} m, Te {}:{} s{})",
                file.display(),
                t.rows.len() - dropped,
                cells.len(),
                nh,
                nt,
                hs_bins.edges[0],
                hs_bins.edges[nh],
                te_bins.edges[0],
                te_bins.edges[nt],
                if r.period.1 {
                    String::new()
                } else {
                    format!(", Te = {ratio:.6} Tp from '{}'", t.header[r.period.0])
                }
            ),
            cells,
            hs_edges: Some(hs_bins.edges.clone()),
            te_edges: Some(te_bins.edges.clone()),
            warnings,
        })
    }

    /// As [`SeaStateTable::from_record_text`], reading `path`.
    pub fn from_record_path(
        path: &Path,
        columns: &Columns,
        hs_bins: &Bins,
        te_bins: &Bins,
        gamma: Option<f64>,
    ) -> Result<Self> {
        let text = read(path)?;
        Self::from_record_text(path, &text, columns, hs_bins, te_bins, gamma)
    }

    /// A grid: the Cartesian product `hs × periods` (Hs rows, periods fastest), or the
    /// zipped lists, equal weights unless `weights` (zip only) are given; `te` tells whether
    /// the periods are Te or Tp.
    pub fn grid(
        hs: &[f64],
        periods: &[f64],
        te: bool,
        zip: bool,
        weights: Option<&[f64]>,
        gamma: Option<f64>,
    ) -> Result<Self> {
        let pairs: Vec<(f64, f64)> = if zip {
            if hs.len() != periods.len() {
                return Err(CaseError::Invalid(format!(
                    "[sweep] combine = \"zip\": hs has {} values, the periods {}",
                    hs.len(),
                    periods.len()
                )));
            }
            hs.iter().copied().zip(periods.iter().copied()).collect()
        } else {
            hs.iter()
                .flat_map(|&h| periods.iter().map(move |&t| (h, t)))
                .collect()
        };
        if pairs.is_empty() {
            return Err(CaseError::Invalid("[sweep]: no sea states".into()));
        }
        let mut cells = Vec::with_capacity(pairs.len());
        for (i, (h, t)) in pairs.into_iter().enumerate() {
            let h = wec_waves::range::positive("[sweep] hs", h)?;
            let t = wec_waves::range::positive(if te { "[sweep] te" } else { "[sweep] tp" }, t)?;
            let mut c = if te {
                Cell::from_te(i, h, t, gamma)?
            } else {
                Cell::from_tp(i, h, t, gamma)?
            };
            c.weight = 1.0;
            cells.push(c);
        }
        let mut warnings = Vec::new();
        match weights {
            Some(w) => {
                if !zip || w.len() != cells.len() {
                    return Err(CaseError::Invalid(format!(
                        "[sweep] weight: {} values for {} sea states (weights need combine = \"zip\")",
                        w.len(),
                        cells.len()
                    )));
                }
                for (c, &x) in cells.iter_mut().zip(w) {
                    c.weight = wec_waves::range::non_negative("[sweep] weight", x)?;
                }
                normalise(Path::new("[sweep]"), &mut cells, &mut warnings)?;
            }
            None => {
                let w = 1.0 / cells.len() as f64;
                for c in &mut cells {
                    c.weight = w;
                }
            }
        }
        Ok(SeaStateTable {
            source: format!("grid of {} sea states", cells.len()),
            cells,
            hs_edges: None,
            te_edges: None,
            warnings,
        })
    }

    /// The `[sweep]` table of a case file's text, if it has one (see `docs/case-file.md`):
    /// `hs` and `te` or `tp` as lists or `{ from, to, step }` ranges, `combine = "product"`
    /// (default) or `"zip"`, optional `weight` (zip), `gamma`, and the sweep settings
    /// `width` [m], `rated_power` [W], `optimize`, `seeds`. Errors name the file and the
    /// line of `[sweep]`.
    pub fn from_case_text(path: &Path, text: &str) -> Result<Option<(Self, CaseSweep)>> {
        #[derive(Deserialize)]
        #[serde(untagged)]
        enum Values {
            List(Vec<f64>),
            Range { from: f64, to: f64, step: f64 },
        }
        #[derive(Deserialize)]
        #[serde(deny_unknown_fields)]
        struct SweepToml {
            hs: Option<Values>,
            te: Option<Values>,
            tp: Option<Values>,
            combine: Option<String>,
            weight: Option<Vec<f64>>,
            gamma: Option<f64>,
            width: Option<f64>,
            rated_power: Option<f64>,
            optimize: Option<String>,
            seeds: Option<usize>,
        }
        #[derive(Deserialize)]
        struct Outer {
            sweep: Option<toml::Value>,
        }
        let line = text
            .lines()
            .position(|l| l.trim_start().starts_with("[sweep]"))
            .map(|i| i + 1);
        let err = |m: String| CaseError::Input {
            file: path.to_path_buf(),
            line,
            message: format!("[sweep]: {m}"),
        };
        let outer: Outer = toml::from_str(text).map_err(|e| CaseError::Input {
            file: path.to_path_buf(),
            line: None,
            message: e.message().trim().to_string(),
        })?;
        let Some(v) = outer.sweep else {
            return Ok(None);
        };
        let s: SweepToml = v
            .try_into()
            .map_err(|e: toml::de::Error| err(e.message().trim().to_string()))?;
        let values = |name: &str, v: &Values| -> Result<Vec<f64>> {
            match v {
                Values::List(x) => Ok(x.clone()),
                Values::Range { from, to, step } => {
                    // Inclusive of `to` (as MCR's vectors), a whole number of steps.
                    Bins::range(&format!("[sweep] {name}"), *from, *to, *step)
                        .map(|b| b.edges)
                        .map_err(|e| err(e.to_string()))
                }
            }
        };
        let Some(hs) = &s.hs else {
            return Err(err(
                "hs is required (a list or { from, to, step }) [m]".into()
            ));
        };
        let hs = values("hs", hs)?;
        let (periods, te) = match (&s.te, &s.tp) {
            (Some(t), None) => (values("te", t)?, true),
            (None, Some(t)) => (values("tp", t)?, false),
            _ => return Err(err("give exactly one of te or tp [s]".into())),
        };
        let zip = match s.combine.as_deref() {
            None | Some("product") => false,
            Some("zip") => true,
            Some(o) => return Err(err(format!("combine = '{o}' is not one of product, zip"))),
        };
        let table = Self::grid(&hs, &periods, te, zip, s.weight.as_deref(), s.gamma)
            .map_err(|e| err(e.to_string()))?;
        let optimize = s
            .optimize
            .as_deref()
            .map(super::Optimize::parse)
            .transpose()
            .map_err(|e| err(e.to_string()))?;
        if let Some(w) = s.width {
            wec_waves::range::positive("width", w).map_err(|e| err(e.to_string()))?;
        }
        if let Some(w) = s.rated_power {
            wec_waves::range::positive("rated_power", w).map_err(|e| err(e.to_string()))?;
        }
        if let Some(n) = s.seeds {
            wec_waves::range::count_at_least("seeds", n, 1).map_err(|e| err(e.to_string()))?;
        }
        let mut table = table;
        table.source = format!("{} [sweep]: {}", path.display(), table.source);
        Ok(Some((
            table,
            CaseSweep {
                width: s.width,
                rated_power: s.rated_power,
                optimize,
                seeds: s.seeds,
            },
        )))
    }
}

/// The sweep settings a case file's `[sweep]` table may give (command-line flags override).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct CaseSweep {
    /// Device width for the capture-length ratio [m].
    pub width: Option<f64>,
    /// Rated power for the capacity factor [W].
    pub rated_power: Option<f64>,
    /// Per-cell optimisation.
    pub optimize: Option<super::Optimize>,
    /// Seeds per cell (time domain).
    pub seeds: Option<usize>,
}

fn read(path: &Path) -> Result<String> {
    wec_waves::files::read_text(path).map_err(|e| CaseError::Input {
        file: PathBuf::from(path),
        line: None,
        message: format!("cannot read: {e}"),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn period_conversions_are_the_spectra_s_own() {
        use wec_waves::spectrum::{peak_period, Bretschneider, PiersonMoskowitz};
        let pm = PiersonMoskowitz::new(2.0, 8.0).unwrap();
        assert!((peak_period(&pm) / 8.0 - pm_tp_over_te()).abs() < 1e-8);
        let b = Bretschneider::new(2.0, 10.0).unwrap();
        assert!((energy_period(&b) / 10.0 - bretschneider_te_over_tp()).abs() < 1e-9);
        let r = jonswap_te_over_tp(3.3).unwrap();
        assert!(r > 0.88 && r < 0.91, "{r}");
    }

    #[test]
    fn bins_and_csv() {
        let b = Bins::parse("--hs-bins", "0:2:0.5").unwrap();
        assert_eq!(b.edges, vec![0.0, 0.5, 1.0, 1.5, 2.0]);
        assert_eq!(b.bin(0.5), Some(1));
        assert_eq!(b.bin(2.0), Some(3));
        assert_eq!(b.bin(2.1), None);
        assert!(Bins::parse("x", "0:1:0.3").is_err());
        assert_eq!(split_csv_line("a,\"b,c\", d"), vec!["a", "b,c", "d"]);
    }
}
