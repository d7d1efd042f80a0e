//! Lights: every source of light in a scene, as the integrators sample it.
//!
//! | kind | file | what it is |
//! | --- | --- | --- |
//! | point | [`point`] | the lecture's point light: a delta light, reached by shadow rays only |
//! | area | [`area`] | an emissive shape or mesh, sampled by area or by solid angle (the shape's choice) |
//! | environment | [`environment`] | the constant radiance of rays that leave the scene |
//! | envmap | [`envmap`] | an equirectangular image of the radiance of rays that leave the scene |
//!
//! [`Emitter`] declares what every light answers, once: a sampled direction towards it with
//! the radiance arriving from there ([`EmitterSample`]), and the density with which that
//! sampling would have chosen a direction found otherwise (by BSDF sampling, for multiple
//! importance sampling). [`Emitters`] is a scene's list of them.
//!
//! Next event estimation picks one emitter uniformly (as Mitsuba does when no sampling weights
//! are given) and a point or direction on it.
//!
//! A new kind of light is one new file and one line in [`Emitter`] (and in each `match` of
//! its delegating `impl`).

pub mod area;
pub mod environment;
pub mod envmap;
pub mod point;

pub use area::{AreaLight, AreaSource};
pub use environment::ConstantEnvironment;
pub use envmap::EnvironmentMap;
pub use point::PointLight;

use crate::materials::Material;
use crate::params::{Params, SceneError};
use crate::shapes::{PrimitiveId, Shapes, SurfaceHit};
use crate::textures::TextureCache;
use glam::Vec3;

/// One light source.
#[derive(Clone, Debug, PartialEq)]
pub enum Emitter {
    Point(PointLight),
    Area(AreaLight),
    Environment(ConstantEnvironment),
    EnvironmentMap(EnvironmentMap),
}

/// The names of the light kinds, as both scene formats write them.
pub const KINDS: &[&str] = &["point", "constant", "area", "envmap"];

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

impl Emitter {
    /// Light arriving at `p` from this emitter, chosen with probability `choice`; `u_rest`
    /// picks a mesh's triangle, `u` the point. `shapes` and `materials` give area lights their
    /// geometry, radiance and sidedness.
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
            Emitter::EnvironmentMap(l) => l.sample(choice, u),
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
            Emitter::EnvironmentMap(_) => false,
        }
    }

    /// The radiance of a constant environment (zero for the other kinds).
    pub fn environment_radiance(&self) -> Vec3 {
        match self {
            Emitter::Environment(e) => e.radiance,
            Emitter::Point(_) | Emitter::Area(_) => Vec3::ZERO,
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
        for (i, m) in shapes.meshes.iter().enumerate() {
            let slot = (emits(m.material) && !m.is_empty()).then(|| {
                e.list
                    .push(Emitter::Area(AreaLight::mesh(i as u32, m, m.material)));
                (e.list.len() - 1) as u32
            });
            e.mesh_emitter.push(slot);
        }
        for (i, s) in shapes.analytic.iter().enumerate() {
            let slot = (emits(s.material) && AreaLight::can_sample(&s.shape)).then(|| {
                e.list
                    .push(Emitter::Area(AreaLight::shape(i as u32, s.material)));
                (e.list.len() - 1) as u32
            });
            e.shape_emitter.push(slot);
        }
        if environment != Vec3::ZERO {
            e.environment = Some(e.list.len() as u32);
            e.list
                .push(Emitter::Environment(ConstantEnvironment::new(environment)));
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
            PrimitiveId::Shape(i) => self.shape_emitter.get(i as usize).copied().flatten(),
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
        let scaled = u_choice * n as f32;
        let index = (scaled as usize).min(n - 1);
        // the rest of the choice number is still uniform: it picks the triangle of a mesh
        let u_rest = (scaled - index as f32).clamp(0.0, 1.0);
        self.list[index].sample(1.0 / n as f32, shapes, materials, p, u_rest, u)
    }

    /// The solid-angle density with which `sample` at `p` picks the point `hit` (found along
    /// the unit direction `wi`), the choice of its emitter included.
    pub fn pdf(&self, shapes: &Shapes, p: Vec3, wi: Vec3, hit: &SurfaceHit) -> f32 {
        let Some(index) = self.of_primitive(hit.prim) else {
            return 0.0;
        };
        let choice = 1.0 / self.list.len() as f32;
        match &self.list[index as usize] {
            Emitter::Area(l) => l.pdf(choice, shapes, p, wi, hit),
            Emitter::Point(_) | Emitter::Environment(_) => 0.0,
            Emitter::EnvironmentMap(_) => 0.0,
        }
    }

    /// The density of the environment's direction sampling, the choice included (0 without).
    #[inline]
    pub fn environment_pdf(&self) -> f32 {
        match self.environment {
            Some(_) => ConstantEnvironment::PDF / self.list.len() as f32,
            None => 0.0,
        }
    }
}
