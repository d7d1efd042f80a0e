//! Lights. The lecture's scenes are lit by point lights.

pub mod emitter;
pub mod point;

pub use emitter::{Emitter, EmitterSample, Emitters};
pub use point::PointLight;
