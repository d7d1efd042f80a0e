//! The pinhole perspective camera.

use crate::geometry::Ray;
use glam::Vec3;

/// Which image axis the field of view spans.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FovAxis {
    /// Horizontal (Mitsuba's default).
    X,
    /// Vertical (the usual choice of OpenGL-style cameras and of our TOML scenes).
    Y,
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
}

impl PinholeCamera {
    /// `fov_degrees` is the full angle along `axis`. The up vector need not be orthogonal to the
    /// viewing direction (it is re-orthogonalised); the scene loader rejects a zero or parallel
    /// up vector and a field of view outside (0, 180).
    pub fn new(
        eye: Vec3,
        look_at: Vec3,
        up: Vec3,
        fov_degrees: f32,
        axis: FovAxis,
        width: u32,
        height: u32,
    ) -> Self {
        let forward = (look_at - eye).normalize();
        let right = forward.cross(up).normalize();
        let up = right.cross(forward);
        let t = (0.5 * fov_degrees.to_radians()).tan();
        let aspect = width as f32 / height as f32;
        let (tan_x, tan_y) = match axis {
            FovAxis::X => (t, t / aspect),
            FovAxis::Y => (t * aspect, t),
        };
        PinholeCamera {
            eye,
            forward,
            right,
            up,
            tan_x,
            tan_y,
            width: width as f32,
            height: height as f32,
        }
    }

    /// The camera ray through film position (x, y), in pixels from the top-left corner.
    #[inline]
    pub fn ray(&self, x: f32, y: f32) -> Ray {
        let u = 2.0 * x / self.width - 1.0;
        let v = 1.0 - 2.0 * y / self.height;
        let dir =
            (self.forward + u * self.tan_x * self.right + v * self.tan_y * self.up).normalize();
        Ray::new(self.eye, dir)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn cam(axis: FovAxis) -> PinholeCamera {
        PinholeCamera::new(Vec3::ZERO, -Vec3::Z, Vec3::Y, 90.0, axis, 200, 100)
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
    fn up_vector_need_not_be_orthogonal() {
        let a = PinholeCamera::new(
            Vec3::ZERO,
            -Vec3::Z,
            Vec3::new(0.0, 1.0, 0.7),
            60.0,
            FovAxis::Y,
            10,
            10,
        );
        let b = PinholeCamera::new(Vec3::ZERO, -Vec3::Z, Vec3::Y, 60.0, FovAxis::Y, 10, 10);
        assert!((a.ray(1.0, 2.0).dir - b.ray(1.0, 2.0).dir).length() < 1e-6);
    }
}
