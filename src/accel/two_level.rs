//! The two-level structure of scenes with instances (`shapes::instance`): the scene's own
//! shapes in their BVH as in any scene, each shape group's shapes in a BVH of their own
//! (built once, in the group's space), and a top-level tree whose leaves are the instances,
//! bounded by their group's box placed in the world. At an instance leaf the ray is carried
//! into the group's space (`Instance::ray_to_object`) and traced through the group's tree.
//!
//! Only scenes with instances are traced through it (`Accel::TwoLevel`): the others keep
//! their one tree and its hot path unchanged.
//!
//! The top-level tree is binary, split at the median of the instances' centres along the
//! widest axis: instances are few next to triangles (a thousand here and there), and a query
//! spends its time in the groups' trees.

use super::{lanes, lanes_where, Accel, PACKET};
use crate::geometry::{Aabb, Ray};
use crate::shapes::{PrimitiveHit, PrimitiveId, Shapes};
use glam::Vec3;

/// Instances in a leaf of the top-level tree, at most.
const LEAF_SIZE: usize = 2;
/// Deepest top-level tree the traversal's stack holds (a median split of 2^40 instances).
const STACK: usize = 64;

/// A node of the top-level tree: its box, and either its instances (`count` > 0, from
/// `first` in `TwoLevel::order`) or its two children (`count` = 0: the left child follows
/// the node, the right is `first`).
#[derive(Clone, Copy, Debug)]
struct TopNode {
    bounds: Aabb,
    first: u32,
    count: u32,
}

/// The scene's tree, the groups' trees and the top-level tree over the instances.
#[derive(Clone, Debug)]
pub struct TwoLevel {
    /// The scene's shapes outside groups.
    pub scene: Accel,
    /// One structure per group of `Shapes::groups`, over the group's shapes.
    pub groups: Vec<Accel>,
    nodes: Vec<TopNode>,
    /// Instance indices in the order of the leaves.
    order: Vec<u32>,
}

impl TwoLevel {
    /// Builds the structures of `shapes` (the groups' trees in parallel on the current rayon
    /// pool, as `Bvh::build` builds).
    pub fn build(shapes: &Shapes) -> Self {
        let scene = Accel::build_one_level(shapes);
        let groups: Vec<Accel> = shapes
            .groups
            .iter()
            .map(|g| Accel::build_one_level(&g.shapes))
            .collect();
        let mut items: Vec<(u32, Aabb)> = shapes
            .instances
            .iter()
            .enumerate()
            .map(|(i, inst)| {
                let b = inst.world_bounds(&shapes.groups[inst.group as usize].bounds);
                (i as u32, b)
            })
            .filter(|(_, b)| !b.is_empty())
            .collect();
        let mut nodes = Vec::with_capacity(2 * items.len() / LEAF_SIZE + 1);
        if !items.is_empty() {
            build_node(&mut items, 0, &mut nodes);
        }
        TwoLevel {
            scene,
            groups,
            nodes,
            order: items.iter().map(|&(i, _)| i).collect(),
        }
    }

    /// Bytes of the structures: the scene's and each group's tree once, the top-level tree
    /// and the instances themselves.
    pub fn bytes(&self, shapes: &Shapes) -> usize {
        self.scene.bytes(shapes)
            + self
                .groups
                .iter()
                .zip(&shapes.groups)
                .map(|(a, g)| a.bytes(&g.shapes))
                .sum::<usize>()
            + self.nodes.len() * std::mem::size_of::<TopNode>()
            + self.order.len() * 4
            + shapes.instances.len() * std::mem::size_of::<crate::shapes::Instance>()
    }

    /// The closest hit in the ray's interval: the scene's own shapes, then the instances
    /// nearer than that.
    ///
    /// Never inlined, nor are the other queries: `Accel`'s queries, inlined into the
    /// integrators, keep only a call for this variant, and the code of scenes without
    /// instances stays as it was.
    #[inline(never)]
    pub fn intersect(&self, shapes: &Shapes, ray: &Ray) -> Option<PrimitiveHit> {
        let mut ray = *ray;
        let best = self.scene.intersect(shapes, &ray);
        if let Some(h) = best {
            ray.t_max = h.t;
        }
        self.intersect_instances(shapes, &mut ray).or(best)
    }

    /// Whether anything lies in the ray's interval.
    #[inline(never)]
    pub fn occluded(&self, shapes: &Shapes, ray: &Ray) -> bool {
        self.scene.occluded(shapes, ray) || self.occluded_instances(shapes, ray)
    }

    /// [`TwoLevel::intersect`] for the rays of `rays` in `active`: the scene's tree as a
    /// packet, the instances one ray at a time.
    #[inline(never)]
    pub fn intersect8(
        &self,
        shapes: &Shapes,
        rays: &[Ray; PACKET],
        active: u32,
    ) -> [Option<PrimitiveHit>; PACKET] {
        let mut hits = self.scene.intersect8(shapes, rays, active);
        for l in lanes(active) {
            let mut ray = rays[l];
            if let Some(h) = hits[l] {
                ray.t_max = h.t;
            }
            if let Some(h) = self.intersect_instances(shapes, &mut ray) {
                hits[l] = Some(h);
            }
        }
        hits
    }

    /// [`TwoLevel::occluded`] for the rays of `rays` in `active`: the mask of those blocked.
    #[inline(never)]
    pub fn occluded8(&self, shapes: &Shapes, rays: &[Ray; PACKET], active: u32) -> u32 {
        let blocked = self.scene.occluded8(shapes, rays, active);
        blocked
            | lanes_where(active & !blocked, |l| {
                self.occluded_instances(shapes, &rays[l])
            })
    }

    /// The closest instance hit in the ray's interval, shortening `ray.t_max` to each found.
    fn intersect_instances(&self, shapes: &Shapes, ray: &mut Ray) -> Option<PrimitiveHit> {
        let mut best = None;
        self.visit(ray, |i, ray| {
            let inst = &shapes.instances[i as usize];
            let g = inst.group as usize;
            let local = inst.ray_to_object(ray);
            if let Some(h) = self.groups[g].intersect(&shapes.groups[g].shapes, &local) {
                ray.t_max = h.t;
                best = Some(PrimitiveHit {
                    prim: PrimitiveId::Instanced {
                        instance: i,
                        prim: shapes.groups[g].encode(h.prim),
                    },
                    ..h
                });
            }
            false
        });
        best
    }

    /// Whether an instance lies in the ray's interval.
    fn occluded_instances(&self, shapes: &Shapes, ray: &Ray) -> bool {
        let mut ray = *ray;
        self.visit(&mut ray, |i, ray| {
            let inst = &shapes.instances[i as usize];
            let g = inst.group as usize;
            let local = inst.ray_to_object(ray);
            self.groups[g].occluded(&shapes.groups[g].shapes, &local)
        })
    }

    /// Calls `leaf` on each instance whose box the ray enters within its interval (which
    /// `leaf` may shorten), nearer children first, until `leaf` answers true; whether it did.
    #[inline]
    fn visit(&self, ray: &mut Ray, mut leaf: impl FnMut(u32, &mut Ray) -> bool) -> bool {
        if self.nodes.is_empty() {
            return false;
        }
        let inv = Vec3::ONE / ray.dir;
        let mut stack = [0u32; STACK];
        let mut top = 1;
        while top > 0 {
            top -= 1;
            let node = &self.nodes[stack[top] as usize];
            if slab(&node.bounds, ray, inv).is_none() {
                continue;
            }
            if node.count > 0 {
                let first = node.first as usize;
                for &i in &self.order[first..first + node.count as usize] {
                    if leaf(i, ray) {
                        return true;
                    }
                }
                continue;
            }
            let left = stack[top] + 1;
            let right = node.first;
            let near_left = match (
                slab(&self.nodes[left as usize].bounds, ray, inv),
                slab(&self.nodes[right as usize].bounds, ray, inv),
            ) {
                (None, None) => continue,
                (Some(_), None) => {
                    stack[top] = left;
                    top += 1;
                    continue;
                }
                (None, Some(_)) => {
                    stack[top] = right;
                    top += 1;
                    continue;
                }
                (Some(a), Some(b)) => a <= b,
            };
            let (near, far) = if near_left {
                (left, right)
            } else {
                (right, left)
            };
            stack[top] = far;
            stack[top + 1] = near;
            top += 2;
        }
        false
    }
}

/// The entry distance of the ray into `b` if it meets it within its interval.
#[inline(always)]
fn slab(b: &Aabb, ray: &Ray, inv: Vec3) -> Option<f32> {
    let t0 = (b.min - ray.origin) * inv;
    let t1 = (b.max - ray.origin) * inv;
    // NaN (0 * inf on a slab's plane) loses to the other bounds in min/max
    let near = t0.min(t1).max_element().max(ray.t_min);
    let far = t0.max(t1).min_element().min(ray.t_max);
    // widened by a few ulps so that the box's round-off never loses a hit on its surface
    (near <= far * (1.0 + 4.0 * f32::EPSILON)).then_some(near)
}

/// Appends the node over `items` (instance, box) and its subtree to `nodes`, reordering
/// `items` into leaf order; `offset` is the index of `items[0]` in the whole list.
fn build_node(items: &mut [(u32, Aabb)], offset: usize, nodes: &mut Vec<TopNode>) {
    let bounds = items.iter().fold(Aabb::EMPTY, |b, (_, x)| b.union(*x));
    let me = nodes.len();
    nodes.push(TopNode {
        bounds,
        first: offset as u32,
        count: items.len() as u32,
    });
    if items.len() <= LEAF_SIZE {
        return;
    }
    let centres = items
        .iter()
        .fold(Aabb::EMPTY, |b, (_, x)| b.grow(x.centroid()));
    let e = centres.max - centres.min;
    let axis = if e.x >= e.y && e.x >= e.z {
        0
    } else if e.y >= e.z {
        1
    } else {
        2
    };
    let mid = items.len() / 2;
    items.select_nth_unstable_by(mid, |a, b| {
        a.1.centroid()[axis].total_cmp(&b.1.centroid()[axis])
    });
    let (left, right) = items.split_at_mut(mid);
    build_node(left, offset, nodes);
    let right_index = nodes.len();
    build_node(right, offset + mid, nodes);
    nodes[me].count = 0;
    nodes[me].first = right_index as u32;
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::accel::test_inputs::point;
    use crate::shapes::{Instance, ShapeGroup, Sphere, TriangleMesh};
    use glam::Mat4;

    /// The two-level structure answers as the brute-force reference (which tests every
    /// instance) for single rays and packets, over random instances of a group of triangles
    /// and a sphere beside scene shapes of its own.
    #[test]
    fn two_level_queries_equal_brute_force() {
        let mut s = 0x1a57_a9ce_u64;
        let mut positions = Vec::new();
        for _ in 0..40 {
            let a = point(&mut s) * 0.3;
            positions.extend([a, a + point(&mut s) * 0.1, a + point(&mut s) * 0.1]);
        }
        let mut group = Shapes {
            meshes: vec![TriangleMesh::soup(positions, 1)],
            ..Shapes::default()
        };
        group.push(Sphere::new(Vec3::new(0.1, 0.0, 0.0), 0.05), 2);
        let mut shapes = Shapes::default();
        shapes.push(Sphere::new(Vec3::new(0.0, 0.0, 0.0), 0.2), 0);
        shapes
            .groups
            .push(ShapeGroup::new("g".into(), group).unwrap());
        for _ in 0..60 {
            let m = Mat4::from_translation(point(&mut s) * 1.5)
                * Mat4::from_axis_angle(point(&mut s).normalize(), point(&mut s).x * 3.0)
                * Mat4::from_scale(Vec3::splat(0.5 + point(&mut s).x.abs()));
            shapes.instances.push(Instance::new(0, &m).unwrap());
        }
        let fast = Accel::build(&shapes);
        assert!(matches!(fast, Accel::TwoLevel(_)));
        let slow = Accel::build_linear(&shapes);
        let mut hits = 0;
        for _ in 0..2000 {
            let rays: [Ray; PACKET] =
                std::array::from_fn(|_| Ray::new(point(&mut s) * 2.0, point(&mut s)));
            let got8 = fast.intersect8(&shapes, &rays, 0xff);
            let blocked8 = fast.occluded8(&shapes, &rays, 0xff);
            for (l, ray) in rays.iter().enumerate() {
                let want = slow.intersect(&shapes, ray);
                let got = fast.intersect(&shapes, ray);
                assert_eq!(got.map(|h| h.prim), want.map(|h| h.prim));
                if let (Some(g), Some(w)) = (got, want) {
                    assert!((g.t - w.t).abs() <= 1e-5 * (1.0 + w.t), "{} {}", g.t, w.t);
                    hits += matches!(g.prim, PrimitiveId::Instanced { .. }) as usize;
                }
                assert_eq!(got8[l].map(|h| h.prim), got.map(|h| h.prim));
                assert_eq!(fast.occluded(&shapes, ray), want.is_some());
                assert_eq!(blocked8 & (1 << l) != 0, want.is_some());
            }
        }
        assert!(hits > 1000, "{hits} instance hits");
    }
}
