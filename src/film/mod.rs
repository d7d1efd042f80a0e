//! The film: the exact sums of the samples of a render ([`sums`]: splatted through the
//! reconstruction filter, in their own pixel, or the particle tracer's light splatted from the
//! scene), the part files that carry them between machines and across an interrupted render
//! ([`part`]), and the output as PNG or EXR; [`channels`] holds the named channels of an AOV
//! render, written as a multi-channel EXR.

pub mod channels;
pub mod compare;
pub mod image;
pub mod input;
pub mod output;
pub mod part;
pub mod sums;

pub use channels::{ChannelImage, OutputChannels};
pub use compare::{compare, error_image, Comparison};
pub use image::Image;
pub use input::{read_exr, read_exr_channels};
pub use output::{write_image, ImageFormat, OutputError, OutputFile, CHANNELS_NEED_EXR};
pub use sums::{FilmSums, SumKind};
