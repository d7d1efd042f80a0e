//! Random numbers and the positions of the samples inside a pixel; the warps of uniform
//! numbers to the distributions renderers sample ([`warp`], [`discrete`]: one of n items by
//! weight).
//!
//! Determinism: every sample's random numbers derive from (seed, pixel, sample index) alone,
//! never from a shared generator, so an image does not depend on how many threads rendered it
//! or in which order.

pub mod discrete;
pub mod distribution2d;
pub(crate) mod pixel;
pub(crate) mod rng;
pub(crate) mod sampler;
pub(crate) mod sincos;
pub mod sobol;
pub mod spherical_rectangle;
pub mod spherical_triangle;
pub mod warp;

pub use discrete::DiscreteDistribution;
pub use pixel::{stratify, FilterMode, PixelFilter, SamplerKind};
pub use rng::SampleRng;
pub use sampler::{PixelSampler, Sampler};
