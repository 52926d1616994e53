//! `wec sweep CASE.toml`: a case over a table of sea states (a CSV list, a binned record or
//! the case's `[sweep]` grid) into a power matrix, capture lengths and the MAEP; `--shard
//! K/N` runs a slice, `wec sweep merge PARTS… --out FILE` combines slices bit-identically
//! (`wec_case::sweep`). The command parses and formats; the physics is the library's.

use std::io::{IsTerminal, Write};
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::time::Instant;

use anyhow::{bail, Context, Result};
use clap::{Args, Subcommand};
use serde_json::json;
use wec_case::sweep::{
    merge, Bins, Columns, Optimize, PeriodColumn, SeaStateTable, Shard, Sweep, SweepOptions,
    SweepResult,
};
use wec_case::Domain;

use crate::cmd::run::DomainArg;
use crate::report::Report;

/// Arguments of `wec sweep`.
#[derive(Args, Debug)]
#[command(args_conflicts_with_subcommands = true, subcommand_negates_reqs = true)]
pub struct SweepArgs {
    /// `merge PARTS… --out FILE`: combine the results of shards.
    #[command(subcommand)]
    pub merge: Option<SweepCommand>,
    /// The case file (TOML; docs/case-file.md); its `[sweep]` table is the grid when neither
    /// --sea-states nor --record is given.
    #[arg(required = true)]
    pub case: Option<PathBuf>,
    /// A CSV of sea states, one a row (columns named by --hs, --te/--tp, --weight, --gamma).
    #[arg(long, value_name = "FILE", conflicts_with = "record")]
    pub sea_states: Option<PathBuf>,
    /// A time-series record (e.g. an hourly hindcast) to bin into a scatter diagram with
    /// --hs-bins and --te-bins.
    #[arg(long, value_name = "FILE")]
    pub record: Option<PathBuf>,
    /// The Hs column (default: hs, hm0 or significant_wave_height*).
    #[arg(long, value_name = "COL")]
    pub hs: Option<String>,
    /// The energy-period column Te (default: te or energy_period*).
    #[arg(long, value_name = "COL", conflicts_with = "tp")]
    pub te: Option<String>,
    /// The peak-period column Tp (default: tp or peak_period*, when there is no Te column).
    #[arg(long, value_name = "COL")]
    pub tp: Option<String>,
    /// The weight column (fraction of the year, or hours; normalised to 1).
    #[arg(long, value_name = "COL")]
    pub weight: Option<String>,
    /// A γ column (JONSWAP per row).
    #[arg(long, value_name = "COL")]
    pub gamma_column: Option<String>,
    /// JONSWAP with this γ for every cell (default: Pierson–Moskowitz for Te, Bretschneider
    /// for Tp).
    #[arg(long)]
    pub gamma: Option<f64>,
    /// Hs bin edges a:b:step [m] (the power matrix's rows; needed with --record).
    #[arg(long, value_name = "A:B:STEP")]
    pub hs_bins: Option<String>,
    /// Te bin edges a:b:step [s] (the power matrix's columns; needed with --record).
    #[arg(long, value_name = "A:B:STEP")]
    pub te_bins: Option<String>,
    /// Optimise per cell: damping, damping,stiffness, control-g or force.
    #[arg(long, value_name = "WHAT")]
    pub optimize: Option<String>,
    /// Bounds LO:HI of the optimised parameter (G [s/kg] or Φ [N]).
    #[arg(long, value_name = "LO:HI")]
    pub bounds: Option<String>,
    /// Override the case's domain.
    #[arg(long, value_enum)]
    pub domain: Option<DomainArg>,
    /// Device width for the capture-length ratio [m].
    #[arg(long)]
    pub width: Option<f64>,
    /// Rated power for the capacity factor and the clipped MAEP [W].
    #[arg(long, value_name = "W")]
    pub rated_power: Option<f64>,
    /// Seeds per cell (time domain: the spread of the mean power over seeds).
    #[arg(long)]
    pub seeds: Option<usize>,
    /// Run slice K of N (cells with index % N = K − 1); write it with --out and combine the
    /// slices with `wec sweep merge`.
    #[arg(long, value_name = "K/N")]
    pub shard: Option<String>,
    /// Skip the cells already in --out (of the same sweep) and checkpoint --out as cells finish.
    #[arg(long, requires = "out")]
    pub resume: bool,
    /// Write the result (JSON; what merge, --resume and `wec plot` read).
    #[arg(long, value_name = "FILE")]
    pub out: Option<PathBuf>,
    /// Write one CSV row per cell.
    #[arg(long, value_name = "FILE")]
    pub csv: Option<PathBuf>,
    /// Worker threads (default: all cores; or RAYON_NUM_THREADS).
    #[arg(long)]
    pub threads: Option<usize>,
    /// No progress bar.
    #[arg(long)]
    pub quiet: bool,
    /// Count failed cells (e.g. a hydraulic circuit over its pressure limit) as 0 W in the
    /// MAEP instead of withholding it.
    #[arg(long)]
    pub failed_as_zero: bool,
}

/// `wec sweep merge`.
#[derive(Subcommand, Debug)]
pub enum SweepCommand {
    /// Combine shard results (of one sweep) into the result of a single run.
    Merge(MergeArgs),
}

/// Arguments of `wec sweep merge`.
#[derive(Args, Debug)]
pub struct MergeArgs {
    /// The parts (JSON files of `wec sweep --shard K/N --out`).
    #[arg(required = true)]
    pub parts: Vec<PathBuf>,
    /// The merged result.
    #[arg(long, value_name = "FILE")]
    pub out: PathBuf,
    /// Also write one CSV row per cell.
    #[arg(long, value_name = "FILE")]
    pub csv: Option<PathBuf>,
}

/// Run `wec sweep`.
pub fn run(a: &SweepArgs) -> Result<Report> {
    if let Some(SweepCommand::Merge(m)) = &a.merge {
        return run_merge(m);
    }
    let Some(case_path) = &a.case else {
        bail!("give the case file: wec sweep CASE.toml …");
    };
    let text = wec_waves::files::read_text(case_path)
        .with_context(|| format!("reading {}", case_path.display()))?;
    let mut case = wec_case::file::parse(case_path, &text)?;
    match (a.domain, &case.domain) {
        (Some(DomainArg::Frequency), _) => {
            case.domain = Domain::Frequency;
            case.check()?;
        }
        (Some(DomainArg::Time), Domain::Frequency) => bail!(
            "--domain time: {} has no time-domain settings ([analysis] domain = \"time\", duration, dt)",
            case_path.display()
        ),
        _ => {}
    }
    let columns = Columns {
        hs: a.hs.clone(),
        period: match (&a.te, &a.tp) {
            (Some(t), _) => Some(PeriodColumn::Te(t.clone())),
            (None, Some(t)) => Some(PeriodColumn::Tp(t.clone())),
            _ => None,
        },
        weight: a.weight.clone(),
        gamma: a.gamma_column.clone(),
        ..Default::default()
    };
    if let Some(g) = a.gamma {
        wec_waves::range::in_range("--gamma", g, 1.0, 50.0)?;
    }
    let hs_bins = a
        .hs_bins
        .as_deref()
        .map(|s| Bins::parse("--hs-bins", s))
        .transpose()?;
    let te_bins = a
        .te_bins
        .as_deref()
        .map(|s| Bins::parse("--te-bins", s))
        .transpose()?;
    let from_case = SeaStateTable::from_case_text(case_path, &text)?;
    let mut table = match (&a.sea_states, &a.record) {
        (Some(f), None) => SeaStateTable::from_csv_path(f, &columns, a.gamma)?,
        (None, Some(f)) => {
            let (Some(h), Some(t)) = (&hs_bins, &te_bins) else {
                bail!("--record needs --hs-bins a:b:step and --te-bins a:b:step");
            };
            SeaStateTable::from_record_path(f, &columns, h, t, a.gamma)?
        }
        (None, None) => match &from_case {
            Some((t, _)) => t.clone(),
            None => bail!(
                "no sea states: give --sea-states FILE.csv, --record FILE.csv with --hs-bins and --te-bins, or a [sweep] table in {}",
                case_path.display()
            ),
        },
        (Some(_), Some(_)) => unreachable!("clap: conflicts"),
    };
    if a.record.is_none() {
        if let Some(h) = &hs_bins {
            table.hs_edges = Some(h.edges.clone());
        }
        if let Some(t) = &te_bins {
            table.te_edges = Some(t.edges.clone());
        }
    }
    let cs = from_case.map(|(_, s)| s).unwrap_or_default();
    let options = SweepOptions {
        optimize: match &a.optimize {
            Some(s) => Some(Optimize::parse(s)?),
            None => cs.optimize,
        },
        bounds: a.bounds.as_deref().map(parse_bounds).transpose()?,
        width: a.width.or(cs.width),
        rated_power: a.rated_power.or(cs.rated_power),
        seeds: a.seeds.or(cs.seeds).unwrap_or(1),
        failed_as_zero: a.failed_as_zero,
        ..Default::default()
    };
    let shard = a.shard.as_deref().map(Shard::parse).transpose()?;
    let pool = {
        let mut b = rayon::ThreadPoolBuilder::new();
        if let Some(n) = a.threads {
            wec_waves::range::count_at_least("--threads", n, 1)?;
            b = b.num_threads(n);
        }
        b.build().context("starting the worker threads")?
    };
    let sweep = Sweep::new(&case, &options)?;
    let meta = sweep.meta(&table, shard);
    // Everything the run needs is checked before a cell runs or a file is written.
    sweep.check(&table)?;
    let mut done = Vec::new();
    if a.resume {
        let out = a.out.as_ref().expect("clap: requires");
        if out.exists() {
            let old = read_result(out)?;
            if old.meta.digest != meta.digest {
                bail!(
                    "--resume: {} is the result of another sweep (digest {}, this one {}): a different case, options or table",
                    out.display(),
                    old.meta.digest,
                    meta.digest
                );
            }
            done = old
                .cells
                .into_iter()
                .filter(|c| c.error.is_none() && shard.is_none_or(|s| s.contains(c.index)))
                .collect();
        }
    }
    let todo = table
        .cells
        .iter()
        .filter(|c| shard.is_none_or(|s| s.contains(c.index)))
        .count()
        - done.len();
    let progress = Progress::new(todo, !a.quiet && std::io::stderr().is_terminal());
    let checkpoint = a.resume.then(|| Checkpoint {
        path: a.out.clone().expect("clap: requires"),
        meta: meta.clone(),
        cells: Mutex::new((done.clone(), Instant::now())),
    });
    let on_done = |r: &wec_case::sweep::CellResult| {
        progress.tick();
        if let Some(c) = &checkpoint {
            c.add(r);
        }
    };
    let started = Instant::now();
    let result = pool.install(|| sweep.run(&table, shard, done, Some(&on_done)))?;
    progress.finish();
    let elapsed = started.elapsed().as_secs_f64();
    write_outputs(&result, a.out.as_deref(), a.csv.as_deref())?;
    let mut r = report(&result);
    r.text.push_str(&format!(
        "  {todo} cells run in {elapsed:.2} s on {} threads\n",
        pool.current_num_threads()
    ));
    Ok(r)
}

fn parse_bounds(s: &str) -> Result<[f64; 2]> {
    let bad = || anyhow::anyhow!("--bounds '{s}': expected LO:HI with 0 < LO < HI");
    let (a, b) = s.split_once(':').ok_or_else(bad)?;
    let lo: f64 = a.trim().parse().map_err(|_| bad())?;
    let hi: f64 = b.trim().parse().map_err(|_| bad())?;
    if !(lo > 0.0 && hi > lo && hi.is_finite()) {
        return Err(bad());
    }
    Ok([lo, hi])
}

/// Read a sweep result (a file of `--out`).
fn read_result(path: &Path) -> Result<SweepResult> {
    let text =
        wec_waves::files::read_text(path).with_context(|| format!("reading {}", path.display()))?;
    serde_json::from_str(&text).with_context(|| {
        format!(
            "{}: not a result of wec sweep --out (JSON with meta, cells, power_matrix)",
            path.display()
        )
    })
}

fn run_merge(m: &MergeArgs) -> Result<Report> {
    let parts = m
        .parts
        .iter()
        .map(|p| read_result(p))
        .collect::<Result<Vec<_>>>()?;
    let merged = merge(parts)?;
    write_outputs(&merged, Some(&m.out), m.csv.as_deref())?;
    let mut r = report(&merged);
    if !merged.complete {
        r.warn(format!(
            "the parts hold {} of the {} cells: the merged result is incomplete (no MAEP); run the missing shards",
            merged.cells.len(),
            merged.meta.n_cells
        ));
    }
    Ok(r)
}

/// Write the JSON result and the per-cell CSV (each by the output policy: atomic, never
/// clobbering a device).
fn write_outputs(r: &SweepResult, out: Option<&Path>, csv: Option<&Path>) -> Result<()> {
    // Both are formatted before either is written.
    let json = out.map(|_| serde_json::to_vec_pretty(r)).transpose()?;
    let table = csv.map(|_| cells_csv(r));
    if let (Some(p), Some(b)) = (out, json) {
        crate::util::write_atomic(p, &b)?;
    }
    if let (Some(p), Some(t)) = (csv, table) {
        crate::util::write_atomic(p, t.as_bytes())?;
    }
    Ok(())
}

/// One CSV row per cell.
pub fn cells_csv(r: &SweepResult) -> String {
    let keys: std::collections::BTreeSet<&String> =
        r.cells.iter().flat_map(|c| c.settings.keys()).collect();
    let mut s = String::from(
        "index,hs,te,tp,weight,gamma,heading_deg,seed,energy_flux,coverage,mean_power,power_std,machine_power,capture_length,capture_length_ratio",
    );
    for k in &keys {
        s.push(',');
        s.push_str(k);
    }
    s.push_str(",error\n");
    let o = |x: Option<f64>| x.map(|v| format!("{v:e}")).unwrap_or_default();
    for c in &r.cells {
        s.push_str(&format!(
            "{},{},{},{},{:e},{},{},{},{:e},{},{},{},{},{},{}",
            c.index,
            c.hs,
            c.te,
            c.tp,
            c.weight,
            c.gamma.map(|g| g.to_string()).unwrap_or_default(),
            c.heading_deg,
            c.seed,
            c.energy_flux,
            c.coverage,
            o(c.mean_power),
            o(c.power_std),
            o(c.machine_power),
            o(c.capture_length),
            o(c.capture_length_ratio)
        ));
        for k in &keys {
            s.push(',');
            s.push_str(&o(c.settings.get(*k).copied()));
        }
        s.push(',');
        if let Some(e) = &c.error {
            s.push('"');
            s.push_str(&e.replace('"', "\"\""));
            s.push('"');
        }
        s.push('\n');
    }
    s
}

fn report(r: &SweepResult) -> Report {
    let json = serde_json::to_value(r).unwrap_or_else(|e| json!({"error": e.to_string()}));
    let m = &r.meta;
    let mut text = String::new();
    if let Some(t) = &m.title {
        text.push_str(&format!("{t}\n"));
    }
    text.push_str(&format!(
        "sweep of {} ({} domain) over {}\n",
        m.case.as_deref().unwrap_or("the case"),
        m.analysis,
        m.source
    ));
    if let Some(s) = m.shard {
        text.push_str(&format!(
            "  shard {}/{}: {} of {} cells\n",
            s.k,
            s.n,
            r.cells.len(),
            m.n_cells
        ));
    }
    let pm = &r.power_matrix;
    text.push_str("  power matrix [kW], Hs rows x Te columns:\n");
    text.push_str(&format!("  {:>11}", "Hs \\ Te [s]"));
    for w in pm.te_edges.windows(2) {
        text.push_str(&format!(" {:>7.2}", 0.5 * (w[0] + w[1])));
    }
    text.push('\n');
    for (i, row) in pm.mean_power.iter().enumerate() {
        if row.iter().all(|x| x.is_none()) {
            continue;
        }
        text.push_str(&format!(
            "  {:>11.2}",
            0.5 * (pm.hs_edges[i] + pm.hs_edges[i + 1])
        ));
        for x in row {
            match x {
                Some(p) => text.push_str(&format!(" {:>7.1}", p / 1000.0)),
                None => text.push_str(&format!(" {:>7}", "")),
            }
        }
        text.push('\n');
    }
    if let Some(e) = r.maep_kwh {
        text.push_str(&format!(
            "  MAEP {:.6e} kWh/yr (mean power {:.6e} W)\n",
            e,
            r.mean_power.unwrap_or(f64::NAN)
        ));
    }
    if let (Some(c), Some(e), Some(pr)) =
        (r.capacity_factor, r.maep_clipped_kwh, m.options.rated_power)
    {
        text.push_str(&format!(
            "  rated {pr:.6e} W: capacity factor {c:.4}, clipped MAEP {e:.6e} kWh/yr\n"
        ));
    }
    if r.failed > 0 {
        text.push_str(&format!(
            "  {} cells failed ({:.3} % of the year{}; see their error)\n",
            r.failed,
            100.0 * r.failed_weight,
            if m.options.failed_as_zero {
                ", counted as 0 W"
            } else {
                ": no MAEP without --failed-as-zero"
            }
        ));
    }
    let mut rep = Report::new(json, text);
    for w in &m.warnings {
        rep.warn(w.clone());
    }
    let cell_warnings: Vec<&String> = r.cells.iter().flat_map(|c| &c.warnings).collect();
    for w in cell_warnings.iter().take(3) {
        rep.warn((*w).clone());
    }
    if cell_warnings.len() > 3 {
        rep.warn(format!(
            "… and {} more warnings in the cells (each cell's \"warnings\" in the JSON)",
            cell_warnings.len() - 3
        ));
    }
    for c in r.cells.iter().filter(|c| c.error.is_some()).take(5) {
        rep.warn(format!(
            "cell {} (Hs = {} m, Te = {} s) failed: {}",
            c.index,
            c.hs,
            c.te,
            c.error.as_deref().unwrap_or("")
        ));
    }
    rep
}

/// The result file rewritten as cells finish (`--resume`), at most every 10 s.
struct Checkpoint {
    path: PathBuf,
    meta: wec_case::sweep::SweepMeta,
    cells: Mutex<(Vec<wec_case::sweep::CellResult>, Instant)>,
}

impl Checkpoint {
    fn add(&self, r: &wec_case::sweep::CellResult) {
        let Ok(mut g) = self.cells.lock() else {
            return;
        };
        g.0.push(r.clone());
        if g.1.elapsed().as_secs_f64() < 10.0 {
            return;
        }
        g.1 = Instant::now();
        let part = SweepResult::assemble(self.meta.clone(), g.0.clone());
        if let Ok(b) = serde_json::to_vec_pretty(&part) {
            // A failed checkpoint is not fatal: the final write reports its error.
            let _ = wec_waves::files::write_file(&self.path, &b);
        }
    }
}

/// A progress line on stderr: cells done, rate, ETA. Writes ignore errors (a closed or
/// full stderr never stops or panics a sweep).
struct Progress {
    total: usize,
    on: bool,
    state: Mutex<(usize, Instant, Instant)>,
}

impl Progress {
    fn new(total: usize, on: bool) -> Self {
        let now = Instant::now();
        Progress {
            total,
            on,
            state: Mutex::new((0, now, now)),
        }
    }

    fn tick(&self) {
        let Ok(mut g) = self.state.lock() else {
            return;
        };
        g.0 += 1;
        if !self.on {
            return;
        }
        let now = Instant::now();
        if g.0 < self.total && now.duration_since(g.2).as_secs_f64() < 0.2 {
            return;
        }
        g.2 = now;
        let t = now.duration_since(g.1).as_secs_f64().max(1e-9);
        let rate = g.0 as f64 / t;
        let eta = (self.total - g.0.min(self.total)) as f64 / rate;
        let width = 30;
        let filled = (width * g.0) / self.total.max(1);
        let bar: String = "#".repeat(filled) + &"-".repeat(width - filled.min(width));
        let _ = write!(
            std::io::stderr(),
            "\r[{bar}] {}/{} cells, {rate:.2} cells/s, ETA {} ",
            g.0,
            self.total,
            clock(eta)
        );
    }

    fn finish(&self) {
        if self.on {
            let _ = writeln!(std::io::stderr());
        }
    }
}

fn clock(s: f64) -> String {
    if !s.is_finite() {
        return "?".into();
    }
    let s = s.round() as u64;
    if s >= 3600 {
        format!("{}h{:02}m", s / 3600, (s % 3600) / 60)
    } else if s >= 60 {
        format!("{}m{:02}s", s / 60, s % 60)
    } else {
        format!("{s}s")
    }
}
