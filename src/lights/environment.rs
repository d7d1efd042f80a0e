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
