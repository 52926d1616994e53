//! Mesh generators: bodies of revolution from a meridian profile (hemisphere, truncated
//! vertical cylinder, annulus, the conical-bottom float of Exercise 3.3), rectangular boxes and
//! thin plates, and interior free-surface lids for irregular-frequency removal.

use std::f64::consts::{PI, TAU};

use crate::error::{require_count, require_positive, BemError};
use crate::mesh::{Mesh, Point};
use crate::symmetry::{SymmetricMesh, Symmetry};

/// A body of revolution about the `z` axis, described by its discretised meridian profile.
///
/// The profile nodes `(r, z)` run from the waterline downward (and, for a body with a central
/// hole, back up its inner wall), so that revolving them counter-clockwise about `z` gives
/// outward normals. The last node may lie on the axis (`r = 0`), where the panels become
/// triangles.
#[derive(Clone, Debug, PartialEq)]
pub struct Axisymmetric {
    /// Profile nodes `(r, z)` [m], `r ≥ 0`, `z ≤ 0`.
    pub profile: Vec<[f64; 2]>,
    /// Number of panels around the full circle.
    pub n_theta: usize,
}

/// A polyline profile built segment by segment, each segment cut into equal pieces.
#[derive(Clone, Debug, PartialEq)]
pub struct ProfileBuilder {
    nodes: Vec<[f64; 2]>,
}

/// The most panels a generator builds: 10⁶, far beyond what the dense BEM solver can take
/// on any workstation (its own memory guard, [`crate::solver::memory_estimate`], decides
/// below that); a larger request (e.g. a draught of 1e308 m at a fixed panel size) is an
/// error naming the count instead of an allocation failure.
pub const MAX_GENERATED_PANELS: usize = 1_000_000;

/// Refuse more than [`MAX_GENERATED_PANELS`] panels (`count` as a float so that products of
/// absurd counts cannot overflow).
fn check_generated(what: &str, count: f64) -> Result<(), BemError> {
    if count <= MAX_GENERATED_PANELS as f64 {
        Ok(())
    } else {
        Err(BemError::out_of_range(
            &format!("number of panels of the {what}"),
            format!("{count:.3e}"),
            &format!("at most {MAX_GENERATED_PANELS} (use a coarser --panels or a smaller body)"),
        ))
    }
}

impl ProfileBuilder {
    /// Start at `(r, z)` [m].
    pub fn start(r: f64, z: f64) -> Self {
        ProfileBuilder {
            nodes: vec![[r, z]],
        }
    }

    /// A straight segment to `(r, z)` cut into `n ≥ 1` equal pieces (`n` is clamped to
    /// [`MAX_GENERATED_PANELS`]` + 1`, which [`Axisymmetric::new`] then refuses, so an absurd
    /// count cannot exhaust memory here).
    pub fn line_to(mut self, r: f64, z: f64, n: usize) -> Self {
        let [r0, z0] = *self.nodes.last().expect("profile has a start");
        let n = n.clamp(1, MAX_GENERATED_PANELS + 1);
        for k in 1..=n {
            let t = k as f64 / n as f64;
            self.nodes.push([r0 + t * (r - r0), z0 + t * (z - z0)]);
        }
        self
    }

    /// The nodes.
    pub fn build(self) -> Vec<[f64; 2]> {
        self.nodes
    }
}

impl Axisymmetric {
    /// A body of revolution from profile nodes and the number of panels around.
    ///
    /// Errors: fewer than 2 nodes, `n_theta < 3`, a node with `r < 0` or `z > 0`, or two
    /// consecutive equal nodes.
    pub fn new(profile: Vec<[f64; 2]>, n_theta: usize) -> Result<Self, BemError> {
        require_count("n_theta (panels around)", n_theta, 3)?;
        check_generated(
            "body of revolution",
            profile.len().saturating_sub(1) as f64 * n_theta as f64,
        )?;
        if profile.len() < 2 {
            return Err(BemError::Mesh(
                "an axisymmetric profile needs at least 2 nodes".into(),
            ));
        }
        for (k, &[r, z]) in profile.iter().enumerate() {
            if !(r >= 0.0 && r.is_finite()) {
                return Err(BemError::out_of_range(
                    &format!("profile node {k} radius"),
                    r,
                    "a finite number ≥ 0",
                ));
            }
            if !(z <= 0.0 && z.is_finite()) {
                return Err(BemError::out_of_range(
                    &format!("profile node {k} z"),
                    z,
                    "a finite number ≤ 0 (below the free surface)",
                ));
            }
        }
        if let Some(k) = (1..profile.len()).find(|&k| profile[k] == profile[k - 1]) {
            return Err(BemError::Mesh(format!(
                "profile nodes {} and {k} coincide",
                k - 1
            )));
        }
        Ok(Axisymmetric { profile, n_theta })
    }

    /// The sector of panel columns `j ∈ [j0, j1)` stored for `symmetry`, or an error when the
    /// number of panels around does not fit the symmetry.
    fn columns(&self, symmetry: Symmetry) -> Result<(i64, i64), BemError> {
        let n = self.n_theta as i64;
        let need = |m: i64, what: &str| -> Result<(), BemError> {
            if n % m == 0 {
                Ok(())
            } else {
                Err(BemError::out_of_range(
                    "n_theta (panels around)",
                    n,
                    &format!("a multiple of {m} for {what}"),
                ))
            }
        };
        match symmetry.validated()? {
            Symmetry::None => Ok((0, n)),
            Symmetry::MirrorY => need(2, "mirror symmetry in y = 0").map(|_| (0, n / 2)),
            Symmetry::MirrorX => need(4, "mirror symmetry in x = 0").map(|_| (-n / 4, n / 4)),
            Symmetry::MirrorXY => need(4, "mirror symmetry in x = 0 and y = 0").map(|_| (0, n / 4)),
            Symmetry::Rotation(m) => {
                need(m as i64, &format!("{m}-fold rotational symmetry")).map(|_| (0, n / m as i64))
            }
        }
    }

    fn revolve(nodes: &[[f64; 2]], n_theta: usize, cols: (i64, i64)) -> Mesh {
        let point = |k: usize, j: i64| {
            let [r, z] = nodes[k];
            if r == 0.0 {
                Point::new(0.0, 0.0, z)
            } else {
                let t = TAU * j as f64 / n_theta as f64;
                Point::new(r * t.cos(), r * t.sin(), z)
            }
        };
        let mut polys = Vec::new();
        for j in cols.0..cols.1 {
            for k in 0..nodes.len() - 1 {
                polys.push(vec![
                    point(k, j),
                    point(k + 1, j),
                    point(k + 1, j + 1),
                    point(k, j + 1),
                ]);
            }
        }
        Mesh::from_polygons(&polys)
    }

    /// The panel mesh (or the part of it that `symmetry` needs): `(nodes − 1) × n_theta`
    /// panels in the whole, triangles next to the axis.
    pub fn mesh(&self, symmetry: Symmetry) -> Result<SymmetricMesh, BemError> {
        let cols = self.columns(symmetry)?;
        Ok(SymmetricMesh {
            part: Self::revolve(&self.profile, self.n_theta, cols),
            symmetry,
        })
    }

    /// Volume of the polygonal body of revolution [m³] (Pappus: `2π ∫ r dA` of the region
    /// between the profile and the axis or the free surface), the exact volume of the mesh
    /// in the limit `n_theta → ∞`.
    pub fn profile_volume(&self) -> f64 {
        // V = π ∮ r² dz over the closed meridian (profile + free-surface segment), with the
        // orientation of the profile (downward along the outer side) giving V > 0.
        let p = &self.profile;
        let mut v = 0.0;
        for w in p.windows(2) {
            let ([r0, z0], [r1, z1]) = (w[0], w[1]);
            v += (z0 - z1) * (r0 * r0 + r0 * r1 + r1 * r1) / 3.0;
        }
        PI * v
    }

    /// An interior free-surface lid at depth `z` [m] (`z ≤ 0`), inside the body: the disk or
    /// annulus between the profile's crossings of that level, `n_r` panels radially, with the
    /// same `n_theta` and symmetry as the body; normals point up (+z).
    ///
    /// Used for irregular-frequency removal ([`crate::solver::IrregularFrequencies`]). Errors
    /// when the level does not cut the profile.
    pub fn lid(&self, z: f64, n_r: usize, symmetry: Symmetry) -> Result<SymmetricMesh, BemError> {
        require_count("lid radial panels", n_r, 1)?;
        check_generated("lid", n_r as f64 * self.n_theta as f64)?;
        if !(z <= 0.0 && z.is_finite()) {
            return Err(BemError::out_of_range(
                "lid depth z",
                z,
                "a finite number ≤ 0",
            ));
        }
        let p = &self.profile;
        let mut radii = Vec::new();
        for w in p.windows(2) {
            let ([r0, z0], [r1, z1]) = (w[0], w[1]);
            if (z0 - z) * (z1 - z) <= 0.0 && z0 != z1 {
                let t = (z - z0) / (z1 - z0);
                radii.push(r0 + t * (r1 - r0));
            } else if z0 == z && z1 == z {
                radii.push(r0);
                radii.push(r1);
            }
        }
        radii.sort_by(f64::total_cmp);
        radii.dedup_by(|a, b| (*a - *b).abs() < 1e-12 * (1.0 + b.abs()));
        let (r_in, r_out) = match radii.len() {
            0 => {
                return Err(BemError::Mesh(format!(
                    "the lid level z = {z} does not cut the body profile"
                )))
            }
            1 => (0.0, radii[0]),
            _ => (radii[0], radii[radii.len() - 1]),
        };
        // With a single crossing the profile must end on the axis for the disk to be inside.
        if radii.len() == 1 && p.last().is_some_and(|q| q[0] > 1e-12) && p[0][0] > 1e-12 {
            // The body does not close on the axis: the interior is an annulus whose inner
            // wall never reaches this level; use the disk anyway only if the profile's inner
            // end is at the axis.
            return Err(BemError::Mesh(format!(
                "the lid level z = {z} cuts the profile only once and the profile does not end \
                 on the axis"
            )));
        }
        if !(r_out > r_in) {
            return Err(BemError::Mesh(format!(
                "the lid level z = {z} gives an empty lid (radii {r_in} to {r_out})"
            )));
        }
        let nodes: Vec<[f64; 2]> = (0..=n_r)
            .map(|k| [r_in + (r_out - r_in) * k as f64 / n_r as f64, z])
            .collect();
        let cols = self.columns(symmetry)?;
        Ok(SymmetricMesh {
            part: Self::revolve(&nodes, self.n_theta, cols),
            symmetry,
        })
    }
}

/// Hemisphere of radius `a` [m] centred at the origin on the free surface (Exercise 3.1):
/// `n_phi` equal-angle panels from the waterline to the bottom, `n_theta` around.
pub fn hemisphere(a: f64, n_theta: usize, n_phi: usize) -> Result<Axisymmetric, BemError> {
    hemisphere_graded(a, n_theta, n_phi, 0.0)
}

/// Hemisphere like [`hemisphere`] with the meridian nodes graded towards the waterline:
/// node `k` at the polar angle `φ_k = (π/2)[(1 − γ) t + γ (1 − cos(π t/2))]`, `t = k/n_phi`,
/// `γ = grading ∈ [0, 1)` (0: equal angles; the first panel is `1 − γ/2` times as tall as
/// the mean at γ ≪ 1 and `1 − γ` times at most). Radiation damping at high `ka` is set by
/// the flow within `~1/K` of the free surface, which the grading resolves: with γ = 0.6 the
/// error of B* at ka = 3 on a 32 × 8 mesh drops from 5.5 % to 2.2 %.
pub fn hemisphere_graded(
    a: f64,
    n_theta: usize,
    n_phi: usize,
    grading: f64,
) -> Result<Axisymmetric, BemError> {
    require_positive("radius", a)?;
    require_count("n_phi (panels from waterline to bottom)", n_phi, 1)?;
    check_generated("hemisphere", n_phi as f64 * n_theta as f64)?;
    if !(0.0..1.0).contains(&grading) {
        return Err(BemError::out_of_range("grading", grading, "0 ≤ γ < 1"));
    }
    let profile = (0..=n_phi)
        .map(|k| {
            let t = k as f64 / n_phi as f64;
            let phi = 0.5 * PI * ((1.0 - grading) * t + grading * (1.0 - (0.5 * PI * t).cos()));
            if k == n_phi {
                [0.0, -a]
            } else {
                [a * phi.cos(), -a * phi.sin()]
            }
        })
        .collect();
    Axisymmetric::new(profile, n_theta)
}

/// Truncated vertical circular cylinder of radius `a` and draught `draft` [m]: `n_z` panels
/// down the wall, `n_r` across the flat bottom, `n_theta` around.
pub fn vertical_cylinder(
    a: f64,
    draft: f64,
    n_theta: usize,
    n_z: usize,
    n_r: usize,
) -> Result<Axisymmetric, BemError> {
    require_positive("radius", a)?;
    require_positive("draft", draft)?;
    require_count("n_z (wall panels)", n_z, 1)?;
    require_count("n_r (bottom panels)", n_r, 1)?;
    let profile = ProfileBuilder::start(a, 0.0)
        .line_to(a, -draft, n_z)
        .line_to(0.0, -draft, n_r)
        .build();
    Axisymmetric::new(profile, n_theta)
}

/// Annular (ring) float of outer radius `a`, inner radius `b` and draught `draft` [m] with a
/// flat bottom: outer wall, bottom, inner wall.
pub fn annulus(
    a: f64,
    b: f64,
    draft: f64,
    n_theta: usize,
    n_z: usize,
    n_r: usize,
) -> Result<Axisymmetric, BemError> {
    require_positive("outer radius", a)?;
    require_positive("inner radius", b)?;
    require_positive("draft", draft)?;
    if b >= a {
        return Err(BemError::out_of_range(
            "inner radius",
            b,
            &format!("less than the outer radius {a}"),
        ));
    }
    require_count("n_z (wall panels)", n_z, 1)?;
    require_count("n_r (bottom panels)", n_r, 1)?;
    let profile = ProfileBuilder::start(a, 0.0)
        .line_to(a, -draft, n_z)
        .line_to(b, -draft, n_r)
        .line_to(b, 0.0, n_z)
        .build();
    Axisymmetric::new(profile, n_theta)
}

/// Geometry of the Exercise 3.3 float (MODEL.md §6, Fig. 3.12): outer radius `a`, vertical
/// wall to the draught `c`, then a conical bottom whose generatrices make the angle
/// `semi_angle` [rad] with the axis, down to the inner radius `b` of the central hole.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ConicalFloat {
    /// Outer radius a [m].
    pub a: f64,
    /// Inner (hole) radius b [m].
    pub b: f64,
    /// Draught of the vertical wall c [m].
    pub c: f64,
    /// Semi-angle of the cone [rad] (between generatrix and axis).
    pub semi_angle: f64,
}

impl ConicalFloat {
    /// The chapter's case: `c = a`, `b = 0.4 a`, semi-angle 60°.
    pub fn exercise_3_3(a: f64) -> Self {
        ConicalFloat {
            a,
            b: 0.4 * a,
            c: a,
            semi_angle: 60f64.to_radians(),
        }
    }

    fn validated(&self) -> Result<(), BemError> {
        require_positive("outer radius a", self.a)?;
        require_positive("inner radius b", self.b)?;
        require_positive("wall draught c", self.c)?;
        if self.b >= self.a {
            return Err(BemError::out_of_range(
                "inner radius b",
                self.b,
                &format!("less than the outer radius a = {}", self.a),
            ));
        }
        if !(self.semi_angle > 0.0 && self.semi_angle < 0.5 * PI) {
            return Err(BemError::out_of_range(
                "cone semi-angle",
                self.semi_angle.to_degrees(),
                "between 0 and 90 degrees",
            ));
        }
        Ok(())
    }

    /// Depth of the cone's tip at the inner radius, `c + (a − b)/tan(semi-angle)` [m].
    pub fn bottom_depth(&self) -> f64 {
        self.c + (self.a - self.b) / self.semi_angle.tan()
    }

    /// Exact submerged volume [m³]: `π(a² − b²)c` plus the conical frustum minus the hole;
    /// 3.031 a³ for the chapter's case (MODEL.md §6).
    pub fn volume(&self) -> f64 {
        let h = self.bottom_depth() - self.c;
        let (a, b) = (self.a, self.b);
        PI * (a * a - b * b) * self.c + PI * h / 3.0 * (a * a + a * b + b * b) - PI * b * b * h
    }

    /// The closed float alone: outer wall (`n_wall` panels), cone (`n_cone`), inner wall of
    /// the hole (`n_inner`), `n_theta` around.
    pub fn closed(
        &self,
        n_theta: usize,
        n_wall: usize,
        n_cone: usize,
        n_inner: usize,
    ) -> Result<Axisymmetric, BemError> {
        self.validated()?;
        let d = self.bottom_depth();
        let profile = ProfileBuilder::start(self.a, 0.0)
            .line_to(self.a, -self.c, n_wall)
            .line_to(self.b, -d, n_cone)
            .line_to(self.b, 0.0, n_inner)
            .build();
        Axisymmetric::new(profile, n_theta)
    }

    /// The wetted surface of the float in the two-body device of Fig. 3.12: outer wall and
    /// cone only (the hole is filled by body 2).
    pub fn wetted(
        &self,
        n_theta: usize,
        n_wall: usize,
        n_cone: usize,
    ) -> Result<Axisymmetric, BemError> {
        self.validated()?;
        let profile = ProfileBuilder::start(self.a, 0.0)
            .line_to(self.a, -self.c, n_wall)
            .line_to(self.b, -self.bottom_depth(), n_cone)
            .build();
        Axisymmetric::new(profile, n_theta)
    }

    /// The wetted surface of body 2 of Fig. 3.12, the long cylinder of radius `b` through the
    /// float: its wall from the cone's tip down to the draught `d` [m] (`n_z` panels) and its
    /// flat bottom (`n_r` panels).
    pub fn inner_cylinder(
        &self,
        d: f64,
        n_theta: usize,
        n_z: usize,
        n_r: usize,
    ) -> Result<Axisymmetric, BemError> {
        self.validated()?;
        let top = self.bottom_depth();
        if !(d > top) {
            return Err(BemError::out_of_range(
                "draught d of body 2",
                d,
                &format!("greater than the float's bottom depth {top}"),
            ));
        }
        let profile = ProfileBuilder::start(self.b, -top)
            .line_to(self.b, -d, n_z)
            .line_to(0.0, -d, n_r)
            .build();
        Axisymmetric::new(profile, n_theta)
    }
}

/// Rectangular box `lx × ly` [m] (along x and y) of draught `draft`, centred on the z axis,
/// `nx × ny × nz` panels along its edges. With a small `lx` it is a thin vertical plate
/// (a flap); see [`thin_plate`].
pub fn rectangular_box(
    lx: f64,
    ly: f64,
    draft: f64,
    nx: usize,
    ny: usize,
    nz: usize,
) -> Result<Mesh, BemError> {
    require_positive("length lx", lx)?;
    require_positive("width ly", ly)?;
    require_positive("draft", draft)?;
    require_count("nx", nx, 1)?;
    require_count("ny", ny, 1)?;
    require_count("nz", nz, 1)?;
    let (fx, fy, fz) = (nx as f64, ny as f64, nz as f64);
    check_generated("box", 2.0 * (fy * fz + fx * fz) + fx * fy)?;
    let (hx, hy) = (0.5 * lx, 0.5 * ly);
    let x = |i: usize| -hx + lx * i as f64 / nx as f64;
    let y = |j: usize| -hy + ly * j as f64 / ny as f64;
    let z = |k: usize| -draft * k as f64 / nz as f64;
    let mut polys: Vec<Vec<Point>> = Vec::new();
    // Side x = +hx (normal +x): (y, z) counter-clockwise seen from +x.
    for j in 0..ny {
        for k in 0..nz {
            polys.push(vec![
                Point::new(hx, y(j), z(k)),
                Point::new(hx, y(j), z(k + 1)),
                Point::new(hx, y(j + 1), z(k + 1)),
                Point::new(hx, y(j + 1), z(k)),
            ]);
            polys.push(vec![
                Point::new(-hx, y(j), z(k)),
                Point::new(-hx, y(j + 1), z(k)),
                Point::new(-hx, y(j + 1), z(k + 1)),
                Point::new(-hx, y(j), z(k + 1)),
            ]);
        }
    }
    for i in 0..nx {
        for k in 0..nz {
            polys.push(vec![
                Point::new(x(i), hy, z(k)),
                Point::new(x(i + 1), hy, z(k)),
                Point::new(x(i + 1), hy, z(k + 1)),
                Point::new(x(i), hy, z(k + 1)),
            ]);
            polys.push(vec![
                Point::new(x(i), -hy, z(k)),
                Point::new(x(i), -hy, z(k + 1)),
                Point::new(x(i + 1), -hy, z(k + 1)),
                Point::new(x(i + 1), -hy, z(k)),
            ]);
        }
        for j in 0..ny {
            polys.push(vec![
                Point::new(x(i), y(j), -draft),
                Point::new(x(i), y(j + 1), -draft),
                Point::new(x(i + 1), y(j + 1), -draft),
                Point::new(x(i + 1), y(j), -draft),
            ]);
        }
    }
    Ok(Mesh::from_polygons(&polys))
}

/// A thin surface-piercing vertical plate (a bottom-hinged flap without its hinge): width
/// `width` along y, thickness `thickness` along x, draught `draft` [m]; `n_w × n_z` panels on
/// each face, two across the thickness (so the mesh keeps both mirror symmetries).
pub fn thin_plate(
    width: f64,
    thickness: f64,
    draft: f64,
    n_w: usize,
    n_z: usize,
) -> Result<Mesh, BemError> {
    // Two panels across the thickness, so that the mesh splits on x = 0 and the plate has
    // the mirror symmetries (xOz, yOz) its shape has (one straddling panel had none).
    rectangular_box(thickness, width, draft, 2, n_w, n_z)
}

/// An interior free-surface lid at depth `z` [m] for any body whose cross-section at that
/// level is star-shaped about its centroid: the section polygon is cut from the mesh, then
/// filled by `n_rings` rings of panels; normals point up. Each closed section loop gives one
/// lid (nested loops — bodies with a moonpool — are not handled: use an axisymmetric lid).
pub fn lid_from_section(mesh: &Mesh, z: f64, n_rings: usize) -> Result<Mesh, BemError> {
    require_count("lid rings", n_rings, 1)?;
    let loops = section_loops(mesh, z)?;
    if loops.is_empty() {
        return Err(BemError::Mesh(format!(
            "the plane z = {z} does not cut the mesh: no lid"
        )));
    }
    let mut polys = Vec::new();
    for l in loops {
        fill_star(&l, n_rings, &mut polys);
    }
    Ok(Mesh::from_polygons(&polys))
}

/// An interior free-surface lid at z = 0 for any body whose waterline loops are star-shaped
/// about their centroids: the loops of waterline edges (edges at z = 0 used by one panel)
/// are filled by `n_rings` rings of panels; normals point up. Every loop is filled, so a
/// body with a moonpool would get a "lid" on the moonpool's free surface, which is fluid:
/// use an axisymmetric lid ([`Axisymmetric::lid`]) or none for such bodies.
pub fn lid_from_waterline(mesh: &Mesh, n_rings: usize) -> Result<Mesh, BemError> {
    require_count("lid rings", n_rings, 1)?;
    let tol = 1e-6 * mesh.size().max(1e-300);
    let m = mesh.merged_vertices(tol);
    let mut count: std::collections::HashMap<(usize, usize), (usize, usize, usize)> =
        std::collections::HashMap::new();
    for f in &m.faces {
        let idx = f.indices();
        for k in 0..idx.len() {
            let (a, b) = (idx[k], idx[(k + 1) % idx.len()]);
            let key = (a.min(b), a.max(b));
            let e = count.entry(key).or_insert((0, a, b));
            e.0 += 1;
        }
    }
    // Waterline edges, oriented as their panel traverses them.
    let mut next: std::collections::HashMap<usize, usize> = std::collections::HashMap::new();
    for &(c, a, b) in count.values() {
        if c == 1 && m.vertices[a].z.abs() <= tol && m.vertices[b].z.abs() <= tol {
            next.insert(a, b);
        }
    }
    if next.is_empty() {
        return Err(BemError::Mesh(
            "the mesh has no waterline (no open edges at z = 0): no lid".into(),
        ));
    }
    let mut loops = Vec::new();
    let mut seen = std::collections::HashSet::new();
    let mut starts: Vec<usize> = next.keys().copied().collect();
    starts.sort_unstable();
    for s in starts {
        if seen.contains(&s) {
            continue;
        }
        let mut l = vec![s];
        seen.insert(s);
        let mut v = s;
        loop {
            let Some(&w) = next.get(&v) else {
                return Err(BemError::Mesh("the waterline is not a closed curve".into()));
            };
            if w == s {
                break;
            }
            if !seen.insert(w) {
                return Err(BemError::Mesh("the waterline crosses itself".into()));
            }
            l.push(w);
            v = w;
        }
        loops.push(
            l.iter()
                .map(|&i| Point::new(m.vertices[i].x, m.vertices[i].y, 0.0))
                .collect::<Vec<_>>(),
        );
    }
    let mut polys = Vec::new();
    for l in loops {
        fill_star(&l, n_rings, &mut polys);
    }
    Ok(Mesh::from_polygons(&polys))
}

/// Fill a closed loop, star-shaped about its vertex centroid, with rings of panels facing up.
fn fill_star(l: &[Point], n_rings: usize, polys: &mut Vec<Vec<Point>>) {
    let c = l.iter().sum::<Point>() / l.len() as f64;
    let area: f64 = (0..l.len())
        .map(|k| {
            let (p, q) = (l[k] - c, l[(k + 1) % l.len()] - c);
            0.5 * (p.x * q.y - p.y * q.x)
        })
        .sum();
    let l: Vec<Point> = if area < 0.0 {
        l.iter().rev().copied().collect()
    } else {
        l.to_vec()
    };
    let ring = |m: usize, k: usize| c + (l[k % l.len()] - c) * (m as f64 / n_rings as f64);
    for k in 0..l.len() {
        polys.push(vec![c, ring(1, k), ring(1, k + 1)]);
        for m in 1..n_rings {
            polys.push(vec![
                ring(m, k),
                ring(m + 1, k),
                ring(m + 1, k + 1),
                ring(m, k + 1),
            ]);
        }
    }
}

/// Closed loops of the intersection of the mesh with the plane `z = z0`.
fn section_loops(mesh: &Mesh, z0: f64) -> Result<Vec<Vec<Point>>, BemError> {
    let tol = 1e-9 * mesh.size().max(1e-300);
    let mut segs: Vec<(Point, Point)> = Vec::new();
    for i in 0..mesh.n_panels() {
        let pts = mesh.face_points(i);
        let mut cut = Vec::new();
        for k in 0..pts.len() {
            let (p, q) = (pts[k], pts[(k + 1) % pts.len()]);
            let (dp, dq) = (p.z - z0, q.z - z0);
            if (dp < 0.0) != (dq < 0.0) {
                let t = dp / (dp - dq);
                cut.push(p + t * (q - p));
            }
        }
        if cut.len() == 2 {
            segs.push((cut[0], cut[1]));
        }
    }
    let mut loops = Vec::new();
    while let Some((a, b)) = segs.pop() {
        let mut l = vec![a, b];
        loop {
            let end = *l.last().expect("non-empty");
            let Some(k) = segs
                .iter()
                .position(|(p, q)| (p - end).norm() < tol * 1e3 || (q - end).norm() < tol * 1e3)
            else {
                break;
            };
            let (p, q) = segs.swap_remove(k);
            l.push(if (p - end).norm() < tol * 1e3 { q } else { p });
        }
        if (l[0] - l[l.len() - 1]).norm() < tol * 1e3 {
            l.pop();
            if l.len() >= 3 {
                loops.push(l);
            }
        } else {
            return Err(BemError::Mesh(format!(
                "the section of the mesh at z = {z0} is not a closed curve"
            )));
        }
    }
    Ok(loops)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::volume_estimates;

    #[test]
    fn exercise_3_3_float_volume_is_3_031_a3() {
        let f = ConicalFloat::exercise_3_3(1.0);
        assert!((f.volume() - 3.031).abs() < 5e-4, "{}", f.volume());
        let body = f.closed(64, 8, 8, 10).unwrap();
        assert!((body.profile_volume() - f.volume()).abs() < 1e-12);
        let m = body.mesh(Symmetry::None).unwrap().part;
        let v = volume_estimates(&m.panels().unwrap());
        // The polygonal cross-section loses (1 − sin(2π/n)/(2π/n)) of the volume.
        let t = TAU / 64.0;
        let shrink = t.sin() / t;
        for vk in v {
            assert!((vk - f.volume() * shrink).abs() < 1e-10, "{vk}");
        }
        m.check(&[]).unwrap();
    }

    #[test]
    fn hemisphere_mesh_is_closed_below_waterline_and_outward() {
        let h = hemisphere(2.0, 24, 8).unwrap();
        for sym in [
            Symmetry::None,
            Symmetry::MirrorY,
            Symmetry::MirrorXY,
            Symmetry::Rotation(24),
        ] {
            let s = h.mesh(sym).unwrap();
            s.check_region().unwrap();
            let full = s.full();
            let r = full.check(&[]).unwrap();
            assert_eq!(r.n_panels, 24 * 8);
            assert_eq!(r.waterline_edges, 24);
            let part = s.part.check(&sym.boundary_planes()).unwrap();
            assert!((part.volume * sym.order() as f64 - r.volume).abs() < 1e-9 * r.volume);
        }
        assert!(hemisphere(2.0, 25, 8)
            .unwrap()
            .mesh(Symmetry::MirrorY)
            .is_err());
    }

    #[test]
    fn lid_closes_the_interior_free_surface() {
        let h = hemisphere(1.0, 16, 6).unwrap();
        let lid = h.lid(0.0, 4, Symmetry::None).unwrap().part;
        let area: f64 = lid
            .panels()
            .unwrap()
            .iter()
            .map(|p| p.area * p.normal.z)
            .sum();
        let exact = 0.5 * 16.0 * (TAU / 16.0).sin();
        assert!((area - exact).abs() < 1e-12, "{area} vs {exact}");
        // The float's interior surface is an annulus.
        let f = ConicalFloat::exercise_3_3(1.0).closed(16, 4, 4, 4).unwrap();
        let lid = f.lid(-0.1, 3, Symmetry::None).unwrap().part;
        let area: f64 = lid.panels().unwrap().iter().map(|p| p.area).sum();
        let exact = 0.5 * 16.0 * (TAU / 16.0).sin() * (1.0 - 0.16);
        assert!((area - exact).abs() < 1e-12);
        // A generic lid from the waterline of a box.
        let b = rectangular_box(2.0, 1.0, 1.0, 4, 2, 2).unwrap();
        let lid = lid_from_waterline(&b, 2).unwrap();
        let area: f64 = lid
            .panels()
            .unwrap()
            .iter()
            .map(|p| p.area * p.normal.z)
            .sum();
        assert!((area - 2.0).abs() < 1e-12, "{area}");
        assert!(lid.vertices.iter().all(|v| v.z == 0.0));
        // A generic lid from the section of a box.
        let b = rectangular_box(2.0, 1.0, 1.0, 4, 2, 2).unwrap();
        let lid = lid_from_section(&b, -0.25, 3).unwrap();
        let area: f64 = lid
            .panels()
            .unwrap()
            .iter()
            .map(|p| p.area * p.normal.z)
            .sum();
        assert!((area - 2.0).abs() < 1e-12, "{area}");
    }

    #[test]
    fn box_is_closed_and_has_its_volume() {
        let b = rectangular_box(2.0, 1.0, 0.5, 4, 2, 2).unwrap();
        let r = b.check(&[]).unwrap();
        assert!((r.volume - 1.0).abs() < 1e-12);
        assert_eq!(r.waterline_edges, 2 * (4 + 2));
    }

    #[test]
    fn generators_reject_bad_input() {
        assert!(hemisphere(-1.0, 8, 4).is_err());
        assert!(hemisphere(1.0, 2, 4).is_err());
        assert!(vertical_cylinder(1.0, 0.0, 8, 2, 2).is_err());
        assert!(annulus(1.0, 2.0, 1.0, 8, 2, 2).is_err());
        let f = ConicalFloat::exercise_3_3(1.0);
        assert!(f.inner_cylinder(1.0, 8, 2, 2).is_err());
    }
}
