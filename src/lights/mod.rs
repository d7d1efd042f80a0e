//! Lights: every source of light in a scene, as the integrators sample it.
//!
//! | kind | file | what it is |
//! | --- | --- | --- |
//! | point | [`point`] | the lecture's point light: a delta light, reached by shadow rays only |
//! | area | [`area`] | an emissive shape or mesh, sampled by area or by solid angle (the shape's choice) |
//! | environment | [`environment`] | the constant radiance of rays that leave the scene |
//! | directional | [`directional`] | Mitsuba's `directional`: irradiance from one direction (delta) |
//! | spot | [`spot`] | Mitsuba's `spot`: a point light with a falloff cone and an optional texture (delta) |
//! | projector | [`projector`] | Mitsuba's `projector`: a pinhole projecting an image (delta) |
//! | envmap | [`envmap`] | an equirectangular image of the radiance of rays that leave the scene |
//!
//! [`Emitter`] declares what every light answers, once: a sampled direction towards it with
//! the radiance arriving from there ([`EmitterSample`]), and the density with which that
//! sampling would have chosen a direction found otherwise (by BSDF sampling, for multiple
//! importance sampling). [`Emitters`] is a scene's list of them.
//!
//! Next event estimation picks one emitter in proportion to its power (Mitsuba picks
//! uniformly), from a [`DiscreteDistribution`] over the emitters' [`Emitter::power`] (the
//! lights at infinity get a fixed share each, as pbrt-v4's: see `power_choice`), and a
//! point or direction on it; [`Emitters::pdf`] and [`Emitters::environment_pdf`] include the
//! same probability of the choice, for MIS. A scene with one emitter, or emitters without
//! power, picks as before (uniformly, bit for bit); [`Emitters::pick_uniformly`] restores
//! Mitsuba's uniform choice, to measure what the power saves.
//!
//! A new kind of light is one new file and one line in [`Emitter`] (and in each `match` of
//! its delegating `impl`).

pub mod area;
pub mod directional;
pub mod environment;
pub mod envmap;
pub mod point;
pub mod projector;
pub mod spot;

pub use area::{AreaLight, AreaSource};
pub use directional::DirectionalLight;
pub use environment::ConstantEnvironment;
pub use envmap::EnvironmentMap;
pub use point::PointLight;
pub use projector::Projector;
pub use spot::SpotLight;

use crate::materials::Material;
use crate::params::{Params, SceneError};
use crate::sampling::DiscreteDistribution;
use crate::shapes::{MeshSampler, PrimitiveId, Shapes, SurfaceHit};
use crate::textures::{Texture, TextureCache, TexturePoint};
use glam::Vec3;

/// One light source.
#[derive(Clone, Debug, PartialEq)]
pub enum Emitter {
    Point(PointLight),
    Area(AreaLight),
    Environment(ConstantEnvironment),
    Directional(DirectionalLight),
    Spot(SpotLight),
    Projector(Projector),
    EnvironmentMap(EnvironmentMap),
}

/// The names of the light kinds, as both scene formats write them.
pub const KINDS: &[&str] = &[
    "point",
    "constant",
    "area",
    "directional",
    "spot",
    "projector",
    "envmap",
];

/// The light of the kind `p` names, built from its parameters: every kind but the area light,
/// which belongs to the shape that emits (and is made from it by [`Emitters::new`]). Images
/// (`envmap`) are read through `textures`.
pub fn light_from_params(
    p: &mut Params,
    textures: &mut TextureCache,
) -> Result<Emitter, SceneError> {
    Ok(match p.kind.as_str() {
        "point" => Emitter::Point(PointLight::from_params(p)?),
        "constant" => Emitter::Environment(ConstantEnvironment::from_params(p)?),
        "directional" => Emitter::Directional(DirectionalLight::from_params(p)?),
        "spot" => Emitter::Spot(SpotLight::from_params(p)?),
        "projector" => Emitter::Projector(Projector::from_params(p)?),
        "area" => {
            return Err(p.error_at_kind(
                "an area light belongs to the shape that emits: an <emitter> inside its <shape> (Mitsuba), a material's `emission` (TOML)",
            ))
        }
        "envmap" => Emitter::EnvironmentMap(EnvironmentMap::from_params(p, textures)?),
        _ => return Err(p.unknown_kind(KINDS)),
    })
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

/// A ray leaving an emitter, where a particle tracer's path starts.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EmissionSample {
    pub point: Vec3,
    /// The surface's unit normal on the side the ray leaves from; zero for a point light.
    pub normal: Vec3,
    /// Unit direction of the ray.
    pub dir: Vec3,
    /// L cos θ / (pdf_position pdf_direction) (the power for a point light), the choice of
    /// the emitter included when it comes from [`Emitters::sample_emission`].
    pub weight: Vec3,
}

/// What the particle tracer's direct view of the emitters connects to the camera.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum VisibleEmitter {
    /// A point of an area light.
    Point(EmitterPoint),
    /// A direction towards a light at infinity, with its radiance over the density of the
    /// direction (the choice of the emitter included).
    Direction { dir: Vec3, weight: Vec3 },
}

/// A point of an area emitter sampled by area, for the particle tracer's direct view of the
/// emitters.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EmitterPoint {
    pub point: Vec3,
    /// The unit geometric normal, on the emitting side.
    pub normal: Vec3,
    /// The radiance it emits from its front (and, if `two_sided`, its back).
    pub radiance: Vec3,
    /// 1 / the density per unit area, the choice of the emitter included when it comes from
    /// [`Emitters::sample_visible`].
    pub inv_pdf: f32,
    pub two_sided: bool,
}

impl Emitter {
    /// Light arriving at `p` from this emitter, chosen with probability `choice`; `u_rest`
    /// picks a mesh's triangle, `u` the point. `shapes` and `materials` give area lights their
    /// geometry, radiance and sidedness.
    ///
    /// Every kind's sampler is inlined here: where one kind's was a call, it returned its
    /// sample through memory, LLVM gave every kind's result that place (the call's
    /// destination is the match's), and the path tracer copied each sample through the stack
    /// (with the spot light's and the environment map's called; inlining them, with
    /// `Accel::occluded8` inlined again, saved 2.3% of the Cornell box's instructions;
    /// cachegrind).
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
        match self {
            Emitter::Point(l) => Some(l.sample_emitter(p, choice)),
            Emitter::Area(l) => l.sample(choice, shapes, materials, p, u_rest, u),
            Emitter::Environment(l) => Some(l.sample(choice, u)),
            Emitter::Directional(l) => Some(l.sample(choice)),
            Emitter::Spot(l) => Some(l.sample(p, choice)),
            Emitter::Projector(l) => Some(l.sample(p, choice)),
            Emitter::EnvironmentMap(l) => l.sample(choice, u),
        }
    }

    /// Whether the particle tracer can start paths on this emitter, and if not, why: it
    /// samples emission from area lights (textured or not), point, spot and directional
    /// lights and the environments, not from projectors.
    pub fn particle_support(&self) -> Result<(), &'static str> {
        match self {
            Emitter::Point(_) | Emitter::Spot(_) | Emitter::Area(_) => Ok(()),
            Emitter::Environment(_) | Emitter::Directional(_) | Emitter::EnvironmentMap(_) => {
                Ok(())
            }
            Emitter::Projector(_) => Err("a projector emitter"),
        }
    }

    /// A ray leaving this emitter (`u_rest` picks a mesh's triangle, `u_pos` the point,
    /// `u_dir` the direction), for the kinds [`Emitter::particle_support`] accepts; `None`
    /// for the others. A light at infinity sends its ray from a disk of the radius of
    /// `sphere` (centre, radius: around the scene) facing the ray's direction, outside the
    /// sphere, the direction drawn as next event estimation draws it (the opposite of the
    /// direction towards the light): weight L / pdf_direction times the disk's area π r^2
    /// (E π r^2 for a directional light), as Mitsuba's `constant`, `envmap` and
    /// `directional` `sample_ray`.
    pub fn sample_emission(
        &self,
        shapes: &Shapes,
        materials: &[Material],
        sphere: (Vec3, f32),
        u_rest: f32,
        u_pos: (f32, f32),
        u_dir: (f32, f32),
    ) -> Option<EmissionSample> {
        match self {
            Emitter::Point(l) => Some(l.sample_emission(u_dir)),
            Emitter::Spot(l) => Some(l.sample_emission(u_dir)),
            Emitter::Area(l) => l.sample_emission(shapes, materials, u_rest, u_pos, u_dir),
            Emitter::Environment(_) | Emitter::Directional(_) | Emitter::EnvironmentMap(_) => {
                let s = self.sample(1.0, shapes, materials, sphere.0, u_rest, u_dir)?;
                let dir = -s.wi;
                let (c, r) = sphere;
                let (a, b) = crate::sampling::warp::uniform_disk(u_pos);
                let disk = crate::geometry::Frame::new(dir).to_world(Vec3::new(a, b, 0.0));
                let density = if s.pdf > 0.0 { s.pdf } else { 1.0 };
                Some(EmissionSample {
                    point: c + r * (disk - dir),
                    normal: Vec3::ZERO,
                    dir,
                    weight: s.radiance * (std::f32::consts::PI * r * r / density),
                })
            }
            Emitter::Projector(_) => None,
        }
    }

    /// Whether the emitter is a surface (an area light).
    pub fn is_area(&self) -> bool {
        matches!(self, Emitter::Area(_))
    }

    /// Whether the light comes from a single point or direction (a delta light), which only
    /// next event estimation and shadow rays reach.
    pub fn is_delta(&self) -> bool {
        match self {
            Emitter::Point(_) => true,
            Emitter::Area(_) | Emitter::Environment(_) => false,
            Emitter::Directional(_) | Emitter::Spot(_) | Emitter::Projector(_) => true,
            Emitter::EnvironmentMap(_) => false,
        }
    }

    /// The radiance of a constant environment (zero for the other kinds).
    pub fn environment_radiance(&self) -> Vec3 {
        match self {
            Emitter::Environment(e) => e.radiance,
            Emitter::Point(_) | Emitter::Area(_) => Vec3::ZERO,
            Emitter::Directional(_) | Emitter::Spot(_) | Emitter::Projector(_) => Vec3::ZERO,
            Emitter::EnvironmentMap(_) => Vec3::ZERO,
        }
    }

    /// Whether the light is at infinity (no position: it comes from directions).
    pub fn is_infinite(&self) -> bool {
        match self {
            Emitter::Environment(_) | Emitter::Directional(_) => true,
            Emitter::Point(_) | Emitter::Area(_) => false,
            Emitter::Spot(_) | Emitter::Projector(_) => false,
            Emitter::EnvironmentMap(_) => true,
        }
    }

    /// The power the emitter sends into a scene bounded by a sphere of radius `radius` (W per
    /// RGB channel; an estimate for the environment and textured lights), by which next
    /// event estimation picks it.
    pub fn power(&self, shapes: &Shapes, materials: &[Material], radius: f32) -> Vec3 {
        match self {
            Emitter::Point(l) => l.power(),
            Emitter::Area(l) => l.power(shapes, materials),
            Emitter::Environment(l) => l.power(radius),
            Emitter::Directional(l) => l.power(radius),
            Emitter::Spot(l) => l.power(),
            Emitter::Projector(l) => l.power(),
            // at infinity: picked with a fixed share, whatever its power
            Emitter::EnvironmentMap(_) => Vec3::ZERO,
        }
    }
}

/// The emitters of a scene, and the emitter that each emissive primitive belongs to.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Emitters {
    pub list: Vec<Emitter>,
    mesh_emitter: Vec<Option<u32>>,
    shape_emitter: Vec<Option<u32>>,
    environment: Option<u32>,
    /// The choice of an emitter in proportion to its power; `None`: uniform (one emitter, no
    /// power anywhere, or [`Emitters::pick_uniformly`]).
    by_power: Option<DiscreteDistribution>,
    /// The centre and radius of a sphere around the shapes, where particles from the lights
    /// at infinity start.
    sphere: (Vec3, f32),
}

impl Emitters {
    /// Collects the lights of `lights` in their order (but the constant environments), the
    /// shapes whose material emits (meshes first, then the analytic shapes in the scene's
    /// order), and the constant environment (`environment`, the sum of those of `lights`), as
    /// one emitter.
    pub fn new(
        shapes: &Shapes,
        materials: &[Material],
        lights: &[Emitter],
        environment: Vec3,
    ) -> Self {
        let mut e = Emitters::default();
        e.list.extend(
            lights
                .iter()
                .filter(|l| !matches!(l, Emitter::Environment(_)))
                .cloned(),
        );
        let emits = |m: u32| materials[m as usize].emission != Vec3::ZERO;
        let textured = |m: u32| materials[m as usize].emission_texture.is_some();
        for (i, m) in shapes.meshes.iter().enumerate() {
            let slot = (emits(m.material) && !m.is_empty()).then(|| {
                e.list.push(Emitter::Area(AreaLight::mesh(
                    i as u32,
                    m,
                    m.material,
                    textured(m.material),
                )));
                (e.list.len() - 1) as u32
            });
            e.mesh_emitter.push(slot);
        }
        for (i, s) in shapes.analytic.iter().enumerate() {
            let slot = (emits(s.material) && AreaLight::can_sample(&s.shape)).then(|| {
                e.list.push(Emitter::Area(AreaLight::shape(
                    i as u32,
                    s.material,
                    textured(s.material),
                )));
                (e.list.len() - 1) as u32
            });
            e.shape_emitter.push(slot);
        }
        if environment != Vec3::ZERO {
            e.environment = Some(e.list.len() as u32);
            e.list
                .push(Emitter::Environment(ConstantEnvironment::new(environment)));
        }
        e.by_power = power_choice(&e.list, shapes, materials);
        e.sphere = scene_sphere(shapes);
        e
    }

    /// Picks emitters uniformly from now on, as Mitsuba does (to compare with the choice by
    /// power).
    pub fn pick_uniformly(&mut self) {
        self.by_power = None;
    }

    /// The probability with which `sample` picks emitter `index`.
    #[inline]
    pub fn choice_pmf(&self, index: usize) -> f32 {
        match &self.by_power {
            None => 1.0 / self.list.len() as f32,
            Some(d) => d.pmf(index),
        }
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
            PrimitiveId::Shape(i) => self.shape_emitter.get(i as usize).copied().flatten(),
            // shape groups hold no emitters (as in Mitsuba: `shapes::instance`)
            PrimitiveId::Instanced { .. } => None,
        }
    }

    /// Samples light arriving at `p` from one emitter chosen with `u_choice`, with `u` for the
    /// point on it. `materials` give the radiance and sidedness of emissive shapes.
    ///
    /// Always inlined (with `Emitter::sample`), so that the sample stays in registers rather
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
        // the rest of the choice number is still uniform: it picks the triangle of a mesh
        let (index, choice, u_rest) = match &self.by_power {
            None => {
                let scaled = u_choice * n as f32;
                let index = (scaled as usize).min(n - 1);
                (
                    index,
                    1.0 / n as f32,
                    (scaled - index as f32).clamp(0.0, 1.0),
                )
            }
            Some(d) => d.sample(u_choice),
        };
        self.list[index].sample(choice, shapes, materials, p, u_rest, u)
    }

    /// The emitter that `u_choice` picks, as [`Emitters::sample`] picks it: its index, the
    /// probability of the choice, and the rest of the number, still uniform.
    #[inline]
    fn pick(&self, u_choice: f32) -> Option<(usize, f32, f32)> {
        let n = self.list.len();
        if n == 0 {
            return None;
        }
        Some(match &self.by_power {
            None => {
                let scaled = u_choice * n as f32;
                let index = (scaled as usize).min(n - 1);
                (
                    index,
                    1.0 / n as f32,
                    (scaled - index as f32).clamp(0.0, 1.0),
                )
            }
            Some(d) => d.sample(u_choice),
        })
    }

    /// A ray leaving one emitter chosen with `u_choice` (by power, as for next event
    /// estimation), its weight divided by the probability of the choice: where a particle
    /// tracer's path starts (Mitsuba's `Scene::sample_emitter_ray`, which picks uniformly).
    pub fn sample_emission(
        &self,
        shapes: &Shapes,
        materials: &[Material],
        u_choice: f32,
        u_pos: (f32, f32),
        u_dir: (f32, f32),
    ) -> Option<EmissionSample> {
        let (index, choice, u_rest) = self.pick(u_choice)?;
        let mut s = self.list[index].sample_emission(
            shapes,
            materials,
            self.sphere,
            u_rest,
            u_pos,
            u_dir,
        )?;
        s.weight /= choice;
        Some(s)
    }

    /// What the camera may see of one emitter chosen with `u_choice`: a point of an area
    /// light by area, or a direction towards a light at infinity drawn as next event
    /// estimation draws it (`u_rest` and `u`); the weights divided by the probability of the
    /// choice. `None` for a delta light, which no camera sees. The particle tracer's direct
    /// view of the emitters (Mitsuba 3.9.1 src/integrators/ptracer.cpp,
    /// `sample_visible_emitters`).
    pub fn sample_visible(
        &self,
        shapes: &Shapes,
        materials: &[Material],
        u_choice: f32,
        u: (f32, f32),
    ) -> Option<VisibleEmitter> {
        let (index, choice, u_rest) = self.pick(u_choice)?;
        let e = &self.list[index];
        match e {
            Emitter::Area(l) => {
                let mut p = l.sample_point(shapes, materials, u_rest, u)?;
                p.inv_pdf /= choice;
                Some(VisibleEmitter::Point(p))
            }
            Emitter::Environment(_) | Emitter::EnvironmentMap(_) => {
                let s = e.sample(choice, shapes, materials, self.sphere.0, u_rest, u)?;
                (s.pdf > 0.0).then(|| VisibleEmitter::Direction {
                    dir: s.wi,
                    weight: s.radiance / s.pdf,
                })
            }
            Emitter::Point(_) | Emitter::Spot(_) | Emitter::Directional(_) => None,
            Emitter::Projector(_) => None,
        }
    }

    /// The solid-angle density with which `sample` at `p` picks the point `hit` (found along
    /// the unit direction `wi`), the choice of its emitter included.
    pub fn pdf(&self, shapes: &Shapes, p: Vec3, wi: Vec3, hit: &SurfaceHit) -> f32 {
        let Some(index) = self.of_primitive(hit.prim) else {
            return 0.0;
        };
        let choice = self.choice_pmf(index as usize);
        match &self.list[index as usize] {
            Emitter::Area(l) => l.pdf(choice, shapes, p, wi, hit),
            Emitter::Point(_) | Emitter::Environment(_) => 0.0,
            Emitter::Directional(_) | Emitter::Spot(_) | Emitter::Projector(_) => 0.0,
            Emitter::EnvironmentMap(_) => 0.0,
        }
    }

    /// Makes every emissive mesh sample its triangles (and rectangles) by area only, as
    /// Mitsuba does (for measuring what sampling them by solid angle saves).
    pub fn sample_triangles_by_area(&mut self) {
        for sampler in self.mesh_samplers_mut() {
            sampler.by_solid_angle = false;
        }
    }

    /// The sampling tables of the untextured emissive meshes (textured ones are sampled by
    /// area): for measuring how they sample (see `MeshSampler`'s fields).
    pub fn mesh_samplers_mut(&mut self) -> impl Iterator<Item = &mut MeshSampler> {
        self.list.iter_mut().filter_map(|e| match e {
            Emitter::Area(AreaLight {
                source: AreaSource::Mesh { sampler, .. },
                ..
            }) => Some(sampler),
            _ => None,
        })
    }

    /// The density of the environment's direction sampling, the choice included (0 without).
    #[inline]
    pub fn environment_pdf(&self) -> f32 {
        match self.environment {
            Some(i) => ConstantEnvironment::PDF * self.choice_pmf(i as usize),
            None => 0.0,
        }
    }
}

/// The choice of one of `list` for next event estimation, or `None` for a uniform choice
/// (one emitter, bit for bit as before; no power anywhere; or every emitter the same weight).
///
/// The lights at infinity (directional, environment) get one share each, and the bounded
/// lights one share together, which they split in proportion to their power (the mean over
/// the RGB channels): pbrt-v4's `BVHLightSampler` (src/pbrt/lightsamplers.h, `PMF`: an
/// infinite light's probability is 1 / (infinite lights + 1)). An infinite light's power
/// depends on the scene's extent rather than on how much of it the light reaches, and
/// picking by it starved a spot next to a directional light (`features/spot_directional`:
/// relative MSE 0.029 against 0.0077 picking uniformly at 64 spp).
fn power_choice(
    list: &[Emitter],
    shapes: &Shapes,
    materials: &[Material],
) -> Option<DiscreteDistribution> {
    if list.len() < 2 {
        return None;
    }
    let radius = scene_radius(shapes);
    let power = |e: &Emitter| {
        let w = e.power(shapes, materials, radius).as_dvec3().element_sum() / 3.0;
        if w.is_finite() {
            w.max(0.0)
        } else {
            0.0
        }
    };
    let infinite = list.iter().filter(|e| e.is_infinite()).count();
    let bounded: f64 = list.iter().filter(|e| !e.is_infinite()).map(power).sum();
    if bounded <= 0.0 {
        return None;
    }
    let share = 1.0 / (infinite + 1) as f64;
    let weights: Vec<f64> = list
        .iter()
        .map(|e| {
            if e.is_infinite() {
                share
            } else {
                share * power(e) / bounded
            }
        })
        .collect();
    if weights.iter().all(|&w| w == weights[0]) {
        return None;
    }
    DiscreteDistribution::new(&weights)
}

/// The radius of a sphere around the scene's shapes (Mitsuba's bounding sphere of the
/// scene's box, for the power of distant lights): the meshes' boxes, the spheres' and the
/// disks' (by the radius of a round disk of the same area: an estimate), 1 if empty.
fn scene_radius(shapes: &Shapes) -> f32 {
    scene_sphere(shapes).1
}

/// The centre and radius of the sphere of [`scene_radius`] (centred on the origin if empty).
fn scene_sphere(shapes: &Shapes) -> (Vec3, f32) {
    use crate::geometry::Aabb;
    use crate::shapes::Shape;
    let mut b = Aabb::EMPTY;
    for m in &shapes.meshes {
        if !m.is_empty() {
            b = b.union(m.bounds());
        }
    }
    for s in &shapes.analytic {
        let (c, r) = match &s.shape {
            Shape::Sphere(s) => (s.center, s.radius),
            Shape::Disk(d) => (d.center, (d.area() / std::f32::consts::PI).sqrt()),
            Shape::Cylinder(c) => {
                b = b.union(c.bounds());
                continue;
            }
            Shape::Plane(_) => continue,
        };
        b = b.grow(c - Vec3::splat(r)).grow(c + Vec3::splat(r));
    }
    for i in &shapes.instances {
        b = b.union(i.world_bounds(&shapes.groups[i.group as usize].bounds));
    }
    if b.is_empty() {
        return (Vec3::ZERO, 1.0);
    }
    let r = 0.5 * (b.max - b.min).length();
    let c = 0.5 * (b.max + b.min);
    if r > 0.0 && r.is_finite() {
        (c, r)
    } else {
        (if c.is_finite() { c } else { Vec3::ZERO }, 1.0)
    }
}

/// The mean of a texture over [0, 1]^2 (on a 64 x 64 grid of texel centres), for the power
/// of the lights that project one.
pub(crate) fn texture_mean(t: &Texture) -> Vec3 {
    const N: u32 = 64;
    let mut sum = glam::DVec3::ZERO;
    for j in 0..N {
        for i in 0..N {
            let uv = glam::Vec2::new((i as f32 + 0.5) / N as f32, (j as f32 + 0.5) / N as f32);
            sum += t.eval(&TexturePoint::uv(uv)).as_dvec3();
        }
    }
    (sum / (N * N) as f64).as_vec3()
}
