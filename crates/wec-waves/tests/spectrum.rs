//! Tests of spectra, spectral moments and sea-state statistics (MODEL.md §1, 3.58).

use proptest::prelude::*;
use std::f64::consts::TAU;
use wec_waves::dispersion::group_velocity;
use wec_waves::spectrum::*;
use wec_waves::{Depth, WavesError, GRAVITY, SEA_WATER_DENSITY};

/// Γ(1 − n/4) for n = −2..=2 (for the closed-form moments below).
fn gamma_1_minus_n_over_4(n: i32) -> f64 {
    match n {
        -2 => 0.886_226_925_452_758,
        -1 => 0.906_402_477_055_477_3,
        0 => 1.0,
        1 => 1.225_416_702_465_177_9,
        2 => 1.772_453_850_905_516,
        _ => unreachable!(),
    }
}

/// For `S = A ω⁻⁵ exp(−B ω⁻⁴)`: `m_n = (A/4) B^{(n−4)/4} Γ(1 − n/4)` (substitute x = Bω⁻⁴).
fn closed_form_moment(a: f64, b: f64, n: i32) -> f64 {
    0.25 * a * b.powf((n as f64 - 4.0) / 4.0) * gamma_1_minus_n_over_4(n)
}

/// Composite Simpson rule with `n` (even) intervals on `[a, b]`.
fn simpson(f: &dyn Fn(f64) -> f64, a: f64, b: f64, n: usize) -> f64 {
    let h = (b - a) / n as f64;
    let mut s = f(a) + f(b);
    for i in 1..n {
        s += if i % 2 == 1 { 4.0 } else { 2.0 } * f(a + i as f64 * h);
    }
    s * h / 3.0
}

fn rel(a: f64, b: f64) -> f64 {
    ((a - b) / b).abs()
}

#[test]
fn pm_moments_match_closed_form() {
    for &(hs, te) in &[(1.5, 11.0), (2.0, 7.0), (4.0, 13.0), (0.5, 3.0)] {
        let pm = PiersonMoskowitz::new(hs, te).unwrap();
        let a = PM_ALPHA * hs * hs / te.powi(4);
        let b = PM_BETA / te.powi(4);
        for n in -2..=2 {
            let m = spectral_moment(&pm, n, 0.0, f64::INFINITY);
            let exact = closed_form_moment(a, b, n);
            // Quadrature tolerance 1e-12; allow 1e-11 for the summation of many panels.
            assert!(
                rel(m, exact) < 1e-11,
                "Hs={hs} Te={te} n={n}: {m} vs {exact}"
            );
        }
    }
}

/// What the chapter's PM form (262.6, 1052) gives back. Closed form:
/// `4√m0 / Hs = 4 √(262.6 / (4·1052)) = 0.9992393` and
/// `(2π m₋₁/m0) / Te = 2π Γ(5/4) 1052^{-1/4} = 0.9999931`.
/// 1052 is `(2πΓ(5/4))⁴ = 1051.971` to 4 digits, so Te comes back within 1e-5; the
/// coefficient consistent with `Hs = 4√m0` would be 1051.971/4 = 262.99, so 262.6 returns
/// Hs 0.076 % low: tolerance 1e-3 on Hs.
#[test]
fn pm_chapter_form_gives_back_hs_and_te() {
    let hs_ratio = 4.0 * (PM_ALPHA / (4.0 * PM_BETA)).sqrt();
    let te_ratio = TAU * gamma_1_minus_n_over_4(-1) * PM_BETA.powf(-0.25);
    assert!((hs_ratio - 0.999_239_254_359).abs() < 1e-11);
    assert!((te_ratio - 0.999_993_131_687).abs() < 1e-11);
    for &(hs, te) in &[(1.5, 11.0), (2.0, 9.0), (4.0, 5.0)] {
        let pm = PiersonMoskowitz::new(hs, te).unwrap();
        let hs_back = significant_wave_height(&pm);
        let te_back = energy_period(&pm);
        assert!(rel(hs_back, hs_ratio * hs) < 1e-11);
        assert!(rel(te_back, te_ratio * te) < 1e-11);
        assert!(rel(hs_back, hs) < 1e-3, "{hs_back}");
        assert!(rel(te_back, te) < 1e-5, "{te_back}");
        // Peak: ω_p = (0.8·1052)^{1/4}/Te, Tp = 1.16655 Te.
        let tp = peak_period(&pm);
        assert!(rel(tp, TAU / pm.peak_omega()) < 1e-7, "{tp}");
        assert!(rel(tp, 1.166_550_211 * te) < 1e-7);
    }
}

#[test]
fn bretschneider_moments() {
    for &(hs, tp) in &[(1.0, 8.0), (3.0, 12.0), (0.3, 2.0)] {
        let s = Bretschneider::new(hs, tp).unwrap();
        let wp = TAU / tp;
        let a = 5.0 / 16.0 * hs * hs * wp.powi(4);
        let b = 1.25 * wp.powi(4);
        for n in -2..=2 {
            let m = spectral_moment(&s, n, 0.0, f64::INFINITY);
            assert!(rel(m, closed_form_moment(a, b, n)) < 1e-11);
        }
        assert!(rel(significant_wave_height(&s), hs) < 1e-11);
        // Te/Tp = Γ(5/4)(4/5)^{1/4} = 0.8572225.
        assert!(rel(energy_period(&s), 0.857_222_537_055 * tp) < 1e-10);
        assert!(rel(peak_period(&s), tp) < 1e-7);
    }
}

#[test]
fn jonswap_normalised_and_shaped() {
    for &(hs, tp, gamma) in &[
        (2.0, 10.0, 3.3),
        (1.0, 6.0, 1.0),
        (5.0, 14.0, 7.0),
        (1.0, 8.0, 2.0),
    ] {
        let j = Jonswap::with_gamma(hs, tp, gamma).unwrap();
        assert!(rel(significant_wave_height(&j), hs) < 1e-11);
        assert!(rel(peak_period(&j), tp) < 1e-7, "{}", peak_period(&j));
        // Independent normalisation: composite Simpson of the un-normalised shape over
        // [0.01, 60]·ω_p, plus the exact tail above 60 ω_p where γ^r = 1 to rounding and the
        // shape is Bretschneider: ∫_x^∞ = (Hs²/16)(1 − exp(−1.25 (ω_p/x)⁴)) (≈ 6e-8 of m0).
        // Below 0.01 ω_p the shape is exp(−1.25e8) = 0. Simpson error ~1e-12.
        let wp = TAU / tp;
        let shape = |w: f64| {
            let sigma = if w <= wp { 0.07 } else { 0.09 };
            let r = (-(w - wp).powi(2) / (2.0 * sigma * sigma * wp * wp)).exp();
            5.0 / 16.0 * hs * hs * wp.powi(4) / w.powi(5)
                * (-1.25 * (wp / w).powi(4)).exp()
                * gamma.powf(r)
        };
        let tail = hs * hs / 16.0 * -(-1.25 / 60f64.powi(4)).exp_m1();
        let m0 = simpson(&shape, 0.01 * wp, 60.0 * wp, 400_000) + tail;
        let c = hs * hs / 16.0 / m0;
        assert!(
            rel(j.normalisation(), c) < 1e-8,
            "{} vs {c}",
            j.normalisation()
        );
        // The DNV approximation 1 − 0.287 ln γ is within 0.5 % for γ ≤ 5 and 1.8 % at γ = 7.
        let dnv = 1.0 - 0.287 * gamma.ln();
        let tol = if gamma <= 5.0 { 0.005 } else { 0.02 };
        assert!(
            rel(j.normalisation(), dnv) < tol,
            "{} vs {dnv}",
            j.normalisation()
        );
    }
    // γ = 1 is Bretschneider.
    let j = Jonswap::with_gamma(2.0, 9.0, 1.0).unwrap();
    let b = Bretschneider::new(2.0, 9.0).unwrap();
    assert!((j.normalisation() - 1.0).abs() < 1e-11);
    for i in 1..200 {
        let w = 0.02 * i as f64;
        assert!((j.density(w) - b.density(w)).abs() <= 1e-11 * b.density(w).max(1e-300));
    }
    // A sharper peak gives an energy period closer to the peak period.
    let te1 = energy_period(&Jonswap::with_gamma(2.0, 9.0, 1.0).unwrap());
    let te3 = energy_period(&Jonswap::standard(2.0, 9.0).unwrap());
    let te7 = energy_period(&Jonswap::with_gamma(2.0, 9.0, 7.0).unwrap());
    assert!(te1 < te3 && te3 < te7 && te7 < 9.0, "{te1} {te3} {te7}");
    // Peak density ratio JONSWAP/Bretschneider at ω_p equals C·γ.
    let j = Jonswap::standard(2.0, 9.0).unwrap();
    let b = Bretschneider::new(2.0, 9.0).unwrap();
    let wp = TAU / 9.0;
    assert!(rel(j.density(wp) / b.density(wp), j.normalisation() * 3.3) < 1e-13);
}

#[test]
fn deep_water_power_per_metre() {
    let rho = SEA_WATER_DENSITY;
    let g = GRAVITY;
    for &(hs, te) in &[(1.5, 11.0), (2.0, 9.0)] {
        let pm = PiersonMoskowitz::new(hs, te).unwrap();
        let p = wave_power_per_metre(&pm, Depth::Infinite, rho, g);
        let m_1 = spectral_moment(&pm, -1, 0.0, f64::INFINITY);
        assert!(rel(p, rho * g * g * m_1 / 2.0) < 1e-11);
        // Closed form from the recovered Hs and Te: ρ g² Te Hs² / (64π).
        let pc =
            deep_water_power_from_hs_te(significant_wave_height(&pm), energy_period(&pm), rho, g);
        assert!(rel(p, pc) < 1e-11);
        // Very deep finite water: same to the accuracy of tanh at kh = ω²h/g ≥ 0.06²·10⁵/g.
        let pf = wave_power_per_metre(&pm, Depth::Finite(1e5), rho, g);
        assert!(rel(pf, p) < 1e-9, "{pf} vs {p}");
    }
    // Hs = 1.5 m, Te = 11 s: ρ g² Te Hs²/(64π) with ρ = 1025 → 12.142 kW/m (nominal Hs, Te;
    // about 0.49 Hs² Te kW/m, the usual rule of thumb).
    let nominal = deep_water_power_from_hs_te(1.5, 11.0, rho, g);
    assert!((nominal - 12_142.48).abs() < 0.01, "{nominal}");
}

#[test]
fn finite_depth_power_uses_group_velocity() {
    let b = Bretschneider::new(2.0, 10.0).unwrap();
    let d = Depth::Finite(15.0);
    let p = wave_power_per_metre(&b, d, 1025.0, GRAVITY);
    // Independent check: composite Simpson on a uniform grid over [0.05, 200] rad/s. Beyond
    // 200 rad/s the integrand ~ (g/2ω)·ω⁻⁵ holds ~1e-13 of the total (beyond 30 rad/s it
    // would still be 4e-9); Simpson error with h = 5e-4 is ~1e-12 relative.
    let f = |w: f64| group_velocity(w, d, GRAVITY) * b.density(w);
    let reference = 1025.0 * GRAVITY * simpson(&f, 0.05, 200.0, 400_000);
    assert!(rel(p, reference) < 1e-10, "{p} vs {reference}");
}

#[test]
fn moment_over_a_band() {
    // m0 over [ω1, ω2] of Bretschneider: (A/(4B)) [exp(−B ω2⁻⁴) − exp(−B ω1⁻⁴)].
    let s = Bretschneider::new(1.0, 8.0).unwrap();
    let wp = TAU / 8.0;
    let a = 5.0 / 16.0 * wp.powi(4);
    let b = 1.25 * wp.powi(4);
    let (w1, w2) = (0.5f64, 1.5f64);
    let exact = a / (4.0 * b) * ((-b / w2.powi(4)).exp() - (-b / w1.powi(4)).exp());
    assert!(rel(spectral_moment(&s, 0, w1, w2), exact) < 1e-12);
    assert!(spectral_moment(&s, 0, w1, w1) == 0.0);
    assert!(spectral_moment(&s, 0, 2.0, 1.0).is_nan());
    assert!(try_spectral_moment(&s, 0, -1.0, 1.0).is_err());
    assert!(try_spectral_moment(&s, 0, 1.0, 0.5).is_err());
    assert!(rel(try_spectral_moment(&s, 0, w1, w2).unwrap(), exact) < 1e-12);
}

#[test]
fn tabulated_interpolation_and_moments() {
    let t = Tabulated::from_pairs(&[(0.2, 0.0), (0.6, 2.0), (1.4, 0.0)]).unwrap();
    assert_eq!(t.density(0.1), 0.0);
    assert_eq!(t.density(1.5), 0.0);
    assert_eq!(t.density(0.6), 2.0);
    assert!((t.density(0.4) - 1.0).abs() < 1e-15);
    assert!((t.density(1.0) - 1.0).abs() < 1e-15);
    assert_eq!(t.density(0.2), 0.0);
    // Triangle: m0 = ½·1.2·2 = 1.2; m1 = area × centroid (0.2+0.6+1.4)/3 = 0.88.
    assert!(rel(spectral_moment(&t, 0, 0.0, f64::INFINITY), 1.2) < 1e-13);
    assert!(rel(spectral_moment(&t, 1, 0.0, f64::INFINITY), 1.2 * 2.2 / 3.0) < 1e-13);
    assert!(rel(significant_wave_height(&t), 4.0 * 1.2f64.sqrt()) < 1e-13);
    assert!(rel(peak_period(&t), TAU / 0.6) < 1e-12);
    // A sampled PM: trapezoid-rule moments of the table equal the quadrature of the table.
    let pm = PiersonMoskowitz::new(2.0, 9.0).unwrap();
    let w: Vec<f64> = (0..=400).map(|i| 0.2 + 0.01 * i as f64).collect();
    let tab = Tabulated::sample(&pm, &w).unwrap();
    let trap: f64 = w
        .windows(2)
        .map(|p| 0.5 * (p[1] - p[0]) * (pm.density(p[0]) + pm.density(p[1])))
        .sum();
    assert!(rel(spectral_moment(&tab, 0, 0.0, f64::INFINITY), trap) < 1e-12);
    assert!(!tab.describe().is_empty());
}

#[test]
fn tabulated_from_csv_file() {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/data/triangle_spectrum.csv"
    );
    let t = Tabulated::from_csv_path(path).unwrap();
    assert_eq!(t.omega(), &[0.2, 0.4, 0.6, 1.0, 1.4]);
    assert_eq!(t.densities(), &[0.0, 1.0, 2.0, 1.0, 0.0]);
    assert!(rel(spectral_moment(&t, 0, 0.0, f64::INFINITY), 1.2) < 1e-13);
    // Other separators.
    let t2 = Tabulated::from_csv_reader("0.2\t0\n0.6 2\n1.4;0\n".as_bytes()).unwrap();
    assert_eq!(t2.omega(), &[0.2, 0.6, 1.4]);
}

fn csv_err_line(text: &str) -> (usize, String) {
    match Tabulated::from_csv_reader(text.as_bytes()) {
        Err(WavesError::Csv { line, message }) => (line, message),
        other => panic!("expected a CSV error, got {other:?}"),
    }
}

#[test]
fn csv_errors_name_the_line() {
    let (l, m) = csv_err_line("omega,S\n0.1,1\n0.2,abc\n");
    assert_eq!(l, 3);
    assert!(m.contains("abc"), "{m}");
    let (l, m) = csv_err_line("# c\n0.1,1\n0.2,1,5\n");
    assert_eq!(l, 3);
    assert!(m.contains("3"), "{m}");
    let (l, _) = csv_err_line("0.1,1\n0.3,1\n\n0.2,1\n");
    assert_eq!(l, 4);
    let (l, m) = csv_err_line("0.1,1\n0.2,-1\n");
    assert_eq!(l, 2);
    assert!(m.contains("-1"));
    let (l, _) = csv_err_line("0.1,1\nomega,S\n");
    assert_eq!(l, 2); // a header is only allowed before the data
    let (l, _) = csv_err_line("-0.1,1\n0.2,1\n");
    assert_eq!(l, 1);
    let (l, _) = csv_err_line("0.1,nan\n");
    assert_eq!(l, 1);
    let e = Tabulated::from_csv_reader("omega,S\n0.1,1\n".as_bytes()).unwrap_err();
    assert!(matches!(e, WavesError::InvalidTable(_)));
    let e = Tabulated::from_csv_path("no/such/file.csv").unwrap_err();
    assert!(matches!(e, WavesError::Io { .. }));
    assert!(e.to_string().contains("no/such/file.csv"));
}

fn field_of(e: WavesError) -> String {
    match e {
        WavesError::InvalidParameter { field, .. } => field,
        other => panic!("expected InvalidParameter, got {other:?}"),
    }
}

#[test]
fn invalid_parameters_are_errors() {
    assert_eq!(field_of(PiersonMoskowitz::new(0.0, 9.0).unwrap_err()), "hs");
    assert_eq!(
        field_of(PiersonMoskowitz::new(-1.0, 9.0).unwrap_err()),
        "hs"
    );
    assert_eq!(
        field_of(PiersonMoskowitz::new(f64::NAN, 9.0).unwrap_err()),
        "hs"
    );
    assert_eq!(field_of(PiersonMoskowitz::new(1.0, 0.0).unwrap_err()), "te");
    assert_eq!(
        field_of(PiersonMoskowitz::new(1.0, f64::INFINITY).unwrap_err()),
        "te"
    );
    assert_eq!(field_of(Bretschneider::new(1.0, -3.0).unwrap_err()), "tp");
    assert_eq!(
        field_of(Jonswap::with_gamma(1.0, 8.0, 0.9).unwrap_err()),
        "gamma"
    );
    assert_eq!(
        field_of(Jonswap::with_gamma(1.0, 8.0, f64::NAN).unwrap_err()),
        "gamma"
    );
    assert_eq!(
        field_of(Jonswap::new(1.0, 8.0, 3.3, 0.0, 0.09).unwrap_err()),
        "sigma_a"
    );
    assert_eq!(
        field_of(Jonswap::new(1.0, 8.0, 3.3, 0.07, -1.0).unwrap_err()),
        "sigma_b"
    );
    assert_eq!(
        field_of(Jonswap::standard(f64::NAN, 8.0).unwrap_err()),
        "hs"
    );
    let msg = PiersonMoskowitz::new(-2.5, 9.0).unwrap_err().to_string();
    assert!(
        msg.contains("hs") && msg.contains("-2.5") && msg.contains("> 0"),
        "{msg}"
    );
    let msg = Jonswap::with_gamma(1.0, 8.0, 0.5).unwrap_err().to_string();
    assert!(
        msg.contains("gamma") && msg.contains("0.5") && msg.contains("[1, 50]"),
        "{msg}"
    );
    // Tabulated.
    assert_eq!(
        field_of(Tabulated::new(vec![0.1, 0.1], vec![1.0, 1.0]).unwrap_err()),
        "omega[1]"
    );
    assert_eq!(
        field_of(Tabulated::new(vec![0.1, 0.2], vec![1.0, f64::NAN]).unwrap_err()),
        "density[1]"
    );
    assert!(matches!(
        Tabulated::new(vec![0.1], vec![1.0]).unwrap_err(),
        WavesError::InvalidTable(_)
    ));
    assert!(matches!(
        Tabulated::new(vec![0.1, 0.2], vec![1.0]).unwrap_err(),
        WavesError::InvalidTable(_)
    ));
}

#[test]
fn spectra_are_zero_at_and_below_zero_frequency() {
    let spectra: Vec<Box<dyn Spectrum>> = vec![
        Box::new(PiersonMoskowitz::new(1.0, 8.0).unwrap()),
        Box::new(Bretschneider::new(1.0, 8.0).unwrap()),
        Box::new(Jonswap::standard(1.0, 8.0).unwrap()),
    ];
    for s in &spectra {
        assert_eq!(s.density(0.0), 0.0);
        assert_eq!(s.density(-1.0), 0.0);
        assert_eq!(s.density(f64::NAN), 0.0);
        assert!(s.density(1e-3) >= 0.0 && s.density(1e-3).is_finite());
        assert!(s.density(1e6).is_finite());
        assert!(!s.describe().is_empty());
        // Boxed trait objects are spectra too.
        assert!(
            rel(
                significant_wave_height(s),
                significant_wave_height(s.as_ref())
            ) < 1e-15
        );
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]
    #[test]
    fn prop_hs_recovered(hs in 0.1f64..10.0, tp in 2.0f64..20.0, gamma in 1.0f64..10.0) {
        let b = Bretschneider::new(hs, tp).unwrap();
        prop_assert!(rel(significant_wave_height(&b), hs) < 1e-11);
        let j = Jonswap::with_gamma(hs, tp, gamma).unwrap();
        prop_assert!(rel(significant_wave_height(&j), hs) < 1e-11);
        let te = energy_period(&j);
        // Te lies between the Bretschneider value 0.857 Tp and Tp.
        prop_assert!(te > 0.857 * tp && te < tp);
    }
}
