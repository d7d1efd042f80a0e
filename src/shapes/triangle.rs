//! The triangle, by the lecture's two-step test (lecture 4, "Ray-Triangle Intersection").
//!
//! ## Which side faces the viewer
//! The slides say "the triangle is facing the viewer if it reads in anti-clockwise vertex
//! order" and define the normal as n = v_AC x v_AB. In a right-handed frame these disagree:
//! for A = (0,0,0), B = (1,0,0), C = (0,1,0), read anticlockwise from +z, v_AC x v_AB = (0,0,-1)
//! points *away* from that viewer, and with that n the slides' inside test ("p_hit is at the
//! left of all edges", (v_AB x v_Ap) . n > 0) rejects every point of the triangle. We keep the
//! slides' viewer convention (anticlockwise = front) and use the normal that goes with it,
//! n = v_AB x v_AC, which points towards the viewer who reads A, B, C anticlockwise. This is
//! also the front face of pbrt, Mitsuba and OBJ files ((p1 - p0) x (p2 - p0)).
//! Rays hit both sides: the test does not cull back faces.

use super::TriangleMesh;
use crate::geometry::Ray;
use crate::params::{Params, SceneError};
use glam::Vec3;

/// A triangle (p_A, p_B, p_C).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Triangle {
    pub a: Vec3,
    pub b: Vec3,
    pub c: Vec3,
}

/// Where a ray crosses a triangle: distance `t` and the barycentric coordinates `u` of p_B and
/// `v` of p_C (p_hit = (1 - u - v) p_A + u p_B + v p_C).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TriangleHit {
    pub t: f32,
    pub u: f32,
    pub v: f32,
}

impl Triangle {
    pub fn new(a: Vec3, b: Vec3, c: Vec3) -> Self {
        Triangle { a, b, c }
    }

    /// Snell's `triangle`: its three `vertices`, as a mesh of one triangle of `material`.
    pub fn mesh_from_params(p: &mut Params, material: u32) -> Result<TriangleMesh, SceneError> {
        let rows = p.rows(&["vertices"], 3)?;
        let (rows, loc) = p.required(rows, "vertices")?;
        if rows.len() != 3 {
            return Err(p.error(&loc, "vertices must be three points [[x, y, z], ...]"));
        }
        let v: Vec<Vec3> = rows
            .iter()
            .map(|r| Vec3::new(r[0] as f32, r[1] as f32, r[2] as f32))
            .collect();
        if v.iter().any(|p| !p.is_finite()) {
            return Err(p.error(&loc, "vertices must be finite numbers"));
        }
        if Triangle::new(v[0], v[1], v[2]).is_degenerate() {
            return Err(p.error(
                &loc,
                "degenerate triangle: its vertices are collinear or coincide",
            ));
        }
        Ok(TriangleMesh {
            positions: v,
            indices: vec![[0, 1, 2]],
            material,
            ..TriangleMesh::default()
        })
    }

    /// The barycentrics (b1, b2) of a point `p` in the triangle's plane,
    /// p = (1 - b1 - b2) A + b1 B + b2 C: the least-squares solution of the 2 x 2 system of the edges (Ericson,
    /// "Real-Time Collision Detection", 2005, section 3.4), (0, 0) if degenerate.
    pub fn barycentrics(&self, p: Vec3) -> (f32, f32) {
        let (e1, e2, d) = (self.b - self.a, self.c - self.a, p - self.a);
        let (d11, d12, d22) = (e1.dot(e1), e1.dot(e2), e2.dot(e2));
        let (dp1, dp2) = (d.dot(e1), d.dot(e2));
        let det = d11 * d22 - d12 * d12;
        if det <= 0.0 || !det.is_finite() {
            return (0.0, 0.0);
        }
        ((d22 * dp1 - d12 * dp2) / det, (d11 * dp2 - d12 * dp1) / det)
    }

    /// The unnormalised front normal n = v_AB x v_AC (see the module notes on the slides'
    /// n = v_AC x v_AB); its length is twice the triangle's area.
    #[inline]
    pub fn normal(&self) -> Vec3 {
        (self.b - self.a).cross(self.c - self.a)
    }

    /// A triangle with zero area (collinear or coincident vertices) has no normal and no hit.
    pub fn is_degenerate(&self) -> bool {
        let n = self.normal();
        let area2 = n.length_squared();
        area2.is_nan() || area2 == 0.0 || !n.is_finite()
    }

    /// The lecture's two-step ray-triangle test.
    ///
    /// 1. Intersect the ray with the triangle's supporting plane, normal n and point p_A:
    ///    t = ((p_A - o) . n) / (d . n), no hit when d . n = 0 (see `Plane::intersect`).
    /// 2. p_hit = o + t d is inside when it is at the left of all three edges:
    ///    (v_AB x v_Ap) . n >= 0, (v_BC x v_Bp) . n >= 0 and (v_CA x v_Cp) . n >= 0.
    ///    A point exactly on an edge or a vertex counts as inside, so that two triangles
    ///    sharing an edge leave no crack between them.
    ///
    /// Each of the three products is |n| times twice the area of the sub-triangle that p_hit
    /// forms with one edge, so dividing by n . n gives the barycentric coordinates for free.
    ///
    /// This is the readable reference. The fast, watertight test used for rendering meshes
    /// must agree with it (see `accel`).
    pub fn intersect(&self, ray: &Ray) -> Option<TriangleHit> {
        let n = self.normal();
        // Step 1: the supporting plane.
        let denom = ray.dir.dot(n);
        if denom == 0.0 || !denom.is_finite() {
            return None;
        }
        let t = (self.a - ray.origin).dot(n) / denom;
        if !ray.contains(t) {
            return None;
        }
        // Step 2: left of every edge.
        let p = ray.at(t);
        let left_of_ab = (self.b - self.a).cross(p - self.a).dot(n);
        let left_of_bc = (self.c - self.b).cross(p - self.b).dot(n);
        let left_of_ca = (self.a - self.c).cross(p - self.c).dot(n);
        if left_of_ab < 0.0 || left_of_bc < 0.0 || left_of_ca < 0.0 {
            return None;
        }
        let nn = n.dot(n);
        Some(TriangleHit {
            t,
            u: left_of_ca / nn,
            v: left_of_ab / nn,
        })
    }

    /// The point with barycentric coordinates (u, v). Interpolating the vertices is more
    /// accurate than o + t d, which matters for the ray offsets of `geometry::offset`.
    #[inline]
    pub fn point_at(&self, u: f32, v: f32) -> Vec3 {
        (1.0 - u - v) * self.a + u * self.b + v * self.c
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    /// Anticlockwise seen from +z, at z = 0.
    fn tri() -> Triangle {
        Triangle::new(Vec3::ZERO, Vec3::X, Vec3::Y)
    }

    fn down_at(x: f32, y: f32) -> Ray {
        Ray::new(Vec3::new(x, y, 2.0), -Vec3::Z)
    }

    #[test]
    fn barycentrics_invert_point_at() {
        let t = Triangle::new(
            Vec3::new(0.3, -1.0, 2.0),
            Vec3::new(2.0, 0.5, -1.0),
            Vec3::new(-1.0, 1.5, 0.25),
        );
        for (u, v) in [(0.0, 0.0), (1.0, 0.0), (0.0, 1.0), (0.2, 0.3), (0.7, 0.1)] {
            let (b1, b2) = t.barycentrics(t.point_at(u, v));
            assert_relative_eq!(b1, u, epsilon = 1e-5);
            assert_relative_eq!(b2, v, epsilon = 1e-5);
        }
    }

    #[test]
    fn normal_faces_the_anticlockwise_viewer() {
        assert_eq!(tri().normal(), Vec3::Z);
    }

    #[test]
    fn inside_with_barycentrics() {
        let h = tri().intersect(&down_at(0.25, 0.5)).unwrap();
        assert_eq!(h.t, 2.0);
        assert_relative_eq!(h.u, 0.25);
        assert_relative_eq!(h.v, 0.5);
        assert_eq!(tri().point_at(h.u, h.v), Vec3::new(0.25, 0.5, 0.0));
    }

    #[test]
    fn outside_each_edge() {
        assert_eq!(tri().intersect(&down_at(0.5, -0.01)), None, "beyond AB");
        assert_eq!(tri().intersect(&down_at(0.6, 0.6)), None, "beyond BC");
        assert_eq!(tri().intersect(&down_at(-0.01, 0.5)), None, "beyond CA");
    }

    #[test]
    fn on_an_edge_and_on_a_vertex() {
        let edge = tri().intersect(&down_at(0.5, 0.0)).unwrap();
        assert_eq!((edge.u, edge.v), (0.5, 0.0));
        let hyp = tri().intersect(&down_at(0.5, 0.5)).unwrap();
        assert_relative_eq!(hyp.u + hyp.v, 1.0);
        for (x, y) in [(0.0, 0.0), (1.0, 0.0), (0.0, 1.0)] {
            assert!(
                tri().intersect(&down_at(x, y)).is_some(),
                "vertex ({x}, {y})"
            );
        }
    }

    #[test]
    fn from_behind_is_hit_too() {
        let r = Ray::new(Vec3::new(0.2, 0.2, -3.0), Vec3::Z);
        assert_eq!(tri().intersect(&r).unwrap().t, 3.0);
    }

    #[test]
    fn behind_the_origin_and_parallel() {
        let away = Ray::new(Vec3::new(0.2, 0.2, 2.0), Vec3::Z);
        assert_eq!(tri().intersect(&away), None);
        let parallel = Ray::new(Vec3::new(-1.0, 0.2, 0.0), Vec3::X);
        assert_eq!(tri().intersect(&parallel), None);
    }

    #[test]
    fn degenerate_triangle_is_never_hit() {
        let line = Triangle::new(Vec3::ZERO, Vec3::X, 2.0 * Vec3::X);
        assert!(line.is_degenerate());
        assert_eq!(line.intersect(&down_at(0.5, 0.0)), None);
        let point = Triangle::new(Vec3::ONE, Vec3::ONE, Vec3::ONE);
        assert!(point.is_degenerate());
        assert!(!tri().is_degenerate());
    }

    /// pbrt-v4 `shapes_test.cpp` bad case (peer-tests.md): must miss with t_max = 0.9999.
    /// The digits are pbrt's, kept verbatim.
    #[test]
    #[allow(clippy::excessive_precision)]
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
        assert_eq!(t.intersect(&r), None);
    }
}
