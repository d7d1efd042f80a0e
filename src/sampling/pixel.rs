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

/// The pixel reconstruction filter (Mitsuba's `rfilter` plugins, Mitsuba 3.9.1
/// src/rfilters/*.cpp: the same kinds, parameters and defaults), separable: the weight of a
/// sample at offset (dx, dy) from a pixel centre is `eval(dx) * eval(dy)`.
///
/// It is applied in one of two ways ([`FilterMode`]): splatted, as Mitsuba's `ImageBlock`
/// does, each sample counting with its weight in every pixel within `radius` of it and the
/// pixel being sum(w L) / sum(w); or by filter importance sampling, each sample placed around
/// its pixel centre with the filter's distribution and counted there with weight 1 (pbrt-v4,
/// section 8.8.1; only for the filters without negative lobes: box, tent, gaussian).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum PixelFilter {
    /// Uniform over the pixel (Mitsuba's `box`, radius 0.5): the plain mean of its samples.
    Box,
    /// The tent 1 - |x| / r on [-r, r] per axis (Mitsuba's `tent`, r = 1 pixel).
    Tent { radius: f32 },
    /// A Gaussian of standard deviation `stddev` pixels, truncated at 4 stddev (Mitsuba's
    /// `gaussian`, stddev 0.5), shifted down to reach 0 there as Mitsuba's is.
    Gaussian { stddev: f32 },
    /// The Mitchell-Netravali cubic of radius 2 (D. Mitchell and A. Netravali, "Reconstruction
    /// filters in computer graphics", SIGGRAPH 1988): Mitsuba's `mitchell` (B = C = 1/3) and
    /// `catmullrom` (B = 0, C = 1/2). It has negative lobes.
    Mitchell { b: f32, c: f32 },
    /// The windowed sinc sinc(x) sinc(x / lobes) on [-lobes, lobes] (Mitsuba's `lanczos`,
    /// 3 lobes). It has negative lobes.
    Lanczos { lobes: u32 },
}

/// How the reconstruction filter is applied (a render setting).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum FilterMode {
    /// Each sample is splatted with the filter's weight into every pixel it covers, and each
    /// pixel is divided by its sum of weights, as Mitsuba does: the default, which matches
    /// Mitsuba's images and their noise.
    #[default]
    Splat,
    /// Filter importance sampling: each sample lands in one pixel. Filters with negative lobes
    /// (mitchell, catmullrom, lanczos) cannot be sampled so and are splatted anyway.
    Importance,
}

impl FilterMode {
    /// The mode called `name` in TOML scenes and on the command line.
    pub fn from_name(name: &str) -> Result<FilterMode, String> {
        match name {
            "splat" => Ok(FilterMode::Splat),
            "importance" => Ok(FilterMode::Importance),
            other => Err(format!(
                "unknown filter mode `{other}` (expected splat or importance)"
            )),
        }
    }
}

impl PixelFilter {
    /// Half the width of the filter's support, in pixels.
    pub fn radius(&self) -> f32 {
        match *self {
            PixelFilter::Box => 0.5,
            PixelFilter::Tent { radius } => radius,
            PixelFilter::Gaussian { stddev } => 4.0 * stddev,
            PixelFilter::Mitchell { .. } => 2.0,
            PixelFilter::Lanczos { lobes } => lobes as f32,
        }
    }

    /// Whether the filter can be importance sampled (it is nowhere negative).
    pub fn can_be_sampled(&self) -> bool {
        !matches!(
            self,
            PixelFilter::Mitchell { .. } | PixelFilter::Lanczos { .. }
        )
    }

    /// Whether `mode` splats this filter's samples (the box filter is one pixel wide: its
    /// samples stay in their pixel either way, and take the one-pixel path).
    pub fn splats(&self, mode: FilterMode) -> bool {
        *self != PixelFilter::Box && (mode == FilterMode::Splat || !self.can_be_sampled())
    }

    /// The filter's weight at offset `x` pixels from a pixel centre, along one axis (Mitsuba
    /// 3.9.1 src/rfilters/*.cpp `eval`).
    #[inline]
    pub fn eval(&self, x: f32) -> f32 {
        let x = x.abs();
        match *self {
            PixelFilter::Box => {
                if x <= 0.5 {
                    1.0
                } else {
                    0.0
                }
            }
            PixelFilter::Tent { radius } => (1.0 - x / radius).max(0.0),
            PixelFilter::Gaussian { stddev } => {
                let alpha = -0.5 / (stddev * stddev);
                let r = 4.0 * stddev;
                ((alpha * x * x).exp() - (alpha * r * r).exp()).max(0.0)
            }
            PixelFilter::Mitchell { b, c } => {
                let (x2, x3) = (x * x, x * x * x);
                let v = if x < 1.0 {
                    (12.0 - 9.0 * b - 6.0 * c) * x3
                        + (-18.0 + 12.0 * b + 6.0 * c) * x2
                        + (6.0 - 2.0 * b)
                } else if x < 2.0 {
                    (-b - 6.0 * c) * x3
                        + (6.0 * b + 30.0 * c) * x2
                        + (-12.0 * b - 48.0 * c) * x
                        + (8.0 * b + 24.0 * c)
                } else {
                    0.0
                };
                v / 6.0
            }
            PixelFilter::Lanczos { lobes } => {
                let n = lobes as f32;
                if x >= n {
                    return 0.0;
                }
                let sinc = |t: f32| {
                    if t < 1e-5 {
                        1.0
                    } else {
                        let pt = std::f32::consts::PI * t;
                        pt.sin() / pt
                    }
                };
                sinc(x) * sinc(x / n)
            }
        }
    }

    /// Where a sample with uniform numbers `u` in [0, 1)^2 falls, from the pixel's top-left
    /// corner in pixels, by filter importance sampling (uniform over the pixel for the
    /// filters that cannot be sampled, which are splatted instead).
    pub fn place(&self, u: (f32, f32)) -> (f32, f32) {
        match *self {
            PixelFilter::Box | PixelFilter::Mitchell { .. } | PixelFilter::Lanczos { .. } => u,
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

    /// The weights are Mitsuba's: values of `eval` printed by Mitsuba 3.9.1 `scalar_rgb`
    /// (`mi.load_dict({'type': ...}).eval(x)`) at x = 0, 0.3, 0.5, 0.9, 1.2, 1.7, 2.5 (its
    /// Gaussian's own exp differs by up to 8e-4).
    #[test]
    fn filter_weights_as_mitsuba() {
        let cases: [(PixelFilter, [f32; 7], f32); 7] = [
            (
                PixelFilter::Tent { radius: 1.0 },
                [1.0, 0.7, 0.5, 0.1, 0.0, 0.0, 0.0],
                1e-6,
            ),
            (
                PixelFilter::Tent { radius: 1.5 },
                [1.0, 0.8, 0.6666666, 0.4, 0.1999999, 0.0, 0.0],
                1e-6,
            ),
            (
                PixelFilter::Gaussian { stddev: 0.5 },
                [
                    0.9992471, 0.8350478, 0.606423, 0.1974711, 0.0558084, 0.0027441, 0.0,
                ],
                1e-3,
            ),
            (
                PixelFilter::Mitchell {
                    b: 1.0 / 3.0,
                    c: 1.0 / 3.0,
                },
                [
                    0.888889, 0.740389, 0.5347223, 0.1193889, -0.0142223, -0.0194999, 0.0,
                ],
                1e-6,
            ),
            (
                PixelFilter::Mitchell { b: 0.0, c: 0.5 },
                [1.0, 0.8155, 0.5625, 0.0685, -0.0640001, -0.0314999, 0.0],
                1e-6,
            ),
            (
                PixelFilter::Lanczos { lobes: 3 },
                [
                    1.0, 0.8443431, 0.6079271, 0.0938159, -0.1180006, -0.0832311, 0.0243171,
                ],
                1e-6,
            ),
            (
                PixelFilter::Lanczos { lobes: 2 },
                [
                    1.0, 0.8269746, 0.5731592, 0.0763568, -0.078667, -0.0257535, 0.0,
                ],
                1e-6,
            ),
        ];
        for (filter, values, tolerance) in cases {
            for (x, v) in [0.0, 0.3, 0.5, 0.9, 1.2, 1.7, 2.5].iter().zip(values) {
                let w = filter.eval(*x);
                assert!(
                    (w - v).abs() <= tolerance,
                    "{filter:?} at {x}: {w}, not {v}"
                );
                assert_eq!(filter.eval(-*x), w);
            }
        }
        assert_eq!(PixelFilter::Gaussian { stddev: 0.3 }.radius(), 1.2);
        assert_eq!(PixelFilter::Lanczos { lobes: 3 }.radius(), 3.0);
    }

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
