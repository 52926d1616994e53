//! Irregular waves: the chapter's 225-component Pierson–Moskowitz sea (§3.7.2; Hs = 2 m,
//! Te = 9 s, hemisphere a = 5 m, 2 hours at dt = 0.1 s) with a linear PTO (issue 3, "Done
//! when").

use std::sync::OnceLock;

use wec_hydro::hemisphere::Hemisphere;
use wec_time::{
    LinearPto, MemoryFunctions, MemoryOptions, RadiationMethod, Simulation, SimulationConfig,
    SimulationResult, WaveInput,
};
use wec_waves::components::{discretise, Discretisation};
use wec_waves::spectrum::PiersonMoskowitz;

fn hemisphere() -> &'static (Hemisphere, MemoryFunctions) {
    static H: OnceLock<(Hemisphere, MemoryFunctions)> = OnceLock::new();
    H.get_or_init(|| {
        let h = Hemisphere::new(5.0, 1025.0, 9.81).unwrap();
        let m = MemoryFunctions::compute(&h, &MemoryOptions::default()).unwrap();
        (h, m)
    })
}

fn sea(seed: u64) -> WaveInput {
    let pm = PiersonMoskowitz::new(2.0, 9.0).unwrap();
    WaveInput::Components(discretise(&pm, &Discretisation::chapter(), seed))
}

fn run(method: RadiationMethod, seed: u64) -> SimulationResult {
    let (h, mem) = hemisphere();
    let cfg = SimulationConfig {
        duration: 7200.0,
        radiation: method,
        ..Default::default()
    };
    let sim = Simulation::with_memory(h, mem, &sea(seed), &cfg).unwrap();
    // C* = 1 (C = ρ a^{5/2} g^{1/2}), no spring.
    sim.run(&LinearPto::single(h.c_star_scale(), 0.0).unwrap())
        .unwrap()
}

#[test]
fn irregular_power_matches_363_and_energy_balances() {
    let r = run(RadiationMethod::Convolution, 1);
    let s = &r.summary;
    let fd = s.frequency_domain_power.unwrap();
    let e = s.mean_pto_power / fd - 1.0;
    let bal = s.mean_absorbed_power / s.mean_pto_power - 1.0;
    eprintln!(
        "convolution: P = {:.6e} W, (3.63) = {fd:.6e} W, error {e:+.2e}, balance {bal:+.2e}, \
         averaged over [{}, {}] s, σ(P) = {:.4e} W, max |ξ| = {:.3} m",
        s.mean_pto_power,
        s.averaging_start,
        s.averaging_end,
        s.pto_power_std,
        s.max_displacement[0]
    );
    assert!(e.abs() < 0.01, "{e}");
    assert!(bal.abs() < 5e-3, "{bal}");
    assert_eq!(s.steps, 72_000);
    // The averaging window is a whole number of repeat periods 2π/Δω = 628.3 s.
    let tp = std::f64::consts::TAU / 0.01;
    let k = (s.averaging_end - s.averaging_start) / tp;
    assert!((k - k.round()).abs() * tp < 0.06, "{k}");
}

#[test]
fn state_space_reproduces_convolution_power() {
    let conv = run(RadiationMethod::Convolution, 1);
    let (h, mem) = hemisphere();
    let cfg = SimulationConfig {
        duration: 7200.0,
        radiation: RadiationMethod::StateSpace,
        ..Default::default()
    };
    let sim = Simulation::with_memory(h, mem, &sea(1), &cfg).unwrap();
    let ss = sim.state_space().unwrap();
    eprintln!(
        "state space: order {}, fit error {:.2e}, impulse error {:.2e}, stable {}, max |p| {:.3} 1/s",
        ss.order, ss.fit_error, ss.fits[0].impulse_error, ss.stable, ss.max_pole
    );
    assert!(ss.stable);
    assert!(ss.fit_error < 2e-3);
    let r = sim
        .run(&LinearPto::single(h.c_star_scale(), 0.0).unwrap())
        .unwrap();
    let e = r.summary.mean_pto_power / conv.summary.mean_pto_power - 1.0;
    eprintln!("state space vs convolution mean power: {e:+.2e}");
    assert!(e.abs() < 0.01, "{e}");
    // Stable: the response stays bounded like the convolution's.
    let ratio = r.summary.max_displacement[0] / conv.summary.max_displacement[0];
    assert!((ratio - 1.0).abs() < 0.01, "{ratio}");
}

#[test]
fn same_seed_is_bit_identical_and_independent_of_threads() {
    let a = run(RadiationMethod::Convolution, 7);
    let b = run(RadiationMethod::Convolution, 7);
    let pool = |n| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build()
            .unwrap()
    };
    let c = pool(1).install(|| run(RadiationMethod::Convolution, 7));
    let d = pool(2).install(|| {
        // Two runs concurrently in the pool: still identical.
        let (x, y) = rayon::join(
            || run(RadiationMethod::Convolution, 7),
            || run(RadiationMethod::Convolution, 7),
        );
        assert_eq!(x.series, y.series);
        x
    });
    for other in [&b, &c, &d] {
        assert_eq!(a.series, other.series);
        assert_eq!(a.summary, other.summary);
    }
    let bits = |r: &SimulationResult| {
        r.series.position[0]
            .iter()
            .map(|x| x.to_bits())
            .collect::<Vec<_>>()
    };
    assert_eq!(bits(&a), bits(&c));
    // A different seed gives a different realisation.
    let e = run(RadiationMethod::Convolution, 8);
    assert_ne!(a.series.position, e.series.position);
}
