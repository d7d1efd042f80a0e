//! A piecewise-constant density over the unit square, sampled by inversion: the marginal
//! density of the rows, then the conditional density of the columns within the chosen row
//! (Pharr, Jakob and Humphreys, "Physically Based Rendering", 3rd ed., section 13.6.7,
//! `Distribution2D`).
//!
//! The square is cut into `width` x `height` equal cells; cell (i, j) (column i, row j, from
//! the top) has the constant density `values[j width + i] / integral`. Cells of value 0 are
//! never chosen; a square whose values are all 0 has no density ([`Distribution2D::sample`]
//! gives `None`). Each row's cumulative sums are built in `f64` and kept in `f32`.

use glam::Vec2;
use rayon::prelude::*;

/// A piecewise-constant density over [0, 1]^2.
#[derive(Clone, PartialEq)]
pub struct Distribution2D {
    width: usize,
    height: usize,
    /// The cells' values, row by row (non-negative).
    values: Vec<f32>,
    /// Each row's cumulative distribution over its columns: `width + 1` numbers from 0 to 1
    /// (all 0 for a row of zeros), row after row.
    conditional_cdf: Vec<f32>,
    /// The cumulative distribution over the rows: `height + 1` numbers from 0 to 1.
    marginal_cdf: Vec<f32>,
    /// The mean of the values: their integral over the square.
    integral: f32,
}

impl std::fmt::Debug for Distribution2D {
    // the tables can hold millions of numbers
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Distribution2D")
            .field("width", &self.width)
            .field("height", &self.height)
            .field("integral", &self.integral)
            .finish_non_exhaustive()
    }
}

/// Fills `cdf` (one longer than `values`) with the running sums of `values` divided by their
/// total, and returns the total (0: `cdf` stays all 0).
fn cumulate(values: &[f32], cdf: &mut [f32]) -> f64 {
    let sum: f64 = values.iter().map(|&v| v as f64).sum();
    cdf[0] = 0.0;
    if sum > 0.0 {
        let mut running = 0.0f64;
        for (c, &v) in cdf[1..].iter_mut().zip(values) {
            running += v as f64;
            *c = (running / sum) as f32;
        }
        // exactly 1 at the end, whatever the rounding
        *cdf.last_mut().expect("one longer") = 1.0;
    } else {
        cdf.fill(0.0);
    }
    sum
}

/// The cell of the cumulative distribution `cdf` that `u` in [0, 1) falls in, and where in it
/// (in [0, 1)). Cells of zero width are never returned.
#[inline]
fn invert(cdf: &[f32], u: f32) -> (usize, f32) {
    let n = cdf.len() - 1;
    // the first cell whose end lies beyond u: for u below 1 its width is not 0
    let i = cdf.partition_point(|&c| c <= u).clamp(1, n) - 1;
    let width = cdf[i + 1] - cdf[i];
    let t = if width > 0.0 {
        ((u - cdf[i]) / width).clamp(0.0, ONE_BELOW)
    } else {
        0.0
    };
    (i, t)
}

/// The largest `f32` below 1.
const ONE_BELOW: f32 = 1.0 - f32::EPSILON / 2.0;

impl Distribution2D {
    /// The density of the `width` x `height` cells of value `values` (row by row, from the
    /// top; negative and non-finite values count as 0).
    pub fn new(width: usize, height: usize, mut values: Vec<f32>) -> Self {
        assert!(width > 0 && height > 0 && values.len() == width * height);
        for v in &mut values {
            if !(v.is_finite() && *v > 0.0) {
                *v = 0.0;
            }
        }
        let mut conditional_cdf = vec![0.0f32; (width + 1) * height];
        // the rows are independent: built in parallel, each the same whatever the threads
        let row_sums: Vec<f32> = values
            .par_chunks_exact(width)
            .zip(conditional_cdf.par_chunks_exact_mut(width + 1))
            .map(|(row, cdf)| cumulate(row, cdf) as f32)
            .collect();
        let mut marginal_cdf = vec![0.0f32; height + 1];
        let total = cumulate(&row_sums, &mut marginal_cdf);
        Distribution2D {
            width,
            height,
            values,
            conditional_cdf,
            marginal_cdf,
            integral: (total / (width * height) as f64) as f32,
        }
    }

    /// The number of columns and of rows.
    pub fn size(&self) -> (usize, usize) {
        (self.width, self.height)
    }

    /// The integral of the values over the square (their mean).
    pub fn integral(&self) -> f32 {
        self.integral
    }

    /// A point of the square drawn with the density from the uniform numbers `u`, its cell
    /// (column, row), and the density there; `None` if the values are all 0.
    #[inline]
    pub fn sample(&self, u: (f32, f32)) -> Option<(Vec2, (usize, usize), f32)> {
        if self.integral <= 0.0 {
            return None;
        }
        let (u0, u1) = (u.0.clamp(0.0, ONE_BELOW), u.1.clamp(0.0, ONE_BELOW));
        let (row, dv) = invert(&self.marginal_cdf, u1);
        let cdf = &self.conditional_cdf[row * (self.width + 1)..(row + 1) * (self.width + 1)];
        let (column, du) = invert(cdf, u0);
        let value = self.values[row * self.width + column];
        if value <= 0.0 {
            return None;
        }
        let point = Vec2::new(
            (column as f32 + du) / self.width as f32,
            (row as f32 + dv) / self.height as f32,
        );
        Some((point, (column, row), value / self.integral))
    }

    /// The density of the cell (column, row).
    #[inline]
    pub fn cell_pdf(&self, column: usize, row: usize) -> f32 {
        if self.integral <= 0.0 {
            return 0.0;
        }
        self.values[row * self.width + column] / self.integral
    }

    /// The density at `p` in [0, 1]^2 (a point on the square's edge belongs to the cell
    /// inside).
    #[inline]
    pub fn pdf(&self, p: Vec2) -> f32 {
        let column = ((p.x * self.width as f32) as usize).min(self.width - 1);
        let row = ((p.y * self.height as f32) as usize).min(self.height - 1);
        self.cell_pdf(column, row)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sampling::SampleRng;

    /// Sampled points fall in each cell with the cell's probability (value / sum), and the
    /// returned density is the cell's.
    #[test]
    fn cells_are_chosen_in_proportion_to_their_values() {
        let values = vec![0.0, 1.0, 3.0, 0.0, 2.0, 0.5, 0.0, 0.0, 0.0, 4.0, 0.25, 0.25];
        let (w, h) = (4, 3);
        let d = Distribution2D::new(w, h, values.clone());
        let sum: f32 = values.iter().sum();
        assert!((d.integral() - sum / 12.0).abs() < 1e-6);
        let mut counts = [0u32; 12];
        let mut rng = SampleRng::new(7, 0, 0, 0);
        let n = 200_000;
        for _ in 0..n {
            let (p, (i, j), pdf) = d.sample((rng.next_f32(), rng.next_f32())).unwrap();
            assert_eq!(
                (i, j),
                ((p.x * w as f32) as usize, (p.y * h as f32) as usize)
            );
            assert_eq!(pdf, d.pdf(p));
            counts[j * w + i] += 1;
        }
        for (k, &c) in counts.iter().enumerate() {
            let expected = values[k] / sum * n as f32;
            // 5 standard deviations of a binomial count
            let sd = (expected * (1.0 - values[k] / sum)).sqrt();
            assert!(
                (c as f32 - expected).abs() <= 5.0 * sd + 1e-3,
                "cell {k}: {c} vs {expected}"
            );
        }
    }

    /// The density integrates to 1 over the square; extreme numbers stay inside it.
    #[test]
    fn density_integrates_to_one_and_edges_are_safe() {
        let values: Vec<f32> = (0..64).map(|k| ((k * 37) % 11) as f32).collect();
        let d = Distribution2D::new(8, 8, values);
        let mut integral = 0.0;
        for j in 0..8 {
            for i in 0..8 {
                integral += d.cell_pdf(i, j) / 64.0;
            }
        }
        assert!((integral - 1.0).abs() < 1e-5, "{integral}");
        for u in [(0.0, 0.0), (1.0, 1.0), (ONE_BELOW, 0.0), (0.0, ONE_BELOW)] {
            let (p, _, pdf) = d.sample(u).unwrap();
            assert!(
                (0.0..1.0).contains(&p.x) && (0.0..1.0).contains(&p.y),
                "{p}"
            );
            assert!(pdf > 0.0);
        }
        assert!(Distribution2D::new(2, 2, vec![0.0; 4])
            .sample((0.5, 0.5))
            .is_none());
    }
}
