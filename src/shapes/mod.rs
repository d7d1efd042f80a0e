//! Shapes: what a ray can hit, and what is there once it has.
//!
//! Every shape answers the same questions, declared once here by [`Shape`] (the analytic
//! shapes, one file each) and answered by triangle meshes in [`mesh`]:
//! * *where* does a ray first hit it (a distance `t`; barycentric coordinates for triangles),
//!   asked of many candidates, so kept cheap;
//! * *what* is there, asked once a ray's closest hit over the whole scene is known: the point,
//!   the geometric and shading normals, texture coordinates and the surface's derivatives
//!   ([`SurfaceHit`]), for materials, textures and normal maps;
//! * for area lights: its area, a point sampled on it as seen from a receiver, and the density
//!   of that sampling ([`ShapeSample`], [`SampleDensity`]).
//!
//! The acceleration structure knows the bounds of the kinds it holds (`accel::bvh_build`).
//!
//! | kind | file | in the BVH |
//! | --- | --- | --- |
//! | sphere | [`sphere`] | yes (SIMD sphere blocks) |
//! | infinite plane | [`plane`] | no: unbounded, tested beside the tree |
//! | disk | [`disk`] | no: tested beside the tree |
//! | triangle (the lecture's test) | [`triangle`] | as part of a mesh |
//! | triangle mesh (OBJ, PLY, Mitsuba's serialized, quads, boxes) | [`mesh`] | yes |
//! | cylinder (Mitsuba's, no caps) | [`cylinder`] | no: tested beside the tree |
//! | shape group and its instances (Mitsuba's `shapegroup`, `instance`) | [`instance`] | the group in a tree of its own, the instances in a top-level tree (`accel::two_level`) |
//!
//! A new analytic shape is one new file and one line in [`Shape`] (and in each `match` of its
//! one delegating `impl`); the acceleration structure tests it beside the tree until it is
//! given a block of its own there.

pub mod cylinder;
pub mod disk;
pub mod instance;
pub mod mesh;
pub mod meshio;
pub mod plane;
pub mod sphere;
pub mod triangle;

pub use cylinder::Cylinder;
pub use disk::Disk;
pub use instance::{Instance, ShapeGroup};
pub use mesh::{ColorAttribute, MeshSampler, RectangleSampler, TriangleMesh, NEAR_RECTANGLE};
pub use plane::Plane;
pub use sphere::Sphere;
pub use triangle::Triangle;

use crate::geometry::{Ray, ShadingFrame};
use crate::params::{Params, SceneError};
use glam::{Vec2, Vec3};

/// The names of the shape kinds, as both scene formats write them.
pub const KINDS: &[&str] = &[
    "sphere",
    "plane",
    "disk",
    "rectangle",
    "cube",
    "triangle",
    "quad",
    "box",
    "mesh",
    "obj",
    "ply",
    "serialized",
    "cylinder",
];

/// The kinds that make instancing, which the scene formats read themselves.
pub const INSTANCING_KINDS: &[&str] = &["shapegroup", "instance"];

/// An analytic shape (all but triangle meshes).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Shape {
    Sphere(Sphere),
    Plane(Plane),
    Disk(Disk),
    Cylinder(Cylinder),
}

/// The local geometry of a shape at a point of its surface.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SurfacePoint {
    /// The point, computed from the surface (not from o + t d) to keep it accurate.
    pub point: Vec3,
    /// Unit geometric normal on the shape's front side.
    pub normal: Vec3,
    /// Texture coordinates.
    pub uv: Vec2,
    /// Derivatives of the point with respect to u and v.
    pub dpdu: Vec3,
    pub dpdv: Vec3,
}

impl SurfacePoint {
    /// The point and normal alone: texture coordinates and derivatives zero, for scenes
    /// whose materials read none.
    #[inline(always)]
    pub fn without_uv(point: Vec3, normal: Vec3) -> Self {
        SurfacePoint {
            point,
            normal,
            uv: Vec2::ZERO,
            dpdu: Vec3::ZERO,
            dpdv: Vec3::ZERO,
        }
    }
}

/// A point sampled on a shape for a receiver at `p` (area lights).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ShapeSample {
    /// A point sampled with density `pdf` per unit area.
    Area { point: Vec3, normal: Vec3, pdf: f32 },
    /// A direction `wi` from the receiver sampled with density `pdf` per unit solid angle, and
    /// the point of the shape it reaches.
    SolidAngle {
        wi: Vec3,
        point: Vec3,
        normal: Vec3,
        pdf: f32,
    },
}

/// How a shape's [`Shape::sample`] measures its density, seen from a receiver.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum SampleDensity {
    /// Uniform by area over a surface of this area.
    PerArea(f32),
    /// This density per unit solid angle.
    PerSolidAngle(f32),
    /// The shape cannot be sampled (an infinite plane).
    None,
}

impl Shape {
    /// The first `t` in the ray's interval where it meets the surface.
    #[inline(always)]
    pub fn intersect(&self, ray: &Ray) -> Option<f32> {
        match self {
            Shape::Sphere(s) => s.intersect(ray),
            Shape::Plane(s) => s.intersect(ray),
            Shape::Disk(s) => s.intersect(ray),
            Shape::Cylinder(s) => s.intersect(ray),
        }
    }

    /// The surface at the hit `t` of `ray`, with texture coordinates and their derivatives
    /// if `uv` (else zero).
    #[inline(always)]
    pub fn surface(&self, ray: &Ray, t: f32, uv: bool) -> SurfacePoint {
        match self {
            Shape::Sphere(s) => s.surface(ray, t, uv),
            Shape::Plane(s) => s.surface(ray, t, uv),
            Shape::Disk(s) => s.surface(ray, t, uv),
            Shape::Cylinder(s) => s.surface(ray, t, uv),
        }
    }

    /// A point of the surface for a receiver at `p`, from the uniform numbers `u`.
    #[inline(always)]
    pub fn sample(&self, p: Vec3, u: (f32, f32)) -> Option<ShapeSample> {
        match self {
            Shape::Sphere(s) => Some(s.sample(p, u)),
            Shape::Plane(_) => None,
            Shape::Disk(s) => Some(s.sample(u)),
            Shape::Cylinder(s) => Some(s.sample(u)),
        }
    }

    /// A point uniform by area over the whole surface, with its normal and density per unit
    /// area (what a particle tracer starts from; `None` for the infinite plane). A sphere's
    /// `sample` from its centre is its area sampling.
    pub fn sample_area(&self, u: (f32, f32)) -> Option<(Vec3, Vec3, f32)> {
        let sample = match self {
            Shape::Sphere(s) => s.sample(s.center, u),
            Shape::Plane(_) => return None,
            Shape::Disk(s) => s.sample(u),
            Shape::Cylinder(s) => s.sample(u),
        };
        match sample {
            ShapeSample::Area { point, normal, pdf } => Some((point, normal, pdf)),
            ShapeSample::SolidAngle { .. } => None,
        }
    }

    /// How [`Shape::sample`] for a receiver at `p` measures its density.
    #[inline]
    pub fn sample_density(&self, p: Vec3) -> SampleDensity {
        match self {
            Shape::Sphere(s) => s.sample_density(p),
            Shape::Plane(_) => SampleDensity::None,
            Shape::Disk(s) => SampleDensity::PerArea(s.area()),
            Shape::Cylinder(s) => SampleDensity::PerArea(s.area()),
        }
    }
}

/// Which primitive a ray hit: an analytic shape of [`Shapes::analytic`], a triangle of a
/// mesh, or a primitive of an instance's group (`prim` numbered by
/// [`ShapeGroup::encode`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PrimitiveId {
    Shape(u32),
    Triangle { mesh: u32, index: u32 },
    Instanced { instance: u32, prim: u32 },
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

/// The local geometry at a ray's closest hit: everything shading needs.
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
    /// Texture coordinates (a mesh's own, else the shape's parametrisation); zero unless the
    /// scene's materials read them (`Scene::needs_uv`).
    pub uv: Vec2,
    /// Derivatives of the point with respect to the texture coordinates, for textures,
    /// tangents and normal maps (zero as `uv`).
    pub dpdu: Vec3,
    pub dpdv: Vec3,
    /// Index of the surface's material in the scene.
    pub material: u32,
    /// The primitive hit (to find the emitter it belongs to).
    pub prim: PrimitiveId,
}

impl SurfaceHit {
    /// Whether the ray arrived at the front side (the side the geometric normal points to).
    #[inline]
    pub fn front_facing(&self, ray_dir: Vec3) -> bool {
        ray_dir.dot(self.geo_normal) < 0.0
    }

    /// The shading and geometric normals turned to the side the ray arrived at (`front`).
    #[inline(always)]
    pub fn normals_on_side(&self, front: bool) -> (Vec3, Vec3) {
        if front {
            (self.shading_normal, self.geo_normal)
        } else {
            (-self.shading_normal, -self.geo_normal)
        }
    }

    /// The local shading frame on the side the ray arrived at: z along the shading normal
    /// turned to that side, the first tangent along dp/du; the frame in which BSDFs are
    /// evaluated.
    #[inline(always)]
    pub fn shading_frame(&self, front: bool) -> ShadingFrame {
        ShadingFrame::with_tangent(self.normals_on_side(front).0, self.dpdu)
    }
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
    /// The analytic shapes, in the scene's order.
    pub analytic: Vec<WithMaterial<Shape>>,
    pub meshes: Vec<TriangleMesh>,
    /// The shape groups, seen only through their instances.
    pub groups: Vec<ShapeGroup>,
    pub instances: Vec<Instance>,
}

impl Shapes {
    /// Adds the shape of the kind `p` names, built from its parameters, with `material`;
    /// warnings about mesh files go to `warnings`.
    pub fn add_from_params(
        &mut self,
        p: &mut Params,
        material: u32,
        warnings: &mut Vec<String>,
    ) -> Result<(), SceneError> {
        let shape: Shape = match p.kind.as_str() {
            "sphere" => Sphere::from_params(p)?.into(),
            "plane" => Plane::from_params(p)?.into(),
            "disk" => Disk::from_params(p)?.into(),
            "cylinder" => Cylinder::from_params(p)?.into(),
            kind if KINDS.contains(&kind) => {
                let meshes = mesh::meshes_from_params(p, material, warnings)?;
                self.meshes.extend(meshes);
                return Ok(());
            }
            _ => return Err(p.unknown_kind(KINDS)),
        };
        self.push(shape, material);
        Ok(())
    }

    /// Adds an analytic shape.
    pub fn push(&mut self, shape: impl Into<Shape>, material: u32) {
        self.analytic.push(WithMaterial {
            shape: shape.into(),
            material,
        });
    }

    /// Number of primitives (analytic shapes and triangles).
    pub fn primitive_count(&self) -> usize {
        self.analytic.len() + self.meshes.iter().map(|m| m.len()).sum::<usize>()
    }

    /// The closest of the analytic shapes `listed` (indices into `analytic`: the ones an
    /// acceleration structure leaves outside its tree), shortening `ray.t_max` to each hit
    /// found.
    #[inline]
    pub fn intersect_listed(&self, listed: &[u32], ray: &mut Ray) -> Option<PrimitiveHit> {
        let mut best = None;
        for &i in listed {
            if let Some(t) = self.analytic[i as usize].shape.intersect(ray) {
                ray.t_max = t;
                best = Some(PrimitiveHit {
                    t,
                    u: 0.0,
                    v: 0.0,
                    prim: PrimitiveId::Shape(i),
                });
            }
        }
        best
    }

    /// Whether any of the analytic shapes `listed` lies in the ray's interval.
    #[inline]
    pub fn occluded_listed(&self, listed: &[u32], ray: &Ray) -> bool {
        listed
            .iter()
            .any(|&i| self.analytic[i as usize].shape.intersect(ray).is_some())
    }

    /// The local geometry at the closest hit `hit` of `ray`.
    ///
    /// Always inlined, as the path tracer's other per-vertex steps are: called, it returned
    /// its `SurfaceHit` through the stack, written field by field and read back in wider
    /// moves, and a load that spans several pending stores waits until they reach the cache
    /// (a failed store-to-load forward). Inlined, the fields stay in registers (and those
    /// that the integrator does not read are never computed): with `Emitters::sample` and
    /// `Bsdf::sample` inlined too, and the path's vertex and next ray written in place,
    /// Cornell box renders +13%, the dragon's +6% (`bench/ab.py render 5`).
    ///
    /// Texture coordinates and their derivatives are computed only if `uv` (a scene asks for
    /// them when a material reads them: [`crate::materials::Bsdf::needs_uv`]).
    #[inline(always)]
    pub fn surface(&self, ray: &Ray, hit: &PrimitiveHit, uv: bool) -> SurfaceHit {
        match hit.prim {
            PrimitiveId::Shape(i) => {
                let s = &self.analytic[i as usize];
                let g = s.shape.surface(ray, hit.t, uv);
                SurfaceHit {
                    t: hit.t,
                    point: g.point,
                    geo_normal: g.normal,
                    shading_normal: g.normal,
                    uv: g.uv,
                    dpdu: g.dpdu,
                    dpdv: g.dpdv,
                    material: s.material,
                    prim: hit.prim,
                }
            }
            PrimitiveId::Triangle { mesh, index } => {
                let m = &self.meshes[mesh as usize];
                m.surface(index as usize, hit.t, hit.u, hit.v, mesh, uv)
            }
            PrimitiveId::Instanced { instance, prim } => {
                // scenes without instances are the common ones: their arms get the registers
                std::hint::cold_path();
                self.instance_surface(ray, hit, instance, prim, uv)
            }
        }
    }

    /// [`Shapes::surface`], out of line: an instance's group's surface.
    #[inline(never)]
    pub(crate) fn surface_out_of_line(
        &self,
        ray: &Ray,
        hit: &PrimitiveHit,
        uv: bool,
    ) -> SurfaceHit {
        self.surface(ray, hit, uv)
    }

    /// [`Shapes::surface`] of a hit on an instance: the group's surface out of line
    /// ([`Shapes::surface_out_of_line`]), carried to world space here. Had the whole of it
    /// been a call, its result would have come back through memory, and LLVM would have
    /// written every arm's result there (the call's destination is the match's), so that
    /// scenes without instances copied each hit through the stack twice (1.3% of the
    /// instructions of a Whitted render of `lecture.toml`; cachegrind). Carried here, the
    /// transformed fields are values in registers, as the other arms' are.
    #[inline(always)]
    fn instance_surface(
        &self,
        ray: &Ray,
        hit: &PrimitiveHit,
        instance: u32,
        prim: u32,
        uv: bool,
    ) -> SurfaceHit {
        let inst = &self.instances[instance as usize];
        inst.surface(
            &self.groups[inst.group as usize],
            ray,
            hit,
            instance,
            prim,
            uv,
        )
    }
}

impl From<Sphere> for Shape {
    fn from(s: Sphere) -> Self {
        Shape::Sphere(s)
    }
}

impl From<Plane> for Shape {
    fn from(s: Plane) -> Self {
        Shape::Plane(s)
    }
}

impl From<Disk> for Shape {
    fn from(s: Disk) -> Self {
        Shape::Disk(s)
    }
}

impl From<Cylinder> for Shape {
    fn from(s: Cylinder) -> Self {
        Shape::Cylinder(s)
    }
}
