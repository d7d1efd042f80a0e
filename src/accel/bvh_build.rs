//! Building the wide BVH: binned SAH, wide nodes made directly by "opening" the child of
//! largest surface area until a node has `WIDTH` children (as Embree's builders do), in
//! parallel with rayon.
//!
//! * Binned SAH: I. Wald, "On fast Construction of SAH-based Bounding Volume Hierarchies",
//!   IEEE Symposium on Interactive Ray Tracing 2007: the primitives' centroids are put in
//!   `BINS` equal bins per axis, and the split is chosen among the bin borders by the
//!   surface-area heuristic (MacDonald and Booth 1990), cost = A_L N_L + A_R N_R, with N
//!   counted in blocks of `LANES` primitives since a leaf is tested a block at a time.
//! * Wide nodes: instead of building a binary tree and collapsing it, every node splits its
//!   largest child again (Wald et al., "Embree", 2014, section 4.3) until it has `WIDTH`
//!   children or none is worth splitting.
//! * Parallelism: the children of a node with many primitives are built in parallel
//!   (`rayon::join`-style over disjoint slices), and the binning of large ranges is
//!   parallel too.

use super::bvh::{
    leaf_ref, Block, Bvh, NodeRef, WideNode, EMPTY, FIRST_MASK, LANES, LEAF_BIT, WIDTH,
};
use crate::geometry::{Aabb, Shapes};
use glam::Vec3;
use rayon::prelude::*;

/// Bins per axis.
const BINS: usize = 16;
/// At most this many primitives in a leaf.
const MAX_LEAF: usize = 4;
/// Cost of visiting a node relative to testing a block of primitives.
const TRAVERSAL_COST: f32 = 1.0;
/// Ranges at least this large are built in parallel with their siblings.
const PARALLEL_BUILD: usize = 4096;
/// Ranges at least this large are binned in parallel.
const PARALLEL_BINNING: usize = 64 * 1024;
/// From this depth on splits are at the median, so that the depth (and the traversal stack)
/// stays bounded even on pathological inputs: at most 32 more levels.
const MEDIAN_DEPTH: usize = 40;
/// The most nodes a root-to-leaf path can have.
pub const MAX_DEPTH: usize = MEDIAN_DEPTH + 33;

/// A primitive during the build: its box and its id.
#[derive(Clone, Copy, Debug)]
struct Prim {
    lo: Vec3,
    hi: Vec3,
    id: u32,
}

impl Prim {
    /// Twice the centroid (the factor does not matter for binning).
    #[inline(always)]
    fn c2(&self) -> Vec3 {
        self.lo + self.hi
    }
}

/// A range of primitives with its box and the box of its doubled centroids.
#[derive(Clone, Copy, Debug)]
struct Range {
    start: usize,
    len: usize,
    bounds: Aabb,
    cbounds: Aabb,
}

/// Number of blocks for `n` primitives.
#[inline]
fn blocks(n: usize) -> f32 {
    n.div_ceil(LANES) as f32
}

/// Builds the tree over `shapes`' triangles and spheres.
pub fn build(shapes: &Shapes) -> Bvh {
    let mut tri_offsets = Vec::with_capacity(shapes.meshes.len() + 1);
    let mut n = 0u32;
    for m in &shapes.meshes {
        tri_offsets.push(n);
        n += m.len() as u32;
    }
    tri_offsets.push(n);
    let n_tri = n;

    let mut prims: Vec<Prim> = shapes
        .meshes
        .par_iter()
        .enumerate()
        .flat_map_iter(|(mi, m)| {
            let base = tri_offsets[mi];
            (0..m.len()).filter_map(move |i| {
                let t = m.triangle(i);
                if t.is_degenerate() || !(t.a.is_finite() && t.b.is_finite() && t.c.is_finite()) {
                    return None;
                }
                Some(Prim {
                    lo: t.a.min(t.b).min(t.c),
                    hi: t.a.max(t.b).max(t.c),
                    id: base + i as u32,
                })
            })
        })
        .collect();
    let triangles = prims.len();
    for (i, s) in shapes.spheres.iter().enumerate() {
        let r = Vec3::splat(s.shape.radius.abs());
        let c = s.shape.center;
        if c.is_finite() && r.is_finite() {
            prims.push(Prim {
                lo: c - r,
                hi: c + r,
                id: n_tri + i as u32,
            });
        }
    }

    let avx2 = detect_avx2();
    if prims.is_empty() {
        return Bvh {
            nodes: Vec::new(),
            blocks: Vec::new(),
            root: EMPTY,
            tri_offsets,
            triangles,
            skipped: n_tri as usize - triangles,
            avx2,
        };
    }
    let all = range_of(&prims, 0);
    let mut nodes = Vec::with_capacity(prims.len() / 8 + 1);
    let root = build_range(&mut prims, all, 0, &mut nodes);
    let (nodes, blocks, root) = make_blocks(shapes, &prims, nodes, root, &tri_offsets);
    Bvh {
        nodes,
        blocks,
        root,
        tri_offsets,
        triangles,
        skipped: n_tri as usize - triangles,
        avx2,
    }
}

fn detect_avx2() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        is_x86_feature_detected!("avx2") && is_x86_feature_detected!("fma")
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        false
    }
}

/// The bounds of `prims` as one range starting at `start`.
fn range_of(prims: &[Prim], start: usize) -> Range {
    let fold = |(b, c): (Aabb, Aabb), p: &Prim| {
        (
            Aabb {
                min: b.min.min(p.lo),
                max: b.max.max(p.hi),
            },
            c.grow(p.c2()),
        )
    };
    let merge = |(b0, c0): (Aabb, Aabb), (b1, c1): (Aabb, Aabb)| (b0.union(b1), c0.union(c1));
    let (bounds, cbounds) = if prims.len() >= PARALLEL_BINNING {
        prims
            .par_chunks(8192)
            .map(|ch| ch.iter().fold((Aabb::EMPTY, Aabb::EMPTY), fold))
            .reduce(|| (Aabb::EMPTY, Aabb::EMPTY), merge)
    } else {
        prims.iter().fold((Aabb::EMPTY, Aabb::EMPTY), fold)
    };
    Range {
        start,
        len: prims.len(),
        bounds,
        cbounds,
    }
}

/// Per-axis bins: box and count of each.
#[derive(Clone, Copy)]
struct Bins {
    bounds: [[Aabb; BINS]; 3],
    count: [[u32; BINS]; 3],
}

impl Bins {
    fn new() -> Self {
        Bins {
            bounds: [[Aabb::EMPTY; BINS]; 3],
            count: [[0; BINS]; 3],
        }
    }

    fn merge(mut self, o: &Bins) -> Self {
        for a in 0..3 {
            for b in 0..BINS {
                self.bounds[a][b] = self.bounds[a][b].union(o.bounds[a][b]);
                self.count[a][b] += o.count[a][b];
            }
        }
        self
    }
}

/// Maps doubled centroids to bin indices.
#[derive(Clone, Copy)]
struct Binner {
    origin: Vec3,
    scale: Vec3,
}

impl Binner {
    fn new(cb: &Aabb) -> Self {
        let ext = cb.max - cb.min;
        let s = |e: f32| {
            if e > 0.0 {
                BINS as f32 * (1.0 - 1e-6) / e
            } else {
                0.0
            }
        };
        Binner {
            origin: cb.min,
            scale: Vec3::new(s(ext.x), s(ext.y), s(ext.z)),
        }
    }

    #[inline(always)]
    fn bin(&self, p: &Prim) -> [usize; 3] {
        let b = (p.c2() - self.origin) * self.scale;
        let f = |x: f32| (x.max(0.0) as usize).min(BINS - 1);
        [f(b.x), f(b.y), f(b.z)]
    }
}

fn bin_prims(prims: &[Prim], binner: &Binner) -> Bins {
    let fill = |ch: &[Prim]| {
        let mut bins = Bins::new();
        for p in ch {
            let b = binner.bin(p);
            for a in 0..3 {
                let bb = &mut bins.bounds[a][b[a]];
                bb.min = bb.min.min(p.lo);
                bb.max = bb.max.max(p.hi);
                bins.count[a][b[a]] += 1;
            }
        }
        bins
    };
    if prims.len() >= PARALLEL_BINNING {
        prims
            .par_chunks(16 * 1024)
            .map(fill)
            .reduce(Bins::new, |a, b| a.merge(&b))
    } else {
        fill(prims)
    }
}

/// A chosen split: axis, the first bin of the right side, and its SAH cost (in block tests
/// weighted by area, not yet divided by the parent's area).
#[derive(Clone, Copy, Debug)]
struct Split {
    axis: usize,
    bin: usize,
    cost: f32,
}

fn find_split(prims: &[Prim], r: &Range) -> Option<(Split, Binner)> {
    let binner = Binner::new(&r.cbounds);
    let bins = bin_prims(prims, &binner);
    let mut best: Option<Split> = None;
    for axis in 0..3 {
        if binner.scale[axis] == 0.0 {
            continue;
        }
        // right-to-left sweep: cost of the right side starting at bin i
        let mut right_cost = [0.0f32; BINS];
        let mut acc = Aabb::EMPTY;
        let mut n = 0usize;
        for i in (1..BINS).rev() {
            acc = acc.union(bins.bounds[axis][i]);
            n += bins.count[axis][i] as usize;
            right_cost[i] = acc.area() * blocks(n);
        }
        let mut acc = Aabb::EMPTY;
        let mut n = 0usize;
        for i in 1..BINS {
            acc = acc.union(bins.bounds[axis][i - 1]);
            n += bins.count[axis][i - 1] as usize;
            if n == 0 || n == r.len {
                continue;
            }
            let cost = acc.area() * blocks(n) + right_cost[i];
            if best.is_none_or(|b| cost < b.cost) {
                best = Some(Split { axis, bin: i, cost });
            }
        }
    }
    best.map(|s| (s, binner))
}

/// Partitions `prims` by the split, returning the two ranges.
fn partition(prims: &mut [Prim], start: usize, split: &Split, binner: &Binner) -> (Range, Range) {
    let mut i = 0;
    let mut j = prims.len();
    while i < j {
        if binner.bin(&prims[i])[split.axis] < split.bin {
            i += 1;
        } else {
            j -= 1;
            prims.swap(i, j);
        }
    }
    let (l, r) = prims.split_at(i);
    (range_of(l, start), range_of(r, start + i))
}

/// Splits at the median along the largest centroid extent (or by index where all centroids
/// coincide).
fn median_split(prims: &mut [Prim], start: usize, r: &Range) -> (Range, Range) {
    let ext = r.cbounds.max - r.cbounds.min;
    let axis = if ext.x >= ext.y && ext.x >= ext.z {
        0
    } else if ext.y >= ext.z {
        1
    } else {
        2
    };
    let mid = prims.len() / 2;
    if ext[axis] > 0.0 {
        prims.select_nth_unstable_by(mid, |a, b| a.c2()[axis].total_cmp(&b.c2()[axis]));
    }
    let (l, rr) = prims.split_at(mid);
    (range_of(l, start), range_of(rr, start + mid))
}

/// Splits `r` (relative slice `prims`) in two if that is worth it by SAH, or must be done
/// because the range is too large for a leaf.
fn split_range(prims: &mut [Prim], r: &Range, depth: usize) -> Option<(Range, Range)> {
    if r.len <= 1 {
        return None;
    }
    if depth >= MEDIAN_DEPTH {
        return if r.len > MAX_LEAF {
            Some(median_split(prims, r.start, r))
        } else {
            None
        };
    }
    match find_split(prims, r) {
        Some((split, binner)) => {
            let area = r.bounds.area();
            let leaf_cost = blocks(r.len);
            let split_cost = if area > 0.0 {
                TRAVERSAL_COST + split.cost / area
            } else {
                f32::INFINITY
            };
            if r.len <= MAX_LEAF && leaf_cost <= split_cost {
                return None;
            }
            Some(partition(prims, r.start, &split, &binner))
        }
        None if r.len > MAX_LEAF => Some(median_split(prims, r.start, r)),
        None => None,
    }
}

/// Builds the subtree over `prims` (the range `r`, whose `start` is the global offset of
/// `prims[0]`), appending its inner nodes to `out`. Returns its reference; a leaf's
/// reference holds, until `make_blocks`, its primitive range: start and length - 1 in bits
/// 27..31.
fn build_range(prims: &mut [Prim], r: Range, depth: usize, out: &mut Vec<WideNode>) -> NodeRef {
    debug_assert_eq!(prims.len(), r.len);
    let base = r.start;
    // open children until WIDTH, always the largest splittable one
    let mut children: Vec<Range> = Vec::with_capacity(WIDTH);
    let mut leaves: Vec<Range> = Vec::with_capacity(WIDTH);
    children.push(r);
    while children.len() + leaves.len() < WIDTH && !children.is_empty() {
        let (k, _) = children
            .iter()
            .enumerate()
            .max_by(|a, b| a.1.bounds.area().total_cmp(&b.1.bounds.area()))
            .expect("non-empty");
        let c = children.swap_remove(k);
        let slice = &mut prims[c.start - base..c.start - base + c.len];
        match split_range(slice, &c, depth) {
            Some((a, b)) => {
                children.push(a);
                children.push(b);
            }
            None => leaves.push(c),
        }
    }
    if children.len() == 1 && leaves.is_empty() {
        // nothing was split: can only happen at the root with a leaf-sized range
        return prim_leaf(children[0].start, children[0].len);
    }
    if children.is_empty() && leaves.len() == 1 {
        return prim_leaf(leaves[0].start, leaves[0].len);
    }
    // the remaining children: leaves if small enough, else subtrees
    let mut all: Vec<(Range, bool)> = leaves.into_iter().map(|l| (l, true)).collect();
    all.extend(children.into_iter().map(|c| (c, false)));
    all.sort_by_key(|(c, _)| c.start);

    let me = out.len();
    out.push(WideNode::EMPTY);
    let mut refs = [EMPTY; WIDTH];
    // disjoint slices for the children
    let mut slices: Vec<(&mut [Prim], Range, bool)> = Vec::with_capacity(all.len());
    let mut rest = prims;
    for &(c, leaf) in &all {
        let (s, tail) = rest.split_at_mut(c.len);
        slices.push((s, c, leaf));
        rest = tail;
    }
    let parallel = r.len >= PARALLEL_BUILD;
    if parallel {
        let subtrees: Vec<(NodeRef, Vec<WideNode>)> = slices
            .into_par_iter()
            .map(|(s, c, leaf)| {
                if leaf {
                    (prim_leaf(c.start, c.len), Vec::new())
                } else {
                    let mut local = Vec::new();
                    let root = build_range(s, c, depth + 1, &mut local);
                    (root, local)
                }
            })
            .collect();
        for (k, (root, local)) in subtrees.into_iter().enumerate() {
            let offset = out.len() as u32;
            let shift = |x: NodeRef| {
                if x == EMPTY || x & LEAF_BIT != 0 {
                    x
                } else {
                    x + offset
                }
            };
            refs[k] = shift(root);
            out.extend(local.into_iter().map(|mut n| {
                for c in n.child.iter_mut() {
                    *c = shift(*c);
                }
                n
            }));
        }
    } else {
        for (k, (s, c, leaf)) in slices.into_iter().enumerate() {
            refs[k] = if leaf {
                prim_leaf(c.start, c.len)
            } else {
                build_range(s, c, depth + 1, out)
            };
        }
    }
    let node = &mut out[me];
    for (k, &(c, _)) in all.iter().enumerate() {
        node.bounds[0][k] = c.bounds.min.x;
        node.bounds[1][k] = c.bounds.min.y;
        node.bounds[2][k] = c.bounds.min.z;
        node.bounds[3][k] = c.bounds.max.x;
        node.bounds[4][k] = c.bounds.max.y;
        node.bounds[5][k] = c.bounds.max.z;
        node.child[k] = refs[k];
    }
    me as NodeRef
}

/// The temporary leaf reference of `len` (1..=16) primitives from `start`.
fn prim_leaf(start: usize, len: usize) -> NodeRef {
    assert!(start <= FIRST_MASK as usize && (1..=16).contains(&len));
    LEAF_BIT | start as u32 | ((len - 1) as u32) << 27
}

/// Replaces the temporary leaves by blocks of the primitives' data, in depth-first order
/// (so that neighbouring leaves are near in memory).
fn make_blocks(
    shapes: &Shapes,
    prims: &[Prim],
    nodes: Vec<WideNode>,
    root: NodeRef,
    tri_offsets: &[u32],
) -> (Vec<WideNode>, Vec<Block>, NodeRef) {
    let mut nodes = nodes;
    let n_tri = *tri_offsets.last().unwrap_or(&0);
    let mut blocks = Vec::with_capacity(prims.len() / 3 + 1);
    let emit = |r: NodeRef, blocks: &mut Vec<Block>| -> NodeRef {
        let start = (r & FIRST_MASK) as usize;
        let len = ((r >> 27) & 15) as usize + 1;
        let ps = &prims[start..start + len];
        let first = blocks.len();
        let tris: Vec<u32> = ps.iter().filter(|p| p.id < n_tri).map(|p| p.id).collect();
        let sph: Vec<u32> = ps.iter().filter(|p| p.id >= n_tri).map(|p| p.id).collect();
        for chunk in tris.chunks(LANES) {
            let mut b = Block::EMPTY;
            for (lane, &id) in chunk.iter().enumerate() {
                let mesh = tri_offsets.partition_point(|&o| o <= id) - 1;
                let off = tri_offsets[mesh];
                let t = shapes.meshes[mesh].triangle((id - off) as usize);
                for (vi, p) in [t.a, t.b, t.c].into_iter().enumerate() {
                    for axis in 0..3 {
                        b.v[vi][axis][lane] = p[axis];
                    }
                }
                b.ids[lane] = id;
            }
            blocks.push(b);
        }
        let tri_blocks = blocks.len() - first;
        for chunk in sph.chunks(LANES) {
            let mut b = Block::EMPTY;
            for (lane, &id) in chunk.iter().enumerate() {
                let s = shapes.spheres[(id - n_tri) as usize].shape;
                for axis in 0..3 {
                    b.v[0][axis][lane] = s.center[axis];
                }
                b.v[1][0][lane] = s.radius;
                b.ids[lane] = id;
            }
            blocks.push(b);
        }
        leaf_ref(first, tri_blocks, blocks.len() - first - tri_blocks)
    };
    if root & LEAF_BIT != 0 {
        let r = emit(root, &mut blocks);
        return (nodes, blocks, r);
    }
    let mut stack = vec![root as usize];
    while let Some(n) = stack.pop() {
        for k in 0..WIDTH {
            let c = nodes[n].child[k];
            if c == EMPTY {
                continue;
            }
            if c & LEAF_BIT != 0 {
                nodes[n].child[k] = emit(c, &mut blocks);
            } else {
                stack.push(c as usize);
            }
        }
    }
    (nodes, blocks, root)
}
