//! The chapter's numbers for the hydraulic PTO (MODEL.md §8; chapter §3.7.5–3.7.6), hemisphere
//! a = 5 m, ρ = 1025 kg/m³, g = 9.81 m/s², dt = 0.1 s, the chapter's 225-component PM.
//!
//! Where `wec` does not reproduce a chapter value the test asserts what the physics and the
//! numerics do guarantee, and docs/validation.md explains the difference (not tuned).

use wec_hydro::hemisphere::Hemisphere;
use wec_time::hydraulic::{
    optimize_g_for_r, par_map, run_hydraulic, GSearch, HydraulicConfig, RunSummary, ThermalOptions,
};
use wec_time::{
    Averaging, MemoryFunctions, MemoryOptions, Simulation, SimulationConfig, WaveInput,
};
use wec_waves::{discretise, Discretisation, PiersonMoskowitz};

const RHO: f64 = 1025.0;
const G: f64 = 9.81;

fn hemisphere() -> (Hemisphere, MemoryFunctions) {
    let h = Hemisphere::new(5.0, RHO, G).unwrap();
    let m = MemoryFunctions::compute(&h, &MemoryOptions::default()).unwrap();
    (h, m)
}

fn pm(hs: f64, te: f64, seed: u64) -> WaveInput {
    let s = PiersonMoskowitz::new(hs, te).unwrap();
    WaveInput::Components(discretise(&s, &Discretisation::chapter(), seed))
}

fn sim(
    h: &Hemisphere,
    m: &MemoryFunctions,
    w: &WaveInput,
    duration: f64,
    warmup: f64,
) -> Simulation {
    let dt = 0.1;
    let cfg = SimulationConfig {
        dt,
        duration,
        averaging: Averaging::From(warmup),
        // Record only what the averaging window needs (its start and the end).
        record_every: if warmup > 0.0 {
            (warmup / dt).round() as usize
        } else {
            (duration / dt).round() as usize
        },
        ..Default::default()
    };
    Simulation::with_memory(h, m, w, &cfg).unwrap()
}

fn mean_sd(x: &[f64]) -> (f64, f64) {
    let n = x.len() as f64;
    let m = x.iter().sum::<f64>() / n;
    let v = x.iter().map(|a| (a - m).powi(2)).sum::<f64>() / (n - 1.0);
    (m, v.sqrt())
}

/// §3.7.5 (Fig. 3.16): 2-hour runs over 8 seeds.
fn section_3_7_5(hs: f64) -> Vec<RunSummary> {
    let (h, m) = hemisphere();
    let cfg = HydraulicConfig::chapter_3_7_5();
    let seeds: Vec<u64> = (1..=8).collect();
    par_map(
        &seeds,
        |&seed| {
            let s = sim(&h, &m, &pm(hs, 11.0, seed), 7200.0, 0.0);
            Ok(run_hydraulic(&s, &cfg, 0, 1, &ThermalOptions::default())?.summary)
        },
        None,
    )
    .unwrap()
}

fn check_3_7_5(hs: f64, p_chapter: f64, pm_chapter: f64, sd_chapter: f64, p1_ch: f64, p2_ch: f64) {
    let runs = section_3_7_5(hs);
    let hs2 = hs * hs * 1e3;
    let p: Vec<f64> = runs.iter().map(|s| s.mean_power / hs2).collect();
    let pmach: Vec<f64> = runs.iter().map(|s| s.machine_power / hs2).collect();
    let sd: Vec<f64> = runs
        .iter()
        .map(|s| 100.0 * s.machine_power_std_ratio())
        .collect();
    let p1: Vec<f64> = runs.iter().map(|s| s.p1_mean / 1e5).collect();
    let p2: Vec<f64> = runs.iter().map(|s| s.p2_mean / 1e5).collect();
    let (pm_, ps) = mean_sd(&p);
    let (mm, ms) = mean_sd(&pmach);
    let (sm, ss) = mean_sd(&sd);
    let (p1m, p1s) = mean_sd(&p1);
    let (p2m, p2s) = mean_sd(&p2);
    println!("Hs = {hs} m, 8 seeds (mean ± sd):");
    println!("  P/Hs²   {pm_:.3} ± {ps:.3} kW/m² (chapter {p_chapter})");
    println!("  Pm/Hs²  {mm:.3} ± {ms:.3} kW/m² (chapter {pm_chapter})");
    println!("  σ(Pm)   {sm:.2} ± {ss:.2} % (chapter {sd_chapter})");
    println!("  p1      {p1m:.1} ± {p1s:.1} bar (chapter {p1_ch}); p2 {p2m:.2} ± {p2s:.2} bar (chapter {p2_ch})");
    for s in &runs {
        // Energy: P̄ = P̄_m + ΔU/Δt (to 1 %; the integration gives ~1e-8).
        assert!(s.energy_balance_error.abs() < 0.01, "{s:?}");
        // Temperatures at the target (iteration tolerance 0.5 K).
        assert!((s.t1_mean - 300.0).abs() <= 0.5 && (s.t2_mean - 300.0).abs() <= 0.5);
        // Over 2 h the machine takes what the ram pumps: q̄_m = q̄ to the storage change.
        assert!((s.machine_flow_mean / s.ram_flow_mean - 1.0).abs() < 0.01);
    }
    assert!(
        (pm_ / p_chapter - 1.0).abs() < 0.05,
        "P/Hs² {pm_} vs {p_chapter}"
    );
    assert!(
        (mm / pm_chapter - 1.0).abs() < 0.05,
        "Pm/Hs² {mm} vs {pm_chapter}"
    );
}

#[test]
fn section_3_7_5_hs_1_5() {
    check_3_7_5(1.5, 10.21, 10.25, 8.11, 127.4, 15.6);
}

#[test]
fn section_3_7_5_hs_4() {
    check_3_7_5(4.0, 10.17, 10.20, 29.3, 301.0, 11.1);
}

/// The bound `ρ g³ Aw² / (4 ω³)` (3.41, deep water) for Aw = 0.667 m, T = 9 s: the chapter's
/// "315 kW" needs ρ ≈ 1020 kg/m³ at g = 9.81 m/s² (it is 316.3 kW at ρ = 1025).
#[test]
fn latching_bound_and_density() {
    let w = 2.0 * std::f64::consts::PI / 9.0;
    let bound = |rho: f64| rho * G.powi(3) * 0.667f64.powi(2) / (4.0 * w.powi(3));
    assert!((bound(1025.0) / 1e3 - 316.31).abs() < 0.01);
    assert!((bound(1020.0) / 1e3 - 314.77).abs() < 0.01);
    // 315 kW to the chapter's three figures ⇔ ρ ∈ [1019.2, 1022.4] kg/m³.
    let lo = 314.5e3 / bound(1.0);
    let hi = 315.5e3 / bound(1.0);
    assert!(
        (lo - 1019.2).abs() < 0.1 && (hi - 1022.4).abs() < 0.1,
        "{lo} {hi}"
    );
    // And the hemisphere model gives the same bound through |F_e|²/(8B) (3.37).
    let h = Hemisphere::new(5.0, 1020.0, G).unwrap();
    let fe = h.excitation_heave(w) * 0.667;
    let pmax = fe * fe / (8.0 * h.damping_heave(w));
    assert!((pmax / bound(1020.0) - 1.0).abs() < 1e-10);
}

/// §3.7.6, regular waves Aw = 0.667 m, T = 9 s (Figs 3.17–3.21): V0 = 3.45 m³ (not given by
/// the chapter), 30-min average after a 5-min warm-up. The optimal G for R = 1 and R = 16
/// agree with the chapter's 0.86e-6 and 7.7e-6 s/kg; the powers are higher than the chapter's
/// 55.0 and 206.1 kW (docs/validation.md: the chapter's averages include the start-up).
#[test]
fn latching_regular_optimal_g() {
    let (h, m) = hemisphere();
    let w = WaveInput::regular(0.667, 2.0 * std::f64::consts::PI / 9.0, 0.0);
    let s = sim(&h, &m, &w, 2100.0, 300.0);
    let base = HydraulicConfig::chapter_3_7_6(1e-6, 1.0, 3.45).unwrap();
    let bound =
        RHO * G.powi(3) * 0.667f64.powi(2) / (4.0 * (2.0 * std::f64::consts::PI / 9.0f64).powi(3));
    let search = GSearch {
        g_lo: 0.3e-6,
        g_hi: 30e-6,
        rel_tol: 2e-3,
    };
    let rs = [1.0, 16.0];
    let opt = par_map(
        &rs,
        |&r| optimize_g_for_r(&s, &base, r, &search, &ThermalOptions::default()),
        None,
    )
    .unwrap();
    for (o, (g_ch, p_ch)) in opt.iter().zip([(0.86e-6, 55.0), (7.7e-6, 206.1)]) {
        println!(
            "R = {}: G_opt = {:.3e} s/kg (chapter {g_ch:.2e}), P = {:.1} kW (chapter {p_ch}), \
             p1 = {:.1} bar, ξmax/Aw = {:.2}, held {:.3}, {} runs",
            o.r,
            o.g,
            o.summary.mean_power / 1e3,
            o.summary.p1_mean / 1e5,
            o.summary.max_displacement / 0.667,
            o.summary.held_fraction,
            o.evaluations
        );
        assert!((o.g / g_ch - 1.0).abs() < 0.05, "G_opt {} vs {g_ch}", o.g);
        assert!(o.summary.mean_power < bound);
        assert!(o.summary.energy_balance_error.abs() < 0.01);
    }
    // Latching multiplies the power (chapter: "by a factor up to about 3.8").
    let gain = opt[1].summary.mean_power / opt[0].summary.mean_power;
    println!("gain R=16 / R=1: {gain:.2} (chapter 206.1/55.0 = 3.75)");
    assert!(gain > 3.0 && gain < 4.5, "{gain}");
    // "this increase in absorbed power results mostly from larger floater oscillations …
    // rather than from greater pressure levels": p1 falls, ξmax grows.
    assert!(opt[1].summary.p1_mean < opt[0].summary.p1_mean);
    assert!(opt[1].summary.max_displacement > 4.0 * opt[0].summary.max_displacement);
}

/// §3.7.6, irregular Hs = 2 m, Te = 9 s, 30 min (Figs 3.23, 3.25, 3.26), 5 seeds: the gain of
/// latching (R = 16, G = 4.2e-6) over Coulomb damping (R = 1, G = 0.7e-6) is within the
/// chapter's 2.3–2.8.
#[test]
fn latching_irregular_gain() {
    let (h, m) = hemisphere();
    let seeds: Vec<u64> = (1..=5).collect();
    let cases: Vec<(u64, f64, f64)> = seeds
        .iter()
        .flat_map(|&s| [(s, 1.0, 0.7e-6), (s, 16.0, 4.2e-6)])
        .collect();
    let runs = par_map(
        &cases,
        |&(seed, r, g)| {
            let s = sim(&h, &m, &pm(2.0, 9.0, seed), 1800.0, 0.0);
            let cfg = HydraulicConfig::chapter_3_7_6(g, r, 3.45)?;
            Ok(run_hydraulic(&s, &cfg, 0, 1, &ThermalOptions::default())?.summary)
        },
        None,
    )
    .unwrap();
    let p1: Vec<f64> = runs.iter().step_by(2).map(|s| s.mean_power / 4e3).collect();
    let p16: Vec<f64> = runs
        .iter()
        .skip(1)
        .step_by(2)
        .map(|s| s.mean_power / 4e3)
        .collect();
    let (a, sa) = mean_sd(&p1);
    let (b, sb) = mean_sd(&p16);
    println!("R = 1: P/Hs² = {a:.2} ± {sa:.2} kW/m² (chapter 10.3); R = 16: {b:.2} ± {sb:.2} (chapter 28.5); gain {:.2}", b / a);
    for s in &runs {
        assert!(s.energy_balance_error.abs() < 0.01);
        assert!((s.t1_mean - 300.0).abs() <= 3.0 && (s.t2_mean - 300.0).abs() <= 3.0);
    }
    let gain = b / a;
    assert!((2.3..=2.8).contains(&gain), "gain {gain}");
}

/// dt → 0: the §3.7.5 and latching results converge (stick–slip events located exactly).
#[test]
fn results_converge_with_dt() {
    let (h, m) = hemisphere();
    let w = WaveInput::regular(0.667, 2.0 * std::f64::consts::PI / 9.0, 0.0);
    let cfg = HydraulicConfig::chapter_3_7_6(7.7e-6, 16.0, 3.45).unwrap();
    let mut p = Vec::new();
    for dt in [0.2, 0.1, 0.05] {
        let sc = SimulationConfig {
            dt,
            duration: 2100.0,
            averaging: Averaging::From(300.0),
            record_every: (300.0 / dt).round() as usize,
            ..Default::default()
        };
        let s = Simulation::with_memory(&h, &m, &w, &sc).unwrap();
        // Same charge and start for all steps: the charge found at dt = 0.1 s.
        p.push(s);
    }
    let run = run_hydraulic(&p[1], &cfg, 0, 1, &ThermalOptions::default()).unwrap();
    let powers: Vec<f64> = p
        .iter()
        .map(|s| {
            wec_time::hydraulic::run_once(s, &run.pto)
                .unwrap()
                .0
                .mean_power
        })
        .collect();
    println!("R = 16 regular: P(dt = 0.2, 0.1, 0.05) = {powers:?}");
    // Differences shrink with dt and are small at the chapter's step.
    let d1 = (powers[0] - powers[2]).abs() / powers[2];
    let d2 = (powers[1] - powers[2]).abs() / powers[2];
    assert!(d2 < 1e-3, "dt = 0.1 vs 0.05: {d2}");
    assert!(d2 <= d1, "{d1} {d2}");
}
