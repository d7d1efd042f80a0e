//! The normalised Phong model of the lecture's previous class (the TOML format's and, as an
//! extension, Mitsuba XML's `phong`): a Lambertian part, a normalised Phong lobe, and an
//! optional perfect mirror term on top. Sampled by choosing a lobe in proportion to its
//! reflectance.

use super::diffuse::diffuse_brdf;
use super::{luminance, same_side, BsdfSample};
use crate::geometry::{Frame, ShadingFrame};
use crate::optics::reflect;
use crate::params::{Params, SceneError};
use crate::sampling::sincos::sin_cos_turns;
use crate::sampling::warp::{cosine_hemisphere, cosine_hemisphere_pdf};
use glam::Vec3;
use std::f32::consts::{PI, TAU};

/// f = R / π + k_s (n + 2) / (2π) cos^n α, plus `mirror` times the reflected radiance.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Phong {
    /// R, the diffuse reflectance.
    pub diffuse: Vec3,
    /// k_s, the lobe's reflectance at normal incidence.
    pub specular: Vec3,
    /// n, the lobe's exponent.
    pub exponent: f32,
    /// The fraction reflected into the mirror direction (a delta lobe).
    pub mirror: Vec3,
}

/// The normalised Phong lobe f = k_s (n + 2) / (2π) cos^n α, with α the angle between the
/// mirror direction of `wi` and `wo` (all unit vectors, `n` the normal).
///
/// The classic lobe k_s cos^n α of the previous class is not energy conserving; the factor
/// (n + 2) / (2π) makes ∫ f cos θ_i dω_i = k_s at normal incidence (E. Lafortune and
/// Y. Willems, "Using the modified Phong reflectance model for physically based rendering",
/// 1994), so k_s is the lobe's reflectance and k_d + k_s <= 1 conserves energy.
#[inline]
pub fn phong_brdf(specular: Vec3, exponent: f32, wo: Vec3, wi: Vec3, n: Vec3) -> Vec3 {
    let reflected = crate::optics::reflect(wi, n);
    let cos_alpha = reflected.dot(wo).max(0.0);
    specular * ((exponent + 2.0) / (2.0 * PI) * cos_alpha.powf(exponent))
}

impl Phong {
    /// `diffuse_reflectance` (or `diffuse`, default 0.5), `specular_reflectance` (or
    /// `specular`, default 0.2), `exponent` (default 30; Mitsuba 0.6's `phong`), and Snell's
    /// `mirror` (default 0).
    pub fn from_params(p: &mut Params) -> Result<Self, SceneError> {
        Ok(Phong {
            diffuse: p.fraction_or(&["diffuse_reflectance", "diffuse"], Vec3::splat(0.5))?,
            specular: p.fraction_or(&["specular_reflectance", "specular"], Vec3::splat(0.2))?,
            exponent: p.non_negative_or(&["exponent"], 30.0)?,
            mirror: p.fraction_or(&["mirror"], Vec3::ZERO)?,
        })
    }

    /// The probability of choosing the Phong lobe over the diffuse one.
    fn lobe_probability(&self) -> f32 {
        let (d, s) = (luminance(self.diffuse), luminance(self.specular));
        if d + s <= 0.0 {
            0.0
        } else {
            s / (d + s)
        }
    }

    /// The probability of choosing the mirror term: its share of the total reflectance (0
    /// without a mirror term).
    #[inline]
    fn mirror_probability(&self) -> f32 {
        let m = luminance(self.mirror);
        let total = luminance(self.diffuse) + luminance(self.specular) + m;
        if m <= 0.0 || total <= 0.0 {
            0.0
        } else {
            m / total
        }
    }

    /// The lecture's `hasSpecular()`: the mirror term, if there is one.
    pub fn mirror_reflectance(&self) -> Option<Vec3> {
        (self.mirror != Vec3::ZERO).then_some(self.mirror)
    }

    /// f(ω_o, ω_i): the diffuse part and the lobe (the mirror term is a delta lobe).
    #[inline(always)]
    pub fn eval(&self, frame: &ShadingFrame, wo: Vec3, wi: Vec3) -> Vec3 {
        if !same_side(frame, wo, wi) {
            return Vec3::ZERO;
        }
        diffuse_brdf(self.diffuse) + phong_brdf(self.specular, self.exponent, wo, wi, frame.n)
    }

    /// The density of `sample`'s non-delta directions: the mixture of the cosine-weighted
    /// hemisphere and the cos^n α lobe around the mirror direction of ω_o.
    #[inline(always)]
    pub fn pdf(&self, frame: &ShadingFrame, wo: Vec3, wi: Vec3) -> f32 {
        if !same_side(frame, wo, wi) {
            return 0.0;
        }
        let n = frame.n;
        let pm = self.mirror_probability();
        let ps = self.lobe_probability();
        let cos_alpha = reflect(wo, n).dot(wi).max(0.0);
        (1.0 - pm)
            * ((1.0 - ps) * cosine_hemisphere_pdf(wi.dot(n))
                + ps * (self.exponent + 1.0) / TAU * cos_alpha.powf(self.exponent))
    }

    #[inline(always)]
    pub fn sample(
        &self,
        frame: &ShadingFrame,
        wo: Vec3,
        u: (f32, f32),
        u_lobe: f32,
    ) -> Option<BsdfSample> {
        let n = frame.n;
        // the mirror term, chosen with probability pm: weight mirror / pm
        let pm = self.mirror_probability();
        if u_lobe < pm {
            return BsdfSample::delta(reflect(wo, n), self.mirror / pm, 1.0);
        }
        let u_lobe = (u_lobe - pm) / (1.0 - pm);
        let wi = if u_lobe < self.lobe_probability() {
            // cos^n α around the mirror direction of ω_o: cos α = u^(1/(n+1))
            let cos_alpha = u.0.powf(1.0 / (self.exponent + 1.0));
            let sin_alpha = (1.0 - cos_alpha * cos_alpha).max(0.0).sqrt();
            let (sin_phi, cos_phi) = sin_cos_turns(u.1);
            Frame::new(reflect(wo, n)).to_world(Vec3::new(
                sin_alpha * cos_phi,
                sin_alpha * sin_phi,
                cos_alpha,
            ))
        } else {
            frame.to_world(cosine_hemisphere(u))
        };
        let pdf = self.pdf(frame, wo, wi);
        if pdf <= 0.0 {
            return None;
        }
        let weight = self.eval(frame, wo, wi) * wi.dot(n) / pdf;
        BsdfSample::glossy(wi, weight, pdf, 1.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sampling::SampleRng;
    use approx::assert_relative_eq;

    /// The mirror term is sampled too: diffuse 0.3 plus a 0.5 mirror reflects 0.8 of the
    /// light at normal incidence, and the mirror samples go along ω_r.
    #[test]
    fn mirror_term_is_sampled() {
        let bsdf = Phong {
            diffuse: Vec3::splat(0.3),
            specular: Vec3::ZERO,
            exponent: 10.0,
            mirror: Vec3::splat(0.5),
        };
        let frame = ShadingFrame::new(Vec3::Z);
        let n = Vec3::Z;
        let mut rng = SampleRng::new(8, 0, 0, 0);
        let (count, mut sum, mut mirrored) = (100_000, 0.0f64, 0);
        for _ in 0..count {
            let s = bsdf
                .sample(&frame, n, (rng.next_f32(), rng.next_f32()), rng.next_f32())
                .unwrap();
            if s.delta {
                assert_eq!(s.wi, n);
                mirrored += 1;
            }
            sum += s.weight.x as f64;
        }
        assert!(
            (sum / count as f64 - 0.8).abs() < 0.005,
            "{}",
            sum / count as f64
        );
        // chosen with probability 0.5 / 0.8
        assert!((mirrored as f64 / count as f64 - 0.625).abs() < 0.01);
    }

    #[test]
    fn phong_peak_and_falloff() {
        let n = Vec3::Z;
        let wi = Vec3::new(1.0, 0.0, 1.0).normalize();
        let mirror = Vec3::new(-1.0, 0.0, 1.0).normalize();
        // at the mirror direction cos α = 1: f = k_s (n+2)/(2π)
        let peak = phong_brdf(Vec3::ONE, 10.0, mirror, wi, n);
        assert_relative_eq!(peak.x, 12.0 / (2.0 * PI), max_relative = 1e-5);
        // 90 degrees away from the mirror direction the lobe is 0
        assert_eq!(phong_brdf(Vec3::ONE, 10.0, wi, wi, n).x, 0.0);
    }

    /// Energy: at normal incidence ∫ f cos θ dω = k_s (n+2)/(2π) ∫ cos^n θ cos θ dω = k_s
    /// (the normalisation), integrated here by the midpoint rule over θ.
    #[test]
    fn phong_normalisation_at_normal_incidence() {
        for exponent in [1.0f32, 10.0, 100.0] {
            let steps = 20000;
            let mut sum = 0.0f64;
            for i in 0..steps {
                let theta = (i as f64 + 0.5) / steps as f64 * std::f64::consts::FRAC_PI_2;
                let wo = Vec3::new(theta.sin() as f32, 0.0, theta.cos() as f32);
                let f = phong_brdf(Vec3::ONE, exponent, wo, Vec3::Z, Vec3::Z).x as f64;
                // dω = 2π sin θ dθ by symmetry in φ
                sum += f * theta.cos() * 2.0 * std::f64::consts::PI * theta.sin();
            }
            let integral = sum * std::f64::consts::FRAC_PI_2 / steps as f64;
            assert!(
                (integral - 1.0).abs() < 1e-3,
                "exponent {exponent}: {integral}"
            );
        }
    }
}
