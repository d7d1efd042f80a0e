//! A discrete distribution: one of n items picked with probability proportional to a weight
//! (pbrt-v4, section A.1 "The Inversion Method", on a cumulative table; Mitsuba 3's
//! `DiscreteDistribution` does the same). The lights use it to pick an emitter in proportion
//! to its power.

/// Probabilities of n items and their cumulative sums, for sampling by inversion.
#[derive(Clone, Debug, PartialEq)]
pub struct DiscreteDistribution {
    /// The probability of each item (the weights normalised to sum to 1).
    pmf: Vec<f32>,
    /// cdf[i] = pmf[0] + ... + pmf[i - 1]; n + 1 entries, the last one 1.
    cdf: Vec<f32>,
}

impl DiscreteDistribution {
    /// The distribution of `weights` (each finite and not negative); `None` if they are empty
    /// or sum to zero (nothing to pick in proportion to).
    pub fn new(weights: &[f64]) -> Option<Self> {
        let total: f64 = weights.iter().sum();
        if weights.is_empty() || !total.is_finite() || total <= 0.0 {
            return None;
        }
        let mut cdf = Vec::with_capacity(weights.len() + 1);
        let mut sum = 0.0f64;
        cdf.push(0.0f32);
        for w in weights {
            sum += w;
            cdf.push((sum / total) as f32);
        }
        *cdf.last_mut().expect("not empty") = 1.0;
        // the probability of each item as `sample` picks it: the width of its interval
        let pmf = cdf.windows(2).map(|w| w[1] - w[0]).collect();
        Some(DiscreteDistribution { pmf, cdf })
    }

    pub fn len(&self) -> usize {
        self.pmf.len()
    }

    pub fn is_empty(&self) -> bool {
        self.pmf.is_empty()
    }

    /// The probability of item `i`.
    #[inline]
    pub fn pmf(&self, i: usize) -> f32 {
        self.pmf[i]
    }

    /// The item whose interval `[cdf[i], cdf[i + 1])` holds `u` in \[0, 1), its probability,
    /// and `u` rescaled to [0, 1] within that interval (still uniform, for reuse). Items of
    /// probability 0 are never picked.
    #[inline]
    pub fn sample(&self, u: f32) -> (usize, f32, f32) {
        // the number of interval ends cdf[1..n] at or below u: then cdf[i] <= u < cdf[i + 1],
        // an interval that is not empty (u < 1 = cdf[n])
        let n = self.pmf.len();
        let i = self.cdf[1..n].partition_point(|&c| c <= u);
        let p = self.pmf[i];
        let rest = ((u - self.cdf[i]) / p).clamp(0.0, 1.0);
        (i, p, rest)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn picks_in_proportion() {
        let d = DiscreteDistribution::new(&[1.0, 0.0, 3.0]).unwrap();
        assert_eq!(d.len(), 3);
        assert_eq!(d.pmf(0), 0.25);
        assert_eq!(d.pmf(1), 0.0);
        assert_eq!(d.pmf(2), 0.75);
        let mut counts = [0usize; 3];
        let n = 10000;
        for k in 0..n {
            let u = (k as f32 + 0.5) / n as f32;
            let (i, p, rest) = d.sample(u);
            assert_eq!(p, d.pmf(i));
            assert!((0.0..=1.0).contains(&rest));
            counts[i] += 1;
        }
        assert_eq!(counts, [2500, 0, 7500]);
        assert_eq!(d.sample(0.0).0, 0);
        assert_eq!(d.sample(0.25).0, 2);
        assert_eq!(d.sample(0.9999999).0, 2);
    }

    #[test]
    fn one_item_keeps_the_number() {
        let d = DiscreteDistribution::new(&[7.0]).unwrap();
        for u in [0.0, 0.3, 0.999] {
            assert_eq!(d.sample(u), (0, 1.0, u));
        }
    }

    #[test]
    fn nothing_to_pick() {
        assert!(DiscreteDistribution::new(&[]).is_none());
        assert!(DiscreteDistribution::new(&[0.0, 0.0]).is_none());
    }
}
