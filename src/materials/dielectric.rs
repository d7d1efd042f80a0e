//! Smooth transparent interfaces: the lecture's perfect refraction (the TOML format's `glass`)
//! and the real dielectric with Fresnel reflection (Mitsuba's and the TOML format's
//! `dielectric`). Refraction follows Snell's law (`optics::refract`), with total internal
//! reflection.

use super::BsdfSample;
use crate::geometry::ShadingFrame;
use crate::optics::ior::{named_ior, NAMED_IORS};
use crate::optics::{fresnel_dielectric, reflect, refract};
use crate::params::{Params, SceneError, Value};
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

/// An index of refraction: a number or a name of Mitsuba's table; `default` if not given.
pub(crate) fn ior(p: &mut Params, name: &str, default: f32) -> Result<f32, SceneError> {
    let Some(param) = p.take(&[name])? else {
        return Ok(default);
    };
    let v = match &param.value {
        Value::Float(x) => Some(*x),
        Value::Integer(i) => Some(*i as f32),
        Value::String(s) => named_ior(&s.to_ascii_lowercase()),
        _ => None,
    };
    match v {
        Some(v) if v > 0.0 && v.is_finite() => Ok(v),
        _ => Err(p.error(
            &param.loc,
            format!("`{name}` must be a positive number or one of: {NAMED_IORS}"),
        )),
    }
}

impl Dielectric {
    /// The parameters a scene may texture (slots of [`Dielectric::set_textured`]).
    pub const TEXTURED: &'static [&'static str] = &["specular_transmittance"];

    /// Sets textured parameter `slot` to its value at a hit.
    #[inline]
    pub fn set_textured(&mut self, slot: usize, value: Vec3) {
        if slot == 0 {
            self.tint = value;
        }
    }

    /// Mitsuba's `dielectric`: `int_ior` and `ext_ior` (numbers or Mitsuba's names; default
    /// `bk7` in `air`), or Snell's `ior`, the relative index directly; `specular_transmittance`
    /// (or `tint`, default 1). `specular_reflectance` other than 1 is not supported.
    pub fn from_params(p: &mut Params) -> Result<Self, SceneError> {
        let relative = if p.has(&["ior"]) {
            if p.has(&["int_ior"]) || p.has(&["ext_ior"]) {
                return Err(p.error_at_kind(
                    "give either `ior` (relative to the outside) or `int_ior` and `ext_ior`",
                ));
            }
            p.positive_or(&["ior"], 1.5)?
        } else {
            let int_ior = ior(p, "int_ior", 1.5046)?;
            let ext_ior = ior(p, "ext_ior", 1.000277)?;
            int_ior / ext_ior
        };
        if let Some(loc) = p.loc_of(&["specular_reflectance"]) {
            if p.color(&["specular_reflectance"])? != Some(Vec3::ONE) {
                return Err(p.error(
                    &loc,
                    "specular_reflectance other than 1 is not supported on dielectrics",
                ));
            }
        }
        Ok(Dielectric {
            ior: relative,
            tint: p.fraction_or(&["specular_transmittance", "tint"], Vec3::ONE)?,
            fresnel: true,
        })
    }

    /// The TOML format's `glass`, the lecture's perfect refraction: `ior` (default 1.5) and
    /// `tint` (default 1).
    pub fn glass_from_params(p: &mut Params) -> Result<Self, SceneError> {
        Ok(Dielectric {
            ior: p.positive_or(&["ior"], 1.5)?,
            tint: p.fraction_or(&["tint", "specular_transmittance"], Vec3::ONE)?,
            fresnel: false,
        })
    }

    /// Reflection with probability F, refraction with 1 - F, chosen by `u_lobe`: each lobe's
    /// weight is then its colour alone. `front` tells whether ω_o is outside.
    #[inline(always)]
    pub fn sample(
        &self,
        frame: &ShadingFrame,
        wo: Vec3,
        front: bool,
        u_lobe: f32,
    ) -> Option<BsdfSample> {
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
        let frame = ShadingFrame::new(Vec3::Z);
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
