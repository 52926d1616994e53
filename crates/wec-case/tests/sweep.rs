//! Sea-state sweeps (issue 13): every cell is exactly the single run of its sea state, shards
//! merged are bit-identical to one process, the aggregates follow their definitions, and bad
//! sea-state tables are refused naming the row.

use std::path::{Path, PathBuf};

use wec_case::file::parse;
use wec_case::sweep::{
    merge, Bins, Cell, CellSpectrum, Columns, Optimize, PeriodColumn, SeaStateTable, Shard, Sweep,
    SweepOptions, SweepResult,
};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn case_path() -> PathBuf {
    // Relative paths in the case text resolve against this (the repository's examples/).
    root().join("examples/test-sweep.toml")
}

/// The RM3 in the frequency domain, its PTO's damping optimised per sea state.
fn rm3_fd(waves: &str) -> String {
    format!(
        r#"
[hydro.rm3]
wamit = "../data/rm3/rm3"
density = 1000.0

[[body]]
name = "float"
hydro = "rm3"
mass = 725833.0

[[body]]
name = "spar"
hydro = "rm3"
mass = 886687.0

[[pto]]
name = "pto"
between = ["float", "spar"]
damping = 1.2e6
optimize = "damping"

{waves}

[analysis]
domain = "frequency"
"#
    )
}

/// The 5 m hemisphere with a linear PTO in the time domain (short runs).
fn hemisphere_td(waves: &str) -> String {
    format!(
        r#"
[hydro.hemi]
hemisphere = {{ radius = 5.0 }}

[[body]]
name = "buoy"
hydro = "hemi"

[[pto]]
name = "pto"
body = "buoy"
damping = 2.0e5

{waves}

[analysis]
domain = "time"
dt = 0.2
duration = 300.0
ramp = 50.0
"#
    )
}

/// The `[waves]` table that states cell `c` of a sweep with seed `seed`.
fn waves_of(c: &Cell, seed: u64) -> String {
    match c.spectrum {
        CellSpectrum::PiersonMoskowitz => format!(
            "[waves]\nkind = \"irregular\"\nspectrum = \"pm\"\nhs = {:?}\nte = {:?}\nseed = {seed}\n",
            c.hs, c.te
        ),
        CellSpectrum::Bretschneider => format!(
            "[waves]\nkind = \"irregular\"\nspectrum = \"pm\"\nhs = {:?}\ntp = {:?}\nseed = {seed}\n",
            c.hs, c.tp
        ),
        CellSpectrum::Jonswap => format!(
            "[waves]\nkind = \"irregular\"\nspectrum = \"jonswap\"\nhs = {:?}\ntp = {:?}\ngamma = {:?}\nseed = {seed}\n",
            c.hs,
            c.tp,
            c.gamma.unwrap()
        ),
    }
}

fn clusters() -> SeaStateTable {
    SeaStateTable::from_csv_path(
        &root().join("data/sites/pacwave_cluster_32.csv"),
        &Columns {
            hs: Some("Hm0".into()),
            period: Some(PeriodColumn::Te("Te".into())),
            weight: Some("weights".into()),
            ..Default::default()
        },
        None,
    )
    .unwrap()
}

const BASE_WAVES: &str =
    "[waves]\nkind = \"irregular\"\nspectrum = \"pm\"\nhs = 2.0\nte = 8.0\nseed = 7\n";

#[test]
fn each_frequency_domain_cell_is_the_single_run_of_its_sea_state() {
    let case = parse(&case_path(), &rm3_fd(BASE_WAVES)).unwrap();
    let opts = SweepOptions {
        optimize: Some(Optimize::Damping),
        width: Some(20.0),
        ..Default::default()
    };
    let sweep = Sweep::new(&case, &opts).unwrap();
    let table = clusters();
    assert_eq!(table.cells.len(), 32);
    for cell in table.cells.iter().step_by(5) {
        let r = sweep.run_cell(cell);
        assert!(r.error.is_none(), "{:?}", r.error);
        let mut single = parse(&case_path(), &rm3_fd(&waves_of(cell, r.seed))).unwrap();
        let s = wec_case::run(&mut single, None).unwrap();
        assert_eq!(r.pto_power, s.stats.power, "cell {}", cell.index);
        assert_eq!(
            r.settings["pto.damping"], single.system.ptos[0].damping,
            "cell {}",
            cell.index
        );
        let j = wec_case::run::wave_power(&single);
        assert_eq!(r.energy_flux, j);
        let p = r.mean_power.unwrap();
        assert_eq!(r.capture_length, Some(p / j));
        assert_eq!(r.capture_length_ratio, Some(p / (j * 20.0)));
    }
}

#[test]
fn each_time_domain_cell_is_the_single_run_of_its_sea_state() {
    let case = parse(&case_path(), &hemisphere_td(BASE_WAVES)).unwrap();
    let table =
        SeaStateTable::grid(&[1.0, 2.0], &[7.0, 9.0], false, true, None, Some(3.3)).unwrap();
    let sweep = Sweep::new(&case, &SweepOptions::default()).unwrap();
    for cell in &table.cells {
        let r = sweep.run_cell(cell);
        assert!(r.error.is_none(), "{:?}", r.error);
        let mut single = parse(&case_path(), &hemisphere_td(&waves_of(cell, r.seed))).unwrap();
        let s = wec_case::run(&mut single, None).unwrap();
        assert_eq!(r.pto_power, s.stats.power, "cell {}", cell.index);
    }
}

#[test]
fn three_shards_merged_equal_the_single_run_bit_for_bit() {
    let case = parse(&case_path(), &rm3_fd(BASE_WAVES)).unwrap();
    let opts = SweepOptions {
        optimize: Some(Optimize::Damping),
        rated_power: Some(3.0e5),
        ..Default::default()
    };
    let sweep = Sweep::new(&case, &opts).unwrap();
    let table = clusters();
    let single = sweep.run(&table, None, Vec::new(), None).unwrap();
    assert!(single.complete);
    let parts: Vec<SweepResult> = (1..=3)
        .map(|k| {
            let p = sweep
                .run(&table, Some(Shard { k, n: 3 }), Vec::new(), None)
                .unwrap();
            assert!(!p.complete);
            assert!(p.maep_kwh.is_none());
            // Through JSON, as the shards' files would be.
            serde_json::from_str(&serde_json::to_string(&p).unwrap()).unwrap()
        })
        .collect();
    let merged = merge(parts).unwrap();
    assert_eq!(merged, single);
    assert_eq!(
        serde_json::to_string(&merged).unwrap(),
        serde_json::to_string(&single).unwrap()
    );
    // A resumed run from a shard's cells gives the same result.
    let part = sweep
        .run(&table, Some(Shard { k: 2, n: 3 }), Vec::new(), None)
        .unwrap();
    let resumed = sweep.run(&table, None, part.cells, None).unwrap();
    assert_eq!(resumed, single);
}

#[test]
fn aggregates_follow_their_definitions() {
    let case = parse(&case_path(), &rm3_fd(BASE_WAVES)).unwrap();
    let opts = SweepOptions {
        optimize: Some(Optimize::Damping),
        rated_power: Some(1.0e5),
        ..Default::default()
    };
    let r = Sweep::new(&case, &opts)
        .unwrap()
        .run(&clusters(), None, Vec::new(), None)
        .unwrap();
    let mut e = 0.0;
    let mut clipped = 0.0;
    for c in &r.cells {
        e += c.mean_power.unwrap() * c.weight;
        clipped += c.mean_power.unwrap().min(1.0e5) * c.weight;
    }
    assert_eq!(r.maep_kwh, Some(e * 8766.0 / 1000.0));
    assert_eq!(r.capacity_factor, Some(clipped / 1.0e5));
    // Weights sum to 1 (the clusters' are normalised already, to 1e-6).
    let w: f64 = r.cells.iter().map(|c| c.weight).sum();
    assert!((w - 1.0).abs() < 1e-6, "{w}");
    // The occurrence of the power matrix sums to the weights.
    let occ: f64 = r
        .power_matrix
        .occurrence
        .iter()
        .flatten()
        .map(|x| x.unwrap_or(0.0))
        .sum();
    assert!((occ - 1.0).abs() < 1e-6, "{occ}");
}

#[test]
fn a_binned_record_counts_occurrences() {
    let t = SeaStateTable::from_record_path(
        &root().join("data/sites/hindcast_1995_first10days.csv"),
        &Columns::default(),
        &Bins::parse("--hs-bins", "0:10:1").unwrap(),
        &Bins::parse("--te-bins", "2:24:2").unwrap(),
        None,
    )
    .unwrap();
    assert!(t.warnings.is_empty(), "{:?}", t.warnings);
    let w: f64 = t.cells.iter().map(|c| c.weight).sum();
    assert!((w - 1.0).abs() < 1e-12);
    // 240 records of the first ten days; every weight a multiple of 1/240.
    for c in &t.cells {
        let n = c.weight * 240.0;
        assert!((n - n.round()).abs() < 1e-9, "{n}");
        assert_eq!(c.spectrum, CellSpectrum::PiersonMoskowitz);
    }
}

fn table_error(text: &str, columns: &Columns) -> String {
    SeaStateTable::from_csv_text(Path::new("seas.csv"), text, columns, None)
        .unwrap_err()
        .to_string()
}

#[test]
fn bad_tables_are_refused_naming_the_row() {
    let c = Columns::default();
    let e = table_error("hs,te,weight\n1,8,0.5\n-1,9,0.5\n", &c);
    assert!(e.contains("seas.csv:3") && e.contains("Hs = -1"), "{e}");
    let e = table_error("hs,weight\n1,0.5\n", &c);
    assert!(e.contains("no period"), "{e}");
    let e = table_error(
        "height,te\n1,8\n",
        &Columns {
            hs: Some("hs".into()),
            ..Default::default()
        },
    );
    assert!(e.contains("no column 'hs'"), "{e}");
    let e = table_error("hs,te\n1,x\n", &c);
    assert!(e.contains("seas.csv:2") && e.contains("'x'"), "{e}");
    // Weights not summing to 1: a warning and normalised.
    let t = SeaStateTable::from_csv_text(
        Path::new("seas.csv"),
        "hs,te,hours\n1,8,100\n2,9,300\n",
        &c,
        None,
    )
    .unwrap();
    assert_eq!(t.cells[0].weight, 0.25);
    assert!(t.warnings[0].contains("normalised"), "{:?}", t.warnings);
    // Periods outside the data: an error naming the row.
    let case = parse(&case_path(), &rm3_fd(BASE_WAVES)).unwrap();
    let sweep = Sweep::new(&case, &SweepOptions::default()).unwrap();
    let t = SeaStateTable::from_csv_text(Path::new("seas.csv"), "hs,te\n1,8\n1,60\n", &c, None)
        .unwrap();
    let e = sweep.check(&t).unwrap_err().to_string();
    assert!(e.contains("row 3") && e.contains("outside"), "{e}");
    // Empty bins.
    let e = SeaStateTable::from_record_text(
        Path::new("rec.csv"),
        "hs,tp\n1,8\n",
        &c,
        &Bins::parse("h", "5:6:1").unwrap(),
        &Bins::parse("t", "4:18:2").unwrap(),
        None,
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("every bin is empty"), "{e}");
}

/// MAEP and capture length against MHKiT 1.1.2 (`mhkit.wave.performance`), computed once on
/// these powers, fluxes and weights (six RM3 cells of the PacWave clusters) with
///
/// ```text
/// python -m venv v && v/bin/pip install mhkit statsmodels scikit-learn
/// L = performance.capture_length(P, J, to_pandas=False)
/// maep_Wh = performance.mean_annual_energy_production_matrix(L, J, f)   # = 8766 Σ L J f
/// ```
///
/// giving the numbers below (MAEP in Wh; ours in kWh).
#[test]
fn maep_and_capture_length_agree_with_mhkit() {
    let p = [
        36635.38992918358,
        217214.88370356045,
        77844.27317396237,
        1434857.04575868,
        133227.05375908437,
        702476.8217873661,
    ];
    let j = [
        6142.497927767131,
        36892.778430380546,
        12897.342174547857,
        331597.9995535779,
        32325.399203564582,
        116897.8796816795,
    ];
    let f = [
        0.31902154161631624,
        0.19086722163183883,
        0.2818395287812648,
        0.02747881010455502,
        0.08696723038554037,
        0.09382566748048475,
    ];
    let mhkit_l = [
        5.964249456816824,
        5.8877344820602575,
        6.035683330755033,
        4.327098015339031,
        4.121435683442177,
        6.00932047441969,
    ];
    let mhkit_maep_wh = 1683170021.8624144;
    let case = parse(&case_path(), &rm3_fd(BASE_WAVES)).unwrap();
    let sweep = Sweep::new(&case, &SweepOptions::default()).unwrap();
    let table = SeaStateTable::grid(
        &[1.0, 2.0, 3.0, 4.0, 5.0, 6.0],
        &[6.0, 7.0, 8.0, 9.0, 10.0, 11.0],
        true,
        true,
        Some(&f),
        None,
    )
    .unwrap();
    let cells: Vec<_> = table
        .cells
        .iter()
        .map(|c| {
            let mut r = sweep.run_cell(c);
            r.mean_power = Some(p[c.index]);
            r.energy_flux = j[c.index];
            r.capture_length = Some(p[c.index] / j[c.index]);
            r
        })
        .collect();
    for (c, l) in cells.iter().zip(mhkit_l) {
        assert_eq!(c.capture_length, Some(l));
    }
    let r = SweepResult::assemble(sweep.meta(&table, None), cells);
    let maep = r.maep_kwh.unwrap();
    // MHKiT sums L·J·f, we sum P·f: equal to rounding (1e-15 relative a term).
    assert!(
        (maep * 1000.0 / mhkit_maep_wh - 1.0).abs() < 1e-13,
        "{maep} kWh vs MHKiT {mhkit_maep_wh} Wh"
    );
}

/// The energy flux J of a sweep cell's spectrum, Bretschneider Hs = 2.5 m, Tp = 10 s,
/// ρ = 1025 kg/m³, g = 9.81 m/s², at h = 67.7 m (PacWave) and in deep water, against
///
/// - an independent quadrature (scipy: `quad` of c_g S over 0.05–40 rad/s to 1e-12, k from
///   `brentq` to 1e-15): 27329.324522 W/m at 67.7 m; deep water in closed form
///   ρ g² Te Hs²/(64π), Te = Γ(5/4)(4/5)^{1/4} Tp: 26284.857766 W/m;
/// - MHKiT 1.1.2 `resource.energy_flux(pierson_moskowitz_spectrum(f, 10, 2.5), h, deep, 1025,
///   9.81)` on f = 1e-4 … 5 Hz by 1e-4 Hz: 27329.324453 W/m (`deep=False`, h = 67.7) and
///   26284.857668 W/m (`deep=True`). (Ending the grid at 1 Hz instead loses the f⁻⁵ tail and
///   gives 1.2e-5 less.)
#[test]
fn energy_flux_agrees_with_an_independent_quadrature_and_mhkit() {
    use wec_waves::spectrum::{wave_power_per_metre, Bretschneider};
    use wec_waves::Depth;
    let s = Bretschneider::new(2.5, 10.0).unwrap();
    let finite = wave_power_per_metre(&s, Depth::Finite(67.7), 1025.0, 9.81);
    let deep = wave_power_per_metre(&s, Depth::Infinite, 1025.0, 9.81);
    // Tolerances: the quadratures' and MHKiT's Riemann sum (~4e-9 between its grids).
    assert!((finite / 27329.324522 - 1.0).abs() < 1e-8, "{finite}");
    assert!((finite / 27329.324453 - 1.0).abs() < 1e-8, "{finite}");
    assert!((deep / 26284.857766 - 1.0).abs() < 1e-9, "{deep}");
    assert!((deep / 26284.857668 - 1.0).abs() < 1e-8, "{deep}");
}
