//! Sea-state sweeps: a case run over a table of sea states, into power matrices, capture
//! lengths and the mean annual energy production (MAEP) — MCR/PCT of WEC-Sim and MHKiT's
//! `wave.performance` in one library.
//!
//! ```text
//! SeaStateTable (CSV | binned record | [sweep] grid)      → cells (index, Hs, Te, Tp, f, γ)
//! Sweep::new(&case, &options)   hydrodynamics and memory functions built once, shared
//!   .check(&table)              errors naming the row (periods outside the data), warnings
//!   .run_cell(&cell)            one cell = the case with that sea state, exactly `wec run`
//!   .run_cells(&cells, ..)      in parallel (rayon), results in index order
//! SweepResult::assemble(meta, cells)   power matrix, MAEP, capacity factor, JSON (serde)
//! merge(parts)                  shards → the single-process result, bit for bit
//! ```
//!
//! **A cell is a case.** Cell `i` runs the case with its `[waves]` replaced by the cell's
//! irregular sea: the cell's spectrum ([`CellSpectrum`]; the Te↔Tp rule is in
//! [`table`]), the case's discretisation (the chapter's 225 components unless the case gives
//! a band), the case's heading unless the cell has one, and the seed
//! [`cell_seed`]`(case seed, i, 0)` — a function of the case seed and the cell's index only,
//! never of the shard or the thread, so any split of the cells gives the same numbers.
//! Per-cell optimisation sets the case's own choices ([`Optimize`]): a linear PTO's
//! `optimize = "damping"` (3.63), a hydraulic PTO's G search (§3.7, Brent in ln G), or a
//! Coulomb force Φ searched here by the same Brent's method.
//!
//! **Quantities** (MODEL.md §1, IEC TS 62600-100): the energy flux of the spectrum actually
//! used `J = ρ g ∫ c_g(ω) S(ω) dω` with the group velocity of the finite-depth dispersion
//! relation where the case's depth is finite; capture length `L = P/J` [m]; capture-length
//! ratio `L/b` with the device width `b` from the options; the power matrix (Hs rows × Te
//! columns, the weight-averaged mean power of the cells in each bin, empty where no cell);
//! `MAEP = Σ_i P_i f_i · 8766 h` (kWh/yr) and, with a rated power `P_r`, the capacity
//! factor `Σ min(P_i, P_r) f_i / P_r`.
//!
//! **Coverage**: the fraction of a cell's J inside the band where the model has wave
//! components and hydrodynamic data; below [`SweepOptions::coverage_warning`] the cell
//! carries a warning; a peak period outside that band is an error naming the row.

pub mod table;

use std::collections::BTreeMap;

use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use wec_time::MemoryFunctions;
use wec_waves::components::Discretisation;
use wec_waves::dispersion::group_velocity;
use wec_waves::spectrum::spectral_integral;
use wec_waves::SeaState;

use crate::error::CaseError;
use crate::model::{Case, Domain, PtoKind, PtoOptimize};

pub use table::{Bins, CaseSweep, Cell, CellSpectrum, Columns, PeriodColumn, SeaStateTable};

type Result<T> = std::result::Result<T, CaseError>;

/// Hours in the mean year of IEC TS 62600-100 (365.25 d).
pub const HOURS_PER_YEAR: f64 = 8766.0;

/// The per-cell optimisation of the PTO settings.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Optimize {
    /// Every linear PTO's damping C for the cell's sea (3.63), its stiffness fixed.
    Damping,
    /// Linear damping and stiffness (C, K): the reactive optimum (3.34–3.35), which needs a
    /// regular wave — refused for the irregular cells of a sweep.
    DampingStiffness,
    /// The hydraulic PTO's control parameter G (§3.7, Brent in ln G).
    ControlG,
    /// The Coulomb/latching PTO's force level Φ (time domain, Brent in ln Φ).
    Force,
}

impl Optimize {
    /// Parse `damping`, `damping,stiffness`, `control-g` (or `control_g`), `force`.
    pub fn parse(s: &str) -> Result<Self> {
        match s.trim() {
            "damping" => Ok(Optimize::Damping),
            "damping,stiffness" => Ok(Optimize::DampingStiffness),
            "control-g" | "control_g" => Ok(Optimize::ControlG),
            "force" => Ok(Optimize::Force),
            o => Err(CaseError::Invalid(format!(
                "optimize = '{o}' is not one of damping, damping,stiffness, control-g, force"
            ))),
        }
    }
}

/// How a sweep runs its cells.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SweepOptions {
    /// Per-cell optimisation (`None`: the case's own PTO settings in every cell).
    pub optimize: Option<Optimize>,
    /// Bounds of the optimised parameter (G [s/kg] for control-g, Φ [N] for force); default:
    /// the case's `control_g_range` or the library's bracket for G, `[Φ₀/30, 30 Φ₀]` for Φ
    /// with `Φ₀ = C_opt σ_u √(π/2)` from the frequency domain.
    pub bounds: Option<[f64; 2]>,
    /// Device width b for the capture-length ratio [m].
    pub width: Option<f64>,
    /// Rated power P_r for the capacity factor and the clipped MAEP [W].
    pub rated_power: Option<f64>,
    /// Seeds per cell (time domain: the spread of the mean power over seeds is reported);
    /// seed `j` of cell `i` is [`cell_seed`]`(case seed, i, j)`.
    pub seeds: usize,
    /// A cell whose J lies inside the modelled band by less than this fraction gets a
    /// warning (default 0.99).
    pub coverage_warning: f64,
    /// Count a failed cell (e.g. a hydraulic circuit over its pressure limit: the device
    /// would shut down) as 0 W in the MAEP and the capacity factor instead of withholding
    /// them; the weight of the failed cells is reported (`failed_weight`).
    #[serde(default)]
    pub failed_as_zero: bool,
}

impl Default for SweepOptions {
    fn default() -> Self {
        SweepOptions {
            optimize: None,
            bounds: None,
            width: None,
            rated_power: None,
            seeds: 1,
            coverage_warning: 0.99,
            failed_as_zero: false,
        }
    }
}

/// The seed of repetition `rep` of cell `index` from the case seed: splitmix64 of a mix of
/// the three, kept below 2⁶³ so that a case file (TOML integers) can state it.
pub fn cell_seed(case_seed: u64, index: usize, rep: usize) -> u64 {
    let mut s = case_seed
        ^ (index as u64)
            .wrapping_add(1)
            .wrapping_mul(0x9E37_79B9_7F4A_7C15)
        ^ (rep as u64).wrapping_mul(0xD1B5_4A32_D192_ED03);
    wec_waves::rng::splitmix64(&mut s) >> 1
}

/// A slice `K/N` of the cells: those with `index % N == K − 1`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Shard {
    /// 1-based shard number K.
    pub k: usize,
    /// Number of shards N.
    pub n: usize,
}

impl Shard {
    /// Parse `K/N` with `1 ≤ K ≤ N`.
    pub fn parse(s: &str) -> Result<Self> {
        let bad = || {
            CaseError::Invalid(format!(
                "--shard '{s}': expected K/N with 1 <= K <= N (e.g. 2/8)"
            ))
        };
        let (a, b) = s.split_once('/').ok_or_else(bad)?;
        let k: usize = a.trim().parse().map_err(|_| bad())?;
        let n: usize = b.trim().parse().map_err(|_| bad())?;
        if k == 0 || n == 0 || k > n {
            return Err(bad());
        }
        Ok(Shard { k, n })
    }

    /// Whether cell `index` belongs to this shard.
    pub fn contains(&self, index: usize) -> bool {
        index % self.n == self.k - 1
    }
}

/// The result of one cell.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CellResult {
    /// The cell's index in the table.
    pub index: usize,
    /// Hs [m].
    pub hs: f64,
    /// Te [s].
    pub te: f64,
    /// Tp [s].
    pub tp: f64,
    /// Fraction of the year f.
    pub weight: f64,
    /// γ (JONSWAP).
    pub gamma: Option<f64>,
    /// Heading [deg].
    pub heading_deg: f64,
    /// The spectrum used.
    pub spectrum: String,
    /// The seed of the (first) run.
    pub seed: u64,
    /// Energy flux J of the spectrum used [W/m] (finite depth where the case's is).
    pub energy_flux: f64,
    /// Fraction of J inside the modelled band (wave components ∩ hydrodynamic data).
    pub coverage: f64,
    /// Mean absorbed power, all PTOs [W] (time domain with several seeds: the mean).
    pub mean_power: Option<f64>,
    /// Standard deviation of the mean power over seeds [W] (sample, n − 1), seeds > 1.
    pub power_std: Option<f64>,
    /// Per PTO, mean absorbed power [W] (first seed).
    pub pto_power: Vec<f64>,
    /// Mean machine (shaft) power of a hydraulic PTO [W].
    pub machine_power: Option<f64>,
    /// Capture length P/J [m].
    pub capture_length: Option<f64>,
    /// Capture-length ratio P/(J b) (with a width b).
    pub capture_length_ratio: Option<f64>,
    /// The PTO settings of the run (`NAME.damping` [N s/m], `NAME.stiffness` [N/m],
    /// `NAME.control_g` [s/kg], `NAME.force` [N], `NAME.evaluations`).
    pub settings: BTreeMap<String, f64>,
    /// Warnings of the cell (coverage, solver warnings).
    pub warnings: Vec<String>,
    /// The error, if the cell failed (its power is then missing).
    pub error: Option<String>,
}

/// A prepared sweep: the case, its options, and what every cell shares.
pub struct Sweep {
    case: Case,
    options: SweepOptions,
    memory: Option<MemoryFunctions>,
    discretisation: Discretisation,
    base_seed: u64,
    band: (f64, f64),
}

impl Sweep {
    /// Prepare a sweep of `case`: checks the options against the case (an optimisation the
    /// case has no PTO for, width/rated power ≤ 0) and, in the time domain, computes the
    /// memory functions once.
    pub fn new(case: &Case, options: &SweepOptions) -> Result<Self> {
        if let Some(w) = options.width {
            wec_waves::range::positive("width", w)?;
        }
        if let Some(w) = options.rated_power {
            wec_waves::range::positive("rated power", w)?;
        }
        wec_waves::range::count_at_least("seeds", options.seeds, 1)?;
        if let Some([lo, hi]) = options.bounds {
            if !(lo > 0.0 && hi > lo && hi.is_finite()) {
                return Err(CaseError::Invalid(format!(
                    "bounds = [{lo}, {hi}]: need 0 < lo < hi"
                )));
            }
        }
        let has = |f: &dyn Fn(&PtoKind) -> bool| case.ptos.iter().any(|p| f(&p.kind));
        match options.optimize {
            Some(Optimize::Damping) if !has(&|k| *k == PtoKind::Linear) => {
                return Err(CaseError::Invalid(
                    "--optimize damping: the case has no linear PTO".into(),
                ))
            }
            Some(Optimize::DampingStiffness) => {
                return Err(CaseError::Invalid(
                    "--optimize damping,stiffness: the reactive optimum (3.34)-(3.35) is defined for a regular wave; the cells of a sweep are irregular seas (use --optimize damping)".into(),
                ))
            }
            Some(Optimize::ControlG) if !has(&|k| matches!(k, PtoKind::Hydraulic(_))) => {
                return Err(CaseError::Invalid(
                    "--optimize control-g: the case has no hydraulic PTO".into(),
                ))
            }
            Some(Optimize::Force) if !has(&|k| matches!(k, PtoKind::Coulomb { .. })) => {
                return Err(CaseError::Invalid(
                    "--optimize force: the case has no coulomb or latching PTO".into(),
                ))
            }
            Some(Optimize::ControlG | Optimize::Force) if case.domain == Domain::Frequency => {
                return Err(CaseError::Invalid(
                    "--optimize control-g/force need the time domain".into(),
                ))
            }
            _ => {}
        }
        let (discretisation, base_seed) = match &case.sea {
            SeaState::Irregular {
                discretisation,
                seed,
                ..
            } => (*discretisation, *seed),
            SeaState::Regular { .. } => (Discretisation::chapter(), 1),
        };
        let (lo, hi) = wec_hydro::Hydrodynamics::omega_range(&case.system.assembly);
        let band = (
            discretisation.omega_min().max(lo),
            discretisation.omega_max().min(hi),
        );
        let memory = match case.domain {
            Domain::Time(_) => Some(crate::run::memory_functions(case)?),
            Domain::Frequency => None,
        };
        Ok(Sweep {
            case: case.clone(),
            options: options.clone(),
            memory,
            discretisation,
            base_seed,
            band,
        })
    }

    /// The options.
    pub fn options(&self) -> &SweepOptions {
        &self.options
    }

    /// The case.
    pub fn case(&self) -> &Case {
        &self.case
    }

    /// The case seed the cells' seeds derive from.
    pub fn base_seed(&self) -> u64 {
        self.base_seed
    }

    /// The band [rad/s] where the model has both wave components and hydrodynamic data.
    pub fn band(&self) -> (f64, f64) {
        self.band
    }

    /// The irregular sea of a cell: its spectrum, the case's discretisation, `seed`, the
    /// cell's heading or the case's.
    pub fn cell_sea(&self, cell: &Cell, seed: u64) -> Result<SeaState> {
        let heading = match cell.heading_deg {
            Some(d) => d.to_radians(),
            None => self.case.sea.heading(),
        };
        Ok(SeaState::irregular(
            &cell.spectrum_spec(),
            self.discretisation,
            seed,
            heading,
        )?)
    }

    /// The case of one cell (repetition `rep`): the base case with the cell's sea and the
    /// optimisation of the options set on its PTOs, checked.
    pub fn cell_case(&self, cell: &Cell, rep: usize) -> Result<Case> {
        let mut case = self.case.clone();
        case.sea = self.cell_sea(cell, cell_seed(self.base_seed, cell.index, rep))?;
        case.system.heading = case.sea.heading();
        match self.options.optimize {
            Some(Optimize::Damping) => {
                for p in case.ptos.iter_mut().filter(|p| p.kind == PtoKind::Linear) {
                    p.optimize = Some(PtoOptimize::Damping);
                }
            }
            Some(Optimize::ControlG) => {
                for p in &mut case.ptos {
                    if let PtoKind::Hydraulic(spec) = &mut p.kind {
                        let range = self
                            .options
                            .bounds
                            .map(|[a, b]| (a, b))
                            .or(spec.optimize_g)
                            .unwrap_or_else(crate::hydraulic::default_g_range);
                        spec.optimize_g = Some(range);
                    }
                }
            }
            _ => {}
        }
        case.check()?;
        Ok(case)
    }

    /// The fraction of the cell's energy flux inside [`Sweep::band`], and J itself [W/m].
    pub fn coverage(&self, cell: &Cell) -> Result<(f64, f64)> {
        let sea = self.cell_sea(cell, 1)?;
        let SeaState::Irregular { spectrum, .. } = &sea else {
            unreachable!("cells are irregular seas")
        };
        let asm = &self.case.system.assembly;
        let (depth, g) = (
            wec_hydro::Hydrodynamics::depth(asm),
            wec_hydro::Hydrodynamics::gravity(asm),
        );
        let cg = |w: f64| group_velocity(w, depth, g);
        let total = spectral_integral(spectrum.as_ref(), &cg, 0.0, f64::INFINITY);
        let inside = spectral_integral(spectrum.as_ref(), &cg, self.band.0, self.band.1);
        let j = sea.power_per_metre(depth, wec_hydro::Hydrodynamics::density(asm), g);
        Ok((inside / total, j))
    }

    /// Check a table against the case: every cell's peak frequency 2π/Tp inside the band of
    /// the model (else an error naming the row), and its coverage (warnings).
    pub fn check(&self, table: &SeaStateTable) -> Result<Vec<String>> {
        let mut warnings = Vec::new();
        let (lo, hi) = self.band;
        for c in &table.cells {
            let wp = std::f64::consts::TAU / c.tp;
            if !(wp >= lo && wp <= hi) {
                return Err(CaseError::Invalid(format!(
                    "{} of {}: Hs = {} m, Tp = {:.4} s: the peak frequency {wp:.4} rad/s lies outside the band the model covers ({lo:.4} to {hi:.4} rad/s: wave components and hydrodynamic data), i.e. Tp outside {:.3} to {:.3} s",
                    c.label(),
                    table.source,
                    c.hs,
                    c.tp,
                    std::f64::consts::TAU / hi,
                    std::f64::consts::TAU / lo
                )));
            }
            let (cov, _) = self.coverage(c)?;
            if cov < self.options.coverage_warning {
                warnings.push(coverage_warning(c, cov, self.band));
            }
        }
        Ok(warnings)
    }

    /// Run one cell (every repetition), never panicking: a failure is the cell's `error`.
    pub fn run_cell(&self, cell: &Cell) -> CellResult {
        let mut r = CellResult {
            index: cell.index,
            hs: cell.hs,
            te: cell.te,
            tp: cell.tp,
            weight: cell.weight,
            gamma: cell.gamma,
            heading_deg: cell
                .heading_deg
                .unwrap_or_else(|| self.case.sea.heading().to_degrees()),
            spectrum: cell
                .spectrum_spec()
                .build()
                .map(|s| s.describe())
                .unwrap_or_default(),
            seed: cell_seed(self.base_seed, cell.index, 0),
            energy_flux: 0.0,
            coverage: 0.0,
            mean_power: None,
            power_std: None,
            pto_power: Vec::new(),
            machine_power: None,
            capture_length: None,
            capture_length_ratio: None,
            settings: BTreeMap::new(),
            warnings: Vec::new(),
            error: None,
        };
        if let Err(e) = self.fill(cell, &mut r) {
            r.error = Some(e.to_string());
            r.mean_power = None;
            r.capture_length = None;
            r.capture_length_ratio = None;
        }
        r
    }

    fn fill(&self, cell: &Cell, r: &mut CellResult) -> Result<()> {
        let (cov, j) = self.coverage(cell)?;
        r.coverage = cov;
        r.energy_flux = j;
        if cov < self.options.coverage_warning {
            r.warnings.push(coverage_warning(cell, cov, self.band));
        }
        let mut powers = Vec::with_capacity(self.options.seeds);
        for rep in 0..self.options.seeds {
            let mut case = self.cell_case(cell, rep)?;
            if self.options.optimize == Some(Optimize::Force) {
                let (force, evals) = self.optimise_force(&case)?;
                set_force(&mut case, force);
                if rep == 0 {
                    r.settings.insert(
                        format!("{}.evaluations", force_pto_name(&case)),
                        evals as f64,
                    );
                }
            }
            let res = crate::run::run_shared(&mut case, self.memory.as_ref(), None)?;
            let total: f64 = res.stats.power.iter().sum();
            powers.push(total);
            if rep > 0 {
                continue;
            }
            r.pto_power = res.stats.power.clone();
            r.machine_power = res
                .stats
                .extra
                .iter()
                .filter_map(|x| x.mean_machine_power)
                .reduce(|a, b| a + b);
            for (p, lp) in case.system.ptos.iter().enumerate() {
                match &case.ptos[p].kind {
                    PtoKind::Linear => {
                        r.settings
                            .insert(format!("{}.damping", lp.name), lp.damping);
                        r.settings
                            .insert(format!("{}.stiffness", lp.name), lp.stiffness);
                    }
                    PtoKind::Coulomb { force, latching_r } => {
                        r.settings.insert(format!("{}.force", lp.name), *force);
                        r.settings
                            .insert(format!("{}.latching_r", lp.name), *latching_r);
                    }
                    PtoKind::Hydraulic(_) => {}
                }
            }
            if let Some(tr) = &res.time {
                if let Some(h) = &tr.hydraulic {
                    let name = &case.system.ptos[h.pto].name;
                    r.settings.insert(format!("{name}.control_g"), h.control_g);
                    if let Some(o) = &h.optimisation {
                        r.settings
                            .insert(format!("{name}.evaluations"), o.evaluations as f64);
                    }
                }
                for w in &tr.result.warnings {
                    r.warnings.push(w.message.clone());
                }
            }
        }
        let n = powers.len() as f64;
        let mean = if powers.len() == 1 {
            powers[0]
        } else {
            powers.iter().sum::<f64>() / n
        };
        if powers.len() > 1 {
            let v = powers.iter().map(|p| (p - mean) * (p - mean)).sum::<f64>() / (n - 1.0);
            r.power_std = Some(v.sqrt());
        }
        r.mean_power = Some(mean);
        r.capture_length = Some(mean / j);
        r.capture_length_ratio = self.options.width.map(|b| mean / (j * b));
        Ok(())
    }

    /// The Coulomb force Φ [N] maximising the mean PTO power of `case` (Brent in ln Φ over
    /// the bounds), and the runs it took.
    fn optimise_force(&self, case: &Case) -> Result<(f64, usize)> {
        let [lo, hi] = match self.options.bounds {
            Some(b) => b,
            None => {
                let f0 = reference_force(case)?;
                [f0 / 30.0, f0 * 30.0]
            }
        };
        let mut first_err = None;
        let m = wec_time::hydraulic::brent_maximize(
            |lnf| {
                let mut c = case.clone();
                set_force(&mut c, lnf.exp());
                match crate::run::simulate_shared(&c, self.memory.as_ref(), None)
                    .and_then(|tr| crate::run::time_stats(&c, &tr))
                {
                    Ok(s) => Ok(s.power.iter().sum()),
                    Err(e) => {
                        let msg = format!("a run that succeeds ({e})");
                        first_err.get_or_insert(e);
                        Err(wec_time::hydraulic::HydraulicError::out_of_range(
                            "coulomb force",
                            lnf.exp(),
                            &msg,
                        ))
                    }
                }
            },
            lo.ln(),
            hi.ln(),
            2e-3,
            60,
        );
        match (m, first_err) {
            (Ok(m), _) => Ok((m.x.exp(), m.evaluations)),
            (Err(_), Some(e)) => Err(e.context("optimising the Coulomb force")),
            (Err(e), None) => Err(e.into()),
        }
    }

    /// Run `cells` in parallel (rayon), results in the order of `cells` whatever the thread
    /// count; `on_done(result)` is called from the worker threads as each cell finishes.
    pub fn run_cells(
        &self,
        cells: &[Cell],
        on_done: Option<&(dyn Fn(&CellResult) + Sync)>,
    ) -> Vec<CellResult> {
        cells
            .par_iter()
            .with_max_len(1)
            .map(|c| {
                let r = self.run_cell(c);
                if let Some(f) = on_done {
                    f(&r);
                }
                r
            })
            .collect()
    }

    /// What a result of this sweep over `table` says about where it came from: case,
    /// options, table, bins, a digest of all of them (shards of one sweep share it).
    pub fn meta(&self, table: &SeaStateTable, shard: Option<Shard>) -> SweepMeta {
        let (hs_edges, te_edges) = edges(table);
        let analysis = match self.case.domain {
            Domain::Frequency => "frequency",
            Domain::Time(_) => "time",
        }
        .to_string();
        let digest_text = format!(
            "{}|{}|{:?}|{:?}|{:?}|{:?}|{}|{:?}|{:?}",
            serde_json::to_string(&table.cells).unwrap_or_default(),
            serde_json::to_string(&self.options).unwrap_or_default(),
            self.case.system,
            self.case.ptos,
            self.case.domain,
            self.case.sea,
            self.base_seed,
            hs_edges,
            te_edges,
        );
        SweepMeta {
            case: self.case.path.as_ref().map(|p| p.display().to_string()),
            title: self.case.title.clone(),
            analysis,
            options: self.options.clone(),
            source: table.source.clone(),
            n_cells: table.cells.len(),
            digest: format!("{:016x}", fnv1a(digest_text.as_bytes())),
            case_seed: self.base_seed,
            band: [self.band.0, self.band.1],
            hs_edges,
            te_edges,
            shard,
            warnings: table.warnings.clone(),
        }
    }

    /// Run the cells of `table` in `shard` (all without one) not already in `done`, and
    /// assemble the result with `done` (cells of an earlier run of the same sweep; `--resume`).
    pub fn run(
        &self,
        table: &SeaStateTable,
        shard: Option<Shard>,
        done: Vec<CellResult>,
        on_done: Option<&(dyn Fn(&CellResult) + Sync)>,
    ) -> Result<SweepResult> {
        let meta = self.meta(table, shard);
        // Errors only: the coverage warnings are the cells' own.
        self.check(table)?;
        let have: std::collections::BTreeSet<usize> = done.iter().map(|c| c.index).collect();
        let todo: Vec<Cell> = table
            .cells
            .iter()
            .filter(|c| shard.is_none_or(|s| s.contains(c.index)) && !have.contains(&c.index))
            .cloned()
            .collect();
        let mut cells = done;
        cells.extend(self.run_cells(&todo, on_done));
        Ok(SweepResult::assemble(meta, cells))
    }
}

fn coverage_warning(c: &Cell, cov: f64, band: (f64, f64)) -> String {
    format!(
        "{}: Hs = {} m, Te = {:.4} s: only {:.2} % of its energy flux lies in {:.4} to {:.4} rad/s, where the model has wave components and hydrodynamic data",
        c.label(),
        c.hs,
        c.te,
        100.0 * cov,
        band.0,
        band.1
    )
}

fn force_pto_name(case: &Case) -> String {
    (0..case.ptos.len())
        .find(|&p| matches!(case.ptos[p].kind, PtoKind::Coulomb { .. }))
        .map(|p| case.system.ptos[p].name.clone())
        .unwrap_or_default()
}

fn set_force(case: &mut Case, f: f64) {
    for p in &mut case.ptos {
        if let PtoKind::Coulomb { force, .. } = &mut p.kind {
            *force = f;
        }
    }
}

/// `Φ₀ = C_opt σ_u √(π/2)`: the Coulomb force that takes, on a Gaussian stroke velocity of
/// standard deviation σ_u, the same mean power as the optimal linear damper C_opt (3.63)
/// (`E|u| = σ_u √(2/π)`, so `Φ E|u| = C σ_u²`).
fn reference_force(case: &Case) -> Result<f64> {
    let p = (0..case.ptos.len())
        .find(|&p| matches!(case.ptos[p].kind, PtoKind::Coulomb { .. }))
        .ok_or_else(|| CaseError::Invalid("no Coulomb PTO".into()))?;
    let mut lin = case.clone();
    lin.domain = Domain::Frequency;
    for d in &mut lin.ptos {
        d.kind = PtoKind::Linear;
        d.elements = Default::default();
    }
    lin.drag.clear();
    lin.ptos[p].optimize = Some(PtoOptimize::Damping);
    crate::run::choose_pto_coefficients(&mut lin)?;
    let dev = crate::run::device(&lin);
    let comps = lin.sea.components();
    let mut var = 0.0;
    for (&w, &a) in comps.omega.iter().zip(&comps.amplitude) {
        let r = dev.respond(w, a)?;
        var += 0.5 * (w * r.ptos[p].displacement.norm()).powi(2);
    }
    let c = lin.system.ptos[p].damping;
    Ok((c * var.sqrt() * (std::f64::consts::PI / 2.0).sqrt()).max(1.0))
}

/// FNV-1a 64-bit hash (the digest of a sweep; not cryptographic).
fn fnv1a(bytes: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for &b in bytes {
        h ^= b as u64;
        h = h.wrapping_mul(0x0100_0000_01b3);
    }
    h
}

/// The power-matrix bin edges of a table: its own; for values on a regular grid, bins
/// centred on them; else 0.5 m × 1 s bins covering the cells.
fn edges(table: &SeaStateTable) -> (Vec<f64>, Vec<f64>) {
    let auto = |vals: Vec<f64>, step: f64| -> Vec<f64> {
        let mut u = vals.clone();
        u.sort_by(f64::total_cmp);
        u.dedup();
        if u.len() >= 2 {
            let d = (u[u.len() - 1] - u[0]) / (u.len() - 1) as f64;
            let regular = u
                .iter()
                .enumerate()
                .all(|(i, &x)| (x - (u[0] + i as f64 * d)).abs() <= 1e-9 * d.max(1.0));
            if regular && d > 0.0 {
                return (0..=u.len()).map(|i| u[0] + (i as f64 - 0.5) * d).collect();
            }
        }
        let lo = vals.iter().cloned().fold(f64::INFINITY, f64::min);
        let hi = vals.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
        if !lo.is_finite() {
            return vec![0.0, step];
        }
        let a = (lo / step).floor();
        let mut b = (hi / step).ceil();
        if b <= a {
            b = a + 1.0;
        }
        (a as i64..=b as i64).map(|i| i as f64 * step).collect()
    };
    (
        table
            .hs_edges
            .clone()
            .unwrap_or_else(|| auto(table.cells.iter().map(|c| c.hs).collect(), 0.5)),
        table
            .te_edges
            .clone()
            .unwrap_or_else(|| auto(table.cells.iter().map(|c| c.te).collect(), 1.0)),
    )
}

/// Where a sweep result came from.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SweepMeta {
    /// The case file.
    pub case: Option<String>,
    /// The case title.
    pub title: Option<String>,
    /// `frequency` or `time`.
    pub analysis: String,
    /// The options.
    pub options: SweepOptions,
    /// The sea-state table's source.
    pub source: String,
    /// Cells in the whole table.
    pub n_cells: usize,
    /// Digest of case, options and table (hex FNV-1a): shards of one sweep share it.
    pub digest: String,
    /// The case seed the cells' seeds derive from.
    pub case_seed: u64,
    /// The band the model covers [rad/s].
    pub band: [f64; 2],
    /// Hs bin edges [m].
    pub hs_edges: Vec<f64>,
    /// Te bin edges [s].
    pub te_edges: Vec<f64>,
    /// The shard this result holds, if one.
    pub shard: Option<Shard>,
    /// Warnings of the table and its check.
    pub warnings: Vec<String>,
}

/// The power matrix (IEC TS 62600-100): Hs rows × Te columns, `None` where no cell.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PowerMatrix {
    /// Hs bin edges [m] (rows).
    pub hs_edges: Vec<f64>,
    /// Te bin edges [s] (columns).
    pub te_edges: Vec<f64>,
    /// Mean absorbed power [W]: the weight-averaged power of the bin's cells.
    pub mean_power: Vec<Vec<Option<f64>>>,
    /// Occurrence: the sum of the bin's weights (fraction of the year).
    pub occurrence: Vec<Vec<Option<f64>>>,
    /// Weight-averaged capture length [m].
    pub capture_length: Vec<Vec<Option<f64>>>,
    /// Weight-averaged energy flux J [W/m].
    pub energy_flux: Vec<Vec<Option<f64>>>,
    /// The weight of the bin's failed cells, where it has any.
    #[serde(default)]
    pub failed: Vec<Vec<Option<f64>>>,
}

/// The result of a sweep (or of a shard of one).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SweepResult {
    /// Provenance.
    pub meta: SweepMeta,
    /// The cells run, by index.
    pub cells: Vec<CellResult>,
    /// Whether every cell of the table is present.
    pub complete: bool,
    /// MAEP `Σ P f · 8766 h` [kWh/yr] (complete results only).
    pub maep_kwh: Option<f64>,
    /// MAEP with the power clipped at the rated power [kWh/yr].
    pub maep_clipped_kwh: Option<f64>,
    /// Capacity factor `Σ min(P, P_r) f / P_r`.
    pub capacity_factor: Option<f64>,
    /// Weighted mean power `Σ P f` [W].
    pub mean_power: Option<f64>,
    /// Cells that failed.
    pub failed: usize,
    /// Their total weight (fraction of the year).
    #[serde(default)]
    pub failed_weight: f64,
    /// The power matrix.
    pub power_matrix: PowerMatrix,
}

impl SweepResult {
    /// Sort `cells` by index and compute every aggregate from them alone (the same function
    /// for a single run, a shard and a merge, so that a merge is bit-identical).
    pub fn assemble(meta: SweepMeta, mut cells: Vec<CellResult>) -> SweepResult {
        cells.sort_by_key(|c| c.index);
        cells.dedup_by_key(|c| c.index);
        let complete =
            cells.len() == meta.n_cells && cells.iter().enumerate().all(|(i, c)| c.index == i);
        let failed = cells.iter().filter(|c| c.mean_power.is_none()).count();
        let failed_weight: f64 = cells
            .iter()
            .filter(|c| c.mean_power.is_none())
            .map(|c| c.weight)
            .sum();
        let ok = complete && (failed == 0 || meta.options.failed_as_zero);
        let mean: f64 = cells
            .iter()
            .map(|c| c.mean_power.unwrap_or(0.0) * c.weight)
            .sum();
        let rated = meta.options.rated_power;
        let clipped = rated.map(|pr| {
            cells
                .iter()
                .map(|c| c.mean_power.unwrap_or(0.0).min(pr) * c.weight)
                .sum::<f64>()
        });
        let (he, te) = (meta.hs_edges.clone(), meta.te_edges.clone());
        let (nh, nt) = (he.len().saturating_sub(1), te.len().saturating_sub(1));
        let mut w = vec![vec![0.0f64; nt]; nh];
        let mut sums = vec![vec![[0.0f64; 4]; nt]; nh]; // Σ wP, Σ wL, Σ wJ, count
        let mut plain = vec![vec![[0.0f64; 3]; nt]; nh]; // Σ P, Σ L, Σ J (zero-weight bins)
        let mut failed_w = vec![vec![None::<f64>; nt]; nh];
        for c in &cells {
            let (Some(i), Some(j)) = (table::bin_of(&he, c.hs), table::bin_of(&te, c.te)) else {
                continue;
            };
            let (Some(p), Some(l)) = (c.mean_power, c.capture_length) else {
                *failed_w[i][j].get_or_insert(0.0) += c.weight;
                continue;
            };
            w[i][j] += c.weight;
            let s = &mut sums[i][j];
            s[0] += c.weight * p;
            s[1] += c.weight * l;
            s[2] += c.weight * c.energy_flux;
            s[3] += 1.0;
            let q = &mut plain[i][j];
            q[0] += p;
            q[1] += l;
            q[2] += c.energy_flux;
        }
        let pick = |k: usize| -> Vec<Vec<Option<f64>>> {
            (0..nh)
                .map(|i| {
                    (0..nt)
                        .map(|j| {
                            let s = sums[i][j];
                            if s[3] == 0.0 {
                                None
                            } else if w[i][j] > 0.0 {
                                Some(s[k] / w[i][j])
                            } else {
                                Some(plain[i][j][k] / s[3])
                            }
                        })
                        .collect()
                })
                .collect()
        };
        let power_matrix = PowerMatrix {
            mean_power: pick(0),
            capture_length: pick(1),
            energy_flux: pick(2),
            occurrence: (0..nh)
                .map(|i| {
                    (0..nt)
                        .map(|j| (sums[i][j][3] > 0.0).then_some(w[i][j]))
                        .collect()
                })
                .collect(),
            failed: failed_w,
            hs_edges: he,
            te_edges: te,
        };
        SweepResult {
            complete,
            maep_kwh: ok.then(|| mean * HOURS_PER_YEAR / 1000.0),
            maep_clipped_kwh: clipped.filter(|_| ok).map(|c| c * HOURS_PER_YEAR / 1000.0),
            capacity_factor: clipped.zip(rated).filter(|_| ok).map(|(c, pr)| c / pr),
            mean_power: ok.then_some(mean),
            failed,
            failed_weight,
            power_matrix,
            meta,
            cells,
        }
    }
}

/// Merge the results of shards of one sweep into the result a single process gives, bit for
/// bit: the parts must share the digest (same case, options and table), and may overlap
/// only in identical cells. A merge that lacks cells is returned incomplete (no MAEP).
pub fn merge(parts: Vec<SweepResult>) -> Result<SweepResult> {
    let Some(first) = parts.first() else {
        return Err(CaseError::Invalid("merge: no parts".into()));
    };
    let mut meta = first.meta.clone();
    let mut cells: BTreeMap<usize, CellResult> = BTreeMap::new();
    for (k, p) in parts.iter().enumerate() {
        if p.meta.digest != meta.digest || p.meta.n_cells != meta.n_cells {
            return Err(CaseError::Invalid(format!(
                "merge: part {} is of another sweep (digest {} with {} cells, the first part's {} with {})",
                k + 1,
                p.meta.digest,
                p.meta.n_cells,
                meta.digest,
                meta.n_cells
            )));
        }
        for c in &p.cells {
            if let Some(old) = cells.get(&c.index) {
                if old != c {
                    return Err(CaseError::Invalid(format!(
                        "merge: cell {} differs between parts",
                        c.index
                    )));
                }
            }
            cells.insert(c.index, c.clone());
        }
    }
    meta.shard = None;
    let r = SweepResult::assemble(meta, cells.into_values().collect());
    Ok(r)
}

/// A one-off cell of `case` (prepares a [`Sweep`]; for many cells, prepare once and call
/// [`Sweep::run_cell`]).
pub fn run_cell(case: &Case, cell: &Cell, options: &SweepOptions) -> Result<CellResult> {
    Ok(Sweep::new(case, options)?.run_cell(cell))
}

/// Run `cells` of `case` in parallel (prepares a [`Sweep`] once).
pub fn run_cells(case: &Case, cells: &[Cell], options: &SweepOptions) -> Result<Vec<CellResult>> {
    Ok(Sweep::new(case, options)?.run_cells(cells, None))
}
