//! The spot light (Mitsuba's `spot`, Mitsuba 3.9.1 src/emitters/spot.cpp): a point light
//! whose intensity falls off with the angle θ to its axis, the local +z (`to_world`: a
//! `lookat` aims it), optionally shaped by a texture projected along it.
//!
//! The falloff, as Mitsuba's: 1 for θ up to `beam_width`, then linear in θ down to 0 at
//! `cutoff_angle`, (cutoff - θ) / (cutoff - beam), and 0 beyond. A `beam_width` at or above
//! the cutoff (Mitsuba accepts it) leaves a hard edge at the cutoff. The texture is looked up
//! at u = 1/2 + x / (2 z tan(cutoff)), v = 1/2 + y / (2 z tan(cutoff)) of the local direction
//! (x, y, z) from the light: the cutoff cone touches the square [0, 1]^2.
//!
//! Delta in position: next event estimation and shadow rays reach it, nothing else.

use super::{EmissionSample, EmitterSample};
use crate::params::{Params, SceneError};
use crate::sampling::warp::{uniform_cone, uniform_cone_pdf};
use crate::textures::{Texture, TexturePoint};
use glam::{Mat4, Vec2, Vec3};
use std::f32::consts::TAU;

/// A spot light.
#[derive(Clone, Debug, PartialEq)]
pub struct SpotLight {
    pub position: Vec3,
    /// The maximum radiant intensity, on the axis (W/sr per RGB channel).
    pub intensity: Vec3,
    /// World to the light's frame (directions only), where the axis is +z.
    world_to_local: Mat4,
    /// Its inverse, for the directions of emitted rays.
    local_to_world: Mat4,
    /// The cutoff and beam angles, in radians (beam <= cutoff).
    cutoff: f32,
    beam: f32,
    cos_cutoff: f32,
    cos_beam: f32,
    /// tan(cutoff), the texture's half width at z = 1.
    uv_factor: f32,
    /// The projected texture, if any.
    pub texture: Option<Texture>,
}

impl SpotLight {
    /// `intensity` (default 1), `cutoff_angle` in degrees (default 20, in (0, 180]),
    /// `beam_width` (default 3/4 of the cutoff, not negative), `texture`, `to_world`.
    pub fn from_params(p: &mut Params) -> Result<Self, SceneError> {
        let texture = p.take_texture(&["texture"])?.map(|(t, _)| t);
        let intensity = p.color_or(&["intensity"], Vec3::ONE)?;
        let cutoff_loc = p.loc_of(&["cutoff_angle"]);
        let cutoff_deg = p.float_or(&["cutoff_angle"], 20.0)?;
        if !(cutoff_deg > 0.0 && cutoff_deg <= 180.0) {
            let message = format!("cutoff_angle must be in (0, 180] degrees, not {cutoff_deg}");
            return Err(match cutoff_loc {
                Some(loc) => p.error(&loc, message),
                None => p.error_at_kind(message),
            });
        }
        let beam_loc = p.loc_of(&["beam_width"]);
        let beam_deg = p.float_or(&["beam_width"], cutoff_deg * 0.75)?;
        if beam_deg < 0.0 {
            return Err(p.error(
                &beam_loc.expect("given: the default is positive"),
                format!("beam_width must not be negative, not {beam_deg}"),
            ));
        }
        let m = p.to_world()?;
        Ok(SpotLight::new(
            m,
            intensity,
            cutoff_deg.to_radians(),
            beam_deg.to_radians(),
            texture,
        ))
    }

    /// A spot light placed and aimed by `to_world` (invertible), with angles in radians.
    pub fn new(
        to_world: Mat4,
        intensity: Vec3,
        cutoff: f32,
        beam: f32,
        texture: Option<Texture>,
    ) -> Self {
        // a beam as wide as the cutoff or wider: full intensity up to the cutoff
        let beam = beam.min(cutoff);
        SpotLight {
            position: to_world.w_axis.truncate(),
            intensity,
            world_to_local: to_world.inverse(),
            local_to_world: to_world,
            cutoff,
            beam,
            cos_cutoff: cutoff.cos(),
            cos_beam: beam.cos(),
            uv_factor: cutoff.tan(),
            texture,
        }
    }

    /// The falloff factor in [0, 1] for the local direction `d` (any length) from the light.
    #[inline]
    pub fn falloff(&self, d: Vec3) -> f32 {
        let cos = d.z / d.length();
        if cos <= self.cos_cutoff {
            0.0
        } else if cos >= self.cos_beam {
            1.0
        } else {
            (self.cutoff - cos.acos()) / (self.cutoff - self.beam)
        }
    }

    /// The texture coordinates of the local direction `d`.
    #[inline]
    fn uv(&self, d: Vec3) -> Vec2 {
        let s = 0.5 / (d.z * self.uv_factor);
        Vec2::new(0.5 + d.x * s, 0.5 + d.y * s)
    }

    /// The light arriving at `p`, the spot chosen with probability `choice`: I falloff / r^2
    /// (times the texture) from the light's position; delta, density 0.
    ///
    /// Always inlined into `Emitter::sample`: called there, it returned its sample through
    /// memory, where LLVM then put the results of all kinds of emitters, which the path
    /// tracer read back (see `Emitter::sample`).
    #[inline(always)]
    pub fn sample(&self, p: Vec3, choice: f32) -> EmitterSample {
        let to_light = self.position - p;
        let r2 = to_light.length_squared();
        let wi = to_light / r2.sqrt();
        let local = self.world_to_local.transform_vector3(-to_light);
        let falloff = self.falloff(local);
        let mut radiance = Vec3::ZERO;
        if falloff > 0.0 {
            radiance = self.intensity * (falloff / r2);
            if let Some(t) = &self.texture {
                radiance *= t.eval(&TexturePoint::uv(self.uv(local)));
            }
        }
        EmitterSample {
            wi,
            target: Some(self.position),
            radiance,
            pdf: 0.0,
            choice,
        }
    }

    /// A ray leaving the light in a direction uniform in the cutoff cone (Mitsuba's `spot`
    /// `sample_ray`), with the weight I falloff (times the texture) / pdf_cone.
    pub fn sample_emission(&self, u: (f32, f32)) -> EmissionSample {
        let local = uniform_cone(u, self.cos_cutoff);
        let mut weight = self.intensity * (self.falloff(local) / uniform_cone_pdf(self.cos_cutoff));
        if let Some(t) = &self.texture {
            weight *= t.eval(&TexturePoint::uv(self.uv(local)));
        }
        EmissionSample {
            point: self.position,
            normal: Vec3::ZERO,
            dir: self.local_to_world.transform_vector3(local).normalize(),
            weight,
        }
    }

    /// The emitted power: the intensity integrated over the cone,
    /// 2π I ∫ falloff(θ) sin θ dθ = 2π I (1 - (sin c - sin b) / (c - b)) for cutoff c and
    /// beam b (2π I (1 - cos c) when b = c), times the texture's mean over [0, 1]^2 (an
    /// estimate: the texture is not uniform in solid angle).
    pub fn power(&self) -> Vec3 {
        let (c, b) = (self.cutoff as f64, self.beam as f64);
        let cone = if c - b > 1e-6 {
            1.0 - (c.sin() - b.sin()) / (c - b)
        } else {
            1.0 - c.cos()
        };
        let texture = self.texture.as_ref().map_or(Vec3::ONE, super::texture_mean);
        self.intensity * texture * (TAU as f64 * cone) as f32
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn falloff_is_linear_in_the_angle() {
        let l = SpotLight::new(
            Mat4::IDENTITY,
            Vec3::ONE,
            30f32.to_radians(),
            10f32.to_radians(),
            None,
        );
        let at = |deg: f32| {
            let t = deg.to_radians();
            l.falloff(Vec3::new(t.sin(), 0.0, t.cos()))
        };
        assert_eq!(at(0.0), 1.0);
        assert_eq!(at(9.0), 1.0);
        assert!((at(20.0) - 0.5).abs() < 1e-4);
        assert!((at(25.0) - 0.25).abs() < 1e-4);
        assert_eq!(at(31.0), 0.0);
        assert_eq!(l.falloff(-Vec3::Z), 0.0);
    }

    /// The particle tracer's emitted rays carry the power on average, and go where the
    /// light is: within the cutoff cone around the axis.
    #[test]
    fn emission_carries_the_power() {
        let to_world =
            Mat4::from_rotation_x(0.7) * Mat4::from_translation(Vec3::new(1.0, 2.0, 3.0));
        let l = SpotLight::new(
            to_world,
            Vec3::splat(2.0),
            40f32.to_radians(),
            15f32.to_radians(),
            None,
        );
        let axis = to_world.transform_vector3(Vec3::Z).normalize();
        let mut rng = crate::sampling::SampleRng::new(7, 0, 0, 0);
        let n = 200_000;
        let mut sum = 0.0f64;
        for _ in 0..n {
            let e = l.sample_emission((rng.next_f32(), rng.next_f32()));
            assert!(e.dir.dot(axis) >= 40f32.to_radians().cos() - 1e-5);
            assert_eq!(e.point, l.position);
            sum += e.weight.x as f64;
        }
        assert!((sum / n as f64 / l.power().x as f64 - 1.0).abs() < 0.01);
    }

    #[test]
    fn power_is_the_integral_over_the_cone() {
        let l = SpotLight::new(
            Mat4::IDENTITY,
            Vec3::splat(2.0),
            40f32.to_radians(),
            15f32.to_radians(),
            None,
        );
        // midpoint rule over θ
        let n = 100000;
        let mut sum = 0.0f64;
        for k in 0..n {
            let t = (k as f64 + 0.5) / n as f64 * std::f64::consts::PI;
            let d = Vec3::new(t.sin() as f32, 0.0, t.cos() as f32);
            sum += l.falloff(d) as f64 * t.sin() * std::f64::consts::PI / n as f64;
        }
        let expected = 2.0 * std::f64::consts::TAU * sum;
        assert!((l.power().x as f64 / expected - 1.0).abs() < 1e-4);
    }
}
