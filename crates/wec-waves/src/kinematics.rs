//! Linear wave kinematics: the undisturbed particle velocity below the free surface
//! (MODEL.md §1, §9; linear (Airy) theory, finite or infinite depth).
//!
//! For a component of elevation `η = Re[η̂ e^{iωt}]` at the origin travelling towards β, the
//! elevation at `(x, y)` is `η̂ e^{−ik(x cos β + y sin β)}` and the particle velocity at depth
//! `z` (`−h ≤ z ≤ 0`, `z` up, MODEL.md §0) has the complex amplitudes (time factor `e^{+iωt}`)
//!
//! `û_x = ω C(z) cos β η̂(x, y)`, `û_y = ω C(z) sin β η̂(x, y)`, `û_z = iω S(z) η̂(x, y)`,
//!
//! with `C = cosh k(z + h) / sinh kh`, `S = sinh k(z + h) / sinh kh` (`C = S = e^{kz}` in deep
//! water) and `k` from the dispersion relation (MODEL.md §1). At the surface of deep water
//! `û_z = iω η̂ = ∂η/∂t`. The hyperbolic ratios are evaluated through `e^{−2kh}`, so they do
//! not overflow for large `kh`.

use num_complex::Complex64;

use crate::components::WaveComponents;
use crate::dispersion::wavenumber;
use crate::error::WavesError;
use crate::Depth;

/// Check that `point = (x, y, z)` [m] lies in the water: finite, `z ≤ 0` (linear theory is
/// defined up to the still free surface) and `z ≥ −h` for finite depth `h`.
pub fn validate_point(point: [f64; 3], depth: Depth) -> Result<[f64; 3], WavesError> {
    for (i, name) in ["x", "y", "z"].iter().enumerate() {
        if !point[i].is_finite() {
            return Err(WavesError::invalid(
                format!("point {name}"),
                point[i],
                "finite (m)",
            ));
        }
    }
    let z = point[2];
    if z > 0.0 {
        return Err(WavesError::invalid(
            "point z",
            z,
            "<= 0 m (at or below the still water level)",
        ));
    }
    if let Depth::Finite(h) = depth {
        if z < -h {
            return Err(WavesError::invalid(
                "point z",
                z,
                format!(">= -h = {} m (above the sea bed)", -h),
            ));
        }
    }
    Ok(point)
}

/// Depth attenuation `(C, S)` of the horizontal and vertical velocity at `z` for wavenumber
/// `k` (module docs): `C = cosh k(z+h)/sinh kh`, `S = sinh k(z+h)/sinh kh`, deep water
/// `C = S = e^{kz}`.
pub fn depth_attenuation(k: f64, z: f64, depth: Depth) -> (f64, f64) {
    match depth {
        Depth::Infinite => {
            let e = (k * z).exp();
            (e, e)
        }
        Depth::Finite(h) => {
            // cosh k(z+h)/sinh kh = (e^{kz} + e^{−k(z+2h)}) / (1 − e^{−2kh}).
            let a = (k * z).exp();
            let b = (-k * (z + 2.0 * h)).exp();
            let d = 1.0 - (-2.0 * k * h).exp();
            ((a + b) / d, (a - b) / d)
        }
    }
}

/// Complex particle velocity `[û_x, û_y, û_z]` [m/s per m of elevation] at `point` for a
/// component of frequency `omega` [rad/s] and unit complex elevation amplitude at the origin,
/// travelling towards `heading` [rad] (module docs). `point` is expected valid
/// ([`validate_point`]).
pub fn velocity_transfer(
    omega: f64,
    heading: f64,
    point: [f64; 3],
    depth: Depth,
    g: f64,
) -> [Complex64; 3] {
    let k = wavenumber(omega, depth, g);
    let (c, s) = depth_attenuation(k, point[2], depth);
    let xi = point[0] * heading.cos() + point[1] * heading.sin();
    let eta = Complex64::from_polar(1.0, -k * xi);
    [
        eta * (omega * c * heading.cos()),
        eta * (omega * c * heading.sin()),
        eta * Complex64::new(0.0, omega * s),
    ]
}

impl WaveComponents {
    /// Undisturbed particle velocity `[u_x, u_y, u_z]` [m/s] at `point` [m] and time `t` [s]:
    /// the sum over the components of `Re[û e^{iω_i t}]` with `η̂_i = A_i e^{iφ_i}`
    /// (see [`velocity_transfer`]).
    pub fn particle_velocity(&self, point: [f64; 3], t: f64, depth: Depth, g: f64) -> [f64; 3] {
        let mut u = [0.0; 3];
        for i in 0..self.len() {
            let tr = velocity_transfer(self.omega[i], self.heading, point, depth, g);
            let e = Complex64::from_polar(self.amplitude[i], self.omega[i] * t + self.phase[i]);
            for q in 0..3 {
                u[q] += (tr[q] * e).re;
            }
        }
        u
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dispersion::wavenumber;

    /// Finite-depth velocity against the textbook real form and continuity
    /// `∂u/∂x + ∂w/∂z = 0`, and the kinematic surface condition `w(0) = ∂η/∂t`.
    #[test]
    fn velocity_matches_airy_theory() {
        let (g, h, a, w, ph) = (9.81, 20.0, 0.7, 0.9, 0.3);
        let depth = Depth::Finite(h);
        let wave = WaveComponents::regular(a, w, ph);
        let k = wavenumber(w, depth, g);
        for &(x, z, t) in &[(0.0, 0.0, 0.0), (3.0, -5.0, 1.7), (-7.0, -19.0, 4.2)] {
            let u = wave.particle_velocity([x, 0.0, z], t, depth, g);
            let th = w * t - k * x + ph;
            let ux = a * w * (k * (z + h)).cosh() / (k * h).sinh() * th.cos();
            let uz = -a * w * (k * (z + h)).sinh() / (k * h).sinh() * th.sin();
            assert!(
                (u[0] - ux).abs() < 1e-12 && (u[2] - uz).abs() < 1e-12,
                "{u:?}"
            );
            assert_eq!(u[1], 0.0);
            // Continuity by central differences.
            let d = 1e-4;
            let dudx = (wave.particle_velocity([x + d, 0.0, z], t, depth, g)[0]
                - wave.particle_velocity([x - d, 0.0, z], t, depth, g)[0])
                / (2.0 * d);
            let zc = z.min(-d);
            let dwdz = (wave.particle_velocity([x, 0.0, zc + d], t, depth, g)[2]
                - wave.particle_velocity([x, 0.0, zc - d], t, depth, g)[2])
                / (2.0 * d);
            let dudx_c = (wave.particle_velocity([x + d, 0.0, zc], t, depth, g)[0]
                - wave.particle_velocity([x - d, 0.0, zc], t, depth, g)[0])
                / (2.0 * d);
            assert!((dudx_c + dwdz).abs() < 1e-6, "{dudx} {dwdz}");
        }
        // Surface: w = ∂η/∂t.
        let t = 2.3;
        let w0 = wave.particle_velocity([0.0; 3], t, depth, g)[2];
        assert!((w0 + a * w * (w * t + ph).sin()).abs() < 1e-12);
        // The sea bed is impermeable.
        let wb = wave.particle_velocity([0.0, 0.0, -h], t, depth, g)[2];
        assert!(wb.abs() < 1e-12);
    }

    #[test]
    fn deep_water_limit_and_point_checks() {
        let (g, w) = (9.81, 1.1);
        let k = w * w / g;
        let (c, s) = depth_attenuation(k, -3.0, Depth::Finite(5000.0));
        let e = (-3.0 * k).exp();
        assert!((c - e).abs() < 1e-12 && (s - e).abs() < 1e-12);
        assert_eq!(depth_attenuation(k, -3.0, Depth::Infinite), (e, e));
        assert!(validate_point([0.0, 0.0, 0.1], Depth::Infinite).is_err());
        assert!(validate_point([0.0, 0.0, -30.0], Depth::Finite(20.0)).is_err());
        assert!(validate_point([f64::NAN, 0.0, -1.0], Depth::Infinite).is_err());
        let e = validate_point([0.0, 0.0, 2.0], Depth::Infinite)
            .unwrap_err()
            .to_string();
        assert!(e.contains("point z") && e.contains('2'), "{e}");
    }
}
