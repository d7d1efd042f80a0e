//! Unidirectional path tracing with next event estimation and multiple importance sampling:
//! the integrator of the lecture's next class, global illumination, with Mitsuba 3's `path`
//! semantics (`../shared/reference/mitsuba-semantics.md`).
//!
//! At every vertex of a path, in this order:
//! 1. emission found there is added, weighted by MIS against light sampling (weight 1 after a
//!    delta bounce or for the camera ray);
//! 2. at a non-delta BSDF, one emitter is sampled (next event estimation) and its light is
//!    added through a shadow ray, weighted by MIS against BSDF sampling (weight 1 for point
//!    lights, which only this strategy reaches);
//! 3. the BSDF is sampled to continue the path; after `rr_depth` vertices, Russian roulette.
//!
//! `max_depth` counts path segments, the camera ray included: emission at the end of segment k
//! counts if k <= max_depth, and a vertex at the end of segment k sends a shadow ray or a new
//! segment only if k + 1 <= max_depth. So 1 shows only emitters, 2 is direct lighting.
//!
//! The three steps are the functions `arrive`, `next_event` and `scatter`.
//! [`PathIntegrator::radiance`] runs them for one path, [`PathIntegrator::radiance8`] for
//! eight paths at once (the samples of one pixel), whose rays are traced as packets
//! (`accel::bvh_packet`): each path gets exactly the numbers it gets alone, since its random
//! numbers are its own and the packet's hits are the one-ray hits.

use super::mis::power_heuristic;
use super::{PathSettings, RayCounts};
use crate::accel::{lanes, PACKET};
use crate::geometry::{spawn_ray, spawn_ray_to, Ray, SurfaceHit};
use crate::sampling::Sampler;
use crate::scene::Scene;
use glam::Vec3;

/// The path tracer.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct PathIntegrator {
    pub settings: PathSettings,
}

/// A path between two segments: what it carries. (Its next ray is kept beside it, in the
/// array the packet traversal reads.)
#[derive(Clone, Copy, Debug)]
struct PathState {
    beta: Vec3,
    radiance: Vec3,
    /// The number of segments traced so far, this ray's included.
    depth: u32,
    /// How the current ray was sampled, for MIS of the emission it finds.
    prev_delta: bool,
    prev_pdf: f32,
    prev_point: Vec3,
    /// 1 / the radiance scaling (η_1/η_2)^2 held in beta, so Russian roulette sees energy.
    rr_factor: f32,
    /// False once the path has ended.
    alive: bool,
}

impl PathState {
    fn new(camera_ray: &Ray) -> Self {
        PathState {
            beta: Vec3::ONE,
            radiance: Vec3::ZERO,
            depth: 1,
            prev_delta: true,
            prev_pdf: 0.0,
            prev_point: camera_ray.origin,
            rr_factor: 1.0,
            alive: true,
        }
    }
}

/// A vertex the path scatters from: where it is, which way it came, and the normals turned
/// to that side.
#[derive(Clone, Copy, Debug, Default)]
struct Vertex {
    point: Vec3,
    /// The surface's geometric normal as the shape has it (not turned).
    geo_normal: Vec3,
    material: u32,
    /// Unit direction back along the arriving ray.
    wo: Vec3,
    /// Whether the ray arrived at the front side.
    front: bool,
    /// The shading and geometric normals on the side of `wo`.
    n: Vec3,
    n_geo: Vec3,
}

/// Next event estimation's shadow ray and the radiance it adds if nothing blocks it.
type ShadowTest = (Ray, Vec3);

impl PathIntegrator {
    pub fn new(settings: PathSettings) -> Self {
        PathIntegrator { settings }
    }

    fn max_depth(&self) -> u32 {
        u32::try_from(self.settings.max_depth).unwrap_or(u32::MAX)
    }

    /// The radiance arriving along the camera ray `ray`.
    pub fn radiance(
        &self,
        scene: &Scene,
        camera_ray: &Ray,
        rng: &mut Sampler,
        counts: &mut RayCounts,
    ) -> Vec3 {
        if self.max_depth() == 0 {
            return Vec3::ZERO;
        }
        let mut path = PathState::new(camera_ray);
        let mut ray = *camera_ray;
        let mut vertex = Vertex::default();
        while path.alive {
            let hit = scene.intersect(&ray);
            if !self.arrive(scene, &mut path, &ray, hit, &mut vertex) {
                break;
            }
            let shadow_test = self.next_event(scene, &path, &vertex, rng, counts);
            self.scatter(scene, &mut path, &vertex, rng, counts, &mut ray);
            if let Some((shadow, light)) = shadow_test {
                if !scene.occluded(&shadow) {
                    path.radiance += light;
                }
            }
        }
        path.radiance
    }

    /// The radiance along the camera rays of the lanes in `active` (the others give 0): the
    /// paths advance together, a segment at a time, and each segment's rays and shadow rays
    /// are traced as a packet.
    ///
    /// Each of the three steps at a vertex runs for all the lanes before the next one starts.
    /// (That measured the same as one lane's three steps after another; it is the shape the
    /// steps will keep when they are computed for the eight lanes at once.)
    pub fn radiance8(
        &self,
        scene: &Scene,
        camera_rays: &[Ray; PACKET],
        rngs: &mut [Sampler; PACKET],
        active: u32,
        counts: &mut RayCounts,
    ) -> [Vec3; PACKET] {
        let mut paths = camera_rays.map(|r| PathState::new(&r));
        let mut alive = if self.max_depth() == 0 {
            0
        } else {
            active & 0xff
        };
        let mut rays = *camera_rays;
        let mut shadows = *camera_rays;
        let mut light = [Vec3::ZERO; PACKET];
        let mut vertices = [Vertex::default(); PACKET];
        while alive != 0 {
            let hits = scene.intersect8(&rays, alive);
            let mut scattering = 0u32;
            for l in lanes(alive) {
                let ray = &rays[l];
                let hit = hits[l].map(|h| scene.surface(ray, &h));
                if self.arrive(scene, &mut paths[l], ray, hit, &mut vertices[l]) {
                    scattering |= 1 << l;
                }
            }
            let mut tested = 0u32;
            for l in lanes(scattering) {
                let vertex = &vertices[l];
                if let Some((s, c)) =
                    self.next_event(scene, &paths[l], vertex, &mut rngs[l], counts)
                {
                    (shadows[l], light[l]) = (s, c);
                    tested |= 1 << l;
                }
            }
            alive = 0;
            for l in lanes(scattering) {
                let path = &mut paths[l];
                self.scatter(
                    scene,
                    path,
                    &vertices[l],
                    &mut rngs[l],
                    counts,
                    &mut rays[l],
                );
                if path.alive {
                    alive |= 1 << l;
                }
            }
            let blocked = scene.occluded8(&shadows, tested);
            for l in lanes(tested & !blocked) {
                paths[l].radiance += light[l];
            }
        }
        paths.map(|p| p.radiance)
    }

    /// The first step at the end of the path's current segment `ray`, which found `hit`: the
    /// emission there (or the environment's, for a miss) is added. Whether the path scatters
    /// there; if it does, the vertex is written to `vertex` (in place: a returned `Option`
    /// was built on the stack and copied with wider moves than its fields' stores, and each
    /// such copy waited for the stores to reach the cache), else the path ends.
    #[inline(always)]
    fn arrive(
        &self,
        scene: &Scene,
        path: &mut PathState,
        ray: &Ray,
        hit: Option<SurfaceHit>,
        vertex: &mut Vertex,
    ) -> bool {
        let emitters = &scene.emitters;
        let depth = path.depth;
        let hide = self.settings.hide_emitters && depth == 1;
        let Some(hit) = hit else {
            if scene.background != Vec3::ZERO && !hide {
                let w = if path.prev_delta {
                    1.0
                } else {
                    power_heuristic(path.prev_pdf, emitters.environment_pdf())
                };
                path.radiance += path.beta * scene.background * w;
            }
            path.alive = false;
            return false;
        };
        let material = &scene.materials[hit.material as usize];
        let wo = -ray.dir.normalize();
        let front = hit.front_facing(ray.dir);
        if material.emission != Vec3::ZERO && (front || material.emission_two_sided) && !hide {
            let w = if path.prev_delta {
                1.0
            } else {
                let pdf = emitters.pdf(&scene.shapes, path.prev_point, -wo, &hit);
                power_heuristic(path.prev_pdf, pdf)
            };
            path.radiance += path.beta * material.emission * w;
        }
        if depth >= self.max_depth() || !material.scatters_on(front) {
            path.alive = false;
            return false;
        }
        let (n, n_geo) = if front {
            (hit.shading_normal, hit.geo_normal)
        } else {
            (-hit.shading_normal, -hit.geo_normal)
        };
        *vertex = Vertex {
            point: hit.point,
            geo_normal: hit.geo_normal,
            material: hit.material,
            wo,
            front,
            n,
            n_geo,
        };
        true
    }

    /// The second step: next event estimation at a non-delta vertex. Returns the shadow ray
    /// and the light it brings if nothing blocks it, for the caller to trace.
    #[inline(always)]
    fn next_event(
        &self,
        scene: &Scene,
        path: &PathState,
        v: &Vertex,
        rng: &mut Sampler,
        counts: &mut RayCounts,
    ) -> Option<ShadowTest> {
        let bsdf = &scene.materials[v.material as usize].bsdf;
        if bsdf.is_delta() {
            return None;
        }
        let (wo, n, n_geo) = (v.wo, v.n, v.n_geo);
        let u_choice = rng.next_1d();
        let u = rng.next_2d();
        let ls = scene
            .emitters
            .sample(&scene.shapes, &scene.materials, v.point, u_choice, u)?;
        let cos = ls.wi.dot(n);
        let f = bsdf.eval(wo, ls.wi, n);
        if !(cos > 0.0 && n_geo.dot(ls.wi) > 0.0 && f != Vec3::ZERO && ls.radiance != Vec3::ZERO) {
            return None;
        }
        let shadow = match ls.target {
            Some(target) => spawn_ray_to(v.point, n_geo, target),
            None => spawn_ray(v.point, n_geo, ls.wi, 0),
        };
        counts.shadow += 1;
        let contribution = if ls.pdf == 0.0 {
            // a point light: delta, only this strategy reaches it
            f * cos * ls.radiance / ls.choice
        } else {
            let w = power_heuristic(ls.pdf, bsdf.pdf(wo, ls.wi, n));
            f * cos * ls.radiance * (w / ls.pdf)
        };
        Some((shadow, path.beta * contribution))
    }

    /// The third step: the BSDF is sampled for the path's next segment `ray` (written in
    /// place), with Russian roulette after `rr_depth` segments; or the path ends.
    #[inline(always)]
    fn scatter(
        &self,
        scene: &Scene,
        path: &mut PathState,
        v: &Vertex,
        rng: &mut Sampler,
        counts: &mut RayCounts,
        ray: &mut Ray,
    ) {
        let bsdf = &scene.materials[v.material as usize].bsdf;
        path.alive = false;
        let u = rng.next_2d();
        let u_lobe = rng.next_1d();
        let Some(bs) = bsdf.sample(v.wo, v.n, v.front, u, u_lobe) else {
            return;
        };
        path.beta *= bs.weight;
        path.rr_factor /= bs.radiance_scale;
        if path.beta == Vec3::ZERO || !path.beta.is_finite() {
            return;
        }
        if path.depth >= self.settings.rr_depth {
            // Russian roulette (Mitsuba: q = min(max(beta) eta^2, 0.95))
            let q = (path.beta.max_element() * path.rr_factor).min(0.95);
            if rng.next_1d() >= q {
                return;
            }
            path.beta /= q;
        }
        path.prev_delta = bs.delta;
        path.prev_pdf = bs.pdf;
        path.prev_point = v.point;
        *ray = spawn_ray(v.point, v.geo_normal, bs.wi, 0);
        counts.secondary += 1;
        path.depth += 1;
        path.alive = true;
    }
}
