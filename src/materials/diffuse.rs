//! The Lambertian BRDF (Mitsuba's `diffuse`, the TOML format's `diffuse`): f = R / π,
//! sampled by the cosine-weighted hemisphere.

use super::{same_side, BsdfSample};
use crate::geometry::ShadingFrame;
use crate::params::{Params, SceneError};
use crate::sampling::warp::{cosine_hemisphere, cosine_hemisphere_pdf};
use glam::Vec3;
use std::f32::consts::PI;

/// A Lambertian surface of reflectance `reflectance` (per channel, in [0, 1]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Diffuse {
    pub reflectance: Vec3,
}

/// Lambertian BRDF f = R / π: a white (R = 1) surface reflects all the light it receives,
/// since ∫ (1/π) cos θ dω = 1 over the hemisphere.
#[inline]
pub fn diffuse_brdf(reflectance: Vec3) -> Vec3 {
    reflectance / PI
}

impl Diffuse {
    /// The parameters a scene may texture (slots of [`Diffuse::set_textured`]).
    pub const TEXTURED: &'static [&'static str] = &["reflectance"];

    /// Sets textured parameter `slot` to its value at a hit.
    #[inline]
    pub fn set_textured(&mut self, slot: usize, value: Vec3) {
        if slot == 0 {
            self.reflectance = value;
        }
    }

    /// `reflectance` (default 0.5).
    pub fn from_params(p: &mut Params) -> Result<Self, SceneError> {
        Ok(Diffuse {
            reflectance: p.fraction_or(&["reflectance"], Vec3::splat(0.5))?,
        })
    }

    #[inline(always)]
    pub fn eval(&self, frame: &ShadingFrame, wo: Vec3, wi: Vec3) -> Vec3 {
        if !same_side(frame, wo, wi) {
            return Vec3::ZERO;
        }
        diffuse_brdf(self.reflectance)
    }

    /// cos θ / π.
    #[inline(always)]
    pub fn pdf(&self, frame: &ShadingFrame, wo: Vec3, wi: Vec3) -> f32 {
        if !same_side(frame, wo, wi) {
            return 0.0;
        }
        cosine_hemisphere_pdf(wi.dot(frame.n))
    }

    #[inline(always)]
    pub fn sample(&self, frame: &ShadingFrame, wo: Vec3, u: (f32, f32)) -> Option<BsdfSample> {
        // f cos / pdf = (R / π) cos / (cos / π) = R: the weight without the arithmetic (as
        // Mitsuba's `diffuse` returns it), and no division
        let wi = frame.to_world(cosine_hemisphere(u));
        let cos = wi.dot(frame.n);
        if cos <= 0.0 || wo.dot(frame.n) <= 0.0 {
            return None;
        }
        BsdfSample::glossy(wi, self.reflectance, cosine_hemisphere_pdf(cos), 1.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn diffuse_is_r_over_pi() {
        assert_relative_eq!(diffuse_brdf(Vec3::splat(0.5)).x, 0.5 / PI);
        let d = Diffuse {
            reflectance: Vec3::splat(0.5),
        };
        let f = ShadingFrame::new(Vec3::Z);
        assert_relative_eq!(d.eval(&f, Vec3::Z, Vec3::Z).x, 0.5 / PI);
        assert_relative_eq!(d.pdf(&f, Vec3::Z, Vec3::Z), 1.0 / PI);
    }
}
