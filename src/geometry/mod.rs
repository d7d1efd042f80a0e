//! Geometry: rays, the shapes of the lecture and their intersection with rays.
//!
//! Every shape answers the same two questions: *where* does a ray first hit it (a distance `t`
//! and, for triangles, barycentric coordinates), and, once the closest hit over the whole scene
//! is known, *what* is there (point, normals). The second question is asked only once per ray,
//! which keeps the intersection loop free of work that most candidate hits never need.

pub mod bounds;
pub mod disk;
pub mod mesh;
pub mod offset;
pub mod plane;
pub mod ray;
pub mod shapes;
pub mod sphere;
pub mod surface;
pub mod triangle;

pub use bounds::Aabb;
pub use disk::Disk;
pub use mesh::TriangleMesh;
pub use offset::{offset_ray_origin, spawn_ray, spawn_ray_to};
pub use plane::Plane;
pub use ray::Ray;
pub use shapes::{PrimitiveHit, PrimitiveId, Shapes, WithMaterial};
pub use sphere::Sphere;
pub use surface::SurfaceHit;
pub use triangle::Triangle;
