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

use super::mis::power_heuristic;
use super::{PathSettings, RayCounts};
use crate::geometry::{spawn_ray, spawn_ray_to, Ray};
use crate::sampling::Sampler;
use crate::scene::Scene;
use glam::Vec3;

/// The path tracer.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct PathIntegrator {
    pub settings: PathSettings,
}

impl PathIntegrator {
    pub fn new(settings: PathSettings) -> Self {
        PathIntegrator { settings }
    }

    /// The radiance arriving along the camera ray `ray`.
    pub fn radiance(
        &self,
        scene: &Scene,
        camera_ray: &Ray,
        rng: &mut Sampler,
        counts: &mut RayCounts,
    ) -> Vec3 {
        let max_depth = u32::try_from(self.settings.max_depth).unwrap_or(u32::MAX);
        if max_depth == 0 {
            return Vec3::ZERO;
        }
        let emitters = &scene.emitters;
        let mut ray = *camera_ray;
        let mut beta = Vec3::ONE;
        let mut radiance = Vec3::ZERO;
        // the number of segments traced so far, this ray's included
        let mut depth = 1u32;
        // how the current ray was sampled, for MIS of the emission it finds
        let mut prev_delta = true;
        let mut prev_pdf = 0.0f32;
        let mut prev_point = ray.origin;
        // 1 / the radiance scaling (η_1/η_2)^2 held in beta, so Russian roulette sees energy
        let mut rr_factor = 1.0f32;
        let hide = |depth: u32| self.settings.hide_emitters && depth == 1;
        loop {
            let Some(hit) = scene.intersect(&ray) else {
                if scene.background != Vec3::ZERO && !hide(depth) {
                    let w = if prev_delta {
                        1.0
                    } else {
                        power_heuristic(prev_pdf, emitters.environment_pdf())
                    };
                    radiance += beta * scene.background * w;
                }
                break;
            };
            let material = &scene.materials[hit.material as usize];
            let wo = -ray.dir.normalize();
            let front = hit.front_facing(ray.dir);
            if material.emission != Vec3::ZERO
                && (front || material.emission_two_sided)
                && !hide(depth)
            {
                let w = if prev_delta {
                    1.0
                } else {
                    power_heuristic(prev_pdf, emitters.pdf(&scene.shapes, prev_point, -wo, &hit))
                };
                radiance += beta * material.emission * w;
            }
            if depth >= max_depth || !material.scatters_on(front) {
                break;
            }
            let (n, n_geo) = if front {
                (hit.shading_normal, hit.geo_normal)
            } else {
                (-hit.shading_normal, -hit.geo_normal)
            };
            let bsdf = &material.bsdf;

            // next event estimation
            if !bsdf.is_delta() {
                let u_choice = rng.next_1d();
                let u = rng.next_2d();
                if let Some(ls) =
                    emitters.sample(&scene.shapes, &scene.materials, hit.point, u_choice, u)
                {
                    let cos = ls.wi.dot(n);
                    let f = bsdf.eval(wo, ls.wi, n);
                    if cos > 0.0
                        && n_geo.dot(ls.wi) > 0.0
                        && f != Vec3::ZERO
                        && ls.radiance != Vec3::ZERO
                    {
                        let shadow = match ls.target {
                            Some(target) => spawn_ray_to(hit.point, n_geo, target),
                            None => spawn_ray(hit.point, n_geo, ls.wi, 0),
                        };
                        counts.shadow += 1;
                        if !scene.occluded(&shadow) {
                            let contribution = if ls.pdf == 0.0 {
                                // a point light: delta, only this strategy reaches it
                                f * cos * ls.radiance / ls.choice
                            } else {
                                let w = power_heuristic(ls.pdf, bsdf.pdf(wo, ls.wi, n));
                                f * cos * ls.radiance * (w / ls.pdf)
                            };
                            radiance += beta * contribution;
                        }
                    }
                }
            }

            // continue the path
            let u = rng.next_2d();
            let u_lobe = rng.next_1d();
            let Some(bs) = bsdf.sample(wo, n, front, u, u_lobe) else {
                break;
            };
            beta *= bs.weight;
            rr_factor /= bs.radiance_scale;
            if beta == Vec3::ZERO || !beta.is_finite() {
                break;
            }
            if depth >= self.settings.rr_depth {
                // Russian roulette (Mitsuba: q = min(max(beta) eta^2, 0.95))
                let q = (beta.max_element() * rr_factor).min(0.95);
                if rng.next_1d() >= q {
                    break;
                }
                beta /= q;
            }
            prev_delta = bs.delta;
            prev_pdf = bs.pdf;
            prev_point = hit.point;
            ray = spawn_ray(hit.point, hit.geo_normal, bs.wi, 0);
            counts.secondary += 1;
            depth += 1;
        }
        radiance
    }
}
