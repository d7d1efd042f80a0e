//! The scene: one in-memory description that every loader fills (the TOML format of
//! `docs/scene-format.md` now; Mitsuba XML, OBJ and PLY later).

pub mod error;
pub mod mitsuba;
pub mod toml_format;

pub use error::{Diagnostic, SceneError};
pub use mitsuba::{load_mitsuba, MitsubaOptions};
pub use toml_format::{load_toml_scene, parse_scene};

use std::path::Path;

/// Loads the scene at `path` by its extension: `.toml` (Snell's format) or `.xml` (Mitsuba 3,
/// with `options`). Returns the scene and the warnings to show the user.
pub fn load_scene_with(
    path: &Path,
    options: &MitsubaOptions,
) -> Result<(Scene, Vec<String>), SceneError> {
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    match ext.as_deref() {
        Some("toml") => load_toml_scene(path),
        Some("xml") => load_mitsuba(path, options),
        _ => Err(SceneError::UnknownFormat {
            path: path.to_owned(),
        }),
    }
}

/// Loads the scene at `path` (`.toml` or `.xml`) with default options, dropping warnings.
pub fn load_scene(path: &Path) -> Result<Scene, SceneError> {
    load_scene_with(path, &MitsubaOptions::default()).map(|(s, _)| s)
}

use crate::accel::recording::{RayLog, Recording};
use crate::accel::{Accel, PACKET};
use crate::camera::{CameraFrame, PinholeCamera};
use crate::geometry::{PrimitiveHit, Ray, Shapes, SurfaceHit};
use crate::integrators::Integrator;
use crate::lights::{Emitters, PointLight};
use crate::materials::Material;
use glam::Vec3;
use std::sync::{Arc, Mutex};

/// The image to render.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ImageSettings {
    pub width: u32,
    pub height: u32,
    /// Samples per pixel.
    pub spp: u32,
    pub seed: u64,
    /// The pixel reconstruction filter.
    pub filter: PixelFilter,
    /// How the samples of a pixel are placed.
    pub sampler: SamplerKind,
    /// Render only this window of the image: x, y of its top-left pixel, width, height.
    pub crop: Option<[u32; 4]>,
}

impl Default for ImageSettings {
    fn default() -> Self {
        ImageSettings {
            width: 640,
            height: 480,
            spp: 1,
            seed: 0,
            filter: PixelFilter::Box,
            sampler: SamplerKind::Stratified,
            crop: None,
        }
    }
}

impl ImageSettings {
    /// The window that is rendered: the crop window, or the whole image.
    pub fn window(&self) -> [u32; 4] {
        self.crop.unwrap_or([0, 0, self.width, self.height])
    }
}

pub use crate::sampling::{PixelFilter, SamplerKind};

/// A complete scene, ready to render.
#[derive(Clone, Debug)]
pub struct Scene {
    pub camera: CameraFrame,
    pub image: ImageSettings,
    pub integrator: Integrator,
    /// Radiance of rays that hit nothing.
    pub background: Vec3,
    pub materials: Vec<Material>,
    pub lights: Vec<PointLight>,
    pub shapes: Shapes,
    /// Every light source, for next event estimation.
    pub emitters: Emitters,
    /// Seconds spent building the acceleration structure.
    pub build_seconds: f64,
    accel: Accel,
}

impl Scene {
    /// A scene over `shapes`; builds the acceleration structure.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        camera: CameraFrame,
        image: ImageSettings,
        integrator: Integrator,
        background: Vec3,
        materials: Vec<Material>,
        lights: Vec<PointLight>,
        shapes: Shapes,
    ) -> Self {
        let start = std::time::Instant::now();
        let accel = Accel::build(&shapes);
        let build_seconds = start.elapsed().as_secs_f64();
        let emitters = Emitters::new(&shapes, &materials, &lights, background);
        Scene {
            emitters,
            build_seconds,
            camera,
            image,
            integrator,
            background,
            materials,
            lights,
            shapes,
            accel,
        }
    }

    /// The camera for the current image size.
    pub fn pinhole_camera(&self) -> PinholeCamera {
        PinholeCamera::new(&self.camera, self.image.width, self.image.height)
    }

    /// The closest surface along `ray`, if any.
    #[inline]
    pub fn intersect(&self, ray: &Ray) -> Option<SurfaceHit> {
        let hit = self.accel.intersect(&self.shapes, ray)?;
        Some(self.shapes.surface(ray, &hit))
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
        self.accel.intersect8(&self.shapes, rays, active)
    }

    /// The local geometry at the hit `hit` of `ray`.
    #[inline(always)]
    pub fn surface(&self, ray: &Ray, hit: &PrimitiveHit) -> SurfaceHit {
        self.shapes.surface(ray, hit)
    }

    /// The mask of the rays of `rays` in `active` that something blocks within their
    /// intervals, traced as a packet.
    #[inline]
    pub fn occluded8(&self, rays: &[Ray; PACKET], active: u32) -> u32 {
        self.accel.occluded8(&self.shapes, rays, active)
    }

    /// Whether anything lies on `ray` within its interval.
    #[inline]
    pub fn occluded(&self, ray: &Ray) -> bool {
        self.accel.occluded(&self.shapes, ray)
    }
}
