//! Optics at a smooth interface: perfect specular reflection, perfect refraction by Snell's
//! law with total internal reflection, the Fresnel equations that split light between them, and
//! the indices of refraction of named materials ([`ior`], [`metals`]).
//!
//! Direction conventions (lecture 4): every direction points *away* from the surface. ω_o
//! points towards the viewer, ω_r is the reflected direction, ω_i points back along the
//! incident ray, ω_t is the transmitted direction and leaves on the other side.

pub mod fresnel;
pub mod ior;
pub mod metals;
pub mod reflect;
pub mod refract;

pub use fresnel::{fresnel_amplitudes, fresnel_conductor, fresnel_dielectric};
pub use reflect::reflect;
pub use refract::{refract, refract_at_interface, Refraction};
