//! Rendering: every pixel's samples, traced in parallel over tiles.
//!
//! Determinism: a pixel's value depends only on the scene and on (seed, pixel, sample index)
//! through [`SampleRng`]; its samples are summed in index order by one thread. So the image is
//! bit-identical whatever the number of threads or the order in which tiles finish.

use crate::film::Image;
use crate::integrators::{Integrator, RayCounts};
use crate::sampling::{pixel_sample_offset, SampleRng};
use crate::scene::Scene;
use glam::Vec3;
use rayon::prelude::*;

/// Edge length of a square tile in pixels.
pub const TILE_SIZE: u32 = 16;

/// A rendered image and what it took.
#[derive(Clone, Debug)]
pub struct RenderOutput {
    pub image: Image,
    pub rays: RayCounts,
}

/// The number of tiles of a render, for progress bars.
pub fn tile_count(scene: &Scene) -> u64 {
    let w = scene.image.width.div_ceil(TILE_SIZE) as u64;
    let h = scene.image.height.div_ceil(TILE_SIZE) as u64;
    w * h
}

/// Renders `scene` on the current rayon thread pool, calling `on_tile` after each finished
/// tile (from any thread).
pub fn render(scene: &Scene, on_tile: &(dyn Fn() + Sync)) -> RenderOutput {
    let (w, h) = (scene.image.width, scene.image.height);
    let tiles_x = w.div_ceil(TILE_SIZE);
    let tiles: Vec<(u32, u32)> = (0..h.div_ceil(TILE_SIZE))
        .flat_map(|ty| (0..tiles_x).map(move |tx| (tx, ty)))
        .collect();
    let camera = scene.pinhole_camera();
    let rendered: Vec<(Vec<Vec3>, RayCounts)> = tiles
        .par_iter()
        .map(|&(tx, ty)| {
            let mut counts = RayCounts::default();
            let x0 = tx * TILE_SIZE;
            let y0 = ty * TILE_SIZE;
            let mut pixels = Vec::with_capacity((TILE_SIZE * TILE_SIZE) as usize);
            for y in y0..(y0 + TILE_SIZE).min(h) {
                for x in x0..(x0 + TILE_SIZE).min(w) {
                    pixels.push(render_pixel(scene, &camera, x, y, &mut counts));
                }
            }
            on_tile();
            (pixels, counts)
        })
        .collect();
    let mut image = Image::new(w, h);
    let mut rays = RayCounts::default();
    for (&(tx, ty), (pixels, counts)) in tiles.iter().zip(&rendered) {
        rays.add(counts);
        let x0 = tx * TILE_SIZE;
        let y0 = ty * TILE_SIZE;
        let tw = (x0 + TILE_SIZE).min(w) - x0;
        for (i, p) in pixels.iter().enumerate() {
            let (x, y) = (x0 + i as u32 % tw, y0 + i as u32 / tw);
            image.set(x, y, *p);
        }
    }
    RenderOutput { image, rays }
}

/// The box-filtered mean of the pixel's samples.
fn render_pixel(
    scene: &Scene,
    camera: &crate::camera::PinholeCamera,
    x: u32,
    y: u32,
    counts: &mut RayCounts,
) -> Vec3 {
    let spp = scene.image.spp;
    let seed = scene.image.seed;
    let pixel_key = {
        let mut r = SampleRng::new(seed, x, y, u32::MAX);
        ((r.next_u32() as u64) << 32) | r.next_u32() as u64
    };
    let mut sum = Vec3::ZERO;
    for s in 0..spp {
        let mut rng = SampleRng::new(seed, x, y, s);
        let (dx, dy) = pixel_sample_offset(s, spp, pixel_key, &mut rng);
        let ray = camera.ray(x as f32 + dx, y as f32 + dy);
        counts.camera += 1;
        sum += match &scene.integrator {
            Integrator::Whitted(w) => w.compute_color(scene, &ray, counts),
        };
    }
    sum / spp as f32
}
