//! `wec bem`: hydrodynamic coefficients of any floating body from the project's
//! boundary-element solver (`wec_bem`; MODEL.md §2, §6, the chapter's (3.17)–(3.24)).
//!
//! The body is a mesh file (`--mesh`: STL, WAMIT `.gdf`, NEMOH `.dat`) or a generated body
//! (`--body hemisphere|cylinder|annulus|float|box|plate`). The result is a `HydroData`
//! (`--out FILE`, readable by `wec freq/time --hydro FILE`) and, with `--json`, the issue-5
//! contract `{omega, dofs, added_mass, radiation_damping, excitation_re, excitation_im,
//! n_panels, …}` in SI units (excitation per unit wave amplitude at the first heading).

use std::path::PathBuf;

use anyhow::{bail, Context, Result};
use clap::{Args, ValueEnum};
use serde_json::{json, Value};
use wec_bem::geometry::{
    prepare_file, prepare_geometry, Dimensions, Geometry, GeometryKind, MeshOptions, SymmetryChoice,
};
use wec_bem::mesh::io::{write_gdf, write_stl_ascii};
use wec_bem::{Body, Mesh, Point, Problem, SolverOptions, SymmetricMesh};
use wec_hydro::{Depth, Hydrodynamics, Mode};

use crate::report::Report;
use crate::util::{finite, positive, positive_list};

/// Generated bodies.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum BodyKind {
    /// Hemisphere of `--radius`, centre on the free surface (Exercise 3.1).
    Hemisphere,
    /// Truncated vertical cylinder: `--radius`, `--draft`.
    Cylinder,
    /// Ring float with a flat bottom: `--radius`, `--inner-radius`, `--draft`.
    Annulus,
    /// The Exercise 3.3 float (closed, with its hole): outer radius `--radius` = a, wall to
    /// c = a, 60° cone to b = 0.4a (volume 3.031a³).
    Float,
    /// Rectangular box: `--length` (x), `--width` (y), `--draft`.
    Box,
    /// Thin vertical plate (flap): `--width` (y), `--thickness` (x), `--draft`.
    Plate,
}

/// Symmetry used by the solver.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum SymmetryArg {
    /// Rotational for bodies of revolution, two mirror planes for boxes and plates, the file's
    /// flags (GDF ISX/ISY, NEMOH ISYM) for meshes.
    Auto,
    /// Solve the whole mesh.
    None,
    /// Mirror plane y = 0.
    MirrorY,
    /// Mirror planes x = 0 and y = 0.
    MirrorXy,
    /// Rotational symmetry of a body of revolution (one sector per panel column).
    Rotation,
}

/// Arguments of `wec bem`.
#[derive(Args, Debug)]
pub struct BemArgs {
    /// Mesh file of the wetted surface: .stl (ASCII or binary), .gdf (WAMIT), .dat (NEMOH).
    #[arg(long, conflicts_with = "body")]
    pub mesh: Option<PathBuf>,
    /// Generated body instead of a mesh file.
    #[arg(long, value_enum)]
    pub body: Option<BodyKind>,
    /// Radius [m] (hemisphere, cylinder, annulus outer radius, float outer radius a).
    #[arg(long, allow_negative_numbers = true)]
    pub radius: Option<f64>,
    /// Inner radius [m] (annulus).
    #[arg(long, allow_negative_numbers = true)]
    pub inner_radius: Option<f64>,
    /// Draught [m] (cylinder, annulus, box, plate).
    #[arg(long, allow_negative_numbers = true)]
    pub draft: Option<f64>,
    /// Length along x [m] (box).
    #[arg(long, allow_negative_numbers = true)]
    pub length: Option<f64>,
    /// Width along y [m] (box, plate).
    #[arg(long, allow_negative_numbers = true)]
    pub width: Option<f64>,
    /// Thickness along x [m] (plate).
    #[arg(long, allow_negative_numbers = true)]
    pub thickness: Option<f64>,
    /// Mesh resolution of generated bodies: panels around (bodies of revolution; a multiple
    /// of 4) or along the longest edge (box, plate). Panel sizes elsewhere follow.
    #[arg(long, default_value_t = 64)]
    pub panels: usize,
    /// Angular frequencies ω [rad/s], comma-separated, > 0.
    #[arg(long, allow_hyphen_values = true, conflicts_with = "period")]
    pub omega: Option<String>,
    /// Wave periods T [s], comma-separated, > 0 (alternative to --omega).
    #[arg(long, allow_hyphen_values = true)]
    pub period: Option<String>,
    /// Water depth h [m]; deep water when absent.
    #[arg(long, allow_negative_numbers = true)]
    pub depth: Option<f64>,
    /// Wave headings β [deg], comma-separated (direction of propagation from +x towards +y).
    #[arg(long, default_value = "0", allow_hyphen_values = true)]
    pub heading: String,
    /// Water density ρ [kg/m³].
    #[arg(long, default_value_t = wec_waves::SEA_WATER_DENSITY, allow_negative_numbers = true)]
    pub density: f64,
    /// Gravitational acceleration g [m/s²].
    #[arg(long, default_value_t = wec_waves::GRAVITY, allow_negative_numbers = true)]
    pub gravity: f64,
    /// Active modes, comma-separated (surge, sway, heave, roll, pitch, yaw); default all six.
    #[arg(long)]
    pub dofs: Option<String>,
    /// Point about which rotations and moments are taken, `x,y,z` [m]; default the origin.
    #[arg(long, allow_hyphen_values = true)]
    pub rotation_centre: Option<String>,
    /// Symmetry used by the solver.
    #[arg(long, value_enum, default_value_t = SymmetryArg::Auto)]
    pub symmetry: SymmetryArg,
    /// Do not remove irregular frequencies (no interior free-surface lid).
    #[arg(long)]
    pub no_lid: bool,
    /// Clip a mesh file at the free surface z = 0 (keep the part below) before solving.
    #[arg(long)]
    pub clip: bool,
    /// Body name (DOF labels of several bodies; metadata).
    #[arg(long, default_value = "body")]
    pub name: String,
    /// Write the coefficients as HydroData JSON (for `wec freq/time --hydro FILE`).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Write the whole wetted-surface mesh (.gdf or .stl) and exit early if no frequency.
    #[arg(long)]
    pub export_mesh: Option<PathBuf>,
}

/// Run `wec bem`.
pub fn run(a: &BemArgs) -> Result<Report> {
    let rho = positive("--density", a.density)?;
    let g = positive("--gravity", a.gravity)?;
    let depth = match a.depth {
        None => Depth::Infinite,
        Some(h) => Depth::Finite(positive("--depth", h)?),
    };
    let omega: Vec<f64> = match (&a.omega, &a.period) {
        (Some(s), _) => positive_list("--omega", s)?,
        (None, Some(s)) => positive_list("--period", s)?
            .into_iter()
            .map(|t| std::f64::consts::TAU / t)
            .collect(),
        (None, None) if a.export_mesh.is_some() => Vec::new(),
        (None, None) => bail!("give --omega LIST (rad/s) or --period LIST (s)"),
    };
    let headings: Vec<f64> = a
        .heading
        .split(',')
        .map(str::trim)
        .filter(|t| !t.is_empty())
        .map(|t| {
            let v: f64 = t
                .parse()
                .map_err(|_| anyhow::anyhow!("--heading: '{t}' is not a number (degrees)"))?;
            Ok(finite("--heading", v)?.to_radians())
        })
        .collect::<Result<_>>()?;
    if headings.is_empty() {
        bail!("--heading is empty: expected a comma-separated list of angles in degrees");
    }
    let modes = parse_modes(a.dofs.as_deref())?;
    let centre = match &a.rotation_centre {
        None => Point::zeros(),
        Some(s) => parse_point("--rotation-centre", s)?,
    };

    let (mesh, lid, description) = build_mesh(a)?;
    if let Some(path) = &a.export_mesh {
        let full = mesh.full();
        let ext = path
            .extension()
            .and_then(|e| e.to_str())
            .unwrap_or("")
            .to_ascii_lowercase();
        match ext.as_str() {
            "gdf" => write_gdf(path, &full, &description)?,
            "stl" => write_stl_ascii(path, &full)?,
            _ => bail!(
                "--export-mesh {}: unknown format '.{ext}', expected .gdf or .stl",
                path.display()
            ),
        }
        if omega.is_empty() {
            return Ok(Report::new(
                json!({"mesh": path.display().to_string(), "n_panels": full.n_panels()}),
                format!("wrote {} ({} panels)\n", path.display(), full.n_panels()),
            ));
        }
    }
    let symmetry = mesh.symmetry;
    let mut body = Body::new(&a.name, mesh.part)
        .with_modes(&modes)
        .with_rotation_centre(centre);
    if let Some(l) = lid {
        body = body.with_lid(l);
    }
    let problem = Problem {
        bodies: vec![body],
        symmetry,
    };
    let opts = SolverOptions {
        density: rho,
        gravity: g,
        depth,
        headings: headings.clone(),
        infinite_frequency: true,
        zero_frequency: false,
        diffraction: true,
    };
    // Progress on a terminal (a long run shows it is moving); stderr errors are ignored.
    let tty = std::io::IsTerminal::is_terminal(&std::io::stderr());
    let report = |done: usize, total: usize| {
        if tty && total > 1 {
            crate::util::progress(format_args!(
                "\rwec bem: {done}/{total} frequencies solved{}",
                if done == total { "\n" } else { "" }
            ));
        }
    };
    let flag = if a.omega.is_some() {
        "--omega"
    } else {
        "--period"
    };
    let r = wec_bem::solver::solve_with_progress(&problem, &omega, &opts, &report)
        .map_err(|e| {
            let m = e.to_string();
            match m.strip_prefix("omega = ") {
                Some(rest) => anyhow::anyhow!("{flag} = {rest}"),
                None => anyhow::anyhow!(m),
            }
        })
        .context("BEM solution")?;
    let hd = &r.hydro;
    if let Some(path) = &a.out {
        wec_hydro::io::write_hydro_json(hd, path)
            .with_context(|| format!("--out {}", path.display()))?;
    }
    let mat = |m: &nalgebra::DMatrix<f64>| -> Value {
        Value::from(
            (0..m.nrows())
                .map(|i| (0..m.ncols()).map(|j| m[(i, j)]).collect::<Vec<f64>>())
                .collect::<Vec<_>>(),
        )
    };
    let exc = &hd.excitation[0];
    let h = &r.hydrostatics[0];
    let json = json!({
        "omega": hd.omega,
        "dofs": hd.dof_labels(),
        "added_mass": hd.added_mass.iter().map(mat).collect::<Vec<_>>(),
        "radiation_damping": hd.radiation_damping.iter().map(mat).collect::<Vec<_>>(),
        "excitation_re": exc.iter().map(|v| v.iter().map(|c| c.re).collect::<Vec<_>>()).collect::<Vec<_>>(),
        "excitation_im": exc.iter().map(|v| v.iter().map(|c| c.im).collect::<Vec<_>>()).collect::<Vec<_>>(),
        "n_panels": r.n_panels,
        "n_lid_points": r.n_lid_panels,
        "symmetry": format!("{symmetry:?}"),
        "headings_deg": headings.iter().map(|b| b.to_degrees()).collect::<Vec<_>>(),
        "added_mass_infinite": hd.added_mass_infinite.as_ref().map(mat),
        "hydrostatic_stiffness": mat(&hd.hydrostatic_stiffness),
        "mass": mat(&hd.mass),
        "volume": h.volume,
        "centre_of_buoyancy": [h.centre_of_buoyancy.x, h.centre_of_buoyancy.y, h.centre_of_buoyancy.z],
        "waterplane_area": h.waterplane_area,
        "density": rho,
        "gravity": g,
        "depth": match depth { Depth::Infinite => Value::Null, Depth::Finite(x) => Value::from(x) },
        "seconds_per_frequency": r.seconds_per_frequency,
        "timing": {
            "green_tables_s": r.timing.green_tables,
            "setup_s": r.timing.setup,
            "per_frequency_s": r.timing.per_frequency,
            "limits_s": r.timing.limits,
            "total_s": r.timing.total,
        },
        "body": description,
    });
    let mut text = format!(
        "{description}\n{} panels{}, symmetry {symmetry:?}, volume {:.6e} m³, waterplane {:.6e} m²\n\
         {:.3} ms per frequency\n",
        r.n_panels,
        if r.n_lid_panels > 0 {
            format!(" + {} lid points", r.n_lid_panels)
        } else {
            String::new()
        },
        h.volume,
        h.waterplane_area,
        1e3 * r.seconds_per_frequency
    );
    let labels = hd.dof_labels();
    text.push_str(&format!(
        "{:>10} {:>10} {:>14} {:>14} {:>14} {:>10}\n",
        "omega", "dof", "A_ii", "B_ii", "|F_e,i|", "arg F_e,i"
    ));
    for (k, w) in hd.omega.iter().enumerate() {
        for (i, l) in labels.iter().enumerate() {
            let f = exc[k][i];
            text.push_str(&format!(
                "{w:10.4} {l:>10} {:14.6e} {:14.6e} {:14.6e} {:10.4}\n",
                hd.added_mass[k][(i, i)],
                hd.radiation_damping[k][(i, i)],
                f.norm(),
                f.arg()
            ));
        }
    }
    if let Some(p) = &a.out {
        text.push_str(&format!("wrote {}\n", p.display()));
    }
    let mut report = Report::new(json, text);
    let n_dofs = hd.n_dofs();
    if n_dofs == 0 {
        report.warn("no degree of freedom");
    }
    Ok(report)
}

fn parse_modes(s: Option<&str>) -> Result<Vec<Mode>> {
    let Some(s) = s else {
        return Ok(Mode::ALL.to_vec());
    };
    let modes: Vec<Mode> = s
        .split(',')
        .map(str::trim)
        .filter(|t| !t.is_empty())
        .map(|t| {
            Mode::parse(&t.to_ascii_lowercase()).ok_or_else(|| {
                anyhow::anyhow!(
                    "--dofs: '{t}' is not a mode (expected surge, sway, heave, roll, pitch, yaw)"
                )
            })
        })
        .collect::<Result<_>>()?;
    if modes.is_empty() {
        bail!("--dofs is empty: expected a comma-separated list of modes");
    }
    Ok(modes)
}

fn parse_point(flag: &str, s: &str) -> Result<Point> {
    let v: Vec<f64> = s
        .split(',')
        .map(|t| {
            t.trim()
                .parse::<f64>()
                .map_err(|_| anyhow::anyhow!("{flag}: '{}' is not a number", t.trim()))
        })
        .collect::<Result<_>>()?;
    if v.len() != 3 || v.iter().any(|x| !x.is_finite()) {
        bail!("{flag} = '{s}' is out of range: expected three finite numbers x,y,z");
    }
    Ok(Point::new(v[0], v[1], v[2]))
}

/// The library's symmetry choice for the flag.
fn symmetry_choice(s: SymmetryArg) -> SymmetryChoice {
    match s {
        SymmetryArg::Auto => SymmetryChoice::Auto,
        SymmetryArg::None => SymmetryChoice::None,
        SymmetryArg::MirrorY => SymmetryChoice::MirrorY,
        SymmetryArg::MirrorXy => SymmetryChoice::MirrorXy,
        SymmetryArg::Rotation => SymmetryChoice::Rotation,
    }
}

/// The flag spelling of a dimension field (`inner_radius` → `--inner-radius`).
fn flag_name(field: &str) -> String {
    format!("--{}", field.replace('_', "-"))
}

/// The mesh (stored part), the lid (stored part, if any) and a description: the library's
/// meshing policy (`wec_bem::geometry`) with the flags' names in its messages.
fn build_mesh(a: &BemArgs) -> Result<(SymmetricMesh, Option<Mesh>, String)> {
    let opts = MeshOptions {
        panels: a.panels,
        symmetry: symmetry_choice(a.symmetry),
        lid: !a.no_lid,
        clip: a.clip,
    };
    let rename = |e: wec_bem::BemError| {
        let m = e.to_string();
        let m = if let Some(rest) = m.strip_prefix("panels = ") {
            format!("--panels = {rest}")
        } else if let Some(rest) = m.strip_prefix("symmetry = ") {
            format!("--symmetry = {rest}")
        } else {
            m
        };
        anyhow::anyhow!(m)
    };
    let prepared = if let Some(path) = &a.mesh {
        if a.body.is_some() {
            bail!("give either --mesh FILE or --body KIND, not both");
        }
        prepare_file(path, &opts)
            .map_err(rename)
            .with_context(|| format!("--mesh {}", path.display()))?
    } else {
        let Some(kind) = a.body else {
            bail!("give --mesh FILE or --body hemisphere|cylinder|annulus|float|box|plate");
        };
        let kind = match kind {
            BodyKind::Hemisphere => GeometryKind::Hemisphere,
            BodyKind::Cylinder => GeometryKind::Cylinder,
            BodyKind::Annulus => GeometryKind::Annulus,
            BodyKind::Float => GeometryKind::Float,
            BodyKind::Box => GeometryKind::Box,
            BodyKind::Plate => GeometryKind::Plate,
        };
        let dims = Dimensions {
            radius: a.radius,
            inner_radius: a.inner_radius,
            draft: a.draft,
            length: a.length,
            width: a.width,
            thickness: a.thickness,
        };
        let g = Geometry::new(kind, dims, &flag_name).map_err(|e| anyhow::anyhow!(e))?;
        prepare_geometry(&g, &opts).map_err(rename)?
    };
    Ok((prepared.mesh, prepared.lid, prepared.description))
}
