//! Physical sanity of hydrodynamic data where it enters a model: one check, shared by
//! every command and the case file (issue 11).
//!
//! [`HydroData::validated`] checks the structure (sizes, ascending frequencies, finite A and
//! B). [`check_model`] checks that the data describe a floating body the equations of motion
//! (MODEL.md §2, (3.17), Cummins (3.46)) can use, with numbers in every message:
//!
//! * every number finite (excitation, hydrostatic stiffness, mass, A(0), A(∞));
//! * the rigid-body mass matrix over the active DOFs symmetric (to 1e−6 of its diagonal) and
//!   positive definite (a Cholesky factorisation succeeds; a zero or negative mass fails);
//! * radiation damping `B_jj(ω) ≥ −ε·max |B_kk|` with ε = [`DAMPING_NOISE`] on every
//!   diagonal, the maximum over all frequencies and the DOFs `k` of the same kind
//!   (translations or rotations; a DOF without damping, e.g. a cylinder's yaw, holds only
//!   round-off): negative damping beyond print precision or BEM noise creates energy; refused
//!   when it holds at [`NEGATIVE_DAMPING_SHARE`] (90 %) of the frequencies or more (a sign
//!   error), a warning otherwise;
//! * hydrostatic heave stiffness of each body with an active heave DOF `K_33 ≥ 0` (negative:
//!   the body is statically unstable, refused); `K_33 = 0` is returned as a warning (a
//!   missing water-plane: a fully submerged body, or a damaged file);
//! * displaced volumes, where given, finite and > 0;
//! * centres of buoyancy and gravity, where given, above the sea bed `z > −h`.
//!
//! [`check_coverage`] checks that a frequency grid covers the frequencies a sea state needs;
//! [`check_total_stiffness`] refuses time-domain settings with a negative total stiffness.

use nalgebra::DMatrix;

use crate::data::HydroData;
use crate::dof::Mode;
use crate::error::HydroError;
use crate::model::Hydrodynamics;
use wec_waves::Depth;

/// Relative tolerance on negative diagonal damping: `B_jj ≥ −DAMPING_NOISE · max |B_kk|`:
/// the import checks' threshold ([`crate::import::NEGATIVE_DAMPING_REFUSE`], 1 %: beyond any
/// print precision or BEM noise, far below a sign error), so that both apply one policy.
pub const DAMPING_NOISE: f64 = crate::import::NEGATIVE_DAMPING_REFUSE;

/// `"body mode"` of DOF `i`, for messages.
fn dof_name(data: &HydroData, i: usize) -> String {
    let d = data.dofs[i];
    let body = data
        .bodies
        .get(d.body)
        .map(|b| b.name.as_str())
        .unwrap_or("?");
    format!("{body} {}", d.mode.name())
}

/// Negative damping beyond noise at this share of the frequencies of one DOF or more is
/// refused where data enter: the sign convention is wrong or the file damaged, and no option
/// overrides it. Fewer are warnings here; the finer policy of the import checks
/// ([`crate::import::NEGATIVE_DAMPING_SHARE`], 10 %, overridable by `--force`) applies on
/// top in `wec_hydro::formats::read`. (Real BEM data can hold long negative stretches on a DOF
/// of negligible damping: Capytaine's RM3 spar in surge, 55 % of its frequencies.)
pub const NEGATIVE_DAMPING_SHARE: f64 = 0.9;

/// Check `data` by all the rules of the module doc ([`check_data`] and [`check_mass`]).
/// Returns warnings (with numbers) when usable, else an [`HydroError::Invalid`] naming the
/// quantity, the DOF, the value and the rule.
pub fn check_model(data: &HydroData) -> Result<Vec<String>, HydroError> {
    let w = check_data(data)?;
    check_mass(data)?;
    Ok(w)
}

/// The mass rule of the module doc alone: the rigid-body mass matrix over the active DOFs
/// symmetric and positive definite. (A case file may replace the file's mass; it checks its
/// own.)
pub fn check_mass(data: &HydroData) -> Result<(), HydroError> {
    let label = |i: usize| dof_name(data, i);
    mass_matrix(&data.mass, &label)
}

/// Every rule of the module doc except the mass ([`check_mass`]).
pub fn check_data(data: &HydroData) -> Result<Vec<String>, HydroError> {
    let mut warnings = Vec::new();
    let n = data.n();
    let label = |i: usize| dof_name(data, i);
    let bad = |m: String| Err(HydroError::Invalid(m));

    // Finite everywhere.
    for (what, m) in [
        ("hydrostatic stiffness", Some(&data.hydrostatic_stiffness)),
        ("mass", Some(&data.mass)),
        ("A(0)", data.added_mass_zero.as_ref()),
        ("A(∞)", data.added_mass_infinite.as_ref()),
    ] {
        if let Some(m) = m {
            if let Some(k) = m.iter().position(|x| !x.is_finite()) {
                return bad(format!(
                    "{what}[{}][{}] = {} is not finite",
                    k % n.max(1),
                    k / n.max(1),
                    m[k]
                ));
            }
        }
    }
    for (h, per_w) in data.excitation.iter().enumerate() {
        for (k, v) in per_w.iter().enumerate() {
            if let Some(i) = v
                .iter()
                .position(|c| !(c.re.is_finite() && c.im.is_finite()))
            {
                return bad(format!(
                    "excitation of {} at ω = {} rad/s, heading {} is not finite",
                    label(i),
                    data.omega[k],
                    h
                ));
            }
        }
    }

    // Damping: no negative diagonal beyond noise (isolated spikes, as BEM codes without
    // irregular-frequency removal show, are warnings).
    // The scale of "noise" is the largest damping of the DOF's kind (translation or
    // rotation) over all bodies: a DOF without damping (a cylinder's yaw, 1e-22 of its heave)
    // holds round-off of either sign.
    let dof_peak = |i: usize| {
        data.radiation_damping
            .iter()
            .map(|b| b[(i, i)].abs())
            .fold(0.0, f64::max)
    };
    let kind_peak = |rot: bool| {
        (0..n)
            .filter(|&i| data.dofs[i].mode.is_rotation() == rot)
            .map(dof_peak)
            .fold(0.0, f64::max)
    };
    let (peak_translation, peak_rotation) = (kind_peak(false), kind_peak(true));
    for i in 0..n {
        let peak = if data.dofs[i].mode.is_rotation() {
            peak_rotation
        } else {
            peak_translation
        };
        let negative: Vec<(usize, f64)> = data
            .radiation_damping
            .iter()
            .enumerate()
            .map(|(k, b)| (k, b[(i, i)]))
            .filter(|&(_, b)| b < -DAMPING_NOISE * peak || (peak == 0.0 && b < 0.0))
            .collect();
        let Some(&(k, b)) = negative.first() else {
            continue;
        };
        let nw = data.omega.len();
        let share = negative.len() as f64 / nw as f64;
        let what = format!(
            "radiation damping of {} is {b:.6e} at ω = {} rad/s, below −{DAMPING_NOISE} × the \
             peak {peak:.6e} of its kind ({} of {nw} frequencies)",
            label(i),
            data.omega[k],
            negative.len()
        );
        if share >= NEGATIVE_DAMPING_SHARE {
            return bad(format!(
                "{what}: negative damping creates energy (wrong sign convention or a damaged \
                 file?)"
            ));
        }
        warnings.push(format!(
            "{what}: negative damping at part of the frequencies (irregular frequencies or BEM \
             noise?)"
        ));
    }

    // Heave stiffness per body.
    for i in 0..n {
        if data.dofs[i].mode != Mode::Heave {
            continue;
        }
        let k = data.hydrostatic_stiffness[(i, i)];
        if k < 0.0 {
            return bad(format!(
                "hydrostatic heave stiffness of {} is {k:.6e} N/m < 0: the body is statically \
                 unstable",
                label(i)
            ));
        }
        if k == 0.0 {
            warnings.push(format!(
                "hydrostatic heave stiffness of {} is 0 N/m: a fully submerged body, or missing \
                 hydrostatics (truncated file?)",
                label(i)
            ));
        }
    }

    // Bodies: volume, centres above the sea bed.
    for b in &data.bodies {
        if let Some(v) = b.volume {
            if !(v.is_finite() && v > 0.0) {
                return bad(format!(
                    "displaced volume of body {} is {v} m³: expected a finite volume > 0",
                    b.name
                ));
            }
        }
        if let Depth::Finite(h) = data.depth {
            for (what, p) in [
                ("centre of buoyancy", b.centre_of_buoyancy),
                ("centre of gravity", b.centre_of_gravity),
            ] {
                if let Some(p) = p {
                    if p[2].is_nan() || p[2] <= -h {
                        return bad(format!(
                            "the {what} of body {} is at z = {} m, at or below the sea bed at \
                             z = −{h} m: the water depth is shallower than the body",
                            b.name, p[2]
                        ));
                    }
                }
            }
        }
    }
    Ok(warnings)
}

/// The mass matrix symmetric to 1e−6 of its diagonal and positive definite.
fn mass_matrix(m: &DMatrix<f64>, label: &dyn Fn(usize) -> String) -> Result<(), HydroError> {
    let n = m.nrows();
    for i in 0..n {
        if m[(i, i)].is_nan() || m[(i, i)] <= 0.0 {
            return Err(HydroError::Invalid(format!(
                "mass of {} is {} (kg or kg·m²): expected > 0",
                label(i),
                m[(i, i)]
            )));
        }
    }
    for i in 0..n {
        for j in 0..i {
            let scale = (m[(i, i)] * m[(j, j)]).sqrt();
            if (m[(i, j)] - m[(j, i)]).abs() > 1e-6 * scale {
                return Err(HydroError::Invalid(format!(
                    "mass matrix is not symmetric: M[{i}][{j}] = {} but M[{j}][{i}] = {}",
                    m[(i, j)],
                    m[(j, i)]
                )));
            }
        }
    }
    let sym = (m + m.transpose()) * 0.5;
    if sym.cholesky().is_none() {
        return Err(HydroError::Invalid(
            "mass matrix is not positive definite (a coupling term exceeds the inertia)".into(),
        ));
    }
    Ok(())
}

/// Check that a model's frequency range ([`Hydrodynamics::omega_range`]) covers
/// `[omega_lo, omega_hi]` [rad/s], the band a sea state needs (a regular wave: `omega_lo =
/// omega_hi = ω`); `what` names the sea state. Interpolation inside a table is fine;
/// extrapolation beyond it is refused.
pub fn check_coverage(
    model: &dyn Hydrodynamics,
    omega_lo: f64,
    omega_hi: f64,
    what: &str,
) -> Result<(), HydroError> {
    let (lo, hi) = model.omega_range();
    let tol = 1e-9 * hi.min(1e300);
    if omega_lo < lo - tol || omega_hi > hi + tol {
        let range = if omega_lo == omega_hi {
            format!(
                "ω = {omega_lo} rad/s (T = {} s)",
                std::f64::consts::TAU / omega_lo
            )
        } else {
            format!("ω = {omega_lo}–{omega_hi} rad/s")
        };
        return Err(HydroError::Invalid(format!(
            "{what} needs {range}, outside the hydrodynamic data's frequencies {lo}–{hi} rad/s \
             (T = {}–{} s)",
            std::f64::consts::TAU / hi,
            std::f64::consts::TAU / lo
        )));
    }
    Ok(())
}

/// Refuse a time-domain set-up whose total restoring stiffness makes the equilibrium
/// unstable: for each DOF `i`, `K_hydro,ii + K_extra,i < 0` (hydrostatic (3.9) plus PTO and
/// mooring springs, MODEL.md (3.46)) lets the displacement grow without bound in the time
/// domain (the frequency domain's steady state still exists and is not refused there).
/// `k_extra[i]` is the added stiffness on DOF `i` [N/m or N·m/rad]; `labels[i]` names it.
pub fn check_total_stiffness(
    hydrostatic: &DMatrix<f64>,
    k_extra: &[f64],
    labels: &[String],
) -> Result<(), HydroError> {
    for (i, &k) in k_extra.iter().enumerate() {
        let kh = hydrostatic[(i, i)];
        let total = kh + k;
        if total < 0.0 {
            return Err(HydroError::Invalid(format!(
                "total stiffness of {} is {kh:.4e} (hydrostatic) + {k:.4e} (PTO/mooring) = \
                 {total:.4e} < 0: the equilibrium is unstable (a negative stiffness) and a \
                 time-domain run grows without bound; use a total stiffness >= 0",
                labels.get(i).map(String::as_str).unwrap_or("DOF")
            )));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::io::sample_hydrodynamics;
    use crate::Hemisphere;

    fn hemisphere() -> HydroData {
        let h = Hemisphere::new(5.0, 1025.0, 9.81).unwrap();
        let omega: Vec<f64> = (1..=40).map(|k| 0.1 * k as f64).collect();
        sample_hydrodynamics(&h, &omega, &[0.0]).unwrap()
    }

    #[test]
    fn the_hemisphere_passes() {
        let d = hemisphere();
        assert_eq!(check_model(&d).unwrap(), Vec::<String>::new());
        check_coverage(&d, 0.5, 3.0, "the sea state").unwrap();
    }

    #[test]
    fn each_rule_refuses_with_numbers() {
        let msg = |d: &HydroData| check_model(d).unwrap_err().to_string();
        let mut d = hemisphere();
        d.mass[(0, 0)] = 0.0;
        assert!(msg(&d).contains("heave is 0 (kg"), "{}", msg(&d));
        let mut d = hemisphere();
        d.mass[(0, 0)] = -1.0;
        assert!(msg(&d).contains("expected > 0"));
        let mut d = hemisphere();
        for b in &mut d.radiation_damping {
            b[(0, 0)] *= -1.0;
        }
        assert!(
            msg(&d).contains("negative damping creates energy"),
            "{}",
            msg(&d)
        );
        let mut d = hemisphere();
        d.radiation_damping[3][(0, 0)] *= -1.0;
        let w = check_model(&d).unwrap();
        assert!(w[0].contains("1 of 40 frequencies"), "{w:?}");
        // Noise is accepted: −1e−4 of the peak.
        let mut d = hemisphere();
        let peak = d
            .radiation_damping
            .iter()
            .map(|b| b[(0, 0)])
            .fold(0.0, f64::max);
        d.radiation_damping[0][(0, 0)] = -1e-4 * peak;
        assert!(check_model(&d).is_ok());
        let mut d = hemisphere();
        d.hydrostatic_stiffness[(0, 0)] = -1.0;
        assert!(msg(&d).contains("statically unstable"));
        let mut d = hemisphere();
        d.hydrostatic_stiffness[(0, 0)] = 0.0;
        let w = check_model(&d).unwrap();
        assert!(
            w[0].contains("heave stiffness") && w[0].contains("is 0 N/m"),
            "{w:?}"
        );
        let mut d = hemisphere();
        d.excitation[0][2][0].re = f64::NAN;
        assert!(msg(&d).contains("is not finite"));
        let mut d = hemisphere();
        d.bodies[0].volume = Some(-3.0);
        assert!(msg(&d).contains("displaced volume"));
        let mut d = hemisphere();
        d.depth = Depth::Finite(1.0);
        d.bodies[0].centre_of_buoyancy = Some([0.0, 0.0, -2.0]);
        assert!(msg(&d).contains("shallower than the body"), "{}", msg(&d));
        let d = hemisphere();
        let e = check_total_stiffness(&d.hydrostatic_stiffness, &[-1e6], &["heave".into()])
            .unwrap_err()
            .to_string();
        assert!(e.contains("< 0: the equilibrium is unstable"), "{e}");
        assert!(
            check_total_stiffness(&d.hydrostatic_stiffness, &[-1e5], &["heave".into()]).is_ok()
        );
        let e = check_coverage(&d, std::f64::consts::TAU / 100.0, 1.0, "the sea state")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("outside the hydrodynamic data's frequencies"),
            "{e}"
        );
    }
}
