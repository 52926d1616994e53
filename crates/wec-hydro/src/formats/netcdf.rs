//! Capytaine hydrodynamic datasets in NetCDF: reader and writer (MODEL.md §0, §2, §6).
//!
//! Capytaine (`cpt.assemble_dataset` + `cpt.export_dataset` / `xarray.to_netcdf`) writes one
//! xarray dataset per device. Written with the scipy engine it is NetCDF *classic* (CDF-1
//! `CDF\x01` or 64-bit offset CDF-2 `CDF\x02`); with netCDF4/h5netcdf installed it is
//! NetCDF-4, an HDF5 file (`\x89HDF`) with variable-length string coordinates. Both are read
//! here through the pure-Rust `netcdf-reader` crate (see `docs/dependencies.md` for what else
//! was tried). The layout, by name, never by position (dimension order differs between
//! Capytaine versions: `added_mass(omega, radiating_dof, influenced_dof)` in 2.x,
//! `(omega, influenced_dof, radiating_dof)` in 3.0):
//!
//! | variable | dimensions | here |
//! |---|---|---|
//! | `omega` | `omega` | ω [rad/s]; a row at ω = 0 gives A(0), at ω = ∞ gives A(∞) (3.48) |
//! | `radiating_dof`, `influenced_dof` | names `Heave` or `body__Heave` | [`Dof`]s; bodies in order of first appearance |
//! | `added_mass`, `radiation_damping` | `omega` × both DOF axes | `A_ij`, `B_ij`: force on `i` (influenced) from motion of `j` (radiating), (3.17) |
//! | `excitation_force` (else `Froude_Krylov_force + diffraction_force`) | `complex` × `omega` × `wave_direction` × `influenced_dof` | Γ_i(ω, β) per unit amplitude (3.61) |
//! | `wave_direction` | | β [rad] |
//! | `hydrostatic_stiffness`, `inertia_matrix` | both DOF axes | C (3.9) and M; zero when absent |
//! | `rho`, `g`, `water_depth` | scalars | ρ, g, depth (`inf` = deep water) |
//! | `center_of_mass`, `center_of_buoyancy`, `rotation_center`, `disp_mass` | `space_coordinate` (one body) | [`BodyInfo`] |
//!
//! **Convention.** Capytaine's complex amplitudes use the time factor `exp(−iωt)`; ours is
//! `exp(+iωt)` (MODEL.md §0). Both take the phase of the incident-wave elevation at the
//! origin as reference and the same β (waves travelling towards +x at β = 0), so the
//! conversion is the complex conjugate of every excitation value; A, B, C and M are real
//! and carry over unchanged. The tests prove it on physics: the low-frequency heave
//! excitation tends to +ρgS = C₃₃, the low-frequency surge excitation of a body at the
//! origin leads the elevation by +90° (inertia force ∝ fluid acceleration, `iω·u` for
//! `exp(+iωt)`), B ≥ 0, and the Haskind relation (3.40) holds.
//!
//! **Writer.** [`write_capytaine_nc`] writes the same layout as Capytaine 2.x with the scipy
//! engine: NetCDF classic 64-bit offset (CDF-2), DOF names as character arrays on
//! `stringN` dimensions with `_Encoding = utf-8` (xarray decodes them to strings), complex
//! values split on a `complex` dimension (`re`, `im`) in Capytaine's `exp(−iωt)`. A(∞) and
//! A(0), which Capytaine keeps as rows ω = ∞ / ω = 0 of `added_mass`, are written as the
//! separate variables `added_mass_infinite_frequency` and `added_mass_zero_frequency`
//! (`radiating_dof × influenced_dof`) so that `omega` stays a plain finite axis; the reader
//! accepts both.
//!
//! **Robustness.** The whole file is read into memory (capped at [`MAX_FILE_BYTES`]) and
//! decoded from there; the decoder bounds every declared size by the data present. Any
//! decoder error, or a panic inside the decoder, becomes a [`HydroError::Parse`] naming the
//! file and the variable.

use std::path::Path;

use nalgebra::{DMatrix, DVector};
use netcdf_core::{NcAttrValue, NcVariable};
use netcdf_reader::{NcFile, NcFormat};
use num_complex::Complex64;
use wec_waves::Depth;

use crate::data::HydroData;
use crate::dof::{BodyInfo, Dof, Mode};
use crate::error::HydroError;
use crate::wamit::ExcitationKind;

/// Largest file the binary readers accept [bytes] (1 GiB); larger files are refused before
/// any allocation.
pub const MAX_FILE_BYTES: u64 = 1 << 30;

/// Read a whole file into memory, refusing files above [`MAX_FILE_BYTES`].
pub(crate) fn read_capped(path: &Path) -> Result<Vec<u8>, HydroError> {
    let file = path.display().to_string();
    let io = |source| HydroError::Io {
        file: file.clone(),
        source,
    };
    let len = std::fs::metadata(path).map_err(io)?.len();
    if len > MAX_FILE_BYTES {
        return Err(parse_err(
            &file,
            format!("file is {len} bytes, more than the {MAX_FILE_BYTES} accepted"),
        ));
    }
    // Bounded also for devices and FIFOs, whose metadata length is 0 (`/dev/zero`).
    wec_waves::files::read_bytes(path).map_err(io)
}

/// A [`HydroError::Parse`] for a binary file (line 0: the whole file).
pub(crate) fn parse_err(file: &str, message: impl Into<String>) -> HydroError {
    HydroError::Parse {
        file: file.to_string(),
        line: 0,
        message: message.into(),
    }
}

/// Run a decoder, turning a panic inside a third-party decoder into an error.
pub(crate) fn guarded<T>(
    file: &str,
    f: impl FnOnce() -> Result<T, HydroError>,
) -> Result<T, HydroError> {
    match std::panic::catch_unwind(std::panic::AssertUnwindSafe(f)) {
        Ok(r) => r,
        Err(_) => Err(parse_err(
            file,
            "the decoder failed on malformed data (internal panic caught)",
        )),
    }
}

/// Mode from a DOF name as BEM codes spell it ("Heave", "heave", "HEAVE").
pub(crate) fn parse_mode(name: &str) -> Option<Mode> {
    Mode::parse(&name.trim().to_ascii_lowercase())
}

/// Capytaine's capitalised DOF name ("Heave").
pub(crate) fn capytaine_mode_name(mode: Mode) -> &'static str {
    match mode {
        Mode::Surge => "Surge",
        Mode::Sway => "Sway",
        Mode::Heave => "Heave",
        Mode::Roll => "Roll",
        Mode::Pitch => "Pitch",
        Mode::Yaw => "Yaw",
    }
}

/// Read a Capytaine dataset (NetCDF classic or NetCDF-4) into [`HydroData`] in SI units and
/// this crate's `exp(+iωt)` convention (module doc).
pub fn read_capytaine_nc(path: &Path) -> Result<HydroData, HydroError> {
    read_capytaine_nc_with(path, ExcitationKind::Total)
}

/// [`read_capytaine_nc`] with the excitation of `kind`: the total (`excitation_force`, else
/// `Froude_Krylov_force + diffraction_force`), the Froude–Krylov part alone
/// (`Froude_Krylov_force`) or the diffraction (scattering) part alone (`diffraction_force`),
/// each Γ(ω, β) per unit amplitude (3.61). A part the file lacks is an error naming it.
pub fn read_capytaine_nc_with(path: &Path, kind: ExcitationKind) -> Result<HydroData, HydroError> {
    let file = path.display().to_string();
    let bytes = read_capped(path)?;
    let data = guarded(&file, || read_nc_bytes(bytes, &file, kind))?;
    // Physical sanity where the data enter (crate::validate).
    crate::validate::check_data(&data)
        .map_err(|e| HydroError::Invalid(format!("{file}: {}", strip_invalid(e))))?;
    Ok(data)
}

/// The message of an [`HydroError::Invalid`] without its prefix (others unchanged).
fn strip_invalid(e: HydroError) -> String {
    match e {
        HydroError::Invalid(m) => m,
        other => other.to_string(),
    }
}

/// [`read_capytaine_nc`] on the bytes of a file (`file` names it in errors). May panic only
/// if the underlying decoder does; [`read_capytaine_nc`] guards against that.
pub fn read_capytaine_nc_bytes(bytes: Vec<u8>, file: &str) -> Result<HydroData, HydroError> {
    read_nc_bytes(bytes, file, ExcitationKind::Total)
}

fn read_nc_bytes(
    bytes: Vec<u8>,
    file: &str,
    kind: ExcitationKind,
) -> Result<HydroData, HydroError> {
    let nc = NcFile::from_vec(bytes)
        .map_err(|e| parse_err(file, format!("not a readable NetCDF file: {e}")))?;
    Reader {
        nc: &nc,
        file,
        kind,
    }
    .read()
}

/// An n-dimensional table of f64 with named dimensions, in row-major order.
struct Table {
    name: String,
    dims: Vec<String>,
    shape: Vec<usize>,
    data: Vec<f64>,
}

impl Table {
    /// Position of dimension `dim`, or an error naming the table.
    fn axis(&self, dim: &str, file: &str) -> Result<usize, HydroError> {
        self.dims.iter().position(|d| d == dim).ok_or_else(|| {
            parse_err(
                file,
                format!(
                    "variable {} has dimensions {:?}, expected one named {dim}",
                    self.name, self.dims
                ),
            )
        })
    }

    /// For each index along `axis`, whether some value in that slice is not finite.
    fn non_finite_along(&self, axis: usize) -> Vec<bool> {
        let stride: usize = self.shape[axis + 1..].iter().product();
        let len = self.shape[axis];
        let mut bad = vec![false; len];
        if stride == 0 || len == 0 {
            return bad;
        }
        for (f, v) in self.data.iter().enumerate() {
            if !v.is_finite() {
                bad[(f / stride) % len] = true;
            }
        }
        bad
    }

    /// Value at the given index per axis (indices in axis order).
    fn at(&self, idx: &[usize]) -> f64 {
        let mut flat = 0;
        for (k, &i) in idx.iter().enumerate() {
            flat = flat * self.shape[k] + i;
        }
        self.data[flat]
    }
}

struct Reader<'a> {
    nc: &'a NcFile,
    file: &'a str,
    /// Which excitation to read.
    kind: ExcitationKind,
}

impl Reader<'_> {
    fn err(&self, message: impl Into<String>) -> HydroError {
        parse_err(self.file, message)
    }

    fn var(&self, name: &str) -> Option<&NcVariable> {
        self.nc.variable(name).ok()
    }

    fn table(&self, name: &str) -> Result<Option<Table>, HydroError> {
        let Some(v) = self.var(name) else {
            return Ok(None);
        };
        let dims: Vec<String> = v.dimensions().iter().map(|d| d.name.clone()).collect();
        let shape: Vec<usize> = v.dimensions().iter().map(|d| d.size as usize).collect();
        let arr = self
            .nc
            .read_variable_as_f64(name)
            .map_err(|e| self.err(format!("variable {name}: {e}")))?;
        let data: Vec<f64> = arr.iter().copied().collect();
        let expected = shape.iter().try_fold(1usize, |a, &b| a.checked_mul(b));
        if expected != Some(data.len()) {
            return Err(self.err(format!(
                "variable {name}: {} values for dimensions {dims:?} of sizes {shape:?}",
                data.len()
            )));
        }
        Ok(Some(Table {
            name: name.to_string(),
            dims,
            shape,
            data,
        }))
    }

    fn require_table(&self, name: &str) -> Result<Table, HydroError> {
        self.table(name)?
            .ok_or_else(|| self.err(format!("no variable {name}: not a Capytaine dataset")))
    }

    fn strings(&self, name: &str) -> Result<Option<Vec<String>>, HydroError> {
        if self.var(name).is_none() {
            return Ok(None);
        }
        let s = self
            .nc
            .read_variable_as_strings(name)
            .map_err(|e| self.err(format!("variable {name}: {e}")))?;
        Ok(Some(
            s.into_iter()
                .map(|x| x.trim_end_matches('\0').trim().to_string())
                .collect(),
        ))
    }

    /// A scalar from a variable or, failing that, a global attribute.
    fn scalar(&self, name: &str) -> Result<Option<f64>, HydroError> {
        if let Some(t) = self.table(name)? {
            if t.data.len() != 1 {
                return Err(self.err(format!(
                    "variable {name}: expected one value, found {}",
                    t.data.len()
                )));
            }
            return Ok(Some(t.data[0]));
        }
        Ok(self
            .nc
            .global_attribute(name)
            .ok()
            .and_then(|a| a.value.as_f64()))
    }

    fn attr_string(&self, name: &str) -> Option<String> {
        match &self.nc.global_attribute(name).ok()?.value {
            NcAttrValue::Chars(s) => Some(s.clone()),
            v => v.as_string(),
        }
    }

    fn read(&self) -> Result<HydroData, HydroError> {
        // Degrees of freedom.
        let rad_names = self
            .strings("radiating_dof")?
            .ok_or_else(|| self.err("no variable radiating_dof: not a Capytaine dataset"))?;
        let inf_names = self
            .strings("influenced_dof")?
            .ok_or_else(|| self.err("no variable influenced_dof: not a Capytaine dataset"))?;
        let single_name = match self.strings("body_name")? {
            Some(v) => v.into_iter().next(),
            None => self.strings("body")?.and_then(|v| v.into_iter().next()),
        };
        let (bodies, dofs) = self.parse_dofs(&rad_names, single_name.as_deref())?;
        let n = dofs.len();
        // Index of each of our DOFs on the influenced axis (matched by name).
        let inf_index: Vec<usize> = rad_names
            .iter()
            .map(|r| {
                inf_names.iter().position(|x| x == r).ok_or_else(|| {
                    self.err(format!(
                        "radiating DOF {r} is not among the influenced DOFs {inf_names:?}"
                    ))
                })
            })
            .collect::<Result<_, _>>()?;

        // Frequencies, with the ω = 0 and ω = ∞ rows taken apart.
        let omega_all = self.require_table("omega")?.data;
        let mut regular: Vec<(f64, usize)> = Vec::new();
        let (mut zero_row, mut inf_row) = (None, None);
        for (k, &w) in omega_all.iter().enumerate() {
            if w == 0.0 {
                zero_row = Some(k);
            } else if w == f64::INFINITY {
                inf_row = Some(k);
            } else if w.is_finite() && w > 0.0 {
                regular.push((w, k));
            } else {
                return Err(self.err(format!(
                    "omega[{k}] = {w}: frequencies must be finite and >= 0 (or inf)"
                )));
            }
        }
        // Rows with unsolved (NaN fill) values anywhere in A, B or the excitation are
        // dropped, and said so in `source`; the ω = 0 / ∞ rows are dropped silently when
        // unusable (A(0), A(∞) are then unknown).
        let am = self.require_table("added_mass")?;
        let rd = self.require_table("radiation_damping")?;
        let part = |name: &str| -> Result<Vec<Table>, HydroError> {
            match self.table(name)? {
                Some(t) => Ok(vec![t]),
                None => Err(self.err(format!(
                    "no variable {name}: the file has no separate {} excitation",
                    if name == "diffraction_force" {
                        "diffraction"
                    } else {
                        "Froude-Krylov"
                    }
                ))),
            }
        };
        let exc_tables: Vec<Table> = match (self.kind, self.table("excitation_force")?) {
            (ExcitationKind::FroudeKrylov, _) => part("Froude_Krylov_force")?,
            (ExcitationKind::Scattering, _) => part("diffraction_force")?,
            (ExcitationKind::Total, Some(t)) => vec![t],
            (ExcitationKind::Total, None) => {
                let fk = self.table("Froude_Krylov_force")?;
                let df = self.table("diffraction_force")?;
                match (fk, df) {
                    (Some(a), Some(b)) => vec![a, b],
                    _ => Vec::new(),
                }
            }
        };
        let mut bad = vec![false; omega_all.len()];
        for t in [&am, &rd].into_iter().chain(exc_tables.iter()) {
            let aw = t.axis("omega", self.file)?;
            self.check_len(t, aw, omega_all.len())?;
            for (k, b) in t.non_finite_along(aw).into_iter().enumerate() {
                bad[k] |= b;
            }
        }
        let dropped: Vec<f64> = regular.iter().filter(|r| bad[r.1]).map(|r| r.0).collect();
        regular.retain(|r| !bad[r.1]);
        let am_bad = am.non_finite_along(am.axis("omega", self.file)?);
        zero_row = zero_row.filter(|&k| !am_bad[k]);
        inf_row = inf_row.filter(|&k| !am_bad[k]);
        regular.sort_by(|a, b| a.0.total_cmp(&b.0));
        if let Some(p) = regular.windows(2).position(|w| w[0].0 == w[1].0) {
            return Err(self.err(format!("omega = {} appears twice", regular[p].0)));
        }
        if regular.is_empty() {
            return Err(self.err("no finite positive frequency with finite coefficients in omega"));
        }

        // Radiation coefficients.
        let matrix_at = |t: &Table, row: usize| -> Result<DMatrix<f64>, HydroError> {
            let (aw, ar, ai) = (
                t.axis("omega", self.file)?,
                t.axis("radiating_dof", self.file)?,
                t.axis("influenced_dof", self.file)?,
            );
            self.check_len(t, aw, omega_all.len())?;
            self.check_len(t, ar, rad_names.len())?;
            self.check_len(t, ai, inf_names.len())?;
            let mut m = DMatrix::zeros(n, n);
            let mut idx = vec![0; 3];
            for i in 0..n {
                for j in 0..n {
                    idx[aw] = row;
                    idx[ar] = j;
                    idx[ai] = inf_index[i];
                    let v = t.at(&idx);
                    if !v.is_finite() {
                        return Err(self.err(format!(
                            "{}[omega={}, radiating={}, influenced={}] = {v}: not a finite number",
                            t.name, omega_all[row], rad_names[j], rad_names[i]
                        )));
                    }
                    m[(i, j)] = v;
                }
            }
            Ok(m)
        };
        let mut added_mass = Vec::with_capacity(regular.len());
        let mut radiation_damping = Vec::with_capacity(regular.len());
        for &(_, k) in &regular {
            added_mass.push(matrix_at(&am, k)?);
            radiation_damping.push(matrix_at(&rd, k)?);
        }
        let mut added_mass_zero = zero_row.map(|k| matrix_at(&am, k)).transpose()?;
        let mut added_mass_infinite = inf_row.map(|k| matrix_at(&am, k)).transpose()?;
        let pair = |name: &str| -> Result<Option<DMatrix<f64>>, HydroError> {
            let Some(t) = self.table(name)? else {
                return Ok(None);
            };
            let (ar, ai) = (
                t.axis("radiating_dof", self.file)?,
                t.axis("influenced_dof", self.file)?,
            );
            if t.dims.len() != 2 {
                return Err(self.err(format!(
                    "variable {name} has dimensions {:?}, expected two DOF axes",
                    t.dims
                )));
            }
            self.check_len(&t, ar, rad_names.len())?;
            self.check_len(&t, ai, inf_names.len())?;
            let mut m = DMatrix::zeros(n, n);
            let mut idx = vec![0; 2];
            for i in 0..n {
                for j in 0..n {
                    idx[ar] = j;
                    idx[ai] = inf_index[i];
                    let v = t.at(&idx);
                    if !v.is_finite() {
                        return Err(self.err(format!(
                            "{name}[{}, {}] = {v}: not a finite number",
                            rad_names[i], rad_names[j]
                        )));
                    }
                    m[(i, j)] = v;
                }
            }
            Ok(Some(m))
        };
        if added_mass_infinite.is_none() {
            added_mass_infinite = pair("added_mass_infinite_frequency")?;
        }
        if added_mass_zero.is_none() {
            added_mass_zero = pair("added_mass_zero_frequency")?;
        }
        let hydrostatic_stiffness = pair("hydrostatic_stiffness")?;
        let mass = pair("inertia_matrix")?;

        // Excitation, conjugated from exp(-iωt) to exp(+iωt).
        let headings = match self.table("wave_direction")? {
            Some(t) => t.data,
            None => Vec::new(),
        };
        if let Some(b) = headings.iter().find(|b| !b.is_finite()) {
            return Err(self.err(format!("wave_direction = {b}: not a finite angle")));
        }
        let mut excitation = Vec::new();
        let mut exc_headings = Vec::new();
        if !exc_tables.is_empty() {
            if headings.is_empty() {
                return Err(self.err("excitation given but no wave_direction"));
            }
            exc_headings = headings.clone();
            let complex = self.strings("complex")?;
            let (re_i, im_i) = match complex.as_deref() {
                Some(c) => (
                    c.iter().position(|x| x == "re"),
                    c.iter().position(|x| x == "im"),
                ),
                None => (Some(0), Some(1)),
            };
            let (Some(re_i), Some(im_i)) = (re_i, im_i) else {
                return Err(self.err(format!(
                    "variable complex = {complex:?}: expected the labels re and im"
                )));
            };
            for t in &exc_tables {
                let (ac, aw, ab, ai) = (
                    t.axis("complex", self.file)?,
                    t.axis("omega", self.file)?,
                    t.axis("wave_direction", self.file)?,
                    t.axis("influenced_dof", self.file)?,
                );
                if t.dims.len() != 4 {
                    return Err(self.err(format!(
                        "variable {} has dimensions {:?}, expected complex, omega, wave_direction, influenced_dof",
                        t.name, t.dims
                    )));
                }
                self.check_len(t, ac, 2.max(re_i.max(im_i) + 1))?;
                self.check_len(t, aw, omega_all.len())?;
                self.check_len(t, ab, headings.len())?;
                self.check_len(t, ai, inf_names.len())?;
            }
            for (h, beta) in headings.iter().enumerate() {
                let mut per_w = Vec::with_capacity(regular.len());
                for &(w, k) in &regular {
                    let mut v = DVector::from_element(n, Complex64::new(0.0, 0.0));
                    for (i, vi) in v.iter_mut().enumerate() {
                        for t in &exc_tables {
                            let mut idx = vec![0; 4];
                            let (ac, aw, ab, ai) = (
                                t.axis("complex", self.file)?,
                                t.axis("omega", self.file)?,
                                t.axis("wave_direction", self.file)?,
                                t.axis("influenced_dof", self.file)?,
                            );
                            idx[aw] = k;
                            idx[ab] = h;
                            idx[ai] = inf_index[i];
                            idx[ac] = re_i;
                            let re = t.at(&idx);
                            idx[ac] = im_i;
                            let im = t.at(&idx);
                            if !re.is_finite() || !im.is_finite() {
                                return Err(self.err(format!(
                                    "{}[omega={w}, wave_direction={}, {}] = {re}{im:+}i: not a finite number",
                                    t.name, beta, rad_names[i]
                                )));
                            }
                            *vi += Complex64::new(re, -im);
                        }
                    }
                    per_w.push(v);
                }
                excitation.push(per_w);
            }
        }

        // Environment.
        let need = |name: &str| -> Result<f64, HydroError> {
            self.scalar(name)?
                .ok_or_else(|| self.err(format!("no {name} (variable or attribute)")))
        };
        let density = need("rho")?;
        let gravity = need("g")?;
        let h = need("water_depth")?;
        let depth = if h == f64::INFINITY {
            Depth::Infinite
        } else if h.is_finite() && h > 0.0 {
            Depth::Finite(h)
        } else {
            return Err(self.err(format!(
                "water_depth = {h}: must be > 0 m or inf (deep water)"
            )));
        };
        for (name, v) in [("rho", density), ("g", gravity)] {
            if !(v.is_finite() && v > 0.0) {
                return Err(self.err(format!("{name} = {v}: must be a finite number > 0")));
            }
        }
        if let Some(u) = self.scalar("forward_speed")? {
            if u != 0.0 {
                return Err(self.err(format!(
                    "forward_speed = {u} m/s: only zero forward speed is supported"
                )));
            }
        }

        let mut bodies = bodies;
        if bodies.len() == 1 {
            self.body_geometry(&mut bodies[0], density)?;
        }
        let format = match self.nc.format() {
            NcFormat::Classic => "NetCDF classic CDF-1",
            NcFormat::Offset64 => "NetCDF classic CDF-2",
            NcFormat::Cdf5 => "NetCDF CDF-5",
            _ => "NetCDF-4",
        };
        let version = self
            .attr_string("capytaine_version")
            .map(|v| format!(" {v}"))
            .unwrap_or_default();
        let mut missing = Vec::new();
        if hydrostatic_stiffness.is_none() {
            missing.push("hydrostatic_stiffness");
        }
        if mass.is_none() {
            missing.push("inertia_matrix");
        }
        let mut note = if missing.is_empty() {
            String::new()
        } else {
            format!(" (no {}: set to zero)", missing.join(", "))
        };
        if !dropped.is_empty() {
            note.push_str(&format!(
                " (dropped {} frequencies with unsolved NaN values: {:?} rad/s)",
                dropped.len(),
                dropped
            ));
        }
        HydroData {
            bodies,
            dofs,
            omega: regular.iter().map(|r| r.0).collect(),
            added_mass,
            radiation_damping,
            headings: exc_headings,
            excitation,
            added_mass_infinite,
            added_mass_zero,
            hydrostatic_stiffness: hydrostatic_stiffness.unwrap_or_else(|| DMatrix::zeros(n, n)),
            mass: mass.unwrap_or_else(|| DMatrix::zeros(n, n)),
            density,
            gravity,
            depth,
            source: format!("Capytaine{version} dataset, {format}: {}{note}", self.file),
        }
        .validated()
        .map_err(|e| self.err(e.to_string()))
    }

    fn check_len(&self, t: &Table, axis: usize, want: usize) -> Result<(), HydroError> {
        if t.shape[axis] != want {
            return Err(self.err(format!(
                "variable {}: dimension {} has {} entries, expected {want}",
                t.name, t.dims[axis], t.shape[axis]
            )));
        }
        Ok(())
    }

    /// Bodies and DOFs from Capytaine DOF names (`Heave`, or `body__Heave` for several bodies).
    fn parse_dofs(
        &self,
        names: &[String],
        single_name: Option<&str>,
    ) -> Result<(Vec<BodyInfo>, Vec<Dof>), HydroError> {
        if names.is_empty() {
            return Err(self.err("radiating_dof is empty: no degrees of freedom"));
        }
        let mut bodies: Vec<BodyInfo> = Vec::new();
        let mut dofs = Vec::with_capacity(names.len());
        for name in names {
            let (body, mode_name) = match name.rsplit_once("__") {
                Some((b, m)) => (b.to_string(), m),
                None => (
                    single_name
                        .filter(|s| !s.is_empty() && !s.contains('+'))
                        .unwrap_or("body1")
                        .to_string(),
                    name.as_str(),
                ),
            };
            let mode = parse_mode(mode_name).ok_or_else(|| {
                self.err(format!(
                    "DOF {name}: {mode_name} is not a rigid-body mode (Surge, Sway, Heave, Roll, Pitch, Yaw); generalised modes are not supported"
                ))
            })?;
            let b = match bodies.iter().position(|x| x.name == body) {
                Some(b) => b,
                None => {
                    bodies.push(BodyInfo::named(&body));
                    bodies.len() - 1
                }
            };
            let dof = Dof::new(b, mode);
            if dofs.contains(&dof) {
                return Err(self.err(format!("DOF {name} appears twice")));
            }
            dofs.push(dof);
        }
        Ok((bodies, dofs))
    }

    fn body_geometry(&self, body: &mut BodyInfo, density: f64) -> Result<(), HydroError> {
        let point = |name: &str| -> Result<Option<[f64; 3]>, HydroError> {
            let Some(t) = self.table(name)? else {
                return Ok(None);
            };
            if t.data.len() != 3 || t.data.iter().any(|x| !x.is_finite()) {
                return Ok(None);
            }
            Ok(Some([t.data[0], t.data[1], t.data[2]]))
        };
        body.centre_of_gravity = point("center_of_mass")?;
        body.centre_of_buoyancy = point("center_of_buoyancy")?;
        if let Some(r) = point("rotation_center")? {
            body.reference_point = r;
        }
        if let Some(m) = self.scalar("disp_mass")? {
            if m.is_finite() && m > 0.0 {
                body.volume = Some(m / density);
            }
        }
        Ok(())
    }
}

/// The bytes of `data` as a Capytaine-layout NetCDF classic CDF-2 file (module doc).
pub fn capytaine_nc_bytes(data: &HydroData) -> Result<Vec<u8>, HydroError> {
    use netcdf_writer::{NcFileBuilder, NcWriteOptions};
    let data = data.clone().validated()?;
    let werr = |e: netcdf_writer::Error| HydroError::Invalid(format!("NetCDF writer: {e}"));
    let n = data.n();
    let nw = data.omega.len();
    let nb = data.headings.len();
    let names: Vec<String> = data
        .dofs
        .iter()
        .map(|d| {
            let mode = capytaine_mode_name(d.mode);
            if data.bodies.len() <= 1 {
                mode.to_string()
            } else {
                let body = data
                    .bodies
                    .get(d.body)
                    .map(|b| b.name.clone())
                    .unwrap_or_else(|| format!("body{}", d.body + 1));
                format!("{body}__{mode}")
            }
        })
        .collect();
    let body_name = data
        .bodies
        .iter()
        .map(|b| b.name.as_str())
        .collect::<Vec<_>>()
        .join("+");
    let chars = |s: &[String]| s.iter().map(|x| x.len()).max().unwrap_or(1).max(1) as u64;

    let mut b = NcFileBuilder::new();
    let d_omega = b.add_dimension("omega", nw as u64).map_err(werr)?;
    let d_rad = b.add_dimension("radiating_dof", n as u64).map_err(werr)?;
    let d_inf = b.add_dimension("influenced_dof", n as u64).map_err(werr)?;
    let k_dof = chars(&names);
    let d_sdof = b
        .add_dimension(format!("string{k_dof}"), k_dof)
        .map_err(werr)?;
    let k_body = (body_name.len() as u64).max(1);
    let d_sbody = if k_body == k_dof {
        d_sdof
    } else {
        b.add_dimension(format!("string{k_body}"), k_body)
            .map_err(werr)?
    };
    // A zero-length dimension would be the record dimension in NetCDF classic: without
    // excitation data the heading axis and the excitation variables are left out.
    let d_beta = if nb > 0 {
        Some(b.add_dimension("wave_direction", nb as u64).map_err(werr)?)
    } else {
        None
    };
    let d_cplx = b.add_dimension("complex", 2).map_err(werr)?;
    let d_s2 = if k_dof == 2 {
        d_sdof
    } else if k_body == 2 {
        d_sbody
    } else {
        b.add_dimension("string2", 2).map_err(werr)?
    };
    let text = |s: &str| NcAttrValue::Chars(s.to_string());

    // Coordinates along omega.
    let g = data.gravity;
    let k: Vec<f64> = data
        .omega
        .iter()
        .map(|&w| wec_waves::dispersion::wavenumber(w, data.depth, g))
        .collect();
    let coords: [(&str, &str, &str, Vec<f64>); 5] = [
        ("omega", "Angular frequency", "rad/s", data.omega.clone()),
        (
            "freq",
            "Frequency",
            "Hz",
            data.omega
                .iter()
                .map(|w| w / std::f64::consts::TAU)
                .collect(),
        ),
        (
            "period",
            "Period",
            "s",
            data.omega
                .iter()
                .map(|w| std::f64::consts::TAU / w)
                .collect(),
        ),
        ("wavenumber", "Angular wavenumber", "rad/m", k.clone()),
        (
            "wavelength",
            "Wave length",
            "m",
            k.iter().map(|k| std::f64::consts::TAU / k).collect(),
        ),
    ];
    for (name, long, units, values) in coords {
        let v = b.add_variable::<f64>(name, &[d_omega]).map_err(werr)?;
        b.add_variable_attribute(v, "long_name", text(long))
            .map_err(werr)?;
        b.add_variable_attribute(v, "units", text(units))
            .map_err(werr)?;
        b.write_variable(v, &values).map_err(werr)?;
    }
    let coordinates = "body_name forward_speed freq g period rho water_depth wavelength wavenumber";
    let static_coordinates = "body_name forward_speed g rho water_depth";

    // Radiation: added_mass(omega, radiating_dof, influenced_dof) as Capytaine 2.x.
    let table3 = |t: &[DMatrix<f64>]| -> Vec<f64> {
        let mut out = Vec::with_capacity(nw * n * n);
        for m in t {
            for j in 0..n {
                for i in 0..n {
                    out.push(m[(i, j)]);
                }
            }
        }
        out
    };
    for (name, long, table) in [
        ("added_mass", "Added mass", &data.added_mass),
        (
            "radiation_damping",
            "Radiation damping",
            &data.radiation_damping,
        ),
    ] {
        let v = b
            .add_variable::<f64>(name, &[d_omega, d_rad, d_inf])
            .map_err(werr)?;
        b.add_variable_attribute(v, "long_name", text(long))
            .map_err(werr)?;
        b.add_variable_attribute(v, "coordinates", text(coordinates))
            .map_err(werr)?;
        b.write_variable(v, &table3(table)).map_err(werr)?;
    }

    // DOF labels and the body name.
    for (name, long, dim) in [
        ("radiating_dof", "Radiating DOF", d_rad),
        ("influenced_dof", "Influenced DOF", d_inf),
    ] {
        let v = b.add_char_variable(name, &[dim, d_sdof]).map_err(werr)?;
        b.add_variable_attribute(v, "long_name", text(long))
            .map_err(werr)?;
        b.add_variable_attribute(v, "_Encoding", text("utf-8"))
            .map_err(werr)?;
        b.write_char_variable_strings(v, &names).map_err(werr)?;
    }
    let v = b.add_char_variable("body_name", &[d_sbody]).map_err(werr)?;
    b.add_variable_attribute(v, "_Encoding", text("utf-8"))
        .map_err(werr)?;
    b.write_char_variable(v, body_name.as_bytes())
        .map_err(werr)?;

    // Static matrices (influenced_dof, radiating_dof), and A(∞), A(0).
    let matrix_ir = |m: &DMatrix<f64>| -> Vec<f64> {
        let mut out = Vec::with_capacity(n * n);
        for i in 0..n {
            for j in 0..n {
                out.push(m[(i, j)]);
            }
        }
        out
    };
    for (name, long, m) in [
        ("inertia_matrix", "Inertia matrix", &data.mass),
        (
            "hydrostatic_stiffness",
            "Hydrostatic stiffness",
            &data.hydrostatic_stiffness,
        ),
    ] {
        let v = b.add_variable::<f64>(name, &[d_inf, d_rad]).map_err(werr)?;
        b.add_variable_attribute(v, "long_name", text(long))
            .map_err(werr)?;
        b.add_variable_attribute(v, "coordinates", text(static_coordinates))
            .map_err(werr)?;
        b.write_variable(v, &matrix_ir(m)).map_err(werr)?;
    }
    for (name, long, m) in [
        (
            "added_mass_infinite_frequency",
            "Added mass at infinite frequency",
            &data.added_mass_infinite,
        ),
        (
            "added_mass_zero_frequency",
            "Added mass at zero frequency",
            &data.added_mass_zero,
        ),
    ] {
        if let Some(m) = m {
            let v = b.add_variable::<f64>(name, &[d_rad, d_inf]).map_err(werr)?;
            b.add_variable_attribute(v, "long_name", text(long))
                .map_err(werr)?;
            // (radiating j, influenced i) order: the transpose of matrix_ir.
            b.write_variable(v, &matrix_ir(&m.transpose()))
                .map_err(werr)?;
        }
    }

    // Excitation in Capytaine's exp(-iωt): the conjugate of ours.
    if let Some(d_beta) = d_beta {
        let v = b
            .add_variable::<f64>("wave_direction", &[d_beta])
            .map_err(werr)?;
        b.add_variable_attribute(v, "long_name", text("Wave direction"))
            .map_err(werr)?;
        b.add_variable_attribute(v, "units", text("rad"))
            .map_err(werr)?;
        b.write_variable(v, &data.headings).map_err(werr)?;
        let mut exc = Vec::with_capacity(2 * nw * nb * n);
        for part in 0..2 {
            for w in 0..nw {
                for h in 0..nb {
                    for i in 0..n {
                        let c = data.excitation[h][w][i];
                        exc.push(if part == 0 { c.re } else { -c.im });
                    }
                }
            }
        }
        let v = b
            .add_variable::<f64>("excitation_force", &[d_cplx, d_omega, d_beta, d_inf])
            .map_err(werr)?;
        b.add_variable_attribute(v, "long_name", text("Excitation force"))
            .map_err(werr)?;
        b.add_variable_attribute(v, "coordinates", text(coordinates))
            .map_err(werr)?;
        b.write_variable(v, &exc).map_err(werr)?;
    }
    let v = b
        .add_char_variable("complex", &[d_cplx, d_s2])
        .map_err(werr)?;
    b.add_variable_attribute(v, "_Encoding", text("utf-8"))
        .map_err(werr)?;
    b.write_char_variable_strings(v, &["re", "im"])
        .map_err(werr)?;

    // Environment.
    let depth = data.depth.finite().unwrap_or(f64::INFINITY);
    for (name, value) in [
        ("g", data.gravity),
        ("rho", data.density),
        ("water_depth", depth),
        ("forward_speed", 0.0),
    ] {
        let v = b.add_variable::<f64>(name, &[]).map_err(werr)?;
        b.write_variable(v, &[value]).map_err(werr)?;
    }
    b.add_attribute("source", text(&data.source))
        .map_err(werr)?;
    b.add_attribute(
        "written_by",
        text(concat!("wec-hydro ", env!("CARGO_PKG_VERSION"))),
    )
    .map_err(werr)?;
    let (_, bytes) = b.to_vec(NcWriteOptions::offset64()).map_err(werr)?;
    Ok(bytes)
}

/// Write `data` as a Capytaine-layout NetCDF classic (CDF-2) file at `path`, atomically
/// (a temporary file renamed over `path`; on error `path` is untouched).
pub fn write_capytaine_nc(data: &HydroData, path: &Path) -> Result<(), HydroError> {
    let bytes = capytaine_nc_bytes(data)?;
    crate::io::write_bytes_atomic(path, &bytes)
}
