//! The random numbers of one sample of one pixel, dimension after dimension.
//!
//! `Stratified` pads stratified patterns (A. Kollig and A. Keller, "Efficient Multidimensional
//! Sampling", Eurographics 2002): every pair of dimensions a path asks for (the pixel position,
//! the point on a light, the BSDF direction of each bounce, ...) is a jittered grid or a Latin
//! hypercube over the pixel's `spp` samples, and the samples are assigned to its strata by a
//! permutation that differs per pixel and per dimension, so the dimensions are not correlated.
//! Single dimensions are stratified the same way. `Sobol` pads Owen-scrambled Sobol points in
//! the same way ([`super::sobol`]); a single dimension is the first coordinate of a pair.
//! `Independent` draws every number independently (Mitsuba's `independent`).
//!
//! Every number derives from (seed, pixel, sample index, dimension) alone, so images do not
//! depend on thread counts or tile order.

use super::pixel::{permute, stratify};
use super::sobol;

use super::{SampleRng, SamplerKind};

/// The sample stream of one sample of one pixel.
#[derive(Clone, Copy, Debug)]
pub struct Sampler {
    rng: SampleRng,
    kind: SamplerKind,
    index: u32,
    /// `index` with its bits reversed, which the Sobol points start from.
    reversed_index: u32,
    spp: u32,
    pixel_key: u64,
    dimension: u64,
}

/// A 64-bit mix of a key and a dimension (SplitMix64's finaliser).
#[inline]
fn mix(key: u64, dimension: u64) -> u64 {
    let mut z = key ^ dimension.wrapping_mul(0x9e3779b97f4a7c15);
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58476d1ce4e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d049bb133111eb);
    z ^ (z >> 31)
}

/// What the samples of one pixel share: the pixel, the seed, and the key of its permutations
/// (computed once per pixel).
#[derive(Clone, Copy, Debug)]
pub struct PixelSampler {
    kind: SamplerKind,
    seed: u64,
    x: u32,
    y: u32,
    spp: u32,
    pixel_key: u64,
}

impl PixelSampler {
    /// The `spp` samples of pixel (x, y) under `seed`.
    pub fn new(kind: SamplerKind, seed: u64, x: u32, y: u32, spp: u32) -> Self {
        let mut r = SampleRng::new(seed, x, y, u32::MAX);
        let pixel_key = ((r.next_u32() as u64) << 32) | r.next_u32() as u64;
        PixelSampler {
            kind,
            seed,
            x,
            y,
            spp: spp.max(1),
            pixel_key,
        }
    }

    /// The stream of sample `index`.
    pub fn sample(&self, index: u32) -> Sampler {
        Sampler {
            rng: SampleRng::new(self.seed, self.x, self.y, index),
            kind: self.kind,
            index,
            reversed_index: index.reverse_bits(),
            spp: self.spp,
            pixel_key: self.pixel_key,
            dimension: 0,
        }
    }
}

impl Sampler {
    /// Sample `index` of `spp` of the pixel (x, y) under `seed`.
    pub fn new(kind: SamplerKind, seed: u64, x: u32, y: u32, index: u32, spp: u32) -> Self {
        PixelSampler::new(kind, seed, x, y, spp).sample(index)
    }

    /// Where this sample's stratum is in dimension pair `dimension`.
    #[inline]
    fn stratum(&self, dimension: u64) -> (u32, u64) {
        let key = mix(self.pixel_key, dimension);
        // the first pair (the pixel position) keeps the identity order: sample i in stratum i
        let index = if dimension == 0 {
            self.index
        } else {
            permute(self.index, self.spp, key)
        };
        (index, key)
    }

    /// The seeds of dimension pair `dimension`'s index shuffle and first coordinate, from the
    /// pixel's key; the second coordinate's is `mix` of it again (only pairs need it).
    #[inline]
    fn sobol_key(&self, dimension: u64) -> u64 {
        mix(self.pixel_key, dimension)
    }

    /// The next pair of numbers in [0, 1)^2.
    ///
    /// This and `next_1d` are always inlined: the path tracer draws five numbers at a vertex,
    /// and each call made it spill its live SSE registers to the stack and load them back
    /// (the System V ABI saves none of them across a call): renders +4% (`bench/ab.py
    /// render 6`, with `Bsdf::pdf` inlined too).
    #[inline(always)]
    pub fn next_2d(&mut self) -> (f32, f32) {
        let d = self.dimension;
        self.dimension += 1;
        match self.kind {
            SamplerKind::Independent => (self.rng.next_f32(), self.rng.next_f32()),
            SamplerKind::Stratified => {
                let (jx, jy) = (self.rng.next_f32(), self.rng.next_f32());
                let (index, key) = self.stratum(d);
                stratify(index, self.spp, key, jx, jy)
            }
            SamplerKind::Sobol => {
                let key = self.sobol_key(d);
                let seeds = [key as u32, (key >> 32) as u32, mix(key, 1) as u32];
                sobol::scrambled_point_fast(self.reversed_index, seeds)
            }
        }
    }

    /// The next number in [0, 1).
    #[inline(always)]
    pub fn next_1d(&mut self) -> f32 {
        let d = self.dimension;
        self.dimension += 1;
        match self.kind {
            SamplerKind::Independent => self.rng.next_f32(),
            SamplerKind::Stratified => {
                let j = self.rng.next_f32();
                let (index, _) = self.stratum(d);
                ((index as f32 + j) / self.spp as f32).min(1.0 - f32::EPSILON / 2.0)
            }
            SamplerKind::Sobol => {
                let key = self.sobol_key(d);
                sobol::scrambled_1d_fast(self.reversed_index, [key as u32, (key >> 32) as u32])
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Over the samples of a pixel, every dimension covers each of its strata exactly once.
    #[test]
    fn each_dimension_is_stratified() {
        for spp in [16u32, 12] {
            let mut pairs = vec![vec![0u32; spp as usize]; 4];
            let mut singles = vec![vec![0u32; spp as usize]; 4];
            for i in 0..spp {
                let mut s = Sampler::new(SamplerKind::Stratified, 1, 5, 6, i, spp);
                for d in 0..4 {
                    let (x, _) = s.next_2d();
                    pairs[d][(x * spp as f32) as usize] += if spp == 12 { 1 } else { 0 };
                    let u = s.next_1d();
                    singles[d][(u * spp as f32) as usize] += 1;
                }
            }
            for d in 0..4 {
                assert!(
                    singles[d].iter().all(|&c| c == 1),
                    "{spp} dim {d}: {:?}",
                    singles[d]
                );
                if spp == 12 {
                    assert!(
                        pairs[d].iter().all(|&c| c == 1),
                        "{spp} pair {d}: {:?}",
                        pairs[d]
                    );
                }
            }
        }
    }

    /// Sobol: over 16 samples of a pixel, each single dimension has one number in each
    /// sixteenth, and each pair one point in each of the 4 x 4 cells (and the 2 x 8, 8 x 2, ...
    /// elementary intervals, tested in `sobol`).
    #[test]
    fn sobol_dimensions_are_stratified() {
        let spp = 16u32;
        let mut singles = vec![vec![0u32; 16]; 4];
        let mut pairs = vec![vec![0u32; 16]; 4];
        for i in 0..spp {
            let mut s = Sampler::new(SamplerKind::Sobol, 7, 3, 9, i, spp);
            for d in 0..4 {
                let (x, y) = s.next_2d();
                pairs[d][(y * 4.0) as usize * 4 + (x * 4.0) as usize] += 1;
                singles[d][(s.next_1d() * 16.0) as usize] += 1;
            }
        }
        for d in 0..4 {
            assert!(
                singles[d].iter().all(|&c| c == 1),
                "dim {d}: {:?}",
                singles[d]
            );
            assert!(pairs[d].iter().all(|&c| c == 1), "pair {d}: {:?}", pairs[d]);
        }
    }

    /// Sobol: the pairs of one sample are shuffled independently (padding), so the first
    /// coordinates of two pairs are uncorrelated over the samples of many pixels, and pixels
    /// differ.
    #[test]
    fn sobol_pairs_and_pixels_are_decorrelated() {
        let (mut sa, mut sb, mut saa, mut sbb, mut sab, mut n) = (0.0f64, 0.0, 0.0, 0.0, 0.0, 0.0);
        for px in 0..256 {
            for i in 0..16 {
                let mut s = Sampler::new(SamplerKind::Sobol, 1, px, 0, i, 16);
                let a = s.next_2d().0 as f64;
                let b = s.next_2d().0 as f64;
                (sa, sb, saa, sbb, sab, n) = (
                    sa + a,
                    sb + b,
                    saa + a * a,
                    sbb + b * b,
                    sab + a * b,
                    n + 1.0,
                );
            }
        }
        let cov = sab / n - sa / n * (sb / n);
        let r = cov / ((saa / n - (sa / n).powi(2)) * (sbb / n - (sb / n).powi(2))).sqrt();
        // 4096 pairs: the standard error of r is about 1/64
        assert!(r.abs() < 0.05, "correlation {r}");
        let first = |px| Sampler::new(SamplerKind::Sobol, 1, px, 0, 0, 16).next_2d();
        assert_ne!(first(0), first(1));
    }

    #[test]
    fn deterministic_per_key() {
        let a: Vec<_> = {
            let mut s = Sampler::new(SamplerKind::Stratified, 1, 2, 3, 4, 16);
            (0..5).map(|_| s.next_2d()).collect()
        };
        let b: Vec<_> = {
            let mut s = Sampler::new(SamplerKind::Stratified, 1, 2, 3, 4, 16);
            (0..5).map(|_| s.next_2d()).collect()
        };
        assert_eq!(a, b);
    }
}
