//! Cameras: where the rays of each pixel come from.

pub mod pinhole;

pub use pinhole::{CameraFrame, FovAxis, PinholeCamera};
