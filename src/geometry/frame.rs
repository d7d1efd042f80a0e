//! Orthonormal frames: the local coordinates in which shading happens (z along the normal).

use glam::Vec3;

/// An orthonormal frame around a unit normal, without branches on the normal's direction:
/// T. Duff et al., "Building an Orthonormal Basis, Revisited", JCGT 6(1), 2017.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Frame {
    pub s: Vec3,
    pub t: Vec3,
    pub n: Vec3,
}

impl Frame {
    #[inline]
    pub fn new(n: Vec3) -> Self {
        let sign = 1.0f32.copysign(n.z);
        let a = -1.0 / (sign + n.z);
        let b = n.x * n.y * a;
        Frame {
            s: Vec3::new(1.0 + sign * n.x * n.x * a, sign * b, -sign * n.x),
            t: Vec3::new(b, sign + n.y * n.y * a, -n.y),
            n,
        }
    }

    /// Local coordinates (x, y, z) with z along the normal, to world.
    #[inline]
    pub fn to_world(&self, v: Vec3) -> Vec3 {
        v.x * self.s + v.y * self.t + v.z * self.n
    }

    /// World coordinates to local ones (x along `s`, y along `t`, z along `n`).
    #[inline]
    pub fn to_local(&self, v: Vec3) -> Vec3 {
        Vec3::new(v.dot(self.s), v.dot(self.t), v.dot(self.n))
    }
}

/// The local shading frame at a surface point: z along the shading normal `n` (turned to the
/// side of ω_o), the frame in which BSDFs are evaluated. Its first tangent follows the
/// surface's dp/du (`dpdu`) made orthogonal to `n` (Gram-Schmidt, as Mitsuba 3's
/// `SurfaceInteraction::initialize_sh_frame`), so that anisotropic roughness and normal maps
/// run along the texture's axes; where the hit has no parametrisation (`dpdu` zero: no
/// material of the scene reads it) the tangents are any orthonormal pair.
///
/// The tangents are made when a BSDF asks for local coordinates ([`ShadingFrame::to_world`],
/// [`ShadingFrame::to_local`]): the lecture's BSDFs need the normal alone, and making the
/// tangents at every hit of a Whitted render cost it 2.5% (`scenes/lecture.toml`,
/// `bench/ab.py render`).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ShadingFrame {
    pub n: Vec3,
    /// dp/du at the point (not necessarily unit or orthogonal to `n`), or zero.
    pub dpdu: Vec3,
}

impl ShadingFrame {
    /// The frame of normal `n` with arbitrary tangents.
    #[inline(always)]
    pub fn new(n: Vec3) -> Self {
        ShadingFrame {
            n,
            dpdu: Vec3::ZERO,
        }
    }

    /// The frame of normal `n` whose first tangent follows `dpdu`.
    #[inline(always)]
    pub fn with_tangent(n: Vec3, dpdu: Vec3) -> Self {
        ShadingFrame { n, dpdu }
    }

    /// The orthonormal frame around the normal: s along dp/du where there is one (and it is
    /// not parallel to the normal), t = n x s.
    #[inline(always)]
    pub fn frame(&self) -> Frame {
        let s = self.dpdu - self.n * self.n.dot(self.dpdu);
        let len2 = s.length_squared();
        if len2 > 1e-12 * self.dpdu.length_squared() && len2 > 0.0 {
            let s = s / len2.sqrt();
            Frame {
                s,
                t: self.n.cross(s),
                n: self.n,
            }
        } else {
            Frame::new(self.n)
        }
    }

    /// Local coordinates (z along the normal) to world.
    #[inline(always)]
    pub fn to_world(&self, v: Vec3) -> Vec3 {
        self.frame().to_world(v)
    }

    /// World coordinates to local ones.
    #[inline(always)]
    pub fn to_local(&self, v: Vec3) -> Vec3 {
        self.frame().to_local(v)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frame_is_orthonormal_and_round_trips() {
        for n in [
            Vec3::Z,
            -Vec3::Z,
            Vec3::new(0.3, -0.5, 0.8).normalize(),
            Vec3::X,
        ] {
            let f = Frame::new(n);
            for (a, b) in [(f.s, f.t), (f.t, f.n), (f.n, f.s)] {
                assert!(a.dot(b).abs() < 1e-6);
            }
            assert!((f.s.cross(f.t) - f.n).length() < 1e-6, "right-handed");
            let v = Vec3::new(0.2, -0.7, 0.4);
            assert!((f.to_world(f.to_local(v)) - v).length() < 1e-6);
            assert!((f.to_local(n) - Vec3::Z).length() < 1e-6);
        }
    }

    /// The first tangent follows dp/du, made orthogonal to the normal; without dp/du (or with
    /// one along the normal) the frame is still orthonormal and right-handed.
    #[test]
    fn shading_frame_follows_dpdu() {
        let n = Vec3::new(0.0, 0.6, 0.8);
        let f = ShadingFrame::with_tangent(n, Vec3::new(3.0, 1.0, 0.0)).frame();
        let expected_s = (Vec3::new(3.0, 1.0, 0.0) - n * 0.6).normalize();
        assert!((f.s - expected_s).length() < 1e-6, "{}", f.s);
        assert!((f.s.cross(f.t) - n).length() < 1e-6);
        for dpdu in [Vec3::ZERO, n * 2.0] {
            let f = ShadingFrame::with_tangent(n, dpdu).frame();
            assert!(f.s.dot(n).abs() < 1e-6 && (f.s.cross(f.t) - n).length() < 1e-6);
        }
    }
}
