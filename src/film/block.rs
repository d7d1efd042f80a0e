//! Splatting samples through the reconstruction filter, as Mitsuba's `ImageBlock` does
//! (Mitsuba 3.9.1 src/render/imageblock.cpp, `put`): a sample at film position p adds
//! w L and w to every pixel whose centre c lies within the filter's radius of p, with
//! w = f(c.x - p.x) f(c.y - p.y); the pixel is sum(w L) / sum(w).
//!
//! The weights come from the filter discretised at 31 points of its radius, as Mitsuba's CPU
//! variants (`scalar_rgb`) splat (its JIT variants evaluate the filter exactly; the
//! discretised Gaussian is a little wider: 0.665 instead of 0.606 at half a pixel). Against
//! `scalar_rgb` references this is what makes the noise equal Mitsuba's: on the Cornell box
//! with a tent and a Gaussian filter (tests/refs/cbox_tent.xml, cbox_gaussian.xml) the exact
//! weights gave 2% and 5% more relative MSE than Mitsuba's own 64 spp images, the
//! discretised ones 1.4% and 1.6% less.
//!
//! Each tile splats into its own [`SplatBlock`], the tile plus a border of the filter's reach,
//! and the blocks are added into the window's block in a fixed order (tile order), so the
//! image does not depend on the number of threads or on which tile finishes first.

use super::Image;
use crate::sampling::PixelFilter;
use glam::Vec3;

/// The sums of one pixel.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
struct SplatSums {
    /// sum of w L, and of w
    weighted: Vec3,
    weight: f32,
    /// sum of w^2, w^2 L and w^2 L^2: the variance of the weighted mean (below)
    weight_sq: f32,
    weighted_sq: Vec3,
    weighted_sq_l: Vec3,
}

/// A rectangle of pixels receiving splatted samples, in image pixel coordinates.
#[derive(Clone, Debug)]
pub struct SplatBlock {
    x0: i32,
    y0: i32,
    width: u32,
    height: u32,
    filter: DiscretisedFilter,
    sums: Vec<SplatSums>,
}

/// A filter discretised as Mitsuba's CPU `ImageBlock` discretises it.
#[derive(Clone, Copy, Debug)]
pub(crate) struct DiscretisedFilter {
    pub radius: f32,
    /// The filter at FILTER_RESOLUTION points of [0, radius), and 0 (see [`Self::weight`]).
    table: [f32; FILTER_RESOLUTION + 1],
}

impl DiscretisedFilter {
    pub fn new(filter: PixelFilter) -> Self {
        DiscretisedFilter {
            radius: filter.radius(),
            table: std::array::from_fn(|i| {
                if i < FILTER_RESOLUTION {
                    filter.eval(i as f32 * filter.radius() / FILTER_RESOLUTION as f32)
                } else {
                    0.0
                }
            }),
        }
    }

    /// The filter's weight at offset `x`, discretised as Mitsuba's CPU `ImageBlock` does
    /// (Mitsuba 3.9.1 include/mitsuba/core/rfilter.h `eval_discretized`: the value at the
    /// start of the 1/31 of the radius that `x` falls in).
    #[inline]
    pub fn weight(&self, x: f32) -> f32 {
        let i =
            ((x.abs() * (FILTER_RESOLUTION as f32 / self.radius)) as usize).min(FILTER_RESOLUTION);
        self.table[i]
    }

    /// The pixels whose centres lie within the radius of `p` along one axis: the first and
    /// the last, relative to `origin`, clipped to [0, size).
    #[inline]
    pub fn range(&self, p: f32, origin: i32, size: u32) -> (i32, i32) {
        let r = self.radius;
        let lo = ((p - r - 0.5).ceil() as i32 - origin).max(0);
        let hi = ((p + r - 0.5).floor() as i32 - origin).min(size as i32 - 1);
        (lo, hi)
    }
}

/// Points of the filter's discretisation, as Mitsuba 3.9.1's `MI_FILTER_RESOLUTION`.
const FILTER_RESOLUTION: usize = 31;

impl SplatBlock {
    /// A zeroed block of `width` x `height` pixels whose top-left pixel is (x0, y0).
    pub fn new(x0: i32, y0: i32, width: u32, height: u32, filter: PixelFilter) -> Self {
        SplatBlock {
            x0,
            y0,
            width,
            height,
            filter: DiscretisedFilter::new(filter),
            sums: vec![SplatSums::default(); (width * height) as usize],
        }
    }

    /// How many pixels beyond a tile its samples reach: the border a tile's block needs.
    pub fn border(filter: PixelFilter) -> u32 {
        (filter.radius() - 0.5).ceil().max(0.0) as u32
    }

    #[inline]
    fn weight(&self, x: f32) -> f32 {
        self.filter.weight(x)
    }

    /// Splats radiance `l` at film position `pos` (pixels from the image's top-left corner):
    /// into each pixel of the block whose centre is within the filter's radius.
    #[inline]
    pub fn put(&mut self, pos: (f32, f32), l: Vec3) {
        let (x_lo, x_hi) = self.filter.range(pos.0, self.x0, self.width);
        let (y_lo, y_hi) = self.filter.range(pos.1, self.y0, self.height);
        let l2 = l * l;
        for y in y_lo..=y_hi {
            let wy = self.weight((self.y0 + y) as f32 + 0.5 - pos.1);
            if wy == 0.0 {
                continue;
            }
            let row = (y as u32 * self.width) as usize;
            for x in x_lo..=x_hi {
                let w = wy * self.weight((self.x0 + x) as f32 + 0.5 - pos.0);
                let s = &mut self.sums[row + x as usize];
                s.weighted += w * l;
                s.weight += w;
                let w2 = w * w;
                s.weight_sq += w2;
                s.weighted_sq += w2 * l;
                s.weighted_sq_l += w2 * l2;
            }
        }
    }

    /// Adds `other`'s sums into the pixels the two blocks share.
    pub fn add(&mut self, other: &SplatBlock) {
        let x_lo = self.x0.max(other.x0);
        let y_lo = self.y0.max(other.y0);
        let x_hi = (self.x0 + self.width as i32).min(other.x0 + other.width as i32);
        let y_hi = (self.y0 + self.height as i32).min(other.y0 + other.height as i32);
        for y in y_lo..y_hi {
            for x in x_lo..x_hi {
                let o = other.sums
                    [((y - other.y0) as u32 * other.width + (x - other.x0) as u32) as usize];
                let s = &mut self.sums
                    [((y - self.y0) as u32 * self.width + (x - self.x0) as u32) as usize];
                s.weighted += o.weighted;
                s.weight += o.weight;
                s.weight_sq += o.weight_sq;
                s.weighted_sq += o.weighted_sq;
                s.weighted_sq_l += o.weighted_sq_l;
            }
        }
    }

    /// The image, sum(w L) / sum(w) per pixel (0 where no weight arrived), and the variance of
    /// that weighted mean, sum(w^2 (L - m)^2) / sum(w)^2 (the variance of a ratio estimate to
    /// first order, with the weights taken as given).
    pub fn develop(&self) -> (Image, Image) {
        let mut image = Image::new(self.width, self.height);
        let mut variance = Image::new(self.width, self.height);
        for (i, s) in self.sums.iter().enumerate() {
            let (x, y) = (i as u32 % self.width, i as u32 / self.width);
            if s.weight == 0.0 {
                continue;
            }
            let m = s.weighted / s.weight;
            image.set(x, y, m);
            let spread = s.weighted_sq_l - 2.0 * m * s.weighted_sq + m * m * s.weight_sq;
            variance.set(x, y, (spread / (s.weight * s.weight)).max(Vec3::ZERO));
        }
        (image, variance)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A sample reaches exactly the pixels whose centres are within the radius, with the
    /// product of the two axes' weights (the tent discretised as Mitsuba's: 1 - floor(31 d) / 31
    /// at distance d); a constant signal develops to itself wherever weight arrived.
    #[test]
    fn splat_footprint_and_weights() {
        let tent = PixelFilter::Tent { radius: 1.0 };
        let mut b = SplatBlock::new(10, 20, 4, 4, tent);
        b.put((11.75, 21.5), Vec3::ONE);
        // the centres 11.5 and 12.5 are within 1 of 11.75 (0.25 and 0.75 away); row 21.5
        // only (its weight at distance 0 is 1)
        let w: Vec<f32> = b.sums.iter().map(|s| s.weight).collect();
        let tent31 = |d: f32| 1.0 - (d * 31.0).floor() / 31.0;
        let expect_row = [0.0, tent31(0.25), tent31(0.75), 0.0];
        for y in 0..4 {
            for x in 0..4 {
                let e = if y == 1 { expect_row[x] } else { 0.0 };
                assert!((w[y * 4 + x] - e).abs() < 1e-6, "{x} {y}: {}", w[y * 4 + x]);
            }
        }
        let mut c = SplatBlock::new(9, 19, 6, 6, tent);
        for i in 0..50 {
            let p = (
                9.0 + 6.0 * (i as f32 * 0.618).fract(),
                19.0 + 6.0 * (i as f32 * 0.382).fract(),
            );
            c.put(p, Vec3::splat(2.0));
        }
        let (image, _) = c.develop();
        assert!(image
            .pixels
            .iter()
            .all(|p| *p == Vec3::ZERO || (*p - Vec3::splat(2.0)).length() < 1e-5));
        // adding a block into a larger one moves its sums to the same image pixels
        let mut all = SplatBlock::new(0, 0, 30, 30, tent);
        all.add(&b);
        assert!((all.sums[21 * 30 + 11].weight - tent31(0.25)).abs() < 1e-6);
        assert_eq!(SplatBlock::border(tent), 1);
        assert_eq!(SplatBlock::border(PixelFilter::Box), 0);
        assert_eq!(SplatBlock::border(PixelFilter::Gaussian { stddev: 0.5 }), 2);
    }
}
