//! Force-limited optimal control of the WaveBot (WecOptTool's first tutorial, part 1) from a
//! Capytaine NetCDF file, for the side-by-side in `bench/wecopttool/` (issue 16).
//!
//! ```text
//! cargo run --release -p wec-freq --example wavebot_control -- BEM.nc [--fmax 750]
//!     [--collocation 80] [--refine] [--repeats 20] [--electrical]
//! ```
//!
//! Regular wave 0.3 Hz, amplitude 0.0625 m, phase 30°, 10 harmonics of 0.3 Hz, PTO force
//! |u| ≤ f_max at `collocation` points per period (default 80 = WecOptTool's 2·nfreq × 4
//! substeps; no refinement, as WecOptTool). `--electrical`: the tutorial's part 2 (drive train,
//! generator, electrical power). Prints one JSON object: the mean mechanical (or electrical)
//! power (negative = absorbed, WecOptTool's sign), the largest force between the points, the median
//! wall time of set-up + solve and of the QP alone, and the mean CPU time per set-up + solve
//! (Linux: `/proc/thread-self/schedstat`) over the repeats.

use std::path::PathBuf;
use std::time::Instant;

use wec_freq::control::{ControlOptions, ControlProblem, DriveTrain, Objective, PtoLimits};
use wec_freq::Device;
use wec_hydro::formats::netcdf::read_capytaine_nc;
use wec_waves::components::WaveComponents;

fn main() {
    if let Err(e) = run() {
        {
            use std::io::Write as _;
            let _ = writeln!(std::io::stderr(), "error: {e}");
        }
        std::process::exit(2);
    }
}

fn run() -> Result<(), String> {
    let mut args = std::env::args().skip(1);
    let mut path: Option<PathBuf> = None;
    let mut fmax = 750.0;
    let mut colloc = 80usize;
    let mut refine = false;
    let mut electrical = false;
    let mut repeats = 20usize;
    while let Some(a) = args.next() {
        let mut val = |name: &str| args.next().ok_or(format!("{name} needs a value"));
        match a.as_str() {
            "--fmax" => fmax = val("--fmax")?.parse().map_err(|e| format!("--fmax: {e}"))?,
            "--collocation" => {
                colloc = val("--collocation")?
                    .parse()
                    .map_err(|e| format!("--collocation: {e}"))?
            }
            "--repeats" => {
                repeats = val("--repeats")?
                    .parse()
                    .map_err(|e| format!("--repeats: {e}"))?
            }
            "--refine" => refine = true,
            "--electrical" => electrical = true,
            p => path = Some(PathBuf::from(p)),
        }
    }
    let path = path.ok_or("give the Capytaine NetCDF file")?;
    let t0 = Instant::now();
    let data = read_capytaine_nc(&path).map_err(|e| e.to_string())?;
    let t_read = t0.elapsed().as_secs_f64();
    let f1 = 0.3;
    let w = std::f64::consts::TAU * f1;
    let sea = WaveComponents::regular(0.0625, w, 30f64.to_radians());
    let dev = Device::single(&data, 0.0, 0.0);
    // Tutorial part 2: gear 12 rad/m, torque constant 6.7 N·m/A with the power-invariant Park
    // factor √(3/2), winding resistance 0.5 Ω, shaft inertia 2 kg·m², friction 1 N·m·s/rad;
    // electrical power, the force limit on the force on the WEC.
    let drive = electrical.then(|| DriveTrain {
        gear_ratio: 12.0,
        torque_constant: 1.5f64.sqrt() * 6.7,
        winding_resistance: 0.5,
        inertia: 2.0,
        friction: 1.0,
    });
    let opts = ControlOptions {
        drive_train: drive,
        objective: if electrical {
            Objective::Electrical
        } else {
            Objective::Mechanical
        },
        force_limit_on_body: true,
        harmonics: Some(10),
        collocation: Some(colloc),
        refine,
        limits: PtoLimits {
            max_force: Some(fmax),
            ..Default::default()
        },
        ..Default::default()
    };
    let cpu0 = thread_cpu_s();
    let wall0 = Instant::now();
    let mut total = Vec::new();
    let mut qp = Vec::new();
    let mut setup = Vec::new();
    let mut sol = None;
    for _ in 0..repeats.max(1) {
        let t = Instant::now();
        let pr = ControlProblem::new(&dev, &sea, &opts).map_err(|e| e.to_string())?;
        setup.push(t.elapsed().as_secs_f64());
        if total.is_empty() {
            for w in pr.warnings() {
                {
                    use std::io::Write as _;
                    let _ = writeln!(std::io::stderr(), "warning: {w}");
                }
            }
        }
        let s = pr.solve().map_err(|e| e.to_string())?;
        total.push(t.elapsed().as_secs_f64());
        qp.push(s.solve_time_s);
        sol = Some(s);
    }
    let reps = total.len() as f64;
    let cpu_per = thread_cpu_s().zip(cpu0).map(|(b, a)| (b - a) / reps);
    let wall_per = wall0.elapsed().as_secs_f64() / reps;
    let s = sol.unwrap();
    let med = |v: &mut Vec<f64>| {
        v.sort_by(|a, b| a.partial_cmp(b).unwrap());
        v[v.len() / 2]
    };
    println!(
        "{{\"power_w\": {:.9e}, \"force_max_n\": {:.6}, \"stroke_max_m\": {:.6}, \
         \"iterations\": {}, \"collocation\": {colloc}, \"refine\": {refine}, \
         \"median_total_s\": {:.6e}, \"median_qp_s\": {:.6e}, \"median_setup_s\": {:.6e}, \"read_s\": {:.6e}, \
         \"mean_wall_s\": {wall_per:.6e}, \"mean_cpu_s\": {}, \"repeats\": {}}}",
        -s.objective_w,
        s.force_limited_max[0],
        s.stroke_max[0],
        s.iterations,
        med(&mut total),
        med(&mut qp),
        med(&mut setup),
        t_read,
        cpu_per.map_or("null".to_string(), |c| format!("{c:.6e}")),
        total.len()
    );
    Ok(())
}

/// CPU time of this thread [s] from Linux's `/proc/thread-self/schedstat` (ns on CPU);
/// `None` elsewhere. The machine is shared, so CPU time is the fairer measure.
fn thread_cpu_s() -> Option<f64> {
    let s = std::fs::read_to_string("/proc/thread-self/schedstat").ok()?;
    let ns: f64 = s.split_whitespace().next()?.parse().ok()?;
    Some(ns * 1e-9)
}
