//! Building the wide BVH: binned SAH, wide nodes made directly by "opening" the child of
//! largest surface area until a node has `WIDTH` children (as Embree's builders do), in
//! parallel with rayon.
//!
//! * Binned SAH: I. Wald, "On fast Construction of SAH-based Bounding Volume Hierarchies",
//!   IEEE Symposium on Interactive Ray Tracing 2007: the primitives' centroids are put in
//!   `BINS` equal bins per axis, and the split is chosen among the bin borders by the
//!   surface-area heuristic (MacDonald and Booth 1990), cost = A_L N_L + A_R N_R, with N
//!   counted in blocks of `LANES` primitives since a leaf is tested a block at a time.
//!   Ranges of at most `SMALL` primitives are split by the exact sweep over their sorted
//!   centroids instead. A range of one block is always a leaf; up to `MAX_LEAF` (three
//!   blocks) it is a leaf where SAH says so, and a leaf of three blocks is split in two anyway
//!   where its node has a free slot (`fill_free_slots`).
//! * Wide nodes: instead of building a binary tree and collapsing it afterwards, every node
//!   splits its largest child again until it has `WIDTH` children or none is worth
//!   splitting, as Embree's wide builders do (Wald et al., "Embree: A Kernel Framework for
//!   Efficient CPU Ray Tracing", 2014). The result is the same as collapsing the binary SAH
//!   tree top-down by always opening the child of largest area.
//! * Parallelism: the children of a node with many primitives are built in parallel
//!   (a rayon parallel iterator over disjoint slices of the primitive array), and the
//!   binning of large ranges and the leaf blocks are parallel too.
//! * Depth: below `MEDIAN_DEPTH` splits are at the object median, which bounds the depth,
//!   and so the fixed traversal stack, on any input.

use super::bvh::{
    leaf_ref, node_ref, Block, Bvh, NodeRef, Outside, Simd, WideNode, EMPTY, FIRST_MASK, LANES,
    LEAF_BIT, WIDTH,
};
use super::memory;
use crate::geometry::Aabb;
use crate::shapes::{Shape, Shapes};
use glam::{Vec3, Vec4};
use rayon::prelude::*;

/// Bins per axis (fewer for small ranges: at most one per primitive).
const BINS: usize = 16;
/// At most this many primitives in a leaf (three blocks). Measured on the 200k-triangle
/// dragon against two blocks, with `fill_free_slots`, 6 interleaved rounds: incoherent rays
/// 4-8% faster, coherent ones 1% faster, 37% fewer nodes (71.6% filled), 8% less memory (49.1
/// bytes a triangle) and a faster build; on sphere_4m 3-10% faster.
const MAX_LEAF: usize = 3 * LANES;
/// Cost of visiting a node relative to testing a block of primitives (SAH). Measured on the
/// 200k-triangle dragon with [`LEAF_COST`] and leaves of at most two blocks: 0.5 traced
/// incoherent rays about 7% faster than 1.0 and coherent ones as fast, with 6% less memory.
/// With three-block leaves the choice matters little: 0.25 and 1.0 gave the dragon nearly the
/// same tree as 0.5 (SAH 17.74 and 17.75 against 17.75, before `fill_free_slots`).
const TRAVERSAL_COST: f32 = 0.5;
/// SAH cost of a leaf of up to `MAX_LEAF` primitives: one block test, since the traversal
/// tests two triangle blocks in one 8-wide pass where the CPU has AVX2 and a third in one
/// 4-wide pass after them; counting that third block as half a test more did not change
/// the dragon's tree (the children of a split are still counted in blocks: they may become
/// nodes).
const LEAF_COST: f32 = 1.0;
/// Ranges at least this large are built in parallel with their siblings.
const PARALLEL_BUILD: usize = 4096;
/// The id that marks a triangle left out of the tree while the primitives are collected
/// (real ids are below the number of primitives).
const DROPPED: u32 = u32::MAX;
/// Ranges at least this large are binned into two interleaved sets of bins (see
/// `bin_prims`); below, clearing and merging the second set costs more than it saves.
const TWO_SETS: usize = 64;
/// Ranges at least this large are binned in parallel.
const PARALLEL_BINNING: usize = 64 * 1024;
/// From this depth on splits are at the median, so that the depth (and the traversal stack)
/// stays bounded even on pathological inputs: at most 32 more levels.
const MEDIAN_DEPTH: usize = 40;
/// The most nodes a root-to-leaf path can have.
pub const MAX_DEPTH: usize = MEDIAN_DEPTH + 33;

/// A primitive during the build: its box, with the id in the w lane of `lo` (32 bytes, and
/// every box operation one SSE instruction).
#[derive(Clone, Copy, Debug)]
struct Prim {
    lo: Vec4,
    hi: Vec4,
}

impl Prim {
    fn new(lo: Vec3, hi: Vec3, id: u32) -> Self {
        Prim {
            lo: lo.extend(f32::from_bits(id)),
            hi: hi.extend(0.0),
        }
    }

    #[inline(always)]
    fn id(&self) -> u32 {
        self.lo.w.to_bits()
    }

    /// Twice the centroid (the factor does not matter for binning); w is meaningless.
    #[inline(always)]
    fn c2(&self) -> Vec4 {
        self.lo + self.hi
    }
}

/// A box in the build's Vec4 form (w meaningless).
#[derive(Clone, Copy, Debug)]
struct Box4 {
    lo: Vec4,
    hi: Vec4,
}

impl Box4 {
    const EMPTY: Box4 = Box4 {
        lo: Vec4::splat(f32::INFINITY),
        hi: Vec4::splat(f32::NEG_INFINITY),
    };

    #[inline(always)]
    fn grow(&mut self, lo: Vec4, hi: Vec4) {
        self.lo = self.lo.min(lo);
        self.hi = self.hi.max(hi);
    }

    #[inline(always)]
    fn union(self, o: Box4) -> Box4 {
        Box4 {
            lo: self.lo.min(o.lo),
            hi: self.hi.max(o.hi),
        }
    }

    /// Half the surface area (the factor does not matter for SAH); 0 when empty.
    #[inline(always)]
    fn half_area(&self) -> f32 {
        let e = (self.hi - self.lo).max(Vec4::ZERO);
        e.x * e.y + e.y * e.z + e.z * e.x
    }

    fn aabb(&self) -> Aabb {
        Aabb {
            min: self.lo.truncate(),
            max: self.hi.truncate(),
        }
    }
}

/// A range of primitives with its box and the box of its doubled centroids.
#[derive(Clone, Copy, Debug)]
struct Range {
    start: usize,
    len: usize,
    bounds: Box4,
    cbounds: Box4,
}

/// Number of blocks for `n` primitives.
#[inline]
fn blocks(n: usize) -> f32 {
    n.div_ceil(LANES) as f32
}

/// Builds the tree over `shapes`' triangles and spheres; the other analytic shapes are kept
/// in [`Bvh::outside`], to be tested beside it.
pub fn build(shapes: &Shapes) -> Bvh {
    let mut tri_offsets = Vec::with_capacity(shapes.meshes.len() + 1);
    let mut n = 0u32;
    for m in &shapes.meshes {
        tri_offsets.push(n);
        n += m.len() as u32;
    }
    tri_offsets.push(n);
    let n_tri = n;

    // the build passes over this array again and again: huge pages for it too. Each mesh's
    // triangles are written straight into place in parallel (an indexed iterator), the
    // degenerate and non-finite ones marked and removed afterwards, which costs a pass only
    // where there are any (a filtering iterator collects through a list of pieces, and the
    // copying took a quarter of this step on the dragon)
    let mut prims: Vec<Prim> = memory::vec_with_huge_pages(n as usize + shapes.analytic.len());
    for (mi, m) in shapes.meshes.iter().enumerate() {
        let base = tri_offsets[mi];
        let from = prims.len();
        prims.par_extend((0..m.len()).into_par_iter().map(|i| {
            let t = m.triangle(i);
            if t.is_degenerate() || !(t.a.is_finite() && t.b.is_finite() && t.c.is_finite()) {
                return Prim::new(Vec3::ZERO, Vec3::ZERO, DROPPED);
            }
            Prim::new(
                t.a.min(t.b).min(t.c),
                t.a.max(t.b).max(t.c),
                base + i as u32,
            )
        }));
        if prims[from..].par_iter().any(|p| p.id() == DROPPED) {
            let mut k = from;
            for i in from..prims.len() {
                if prims[i].id() != DROPPED {
                    prims[k] = prims[i];
                    k += 1;
                }
            }
            prims.truncate(k);
        }
    }
    let triangles = prims.len();
    // a sphere's id is n_tri + its index among the analytic shapes
    let outside = Outside::new(shapes, |s| matches!(s, Shape::Sphere(_)));
    for (i, s) in shapes.analytic.iter().enumerate() {
        let Shape::Sphere(s) = s.shape else {
            continue;
        };
        let r = Vec3::splat(s.radius.abs());
        let c = s.center;
        if c.is_finite() && r.is_finite() {
            prims.push(Prim::new(c - r, c + r, n_tri + i as u32));
        }
    }

    let simd = Simd::detect();
    let skipped = n_tri as usize - triangles;
    if prims.is_empty() {
        return Bvh {
            tri_offsets,
            outside,
            skipped,
            simd,
            ..Bvh::default()
        };
    }
    let all = range_of(&prims, 0);
    // room for the most inner nodes that real trees have (about one per 8 primitives), so
    // the array does not move out of its huge pages while it is filled
    let mut nodes = memory::vec_with_huge_pages(prims.len() / 4 + 1);
    let root = build_range(&mut prims, all, 0, &mut nodes);
    let (nodes, blocks, root) = make_blocks(shapes, &prims, nodes, root, &tri_offsets);
    Bvh {
        nodes,
        blocks,
        root,
        tri_offsets,
        outside,
        triangles,
        skipped,
        simd,
    }
}

/// The bounds of `prims` as one range starting at `start`.
fn range_of(prims: &[Prim], start: usize) -> Range {
    let fold = |(mut b, mut c): (Box4, Box4), p: &Prim| {
        b.grow(p.lo, p.hi);
        let c2 = p.c2();
        c.grow(c2, c2);
        (b, c)
    };
    let merge = |(b0, c0): (Box4, Box4), (b1, c1): (Box4, Box4)| (b0.union(b1), c0.union(c1));
    let (bounds, cbounds) = if prims.len() >= PARALLEL_BINNING {
        prims
            .par_chunks(8192)
            .map(|ch| ch.iter().fold((Box4::EMPTY, Box4::EMPTY), fold))
            .reduce(|| (Box4::EMPTY, Box4::EMPTY), merge)
    } else {
        prims.iter().fold((Box4::EMPTY, Box4::EMPTY), fold)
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
    bounds: [[Box4; BINS]; 3],
    count: [[u32; BINS]; 3],
}

impl Bins {
    fn new() -> Self {
        Bins {
            bounds: [[Box4::EMPTY; BINS]; 3],
            count: [[0; BINS]; 3],
        }
    }

    fn merge_from(&mut self, o: &Bins) {
        for (sb, ob) in self.bounds.iter_mut().zip(&o.bounds) {
            for (s, o) in sb.iter_mut().zip(ob) {
                *s = s.union(*o);
            }
        }
        for (sc, oc) in self.count.iter_mut().zip(&o.count) {
            for (s, o) in sc.iter_mut().zip(oc) {
                *s += o;
            }
        }
    }
}

/// Maps doubled centroids to bin indices.
#[derive(Clone, Copy)]
struct Binner {
    origin: Vec4,
    scale: Vec4,
    bins: usize,
}

impl Binner {
    fn new(cb: &Box4, bins: usize) -> Self {
        let ext = cb.hi - cb.lo;
        let s = |e: f32| {
            if e > 0.0 {
                bins as f32 * (1.0 - 1e-6) / e
            } else {
                0.0
            }
        };
        Binner {
            origin: cb.lo,
            scale: Vec4::new(s(ext.x), s(ext.y), s(ext.z), 0.0),
            bins,
        }
    }

    /// The bin of `p` on each axis. [`Binner::bin_axis`] computes the same, bit for bit: the
    /// children's boxes are taken from the bins, so the partition must agree with them.
    #[inline(always)]
    fn bin(&self, p: &Prim) -> [usize; 3] {
        let b = (p.c2() - self.origin) * self.scale;
        [self.clamp(b.x), self.clamp(b.y), self.clamp(b.z)]
    }

    #[inline(always)]
    fn bin_axis(&self, p: &Prim, axis: usize) -> usize {
        self.clamp((p.c2()[axis] - self.origin[axis]) * self.scale[axis])
    }

    /// Truncates a bin coordinate to a bin index in 0..bins. Build boxes are finite, so
    /// `x` is never NaN; the comparisons keep it in range before the conversion.
    #[inline(always)]
    fn clamp(&self, x: f32) -> usize {
        let top = (self.bins - 1) as f32;
        let x = if x > 0.0 { x } else { 0.0 };
        let x = if x < top { x } else { top };
        // SAFETY: `to_int_unchecked` needs x finite and its truncation within i32. Here x is
        // not NaN (a NaN fails `x > 0.0` and becomes 0) and 0 <= x <= top = bins - 1, where
        // 9 <= bins <= 16: `find_split`, the one maker of a `Binner`, passes `BINS.min(len)`
        // and is called only for ranges of more than 8 primitives. So the truncation is
        // representable (and non-negative, so the `as usize` keeps it).
        unsafe { x.to_int_unchecked::<i32>() as usize }
    }
}

/// Bins `prims` into `out` (cleared), in place: a set of bins is 1.7 KB, and clearing a
/// second set and moving sets in and out of functions for every split was most of the
/// build's time in `memmove`.
fn bin_prims(prims: &[Prim], binner: &Binner, out: &mut Bins) {
    let add = |bins: &mut Bins, p: &Prim| {
        let b = binner.bin(p);
        for (axis, &bi) in b.iter().enumerate() {
            bins.bounds[axis][bi].grow(p.lo, p.hi);
            bins.count[axis][bi] += 1;
        }
    };
    // two sets of bins for alternate primitives where there are many: neighbours often
    // fall in the same bin, and one set would make each update wait for the previous one's
    // store
    let fill = |ch: &[Prim], out: &mut Bins| {
        if ch.len() < TWO_SETS {
            for p in ch {
                add(out, p);
            }
            return;
        }
        let mut second = Bins::new();
        let mut pairs = ch.chunks_exact(2);
        for pair in &mut pairs {
            add(out, &pair[0]);
            add(&mut second, &pair[1]);
        }
        for p in pairs.remainder() {
            add(out, p);
        }
        out.merge_from(&second);
    };
    if prims.len() >= PARALLEL_BINNING {
        let parts: Vec<Bins> = prims
            .par_chunks(16 * 1024)
            .map(|c| {
                let mut b = Bins::new();
                fill(c, &mut b);
                b
            })
            .collect();
        for part in &parts {
            out.merge_from(part);
        }
    } else {
        fill(prims, out);
    }
}

/// A chosen split: axis, the first bin of the right side, its SAH cost (in block tests
/// weighted by half area, not yet divided by the parent's), and the boxes of both sides.
#[derive(Clone, Copy, Debug)]
struct Split {
    axis: usize,
    bin: usize,
    cost: f32,
    left: Box4,
    right: Box4,
}

fn find_split(prims: &[Prim], r: &Range) -> Option<(Split, Binner)> {
    let binner = Binner::new(&r.cbounds, BINS.min(r.len));
    let nb = binner.bins;
    let mut bins = Bins::new();
    bin_prims(prims, &binner, &mut bins);
    let mut best: Option<Split> = None;
    for axis in 0..3 {
        if binner.scale[axis] == 0.0 {
            continue;
        }
        // right-to-left sweep: cost and box of the right side starting at bin i
        let mut right_cost = [0.0f32; BINS];
        let mut right_box = [Box4::EMPTY; BINS];
        let mut acc = Box4::EMPTY;
        let mut n = 0usize;
        for i in (1..nb).rev() {
            acc = acc.union(bins.bounds[axis][i]);
            n += bins.count[axis][i] as usize;
            right_cost[i] = acc.half_area() * blocks(n);
            right_box[i] = acc;
        }
        let mut acc = Box4::EMPTY;
        let mut n = 0usize;
        for i in 1..nb {
            acc = acc.union(bins.bounds[axis][i - 1]);
            n += bins.count[axis][i - 1] as usize;
            if n == 0 || n == r.len {
                continue;
            }
            let cost = acc.half_area() * blocks(n) + right_cost[i];
            if best.is_none_or(|b| cost < b.cost) {
                best = Some(Split {
                    axis,
                    bin: i,
                    cost,
                    left: acc,
                    right: right_box[i],
                });
            }
        }
    }
    best.map(|s| (s, binner))
}

/// Partitions `prims` by the split without branching on the side (Lomuto's scheme with an
/// unconditional swap: [0, k) is left, [k, i) right, and swapping a right element with
/// itself or another right one keeps that), since the side of consecutive primitives is
/// unpredictable; then the centroid boxes of both sides. The boxes come from the bins.
fn partition(prims: &mut [Prim], start: usize, split: &Split, binner: &Binner) -> (Range, Range) {
    let mut k = 0;
    for i in 0..prims.len() {
        let left = binner.bin_axis(&prims[i], split.axis) < split.bin;
        prims.swap(i, k);
        k += left as usize;
    }
    let cb = |ps: &[Prim]| {
        ps.iter().fold(Box4::EMPTY, |mut b, p| {
            let c = p.c2();
            b.grow(c, c);
            b
        })
    };
    let (l, r) = prims.split_at(k);
    (
        Range {
            start,
            len: k,
            bounds: split.left,
            cbounds: cb(l),
        },
        Range {
            start: start + k,
            len: r.len(),
            bounds: split.right,
            cbounds: cb(r),
        },
    )
}

/// Splits at the median along the largest centroid extent (or by index where all centroids
/// coincide).
fn median_split(prims: &mut [Prim], start: usize, r: &Range) -> (Range, Range) {
    let ext = r.cbounds.hi - r.cbounds.lo;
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

/// A node that keeps free slots after opening has only leaves for children: its leaves of
/// more than two blocks' worth of primitives are split in two there (by SAH, the largest first) while slots remain. A slot
/// costs the traversal nothing (all slots' boxes are tested at once), and SAH, which counts a
/// leaf of up to `MAX_LEAF` primitives as one block test, keeps such leaves where their boxes
/// overlap: in the Cornell box, three leaves of three blocks spanning the whole box traced its
/// rays 4-8% slower than six of one or two blocks. Not for a lone leaf: that would make a
/// node of it. (Splitting the two-block leaves too, into Embree's tree shape, traced the
/// dragon 1-3% slower.)
fn fill_free_slots(prims: &mut [Prim], base: usize, children: &[Range], leaves: &mut Vec<Range>) {
    while (2..WIDTH).contains(&(children.len() + leaves.len())) {
        let Some((k, _)) = leaves
            .iter()
            .enumerate()
            .filter(|(_, l)| l.len > 2 * LANES)
            .max_by(|a, b| a.1.bounds.half_area().total_cmp(&b.1.bounds.half_area()))
        else {
            return;
        };
        let c = leaves.swap_remove(k);
        let slice = &mut prims[c.start - base..c.start - base + c.len];
        let (a, b) = match find_split(slice, &c) {
            Some((split, binner)) => partition(slice, c.start, &split, &binner),
            None => median_split(slice, c.start, &c),
        };
        leaves.push(a);
        leaves.push(b);
    }
}

/// Splits `r` (relative slice `prims`) in two if that is worth it by SAH, or must be done
/// because the range is too large for a leaf.
fn split_range(prims: &mut [Prim], r: &Range, depth: usize) -> Option<(Range, Range)> {
    // a leaf of one block costs one block test; any split costs more (a node visit and
    // two blocks), so every range of at most one block is a leaf
    if r.len <= LANES {
        return None;
    }
    if depth >= MEDIAN_DEPTH {
        return (r.len > MAX_LEAF).then(|| median_split(prims, r.start, r));
    }
    if r.len <= SMALL {
        return small_split(prims, r);
    }
    match find_split(prims, r) {
        Some((split, binner)) => {
            let area = r.bounds.half_area();
            if r.len <= MAX_LEAF && area > 0.0 && LEAF_COST <= TRAVERSAL_COST + split.cost / area {
                return None;
            }
            Some(partition(prims, r.start, &split, &binner))
        }
        None if r.len > MAX_LEAF => Some(median_split(prims, r.start, r)),
        None => None,
    }
}

/// Ranges this small are split by a full SAH sweep over the sorted centroids instead of
/// bins: exact, and cheaper than clearing and sweeping 3 x `BINS` bins. Measured on the
/// 200k-triangle dragon: 8 builds 13% faster than 32 (the insertion sorts of the sweep were
/// a quarter of the build's split time) and traces as fast, since binning ranges of up to 32
/// primitives into one bin per primitive finds nearly the same splits.
const SMALL: usize = 8;

/// The best SAH split of a small range over every position in the centroid order of each
/// axis (the sweep of MacDonald and Booth without binning), or `None` where a leaf is
/// cheaper. Reorders `prims` into the chosen order.
fn small_split(prims: &mut [Prim], r: &Range) -> Option<(Range, Range)> {
    let n = prims.len();
    debug_assert!(n <= SMALL && n > LANES);
    let mut best_cost = f32::INFINITY;
    let mut best_order = [0u8; SMALL];
    let mut best_k = 0;
    let mut best_boxes = (Box4::EMPTY, Box4::EMPTY);
    for axis in 0..3 {
        // (key, index) pairs sorted by insertion: n is small, and the keys sit together
        let mut keyed = [(0.0f32, 0u8); SMALL];
        for (i, k) in keyed[..n].iter_mut().enumerate() {
            *k = (prims[i].c2()[axis], i as u8);
        }
        for i in 1..n {
            let x = keyed[i];
            let mut j = i;
            while j > 0 && keyed[j - 1].0 > x.0 {
                keyed[j] = keyed[j - 1];
                j -= 1;
            }
            keyed[j] = x;
        }
        let mut order = [0u8; SMALL];
        for (o, k) in order[..n].iter_mut().zip(&keyed[..n]) {
            *o = k.1;
        }
        let mut right = [Box4::EMPTY; SMALL];
        let mut acc = Box4::EMPTY;
        for k in (1..n).rev() {
            let p = &prims[order[k] as usize];
            acc.grow(p.lo, p.hi);
            right[k] = acc;
        }
        let mut left = Box4::EMPTY;
        for k in 1..n {
            let p = &prims[order[k - 1] as usize];
            left.grow(p.lo, p.hi);
            let cost = left.half_area() * blocks(k) + right[k].half_area() * blocks(n - k);
            if cost < best_cost {
                best_cost = cost;
                best_order = order;
                best_k = k;
                best_boxes = (left, right[k]);
            }
        }
    }
    let area = r.bounds.half_area();
    if best_k == 0 {
        return None;
    }
    if n <= MAX_LEAF && area > 0.0 && LEAF_COST <= TRAVERSAL_COST + best_cost / area {
        return None;
    }
    let mut tmp = [prims[0]; SMALL];
    for (t, &o) in tmp[..n].iter_mut().zip(&best_order[..n]) {
        *t = prims[o as usize];
    }
    prims.copy_from_slice(&tmp[..n]);
    let cb = |ps: &[Prim]| {
        ps.iter().fold(Box4::EMPTY, |mut b, p| {
            let c = p.c2();
            b.grow(c, c);
            b
        })
    };
    let (l, rr) = prims.split_at(best_k);
    Some((
        Range {
            start: r.start,
            len: best_k,
            bounds: best_boxes.0,
            cbounds: cb(l),
        },
        Range {
            start: r.start + best_k,
            len: n - best_k,
            bounds: best_boxes.1,
            cbounds: cb(rr),
        },
    ))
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
            .max_by(|a, b| a.1.bounds.half_area().total_cmp(&b.1.bounds.half_area()))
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
    fill_free_slots(prims, base, &children, &mut leaves);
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
        let b = c.bounds.aabb();
        node.bounds[0][k] = b.min.x;
        node.bounds[1][k] = b.min.y;
        node.bounds[2][k] = b.min.z;
        node.bounds[3][k] = b.max.x;
        node.bounds[4][k] = b.max.y;
        node.bounds[5][k] = b.max.z;
        node.child[k] = refs[k];
    }
    me as NodeRef
}

/// The temporary leaf reference of `len` (1..=16) primitives from `start`.
fn prim_leaf(start: usize, len: usize) -> NodeRef {
    assert!(start <= FIRST_MASK as usize && (1..=16).contains(&len));
    LEAF_BIT | start as u32 | ((len - 1) as u32) << 27
}

/// Replaces the temporary leaves by blocks of the primitives' data, in parallel, and the
/// inner nodes' indices by their references ([`node_ref`]). The blocks are laid out node by
/// node (the nodes are in depth-first order), each node's leaves together in child order, so
/// that the leaves a ray meets in one node, which the traversal prefetches together, are side
/// by side. Each node's block range comes from a
/// prefix sum of the block counts, with no sorting or searching of the leaves.
fn make_blocks(
    shapes: &Shapes,
    prims: &[Prim],
    nodes: Vec<WideNode>,
    root: NodeRef,
    tri_offsets: &[u32],
) -> (Vec<WideNode>, Vec<Block>, NodeRef) {
    let mut nodes = nodes;
    let n_tri = *tri_offsets.last().unwrap_or(&0);
    let range = |r: NodeRef| {
        let start = (r & FIRST_MASK) as usize;
        let len = ((r >> 27) & 15) as usize + 1;
        &prims[start..start + len]
    };
    let is_leaf = |c: NodeRef| c != EMPTY && c & LEAF_BIT != 0;
    // (triangle blocks, sphere blocks) of a temporary leaf
    let count = |r: NodeRef| {
        let ps = range(r);
        let nt = ps.iter().filter(|p| p.id() < n_tri).count();
        (nt.div_ceil(LANES), (ps.len() - nt).div_ceil(LANES))
    };
    // fills `out` (as many blocks as `count` says, already cleared to `Block::EMPTY`) with
    // the leaf's primitives, in place (a leaf's blocks built in an array and moved out were
    // a tenth of the build in `memmove`)
    let leaf_blocks = |r: NodeRef, out: &mut [Block]| {
        let ps = range(r);
        let mut k = 0;
        for kind_tri in [true, false] {
            let mut lane = 0;
            for id in ps
                .iter()
                .map(Prim::id)
                .filter(|&id| (id < n_tri) == kind_tri)
            {
                if lane == LANES {
                    k += 1;
                    lane = 0;
                }
                let b = &mut out[k];
                if kind_tri {
                    let mesh = tri_offsets.partition_point(|&o| o <= id) - 1;
                    let t = shapes.meshes[mesh].triangle((id - tri_offsets[mesh]) as usize);
                    for (vi, p) in [t.a, t.b, t.c].into_iter().enumerate() {
                        for axis in 0..3 {
                            b.v[vi][axis][lane] = p[axis];
                        }
                    }
                } else {
                    let Shape::Sphere(s) = shapes.analytic[(id - n_tri) as usize].shape else {
                        unreachable!("only spheres are put in the tree");
                    };
                    for axis in 0..3 {
                        b.v[0][axis][lane] = s.center[axis];
                    }
                    b.v[1][0][lane] = s.radius;
                }
                b.ids[lane] = id;
                lane += 1;
            }
            if lane > 0 {
                k += 1;
            }
        }
        debug_assert_eq!(k, out.len());
    };
    if is_leaf(root) {
        let (t, sp) = count(root);
        let mut blocks = vec![Block::EMPTY; t + sp];
        leaf_blocks(root, &mut blocks);
        return (nodes, blocks, leaf_ref(0, t, sp));
    }
    // blocks of each node's leaves, and where they start
    let per_node: Vec<usize> = nodes
        .par_iter()
        .map(|n| {
            n.child
                .iter()
                .filter(|&&c| is_leaf(c))
                .map(|&c| {
                    let (t, sp) = count(c);
                    t + sp
                })
                .sum()
        })
        .collect();
    let total: usize = per_node.iter().sum();
    // each node fills its own slice of the final array (no intermediate copies)
    let mut blocks = memory::vec_with_huge_pages(total);
    // cleared in parallel, so that the page faults of first touch are shared out too
    // (sphere_4m: 167 MB of blocks, this phase 87-96 -> 77-79 ms at best, 2 threads)
    blocks.par_extend((0..total).into_par_iter().map(|_| Block::EMPTY));
    let mut slices: Vec<(&mut [Block], usize)> = Vec::with_capacity(nodes.len());
    let mut rest = blocks.as_mut_slice();
    let mut first = 0;
    for &k in &per_node {
        let (head, tail) = rest.split_at_mut(k);
        slices.push((head, first));
        rest = tail;
        first += k;
    }
    nodes
        .par_iter_mut()
        .zip(slices.into_par_iter())
        .for_each(|(n, (out, first))| {
            let mut at = 0;
            for c in n.child.iter_mut() {
                if !is_leaf(*c) {
                    if *c != EMPTY {
                        *c = node_ref(*c as usize);
                    }
                    continue;
                }
                let (t, sp) = count(*c);
                leaf_blocks(*c, &mut out[at..at + t + sp]);
                *c = leaf_ref(first + at, t, sp);
                at += t + sp;
            }
        });
    (nodes, blocks, node_ref(root as usize))
}

#[cfg(test)]
mod tests {
    use super::super::bvh::{leaf_parts, node_index, INVALID, NODE_REF_SCALE};
    use super::*;
    use crate::shapes::{Sphere, TriangleMesh, WithMaterial};

    /// A deterministic scene of `n` small random triangles in two meshes and `n / 10` spheres.
    fn random_shapes(n: usize) -> Shapes {
        let mut state = 0x9e37_79b9_7f4a_7c15u64;
        let mut next = move || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (state >> 40) as f32 / (1u64 << 24) as f32
        };
        let mut mesh = |count: usize| {
            let mut positions = Vec::new();
            for _ in 0..count {
                let c = Vec3::new(next(), next(), next()) * 10.0;
                for _ in 0..3 {
                    positions.push(c + Vec3::new(next(), next(), next()) * 0.3);
                }
            }
            TriangleMesh::soup(positions, 0)
        };
        let meshes = vec![mesh(n / 2), mesh(n - n / 2)];
        let analytic = (0..n / 10)
            .map(|_| WithMaterial {
                shape: Sphere::new(Vec3::new(next(), next(), next()) * 10.0, 0.1 + next()).into(),
                material: 0,
            })
            .collect();
        Shapes {
            meshes,
            analytic,
            ..Shapes::default()
        }
    }

    /// The default tree is the empty one: no hits, and no node followed (a derived default
    /// had root 0, a node that does not exist).
    #[test]
    fn the_default_tree_is_empty() {
        let bvh = Bvh::default();
        assert_eq!(bvh.root, EMPTY);
        let ray = crate::geometry::Ray::new(Vec3::ZERO, Vec3::X);
        assert!(bvh.intersect(&Shapes::default(), &ray).is_none());
        assert!(!bvh.occluded(&Shapes::default(), &ray));
    }

    /// The traversal follows inner references without bounds checks (`bvh_traverse::node`):
    /// every one must be `node_ref` of a node of the tree, each node reached once, every box
    /// must hold what lies below it, and every primitive must sit in exactly one leaf lane.
    #[test]
    fn references_boxes_and_leaves_are_consistent() {
        for n in [1usize, 7, 300, 20_000] {
            let shapes = random_shapes(n);
            let bvh = build(&shapes);
            let n_tri = *bvh.tri_offsets.last().unwrap() as usize;
            let mut seen_nodes = vec![false; bvh.nodes.len()];
            let mut seen_prims = vec![0u32; n_tri + shapes.analytic.len()];
            // (reference, the box its parent gives it)
            let mut stack = vec![(bvh.root, None::<Aabb>)];
            while let Some((r, parent_box)) = stack.pop() {
                if r & LEAF_BIT == 0 {
                    let bytes = r as usize * NODE_REF_SCALE;
                    assert_eq!(bytes % std::mem::size_of::<WideNode>(), 0, "{r}");
                    let i = node_index(r);
                    assert!(i < bvh.nodes.len() && !seen_nodes[i], "node {i}");
                    seen_nodes[i] = true;
                    let node = &bvh.nodes[i];
                    for k in 0..WIDTH {
                        if node.child[k] == EMPTY {
                            continue;
                        }
                        let b = node.child_box(k);
                        if let Some(p) = parent_box {
                            assert!(p.union(b) == p, "a child box outside its parent's");
                        }
                        stack.push((node.child[k], Some(b)));
                    }
                    continue;
                }
                let (first, nt, ns) = leaf_parts(r);
                assert!(first + nt + ns <= bvh.blocks.len() && nt + ns > 0);
                for (k, block) in bvh.blocks[first..first + nt + ns].iter().enumerate() {
                    for lane in 0..LANES {
                        let id = block.ids[lane];
                        if id == INVALID {
                            continue;
                        }
                        seen_prims[id as usize] += 1;
                        let points: Vec<Vec3> = if k < nt {
                            (0..3)
                                .map(|v| {
                                    let a = block.v[v];
                                    Vec3::new(a[0][lane], a[1][lane], a[2][lane])
                                })
                                .collect()
                        } else {
                            let c = Vec3::new(
                                block.v[0][0][lane],
                                block.v[0][1][lane],
                                block.v[0][2][lane],
                            );
                            let rad = Vec3::splat(block.v[1][0][lane]);
                            vec![c - rad, c + rad]
                        };
                        if let Some(p) = parent_box {
                            let b = Aabb::from_points(&points);
                            assert!(p.union(b) == p, "a primitive outside its leaf's box");
                        }
                    }
                }
            }
            assert!(seen_nodes.iter().all(|&s| s), "every node reached");
            assert!(seen_prims.iter().all(|&c| c == 1), "every primitive once");
        }
    }

    /// `fill_free_slots`: a node with a free slot has no leaf of more than two blocks'
    /// worth of primitives, while full nodes do keep such leaves (so the test sees both).
    #[test]
    fn free_slots_hold_no_three_block_leaf() {
        let prims_of = |bvh: &Bvh, r: NodeRef| {
            let (first, nt, ns) = leaf_parts(r);
            bvh.blocks[first..first + nt + ns]
                .iter()
                .flat_map(|b| b.ids)
                .filter(|&id| id != INVALID)
                .count()
        };
        let mut large_leaves = 0;
        for n in [12usize, 40, 300, 20_000] {
            let bvh = build(&random_shapes(n));
            for node in &bvh.nodes {
                let used: Vec<NodeRef> =
                    node.child.iter().copied().filter(|&c| c != EMPTY).collect();
                for &c in used.iter().filter(|&&c| c & LEAF_BIT != 0) {
                    let count = prims_of(&bvh, c);
                    if used.len() < WIDTH {
                        assert!(
                            count <= 2 * LANES,
                            "n = {n}: a leaf of {count} beside a free slot"
                        );
                    } else if count > 2 * LANES {
                        large_leaves += 1;
                    }
                }
            }
        }
        assert!(
            large_leaves > 0,
            "no leaf of three blocks anywhere: the test saw nothing"
        );
    }
}
