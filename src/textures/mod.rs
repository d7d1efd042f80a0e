//! Textures: values that vary over a surface, looked up by its texture coordinates (u, v)
//! or, for a mesh's own colours, by the point on its triangle ([`TexturePoint`]).
//!
//! [`Texture`] declares once what every kind answers: its colour at a point ([`Texture::eval`]),
//! its value as one number ([`Texture::eval_1`]: a one-channel image's value, else the
//! luminance, as Mitsuba 3's `eval_1`) and the gradient of that number in (u, v)
//! ([`Texture::eval_1_grad`], for bump maps). A material holds the textures of its parameters
//! and asks them at each hit (`materials::composite`).
//!
//! | kind | file | scene names |
//! | --- | --- | --- |
//! | constant | here | a plain value |
//! | image | [`bitmap`] | `bitmap` (PNG, JPEG, EXR, Radiance HDR) |
//! | two-colour checkerboard | [`checkerboard`] | `checkerboard` |
//! | a mesh's vertex or face colours | [`mesh_attribute`] | `mesh_attribute` |
//!
//! Each kind reads its parameters through [`crate::params`], so both scene formats take the
//! same ones; an image used by several textures is read once ([`TextureCache`]).

pub mod bitmap;
pub mod checkerboard;
pub mod mesh_attribute;

pub use bitmap::{Bitmap, FilterType, TextureCache, WrapMode};
pub use checkerboard::Checkerboard;
pub use mesh_attribute::MeshAttribute;

use crate::params::{Params, SceneError};
use crate::shapes::{PrimitiveId, Shapes, SurfaceHit, TriangleMesh};
use glam::{Mat4, Vec2, Vec3};

/// Where a texture is looked up: the hit's texture coordinates, and for a mesh's attributes
/// the triangle hit and the point on it.
#[derive(Clone, Copy, Debug)]
pub struct TexturePoint<'a> {
    pub uv: Vec2,
    /// The mesh and the index of its triangle, if a mesh was hit.
    pub triangle: Option<(&'a TriangleMesh, u32)>,
    pub point: Vec3,
}

impl<'a> TexturePoint<'a> {
    /// A point known by its texture coordinates only (not on a mesh).
    pub fn uv(uv: Vec2) -> TexturePoint<'static> {
        TexturePoint {
            uv,
            triangle: None,
            point: Vec3::ZERO,
        }
    }

    /// The point of `hit`, on the geometry of `shapes` (on an instance's mesh, the point in
    /// the group's own space).
    #[inline]
    pub fn of_hit(hit: &SurfaceHit, shapes: &'a Shapes) -> Self {
        let (triangle, point) = match hit.prim {
            PrimitiveId::Triangle { mesh, index } => {
                (Some((&shapes.meshes[mesh as usize], index)), hit.point)
            }
            PrimitiveId::Shape(_) => (None, hit.point),
            PrimitiveId::Instanced { instance, prim } => {
                let instance = &shapes.instances[instance as usize];
                let group = &shapes.groups[instance.group as usize];
                match group.decode(prim) {
                    PrimitiveId::Triangle { mesh, index } => (
                        Some((&group.shapes.meshes[mesh as usize], index)),
                        instance.to_object.transform_point3(hit.point),
                    ),
                    _ => (None, hit.point),
                }
            }
        };
        TexturePoint {
            uv: hit.uv,
            triangle,
            point,
        }
    }
}

/// A texture: one variant per kind.
#[derive(Clone, Debug, PartialEq)]
pub enum Texture {
    Constant(Vec3),
    Bitmap(Bitmap),
    Checkerboard(Checkerboard),
    MeshAttribute(MeshAttribute),
}

/// Luminance weights of linear sRGB (ITU-R BT.709), as Mitsuba's `luminance`.
#[inline]
fn luminance(c: Vec3) -> f32 {
    c.dot(Vec3::new(0.2126, 0.7152, 0.0722))
}

/// A texture's `to_uv` transform: Mitsuba applies the 2D affine part of the 4x4 matrix (its
/// first two rows and columns and the translation column) to (u, v).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct UvTransform {
    pub rows: [[f32; 3]; 2],
}

impl UvTransform {
    pub const IDENTITY: UvTransform = UvTransform {
        rows: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]],
    };

    /// The 2D part of a 4x4 transform.
    pub fn from_mat4(m: Mat4) -> Self {
        let r = |i: usize| [m.col(0)[i], m.col(1)[i], m.col(3)[i]];
        UvTransform { rows: [r(0), r(1)] }
    }

    /// The `to_uv` parameter, identity if not given; its numbers must be finite, in either
    /// format (a TOML `to_uv = [nan, 1]` was taken, and every lookup was NaN).
    pub fn from_params(p: &mut Params) -> Result<Self, SceneError> {
        let loc = p.loc_of(&["to_uv"]);
        let t = p
            .transform(&["to_uv"])?
            .map_or(UvTransform::IDENTITY, UvTransform::from_mat4);
        if let (Some(loc), false) = (loc, t.rows.iter().flatten().all(|x| x.is_finite())) {
            return Err(p.error(
                &loc,
                format!("to_uv must be finite, not the rows {:?}", t.rows),
            ));
        }
        Ok(t)
    }

    #[inline]
    pub fn apply(&self, uv: Vec2) -> Vec2 {
        let [a, b] = self.rows;
        Vec2::new(
            a[0] * uv.x + a[1] * uv.y + a[2],
            b[0] * uv.x + b[1] * uv.y + b[2],
        )
    }

    /// The derivative of the result with respect to (u, v): (d/du, d/dv) of each coordinate.
    #[inline]
    pub fn jacobian(&self) -> [[f32; 2]; 2] {
        let [a, b] = self.rows;
        [[a[0], a[1]], [b[0], b[1]]]
    }
}

impl Texture {
    /// The names of the kinds, as both scene formats write them.
    pub const KINDS: &'static [&'static str] = &["bitmap", "checkerboard", "mesh_attribute"];

    /// The texture of the kind `p` names, built from its parameters; images are read through
    /// `cache`.
    pub fn from_params(p: &mut Params, cache: &mut TextureCache) -> Result<Texture, SceneError> {
        Ok(match p.kind.as_str() {
            "bitmap" => Texture::Bitmap(Bitmap::from_params(p, cache)?),
            "checkerboard" => Texture::Checkerboard(Checkerboard::from_params(p)?),
            "mesh_attribute" => Texture::MeshAttribute(MeshAttribute::from_params(p)?),
            _ => return Err(p.unknown_kind(Self::KINDS)),
        })
    }

    /// The colour at `at`.
    #[inline]
    pub fn eval(&self, at: &TexturePoint) -> Vec3 {
        match self {
            Texture::Constant(c) => *c,
            Texture::Bitmap(t) => t.eval(at.uv),
            Texture::Checkerboard(t) => t.eval(at.uv),
            Texture::MeshAttribute(t) => at
                .triangle
                .map_or(Vec3::ZERO, |(mesh, i)| t.eval(mesh, i, at.point)),
        }
    }

    /// The value as one number: a one-channel image's own, else the luminance (of a mesh
    /// attribute too, where Mitsuba accepts one-channel attributes only).
    #[inline]
    pub fn eval_1(&self, at: &TexturePoint) -> f32 {
        match self {
            Texture::Constant(c) => luminance(*c),
            Texture::Bitmap(t) => t.eval_1(at.uv),
            Texture::Checkerboard(t) => luminance(t.eval_1(at.uv)),
            Texture::MeshAttribute(_) => luminance(self.eval(at)),
        }
    }

    /// The gradient of [`Texture::eval_1`] with respect to (u, v) (zero for constants, for
    /// the checkerboard's flat squares and for mesh attributes, which vary over the
    /// triangle rather than in (u, v)).
    #[inline]
    pub fn eval_1_grad(&self, at: &TexturePoint) -> Vec2 {
        match self {
            Texture::Bitmap(t) => t.eval_1_grad(at.uv),
            Texture::Constant(_) | Texture::Checkerboard(_) | Texture::MeshAttribute(_) => {
                Vec2::ZERO
            }
        }
    }

    /// The mesh attribute the texture reads, if it is one (for [`crate::scene::Scene`] to
    /// check that the meshes of its material have it).
    pub fn mesh_attribute(&self) -> Option<&MeshAttribute> {
        match self {
            Texture::MeshAttribute(t) => Some(t),
            _ => None,
        }
    }

    /// Whether the value is the same everywhere.
    pub fn is_constant(&self) -> bool {
        matches!(self, Texture::Constant(_))
    }
}
