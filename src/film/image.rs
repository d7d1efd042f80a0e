//! A linear RGB image.

use glam::Vec3;

/// A width x height image of linear RGB radiance, row 0 at the top.
#[derive(Clone, Debug, PartialEq)]
pub struct Image {
    pub width: u32,
    pub height: u32,
    pub pixels: Vec<Vec3>,
}

impl Image {
    pub fn new(width: u32, height: u32) -> Self {
        Image {
            width,
            height,
            pixels: vec![Vec3::ZERO; width as usize * height as usize],
        }
    }

    #[inline]
    pub fn get(&self, x: u32, y: u32) -> Vec3 {
        self.pixels[y as usize * self.width as usize + x as usize]
    }

    #[inline]
    pub fn set(&mut self, x: u32, y: u32, v: Vec3) {
        self.pixels[y as usize * self.width as usize + x as usize] = v;
    }

    /// The mean of every pixel.
    pub fn mean(&self) -> Vec3 {
        let sum = self
            .pixels
            .iter()
            .fold(glam::DVec3::ZERO, |s, p| s + p.as_dvec3());
        (sum / self.pixels.len().max(1) as f64).as_vec3()
    }
}

/// The sRGB opto-electronic transfer function (IEC 61966-2-1) of a linear value in [0, 1].
pub fn linear_to_srgb(v: f32) -> f32 {
    if v <= 0.0031308 {
        12.92 * v
    } else {
        1.055 * v.powf(1.0 / 2.4) - 0.055
    }
}

/// An 8-bit sRGB channel: clamped to [0, 1], encoded, rounded.
pub fn to_srgb8(v: f32) -> u8 {
    let v = if v.is_nan() { 0.0 } else { v.clamp(0.0, 1.0) };
    (linear_to_srgb(v) * 255.0 + 0.5) as u8
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn srgb_encoding_endpoints_and_mid_grey() {
        assert_eq!(to_srgb8(0.0), 0);
        assert_eq!(to_srgb8(1.0), 255);
        assert_eq!(to_srgb8(7.0), 255);
        assert_eq!(to_srgb8(-1.0), 0);
        // linear 0.5 is sRGB 1.055 * 0.5^(1/2.4) - 0.055 = 0.73536, 187.5 of 255
        assert_eq!(to_srgb8(0.5), 188);
        // below 0.0031308 the curve is linear: 0.001 * 12.92 * 255 = 3.29
        assert_eq!(to_srgb8(0.001), 3);
        assert_eq!(to_srgb8(f32::NAN), 0);
    }
}
