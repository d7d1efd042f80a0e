//! The film: the image being rendered, and its output as PNG or EXR.

pub mod image;
pub mod output;

pub use image::Image;
pub use output::{write_image, ImageFormat, OutputError, OutputFile};
