//! Comparing an image with a reference: the measures of `../shared/scenes/mitsuba/README.md`.

use super::Image;
use glam::{DVec3, Vec3};

/// How far an image is from a reference.
#[derive(Clone, Debug, PartialEq)]
pub struct Comparison {
    /// Mean over pixels and channels of (a - r)^2 / (r^2 + 0.01).
    pub relative_mse: f64,
    pub mean: DVec3,
    pub reference_mean: DVec3,
    /// The largest relative deviation of a channel mean, |mean / reference mean - 1|.
    pub mean_deviation: f64,
    /// The tile of `tile` x `tile` pixels whose channel mean deviates most, relatively:
    /// (tile x, tile y, deviation).
    pub worst_tile: (u32, u32, f64),
}

/// Per-pixel relative squared error, (a - r)^2 / (r^2 + 0.01), averaged over channels.
pub fn pixel_relative_error(a: Vec3, r: Vec3) -> f64 {
    let d = (a - r).as_dvec3();
    let r = r.as_dvec3();
    let e = d * d / (r * r + DVec3::splat(0.01));
    (e.x + e.y + e.z) / 3.0
}

/// Compares `a` with `reference` (same size), with tiles of `tile` pixels.
pub fn compare(a: &Image, reference: &Image, tile: u32) -> Comparison {
    assert_eq!((a.width, a.height), (reference.width, reference.height));
    let n = a.pixels.len().max(1) as f64;
    let relative_mse = a
        .pixels
        .iter()
        .zip(&reference.pixels)
        .map(|(&x, &r)| pixel_relative_error(x, r))
        .sum::<f64>()
        / n;
    let mean = a.mean().as_dvec3();
    let reference_mean = reference.mean().as_dvec3();
    let deviation = |m: DVec3, r: DVec3| -> f64 {
        let d = (m - r).abs() / r.max(DVec3::splat(1e-3));
        d.max_element()
    };
    let mut worst_tile = (0, 0, 0.0);
    for ty in 0..a.height.div_ceil(tile) {
        for tx in 0..a.width.div_ceil(tile) {
            let (mut sa, mut sr, mut count) = (DVec3::ZERO, DVec3::ZERO, 0.0);
            for y in ty * tile..((ty + 1) * tile).min(a.height) {
                for x in tx * tile..((tx + 1) * tile).min(a.width) {
                    sa += a.get(x, y).as_dvec3();
                    sr += reference.get(x, y).as_dvec3();
                    count += 1.0;
                }
            }
            let d = deviation(sa / count, sr / count);
            if d > worst_tile.2 {
                worst_tile = (tx, ty, d);
            }
        }
    }
    Comparison {
        relative_mse,
        mean,
        reference_mean,
        mean_deviation: deviation(mean, reference_mean),
        worst_tile,
    }
}

/// A false-colour picture of the per-pixel error: black where equal, then blue, green, yellow
/// and red as the relative error sqrt((a - r)^2 / (r^2 + 0.01)) grows to 0.01, 0.1, 1 and more
/// (logarithmic). The result is meant to be written as PNG (values in [0, 1]).
pub fn error_image(a: &Image, reference: &Image) -> Image {
    let mut out = Image::new(a.width, a.height);
    for (o, (&x, &r)) in out
        .pixels
        .iter_mut()
        .zip(a.pixels.iter().zip(&reference.pixels))
    {
        let e = pixel_relative_error(x, r).sqrt();
        // position on the ramp: 1e-3 -> 0, 1 -> 1
        let t = if e <= 1e-3 {
            0.0
        } else {
            ((e.log10() + 3.0) / 3.0).clamp(0.0, 1.0) as f32
        };
        let ramp = [
            Vec3::new(0.0, 0.0, 0.0),
            Vec3::new(0.0, 0.2, 1.0),
            Vec3::new(0.0, 0.9, 0.2),
            Vec3::new(1.0, 0.9, 0.0),
            Vec3::new(1.0, 0.0, 0.0),
        ];
        let s = t * 4.0;
        let i = (s as usize).min(3);
        let c = ramp[i].lerp(ramp[i + 1], s - i as f32);
        // the ramp is in display values; the PNG writer encodes linear values as sRGB
        *o = c * c;
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn identical_images_have_no_error() {
        let mut a = Image::new(20, 20);
        a.pixels
            .iter_mut()
            .enumerate()
            .for_each(|(i, p)| *p = Vec3::splat(i as f32 / 400.0));
        let c = compare(&a, &a, 16);
        assert_eq!(c.relative_mse, 0.0);
        assert_eq!(c.mean_deviation, 0.0);
        assert_eq!(c.worst_tile.2, 0.0);
    }

    #[test]
    fn hand_computed_measures() {
        let r = Image {
            width: 2,
            height: 1,
            pixels: vec![Vec3::splat(1.0), Vec3::splat(0.0)],
        };
        let a = Image {
            width: 2,
            height: 1,
            pixels: vec![Vec3::splat(1.1), Vec3::splat(0.1)],
        };
        let c = compare(&a, &r, 1);
        // (0.01 / 1.01 + 0.01 / 0.01) / 2
        assert!((c.relative_mse - (0.01 / 1.01 + 1.0) / 2.0).abs() < 1e-6);
        // means 0.6 vs 0.5
        assert!((c.mean_deviation - 0.2).abs() < 1e-6);
        // tile (1, 0) has reference 0: deviation 0.1 / 1e-3
        assert_eq!((c.worst_tile.0, c.worst_tile.1), (1, 0));
    }
}
