//! Acceleration: finding the closest hit of a ray among all the shapes of a scene.
//!
//! [`linear`] tests every primitive: the readable reference, and the ground truth that faster
//! structures are tested against.

pub mod linear;

use crate::geometry::{PrimitiveHit, Ray, Shapes};

/// The structure a scene's rays are traced through.
#[derive(Clone, Debug, Default)]
pub enum Accel {
    /// Every primitive, one after the other.
    #[default]
    Linear,
}

impl Accel {
    /// Builds the structure for `shapes`.
    pub fn build(_shapes: &Shapes) -> Self {
        Accel::Linear
    }

    /// The closest hit in the ray's interval.
    #[inline]
    pub fn intersect(&self, shapes: &Shapes, ray: &Ray) -> Option<PrimitiveHit> {
        match self {
            Accel::Linear => linear::intersect(shapes, ray),
        }
    }

    /// Whether anything lies in the ray's interval (shadow rays).
    #[inline]
    pub fn occluded(&self, shapes: &Shapes, ray: &Ray) -> bool {
        match self {
            Accel::Linear => linear::occluded(shapes, ray),
        }
    }
}
