//! The hydraulic summary comes from the solver's own states, whatever is recorded: a run that
//! records only its first and last samples gives the same summary as one that records every
//! step (the state at the start of the averaging window, the largest HP pressure).

use wec_hydro::hemisphere::Hemisphere;
use wec_time::hydraulic::{run_once, HydraulicConfig, HydraulicPto, STATE_P1};
use wec_time::{
    Averaging, MemoryFunctions, MemoryOptions, Simulation, SimulationConfig, WaveInput,
};
use wec_waves::components::{discretise, Discretisation};
use wec_waves::spectrum::PiersonMoskowitz;

#[test]
fn summary_does_not_depend_on_what_is_recorded() {
    let h = Hemisphere::new(5.0, 1025.0, 9.81).unwrap();
    let mem = MemoryFunctions::compute(&h, &MemoryOptions::default()).unwrap();
    let pm = PiersonMoskowitz::new(1.5, 11.0).unwrap();
    let wave = WaveInput::Components(discretise(&pm, &Discretisation::chapter(), 1));
    let cfg = HydraulicConfig::chapter_3_7_5();
    let acc = cfg.accumulators;
    let init = acc.state_at(1.1e7, 300.0, 300.0).unwrap();
    let charge = acc.charge_for(&init);
    let pto = HydraulicPto::on_dof(1, 0, cfg, charge, init.vol1).unwrap();
    let sim_with = |record_every: usize| {
        let c = SimulationConfig {
            duration: 900.0,
            averaging: Averaging::From(300.0),
            record_every,
            ..Default::default()
        };
        Simulation::with_memory(&h, &mem, &wave, &c).unwrap()
    };
    let (all, r_all) = run_once(&sim_with(1), &pto).unwrap();
    let (few, r_few) = run_once(&sim_with(usize::MAX), &pto).unwrap();
    assert_eq!(r_few.series.len(), 2);
    assert_eq!(all.mean_power, few.mean_power);
    assert_eq!(all.t1_mean, few.t1_mean);
    assert_eq!(all.p1_max, few.p1_max);
    // The largest p1 equals the largest of the recorded samples of the window.
    let ts = &r_all.series;
    let p1_rec = ts
        .time
        .iter()
        .zip(&ts.pto_states[STATE_P1])
        .filter(|(&t, _)| t >= 300.0 - 1e-9)
        .map(|(_, &p)| p)
        .fold(f64::NEG_INFINITY, f64::max);
    assert_eq!(all.p1_max, p1_rec);
    assert!(all.mean_power > 0.0 && all.p1_max > 0.0);
}
