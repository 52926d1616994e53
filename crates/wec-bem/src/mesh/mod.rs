//! Panel meshes of the wetted surface: quadrilaterals and triangles with centroids, normals and
//! areas; generators ([`generate`]), file formats ([`io`]), checks and clipping.
//!
//! Conventions (MODEL.md §0): `z` up, `z = 0` the still free surface, lengths in metres. A panel's
//! vertices are listed counter-clockwise when seen from the fluid, so that the right-hand rule
//! gives the normal pointing *out of the body, into the water* — the normal of the boundary
//! conditions `∂φ_j/∂n = n_j` (3.19).

pub mod generate;
pub mod io;

use std::collections::HashMap;

use nalgebra::{Matrix3, Vector3};

use crate::error::BemError;

/// A point or vector in 3-D space [m].
pub type Point = Vector3<f64>;

/// One face of a mesh: vertex indices, counter-clockwise seen from the fluid.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Face {
    /// A triangle.
    Tri([usize; 3]),
    /// A quadrilateral (need not be exactly planar: it is projected on its mean plane).
    Quad([usize; 4]),
}

impl Face {
    /// The vertex indices (3 or 4).
    pub fn indices(&self) -> &[usize] {
        match self {
            Face::Tri(v) => v,
            Face::Quad(v) => v,
        }
    }

    /// The same face with the vertex order reversed (normal flipped).
    pub fn reversed(&self) -> Face {
        match *self {
            Face::Tri([a, b, c]) => Face::Tri([a, c, b]),
            Face::Quad([a, b, c, d]) => Face::Quad([a, d, c, b]),
        }
    }

    /// A face from 3 or 4 indices, dropping a repeated vertex (the GDF/NEMOH way of writing a
    /// triangle as a quadrilateral). `None` for fewer than 3 distinct vertices.
    pub fn from_indices(idx: &[usize]) -> Option<Face> {
        let mut v: Vec<usize> = Vec::with_capacity(4);
        for &i in idx {
            if v.last() != Some(&i) {
                v.push(i);
            }
        }
        while v.len() > 1 && v.first() == v.last() {
            v.pop();
        }
        match v.len() {
            3 => Some(Face::Tri([v[0], v[1], v[2]])),
            4 => Some(Face::Quad([v[0], v[1], v[2], v[3]])),
            _ => None,
        }
    }
}

/// Geometry of one flat panel: the face projected on its mean plane.
///
/// For a quadrilateral the normal is along the cross product of the diagonals, the mean plane
/// passes through the vertex average, and `area` is half the norm of that cross product (exact
/// for a planar quadrilateral).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Panel {
    /// Vertices projected on the mean plane (the 4th repeats the 3rd for a triangle).
    pub vertices: [Point; 4],
    /// Number of distinct vertices, 3 or 4.
    pub n_vertices: usize,
    /// Area centroid [m].
    pub centroid: Point,
    /// Unit normal, out of the body into the fluid.
    pub normal: Point,
    /// Area [m²].
    pub area: f64,
    /// Largest distance from the centroid to a vertex [m] (the panel's radius).
    pub radius: f64,
}

impl Panel {
    /// Panel geometry from 3 or 4 vertices in counter-clockwise order seen from the fluid.
    /// `None` for a degenerate (zero-area) panel.
    pub fn new(v: &[Point]) -> Option<Panel> {
        let n = v.len();
        if !(3..=4).contains(&n) {
            return None;
        }
        let cross = if n == 3 {
            (v[1] - v[0]).cross(&(v[2] - v[0]))
        } else {
            (v[2] - v[0]).cross(&(v[3] - v[1]))
        };
        let norm = cross.norm();
        let scale = v.iter().map(|p| (p - v[0]).norm()).fold(0.0, f64::max);
        if !(norm > 1e-14 * scale * scale) || !norm.is_finite() {
            return None;
        }
        let normal = cross / norm;
        let mean = v.iter().sum::<Point>() / n as f64;
        let mut pv = [Point::zeros(); 4];
        for (k, p) in v.iter().enumerate() {
            pv[k] = p - normal * normal.dot(&(p - mean));
        }
        if n == 3 {
            pv[3] = pv[2];
        }
        // Area centroid: fan of triangles from vertex 0.
        let mut area = 0.0;
        let mut c = Point::zeros();
        for k in 1..n - 1 {
            let a = 0.5 * (pv[k] - pv[0]).cross(&(pv[k + 1] - pv[0])).dot(&normal);
            area += a;
            c += a * (pv[0] + pv[k] + pv[k + 1]) / 3.0;
        }
        if !(area > 0.0) {
            // A non-convex (bow-tie) quadrilateral.
            return None;
        }
        let centroid = c / area;
        let radius = pv[..n]
            .iter()
            .map(|p| (p - centroid).norm())
            .fold(0.0, f64::max);
        Some(Panel {
            vertices: pv,
            n_vertices: n,
            centroid,
            normal,
            area,
            radius,
        })
    }

    /// The distinct vertices.
    pub fn corners(&self) -> &[Point] {
        &self.vertices[..self.n_vertices]
    }

    /// The panel mapped by the orthogonal transformation `q` (a rotation or a reflection). A
    /// reflection reverses the vertex order so that the normal stays outward.
    pub fn transformed(&self, q: &Matrix3<f64>) -> Panel {
        let n = self.n_vertices;
        let mut v = [Point::zeros(); 4];
        let reflect = q.determinant() < 0.0;
        for (k, vk) in v.iter_mut().enumerate().take(n) {
            let src = if reflect { (n - k) % n } else { k };
            *vk = q * self.vertices[src];
        }
        if n == 3 {
            v[3] = v[2];
        }
        Panel {
            vertices: v,
            n_vertices: n,
            centroid: q * self.centroid,
            normal: q * self.normal,
            area: self.area,
            radius: self.radius,
        }
    }

    /// Mirror image in the plane z = 0 (vertex order reversed, so the normal is the mirror
    /// image of the original normal).
    pub fn mirrored_z(&self) -> Panel {
        self.transformed(&Matrix3::from_diagonal(&Vector3::new(1.0, 1.0, -1.0)))
    }

    /// Gauss points and weights on the panel: `order` = 1 (centroid), 2 (2×2) or 3 (3×3) for a
    /// quadrilateral (bilinear map of the projected vertices); for a triangle 1, 3 or 7 points
    /// (Strang–Fix / Dunavant rules of degree 1, 2, 5). Weights sum to the area.
    pub fn gauss_points(&self, order: usize) -> Vec<(Point, f64)> {
        if order <= 1 {
            return vec![(self.centroid, self.area)];
        }
        let v = &self.vertices;
        if self.n_vertices == 3 {
            let rule: &[([f64; 3], f64)] = if order == 2 { &TRI3 } else { &TRI7 };
            return rule
                .iter()
                .map(|(l, w)| (l[0] * v[0] + l[1] * v[1] + l[2] * v[2], w * self.area))
                .collect();
        }
        let (xs, ws): (&[f64], &[f64]) = if order == 2 {
            (&GL2_X, &GL2_W)
        } else {
            (&GL3_X, &GL3_W)
        };
        let mut out = Vec::with_capacity(xs.len() * xs.len());
        let mut total = 0.0;
        for (i, &s) in xs.iter().enumerate() {
            for (j, &t) in xs.iter().enumerate() {
                // Bilinear map from [-1,1]² to the quadrilateral.
                let (a, b) = (0.5 * (1.0 - s), 0.5 * (1.0 + s));
                let (c, d) = (0.5 * (1.0 - t), 0.5 * (1.0 + t));
                let p = a * c * v[0] + b * c * v[1] + b * d * v[2] + a * d * v[3];
                let ds = 0.5 * (c * (v[1] - v[0]) + d * (v[2] - v[3]));
                let dt = 0.5 * (a * (v[3] - v[0]) + b * (v[2] - v[1]));
                let jac = ds.cross(&dt).norm();
                let w = ws[i] * ws[j] * jac;
                total += w;
                out.push((p, w));
            }
        }
        // The bilinear Jacobian integrates exactly to the area of a planar quadrilateral;
        // rescale away round-off.
        let f = self.area / total;
        for p in &mut out {
            p.1 *= f;
        }
        out
    }
}

const GL2_X: [f64; 2] = [-0.577_350_269_189_625_8, 0.577_350_269_189_625_8];
const GL2_W: [f64; 2] = [1.0, 1.0];
const GL3_X: [f64; 3] = [-0.774_596_669_241_483_4, 0.0, 0.774_596_669_241_483_4];
const GL3_W: [f64; 3] = [5.0 / 9.0, 8.0 / 9.0, 5.0 / 9.0];
const TRI3: [([f64; 3], f64); 3] = [
    ([2.0 / 3.0, 1.0 / 6.0, 1.0 / 6.0], 1.0 / 3.0),
    ([1.0 / 6.0, 2.0 / 3.0, 1.0 / 6.0], 1.0 / 3.0),
    ([1.0 / 6.0, 1.0 / 6.0, 2.0 / 3.0], 1.0 / 3.0),
];
const TRI7: [([f64; 3], f64); 7] = [
    ([1.0 / 3.0, 1.0 / 3.0, 1.0 / 3.0], 0.225),
    (
        [
            0.797_426_985_353_087,
            0.101_286_507_323_456,
            0.101_286_507_323_456,
        ],
        0.125_939_180_544_827,
    ),
    (
        [
            0.101_286_507_323_456,
            0.797_426_985_353_087,
            0.101_286_507_323_456,
        ],
        0.125_939_180_544_827,
    ),
    (
        [
            0.101_286_507_323_456,
            0.101_286_507_323_456,
            0.797_426_985_353_087,
        ],
        0.125_939_180_544_827,
    ),
    (
        [
            0.059_715_871_789_770,
            0.470_142_064_105_115,
            0.470_142_064_105_115,
        ],
        0.132_394_152_788_506,
    ),
    (
        [
            0.470_142_064_105_115,
            0.059_715_871_789_770,
            0.470_142_064_105_115,
        ],
        0.132_394_152_788_506,
    ),
    (
        [
            0.470_142_064_105_115,
            0.470_142_064_105_115,
            0.059_715_871_789_770,
        ],
        0.132_394_152_788_506,
    ),
];

/// A surface mesh: shared vertices and faces.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Mesh {
    /// Vertex coordinates [m].
    pub vertices: Vec<Point>,
    /// Faces, counter-clockwise seen from the fluid.
    pub faces: Vec<Face>,
}

/// Result of [`Mesh::check`]: facts about a wetted-surface mesh.
#[derive(Clone, Debug, PartialEq)]
pub struct MeshReport {
    /// Number of panels.
    pub n_panels: usize,
    /// Edges used by one panel only that lie on the free surface z = 0 (the waterline).
    pub waterline_edges: usize,
    /// Edges used by one panel only that lie on an allowed symmetry plane.
    pub symmetry_edges: usize,
    /// Submerged volume [m³] (mean of the three divergence-theorem estimates).
    pub volume: f64,
}

impl Mesh {
    /// A mesh from vertices and faces; checks that every index is in range.
    pub fn new(vertices: Vec<Point>, faces: Vec<Face>) -> Result<Mesh, BemError> {
        let nv = vertices.len();
        for (i, f) in faces.iter().enumerate() {
            if let Some(&bad) = f.indices().iter().find(|&&k| k >= nv) {
                return Err(BemError::Mesh(format!(
                    "face {i} refers to vertex {bad}, but the mesh has {nv} vertices"
                )));
            }
        }
        if let Some((i, p)) = vertices
            .iter()
            .enumerate()
            .find(|(_, p)| !p.iter().all(|x| x.is_finite()))
        {
            return Err(BemError::Mesh(format!(
                "vertex {i} has a non-finite coordinate ({}, {}, {})",
                p.x, p.y, p.z
            )));
        }
        Ok(Mesh { vertices, faces })
    }

    /// A mesh from a list of panels given by their corner points (3 or 4 each); vertices are
    /// shared by exact equality only (use [`Mesh::merged_vertices`] for a tolerance).
    pub fn from_polygons(polys: &[Vec<Point>]) -> Mesh {
        let mut vertices = Vec::new();
        let mut faces = Vec::new();
        let mut index: HashMap<[u64; 3], usize> = HashMap::new();
        for poly in polys {
            let idx: Vec<usize> = poly
                .iter()
                .map(|p| {
                    let key = [p.x.to_bits(), p.y.to_bits(), p.z.to_bits()];
                    *index.entry(key).or_insert_with(|| {
                        vertices.push(*p);
                        vertices.len() - 1
                    })
                })
                .collect();
            if let Some(f) = Face::from_indices(&idx) {
                faces.push(f);
            }
        }
        Mesh { vertices, faces }
    }

    /// Number of panels.
    pub fn n_panels(&self) -> usize {
        self.faces.len()
    }

    /// Corner points of face `i`.
    pub fn face_points(&self, i: usize) -> Vec<Point> {
        self.faces[i]
            .indices()
            .iter()
            .map(|&k| self.vertices[k])
            .collect()
    }

    /// Panel geometry of every face; an error names the first degenerate face.
    pub fn panels(&self) -> Result<Vec<Panel>, BemError> {
        (0..self.faces.len())
            .map(|i| {
                Panel::new(&self.face_points(i)).ok_or_else(|| {
                    BemError::Mesh(format!(
                        "panel {i} is degenerate (zero area or self-intersecting), vertices {:?}",
                        self.faces[i].indices()
                    ))
                })
            })
            .collect()
    }

    /// Largest distance between two vertices' coordinates along any axis [m] (a size scale).
    pub fn size(&self) -> f64 {
        let mut lo = Point::repeat(f64::INFINITY);
        let mut hi = Point::repeat(f64::NEG_INFINITY);
        for p in &self.vertices {
            lo = lo.inf(p);
            hi = hi.sup(p);
        }
        (hi - lo).max().max(0.0)
    }

    /// The mesh with every point mapped by the orthogonal matrix `q`; a reflection reverses
    /// the faces so that the normals stay outward.
    pub fn transformed(&self, q: &Matrix3<f64>) -> Mesh {
        let reflect = q.determinant() < 0.0;
        Mesh {
            vertices: self.vertices.iter().map(|p| q * p).collect(),
            faces: self
                .faces
                .iter()
                .map(|f| if reflect { f.reversed() } else { *f })
                .collect(),
        }
    }

    /// The mesh translated by `d` [m].
    pub fn translated(&self, d: Point) -> Mesh {
        Mesh {
            vertices: self.vertices.iter().map(|p| p + d).collect(),
            faces: self.faces.clone(),
        }
    }

    /// The mesh with every normal reversed.
    pub fn flipped(&self) -> Mesh {
        Mesh {
            vertices: self.vertices.clone(),
            faces: self.faces.iter().map(Face::reversed).collect(),
        }
    }

    /// The union of two meshes (vertices not merged).
    pub fn joined(&self, other: &Mesh) -> Mesh {
        let off = self.vertices.len();
        let mut m = self.clone();
        m.vertices.extend_from_slice(&other.vertices);
        m.faces.extend(other.faces.iter().map(|f| match *f {
            Face::Tri([a, b, c]) => Face::Tri([a + off, b + off, c + off]),
            Face::Quad([a, b, c, d]) => Face::Quad([a + off, b + off, c + off, d + off]),
        }));
        m
    }

    /// The mesh with vertices closer than `tol` [m] merged, faces that collapse dropped.
    pub fn merged_vertices(&self, tol: f64) -> Mesh {
        let tol = tol.max(f64::MIN_POSITIVE);
        let key = |p: &Point| {
            [
                (p.x / tol).round() as i64,
                (p.y / tol).round() as i64,
                (p.z / tol).round() as i64,
            ]
        };
        let mut map: HashMap<[i64; 3], usize> = HashMap::new();
        let mut vertices: Vec<Point> = Vec::new();
        let mut remap = vec![0usize; self.vertices.len()];
        for (i, p) in self.vertices.iter().enumerate() {
            let k = key(p);
            // Look in the neighbouring cells too, so that points straddling a cell boundary merge.
            let mut found = None;
            'search: for dx in -1..=1 {
                for dy in -1..=1 {
                    for dz in -1..=1 {
                        if let Some(&j) = map.get(&[k[0] + dx, k[1] + dy, k[2] + dz]) {
                            if (vertices[j] - p).norm() <= tol {
                                found = Some(j);
                                break 'search;
                            }
                        }
                    }
                }
            }
            remap[i] = match found {
                Some(j) => j,
                None => {
                    vertices.push(*p);
                    map.insert(k, vertices.len() - 1);
                    vertices.len() - 1
                }
            };
        }
        let faces = self
            .faces
            .iter()
            .filter_map(|f| {
                let idx: Vec<usize> = f.indices().iter().map(|&k| remap[k]).collect();
                Face::from_indices(&idx)
            })
            .collect();
        Mesh { vertices, faces }
    }

    /// The mesh without the vertices no face uses.
    pub fn compacted(&self) -> Mesh {
        let mut map = vec![usize::MAX; self.vertices.len()];
        let mut vertices = Vec::new();
        let faces = self
            .faces
            .iter()
            .map(|f| {
                let idx: Vec<usize> = f
                    .indices()
                    .iter()
                    .map(|&k| {
                        if map[k] == usize::MAX {
                            map[k] = vertices.len();
                            vertices.push(self.vertices[k]);
                        }
                        map[k]
                    })
                    .collect();
                Face::from_indices(&idx).expect("a face keeps its vertices")
            })
            .collect();
        Mesh { vertices, faces }
    }

    /// The part of the mesh below `z = 0`: faces crossing the free surface are cut
    /// (Sutherland–Hodgman against the half-space z ≤ 0) and faces above it removed. Cut
    /// polygons with 5 vertices become a quadrilateral and a triangle. Vertices within
    /// `1e-9 × size` of z = 0 are snapped to it.
    pub fn clipped_at_waterline(&self) -> Mesh {
        let eps = 1e-9 * self.size().max(1e-300);
        let mut polys: Vec<Vec<Point>> = Vec::new();
        for i in 0..self.faces.len() {
            let pts: Vec<Point> = self
                .face_points(i)
                .into_iter()
                .map(|mut p| {
                    if p.z.abs() <= eps {
                        p.z = 0.0;
                    }
                    p
                })
                .collect();
            let clipped = clip_polygon_below(&pts);
            if clipped.len() < 3 {
                continue;
            }
            match clipped.len() {
                3 | 4 => polys.push(clipped),
                n => {
                    // Fan into a quadrilateral plus triangles (the clipped polygon is convex
                    // when the face was).
                    polys.push(clipped[0..4].to_vec());
                    for k in 3..n - 1 {
                        polys.push(vec![clipped[0], clipped[k], clipped[k + 1]]);
                    }
                }
            }
        }
        let m = Mesh::from_polygons(&polys).merged_vertices(eps * 10.0);
        // Drop slivers the cut may have produced.
        let keep: Vec<Face> = m
            .faces
            .iter()
            .copied()
            .filter(|f| {
                let pts: Vec<Point> = f.indices().iter().map(|&k| m.vertices[k]).collect();
                Panel::new(&pts).is_some_and(|p| p.area > 1e-12 * m.size().powi(2))
            })
            .collect();
        Mesh {
            vertices: m.vertices,
            faces: keep,
        }
    }

    /// Check a wetted-surface mesh: no vertex above the free surface, no degenerate panel,
    /// closed below the waterline (every edge shared by exactly two panels, traversed in
    /// opposite directions, except edges on z = 0 and — for a mesh that is one part of a
    /// symmetric whole — edges on the planes in `symmetry_planes`, given as unit normals of
    /// planes through the origin), and outward normals (positive volume).
    ///
    /// Vertices closer than `1e-6 × size` are treated as one.
    pub fn check(&self, symmetry_planes: &[Point]) -> Result<MeshReport, BemError> {
        if self.faces.is_empty() {
            return Err(BemError::Mesh("the mesh has no panels".into()));
        }
        let size = self.size();
        let tol = 1e-6 * size.max(1e-300);
        if let Some((i, p)) = self
            .vertices
            .iter()
            .enumerate()
            .filter(|(i, _)| self.faces.iter().any(|f| f.indices().contains(i)))
            .find(|(_, p)| p.z > tol)
        {
            return Err(BemError::Mesh(format!(
                "vertex {i} at z = {:.6} m is above the free surface z = 0; clip the mesh at \
                 the waterline (wec bem --clip, or Mesh::clipped_at_waterline)",
                p.z
            )));
        }
        let panels = self.panels()?;
        let m = self.merged_vertices(tol);
        let mut edges: HashMap<(usize, usize), (i32, usize)> = HashMap::new();
        for f in &m.faces {
            let idx = f.indices();
            for k in 0..idx.len() {
                let (a, b) = (idx[k], idx[(k + 1) % idx.len()]);
                let (key, dir) = if a < b { ((a, b), 1) } else { ((b, a), -1) };
                let e = edges.entry(key).or_insert((0, 0));
                e.0 += dir;
                e.1 += 1;
            }
        }
        let on_plane = |p: &Point, n: &Point| n.dot(p).abs() <= tol;
        let mut waterline = 0;
        let mut symmetry = 0;
        for (&(a, b), &(sum, count)) in &edges {
            let (pa, pb) = (m.vertices[a], m.vertices[b]);
            match count {
                1 => {
                    if pa.z.abs() <= tol && pb.z.abs() <= tol {
                        waterline += 1;
                    } else if symmetry_planes
                        .iter()
                        .any(|n| on_plane(&pa, n) && on_plane(&pb, n))
                    {
                        symmetry += 1;
                    } else {
                        return Err(BemError::Mesh(format!(
                            "the mesh is not closed below the waterline: the edge from \
                             ({:.4}, {:.4}, {:.4}) to ({:.4}, {:.4}, {:.4}) belongs to one panel only",
                            pa.x, pa.y, pa.z, pb.x, pb.y, pb.z
                        )));
                    }
                }
                2 if sum == 0 => {}
                2 => {
                    return Err(BemError::Mesh(format!(
                        "inconsistent panel orientation: two panels traverse the edge from \
                         ({:.4}, {:.4}, {:.4}) to ({:.4}, {:.4}, {:.4}) in the same direction",
                        pa.x, pa.y, pa.z, pb.x, pb.y, pb.z
                    )));
                }
                _ => {
                    return Err(BemError::Mesh(format!(
                        "non-manifold mesh: the edge from ({:.4}, {:.4}, {:.4}) to \
                         ({:.4}, {:.4}, {:.4}) is shared by {count} panels",
                        pa.x, pa.y, pa.z, pb.x, pb.y, pb.z
                    )));
                }
            }
        }
        let vol = volume_estimates(&panels);
        let mean = (vol[0] + vol[1] + vol[2]) / 3.0;
        // For a half or quarter mesh only the estimates along the symmetry-plane normals
        // miss a face; the z estimate is always complete (no symmetry plane is horizontal).
        let v = if symmetry_planes.is_empty() {
            mean
        } else {
            vol[2]
        };
        if !(v > 0.0) {
            return Err(BemError::Mesh(format!(
                "the normals point into the body (submerged volume {v:.6e} m³ ≤ 0); panels \
                 must be counter-clockwise seen from the water (reverse them: Mesh::flipped)"
            )));
        }
        Ok(MeshReport {
            n_panels: self.faces.len(),
            waterline_edges: waterline,
            symmetry_edges: symmetry,
            volume: v,
        })
    }
}

/// The three divergence-theorem estimates of the submerged volume [m³],
/// `V = ∫ x n_x dS = ∫ y n_y dS = ∫ z n_z dS` over the wetted surface (the waterplane adds
/// nothing to any of them). They agree for a closed, correctly oriented mesh.
pub fn volume_estimates(panels: &[Panel]) -> [f64; 3] {
    let mut v = [0.0; 3];
    for p in panels {
        for (k, vk) in v.iter_mut().enumerate() {
            *vk += p.area * p.normal[k] * p.centroid[k];
        }
    }
    v
}

/// Sutherland–Hodgman clipping of a polygon to the half-space z ≤ 0.
fn clip_polygon_below(pts: &[Point]) -> Vec<Point> {
    let n = pts.len();
    let mut out: Vec<Point> = Vec::with_capacity(n + 2);
    for k in 0..n {
        let (p, q) = (pts[k], pts[(k + 1) % n]);
        let (pin, qin) = (p.z <= 0.0, q.z <= 0.0);
        if pin {
            out.push(p);
        }
        if pin != qin {
            let t = p.z / (p.z - q.z);
            let mut x = p + t * (q - p);
            x.z = 0.0;
            out.push(x);
        }
    }
    // Remove consecutive duplicates (a vertex exactly at z = 0 is kept once).
    let mut clean: Vec<Point> = Vec::with_capacity(out.len());
    for p in out {
        if clean.last().is_none_or(|l: &Point| (l - p).norm() > 0.0) {
            clean.push(p);
        }
    }
    while clean.len() > 1 && (clean[0] - clean[clean.len() - 1]).norm() == 0.0 {
        clean.pop();
    }
    clean
}

#[cfg(test)]
mod tests {
    use super::*;

    fn unit_square() -> Vec<Point> {
        vec![
            Point::new(0.0, 0.0, -1.0),
            Point::new(1.0, 0.0, -1.0),
            Point::new(1.0, 1.0, -1.0),
            Point::new(0.0, 1.0, -1.0),
        ]
    }

    #[test]
    fn panel_geometry_of_a_square_and_a_triangle() {
        let p = Panel::new(&unit_square()).unwrap();
        assert!((p.area - 1.0).abs() < 1e-15);
        assert!((p.normal - Point::new(0.0, 0.0, 1.0)).norm() < 1e-15);
        assert!((p.centroid - Point::new(0.5, 0.5, -1.0)).norm() < 1e-15);
        let t = Panel::new(&unit_square()[..3]).unwrap();
        assert!((t.area - 0.5).abs() < 1e-15);
        assert!((t.centroid - Point::new(2.0 / 3.0, 1.0 / 3.0, -1.0)).norm() < 1e-15);
        for order in 1..=3 {
            let w: f64 = p.gauss_points(order).iter().map(|g| g.1).sum();
            assert!((w - 1.0).abs() < 1e-14);
            let w: f64 = t.gauss_points(order).iter().map(|g| g.1).sum();
            assert!((w - 0.5).abs() < 1e-12);
        }
        // A degenerate panel is rejected.
        let line = [
            Point::zeros(),
            Point::new(1.0, 0.0, 0.0),
            Point::new(2.0, 0.0, 0.0),
        ];
        assert!(Panel::new(&line).is_none());
    }

    #[test]
    fn face_from_indices_drops_repeated_vertex() {
        assert_eq!(
            Face::from_indices(&[1, 2, 3, 3]),
            Some(Face::Tri([1, 2, 3]))
        );
        assert_eq!(
            Face::from_indices(&[1, 2, 3, 1]),
            Some(Face::Tri([1, 2, 3]))
        );
        assert_eq!(Face::from_indices(&[1, 1, 1, 2]), None);
    }

    #[test]
    fn clipping_cuts_a_panel_crossing_the_surface() {
        let pts = vec![
            Point::new(0.0, 0.0, -1.0),
            Point::new(1.0, 0.0, -1.0),
            Point::new(1.0, 0.0, 1.0),
            Point::new(0.0, 0.0, 1.0),
        ];
        let m = Mesh::from_polygons(&[pts]);
        let c = m.clipped_at_waterline();
        let p = c.panels().unwrap();
        assert_eq!(p.len(), 1);
        assert!((p[0].area - 1.0).abs() < 1e-14);
        assert!(c.vertices.iter().all(|v| v.z <= 0.0));
    }
}
