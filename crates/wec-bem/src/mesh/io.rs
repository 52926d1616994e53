//! Mesh files: STL (ASCII and binary), WAMIT `.gdf` (low order) and NEMOH `.dat`.
//!
//! Readers return a [`SymmetricMesh`]: GDF's `ISX/ISY` flags and NEMOH's symmetry flag say
//! that the file holds a half or a quarter of the body. Errors name the file and the line.

use std::io::Cursor;
use std::path::Path;

use crate::error::BemError;
use crate::mesh::{Face, Mesh, Point};
use crate::symmetry::{SymmetricMesh, Symmetry};

/// Read a mesh file, choosing the format by extension: `.stl`, `.gdf`, `.dat` / `.nemoh`.
pub fn read_mesh(path: &Path) -> Result<SymmetricMesh, BemError> {
    let name = path.display().to_string();
    let io = |source| BemError::Io {
        file: name.clone(),
        source,
    };
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(|e| e.to_ascii_lowercase())
        .unwrap_or_default();
    // Bounded reads (wec_waves::files): a text format refuses binary data at once.
    let read_text = || wec_waves::files::read_text(path).map_err(io);
    match ext.as_str() {
        "stl" => {
            let bytes = wec_waves::files::read_bytes(path).map_err(io)?;
            read_stl_bytes(&bytes, &name).map(SymmetricMesh::plain)
        }
        "gdf" => read_gdf_str(&read_text()?, &name),
        "dat" | "nemoh" => read_nemoh_str(&read_text()?, &name),
        _ => Err(BemError::Parse {
            file: name,
            line: 0,
            message: format!(
                "unknown mesh format '.{ext}': expected .stl, .gdf (WAMIT) or .dat (NEMOH)"
            ),
        }),
    }
}

/// Parse STL (ASCII or binary) from memory; `name` is used in errors. Vertices are shared by
/// exact equality; STL normals are ignored (the vertex order defines the normal).
pub fn read_stl_bytes(bytes: &[u8], name: &str) -> Result<Mesh, BemError> {
    // A binary STL states its triangle count in bytes 80..84 and is then exactly
    // 84 + 50·count bytes long; check that before the parser allocates for the count.
    // (stl_io takes a file whose first line starts with "solid " as ASCII, any other as binary.)
    let ascii = bytes.starts_with(b"solid ");
    if !ascii {
        if bytes.len() < 84 {
            return Err(BemError::Parse {
                file: name.to_string(),
                line: 0,
                message: format!(
                    "not a readable STL file: {} bytes, shorter than a binary STL header (84)",
                    bytes.len()
                ),
            });
        }
        let count = u32::from_le_bytes([bytes[80], bytes[81], bytes[82], bytes[83]]) as u64;
        let expected = 84 + 50 * count;
        if expected != bytes.len() as u64 {
            return Err(BemError::Parse {
                file: name.to_string(),
                line: 0,
                message: format!(
                    "binary STL header says {count} triangles ({expected} bytes), the file has {} bytes",
                    bytes.len()
                ),
            });
        }
    }
    let mut cur = Cursor::new(bytes);
    let stl = stl_io::read_stl(&mut cur).map_err(|e| BemError::Parse {
        file: name.to_string(),
        line: 0,
        message: format!("not a readable STL file: {e}"),
    })?;
    let vertices: Vec<Point> = stl
        .vertices
        .iter()
        .map(|v| Point::new(v.0[0] as f64, v.0[1] as f64, v.0[2] as f64))
        .collect();
    if let Some(k) = vertices
        .iter()
        .position(|p| !(p.x.is_finite() && p.y.is_finite() && p.z.is_finite()))
    {
        return Err(BemError::Parse {
            file: name.to_string(),
            line: 0,
            message: format!("vertex {} has a non-finite coordinate", k + 1),
        });
    }
    let faces: Vec<Face> = stl
        .faces
        .iter()
        .filter_map(|f| Face::from_indices(&f.vertices))
        .collect();
    if faces.is_empty() {
        return Err(BemError::Parse {
            file: name.to_string(),
            line: 0,
            message: "the STL file has no (non-degenerate) triangles".into(),
        });
    }
    Mesh::new(vertices, faces)
}

fn parse_num<T: std::str::FromStr>(
    tok: Option<(usize, &str)>,
    name: &str,
    what: &str,
) -> Result<T, BemError> {
    match tok {
        Some((line, w)) => w.parse::<T>().map_err(|_| BemError::Parse {
            file: name.to_string(),
            line,
            message: format!("expected {what}, found '{w}'"),
        }),
        None => Err(BemError::Parse {
            file: name.to_string(),
            line: 0,
            message: format!("unexpected end of file: expected {what}"),
        }),
    }
}

/// Parse a WAMIT low-order geometry file (`.gdf`): a title line, `ULEN GRAV`, `ISX ISY`,
/// `NPAN`, then 4 vertices (12 numbers, free format) per panel; a triangle repeats a vertex.
/// `ISX = 1` / `ISY = 1` mean the file holds the half `x ≥ 0` / `y ≥ 0`.
pub fn read_gdf_str(s: &str, name: &str) -> Result<SymmetricMesh, BemError> {
    let mut lines = s.lines();
    lines.next(); // title
    let body: String = lines.collect::<Vec<_>>().join("\n");
    // Keep line numbers: the title is line 1. WAMIT reads the header line by line (Fortran
    // list-directed), so text after its numbers is a comment ("1 9.81  ULEN GRAV", as Rhino's
    // export writes): keep the first two numbers of lines 2 and 3 and the first of line 4.
    let mut toks = body.lines().enumerate().flat_map(|(i, l)| {
        let keep = match i {
            0 | 1 => 2,
            2 => 1,
            _ => usize::MAX,
        };
        l.split_whitespace().take(keep).map(move |w| (i + 2, w))
    });
    let _ulen: f64 = parse_num(toks.next(), name, "ULEN (a number)")?;
    let _grav: f64 = parse_num(toks.next(), name, "GRAV (a number)")?;
    let isx: i64 = parse_num(toks.next(), name, "ISX (0 or 1)")?;
    let isy: i64 = parse_num(toks.next(), name, "ISY (0 or 1)")?;
    let npan_tok = toks.next();
    let npan: usize = parse_num(npan_tok, name, "NPAN (number of panels)")?;
    // Each panel is 12 numbers of at least 2 bytes ("0 "): cap the count by the file size
    // before allocating anything for it.
    let room = s.len() / 24;
    if npan > room {
        return Err(BemError::Parse {
            file: name.to_string(),
            line: npan_tok.map_or(0, |t| t.0),
            message: format!(
                "NPAN = {npan} panels, but the file ({} bytes) has room for at most {room}",
                s.len()
            ),
        });
    }
    let mut polys = Vec::with_capacity(npan);
    for k in 0..npan {
        let mut pts = Vec::with_capacity(4);
        for _ in 0..4 {
            let mut c = [0.0f64; 3];
            for x in &mut c {
                let tok = toks.next();
                *x = parse_num(
                    tok,
                    name,
                    &format!("a vertex coordinate of panel {}", k + 1),
                )?;
                if !x.is_finite() {
                    return Err(BemError::Parse {
                        file: name.to_string(),
                        line: tok.map_or(0, |t| t.0),
                        message: format!(
                            "vertex coordinate '{}' of panel {} is not a finite number",
                            tok.map_or("", |t| t.1),
                            k + 1
                        ),
                    });
                }
            }
            pts.push(Point::new(c[0], c[1], c[2]));
        }
        polys.push(pts);
    }
    let symmetry = match (isx != 0, isy != 0) {
        (false, false) => Symmetry::None,
        (true, false) => Symmetry::MirrorX,
        (false, true) => Symmetry::MirrorY,
        (true, true) => Symmetry::MirrorXY,
    };
    let mesh = Mesh::from_polygons(&polys);
    let tol = 1e-9 * mesh.size().max(1e-300);
    Ok(SymmetricMesh {
        part: mesh.merged_vertices(tol),
        symmetry,
    })
}

/// Parse a NEMOH mesh (`.dat`): `2 ISYM`, then `id x y z` lines ended by `0 0 0 0`, then
/// `n1 n2 n3 n4` panels (1-based node ids) ended by `0 0 0 0`. `ISYM = 1`: the file holds the
/// half `y ≥ 0`.
pub fn read_nemoh_str(s: &str, name: &str) -> Result<SymmetricMesh, BemError> {
    let mut lines = s.lines().enumerate().filter(|(_, l)| !l.trim().is_empty());
    let err = |line: usize, message: String| BemError::Parse {
        file: name.to_string(),
        line,
        message,
    };
    let (l0, head) = lines.next().ok_or_else(|| err(0, "empty file".into()))?;
    let h: Vec<&str> = head.split_whitespace().collect();
    if h.len() < 2 {
        return Err(err(l0 + 1, "expected the header '2 ISYM'".into()));
    }
    let isym: i64 = h[1]
        .parse()
        .map_err(|_| err(l0 + 1, format!("expected ISYM (0 or 1), found '{}'", h[1])))?;
    let mut ids = std::collections::HashMap::new();
    let mut vertices = Vec::new();
    let mut faces = Vec::new();
    let mut in_nodes = true;
    for (i, l) in lines {
        let w: Vec<&str> = l.split_whitespace().collect();
        if in_nodes {
            if w.len() < 4 {
                return Err(err(i + 1, "expected a node 'id x y z'".into()));
            }
            let id: i64 = w[0]
                .parse()
                .map_err(|_| err(i + 1, format!("expected a node id, found '{}'", w[0])))?;
            if id == 0 {
                in_nodes = false;
                continue;
            }
            let mut c = [0.0; 3];
            for k in 0..3 {
                c[k] = w[k + 1]
                    .parse::<f64>()
                    .ok()
                    .filter(|v| v.is_finite())
                    .ok_or_else(|| {
                        err(
                            i + 1,
                            format!("expected a finite coordinate, found '{}'", w[k + 1]),
                        )
                    })?;
            }
            ids.insert(id, vertices.len());
            vertices.push(Point::new(c[0], c[1], c[2]));
        } else {
            if w.len() < 4 {
                return Err(err(i + 1, "expected a panel 'n1 n2 n3 n4'".into()));
            }
            let mut idx = [0usize; 4];
            let mut all_zero = true;
            for k in 0..4 {
                let id: i64 = w[k]
                    .parse()
                    .map_err(|_| err(i + 1, format!("expected a node id, found '{}'", w[k])))?;
                if id != 0 {
                    all_zero = false;
                }
                if id != 0 {
                    idx[k] = *ids
                        .get(&id)
                        .ok_or_else(|| err(i + 1, format!("panel refers to unknown node {id}")))?;
                }
            }
            if all_zero {
                break;
            }
            if let Some(f) = Face::from_indices(&idx) {
                faces.push(f);
            }
        }
    }
    if faces.is_empty() {
        return Err(err(0, "no panels".into()));
    }
    Ok(SymmetricMesh {
        part: Mesh::new(vertices, faces)?,
        symmetry: if isym == 1 {
            Symmetry::MirrorY
        } else {
            Symmetry::None
        },
    })
}

/// Write a mesh as a WAMIT `.gdf` file (the whole mesh, `ISX = ISY = 0`; triangles repeat
/// their last vertex), by the output-file policy of [`wec_waves::files`].
pub fn write_gdf(path: &Path, mesh: &Mesh, title: &str) -> Result<(), BemError> {
    let name = path.display().to_string();
    let io = |source| BemError::Io {
        file: name.clone(),
        source,
    };
    let mut s = String::new();
    s.push_str(&format!("{title}\n1.0 9.81\n0 0\n{}\n", mesh.n_panels()));
    for face in &mesh.faces {
        let idx = face.indices();
        for k in 0..4 {
            let p = mesh.vertices[idx[k.min(idx.len() - 1)]];
            s.push_str(&format!("{:.12e} {:.12e} {:.12e}\n", p.x, p.y, p.z));
        }
    }
    wec_waves::files::write_file(path, s.as_bytes()).map_err(io)
}

/// Write a mesh as an ASCII STL file (quadrilaterals split into two triangles), by the
/// output-file policy of [`wec_waves::files`].
pub fn write_stl_ascii(path: &Path, mesh: &Mesh) -> Result<(), BemError> {
    let name = path.display().to_string();
    let io = |source| BemError::Io {
        file: name.clone(),
        source,
    };
    let mut s = String::from("solid wec\n");
    let tri = |s: &mut String, a: Point, b: Point, c: Point| {
        let n = (b - a).cross(&(c - a)).normalize();
        s.push_str(&format!(
            "facet normal {} {} {}\n outer loop\n",
            n.x, n.y, n.z
        ));
        for p in [a, b, c] {
            s.push_str(&format!("  vertex {:.9e} {:.9e} {:.9e}\n", p.x, p.y, p.z));
        }
        s.push_str(" endloop\nendfacet\n");
    };
    for f in &mesh.faces {
        let v: Vec<Point> = f.indices().iter().map(|&k| mesh.vertices[k]).collect();
        tri(&mut s, v[0], v[1], v[2]);
        if v.len() == 4 {
            tri(&mut s, v[0], v[2], v[3]);
        }
    }
    s.push_str("endsolid wec\n");
    wec_waves::files::write_file(path, s.as_bytes()).map_err(io)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::generate::hemisphere;

    #[test]
    fn gdf_round_trip_keeps_the_panels() {
        let m = hemisphere(1.0, 12, 4)
            .unwrap()
            .mesh(Symmetry::None)
            .unwrap()
            .part;
        let dir = std::env::temp_dir().join(format!("wec-bem-gdf-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let p = dir.join("h.gdf");
        write_gdf(&p, &m, "hemisphere").unwrap();
        let r = read_mesh(&p).unwrap();
        assert_eq!(r.symmetry, Symmetry::None);
        assert_eq!(r.part.n_panels(), m.n_panels());
        let (a, b) = (m.check(&[]).unwrap(), r.part.check(&[]).unwrap());
        assert!((a.volume - b.volume).abs() < 1e-9);
        let s = dir.join("h.stl");
        write_stl_ascii(&s, &m).unwrap();
        let t = read_mesh(&s).unwrap().part;
        assert!((t.check(&[]).unwrap().volume - a.volume).abs() < 1e-5);
        std::fs::remove_dir_all(&dir).ok();
    }

    #[test]
    fn nemoh_file_is_read_with_its_symmetry() {
        let s = "2 1\n1 0 0 0\n2 1 0 0\n3 1 0 -1\n4 0 0 -1\n0 0 0 0\n1 4 3 2\n0 0 0 0\n";
        let m = read_nemoh_str(s, "x.dat").unwrap();
        assert_eq!(m.symmetry, Symmetry::MirrorY);
        assert_eq!(m.part.n_panels(), 1);
        let p = m.part.panels().unwrap();
        assert!((p[0].area - 1.0).abs() < 1e-15);
    }

    #[test]
    fn malformed_files_give_errors_naming_the_line() {
        let e = read_gdf_str("title\n1 9.81\n0 0\n1\n0 0 0\n1 0 x\n", "b.gdf").unwrap_err();
        let msg = e.to_string();
        assert!(msg.starts_with("b.gdf:6:"), "{msg}");
        // NPAN larger than the file can hold is refused before allocating.
        let e =
            read_gdf_str("title\n1 9.81\n0 0\n2\n0 0 0 1 0 0 1 1 0 0 1 0\n", "c.gdf").unwrap_err();
        assert!(
            e.to_string().contains(
                "c.gdf:4: NPAN = 2 panels, but the file (43 bytes) has room for at most 1"
            ),
            "{e}"
        );
        let e =
            read_gdf_str("title\n1 9.81\n0 0\n1\n0 0 0 1 0 0 1 1 0 0 1\n", "d.gdf").unwrap_err();
        assert!(e.to_string().contains("end of file"), "{e}");
        assert!(read_stl_bytes(b"garbage", "g.stl").is_err());
        let e = read_mesh(Path::new("/nonexistent/mesh.gdf")).unwrap_err();
        assert!(e.to_string().contains("/nonexistent/mesh.gdf"));
    }
}
