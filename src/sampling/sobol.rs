//! Owen-scrambled Sobol points, two dimensions at a time: the `sobol` sampler.
//!
//! B. Burley, "Practical Hash-based Owen Scrambling", JCGT 9(4), 2020. Each pair of dimensions
//! a path asks for (the pixel position, a light sample, a BSDF sample, ...) is the first two
//! dimensions of the Sobol sequence, a (0,2)-sequence in base 2:
//! * the sample index is shuffled by a nested uniform (Owen) scramble with a seed of its own
//!   for every pixel and pair ("padding"), so that the pairs are not correlated with each
//!   other;
//! * the two coordinates are Owen-scrambled, each with its own seed.
//!
//! Owen scrambling permutes the digits of a point in base 2 such that digit k's flip depends
//! only on the digits before it, so it keeps the net structure: over 2^m samples of a pixel,
//! every elementary interval of area 2^-m (2^-a wide and 2^-(m-a) high, any a) holds exactly
//! one point of each pair (tested below), and each point is uniform over [0, 1)^2. For other
//! sample counts the points are a prefix of such a net: still stratified, less strictly.

/// Direction numbers of the Sobol sequence's second dimension (primitive polynomial x + 1):
/// v_0 = 1/2 and v_k = v_{k-1} xor v_{k-1} / 2 in 32-bit fixed point, the rows of Pascal's
/// triangle mod 2 (I. M. Sobol', 1967; S. Joe and F. Y. Kuo, 2008, dimension 2).
const fn second_dimension() -> [u32; 32] {
    let mut v = [0u32; 32];
    v[0] = 1 << 31;
    let mut k = 1;
    while k < 32 {
        v[k] = v[k - 1] ^ (v[k - 1] >> 1);
        k += 1;
    }
    v
}

/// The second dimension's matrix M applied to each byte of a number: entry [b][x] is the xor
/// of the direction numbers of the set bits of x << 8b, so a point costs four lookups instead
/// of a loop over 32 bits. With `reversed`, entry [b][x] is `rev(M rev(x << 8b))` instead
/// (see [`REVERSED_TABLE`]).
const fn byte_tables(reversed: bool) -> [[u32; 256]; 4] {
    let v = second_dimension();
    let mut t = [[0u32; 256]; 4];
    let mut b = 0;
    while b < 4 {
        let mut x = 0;
        while x < 256 {
            let mut acc = 0u32;
            let mut bit = 0;
            while bit < 8 {
                // bit 8b + bit of n is bit 31 - 8b - bit of rev(n)
                let k = if reversed {
                    31 - 8 * b - bit
                } else {
                    8 * b + bit
                };
                if x & (1 << bit) != 0 {
                    acc ^= v[k];
                }
                bit += 1;
            }
            t[b][x] = if reversed { acc.reverse_bits() } else { acc };
            x += 1;
        }
        b += 1;
    }
    t
}

/// The byte tables of M.
const BYTE_TABLE: [[u32; 256]; 4] = byte_tables(false);

/// Point `index` of the first two Sobol dimensions, as 32-bit binary fractions: the first is
/// the van der Corput radical inverse (the bits of the index reversed), the second the index
/// times the matrix of the second dimension's direction numbers.
#[inline]
pub fn sobol_2d(index: u32) -> (u32, u32) {
    let b = index.to_le_bytes();
    let y = BYTE_TABLE[0][b[0] as usize]
        ^ BYTE_TABLE[1][b[1] as usize]
        ^ BYTE_TABLE[2][b[2] as usize]
        ^ BYTE_TABLE[3][b[3] as usize];
    (index.reverse_bits(), y)
}

/// A hash of `x` under `seed` in which bit k of the result depends only on bits 0..=k of
/// `x`: adding a number carries upwards, multiplying by an odd number is a bijection whose
/// bit k depends on the bits up to k, and `x ^= x * c` with an even c flips bit k by a
/// function of the bits below it. So it is a bijection, and on the reversed bits of a fraction
/// it is an Owen scramble. The constants are N. Vegdahl's ("Building a better LK hash",
/// psychopath.io, 2021, also Cycles' `reversed_bit_owen`), which randomise the high bits
/// better than Laine and Karras' (2011) and Burley's (2020) own.
#[inline]
fn laine_karras_permutation(mut x: u32, seed: u32) -> u32 {
    x ^= x.wrapping_mul(0x3d20_adea);
    x = x.wrapping_add(seed);
    x = x.wrapping_mul((seed >> 16) | 1);
    x ^= x.wrapping_mul(0x0552_6c56);
    x ^= x.wrapping_mul(0x53a2_2864);
    x
}

/// The nested uniform (Owen) scramble of the binary fraction `x` under `seed`: whether digit
/// k is flipped depends only on the digits before it (Burley 2020).
#[inline]
pub fn owen_scramble(x: u32, seed: u32) -> u32 {
    laine_karras_permutation(x.reverse_bits(), seed).reverse_bits()
}

/// The 32-bit fraction `x` as an f32 in [0, 1): its top 24 bits, which f32 holds exactly.
#[inline]
pub fn to_unit(x: u32) -> f32 {
    (x >> 8) as f32 * (1.0 / (1u32 << 24) as f32)
}

/// Sample `index`'s point of a pair of dimensions whose three seeds (index shuffle, x, y)
/// are `seeds`.
#[inline]
pub fn scrambled_point(index: u32, seeds: [u32; 3]) -> (f32, f32) {
    let (x, y) = sobol_2d(owen_scramble(index, seeds[0]));
    (
        to_unit(owen_scramble(x, seeds[1])),
        to_unit(owen_scramble(y, seeds[2])),
    )
}

/// The first coordinate of [`scrambled_point`] alone (seeds: index shuffle, x), for a single
/// dimension: the van der Corput point, without the second dimension's work.
#[inline]
pub fn scrambled_1d(index: u32, seeds: [u32; 2]) -> f32 {
    to_unit(owen_scramble(
        owen_scramble(index, seeds[0]).reverse_bits(),
        seeds[1],
    ))
}

/// The reversed second coordinate of a point, straight from the bits of the scrambled index
/// before their reversal: entry [b][x] is `rev(M rev(x << 8b))`, with M the second dimension's
/// matrix. Reversal and M are linear over xor, so the entries of a number's four bytes xor to
/// `rev(M rev(n))`. [`scrambled_point_fast`] needs the second coordinate only reversed (its
/// Owen scramble reverses it first), and has the index only unreversed: so it takes no
/// reversal for the table.
const REVERSED_TABLE: [[u32; 256]; 4] = byte_tables(true);

/// [`scrambled_point`] for the index whose bits reversed are `reversed_index`, with three bit
/// reversals instead of five: the Owen scramble of the index, `rev(LK(rev(i)))`, is reversed
/// again at once by the first coordinate (the van der Corput point), so it stays unreversed,
/// and the second coordinate is made reversed by `REVERSED_TABLE`. The reversals were the
/// most of the sampler's work: a Cornell box render took 25% longer with the Sobol sampler
/// than with the independent one. Equal to `scrambled_point` bit for bit
/// (`fast_points_equal_the_definition`).
#[inline(always)]
pub fn scrambled_point_fast(reversed_index: u32, seeds: [u32; 3]) -> (f32, f32) {
    let l = laine_karras_permutation(reversed_index, seeds[0]);
    let b = l.to_le_bytes();
    let y_reversed = REVERSED_TABLE[0][b[0] as usize]
        ^ REVERSED_TABLE[1][b[1] as usize]
        ^ REVERSED_TABLE[2][b[2] as usize]
        ^ REVERSED_TABLE[3][b[3] as usize];
    (
        first_coordinate(l, seeds[1]),
        to_unit(laine_karras_permutation(y_reversed, seeds[2]).reverse_bits()),
    )
}

/// [`scrambled_1d`] for the index whose bits reversed are `reversed_index`: the first
/// coordinate of [`scrambled_point_fast`].
#[inline(always)]
pub fn scrambled_1d_fast(reversed_index: u32, seeds: [u32; 2]) -> f32 {
    first_coordinate(laine_karras_permutation(reversed_index, seeds[0]), seeds[1])
}

/// The Owen-scrambled first coordinate under `seed`, from `l`, the scrambled index before its
/// last reversal (which is the van der Corput point: the index's reversal reversed back).
#[inline(always)]
fn first_coordinate(l: u32, seed: u32) -> f32 {
    to_unit(laine_karras_permutation(l.reverse_bits(), seed).reverse_bits())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The fast points are the definition's, bit for bit, for indices and seeds of every
    /// kind.
    #[test]
    fn fast_points_equal_the_definition() {
        let mut s = 0x9e37_79b9_7f4a_7c15u64;
        let mut next = || {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            s as u32
        };
        for k in 0..20_000u32 {
            let i = if k < 256 { k } else { next() };
            let seeds = [next(), next(), next()];
            let fast = scrambled_point_fast(i.reverse_bits(), seeds);
            let slow = scrambled_point(i, seeds);
            assert_eq!(fast.0.to_bits(), slow.0.to_bits(), "{i} {seeds:?}");
            assert_eq!(fast.1.to_bits(), slow.1.to_bits(), "{i} {seeds:?}");
            let one = scrambled_1d_fast(i.reverse_bits(), [seeds[0], seeds[1]]);
            assert_eq!(
                one.to_bits(),
                scrambled_1d(i, [seeds[0], seeds[1]]).to_bits()
            );
        }
    }

    /// The first eight points of Sobol's first two dimensions, as tabulated (e.g. Joe and
    /// Kuo's generator's output): x 0, 1/2, 1/4, 3/4, 1/8, 5/8, 3/8, 7/8 and
    /// y 0, 1/2, 3/4, 1/4, 5/8, 1/8, 3/8, 7/8.
    #[test]
    fn first_points_are_sobols() {
        let x = [0.0, 0.5, 0.25, 0.75, 0.125, 0.625, 0.375, 0.875];
        let y = [0.0, 0.5, 0.75, 0.25, 0.625, 0.125, 0.375, 0.875];
        for i in 0..8 {
            let (px, py) = sobol_2d(i as u32);
            assert_eq!((to_unit(px), to_unit(py)), (x[i], y[i]), "point {i}");
        }
    }

    /// The byte table computes the same matrix product as the bit-by-bit definition.
    #[test]
    fn byte_table_is_the_matrix() {
        let v = second_dimension();
        let mut s = 0x2545_f491_4f6c_dd1du64;
        for _ in 0..1000 {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            let i = s as u32;
            let direct = (0..32)
                .filter(|b| i & (1 << b) != 0)
                .fold(0, |acc, b| acc ^ v[b]);
            assert_eq!(sobol_2d(i).1, direct, "index {i:#x}");
        }
    }

    /// Elementary intervals of area 2^-m: `a` bits of x and `m - a` of y.
    fn is_net(points: &[(f32, f32)], m: u32) -> bool {
        (0..=m).all(|a| {
            let mut seen = vec![false; 1 << m];
            points.iter().all(|&(x, y)| {
                let cx = (x * (1u32 << a) as f32) as usize;
                let cy = (y * (1u32 << (m - a)) as f32) as usize;
                let cell = (cx << (m - a)) | cy;
                !std::mem::replace(&mut seen[cell], true)
            })
        })
    }

    /// Scrambled and shuffled, the first 2^m points of a pair still put one point in every
    /// elementary interval of area 2^-m, whatever the seeds.
    #[test]
    fn scrambled_points_are_a_0_m_2_net() {
        for (m, seeds) in [
            (4, [1, 2, 3]),
            (6, [0x9e37_79b9, 0x7f4a_7c15, 0xf39c_c060]),
            (8, [0xdead_beef, 12345, 0x8000_0000]),
        ] {
            let points: Vec<_> = (0..1u32 << m).map(|i| scrambled_point(i, seeds)).collect();
            assert!(is_net(&points, m), "m = {m}, seeds {seeds:?}");
        }
    }

    /// A single dimension is exactly the first coordinate of a pair.
    #[test]
    fn one_dimension_is_the_pairs_first() {
        for i in 0..64 {
            let seeds = [i * 7 + 1, 0x1234_5678 ^ i, 99];
            assert_eq!(
                scrambled_1d(i, [seeds[0], seeds[1]]),
                scrambled_point(i, seeds).0
            );
        }
    }

    /// The scramble is not the identity: different seeds give different points, and the
    /// unscrambled sequence (which starts at the corner 0, 0) is not what comes out.
    #[test]
    fn seeds_change_the_points() {
        let a: Vec<_> = (0..16).map(|i| scrambled_point(i, [1, 2, 3])).collect();
        let b: Vec<_> = (0..16).map(|i| scrambled_point(i, [4, 5, 6])).collect();
        assert_ne!(a, b);
        assert!(a.iter().all(|&p| p != (0.0, 0.0)));
    }

    /// Owen scrambling is a bijection on the 2^m intervals of the first m digits (a nested
    /// permutation): distinct intervals stay distinct.
    #[test]
    fn owen_scramble_permutes_intervals() {
        for seed in [0u32, 7, 0xffff_ffff] {
            let mut seen = [false; 64];
            for k in 0..64u32 {
                let x = k << 26;
                let cell = (owen_scramble(x, seed) >> 26) as usize;
                assert!(!std::mem::replace(&mut seen[cell], true), "seed {seed}");
            }
        }
    }
}
