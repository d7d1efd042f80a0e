//! A small counter-based random number generator.

/// Random numbers for one sample of one pixel: a PCG32 stream (M. O'Neill, "PCG: A Family of
/// Simple Fast Space-Efficient Statistically Good Algorithms for Random Number Generation",
/// 2014) whose state and stream are seeded by hashing (seed, pixel x, pixel y, sample index)
/// with the SplitMix64 finaliser (S. Vigna, after G. Steele et al., "Fast splittable
/// pseudorandom number generators", OOPSLA 2014).
#[derive(Clone, Copy, Debug)]
pub struct SampleRng {
    state: u64,
    inc: u64,
}

const PCG_MULT: u64 = 6364136223846793005;

#[inline]
fn splitmix64(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9e3779b97f4a7c15);
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58476d1ce4e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d049bb133111eb);
    z ^ (z >> 31)
}

impl SampleRng {
    /// The generator of sample `sample` of pixel (`x`, `y`) under `seed`.
    pub fn new(seed: u64, x: u32, y: u32, sample: u32) -> Self {
        let key = splitmix64(seed ^ splitmix64(((x as u64) << 32) | y as u64));
        let state = splitmix64(key ^ sample as u64);
        let inc = (splitmix64(state ^ 0xda3e39cb94b95bdb) << 1) | 1;
        let mut rng = SampleRng { state: 0, inc };
        rng.next_u32();
        rng.state = rng.state.wrapping_add(state);
        rng.next_u32();
        rng
    }

    #[inline]
    pub fn next_u32(&mut self) -> u32 {
        let old = self.state;
        self.state = old.wrapping_mul(PCG_MULT).wrapping_add(self.inc);
        let xorshifted = (((old >> 18) ^ old) >> 27) as u32;
        let rot = (old >> 59) as u32;
        xorshifted.rotate_right(rot)
    }

    /// A uniform number in [0, 1): the top 24 bits, so 1 is never returned.
    #[inline]
    pub fn next_f32(&mut self) -> f32 {
        (self.next_u32() >> 8) as f32 * (1.0 / 16_777_216.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn same_key_same_numbers_other_key_other_numbers() {
        let a: Vec<u32> = (0..4)
            .map({
                let mut r = SampleRng::new(7, 3, 4, 5);
                move |_| r.next_u32()
            })
            .collect();
        let b: Vec<u32> = (0..4)
            .map({
                let mut r = SampleRng::new(7, 3, 4, 5);
                move |_| r.next_u32()
            })
            .collect();
        assert_eq!(a, b);
        for other in [
            SampleRng::new(8, 3, 4, 5),
            SampleRng::new(7, 4, 3, 5),
            SampleRng::new(7, 3, 4, 6),
        ] {
            let mut other = other;
            let c: Vec<u32> = (0..4).map(|_| other.next_u32()).collect();
            assert_ne!(a, c);
        }
    }

    #[test]
    fn uniform_mean_and_range() {
        let mut r = SampleRng::new(1, 0, 0, 0);
        let n = 100_000;
        let mut sum = 0.0f64;
        for _ in 0..n {
            let u = r.next_f32();
            assert!((0.0..1.0).contains(&u));
            sum += u as f64;
        }
        // standard error of the mean is 1/sqrt(12 n) ~ 0.0009: 5 sigma
        assert!((sum / n as f64 - 0.5).abs() < 0.0045);
    }
}
