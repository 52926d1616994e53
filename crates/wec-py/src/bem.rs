//! `wec.mesh` bodies and `wec.bem`: the boundary-element solver of `wec-bem` (MODEL.md §2,
//! §6; (3.17)–(3.24)) on a body meshed by `wec_bem::geometry`, the same as `wec bem`.

use std::path::PathBuf;

use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyReadonlyArray2};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use wec_bem::geometry::{
    self, Dimensions, Geometry, GeometryKind, MeshOptions, PreparedMesh, SymmetryChoice,
};
use wec_bem::{solve, Body, Face, Mesh, Point, Problem, SolverOptions, SymmetricMesh};
use wec_hydro::{Depth, Mode};

use crate::{interruptible, value_error, Guard};

/// A body ready for the solver (Python class `wec._wec.Body`).
#[pyclass(name = "Body", module = "wec._wec", frozen)]
pub struct PyBody {
    meshed: PreparedMesh,
}

fn options(panels: usize, symmetry: &str, lid: bool, clip: bool) -> PyResult<MeshOptions> {
    let symmetry = SymmetryChoice::parse(symmetry).ok_or_else(|| {
        value_error(format!(
            "symmetry = '{symmetry}' is not allowed: expected auto, none, mirror-y, mirror-xy or rotation"
        ))
    })?;
    Ok(MeshOptions {
        panels,
        symmetry,
        lid,
        clip,
    })
}

/// A generated body: `kind` hemisphere, cylinder, annulus, float, box or plate, with the
/// dimensions it takes [m] (`wec_bem::geometry`); `panels` around (bodies of revolution) or
/// along the longest edge.
#[pyfunction]
#[pyo3(signature = (kind, radius=None, inner_radius=None, draft=None, length=None, width=None, thickness=None, panels=64, symmetry="auto", lid=true))]
#[allow(clippy::too_many_arguments)]
pub fn mesh_generated(
    kind: &str,
    radius: Option<f64>,
    inner_radius: Option<f64>,
    draft: Option<f64>,
    length: Option<f64>,
    width: Option<f64>,
    thickness: Option<f64>,
    panels: usize,
    symmetry: &str,
    lid: bool,
) -> PyResult<PyBody> {
    let k = GeometryKind::parse(kind).ok_or_else(|| {
        value_error(format!(
            "body kind '{kind}' is not known: expected hemisphere, cylinder, annulus, float, box or plate"
        ))
    })?;
    let dims = Dimensions {
        radius,
        inner_radius,
        draft,
        length,
        width,
        thickness,
    };
    let opts = options(panels, symmetry, lid, false)?;
    let meshed = Guard::run(|| {
        let g = Geometry::new(k, dims, &|f: &str| f.to_string())?;
        geometry::prepare_geometry(&g, &opts)
    })?;
    Ok(PyBody { meshed })
}

/// A body from a mesh file (`.stl`, `.gdf`, `.dat`).
#[pyfunction]
#[pyo3(signature = (path, clip=false, symmetry="auto", lid=true))]
pub fn mesh_file(path: PathBuf, clip: bool, symmetry: &str, lid: bool) -> PyResult<PyBody> {
    let opts = options(64, symmetry, lid, clip)?;
    let meshed = Guard::run(|| geometry::prepare_file(&path, &opts))?;
    Ok(PyBody { meshed })
}

/// A body from vertices `(n, 3)` [m] and faces `(m, 3)` or `(m, 4)` (0-based vertex
/// indices, counter-clockwise seen from the water: outward normals).
#[pyfunction]
#[pyo3(signature = (vertices, faces, clip=false, symmetry="none", lid=true))]
pub fn mesh_arrays(
    vertices: PyReadonlyArray2<f64>,
    faces: PyReadonlyArray2<i64>,
    clip: bool,
    symmetry: &str,
    lid: bool,
) -> PyResult<PyBody> {
    let v = vertices.as_array();
    if v.ncols() != 3 {
        return Err(value_error(format!(
            "vertices has shape {:?}; expected (n, 3)",
            v.shape()
        )));
    }
    let f = faces.as_array();
    if f.ncols() != 3 && f.ncols() != 4 {
        return Err(value_error(format!(
            "faces has shape {:?}; expected (m, 3) triangles or (m, 4) quadrilaterals",
            f.shape()
        )));
    }
    let points: Vec<Point> = v
        .rows()
        .into_iter()
        .map(|r| Point::new(r[0], r[1], r[2]))
        .collect();
    let mut fs = Vec::with_capacity(f.nrows());
    for (k, row) in f.rows().into_iter().enumerate() {
        let idx: Vec<usize> = row
            .iter()
            .map(|&i| {
                usize::try_from(i)
                    .ok()
                    .filter(|&i| i < points.len())
                    .ok_or_else(|| {
                        value_error(format!(
                            "faces[{k}] = {:?}: vertex index out of range 0..{}",
                            row.to_vec(),
                            points.len()
                        ))
                    })
            })
            .collect::<PyResult<_>>()?;
        let face = Face::from_indices(&idx)
            .ok_or_else(|| value_error(format!("faces[{k}] = {idx:?}: not a valid face")))?;
        fs.push(face);
    }
    let opts = options(64, symmetry, lid, clip)?;
    let meshed = Guard::run(|| {
        let mesh = Mesh::new(points, fs)?;
        geometry::prepare_mesh(SymmetricMesh::plain(mesh), "mesh from arrays", &opts)
    })?;
    Ok(PyBody { meshed })
}

#[pymethods]
impl PyBody {
    /// What the body is.
    #[getter]
    fn description(&self) -> String {
        self.meshed.description.clone()
    }

    /// Panels of the whole wetted surface.
    #[getter]
    fn n_panels(&self) -> usize {
        self.meshed.mesh.full().n_panels()
    }

    /// The symmetry the solver uses (`Rotation(64)`, `MirrorXY`, `None`).
    #[getter]
    fn symmetry(&self) -> String {
        format!("{:?}", self.meshed.mesh.symmetry)
    }

    /// Vertices `(n, 3)` [m] and faces `(m, 4)` (a triangle repeats its last index) of the
    /// whole wetted surface.
    fn arrays<'py>(
        &self,
        py: Python<'py>,
    ) -> (
        Bound<'py, numpy::PyArray2<f64>>,
        Bound<'py, numpy::PyArray2<i64>>,
    ) {
        let full = self.meshed.mesh.full();
        let v = Array2::from_shape_fn((full.vertices.len(), 3), |(i, k)| full.vertices[i][k]);
        let f = Array2::from_shape_fn((full.faces.len(), 4), |(i, k)| {
            let idx = full.faces[i].indices();
            idx.get(k).or(idx.last()).copied().unwrap_or(0) as i64
        });
        (v.into_pyarray(py), f.into_pyarray(py))
    }
}

/// Solve radiation and diffraction for `body` at `omega` [rad/s] and headings [deg]; the
/// dict of [`crate::hydro`] plus `n_panels`, `seconds_per_frequency`, `description`.
#[pyfunction]
#[pyo3(signature = (body, omega, headings_deg, density, gravity, depth=None, dofs=None, rotation_centre=None, name="body".to_string(), infinite_frequency=true))]
#[allow(clippy::too_many_arguments)]
pub fn bem<'py>(
    py: Python<'py>,
    body: &PyBody,
    omega: Vec<f64>,
    headings_deg: Vec<f64>,
    density: f64,
    gravity: f64,
    depth: Option<f64>,
    dofs: Option<Vec<String>>,
    rotation_centre: Option<[f64; 3]>,
    name: String,
    infinite_frequency: bool,
) -> PyResult<Bound<'py, PyDict>> {
    let depth = match depth {
        None => Depth::Infinite,
        Some(h) if h == f64::INFINITY => Depth::Infinite,
        Some(h) => Depth::Finite(h),
    };
    let modes: Vec<Mode> = match dofs {
        None => Mode::ALL.to_vec(),
        Some(v) => v
            .iter()
            .map(|t| {
                Mode::parse(&t.trim().to_ascii_lowercase()).ok_or_else(|| {
                    value_error(format!(
                        "dofs: '{t}' is not a mode (expected surge, sway, heave, roll, pitch, yaw)"
                    ))
                })
            })
            .collect::<PyResult<_>>()?,
    };
    if modes.is_empty() {
        return Err(value_error("dofs is empty: expected at least one mode"));
    }
    if let Some(b) = headings_deg.iter().find(|b| !b.is_finite()) {
        return Err(value_error(format!(
            "wave_direction = {b} is out of range: expected finite angles in degrees"
        )));
    }
    if headings_deg.is_empty() {
        return Err(value_error(
            "wave_direction is empty: give at least one heading",
        ));
    }
    let centre = rotation_centre.unwrap_or([0.0; 3]);
    let meshed = body.meshed.clone();
    let opts = SolverOptions {
        density,
        gravity,
        depth,
        headings: headings_deg.iter().map(|b| b.to_radians()).collect(),
        infinite_frequency,
        zero_frequency: false,
        diffraction: true,
    };
    let r = interruptible(py, move || {
        let symmetry = meshed.mesh.symmetry;
        let mut b = Body::new(&name, meshed.mesh.part)
            .with_modes(&modes)
            .with_rotation_centre(Point::new(centre[0], centre[1], centre[2]));
        if let Some(l) = meshed.lid {
            b = b.with_lid(l);
        }
        let problem = Problem {
            bodies: vec![b],
            symmetry,
        };
        solve(&problem, &omega, &opts)
    })?;
    let d = crate::hydro::to_dict(py, &r.hydro, Some(&r.froude_krylov), Some(&r.diffraction))?;
    d.set_item("n_panels", r.n_panels)?;
    d.set_item("seconds_per_frequency", r.seconds_per_frequency)?;
    d.set_item("description", body.meshed.description.clone())?;
    Ok(d)
}
