//! Geometry: what every family of the renderer measures with. Rays, bounding boxes, local
//! frames, and the offsets that keep a secondary ray from hitting the surface it leaves.
//! The shapes themselves are in [`crate::shapes`].

pub(crate) mod bounds;
pub(crate) mod frame;
pub(crate) mod offset;
pub(crate) mod ray;

pub use bounds::Aabb;
pub use frame::{Frame, ShadingFrame};
pub use offset::{offset_ray_origin, spawn_ray, spawn_ray_to};
pub use ray::Ray;
