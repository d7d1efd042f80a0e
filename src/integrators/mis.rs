//! Multiple importance sampling.

/// The power heuristic with β = 2 for a sample drawn with density `pdf_a` when another
/// strategy could have drawn it with density `pdf_b`: pdf_a^2 / (pdf_a^2 + pdf_b^2)
/// (E. Veach and L. Guibas, "Optimally Combining Sampling Techniques for Monte Carlo
/// Rendering", SIGGRAPH 1995). A strategy that cannot draw the sample (pdf_b = 0) gets the
/// whole weight; a zero `pdf_a` never divides.
#[inline]
pub fn power_heuristic(pdf_a: f32, pdf_b: f32) -> f32 {
    let (a, b) = (pdf_a * pdf_a, pdf_b * pdf_b);
    if a + b == 0.0 || !(a + b).is_finite() {
        return if pdf_b == 0.0 { 1.0 } else { 0.0 };
    }
    a / (a + b)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn weights_sum_to_one() {
        for (a, b) in [(1.0, 1.0), (0.3, 2.0), (5.0, 0.0), (1e-20, 1e-20)] {
            let s = power_heuristic(a, b) + power_heuristic(b, a);
            assert!((s - 1.0).abs() < 1e-6, "{a} {b}: {s}");
        }
        assert_eq!(power_heuristic(1.0, 1.0), 0.5);
        assert_eq!(power_heuristic(1.0, 0.0), 1.0);
        assert_eq!(power_heuristic(0.0, 1.0), 0.0);
    }
}
