//! Mitsuba's `.serialized` meshes (the `serialized` shape plugin; the format as Mitsuba 3.9.1
//! reads it, src/shapes/serialized.cpp), decompressed with the crate `flate2`.
//!
//! All numbers are little endian. A file is one or more meshes one after the other, each
//! * a header of two `u16`: the magic number 0x041C and the version, 3 or 4;
//! * then a zlib stream holding: a `u32` of flags (0x1 normals, 0x2 texture coordinates,
//!   0x8 vertex colours, 0x10 face normals, 0x1000 single, 0x2000 double precision); in
//!   version 4 the mesh's name, a NUL-terminated string; the vertex and triangle counts, two
//!   `u64`; the positions (3 numbers a vertex, `f32`, or `f64` if 0x2000), the normals, the
//!   texture coordinates (2 a vertex) and the colours where the flags say so; the triangles,
//!   three `u32` vertex indices each;
//!
//! and at the very end of the file a table of where each mesh starts: one offset a mesh
//! (`u64` in version 4, `u32` in version 3) and the number of meshes (`u32`). `shape_index`
//! picks a mesh by it.
//!
//! Mitsuba 3.9.1 reads the colours past, keeps the file's texture coordinates as they are (no
//! v flip), and ignores the face-normals flag of these versions (only the scene's
//! `face_normals` counts), as this reader does.
//!
//! The file is untrusted: every count is checked against what the file can hold before
//! anything is allocated (a zlib stream expands its input at most 1032 times), and the
//! arrays are read as the decompressed data arrives, so a lying header gives an error,
//! never a panic or a huge allocation.

use super::{FaceSink, Loaded, MeshError};
use flate2::read::ZlibDecoder;
use glam::{Vec2, Vec3};
use std::io::Read;
use std::path::Path;

/// The magic number that opens every mesh of a `.serialized` file.
pub const MAGIC: u16 = 0x041C;

const HAS_NORMALS: u32 = 0x0001;
const HAS_TEXCOORDS: u32 = 0x0002;
const HAS_COLORS: u32 = 0x0008;
const DOUBLE_PRECISION: u32 = 0x2000;

/// The largest factor by which DEFLATE expands its input (a run of one byte compresses to
/// about 1/1032 of its length: 258 bytes per 2-bit code, J.-l. Gailly and M. Adler, zlib
/// technical details).
const MAX_EXPANSION: u64 = 1032;

/// Reads mesh `shape_index` (0: the first) of the `.serialized` file at `path`, with
/// `material`.
pub fn load_serialized(path: &Path, shape_index: u32, material: u32) -> Result<Loaded, MeshError> {
    let bytes = super::read_mesh_file(path)?;
    parse(path, &bytes, shape_index, material)
}

/// A malformed-file error about `path`.
fn malformed(path: &Path, detail: impl Into<String>) -> MeshError {
    MeshError::Malformed {
        file: path.to_path_buf(),
        format: "serialized",
        detail: detail.into(),
    }
}

fn truncated(path: &Path, detail: impl Into<String>) -> MeshError {
    MeshError::Truncated {
        file: path.to_path_buf(),
        detail: detail.into(),
    }
}

/// Little-endian numbers of the file's bytes at `at`, or None past its end.
fn u16_at(b: &[u8], at: usize) -> Option<u16> {
    Some(u16::from_le_bytes(
        b.get(at..at.checked_add(2)?)?.try_into().ok()?,
    ))
}
fn u32_at(b: &[u8], at: usize) -> Option<u32> {
    Some(u32::from_le_bytes(
        b.get(at..at.checked_add(4)?)?.try_into().ok()?,
    ))
}
fn u64_at(b: &[u8], at: usize) -> Option<u64> {
    Some(u64::from_le_bytes(
        b.get(at..at.checked_add(8)?)?.try_into().ok()?,
    ))
}

/// The mesh `shape_index` of the file `bytes` (named `path` in errors).
pub fn parse(
    path: &Path,
    bytes: &[u8],
    shape_index: u32,
    material: u32,
) -> Result<Loaded, MeshError> {
    let header = |at: usize| -> Result<u16, MeshError> {
        let magic = u16_at(bytes, at).ok_or_else(|| truncated(path, "no header"))?;
        if magic != MAGIC {
            return Err(malformed(
                path,
                format!("bad magic number {magic:#06x} at byte {at} (expected {MAGIC:#06x})"),
            ));
        }
        let version = u16_at(bytes, at + 2).ok_or_else(|| truncated(path, "no version"))?;
        if version != 3 && version != 4 {
            return Err(malformed(
                path,
                format!("unsupported version {version} (Mitsuba 3.9.1 reads 3 and 4)"),
            ));
        }
        Ok(version)
    };
    let version = header(0)?;
    let start = if shape_index == 0 {
        0
    } else {
        sub_mesh_offset(path, bytes, version, shape_index)?
    };
    if start != 0 && header(start)? != version {
        return Err(malformed(
            path,
            format!("mesh {shape_index} has a different version from the file's"),
        ));
    }
    let compressed = &bytes[start + 4..];
    let mut z = Stream {
        path,
        inner: ZlibDecoder::new(compressed),
        compressed_len: compressed.len() as u64,
        // what the rest of the file can decompress to, at most
        budget: (compressed.len() as u64).saturating_mul(MAX_EXPANSION),
    };
    let flags = z.u32()?;
    if version == 4 {
        // the mesh's name: read past
        let mut len = 0usize;
        while z.bytes(1, "the mesh's name")?[0] != 0 {
            len += 1;
            if len > 1 << 16 {
                return Err(malformed(path, "the mesh's name does not end"));
            }
        }
    }
    let vertices = z.u64()?;
    let triangles = z.u64()?;
    let real = if flags & DOUBLE_PRECISION != 0 { 8 } else { 4 };
    let per_vertex = 3
        + if flags & HAS_NORMALS != 0 { 3 } else { 0 }
        + if flags & HAS_TEXCOORDS != 0 { 2 } else { 0 }
        + if flags & HAS_COLORS != 0 { 3 } else { 0 };
    let needed = vertices
        .checked_mul(per_vertex * real)
        .and_then(|v| triangles.checked_mul(12).and_then(|t| v.checked_add(t)));
    match needed {
        Some(n) if n <= z.budget => {}
        _ => {
            return Err(malformed(
                path,
                format!(
                "{vertices} vertices and {triangles} triangles cannot fit in a file of {} bytes",
                bytes.len()
            ),
            ))
        }
    }
    if vertices > u32::MAX as u64 {
        return Err(malformed(
            path,
            format!("{vertices} vertices: more than 32-bit indices can name"),
        ));
    }
    // the counts fit the file, so they fit in memory
    let (nv, nt) = (vertices as usize, triangles as usize);
    let positions: Vec<Vec3> = z.vectors(nv, real, "positions")?;
    if let Some(i) = positions.iter().position(|p| !p.is_finite()) {
        return Err(MeshError::NanCoordinate {
            file: path.to_path_buf(),
            element: "vertex".into(),
            item: i,
        });
    }
    let normals = if flags & HAS_NORMALS != 0 {
        let n: Vec<Vec3> = z.vectors(nv, real, "normals")?;
        n.into_iter().map(|n| n.normalize_or_zero()).collect()
    } else {
        Vec::new()
    };
    let uvs = if flags & HAS_TEXCOORDS != 0 {
        let raw = z.reals(nv * 2, real, "texture coordinates")?;
        raw.chunks_exact(2).map(|t| Vec2::new(t[0], t[1])).collect()
    } else {
        Vec::new()
    };
    if flags & HAS_COLORS != 0 {
        z.reals(nv * 3, real, "vertex colours")?;
    }
    let raw = z.bytes(nt * 12, "triangles")?;
    let mut sink = FaceSink::new(&positions);
    for (t, tri) in raw.chunks_exact(12).enumerate() {
        let tri: [u32; 3] =
            std::array::from_fn(|k| u32::from_le_bytes(tri[4 * k..4 * k + 4].try_into().unwrap()));
        if let Some(&bad) = tri.iter().find(|&&i| i as usize >= nv) {
            return Err(MeshError::IndexOutOfRange {
                file: path.to_path_buf(),
                element: "triangle".into(),
                item: t,
                index: bad as i64,
                count: nv,
            });
        }
        sink.polygon(&tri);
    }
    let faces = sink.finish();
    Ok(Loaded::one_mesh(positions, normals, uvs, material, faces))
}

/// Where mesh `index` (> 0) starts, by the table at the end of the file.
fn sub_mesh_offset(path: &Path, b: &[u8], version: u16, index: u32) -> Result<usize, MeshError> {
    let no_table = || truncated(path, "no table of meshes at the end of the file");
    let count_at = b.len().checked_sub(4).ok_or_else(no_table)?;
    let count = u32_at(b, count_at).ok_or_else(no_table)?;
    if index >= count {
        return Err(malformed(
            path,
            format!(
                "shape_index {index} is out of range: the file has {count} meshes (0 to {})",
                count.saturating_sub(1)
            ),
        ));
    }
    let width = if version == 4 { 8 } else { 4 };
    let table = (count as usize)
        .checked_mul(width)
        .and_then(|t| count_at.checked_sub(t))
        .ok_or_else(|| malformed(path, format!("a table of {count} meshes does not fit")))?;
    let entry = table + index as usize * width;
    let offset = if version == 4 {
        u64_at(b, entry)
    } else {
        u32_at(b, entry).map(u64::from)
    }
    .ok_or_else(no_table)?;
    if offset.saturating_add(4) > table as u64 {
        return Err(malformed(
            path,
            format!("mesh {index} starts at byte {offset}, past the meshes' data"),
        ));
    }
    Ok(offset as usize)
}

/// The decompressed stream of one mesh, read with a bound on what it may still hold.
struct Stream<'a> {
    path: &'a Path,
    inner: ZlibDecoder<&'a [u8]>,
    /// The length of the compressed data (the rest of the file).
    compressed_len: u64,
    budget: u64,
}

impl Stream<'_> {
    /// The next `n` bytes (`what`, for the error if the stream ends first or is corrupt). The
    /// buffer grows with the data that actually arrives, not with `n`.
    fn bytes(&mut self, n: usize, what: &str) -> Result<Vec<u8>, MeshError> {
        let mut out = Vec::new();
        let got = match (&mut self.inner).take(n as u64).read_to_end(&mut out) {
            Ok(got) => got,
            // the compressed data ran out: a truncated file
            Err(_) if self.inner.total_in() >= self.compressed_len => out.len(),
            Err(e) => {
                return Err(malformed(
                    self.path,
                    format!("corrupt compressed data in {what}: {e}"),
                ))
            }
        };
        if got < n {
            return Err(truncated(
                self.path,
                format!("{what}: {got} of {n} bytes (the compressed stream ends early)"),
            ));
        }
        self.budget = self.budget.saturating_sub(n as u64);
        Ok(out)
    }

    fn u32(&mut self) -> Result<u32, MeshError> {
        let b = self.bytes(4, "the header")?;
        Ok(u32::from_le_bytes(b.try_into().unwrap()))
    }

    fn u64(&mut self) -> Result<u64, MeshError> {
        let b = self.bytes(8, "the header")?;
        Ok(u64::from_le_bytes(b.try_into().unwrap()))
    }

    /// `n` numbers of `real` bytes each (4: f32, 8: f64), as f32.
    fn reals(&mut self, n: usize, real: u64, what: &str) -> Result<Vec<f32>, MeshError> {
        let b = self.bytes(n * real as usize, what)?;
        Ok(if real == 8 {
            b.chunks_exact(8)
                .map(|c| f64::from_le_bytes(c.try_into().unwrap()) as f32)
                .collect()
        } else {
            b.chunks_exact(4)
                .map(|c| f32::from_le_bytes(c.try_into().unwrap()))
                .collect()
        })
    }

    /// `n` vectors of three numbers.
    fn vectors(&mut self, n: usize, real: u64, what: &str) -> Result<Vec<Vec3>, MeshError> {
        let r = self.reals(n * 3, real, what)?;
        Ok(r.chunks_exact(3)
            .map(|c| Vec3::new(c[0], c[1], c[2]))
            .collect())
    }
}
