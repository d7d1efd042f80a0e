//! The smooth conductor (Mitsuba's `conductor` with `eta` and `k`): a mirror whose reflectance
//! is the complex Fresnel reflectance of the metal (`optics::fresnel_conductor`).

use super::BsdfSample;
use crate::geometry::Frame;
use crate::optics::{fresnel_conductor, reflect};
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
    /// The fraction reflected for light arriving at cos θ = `cos_theta`.
    #[inline]
    pub fn reflectance(&self, cos_theta: f32) -> Vec3 {
        self.specular * fresnel_conductor(cos_theta, self.eta, self.k)
    }

    #[inline(always)]
    pub fn sample(&self, frame: &Frame, wo: Vec3) -> Option<BsdfSample> {
        BsdfSample::delta(reflect(wo, frame.n), self.reflectance(wo.dot(frame.n)), 1.0)
    }
}
