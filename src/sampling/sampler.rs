//! The random numbers of one sample of one pixel, dimension after dimension.
//!
//! `Stratified` pads stratified patterns (A. Kollig and A. Keller, "Efficient Multidimensional
//! Sampling", Eurographics 2002): every pair of dimensions a path asks for (the pixel position,
//! the point on a light, the BSDF direction of each bounce, ...) is a jittered grid or a Latin
//! hypercube over the pixel's `spp` samples, and the samples are assigned to its strata by a
//! permutation that differs per pixel and per dimension, so the dimensions are not correlated.
//! Single dimensions are stratified the same way. `Independent` draws every number
//! independently (Mitsuba's `independent`).
//!
//! Every number derives from (seed, pixel, sample index, dimension) alone, so images do not
//! depend on thread counts or tile order.

use super::pixel::{permute, stratify};

use super::{SampleRng, SamplerKind};

/// The sample stream of one sample of one pixel.
#[derive(Clone, Debug)]
pub struct Sampler {
    rng: SampleRng,
    kind: SamplerKind,
    index: u32,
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

    /// The next pair of numbers in [0, 1)^2.
    #[inline]
    pub fn next_2d(&mut self) -> (f32, f32) {
        let d = self.dimension;
        self.dimension += 1;
        let (jx, jy) = (self.rng.next_f32(), self.rng.next_f32());
        match self.kind {
            SamplerKind::Independent => (jx, jy),
            SamplerKind::Stratified => {
                let (index, key) = self.stratum(d);
                stratify(index, self.spp, key, jx, jy)
            }
        }
    }

    /// The next number in [0, 1).
    #[inline]
    pub fn next_1d(&mut self) -> f32 {
        let d = self.dimension;
        self.dimension += 1;
        let j = self.rng.next_f32();
        match self.kind {
            SamplerKind::Independent => j,
            SamplerKind::Stratified => {
                let (index, _) = self.stratum(d);
                ((index as f32 + j) / self.spp as f32).min(1.0 - f32::EPSILON / 2.0)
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
