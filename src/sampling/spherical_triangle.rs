//! Directions uniform in the solid angle of a triangle seen from a point: J. Arvo,
//! "Stratified Sampling of Spherical Triangles", SIGGRAPH 1995 (as pbrt-v4 uses it for
//! triangle lights, section 6.5.4 of "Physically Based Rendering", 4th edition).
//!
//! Sampling an area light's triangle by area gives the estimator a factor distance^2 / cos
//! that is large where the receiver is close to the light or sees it at a grazing angle;
//! sampling its solid angle makes that factor the constant 1 / Ω. For a triangle that covers
//! a tiny solid angle the two are the same and the area's is cheaper and more accurate, and
//! for one that covers nearly a hemisphere the spherical one is ill-conditioned: the caller
//! keeps area sampling outside [`MIN_SOLID_ANGLE`, `MAX_SOLID_ANGLE`].
//!
//! The construction is done in f64 (in f32 it puts directions measurably outside the
//! triangle for receivers very near a large light, whose vertices are nearly opposite), but
//! for its one sine and cosine and the solid angle's arctangent, in f32 (f64's are several
//! times slower). A sample costs about five times one by area (tests/light_sampling.rs).

use glam::{DVec3, Vec3};

/// Below this solid angle (sr) a triangle is sampled by area: pbrt-v4's
/// `MinSphericalSampleArea` (src/pbrt/shapes.h), 3e-4.
pub const MIN_SOLID_ANGLE: f32 = 3e-4;
/// Above this one too (nearly a hemisphere): pbrt-v4's `MaxSphericalSampleArea`, 6.22.
pub const MAX_SOLID_ANGLE: f32 = 6.22;

/// The solid angle of the triangle whose unit directions from the viewpoint are `a`, `b`,
/// `c`: A. van Oosterom and J. Strackee, "The Solid Angle of a Plane Triangle", IEEE Trans.
/// Biomedical Engineering 30(2), 1983: tan(Ω / 2) = |a · (b × c)| / (1 + a·b + b·c + c·a).
#[inline]
pub fn solid_angle(a: Vec3, b: Vec3, c: Vec3) -> f32 {
    // the products in f64 (a thin triangle's triple product cancels), the arctangent in f32
    let (a, b, c) = (a.as_dvec3(), b.as_dvec3(), c.as_dvec3());
    let triple = a.dot(b.cross(c)).abs();
    let denominator = 1.0 + a.dot(b) + b.dot(c) + c.dot(a);
    2.0 * (triple as f32).atan2(denominator as f32)
}

/// The unit directions from `p` to the vertices of a triangle, if none is at `p`.
#[inline]
pub fn directions_from(p: Vec3, [p0, p1, p2]: [Vec3; 3]) -> Option<[Vec3; 3]> {
    Some([
        (p0 - p).try_normalize()?,
        (p1 - p).try_normalize()?,
        (p2 - p).try_normalize()?,
    ])
}

/// The solid angle of the triangle (`p0`, `p1`, `p2`) seen from `p`.
#[inline]
pub fn solid_angle_from(p: Vec3, vertices: [Vec3; 3]) -> f32 {
    directions_from(p, vertices).map_or(0.0, |[a, b, c]| solid_angle(a, b, c))
}

/// The unit component of `x` orthogonal to the unit vector `n`, if any.
#[inline]
fn orthogonal(x: DVec3, n: DVec3) -> Option<DVec3> {
    (x - x.dot(n) * n).try_normalize()
}

/// A direction uniform in the spherical triangle of the unit directions `a`, `b`, `c`,
/// whose solid angle is `omega` ([`solid_angle`]), for the uniform numbers `u`; its density
/// is 1 / `omega`. `None` if the triangle is degenerate.
///
/// Arvo's construction: the first number chooses the sub-triangle (a, b, c') of area u_0 Ω
/// (c' on the arc from a to c), the second a point on the arc from b to c', the cosine to b
/// uniform along it. Only the sine and cosine of the triangle's angle α at `a` are needed,
/// and they come from the normals of the great circles through its edges: one sine and
/// cosine remain, of the sub-triangle's area.
#[inline]
pub fn sample(a: Vec3, b: Vec3, c: Vec3, omega: f32, u: (f32, f32)) -> Option<Vec3> {
    let (a, b, c) = (a.as_dvec3(), b.as_dvec3(), c.as_dvec3());
    // the angle α at a between the arcs a-b and a-c
    let n_ab = a.cross(b).try_normalize()?;
    let n_ac = a.cross(c).try_normalize()?;
    let cos_alpha = n_ab.dot(n_ac).clamp(-1.0, 1.0);
    let sin_alpha = n_ab.cross(n_ac).length().min(1.0);
    // the sub-triangle's area A', and the cosine q of the arc a-c' (Arvo, figure 2), with
    // s = sin(A' - α) and t = cos(A' - α) expanded, so that α itself is never needed
    let (sin_area, cos_area) = (u.0 * omega).sin_cos();
    let (sin_area, cos_area) = (sin_area as f64, cos_area as f64);
    let s = sin_area * cos_alpha - cos_area * sin_alpha;
    let t = cos_area * cos_alpha + sin_area * sin_alpha;
    let cos_c = a.dot(b);
    let uu = t - cos_alpha;
    let vv = s + sin_alpha * cos_c;
    let denominator = (vv * s + uu * t) * sin_alpha;
    let q = if denominator != 0.0 {
        (((vv * t - uu * s) * cos_alpha - vv) / denominator).clamp(-1.0, 1.0)
    } else {
        1.0
    };
    let c_prime = q * a + ((1.0 - q) * (1.0 + q)).max(0.0).sqrt() * orthogonal(c, a)?;
    // a point on the arc from b to c', uniform in the cosine z to b (1 - z kept apart: z is
    // near 1 on short arcs)
    let one_minus_z = u.1 as f64 * (1.0 - c_prime.dot(b)).max(0.0);
    let z = 1.0 - one_minus_z;
    let w = match orthogonal(c_prime, b) {
        Some(along) => z * b + (one_minus_z * (2.0 - one_minus_z)).max(0.0).sqrt() * along,
        None => b,
    };
    Some(w.normalize().as_vec3())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sampling::SampleRng;
    use approx::assert_relative_eq;

    #[test]
    fn octant_is_an_eighth_of_the_sphere() {
        let omega = solid_angle(Vec3::X, Vec3::Y, Vec3::Z);
        assert_relative_eq!(omega, std::f32::consts::FRAC_PI_2, epsilon = 1e-6);
        let w = sample(Vec3::X, Vec3::Y, Vec3::Z, omega, (0.3, 0.6)).unwrap();
        assert!(
            w.min_element() >= 0.0 && (w.length() - 1.0).abs() < 1e-6,
            "{w}"
        );
    }

    /// Whether `w` lies in the spherical triangle (a, b, c) (on the inner side of each edge's
    /// great circle).
    fn inside(w: Vec3, [a, b, c]: [Vec3; 3]) -> bool {
        let s = a.dot(b.cross(c)).signum();
        [a.cross(b), b.cross(c), c.cross(a)]
            .iter()
            .all(|n| n.dot(w) * s >= -1e-6)
    }

    /// The four spherical triangles of `t` split at its edges' midpoints.
    fn split([a, b, c]: [Vec3; 3]) -> [[Vec3; 3]; 4] {
        let m = |x: Vec3, y: Vec3| (x + y).normalize();
        let (ab, bc, ca) = (m(a, b), m(b, c), m(c, a));
        [[a, ab, ca], [ab, b, bc], [ca, bc, c], [ab, bc, ca]]
    }

    /// Chi-square of the samples over 64 sub-triangles (three midpoint splits), whose exact
    /// solid angles give the expected counts: uniform in solid angle, for a large, a thin and
    /// a small triangle; every sample inside.
    #[test]
    fn samples_are_uniform_in_solid_angle() {
        let triangles = [
            [Vec3::X, Vec3::Y, Vec3::Z],
            [
                Vec3::new(1.0, 0.02, 0.3).normalize(),
                Vec3::new(-0.2, 1.0, 0.1).normalize(),
                Vec3::new(0.4, 0.5, 0.02).normalize(),
            ],
            [
                Vec3::new(0.1, 0.0, 1.0).normalize(),
                Vec3::new(0.0, 0.12, 1.0).normalize(),
                Vec3::new(-0.05, -0.02, 1.0).normalize(),
            ],
        ];
        for (k, tri) in triangles.iter().enumerate() {
            let mut bins = vec![*tri];
            for _ in 0..3 {
                bins = bins.iter().flat_map(|t| split(*t)).collect();
            }
            let omega = solid_angle(tri[0], tri[1], tri[2]) as f64;
            let n = 200_000;
            let mut counts = vec![0u32; bins.len()];
            let mut rng = SampleRng::new(0x5a3 + k as u64, 0, 0, 0);
            for _ in 0..n {
                let u = (rng.next_f32(), rng.next_f32());
                let w = sample(tri[0], tri[1], tri[2], omega as f32, u).expect("not degenerate");
                assert!(inside(w, *tri), "triangle {k}: {w} outside");
                if let Some(i) = bins.iter().position(|b| inside(w, *b)) {
                    counts[i] += 1;
                }
            }
            let mut chi2 = 0.0;
            for (b, &o) in bins.iter().zip(&counts) {
                let e = n as f64 * solid_angle(b[0], b[1], b[2]) as f64 / omega;
                chi2 += (o as f64 - e).powi(2) / e;
            }
            // 63 degrees of freedom: P(chi2 > 106.1) = 5e-4
            assert!(chi2 < 106.1, "triangle {k}: chi2 {chi2}");
        }
    }
}
