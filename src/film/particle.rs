//! The particle tracer's film: light splatted from the scene onto the image, as Mitsuba's
//! `AdjointIntegrator` accumulates it (Mitsuba 3.9.1 src/render/integrator.cpp, `render`, with
//! an `ImageBlock` that normalises and writes no weight): a splat at film position p adds
//! w_i / sum(w) of its value to every pixel i whose centre lies within the filter's radius,
//! w = f(c.x - p.x) f(c.y - p.y) discretised as in [`super::block`], and the sum running over
//! the whole footprint (pixels outside the window included, so the window's border loses what
//! falls outside it). A pixel is the plain sum of what arrived: no division by weights,
//! since the values are already estimates of the pixel's share.
//!
//! [`ParticleFilm::splat`] adds in the caller's order; the particle tracer records each
//! chunk's splats and plays them back in chunk order, so the sums do not depend on the
//! threads.

use super::block::DiscretisedFilter;
use super::Image;
use crate::sampling::PixelFilter;
use glam::Vec3;

/// A window of the image receiving the particle tracer's splats.
#[derive(Clone, Debug)]
pub struct ParticleFilm {
    x0: i32,
    y0: i32,
    width: u32,
    height: u32,
    filter: DiscretisedFilter,
    pixels: Vec<Vec3>,
}

impl ParticleFilm {
    /// A zeroed film of `width` x `height` pixels whose top-left pixel is (x0, y0) of the
    /// image.
    pub fn new(x0: i32, y0: i32, width: u32, height: u32, filter: PixelFilter) -> Self {
        ParticleFilm {
            x0,
            y0,
            width,
            height,
            filter: DiscretisedFilter::new(filter),
            pixels: vec![Vec3::ZERO; (width * height) as usize],
        }
    }

    /// The sum of the filter's weights over the pixel centres within its radius of `p`,
    /// along one axis, unclipped.
    #[inline]
    fn axis_sum(&self, p: f32) -> f32 {
        let r = self.filter.radius;
        let (lo, hi) = ((p - r - 0.5).ceil() as i32, (p + r - 0.5).floor() as i32);
        (lo..=hi)
            .map(|i| self.filter.weight(i as f32 + 0.5 - p))
            .sum()
    }

    /// Splats `value` at film position `pos` (pixels from the image's top-left corner),
    /// spread over the filter's footprint with weights that sum to 1.
    pub fn splat(&mut self, pos: (f32, f32), value: Vec3) {
        let total = self.axis_sum(pos.0) * self.axis_sum(pos.1);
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
            let row = (y as u32 * self.width) as usize;
            for x in x_lo..=x_hi {
                let w = wy * self.filter.weight((self.x0 + x) as f32 + 0.5 - pos.0);
                self.pixels[row + x as usize] += w * value;
            }
        }
    }

    /// The image of the window.
    pub fn develop(&self) -> Image {
        let mut image = Image::new(self.width, self.height);
        for (i, p) in self.pixels.iter().enumerate() {
            image.set(i as u32 % self.width, i as u32 / self.width, *p);
        }
        image
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A splat's shares sum to its value where the whole footprint is inside the film, and
    /// the box filter puts all of it in the pixel it lands in.
    #[test]
    fn splats_spread_their_value_exactly_once() {
        for filter in [
            PixelFilter::Box,
            PixelFilter::Tent { radius: 1.0 },
            PixelFilter::Gaussian { stddev: 0.5 },
        ] {
            let mut f = ParticleFilm::new(0, 0, 10, 10, filter);
            f.splat((4.3, 5.8), Vec3::new(1.0, 2.0, 3.0));
            let sum: Vec3 = f.pixels.iter().sum();
            assert!(
                (sum - Vec3::new(1.0, 2.0, 3.0)).length() < 1e-5,
                "{filter:?}: {sum}"
            );
        }
        let mut f = ParticleFilm::new(2, 3, 4, 4, PixelFilter::Box);
        f.splat((4.3, 5.8), Vec3::ONE);
        assert_eq!(f.develop().get(2, 2), Vec3::ONE);
        // outside the window: nothing
        f.splat((0.5, 0.5), Vec3::ONE);
        assert_eq!(f.pixels.iter().sum::<Vec3>(), Vec3::ONE);
    }
}
