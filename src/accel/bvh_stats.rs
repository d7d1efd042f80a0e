//! Statistics of a built tree in the terms Embree prints with `verbose=2` (its
//! `BVHNStatistics`), so that the two trees can be compared directly: the number of inner
//! nodes and how full they are, the leaves and their sizes in blocks, and the tree's SAH cost.
//!
//! SAH cost as Embree normalises it: every inner node costs its box's surface area relative
//! to the root's (one traversal step), every leaf its relative area times its number of
//! blocks (one block test each). It is the expected number of node visits plus block tests
//! of a ray that crosses the root's box, under the surface-area heuristic's assumptions.

use super::bvh::{leaf_parts, node_index, Bvh, NodeRef, EMPTY, LEAF_BIT, WIDTH};
use crate::geometry::Aabb;
use glam::Vec3;

/// What [`Bvh::statistics`] reports.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct TreeStats {
    pub inner_nodes: usize,
    /// Used child slots over all slots of the inner nodes (Embree's "filled").
    pub inner_fill: f64,
    pub leaves: usize,
    /// Leaves with 1, 2, and 3 or more blocks (a leaf of triangles and spheres may have up to
    /// six).
    pub leaf_blocks: [usize; 3],
    /// Primitives over the lanes of all leaf blocks.
    pub leaf_fill: f64,
    /// SAH cost of the inner nodes and of the leaves (see the module's header).
    pub sah_nodes: f64,
    pub sah_leaves: f64,
}

impl TreeStats {
    pub fn sah(&self) -> f64 {
        self.sah_nodes + self.sah_leaves
    }
}

impl std::fmt::Display for TreeStats {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let share = |n: usize| 100.0 * n as f64 / self.leaves.max(1) as f64;
        write!(
            f,
            "SAH {:.3} (nodes {:.3}, leaves {:.3}), {} inner nodes {:.1}% filled, {} leaves \
             {:.1}% filled, of 1/2/3+ blocks {:.1}/{:.1}/{:.1}%",
            self.sah(),
            self.sah_nodes,
            self.sah_leaves,
            self.inner_nodes,
            100.0 * self.inner_fill,
            self.leaves,
            100.0 * self.leaf_fill,
            share(self.leaf_blocks[0]),
            share(self.leaf_blocks[1]),
            share(self.leaf_blocks[2]),
        )
    }
}

/// Half the surface area, in f64 (`Aabb::area` is f32; these sum over many nodes).
fn area(b: &Aabb) -> f64 {
    let e = (b.max - b.min).max(Vec3::ZERO).as_dvec3();
    e.x * e.y + e.y * e.z + e.z * e.x
}

impl Bvh {
    /// The tree's statistics (see [`TreeStats`]); all zero for an empty tree.
    pub fn statistics(&self) -> TreeStats {
        let mut s = TreeStats::default();
        if self.root == EMPTY {
            return s;
        }
        let root_box = self.node_box(self.root);
        let root_area = area(&root_box);
        let rel = |b: &Aabb| {
            if root_area > 0.0 {
                area(b) / root_area
            } else {
                1.0
            }
        };
        let mut used_slots = 0usize;
        let mut prims = 0usize;
        let mut lanes = 0usize;
        let mut stack: Vec<(NodeRef, Aabb)> = vec![(self.root, root_box)];
        while let Some((r, b)) = stack.pop() {
            if r & LEAF_BIT != 0 {
                let (first, nt, ns) = leaf_parts(r);
                let blocks = nt + ns;
                s.leaves += 1;
                s.leaf_blocks[blocks.clamp(1, 3) - 1] += 1;
                s.sah_leaves += rel(&b) * blocks as f64;
                lanes += blocks * super::bvh::LANES;
                prims += self.blocks[first..first + blocks]
                    .iter()
                    .flat_map(|bl| bl.ids)
                    .filter(|&id| id != super::bvh::INVALID)
                    .count();
                continue;
            }
            s.inner_nodes += 1;
            s.sah_nodes += rel(&b);
            let node = &self.nodes[node_index(r)];
            for (i, &c) in node.child.iter().enumerate() {
                if c == EMPTY {
                    continue;
                }
                used_slots += 1;
                stack.push((c, node.child_box(i)));
            }
        }
        s.inner_fill = used_slots as f64 / (s.inner_nodes * WIDTH).max(1) as f64;
        s.leaf_fill = prims as f64 / lanes.max(1) as f64;
        s
    }

    /// The box of the inner node `r`: the union of its children's. For a leaf root, whose SAH
    /// cost is its blocks whatever its box, the empty box (every leaf is then weighed 1).
    fn node_box(&self, r: NodeRef) -> Aabb {
        if r & LEAF_BIT != 0 {
            return Aabb::EMPTY;
        }
        let node = &self.nodes[node_index(r)];
        (0..WIDTH)
            .filter(|&i| node.child[i] != EMPTY)
            .fold(Aabb::EMPTY, |b, i| b.union(node.child_box(i)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::shapes::{Shapes, TriangleMesh};

    /// Triangles as a mesh of unshared vertices, each given by its corners' (x, y) at z = 0.
    fn flat_mesh(tris: &[[(f32, f32); 3]]) -> Shapes {
        let positions: Vec<Vec3> = tris
            .iter()
            .flatten()
            .map(|&(x, y)| Vec3::new(x, y, 0.0))
            .collect();
        Shapes {
            meshes: vec![TriangleMesh::soup(positions, 0)],
            ..Shapes::default()
        }
    }

    /// Four triangles covering the unit square shifted by `dx` along x.
    fn square(dx: f32) -> Vec<[(f32, f32); 3]> {
        let lower = [(dx, 0.0), (dx + 1.0, 0.0), (dx, 1.0)];
        let upper = [(dx + 1.0, 1.0), (dx, 1.0), (dx + 1.0, 0.0)];
        vec![lower, upper, lower, upper]
    }

    #[test]
    fn a_lone_leaf_costs_one_block_test() {
        let s = Bvh::build(&flat_mesh(&square(0.0)[..1])).statistics();
        assert_eq!((s.inner_nodes, s.leaves, s.leaf_blocks), (0, 1, [1, 0, 0]));
        assert_eq!((s.sah_nodes, s.sah_leaves, s.leaf_fill), (0.0, 1.0, 0.25));
    }

    /// Two unit squares of four triangles, 9 apart: a root (relative area 1) with two full
    /// one-block leaves of half area 1 each in a root box of half area 10 x 1 = 10, so
    /// SAH = 1 + 2 (1 / 10).
    #[test]
    fn two_far_squares_are_a_root_and_two_leaves() {
        let mut tris = square(0.0);
        tris.extend(square(9.0));
        let s = Bvh::build(&flat_mesh(&tris)).statistics();
        assert_eq!((s.inner_nodes, s.leaves, s.leaf_blocks), (1, 2, [2, 0, 0]));
        assert_eq!((s.inner_fill, s.leaf_fill), (2.0 / 8.0, 1.0));
        assert_eq!(s.sah_nodes, 1.0);
        assert!((s.sah_leaves - 0.2).abs() < 1e-12, "{}", s.sah_leaves);
    }

    /// One triangle and nine spheres at one place: a lone leaf of one triangle block and three
    /// sphere blocks, ten primitives in sixteen lanes (more blocks than a leaf of triangles
    /// alone can have).
    #[test]
    fn a_mixed_leaf_counts_all_its_blocks() {
        use crate::shapes::Sphere;
        let mut shapes = flat_mesh(&square(0.0)[..1]);
        for _ in 0..9 {
            shapes.push(Sphere::new(Vec3::new(0.3, 0.3, 0.0), 0.2), 0);
        }
        let s = Bvh::build(&shapes).statistics();
        assert_eq!((s.inner_nodes, s.leaves, s.leaf_blocks), (0, 1, [0, 0, 1]));
        assert_eq!((s.sah_leaves, s.leaf_fill), (4.0, 10.0 / 16.0));
    }

    #[test]
    fn an_empty_tree_has_no_statistics() {
        assert_eq!(
            Bvh::build(&Shapes::default()).statistics(),
            TreeStats::default()
        );
    }
}
