//! Materials whose BSDF is made at each hit: textured parameters, and Mitsuba's wrappers
//! around other BSDFs (`blendbsdf`, `mask`, `twosided` with two BSDFs, `normalmap`,
//! `bumpmap`).
//!
//! As in pbrt-v4 (materials own their textures and build the BSDF at the hit), a
//! [`Surface`] is resolved at a hit into one of the plain [`Bsdf`] kinds and the shading frame
//! to evaluate it in ([`Surface::at`]); the integrators then use that BSDF as any other. A
//! material whose BSDF is one constant kind has no `Surface` and costs nothing of this.
//!
//! * Textured parameters: the kind's constant BSDF with the values of its textures at the
//!   hit's (u, v) set into it (`Bsdf::set_textured`).
//! * `blendbsdf` (weight w, a number or texture: (1 - w) f_first + w f_second): one of the two
//!   is chosen at each hit with probability (1 - w, w), by a number hashed from the hit. The
//!   choice is an unbiased estimate of the mixture, pbrt-v4's `MixMaterial`; Mitsuba evaluates
//!   both instead, which differs in noise only.
//! * `mask` (opacity α): the surface is there with probability α. The choice is made where
//!   rays meet the surface ([`crate::scene::Scene`]): camera rays, bounces and shadow rays all
//!   pass through where α is 0, as with an alpha-tested leaf in pbrt-v4. A mask wraps the
//!   whole material (the outermost BSDF), as scenes write it.
//! * `twosided` with two BSDFs: the first on the front side, the second on the back side.
//! * `normalmap`: the shading normal is the texture's value n = 2 c - 1 in the surface's
//!   shading frame (tangent space: x along dp/du), Mitsuba 3.9.1 `src/bsdfs/normalmap.cpp`.
//! * `bumpmap`: the height texture h (times `scale`, default 1) displaces the surface along its
//!   normal; dp/du + (dh/du) n and dp/dv + (dh/dv) n give the shading normal (Blinn 1978,
//!   "Simulation of wrinkled surfaces", without the curvature terms, as Mitsuba 3.9.1
//!   `src/bsdfs/bumpmap.cpp`), turned to the side of the shading normal it replaces.

use super::Bsdf;
use crate::geometry::ShadingFrame;
use crate::shapes::SurfaceHit;
use crate::textures::Texture;
use glam::Vec3;

/// A BSDF made at each hit.
#[derive(Clone, Debug, PartialEq)]
pub enum Surface {
    /// A constant BSDF (inside a wrapper).
    Plain(Bsdf),
    /// A kind whose parameters `textures` (slot, texture) vary over the surface.
    Textured {
        bsdf: Bsdf,
        textures: Vec<(usize, Texture)>,
    },
    Blend {
        weight: Texture,
        first: Box<Surface>,
        second: Box<Surface>,
    },
    TwoSided {
        front: Box<Surface>,
        back: Box<Surface>,
    },
    NormalMap {
        normals: Texture,
        inner: Box<Surface>,
    },
    BumpMap {
        height: Texture,
        scale: f32,
        inner: Box<Surface>,
    },
}

/// A uniform number in [0, 1) hashed from a hit point and a direction: the same hit gives the
/// same number whatever the thread or tile, so choices made with it keep renders
/// deterministic. (A 64-bit mix of the coordinates' bits, the finaliser of SplitMix64,
/// Steele et al. 2014.)
#[inline]
pub fn hash_to_unit(p: Vec3, d: Vec3) -> f32 {
    let mut h: u64 = 0x9E37_79B9_7F4A_7C15;
    for x in [p.x, p.y, p.z, d.x, d.y, d.z] {
        h ^= x.to_bits() as u64;
        h = h.wrapping_add(0x9E37_79B9_7F4A_7C15);
        h = (h ^ (h >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        h = (h ^ (h >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        h ^= h >> 31;
    }
    (h >> 40) as f32 / (1u64 << 24) as f32
}

impl Surface {
    /// A kind of [`Bsdf`] whose parameters may be textures (those of
    /// [`Bsdf::textured_params`], given as texture values): the same for both formats.
    pub fn from_params(
        p: &mut crate::params::Params,
    ) -> Result<Surface, crate::params::SceneError> {
        let mut textures = Vec::new();
        for (slot, name) in Bsdf::textured_params(&p.kind).iter().enumerate() {
            if let Some((t, _)) = p.take_texture(&[name])? {
                textures.push((slot, t));
            }
        }
        let bsdf = Bsdf::from_params(p)?;
        Ok(if textures.is_empty() {
            Surface::Plain(bsdf)
        } else {
            Surface::Textured { bsdf, textures }
        })
    }

    /// The BSDF and shading frame at `hit`, seen from the side `front`, with `frame` the
    /// hit's own shading frame on that side; `u` is a uniform number for the choices of
    /// blends.
    pub fn at(
        &self,
        hit: &SurfaceHit,
        front: bool,
        frame: ShadingFrame,
        u: f32,
    ) -> (Bsdf, ShadingFrame) {
        match self {
            Surface::Plain(b) => (*b, frame),
            Surface::Textured { bsdf, textures } => {
                let mut b = *bsdf;
                for (slot, t) in textures {
                    b.set_textured(*slot, t.eval(hit.uv));
                }
                (b, frame)
            }
            Surface::Blend {
                weight,
                first,
                second,
            } => {
                let w = weight.eval_1(hit.uv).clamp(0.0, 1.0);
                if u < w {
                    second.at(hit, front, frame, u / w)
                } else {
                    first.at(hit, front, frame, ((u - w) / (1.0 - w)).min(1.0))
                }
            }
            Surface::TwoSided { front: f, back } => {
                if front {
                    f.at(hit, front, frame, u)
                } else {
                    back.at(hit, front, frame, u)
                }
            }
            Surface::NormalMap { normals, inner } => {
                // the map is written in the front side's frame (x along dp/du)
                let base = ShadingFrame::with_tangent(hit.shading_normal, hit.dpdu).frame();
                let local = normals.eval(hit.uv) * 2.0 - Vec3::ONE;
                let n = base.to_world(local).normalize_or(hit.shading_normal);
                inner.at(hit, front, on_side(n, hit.dpdu, front), u)
            }
            Surface::BumpMap {
                height,
                scale,
                inner,
            } => {
                let g = height.eval_1_grad(hit.uv) * *scale;
                let n0 = hit.shading_normal;
                let dpdu = hit.dpdu + n0 * g.x;
                let dpdv = hit.dpdv + n0 * g.y;
                let mut n = dpdu.cross(dpdv).normalize_or(n0);
                if n.dot(n0) < 0.0 {
                    n = -n;
                }
                inner.at(hit, front, on_side(n, dpdu, front), u)
            }
        }
    }

    /// Whether any part reads texture coordinates or tangents.
    pub fn needs_uv(&self) -> bool {
        match self {
            Surface::Plain(b) => b.needs_uv(),
            Surface::Textured { .. } | Surface::NormalMap { .. } | Surface::BumpMap { .. } => true,
            Surface::Blend {
                weight,
                first,
                second,
            } => !weight.is_constant() || first.needs_uv() || second.needs_uv(),
            Surface::TwoSided { front, back } => front.needs_uv() || back.needs_uv(),
        }
    }

    /// A representative constant BSDF (the first one inside), for what a material reports
    /// before any hit (whether it is transparent).
    pub fn first_bsdf(&self) -> Bsdf {
        match self {
            Surface::Plain(b) | Surface::Textured { bsdf: b, .. } => *b,
            Surface::Blend { first, .. } => first.first_bsdf(),
            Surface::TwoSided { front, .. } => front.first_bsdf(),
            Surface::NormalMap { inner, .. } | Surface::BumpMap { inner, .. } => inner.first_bsdf(),
        }
    }
}

/// The shading frame of the (front side's) normal `n` with tangent `dpdu`, on the side
/// `front`.
#[inline]
fn on_side(n: Vec3, dpdu: Vec3, front: bool) -> ShadingFrame {
    ShadingFrame::with_tangent(if front { n } else { -n }, dpdu)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::materials::Diffuse;
    use crate::shapes::PrimitiveId;
    use glam::Vec2;

    fn hit() -> SurfaceHit {
        SurfaceHit {
            t: 1.0,
            point: Vec3::ZERO,
            geo_normal: Vec3::Z,
            shading_normal: Vec3::Z,
            uv: Vec2::new(0.3, 0.6),
            dpdu: Vec3::X,
            dpdv: Vec3::Y,
            material: 0,
            prim: PrimitiveId::Shape(0),
        }
    }

    fn diffuse(r: f32) -> Box<Surface> {
        Box::new(Surface::Plain(Bsdf::Diffuse(Diffuse {
            reflectance: Vec3::splat(r),
        })))
    }

    /// A blend picks its second BSDF with probability w.
    #[test]
    fn blend_chooses_by_weight() {
        let s = Surface::Blend {
            weight: Texture::Constant(Vec3::splat(0.25)),
            first: diffuse(0.1),
            second: diffuse(0.9),
        };
        let n = 10000;
        let seconds = (0..n)
            .filter(|&i| {
                let u = (i as f32 + 0.5) / n as f32;
                s.at(&hit(), true, ShadingFrame::new(Vec3::Z), u)
                    .0
                    .diffuse_reflectance()
                    .x
                    > 0.5
            })
            .count();
        assert_eq!(seconds, 2500);
    }

    /// A normal map of the flat normal (0.5, 0.5, 1) keeps the normal; one tilted along x
    /// tilts the normal along dp/du; seen from the back, the frame is turned over.
    #[test]
    fn normal_map_in_tangent_space() {
        let flat = Surface::NormalMap {
            normals: Texture::Constant(Vec3::new(0.5, 0.5, 1.0)),
            inner: diffuse(0.5),
        };
        let (_, f) = flat.at(&hit(), true, ShadingFrame::new(Vec3::Z), 0.5);
        assert!((f.n - Vec3::Z).length() < 1e-6);
        let tilted = Surface::NormalMap {
            normals: Texture::Constant(Vec3::new(1.0, 0.5, 1.0)),
            inner: diffuse(0.5),
        };
        let (_, f) = tilted.at(&hit(), true, ShadingFrame::new(Vec3::Z), 0.5);
        assert!(
            (f.n - Vec3::new(1.0, 0.0, 1.0).normalize()).length() < 1e-6,
            "{}",
            f.n
        );
        let (_, back) = tilted.at(&hit(), false, ShadingFrame::new(-Vec3::Z), 0.5);
        assert!((back.n + f.n).length() < 1e-6);
    }

    #[test]
    fn hashed_numbers_are_uniform_and_deterministic() {
        let mut below = 0;
        for i in 0..10000 {
            let p = Vec3::new(i as f32 * 0.01, 0.5, -0.25);
            let u = hash_to_unit(p, Vec3::Z);
            assert!((0.0..1.0).contains(&u));
            assert_eq!(u, hash_to_unit(p, Vec3::Z));
            below += (u < 0.3) as i32;
        }
        assert!((2800..3200).contains(&below), "{below}");
    }
}
