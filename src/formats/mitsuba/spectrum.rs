//! Spectra given as wavelength:value pairs, turned into linear sRGB.
//!
//! The spectrum (piecewise linear between the given wavelengths, zero outside them) is
//! integrated against the CIE 1931 2° colour matching functions to XYZ, then transformed to
//! linear sRGB (IEC 61966-2-1 matrix). The matching functions are the multi-lobe Gaussian fit
//! of C. Wyman, P.-P. Sloan and P. Shirley, "Simple Analytic Approximations to the CIE XYZ
//! Color Matching Functions", JCGT 2(2), 2013 (within the variability of the measured data).
//! The result is normalised so that a constant spectrum of value 1 maps to RGB (1, 1, 1): a
//! spectrum of reflectances is read as the colour it has under an equal-energy white, and the
//! white point is mapped to sRGB's white channel by channel (a von Kries-style adaptation in
//! RGB).

use glam::Vec3;

/// A piecewise Gaussian: different widths left and right of the peak (Wyman et al., eq. 2).
fn g(x: f64, mu: f64, s1: f64, s2: f64) -> f64 {
    let t = (x - mu) / if x < mu { s1 } else { s2 };
    (-0.5 * t * t).exp()
}

/// The CIE 1931 x̄, ȳ, z̄ at wavelength `l` in nm (Wyman et al., eq. 2 and table 1).
pub fn cie_xyz(l: f64) -> [f64; 3] {
    let x = 1.056 * g(l, 599.8, 37.9, 31.0) + 0.362 * g(l, 442.0, 16.0, 26.7)
        - 0.065 * g(l, 501.1, 20.4, 26.2);
    let y = 0.821 * g(l, 568.8, 46.9, 40.5) + 0.286 * g(l, 530.9, 16.3, 31.1);
    let z = 1.217 * g(l, 437.0, 11.8, 36.0) + 0.681 * g(l, 459.0, 26.0, 13.8);
    [x, y, z]
}

/// XYZ to linear sRGB (D65), IEC 61966-2-1.
fn xyz_to_srgb([x, y, z]: [f64; 3]) -> [f64; 3] {
    [
        3.2404542 * x - 1.5371385 * y - 0.4985314 * z,
        -0.9692660 * x + 1.8760108 * y + 0.0415560 * z,
        0.0556434 * x - 0.2040259 * y + 1.0572252 * z,
    ]
}

/// Linear sRGB of the spectrum through the points `pairs` (wavelength in nm, value).
pub fn spectrum_to_rgb(pairs: &[(f32, f32)]) -> Vec3 {
    let value = |l: f64| -> f64 {
        let first = pairs[0];
        let last = pairs[pairs.len() - 1];
        if l < first.0 as f64 || l > last.0 as f64 {
            return 0.0;
        }
        let i = pairs
            .partition_point(|p| (p.0 as f64) <= l)
            .clamp(1, pairs.len() - 1);
        let (l0, v0) = (pairs[i - 1].0 as f64, pairs[i - 1].1 as f64);
        let (l1, v1) = (pairs[i].0 as f64, pairs[i].1 as f64);
        v0 + (v1 - v0) * (l - l0) / (l1 - l0)
    };
    let mut xyz = [0.0f64; 3];
    let mut white = [0.0f64; 3];
    // 1 nm steps over the visible range, where the matching functions live
    for l in 360..=830 {
        let l = l as f64;
        let cmf = cie_xyz(l);
        let v = value(l);
        for c in 0..3 {
            xyz[c] += v * cmf[c];
            white[c] += cmf[c];
        }
    }
    let rgb = xyz_to_srgb(xyz);
    let w = xyz_to_srgb(white);
    Vec3::new(
        (rgb[0] / w[0]) as f32,
        (rgb[1] / w[1]) as f32,
        (rgb[2] / w[2]) as f32,
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn constant_spectrum_is_grey() {
        let c = spectrum_to_rgb(&[(300.0, 0.5), (900.0, 0.5)]);
        for v in c.to_array() {
            assert_relative_eq!(v, 0.5, max_relative = 1e-5);
        }
    }

    #[test]
    fn matching_functions_peak_where_cie_says() {
        // ȳ peaks at 555 nm with value ~1; x̄ has its main lobe near 600 nm, z̄ near 445 nm
        assert!((cie_xyz(555.0)[1] - 1.0).abs() < 0.02);
        assert!(cie_xyz(600.0)[0] > 1.0);
        assert!(cie_xyz(445.0)[2] > 1.7);
    }

    #[test]
    fn long_wavelengths_are_red_short_are_blue() {
        let red = spectrum_to_rgb(&[(600.0, 1.0), (700.0, 1.0)]);
        assert!(red.x > red.y && red.x > red.z);
        let blue = spectrum_to_rgb(&[(400.0, 1.0), (480.0, 1.0)]);
        assert!(blue.z > blue.x && blue.z > blue.y);
    }
}
