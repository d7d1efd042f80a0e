//! # Snell
//!
//! A ray tracer that follows the lecture *Perfect Reflections, Refractions and Intersections*
//! (Ricardo Marques, UPF): recursive (Whitted) ray tracing with Phong shading from point lights
//! and shadow rays, perfect specular reflection, perfect refraction by Snell's law with total
//! internal reflection, and ray-sphere, ray-plane and ray-triangle intersection.
//!
//! The modules follow the concepts of rendering, in the order the lecture meets them:
//!
//! | module | concept |
//! | --- | --- |
//! | [`geometry`] | rays, shapes and their intersection |
//! | [`accel`] | the set of shapes a ray is traced against |
//! | [`optics`] | reflection, refraction, Fresnel |
//! | [`materials`] | how surfaces scatter light (Phong, mirror, glass) |
//! | [`lights`] | point lights |
//! | [`camera`] | the pinhole camera |
//! | [`sampling`] | random numbers and samples inside a pixel |
//! | [`integrators`] | COMPUTECOLOR: the Whitted integrator |
//! | [`film`] | the image and its output as PNG and EXR |
//! | [`scene`] | the scene description and its TOML loader |
//! | [`render`] | tiles in parallel, deterministically |
//!
//! The small public API: [`scene::load_scene`], [`render::render`], [`film::write_image`].

pub mod accel;
pub mod bench;
pub mod camera;
pub mod film;
pub mod geometry;
pub mod integrators;
pub mod lights;
pub mod materials;
pub mod meshio;
pub mod optics;
pub mod render;
pub mod sampling;
pub mod scene;

pub use glam::Vec3;
