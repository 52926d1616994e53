//! Integrals of the Rankine source `1/|x − ξ|` and of its gradient over a flat polygonal panel.
//!
//! Exact (Hess & Smith 1964; Newman 1986, "Distributions of sources and normal dipoles over a
//! quadrilateral panel", J. Eng. Math. 20): with the panel in its plane, unit normal `n`,
//! height `z = n·(x − ξ)` of the field point, edges `k` from `v_k` to `v_{k+1}` of length
//! `d_k`, outward in-plane edge normals `ν_k = t_k × n`, `r_k = |x − v_k|` and
//! `L_k = ln[(r_k + r_{k+1} + d_k)/(r_k + r_{k+1} − d_k)] = ∫_edge dl/|x − ξ|`:
//!
//! * source potential `Φ = ∫ dS/R = Σ_k ν_k·(v_k − x) L_k − z Ω`,
//! * gradient `∇ₓΦ = −Σ_k ν_k L_k − Ω n`,
//!
//! where `Ω = ∫ z/R³ dS` is the signed solid angle the panel subtends (computed triangle by
//! triangle with the formula of Van Oosterom & Strackee 1983). The first identity follows from
//! `∇_ξ·(ρ/R) = 1/R + z²/R³` in the plane, the second from the divergence theorem in the
//! plane. On the panel itself (`z = 0`) `Ω` is its principal value 0; the jump `∓2π` of the
//! normal derivative is added by the caller.
//!
//! Far from the panel the exact formulas lose digits to cancellation and are needlessly
//! expensive: [`source_integral`] switches to a 2×2 Gauss rule beyond [`GAUSS_RATIO`] panel
//! radii (relative error ≲ (ρ/R)⁴ ≈ 10⁻⁴) and to the one-point rule beyond [`ONE_POINT_RATIO`]
//! (error ≈ (ρ/R)²/6 ≲ 5·10⁻⁴).

use crate::mesh::{Panel, Point};

/// Distance (in panel radii) beyond which a 2×2 Gauss rule replaces the exact integral.
pub const GAUSS_RATIO: f64 = 5.0;
/// Distance (in panel radii) beyond which the one-point (centroid) rule is used.
pub const ONE_POINT_RATIO: f64 = 18.0;

/// Exact `(∫ dS/R, ∇ₓ ∫ dS/R)` over a flat panel, `R = |x − ξ|`, [m, 1].
pub fn source_integral_exact(panel: &Panel, x: &Point) -> (f64, Point) {
    let n = panel.normal;
    let v = panel.corners();
    let m = v.len();
    let z = n.dot(&(x - panel.centroid));
    let mut phi = 0.0;
    let mut grad = Point::zeros();
    let r: [f64; 4] = std::array::from_fn(|k| if k < m { (x - v[k]).norm() } else { 0.0 });
    for k in 0..m {
        let (a, b) = (v[k], v[(k + 1) % m]);
        let e = b - a;
        let d = e.norm();
        if d == 0.0 {
            continue;
        }
        let nu = e.cross(&n) / d;
        let (r1, r2) = (r[k], r[(k + 1) % m]);
        let s = r1 + r2;
        // s − d ≥ 0 with equality only on the edge itself.
        let denom = (s - d).max(1e-300);
        let l = ((s + d) / denom).ln();
        phi += nu.dot(&(a - x)) * l;
        grad -= nu * l;
    }
    let omega = solid_angle(panel, x, z);
    phi -= z * omega;
    grad -= n * omega;
    (phi, grad)
}

/// Signed solid angle `Ω = ∫ z/R³ dS` [sr]: positive on the side the normal points to, `0`
/// in the panel's plane (principal value on the panel itself).
pub fn solid_angle(panel: &Panel, x: &Point, z: f64) -> f64 {
    if z.abs() <= 1e-12 * panel.radius {
        return 0.0;
    }
    let v = panel.corners();
    let a = v[0] - x;
    let na = a.norm();
    let mut omega = 0.0;
    for k in 1..v.len() - 1 {
        let b = v[k] - x;
        let c = v[k + 1] - x;
        let (nb, nc) = (b.norm(), c.norm());
        let num = a.dot(&b.cross(&c));
        let den = na * nb * nc + a.dot(&b) * nc + a.dot(&c) * nb + b.dot(&c) * na;
        omega -= 2.0 * num.atan2(den);
    }
    omega
}

/// `(∫ dS/R, ∇ₓ ∫ dS/R)` over a panel, exact near it and by Gauss rules far away (see the
/// module documentation for the switch distances and their errors).
pub fn source_integral(panel: &Panel, x: &Point) -> (f64, Point) {
    let d = (x - panel.centroid).norm();
    if d > ONE_POINT_RATIO * panel.radius {
        point_source(&panel.centroid, panel.area, x)
    } else if d > GAUSS_RATIO * panel.radius {
        let mut phi = 0.0;
        let mut grad = Point::zeros();
        for (p, w) in panel.gauss_points(2) {
            let (f, g) = point_source(&p, w, x);
            phi += f;
            grad += g;
        }
        (phi, grad)
    } else {
        source_integral_exact(panel, x)
    }
}

/// `(∫ dS/R, Ω)` over a flat panel in one pass, the two Rankine entries of the dense
/// assembly (`S` and, for the double layer, the solid angle `Ω = ∫ z/R³ dS` of
/// [`solid_angle`]), by the same rules as [`source_integral`] and the solver's far-field
/// dipole: beyond [`ONE_POINT_RATIO`] panel radii the centroid rule for both
/// (`A/R`, `A n·(x − c)/R³`); beyond [`GAUSS_RATIO`] the 2×2 Gauss rule `gauss2` (the
/// panel's points and weights, as [`Panel::gauss_points`]`(2)`) for the potential and the
/// exact `Ω`; nearer, the exact integrals with `Ω` evaluated once for both and no gradient.
/// Returns the same numbers as `(source_integral(p, x).0, Ω)` up to the order of summation.
pub fn source_and_solid_angle(panel: &Panel, gauss2: &[(Point, f64)], x: &Point) -> (f64, f64) {
    let rv = x - panel.centroid;
    let d2 = rv.norm_squared();
    let n = panel.normal;
    let z = n.dot(&rv);
    let r1 = ONE_POINT_RATIO * panel.radius;
    if d2 > r1 * r1 {
        let d = d2.sqrt();
        return (panel.area / d, panel.area * z / (d2 * d));
    }
    let omega = solid_angle(panel, x, z);
    let rg = GAUSS_RATIO * panel.radius;
    if d2 > rg * rg {
        let phi = gauss2
            .iter()
            .map(|(p, w)| {
                let r = x - p;
                w / r.norm_squared().sqrt()
            })
            .sum();
        return (phi, omega);
    }
    let v = panel.corners();
    let m = v.len();
    let r: [f64; 4] = std::array::from_fn(|k| if k < m { (x - v[k]).norm() } else { 0.0 });
    let mut phi = 0.0;
    for k in 0..m {
        let (a, b) = (v[k], v[(k + 1) % m]);
        let e = b - a;
        let d = e.norm();
        if d == 0.0 {
            continue;
        }
        let nu = e.cross(&n) / d;
        let s = r[k] + r[(k + 1) % m];
        let denom = (s - d).max(1e-300);
        phi += nu.dot(&(a - x)) * ((s + d) / denom).ln();
    }
    (phi - z * omega, omega)
}

/// A point source of weight `w` at `p`: `(w/R, −w (x − p)/R³)`.
#[inline]
fn point_source(p: &Point, w: f64, x: &Point) -> (f64, Point) {
    let r = x - p;
    let d2 = r.norm_squared();
    let d = d2.sqrt();
    (w / d, -r * (w / (d2 * d)))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Reference by brute force: the panel cut into `m × m` sub-quadrilaterals, each
    /// integrated by a 3×3 Gauss rule (only for points not on the panel).
    fn brute(panel: &Panel, x: &Point, m: usize) -> (f64, Point) {
        let v = panel.vertices;
        let bil = |s: f64, t: f64| {
            (1.0 - s) * (1.0 - t) * v[0]
                + s * (1.0 - t) * v[1]
                + s * t * v[2]
                + (1.0 - s) * t * v[3]
        };
        let mut phi = 0.0;
        let mut grad = Point::zeros();
        for i in 0..m {
            for j in 0..m {
                let s0 = i as f64 / m as f64;
                let s1 = (i + 1) as f64 / m as f64;
                let t0 = j as f64 / m as f64;
                let t1 = (j + 1) as f64 / m as f64;
                let sub = Panel::new(&[bil(s0, t0), bil(s1, t0), bil(s1, t1), bil(s0, t1)]);
                let Some(sub) = sub else { continue };
                for (p, w) in sub.gauss_points(3) {
                    let r = x - p;
                    let d = r.norm();
                    phi += w / d;
                    grad -= r * (w / (d * d * d));
                }
            }
        }
        (phi, grad)
    }

    fn quad() -> Panel {
        Panel::new(&[
            Point::new(0.0, 0.0, 0.0),
            Point::new(1.2, 0.1, 0.0),
            Point::new(1.0, 0.9, 0.0),
            Point::new(-0.1, 0.7, 0.0),
        ])
        .unwrap()
    }

    #[test]
    fn square_centre_value_is_4_ln_1_plus_sqrt2() {
        let p = Panel::new(&[
            Point::new(-0.5, -0.5, 0.0),
            Point::new(0.5, -0.5, 0.0),
            Point::new(0.5, 0.5, 0.0),
            Point::new(-0.5, 0.5, 0.0),
        ])
        .unwrap();
        let (phi, grad) = source_integral_exact(&p, &Point::zeros());
        assert!((phi - 4.0 * (1.0 + 2f64.sqrt()).ln()).abs() < 1e-14);
        assert!(grad.norm() < 1e-14);
        // On the axis of a unit square, Ω = 4 asin(1/(1 + 4 d²)); ∂Φ/∂z = −Ω → −2π on it.
        for d in [1e-6, 0.3, 2.0] {
            let (_, g) = source_integral_exact(&p, &Point::new(0.0, 0.0, d));
            let omega = 4.0 * (1.0 / (1.0 + 4.0 * d * d)).asin();
            assert!((g.z + omega).abs() < 1e-9, "d = {d}: {g:?}");
        }
    }

    #[test]
    fn exact_integrals_match_brute_force_near_and_far() {
        let p = quad();
        let pts = [
            Point::new(0.5, 0.4, 0.3),
            Point::new(0.5, 0.4, -0.05),
            Point::new(1.5, -0.3, 0.2),
            Point::new(2.5, 0.4, 0.0),
            Point::new(-3.0, 2.0, 1.0),
            Point::new(0.2, 0.2, 4.0),
        ];
        for x in pts {
            let (a, ga) = source_integral_exact(&p, &x);
            let (b, gb) = brute(&p, &x, 60);
            assert!((a - b).abs() < 1e-6 * b.abs(), "{x:?}: {a} vs {b}");
            assert!(
                (ga - gb).norm() < 1e-5 * gb.norm().max(1e-3),
                "{x:?}: {ga:?} vs {gb:?}"
            );
        }
        // A triangle.
        let t = Panel::new(&[
            Point::new(0.0, 0.0, 0.0),
            Point::new(1.0, 0.0, 0.3),
            Point::new(0.2, 0.8, 0.1),
        ])
        .unwrap();
        let x = Point::new(0.4, 0.3, 0.5);
        let (a, ga) = source_integral_exact(&t, &x);
        let v = t.vertices;
        let mut b = 0.0;
        let mut gb = Point::zeros();
        // Brute force on the triangle: degenerate quad (v0, v1, v2, v2).
        let q = Panel {
            vertices: [v[0], v[1], v[2], v[2]],
            n_vertices: 4,
            ..t
        };
        let (bb, gg) = brute(&q, &x, 80);
        b += bb;
        gb += gg;
        assert!((a - b).abs() < 1e-5 * b, "{a} vs {b}");
        assert!((ga - gb).norm() < 1e-4 * gb.norm());
    }

    /// The one-pass `(S, Ω)` equals the separate evaluations (the rules of
    /// [`source_integral`] and the solver's far-field dipole) at every distance.
    #[test]
    fn one_pass_source_and_solid_angle_match_the_separate_rules() {
        let p = quad();
        let g2 = p.gauss_points(2);
        for ratio in [0.0, 0.3, 1.0, 3.0, 4.9, 5.1, 10.0, 17.9, 18.1, 40.0] {
            for dir in [Point::new(1.0, 0.0, 0.0), Point::new(0.3, 0.4, 0.866)] {
                let x = p.centroid + dir.normalize() * ratio * p.radius;
                let (a, o) = source_and_solid_angle(&p, &g2, &x);
                let b = source_integral(&p, &x).0;
                let rv = x - p.centroid;
                let d = rv.norm();
                let o_ref = if d > ONE_POINT_RATIO * p.radius {
                    p.area * p.normal.dot(&rv) / (d * d * d)
                } else {
                    solid_angle(&p, &x, p.normal.dot(&rv))
                };
                assert!(
                    (a - b).abs() <= 1e-14 * b.abs(),
                    "ratio {ratio}: {a} vs {b}"
                );
                assert!(
                    (o - o_ref).abs() <= 1e-14 * o_ref.abs().max(1e-300),
                    "ratio {ratio}: {o} vs {o_ref}"
                );
            }
        }
    }

    #[test]
    fn far_field_rules_are_accurate_where_they_switch_in() {
        let p = quad();
        for ratio in [GAUSS_RATIO * 1.01, ONE_POINT_RATIO * 1.01] {
            for dir in [Point::new(1.0, 0.0, 0.0), Point::new(0.3, 0.4, 0.866)] {
                let x = p.centroid + dir.normalize() * ratio * p.radius;
                let (a, ga) = source_integral(&p, &x);
                let (b, gb) = source_integral_exact(&p, &x);
                assert!((a - b).abs() < 1e-3 * b, "ratio {ratio}: {a} vs {b}");
                assert!((ga - gb).norm() < 3e-3 * gb.norm(), "ratio {ratio}");
            }
        }
    }
}
