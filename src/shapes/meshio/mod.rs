//! Mesh files: PLY ([`ply`], through the crate `ply-rs-bw`), Wavefront OBJ ([`obj`],
//! through `tobj`) and Mitsuba's `.serialized` ([`serialized`], decompressed through
//! `flate2`), read into [`TriangleMesh`]es.
//!
//! Polygons are fan-triangulated. Degenerate triangles (zero area) are skipped, since no
//! ray can hit them, and counted so that the caller can warn. Bad input is an error naming
//! the file and the element, never a panic.

pub mod obj;
pub mod ply;
pub mod serialized;

use crate::shapes::{Triangle, TriangleMesh};
use glam::{Vec2, Vec3};
use std::path::{Path, PathBuf};

/// What can be wrong with a mesh file.
#[derive(Debug, thiserror::Error)]
pub enum MeshError {
    #[error("{file}: cannot read: {source}")]
    Io {
        file: PathBuf,
        source: std::io::Error,
    },
    #[error("{file}: truncated: {detail}")]
    Truncated { file: PathBuf, detail: String },
    #[error("{file}: not a valid {format} file: {detail}")]
    Malformed {
        file: PathBuf,
        format: &'static str,
        detail: String,
    },
    #[error("{file}: {element} {item}: vertex index {index} out of range (the file has {count} vertices)")]
    IndexOutOfRange {
        file: PathBuf,
        element: String,
        item: usize,
        index: i64,
        count: usize,
    },
    #[error("{file}: {element} {item}: coordinate is NaN or infinite")]
    NanCoordinate {
        file: PathBuf,
        element: String,
        item: usize,
    },
    #[error("{file}: {element} {item} has {count} vertices, fewer than 3")]
    ShortFace {
        file: PathBuf,
        element: String,
        item: usize,
        count: usize,
    },
    #[error("{file}: element '{element}' property '{property}': unsupported type ({ty})")]
    UnsupportedType {
        file: PathBuf,
        element: String,
        property: String,
        ty: String,
    },
    #[error("{file}: missing {what}")]
    Missing { file: PathBuf, what: String },
    #[error("{file}: unknown mesh format (expected .ply, .obj or .serialized)")]
    UnknownFormat { file: PathBuf },
    /// An error at a line and column of a text mesh file, with the line quoted.
    #[error("{0}")]
    Located(Box<crate::params::Diagnostic>),
}

/// The whole mesh file at `path`, read within the limits of
/// [`read_bounded`](crate::params::limits::read_bounded) for mesh files.
pub(crate) fn read_mesh_file(path: &Path) -> Result<Vec<u8>, MeshError> {
    use crate::params::limits::{read_bounded, MAX_MESH_FILE_BYTES};
    read_bounded(path, MAX_MESH_FILE_BYTES).map_err(|source| MeshError::Io {
        file: path.to_path_buf(),
        source,
    })
}

/// One mesh read from a file (with its texture coordinates where the file has them).
#[derive(Clone, Debug, PartialEq)]
pub struct LoadedMesh {
    pub mesh: TriangleMesh,
    /// For each triangle, the index of the file's face (polygon) it comes from: the
    /// primitive numbering of the file, which skipped degenerate triangles and fans shift.
    pub source_face: Vec<u32>,
}

/// The meshes of a file, how many degenerate triangles were skipped, and warnings about
/// the file.
#[derive(Clone, Debug, PartialEq)]
pub struct Loaded {
    pub meshes: Vec<LoadedMesh>,
    pub degenerate: usize,
    pub warnings: Vec<String>,
}

impl LoadedMesh {
    /// The mesh of the triangles `indices` (from the file's faces `source_face`) over
    /// `positions`, with `normals` and `uvs` (each per vertex, or empty).
    pub(crate) fn new(
        positions: Vec<Vec3>,
        indices: Vec<[u32; 3]>,
        normals: Vec<Vec3>,
        uvs: Vec<Vec2>,
        material: u32,
        source_face: Vec<u32>,
    ) -> Self {
        LoadedMesh {
            mesh: TriangleMesh {
                positions,
                indices,
                normals,
                uvs,
                material,
                ..TriangleMesh::default()
            },
            source_face,
        }
    }
}

impl Loaded {
    /// A file of one mesh: the faces a [`FaceSink`] kept (`faces`, from [`FaceSink::finish`])
    /// over `positions`, with `normals` and `uvs` (each per vertex, or empty).
    pub(crate) fn one_mesh(
        positions: Vec<Vec3>,
        normals: Vec<Vec3>,
        uvs: Vec<Vec2>,
        material: u32,
        faces: Faces,
    ) -> Self {
        Loaded {
            meshes: vec![LoadedMesh::new(
                positions,
                faces.indices,
                normals,
                uvs,
                material,
                faces.source_face,
            )],
            degenerate: faces.degenerate,
            warnings: Vec::new(),
        }
    }

    /// Total triangles kept.
    pub fn triangles(&self) -> usize {
        self.meshes.iter().map(|m| m.mesh.len()).sum()
    }
}

/// The extension of `path`, lower case.
fn extension(path: &Path) -> Option<String> {
    path.extension()
        .and_then(|e| e.to_str())
        .map(|e| e.to_ascii_lowercase())
}

/// Whether `path` is read as an OBJ file.
pub fn is_obj(path: &Path) -> bool {
    extension(path).as_deref() == Some("obj")
}

/// Reads a .ply, .obj or .serialized file (by extension, case-insensitive; of a .serialized
/// file its first mesh); every mesh gets `material`.
pub fn load_mesh(path: &Path, material: u32) -> Result<Loaded, MeshError> {
    match extension(path).as_deref() {
        Some("ply") => ply::load_ply(path, material),
        Some("obj") => obj::load_obj(path, material),
        Some("serialized") => serialized::load_serialized(path, 0, material),
        _ => Err(MeshError::UnknownFormat {
            file: path.to_path_buf(),
        }),
    }
}

/// The triangles a [`FaceSink`] kept, apart from the positions it borrowed.
pub(crate) struct Faces {
    pub indices: Vec<[u32; 3]>,
    pub source_face: Vec<u32>,
    pub degenerate: usize,
}

/// Collects fan-triangulated faces, skipping and counting degenerate triangles.
pub(crate) struct FaceSink<'a> {
    pub positions: &'a [Vec3],
    pub indices: Vec<[u32; 3]>,
    pub source_face: Vec<u32>,
    pub degenerate: usize,
    faces: u32,
}

impl<'a> FaceSink<'a> {
    pub fn new(positions: &'a [Vec3]) -> Self {
        FaceSink {
            positions,
            indices: Vec::new(),
            source_face: Vec::new(),
            degenerate: 0,
            faces: 0,
        }
    }

    /// Adds the fan (p0, p_i, p_{i+1}) of a polygon whose indices are already checked.
    pub fn polygon(&mut self, poly: &[u32]) {
        for i in 1..poly.len().saturating_sub(1) {
            let tri = [poly[0], poly[i], poly[i + 1]];
            let t = Triangle::new(
                self.positions[tri[0] as usize],
                self.positions[tri[1] as usize],
                self.positions[tri[2] as usize],
            );
            if t.is_degenerate() {
                self.degenerate += 1;
            } else {
                self.indices.push(tri);
                self.source_face.push(self.faces);
            }
        }
        self.faces += 1;
    }

    /// The triangles kept, and how many were degenerate.
    pub fn finish(self) -> Faces {
        Faces {
            indices: self.indices,
            source_face: self.source_face,
            degenerate: self.degenerate,
        }
    }
}
