//! Hydrostatics and rigid-body mass of a floating body from its wetted-surface mesh.
//!
//! Volume integrals are turned into surface integrals by the divergence theorem over the
//! closed surface "wetted surface + waterplane"; each vector field used is vertical,
//! `F = (0, 0, F_z)` with `F_z = 0` on z = 0 (e.g. `∫ x dV = ∫ x z n_z dS`), so the waterplane
//! and any vertical wall adds nothing — a body whose mesh lacks a vertical wall (the float of
//! Exercise 3.3, whose hole is filled by body 2) still gets the right volume. Panels are
//! integrated with the 3×3 Gauss rule (exact for these polynomials on flat panels). The stiffness matrix is
//! the standard linear one (MODEL.md §2 and §6: `C33 = ρ g S_cs`, (3.9)), in the form used by
//! WAMIT, with rotations about a reference point.

use nalgebra::{Matrix3, Matrix6};

use crate::error::{require_positive, BemError};
use crate::mesh::{volume_estimates, Panel, Point};

/// Hydrostatic properties of the submerged part of a body (coordinates in the global frame).
#[derive(Clone, Debug, PartialEq)]
pub struct Hydrostatics {
    /// Displaced volume V [m³] (the `z` estimate `∫ z n_z dS`).
    pub volume: f64,
    /// The three divergence-theorem estimates `∫ x n_x`, `∫ y n_y`, `∫ z n_z` [m³]; their
    /// spread measures how well the mesh closes.
    pub volume_estimates: [f64; 3],
    /// Centre of buoyancy [m].
    pub centre_of_buoyancy: Point,
    /// Waterplane area `S_cs` [m²] (3.9).
    pub waterplane_area: f64,
    /// Centre of the waterplane (centre of flotation) `(x_f, y_f)` [m].
    pub waterplane_centre: [f64; 2],
    /// Waterplane second moments about the origin `[∫x² dA, ∫y² dA, ∫xy dA]` [m⁴].
    pub waterplane_moments: [f64; 3],
    /// Wetted area [m²].
    pub wetted_area: f64,
    /// Second moments of the displaced volume about the origin
    /// `[∫x², ∫y², ∫z², ∫xy, ∫xz, ∫yz] dV` [m⁵].
    pub volume_moments: [f64; 6],
}

/// Hydrostatics of the wetted panels of one body (closed below the waterline).
pub fn hydrostatics(panels: &[Panel]) -> Result<Hydrostatics, BemError> {
    let est = volume_estimates(panels);
    let mut v = 0.0;
    let mut first = Point::zeros();
    let mut wp = [0.0; 6]; // area, ∫x, ∫y, ∫x², ∫y², ∫xy
    let mut vm = [0.0; 6];
    let mut wet = 0.0;
    for p in panels {
        wet += p.area;
        for (q, w) in p.gauss_points(3) {
            let n = p.normal;
            let (x, y, z) = (q.x, q.y, q.z);
            // Every volume integral uses a field F = (0, 0, F_z) with F_z = 0 on z = 0, so
            // vertical walls missing from the mesh (e.g. where two bodies touch) add nothing.
            let zn = w * z * n.z;
            v += zn;
            first += Point::new(x * zn, y * zn, 0.5 * z * zn);
            let a = -w * n.z;
            wp[0] += a;
            wp[1] += a * x;
            wp[2] += a * y;
            wp[3] += a * x * x;
            wp[4] += a * y * y;
            wp[5] += a * x * y;
            vm[0] += x * x * zn;
            vm[1] += y * y * zn;
            vm[2] += z * z * zn / 3.0;
            vm[3] += x * y * zn;
            vm[4] += 0.5 * x * z * zn;
            vm[5] += 0.5 * y * z * zn;
        }
    }
    if !(v > 0.0) {
        return Err(BemError::Mesh(format!(
            "the submerged volume is {v:.6e} m³ ≤ 0: the normals point into the body or the \
             mesh is not below the waterline"
        )));
    }
    let xf = if wp[0] > 0.0 { wp[1] / wp[0] } else { 0.0 };
    let yf = if wp[0] > 0.0 { wp[2] / wp[0] } else { 0.0 };
    Ok(Hydrostatics {
        volume: v,
        volume_estimates: est,
        centre_of_buoyancy: first / v,
        waterplane_area: wp[0],
        waterplane_centre: [xf, yf],
        waterplane_moments: [wp[3], wp[4], wp[5]],
        wetted_area: wet,
        volume_moments: vm,
    })
}

impl Hydrostatics {
    /// Mass of the displaced water `ρ V` [kg]: the mass of a freely floating body.
    pub fn displaced_mass(&self, rho: f64) -> f64 {
        rho * self.volume
    }

    /// Inertia tensor [kg m²] about `reference` of the displaced water (density ρ filling the
    /// submerged volume): `ρ ∫ (|r|² I − r rᵀ) dV`, `r = x − reference`. A default for a body
    /// whose mass distribution is not given.
    pub fn displaced_inertia(&self, rho: f64, reference: Point) -> Matrix3<f64> {
        let [xx, yy, zz, xy, xz, yz] = self.volume_moments;
        let v = self.volume;
        let c = self.centre_of_buoyancy;
        let r = reference;
        // Second moments about the reference point.
        let sxx = xx - 2.0 * r.x * v * c.x + r.x * r.x * v;
        let syy = yy - 2.0 * r.y * v * c.y + r.y * r.y * v;
        let szz = zz - 2.0 * r.z * v * c.z + r.z * r.z * v;
        let sxy = xy - r.x * v * c.y - r.y * v * c.x + r.x * r.y * v;
        let sxz = xz - r.x * v * c.z - r.z * v * c.x + r.x * r.z * v;
        let syz = yz - r.y * v * c.z - r.z * v * c.y + r.y * r.z * v;
        rho * Matrix3::new(
            syy + szz,
            -sxy,
            -sxz,
            -sxy,
            sxx + szz,
            -syz,
            -sxz,
            -syz,
            sxx + syy,
        )
    }

    /// The 6×6 hydrostatic-gravitational stiffness [N/m, N, N m/rad] about `reference`
    /// (rotations about that point), for a body of mass `mass` [kg] with centre of gravity
    /// `cog` [m]; density ρ [kg/m³], gravity g [m/s²]. With primes for coordinates relative
    /// to the reference point:
    ///
    /// `C33 = ρ g S_cs` (3.9), `C34 = ρ g ∫y' dA`, `C35 = −ρ g ∫x' dA`,
    /// `C44 = ρ g (∫y'² dA + V z'_b) − m g z'_g`, `C55 = ρ g (∫x'² dA + V z'_b) − m g z'_g`,
    /// `C45 = −ρ g ∫x'y' dA`, `C46 = −ρ g V x'_b + m g x'_g`, `C56 = −ρ g V y'_b + m g y'_g`,
    /// with `C43 = C34`, `C53 = C35`, `C54 = C45`.
    pub fn stiffness(
        &self,
        rho: f64,
        g: f64,
        mass: f64,
        cog: Point,
        reference: Point,
    ) -> Result<Matrix6<f64>, BemError> {
        require_positive("density", rho)?;
        require_positive("gravity", g)?;
        if !(mass >= 0.0 && mass.is_finite()) {
            return Err(BemError::out_of_range("mass", mass, "a finite number ≥ 0"));
        }
        let r = reference;
        let a = self.waterplane_area;
        let [xf, yf] = self.waterplane_centre;
        let [ixx, iyy, ixy] = self.waterplane_moments;
        let sx = a * (xf - r.x); // ∫ x' dA
        let sy = a * (yf - r.y);
        let sxx = ixx - 2.0 * r.x * a * xf + r.x * r.x * a;
        let syy = iyy - 2.0 * r.y * a * yf + r.y * r.y * a;
        let sxy = ixy - r.x * a * yf - r.y * a * xf + r.x * r.y * a;
        let b = self.centre_of_buoyancy - r;
        let gg = cog - r;
        let (rg, v) = (rho * g, self.volume);
        let mut c = Matrix6::zeros();
        c[(2, 2)] = rg * a;
        c[(2, 3)] = rg * sy;
        c[(2, 4)] = -rg * sx;
        c[(3, 3)] = rg * (syy + v * b.z) - mass * g * gg.z;
        c[(4, 4)] = rg * (sxx + v * b.z) - mass * g * gg.z;
        c[(3, 4)] = -rg * sxy;
        c[(3, 5)] = -rg * v * b.x + mass * g * gg.x;
        c[(4, 5)] = -rg * v * b.y + mass * g * gg.y;
        c[(3, 2)] = c[(2, 3)];
        c[(4, 2)] = c[(2, 4)];
        c[(4, 3)] = c[(3, 4)];
        Ok(c)
    }
}

/// Rigid-body mass matrix [kg, kg m, kg m²] about `reference` for mass `m` [kg], centre of
/// gravity `cog` [m] and inertia tensor `inertia_cog` [kg m²] about the centre of gravity:
/// `[[m I, −m [c]×], [m [c]×, I_cog + m(|c|² I − c cᵀ)]]`, `c = cog − reference`.
pub fn rigid_body_mass(
    m: f64,
    cog: Point,
    inertia_cog: Matrix3<f64>,
    reference: Point,
) -> Matrix6<f64> {
    let c = cog - reference;
    let cx = Matrix3::new(0.0, -c.z, c.y, c.z, 0.0, -c.x, -c.y, c.x, 0.0);
    let i_ref = inertia_cog + m * (c.norm_squared() * Matrix3::identity() - c * c.transpose());
    let mut mm = Matrix6::zeros();
    mm.fixed_view_mut::<3, 3>(0, 0)
        .copy_from(&(m * Matrix3::identity()));
    mm.fixed_view_mut::<3, 3>(0, 3).copy_from(&(-m * cx));
    mm.fixed_view_mut::<3, 3>(3, 0).copy_from(&(m * cx));
    mm.fixed_view_mut::<3, 3>(3, 3).copy_from(&i_ref);
    mm
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::generate::{rectangular_box, vertical_cylinder};
    use crate::symmetry::Symmetry;

    #[test]
    fn box_hydrostatics_are_exact() {
        let (l, b, t) = (4.0, 2.0, 1.5);
        let m = rectangular_box(l, b, t, 4, 2, 3).unwrap();
        let h = hydrostatics(&m.panels().unwrap()).unwrap();
        let v = l * b * t;
        assert!((h.volume - v).abs() < 1e-12);
        for e in h.volume_estimates {
            assert!((e - v).abs() < 1e-12);
        }
        assert!((h.centre_of_buoyancy - Point::new(0.0, 0.0, -0.75)).norm() < 1e-12);
        assert!((h.waterplane_area - l * b).abs() < 1e-12);
        let ixx = b * l.powi(3) / 12.0; // ∫ x² dA
        assert!((h.waterplane_moments[0] - ixx).abs() < 1e-12);
        let (rho, g) = (1025.0, 9.81);
        let mass = h.displaced_mass(rho);
        let zg = -0.2;
        let c = h
            .stiffness(rho, g, mass, Point::new(0.0, 0.0, zg), Point::zeros())
            .unwrap();
        assert!((c[(2, 2)] - rho * g * l * b).abs() < 1e-6);
        // Pitch: ρ g (I_yy + V z_b) − m g z_g = ρ g V (BM + z_b − z_g).
        let c55 = rho * g * (ixx + v * (-0.75)) - mass * g * zg;
        assert!((c[(4, 4)] - c55).abs() < 1e-6 * c55.abs());
        // Inertia of the displaced water box about its centre of buoyancy.
        let i = h.displaced_inertia(rho, h.centre_of_buoyancy);
        let izz = mass * (l * l + b * b) / 12.0;
        assert!((i[(2, 2)] - izz).abs() < 1e-9 * izz);
        assert!(i[(0, 1)].abs() < 1e-9 * izz);
    }

    #[test]
    fn cylinder_stiffness_about_an_offset_point_and_mass_matrix() {
        let cyl = vertical_cylinder(1.0, 2.0, 64, 4, 4).unwrap();
        let m = cyl.mesh(Symmetry::None).unwrap().part;
        let h = hydrostatics(&m.panels().unwrap()).unwrap();
        let t = std::f64::consts::TAU / 64.0;
        let area = 32.0 * t.sin();
        assert!((h.waterplane_area - area).abs() < 1e-12);
        assert!((h.volume - 2.0 * area).abs() < 1e-12);
        let r = Point::new(0.5, 0.0, 0.0);
        let c = h.stiffness(1000.0, 9.81, 0.0, Point::zeros(), r).unwrap();
        // Heave-pitch coupling about a point off the centre of flotation: −ρ g S (x_f − x_r).
        assert!((c[(2, 4)] - 1000.0 * 9.81 * area * 0.5).abs() < 1e-6);
        let mm = rigid_body_mass(
            10.0,
            Point::new(0.0, 0.0, -1.0),
            Matrix3::identity(),
            Point::zeros(),
        );
        // Surge–pitch coupling m z_g (positive pitch moves a point below the axis along −x … )
        assert!((mm[(0, 4)] - (-10.0)).abs() < 1e-12);
        assert!((mm[(4, 0)] - mm[(0, 4)]).abs() < 1e-12);
        assert!((mm[(3, 3)] - 11.0).abs() < 1e-12);
    }
}
