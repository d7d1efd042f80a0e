//! The smooth conductor (Mitsuba's `conductor` with `eta` and `k`): a mirror whose reflectance
//! is the complex Fresnel reflectance of the metal (`optics::fresnel_conductor`).

use super::{Bsdf, BsdfSample, Mirror};
use crate::geometry::ShadingFrame;
use crate::optics::{fresnel_conductor, reflect};
use crate::params::{Params, SceneError};
use glam::Vec3;

/// A smooth metal: the complex Fresnel reflectance of index `eta` + i `k` (per channel,
/// relative to the outside), times `specular`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Conductor {
    pub eta: Vec3,
    pub k: Vec3,
    pub specular: Vec3,
}

impl Conductor {
    /// Mitsuba's `conductor`: `eta` and `k` (both or neither), `specular_reflectance`
    /// (default 1), and `material`, of which only `"none"` (the default: a perfect mirror,
    /// which is what a conductor without `eta` and `k` is) is supported yet.
    pub fn bsdf_from_params(p: &mut Params) -> Result<Bsdf, SceneError> {
        let material = p.string(&["material"])?;
        let eta = p.color(&["eta"])?;
        let k = p.color(&["k"])?;
        let specular = p.fraction_or(&["specular_reflectance"], Vec3::ONE)?;
        match (eta, k) {
            (Some(eta), Some(k)) => Ok(Bsdf::Conductor(Conductor { eta, k, specular })),
            (None, None) => match material {
                Some((m, loc)) if m != "none" => Err(p.error(
                    &loc,
                    format!("named conductor `{m}` is not supported yet: give `eta` and `k` (or material=\"none\" for a perfect mirror)"),
                )),
                _ => Ok(Bsdf::Mirror(Mirror {
                    reflectance: specular,
                })),
            },
            _ => Err(p.error_at_kind("a conductor needs both `eta` and `k`, or neither")),
        }
    }

    /// The fraction reflected for light arriving at cos θ = `cos_theta`.
    #[inline]
    pub fn reflectance(&self, cos_theta: f32) -> Vec3 {
        self.specular * fresnel_conductor(cos_theta, self.eta, self.k)
    }

    #[inline(always)]
    pub fn sample(&self, frame: &ShadingFrame, wo: Vec3) -> Option<BsdfSample> {
        BsdfSample::delta(reflect(wo, frame.n), self.reflectance(wo.dot(frame.n)), 1.0)
    }
}
