//! Traversing the wide BVH with one ray: all `WIDTH` child boxes of a node are tested at once,
//! the children hit are visited nearest first (the others wait on a fixed-size stack with
//! their entry distance, and are skipped when a closer hit has been found meanwhile), and
//! leaves are tested a block of four triangles at a time with the watertight test (SSE
//! intrinsics, and two blocks of a leaf in one AVX pass; both give the same bits as the
//! portable version, which a unit test checks).
//!
//! The code is written over fixed-size arrays so that LLVM turns every per-child and
//! per-lane loop into vector instructions: SSE2 everywhere on x86_64, and AVX2 + FMA where the
//! CPU has them (`is_x86_feature_detected!` at build time selects a copy of the same code
//! compiled with `#[target_feature]`; the choice is one predictable branch per ray, no dynamic
//! dispatch). Other architectures get the same portable code.
//!
//! The slab test is robust in the sense of T. Ize, "Robust BVH Ray Traversal", JCGT 2(2),
//! 2013: the exit distance is enlarged (by 1 + 2 gamma(5), see `ROBUST`, and the rounding of
//! o / d covered as `BoxRay` says) so that rounding never makes a ray miss a box it touches,
//! which the watertight triangle test needs to stay watertight. The AVX2 copies compare the
//! slab distances as the signed integers of their bits, as Embree does: the same boxes, with
//! one-cycle maxima and minima instead of four-cycle ones (`BoxRay::general` says for which
//! rays that holds).

use super::bvh::{
    leaf_parts, node_index, Block, Bvh, BvhHit, NodeRef, Simd, WideNode, INVALID, LANES, LEAF_BIT,
    NODE_REF_SCALE, WIDTH,
};
use super::bvh_build::MAX_DEPTH;
use super::watertight::{edges_f64, gamma, WatertightRay};
use crate::geometry::Ray;
use crate::shapes::{Shapes, Sphere};
use glam::{Vec3, Vec3A};

/// Stack entries: at most WIDTH - 1 children wait per level.
pub(super) const STACK: usize = MAX_DEPTH * (WIDTH - 1) + 1;

/// The far slabs' reciprocal is the near one times this, 1 + 2 gamma(5), gamma(n) = n u /
/// (1 - n u), u = 2^-24. Ize (2013) and pbrt-v4 (`Bounds3::IntersectP`) multiply each far
/// distance by 1 + 2 gamma(3) to cover the three roundings of (b - o) / d on either side.
/// Here a near distance has two relative roundings (fl(1/d) and the fused multiply-add, see
/// [`BoxRay`]) and a far one three (also fl(inv R)), and (1 + 2 gamma(5)) (1 - gamma(3)) >=
/// 1 + gamma(2) covers them. Scaling 1/d once per ray takes a multiply, and a step of the
/// dependency chain, out of every node visit.
pub(super) const ROBUST: f32 =
    1.0 + 2.0 * (5.0 * f32::EPSILON * 0.5) / (1.0 - 5.0 * f32::EPSILON * 0.5);

/// The traversal stack: a fixed array on the call stack, not initialised (zeroing 4 KiB a
/// ray costs more than a shallow traversal). Only slots below the stack pointer are read,
/// and each was written before; the bound `STACK` holds by `MAX_DEPTH` (checked anyway).
pub(super) struct Stack<T: Copy> {
    slots: [std::mem::MaybeUninit<T>; STACK],
}

impl<T: Copy> Stack<T> {
    #[inline(always)]
    pub(super) fn new() -> Self {
        Stack {
            slots: [const { std::mem::MaybeUninit::uninit() }; STACK],
        }
    }

    #[inline(always)]
    pub(super) fn set(&mut self, i: usize, v: T) {
        self.slots[i] = std::mem::MaybeUninit::new(v);
    }

    /// # Panics
    /// Out of bounds. Reading a slot never written would be undefined: callers never do.
    #[inline(always)]
    pub(super) fn get(&self, i: usize) -> T {
        // SAFETY: `self.slots[i]` is bounds-checked. The traversals (`intersect_from`,
        // `occluded_from`, and `intersect8_impl` and `occluded8_impl` in `bvh_packet`) read
        // only slots below their stack pointer `sp`, and every slot below `sp` has been
        // written: a push is `set(sp, ..)` then `sp += 1`, and the insertion sorts read slots
        // below `sp` and write slots up to `sp` before that increment. So slot `i` holds an
        // initialised `T`. `get` is a safe function: this rests on those callers, unchecked.
        unsafe { self.slots[i].assume_init() }
    }
}

#[inline(always)]
fn fmin(a: f32, b: f32) -> f32 {
    if a < b {
        a
    } else {
        b
    }
}

#[inline(always)]
fn fmax(a: f32, b: f32) -> f32 {
    if a > b {
        a
    } else {
        b
    }
}

/// The per-ray constants of the slab test.
///
/// A slab distance is one fused multiply-add, t = b inv - c with c = o inv, instead of
/// (b - o) inv: one instruction and one step of the dependency chain less per plane (six
/// a node). The price is the rounding of c = fl(o inv), an absolute error of up to
/// u |o inv| that (b - o) inv does not have. It is covered per axis by moving c by 4u |c|
/// towards the conservative side, smaller near distances and larger far ones, which
/// widens every box by a few ulps of the ray origin's coordinates on that axis. (On an
/// axis where the direction is ~0 and inv = 1e18, that is still a few ulps of the origin,
/// not of t: a box face within them of the origin counts as containing it.) The relative
/// roundings, fl(inv), fl(inv R) and the FMA's own, are those `ROBUST` covers.
#[derive(Clone, Copy)]
pub(super) struct BoxRay {
    pub(super) inv: Vec3A,
    /// `inv * ROBUST`, for the far slabs.
    pub(super) inv_far: Vec3A,
    /// o inv, moved up by its rounding error bound: near distances b inv - c_near are never
    /// above the exact ones.
    pub(super) c_near: Vec3A,
    /// o inv_far, moved down: far distances b inv_far - c_far are never below.
    pub(super) c_far: Vec3A,
    /// Plane index (into `WideNode::bounds`) of the near and far slab on each axis.
    pub(super) near: [usize; 3],
    far: [usize; 3],
    pub(super) t_min: f32,
    /// The axes on which the direction is (nearly) 0, where the ray keeps its coordinate:
    /// see [`BoxRay::hit_parallel`].
    parallel: [bool; 3],
    /// A direction parallel to an axis, or a `t_min` that is not +0 or above: such rays take
    /// [`BoxRay::hit_parallel`], whose maxima and minima are floating-point ones. All others
    /// may compare distances as the signed integers of their bits, as Embree's AVX2 node
    /// test does (its `maxi`/`mini`): where one of two floats is +0 or above, that order is
    /// the floats' order, and the entry distance is a maximum that includes `t_min` >= +0.
    /// Where an exit distance is negative the integer minimum may be another negative one
    /// than the float minimum, but any negative one is below the entry distance, so the box
    /// is missed either way.
    general: bool,
    origin: Vec3A,
}

impl BoxRay {
    /// In 4-wide vectors (`Vec3A`): for coherent rays, most of which leave the tree after a
    /// node or two, this setup is a large part of a ray's cost.
    #[inline(always)]
    pub(super) fn new(ray: &Ray) -> Self {
        // a zero component would give 0 * inf = NaN at a slab through the origin; a tiny one
        // gives the same boxes (as Embree does)
        let tiny = Vec3A::splat(1e-18);
        let dir = Vec3A::from(ray.dir);
        let small = dir.abs().cmplt(tiny);
        let d = Vec3A::select(small, tiny.copysign(dir), dir);
        let inv = d.recip();
        let negative = inv.is_negative_bitmask() as usize;
        let near = [0, 1, 2].map(|a| a + 3 * ((negative >> a) & 1));
        let inv_far = inv * ROBUST;
        // 4u = 2 f32::EPSILON; after the addition's own rounding at least 2.9u |c| remains,
        // more than the u |c| (1 + u) the product may be off
        let slack = |c: Vec3A| c.abs() * (2.0 * f32::EPSILON);
        let origin = Vec3A::from(ray.origin);
        let c = origin * inv;
        let cf = origin * inv_far;
        let parallel = small.bitmask() as usize;
        BoxRay {
            inv,
            inv_far,
            c_near: c + slack(c),
            c_far: cf - slack(cf),
            near,
            far: near.map(|p| (p + 3) % 6),
            t_min: ray.t_min,
            parallel: [0, 1, 2].map(|a| (parallel >> a) & 1 != 0),
            general: parallel != 0 || !(ray.t_min >= 0.0 && ray.t_min.is_sign_positive()),
            origin,
        }
    }

    /// [`BoxRay::hit`] with AVX2 and FMA intrinsics: the same slab distances, their maxima,
    /// minima and comparison on integers (for the rays that are not `general`, which gives
    /// the same boxes), and the mask straight from `vmovmskps` (LLVM builds it from the bools
    /// with a chain of packs). The integer steps took 6% more closest and 5-10% more any
    /// hits a second on the dragon (`bench/ab.py rays 5`).
    ///
    /// # Safety
    /// The CPU must have AVX2 and FMA. Not itself a `#[target_feature]` function so that it
    /// can be inlined (always) into the AVX2 copies of the traversal, whose features it uses.
    #[cfg(target_arch = "x86_64")]
    #[inline(always)]
    unsafe fn hit_avx(&self, node: &WideNode, t_max: f32) -> (u32, [f32; WIDTH]) {
        use std::arch::x86_64::*;
        const _: () = assert!(WIDTH == 8, "the AVX slab test is for 8-wide nodes");
        let b = &node.bounds;
        // SAFETY: the caller guarantees AVX (this function's contract), which the loads need.
        // Each row `b[p]` (p = `near[a]` or `far[a]`, all < 6; the index is checked) is 8 f32
        // at a 32-byte aligned address: `WideNode` is `repr(C, align(32))` with `bounds`
        // first, and a row is 32 bytes. So every aligned 256-bit load is in bounds.
        let (nx, ny, nz, fx, fy, fz) = unsafe {
            (
                _mm256_load_ps(b[self.near[0]].as_ptr()),
                _mm256_load_ps(b[self.near[1]].as_ptr()),
                _mm256_load_ps(b[self.near[2]].as_ptr()),
                _mm256_load_ps(b[self.far[0]].as_ptr()),
                _mm256_load_ps(b[self.far[1]].as_ptr()),
                _mm256_load_ps(b[self.far[2]].as_ptr()),
            )
        };
        // SAFETY: the caller guarantees AVX2 and FMA (this function's contract), all that
        // these intrinsics need; they work on registers only.
        let (missed, t0) = unsafe {
            let s = _mm256_set1_ps;
            let x0 = _mm256_fmsub_ps(nx, s(self.inv.x), s(self.c_near.x));
            let y0 = _mm256_fmsub_ps(ny, s(self.inv.y), s(self.c_near.y));
            let z0 = _mm256_fmsub_ps(nz, s(self.inv.z), s(self.c_near.z));
            let x1 = _mm256_fmsub_ps(fx, s(self.inv_far.x), s(self.c_far.x));
            let y1 = _mm256_fmsub_ps(fy, s(self.inv_far.y), s(self.c_far.y));
            let z1 = _mm256_fmsub_ps(fz, s(self.inv_far.z), s(self.c_far.z));
            // the maxima, minima and the comparison on the distances' bits as signed integers
            // (see `BoxRay::general`): one cycle each instead of four on the chain of
            // dependent steps from a node to the next
            let i = _mm256_castps_si256;
            let t0 = _mm256_max_epi32(
                _mm256_max_epi32(i(x0), i(y0)),
                _mm256_max_epi32(i(z0), _mm256_set1_epi32(self.t_min.to_bits() as i32)),
            );
            let t1 = _mm256_min_epi32(
                _mm256_min_epi32(i(x1), i(y1)),
                _mm256_min_epi32(i(z1), _mm256_set1_epi32(t_max.to_bits() as i32)),
            );
            let missed = _mm256_movemask_ps(_mm256_castsi256_ps(_mm256_cmpgt_epi32(t0, t1))) as u32;
            (missed, t0)
        };
        let mut t_near = [0.0f32; WIDTH];
        // SAFETY: AVX by the caller's guarantee; an unaligned store of 8 f32 into `t_near`,
        // a local array of `WIDTH` = 8 f32.
        unsafe { _mm256_storeu_ps(t_near.as_mut_ptr(), _mm256_castsi256_ps(t0)) };
        (!missed & 0xff, t_near)
    }

    /// The slab test with the AVX version where `AVX` (checked by the caller), else the
    /// portable one.
    #[inline(always)]
    fn hit_with<const AVX: bool>(&self, node: &WideNode, t_max: f32) -> (u32, [f32; WIDTH]) {
        if self.general {
            return self.hit_parallel(node, t_max);
        }
        #[cfg(target_arch = "x86_64")]
        if AVX {
            // SAFETY: `hit_avx` needs AVX2 and FMA. `AVX` is true only in the traversal
            // inlined into the `#[target_feature(enable = "avx2,fma", ..)]` copies
            // (`intersect_avx2` and the others of `traversal_copy!`, and those of
            // `bvh_packet`'s `packet_copy!`), which `closest`, `any`, `intersect8` and
            // `occluded8` call only where `bvh.simd` is `Avx2` or `Avx512`, that is where
            // `Simd::detect` found avx2 and fma with `is_x86_feature_detected!`.
            return unsafe { self.hit_avx(node, t_max) };
        }
        self.hit(node, t_max)
    }

    /// [`BoxRay::hit`] for a ray parallel to one or two axes (a direction component of 0, as
    /// an axis-aligned camera or shadow ray has): on such an axis the ray stays at its
    /// origin's coordinate, so a box contains it on that axis exactly where min <= o <= max,
    /// whatever t. The clamped direction (1e-18, with the sign of the 0) that the other
    /// paths use for it would move the ray off a box face it lies in, and a ray through
    /// the edge or vertex of a mesh on that face, which the watertight test hits, would lose
    /// the box (`rays_along_the_faces_of_a_flat_box` in the tests). Other axes as in `hit`.
    /// One predictable branch a node for all other rays.
    #[inline(always)]
    fn hit_parallel(&self, node: &WideNode, t_max: f32) -> (u32, [f32; WIDTH]) {
        let b = &node.bounds;
        let (inv, inv_far, c, cf) = (self.inv, self.inv_far, self.c_near, self.c_far);
        let mut t_near = [0.0f32; WIDTH];
        let mut mask = 0u32;
        for i in 0..WIDTH {
            let (mut t0, mut t1) = (self.t_min, t_max);
            for a in 0..3 {
                if self.parallel[a] {
                    // false for the empty box (+inf, -inf) of an unused slot
                    let o = self.origin[a];
                    if !(b[a][i] <= o && o <= b[a + 3][i]) {
                        t0 = f32::INFINITY;
                    }
                } else {
                    t0 = fmax(t0, b[self.near[a]][i].mul_add(inv[a], -c[a]));
                    t1 = fmin(t1, b[self.far[a]][i].mul_add(inv_far[a], -cf[a]));
                }
            }
            t_near[i] = t0;
            mask |= ((t0 <= t1) as u32) << i;
        }
        (mask, t_near)
    }

    /// Entry distances of the children and the mask of those entered before `t_max`.
    #[inline(always)]
    fn hit(&self, node: &WideNode, t_max: f32) -> (u32, [f32; WIDTH]) {
        let b = &node.bounds;
        let (nx, ny, nz) = (&b[self.near[0]], &b[self.near[1]], &b[self.near[2]]);
        let (fx, fy, fz) = (&b[self.far[0]], &b[self.far[1]], &b[self.far[2]]);
        let (inv, inv_far, c, cf) = (self.inv, self.inv_far, self.c_near, self.c_far);
        let mut t_near = [0.0f32; WIDTH];
        let mut hit = [false; WIDTH];
        for i in 0..WIDTH {
            // `mul_add` is the same fused operation as the AVX2 copies' `vfmsub` (one
            // rounding), so every copy finds the same boxes; in hardware wherever there
            // is FMA (every x86_64 CPU with AVX2 takes the AVX2 copy)
            let x0 = nx[i].mul_add(inv.x, -c.x);
            let y0 = ny[i].mul_add(inv.y, -c.y);
            let z0 = nz[i].mul_add(inv.z, -c.z);
            let x1 = fx[i].mul_add(inv_far.x, -cf.x);
            let y1 = fy[i].mul_add(inv_far.y, -cf.y);
            let z1 = fz[i].mul_add(inv_far.z, -cf.z);
            let t0 = fmax(fmax(x0, y0), fmax(z0, self.t_min));
            let t1 = fmin(fmin(x1, y1), fmin(z1, t_max));
            t_near[i] = t0;
            hit[i] = t0 <= t1;
        }
        let mut mask = 0u32;
        for (i, &h) in hit.iter().enumerate() {
            mask |= (h as u32) << i;
        }
        (mask, t_near)
    }
}

/// The inner node `r`, at byte `NODE_REF_SCALE r` of the nodes (see
/// [`super::bvh::NODE_REF_SCALE`]), without a bounds check.
#[inline(always)]
pub(super) fn node(bvh: &Bvh, r: NodeRef) -> &WideNode {
    debug_assert!(node_index(r) < bvh.nodes.len());
    // SAFETY: the callers pass only `bvh.root` or a child reference read from one of
    // `bvh`'s nodes, and only with `LEAF_BIT` clear, and every inner reference in a tree is
    // `node_ref(i)` of one of its nodes i < `nodes.len()`: the builder makes no other, and
    // the fields are private to the crate, which changes them nowhere else. So the byte
    // offset `NODE_REF_SCALE r` is `i * size_of::<WideNode>()`, and the pointer, inside the
    // nodes' allocation (`add` stays in bounds), is node i's, aligned and initialised, and
    // borrowed from `bvh` for the returned lifetime. (`node` is a safe function: an arbitrary
    // `r` would be undefined behaviour; this rests on its callers, as the debug_assert says.)
    unsafe {
        &*(bvh.nodes.as_ptr() as *const u8)
            .add(r as usize * NODE_REF_SCALE)
            .cast::<WideNode>()
    }
}

/// Asks the memory system for the node or leaf blocks that `r` names, so that the misses of
/// all the children a ray enters overlap (a traversal is a chain of dependent loads, and
/// incoherent rays miss the cache at nearly every step). Embree prefetches the same way.
///
/// Without branches: the address is a select between the node and the leaf, and a fixed
/// five lines from its start plus the line of its last byte are asked for (a node is 224
/// bytes, a leaf one to three 160-byte blocks; for a one-block leaf the last lines are the
/// next leaf's, which DFS order makes likely to be wanted soon anyway). A loop over the
/// lines the object spans ended after a varying count, and mispredicted.
#[inline(always)]
pub(super) fn prefetch(bvh: &Bvh, r: NodeRef) {
    #[cfg(target_arch = "x86_64")]
    {
        use std::arch::x86_64::{_mm_prefetch, _MM_HINT_T0};
        let (first, nt, ns) = leaf_parts(r);
        let leaf = r & LEAF_BIT != 0;
        let (p, bytes) = if leaf {
            (
                bvh.blocks.as_ptr().wrapping_add(first) as *const i8,
                (nt + ns) * std::mem::size_of::<Block>(),
            )
        } else {
            (
                (bvh.nodes.as_ptr() as *const i8).wrapping_add(r as usize * NODE_REF_SCALE),
                std::mem::size_of::<WideNode>(),
            )
        };
        // SAFETY: `_mm_prefetch` needs SSE, part of the x86_64 baseline. A prefetch is only
        // a hint: it never faults and reads nothing for the program, whatever the address;
        // the addresses are made with `wrapping_add` (no in-bounds requirement) and are
        // never dereferenced.
        unsafe {
            _mm_prefetch::<_MM_HINT_T0>(p);
            _mm_prefetch::<_MM_HINT_T0>(p.wrapping_add(64));
            _mm_prefetch::<_MM_HINT_T0>(p.wrapping_add(128));
            _mm_prefetch::<_MM_HINT_T0>(p.wrapping_add(192));
            _mm_prefetch::<_MM_HINT_T0>(p.wrapping_add(256));
            _mm_prefetch::<_MM_HINT_T0>(p.wrapping_add(bytes.max(1) - 1));
        }
    }
    #[cfg(not(target_arch = "x86_64"))]
    let _ = (bvh, r);
}

/// The watertight test of four triangles: per lane the distance, the barycentrics and
/// whether it is a hit in (t_min, t_max]. The portable version, one lane after the other
/// (LLVM vectorises little of it: the axis permutation is per ray); x86_64 uses
/// [`triangles4_sse`], which computes the same, bit for bit.
#[inline(always)]
#[cfg_attr(target_arch = "x86_64", allow(dead_code))]
fn triangles4_portable(b: &Block, wr: &WatertightRay) -> Lanes {
    let (kx, ky, kz) = (wr.kx, wr.ky, wr.kz);
    let (ox, oy, oz) = (wr.origin[kx], wr.origin[ky], wr.origin[kz]);
    let mut px = [[0.0f32; LANES]; 3];
    let mut py = [[0.0f32; LANES]; 3];
    let mut pz = [[0.0f32; LANES]; 3];
    for vi in 0..3 {
        let v = &b.v[vi];
        let (vx, vy, vz) = (&v[kx], &v[ky], &v[kz]);
        for l in 0..LANES {
            let z = vz[l] - oz;
            px[vi][l] = (vx[l] - ox) - wr.sx * z;
            py[vi][l] = (vy[l] - oy) - wr.sy * z;
            pz[vi][l] = z;
        }
    }
    let mut eu = [0.0f32; LANES];
    let mut ev = [0.0f32; LANES];
    let mut ew = [0.0f32; LANES];
    let mut zero = [false; LANES];
    for l in 0..LANES {
        let (ax, ay) = (px[0][l], py[0][l]);
        let (bx, by) = (px[1][l], py[1][l]);
        let (cx, cy) = (px[2][l], py[2][l]);
        eu[l] = cx * by - cy * bx;
        ev[l] = ax * cy - ay * cx;
        ew[l] = bx * ay - by * ax;
        zero[l] = (eu[l] == 0.0) | (ev[l] == 0.0) | (ew[l] == 0.0);
    }
    if zero.iter().any(|&z| z) {
        for l in 0..LANES {
            if zero[l] {
                [eu[l], ev[l], ew[l]] = edges_f64(
                    [px[0][l], py[0][l]],
                    [px[1][l], py[1][l]],
                    [px[2][l], py[2][l]],
                );
            }
        }
    }
    let mut ok = [false; LANES];
    let mut t_s = [0.0f32; LANES];
    let mut abs_det = [0.0f32; LANES];
    let mut det = [0.0f32; LANES];
    for l in 0..LANES {
        let neg = (eu[l] < 0.0) | (ev[l] < 0.0) | (ew[l] < 0.0);
        let pos = (eu[l] > 0.0) | (ev[l] > 0.0) | (ew[l] > 0.0);
        det[l] = eu[l] + ev[l] + ew[l];
        // t |det|, and |det|: the sign of det moved over (see `WatertightRay::finish`)
        let s = wr.sz * (eu[l] * pz[0][l] + ev[l] * pz[1][l] + ew[l] * pz[2][l]);
        let neg_det = det[l] < 0.0;
        t_s[l] = if neg_det { -s } else { s };
        abs_det[l] = if neg_det { -det[l] } else { det[l] };
        ok[l] = !(neg & pos)
            & (det[l] != 0.0)
            & (t_s[l] > wr.t_min * abs_det[l])
            & (t_s[l] <= wr.t_max * abs_det[l]);
    }
    // the error bound and the distance only where there is a hit at all (most block tests
    // find none)
    let mut t = [0.0f32; LANES];
    if ok.iter().any(|&o| o) {
        for l in 0..LANES {
            let max_x = px[0][l].abs().max(px[1][l].abs()).max(px[2][l].abs());
            let max_y = py[0][l].abs().max(py[1][l].abs()).max(py[2][l].abs());
            let dt = wr.t_error_scaled(
                eu[l], ev[l], ew[l], max_x, max_y, pz[0][l], pz[1][l], pz[2][l],
            );
            ok[l] &= t_s[l] > dt;
            t[l] = t_s[l] / abs_det[l];
        }
    }
    let mut mask = 0u32;
    for (l, &o) in ok.iter().enumerate() {
        mask |= (o as u32) << l;
    }
    Lanes {
        mask,
        t,
        ev,
        ew,
        det,
    }
}

/// [`triangles4_portable`] with SSE intrinsics (baseline on x86_64; VEX-encoded inside the
/// AVX2 copies of the traversal): each of the nine vertex coordinate rows of the block is one
/// aligned load, and every step one instruction for the four lanes. The operations and their
/// order are exactly those of the portable version (no FMA: the edge functions must round the
/// same way in the two triangles sharing an edge, which keeps the test watertight), so both
/// give the same bits.
///
/// Profiles of the portable version showed scalar loads and shuffles, since LLVM cannot
/// vectorise across the per-ray axis permutation.
#[cfg(target_arch = "x86_64")]
#[inline(always)]
fn triangles4_sse(b: &Block, wr: &WatertightRay) -> Lanes {
    use std::arch::x86_64::*;
    const _: () = assert!(LANES == 4, "the SSE triangle test is for blocks of four");
    // SAFETY: SSE and SSE2, all these intrinsics need, are part of the x86_64 baseline. Each
    // aligned load reads a row `b.v[vertex][axis]` (indices < 3: `kx`, `ky`, `kz` are a
    // permutation of 0, 1, 2; the indexing is checked anyway), four f32 at a 16-byte aligned
    // address: `Block` is `repr(C, align(16))` with `v` first and rows of 16 bytes. The
    // unaligned stores write four f32 each into `out.t`, `out.ev`, `out.ew`, `out.det`,
    // local arrays of `LANES` = 4 f32.
    unsafe {
        let (kx, ky, kz) = (wr.kx, wr.ky, wr.kz);
        let ox = _mm_set1_ps(wr.origin[kx]);
        let oy = _mm_set1_ps(wr.origin[ky]);
        let oz = _mm_set1_ps(wr.origin[kz]);
        let sx = _mm_set1_ps(wr.sx);
        let sy = _mm_set1_ps(wr.sy);
        let vert = |vi: usize| {
            let v = &b.v[vi];
            let z = _mm_sub_ps(_mm_load_ps(v[kz].as_ptr()), oz);
            let x = _mm_sub_ps(
                _mm_sub_ps(_mm_load_ps(v[kx].as_ptr()), ox),
                _mm_mul_ps(sx, z),
            );
            let y = _mm_sub_ps(
                _mm_sub_ps(_mm_load_ps(v[ky].as_ptr()), oy),
                _mm_mul_ps(sy, z),
            );
            (x, y, z)
        };
        let (ax, ay, az) = vert(0);
        let (bx, by, bz) = vert(1);
        let (cx, cy, cz) = vert(2);
        let mut eu = _mm_sub_ps(_mm_mul_ps(cx, by), _mm_mul_ps(cy, bx));
        let mut ev = _mm_sub_ps(_mm_mul_ps(ax, cy), _mm_mul_ps(ay, cx));
        let mut ew = _mm_sub_ps(_mm_mul_ps(bx, ay), _mm_mul_ps(by, ax));
        let zero = _mm_setzero_ps();
        let zero_mask = _mm_movemask_ps(_mm_or_ps(
            _mm_or_ps(_mm_cmpeq_ps(eu, zero), _mm_cmpeq_ps(ev, zero)),
            _mm_cmpeq_ps(ew, zero),
        ));
        if zero_mask != 0 {
            (eu, ev, ew) =
                edges_f64_lanes(zero_mask as u32, (ax, ay), (bx, by), (cx, cy), (eu, ev, ew));
        }
        let neg = _mm_or_ps(
            _mm_or_ps(_mm_cmplt_ps(eu, zero), _mm_cmplt_ps(ev, zero)),
            _mm_cmplt_ps(ew, zero),
        );
        let pos = _mm_or_ps(
            _mm_or_ps(_mm_cmpgt_ps(eu, zero), _mm_cmpgt_ps(ev, zero)),
            _mm_cmpgt_ps(ew, zero),
        );
        let det = _mm_add_ps(_mm_add_ps(eu, ev), ew);
        let sum = _mm_add_ps(
            _mm_add_ps(_mm_mul_ps(eu, az), _mm_mul_ps(ev, bz)),
            _mm_mul_ps(ew, cz),
        );
        // t |det| and |det|: the sign bit of det moved over to the scaled distance
        let sign = _mm_set1_ps(-0.0);
        let det_sign = _mm_and_ps(det, sign);
        let abs_det = _mm_andnot_ps(sign, det);
        let t_s = _mm_xor_ps(_mm_mul_ps(_mm_set1_ps(wr.sz), sum), det_sign);
        // `cmpneq` is true for NaN, as `!=` is; NaN lanes then fail the range test
        let ok = _mm_andnot_ps(
            _mm_and_ps(neg, pos),
            _mm_and_ps(
                _mm_cmpneq_ps(det, zero),
                _mm_and_ps(
                    _mm_cmpgt_ps(t_s, _mm_mul_ps(_mm_set1_ps(wr.t_min), abs_det)),
                    _mm_cmple_ps(t_s, _mm_mul_ps(_mm_set1_ps(wr.t_max), abs_det)),
                ),
            ),
        );
        let mut mask = _mm_movemask_ps(ok) as u32;
        let mut t = zero;
        // the error bound and the distance only where there is a hit at all (most block
        // tests find none)
        if mask != 0 {
            let abs = |x: __m128| _mm_andnot_ps(_mm_set1_ps(-0.0), x);
            let max3 =
                |a: __m128, b: __m128, c: __m128| _mm_max_ps(_mm_max_ps(abs(a), abs(b)), abs(c));
            let max_x = max3(ax, bx, cx);
            let max_y = max3(ay, by, cy);
            let max_z = _mm_mul_ps(max3(az, bz, cz), _mm_set1_ps(wr.sz.abs()));
            let g = |n: u32| _mm_set1_ps(gamma(n));
            let delta_z = _mm_mul_ps(g(3), max_z);
            let delta_x = _mm_mul_ps(g(5), _mm_add_ps(max_x, max_z));
            let delta_y = _mm_mul_ps(g(5), _mm_add_ps(max_y, max_z));
            let delta_e = _mm_mul_ps(
                _mm_set1_ps(2.0),
                _mm_add_ps(
                    _mm_add_ps(
                        _mm_mul_ps(_mm_mul_ps(g(2), max_x), max_y),
                        _mm_mul_ps(delta_y, max_x),
                    ),
                    _mm_mul_ps(delta_x, max_y),
                ),
            );
            let max_e = max3(eu, ev, ew);
            let num = _mm_add_ps(
                _mm_add_ps(
                    _mm_mul_ps(_mm_mul_ps(g(3), max_e), max_z),
                    _mm_mul_ps(delta_e, max_z),
                ),
                _mm_mul_ps(delta_z, max_e),
            );
            let dt = _mm_mul_ps(_mm_set1_ps(3.0), num);
            mask &= _mm_movemask_ps(_mm_cmpgt_ps(t_s, dt)) as u32;
            t = _mm_div_ps(t_s, abs_det);
        }
        let mut out = Lanes {
            mask,
            t: [0.0; LANES],
            ev: [0.0; LANES],
            ew: [0.0; LANES],
            det: [0.0; LANES],
        };
        _mm_storeu_ps(out.t.as_mut_ptr(), t);
        _mm_storeu_ps(out.ev.as_mut_ptr(), ev);
        _mm_storeu_ps(out.ew.as_mut_ptr(), ew);
        _mm_storeu_ps(out.det.as_mut_ptr(), det);
        out
    }
}

/// The edge functions of the lanes in `zero` recomputed in f64 ([`edges_f64`]), the others
/// kept: the rare path of [`triangles4_sse`], out of line.
#[cfg(target_arch = "x86_64")]
#[cold]
#[inline(never)]
fn edges_f64_lanes(
    zero: u32,
    a: (std::arch::x86_64::__m128, std::arch::x86_64::__m128),
    b: (std::arch::x86_64::__m128, std::arch::x86_64::__m128),
    c: (std::arch::x86_64::__m128, std::arch::x86_64::__m128),
    e: (
        std::arch::x86_64::__m128,
        std::arch::x86_64::__m128,
        std::arch::x86_64::__m128,
    ),
) -> (
    std::arch::x86_64::__m128,
    std::arch::x86_64::__m128,
    std::arch::x86_64::__m128,
) {
    use std::arch::x86_64::*;
    let arr = |x: __m128| {
        let mut o = [0.0f32; 4];
        // SAFETY: SSE is part of the x86_64 baseline; an unaligned store of four f32 into
        // `o`, a local array of four f32.
        unsafe { _mm_storeu_ps(o.as_mut_ptr(), x) };
        o
    };
    let (ax, ay, bx, by, cx, cy) = (arr(a.0), arr(a.1), arr(b.0), arr(b.1), arr(c.0), arr(c.1));
    let (mut eu, mut ev, mut ew) = (arr(e.0), arr(e.1), arr(e.2));
    for l in 0..4 {
        if zero & (1 << l) != 0 {
            [eu[l], ev[l], ew[l]] = edges_f64([ax[l], ay[l]], [bx[l], by[l]], [cx[l], cy[l]]);
        }
    }
    // SAFETY: SSE is part of the x86_64 baseline; unaligned loads of four f32 each from
    // `eu`, `ev`, `ew`, local arrays of four f32.
    unsafe {
        (
            _mm_loadu_ps(eu.as_ptr()),
            _mm_loadu_ps(ev.as_ptr()),
            _mm_loadu_ps(ew.as_ptr()),
        )
    }
}

/// The per-lane ray constants [`watertight8`] needs: 1 / d[kz] and its magnitude, and the
/// interval.
#[cfg(target_arch = "x86_64")]
pub(super) struct RayLanes8 {
    pub(super) sz: std::arch::x86_64::__m256,
    pub(super) abs_sz: std::arch::x86_64::__m256,
    pub(super) t_min: std::arch::x86_64::__m256,
    pub(super) t_max: std::arch::x86_64::__m256,
}

/// The watertight test (see [`triangles4_portable`]) of eight (ray, triangle) pairs from the
/// vertices a, b, c already in each ray's frame ((x, y) sheared, z unscaled): the lanes hit
/// (of those in `act`), and t, V, W, det. The one-ray test of two blocks
/// ([`triangles8_avx`], one ray in every lane) and the packet test (`bvh_packet`, one
/// triangle in every lane) both end in it, so they compute the same bits.
///
/// # Safety
/// The CPU must have AVX (inlined into the AVX2 copies of the traversals).
#[cfg(target_arch = "x86_64")]
#[inline(always)]
pub(super) unsafe fn watertight8(
    [ax, ay, az]: [std::arch::x86_64::__m256; 3],
    [bx, by, bz]: [std::arch::x86_64::__m256; 3],
    [cx, cy, cz]: [std::arch::x86_64::__m256; 3],
    ray: &RayLanes8,
    act: std::arch::x86_64::__m256,
) -> (
    u32,
    std::arch::x86_64::__m256,
    std::arch::x86_64::__m256,
    std::arch::x86_64::__m256,
    std::arch::x86_64::__m256,
) {
    use std::arch::x86_64::*;
    // SAFETY: the caller guarantees AVX (this function's contract), all that these
    // intrinsics need; they work on registers only.
    let (mut eu, mut ev, mut ew, zero) = unsafe {
        (
            _mm256_sub_ps(_mm256_mul_ps(cx, by), _mm256_mul_ps(cy, bx)),
            _mm256_sub_ps(_mm256_mul_ps(ax, cy), _mm256_mul_ps(ay, cx)),
            _mm256_sub_ps(_mm256_mul_ps(bx, ay), _mm256_mul_ps(by, ax)),
            _mm256_setzero_ps(),
        )
    };
    macro_rules! cmp0 {
        ($op:ident, $x:expr) => {
            _mm256_cmp_ps::<$op>($x, zero)
        };
    }
    // SAFETY: AVX by the caller's guarantee; registers only.
    let zero_mask = unsafe {
        _mm256_movemask_ps(_mm256_and_ps(
            _mm256_or_ps(
                _mm256_or_ps(cmp0!(_CMP_EQ_OQ, eu), cmp0!(_CMP_EQ_OQ, ev)),
                cmp0!(_CMP_EQ_OQ, ew),
            ),
            act,
        ))
    };
    if zero_mask != 0 {
        macro_rules! arr {
            ($x:expr) => {{
                let mut o = [0.0f32; 8];
                _mm256_storeu_ps(o.as_mut_ptr(), $x);
                o
            }};
        }
        // SAFETY: AVX by the caller's guarantee. Each `arr!` stores 8 f32 unaligned into its
        // local `o: [f32; 8]`, and the loads read 8 f32 each from `u`, `v`, `w`, local arrays
        // of 8 f32.
        unsafe {
            let (mut u, mut v, mut w) = (arr!(eu), arr!(ev), arr!(ew));
            patch_edges(
                zero_mask as u32,
                [arr!(ax), arr!(ay), arr!(bx), arr!(by), arr!(cx), arr!(cy)],
                [&mut u, &mut v, &mut w],
            );
            eu = _mm256_loadu_ps(u.as_ptr());
            ev = _mm256_loadu_ps(v.as_ptr());
            ew = _mm256_loadu_ps(w.as_ptr());
        }
    }
    // SAFETY: AVX by the caller's guarantee; registers only.
    unsafe {
        let neg = _mm256_or_ps(
            _mm256_or_ps(cmp0!(_CMP_LT_OQ, eu), cmp0!(_CMP_LT_OQ, ev)),
            cmp0!(_CMP_LT_OQ, ew),
        );
        let pos = _mm256_or_ps(
            _mm256_or_ps(cmp0!(_CMP_GT_OQ, eu), cmp0!(_CMP_GT_OQ, ev)),
            cmp0!(_CMP_GT_OQ, ew),
        );
        let det = _mm256_add_ps(_mm256_add_ps(eu, ev), ew);
        let sum = _mm256_add_ps(
            _mm256_add_ps(_mm256_mul_ps(eu, az), _mm256_mul_ps(ev, bz)),
            _mm256_mul_ps(ew, cz),
        );
        // t |det| and |det| (see `triangles4_sse`)
        let sign = _mm256_set1_ps(-0.0);
        let det_sign = _mm256_and_ps(det, sign);
        let abs_det = _mm256_andnot_ps(sign, det);
        let t_s = _mm256_xor_ps(_mm256_mul_ps(ray.sz, sum), det_sign);
        // NEQ_UQ is true for NaN, as `!=` is; NaN lanes then fail the range test
        let ok = _mm256_andnot_ps(
            _mm256_and_ps(neg, pos),
            _mm256_and_ps(
                _mm256_and_ps(_mm256_cmp_ps::<_CMP_NEQ_UQ>(det, zero), act),
                _mm256_and_ps(
                    _mm256_cmp_ps::<_CMP_GT_OQ>(t_s, _mm256_mul_ps(ray.t_min, abs_det)),
                    _mm256_cmp_ps::<_CMP_LE_OQ>(t_s, _mm256_mul_ps(ray.t_max, abs_det)),
                ),
            ),
        );
        let mut mask = _mm256_movemask_ps(ok) as u32;
        let mut t = zero;
        if mask != 0 {
            macro_rules! abs {
                ($x:expr) => {
                    _mm256_andnot_ps(sign, $x)
                };
            }
            macro_rules! max3 {
                ($a:expr, $b:expr, $c:expr) => {
                    _mm256_max_ps(_mm256_max_ps(abs!($a), abs!($b)), abs!($c))
                };
            }
            let max_x = max3!(ax, bx, cx);
            let max_y = max3!(ay, by, cy);
            let max_z = _mm256_mul_ps(max3!(az, bz, cz), ray.abs_sz);
            let (g2, g3, g5) = (
                _mm256_set1_ps(gamma(2)),
                _mm256_set1_ps(gamma(3)),
                _mm256_set1_ps(gamma(5)),
            );
            let delta_z = _mm256_mul_ps(g3, max_z);
            let delta_x = _mm256_mul_ps(g5, _mm256_add_ps(max_x, max_z));
            let delta_y = _mm256_mul_ps(g5, _mm256_add_ps(max_y, max_z));
            let delta_e = _mm256_mul_ps(
                _mm256_set1_ps(2.0),
                _mm256_add_ps(
                    _mm256_add_ps(
                        _mm256_mul_ps(_mm256_mul_ps(g2, max_x), max_y),
                        _mm256_mul_ps(delta_y, max_x),
                    ),
                    _mm256_mul_ps(delta_x, max_y),
                ),
            );
            let max_e = max3!(eu, ev, ew);
            let num = _mm256_add_ps(
                _mm256_add_ps(
                    _mm256_mul_ps(_mm256_mul_ps(g3, max_e), max_z),
                    _mm256_mul_ps(delta_e, max_z),
                ),
                _mm256_mul_ps(delta_z, max_e),
            );
            let dt = _mm256_mul_ps(_mm256_set1_ps(3.0), num);
            mask &= _mm256_movemask_ps(_mm256_cmp_ps::<_CMP_GT_OQ>(t_s, dt)) as u32;
            t = _mm256_div_ps(t_s, abs_det);
        }
        (mask, t, ev, ew, det)
    }
}

/// The watertight test of the eight triangles of two blocks at once with AVX (lanes 0..4 the
/// first block, 4..8 the second), for the leaves of two triangle blocks: the same operations
/// as [`triangles4_sse`] on 256-bit registers, so the same bits per lane, at about the cost
/// of one block. Each row is the two blocks' 16-byte rows joined (`vinsertf128`).
///
/// # Safety
/// The CPU must have AVX. Not itself a `#[target_feature]` function so that it can be
/// inlined (always) into the AVX2 copies of the traversal, whose features it uses.
#[cfg(target_arch = "x86_64")]
#[inline(always)]
unsafe fn triangles8_avx(b0: &Block, b1: &Block, wr: &WatertightRay) -> Lanes<8> {
    use std::arch::x86_64::*;
    const _: () = assert!(LANES == 4, "the AVX triangle test joins two blocks of four");
    let (kx, ky, kz) = (wr.kx, wr.ky, wr.kz);
    // macros, not closures: a closure is a function of its own, compiled without AVX
    // (passing 256-bit values through memory) where LLVM does not inline it
    macro_rules! row {
        ($vi:expr, $axis:expr) => {
            _mm256_set_m128(
                _mm_load_ps(b1.v[$vi][$axis].as_ptr()),
                _mm_load_ps(b0.v[$vi][$axis].as_ptr()),
            )
        };
    }
    // SAFETY: the caller guarantees AVX (this function's contract), which these intrinsics
    // and `watertight8` (whose contract is AVX) need. The only memory they read is `row!`'s
    // aligned loads: every row `b0.v[vertex][axis]`, `b1.v[vertex][axis]` (indices checked)
    // is four f32 at a 16-byte aligned address (`Block` is `repr(C, align(16))` with `v`
    // first, rows of 16 bytes).
    let (mask, t, ev, ew, det) = unsafe {
        let ox = _mm256_set1_ps(wr.origin[kx]);
        let oy = _mm256_set1_ps(wr.origin[ky]);
        let oz = _mm256_set1_ps(wr.origin[kz]);
        let sx = _mm256_set1_ps(wr.sx);
        let sy = _mm256_set1_ps(wr.sy);
        macro_rules! vert {
            ($vi:expr) => {{
                let z = _mm256_sub_ps(row!($vi, kz), oz);
                let x = _mm256_sub_ps(_mm256_sub_ps(row!($vi, kx), ox), _mm256_mul_ps(sx, z));
                let y = _mm256_sub_ps(_mm256_sub_ps(row!($vi, ky), oy), _mm256_mul_ps(sy, z));
                (x, y, z)
            }};
        }
        let (ax, ay, az) = vert!(0);
        let (bx, by, bz) = vert!(1);
        let (cx, cy, cz) = vert!(2);
        watertight8(
            [ax, ay, az],
            [bx, by, bz],
            [cx, cy, cz],
            &RayLanes8 {
                sz: _mm256_set1_ps(wr.sz),
                abs_sz: _mm256_set1_ps(wr.sz.abs()),
                t_min: _mm256_set1_ps(wr.t_min),
                t_max: _mm256_set1_ps(wr.t_max),
            },
            _mm256_castsi256_ps(_mm256_set1_epi32(-1)),
        )
    };
    let mut out = Lanes {
        mask,
        t: [0.0; 8],
        ev: [0.0; 8],
        ew: [0.0; 8],
        det: [0.0; 8],
    };
    // SAFETY: AVX by the caller's guarantee; unaligned stores of 8 f32 each into `out.t`,
    // `out.ev`, `out.ew`, `out.det`, arrays of 8 f32.
    unsafe {
        _mm256_storeu_ps(out.t.as_mut_ptr(), t);
        _mm256_storeu_ps(out.ev.as_mut_ptr(), ev);
        _mm256_storeu_ps(out.ew.as_mut_ptr(), ew);
        _mm256_storeu_ps(out.det.as_mut_ptr(), det);
    }
    out
}

/// The edge functions (U, V, W) of the lanes in `zero` recomputed in f64 ([`edges_f64`]):
/// the rare path of [`triangles8_avx`], out of line. `p` holds ax, ay, bx, by, cx, cy.
#[cfg(target_arch = "x86_64")]
#[cold]
#[inline(never)]
pub(super) fn patch_edges(zero: u32, p: [[f32; 8]; 6], e: [&mut [f32; 8]; 3]) {
    let [eu, ev, ew] = e;
    for l in 0..8 {
        if zero & (1 << l) != 0 {
            [eu[l], ev[l], ew[l]] =
                edges_f64([p[0][l], p[1][l]], [p[2][l], p[3][l]], [p[4][l], p[5][l]]);
        }
    }
}

/// The watertight test of four triangles (see [`triangles4_portable`]).
#[inline(always)]
fn triangles4(b: &Block, wr: &WatertightRay) -> Lanes {
    #[cfg(target_arch = "x86_64")]
    {
        triangles4_sse(b, wr)
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        triangles4_portable(b, wr)
    }
}

/// Per lane of a triangle block: hit or not (bit `l` of `mask`), the distance, and what the
/// barycentrics are made of (u = V / det, v = W / det, computed only for the hit that is
/// kept).
struct Lanes<const N: usize = LANES> {
    mask: u32,
    t: [f32; N],
    ev: [f32; N],
    ew: [f32; N],
    det: [f32; N],
}

/// The closest sphere of a sphere block in the ray's current interval.
#[inline(never)]
pub(super) fn spheres4(b: &Block, ray: &Ray, t_max: f32) -> Option<(f32, u32)> {
    let mut r = *ray;
    r.t_max = t_max;
    let mut best = None;
    for l in 0..LANES {
        if b.ids[l] == INVALID {
            continue;
        }
        let s = Sphere::new(
            Vec3::new(b.v[0][0][l], b.v[0][1][l], b.v[0][2][l]),
            b.v[1][0][l],
        );
        if let Some(t) = s.intersect(&r) {
            r.t_max = t;
            best = Some((t, b.ids[l]));
        }
    }
    best
}

/// Records the hits of `h` (lane `l` is lane `l % LANES` of block `blocks[l / LANES]`) that
/// are closer than `wr.t_max`, in lane order, shortening `wr.t_max`.
#[inline(always)]
fn closest_of<const N: usize>(
    h: &Lanes<N>,
    blocks: &[Block],
    wr: &mut WatertightRay,
    best: &mut Option<BvhHit>,
) {
    let mut m = h.mask;
    while m != 0 {
        let l = m.trailing_zeros() as usize;
        m &= m - 1;
        if h.t[l] <= wr.t_max {
            wr.t_max = h.t[l];
            let inv = 1.0 / h.det[l];
            *best = Some(BvhHit {
                t: h.t[l],
                u: h.ev[l] * inv,
                v: h.ew[l] * inv,
                id: blocks[l / LANES].ids[l % LANES],
            });
        }
    }
}

/// Tests the leaf `r`, shortening `wr.t_max` and recording closer hits in `best`. With
/// `AVX`, the first two triangle blocks of a leaf are tested in one go ([`triangles8_avx`]),
/// a third after them. (The three in one AVX-512 pass, with 512-bit registers, traced the
/// dragon 5-7% slower than these two passes on 256- and 128-bit ones.)
#[inline(always)]
pub(super) fn leaf_closest<const AVX: bool>(
    bvh: &Bvh,
    r: NodeRef,
    ray: &Ray,
    wr: &mut WatertightRay,
    best: &mut Option<BvhHit>,
) {
    let (first, nt, ns) = leaf_parts(r);
    let tris = &bvh.blocks[first..first + nt];
    #[cfg(target_arch = "x86_64")]
    if AVX && nt >= 2 {
        // SAFETY: `triangles8_avx` needs AVX. `AVX` is true only in the traversal inlined
        // into the `#[target_feature]` copies of `traversal_copy!` and `bvh_packet`'s
        // `packet_copy!`, which run only where `bvh.simd` says `Simd::detect` found avx2 and
        // fma (see `BoxRay::hit_with`); AVX2 implies AVX. `tris` has `nt >= 2` blocks.
        let h = unsafe { triangles8_avx(&tris[0], &tris[1], wr) };
        closest_of(&h, tris, wr, best);
        if nt == 3 {
            let h = triangles4(&tris[2], wr);
            closest_of(&h, &tris[2..], wr, best);
        }
    }
    if !(AVX && nt >= 2 && cfg!(target_arch = "x86_64")) {
        for (k, b) in tris.iter().enumerate() {
            let h = triangles4(b, wr);
            closest_of(&h, &tris[k..], wr, best);
        }
    }
    for b in &bvh.blocks[first + nt..first + nt + ns] {
        if let Some((t, id)) = spheres4(b, ray, wr.t_max) {
            wr.t_max = t;
            *best = Some(BvhHit {
                t,
                u: 0.0,
                v: 0.0,
                id,
            });
        }
    }
}

/// Whether anything in the leaf `r` lies in the ray's interval.
#[inline(always)]
pub(super) fn leaf_any<const AVX: bool>(
    bvh: &Bvh,
    r: NodeRef,
    ray: &Ray,
    wr: &WatertightRay,
) -> bool {
    let (first, nt, ns) = leaf_parts(r);
    let tris = &bvh.blocks[first..first + nt];
    #[cfg(target_arch = "x86_64")]
    if AVX && nt >= 2 {
        // SAFETY: as in `leaf_closest`: `AVX` is true only where the CPU has AVX2, and so
        // AVX, which is what `triangles8_avx` needs.
        if unsafe { triangles8_avx(&tris[0], &tris[1], wr) }.mask != 0 {
            return true;
        }
        if nt == 3 && triangles4(&tris[2], wr).mask != 0 {
            return true;
        }
    }
    if !(AVX && nt >= 2 && cfg!(target_arch = "x86_64")) {
        for b in tris {
            if triangles4(b, wr).mask != 0 {
                return true;
            }
        }
    }
    bvh.blocks[first + nt..first + nt + ns]
        .iter()
        .any(|b| spheres4(b, ray, wr.t_max).is_some())
}

/// The closest hit in the tree.
#[inline(always)]
fn intersect_impl<const AVX: bool>(bvh: &Bvh, ray: &Ray) -> Option<BvhHit> {
    intersect_from::<AVX>(bvh, ray, bvh.root, None)
}

/// The closest hit in the subtree `start`, or `best` (a hit found before, at `ray.t_max`)
/// if there is none closer: the packet traversal hands a subtree that few of its rays
/// entered to this (`bvh_packet`).
#[inline(always)]
pub(super) fn intersect_from<const AVX: bool>(
    bvh: &Bvh,
    ray: &Ray,
    start: NodeRef,
    best: Option<BvhHit>,
) -> Option<BvhHit> {
    let br = BoxRay::new(ray);
    // the triangle test's per-ray constants only once a leaf is reached (most coherent
    // rays never get there)
    let mut wr: Option<WatertightRay> = None;
    let mut t_max = ray.t_max;
    let mut best = best;
    let mut stack = Stack::<(NodeRef, f32)>::new();
    let mut sp = 0usize;
    let mut cur = start;
    loop {
        if cur & LEAF_BIT == 0 {
            let node = node(bvh, cur);
            let (mask, t_near) = br.hit_with::<AVX>(node, t_max);
            if mask != 0 {
                if mask & (mask - 1) == 0 {
                    cur = node.child[mask.trailing_zeros() as usize];
                    continue;
                }
                // two children (the most common case after one): the nearer goes on at once,
                // the farther on the stack, with no store and load of the nearer on the way
                // to its node. 2% more coherent closest hits a second on the dragon
                // (`bench/ab.py rays 6`, twice); before the integer box test it measured equal.
                let rest = mask & (mask - 1);
                if rest & (rest - 1) == 0 {
                    let (a, b) = (
                        mask.trailing_zeros() as usize,
                        rest.trailing_zeros() as usize,
                    );
                    let (near, far) = if t_near[b] < t_near[a] {
                        (b, a)
                    } else {
                        (a, b)
                    };
                    prefetch(bvh, node.child[far]);
                    stack.set(sp, (node.child[far], t_near[far]));
                    sp += 1;
                    cur = node.child[near];
                    continue;
                }
                // push the children hit, then sort them far to near so the nearest is on top
                let base = sp;
                let mut m = mask;
                while m != 0 {
                    let i = m.trailing_zeros() as usize;
                    m &= m - 1;
                    prefetch(bvh, node.child[i]);
                    let e = (node.child[i], t_near[i]);
                    let mut j = sp;
                    while j > base && stack.get(j - 1).1 < e.1 {
                        stack.set(j, stack.get(j - 1));
                        j -= 1;
                    }
                    stack.set(j, e);
                    sp += 1;
                }
                sp -= 1;
                cur = stack.get(sp).0;
                continue;
            }
        } else {
            let wr = wr.get_or_insert_with(|| WatertightRay::new(ray));
            wr.t_max = t_max;
            leaf_closest::<AVX>(bvh, cur, ray, wr, &mut best);
            t_max = wr.t_max;
        }
        loop {
            if sp == 0 {
                return best;
            }
            sp -= 1;
            let (r, d) = stack.get(sp);
            if d <= t_max {
                cur = r;
                break;
            }
        }
    }
}

/// Whether anything in the tree lies in the ray's interval: the nearest child ahead of the
/// origin first, the others in node order; stop at the first hit.
#[inline(always)]
fn occluded_impl<const AVX: bool>(bvh: &Bvh, ray: &Ray) -> bool {
    occluded_from::<AVX>(bvh, ray, bvh.root)
}

/// Whether anything in the subtree `start` lies in the ray's interval.
#[inline(always)]
pub(super) fn occluded_from<const AVX: bool>(bvh: &Bvh, ray: &Ray, start: NodeRef) -> bool {
    let br = BoxRay::new(ray);
    let mut wr: Option<WatertightRay> = None;
    let mut stack = Stack::<NodeRef>::new();
    let mut sp = 0usize;
    let mut cur = start;
    loop {
        if cur & LEAF_BIT == 0 {
            let node = node(bvh, cur);
            let (mask, t_near) = br.hit_with::<AVX>(node, ray.t_max);
            if mask != 0 {
                // the nearest child entered ahead of the origin first, the others after it in
                // the node's order. Sorting them all nearest first, as for closest hits, was
                // 16% slower for incoherent rays from a surface (dragon_200k.inc.rays): the
                // nearest boxes are those around the origin, which rarely hold the occluder.
                // But rays from outside a closed mesh (camera rays on sphere_4m) that take
                // the children in node order wander through boxes of the far side first:
                // this order was 16-23% faster there than the node order (bench/ab.py rays,
                // both ray sets), and on the dragon equal (coherent) or 3-5% faster.
                let key = |i: usize| {
                    if t_near[i] > ray.t_min {
                        t_near[i]
                    } else {
                        f32::INFINITY
                    }
                };
                let mut near = mask.trailing_zeros() as usize;
                let mut m = mask & (mask - 1);
                while m != 0 {
                    let i = m.trailing_zeros() as usize;
                    m &= m - 1;
                    if key(i) < key(near) {
                        near = i;
                    }
                }
                let mut m = mask & !(1 << near);
                while m != 0 {
                    let i = m.trailing_zeros() as usize;
                    m &= m - 1;
                    prefetch(bvh, node.child[i]);
                    stack.set(sp, node.child[i]);
                    sp += 1;
                }
                cur = node.child[near];
                continue;
            }
        } else if leaf_any::<AVX>(
            bvh,
            cur,
            ray,
            wr.get_or_insert_with(|| WatertightRay::new(ray)),
        ) {
            return true;
        }
        if sp == 0 {
            return false;
        }
        sp -= 1;
        cur = stack.get(sp);
    }
}

/// A copy of the traversal compiled for a target feature set (see [`Simd`]).
macro_rules! traversal_copy {
    ($features:literal, $intersect:ident, $occluded:ident) => {
        /// [`intersect_impl`] compiled with the target features of this copy.
        ///
        /// # Safety
        /// The CPU must have every feature the copy is compiled for (its `target_feature`
        /// list: avx2 and fma, and avx512f and avx512vl for the AVX-512 copy).
        #[cfg(target_arch = "x86_64")]
        #[target_feature(enable = $features)]
        unsafe fn $intersect(bvh: &Bvh, ray: &Ray) -> Option<BvhHit> {
            intersect_impl::<true>(bvh, ray)
        }

        /// [`occluded_impl`] compiled with the target features of this copy.
        ///
        /// # Safety
        /// As for the closest-hit copy: the CPU must have every feature it is compiled for.
        #[cfg(target_arch = "x86_64")]
        #[target_feature(enable = $features)]
        unsafe fn $occluded(bvh: &Bvh, ray: &Ray) -> bool {
            occluded_impl::<true>(bvh, ray)
        }
    };
}

traversal_copy!("avx2,fma", intersect_avx2, occluded_avx2);
traversal_copy!(
    "avx2,fma,avx512f,avx512vl",
    intersect_avx512,
    occluded_avx512
);

/// The portable copies of the traversal, out of line: inlined into the dispatchers below,
/// their frames of 5 KiB (the stack, and a stack probe) were set up on every call, also by
/// the rays that go on to a SIMD copy: out of line, 2-3% more coherent rays a second on
/// the dragon (`RAYS=coh bench/ab.py rays 8`).
#[inline(never)]
fn intersect_portable(bvh: &Bvh, ray: &Ray) -> Option<BvhHit> {
    intersect_impl::<false>(bvh, ray)
}

/// See [`intersect_portable`].
#[inline(never)]
fn occluded_portable(bvh: &Bvh, ray: &Ray) -> bool {
    occluded_impl::<false>(bvh, ray)
}

/// The closest hit of `ray` among the tree's primitives.
#[inline]
pub fn intersect(bvh: &Bvh, _shapes: &Shapes, ray: &Ray) -> Option<BvhHit> {
    closest(bvh, ray)
}

/// [`intersect`] without the shapes (which the tree holds copies of).
#[inline]
pub(super) fn closest(bvh: &Bvh, ray: &Ray) -> Option<BvhHit> {
    if bvh.root == super::bvh::EMPTY {
        return None;
    }
    // `simd` names only features the CPU has: it is `Simd::detect` when the tree is built
    // (`is_x86_feature_detected!`), the field is private to the crate, and only tests set it,
    // to levels at or below the detected one.
    #[cfg(target_arch = "x86_64")]
    match bvh.simd {
        // SAFETY: `Avx512` means the CPU has avx2, fma, avx512f and avx512vl (see above),
        // the features `intersect_avx512` is compiled for.
        Simd::Avx512 => return unsafe { intersect_avx512(bvh, ray) },
        // SAFETY: `Avx2` means the CPU has avx2 and fma, the features of `intersect_avx2`.
        Simd::Avx2 => return unsafe { intersect_avx2(bvh, ray) },
        Simd::Portable => {}
    }
    intersect_portable(bvh, ray)
}

/// Whether any of the tree's primitives lies in the ray's interval.
#[inline]
pub fn occluded(bvh: &Bvh, _shapes: &Shapes, ray: &Ray) -> bool {
    any(bvh, ray)
}

/// [`occluded`] without the shapes.
#[inline]
pub(super) fn any(bvh: &Bvh, ray: &Ray) -> bool {
    if bvh.root == super::bvh::EMPTY {
        return false;
    }
    // `simd` names only features the CPU has (see `closest`).
    #[cfg(target_arch = "x86_64")]
    match bvh.simd {
        // SAFETY: `Avx512` means the CPU has avx2, fma, avx512f and avx512vl, the features
        // `occluded_avx512` is compiled for.
        Simd::Avx512 => return unsafe { occluded_avx512(bvh, ray) },
        // SAFETY: `Avx2` means the CPU has avx2 and fma, the features of `occluded_avx2`.
        Simd::Avx2 => return unsafe { occluded_avx2(bvh, ray) },
        Simd::Portable => {}
    }
    occluded_portable(bvh, ray)
}

#[cfg(test)]
mod tests {
    use super::super::test_inputs::{next, point};
    use super::*;

    /// The vectorised triangle tests (SSE, and AVX on two blocks) give the same bits as the
    /// portable one: random blocks
    /// (some lanes empty, some on a grid so that rays through vertices and edges take the
    /// f64 path) against random rays.
    #[test]
    fn simd_triangle_test_matches_portable() {
        let mut s = 0x5e11_b10c_u64;
        let mut hits = 0;
        for case in 0..20_000 {
            let mut b = Block::EMPTY;
            let grid = case % 3 == 0;
            for l in 0..LANES {
                if case % 7 == 1 && l == 3 {
                    continue;
                }
                for vi in 0..3 {
                    for axis in 0..3 {
                        let x = next(&mut s) * 4.0 - 2.0;
                        b.v[vi][axis][l] = if grid { x.round() } else { x };
                    }
                }
                b.ids[l] = l as u32;
            }
            let o = if grid {
                Vec3::new(
                    (next(&mut s) * 4.0 - 2.0).round(),
                    (next(&mut s) * 4.0 - 2.0).round(),
                    5.0,
                )
            } else {
                Vec3::new(next(&mut s), next(&mut s), next(&mut s)) * 6.0 - 3.0
            };
            let d = if grid {
                Vec3::new(0.0, 0.0, -1.0)
            } else {
                Vec3::new(next(&mut s), next(&mut s), next(&mut s)) * 2.0 - 1.0
            };
            let mut ray = Ray::new(o, d);
            ray.t_max = if case % 5 == 0 { 2.0 } else { f32::INFINITY };
            let wr = WatertightRay::new(&ray);
            let p = triangles4_portable(&b, &wr);
            let v = triangles4(&b, &wr);
            assert_eq!(p.mask, v.mask, "case {case}");
            #[cfg(target_arch = "x86_64")]
            if is_x86_feature_detected!("avx") {
                // the block beside an empty one, in either place
                let pairs = [(&b, &Block::EMPTY, 0), (&Block::EMPTY, &b, LANES)];
                for (b0, b1, at) in pairs {
                    // SAFETY: `triangles8_avx` needs AVX, which the CPU has
                    // (`is_x86_feature_detected!("avx")` above).
                    let w = unsafe { triangles8_avx(b0, b1, &wr) };
                    assert_eq!(p.mask << at, w.mask, "case {case}");
                    for l in 0..LANES {
                        if p.mask & (1 << l) != 0 {
                            assert_eq!(p.t[l].to_bits(), w.t[l + at].to_bits(), "case {case}");
                            assert_eq!(p.ev[l].to_bits(), w.ev[l + at].to_bits());
                            assert_eq!(p.ew[l].to_bits(), w.ew[l + at].to_bits());
                            assert_eq!(p.det[l].to_bits(), w.det[l + at].to_bits());
                        }
                    }
                }
            }
            hits += p.mask.count_ones();
            for l in 0..LANES {
                if p.mask & (1 << l) != 0 {
                    assert_eq!(p.t[l].to_bits(), v.t[l].to_bits(), "case {case}");
                    assert_eq!(p.ev[l].to_bits(), v.ev[l].to_bits(), "case {case}");
                    assert_eq!(p.ew[l].to_bits(), v.ew[l].to_bits(), "case {case}");
                    assert_eq!(p.det[l].to_bits(), v.det[l].to_bits(), "case {case}");
                }
            }
        }
        assert!(hits > 1000, "too few hits to compare: {hits}");
    }

    /// The AVX2 box test, which compares slab distances as integers, enters the same children
    /// as the floating-point one at the same entry distances, on random nodes (empty slots,
    /// flat boxes, boxes behind the origin or around it, coordinates on a coarse grid so that
    /// distances of exactly 0 occur) and rays (`t_max` finite or not). The one difference
    /// allowed is a box that the ray's interval touches only at t = 0 and below, which no
    /// primitive hit (t > t_min >= 0) can lie in.
    #[test]
    fn integer_box_test_enters_the_boxes_the_float_test_enters() {
        #[cfg(target_arch = "x86_64")]
        {
            if !(is_x86_feature_detected!("avx2") && is_x86_feature_detected!("fma")) {
                return;
            }
            let mut s = 0xb0c5_u64;
            let coord = |s: &mut u64| {
                let x = next(s) * 4.0 - 2.0;
                if next(s) < 0.3 {
                    x.round()
                } else {
                    x
                }
            };
            let (mut entered, mut touched) = (0, 0);
            for case in 0..20_000 {
                let mut node = WideNode::EMPTY;
                for i in 0..WIDTH {
                    if next(&mut s) < 0.15 {
                        continue; // an empty slot
                    }
                    for a in 0..3 {
                        let (p, q) = (coord(&mut s), coord(&mut s));
                        let flat = next(&mut s) < 0.1;
                        node.bounds[a][i] = p.min(q);
                        node.bounds[a + 3][i] = if flat { p.min(q) } else { p.max(q) };
                    }
                }
                let o = Vec3::new(coord(&mut s), coord(&mut s), coord(&mut s));
                let d = point(&mut s);
                let mut ray = Ray::new(o, d);
                if case % 3 == 0 {
                    ray.t_max = next(&mut s) * 3.0;
                }
                let br = BoxRay::new(&ray);
                if br.general {
                    continue;
                }
                let (fm, ft) = br.hit(&node, ray.t_max);
                // SAFETY: `hit_avx` needs AVX2 and FMA, which the CPU has (checked with
                // `is_x86_feature_detected!` at the top of the test).
                let (im, it) = unsafe { br.hit_avx(&node, ray.t_max) };
                for i in 0..WIDTH {
                    let (f, n) = (fm >> i & 1 != 0, im >> i & 1 != 0);
                    if n {
                        assert!(f, "case {case} child {i}: entered only by the integer test");
                    }
                    if f && !n {
                        // only a box whose exit distance is at most 0
                        let b = node.child_box(i);
                        let far = (0..3)
                            .map(|a| {
                                let inv = 1.0 / d[a];
                                ((if inv < 0.0 { b.min[a] } else { b.max[a] }) - o[a]) * inv
                            })
                            .fold(f32::INFINITY, f32::min);
                        assert!(far <= 1e-6, "case {case} child {i}: missed, exit at {far}");
                        touched += 1;
                    }
                    if f && n {
                        assert_eq!(ft[i], it[i], "case {case} child {i}");
                        entered += 1;
                    }
                }
            }
            assert!(entered > 10_000, "too few boxes entered: {entered}");
            // the grid makes the touching case happen, so that its check above runs
            assert!(
                touched > 0,
                "no box touched only at t <= 0 ({entered} entered)"
            );
        }
    }

    /// The three compiled copies of the traversal (portable, AVX2, AVX-512) give the same
    /// bits for closest hits and the same answers for any-hit queries, on a random soup of
    /// triangles and spheres, for every copy this CPU can run. Some rays start their
    /// interval below 0 or at -0.0, where the AVX copies' integer comparisons would be
    /// wrong and `BoxRay::general` must send them to the floating-point box test.
    #[test]
    fn every_simd_copy_gives_the_same_hits() {
        use crate::shapes::TriangleMesh;
        let mut s = 0x0dd_ba11_u64;
        let mut positions = Vec::new();
        for _ in 0..3000 {
            let a = point(&mut s);
            positions.push(a);
            positions.push(a + point(&mut s) * 0.1);
            positions.push(a + point(&mut s) * 0.1);
        }
        let mut shapes = Shapes {
            meshes: vec![TriangleMesh::soup(positions, 0)],
            ..Default::default()
        };
        for _ in 0..20 {
            let sphere = Sphere::new(point(&mut s), 0.05);
            shapes.push(sphere, 0);
        }
        let mut bvh = Bvh::build(&shapes);
        let best = bvh.simd;
        let levels: Vec<Simd> = [Simd::Portable, Simd::Avx2, Simd::Avx512]
            .into_iter()
            .filter(|&l| l as u8 <= best as u8)
            .collect();
        let mut hits = 0;
        let mut behind = 0;
        for case in 0..5000 {
            let mut ray = Ray::new(point(&mut s) * 1.5, point(&mut s));
            if case % 3 == 0 {
                ray.t_max = 0.5;
            }
            match case % 5 {
                1 => ray.t_min = -2.0,
                2 => ray.t_min = -0.0,
                3 => ray.t_min = 0.25,
                _ => {}
            }
            let mut answers = Vec::new();
            for &level in &levels {
                bvh.simd = level;
                let h = intersect(&bvh, &shapes, &ray)
                    .map(|h| (h.t.to_bits(), h.u.to_bits(), h.v.to_bits(), h.id));
                answers.push((h, occluded(&bvh, &shapes, &ray)));
            }
            hits += answers[0].0.is_some() as usize;
            behind += answers[0].0.is_some_and(|h| f32::from_bits(h.0) < 0.0) as usize;
            assert!(
                answers.iter().all(|a| *a == answers[0]),
                "case {case}: {answers:?}"
            );
            assert_eq!(answers[0].0.is_some(), answers[0].1, "case {case}");
        }
        assert!(hits > 500, "too few hits to compare: {hits}");
        assert!(behind >= 5, "too few hits behind the origin: {behind}");
    }
}
