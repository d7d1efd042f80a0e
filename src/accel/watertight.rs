//! The watertight ray-triangle test of S. Woop, C. Benthin and I. Wald, "Watertight
//! Ray/Triangle Intersection", Journal of Computer Graphics Techniques 2(1), 2013.
//!
//! The ray is turned into a frame where it runs along +z from the origin: the largest
//! direction component becomes z (`kz`), the other two axes follow cyclically, and a shear
//! maps the direction onto the z axis. The triangle is then tested in 2D against the origin
//! by three edge functions U, V, W (twice the signed areas of the sub-triangles). Because each
//! edge function is computed from the two endpoints of that edge only, and in the same way
//! for both triangles sharing the edge, a ray can not pass through a crack between two
//! triangles: it is on one side or the other (or on the edge, which counts for both). Where
//! an edge function rounds to exactly 0 it is recomputed in f64, as the paper recommends.
//!
//! No division decides a hit: with t = t_s / det (t_s = sz (U z_a + V z_b + W z_c)), the
//! range test t_min < t <= t_max is made on t_s sign(det) against t_min |det| and
//! t_max |det|, and the error bound below likewise on the scaled side, as pbrt-v4 does
//! (section 6.8.4). So the any-hit query divides never, and the closest-hit query once per
//! block with a hit, to get t itself.
//!
//! Distances are kept conservatively away from the ray origin: a hit with t within the
//! bound of its own rounding error is rejected, so that a ray leaving a surface never finds
//! that surface again at t ~ 0 however large the vertex coordinates are (M. Pharr, W. Jakob,
//! G. Humphreys, "Physically Based Rendering", 4th ed., section 6.8.7 "Robust Triangle
//! Intersections": the error bound delta_t of t computed from the transformed vertices).
//!
//! Unlike the paper's listing we do not cull back faces: a hit needs U, V, W all >= 0 or
//! all <= 0. The results mean what [`crate::shapes::Triangle::intersect`]'s `TriangleHit`
//! means: `u` is the barycentric of vertex b (V / det), `v` that of vertex c (W / det).

use crate::geometry::Ray;
use crate::shapes::triangle::TriangleHit;
use crate::shapes::Triangle;
use glam::Vec3;

/// The per-ray part of the test: the axis permutation and the shear, computed once per ray
/// and shared by every triangle it meets.
#[derive(Clone, Copy, Debug)]
pub struct WatertightRay {
    pub origin: Vec3,
    /// Axes of the ray frame: `kz` is the largest direction component; `kx`, `ky` are swapped
    /// where `d[kz] < 0` so the winding (the sign of the edge functions) is kept.
    pub kx: usize,
    pub ky: usize,
    pub kz: usize,
    /// Shear: `sx = d[kx] / d[kz]`, `sy = d[ky] / d[kz]`, `sz = 1 / d[kz]`.
    pub sx: f32,
    pub sy: f32,
    pub sz: f32,
    pub t_min: f32,
    pub t_max: f32,
}

impl WatertightRay {
    /// The per-ray constants of `ray`.
    #[inline]
    pub fn new(ray: &Ray) -> Self {
        let d = ray.dir;
        let a = d.abs();
        let kz = if a.x > a.y {
            if a.x > a.z {
                0
            } else {
                2
            }
        } else if a.y > a.z {
            1
        } else {
            2
        };
        let mut kx = (kz + 1) % 3;
        let mut ky = (kx + 1) % 3;
        if d[kz] < 0.0 {
            std::mem::swap(&mut kx, &mut ky);
        }
        WatertightRay {
            origin: ray.origin,
            kx,
            ky,
            kz,
            sx: d[kx] / d[kz],
            sy: d[ky] / d[kz],
            sz: 1.0 / d[kz],
            t_min: ray.t_min,
            t_max: ray.t_max,
        }
    }

    /// The vertex `p` relative to the origin in the sheared ray frame: (x, y) in the plane
    /// orthogonal to the ray and the unscaled z (multiply by `sz` for the distance).
    #[inline(always)]
    fn transform(&self, p: Vec3) -> (f32, f32, f32) {
        let q = p - self.origin;
        let z = q[self.kz];
        (q[self.kx] - self.sx * z, q[self.ky] - self.sy * z, z)
    }

    /// The watertight test of the ray against the triangle (a, b, c), for t in
    /// (t_min, t_max].
    #[inline]
    pub fn intersect(&self, a: Vec3, b: Vec3, c: Vec3) -> Option<TriangleHit> {
        let (ax, ay, az) = self.transform(a);
        let (bx, by, bz) = self.transform(b);
        let (cx, cy, cz) = self.transform(c);
        let mut e_u = cx * by - cy * bx;
        let mut e_v = ax * cy - ay * cx;
        let mut e_w = bx * ay - by * ax;
        if e_u == 0.0 || e_v == 0.0 || e_w == 0.0 {
            [e_u, e_v, e_w] = edges_f64([ax, ay], [bx, by], [cx, cy]);
        }
        let max_x = ax.abs().max(bx.abs()).max(cx.abs());
        let max_y = ay.abs().max(by.abs()).max(cy.abs());
        let (h, t_s) = self.finish(e_u, e_v, e_w, az, bz, cz)?;
        let dt = self.t_error_scaled(e_u, e_v, e_w, max_x, max_y, az, bz, cz);
        (t_s > dt).then_some(h)
    }

    /// The bound on the rounding error of t (pbrt-v4, section 6.8.7), times |det|: from the
    /// edge functions, the largest transformed |x| and |y| and the unscaled z of the
    /// vertices. A hit needs t_s sign(det) above it (pbrt's `t <= deltaT` rejection without
    /// its division).
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    pub fn t_error_scaled(
        &self,
        e_u: f32,
        e_v: f32,
        e_w: f32,
        max_x: f32,
        max_y: f32,
        az: f32,
        bz: f32,
        cz: f32,
    ) -> f32 {
        let max_z = az.abs().max(bz.abs()).max(cz.abs()) * self.sz.abs();
        let delta_z = gamma(3) * max_z;
        let delta_x = gamma(5) * (max_x + max_z);
        let delta_y = gamma(5) * (max_y + max_z);
        let delta_e = 2.0 * (gamma(2) * max_x * max_y + delta_y * max_x + delta_x * max_y);
        let max_e = e_u.abs().max(e_v.abs()).max(e_w.abs());
        3.0 * (gamma(3) * max_e * max_z + delta_e * max_z + delta_z * max_e)
    }

    /// The second half of the test from the three edge functions and the unscaled z of the
    /// vertices: the sign test, the determinant, the range test, and the hit with the scaled
    /// distance t_s sign(det) = t |det| (for the error bound).
    #[inline(always)]
    pub fn finish(
        &self,
        e_u: f32,
        e_v: f32,
        e_w: f32,
        az: f32,
        bz: f32,
        cz: f32,
    ) -> Option<(TriangleHit, f32)> {
        let any_neg = e_u < 0.0 || e_v < 0.0 || e_w < 0.0;
        let any_pos = e_u > 0.0 || e_v > 0.0 || e_w > 0.0;
        if any_neg && any_pos {
            return None;
        }
        let det = e_u + e_v + e_w;
        if det == 0.0 {
            return None;
        }
        let t_s = self.sz * (e_u * az + e_v * bz + e_w * cz);
        // no culling: either sign of det. Negation is exact, so this is t |det| as the SIMD
        // versions get it by flipping the sign bit. NaN fails both comparisons.
        let (t_s, abs_det) = if det < 0.0 { (-t_s, -det) } else { (t_s, det) };
        if !(t_s > self.t_min * abs_det && t_s <= self.t_max * abs_det) {
            return None;
        }
        let inv = 1.0 / det;
        let hit = TriangleHit {
            t: t_s / abs_det,
            u: e_v * inv,
            v: e_w * inv,
        };
        Some((hit, t_s))
    }
}

/// gamma(n) = n u / (1 - n u), u = 2^-24: the relative error bound of n floating-point
/// operations (pbrt-v4, section 6.8.1).
#[inline(always)]
pub const fn gamma(n: u32) -> f32 {
    let nu = n as f32 * f32::EPSILON * 0.5;
    nu / (1.0 - nu)
}

/// The three edge functions (U, V, W) of the transformed 2D vertices in f64: products of f32
/// values are exact in f64, so the sign is exact where the f32 result rounded to 0.
#[inline(never)]
#[cold]
pub fn edges_f64(a: [f32; 2], b: [f32; 2], c: [f32; 2]) -> [f32; 3] {
    let f = |p: [f32; 2]| [p[0] as f64, p[1] as f64];
    let ([ax, ay], [bx, by], [cx, cy]) = (f(a), f(b), f(c));
    [
        (cx * by - cy * bx) as f32,
        (ax * cy - ay * cx) as f32,
        (bx * ay - by * ax) as f32,
    ]
}

/// The watertight test for one ray and one triangle (convenience for tests and callers that
/// test a single triangle; loops should build the [`WatertightRay`] once).
///
/// A degenerate triangle (zero area) is never hit: rounding in the sheared frame can make its
/// edge functions non-zero (pbrt-v4 rejects it up front the same way). The BVH leaves such
/// triangles out when it is built.
pub fn intersect(tri: &Triangle, ray: &Ray) -> Option<TriangleHit> {
    if tri.is_degenerate() {
        return None;
    }
    WatertightRay::new(ray).intersect(tri.a, tri.b, tri.c)
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;
    use proptest::test_runner::{Config as ProptestConfig, RngSeed};

    fn tri() -> Triangle {
        Triangle::new(Vec3::ZERO, Vec3::X, Vec3::Y)
    }

    #[test]
    fn hit_from_both_sides_with_lecture_barycentrics() {
        let down = Ray::new(Vec3::new(0.25, 0.5, 2.0), -Vec3::Z);
        let h = intersect(&tri(), &down).unwrap();
        assert_eq!(h.t, 2.0);
        assert!((h.u - 0.25).abs() < 1e-6 && (h.v - 0.5).abs() < 1e-6);
        let up = Ray::new(Vec3::new(0.25, 0.5, -3.0), Vec3::Z);
        assert_eq!(intersect(&tri(), &up).unwrap().t, 3.0);
    }

    #[test]
    fn edges_and_vertices_count_as_inside() {
        for (x, y) in [(0.0, 0.0), (1.0, 0.0), (0.0, 1.0), (0.5, 0.0), (0.5, 0.5)] {
            let r = Ray::new(Vec3::new(x, y, 1.0), -Vec3::Z);
            assert!(intersect(&tri(), &r).is_some(), "({x}, {y})");
        }
        let r = Ray::new(Vec3::new(0.5, -1e-6, 1.0), -Vec3::Z);
        assert!(intersect(&tri(), &r).is_none());
    }

    #[test]
    fn interval_and_degenerate() {
        let mut r = Ray::new(Vec3::new(0.2, 0.2, 2.0), -Vec3::Z);
        r.t_max = 1.999;
        assert!(intersect(&tri(), &r).is_none());
        r.t_max = 2.0;
        assert!(intersect(&tri(), &r).is_some());
        let away = Ray::new(Vec3::new(0.2, 0.2, 2.0), Vec3::Z);
        assert!(intersect(&tri(), &away).is_none());
        let line = Triangle::new(Vec3::ZERO, Vec3::X, 2.0 * Vec3::X);
        let r = Ray::new(Vec3::new(0.5, 0.0, 1.0), -Vec3::Z);
        assert!(intersect(&line, &r).is_none());
    }

    /// pbrt-v4 `shapes_test.cpp` bad case (peer-tests.md): must miss with t_max = 0.9999.
    #[test]
    #[allow(clippy::excessive_precision)] // pbrt's decimal constants, as printed there
    fn pbrt_bad_case_misses() {
        let t = Triangle::new(
            Vec3::new(-1113.45459, -79.049614, -56.2431908),
            Vec3::new(-1113.45459, -87.0922699, -56.2431908),
            Vec3::new(-1113.45459, -79.2090149, -56.2431908),
        );
        let mut r = Ray::new(
            Vec3::new(-1081.47925, 99.9999542, 87.7701111),
            Vec3::new(-32.1072998, -183.355865, -144.607635),
        );
        r.t_max = 0.9999;
        assert_eq!(intersect(&t, &r), None);
    }

    fn vec3(range: f32) -> impl Strategy<Value = Vec3> {
        (-range..range, -range..range, -range..range).prop_map(|(x, y, z)| Vec3::new(x, y, z))
    }

    proptest! {
        #![proptest_config(ProptestConfig {
            cases: 4000,
            rng_seed: RngSeed::Fixed(0x5e11_0003),
            ..ProptestConfig::default()
        })]

        /// Same answer as the lecture's two-step test, away from edges (where either may round
        /// either way): hit/miss, t and barycentrics to a tolerance.
        #[test]
        fn agrees_with_the_lecture_test(
            a in vec3(10.0), b in vec3(10.0), c in vec3(10.0),
            o in vec3(20.0), target_uv in (-0.5f32..1.5, -0.5f32..1.5), jitter in vec3(1.0),
        ) {
            let tri = Triangle::new(a, b, c);
            prop_assume!(!tri.is_degenerate());
            // aim at the triangle's plane near it, so that hits and misses both occur
            let (tu, tv) = target_uv;
            let target = tri.point_at(tu, tv) + 0.1 * jitter;
            let ray = Ray::new(o, target - o);
            let n = tri.normal();
            // keep away from grazing rays and from the edges, where the two tests may differ
            let cos = ray.dir.normalize().dot(n.normalize()).abs();
            prop_assume!(cos > 1e-2);
            let lecture = tri.intersect(&ray);
            let water = intersect(&tri, &ray);
            let near_edge = |u: f32, v: f32| u.abs() < 1e-3 || v.abs() < 1e-3 || (1.0 - u - v).abs() < 1e-3;
            match (lecture, water) {
                (Some(l), Some(w)) => {
                    prop_assert!((l.t - w.t).abs() <= 1e-3 * l.t.abs().max(1.0), "t {l:?} {w:?}");
                    prop_assert!((l.u - w.u).abs() < 1e-3 && (l.v - w.v).abs() < 1e-3, "{l:?} {w:?}");
                }
                (Some(h), None) | (None, Some(h)) => {
                    prop_assert!(near_edge(h.u, h.v), "disagree away from edges: {h:?} {lecture:?} {water:?}");
                }
                (None, None) => {}
            }
        }
    }
}
