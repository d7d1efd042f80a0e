//! The rough dielectric (Mitsuba's `roughdielectric`): a transparent interface whose surface
//! is a distribution of smooth dielectric microfacets ([`super::microfacet`]), after B. Walter,
//! S. Marschner, H. Li, K. Torrance, "Microfacet Models for Refraction through Rough
//! Surfaces", EGSR 2007, as Mitsuba 3.9.1 implements it (`src/bsdfs/roughdielectric.cpp`).
//!
//! With η = η_t / η_i the index of ω_i's side (if it crossed) over ω_o's, and the generalized
//! half vector m = ±(ω_o + η ω_i) turned to the macrosurface normal (Walter, eq. 16; for
//! reflection η = 1):
//! * reflection: f_r = F(ω_o . m) D(m) G(ω_i, ω_o, m) / (4 |cos θ_i| |cos θ_o|) (eq. 20);
//! * transmission: f_t = (1 - F) D G |ω_i . m| |ω_o . m| / (|cos θ_i| |cos θ_o|
//!   (ω_o . m + η ω_i . m)^2): Walter's eq. 21 times 1/η^2, the radiance crossing the
//!   interface compressed as Mitsuba's radiance mode has it (the same convention as
//!   [`super::dielectric`]). So f(ω_o, ω_i) / η_o^2 = f(ω_i, ω_o) / η_i^2, with η_o and η_i
//!   the indices on the sides of ω_o and ω_i.
//!
//! Sampled as Mitsuba does: a normal m drawn (the normals visible from ω_o, or the whole
//! distribution with Walter's roughness widened by 1.2 - 0.2 sqrt(cos θ_o), section 5.3),
//! then reflection in m with probability F(ω_o . m), else refraction through it. The density
//! of ω_i is that of m times the Jacobian |∂ω_m / ∂ω_i|: 1 / (4 |ω_i . m|) for reflection
//! (eq. 14), η^2 |ω_i . m| / (ω_o . m + η ω_i . m)^2 for refraction (eq. 17).
//!
//! Evaluated in the local shading frame, whose normal is on ω_o's side; `front` tells
//! whether that side is the outside, which gives η.

use super::microfacet::Microfacet;
use super::BsdfSample;
use crate::geometry::ShadingFrame;
use crate::optics::{fresnel_dielectric, refract};
use crate::params::{Params, SceneError};
use glam::Vec3;

/// A rough transparent interface of relative index `eta` (inside over outside).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RoughDielectric {
    pub distribution: Microfacet,
    /// Index of refraction of the inside relative to the outside (where the normal points).
    pub eta: f32,
    /// Factors of the reflected and the transmitted light (1 = physical).
    pub specular_reflectance: Vec3,
    pub specular_transmittance: Vec3,
}

/// Whether ω_i is reflected (on ω_o's side) or transmitted, and the half vector of the pair
/// for the relative index `eta` of the crossing: None where no microfacet pairs them (the
/// half vector is not seen from the side of both directions).
#[inline(always)]
fn half_vector(wo: Vec3, wi: Vec3, eta: f32) -> Option<(bool, Vec3)> {
    if wo.z <= 0.0 || wi.z == 0.0 {
        return None;
    }
    let reflected = wi.z > 0.0;
    let m = (wo + wi * if reflected { 1.0 } else { eta }).normalize();
    let m = if m.z < 0.0 { -m } else { m };
    // the facet must face ω_o, and ω_i must be on the side of it that its own side sees (G1
    // is zero otherwise, and so is the density: Mitsuba's `pdf` filters the same cases)
    if !(m.is_finite() && wo.dot(m) > 0.0 && wi.dot(m) * wi.z > 0.0) {
        return None;
    }
    Some((reflected, m))
}

impl RoughDielectric {
    /// The parameters a scene may texture (slots of [`RoughDielectric::set_textured`]).
    pub const TEXTURED: &'static [&'static str] = &[
        "alpha",
        "alpha_u",
        "alpha_v",
        "specular_reflectance",
        "specular_transmittance",
    ];

    /// Sets textured parameter `slot` to its value at a hit (a roughness map's value is
    /// kept above the distribution's lower limit).
    #[inline]
    pub fn set_textured(&mut self, slot: usize, value: Vec3) {
        if let Some(distribution) = self.distribution.with_textured_alpha(slot, value.x) {
            self.distribution = distribution;
        } else if slot == 3 {
            self.specular_reflectance = value;
        } else {
            self.specular_transmittance = value;
        }
    }

    /// Mitsuba's parameters: those of the distribution ([`Microfacet::from_params`]:
    /// `distribution`, beckmann by default, `alpha` 0.1 or `alpha_u` and `alpha_v`,
    /// `sample_visible` true), `int_ior` and `ext_ior` (numbers or Mitsuba's names; default
    /// `bk7` in `air`, which must differ), `specular_reflectance` and `specular_transmittance`
    /// (default 1).
    pub fn from_params(p: &mut Params) -> Result<Self, SceneError> {
        let distribution = Microfacet::from_params(p)?;
        let eta = interface_eta(p)?;
        if eta == 1.0 {
            return Err(p.error_at_kind(
                "the interior and exterior indices of refraction (`int_ior`, `ext_ior`) must differ",
            ));
        }
        Ok(RoughDielectric {
            distribution,
            eta,
            specular_reflectance: p.fraction_or(&["specular_reflectance"], Vec3::ONE)?,
            specular_transmittance: p.fraction_or(&["specular_transmittance"], Vec3::ONE)?,
        })
    }

    /// η_t / η_i for light crossing from ω_o's side.
    #[inline(always)]
    fn eta_from(&self, front: bool) -> f32 {
        if front {
            self.eta
        } else {
            1.0 / self.eta
        }
    }

    /// The distribution `sample` draws normals from: Walter's widened roughness when it
    /// samples the whole distribution (Mitsuba's "trick by Walter et al."), else the same.
    #[inline(always)]
    fn sampling_distribution(&self, cos_o: f32) -> Microfacet {
        if self.distribution.sample_visible {
            self.distribution
        } else {
            self.distribution.scaled(1.2 - 0.2 * cos_o.abs().sqrt())
        }
    }

    /// f in local coordinates (ω_o above the surface), for the relative index `eta` of the
    /// crossing from ω_o's side.
    fn eval_local(&self, wo: Vec3, wi: Vec3, eta: f32) -> Vec3 {
        let Some((reflected, m)) = half_vector(wo, wi, eta) else {
            return Vec3::ZERO;
        };
        let d = &self.distribution;
        let (cos_om, cos_im) = (wo.dot(m), wi.dot(m));
        let f = fresnel_dielectric(cos_om, 1.0, eta);
        let dg = d.d(m) * d.g(wi, wo, m);
        if reflected {
            self.specular_reflectance * (f * dg / (4.0 * wo.z * wi.z))
        } else {
            let denom = cos_om + eta * cos_im;
            let value =
                (1.0 - f) * dg * (cos_om * cos_im).abs() / (wo.z * wi.z.abs() * denom * denom);
            self.specular_transmittance * value
        }
    }

    /// The density of `sample`'s directions in local coordinates: the normal's, times the
    /// lobe's probability, times the Jacobian of the mapping from m to ω_i.
    fn pdf_local(&self, wo: Vec3, wi: Vec3, eta: f32) -> f32 {
        let Some((reflected, m)) = half_vector(wo, wi, eta) else {
            return 0.0;
        };
        let (cos_om, cos_im) = (wo.dot(m), wi.dot(m));
        let f = fresnel_dielectric(cos_om, 1.0, eta);
        let pdf_m = self.sampling_distribution(wo.z).pdf(wo, m);
        if reflected {
            pdf_m * f / (4.0 * cos_im.abs())
        } else {
            let denom = cos_om + eta * cos_im;
            pdf_m * (1.0 - f) * eta * eta * cos_im.abs() / (denom * denom)
        }
    }

    #[inline(never)]
    pub fn eval(&self, frame: &ShadingFrame, wo: Vec3, wi: Vec3, front: bool) -> Vec3 {
        let f = frame.frame();
        self.eval_local(f.to_local(wo), f.to_local(wi), self.eta_from(front))
    }

    #[inline(never)]
    pub fn pdf(&self, frame: &ShadingFrame, wo: Vec3, wi: Vec3, front: bool) -> f32 {
        let f = frame.frame();
        self.pdf_local(f.to_local(wo), f.to_local(wi), self.eta_from(front))
    }

    /// A normal m from `u`; reflection in it if `u_lobe` < F(ω_o . m), else refraction. The
    /// density and the value are those of `pdf` and `eval` at the direction drawn (from its
    /// half vector, equal to m but for rounding), so that weight = f |cos θ_i| / pdf exactly.
    #[inline(never)]
    pub fn sample(
        &self,
        frame: &ShadingFrame,
        wo: Vec3,
        front: bool,
        u: (f32, f32),
        u_lobe: f32,
    ) -> Option<BsdfSample> {
        let f = frame.frame();
        let wo_l = f.to_local(wo);
        if wo_l.z <= 0.0 {
            return None;
        }
        let eta = self.eta_from(front);
        let (m, pdf_m) = self.sampling_distribution(wo_l.z).sample(wo_l, u);
        let cos_om = wo_l.dot(m);
        if pdf_m <= 0.0 || cos_om <= 0.0 {
            return None;
        }
        let fresnel = fresnel_dielectric(cos_om, 1.0, eta);
        let (wi_l, radiance_scale) = if u_lobe < fresnel {
            let wi_l = 2.0 * cos_om * m - wo_l;
            if wi_l.z <= 0.0 {
                return None;
            }
            (wi_l, 1.0)
        } else {
            // Snell's law through the facet, η_1 / η_2 = 1 / η
            let wi_l = refract(wo_l, m, 1.0 / eta)?;
            if wi_l.z >= 0.0 {
                return None;
            }
            (wi_l.normalize(), 1.0 / (eta * eta))
        };
        let pdf = self.pdf_local(wo_l, wi_l, eta);
        let weight = self.eval_local(wo_l, wi_l, eta) * wi_l.z.abs() / pdf;
        if !(pdf > 0.0 && pdf.is_finite() && weight.is_finite()) {
            return None;
        }
        BsdfSample::glossy(f.to_world(wi_l), weight, pdf, radiance_scale)
    }
}

/// The relative index `int_ior` / `ext_ior` of Mitsuba's transparent interfaces (numbers or
/// Mitsuba's names; default `bk7` in `air`).
pub(crate) fn interface_eta(p: &mut Params) -> Result<f32, SceneError> {
    let int_ior = super::dielectric::ior(p, "int_ior", 1.5046)?;
    let ext_ior = super::dielectric::ior(p, "ext_ior", 1.000277)?;
    Ok(int_ior / ext_ior)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::materials::microfacet::MicrofacetKind;

    fn glass(kind: MicrofacetKind, alpha: f32, visible: bool) -> RoughDielectric {
        RoughDielectric {
            distribution: Microfacet::new(kind, alpha, alpha, visible),
            eta: 1.5,
            specular_reflectance: Vec3::ONE,
            specular_transmittance: Vec3::ONE,
        }
    }

    /// A refracted sample's half vector is the facet it was refracted through, and its
    /// weight carries (η_i / η_t)^2 as its radiance scale.
    #[test]
    fn refraction_through_the_sampled_facet() {
        let frame = ShadingFrame::new(Vec3::Z);
        let wo = Vec3::new(0.5, 0.1, 0.8).normalize();
        let mut rng = crate::sampling::SampleRng::new(5, 0, 0, 0);
        for front in [true, false] {
            let g = glass(MicrofacetKind::Ggx, 0.3, true);
            let (mut reflected, mut refracted) = (0, 0);
            for _ in 0..2000 {
                let u = (rng.next_f32(), rng.next_f32());
                let Some(s) = g.sample(&frame, wo, front, u, rng.next_f32()) else {
                    continue;
                };
                if s.wi.z > 0.0 {
                    reflected += 1;
                    assert_eq!(s.radiance_scale, 1.0);
                } else {
                    refracted += 1;
                    let eta = g.eta_from(front);
                    assert!((s.radiance_scale - 1.0 / (eta * eta)).abs() < 1e-6);
                }
            }
            assert!(
                reflected > 0 && refracted > reflected,
                "{reflected} {refracted}"
            );
        }
    }
}
