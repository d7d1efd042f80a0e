//! Warping uniform random numbers in [0, 1)^2 to the distributions a path tracer samples:
//! directions over the hemisphere and the sphere, points on triangles and disks
//! (pbrt-v4, chapter A.5 "Sampling Multidimensional Functions"; the formulas are textbook).

use super::sincos::{sin_cos_quarter, sin_cos_turns};
#[cfg(test)]
use crate::geometry::Frame;
use glam::Vec3;
use std::f32::consts::{FRAC_PI_4, PI, TAU};

/// A point of the unit disk with uniform density, by the concentric map of P. Shirley and
/// K. Chiu, "A Low Distortion Map Between Disk and Square", JGT 2(3), 1997.
#[inline]
pub fn uniform_disk(u: (f32, f32)) -> (f32, f32) {
    let (a, b) = (2.0 * u.0 - 1.0, 2.0 * u.1 - 1.0);
    if a == 0.0 && b == 0.0 {
        return (0.0, 0.0);
    }
    // φ = π/4 (b / a), or π/2 - π/4 (a / b), whose cosine and sine are the sine and
    // cosine of π/4 (a / b): both from an angle in [-π/4, π/4]
    if a.abs() > b.abs() {
        let (sin, cos) = sin_cos_quarter(FRAC_PI_4 * (b / a));
        (a * cos, a * sin)
    } else {
        let (sin, cos) = sin_cos_quarter(FRAC_PI_4 * (a / b));
        (b * sin, b * cos)
    }
}

/// A direction of the hemisphere around +z with density cos θ / π (Malley's method: project
/// a uniform point of the disk up to the hemisphere).
#[inline]
pub fn cosine_hemisphere(u: (f32, f32)) -> Vec3 {
    let (x, y) = uniform_disk(u);
    Vec3::new(x, y, (1.0 - x * x - y * y).max(0.0).sqrt())
}

/// Density of `cosine_hemisphere` for a direction with cos θ = `cos_theta`.
#[inline]
pub fn cosine_hemisphere_pdf(cos_theta: f32) -> f32 {
    cos_theta.max(0.0) / PI
}

/// A direction of the unit sphere with uniform density 1 / 4π.
#[inline]
pub fn uniform_sphere(u: (f32, f32)) -> Vec3 {
    let z = 1.0 - 2.0 * u.0;
    let r = (1.0 - z * z).max(0.0).sqrt();
    let (sin_phi, cos_phi) = sin_cos_turns(u.1);
    Vec3::new(r * cos_phi, r * sin_phi, z)
}

pub const UNIFORM_SPHERE_PDF: f32 = 1.0 / (4.0 * PI);

/// A direction of the cone around +z of half-angle θ_max (cos θ_max = `cos_max`), uniform in
/// solid angle: density 1 / (2π (1 - cos θ_max)).
#[inline]
pub fn uniform_cone(u: (f32, f32), cos_max: f32) -> Vec3 {
    let cos = 1.0 - u.0 * (1.0 - cos_max);
    let sin = (1.0 - cos * cos).max(0.0).sqrt();
    let (sin_phi, cos_phi) = sin_cos_turns(u.1);
    Vec3::new(sin * cos_phi, sin * sin_phi, cos)
}

#[inline]
pub fn uniform_cone_pdf(cos_max: f32) -> f32 {
    1.0 / (TAU * (1.0 - cos_max))
}

/// Barycentrics (b1, b2) of a uniform point of a triangle: the square folded onto the
/// triangle by the square root (pbrt-v4, section A.5.4).
#[inline]
pub fn uniform_triangle(u: (f32, f32)) -> (f32, f32) {
    let s = u.0.sqrt();
    (1.0 - s, u.1 * s)
}

/// A point of [0, 1) with density proportional to (1 - x) a + x b (a, b >= 0, not both 0):
/// the inverse of its distribution, x = u (a + b) / (a + sqrt((1 - u) a^2 + u b^2)), the
/// root of the quadratic written without the cancellation of the textbook form (pbrt-v4,
/// section A.5.1 "Sampling a linear function").
#[inline]
pub fn linear(u: f32, a: f32, b: f32) -> f32 {
    if a == b {
        return u;
    }
    let x = u * (a + b) / (a + ((1.0 - u) * a * a + u * b * b).sqrt());
    x.clamp(0.0, 1.0 - f32::EPSILON / 2.0)
}

/// A point of the unit square with density proportional to the bilinear interpolant of the
/// corner values `w` = [w(0, 0), w(1, 0), w(0, 1), w(1, 1)] (non-negative, not all 0): y from
/// its marginal, linear in y, then x from the conditional, linear in x (pbrt-v4, section A.5.2
/// "Sampling a bilinear function").
#[inline]
pub fn bilinear(u: (f32, f32), w: [f32; 4]) -> (f32, f32) {
    let y = linear(u.1, w[0] + w[1], w[2] + w[3]);
    let x = linear(u.0, w[0] + (w[2] - w[0]) * y, w[1] + (w[3] - w[1]) * y);
    (x, y)
}

/// The density of [`bilinear`] at (x, y): the interpolant over its mean.
#[inline]
pub fn bilinear_pdf(p: (f32, f32), w: [f32; 4]) -> f32 {
    let sum = w[0] + w[1] + w[2] + w[3];
    if sum <= 0.0 {
        return 0.0;
    }
    let (x, y) = p;
    let top = w[0] + (w[1] - w[0]) * x;
    let bottom = w[2] + (w[3] - w[2]) * x;
    4.0 * (top + (bottom - top) * y) / sum
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sampling::SampleRng;

    #[test]
    fn frame_is_orthonormal() {
        for n in [
            Vec3::Z,
            -Vec3::Z,
            Vec3::X,
            Vec3::new(0.3, -0.4, 0.866).normalize(),
        ] {
            let f = Frame::new(n);
            assert!(
                f.s.dot(f.t).abs() < 1e-6 && f.s.dot(n).abs() < 1e-6 && f.t.dot(n).abs() < 1e-6
            );
            assert!((f.s.cross(f.t) - n).length() < 1e-5, "right-handed");
        }
    }

    /// Monte Carlo checks of the densities: E[cos θ] under cos/π is 2/3; the fraction of
    /// uniform sphere directions with z > 0.5 is 1/4; cone directions stay in the cone.
    #[test]
    fn warps_have_their_densities() {
        let mut rng = SampleRng::new(11, 0, 0, 0);
        let n = 200_000;
        let (mut cos_sum, mut upper) = (0.0f64, 0);
        for _ in 0..n {
            let u = (rng.next_f32(), rng.next_f32());
            let d = cosine_hemisphere(u);
            assert!((d.length() - 1.0).abs() < 1e-4 && d.z >= 0.0);
            cos_sum += d.z as f64;
            if uniform_sphere(u).z > 0.5 {
                upper += 1;
            }
            assert!(uniform_cone(u, 0.9).z >= 0.9 - 1e-6);
            let (b1, b2) = uniform_triangle(u);
            assert!(b1 >= 0.0 && b2 >= 0.0 && b1 + b2 <= 1.0 + 1e-6);
        }
        assert!((cos_sum / n as f64 - 2.0 / 3.0).abs() < 0.003);
        assert!((upper as f64 / n as f64 - 0.25).abs() < 0.003);
    }

    /// The linear and bilinear warps: the mean of x under the density (1 - x) a + x b is
    /// (a + 2b) / (3 (a + b)); the bilinear warp's points have its density (means of x, y).
    #[test]
    fn linear_and_bilinear_warps_have_their_densities() {
        let mut rng = SampleRng::new(5, 0, 0, 0);
        let n = 200_000;
        for (a, b) in [(1.0f32, 3.0f32), (0.0, 1.0), (2.0, 0.0), (0.5, 0.5)] {
            let mean: f64 = (0..n)
                .map(|_| linear(rng.next_f32(), a, b) as f64)
                .sum::<f64>()
                / n as f64;
            let expected = (a + 2.0 * b) as f64 / (3.0 * (a + b) as f64);
            assert!(
                (mean - expected).abs() < 0.003,
                "{a} {b}: {mean} vs {expected}"
            );
        }
        let w = [0.0, 1.0, 2.0, 5.0];
        let (mut mx, mut my) = (0.0f64, 0.0f64);
        for _ in 0..n {
            let (x, y) = bilinear((rng.next_f32(), rng.next_f32()), w);
            assert!(bilinear_pdf((x, y), w) > 0.0 || (x, y) == (0.0, 0.0));
            (mx, my) = (mx + x as f64, my + y as f64);
        }
        // the expected means, by the midpoint rule on a fine grid
        let (mut ex, mut ey) = (0.0f64, 0.0f64);
        let k = 400;
        for i in 0..k {
            for j in 0..k {
                let (x, y) = ((i as f32 + 0.5) / k as f32, (j as f32 + 0.5) / k as f32);
                let p = bilinear_pdf((x, y), w) as f64 / (k * k) as f64;
                (ex, ey) = (ex + x as f64 * p, ey + y as f64 * p);
            }
        }
        assert!((mx / n as f64 - ex).abs() < 0.003 && (my / n as f64 - ey).abs() < 0.003);
    }
}
