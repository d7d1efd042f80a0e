//! The principled BSDF (Mitsuba's `principled`): the Disney BSDF of B. Burley, "Physically
//! Based Shading at Disney" (SIGGRAPH 2012 course) and "Extending the Disney BRDF to a BSDF
//! with Integrated Subsurface Scattering" (SIGGRAPH 2015 course), with Mitsuba 3.9.1's
//! parameters, defaults and semantics (src/bsdfs/principled.cpp and principledhelpers.h,
//! whose formulas are followed here; the code is Snell's). Its lobes:
//! * diffuse: Burley's diffuse with retro-reflection, blended with the Hanrahan-Krueger "fake
//!   subsurface" by `flatness`, weight (1 - metallic)(1 - spec_trans), front side only;
//! * sheen: `sheen` (1 - metallic) F_Schlick(ω_i . h), tinted towards the base colour by
//!   `sheen_tint`; Mitsuba adds it only where the diffuse lobe is active;
//! * the main specular reflection: anisotropic GGX (α from `roughness`^2 and `anisotropic`,
//!   Burley 2012, addendum B) with Mitsuba's Fresnel: the dielectric one, mixed with Schlick
//!   terms of the base colour (`metallic`) and of its hue (`spec_tint`); from inside only
//!   the dielectric one, times (1 - metallic) spec_trans;
//! * the specular transmission: rough dielectric refraction (Walter et al. 2007) of relative
//!   index `eta`, coloured by √base_color, weight (1 - metallic) spec_trans;
//! * the clearcoat: GTR1 normals ([`Gtr1`], α from 0.1 to 0.001 by `clearcoat_gloss`), Schlick
//!   Fresnel of R0 = 0.04, a separable Smith GGX G of α 0.25, weight `clearcoat` / 4. As in
//!   Mitsuba it is f = clearcoat/4 F D G, without the 1 / (4 cos θ_i cos θ_o) of a microfacet
//!   BRDF (Burley's code has it inside his G; Mitsuba's G is Smith's own).
//!
//! Sampling (Mitsuba's): one visible normal m of the GGX distribution (from ω_o, mirrored above
//! the surface) is drawn first; a lobe is then chosen by `u_lobe` with Mitsuba's
//! probabilities: outside, diffuse ∝ (1 - metallic)(1 - spec_trans)
//! `diffuse_reflectance_sampling_rate`, clearcoat ∝ clearcoat/4 `clearcoat_sampling_rate`,
//! reflection ∝ rate (1 - bsdf (1 - F(m))) and transmission ∝ rate bsdf (1 - F(m)) with
//! rate = `main_specular_sampling_rate`; inside, reflection F and transmission 1 - F. The pdf
//! is that mixture's.
//!
//! Coordinates: Mitsuba evaluates in the surface's own frame (z outwards), Snell's frame has z
//! on ω_o's side; `front` false mirrors z. Anisotropy follows the frame's tangents
//! (`frame.to_local`). Mitsuba's light-tracing (importance) mode is not needed here: f has the
//! radiance mode's (η_i/η_t)^2 on refraction.

use super::microfacet::{Microfacet, MicrofacetKind};
use super::BsdfSample;
use crate::geometry::ShadingFrame;
use crate::params::{Params, SceneError};
use crate::sampling::warp::cosine_hemisphere;
use glam::Vec3;
use std::f32::consts::{FRAC_1_PI, PI, TAU};

/// The Disney BSDF's parameters, as Mitsuba has them (each weight in [0, 1]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Principled {
    pub base_color: Vec3,
    pub roughness: f32,
    pub anisotropic: f32,
    pub metallic: f32,
    pub spec_trans: f32,
    pub spec_tint: f32,
    pub sheen: f32,
    pub sheen_tint: f32,
    pub flatness: f32,
    pub clearcoat: f32,
    pub clearcoat_gloss: f32,
    /// The relative index of refraction, inside over outside (from `eta` or `specular`).
    pub eta: f32,
    /// How `eta` was given: kept to redo Mitsuba's adjustments when a texture turns the
    /// transmission on.
    pub eta_from: EtaFrom,
    /// Whether the scene gives `spec_trans` (other than a number 0): Mitsuba's
    /// `m_has_spec_trans`, which decides whether ω_o may be inside and adjusts `eta`.
    pub has_spec_trans: bool,
    pub diffuse_rate: f32,
    pub specular_rate: f32,
    pub clearcoat_rate: f32,
}

/// Where the index of refraction comes from: `eta` itself, or Mitsuba's `specular`,
/// η = 2 / (1 - √(0.08 specular)) - 1 (Burley 2015, section 5.2's mapping of R0 = 0.08 specular).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum EtaFrom {
    Eta(f32),
    Specular(f32),
}

impl EtaFrom {
    /// The index, with Mitsuba's changes for a transmitting surface (η = 1 and specular = 0 are
    /// implausible there: 1.001 and 1e-3 instead).
    pub fn eta(self, transmits: bool) -> f32 {
        match self {
            EtaFrom::Eta(eta) if transmits && eta == 1.0 => 1.001,
            EtaFrom::Eta(eta) => eta,
            EtaFrom::Specular(s) => {
                let s = if transmits && s == 0.0 { 1e-3 } else { s };
                2.0 / (1.0 - (0.08 * s).sqrt()) - 1.0
            }
        }
    }
}

/// The luminance of linear sRGB as Mitsuba 3 computes it (`mitsuba::luminance`, RGB modes).
#[inline]
pub(crate) fn mitsuba_luminance(c: Vec3) -> f32 {
    c.dot(Vec3::new(0.212671, 0.715160, 0.072169))
}

/// The base colour divided by its luminance (its hue), or white for black.
#[inline]
pub(crate) fn hue(base_color: Vec3) -> Vec3 {
    let lum = mitsuba_luminance(base_color);
    if lum > 0.0 {
        base_color / lum
    } else {
        Vec3::ONE
    }
}

/// Schlick's weight (1 - cos)^5, cos clamped to [0, 1].
#[inline]
pub(crate) fn schlick_weight(cos: f32) -> f32 {
    let m = (1.0 - cos).clamp(0.0, 1.0);
    let m2 = m * m;
    m2 * m2 * m
}

/// The unpolarised dielectric Fresnel reflectance for cos θ_i = `cos_i` to the normal (negative
/// from inside) and relative index `eta`, as Mitsuba's `fresnel`: (F, cos θ_t (signed
/// opposite to cos θ_i), η_it, η_ti).
#[inline]
pub(crate) fn fresnel(cos_i: f32, eta: f32) -> (f32, f32, f32, f32) {
    let (eta_it, eta_ti) = if cos_i >= 0.0 {
        (eta, 1.0 / eta)
    } else {
        (1.0 / eta, eta)
    };
    let cos_t_sqr = 1.0 - eta_ti * eta_ti * (1.0 - cos_i * cos_i);
    let (ci, ct) = (cos_i.abs(), cos_t_sqr.max(0.0).sqrt());
    let r = if eta == 1.0 {
        0.0
    } else if ci == 0.0 {
        1.0
    } else {
        let a_s = (ci - eta_it * ct) / (ci + eta_it * ct);
        let a_p = (ct - eta_it * ci) / (ct + eta_it * ci);
        0.5 * (a_s * a_s + a_p * a_p)
    };
    (r, if cos_i >= 0.0 { -ct } else { ct }, eta_it, eta_ti)
}

/// Schlick's approximation R0 + (1 - R0) w for light at cos θ_i = `cos_i` to a microfacet of
/// relative index `eta`, w of the transmitted angle when entering a less dense medium
/// (Mitsuba's `calc_schlick`).
#[inline]
pub(crate) fn schlick<T>(r0: T, cos_i: f32, eta: f32) -> T
where
    T: Copy + std::ops::Mul<f32, Output = T> + std::ops::Add<f32, Output = T>,
{
    let (eta_it, eta_ti) = if cos_i >= 0.0 {
        (eta, 1.0 / eta)
    } else {
        (1.0 / eta, eta)
    };
    let w = if eta_it > 1.0 {
        schlick_weight(cos_i.abs())
    } else {
        let cos_t_sqr = 1.0 - eta_ti * eta_ti * (1.0 - cos_i * cos_i);
        schlick_weight(cos_t_sqr.max(0.0).sqrt())
    };
    r0 * (1.0 - w) + w
}

/// Schlick's R0 of relative index η: ((η - 1) / (η + 1))^2.
#[inline]
pub(crate) fn schlick_r0(eta: f32) -> f32 {
    let r = (eta - 1.0) / (eta + 1.0);
    r * r
}

/// The GGX roughness along the frame's two tangents (Burley 2012, addendum B: α = roughness^2,
/// aspect = √(1 - 0.9 anisotropic)), each at least 0.001 as in Mitsuba's `calc_dist_params`.
#[inline]
pub(crate) fn alphas(roughness: f32, anisotropic: f32) -> (f32, f32) {
    let r2 = roughness * roughness;
    let aspect = (1.0 - 0.9 * anisotropic).sqrt();
    ((r2 / aspect).max(0.001), (r2 * aspect).max(0.001))
}

/// Whether the microfacet `m` is seen from both `wo` and `wi` on the sides a reflection
/// (`reflection`) or refraction needs, taking the side of `wo` (`cos_o`) as the front
/// (Mitsuba's `mac_mic_compatibility`).
#[inline]
pub(crate) fn compatible(m: Vec3, wo: Vec3, wi: Vec3, cos_o: f32, reflection: bool) -> bool {
    let m = if cos_o < 0.0 { -m } else { m };
    wo.dot(m) > 0.0
        && if reflection {
            wi.dot(m) > 0.0
        } else {
            wi.dot(m) < 0.0
        }
}

/// Burley's "generalised Trowbridge-Reitz" distribution with γ = 1 (Burley 2012, addendum B,
/// eq. 4), D(m) = (α^2 - 1) / (π ln α^2 (1 + (α^2 - 1) cos^2 θ_m)), the clearcoat's; sampled as
/// a whole (not its visible normals), as in Mitsuba's `GTR1Isotropic`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Gtr1 {
    pub alpha: f32,
}

impl Gtr1 {
    pub fn d(&self, m: Vec3) -> f32 {
        let a2 = self.alpha * self.alpha;
        let d = (a2 - 1.0) / (PI * a2.ln() * (1.0 + (a2 - 1.0) * m.z * m.z));
        if d * m.z > 1e-20 {
            d
        } else {
            0.0
        }
    }

    /// The density of [`Gtr1::sample`]'s normals, D(m) cos θ_m.
    pub fn pdf(&self, m: Vec3) -> f32 {
        if m.z < 0.0 {
            0.0
        } else {
            m.z * self.d(m)
        }
    }

    /// cos^2 θ = (1 - α^(2(1 - u))) / (1 - α^2) (Burley 2012, addendum B, eq. 5).
    pub fn sample(&self, u: (f32, f32)) -> Vec3 {
        let a2 = self.alpha * self.alpha;
        let (sin_phi, cos_phi) = (TAU * u.0).sin_cos();
        let cos2 = (1.0 - a2.powf(1.0 - u.1)) / (1.0 - a2);
        let sin_theta = (1.0 - cos2).max(0.0).sqrt();
        Vec3::new(
            cos_phi * sin_theta,
            sin_phi * sin_theta,
            cos2.max(0.0).sqrt(),
        )
    }
}

/// Smith's G1 of an isotropic GGX of roughness `alpha` (Mitsuba's `smith_ggx1`, the clearcoat's).
#[inline]
fn smith_ggx1(v: Vec3, m: Vec3, alpha: f32) -> f32 {
    if v.dot(m) * v.z <= 0.0 {
        return 0.0;
    }
    if v.z == 1.0 {
        return 1.0;
    }
    let cos2 = v.z * v.z;
    let tan2 = (1.0 - cos2) / cos2;
    2.0 / (1.0 + (1.0 + alpha * alpha * tan2).sqrt())
}

/// Burley's diffuse with retro-reflection (2015, eq. 4) blended by `flatness` with the fake
/// subsurface (2012, section 5.3), as Mitsuba's principled and principledthin have it: the
/// factor of base_color / π, for |cos θ_o| = `abs_o`, |cos θ_i| = `abs_i` and cos θ_d =
/// `cos_d` (ω_i to the half vector).
#[inline]
pub(crate) fn diffuse_shape(
    roughness: f32,
    flatness: f32,
    abs_o: f32,
    abs_i: f32,
    cos_d: f32,
) -> f32 {
    let (f_i, f_o) = (schlick_weight(abs_i), schlick_weight(abs_o));
    let f_diff = (1.0 - 0.5 * f_o) * (1.0 - 0.5 * f_i);
    let rr = 2.0 * roughness * cos_d * cos_d;
    let f_retro = rr * (f_i + f_o + f_i * f_o * (rr - 1.0));
    let lambert = f_diff + f_retro;
    if flatness > 0.0 {
        let fss90 = rr / 2.0;
        let fss = (1.0 + (fss90 - 1.0) * f_i) * (1.0 + (fss90 - 1.0) * f_o);
        let f_ss = 1.25 * (fss * (1.0 / (abs_i + abs_o) - 0.5) + 0.5);
        lambert + (f_ss - lambert) * flatness
    } else {
        lambert
    }
}

/// The sheen's colour (Burley 2012, section 5.4): white tinted towards the base colour's hue
/// by `sheen_tint`.
#[inline]
pub(crate) fn sheen_color(base_color: Vec3, sheen_tint: f32) -> Vec3 {
    Vec3::ONE + (hue(base_color) - Vec3::ONE) * sheen_tint
}

/// A weight of [0, 1], `default` if not given.
pub(crate) fn weight(p: &mut Params, name: &str, default: f32) -> Result<f32, SceneError> {
    weight_up_to(p, name, default, 1.0)
}

/// A weight of [0, `max`], `default` if not given.
pub(crate) fn weight_up_to(
    p: &mut Params,
    name: &str,
    default: f32,
    max: f32,
) -> Result<f32, SceneError> {
    let loc = p.loc_of(&[name]);
    let x = p.float_or(&[name], default)?;
    if !(0.0..=max).contains(&x) {
        return Err(p.error(
            &loc.unwrap_or_else(|| p.kind_loc.clone()),
            format!("{name} must be within [0, {max}], not {x}"),
        ));
    }
    Ok(x)
}

/// The lobe-selection probabilities (diffuse, clearcoat, transmission, reflection), summing to
/// 1, for F = `f` the dielectric Fresnel reflectance at the sampled or half-vector normal.
struct LobeProbabilities {
    diffuse: f32,
    clearcoat: f32,
    transmission: f32,
    reflection: f32,
}

impl Principled {
    /// The parameters a scene may texture (slots of [`Principled::set_textured`]), as
    /// Mitsuba's `props.texture` reads them.
    pub const TEXTURED: &'static [&'static str] = &[
        "base_color",
        "roughness",
        "anisotropic",
        "metallic",
        "spec_trans",
        "spec_tint",
        "sheen",
        "sheen_tint",
        "flatness",
        "clearcoat",
        "clearcoat_gloss",
    ];

    /// Sets textured parameter `slot` to its value at a hit (a textured `spec_trans` turns
    /// the transmission on, as Mitsuba's flag for any texture does).
    #[inline]
    pub fn set_textured(&mut self, slot: usize, value: Vec3) {
        let x = value.x;
        match slot {
            0 => self.base_color = value,
            1 => self.roughness = x,
            2 => self.anisotropic = x,
            3 => self.metallic = x,
            4 => {
                self.spec_trans = x;
                if !self.has_spec_trans {
                    self.has_spec_trans = true;
                    self.eta = self.eta_from.eta(true);
                }
            }
            5 => self.spec_tint = x,
            6 => self.sheen = x,
            7 => self.sheen_tint = x,
            8 => self.flatness = x,
            9 => self.clearcoat = x,
            _ => self.clearcoat_gloss = x,
        }
    }

    /// Mitsuba's parameters and defaults: `base_color` (0.5), `roughness` (0.5),
    /// `anisotropic`, `metallic`, `spec_trans`, `spec_tint`, `sheen`, `sheen_tint`,
    /// `flatness`, `clearcoat`, `clearcoat_gloss` (all 0, all in [0, 1]); `eta` or, not both,
    /// `specular` (default 0.5, η = 2 / (1 - √(0.08 specular)) - 1); the sampling rates
    /// `diffuse_reflectance_sampling_rate`, `main_specular_sampling_rate`,
    /// `clearcoat_sampling_rate` (all 1).
    pub fn from_params(p: &mut Params) -> Result<Self, SceneError> {
        let spec_trans = weight(p, "spec_trans", 0.0)?;
        // Mitsuba's `get_flag`: given, other than as the number 0
        let has_spec_trans = spec_trans != 0.0;
        let eta_from = if p.has(&["eta"]) {
            if p.has(&["specular"]) {
                return Err(p.error_at_kind("give either `eta` or `specular`, not both"));
            }
            EtaFrom::Eta(p.positive_or(&["eta"], 1.5)?)
        } else {
            EtaFrom::Specular(weight(p, "specular", 0.5)?)
        };
        let b = Principled {
            base_color: p.fraction_or(&["base_color"], Vec3::splat(0.5))?,
            roughness: weight(p, "roughness", 0.5)?,
            anisotropic: weight(p, "anisotropic", 0.0)?,
            metallic: weight(p, "metallic", 0.0)?,
            spec_trans,
            spec_tint: weight(p, "spec_tint", 0.0)?,
            sheen: weight(p, "sheen", 0.0)?,
            sheen_tint: weight(p, "sheen_tint", 0.0)?,
            flatness: weight(p, "flatness", 0.0)?,
            clearcoat: weight(p, "clearcoat", 0.0)?,
            clearcoat_gloss: weight(p, "clearcoat_gloss", 0.0)?,
            eta: eta_from.eta(has_spec_trans),
            eta_from,
            has_spec_trans,
            diffuse_rate: p.non_negative_or(&["diffuse_reflectance_sampling_rate"], 1.0)?,
            specular_rate: p.non_negative_or(&["main_specular_sampling_rate"], 1.0)?,
            clearcoat_rate: p.non_negative_or(&["clearcoat_sampling_rate"], 1.0)?,
        };
        Ok(b)
    }

    /// The built-in defaults with `eta` from the default `specular` (for tests).
    pub fn new() -> Self {
        Principled {
            base_color: Vec3::splat(0.5),
            roughness: 0.5,
            anisotropic: 0.0,
            metallic: 0.0,
            spec_trans: 0.0,
            spec_tint: 0.0,
            sheen: 0.0,
            sheen_tint: 0.0,
            flatness: 0.0,
            clearcoat: 0.0,
            clearcoat_gloss: 0.0,
            eta: EtaFrom::Specular(0.5).eta(false),
            eta_from: EtaFrom::Specular(0.5),
            has_spec_trans: false,
            diffuse_rate: 1.0,
            specular_rate: 1.0,
            clearcoat_rate: 1.0,
        }
    }

    /// The same with the index from `eta_from`, transmitting if `spec_trans` > 0.
    pub fn with_eta(mut self, eta_from: EtaFrom) -> Self {
        self.has_spec_trans = self.spec_trans != 0.0;
        self.eta_from = eta_from;
        self.eta = eta_from.eta(self.has_spec_trans);
        self
    }

    /// The weight of the transmitting lobes, (1 - metallic) spec_trans (0 unless the scene
    /// turns the transmission on).
    #[inline]
    fn bsdf_weight(&self) -> f32 {
        if self.has_spec_trans {
            (1.0 - self.metallic) * self.spec_trans
        } else {
            0.0
        }
    }

    #[inline]
    fn specular_distribution(&self) -> Microfacet {
        let (ax, ay) = alphas(self.roughness, self.anisotropic);
        Microfacet::new(MicrofacetKind::Ggx, ax, ay, true)
    }

    #[inline]
    fn clearcoat_distribution(&self) -> Gtr1 {
        Gtr1 {
            alpha: 0.1 + (0.001 - 0.1) * self.clearcoat_gloss,
        }
    }

    /// Mitsuba's lobe probabilities for ω_o on the front (`front_side`) or inside.
    #[inline]
    fn probabilities(&self, front_side: bool, f: f32) -> LobeProbabilities {
        let bsdf = self.bsdf_weight();
        let brdf = (1.0 - self.metallic) * (1.0 - self.spec_trans);
        let (diffuse, clearcoat, transmission, reflection) = if front_side {
            (
                brdf * self.diffuse_rate,
                0.25 * self.clearcoat * self.clearcoat_rate,
                self.specular_rate * bsdf * (1.0 - f),
                self.specular_rate * (1.0 - bsdf * (1.0 - f)),
            )
        } else {
            (0.0, 0.0, if self.has_spec_trans { 1.0 - f } else { 0.0 }, f)
        };
        let rcp = 1.0 / (diffuse + clearcoat + transmission + reflection);
        LobeProbabilities {
            diffuse: diffuse * rcp,
            clearcoat: clearcoat * rcp,
            transmission: transmission * rcp,
            reflection: reflection * rcp,
        }
    }

    /// The half vector of ω_o and ω_i (in the surface's frame, z outwards), towards the
    /// outside, for a reflection or a refraction of relative index `eta_path` along the path.
    #[inline]
    fn half_vector(wo: Vec3, wi: Vec3, reflect: bool, eta_path: f32) -> Vec3 {
        let wh = (wo + wi * if reflect { 1.0 } else { eta_path }).normalize();
        if wh.z < 0.0 {
            -wh
        } else {
            wh
        }
    }

    /// f (without the cosine) in the surface's frame (z outwards; `wo.z` < 0 inside), as
    /// Mitsuba's `eval` in radiance mode divided by |cos θ_i|.
    pub fn eval_local(&self, wo: Vec3, wi: Vec3) -> Vec3 {
        let (cos_o, cos_i) = (wo.z, wi.z);
        if cos_o == 0.0 || cos_i == 0.0 {
            return Vec3::ZERO;
        }
        let front_side = cos_o > 0.0;
        let bsdf = self.bsdf_weight();
        if !front_side && bsdf <= 0.0 {
            return Vec3::ZERO;
        }
        let brdf = (1.0 - self.metallic) * (1.0 - self.spec_trans);
        let reflect = cos_o * cos_i > 0.0;
        let eta_path = if front_side { self.eta } else { 1.0 / self.eta };
        let wh = Self::half_vector(wo, wi, reflect, eta_path);
        let (f_dielectric, _, _, _) = fresnel(wo.dot(wh), self.eta);
        let dist = self.specular_distribution();
        let mut value = Vec3::ZERO;
        if reflect {
            if compatible(wh, wo, wi, cos_o, true) {
                if f_dielectric > 0.0 {
                    let f = self.principled_fresnel(f_dielectric, wo.dot(wh), front_side, bsdf);
                    let dg = dist.d(wh) * dist.g(wo, wi, wh);
                    value += f * (dg / (4.0 * (cos_o * cos_i).abs()));
                }
                if front_side && self.clearcoat > 0.0 {
                    let fcc = schlick(0.04, wo.dot(wh), self.eta);
                    let dcc = self.clearcoat_distribution().d(wh);
                    let gcc = smith_ggx1(wo, wh, 0.25) * smith_ggx1(wi, wh, 0.25);
                    value += Vec3::splat(0.25 * self.clearcoat * fcc * dcc * gcc);
                }
            }
            if front_side && brdf > 0.0 {
                value += self.diffuse_and_sheen(wo, wi, wh, brdf);
            }
        } else if bsdf > 0.0 && compatible(wh, wo, wi, cos_o, false) && f_dielectric < 1.0 {
            // Walter et al. 2007, eq. 21, with the radiance's (η_i/η_t)^2 = 1 / η_path^2, which
            // cancels the η_path^2 of the Jacobian
            let (dot_o, dot_i) = (wo.dot(wh), wi.dot(wh));
            let denom = dot_o + eta_path * dot_i;
            let dg = dist.d(wh) * dist.g(wo, wi, wh);
            let t =
                ((1.0 - f_dielectric) * dg * dot_o * dot_i / (cos_o * cos_i * denom * denom)).abs();
            value += self.base_color.powf(0.5) * (bsdf * t);
        }
        value
    }

    /// Mitsuba's `principled_fresnel`: outside, the dielectric F for the untinted part and
    /// Schlick terms of the base colour (metallic) and its hue (spec_tint); inside, bsdf F.
    #[inline]
    fn principled_fresnel(&self, f_dielectric: f32, cos: f32, front_side: bool, bsdf: f32) -> Vec3 {
        if !front_side {
            return Vec3::splat(bsdf * f_dielectric);
        }
        let mut f_schlick = Vec3::ZERO;
        if self.metallic > 0.0 {
            f_schlick += self.metallic * schlick(self.base_color, cos, self.eta);
        }
        if self.spec_tint > 0.0 {
            let eta_it = if cos >= 0.0 { self.eta } else { 1.0 / self.eta };
            let r0 = hue(self.base_color) * schlick_r0(eta_it);
            f_schlick += (1.0 - self.metallic) * self.spec_tint * schlick(r0, cos, self.eta);
        }
        Vec3::splat((1.0 - self.metallic) * (1.0 - self.spec_tint) * f_dielectric) + f_schlick
    }

    /// Burley's diffuse with retro-reflection, the fake subsurface and the sheen, f without
    /// the cosine ([`diffuse_shape`], [`sheen_color`]).
    #[inline]
    fn diffuse_and_sheen(&self, wo: Vec3, wi: Vec3, wh: Vec3, brdf: f32) -> Vec3 {
        let cos_d = wh.dot(wi);
        let shape = diffuse_shape(self.roughness, self.flatness, wo.z.abs(), wi.z.abs(), cos_d);
        let mut value = self.base_color * (brdf * FRAC_1_PI * shape);
        if self.sheen > 0.0 && self.metallic < 1.0 {
            let tint = sheen_color(self.base_color, self.sheen_tint);
            value += tint * (self.sheen * (1.0 - self.metallic) * schlick_weight(cos_d.abs()));
        }
        value
    }

    /// The density of [`Principled::sample`]'s directions in the surface's frame.
    pub fn pdf_local(&self, wo: Vec3, wi: Vec3) -> f32 {
        let (cos_o, cos_i) = (wo.z, wi.z);
        if cos_o == 0.0 {
            return 0.0;
        }
        let front_side = cos_o > 0.0;
        if !front_side && self.bsdf_weight() <= 0.0 {
            return 0.0;
        }
        let reflect = cos_o * cos_i > 0.0;
        let refract = cos_o * cos_i < 0.0;
        let eta_path = if front_side { self.eta } else { 1.0 / self.eta };
        let wh = Self::half_vector(wo, wi, reflect, eta_path);
        let (f_dielectric, _, _, _) = fresnel(wo.dot(wh), self.eta);
        let prob = self.probabilities(front_side, f_dielectric);
        let (dot_o, dot_i) = (wo.dot(wh), wi.dot(wh));
        let jacobian = if reflect || !self.has_spec_trans {
            (1.0 / (4.0 * dot_i)).abs()
        } else {
            let denom = dot_o + eta_path * dot_i;
            (eta_path * eta_path * dot_i / (denom * denom)).abs()
        };
        let wo_up = if front_side { wo } else { -wo };
        let mut pdf = 0.0;
        if reflect && compatible(wh, wo, wi, cos_o, true) {
            let spec = self.specular_distribution().pdf(wo_up, wh);
            let cc = if prob.clearcoat > 0.0 {
                prob.clearcoat * self.clearcoat_distribution().pdf(wh)
            } else {
                0.0
            };
            pdf += (prob.reflection * spec + cc) * jacobian;
        }
        if reflect {
            pdf += prob.diffuse * cos_i * FRAC_1_PI;
        }
        if refract && self.has_spec_trans && compatible(wh, wo, wi, cos_o, false) {
            pdf += prob.transmission * self.specular_distribution().pdf(wo_up, wh) * jacobian;
        }
        pdf
    }

    /// A direction ω_i in the surface's frame, with `u` for the normal or the cosine-weighted
    /// direction and `u_lobe` for the lobe (Mitsuba's `sample`): (ω_i, whether refracted).
    pub fn sample_local(&self, wo: Vec3, u: (f32, f32), u_lobe: f32) -> Option<(Vec3, bool)> {
        let cos_o = wo.z;
        let front_side = cos_o > 0.0;
        if cos_o == 0.0 || (!front_side && self.bsdf_weight() <= 0.0) {
            return None;
        }
        let wo_up = if front_side { wo } else { -wo };
        let (m, _) = self.specular_distribution().sample(wo_up, u);
        let (f_dielectric, cos_t, _, eta_ti) = fresnel(wo.dot(m), self.eta);
        let prob = self.probabilities(front_side, f_dielectric);
        if u_lobe < prob.diffuse {
            return Some((cosine_hemisphere(u), false));
        }
        // the normal (towards the outside) and the direction
        let (m, wi, reflection) = if u_lobe < prob.diffuse + prob.clearcoat {
            let m_cc = self.clearcoat_distribution().sample(u);
            (m_cc, reflect(wo, m_cc), true)
        } else if u_lobe < prob.diffuse + prob.clearcoat + prob.transmission {
            // refraction through m (Walter et al. 2007, eq. 40), cos θ_t signed as Mitsuba's
            (m, m * (wo.dot(m) * eta_ti + cos_t) - wo * eta_ti, false)
        } else {
            (m, reflect(wo, m), true)
        };
        let side_ok = if reflection {
            cos_o * wi.z > 0.0
        } else {
            cos_o * wi.z < 0.0
        };
        if !side_ok || !compatible(m, wo, wi, cos_o, reflection) {
            return None;
        }
        Some((wi, !reflection))
    }

    /// Snell's frame (z on ω_o's side) to the surface's (z outwards): `front` false mirrors z.
    #[inline(always)]
    fn to_surface(v: Vec3, front: bool) -> Vec3 {
        if front {
            v
        } else {
            Vec3::new(v.x, v.y, -v.z)
        }
    }

    #[inline(never)]
    pub fn eval(&self, frame: &ShadingFrame, wo: Vec3, wi: Vec3, front: bool) -> Vec3 {
        let f = frame.frame();
        let s = |v: Vec3| Self::to_surface(f.to_local(v), front);
        self.eval_local(s(wo), s(wi))
    }

    #[inline(never)]
    pub fn pdf(&self, frame: &ShadingFrame, wo: Vec3, wi: Vec3, front: bool) -> f32 {
        let f = frame.frame();
        let s = |v: Vec3| Self::to_surface(f.to_local(v), front);
        self.pdf_local(s(wo), s(wi))
    }

    #[inline(never)]
    pub fn sample(
        &self,
        frame: &ShadingFrame,
        wo: Vec3,
        front: bool,
        u: (f32, f32),
        u_lobe: f32,
    ) -> Option<BsdfSample> {
        let f = frame.frame();
        let wo_s = Self::to_surface(f.to_local(wo), front);
        let (wi_s, refracted) = self.sample_local(wo_s, u, u_lobe)?;
        let pdf = self.pdf_local(wo_s, wi_s);
        if pdf.is_nan() || pdf <= 0.0 {
            return None;
        }
        let weight = self.eval_local(wo_s, wi_s) * (wi_s.z.abs() / pdf);
        if !weight.is_finite() {
            return None;
        }
        let radiance_scale = if refracted {
            let eta_path = if wo_s.z > 0.0 {
                self.eta
            } else {
                1.0 / self.eta
            };
            1.0 / (eta_path * eta_path)
        } else {
            1.0
        };
        BsdfSample::glossy(
            f.to_world(Self::to_surface(wi_s, front)),
            weight,
            pdf,
            radiance_scale,
        )
    }

    /// The albedo AOV: the diffuse lobe's colour.
    pub fn diffuse_reflectance(&self) -> Vec3 {
        self.base_color * ((1.0 - self.metallic) * (1.0 - self.spec_trans))
    }

    /// Whether light may pass through (ω_o inside is then scattered too).
    pub fn transmits(&self) -> bool {
        self.bsdf_weight() > 0.0
    }
}

impl Default for Principled {
    fn default() -> Self {
        Self::new()
    }
}

/// The mirror direction of `w` about the normal `m`.
#[inline(always)]
pub(crate) fn reflect(w: Vec3, m: Vec3) -> Vec3 {
    2.0 * w.dot(m) * m - w
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The GTR1 density integrates to 1 over the hemisphere (D cos θ).
    #[test]
    fn gtr1_is_normalised() {
        for alpha in [0.1f32, 0.03, 0.5] {
            let d = Gtr1 { alpha };
            let n = 200_000;
            let mut sum = 0.0f64;
            for i in 0..n {
                // in cos θ, uniform: dω = dcos dφ
                let z = (i as f64 + 0.5) / n as f64;
                let m = Vec3::new((1.0 - z * z).sqrt() as f32, 0.0, z as f32);
                sum += d.pdf(m) as f64;
            }
            let total = sum / n as f64 * std::f64::consts::TAU;
            assert!((total - 1.0).abs() < 2e-3, "{alpha}: {total}");
        }
    }

    /// Mitsuba's `specular` 0.5 is η = 1.5 (R0 = 0.04).
    #[test]
    fn specular_half_is_eta_one_and_a_half() {
        let eta = EtaFrom::Specular(0.5).eta(false);
        assert!((eta - 1.5).abs() < 1e-5 && (schlick_r0(eta) - 0.04).abs() < 1e-6);
        assert_eq!(EtaFrom::Eta(1.0).eta(true), 1.001);
    }
}
