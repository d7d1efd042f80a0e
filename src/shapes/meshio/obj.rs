//! Wavefront OBJ meshes, read with `tobj`: `v`, `vt`, `vn` and polygonal `f` lines (fan
//! triangulated); every object and group becomes a mesh of its own.
//!
//! Before `tobj` parses the file we scan it ourselves (`scan`), so that what `tobj` would
//! accept silently or misread is an error naming the line and column, with the line quoted:
//! a face with fewer than three vertices, an index of a position, texture coordinate or
//! normal that does not exist, a number that is not one (or is NaN or infinite), a vertex
//! line with too few or too many numbers, a zero normal, bytes that are not UTF-8.

use super::{FaceSink, Loaded, LoadedMesh, MeshError};
use crate::params::Diagnostic;
use glam::{Vec2, Vec3};
use std::path::Path;

/// The error at the bytes `span` of `text`, the file `path`.
fn located(path: &Path, text: &str, span: std::ops::Range<usize>, message: String) -> MeshError {
    MeshError::Located(Box::new(Diagnostic::at(path, text, span, message)))
}

/// The words of `line` (which starts at byte `start` of the file) with their byte ranges.
fn words(line: &str, start: usize) -> impl Iterator<Item = (&str, std::ops::Range<usize>)> {
    line.split_ascii_whitespace().map(move |w| {
        let at = w.as_ptr() as usize - line.as_ptr() as usize + start;
        (w, at..at + w.len())
    })
}

/// Checks every line `tobj` reads: `v` (3 numbers, a 4th weight or 3 more for a colour),
/// `vt` (1 to 3), `vn` (3), all finite; `f` with at least 3 references whose position,
/// texture and normal indices (1-based, or negative = counted back from the last one
/// defined) exist at that point of the file.
fn scan(path: &Path, text: &str) -> Result<(), MeshError> {
    // how many positions, texture coordinates and normals are defined so far
    let mut defined = [0i64; 3];
    let mut faces = 0usize;
    let mut start = 0;
    for line in text.split_inclusive('\n') {
        let line_start = start;
        start += line.len();
        let mut ws = words(line, line_start);
        let Some((keyword, kspan)) = ws.next() else {
            continue;
        };
        let (kind, counts): (usize, &[usize]) = match keyword {
            "v" => (0, &[3, 4, 6]),
            // `tobj` reads two or three (`vt u` alone makes it fail without a line)
            "vt" => (1, &[2, 3]),
            "vn" => (2, &[3]),
            "f" => {
                faces += 1;
                let refs: Vec<_> = ws.collect();
                if refs.len() < 3 {
                    return Err(located(
                        path,
                        text,
                        kspan,
                        format!("a face needs at least 3 vertices, not {}", refs.len()),
                    ));
                }
                for (r, span) in refs {
                    if r.split('/').count() > 3 {
                        return Err(located(
                            path,
                            text,
                            span,
                            format!("`{r}` has more than three indices (position/texture/normal)"),
                        ));
                    }
                    let mut at = span.start;
                    for (slot, part) in r.split('/').enumerate() {
                        let part_span = at..at + part.len();
                        at += part.len() + 1;
                        // `1//3`: no texture coordinate; a position is required
                        if part.is_empty() && slot > 0 {
                            continue;
                        }
                        let names = ["position", "texture coordinate", "normal"];
                        let Ok(ix) = part.parse::<i64>() else {
                            return Err(located(
                                path,
                                text,
                                part_span,
                                format!("`{part}` is not a {} index", names[slot]),
                            ));
                        };
                        let n = defined[slot];
                        let zero_based = if ix < 0 { n + ix } else { ix - 1 };
                        if ix == 0 || zero_based < 0 || zero_based >= n {
                            return Err(located(
                                path,
                                text,
                                part_span,
                                format!(
                                "{} index {ix} does not exist: {n} {}s are defined above this line",
                                names[slot], names[slot]
                            ),
                            ));
                        }
                    }
                }
                continue;
            }
            _ => continue,
        };
        let mut count = 0;
        let mut nonzero = false;
        for (w, span) in ws {
            match w.parse::<f32>() {
                Ok(x) if x.is_finite() => {
                    count += 1;
                    nonzero |= x != 0.0;
                }
                Ok(_) => {
                    return Err(located(
                        path,
                        text,
                        span,
                        format!("`{w}` is not a finite number"),
                    ))
                }
                // a comment may follow the numbers
                Err(_) if w.starts_with('#') => break,
                Err(_) => return Err(located(path, text, span, format!("`{w}` is not a number"))),
            }
        }
        if !counts.contains(&count) {
            let expected = match kind {
                0 => "3 numbers (x y z), 4 (x y z w) or 6 (x y z r g b)",
                1 => "2 or 3 numbers (u v, or u v w)",
                _ => "3 numbers (x y z)",
            };
            return Err(located(
                path,
                text,
                kspan.start..line_start + line.trim_end().len(),
                format!("`{keyword}` needs {expected}, not {count}"),
            ));
        }
        // a zero normal has no direction: normalised it is NaN or zero, and shades nothing
        if kind == 2 && !nonzero {
            return Err(located(
                path,
                text,
                kspan.start..line_start + line.trim_end().len(),
                "a normal must not be the zero vector".to_owned(),
            ));
        }
        defined[kind] += 1;
    }
    // a file of no faces draws nothing: it is most likely no OBJ file at all (a PLY file
    // given to the `obj` plugin read as nothing and rendered as an empty scene)
    if faces == 0 {
        let first = words(text, 0).next().map_or(0..0, |(_, span)| span);
        let why = if text.starts_with("ply") {
            "this is a PLY file, not an OBJ file (the `ply` shape reads it)".to_owned()
        } else {
            "no faces: an OBJ mesh lists its polygons on `f` lines".to_owned()
        };
        return Err(located(path, text, first, why));
    }
    Ok(())
}

/// Reads the OBJ file at `path`: one mesh per object or group, all with `material`.
pub fn load_obj(path: &Path, material: u32) -> Result<Loaded, MeshError> {
    let bytes = super::read_mesh_file(path)?;
    let text = String::from_utf8_lossy(&bytes);
    // `tobj` reads lines of UTF-8 and fails on others without saying where
    if let Err(e) = std::str::from_utf8(&bytes) {
        let at = e.valid_up_to();
        return Err(located(
            path,
            &text,
            at..at + 1,
            "invalid UTF-8: an OBJ file is UTF-8 text".to_owned(),
        ));
    }
    scan(path, &text)?;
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
