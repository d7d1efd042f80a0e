//! The disk: Mitsuba's `disk` shape, the unit disk in the z = 0 plane (normal +z) placed by an
//! affine transform (which may make it an ellipse).

use super::{ShapeSample, SurfacePoint};
use crate::geometry::Ray;
use crate::params::{Params, SceneError};
use crate::sampling::warp::uniform_disk;
use glam::{Mat4, Vec2, Vec3};
use std::f32::consts::TAU;

/// The image of the unit disk {(x, y, 0): x^2 + y^2 <= 1} under an affine map.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Disk {
    pub center: Vec3,
    /// Unit normal (the image of +z's side: u x v), the front side.
    pub normal: Vec3,
    /// Unnormalised normal w = u x v of the plane.
    w: Vec3,
    /// Dual basis: (p - center) . du and . dv are the disk coordinates x, y of p.
    du: Vec3,
    dv: Vec3,
    /// The images of the disk's x and y axes: p = center + x u + y v.
    pub u: Vec3,
    pub v: Vec3,
}

impl Disk {
    /// The disk placed by `to_world`; `None` if the transform flattens it to a line.
    pub fn new(to_world: &Mat4, flip_normal: bool) -> Option<Self> {
        let center = to_world.transform_point3(Vec3::ZERO);
        let u = to_world.transform_vector3(Vec3::X);
        let v = to_world.transform_vector3(Vec3::Y);
        let w = u.cross(v);
        let ww = w.length_squared();
        if ww == 0.0 || !ww.is_finite() {
            return None;
        }
        let normal = w.normalize();
        Some(Disk {
            center,
            normal: if flip_normal { -normal } else { normal },
            w,
            du: v.cross(w) / ww,
            dv: w.cross(u) / ww,
            u,
            v,
        })
    }

    /// Mitsuba's `disk`: the unit disk placed by `to_world`, its normal flipped by
    /// `flip_normals`.
    pub fn from_params(p: &mut Params) -> Result<Self, SceneError> {
        let to_world = p.to_world()?;
        let flip = p.boolean_or(&["flip_normals"], false)?;
        Disk::new(&to_world, flip).ok_or_else(|| p.error_at_kind("the disk's to_world flattens it"))
    }

    /// The plane of the disk (as for `Plane::intersect`), then whether the point lies within
    /// the unit circle of the disk's own coordinates (the edge counts as inside).
    #[inline]
    pub fn intersect(&self, ray: &Ray) -> Option<f32> {
        let denom = ray.dir.dot(self.w);
        if denom == 0.0 {
            return None;
        }
        let t = (self.center - ray.origin).dot(self.w) / denom;
        if !ray.contains(t) {
            return None;
        }
        let q = ray.at(t) - self.center;
        let (x, y) = (q.dot(self.du), q.dot(self.dv));
        (x * x + y * y <= 1.0).then_some(t)
    }

    /// The disk's area, π |u x v|.
    pub fn area(&self) -> f32 {
        std::f32::consts::PI * self.w.length()
    }

    /// The hit point projected back onto the disk's plane.
    pub fn hit_point(&self, ray: &Ray, t: f32) -> Vec3 {
        let p = ray.at(t);
        let n = self.w.normalize();
        p - (p - self.center).dot(n) * n
    }

    /// The surface at the hit `t`, and if `uv`, texture coordinates (r, φ / 2π) of the polar
    /// coordinates in the disk's own plane, as Mitsuba's `disk` has them, and their
    /// derivatives.
    #[inline(always)]
    pub fn surface(&self, ray: &Ray, t: f32, uv: bool) -> SurfacePoint {
        let point = self.hit_point(ray, t);
        if !uv {
            return SurfacePoint::without_uv(point, self.normal);
        }
        let q = point - self.center;
        let (x, y) = (q.dot(self.du), q.dot(self.dv));
        let r = (x * x + y * y).sqrt();
        let mut phi = y.atan2(x);
        if phi < 0.0 {
            phi += TAU;
        }
        let (sin_phi, cos_phi) = if r > 0.0 { (y / r, x / r) } else { (0.0, 1.0) };
        SurfacePoint {
            point,
            normal: self.normal,
            uv: Vec2::new(r, phi / TAU),
            dpdu: cos_phi * self.u + sin_phi * self.v,
            dpdv: TAU * (x * self.v - y * self.u),
        }
    }

    /// A point uniform by area (the image of a uniform point of the unit disk: an affine map
    /// keeps densities uniform).
    #[inline(always)]
    pub fn sample(&self, u: (f32, f32)) -> ShapeSample {
        let (x, y) = uniform_disk(u);
        ShapeSample::Area {
            point: self.center + x * self.u + y * self.v,
            normal: self.normal,
            pdf: 1.0 / self.area(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unit_disk_inside_outside_and_edge() {
        let d = Disk::new(&Mat4::IDENTITY, false).unwrap();
        let down = |x: f32, y: f32| Ray::new(Vec3::new(x, y, 3.0), -Vec3::Z);
        assert_eq!(d.intersect(&down(0.5, 0.5)), Some(3.0));
        assert_eq!(d.intersect(&down(1.0, 0.0)), Some(3.0));
        assert_eq!(d.intersect(&down(0.8, 0.7)), None);
        assert_eq!(d.normal, Vec3::Z);
        assert_eq!(Disk::new(&Mat4::IDENTITY, true).unwrap().normal, -Vec3::Z);
    }

    #[test]
    fn polar_texture_coordinates() {
        let m =
            Mat4::from_translation(Vec3::new(1.0, 2.0, 3.0)) * Mat4::from_scale(Vec3::splat(2.0));
        let d = Disk::new(&m, false).unwrap();
        let g = d.surface(&Ray::new(Vec3::new(1.0, 3.0, 5.0), -Vec3::Z), 2.0, true);
        // (0, 1) of the disk's plane at radius 1 of 2: r = 0.5, φ = π/2
        assert!((g.uv - Vec2::new(0.5, 0.25)).length() < 1e-6, "{}", g.uv);
        assert!((g.dpdu - Vec3::new(0.0, 2.0, 0.0)).length() < 1e-5);
        assert!((g.dpdv - TAU * Vec3::new(-1.0, 0.0, 0.0)).length() < 1e-4);
    }

    #[test]
    fn transformed_disk_is_an_ellipse() {
        // scale x by 2, then rotate +90 about x (the disk now lies in the xz plane facing -y),
        // then move up 1
        let m = Mat4::from_translation(Vec3::Y)
            * Mat4::from_rotation_x(std::f32::consts::FRAC_PI_2)
            * Mat4::from_scale(Vec3::new(2.0, 1.0, 1.0));
        let d = Disk::new(&m, false).unwrap();
        assert!((d.normal + Vec3::Y).length() < 1e-6);
        let up = |x: f32, z: f32| Ray::new(Vec3::new(x, -2.0, z), Vec3::Y);
        assert!((d.intersect(&up(1.9, 0.0)).unwrap() - 3.0).abs() < 1e-5);
        assert_eq!(d.intersect(&up(0.0, 1.1)), None);
        assert!(d.intersect(&up(0.0, 0.9)).is_some());
        assert!(Disk::new(&Mat4::from_scale(Vec3::new(1.0, 0.0, 1.0)), false).is_none());
    }
}
