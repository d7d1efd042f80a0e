//! Smooth plastic (Mitsuba's `plastic`): a diffuse base under a smooth dielectric coating,
//! with the coating's internal scattering accounted for in closed form, as Mitsuba 3.9.1
//! `src/bsdfs/plastic.cpp` has it (the model of its plugin documentation, after Mitsuba 0.5's
//! `plastic`):
//! * a delta reflection at the coating: the Fresnel reflectance F(θ_o) times
//!   `specular_reflectance`;
//! * the light refracted in reaches the diffuse base, and what the base reflects leaves
//!   through the coating, with the share the coating reflects back in bouncing again:
//!   f = R' (1 - F(θ_i)) (1 - F(θ_o)) / (η² π), R' = R / (1 - F_dr) (`nonlinear` false, the
//!   default: the colour of R is kept) or R / (1 - R F_dr) (`nonlinear` true: the geometric
//!   series of the internal bounces, H. W. Jensen et al., "A Practical Model for Subsurface
//!   Light Transport", 2001, and Mitsuba), with F_dr the diffuse Fresnel reflectance of the
//!   coating's inside ([`fresnel_diffuse_reflectance`]).
//!
//! f is symmetric in ω_o and ω_i, so the diffuse part is reciprocal. Sampling picks the
//! delta lobe with probability F(θ_o) w / (F(θ_o) w + (1 - F(θ_o)) (1 - w)), w the specular
//! sampling weight s̄ / (d̄ + s̄) of the reflectances' channel means, else the cosine-weighted
//! hemisphere.

use super::{same_side, BsdfSample};
use crate::geometry::ShadingFrame;
use crate::optics::{fresnel_dielectric, reflect};
use crate::params::{Params, SceneError};
use crate::sampling::warp::{cosine_hemisphere, cosine_hemisphere_pdf};
use glam::Vec3;
use std::f32::consts::FRAC_1_PI;

/// A smooth plastic of relative index `eta` (inside over outside).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Plastic {
    /// R, the base's diffuse reflectance.
    pub diffuse: Vec3,
    /// The factor on the coating's Fresnel reflection (1 for physical realism).
    pub specular: Vec3,
    /// η, the coating's index relative to the outside.
    pub eta: f32,
    /// Whether the internal bounces shift the colour (R / (1 - R F_dr)) or not (R / (1 - F_dr)).
    pub nonlinear: bool,
    /// w = s̄ / (d̄ + s̄), fixed at construction (Mitsuba: from the textures' means).
    pub specular_sampling_weight: f32,
    /// F_dr of the coating seen from inside.
    pub fdr_int: f32,
}

/// The mean over the channels, as Mitsuba's `Texture::mean` of an RGB value.
#[inline]
pub(crate) fn channel_mean(c: Vec3) -> f32 {
    (c.x + c.y + c.z) / 3.0
}

/// The diffuse Fresnel reflectance F_dr of an interface of relative index `eta`: the share of
/// uniformly diffuse light arriving from the side of index 1 that is reflected. By Mitsuba
/// 3.9.1's `fresnel_diffuse_reflectance` (`include/mitsuba/render/fresnel.h`), which picks two
/// fits: for η < 1 the fit of W. G. Egan and T. W. Hilgeman (1973, as Mitsuba cites it), a
/// quadratic in η plus a term in 1/η; for η ≥ 1 the fit of E. d'Eon and G. Irving, "A
/// Quantized-Diffusion Model for Rendering Translucent Materials", SIGGRAPH 2011, a quintic
/// in 1/η. The plastics use it for the coating's inside, F_dr(1/η): Egan and Hilgeman's fit.
pub fn fresnel_diffuse_reflectance(eta: f32) -> f32 {
    let inv = 1.0 / eta;
    if eta < 1.0 {
        -1.4399 * eta * eta + 0.7099 * eta + 0.6681 + 0.0636 * inv
    } else {
        let c = [0.919317, -3.4793, 6.75335, -7.80989, 4.98554, -1.36881];
        c.iter().rev().fold(0.0, |acc, &k| acc * inv + k)
    }
}

/// Mitsuba's `nonlinear` choice: R / (1 - R F) or R / (1 - F).
#[inline(always)]
pub(crate) fn internal_scattering(diffuse: Vec3, reflectance: f32, nonlinear: bool) -> Vec3 {
    if nonlinear {
        diffuse / (Vec3::ONE - diffuse * reflectance)
    } else {
        diffuse / (1.0 - reflectance)
    }
}

/// The IORs (`int_ior`, default polypropylene 1.49; `ext_ior`, default air 1.000277),
/// `diffuse_reflectance` (default 0.5), `specular_reflectance` (default 1) and `nonlinear`
/// (default false) of both plastics: (η, R, s, nonlinear).
pub(crate) fn plastic_params(p: &mut Params) -> Result<(f32, Vec3, Vec3, bool), SceneError> {
    let int_ior = super::dielectric::ior(p, "int_ior", 1.49)?;
    let ext_ior = super::dielectric::ior(p, "ext_ior", 1.000277)?;
    let diffuse = p.fraction_or(&["diffuse_reflectance"], Vec3::splat(0.5))?;
    let specular = p.fraction_or(&["specular_reflectance"], Vec3::ONE)?;
    let nonlinear = p.boolean_or(&["nonlinear"], false)?;
    Ok((int_ior / ext_ior, diffuse, specular, nonlinear))
}

impl Plastic {
    /// The parameters a scene may texture (slots of [`Plastic::set_textured`]).
    pub const TEXTURED: &'static [&'static str] = &["diffuse_reflectance", "specular_reflectance"];

    /// Sets textured parameter `slot` to its value at a hit. The sampling weight stays the
    /// one of construction, as Mitsuba's stays that of the textures' means.
    #[inline]
    pub fn set_textured(&mut self, slot: usize, value: Vec3) {
        match slot {
            0 => self.diffuse = value,
            _ => self.specular = value,
        }
    }

    /// A plastic of relative index `eta`.
    pub fn new(diffuse: Vec3, specular: Vec3, eta: f32, nonlinear: bool) -> Self {
        let (d, s) = (channel_mean(diffuse), channel_mean(specular));
        Plastic {
            diffuse,
            specular,
            eta,
            nonlinear,
            specular_sampling_weight: if d + s > 0.0 { s / (d + s) } else { 0.0 },
            fdr_int: fresnel_diffuse_reflectance(1.0 / eta),
        }
    }

    /// Mitsuba's parameters: `int_ior` (default polypropylene 1.49), `ext_ior` (default air
    /// 1.000277), `diffuse_reflectance` (default 0.5), `specular_reflectance` (default 1),
    /// `nonlinear` (default false).
    pub fn from_params(p: &mut Params) -> Result<Self, SceneError> {
        let (eta, diffuse, specular, nonlinear) = plastic_params(p)?;
        Ok(Plastic::new(diffuse, specular, eta, nonlinear))
    }

    /// F at the coating for light at cos θ = `cos` from outside.
    #[inline(always)]
    fn fresnel(&self, cos: f32) -> f32 {
        fresnel_dielectric(cos, 1.0, self.eta)
    }

    /// The probability of the delta lobe for ω_o at cos θ_o (Fresnel reflectance `f_o`).
    #[inline(always)]
    fn specular_probability(&self, f_o: f32) -> f32 {
        let w = self.specular_sampling_weight;
        let (s, d) = (f_o * w, (1.0 - f_o) * (1.0 - w));
        if s + d > 0.0 {
            s / (s + d)
        } else {
            0.0
        }
    }

    /// The diffuse part f(ω_o, ω_i).
    #[inline(never)]
    pub fn eval(&self, frame: &ShadingFrame, wo: Vec3, wi: Vec3) -> Vec3 {
        if !same_side(frame, wo, wi) {
            return Vec3::ZERO;
        }
        let (f_o, f_i) = (self.fresnel(wo.dot(frame.n)), self.fresnel(wi.dot(frame.n)));
        internal_scattering(self.diffuse, self.fdr_int, self.nonlinear)
            * ((1.0 - f_o) * (1.0 - f_i) * FRAC_1_PI / (self.eta * self.eta))
    }

    /// The density of the diffuse samples: cos θ_i / π times the diffuse lobe's probability.
    #[inline(never)]
    pub fn pdf(&self, frame: &ShadingFrame, wo: Vec3, wi: Vec3) -> f32 {
        if !same_side(frame, wo, wi) {
            return 0.0;
        }
        let ps = self.specular_probability(self.fresnel(wo.dot(frame.n)));
        (1.0 - ps) * cosine_hemisphere_pdf(wi.dot(frame.n))
    }

    /// The delta reflection with its probability (weight F s / its probability), else the
    /// cosine-weighted hemisphere.
    #[inline(never)]
    pub fn sample(
        &self,
        frame: &ShadingFrame,
        wo: Vec3,
        u: (f32, f32),
        u_lobe: f32,
    ) -> Option<BsdfSample> {
        let cos_o = wo.dot(frame.n);
        if cos_o <= 0.0 {
            return None;
        }
        let f_o = self.fresnel(cos_o);
        let ps = self.specular_probability(f_o);
        if u_lobe < ps {
            return BsdfSample::delta(reflect(wo, frame.n), self.specular * (f_o / ps), 1.0);
        }
        let wi = frame.to_world(cosine_hemisphere(u));
        let pdf = self.pdf(frame, wo, wi);
        if pdf <= 0.0 {
            return None;
        }
        let weight = self.eval(frame, wo, wi) * wi.dot(frame.n) / pdf;
        BsdfSample::glossy(wi, weight, pdf, 1.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The fits' values: F_dr(1/1.5) by Egan and Hilgeman's polynomial, F_dr(1.5) by d'Eon and
    /// Irving's, against the closed forms evaluated by hand.
    #[test]
    fn diffuse_fresnel_fits() {
        let e = 1.0 / 1.5f32;
        let egan = -1.4399 * e * e + 0.7099 * e + 0.6681 + 0.0636 * 1.5;
        assert!((fresnel_diffuse_reflectance(e) - egan).abs() < 1e-6);
        // ≈ 0.596 for the inside of glass (Egan and Hilgeman), ≈ 0.092 from outside
        assert!((fresnel_diffuse_reflectance(e) - 0.5968).abs() < 1e-3);
        assert!((fresnel_diffuse_reflectance(1.5) - 0.0918).abs() < 2e-3);
    }
}
