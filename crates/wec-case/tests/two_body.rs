//! PTOs between two bodies (the RM3 float and spar in heave, WAMIT data): relative strokes
//! give equal and opposite forces, the absorbed power balances the PTOs' over whole periods
//! of the steady state, and the elements (end stops, saturation, declutching) act.

use std::path::{Path, PathBuf};

use wec_case::file::parse;
use wec_case::run;

fn case_path() -> PathBuf {
    // Relative paths in the case text resolve against this (the repository's examples/).
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/test-case.toml")
}

fn rm3(pto: &str, waves: &str, duration: f64) -> String {
    format!(
        r#"
[hydro.rm3]
wamit = "../data/rm3/rm3"
density = 1000.0

[[body]]
name = "float"
hydro = "rm3"
mass = 725833.0

[[body]]
name = "spar"
hydro = "rm3"
mass = 886687.0

{pto}

{waves}

[analysis]
domain = "time"
dt = 0.1
duration = {duration}
"#
    )
}

const REGULAR: &str = "[waves]\nkind = \"regular\"\nheight = 2.5\nperiod = 8.0\n";

fn run_text(text: &str) -> (wec_case::Case, wec_case::Results) {
    let mut case = parse(&case_path(), text).unwrap_or_else(|e| panic!("{e}"));
    let r = run(&mut case, None).unwrap_or_else(|e| panic!("{e}"));
    (case, r)
}

/// Relative strokes act with equal and opposite forces on the two bodies, sample by sample.
fn assert_equal_and_opposite(r: &wec_case::Results) {
    let s = &r.time.as_ref().unwrap().result.series;
    let (f0, f1) = (&s.pto_force[0], &s.pto_force[1]);
    let scale = f0.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    assert!(scale > 0.0);
    for (a, b) in f0.iter().zip(f1) {
        assert!((a + b).abs() <= 1e-12 * scale, "{a} vs {b}");
    }
}

/// Over whole wave periods of the steady state the mean absorbed power (3.28) equals the
/// power taken by the PTOs and stops: the stored energy returns to its value after a period.
/// The residual is the start-up transient still decaying in the window (RM3 is lightly
/// damped in the spar mode), well below the tolerance.
fn assert_power_balance(r: &wec_case::Results, dissipated_elsewhere: f64) {
    let tr = r.time.as_ref().unwrap();
    let absorbed = tr.result.summary.mean_absorbed_power;
    let pto = tr.result.summary.mean_pto_power;
    let sum: f64 = r.stats.power.iter().sum();
    assert!(
        (absorbed - pto).abs() < 0.01 * absorbed.abs(),
        "absorbed {absorbed} W vs PTO {pto} W"
    );
    assert!(
        (pto - sum - dissipated_elsewhere).abs()
            <= 1e-9 * pto.abs().max(1.0) + dissipated_elsewhere.abs(),
        "solver PTO power {pto} W vs per-PTO sum {sum} W"
    );
}

#[test]
fn relative_linear_pto() {
    let (_, r) = run_text(&rm3(
        "[[pto]]\nname = \"pto\"\nbetween = [\"float\", \"spar\"]\ndamping = 1.2e6\n",
        REGULAR,
        400.0,
    ));
    assert_equal_and_opposite(&r);
    assert_power_balance(&r, 0.0);
    assert_eq!(r.stats.extra[0].kind, "linear");
}

#[test]
fn relative_coulomb_and_latching_ptos() {
    for (kind, extra) in [("coulomb", ""), ("latching", "latching_r = 2.0\n")] {
        let (_, r) = run_text(&rm3(
            &format!(
                "[[pto]]\nname = \"pto\"\nkind = \"{kind}\"\nbetween = [\"float\", \"spar\"]\nforce = 3e5\n{extra}"
            ),
            REGULAR,
            400.0,
        ));
        assert_equal_and_opposite(&r);
        assert_power_balance(&r, 0.0);
        let x = &r.stats.extra[0];
        assert_eq!(x.kind, kind);
        assert!(x.events.unwrap() > 10, "{kind}: {x:?}");
        assert!(r.stats.power[0] > 1e4, "{kind}: {} W", r.stats.power[0]);
    }
}

#[test]
fn relative_hydraulic_pto_example() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/rm3-hydraulic.toml");
    let text = std::fs::read_to_string(&path).unwrap();
    let text = text.replace("duration = 1200.0", "duration = 600.0");
    let mut case = parse(&path, &text).unwrap();
    let r = run(&mut case, None).unwrap();
    assert_equal_and_opposite(&r);
    let h = r.time.as_ref().unwrap().hydraulic.as_ref().unwrap();
    // The circuit's own energy balance (P − P_m − ΔU/Δt)/P (3.93)–(3.94).
    assert!(
        h.summary.energy_balance_error.abs() < 1e-4,
        "{:?}",
        h.summary
    );
    let x = &r.stats.extra[0];
    assert_eq!(x.kind, "hydraulic");
    let (p1, p2) = (x.p1_mean_bar.unwrap(), x.p2_mean_bar.unwrap());
    assert!(p1 > p2 && p2 > 0.0, "{p1} / {p2} bar");
    assert!(r.stats.power[0] > 1e4, "{} W", r.stats.power[0]);
}

/// `wec run` without `[analysis] csv` records no series (issue 12), Python keeps them: in an
/// irregular sea the statistics (standard deviations and 2σ amplitudes of the DOFs and of the
/// relative stroke) come from the solver's position statistics over every step after the
/// ramp either way, so the two summaries are identical bit for bit; and those moments equal
/// the statistics of the recorded series (every step) to round-off.
#[test]
fn rm3_hydraulic_statistics_without_series_equal_the_recorded_ones() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/rm3-hydraulic.toml");
    let text = std::fs::read_to_string(&path).unwrap();
    let text = text.replace("duration = 1200.0", "duration = 600.0\nramp = 20.0");
    let ramp = 20.0;
    let case_with = |series: bool| {
        let mut case = parse(&path, &text).unwrap();
        if let wec_case::Domain::Time(ts) = &mut case.domain {
            *ts = ts.clone().with_series(series);
        }
        case
    };
    let (mut case_full, mut case_bare) = (case_with(true), case_with(false));
    let (full, bare) = (
        run(&mut case_full, None).unwrap(),
        run(&mut case_bare, None).unwrap(),
    );
    let (sf, sb) = (&full.stats, &bare.stats);
    let series = &full.time.as_ref().unwrap().result.series;
    assert_eq!(bare.time.as_ref().unwrap().result.series.len(), 2);
    assert!(series.len() > 6000);
    // The summary does not depend on what was recorded.
    assert_eq!(sf.power, sb.power);
    assert_eq!(sf.std, sb.std);
    assert_eq!(sf.amplitude, sb.amplitude);
    assert_eq!(sf.stroke_std, sb.stroke_std);
    assert_eq!(sf.stroke_amplitude, sb.stroke_amplitude);
    // The moments against the recorded series, every step after the ramp.
    let t = &series.time;
    let std_after = |v: &[f64]| {
        let x: Vec<f64> = t
            .iter()
            .zip(v)
            .filter(|(&ti, _)| ti >= ramp - 1e-9)
            .map(|(_, &x)| x)
            .collect();
        let m = x.iter().sum::<f64>() / x.len() as f64;
        (x.iter().map(|v| (v - m) * (v - m)).sum::<f64>() / x.len() as f64).sqrt()
    };
    let close = |x: f64, y: f64, what: &str| {
        assert!(x > 0.0, "{what}: {x}");
        assert!((x - y).abs() <= 1e-10 * x.abs(), "{what}: {x} vs {y}");
    };
    for (i, s) in sf.std.iter().enumerate() {
        close(*s, std_after(&series.position[i]), "std");
        close(sf.amplitude[i], 2.0 * s, "amplitude");
    }
    let sys = &case_full.system;
    for (p, s) in sf.stroke_std.iter().enumerate() {
        let d = &sys.ptos[p].direction;
        let stroke: Vec<f64> = (0..t.len())
            .map(|k| (0..d.len()).map(|i| d[i] * series.position[i][k]).sum())
            .collect();
        close(*s, std_after(&stroke), "stroke std");
    }
    let (xf, xb) = (&sf.extra[0], &sb.extra[0]);
    assert_eq!(xf.p1_mean_bar, xb.p1_mean_bar);
    assert_eq!(xf.events, xb.events);
}

#[test]
fn end_stops_saturation_and_declutching() {
    // A stroke limit well inside the free stroke: the stops are hit every wave.
    let (_, r) = run_text(&rm3(
        "[[pto]]\nname = \"pto\"\nbetween = [\"float\", \"spar\"]\ndamping = 1.2e6\n\
         stroke_limit = [-0.5, 0.5]\nend_stop_stiffness = 1e8\nend_stop_damping = 1e6\n",
        REGULAR,
        300.0,
    ));
    assert_equal_and_opposite(&r);
    let impacts = r.stats.extra[0].end_stop_impacts.unwrap();
    assert!(impacts > 20, "{impacts}");
    // The stops limit the relative first-harmonic stroke below the free 0.88 m.
    assert!(
        r.stats.stroke_amplitude[0] < 0.8,
        "{}",
        r.stats.stroke_amplitude[0]
    );
    // The stops' dissipation is the rest of the solver's PTO power.
    let tr = r.time.as_ref().unwrap();
    assert!(tr.result.summary.mean_pto_power > r.stats.power[0]);

    let free = run_text(&rm3(
        "[[pto]]\nname = \"pto\"\nbetween = [\"float\", \"spar\"]\ndamping = 1.2e6\n",
        REGULAR,
        300.0,
    ))
    .1;
    let (_, sat) = run_text(&rm3(
        "[[pto]]\nname = \"pto\"\nbetween = [\"float\", \"spar\"]\ndamping = 1.2e6\nmax_force = 2e5\n",
        REGULAR,
        300.0,
    ));
    let f = &sat.time.as_ref().unwrap().result.series.pto_force[0];
    assert!(f.iter().all(|x| x.abs() <= 2e5 * (1.0 + 1e-9)));
    assert!(sat.stats.power[0] < free.stats.power[0]);
    assert_power_balance(&sat, 0.0);
    let (_, dec) = run_text(&rm3(
        "[[pto]]\nname = \"pto\"\nbetween = [\"float\", \"spar\"]\ndamping = 1.2e6\ndeclutch_within = 0.0\n",
        REGULAR,
        300.0,
    ));
    assert!(dec.stats.power[0] < free.stats.power[0]);
    assert!(dec.stats.power[0] > 0.0);
    assert_power_balance(&dec, 0.0);
}

#[test]
fn an_end_stop_inside_the_equilibrium_is_refused() {
    let text = rm3(
        "[[pto]]\nname = \"pto\"\nbetween = [\"float\", \"spar\"]\ndamping = 1.2e6\n\
         stroke_limit = [0.2, 0.5]\nend_stop_stiffness = 1e8\n",
        REGULAR,
        300.0,
    );
    let e = parse(&case_path(), &text).err().unwrap().to_string();
    assert!(e.contains("stroke_limit lower = 0.2"), "{e}");
    assert!(
        e.contains("test-case.toml:1"),
        "names the file and line: {e}"
    );
}

/// The shipped drag example: the time domain with the drag force and the frequency domain with
/// its describing-function linearisation agree (docs/validation.md: 0.04 % in power).
#[test]
fn rm3_drag_example() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/rm3-drag.toml");
    let text = std::fs::read_to_string(&path).unwrap();
    let mut td = parse(&path, &text).unwrap();
    let mut fd = td.clone();
    fd.domain = wec_case::Domain::Frequency;
    let t = run(&mut td, None).unwrap();
    let f = run(&mut fd, None).unwrap();
    let (pt, pf) = (t.stats.power[0], f.stats.power[0]);
    assert!((pt / pf - 1.0).abs() < 0.005, "TD {pt} W vs FD {pf} W");
    for i in 0..2 {
        let (a, b) = (t.stats.amplitude[i], f.stats.amplitude[i]);
        assert!((a / b - 1.0).abs() < 0.005, "DOF {i}: TD {a} vs FD {b}");
    }
    assert!(t.stats.drag_power.is_some() && f.stats.drag_power.is_some());
    // Without drag the PTO takes 285.94 kW (docs/validation.md); the drag changes it.
    assert!((pf - 285.94e3).abs() > 1e3, "{pf}");
}

/// With the spar held (a ground spring of stiffness k on its heave, k → ∞) the two-body RM3
/// with a relative PTO becomes the one-body float with the same PTO to the ground, on the
/// float's coefficients with the spar present but fixed (the one-body case of source body
/// "float"). The spar's motion, and so the difference, falls as |Z_spar|/k with |Z_spar| the
/// spar's heave impedance stiffness (≈ 1e7 N/m at T = 8 s): at k = 1e12 N/m the powers and
/// float amplitudes agree to 1e-5 (measured 5.3e-7 and 5.0e-7), and the difference is 100×
/// larger at k = 1e10 (frequency domain: exact linear algebra, no integrator in the way).
#[test]
fn two_body_run_with_one_body_held_equals_the_one_body_run() {
    let base = |k: Option<f64>| {
        let spar = match k {
            Some(_) => "[[body]]\nname = \"spar\"\nhydro = \"rm3\"\nmass = 886687.0\n",
            None => "",
        };
        let pto = match k {
            Some(_) => "between = [\"float\", \"spar\"]",
            None => "body = \"float\"",
        };
        let mooring = match k {
            Some(k) => format!("[[mooring]]\nbody = \"spar\"\nstiffness = {k:e}\n"),
            None => String::new(),
        };
        format!(
            "[hydro.rm3]\nwamit = \"../data/rm3/rm3\"\ndensity = 1000.0\n\
             [[body]]\nname = \"float\"\nhydro = \"rm3\"\nsource_body = \"float\"\nmass = 725833.0\n{spar}\
             [[pto]]\nname = \"pto\"\n{pto}\ndamping = 1.2e6\n{mooring}{REGULAR}\
             [analysis]\ndomain = \"frequency\"\n"
        )
    };
    let stats = |k: Option<f64>| run_text(&base(k)).1.stats;
    let one = stats(None);
    let diff = |k: f64| {
        let two = stats(Some(k));
        (
            (two.power[0] / one.power[0] - 1.0).abs(),
            (two.amplitude[0] / one.amplitude[0] - 1.0).abs(),
        )
    };
    let (dp12, dx12) = diff(1e12);
    let (dp10, dx10) = diff(1e10);
    assert!(dp12 < 1e-5 && dx12 < 1e-5, "k = 1e12: {dp12:e}, {dx12:e}");
    assert!(
        (80.0..125.0).contains(&(dp10 / dp12)),
        "1/k: {dp10:e} at 1e10, {dp12:e} at 1e12"
    );
    // The 1/k law: 100× between the two (measured 100.04× in power, 100.05× in amplitude).
    assert!(
        (80.0..125.0).contains(&(dx10 / dx12)),
        "{dx10:e} / {dx12:e}"
    );
}
