//! Render settings: how to render a scene, kept apart from the scene itself. The scene
//! formats return them beside the [`crate::scene::Scene`], and the command line overrides
//! them (`--spp`, `--integrator`, ...).

use crate::camera::Camera;
use crate::integrators::Integrator;
use crate::params::limits::{MAX_IMAGE_PIXELS, MAX_IMAGE_SIDE};
use crate::sampling::{FilterMode, PixelFilter, SamplerKind};
use crate::scene::Scene;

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
    /// How the filter is applied: splatted (Mitsuba's way, the default) or by filter
    /// importance sampling.
    pub filter_mode: FilterMode,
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
            filter_mode: FilterMode::Splat,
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

    /// What is wrong with the image's size, checked before any film is allocated: a side of
    /// 0 or above [`MAX_IMAGE_SIDE`], or a rendered window of more than [`MAX_IMAGE_PIXELS`].
    pub fn size_error(&self) -> Option<String> {
        for (name, side) in [("width", self.width), ("height", self.height)] {
            if side == 0 || side > MAX_IMAGE_SIDE {
                return Some(format!(
                    "the image {name} must lie between 1 and {MAX_IMAGE_SIDE} pixels, not {side}"
                ));
            }
        }
        let [_, _, w, h] = self.window();
        let pixels = w as u64 * h as u64;
        (pixels > MAX_IMAGE_PIXELS).then(|| {
            format!(
                "the image has {pixels} pixels ({w} x {h}), more than the {MAX_IMAGE_PIXELS} one \
                 render may have: render it in pieces with a crop window"
            )
        })
    }
}

/// Everything about a render that is not the scene.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RenderSettings {
    pub image: ImageSettings,
    pub integrator: Integrator,
}

impl RenderSettings {
    /// The scene's camera for this image's size.
    pub fn camera(&self, scene: &Scene) -> Camera {
        Camera::new(&scene.camera, self.image.width, self.image.height)
    }

    /// The same image with `integrator` (an `aov` integrator's nested ones).
    pub fn with_integrator(&self, integrator: &Integrator) -> Self {
        RenderSettings {
            image: self.image,
            integrator: integrator.clone(),
        }
    }
}
