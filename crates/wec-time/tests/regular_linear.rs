//! Linear PTO in regular waves: the steady-state time-domain mean power against the
//! frequency-domain (3.30) over T* = 4…12 for C* = 0.5, 1, 2, with and without a PTO spring
//! (issue 3, "Done when"; chapter Fig. 3.8 setting, hemisphere a = 5 m).

use wec_hydro::hemisphere::Hemisphere;
use wec_time::{
    Averaging, LinearPto, MemoryFunctions, MemoryOptions, Simulation, SimulationConfig, WaveInput,
};

#[test]
fn regular_wave_power_matches_frequency_domain_within_half_a_percent() {
    let h = Hemisphere::new(5.0, 1025.0, 9.81).unwrap();
    let mem = MemoryFunctions::compute(&h, &MemoryOptions::default()).unwrap();
    let cs = h.c_star_scale();
    let mut worst = (0.0f64, String::new());
    let mut worst_balance = 0.0f64;
    // K = 0 (Fig. 3.8) and a spring of half the hydrostatic stiffness.
    for &kspring in &[0.0, 0.5 * h.stiffness()] {
        for &cstar in &[0.5, 1.0, 2.0] {
            for tstar in [4.0, 5.0, 6.0, 7.0, 8.0, 9.0, 10.0, 11.0, 12.0] {
                let w = h.omega_from_t_star(tstar);
                let wave = WaveInput::regular(1.0, w, 0.0);
                // Default dt = 0.1 s; 20 s ramp; average over whole periods after 200 s,
                // when the transient from rest has decayed.
                let cfg = SimulationConfig {
                    duration: 400.0,
                    ramp: Some(20.0),
                    averaging: Averaging::WholePeriodsAfter(200.0),
                    ..Default::default()
                };
                let sim = Simulation::with_memory(&h, &mem, &wave, &cfg).unwrap();
                let pto = LinearPto::single(cstar * cs, kspring).unwrap();
                let r = sim.run(&pto).unwrap();
                let s = &r.summary;
                let fd = s.frequency_domain_power.unwrap();
                let e = (s.mean_pto_power / fd - 1.0).abs();
                if e > worst.0 {
                    worst = (e, format!("K = {kspring:e}, C* = {cstar}, T* = {tstar}"));
                }
                worst_balance =
                    worst_balance.max((s.mean_absorbed_power / s.mean_pto_power - 1.0).abs());
            }
        }
    }
    eprintln!(
        "worst relative error {:.3e} at {}; worst energy balance {worst_balance:.2e}",
        worst.0, worst.1
    );
    assert!(worst.0 < 5e-3, "{worst:?}");
    // Mean absorbed power (3.28) equals mean PTO power (3.29).
    assert!(worst_balance < 5e-3);
}

/// The same at the resonance of Fig. 3.8 with the time step halved: the error is that of the
/// quadrature and the window, not of the time step.
#[test]
fn regular_wave_power_converges_with_dt() {
    let h = Hemisphere::new(5.0, 1025.0, 9.81).unwrap();
    let mem = MemoryFunctions::compute(&h, &MemoryOptions::default()).unwrap();
    let w = h.omega_from_t_star(4.0);
    let wave = WaveInput::regular(1.0, w, 0.0);
    let pto = LinearPto::single(h.c_star_scale(), 0.0).unwrap();
    let mut errs = Vec::new();
    for dt in [0.2, 0.1, 0.05] {
        let cfg = SimulationConfig {
            dt,
            duration: 400.0,
            ramp: Some(20.0),
            memory_window: Some(30.0),
            averaging: Averaging::WholePeriodsAfter(200.0),
            ..Default::default()
        };
        let r = Simulation::with_memory(&h, &mem, &wave, &cfg)
            .unwrap()
            .run(&pto)
            .unwrap();
        let fd = r.summary.frequency_domain_power.unwrap();
        errs.push((r.summary.mean_pto_power / fd - 1.0).abs());
    }
    eprintln!("T* = 4 errors at dt = 0.2, 0.1, 0.05: {errs:?}");
    assert!(
        errs[0] < 2e-3 && errs[1] < 5e-4 && errs[2] < 5e-4,
        "{errs:?}"
    );
}
