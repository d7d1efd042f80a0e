//! The thin lens camera (Mitsuba's `thinlens` sensor, Mitsuba 3.9.1 src/sensors/thinlens.cpp):
//! a perspective camera whose rays leave from a disk, the aperture, instead of a point, which
//! gives depth of field.
//!
//! The pinhole ray of a film position meets the focal plane (the plane at `focus_distance`
//! along the viewing direction, not a sphere) at its focus point; the thin lens ray starts at
//! a point of the aperture disk (radius `aperture_radius`, picked uniformly by the concentric
//! map) and goes through that focus point, so what lies on the focal plane is sharp. The clip
//! planes bound the ray by distance along the viewing direction, as for the pinhole.

use super::{CameraFrame, PinholeCamera, SensorSample};
use crate::geometry::Ray;
use crate::sampling::warp::uniform_disk;
use glam::Vec3;

/// A thin lens camera for one image size.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ThinLensCamera {
    /// The pinhole camera at the lens centre, for the directions of the film positions.
    pinhole: PinholeCamera,
    forward: Vec3,
    right: Vec3,
    up: Vec3,
    aperture_radius: f32,
    focus_distance: f32,
    near: f32,
    far: f32,
}

impl ThinLensCamera {
    /// The camera of `frame` with a lens of `aperture_radius` focused at `focus_distance`,
    /// for a `width` x `height` image.
    pub fn new(
        frame: &CameraFrame,
        aperture_radius: f32,
        focus_distance: f32,
        width: u32,
        height: u32,
    ) -> Self {
        ThinLensCamera {
            pinhole: PinholeCamera::new(frame, width, height),
            forward: frame.forward,
            right: frame.right,
            up: frame.up,
            aperture_radius,
            focus_distance,
            near: frame.near_clip,
            far: frame.far_clip,
        }
    }

    /// The point of the focal plane that film position (x, y) sees sharply.
    #[inline]
    pub fn focus_point(&self, x: f32, y: f32) -> Vec3 {
        let d = self.pinhole.direction(x, y);
        self.pinhole.eye + d * (self.focus_distance / d.dot(self.forward))
    }

    /// The ray through film position (x, y) from the point of the aperture that `lens` in
    /// [0, 1)^2 picks (its centre for (0.5, 0.5)).
    #[inline]
    pub fn ray(&self, x: f32, y: f32, lens: (f32, f32)) -> Ray {
        let (a, b) = uniform_disk(lens);
        let origin = self.pinhole.eye
            + (self.aperture_radius * a) * self.right
            + (self.aperture_radius * b) * self.up;
        let dir = (self.focus_point(x, y) - origin).normalize();
        let cos = dir.dot(self.forward);
        let mut ray = Ray::new(origin, dir);
        ray.t_min = self.near / cos;
        ray.t_max = self.far / cos;
        ray
    }
}

impl ThinLensCamera {
    /// The camera seen from the scene point `p` through the point of the aperture that
    /// `lens` picks (uniformly by area): where `p` lands on the film (the focal plane point
    /// the ray from the lens point through `p` reaches, projected through the lens centre)
    /// and the weight 1 / (A cos^3 θ distance^2), θ and the distance those of the ray from
    /// the lens point. That is W_e G / pdf_lens with W_e = 1 / (A π r^2 cos^4 θ) (pbrt-v4
    /// section 5.4.1, `PerspectiveCamera::We`), as Mitsuba 3.9.1 src/sensors/thinlens.cpp
    /// `sample_direction` weighs it. `None` outside the film or the clip planes.
    #[inline]
    pub fn sample_direction(&self, p: Vec3, lens: (f32, f32)) -> Option<SensorSample> {
        let (a, b) = uniform_disk(lens);
        let origin = self.pinhole.eye
            + (self.aperture_radius * a) * self.right
            + (self.aperture_radius * b) * self.up;
        if !self
            .pinhole
            .within_clip((p - self.pinhole.eye).dot(self.forward))
        {
            return None;
        }
        let local = p - origin;
        let dist2 = local.length_squared();
        let dist = dist2.sqrt();
        let cos = local.dot(self.forward) / dist;
        if cos.is_nan() || cos <= 0.0 {
            return None;
        }
        let focus = origin + local * (self.focus_distance / (cos * dist));
        let film = self.pinhole.film_position(focus - self.pinhole.eye)?;
        Some(SensorSample {
            film,
            point: origin,
            weight: 1.0 / (self.pinhole.plane_area() * cos * cos * cos * dist2),
        })
    }

    /// The camera seen from infinitely far along the unit direction `dir`, through the point
    /// of the aperture that `lens` picks: where the parallel rays along -`dir` focus on the
    /// film, and the weight 1 / (A cos^3 θ) (the limit of [`Self::sample_direction`] times
    /// distance^2).
    #[inline]
    pub fn sample_infinite(&self, dir: Vec3, lens: (f32, f32)) -> Option<SensorSample> {
        let (a, b) = uniform_disk(lens);
        let origin = self.pinhole.eye
            + (self.aperture_radius * a) * self.right
            + (self.aperture_radius * b) * self.up;
        let cos = dir.dot(self.forward);
        if cos.is_nan() || cos <= 0.0 {
            return None;
        }
        let focus = origin + dir * (self.focus_distance / cos);
        let film = self.pinhole.film_position(focus - self.pinhole.eye)?;
        Some(SensorSample {
            film,
            point: origin,
            weight: 1.0 / (self.pinhole.plane_area() * cos * cos * cos),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::camera::{Camera, FovAxis, Projection};
    use crate::sampling::SampleRng;
    use approx::assert_relative_eq;

    fn frame() -> CameraFrame {
        let mut f = CameraFrame::look_at(
            Vec3::new(1.0, 2.0, 3.0),
            Vec3::new(1.0, 0.0, 0.0),
            Vec3::Y,
            40.0,
            FovAxis::X,
        );
        f.projection = Projection::ThinLens {
            aperture_radius: 0.3,
            focus_distance: 4.0,
        };
        f.far_clip = 50.0;
        f
    }

    /// All rays of a film position pass through its focus point on the focal plane, start
    /// within the aperture disk, and the lens centre gives the pinhole ray.
    #[test]
    fn rays_of_a_pixel_meet_at_its_focus_point() {
        let f = frame();
        let Camera::ThinLens(c) = Camera::new(&f, 160, 120) else {
            panic!("not a thin lens")
        };
        let pinhole = PinholeCamera::new(&f, 160, 120);
        let mut rng = SampleRng::new(3, 0, 0, 0);
        for (x, y) in [(80.0, 60.0), (3.5, 110.25), (150.0, 7.0)] {
            let focus = c.focus_point(x, y);
            // on the focal plane
            assert_relative_eq!((focus - f.eye).dot(f.forward), 4.0, epsilon = 1e-5);
            let centre = c.ray(x, y, (0.5, 0.5));
            assert_eq!(centre.origin, f.eye);
            assert!((centre.dir - pinhole.ray(x, y).dir).length() < 1e-6);
            for _ in 0..100 {
                let r = c.ray(x, y, (rng.next_f32(), rng.next_f32()));
                let off = r.origin - f.eye;
                assert!(off.dot(f.forward).abs() < 1e-6 && off.length() <= 0.3 + 1e-6);
                // the ray reaches the focus point: the distance of the point from the ray
                let to = focus - r.origin;
                assert!((to - to.dot(r.dir) * r.dir).length() < 1e-5 * to.length());
                // the clip planes are distances along the viewing direction
                assert_relative_eq!(
                    (r.at(r.t_max) - r.origin).dot(f.forward),
                    f.far_clip,
                    max_relative = 1e-5
                );
            }
        }
    }

    /// `sample_direction` inverts `ray` for every lens point: a point along the ray through
    /// (x, y) from a lens point lands at (x, y) through that lens point, on the focal plane
    /// and off it.
    #[test]
    fn sample_direction_inverts_the_ray() {
        let f = frame();
        let Camera::ThinLens(c) = Camera::new(&f, 160, 120) else {
            panic!("not a thin lens")
        };
        let mut rng = SampleRng::new(5, 0, 0, 0);
        for (x, y) in [(80.0, 60.0), (3.5, 110.25), (150.0, 7.0)] {
            for t in [2.0, 4.3, 9.0] {
                let lens = (rng.next_f32(), rng.next_f32());
                let r = c.ray(x, y, lens);
                let s = c.sample_direction(r.at(t), lens).unwrap();
                assert_relative_eq!(s.film.0, x, epsilon = 2e-3);
                assert_relative_eq!(s.film.1, y, epsilon = 2e-3);
                assert!((s.point - r.origin).length() < 1e-5);
            }
        }
    }

    /// The aperture is sampled uniformly: the mean squared distance from the lens centre is
    /// r^2 / 2.
    #[test]
    fn aperture_is_uniform_over_the_disk() {
        let Camera::ThinLens(c) = Camera::new(&frame(), 160, 120) else {
            panic!("not a thin lens")
        };
        let mut rng = SampleRng::new(9, 0, 0, 0);
        let n = 100_000;
        let mut sum = 0.0f64;
        for _ in 0..n {
            let r = c.ray(80.0, 60.0, (rng.next_f32(), rng.next_f32()));
            sum += (r.origin - frame().eye).length_squared() as f64;
        }
        assert_relative_eq!(sum / n as f64, 0.09 / 2.0, max_relative = 0.01);
    }
}
