//! The film's exact sums: every pixel's sums of samples kept as fixed-point integers, so that
//! adding them is exact and associative. Sums of any disjoint sets of samples (the tiles of a
//! render, its passes, the shards of a render farm, a resumed render) add up to the same bits
//! in any order, and develop to the image a single uninterrupted render gives (issues #19
//! and #20).
//!
//! **The rule.** A sample's contributions (its radiance, or its filter-weighted radiance and
//! the weight, and the squares a variance needs) are computed in `f32` as before, then each
//! is converted on its own to an integer number of 2^-48 ([`to_fixed`]: exact scaling by a
//! power of two, then truncation) and added with wrapping integer addition. The conversion
//! depends on the sample alone, and integer addition does not depend on order, so a pixel's
//! sums are a function of the set of samples it received and of nothing else. The image is
//! developed from the sums in `f64` ([`FilmSums::develop`]).
//!
//! Precision and range: 2^-48 is 3.6e-15 (a radiance of 1e-8 keeps 7 significant digits); a
//! contribution is clamped to ±2^100 / 2^48 = ±4.5e15 (a square: a radiance of 6.7e7), so a
//! pixel's sums cannot overflow the 128 bits before 2^27 such clamped samples.
//!
//! There are three kinds of sums ([`SumKind`]):
//! - [`SumKind::Mean`]: each sample in its own pixel with weight 1 (the box filter, or filter
//!   importance sampling): the sums of L and L^2 and the count; the pixel is their mean.
//! - [`SumKind::Weighted`]: each sample splatted through the reconstruction filter, as
//!   Mitsuba's `ImageBlock` does (Mitsuba 3.9.1 src/render/imageblock.cpp, `put`): a sample at
//!   film position p adds w L and w to every pixel whose centre c lies within the filter's
//!   radius of p, with w = f(c.x - p.x) f(c.y - p.y); the pixel is sum(w L) / sum(w). The
//!   weights come from the filter discretised at 31 points of its radius, as Mitsuba's CPU
//!   variants (`scalar_rgb`) splat (its JIT variants evaluate the filter exactly; the
//!   discretised Gaussian is a little wider: 0.665 instead of 0.606 at half a pixel). Against
//!   `scalar_rgb` references this is what makes the noise equal Mitsuba's: on the Cornell box
//!   with a tent and a Gaussian filter (tests/refs/cbox_tent.xml, cbox_gaussian.xml) the exact
//!   weights gave 2% and 5% more relative MSE than Mitsuba's own 64 spp images, the
//!   discretised ones 1.4% and 1.6% less.
//! - [`SumKind::Total`]: the particle tracer's light splatted from the scene, as Mitsuba's
//!   `AdjointIntegrator` accumulates it (Mitsuba 3.9.1 src/render/integrator.cpp, `render`,
//!   with an `ImageBlock` that normalises and writes no weight): a splat at p adds
//!   w_i / sum(w) of its value to every pixel i whose centre lies within the filter's radius,
//!   the sum running over the whole footprint (pixels outside the window included, so the
//!   window's border loses what falls outside it). A pixel is the plain sum of what arrived.

use super::Image;
use crate::sampling::PixelFilter;
use glam::{DVec3, Vec3};

/// The number of fractional bits of the fixed-point sums.
pub const FRACTION_BITS: u32 = 48;

/// 2^[`FRACTION_BITS`], the fixed-point value of 1.
const ONE: f64 = (1u64 << FRACTION_BITS) as f64;

/// The largest magnitude one contribution is clamped to (see the module docs).
const CLAMP: f64 = 1.267_650_600_228_229_4e30; // 2^100

/// `x` as an integer number of 2^-48, truncated towards zero, clamped to ±2^100. `x` is
/// finite (the render drops NaN and infinite samples before they reach the film).
#[inline(always)]
pub fn to_fixed(x: f32) -> i128 {
    // exact: an f32 times a power of two is an f64 (no rounding below 2^1023)
    let scaled = x as f64 * ONE;
    if scaled.abs() < 9.2e18 {
        // the common case: `as i64` would check the range again (8 instructions where this
        // is one; put_mean took 200 instructions a sample with it)
        // SAFETY: |scaled| < 9.2e18 < 2^63, and it is not NaN (NaN fails the comparison), so
        // its truncation is a value of i64.
        unsafe { scaled.to_int_unchecked::<i64>() as i128 }
    } else {
        scaled.clamp(-CLAMP, CLAMP) as i128
    }
}

/// The value of a fixed-point sum.
#[inline]
pub fn from_fixed(v: i128) -> f64 {
    v as f64 / ONE
}

/// What a pixel's sums hold (see the module docs).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SumKind {
    /// sum L (3), the count (as a fixed-point sum of ones), sum L^2 (3).
    Mean,
    /// sum w L (3), sum w, sum w^2, sum w^2 L (3), sum w^2 L^2 (3).
    Weighted,
    /// sum of the splatted values (3).
    Total,
}

impl SumKind {
    /// How many sums a pixel has.
    pub const fn quantities(self) -> usize {
        match self {
            SumKind::Mean => 7,
            SumKind::Weighted => 11,
            SumKind::Total => 3,
        }
    }

    /// The names of the sums, in their order (a render farm part's channel names).
    pub fn names(self) -> &'static [&'static str] {
        match self {
            SumKind::Mean => &["L.R", "L.G", "L.B", "n", "LL.R", "LL.G", "LL.B"],
            SumKind::Weighted => &[
                "wL.R", "wL.G", "wL.B", "w", "ww", "wwL.R", "wwL.G", "wwL.B", "wwLL.R", "wwLL.G",
                "wwLL.B",
            ],
            SumKind::Total => &["T.R", "T.G", "T.B"],
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            SumKind::Mean => "mean",
            SumKind::Weighted => "weighted",
            SumKind::Total => "total",
        }
    }

    pub fn from_name(name: &str) -> Option<Self> {
        [SumKind::Mean, SumKind::Weighted, SumKind::Total]
            .into_iter()
            .find(|k| k.name() == name)
    }

    /// The kind of sums that samples placed with `filter` in `mode` make.
    pub fn of_samples(filter: PixelFilter, mode: crate::sampling::FilterMode) -> Self {
        if filter.splats(mode) {
            SumKind::Weighted
        } else {
            SumKind::Mean
        }
    }
}

/// A filter discretised as Mitsuba's CPU `ImageBlock` discretises it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct DiscretisedFilter {
    pub radius: f32,
    /// The filter at FILTER_RESOLUTION points of [0, radius), and 0 (see [`Self::weight`]).
    table: [f32; FILTER_RESOLUTION + 1],
}

/// Points of the filter's discretisation, as Mitsuba 3.9.1's `MI_FILTER_RESOLUTION`.
const FILTER_RESOLUTION: usize = 31;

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

    /// The sum of the weights over the pixel centres within the radius of `p`, along one
    /// axis, unclipped.
    #[inline]
    fn axis_sum(&self, p: f32) -> f32 {
        let r = self.radius;
        let (lo, hi) = ((p - r - 0.5).ceil() as i32, (p + r - 0.5).floor() as i32);
        (lo..=hi).map(|i| self.weight(i as f32 + 0.5 - p)).sum()
    }
}

/// The exact sums of a rectangle of pixels, in image pixel coordinates.
#[derive(Clone, Debug, PartialEq)]
pub struct FilmSums {
    pub kind: SumKind,
    pub x0: i32,
    pub y0: i32,
    pub width: u32,
    pub height: u32,
    filter: DiscretisedFilter,
    /// `kind.quantities()` sums a pixel, pixels in row order.
    values: Vec<i128>,
}

impl FilmSums {
    /// Zero sums of `kind` for `width` x `height` pixels whose top-left pixel is (x0, y0).
    pub fn new(
        kind: SumKind,
        x0: i32,
        y0: i32,
        width: u32,
        height: u32,
        filter: PixelFilter,
    ) -> Self {
        FilmSums {
            kind,
            x0,
            y0,
            width,
            height,
            filter: DiscretisedFilter::new(filter),
            values: vec![0; width as usize * height as usize * kind.quantities()],
        }
    }

    /// Sums from their values (`kind.quantities()` a pixel, in row order), as a part file
    /// stores them; `None` if there are not as many as the rectangle needs.
    pub fn from_values(
        kind: SumKind,
        [x0, y0]: [i32; 2],
        [width, height]: [u32; 2],
        filter: PixelFilter,
        values: Vec<i128>,
    ) -> Option<Self> {
        (values.len() == width as usize * height as usize * kind.quantities()).then(|| FilmSums {
            kind,
            x0,
            y0,
            width,
            height,
            filter: DiscretisedFilter::new(filter),
            values,
        })
    }

    /// The sums, `kind.quantities()` a pixel in row order.
    pub fn values(&self) -> &[i128] {
        &self.values
    }

    /// How many pixels beyond a rendered window its splatted samples reach.
    pub fn border(filter: PixelFilter) -> u32 {
        (filter.radius() - 0.5).ceil().max(0.0) as u32
    }

    #[inline]
    fn pixel_mut(&mut self, x: i32, y: i32) -> &mut [i128] {
        let q = self.kind.quantities();
        let i = ((y - self.y0) as usize * self.width as usize + (x - self.x0) as usize) * q;
        &mut self.values[i..i + q]
    }

    /// Adds sample radiance `l` (finite) to pixel (x, y) of a [`SumKind::Mean`] film.
    #[inline]
    pub fn put_mean(&mut self, x: u32, y: u32, l: Vec3) {
        let l2 = l * l;
        let add = [
            to_fixed(l.x),
            to_fixed(l.y),
            to_fixed(l.z),
            1 << FRACTION_BITS,
            to_fixed(l2.x),
            to_fixed(l2.y),
            to_fixed(l2.z),
        ];
        let s: &mut [i128; 7] = self
            .pixel_mut(x as i32, y as i32)
            .try_into()
            .expect("seven sums a pixel");
        for (s, a) in s.iter_mut().zip(add) {
            *s = s.wrapping_add(a);
        }
    }

    /// Counts a dropped sample (NaN or infinite: it counts as zero) in pixel (x, y) of a
    /// [`SumKind::Mean`] film.
    #[inline]
    pub fn put_dropped(&mut self, x: u32, y: u32) {
        let s = self.pixel_mut(x as i32, y as i32);
        s[3] = s[3].wrapping_add(1 << FRACTION_BITS);
    }

    /// Splats radiance `l` (finite) at film position `pos` (pixels from the image's top-left
    /// corner) into each pixel of a [`SumKind::Weighted`] film whose centre is within the
    /// filter's radius.
    #[inline]
    pub fn splat(&mut self, pos: (f32, f32), l: Vec3) {
        let (x_lo, x_hi) = self.filter.range(pos.0, self.x0, self.width);
        let (y_lo, y_hi) = self.filter.range(pos.1, self.y0, self.height);
        let l2 = l * l;
        let q = SumKind::Weighted.quantities();
        for y in y_lo..=y_hi {
            let wy = self.filter.weight((self.y0 + y) as f32 + 0.5 - pos.1);
            if wy == 0.0 {
                continue;
            }
            let row = y as usize * self.width as usize;
            for x in x_lo..=x_hi {
                let w = wy * self.filter.weight((self.x0 + x) as f32 + 0.5 - pos.0);
                let i = (row + x as usize) * q;
                let s = &mut self.values[i..i + q];
                let (wl, w2) = (w * l, w * w);
                let (w2l, w2l2) = (w2 * l, w2 * l2);
                for c in 0..3 {
                    s[c] = s[c].wrapping_add(to_fixed(wl[c]));
                    s[5 + c] = s[5 + c].wrapping_add(to_fixed(w2l[c]));
                    s[8 + c] = s[8 + c].wrapping_add(to_fixed(w2l2[c]));
                }
                s[3] = s[3].wrapping_add(to_fixed(w));
                s[4] = s[4].wrapping_add(to_fixed(w2));
            }
        }
    }

    /// Splats `value` (finite) at film position `pos` into a [`SumKind::Total`] film, spread
    /// over the filter's footprint with weights that sum to 1.
    pub fn splat_total(&mut self, pos: (f32, f32), value: Vec3) {
        let total = self.filter.axis_sum(pos.0) * self.filter.axis_sum(pos.1);
        if total.is_nan() || total <= 0.0 {
            return;
        }
        let value = value / total;
        let (x_lo, x_hi) = self.filter.range(pos.0, self.x0, self.width);
        let (y_lo, y_hi) = self.filter.range(pos.1, self.y0, self.height);
        for y in y_lo..=y_hi {
            let wy = self.filter.weight((self.y0 + y) as f32 + 0.5 - pos.1);
            if wy == 0.0 {
                continue;
            }
            for x in x_lo..=x_hi {
                let w = wy * self.filter.weight((self.x0 + x) as f32 + 0.5 - pos.0);
                let v = w * value;
                let s = self.pixel_mut(self.x0 + x, self.y0 + y);
                for c in 0..3 {
                    s[c] = s[c].wrapping_add(to_fixed(v[c]));
                }
            }
        }
    }

    /// Adds `other`'s sums (of the same kind) into the pixels the two share: exact, and the
    /// same in any order.
    pub fn add(&mut self, other: &FilmSums) {
        assert_eq!(self.kind, other.kind, "sums of one kind");
        let q = self.kind.quantities();
        let x_lo = self.x0.max(other.x0);
        let y_lo = self.y0.max(other.y0);
        let x_hi = (self.x0 + self.width as i32).min(other.x0 + other.width as i32);
        let y_hi = (self.y0 + self.height as i32).min(other.y0 + other.height as i32);
        if x_lo >= x_hi {
            return;
        }
        let n = (x_hi - x_lo) as usize * q;
        for y in y_lo..y_hi {
            let o =
                ((y - other.y0) as usize * other.width as usize + (x_lo - other.x0) as usize) * q;
            let s = ((y - self.y0) as usize * self.width as usize + (x_lo - self.x0) as usize) * q;
            for (a, b) in self.values[s..s + n]
                .iter_mut()
                .zip(&other.values[o..o + n])
            {
                *a = a.wrapping_add(*b);
            }
        }
    }

    /// The image of the window `[x, y, w, h]` (image pixels, inside these sums) and the
    /// variance of each pixel's estimate, from the sums of `samples` samples a pixel out of
    /// the job's `spp`:
    /// - Mean: the mean sum(L) / n, and the sample variance over n, (sum(L^2) - sum(L) m) /
    ///   (n - 1) / n (0 for n < 2);
    /// - Weighted: sum(w L) / sum(w) (0 where no weight arrived), and the variance of that
    ///   weighted mean, sum(w^2 (L - m)^2) / sum(w)^2 (the variance of a ratio estimate to
    ///   first order, with the weights taken as given);
    /// - Total: the sum times spp / samples (each splat carries 1/spp of a pixel's estimate:
    ///   fewer samples are scaled up), and no variance (zero).
    pub fn develop(&self, [wx, wy, w, h]: [u32; 4], samples: u32, spp: u32) -> (Image, Image) {
        let mut image = Image::new(w, h);
        let mut variance = Image::new(w, h);
        let q = self.kind.quantities();
        let total_scale = spp as f64 / samples.max(1) as f64;
        for y in 0..h {
            for x in 0..w {
                let (px, py) = ((wx + x) as i32 - self.x0, (wy + y) as i32 - self.y0);
                let i = (py as usize * self.width as usize + px as usize) * q;
                let s = &self.values[i..i + q];
                let v3 = |k: usize| {
                    DVec3::new(from_fixed(s[k]), from_fixed(s[k + 1]), from_fixed(s[k + 2]))
                };
                let (m, var) = match self.kind {
                    SumKind::Mean => {
                        let n = from_fixed(s[3]);
                        if n == 0.0 {
                            continue;
                        }
                        let (sum, sum_sq) = (v3(0), v3(4));
                        let m = sum / n;
                        let var = if n > 1.0 {
                            ((sum_sq - sum * m) / (n - 1.0)).max(DVec3::ZERO) / n
                        } else {
                            DVec3::ZERO
                        };
                        (m, var)
                    }
                    SumKind::Weighted => {
                        let weight = from_fixed(s[3]);
                        if weight == 0.0 {
                            continue;
                        }
                        let m = v3(0) / weight;
                        let spread = v3(8) - 2.0 * m * v3(5) + m * m * from_fixed(s[4]);
                        (m, (spread / (weight * weight)).max(DVec3::ZERO))
                    }
                    SumKind::Total => (v3(0) * total_scale, DVec3::ZERO),
                };
                image.set(x, y, m.as_vec3());
                variance.set(x, y, var.as_vec3());
            }
        }
        (image, variance)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The conversion is exact scaling then truncation: representable values come back
    /// exactly, and the huge are clamped.
    #[test]
    fn fixed_point_conversion() {
        for x in [0.0f32, 1.0, -2.5, 0.125, 1e-3, 3.0e4, 1e9] {
            let back = from_fixed(to_fixed(x));
            assert!((back - x as f64).abs() <= 1.0 / ONE, "{x}: {back}");
        }
        assert_eq!(to_fixed(1.0), 1 << 48);
        assert_eq!(to_fixed(-0.5), -(1 << 47));
        assert_eq!(to_fixed(f32::MAX), 1 << 100);
        assert_eq!(to_fixed(-f32::MAX), -(1 << 100));
        // below 2^-48: nothing
        assert_eq!(to_fixed(1e-15), 0);
    }

    /// A sample reaches exactly the pixels whose centres are within the radius, with the
    /// product of the two axes' weights (the tent discretised as Mitsuba's: 1 - floor(31 d) / 31
    /// at distance d); a constant signal develops to itself wherever weight arrived.
    #[test]
    fn splat_footprint_and_weights() {
        let tent = PixelFilter::Tent { radius: 1.0 };
        let mut b = FilmSums::new(SumKind::Weighted, 10, 20, 4, 4, tent);
        b.splat((11.75, 21.5), Vec3::ONE);
        // the centres 11.5 and 12.5 are within 1 of 11.75 (0.25 and 0.75 away); row 21.5
        // only (its weight at distance 0 is 1)
        let w: Vec<f64> = b.values.chunks(11).map(|s| from_fixed(s[3])).collect();
        let tent31 = |d: f32| 1.0 - (d * 31.0).floor() / 31.0;
        let expect_row = [0.0, tent31(0.25), tent31(0.75), 0.0];
        for y in 0..4 {
            for x in 0..4 {
                let e = if y == 1 { expect_row[x] } else { 0.0 };
                assert!(
                    (w[y * 4 + x] - e as f64).abs() < 1e-6,
                    "{x} {y}: {}",
                    w[y * 4 + x]
                );
            }
        }
        let mut c = FilmSums::new(SumKind::Weighted, 9, 19, 6, 6, tent);
        for i in 0..50 {
            let p = (
                9.0 + 6.0 * (i as f32 * 0.618).fract(),
                19.0 + 6.0 * (i as f32 * 0.382).fract(),
            );
            c.splat(p, Vec3::splat(2.0));
        }
        let (image, variance) = c.develop([9, 19, 6, 6], 1, 1);
        assert!(image
            .pixels
            .iter()
            .all(|p| *p == Vec3::ZERO || (*p - Vec3::splat(2.0)).length() < 1e-5));
        // a constant has no spread
        assert!(variance.pixels.iter().all(|v| v.max_element() < 1e-9));
        // adding into a larger film moves the sums to the same image pixels
        let mut all = FilmSums::new(SumKind::Weighted, 0, 0, 30, 30, tent);
        all.add(&b);
        assert!(
            (from_fixed(all.values[(21 * 30 + 11) * 11 + 3]) - tent31(0.25) as f64).abs() < 1e-6
        );
        assert_eq!(FilmSums::border(tent), 1);
        assert_eq!(FilmSums::border(PixelFilter::Box), 0);
        assert_eq!(FilmSums::border(PixelFilter::Gaussian { stddev: 0.5 }), 2);
    }

    /// Sums of disjoint sets of samples added in any order, or in any grouping, are the same
    /// bits as the sums of all the samples at once: the property shards, passes and tiles
    /// rely on.
    #[test]
    fn sums_are_exact_in_any_order() {
        let gauss = PixelFilter::Gaussian { stddev: 0.5 };
        let samples: Vec<((f32, f32), Vec3)> = (0..400)
            .map(|i| {
                let f = i as f32;
                (
                    (8.0 * (f * 0.618).fract(), 8.0 * (f * 0.754).fract()),
                    // values over many magnitudes, which f32 sums would round differently
                    Vec3::new(1e-4 * f, (f * 1.3).sin().abs() * 1e3, 1.0 / (1.0 + f)),
                )
            })
            .collect();
        let mut all = FilmSums::new(SumKind::Weighted, 0, 0, 8, 8, gauss);
        for &(p, l) in &samples {
            all.splat(p, l);
        }
        for parts in [2usize, 3, 7] {
            let mut merged = FilmSums::new(SumKind::Weighted, 0, 0, 8, 8, gauss);
            // the parts in reverse order, each over a smaller window with a border
            for k in (0..parts).rev() {
                let mut part = FilmSums::new(SumKind::Weighted, -2, -2, 12, 12, gauss);
                let (a, b) = (k * samples.len() / parts, (k + 1) * samples.len() / parts);
                for &(p, l) in samples[a..b].iter().rev() {
                    part.splat(p, l);
                }
                merged.add(&part);
            }
            assert_eq!(merged, all, "{parts} parts");
        }
        // the mean kind, and its variance against the textbook formula
        let mut m = FilmSums::new(SumKind::Mean, 0, 0, 1, 1, PixelFilter::Box);
        let ls = [1.0f32, 2.0, 4.0, 7.0];
        for l in ls {
            m.put_mean(0, 0, Vec3::splat(l));
        }
        m.put_dropped(0, 0);
        let (image, variance) = m.develop([0, 0, 1, 1], 5, 5);
        // five samples, the dropped one as zero: mean 14/5, sample variance 7.7, over 5
        assert!((image.get(0, 0).x - 2.8).abs() < 1e-6);
        assert!(
            (variance.get(0, 0).x - 7.7 / 5.0).abs() < 1e-5,
            "{}",
            variance.get(0, 0)
        );
    }

    /// A particle splat's shares sum to its value where the whole footprint is inside the
    /// film, and the box filter puts all of it in the pixel it lands in.
    #[test]
    fn total_splats_spread_their_value_exactly_once() {
        for filter in [
            PixelFilter::Box,
            PixelFilter::Tent { radius: 1.0 },
            PixelFilter::Gaussian { stddev: 0.5 },
        ] {
            let mut f = FilmSums::new(SumKind::Total, 0, 0, 10, 10, filter);
            f.splat_total((4.3, 5.8), Vec3::new(1.0, 2.0, 3.0));
            let (image, _) = f.develop([0, 0, 10, 10], 1, 1);
            let sum: Vec3 = image.pixels.iter().sum();
            assert!(
                (sum - Vec3::new(1.0, 2.0, 3.0)).length() < 1e-5,
                "{filter:?}: {sum}"
            );
        }
        let mut f = FilmSums::new(SumKind::Total, 2, 3, 4, 4, PixelFilter::Box);
        f.splat_total((4.3, 5.8), Vec3::ONE);
        // outside the window: nothing
        f.splat_total((0.5, 0.5), Vec3::ONE);
        let (image, _) = f.develop([2, 3, 4, 4], 1, 1);
        assert_eq!(image.get(2, 2), Vec3::ONE);
        assert_eq!(image.pixels.iter().sum::<Vec3>(), Vec3::ONE);
        // half the samples: scaled up by two
        let (half, _) = f.develop([2, 3, 4, 4], 1, 2);
        assert_eq!(half.get(2, 2), Vec3::splat(2.0));
    }
}
