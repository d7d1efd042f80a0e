//! The cylinder: Mitsuba's `cylinder` shape (Mitsuba 3.9.1 src/shapes/cylinder.cpp), the
//! lateral surface of a circular cylinder without end caps, from `p0` to `p1` with `radius`
//! (defaults (0, 0, 0), (0, 0, 1), 1), placed by `to_world`; normals point outwards unless
//! `flip_normals`.
//!
//! As in Mitsuba, the cylinder is kept in a rigid frame (origin at `p0`, z along the axis,
//! x and y from Mitsuba's `Frame3f` of the axis, Duff et al.'s orthonormal basis) with its
//! radius and length apart: its local point is (r cos φ, r sin φ, z), z in [0, length], and
//! its texture coordinates are u = φ / 2π (φ in [0, 2π)), v = z / length, with
//! dp/du = 2π (-y, x, 0) and dp/dv = (0, 0, length) in that frame. `to_world` may rotate,
//! translate and scale uniformly; a non-uniform scale or a shear is an error here (Mitsuba
//! warns and renders something else).
//!
//! Area lights sample it uniformly by area (Mitsuba's `sample_position`).

use super::{ShapeSample, SurfacePoint};
use crate::geometry::{Aabb, Ray};
use crate::params::{Params, SceneError};
use glam::{DVec3, Mat3, Mat4, Vec2, Vec3};
use std::f32::consts::TAU;

/// A cylinder's lateral surface in world space.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cylinder {
    /// The centre of the base circle (the image of `p0`).
    pub origin: Vec3,
    /// The rigid frame: `x` and `y` span the circles, `axis` runs from `p0` to `p1`.
    pub x: Vec3,
    pub y: Vec3,
    pub axis: Vec3,
    pub radius: f32,
    pub length: f32,
    /// Whether the normals point inwards.
    pub flip: bool,
}

/// Mitsuba's orthonormal basis around a unit `n` (Frame3f's `coordinate_system`: T. Duff,
/// J. Burgess, P. Christensen, C. Hery, A. Kensler, M. Liani, R. Villemin, "Building an
/// Orthonormal Basis, Revisited", JCGT 6(1), 2017): the cylinder's x and y axes, so that its
/// u coordinate starts where Mitsuba's does.
fn coordinate_system(n: Vec3) -> (Vec3, Vec3) {
    let sign = 1f32.copysign(n.z);
    let a = -1.0 / (sign + n.z);
    let b = n.x * n.y * a;
    (
        Vec3::new(1.0 + sign * n.x * n.x * a, sign * b, -sign * n.x),
        Vec3::new(b, sign + n.y * n.y * a, -n.y),
    )
}

impl Cylinder {
    /// The cylinder of `radius` from `p0` to `p1` in the object space that `to_world` places;
    /// `Err` with the reason if it is degenerate or `to_world` is not a similarity.
    pub fn new(
        to_world: &Mat4,
        p0: Vec3,
        p1: Vec3,
        radius: f32,
        flip: bool,
    ) -> Result<Self, &'static str> {
        let d = p1 - p0;
        let length = d.length();
        if !(length > 0.0 && length.is_finite()) {
            return Err("the cylinder's p0 and p1 must differ");
        }
        let axis = d / length;
        let (x, y) = coordinate_system(axis);
        let lin = Mat3::from_mat4(*to_world);
        let scale = lin.x_axis.length();
        let similar = (lin.transpose() * lin - Mat3::from_diagonal(Vec3::splat(scale * scale)))
            .to_cols_array()
            .iter()
            .all(|v| v.abs() <= 1e-4 * scale * scale);
        if !(similar && scale > 0.0 && scale.is_finite()) {
            return Err("a cylinder's to_world must be a rotation, uniform scale and translation");
        }
        let (x, y, axis) = (lin * x / scale, lin * y / scale, lin * axis / scale);
        Ok(Cylinder {
            origin: to_world.transform_point3(p0),
            x,
            y,
            axis,
            radius: radius * scale,
            length: length * scale,
            // a mirroring to_world turns the frame left-handed, and the normal (dp/du x dp/dv,
            // as Mitsuba computes it) inwards
            flip: flip ^ (x.cross(y).dot(axis) < 0.0),
        })
    }

    /// Mitsuba's `cylinder` from its parameters.
    pub fn from_params(p: &mut Params) -> Result<Self, SceneError> {
        let p0 = p.vector(&["p0"])?.unwrap_or(Vec3::ZERO);
        let p1 = p.vector(&["p1"])?.unwrap_or(Vec3::Z);
        let radius = p.positive_or(&["radius"], 1.0)?;
        let flip = p.boolean_or(&["flip_normals"], false)?;
        let to_world = p.to_world()?;
        Cylinder::new(&to_world, p0, p1, radius, flip).map_err(|why| p.error_at_kind(why))
    }

    /// A world point in the cylinder's frame (origin at the base centre), in f64.
    #[inline(always)]
    fn local(&self, v: Vec3) -> DVec3 {
        DVec3::new(
            v.dot(self.x) as f64,
            v.dot(self.y) as f64,
            v.dot(self.axis) as f64,
        )
    }

    /// The first t in the ray's interval where it crosses the lateral surface between the two
    /// end circles: the roots of (ox + t dx)^2 + (oy + t dy)^2 = r^2 in the cylinder's frame,
    /// solved in f64 as Mitsuba's scalar variants do, the nearer root kept if its z lies in
    /// [0, length], else the farther one.
    #[inline]
    pub fn intersect(&self, ray: &Ray) -> Option<f32> {
        let o = self.local(ray.origin - self.origin);
        let d = self.local(ray.dir);
        let a = d.x * d.x + d.y * d.y;
        if a == 0.0 {
            return None;
        }
        let b = 2.0 * (d.x * o.x + d.y * o.y);
        let r = self.radius as f64;
        let c = o.x * o.x + o.y * o.y - r * r;
        let disc = b * b - 4.0 * a * c;
        if disc < 0.0 {
            return None;
        }
        // the numerically stable pair of roots
        let q = -0.5 * (b + disc.sqrt().copysign(b));
        let (mut t0, mut t1) = (q / a, c / q);
        if q == 0.0 {
            (t0, t1) = (0.0, 0.0);
        }
        if t0 > t1 {
            std::mem::swap(&mut t0, &mut t1);
        }
        let length = self.length as f64;
        for t in [t0, t1] {
            let z = o.z + t * d.z;
            let tf = t as f32;
            if (0.0..=length).contains(&z) && ray.contains(tf) {
                return Some(tf);
            }
        }
        None
    }

    /// The lateral area, 2π r length.
    pub fn area(&self) -> f32 {
        TAU * self.radius * self.length
    }

    /// The box around both end circles (Mitsuba's `bbox`).
    pub fn bounds(&self) -> Aabb {
        let ext = (self.x * self.x + self.y * self.y).map(f32::sqrt) * self.radius;
        let p1 = self.origin + self.length * self.axis;
        Aabb {
            min: (self.origin - ext).min(p1 - ext),
            max: (self.origin + ext).max(p1 + ext),
        }
    }

    /// The point of local angle φ (cos, sin) and height z, and its outward unit normal.
    #[inline(always)]
    fn at(&self, cos_phi: f32, sin_phi: f32, z: f32) -> (Vec3, Vec3) {
        let radial = cos_phi * self.x + sin_phi * self.y;
        let normal = if self.flip { -radial } else { radial };
        (self.origin + self.radius * radial + z * self.axis, normal)
    }

    /// The surface at the hit `t` (the point moved onto the surface along the normal, as
    /// Mitsuba does against round-off), with Mitsuba's texture coordinates and derivatives if
    /// `uv`.
    ///
    /// Never inlined, nor is `sample`: cylinders are rare, and inlined into the path
    /// tracer's loop (through `Shape::surface` and the lights' sampling) their code made the
    /// loop of scenes without cylinders execute more instructions (cachegrind).
    #[inline(never)]
    pub fn surface(&self, ray: &Ray, t: f32, uv: bool) -> SurfacePoint {
        let l = self.local(ray.at(t) - self.origin);
        let rho = (l.x * l.x + l.y * l.y).sqrt();
        let (cos_phi, sin_phi) = if rho > 0.0 {
            ((l.x / rho) as f32, (l.y / rho) as f32)
        } else {
            (1.0, 0.0)
        };
        let z = l.z as f32;
        let (point, normal) = self.at(cos_phi, sin_phi, z);
        if !uv {
            return SurfacePoint::without_uv(point, normal);
        }
        let mut phi = sin_phi.atan2(cos_phi);
        if phi < 0.0 {
            phi += TAU;
        }
        SurfacePoint {
            point,
            normal,
            uv: Vec2::new(phi / TAU, z / self.length),
            dpdu: TAU * self.radius * (cos_phi * self.y - sin_phi * self.x),
            dpdv: self.length * self.axis,
        }
    }

    /// A point uniform by area: φ = 2π u.1, z = length u.0 (Mitsuba's `sample_position`).
    #[inline(never)]
    pub fn sample(&self, u: (f32, f32)) -> ShapeSample {
        let (sin_phi, cos_phi) = (TAU * u.1).sin_cos();
        let (point, normal) = self.at(cos_phi, sin_phi, u.0 * self.length);
        ShapeSample::Area {
            point,
            normal,
            pdf: 1.0 / self.area(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn unit() -> Cylinder {
        Cylinder::new(&Mat4::IDENTITY, Vec3::ZERO, Vec3::Z, 1.0, false).unwrap()
    }

    /// The default cylinder's frame is the identity's (Duff's basis of +z is x, y), so its
    /// surface is x^2 + y^2 = 1, 0 <= z <= 1.
    #[test]
    fn the_default_cylinder_is_the_unit_one_along_z() {
        let c = unit();
        assert!((c.x - Vec3::X).length() < 1e-6 && (c.y - Vec3::Y).length() < 1e-6);
        let ray = Ray::new(Vec3::new(-3.0, 0.0, 0.5), Vec3::X);
        assert_eq!(c.intersect(&ray), Some(2.0));
        let s = c.surface(&ray, 2.0, true);
        assert!((s.point - Vec3::new(-1.0, 0.0, 0.5)).length() < 1e-6);
        assert!((s.normal - Vec3::new(-1.0, 0.0, 0.0)).length() < 1e-6);
        assert!((s.uv - Vec2::new(0.5, 0.5)).length() < 1e-6);
        // Mitsuba's normal is dp/du x dp/dv
        assert!((s.dpdu.cross(s.dpdv).normalize() - s.normal).length() < 1e-6);
        // from inside, the far wall; past the ends, nothing (no caps)
        let inside = Ray::new(Vec3::new(0.0, 0.0, 0.5), Vec3::Y);
        assert_eq!(c.intersect(&inside), Some(1.0));
        let above = Ray::new(Vec3::new(-3.0, 0.0, 1.5), Vec3::X);
        assert_eq!(c.intersect(&above), None);
        // down the axis, nothing
        assert_eq!(
            c.intersect(&Ray::new(Vec3::new(0.0, 0.0, -1.0), Vec3::Z)),
            None
        );
    }

    /// A ray entering through the open end hits the inside of the wall.
    #[test]
    fn a_ray_through_the_open_end_hits_the_inside() {
        let c = unit();
        let ray = Ray::new(Vec3::new(0.0, 0.0, 2.0), Vec3::new(1.0, 0.0, -1.0));
        let t = c.intersect(&ray).unwrap();
        assert!((t - 1.0).abs() < 1e-6, "{t}");
        let s = c.surface(&ray, t, false);
        assert!((s.point - Vec3::new(1.0, 0.0, 1.0)).length() < 1e-6);
        assert!(ray.dir.dot(s.normal) > 0.0, "seen from inside");
    }

    #[test]
    fn area_samples_lie_on_the_surface_and_bounds_hold_them() {
        let m = Mat4::from_translation(Vec3::new(1.0, 2.0, 3.0))
            * Mat4::from_rotation_x(0.7)
            * Mat4::from_scale(Vec3::splat(2.0));
        let c = Cylinder::new(
            &m,
            Vec3::new(0.1, 0.0, 0.0),
            Vec3::new(0.3, 1.0, 0.5),
            0.4,
            false,
        )
        .unwrap();
        assert!((c.area() - TAU * 0.8 * 2.0 * Vec3::new(0.2, 1.0, 0.5).length()).abs() < 1e-4);
        let b = c.bounds();
        for i in 0..100 {
            let u = ((i as f32 + 0.5) / 100.0, (i as f32 * 0.618) % 1.0);
            let ShapeSample::Area { point, normal, .. } = c.sample(u) else {
                panic!()
            };
            let l = c.local(point - c.origin);
            assert!(((l.x * l.x + l.y * l.y).sqrt() - 0.8).abs() < 1e-5);
            assert!((normal.dot(c.axis)).abs() < 1e-5);
            let eps = Vec3::splat(1e-4);
            assert!(point.cmpge(b.min - eps).all() && point.cmple(b.max + eps).all());
        }
    }
}
