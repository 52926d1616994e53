//! Exploratory runs of the reference integrator (tests/hydraulic_support); `--ignored`.

mod hydraulic_support;

use hydraulic_support::*;
use wec_hydro::hemisphere::Hemisphere;
use wec_time::hydraulic::{HydraulicConfig, ThermalOptions};
use wec_waves::WaveComponents;

#[test]
#[ignore]
fn explore_3_7_5() {
    let h = Hemisphere::new(5.0, 1025.0, 9.81).unwrap();
    let cfg = HydraulicConfig::chapter_3_7_5();
    for &hs in &[1.5, 4.0] {
        let waves = pm_sea(hs, 11.0, 1);
        let t0 = std::time::Instant::now();
        let sol = run_hydraulic(
            &h,
            &waves,
            cfg,
            &RefSettings::default(),
            &ThermalOptions::default(),
        )
        .unwrap();
        let s = sol.output;
        println!(
            "Hs={hs} iters={} time={:?}",
            sol.history.len(),
            t0.elapsed()
        );
        for it in &sol.history {
            println!("   {:?}", it.averages);
        }
        println!("  P/Hs2={:.3} kW/m2 Pm/Hs2={:.3} sd={:.2}% p1={:.1} p2={:.1} T1={:.1} T2={:.1} held={:.3} xmax={:.2} bal={:.2e}",
            s.mean_power/hs/hs/1e3, s.machine_power/hs/hs/1e3, 100.0*s.machine_power_std/s.machine_power,
            s.p1_mean/1e5, s.p2_mean/1e5, s.t1_mean, s.t2_mean, s.held_fraction, s.max_displacement, s.energy_balance_error);
    }
}

#[test]
#[ignore]
fn explore_latching_regular() {
    let h = Hemisphere::new(5.0, 1025.0, 9.81).unwrap();
    let waves = WaveComponents::regular(0.667, 2.0 * std::f64::consts::PI / 9.0, 0.0);
    for &(r, g) in &[(1.0, 0.86e-6), (16.0, 7.7e-6)] {
        let cfg = HydraulicConfig::chapter_3_7_6(g, r, 3.45).unwrap();
        let set = RefSettings {
            duration: 1800.0 + 300.0,
            warmup: 300.0,
            ..Default::default()
        };
        let sol = run_hydraulic(&h, &waves, cfg, &set, &ThermalOptions::default()).unwrap();
        let s = sol.output;
        println!(
            "R={r} G={g}: P={:.2} kW Pm={:.2} p1={:.1} p2={:.1} held={:.3} xmax/Aw={:.2} iters={}",
            s.mean_power / 1e3,
            s.machine_power / 1e3,
            s.p1_mean / 1e5,
            s.p2_mean / 1e5,
            s.held_fraction,
            s.max_displacement / 0.667,
            sol.history.len()
        );
    }
}

fn line(tag: &str, s: &RefSummary, scale: f64) {
    println!(
        "{tag}: P={:.3} Pm={:.3} sd={:.2}% p1={:.1} p2={:.1} T=({:.1},{:.1}) held={:.3} xmax={:.2} bal={:.1e}",
        s.mean_power / scale,
        s.machine_power / scale,
        100.0 * s.machine_power_std / s.machine_power,
        s.p1_mean / 1e5,
        s.p2_mean / 1e5,
        s.t1_mean,
        s.t2_mean,
        s.held_fraction,
        s.max_displacement,
        s.energy_balance_error
    );
}

#[test]
#[ignore]
fn explore_convergence() {
    let h = Hemisphere::new(5.0, 1025.0, 9.81).unwrap();
    let cfg = HydraulicConfig::chapter_3_7_5();
    let waves = pm_sea(1.5, 11.0, 1);
    for &(dt, ns, mem) in &[
        (0.1, 2, 40.0),
        (0.1, 8, 40.0),
        (0.05, 2, 40.0),
        (0.025, 2, 40.0),
        (0.1, 2, 20.0),
        (0.1, 2, 60.0),
        (0.2, 2, 40.0),
    ] {
        let set = RefSettings {
            dt,
            substeps: ns,
            memory: mem,
            ..Default::default()
        };
        let sol = run_hydraulic(&h, &waves, cfg, &set, &ThermalOptions::default()).unwrap();
        line(
            &format!("dt={dt} ns={ns} mem={mem}"),
            &sol.output,
            1.5 * 1.5 * 1e3,
        );
    }
    let w = WaveComponents::regular(0.667, 2.0 * std::f64::consts::PI / 9.0, 0.0);
    for &(r, g) in &[(1.0, 0.86e-6), (16.0, 7.7e-6)] {
        let cfg = HydraulicConfig::chapter_3_7_6(g, r, 3.45).unwrap();
        for &(dt, ns) in &[(0.1, 2), (0.05, 2), (0.025, 4), (0.2, 2)] {
            let set = RefSettings {
                dt,
                substeps: ns,
                duration: 2100.0,
                warmup: 300.0,
                ..Default::default()
            };
            let sol = run_hydraulic(&h, &w, cfg, &set, &ThermalOptions::default()).unwrap();
            line(&format!("R={r} dt={dt} ns={ns}"), &sol.output, 1e3);
        }
    }
}

#[test]
#[ignore]
fn explore_sensitivity() {
    let w = WaveComponents::regular(0.667, 2.0 * std::f64::consts::PI / 9.0, 0.0);
    for &rho in &[1000.0, 1020.0, 1025.0] {
        let h = Hemisphere::new(5.0, rho, 9.81).unwrap();
        for &(r, g) in &[(1.0, 0.86e-6), (16.0, 7.7e-6)] {
            let cfg = HydraulicConfig::chapter_3_7_6(g, r, 3.45).unwrap();
            let set = RefSettings {
                duration: 2100.0,
                warmup: 300.0,
                ..Default::default()
            };
            let sol = run_hydraulic(&h, &w, cfg, &set, &ThermalOptions::default()).unwrap();
            line(&format!("rho={rho} R={r}"), &sol.output, 1e3);
        }
    }
    let h = Hemisphere::new(5.0, 1025.0, 9.81).unwrap();
    for &v0 in &[1.5, 2.5, 3.45, 5.17, 10.0, 30.0, 100.0] {
        for &(r, g) in &[(1.0, 0.86e-6), (16.0, 7.7e-6)] {
            let cfg = HydraulicConfig::chapter_3_7_6(g, r, v0).unwrap();
            let set = RefSettings {
                duration: 2100.0,
                warmup: 300.0,
                ..Default::default()
            };
            match run_hydraulic(&h, &w, cfg, &set, &ThermalOptions::default()) {
                Ok(sol) => line(&format!("V0={v0} R={r}"), &sol.output, 1e3),
                Err(e) => println!("V0={v0} R={r}: {e}"),
            }
        }
    }
    for &(warm, dur) in &[(0.0, 1800.0), (300.0, 900.0), (300.0, 7200.0)] {
        for &(r, g) in &[(1.0, 0.86e-6), (16.0, 7.7e-6)] {
            let cfg = HydraulicConfig::chapter_3_7_6(g, r, 3.45).unwrap();
            let set = RefSettings {
                duration: warm + dur,
                warmup: warm,
                ..Default::default()
            };
            let sol = run_hydraulic(&h, &w, cfg, &set, &ThermalOptions::default()).unwrap();
            line(&format!("warm={warm} window={dur} R={r}"), &sol.output, 1e3);
        }
    }
}

#[test]
#[ignore]
fn explore_cutoff_and_optimum() {
    let h = Hemisphere::new(5.0, 1025.0, 9.81).unwrap();
    let w = WaveComponents::regular(0.667, 2.0 * std::f64::consts::PI / 9.0, 0.0);
    for &wmax in &[3.0, 5.0] {
        for &(r, g) in &[(1.0, 0.86e-6), (16.0, 7.7e-6)] {
            let cfg = HydraulicConfig::chapter_3_7_6(g, r, 3.45).unwrap();
            let set = RefSettings {
                duration: 2100.0,
                warmup: 300.0,
                omega_max: Some(wmax),
                ..Default::default()
            };
            let sol = run_hydraulic(&h, &w, cfg, &set, &ThermalOptions::default()).unwrap();
            line(&format!("wmax={wmax} R={r}"), &sol.output, 1e3);
        }
    }
    for &r in &[1.0, 16.0] {
        let set = RefSettings {
            duration: 2100.0,
            warmup: 300.0,
            ..Default::default()
        };
        let m = wec_time::hydraulic::optimize_control_g(
            |g| {
                let cfg = HydraulicConfig::chapter_3_7_6(g, r, 3.45)?;
                let sol = run_hydraulic(&h, &w, cfg, &set, &ThermalOptions::default())?;
                println!("   R={r} G={g:.4e} P={:.2}", sol.output.mean_power / 1e3);
                Ok(sol.output.mean_power)
            },
            0.2e-6,
            30e-6,
            1e-3,
        )
        .unwrap();
        println!(
            "R={r}: Gopt={:.4e} P={:.2} kW evals={}",
            m.x,
            m.value / 1e3,
            m.evaluations
        );
    }
}

#[test]
#[ignore]
fn explore_irregular_latching() {
    let h = Hemisphere::new(5.0, 1025.0, 9.81).unwrap();
    for &(r, g) in &[(1.0, 0.7e-6), (16.0, 4.2e-6)] {
        for seed in 1..=5 {
            let waves = pm_sea(2.0, 9.0, seed);
            let cfg = HydraulicConfig::chapter_3_7_6(g, r, 3.45).unwrap();
            let set = RefSettings {
                duration: 1800.0,
                ..Default::default()
            };
            let sol = run_hydraulic(&h, &waves, cfg, &set, &ThermalOptions::default()).unwrap();
            line(&format!("irr R={r} seed={seed}"), &sol.output, 4e3);
        }
    }
}

#[test]
#[ignore]
fn explore_seeds_3_7_5() {
    let h = Hemisphere::new(5.0, 1025.0, 9.81).unwrap();
    let cfg = HydraulicConfig::chapter_3_7_5();
    for &hs in &[1.5, 4.0] {
        for seed in 1..=8 {
            let waves = pm_sea(hs, 11.0, seed);
            let sol = run_hydraulic(
                &h,
                &waves,
                cfg,
                &RefSettings::default(),
                &ThermalOptions::default(),
            )
            .unwrap();
            line(&format!("Hs={hs} seed={seed}"), &sol.output, hs * hs * 1e3);
        }
    }
}

#[test]
#[ignore]
fn explore_naive_events() {
    let h = Hemisphere::new(5.0, 1025.0, 9.81).unwrap();
    let w = WaveComponents::regular(0.667, 2.0 * std::f64::consts::PI / 9.0, 0.0);
    for &ns in &[1, 2, 10] {
        for &(r, g) in &[(1.0, 0.86e-6), (16.0, 7.7e-6)] {
            let cfg = HydraulicConfig::chapter_3_7_6(g, r, 3.45).unwrap();
            let set = RefSettings {
                duration: 2100.0,
                warmup: 300.0,
                substeps: ns,
                naive_events: true,
                ..Default::default()
            };
            let sol = run_hydraulic(&h, &w, cfg, &set, &ThermalOptions::default()).unwrap();
            line(&format!("naive ns={ns} R={r}"), &sol.output, 1e3);
        }
    }
    let cfg = HydraulicConfig::chapter_3_7_5();
    let waves = pm_sea(1.5, 11.0, 1);
    for &ns in &[1, 10] {
        let set = RefSettings {
            substeps: ns,
            naive_events: true,
            ..Default::default()
        };
        let sol = run_hydraulic(&h, &waves, cfg, &set, &ThermalOptions::default()).unwrap();
        line(&format!("naive ns={ns} 3.7.5"), &sol.output, 2.25e3);
    }
}

#[test]
#[ignore]
fn explore_fig3_15() {
    let h = Hemisphere::new(5.0, 1025.0, 9.81).unwrap();
    let hs = 2.0;
    for &te in &[5.0, 7.0, 9.0, 11.0, 13.0] {
        let waves = pm_sea(hs, te, 1);
        let mut row = String::new();
        for k in 1..=12 {
            let phi_hs = 20e3 * k as f64;
            let set = RefSettings {
                duration: 900.0,
                ..Default::default()
            };
            let s = simulate(
                &h,
                &waves,
                RefPto::Coulomb {
                    force: phi_hs * hs,
                    r: 1.0,
                },
                &set,
            )
            .unwrap();
            row += &format!(" {:.2}", s.mean_power / hs / hs / 1e3);
        }
        println!("Te={te}: {row}");
    }
}

/// What-if: the converged charge, but the run starts from a different gas state (e.g. both
/// accumulators at the same pressure) and the average includes the start-up.
#[test]
#[ignore]
fn explore_cold_start() {
    let h = Hemisphere::new(5.0, 1025.0, 9.81).unwrap();
    let w = WaveComponents::regular(0.667, 2.0 * std::f64::consts::PI / 9.0, 0.0);
    for &(r, g) in &[(1.0, 0.86e-6), (16.0, 7.7e-6)] {
        let cfg = HydraulicConfig::chapter_3_7_6(g, r, 3.45).unwrap();
        let set = RefSettings {
            duration: 2100.0,
            warmup: 300.0,
            ..Default::default()
        };
        let sol = run_hydraulic(&h, &w, cfg, &set, &ThermalOptions::default()).unwrap();
        let acc = cfg.accumulators;
        let charge = sol.charge;
        // HP gas volume at which p1 − p2 = frac · Δp̄ (bisection on V1).
        let dp_mean = sol.output.p1_mean - sol.output.p2_mean;
        for &frac in &[0.0, 0.25, 0.5, 1.0] {
            let (mut lo, mut hi) = (1e-6, acc.v0 - 1e-6);
            for _ in 0..200 {
                let mid = 0.5 * (lo + hi);
                let (p1, p2) = acc.pressures(&charge, mid);
                if p1 - p2 > frac * dp_mean {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            let vol1 = 0.5 * (lo + hi);
            for &dur in &[1800.0, 7200.0] {
                let s = simulate(
                    &h,
                    &w,
                    RefPto::Hydraulic {
                        config: cfg,
                        charge,
                        vol1,
                    },
                    &RefSettings {
                        duration: dur,
                        ..Default::default()
                    },
                )
                .unwrap();
                line(
                    &format!("R={r} start dp={frac}·mean, window 0..{dur}"),
                    &s,
                    1e3,
                );
            }
        }
    }
}

#[test]
#[ignore]
fn explore_thermal_history() {
    let h = Hemisphere::new(5.0, 1025.0, 9.81).unwrap();
    let waves = pm_sea(2.0, 9.0, 1);
    let cfg = HydraulicConfig::chapter_3_7_6(4.2e-6, 16.0, 3.45).unwrap();
    let set = RefSettings {
        duration: 1800.0,
        ..Default::default()
    };
    let opts = ThermalOptions {
        max_iterations: 12,
        accept_tolerance: 100.0,
        ..Default::default()
    };
    let sol = run_hydraulic(&h, &waves, cfg, &set, &opts).unwrap();
    for it in &sol.history {
        println!(
            "init dp={:.2} bar p1={:.1} -> T=({:.2},{:.2}) dp={:.2}",
            (it.initial.p1 - it.initial.p2) / 1e5,
            it.initial.p1 / 1e5,
            it.averages.t1_mean,
            it.averages.t2_mean,
            it.averages.dp_mean / 1e5
        );
    }
}
