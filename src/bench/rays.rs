//! Ray-casting benchmark files (see `shared/bench/README.md`): raw little-endian records,
//! no header. Rays: `[ox, oy, oz, dx, dy, dz]` f32, 24 bytes; traced with t_min = 0,
//! t_max = +inf. Hits: `u32` primitive index (`u32::MAX` = miss) then `f32` t, 8 bytes.

use crate::geometry::Ray;
use glam::Vec3;
use std::path::Path;

/// A reference hit: primitive index and distance, or `None` for a miss.
pub type RefHit = Option<(u32, f32)>;

fn f32_at(b: &[u8], i: usize) -> f32 {
    f32::from_le_bytes([b[i], b[i + 1], b[i + 2], b[i + 3]])
}

fn read(path: &Path, record: usize) -> Result<Vec<u8>, String> {
    let bytes = std::fs::read(path).map_err(|e| format!("{}: {e}", path.display()))?;
    if bytes.len() % record != 0 {
        return Err(format!(
            "{}: {} bytes is not a whole number of {record}-byte records",
            path.display(),
            bytes.len()
        ));
    }
    Ok(bytes)
}

/// Reads a `.rays` file.
pub fn read_rays(path: &Path) -> Result<Vec<Ray>, String> {
    let b = read(path, 24)?;
    Ok(b.chunks_exact(24)
        .map(|r| {
            let o = Vec3::new(f32_at(r, 0), f32_at(r, 4), f32_at(r, 8));
            let d = Vec3::new(f32_at(r, 12), f32_at(r, 16), f32_at(r, 20));
            Ray::new(o, d)
        })
        .collect())
}

/// Reads a `.hits` file.
pub fn read_hits(path: &Path) -> Result<Vec<RefHit>, String> {
    let b = read(path, 8)?;
    Ok(b.chunks_exact(8)
        .map(|h| {
            let id = u32::from_le_bytes([h[0], h[1], h[2], h[3]]);
            (id != u32::MAX).then(|| (id, f32_at(h, 4)))
        })
        .collect())
}

/// Whether two closest hits disagree: a hit against a miss always; two different primitives
/// only where their distances differ by more than 1e-4 relative (else it is a tie, e.g. a
/// ray through a shared edge).
pub fn closest_mismatch(a: RefHit, b: RefHit) -> bool {
    match (a, b) {
        (None, None) => false,
        (Some((ia, ta)), Some((ib, tb))) => {
            ia != ib && (ta - tb).abs() > 1e-4 * ta.abs().max(tb.abs())
        }
        _ => true,
    }
}

/// Morton (Z-order) code of a point quantised to 10 bits an axis inside [lo, hi].
pub fn morton3(p: Vec3, lo: Vec3, hi: Vec3) -> u32 {
    let spread = |x: u32| {
        let mut x = x & 0x3ff;
        x = (x | (x << 16)) & 0x030000ff;
        x = (x | (x << 8)) & 0x0300f00f;
        x = (x | (x << 4)) & 0x030c30c3;
        x = (x | (x << 2)) & 0x09249249;
        x
    };
    let q = ((p - lo) / (hi - lo).max(Vec3::splat(1e-30)) * 1023.0)
        .clamp(Vec3::ZERO, Vec3::splat(1023.0));
    spread(q.x as u32) | spread(q.y as u32) << 1 | spread(q.z as u32) << 2
}

/// The permutation that sorts rays by the Morton code of their origin (ties in file order),
/// as a renderer might sort a wavefront of secondary rays.
pub fn morton_order(rays: &[Ray]) -> Vec<u32> {
    let (lo, hi) = rays.iter().fold(
        (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY)),
        |(l, h), r| (l.min(r.origin), h.max(r.origin)),
    );
    let mut keys: Vec<(u32, u32)> = rays
        .iter()
        .enumerate()
        .map(|(i, r)| (morton3(r.origin, lo, hi), i as u32))
        .collect();
    keys.sort_unstable();
    keys.into_iter().map(|(_, i)| i).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mismatch_rules() {
        assert!(!closest_mismatch(None, None));
        assert!(closest_mismatch(Some((1, 1.0)), None));
        assert!(!closest_mismatch(Some((1, 1.0)), Some((2, 1.00005))));
        assert!(closest_mismatch(Some((1, 1.0)), Some((2, 1.001))));
        assert!(!closest_mismatch(Some((1, 1.0)), Some((1, 1.5))));
    }

    #[test]
    fn morton_interleaves() {
        let lo = Vec3::ZERO;
        let hi = Vec3::splat(1023.0);
        assert_eq!(morton3(Vec3::new(1.0, 0.0, 0.0), lo, hi), 1);
        assert_eq!(morton3(Vec3::new(0.0, 1.0, 0.0), lo, hi), 2);
        assert_eq!(morton3(Vec3::new(0.0, 0.0, 1.0), lo, hi), 4);
        assert_eq!(morton3(Vec3::new(3.0, 0.0, 0.0), lo, hi), 9);
    }
}
