//! Geometric symmetries of a mesh and the block decomposition of BEM matrices they allow.
//!
//! A symmetric mesh is stored as its fundamental part (half, quarter, or one sector of
//! `n` about the `z` axis) together with the finite group `𝒢` of isometries that generates the
//! whole. Every group used here is abelian and leaves the free-surface Green function invariant
//! (it depends only on the horizontal distance and the two depths), so an influence matrix
//! `M[(g,i),(h,j)] = F(g xᵢ, g nᵢ; h Pⱼ)` depends on `g⁻¹h` only:
//! `M[(g,i),(h,j)] = C_{g⁻¹h}(i,j)` with `C_k(i,j) = F(xᵢ, nᵢ; k Pⱼ)` (block-circulant for
//! rotations). Its eigen-subspaces are indexed by the group characters χ: for
//! `u[(h,j)] = χ(h) ûⱼ`, `M u = χ(g) M̂_χ û` with `M̂_χ = Σ_k χ(k) C_k`. A system of size
//! `|𝒢| N` splits into `|𝒢|` systems of size `N` (a DFT over the sectors for rotations).

use nalgebra::{Matrix3, Vector3};
use num_complex::Complex64;

use crate::error::BemError;
use crate::mesh::{Mesh, Point};

/// A symmetry of the whole configuration (all bodies together).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Symmetry {
    /// No symmetry: the mesh is the whole wetted surface.
    None,
    /// Mirror symmetry in the plane `x = 0`; the mesh holds the half `x ≥ 0`.
    MirrorX,
    /// Mirror symmetry in the plane `y = 0`; the mesh holds the half `y ≥ 0`.
    MirrorY,
    /// Mirror symmetry in both vertical planes; the mesh holds the quarter `x ≥ 0, y ≥ 0`.
    MirrorXY,
    /// `n`-fold rotational symmetry about the `z` axis; the mesh holds one sector
    /// `0 ≤ θ ≤ 2π/n` (an axisymmetric body meshed with `n` panels around).
    Rotation(usize),
}

impl Symmetry {
    /// Number of group elements `|𝒢|` (copies of the stored part in the whole).
    pub fn order(&self) -> usize {
        match *self {
            Symmetry::None => 1,
            Symmetry::MirrorX | Symmetry::MirrorY => 2,
            Symmetry::MirrorXY => 4,
            Symmetry::Rotation(n) => n.max(1),
        }
    }

    /// Check the parameters (a rotation needs `n ≥ 2`).
    pub fn validated(self) -> Result<Self, BemError> {
        if let Symmetry::Rotation(n) = self {
            if n < 2 {
                return Err(BemError::out_of_range(
                    "rotational symmetry sectors",
                    n,
                    "an integer ≥ 2",
                ));
            }
        }
        Ok(self)
    }

    /// The orthogonal matrix of group element `g` (0 = identity).
    ///
    /// Mirrors: bit 0 of `g` flips x, bit 1 flips y. Rotation: angle `2π g / n` about z.
    pub fn element(&self, g: usize) -> Matrix3<f64> {
        match *self {
            Symmetry::None => Matrix3::identity(),
            Symmetry::MirrorX => flip(g & 1 == 1, false),
            Symmetry::MirrorY => flip(false, g & 1 == 1),
            Symmetry::MirrorXY => flip(g & 1 == 1, g & 2 == 2),
            Symmetry::Rotation(n) => {
                let a = std::f64::consts::TAU * g as f64 / n as f64;
                let (s, c) = a.sin_cos();
                Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0)
            }
        }
    }

    /// Character `χ(g)` of irreducible representation `chi` (0..order) at element `g`.
    ///
    /// Mirrors: `χ_s(g) = (−1)^{popcount(s ∧ g)}`; rotation: `χ_l(m) = exp(2πi l m / n)`.
    pub fn character(&self, chi: usize, g: usize) -> Complex64 {
        match *self {
            Symmetry::None => Complex64::new(1.0, 0.0),
            Symmetry::MirrorX | Symmetry::MirrorY | Symmetry::MirrorXY => {
                if (chi & g).count_ones().is_multiple_of(2) {
                    Complex64::new(1.0, 0.0)
                } else {
                    Complex64::new(-1.0, 0.0)
                }
            }
            Symmetry::Rotation(n) => {
                let a = std::f64::consts::TAU * ((chi * g) % n) as f64 / n as f64;
                Complex64::from_polar(1.0, a)
            }
        }
    }

    /// Unit normals of the planes that bound the stored part (where its edges may stay open).
    pub fn boundary_planes(&self) -> Vec<Point> {
        match *self {
            Symmetry::None => vec![],
            Symmetry::MirrorX => vec![Vector3::x()],
            Symmetry::MirrorY => vec![Vector3::y()],
            Symmetry::MirrorXY => vec![Vector3::x(), Vector3::y()],
            Symmetry::Rotation(n) => {
                let a = std::f64::consts::TAU / n.max(1) as f64;
                vec![Vector3::y(), Vector3::new(-a.sin(), a.cos(), 0.0)]
            }
        }
    }

    /// True when `p` lies in the fundamental region (half, quarter or sector), within `tol` [m].
    pub fn in_fundamental_region(&self, p: &Point, tol: f64) -> bool {
        match *self {
            Symmetry::None => true,
            Symmetry::MirrorX => p.x >= -tol,
            Symmetry::MirrorY => p.y >= -tol,
            Symmetry::MirrorXY => p.x >= -tol && p.y >= -tol,
            Symmetry::Rotation(n) => {
                let r = p.x.hypot(p.y);
                if r <= tol {
                    return true;
                }
                let a = std::f64::consts::TAU / n as f64;
                let theta = p.y.atan2(p.x);
                let slack = tol / r;
                theta >= -slack && theta <= a + slack
            }
        }
    }
}

fn flip(x: bool, y: bool) -> Matrix3<f64> {
    Matrix3::from_diagonal(&Vector3::new(
        if x { -1.0 } else { 1.0 },
        if y { -1.0 } else { 1.0 },
        1.0,
    ))
}

/// A mesh stored as the fundamental part of a symmetric whole.
#[derive(Clone, Debug, PartialEq)]
pub struct SymmetricMesh {
    /// The stored part (half, quarter, sector or the whole).
    pub part: Mesh,
    /// The symmetry that generates the whole from the part.
    pub symmetry: Symmetry,
}

impl SymmetricMesh {
    /// A mesh without symmetry.
    pub fn plain(mesh: Mesh) -> Self {
        SymmetricMesh {
            part: mesh,
            symmetry: Symmetry::None,
        }
    }

    /// The stored part of a whole mesh `full` that has the symmetry: the panels whose
    /// centroids lie in the fundamental region (strictly inside it, or on its boundary
    /// planes only for panels that the images do not duplicate). Errors when the whole
    /// rebuilt from that part does not have as many panels as `full` (the mesh is not
    /// symmetric, or panels straddle a symmetry plane).
    pub fn from_full(full: &Mesh, symmetry: Symmetry) -> Result<SymmetricMesh, BemError> {
        let symmetry = symmetry.validated()?;
        let tol = 1e-9 * full.size().max(1e-300);
        let panels = full.panels()?;
        let keep: Vec<_> = full
            .faces
            .iter()
            .zip(&panels)
            .filter(|(_, p)| symmetry.in_fundamental_region(&p.centroid, tol))
            .map(|(f, _)| *f)
            .collect();
        let part = Mesh {
            vertices: full.vertices.clone(),
            faces: keep,
        };
        let part = part.compacted().merged_vertices(tol);
        let s = SymmetricMesh { part, symmetry };
        if s.part.n_panels() * symmetry.order() != full.n_panels() {
            return Err(BemError::Mesh(format!(
                "the mesh is not {symmetry:?}-symmetric with panels inside the fundamental \
                 region: {} panels selected × {} ≠ {} panels",
                s.part.n_panels(),
                symmetry.order(),
                full.n_panels()
            )));
        }
        Ok(s)
    }

    /// The whole mesh: the images of the part under every group element, element-major
    /// (panel `g · N + i` is element `g` applied to part panel `i`), vertices merged.
    pub fn full(&self) -> Mesh {
        let mut m = Mesh::default();
        for g in 0..self.symmetry.order() {
            m = m.joined(&self.part.transformed(&self.symmetry.element(g)));
        }
        m.merged_vertices(1e-9 * self.part.size().max(1e-300))
    }

    /// The whole mesh with panels element-major and no vertex merging (so panel order matches
    /// the symmetric solver's unknowns).
    pub fn full_unmerged(&self) -> Mesh {
        let mut m = Mesh::default();
        for g in 0..self.symmetry.order() {
            m = m.joined(&self.part.transformed(&self.symmetry.element(g)));
        }
        m
    }

    /// Check that the stored part lies in the fundamental region of the symmetry.
    pub fn check_region(&self) -> Result<(), BemError> {
        let tol = 1e-6 * self.part.size().max(1e-300);
        for (i, p) in self.part.vertices.iter().enumerate() {
            if !self.symmetry.in_fundamental_region(p, tol) {
                return Err(BemError::Mesh(format!(
                    "vertex {i} at ({:.4}, {:.4}, {:.4}) lies outside the region stored for \
                     the symmetry {:?}",
                    p.x, p.y, p.z, self.symmetry
                )));
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The characters are multiplicative and orthogonal, and the elements compose like the
    /// group they represent (χ(g h) = χ(g) χ(h) with the composition of the matrices).
    #[test]
    fn part_of_a_symmetric_box_rebuilds_it() {
        let b = crate::mesh::generate::rectangular_box(2.0, 1.0, 0.5, 4, 2, 2).unwrap();
        let q = SymmetricMesh::from_full(&b, Symmetry::MirrorXY).unwrap();
        assert_eq!(q.part.n_panels() * 4, b.n_panels());
        q.check_region().unwrap();
        let v = q.full().check(&[]).unwrap().volume;
        assert!((v - 1.0).abs() < 1e-12);
        // An odd number of panels across cannot be split.
        let odd = crate::mesh::generate::rectangular_box(2.0, 1.0, 0.5, 3, 2, 2).unwrap();
        assert!(SymmetricMesh::from_full(&odd, Symmetry::MirrorX).is_err());
    }

    #[test]
    fn characters_are_homomorphisms_and_orthogonal() {
        for sym in [
            Symmetry::MirrorX,
            Symmetry::MirrorY,
            Symmetry::MirrorXY,
            Symmetry::Rotation(7),
        ] {
            let n = sym.order();
            for g in 0..n {
                for h in 0..n {
                    let gh = sym.element(g) * sym.element(h);
                    let k = (0..n)
                        .find(|&k| (sym.element(k) - gh).norm() < 1e-12)
                        .expect("closed under composition");
                    for chi in 0..n {
                        let d =
                            sym.character(chi, k) - sym.character(chi, g) * sym.character(chi, h);
                        assert!(d.norm() < 1e-12, "{sym:?}");
                    }
                }
            }
            for a in 0..n {
                for b in 0..n {
                    let s: Complex64 = (0..n)
                        .map(|g| sym.character(a, g) * sym.character(b, g).conj())
                        .sum();
                    let expect = if a == b { n as f64 } else { 0.0 };
                    assert!((s - expect).norm() < 1e-10);
                }
            }
        }
    }
}
