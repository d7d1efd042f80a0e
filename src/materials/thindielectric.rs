//! The thin dielectric (Mitsuba's `thindielectric`): a pane of glass too thin to model, its
//! two parallel interfaces in one surface. Light is reflected into the mirror direction or
//! passes straight through, wi = -wo (a thin slab displaces the ray, negligibly, but does not
//! bend it), as Mitsuba 3.9.1 does it (`src/bsdfs/thindielectric.cpp`).
//!
//! The slab reflects R' = R + T^2 R / (1 - R^2) = 2R / (1 + R), with R = F(|cos θ_o|) the
//! Fresnel reflectance of one interface and T = 1 - R: the sum of the light leaving after
//! 1, 3, 5, ... internal reflections (incoherent, so the powers add). It transmits 1 - R'.
//! Both lobes are delta; the sample chooses reflection with probability R', so each carries
//! its colour alone.

use super::BsdfSample;
use crate::geometry::ShadingFrame;
use crate::optics::{fresnel_dielectric, reflect};
use crate::params::{Params, SceneError};
use glam::Vec3;

/// A thin transparent slab of relative index `eta` (of the slab to its surroundings).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ThinDielectric {
    pub eta: f32,
    /// Factors of the reflected and the transmitted light (1 = physical).
    pub specular_reflectance: Vec3,
    pub specular_transmittance: Vec3,
}

impl ThinDielectric {
    /// The parameters a scene may texture (slots of [`ThinDielectric::set_textured`]).
    pub const TEXTURED: &'static [&'static str] =
        &["specular_reflectance", "specular_transmittance"];

    /// Sets textured parameter `slot` to its value at a hit.
    #[inline]
    pub fn set_textured(&mut self, slot: usize, value: Vec3) {
        if slot == 0 {
            self.specular_reflectance = value;
        } else {
            self.specular_transmittance = value;
        }
    }

    /// Mitsuba's parameters: `int_ior` and `ext_ior` (numbers or Mitsuba's names; default
    /// `bk7` in `air`), `specular_reflectance` and `specular_transmittance` (default 1).
    pub fn from_params(p: &mut Params) -> Result<Self, SceneError> {
        Ok(ThinDielectric {
            eta: super::roughdielectric::interface_eta(p)?,
            specular_reflectance: p.fraction_or(&["specular_reflectance"], Vec3::ONE)?,
            specular_transmittance: p.fraction_or(&["specular_transmittance"], Vec3::ONE)?,
        })
    }

    /// The slab's reflectance R' = 2R / (1 + R) for light at cos θ = `cos` to its normal
    /// (either side: both interfaces are crossed either way).
    #[inline]
    pub fn reflectance(&self, cos: f32) -> f32 {
        let r = fresnel_dielectric(cos.abs(), 1.0, self.eta);
        2.0 * r / (1.0 + r)
    }

    /// Reflection with probability R', else straight through, chosen by `u_lobe`.
    #[inline(always)]
    pub fn sample(&self, frame: &ShadingFrame, wo: Vec3, u_lobe: f32) -> Option<BsdfSample> {
        let n = frame.n;
        if u_lobe < self.reflectance(wo.dot(n)) {
            BsdfSample::delta(reflect(wo, n), self.specular_reflectance, 1.0)
        } else {
            BsdfSample::delta(-wo, self.specular_transmittance, 1.0)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// R' is the sum of the series R + T^2 R + T^2 R^3 + ... of the slab's reflections.
    #[test]
    fn slab_reflectance_sums_the_internal_reflections() {
        let slab = ThinDielectric {
            eta: 1.5,
            specular_reflectance: Vec3::ONE,
            specular_transmittance: Vec3::ONE,
        };
        for cos in [1.0f32, 0.7, 0.2, 0.02] {
            let r = fresnel_dielectric(cos, 1.0, 1.5);
            let t = 1.0 - r;
            let series: f32 = r + (0..50).map(|k| t * t * r.powi(2 * k + 1)).sum::<f32>();
            assert!((slab.reflectance(cos) - series).abs() < 1e-6, "{cos}");
            assert!((slab.reflectance(-cos) - series).abs() < 1e-6);
        }
        // at normal incidence: R = 0.04, R' = 0.08 / 1.04
        assert!((slab.reflectance(1.0) - 0.08 / 1.04).abs() < 1e-6);
    }
}
