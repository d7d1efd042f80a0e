//! Microfacet distributions, for the rough BSDFs (issue #17): the GGX (Trowbridge-Reitz) and
//! Beckmann distributions of microfacet normals, isotropic or anisotropic (`alpha_u` along
//! the frame's first tangent, `alpha_v` along the second), Smith's masking function, and
//! sampling of the normals, all in the local shading frame (z along the normal).
//!
//! Sources (the formulas; the code is Snell's):
//! * B. Walter, S. Marschner, H. Li, K. Torrance, "Microfacet Models for Refraction through
//!   Rough Surfaces", EGSR 2007: D for both kinds, Smith G1, the separable G = G1 G1 (as
//!   Mitsuba 3's `MicrofacetDistribution::G`).
//! * E. Heitz, "Understanding the Masking-Shadowing Function in Microfacet-Based BRDFs", JCGT
//!   3(2), 2014: Λ for both kinds, anisotropy by stretching, the density of visible normals
//!   D_ω(m) = G1(ω, m) max(0, ω.m) D(m) / ω.z.
//! * E. Heitz, "Sampling the GGX Distribution of Visible Normals", JCGT 7(4), 2018, with the
//!   hemisphere sampled as a spherical cap (J. Dupuy, A. Benyoub, "Sampling Visible GGX
//!   Normals with Spherical Caps", HPG 2023).
//! * The visible normals of Beckmann: E. Heitz, E. d'Eon, "Importance Sampling
//!   Microfacet-Based BSDFs using the Distribution of Visible Normals", EGSR 2014 (stretch to
//!   unit roughness, sample the visible slopes for the stretched direction, rotate, unstretch),
//!   with the slope along the direction drawn by W. Jakob, "An Improved Visible Normal
//!   Sampling Routine for the Beckmann Distribution" (2014): its cumulative distribution in
//!   the erf domain, inverted by Newton's method from his initial guess, as Mitsuba 3's
//!   `MicrofacetDistribution::sample_visible_11` does (here bracketed, so it cannot leave the
//!   interval, and iterated to convergence).
//! * The full distribution D(m) cos θ_m is sampled by drawing the slopes of the unit-roughness
//!   distribution and stretching them by (α_u, α_v) (Heitz 2014, section 5).
//!
//! Roughness is kept at 1e-4 or more, as Mitsuba 3 keeps it (`MicrofacetDistribution::
//! configure`): α = 0 is a valid scene value that means "as smooth as the model goes". It is
//! kept at 1e4 or less too, which Mitsuba does not do: beyond some 1e19 the squares in D, Λ
//! and the stretched slopes overflow to infinity and the sampling's root finding gets a NaN
//! (a roughness texture or a scene value of 1e30 panicked there); at α = 1e4 almost every
//! normal is already within 1e-4 of the surface plane, so no material changes.
//! Smith's Λ of Beckmann is the exact one (with erf), where Mitsuba 3 uses a rational
//! approximation of G1 (relative error below 0.35%).

use crate::params::{Params, SceneError};
use glam::{DVec3, Vec3};
use std::f32::consts::{PI, TAU};

/// Mitsuba 3's lower limit of the roughness.
pub const MIN_ALPHA: f32 = 1e-4;

/// Snell's upper limit of the roughness (the module's docs say why).
pub const MAX_ALPHA: f32 = 1e4;

/// Which distribution of normals.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MicrofacetKind {
    Beckmann,
    Ggx,
}

/// A microfacet distribution.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Microfacet {
    pub kind: MicrofacetKind,
    /// Roughness along the first tangent and the second (α = roughness, as in Mitsuba).
    pub alpha_u: f32,
    pub alpha_v: f32,
    /// Sample the normals visible from the incident direction (Mitsuba's default), else the
    /// whole distribution.
    pub sample_visible: bool,
}

/// The error function, by the rational approximation 7.1.26 of M. Abramowitz and I. Stegun,
/// "Handbook of Mathematical Functions" (absolute error below 1.5e-7), in f64.
pub(crate) fn erf_f64(x: f64) -> f64 {
    let (sign, x) = (x.signum(), x.abs());
    let t = 1.0 / (1.0 + 0.3275911 * x);
    let poly = t
        * (0.254829592
            + t * (-0.284496736 + t * (1.421413741 + t * (-1.453152027 + t * 1.061405429))));
    sign * (1.0 - poly * (-x * x).exp())
}

/// [`erf_f64`] rounded to f32.
fn erf(x: f32) -> f32 {
    erf_f64(x as f64) as f32
}

/// M. Giles' single-precision polynomials of erfinv(x) / x ("Approximating the erfinv
/// function", GPU Computing Gems Jade Edition, 2011), highest degree first: in w - 2.5 where
/// w = -ln(1 - x²) < 5, and in sqrt(w) - 3 beyond. (Each of these f64 numbers rounds to the
/// same f32 as its decimal.)
const ERFINV_CENTRAL: [f64; 9] = [
    2.81022636e-8,
    3.43273939e-7,
    -3.5233877e-6,
    -4.39150654e-6,
    0.00021858087,
    -0.00125372503,
    -0.00417768164,
    0.246640727,
    1.50140941,
];
const ERFINV_TAIL: [f64; 9] = [
    -0.000200214257,
    0.000100950558,
    0.00134934322,
    -0.00367342844,
    0.00573950773,
    -0.0076224613,
    0.00943887047,
    1.00167406,
    2.83297682,
];

/// The inverse error function by Giles' polynomials ([`ERFINV_CENTRAL`], [`ERFINV_TAIL`]),
/// evaluated in f64, for x in (-1, 1).
pub(crate) fn erfinv_f64(x: f64) -> f64 {
    let w = -((1.0 - x) * (1.0 + x)).ln();
    let (t, coefficients) = if w < 5.0 {
        (w - 2.5, &ERFINV_CENTRAL)
    } else {
        (w.sqrt() - 3.0, &ERFINV_TAIL)
    };
    coefficients.iter().fold(0.0, |p, &c| p * t + c) * x
}

/// The inverse error function by Giles' polynomials, evaluated in f32 (infinite at ±1).
fn erfinv(x: f32) -> f32 {
    if x.abs() >= 1.0 {
        return f32::INFINITY.copysign(x);
    }
    let w = -((1.0 - x) * (1.0 + x)).ln();
    let (t, coefficients) = if w < 5.0 {
        (w - 2.5, &ERFINV_CENTRAL)
    } else {
        (w.sqrt() - 3.0, &ERFINV_TAIL)
    };
    coefficients.iter().fold(0.0f32, |p, &c| p * t + c as f32) * x
}

/// Defines `$name(kind, xy, z)`: Smith's G1 as Mitsuba 3.9.1 computes it
/// (`MicrofacetDistribution::smith_g1`) for a direction ω with `xy` = (α_u ω_x)² + (α_v ω_y)²
/// and `z` = ω_z, on the side of the normal it sees: exact for GGX, Walter et al.'s rational
/// approximation for Beckmann (EGSR 2007, eq. 27; relative error below 0.35%), where
/// [`Microfacet::g1`] has the exact form. One body for the two precisions its users compute
/// in (f32 in the BSDF, f64 in [`super::roughplastic`]'s tables).
macro_rules! define_mitsuba_smith_g1 {
    ($name:ident, $float:ty) => {
        #[inline(always)]
        fn $name(kind: MicrofacetKind, xy: $float, z: $float) -> $float {
            if xy == 0.0 {
                return 1.0;
            }
            let tan2 = xy / (z * z);
            match kind {
                MicrofacetKind::Ggx => 2.0 / (1.0 + (1.0 + tan2).sqrt()),
                MicrofacetKind::Beckmann => {
                    let a = 1.0 / tan2.sqrt();
                    if a >= 1.6 {
                        1.0
                    } else {
                        (3.535 * a + 2.181 * a * a) / (1.0 + 2.276 * a + 2.577 * a * a)
                    }
                }
            }
        }
    };
}
define_mitsuba_smith_g1!(mitsuba_smith_g1_f32, f32);
define_mitsuba_smith_g1!(mitsuba_smith_g1_f64, f64);

/// Smith's G1(ω, m) as Mitsuba 3.9.1 computes it ([`Microfacet::mitsuba_g1`]), in f64, for
/// the isotropic roughness `alpha`; zero when ω sees the back of m.
pub(crate) fn mitsuba_g1_f64(kind: MicrofacetKind, alpha: f64, w: DVec3, m: DVec3) -> f64 {
    if w.dot(m) * w.z <= 0.0 {
        return 0.0;
    }
    mitsuba_smith_g1_f64(kind, alpha * alpha * (w.x * w.x + w.y * w.y), w.z)
}

/// 1 / sqrt(π).
const INV_SQRT_PI: f32 = 0.564_189_6;

/// The unit-roughness Beckmann distribution's visible slope along the direction (the slope
/// x with normal (-x, 0, 1) / |..| seen from (sin θ, 0, cos θ), `tan_theta` = tan θ), from
/// the uniform number `u` (W. Jakob 2014). In the erf domain e = erf(x), the visible slopes'
/// cumulative distribution is, up to normalisation, C(e) = 1 + e + tan θ exp(-x^2) / sqrt(π)
/// on [-1, erf(cot θ)] (the facets that face the direction), with C'(e) = 1 - x tan θ.
fn beckmann_visible_slope(tan_theta: f32, u: f32) -> f32 {
    let u = u.clamp(1e-6, 1.0 - 1e-6);
    if tan_theta <= 0.0 {
        // normal incidence: the Gaussian's own inverse
        return erfinv(2.0 * u - 1.0);
    }
    let cot_theta = 1.0 / tan_theta;
    let e_max = erf(cot_theta);
    let cdf = |e: f32| 1.0 + e + INV_SQRT_PI * tan_theta * (-erfinv(e).powi(2)).exp();
    // C(e_max), with exp(-cot^2 θ) directly (erfinv is infinite where erf(cot θ) rounds to 1)
    let total = 1.0 + e_max + INV_SQRT_PI * tan_theta * (-cot_theta * cot_theta).exp();
    let target = u * total;
    // Jakob's initial guess: the exact inverse at grazing incidence, the most nonlinear case
    let mut e = (e_max - (e_max + 1.0) * erf((-u.ln()).sqrt())).clamp(-1.0, e_max);
    // C increases on [-1, e_max]: keep a bracket of the root and fall back to bisection
    // wherever a Newton step would leave it
    let (mut lo, mut hi) = (-1.0f32, e_max);
    for _ in 0..32 {
        let value = cdf(e) - target;
        if value > 0.0 {
            hi = e;
        } else {
            lo = e;
        }
        let next = e - value / (1.0 - erfinv(e) * tan_theta);
        if next > lo && next < hi {
            let converged = (next - e).abs() < 1e-6;
            e = next;
            if converged {
                break;
            }
        } else {
            e = 0.5 * (lo + hi);
            if hi - lo < 1e-7 {
                break;
            }
        }
    }
    erfinv(e.clamp(-1.0 + 1e-7, 1.0 - 1e-7))
}

/// A roughness kept within [`MIN_ALPHA`] and [`MAX_ALPHA`]; a NaN becomes `MIN_ALPHA`.
fn within_limits(alpha: f32) -> f32 {
    if alpha.is_nan() {
        MIN_ALPHA
    } else {
        alpha.clamp(MIN_ALPHA, MAX_ALPHA)
    }
}

impl Microfacet {
    /// A distribution of roughness (`alpha_u`, `alpha_v`), each kept within [`MIN_ALPHA`] and
    /// [`MAX_ALPHA`] (a NaN becomes `MIN_ALPHA`).
    pub fn new(kind: MicrofacetKind, alpha_u: f32, alpha_v: f32, sample_visible: bool) -> Self {
        Microfacet {
            kind,
            alpha_u: within_limits(alpha_u),
            alpha_v: within_limits(alpha_v),
            sample_visible,
        }
    }

    /// Mitsuba's parameters of a microfacet distribution: `distribution` (`beckmann`, the
    /// default, or `ggx`), `alpha` (default 0.1) or both `alpha_u` and `alpha_v` (at least 0;
    /// Mitsuba 3's `roughdielectric` rejects `alpha` together with either, or one without the
    /// other), and `sample_visible` (default true).
    pub fn from_params(p: &mut Params) -> Result<Self, SceneError> {
        let kind = match p.string(&["distribution"])? {
            None => MicrofacetKind::Beckmann,
            Some((d, loc)) => match d.to_ascii_lowercase().as_str() {
                "beckmann" => MicrofacetKind::Beckmann,
                "ggx" => MicrofacetKind::Ggx,
                other => {
                    return Err(p.error(
                        &loc,
                        format!("unknown distribution `{other}` (supported: beckmann, ggx)"),
                    ))
                }
            },
        };
        let (has_u, has_v) = (p.has(&["alpha_u"]), p.has(&["alpha_v"]));
        let (alpha_u, alpha_v) = if has_u || has_v {
            if let Some(loc) = p.loc_of(&["alpha"]) {
                return Err(p.error(&loc, "give either `alpha` or `alpha_u` and `alpha_v`"));
            }
            if !(has_u && has_v) {
                return Err(p.error_at_kind("give both `alpha_u` and `alpha_v`, or `alpha`"));
            }
            (
                p.non_negative_or(&["alpha_u"], 0.1)?,
                p.non_negative_or(&["alpha_v"], 0.1)?,
            )
        } else {
            let alpha = p.non_negative_or(&["alpha"], 0.1)?;
            (alpha, alpha)
        };
        let sample_visible = p.boolean_or(&["sample_visible"], true)?;
        Ok(Microfacet::new(kind, alpha_u, alpha_v, sample_visible))
    }

    /// The distribution with the textured roughness `slot` (0 `alpha`, 1 `alpha_u`, 2
    /// `alpha_v`: the first slots of the rough kinds' `TEXTURED`) set to its value at a hit,
    /// kept above [`MIN_ALPHA`]; None for the kind's other slots.
    #[inline]
    pub fn with_textured_alpha(&self, slot: usize, value: f32) -> Option<Self> {
        let (alpha_u, alpha_v) = match slot {
            0 => (value, value),
            1 => (value, self.alpha_v),
            2 => (self.alpha_u, value),
            _ => return None,
        };
        Some(Microfacet::new(
            self.kind,
            alpha_u,
            alpha_v,
            self.sample_visible,
        ))
    }

    /// The same distribution with both roughnesses scaled by `factor`.
    pub fn scaled(&self, factor: f32) -> Self {
        Microfacet::new(
            self.kind,
            self.alpha_u * factor,
            self.alpha_v * factor,
            self.sample_visible,
        )
    }

    /// D(m): the density of normals m (a unit vector) per unit solid angle of m, projected:
    /// ∫ D(m) cos θ_m dω_m = 1.
    pub fn d(&self, m: Vec3) -> f32 {
        if m.z <= 0.0 {
            return 0.0;
        }
        let (x, y) = (m.x / self.alpha_u, m.y / self.alpha_v);
        let norm = PI * self.alpha_u * self.alpha_v;
        match self.kind {
            MicrofacetKind::Ggx => {
                let s = x * x + y * y + m.z * m.z;
                1.0 / (norm * s * s)
            }
            MicrofacetKind::Beckmann => {
                let z2 = m.z * m.z;
                (-(x * x + y * y) / z2).exp() / (norm * z2 * z2)
            }
        }
    }

    /// Smith's Λ(ω) for the direction ω (unit, not in the tangent plane).
    pub fn lambda(&self, w: Vec3) -> f32 {
        // α(ω)^2 tan^2 θ: the projected roughness, times the slope of ω
        let a2 = ((w.x * self.alpha_u).powi(2) + (w.y * self.alpha_v).powi(2)) / (w.z * w.z);
        if a2.is_nan() || a2 <= 0.0 {
            return 0.0;
        }
        match self.kind {
            MicrofacetKind::Ggx => 0.5 * ((1.0 + a2).sqrt() - 1.0),
            MicrofacetKind::Beckmann => {
                let a = 1.0 / a2.sqrt();
                0.5 * (erf(a) - 1.0) + (-a * a).exp() / (2.0 * a * PI.sqrt())
            }
        }
    }

    /// G1(ω, m): the fraction of the normals m seen from ω that are not masked; zero where ω
    /// is on the other side of m than of the surface.
    pub fn g1(&self, w: Vec3, m: Vec3) -> f32 {
        if w.dot(m) * w.z <= 0.0 {
            return 0.0;
        }
        1.0 / (1.0 + self.lambda(w))
    }

    /// Smith's G1(ω, m) as Mitsuba 3.9.1 computes it (`MicrofacetDistribution::smith_g1`):
    /// for Beckmann Walter et al.'s rational approximation instead of [`Microfacet::g1`]'s
    /// exact form, for the kinds whose values must agree with Mitsuba's to 10⁻³
    /// ([`super::roughplastic`]); zero when ω sees the back of m.
    #[inline(always)]
    pub(crate) fn mitsuba_g1(&self, w: Vec3, m: Vec3) -> f32 {
        if w.dot(m) * w.z <= 0.0 {
            return 0.0;
        }
        let xy = (self.alpha_u * w.x).powi(2) + (self.alpha_v * w.y).powi(2);
        mitsuba_smith_g1_f32(self.kind, xy, w.z)
    }

    /// G(ω_i, ω_o, m) = G1(ω_i, m) G1(ω_o, m), as Mitsuba 3 has it.
    pub fn g(&self, wi: Vec3, wo: Vec3, m: Vec3) -> f32 {
        self.g1(wi, m) * self.g1(wo, m)
    }

    /// The density per unit solid angle with which [`Microfacet::sample`] for the direction
    /// `wi` (above the surface) draws the normal `m`.
    pub fn pdf(&self, wi: Vec3, m: Vec3) -> f32 {
        if self.sample_visible {
            if wi.z <= 0.0 {
                return 0.0;
            }
            self.g1(wi, m) * wi.dot(m).max(0.0) * self.d(m) / wi.z
        } else {
            self.d(m) * m.z.max(0.0)
        }
    }

    /// A normal m for the direction `wi` (above the surface) from the uniform numbers `u`,
    /// with its density ([`Microfacet::pdf`]).
    pub fn sample(&self, wi: Vec3, u: (f32, f32)) -> (Vec3, f32) {
        let m = match (self.sample_visible, self.kind) {
            (true, MicrofacetKind::Ggx) => self.sample_visible_ggx(wi, u),
            (true, MicrofacetKind::Beckmann) => self.sample_visible_beckmann(wi, u),
            (false, _) => self.sample_full(u),
        };
        (m, self.pdf(wi, m))
    }

    /// The whole distribution, D(m) cos θ_m: the slopes of the unit-roughness distribution
    /// (whose radius has the cumulative 1 - 1/(1 + r^2) for GGX, 1 - exp(-r^2) for
    /// Beckmann), stretched by the roughness.
    fn sample_full(&self, u: (f32, f32)) -> Vec3 {
        let r2 = match self.kind {
            MicrofacetKind::Ggx => u.0 / (1.0 - u.0).max(f32::MIN_POSITIVE),
            MicrofacetKind::Beckmann => -(1.0 - u.0).max(f32::MIN_POSITIVE).ln(),
        };
        let r = r2.sqrt();
        let (sin_phi, cos_phi) = (TAU * u.1).sin_cos();
        let slope = (self.alpha_u * r * cos_phi, self.alpha_v * r * sin_phi);
        Vec3::new(-slope.0, -slope.1, 1.0).normalize()
    }

    /// Visible normals of GGX: the direction stretched to unit roughness, a point of the
    /// hemisphere it sees sampled as a spherical cap, and the normal there unstretched.
    fn sample_visible_ggx(&self, wi: Vec3, u: (f32, f32)) -> Vec3 {
        let wh = Vec3::new(self.alpha_u * wi.x, self.alpha_v * wi.y, wi.z).normalize();
        let (sin_phi, cos_phi) = (TAU * u.0).sin_cos();
        let z = (1.0 - u.1) * (1.0 + wh.z) - wh.z;
        let sin_theta = (1.0 - z * z).max(0.0).sqrt();
        let h = Vec3::new(sin_theta * cos_phi, sin_theta * sin_phi, z) + wh;
        Vec3::new(self.alpha_u * h.x, self.alpha_v * h.y, h.z.max(0.0)).normalize()
    }

    /// Visible normals of Beckmann (Heitz and d'Eon 2014, section 4): the direction stretched
    /// to unit roughness, its visible slopes drawn (along it by Jakob's inversion, across it
    /// the Gaussian's, independent), rotated to its azimuth and unstretched.
    fn sample_visible_beckmann(&self, wi: Vec3, u: (f32, f32)) -> Vec3 {
        let ws = Vec3::new(self.alpha_u * wi.x, self.alpha_v * wi.y, wi.z).normalize();
        let sin_theta = (ws.x * ws.x + ws.y * ws.y).sqrt();
        let (cos_phi, sin_phi) = if sin_theta > 1e-7 {
            (ws.x / sin_theta, ws.y / sin_theta)
        } else {
            (1.0, 0.0)
        };
        let along = beckmann_visible_slope(sin_theta / ws.z, u.0);
        let across = erfinv((2.0 * u.1 - 1.0).clamp(-1.0 + 1e-7, 1.0 - 1e-7));
        let slope_x = (cos_phi * along - sin_phi * across) * self.alpha_u;
        let slope_y = (sin_phi * along + cos_phi * across) * self.alpha_v;
        Vec3::new(-slope_x, -slope_y, 1.0).normalize()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ggx(au: f32, av: f32) -> Microfacet {
        Microfacet::new(MicrofacetKind::Ggx, au, av, true)
    }

    /// Mitsuba 3's `test_microfacet.py` (peer-tests.md): G1 of GGX with α = 0.1 is 0.99261039
    /// at 60 degrees and 0.46130955 at 0.98 x 90 degrees.
    #[test]
    fn smith_g1_of_ggx_as_mitsuba() {
        let at = |deg: f32| {
            let t = deg.to_radians();
            Vec3::new(t.sin(), 0.0, t.cos())
        };
        let d = ggx(0.1, 0.1);
        assert!((d.g1(at(60.0), Vec3::Z) - 0.99261039).abs() < 1e-6);
        assert!((d.g1(at(0.98 * 90.0), Vec3::Z) - 0.46130955).abs() < 1e-5);
        // a microfacet facing away from ω is not seen from there
        let away = Vec3::new(-1.0, 0.0, 0.2).normalize();
        assert!(at(60.0).dot(away) < 0.0);
        assert_eq!(d.g1(at(60.0), away), 0.0);
    }

    /// The integral of a function of the unit sphere's upper half by the midpoint rule in
    /// (cos θ, φ), in f64.
    fn integrate(f: impl Fn(Vec3) -> f32) -> f64 {
        let (nz, nphi) = (2000, 400);
        let mut sum = 0.0f64;
        for i in 0..nz {
            let z = (i as f64 + 0.5) / nz as f64;
            let s = (1.0 - z * z).sqrt();
            for j in 0..nphi {
                let phi = (j as f64 + 0.5) / nphi as f64 * std::f64::consts::TAU;
                let w = Vec3::new((s * phi.cos()) as f32, (s * phi.sin()) as f32, z as f32);
                sum += f(w) as f64;
            }
        }
        sum * std::f64::consts::TAU / (nz * nphi) as f64
    }

    /// ∫ D(m) cos θ_m dω_m = 1, and the density of visible normals integrates to 1 for every
    /// direction (which checks Λ against D: Heitz 2014, eq. 18).
    #[test]
    fn distributions_are_normalised() {
        for kind in [MicrofacetKind::Ggx, MicrofacetKind::Beckmann] {
            for (au, av) in [(0.3, 0.3), (0.5, 0.2), (0.8, 0.8)] {
                let d = Microfacet::new(kind, au, av, true);
                let total = integrate(|m| d.d(m) * m.z);
                assert!((total - 1.0).abs() < 2e-3, "{kind:?} {au} {av}: {total}");
                for w in [
                    Vec3::Z,
                    Vec3::new(0.6, 0.0, 0.8),
                    Vec3::new(-0.5, 0.7, 0.5).normalize(),
                ] {
                    let visible = integrate(|m| d.g1(w, m) * w.dot(m).max(0.0) * d.d(m) / w.z);
                    assert!(
                        (visible - 1.0).abs() < 3e-3,
                        "{kind:?} {au} {av} {w}: {visible}"
                    );
                }
            }
        }
    }

    /// The inverse error function inverts the error function.
    #[test]
    fn erfinv_inverts_erf() {
        for i in -99..100 {
            let x = i as f32 * 0.03;
            assert!((erfinv(erf(x)) - x).abs() < 2e-3 * x.abs().max(1.0), "{x}");
        }
        assert!((erfinv(0.5) - 0.47693628).abs() < 1e-6);
    }

    /// Jakob's inversion solves C(erf(x)) = u C(erf(cot θ)), from normal to grazing incidence.
    #[test]
    fn beckmann_visible_slope_inverts_its_distribution() {
        for tan in [0.0f32, 0.3, 1.0, 20.0] {
            let c = |x: f32| 1.0 + erf(x) + INV_SQRT_PI * tan * (-x * x).exp();
            let total = if tan == 0.0 { 2.0 } else { c(1.0 / tan) };
            for i in 1..100 {
                let u = i as f32 / 100.0;
                let x = beckmann_visible_slope(tan, u);
                assert!((c(x) / total - u).abs() < 2e-6, "tan {tan} u {u}: {x}");
            }
        }
    }

    /// Mitsuba's G1 is the exact one for GGX and within Walter et al.'s 0.35% of it for
    /// Beckmann; its f64 form gives the same values.
    #[test]
    fn mitsuba_g1_approximates_the_exact_one() {
        for kind in [MicrofacetKind::Ggx, MicrofacetKind::Beckmann] {
            let d = Microfacet::new(kind, 0.3, 0.3, true);
            for i in 0..90 {
                let t = (i as f32).to_radians();
                let w = Vec3::new(t.sin(), 0.0, t.cos());
                let (exact, mitsuba) = (d.g1(w, Vec3::Z), d.mitsuba_g1(w, Vec3::Z));
                let f64_form = mitsuba_g1_f64(kind, 0.3, w.as_dvec3(), DVec3::Z);
                assert!((mitsuba - exact).abs() <= 3.6e-3 * exact, "{kind:?} {i}");
                assert!((f64_form - mitsuba as f64).abs() < 1e-6, "{kind:?} {i}");
            }
        }
    }

    /// A textured roughness sets its own slot, kept above the limit; other slots are the
    /// kind's.
    #[test]
    fn textured_alpha_sets_its_slot() {
        let d = Microfacet::new(MicrofacetKind::Ggx, 0.2, 0.3, false);
        let alphas = |slot, value| {
            d.with_textured_alpha(slot, value)
                .map(|d| (d.alpha_u, d.alpha_v))
        };
        assert_eq!(alphas(0, 0.5), Some((0.5, 0.5)));
        assert_eq!(alphas(1, 0.0), Some((MIN_ALPHA, 0.3)));
        assert_eq!(alphas(2, 0.4), Some((0.2, 0.4)));
        assert_eq!(alphas(3, 0.4), None);
        assert!(!d.with_textured_alpha(0, 0.5).unwrap().sample_visible);
    }

    /// Mitsuba's lower limit of the roughness, and Snell's upper one.
    #[test]
    fn roughness_is_kept_within_its_limits() {
        let d = Microfacet::new(MicrofacetKind::Ggx, 0.0, -1.0, true);
        assert_eq!((d.alpha_u, d.alpha_v), (MIN_ALPHA, MIN_ALPHA));
        let d = Microfacet::new(MicrofacetKind::Beckmann, 1e30, f32::INFINITY, true);
        assert_eq!((d.alpha_u, d.alpha_v), (MAX_ALPHA, MAX_ALPHA));
        let d = Microfacet::new(MicrofacetKind::Beckmann, f32::NAN, 0.5, true);
        assert_eq!((d.alpha_u, d.alpha_v), (MIN_ALPHA, 0.5));
    }

    /// At the roughness limits (and with one of each), sampling, D, the pdf and G stay finite
    /// for every kind and sampling, from any direction above the surface: a roughness of 1e30
    /// once made Beckmann's visible-slope root finding clamp to a NaN bound and panic.
    #[test]
    fn extreme_roughness_stays_finite() {
        let mut rng = crate::sampling::SampleRng::new(23, 0, 0, 0);
        for kind in [MicrofacetKind::Beckmann, MicrofacetKind::Ggx] {
            for visible in [false, true] {
                for (au, av) in [(1e30, 1e30), (MAX_ALPHA, MIN_ALPHA), (0.0, 1e30)] {
                    let d = Microfacet::new(kind, au, av, visible);
                    for _ in 0..2000 {
                        let phi = TAU * rng.next_f32();
                        let z = rng.next_f32().max(1e-4);
                        let r = (1.0 - z * z).sqrt();
                        let wi = Vec3::new(r * phi.cos(), r * phi.sin(), z);
                        let (m, pdf) = d.sample(wi, (rng.next_f32(), rng.next_f32()));
                        assert!(m.is_finite() && pdf.is_finite(), "{kind:?} {au} {av} {wi}");
                        let wo = (2.0 * wi.dot(m) * m - wi).normalize_or_zero();
                        for value in [d.d(m), d.pdf(wi, m), d.g(wi, wo, m), d.lambda(wi)] {
                            assert!(value.is_finite(), "{kind:?} {au} {av} {wi} {m}: {value}");
                        }
                    }
                }
            }
        }
    }

    /// The sampled normals are unit vectors above the surface, with their density.
    #[test]
    fn samples_are_normals_with_their_density() {
        let mut rng = crate::sampling::SampleRng::new(17, 0, 0, 0);
        let wi = Vec3::new(0.3, -0.4, 0.866).normalize();
        for d in [
            ggx(0.4, 0.1),
            Microfacet::new(MicrofacetKind::Ggx, 0.4, 0.1, false),
            Microfacet::new(MicrofacetKind::Beckmann, 0.2, 0.5, false),
            Microfacet::new(MicrofacetKind::Beckmann, 0.2, 0.5, true),
        ] {
            for _ in 0..1000 {
                let (m, pdf) = d.sample(wi, (rng.next_f32(), rng.next_f32()));
                assert!((m.length() - 1.0).abs() < 1e-5 && m.z >= 0.0, "{m}");
                assert_eq!(pdf, d.pdf(wi, m));
            }
        }
    }
}
