//! The particle tracer (Mitsuba's `ptracer`, Mitsuba 3.9.1 src/integrators/ptracer.cpp):
//! paths start on the emitters and every vertex is connected to the camera, splatting its
//! light onto the film where it lands.
//!
//! One particle, as Mitsuba traces it:
//! 1. the direct view of the emitters (unless `hide_emitters` or `max_depth` 0): a point of
//!    one area light, sampled by area, is connected to the camera, or a direction towards an
//!    environment, drawn as next event estimation draws it from the camera; delta lights
//!    (point, spot, directional) are never seen;
//! 2. a ray leaves one emitter (chosen by power, as next event estimation chooses; Mitsuba
//!    chooses uniformly: the same expectation), and at each surface it reaches (up to
//!    `max_depth` - 1 of them: a vertex k segments from the light makes a path of k + 1
//!    segments with the camera) the vertex is connected to the camera through the BSDF, and
//!    the BSDF is sampled to go on, with Russian roulette after `rr_depth` segments.
//!
//! A connection needs a BSDF with a non-delta part: light that reaches the camera only
//! through delta BSDFs (a caustic seen in a mirror, anything behind smooth glass) is missing
//! from the image, as in Mitsuba's. Through a delta BSDF a path goes on (it can light a
//! diffuse surface: caustics on a floor come out well).
//!
//! Light tracing carries importance back along the light's path, so the BSDF is the adjoint
//! one (E. Veach, "Robust Monte Carlo Methods for Light Transport Simulation", PhD thesis,
//! 1997, chapter 5; pbrt-v4's `TransportMode::Importance`): refraction does not scale by
//! (η_1/η_2)^2 (the sample's weight divided by its `radiance_scale`), a connection evaluates
//! the BSDF for light from the particle's side towards the camera (for a transmitting BSDF
//! seen from the other side, the BSDF of that side), and shading normals get Veach's
//! correction |ω_o·n_s| |ω_i·n_g| / (|ω_i·n_s| |ω_o·n_g|) (thesis section 5.3, p. 155, as
//! Mitsuba applies it), after rejecting directions on different sides of the two normals.
//!
//! The lights at infinity send their particles from a disk as large as the scene's bounding
//! sphere, outside it (`Emitter::sample_emission`). On `features/envmap.xml` Mitsuba 3.9.1's
//! own ptracer comes out 7% above its path tracer where the camera sees diffuse surfaces;
//! Snell's agrees with the path tracer there (tests/ptracer.rs).
//!
//! The film ([`crate::film::FilmSums`], its `Total` sums): Mitsuba traces width x height x spp particles
//! for the whole image and scales each splat by 1/spp; the camera's weight is normalised
//! over the whole film, so a crop window receives its share.

use super::RayCounts;
use crate::camera::Camera;
use crate::geometry::{spawn_ray, spawn_ray_to, Ray};
use crate::lights::VisibleEmitter;
use crate::materials::composite::Terminator;
use crate::params::{Params, SceneError};
use crate::sampling::SampleRng;
use crate::scene::Scene;
use glam::Vec3;

/// Settings of the particle tracer (Mitsuba's `ptracer`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ParticleSettings {
    /// Maximum number of path segments, the one to the camera included; -1 = unlimited
    /// (1 = the emitters only, 2 = direct lighting).
    pub max_depth: i32,
    /// Russian roulette starts after this many segments (Mitsuba: must be > 0).
    pub rr_depth: u32,
    /// The direct view of the emitters is black.
    pub hide_emitters: bool,
    /// Mitsuba's passes of this many samples per pixel: the spp must be a multiple of it, as
    /// Mitsuba requires; the image is the same either way (the particles are split into
    /// chunks of their own).
    pub samples_per_pass: Option<u32>,
}

impl Default for ParticleSettings {
    fn default() -> Self {
        ParticleSettings {
            max_depth: -1,
            rr_depth: 5,
            hide_emitters: false,
            samples_per_pass: None,
        }
    }
}

impl ParticleSettings {
    /// `max_depth` (-1 or more, default -1), `rr_depth` (at least 1, default 5),
    /// `hide_emitters`, `samples_per_pass` (at least 1), as Mitsuba 3.9.1's
    /// `AdjointIntegrator` checks them.
    pub fn from_params(p: &mut Params) -> Result<Self, SceneError> {
        let max_depth = super::integer_in(p, "max_depth", -1, -1, i32::MAX as i64)? as i32;
        let rr_depth = super::integer_in(p, "rr_depth", 5, 1, u32::MAX as i64)? as u32;
        let hide_emitters = p.boolean_or(&["hide_emitters"], false)?;
        let samples_per_pass = match p.integer(&["samples_per_pass"])? {
            None => None,
            Some(_) => {
                Some(super::integer_in(p, "samples_per_pass", 1, 1, u32::MAX as i64)? as u32)
            }
        };
        Ok(ParticleSettings {
            max_depth,
            rr_depth,
            hide_emitters,
            samples_per_pass,
        })
    }

    /// Why the particle tracer cannot render `scene` with this camera and `spp`, if it
    /// cannot: an orthographic camera, an emitter it cannot start paths from (a projector:
    /// [`crate::lights::Emitter::particle_support`]), or an spp that is not a multiple of
    /// `samples_per_pass`.
    pub fn check(&self, scene: &Scene, camera: &Camera, spp: u32) -> Result<(), String> {
        if matches!(camera, Camera::Orthographic(_)) {
            return Err("the particle tracer (ptracer) needs a perspective or thinlens sensor, not an orthographic one".into());
        }
        for e in &scene.emitters.list {
            if let Err(what) = e.particle_support() {
                return Err(format!("the particle tracer (ptracer) cannot start paths on {what} (it supports area, point, spot, directional, constant and envmap emitters)"));
            }
        }
        if let Some(n) = self.samples_per_pass {
            if !spp.is_multiple_of(n) {
                return Err(format!(
                    "the sample count ({spp}) must be a multiple of samples_per_pass ({n}), as Mitsuba requires"
                ));
            }
        }
        Ok(())
    }
}

/// The particle tracer for one render.
#[derive(Clone, Copy, Debug)]
pub struct ParticleTracer<'a> {
    pub settings: ParticleSettings,
    pub scene: &'a Scene,
    pub camera: &'a Camera,
    /// What every splat is multiplied by: 1 / spp.
    pub scale: f32,
}

/// Uniform numbers in [0, 1)^2.
#[inline]
fn next_2d(rng: &mut SampleRng) -> (f32, f32) {
    let a = rng.next_f32();
    (a, rng.next_f32())
}

impl ParticleTracer<'_> {
    fn max_depth(&self) -> u32 {
        u32::try_from(self.settings.max_depth).unwrap_or(u32::MAX)
    }

    /// Traces one particle with the numbers of `rng`, calling `splat` with the film position
    /// and the value of every connection to the camera that nothing blocks.
    pub fn trace(
        &self,
        rng: &mut SampleRng,
        counts: &mut RayCounts,
        splat: &mut impl FnMut((f32, f32), Vec3),
    ) {
        let scene = self.scene;
        let max_depth = self.max_depth();
        if max_depth == 0 {
            return;
        }
        if !self.settings.hide_emitters {
            self.view_emitters(rng, counts, splat);
        }
        let u_choice = rng.next_f32();
        let (u_pos, u_dir) = (next_2d(rng), next_2d(rng));
        let Some(e) =
            scene
                .emitters
                .sample_emission(&scene.shapes, &scene.materials, u_choice, u_pos, u_dir)
        else {
            return;
        };
        let mut throughput = e.weight;
        if throughput == Vec3::ZERO || !throughput.is_finite() {
            return;
        }
        let mut ray = if e.normal == Vec3::ZERO {
            Ray::new(e.point, e.dir)
        } else {
            spawn_ray(e.point, e.normal, e.dir, 0)
        };
        counts.camera += 1;
        // the segments traced so far, this ray's included
        let mut depth = 1u32;
        while depth < max_depth {
            let Some(hit) = scene.intersect(&ray) else {
                return;
            };
            let material = &scene.materials[hit.material as usize];
            let front = hit.front_facing(ray.dir);
            if !material.scatters_on(front) {
                return;
            }
            // towards where the light came from
            let wo = -ray.dir.normalize();
            let n_geo = hit.normals_on_side(front).1;
            let made;
            let (bsdf, frame, terminator) = match material.surface {
                None => (&material.bsdf, hit.shading_frame(front), Terminator::NONE),
                Some(_) => {
                    let (b, f, t) = material.at(&hit, &scene.shapes, front, wo);
                    made = b;
                    (&made, f, t)
                }
            };
            // light arrives from `wo`: the shadowing of a bump map, as the path tracer
            // applies it to the light it gathers
            throughput *= terminator.factor(frame.n, wo);
            // a direction on different sides of the shading and the geometric normal
            if (wo.dot(n_geo) > 0.0) != (wo.dot(frame.n) > 0.0) {
                return;
            }
            let u_lens = next_2d(rng);
            if !bsdf.is_delta() {
                if let Some(s) = self.camera.sample_direction(hit.point, u_lens) {
                    let to_camera = (s.point - hit.point).normalize();
                    let (cos_g, cos_s) = (to_camera.dot(n_geo), to_camera.dot(frame.n));
                    let same_side = cos_g > 0.0;
                    let f = if (cos_g > 0.0) != (cos_s > 0.0) || cos_g == 0.0 {
                        Vec3::ZERO
                    } else if same_side {
                        bsdf.eval(&frame, to_camera, wo, front)
                    } else if bsdf.transmits() {
                        // seen through the surface: the BSDF as the camera's side has it
                        match material.surface {
                            None => material.bsdf.eval(
                                &hit.shading_frame(!front),
                                to_camera,
                                wo,
                                !front,
                            ),
                            Some(_) => {
                                let (b, f, _) = material.at(&hit, &scene.shapes, !front, to_camera);
                                b.eval(&f, to_camera, wo, !front)
                            }
                        }
                    } else {
                        Vec3::ZERO
                    };
                    if f != Vec3::ZERO {
                        // f |ω_o·n_s| times Veach's correction |ω_i·n_s| |ω_o·n_g| /
                        // (|ω_o·n_s| |ω_i·n_g|), ω_i = wo the light's side, ω_o the camera's
                        let cos = wo.dot(frame.n).abs() * cos_g.abs() / wo.dot(n_geo).abs();
                        let value = throughput * f * (cos * s.weight * self.scale);
                        let shadow = spawn_ray_to(hit.point, hit.geo_normal, s.point);
                        counts.shadow += 1;
                        if value.is_finite() && !scene.occluded(&shadow) {
                            splat(s.film, value);
                        } else if !value.is_finite() {
                            counts.dropped += 1;
                        }
                    }
                }
            }
            // the BSDF sampled for the light's next direction
            let u = next_2d(rng);
            let u_lobe = rng.next_f32();
            let Some(bs) = bsdf.sample(&frame, wo, front, u, u_lobe) else {
                return;
            };
            let (wi_g, wi_s) = (bs.wi.dot(n_geo), bs.wi.dot(frame.n));
            if (wi_g > 0.0) != (wi_s > 0.0) || wi_s == 0.0 {
                return;
            }
            // adjoint: no radiance scaling across an interface; Veach's correction
            let correction = (wo.dot(frame.n) * wi_g / (wi_s * wo.dot(n_geo))).abs();
            throughput *= bs.weight * (correction / bs.radiance_scale);
            if throughput == Vec3::ZERO || !throughput.is_finite() {
                return;
            }
            ray = spawn_ray(hit.point, hit.geo_normal, bs.wi, 0);
            counts.secondary += 1;
            depth += 1;
            if depth > self.settings.rr_depth {
                // Russian roulette on the energy carried (Mitsuba: min(max(throughput)
                // eta^2, 0.95))
                let q = throughput.max_element().min(0.95);
                if rng.next_f32() >= q {
                    return;
                }
                throughput /= q;
            }
        }
    }

    /// The direct view of the emitters (Mitsuba's `sample_visible_emitters`): a point of one
    /// area light, by area, connected to the camera, its light L |cos θ| / pdf_area times the
    /// camera's weight, from the emitting side only (either for a two-sided emission); or a
    /// direction towards a light at infinity, L / pdf_direction times the camera's weight
    /// per solid angle, if nothing lies that way.
    fn view_emitters(
        &self,
        rng: &mut SampleRng,
        counts: &mut RayCounts,
        splat: &mut impl FnMut((f32, f32), Vec3),
    ) {
        let scene = self.scene;
        let u_choice = rng.next_f32();
        let (u_pos, u_lens) = (next_2d(rng), next_2d(rng));
        let Some(visible) =
            scene
                .emitters
                .sample_visible(&scene.shapes, &scene.materials, u_choice, u_pos)
        else {
            return;
        };
        let (film, value, shadow) = match visible {
            VisibleEmitter::Point(p) => {
                let Some(s) = self.camera.sample_direction(p.point, u_lens) else {
                    return;
                };
                let to_camera = (s.point - p.point).normalize();
                let cos = p.normal.dot(to_camera);
                if !(cos > 0.0 || (p.two_sided && cos < 0.0)) {
                    return;
                }
                let value = p.radiance * (cos.abs() * p.inv_pdf * s.weight * self.scale);
                (s.film, value, spawn_ray_to(p.point, p.normal, s.point))
            }
            VisibleEmitter::Direction { dir, weight } => {
                let Some(s) = self.camera.sample_infinite(dir, u_lens) else {
                    return;
                };
                (
                    s.film,
                    weight * (s.weight * self.scale),
                    Ray::new(s.point, dir),
                )
            }
        };
        if value == Vec3::ZERO {
            return;
        }
        if !value.is_finite() {
            counts.dropped += 1;
            return;
        }
        counts.shadow += 1;
        if !scene.occluded(&shadow) {
            splat(film, value);
        }
    }
}
