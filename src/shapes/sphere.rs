//! The sphere (lecture 4, "Ray-Sphere Intersection"; Mitsuba's `sphere`): intersected
//! analytically, parametrised by its spherical angles, and sampled by the cone of directions
//! it subtends (as an area light).

use super::{SampleDensity, ShapeSample, SurfacePoint};
use crate::geometry::{Frame, Ray};
use crate::params::{Params, SceneError};
use crate::sampling::warp::{uniform_cone, uniform_cone_pdf, uniform_sphere};
use glam::{Vec2, Vec3};
use std::f32::consts::{PI, TAU};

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

    /// `center` (default the origin), `radius` (default 1), placed by `to_world` as Mitsuba
    /// places it: to_world * translate(center) * scale(radius). Only a rotation, a uniform
    /// scale and a translation keep a sphere a sphere; `flip_normals` is not supported.
    pub fn from_params(p: &mut Params) -> Result<Self, SceneError> {
        let center = p.vector(&["center"])?.unwrap_or(Vec3::ZERO);
        let radius = p.positive_or(&["radius"], 1.0)?;
        let to_world = p.to_world()?;
        if p.boolean_or(&["flip_normals"], false)? {
            return Err(p.error_at_kind("flip_normals is not supported on spheres"));
        }
        let lin = glam::Mat3::from_mat4(to_world);
        let scale = lin.x_axis.length();
        let similar = (lin.transpose() * lin
            - glam::Mat3::from_diagonal(Vec3::splat(scale * scale)))
        .to_cols_array()
        .iter()
        .all(|v| v.abs() <= 1e-4 * scale * scale);
        if !similar {
            return Err(p.error_at_kind(
                "a sphere's to_world must be a rotation, uniform scale and translation",
            ));
        }
        Ok(Sphere::new(
            to_world.transform_point3(center),
            radius * scale,
        ))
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

    /// The surface at the hit `t`, and if `uv`, texture coordinates u = φ / 2π, v = θ / π of
    /// the spherical angles about +z (Mitsuba's `sphere`) and their derivatives (else zero:
    /// the two inverse trigonometric functions cost a sixth of a Whitted render of spheres).
    #[inline(always)]
    pub fn surface(&self, ray: &Ray, t: f32, uv: bool) -> SurfacePoint {
        let (point, n) = self.hit_point_and_normal(ray, t);
        if !uv {
            return SurfacePoint::without_uv(point, n);
        }
        let mut phi = n.y.atan2(n.x);
        if phi < 0.0 {
            phi += TAU;
        }
        let cos_theta = n.z.clamp(-1.0, 1.0);
        let sin_theta = (1.0 - cos_theta * cos_theta).max(0.0).sqrt();
        let (sin_phi, cos_phi) = phi.sin_cos();
        let r = self.radius;
        SurfacePoint {
            point,
            normal: n,
            uv: Vec2::new(phi / TAU, cos_theta.acos() / PI),
            dpdu: TAU * r * Vec3::new(-n.y, n.x, 0.0),
            dpdv: PI * r * Vec3::new(cos_theta * cos_phi, cos_theta * sin_phi, -sin_theta),
        }
    }

    /// Whether `p` is inside the sphere or on it (with a margin for rounding): then it is
    /// sampled by area, from outside by the cone of directions it subtends.
    #[inline(always)]
    fn sees_from_inside(&self, d2: f32) -> bool {
        d2 <= self.radius * self.radius * 1.0001
    }

    /// A point of the sphere for a receiver at `p`: uniform in the cone of directions the
    /// sphere subtends from outside (pbrt-v4, section 6.2.4), uniform by area from inside.
    #[inline(always)]
    pub fn sample(&self, p: Vec3, u: (f32, f32)) -> ShapeSample {
        let (c, r) = (self.center, self.radius);
        let to_center = c - p;
        let d2 = to_center.length_squared();
        if self.sees_from_inside(d2) {
            let nq = uniform_sphere(u);
            return ShapeSample::Area {
                point: c + r * nq,
                normal: nq,
                pdf: 1.0 / (4.0 * PI * r * r),
            };
        }
        let cos_max = (1.0 - r * r / d2).max(0.0).sqrt();
        let wi = Frame::new(to_center / d2.sqrt()).to_world(uniform_cone(u, cos_max));
        let ray = Ray::new(p, wi);
        // the near intersection; at the cone's rim rounding may miss: take the closest point
        let t = self.intersect(&ray).unwrap_or_else(|| to_center.dot(wi));
        let (point, normal) = self.hit_point_and_normal(&ray, t);
        ShapeSample::SolidAngle {
            wi,
            point,
            normal,
            pdf: uniform_cone_pdf(cos_max),
        }
    }

    /// How [`Sphere::sample`] measures its density for a receiver at `p`.
    #[inline]
    pub fn sample_density(&self, p: Vec3) -> SampleDensity {
        let r = self.radius;
        let d2 = (self.center - p).length_squared();
        if self.sees_from_inside(d2) {
            SampleDensity::PerArea(4.0 * PI * r * r)
        } else {
            SampleDensity::PerSolidAngle(uniform_cone_pdf((1.0 - r * r / d2).max(0.0).sqrt()))
        }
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

    /// The texture coordinates are the spherical angles: the +x point of the equator is
    /// (0, 1/2), the north pole has v = 0; and the derivatives are those of that map.
    #[test]
    fn texture_coordinates_and_derivatives() {
        let s = Sphere::new(Vec3::ZERO, 2.0);
        let at = |o: Vec3| s.surface(&Ray::new(o, -o), 1.0 - 2.0 / o.length(), true);
        let g = at(Vec3::new(4.0, 0.0, 0.0));
        assert!((g.uv - Vec2::new(0.0, 0.5)).length() < 1e-6);
        assert!((g.dpdu - Vec3::new(0.0, 4.0 * PI, 0.0)).length() < 1e-4);
        assert!((g.dpdv - Vec3::new(0.0, 0.0, -2.0 * PI)).length() < 1e-4);
        let g = at(Vec3::new(0.0, 3.0, 0.0));
        assert!((g.uv - Vec2::new(0.25, 0.5)).length() < 1e-6);
        assert!(at(Vec3::new(0.0, 0.0, 5.0)).uv.y.abs() < 1e-3);
        // dp/du by a finite difference of the map
        let p = |u: f32, v: f32| {
            let (phi, theta) = (u * TAU, v * PI);
            2.0 * Vec3::new(
                theta.sin() * phi.cos(),
                theta.sin() * phi.sin(),
                theta.cos(),
            )
        };
        let g = at(Vec3::new(1.0, 2.0, 1.5));
        let h = 1e-3;
        let fd_u = (p(g.uv.x + h, g.uv.y) - p(g.uv.x - h, g.uv.y)) / (2.0 * h);
        let fd_v = (p(g.uv.x, g.uv.y + h) - p(g.uv.x, g.uv.y - h)) / (2.0 * h);
        assert!(
            (fd_u - g.dpdu).length() < 1e-2 * fd_u.length(),
            "{fd_u} {}",
            g.dpdu
        );
        assert!(
            (fd_v - g.dpdv).length() < 1e-2 * fd_v.length(),
            "{fd_v} {}",
            g.dpdv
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
