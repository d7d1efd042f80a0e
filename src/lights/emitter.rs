//! Every source of light in a scene, as the path tracer samples it: point lights, emissive
//! shapes (area lights) and the constant environment.
//!
//! Next event estimation picks one emitter uniformly (as Mitsuba does when no sampling weights
//! are given) and a point or direction on it; [`Emitters::pdf`] gives the same density for a
//! direction found by BSDF sampling, for multiple importance sampling.

use crate::geometry::{offset_ray_origin, PrimitiveId, Shapes, SurfaceHit};
use crate::lights::PointLight;
use crate::materials::Material;
use crate::sampling::warp::{
    uniform_cone, uniform_cone_pdf, uniform_sphere, uniform_triangle, Frame, UNIFORM_SPHERE_PDF,
};
use glam::Vec3;

/// The radiance that the area light of material `m` with normal `n_light` sends along `wi`
/// (pointing from the receiver to the light): area lights emit from their front side only,
/// unless the material says both.
#[inline(always)]
fn emitted(m: &Material, n_light: Vec3, wi: Vec3) -> Vec3 {
    if n_light.dot(wi) < 0.0 || m.emission_two_sided {
        m.emission
    } else {
        Vec3::ZERO
    }
}

/// One light source.
#[derive(Clone, Debug, PartialEq)]
pub enum Emitter {
    /// A point light: a delta light, reachable only by next event estimation.
    Point(PointLight),
    /// An emissive triangle mesh, sampled uniformly by area: a triangle by the cumulative
    /// areas `cdf`, then a point on it. `normals` are the triangles' unit geometric normals
    /// (0 for a degenerate one), computed once rather than for every sample.
    Mesh {
        mesh: u32,
        cdf: Vec<f32>,
        normals: Vec<Vec3>,
        area: f32,
    },
    /// An emissive sphere, sampled uniformly in the cone of directions it subtends (by area
    /// from inside).
    Sphere { index: u32 },
    /// An emissive disk, sampled uniformly by area.
    Disk { index: u32 },
    /// The constant environment, sampled uniformly over the sphere of directions.
    Environment { radiance: Vec3 },
}

/// Light arriving at a point from a sampled point of an emitter.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EmitterSample {
    /// Unit direction towards the light.
    pub wi: Vec3,
    /// The point to aim the shadow ray at (already moved off the emitter's surface), or
    /// `None` for the environment (the shadow ray is unbounded).
    pub target: Option<Vec3>,
    /// Radiance (area lights, environment) or I / r^2 (point lights) arriving along -wi.
    pub radiance: Vec3,
    /// Solid-angle density of the direction, the choice of the emitter included; 0 for
    /// point lights (delta).
    pub pdf: f32,
    /// Probability of having chosen this emitter (1 / count).
    pub choice: f32,
}

/// The emitters of a scene, and the emitter that each emissive primitive belongs to.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Emitters {
    pub list: Vec<Emitter>,
    mesh_emitter: Vec<Option<u32>>,
    sphere_emitter: Vec<Option<u32>>,
    disk_emitter: Vec<Option<u32>>,
    environment: Option<u32>,
}

impl Emitters {
    /// Collects the point lights, the shapes whose material emits, and the environment.
    pub fn new(
        shapes: &Shapes,
        materials: &[Material],
        lights: &[PointLight],
        environment: Vec3,
    ) -> Self {
        let mut e = Emitters::default();
        e.list.extend(lights.iter().map(|l| Emitter::Point(*l)));
        let emits = |m: u32| materials[m as usize].emission != Vec3::ZERO;
        for (i, m) in shapes.meshes.iter().enumerate() {
            let mut slot = None;
            if emits(m.material) && !m.is_empty() {
                let mut cdf = Vec::with_capacity(m.len());
                let mut normals = Vec::with_capacity(m.len());
                let mut total = 0.0f32;
                for t in 0..m.len() {
                    let n = m.triangle(t).normal();
                    total += 0.5 * n.length();
                    cdf.push(total);
                    normals.push(n.normalize_or_zero());
                }
                slot = Some(e.list.len() as u32);
                e.list.push(Emitter::Mesh {
                    mesh: i as u32,
                    cdf,
                    normals,
                    area: total,
                });
            }
            e.mesh_emitter.push(slot);
        }
        for (i, s) in shapes.spheres.iter().enumerate() {
            let slot = emits(s.material).then(|| {
                e.list.push(Emitter::Sphere { index: i as u32 });
                (e.list.len() - 1) as u32
            });
            e.sphere_emitter.push(slot);
        }
        for (i, d) in shapes.disks.iter().enumerate() {
            let slot = emits(d.material).then(|| {
                e.list.push(Emitter::Disk { index: i as u32 });
                (e.list.len() - 1) as u32
            });
            e.disk_emitter.push(slot);
        }
        if environment != Vec3::ZERO {
            e.environment = Some(e.list.len() as u32);
            e.list.push(Emitter::Environment {
                radiance: environment,
            });
        }
        e
    }

    pub fn is_empty(&self) -> bool {
        self.list.is_empty()
    }

    /// The emitter a primitive belongs to, if it emits.
    #[inline]
    pub fn of_primitive(&self, prim: PrimitiveId) -> Option<u32> {
        match prim {
            PrimitiveId::Triangle { mesh, .. } => {
                self.mesh_emitter.get(mesh as usize).copied().flatten()
            }
            PrimitiveId::Sphere(i) => self.sphere_emitter.get(i as usize).copied().flatten(),
            PrimitiveId::Disk(i) => self.disk_emitter.get(i as usize).copied().flatten(),
            PrimitiveId::Plane(_) => None,
        }
    }

    /// Samples light arriving at `p` from one emitter chosen with `u_choice`, with `u` for the
    /// point on it. `materials` give the radiance and sidedness of emissive shapes.
    ///
    /// Always inlined (with `sample_emitter`), so that the sample stays in registers rather
    /// than going back through the stack: see `Shapes::surface`.
    #[inline(always)]
    pub fn sample(
        &self,
        shapes: &Shapes,
        materials: &[Material],
        p: Vec3,
        u_choice: f32,
        u: (f32, f32),
    ) -> Option<EmitterSample> {
        let n = self.list.len();
        if n == 0 {
            return None;
        }
        let scaled = u_choice * n as f32;
        let index = (scaled as usize).min(n - 1);
        // the rest of the choice number is still uniform: it picks the triangle of a mesh
        let u_rest = (scaled - index as f32).clamp(0.0, 1.0);
        self.sample_emitter(index, 1.0 / n as f32, shapes, materials, p, u_rest, u)
    }

    /// Samples light arriving at `p` from the emitter `index`, which was chosen with
    /// probability `choice`; `u_rest` picks a mesh's triangle, `u` the point.
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    pub fn sample_emitter(
        &self,
        index: usize,
        choice: f32,
        shapes: &Shapes,
        materials: &[Material],
        p: Vec3,
        u_rest: f32,
        u: (f32, f32),
    ) -> Option<EmitterSample> {
        // area lights give a point `q` with normal `n_light`, sampled with area density
        // `pdf_area`, and share the conversion below (one copy of it, not a closure called
        // from three branches, which LLVM kept out of line)
        let (q, n_light, pdf_area, material) = match &self.list[index] {
            Emitter::Point(light) => {
                let s = light.sample(p);
                return Some(EmitterSample {
                    wi: s.wi,
                    target: Some(light.position),
                    radiance: s.irradiance,
                    pdf: 0.0,
                    choice,
                });
            }
            Emitter::Mesh {
                mesh,
                cdf,
                normals,
                area,
            } => {
                let m = &shapes.meshes[*mesh as usize];
                let target = u_rest * area;
                let t = cdf.partition_point(|&c| c < target).min(cdf.len() - 1);
                let (b1, b2) = uniform_triangle(u);
                let q = m.triangle(t).point_at(b1, b2);
                (q, normals[t], 1.0 / area, m.material)
            }
            Emitter::Sphere { index } => {
                let s = &shapes.spheres[*index as usize];
                let (c, r) = (s.shape.center, s.shape.radius);
                let to_center = c - p;
                let d2 = to_center.length_squared();
                if d2 <= r * r * 1.0001 {
                    // inside (or on) the sphere: uniformly by area
                    let nq = uniform_sphere(u);
                    (
                        c + r * nq,
                        nq,
                        1.0 / (4.0 * std::f32::consts::PI * r * r),
                        s.material,
                    )
                } else {
                    // the cone of directions the sphere subtends
                    let cos_max = (1.0 - r * r / d2).max(0.0).sqrt();
                    let wi = Frame::new(to_center / d2.sqrt()).to_world(uniform_cone(u, cos_max));
                    let ray = crate::geometry::Ray::new(p, wi);
                    // the near intersection; at the cone's rim rounding may miss: take the
                    // closest point
                    let t = s.shape.intersect(&ray).unwrap_or_else(|| to_center.dot(wi));
                    let (q, nq) = s.shape.hit_point_and_normal(&ray, t);
                    return Some(EmitterSample {
                        wi,
                        target: Some(offset_ray_origin(q, nq, p - q)),
                        radiance: emitted(&materials[s.material as usize], nq, wi),
                        pdf: choice * uniform_cone_pdf(cos_max),
                        choice,
                    });
                }
            }
            Emitter::Disk { index } => {
                let d = &shapes.disks[*index as usize];
                let (x, y) = crate::sampling::warp::uniform_disk(u);
                let q = d.shape.center + x * d.shape.u + y * d.shape.v;
                (q, d.shape.normal, 1.0 / d.shape.area(), d.material)
            }
            Emitter::Environment { radiance } => {
                return Some(EmitterSample {
                    wi: uniform_sphere(u),
                    target: None,
                    radiance: *radiance,
                    pdf: choice * UNIFORM_SPHERE_PDF,
                    choice,
                })
            }
        };
        // from area to solid angle density: distance^2 / |cos|
        let d = q - p;
        let dist2 = d.length_squared();
        if dist2 == 0.0 {
            return None;
        }
        // one division, not one per component (glam divides each)
        let wi = d * (1.0 / dist2.sqrt());
        let cos = n_light.dot(wi).abs();
        if cos == 0.0 {
            return None;
        }
        Some(EmitterSample {
            wi,
            target: Some(offset_ray_origin(q, n_light, -d)),
            radiance: emitted(&materials[material as usize], n_light, wi),
            pdf: choice * pdf_area * dist2 / cos,
            choice,
        })
    }

    /// The solid-angle density with which `sample` at `p` picks the point `hit` (found along
    /// the unit direction `wi`), the choice of its emitter included.
    pub fn pdf(&self, shapes: &Shapes, p: Vec3, wi: Vec3, hit: &SurfaceHit) -> f32 {
        let Some(index) = self.of_primitive(hit.prim) else {
            return 0.0;
        };
        let choice = 1.0 / self.list.len() as f32;
        let dist2 = (hit.point - p).length_squared();
        let cos = hit.geo_normal.dot(wi).abs();
        if cos == 0.0 {
            return 0.0;
        }
        match &self.list[index as usize] {
            Emitter::Mesh { area, .. } => choice * dist2 / (cos * area),
            Emitter::Disk { index } => {
                choice * dist2 / (cos * shapes.disks[*index as usize].shape.area())
            }
            Emitter::Sphere { index } => {
                let s = &shapes.spheres[*index as usize];
                let (c, r) = (s.shape.center, s.shape.radius);
                let d2 = (c - p).length_squared();
                if d2 <= r * r * 1.0001 {
                    choice * dist2 / (cos * 4.0 * std::f32::consts::PI * r * r)
                } else {
                    choice * uniform_cone_pdf((1.0 - r * r / d2).max(0.0).sqrt())
                }
            }
            Emitter::Point(_) | Emitter::Environment { .. } => 0.0,
        }
    }

    /// The density of the environment's direction sampling, the choice included (0 without).
    #[inline]
    pub fn environment_pdf(&self) -> f32 {
        match self.environment {
            Some(_) => UNIFORM_SPHERE_PDF / self.list.len() as f32,
            None => 0.0,
        }
    }
}
