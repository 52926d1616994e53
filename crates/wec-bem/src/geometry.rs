//! Bodies ready for the solver: a generated geometry or a mesh file, meshed at a resolution,
//! with its symmetry and interior free-surface lid chosen (the meshing policy shared by
//! `wec bem`, case files and the Python package).
//!
//! A [`Geometry`] is validated when it is made ([`Geometry::new`]: every dimension positive
//! and finite, no dimension the kind does not use). [`MeshOptions`] gives the resolution
//! (panels around a body of revolution, or along the longest edge of a box or plate), the
//! symmetry ([`SymmetryChoice::Auto`]: rotational for bodies of revolution, two mirror planes
//! for boxes and plates, the file's flags for mesh files) and whether a lid removes the
//! irregular frequencies. [`prepare_geometry`] and [`prepare_file`] return a
//! [`PreparedMesh`]: the stored part of the wetted surface, the stored part of the lid and a
//! description for provenance.

use std::path::Path;

use crate::error::BemError;
use crate::mesh::generate::{
    annulus, hemisphere_graded, lid_from_waterline, rectangular_box, thin_plate, vertical_cylinder,
    Axisymmetric, ConicalFloat,
};
use crate::mesh::io::read_mesh;
use crate::mesh::Mesh;
use crate::symmetry::{SymmetricMesh, Symmetry};

/// The kinds of generated body.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum GeometryKind {
    /// Hemisphere of radius a [m], centre on the free surface (Exercise 3.1).
    Hemisphere,
    /// Truncated vertical cylinder: radius, draught [m].
    Cylinder,
    /// Ring float with a flat bottom: outer radius, inner radius, draught [m].
    Annulus,
    /// The Exercise 3.3 float (closed, with its hole): outer radius a [m]; wall to c = a,
    /// 60° cone to b = 0.4a (volume 3.031a³).
    Float,
    /// Rectangular box: length (x), width (y), draught [m].
    Box,
    /// Thin vertical plate (flap): width (y), thickness (x), draught [m].
    Plate,
}

impl GeometryKind {
    /// Every kind, in the order of the documentation.
    pub const ALL: [GeometryKind; 6] = [
        GeometryKind::Hemisphere,
        GeometryKind::Cylinder,
        GeometryKind::Annulus,
        GeometryKind::Float,
        GeometryKind::Box,
        GeometryKind::Plate,
    ];

    /// The lower-case name (`hemisphere`, `cylinder`, …).
    pub fn name(self) -> &'static str {
        match self {
            GeometryKind::Hemisphere => "hemisphere",
            GeometryKind::Cylinder => "cylinder",
            GeometryKind::Annulus => "annulus",
            GeometryKind::Float => "float",
            GeometryKind::Box => "box",
            GeometryKind::Plate => "plate",
        }
    }

    /// The kind of a lower-case name.
    pub fn parse(s: &str) -> Option<GeometryKind> {
        GeometryKind::ALL.into_iter().find(|k| k.name() == s)
    }

    /// The dimensions this kind takes (field names of [`Dimensions`]).
    pub fn dimensions(self) -> &'static [&'static str] {
        match self {
            GeometryKind::Hemisphere | GeometryKind::Float => &["radius"],
            GeometryKind::Cylinder => &["radius", "draft"],
            GeometryKind::Annulus => &["radius", "inner_radius", "draft"],
            GeometryKind::Box => &["length", "width", "draft"],
            GeometryKind::Plate => &["width", "thickness", "draft"],
        }
    }
}

/// Dimensions as given by a user [m]; which are needed depends on the kind.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Dimensions {
    /// Radius (hemisphere, cylinder, annulus outer radius, float outer radius a).
    pub radius: Option<f64>,
    /// Inner radius (annulus).
    pub inner_radius: Option<f64>,
    /// Draught (cylinder, annulus, box, plate).
    pub draft: Option<f64>,
    /// Length along x (box).
    pub length: Option<f64>,
    /// Width along y (box, plate).
    pub width: Option<f64>,
    /// Thickness along x (plate).
    pub thickness: Option<f64>,
}

impl Dimensions {
    fn fields(&self) -> [(&'static str, Option<f64>); 6] {
        [
            ("radius", self.radius),
            ("inner_radius", self.inner_radius),
            ("draft", self.draft),
            ("length", self.length),
            ("width", self.width),
            ("thickness", self.thickness),
        ]
    }
}

/// A validated generated body: its kind and positive, finite dimensions [m].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Geometry {
    kind: GeometryKind,
    dims: Dimensions,
}

impl Geometry {
    /// Validate `dims` for `kind`: every dimension the kind takes is present, positive and
    /// finite; none it does not take is given (it would be silently ignored, e.g. a draught
    /// on a hemisphere, whose draught is its radius). `name` turns a field name into the
    /// caller's spelling for messages (`draft` → `--draft` on the command line).
    pub fn new(
        kind: GeometryKind,
        dims: Dimensions,
        name: &dyn Fn(&str) -> String,
    ) -> Result<Geometry, BemError> {
        let used = kind.dimensions();
        for (field, v) in dims.fields() {
            match (v, used.contains(&field)) {
                (Some(v), false) => {
                    return Err(BemError::Input(format!(
                        "{} = {v} does not apply to a {}: it takes {}{}",
                        name(field),
                        kind.name(),
                        used.iter().map(|f| name(f)).collect::<Vec<_>>().join(", "),
                        if kind == GeometryKind::Hemisphere {
                            " (its draught is its radius)"
                        } else {
                            ""
                        }
                    )))
                }
                (None, true) => {
                    return Err(BemError::Input(format!(
                        "a {} needs {} (it takes {})",
                        kind.name(),
                        name(field),
                        used.iter().map(|f| name(f)).collect::<Vec<_>>().join(", ")
                    )))
                }
                (Some(v), true) => {
                    wec_waves::range::positive(&name(field), v)?;
                }
                (None, false) => {}
            }
        }
        if kind == GeometryKind::Annulus {
            let (a, b) = (dims.radius.unwrap_or(0.0), dims.inner_radius.unwrap_or(0.0));
            if b >= a {
                return Err(BemError::out_of_range(
                    &name("inner_radius"),
                    b,
                    &format!("below the outer radius {a} m"),
                ));
            }
        }
        Ok(Geometry { kind, dims })
    }

    /// The kind.
    pub fn kind(&self) -> GeometryKind {
        self.kind
    }

    /// The dimensions (those the kind takes are `Some`).
    pub fn dimensions(&self) -> Dimensions {
        self.dims
    }

    /// The deepest point of the wetted surface below z = 0 [m].
    pub fn draught(&self) -> f64 {
        let d = self.dims;
        match self.kind {
            GeometryKind::Hemisphere => d.radius.unwrap_or(0.0),
            GeometryKind::Float => {
                ConicalFloat::exercise_3_3(d.radius.unwrap_or(0.0)).bottom_depth()
            }
            _ => d.draft.unwrap_or(0.0),
        }
    }
}

/// The symmetry the solver uses.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum SymmetryChoice {
    /// Rotational for bodies of revolution, two mirror planes for boxes and plates, the file's
    /// flags (GDF ISX/ISY, NEMOH ISYM) for mesh files.
    #[default]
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

impl SymmetryChoice {
    /// Parse `auto`, `none`, `mirror-y`, `mirror-xy`, `rotation`.
    pub fn parse(s: &str) -> Option<SymmetryChoice> {
        Some(match s {
            "auto" => SymmetryChoice::Auto,
            "none" => SymmetryChoice::None,
            "mirror-y" => SymmetryChoice::MirrorY,
            "mirror-xy" => SymmetryChoice::MirrorXy,
            "rotation" => SymmetryChoice::Rotation,
            _ => return None,
        })
    }
}

/// How to mesh a body.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct MeshOptions {
    /// Panels around a body of revolution (a multiple of 4, 8 to 4096) or along the longest
    /// edge of a box or plate; panel sizes elsewhere follow. Unused for mesh files.
    pub panels: usize,
    /// The symmetry.
    pub symmetry: SymmetryChoice,
    /// Add an interior free-surface lid (removes the irregular frequencies).
    pub lid: bool,
    /// Clip a mesh file at z = 0 (keep the part below) before solving.
    pub clip: bool,
}

impl Default for MeshOptions {
    fn default() -> Self {
        MeshOptions {
            panels: 64,
            symmetry: SymmetryChoice::Auto,
            lid: true,
            clip: false,
        }
    }
}

/// A body ready for [`crate::solve`]: the stored part of its wetted surface (with its
/// symmetry), the stored part of its lid, and a description.
#[derive(Clone, Debug)]
pub struct PreparedMesh {
    /// The wetted surface.
    pub mesh: SymmetricMesh,
    /// The interior free-surface lid (same symmetry), if any.
    pub lid: Option<Mesh>,
    /// What the body is, for provenance (`hemisphere a = 5 m, 64 × 16 panels (graded)`).
    pub description: String,
}

/// Panels along a length `l` for a target panel size `h` (at least 1).
fn count(l: f64, h: f64) -> usize {
    ((l / h).ceil() as usize).max(1)
}

/// Mesh a generated body (MODEL.md §6: the hemisphere's meridian graded towards the
/// waterline; cylinders, annuli and the Ex. 3.3 float with near-square panels of the size
/// `2πa/n`; boxes and plates with `n` panels along the longest edge).
pub fn prepare_geometry(g: &Geometry, opts: &MeshOptions) -> Result<PreparedMesh, BemError> {
    let n = opts.panels;
    if !(8..=4096).contains(&n) || !n.is_multiple_of(4) {
        return Err(BemError::out_of_range(
            "panels",
            n,
            "a multiple of 4 between 8 and 4096",
        ));
    }
    let d = g.dims;
    let v = |x: Option<f64>| x.unwrap_or(0.0);
    let revolution = |ax: Axisymmetric, desc: String| -> Result<PreparedMesh, BemError> {
        let sym = match opts.symmetry {
            SymmetryChoice::Auto | SymmetryChoice::Rotation => Symmetry::Rotation(n),
            SymmetryChoice::None => Symmetry::None,
            SymmetryChoice::MirrorY => Symmetry::MirrorY,
            SymmetryChoice::MirrorXy => Symmetry::MirrorXY,
        };
        let mesh = ax.mesh(sym)?;
        let lid = if opts.lid {
            // A few rings of lid points remove the interior eigen-solutions (the results
            // through the first irregular frequency of the hemisphere are smooth with even
            // one ring); more rows only enlarge the least-squares blocks.
            let n_r = n.div_ceil(24).max(2);
            Some(ax.lid(0.0, n_r, sym)?.part)
        } else {
            None
        };
        Ok(PreparedMesh {
            mesh,
            lid,
            description: desc,
        })
    };
    match g.kind {
        GeometryKind::Hemisphere => {
            let r = v(d.radius);
            let ax = hemisphere_graded(r, n, (n / 4).max(2), 0.6)?;
            revolution(
                ax,
                format!("hemisphere a = {r} m, {n} × {} panels (graded)", n / 4),
            )
        }
        GeometryKind::Cylinder => {
            let (r, t) = (v(d.radius), v(d.draft));
            let h = std::f64::consts::TAU * r / n as f64;
            let ax = vertical_cylinder(r, t, n, count(t, h), count(r, h))?;
            revolution(ax, format!("vertical cylinder a = {r} m, draft {t} m"))
        }
        GeometryKind::Annulus => {
            let (r, b, t) = (v(d.radius), v(d.inner_radius), v(d.draft));
            let h = std::f64::consts::TAU * r / n as f64;
            let ax = annulus(r, b, t, n, count(t, h), count((r - b).abs(), h))?;
            revolution(ax, format!("annulus a = {r} m, b = {b} m, draft {t} m"))
        }
        GeometryKind::Float => {
            let r = v(d.radius);
            let f = ConicalFloat::exercise_3_3(r);
            let h = std::f64::consts::TAU * r / n as f64;
            let cone = (f.a - f.b).hypot(f.bottom_depth() - f.c);
            let ax = f.closed(n, count(f.c, h), count(cone, h), count(f.bottom_depth(), h))?;
            revolution(
                ax,
                format!("Ex. 3.3 float a = {r} m (closed, hole of radius {})", f.b),
            )
        }
        GeometryKind::Box | GeometryKind::Plate => {
            let even = |k: usize| k + k % 2;
            let (mesh, desc) = if g.kind == GeometryKind::Box {
                let (l, w, t) = (v(d.length), v(d.width), v(d.draft));
                let h = l.max(w).max(t) / n as f64;
                (
                    rectangular_box(l, w, t, even(count(l, h)), even(count(w, h)), count(t, h))?,
                    format!("box {l} × {w} m, draft {t} m"),
                )
            } else {
                let (w, th, t) = (v(d.width), v(d.thickness), v(d.draft));
                let h = w.max(t) / n as f64;
                (
                    thin_plate(w, th, t, even(count(w, h)), count(t, h))?,
                    format!("plate {w} m wide, {th} m thick, draft {t} m"),
                )
            };
            let sym = match opts.symmetry {
                SymmetryChoice::Auto | SymmetryChoice::MirrorXy => Symmetry::MirrorXY,
                SymmetryChoice::MirrorY => Symmetry::MirrorY,
                SymmetryChoice::None => Symmetry::None,
                SymmetryChoice::Rotation => {
                    return Err(BemError::out_of_range(
                        "symmetry",
                        "rotation",
                        &format!(
                            "none, mirror-y or mirror-xy (a {} is not a body of revolution)",
                            g.kind.name()
                        ),
                    ))
                }
            };
            let part = SymmetricMesh::from_full(&mesh, sym)?;
            let lid = if opts.lid {
                Some(lid_part(&lid_from_waterline(&mesh, 2)?, sym))
            } else {
                None
            };
            Ok(PreparedMesh {
                mesh: part,
                lid,
                description: desc,
            })
        }
    }
}

/// Read a mesh file (STL, WAMIT `.gdf`, NEMOH `.dat`), clip it at z = 0 if asked, choose its
/// symmetry, check it is a usable closed wetted surface, and add a lid from its waterline.
pub fn prepare_file(path: &Path, opts: &MeshOptions) -> Result<PreparedMesh, BemError> {
    prepare_mesh(read_mesh(path)?, &format!("mesh {}", path.display()), opts)
}

/// [`prepare_file`] on a mesh already in memory (with its symmetry flags; a plain mesh for
/// one given as vertices and faces), `description` naming it for provenance.
pub fn prepare_mesh(
    mut m: SymmetricMesh,
    description: &str,
    opts: &MeshOptions,
) -> Result<PreparedMesh, BemError> {
    if opts.clip {
        m.part = m.part.clipped_at_waterline();
    }
    let sym = match opts.symmetry {
        SymmetryChoice::Auto => m.symmetry,
        SymmetryChoice::None => Symmetry::None,
        SymmetryChoice::MirrorY => Symmetry::MirrorY,
        SymmetryChoice::MirrorXy => Symmetry::MirrorXY,
        SymmetryChoice::Rotation => {
            return Err(BemError::out_of_range(
                "symmetry",
                "rotation",
                "none, mirror-y or mirror-xy for a mesh file (rotation needs a generated body of revolution)",
            ))
        }
    };
    let mut full = m.full();
    // Panels lying in the free surface z = 0 are an interior lid, as WAMIT's irregular-frequency
    // removal (IRR = 1) has them in the .gdf: take them out of the wetted surface and use them
    // as the lid.
    let tol = 1e-6 * full.size().max(1e-300);
    let (surface, wetted): (Vec<_>, Vec<_>) = full
        .faces
        .iter()
        .partition(|f| f.indices().iter().all(|&v| full.vertices[v].z.abs() <= tol));
    let mut file_lid = None;
    let part = if !surface.is_empty() && !wetted.is_empty() {
        let wet = Mesh {
            vertices: full.vertices.clone(),
            faces: wetted,
        }
        .compacted();
        file_lid = Some(
            Mesh {
                vertices: full.vertices.clone(),
                faces: surface,
            }
            .compacted(),
        );
        full = wet;
        SymmetricMesh::from_full(&full, sym)?
    } else if sym == m.symmetry {
        m
    } else {
        SymmetricMesh::from_full(&full, sym)?
    };
    // Check before building the lid, for a clear message on a bad mesh.
    full.check(&[])?;
    let lid = match (opts.lid, file_lid) {
        (false, _) => None,
        (true, Some(l)) => Some(lid_part(&l, part.symmetry)),
        (true, None) => {
            let l = lid_from_waterline(&full, 2).map_err(|e| {
                BemError::Mesh(format!(
                    "cannot build the interior lid from the waterline ({e}); solve without a lid"
                ))
            })?;
            Some(lid_part(&l, part.symmetry))
        }
    };
    Ok(PreparedMesh {
        mesh: part,
        lid,
        description: description.to_string(),
    })
}

/// The lid points in the fundamental region of `sym` (their images give the whole lid; a
/// point on a symmetry plane appears twice, which only repeats an equation).
pub fn lid_part(lid: &Mesh, sym: Symmetry) -> Mesh {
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

#[cfg(test)]
mod tests {
    use super::*;

    fn plain(f: &str) -> String {
        f.to_string()
    }

    #[test]
    fn a_dimension_the_kind_does_not_take_is_refused() {
        let e = Geometry::new(
            GeometryKind::Hemisphere,
            Dimensions {
                radius: Some(5.0),
                draft: Some(99.0),
                ..Default::default()
            },
            &plain,
        )
        .unwrap_err()
        .to_string();
        assert!(
            e.contains("draft = 99") && e.contains("draught is its radius"),
            "{e}"
        );
    }

    #[test]
    fn missing_and_negative_dimensions_are_named() {
        let e = Geometry::new(
            GeometryKind::Cylinder,
            Dimensions {
                radius: Some(5.0),
                ..Default::default()
            },
            &|f: &str| format!("--{}", f.replace('_', "-")),
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("--draft"), "{e}");
        let e = Geometry::new(
            GeometryKind::Cylinder,
            Dimensions {
                radius: Some(-5.0),
                draft: Some(1.0),
                ..Default::default()
            },
            &plain,
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("radius") && e.contains("-5"), "{e}");
        let e = Geometry::new(
            GeometryKind::Annulus,
            Dimensions {
                radius: Some(5.0),
                inner_radius: Some(6.0),
                draft: Some(1.0),
                ..Default::default()
            },
            &plain,
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("inner_radius = 6"), "{e}");
    }

    #[test]
    fn a_prepared_hemisphere_has_the_hemisphere_volume() {
        let g = Geometry::new(
            GeometryKind::Hemisphere,
            Dimensions {
                radius: Some(5.0),
                ..Default::default()
            },
            &plain,
        )
        .unwrap();
        let p = prepare_geometry(&g, &MeshOptions::default()).unwrap();
        assert!(p.lid.is_some());
        let h = crate::hydrostatics::hydrostatics(&p.mesh.full().panels().unwrap()).unwrap();
        let exact = 2.0 / 3.0 * std::f64::consts::PI * 125.0;
        // Flat panels inscribed in the sphere: the volume deficit is O((2π/n)²), ≈ 0.5 % at 64.
        assert!(
            (h.volume / exact - 1.0).abs() < 1e-2,
            "{} vs {exact}",
            h.volume
        );
        assert_eq!(g.draught(), 5.0);
    }
}
