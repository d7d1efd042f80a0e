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
//! [`PathIntegrator::radiance`] runs them for one path, [`PathIntegrator::radiance_batch`]
//! for up to [`BATCH`] paths at once (the samples of one pixel), whose rays are traced in
//! packets (`accel::bvh_packet`): each path gets exactly the numbers it gets alone, since its
//! random numbers are its own and the packet's hits are the one-ray hits.

use super::mis::power_heuristic;
use super::{PathSettings, RayCounts};
use crate::accel::{lanes, PACKET};
use crate::geometry::{spawn_ray, spawn_ray_to, Ray, ShadingFrame};
use crate::lights::Emitter;
use crate::materials::composite::Terminator;
use crate::materials::Bsdf;
use crate::sampling::Sampler;
use crate::scene::Scene;
use crate::shapes::SurfaceHit;
use glam::Vec3;

/// The number of paths [`PathIntegrator::radiance_batch`] traces together.
pub const BATCH: usize = 64;
const PACKETS: usize = BATCH / PACKET;
// the paths of a batch are numbered in a byte, and fill whole packets
const _: () = assert!(BATCH <= 256 && BATCH.is_multiple_of(PACKET));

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

/// A vertex the path scatters from: where it is, which way it came, and the shading frame and
/// geometric normal turned to that side.
#[derive(Clone, Copy, Debug, Default)]
struct Vertex {
    point: Vec3,
    /// The surface's geometric normal as the shape has it (not turned).
    geo_normal: Vec3,
    /// The surface's material; its BSDF is the vertex's unless `made`.
    material: u32,
    /// Whether the BSDF was made at the hit (`made_bsdf`: textured and composite
    /// materials), else the material's own is read where it is (copying the enum into every
    /// vertex cost the Cornell box 7%, in memmove calls).
    made: bool,
    made_bsdf: Bsdf,
    /// The shadowing of a bump or normal map (none for most surfaces).
    terminator: Terminator,
    /// Unit direction back along the arriving ray.
    wo: Vec3,
    /// Whether the ray arrived at the front side.
    front: bool,
    /// The shading frame and the geometric normal on the side of `wo`.
    frame: ShadingFrame,
    n_geo: Vec3,
}

/// The working memory of [`PathIntegrator::radiance_batch`] (14 KiB), kept from call to call
/// (see `render::SampleBatch`).
pub struct PathBatch {
    paths: [PathState; BATCH],
    /// Each segment's rays in packets, and the path of each lane: the segment traced now in
    /// one of the two, the next one written into the other as the paths scatter.
    rays: [[[Ray; PACKET]; PACKETS]; 2],
    owner: [[u8; BATCH]; 2],
    /// The shadow rays of the segment, the path of each, and the light each brings.
    shadows: [[Ray; PACKET]; PACKETS],
    shadow_owner: [u8; BATCH],
    light: [Vec3; BATCH],
}

impl PathBatch {
    pub fn new() -> Box<Self> {
        let ray = Ray::new(Vec3::ZERO, Vec3::Z);
        Box::new(PathBatch {
            paths: [PathState::new(&ray); BATCH],
            rays: [[[ray; PACKET]; PACKETS]; 2],
            owner: [[0; BATCH]; 2],
            shadows: [[ray; PACKET]; PACKETS],
            shadow_owner: [0; BATCH],
            light: [Vec3::ZERO; BATCH],
        })
    }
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

    /// The radiance along each of the camera rays `camera_rays` (at most [`BATCH`]), written
    /// to `out`, with `rngs` the paths' random numbers and `batch` to work in.
    ///
    /// The paths advance together, a segment at a time. Each segment's rays are traced in
    /// packets of eight (`accel::bvh_packet`), and so are the shadow rays of next event
    /// estimation, which are all traced before the next segment. The paths still alive are
    /// packed afresh for every segment: with the eight samples of a pixel in a packet, as
    /// many packets were traced as with full ones although the paths end at random, and 14%
    /// of the Cornell box's packets held one ray.
    ///
    /// Lanes that a packet does not use hold rays left from earlier: the traversal ignores
    /// them.
    pub fn radiance_batch(
        &self,
        scene: &Scene,
        batch: &mut PathBatch,
        camera_rays: &[Ray],
        rngs: &mut [Sampler],
        out: &mut [Vec3],
        counts: &mut RayCounts,
    ) {
        let n = camera_rays.len();
        assert!(n <= BATCH && rngs.len() == n && out.len() == n);
        let PathBatch {
            paths,
            rays,
            owner,
            shadows,
            shadow_owner,
            light,
        } = batch;
        let mut alive = if self.max_depth() == 0 { 0 } else { n };
        for (i, ray) in camera_rays.iter().enumerate() {
            paths[i] = PathState::new(ray);
            rays[0][i / PACKET][i % PACKET] = *ray;
            owner[0][i] = i as u8;
        }
        let mut vertex = Vertex::default();
        let mut segment = 0;
        while alive > 0 {
            // the two buffers take turns (swapping them copied 4 KiB a segment)
            let ([a, b], [oa, ob]) = (&mut *rays, &mut *owner);
            let (now, next, now_owner, next_owner) = if segment % 2 == 0 {
                (a, b, oa, ob)
            } else {
                (b, a, ob, oa)
            };
            let (mut next_alive, mut tested) = (0, 0);
            for (k, packet) in now.iter().enumerate().take(alive.div_ceil(PACKET)) {
                let count = (alive - k * PACKET).min(PACKET);
                let hits = scene.intersect8(packet, (1 << count) - 1);
                for (l, ray) in packet.iter().enumerate().take(count) {
                    let i = now_owner[k * PACKET + l] as usize;
                    let path = &mut paths[i];
                    let hit = hits[l].map(|h| scene.surface(ray, &h));
                    if !self.arrive(scene, path, ray, hit, &mut vertex) {
                        continue;
                    }
                    let rng = &mut rngs[i];
                    if let Some((s, c)) = self.next_event(scene, path, &vertex, rng, counts) {
                        shadows[tested / PACKET][tested % PACKET] = s;
                        (shadow_owner[tested], light[tested]) = (i as u8, c);
                        tested += 1;
                    }
                    let slot = &mut next[next_alive / PACKET][next_alive % PACKET];
                    self.scatter(scene, path, &vertex, rng, counts, slot);
                    if path.alive {
                        next_owner[next_alive] = i as u8;
                        next_alive += 1;
                    }
                }
            }
            for (k, packet) in shadows.iter().enumerate().take(tested.div_ceil(PACKET)) {
                let used = (1 << (tested - k * PACKET).min(PACKET)) - 1;
                let lit = !scene.occluded8(packet, used) & used;
                for l in lanes(lit) {
                    let j = k * PACKET + l;
                    paths[shadow_owner[j] as usize].radiance += light[j];
                }
            }
            segment += 1;
            alive = next_alive;
        }
        for (o, p) in out.iter_mut().zip(paths.iter()) {
            *o = p.radiance;
        }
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
            if !scene.environment_maps.is_empty() && !hide {
                path.radiance += path.beta * Self::environment_maps(scene, path, ray.dir);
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
            path.radiance += path.beta * material.emission_at(hit.uv) * w;
        }
        if depth >= self.max_depth() || !material.scatters_on(front) {
            path.alive = false;
            return false;
        }
        // field by field: the made BSDF is written only where there is one
        vertex.point = hit.point;
        vertex.geo_normal = hit.geo_normal;
        vertex.material = hit.material;
        vertex.wo = wo;
        vertex.front = front;
        vertex.n_geo = hit.normals_on_side(front).1;
        match material.surface {
            None => {
                vertex.made = false;
                vertex.frame = hit.shading_frame(front);
                vertex.terminator = Terminator::NONE;
            }
            Some(_) => {
                let (bsdf, frame, terminator) = material.at(&hit, &scene.shapes, front, wo);
                vertex.made = true;
                vertex.made_bsdf = bsdf;
                vertex.frame = frame;
                vertex.terminator = terminator;
            }
        }
        true
    }

    /// The radiance of the environment maps along `dir`, where the path leaves the scene,
    /// weighted by MIS against their sampling by next event estimation (weight 1 after a
    /// delta bounce or for the camera ray). Out of line: most scenes have no map.
    #[inline(never)]
    fn environment_maps(scene: &Scene, path: &PathState, dir: Vec3) -> Vec3 {
        let mut sum = Vec3::ZERO;
        for (i, e) in scene.emitters.list.iter().enumerate() {
            let Emitter::EnvironmentMap(map) = e else {
                continue;
            };
            let l = map.eval(dir);
            let w = if path.prev_delta {
                1.0
            } else {
                // the probability with which next event estimation picks this map
                let choice = scene.emitters.choice_pmf(i);
                power_heuristic(path.prev_pdf, choice * map.pdf(dir))
            };
            sum += l * w;
        }
        sum
    }

    /// The BSDF at the vertex `v`.
    #[inline(always)]
    fn bsdf<'a>(scene: &'a Scene, v: &'a Vertex) -> &'a Bsdf {
        if v.made {
            &v.made_bsdf
        } else {
            &scene.materials[v.material as usize].bsdf
        }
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
        let bsdf = Self::bsdf(scene, v);
        if bsdf.is_delta() {
            return None;
        }
        let (wo, frame, n_geo) = (v.wo, &v.frame, v.n_geo);
        let u_choice = rng.next_1d();
        let u = rng.next_2d();
        let ls = scene
            .emitters
            .sample(&scene.shapes, &scene.materials, v.point, u_choice, u)?;
        // a light behind the surface lights it through a transmitting BSDF (both normals must
        // agree on the side; f is zero there for the reflection-only kinds)
        let cos = ls.wi.dot(frame.n);
        let f = bsdf.eval(frame, wo, ls.wi, v.front) * v.terminator.factor(frame.n, ls.wi);
        // the light on the same side of the shading and the geometric normal (above for
        // reflection, below for transmission: see `scatter`), and something to carry
        if (cos > 0.0) != (n_geo.dot(ls.wi) > 0.0)
            || cos == 0.0
            || f == Vec3::ZERO
            || ls.radiance == Vec3::ZERO
        {
            return None;
        }
        let cos = cos.abs();
        let shadow = match ls.target {
            Some(target) => spawn_ray_to(v.point, n_geo, target),
            None => spawn_ray(v.point, n_geo, ls.wi, 0),
        };
        counts.shadow += 1;
        let contribution = if ls.pdf == 0.0 {
            // a point light: delta, only this strategy reaches it
            f * cos * ls.radiance / ls.choice
        } else {
            let w = power_heuristic(ls.pdf, bsdf.pdf(frame, wo, ls.wi, v.front));
            f * cos * ls.radiance * (w / ls.pdf)
        };
        Some((shadow, path.beta * contribution))
    }

    /// The third step: the BSDF is sampled for the path's next segment `ray` (written in
    /// place), with Russian roulette after `rr_depth` segments; or the path ends.
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    fn scatter(
        &self,
        scene: &Scene,
        path: &mut PathState,
        v: &Vertex,
        rng: &mut Sampler,
        counts: &mut RayCounts,
        ray: &mut Ray,
    ) {
        let bsdf = Self::bsdf(scene, v);
        path.alive = false;
        let u = rng.next_2d();
        let u_lobe = rng.next_1d();
        let Some(bs) = bsdf.sample(&v.frame, v.wo, v.front, u, u_lobe) else {
            return;
        };
        // a direction on one side of the shading normal and the other of the geometric one
        // (shading normals, normal and bump maps) would carry light through the surface, or
        // reflect it off its inside: such samples carry none (Veach 1996, section 5.3)
        if (bs.wi.dot(v.n_geo) > 0.0) != (bs.wi.dot(v.frame.n) > 0.0) {
            return;
        }
        path.beta *= bs.weight * v.terminator.factor(v.frame.n, bs.wi);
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
