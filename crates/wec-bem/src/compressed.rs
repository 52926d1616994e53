//! Hierarchical (H-matrix) storage of the influence matrices of a whole mesh and their
//! iterative solution: the route to meshes of tens of thousands of panels.
//!
//! The dense solver ([`crate::solver`]) stores `S` and `A = 2π I − D` as dense complex
//! matrices (`16 N²` bytes each) and factors `A` by LU (`O(N³)`). Here:
//!
//! * **Clusters.** Field points (panel centroids, then lid points) and source panels are
//!   sorted into two binary trees by recursive median bisection along the longest axis down
//!   to leaves of at most [`AcaOptions::leaf_size`] members (panels with the bounding boxes
//!   of their vertices).
//! * **Blocks.** A pair of clusters `(τ, σ)` is *admissible* when
//!   `max(diam τ, diam σ) ≤ η dist(τ, σ)` ([`AcaOptions::eta`], distances between bounding
//!   boxes). On such
//!   a pair every kernel of the solver is smooth: the Rankine source `1/|x − ξ|` and its
//!   normal derivative, and the free-surface image and wave terms, whose only singularities
//!   are at the mirror images of the sources (`z ↦ −z`, and `z ↦ −2h − z` in depth `h`),
//!   at least as far from the field points as the sources themselves (both lie in the
//!   water). Admissible blocks are stored as low-rank products `U V` (`m × k`, `k × n`), the
//!   rest (near field) densely.
//! * **Adaptive cross approximation.** `U V` is built from `k` rows and `k` columns of the
//!   block, chosen by partial pivoting (Bebendorf 2000; Bebendorf & Rjasanow 2003), with
//!   exactly the quadrature rules of the dense assembly, so the compressed matrix
//!   approximates the dense matrix entry by entry; only `O(k (m + n))` entries of the block
//!   are evaluated.
//! * **What bounds the block error.** Partial pivoting stops when two successive crosses
//!   are small, `‖u_k‖ ‖v_k‖ ≤ ε ‖U V‖_F` ([`AcaOptions::aca_tolerance`]), an estimate of
//!   the Frobenius error that only sees the rows and columns the pivots reached. On flat
//!   faces it is blind: panels in one plane see each other under a zero solid angle, so a
//!   block of the double-layer kernel between the two faces of a thin plate is
//!   `[[0, X], [Y, 0]]`, pivoting started in `X` never leaves it, and `Y` was dropped (the
//!   flap defect of docs/performance.md: 66 blocks 10–80 % off on a 1 440-panel flap,
//!   A55/B55 up to 84 % off at 3 840). Before a block is accepted its residual is therefore
//!   evaluated on sampled rows and columns — the unused row and column where `U V` is
//!   smallest (where an unexplored part must be) and a pseudo-random one of each — and each
//!   must satisfy `m ‖r_i‖² ≤ ε² ‖U V‖_F²` (`n ‖r_j‖²` for a column; for a random row the
//!   unbiased estimate of `‖B − U V‖_F² ≤ ε² ‖U V‖_F²`); a failing sample becomes the next
//!   pivot, until one round of samples passes. A block whose rank would exceed half its
//!   smaller side is stored densely. The result is not a proven bound (no sampling of
//!   `O(k)` entries can bound the error of an arbitrary block) but it is checked: on the
//!   thin flap and the barge every compressed block of `S` and `A` is measured against its
//!   dense entries in the tests (largest relative Frobenius error 0.7–1.7 ε).
//! * **Frequency reuse.** The near-field blocks of the Rankine part (with the free-surface
//!   and sea-bed images of the kernel, frequency-independent, the expensive exact panel
//!   integrals) are computed once per run; at each frequency only the wave part is added
//!   there, and the admissible blocks of the whole kernel are rebuilt by ACA (one low-rank
//!   product per block: the far Rankine entries are cheap one-point or 2 × 2 Gauss rules,
//!   and a single product halves the storage and the work of every product with it).
//! * **Solution.** The (possibly over-determined, with lid rows) system `A φ = −S v` is
//!   solved in the least-squares sense by faer's block LSMR ([`faer::matrix_free::lsmr`]), all
//!   right-hand sides together, right-preconditioned by the inverses of the diagonal
//!   near-field blocks of the square part (`φ = M y`, `M = blockdiag(A_cc)⁻¹` over the
//!   source leaves): `A M` is then close to the identity on the wetted rows and the second-kind
//!   equation converges in tens of iterations. LSMR minimises `‖Aᴴ r‖` monotonically; it stops
//!   at `‖(A M)ᴴ r‖ ≤ tol ‖(A M)ᴴ b‖` ([`AcaOptions::solver_tolerance`]).
//!
//! Storage and work are `O(N log N)` in the far field (ranks of a few to a few tens) plus
//! `O(N)` near-field entries (each leaf against its neighbours).
//!
//! Why our own: faer provides the dense blocks' products, the LU of the preconditioner blocks
//! and LSMR, which are used; no maintained pure-Rust crate builds H-matrices of a
//! user-supplied kernel with ACA (the Rust boundary-element projects target Laplace/Helmholtz
//! kernels with their own quadrature, not the free-surface Green function of
//! [`crate::green`] with the collocation rules of this solver), and the cluster trees, block
//! partition and ACA are a few hundred lines.

use std::f64::consts::PI;

use faer::dyn_stack::{MemStack, StackReq};
use faer::linalg::solvers::{PartialPivLu, SolveCore};
use faer::matrix_free::{BiLinOp, BiPrecond, LinOp, Precond};
use faer::{Conj, Mat, MatMut, MatRef, Par};
use num_complex::Complex64 as C;
use rayon::prelude::*;

use crate::error::BemError;
use crate::mesh::{Panel, Point};
use crate::rankine::{source_integral_exact, GAUSS_RATIO, ONE_POINT_RATIO};
use crate::solver::{add_wave, image_distance, solid_angle, wave_order, Geometry, Image, Kernel};

/// Tolerances of the compressed solve.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AcaOptions {
    /// Relative Frobenius-norm tolerance ε of each low-rank block.
    pub aca_tolerance: f64,
    /// Relative tolerance of LSMR on the (preconditioned) normal-equation residual.
    pub solver_tolerance: f64,
    /// Largest number of LSMR iterations.
    pub max_iterations: usize,
    /// Largest number of members of a leaf cluster.
    pub leaf_size: usize,
    /// Admissibility parameter η: a block is compressed when `max(diam) ≤ η · dist`.
    pub eta: f64,
}

impl Default for AcaOptions {
    fn default() -> Self {
        AcaOptions {
            aca_tolerance: 1e-6,
            solver_tolerance: 1e-8,
            max_iterations: 1000,
            leaf_size: 32,
            eta: 1.0,
        }
    }
}

/// Typical rank of a compressed block, used only by [`memory_estimate`] (measured ranks are
/// 2–20 at ε = 1e-6).
pub const TYPICAL_RANK: usize = 16;

/// A binary cluster tree: `perm[k]` is the original index at position `k`; node `n` holds
/// positions `start..end`.
#[derive(Clone, Debug)]
struct Tree {
    perm: Vec<usize>,
    nodes: Vec<Node>,
}

#[derive(Clone, Debug)]
struct Node {
    start: usize,
    end: usize,
    lo: Point,
    hi: Point,
    children: Option<[usize; 2]>,
}

impl Node {
    fn diam(&self) -> f64 {
        (self.hi - self.lo).norm()
    }
    fn len(&self) -> usize {
        self.end - self.start
    }
}

fn box_distance(a: &Node, b: &Node) -> f64 {
    let mut d2 = 0.0;
    for k in 0..3 {
        let gap = (a.lo[k] - b.hi[k]).max(b.lo[k] - a.hi[k]).max(0.0);
        d2 += gap * gap;
    }
    d2.sqrt()
}

impl Tree {
    /// Tree of items with bounding boxes `boxes[i] = (lo, hi)` and reference points `c`.
    fn new(boxes: &[(Point, Point)], centres: &[Point], leaf: usize) -> Tree {
        let mut t = Tree {
            perm: (0..boxes.len()).collect(),
            nodes: Vec::new(),
        };
        if !boxes.is_empty() {
            t.split(0, boxes.len(), boxes, centres, leaf.max(2));
        }
        t
    }

    fn split(
        &mut self,
        start: usize,
        end: usize,
        boxes: &[(Point, Point)],
        c: &[Point],
        leaf: usize,
    ) -> usize {
        let mut lo = Point::repeat(f64::INFINITY);
        let mut hi = Point::repeat(f64::NEG_INFINITY);
        for &i in &self.perm[start..end] {
            lo = lo.inf(&boxes[i].0);
            hi = hi.sup(&boxes[i].1);
        }
        let id = self.nodes.len();
        self.nodes.push(Node {
            start,
            end,
            lo,
            hi,
            children: None,
        });
        if end - start > leaf {
            // Bisect the centres' extent along its longest axis (median split).
            let mut clo = Point::repeat(f64::INFINITY);
            let mut chi = Point::repeat(f64::NEG_INFINITY);
            for &i in &self.perm[start..end] {
                clo = clo.inf(&c[i]);
                chi = chi.sup(&c[i]);
            }
            let ext = chi - clo;
            let axis = if ext.x >= ext.y && ext.x >= ext.z {
                0
            } else if ext.y >= ext.z {
                1
            } else {
                2
            };
            let mid = start + (end - start) / 2;
            self.perm[start..end]
                .select_nth_unstable_by(mid - start, |&a, &b| c[a][axis].total_cmp(&c[b][axis]));
            let a = self.split(start, mid, boxes, c, leaf);
            let b = self.split(mid, end, boxes, c, leaf);
            self.nodes[id].children = Some([a, b]);
        }
        id
    }
}

/// Block partition of `rows × cols`: `(row node, col node, admissible)`.
fn partition(rows: &Tree, cols: &Tree, eta: f64) -> Vec<(usize, usize, bool)> {
    let mut out = Vec::new();
    if rows.nodes.is_empty() || cols.nodes.is_empty() {
        return out;
    }
    let mut stack = vec![(0usize, 0usize)];
    while let Some((r, c)) = stack.pop() {
        let (nr, nc) = (&rows.nodes[r], &cols.nodes[c]);
        if nr.diam().max(nc.diam()) <= eta * box_distance(nr, nc) {
            out.push((r, c, true));
            continue;
        }
        match (nr.children, nc.children) {
            (None, None) => out.push((r, c, false)),
            (None, Some(cc)) => stack.extend(cc.iter().map(|&k| (r, k))),
            (Some(rc), None) => stack.extend(rc.iter().map(|&k| (k, c))),
            (Some(rc), Some(cc)) => {
                for &a in &rc {
                    for &b in &cc {
                        stack.push((a, b));
                    }
                }
            }
        }
    }
    out
}

/// The cluster trees and block partition of a system with `nr` rows (field points) and the
/// wetted panels as columns.
pub(crate) struct Structure {
    rows: Tree,
    cols: Tree,
    /// `(row start, row end, col start, col end, admissible)` in permuted positions.
    blocks: Vec<[usize; 4]>,
    admissible: Vec<bool>,
    nr: usize,
    nb: usize,
    leaf: usize,
}

impl Structure {
    /// Trees and partition for the first `nr` field points of `geo` (wetted centroids, then
    /// lid points) against its wetted panels.
    pub(crate) fn new(geo: &Geometry, nr: usize, opts: &AcaOptions) -> Structure {
        let pts = &geo.field[..nr];
        let rboxes: Vec<(Point, Point)> = pts.iter().map(|p| (*p, *p)).collect();
        let rows = Tree::new(&rboxes, pts, opts.leaf_size);
        let panels = &geo.images[0];
        let cboxes: Vec<(Point, Point)> = panels.iter().map(panel_box).collect();
        let centres: Vec<Point> = panels.iter().map(|p| p.centroid).collect();
        let cols = Tree::new(&cboxes, &centres, opts.leaf_size);
        let part = partition(&rows, &cols, opts.eta);
        let blocks = part
            .iter()
            .map(|&(r, c, _)| {
                let (a, b) = (&rows.nodes[r], &cols.nodes[c]);
                [a.start, a.end, b.start, b.end]
            })
            .collect();
        let admissible = part.iter().map(|p| p.2).collect();
        Structure {
            rows,
            cols,
            blocks,
            admissible,
            nr,
            nb: panels.len(),
            leaf: opts.leaf_size,
        }
    }

    /// Number of near-field (dense) entries.
    pub(crate) fn near_entries(&self) -> usize {
        self.blocks
            .iter()
            .zip(&self.admissible)
            .filter(|(_, &a)| !a)
            .map(|(b, _)| (b[1] - b[0]) * (b[3] - b[2]))
            .sum()
    }

    /// Number of entries of the whole matrix.
    pub(crate) fn entries(&self) -> usize {
        self.nr * self.nb
    }

    /// Sum of `m + n` over the admissible blocks (storage per unit of rank).
    pub(crate) fn far_extent(&self) -> usize {
        self.blocks
            .iter()
            .zip(&self.admissible)
            .filter(|(_, &a)| a)
            .map(|(b, _)| (b[1] - b[0]) + (b[3] - b[2]))
            .sum()
    }

    fn leaves(&self) -> impl Iterator<Item = &Node> {
        self.cols.nodes.iter().filter(|n| n.children.is_none())
    }
}

/// Estimated peak bytes of a compressed solve: near-field entries (the Rankine cache of `S`
/// and `A`, and per frequency in flight `S` and `A` again, `Complex64` each), low-rank
/// factors of `S` and `A` at [`TYPICAL_RANK`] per frequency, the preconditioner blocks, and
/// the LSMR work vectors (≈ 20 vectors per right-hand side).
pub(crate) fn memory_estimate(s: &Structure, concurrent: usize, n_rhs: usize) -> u64 {
    let near = s.near_entries() as u64;
    let far = (s.far_extent() * TYPICAL_RANK) as u64;
    let c = concurrent.max(1) as u64;
    let leaf = (s.nb * s.leaf) as u64;
    let vectors = (20 * (s.nr + s.nb) * n_rhs.max(1)) as u64;
    let cache = near * 32;
    let per_freq = near * 32 + far * 2 * 16 + leaf * 16 + vectors * 16;
    cache.saturating_add(per_freq.saturating_mul(c))
}

fn panel_box(p: &Panel) -> (Point, Point) {
    let v = p.corners();
    let mut lo = v[0];
    let mut hi = v[0];
    for q in &v[1..] {
        lo = lo.inf(q);
        hi = hi.sup(q);
    }
    (lo, hi)
}

/// A low-rank block `U Vᵀ`, `U` `m × k`, `V` `n × k` (column-major: contiguous columns).
struct LowRank {
    u: Mat<C>,
    v: Mat<C>,
}

/// Data of one block of a matrix.
enum BlockData {
    Dense(Mat<C>),
    LowRank(LowRank),
    Zero,
}

/// One matrix in H-format over a [`Structure`] (permuted positions).
pub(crate) struct HMatrix {
    data: Vec<BlockData>,
}

impl HMatrix {
    /// Stored complex numbers.
    pub(crate) fn stored(&self) -> usize {
        self.data
            .iter()
            .map(|d| match d {
                BlockData::Dense(m) => m.nrows() * m.ncols(),
                BlockData::LowRank(l) => l.u.nrows() * l.u.ncols() + l.v.nrows() * l.v.ncols(),
                BlockData::Zero => 0,
            })
            .sum()
    }

    /// Largest rank of the low-rank blocks.
    pub(crate) fn max_rank(&self) -> usize {
        self.data
            .iter()
            .map(|d| match d {
                BlockData::LowRank(l) => l.u.ncols(),
                _ => 0,
            })
            .max()
            .unwrap_or(0)
    }
}

/// A small deterministic pseudo-random generator (SplitMix64) for the sampled check of
/// [`aca`]: reproducible runs, no dependency.
struct SplitMix(u64);

impl SplitMix {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }
    /// Uniform in `0..n` (`n > 0`).
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }
}

/// The crosses of an ACA so far: `U = [u_1 … u_k]`, `V = [v_1 … v_k]`.
struct Crosses {
    us: Vec<Vec<C>>,
    vs: Vec<Vec<C>>,
    /// `‖u_l‖²`, `‖v_l‖²`.
    nu2: Vec<f64>,
    nv2: Vec<f64>,
    /// `‖U Vᵀ‖_F²`, updated exactly with every cross.
    norm2: f64,
}

impl Crosses {
    /// Residual of row `i` (`a` holds the row of the block on entry, its residual on exit).
    fn residual_row(&self, i: usize, a: &mut [C]) {
        for (u, v) in self.us.iter().zip(&self.vs) {
            let ui = u[i];
            for (r, vv) in a.iter_mut().zip(v) {
                *r -= ui * vv;
            }
        }
    }
    /// Residual of column `j`.
    fn residual_col(&self, j: usize, a: &mut [C]) {
        for (u, v) in self.us.iter().zip(&self.vs) {
            let vj = v[j];
            for (c, uu) in a.iter_mut().zip(u) {
                *c -= vj * uu;
            }
        }
    }
    /// Append the cross `u vᵀ`; returns `‖u‖² ‖v‖²`.
    fn push(&mut self, u: Vec<C>, v: Vec<C>) -> f64 {
        let nu2: f64 = u.iter().map(|x| x.norm_sqr()).sum();
        let nv2: f64 = v.iter().map(|x| x.norm_sqr()).sum();
        let mut cross = 0.0;
        for (ul, vl) in self.us.iter().zip(&self.vs) {
            let a: C = ul.iter().zip(&u).map(|(p, q)| p.conj() * q).sum();
            let b: C = vl.iter().zip(&v).map(|(p, q)| p.conj() * q).sum();
            cross += (a * b).re;
        }
        self.norm2 += nu2 * nv2 + 2.0 * cross;
        self.us.push(u);
        self.vs.push(v);
        self.nu2.push(nu2);
        self.nv2.push(nv2);
        nu2 * nv2
    }
    fn rank(&self) -> usize {
        self.us.len()
    }
}

/// Among the indices with `!skip[k]`, the one whose row (or column) of `U Vᵀ` is smallest,
/// `Σ_l |w_l[k]|² s_l` (`w = u`, `s = ‖v‖²` for rows), ties broken by a random start.
fn least_explored(w: &[Vec<C>], s: &[f64], skip: &[bool], rng: &mut SplitMix) -> Option<usize> {
    let n = skip.len();
    if n == 0 {
        return None;
    }
    let start = rng.below(n);
    let mut best: Option<(usize, f64)> = None;
    for off in 0..n {
        let k = (start + off) % n;
        if skip[k] {
            continue;
        }
        let weight: f64 = w.iter().zip(s).map(|(wl, sl)| wl[k].norm_sqr() * sl).sum();
        if best.is_none_or(|(_, b)| weight < b) {
            best = Some((k, weight));
        }
    }
    best.map(|b| b.0)
}

/// A random index with `!skip[k]` other than `not`, if any (a few draws, then a scan).
fn random_unused(skip: &[bool], not: Option<usize>, rng: &mut SplitMix) -> Option<usize> {
    let n = skip.len();
    let ok = |k: usize| !skip[k] && Some(k) != not;
    for _ in 0..8 {
        let k = rng.below(n);
        if ok(k) {
            return Some(k);
        }
    }
    let start = rng.below(n);
    (0..n).map(|o| (start + o) % n).find(|&k| ok(k))
}

/// The index of the largest `|v_k|` with `!used[k]`, `None` if all those are zero.
fn argmax_unused(v: &[C], used: &[bool]) -> Option<usize> {
    let (mut kbest, mut best) = (None, 0.0);
    for (k, (c, &u)) in v.iter().zip(used).enumerate() {
        if !u && c.norm_sqr() > best {
            best = c.norm_sqr();
            kbest = Some(k);
        }
    }
    kbest
}

/// Partially pivoted ACA of an `m × n` block given by `row(i, out)` and `col(j, out)`, with
/// an a-posteriori sampled check; `None` when the rank would exceed `max_rank` (the caller
/// then stores the block densely).
///
/// Crosses are added by partial pivoting (the next row is the largest entry of the newest
/// column among unused rows) until two successive crosses are small,
/// `‖u_k‖ ‖v_k‖ ≤ ε ‖U Vᵀ‖_F`. That test only sees the rows and columns the pivots have
/// reached: on a block of the double-layer kernel between the two faces of a thin plate,
/// `[[0, X], [Y, 0]]` (coplanar panels see each other under a zero solid angle), pivoting
/// started in `X` never leaves it, and `Y` is dropped entirely. So before a block is
/// accepted its residual `R = B − U Vᵀ` is evaluated on sampled rows and columns — the unused
/// row and column where `U Vᵀ` is smallest (where an unexplored part would be) and one
/// random unused row and column — and each must satisfy `m ‖R_i,:‖² ≤ ε² ‖U Vᵀ‖_F²`
/// (rows; `n ‖R_:,j‖²` for columns; for a random row this is the unbiased estimate of
/// `‖R‖_F² ≤ ε² ‖U Vᵀ‖_F²`). The worst failing sample becomes the next pivot row (for a
/// column, its largest unused entry) and the crosses continue; the check is repeated with
/// new samples until one round passes.
fn aca(
    m: usize,
    n: usize,
    row: &dyn Fn(usize, &mut [C]),
    col: &dyn Fn(usize, &mut [C]),
    eps: f64,
    max_rank: usize,
) -> Option<LowRank> {
    let mut x = Crosses {
        us: Vec::new(),
        vs: Vec::new(),
        nu2: Vec::new(),
        nv2: Vec::new(),
        norm2: 0.0,
    };
    let mut used_row = vec![false; m];
    let mut used_col = vec![false; n];
    let mut rbuf = vec![C::new(0.0, 0.0); n];
    let mut cbuf = vec![C::new(0.0, 0.0); m];
    let mut rng = SplitMix(((m as u64) << 32) ^ n as u64 ^ 0x5eed);
    let mut small = 0;
    let mut i = 0usize;
    loop {
        used_row[i] = true;
        row(i, &mut rbuf);
        x.residual_row(i, &mut rbuf);
        let converged = match argmax_unused(&rbuf, &used_col) {
            // A zero residual row (e.g. coplanar panels under the double-layer kernel):
            // nothing to add here; the check decides whether the block is done.
            None => true,
            Some(j) => {
                used_col[j] = true;
                let inv = rbuf[j].inv();
                let v: Vec<C> = rbuf.iter().map(|r| r * inv).collect();
                col(j, &mut cbuf);
                x.residual_col(j, &mut cbuf);
                let size2 = x.push(cbuf.clone(), v);
                if x.rank() >= max_rank {
                    return None;
                }
                // Two successive small crosses (one can be small by accident).
                if size2 <= eps * eps * x.norm2.max(0.0) {
                    small += 1;
                } else {
                    small = 0;
                }
                small >= 2
            }
        };
        let next = if converged {
            small = 0;
            check(&x, m, n, row, col, eps, &used_row, &used_col, &mut rng)
        } else {
            let last = x.us.last().expect("a cross was added");
            argmax_unused(last, &used_row)
        };
        match next {
            Some(k) => i = k,
            None => break,
        }
    }
    let k = x.rank();
    Some(LowRank {
        u: Mat::from_fn(m, k, |a, l| x.us[l][a]),
        v: Mat::from_fn(n, k, |b, l| x.vs[l][b]),
    })
}

/// The sampled check of [`aca`]: `None` when the sampled residuals are within ε, else the
/// next pivot row.
#[allow(clippy::too_many_arguments)]
fn check(
    x: &Crosses,
    m: usize,
    n: usize,
    row: &dyn Fn(usize, &mut [C]),
    col: &dyn Fn(usize, &mut [C]),
    eps: f64,
    used_row: &[bool],
    used_col: &[bool],
    rng: &mut SplitMix,
) -> Option<usize> {
    let limit = eps * eps * x.norm2.max(0.0);
    let mut worst: Option<(usize, f64)> = None;
    let mut consider = |k: usize, score: f64| {
        if score > limit && worst.is_none_or(|(_, w)| score > w) {
            worst = Some((k, score));
        }
    };
    let r1 = least_explored(&x.us, &x.nv2, used_row, rng);
    let r2 = random_unused(used_row, r1, rng);
    let mut rbuf = vec![C::new(0.0, 0.0); n];
    for i in [r1, r2].into_iter().flatten() {
        row(i, &mut rbuf);
        x.residual_row(i, &mut rbuf);
        let r2: f64 = rbuf.iter().map(|c| c.norm_sqr()).sum();
        consider(i, m as f64 * r2);
    }
    let c1 = least_explored(&x.vs, &x.nu2, used_col, rng);
    let c2 = random_unused(used_col, c1, rng);
    let mut cbuf = vec![C::new(0.0, 0.0); m];
    for j in [c1, c2].into_iter().flatten() {
        col(j, &mut cbuf);
        x.residual_col(j, &mut cbuf);
        let c2: f64 = cbuf.iter().map(|c| c.norm_sqr()).sum();
        // The pivot row of a failing column: its largest entry among unused rows.
        if let Some(i) = argmax_unused(&cbuf, used_row) {
            consider(i, n as f64 * c2);
        }
    }
    worst.map(|w| w.0)
}

/// The entries of the solver's matrices at field point `i` and panel `j` (original indices).
pub(crate) struct Entries<'a> {
    geo: &'a Geometry,
    /// Rankine images of each panel, with weights.
    imgs: Vec<Vec<(Panel, f64)>>,
    images: Vec<Image>,
}

impl<'a> Entries<'a> {
    pub(crate) fn new(geo: &'a Geometry, images: &[Image]) -> Entries<'a> {
        let imgs = geo.images[0]
            .iter()
            .map(|p| images.iter().map(|im| (im.panel(p), im.weight)).collect())
            .collect();
        Entries {
            geo,
            imgs,
            images: images.to_vec(),
        }
    }

    /// Rankine parts `(S_ij, A_ij)`, `A = 2π δ_ij − D`: the same rules as the dense
    /// assembly ([`crate::rankine::source_integral`] and the solver's solid angle), with
    /// the panels' cached 2 × 2 Gauss points and without the unused gradient.
    #[inline]
    fn rankine(&self, i: usize, j: usize) -> (f64, f64) {
        let src = &self.geo.images[0][j];
        let x = &self.geo.field[i];
        let g2 = &self.geo.gauss[0][j][1];
        let mut s = source_value(src, x, g2.iter().copied());
        let mut d = if i == j { 0.0 } else { solid_angle(src, x) };
        for (im, (p, w)) in self.images.iter().zip(&self.imgs[j]) {
            s += w * source_value(p, x, g2.iter().map(|&(q, wq)| (im.point(&q), wq)));
            d += w * solid_angle(p, x);
        }
        (s, if i == j { 2.0 * PI - d } else { -d })
    }
}

/// `∫ dS/|x − ξ|` over `panel` by the rules of [`crate::rankine::source_integral`] (exact
/// near, the 2 × 2 Gauss points `gauss` of the panel beyond [`GAUSS_RATIO`] radii, the
/// centroid beyond [`ONE_POINT_RATIO`]).
#[inline]
fn source_value(panel: &Panel, x: &Point, gauss: impl Iterator<Item = (Point, f64)>) -> f64 {
    let d = (x - panel.centroid).norm();
    if d > ONE_POINT_RATIO * panel.radius {
        panel.area / d
    } else if d > GAUSS_RATIO * panel.radius {
        gauss.map(|(q, w)| w / (x - q).norm()).sum()
    } else {
        source_integral_exact(panel, x).0
    }
}

/// Wave parts `(S_ij, A_ij)` of kernel `kernel` (wavenumber `kw`).
#[inline]
fn wave(geo: &Geometry, kernel: &Kernel, kw: f64, i: usize, j: usize) -> (C, C) {
    let src = &geo.images[0][j];
    let x = &geo.field[i];
    let rho = if i < geo.nb {
        src.radius.max(geo.images[0][i].radius)
    } else {
        src.radius
    };
    let order = wave_order(image_distance(x, &src.centroid), rho, kw);
    let (mut sv, mut dv) = (C::new(0.0, 0.0), C::new(0.0, 0.0));
    add_wave(
        kernel,
        src,
        &geo.gauss[0][j][order - 1],
        x,
        &mut sv,
        &mut dv,
    );
    (sv, -dv)
}

/// Which of the pair an ACA approximates.
#[derive(Clone, Copy)]
enum Which {
    S,
    A,
}

/// Build the blocks of `S` and `A` from the pair function `f(i, j) -> (S_ij, A_ij)`
/// (original indices): near-field blocks densely, admissible ones by ACA (`None` entries
/// of `skip_far` leave a zero block).
fn build_pair(
    st: &Structure,
    f: &(dyn Fn(usize, usize) -> (C, C) + Sync),
    far_f: Option<&(dyn Fn(usize, usize) -> (C, C) + Sync)>,
    eps: f64,
    parallel: bool,
) -> (HMatrix, HMatrix) {
    let one = |b: usize| -> (BlockData, BlockData) {
        let [r0, r1, c0, c1] = st.blocks[b];
        let (m, n) = (r1 - r0, c1 - c0);
        let rp = &st.rows.perm[r0..r1];
        let cp = &st.cols.perm[c0..c1];
        if !st.admissible[b] {
            let mut s = Mat::<C>::zeros(m, n);
            let mut a = Mat::<C>::zeros(m, n);
            for (jj, &j) in cp.iter().enumerate() {
                for (ii, &i) in rp.iter().enumerate() {
                    let (sv, av) = f(i, j);
                    s[(ii, jj)] = sv;
                    a[(ii, jj)] = av;
                }
            }
            return (BlockData::Dense(s), BlockData::Dense(a));
        }
        let Some(f) = far_f else {
            return (BlockData::Zero, BlockData::Zero);
        };
        let make = |w: Which| -> BlockData {
            let pick = move |p: (C, C)| match w {
                Which::S => p.0,
                Which::A => p.1,
            };
            let row = |ii: usize, out: &mut [C]| {
                let i = rp[ii];
                for (o, &j) in out.iter_mut().zip(cp) {
                    *o = pick(f(i, j));
                }
            };
            let col = |jj: usize, out: &mut [C]| {
                let j = cp[jj];
                for (o, &i) in out.iter_mut().zip(rp) {
                    *o = pick(f(i, j));
                }
            };
            let max_rank = (m.min(n) / 2).max(1);
            match aca(m, n, &row, &col, eps, max_rank) {
                Some(lr) => BlockData::LowRank(lr),
                None => BlockData::Dense(Mat::from_fn(m, n, |ii, jj| pick(f(rp[ii], cp[jj])))),
            }
        };
        (make(Which::S), make(Which::A))
    };
    let pairs: Vec<(BlockData, BlockData)> = if parallel {
        (0..st.blocks.len()).into_par_iter().map(one).collect()
    } else {
        (0..st.blocks.len()).map(one).collect()
    };
    let (s, a) = pairs.into_iter().unzip();
    (HMatrix { data: s }, HMatrix { data: a })
}

/// The frequency-independent Rankine part of `S` and `A` in the near-field blocks.
pub(crate) struct RankineH {
    s: HMatrix,
    a: HMatrix,
}

impl RankineH {
    /// The near-field blocks of the Rankine part of `e` over `st` (the far blocks are
    /// compressed with the wave part at each frequency: one low-rank product per block).
    pub(crate) fn new(st: &Structure, e: &Entries<'_>, parallel: bool) -> RankineH {
        let f = |i: usize, j: usize| {
            let (s, a) = e.rankine(i, j);
            (C::new(s, 0.0), C::new(a, 0.0))
        };
        let (s, a) = build_pair(st, &f, None, 0.0, parallel);
        RankineH { s, a }
    }

    /// Stored complex numbers.
    pub(crate) fn stored(&self) -> usize {
        self.s.stored() + self.a.stored()
    }
}

/// The matrices of one frequency: the Rankine part (shared) plus the wave part.
pub(crate) struct FreqMatrices<'a> {
    st: &'a Structure,
    rankine: &'a RankineH,
    /// Wave parts: near blocks dense (added to the Rankine near blocks here), far blocks
    /// low-rank.
    s: HMatrix,
    a: HMatrix,
}

impl<'a> FreqMatrices<'a> {
    /// The wave part of `kernel` (none for [`Kernel::Rankine`]) over `st`; near-field
    /// blocks hold the Rankine plus wave entries, far blocks only the wave part.
    pub(crate) fn new(
        geo: &Geometry,
        st: &'a Structure,
        rankine: &'a RankineH,
        entries: &Entries<'_>,
        kernel: &Kernel,
        eps: f64,
        parallel: bool,
    ) -> FreqMatrices<'a> {
        let kw = match kernel {
            Kernel::Rankine => None,
            Kernel::Deep(g) | Kernel::DeepBed(g, _) => Some(g.k()),
            Kernel::Finite(g) => Some(g.wavenumber()),
        };
        let total = |i: usize, j: usize| {
            let (s, a) = entries.rankine(i, j);
            let (ws, wa) = match kw {
                Some(kw) => wave(geo, kernel, kw, i, j),
                None => (C::new(0.0, 0.0), C::new(0.0, 0.0)),
            };
            (ws + s, wa + a)
        };
        let (mut s, mut a) = match kw {
            Some(kw) => {
                let f = |i: usize, j: usize| wave(geo, kernel, kw, i, j);
                build_pair(st, &f, Some(&total), eps, parallel)
            }
            None => {
                let z = |_: usize, _: usize| (C::new(0.0, 0.0), C::new(0.0, 0.0));
                build_pair(st, &z, Some(&total), eps, parallel)
            }
        };
        // Near blocks: add the Rankine part (same dense layout).
        for (dst, src) in [(&mut s, &rankine.s), (&mut a, &rankine.a)] {
            for (d, r) in dst.data.iter_mut().zip(&src.data) {
                if let (BlockData::Dense(d), BlockData::Dense(r)) = (&mut *d, r) {
                    if d.nrows() == r.nrows() && d.ncols() == r.ncols() {
                        *d += r;
                    }
                }
            }
        }
        FreqMatrices { st, rankine, s, a }
    }

    /// Stored complex numbers of the frequency's own matrices.
    pub(crate) fn stored(&self) -> usize {
        self.s.stored() + self.a.stored()
    }

    /// Largest rank of the wave part's blocks.
    pub(crate) fn max_rank(&self) -> usize {
        self.s.max_rank().max(self.a.max_rank())
    }

    /// `out = M x` for the whole matrix `which` (Rankine + wave) in permuted positions.
    fn apply(&self, which: Which, conj: Op, x: MatRef<'_, C>, out: MatMut<'_, C>, par: Par) {
        let (w, r) = match which {
            Which::S => (&self.s, &self.rankine.s),
            Which::A => (&self.a, &self.rankine.a),
        };
        apply_blocks(self.st, &[w, r], conj, x, out, par);
    }
}

/// Operation applied to a matrix.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Op {
    /// `M x`
    Plain,
    /// `conj(M) x`
    Conj,
    /// `Mᵀ x`
    Transpose,
    /// `Mᴴ x`
    Adjoint,
}

/// Apply the sum of the H-matrices `mats` (the Rankine near blocks were added into the
/// wave ones, so a dense block of the second is skipped where the first holds a dense block
/// at the same place).
fn apply_blocks(
    st: &Structure,
    mats: &[&HMatrix; 2],
    op: Op,
    x: MatRef<'_, C>,
    mut out: MatMut<'_, C>,
    par: Par,
) {
    let k = x.ncols();
    let transposed = matches!(op, Op::Transpose | Op::Adjoint);
    let conj = matches!(op, Op::Conj | Op::Adjoint);
    let m_out = if transposed { st.nb } else { st.nr };
    let m_in = x.nrows();
    // Contiguous copies of the input columns.
    let xs: Vec<Vec<C>> = (0..k)
        .map(|r| (0..m_in).map(|i| x[(i, r)]).collect())
        .collect();
    let nblocks = st.blocks.len();
    let work = |range: std::ops::Range<usize>| -> Vec<Vec<C>> {
        let mut y = vec![vec![C::new(0.0, 0.0); m_out]; k];
        let mut t = Vec::new();
        for b in range {
            let [r0, r1, c0, c1] = st.blocks[b];
            let (o0, o1, i0, i1) = if transposed {
                (c0, c1, r0, r1)
            } else {
                (r0, r1, c0, c1)
            };
            let first_dense = matches!(mats[0].data[b], BlockData::Dense(_));
            for (idx, m) in mats.iter().enumerate() {
                let d = &m.data[b];
                if idx == 1 && first_dense && matches!(d, BlockData::Dense(_)) {
                    continue;
                }
                for (yr, xr) in y.iter_mut().zip(&xs) {
                    let (yb, xb) = (&mut yr[o0..o1], &xr[i0..i1]);
                    match d {
                        BlockData::Zero => {}
                        BlockData::Dense(a) => gemv(a, transposed, conj, xb, yb),
                        BlockData::LowRank(l) => {
                            // (U Vᵀ) x = U (Vᵀ x); (U Vᵀ)ᵀ x = V (Uᵀ x) (conjugated alike).
                            t.clear();
                            t.resize(l.u.ncols(), C::new(0.0, 0.0));
                            if transposed {
                                gemv(&l.u, true, conj, xb, &mut t);
                                gemv(&l.v, false, conj, &t, yb);
                            } else {
                                gemv(&l.v, true, conj, xb, &mut t);
                                gemv(&l.u, false, conj, &t, yb);
                            }
                        }
                    }
                }
            }
        }
        y
    };
    let threads = match par {
        Par::Seq => 1,
        Par::Rayon(n) => n.get(),
    };
    let parts: Vec<Vec<Vec<C>>> = if threads <= 1 || nblocks < 2 {
        vec![work(0..nblocks)]
    } else {
        let chunks = threads * 4;
        (0..chunks)
            .into_par_iter()
            .map(|c| work(c * nblocks / chunks..(c + 1) * nblocks / chunks))
            .collect()
    };
    out.fill(C::new(0.0, 0.0));
    for y in parts {
        for (r, yr) in y.iter().enumerate() {
            for (i, v) in yr.iter().enumerate() {
                out[(i, r)] += v;
            }
        }
    }
}

/// `y += op(a) x` for a column-major `a` (`m × n`): `a x` or, when `transposed`, `aᵀ x`;
/// `a` conjugated when `conj`.
#[inline]
fn gemv(a: &Mat<C>, transposed: bool, conj: bool, x: &[C], y: &mut [C]) {
    let n = a.ncols();
    if transposed {
        for (j, yj) in y.iter_mut().enumerate().take(n) {
            let col = a.col_as_slice(j);
            let mut acc = C::new(0.0, 0.0);
            if conj {
                for (c, xi) in col.iter().zip(x) {
                    acc += c.conj() * xi;
                }
            } else {
                for (c, xi) in col.iter().zip(x) {
                    acc += c * xi;
                }
            }
            *yj += acc;
        }
    } else {
        for (j, &xj) in x.iter().enumerate().take(n) {
            let col = a.col_as_slice(j);
            if conj {
                for (yi, c) in y.iter_mut().zip(col) {
                    *yi += c.conj() * xj;
                }
            } else {
                for (yi, c) in y.iter_mut().zip(col) {
                    *yi += c * xj;
                }
            }
        }
    }
}

/// `A` of one frequency as a faer operator (permuted positions).
#[derive(Clone, Copy)]
struct SystemOp<'m, 'a> {
    m: &'m FreqMatrices<'a>,
    par: Par,
}

impl std::fmt::Debug for SystemOp<'_, '_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "SystemOp({} × {})", self.m.st.nr, self.m.st.nb)
    }
}

impl LinOp<C> for SystemOp<'_, '_> {
    fn apply_scratch(&self, _rhs_ncols: usize, _par: Par) -> StackReq {
        StackReq::EMPTY
    }
    fn nrows(&self) -> usize {
        self.m.st.nr
    }
    fn ncols(&self) -> usize {
        self.m.st.nb
    }
    fn apply(&self, out: MatMut<'_, C>, rhs: MatRef<'_, C>, _par: Par, _s: &mut MemStack) {
        self.m.apply(Which::A, Op::Plain, rhs, out, self.par);
    }
    fn conj_apply(&self, out: MatMut<'_, C>, rhs: MatRef<'_, C>, _par: Par, _s: &mut MemStack) {
        self.m.apply(Which::A, Op::Conj, rhs, out, self.par);
    }
}

impl BiLinOp<C> for SystemOp<'_, '_> {
    fn transpose_apply_scratch(&self, _rhs_ncols: usize, _par: Par) -> StackReq {
        StackReq::EMPTY
    }
    fn transpose_apply(&self, out: MatMut<'_, C>, rhs: MatRef<'_, C>, _p: Par, _s: &mut MemStack) {
        self.m.apply(Which::A, Op::Transpose, rhs, out, self.par);
    }
    fn adjoint_apply(&self, out: MatMut<'_, C>, rhs: MatRef<'_, C>, _p: Par, _s: &mut MemStack) {
        self.m.apply(Which::A, Op::Adjoint, rhs, out, self.par);
    }
}

/// Block-diagonal right preconditioner `M = blockdiag(A_cc)⁻¹` over the source leaves
/// (permuted positions of the columns).
struct BlockJacobi {
    n: usize,
    blocks: Vec<(usize, usize, PartialPivLu<C>)>,
}

impl std::fmt::Debug for BlockJacobi {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "BlockJacobi({} blocks)", self.blocks.len())
    }
}

impl BlockJacobi {
    fn new(st: &Structure, f: &(dyn Fn(usize, usize) -> C + Sync), parallel: bool) -> BlockJacobi {
        let leaves: Vec<&Node> = st.leaves().collect();
        let one = |n: &&Node| {
            let p = &st.cols.perm[n.start..n.end];
            let a = Mat::from_fn(n.len(), n.len(), |ii, jj| f(p[ii], p[jj]));
            (n.start, n.len(), a.partial_piv_lu())
        };
        let blocks = if parallel {
            leaves.par_iter().map(one).collect()
        } else {
            leaves.iter().map(one).collect()
        };
        BlockJacobi { n: st.nb, blocks }
    }

    /// `out = op(M) rhs`, `op` the transpose when `transpose`, conjugated by `conj`.
    fn solve_into(&self, mut out: MatMut<'_, C>, rhs: MatRef<'_, C>, transpose: bool, conj: Conj) {
        out.copy_from(rhs);
        self.solve(out, transpose, conj);
    }

    fn solve(&self, mut rhs: MatMut<'_, C>, transpose: bool, conj: Conj) {
        for (start, len, lu) in &self.blocks {
            let sub = rhs.rb_mut().subrows_mut(*start, *len);
            if transpose {
                lu.solve_transpose_in_place_with_conj(conj, sub);
            } else {
                lu.solve_in_place_with_conj(conj, sub);
            }
        }
    }
}

use faer::reborrow::ReborrowMut;

impl LinOp<C> for BlockJacobi {
    fn apply_scratch(&self, _rhs_ncols: usize, _par: Par) -> StackReq {
        StackReq::EMPTY
    }
    fn nrows(&self) -> usize {
        self.n
    }
    fn ncols(&self) -> usize {
        self.n
    }
    fn apply(&self, out: MatMut<'_, C>, rhs: MatRef<'_, C>, _: Par, _: &mut MemStack) {
        self.solve_into(out, rhs, false, Conj::No);
    }
    fn conj_apply(&self, out: MatMut<'_, C>, rhs: MatRef<'_, C>, _: Par, _: &mut MemStack) {
        self.solve_into(out, rhs, false, Conj::Yes);
    }
}

impl BiLinOp<C> for BlockJacobi {
    fn transpose_apply_scratch(&self, _rhs_ncols: usize, _par: Par) -> StackReq {
        StackReq::EMPTY
    }
    fn transpose_apply(&self, out: MatMut<'_, C>, rhs: MatRef<'_, C>, _: Par, _: &mut MemStack) {
        self.solve_into(out, rhs, true, Conj::No);
    }
    fn adjoint_apply(&self, out: MatMut<'_, C>, rhs: MatRef<'_, C>, _: Par, _: &mut MemStack) {
        self.solve_into(out, rhs, true, Conj::Yes);
    }
}

// The in-place forms use faer's defaults (a copy into a temporary, then the operator
// above): one `nb × k` copy per application, negligible against the H-matrix product.
impl Precond<C> for BlockJacobi {}

impl BiPrecond<C> for BlockJacobi {}

/// Statistics of one compressed solve.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct SolveStats {
    pub iterations: usize,
    pub stored: usize,
    pub max_rank: usize,
}

/// Solve `A φ = −S v` for the right-hand sides `rhs` (each a vector over all wetted panels,
/// original order) in the least-squares sense; potentials per right-hand side.
pub(crate) fn solve(
    mats: &FreqMatrices<'_>,
    precond_entry: &(dyn Fn(usize, usize) -> C + Sync),
    rhs: &[Vec<C>],
    opts: &AcaOptions,
    parallel: bool,
) -> Result<(Vec<Vec<C>>, SolveStats), BemError> {
    let st = mats.st;
    let (nr, nb) = (st.nr, st.nb);
    let k = rhs.len();
    let par = if parallel { Par::rayon(0) } else { Par::Seq };
    let t0 = std::time::Instant::now();
    // v in column-permuted positions.
    let v = Mat::from_fn(nb, k, |p, r| rhs[r][st.cols.perm[p]]);
    let mut b = Mat::<C>::zeros(nr, k);
    mats.apply(Which::S, Op::Plain, v.as_ref(), b.as_mut(), par);
    for j in 0..k {
        for i in 0..nr {
            b[(i, j)] = -b[(i, j)];
        }
    }
    let tp = std::time::Instant::now();
    let op = SystemOp { m: mats, par };
    let pre = BlockJacobi::new(st, precond_entry, parallel);
    let t1 = std::time::Instant::now();
    let mut x = Mat::<C>::zeros(nb, k);
    let params = faer::matrix_free::lsmr::LsmrParams {
        initial_guess: faer::matrix_free::InitialGuessStatus::Zero,
        abs_tolerance: 0.0,
        rel_tolerance: opts.solver_tolerance,
        max_iters: opts.max_iterations,
        ..Default::default()
    };
    // faer 0.24's `lsmr_scratch` under-counts some of its temporaries: add room for a few
    // more `(nr + nb) × k` blocks.
    let req = faer::matrix_free::lsmr::lsmr_scratch(&pre, op, k, par)
        .and(faer::linalg::temp_mat_scratch::<C>(nr + nb + 64 * k, 8 * k));
    let mut mem = faer::dyn_stack::MemBuffer::new(req);
    let stack = MemStack::new(&mut mem);
    let info =
        faer::matrix_free::lsmr::lsmr(x.as_mut(), &pre, op, b.as_ref(), params, |_| {}, par, stack)
            .map_err(|e| {
                BemError::Solver(format!(
                    "the iterative solve did not converge in {} iterations ({e:?})",
                    opts.max_iterations
                ))
            })?;
    // faer's LSMR returns the solution x = M y of the original system.
    if std::env::var_os("WEC_BEM_PROFILE").is_some() {
        use std::io::Write;
        let _ = writeln!(
            std::io::stderr(),
            "  right-hand sides {:?}, preconditioner {:?}, LSMR {:?}",
            tp - t0,
            t1 - tp,
            t1.elapsed()
        );
    }
    let mut phi = vec![vec![C::new(0.0, 0.0); nb]; k];
    for (r, out) in phi.iter_mut().enumerate() {
        for p in 0..nb {
            out[st.cols.perm[p]] = x[(p, r)];
        }
    }
    Ok((
        phi,
        SolveStats {
            iterations: info.iter_count,
            stored: mats.stored(),
            max_rank: mats.max_rank(),
        },
    ))
}

/// The entry of `A` (Rankine + wave) at `(i, j)`, for the preconditioner blocks.
pub(crate) fn a_entry(geo: &Geometry, e: &Entries<'_>, kernel: &Kernel, i: usize, j: usize) -> C {
    let (_, ar) = e.rankine(i, j);
    let kw = match kernel {
        Kernel::Rankine => return C::new(ar, 0.0),
        Kernel::Deep(g) | Kernel::DeepBed(g, _) => g.k(),
        Kernel::Finite(g) => g.wavenumber(),
    };
    wave(geo, kernel, kw, i, j).1 + ar
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::green::DeepWaterGreen;
    use crate::mesh::generate::{lid_from_waterline, rectangular_box, thin_plate};
    use crate::solver::{build_geometry, wave_images, Body, Problem};
    use crate::symmetry::Symmetry;

    /// Relative Frobenius error of `lr` against the block `f(i, j)`.
    fn block_error(m: usize, n: usize, f: &dyn Fn(usize, usize) -> C, lr: &LowRank) -> f64 {
        let (mut e2, mut n2) = (0.0, 0.0);
        for i in 0..m {
            for j in 0..n {
                let ap: C = (0..lr.u.ncols()).map(|l| lr.u[(i, l)] * lr.v[(j, l)]).sum();
                e2 += (f(i, j) - ap).norm_sqr();
                n2 += f(i, j).norm_sqr();
            }
        }
        (e2 / n2).sqrt()
    }

    fn run_aca(m: usize, n: usize, f: &dyn Fn(usize, usize) -> C, eps: f64) -> Option<LowRank> {
        let row =
            |i: usize, out: &mut [C]| out.iter_mut().enumerate().for_each(|(j, o)| *o = f(i, j));
        let col =
            |j: usize, out: &mut [C]| out.iter_mut().enumerate().for_each(|(i, o)| *o = f(i, j));
        aca(m, n, &row, &col, eps, m.min(n) / 2)
    }

    /// The failure of plain partial pivoting: a block `[[0, X], [Y, 0]]` (the double-layer
    /// kernel between the two faces of a thin plate, coplanar panels seeing each other under
    /// a zero solid angle). Pivoting started in `X` never reaches `Y`; the sampled check must
    /// find it. `X`, `Y`: `1/|x − ξ|` of two well-separated point sets (smooth, low rank).
    #[test]
    fn aca_finds_both_parts_of_a_block_with_disjoint_supports() {
        let (m, n) = (40, 36);
        let p =
            |k: usize, off: f64| Point::new(off + 0.1 * (k % 6) as f64, 0.13 * (k / 6) as f64, 0.0);
        let f = move |i: usize, j: usize| {
            // Rows 0..20 couple with columns 18..36 only, rows 20..40 with columns 0..18.
            if (i < 20) == (j < 18) {
                return C::new(0.0, 0.0);
            }
            let scale = if i < 20 { 1.0 } else { 0.5 };
            C::new(scale / (p(i, 0.0) - p(j, 5.0)).norm(), 0.0)
        };
        let eps = 1e-6;
        let lr = run_aca(m, n, &f, eps).expect("low rank");
        let err = block_error(m, n, &f, &lr);
        assert!(err < 10.0 * eps, "error {err:.2e} at rank {}", lr.u.ncols());
    }

    fn geometry(mesh: crate::Mesh, lid: crate::Mesh) -> Geometry {
        let body = Body::new("body", mesh)
            .with_modes(&[wec_hydro::Mode::Pitch])
            .with_lid(lid);
        let problem = Problem {
            bodies: vec![body],
            symmetry: Symmetry::None,
        };
        build_geometry(&problem).unwrap().0
    }

    /// Number of low-rank blocks of `S` and `A` (Rankine + deep-water wave part at
    /// wavenumber `kw`) of `geo` with default options, and the largest relative Frobenius
    /// error of one against its dense entries.
    fn worst_block_error(geo: &Geometry, kw: f64) -> (usize, f64) {
        let opts = AcaOptions::default();
        let st = Structure::new(geo, geo.nb + geo.nl, &opts);
        let entries = Entries::new(geo, &wave_images(wec_waves::Depth::Infinite));
        let rankine = RankineH::new(&st, &entries, true);
        let kernel = Kernel::Deep(DeepWaterGreen::new(kw).unwrap());
        let mats = FreqMatrices::new(
            geo,
            &st,
            &rankine,
            &entries,
            &kernel,
            opts.aca_tolerance,
            true,
        );
        let (mut worst, mut blocks) = (0.0f64, 0);
        for (b, &[r0, r1, c0, c1]) in st.blocks.iter().enumerate() {
            let (rp, cp) = (&st.rows.perm[r0..r1], &st.cols.perm[c0..c1]);
            for (which, h) in [(Which::S, &mats.s), (Which::A, &mats.a)] {
                let BlockData::LowRank(lr) = &h.data[b] else {
                    continue;
                };
                let f = |ii: usize, jj: usize| {
                    let (i, j) = (rp[ii], cp[jj]);
                    let (s, a) = entries.rankine(i, j);
                    let (ws, wa) = wave(geo, &kernel, kw, i, j);
                    match which {
                        Which::S => ws + s,
                        Which::A => wa + a,
                    }
                };
                worst = worst.max(block_error(r1 - r0, c1 - c0, &f, lr));
                blocks += 1;
            }
        }
        (blocks, worst)
    }

    /// Every low-rank block of `S` and `A` (ω = 1 rad/s, deep water) against its dense
    /// entries: relative Frobenius error ≤ 10 ε. ACA's test estimates the error (it is not a
    /// bound), hence the margin; measured 0.7 ε (flap), 1.7 ε (barge). On the thin flap of
    /// the whole-mesh benchmark (18 m wide, 1.8 m thick, 9 m draught; 896 panels and its
    /// lid) the blocks were up to 77 % off before the sampled check; the 632-panel box
    /// barge of tests/compressed.rs is the second case.
    #[test]
    fn every_compressed_block_meets_its_tolerance() {
        let eps = AcaOptions::default().aca_tolerance;
        let plate = thin_plate(18.0, 1.8, 9.0, 28, 14).unwrap();
        let plate_lid = lid_from_waterline(&plate, 2).unwrap();
        let barge = rectangular_box(4.0, 2.0, 1.0, 20, 10, 6).unwrap();
        let barge_lid = lid_from_waterline(&barge, 4).unwrap();
        for (name, geo, kw) in [
            ("flap", geometry(plate, plate_lid), 1.0 / 9.81),
            ("barge", geometry(barge, barge_lid), 1.0 / 9.81),
        ] {
            let (blocks, worst) = worst_block_error(&geo, kw);
            println!(
                "{name}: {blocks} low-rank blocks, largest relative error {:.2} ε",
                worst / eps
            );
            assert!(blocks >= 10, "{name}: {blocks} low-rank blocks");
            assert!(
                worst <= 10.0 * eps,
                "{name}: largest block error {:.2e}",
                worst
            );
        }
    }
}
