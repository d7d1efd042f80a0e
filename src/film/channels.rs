//! An image of named float channels: what an AOV render writes (Mitsuba's multichannel film).

use super::Image;

/// A width x height image of named channels, each a plane of values in row order (row 0 at the
/// top), in the order they were added.
#[derive(Clone, Debug, PartialEq)]
pub struct ChannelImage {
    pub width: u32,
    pub height: u32,
    pub channels: Vec<(String, Vec<f32>)>,
}

impl ChannelImage {
    /// An image with no channels yet.
    pub fn new(width: u32, height: u32) -> Self {
        ChannelImage {
            width,
            height,
            channels: Vec::new(),
        }
    }

    /// Adds a channel; `values` holds one per pixel.
    pub fn push(&mut self, name: impl Into<String>, values: Vec<f32>) {
        assert_eq!(values.len(), self.width as usize * self.height as usize);
        self.channels.push((name.into(), values));
    }

    /// Adds the three channels of an RGB image, named `R G B` after `prefix`.
    pub fn push_rgb(&mut self, prefix: &str, image: &Image) {
        assert_eq!((image.width, image.height), (self.width, self.height));
        for (c, suffix) in ["R", "G", "B"].into_iter().enumerate() {
            let plane = image.pixels.iter().map(|p| p[c]).collect();
            self.push(format!("{prefix}{suffix}"), plane);
        }
    }

    /// The channel called `name`.
    pub fn channel(&self, name: &str) -> Option<&[f32]> {
        self.channels
            .iter()
            .find(|(n, _)| n == name)
            .map(|(_, v)| v.as_slice())
    }

    /// The channels' names, in order.
    pub fn names(&self) -> Vec<&str> {
        self.channels.iter().map(|(n, _)| n.as_str()).collect()
    }
}
