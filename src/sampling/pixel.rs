//! Where inside its pixel each sample goes: stratified (jittered) sampling.

use super::SampleRng;

/// The offset in [0, 1)^2 inside the pixel of sample `index` out of `spp`.
///
/// * 1 sample goes through the pixel centre (0.5, 0.5).
/// * A square count n^2 splits the pixel into an n x n grid with one jittered sample per cell
///   (R. Cook, "Stochastic sampling in computer graphics", 1986).
/// * Any other count uses Latin hypercube (N-rooks) sampling: sample i falls in column i and
///   in row σ(i) for a permutation σ of the pixel, both jittered (M. McKay et al., 1979;
///   P. Shirley, 1991), so every sample still has the uniform distribution over the pixel.
///
/// Averaging the samples with equal weights is the box filter, and it is unbiased because each
/// sample is uniform over the pixel.
pub fn pixel_sample_offset(
    index: u32,
    spp: u32,
    pixel_key: u64,
    rng: &mut SampleRng,
) -> (f32, f32) {
    if spp <= 1 {
        return (0.5, 0.5);
    }
    let jx = rng.next_f32();
    let jy = rng.next_f32();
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
fn permute(i: u32, n: u32, key: u64) -> u32 {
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

    #[test]
    fn one_sample_is_the_centre() {
        let mut rng = SampleRng::new(0, 0, 0, 0);
        assert_eq!(pixel_sample_offset(0, 1, 0, &mut rng), (0.5, 0.5));
    }

    #[test]
    fn square_counts_fill_every_cell_once() {
        let spp = 16;
        let mut cells = [0; 16];
        for i in 0..spp {
            let mut rng = SampleRng::new(3, 1, 2, i);
            let (x, y) = pixel_sample_offset(i, spp, 99, &mut rng);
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
                let (x, y) = pixel_sample_offset(i, spp, 0x1234_5678_9abc, &mut rng);
                cols[(x * spp as f32) as usize] += 1;
                rows[(y * spp as f32) as usize] += 1;
            }
            assert!(rows.iter().all(|&c| c == 1), "{spp}: {rows:?}");
            assert!(cols.iter().all(|&c| c == 1), "{spp}: {cols:?}");
        }
    }
}
