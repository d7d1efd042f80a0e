//! The orthographic camera (Mitsuba's `orthographic` sensor, Mitsuba 3.9.1
//! src/sensors/orthographic.cpp): parallel rays along the viewing direction, no perspective.
//!
//! In camera space the film is the rectangle x in [-1, 1], y in [-1/a, 1/a] (a = W / H, the
//! whole film's aspect) on the near clip plane z = near_clip; the camera-to-world transform
//! maps it to the world, so its scale sets the extent: a `<scale x="2.2" y="2.2"/>` before the
//! look-at makes the view 4.4 units wide. Rays start on that plane, go along the world image
//! of +z (normalised) and end after far_clip - near_clip.

use super::CameraFrame;
use crate::geometry::Ray;
use glam::Vec3;

/// An orthographic camera for one image size.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OrthographicCamera {
    /// The film centre on the near clip plane.
    centre: Vec3,
    forward: Vec3,
    /// Half the film's width and height as world vectors, towards the image's right and top.
    half_right: Vec3,
    half_up: Vec3,
    width: f32,
    height: f32,
    t_max: f32,
}

impl OrthographicCamera {
    /// The camera of `frame` whose camera-to-world axes have lengths `scale`, for a
    /// `width` x `height` image.
    pub fn new(frame: &CameraFrame, scale: Vec3, width: u32, height: u32) -> Self {
        let aspect = width as f32 / height as f32;
        OrthographicCamera {
            centre: frame.eye + frame.near_clip * scale.z * frame.forward,
            forward: frame.forward,
            half_right: scale.x * frame.right,
            half_up: (scale.y / aspect) * frame.up,
            width: width as f32,
            height: height as f32,
            t_max: frame.far_clip - frame.near_clip,
        }
    }

    /// The ray through film position (x, y), in pixels from the top-left corner.
    #[inline]
    pub fn ray(&self, x: f32, y: f32) -> Ray {
        let u = 2.0 * x / self.width - 1.0;
        let v = 1.0 - 2.0 * y / self.height;
        let mut ray = Ray::new(
            self.centre + u * self.half_right + v * self.half_up,
            self.forward,
        );
        ray.t_min = 0.0;
        ray.t_max = self.t_max;
        ray
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::camera::{Camera, FovAxis, Projection};
    use approx::assert_relative_eq;

    fn camera() -> Camera {
        let mut f = CameraFrame::look_at(
            Vec3::new(0.0, 0.0, 5.0),
            Vec3::ZERO,
            Vec3::Y,
            45.0,
            FovAxis::X,
        );
        f.projection = Projection::Orthographic {
            scale: Vec3::new(2.0, 3.0, 1.0),
        };
        f.near_clip = 0.5;
        f.far_clip = 100.0;
        Camera::new(&f, 200, 100)
    }

    /// Every ray is parallel to the viewing direction; the film spans [-2, 2] in x and
    /// [-3, 3] / 2 in y (aspect 2), on the near plane.
    #[test]
    fn rays_are_parallel_and_span_the_scaled_film() {
        let c = camera();
        for (x, y) in [(0.0, 0.0), (200.0, 100.0), (37.5, 81.25), (100.0, 50.0)] {
            let r = c.ray(x, y);
            assert_eq!(r.dir, -Vec3::Z);
            assert_relative_eq!(r.origin.z, 4.5);
            assert_relative_eq!(r.origin.x, -2.0 + 4.0 * x / 200.0, epsilon = 1e-6);
            assert_relative_eq!(r.origin.y, 1.5 - 3.0 * y / 100.0, epsilon = 1e-6);
            assert_eq!(r.t_max, 99.5);
        }
        assert!(!c.needs_lens_sample());
    }
}
