//! The scene's shapes, and the answer to "what is there" once a ray's closest hit is known.

use super::{Plane, Ray, Sphere, SurfaceHit, TriangleMesh};

/// Which primitive a ray hit.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PrimitiveId {
    Sphere(u32),
    Plane(u32),
    Triangle { mesh: u32, index: u32 },
}

/// A candidate hit: the distance, the triangle barycentrics (0 for other shapes) and the
/// primitive. Cheap to produce for every candidate; [`Shapes::surface`] turns the closest into
/// a [`SurfaceHit`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PrimitiveHit {
    pub t: f32,
    pub u: f32,
    pub v: f32,
    pub prim: PrimitiveId,
}

/// A shape with its material index.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WithMaterial<S> {
    pub shape: S,
    pub material: u32,
}

/// All the shapes of a scene.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Shapes {
    pub spheres: Vec<WithMaterial<Sphere>>,
    pub planes: Vec<WithMaterial<Plane>>,
    pub meshes: Vec<TriangleMesh>,
}

impl Shapes {
    /// Number of primitives (spheres, planes and triangles).
    pub fn primitive_count(&self) -> usize {
        self.spheres.len() + self.planes.len() + self.meshes.iter().map(|m| m.len()).sum::<usize>()
    }

    /// The local geometry at the closest hit `hit` of `ray`.
    pub fn surface(&self, ray: &Ray, hit: &PrimitiveHit) -> SurfaceHit {
        match hit.prim {
            PrimitiveId::Sphere(i) => {
                let s = &self.spheres[i as usize];
                let (point, n) = s.shape.hit_point_and_normal(ray, hit.t);
                SurfaceHit {
                    t: hit.t,
                    point,
                    geo_normal: n,
                    shading_normal: n,
                    material: s.material,
                }
            }
            PrimitiveId::Plane(i) => {
                let p = &self.planes[i as usize];
                SurfaceHit {
                    t: hit.t,
                    point: p.shape.hit_point(ray, hit.t),
                    geo_normal: p.shape.normal,
                    shading_normal: p.shape.normal,
                    material: p.material,
                }
            }
            PrimitiveId::Triangle { mesh, index } => {
                let m = &self.meshes[mesh as usize];
                let tri = m.triangle(index as usize);
                let n = tri.normal().normalize();
                SurfaceHit {
                    t: hit.t,
                    point: tri.point_at(hit.u, hit.v),
                    geo_normal: n,
                    shading_normal: m.shading_normal(index as usize, hit.u, hit.v, n),
                    material: m.material,
                }
            }
        }
    }
}
