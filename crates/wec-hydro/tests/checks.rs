//! Haskind, Kramers–Kronig, reciprocity and passivity checks (MODEL.md §2, §6).

use std::f64::consts::PI;

use nalgebra::{DMatrix, DVector};
use num_complex::Complex64;
use wec_hydro::checks::{
    damping_positivity_check, haskind_check, haskind_damping_from_excitation,
    haskind_damping_from_headings, haskind_excitation_from_damping, kramers_kronig_added_mass,
    kramers_kronig_damping, symmetry_check, HeadingCoverage, KramersKronigOptions,
};
use wec_hydro::{BodyInfo, Depth, Dof, Hemisphere, HydroData, HydroError, Hydrodynamics, Mode};

const RHO: f64 = 1025.0;
const G: f64 = 9.81;

fn hemisphere() -> Hemisphere {
    Hemisphere::new(5.0, RHO, G).unwrap()
}

/// Frequencies with ka log-spaced over [0.05, 10], plus every table node inside.
fn hemisphere_omegas(h: &Hemisphere, n: usize) -> Vec<f64> {
    let mut ka: Vec<f64> = (0..n)
        .map(|i| 0.05 * 200f64.powf(i as f64 / (n - 1) as f64))
        .collect();
    ka.extend(
        wec_hydro::hemisphere::TABLE_KA
            .iter()
            .filter(|&&k| k >= 0.05),
    );
    ka.sort_by(f64::total_cmp);
    ka.dedup_by(|a, b| (*a - *b).abs() < 1e-12);
    ka.into_iter().map(|k| h.omega_from_ka(k)).collect()
}

// ----------------------------------------------------------------------------- Haskind

#[test]
fn haskind_excitation_of_the_hemisphere_satisfies_3_40_to_round_off() {
    let h = hemisphere();
    let om = hemisphere_omegas(&h, 50);
    for &w in &om {
        let e = h.excitation(w, 0.0)[0].norm();
        let b = haskind_damping_from_excitation(w, e, RHO, G, Depth::Infinite).unwrap();
        let bm = h.radiation_damping(w)[(0, 0)];
        assert!((b / bm - 1.0).abs() < 1e-13, "ω = {w}: {b} vs {bm}");
        let e2 = haskind_excitation_from_damping(w, bm, RHO, G, Depth::Infinite).unwrap();
        assert!((e2 / e - 1.0).abs() < 1e-13);
    }
    let axi = haskind_check(&h, &om, &HeadingCoverage::Axisymmetric { heading: 0.4 }).unwrap();
    println!("Haskind residual (axisymmetric): {:.2e}", axi.worst);
    assert!(axi.worst < 1e-13);
    assert_eq!(axi.dof, vec![Dof::heave()]);
    // The general heading integral (3.39) of a heading-independent |Γ| gives the same.
    let circle: Vec<f64> = (0..7).map(|i| 2.0 * PI * i as f64 / 7.0).collect();
    let full = haskind_check(&h, &om, &HeadingCoverage::FullCircle(circle)).unwrap();
    println!("Haskind residual (7 headings): {:.2e}", full.worst);
    assert!(full.worst < 1e-13);
}

#[test]
fn haskind_finite_depth_tends_to_deep_water_and_round_trips() {
    let w = 0.9;
    let e = 2.0e5;
    let deep = haskind_damping_from_excitation(w, e, RHO, G, Depth::Infinite).unwrap();
    // Deep-water closed form ω³|Γ|²/(2ρg³).
    assert!((deep / (w.powi(3) * e * e / (2.0 * RHO * G.powi(3))) - 1.0).abs() < 1e-14);
    // kh ≈ 0.0826·1000 = 82: tanh = 1 and D = 1 in double precision.
    let h1000 = haskind_damping_from_excitation(w, e, RHO, G, Depth::Finite(1000.0)).unwrap();
    assert!((h1000 / deep - 1.0).abs() < 1e-12);
    // Finite depth: B = ωk|Γ|²/(2ρg²D) with k, D from wec-waves.
    let depth = Depth::Finite(12.0);
    let k = wec_waves::dispersion::wavenumber(w, depth, G);
    let d = wec_waves::dispersion::depth_factor(k, depth);
    let b = haskind_damping_from_excitation(w, e, RHO, G, depth).unwrap();
    assert!((b / (w * k * e * e / (2.0 * RHO * G * G * d)) - 1.0).abs() < 1e-14);
    assert!((b / deep - 1.0).abs() > 1e-3, "12 m is not deep at ω = 0.9");
    let e2 = haskind_excitation_from_damping(w, b, RHO, G, depth).unwrap();
    assert!((e2 / e - 1.0).abs() < 1e-14);
    // Heading form with a constant |Γ| equals the axisymmetric one.
    let hs: Vec<f64> = (0..5).map(|i| 2.0 * PI * i as f64 / 5.0).collect();
    let bh = haskind_damping_from_headings(w, &hs, &[e; 5], RHO, G, depth).unwrap();
    assert!((bh / b - 1.0).abs() < 1e-14);
}

#[test]
fn haskind_errors_name_the_argument() {
    let cases: [(Result<f64, HydroError>, &str); 5] = [
        (
            haskind_damping_from_excitation(0.0, 1.0, RHO, G, Depth::Infinite),
            "omega",
        ),
        (
            haskind_damping_from_excitation(1.0, -1.0, RHO, G, Depth::Infinite),
            "excitation_abs",
        ),
        (
            haskind_damping_from_excitation(1.0, 1.0, f64::NAN, G, Depth::Infinite),
            "density",
        ),
        (
            haskind_excitation_from_damping(1.0, 1.0, RHO, G, Depth::Finite(-3.0)),
            "depth",
        ),
        (
            haskind_excitation_from_damping(1.0, -2.0, RHO, G, Depth::Infinite),
            "damping",
        ),
    ];
    for (r, field) in cases {
        match r {
            Err(HydroError::OutOfRange { field: f, .. }) => assert_eq!(f, field),
            other => panic!("expected an error naming {field}, got {other:?}"),
        }
    }
}

/// A synthetic axisymmetric body in finite depth with surge, heave and pitch whose
/// excitation follows the axisymmetric heading laws and whose damping is Haskind-exact.
struct Axisym {
    dofs: Vec<Dof>,
    bodies: Vec<BodyInfo>,
    depth: Depth,
}

impl Axisym {
    fn new() -> Self {
        Axisym {
            dofs: vec![
                Dof::new(0, Mode::Surge),
                Dof::new(0, Mode::Heave),
                Dof::new(0, Mode::Pitch),
            ],
            bodies: vec![BodyInfo::named("buoy")],
            depth: Depth::Finite(30.0),
        }
    }
    /// Moduli at heading 0 [N/m, N/m, N·m/m].
    fn gamma0(w: f64) -> [f64; 3] {
        [
            3e5 * w / (1.0 + w * w),
            8e5 / (1.0 + 0.3 * w.powi(4)),
            2e6 * w * w / (1.0 + w.powi(3)),
        ]
    }
    fn factor(&self, w: f64) -> f64 {
        let k = wec_waves::dispersion::wavenumber(w, self.depth, G);
        let d = wec_waves::dispersion::depth_factor(k, self.depth);
        w * k / (4.0 * PI * RHO * G * G * d)
    }
}

impl Hydrodynamics for Axisym {
    fn dofs(&self) -> &[Dof] {
        &self.dofs
    }
    fn bodies(&self) -> &[BodyInfo] {
        &self.bodies
    }
    fn density(&self) -> f64 {
        RHO
    }
    fn gravity(&self) -> f64 {
        G
    }
    fn depth(&self) -> Depth {
        self.depth
    }
    fn omega_range(&self) -> (f64, f64) {
        (0.0, f64::INFINITY)
    }
    fn added_mass(&self, _w: f64) -> DMatrix<f64> {
        DMatrix::identity(3, 3)
    }
    fn radiation_damping(&self, w: f64) -> DMatrix<f64> {
        // ∫|Γ0 cos β|² = π|Γ0|² (surge, pitch), ∫|Γ0|² = 2π|Γ0|² (heave).
        let g = Self::gamma0(w);
        let f = self.factor(w);
        DMatrix::from_diagonal(&DVector::from_vec(vec![
            f * PI * g[0] * g[0],
            f * 2.0 * PI * g[1] * g[1],
            f * PI * g[2] * g[2],
        ]))
    }
    fn added_mass_infinite(&self) -> Option<DMatrix<f64>> {
        None
    }
    fn excitation(&self, w: f64, beta: f64) -> DVector<Complex64> {
        let g = Self::gamma0(w);
        let ph = Complex64::from_polar(1.0, 0.3 * w);
        DVector::from_vec(vec![
            ph * g[0] * beta.cos(),
            Complex64::new(g[1], 0.0),
            ph * Complex64::i() * g[2] * beta.cos(),
        ])
    }
    fn hydrostatic_stiffness(&self) -> DMatrix<f64> {
        DMatrix::identity(3, 3)
    }
    fn mass(&self) -> DMatrix<f64> {
        DMatrix::identity(3, 3)
    }
}

#[test]
fn haskind_heading_integral_for_surge_heave_pitch_in_finite_depth() {
    let m = Axisym::new();
    let om: Vec<f64> = (1..=30).map(|i| 0.1 * i as f64).collect();
    // Full circle: |Γ|² ∝ cos²β is a trigonometric polynomial of degree 2, integrated
    // exactly by the periodic trapezoid on ≥ 3 equally spaced headings.
    let circle: Vec<f64> = (0..8).map(|i| -PI + PI * i as f64 / 4.0).collect();
    let r = haskind_check(&m, &om, &HeadingCoverage::FullCircle(circle)).unwrap();
    assert_eq!(r.dof.len(), 3);
    assert!(r.worst < 1e-13, "full circle {}", r.worst);
    // Mirrored half circle [0, π].
    let half: Vec<f64> = (0..=4).map(|i| PI * i as f64 / 4.0).collect();
    let r = haskind_check(&m, &om, &HeadingCoverage::MirrorXz(half)).unwrap();
    assert!(r.worst < 1e-13, "mirrored {}", r.worst);
    // One heading with the axisymmetric cos law.
    let r = haskind_check(&m, &om, &HeadingCoverage::Axisymmetric { heading: 0.7 }).unwrap();
    assert!(r.worst < 1e-13, "axisymmetric {}", r.worst);
    // At β₀ = π/2 surge and pitch are not determinable: skipped.
    let r = haskind_check(
        &m,
        &om,
        &HeadingCoverage::Axisymmetric { heading: PI / 2.0 },
    )
    .unwrap();
    assert_eq!(r.dof, vec![Dof::new(0, Mode::Heave)]);
    // A 10 % error in one damping value is reported as such.
    let data = HydroData::sample(&m, &om, &[0.0]).unwrap();
    let mut bad = data.clone();
    bad.radiation_damping[12][(1, 1)] *= 1.1;
    let r = haskind_check(&bad, &om, &HeadingCoverage::from_data(&bad)).unwrap();
    // residual = (B_H − 1.1 B) / scale with scale the larger of the peaks of both curves.
    let peak = data
        .radiation_damping
        .iter()
        .map(|b| b[(1, 1)])
        .fold(0.0, f64::max);
    let b12 = data.radiation_damping[12][(1, 1)];
    let expected = 0.1 * b12 / peak.max(1.1 * b12);
    assert!(
        (r.worst - expected).abs() < 1e-12,
        "{} vs {expected}",
        r.worst
    );
}

// ------------------------------------------------------------------------- Kramers–Kronig

#[test]
fn hemisphere_passes_kramers_kronig_within_one_percent() {
    let h = hemisphere();
    let om = hemisphere_omegas(&h, 80);
    let opts = KramersKronigOptions::default();
    let r = kramers_kronig_added_mass(&h, &om, &opts).unwrap();
    assert!(!r.infinite_estimated);
    let a0 = h.added_mass(0.0)[(0, 0)]; // A*(0) = 0.8310
    let worst_abs = (0..om.len())
        .map(|i| r.residual(i)[(0, 0)].abs())
        .fold(0.0, f64::max);
    println!(
        "KK A from B, ka in [0.05, 10]: worst {:.3e} of A(0), {:.3e} of max A, {:.3e} of range",
        worst_abs / a0,
        r.worst_relative_to_max,
        r.worst_relative_to_range
    );
    assert!(worst_abs / a0 < 0.01);
    assert!(r.worst_relative_to_range < 0.01);
    // Companion relation: B from A.
    let rb = kramers_kronig_damping(&h, &om, &opts).unwrap();
    println!(
        "KK B from A: worst {:.3e} of max B, {:.3e} of range",
        rb.worst_relative_to_max, rb.worst_relative_to_range
    );
    assert!(rb.worst_relative_to_max < 0.01);
    assert!(rb.worst_relative_to_range < 0.01);
    // The quadrature is converged far below the residual (the residual is the table's).
    let fine = KramersKronigOptions {
        gauss_points: 12,
        panels_per_decade: 96,
        breakpoints: vec![],
    };
    let rf = kramers_kronig_added_mass(&h, &om, &fine).unwrap();
    let dq = (0..om.len())
        .map(|i| (rf.reconstructed[i][(0, 0)] - r.reconstructed[i][(0, 0)]).abs() / a0)
        .fold(0.0, f64::max);
    println!("KK quadrature change under refinement: {dq:.2e} of A(0)");
    assert!(dq < 1e-6);
}

/// Causal test system: `K(ω) = B + iω(A − A∞) = Σ_k P_k c_k iω/(ω_k² − ω² + iγ_k ω)`, poles
/// in the upper half plane (causal for exp(+iωt)); P_k symmetric PSD.
struct Oscillators {
    dofs: Vec<Dof>,
    bodies: Vec<BodyInfo>,
    terms: Vec<(DMatrix<f64>, f64, f64, f64)>,
    ainf: DMatrix<f64>,
}

impl Oscillators {
    fn new() -> Self {
        let p1 = DMatrix::from_row_slice(2, 2, &[1.0, 0.4, 0.4, 0.5]);
        let p2 = DMatrix::from_row_slice(2, 2, &[0.3, -0.2, -0.2, 1.2]);
        Oscillators {
            dofs: vec![Dof::new(0, Mode::Heave), Dof::new(1, Mode::Heave)],
            bodies: vec![BodyInfo::named("a"), BodyInfo::named("b")],
            terms: vec![(p1, 2.0e5, 0.8, 0.6), (p2, 5.0e5, 1.7, 1.1)],
            ainf: DMatrix::from_row_slice(2, 2, &[3.0e5, 1.0e4, 1.0e4, 2.0e5]),
        }
    }
    fn k(&self, w: f64) -> (DMatrix<f64>, DMatrix<f64>) {
        let mut b = DMatrix::zeros(2, 2);
        let mut a = self.ainf.clone();
        for (p, c, w0, gam) in &self.terms {
            let d = (w0 * w0 - w * w).powi(2) + gam * gam * w * w;
            b += p * (c * gam * w * w / d);
            a += p * (c * (w0 * w0 - w * w) / d);
        }
        (a, b)
    }
}

impl Hydrodynamics for Oscillators {
    fn dofs(&self) -> &[Dof] {
        &self.dofs
    }
    fn bodies(&self) -> &[BodyInfo] {
        &self.bodies
    }
    fn density(&self) -> f64 {
        RHO
    }
    fn gravity(&self) -> f64 {
        G
    }
    fn depth(&self) -> Depth {
        Depth::Infinite
    }
    fn omega_range(&self) -> (f64, f64) {
        (0.0, f64::INFINITY)
    }
    fn added_mass(&self, w: f64) -> DMatrix<f64> {
        self.k(w).0
    }
    fn radiation_damping(&self, w: f64) -> DMatrix<f64> {
        self.k(w).1
    }
    fn added_mass_infinite(&self) -> Option<DMatrix<f64>> {
        Some(self.ainf.clone())
    }
    fn excitation(&self, _w: f64, _b: f64) -> DVector<Complex64> {
        DVector::zeros(2)
    }
    fn hydrostatic_stiffness(&self) -> DMatrix<f64> {
        DMatrix::identity(2, 2)
    }
    fn mass(&self) -> DMatrix<f64> {
        DMatrix::identity(2, 2)
    }
}

#[test]
fn kramers_kronig_is_exact_on_a_causal_analytic_system() {
    let m = Oscillators::new();
    let om: Vec<f64> = (1..=60).map(|i| 0.05 * i as f64).collect();
    let opts = KramersKronigOptions::default();
    let ra = kramers_kronig_added_mass(&m, &om, &opts).unwrap();
    let rb = kramers_kronig_damping(&m, &om, &opts).unwrap();
    println!(
        "oscillators: KK A {:.2e}, KK B {:.2e} (of max)",
        ra.worst_relative_to_max, rb.worst_relative_to_max
    );
    // Pure quadrature error of the PV scheme (smooth integrands, 8-point GL).
    assert!(ra.worst_relative_to_max < 1e-8);
    assert!(rb.worst_relative_to_max < 1e-8);
    // Targets exactly on a resonance and on panel breakpoints are fine too.
    let r = kramers_kronig_added_mass(&m, &[0.8, 1.7], &opts).unwrap();
    assert!(r.worst_relative_to_max < 1e-8);
}

#[test]
fn kramers_kronig_on_tabulated_data_with_tails_and_estimated_infinity() {
    let m = Oscillators::new();
    let om: Vec<f64> = (0..300).map(|i| 0.05 * (1.02f64).powi(i)).collect(); // to ≈ 19 rad/s
    let mut data = HydroData::sample(&m, &om, &[0.0]).unwrap();
    let opts = KramersKronigOptions {
        breakpoints: data.omega.clone(),
        ..Default::default()
    };
    let check: Vec<f64> = om
        .iter()
        .copied()
        .filter(|&w| (0.1..=8.0).contains(&w))
        .collect();
    let r = kramers_kronig_added_mass(&data, &check, &opts).unwrap();
    println!(
        "tabulated KK A: {:.2e} of max, {:.2e} of range",
        r.worst_relative_to_max, r.worst_relative_to_range
    );
    // PCHIP on a 2 % geometric grid (error ~1e-5) plus the tail models.
    assert!(r.worst_relative_to_max < 2e-3);
    data.added_mass_infinite = None;
    let r2 = kramers_kronig_added_mass(&data, &check, &opts).unwrap();
    assert!(r2.infinite_estimated);
    let da = (&r2.added_mass_infinite - &m.ainf).abs().max() / m.ainf.max();
    println!("estimated A(inf) error {da:.2e}");
    assert!(da < 2e-3);
    let rb = kramers_kronig_damping(&data, &check, &opts).unwrap();
    println!(
        "tabulated KK B (estimated A(inf)): {:.2e} of max",
        rb.worst_relative_to_max
    );
    assert!(rb.worst_relative_to_max < 2e-2);
    // A non-causal perturbation is detected: add a bump to A only.
    let mut bad = HydroData::sample(&m, &om, &[0.0]).unwrap();
    let bump = 0.05 * m.k(1.0).0[(0, 0)];
    for (a, &w) in bad.added_mass.iter_mut().zip(&om) {
        a[(0, 0)] += bump * (-(w - 1.0f64).powi(2) / 0.02).exp();
    }
    let rbad = kramers_kronig_added_mass(&bad, &check, &opts).unwrap();
    let amax = check
        .iter()
        .map(|&w| bad.added_mass(w)[(0, 0)].abs())
        .fold(0.0, f64::max);
    let expected = bump / amax;
    println!(
        "non-causal bump {expected:.3e} of max A: KK residual {:.3e}",
        rbad.worst_relative_to_max
    );
    assert!(expected > 10.0 * r.worst_relative_to_max);
    assert!((rbad.worst_relative_to_max - expected).abs() < 0.1 * expected);
    // Out-of-range targets are errors naming the index.
    match kramers_kronig_added_mass(&data, &[0.01], &opts) {
        Err(HydroError::OutOfRange { field, .. }) => assert_eq!(field, "omega[0]"),
        other => panic!("{other:?}"),
    }
}

// ------------------------------------------------------------------ symmetry, positivity

fn two_dof_table(a12: f64, a21: f64, b22: f64) -> HydroData {
    let om: Vec<f64> = (1..=10).map(|i| 0.2 * i as f64).collect();
    let mat = |v: [f64; 4]| DMatrix::from_row_slice(2, 2, &v);
    HydroData {
        bodies: vec![BodyInfo::named("float"), BodyInfo::named("spar")],
        dofs: vec![Dof::new(0, Mode::Heave), Dof::new(1, Mode::Heave)],
        added_mass: om.iter().map(|_| mat([4.0, a12, a21, 1.0])).collect(),
        radiation_damping: om
            .iter()
            .map(|&w| mat([2.0 * w, 0.1, 0.1, if w > 1.5 { b22 } else { 1.0 }]))
            .collect(),
        headings: vec![0.0],
        excitation: vec![om.iter().map(|_| DVector::zeros(2)).collect()],
        omega: om,
        added_mass_infinite: None,
        added_mass_zero: None,
        hydrostatic_stiffness: DMatrix::identity(2, 2),
        mass: DMatrix::identity(2, 2),
        density: RHO,
        gravity: G,
        depth: Depth::Infinite,
        source: "synthetic".into(),
    }
    .validated()
    .unwrap()
}

#[test]
fn symmetry_check_reports_the_relative_asymmetry() {
    let d = two_dof_table(0.5, 0.5, 1.0);
    let r = symmetry_check(&d, &d.omega).unwrap();
    assert_eq!(r.worst, 0.0);
    let d = two_dof_table(0.5, 0.7, 1.0);
    let r = symmetry_check(&d, &d.omega).unwrap();
    // |0.5 − 0.7| / √(4·1) = 0.1.
    assert!((r.worst_added_mass - 0.1).abs() < 1e-15);
    assert_eq!(r.worst_damping, 0.0);
    let at = r.at.unwrap();
    assert_eq!((at.row, at.col), (d.dofs[0], d.dofs[1]));
    let h = hemisphere();
    assert_eq!(symmetry_check(&h, &[1.0]).unwrap().worst, 0.0);
}

#[test]
fn positivity_check_finds_negative_damping() {
    let d = two_dof_table(0.5, 0.5, 1.0);
    let r = damping_positivity_check(&d, &d.omega, 0.0).unwrap();
    assert!(r.violations.is_empty());
    assert!(r.min_diagonal_relative > 0.0 && r.min_eigenvalue_relative > 0.0);
    let d = two_dof_table(0.5, 0.5, -0.2);
    let r = damping_positivity_check(&d, &d.omega, 1e-9).unwrap();
    // ω = 1.6, 1.8, 2.0: three frequencies with B22 = −0.2, peak |B22| = 1.
    assert_eq!(r.violations.len(), 3);
    assert!(r
        .violations
        .iter()
        .all(|v| v.dof == d.dofs[1] && v.value == -0.2));
    assert!((r.min_diagonal_relative + 0.2).abs() < 1e-15);
    assert!(r.min_eigenvalue_relative < 0.0);
    // A tolerance above 20 % accepts it; a negative tolerance is an error.
    assert!(damping_positivity_check(&d, &d.omega, 0.25)
        .unwrap()
        .violations
        .is_empty());
    assert!(matches!(
        damping_positivity_check(&d, &d.omega, -1.0),
        Err(HydroError::OutOfRange { .. })
    ));
    let h = hemisphere();
    let om = hemisphere_omegas(&h, 40);
    let r = damping_positivity_check(&h, &om, 0.0).unwrap();
    assert!(r.violations.is_empty() && r.min_diagonal_relative > 0.0);
}
