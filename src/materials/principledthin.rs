//! The thin principled BSDF (Mitsuba's `principledthin`): the Disney BSDF of B. Burley for a
//! thin, two-sided sheet without an inside ("Extending the Disney BRDF to a BSDF with
//! Integrated Subsurface Scattering", SIGGRAPH 2015 course, section 5.3 and figure 15), with
//! Mitsuba 3.9.1's parameters, defaults and semantics (src/bsdfs/principledthin.cpp and
//! principledhelpers.h, whose formulas are followed here; the code is Snell's, sharing its
//! helpers with [`super::principled`]). Its lobes, with st = `spec_trans` and dt =
//! `diff_trans` / 2:
//! * the specular reflection: anisotropic GGX (α from `roughness`^2 and `anisotropic`, Burley
//!   2012, addendum B), weight st, with Mitsuba's `thin_fresnel`: the dielectric Fresnel of
//!   `eta`, blended by `spec_tint` with a Schlick term of the base colour's hue;
//! * the specular transmission: the sheet does not bend light, so a transmitted direction is
//!   the reflection about a microfacet mirrored to the other side, weight st base_color
//!   (1 - F), of a GGX whose roughness is scaled by 0.65 η - 0.35 (Burley 2015, figure 15);
//! * the diffuse reflection: Burley's diffuse with retro-reflection, blended with the fake
//!   subsurface by `flatness`, plus the sheen, weight (1 - st)(1 - dt);
//! * the diffuse transmission: Lambertian, base_color (1 - st) dt.
//!
//! Sampling (Mitsuba's): a lobe is chosen by `u_lobe` with probabilities proportional to
//! st `specular_reflectance_sampling_rate` / 2, st `specular_transmittance_sampling_rate` / 2,
//! (1 - st)(1 - dt) `diffuse_reflectance_sampling_rate` and (1 - st) dt
//! `diffuse_transmittance_sampling_rate`; the specular lobes draw a visible normal of their GGX
//! for ω_o, the diffuse ones a cosine-weighted direction. The pdf is that mixture's.
//!
//! The sheet is the same from both sides: Mitsuba turns both directions to ω_o's side
//! (negating them), so `front` plays no part. The relative index is 1 across the sheet (no
//! radiance compression).

use super::microfacet::{Microfacet, MicrofacetKind};
use super::principled::{
    alphas, compatible, diffuse_shape, fresnel, hue, reflect, schlick, schlick_r0, schlick_weight,
    sheen_color, weight, weight_up_to,
};
use super::BsdfSample;
use crate::geometry::ShadingFrame;
use crate::params::{Params, SceneError};
use crate::sampling::warp::cosine_hemisphere;
use glam::Vec3;
use std::f32::consts::FRAC_1_PI;

/// The thin Disney BSDF's parameters, as Mitsuba has them (weights in [0, 1], `diff_trans` in
/// [0, 2]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PrincipledThin {
    pub base_color: Vec3,
    pub roughness: f32,
    pub anisotropic: f32,
    pub spec_trans: f32,
    /// The sheet's index of refraction relative to its surroundings.
    pub eta: f32,
    pub spec_tint: f32,
    pub sheen: f32,
    pub sheen_tint: f32,
    pub flatness: f32,
    /// Mitsuba's `diff_trans`, in [0, 2]: half of it is the transmitted share of the diffuse.
    pub diff_trans: f32,
    pub diffuse_reflectance_rate: f32,
    pub specular_reflectance_rate: f32,
    pub specular_transmittance_rate: f32,
    pub diffuse_transmittance_rate: f32,
}

/// The lobe-selection probabilities, summing to 1.
struct LobeProbabilities {
    specular_reflection: f32,
    specular_transmission: f32,
    diffuse_reflection: f32,
    diffuse_transmission: f32,
}

impl PrincipledThin {
    /// The parameters a scene may texture (slots of [`PrincipledThin::set_textured`]), as
    /// Mitsuba's `props.texture` reads them.
    pub const TEXTURED: &'static [&'static str] = &[
        "base_color",
        "roughness",
        "anisotropic",
        "spec_trans",
        "eta",
        "spec_tint",
        "sheen",
        "sheen_tint",
        "flatness",
        "diff_trans",
    ];

    /// Sets textured parameter `slot` to its value at a hit.
    #[inline]
    pub fn set_textured(&mut self, slot: usize, value: Vec3) {
        let x = value.x;
        match slot {
            0 => self.base_color = value,
            1 => self.roughness = x,
            2 => self.anisotropic = x,
            3 => self.spec_trans = x,
            4 => self.eta = x,
            5 => self.spec_tint = x,
            6 => self.sheen = x,
            7 => self.sheen_tint = x,
            8 => self.flatness = x,
            _ => self.diff_trans = x,
        }
    }

    /// Mitsuba's parameters and defaults: `base_color` (0.5), `roughness` (0.5),
    /// `anisotropic`, `spec_trans`, `spec_tint`, `sheen`, `sheen_tint`, `flatness` (all 0, all
    /// in [0, 1]), `diff_trans` (0, in [0, 2]), `eta` (1.5); the sampling rates
    /// `diffuse_reflectance_sampling_rate`, `specular_reflectance_sampling_rate`,
    /// `specular_transmittance_sampling_rate`, `diffuse_transmittance_sampling_rate` (all 1).
    pub fn from_params(p: &mut Params) -> Result<Self, SceneError> {
        Ok(PrincipledThin {
            base_color: p.fraction_or(&["base_color"], Vec3::splat(0.5))?,
            roughness: weight(p, "roughness", 0.5)?,
            anisotropic: weight(p, "anisotropic", 0.0)?,
            spec_trans: weight(p, "spec_trans", 0.0)?,
            eta: p.positive_or(&["eta"], 1.5)?,
            spec_tint: weight(p, "spec_tint", 0.0)?,
            sheen: weight(p, "sheen", 0.0)?,
            sheen_tint: weight(p, "sheen_tint", 0.0)?,
            flatness: weight(p, "flatness", 0.0)?,
            diff_trans: weight_up_to(p, "diff_trans", 0.0, 2.0)?,
            diffuse_reflectance_rate: p
                .non_negative_or(&["diffuse_reflectance_sampling_rate"], 1.0)?,
            specular_reflectance_rate: p
                .non_negative_or(&["specular_reflectance_sampling_rate"], 1.0)?,
            specular_transmittance_rate: p
                .non_negative_or(&["specular_transmittance_sampling_rate"], 1.0)?,
            diffuse_transmittance_rate: p
                .non_negative_or(&["diffuse_transmittance_sampling_rate"], 1.0)?,
        })
    }

    /// Mitsuba's defaults (for tests).
    pub fn new() -> Self {
        PrincipledThin {
            base_color: Vec3::splat(0.5),
            roughness: 0.5,
            anisotropic: 0.0,
            spec_trans: 0.0,
            eta: 1.5,
            spec_tint: 0.0,
            sheen: 0.0,
            sheen_tint: 0.0,
            flatness: 0.0,
            diff_trans: 0.0,
            diffuse_reflectance_rate: 1.0,
            specular_reflectance_rate: 1.0,
            specular_transmittance_rate: 1.0,
            diffuse_transmittance_rate: 1.0,
        }
    }

    /// The GGX of the specular reflection.
    #[inline]
    fn reflection_distribution(&self) -> Microfacet {
        let (ax, ay) = alphas(self.roughness, self.anisotropic);
        Microfacet::new(MicrofacetKind::Ggx, ax, ay, true)
    }

    /// The GGX of the specular transmission: roughness scaled by 0.65 η - 0.35 (Burley 2015,
    /// figure 15), the sheet's two interfaces as one.
    #[inline]
    fn transmission_distribution(&self) -> Microfacet {
        let scaled = (0.65 * self.eta - 0.35) * self.roughness;
        let (ax, ay) = alphas(scaled, self.anisotropic);
        Microfacet::new(MicrofacetKind::Ggx, ax, ay, true)
    }

    /// The transmitted share of the diffuse, dt = `diff_trans` / 2.
    #[inline]
    fn dt(&self) -> f32 {
        0.5 * self.diff_trans
    }

    #[inline]
    fn probabilities(&self) -> LobeProbabilities {
        let (st, dt) = (self.spec_trans, self.dt());
        let specular_reflection = st * self.specular_reflectance_rate * 0.5;
        let specular_transmission = st * self.specular_transmittance_rate * 0.5;
        let diffuse_reflection = self.diffuse_reflectance_rate * (1.0 - st) * (1.0 - dt);
        let diffuse_transmission = self.diffuse_transmittance_rate * (1.0 - st) * dt;
        let rcp = 1.0
            / (specular_reflection
                + specular_transmission
                + diffuse_reflection
                + diffuse_transmission);
        LobeProbabilities {
            specular_reflection: specular_reflection * rcp,
            specular_transmission: specular_transmission * rcp,
            diffuse_reflection: diffuse_reflection * rcp,
            diffuse_transmission: diffuse_transmission * rcp,
        }
    }

    /// The half vector of ω_o and ω_i mirrored to ω_o's side: a transmission is a reflection
    /// turned to the other side.
    #[inline]
    fn half_vector(wo: Vec3, wi: Vec3) -> Vec3 {
        (wo + Vec3::new(wi.x, wi.y, wi.z.abs())).normalize()
    }

    /// Mitsuba's `thin_fresnel`: the dielectric F blended by `spec_tint` with Schlick's
    /// approximation of R0 = hue(base_color) R0(η), at cos = ω_o . m.
    #[inline]
    fn thin_fresnel(&self, f_dielectric: f32, cos: f32) -> Vec3 {
        let tinted = if self.spec_tint > 0.0 {
            schlick(hue(self.base_color) * schlick_r0(self.eta), cos, self.eta)
        } else {
            Vec3::ZERO
        };
        Vec3::splat(f_dielectric) + (tinted - Vec3::splat(f_dielectric)) * self.spec_tint
    }

    /// f (without the cosine) with both directions turned to ω_o's side (`wo.z` > 0), as
    /// Mitsuba's `eval` divided by |cos θ_i|.
    pub fn eval_local(&self, wo: Vec3, wi: Vec3) -> Vec3 {
        let (cos_o, cos_i) = (wo.z, wi.z);
        if cos_o <= 0.0 || cos_i == 0.0 {
            return Vec3::ZERO;
        }
        let (st, dt) = (self.spec_trans, self.dt());
        let reflect = cos_i > 0.0;
        let wh = Self::half_vector(wo, wi);
        let mut value = Vec3::ZERO;
        if st > 0.0 {
            let (f_dielectric, _, _, _) = fresnel(wo.dot(wh), self.eta);
            // both lobes: st F D G / (4 cos θ_o cos θ_i), the transmission's F = 1 - F_dielectric
            let lobe = |dist: Microfacet| {
                st * dist.d(wh) * dist.g(wo, wi, wh) / (4.0 * cos_o * cos_i.abs())
            };
            if reflect && compatible(wh, wo, wi, cos_o, true) {
                value += self.thin_fresnel(f_dielectric, wo.dot(wh))
                    * lobe(self.reflection_distribution());
            } else if !reflect && compatible(wh, wo, wi, cos_o, false) {
                value += self.base_color
                    * ((1.0 - f_dielectric) * lobe(self.transmission_distribution()));
            }
        }
        if reflect && st < 1.0 && dt < 1.0 {
            let cos_d = wh.dot(wi);
            let shape = diffuse_shape(self.roughness, self.flatness, cos_o, cos_i, cos_d);
            let mut diffuse = self.base_color * (FRAC_1_PI * shape);
            if self.sheen > 0.0 {
                diffuse += sheen_color(self.base_color, self.sheen_tint)
                    * (self.sheen * schlick_weight(cos_d.abs()));
            }
            value += diffuse * ((1.0 - st) * (1.0 - dt));
        } else if !reflect && st < 1.0 && dt > 0.0 {
            value += self.base_color * ((1.0 - st) * dt * FRAC_1_PI);
        }
        value
    }

    /// The density of [`PrincipledThin::sample_local`]'s directions (`wo.z` > 0).
    pub fn pdf_local(&self, wo: Vec3, wi: Vec3) -> f32 {
        let (cos_o, cos_i) = (wo.z, wi.z);
        if cos_o <= 0.0 {
            return 0.0;
        }
        let prob = self.probabilities();
        let reflect = cos_i > 0.0;
        let refract = cos_i < 0.0;
        let mut pdf = 0.0;
        if self.spec_trans > 0.0 {
            let wh = Self::half_vector(wo, wi);
            // dω_h / dω_i of the reflection about wh (of ω_i turned to ω_o's side)
            let jacobian = (1.0 / (4.0 * Vec3::new(wi.x, wi.y, cos_i.abs()).dot(wh))).abs();
            if reflect && compatible(wh, wo, wi, cos_o, true) {
                pdf += prob.specular_reflection
                    * self.reflection_distribution().pdf(wo, wh)
                    * jacobian;
            } else if refract && compatible(wh, wo, wi, cos_o, false) {
                pdf += prob.specular_transmission
                    * self.transmission_distribution().pdf(wo, wh)
                    * jacobian;
            }
        }
        if reflect {
            pdf += prob.diffuse_reflection * cos_i * FRAC_1_PI;
        } else if refract {
            pdf += prob.diffuse_transmission * -cos_i * FRAC_1_PI;
        }
        pdf
    }

    /// A direction ω_i for ω_o (both turned to ω_o's side, `wo.z` > 0), with `u` for the
    /// normal or the cosine-weighted direction and `u_lobe` for the lobe (Mitsuba's `sample`).
    pub fn sample_local(&self, wo: Vec3, u: (f32, f32), u_lobe: f32) -> Option<Vec3> {
        let cos_o = wo.z;
        if cos_o <= 0.0 {
            return None;
        }
        let prob = self.probabilities();
        let specular_end = prob.specular_reflection + prob.specular_transmission;
        if u_lobe < prob.specular_reflection {
            let (m, _) = self.reflection_distribution().sample(wo, u);
            let wi = reflect(wo, m);
            (wi.z > 0.0 && compatible(m, wo, wi, cos_o, true)).then_some(wi)
        } else if u_lobe < specular_end {
            // the reflection about m, turned to the other side: the sheet does not bend light
            let (m, _) = self.transmission_distribution().sample(wo, u);
            let r = reflect(wo, m);
            let wi = Vec3::new(r.x, r.y, -r.z);
            (wi.z < 0.0 && compatible(m, wo, wi, cos_o, false)).then_some(wi)
        } else if u_lobe < specular_end + prob.diffuse_reflection {
            Some(cosine_hemisphere(u))
        } else if prob.diffuse_transmission > 0.0 {
            // Mitsuba negates the whole cosine-weighted direction
            Some(-cosine_hemisphere(u))
        } else {
            None
        }
    }

    /// The local frame turned to ω_o's side: Mitsuba negates both directions when ω_o is below
    /// the surface (`mulsign`), which, as every lobe is symmetric under a half turn about the
    /// normal, gives the value of the z mirror.
    #[inline(always)]
    fn side(wo: Vec3) -> f32 {
        if wo.z < 0.0 {
            -1.0
        } else {
            1.0
        }
    }

    #[inline(never)]
    pub fn eval(&self, frame: &ShadingFrame, wo: Vec3, wi: Vec3) -> Vec3 {
        let f = frame.frame();
        let (wo, wi) = (f.to_local(wo), f.to_local(wi));
        let s = Self::side(wo);
        self.eval_local(wo * s, wi * s)
    }

    #[inline(never)]
    pub fn pdf(&self, frame: &ShadingFrame, wo: Vec3, wi: Vec3) -> f32 {
        let f = frame.frame();
        let (wo, wi) = (f.to_local(wo), f.to_local(wi));
        let s = Self::side(wo);
        self.pdf_local(wo * s, wi * s)
    }

    #[inline(never)]
    pub fn sample(
        &self,
        frame: &ShadingFrame,
        wo: Vec3,
        u: (f32, f32),
        u_lobe: f32,
    ) -> Option<BsdfSample> {
        let f = frame.frame();
        let wo = f.to_local(wo);
        let s = Self::side(wo);
        let wo = wo * s;
        let wi = self.sample_local(wo, u, u_lobe)?;
        let pdf = self.pdf_local(wo, wi);
        if pdf.is_nan() || pdf <= 0.0 {
            return None;
        }
        let weight = self.eval_local(wo, wi) * (wi.z.abs() / pdf);
        if !weight.is_finite() {
            return None;
        }
        BsdfSample::glossy(f.to_world(wi * s), weight, pdf, 1.0)
    }

    /// The albedo AOV: the base colour, as Mitsuba's `eval_diffuse_reflectance`.
    pub fn diffuse_reflectance(&self) -> Vec3 {
        self.base_color
    }
}

impl Default for PrincipledThin {
    fn default() -> Self {
        Self::new()
    }
}
