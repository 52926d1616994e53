//! Structured controllers under the limits of optimal control (issue 16, Build 2): damping,
//! PI, saturated PI, latching and declutching against the constrained optimum, which bounds
//! every one of them from above. Hemisphere a = 5 m, T = 9 s, A = 1 m (Ex. 3.1) and a
//! periodic Pierson–Moskowitz sea.

use wec_case::structured::{compare, ControllerKind, ControllerResult, SearchOptions, Structured};
use wec_freq::control::{ControlOptions, PtoLimits};
use wec_freq::Device;
use wec_hydro::Hemisphere;
use wec_time::{MemoryFunctions, MemoryOptions};
use wec_waves::components::{discretise, Discretisation, WaveComponents};
use wec_waves::spectrum::PiersonMoskowitz;

/// The time-domain mean power of a non-linear law carries ~1e-4 relative error (the replay
/// tests of wec-time); the bound is checked with 1e-3.
const TD_TOL: f64 = 1e-3;

fn study(
    name: &str,
    sea: &WaveComponents,
    limits: PtoLimits,
    harmonics: Option<usize>,
    search: SearchOptions,
) -> (Vec<ControllerResult>, ControllerResult) {
    let h = Hemisphere::new(5.0, 1025.0, 9.81).unwrap();
    let mem = MemoryFunctions::compute(&h, &MemoryOptions::default()).unwrap();
    let dev = Device::single(&h, 0.0, 0.0);
    let opts = ControlOptions {
        harmonics,
        limits: limits.clone(),
        ..Default::default()
    };
    let t = std::time::Instant::now();
    let st = Structured::new(&dev, &mem, sea, &opts, None)
        .unwrap()
        .with_search(search)
        .unwrap();
    let (rows, opt) = compare(&st, &ControllerKind::ALL).unwrap();
    eprintln!("== {name} ({:.1} s)", t.elapsed().as_secs_f64());
    for r in &rows {
        eprintln!(
            "{:13} P = {:.5e} W ({:.4} of optimum) C {:?} K {:?} F_r {:?} x_on {:?} |F| {:.4e} |y| {:.4} |v| {:.4} held {:?} declutched {:?} evals {} ({})",
            r.kind.name(),
            r.power_w,
            r.fraction_of_optimum.unwrap(),
            r.parameters.damping,
            r.parameters.stiffness,
            r.parameters.release_force,
            r.parameters.engage_within,
            r.force_max_n,
            r.stroke_max_m,
            r.velocity_max_m_s,
            r.held_fraction,
            r.declutched_fraction,
            r.evaluations,
            r.domain
        );
        // Every law respects the limits (the TD maxima on the recorded samples).
        if let Some(f) = limits.max_force {
            assert!(r.force_max_n <= f * (1.0 + 1e-6), "{name} {:?}", r.kind);
        }
        if let Some(s) = limits.max_stroke {
            assert!(r.stroke_max_m <= s * (1.0 + 1e-3), "{name} {:?}", r.kind);
        }
        // The constrained optimum bounds every structured law.
        assert!(
            r.power_w <= opt.power_w * (1.0 + TD_TOL),
            "{name}: {:?} {} > optimum {}",
            r.kind,
            r.power_w,
            opt.power_w
        );
    }
    (rows, opt)
}

fn get(rows: &[ControllerResult], k: ControllerKind) -> &ControllerResult {
    rows.iter().find(|r| r.kind == k).unwrap()
}

/// Ex. 3.1 with |F| ≤ 200 kN (active for the optimum of 40 harmonics and for every law): the
/// optimum ≥ saturated PI, latching, declutching (time domain), PI and damping (frequency
/// domain). Each family contains a simpler one (a PI law below the force limit is its own
/// clip; latching with a release force below the holding force and declutching with x_on
/// beyond the stroke are the damper), so saturated PI ≥ PI and latching, declutching ≥
/// damping, up to the time domain's accuracy — the searches are seeded with those laws, so
/// this checks that the time domain evaluates them as the frequency domain does.
#[test]
fn ex3_1_force_limit_optimum_bounds_every_structured_controller() {
    let w = std::f64::consts::TAU / 9.0;
    let sea = WaveComponents::regular(1.0, w, 0.0);
    let (rows, opt) = study(
        "Ex. 3.1, 200 kN",
        &sea,
        PtoLimits {
            max_force: Some(2e5),
            ..Default::default()
        },
        Some(40),
        SearchOptions {
            grid: 5,
            cycles: 2,
            golden_steps: 8,
        },
    );
    assert_eq!(rows.len(), ControllerKind::ALL.len());
    assert!(opt.force_max_n >= 2e5 * (1.0 - 1e-5));
    let p = |k| get(&rows, k).power_w;
    use ControllerKind::*;
    assert!(p(SaturatedPi) >= p(Pi) * (1.0 - TD_TOL));
    assert!(p(Latching) >= p(Damping) * (1.0 - TD_TOL));
    assert!(p(Declutching) >= p(Damping) * (1.0 - TD_TOL));
    // The clip is worth having under a force limit: 20 % more than the best linear law.
    assert!(p(SaturatedPi) > 1.2 * p(Pi));
}

/// Ex. 3.1 with |F| ≤ 200 kN and |y| ≤ 0.8 m, both active for the optimum (with 200 kN
/// alone it moves 0.98 m): no damper meets both (its force or its stroke is too large), the
/// others are below the optimum.
#[test]
fn ex3_1_force_and_stroke_limits_both_active() {
    let w = std::f64::consts::TAU / 9.0;
    let sea = WaveComponents::regular(1.0, w, 0.0);
    let (rows, opt) = study(
        "Ex. 3.1, 200 kN and 0.8 m",
        &sea,
        PtoLimits {
            max_force: Some(2e5),
            max_stroke: Some(0.8),
            ..Default::default()
        },
        Some(40),
        SearchOptions {
            grid: 5,
            cycles: 2,
            golden_steps: 8,
        },
    );
    assert!(opt.force_max_n >= 2e5 * (1.0 - 1e-5));
    assert!(opt.stroke_max_m >= 0.8 * (1.0 - 1e-5));
    assert!(rows.iter().all(|r| r.kind != ControllerKind::Damping));
    let p = |k| get(&rows, k).power_w;
    assert!(p(ControllerKind::SaturatedPi) >= p(ControllerKind::Pi) * (1.0 - TD_TOL));
}

/// The tables of docs/validation.md (full search effort; minutes).
#[test]
#[ignore]
fn structured_controller_tables() {
    let w = std::f64::consts::TAU / 9.0;
    let sea = WaveComponents::regular(1.0, w, 0.0);
    let full = SearchOptions::default();
    for (name, lim) in [
        (
            "regular, force 200 kN",
            PtoLimits {
                max_force: Some(2e5),
                ..Default::default()
            },
        ),
        (
            "regular, stroke 1 m",
            PtoLimits {
                max_stroke: Some(1.0),
                ..Default::default()
            },
        ),
        (
            "regular, force 200 kN + stroke 0.8 m",
            PtoLimits {
                max_force: Some(2e5),
                max_stroke: Some(0.8),
                ..Default::default()
            },
        ),
    ] {
        study(name, &sea, lim, Some(40), full);
    }
    let dw = 0.04;
    let d = Discretisation::new(dw, dw, 50).unwrap();
    let sea = discretise(&PiersonMoskowitz::new(2.0, 8.0).unwrap(), &d, 3);
    for (name, lim) in [
        (
            "irregular PM Hs 2 m Te 8 s, force 300 kN",
            PtoLimits {
                max_force: Some(3e5),
                ..Default::default()
            },
        ),
        (
            "irregular PM Hs 2 m Te 8 s, force 300 kN + stroke 1.2 m",
            PtoLimits {
                max_force: Some(3e5),
                max_stroke: Some(1.2),
                ..Default::default()
            },
        ),
    ] {
        study(name, &sea, lim, None, full);
    }
}

/// Cost of one time-domain evaluation (printed; not asserted).
#[test]
#[ignore]
fn one_run_cost() {
    let h = Hemisphere::new(5.0, 1025.0, 9.81).unwrap();
    let mem = MemoryFunctions::compute(&h, &MemoryOptions::default()).unwrap();
    let dev = Device::single(&h, 0.0, 0.0);
    let w = std::f64::consts::TAU / 9.0;
    let sea = WaveComponents::regular(1.0, w, 0.0);
    let opts = ControlOptions {
        limits: PtoLimits {
            max_force: Some(2e5),
            ..Default::default()
        },
        ..Default::default()
    };
    let st = Structured::new(&dev, &mem, &sea, &opts, None).unwrap();
    let p = wec_case::structured::LawParameters {
        damping: Some(1e6),
        stiffness: Some(-1e5),
        ..Default::default()
    };
    for _ in 0..3 {
        let t = std::time::Instant::now();
        let e = st.evaluate_td(ControllerKind::SaturatedPi, &p).unwrap();
        eprintln!(
            "{:.3} s: {:?} (window {:.1} s)",
            t.elapsed().as_secs_f64(),
            e.power_w,
            st.simulation().memory_window()
        );
    }
}
