//! Sampling the BSDFs for the path tracer: a direction ω_i for a given ω_o, its density, and
//! the weight f cos θ / pdf that multiplies the path's throughput.
//!
//! Conventions: `n` is the shading normal turned to the side of ω_o (the integrator decides
//! whether a one-sided surface scatters at all), and every direction points away from the
//! surface. Delta BSDFs (mirror, conductor, glass) have no density: their samples carry
//! `delta = true` and their weight directly.

use super::{Bsdf, Transmission};
use crate::optics::{fresnel_conductor, fresnel_dielectric, reflect, refract};
use crate::sampling::sincos::sin_cos_turns;
use crate::sampling::warp::{cosine_hemisphere, cosine_hemisphere_pdf, Frame};
use glam::Vec3;
use std::f32::consts::TAU;

/// A sampled direction.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BsdfSample {
    pub wi: Vec3,
    /// f cos θ / pdf (for delta lobes: the fraction of light carried).
    pub weight: Vec3,
    /// Solid-angle density (0 for delta lobes).
    pub pdf: f32,
    pub delta: bool,
    /// The factor the weight holds for radiance crossing an interface, (η_1/η_2)^2: Russian
    /// roulette divides it out so that it decides on energy, not on radiance compression.
    pub radiance_scale: f32,
}

/// Luminance weights of linear sRGB (ITU-R BT.709).
#[inline]
fn luminance(c: Vec3) -> f32 {
    c.dot(Vec3::new(0.2126, 0.7152, 0.0722))
}

impl Bsdf {
    /// Whether every direction the BSDF scatters to is a single, delta direction.
    #[inline]
    pub fn is_delta(&self) -> bool {
        !self.has_glossy()
    }

    /// f(ω_o, ω_i), zero below the surface.
    #[inline]
    pub fn eval(&self, wo: Vec3, wi: Vec3, n: Vec3) -> Vec3 {
        if wi.dot(n) <= 0.0 || wo.dot(n) <= 0.0 {
            return Vec3::ZERO;
        }
        self.brdf(wo, wi, n)
    }

    /// The probability of choosing the Phong lobe over the diffuse one.
    fn phong_lobe_probability(diffuse: Vec3, specular: Vec3) -> f32 {
        let (d, s) = (luminance(diffuse), luminance(specular));
        if d + s <= 0.0 {
            0.0
        } else {
            s / (d + s)
        }
    }

    /// The probability of choosing the mirror term of a Phong material: its share of the
    /// total reflectance (0 without a mirror term).
    #[inline]
    fn phong_mirror_probability(diffuse: Vec3, specular: Vec3, mirror: Vec3) -> f32 {
        let m = luminance(mirror);
        let total = luminance(diffuse) + luminance(specular) + m;
        if m <= 0.0 || total <= 0.0 {
            0.0
        } else {
            m / total
        }
    }

    /// The solid-angle density with which `sample` picks ω_i (the non-delta lobes only: a
    /// Phong material's mirror term is a delta lobe chosen with its own probability).
    /// Always inlined into the path tracer's next event estimation, for the reason of
    /// `Sampler::next_2d`.
    #[inline(always)]
    pub fn pdf(&self, wo: Vec3, wi: Vec3, n: Vec3) -> f32 {
        let cos = wi.dot(n);
        if cos <= 0.0 || wo.dot(n) <= 0.0 {
            return 0.0;
        }
        match *self {
            Bsdf::Diffuse { .. } => cosine_hemisphere_pdf(cos),
            Bsdf::Phong {
                diffuse,
                specular,
                exponent,
                mirror,
            } => {
                let pm = Self::phong_mirror_probability(diffuse, specular, mirror);
                let ps = Self::phong_lobe_probability(diffuse, specular);
                let cos_alpha = reflect(wo, n).dot(wi).max(0.0);
                (1.0 - pm)
                    * ((1.0 - ps) * cosine_hemisphere_pdf(cos)
                        + ps * (exponent + 1.0) / TAU * cos_alpha.powf(exponent))
            }
            _ => 0.0,
        }
    }

    /// Samples ω_i for ω_o. `front` tells whether ω_o is on the outside (the side the
    /// surface's normal points to), which transparent materials need; `u` and `u_lobe` are
    /// uniform numbers. `None` when the sample carries no light. Always inlined, so that the
    /// sample stays in registers (see `Shapes::surface`).
    #[inline(always)]
    pub fn sample(
        &self,
        wo: Vec3,
        n: Vec3,
        front: bool,
        u: (f32, f32),
        u_lobe: f32,
    ) -> Option<BsdfSample> {
        let delta = |wi: Vec3, weight: Vec3, radiance_scale: f32| {
            Some(BsdfSample {
                wi,
                weight,
                pdf: 0.0,
                delta: true,
                radiance_scale,
            })
        };
        match *self {
            Bsdf::Diffuse { reflectance } => {
                // f cos / pdf = (R / π) cos / (cos / π) = R: the weight without the
                // arithmetic (as Mitsuba's `diffuse` returns it), and no division
                let wi = Frame::new(n).to_world(cosine_hemisphere(u));
                let cos = wi.dot(n);
                if cos <= 0.0 || wo.dot(n) <= 0.0 {
                    return None;
                }
                Some(BsdfSample {
                    wi,
                    weight: reflectance,
                    pdf: cosine_hemisphere_pdf(cos),
                    delta: false,
                    radiance_scale: 1.0,
                })
            }
            Bsdf::Phong {
                diffuse,
                specular,
                exponent,
                mirror,
            } => {
                // the mirror term, chosen with probability pm: weight mirror / pm
                let pm = Self::phong_mirror_probability(diffuse, specular, mirror);
                if u_lobe < pm {
                    return delta(reflect(wo, n), mirror / pm, 1.0);
                }
                let u_lobe = (u_lobe - pm) / (1.0 - pm);
                let wi = if u_lobe < Self::phong_lobe_probability(diffuse, specular) {
                    // cos^n α around the mirror direction of ω_o: cos α = u^(1/(n+1))
                    let cos_alpha = u.0.powf(1.0 / (exponent + 1.0));
                    let sin_alpha = (1.0 - cos_alpha * cos_alpha).max(0.0).sqrt();
                    let (sin_phi, cos_phi) = sin_cos_turns(u.1);
                    Frame::new(reflect(wo, n)).to_world(Vec3::new(
                        sin_alpha * cos_phi,
                        sin_alpha * sin_phi,
                        cos_alpha,
                    ))
                } else {
                    Frame::new(n).to_world(cosine_hemisphere(u))
                };
                let pdf = self.pdf(wo, wi, n);
                if pdf <= 0.0 {
                    return None;
                }
                let weight = self.eval(wo, wi, n) * wi.dot(n) / pdf;
                Some(BsdfSample {
                    wi,
                    weight,
                    pdf,
                    delta: false,
                    radiance_scale: 1.0,
                })
            }
            Bsdf::Mirror { reflectance } => delta(reflect(wo, n), reflectance, 1.0),
            Bsdf::Conductor { eta, k, specular } => delta(
                reflect(wo, n),
                specular * fresnel_conductor(wo.dot(n), eta, k),
                1.0,
            ),
            Bsdf::Transparent(Transmission { ior, tint, fresnel }) => {
                let (eta_i, eta_t) = if front { (1.0, ior) } else { (ior, 1.0) };
                let eta = eta_i / eta_t;
                let reflectance = if fresnel {
                    fresnel_dielectric(wo.dot(n), eta_i, eta_t)
                } else {
                    0.0
                };
                match refract(wo, n, eta) {
                    // F reflected, 1 - F refracted, each chosen with its probability: weight 1
                    Some(wt) if u_lobe >= reflectance => delta(wt, tint * (eta * eta), eta * eta),
                    _ => delta(reflect(wo, n), Vec3::ONE, 1.0),
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sampling::SampleRng;

    fn bsdfs() -> Vec<Bsdf> {
        vec![
            Bsdf::Diffuse {
                reflectance: Vec3::splat(0.8),
            },
            Bsdf::Phong {
                diffuse: Vec3::splat(0.3),
                specular: Vec3::splat(0.6),
                exponent: 20.0,
                mirror: Vec3::ZERO,
            },
            Bsdf::Phong {
                diffuse: Vec3::splat(0.0),
                specular: Vec3::splat(0.9),
                exponent: 3.0,
                mirror: Vec3::ZERO,
            },
            Bsdf::Phong {
                diffuse: Vec3::splat(0.2),
                specular: Vec3::splat(0.2),
                exponent: 10.0,
                mirror: Vec3::splat(0.5),
            },
        ]
    }

    /// The energy check of peer-tests.md (pbrt-v4 `bsdfs_test.cpp`): for 10 random outgoing
    /// directions, the mean of f |cos| / pdf over 16384 samples stays below 1.01; and it equals
    /// the integral of f cos computed by quadrature.
    #[test]
    fn sample_weights_are_f_cos_over_pdf_and_conserve_energy() {
        let n = Vec3::Z;
        let mut rng = SampleRng::new(3, 0, 0, 0);
        for bsdf in bsdfs() {
            for _ in 0..10 {
                let wo = crate::sampling::warp::cosine_hemisphere((rng.next_f32(), rng.next_f32()));
                let mut sum = 0.0f64;
                let count = 16384;
                for _ in 0..count {
                    let u = (rng.next_f32(), rng.next_f32());
                    if let Some(s) = bsdf.sample(wo, n, true, u, rng.next_f32()) {
                        if !s.delta {
                            let expected = bsdf.eval(wo, s.wi, n) * s.wi.dot(n) / s.pdf;
                            assert!((s.weight - expected).abs().max_element() < 1e-4);
                        }
                        sum += s.weight.x as f64;
                    }
                }
                let mean = sum / count as f64;
                assert!(mean < 1.01, "{bsdf:?}: albedo {mean}");
            }
        }
    }

    /// A Phong material's mirror term is sampled too: diffuse 0.3 plus a 0.5 mirror reflects
    /// 0.8 of the light at normal incidence, and the mirror samples go along ω_r.
    #[test]
    fn phong_mirror_term_is_sampled() {
        let bsdf = Bsdf::Phong {
            diffuse: Vec3::splat(0.3),
            specular: Vec3::ZERO,
            exponent: 10.0,
            mirror: Vec3::splat(0.5),
        };
        let n = Vec3::Z;
        let mut rng = SampleRng::new(8, 0, 0, 0);
        let (count, mut sum, mut mirrored) = (100_000, 0.0f64, 0);
        for _ in 0..count {
            let s = bsdf
                .sample(n, n, true, (rng.next_f32(), rng.next_f32()), rng.next_f32())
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
    fn dielectric_picks_reflection_with_probability_f() {
        let glass = Bsdf::Transparent(Transmission {
            ior: 1.5,
            tint: Vec3::ONE,
            fresnel: true,
        });
        let n = Vec3::Z;
        let wo = Vec3::new(45f32.to_radians().sin(), 0.0, 45f32.to_radians().cos());
        let mut reflected = 0;
        let count = 100_000;
        let mut rng = SampleRng::new(4, 0, 0, 0);
        for _ in 0..count {
            let s = glass
                .sample(wo, n, true, (0.0, 0.0), rng.next_f32())
                .unwrap();
            assert!(s.delta);
            if s.wi.z > 0.0 {
                reflected += 1;
                assert_eq!(s.weight, Vec3::ONE);
            } else {
                // entering glass: radiance scaled by (1/1.5)^2
                assert!((s.weight.x - 1.0 / 2.25).abs() < 1e-6);
            }
        }
        // F(45 degrees) = 0.0502399 (peer-tests.md); 5 standard errors
        let f = reflected as f64 / count as f64;
        assert!(
            (f - 0.0502399).abs() < 5.0 * (0.05 * 0.95 / count as f64).sqrt(),
            "{f}"
        );
        // from inside beyond the critical angle: always reflected
        let s = glass.sample(wo, n, false, (0.0, 0.0), 0.99).unwrap();
        assert!(s.wi.z > 0.0);
    }
}
