//! The studies behind docs/validation.md (hydraulic PTO section). Slow: `cargo test --release
//! -p wec-time --test hydraulic_studies -- --ignored --nocapture --test-threads 1`.

use wec_hydro::hemisphere::Hemisphere;
use wec_time::hydraulic::{
    coulomb_grid, optimize_g_over_r, par_map, run_hydraulic, GSearch, HydraulicConfig, RunSummary,
    ThermalOptions,
};
use wec_time::{
    Averaging, MemoryFunctions, MemoryOptions, Simulation, SimulationConfig, WaveInput,
};
use wec_waves::{discretise, Discretisation, PiersonMoskowitz};

fn mem(rho: f64) -> (Hemisphere, MemoryFunctions) {
    let h = Hemisphere::new(5.0, rho, 9.81).unwrap();
    let m = MemoryFunctions::compute(&h, &MemoryOptions::default()).unwrap();
    (h, m)
}

fn pm(hs: f64, te: f64, seed: u64) -> WaveInput {
    let s = PiersonMoskowitz::new(hs, te).unwrap();
    WaveInput::Components(discretise(&s, &Discretisation::chapter(), seed))
}

fn regular() -> WaveInput {
    WaveInput::regular(0.667, 2.0 * std::f64::consts::PI / 9.0, 0.0)
}

fn sim(h: &Hemisphere, m: &MemoryFunctions, w: &WaveInput, dur: f64, warm: f64) -> Simulation {
    let dt = 0.1;
    let rec = if warm > 0.0 {
        (warm / dt).round() as usize
    } else {
        (dur / dt).round() as usize
    };
    let cfg = SimulationConfig {
        dt,
        duration: dur,
        averaging: Averaging::From(warm),
        record_every: rec,
        ..Default::default()
    };
    Simulation::with_memory(h, m, w, &cfg).unwrap()
}

fn ms(x: &[f64]) -> (f64, f64) {
    let n = x.len() as f64;
    let m = x.iter().sum::<f64>() / n;
    (
        m,
        (x.iter().map(|a| (a - m).powi(2)).sum::<f64>() / (n - 1.0).max(1.0)).sqrt(),
    )
}

fn row(tag: &str, s: &RunSummary, scale: f64) {
    println!(
        "| {tag} | {:.2} | {:.2} | {:.1} | {:.1} | {:.2} | {:.3} | {:.2} |",
        s.mean_power / scale,
        s.machine_power / scale,
        100.0 * s.machine_power_std_ratio(),
        s.p1_mean / 1e5,
        s.p2_mean / 1e5,
        s.held_fraction,
        s.max_displacement
    );
}

/// ρ and seed sensitivity of §3.7.5; R, V0, window sensitivity of §3.7.6.
#[test]
#[ignore]
fn sensitivity_tables() {
    println!("## §3.7.5, Hs = 1.5 m, ρ sensitivity (8 seeds)");
    for rho in [1000.0, 1020.0, 1025.0] {
        let (h, m) = mem(rho);
        let cfg = HydraulicConfig::chapter_3_7_5();
        let seeds: Vec<u64> = (1..=8).collect();
        let r = par_map(
            &seeds,
            |&s| {
                Ok(run_hydraulic(
                    &sim(&h, &m, &pm(1.5, 11.0, s), 7200.0, 0.0),
                    &cfg,
                    0,
                    1,
                    &ThermalOptions::default(),
                )?
                .summary)
            },
            None,
        )
        .unwrap();
        let p: Vec<f64> = r.iter().map(|s| s.mean_power / 2.25e3).collect();
        let (a, b) = ms(&p);
        println!("rho {rho}: P/Hs² = {a:.3} ± {b:.3}");
    }
    let (h, m) = mem(1025.0);
    println!(
        "## §3.7.6 regular, V0 sensitivity (R, G at the chapter's values), 5-min warm-up + 30 min"
    );
    for v0 in [1.5, 2.5, 3.45, 5.17, 10.0, 30.0] {
        for (r, g) in [(1.0, 0.86e-6), (16.0, 7.7e-6)] {
            let cfg = HydraulicConfig::chapter_3_7_6(g, r, v0).unwrap();
            match run_hydraulic(
                &sim(&h, &m, &regular(), 2100.0, 300.0),
                &cfg,
                0,
                1,
                &ThermalOptions::default(),
            ) {
                Ok(run) => row(&format!("V0 = {v0}, R = {r}"), &run.summary, 1e3),
                Err(e) => println!("| V0 = {v0}, R = {r} | {e} |"),
            }
        }
    }
    println!("## §3.7.6 regular, window");
    for (warm, dur) in [
        (0.0, 1800.0),
        (300.0, 2100.0),
        (300.0, 1200.0),
        (300.0, 7500.0),
    ] {
        for (r, g) in [(1.0, 0.86e-6), (16.0, 7.7e-6)] {
            let cfg = HydraulicConfig::chapter_3_7_6(g, r, 3.45).unwrap();
            let run = run_hydraulic(
                &sim(&h, &m, &regular(), dur, warm),
                &cfg,
                0,
                1,
                &ThermalOptions::default(),
            )
            .unwrap();
            row(
                &format!("from {warm} s to {dur} s, R = {r}"),
                &run.summary,
                1e3,
            );
        }
    }
    println!("## §3.7.6 regular, ρ");
    for rho in [1000.0, 1020.0, 1025.0] {
        let (h, m) = mem(rho);
        for (r, g) in [(1.0, 0.86e-6), (16.0, 7.7e-6)] {
            let cfg = HydraulicConfig::chapter_3_7_6(g, r, 3.45).unwrap();
            let run = run_hydraulic(
                &sim(&h, &m, &regular(), 2100.0, 300.0),
                &cfg,
                0,
                1,
                &ThermalOptions::default(),
            )
            .unwrap();
            row(&format!("ρ = {rho}, R = {r}"), &run.summary, 1e3);
        }
    }
    println!("## §3.7.6 irregular, V0 and window (5 seeds)");
    for (v0, dur) in [
        (3.45, 1800.0),
        (5.17, 1800.0),
        (2.5, 1800.0),
        (3.45, 7200.0),
    ] {
        let mut out = String::new();
        for (r, g) in [(1.0, 0.7e-6), (16.0, 4.2e-6)] {
            let seeds: Vec<u64> = (1..=5).collect();
            let cfg = HydraulicConfig::chapter_3_7_6(g, r, v0).unwrap();
            let res = par_map(
                &seeds,
                |&s| {
                    Ok(run_hydraulic(
                        &sim(&h, &m, &pm(2.0, 9.0, s), dur, 0.0),
                        &cfg,
                        0,
                        1,
                        &ThermalOptions::default(),
                    )?
                    .summary)
                },
                None,
            )
            .unwrap();
            let p: Vec<f64> = res.iter().map(|s| s.mean_power / 4e3).collect();
            let (a, b) = ms(&p);
            out += &format!(" R = {r}: {a:.2} ± {b:.2};");
        }
        println!("V0 = {v0}, {dur} s:{out}");
    }
}

/// Fig. 3.17–3.19: G_opt, P, p1, ξmax/Aw against R (regular waves).
#[test]
#[ignore]
fn g_opt_against_r() {
    let (h, m) = mem(1025.0);
    let s = sim(&h, &m, &regular(), 2100.0, 300.0);
    let base = HydraulicConfig::chapter_3_7_6(1e-6, 1.0, 3.45).unwrap();
    let rs = [1.0, 1.5, 2.0, 3.0, 4.0, 6.0, 8.0, 12.0, 16.0, 24.0, 32.0];
    let search = GSearch {
        g_lo: 0.3e-6,
        g_hi: 40e-6,
        rel_tol: 2e-3,
    };
    let t = std::time::Instant::now();
    let opt = optimize_g_over_r(&s, &base, &rs, &search, &ThermalOptions::default(), None).unwrap();
    println!("({:?})", t.elapsed());
    println!("| R | G_opt (1e-6 s/kg) | P (kW) | p1 (bar) | ξmax/Aw | held | runs |");
    for o in &opt {
        println!(
            "| {} | {:.3} | {:.1} | {:.1} | {:.2} | {:.3} | {} |",
            o.r,
            o.g * 1e6,
            o.summary.mean_power / 1e3,
            o.summary.p1_mean / 1e5,
            o.summary.max_displacement / 0.667,
            o.summary.held_fraction,
            o.evaluations
        );
    }
}

/// Fig. 3.15: P/Hs² against Φ/Hs for Te = 5…13 s (15-min runs, Hs = 2 m, seed 1).
#[test]
#[ignore]
fn coulomb_curves() {
    let (h, m) = mem(1025.0);
    let hs = 2.0;
    let tes = [5.0, 7.0, 9.0, 11.0, 13.0];
    let sims: Vec<Simulation> = tes
        .iter()
        .map(|&te| sim(&h, &m, &pm(hs, te, 1), 900.0, 0.0))
        .collect();
    let forces: Vec<f64> = (1..=25).map(|k| k as f64 * 10e3 * hs).collect();
    let t = std::time::Instant::now();
    let g = coulomb_grid(&sims, &forces, 1.0, None).unwrap();
    println!("({:?})", t.elapsed());
    for (te, row) in tes.iter().zip(&g) {
        let best = row
            .iter()
            .max_by(|a, b| a.mean_power.total_cmp(&b.mean_power))
            .unwrap();
        println!(
            "Te = {te}: max P/Hs² = {:.2} kW/m² at Φ/Hs = {:.0} kN/m; curve: {}",
            best.mean_power / hs / hs / 1e3,
            best.force / hs / 1e3,
            row.iter()
                .map(|p| format!("{:.2}", p.mean_power / hs / hs / 1e3))
                .collect::<Vec<_>>()
                .join(" ")
        );
    }
}

/// Diagnostic for docs/validation.md: the chapter's p̄1, p̄2 and V0 are consistent only at
/// T̄ ≈ 562 K (Hs = 1.5 m) / 544 K (Hs = 4 m) for nitrogen; run at those temperatures to see
/// whether σ(P_m) then matches (the gas stiffness sets the smoothing).
#[test]
#[ignore]
fn implied_temperature_diagnostic() {
    let (h, m) = mem(1025.0);
    for (hs, t) in [(1.5, 562.0), (4.0, 544.0), (1.5, 300.0)] {
        let cfg = HydraulicConfig::chapter_3_7_5()
            .with_gas_temperature(t)
            .unwrap();
        let seeds: Vec<u64> = (1..=8).collect();
        let r = par_map(
            &seeds,
            |&s| {
                Ok(run_hydraulic(
                    &sim(&h, &m, &pm(hs, 11.0, s), 7200.0, 0.0),
                    &cfg,
                    0,
                    1,
                    &ThermalOptions::default(),
                )?
                .summary)
            },
            None,
        )
        .unwrap();
        let f = |g: &dyn Fn(&RunSummary) -> f64| ms(&r.iter().map(g).collect::<Vec<_>>());
        let (p, ps) = f(&|s| s.mean_power / hs / hs / 1e3);
        let (sd, sds) = f(&|s| 100.0 * s.machine_power_std_ratio());
        let (p1, _) = f(&|s| s.p1_mean / 1e5);
        let (p2, _) = f(&|s| s.p2_mean / 1e5);
        println!("Hs = {hs}, T = {t} K: P/Hs² = {p:.3} ± {ps:.3}, σ(Pm) = {sd:.2} ± {sds:.2} %, p1 = {p1:.1}, p2 = {p2:.2}");
    }
}

/// Figs 3.22–3.24: P/Hs² against G for several R at Te = 7, 9, 11 s (Hs = 2 m, 30 min,
/// seed 1); the best R > 1 against the best R = 1 (the chapter's gain of 2.3–2.8).
#[test]
#[ignore]
fn fig3_22_24_grid() {
    let (h, m) = mem(1025.0);
    let base = HydraulicConfig::chapter_3_7_6(1e-6, 1.0, 3.45).unwrap();
    let rs = [1.0, 2.0, 4.0, 8.0, 16.0];
    let gs: Vec<f64> = (0..12)
        .map(|k| 0.3e-6 * (20.0f64 / 0.3).powf(k as f64 / 11.0))
        .collect();
    let t0 = std::time::Instant::now();
    for te in [7.0, 9.0, 11.0] {
        let s = sim(&h, &m, &pm(2.0, te, 1), 1800.0, 0.0);
        let grid =
            wec_time::hydraulic::grid_r_g(&s, &base, &rs, &gs, &ThermalOptions::default(), None)
                .unwrap();
        println!(
            "Te = {te} s: G (1e-6) = {}",
            gs.iter()
                .map(|g| format!("{:.2}", g * 1e6))
                .collect::<Vec<_>>()
                .join(" ")
        );
        let mut best = Vec::new();
        for (r, row) in rs.iter().zip(&grid) {
            let p: Vec<f64> = row.iter().map(|s| s.mean_power / 4e3).collect();
            let (k, pmax) =
                p.iter()
                    .enumerate()
                    .fold((0, f64::MIN), |a, (k, &v)| if v > a.1 { (k, v) } else { a });
            best.push(pmax);
            println!(
                "  R = {r}: {} (max {pmax:.2} at G = {:.2}e-6)",
                p.iter()
                    .map(|v| format!("{v:.2}"))
                    .collect::<Vec<_>>()
                    .join(" "),
                gs[k] * 1e6
            );
        }
        let b = best.iter().skip(1).cloned().fold(f64::MIN, f64::max);
        println!("  gain best(R > 1) / best(R = 1) = {:.2}", b / best[0]);
    }
    println!("grid wall time {:?}", t0.elapsed());
}

#[test]
#[ignore]
fn thermal_failures() {
    let (h, m) = mem(1025.0);
    let rs = [1.0, 2.0, 4.0, 8.0, 16.0];
    let gs: Vec<f64> = (0..12)
        .map(|k| 0.3e-6 * (20.0f64 / 0.3).powf(k as f64 / 11.0))
        .collect();
    let opts = ThermalOptions {
        accept_tolerance: 1e9,
        ..Default::default()
    };
    for te in [7.0] {
        let s = sim(&h, &m, &pm(2.0, te, 1), 1800.0, 0.0);
        for &r in &rs {
            for &g in &gs {
                let cfg = HydraulicConfig::chapter_3_7_6(g, r, 3.45).unwrap();
                let run = run_hydraulic(&s, &cfg, 0, 1, &opts).unwrap();
                if !run.thermal.converged {
                    println!(
                        "Te {te} R {r} G {g:.3e}: P = {:.2}",
                        run.summary.mean_power / 4e3
                    );
                    for it in &run.thermal.history {
                        println!(
                            "   start dp {:.2} bar -> T ({:.2}, {:.2}) dp {:.2}",
                            (it.initial.p1 - it.initial.p2) / 1e5,
                            it.averages.t1_mean,
                            it.averages.t2_mean,
                            it.averages.dp_mean / 1e5
                        );
                    }
                }
            }
        }
    }
}
