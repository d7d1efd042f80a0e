//! The directional light (Mitsuba's `directional`, Mitsuba 3.9.1 src/emitters/directional.cpp):
//! a distant source sending the irradiance `irradiance` (W/m^2 on a surface facing it) along
//! one direction, the same at every point: the sun, without its disk.
//!
//! Its direction is `direction` (where the light goes) or the local +z of `to_world`, not
//! both. Delta in direction: only next event estimation reaches it, and its shadow ray is
//! unbounded (Mitsuba aims it at a point twice the scene's bounding radius away, outside
//! everything: the same test).

use super::EmitterSample;
use crate::params::{Params, SceneError};
use glam::Vec3;
use std::f32::consts::PI;

/// A directional light.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DirectionalLight {
    /// Unit direction towards the light (against the direction the light travels).
    pub to_light: Vec3,
    pub irradiance: Vec3,
}

impl DirectionalLight {
    /// `irradiance` (default 1), and `direction` or `to_world` (default: the light travels
    /// along +z).
    pub fn from_params(p: &mut Params) -> Result<Self, SceneError> {
        let travels = match (p.has(&["direction"]), p.has(&["to_world"])) {
            (true, true) => {
                return Err(p.error_at_kind(
                    "give a directional light either a direction or a to_world, not both",
                ))
            }
            (_, true) => p.to_world()?.transform_vector3(Vec3::Z).normalize_or_zero(),
            _ => p
                .direction(&["direction"])?
                .map_or(Vec3::Z, |d| d.normalize()),
        };
        if travels == Vec3::ZERO {
            return Err(p.error_at_kind("the directional light's to_world flattens its +z axis"));
        }
        Ok(DirectionalLight {
            to_light: -travels,
            irradiance: p.color_or(&["irradiance"], Vec3::ONE)?,
        })
    }

    /// The light arriving anywhere, the light chosen with probability `choice`: the
    /// irradiance from its direction; delta, density 0; an unbounded shadow ray.
    #[inline(always)]
    pub fn sample(&self, choice: f32) -> EmitterSample {
        EmitterSample {
            wi: self.to_light,
            target: None,
            radiance: self.irradiance,
            pdf: 0.0,
            choice,
        }
    }

    /// The power that reaches a scene bounded by a sphere of radius `radius`: the irradiance
    /// times the area of the sphere's disk facing the light, π r^2 (pbrt-v4's
    /// `DistantLight::Phi`).
    pub fn power(&self, radius: f32) -> Vec3 {
        self.irradiance * (PI * radius * radius)
    }
}
