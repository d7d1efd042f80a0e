//! Acceleration: finding the closest hit of a ray among all the shapes of a scene.
//!
//! * [`linear`] tests every primitive: the readable reference, and the ground truth that the
//!   faster structure is tested against.
//! * [`bvh`] is a wide bounding volume hierarchy over the triangles and spheres (built by
//!   `bvh_build`, traversed by `bvh_traverse`), with the watertight triangle test of
//!   [`watertight`]. The other analytic shapes (infinite planes have no bounds, disks are
//!   rare) are tested beside it (`Shapes::intersect_listed`). `bvh_packet` traverses it with
//!   eight rays at once, for rays that travel together (a pixel's samples).
//! * [`two_level`] is for scenes with instances (`shapes::instance`): the scene's tree, one
//!   tree per shape group, and a top-level tree over the instances, whose rays are carried
//!   into their group's space. Scenes without instances never use it.
//! * [`recording`] answers through another structure and writes every query down, so that
//!   a render's rays can be traced again alone (`snell bench render --floor`).

pub mod bvh;
pub(crate) mod bvh_build;
pub(crate) mod bvh_packet;
pub(crate) mod bvh_stats;
pub(crate) mod bvh_traverse;
pub mod linear;
pub(crate) mod memory;
pub mod recording;
pub mod two_level;
pub mod watertight;

use crate::geometry::Ray;
use crate::shapes::{PrimitiveHit, Shapes};
use bvh::Bvh;
pub use bvh_build::MAX_DEPTH;
pub use bvh_packet::{lanes, PACKET};
pub use bvh_stats::TreeStats;
use recording::Recording;
use std::sync::Arc;
use two_level::TwoLevel;

/// The structure a scene's rays are traced through.
#[derive(Clone, Debug, Default)]
pub enum Accel {
    /// Every primitive, one after the other.
    #[default]
    Linear,
    /// The BVH over triangles and spheres; the other shapes are tested one after the other.
    Bvh(Box<Bvh>),
    /// Another structure whose queries are written down (`recording`): for benchmarks.
    Recording(Arc<Recording>),
    /// The scene's BVH, its shape groups' and a top-level tree over its instances
    /// (`two_level`): only for scenes with instances.
    TwoLevel(Box<TwoLevel>),
}

impl Accel {
    /// Builds the BVH for `shapes` (in parallel on the current rayon pool), within a
    /// two-level structure if they have instances.
    pub fn build(shapes: &Shapes) -> Self {
        if shapes.instances.is_empty() {
            Self::build_one_level(shapes)
        } else {
            Accel::TwoLevel(Box::new(TwoLevel::build(shapes)))
        }
    }

    /// The BVH over the shapes of `shapes` (not its instances).
    pub fn build_one_level(shapes: &Shapes) -> Self {
        Accel::Bvh(Box::new(Bvh::build(shapes)))
    }

    /// Bytes of the structure (the shapes' own vertex and index buffers not included): see
    /// `Bvh::bytes` and `TwoLevel::bytes`.
    pub fn bytes(&self, shapes: &Shapes) -> usize {
        match self {
            Accel::Linear => 0,
            Accel::Bvh(bvh) => bvh.bytes(),
            Accel::Recording(r) => r.inner.bytes(shapes),
            Accel::TwoLevel(t) => t.bytes(shapes),
        }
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
            Accel::Recording(r) => r.intersect(shapes, ray),
            Accel::Bvh(bvh) if bvh.outside.is_empty() => bvh.intersect(shapes, ray),
            Accel::Bvh(bvh) => {
                let mut ray = *ray;
                let best = bvh.outside.intersect(shapes, &mut ray);
                bvh.intersect(shapes, &ray).or(best)
            }
            Accel::TwoLevel(t) => t.intersect(shapes, ray),
        }
    }

    /// Whether anything lies in the ray's interval (shadow rays).
    #[inline]
    pub fn occluded(&self, shapes: &Shapes, ray: &Ray) -> bool {
        match self {
            Accel::Linear => linear::occluded(shapes, ray),
            Accel::Bvh(bvh) => bvh.outside.occluded(shapes, ray) || bvh.occluded(shapes, ray),
            Accel::Recording(r) => r.occluded(shapes, ray),
            Accel::TwoLevel(t) => t.occluded(shapes, ray),
        }
    }

    /// [`Accel::intersect`] for the rays of `rays` whose bit is set in `active` (the others
    /// give `None`), traced as a packet through the BVH.
    #[inline]
    pub fn intersect8(
        &self,
        shapes: &Shapes,
        rays: &[Ray; PACKET],
        active: u32,
    ) -> [Option<PrimitiveHit>; PACKET] {
        /// `f` of the lanes in `active`, `None` for the others.
        fn in_lanes(
            active: u32,
            mut f: impl FnMut(usize) -> Option<PrimitiveHit>,
        ) -> [Option<PrimitiveHit>; PACKET] {
            let mut out = [None; PACKET];
            for l in lanes(active) {
                out[l] = f(l);
            }
            out
        }
        match self {
            Accel::Linear => in_lanes(active, |l| linear::intersect(shapes, &rays[l])),
            Accel::Recording(r) => r.intersect8(shapes, rays, active),
            Accel::Bvh(bvh) => {
                if bvh.outside.is_empty() {
                    return bvh.intersect8(rays, active);
                }
                let mut shortened = *rays;
                let unbounded =
                    in_lanes(active, |l| bvh.outside.intersect(shapes, &mut shortened[l]));
                let tree = bvh.intersect8(&shortened, active);
                std::array::from_fn(|l| tree[l].or(unbounded[l]))
            }
            Accel::TwoLevel(t) => t.intersect8(shapes, rays, active),
        }
    }

    /// [`Accel::occluded`] for the rays of `rays` whose bit is set in `active`: the mask of
    /// those blocked.
    // always: once `Outside::occluded` called its others out of line, LLVM stopped
    // inlining this into the path tracer
    #[inline(always)]
    pub fn occluded8(&self, shapes: &Shapes, rays: &[Ray; PACKET], active: u32) -> u32 {
        let active = active & 0xff;
        let bvh = match self {
            Accel::Recording(r) => return r.occluded8(shapes, rays, active),
            Accel::Linear => return lanes_where(active, |l| linear::occluded(shapes, &rays[l])),
            Accel::Bvh(bvh) => bvh,
            Accel::TwoLevel(t) => return t.occluded8(shapes, rays, active),
        };
        let mut blocked = 0u32;
        if !bvh.outside.is_empty() {
            blocked = lanes_where(active, |l| bvh.outside.occluded(shapes, &rays[l]));
        }
        blocked | bvh.occluded8(rays, active & !blocked)
    }
}

/// The mask of the lanes of `mask` for which `f` holds.
#[inline(always)]
fn lanes_where(mask: u32, mut f: impl FnMut(usize) -> bool) -> u32 {
    lanes(mask).filter(|&l| f(l)).fold(0, |m, l| m | 1 << l)
}

/// Varied inputs for the tests of the acceleration structures, which need no statistics: a
/// small xorshift generator.
#[cfg(test)]
pub(crate) mod test_inputs {
    use glam::Vec3;

    /// The next number in [0, 1) of the stream `state`.
    pub(crate) fn next(state: &mut u64) -> f32 {
        *state ^= *state << 13;
        *state ^= *state >> 7;
        *state ^= *state << 17;
        (*state >> 40) as f32 / (1u64 << 24) as f32
    }

    /// A point of the cube [-1, 1]^3.
    pub(crate) fn point(state: &mut u64) -> Vec3 {
        Vec3::new(next(state), next(state), next(state)) * 2.0 - 1.0
    }
}

#[cfg(test)]
mod tests {
    use super::test_inputs::point;
    use super::*;
    use crate::shapes::{Disk, Plane, PrimitiveId, Sphere, TriangleMesh};
    use glam::{Mat4, Vec3};

    /// The packet queries of both structures answer as the one-ray queries do, lane by lane,
    /// in a scene with what lies outside the tree too (planes and disks): the same
    /// primitive at the same distance, or a tie at the same distance.
    #[test]
    fn packet_queries_equal_one_ray_queries_with_planes_and_disks() {
        let mut s = 0x51ab_1e55_u64;
        let mut positions = Vec::new();
        for _ in 0..300 {
            let a = point(&mut s);
            positions.extend([a, a + point(&mut s) * 0.2, a + point(&mut s) * 0.2]);
        }
        let mut shapes = Shapes {
            meshes: vec![TriangleMesh::soup(positions, 0)],
            ..Shapes::default()
        };
        for _ in 0..5 {
            shapes.push(Sphere::new(point(&mut s), 0.1), 0);
        }
        shapes.push(Plane::new(Vec3::new(0.0, -0.9, 0.0), Vec3::Y), 0);
        let disk = Disk::new(&Mat4::from_translation(Vec3::new(0.2, 0.1, 0.6)), false);
        shapes.push(disk.unwrap(), 0);
        let (mut hits, mut unbounded) = (0, 0);
        for accel in [Accel::build(&shapes), Accel::build_linear(&shapes)] {
            for case in 0..3000 {
                let (o, d) = (point(&mut s) * 1.5, point(&mut s));
                // a pixel's samples (one octant: the packet traversal), or any rays
                let rays: [Ray; PACKET] = std::array::from_fn(|_| {
                    if case % 2 == 0 {
                        Ray::new(o + point(&mut s) * 0.01, d + point(&mut s) * 0.02)
                    } else {
                        Ray::new(point(&mut s) * 1.5, point(&mut s))
                    }
                });
                let active = if case % 5 == 0 { 0b1011_0110 } else { 0xff };
                let got = accel.intersect8(&shapes, &rays, active);
                let blocked = accel.occluded8(&shapes, &rays, active);
                for (l, ray) in rays.iter().enumerate() {
                    if active & (1 << l) == 0 {
                        assert!(got[l].is_none() && blocked & (1 << l) == 0);
                        continue;
                    }
                    let want = accel.intersect(&shapes, ray);
                    assert_eq!(blocked & (1 << l) != 0, accel.occluded(&shapes, ray));
                    match (got[l], want) {
                        (Some(g), Some(w)) => {
                            assert_eq!(g.t, w.t, "case {case} lane {l}");
                            if g.prim == w.prim {
                                assert_eq!((g.u, g.v), (w.u, w.v));
                            }
                            hits += 1;
                            unbounded += matches!(w.prim, PrimitiveId::Shape(i) if i >= 5) as usize;
                        }
                        (g, w) => assert_eq!(g, w, "case {case} lane {l}"),
                    }
                }
            }
        }
        assert!(
            hits > 10_000 && unbounded > 1000,
            "{hits} hits, {unbounded} on planes or disks"
        );
    }
}
