//! Traversing the wide BVH with a packet of eight rays at once, one ray per lane of a 256-bit
//! register: each child box of a node, and each triangle of a leaf, is tested against all the
//! packet's rays in one pass (I. Wald, P. Slusallek, C. Benthin, M. Wagner, "Interactive
//! Rendering with Coherent Ray Tracing", Eurographics 2001). Rays that start together and go
//! the same way, as the samples of one pixel do, share their node visits and leaf tests, and
//! the traversal takes no per-ray branches.
//!
//! Packets of diverging rays visit many subtrees that only one or two of their rays enter.
//! Such a subtree is handed to the one-ray traversal (`bvh_traverse`), ray by ray, as
//! Embree's hybrid packet traversal does (Benthin, Wald, Woop, Ernst, Mark, "Combining
//! Single and Packet-Ray Tracing for Arbitrary Ray Distributions on the Intel MIC
//! Architecture", IEEE TVCG 18(9), 2012): see `SINGLE_AT_MOST`.
//!
//! Every lane computes exactly what the one-ray traversal computes for its ray: the same
//! slab distances (the same fused multiply-adds of the same per-ray constants, `BoxRay`) and
//! the same watertight triangle test (the same operations in the same order as
//! `triangles4_sse`, with the ray's axis permutation made per lane by blends). So a lane's
//! hit is the one-ray hit, bit for bit, except where two primitives are hit at the same
//! distance (a tie on a shared edge), which either traversal may resolve either way.
//! `packet_hits_equal_single_ray_hits` in the tests holds them to that.
//!
//! Rays with a direction component of 0, or with an interval that starts below +0 (whose box
//! test is the one-ray traversal's general case, `BoxRay::hit_parallel`), are traced one at
//! a time.

use super::bvh::{leaf_parts, Bvh, BvhHit, NodeRef, EMPTY, INVALID, LANES, LEAF_BIT};
#[cfg(target_arch = "x86_64")]
use super::bvh::{Simd, WIDTH};
use super::bvh_traverse;
use crate::geometry::Ray;

/// Rays in a packet.
pub const PACKET: usize = 8;

/// The lanes set in `mask`, in increasing order. A loop over them takes one branch per lane
/// set and a mispredicted one at its end, where a test of every lane's bit would take eight
/// branches that mispredict as often as paths end at random.
#[inline]
pub fn lanes(mask: u32) -> impl Iterator<Item = usize> {
    let mut m = mask;
    std::iter::from_fn(move || {
        (m != 0).then(|| {
            let l = m.trailing_zeros() as usize;
            m &= m - 1;
            l
        })
    })
}

/// The subtree of an inner node that at most this many of a packet's rays enter is traced
/// one ray at a time: for so few rays the packet's lanes are mostly idle, and the one-ray
/// traversal visits children nearest first for each ray and stops each ray sooner (1, 2 and
/// 3 measured the same on the dragon's coherent rays as packets, `bench rays --packets`). A leaf
/// is tested as a packet however few rays reach it: the one-ray test would first set up
/// each ray's constants again, and was 18% slower on the Cornell box's incoherent rays.
const SINGLE_AT_MOST: u32 = 2;

/// The closest hit of every ray of `rays` whose bit is set in `active` (the others give
/// `None`).
pub fn intersect8(bvh: &Bvh, rays: &[Ray; PACKET], active: u32) -> [Option<BvhHit>; PACKET] {
    let mut out = [None; PACKET];
    let active = active & 0xff;
    if bvh.root == EMPTY || active == 0 {
        return out;
    }
    #[cfg(target_arch = "x86_64")]
    if packet_pays(bvh, rays, active) {
        // `simd` names only features the CPU has: it is `Simd::detect` at build time
        // (`is_x86_feature_detected!`), the field is private to the crate, and only tests
        // set it, to levels at or below the detected one.
        match bvh.simd {
            // SAFETY: `Avx512` means the CPU has avx2, fma, avx512f and avx512vl (see
            // above), the features `intersect8_avx512` is compiled for.
            Simd::Avx512 => return unsafe { intersect8_avx512(bvh, rays, active) },
            // SAFETY: `Avx2` means the CPU has avx2 and fma, those of `intersect8_avx2`.
            Simd::Avx2 => return unsafe { intersect8_avx2(bvh, rays, active) },
            Simd::Portable => {}
        }
    }
    for l in lanes(active) {
        out[l] = bvh_traverse::closest(bvh, &rays[l]);
    }
    out
}

/// Whether the packet traversal pays for these rays: where their directions have the same
/// signs ([`one_octant`]), or where the tree has at most one inner node (as the Cornell box
/// has), which every ray visits anyway, so that the packet shares that visit and its leaf
/// tests take no per-ray branches: +3% on the Cornell box's renders (`bench/ab.py render`,
/// 6 rounds) over tracing its diverging rays one at a time.
#[inline(always)]
#[cfg_attr(not(target_arch = "x86_64"), allow(dead_code))]
fn packet_pays(bvh: &Bvh, rays: &[Ray; PACKET], active: u32) -> bool {
    bvh.nodes.len() <= 1 || one_octant(rays, active)
}

/// Whether the directions of the rays in `active` all have the same signs, as the rays of
/// a pixel's camera samples and their shadow rays mostly have. Other packets diverge from
/// the root on (the samples' paths after a diffuse bounce, random rays): their rays share
/// few node visits, and the packet traversal measured 8-15% slower for them than one ray
/// at a time (dragon_200k.inc.rays, `bench rays --packets`), so they are traced one by one.
#[inline(always)]
#[cfg_attr(not(target_arch = "x86_64"), allow(dead_code))]
fn one_octant(rays: &[Ray; PACKET], active: u32) -> bool {
    // the sign bits of the components, and-ed and or-ed over the lanes: all equal where
    // the and and the or agree
    let (mut all, mut any) = (u32::MAX, 0u32);
    for l in lanes(active) {
        let d = rays[l].dir;
        let signs = (d.x.to_bits() >> 31) | (d.y.to_bits() >> 31) << 1 | (d.z.to_bits() >> 31) << 2;
        all &= signs;
        any |= signs;
    }
    all == any
}

/// Whether the rays in `active` all end (a finite `t_max`), as the shadow rays of next event
/// estimation towards area and point lights do: each ends on a light, and the shadow rays of
/// a pixel's samples traced together converge on the lights they were sampled on, so that
/// they share the subtrees around them whatever their directions' signs. The packet
/// traversal for such packets, against [`packet_pays`] alone, traced the shadow rays of the
/// dragon's render 6% faster, 0.081 s against 0.086 s (the render's rays alone, the fastest
/// of 6 alternating rounds: `SCENES=scenes/bench/dragon_area.xml python3 bench/ab.py floor 6
/// OLD NEW`). Unbounded rays keep [`packet_pays`]: random unbounded rays were 8% slower as
/// packets (`bench rays --packets` on dragon_200k.inc.rays, any hit).
#[inline(always)]
#[cfg_attr(not(target_arch = "x86_64"), allow(dead_code))]
fn all_end(rays: &[Ray; PACKET], active: u32) -> bool {
    lanes(active).all(|l| rays[l].t_max < f32::INFINITY)
}

/// The mask of the rays of `rays` in `active` that something in the tree blocks.
pub fn occluded8(bvh: &Bvh, rays: &[Ray; PACKET], active: u32) -> u32 {
    let active = active & 0xff;
    if bvh.root == EMPTY || active == 0 {
        return 0;
    }
    #[cfg(target_arch = "x86_64")]
    if all_end(rays, active) || packet_pays(bvh, rays, active) {
        // `simd` names only features the CPU has (see `intersect8`).
        match bvh.simd {
            // SAFETY: `Avx512` means the CPU has avx2, fma, avx512f and avx512vl, the
            // features `occluded8_avx512` is compiled for.
            Simd::Avx512 => return unsafe { occluded8_avx512(bvh, rays, active) },
            // SAFETY: `Avx2` means the CPU has avx2 and fma, those of `occluded8_avx2`.
            Simd::Avx2 => return unsafe { occluded8_avx2(bvh, rays, active) },
            Simd::Portable => {}
        }
    }
    let mut hit = 0;
    for l in lanes(active) {
        if bvh_traverse::any(bvh, &rays[l]) {
            hit |= 1 << l;
        }
    }
    hit
}

#[cfg(target_arch = "x86_64")]
mod avx {
    use super::*;
    use crate::accel::bvh::Block;
    use crate::accel::bvh_traverse::{node, prefetch, spheres4, watertight8, RayLanes8, Stack};
    use std::arch::x86_64::*;

    const _: () = assert!(PACKET == 8 && WIDTH == 8 && LANES == 4);

    // The functions of this module are `unsafe` for one reason: they use AVX, AVX2 and FMA
    // intrinsics without being `#[target_feature]` functions themselves, so that they inline
    // into the copies of `packet_copy!`, compiled with those features. Their one
    // obligation, stated in each `# Safety`, is that the CPU has the features; the copies'
    // callers check it (`bvh.simd`, from `Simd::detect`).

    /// Lane bits 1, 2, 4, ..., 128, to turn a lane mask into a vector mask.
    ///
    /// # Safety
    /// The CPU must have AVX.
    #[inline(always)]
    unsafe fn lane_bits() -> __m256i {
        // SAFETY: AVX by the caller's guarantee (this function's contract); registers only.
        unsafe { _mm256_setr_epi32(1, 2, 4, 8, 16, 32, 64, 128) }
    }

    /// The vector mask (all ones in the lanes) of the lane bits `m`.
    ///
    /// # Safety
    /// The CPU must have AVX2.
    #[inline(always)]
    unsafe fn mask_vector(m: u32) -> __m256 {
        // SAFETY: AVX2 (which implies AVX, all `lane_bits` needs) by the caller's guarantee
        // (this function's contract); registers only.
        unsafe {
            let bits = lane_bits();
            _mm256_castsi256_ps(_mm256_cmpeq_epi32(
                _mm256_and_si256(_mm256_set1_epi32(m as i32), bits),
                bits,
            ))
        }
    }

    /// The eight f32 of `a` in a register.
    ///
    /// # Safety
    /// The CPU must have AVX.
    #[inline(always)]
    unsafe fn load(a: &[f32; PACKET]) -> __m256 {
        // SAFETY: AVX by the caller's guarantee; `a` is a reference to `PACKET` = 8 f32, so
        // the unaligned load of 8 f32 from its start is in bounds.
        unsafe { _mm256_loadu_ps(a.as_ptr()) }
    }

    /// The smallest lane of `x` (+inf where `m` is clear).
    ///
    /// # Safety
    /// The CPU must have AVX.
    #[inline(always)]
    unsafe fn min_lane(x: __m256, m: __m256) -> f32 {
        // SAFETY: AVX (and SSE, part of the x86_64 baseline) by the caller's guarantee;
        // registers only.
        unsafe {
            let x = _mm256_blendv_ps(_mm256_set1_ps(f32::INFINITY), x, m);
            let h = _mm_min_ps(_mm256_castps256_ps128(x), _mm256_extractf128_ps::<1>(x));
            let h = _mm_min_ps(h, _mm_movehl_ps(h, h));
            let h = _mm_min_ss(h, _mm_shuffle_ps::<1>(h, h));
            _mm_cvtss_f32(h)
        }
    }

    /// The per-lane constants of the packet: each lane's `BoxRay` and `WatertightRay` in
    /// vectors, so that each lane computes what the one-ray traversal computes for its ray.
    pub(super) struct Packet {
        inv: [__m256; 3],
        inv_far: [__m256; 3],
        c_near: [__m256; 3],
        c_far: [__m256; 3],
        /// Lanes whose direction is negative on the axis (their near slab is the box's max).
        neg: [__m256; 3],
        t_min: __m256,
        /// The origin's coordinates on the axes kx, ky, kz of each lane's ray frame.
        origin: [__m256; 3],
        /// For kx, ky, kz: the lanes where that axis is y (`is1`) or z (`is2`).
        is1: [__m256; 3],
        is2: [__m256; 3],
        sx: __m256,
        sy: __m256,
        sz: __m256,
        abs_sz: __m256,
    }

    impl Packet {
        /// The constants of the rays in `lanes` (other lanes get a copy of one of them),
        /// computed as `BoxRay::new` and `WatertightRay::new` compute them, lane by lane the
        /// same operations; and the mask of the lanes that the packet leaves to the one-ray
        /// traversal: a direction with a component of (nearly) 0, or `t_min` below +0.
        ///
        /// # Safety
        /// The CPU must have AVX2 and FMA.
        #[inline(always)]
        pub(super) unsafe fn new(rays: &[Ray; PACKET], lanes: u32) -> (Packet, u32) {
            let first = lanes.trailing_zeros() as usize;
            let mut o = [[0.0f32; PACKET]; 3];
            let mut d = [[0.0f32; PACKET]; 3];
            let mut t_min = [0.0f32; PACKET];
            for l in 0..PACKET {
                let r = if lanes & (1 << l) != 0 {
                    &rays[l]
                } else {
                    &rays[first]
                };
                for a in 0..3 {
                    o[a][l] = r.origin[a];
                    d[a][l] = r.dir[a];
                }
                t_min[l] = r.t_min;
            }
            // SAFETY: the caller guarantees AVX2 and FMA (this function's contract), all that
            // these intrinsics and `load` need; `load` reads the local arrays `o`, `d`, `t_min`
            // through references, and the rest works on registers only.
            unsafe {
                let o = [load(&o[0]), load(&o[1]), load(&o[2])];
                let d = [load(&d[0]), load(&d[1]), load(&d[2])];
                let sign = _mm256_set1_ps(-0.0);
                let one = _mm256_set1_ps(1.0);
                macro_rules! abs {
                    ($x:expr) => {
                        _mm256_andnot_ps(sign, $x)
                    };
                }
                // `BoxRay::new`: a direction component below 1e-18 becomes 1e-18 with its sign
                let tiny = _mm256_set1_ps(1e-18);
                let small = [
                    _mm256_cmp_ps::<_CMP_LT_OQ>(abs!(d[0]), tiny),
                    _mm256_cmp_ps::<_CMP_LT_OQ>(abs!(d[1]), tiny),
                    _mm256_cmp_ps::<_CMP_LT_OQ>(abs!(d[2]), tiny),
                ];
                // rays parallel to an axis, and rays whose interval starts below +0 (the integer
                // box test is for t_min >= +0, see `BoxRay::general`): one at a time
                let t_min = load(&t_min);
                let t_min_bits = _mm256_castps_si256(t_min);
                let below_zero =
                    _mm256_castsi256_ps(_mm256_cmpgt_epi32(_mm256_setzero_si256(), t_min_bits));
                let nan = _mm256_cmp_ps::<_CMP_UNORD_Q>(t_min, t_min);
                let single = _mm256_movemask_ps(_mm256_or_ps(
                    _mm256_or_ps(_mm256_or_ps(small[0], small[1]), small[2]),
                    _mm256_or_ps(below_zero, nan),
                )) as u32;
                let mut inv = [one; 3];
                let mut inv_far = [one; 3];
                let mut c_near = [one; 3];
                let mut c_far = [one; 3];
                let mut neg = [one; 3];
                let slack = _mm256_set1_ps(2.0 * f32::EPSILON);
                let robust = _mm256_set1_ps(bvh_traverse::ROBUST);
                for a in 0..3 {
                    let clamped = _mm256_or_ps(_mm256_and_ps(d[a], sign), tiny);
                    inv[a] = _mm256_div_ps(one, _mm256_blendv_ps(d[a], clamped, small[a]));
                    // all ones where the sign bit of 1/d is set (the near slab is the max)
                    neg[a] =
                        _mm256_castsi256_ps(_mm256_srai_epi32::<31>(_mm256_castps_si256(inv[a])));
                    inv_far[a] = _mm256_mul_ps(inv[a], robust);
                    let c = _mm256_mul_ps(o[a], inv[a]);
                    let cf = _mm256_mul_ps(o[a], inv_far[a]);
                    c_near[a] = _mm256_add_ps(c, _mm256_mul_ps(abs!(c), slack));
                    c_far[a] = _mm256_sub_ps(cf, _mm256_mul_ps(abs!(cf), slack));
                }
                // `WatertightRay::new`: kz the largest |d| (ties as there), kx and ky following
                // it cyclically, swapped where d[kz] < 0
                let (ax, ay, az) = (abs!(d[0]), abs!(d[1]), abs!(d[2]));
                let x_over_y = _mm256_cmp_ps::<_CMP_GT_OQ>(ax, ay);
                let kz0 = _mm256_and_ps(x_over_y, _mm256_cmp_ps::<_CMP_GT_OQ>(ax, az));
                let kz1 = _mm256_andnot_ps(x_over_y, _mm256_cmp_ps::<_CMP_GT_OQ>(ay, az));
                let kz2 = _mm256_andnot_ps(
                    _mm256_or_ps(kz0, kz1),
                    _mm256_castsi256_ps(_mm256_set1_epi32(-1)),
                );
                macro_rules! sel {
                    ($v:expr, $is1:expr, $is2:expr) => {
                        _mm256_blendv_ps(_mm256_blendv_ps($v[0], $v[1], $is1), $v[2], $is2)
                    };
                }
                let d_kz = sel!(d, kz1, kz2);
                let swap = _mm256_cmp_ps::<_CMP_LT_OQ>(d_kz, _mm256_setzero_ps());
                macro_rules! either {
                    ($a:expr, $b:expr) => {
                        _mm256_or_ps(_mm256_andnot_ps(swap, $a), _mm256_and_ps(swap, $b))
                    };
                }
                // before the swap (kx, ky) is (1, 2) for kz = 0, (2, 0) for 1, (0, 1) for 2
                let kx1 = either!(kz0, kz2);
                let kx2 = either!(kz1, kz0);
                let ky1 = either!(kz2, kz0);
                let ky2 = either!(kz0, kz1);
                let d_kx = sel!(d, kx1, kx2);
                let d_ky = sel!(d, ky1, ky2);
                let sz = _mm256_div_ps(one, d_kz);
                let packet = Packet {
                    inv,
                    inv_far,
                    c_near,
                    c_far,
                    neg,
                    t_min,
                    origin: [sel!(o, kx1, kx2), sel!(o, ky1, ky2), sel!(o, kz1, kz2)],
                    is1: [kx1, ky1, kz1],
                    is2: [kx2, ky2, kz2],
                    sx: _mm256_div_ps(d_kx, d_kz),
                    sy: _mm256_div_ps(d_ky, d_kz),
                    sz,
                    abs_sz: abs!(sz),
                };
                (packet, single)
            }
        }

        /// The lanes of `act` that enter child `i` of `node` before their `t_max`, and their
        /// entry distances: `BoxRay::hit_avx` per lane.
        ///
        /// # Safety
        /// The CPU must have AVX2 and FMA.
        #[inline(always)]
        unsafe fn child(
            &self,
            node: &crate::accel::bvh::WideNode,
            i: usize,
            t_max: __m256,
            act: __m256,
        ) -> (__m256, __m256) {
            let b = &node.bounds;
            // macros, not closures: a closure is a function of its own, compiled without AVX
            // where LLVM does not inline it (as in `bvh_traverse`)
            macro_rules! slabs {
                ($a:expr) => {{
                    let lo = _mm256_broadcast_ss(&b[$a][i]);
                    let hi = _mm256_broadcast_ss(&b[$a + 3][i]);
                    let near = _mm256_blendv_ps(lo, hi, self.neg[$a]);
                    let far = _mm256_blendv_ps(hi, lo, self.neg[$a]);
                    (
                        _mm256_fmsub_ps(near, self.inv[$a], self.c_near[$a]),
                        _mm256_fmsub_ps(far, self.inv_far[$a], self.c_far[$a]),
                    )
                }};
            }
            // SAFETY: the caller guarantees AVX2 and FMA (this function's contract), all that
            // these intrinsics need. `slabs!` reads the bounds through references
            // (`&b[plane][i]`, indices checked); the rest works on registers only.
            unsafe {
                let (x0, x1) = slabs!(0);
                let (y0, y1) = slabs!(1);
                let (z0, z1) = slabs!(2);
                // on the bits as signed integers, as `BoxRay::hit_avx` (the lanes for which that
                // would be wrong are not in the packet: see `Packet::new`)
                let i = _mm256_castps_si256;
                let t0 = _mm256_max_epi32(
                    _mm256_max_epi32(i(x0), i(y0)),
                    _mm256_max_epi32(i(z0), i(self.t_min)),
                );
                let t1 = _mm256_min_epi32(
                    _mm256_min_epi32(i(x1), i(y1)),
                    _mm256_min_epi32(i(z1), i(t_max)),
                );
                let missed = _mm256_castsi256_ps(_mm256_cmpgt_epi32(t0, t1));
                (_mm256_andnot_ps(missed, act), _mm256_castsi256_ps(t0))
            }
        }

        /// The watertight test of triangle `l` of block `b` for every lane: the hit mask and
        /// (t, V, W, det) as `triangles8_avx` computes them for each lane's ray (both end in
        /// `bvh_traverse::watertight8`).
        ///
        /// # Safety
        /// The CPU must have AVX.
        #[inline(always)]
        unsafe fn triangle(
            &self,
            b: &Block,
            l: usize,
            t_max: __m256,
            act: __m256,
        ) -> (u32, __m256, __m256, __m256, __m256) {
            // the vertex relative to each lane's origin in its sheared frame
            macro_rules! vert {
                ($vi:expr) => {{
                    let p0 = _mm256_broadcast_ss(&b.v[$vi][0][l]);
                    let p1 = _mm256_broadcast_ss(&b.v[$vi][1][l]);
                    let p2 = _mm256_broadcast_ss(&b.v[$vi][2][l]);
                    macro_rules! axis {
                        ($k:expr) => {
                            _mm256_blendv_ps(
                                _mm256_blendv_ps(p0, p1, self.is1[$k]),
                                p2,
                                self.is2[$k],
                            )
                        };
                    }
                    let z = _mm256_sub_ps(axis!(2), self.origin[2]);
                    let x = _mm256_sub_ps(
                        _mm256_sub_ps(axis!(0), self.origin[0]),
                        _mm256_mul_ps(self.sx, z),
                    );
                    let y = _mm256_sub_ps(
                        _mm256_sub_ps(axis!(1), self.origin[1]),
                        _mm256_mul_ps(self.sy, z),
                    );
                    (x, y, z)
                }};
            }
            // SAFETY: the caller guarantees AVX (this function's contract), all that these
            // intrinsics and `watertight8` (whose contract is AVX) need.
            // `vert!` reads the vertices through references (`&b.v[vertex][axis][l]`, indices
            // checked); the rest works on registers only.
            unsafe {
                let (ax, ay, az) = vert!(0);
                let (bx, by, bz) = vert!(1);
                let (cx, cy, cz) = vert!(2);
                let ray = RayLanes8 {
                    sz: self.sz,
                    abs_sz: self.abs_sz,
                    t_min: self.t_min,
                    t_max,
                };
                watertight8([ax, ay, az], [bx, by, bz], [cx, cy, cz], &ray, act)
            }
        }
    }

    /// The closest hits so far, per lane: `t` is the lane's current `t_max`; the
    /// barycentrics are kept as their parts V, W and det (u = V / det, v = W / det, divided
    /// once at the end as `closest_of` divides for the hit it keeps).
    struct Best {
        t: __m256,
        ev: __m256,
        ew: __m256,
        det: __m256,
        id: __m256i,
    }

    /// Lane arrays of [`Best`].
    struct BestLanes {
        t: [f32; PACKET],
        ev: [f32; PACKET],
        ew: [f32; PACKET],
        det: [f32; PACKET],
        id: [u32; PACKET],
    }

    impl Best {
        /// The lanes in arrays.
        ///
        /// # Safety
        /// The CPU must have AVX.
        #[inline(always)]
        unsafe fn store(&self) -> BestLanes {
            let mut b = BestLanes {
                t: [0.0; PACKET],
                ev: [0.0; PACKET],
                ew: [0.0; PACKET],
                det: [0.0; PACKET],
                id: [0; PACKET],
            };
            // SAFETY: AVX by the caller's guarantee (this function's contract); unaligned
            // stores of 8 lanes of 4 bytes each into `b.t`, `b.ev`, `b.ew`, `b.det`
            // ([f32; 8]) and `b.id` ([u32; 8], 32 bytes, written as one __m256i).
            unsafe {
                _mm256_storeu_ps(b.t.as_mut_ptr(), self.t);
                _mm256_storeu_ps(b.ev.as_mut_ptr(), self.ev);
                _mm256_storeu_ps(b.ew.as_mut_ptr(), self.ew);
                _mm256_storeu_ps(b.det.as_mut_ptr(), self.det);
                _mm256_storeu_si256(b.id.as_mut_ptr().cast(), self.id);
            }
            b
        }

        /// The lanes from arrays.
        ///
        /// # Safety
        /// The CPU must have AVX.
        #[inline(always)]
        unsafe fn load(&mut self, b: &BestLanes) {
            // SAFETY: AVX by the caller's guarantee; unaligned loads of 32 bytes each from
            // `b.t`, `b.ev`, `b.ew`, `b.det` ([f32; 8]) and `b.id` ([u32; 8]), borrowed whole.
            unsafe {
                self.t = _mm256_loadu_ps(b.t.as_ptr());
                self.ev = _mm256_loadu_ps(b.ev.as_ptr());
                self.ew = _mm256_loadu_ps(b.ew.as_ptr());
                self.det = _mm256_loadu_ps(b.det.as_ptr());
                self.id = _mm256_loadu_si256(b.id.as_ptr().cast());
            }
        }

        /// The hit of lane `l` so far.
        ///
        /// # Safety
        /// The CPU must have AVX.
        #[inline(always)]
        unsafe fn get(&self, l: usize) -> Option<BvhHit> {
            // SAFETY: AVX, all `store` needs, by the caller's guarantee.
            unsafe { self.store() }.hit(l)
        }

        /// Lane `l` set to the hit `h` (whose u, v are kept as V = u, W = v, det = 1, which
        /// divide back to the same bits), or its t_max to `t_max` without a hit.
        ///
        /// # Safety
        /// The CPU must have AVX.
        #[inline(always)]
        unsafe fn set(&mut self, l: usize, h: Option<BvhHit>, t_max: f32) {
            // SAFETY: AVX, all `store` needs, by the caller's guarantee.
            let mut b = unsafe { self.store() };
            match h {
                Some(h) => {
                    (b.t[l], b.ev[l], b.ew[l], b.det[l], b.id[l]) = (h.t, h.u, h.v, 1.0, h.id)
                }
                None => b.t[l] = t_max,
            }
            // SAFETY: AVX, all `load` needs, by the caller's guarantee.
            unsafe { self.load(&b) };
        }
    }

    impl BestLanes {
        #[inline(always)]
        fn hit(&self, l: usize) -> Option<BvhHit> {
            (self.id[l] != INVALID).then(|| {
                let inv = 1.0 / self.det[l];
                BvhHit {
                    t: self.t[l],
                    u: self.ev[l] * inv,
                    v: self.ew[l] * inv,
                    id: self.id[l],
                }
            })
        }
    }

    /// `ray` with the interval ending at `t_max`.
    #[inline(always)]
    fn shortened(ray: &Ray, t_max: f32) -> Ray {
        let mut r = *ray;
        r.t_max = t_max;
        r
    }

    /// The closest hits of the packet (see [`super::intersect8`]).
    ///
    /// # Safety
    /// The CPU must have AVX2 and FMA.
    #[inline(always)]
    pub(super) unsafe fn intersect8_impl(
        bvh: &Bvh,
        rays: &[Ray; PACKET],
        active: u32,
    ) -> [Option<BvhHit>; PACKET] {
        let mut out = [None; PACKET];
        // SAFETY: the caller guarantees AVX2 and FMA (this function's contract), what
        // `Packet::new` needs.
        let (p, single) = unsafe { Packet::new(rays, active) };
        // rays parallel to an axis or starting below +0: one at a time (see `Packet::new`)
        let mut m = active & single;
        while m != 0 {
            let l = m.trailing_zeros() as usize;
            m &= m - 1;
            out[l] = bvh_traverse::intersect_from::<true>(bvh, &rays[l], bvh.root, None);
        }
        let lanes = active & !single;
        if lanes == 0 {
            return out;
        }
        let t_init: [f32; PACKET] = std::array::from_fn(|l| rays[l].t_max);
        // SAFETY: AVX by this function's contract (AVX2 and FMA), all that `load` and these
        // intrinsics need; `load` reads the local `t_init` through a reference.
        let mut best = unsafe {
            Best {
                t: load(&t_init),
                ev: _mm256_setzero_ps(),
                ew: _mm256_setzero_ps(),
                det: _mm256_set1_ps(1.0),
                id: _mm256_set1_epi32(INVALID as i32),
            }
        };
        // entries: the child, its lanes, their entry distances and the nearest of those
        let mut stack = Stack::<(NodeRef, u32, __m256, f32)>::new();
        let mut sp = 0usize;
        let (mut cur, mut mask) = (bvh.root, lanes);
        loop {
            if mask.count_ones() <= SINGLE_AT_MOST && cur & LEAF_BIT == 0 {
                // few rays: each on its own through this subtree
                let mut m = mask;
                while m != 0 {
                    let l = m.trailing_zeros() as usize;
                    m &= m - 1;
                    let mut t = [0.0f32; 8];
                    // SAFETY: AVX by this function's contract; an unaligned store of 8 f32
                    // into `t`, a local array of 8 f32.
                    unsafe { _mm256_storeu_ps(t.as_mut_ptr(), best.t) };
                    let ray = shortened(&rays[l], t[l]);
                    // SAFETY: AVX by this function's contract, all `Best::get` needs.
                    let start = unsafe { best.get(l) };
                    let h = bvh_traverse::intersect_from::<true>(bvh, &ray, cur, start);
                    // SAFETY: AVX by this function's contract, all `Best::set` needs.
                    unsafe { best.set(l, h, t[l]) };
                }
            } else if cur & LEAF_BIT == 0 {
                let node = node(bvh, cur);
                // SAFETY: AVX2 by this function's contract, all `mask_vector` needs.
                let act = unsafe { mask_vector(mask) };
                // the children entered, nearest (by the packet's nearest entry) on top
                let base = sp;
                for i in 0..WIDTH {
                    let c = node.child[i];
                    if c == EMPTY {
                        continue;
                    }
                    // SAFETY: AVX2 and FMA by this function's contract, what `Packet::child`
                    // and `_mm256_movemask_ps` (AVX) need.
                    let (hit, t0, m) = unsafe {
                        let (hit, t0) = p.child(node, i, best.t, act);
                        (hit, t0, _mm256_movemask_ps(hit) as u32)
                    };
                    if m == 0 {
                        continue;
                    }
                    prefetch(bvh, c);
                    // SAFETY: AVX by this function's contract, all `min_lane` needs.
                    let e = (c, m, t0, unsafe { min_lane(t0, hit) });
                    let mut j = sp;
                    while j > base && stack.get(j - 1).3 < e.3 {
                        stack.set(j, stack.get(j - 1));
                        j -= 1;
                    }
                    stack.set(j, e);
                    sp += 1;
                }
            } else {
                // SAFETY: AVX2 and FMA by this function's contract, what `leaf_closest8`
                // needs.
                unsafe { leaf_closest8(bvh, &p, rays, cur, mask, &mut best) };
            }
            // the next subtree that a lane may still find something closer in
            loop {
                if sp == 0 {
                    // SAFETY: AVX by this function's contract, all `Best::store` needs.
                    let all = unsafe { best.store() };
                    for l in super::lanes(lanes) {
                        out[l] = all.hit(l);
                    }
                    return out;
                }
                sp -= 1;
                // the lanes whose hits so far are not nearer than their entry
                let (r, m, t0, _) = stack.get(sp);
                // SAFETY: AVX by this function's contract; registers only.
                let entered =
                    unsafe { _mm256_movemask_ps(_mm256_cmp_ps::<_CMP_LE_OQ>(t0, best.t)) };
                let live = m & entered as u32;
                if live != 0 {
                    (cur, mask) = (r, live);
                    break;
                }
            }
        }
    }

    /// Tests the leaf `r` for the lanes `mask`, recording closer hits in `best`.
    ///
    /// # Safety
    /// The CPU must have AVX2 and FMA.
    #[inline(always)]
    unsafe fn leaf_closest8(
        bvh: &Bvh,
        p: &Packet,
        rays: &[Ray; PACKET],
        r: NodeRef,
        mask: u32,
        best: &mut Best,
    ) {
        let (first, nt, ns) = leaf_parts(r);
        // SAFETY: the caller guarantees AVX2 and FMA (this function's contract), and
        // `mask_vector` needs AVX2.
        let act = unsafe { mask_vector(mask) };
        // every triangle against the lanes' t_max before the leaf, then the hits kept in
        // order where t <= t_max (as `closest_of` does): the tests do not wait for each
        // other's outcome, only the short merge does
        let t_max = best.t;
        for b in &bvh.blocks[first..first + nt] {
            for l in 0..LANES {
                // SAFETY: AVX by this function's contract, all `Packet::triangle` needs.
                let (m, t, ev, ew, det) = unsafe { p.triangle(b, l, t_max, act) };
                if m == 0 {
                    continue;
                }
                // SAFETY: AVX2 by this function's contract, what `mask_vector` and these
                // intrinsics need; registers only.
                unsafe {
                    let keep =
                        _mm256_and_ps(mask_vector(m), _mm256_cmp_ps::<_CMP_LE_OQ>(t, best.t));
                    best.t = _mm256_blendv_ps(best.t, t, keep);
                    best.ev = _mm256_blendv_ps(best.ev, ev, keep);
                    best.ew = _mm256_blendv_ps(best.ew, ew, keep);
                    best.det = _mm256_blendv_ps(best.det, det, keep);
                    best.id = _mm256_castps_si256(_mm256_blendv_ps(
                        _mm256_castsi256_ps(best.id),
                        _mm256_castsi256_ps(_mm256_set1_epi32(b.ids[l] as i32)),
                        keep,
                    ));
                }
            }
        }
        if ns > 0 {
            let mut m = mask;
            while m != 0 {
                let l = m.trailing_zeros() as usize;
                m &= m - 1;
                for b in &bvh.blocks[first + nt..first + nt + ns] {
                    let mut t = [0.0f32; 8];
                    // SAFETY: AVX by this function's contract; an unaligned store of 8 f32
                    // into `t`, a local array of 8 f32.
                    unsafe { _mm256_storeu_ps(t.as_mut_ptr(), best.t) };
                    if let Some((t, id)) = spheres4(b, &rays[l], t[l]) {
                        let h = BvhHit {
                            t,
                            u: 0.0,
                            v: 0.0,
                            id,
                        };
                        // SAFETY: AVX by this function's contract, all `Best::set` needs.
                        unsafe { best.set(l, Some(h), t) };
                    }
                }
            }
        }
    }

    /// The occluded lanes of the packet (see [`super::occluded8`]).
    ///
    /// # Safety
    /// The CPU must have AVX2 and FMA.
    #[inline(always)]
    pub(super) unsafe fn occluded8_impl(bvh: &Bvh, rays: &[Ray; PACKET], active: u32) -> u32 {
        let mut done = 0u32;
        // SAFETY: the caller guarantees AVX2 and FMA (this function's contract), what
        // `Packet::new` needs.
        let (p, single) = unsafe { Packet::new(rays, active) };
        let mut m = active & single;
        while m != 0 {
            let l = m.trailing_zeros() as usize;
            m &= m - 1;
            if bvh_traverse::occluded_from::<true>(bvh, &rays[l], bvh.root) {
                done |= 1 << l;
            }
        }
        let lanes = active & !single;
        if lanes == 0 {
            return done;
        }
        let t_max: [f32; PACKET] = std::array::from_fn(|l| rays[l].t_max);
        // SAFETY: AVX by this function's contract, all `load` needs; it reads the local
        // array `t_max` through a reference.
        let t_max = unsafe { load(&t_max) };
        let mut stack = Stack::<(NodeRef, u32)>::new();
        let mut sp = 0usize;
        let (mut cur, mut mask) = (bvh.root, lanes);
        loop {
            if mask.count_ones() <= SINGLE_AT_MOST && cur & LEAF_BIT == 0 {
                let mut m = mask;
                while m != 0 {
                    let l = m.trailing_zeros() as usize;
                    m &= m - 1;
                    if bvh_traverse::occluded_from::<true>(bvh, &rays[l], cur) {
                        done |= 1 << l;
                    }
                }
            } else if cur & LEAF_BIT == 0 {
                // in the node's order, as the one-ray any-hit traversal
                let node = node(bvh, cur);
                // SAFETY: AVX2 by this function's contract, all `mask_vector` needs.
                let act = unsafe { mask_vector(mask) };
                for i in (0..WIDTH).rev() {
                    let c = node.child[i];
                    if c == EMPTY {
                        continue;
                    }
                    // SAFETY: AVX2 and FMA by this function's contract, what `Packet::child`
                    // and `_mm256_movemask_ps` (AVX) need.
                    let m = unsafe {
                        let (hit, _) = p.child(node, i, t_max, act);
                        _mm256_movemask_ps(hit) as u32
                    };
                    if m != 0 {
                        prefetch(bvh, c);
                        stack.set(sp, (c, m));
                        sp += 1;
                    }
                }
            } else {
                // SAFETY: AVX2 and FMA by this function's contract, what `leaf_any8` needs.
                done |= unsafe { leaf_any8(bvh, &p, rays, cur, mask, t_max) };
            }
            if done == lanes {
                return done;
            }
            loop {
                if sp == 0 {
                    return done;
                }
                sp -= 1;
                let (r, m) = stack.get(sp);
                let live = m & !done;
                if live != 0 {
                    (cur, mask) = (r, live);
                    break;
                }
            }
        }
    }

    /// The lanes of `mask` that something in the leaf `r` blocks.
    ///
    /// # Safety
    /// The CPU must have AVX2 and FMA.
    #[inline(always)]
    unsafe fn leaf_any8(
        bvh: &Bvh,
        p: &Packet,
        rays: &[Ray; PACKET],
        r: NodeRef,
        mask: u32,
        t_max: __m256,
    ) -> u32 {
        let (first, nt, ns) = leaf_parts(r);
        let mut left = mask;
        for b in &bvh.blocks[first..first + nt] {
            // the four triangles independently (unused lanes have NaN vertices: no hit)
            // SAFETY: the caller guarantees AVX2 and FMA (this function's contract), and
            // `mask_vector` needs AVX2, `Packet::triangle` AVX.
            let m = unsafe {
                let act = mask_vector(left);
                p.triangle(b, 0, t_max, act).0
                    | p.triangle(b, 1, t_max, act).0
                    | p.triangle(b, 2, t_max, act).0
                    | p.triangle(b, 3, t_max, act).0
            };
            left &= !m;
            if left == 0 {
                return mask;
            }
        }
        if ns > 0 {
            let mut m = left;
            while m != 0 {
                let l = m.trailing_zeros() as usize;
                m &= m - 1;
                let blocks = &bvh.blocks[first + nt..first + nt + ns];
                if blocks
                    .iter()
                    .any(|b| spheres4(b, &rays[l], rays[l].t_max).is_some())
                {
                    left &= !(1 << l);
                }
            }
        }
        mask & !left
    }
}

/// A copy of the packet traversal compiled for a target feature set.
macro_rules! packet_copy {
    ($features:literal, $intersect:ident, $occluded:ident) => {
        /// The packet's closest hits (`avx::intersect8_impl`) compiled with the target
        /// features of this copy.
        ///
        /// # Safety
        /// The CPU must have every feature the copy is compiled for (its `target_feature`
        /// list: avx2 and fma, and avx512f and avx512vl for the AVX-512 copy).
        #[cfg(target_arch = "x86_64")]
        #[target_feature(enable = $features)]
        unsafe fn $intersect(
            bvh: &Bvh,
            rays: &[Ray; PACKET],
            active: u32,
        ) -> [Option<BvhHit>; PACKET] {
            // SAFETY: every copy's features include avx2 and fma, and the caller guarantees
            // the CPU has them (this function's contract): what `intersect8_impl` needs.
            unsafe { avx::intersect8_impl(bvh, rays, active) }
        }

        /// The packet's occluded lanes (`avx::occluded8_impl`) compiled with the target
        /// features of this copy.
        ///
        /// # Safety
        /// As for the closest-hit copy: the CPU must have every feature it is compiled for.
        #[cfg(target_arch = "x86_64")]
        #[target_feature(enable = $features)]
        unsafe fn $occluded(bvh: &Bvh, rays: &[Ray; PACKET], active: u32) -> u32 {
            // SAFETY: as in the closest-hit copy: avx2 and fma, which the caller guarantees,
            // are what `occluded8_impl` needs.
            unsafe { avx::occluded8_impl(bvh, rays, active) }
        }
    };
}

packet_copy!("avx2,fma", intersect8_avx2, occluded8_avx2);
packet_copy!(
    "avx2,fma,avx512f,avx512vl",
    intersect8_avx512,
    occluded8_avx512
);

#[cfg(test)]
mod tests {
    use super::*;
    use crate::accel::bvh::Simd;
    use crate::accel::test_inputs::{next, point};
    use crate::shapes::{Shapes, Sphere, TriangleMesh};
    use glam::Vec3;

    /// A soup of `soup` small triangles, a grid of `grid` x `grid` quads (sharing edges and
    /// vertices) and `spheres` spheres.
    fn scene(s: &mut u64, soup: usize, grid: i32, spheres: usize) -> Shapes {
        let mut positions = Vec::new();
        for _ in 0..soup {
            let a = point(s);
            positions.push(a);
            positions.push(a + point(s) * 0.15);
            positions.push(a + point(s) * 0.15);
        }
        // a grid of quads in the plane z = 0.25: shared edges and vertices
        for i in 0..grid {
            for j in 0..grid {
                let q = |di: i32, dj: i32| {
                    Vec3::new(
                        (i + di) as f32 * 0.25 - 1.0,
                        (j + dj) as f32 * 0.25 - 1.0,
                        0.25,
                    )
                };
                positions.extend([q(0, 0), q(1, 0), q(1, 1), q(0, 0), q(1, 1), q(0, 1)]);
            }
        }
        let mut shapes = Shapes {
            meshes: vec![TriangleMesh::soup(positions, 0)],
            ..Default::default()
        };
        for _ in 0..spheres {
            shapes.push(Sphere::new(point(s), 0.06), 0);
        }
        shapes
    }

    /// Eight rays: from nearly one point in nearly one direction (a pixel's samples), or
    /// from anywhere in any direction; some along an axis, some with a short interval, some
    /// with an interval that starts below +0.
    fn packet(s: &mut u64, case: usize) -> [Ray; PACKET] {
        let (o, d) = (point(s) * 1.5, point(s));
        std::array::from_fn(|l| {
            let mut ray = match case % 3 {
                0 => Ray::new(o + point(s) * 0.01, d + point(s) * 0.05),
                1 => Ray::new(o + point(s) * 0.2, d + point(s) * 0.5),
                _ => Ray::new(point(s) * 1.5, point(s)),
            };
            if l == 5 && case.is_multiple_of(4) {
                // along -z, through the grid's vertices and edges
                let g = |x: f32| (x * 4.0).round() / 4.0;
                ray = Ray::new(Vec3::new(g(o.x), g(o.y), 3.0), Vec3::new(0.0, 0.0, -1.0));
            }
            if l % 3 == 1 && case.is_multiple_of(5) {
                ray.t_max = 0.7;
            }
            // intervals starting behind the origin, and at -0.0 (both traced one at a time)
            if l % 4 == 2 && case % 6 == 1 {
                ray.t_min = -1.0;
            }
            if l == 7 && case % 6 == 2 {
                ray.t_min = -0.0;
            }
            ray
        })
    }

    /// A lane's packet hit is the one-ray hit: the same bits of t, u, v and the same
    /// primitive, except a different primitive at exactly the same distance (a tie). The
    /// any-hit masks are the same. For every instruction set this CPU has, the lanes of
    /// random masks, a large tree and a tree of one node (which takes diverging packets too).
    #[test]
    fn packet_hits_equal_single_ray_hits() {
        let mut s = 0x009a_c4e7_u64;
        let large = scene(&mut s, 2000, 8, 16);
        packets_against_single_rays(&large, 6000, &mut s, 20_000);
        let small = scene(&mut s, 24, 3, 2);
        assert_eq!(Bvh::build(&small).nodes.len(), 1);
        packets_against_single_rays(&small, 6000, &mut s, 2_000);
    }

    /// `cases` packets through the tree over `shapes`, each lane against its ray alone, with
    /// at least `at_least` hits and blocked rays compared.
    fn packets_against_single_rays(shapes: &Shapes, cases: usize, s: &mut u64, at_least: usize) {
        let mut bvh = Bvh::build(shapes);
        let levels: Vec<Simd> = [Simd::Portable, Simd::Avx2, Simd::Avx512]
            .into_iter()
            .filter(|&l| l as u8 <= bvh.simd as u8)
            .collect();
        let (mut hits, mut ties, mut blocked) = (0, 0, 0);
        for case in 0..cases {
            let rays = packet(s, case);
            let active = if case % 7 == 0 {
                (next(s) * 256.0) as u32
            } else {
                0xff
            };
            for &level in &levels {
                bvh.simd = level;
                let got = intersect8(&bvh, &rays, active);
                let occluded = occluded8(&bvh, &rays, active);
                for (l, ray) in rays.iter().enumerate() {
                    let want = bvh_traverse::intersect(&bvh, shapes, ray);
                    let want_occluded = bvh_traverse::occluded(&bvh, shapes, ray);
                    if active & (1 << l) == 0 {
                        assert_eq!(got[l], None);
                        assert_eq!(occluded & (1 << l), 0);
                        continue;
                    }
                    assert_eq!(
                        occluded & (1 << l) != 0,
                        want_occluded,
                        "case {case} lane {l}"
                    );
                    match (got[l], want) {
                        (None, None) => {}
                        (Some(g), Some(w)) if g.id == w.id => {
                            assert_eq!(
                                (g.t.to_bits(), g.u.to_bits(), g.v.to_bits()),
                                (w.t.to_bits(), w.u.to_bits(), w.v.to_bits()),
                                "case {case} lane {l} {level:?}"
                            );
                            hits += 1;
                        }
                        (Some(g), Some(w)) => {
                            assert_eq!(g.t, w.t, "case {case} lane {l}: {g:?} {w:?}");
                            ties += 1;
                        }
                        (g, w) => panic!("case {case} lane {l} {level:?}: {g:?} against {w:?}"),
                    }
                    blocked += want_occluded as usize;
                }
            }
        }
        assert!(hits > at_least, "too few hits to compare: {hits}");
        assert!(
            blocked > at_least,
            "too few blocked rays to compare: {blocked}"
        );
        assert!(ties < hits / 100, "{ties} ties");
    }

    /// The empty tree hits nothing, and no lane outside the mask is traced.
    #[test]
    fn empty_tree_and_empty_mask() {
        let bvh = Bvh::default();
        let rays = [Ray::new(Vec3::ZERO, Vec3::Z); PACKET];
        assert_eq!(intersect8(&bvh, &rays, 0xff), [None; PACKET]);
        assert_eq!(occluded8(&bvh, &rays, 0xff), 0);
        let mut s = 7u64;
        let bvh = Bvh::build(&scene(&mut s, 100, 2, 2));
        assert_eq!(intersect8(&bvh, &rays, 0), [None; PACKET]);
        assert_eq!(occluded8(&bvh, &rays, 0), 0);
    }
}
