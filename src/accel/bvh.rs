//! The bounding volume hierarchy: a wide tree (`WIDTH` children a node) over the scene's
//! triangles and spheres, built by binned SAH (`bvh_build`) and traversed one ray at a time
//! with all child boxes of a node tested at once (`bvh_traverse`).
//!
//! The layout follows Embree's BVH8 (I. Wald, S. Woop, C. Benthin, G. S. Johnson, M. Ernst,
//! "Embree: A Kernel Framework for Efficient CPU Ray Tracing", ACM TOG 33(4), 2014):
//! * a node keeps its children's boxes as structure of arrays, `bounds[plane][child]`, so the
//!   slab test of all children is a handful of vector instructions;
//! * leaves hold one to three blocks of four triangles with their vertices copied in SoA order
//!   (`Block::v[vertex][axis][lane]`, 160 bytes with the ids), which is what the watertight
//!   test reads, so a leaf test never touches the mesh's index buffer. On the 200k-triangle
//!   dragon nodes and blocks take about 49 bytes a triangle (Embree: 70).
//!
//! Infinite planes have no bounds: `Accel` tests them beside the tree.

use super::bvh_build;
use super::bvh_packet::{self, PACKET};
use super::bvh_traverse;
use crate::geometry::Ray;
use crate::shapes::{Plane, PrimitiveHit, PrimitiveId, Shape, Shapes};

/// Children per node. 8 matches AVX (one 256-bit register per slab plane).
pub const WIDTH: usize = 8;
/// Primitives per block of a leaf (one SSE register per vertex coordinate).
pub const LANES: usize = 4;

/// A child reference: an inner node (see [`node_ref`]), or (top bit set) a leaf.
///
/// Leaf bits: 0..27 first block, 27..29 triangle blocks, 29..31 sphere blocks.
pub type NodeRef = u32;
/// An inner node's reference is its byte offset in `Bvh::nodes` divided by this, so that
/// the traversal finds the node at `nodes + 8 r`, an x86 address with a scaled index that
/// the load computes itself, rather than multiplying an index by the node's 224 bytes: the
/// multiply's three cycles were on the chain of dependent steps from one node to the next
/// (Embree's references are pointers for the same reason). Measured on the dragon: 3-6%
/// more rays a second. Up to 2^31 / 28, 76 million nodes.
pub const NODE_REF_SCALE: usize = 8;
const _: () = assert!(std::mem::size_of::<WideNode>().is_multiple_of(NODE_REF_SCALE));

/// The reference of inner node `index`.
#[inline]
pub fn node_ref(index: usize) -> NodeRef {
    let r = index * (std::mem::size_of::<WideNode>() / NODE_REF_SCALE);
    assert!(r < LEAF_BIT as usize, "too many BVH nodes");
    r as NodeRef
}

/// The index in `Bvh::nodes` of the inner node `r`.
#[inline]
pub fn node_index(r: NodeRef) -> usize {
    debug_assert!(r & LEAF_BIT == 0);
    r as usize / (std::mem::size_of::<WideNode>() / NODE_REF_SCALE)
}
pub const LEAF_BIT: u32 = 1 << 31;
pub const EMPTY: NodeRef = u32::MAX;
pub const FIRST_MASK: u32 = (1 << 27) - 1;
/// Lane id of an unused lane of a block.
pub const INVALID: u32 = u32::MAX;

/// A node: the boxes of its `WIDTH` children and references to them. An unused child slot has
/// an empty box (min = +inf, max = -inf) that no ray enters, and the reference [`EMPTY`].
#[derive(Clone, Copy, Debug)]
#[repr(C, align(32))]
pub struct WideNode {
    /// Planes min x, min y, min z, max x, max y, max z, each for every child.
    pub bounds: [[f32; WIDTH]; 6],
    pub child: [NodeRef; WIDTH],
}

impl WideNode {
    /// The box of child slot `i`.
    pub fn child_box(&self, i: usize) -> crate::geometry::Aabb {
        let b = &self.bounds;
        crate::geometry::Aabb {
            min: glam::Vec3::new(b[0][i], b[1][i], b[2][i]),
            max: glam::Vec3::new(b[3][i], b[4][i], b[5][i]),
        }
    }

    pub const EMPTY: WideNode = WideNode {
        bounds: [
            [f32::INFINITY; WIDTH],
            [f32::INFINITY; WIDTH],
            [f32::INFINITY; WIDTH],
            [f32::NEG_INFINITY; WIDTH],
            [f32::NEG_INFINITY; WIDTH],
            [f32::NEG_INFINITY; WIDTH],
        ],
        child: [EMPTY; WIDTH],
    };
}

/// Four primitives of a leaf in SoA order. Triangles: `v[vertex][axis][lane]` for vertices
/// a, b, c. Spheres: `v[0][axis]` the centres and `v[1][0]` the radii. Unused lanes have NaN
/// coordinates (every comparison fails, so they are never hit) and the id [`INVALID`].
#[derive(Clone, Copy, Debug)]
#[repr(C, align(16))]
pub struct Block {
    pub v: [[[f32; LANES]; 3]; 3],
    /// Primitive ids (see [`Bvh::primitive_id`]).
    pub ids: [u32; LANES],
}

impl Block {
    pub const EMPTY: Block = Block {
        v: [[[f32::NAN; LANES]; 3]; 3],
        ids: [INVALID; LANES],
    };
}

/// A hit inside the tree: distance, barycentrics and the tree's primitive id.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BvhHit {
    pub t: f32,
    pub u: f32,
    pub v: f32,
    pub id: u32,
}

/// The wide BVH over a scene's triangles and spheres. Made only by [`Bvh::build`] (or
/// `Default`, the empty tree), since the traversal trusts its references.
#[derive(Clone, Debug)]
pub struct Bvh {
    /// Crate-private, with `blocks` and `root`: the traversal follows the references of a
    /// tree its builder made without checking them (see `bvh_traverse::node`).
    pub(crate) nodes: Vec<WideNode>,
    pub(crate) blocks: Vec<Block>,
    /// The root: an inner node, a leaf, or [`EMPTY`] for a tree without primitives.
    pub(crate) root: NodeRef,
    /// Primitive ids: triangle `index` of mesh `m` is `tri_offsets[m] + index`; the sphere
    /// `i` of the scene's analytic shapes is `tri_offsets.last() + i`.
    pub tri_offsets: Vec<u32>,
    /// The analytic shapes that are not in the tree (all but the spheres: infinite planes
    /// have no bounds, and disks are rare), tested one after the other beside it.
    pub outside: Outside,
    /// Triangles in the tree (degenerate and non-finite ones are left out: no ray hits them).
    pub triangles: usize,
    /// Triangles left out.
    pub skipped: usize,
    /// The widest instruction set the traversal may use (detected at build time).
    pub(crate) simd: Simd,
}

impl Default for Bvh {
    /// The tree without primitives (a derived default would make the root node 0 of no
    /// nodes).
    fn default() -> Self {
        Bvh {
            nodes: Vec::new(),
            blocks: Vec::new(),
            root: EMPTY,
            tri_offsets: Vec::new(),
            outside: Outside::default(),
            triangles: 0,
            skipped: 0,
            simd: Simd::default(),
        }
    }
}

/// The analytic shapes a BVH leaves outside its tree, each tested in turn: the infinite planes
/// first, kept as planes beside their indices (the lecture's floors: a plain loop over them
/// took 11% of a Whitted render of `scenes/lecture.toml`, and the same loop over the shapes'
/// indices and `Shape`'s dispatch 14%), then the other kinds by their index.
#[derive(Clone, Debug, Default)]
pub struct Outside {
    planes: Vec<(Plane, u32)>,
    others: Vec<u32>,
}

impl Outside {
    /// The analytic shapes of `shapes` that the tree does not hold (those `in_tree` does not
    /// take).
    pub fn new(shapes: &Shapes, in_tree: impl Fn(&Shape) -> bool) -> Self {
        let mut outside = Outside::default();
        for (i, s) in shapes.analytic.iter().enumerate() {
            match s.shape {
                _ if in_tree(&s.shape) => {}
                Shape::Plane(p) => outside.planes.push((p, i as u32)),
                _ => outside.others.push(i as u32),
            }
        }
        outside
    }

    pub fn is_empty(&self) -> bool {
        self.planes.is_empty() && self.others.is_empty()
    }

    fn bytes(&self) -> usize {
        self.planes.len() * std::mem::size_of::<(Plane, u32)>() + self.others.len() * 4
    }

    /// The closest of these shapes along `ray`, shortening `ray.t_max` to each hit found.
    #[inline]
    pub fn intersect(&self, shapes: &Shapes, ray: &mut Ray) -> Option<PrimitiveHit> {
        let mut best = None;
        for &(plane, i) in &self.planes {
            if let Some(t) = plane.intersect(ray) {
                ray.t_max = t;
                best = Some(PrimitiveHit {
                    t,
                    u: 0.0,
                    v: 0.0,
                    prim: PrimitiveId::Shape(i),
                });
            }
        }
        if self.others.is_empty() {
            return best;
        }
        self.intersect_others(shapes, ray).or(best)
    }

    /// Whether any of these shapes lies in the ray's interval.
    #[inline]
    pub fn occluded(&self, shapes: &Shapes, ray: &Ray) -> bool {
        self.planes.iter().any(|(p, _)| p.intersect(ray).is_some())
            || (!self.others.is_empty() && self.occluded_others(shapes, ray))
    }

    /// [`Outside::intersect`] of the shapes other than planes: out of line, and called only
    /// where there are some, so that the loop over the planes stays a leaf (when the
    /// cylinder's test, which is not inlined, was called from it, the lecture's floors paid
    /// for saving and restoring registers on every shadow ray: 1.5% of the instructions of a
    /// Whitted render of `scenes/lecture.toml`; cachegrind).
    #[inline(never)]
    fn intersect_others(&self, shapes: &Shapes, ray: &mut Ray) -> Option<PrimitiveHit> {
        shapes.intersect_listed(&self.others, ray)
    }

    /// [`Outside::occluded`] of the shapes other than planes, out of line as
    /// [`Outside::intersect_others`].
    #[inline(never)]
    fn occluded_others(&self, shapes: &Shapes, ray: &Ray) -> bool {
        shapes.occluded_listed(&self.others, ray)
    }
}

/// Which compiled copy of the traversal runs: the same code compiled for the baseline
/// (SSE2 on x86_64), for AVX2 + FMA, or for AVX2 + FMA + AVX-512 (F, VL). The AVX-512 copy
/// uses no AVX-512 intrinsics; the gain is LLVM's 32 vector registers (the 8-wide slab
/// test's ray constants no longer spill) and compares straight into mask registers:
/// about 2-3% on the benchmark rays.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Simd {
    #[default]
    Portable,
    Avx2,
    Avx512,
}

impl Simd {
    /// The best the CPU has.
    pub fn detect() -> Simd {
        #[cfg(target_arch = "x86_64")]
        {
            let avx2 = is_x86_feature_detected!("avx2") && is_x86_feature_detected!("fma");
            let avx512 =
                is_x86_feature_detected!("avx512f") && is_x86_feature_detected!("avx512vl");
            match (avx2, avx512) {
                (true, true) => Simd::Avx512,
                (true, false) => Simd::Avx2,
                _ => Simd::Portable,
            }
        }
        #[cfg(not(target_arch = "x86_64"))]
        {
            Simd::Portable
        }
    }
}

/// Leaf reference from its first block and its triangle and sphere block counts.
#[inline]
pub fn leaf_ref(first: usize, tri_blocks: usize, sphere_blocks: usize) -> NodeRef {
    assert!(first <= FIRST_MASK as usize, "too many leaf blocks");
    debug_assert!(tri_blocks < 4 && sphere_blocks < 4);
    LEAF_BIT | first as u32 | (tri_blocks as u32) << 27 | (sphere_blocks as u32) << 29
}

/// (first block, triangle blocks, sphere blocks) of a leaf reference.
#[inline(always)]
pub fn leaf_parts(r: NodeRef) -> (usize, usize, usize) {
    (
        (r & FIRST_MASK) as usize,
        ((r >> 27) & 3) as usize,
        ((r >> 29) & 3) as usize,
    )
}

impl Bvh {
    /// Builds the tree over the triangles and spheres of `shapes` (in parallel on the current
    /// rayon pool).
    pub fn build(shapes: &Shapes) -> Bvh {
        bvh_build::build(shapes)
    }

    /// The closest hit of `ray` in its interval among the tree's primitives.
    #[inline]
    pub fn intersect(&self, shapes: &Shapes, ray: &Ray) -> Option<PrimitiveHit> {
        self.primitive_hit(bvh_traverse::intersect(self, shapes, ray)?)
    }

    /// Whether any of the tree's primitives lies in the ray's interval.
    #[inline]
    pub fn occluded(&self, shapes: &Shapes, ray: &Ray) -> bool {
        bvh_traverse::occluded(self, shapes, ray)
    }

    /// [`Bvh::intersect`] for the rays of `rays` in `active`, traced as a packet
    /// (`bvh_packet`); `None` for the other lanes.
    #[inline]
    pub fn intersect8(&self, rays: &[Ray; PACKET], active: u32) -> [Option<PrimitiveHit>; PACKET] {
        let hits = bvh_packet::intersect8(self, rays, active);
        let mut out = [None; PACKET];
        for l in bvh_packet::lanes(active) {
            out[l] = hits[l].and_then(|h| self.primitive_hit(h));
        }
        out
    }

    /// The mask of the rays of `rays` in `active` that the tree's primitives block.
    #[inline]
    pub fn occluded8(&self, rays: &[Ray; PACKET], active: u32) -> u32 {
        bvh_packet::occluded8(self, rays, active)
    }

    #[inline]
    fn primitive_hit(&self, h: BvhHit) -> Option<PrimitiveHit> {
        Some(PrimitiveHit {
            t: h.t,
            u: h.u,
            v: h.v,
            prim: self.primitive_id(h.id),
        })
    }

    /// The scene's name of the tree's primitive `id`.
    #[inline]
    pub fn primitive_id(&self, id: u32) -> PrimitiveId {
        let n_tri = *self.tri_offsets.last().unwrap_or(&0);
        if id >= n_tri {
            return PrimitiveId::Shape(id - n_tri);
        }
        // the last mesh starting at or below `id` (empty meshes share their successor's
        // offset and are skipped so): with few meshes a branch-free count of the offsets,
        // which LLVM vectorises, else a binary search; both give the partition point
        let at_or_below = if self.tri_offsets.len() <= 32 {
            self.tri_offsets.iter().filter(|&&o| o <= id).count()
        } else {
            self.tri_offsets.partition_point(|&o| o <= id)
        };
        let mesh = at_or_below - 1;
        PrimitiveId::Triangle {
            mesh: mesh as u32,
            index: id - self.tri_offsets[mesh],
        }
    }

    /// Bytes of the structure itself: nodes and leaf blocks (the shapes' own vertex and index
    /// buffers not included).
    pub fn bytes(&self) -> usize {
        self.nodes.len() * std::mem::size_of::<WideNode>()
            + self.blocks.len() * std::mem::size_of::<Block>()
            + self.tri_offsets.len() * 4
            + self.outside.bytes()
    }

    /// Depth of the tree in nodes (a leaf root has depth 0).
    pub fn depth(&self) -> usize {
        fn go(b: &Bvh, r: NodeRef) -> usize {
            if r == EMPTY || r & LEAF_BIT != 0 {
                return 0;
            }
            1 + b.nodes[node_index(r)]
                .child
                .iter()
                .map(|&c| go(b, c))
                .max()
                .unwrap_or(0)
        }
        go(self, self.root)
    }
}
