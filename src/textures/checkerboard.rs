//! Mitsuba's `checkerboard`: two colours in alternating squares of the unit square of
//! (u, v) (after `to_uv`), `color0` (default 0.4) where the fractional parts of u and v are
//! both above or both below one half, `color1` (default 0.2) elsewhere (Mitsuba 3.9.1
//! `src/textures/checkerboard.cpp`).

use super::UvTransform;
use crate::params::{Params, SceneError};
use glam::{Vec2, Vec3};

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Checkerboard {
    pub color0: Vec3,
    pub color1: Vec3,
    pub to_uv: UvTransform,
}

impl Checkerboard {
    pub fn from_params(p: &mut Params) -> Result<Self, SceneError> {
        Ok(Checkerboard {
            color0: p.color_or(&["color0"], Vec3::splat(0.4))?,
            color1: p.color_or(&["color1"], Vec3::splat(0.2))?,
            to_uv: UvTransform::from_params(p)?,
        })
    }

    /// Whether (u, v) is in a `color0` square.
    #[inline]
    fn in_color0(&self, uv: Vec2) -> bool {
        let uv = self.to_uv.apply(uv);
        let upper = (uv - uv.floor()).cmpgt(Vec2::splat(0.5));
        upper.x == upper.y
    }

    #[inline]
    pub fn eval(&self, uv: Vec2) -> Vec3 {
        if self.in_color0(uv) {
            self.color0
        } else {
            self.color1
        }
    }

    /// The value as one number. Mitsuba 3.9.1's `eval_1` gives the other square's colour
    /// than its `eval` (measured: with to_uv scale 5, at (u, v) = (0.05, 0.05) `eval` is
    /// color0 = 0.4 and `eval_1` is color1 = 0.2, and the reverse at (0.15, 0.05)); a
    /// checkerboard read as a number (a blend's weight, an opacity) follows Mitsuba.
    #[inline]
    pub fn eval_1(&self, uv: Vec2) -> Vec3 {
        if self.in_color0(uv) {
            self.color1
        } else {
            self.color0
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn squares_alternate() {
        let c = Checkerboard {
            color0: Vec3::ONE,
            color1: Vec3::ZERO,
            to_uv: UvTransform::IDENTITY,
        };
        assert_eq!(c.eval(Vec2::new(0.25, 0.25)), Vec3::ONE);
        assert_eq!(c.eval(Vec2::new(0.75, 0.75)), Vec3::ONE);
        assert_eq!(c.eval(Vec2::new(0.75, 0.25)), Vec3::ZERO);
        assert_eq!(c.eval(Vec2::new(-0.25, 0.25)), Vec3::ZERO);
        let scaled = Checkerboard {
            to_uv: UvTransform {
                rows: [[5.0, 0.0, 0.0], [0.0, 5.0, 0.0]],
            },
            ..c
        };
        // u = 0.15 is 0.75 of a square after scaling by 5
        assert_eq!(scaled.eval(Vec2::new(0.15, 0.05)), Vec3::ZERO);
        // as a number, the other colour (Mitsuba's eval_1)
        assert_eq!(scaled.eval_1(Vec2::new(0.15, 0.05)), Vec3::ONE);
        assert_eq!(scaled.eval_1(Vec2::new(0.05, 0.05)), Vec3::ZERO);
    }
}
