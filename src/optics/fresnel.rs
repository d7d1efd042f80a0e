//! The Fresnel equations for a smooth dielectric interface, unpolarised light.

/// The amplitude reflection coefficients (r_s, r_p) and cos θ_t for light arriving at angle
/// θ_i (cos θ_i = `cos_i` > 0) from a medium of index `eta_i` into one of index `eta_t`:
///
/// r_s = (η_i cos θ_i - η_t cos θ_t) / (η_i cos θ_i + η_t cos θ_t)
/// r_p = (η_t cos θ_i - η_i cos θ_t) / (η_t cos θ_i + η_i cos θ_t)
///
/// with cos θ_t from Snell's law (Hecht, *Optics*, 4.4; pbrt-v4 section 9.3).
/// `None` under total internal reflection.
pub fn fresnel_amplitudes(cos_i: f32, eta_i: f32, eta_t: f32) -> Option<(f32, f32, f32)> {
    let eta = eta_i / eta_t;
    let sin2_t = eta * eta * (1.0 - cos_i * cos_i).max(0.0);
    if sin2_t > 1.0 {
        return None;
    }
    let cos_t = (1.0 - sin2_t).sqrt();
    let rs = (eta_i * cos_i - eta_t * cos_t) / (eta_i * cos_i + eta_t * cos_t);
    let rp = (eta_t * cos_i - eta_i * cos_t) / (eta_t * cos_i + eta_i * cos_t);
    Some((rs, rp, cos_t))
}

/// The unpolarised Fresnel reflectance F = (r_s^2 + r_p^2) / 2 from the side of index `eta_i`
/// into `eta_t`; 1 under total internal reflection. The transmitted fraction is 1 - F.
pub fn fresnel_dielectric(cos_i: f32, eta_i: f32, eta_t: f32) -> f32 {
    match fresnel_amplitudes(cos_i.clamp(0.0, 1.0), eta_i, eta_t) {
        Some((rs, rp, _)) => 0.5 * (rs * rs + rp * rp),
        None => 1.0,
    }
}

/// The unpolarised Fresnel reflectance of a conductor with complex index of refraction
/// η + i k (relative to the outside), per RGB channel, for light at cos θ_i = `cos_i`.
///
/// The same amplitude formulas as the dielectric with a complex η_t / η_i: Snell's law gives
/// a complex sin^2 θ_t = sin^2 θ_i / η^2, and F = (|r_s|^2 + |r_p|^2) / 2 (pbrt-v4,
/// section 9.3.6, "The Fresnel Equations for Conductors"). With η = 0, k = 1 (Mitsuba's
/// `material="none"`), |r_s| = |r_p| = 1 at every angle: a perfect mirror.
pub fn fresnel_conductor(cos_i: f32, eta: glam::Vec3, k: glam::Vec3) -> glam::Vec3 {
    let c = cos_i.clamp(0.0, 1.0);
    let f = |eta: f32, k: f32| -> f32 {
        let eta = Complex::new(eta, k);
        let sin2_i = 1.0 - c * c;
        let sin2_t = Complex::new(sin2_i, 0.0).div(eta.mul(eta));
        let cos_t = Complex::new(1.0, 0.0).sub(sin2_t).sqrt();
        let ci = Complex::new(c, 0.0);
        let r_parallel = eta.mul(ci).sub(cos_t).div(eta.mul(ci).add(cos_t));
        let r_perpendicular = ci.sub(eta.mul(cos_t)).div(ci.add(eta.mul(cos_t)));
        0.5 * (r_parallel.norm2() + r_perpendicular.norm2())
    };
    glam::Vec3::new(f(eta.x, k.x), f(eta.y, k.y), f(eta.z, k.z))
}

/// Just enough complex arithmetic for the conductor's Fresnel equations.
#[derive(Clone, Copy, Debug)]
struct Complex {
    re: f32,
    im: f32,
}

impl Complex {
    fn new(re: f32, im: f32) -> Self {
        Complex { re, im }
    }
    fn add(self, o: Self) -> Self {
        Complex::new(self.re + o.re, self.im + o.im)
    }
    fn sub(self, o: Self) -> Self {
        Complex::new(self.re - o.re, self.im - o.im)
    }
    fn mul(self, o: Self) -> Self {
        Complex::new(
            self.re * o.re - self.im * o.im,
            self.re * o.im + self.im * o.re,
        )
    }
    fn div(self, o: Self) -> Self {
        let d = o.norm2();
        Complex::new(
            (self.re * o.re + self.im * o.im) / d,
            (self.im * o.re - self.re * o.im) / d,
        )
    }
    fn norm2(self) -> f32 {
        self.re * self.re + self.im * self.im
    }
    /// The principal square root (non-negative real part).
    fn sqrt(self) -> Self {
        let r = self.norm2().sqrt();
        if r == 0.0 {
            return Complex::new(0.0, 0.0);
        }
        let re = (0.5 * (r + self.re)).max(0.0).sqrt();
        let im = (0.5 * (r - self.re)).max(0.0).sqrt().copysign(self.im);
        Complex::new(re, im)
    }
}

#[cfg(test)]
mod tests {
    //! Values from Mitsuba 3's `test_fresnel.py` and `test_dielectric.py` (peer-tests.md),
    //! with their digits kept verbatim.
    #![allow(clippy::excessive_precision)]
    use super::*;
    use approx::assert_relative_eq;

    fn cos_deg(d: f64) -> f32 {
        d.to_radians().cos() as f32
    }

    #[test]
    fn normal_and_grazing_incidence() {
        assert_relative_eq!(fresnel_dielectric(1.0, 1.0, 1.5), 0.04, max_relative = 1e-5);
        assert_relative_eq!(fresnel_dielectric(0.0, 1.0, 1.5), 1.0);
    }

    #[test]
    fn forty_five_degrees_from_outside() {
        let (rs, rp, _) = fresnel_amplitudes(cos_deg(45.0), 1.0, 1.5).unwrap();
        assert_relative_eq!(rs.abs(), 0.3033370452904235, max_relative = 1e-5);
        assert_relative_eq!(rp.abs(), 0.09201336304552442, max_relative = 1e-5);
        assert_relative_eq!(
            fresnel_dielectric(cos_deg(45.0), 1.0, 1.5),
            0.0502399,
            max_relative = 1e-5
        );
    }

    #[test]
    fn from_inside() {
        assert_eq!(
            fresnel_dielectric(cos_deg(45.0), 1.5, 1.0),
            1.0,
            "total internal reflection"
        );
        assert!(fresnel_amplitudes(cos_deg(45.0), 1.5, 1.0).is_none());
        let (rs, rp, cos_t) = fresnel_amplitudes(cos_deg(10.0), 1.5, 1.0).unwrap();
        assert_relative_eq!(rs.abs(), 0.20949431963852014, max_relative = 1e-4);
        assert_relative_eq!(rp.abs(), 0.19046797197779405, max_relative = 1e-4);
        assert!(((cos_t as f64).acos().to_degrees() - 15.098086605159006).abs() < 1e-3);
        assert_relative_eq!(
            fresnel_dielectric(cos_deg(10.0), 1.5, 1.0),
            0.040083,
            max_relative = 1e-4
        );
    }

    #[test]
    fn eighty_degrees_from_outside() {
        assert_relative_eq!(
            fresnel_dielectric(cos_deg(80.0), 1.0, 1.5),
            0.387704354691473,
            max_relative = 1e-5
        );
    }

    #[test]
    fn brewster_angle() {
        let (rs, rp, _) = fresnel_amplitudes(cos_deg(56.3099), 1.0, 1.5).unwrap();
        assert!(rp.abs() < 1e-5);
        assert_relative_eq!(rs.abs(), 0.3846151, max_relative = 1e-5);
    }

    #[test]
    fn conductor_none_is_a_perfect_mirror() {
        for i in 0..=90 {
            let f = fresnel_conductor(cos_deg(i as f64), glam::Vec3::ZERO, glam::Vec3::ONE);
            assert_relative_eq!(f.x, 1.0, max_relative = 1e-5);
        }
    }

    #[test]
    fn conductor_with_no_absorption_is_a_dielectric() {
        for i in [0.0, 30.0, 60.0, 85.0] {
            let c = cos_deg(i);
            let f = fresnel_conductor(c, glam::Vec3::splat(1.5), glam::Vec3::ZERO);
            assert_relative_eq!(f.x, fresnel_dielectric(c, 1.0, 1.5), max_relative = 1e-4);
        }
    }

    #[test]
    fn conductor_at_normal_incidence() {
        // F(0) = ((η-1)^2 + k^2) / ((η+1)^2 + k^2); gold-like η = 0.2, k = 3: 8.64 / 10.44
        let f = fresnel_conductor(1.0, glam::Vec3::splat(0.2), glam::Vec3::splat(3.0));
        assert_relative_eq!(f.x, (0.64 + 9.0) / (1.44 + 9.0), max_relative = 1e-5);
        // and grazing incidence reflects everything
        let g = fresnel_conductor(0.0, glam::Vec3::splat(0.2), glam::Vec3::splat(3.0));
        assert_relative_eq!(g.x, 1.0, max_relative = 1e-5);
    }

    #[test]
    fn energy_is_conserved() {
        for i in 0..=90 {
            let f = fresnel_dielectric(cos_deg(i as f64), 1.0, 1.5);
            assert!((0.0..=1.0).contains(&f));
        }
    }
}
