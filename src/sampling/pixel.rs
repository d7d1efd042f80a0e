//! Where inside its pixel each sample goes: stratified (jittered) sampling.

/// How the samples of one pixel are placed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SamplerKind {
    /// Jittered grid or Latin hypercube in every dimension (see [`stratify`] and
    /// [`super::Sampler`]); 1 sample = the pixel centre.
    Stratified,
    /// Every sample uniform over the pixel, independently (Mitsuba's `independent`).
    Independent,
    /// Owen-scrambled Sobol points, padded pair by pair, as pbrt-v4's `PaddedSobolSampler`
    /// and Cycles' Sobol-Burley place them (see [`super::sobol`]). Mitsuba's `ldsampler`, also
    /// a scrambled (0,2)-sequence, loads as this.
    Sobol,
}

impl SamplerKind {
    /// The sampler called `name` in TOML scenes and on the command line, or the message
    /// that names the ones there are.
    pub fn from_name(name: &str) -> Result<SamplerKind, String> {
        match name {
            "stratified" => Ok(SamplerKind::Stratified),
            "independent" => Ok(SamplerKind::Independent),
            "sobol" => Ok(SamplerKind::Sobol),
            other => Err(format!(
                "unknown sampler `{other}` (expected one of stratified, independent, sobol)"
            )),
        }
    }
}

/// The pixel reconstruction filter, applied by filter importance sampling: each sample is
/// placed around the pixel centre with the filter's distribution and counts with weight 1
/// (pbrt-v4, section 8.8.1: the estimate of the filtered image is unbiased and each sample
/// lands in exactly one pixel, which keeps rendering deterministic per pixel).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum PixelFilter {
    /// Uniform over the pixel (Mitsuba's `box`): the plain mean of its samples.
    Box,
    /// The tent 1 - |x| / r on [-r, r] per axis (Mitsuba's `tent`, r = 1 pixel).
    Tent { radius: f32 },
    /// A Gaussian of standard deviation `stddev` pixels, truncated at 4 stddev (Mitsuba's
    /// `gaussian`, stddev 0.5).
    Gaussian { stddev: f32 },
}

impl PixelFilter {
    /// Where a sample with uniform numbers `u` in [0, 1)^2 falls, from the pixel's top-left
    /// corner in pixels.
    pub fn place(&self, u: (f32, f32)) -> (f32, f32) {
        match *self {
            PixelFilter::Box => u,
            PixelFilter::Tent { radius } => {
                // inverse of the tent's cumulative distribution on [-1, 1]
                let inv = |u: f32| {
                    if u < 0.5 {
                        -1.0 + (2.0 * u).sqrt()
                    } else {
                        1.0 - (2.0 - 2.0 * u).sqrt()
                    }
                };
                (0.5 + radius * inv(u.0), 0.5 + radius * inv(u.1))
            }
            PixelFilter::Gaussian { stddev } => {
                // the 2D Gaussian in polar form: the radius has the cumulative distribution
                // 1 - exp(-r^2 / 2σ^2), truncated at R = 4σ and inverted exactly
                let r_max = 4.0 * stddev;
                let mass = 1.0 - (-r_max * r_max / (2.0 * stddev * stddev)).exp();
                let r = stddev * (-2.0 * (1.0 - u.0 * mass).ln()).sqrt();
                let (sin_phi, cos_phi) = super::sincos::sin_cos_turns(u.1);
                (0.5 + r * cos_phi, 0.5 + r * sin_phi)
            }
        }
    }
}

/// The position in [0, 1)^2 of stratum `index` out of `spp`, jittered by (jx, jy).
///
/// * A square count n^2 splits the pixel into an n x n grid with one jittered sample per cell
///   (R. Cook, "Stochastic sampling in computer graphics", 1986).
/// * Any other count uses Latin hypercube (N-rooks) sampling: sample i falls in column i and
///   in row σ(i) for a permutation σ of the pixel, both jittered (M. McKay et al., 1979;
///   P. Shirley, 1991), so every sample still has the uniform distribution over the pixel.
///
/// Averaging the samples with equal weights is the box filter, and it is unbiased because each
/// sample is uniform over the pixel.
#[inline]
pub fn stratify(index: u32, spp: u32, pixel_key: u64, jx: f32, jy: f32) -> (f32, f32) {
    let n = (spp as f64).sqrt() as u32;
    if n * n == spp {
        let (cx, cy) = (index % n, index / n);
        return ((cx as f32 + jx) / n as f32, (cy as f32 + jy) / n as f32);
    }
    let row = permute(index, spp, pixel_key);
    (
        (index as f32 + jx) / spp as f32,
        (row as f32 + jy) / spp as f32,
    )
}

/// A pseudo-random permutation of 0..n evaluated at i, by cycle-walking a keyed bijection
/// on the next power of two (A. Kensler, "Correlated Multi-Jittered Sampling", Pixar 2013,
/// section 3: the idea of hashing within a power-of-two domain and rejecting values >= n).
#[inline]
pub fn permute(i: u32, n: u32, key: u64) -> u32 {
    let mask = n.next_power_of_two() - 1;
    let k = key as u32 | 1;
    let mut x = i;
    loop {
        // each step is a bijection on [0, mask]: xor with a constant, multiply by an odd
        // number and xor-shift, all modulo a power of two
        x ^= (key >> 32) as u32 & mask;
        x = x.wrapping_mul(k) & mask;
        x ^= (x & mask) >> 3;
        x = x.wrapping_mul(0x2c1b3c6d | 1) & mask;
        x ^= x >> 5;
        x &= mask;
        if x < n {
            return x;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sampling::SampleRng;

    /// The filters place samples with their own distribution: mean at the centre, and the
    /// variance per axis r^2 / 6 for the tent, σ^2 for the Gaussian (truncation at 4σ aside).
    #[test]
    fn filter_sample_moments() {
        for (filter, var) in [
            (PixelFilter::Box, 1.0 / 12.0),
            (PixelFilter::Tent { radius: 1.0 }, 1.0 / 6.0),
            (PixelFilter::Gaussian { stddev: 0.5 }, 0.25),
        ] {
            let n = 200_000;
            let (mut sx, mut sxx) = (0.0f64, 0.0f64);
            let mut rng = SampleRng::new(5, 0, 0, 0);
            for _ in 0..n {
                let (x, _) = filter.place((rng.next_f32(), rng.next_f32()));
                let x = x as f64 - 0.5;
                sx += x;
                sxx += x * x;
            }
            let mean = sx / n as f64;
            let v = sxx / n as f64 - mean * mean;
            assert!(mean.abs() < 0.005, "{filter:?}: mean {mean}");
            assert!(
                (v - var).abs() < 0.01 * var + 0.001,
                "{filter:?}: variance {v} vs {var}"
            );
        }
    }

    #[test]
    fn square_counts_fill_every_cell_once() {
        let spp = 16;
        let mut cells = [0; 16];
        for i in 0..spp {
            let mut rng = SampleRng::new(3, 1, 2, i);
            let (x, y) = stratify(i, spp, 99, rng.next_f32(), rng.next_f32());
            cells[(y * 4.0) as usize * 4 + (x * 4.0) as usize] += 1;
        }
        assert_eq!(cells, [1; 16]);
    }

    #[test]
    fn other_counts_are_latin_hypercube() {
        for spp in [2u32, 3, 5, 7, 12, 99] {
            let mut rows = vec![0; spp as usize];
            let mut cols = vec![0; spp as usize];
            for i in 0..spp {
                let mut rng = SampleRng::new(3, 1, 2, i);
                let (x, y) = stratify(i, spp, 0x1234_5678_9abc, rng.next_f32(), rng.next_f32());
                cols[(x * spp as f32) as usize] += 1;
                rows[(y * spp as f32) as usize] += 1;
            }
            assert!(rows.iter().all(|&c| c == 1), "{spp}: {rows:?}");
            assert!(cols.iter().all(|&c| c == 1), "{spp}: {cols:?}");
        }
    }
}
