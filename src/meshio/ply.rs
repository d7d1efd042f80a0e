//! PLY meshes (G. Turk, "The PLY Polygon File Format", 1994), read with `ply-rs-bw`: ascii,
//! binary little and big endian.
//!
//! Read: `element vertex` with `x, y, z` (any numeric type), optional normals `nx, ny, nz`
//! and texture coordinates (`u, v`, `s, t` or `texture_u, texture_v`); `element face` with a
//! list `vertex_indices` or `vertex_index` of any integer types. Other elements and
//! properties are skipped.

use super::{FaceSink, Loaded, LoadedMesh, MeshError};
use crate::geometry::TriangleMesh;
use glam::Vec3;
use ply_rs_bw::parser::Parser;
use ply_rs_bw::ply::{DefaultElement, ElementDef, Property, PropertyType, ScalarType};
use std::path::Path;

/// A scalar property as f64, or `None` for a list.
fn scalar(p: &Property) -> Option<f64> {
    Some(match *p {
        Property::Char(x) => x as f64,
        Property::UChar(x) => x as f64,
        Property::Short(x) => x as f64,
        Property::UShort(x) => x as f64,
        Property::Int(x) => x as f64,
        Property::UInt(x) => x as f64,
        Property::Float(x) => x as f64,
        Property::Double(x) => x,
        _ => return None,
    })
}

/// An integer list property as i64s, or `None` for anything else.
fn index_list(p: &Property) -> Option<Vec<i64>> {
    Some(match p {
        Property::ListChar(v) => v.iter().map(|&x| x as i64).collect(),
        Property::ListUChar(v) => v.iter().map(|&x| x as i64).collect(),
        Property::ListShort(v) => v.iter().map(|&x| x as i64).collect(),
        Property::ListUShort(v) => v.iter().map(|&x| x as i64).collect(),
        Property::ListInt(v) => v.iter().map(|&x| x as i64).collect(),
        Property::ListUInt(v) => v.iter().map(|&x| x as i64).collect(),
        _ => return None,
    })
}

fn is_int(t: &ScalarType) -> bool {
    !matches!(t, ScalarType::Float | ScalarType::Double)
}

/// Checks that property `name` of `el`, if present, is a scalar.
fn check_scalar(file: &Path, el: &ElementDef, name: &str) -> Result<bool, MeshError> {
    match el.properties.get(name) {
        None => Ok(false),
        Some(p) => match &p.data_type {
            PropertyType::Scalar(_) => Ok(true),
            t => Err(MeshError::UnsupportedType {
                file: file.to_path_buf(),
                element: el.name.clone(),
                property: name.to_string(),
                ty: format!("{t:?}"),
            }),
        },
    }
}

fn read_error(file: &Path, e: std::io::Error) -> MeshError {
    let detail = e.to_string();
    let lower = detail.to_ascii_lowercase();
    if e.kind() == std::io::ErrorKind::UnexpectedEof
        || lower.contains("eof")
        || lower.contains("end of file")
        || lower.contains("unexpected end")
        || lower.contains("missing")
    {
        MeshError::Truncated {
            file: file.to_path_buf(),
            detail,
        }
    } else {
        MeshError::Malformed {
            file: file.to_path_buf(),
            format: "PLY",
            detail,
        }
    }
}

/// Reads the PLY file at `path` as one mesh with `material`.
pub fn load_ply(path: &Path, material: u32) -> Result<Loaded, MeshError> {
    let file = std::fs::File::open(path).map_err(|source| MeshError::Io {
        file: path.to_path_buf(),
        source,
    })?;
    let mut reader = std::io::BufReader::new(file);
    let ply = Parser::<DefaultElement>::new()
        .read_ply(&mut reader)
        .map_err(|e| read_error(path, std::io::Error::from(e)))?;
    let missing = |what: &str| MeshError::Missing {
        file: path.to_path_buf(),
        what: what.to_string(),
    };

    let vdef = ply
        .header
        .elements
        .get("vertex")
        .ok_or_else(|| missing("element 'vertex'"))?;
    for c in ["x", "y", "z"] {
        if !check_scalar(path, vdef, c)? {
            return Err(missing(&format!("vertex property '{c}'")));
        }
    }
    let has_normals = ["nx", "ny", "nz"]
        .iter()
        .map(|c| check_scalar(path, vdef, c))
        .collect::<Result<Vec<_>, _>>()?
        .into_iter()
        .all(|b| b);
    let mut uv_names = None;
    for (u, v) in [("u", "v"), ("s", "t"), ("texture_u", "texture_v")] {
        if check_scalar(path, vdef, u)? && check_scalar(path, vdef, v)? {
            uv_names = Some((u, v));
            break;
        }
    }

    let empty = Vec::new();
    let verts = ply.payload.get("vertex").unwrap_or(&empty);
    if verts.len() != vdef.count {
        return Err(MeshError::Truncated {
            file: path.to_path_buf(),
            detail: format!("{} of {} vertices", verts.len(), vdef.count),
        });
    }
    let mut positions = Vec::with_capacity(verts.len());
    let mut normals = Vec::new();
    let mut uvs = Vec::new();
    let get = |el: &DefaultElement, name: &str| el.get(name).and_then(scalar).unwrap_or(0.0);
    for (i, el) in verts.iter().enumerate() {
        let p = Vec3::new(
            get(el, "x") as f32,
            get(el, "y") as f32,
            get(el, "z") as f32,
        );
        if !p.is_finite() {
            return Err(MeshError::NanCoordinate {
                file: path.to_path_buf(),
                element: "vertex".into(),
                item: i,
            });
        }
        positions.push(p);
        if has_normals {
            let n = Vec3::new(
                get(el, "nx") as f32,
                get(el, "ny") as f32,
                get(el, "nz") as f32,
            );
            normals.push(n.normalize_or_zero());
        }
        if let Some((u, v)) = uv_names {
            uvs.push([get(el, u) as f32, get(el, v) as f32]);
        }
    }

    let mut sink = FaceSink::new(&positions);
    if let Some(fdef) = ply.header.elements.get("face") {
        let key = ["vertex_indices", "vertex_index"]
            .into_iter()
            .find(|k| fdef.properties.contains_key(*k))
            .ok_or_else(|| missing("face property 'vertex_indices'"))?;
        match &fdef.properties[key].data_type {
            PropertyType::List(_, item) if is_int(item) => {}
            t => {
                return Err(MeshError::UnsupportedType {
                    file: path.to_path_buf(),
                    element: "face".into(),
                    property: key.into(),
                    ty: format!("{t:?}"),
                })
            }
        }
        let faces = ply.payload.get("face").unwrap_or(&empty);
        if faces.len() != fdef.count {
            return Err(MeshError::Truncated {
                file: path.to_path_buf(),
                detail: format!("{} of {} faces", faces.len(), fdef.count),
            });
        }
        let mut poly = Vec::new();
        for (i, el) in faces.iter().enumerate() {
            let list = el.get(key).and_then(index_list).unwrap_or_default();
            if list.len() < 3 {
                return Err(MeshError::ShortFace {
                    file: path.to_path_buf(),
                    element: "face".into(),
                    item: i,
                    count: list.len(),
                });
            }
            poly.clear();
            for &ix in &list {
                if ix < 0 || ix as usize >= positions.len() {
                    return Err(MeshError::IndexOutOfRange {
                        file: path.to_path_buf(),
                        element: "face".into(),
                        item: i,
                        index: ix,
                        count: positions.len(),
                    });
                }
                poly.push(ix as u32);
            }
            sink.polygon(&poly);
        }
    }
    let degenerate = sink.degenerate;
    let indices = sink.indices;
    let source_face = sink.source_face;
    Ok(Loaded {
        meshes: vec![LoadedMesh {
            mesh: TriangleMesh {
                positions,
                indices,
                normals,
                material,
            },
            uvs,
            source_face,
        }],
        degenerate,
    })
}
