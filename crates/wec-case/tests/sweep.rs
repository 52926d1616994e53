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
