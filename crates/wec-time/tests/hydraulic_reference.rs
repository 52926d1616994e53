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
