//! Recursive (Whitted) ray tracing: the COMPUTECOLOR of lecture 4.
//!
//! ```text
//! function COMPUTECOLOR(ray)
//!     hit the closest object; none: return the background
//!     color <- ambient + Σ_lights (unshadowed) direct light          (Phong, previous class)
//!     if material.hasSpecular():    color += k_r COMPUTECOLOR(reflected ray, depth + 1)
//!     if material.hasTransmission():
//!         if not total internal reflection: color += COMPUTECOLOR(refracted ray, depth + 1)
//!         else:                             color += COMPUTECOLOR(reflected ray, depth + 1)
//! ```
//!
//! The recursion stops at `max_depth`: a ray of depth `max_depth` is shaded but spawns no
//! further rays.
//!
//! Two guards keep a hostile scene from crashing or hanging it (issue #19), neither of which
//! a scene of the lecture reaches: `max_depth` is at most [`MAX_DEPTH`], and a recursion that
//! deep runs on threads with a stack to match ([`WhittedIntegrator::stack_bytes`]); and one
//! camera ray spawns at most [`RAY_BUDGET`] rays, because glass splits every ray in two and
//! so asks for 2^max_depth of them (a ray that would exceed the budget is not traced, and the
//! sample is counted in `RayCounts::budget_cut`).

use super::RayCounts;
use crate::geometry::{spawn_ray, spawn_ray_to, Ray, ShadingFrame};
use crate::materials::{Bsdf, Dielectric};
use crate::optics::{fresnel_dielectric, reflect, refract_at_interface, Refraction};
use crate::sampling::Sampler;
use crate::scene::Scene;
use crate::shapes::SurfaceHit;
use glam::Vec3;

/// The Whitted integrator's settings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WhittedIntegrator {
    /// The deepest recursion: camera rays have depth 0.
    pub max_depth: u32,
    /// Ambient radiance L_a: every non-specular surface adds R L_a (0 = physical).
    pub ambient: Vec3,
}

/// The deepest recursion a scene may ask for: a mirror of reflectance 0.99 has sent all but
/// 2e-44 of the light back after 10,000 bounces.
pub const MAX_DEPTH: u32 = 10_000;

/// The most rays one camera ray may spawn: 2^14, a full tree of refractions and reflections
/// 13 levels deep; the lecture's scenes (max_depth up to 8) spawn at most 2^9.
pub const RAY_BUDGET: u32 = 1 << 14;

/// The stack one level of the recursion takes, with room to spare: measured at about 1.4 KiB
/// (two facing mirrors overflow a 2 MiB thread stack at a depth between 1,000 and 2,000).
const STACK_PER_LEVEL: usize = 4 << 10;

/// The depth up to which the recursion fits in a thread's default stack of 2 MiB, with room.
const DEPTH_IN_DEFAULT_STACK: u32 = 256;

impl Default for WhittedIntegrator {
    fn default() -> Self {
        WhittedIntegrator {
            max_depth: 8,
            ambient: Vec3::ZERO,
        }
    }
}

impl WhittedIntegrator {
    /// The stack a render thread needs for this depth, if more than a thread's default.
    pub fn stack_bytes(&self) -> Option<usize> {
        (self.max_depth > DEPTH_IN_DEFAULT_STACK)
            .then(|| (1 << 20) + self.max_depth as usize * STACK_PER_LEVEL)
    }

    /// The radiance arriving along the camera ray `ray` (COMPUTECOLOR).
    ///
    /// `rng` supplies the points sampled on area lights (the lecture's scenes have none, and
    /// then the result does not depend on it).
    pub fn compute_color(
        &self,
        scene: &Scene,
        ray: &Ray,
        rng: &mut Sampler,
        counts: &mut RayCounts,
    ) -> Vec3 {
        let mut budget = RAY_BUDGET;
        let color = self.trace(scene, ray, rng, counts, &mut budget);
        if budget == 0 {
            counts.budget_cut += 1;
        }
        color
    }

    /// COMPUTECOLOR of `ray`, spawning at most `budget` more rays.
    fn trace(
        &self,
        scene: &Scene,
        ray: &Ray,
        rng: &mut Sampler,
        counts: &mut RayCounts,
        budget: &mut u32,
    ) -> Vec3 {
        let Some(hit) = scene.intersect(ray) else {
            if !scene.environment_maps.is_empty() {
                return scene.background + scene.environment_map_radiance(ray.dir);
            }
            return scene.background;
        };
        let material = &scene.materials[hit.material as usize];
        let wo = -ray.dir.normalize();
        let front = hit.front_facing(ray.dir);
        // the material's own BSDF where it is constant (not copied: a copy of the enum at
        // every hit cost mirror.toml 3%), else the one made at the hit (the shadowing of
        // bump and normal maps is the path tracer's)
        let made;
        let (bsdf, frame) = match material.surface {
            None => (&material.bsdf, hit.shading_frame(front)),
            Some(_) => {
                made = material.at(&hit, &scene.shapes, front, wo);
                (&made.0, made.1)
            }
        };
        // An area light emits from its front side only.
        let mut color = if front || material.emission_two_sided {
            material.emission_at(hit.uv)
        } else {
            Vec3::ZERO
        };
        // Opaque two-sided surfaces are shaded on the side the ray arrives from: the lecture does
        // not cull back faces. One-sided ones are black from behind. Transparent ones need the
        // true outside, see `transmit`.
        if !material.scatters_on(front) {
            return color;
        }
        let (n, n_geo) = (frame.n, hit.normals_on_side(front).1);
        if bsdf.has_glossy() {
            color += self.ambient * bsdf.diffuse_reflectance();
            color += self.direct_light(scene, bsdf, &hit, wo, &frame, n_geo, rng, counts);
        }
        if ray.depth >= self.max_depth {
            return color;
        }
        if let Some(k_r) = bsdf.mirror_reflectance(wo.dot(n)) {
            let wr = reflect(wo, n);
            let l_r = self.spawn(
                scene,
                spawn_ray(hit.point, n_geo, wr, ray.depth),
                rng,
                counts,
                budget,
            );
            color += k_r * l_r;
        }
        if let Some(transmission) = bsdf.transmission() {
            color += self.transmit(
                scene,
                &hit,
                transmission,
                wo,
                ray.depth,
                rng,
                counts,
                budget,
            );
        }
        color
    }

    /// Σ over point lights of f(ω_o, ω_i) (I / r^2) cos θ, for the lights a shadow ray reaches;
    /// and, beyond the lecture, one sampled point of each area light, f L cos θ / pdf. (The
    /// environment, constant or a map, is not sampled: the Whitted integrator sees it only
    /// along its rays.)
    // inlined into the recursion, as it was before the recursion took a budget: called, it
    // cost lecture.toml 2.7% more instructions a sample (cachegrind)
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    fn direct_light(
        &self,
        scene: &Scene,
        bsdf: &Bsdf,
        hit: &SurfaceHit,
        wo: Vec3,
        frame: &ShadingFrame,
        n_geo: Vec3,
        rng: &mut Sampler,
        counts: &mut RayCounts,
    ) -> Vec3 {
        let n = frame.n;
        let mut sum = Vec3::ZERO;
        for e in &scene.emitters.list {
            if e.is_delta() {
                // the lecture's point lights: no random numbers, the light I / r^2 itself
                let Some(s) = e.sample(
                    1.0,
                    &scene.shapes,
                    &scene.materials,
                    hit.point,
                    0.0,
                    (0.0, 0.0),
                ) else {
                    continue;
                };
                let cos_theta = n.dot(s.wi);
                // a light behind the surface (by either normal) does not light this side
                if cos_theta <= 0.0 || n_geo.dot(s.wi) <= 0.0 {
                    continue;
                }
                counts.shadow += 1;
                let shadow = match s.target {
                    Some(target) => spawn_ray_to(hit.point, n_geo, target),
                    // a light at infinity (a direction): the shadow ray is unbounded
                    None => spawn_ray(hit.point, n_geo, s.wi, 0),
                };
                if scene.occluded(&shadow) {
                    continue;
                }
                sum += bsdf.eval(frame, wo, s.wi, true) * s.radiance * cos_theta;
                continue;
            }
            if !e.is_area() {
                continue;
            }
            let (u_rest, u) = (rng.next_1d(), rng.next_2d());
            let Some(ls) = e.sample(1.0, &scene.shapes, &scene.materials, hit.point, u_rest, u)
            else {
                continue;
            };
            let cos_theta = n.dot(ls.wi);
            if cos_theta <= 0.0
                || n_geo.dot(ls.wi) <= 0.0
                || ls.radiance == Vec3::ZERO
                || ls.pdf <= 0.0
            {
                continue;
            }
            let Some(target) = ls.target else { continue };
            counts.shadow += 1;
            if !scene.occluded(&spawn_ray_to(hit.point, n_geo, target)) {
                sum += bsdf.eval(frame, wo, ls.wi, true) * ls.radiance * (cos_theta / ls.pdf);
            }
        }
        sum
    }

    /// COMPUTECOLOR of a reflected or refracted ray, if the budget has a ray left (else
    /// black). The mirror ray is ω_r = 2 (ω_o . n) n - ω_o (`optics::reflect`).
    fn spawn(
        &self,
        scene: &Scene,
        ray: Ray,
        rng: &mut Sampler,
        counts: &mut RayCounts,
        budget: &mut u32,
    ) -> Vec3 {
        if *budget == 0 {
            return Vec3::ZERO;
        }
        *budget -= 1;
        counts.secondary += 1;
        self.trace(scene, &ray, rng, counts, budget)
    }

    /// Refraction through a transparent surface, entering or leaving it, with total internal
    /// reflection. The perfect (lecture) material transmits everything; the dielectric splits
    /// by the Fresnel reflectance F: F L_r + (1 - F) L_t.
    ///
    /// Refracted radiance is scaled by η^2 = (η_1 / η_2)^2, η_1 on the viewer's side: radiance
    /// divided by η^2 is what is conserved along a ray crossing an interface (Veach's thesis,
    /// section 5.2; Mitsuba's dielectric does the same). On a path that enters and leaves a
    /// solid object the two factors cancel.
    #[allow(clippy::too_many_arguments)]
    fn transmit(
        &self,
        scene: &Scene,
        hit: &SurfaceHit,
        tr: Dielectric,
        wo: Vec3,
        depth: u32,
        rng: &mut Sampler,
        counts: &mut RayCounts,
        budget: &mut u32,
    ) -> Vec3 {
        let n_out = hit.shading_normal;
        let n_geo_out = hit.geo_normal;
        match refract_at_interface(wo, n_out, tr.ior) {
            Refraction::TotalInternalReflection { dir } => {
                let ray = spawn_ray(hit.point, n_geo_out, dir, depth);
                self.spawn(scene, ray, rng, counts, budget)
            }
            Refraction::Transmitted { dir, eta } => {
                let ray = spawn_ray(hit.point, n_geo_out, dir, depth);
                let l_t = self.spawn(scene, ray, rng, counts, budget);
                let transmitted = tr.tint * l_t * (eta * eta);
                if !tr.fresnel {
                    return transmitted;
                }
                let (eta_i, eta_t) = if wo.dot(n_out) >= 0.0 {
                    (1.0, tr.ior)
                } else {
                    (tr.ior, 1.0)
                };
                let f = fresnel_dielectric(wo.dot(n_out).abs(), eta_i, eta_t);
                let n_side = if wo.dot(n_out) >= 0.0 { n_out } else { -n_out };
                let wr = reflect(wo, n_side);
                let ray = spawn_ray(hit.point, n_geo_out, wr, depth);
                let l_r = self.spawn(scene, ray, rng, counts, budget);
                f * l_r + (1.0 - f) * transmitted
            }
        }
    }
}
