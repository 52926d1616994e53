//! Fixed-charge accuracy of the two radiation models on the §3.7.5 hydraulic case (issue 12
//! item 1): the 2-hour run's mean absorbed power with the convolution at dt = 0.1 … 0.0125 s
//! (the dt → 0 reference) and with the state-space fit at dt = 0.1 … 0.025 s, the gas charge
//! of the convolution's Θ iteration at dt = 0.1 s held fixed for all; with the CPU time per
//! run at dt = 0.1 s (median of `reps`, nothing recorded).
//! Run: `cargo run --release -p wec-time --example ss_accuracy [-- reps]`.

use wec_hydro::hemisphere::Hemisphere;
use wec_time::hydraulic::{run_hydraulic, run_once, HydraulicConfig, HydraulicPto};
use wec_time::{
    Averaging, MemoryFunctions, MemoryOptions, RadiationMethod, Simulation, SimulationConfig,
    WaveInput,
};
use wec_waves::components::{discretise, Discretisation};
use wec_waves::spectrum::PiersonMoskowitz;

/// CPU time of this thread [s] (Linux `/proc/thread-self/schedstat`), or NaN elsewhere.
fn cpu_time() -> f64 {
    std::fs::read_to_string("/proc/thread-self/schedstat")
        .ok()
        .and_then(|s| s.split_whitespace().next()?.parse::<f64>().ok())
        .map_or(f64::NAN, |ns| ns * 1e-9)
}

fn main() {
    let reps: usize = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(5);
    let h = Hemisphere::new(5.0, 1025.0, 9.81).unwrap();
    let mem = MemoryFunctions::compute(&h, &MemoryOptions::default()).unwrap();
    let pm = PiersonMoskowitz::new(1.5, 11.0).unwrap();
    let wave = WaveInput::Components(discretise(&pm, &Discretisation::chapter(), 1));
    let hyd = HydraulicConfig::chapter_3_7_5();
    let cfg = |dt: f64, radiation: RadiationMethod| SimulationConfig {
        dt,
        duration: 7200.0,
        radiation,
        averaging: Averaging::From(0.0),
        record_every: usize::MAX,
        ..Default::default()
    };
    let sim =
        Simulation::with_memory(&h, &mem, &wave, &cfg(0.1, RadiationMethod::Convolution)).unwrap();
    let run = run_hydraulic(&sim, &hyd, 0, 1, &Default::default()).unwrap();
    let pto = HydraulicPto::new(hyd, run.pto.charge, run.pto.initial_vol1).unwrap();
    let mut reference = f64::NAN;
    for (name, method, dts) in [
        (
            "convolution",
            RadiationMethod::Convolution,
            &[0.0125, 0.025, 0.05, 0.1][..],
        ),
        (
            "state_space",
            RadiationMethod::StateSpace,
            &[0.025, 0.05, 0.1][..],
        ),
    ] {
        for &dt in dts {
            let s = Simulation::with_memory(&h, &mem, &wave, &cfg(dt, method)).unwrap();
            if let Some(f) = s.state_space() {
                if dt == 0.1 {
                    println!(
                        "state-space fit: order {}, fit error {:.3e}, max pole {:.3} 1/s",
                        f.order, f.fit_error, f.max_pole
                    );
                }
            }
            let p = run_once(&s, &pto).unwrap().0.mean_power;
            if reference.is_nan() {
                reference = p;
            }
            let mut cpu_text = String::new();
            if dt == 0.1 {
                let mut cpu = Vec::new();
                for _ in 0..reps {
                    let c0 = cpu_time();
                    std::hint::black_box(run_once(&s, &pto).unwrap());
                    cpu.push(cpu_time() - c0);
                }
                cpu.sort_by(f64::total_cmp);
                cpu_text = format!(", CPU per run {:.1} ms", 1e3 * cpu[cpu.len() / 2]);
            }
            println!(
                "{name:12} dt = {dt:6} s: P = {p:.10e} W ({:+.2e} from the convolution at 0.0125 s){cpu_text}",
                p / reference - 1.0
            );
        }
    }
}
