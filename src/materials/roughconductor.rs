//! The rough conductor (Mitsuba's `roughconductor`): a metal whose surface is a distribution
//! of mirror microfacets ([`super::microfacet`]), f = F(ω_i . m) D(m) G(ω_i, ω_o, m) /
//! (4 cos θ_i cos θ_o) with m the half vector (Walter et al. 2007, eq. 20), sampled by drawing
//! m (the normals visible from ω_o, or the whole distribution) and reflecting ω_o in it.
//!
//! Evaluated in the local shading frame: anisotropic roughness runs along its tangents (the
//! frame's own, not yet the surface's dp/du).

use super::microfacet::Microfacet;
use super::BsdfSample;
use crate::geometry::ShadingFrame;
use crate::optics::fresnel_conductor;
use crate::params::{Params, SceneError};
use glam::Vec3;

/// A rough metal of complex index `eta` + i `k` (per channel; `None` for Mitsuba's
/// `material="none"`, a perfect reflector), times `specular`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RoughConductor {
    pub distribution: Microfacet,
    pub eta_k: Option<(Vec3, Vec3)>,
    pub specular: Vec3,
}

impl RoughConductor {
    /// The parameters a scene may texture (slots of [`RoughConductor::set_textured`]).
    pub const TEXTURED: &'static [&'static str] =
        &["alpha", "alpha_u", "alpha_v", "specular_reflectance"];

    /// Sets textured parameter `slot` to its value at a hit (a roughness map's value is
    /// kept above the distribution's lower limit).
    #[inline]
    pub fn set_textured(&mut self, slot: usize, value: Vec3) {
        match self.distribution.with_textured_alpha(slot, value.x) {
            Some(distribution) => self.distribution = distribution,
            None => self.specular = value,
        }
    }

    /// Mitsuba's parameters: those of the distribution ([`Microfacet::from_params`]:
    /// `distribution`, beckmann by default, `alpha` 0.1 or both `alpha_u` and `alpha_v`,
    /// `sample_visible` true; Mitsuba 3.9.1's `roughconductor.cpp` reads them alike), `eta`
    /// and `k` or one of Mitsuba's named metals as `material` (neither, or
    /// `material="none"`, the default, reflects all), and `specular_reflectance` (default 1).
    pub fn from_params(p: &mut Params) -> Result<Self, SceneError> {
        let distribution = Microfacet::from_params(p)?;
        let eta_k = super::conductor::eta_k_from_params(p)?;
        Ok(RoughConductor {
            distribution,
            eta_k,
            specular: p.fraction_or(&["specular_reflectance"], Vec3::ONE)?,
        })
    }

    /// The Fresnel reflectance for light arriving at cos θ = `cos` to the microfacet.
    #[inline]
    fn fresnel(&self, cos: f32) -> Vec3 {
        match self.eta_k {
            Some((eta, k)) => self.specular * fresnel_conductor(cos, eta, k),
            None => self.specular,
        }
    }

    /// f in local coordinates (both directions above the surface).
    fn eval_local(&self, wo: Vec3, wi: Vec3) -> Vec3 {
        if wo.z <= 0.0 || wi.z <= 0.0 {
            return Vec3::ZERO;
        }
        let m = (wo + wi).normalize();
        let d = &self.distribution;
        let value = d.d(m) * d.g(wi, wo, m) / (4.0 * wi.z * wo.z);
        self.fresnel(wi.dot(m)) * value
    }

    /// The density of `sample`'s directions in local coordinates: the normal's, times the
    /// Jacobian of reflection 1 / (4 |ω_o . m|).
    fn pdf_local(&self, wo: Vec3, wi: Vec3) -> f32 {
        if wo.z <= 0.0 || wi.z <= 0.0 {
            return 0.0;
        }
        let m = (wo + wi).normalize();
        self.distribution.pdf(wo, m) / (4.0 * wo.dot(m).abs())
    }

    pub fn eval(&self, frame: &ShadingFrame, wo: Vec3, wi: Vec3) -> Vec3 {
        let f = frame.frame();
        self.eval_local(f.to_local(wo), f.to_local(wi))
    }

    pub fn pdf(&self, frame: &ShadingFrame, wo: Vec3, wi: Vec3) -> f32 {
        let f = frame.frame();
        self.pdf_local(f.to_local(wo), f.to_local(wi))
    }

    pub fn sample(&self, frame: &ShadingFrame, wo: Vec3, u: (f32, f32)) -> Option<BsdfSample> {
        let f = frame.frame();
        let wo_l = f.to_local(wo);
        if wo_l.z <= 0.0 {
            return None;
        }
        let (m, pdf_m) = self.distribution.sample(wo_l, u);
        let wi_l = 2.0 * wo_l.dot(m) * m - wo_l;
        if wi_l.z <= 0.0 || pdf_m <= 0.0 {
            return None;
        }
        let pdf = pdf_m / (4.0 * wo_l.dot(m).abs());
        let weight = self.eval_local(wo_l, wi_l) * wi_l.z / pdf;
        if !pdf.is_finite() || !weight.is_finite() {
            return None;
        }
        BsdfSample::glossy(f.to_world(wi_l), weight, pdf, 1.0)
    }
}
