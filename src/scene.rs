//! The scene: what there is to see, as data. Geometry, materials, lights and the camera, with
//! the acceleration structure built over the geometry. How to render it (integrator, samples
//! per pixel, seed, sampler, resolution) is a separate value, [`crate::settings`]; the scene
//! formats of [`crate::formats`] return both.

use crate::accel::recording::{RayLog, Recording};
use crate::accel::{Accel, PACKET};
use crate::camera::CameraFrame;
use crate::geometry::{offset_ray_origin, Ray};
use crate::lights::{Emitter, Emitters, EnvironmentMap};
use crate::materials::Material;
use crate::shapes::{PrimitiveHit, Shapes, SurfaceHit};
use glam::Vec3;
use std::sync::{Arc, Mutex};

/// A complete scene, ready to render.
#[derive(Clone, Debug)]
pub struct Scene {
    pub camera: CameraFrame,
    /// Radiance of rays that hit nothing: the sum of the constant environment lights (the
    /// environment maps add theirs, [`Scene::environment_maps`]).
    pub background: Vec3,
    /// The environment maps (also in `emitters`, which samples them): what they add to the
    /// background depends on the direction. Empty in most scenes, whose escaping rays then
    /// read `background` alone.
    pub environment_maps: Vec<EnvironmentMap>,
    pub materials: Vec<Material>,
    pub shapes: Shapes,
    /// Every light source: the scene's lights and the emissive shapes.
    pub emitters: Emitters,
    /// Seconds spent building the acceleration structure.
    pub build_seconds: f64,
    /// Whether a material reads texture coordinates: hits compute them only then.
    pub needs_uv: bool,
    /// Whether a material is masked (Mitsuba's `mask`): rays then pass through where its
    /// surface is not ([`Scene::intersect`], [`Scene::occluded`] and their packets).
    pub has_masks: bool,
    accel: Accel,
}

impl Scene {
    /// A scene over `shapes` lit by `lights` (and by the shapes whose material emits); builds
    /// the acceleration structure.
    pub fn new(
        camera: CameraFrame,
        materials: Vec<Material>,
        lights: Vec<Emitter>,
        shapes: Shapes,
    ) -> Self {
        let start = std::time::Instant::now();
        let accel = Accel::build(&shapes);
        let build_seconds = start.elapsed().as_secs_f64();
        let background = lights
            .iter()
            .fold(Vec3::ZERO, |sum, l| sum + l.environment_radiance());
        let emitters = Emitters::new(&shapes, &materials, &lights, background);
        let environment_maps = lights
            .iter()
            .filter_map(|l| match l {
                Emitter::EnvironmentMap(m) => Some(m.clone()),
                _ => None,
            })
            .collect();
        let needs_uv = materials.iter().any(|m| m.needs_uv());
        let has_masks = materials.iter().any(|m| m.opacity.is_some());
        Scene {
            needs_uv,
            has_masks,
            emitters,
            build_seconds,
            camera,
            background,
            environment_maps,
            materials,
            shapes,
            accel,
        }
    }

    /// The radiance that the environment maps send back along a ray leaving the scene along
    /// `dir` (the constant `background` not included).
    pub fn environment_map_radiance(&self, dir: Vec3) -> Vec3 {
        self.environment_maps.iter().map(|m| m.eval(dir)).sum()
    }

    /// The closest surface along `ray`, if any.
    ///
    /// Always inlined, for the reason of `Shapes::surface`: called, it returned the hit
    /// through the stack, and the Whitted integrator's loads of its fields waited for the
    /// stores (7.7% of a render of `scenes/lecture.toml` on one load).
    #[inline(always)]
    pub fn intersect(&self, ray: &Ray) -> Option<SurfaceHit> {
        let mut hit = self.accel.intersect(&self.shapes, ray)?;
        if self.has_masks {
            hit = self.through_masks(ray, hit)?;
        }
        Some(self.shapes.surface(ray, &hit, self.needs_uv))
    }

    /// The closest surface along `ray`, with its texture coordinates whatever the materials
    /// read (for the `uv` AOV); otherwise as [`Scene::intersect`].
    pub fn intersect_with_uv(&self, ray: &Ray) -> Option<SurfaceHit> {
        let mut hit = self.accel.intersect(&self.shapes, ray)?;
        if self.has_masks {
            hit = self.through_masks(ray, hit)?;
        }
        Some(self.shapes.surface(ray, &hit, true))
    }

    /// The first surface along `ray` from its hit `hit` on that is there: a masked surface
    /// lets the ray through with probability 1 - opacity (decided by a number hashed from
    /// the point and direction, `Material::blocks`), and the ray goes on from just past it.
    /// `None` if nothing further is hit (or after `MASK_LAYERS` masked surfaces in a row).
    #[inline(never)]
    fn through_masks(&self, ray: &Ray, mut hit: PrimitiveHit) -> Option<PrimitiveHit> {
        /// The most masked surfaces one ray passes.
        const MASK_LAYERS: usize = 256;
        let mut r = *ray;
        // how far along `ray` the origin of `r` is
        let mut t_start = 0.0;
        for _ in 0..MASK_LAYERS {
            let s = self.shapes.surface(&r, &hit, true);
            if self.materials[s.material as usize].blocks(&s, &self.shapes, ray.dir) {
                hit.t += t_start;
                return Some(hit);
            }
            let origin = offset_ray_origin(s.point, s.geo_normal, r.dir);
            let dt = (origin - r.origin).dot(r.dir) / r.dir.length_squared();
            t_start += dt;
            r.origin = origin;
            r.t_max -= dt;
            if r.t_max <= 0.0 {
                return None;
            }
            hit = self.accel.intersect(&self.shapes, &r)?;
        }
        None
    }

    /// The acceleration structure the scene's rays are traced through.
    pub fn accel(&self) -> &Accel {
        &self.accel
    }

    /// From now on, writes down every query the scene's rays make (`accel::recording`), and
    /// returns the recording, whose log fills as the scene is rendered.
    pub fn record_rays(&mut self) -> Arc<Recording> {
        let inner = std::mem::take(&mut self.accel);
        let recording = Arc::new(Recording {
            inner,
            log: Mutex::new(RayLog::default()),
        });
        self.accel = Accel::Recording(recording.clone());
        recording
    }

    /// The closest primitives along the rays of `rays` in `active`, traced as a packet:
    /// what [`Scene::intersect`] finds before [`Scene::surface`] describes the surface there.
    #[inline]
    pub fn intersect8(&self, rays: &[Ray; PACKET], active: u32) -> [Option<PrimitiveHit>; PACKET] {
        let mut hits = self.accel.intersect8(&self.shapes, rays, active);
        if self.has_masks {
            for (hit, ray) in hits.iter_mut().zip(rays) {
                if let Some(h) = *hit {
                    *hit = self.through_masks(ray, h);
                }
            }
        }
        hits
    }

    /// The local geometry at the hit `hit` of `ray`.
    #[inline(always)]
    pub fn surface(&self, ray: &Ray, hit: &PrimitiveHit) -> SurfaceHit {
        self.shapes.surface(ray, hit, self.needs_uv)
    }

    /// The mask of the rays of `rays` in `active` that something blocks within their
    /// intervals, traced as a packet.
    #[inline]
    pub fn occluded8(&self, rays: &[Ray; PACKET], active: u32) -> u32 {
        if self.has_masks {
            let mut blocked = 0;
            for (l, ray) in rays.iter().enumerate() {
                if active & (1 << l) != 0 && self.occluded(ray) {
                    blocked |= 1 << l;
                }
            }
            return blocked;
        }
        self.accel.occluded8(&self.shapes, rays, active)
    }

    /// Whether anything lies on `ray` within its interval.
    #[inline]
    pub fn occluded(&self, ray: &Ray) -> bool {
        if self.has_masks {
            return match self.accel.intersect(&self.shapes, ray) {
                Some(hit) => self.through_masks(ray, hit).is_some(),
                None => false,
            };
        }
        self.accel.occluded(&self.shapes, ray)
    }
}
