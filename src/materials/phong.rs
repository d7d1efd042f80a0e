//! The diffuse and the normalised Phong BRDFs.

use glam::Vec3;
use std::f32::consts::PI;

/// Lambertian BRDF f = R / π: a white (R = 1) surface reflects all the light it receives,
/// since ∫ (1/π) cos θ dω = 1 over the hemisphere.
#[inline]
pub fn diffuse_brdf(reflectance: Vec3) -> Vec3 {
    reflectance / PI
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

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn diffuse_is_r_over_pi() {
        assert_relative_eq!(diffuse_brdf(Vec3::splat(0.5)).x, 0.5 / PI);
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
