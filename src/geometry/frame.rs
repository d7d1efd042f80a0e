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
/// side of ω_o), the frame in which BSDFs are evaluated. The tangents are made when a BSDF
/// asks for local coordinates ([`ShadingFrame::to_world`], [`ShadingFrame::to_local`]): the
/// lecture's BSDFs need the normal alone, and making the tangents at every hit of a Whitted
/// render cost it 2.5% (`scenes/lecture.toml`, `bench/ab.py render`).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ShadingFrame {
    pub n: Vec3,
}

impl ShadingFrame {
    #[inline(always)]
    pub fn new(n: Vec3) -> Self {
        ShadingFrame { n }
    }

    /// The orthonormal frame around the normal.
    #[inline(always)]
    pub fn frame(&self) -> Frame {
        Frame::new(self.n)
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
}
