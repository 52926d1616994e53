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
use wec_bem::mesh::generate::{
    annulus, hemisphere_graded, lid_from_waterline, rectangular_box, thin_plate, vertical_cylinder,
    Axisymmetric, ConicalFloat,
};
use wec_bem::mesh::io::{read_mesh, write_gdf, write_stl_ascii};
use wec_bem::{solve, Body, Mesh, Point, Problem, SolverOptions, SymmetricMesh, Symmetry};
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
    let r = solve(&problem, &omega, &opts).context("BEM solution")?;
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

fn need(v: Option<f64>, flag: &str, body: &str) -> Result<f64> {
    match v {
        Some(x) => Ok(positive(flag, x)?),
        None => bail!("--body {body} needs {flag}"),
    }
}

/// Panels along a length `l` for a target panel size `h` (at least 1).
fn count(l: f64, h: f64) -> usize {
    ((l / h).ceil() as usize).max(1)
}

/// The mesh (stored part), the lid (stored part, if any) and a description.
fn build_mesh(a: &BemArgs) -> Result<(SymmetricMesh, Option<Mesh>, String)> {
    if let Some(path) = &a.mesh {
        if a.body.is_some() {
            bail!("give either --mesh FILE or --body KIND, not both");
        }
        let mut m = read_mesh(path).with_context(|| format!("--mesh {}", path.display()))?;
        if a.clip {
            m.part = m.part.clipped_at_waterline();
        }
        let sym = match a.symmetry {
            SymmetryArg::Auto => m.symmetry,
            SymmetryArg::None => Symmetry::None,
            SymmetryArg::MirrorY => Symmetry::MirrorY,
            SymmetryArg::MirrorXy => Symmetry::MirrorXY,
            SymmetryArg::Rotation => bail!(
                "--symmetry rotation needs a generated body of revolution; for a mesh file \
                 use none, mirror-y or mirror-xy"
            ),
        };
        let full = m.full();
        let part = if sym == m.symmetry {
            m
        } else {
            SymmetricMesh::from_full(&full, sym)
                .with_context(|| format!("--symmetry for --mesh {}", path.display()))?
        };
        // Check before building the lid, for a clear message on a bad mesh.
        full.check(&[])
            .with_context(|| format!("--mesh {}", path.display()))?;
        let lid = if a.no_lid {
            None
        } else {
            let l = lid_from_waterline(&full, 2)
                .with_context(|| format!("lid of --mesh {} (use --no-lid)", path.display()))?;
            Some(lid_part(&l, part.symmetry))
        };
        let desc = format!("mesh {}", path.display());
        return Ok((part, lid, desc));
    }
    let Some(kind) = a.body else {
        bail!("give --mesh FILE or --body hemisphere|cylinder|annulus|float|box|plate");
    };
    check_dimensions(kind, a)?;
    let n = a.panels;
    if !(8..=4096).contains(&n) || !n.is_multiple_of(4) {
        bail!("--panels = {n} is out of range: expected a multiple of 4 between 8 and 4096");
    }
    let revolution =
        |ax: Axisymmetric, desc: String| -> Result<(SymmetricMesh, Option<Mesh>, String)> {
            let sym = match a.symmetry {
                SymmetryArg::Auto | SymmetryArg::Rotation => Symmetry::Rotation(n),
                SymmetryArg::None => Symmetry::None,
                SymmetryArg::MirrorY => Symmetry::MirrorY,
                SymmetryArg::MirrorXy => Symmetry::MirrorXY,
            };
            let mesh = ax.mesh(sym)?;
            let lid = if a.no_lid {
                None
            } else {
                // A few rings of lid points remove the interior eigen-solutions (the results
                // through the first irregular frequency of the hemisphere are smooth with even
                // one ring); more rows only enlarge the least-squares blocks.
                let n_r = n.div_ceil(24).max(2);
                Some(ax.lid(0.0, n_r, sym)?.part)
            };
            Ok((mesh, lid, desc))
        };
    match kind {
        BodyKind::Hemisphere => {
            let r = need(a.radius, "--radius", "hemisphere")?;
            // Meridian graded towards the waterline (γ = 0.6), n/4 panels down.
            let ax = hemisphere_graded(r, n, (n / 4).max(2), 0.6)?;
            revolution(
                ax,
                format!("hemisphere a = {r} m, {n} × {} panels (graded)", n / 4),
            )
        }
        BodyKind::Cylinder => {
            let r = need(a.radius, "--radius", "cylinder")?;
            let t = need(a.draft, "--draft", "cylinder")?;
            let h = std::f64::consts::TAU * r / n as f64;
            let ax = vertical_cylinder(r, t, n, count(t, h), count(r, h))?;
            revolution(ax, format!("vertical cylinder a = {r} m, draft {t} m"))
        }
        BodyKind::Annulus => {
            let r = need(a.radius, "--radius", "annulus")?;
            let b = need(a.inner_radius, "--inner-radius", "annulus")?;
            let t = need(a.draft, "--draft", "annulus")?;
            let h = std::f64::consts::TAU * r / n as f64;
            let ax = annulus(r, b, t, n, count(t, h), count((r - b).abs(), h))?;
            revolution(ax, format!("annulus a = {r} m, b = {b} m, draft {t} m"))
        }
        BodyKind::Float => {
            let r = need(a.radius, "--radius", "float")?;
            let f = ConicalFloat::exercise_3_3(r);
            let h = std::f64::consts::TAU * r / n as f64;
            let cone = (f.a - f.b).hypot(f.bottom_depth() - f.c);
            let ax = f.closed(n, count(f.c, h), count(cone, h), count(f.bottom_depth(), h))?;
            revolution(
                ax,
                format!("Ex. 3.3 float a = {r} m (closed, hole of radius {})", f.b),
            )
        }
        BodyKind::Box | BodyKind::Plate => {
            let (mesh, desc) = if kind == BodyKind::Box {
                let l = need(a.length, "--length", "box")?;
                let w = need(a.width, "--width", "box")?;
                let t = need(a.draft, "--draft", "box")?;
                let h = l.max(w).max(t) / n as f64;
                let even = |k: usize| k + k % 2;
                (
                    rectangular_box(l, w, t, even(count(l, h)), even(count(w, h)), count(t, h))?,
                    format!("box {l} × {w} m, draft {t} m"),
                )
            } else {
                let w = need(a.width, "--width", "plate")?;
                let th = need(a.thickness, "--thickness", "plate")?;
                let t = need(a.draft, "--draft", "plate")?;
                let h = w.max(t) / n as f64;
                let even = |k: usize| k + k % 2;
                (
                    thin_plate(w, th, t, even(count(w, h)), count(t, h))?,
                    format!("plate {w} m wide, {th} m thick, draft {t} m"),
                )
            };
            let sym = match a.symmetry {
                SymmetryArg::Auto | SymmetryArg::MirrorXy => Symmetry::MirrorXY,
                SymmetryArg::MirrorY => Symmetry::MirrorY,
                SymmetryArg::None => Symmetry::None,
                SymmetryArg::Rotation => {
                    bail!("--symmetry rotation: a box is not a body of revolution")
                }
            };
            let part = SymmetricMesh::from_full(&mesh, sym)?;
            let lid = if a.no_lid {
                None
            } else {
                Some(lid_part(&lid_from_waterline(&mesh, 2)?, sym))
            };
            Ok((part, lid, desc))
        }
    }
}

/// Refuse a dimension flag the body kind does not use (it would be silently ignored, e.g.
/// `--body hemisphere --draft 99`: a hemisphere's draught is its radius).
fn check_dimensions(kind: BodyKind, a: &BemArgs) -> Result<()> {
    let used: &[&str] = match kind {
        BodyKind::Hemisphere => &["--radius"],
        BodyKind::Cylinder => &["--radius", "--draft"],
        BodyKind::Annulus => &["--radius", "--inner-radius", "--draft"],
        BodyKind::Float => &["--radius"],
        BodyKind::Box => &["--length", "--width", "--draft"],
        BodyKind::Plate => &["--width", "--thickness", "--draft"],
    };
    let given = [
        ("--radius", a.radius),
        ("--inner-radius", a.inner_radius),
        ("--draft", a.draft),
        ("--length", a.length),
        ("--width", a.width),
        ("--thickness", a.thickness),
    ];
    for (flag, v) in given {
        if let Some(v) = v {
            if !used.contains(&flag) {
                bail!(
                    "{flag} = {v} does not apply to --body {}: it takes {}{}",
                    format!("{kind:?}").to_ascii_lowercase(),
                    used.join(", "),
                    if kind == BodyKind::Hemisphere {
                        " (its draught is its radius)"
                    } else {
                        ""
                    }
                );
            }
        }
    }
    Ok(())
}

/// The lid points in the fundamental region of `sym` (their images give the whole lid; a
/// point on a symmetry plane appears twice, which only repeats an equation).
fn lid_part(lid: &Mesh, sym: Symmetry) -> Mesh {
    if sym == Symmetry::None {
        return lid.clone();
    }
    let tol = 1e-9 * lid.size().max(1e-300);
    let panels = lid.panels().unwrap_or_default();
    let faces = lid
        .faces
        .iter()
        .zip(&panels)
        .filter(|(_, p)| sym.in_fundamental_region(&p.centroid, tol))
        .map(|(f, _)| *f)
        .collect();
    Mesh {
        vertices: lid.vertices.clone(),
        faces,
    }
    .compacted()
}
