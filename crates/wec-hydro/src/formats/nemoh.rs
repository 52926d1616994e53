//! Reader of NEMOH v2 and v3 results (a NEMOH working directory) into [`HydroData`].
//!
//! Files used, all text (layouts learnt from the files NEMOH 2.3 and 3.0.2 write):
//!
//! | file | content |
//! |---|---|
//! | `Nemoh.cal` | ρ, g, depth (0 = infinite), wave measurement point, bodies (mesh name, DOF and force definitions: type 1 translation along a unit vector, type 2 rotation about an axis through a point), the frequency list (v2: `N ωmin ωmax` in rad/s; v3: `type N min max`, type 1 rad/s, 2 Hz, 3 s), headings `N βmin βmax` [deg], and in v3 the output frequency type of the result files |
//! | `Results/RadiationCoefficients.tec` | one Tecplot zone per motion DOF `j`, rows `ω A_1j B_1j A_2j B_2j …` over the force DOFs `i`: `A_ij` [kg…], `B_ij` [kg/s…], dimensional |
//! | `Results/ExcitationForce.tec`, `DiffractionForce.tec`, `FKForce.tec` | one zone per heading, rows `ω |F_1| arg F_1 …` [N/m, N·m/m; rad] |
//! | `Mesh/KH.dat` (`KH_0.dat`, `KH_1.dat` … for several bodies) | 6 × 6 hydrostatic stiffness of each body |
//! | `Mesh/Hydrostatics.dat` (`Hydrostatics_0.dat` …) | centre of buoyancy `XF YF ZF`, of gravity `XG YG ZG`, displaced volume, (v3) mass |
//! | v3 `results/CM.dat`, `CA.dat` | added mass and damping per frequency as n × n blocks; read only when `RadiationCoefficients.tec` is absent |
//!
//! Directory names are matched case-insensitively (`Mesh`/`mesh`, `Results`/`results`).
//!
//! **Conventions.** NEMOH's time factor is `exp(−iωt)`: a force `|F| cos(ωt − φ)`… is printed
//! as `|F|, φ` with `F = |F| e^{iφ}` the amplitude of `e^{−iωt}`. This crate's factor is
//! `exp(+iωt)` (MODEL.md §0), so the excitation is conjugated: `Γ = |F| e^{−iφ}`. A and B are
//! real and the same in both conventions. NEMOH takes excitation phases relative to the wave
//! elevation at the measurement point `(XEFF, YEFF)`; they are moved to the origin with
//! `Γ₀ = Γ_P e^{−ik(x_P cos β + y_P sin β)}` (an incident wave `η = A e^{−ik(x cos β + y sin β)}`).
//! The tests check the convention against physics: the low-frequency heave excitation tends
//! to `ρ g S` with zero phase, the surge excitation leads the elevation by π/2 (`+iω` times
//! the fluid acceleration), and Haskind's relation holds.
//!
//! Rotations and moments are about the point given on the body's rotation DOF lines
//! ([`BodyInfo::reference_point`]). NEMOH writes no mass matrix: the mass is ρV (or v3's
//! `Mass`) on the translations and zero on the rotations — supply the inertia downstream when
//! rotations are active. NEMOH's `IRF.tec` (written even when the IRF option is off, then with
//! meaningless A(∞)) is not used, so A(∞) is left unknown.

use std::path::{Path, PathBuf};

use nalgebra::{DMatrix, DVector};
use num_complex::Complex64;
use wec_waves::Depth;

use super::text::{count, leading_numbers, parse_error, parse_tecplot, read_text_bounded, real};
use crate::data::HydroData;
use crate::dof::{BodyInfo, Dof, Mode};
use crate::error::HydroError;
use crate::wamit::ExcitationKind;

/// Frequency unit of NEMOH's lists and result files (v3's `Freq type`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum NemohFrequency {
    /// ω [rad/s] (type 1; the only unit of v2).
    RadPerSecond,
    /// f [Hz] (type 2).
    Hertz,
    /// Period T [s] (type 3).
    Period,
}

impl NemohFrequency {
    fn from_code(path: &Path, line: usize, code: f64) -> Result<Self, HydroError> {
        match code as i64 {
            1 if code == 1.0 => Ok(NemohFrequency::RadPerSecond),
            2 if code == 2.0 => Ok(NemohFrequency::Hertz),
            3 if code == 3.0 => Ok(NemohFrequency::Period),
            _ => Err(parse_error(
                path,
                line,
                format!("frequency type {code} is out of range: 1 (rad/s), 2 (Hz) or 3 (s)"),
            )),
        }
    }

    /// ω [rad/s] of a value in this unit.
    pub fn to_omega(self, v: f64) -> f64 {
        match self {
            NemohFrequency::RadPerSecond => v,
            NemohFrequency::Hertz => std::f64::consts::TAU * v,
            NemohFrequency::Period => std::f64::consts::TAU / v,
        }
    }
}

/// One DOF or force line of `Nemoh.cal`.
#[derive(Clone, Copy, Debug, PartialEq)]
struct CalDof {
    mode: Mode,
    point: [f64; 3],
}

#[derive(Clone, Debug)]
struct CalBody {
    name: String,
    dofs: Vec<CalDof>,
}

/// What the reader takes from `Nemoh.cal`.
#[derive(Clone, Debug)]
struct NemohCal {
    density: f64,
    gravity: f64,
    depth: Depth,
    measurement_point: [f64; 2],
    bodies: Vec<CalBody>,
    n_frequencies: usize,
    headings_deg: Vec<f64>,
    output_frequency: NemohFrequency,
    version3: bool,
}

fn parse_dof(path: &Path, line: usize, s: &str, what: &str) -> Result<CalDof, HydroError> {
    let v = leading_numbers(s);
    if v.len() < 7 {
        return Err(parse_error(
            path,
            line,
            format!(
                "{what}: expected 7 numbers (type, direction x y z, point x y z), found {}",
                v.len()
            ),
        ));
    }
    let dir = [v[1], v[2], v[3]];
    let axis = (0..3)
        .find(|&a| (dir[a] - 1.0).abs() < 1e-9 && (0..3).all(|b| b == a || dir[b].abs() < 1e-9));
    let Some(axis) = axis else {
        return Err(parse_error(
            path,
            line,
            format!(
                "{what}: direction ({}, {}, {}) is not a coordinate axis (generalised modes are \
                 not supported)",
                dir[0], dir[1], dir[2]
            ),
        ));
    };
    let mode = match v[0] {
        1.0 => Mode::ALL[axis],
        2.0 => Mode::ALL[3 + axis],
        t => {
            return Err(parse_error(
                path,
                line,
                format!("{what}: type {t} is out of range: 1 (translation) or 2 (rotation)"),
            ))
        }
    };
    Ok(CalDof {
        mode,
        point: [v[4], v[5], v[6]],
    })
}

struct Cursor<'a> {
    path: &'a Path,
    values: &'a [(usize, &'a str)],
    pos: usize,
}

impl<'a> Cursor<'a> {
    fn next(&mut self, what: &str) -> Result<(usize, &'a str), HydroError> {
        let v = self.values.get(self.pos).copied().ok_or_else(|| {
            parse_error(self.path, 0, format!("file ends before the {what} line"))
        })?;
        self.pos += 1;
        Ok(v)
    }

    fn numbers(&mut self, what: &str, min: usize) -> Result<(usize, Vec<f64>), HydroError> {
        let (line, s) = self.next(what)?;
        let v = leading_numbers(s);
        if v.len() < min {
            return Err(parse_error(
                self.path,
                line,
                format!(
                    "{what}: expected {min} number(s), found '{}'",
                    super::text::shorten(s.trim())
                ),
            ));
        }
        Ok((line, v))
    }
}

fn parse_cal(path: &Path) -> Result<NemohCal, HydroError> {
    let text = read_text_bounded(path)?;
    // Value lines in order; lines starting with "---" are section titles.
    let values: Vec<(usize, &str)> = text
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty() && !l.trim_start().starts_with("---"))
        .map(|(k, l)| (k + 1, l))
        .collect();
    let mut cur = Cursor {
        path,
        values: &values,
        pos: 0,
    };
    let cur = &mut cur;
    let (l, v) = cur.numbers("density (RHO)", 1)?;
    let density = v[0];
    if density.is_nan() || density <= 0.0 {
        return Err(parse_error(
            path,
            l,
            format!("RHO = {density} is out of range: > 0 kg/m^3"),
        ));
    }
    let (l, v) = cur.numbers("gravity (G)", 1)?;
    let gravity = v[0];
    if gravity.is_nan() || gravity <= 0.0 {
        return Err(parse_error(
            path,
            l,
            format!("G = {gravity} is out of range: > 0 m/s^2"),
        ));
    }
    let (l, v) = cur.numbers("water depth", 1)?;
    let depth = match v[0] {
        0.0 => Depth::Infinite,
        h if h > 0.0 => Depth::Finite(h),
        h => {
            return Err(parse_error(
                path,
                l,
                format!("DEPTH = {h} is out of range: > 0 m, or 0 for infinite depth"),
            ))
        }
    };
    let (_, v) = cur.numbers("wave measurement point (XEFF YEFF)", 2)?;
    let measurement_point = [v[0], v[1]];
    let (l, v) = cur.numbers("number of bodies", 1)?;
    let n_bodies = count(path, l, &v[0].to_string(), "number of bodies")?;
    if n_bodies == 0 || n_bodies > 1000 {
        return Err(parse_error(
            path,
            l,
            format!("number of bodies {n_bodies} is out of range: 1 … 1000"),
        ));
    }
    let mut bodies = Vec::new();
    for b in 0..n_bodies {
        let (l, s) = cur.next("mesh file name")?;
        let file = s.split_whitespace().next().unwrap_or("");
        let stem = file.rsplit(['/', '\\']).next().unwrap_or(file);
        let stem = stem.rsplit_once('.').map_or(stem, |(a, _)| a);
        let name = if stem.is_empty() {
            format!("body{}", b + 1)
        } else {
            stem.to_string()
        };
        let _ = l;
        cur.numbers("number of points and panels", 2)?;
        let (l, v) = cur.numbers("number of degrees of freedom", 1)?;
        let nd = count(path, l, &v[0].to_string(), "number of degrees of freedom")?;
        if nd > 6 {
            return Err(parse_error(
                path,
                l,
                format!("{nd} degrees of freedom: at most 6 rigid-body modes are supported"),
            ));
        }
        let mut dofs: Vec<CalDof> = Vec::new();
        for _ in 0..nd {
            let (l, s) = cur.next("degree of freedom")?;
            let d = parse_dof(path, l, s, "degree of freedom")?;
            if dofs.iter().any(|x| x.mode == d.mode) {
                return Err(parse_error(
                    path,
                    l,
                    format!("{} appears twice in body {}", d.mode, b + 1),
                ));
            }
            dofs.push(d);
        }
        let (l, v) = cur.numbers("number of generalised forces", 1)?;
        let nf = count(path, l, &v[0].to_string(), "number of generalised forces")?;
        if nf != nd {
            return Err(parse_error(
                path,
                l,
                format!("{nf} forces for {nd} degrees of freedom: forces must match the DOFs"),
            ));
        }
        for (k, dof) in dofs.iter().enumerate().take(nf) {
            let (l, s) = cur.next("generalised force")?;
            let f = parse_dof(path, l, s, "generalised force")?;
            if f.mode != dof.mode {
                return Err(parse_error(
                    path,
                    l,
                    format!(
                        "force {} is {} but DOF {} is {}: forces must match the DOFs",
                        k + 1,
                        f.mode,
                        k + 1,
                        dof.mode
                    ),
                ));
            }
        }
        let (l, v) = cur.numbers("number of lines of additional information", 1)?;
        let na = count(
            path,
            l,
            &v[0].to_string(),
            "number of lines of additional information",
        )?;
        for _ in 0..na {
            cur.next("additional information")?;
        }
        bodies.push(CalBody { name, dofs });
    }
    let (l, v) = cur.numbers("wave frequencies", 3)?;
    let (version3, input_unit, nw_tok) = if v.len() >= 4 {
        (true, NemohFrequency::from_code(path, l, v[0])?, v[1])
    } else {
        (false, NemohFrequency::RadPerSecond, v[0])
    };
    let _ = input_unit;
    let n_frequencies = count(path, l, &nw_tok.to_string(), "number of wave frequencies")?;
    if n_frequencies == 0 {
        return Err(parse_error(
            path,
            l,
            "number of wave frequencies must be >= 1",
        ));
    }
    let (l, v) = cur.numbers("wave directions", 3)?;
    let nb = count(path, l, &v[0].to_string(), "number of wave directions")?;
    if nb == 0 || nb > 100_000 {
        return Err(parse_error(
            path,
            l,
            format!("number of wave directions {nb} is out of range: 1 … 100000"),
        ));
    }
    let headings_deg: Vec<f64> = (0..nb)
        .map(|i| {
            if nb == 1 {
                v[1]
            } else {
                v[1] + (v[2] - v[1]) * i as f64 / (nb - 1) as f64
            }
        })
        .collect();
    // Post-processing: IRF, pressure, Kochin, free surface, then in v3 RAO and the output
    // frequency type.
    let post: Vec<(usize, &str)> = values[cur.pos..].iter().copied().take(6).collect();
    let output_frequency = match (version3, post.get(5)) {
        (true, Some(&(l, s))) => match leading_numbers(s).first() {
            Some(&c) => NemohFrequency::from_code(path, l, c)?,
            None => NemohFrequency::RadPerSecond,
        },
        _ => NemohFrequency::RadPerSecond,
    };
    Ok(NemohCal {
        density,
        gravity,
        depth,
        measurement_point,
        bodies,
        n_frequencies,
        headings_deg,
        output_frequency,
        version3,
    })
}

/// The child of `dir` named `name`, compared case-insensitively (exact match first).
fn child_ci(dir: &Path, name: &str) -> Option<PathBuf> {
    let exact = dir.join(name);
    if exact.exists() {
        return Some(exact);
    }
    std::fs::read_dir(dir)
        .ok()?
        .filter_map(|e| e.ok())
        .find_map(|e| {
            e.file_name()
                .to_str()
                .filter(|n| n.eq_ignore_ascii_case(name))
                .map(|_| e.path())
        })
}

/// The NEMOH working directory of `path`: the directory itself, or the one holding a
/// `Nemoh.cal` given directly.
pub fn nemoh_dir(path: &Path) -> PathBuf {
    if path.is_dir() {
        path.to_path_buf()
    } else {
        path.parent()
            .map_or_else(|| PathBuf::from("."), Path::to_path_buf)
    }
}

/// A 6 × 6 matrix of `KH.dat`.
fn read_kh(path: &Path) -> Result<DMatrix<f64>, HydroError> {
    let text = read_text_bounded(path)?;
    let mut rows = Vec::new();
    for (k, l) in text.lines().enumerate() {
        let toks: Vec<&str> = l.split_whitespace().collect();
        if toks.is_empty() {
            continue;
        }
        if rows.len() == 6 {
            return Err(parse_error(
                path,
                k + 1,
                "more than 6 rows in a 6 x 6 stiffness matrix",
            ));
        }
        if toks.len() != 6 {
            return Err(parse_error(
                path,
                k + 1,
                format!("expected 6 numbers, found {}", toks.len()),
            ));
        }
        let r: Result<Vec<f64>, _> = toks
            .iter()
            .map(|t| real(path, k + 1, t, "stiffness"))
            .collect();
        rows.push(r?);
    }
    if rows.len() != 6 {
        return Err(parse_error(
            path,
            0,
            format!("{} rows: a 6 x 6 stiffness matrix has 6", rows.len()),
        ));
    }
    Ok(DMatrix::from_fn(6, 6, |i, j| rows[i][j]))
}

/// `Hydrostatics.dat`: centre of buoyancy, of gravity, volume, mass.
struct Hydrostatics {
    cob: [f64; 3],
    cog: [f64; 3],
    volume: f64,
    mass: Option<f64>,
}

fn read_hydrostatics_dat(path: &Path) -> Result<Hydrostatics, HydroError> {
    let text = read_text_bounded(path)?;
    let mut cob = [f64::NAN; 3];
    let mut cog = [f64::NAN; 3];
    let mut volume = None;
    let mut mass = None;
    for (k, l) in text.lines().enumerate() {
        let line = k + 1;
        // "XF =   0.000 - XG =   0.000"
        let parts: Vec<&str> = l.split('=').collect();
        let key = |i: usize| {
            parts
                .get(i)
                .map(|s| s.split_whitespace().last().unwrap_or(""))
                .unwrap_or("")
        };
        let value = |i: usize| -> Result<f64, HydroError> {
            let tok = parts
                .get(i + 1)
                .and_then(|s| s.split_whitespace().next())
                .unwrap_or("");
            real(path, line, tok, key(i))
        };
        for i in 0..parts.len().saturating_sub(1) {
            let name = key(i);
            let axis = match name.as_bytes().first() {
                Some(b'X') => 0,
                Some(b'Y') => 1,
                Some(b'Z') => 2,
                _ => 3,
            };
            match (name.get(1..), axis) {
                (Some("F"), a) if a < 3 => cob[a] = value(i)?,
                (Some("G"), a) if a < 3 => cog[a] = value(i)?,
                _ if name.eq_ignore_ascii_case("Displacement") => volume = Some(value(i)?),
                _ if name.eq_ignore_ascii_case("Mass") => mass = Some(value(i)?),
                _ => {}
            }
        }
    }
    let volume = volume.ok_or_else(|| parse_error(path, 0, "no 'Displacement =' line"))?;
    if volume.is_nan() || volume <= 0.0 {
        return Err(parse_error(
            path,
            0,
            format!("Displacement = {volume} is out of range: > 0 m^3"),
        ));
    }
    Ok(Hydrostatics {
        cob,
        cog,
        volume,
        mass,
    })
}

/// Added mass and damping from v3's `CM.dat` and `CA.dat`: `Nb de frequency : N`, then per
/// frequency a line with ω and `n` rows of `n` numbers (row = force DOF, column = motion DOF).
fn read_cm_ca(path: &Path, n: usize) -> Result<(Vec<f64>, Vec<DMatrix<f64>>), HydroError> {
    let text = read_text_bounded(path)?;
    let mut toks = text
        .lines()
        .enumerate()
        .skip(1)
        .flat_map(|(k, l)| l.split_whitespace().map(move |t| (k + 1, t)));
    let mut omega = Vec::new();
    let mut mats = Vec::new();
    while let Some((l, t)) = toks.next() {
        omega.push(real(path, l, t, "frequency")?);
        let mut m = DMatrix::zeros(n, n);
        for i in 0..n {
            for j in 0..n {
                let (l, t) = toks
                    .next()
                    .ok_or_else(|| parse_error(path, l, "file ends inside a matrix"))?;
                m[(i, j)] = real(path, l, t, "coefficient")?;
            }
        }
        mats.push(m);
    }
    Ok((omega, mats))
}

/// Read a NEMOH v2 or v3 working directory (or its `Nemoh.cal`) into a [`HydroData`] over
/// the DOFs listed in `Nemoh.cal`; `excitation` picks `ExcitationForce.tec` (total),
/// `FKForce.tec` or `DiffractionForce.tec`. See the module docs for the conventions.
pub fn read_nemoh(path: &Path, excitation: ExcitationKind) -> Result<HydroData, HydroError> {
    let dir = nemoh_dir(path);
    let cal_path = if path.is_dir() {
        child_ci(&dir, "Nemoh.cal").ok_or_else(|| {
            parse_error(
                path,
                0,
                "no Nemoh.cal in this directory: not a NEMOH working directory",
            )
        })?
    } else {
        path.to_path_buf()
    };
    let cal = parse_cal(&cal_path)?;
    let results = child_ci(&dir, "Results")
        .ok_or_else(|| parse_error(&dir, 0, "no Results (or results) directory"))?;
    let mesh = child_ci(&dir, "Mesh")
        .ok_or_else(|| parse_error(&dir, 0, "no Mesh (or mesh) directory"))?;
    // Global DOF list.
    let mut dofs = Vec::new();
    let mut points = Vec::new();
    for (b, body) in cal.bodies.iter().enumerate() {
        for d in &body.dofs {
            dofs.push(Dof::new(b, d.mode));
            points.push(d.point);
        }
    }
    let n = dofs.len();
    if n == 0 {
        return Err(parse_error(
            &cal_path,
            0,
            "no degrees of freedom in any body",
        ));
    }
    let unit = cal.output_frequency;
    let to_omega = |p: &Path, l: usize, v: f64| -> Result<f64, HydroError> {
        let w = unit.to_omega(v);
        if w.is_finite() && w > 0.0 {
            Ok(w)
        } else {
            Err(parse_error(
                p,
                l,
                format!("frequency {v} gives no positive ω"),
            ))
        }
    };
    // Radiation.
    let rad_path = child_ci(&results, "RadiationCoefficients.tec");
    let (omega_file, added_mass, damping) = if let Some(rp) = rad_path {
        let tec = parse_tecplot(&rp, &read_text_bounded(&rp)?)?;
        if tec.variables.len() != 1 + 2 * n {
            return Err(parse_error(
                &rp,
                1,
                format!(
                    "{} variables; {} DOFs need 1 + 2 x {n}",
                    tec.variables.len(),
                    n
                ),
            ));
        }
        if tec.zones.len() != n {
            return Err(parse_error(
                &rp,
                0,
                format!("{} zones; one per DOF ({n}) expected", tec.zones.len()),
            ));
        }
        let nw = tec.zones[0].rows.len();
        if nw != cal.n_frequencies {
            return Err(parse_error(
                &rp,
                tec.zones[0].line,
                format!("{nw} frequencies but Nemoh.cal lists {}", cal.n_frequencies),
            ));
        }
        let mut omega = Vec::with_capacity(nw);
        for (l, r) in &tec.zones[0].rows {
            omega.push(to_omega(&rp, *l, r[0])?);
        }
        let mut a = vec![DMatrix::zeros(n, n); nw];
        let mut b = vec![DMatrix::zeros(n, n); nw];
        for (j, z) in tec.zones.iter().enumerate() {
            if z.rows.len() != nw {
                return Err(parse_error(
                    &rp,
                    z.line,
                    format!(
                        "zone '{}' has {} rows, zone 1 has {nw}",
                        z.title,
                        z.rows.len()
                    ),
                ));
            }
            for (k, (l, r)) in z.rows.iter().enumerate() {
                let w = to_omega(&rp, *l, r[0])?;
                if (w - omega[k]).abs() > 1e-6 * omega[k] {
                    return Err(parse_error(
                        &rp,
                        *l,
                        format!("frequency {} differs from zone 1's {}", r[0], omega[k]),
                    ));
                }
                for i in 0..n {
                    a[k][(i, j)] = r[1 + 2 * i];
                    b[k][(i, j)] = r[2 + 2 * i];
                }
            }
        }
        (omega, a, b)
    } else {
        let cm = child_ci(&results, "CM.dat");
        let ca = child_ci(&results, "CA.dat");
        let (Some(cm), Some(ca)) = (cm, ca) else {
            return Err(parse_error(
                &results,
                0,
                "no RadiationCoefficients.tec (nor CM.dat and CA.dat)",
            ));
        };
        let (w1, a) = read_cm_ca(&cm, n)?;
        let (w2, b) = read_cm_ca(&ca, n)?;
        if w1.len() != w2.len()
            || w1
                .iter()
                .zip(&w2)
                .any(|(x, y)| (x - y).abs() > 1e-6 * x.abs())
        {
            return Err(parse_error(
                &ca,
                0,
                format!("frequencies differ from {}", cm.display()),
            ));
        }
        let mut omega = Vec::new();
        for &v in &w1 {
            omega.push(to_omega(&cm, 0, v)?);
        }
        (omega, a, b)
    };
    let nw = omega_file.len();
    // Excitation.
    let exc_name = match excitation {
        ExcitationKind::Total => "ExcitationForce.tec",
        ExcitationKind::FroudeKrylov => "FKForce.tec",
        ExcitationKind::Scattering => "DiffractionForce.tec",
    };
    let ep = child_ci(&results, exc_name)
        .ok_or_else(|| parse_error(&results, 0, format!("no {exc_name}")))?;
    let tec = parse_tecplot(&ep, &read_text_bounded(&ep)?)?;
    if tec.variables.len() != 1 + 2 * n {
        return Err(parse_error(
            &ep,
            1,
            format!(
                "{} variables; {} DOFs need 1 + 2 x {n}",
                tec.variables.len(),
                n
            ),
        ));
    }
    let nb = cal.headings_deg.len();
    if tec.zones.len() != nb {
        return Err(parse_error(
            &ep,
            0,
            format!(
                "{} zones; one per heading ({nb} in Nemoh.cal) expected",
                tec.zones.len()
            ),
        ));
    }
    let headings: Vec<f64> = cal.headings_deg.iter().map(|d| d.to_radians()).collect();
    let mut exc = vec![vec![DVector::zeros(n); nw]; nb];
    for (h, z) in tec.zones.iter().enumerate() {
        if z.rows.len() != nw {
            return Err(parse_error(
                &ep,
                z.line,
                format!(
                    "zone '{}' has {} rows for {nw} frequencies",
                    z.title,
                    z.rows.len()
                ),
            ));
        }
        let beta = headings[h];
        for (k, (l, r)) in z.rows.iter().enumerate() {
            let w = to_omega(&ep, *l, r[0])?;
            if (w - omega_file[k]).abs() > 1e-5 * omega_file[k] {
                return Err(parse_error(
                    &ep,
                    *l,
                    format!(
                        "frequency {} differs from the radiation file's {}",
                        r[0], omega_file[k]
                    ),
                ));
            }
            let [xp, yp] = cal.measurement_point;
            let shift = if xp != 0.0 || yp != 0.0 {
                let kw = wec_waves::dispersion::wavenumber(w, cal.depth, cal.gravity);
                Complex64::from_polar(1.0, -kw * (xp * beta.cos() + yp * beta.sin()))
            } else {
                Complex64::new(1.0, 0.0)
            };
            for i in 0..n {
                // exp(-iωt) → exp(+iωt): conjugate.
                exc[h][k][i] = Complex64::from_polar(r[1 + 2 * i], -r[2 + 2 * i]) * shift;
            }
        }
    }
    // Sort by ascending ω (period output is descending).
    let mut idx: Vec<usize> = (0..nw).collect();
    idx.sort_by(|&a, &b| omega_file[a].total_cmp(&omega_file[b]));
    let omega: Vec<f64> = idx.iter().map(|&k| omega_file[k]).collect();
    let added_mass = idx.iter().map(|&k| added_mass[k].clone()).collect();
    let radiation_damping = idx.iter().map(|&k| damping[k].clone()).collect();
    let excitation_sorted = exc
        .into_iter()
        .map(|e| idx.iter().map(|&k| e[k].clone()).collect())
        .collect();
    // Hydrostatics per body.
    let nbod = cal.bodies.len();
    let mut stiffness = DMatrix::zeros(n, n);
    let mut mass = DMatrix::zeros(n, n);
    let mut bodies = Vec::new();
    let mut offset = 0;
    for (b, body) in cal.bodies.iter().enumerate() {
        let pick = |single: &str, stem: &str| -> Option<PathBuf> {
            if nbod == 1 {
                child_ci(&mesh, single).or_else(|| child_ci(&mesh, &format!("{stem}_0.dat")))
            } else {
                child_ci(&mesh, &format!("{stem}_{b}.dat"))
            }
        };
        let kh_path = pick("KH.dat", "KH")
            .ok_or_else(|| parse_error(&mesh, 0, format!("no KH file for body {}", b + 1)))?;
        let kh = read_kh(&kh_path)?;
        let hs_path = pick("Hydrostatics.dat", "Hydrostatics").ok_or_else(|| {
            parse_error(&mesh, 0, format!("no Hydrostatics file for body {}", b + 1))
        })?;
        let hs = read_hydrostatics_dat(&hs_path)?;
        let body_mass = hs
            .mass
            .filter(|m| *m > 0.0)
            .unwrap_or(cal.density * hs.volume);
        for (p, dp) in body.dofs.iter().enumerate() {
            for (q, dq) in body.dofs.iter().enumerate() {
                stiffness[(offset + p, offset + q)] = kh[(dp.mode.index(), dq.mode.index())];
            }
            if !dp.mode.is_rotation() {
                mass[(offset + p, offset + p)] = body_mass;
            }
        }
        let reference_point = body
            .dofs
            .iter()
            .find(|d| d.mode.is_rotation())
            .map_or([0.0; 3], |d| d.point);
        let finite = |p: [f64; 3]| p.iter().all(|x| x.is_finite()).then_some(p);
        bodies.push(BodyInfo {
            name: body.name.clone(),
            volume: Some(hs.volume),
            centre_of_gravity: finite(hs.cog),
            centre_of_buoyancy: finite(hs.cob),
            reference_point,
        });
        offset += body.dofs.len();
    }
    let _ = points;
    let source = format!(
        "NEMOH {} {} ({}, {exc_name}), rho = {} kg/m^3, g = {} m/s^2; no rotational inertia",
        if cal.version3 { "v3" } else { "v2" },
        dir.display(),
        "RadiationCoefficients.tec",
        cal.density,
        cal.gravity
    );
    HydroData {
        bodies,
        dofs,
        omega,
        added_mass,
        radiation_damping,
        headings,
        excitation: excitation_sorted,
        added_mass_infinite: None,
        added_mass_zero: None,
        hydrostatic_stiffness: stiffness,
        mass,
        density: cal.density,
        gravity: cal.gravity,
        depth: cal.depth,
        source,
    }
    .validated()
    .map_err(|e| HydroError::Invalid(format!("{}: {e}", dir.display())))
}
