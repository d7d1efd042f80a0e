//! Materials: how a surface scatters the light that reaches it.
//!
//! The lecture's materials "have" up to three behaviours (lecture 4, Algorithms 1 and 2):
//! a glossy/diffuse part lit by the point lights (the Phong model of the previous class), a
//! perfect specular reflection (`hasSpecular`) and a perfect specular transmission
//! (`hasTransmission`). Each variant of [`Bsdf`] states which it has.
//!
//! All quantities are physical: reflectances are fractions in [0, 1] per RGB channel and the
//! glossy part is a BRDF in 1/sr, so that a surface never reflects more than it receives.

pub mod phong;
pub mod sampling;

pub use phong::{diffuse_brdf, phong_brdf};
pub use sampling::BsdfSample;

use glam::Vec3;

/// How a surface transmits light, for the materials that do.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Transmission {
    /// Index of refraction of the inside relative to the outside (where the normal points).
    pub ior: f32,
    /// Colour filter applied to the transmitted light (1 = clear).
    pub tint: Vec3,
    /// `false`: the lecture's perfect refraction, all light is transmitted unless it reflects
    /// totally. `true`: a real dielectric, the Fresnel reflectance F goes to the mirror
    /// direction and 1 - F is transmitted.
    pub fresnel: bool,
}

/// A surface material: how it scatters light, from which sides, and what it emits.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Material {
    pub bsdf: Bsdf,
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
}

impl Material {
    /// A two-sided, non-emissive material.
    pub fn two_sided(bsdf: Bsdf) -> Self {
        Material {
            bsdf,
            two_sided: true,
            emission: Vec3::ZERO,
            emission_two_sided: true,
        }
    }

    /// A one-sided, non-emissive material.
    pub fn one_sided(bsdf: Bsdf) -> Self {
        Material {
            bsdf,
            two_sided: false,
            emission: Vec3::ZERO,
            emission_two_sided: false,
        }
    }

    /// Whether the surface scatters light arriving at the side the ray comes from.
    #[inline]
    pub fn scatters_on(&self, front: bool) -> bool {
        front || self.two_sided || self.bsdf.transmission().is_some()
    }
}

/// How a surface scatters light.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Bsdf {
    /// Lambertian: f = R / π.
    Diffuse { reflectance: Vec3 },
    /// The normalised Phong model plus an optional perfect mirror term:
    /// f = R / π + k_s (n + 2) / (2π) cos^n α, and `mirror` times the reflected radiance.
    Phong {
        diffuse: Vec3,
        specular: Vec3,
        exponent: f32,
        mirror: Vec3,
    },
    /// A perfect mirror reflecting the fraction `reflectance` of the light.
    Mirror { reflectance: Vec3 },
    /// A smooth metal: the complex Fresnel reflectance of index `eta` + i `k` (per channel,
    /// relative to the outside), times `specular`.
    Conductor { eta: Vec3, k: Vec3, specular: Vec3 },
    /// A smooth transparent object: glass, water.
    Transparent(Transmission),
}

impl Bsdf {
    /// The BRDF of the non-specular part (the part lit by point lights through shadow rays),
    /// for unit directions `wo` (to the viewer) and `wi` (to the light) on the side of the unit
    /// normal `n`.
    #[inline]
    pub fn brdf(&self, wo: Vec3, wi: Vec3, n: Vec3) -> Vec3 {
        match *self {
            Bsdf::Diffuse { reflectance } => diffuse_brdf(reflectance),
            Bsdf::Phong {
                diffuse,
                specular,
                exponent,
                ..
            } => diffuse_brdf(diffuse) + phong_brdf(specular, exponent, wo, wi, n),
            Bsdf::Mirror { .. } | Bsdf::Conductor { .. } | Bsdf::Transparent(_) => Vec3::ZERO,
        }
    }

    /// Whether point lights light this surface directly (it has a non-specular part).
    pub fn has_glossy(&self) -> bool {
        matches!(self, Bsdf::Diffuse { .. } | Bsdf::Phong { .. })
    }

    /// The diffuse reflectance R, which the ambient term multiplies.
    pub fn diffuse_reflectance(&self) -> Vec3 {
        match *self {
            Bsdf::Diffuse { reflectance } => reflectance,
            Bsdf::Phong { diffuse, .. } => diffuse,
            _ => Vec3::ZERO,
        }
    }

    /// The lecture's `hasSpecular()`: the fraction reflected into the mirror direction, for
    /// light arriving at cos θ = `cos_theta` from the normal.
    pub fn mirror_reflectance(&self, cos_theta: f32) -> Option<Vec3> {
        match *self {
            Bsdf::Mirror { reflectance } => Some(reflectance),
            Bsdf::Conductor { eta, k, specular } => {
                Some(specular * crate::optics::fresnel_conductor(cos_theta, eta, k))
            }
            Bsdf::Phong { mirror, .. } if mirror != Vec3::ZERO => Some(mirror),
            _ => None,
        }
    }

    /// The lecture's `hasTransmission()`.
    pub fn transmission(&self) -> Option<Transmission> {
        match *self {
            Bsdf::Transparent(t) => Some(t),
            _ => None,
        }
    }
}
