//! The sphere, intersected analytically.

use super::Ray;
use glam::Vec3;

/// A sphere of `radius` > 0 around `center`; its normal points outwards.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sphere {
    pub center: Vec3,
    pub radius: f32,
}

impl Sphere {
    pub fn new(center: Vec3, radius: f32) -> Self {
        Sphere { center, radius }
    }

    /// The first t in the ray's interval with |o + t d - c| = r.
    ///
    /// With f = o - c the condition is the quadratic a t^2 + 2 b t + c0 = 0, a = d.d, b = f.d,
    /// c0 = f.f - r^2, with roots (-b +- sqrt(b^2 - a c0)) / a. Two rewrites keep it accurate in
    /// floating point (E. Haines, J. Günther, T. Akenine-Möller, "Precision Improvements for
    /// Ray/Sphere Intersection", Ray Tracing Gems, ch. 7, 2019):
    /// * the discriminant b^2 - a c0 equals a (r^2 - |f - (b/a) d|^2), where the vector
    ///   f - (b/a) d runs from the centre to the point of the line closest to it; this avoids
    ///   subtracting two huge, nearly equal numbers when the sphere is small and far away;
    /// * the two roots are c0 / q and q / a with q = -b - sign(b) sqrt(disc), so neither is
    ///   computed as a difference of nearly equal numbers (Numerical Recipes, section 5.6).
    #[inline]
    pub fn intersect(&self, ray: &Ray) -> Option<f32> {
        let f = ray.origin - self.center;
        let a = ray.dir.length_squared();
        let b = f.dot(ray.dir);
        let c0 = f.length_squared() - self.radius * self.radius;
        let closest = f - (b / a) * ray.dir;
        let disc = a * (self.radius * self.radius - closest.length_squared());
        if disc < 0.0 {
            return None;
        }
        let q = -b - disc.sqrt().copysign(b);
        if q == 0.0 {
            // b = 0 and disc = 0: a tangent ray starting on the sphere, the only root is t = 0
            return None;
        }
        let (t0, t1) = {
            let (r0, r1) = (c0 / q, q / a);
            if r0 <= r1 {
                (r0, r1)
            } else {
                (r1, r0)
            }
        };
        if ray.contains(t0) {
            Some(t0)
        } else if ray.contains(t1) {
            Some(t1)
        } else {
            None
        }
    }

    /// The hit point, re-projected onto the sphere so that rounding in t does not leave it
    /// inside (see `geometry::offset`), and the outward unit normal there.
    #[inline]
    pub fn hit_point_and_normal(&self, ray: &Ray, t: f32) -> (Vec3, Vec3) {
        let from_center = ray.at(t) - self.center;
        let n = from_center.normalize();
        (self.center + self.radius * n, n)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn unit_at_z5() -> Sphere {
        Sphere::new(Vec3::new(0.0, 0.0, 5.0), 1.0)
    }

    #[test]
    fn from_outside_hits_the_near_side() {
        let r = Ray::new(Vec3::ZERO, Vec3::Z);
        assert_eq!(unit_at_z5().intersect(&r), Some(4.0));
        let (p, n) = unit_at_z5().hit_point_and_normal(&r, 4.0);
        assert_eq!(p, Vec3::new(0.0, 0.0, 4.0));
        assert_eq!(n, -Vec3::Z);
    }

    #[test]
    fn unnormalised_direction_scales_t() {
        let r = Ray::new(Vec3::ZERO, 2.0 * Vec3::Z);
        assert_eq!(unit_at_z5().intersect(&r), Some(2.0));
    }

    #[test]
    fn from_inside_hits_the_far_side() {
        let r = Ray::new(Vec3::new(0.0, 0.0, 5.0), Vec3::X);
        assert_eq!(unit_at_z5().intersect(&r), Some(1.0));
        let (_, n) = unit_at_z5().hit_point_and_normal(&r, 1.0);
        assert_eq!(n, Vec3::X, "the normal still points outwards");
    }

    #[test]
    fn tangent_ray_touches_once() {
        // the line x = 1 touches the sphere at (1, 0, 5): double root t = 5
        let r = Ray::new(Vec3::new(1.0, 0.0, 0.0), Vec3::Z);
        let t = unit_at_z5().intersect(&r).unwrap();
        assert_relative_eq!(t, 5.0, max_relative = 1e-3);
        let miss = Ray::new(Vec3::new(1.0001, 0.0, 0.0), Vec3::Z);
        assert_eq!(unit_at_z5().intersect(&miss), None);
    }

    #[test]
    fn sphere_behind_the_origin_is_not_hit() {
        let r = Ray::new(Vec3::ZERO, -Vec3::Z);
        assert_eq!(unit_at_z5().intersect(&r), None);
    }

    #[test]
    fn off_centre_hit_distance() {
        // ray at height y = 0.6 hits x^2+y^2 = 1 where z offset is sqrt(1-0.36) = 0.8
        let r = Ray::new(Vec3::new(0.0, 0.6, 0.0), Vec3::Z);
        assert_relative_eq!(
            unit_at_z5().intersect(&r).unwrap(),
            4.2,
            max_relative = 1e-6
        );
    }

    #[test]
    fn small_far_sphere_is_accurate() {
        // radius 1e-3 at distance 1e4: the naive discriminant loses it entirely in f32
        let s = Sphere::new(Vec3::new(0.0, 0.0, 1e4), 1e-3);
        let r = Ray::new(Vec3::new(0.0, 5e-4, 0.0), Vec3::Z);
        let t = s.intersect(&r).unwrap();
        assert_relative_eq!(t, 1e4 - (1e-6f32 - 25e-8).sqrt(), max_relative = 1e-6);
    }
}
