//! Instancing: Mitsuba's `shapegroup` and `instance` shapes (Mitsuba 3.9.1
//! src/shapes/shapegroup.cpp, src/shapes/instance.cpp).
//!
//! A [`ShapeGroup`] holds shapes that are not seen on their own; each [`Instance`] places one
//! group in the scene by an affine `to_world`. The group's shapes, and the acceleration
//! structure over them (`accel::two_level`), are stored once however many instances there
//! are: an instance is its two transforms and the group's index.
//!
//! A ray meets an instance in the group's own space: its origin and direction are carried
//! there by `to_object` (the direction not renormalised, so `t` is the same along both), and
//! the surface found there is carried back: points and dp/du, dp/dv by `to_world`, normals by
//! its inverse transpose (the transpose of `to_object`'s linear part), as Mitsuba's
//! `Instance::compute_surface_interaction` does.
//!
//! As in Mitsuba (`ShapeGroup`'s constructor), a group may not hold emitters, other groups or
//! instances; Snell also refuses infinite planes in a group (they have no bounds to place in
//! the top-level tree).

use super::{PrimitiveHit, PrimitiveId, Shape, Shapes, SurfaceHit};
use crate::geometry::{Aabb, Ray};
use glam::{Affine3A, Mat4, Vec3};

/// Shapes kept once for many instances.
#[derive(Clone, Debug, PartialEq)]
pub struct ShapeGroup {
    /// The group's shapes in its own space (no groups or instances among them).
    pub shapes: Shapes,
    /// The group's id in the scene file (for messages).
    pub name: String,
    /// Triangle `index` of mesh `m` is the group's primitive `tri_offsets[m] + index`; the
    /// analytic shape `i` is `tri_offsets.last() + i` (the numbering of `Bvh::primitive_id`).
    tri_offsets: Vec<u32>,
    /// The box around all its shapes.
    pub bounds: Aabb,
}

impl ShapeGroup {
    /// The group of `shapes`; `Err` with the reason if it cannot be instanced (an unbounded
    /// shape in it).
    pub fn new(name: String, shapes: Shapes) -> Result<Self, String> {
        let mut tri_offsets = Vec::with_capacity(shapes.meshes.len());
        let mut n = 0u32;
        let mut bounds = Aabb::EMPTY;
        for m in &shapes.meshes {
            tri_offsets.push(n);
            n += m.len() as u32;
            for tri in &m.indices {
                for &v in tri {
                    bounds = bounds.grow(m.positions[v as usize]);
                }
            }
        }
        tri_offsets.push(n);
        for s in &shapes.analytic {
            bounds = bounds.union(match s.shape {
                Shape::Sphere(s) => Aabb {
                    min: s.center - Vec3::splat(s.radius),
                    max: s.center + Vec3::splat(s.radius),
                },
                Shape::Disk(d) => {
                    let ext = (d.u * d.u + d.v * d.v).map(f32::sqrt);
                    Aabb {
                        min: d.center - ext,
                        max: d.center + ext,
                    }
                }
                Shape::Cylinder(c) => c.bounds(),
                Shape::Plane(_) => {
                    return Err(format!(
                        "the shapegroup `{name}` holds an infinite plane, which cannot be instanced"
                    ))
                }
            });
        }
        Ok(ShapeGroup {
            shapes,
            name,
            tri_offsets,
            bounds,
        })
    }

    /// The group's number for its primitive `prim`.
    #[inline]
    pub fn encode(&self, prim: PrimitiveId) -> u32 {
        match prim {
            PrimitiveId::Triangle { mesh, index } => self.tri_offsets[mesh as usize] + index,
            PrimitiveId::Shape(i) => self.tri_offsets.last().copied().unwrap_or(0) + i,
            // groups hold no instances
            PrimitiveId::Instanced { .. } => u32::MAX,
        }
    }

    /// The primitive of the group's number `id`.
    #[inline]
    pub fn decode(&self, id: u32) -> PrimitiveId {
        let n_tri = self.tri_offsets.last().copied().unwrap_or(0);
        if id >= n_tri {
            return PrimitiveId::Shape(id - n_tri);
        }
        let mesh = self.tri_offsets.partition_point(|&o| o <= id) - 1;
        PrimitiveId::Triangle {
            mesh: mesh as u32,
            index: id - self.tri_offsets[mesh],
        }
    }
}

/// One placement of a group: 2 x 64 bytes of transforms and the group's index.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Instance {
    pub to_world: Affine3A,
    pub to_object: Affine3A,
    /// Index into `Shapes::groups`.
    pub group: u32,
}

impl Instance {
    /// The instance of `group` placed by `to_world`; `None` if `to_world` is not invertible
    /// (or not finite), so that rays could not be carried into the group's space.
    pub fn new(group: u32, to_world: &Mat4) -> Option<Self> {
        let to_world = Affine3A::from_mat4(*to_world);
        let det = to_world.matrix3.determinant();
        // relative to the scale of the columns: a flattening transform of any size is singular
        let scale = to_world.matrix3.x_axis.length()
            * to_world.matrix3.y_axis.length()
            * to_world.matrix3.z_axis.length();
        if !(det.is_finite() && scale.is_finite() && det.abs() > 1e-7 * scale) {
            return None;
        }
        let to_object = to_world.inverse();
        to_object.is_finite().then_some(Instance {
            to_world,
            to_object,
            group,
        })
    }

    /// `ray` in the group's space, with the same interval of `t`.
    #[inline(always)]
    pub fn ray_to_object(&self, ray: &Ray) -> Ray {
        Ray {
            origin: self.to_object.transform_point3(ray.origin),
            dir: self.to_object.transform_vector3(ray.dir),
            ..*ray
        }
    }

    /// The box in world space around the group's box `b` placed by this instance.
    pub fn world_bounds(&self, b: &Aabb) -> Aabb {
        if b.is_empty() {
            return Aabb::EMPTY;
        }
        (0..8).fold(Aabb::EMPTY, |acc, i| {
            let corner = Vec3::new(
                if i & 1 == 0 { b.min.x } else { b.max.x },
                if i & 2 == 0 { b.min.y } else { b.max.y },
                if i & 4 == 0 { b.min.z } else { b.max.z },
            );
            acc.grow(self.to_world.transform_point3(corner))
        })
    }

    /// A normal of the group's space in world space (the inverse transpose), unit length.
    #[inline]
    fn normal_to_world(&self, n: Vec3) -> Vec3 {
        (self.to_object.matrix3.transpose() * n).normalize()
    }

    /// The world-space surface at the hit `hit` of `ray` on this instance's `group`, whose
    /// `prim` is `PrimitiveId::Instanced { instance, .. }`.
    ///
    /// Inlined into [`Shapes::surface`] (see `Shapes::instance_surface`); the group's surface
    /// is a call.
    #[inline(always)]
    pub fn surface(
        &self,
        group: &ShapeGroup,
        ray: &Ray,
        hit: &PrimitiveHit,
        instance: u32,
        prim: u32,
        uv: bool,
    ) -> SurfaceHit {
        let local_ray = self.ray_to_object(ray);
        let local_hit = PrimitiveHit {
            prim: group.decode(prim),
            ..*hit
        };
        let s = group.shapes.surface_out_of_line(&local_ray, &local_hit, uv);
        SurfaceHit {
            t: hit.t,
            point: self.to_world.transform_point3(s.point),
            geo_normal: self.normal_to_world(s.geo_normal),
            shading_normal: self.normal_to_world(s.shading_normal),
            uv: s.uv,
            dpdu: self.to_world.transform_vector3(s.dpdu),
            dpdv: self.to_world.transform_vector3(s.dpdv),
            material: s.material,
            prim: PrimitiveId::Instanced { instance, prim },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::shapes::{Sphere, TriangleMesh};

    #[test]
    fn singular_transforms_make_no_instance() {
        assert!(Instance::new(0, &Mat4::from_scale(Vec3::new(1.0, 0.0, 1.0))).is_none());
        assert!(Instance::new(0, &Mat4::from_scale(Vec3::splat(1e-3))).is_some());
        assert!(Instance::new(0, &Mat4::from_scale(Vec3::splat(f32::NAN))).is_none());
    }

    /// Numbers and primitives convert both ways, over meshes (one empty) and shapes.
    #[test]
    fn group_numbers_name_their_primitives() {
        let tri = [Vec3::ZERO, Vec3::X, Vec3::Y];
        let mut shapes = Shapes::default();
        shapes.meshes.push(TriangleMesh::soup(tri.repeat(3), 0));
        shapes.meshes.push(TriangleMesh::soup(Vec::new(), 0));
        shapes.meshes.push(TriangleMesh::soup(tri.repeat(2), 0));
        shapes.push(Sphere::new(Vec3::Z, 0.5), 1);
        let g = ShapeGroup::new("g".into(), shapes).unwrap();
        assert_eq!(g.bounds.min, Vec3::new(-0.5, -0.5, 0.0));
        assert_eq!(g.bounds.max, Vec3::new(1.0, 1.0, 1.5));
        for id in 0..6 {
            assert_eq!(g.encode(g.decode(id)), id);
        }
        assert_eq!(g.decode(3), PrimitiveId::Triangle { mesh: 2, index: 0 });
        assert_eq!(g.decode(5), PrimitiveId::Shape(0));
    }
}
