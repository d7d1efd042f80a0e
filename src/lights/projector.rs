//! The projector (Mitsuba's `projector`, Mitsuba 3.9.1 src/emitters/projector.cpp): a
//! pinhole that projects an image into the scene, the perspective camera run backwards.
//!
//! The image `irradiance` (a texture, or one colour) lies on the virtual image plane z = 1
//! of the light's frame (`to_world`, the pinhole at its origin looking along +z), spanning
//! the field of view: `fov` along `fov_axis` (x, y, diagonal, smaller, larger; default x), or
//! a 35 mm equivalent `focal_length` (default "50mm", over the diagonal), with the image's
//! aspect ratio. A point at local (x, y, z), z > 0, sees the texel
//! u = 1/2 - x / (2 z t_x), v = 1/2 - y / (2 z t_y) (t: the tangents of half the field of
//! view), and receives from the pinhole π `scale` E(u, v) / (z^2 cos θ), θ its angle to the
//! axis: the plane z = 1 receives the irradiance π `scale` E (Mitsuba's factor π is the
//! perspective camera's importance, of which this is the reciprocal).
//!
//! Delta in position: next event estimation and shadow rays reach it, nothing else.

use super::EmitterSample;
use crate::camera::FovAxis;
use crate::params::{Params, SceneError};
use crate::textures::{Texture, TexturePoint};
use glam::{Mat4, Vec2, Vec3};
use std::f32::consts::PI;

/// A projector.
#[derive(Clone, Debug, PartialEq)]
pub struct Projector {
    pub position: Vec3,
    /// The axis, the image of local +z (as `to_world` gives it).
    axis: Vec3,
    world_to_local: Mat4,
    /// The tangents of half the field of view along x and y.
    tan_half: Vec2,
    /// The projected image (irradiance on the plane z = 1, before the factor π `scale`).
    pub irradiance: Texture,
    pub scale: f32,
}

/// The side lengths of `t` in texels (1 x 1 for a texture that is not an image).
fn resolution(t: &Texture) -> (u32, u32) {
    match t {
        Texture::Bitmap(b) => (b.texels.width, b.texels.height),
        _ => (1, 1),
    }
}

impl Projector {
    /// `irradiance` (a texture or a colour, required), `scale` (default 1), `fov` with
    /// `fov_axis` or `focal_length`, `to_world`.
    pub fn from_params(p: &mut Params) -> Result<Self, SceneError> {
        let irradiance = match p.take_texture(&["irradiance"])? {
            Some((t, _)) => t,
            None => {
                let c = p.color(&["irradiance"])?;
                Texture::Constant(p.required(c, "irradiance")?)
            }
        };
        let scale_loc = p.loc_of(&["scale"]);
        let scale = p.float_or(&["scale"], 1.0)?;
        if scale < 0.0 {
            return Err(p.error(
                &scale_loc.expect("given"),
                format!("scale must not be negative, not {scale}"),
            ));
        }
        let (w, h) = resolution(&irradiance);
        let (fov, axis) = Self::fov_from_params(p)?;
        let (tx, ty) = axis.half_tangents(fov, w, h);
        let m = p.to_world()?;
        Ok(Projector {
            position: m.w_axis.truncate(),
            axis: m.transform_vector3(Vec3::Z),
            world_to_local: m.inverse(),
            tan_half: Vec2::new(tx, ty),
            irradiance,
            scale,
        })
    }

    /// The field of view in degrees and the axis it spans, as Mitsuba's `parse_fov`
    /// (Mitsuba 3.9.1 src/render/sensor.cpp): `fov` and `fov_axis`, or `focal_length` in
    /// 35 mm film equivalent (a 36 x 24 mm film: its diagonal), not both.
    fn fov_from_params(p: &mut Params) -> Result<(f32, FovAxis), SceneError> {
        if p.has(&["fov"]) && p.has(&["focal_length"]) {
            return Err(p.error_at_kind("give either a fov or a focal_length, not both"));
        }
        if p.has(&["fov"]) {
            let loc = p.loc_of(&["fov"]).expect("given");
            let fov = p.float_or(&["fov"], 0.0)?;
            if !(fov > 0.0 && fov < 180.0) {
                return Err(p.error(
                    &loc,
                    format!("fov must be between 0 and 180 degrees, not {fov}"),
                ));
            }
            let axis = match p.string(&["fov_axis"])? {
                None => FovAxis::X,
                Some((a, loc)) => match a.to_lowercase().as_str() {
                    "x" => FovAxis::X,
                    "y" => FovAxis::Y,
                    "diagonal" => FovAxis::Diagonal,
                    "smaller" => FovAxis::Smaller,
                    "larger" => FovAxis::Larger,
                    other => {
                        return Err(p.error(
                            &loc,
                            format!("unknown fov_axis `{other}` (supported: x, y, diagonal, smaller, larger)"),
                        ))
                    }
                },
            };
            return Ok((fov, axis));
        }
        let millimetres = match p.string(&["focal_length"])? {
            None => 50.0,
            Some((s, loc)) => {
                let number = s.trim().trim_end_matches("mm").trim();
                match number.parse::<f32>() {
                    Ok(f) if f > 0.0 && f.is_finite() => f,
                    _ => {
                        return Err(p.error(
                            &loc,
                            format!(
                                "focal_length must be a length in mm such as \"50mm\", not `{s}`"
                            ),
                        ))
                    }
                }
            }
        };
        let diagonal = (36.0f32 * 36.0 + 24.0 * 24.0).sqrt();
        let fov = 2.0 * (diagonal / (2.0 * millimetres)).atan().to_degrees();
        Ok((fov, FovAxis::Diagonal))
    }

    /// The light arriving at `p`, the projector chosen with probability `choice`; delta,
    /// density 0; zero outside the image's frustum.
    #[inline(always)]
    pub fn sample(&self, p: Vec3, choice: f32) -> EmitterSample {
        let to_light = self.position - p;
        let r = to_light.length();
        let wi = to_light / r;
        let local = self.world_to_local.transform_point3(p);
        let mut radiance = Vec3::ZERO;
        if local.z > 0.0 {
            let u = 0.5 - 0.5 * local.x / (local.z * self.tan_half.x);
            let v = 0.5 - 0.5 * local.y / (local.z * self.tan_half.y);
            if (0.0..=1.0).contains(&u) && (0.0..=1.0).contains(&v) {
                let cos = -self.axis.dot(wi);
                radiance = self.irradiance.eval(&TexturePoint::uv(Vec2::new(u, v)))
                    * (PI * self.scale / (local.z * local.z * cos));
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

    /// The emitted power: the irradiance π `scale` E on the plane z = 1 over the image's
    /// area there, 4 t_x t_y (E by its mean over the image).
    pub fn power(&self) -> Vec3 {
        let area = 4.0 * self.tan_half.x * self.tan_half.y;
        super::texture_mean(&self.irradiance) * (PI * self.scale * area)
    }
}
