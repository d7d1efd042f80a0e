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

/// Why a result differs from the reference's, decided by intersecting the ray with both
/// named triangles again in f64 (far more exact than either f32 test).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Mismatch {
    /// Both triangles are hit, at f64 distances within 1e-4 relative: a ray through a
    /// shared edge or vertex, where the f32 distances differ by more only because they are
    /// tiny (hits right at the origin).
    Tie,
    /// The reference is wrong in f64: our hit is a true hit, closer than the reference's or
    /// where the reference has none (Embree's default test is not watertight), or the
    /// reference names a hit that does not exist where we find none.
    ReferenceWrong,
    /// The reference's hit is a true hit, but within the rounding error of the ray origin,
    /// where our test rejects hits on purpose (pbrt-v4's conservative t, section 6.8.7).
    NearOrigin,
    /// None of the above.
    Unexplained,
}

/// The distance at which `ray` meets the triangle (a, b, c), in f64 (Möller and Trumbore
/// without any epsilon: the point must be inside or on the border), for t > 0.
pub fn triangle_t_f64(ray: &Ray, [a, b, c]: [Vec3; 3]) -> Option<f64> {
    let v = |p: Vec3| glam::DVec3::new(p.x as f64, p.y as f64, p.z as f64);
    let (o, d, a, b, c) = (v(ray.origin), v(ray.dir), v(a), v(b), v(c));
    let (e1, e2) = (b - a, c - a);
    let p = d.cross(e2);
    let det = e1.dot(p);
    if det == 0.0 {
        return None;
    }
    let s = o - a;
    let u = s.dot(p) / det;
    let q = s.cross(e1);
    let w = d.dot(q) / det;
    let t = e2.dot(q) / det;
    (u >= 0.0 && w >= 0.0 && u + w <= 1.0 && t > 0.0).then_some(t)
}

/// Classifies a mismatch between our closest hit and the reference's, given the vertices of
/// a primitive by its reference index.
pub fn classify(
    ray: &Ray,
    ours: RefHit,
    reference: RefHit,
    triangle: impl Fn(u32) -> Option<[Vec3; 3]>,
) -> Mismatch {
    let t64 = |h: RefHit| {
        h.and_then(|(id, _)| triangle(id))
            .and_then(|t| triangle_t_f64(ray, t))
    };
    let (to, tr) = (t64(ours), t64(reference));
    match (to, tr) {
        (Some(a), Some(b)) if (a - b).abs() <= 1e-4 * a.max(b) => Mismatch::Tie,
        (Some(a), r) if r.is_none_or(|b| a < b) => Mismatch::ReferenceWrong,
        (None, None) if ours.is_none() && reference.is_some() => Mismatch::ReferenceWrong,
        (o, Some(b)) if o.is_none_or(|a| a > b) => {
            // the scale of rounding at the origin: a few ulps of its largest coordinate and
            // of the triangle's
            let tri = reference
                .and_then(|(id, _)| triangle(id))
                .unwrap_or_default();
            let scale = tri
                .iter()
                .chain([&ray.origin])
                .map(|p| p.abs().max_element())
                .fold(0.0f32, f32::max) as f64;
            if b * ray.dir.length() as f64 <= 1e-5 * scale {
                Mismatch::NearOrigin
            } else {
                Mismatch::Unexplained
            }
        }
        _ => Mismatch::Unexplained,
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

    /// The unit square z = 0 as faces 0 (below y = x) and 1, rays straight down.
    fn square(id: u32) -> Option<[Vec3; 3]> {
        let p = [Vec3::ZERO, Vec3::X, Vec3::new(1.0, 1.0, 0.0), Vec3::Y];
        match id {
            0 => Some([p[0], p[1], p[2]]),
            1 => Some([p[0], p[2], p[3]]),
            _ => None,
        }
    }

    #[test]
    fn f64_distances() {
        let down = |x: f32, y: f32| Ray::new(Vec3::new(x, y, 2.0), Vec3::NEG_Z);
        assert_eq!(
            triangle_t_f64(&down(0.75, 0.25), square(0).unwrap()),
            Some(2.0)
        );
        assert_eq!(triangle_t_f64(&down(0.25, 0.75), square(0).unwrap()), None);
        // on the shared diagonal both are hit
        assert_eq!(
            triangle_t_f64(&down(0.5, 0.5), square(1).unwrap()),
            Some(2.0)
        );
        assert_eq!(
            triangle_t_f64(&down(0.5, 0.5), square(0).unwrap()),
            Some(2.0)
        );
    }

    #[test]
    fn mismatch_kinds() {
        let down = |x: f32, y: f32, z: f32| Ray::new(Vec3::new(x, y, z), Vec3::NEG_Z);
        // the diagonal: either face is right
        let r = down(0.5, 0.5, 2.0);
        assert_eq!(
            classify(&r, Some((0, 2.0)), Some((1, 2.1)), square),
            Mismatch::Tie
        );
        // we hit face 0, the reference missed it
        let r = down(0.75, 0.25, 2.0);
        assert_eq!(
            classify(&r, Some((0, 2.0)), None, square),
            Mismatch::ReferenceWrong
        );
        // the reference names a face the ray misses: ours is right
        assert_eq!(
            classify(&r, Some((0, 2.0)), Some((1, 1.0)), square),
            Mismatch::ReferenceWrong
        );
        assert_eq!(
            classify(&r, None, Some((1, 1.0)), square),
            Mismatch::ReferenceWrong
        );
        // we missed a hit far from the origin: unexplained
        assert_eq!(
            classify(&r, None, Some((0, 2.0)), square),
            Mismatch::Unexplained
        );
        // we missed a hit 1e-7 from the origin: rejected on purpose
        let r = down(0.75, 0.25, 1e-7);
        assert_eq!(
            classify(&r, None, Some((0, 1e-7)), square),
            Mismatch::NearOrigin
        );
        // both claim hits the f64 test does not confirm
        let r = down(3.0, 3.0, 2.0);
        assert_eq!(
            classify(&r, Some((0, 2.0)), Some((1, 2.5)), square),
            Mismatch::Unexplained
        );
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
