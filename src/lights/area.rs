//! The area light: a shape or a triangle mesh whose material emits (Mitsuba's `area`
//! emitter inside a `<shape>`, the TOML format's `emission`).
//!
//! A point of it is sampled the way its shape says ([`Shape::sample`]: by area, or by the
//! cone of directions a sphere subtends), a mesh's by choosing a triangle by area and then a
//! direction in the solid angle it subtends, or a point by area where that solid angle is
//! tiny or huge ([`MeshSampler`]); the radiance and its sidedness come from the material. A
//! textured radiance (Mitsuba's `area` emitter with a texture as `radiance`, Mitsuba 3.9.1
//! src/emitters/area.cpp) is looked up at the texture coordinates of the sampled point, as a
//! ray that hits it looks it up at the hit's; those lights are their own sources
//! ([`AreaSource::TexturedShape`], [`AreaSource::TexturedMesh`], sampled by area), so that
//! the untextured ones sample as before.

use super::{EmissionSample, EmitterPoint, EmitterSample};
use crate::geometry::{offset_ray_origin, Frame, Ray};
use crate::materials::Material;
use crate::params::{Params, SceneError};
use crate::sampling::warp::cosine_hemisphere;
use crate::shapes::{
    MeshSampler, PrimitiveId, SampleDensity, Shape, ShapeSample, Shapes, SurfaceHit, TriangleMesh,
};
use crate::textures::Texture;
use glam::{Vec2, Vec3};

/// The largest f32 below 1.
const ONE_MINUS_EPSILON: f32 = 1.0 - f32::EPSILON / 2.0;

/// What emits.
#[derive(Clone, Debug, PartialEq)]
pub enum AreaSource {
    /// The analytic shape of this index.
    Shape(u32),
    /// The triangle mesh of this index, with its table for sampling by area.
    Mesh { mesh: u32, sampler: MeshSampler },
    /// An analytic shape whose material's emission is a texture.
    TexturedShape(u32),
    /// A triangle mesh whose material's emission is a texture.
    TexturedMesh { mesh: u32, sampler: MeshSampler },
}

/// An emissive surface.
#[derive(Clone, Debug, PartialEq)]
pub struct AreaLight {
    pub source: AreaSource,
    /// The material whose emission it is.
    pub material: u32,
}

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

/// From a receiver at `p` to the point `q` of a light with normal `n_light`: the unit
/// direction, the shadow ray's target (offset off the light) and the factor distance^2 /
/// |cos| (as the two, so the callers' products round as they did) that turns a density per
/// unit area into one per unit solid angle; none where the
/// two points coincide or the direction grazes the light.
#[inline(always)]
fn toward(p: Vec3, q: Vec3, n_light: Vec3) -> Option<(Vec3, Vec3, f32, f32)> {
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
    Some((wi, offset_ray_origin(q, n_light, -d), dist2, cos))
}

/// As [`emitted`], for a textured emission at texture coordinates `uv`.
#[inline]
fn emitted_at(m: &Material, n_light: Vec3, wi: Vec3, uv: Vec2) -> Vec3 {
    if n_light.dot(wi) < 0.0 || m.emission_two_sided {
        m.emission_at(uv)
    } else {
        Vec3::ZERO
    }
}

impl AreaLight {
    /// The radiance of an area emitter: `radiance` (default 1), a colour or a texture (then
    /// the colour is 1 and the texture is returned too).
    pub fn radiance_from_params(p: &mut Params) -> Result<(Vec3, Option<Texture>), SceneError> {
        if let Some((t, _)) = p.take_texture(&["radiance"])? {
            return Ok((Vec3::ONE, Some(t)));
        }
        Ok((p.color_or(&["radiance"], Vec3::ONE)?, None))
    }

    /// The light of mesh `index` (not empty) of the scene, whose emission is textured or not.
    pub fn mesh(index: u32, mesh: &TriangleMesh, material: u32, textured: bool) -> Self {
        let (mesh, sampler) = (index, MeshSampler::new(mesh));
        AreaLight {
            source: if textured {
                AreaSource::TexturedMesh { mesh, sampler }
            } else {
                AreaSource::Mesh { mesh, sampler }
            },
            material,
        }
    }

    /// The light of the analytic shape `index` of the scene, whose emission is textured or not.
    pub fn shape(index: u32, material: u32, textured: bool) -> Self {
        AreaLight {
            source: if textured {
                AreaSource::TexturedShape(index)
            } else {
                AreaSource::Shape(index)
            },
            material,
        }
    }

    /// Whether a shape can be an area light: it must have points to sample (an infinite
    /// plane has none).
    pub fn can_sample(shape: &Shape) -> bool {
        shape.sample_density(Vec3::ZERO) != SampleDensity::None
    }

    /// The emitted power: π L A for a surface of area A emitting the radiance L from one
    /// side, twice that from both.
    pub fn power(&self, shapes: &Shapes, materials: &[Material]) -> Vec3 {
        let m = &materials[self.material as usize];
        let area = match &self.source {
            AreaSource::Mesh { sampler, .. } | AreaSource::TexturedMesh { sampler, .. } => {
                sampler.area
            }
            AreaSource::Shape(i) | AreaSource::TexturedShape(i) => {
                match &shapes.analytic[*i as usize].shape {
                    Shape::Sphere(s) => 4.0 * std::f32::consts::PI * s.radius * s.radius,
                    Shape::Disk(d) => d.area(),
                    Shape::Cylinder(c) => c.area(),
                    Shape::Plane(_) => 0.0,
                }
            }
        };
        let sides = if m.emission_two_sided { 2.0 } else { 1.0 };
        let texture = m
            .emission_texture
            .as_ref()
            .map_or(Vec3::ONE, super::texture_mean);
        m.emission * texture * (std::f32::consts::PI * area * sides)
    }

    /// A point uniform by area over the surface, with its radiance (the particle tracer's
    /// `sample_position`, Mitsuba 3.9.1 src/emitters/area.cpp: weight 1 / pdf = the area);
    /// `u_rest` picks a mesh's triangle, `u` the point; a textured emission is looked up at
    /// the point's texture coordinates.
    pub fn sample_point(
        &self,
        shapes: &Shapes,
        materials: &[Material],
        u_rest: f32,
        u: (f32, f32),
    ) -> Option<EmitterPoint> {
        let m = &materials[self.material as usize];
        let (point, normal, pdf, radiance) = match &self.source {
            AreaSource::Mesh { mesh, sampler } => {
                let (t, b1, b2) = sampler.sample_triangle(u_rest, u);
                let q = shapes.meshes[*mesh as usize].triangle(t).point_at(b1, b2);
                (q, sampler.normal(t), 1.0 / sampler.area, m.emission)
            }
            AreaSource::TexturedMesh { mesh, sampler } => {
                let (t, b1, b2) = sampler.sample_triangle(u_rest, u);
                let s = shapes.meshes[*mesh as usize].surface(t, 0.0, b1, b2, *mesh, true);
                (
                    s.point,
                    sampler.normal(t),
                    1.0 / sampler.area,
                    m.emission_at(s.uv),
                )
            }
            AreaSource::Shape(i) => {
                let (q, n, pdf) = shapes.analytic[*i as usize].shape.sample_area(u)?;
                (q, n, pdf, m.emission)
            }
            AreaSource::TexturedShape(i) => {
                let shape = &shapes.analytic[*i as usize].shape;
                let (q, n, pdf) = shape.sample_area(u)?;
                // the texture coordinates there, from the shape's own parametrisation, as a
                // ray arriving along the normal finds them
                let uv = shape.surface(&Ray::new(q + n, -n), 1.0, true).uv;
                (q, n, pdf, m.emission_at(uv))
            }
        };
        if pdf.is_nan() || pdf <= 0.0 {
            return None;
        }
        Some(EmitterPoint {
            point,
            normal,
            radiance,
            inv_pdf: 1.0 / pdf,
            two_sided: m.emission_two_sided,
        })
    }

    /// A ray leaving the surface: a point uniform by area and a cosine-weighted direction on
    /// its emitting side (either side, each with probability 1/2, if it emits from both), as
    /// Mitsuba's `area` emitter's `sample_ray`; the weight L π A (twice that from both sides)
    /// is L cos θ / (pdf_area pdf_direction).
    pub fn sample_emission(
        &self,
        shapes: &Shapes,
        materials: &[Material],
        u_rest: f32,
        u_pos: (f32, f32),
        u_dir: (f32, f32),
    ) -> Option<EmissionSample> {
        let p = self.sample_point(shapes, materials, u_rest, u_pos)?;
        let (u0, normal, sides) = if !p.two_sided {
            (u_dir.0, p.normal, 1.0)
        } else if u_dir.0 < 0.5 {
            (2.0 * u_dir.0, p.normal, 2.0)
        } else {
            ((2.0 * u_dir.0 - 1.0).min(ONE_MINUS_EPSILON), -p.normal, 2.0)
        };
        let dir = Frame::new(normal).to_world(cosine_hemisphere((u0, u_dir.1)));
        Some(EmissionSample {
            point: p.point,
            normal,
            dir,
            weight: p.radiance * (std::f32::consts::PI * sides * p.inv_pdf),
        })
    }

    /// Light arriving at `p` from a point of the surface, which was chosen with probability
    /// `choice`; `u_rest` picks a mesh's triangle, `u` the point.
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    pub fn sample(
        &self,
        choice: f32,
        shapes: &Shapes,
        materials: &[Material],
        p: Vec3,
        u_rest: f32,
        u: (f32, f32),
    ) -> Option<EmitterSample> {
        let material = &materials[self.material as usize];
        // a point `q` with normal `n_light`, sampled with area density `pdf_area`, and the
        // conversion below (one copy of it, not a closure called from several branches,
        // which LLVM kept out of line)
        let sample = match &self.source {
            AreaSource::Mesh { mesh, sampler } => {
                sampler.sample(&shapes.meshes[*mesh as usize], p, u_rest, u)
            }
            AreaSource::Shape(i) => shapes.analytic[*i as usize].shape.sample(p, u)?,
            AreaSource::TexturedShape(_) | AreaSource::TexturedMesh { .. } => {
                return self.sample_textured(choice, shapes, material, p, u_rest, u)
            }
        };
        let (q, n_light, pdf_area) = match sample {
            ShapeSample::Area { point, normal, pdf } => (point, normal, pdf),
            ShapeSample::SolidAngle {
                wi,
                point,
                normal,
                pdf,
            } => {
                return Some(EmitterSample {
                    wi,
                    target: Some(offset_ray_origin(point, normal, p - point)),
                    radiance: emitted(material, normal, wi),
                    pdf: choice * pdf,
                    choice,
                })
            }
        };
        let (wi, target, dist2, cos) = toward(p, q, n_light)?;
        Some(EmitterSample {
            wi,
            target: Some(target),
            radiance: emitted(material, n_light, wi),
            pdf: choice * pdf_area * dist2 / cos,
            choice,
        })
    }

    /// [`AreaLight::sample`] for a textured emission: the radiance at the sampled point's
    /// texture coordinates (a mesh's from its triangle's, a shape's from its surface there).
    ///
    /// Inlined too: called out of line, its result came back through memory, and so did that
    /// of every `sample` (the Cornell box's render took 1.7% more instructions than before
    /// textured lights, 0.6% inlined; callgrind, 96 x 96 at 8 spp).
    #[inline(always)]
    fn sample_textured(
        &self,
        choice: f32,
        shapes: &Shapes,
        material: &Material,
        p: Vec3,
        u_rest: f32,
        u: (f32, f32),
    ) -> Option<EmitterSample> {
        let (q, n_light, pdf, uv) = match &self.source {
            AreaSource::TexturedMesh { mesh, sampler } => {
                let m = &shapes.meshes[*mesh as usize];
                let (t, b1, b2) = sampler.sample_triangle(u_rest, u);
                let s = m.surface(t, 0.0, b1, b2, *mesh, true);
                (s.point, sampler.normal(t), 1.0 / sampler.area, s.uv)
            }
            AreaSource::TexturedShape(i) => {
                let shape = &shapes.analytic[*i as usize].shape;
                let sample = shape.sample(p, u)?;
                let (point, normal, pdf, per_area) = match sample {
                    ShapeSample::Area { point, normal, pdf } => (point, normal, pdf, true),
                    ShapeSample::SolidAngle {
                        point, normal, pdf, ..
                    } => (point, normal, pdf, false),
                };
                // the texture coordinates there, from the shape's own parametrisation
                let d = point - p;
                let dist = d.length();
                if dist == 0.0 {
                    return None;
                }
                let uv = shape.surface(&Ray::new(p, d / dist), dist, true).uv;
                if !per_area {
                    let wi = d / dist;
                    return Some(EmitterSample {
                        wi,
                        target: Some(offset_ray_origin(point, normal, p - point)),
                        radiance: emitted_at(material, normal, wi, uv),
                        pdf: choice * pdf,
                        choice,
                    });
                }
                (point, normal, pdf, uv)
            }
            AreaSource::Shape(_) | AreaSource::Mesh { .. } => unreachable!("not textured"),
        };
        let (wi, target, dist2, cos) = toward(p, q, n_light)?;
        Some(EmitterSample {
            wi,
            target: Some(target),
            radiance: emitted_at(material, n_light, wi, uv),
            pdf: choice * pdf * dist2 / cos,
            choice,
        })
    }

    /// The solid-angle density with which `sample` at `p`, chosen with probability `choice`,
    /// picks the point `hit` of the light (found along the unit direction `wi`).
    pub fn pdf(&self, choice: f32, shapes: &Shapes, p: Vec3, wi: Vec3, hit: &SurfaceHit) -> f32 {
        let dist2 = (hit.point - p).length_squared();
        let cos = hit.geo_normal.dot(wi).abs();
        if cos == 0.0 {
            return 0.0;
        }
        let density = match (&self.source, hit.prim) {
            (AreaSource::Mesh { mesh, sampler }, PrimitiveId::Triangle { index, .. }) => {
                let mesh = &shapes.meshes[*mesh as usize];
                return choice
                    * sampler.pdf(mesh, index as usize, p, hit.point, wi, hit.geo_normal);
            }
            // instances never emit
            (AreaSource::Mesh { .. }, PrimitiveId::Shape(_) | PrimitiveId::Instanced { .. }) => {
                SampleDensity::None
            }
            // textured meshes are sampled by area
            (AreaSource::TexturedMesh { sampler, .. }, _) => SampleDensity::PerArea(sampler.area),
            (AreaSource::Shape(i) | AreaSource::TexturedShape(i), _) => {
                shapes.analytic[*i as usize].shape.sample_density(p)
            }
        };
        match density {
            SampleDensity::PerArea(area) => choice * dist2 / (cos * area),
            SampleDensity::PerSolidAngle(pdf) => choice * pdf,
            SampleDensity::None => 0.0,
        }
    }
}
