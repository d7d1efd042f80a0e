//! The scene's shapes, and the answer to "what is there" once a ray's closest hit is known.

use super::{Disk, Plane, Ray, Sphere, SurfaceHit, TriangleMesh};

/// Which primitive a ray hit.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PrimitiveId {
    Sphere(u32),
    Plane(u32),
    Disk(u32),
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
    pub disks: Vec<WithMaterial<Disk>>,
    pub meshes: Vec<TriangleMesh>,
}

impl Shapes {
    /// Number of primitives (spheres, planes and triangles).
    pub fn primitive_count(&self) -> usize {
        self.spheres.len()
            + self.planes.len()
            + self.disks.len()
            + self.meshes.iter().map(|m| m.len()).sum::<usize>()
    }

    /// The closest of the shapes that acceleration structures leave outside their tree
    /// (infinite planes, which have no bounds, and disks, which are rare), shortening
    /// `ray.t_max` to each hit found.
    #[inline]
    pub fn intersect_unbounded(&self, ray: &mut Ray) -> Option<PrimitiveHit> {
        let mut best = None;
        let mut found = |t: f32, prim: PrimitiveId, ray: &mut Ray| {
            ray.t_max = t;
            best = Some(PrimitiveHit {
                t,
                u: 0.0,
                v: 0.0,
                prim,
            });
        };
        for (i, p) in self.planes.iter().enumerate() {
            if let Some(t) = p.shape.intersect(ray) {
                found(t, PrimitiveId::Plane(i as u32), ray);
            }
        }
        for (i, d) in self.disks.iter().enumerate() {
            if let Some(t) = d.shape.intersect(ray) {
                found(t, PrimitiveId::Disk(i as u32), ray);
            }
        }
        best
    }

    /// Whether any plane or disk lies in the ray's interval.
    #[inline]
    pub fn occluded_unbounded(&self, ray: &Ray) -> bool {
        self.planes.iter().any(|p| p.shape.intersect(ray).is_some())
            || self.disks.iter().any(|d| d.shape.intersect(ray).is_some())
    }

    /// The local geometry at the closest hit `hit` of `ray`.
    ///
    /// Always inlined, as the path tracer's other per-vertex steps are: called, it returned
    /// its `SurfaceHit` through the stack, written field by field and read back in wider
    /// moves, and a load that spans several pending stores waits until they reach the cache
    /// (a failed store-to-load forward). Inlined, the fields stay in registers: with
    /// `Emitters::sample` and `Bsdf::sample` inlined too, and the path's vertex and next ray
    /// written in place, Cornell box renders +13%, the dragon's +6% (`bench/ab.py render 5`).
    #[inline(always)]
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
                    prim: hit.prim,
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
                    prim: hit.prim,
                }
            }
            PrimitiveId::Disk(i) => {
                let d = &self.disks[i as usize];
                SurfaceHit {
                    t: hit.t,
                    point: d.shape.hit_point(ray, hit.t),
                    geo_normal: d.shape.normal,
                    shading_normal: d.shape.normal,
                    material: d.material,
                    prim: hit.prim,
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
                    prim: hit.prim,
                }
            }
        }
    }
}
