//! Directions uniform in the solid angle of a rectangle seen from a point: C. Ureña,
//! M. Fajardo and A. King, "An Area-Preserving Parametrization for Spherical Rectangles",
//! EGSR 2013 (Computer Graphics Forum 32(4)), as pbrt-v4 samples rectangular bilinear patches
//! (`SampleSphericalRectangle`, src/pbrt/util/sampling.cpp; section 6.6.4 of "Physically
//! Based Rendering", 4th edition).
//!
//! In the frame of the rectangle (x and y along its edges, z its normal, turned away from
//! the receiver so that its plane is at z0 < 0), seen from the origin, the rectangle is
//! [x0, x1] x [y0, y1] at depth z0. Its spherical image is a quadrilateral whose interior
//! angles γ0..γ3 sum to 2π + Ω. The first number u picks the sub-rectangle [x0, xu] x [y0, y1]
//! of solid angle u Ω: its angles at the far corners sum to u Ω + k with k = 2π - γ2 - γ3,
//! which has the closed-form solution for xu below; the second number v picks y uniformly in
//! h = y / sqrt(xu² + z0² + y²), the sine of the elevation along the column x = xu, over which
//! the solid angle's measure |z0| dx dy / r³ is uniform in h.
//!
//! Like spherical triangles ([`super::spherical_triangle`]), a rectangle of a tiny solid angle
//! is better sampled by area and one of nearly a hemisphere is ill-conditioned: the caller
//! keeps area sampling outside [`MIN_SOLID_ANGLE`, `MAX_SOLID_ANGLE`]. The construction is
//! done in f64 (Ω is a small difference of angles near 2π, and xu depends on u Ω + k near π
//! through a quotient of small numbers), but for the sine and cosine of u Ω. A sample takes
//! one arctangent (Ω's, which the density needs too) and one sine and cosine: no more than
//! one of a spherical triangle (tests/light_sampling.rs, `light_sample_cost`).

use glam::{DVec3, Vec3};

pub use super::spherical_triangle::{MAX_SOLID_ANGLE, MIN_SOLID_ANGLE};

/// How far from a rectangle two triangles may be and still be sampled as one, relative to
/// its size: well above f32 rounding of placed vertices near the origin (1e-7), well below
/// what would show as a density error.
const TOLERANCE: f32 = 1e-5;

/// A rectangle: the corner `corner`, its edges along the unit, orthogonal `x` and `y`, of
/// lengths `width` and `height`; `z` = x × y.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rectangle {
    pub corner: DVec3,
    pub x: DVec3,
    pub y: DVec3,
    pub z: DVec3,
    pub width: f64,
    pub height: f64,
}

/// The rectangle as seen from a receiver, in the rectangle's frame with the receiver at the
/// origin and z turned so that the rectangle is at depth `z0` ≤ 0: it spans [`x0`, `x1`] x
/// [`y0`, `y1`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct View {
    pub x0: f64,
    pub x1: f64,
    pub y0: f64,
    pub y1: f64,
    pub z0: f64,
    /// The rectangle's z axis, turned away from the receiver.
    pub z: DVec3,
}

impl Rectangle {
    /// The rectangle with corner `corner` and edges `e1`, `e2`, if they are orthogonal (within
    /// `TOLERANCE` (1e-5)) and not degenerate.
    pub fn new(corner: Vec3, e1: Vec3, e2: Vec3) -> Option<Self> {
        let (e1, e2) = (e1.as_dvec3(), e2.as_dvec3());
        let (width, height) = (e1.length(), e2.length());
        if !(width > 0.0 && height > 0.0 && width.is_finite() && height.is_finite()) {
            return None;
        }
        if e1.dot(e2).abs() > TOLERANCE as f64 * width * height {
            return None;
        }
        let x = e1 / width;
        // Gram-Schmidt: y exactly orthogonal to x
        let y = (e2 - e2.dot(x) * x).try_normalize()?;
        Some(Rectangle {
            corner: corner.as_dvec3(),
            x,
            y,
            z: x.cross(y),
            width,
            height,
        })
    }

    /// The rectangle that the two triangles `a` and `b` (vertices anticlockwise seen from the
    /// front) make, if they do: four distinct vertices, two of them shared (the diagonal); the
    /// diagonals bisect each other (a parallelogram, hence planar) and are equally long (a
    /// rectangle), within `TOLERANCE` (1e-5) of its size; and the same front side. Its `z` is that
    /// front.
    pub fn from_triangles(a: [Vec3; 3], b: [Vec3; 3]) -> Option<Self> {
        let shared_in_a: Vec<usize> = (0..3).filter(|&i| b.contains(&a[i])).collect();
        if shared_in_a.len() != 2 || a[0] == a[1] || a[1] == a[2] || a[2] == a[0] {
            return None;
        }
        let lone_a = (0..3).find(|i| !shared_in_a.contains(i))?;
        let lone_b = (0..3).find(|&i| !a.contains(&b[i]))?;
        let (s, t) = (a[shared_in_a[0]], a[shared_in_a[1]]);
        let (pa, pb) = (a[lone_a], b[lone_b]);
        if b.iter().filter(|v| a.contains(v)).count() != 2 {
            return None;
        }
        let diagonal = (pb - pa).length();
        let tolerance = TOLERANCE * diagonal;
        if ((pa + pb) - (s + t)).length() > tolerance
            || ((s - t).length() - diagonal).abs() > tolerance
        {
            return None;
        }
        let normal_a = (a[1] - a[0]).cross(a[2] - a[0]);
        let normal_b = (b[1] - b[0]).cross(b[2] - b[0]);
        if normal_a.dot(normal_b) <= 0.0 {
            return None;
        }
        // edges from the lone corner of `a`, ordered so that e1 x e2 is the front
        let (mut e1, mut e2) = (s - pa, t - pa);
        if e1.cross(e2).dot(normal_a) < 0.0 {
            std::mem::swap(&mut e1, &mut e2);
        }
        Rectangle::new(pa, e1, e2)
    }

    /// The centre.
    pub fn centre(&self) -> Vec3 {
        (self.corner + 0.5 * (self.width * self.x + self.height * self.y)).as_vec3()
    }

    /// The squared length of the diagonal.
    pub fn diagonal_squared(&self) -> f32 {
        (self.width * self.width + self.height * self.height) as f32
    }

    /// The rectangle as seen from `p`.
    #[inline]
    pub fn view(&self, p: Vec3) -> View {
        let d = self.corner - p.as_dvec3();
        let (x0, y0, z0) = (d.dot(self.x), d.dot(self.y), d.dot(self.z));
        let (z0, z) = if z0 > 0.0 {
            (-z0, -self.z)
        } else {
            (z0, self.z)
        };
        View {
            x0,
            x1: x0 + self.width,
            y0,
            y1: y0 + self.height,
            z0,
            z,
        }
    }

    /// The solid angle the rectangle subtends from `p`.
    pub fn solid_angle_from(&self, p: Vec3) -> f64 {
        self.view(p).solid_angle()
    }

    /// The direction from `p` for the numbers `u`, uniform in the solid angle `omega` of
    /// `view` (= `self.view(p)`, whose [`View::solid_angle`] it is), and the point of the
    /// rectangle it reaches. `omega` must be positive.
    #[inline]
    pub fn sample(&self, p: Vec3, view: &View, omega: f64, u: (f32, f32)) -> (Vec3, Vec3) {
        let (x, y) = view.sample(omega, u);
        let offset = x * self.x + y * self.y + view.z0 * view.z;
        let point = p.as_dvec3() + offset;
        (offset.normalize().as_vec3(), point.as_vec3())
    }
}

impl View {
    /// The solid angle: the rectangle as two triangles (corner 00, 10, 11 and 00, 11, 01),
    /// each by A. van Oosterom and J. Strackee's tan(Ω / 2) = |a · (b × c)| / (|a| |b| |c| +
    /// (a·b)|c| + (a·c)|b| + (b·c)|a|) (IEEE Trans. Biomedical Engineering 30(2), 1983),
    /// whose triple products are both |z0| w h here. The two half angles, which sum to Ω / 2 ≤
    /// π, are added as the argument of the product of the complex numbers (denominator + i
    /// triple), so that one arctangent is left.
    #[inline]
    pub fn solid_angle(&self) -> f64 {
        let v = [
            DVec3::new(self.x0, self.y0, self.z0),
            DVec3::new(self.x1, self.y0, self.z0),
            DVec3::new(self.x1, self.y1, self.z0),
            DVec3::new(self.x0, self.y1, self.z0),
        ];
        let l = v.map(|q| q.length());
        let triple = -self.z0 * (self.x1 - self.x0) * (self.y1 - self.y0);
        let denominator = |a: usize, b: usize, c: usize| {
            l[a] * l[b] * l[c]
                + v[a].dot(v[b]) * l[c]
                + v[a].dot(v[c]) * l[b]
                + v[b].dot(v[c]) * l[a]
        };
        let (d1, d2) = (denominator(0, 1, 2), denominator(0, 2, 3));
        // (d1 + i t)(d2 + i t): its argument is the sum of the half angles, in [0, π]
        let omega = 2.0 * (triple * (d1 + d2)).atan2(d1 * d2 - triple * triple);
        omega.max(0.0)
    }

    /// The point (x, y) of the rectangle (at depth z0) for the numbers `u`, uniform in the
    /// solid angle `omega` (= [`View::solid_angle`], positive).
    #[inline]
    pub fn sample(&self, omega: f64, u: (f32, f32)) -> (f64, f64) {
        let View {
            x0, x1, y0, y1, z0, ..
        } = *self;
        let z0_squared = z0 * z0;
        // b0 and b1: the z components of the unit normals of the great circles through the
        // edges y = y0 and y = y1
        let (r0, r1) = ((z0_squared + y0 * y0).sqrt(), (z0_squared + y1 * y1).sqrt());
        let (b0, b1) = (-y0 / r0, y1 / r1);
        // k = 2π - γ2 - γ3 = (π - γ2) + (π - γ3), γ2 and γ3 the interior angles at the corners
        // (x0, y1) and (x0, y0) (Ureña et al., section 3.2). From the edges' normals, π - γ2
        // is the argument of -x0 y1 + i |z0| |v01| and π - γ3 that of x0 y0 + i |z0| |v00|,
        // whose moduli are sqrt(x0² + z0²) r1 and sqrt(x0² + z0²) r0: k is the argument of
        // their product, of modulus (x0² + z0²) r0 r1, and only its sine and cosine are needed
        // (no arctangent).
        let l01 = (x0 * x0 + y1 * y1 + z0_squared).sqrt();
        let l00 = (x0 * x0 + y0 * y0 + z0_squared).sqrt();
        let (c2, s2) = (-x0 * y1, -z0 * l01);
        let (c3, s3) = (x0 * y0, -z0 * l00);
        let modulus = (x0 * x0 + z0_squared) * r0 * r1;
        let inverse = if modulus > 0.0 { 1.0 / modulus } else { 0.0 };
        let (cos_k, sin_k) = ((c2 * c3 - s2 * s3) * inverse, (c2 * s3 + s2 * c3) * inverse);
        // the sub-rectangle [x0, xu] of solid angle u Ω has the angles γ0' + γ1' = au at its
        // far corners, au = u Ω + k; with cu the z component of the normal of its edge x = xu,
        // cos γ0' = -b0 cu and cos γ1' = -b1 cu, whence cu = sign(fu) / sqrt(fu² + b0²), fu =
        // (b0 cos au - b1) / sin au, and xu = |z0| cu / sqrt(1 - cu²) =
        // |z0| sign(fu) / sqrt(fu² - (1 - b0²)), 1 - b0² = z0² / r0². The sine and cosine of
        // u Ω in f32 (its error is that of u Ω's rounding to f32; f64's are twice as slow).
        let (sin_uo, cos_uo) = (u.0 * omega as f32).sin_cos();
        let (sin_uo, cos_uo) = (sin_uo as f64, cos_uo as f64);
        let sin_au = sin_uo * cos_k + cos_uo * sin_k;
        let cos_au = cos_uo * cos_k - sin_uo * sin_k;
        let fu = (b0 * cos_au - b1) / sin_au;
        let xu = if fu.is_nan() {
            // the symmetric receiver's 0 / 0 at au = π: the column through its foot
            0.0
        } else {
            let square = fu * fu - z0_squared / (r0 * r0);
            if square > 0.0 {
                (-z0 / square.sqrt()).copysign(fu)
            } else if fu > 0.0 {
                x1
            } else {
                x0
            }
        };
        let xu = xu.clamp(x0, x1);
        // y uniform in h = y / sqrt(d² + y²) between its values at y0 and y1
        let d_squared = xu * xu + z0_squared;
        let d = d_squared.sqrt();
        let h0 = y0 / (d_squared + y0 * y0).sqrt();
        let h1 = y1 / (d_squared + y1 * y1).sqrt();
        let hv = h0 + u.1 as f64 * (h1 - h0);
        let one_minus_hv2 = (1.0 - hv) * (1.0 + hv);
        let yv = if one_minus_hv2 > 0.0 {
            hv * d / one_minus_hv2.sqrt()
        } else if hv > 0.0 {
            y1
        } else {
            y0
        };
        (xu, yv.clamp(y0, y1))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sampling::spherical_triangle;
    use crate::sampling::SampleRng;
    use approx::assert_relative_eq;
    use std::f64::consts::PI;

    /// The square [-a, a]^2 seen from the height h above its centre subtends
    /// 4 asin(a² / (a² + h²)).
    #[test]
    fn solid_angle_of_a_square_from_above_its_centre() {
        let r = Rectangle::new(Vec3::new(-1.0, -1.0, 0.0), 2.0 * Vec3::X, 2.0 * Vec3::Y).unwrap();
        for h in [1e-3f32, 0.1, 1.0, 10.0, 1e3] {
            let expected = 4.0 * (1.0 / (1.0 + (h as f64).powi(2))).asin();
            let omega = r.solid_angle_from(Vec3::new(0.0, 0.0, h));
            assert_relative_eq!(omega, expected, max_relative = 1e-6);
            // from below too
            let omega = r.solid_angle_from(Vec3::new(0.0, 0.0, -h));
            assert_relative_eq!(omega, expected, max_relative = 1e-6);
        }
    }

    /// The solid angle is that of its two triangles, from anywhere off its plane.
    #[test]
    fn solid_angle_is_that_of_its_triangles() {
        let (c, e1, e2) = (
            Vec3::new(0.3, -0.2, 0.5),
            Vec3::new(1.0, 0.5, 0.0),
            Vec3::new(-0.25, 0.5, 0.8),
        );
        let r = Rectangle::new(c, e1, e2).unwrap();
        let mut rng = SampleRng::new(7, 0, 0, 0);
        for _ in 0..200 {
            let p = Vec3::new(rng.next_f32(), rng.next_f32(), rng.next_f32()) * 4.0 - 2.0;
            let t = spherical_triangle::solid_angle_from(p, [c, c + e1, c + e1 + e2])
                + spherical_triangle::solid_angle_from(p, [c, c + e1 + e2, c + e2]);
            assert_relative_eq!(r.solid_angle_from(p) as f32, t, max_relative = 1e-4);
        }
    }

    #[test]
    fn only_rectangles_of_two_triangles_are_found() {
        let (c, e1, e2) = (Vec3::new(1.0, 2.0, 3.0), 2.0 * Vec3::X, 3.0 * Vec3::Z);
        let (p0, p1, p2, p3) = (c, c + e1, c + e1 + e2, c + e2);
        let r = Rectangle::from_triangles([p0, p1, p2], [p0, p2, p3]).unwrap();
        // the front: e1 x e2 = -y
        assert_eq!(r.z, -DVec3::Y);
        assert_relative_eq!(r.width * r.height, 6.0);
        assert_eq!(r.centre(), c + 0.5 * (e1 + e2));
        // cut along the other diagonal, in another vertex order
        assert!(Rectangle::from_triangles([p1, p3, p0], [p3, p1, p2]).is_some());
        // the two halves facing opposite ways
        assert!(Rectangle::from_triangles([p0, p1, p2], [p0, p3, p2]).is_none());
        // a parallelogram that is not a rectangle
        let s = 0.5 * Vec3::X;
        assert!(Rectangle::from_triangles([p0, p1, p2 + s], [p0, p2 + s, p3 + s]).is_none());
        // not planar: one corner lifted
        let q = p3 + 0.01 * Vec3::Y;
        assert!(Rectangle::from_triangles([p0, p1, p2], [p0, p2, q]).is_none());
        // a trapezoid
        assert!(Rectangle::from_triangles([p0, p1, p2], [p0, p2, p3 + s]).is_none());
        // sharing one vertex only, or all three
        assert!(Rectangle::from_triangles([p0, p1, p2], [p0, p3, c - e2]).is_none());
        assert!(Rectangle::from_triangles([p0, p1, p2], [p1, p2, p0]).is_none());
    }

    /// Chi-square of the sampled points over a 8 x 8 grid of the rectangle, whose cells'
    /// exact solid angles give the expected counts, from receivers near, far, grazing and
    /// beside the rectangle; every point on the rectangle and its direction the one to it.
    #[test]
    fn samples_are_uniform_in_solid_angle() {
        let (c, e1, e2) = (Vec3::new(-1.0, 0.0, -0.5), 2.0 * Vec3::X, 1.2 * Vec3::Z);
        let r = Rectangle::new(c, e1, e2).unwrap();
        let receivers = [
            Vec3::new(0.0, 0.5, 0.1),
            Vec3::new(0.0, -0.05, 0.0),
            Vec3::new(0.9, 0.02, 0.5),
            Vec3::new(2.5, 0.3, 0.1),
            Vec3::new(-1.3, -0.01, -0.7),
            Vec3::new(0.5, 4.0, 1.0),
        ];
        const N: usize = 8;
        for (k, &p) in receivers.iter().enumerate() {
            let view = r.view(p);
            let omega = view.solid_angle();
            let n = 200_000;
            let mut counts = [0u32; N * N];
            let mut rng = SampleRng::new(0x7ec + k as u64, 0, 0, 0);
            for _ in 0..n {
                let u = (rng.next_f32(), rng.next_f32());
                let (wi, q) = r.sample(p, &view, omega, u);
                let local = (q - c).as_dvec3();
                let (s, t) = (local.dot(r.x) / r.width, local.dot(r.y) / r.height);
                assert!(
                    local.dot(r.z).abs() < 1e-5 && (-1e-6..=1.0 + 1e-6).contains(&s),
                    "receiver {k}: {q} off the rectangle"
                );
                assert!((-1e-6..=1.0 + 1e-6).contains(&t), "receiver {k}: {q}");
                assert!(((q - p).normalize() - wi).length() < 1e-5);
                let (i, j) = (
                    ((s * N as f64) as usize).min(N - 1),
                    ((t * N as f64) as usize).min(N - 1),
                );
                counts[i * N + j] += 1;
            }
            let mut chi2 = 0.0;
            for i in 0..N {
                for j in 0..N {
                    let cell = Rectangle::new(
                        c + (i as f32 / N as f32) * e1 + (j as f32 / N as f32) * e2,
                        e1 / N as f32,
                        e2 / N as f32,
                    )
                    .unwrap();
                    let e = n as f64 * cell.solid_angle_from(p) / omega;
                    chi2 += (counts[i * N + j] as f64 - e).powi(2) / e;
                }
            }
            // 63 degrees of freedom: P(chi2 > 106.1) = 5e-4
            assert!(chi2 < 106.1, "receiver {k} at {p} (Ω {omega}): chi2 {chi2}");
        }
    }

    /// Receivers in the rectangle's plane, at its edges and corners, and very far away give a
    /// finite solid angle, and any sample they are asked for is finite and on the rectangle.
    #[test]
    fn degenerate_receivers_give_no_nan() {
        let r = Rectangle::new(Vec3::ZERO, Vec3::X, Vec3::Y).unwrap();
        let receivers = [
            Vec3::new(0.5, 0.5, 0.0),
            Vec3::new(2.0, 0.5, 0.0),
            Vec3::new(1.0, 0.5, 0.0),
            Vec3::new(1.0, 1.0, 0.0),
            Vec3::ZERO,
            Vec3::new(0.5, 0.5, 1e-30),
            Vec3::new(1.0 + 1e-7, 0.5, 1e-7),
            Vec3::new(0.5, 0.5, 1e7),
            Vec3::new(1e7, -1e7, 1.0),
            Vec3::new(0.5, 0.5, -1e-6),
        ];
        let mut rng = SampleRng::new(3, 0, 0, 0);
        for p in receivers {
            let view = r.view(p);
            let omega = view.solid_angle();
            assert!(
                omega.is_finite() && (0.0..=2.0 * PI).contains(&omega),
                "{p}: {omega}"
            );
            for _ in 0..1000 {
                let u = (rng.next_f32(), rng.next_f32());
                let (x, y) = view.sample(omega.max(1e-12), u);
                assert!(x.is_finite() && y.is_finite(), "{p}: ({x}, {y})");
                assert!((view.x0..=view.x1).contains(&x) && (view.y0..=view.y1).contains(&y));
            }
        }
        for u in [(0.0, 0.0), (1.0, 1.0), (0.5, 0.5), (0.0, 1.0), (1.0, 0.0)] {
            // the symmetric receiver, whose middle column is a 0 / 0
            let view = r.view(Vec3::new(0.5, 0.5, 0.3));
            let (x, y) = view.sample(view.solid_angle(), u);
            assert!(x.is_finite() && y.is_finite(), "{u:?}: ({x}, {y})");
        }
    }
}
