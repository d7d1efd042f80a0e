//! The constant environment: radiance arriving from every direction that leaves the scene
//! (Mitsuba's `constant` emitter, the TOML format's `background`), sampled uniformly over the
//! sphere of directions.

use super::EmitterSample;
use crate::params::{Params, SceneError};
use crate::sampling::warp::{uniform_sphere, UNIFORM_SPHERE_PDF};
use glam::Vec3;

/// A constant environment of radiance `radiance`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ConstantEnvironment {
    pub radiance: Vec3,
}

impl ConstantEnvironment {
    /// The density of its direction sampling, 1 / 4π.
    pub const PDF: f32 = UNIFORM_SPHERE_PDF;

    pub fn new(radiance: Vec3) -> Self {
        ConstantEnvironment { radiance }
    }

    /// `radiance` (default 1).
    pub fn from_params(p: &mut Params) -> Result<Self, SceneError> {
        Ok(ConstantEnvironment::new(
            p.color_or(&["radiance"], Vec3::ONE)?,
        ))
    }

    /// The power entering a scene bounded by a sphere of radius `radius`: the irradiance π L
    /// on each point of the sphere times its area 4π r^2 (pbrt-v4's `UniformInfiniteLight::Phi`).
    pub fn power(&self, radius: f32) -> Vec3 {
        let pi = std::f32::consts::PI;
        self.radiance * (pi * 4.0 * pi * radius * radius)
    }

    /// A uniform direction; the shadow ray towards it is unbounded.
    #[inline(always)]
    pub fn sample(&self, choice: f32, u: (f32, f32)) -> EmitterSample {
        EmitterSample {
            wi: uniform_sphere(u),
            target: None,
            radiance: self.radiance,
            pdf: choice * UNIFORM_SPHERE_PDF,
            choice,
        }
    }
}
