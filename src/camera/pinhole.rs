//! The pinhole perspective camera.

use super::{Projection, SensorSample};
use crate::geometry::Ray;
use glam::Vec3;

/// Which image axis the field of view spans.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FovAxis {
    /// Horizontal (Mitsuba's default).
    X,
    /// Vertical (the usual choice of OpenGL-style cameras and of our TOML scenes).
    Y,
    /// The image diagonal.
    Diagonal,
    /// The shorter of the two image sides.
    Smaller,
    /// The longer of the two image sides.
    Larger,
}

impl FovAxis {
    /// The tangents of half the field of view along x and y, for a full angle `fov_degrees`
    /// along this axis of a `width` x `height` image.
    pub fn half_tangents(self, fov_degrees: f32, width: u32, height: u32) -> (f32, f32) {
        let t = (0.5 * fov_degrees.to_radians()).tan();
        let (w, h) = (width as f32, height as f32);
        let axis = match self {
            FovAxis::Smaller if w <= h => FovAxis::X,
            FovAxis::Smaller => FovAxis::Y,
            FovAxis::Larger if w >= h => FovAxis::X,
            FovAxis::Larger => FovAxis::Y,
            other => other,
        };
        match axis {
            FovAxis::X => (t, t * h / w),
            FovAxis::Y => (t * w / h, t),
            _ => {
                let d = (w * w + h * h).sqrt();
                (t * w / d, t * h / d)
            }
        }
    }
}

/// A pinhole camera at `eye` looking at a point, with an up vector and a field of view.
///
/// Film coordinates: pixel (0, 0) is the top-left corner of the image, x grows to the right
/// and y downwards; the pixel (i, j) covers [i, i+1) x [j, j+1). The ray through film position
/// (x, y) of a W x H image goes along
///
/// d = normalize(forward + (2x/W - 1) t_x right + (1 - 2y/H) t_y up)
///
/// with t_x, t_y the tangents of half the field of view along each axis (t_x / t_y = W / H).
/// The image's left shows what is on the camera's left: no mirroring.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PinholeCamera {
    pub eye: Vec3,
    forward: Vec3,
    right: Vec3,
    up: Vec3,
    tan_x: f32,
    tan_y: f32,
    width: f32,
    height: f32,
    near: f32,
    far: f32,
    /// Twice the principal point offset: the shift of the film centre in the units of
    /// `2x/W - 1` and `1 - 2y/H`.
    shift_x: f32,
    shift_y: f32,
}

/// Where a camera is and where it looks, independent of the image size.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CameraFrame {
    pub eye: Vec3,
    /// Unit viewing direction.
    pub forward: Vec3,
    /// Unit vector towards the image's right edge, orthogonal to `forward`.
    pub right: Vec3,
    /// Unit vector towards the image's top edge, orthogonal to both.
    pub up: Vec3,
    /// Full field of view in degrees along `fov_axis`.
    pub fov: f32,
    pub fov_axis: FovAxis,
    /// Rays start at this distance along `forward` and end at `far_clip` (Mitsuba's clip
    /// planes; 0 and infinity for the TOML format).
    pub near_clip: f32,
    pub far_clip: f32,
    /// How the film's points become rays: through a pinhole, a thin lens or orthographically.
    pub projection: Projection,
    /// Mitsuba's `principal_point_offset_x/y`: the shift of the image centre from the
    /// viewing axis, in fractions of the image width (to the right) and height (downwards).
    pub principal_point_offset: (f32, f32),
}

impl CameraFrame {
    /// A camera at `eye` looking at `look_at`. The up vector need not be orthogonal to the
    /// viewing direction (it is re-orthogonalised); the scene loaders reject a zero or
    /// parallel up vector and a field of view outside (0, 180).
    pub fn look_at(eye: Vec3, look_at: Vec3, up: Vec3, fov: f32, fov_axis: FovAxis) -> Self {
        let forward = (look_at - eye).normalize();
        let right = forward.cross(up).normalize();
        let up = right.cross(forward);
        CameraFrame {
            eye,
            forward,
            right,
            up,
            fov,
            fov_axis,
            near_clip: 0.0,
            far_clip: f32::INFINITY,
            projection: Projection::Perspective,
            principal_point_offset: (0.0, 0.0),
        }
    }
}

impl PinholeCamera {
    /// The camera of `frame` for a `width` x `height` image.
    pub fn new(frame: &CameraFrame, width: u32, height: u32) -> Self {
        let (tan_x, tan_y) = frame.fov_axis.half_tangents(frame.fov, width, height);
        PinholeCamera {
            eye: frame.eye,
            forward: frame.forward,
            right: frame.right,
            up: frame.up,
            tan_x,
            tan_y,
            width: width as f32,
            height: height as f32,
            near: frame.near_clip,
            far: frame.far_clip,
            shift_x: 2.0 * frame.principal_point_offset.0,
            shift_y: 2.0 * frame.principal_point_offset.1,
        }
    }

    /// The unit direction through film position (x, y). With no principal point offset the
    /// shifts are +0.0, which leaves every value bit for bit as it was without them.
    #[inline]
    pub fn direction(&self, x: f32, y: f32) -> Vec3 {
        let u = 2.0 * x / self.width - 1.0 + self.shift_x;
        let v = 1.0 - 2.0 * y / self.height - self.shift_y;
        (self.forward + u * self.tan_x * self.right + v * self.tan_y * self.up).normalize()
    }

    /// The film position (pixels from the top-left corner) that the point at `local` from
    /// the eye projects to, with its depth along the viewing direction; `None` outside the
    /// film (its edges included, as Mitsuba's) or behind the eye. The inverse of
    /// [`Self::direction`].
    #[inline]
    pub fn film_position(&self, local: Vec3) -> Option<(f32, f32)> {
        let z = local.dot(self.forward);
        if z.is_nan() || z <= 0.0 {
            return None;
        }
        let u = local.dot(self.right) / (z * self.tan_x);
        let v = local.dot(self.up) / (z * self.tan_y);
        let x = (u - self.shift_x + 1.0) * 0.5 * self.width;
        let y = (1.0 - self.shift_y - v) * 0.5 * self.height;
        ((0.0..=self.width).contains(&x) && (0.0..=self.height).contains(&y)).then_some((x, y))
    }

    /// Whether the point at depth `z` along the viewing direction lies between the clip
    /// planes.
    #[inline]
    pub fn within_clip(&self, z: f32) -> bool {
        z >= self.near && z <= self.far
    }

    /// The area of the film's rectangle on the plane at distance 1 from the eye,
    /// 4 tan_x tan_y: the camera's importance is 1 / (this cos^3 θ) per unit solid angle
    /// (Mitsuba 3.9.1 src/sensors/perspective.cpp, `importance`).
    #[inline]
    pub fn plane_area(&self) -> f32 {
        4.0 * self.tan_x * self.tan_y
    }

    /// The camera seen from the scene point `p` (the particle tracer's connection to the
    /// sensor): where `p` lands on the film and the weight W_e / distance^2 =
    /// 1 / (A cos^3 θ distance^2), with A = [`Self::plane_area`] (Mitsuba 3.9.1
    /// perspective.cpp `sample_direction`; the cosine at `p` is the caller's). `None` outside
    /// the film or the clip planes.
    #[inline]
    pub fn sample_direction(&self, p: Vec3) -> Option<SensorSample> {
        let local = p - self.eye;
        let z = local.dot(self.forward);
        if !self.within_clip(z) {
            return None;
        }
        let film = self.film_position(local)?;
        let dist2 = local.length_squared();
        let cos = z / dist2.sqrt();
        Some(SensorSample {
            film,
            point: self.eye,
            weight: 1.0 / (self.plane_area() * cos * cos * cos * dist2),
        })
    }

    /// The camera seen from infinitely far along the unit direction `dir` from the eye (a
    /// light at infinity seen directly): where it lands on the film and the weight
    /// 1 / (A cos^3 θ), the importance per unit solid angle at the eye.
    #[inline]
    pub fn sample_infinite(&self, dir: Vec3) -> Option<SensorSample> {
        let film = self.film_position(dir)?;
        let cos = dir.dot(self.forward);
        Some(SensorSample {
            film,
            point: self.eye,
            weight: 1.0 / (self.plane_area() * cos * cos * cos),
        })
    }

    /// The camera ray through film position (x, y), in pixels from the top-left corner.
    #[inline]
    pub fn ray(&self, x: f32, y: f32) -> Ray {
        let dir = self.direction(x, y);
        // the clip planes are perpendicular to the viewing direction
        let cos = dir.dot(self.forward);
        let mut ray = Ray::new(self.eye, dir);
        ray.t_min = self.near / cos;
        ray.t_max = self.far / cos;
        ray
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn cam(axis: FovAxis) -> PinholeCamera {
        PinholeCamera::new(
            &CameraFrame::look_at(Vec3::ZERO, -Vec3::Z, Vec3::Y, 90.0, axis),
            200,
            100,
        )
    }

    #[test]
    fn centre_looks_forward() {
        let r = cam(FovAxis::Y).ray(100.0, 50.0);
        assert_relative_eq!(r.dir.z, -1.0);
        assert_eq!(r.origin, Vec3::ZERO);
    }

    #[test]
    fn corners_span_the_field_of_view() {
        // vertical fov 90: the top edge of the film is 45 degrees up
        let top = cam(FovAxis::Y).ray(100.0, 0.0).dir;
        assert_relative_eq!(top.y, -top.z, max_relative = 1e-6);
        // top-left corner: left is -x (camera looks down -z with +y up), x extent 2 (aspect 2)
        let tl = cam(FovAxis::Y).ray(0.0, 0.0).dir;
        assert_relative_eq!(tl.x / -tl.z, -2.0, max_relative = 1e-6);
        assert_relative_eq!(tl.y / -tl.z, 1.0, max_relative = 1e-6);
        // horizontal fov 90: the right edge is 45 degrees right
        let right = cam(FovAxis::X).ray(200.0, 50.0).dir;
        assert_relative_eq!(right.x, -right.z, max_relative = 1e-6);
    }

    #[test]
    fn fov_axes() {
        let t = 1.0; // tan 45
        let (x, y) = FovAxis::Diagonal.half_tangents(90.0, 300, 400);
        assert_relative_eq!(x, t * 0.6, max_relative = 1e-6);
        assert_relative_eq!(y, t * 0.8, max_relative = 1e-6);
        assert_eq!(
            FovAxis::Smaller.half_tangents(90.0, 300, 400),
            FovAxis::X.half_tangents(90.0, 300, 400)
        );
        assert_eq!(
            FovAxis::Larger.half_tangents(90.0, 300, 400),
            FovAxis::Y.half_tangents(90.0, 300, 400)
        );
        let (x, y) = FovAxis::X.half_tangents(90.0, 300, 400);
        assert_relative_eq!(x, 1.0, max_relative = 1e-6);
        assert_relative_eq!(y, 4.0 / 3.0, max_relative = 1e-6);
    }

    #[test]
    fn clip_planes_bound_the_ray() {
        let mut f = CameraFrame::look_at(Vec3::ZERO, -Vec3::Z, Vec3::Y, 90.0, FovAxis::X);
        f.near_clip = 0.5;
        f.far_clip = 10.0;
        let c = PinholeCamera::new(&f, 2, 2);
        let r = c.ray(2.0, 1.0); // right edge, 45 degrees
        assert_relative_eq!(r.at(r.t_min).z, -0.5, max_relative = 1e-6);
        assert_relative_eq!(r.at(r.t_max).z, -10.0, max_relative = 1e-6);
    }

    /// Mitsuba 3.9.1 `perspective`, fov 90 on a 200 x 100 film, `principal_point_offset_x`
    /// 0.1: the centre ray goes along camera (-0.2, 0, 1) (camera +x is left, so 0.2 of the
    /// half-width 1 to the right); `principal_point_offset_y` 0.2: along (0, -0.2, 1) (the
    /// half-height is 0.5: 0.2 of the image height down). Values printed by `sample_ray`.
    #[test]
    fn principal_point_offset_as_mitsuba() {
        let mut f = CameraFrame::look_at(Vec3::ZERO, -Vec3::Z, Vec3::Y, 90.0, FovAxis::X);
        f.principal_point_offset = (0.1, 0.0);
        let d = PinholeCamera::new(&f, 200, 100).direction(100.0, 50.0);
        assert_relative_eq!(d.x / -d.z, 0.2, max_relative = 1e-5);
        let d = PinholeCamera::new(&f, 200, 100).direction(0.0, 0.0);
        assert_relative_eq!(d.x / -d.z, -0.8, max_relative = 1e-5);
        f.principal_point_offset = (0.0, 0.2);
        let d = PinholeCamera::new(&f, 200, 100).direction(0.0, 0.0);
        assert_relative_eq!(d.y / -d.z, 0.3, max_relative = 1e-5);
        assert_relative_eq!(d.x / -d.z, -1.0, max_relative = 1e-5);
    }

    /// `sample_direction` inverts `ray`: a point along the ray through (x, y) lands at (x, y),
    /// with a principal point offset too; and the importance integrates to 1 over the
    /// directions (uniform directions, 4π weight distance^2 on average).
    #[test]
    fn sample_direction_inverts_the_ray_and_integrates_to_one() {
        let mut f = CameraFrame::look_at(
            Vec3::new(0.5, 1.0, 3.0),
            Vec3::new(0.0, 0.5, 0.0),
            Vec3::Y,
            50.0,
            FovAxis::X,
        );
        f.principal_point_offset = (0.05, -0.1);
        let c = PinholeCamera::new(&f, 64, 48);
        for (x, y) in [(0.5, 0.5), (32.0, 24.0), (63.2, 1.7), (10.0, 47.0)] {
            let r = c.ray(x, y);
            let s = c.sample_direction(r.at(2.5)).unwrap();
            assert_relative_eq!(s.film.0, x, epsilon = 1e-3);
            assert_relative_eq!(s.film.1, y, epsilon = 1e-3);
            assert_eq!(s.point, f.eye);
            let inf = c.sample_infinite(r.dir).unwrap();
            assert_relative_eq!(inf.weight, s.weight * 2.5 * 2.5, max_relative = 1e-4);
        }
        let mut rng = crate::sampling::SampleRng::new(1, 2, 3, 4);
        let n = 400_000;
        let mut sum = 0.0f64;
        for _ in 0..n {
            let d = crate::sampling::warp::uniform_sphere((rng.next_f32(), rng.next_f32()));
            if let Some(s) = c.sample_direction(f.eye + 3.0 * d) {
                sum += (s.weight * 9.0) as f64 * 4.0 * std::f64::consts::PI;
            }
        }
        assert_relative_eq!(sum / n as f64, 1.0, max_relative = 0.02);
    }

    #[test]
    fn up_vector_need_not_be_orthogonal() {
        let frame = |up| CameraFrame::look_at(Vec3::ZERO, -Vec3::Z, up, 60.0, FovAxis::Y);
        let a = PinholeCamera::new(&frame(Vec3::new(0.0, 1.0, 0.7)), 10, 10);
        let b = PinholeCamera::new(&frame(Vec3::Y), 10, 10);
        assert!((a.ray(1.0, 2.0).dir - b.ray(1.0, 2.0).dir).length() < 1e-6);
    }
}
