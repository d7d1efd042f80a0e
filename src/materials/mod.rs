//! Materials: how a surface scatters the light that reaches it.
//!
//! The lecture's materials "have" up to three behaviours (lecture 4, Algorithms 1 and 2): a
//! glossy/diffuse part lit by the point lights (the Phong model of the previous class), a
//! perfect specular reflection (`hasSpecular`) and a perfect specular transmission
//! (`hasTransmission`). [`Bsdf`] declares, once, what every kind answers, and both
//! integrators ask only that:
//! * which behaviours it has ([`Bsdf::has_glossy`], [`Bsdf::is_delta`]), its diffuse albedo;
//! * `eval` (f), `pdf` and `sample` for the path tracer, and for the Whitted integrator's
//!   direct light (`eval`);
//! * the lecture's `hasSpecular()` and `hasTransmission()` for the Whitted integrator's
//!   recursion ([`Bsdf::mirror_reflectance`], [`Bsdf::transmission`]).
//!
//! Directions point away from the surface and are given in world space together with the
//! local shading frame ([`ShadingFrame`]), whose z axis is the shading normal turned to the side of
//! ω_o (the integrator decides whether a one-sided surface scatters at all). The lecture's
//! BSDFs are written with that normal, as the slides write them; kinds with tangent-dependent
//! lobes take `frame.to_local`. Delta BSDFs (mirror, conductor, glass) have no density: their
//! samples carry `delta = true` and their weight directly.
//!
//! | kind | file | scene names |
//! | --- | --- | --- |
//! | Lambertian | [`diffuse`] | `diffuse` |
//! | normalised Phong (+ mirror term) | [`phong`] | `phong` |
//! | perfect mirror | [`mirror`] | TOML `mirror`; Mitsuba `conductor` with `material="none"` |
//! | smooth conductor | [`conductor`] | `conductor` with `eta`, `k` |
//! | smooth dielectric, the lecture's glass | [`dielectric`] | `dielectric`; `glass` |
//! | rough conductor (GGX or Beckmann microfacets) | [`roughconductor`] | `roughconductor` |
//! | smooth plastic: diffuse base under a smooth coating (+ delta reflection) | [`plastic`] | `plastic` |
//! | rough plastic: diffuse base under a rough coating | [`roughplastic`] | `roughplastic` |
//! | the Disney BSDF (diffuse, sheen, GGX reflection and transmission, clearcoat) | [`principled`] | `principled` |
//! | rough dielectric (GGX or Beckmann microfacets) | [`roughdielectric`] | `roughdielectric` |
//! | thin dielectric slab (a pane of glass) | [`thindielectric`] | `thindielectric` |
//! | the thin Disney BSDF (a two-sided sheet: diffuse and GGX reflection and transmission, sheen) | [`principledthin`] | `principledthin` |
//!
//! Textured parameters and Mitsuba's wrappers (`blendbsdf`, `mask`, `twosided` with two BSDFs,
//! `normalmap`, `bumpmap`) make the BSDF at each hit: [`composite`].
//!
//! [`microfacet`] holds the GGX and Beckmann distributions that the rough kinds share.
//!
//! Each kind builds itself from the scene's parameters (`from_params`, through
//! [`crate::params`]), the same for both formats; [`Bsdf::from_params`] knows the names.
//!
//! All quantities are physical: reflectances are fractions in [0, 1] per RGB channel and the
//! glossy part is a BRDF in 1/sr, so that a surface never reflects more than it receives.
//!
//! A new kind is one new file and one line in [`Bsdf`] (and in each `match` of its one
//! delegating `impl`).

pub mod composite;
pub mod conductor;
pub mod dielectric;
pub mod diffuse;
pub mod microfacet;
pub mod mirror;
pub mod phong;
pub mod plastic;
pub mod principled;
pub mod principledthin;
pub mod roughconductor;
pub mod roughdielectric;
pub mod roughplastic;
pub mod thindielectric;

pub use composite::Surface;
pub use conductor::Conductor;
pub use dielectric::Dielectric;
pub use diffuse::Diffuse;
pub use mirror::Mirror;
pub use phong::Phong;
pub use plastic::Plastic;
pub use principled::Principled;
pub use principledthin::PrincipledThin;
pub use roughconductor::RoughConductor;
pub use roughdielectric::RoughDielectric;
pub use roughplastic::RoughPlastic;
pub use thindielectric::ThinDielectric;

use crate::geometry::ShadingFrame;
use crate::params::{Params, SceneError};
use crate::shapes::{Shapes, SurfaceHit};
use crate::textures::{Texture, TexturePoint};
use glam::Vec3;

/// A surface material: how it scatters light, from which sides, and what it emits.
#[derive(Clone, Debug, PartialEq)]
pub struct Material {
    /// The BSDF, when it is one constant kind (the usual case); else the first one inside
    /// `surface`, which makes the BSDF at each hit.
    pub bsdf: Bsdf,
    /// Textures and wrappers (`composite`): the BSDF made at each hit, or `None`.
    pub surface: Option<Box<Surface>>,
    /// Mitsuba's `mask`: the surface is there with this probability (a texture of opacity),
    /// decided where rays meet it ([`crate::scene::Scene`]).
    pub opacity: Option<crate::textures::Texture>,
    /// Whether an opaque surface scatters on both sides. One-sided surfaces (Mitsuba's
    /// `diffuse` and `conductor` without `twosided`) are black seen from the back; the lecture's
    /// surfaces (and Snell's TOML materials) are two-sided. Transparent materials are two-sided
    /// by nature and ignore this.
    pub two_sided: bool,
    /// Radiance emitted from the front side (an area light), zero for most surfaces.
    pub emission: Vec3,
    /// Whether the emission leaves both sides (Snell's TOML format) or only the front
    /// (Mitsuba's area lights).
    pub emission_two_sided: bool,
    /// The emitted radiance as a texture (an area light's textured `radiance`), looked up at
    /// the surface's (u, v); `emission` is then 1, marking the surface as emissive.
    pub emission_texture: Option<crate::textures::Texture>,
}

impl Material {
    /// A two-sided, non-emissive material.
    pub fn two_sided(bsdf: Bsdf) -> Self {
        Material {
            bsdf,
            surface: None,
            opacity: None,
            two_sided: true,
            emission: Vec3::ZERO,
            emission_two_sided: true,
            emission_texture: None,
        }
    }

    /// The non-emissive material a format built (`two_sided`: whether opaque kinds scatter
    /// on both sides: Mitsuba's `twosided`, always in Snell's TOML format).
    pub fn made_of(built: composite::Built, two_sided: bool) -> Self {
        let (bsdf, surface) = match built.surface {
            Surface::Plain(b) => (b, None),
            other => (other.first_bsdf(), Some(Box::new(other))),
        };
        Material {
            bsdf,
            surface,
            opacity: built.opacity,
            two_sided,
            emission: Vec3::ZERO,
            emission_two_sided: two_sided,
            emission_texture: None,
        }
    }

    /// A one-sided, non-emissive material.
    pub fn one_sided(bsdf: Bsdf) -> Self {
        Material {
            two_sided: false,
            emission_two_sided: false,
            ..Material::two_sided(bsdf)
        }
    }

    /// Whether the surface scatters light arriving at the side the ray comes from (a
    /// transmitting surface on both).
    #[inline]
    pub fn scatters_on(&self, front: bool) -> bool {
        front || self.two_sided || self.bsdf.transmits()
    }

    /// The BSDF at `hit` seen from the side `front` along `wo`, and the frame to evaluate it
    /// in: the material's own BSDF and the hit's shading frame, unless textures or wrappers
    /// make them at the hit.
    /// The third part is the shadowing a bump or normal map adds, for the integrators to
    /// apply to f ([`composite::Terminator`]).
    /// `shapes` is the geometry `hit` lies on (for textures that read a mesh's own values).
    #[inline(always)]
    pub fn at(
        &self,
        hit: &SurfaceHit,
        shapes: &Shapes,
        front: bool,
        wo: Vec3,
    ) -> (Bsdf, ShadingFrame, composite::Terminator) {
        let frame = hit.shading_frame(front);
        match &self.surface {
            None => (self.bsdf, frame, composite::Terminator::NONE),
            Some(s) => s.at(
                hit,
                &TexturePoint::of_hit(hit, shapes),
                front,
                wo,
                frame,
                composite::hash_to_unit(hit.point, wo),
            ),
        }
    }

    /// Every texture of the material (its parameters', its wrappers' and its opacity).
    pub fn textures(&self) -> Vec<&Texture> {
        let mut all: Vec<&Texture> = self.opacity.iter().collect();
        if let Some(s) = &self.surface {
            s.collect_textures(&mut all);
        }
        all
    }

    /// Whether hits compute texture coordinates and dp/du for this material.
    pub fn needs_uv(&self) -> bool {
        self.bsdf.needs_uv()
            || self.surface.as_ref().is_some_and(|s| s.needs_uv())
            || self.opacity.is_some()
            || self.emission_texture.is_some()
    }

    /// The radiance emitted at texture coordinates `uv` (where it is emitted at all: see
    /// `emission_two_sided`).
    #[inline(always)]
    pub fn emission_at(&self, uv: glam::Vec2) -> Vec3 {
        match &self.emission_texture {
            None => self.emission,
            Some(t) => self.emission * t.eval(&TexturePoint::uv(uv)),
        }
    }

    /// Whether the surface is there for the ray along `dir` at `hit` on `shapes` (always,
    /// unless masked).
    #[inline]
    pub fn blocks(&self, hit: &SurfaceHit, shapes: &Shapes, dir: Vec3) -> bool {
        match &self.opacity {
            None => true,
            Some(t) => {
                let alpha = t.eval_1(&TexturePoint::of_hit(hit, shapes));
                alpha >= 1.0 || (alpha > 0.0 && composite::hash_to_unit(hit.point, dir) < alpha)
            }
        }
    }
}

/// How a surface scatters light: one variant per kind, each in its own file.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Bsdf {
    Diffuse(Diffuse),
    Phong(Phong),
    Mirror(Mirror),
    Conductor(Conductor),
    Dielectric(Dielectric),
    RoughConductor(RoughConductor),
    Plastic(Plastic),
    RoughPlastic(RoughPlastic),
    Principled(Principled),
    RoughDielectric(RoughDielectric),
    ThinDielectric(ThinDielectric),
    PrincipledThin(PrincipledThin),
}

impl Default for Bsdf {
    /// Black: a placeholder that scatters nothing.
    fn default() -> Self {
        Bsdf::Diffuse(Diffuse {
            reflectance: Vec3::ZERO,
        })
    }
}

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

impl BsdfSample {
    /// A sample of a non-delta lobe: direction `wi` of solid-angle density `pdf`, carrying
    /// `weight` = f |cos θ_i| / pdf.
    #[inline(always)]
    pub fn glossy(wi: Vec3, weight: Vec3, pdf: f32, radiance_scale: f32) -> Option<BsdfSample> {
        Some(BsdfSample {
            wi,
            weight,
            pdf,
            delta: false,
            radiance_scale,
        })
    }

    /// A sample of a delta lobe: direction `wi` carrying the fraction `weight`.
    #[inline(always)]
    pub fn delta(wi: Vec3, weight: Vec3, radiance_scale: f32) -> Option<BsdfSample> {
        Some(BsdfSample {
            wi,
            weight,
            pdf: 0.0,
            delta: true,
            radiance_scale,
        })
    }
}

/// Luminance weights of linear sRGB (ITU-R BT.709).
#[inline]
pub fn luminance(c: Vec3) -> f32 {
    c.dot(Vec3::new(0.2126, 0.7152, 0.0722))
}

/// Whether ω_o and ω_i both lie on the side of the frame's normal: f is zero otherwise for the
/// reflection-only lobes.
#[inline(always)]
pub(crate) fn same_side(frame: &ShadingFrame, wo: Vec3, wi: Vec3) -> bool {
    wi.dot(frame.n) > 0.0 && wo.dot(frame.n) > 0.0
}

impl Bsdf {
    /// The names of the kinds, as both scene formats write them.
    pub const KINDS: &'static [&'static str] = &[
        "diffuse",
        "phong",
        "mirror",
        "conductor",
        "dielectric",
        "glass",
        "roughconductor",
        "plastic",
        "roughplastic",
        "principled",
        "roughdielectric",
        "thindielectric",
        "principledthin",
    ];

    /// The BSDF of the kind `p` names, built from its parameters.
    pub fn from_params(p: &mut Params) -> Result<Bsdf, SceneError> {
        Ok(match p.kind.as_str() {
            "diffuse" => Bsdf::Diffuse(Diffuse::from_params(p)?),
            "phong" => Bsdf::Phong(Phong::from_params(p)?),
            "mirror" => Bsdf::Mirror(Mirror::from_params(p)?),
            "conductor" => Conductor::bsdf_from_params(p)?,
            "dielectric" => Bsdf::Dielectric(Dielectric::from_params(p)?),
            "glass" => Bsdf::Dielectric(Dielectric::glass_from_params(p)?),
            "roughconductor" => Bsdf::RoughConductor(RoughConductor::from_params(p)?),
            "plastic" => Bsdf::Plastic(Plastic::from_params(p)?),
            "roughplastic" => Bsdf::RoughPlastic(RoughPlastic::from_params(p)?),
            "principled" => Bsdf::Principled(Principled::from_params(p)?),
            "roughdielectric" => Bsdf::RoughDielectric(RoughDielectric::from_params(p)?),
            "thindielectric" => Bsdf::ThinDielectric(ThinDielectric::from_params(p)?),
            "principledthin" => Bsdf::PrincipledThin(PrincipledThin::from_params(p)?),
            _ => return Err(p.unknown_kind(Self::KINDS)),
        })
    }

    /// The parameters of the kind `kind` that a scene may give as textures, in the order of
    /// their slots for [`Bsdf::set_textured`]: each kind declares its own (`TEXTURED`, as
    /// Mitsuba lets them be textured).
    pub fn textured_params(kind: &str) -> &'static [&'static str] {
        match kind {
            "diffuse" => Diffuse::TEXTURED,
            "roughconductor" => RoughConductor::TEXTURED,
            "conductor" => Conductor::TEXTURED,
            "dielectric" => Dielectric::TEXTURED,
            "plastic" => Plastic::TEXTURED,
            "roughplastic" => RoughPlastic::TEXTURED,
            "principled" => Principled::TEXTURED,
            "roughdielectric" => RoughDielectric::TEXTURED,
            "thindielectric" => ThinDielectric::TEXTURED,
            "principledthin" => PrincipledThin::TEXTURED,
            _ => &[],
        }
    }

    /// Sets the textured parameter `slot` (an index into the kind's `TEXTURED`) to the
    /// texture's value at a hit; a float parameter takes `value.x`.
    #[inline]
    pub fn set_textured(&mut self, slot: usize, value: Vec3) {
        match self {
            Bsdf::Diffuse(b) => b.set_textured(slot, value),
            Bsdf::RoughConductor(b) => b.set_textured(slot, value),
            Bsdf::Conductor(b) => b.set_textured(slot, value),
            Bsdf::Dielectric(b) => b.set_textured(slot, value),
            Bsdf::Plastic(b) => b.set_textured(slot, value),
            Bsdf::RoughPlastic(b) => b.set_textured(slot, value),
            Bsdf::Principled(b) => b.set_textured(slot, value),
            Bsdf::RoughDielectric(b) => b.set_textured(slot, value),
            Bsdf::ThinDielectric(b) => b.set_textured(slot, value),
            Bsdf::PrincipledThin(b) => b.set_textured(slot, value),
            Bsdf::Phong(_) | Bsdf::Mirror(_) => {}
        }
    }

    /// Whether the BSDF has a non-delta part (the part lit by point lights through shadow
    /// rays, and by next event estimation).
    #[inline]
    pub fn has_glossy(&self) -> bool {
        match self {
            Bsdf::Diffuse(_)
            | Bsdf::Phong(_)
            | Bsdf::RoughConductor(_)
            | Bsdf::Plastic(_)
            | Bsdf::RoughPlastic(_)
            | Bsdf::Principled(_) => true,
            Bsdf::Mirror(_) | Bsdf::Conductor(_) | Bsdf::Dielectric(_) => false,
            Bsdf::RoughDielectric(_) => true,
            Bsdf::ThinDielectric(_) => false,
            Bsdf::PrincipledThin(_) => true,
        }
    }

    /// Whether light passes through the surface: a transparent kind scatters on both sides
    /// (its `front` picks the side's index of refraction), whatever `twosided` says.
    #[inline]
    pub fn transmits(&self) -> bool {
        match self {
            Bsdf::Dielectric(_) | Bsdf::RoughDielectric(_) | Bsdf::ThinDielectric(_) => true,
            Bsdf::PrincipledThin(_) => true,
            Bsdf::Principled(b) => b.transmits(),
            Bsdf::Diffuse(_)
            | Bsdf::Plastic(_)
            | Bsdf::RoughPlastic(_)
            | Bsdf::Phong(_)
            | Bsdf::Mirror(_)
            | Bsdf::Conductor(_)
            | Bsdf::RoughConductor(_) => false,
        }
    }

    /// Whether the BSDF reads the surface's parametrisation: its tangent dp/du, along which
    /// anisotropic roughness runs. A scene computes texture coordinates and dp/du at its hits
    /// only if a material needs them (see also [`Material::needs_uv`]).
    #[inline]
    pub fn needs_uv(&self) -> bool {
        match self {
            Bsdf::RoughConductor(b) => b.distribution.alpha_u != b.distribution.alpha_v,
            Bsdf::Principled(b) => b.anisotropic != 0.0,
            Bsdf::RoughDielectric(b) => b.distribution.alpha_u != b.distribution.alpha_v,
            Bsdf::Diffuse(_)
            | Bsdf::Phong(_)
            | Bsdf::Mirror(_)
            | Bsdf::Conductor(_)
            | Bsdf::Dielectric(_)
            | Bsdf::Plastic(_)
            | Bsdf::RoughPlastic(_)
            | Bsdf::ThinDielectric(_) => false,
            Bsdf::PrincipledThin(b) => b.anisotropic != 0.0,
        }
    }

    /// Whether every direction the BSDF scatters to is a single, delta direction.
    #[inline]
    pub fn is_delta(&self) -> bool {
        !self.has_glossy()
    }

    /// f(ω_o, ω_i) of the non-delta part (zero for reflection unless both directions are on
    /// the side of `frame`'s normal). `front` tells whether ω_o is on the outside, as for
    /// `sample` (a rough dielectric's relative index depends on it).
    #[inline(always)]
    pub fn eval(&self, frame: &ShadingFrame, wo: Vec3, wi: Vec3, front: bool) -> Vec3 {
        match self {
            Bsdf::Diffuse(b) => b.eval(frame, wo, wi),
            Bsdf::Phong(b) => b.eval(frame, wo, wi),
            Bsdf::RoughConductor(b) => b.eval(frame, wo, wi),
            Bsdf::Plastic(b) => b.eval(frame, wo, wi),
            Bsdf::RoughPlastic(b) => b.eval(frame, wo, wi),
            Bsdf::Principled(b) => b.eval(frame, wo, wi, front),
            Bsdf::RoughDielectric(b) => b.eval(frame, wo, wi, front),
            Bsdf::Mirror(_)
            | Bsdf::Conductor(_)
            | Bsdf::Dielectric(_)
            | Bsdf::ThinDielectric(_) => Vec3::ZERO,
            Bsdf::PrincipledThin(b) => b.eval(frame, wo, wi),
        }
    }

    /// The solid-angle density with which `sample` picks ω_i (the non-delta lobes only: a
    /// Phong material's mirror term is a delta lobe chosen with its own probability).
    /// Always inlined into the path tracer's next event estimation, for the reason of
    /// `Sampler::next_2d`.
    #[inline(always)]
    pub fn pdf(&self, frame: &ShadingFrame, wo: Vec3, wi: Vec3, front: bool) -> f32 {
        match self {
            Bsdf::Diffuse(b) => b.pdf(frame, wo, wi),
            Bsdf::Phong(b) => b.pdf(frame, wo, wi),
            Bsdf::RoughConductor(b) => b.pdf(frame, wo, wi),
            Bsdf::Plastic(b) => b.pdf(frame, wo, wi),
            Bsdf::RoughPlastic(b) => b.pdf(frame, wo, wi),
            Bsdf::Principled(b) => b.pdf(frame, wo, wi, front),
            Bsdf::RoughDielectric(b) => b.pdf(frame, wo, wi, front),
            Bsdf::Mirror(_)
            | Bsdf::Conductor(_)
            | Bsdf::Dielectric(_)
            | Bsdf::ThinDielectric(_) => 0.0,
            Bsdf::PrincipledThin(b) => b.pdf(frame, wo, wi),
        }
    }

    /// Samples ω_i for ω_o. `front` tells whether ω_o is on the outside (the side the
    /// surface's normal points to), which transparent materials need; `u` and `u_lobe` are
    /// uniform numbers. `None` when the sample carries no light. Always inlined, so that the
    /// sample stays in registers (see `Shapes::surface`).
    #[inline(always)]
    pub fn sample(
        &self,
        frame: &ShadingFrame,
        wo: Vec3,
        front: bool,
        u: (f32, f32),
        u_lobe: f32,
    ) -> Option<BsdfSample> {
        match self {
            Bsdf::Diffuse(b) => b.sample(frame, wo, u),
            Bsdf::Phong(b) => b.sample(frame, wo, u, u_lobe),
            Bsdf::Mirror(b) => b.sample(frame, wo),
            Bsdf::Conductor(b) => b.sample(frame, wo),
            Bsdf::Dielectric(b) => b.sample(frame, wo, front, u_lobe),
            Bsdf::RoughConductor(b) => b.sample(frame, wo, u),
            Bsdf::Plastic(b) => b.sample(frame, wo, u, u_lobe),
            Bsdf::RoughPlastic(b) => b.sample(frame, wo, u, u_lobe),
            Bsdf::Principled(b) => b.sample(frame, wo, front, u, u_lobe),
            Bsdf::RoughDielectric(b) => b.sample(frame, wo, front, u, u_lobe),
            Bsdf::ThinDielectric(b) => b.sample(frame, wo, u_lobe),
            Bsdf::PrincipledThin(b) => b.sample(frame, wo, u, u_lobe),
        }
    }

    /// The diffuse reflectance R, which the Whitted integrator's ambient term multiplies and
    /// the albedo AOV shows.
    pub fn diffuse_reflectance(&self) -> Vec3 {
        match self {
            Bsdf::Diffuse(b) => b.reflectance,
            Bsdf::Phong(b) => b.diffuse,
            Bsdf::Plastic(b) => b.diffuse,
            Bsdf::RoughPlastic(b) => b.diffuse,
            Bsdf::Principled(b) => b.diffuse_reflectance(),
            Bsdf::Mirror(_)
            | Bsdf::Conductor(_)
            | Bsdf::Dielectric(_)
            | Bsdf::RoughConductor(_)
            | Bsdf::RoughDielectric(_)
            | Bsdf::ThinDielectric(_) => Vec3::ZERO,
            Bsdf::PrincipledThin(b) => b.diffuse_reflectance(),
        }
    }

    /// The lecture's `hasSpecular()`: the fraction reflected into the mirror direction, for
    /// light arriving at cos θ = `cos_theta` from the normal.
    pub fn mirror_reflectance(&self, cos_theta: f32) -> Option<Vec3> {
        match self {
            Bsdf::Mirror(b) => Some(b.reflectance),
            Bsdf::Conductor(b) => Some(b.reflectance(cos_theta)),
            Bsdf::Phong(b) => b.mirror_reflectance(),
            Bsdf::Diffuse(_)
            | Bsdf::Dielectric(_)
            | Bsdf::RoughConductor(_)
            | Bsdf::Plastic(_)
            | Bsdf::RoughPlastic(_)
            | Bsdf::Principled(_) => None,
            Bsdf::RoughDielectric(_) | Bsdf::ThinDielectric(_) => None,
            Bsdf::PrincipledThin(_) => None,
        }
    }

    /// The lecture's `hasTransmission()`: the interface a transparent material refracts at.
    pub fn transmission(&self) -> Option<Dielectric> {
        match self {
            Bsdf::Dielectric(b) => Some(*b),
            _ => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sampling::SampleRng;

    fn bsdfs() -> Vec<Bsdf> {
        vec![
            Bsdf::Diffuse(Diffuse {
                reflectance: Vec3::splat(0.8),
            }),
            Bsdf::Phong(Phong {
                diffuse: Vec3::splat(0.3),
                specular: Vec3::splat(0.6),
                exponent: 20.0,
                mirror: Vec3::ZERO,
            }),
            Bsdf::Phong(Phong {
                diffuse: Vec3::splat(0.0),
                specular: Vec3::splat(0.9),
                exponent: 3.0,
                mirror: Vec3::ZERO,
            }),
            Bsdf::Phong(Phong {
                diffuse: Vec3::splat(0.2),
                specular: Vec3::splat(0.2),
                exponent: 10.0,
                mirror: Vec3::splat(0.5),
            }),
            rough(microfacet::MicrofacetKind::Ggx, 0.3, 0.15, true),
            rough(microfacet::MicrofacetKind::Ggx, 0.5, 0.5, false),
            rough(microfacet::MicrofacetKind::Beckmann, 0.3, 0.3, true),
            Bsdf::Plastic(Plastic::new(
                Vec3::new(0.1, 0.25, 0.7),
                Vec3::ONE,
                1.9,
                false,
            )),
            Bsdf::Plastic(Plastic::new(Vec3::splat(0.9), Vec3::ONE, 1.49, true)),
            Bsdf::RoughPlastic(RoughPlastic::new(
                microfacet::MicrofacetKind::Ggx,
                0.1,
                true,
                Vec3::new(0.7, 0.2, 0.1),
                Vec3::ONE,
                1.49,
                false,
            )),
            Bsdf::RoughPlastic(RoughPlastic::new(
                microfacet::MicrofacetKind::Beckmann,
                0.3,
                true,
                Vec3::splat(0.9),
                Vec3::ONE,
                1.49,
                true,
            )),
            Bsdf::Principled(Principled {
                base_color: Vec3::new(0.8, 0.2, 0.1),
                roughness: 0.3,
                clearcoat: 0.5,
                clearcoat_gloss: 0.8,
                sheen: 0.3,
                ..Principled::new()
            }),
            Bsdf::Principled(Principled {
                base_color: Vec3::new(0.9, 0.7, 0.3),
                roughness: 0.2,
                metallic: 1.0,
                anisotropic: 0.5,
                ..Principled::new()
            }),
            rough_glass(microfacet::MicrofacetKind::Ggx, 0.3, true),
            rough_glass(microfacet::MicrofacetKind::Beckmann, 0.2, true),
            rough_glass(microfacet::MicrofacetKind::Beckmann, 0.5, false),
            Bsdf::ThinDielectric(ThinDielectric {
                eta: 1.5,
                specular_reflectance: Vec3::ONE,
                specular_transmittance: Vec3::ONE,
            }),
            Bsdf::PrincipledThin(PrincipledThin {
                base_color: Vec3::new(0.8, 0.3, 0.2),
                roughness: 0.3,
                spec_trans: 0.6,
                eta: 1.4,
                diff_trans: 0.8,
                spec_tint: 0.5,
                ..PrincipledThin::new()
            }),
            Bsdf::PrincipledThin(PrincipledThin {
                base_color: Vec3::new(0.5, 0.7, 0.9),
                roughness: 0.25,
                anisotropic: 0.6,
                spec_trans: 0.3,
                eta: 1.6,
                diff_trans: 1.5,
                ..PrincipledThin::new()
            }),
        ]
    }

    /// A rough glass of index 1.5.
    fn rough_glass(kind: microfacet::MicrofacetKind, alpha: f32, visible: bool) -> Bsdf {
        Bsdf::RoughDielectric(RoughDielectric {
            distribution: microfacet::Microfacet::new(kind, alpha, alpha, visible),
            eta: 1.5,
            specular_reflectance: Vec3::ONE,
            specular_transmittance: Vec3::ONE,
        })
    }

    /// A rough conductor of eta 2, k 4 (peer-tests.md's case).
    fn rough(kind: microfacet::MicrofacetKind, au: f32, av: f32, visible: bool) -> Bsdf {
        Bsdf::RoughConductor(RoughConductor {
            distribution: microfacet::Microfacet::new(kind, au, av, visible),
            eta_k: Some((Vec3::splat(2.0), Vec3::splat(4.0))),
            specular: Vec3::ONE,
        })
    }

    /// The energy check of peer-tests.md (pbrt-v4 `bsdfs_test.cpp`): for 10 random outgoing
    /// directions, the mean of f |cos| / pdf over 16384 samples stays below 1.01; and each
    /// non-delta sample's weight is f cos / pdf.
    #[test]
    fn sample_weights_are_f_cos_over_pdf_and_conserve_energy() {
        let frame = ShadingFrame::new(Vec3::Z);
        let mut rng = SampleRng::new(3, 0, 0, 0);
        for bsdf in bsdfs() {
            for _ in 0..10 {
                let wo = crate::sampling::warp::cosine_hemisphere((rng.next_f32(), rng.next_f32()));
                let mut sum = 0.0f64;
                let count = 16384;
                for _ in 0..count {
                    let u = (rng.next_f32(), rng.next_f32());
                    if let Some(s) = bsdf.sample(&frame, wo, true, u, rng.next_f32()) {
                        if !s.delta {
                            let expected =
                                bsdf.eval(&frame, wo, s.wi, true) * s.wi.dot(frame.n).abs() / s.pdf;
                            let close = |a: f32, b: f32| (a - b).abs() <= 1e-4 * b.abs().max(1.0);
                            assert!(
                                (0..3).all(|c| close(s.weight[c], expected[c])),
                                "{bsdf:?}: weight {} against {expected}",
                                s.weight
                            );
                            // a microfacet BSDF's density from the half vector of ω_o and
                            // ω_i, not the sampled normal: equal but for rounding
                            let pdf = bsdf.pdf(&frame, wo, s.wi, true);
                            assert!((s.pdf - pdf).abs() <= 1e-4 * pdf, "{bsdf:?}");
                        }
                        sum += s.weight.x as f64;
                    }
                }
                let mean = sum / count as f64;
                assert!(mean < 1.01, "{bsdf:?}: albedo {mean}");
            }
        }
    }

    /// Below the surface, or seen from below, the reflection-only lobes are zero.
    #[test]
    fn reflection_lobes_are_zero_across_the_surface() {
        let frame = ShadingFrame::new(Vec3::Z);
        let (up, down) = (
            Vec3::new(0.3, 0.0, 0.95).normalize(),
            Vec3::new(0.0, 0.3, -0.95).normalize(),
        );
        for bsdf in bsdfs()
            .into_iter()
            .filter(|b| !b.transmits() && b.has_glossy())
        {
            assert_ne!(bsdf.eval(&frame, up, up, true), Vec3::ZERO);
            assert_eq!(bsdf.eval(&frame, up, down, true), Vec3::ZERO);
            assert_eq!(bsdf.eval(&frame, down, up, true), Vec3::ZERO);
            assert_eq!(bsdf.pdf(&frame, down, up, true), 0.0);
        }
    }
}
