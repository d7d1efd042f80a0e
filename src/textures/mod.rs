//! Textures: values that vary over a surface, looked up by its texture coordinates (u, v).
//!
//! [`Texture`] declares once what every kind answers: its colour at (u, v) ([`Texture::eval`]),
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
//!
//! Each kind reads its parameters through [`crate::params`], so both scene formats take the
//! same ones; an image used by several textures is read once ([`TextureCache`]).

pub mod bitmap;
pub mod checkerboard;

pub use bitmap::{Bitmap, FilterType, TextureCache, WrapMode};
pub use checkerboard::Checkerboard;

use crate::params::{Params, SceneError};
use glam::{Mat4, Vec2, Vec3};

/// A texture: one variant per kind.
#[derive(Clone, Debug, PartialEq)]
pub enum Texture {
    Constant(Vec3),
    Bitmap(Bitmap),
    Checkerboard(Checkerboard),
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

    /// The `to_uv` parameter, identity if not given.
    pub fn from_params(p: &mut Params) -> Result<Self, SceneError> {
        Ok(p.transform(&["to_uv"])?
            .map_or(UvTransform::IDENTITY, UvTransform::from_mat4))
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
    pub const KINDS: &'static [&'static str] = &["bitmap", "checkerboard"];

    /// The texture of the kind `p` names, built from its parameters; images are read through
    /// `cache`.
    pub fn from_params(p: &mut Params, cache: &mut TextureCache) -> Result<Texture, SceneError> {
        Ok(match p.kind.as_str() {
            "bitmap" => Texture::Bitmap(Bitmap::from_params(p, cache)?),
            "checkerboard" => Texture::Checkerboard(Checkerboard::from_params(p)?),
            _ => return Err(p.unknown_kind(Self::KINDS)),
        })
    }

    /// The colour at texture coordinates `uv`.
    #[inline]
    pub fn eval(&self, uv: Vec2) -> Vec3 {
        match self {
            Texture::Constant(c) => *c,
            Texture::Bitmap(t) => t.eval(uv),
            Texture::Checkerboard(t) => t.eval(uv),
        }
    }

    /// The value as one number: a one-channel image's own, else the luminance.
    #[inline]
    pub fn eval_1(&self, uv: Vec2) -> f32 {
        match self {
            Texture::Constant(c) => luminance(*c),
            Texture::Bitmap(t) => t.eval_1(uv),
            Texture::Checkerboard(t) => luminance(t.eval_1(uv)),
        }
    }

    /// The gradient of [`Texture::eval_1`] with respect to (u, v) (zero for constants and for
    /// the checkerboard's flat squares).
    #[inline]
    pub fn eval_1_grad(&self, uv: Vec2) -> Vec2 {
        match self {
            Texture::Bitmap(t) => t.eval_1_grad(uv),
            Texture::Constant(_) | Texture::Checkerboard(_) => Vec2::ZERO,
        }
    }

    /// Whether the value is the same everywhere.
    pub fn is_constant(&self) -> bool {
        matches!(self, Texture::Constant(_))
    }
}
