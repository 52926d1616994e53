//! One-body cases: what `wec freq` and `wec time` describe with flags — one floating body
//! (the analytic hemisphere or one mode of the first body of a data file) with one PTO to
//! the ground — built as a [`Case`] like a case file, and the one-body frequency-domain
//! quantities of `wec freq` (MODEL.md §2: P, P_max (3.37), capture width, L_max = 1/k (3.42),
//! the resonant radius of Exercise 3.1 and the extra mass of Exercise 3.2).

use std::collections::BTreeMap;
use std::sync::Arc;

use nalgebra::DMatrix;
use serde::Serialize;
use wec_freq::multibody::{AssemblyBuilder, BodyMass, BodySpec, MultiBody};
use wec_freq::{capture_width, max_capture_width_heave, resonant_size, FreqError};
use wec_hydro::hemisphere::Hemisphere;
use wec_hydro::{HydroData, Hydrodynamics, Mode};
use wec_waves::SeaState;

use crate::error::CaseError;
use crate::model::{Case, Domain, HydroSource, PtoDef, PtoOptimize};
use crate::run::device;

type Result<T> = std::result::Result<T, CaseError>;

/// The name of the body of a one-body case.
pub const BODY: &str = "body";
/// The name of the PTO of a one-body case.
pub const PTO: &str = "pto";

/// One floating body.
#[derive(Clone)]
pub struct OneBody {
    source: HydroSource,
    hemisphere: Option<Hemisphere>,
    mode: Mode,
}

impl OneBody {
    /// The analytic heaving hemisphere of radius `radius` [m] in water of density `density`
    /// [kg/m³], g = 9.81 m/s² (fields `radius`, `density` in errors).
    pub fn hemisphere(radius: f64, density: f64) -> Result<Self> {
        wec_waves::range::positive("density", density)?;
        wec_waves::range::positive("radius", radius)?;
        let h = Hemisphere::new(radius, density, wec_waves::GRAVITY)?;
        Ok(OneBody {
            source: HydroSource::Model(Arc::new(h.clone())),
            hemisphere: Some(h),
            mode: Mode::Heave,
        })
    }

    /// Mode `mode` of the first body of `data` (the other DOFs are dropped).
    pub fn data(data: &HydroData, mode: Mode) -> Result<Self> {
        let one = data.select_dofs(|dof| dof.body == 0 && dof.mode == mode);
        if one.n() != 1 {
            return Err(CaseError::Invalid(format!(
                "the data have no {mode} DOF of the first body"
            )));
        }
        Ok(OneBody {
            source: HydroSource::Data(Box::new(one)),
            hemisphere: None,
            mode,
        })
    }

    /// The hemisphere, if the body is the hemisphere.
    pub fn as_hemisphere(&self) -> Option<&Hemisphere> {
        self.hemisphere.as_ref()
    }

    /// The hemisphere radius [m], if the body is the hemisphere.
    pub fn radius(&self) -> Option<f64> {
        self.hemisphere.as_ref().map(|h| h.radius())
    }

    /// The model.
    pub fn hydro(&self) -> &dyn Hydrodynamics {
        self.source.hydro()
    }

    /// Provenance (`kind`, `radius`/`source`, `density`, `dofs`).
    pub fn describe(&self) -> serde_json::Value {
        match (&self.hemisphere, &self.source) {
            (Some(h), _) => {
                serde_json::json!({"kind": "hemisphere", "radius": h.radius(), "density": h.density()})
            }
            (None, HydroSource::Data(d)) => {
                serde_json::json!({"kind": "data", "source": d.source, "density": d.density, "dofs": d.n()})
            }
            (None, HydroSource::Model(m)) => {
                serde_json::json!({"kind": "model", "density": m.density(), "dofs": m.n_dofs()})
            }
        }
    }

    /// The case: this body, one PTO `pto` to the ground on its mode with damping `damping`
    /// [N s/m] and stiffness `stiffness` [N/m] (or chosen by `optimize`), the waves and the
    /// analysis.
    pub fn case(
        &self,
        pto: PtoDef,
        damping: f64,
        stiffness: f64,
        sea: SeaState,
        domain: Domain,
    ) -> Result<Case> {
        let mut b = AssemblyBuilder::new();
        let k = match &self.source {
            HydroSource::Model(m) => b.source(m.clone()),
            HydroSource::Data(d) => b.data_source((**d).clone()),
        };
        b.body(BodySpec {
            name: BODY.into(),
            source: k,
            source_body: 0,
            modes: vec![self.mode],
            mass: BodyMass::FromHydro,
            hydrostatic_stiffness: None,
        });
        b.coupling(true);
        let mut system = MultiBody::new(b.build()?);
        let lp = system
            .assembly
            .ground_pto(PTO, BODY, self.mode, damping, stiffness)?;
        system.ptos.push(lp);
        system.heading = sea.heading();
        let mut sources = BTreeMap::new();
        sources.insert(BODY.to_string(), self.describe().to_string());
        let case = Case {
            path: None,
            title: None,
            system,
            ptos: vec![pto],
            extra_mass: None,
            drag: Vec::new(),
            sea,
            domain,
            coupling: true,
            sources,
            control: None,
            meshes: BTreeMap::new(),
        };
        case.check()?;
        Ok(case)
    }
}

/// The hemisphere radius [m] that resonates in heave at `omega` [rad/s] with PTO stiffness
/// `stiffness` [N/m] (Exercise 3.1), searched in [1 mm, 10 km].
pub fn resonant_radius(omega: f64, stiffness: f64, density: f64) -> Result<f64> {
    let (r, _) = resonant_size(
        |r| {
            Hemisphere::new(r, density, wec_waves::GRAVITY)
                .map_err(|e| FreqError::Invalid(e.to_string()))
        },
        omega,
        stiffness,
        1e-3,
        1e4,
    )?;
    Ok(r)
}

/// The one-body choices of `wec freq --optimize`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum OneBodyOptimize {
    /// A PTO optimisation of the case ([`PtoOptimize`]).
    Pto(PtoOptimize),
    /// The extra rigid mass m1 + A1 and C (Exercise 3.2), regular waves.
    ExtraMassDamping,
}

/// Set the extra rigid mass on the body's DOF [kg] (Exercise 3.2).
pub fn set_extra_mass(case: &mut Case, mass: f64) -> Result<()> {
    let mass = wec_waves::range::non_negative("extra mass", mass)?;
    let n = case.system.assembly.n_dofs();
    let mut m = DMatrix::zeros(n, n);
    m[(0, 0)] = mass;
    case.extra_mass = Some(m);
    Ok(())
}

/// Give the case optimal control of its PTO (`wec freq --control optimal`): the settings are
/// validated ([`wec_freq::control::ControlOptions::validate`]) and the case checked again
/// (a controlled PTO has no damping, stiffness or `optimize` of its own).
pub fn set_control(case: &mut Case, spec: crate::model::ControlSpec) -> Result<()> {
    spec.options.validate()?;
    case.control = Some(spec);
    case.check()
}

/// Choose the extra mass and the damping that maximise the power in the case's regular wave
/// (Exercise 3.2), added to any extra mass already set.
pub fn optimise_extra_mass(case: &mut Case) -> Result<()> {
    let SeaState::Regular { omega, .. } = case.sea else {
        return Err(CaseError::Invalid(
            "the extra-mass optimisation needs a regular wave".into(),
        ));
    };
    let (m, c) = device(case).optimal_extra_mass(omega, 0, 0)?;
    let base = case.extra_mass.as_ref().map_or(0.0, |x| x[(0, 0)]);
    set_extra_mass(case, base + m)?;
    case.system.ptos[0].damping = c;
    Ok(())
}

/// The one-body frequency-domain results of a regular wave (MODEL.md §2).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct OneBodyRegular {
    /// ω [rad/s].
    pub omega: f64,
    /// A_w [m].
    pub amplitude: f64,
    /// PTO damping C [N s/m].
    pub damping: f64,
    /// PTO stiffness K [N/m].
    pub stiffness: f64,
    /// Extra mass [kg].
    pub extra_mass: f64,
    /// |X| [m].
    pub displacement_amplitude: f64,
    /// Mean power P [W] (3.30).
    pub power: f64,
    /// P_max [W] (3.37), if B is not singular.
    pub power_max: Option<f64>,
    /// Capture width P/J [m].
    pub capture_width: f64,
    /// L_max = 1/k [m] (3.42).
    pub max_capture_width: f64,
    /// J [W/m].
    pub wave_power_per_metre: f64,
}

/// The regular-wave one-body results of a frequency-domain one-body case.
pub fn regular(case: &Case) -> Result<OneBodyRegular> {
    let SeaState::Regular {
        omega, amplitude, ..
    } = case.sea
    else {
        return Err(CaseError::Invalid("needs a regular wave".into()));
    };
    let dev = device(case);
    dev.validate()?;
    let r = dev.respond(omega, amplitude)?;
    let hydro: &dyn Hydrodynamics = &case.system.assembly;
    Ok(OneBodyRegular {
        omega,
        amplitude,
        damping: dev.ptos[0].damping,
        stiffness: dev.ptos[0].stiffness,
        extra_mass: dev.extra_mass[(0, 0)],
        displacement_amplitude: r.displacement[0].norm(),
        power: r.power,
        power_max: dev.power_max(omega, amplitude)?,
        capture_width: capture_width(hydro, r.power, omega, amplitude),
        max_capture_width: max_capture_width_heave(hydro, omega),
        wave_power_per_metre: crate::run::wave_power(case),
    })
}
