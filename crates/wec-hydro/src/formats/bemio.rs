//! WEC-Sim BEMIO `.h5` files: reader and writer (MODEL.md §0, §2, §5–6).
//!
//! BEMIO (WEC-Sim's `writeBEMIOH5.m`, read by `readBEMIOH5.m` and by HydroChrono) stores one
//! HDF5 file per device, decoded and encoded here with the pure-Rust `hdf5-reader` /
//! `hdf5-writer` crates (see `docs/dependencies.md`). The layout, with `N` bodies of six modes
//! each, `nω` frequencies, `nβ` headings and body `b`'s six rows of the `6N` global modes:
//!
//! | dataset | shape (C order, as h5py shows it) | stored value |
//! |---|---|---|
//! | `simulation_parameters/rho`, `g` | `1 × 1` | ρ [kg/m³], g [m/s²] |
//! | `simulation_parameters/w`, `T` | `nω × 1` | ω [rad/s], T = 2π/ω [s] |
//! | `simulation_parameters/wave_dir` | `nβ × 1` | β in **degrees** |
//! | `simulation_parameters/water_depth` | `1 × 1`, or the string `infinite` | depth [m] |
//! | `simulation_parameters/scaled` | `1 × 1` | 0: the coefficients below are normalised |
//! | `body{b}/properties/{name, body_number, cg, cb, disp_vol, dof, dof_start, dof_end}` | | name, 1-based number, centres `3 × 1` [m], volume [m³], 6, first and last global mode |
//! | `body{b}/hydro_coeffs/linear_restoring_stiffness` | `6 × 6` | C / (ρg) (3.9), own block |
//! | `body{b}/hydro_coeffs/added_mass/all`, `inf_freq` | `6 × 6N × nω`, `6 × 6N` | A / ρ, A(∞) / ρ |
//! | `body{b}/hydro_coeffs/radiation_damping/all` | `6 × 6N × nω` | B / (ρω) |
//! | `body{b}/hydro_coeffs/excitation/{re, im, mag, phase}` | `6 × nβ × nω` | Γ / (ρg) (3.61), phase [rad] |
//! | `…/radiation_damping/impulse_response_fun/{K, t, w}` | `6 × 6N × nt`, `nt × 1` | g(t) / ρ (3.51), t [s], ω used [rad/s] |
//! | `…/radiation_damping/state_space/{A,B,C,D}/all`, `it`, `r2t`, `conv` | `6 × 6N × O × O`, `… × O × 1`, `… × 1 × O`, `6 × 6N` | per-pair realisation of g / ρ (C, D scaled by 1/ρ), order, R², converged flag |
//! | `…/excitation/impulse_response_fun/{f, t, w}` | `6 × nβ × nt` | excitation kernel / (ρg) |
//!
//! MATLAB writes its column-major arrays after `permute(…, [3 2 1])`, so the C-order shapes
//! above read naturally: `added_mass/all[i][j][k] = A_(6(b−1)+i),j(ω_k) / ρ`. This reader
//! undoes the normalisation (`A = ρĀ`, `B = ρωB̄`, `Γ = ρgX̄`, `C = ρgC̄`) unless `scaled`
//! is 1 (already dimensional), and converts β to radians.
//!
//! **Convention.** BEMIO keeps WAMIT's: time factor `exp(+iωt)`, phases relative to the
//! incident elevation at the origin (its readers conjugate Capytaine and NEMOH output into
//! it) — the same as this crate, so values carry over unchanged. The tests prove it on the
//! OES sphere: low-frequency heave excitation → +ρgS = C₃₃, surge leads by +90°, B ≥ 0,
//! Haskind (3.40).
//!
//! **Not in the file.** BEMIO stores no mass matrix: the reader sets each body's mass to
//! ρV on its translations (V = `disp_vol`, a floating body in equilibrium) and zero
//! rotational inertia, and says so in `source` (supply the real inertia for roll, pitch, yaw).
//! The coefficients are taken about each body's `cg` (WEC-Sim's requirement), which becomes
//! the [`BodyInfo::reference_point`].
//!
//! **Writer.** [`write_bemio_h5`] writes the layout above with every DOF of every body (modes
//! missing from the data are written as zero rows and columns). The radiation IRF and
//! state-space fit are computed by `wec-time` (which depends on this crate, so this crate
//! cannot call it): pass them as [`BemioTimeDomain`] to [`write_bemio_h5_with`]; `wec_time`'s
//! `bemio` module does both in one call. Without them the file has the frequency-domain
//! coefficients only (enough for WEC-Sim's `readBEMIOH5`, not for HydroChrono, which needs
//! the IRFs). A(∞) falls back to A at the last frequency when unknown (as BEMIO does).

use std::path::Path;

use hdf5_reader::Hdf5File;
use nalgebra::{DMatrix, DVector};
use num_complex::Complex64;
use wec_waves::Depth;

use crate::data::HydroData;
use crate::dof::{BodyInfo, Dof, Mode};
use crate::error::HydroError;
use crate::formats::netcdf::{guarded, parse_err, read_capped};

/// Largest number of bodies read from a BEMIO file (a guard against corrupted files).
const MAX_BODIES: usize = 1000;

/// Read a BEMIO `.h5` file into [`HydroData`] (SI units, `exp(+iωt)`; module doc).
pub fn read_bemio_h5(path: &Path) -> Result<HydroData, HydroError> {
    let file = path.display().to_string();
    let bytes = read_capped(path)?;
    guarded(&file, || read_bemio_h5_bytes(bytes, &file))
}

/// [`read_bemio_h5`] on the bytes of a file (`file` names it in errors). May panic only if
/// the underlying decoder does; [`read_bemio_h5`] guards against that.
pub fn read_bemio_h5_bytes(bytes: Vec<u8>, file: &str) -> Result<HydroData, HydroError> {
    let h5 = Hdf5File::from_vec(bytes)
        .map_err(|e| parse_err(file, format!("not a readable HDF5 file: {e}")))?;
    BemioReader { h5: &h5, file }.read()
}

/// Sample times [s] and matrices of a stored impulse-response function.
pub type StoredIrf = (Vec<f64>, Vec<DMatrix<f64>>);

/// The radiation impulse-response function stored in a BEMIO file, made dimensional
/// (`K = ρ K̄`): sample times [s] and `6N × 6N` matrices [kg/s²]; `None` when the file has
/// none. For comparing BEMIO's IRF with ours (`wec_time::bemio`).
pub fn read_bemio_radiation_irf(path: &Path) -> Result<Option<StoredIrf>, HydroError> {
    let file = path.display().to_string();
    let bytes = read_capped(path)?;
    guarded(&file, || {
        let h5 = Hdf5File::from_vec(bytes)
            .map_err(|e| parse_err(&file, format!("not a readable HDF5 file: {e}")))?;
        let r = BemioReader {
            h5: &h5,
            file: &file,
        };
        let rho = r.scalar("simulation_parameters/rho")?;
        let mut nbody = 0;
        while nbody < MAX_BODIES && h5.group(&format!("body{}", nbody + 1)).is_ok() {
            nbody += 1;
        }
        let n = 6 * nbody;
        let mut times = None;
        let mut out: Vec<DMatrix<f64>> = Vec::new();
        for b in 0..nbody {
            let base = format!(
                "body{}/hydro_coeffs/radiation_damping/impulse_response_fun",
                b + 1
            );
            let (Some(k), Some(t)) = (
                r.array(&format!("{base}/K"))?,
                r.array(&format!("{base}/t"))?,
            ) else {
                return Ok(None);
            };
            let nt = t.data.len();
            r.shape_is(&k, &[6, n, nt])?;
            if out.is_empty() {
                out = vec![DMatrix::zeros(n, n); nt];
            }
            if out.len() != nt {
                return Err(r.err(format!("{base}/t: bodies disagree on the IRF length")));
            }
            for (s, m) in out.iter_mut().enumerate() {
                for i in 0..6 {
                    for j in 0..n {
                        m[(6 * b + i, j)] = rho * k.at3(i, j, s);
                    }
                }
            }
            times = Some(t.data);
        }
        Ok(times.map(|t| (t, out)))
    })
}

struct BemioReader<'a> {
    h5: &'a Hdf5File,
    file: &'a str,
}

/// A float64 dataset: values in C order and the shape.
struct Array {
    path: String,
    shape: Vec<usize>,
    data: Vec<f64>,
}

impl Array {
    /// Element `[i][j][k]` of a 3-D array.
    fn at3(&self, i: usize, j: usize, k: usize) -> f64 {
        self.data[(i * self.shape[1] + j) * self.shape[2] + k]
    }
    fn at2(&self, i: usize, j: usize) -> f64 {
        self.data[i * self.shape[1] + j]
    }
}

impl BemioReader<'_> {
    fn err(&self, message: impl Into<String>) -> HydroError {
        parse_err(self.file, message)
    }

    fn array(&self, path: &str) -> Result<Option<Array>, HydroError> {
        let Ok(ds) = self.h5.dataset(path) else {
            return Ok(None);
        };
        let shape: Vec<usize> = ds.shape().iter().map(|&d| d as usize).collect();
        let arr = ds
            .read_array::<f64>()
            .map_err(|e| self.err(format!("dataset {path}: {e}")))?;
        let data: Vec<f64> = arr.iter().copied().collect();
        let expected = shape.iter().try_fold(1usize, |a, &b| a.checked_mul(b));
        if expected != Some(data.len()) {
            return Err(self.err(format!(
                "dataset {path}: {} values for shape {shape:?}",
                data.len()
            )));
        }
        Ok(Some(Array {
            path: path.to_string(),
            shape,
            data,
        }))
    }

    fn require(&self, path: &str) -> Result<Array, HydroError> {
        self.array(path)?
            .ok_or_else(|| self.err(format!("no dataset {path}: not a BEMIO file")))
    }

    /// A dataset that must hold exactly `len` values (any shape of that size).
    fn values(&self, path: &str, len: usize) -> Result<Vec<f64>, HydroError> {
        let a = self.require(path)?;
        if a.data.len() != len {
            return Err(self.err(format!(
                "dataset {path} has shape {:?}, expected {len} values",
                a.shape
            )));
        }
        Ok(a.data)
    }

    fn scalar(&self, path: &str) -> Result<f64, HydroError> {
        Ok(self.values(path, 1)?[0])
    }

    fn string(&self, path: &str) -> Option<String> {
        let ds = self.h5.dataset(path).ok()?;
        let s = ds.read_string().ok()?;
        Some(s.trim_end_matches('\0').trim().to_string())
    }

    fn shape_is(&self, a: &Array, want: &[usize]) -> Result<(), HydroError> {
        if a.shape != want {
            return Err(self.err(format!(
                "dataset {} has shape {:?}, expected {want:?}",
                a.path, a.shape
            )));
        }
        Ok(())
    }

    fn finite(&self, path: &str, v: f64) -> Result<f64, HydroError> {
        if v.is_finite() {
            Ok(v)
        } else {
            Err(self.err(format!("dataset {path}: value {v} is not finite")))
        }
    }

    fn read(&self) -> Result<HydroData, HydroError> {
        let sp = "simulation_parameters";
        let density = self.scalar(&format!("{sp}/rho"))?;
        let gravity = self.scalar(&format!("{sp}/g"))?;
        for (name, v) in [("rho", density), ("g", gravity)] {
            if !(v.is_finite() && v > 0.0) {
                return Err(self.err(format!("{sp}/{name} = {v}: must be a finite number > 0")));
            }
        }
        let scaled = match self.array(&format!("{sp}/scaled"))? {
            Some(a) if a.data.len() == 1 => a.data[0] != 0.0,
            _ => false,
        };
        let depth_path = format!("{sp}/water_depth");
        let depth = match self.string(&depth_path) {
            Some(s) if s.eq_ignore_ascii_case("infinite") || s.eq_ignore_ascii_case("inf") => {
                Depth::Infinite
            }
            _ => {
                let h = self.scalar(&depth_path)?;
                if h == f64::INFINITY {
                    Depth::Infinite
                } else if h.is_finite() && h > 0.0 {
                    Depth::Finite(h)
                } else {
                    return Err(
                        self.err(format!("{depth_path} = {h}: must be > 0 m or 'infinite'"))
                    );
                }
            }
        };
        let w = self.require(&format!("{sp}/w"))?.data;
        let nw = w.len();
        if nw == 0 {
            return Err(self.err(format!("{sp}/w is empty")));
        }
        if let Some((k, x)) = w
            .iter()
            .enumerate()
            .find(|(_, x)| !(x.is_finite() && **x > 0.0))
        {
            return Err(self.err(format!(
                "{sp}/w[{k}] = {x}: frequencies must be finite and > 0"
            )));
        }
        let mut order: Vec<usize> = (0..nw).collect();
        order.sort_by(|&a, &b| w[a].total_cmp(&w[b]));
        if let Some(p) = order.windows(2).position(|p| w[p[0]] == w[p[1]]) {
            return Err(self.err(format!("{sp}/w: {} appears twice", w[order[p]])));
        }
        let headings_deg = self.require(&format!("{sp}/wave_dir"))?.data;
        let nb = headings_deg.len();
        let headings: Vec<f64> = headings_deg
            .iter()
            .map(|d| {
                self.finite(&format!("{sp}/wave_dir"), *d)
                    .map(f64::to_radians)
            })
            .collect::<Result<_, _>>()?;

        // Bodies: body1, body2, … until one is missing.
        let mut nbody = 0;
        while nbody < MAX_BODIES && self.h5.group(&format!("body{}", nbody + 1)).is_ok() {
            nbody += 1;
        }
        if nbody == 0 {
            return Err(self.err("no group body1: not a BEMIO file"));
        }
        let n = 6 * nbody;
        let mut bodies = Vec::with_capacity(nbody);
        let mut added_mass = vec![DMatrix::zeros(n, n); nw];
        let mut radiation_damping = vec![DMatrix::zeros(n, n); nw];
        let mut excitation = vec![vec![DVector::from_element(n, Complex64::new(0.0, 0.0)); nw]; nb];
        let mut ainf = DMatrix::zeros(n, n);
        let mut have_ainf = true;
        let mut stiffness = DMatrix::zeros(n, n);
        let mut mass = DMatrix::zeros(n, n);
        let (ra, rb, rg) = if scaled {
            (1.0, 1.0, 1.0)
        } else {
            (density, density, density * gravity)
        };
        for b in 0..nbody {
            let base = format!("body{}", b + 1);
            let prop = |name: &str| format!("{base}/properties/{name}");
            let hc = |name: &str| format!("{base}/hydro_coeffs/{name}");
            if let Ok(dof) = self.scalar(&prop("dof")) {
                if dof != 6.0 {
                    return Err(self.err(format!(
                        "{} = {dof}: only six rigid-body modes per body are supported (generalised body modes are not)",
                        prop("dof")
                    )));
                }
            }
            let name = self
                .string(&prop("name"))
                .filter(|s| !s.is_empty())
                .unwrap_or_else(|| format!("body{}", b + 1));
            let point = |p: &str| -> Result<Option<[f64; 3]>, HydroError> {
                match self.array(p)? {
                    Some(a) if a.data.len() == 3 && a.data.iter().all(|x| x.is_finite()) => {
                        Ok(Some([a.data[0], a.data[1], a.data[2]]))
                    }
                    Some(a) => Err(self.err(format!(
                        "dataset {p} has shape {:?}, expected 3 finite values",
                        a.shape
                    ))),
                    None => Ok(None),
                }
            };
            let cg = point(&prop("cg"))?;
            let cb = point(&prop("cb"))?;
            let volume = match self.array(&prop("disp_vol"))? {
                Some(a) if a.data.len() == 1 && a.data[0].is_finite() && a.data[0] >= 0.0 => {
                    Some(a.data[0])
                }
                Some(a) => {
                    return Err(self.err(format!(
                        "dataset {} = {:?}: expected one volume >= 0 m^3",
                        a.path, a.data
                    )))
                }
                None => None,
            };
            bodies.push(BodyInfo {
                name,
                volume,
                centre_of_gravity: cg,
                centre_of_buoyancy: cb,
                reference_point: cg.unwrap_or([0.0; 3]),
            });
            let r0 = 6 * b;

            let am = self.require(&hc("added_mass/all"))?;
            self.shape_is(&am, &[6, n, nw])?;
            let bd = self.require(&hc("radiation_damping/all"))?;
            self.shape_is(&bd, &[6, n, nw])?;
            for (kk, &k) in order.iter().enumerate() {
                for i in 0..6 {
                    for j in 0..n {
                        added_mass[kk][(r0 + i, j)] =
                            ra * self.finite(&am.path, am.at3(i, j, k))?;
                        radiation_damping[kk][(r0 + i, j)] =
                            rb * w[k] * self.finite(&bd.path, bd.at3(i, j, k))?;
                    }
                }
            }
            match self.array(&hc("added_mass/inf_freq"))? {
                Some(a) => {
                    self.shape_is(&a, &[6, n])?;
                    for i in 0..6 {
                        for j in 0..n {
                            ainf[(r0 + i, j)] = ra * self.finite(&a.path, a.at2(i, j))?;
                        }
                    }
                }
                None => have_ainf = false,
            }
            let re = self.require(&hc("excitation/re"))?;
            let im = self.require(&hc("excitation/im"))?;
            self.shape_is(&re, &[6, nb, nw])?;
            self.shape_is(&im, &[6, nb, nw])?;
            for (h, per_w) in excitation.iter_mut().enumerate() {
                for (kk, &k) in order.iter().enumerate() {
                    for i in 0..6 {
                        per_w[kk][r0 + i] = Complex64::new(
                            rg * self.finite(&re.path, re.at3(i, h, k))?,
                            rg * self.finite(&im.path, im.at3(i, h, k))?,
                        );
                    }
                }
            }
            let khs = self.require(&hc("linear_restoring_stiffness"))?;
            self.shape_is(&khs, &[6, 6])?;
            let rc = if scaled { 1.0 } else { density * gravity };
            for i in 0..6 {
                for j in 0..6 {
                    stiffness[(r0 + i, r0 + j)] = rc * self.finite(&khs.path, khs.at2(i, j))?;
                }
            }
            if let Some(v) = volume {
                for i in 0..3 {
                    mass[(r0 + i, r0 + i)] = density * v;
                }
            }
        }
        let dofs: Vec<Dof> = (0..nbody)
            .flat_map(|b| Mode::ALL.iter().map(move |&m| Dof::new(b, m)))
            .collect();
        let code = self
            .string("bem_data/code")
            .map(|c| format!(" from {c}"))
            .unwrap_or_default();
        HydroData {
            bodies,
            dofs,
            omega: order.iter().map(|&k| w[k]).collect(),
            added_mass,
            radiation_damping,
            headings,
            excitation,
            added_mass_infinite: have_ainf.then_some(ainf),
            added_mass_zero: None,
            hydrostatic_stiffness: stiffness,
            mass,
            density,
            gravity,
            depth,
            source: format!(
                "BEMIO HDF5{code}: {} (mass: rho*disp_vol on translations, no rotational inertia: BEMIO stores none)",
                self.file
            ),
        }
        .validated()
        .map_err(|e| self.err(e.to_string()))
    }
}

/// Radiation and excitation impulse-response functions and a state-space fit of the
/// radiation memory, in SI units over the DOFs of the [`HydroData`] they were computed from
/// (`n` DOFs, matrix order). Computed by `wec-time` (module doc).
#[derive(Clone, Debug, PartialEq)]
pub struct BemioTimeDomain {
    /// Times `t` [s] of the radiation IRF samples (ascending, from 0).
    pub radiation_time: Vec<f64>,
    /// Radiation memory function g_ij(t) (3.51) [N/m per m/s per s = kg/s²] at each
    /// `radiation_time`, `n × n`.
    pub radiation_irf: Vec<DMatrix<f64>>,
    /// Frequencies [rad/s] the IRF integral used (written as `impulse_response_fun/w`).
    pub radiation_omega: Vec<f64>,
    /// State-space fit of each pair, `n × n` (`None` where the pair is not fitted).
    pub state_space: Option<Vec<Vec<Option<PairRealisation>>>>,
    /// Excitation IRF: times [s] (symmetric about 0) and, per heading, per time, the
    /// kernel f_i(t) [N/m/s] with `Γ_i(ω) = ∫ f_i(t) e^{−iωt} dt`.
    pub excitation_time: Vec<f64>,
    /// `excitation_irf[heading][time]`, length-`n` vectors.
    pub excitation_irf: Vec<Vec<DVector<f64>>>,
}

/// A state-space realisation `x' = A x + B u`, `y = C x + D u` of one pair's memory
/// function `g_ij(t) = C e^{At} B` (SI units).
#[derive(Clone, Debug, PartialEq)]
pub struct PairRealisation {
    /// `A`, order × order [1/s].
    pub a: DMatrix<f64>,
    /// `B`, order × 1.
    pub b: DVector<f64>,
    /// `C`, 1 × order [kg/s²].
    pub c: DVector<f64>,
    /// `D` [kg/s] (0 for a strictly proper fit).
    pub d: f64,
    /// Coefficient of determination R² of the fitted memory function.
    pub r2: f64,
    /// Whether the fit met its tolerance.
    pub converged: bool,
}

/// Write `data` as a BEMIO `.h5` file (frequency-domain coefficients only; module doc).
pub fn write_bemio_h5(data: &HydroData, path: &Path) -> Result<(), HydroError> {
    write_bemio_h5_with(data, None, path)
}

/// Write `data` as a BEMIO `.h5` file with the time-domain data `td` (IRFs, state space) if
/// given, atomically (temporary file renamed over `path`).
pub fn write_bemio_h5_with(
    data: &HydroData,
    td: Option<&BemioTimeDomain>,
    path: &Path,
) -> Result<(), HydroError> {
    let bytes = bemio_h5_bytes(data, td)?;
    crate::io::write_bytes_atomic(path, &bytes)
}

/// The bytes of the BEMIO file [`write_bemio_h5_with`] writes.
pub fn bemio_h5_bytes(
    data: &HydroData,
    td: Option<&BemioTimeDomain>,
) -> Result<Vec<u8>, HydroError> {
    use hdf5_writer::{AttributeBuilder, DatasetBuilder, Hdf5Builder, WriteOptions};
    let data = data.clone().validated()?;
    let werr = |e: hdf5_writer::Error| HydroError::Invalid(format!("HDF5 writer: {e}"));
    let nbody = data.bodies.len().max(1);
    if data.dofs.iter().any(|d| d.body >= nbody) {
        return Err(HydroError::Invalid(
            "a DOF refers to a body that is not listed".into(),
        ));
    }
    let n6 = 6 * nbody;
    let nw = data.omega.len();
    let nb = data.headings.len();
    if nb == 0 {
        return Err(HydroError::Invalid(
            "BEMIO files need excitation data: no headings".into(),
        ));
    }
    // Global 6N index of each of our DOFs.
    let g: Vec<usize> = data.dofs.iter().map(|d| d.wamit_index() - 1).collect();
    let (rho, grav) = (data.density, data.gravity);
    if let Some(td) = td {
        let n = data.n();
        let bad = td.radiation_irf.len() != td.radiation_time.len()
            || td
                .radiation_irf
                .iter()
                .any(|m| m.nrows() != n || m.ncols() != n)
            || td.excitation_irf.len() != if td.excitation_time.is_empty() { 0 } else { nb }
            || td
                .excitation_irf
                .iter()
                .any(|e| e.len() != td.excitation_time.len() || e.iter().any(|v| v.len() != n))
            || td
                .state_space
                .as_ref()
                .is_some_and(|s| s.len() != n || s.iter().any(|r| r.len() != n));
        if bad {
            return Err(HydroError::Invalid(
                "time-domain data do not match the coefficients' DOFs and headings".into(),
            ));
        }
    }

    let mut h5 = Hdf5Builder::new();
    let add = |b: Hdf5Builder,
               path: String,
               shape: Vec<u64>,
               values: &[f64],
               description: &str,
               units: &str|
     -> Result<Hdf5Builder, HydroError> {
        let ds = DatasetBuilder::typed_data::<f64>(path, shape, values)
            .map_err(werr)?
            .attribute(AttributeBuilder::fixed_string("description", description))
            .attribute(AttributeBuilder::fixed_string("units", units));
        Ok(b.dataset(ds))
    };
    let string = |b: Hdf5Builder, path: &str, value: &str| -> Result<Hdf5Builder, HydroError> {
        let ds =
            DatasetBuilder::fixed_string_data(path, Vec::<u64>::new(), &[value]).map_err(werr)?;
        Ok(b.dataset(ds))
    };

    h5 = string(h5, "bem_data/code", "wec")?;
    let sp = "simulation_parameters";
    h5 = add(h5, format!("{sp}/scaled"), vec![1, 1], &[0.0], "", "")?;
    h5 = add(
        h5,
        format!("{sp}/g"),
        vec![1, 1],
        &[grav],
        "Gravitational acceleration",
        "m/s^2",
    )?;
    h5 = add(
        h5,
        format!("{sp}/rho"),
        vec![1, 1],
        &[rho],
        "Water density",
        "kg/m^3",
    )?;
    let periods: Vec<f64> = data
        .omega
        .iter()
        .map(|w| std::f64::consts::TAU / w)
        .collect();
    h5 = add(
        h5,
        format!("{sp}/T"),
        vec![nw as u64, 1],
        &periods,
        "Wave periods",
        "s",
    )?;
    h5 = add(
        h5,
        format!("{sp}/w"),
        vec![nw as u64, 1],
        &data.omega,
        "Wave frequencies",
        "rad/s",
    )?;
    match data.depth {
        Depth::Infinite => h5 = string(h5, &format!("{sp}/water_depth"), "infinite")?,
        Depth::Finite(h) => {
            h5 = add(
                h5,
                format!("{sp}/water_depth"),
                vec![1, 1],
                &[h],
                "Water depth",
                "m",
            )?
        }
    }
    let deg: Vec<f64> = data.headings.iter().map(|b| b.to_degrees()).collect();
    h5 = add(
        h5,
        format!("{sp}/wave_dir"),
        vec![nb as u64, 1],
        &deg,
        "Wave direction",
        "deg",
    )?;

    // Our matrices on the global 6N modes (zeros where a mode is missing).
    let global = |m: &DMatrix<f64>| {
        let mut out = DMatrix::zeros(n6, n6);
        for (a, &ga) in g.iter().enumerate() {
            for (b, &gb) in g.iter().enumerate() {
                out[(ga, gb)] = m[(a, b)];
            }
        }
        out
    };
    let a_g: Vec<DMatrix<f64>> = data.added_mass.iter().map(global).collect();
    let b_g: Vec<DMatrix<f64>> = data.radiation_damping.iter().map(global).collect();
    let ainf_g = global(
        data.added_mass_infinite
            .as_ref()
            .unwrap_or(&data.added_mass[nw - 1]),
    );
    let c_g = global(&data.hydrostatic_stiffness);
    let exc_g = |h: usize, k: usize| {
        let mut out = vec![Complex64::new(0.0, 0.0); n6];
        for (a, &ga) in g.iter().enumerate() {
            out[ga] = data.excitation[h][k][a];
        }
        out
    };

    for body in 0..nbody {
        let base = format!("body{}", body + 1);
        let info = data.bodies.get(body).cloned().unwrap_or_default();
        let r0 = 6 * body;
        let name = if info.name.is_empty() {
            base.clone()
        } else {
            info.name.clone()
        };
        h5 = string(h5, &format!("{base}/properties/name"), &name)?;
        let p = |s: &str| format!("{base}/properties/{s}");
        h5 = add(
            h5,
            p("body_number"),
            vec![1, 1],
            &[(body + 1) as f64],
            "Number of rigid body from the BEM simulation",
            "",
        )?;
        let cg = info.centre_of_gravity.unwrap_or(info.reference_point);
        let cb = info.centre_of_buoyancy.unwrap_or(cg);
        h5 = add(h5, p("cb"), vec![3, 1], &cb, "Center of buoyancy", "m")?;
        h5 = add(h5, p("cg"), vec![3, 1], &cg, "Center of gravity", "m")?;
        let vol = info.volume.unwrap_or_else(|| {
            // ρV from the mass matrix's heave entry when the volume is not given.
            data.dofs
                .iter()
                .position(|d| *d == Dof::new(body, Mode::Heave))
                .map(|i| data.mass[(i, i)] / rho)
                .unwrap_or(0.0)
        });
        h5 = add(
            h5,
            p("disp_vol"),
            vec![1, 1],
            &[vol],
            "Displaced volume",
            "m^3",
        )?;
        h5 = add(h5, p("dof"), vec![1, 1], &[6.0], "Degrees of freedom", "")?;
        h5 = add(
            h5,
            p("dof_start"),
            vec![1, 1],
            &[(r0 + 1) as f64],
            "Degrees of freedom",
            "",
        )?;
        h5 = add(
            h5,
            p("dof_end"),
            vec![1, 1],
            &[(r0 + 6) as f64],
            "Degrees of freedom",
            "",
        )?;

        let hc = |s: &str| format!("{base}/hydro_coeffs/{s}");
        let khs: Vec<f64> = (0..36)
            .map(|q| c_g[(r0 + q / 6, r0 + q % 6)] / (rho * grav))
            .collect();
        h5 = add(
            h5,
            hc("linear_restoring_stiffness"),
            vec![6, 6],
            &khs,
            "Hydrostatic stiffness matrix (normalized by rho*g)",
            "N/m",
        )?;
        let rows3 = |t: &dyn Fn(usize, usize, usize) -> f64, nj: usize, nk: usize| -> Vec<f64> {
            let mut out = Vec::with_capacity(6 * nj * nk);
            for i in 0..6 {
                for j in 0..nj {
                    for k in 0..nk {
                        out.push(t(i, j, k));
                    }
                }
            }
            out
        };
        let shape3 = |nj: usize, nk: usize| vec![6u64, nj as u64, nk as u64];
        let ainf: Vec<f64> = (0..6 * n6)
            .map(|q| ainf_g[(r0 + q / n6, q % n6)] / rho)
            .collect();
        h5 = add(
            h5,
            hc("added_mass/inf_freq"),
            vec![6, n6 as u64],
            &ainf,
            "Infinite frequency added mass (normalized by rho)",
            "kg",
        )?;
        let am = rows3(&|i, j, k| a_g[k][(r0 + i, j)] / rho, n6, nw);
        h5 = add(
            h5,
            hc("added_mass/all"),
            shape3(n6, nw),
            &am,
            "Added mass (normalized by rho)",
            "kg",
        )?;
        let bd = rows3(
            &|i, j, k| b_g[k][(r0 + i, j)] / (rho * data.omega[k]),
            n6,
            nw,
        );
        h5 = add(
            h5,
            hc("radiation_damping/all"),
            shape3(n6, nw),
            &bd,
            "Radiation damping (normalized by rho*w)",
            "N-s/m",
        )?;
        let ex: Vec<Vec<Vec<Complex64>>> = (0..nb)
            .map(|h| (0..nw).map(|k| exc_g(h, k)).collect())
            .collect();
        let s = rho * grav;
        for (part, desc, units, f) in [
            (
                "re",
                "Real component of excitation force (normalized by rho*g)",
                "N",
                (|c: Complex64| c.re) as fn(Complex64) -> f64,
            ),
            (
                "im",
                "Imaginary component of excitation force (normalized by rho*g)",
                "N",
                |c: Complex64| c.im,
            ),
            (
                "mag",
                "Magnitude of excitation force (normalized by rho*g)",
                "N",
                |c: Complex64| c.norm(),
            ),
            (
                "phase",
                "Phase angle of excitation force",
                "rad",
                |c: Complex64| c.arg(),
            ),
        ] {
            let scale = if part == "phase" { 1.0 } else { s };
            let v = rows3(&|i, h, k| f(ex[h][k][r0 + i] / scale), nb, nw);
            h5 = add(
                h5,
                hc(&format!("excitation/{part}")),
                shape3(nb, nw),
                &v,
                desc,
                units,
            )?;
        }

        if let Some(td) = td {
            let irf_g: Vec<DMatrix<f64>> = td.radiation_irf.iter().map(global).collect();
            let nt = td.radiation_time.len();
            let k = rows3(&|i, j, t| irf_g[t][(r0 + i, j)] / rho, n6, nt);
            h5 = add(
                h5,
                hc("radiation_damping/impulse_response_fun/K"),
                shape3(n6, nt),
                &k,
                "Impulse response function",
                "",
            )?;
            h5 = add(
                h5,
                hc("radiation_damping/impulse_response_fun/t"),
                vec![nt as u64, 1],
                &td.radiation_time,
                "Time vector for the impulse resonse function",
                "s",
            )?;
            h5 = add(
                h5,
                hc("radiation_damping/impulse_response_fun/w"),
                vec![td.radiation_omega.len() as u64, 1],
                &td.radiation_omega,
                "Interpolated frequencies used to compute the impulse response function",
                "rad/s",
            )?;
            if let Some(ss) = &td.state_space {
                // Pair (i, j) of the global modes → our DOF indices, if both exist.
                let ours = |gi: usize| g.iter().position(|&x| x == gi);
                let pair = |gi: usize, gj: usize| -> Option<&PairRealisation> {
                    ss[ours(gi)?][ours(gj)?].as_ref()
                };
                let o = ss
                    .iter()
                    .flatten()
                    .flatten()
                    .map(|p| p.a.nrows())
                    .max()
                    .unwrap_or(0)
                    .max(1);
                let mut sa = Vec::with_capacity(6 * n6 * o * o);
                let (mut sb, mut sc, mut sd) = (Vec::new(), Vec::new(), Vec::new());
                let (mut it, mut r2, mut conv) = (Vec::new(), Vec::new(), Vec::new());
                for i in 0..6 {
                    for j in 0..n6 {
                        let p = pair(r0 + i, j);
                        let m = p.map(|p| p.a.nrows()).unwrap_or(0);
                        for a in 0..o {
                            for b in 0..o {
                                sa.push(
                                    p.filter(|_| a < m && b < m)
                                        .map(|p| p.a[(a, b)])
                                        .unwrap_or(0.0),
                                );
                            }
                        }
                        for a in 0..o {
                            sb.push(p.filter(|_| a < m).map(|p| p.b[a]).unwrap_or(0.0));
                            sc.push(p.filter(|_| a < m).map(|p| p.c[a] / rho).unwrap_or(0.0));
                        }
                        sd.push(p.map(|p| p.d / rho).unwrap_or(0.0));
                        it.push(m as f64);
                        r2.push(p.map(|p| p.r2).unwrap_or(0.0));
                        conv.push(
                            p.map(|p| if p.converged { 1.0 } else { 0.0 })
                                .unwrap_or(0.0),
                        );
                    }
                }
                let (o64, n64) = (o as u64, n6 as u64);
                let ssp = |s: &str| hc(&format!("radiation_damping/state_space/{s}"));
                h5 = add(
                    h5,
                    ssp("A/all"),
                    vec![6, n64, o64, o64],
                    &sa,
                    "State Space A Coefficient",
                    "",
                )?;
                h5 = add(
                    h5,
                    ssp("B/all"),
                    vec![6, n64, o64, 1],
                    &sb,
                    "State Space B Coefficient",
                    "",
                )?;
                h5 = add(
                    h5,
                    ssp("C/all"),
                    vec![6, n64, 1, o64],
                    &sc,
                    "State Space C Coefficient",
                    "",
                )?;
                h5 = add(
                    h5,
                    ssp("D/all"),
                    vec![6, n64],
                    &sd,
                    "State Space D Coefficient",
                    "",
                )?;
                h5 = add(
                    h5,
                    ssp("it"),
                    vec![6, n64],
                    &it,
                    "Order of state space realization",
                    "",
                )?;
                h5 = add(
                    h5,
                    ssp("r2t"),
                    vec![6, n64],
                    &r2,
                    "State space curve fitting R**2 value",
                    "",
                )?;
                h5 = add(
                    h5,
                    ssp("conv"),
                    vec![6, n64],
                    &conv,
                    "State space conversion status",
                    "",
                )?;
            }
            if !td.excitation_time.is_empty() {
                let nt = td.excitation_time.len();
                let f = rows3(
                    &|i, h, t| {
                        ours_value(&g, r0 + i)
                            .map(|a| td.excitation_irf[h][t][a])
                            .unwrap_or(0.0)
                            / s
                    },
                    nb,
                    nt,
                );
                h5 = add(
                    h5,
                    hc("excitation/impulse_response_fun/f"),
                    shape3(nb, nt),
                    &f,
                    "Impulse response function",
                    "",
                )?;
                h5 = add(
                    h5,
                    hc("excitation/impulse_response_fun/t"),
                    vec![nt as u64, 1],
                    &td.excitation_time,
                    "Time vector for the impulse resonse function",
                    "s",
                )?;
                h5 = add(
                    h5,
                    hc("excitation/impulse_response_fun/w"),
                    vec![nw as u64, 1],
                    &data.omega,
                    "Interpolated frequencies used to compute the impulse response function",
                    "rad/s",
                )?;
            }
        }
    }
    let plan = h5.into_plan().map_err(werr)?;
    plan.encode(WriteOptions::default()).map_err(werr)
}

/// Our DOF index of global mode `gi`, if present.
fn ours_value(g: &[usize], gi: usize) -> Option<usize> {
    g.iter().position(|&x| x == gi)
}
