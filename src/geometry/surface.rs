//! What a ray finds where it hits: the point and the normals there.

use glam::Vec3;

/// The local geometry at a ray's closest hit.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SurfaceHit {
    /// Distance along the ray.
    pub t: f32,
    /// The hit point, computed from the surface (not from o + t d) to keep it accurate.
    pub point: Vec3,
    /// Unit geometric normal, on the shape's front side (outward for spheres, the plane's
    /// normal, v_AB x v_AC for triangles). It is *not* flipped towards the ray.
    pub geo_normal: Vec3,
    /// Unit shading normal (interpolated vertex normals for meshes; else the geometric normal),
    /// on the same side as `geo_normal`.
    pub shading_normal: Vec3,
    /// Index of the surface's material in the scene.
    pub material: u32,
    /// The primitive hit (to find the emitter it belongs to).
    pub prim: super::PrimitiveId,
}

impl SurfaceHit {
    /// Whether the ray arrived at the front side (the side the geometric normal points to).
    #[inline]
    pub fn front_facing(&self, ray_dir: Vec3) -> bool {
        ray_dir.dot(self.geo_normal) < 0.0
    }
}
