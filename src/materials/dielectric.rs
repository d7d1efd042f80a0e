//! Smooth transparent interfaces: the lecture's perfect refraction (the TOML format's `glass`)
//! and the real dielectric with Fresnel reflection (Mitsuba's and the TOML format's
//! `dielectric`). Refraction follows Snell's law (`optics::refract`), with total internal
//! reflection.

use super::BsdfSample;
use crate::geometry::Frame;
use crate::optics::{fresnel_dielectric, reflect, refract};
use glam::Vec3;

/// A smooth transparent object: glass, water.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Dielectric {
    /// Index of refraction of the inside relative to the outside (where the normal points).
    pub ior: f32,
    /// Colour filter applied to the transmitted light (1 = clear).
    pub tint: Vec3,
    /// `false`: the lecture's perfect refraction, all light is transmitted unless it reflects
    /// totally. `true`: a real dielectric, the Fresnel reflectance F goes to the mirror
    /// direction and 1 - F is transmitted.
    pub fresnel: bool,
}

impl Dielectric {
    /// Reflection with probability F, refraction with 1 - F, chosen by `u_lobe`: each lobe's
    /// weight is then its colour alone. `front` tells whether ω_o is outside.
    #[inline(always)]
    pub fn sample(&self, frame: &Frame, wo: Vec3, front: bool, u_lobe: f32) -> Option<BsdfSample> {
        let n = frame.n;
        let (eta_i, eta_t) = if front {
            (1.0, self.ior)
        } else {
            (self.ior, 1.0)
        };
        let eta = eta_i / eta_t;
        let reflectance = if self.fresnel {
            fresnel_dielectric(wo.dot(n), eta_i, eta_t)
        } else {
            0.0
        };
        match refract(wo, n, eta) {
            // radiance crossing the interface is scaled by η^2 (Veach's thesis, section 5.2)
            Some(wt) if u_lobe >= reflectance => {
                BsdfSample::delta(wt, self.tint * (eta * eta), eta * eta)
            }
            _ => BsdfSample::delta(reflect(wo, n), Vec3::ONE, 1.0),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sampling::SampleRng;

    #[test]
    fn dielectric_picks_reflection_with_probability_f() {
        let glass = Dielectric {
            ior: 1.5,
            tint: Vec3::ONE,
            fresnel: true,
        };
        let frame = Frame::new(Vec3::Z);
        let wo = Vec3::new(45f32.to_radians().sin(), 0.0, 45f32.to_radians().cos());
        let mut reflected = 0;
        let count = 100_000;
        let mut rng = SampleRng::new(4, 0, 0, 0);
        for _ in 0..count {
            let s = glass.sample(&frame, wo, true, rng.next_f32()).unwrap();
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
        let s = glass.sample(&frame, wo, false, 0.99).unwrap();
        assert!(s.wi.z > 0.0);
    }
}
