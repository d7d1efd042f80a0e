//! Rendering: every pixel's samples, traced in parallel over tiles, for a scene and its
//! render settings.
//!
//! Determinism: a pixel's value depends only on the scene and on (seed, pixel, sample index)
//! through [`crate::sampling::SampleRng`]; its samples are summed in index order by one thread. So the image is
//! bit-identical whatever the number of threads or the order in which tiles finish. Splatted
//! samples (a filter wider than a pixel) go into a block per tile, and the blocks are added in
//! tile order ([`SplatBlock`]), which keeps that.
//!
//! An `aov` integrator's channels ([`render_channels`]) are its nested integrators' renders
//! and first-hit passes through the same sample loop, three channels a pass, so they share
//! its sample positions, filter and determinism.
//!
//! The particle tracer ([`crate::integrators::ptracer`]) has no tiles: its particles are cut
//! into chunks of [`PARTICLE_CHUNK`], each with its own random stream (from the seed and the
//! chunk's index), whose splats are recorded and played back onto the film in chunk order,
//! a group of chunks at a time: the image is the same whatever the threads.

use crate::camera::Camera;
use crate::film::{ChannelImage, Image, ParticleFilm, SplatBlock};
use crate::geometry::Ray;
use crate::integrators::aov::first_hit_values;
use crate::integrators::path::{PathBatch, BATCH};
use crate::integrators::ptracer::ParticleTracer;
use crate::integrators::{
    AovIntegrator, Integrator, ParticleSettings, PathIntegrator, PathSettings, RayCounts,
    WhittedIntegrator,
};
use crate::sampling::{PixelSampler, SampleRng, Sampler, SamplerKind};
use crate::scene::Scene;
use crate::settings::RenderSettings;
use glam::Vec3;
use rayon::prelude::*;

/// Edge length of a square tile in pixels.
pub const TILE_SIZE: u32 = 16;

/// A rendered image and what it took.
#[derive(Clone, Debug)]
pub struct RenderOutput {
    pub image: Image,
    /// The variance of each pixel's mean (the sample variance / spp), for statistical tests.
    pub variance: Image,
    pub rays: RayCounts,
}

/// The number of tiles of a render (of chunks of particles, for the particle tracer), for
/// progress bars (an `aov` render's passes each count theirs).
pub fn tile_count(settings: &RenderSettings) -> u64 {
    if let Integrator::ParticleTracer(_) = settings.integrator {
        return particle_count(settings).div_ceil(PARTICLE_CHUNK);
    }
    let [_, _, w, h] = settings.image.window();
    let passes = match &settings.integrator {
        Integrator::Aov(aov) => aov.nested.len() + aov.first_hit_channel_count().div_ceil(3),
        _ => 1,
    };
    (w.div_ceil(TILE_SIZE) * h.div_ceil(TILE_SIZE)) as u64 * passes as u64
}

/// Particles per chunk of the particle tracer.
pub const PARTICLE_CHUNK: u64 = 4096;

/// Chunks traced in parallel before their splats go onto the film (in chunk order): bounds
/// the memory of the recorded splats (about 20 bytes each, a few per particle).
const PARTICLE_CHUNKS_AT_ONCE: usize = 32;

/// The particle tracer's number of particles: width x height x spp of the whole image, as
/// Mitsuba's `AdjointIntegrator` traces (a crop window receives its share).
pub fn particle_count(settings: &RenderSettings) -> u64 {
    let i = &settings.image;
    i.width as u64 * i.height as u64 * i.spp as u64
}

/// Distinguishes the particle tracer's random streams from the pixels' (a chunk's stream is
/// `SampleRng::new(seed ^ PARTICLE_STREAMS, chunk, chunk >> 32, 0)`).
const PARTICLE_STREAMS: u64 = 0x7074_7261_6365_7221;

/// Why `scene` cannot be rendered with `settings`, if it cannot: only the particle tracer
/// refuses some scenes ([`ParticleSettings::check`]). The scene formats and the command line
/// ask before rendering.
pub fn check(scene: &Scene, settings: &RenderSettings) -> Result<(), String> {
    match settings.integrator {
        Integrator::ParticleTracer(pt) => {
            pt.check(scene, &settings.camera(scene), settings.image.spp)
        }
        _ => Ok(()),
    }
}

/// Renders `scene` with `settings` on the current rayon thread pool, calling `on_tile` after
/// each finished tile (from any thread). The image of an `aov` integrator is its first nested
/// integrator's (black without one: its `R G B` channels); [`render_channels`] renders all of
/// its channels.
pub fn render(
    scene: &Scene,
    settings: &RenderSettings,
    on_tile: &(dyn Fn() + Sync),
) -> RenderOutput {
    let camera = settings.camera(scene);
    let (pixels, rays) = match &settings.integrator {
        &Integrator::Whitted(w) => match w.stack_bytes() {
            None => render_whitted(scene, settings, &camera, on_tile, w),
            Some(bytes) => on_deep_stacks(bytes, || {
                render_whitted(scene, settings, &camera, on_tile, w)
            }),
        },
        &Integrator::Path(path) => render_paths(scene, settings, &camera, on_tile, path),
        // direct light = two path segments, no Russian roulette
        &Integrator::Direct { hide_emitters } => render_paths(
            scene,
            settings,
            &camera,
            on_tile,
            PathSettings {
                max_depth: 2,
                rr_depth: u32::MAX,
                hide_emitters,
            },
        ),
        Integrator::Aov(aov) => match aov.nested.first() {
            Some(n) => return render(scene, &settings.with_integrator(&n.integrator), on_tile),
            None => {
                let [_, _, w, h] = settings.image.window();
                ((Image::new(w, h), Image::new(w, h)), RayCounts::default())
            }
        },
        &Integrator::ParticleTracer(pt) => {
            let (image, rays) = render_particles(scene, settings, &camera, on_tile, pt);
            let [_, _, w, h] = settings.image.window();
            ((image, Image::new(w, h)), rays)
        }
    };
    let (image, variance) = pixels;
    RenderOutput {
        image,
        variance,
        rays,
    }
}

/// Every pixel's mean and variance with the Whitted integrator `w`.
fn render_whitted(
    scene: &Scene,
    settings: &RenderSettings,
    camera: &Camera,
    on_tile: &(dyn Fn() + Sync),
    w: WhittedIntegrator,
) -> ((Image, Image), RayCounts) {
    render_samples(
        settings,
        camera,
        on_tile,
        || (),
        |_, rays, rngs, out, counts| {
            for ((ray, rng), out) in rays.iter().zip(rngs).zip(out) {
                *out = w.compute_color(scene, ray, rng, counts);
            }
        },
    )
}

/// Runs `work` on as many threads as the current pool has, each with a stack of `bytes`
/// (a deep Whitted recursion); on the current pool if the threads cannot be made.
fn on_deep_stacks<T: Send>(bytes: usize, work: impl FnOnce() -> T + Send) -> T {
    match rayon::ThreadPoolBuilder::new()
        .num_threads(rayon::current_num_threads())
        .stack_size(bytes)
        .build()
    {
        Ok(pool) => pool.install(work),
        Err(_) => work(),
    }
}

/// The channels of an `aov` render, in Mitsuba's order ([`AovIntegrator::channel_names`]),
/// and the rays it traced: each nested integrator rendered as it is alone (the same image bit
/// for bit), then the first-hit channels ([`first_hit_values`]) three at a time through the
/// sample loop of `render_samples` (the same sample positions, spp and filter as a render;
/// one camera ray per sample and pass). A settings' integrator that is not `aov` gives its
/// image as `R G B`.
pub fn render_channels(
    scene: &Scene,
    settings: &RenderSettings,
    on_tile: &(dyn Fn() + Sync),
) -> (ChannelImage, RayCounts) {
    let [_, _, w, h] = settings.image.window();
    let mut out = ChannelImage::new(w, h);
    let Integrator::Aov(aov) = &settings.integrator else {
        let r = render(scene, settings, on_tile);
        out.push_rgb("", &r.image);
        return (out, r.rays);
    };
    let mut rays = RayCounts::default();
    let nested: Vec<Image> = aov
        .nested
        .iter()
        .map(|n| {
            let r = render(scene, &settings.with_integrator(&n.integrator), on_tile);
            rays.add(&r.rays);
            r.image
        })
        .collect();
    let camera = settings.camera(scene);
    let channels = aov.first_hit_channels(scene);
    let mut planes: Vec<Vec<f32>> = Vec::with_capacity(channels.len());
    for three in channels.chunks(3) {
        let ((image, _), counts) = render_samples(
            settings,
            &camera,
            on_tile,
            || (),
            |_, rays, _, out, _| {
                for (ray, o) in rays.iter().zip(out) {
                    let mut v = [0.0; 3];
                    first_hit_values(scene, ray, three, &mut v);
                    *o = Vec3::from(v);
                }
            },
        );
        rays.add(&counts);
        for c in 0..three.len() {
            planes.push(image.pixels.iter().map(|p| p[c]).collect());
        }
    }
    assemble_channels(aov, &nested, planes, &mut out);
    (out, rays)
}

/// Puts the channels in Mitsuba's order: `R G B` (the first nested image, or black), each
/// nested integrator's colour and alpha, then the AOVs (`planes` holds the alphas, then the
/// AOVs' components, as [`AovIntegrator::first_hit_channels`] lists them).
fn assemble_channels(
    aov: &AovIntegrator,
    nested: &[Image],
    planes: Vec<Vec<f32>>,
    out: &mut ChannelImage,
) {
    let names = aov.channel_names();
    let mut names = names.into_iter();
    let mut planes = planes.into_iter();
    let black = Image::new(out.width, out.height);
    out.push_rgb("", nested.first().unwrap_or(&black));
    names.nth(2);
    for (n, image) in aov.nested.iter().zip(nested) {
        out.push_rgb(&format!("{}.", n.name), image);
        names.nth(2);
        out.push(
            names.next().expect("a name per channel"),
            planes.next().expect("an alpha"),
        );
    }
    for (name, plane) in names.zip(planes) {
        out.push(name, plane);
    }
}

/// The particle tracer's image of the settings' window (its variance is not estimated: the
/// render's variance image stays zero), with the rays it traced. The caller has checked the
/// scene with [`ParticleSettings::check`]; emitters it does not support start no paths.
fn render_particles(
    scene: &Scene,
    settings: &RenderSettings,
    camera: &Camera,
    on_tile: &(dyn Fn() + Sync),
    pt: ParticleSettings,
) -> (Image, RayCounts) {
    let image = &settings.image;
    let [wx, wy, w, h] = image.window();
    let mut film = ParticleFilm::new(wx as i32, wy as i32, w, h, image.filter);
    let mut rays = RayCounts::default();
    let total = particle_count(settings);
    if scene.emitters.is_empty() || total == 0 {
        return (film.develop(), rays);
    }
    let tracer = ParticleTracer {
        settings: pt,
        scene,
        camera,
        scale: 1.0 / image.spp as f32,
    };
    let chunks = total.div_ceil(PARTICLE_CHUNK);
    let seed = image.seed ^ PARTICLE_STREAMS;
    let mut first = 0u64;
    while first < chunks {
        let last = (first + PARTICLE_CHUNKS_AT_ONCE as u64).min(chunks);
        let recorded: Vec<(Vec<Splat>, RayCounts)> = (first..last)
            .into_par_iter()
            .map(|chunk| {
                let mut rng = SampleRng::new(seed, chunk as u32, (chunk >> 32) as u32, 0);
                let mut splats = Vec::new();
                let mut counts = RayCounts::default();
                let begin = chunk * PARTICLE_CHUNK;
                for _ in begin..(begin + PARTICLE_CHUNK).min(total) {
                    tracer.trace(&mut rng, &mut counts, &mut |pos, value| {
                        splats.push((pos, value))
                    });
                }
                on_tile();
                (splats, counts)
            })
            .collect();
        for (splats, counts) in &recorded {
            for &(pos, value) in splats {
                film.splat(pos, value);
            }
            rays.add(counts);
        }
        first = last;
    }
    (film.develop(), rays)
}

/// A connection of the particle tracer to the camera: where it lands and its value.
type Splat = ((f32, f32), Vec3);

/// Every pixel's mean and variance with the path tracer of `settings`, its samples traced
/// together (`PathIntegrator::radiance_batch`).
fn render_paths(
    scene: &Scene,
    settings: &RenderSettings,
    camera: &Camera,
    on_tile: &(dyn Fn() + Sync),
    path: PathSettings,
) -> ((Image, Image), RayCounts) {
    let p = PathIntegrator::new(path);
    render_samples(
        settings,
        camera,
        on_tile,
        PathBatch::new,
        |paths, rays, rngs, out, counts| p.radiance_batch(scene, paths, rays, rngs, out, counts),
    )
}

/// Every pixel's filtered mean and its variance, the radiance of up to [`BATCH`] samples at
/// once from `radiance` (with integrator working memory made by `scratch`, one per tile):
/// splatted through the filter ([`render_splatted`]) when the settings splat it, or each
/// sample in its own pixel ([`pixel_mean`]: the box filter, or filter importance sampling).
fn render_samples<S, R>(
    settings: &RenderSettings,
    camera: &Camera,
    on_tile: &(dyn Fn() + Sync),
    scratch: impl Fn() -> S + Sync,
    radiance: R,
) -> ((Image, Image), RayCounts)
where
    R: Fn(&mut S, &[Ray], &mut [Sampler], &mut [Vec3], &mut RayCounts) + Sync,
{
    let image = &settings.image;
    if image.filter.splats(image.filter_mode) {
        return render_splatted(settings, camera, on_tile, scratch, radiance);
    }
    render_tiles(
        settings,
        on_tile,
        || (SampleBatch::new(), scratch()),
        |(samples, memory), x, y, counts| {
            pixel_mean(
                settings,
                camera,
                samples,
                x,
                y,
                counts,
                |rays, rngs, out, counts| radiance(memory, rays, rngs, out, counts),
            )
        },
    )
}

/// The tiles of the settings' window: the top-left pixel of each, relative to the window, in
/// the fixed order in which their results are assembled.
fn tiles(settings: &RenderSettings) -> Vec<(u32, u32)> {
    let [_, _, w, h] = settings.image.window();
    let tiles_x = w.div_ceil(TILE_SIZE);
    (0..h.div_ceil(TILE_SIZE))
        .flat_map(|ty| (0..tiles_x).map(move |tx| (tx * TILE_SIZE, ty * TILE_SIZE)))
        .collect()
}

/// How many tiles are rendered in parallel before their blocks are added into the image (in
/// tile order): bounds the memory the blocks take.
const SPLAT_TILES_AT_ONCE: usize = 256;

/// The image splatted through the filter, as Mitsuba renders it: every sample of a pixel is
/// uniform over the pixel and adds its radiance, weighted by the filter, to every pixel the
/// filter reaches ([`SplatBlock`]). Each tile splats into its own block (the tile and a
/// border); the blocks are added in tile order, so the result does not depend on the thread
/// schedule.
fn render_splatted<S, R>(
    settings: &RenderSettings,
    camera: &Camera,
    on_tile: &(dyn Fn() + Sync),
    scratch: impl Fn() -> S + Sync,
    radiance: R,
) -> ((Image, Image), RayCounts)
where
    R: Fn(&mut S, &[Ray], &mut [Sampler], &mut [Vec3], &mut RayCounts) + Sync,
{
    let [wx, wy, w, h] = settings.image.window();
    let filter = settings.image.filter;
    let border = SplatBlock::border(filter);
    let mut film = SplatBlock::new(wx as i32, wy as i32, w, h, filter);
    let mut rays = RayCounts::default();
    for chunk in tiles(settings).chunks(SPLAT_TILES_AT_ONCE) {
        let blocks: Vec<(SplatBlock, RayCounts)> = chunk
            .par_iter()
            .map(|&(x0, y0)| {
                let (tw, th) = ((x0 + TILE_SIZE).min(w) - x0, (y0 + TILE_SIZE).min(h) - y0);
                let mut block = SplatBlock::new(
                    (wx + x0) as i32 - border as i32,
                    (wy + y0) as i32 - border as i32,
                    tw + 2 * border,
                    th + 2 * border,
                    filter,
                );
                let mut counts = RayCounts::default();
                let mut samples = SampleBatch::new();
                let mut memory = scratch();
                for y in y0..y0 + th {
                    for x in x0..x0 + tw {
                        pixel_splat(
                            settings,
                            camera,
                            &mut samples,
                            (wx + x, wy + y),
                            &mut block,
                            &mut counts,
                            |rays, rngs, out, counts| {
                                radiance(&mut memory, rays, rngs, out, counts)
                            },
                        );
                    }
                }
                on_tile();
                (block, counts)
            })
            .collect();
        for (block, counts) in &blocks {
            film.add(block);
            rays.add(counts);
        }
    }
    (film.develop(), rays)
}

/// Traces the samples of pixel (x, y), each uniform over the pixel (the pixel centre for one
/// stratified sample) as Mitsuba places them, and splats their radiance into `block`. A sample
/// that is NaN or infinite is dropped and counted in `counts.dropped`.
fn pixel_splat(
    settings: &RenderSettings,
    camera: &Camera,
    samples: &mut SampleBatch,
    (x, y): (u32, u32),
    block: &mut SplatBlock,
    counts: &mut RayCounts,
    mut radiance: impl FnMut(&[Ray], &mut [Sampler], &mut [Vec3], &mut RayCounts),
) {
    let image = &settings.image;
    let spp = image.spp;
    let pixel = PixelSampler::new(image.sampler, image.seed, x, y, spp);
    let centre_only = spp == 1 && image.sampler == SamplerKind::Stratified;
    let SampleBatch {
        rays,
        rngs,
        radiance: l,
        positions,
    } = samples;
    for first in (0..spp).step_by(BATCH) {
        let n = (spp - first).min(BATCH as u32) as usize;
        for i in 0..n {
            let rng = &mut rngs[i];
            *rng = pixel.sample(first + i as u32);
            let u = rng.next_2d();
            let (dx, dy) = if centre_only { (0.5, 0.5) } else { u };
            positions[i] = (x as f32 + dx, y as f32 + dy);
            let lens = if camera.needs_lens_sample() {
                rng.next_2d()
            } else {
                (0.5, 0.5)
            };
            rays[i] = camera.sample_ray(positions[i].0, positions[i].1, lens);
        }
        counts.camera += n as u64;
        radiance(&rays[..n], &mut rngs[..n], &mut l[..n], counts);
        for (l, &pos) in l[..n].iter().zip(&positions[..n]) {
            if l.is_finite() {
                block.put(pos, *l);
            } else {
                counts.dropped += 1;
            }
        }
    }
}

/// Runs `pixel` for every pixel of the settings' window, tile by tile in parallel, and
/// assembles the image in a fixed order. Each tile's pixels share working memory made by
/// `scratch` (whatever a pixel leaves in it must not change the next pixel's value).
fn render_tiles<S, F, P>(
    settings: &RenderSettings,
    on_tile: &(dyn Fn() + Sync),
    scratch: impl Fn() -> S + Sync,
    pixel: F,
) -> (P::Images, RayCounts)
where
    F: Fn(&mut S, u32, u32, &mut RayCounts) -> P + Sync,
    P: PixelValue,
{
    let [wx, wy, w, h] = settings.image.window();
    let tiles = tiles(settings);
    let rendered: Vec<(Vec<P>, RayCounts)> = tiles
        .par_iter()
        .map(|&(x0, y0)| {
            let mut counts = RayCounts::default();
            let mut memory = scratch();
            let mut pixels = Vec::with_capacity((TILE_SIZE * TILE_SIZE) as usize);
            for y in y0..(y0 + TILE_SIZE).min(h) {
                for x in x0..(x0 + TILE_SIZE).min(w) {
                    pixels.push(pixel(&mut memory, wx + x, wy + y, &mut counts));
                }
            }
            on_tile();
            (pixels, counts)
        })
        .collect();
    let mut images = P::images(w, h);
    let mut rays = RayCounts::default();
    for (&(x0, y0), (pixels, counts)) in tiles.iter().zip(&rendered) {
        rays.add(counts);
        let tw = (x0 + TILE_SIZE).min(w) - x0;
        for (i, p) in pixels.iter().enumerate() {
            p.store(&mut images, x0 + i as u32 % tw, y0 + i as u32 / tw);
        }
    }
    (images, rays)
}

/// What a pixel computes: a colour (AOVs), or a mean with its variance (renders).
trait PixelValue: Send + Sync {
    type Images;
    fn images(w: u32, h: u32) -> Self::Images;
    fn store(&self, images: &mut Self::Images, x: u32, y: u32);
}

impl PixelValue for Vec3 {
    type Images = Image;
    fn images(w: u32, h: u32) -> Image {
        Image::new(w, h)
    }
    fn store(&self, image: &mut Image, x: u32, y: u32) {
        image.set(x, y, *self);
    }
}

impl PixelValue for (Vec3, Vec3) {
    type Images = (Image, Image);
    fn images(w: u32, h: u32) -> (Image, Image) {
        (Image::new(w, h), Image::new(w, h))
    }
    fn store(&self, images: &mut (Image, Image), x: u32, y: u32) {
        images.0.set(x, y, self.0);
        images.1.set(x, y, self.1);
    }
}

/// The samples of a pixel traced together: their camera rays, random numbers and radiance.
/// Working memory that a tile's pixels share, as `PathBatch` is: made afresh for each pixel,
/// the two took 5% of the dragon's render at 16 samples a pixel (`bench/ab.py render 4`).
struct SampleBatch {
    rays: [Ray; BATCH],
    rngs: [Sampler; BATCH],
    radiance: [Vec3; BATCH],
    /// The film positions of the samples, when they are splatted.
    positions: [(f32, f32); BATCH],
}

impl SampleBatch {
    fn new() -> Box<Self> {
        Box::new(SampleBatch {
            rays: [Ray::new(Vec3::ZERO, Vec3::Z); BATCH],
            rngs: [Sampler::new(SamplerKind::Independent, 0, 0, 0, 0, 1); BATCH],
            radiance: [Vec3::ZERO; BATCH],
            positions: [(0.0, 0.0); BATCH],
        })
    }
}

/// The filtered mean of the pixel's samples and the variance of that mean: each sample's
/// position comes from the sampler and the pixel filter, its radiance from `radiance`, which
/// takes up to [`BATCH`] samples at once (their camera rays and random numbers, and where to
/// write their radiance), with `samples` to keep them in. A sample that is NaN or infinite
/// is dropped (it counts as zero) and counted in `counts.dropped`. The sums run in sample
/// order, so the result does not depend on how the samples are grouped.
fn pixel_mean(
    settings: &RenderSettings,
    camera: &Camera,
    samples: &mut SampleBatch,
    x: u32,
    y: u32,
    counts: &mut RayCounts,
    mut radiance: impl FnMut(&[Ray], &mut [Sampler], &mut [Vec3], &mut RayCounts),
) -> (Vec3, Vec3) {
    let image = &settings.image;
    let spp = image.spp;
    let pixel = PixelSampler::new(image.sampler, image.seed, x, y, spp);
    let centre_only = spp == 1 && image.sampler == SamplerKind::Stratified;
    let mut sum = Vec3::ZERO;
    let mut sum_sq = Vec3::ZERO;
    let SampleBatch {
        rays,
        rngs,
        radiance: l,
        ..
    } = samples;
    for first in (0..spp).step_by(BATCH) {
        let n = (spp - first).min(BATCH as u32) as usize;
        for (i, (ray, rng)) in rays.iter_mut().zip(rngs.iter_mut()).take(n).enumerate() {
            *rng = pixel.sample(first + i as u32);
            let u = rng.next_2d();
            // one stratified sample goes through the pixel centre, whatever the filter
            let (dx, dy) = if centre_only {
                (0.5, 0.5)
            } else {
                image.filter.place(u)
            };
            // a lens draws its numbers after the film position's; the others draw none
            let lens = if camera.needs_lens_sample() {
                rng.next_2d()
            } else {
                (0.5, 0.5)
            };
            *ray = camera.sample_ray(x as f32 + dx, y as f32 + dy, lens);
        }
        counts.camera += n as u64;
        radiance(&rays[..n], &mut rngs[..n], &mut l[..n], counts);
        for l in &l[..n] {
            if l.is_finite() {
                sum += *l;
                sum_sq += *l * *l;
            } else {
                counts.dropped += 1;
            }
        }
    }
    let n = spp as f32;
    let mean = sum / n;
    let variance = if spp > 1 {
        ((sum_sq - sum * mean) / (n - 1.0)).max(Vec3::ZERO) / n
    } else {
        Vec3::ZERO
    };
    (mean, variance)
}

/// The first-hit quantities `snell render --aov` writes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Aov {
    /// World position xyz of the first hit.
    Position,
    /// Geometric normal xyz (on the shape's front side, not turned towards the camera).
    Normal,
    /// Distance from the camera origin, in all three channels.
    Distance,
    /// Distance along the viewing direction, in all three channels.
    Depth,
    /// The diffuse reflectance of the surface.
    Albedo,
}

impl Aov {
    pub fn by_name(name: &str) -> Option<Self> {
        Some(match name {
            "position" => Aov::Position,
            "normal" => Aov::Normal,
            "distance" => Aov::Distance,
            "depth" => Aov::Depth,
            "albedo" => Aov::Albedo,
            _ => return None,
        })
    }

    pub const NAMES: &'static str = "position, normal, distance, depth, albedo";
}

/// One ray through each pixel centre, writing `aov` of its first hit (0 for a miss).
pub fn render_aov(scene: &Scene, settings: &RenderSettings, aov: Aov) -> Image {
    let camera = settings.camera(scene);
    let forward = scene.camera.forward;
    render_tiles(
        settings,
        &|| {},
        || (),
        |_, x, y, counts| {
            let ray = camera.ray(x as f32 + 0.5, y as f32 + 0.5);
            counts.camera += 1;
            let Some(hit) = scene.intersect(&ray) else {
                return Vec3::ZERO;
            };
            match aov {
                Aov::Position => hit.point,
                Aov::Normal => hit.geo_normal,
                Aov::Distance => Vec3::splat((hit.point - ray.origin).length()),
                Aov::Depth => Vec3::splat((hit.point - ray.origin).dot(forward)),
                Aov::Albedo => {
                    let front = hit.front_facing(ray.dir);
                    let wo = -ray.dir.normalize();
                    let (bsdf, _, _) =
                        scene.materials[hit.material as usize].at(&hit, &scene.shapes, front, wo);
                    bsdf.diffuse_reflectance()
                }
            }
        },
    )
    .0
}
