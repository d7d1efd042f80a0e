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
//! | [`geometry`] | rays, bounding boxes, local frames, ray offsets |
//! | [`shapes`] | sphere, plane, disk, triangle, mesh: intersection, the surface at a hit, OBJ and PLY files |
//! | [`accel`] | the set of shapes a ray is traced against: brute force and the BVH |
//! | [`optics`] | reflection, refraction, Fresnel |
//! | [`materials`] | how surfaces scatter light: one BSDF per file, and materials made at the hit |
//! | [`textures`] | values that vary over a surface: images, the checkerboard, a mesh's colours |
//! | [`lights`] | point lights, area lights, the environment |
//! | [`camera`] | the cameras: pinhole perspective, orthographic, thin lens |
//! | [`sampling`] | random numbers, samplers, pixel filters, warps |
//! | [`integrators`] | COMPUTECOLOR (the Whitted integrator) and the path tracer |
//! | [`film`] | the image, splatting samples through the reconstruction filter, its output as PNG and EXR |
//! | [`scene`] | the scene as data |
//! | [`settings`] | how to render it: integrator, samples, seed, resolution |
//! | [`params`] | the one parameter layer: typed, located values that every kind builds itself from |
//! | [`formats`] | the TOML and Mitsuba XML scene formats |
//! | [`render`] | tiles in parallel, deterministically |
//!
//! The small public API: [`formats::load_scene`], [`render::render`], [`film::write_image`].
//!
//! What imports what, from the top: the command line uses `render`, `formats` and `bench`;
//! `formats` builds a `scene` and its `settings` from every family; `render` runs the
//! `integrators` over the `scene` with the `settings`; the integrators read the `scene`
//! (`accel`, `shapes`, `materials`, `lights`); the families use `geometry`, `optics` and
//! `sampling`. The scene imports no integrator and no format.

pub mod accel;
pub mod bench;
pub mod camera;
pub mod film;
pub mod formats;
pub mod geometry;
pub mod integrators;
pub mod lights;
pub mod materials;
pub mod optics;
pub mod params;
pub mod render;
pub mod sampling;
pub mod scene;
pub mod settings;
pub mod shapes;
pub mod textures;

pub use glam::Vec3;
