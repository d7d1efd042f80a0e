//! Acceleration: finding the closest hit of a ray among all the shapes of a scene.
//!
//! * [`linear`] tests every primitive: the readable reference, and the ground truth that the
//!   faster structure is tested against.
//! * [`bvh`] is a wide bounding volume hierarchy over the triangles and spheres (built by
//!   [`bvh_build`], traversed by [`bvh_traverse`]), with the watertight triangle test of
//!   [`watertight`]. Infinite planes have no bounds, and disks are rare: both are tested
//!   beside it (`Shapes::intersect_unbounded`).

pub mod bvh;
pub mod bvh_build;
pub mod bvh_stats;
pub mod bvh_traverse;
pub mod linear;
pub mod memory;
pub mod watertight;

use crate::geometry::{PrimitiveHit, Ray, Shapes};
use bvh::Bvh;

/// The structure a scene's rays are traced through.
#[derive(Clone, Debug, Default)]
pub enum Accel {
    /// Every primitive, one after the other.
    #[default]
    Linear,
    /// The BVH over triangles and spheres; planes and disks are tested one after the other.
    Bvh(Box<Bvh>),
}

impl Accel {
    /// Builds the BVH for `shapes` (in parallel on the current rayon pool).
    pub fn build(shapes: &Shapes) -> Self {
        Accel::Bvh(Box::new(Bvh::build(shapes)))
    }

    /// The brute-force reference.
    pub fn build_linear(_shapes: &Shapes) -> Self {
        Accel::Linear
    }

    /// The closest hit in the ray's interval (t_min, t_max].
    #[inline]
    pub fn intersect(&self, shapes: &Shapes, ray: &Ray) -> Option<PrimitiveHit> {
        match self {
            Accel::Linear => linear::intersect(shapes, ray),
            Accel::Bvh(bvh) if shapes.planes.is_empty() && shapes.disks.is_empty() => {
                bvh.intersect(shapes, ray)
            }
            Accel::Bvh(bvh) => {
                let mut ray = *ray;
                let best = shapes.intersect_unbounded(&mut ray);
                bvh.intersect(shapes, &ray).or(best)
            }
        }
    }

    /// Whether anything lies in the ray's interval (shadow rays).
    #[inline]
    pub fn occluded(&self, shapes: &Shapes, ray: &Ray) -> bool {
        match self {
            Accel::Linear => linear::occluded(shapes, ray),
            Accel::Bvh(bvh) => shapes.occluded_unbounded(ray) || bvh.occluded(shapes, ray),
        }
    }
}
