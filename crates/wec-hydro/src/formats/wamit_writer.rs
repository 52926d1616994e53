//! Writer of WAMIT outputs, so that WEC-Sim's BEMIO (which parses `prefix.out`) and the
//! post-processors of WAMIT's numeric files (`.1`, `.3`, `.hst`, `.mmx`) can use any
//! [`HydroData`], e.g. the output of `wec bem`.
//!
//! Values are nondimensionalised as WAMIT does (see [`crate::wamit`] for the table; length
//! scale `ULEN = 1 m`, so only ρ, g and ω enter): `Ā = A/ρ`, `B̄ = B/(ρω)`, `X̄ = Γ/(ρg)`,
//! `C̄ = C/(ρg)`, `M̄ = M/ρ`. The first column is the wave period [s] (`IPEROUT = 1`), with the
//! rows `PER = −1` (A(0)) and `PER = 0` (A(∞)) when known. Phases are in degrees relative to
//! the incident-wave elevation at the origin with time factor `exp(+iωt)` — WAMIT's and this
//! crate's convention, so nothing is conjugated. Numbers are printed as WAMIT prints them
//! (`E13.6`: 7 significant digits), except the phases of the `.out` excitation table, which
//! get four decimals instead of WAMIT's integer degrees.
//!
//! WAMIT files carry no density: read them back with the density they were written with
//! (`ReadOptions::density`); the `.out` header states it in its title line. Body `b`'s mode
//! `m` is WAMIT mode `6b + m`; DOFs absent from the data are absent from the files (a reader
//! takes them as zero). The `.out` holds what BEMIO's `readWAMIT` and this crate's reader use:
//! body names (as `name.gdf`), gravity, length scale, depth, per body `XBODY…`, volumes,
//! centres of buoyancy and gravity, the hydrostatic coefficients, then per period the added
//! mass and damping and the diffraction exciting forces per heading.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use crate::data::HydroData;
use crate::error::HydroError;
use crate::wamit::{exponent_k, exponent_m, exponent_m_pair};
use wec_waves::Depth;

fn with_ext(prefix: &Path, ext: &str) -> PathBuf {
    let mut s = prefix.as_os_str().to_owned();
    s.push(".");
    s.push(ext);
    PathBuf::from(s)
}

fn e(x: f64) -> String {
    // Fortran-like E13.6 of Rust's exponent form: 1.234567E+02.
    let s = format!("{:.6E}", x);
    match s.split_once('E') {
        Some((m, ex)) => {
            let v: i32 = ex.parse().unwrap_or(0);
            format!("{m}E{}{:02}", if v < 0 { '-' } else { '+' }, v.abs())
        }
        None => s,
    }
}

/// The WAMIT texts of `data`: (`.1`, `.3`, `.hst`, `.mmx`, `.out`).
pub fn wamit_texts(data: &HydroData, name: &str) -> Result<[String; 5], HydroError> {
    let rho = data.density;
    let g = data.gravity;
    let n = data.n();
    let modes: Vec<usize> = data.dofs.iter().map(|d| d.wamit_index()).collect();
    let n_bodies = data.dofs.iter().map(|d| d.body + 1).max().unwrap_or(1);
    let finite_all = |label: &str, ok: bool| {
        if ok {
            Ok(())
        } else {
            Err(HydroError::Invalid(format!(
                "non-finite {label}: WAMIT files need finite numbers"
            )))
        }
    };
    finite_all(
        "excitation",
        data.excitation
            .iter()
            .flatten()
            .all(|v| v.iter().all(|c| c.re.is_finite() && c.im.is_finite())),
    )?;
    finite_all(
        "stiffness or mass",
        data.hydrostatic_stiffness
            .iter()
            .chain(data.mass.iter())
            .all(|x| x.is_finite()),
    )?;
    let k = |i: usize, j: usize| exponent_k(modes[i] - 1, modes[j] - 1);
    let _ = k;
    let tau = std::f64::consts::TAU;
    // Frequencies in descending period order, as WAMIT lists its input periods.
    let order: Vec<usize> = (0..data.omega.len()).collect();
    let mut one = format!(" WAMIT Numeric Output -- Filename  {name}.1  (written by wec)\n");
    let mut limit_rows = |code: f64, m: &nalgebra::DMatrix<f64>| {
        for i in 0..n {
            for j in 0..n {
                let _ = writeln!(
                    one,
                    " {} {:5} {:5} {}",
                    e(code),
                    modes[i],
                    modes[j],
                    e(m[(i, j)] / rho)
                );
            }
        }
    };
    if let Some(a0) = &data.added_mass_zero {
        limit_rows(-1.0, a0);
    }
    if let Some(ai) = &data.added_mass_infinite {
        limit_rows(0.0, ai);
    }
    for &f in &order {
        let w = data.omega[f];
        let per = tau / w;
        for i in 0..n {
            for j in 0..n {
                let _ = writeln!(
                    one,
                    " {} {:5} {:5} {} {}",
                    e(per),
                    modes[i],
                    modes[j],
                    e(data.added_mass[f][(i, j)] / rho),
                    e(data.radiation_damping[f][(i, j)] / (rho * w))
                );
            }
        }
    }
    let mut three = format!(" WAMIT Numeric Output -- Filename  {name}.3  (written by wec)\n");
    for &f in &order {
        let per = tau / data.omega[f];
        for (h, beta) in data.headings.iter().enumerate() {
            for (i, &mode) in modes.iter().enumerate() {
                let x = data.excitation[h][f][i] / (rho * g);
                let _ = writeln!(
                    three,
                    " {} {} {:5} {} {} {} {}",
                    e(per),
                    e(beta.to_degrees()),
                    mode,
                    e(x.norm()),
                    e(x.arg().to_degrees()),
                    e(x.re),
                    e(x.im)
                );
            }
        }
    }
    let mut hst = format!(" WAMIT -- Force Output File -- {name}.hst  (written by wec)\n");
    for i in 0..n {
        for j in 0..n {
            let _ = writeln!(
                hst,
                " {:5} {:5} {}",
                modes[i],
                modes[j],
                e(data.hydrostatic_stiffness[(i, j)] / (rho * g))
            );
        }
    }
    let mut mmx = format!(" WAMIT -- Force Output File -- {name}.mmx  (written by wec)\n\n");
    let _ = writeln!(
        mmx,
        " Gravity:   {:10.5}                Length scale:   {:10.5}\n",
        g, 1.0
    );
    let _ = writeln!(mmx, " NBODY = {:5}       IALTFRC = 1\n", n_bodies);
    for b in 0..n_bodies {
        let _ = writeln!(
            mmx,
            " WAMIT  Ouputs for body N = {:5}    IALTFRCN = 1",
            b + 1
        );
        let _ = writeln!(
            mmx,
            "\n Normalized mass matrix: \n     I     J     MASS(I,J)/RHO"
        );
        for i in (0..n).filter(|&i| data.dofs[i].body == b) {
            for j in (0..n).filter(|&j| data.dofs[j].body == b) {
                let _ = writeln!(
                    mmx,
                    " {:5} {:5}     {}",
                    modes[i] - 6 * b,
                    modes[j] - 6 * b,
                    e(data.mass[(i, j)] / rho)
                );
            }
        }
        mmx.push('\n');
    }
    // .out
    let mut out = String::new();
    let _ = writeln!(
        out,
        " -----------------------------------------------------------------------"
    );
    let _ = writeln!(
        out,
        "             WAMIT-format report written by wec (rho = {rho} kg/m^3)"
    );
    let _ = writeln!(
        out,
        " -----------------------------------------------------------------------\n"
    );
    let body_name = |b: usize| {
        data.bodies
            .get(b)
            .map(|x| x.name.clone())
            .filter(|s| !s.is_empty() && !s.contains(char::is_whitespace))
            .unwrap_or_else(|| format!("body{}", b + 1))
    };
    // The list form (also for one body): BEMIO reads the `N= … name.gdf` lines, and so does
    // this crate's reader.
    let _ = writeln!(out, " Input from Geometric Data Files:");
    for b in 0..n_bodies {
        let _ = writeln!(
            out,
            "                               N= {:2}     {}.gdf",
            b + 1,
            body_name(b)
        );
    }
    out.push('\n');
    let _ = writeln!(out, " Input from Potential Control File:      {name}.pot\n");
    let _ = writeln!(
        out,
        " Gravity:   {:10.5}                Length scale:   {:10.5}",
        g, 1.0
    );
    match data.depth {
        Depth::Infinite => {
            let _ = writeln!(out, " Water depth:        infinite");
        }
        Depth::Finite(h) => {
            let _ = writeln!(out, " Water depth:   {:12.5}", h);
        }
    }
    out.push('\n');
    for b in 0..n_bodies {
        let info = data.bodies.get(b).cloned().unwrap_or_default();
        let o = info.reference_point;
        let heave = data
            .dofs
            .iter()
            .position(|d| d.body == b && d.mode == crate::dof::Mode::Heave);
        let volume = info
            .volume
            .or_else(|| heave.map(|i| data.mass[(i, i)] / rho))
            .unwrap_or(0.0);
        if n_bodies > 1 {
            let _ = writeln!(out, " Body number: N= {}", b + 1);
        }
        let _ = writeln!(
            out,
            " XBODY = {:9.4} YBODY = {:9.4} ZBODY = {:9.4} PHIBODY = {:5.1}",
            o[0], o[1], o[2], 0.0
        );
        let _ = writeln!(
            out,
            " Volumes (VOLX,VOLY,VOLZ):     {:12.6} {:12.6} {:12.6}",
            volume, volume, volume
        );
        let local = |p: [f64; 3]| [p[0] - o[0], p[1] - o[1], p[2] - o[2]];
        if let Some(c) = info.centre_of_buoyancy.map(local) {
            let _ = writeln!(
                out,
                " Center of Buoyancy (Xb,Yb,Zb): {:12.6} {:12.6} {:12.6}",
                c[0], c[1], c[2]
            );
        }
        let c = |m1: usize, m2: usize| {
            let i = data
                .dofs
                .iter()
                .position(|d| d.body == b && d.mode.index() + 1 == m1);
            let j = data
                .dofs
                .iter()
                .position(|d| d.body == b && d.mode.index() + 1 == m2);
            match (i, j) {
                (Some(i), Some(j)) => data.hydrostatic_stiffness[(i, j)] / (rho * g),
                _ => 0.0,
            }
        };
        let _ = writeln!(
            out,
            " Hydrostatic and gravitational restoring coefficients: "
        );
        let _ = writeln!(
            out,
            " C(3,3),C(3,4),C(3,5): {} {} {}",
            e(c(3, 3)),
            e(c(3, 4)),
            e(c(3, 5))
        );
        let _ = writeln!(
            out,
            " C(4,4),C(4,5),C(4,6): {} {} {}",
            e(c(4, 4)),
            e(c(4, 5)),
            e(c(4, 6))
        );
        let _ = writeln!(out, "        C(5,5),C(5,6): {} {}", e(c(5, 5)), e(c(5, 6)));
        if let Some(cg) = info.centre_of_gravity.map(local) {
            let _ = writeln!(
                out,
                " Center of Gravity  (Xg,Yg,Zg): {:12.6} {:12.6} {:12.6}",
                cg[0], cg[1], cg[2]
            );
        }
        out.push('\n');
    }
    let _ = writeln!(
        out,
        " ------------------------------------------------------------------------"
    );
    let _ = writeln!(out, "                            Output from  WAMIT");
    let _ = writeln!(
        out,
        " ------------------------------------------------------------------------"
    );
    let stars = " ************************************************************************";
    let limit_block = |out: &mut String, title: &str, m: &nalgebra::DMatrix<f64>| {
        let _ = writeln!(out, "{stars}\n\n {title}\n ------------------------------------------------------------------------\n\n\n    ADDED-MASS COEFFICIENTS\n     I     J         A(I,J)\n");
        for i in 0..n {
            for j in 0..n {
                let _ = writeln!(
                    out,
                    " {:5} {:5}   {}",
                    modes[i],
                    modes[j],
                    e(m[(i, j)] / rho)
                );
            }
        }
        out.push_str("\n\n\n");
    };
    if let Some(a0) = &data.added_mass_zero {
        limit_block(
            &mut out,
            "Wave period = infinite                                 Wavenumber = zero",
            a0,
        );
    }
    if let Some(ai) = &data.added_mass_infinite {
        limit_block(
            &mut out,
            "Wave period = zero                                 Wavenumber = infinite",
            ai,
        );
    }
    for &f in &order {
        let w = data.omega[f];
        let kl = wec_waves::dispersion::wavenumber(w, data.depth, g);
        let _ = writeln!(out, "{stars}\n\n Wave period (sec) = {}        Wavenumber (kL) = {}\n ------------------------------------------------------------------------\n\n\n    ADDED-MASS AND DAMPING COEFFICIENTS\n     I     J         A(I,J)         B(I,J)\n", e(tau / w), e(kl));
        for i in 0..n {
            for j in 0..n {
                let _ = writeln!(
                    out,
                    " {:5} {:5}   {}   {}",
                    modes[i],
                    modes[j],
                    e(data.added_mass[f][(i, j)] / rho),
                    e(data.radiation_damping[f][(i, j)] / (rho * w))
                );
            }
        }
        let _ = writeln!(out, "\n\n\n\n    DIFFRACTION EXCITING FORCES AND MOMENTS\n");
        for (h, beta) in data.headings.iter().enumerate() {
            let _ = writeln!(
                out,
                "  Wave Heading (deg) : {:12.6}\n\n     I     Mod[Xh(I)]     Pha[Xh(I)]\n",
                beta.to_degrees()
            );
            for (i, &mode) in modes.iter().enumerate() {
                let x = data.excitation[h][f][i] / (rho * g);
                let _ = writeln!(
                    out,
                    " {:5}   {}   {:12.4}",
                    mode,
                    e(x.norm()),
                    x.arg().to_degrees()
                );
            }
            out.push('\n');
        }
        out.push('\n');
    }
    let _ = (exponent_m(0), exponent_m_pair(0, 0));
    Ok([one, three, hst, mmx, out])
}

/// Write `data` as WAMIT files `prefix.1`, `.3`, `.hst`, `.mmx`, `.out` (ULEN = 1 m). All five
/// are written to temporary files first and renamed into place only when all are written.
pub fn write_wamit(data: &HydroData, prefix: &Path) -> Result<(), HydroError> {
    let name = prefix
        .file_name()
        .map(|s| s.to_string_lossy().to_string())
        .unwrap_or_else(|| "wec".into());
    let texts = wamit_texts(data, &name)?;
    let exts = ["1", "3", "hst", "mmx", "out"];
    let mut temps = Vec::new();
    let io = |p: &Path, source| HydroError::Io {
        file: p.display().to_string(),
        source,
    };
    let cleanup = |temps: &[PathBuf]| {
        for t in temps {
            let _ = std::fs::remove_file(t);
        }
    };
    for (ext, text) in exts.iter().zip(&texts) {
        let target = with_ext(prefix, ext);
        if target.exists() && !target.is_file() {
            cleanup(&temps);
            return Err(HydroError::Parse {
                file: target.display().to_string(),
                line: 0,
                message: "exists and is not a regular file: not replaced".into(),
            });
        }
        let tmp = with_ext(prefix, &format!("{ext}.tmp-{}", std::process::id()));
        if let Err(err) = std::fs::write(&tmp, text) {
            cleanup(&temps);
            let _ = std::fs::remove_file(&tmp);
            return Err(io(&tmp, err));
        }
        temps.push(tmp);
    }
    for (ext, tmp) in exts.iter().zip(&temps) {
        let target = with_ext(prefix, ext);
        std::fs::rename(tmp, &target).map_err(|err| io(&target, err))?;
    }
    Ok(())
}
