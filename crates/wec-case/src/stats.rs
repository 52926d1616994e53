//! Statistics of sampled time series: standard deviation, trapezoid means over a window and
//! first harmonics (the time-domain side of the frequency-domain amplitudes, (3.30), (3.63)).

use num_complex::Complex64;

/// Population standard deviation (NaN for no samples).
pub fn std_dev(v: &[f64]) -> f64 {
    if v.is_empty() {
        return f64::NAN;
    }
    let m = v.iter().sum::<f64>() / v.len() as f64;
    (v.iter().map(|x| (x - m) * (x - m)).sum::<f64>() / v.len() as f64).sqrt()
}

/// Value at `x` of the linear interpolant of `(t, f)` (`t` ascending, at least 2 samples).
fn lerp(t: &[f64], f: &[f64], x: f64) -> f64 {
    let k = t.partition_point(|&s| s <= x).clamp(1, t.len() - 1);
    let (t0, t1) = (t[k - 1], t[k]);
    let r = if t1 > t0 { (x - t0) / (t1 - t0) } else { 0.0 };
    f[k - 1] + r * (f[k] - f[k - 1])
}

/// `∫_a^b f dt` by the trapezoid rule on the samples, the partial end intervals by linear
/// interpolation.
pub fn trapezoid(t: &[f64], f: &[f64], a: f64, b: f64) -> f64 {
    if t.len() < 2 || b <= a {
        return 0.0;
    }
    let mut xs = vec![a];
    let mut ys = vec![lerp(t, f, a)];
    for (&ti, &fi) in t.iter().zip(f) {
        if ti > a && ti < b {
            xs.push(ti);
            ys.push(fi);
        }
    }
    xs.push(b);
    ys.push(lerp(t, f, b));
    xs.windows(2)
        .zip(ys.windows(2))
        .map(|(x, y)| 0.5 * (x[1] - x[0]) * (y[0] + y[1]))
        .sum()
}

/// Mean of `f` over `[a, b]` (trapezoid).
pub fn window_mean(t: &[f64], f: &[f64], a: f64, b: f64) -> f64 {
    trapezoid(t, f, a, b) / (b - a)
}

/// First-harmonic amplitude and phase [rad] of `f` at `omega` over `[a, b]` (a whole number
/// of periods): `X = (2/(b − a)) ∫ f e^{−iωt} dt`, so that `f ≈ Re(X e^{iωt})`.
pub fn first_harmonic(t: &[f64], f: &[f64], omega: f64, a: f64, b: f64) -> (f64, f64) {
    let fc: Vec<f64> = t
        .iter()
        .zip(f)
        .map(|(&s, &x)| x * (omega * s).cos())
        .collect();
    let fs: Vec<f64> = t
        .iter()
        .zip(f)
        .map(|(&s, &x)| -x * (omega * s).sin())
        .collect();
    let scale = 2.0 / (b - a);
    let x = Complex64::new(
        scale * trapezoid(t, &fc, a, b),
        scale * trapezoid(t, &fs, a, b),
    );
    (x.norm(), x.arg())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn harmonic_and_mean_of_a_sampled_cosine() {
        let w = 2.0;
        let t: Vec<f64> = (0..=2000).map(|k| k as f64 * 0.005).collect();
        let f: Vec<f64> = t.iter().map(|&s| 3.0 * (w * s + 0.4).cos()).collect();
        let b = 3.0 * std::f64::consts::TAU / w;
        let (a, ph) = first_harmonic(&t, &f, w, 0.0, b);
        assert!((a - 3.0).abs() < 1e-4, "{a}");
        assert!((ph - 0.4).abs() < 1e-4, "{ph}");
        assert!(window_mean(&t, &f, 0.0, b).abs() < 1e-4);
        assert!((std_dev(&[1.0, 3.0]) - 1.0).abs() < 1e-15);
    }
}
