//! The perfect mirror (lecture 4, "Perfect Reflection"; the TOML format's `mirror`, Mitsuba's
//! `conductor` with `material="none"`): all light leaves along ω_r = 2 (ω_o . n) n - ω_o,
//! scaled by the reflectance.

use super::BsdfSample;
use crate::geometry::ShadingFrame;
use crate::optics::reflect;
use crate::params::{Params, SceneError};
use glam::Vec3;

/// A mirror reflecting the fraction `reflectance` of the light.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Mirror {
    pub reflectance: Vec3,
}

impl Mirror {
    /// `reflectance` (default 1).
    pub fn from_params(p: &mut Params) -> Result<Self, SceneError> {
        Ok(Mirror {
            reflectance: p.fraction_or(&["reflectance"], Vec3::ONE)?,
        })
    }

    #[inline(always)]
    pub fn sample(&self, frame: &ShadingFrame, wo: Vec3) -> Option<BsdfSample> {
        BsdfSample::delta(reflect(wo, frame.n), self.reflectance, 1.0)
    }
}
