//! Cameras: where the rays of each pixel come from.
//!
//! | kind | file | Mitsuba plugin |
//! | --- | --- | --- |
//! | pinhole perspective (`fov`, `fov_axis`, clip planes, principal point offset) | [`pinhole`] | `perspective` |
//! | orthographic (extent from the `to_world` scale) | [`orthographic`] | `orthographic` |
//! | thin lens (`aperture_radius`, `focus_distance`) | [`thinlens`] | `thinlens` |
//!
//! A scene describes its camera as a [`CameraFrame`] (where it is, where it looks, its
//! [`Projection`]); [`Camera::new`] makes the camera of one image size from it.

pub mod orthographic;
pub mod pinhole;
pub mod thinlens;

use crate::geometry::Ray;
use glam::Vec3;
pub use orthographic::OrthographicCamera;
pub use pinhole::{CameraFrame, FovAxis, PinholeCamera};
pub use thinlens::ThinLensCamera;

/// How a camera turns film positions into rays, beside its frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Projection {
    /// Through a pinhole at the eye ([`PinholeCamera`]).
    Perspective,
    /// Parallel rays along the viewing direction from a film rectangle
    /// ([`OrthographicCamera`]): `scale` holds the lengths of the camera-to-world x, y and z
    /// axes (the image spans x in [-scale.x, scale.x] and y in [-scale.y, scale.y] / aspect,
    /// the near clip plane lies at near_clip * scale.z, as Mitsuba's).
    Orthographic { scale: glam::Vec3 },
    /// Through a disk of radius `aperture_radius` focused on the plane at `focus_distance`
    /// along the viewing direction ([`ThinLensCamera`]).
    ThinLens {
        aperture_radius: f32,
        focus_distance: f32,
    },
}

/// A camera for one image size: one of the kinds, with one delegating `impl`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Camera {
    Pinhole(PinholeCamera),
    Orthographic(OrthographicCamera),
    ThinLens(ThinLensCamera),
}

/// The camera seen from a point of the scene ([`Camera::sample_direction`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SensorSample {
    /// Where the point lands on the film, in pixels from the top-left corner.
    pub film: (f32, f32),
    /// The point of the camera (the eye, or the sampled point of the lens) to trace the
    /// shadow ray to.
    pub point: Vec3,
    /// The camera's importance over the squared distance, divided by the density of the
    /// lens point: what the connection's light is multiplied by (the cosine at the scene
    /// point aside).
    pub weight: f32,
}

impl Camera {
    /// The camera of `frame` for a `width` x `height` image.
    pub fn new(frame: &CameraFrame, width: u32, height: u32) -> Self {
        match frame.projection {
            Projection::Perspective => Camera::Pinhole(PinholeCamera::new(frame, width, height)),
            Projection::Orthographic { scale } => {
                Camera::Orthographic(OrthographicCamera::new(frame, scale, width, height))
            }
            Projection::ThinLens {
                aperture_radius,
                focus_distance,
            } => Camera::ThinLens(ThinLensCamera::new(
                frame,
                aperture_radius,
                focus_distance,
                width,
                height,
            )),
        }
    }

    /// Whether [`Camera::sample_ray`] uses its lens numbers (the others draw none, so their
    /// samples use the same random numbers as before there were lenses).
    #[inline]
    pub fn needs_lens_sample(&self) -> bool {
        matches!(self, Camera::ThinLens(_))
    }

    /// The ray through film position (x, y), in pixels from the top-left corner, and through
    /// the point of the lens that `lens` in [0, 1)^2 picks (where there is a lens).
    ///
    /// The pinhole's ray is computed in the caller's loop, the other kinds' out of line: with
    /// every kind in one match this stayed a call (`#[inline]` or not), which cost the
    /// Cornell box and `lecture.toml` 0.25% of their instructions (cachegrind).
    #[inline(always)]
    pub fn sample_ray(&self, x: f32, y: f32, lens: (f32, f32)) -> Ray {
        match self {
            Camera::Pinhole(c) => c.ray(x, y),
            other => other.sample_ray_out_of_line(x, y, lens),
        }
    }

    /// [`Camera::sample_ray`] of the kinds other than the pinhole.
    #[inline(never)]
    fn sample_ray_out_of_line(&self, x: f32, y: f32, lens: (f32, f32)) -> Ray {
        match self {
            Camera::Pinhole(c) => c.ray(x, y),
            Camera::Orthographic(c) => c.ray(x, y),
            Camera::ThinLens(c) => c.ray(x, y, lens),
        }
    }

    /// The connection from the scene point `p` to the camera, through the point of the lens
    /// that `lens` picks (a thin lens; the others ignore it), for the particle tracer. `None`
    /// where the camera does not see `p`, and for the orthographic camera, which has no
    /// such connection here (the particle tracer refuses it).
    #[inline]
    pub fn sample_direction(&self, p: Vec3, lens: (f32, f32)) -> Option<SensorSample> {
        match self {
            Camera::Pinhole(c) => c.sample_direction(p),
            Camera::Orthographic(_) => None,
            Camera::ThinLens(c) => c.sample_direction(p, lens),
        }
    }

    /// The connection from infinitely far along the unit direction `dir` (a light at
    /// infinity) to the camera, through the point of the lens that `lens` picks: its weight
    /// is per unit solid angle of `dir`. `None` where the camera does not see that direction,
    /// and for the orthographic camera.
    #[inline]
    pub fn sample_infinite(&self, dir: Vec3, lens: (f32, f32)) -> Option<SensorSample> {
        match self {
            Camera::Pinhole(c) => c.sample_infinite(dir),
            Camera::Orthographic(_) => None,
            Camera::ThinLens(c) => c.sample_infinite(dir, lens),
        }
    }

    /// The ray through film position (x, y) and the centre of the lens.
    #[inline]
    pub fn ray(&self, x: f32, y: f32) -> Ray {
        self.sample_ray(x, y, (0.5, 0.5))
    }
}
