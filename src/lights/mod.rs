//! Lights. The lecture's scenes are lit by point lights.

pub mod point;

pub use point::PointLight;
