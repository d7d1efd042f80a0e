//! The point light (lecture 3 recalled in lecture 4: "the contribution of point light
//! sources"; Mitsuba's `point`).

use super::{EmissionSample, EmitterSample};
use crate::params::{Params, SceneError};
use crate::sampling::warp::uniform_sphere;
use glam::Vec3;

/// An isotropic point light of radiant intensity `intensity` (W/sr per RGB channel).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PointLight {
    pub position: Vec3,
    pub intensity: Vec3,
}

/// The light arriving at a point from a point light.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LightSample {
    /// Unit direction from the point to the light.
    pub wi: Vec3,
    /// Distance to the light.
    pub distance: f32,
    /// Irradiance on a surface perpendicular to `wi`: I / r^2 (W/m^2). Multiply by cos θ for
    /// the irradiance on the surface itself.
    pub irradiance: Vec3,
}

impl PointLight {
    /// `position` or `to_world` (not both; default the origin) and `intensity` (default 1).
    pub fn from_params(p: &mut Params) -> Result<Self, SceneError> {
        let position = match (p.has(&["position"]), p.has(&["to_world"])) {
            (true, true) => {
                return Err(
                    p.error_at_kind("give a point light either a position or a to_world, not both")
                )
            }
            (_, true) => p.to_world()?.transform_point3(Vec3::ZERO),
            _ => p.vector(&["position"])?.unwrap_or(Vec3::ZERO),
        };
        Ok(PointLight {
            position,
            intensity: p.color_or(&["intensity"], Vec3::ONE)?,
        })
    }

    /// The inverse-square law: a point light of intensity I at distance r gives the irradiance
    /// E = I cos θ / r^2 on a surface whose normal makes the angle θ with the light; this
    /// returns the I / r^2 part and the direction, the caller takes the cosine with its normal.
    #[inline]
    pub fn sample(&self, p: Vec3) -> LightSample {
        let to_light = self.position - p;
        let r2 = to_light.length_squared();
        let distance = r2.sqrt();
        LightSample {
            wi: to_light / distance,
            distance,
            irradiance: self.intensity / r2,
        }
    }

    /// A ray leaving the light in a uniform direction (Mitsuba's `point` `sample_ray`): the
    /// weight I / (1 / 4π) is the power.
    pub fn sample_emission(&self, u: (f32, f32)) -> EmissionSample {
        EmissionSample {
            point: self.position,
            normal: Vec3::ZERO,
            dir: uniform_sphere(u),
            weight: self.power(),
        }
    }

    /// The emitted power, 4π I.
    pub fn power(&self) -> Vec3 {
        self.intensity * (4.0 * std::f32::consts::PI)
    }

    /// The light's sample for next event estimation, chosen with probability `choice`: a
    /// delta light, density 0.
    #[inline(always)]
    pub fn sample_emitter(&self, p: Vec3, choice: f32) -> EmitterSample {
        let s = self.sample(p);
        EmitterSample {
            wi: s.wi,
            target: Some(self.position),
            radiance: s.irradiance,
            pdf: 0.0,
            choice,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inverse_square_law() {
        let l = PointLight {
            position: Vec3::new(0.0, 2.0, 0.0),
            intensity: Vec3::splat(8.0),
        };
        let s = l.sample(Vec3::ZERO);
        assert_eq!(s.wi, Vec3::Y);
        assert_eq!(s.distance, 2.0);
        assert_eq!(s.irradiance, Vec3::splat(2.0));
    }
}
