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
//! * The full distribution D(m) cos θ_m is sampled by drawing the slopes of the unit-roughness
//!   distribution and stretching them by (α_u, α_v) (Heitz 2014, section 5).
//!
//! Not here yet: the visible normals of the Beckmann distribution (Mitsuba samples them by
//! W. Jakob's 2014 routine); a Beckmann distribution asked for visible normals samples the
//! full distribution, whose density [`Microfacet::pdf`] then gives, so it stays unbiased.

use glam::Vec3;
use std::f32::consts::{PI, TAU};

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
/// "Handbook of Mathematical Functions" (absolute error below 1.5e-7).
fn erf(x: f32) -> f32 {
    let (sign, x) = (x.signum(), x.abs() as f64);
    let t = 1.0 / (1.0 + 0.3275911 * x);
    let poly = t
        * (0.254829592
            + t * (-0.284496736 + t * (1.421413741 + t * (-1.453152027 + t * 1.061405429))));
    sign * (1.0 - poly * (-x * x).exp()) as f32
}

impl Microfacet {
    pub fn new(kind: MicrofacetKind, alpha_u: f32, alpha_v: f32, sample_visible: bool) -> Self {
        Microfacet {
            kind,
            alpha_u,
            alpha_v,
            sample_visible,
        }
    }

    /// Whether the density of sampled normals is that of the visible ones.
    fn samples_visible(&self) -> bool {
        self.sample_visible && self.kind == MicrofacetKind::Ggx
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

    /// G(ω_i, ω_o, m) = G1(ω_i, m) G1(ω_o, m), as Mitsuba 3 has it.
    pub fn g(&self, wi: Vec3, wo: Vec3, m: Vec3) -> f32 {
        self.g1(wi, m) * self.g1(wo, m)
    }

    /// The density per unit solid angle with which [`Microfacet::sample`] for the direction
    /// `wi` (above the surface) draws the normal `m`.
    pub fn pdf(&self, wi: Vec3, m: Vec3) -> f32 {
        if self.samples_visible() {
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
        let m = if self.samples_visible() {
            self.sample_visible_ggx(wi, u)
        } else {
            self.sample_full(u)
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

    /// The sampled normals are unit vectors above the surface, with their density.
    #[test]
    fn samples_are_normals_with_their_density() {
        let mut rng = crate::sampling::SampleRng::new(17, 0, 0, 0);
        let wi = Vec3::new(0.3, -0.4, 0.866).normalize();
        for d in [
            ggx(0.4, 0.1),
            Microfacet::new(MicrofacetKind::Ggx, 0.4, 0.1, false),
            Microfacet::new(MicrofacetKind::Beckmann, 0.2, 0.5, false),
        ] {
            for _ in 0..1000 {
                let (m, pdf) = d.sample(wi, (rng.next_f32(), rng.next_f32()));
                assert!((m.length() - 1.0).abs() < 1e-5 && m.z >= 0.0, "{m}");
                assert_eq!(pdf, d.pdf(wi, m));
            }
        }
    }
}
