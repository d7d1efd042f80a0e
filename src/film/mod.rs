//! The film: the image being rendered (the splatting of samples through the reconstruction
//! filter in [`block`], the particle tracer's light splatted
//! from the scene in [`particle`]), and its output as PNG or EXR; [`channels`] holds the named channels of
//! an AOV render, written as a multi-channel EXR.

pub mod block;
pub mod channels;
pub mod compare;
pub mod image;
pub mod input;
pub mod output;
pub mod particle;

pub use block::SplatBlock;
pub use channels::ChannelImage;
pub use compare::{compare, error_image, Comparison};
pub use image::Image;
pub use input::{read_exr, read_exr_channels};
pub use output::{write_image, ImageFormat, OutputError, OutputFile, CHANNELS_NEED_EXR};
pub use particle::ParticleFilm;
