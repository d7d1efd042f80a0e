//! Wavefront OBJ meshes, read with `tobj`: `v`, `vt`, `vn` and polygonal `f` lines (fan
//! triangulated); every object and group becomes a mesh of its own.
//!
//! Before `tobj` parses the file we scan its face lines ourselves, so that a face with fewer
//! than three vertices or an index out of range is reported with its line number.

use super::{FaceSink, Loaded, LoadedMesh, MeshError};
use glam::{Vec2, Vec3};
use std::path::Path;

/// Checks every `f` line: at least 3 vertices, position indices (1-based, or negative =
/// relative to the end) within the vertices defined so far.
fn scan_faces(path: &Path, text: &str) -> Result<(), MeshError> {
    let mut vertices = 0i64;
    for (lineno, line) in text.lines().enumerate() {
        let mut words = line.split_whitespace();
        match words.next() {
            Some("v") => vertices += 1,
            Some("f") => {
                let refs: Vec<&str> = words.collect();
                if refs.len() < 3 {
                    return Err(MeshError::ShortFace {
                        file: path.to_path_buf(),
                        element: "face on line".into(),
                        item: lineno + 1,
                        count: refs.len(),
                    });
                }
                for r in refs {
                    let first = r.split('/').next().unwrap_or("");
                    let ix: i64 = first.parse().map_err(|_| MeshError::Malformed {
                        file: path.to_path_buf(),
                        format: "OBJ",
                        detail: format!("line {}: bad vertex reference '{r}'", lineno + 1),
                    })?;
                    let zero_based = if ix < 0 { vertices + ix } else { ix - 1 };
                    if ix == 0 || zero_based < 0 || zero_based >= vertices {
                        return Err(MeshError::IndexOutOfRange {
                            file: path.to_path_buf(),
                            element: "face on line".into(),
                            item: lineno + 1,
                            index: ix,
                            count: vertices as usize,
                        });
                    }
                }
            }
            _ => {}
        }
    }
    Ok(())
}

/// Reads the OBJ file at `path`: one mesh per object or group, all with `material`.
pub fn load_obj(path: &Path, material: u32) -> Result<Loaded, MeshError> {
    let bytes =
        crate::params::limits::read_bounded(path, crate::params::limits::MAX_MESH_FILE_BYTES)
            .map_err(|source| MeshError::Io {
                file: path.to_path_buf(),
                source,
            })?;
    let text = String::from_utf8_lossy(&bytes);
    scan_faces(path, &text)?;
    let options = tobj::LoadOptions {
        single_index: true,
        triangulate: true,
        ignore_points: true,
        ignore_lines: true,
    };
    let mut reader = std::io::Cursor::new(bytes.as_slice());
    let (models, _materials) = tobj::load_obj_buf(&mut reader, &options, |_| {
        Err(tobj::LoadError::OpenFileFailed)
    })
    .map_err(|e| MeshError::Malformed {
        file: path.to_path_buf(),
        format: "OBJ",
        detail: e.to_string(),
    })?;
    let mut meshes = Vec::new();
    let mut degenerate = 0;
    for model in models {
        let m = &model.mesh;
        let positions: Vec<Vec3> = m
            .positions
            .chunks_exact(3)
            .map(|p| Vec3::new(p[0], p[1], p[2]))
            .collect();
        if let Some(i) = positions.iter().position(|p| !p.is_finite()) {
            return Err(MeshError::NanCoordinate {
                file: path.to_path_buf(),
                element: format!("object '{}' vertex", model.name),
                item: i,
            });
        }
        let mut sink = FaceSink::new(&positions);
        for tri in m.indices.chunks_exact(3) {
            if tri.iter().any(|&i| i as usize >= positions.len()) {
                return Err(MeshError::IndexOutOfRange {
                    file: path.to_path_buf(),
                    element: format!("object '{}' face", model.name),
                    item: 0,
                    index: tri.iter().copied().max().unwrap_or(0) as i64,
                    count: positions.len(),
                });
            }
            sink.polygon(tri);
        }
        degenerate += sink.degenerate;
        let indices = sink.indices;
        let source_face = sink.source_face;
        let normals = if m.normals.len() == m.positions.len() {
            m.normals
                .chunks_exact(3)
                .map(|n| Vec3::new(n[0], n[1], n[2]).normalize_or_zero())
                .collect()
        } else {
            Vec::new()
        };
        let uvs = if m.texcoords.len() / 2 == positions.len() {
            m.texcoords
                .chunks_exact(2)
                .map(|t| Vec2::new(t[0], t[1]))
                .collect()
        } else {
            Vec::new()
        };
        meshes.push(LoadedMesh::new(
            positions,
            indices,
            normals,
            uvs,
            material,
            source_face,
        ));
    }
    Ok(Loaded {
        meshes,
        degenerate,
        warnings: Vec::new(),
    })
}
