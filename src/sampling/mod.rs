//! Random numbers and the positions of the samples inside a pixel.
//!
//! Determinism: every sample's random numbers derive from (seed, pixel, sample index) alone,
//! never from a shared generator, so an image does not depend on how many threads rendered it
//! or in which order.

pub mod distribution2d;
pub(crate) mod pixel;
pub(crate) mod rng;
pub(crate) mod sampler;
pub(crate) mod sincos;
pub mod sobol;
pub mod warp;

pub use pixel::{stratify, PixelFilter, SamplerKind};
pub use rng::SampleRng;
pub use sampler::{PixelSampler, Sampler};
