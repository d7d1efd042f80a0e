//! The infinite plane (lecture 4, "Infinite Plane Definition" and "Ray-Plane Intersection").

use super::SurfacePoint;
use crate::geometry::{Frame, Ray};
use crate::params::{Params, SceneError};
use glam::{Vec2, Vec3};

/// An infinite plane: all points p with (p - p0) . n = 0.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Plane {
    pub point: Vec3,
    /// Unit normal; it defines the front side.
    pub normal: Vec3,
}

impl Plane {
    /// `normal` need not be unit length; it must not be zero (the scene loader checks).
    pub fn new(point: Vec3, normal: Vec3) -> Self {
        Plane {
            point,
            normal: normal.normalize(),
        }
    }

    /// Snell's `plane`: a `point` on it and its `normal` (both needed).
    pub fn from_params(p: &mut Params) -> Result<Self, SceneError> {
        let point = p.vector(&["point"])?;
        let point = p.required(point, "point")?;
        let normal = p.direction(&["normal"])?;
        let normal = p.required(normal, "normal")?;
        Ok(Plane::new(point, normal))
    }

    /// The ray-plane intersection of the slides:
    ///
    /// (o + t d - p0) . n = 0  <=>  t = ((p0 - o) . n) / (d . n)
    ///
    /// "If d . n = 0 then the ray is parallel to the plane: either infinite or zero solutions.
    /// We'll assume there is no solution." Returns `None` for that case and for a `t` outside
    /// the ray's interval (for example a plane behind the origin, t < 0).
    #[inline]
    pub fn intersect(&self, ray: &Ray) -> Option<f32> {
        let denom = ray.dir.dot(self.normal);
        if denom == 0.0 {
            return None;
        }
        let t = (self.point - ray.origin).dot(self.normal) / denom;
        ray.contains(t).then_some(t)
    }

    /// The hit point o + t d, projected back onto the plane so that rounding in t does not
    /// leave it on the wrong side (see `geometry::offset`).
    pub fn hit_point(&self, ray: &Ray, t: f32) -> Vec3 {
        let p = ray.at(t);
        p - (p - self.point).dot(self.normal) * self.normal
    }

    /// The surface at the hit `t`, and if `uv`, texture coordinates: the coordinates of the
    /// point in the plane, along the tangents of the normal's frame, from `point`.
    #[inline(always)]
    pub fn surface(&self, ray: &Ray, t: f32, uv: bool) -> SurfacePoint {
        let point = self.hit_point(ray, t);
        if !uv {
            return SurfacePoint::without_uv(point, self.normal);
        }
        let frame = Frame::new(self.normal);
        let d = point - self.point;
        SurfacePoint {
            point,
            normal: self.normal,
            uv: Vec2::new(d.dot(frame.s), d.dot(frame.t)),
            dpdu: frame.s,
            dpdv: frame.t,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn floor() -> Plane {
        Plane::new(Vec3::new(0.0, -1.0, 0.0), Vec3::new(0.0, 2.0, 0.0))
    }

    #[test]
    fn distance_to_plane_straight_down_and_at_an_angle() {
        // origin 3 above the plane y = -1: straight down t = 4
        let r = Ray::new(Vec3::new(5.0, 3.0, 2.0), Vec3::new(0.0, -1.0, 0.0));
        assert_eq!(floor().intersect(&r), Some(4.0));
        // at 45 degrees with a unit direction the path is 4 sqrt(2)
        let d = Vec3::new(1.0, -1.0, 0.0).normalize();
        let t = floor()
            .intersect(&Ray::new(Vec3::new(0.0, 3.0, 0.0), d))
            .unwrap();
        assert_relative_eq!(t, 4.0 * 2f32.sqrt(), max_relative = 1e-6);
        let p = floor().hit_point(&Ray::new(Vec3::new(0.0, 3.0, 0.0), d), t);
        assert_relative_eq!(p.y, -1.0);
        assert_relative_eq!(p.x, 4.0, max_relative = 1e-6);
    }

    #[test]
    fn parallel_ray_has_no_hit() {
        // d . n = 0: in the plane or beside it, the slides assume no solution
        let beside = Ray::new(Vec3::new(0.0, 3.0, 0.0), Vec3::X);
        let inside = Ray::new(Vec3::new(0.0, -1.0, 0.0), Vec3::Z);
        assert_eq!(floor().intersect(&beside), None);
        assert_eq!(floor().intersect(&inside), None);
    }

    #[test]
    fn plane_behind_the_origin_is_not_hit() {
        let r = Ray::new(Vec3::new(0.0, 3.0, 0.0), Vec3::Y);
        assert_eq!(floor().intersect(&r), None);
    }

    #[test]
    fn hit_from_below_is_found_too() {
        let r = Ray::new(Vec3::new(0.0, -3.0, 0.0), Vec3::Y);
        assert_eq!(floor().intersect(&r), Some(2.0));
    }

    #[test]
    fn texture_coordinates_are_in_plane_coordinates() {
        let r = Ray::new(Vec3::new(0.5, 3.0, -2.0), -Vec3::Y);
        let g = floor().surface(&r, 4.0, true);
        assert_eq!(g.point, Vec3::new(0.5, -1.0, -2.0));
        let expected = g.uv.x * g.dpdu + g.uv.y * g.dpdv;
        assert!((expected - Vec3::new(0.5, 0.0, -2.0)).length() < 1e-6);
        assert!(g.dpdu.dot(g.normal).abs() < 1e-6 && g.dpdv.dot(g.normal).abs() < 1e-6);
    }

    #[test]
    fn t_max_limits_the_hit() {
        let mut r = Ray::new(Vec3::new(0.0, 3.0, 0.0), -Vec3::Y);
        r.t_max = 3.9;
        assert_eq!(floor().intersect(&r), None);
    }
}
