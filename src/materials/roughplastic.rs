//! Rough plastic (Mitsuba's `roughplastic`): a diffuse base under a rough dielectric coating,
//! as Mitsuba 3.9.1 `src/bsdfs/roughplastic.cpp` has it (after Mitsuba 0.5's `roughplastic`,
//! W. Jakob's thesis):
//! * the coating reflects as a rough dielectric microfacet surface (Walter et al. 2007):
//!   f_s = s F(ω_o . h) D(h) G(ω_o, ω_i, h) / (4 cos θ_o cos θ_i), h the half vector;
//! * the base is seen through it: f_d = R' T(θ_o) T(θ_i) / (η² π), where T(θ) is the rough
//!   coating's transmittance for light from outside at θ and R' = R / (1 - R_i) (or
//!   R / (1 - R R_i) with `nonlinear`, as [`super::plastic`]), R_i the coating's reflectance
//!   for diffuse light from inside.
//!
//! T and R_i are integrals over the microfacets that Mitsuba computes at construction
//! (`eval_transmittance`, `eval_reflectance` of `include/mitsuba/render/microfacet.h`): T at 64
//! equally spaced cos θ = max(10⁻⁶, i / 63), looked up by linear interpolation, and
//! R_i = 2 · mean over the same 64 nodes of R(cos θ) cos θ, with R(cos θ) the reflectance of
//! the coating seen from inside (relative index 1/η). Both are the visible-normal integrals
//! T(ω) = ∫ D_ω(m) G1(ω_t, m) (1 - F(ω . m)) dm, R(ω) = ∫ D_ω(m) G1(ω_r, m) F(ω . m) dm
//! (ω_t, ω_r refracted and reflected in m, counted when on the far and the near side).
//! [`coating_integral`] computes them as Mitsuba does, by Gauss-Legendre nodes on the unit
//! square mapped through Mitsuba's visible-normal sampler (written here, `visible_slopes`; not
//! [`Microfacet::sample`], whose map of the square is another one for GGX and whose Beckmann
//! inversion is iterated to convergence, where Mitsuba takes three Newton steps): that
//! quadrature's own error (a few 10⁻⁴ at grazing angles, from the map's kinks) is then
//! Mitsuba's too, which matters to the lobe probabilities, (1 - T) being small.
//!
//! Mitsuba's Smith G1 of the Beckmann distribution is Walter et al.'s rational approximation
//! (B. Walter, S. Marschner, H. Li, K. Torrance, "Microfacet Models for Refraction through
//! Rough Surfaces", EGSR 2007, eq. 27), not the exact erf form of [`Microfacet::g1`]: this
//! kind uses `Microfacet::mitsuba_g1` (and its f64 form `mitsuba_g1_f64` in the tables),
//! so that the values agree to 10⁻³. Only isotropic roughness (Mitsuba 3 refuses
//! anisotropic), not textured.
//!
//! f is symmetric in ω_o and ω_i (F(ω_o . h) = F(ω_i . h), G and T(θ_o) T(θ_i) are symmetric),
//! so both parts are reciprocal. Sampling picks the specular lobe with probability
//! (1 - T(θ_o)) w / ((1 - T(θ_o)) w + T(θ_o) (1 - w)), w = s̄ / (d̄ + s̄), and samples it by the
//! distribution's normals reflected; else the cosine-weighted hemisphere.

use super::microfacet::{
    erf_f64, erfinv_f64, mitsuba_g1_f64, Microfacet, MicrofacetKind, MIN_ALPHA,
};
use super::plastic::{internal_scattering, plastic_params};
use super::BsdfSample;
use crate::geometry::ShadingFrame;
use crate::optics::fresnel_dielectric;
use crate::params::{Params, SceneError};
use crate::sampling::warp::{cosine_hemisphere, cosine_hemisphere_pdf};
use glam::{DVec3, Vec3};
use std::f32::consts::FRAC_1_PI;
use std::f64::consts::FRAC_PI_2;

/// The number of cos θ nodes of the transmittance table (Mitsuba's
/// `MI_ROUGH_TRANSMITTANCE_RES`).
pub const TRANSMITTANCE_RES: usize = 64;

/// A rough plastic.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RoughPlastic {
    /// The coating's microfacets (isotropic: `alpha_u` = `alpha_v`).
    pub distribution: Microfacet,
    /// R, the base's diffuse reflectance.
    pub diffuse: Vec3,
    /// The factor on the coating's reflection (1 for physical realism).
    pub specular: Vec3,
    /// η, the coating's index relative to the outside.
    pub eta: f32,
    pub nonlinear: bool,
    /// w = s̄ / (d̄ + s̄), fixed at construction.
    pub specular_sampling_weight: f32,
    /// T(cos θ) at cos θ = i / 63. Shared and never freed (a few hundred bytes per material
    /// built), so that `Bsdf` stays small and `Copy`.
    pub external_transmittance: &'static [f32; TRANSMITTANCE_RES],
    /// R_i, the coating's reflectance for diffuse light from inside.
    pub internal_reflectance: f32,
}

/// The nodes and weights of n-point Gauss-Legendre quadrature on [-1, 1]: the roots of the
/// Legendre polynomial P_n by Newton's method from Tricomi's estimate cos(π (i - 1/4) /
/// (n + 1/2)), weights 2 / ((1 - x²) P_n'(x)²) (Abramowitz and Stegun 25.4.29).
fn gauss_legendre(n: usize) -> Vec<(f64, f64)> {
    let mut out = Vec::with_capacity(n);
    for i in 1..=n {
        let mut x = (std::f64::consts::PI * (i as f64 - 0.25) / (n as f64 + 0.5)).cos();
        let mut derivative = 1.0;
        for _ in 0..100 {
            // P_n(x) and P_{n-1}(x) by the three-term recurrence
            let (mut p0, mut p1) = (1.0, x);
            for k in 2..=n {
                let p2 = ((2 * k - 1) as f64 * x * p1 - (k - 1) as f64 * p0) / k as f64;
                p0 = p1;
                p1 = p2;
            }
            derivative = n as f64 * (x * p1 - p0) / (x * x - 1.0);
            let step = p1 / derivative;
            x -= step;
            if step.abs() < 1e-15 {
                break;
            }
        }
        out.push((x, 2.0 / ((1.0 - x * x) * derivative * derivative)));
    }
    out
}

/// The unpolarised Fresnel reflectance for cos θ_i = `cos_i` > 0 at relative index `eta`
/// (transmitted over incident side) and |cos θ_t| (None under total internal reflection), in
/// f64 (Hecht, *Optics*, 4.4).
fn fresnel_f64(cos_i: f64, eta: f64) -> (f64, Option<f64>) {
    let sin2_t = (1.0 - cos_i * cos_i).max(0.0) / (eta * eta);
    if sin2_t >= 1.0 {
        return (1.0, None);
    }
    let cos_t = (1.0 - sin2_t).sqrt();
    let rs = (cos_i - eta * cos_t) / (cos_i + eta * cos_t);
    let rp = (eta * cos_i - cos_t) / (eta * cos_i + cos_t);
    (0.5 * (rs * rs + rp * rp), Some(cos_t))
}

/// The slopes of the unit-roughness distribution's normals visible from a direction at
/// cos θ = `cos` (in the xz plane, x ≥ 0), from the uniform numbers `u`, by Mitsuba 3.9.1's
/// `MicrofacetDistribution::sample_visible_11`: for GGX, the visible hemisphere's projection
/// (a concentric-mapped disk squeezed onto the visible part, E. Heitz, "Sampling the GGX
/// Distribution of Visible Normals", JCGT 7(4), 2018); for Beckmann, the inversion of W. Jakob,
/// "An Improved Visible Normal Sampling Routine for the Beckmann Distribution", 2014: the
/// slope's x by three Newton steps on its CDF in the erf domain, its y a Gaussian.
fn visible_slopes(kind: MicrofacetKind, cos: f64, u: (f64, f64)) -> (f64, f64) {
    let sin = (1.0 - cos * cos).max(0.0).sqrt();
    match kind {
        MicrofacetKind::Ggx => {
            // the concentric map of P. Shirley and K. Chiu, "A Low Distortion Map Between
            // Disk and Square", 1997
            let (a, b) = (2.0 * u.0 - 1.0, 2.0 * u.1 - 1.0);
            let (r, phi) = if a == 0.0 && b == 0.0 {
                (0.0, 0.0)
            } else if a.abs() < b.abs() {
                (b, FRAC_PI_2 - 0.25 * std::f64::consts::PI * a / b)
            } else {
                (a, 0.25 * std::f64::consts::PI * b / a)
            };
            let (x, y) = (r * phi.cos(), r * phi.sin());
            let s = 0.5 * (1.0 + cos);
            let y = (1.0 - x * x).max(0.0).sqrt() * (1.0 - s) + y * s;
            let z = (1.0 - x * x - y * y).max(0.0).sqrt();
            let norm = 1.0 / (sin * y + cos * z);
            ((cos * y - sin * z) * norm, x * norm)
        }
        MicrofacetKind::Beckmann => {
            let tan = sin / cos;
            let cot = 1.0 / tan;
            let max = erf_f64(cot);
            let u = (u.0.clamp(1e-6, 1.0 - 1e-6), u.1.clamp(1e-6, 1.0 - 1e-6));
            let inv_sqrt_pi = 1.0 / std::f64::consts::PI.sqrt();
            let mut x = max - (max + 1.0) * erf_f64((-u.0.ln()).sqrt());
            let target = u.0 * (1.0 + max + inv_sqrt_pi * tan * (-cot * cot).exp());
            for _ in 0..3 {
                let slope = erfinv_f64(x);
                let value = 1.0 + x + inv_sqrt_pi * tan * (-slope * slope).exp() - target;
                x -= value / (1.0 - slope * tan);
            }
            (erfinv_f64(x), erfinv_f64(2.0 * u.1 - 1.0))
        }
    }
}

/// The integrand h of [`coating_integral`] at the normal `m` seen from `wi`, with
/// `cos_m` = ω . m (positive): G1(ω_t, m) (1 - F) for the transmittance (`transmit`; ω_t
/// refracted, counted below the surface), G1(ω_r, m) F for the reflectance (ω_r reflected,
/// counted above it), with Mitsuba's G1 ([`mitsuba_g1_f64`]).
fn coating_integrand(
    kind: MicrofacetKind,
    alpha: f64,
    wi: DVec3,
    m: DVec3,
    cos_m: f64,
    eta: f64,
    transmit: bool,
) -> f64 {
    let (f, cos_t) = fresnel_f64(cos_m, eta);
    if transmit {
        match cos_t {
            None => 0.0,
            Some(cos_t) => {
                // refracted: ω_t = m (cos_m / η - cos θ_t) - ω / η
                let wt = m * (cos_m / eta - cos_t) - wi / eta;
                if wt.z * wi.z >= 0.0 {
                    0.0
                } else {
                    mitsuba_g1_f64(kind, alpha, wt, m) * (1.0 - f)
                }
            }
        }
    } else {
        let wr = 2.0 * cos_m * m - wi;
        if wr.z <= 0.0 {
            0.0
        } else {
            mitsuba_g1_f64(kind, alpha, wr, m) * f
        }
    }
}

/// The coating's transmittance T (`transmit`) or reflectance R for light from the side of
/// index 1 arriving at cos θ = `mu` onto microfacets of relative index `eta`: the integral
/// over the normals m visible from ω = (sin θ, 0, cos θ) of h = G1(ω_t, m) (1 - F) (ω_t
/// refracted, below the surface) or G1(ω_r, m) F (ω_r reflected, above it), computed as
/// Mitsuba 3.9.1's `eval_transmittance` and `eval_reflectance` do: Gauss-Legendre nodes
/// (32 x 32 for η > 1, 128 x 128 else) on the unit square, mapped to normals by the
/// visible-normal sampler (`visible_slopes`), so that h's mean is the integral.
pub fn coating_integral(
    kind: MicrofacetKind,
    alpha: f32,
    mu: f64,
    eta: f64,
    transmit: bool,
) -> f64 {
    let nodes = gauss_legendre(if eta > 1.0 { 32 } else { 128 });
    let alpha = alpha as f64;
    let sin = (1.0 - mu * mu).max(0.0).sqrt();
    let wi = DVec3::new(sin, 0.0, mu);
    // the direction stretched to unit roughness
    let stretched = DVec3::new(alpha * sin, 0.0, mu).normalize();
    let mut sum = 0.0;
    for &(x, wx) in &nodes {
        for &(y, wy) in &nodes {
            let slope = visible_slopes(kind, stretched.z, (0.5 * x + 0.5, 0.5 * y + 0.5));
            let m = DVec3::new(-alpha * slope.0, -alpha * slope.1, 1.0).normalize();
            let cos_m = wi.dot(m);
            if cos_m <= 0.0 {
                continue;
            }
            let h = coating_integrand(kind, alpha, wi, m, cos_m, eta, transmit);
            sum += h * wx * wy * 0.25;
        }
    }
    sum
}

/// Mitsuba's precomputation: T at the 64 nodes and R_i (see the module's documentation).
pub fn coating_tables(
    kind: MicrofacetKind,
    alpha: f32,
    eta: f32,
) -> ([f32; TRANSMITTANCE_RES], f32) {
    let mut transmittance = [0.0f32; TRANSMITTANCE_RES];
    let mut reflectance = 0.0f64;
    for (i, t) in transmittance.iter_mut().enumerate() {
        let mu = (i as f64 / (TRANSMITTANCE_RES - 1) as f64).max(1e-6);
        *t = coating_integral(kind, alpha, mu, eta as f64, true) as f32;
        reflectance += coating_integral(kind, alpha, mu, 1.0 / eta as f64, false) * mu;
    }
    (
        transmittance,
        (2.0 * reflectance / TRANSMITTANCE_RES as f64) as f32,
    )
}

impl RoughPlastic {
    /// The parameters a scene may texture (slots of [`RoughPlastic::set_textured`]); Mitsuba
    /// 3.9.1 reads `alpha` as a plain float.
    pub const TEXTURED: &'static [&'static str] = &["diffuse_reflectance", "specular_reflectance"];

    /// Sets textured parameter `slot` to its value at a hit (the sampling weight stays that
    /// of construction, as Mitsuba's stays that of the textures' means).
    #[inline]
    pub fn set_textured(&mut self, slot: usize, value: Vec3) {
        match slot {
            0 => self.diffuse = value,
            _ => self.specular = value,
        }
    }

    /// A rough plastic of roughness `alpha` and relative index `eta`, with its tables.
    pub fn new(
        kind: MicrofacetKind,
        alpha: f32,
        sample_visible: bool,
        diffuse: Vec3,
        specular: Vec3,
        eta: f32,
        nonlinear: bool,
    ) -> Self {
        // Mitsuba keeps the roughness above 10⁻⁴ (`MicrofacetDistribution::configure`)
        let alpha = alpha.max(MIN_ALPHA);
        let (transmittance, internal_reflectance) = coating_tables(kind, alpha, eta);
        let (d, s) = (
            super::plastic::channel_mean(diffuse),
            super::plastic::channel_mean(specular),
        );
        RoughPlastic {
            distribution: Microfacet::new(kind, alpha, alpha, sample_visible),
            diffuse,
            specular,
            eta,
            nonlinear,
            specular_sampling_weight: if d + s > 0.0 { s / (d + s) } else { 0.0 },
            external_transmittance: Box::leak(Box::new(transmittance)),
            internal_reflectance,
        }
    }

    /// Mitsuba's parameters: those of the distribution ([`Microfacet::from_params`]:
    /// `distribution`, beckmann by default, `alpha` 0.1, `alpha_u` and `alpha_v` only if
    /// equal, as Mitsuba 3.9.1 refuses anisotropic roughness here, `sample_visible` true), and
    /// those of [`super::plastic`] (`int_ior` and `ext_ior` must differ).
    pub fn from_params(p: &mut Params) -> Result<Self, SceneError> {
        let anisotropy_loc = p.loc_of(&["alpha_v"]);
        let distribution = Microfacet::from_params(p)?;
        if distribution.alpha_u != distribution.alpha_v {
            let message = "roughplastic does not support anisotropic roughness (as Mitsuba 3)";
            return Err(match anisotropy_loc {
                Some(loc) => p.error(&loc, message),
                None => p.error_at_kind(message),
            });
        }
        let ior_loc = p.loc_of(&["int_ior"]);
        let (eta, diffuse, specular, nonlinear) = plastic_params(p)?;
        if eta == 1.0 {
            let message = "the interior and exterior indices of refraction must differ";
            return Err(match ior_loc {
                Some(loc) => p.error(&loc, message),
                None => p.error_at_kind(message),
            });
        }
        Ok(RoughPlastic::new(
            distribution.kind,
            distribution.alpha_u,
            distribution.sample_visible,
            diffuse,
            specular,
            eta,
            nonlinear,
        ))
    }

    /// T(cos θ) by linear interpolation in the table, as Mitsuba's `lerp_gather`.
    #[inline(always)]
    fn transmittance(&self, cos: f32) -> f32 {
        let x = cos * (TRANSMITTANCE_RES - 1) as f32;
        let i = (x.max(0.0) as usize).min(TRANSMITTANCE_RES - 2);
        let t = &self.external_transmittance;
        let w = x - i as f32;
        (1.0 - w) * t[i] + w * t[i + 1]
    }

    /// The probability of the specular lobe for ω_o (transmittance `t_o`).
    #[inline(always)]
    fn specular_probability(&self, t_o: f32) -> f32 {
        let w = self.specular_sampling_weight;
        let (s, d) = ((1.0 - t_o) * w, t_o * (1.0 - w));
        if s + d > 0.0 {
            s / (s + d)
        } else {
            0.0
        }
    }

    /// f in local coordinates.
    #[inline(always)]
    fn eval_local(&self, wo: Vec3, wi: Vec3) -> Vec3 {
        if wo.z <= 0.0 || wi.z <= 0.0 {
            return Vec3::ZERO;
        }
        let d = &self.distribution;
        let h = (wo + wi).normalize();
        let f = fresnel_dielectric(wo.dot(h), 1.0, self.eta);
        let g = d.mitsuba_g1(wo, h) * d.mitsuba_g1(wi, h);
        let specular = self.specular * (f * d.d(h) * g / (4.0 * wo.z * wi.z));
        let (t_o, t_i) = (self.transmittance(wo.z), self.transmittance(wi.z));
        let diffuse = internal_scattering(self.diffuse, self.internal_reflectance, self.nonlinear)
            * (t_o * t_i * FRAC_1_PI / (self.eta * self.eta));
        specular + diffuse
    }

    /// The density of `sample` in local coordinates: the lobes' mixture, the specular one's
    /// being the density of the normal times the Jacobian of reflection 1 / (4 ω_o . h).
    #[inline(always)]
    fn pdf_local(&self, wo: Vec3, wi: Vec3) -> f32 {
        if wo.z <= 0.0 || wi.z <= 0.0 {
            return 0.0;
        }
        let ps = self.specular_probability(self.transmittance(wo.z));
        let h = (wo + wi).normalize();
        let specular = self.distribution.pdf(wo, h) / (4.0 * wo.dot(h));
        ps * specular + (1.0 - ps) * cosine_hemisphere_pdf(wi.z)
    }

    #[inline(never)]
    pub fn eval(&self, frame: &ShadingFrame, wo: Vec3, wi: Vec3) -> Vec3 {
        let f = frame.frame();
        self.eval_local(f.to_local(wo), f.to_local(wi))
    }

    #[inline(never)]
    pub fn pdf(&self, frame: &ShadingFrame, wo: Vec3, wi: Vec3) -> f32 {
        let f = frame.frame();
        self.pdf_local(f.to_local(wo), f.to_local(wi))
    }

    /// The specular lobe (a normal reflected) with its probability, else the cosine-weighted
    /// hemisphere; weight f cos θ_i / pdf of the mixture.
    #[inline(never)]
    pub fn sample(
        &self,
        frame: &ShadingFrame,
        wo: Vec3,
        u: (f32, f32),
        u_lobe: f32,
    ) -> Option<BsdfSample> {
        let f = frame.frame();
        let wo_l = f.to_local(wo);
        if wo_l.z <= 0.0 {
            return None;
        }
        let ps = self.specular_probability(self.transmittance(wo_l.z));
        let wi_l = if u_lobe < ps {
            let (m, _) = self.distribution.sample(wo_l, u);
            2.0 * wo_l.dot(m) * m - wo_l
        } else {
            cosine_hemisphere(u)
        };
        let pdf = self.pdf_local(wo_l, wi_l);
        if wi_l.z <= 0.0 || pdf <= 0.0 || !pdf.is_finite() {
            return None;
        }
        let weight = self.eval_local(wo_l, wi_l) * wi_l.z / pdf;
        if !weight.is_finite() {
            return None;
        }
        BsdfSample::glossy(f.to_world(wi_l), weight, pdf, 1.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The quadrature's nodes integrate polynomials up to degree 2n - 1 exactly.
    #[test]
    fn gauss_legendre_is_exact_for_polynomials() {
        let nodes = gauss_legendre(12);
        let sum: f64 = nodes.iter().map(|&(_, w)| w).sum();
        assert!((sum - 2.0).abs() < 1e-13);
        let x22: f64 = nodes.iter().map(|&(x, w)| w * x.powi(22)).sum();
        assert!((x22 - 2.0 / 23.0).abs() < 1e-13);
    }

    /// The coating's transmittance T (`transmit`) or reflectance R for light from the side of
    /// index 1 arriving at cos θ = `mu` onto microfacets of relative index `eta`, integrated over
    /// the normals visible from ω = (sin θ, 0, cos θ):
    ///
    /// ∫ D_ω(m) h(m) dm, D_ω(m) = G1(ω) (ω . m)⁺ D(m) / cos θ (Heitz 2014),
    ///
    /// with h = G1(ω_t, m) (1 - F) or G1(ω_r, m) F. In the slopes t of the unit-roughness
    /// distribution (m ∝ (-α t_x, -α t_y, 1)), D(m) cos θ_m dω_m = P22(t) dt and ω . m > 0 is the
    /// half plane t_x < cot θ / α, where (ω . m) / (cos θ m_z) = 1 - α t_x tan θ. The plane is
    /// mapped by t = (tan a, tan b) and integrated by Gauss-Legendre in a and b, the integrand
    /// being smooth there and vanishing at the edges. G1(ω) is the exact one (Mitsuba's visible
    /// normal sampler draws the exact distribution), G1(ω_t, m) and G1(ω_r, m) are
    /// [`mitsuba_g1_f64`].
    fn slope_space_integral(
        kind: MicrofacetKind,
        alpha: f32,
        mu: f64,
        eta: f64,
        transmit: bool,
        nodes: &[(f64, f64)],
    ) -> f64 {
        let sin = (1.0 - mu * mu).max(0.0).sqrt();
        let wi = DVec3::new(sin, 0.0, mu);
        let lambda = Microfacet::new(kind, alpha, alpha, true).lambda(wi.as_vec3()) as f64;
        let g1_wi = 1.0 / (1.0 + lambda);
        let alpha = alpha as f64;
        let a_max = if sin > 0.0 {
            (mu / (sin * alpha)).atan()
        } else {
            FRAC_PI_2
        };
        let (a_half, a_mid) = (0.5 * (a_max + FRAC_PI_2), 0.5 * (a_max - FRAC_PI_2));
        let mut sum = 0.0;
        for &(x, wx) in nodes {
            let a = a_mid + a_half * x;
            let (tx, sec2_a) = (a.tan(), 1.0 / a.cos().powi(2));
            for &(y, wy) in nodes {
                let b = FRAC_PI_2 * y;
                let (ty, sec2_b) = (b.tan(), 1.0 / b.cos().powi(2));
                let r2 = tx * tx + ty * ty;
                let p22 = match kind {
                    MicrofacetKind::Ggx => 1.0 / (std::f64::consts::PI * (1.0 + r2).powi(2)),
                    MicrofacetKind::Beckmann => (-r2).exp() / std::f64::consts::PI,
                };
                let weight = p22 * sec2_a * sec2_b * wx * a_half * wy * FRAC_PI_2;
                if weight == 0.0 || !weight.is_finite() {
                    continue;
                }
                let m = DVec3::new(-alpha * tx, -alpha * ty, 1.0).normalize();
                let cos_m = wi.dot(m);
                if cos_m <= 0.0 {
                    continue;
                }
                let visible = g1_wi * cos_m / (mu * m.z);
                let h = coating_integrand(kind, alpha, wi, m, cos_m, eta, transmit);
                sum += weight * visible * h;
            }
        }
        sum
    }

    /// Mitsuba's quadrature (through the sampler) against an independent one in the slopes
    /// (96 x 96 nodes): the same integrals, to 10⁻³, where the material uses them.
    #[test]
    fn coating_integrals_agree_with_a_second_quadrature() {
        let nodes = gauss_legendre(96);
        for kind in [MicrofacetKind::Ggx, MicrofacetKind::Beckmann] {
            for alpha in [0.05, 0.3, 1.0] {
                for mu in [0.05, 0.5, 1.0] {
                    // as the material uses them: T from outside, R from inside
                    let t = coating_integral(kind, alpha, mu, 1.5, true);
                    let r = coating_integral(kind, alpha, mu, 1.0 / 1.5, false);
                    let t2 = slope_space_integral(kind, alpha, mu, 1.5, true, &nodes);
                    let r2 = slope_space_integral(kind, alpha, mu, 1.0 / 1.5, false, &nodes);
                    assert!(t > 0.0 && r > 0.0 && t.max(r) <= 1.0 + 1e-9, "{t} {r}");
                    assert!(
                        (t - t2).abs() < 1e-3 && (r - r2).abs() < 1e-3,
                        "{kind:?} {alpha} {mu}: {t} {t2}, {r} {r2}"
                    );
                }
            }
        }
    }
}
