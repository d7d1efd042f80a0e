//! Integrators: the colour a ray brings back (the lecture's COMPUTECOLOR).
//!
//! [`Integrator`] is the render setting that names one and its parameters (built from either
//! scene format by [`Integrator::from_params`]); [`whitted`] is the lecture's recursive ray
//! tracer, [`path`] the path tracer (also the `direct` integrator, cut at two segments),
//! [`ptracer`] the particle tracer, which starts paths on the emitters and splats their light
//! onto the film through the camera. They read the scene through the same interfaces: `Scene::intersect` and `occluded`, the
//! `Bsdf`'s `eval`, `pdf` and `sample` in the shading frame, and the `Emitter`s' `sample`.
//! [`aov`] is Mitsuba's `aov` integrator: first-hit quantities as named channels, beside the
//! images of nested integrators.

pub mod aov;
pub(crate) mod mis;
pub mod path;
pub mod ptracer;
pub mod whitted;

pub use aov::AovIntegrator;
pub use path::PathIntegrator;
pub use ptracer::ParticleSettings;
pub use whitted::WhittedIntegrator;

use crate::params::{Params, SceneError};
use glam::Vec3;

/// How many rays of each kind a render traced.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct RayCounts {
    /// Camera rays (for the particle tracer: the rays leaving the emitters).
    pub camera: u64,
    /// Reflected and refracted rays.
    pub secondary: u64,
    pub shadow: u64,
    /// Samples dropped because they were NaN or infinite.
    pub dropped: u64,
    /// Camera rays of the Whitted integrator whose tree of rays reached its budget
    /// ([`whitted::RAY_BUDGET`]) and was cut.
    pub budget_cut: u64,
}

impl RayCounts {
    pub fn total(&self) -> u64 {
        self.camera + self.secondary + self.shadow
    }

    pub fn add(&mut self, o: &RayCounts) {
        self.camera += o.camera;
        self.secondary += o.secondary;
        self.shadow += o.shadow;
        self.dropped += o.dropped;
        self.budget_cut += o.budget_cut;
    }
}

/// Settings of the path tracer (Mitsuba's `path` plugin).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct PathSettings {
    /// Maximum number of path segments, the camera ray included; -1 = unlimited (Mitsuba's
    /// `max_depth`: 1 = directly visible emitters only, 2 = direct lighting).
    pub max_depth: i32,
    /// Russian roulette starts at this depth.
    pub rr_depth: u32,
    /// Directly visible emitters (and the environment) are black.
    pub hide_emitters: bool,
}

impl Default for PathSettings {
    fn default() -> Self {
        PathSettings {
            max_depth: -1,
            rr_depth: 5,
            hide_emitters: false,
        }
    }
}

/// The integrator a scene asks for.
#[derive(Clone, Debug, PartialEq)]
pub enum Integrator {
    /// Recursive ray tracing of the lecture.
    Whitted(WhittedIntegrator),
    /// Unidirectional path tracing with next event estimation and MIS.
    Path(PathSettings),
    /// Direct lighting only: the path tracer with two segments.
    Direct { hide_emitters: bool },
    /// First-hit AOVs as named channels, and nested integrators' images (Mitsuba's `aov`).
    Aov(Box<AovIntegrator>),
    /// Particle tracing: paths from the emitters, connected to the camera at every vertex.
    ParticleTracer(ParticleSettings),
}

/// A whole number of `p` in [min, max], `default` if not given.
pub(crate) fn integer_in(
    p: &mut Params,
    name: &str,
    default: i64,
    min: i64,
    max: i64,
) -> Result<i64, SceneError> {
    let loc = p.loc_of(&[name]);
    let v = p.integer(&[name])?.unwrap_or(default);
    if v < min || v > max {
        return Err(p.error(
            &loc.expect("a default lies in the range"),
            format!("{name} must lie between {min} and {max}, not {v}"),
        ));
    }
    Ok(v)
}

impl Integrator {
    /// The names of the kinds, as both scene formats write them.
    pub const KINDS: &'static [&'static str] = &["whitted", "path", "direct", "aov", "ptracer"];

    /// The integrator of the kind `p` names, built from its parameters: `whitted`
    /// (`max_depth` 8, `ambient` 0), `path` (Mitsuba's: `max_depth` -1 = unlimited,
    /// `rr_depth` 5, `hide_emitters`), `direct` (Mitsuba's, with one emitter and one BSDF
    /// sample: `emitter_samples`, `bsdf_samples`, `shading_samples` may only be 1;
    /// `hide_emitters`), `aov` (Mitsuba's `aovs` string; nested integrators come from the
    /// Mitsuba reader, which builds them itself with [`AovIntegrator::from_params`]), `ptracer` (Mitsuba's: `max_depth`, `rr_depth`,
    /// `hide_emitters`, `samples_per_pass`: [`ParticleSettings::from_params`]).
    pub fn from_params(p: &mut Params) -> Result<Self, SceneError> {
        Ok(match p.kind.as_str() {
            "whitted" => Integrator::Whitted(WhittedIntegrator {
                max_depth: integer_in(p, "max_depth", 8, 0, whitted::MAX_DEPTH as i64)? as u32,
                ambient: p.color_or(&["ambient"], Vec3::ZERO)?,
            }),
            "path" => Integrator::Path(PathSettings {
                max_depth: integer_in(p, "max_depth", -1, -1, i32::MAX as i64)? as i32,
                rr_depth: integer_in(p, "rr_depth", 5, 0, u32::MAX as i64)? as u32,
                hide_emitters: p.boolean_or(&["hide_emitters"], false)?,
            }),
            "direct" => {
                for name in ["emitter_samples", "bsdf_samples", "shading_samples"] {
                    let loc = p.loc_of(&[name]);
                    if let Some(n) = p.integer(&[name])? {
                        if n != 1 {
                            return Err(p.error(&loc.expect("given"), format!("{name} = {n} is not supported: Snell's direct integrator takes one emitter and one BSDF sample")));
                        }
                    }
                }
                Integrator::Direct {
                    hide_emitters: p.boolean_or(&["hide_emitters"], false)?,
                }
            }
            "aov" => Integrator::Aov(Box::new(AovIntegrator::from_params(p, Vec::new())?)),
            "ptracer" => Integrator::ParticleTracer(ParticleSettings::from_params(p)?),
            _ => return Err(p.unknown_kind(Self::KINDS)),
        })
    }

    /// The integrator called `name` with its default settings (`--integrator`), and
    /// `max_depth` if given (`--max-depth`).
    pub fn by_name(name: &str, max_depth: Option<i32>) -> Option<Self> {
        match name {
            "whitted" => {
                let mut w = WhittedIntegrator::default();
                if let Some(d) = max_depth {
                    w.max_depth = d.max(0) as u32;
                }
                Some(Integrator::Whitted(w))
            }
            "path" => Some(Integrator::Path(PathSettings {
                max_depth: max_depth.unwrap_or(-1),
                ..PathSettings::default()
            })),
            "direct" => Some(Integrator::Direct {
                hide_emitters: false,
            }),
            "ptracer" => Some(Integrator::ParticleTracer(ParticleSettings {
                max_depth: max_depth.unwrap_or(-1),
                ..ParticleSettings::default()
            })),
            _ => None,
        }
    }

    /// The names `by_name` knows.
    pub const NAMES: &'static str = "whitted, path, direct, ptracer";

    /// Replaces the maximum depth (`--max-depth`), keeping the other settings.
    pub fn with_max_depth(self, depth: i32) -> Self {
        match self {
            Integrator::Whitted(mut w) => {
                w.max_depth = depth.max(0) as u32;
                Integrator::Whitted(w)
            }
            Integrator::Path(mut p) => {
                p.max_depth = depth;
                Integrator::Path(p)
            }
            Integrator::Aov(mut a) => {
                for n in &mut a.nested {
                    n.integrator = n.integrator.clone().with_max_depth(depth);
                }
                Integrator::Aov(a)
            }
            Integrator::ParticleTracer(mut p) => {
                p.max_depth = depth;
                Integrator::ParticleTracer(p)
            }
            direct => direct,
        }
    }

    /// What is wrong with settings given on the command line (which the scene formats
    /// check as they read them).
    pub fn check(&self) -> Result<(), String> {
        match self {
            Integrator::Whitted(w) if w.max_depth > whitted::MAX_DEPTH => Err(format!(
                "the Whitted integrator's max_depth must lie between 0 and {}, not {}",
                whitted::MAX_DEPTH,
                w.max_depth
            )),
            _ => Ok(()),
        }
    }

    /// Whether directly visible emitters (and the environment) are black.
    pub fn hides_emitters(&self) -> bool {
        match self {
            Integrator::Path(p) => p.hide_emitters,
            Integrator::Direct { hide_emitters } => *hide_emitters,
            Integrator::ParticleTracer(p) => p.hide_emitters,
            Integrator::Whitted(_) | Integrator::Aov(_) => false,
        }
    }

    pub fn name(&self) -> &'static str {
        match self {
            Integrator::Whitted(_) => "whitted",
            Integrator::Path(_) => "path",
            Integrator::Direct { .. } => "direct",
            Integrator::Aov(_) => "aov",
            Integrator::ParticleTracer(_) => "ptracer",
        }
    }
}

impl Default for Integrator {
    fn default() -> Self {
        Integrator::Whitted(WhittedIntegrator::default())
    }
}
