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

/// Where each output channel of a render comes from: a component of one of its layers'
/// images (`crate::render::Accumulation::layers`), or zero. A render that is not `aov` has
/// `R G B` from its one layer; an `aov` render's channels are named
/// (`crate::render::output_channels`).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct OutputChannels {
    /// Whether the output is named channels (an `aov` integrator's EXR) rather than RGB.
    pub named: bool,
    /// Each channel's name and its (layer, component), `None` for black.
    pub channels: Vec<(String, Option<(usize, usize)>)>,
}

impl OutputChannels {
    /// `R G B` from layer 0.
    pub fn rgb() -> Self {
        OutputChannels {
            named: false,
            channels: ["R", "G", "B"]
                .into_iter()
                .enumerate()
                .map(|(c, n)| (n.to_owned(), Some((0, c))))
                .collect(),
        }
    }

    /// The named channels from the layers' images.
    pub fn assemble(&self, layers: &[Image], width: u32, height: u32) -> ChannelImage {
        let mut out = ChannelImage::new(width, height);
        for (name, source) in &self.channels {
            let plane = match source {
                Some((l, c)) => layers[*l].pixels.iter().map(|p| p[*c]).collect(),
                None => vec![0.0; width as usize * height as usize],
            };
            out.push(name.clone(), plane);
        }
        out
    }

    /// The channels as lines of text, `NAME<TAB>LAYER.COMPONENT` or `NAME<TAB>-` (a part
    /// file's header); the first line says `named` or `rgb`.
    pub fn to_lines(&self) -> Vec<String> {
        let mut lines = vec![if self.named { "named" } else { "rgb" }.to_owned()];
        for (name, source) in &self.channels {
            lines.push(match source {
                Some((l, c)) => format!("{name}\t{l}.{c}"),
                None => format!("{name}\t-"),
            });
        }
        lines
    }

    /// The channels from [`Self::to_lines`], each source a layer below `layers`.
    pub fn from_lines(lines: &[String], layers: usize) -> Option<Self> {
        let (first, rest) = lines.split_first()?;
        let named = match first.as_str() {
            "named" => true,
            "rgb" => false,
            _ => return None,
        };
        let mut channels = Vec::with_capacity(rest.len());
        for line in rest {
            let (name, source) = line.split_once('\t')?;
            let source = if source == "-" {
                None
            } else {
                let (l, c) = source.split_once('.')?;
                let (l, c): (usize, usize) = (l.parse().ok()?, c.parse().ok()?);
                if l >= layers || c >= 3 {
                    return None;
                }
                Some((l, c))
            };
            channels.push((name.to_owned(), source));
        }
        Some(OutputChannels { named, channels })
    }
}
