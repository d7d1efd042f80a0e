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

    #[inline]
    pub fn eval(&self, uv: Vec2) -> Vec3 {
        let uv = self.to_uv.apply(uv);
        let upper = (uv - uv.floor()).cmpgt(Vec2::splat(0.5));
        if upper.x == upper.y {
            self.color0
        } else {
            self.color1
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
    }
}
