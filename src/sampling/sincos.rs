//! Sine and cosine for the warps: every direction a path samples turns an angle into
//! (cos φ, sin φ), and the C library's `sincosf` (a call, and a range reduction for any
//! argument) was 4% of a Cornell box render. The warps' angles have known ranges, so two short
//! polynomials on [-π/4, π/4] and an exact reduction by quarter turns do the same to within a
//! few ulps.
//!
//! The polynomials are the minimax fits of S. L. Moshier's Cephes library (`sinf.c`, `cosf.c`,
//! "Cephes Math Library Release 2.2", 1992), whose relative error on [-π/4, π/4] is below
//! 2^-23 before rounding.

use std::f32::consts::{FRAC_PI_4, TAU};

/// (sin x, cos x) for |x| <= π/4.
#[inline]
pub fn sin_cos_quarter(x: f32) -> (f32, f32) {
    debug_assert!(x.abs() <= FRAC_PI_4 * (1.0 + 1e-6), "{x}");
    let z = x * x;
    // Cephes sinf: x + x^3 P(x^2)
    let sin = ((-1.951_529_6e-4 * z + 8.332_161e-3) * z - 1.666_665_5e-1) * z * x + x;
    // Cephes cosf: 1 - x^2 / 2 + x^4 Q(x^2)
    let cos = ((2.443_315_7e-5 * z - 1.388_731_6e-3) * z + 4.166_664_6e-2) * z * z - 0.5 * z + 1.0;
    (sin, cos)
}

/// (sin φ, cos φ) of the angle φ = 2π `turns`, for `turns` in [0, 1]: the nearest quarter turn
/// k / 4 is taken off (exactly: `turns` and k / 4 are within a factor of two of each other, so
/// the difference has no rounding), and the rest, at most an eighth of a turn, goes to
/// [`sin_cos_quarter`] and is rotated by k quarter turns.
#[inline]
pub fn sin_cos_turns(turns: f32) -> (f32, f32) {
    let k = (turns * 4.0).round();
    let (s, c) = sin_cos_quarter((turns - k * 0.25) * TAU);
    match k as i32 & 3 {
        0 => (s, c),
        1 => (c, -s),
        2 => (-s, -c),
        _ => (-c, s),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::TAU as TAU64;

    /// Against f64 sin and cos over a fine grid of each range: within 2.5e-7 (a few ulps of
    /// the values near 1; f32's own rounding of the angle is half an ulp of it).
    #[test]
    fn agrees_with_the_library() {
        let n = 200_000;
        let mut worst = 0.0f64;
        for i in 0..=n {
            let x = -FRAC_PI_4 + 2.0 * FRAC_PI_4 * i as f32 / n as f32;
            let (s, c) = sin_cos_quarter(x);
            let x = x as f64;
            worst = worst.max((s as f64 - x.sin()).abs().max((c as f64 - x.cos()).abs()));
        }
        assert!(worst < 2.5e-7, "quarter: {worst:e}");
        let mut worst = 0.0f64;
        for i in 0..=n {
            let u = i as f32 / n as f32;
            let (s, c) = sin_cos_turns(u);
            let phi = u as f64 * TAU64;
            worst = worst.max(
                (s as f64 - phi.sin())
                    .abs()
                    .max((c as f64 - phi.cos()).abs()),
            );
        }
        assert!(worst < 2.5e-7, "turns: {worst:e}");
    }

    /// The quadrants meet without a jump, and the axes are exact.
    #[test]
    fn quadrants_and_axes() {
        assert_eq!(sin_cos_turns(0.0), (0.0, 1.0));
        assert_eq!(sin_cos_turns(0.25), (1.0, 0.0));
        assert_eq!(sin_cos_turns(0.5), (0.0, -1.0));
        assert_eq!(sin_cos_turns(0.75), (-1.0, 0.0));
        assert_eq!(sin_cos_turns(1.0), (0.0, 1.0));
        for q in [0.125f32, 0.375, 0.625, 0.875] {
            let (a, b) = (sin_cos_turns(q - 1e-7), sin_cos_turns(q + 1e-7));
            assert!((a.0 - b.0).abs() < 2e-6 && (a.1 - b.1).abs() < 2e-6, "{q}");
        }
    }
}
