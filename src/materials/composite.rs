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
use crate::params::{Loc, Params, SceneError};
use crate::shapes::SurfaceHit;
use crate::textures::{Texture, TexturePoint};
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

    /// The BSDF and shading frame at `hit`, seen from the side `front` along `wo`, with
    /// `frame` the hit's own shading frame on that side, and the shadowing of a bump or
    /// normal map; `u` is a uniform number for the choices of blends. Textures are looked up
    /// at `tex`, the hit's point for them.
    pub fn at(
        &self,
        hit: &SurfaceHit,
        tex: &TexturePoint,
        front: bool,
        wo: Vec3,
        frame: ShadingFrame,
        u: f32,
    ) -> (Bsdf, ShadingFrame, Terminator) {
        match self {
            Surface::Plain(b) => (*b, frame, Terminator::NONE),
            Surface::Textured { bsdf, textures } => {
                let mut b = *bsdf;
                for (slot, t) in textures {
                    b.set_textured(*slot, t.eval(tex));
                }
                (b, frame, Terminator::NONE)
            }
            Surface::Blend {
                weight,
                first,
                second,
            } => {
                let w = weight.eval_1(tex).clamp(0.0, 1.0);
                if u < w {
                    second.at(hit, tex, front, wo, frame, u / w)
                } else {
                    first.at(hit, tex, front, wo, frame, ((u - w) / (1.0 - w)).min(1.0))
                }
            }
            Surface::TwoSided { front: f, back } => {
                if front {
                    f.at(hit, tex, front, wo, frame, u)
                } else {
                    back.at(hit, tex, front, wo, frame, u)
                }
            }
            Surface::NormalMap { normals, inner } => {
                // the map is written in the front side's shading frame (x along dp/du)
                let local = normals.eval(tex) * 2.0 - Vec3::ONE;
                let base = ShadingFrame::with_tangent(hit.shading_normal, hit.dpdu).frame();
                perturbed(inner, hit, tex, front, wo, u, base.to_world(local))
            }
            Surface::BumpMap {
                height,
                scale,
                inner,
            } => {
                let g = height.eval_1_grad(tex) * *scale;
                let n0 = hit.shading_normal;
                let dpdu = hit.dpdu + n0 * (g.x - n0.dot(hit.dpdu));
                let dpdv = hit.dpdv + n0 * (g.y - n0.dot(hit.dpdv));
                let mut n = dpdu.cross(dpdv);
                // on the side of the geometric normal
                if n.dot(hit.geo_normal) < 0.0 {
                    n = -n;
                }
                perturbed(inner, hit, tex, front, wo, u, n)
            }
        }
    }

    /// Adds every texture of the surface and of the surfaces it wraps to `all`.
    pub fn collect_textures<'a>(&'a self, all: &mut Vec<&'a Texture>) {
        match self {
            Surface::Plain(_) => {}
            Surface::Textured { textures, .. } => all.extend(textures.iter().map(|(_, t)| t)),
            Surface::Blend {
                weight,
                first,
                second,
            } => {
                all.push(weight);
                first.collect_textures(all);
                second.collect_textures(all);
            }
            Surface::TwoSided { front, back } => {
                front.collect_textures(all);
                back.collect_textures(all);
            }
            Surface::NormalMap { normals, inner } => {
                all.push(normals);
                inner.collect_textures(all);
            }
            Surface::BumpMap { height, inner, .. } => {
                all.push(height);
                inner.collect_textures(all);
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

/// The shadowing a bump or normal map adds (Conty Estevez, Lecocq and Stein 2019, "A
/// Microfacet-Based Shadowing Function to Solve the Bump Terminator Problem", Ray Tracing Gems
/// ch. 12, as Mitsuba 3.9.1's `eval_shadow_terminator`, `src/bsdfs/normalmap_helpers.h`): the
/// perturbed normal makes an angle θ_p with the surface's normal `n_base`; a microfacet
/// surface of roughness α^2 = min(tan^2 θ_p / 8, 1) shadows the direction ω_i by
/// G1 = 2 / (1 + sqrt(1 + α^2 tan^2 θ_i)). `alpha2` zero: no map, no factor.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Terminator {
    pub n_base: Vec3,
    pub alpha2: f32,
}

impl Terminator {
    pub const NONE: Terminator = Terminator {
        n_base: Vec3::ZERO,
        alpha2: 0.0,
    };

    /// The factor on f for the direction `wi` of a surface shaded with the (perturbed)
    /// normal `n`: zero if `wi` is on different sides of the two normals (Mitsuba's check),
    /// else the shadowing.
    #[inline]
    pub fn factor(&self, n: Vec3, wi: Vec3) -> f32 {
        if self.alpha2 == 0.0 {
            return 1.0;
        }
        let c = wi.dot(self.n_base);
        if c * wi.dot(n) <= 0.0 {
            return 0.0;
        }
        let c2 = c * c;
        let tan2 = (1.0 - c2).max(0.0) / c2;
        2.0 / (1.0 + (1.0 + self.alpha2 * tan2).sqrt())
    }
}

/// `inner` evaluated with the shading normal `n` (world, the front side's, not necessarily
/// unit) that a normal or bump map gives, as Mitsuba 3.9.1 does (`normalmap_helpers.h`): the
/// normal is turned to the side of ω_o by mirroring it about the surface's normal where it
/// faces away (Schüssler et al. 2017, "Microfacet-based Normal Mapping for Robust Monte Carlo
/// Path Tracing", as Mitsuba's `flip_invalid_normals`); the tangent follows the surface's; the
/// shadowing of [`Terminator`] goes with it.
fn perturbed(
    inner: &Surface,
    hit: &SurfaceHit,
    tex: &TexturePoint,
    front: bool,
    wo: Vec3,
    u: f32,
    n: Vec3,
) -> (Bsdf, ShadingFrame, Terminator) {
    let base = ShadingFrame::with_tangent(hit.shading_frame(front).n, hit.dpdu).frame();
    let mut n = if front { n } else { -n };
    let along = n.dot(base.n);
    if wo.dot(n) <= 0.0 {
        n = 2.0 * along * base.n - n;
    }
    let n = n.try_normalize().unwrap_or(base.n);
    let cos2 = n.dot(base.n).powi(2).min(1.0);
    let tan2 = (1.0 - cos2) / cos2.max(1e-12);
    let terminator = Terminator {
        n_base: base.n,
        alpha2: (0.125 * tan2).clamp(f32::MIN_POSITIVE, 1.0),
    };
    let frame = ShadingFrame::with_tangent(n, base.s);
    let (bsdf, frame, _) = inner.at(hit, tex, front, wo, frame, u);
    (bsdf, frame, terminator)
}

/// The kinds that wrap other BSDFs (Mitsuba's names, the same in Snell's TOML format).
pub const WRAPPERS: &[&str] = &["twosided", "mask", "blendbsdf", "normalmap", "bumpmap"];

/// How many BSDFs the kind `kind` wraps, when `given` are given (`twosided` takes one or
/// two; the plain kinds none).
pub fn inner_count(kind: &str, given: usize) -> usize {
    match kind {
        "twosided" if given == 2 => 2,
        "blendbsdf" => 2,
        k if WRAPPERS.contains(&k) => 1,
        _ => 0,
    }
}

/// The error for a wrong number of wrapped BSDFs (`what` names them as the format does).
pub fn inner_count_message(kind: &str, what: &str) -> String {
    match kind {
        "twosided" => format!("twosided needs one or two {what}s"),
        "blendbsdf" => format!("blendbsdf needs exactly two {what}s"),
        _ => format!("{kind} needs exactly one {what}"),
    }
}

/// A BSDF as a scene format builds it: the surface, whether it scatters on both sides, and
/// the opacity of a `mask` around it.
#[derive(Clone, Debug, PartialEq)]
pub struct Built {
    pub surface: Surface,
    pub two_sided: bool,
    pub opacity: Option<Texture>,
}

/// A parameter that may be a number or a texture (`default` if not given), as a texture.
fn texture_param(p: &mut Params, name: &str, default: f32) -> Result<Texture, SceneError> {
    Ok(match p.take_texture(&[name])? {
        Some((t, _)) => t,
        None => {
            // a mask's opacity and a blend's weight are probabilities (Mitsuba does not
            // check them; an opacity of 2 or -1 was taken)
            let loc = p.loc_of(&[name]);
            let value = p.float_or(&[name], default)?;
            if !(0.0..=1.0).contains(&value) {
                return Err(p.error(
                    &loc.unwrap_or_else(|| p.kind_loc.clone()),
                    format!("{name} must lie within [0, 1], not {value}"),
                ));
            }
            Texture::Constant(Vec3::splat(value))
        }
    })
}

impl Built {
    /// The BSDF of the kind `p` names, a plain kind or a wrapper around `built` (the wrapped
    /// BSDFs, each with where it is written, as many as [`inner_count`] says): the same for
    /// both scene formats.
    pub fn from_params(p: &mut Params, mut built: Vec<(Built, Loc)>) -> Result<Built, SceneError> {
        for (b, loc) in &built {
            if b.opacity.is_some() && p.kind != "twosided" {
                return Err(p.error(loc, "a mask must be the outermost BSDF of a material"));
            }
        }
        Ok(match p.kind.as_str() {
            "twosided" => {
                for (b, loc) in &built {
                    if b.surface.first_bsdf().transmits() {
                        return Err(p.error(loc, "twosided cannot wrap a transmissive BSDF"));
                    }
                }
                let mut it = built.into_iter().map(|(b, _)| b);
                let front = it.next().expect("counted");
                let surface = match it.next() {
                    None => front.surface,
                    Some(back) => Surface::TwoSided {
                        front: Box::new(front.surface),
                        back: Box::new(back.surface),
                    },
                };
                Built {
                    surface,
                    two_sided: true,
                    opacity: front.opacity,
                }
            }
            "mask" => {
                let opacity = texture_param(p, "opacity", 0.5)?;
                let (b, _) = built.pop().expect("counted");
                Built {
                    opacity: Some(opacity),
                    ..b
                }
            }
            "blendbsdf" => {
                let weight = texture_param(p, "weight", 0.5)?;
                let (second, _) = built.pop().expect("counted");
                let (first, _) = built.pop().expect("counted");
                Built {
                    two_sided: first.two_sided && second.two_sided,
                    surface: Surface::Blend {
                        weight,
                        first: Box::new(first.surface),
                        second: Box::new(second.surface),
                    },
                    opacity: None,
                }
            }
            "normalmap" => {
                let Some((normals, _)) = p.take_texture(&["normalmap"])? else {
                    return Err(p.error_at_kind("normalmap needs a texture `normalmap`"));
                };
                let (b, _) = built.pop().expect("counted");
                Built {
                    surface: Surface::NormalMap {
                        normals,
                        inner: Box::new(b.surface),
                    },
                    ..b
                }
            }
            "bumpmap" => {
                let textures: Vec<String> = p.texture_names();
                if textures.len() != 1 {
                    return Err(p.error_at_kind("bumpmap needs exactly one texture (the height)"));
                }
                let (height, _) = p.take_texture(&[textures[0].as_str()])?.expect("listed");
                let scale = p.float_or(&["scale"], 1.0)?;
                let (b, _) = built.pop().expect("counted");
                Built {
                    surface: Surface::BumpMap {
                        height,
                        scale,
                        inner: Box::new(b.surface),
                    },
                    ..b
                }
            }
            _ => {
                let surface = Surface::from_params(p)?;
                Built {
                    two_sided: surface.first_bsdf().transmits(),
                    surface,
                    opacity: None,
                }
            }
        })
    }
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
                s.at(
                    &hit(),
                    &TexturePoint::uv(hit().uv),
                    true,
                    Vec3::Z,
                    ShadingFrame::new(Vec3::Z),
                    u,
                )
                .0
                .diffuse_reflectance()
                .x > 0.5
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
        let (_, f, _) = flat.at(
            &hit(),
            &TexturePoint::uv(hit().uv),
            true,
            Vec3::Z,
            ShadingFrame::new(Vec3::Z),
            0.5,
        );
        assert!((f.n - Vec3::Z).length() < 1e-6);
        let tilted = Surface::NormalMap {
            normals: Texture::Constant(Vec3::new(1.0, 0.5, 1.0)),
            inner: diffuse(0.5),
        };
        let (_, f, _) = tilted.at(
            &hit(),
            &TexturePoint::uv(hit().uv),
            true,
            Vec3::Z,
            ShadingFrame::new(Vec3::Z),
            0.5,
        );
        assert!(
            (f.n - Vec3::new(1.0, 0.0, 1.0).normalize()).length() < 1e-6,
            "{}",
            f.n
        );
        let (_, back, _) = tilted.at(
            &hit(),
            &TexturePoint::uv(hit().uv),
            false,
            -Vec3::Z,
            ShadingFrame::new(-Vec3::Z),
            0.5,
        );
        assert!((back.n + f.n).length() < 1e-6);
    }

    /// Mitsuba 3.9.1's `bumpmap` at one hit of `normal_bump.xml`'s middle sphere (its
    /// `bsdf.eval` printed for three directions, divided by R / π): a bump normal facing away
    /// from the viewer is mirrored, and the terminator shadowing applies.
    #[test]
    fn normal_map_shadowing_is_mitsubas() {
        // a normal map of the bump normal that Mitsuba finds there, in tangent space
        let n_local = Vec3::new(0.116_392, -0.971_62, 0.206_127);
        let hit = SurfaceHit {
            geo_normal: Vec3::new(0.4, 0.4, 0.824_621),
            shading_normal: Vec3::new(0.4, 0.4, 0.824_621),
            dpdu: Vec3::new(-1.256_64, 1.256_64, 0.0),
            dpdv: Vec3::new(0.915_924, 0.915_924, -0.888_577),
            ..hit()
        };
        let s = Surface::NormalMap {
            normals: Texture::Constant((n_local + Vec3::ONE) * 0.5),
            inner: diffuse(0.7),
        };
        let base = ShadingFrame::with_tangent(hit.shading_normal, hit.dpdu).frame();
        let wo = base.to_world(Vec3::new(0.0, 0.565_685, 0.824_621));
        let (_, frame, terminator) = s.at(
            &hit,
            &TexturePoint::uv(hit.uv),
            true,
            wo,
            hit.shading_frame(true),
            0.5,
        );
        let a = (1.0f32 - 0.09).sqrt();
        for (local, mitsuba) in [
            (Vec3::Z, 0.206_128),
            (Vec3::new(-a, 0.0, 0.3), 0.079_779),
            (Vec3::new(0.0, a, 0.3), 0.456_308),
            (Vec3::new(a, 0.0, 0.3), 0.0),
        ] {
            let wi = base.to_world(local);
            let ours = wi.dot(frame.n).max(0.0) * terminator.factor(frame.n, wi);
            assert!(
                (ours - mitsuba).abs() < 2e-3,
                "{local}: {ours} against {mitsuba}"
            );
        }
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
