//! Rendering: every pixel's samples, traced in parallel over tiles, for a scene and its
//! render settings, into exact sums ([`crate::film::FilmSums`]).
//!
//! A render is a range of sample indices of every pixel: [`render_range`] traces the samples
//! `a..b` and returns their sums, one layer for each image the integrator makes (one, or an
//! `aov` integrator's passes). A sample's value depends only on the scene and on (seed, pixel,
//! sample index, spp) through [`crate::sampling::SampleRng`], and the sums are fixed-point
//! integers whose addition is exact. So the sums of any ranges that cover `0..spp` once add
//! up to the same bits, whatever the ranges, the tiles, the passes or the threads: the image
//! of one uninterrupted render equals the one rendered in passes, resumed, or split into the
//! shards of a render farm and merged ([`crate::film::part`]). The rule, in the docs
//! (docs/render-farm.md): *a pixel's sums are the exact integer sums of its samples'
//! fixed-point contributions; the image is developed from them once, at the end.*
//!
//! [`render_passes`] renders a range in passes, between which it can stop (Ctrl-C, a time
//! limit) with every finished pass kept, and save a checkpoint.
//!
//! An `aov` integrator's channels are its nested integrators' renders and first-hit passes
//! through the same sample loop, three channels a layer, so they share its sample positions,
//! filter and determinism ([`output_channels`] says which layer each output channel comes from).
//!
//! The particle tracer ([`crate::integrators::ptracer`]) has no tiles: each sample index
//! traces width x height particles of the whole image, cut into chunks of [`PARTICLE_CHUNK`],
//! each with its own random stream (from the seed, the sample index and the chunk's index).

use crate::camera::Camera;
use crate::film::{ChannelImage, FilmSums, Image, OutputChannels, SplatScratch, SumKind};
use crate::geometry::Ray;
use crate::integrators::aov::first_hit_values;
use crate::integrators::path::{PathBatch, BATCH};
use crate::integrators::ptracer::ParticleTracer;
use crate::integrators::{
    Integrator, ParticleSettings, PathIntegrator, PathSettings, RayCounts, WhittedIntegrator,
};
use crate::sampling::{PixelSampler, SampleRng, Sampler, SamplerKind};
use crate::scene::Scene;
use crate::settings::RenderSettings;
use glam::Vec3;
use rayon::prelude::*;
use std::ops::Range;
use std::time::Instant;

/// Edge length of a square tile in pixels.
pub const TILE_SIZE: u32 = 16;

/// A rendered image and what it took.
#[derive(Clone, Debug)]
pub struct RenderOutput {
    pub image: Image,
    /// The variance of each pixel's estimate (for the mean: the sample variance / spp), for
    /// statistical tests.
    pub variance: Image,
    pub rays: RayCounts,
}

/// The number of tiles of one pass over every layer of a render (of chunks of particles of
/// one sample index, for the particle tracer), for progress bars.
pub fn tile_count(settings: &RenderSettings) -> u64 {
    if let Integrator::ParticleTracer(_) = settings.integrator {
        return particles_per_sample(settings).div_ceil(PARTICLE_CHUNK);
    }
    let [_, _, w, h] = settings.image.window();
    let layers = match &settings.integrator {
        Integrator::Aov(aov) => aov.nested.len() + aov.first_hit_channel_count().div_ceil(3),
        _ => 1,
    };
    (w.div_ceil(TILE_SIZE) * h.div_ceil(TILE_SIZE)) as u64 * layers as u64
}

/// Particles per chunk of the particle tracer.
pub const PARTICLE_CHUNK: u64 = 4096;

/// Chunks traced in parallel before their splats go onto the film: bounds the memory of the
/// recorded splats (about 20 bytes each, a few per particle).
const PARTICLE_CHUNKS_AT_ONCE: usize = 32;

/// The particle tracer's particles for one sample index: width x height of the whole image,
/// as Mitsuba's `AdjointIntegrator` traces width x height x spp in all (a crop window
/// receives its share).
pub fn particles_per_sample(settings: &RenderSettings) -> u64 {
    let i = &settings.image;
    i.width as u64 * i.height as u64
}

/// Distinguishes the particle tracer's random streams from the pixels' (chunk j of sample
/// index s draws from `SampleRng::new(seed ^ PARTICLE_STREAMS, j, s, 0)`).
const PARTICLE_STREAMS: u64 = 0x7074_7261_6365_7221;

/// Why `scene` cannot be rendered with `settings`, if it cannot: only the particle tracer
/// refuses some scenes ([`ParticleSettings::check`]). The scene formats and the command line
/// ask before rendering.
pub fn check(scene: &Scene, settings: &RenderSettings) -> Result<(), String> {
    let [_, _, w, h] = settings.image.window();
    crate::params::limits::check_memory(
        memory_needed(settings),
        &format!("a render of {w} x {h} pixels"),
        "render it in pieces (--crop or --shard, docs/render-farm.md), or on a larger machine",
    )?;
    match settings.integrator {
        Integrator::ParticleTracer(pt) => {
            pt.check(scene, &settings.camera(scene), settings.image.spp)
        }
        _ => Ok(()),
    }
}

/// About how many bytes a render of `settings` holds at once: each layer's sums twice (the
/// passes' total and the pass being rendered, 16 bytes a sum) and, per layer, the developed
/// image and variance (24 bytes a pixel) with the output's copy (16). At 4096 x 4096 this
/// says 4.1 GiB; `/usr/bin/time -f %M target/release/snell render scenes/lecture.toml --width
/// 4096 --height 4096 --spp 1 -o out.png` measured 3.5 GiB resident (2026-12-24).
pub fn memory_needed(settings: &RenderSettings) -> u64 {
    let [_, _, w, h] = settings.image.window();
    let pixels = w as u64 * h as u64;
    layer_kinds(settings)
        .iter()
        .map(|(kind, [_, _, lw, lh])| {
            let sums = *lw as u64 * *lh as u64 * kind.quantities() as u64 * 16;
            2 * sums + pixels * (24 + 16)
        })
        .sum()
}

/// The sums of a range of sample indices of every pixel, one layer for each image of the
/// integrator, and the rays they took.
#[derive(Clone, Debug)]
pub struct Accumulation {
    pub layers: Vec<FilmSums>,
    /// The sample indices summed: `start..end` of every pixel.
    pub samples: Range<u32>,
    pub rays: RayCounts,
}

impl Accumulation {
    /// No samples yet, starting at sample index `start`, with the layers `settings` makes.
    pub fn empty(settings: &RenderSettings, start: u32) -> Self {
        let layers = layer_kinds(settings)
            .into_iter()
            .map(|(kind, region)| {
                let [x, y, w, h] = region;
                FilmSums::new(kind, x as i32, y as i32, w, h, settings.image.filter)
            })
            .collect();
        Accumulation {
            layers,
            samples: start..start,
            rays: RayCounts::default(),
        }
    }

    /// Adds the sums of the samples that follow this accumulation's (`next.samples.start`
    /// must be `self.samples.end`).
    pub fn append(&mut self, next: &Accumulation) {
        assert_eq!(next.samples.start, self.samples.end, "consecutive ranges");
        assert_eq!(next.layers.len(), self.layers.len());
        for (a, b) in self.layers.iter_mut().zip(&next.layers) {
            a.add(b);
        }
        self.samples.end = next.samples.end;
        self.rays.add(&next.rays);
    }

    /// Every layer's image and variance over the settings' window.
    pub fn develop(&self, settings: &RenderSettings) -> Vec<(Image, Image)> {
        let n = self.samples.len() as u32;
        let window = settings.image.window();
        self.layers
            .iter()
            .map(|l| l.develop(window, n, settings.image.spp))
            .collect()
    }

    /// The render's image (an `aov` integrator's: its first nested integrator's, black
    /// without one).
    pub fn output(&self, settings: &RenderSettings) -> RenderOutput {
        let developed = self.develop(settings);
        let [_, _, w, h] = settings.image.window();
        let (image, variance) = match (&settings.integrator, developed.into_iter().next()) {
            (Integrator::Aov(aov), _) if aov.nested.is_empty() => {
                (Image::new(w, h), Image::new(w, h))
            }
            (_, Some(first)) => first,
            (_, None) => (Image::new(w, h), Image::new(w, h)),
        };
        RenderOutput {
            image,
            variance,
            rays: self.rays,
        }
    }
}

/// The kind and the region (image pixels: x, y, width, height) of each layer's sums: the
/// window, and for splatted samples a border as wide as the filter reaches beyond it (inside
/// the image), so that the sums of abutting crop windows add up to the whole image's.
pub fn layer_kinds(settings: &RenderSettings) -> Vec<(SumKind, [u32; 4])> {
    let image = &settings.image;
    let samples = SumKind::of_samples(image.filter, image.filter_mode);
    let [wx, wy, w, h] = image.window();
    let region = |kind: SumKind| {
        if kind != SumKind::Weighted {
            return [wx, wy, w, h];
        }
        let b = FilmSums::border(image.filter);
        let (x0, y0) = (wx.saturating_sub(b), wy.saturating_sub(b));
        let x1 = (wx + w + b).min(image.width);
        let y1 = (wy + h + b).min(image.height);
        [x0, y0, x1 - x0, y1 - y0]
    };
    let count = match &settings.integrator {
        Integrator::ParticleTracer(_) => return vec![(SumKind::Total, region(SumKind::Total))],
        Integrator::Aov(aov) => aov.nested.len() + aov.first_hit_channel_count().div_ceil(3),
        _ => 1,
    };
    vec![(samples, region(samples)); count]
}

/// Renders `scene` with `settings` on the current rayon thread pool, all its samples at once,
/// calling `on_tile` after each finished tile (from any thread). The image of an `aov`
/// integrator is its first nested integrator's (black without one: its `R G B` channels);
/// [`render_channels`] renders all of its channels.
pub fn render(
    scene: &Scene,
    settings: &RenderSettings,
    on_tile: &(dyn Fn() + Sync),
) -> RenderOutput {
    render_range(scene, settings, 0..settings.image.spp, on_tile).output(settings)
}

/// The sums of the samples `samples` of every pixel (`0..spp` is the whole render), on the
/// current rayon thread pool, calling `on_tile` after each finished tile.
pub fn render_range(
    scene: &Scene,
    settings: &RenderSettings,
    samples: Range<u32>,
    on_tile: &(dyn Fn() + Sync),
) -> Accumulation {
    let camera = settings.camera(scene);
    let mut rays = RayCounts::default();
    let mut layers = Vec::new();
    let mut push = |(sums, counts): (FilmSums, RayCounts)| {
        layers.push(sums);
        rays.add(&counts);
    };
    let range = samples.clone();
    match &settings.integrator {
        &Integrator::Whitted(w) => push(match w.stack_bytes() {
            None => render_whitted(scene, settings, &camera, range, on_tile, w),
            Some(bytes) => on_deep_stacks(bytes, || {
                render_whitted(scene, settings, &camera, range, on_tile, w)
            }),
        }),
        &Integrator::Path(path) => {
            push(render_paths(scene, settings, &camera, range, on_tile, path))
        }
        // direct light = two path segments, no Russian roulette
        &Integrator::Direct { hide_emitters } => push(render_paths(
            scene,
            settings,
            &camera,
            range,
            on_tile,
            PathSettings {
                max_depth: 2,
                rr_depth: u32::MAX,
                hide_emitters,
            },
        )),
        Integrator::Aov(aov) => {
            for n in &aov.nested {
                let nested = settings.with_integrator(&n.integrator);
                let mut a = render_range(scene, &nested, range.clone(), on_tile);
                push((a.layers.swap_remove(0), a.rays));
            }
            let channels = aov.first_hit_channels(scene);
            for three in channels.chunks(3) {
                push(render_samples(
                    settings,
                    &camera,
                    range.clone(),
                    on_tile,
                    || (),
                    |_, rays, _, out, _| {
                        for (ray, o) in rays.iter().zip(out) {
                            let mut v = [0.0; 3];
                            first_hit_values(scene, ray, three, &mut v);
                            *o = Vec3::from(v);
                        }
                    },
                ));
            }
        }
        &Integrator::ParticleTracer(pt) => push(render_particles(
            scene, settings, &camera, range, on_tile, pt,
        )),
    }
    Accumulation {
        layers,
        samples,
        rays,
    }
}

/// How long a pass of [`render_passes`] should take: long enough that the passes cost
/// nothing (a pass waits for its slowest tile), short enough that a stop waits little.
pub const PASS_SECONDS: f64 = 2.0;

/// Renders the samples `acc.samples.end..end` of every pixel into `acc`, in passes of whole
/// sample indices (the first of one sample, the next sized to take about [`PASS_SECONDS`]).
/// Before each pass it asks `stop`; after each, it calls `after_pass` with the accumulation so
/// far. `on_tile(n)` is called after each tile of a pass of `n` samples. The result is the
/// same bits as one [`render_range`] of the whole range.
///
/// `pass_samples` fixes the passes' length instead (benchmarks under an instruction counter,
/// which runs far slower than the machine, and tests).
#[allow(clippy::too_many_arguments)]
pub fn render_passes(
    scene: &Scene,
    settings: &RenderSettings,
    acc: &mut Accumulation,
    end: u32,
    pass_samples: Option<u32>,
    stop: &dyn Fn() -> bool,
    on_tile: &(dyn Fn(u32) + Sync),
    after_pass: &mut dyn FnMut(&Accumulation),
) {
    let mut length = pass_samples.unwrap_or(1).max(1);
    while acc.samples.end < end && !stop() {
        let start = acc.samples.end;
        let pass = start..start.saturating_add(length).min(end);
        let n = pass.len() as u32;
        let began = Instant::now();
        // a tile of a pass of n samples is n samples of its pixels; a chunk of the particle
        // tracer is one sample's particles
        let per_unit = match settings.integrator {
            Integrator::ParticleTracer(_) => 1,
            _ => n,
        };
        let next = render_range(scene, settings, pass, &|| on_tile(per_unit));
        acc.append(&next);
        after_pass(acc);
        if pass_samples.is_some() {
            continue;
        }
        let per_sample = began.elapsed().as_secs_f64() / n as f64;
        let wanted = (PASS_SECONDS / per_sample.max(1e-9)).clamp(1.0, 4.0 * n as f64);
        length = wanted as u32;
    }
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

/// The channels of `settings`' render of `scene`, in Mitsuba's order
/// ([`crate::integrators::AovIntegrator::channel_names`]): `R G B` (the first nested
/// image, or black), each nested integrator's colour and alpha, then the AOVs. The
/// first-hit layers (after the nested ones) hold the alphas, then the AOVs' components,
/// as [`crate::integrators::AovIntegrator::first_hit_channels`] lists them.
pub fn output_channels(scene: &Scene, settings: &RenderSettings) -> OutputChannels {
    let rgb = |prefix: &str, layer: Option<usize>| {
        ["R", "G", "B"]
            .into_iter()
            .enumerate()
            .map(|(c, s)| (format!("{prefix}{s}"), layer.map(|l| (l, c))))
            .collect::<Vec<_>>()
    };
    let Integrator::Aov(aov) = &settings.integrator else {
        return OutputChannels::rgb();
    };
    let nested = aov.nested.len();
    let mut channels = rgb("", (nested > 0).then_some(0));
    let names = aov.channel_names();
    let mut names = names.into_iter().skip(3);
    // the first-hit planes, in order: plane k is component k % 3 of layer nested + k / 3
    let plane = |k: usize| Some((nested + k / 3, k % 3));
    let mut k = 0;
    for (i, n) in aov.nested.iter().enumerate() {
        channels.extend(rgb(&format!("{}.", n.name), Some(i)));
        names.nth(2);
        channels.push((names.next().expect("a name per channel"), plane(k)));
        k += 1;
    }
    let planes = aov.first_hit_channels(scene).len();
    for name in names {
        if k >= planes {
            break;
        }
        channels.push((name, plane(k)));
        k += 1;
    }
    OutputChannels {
        named: true,
        channels,
    }
}

/// The channels of an `aov` render, in Mitsuba's order ([`output_channels`]), and the
/// rays it traced: each nested integrator rendered as it is alone (the same image bit for
/// bit), then the first-hit channels ([`first_hit_values`]) three at a time through the sample
/// loop (the same sample positions, spp and filter as a render; one camera ray per sample and
/// pass). A settings' integrator that is not `aov` gives its image as `R G B`.
pub fn render_channels(
    scene: &Scene,
    settings: &RenderSettings,
    on_tile: &(dyn Fn() + Sync),
) -> (ChannelImage, RayCounts) {
    let acc = render_range(scene, settings, 0..settings.image.spp, on_tile);
    let [_, _, w, h] = settings.image.window();
    let layers = acc.develop(settings);
    let images: Vec<Image> = layers.into_iter().map(|(image, _)| image).collect();
    (
        output_channels(scene, settings).assemble(&images, w, h),
        acc.rays,
    )
}

/// Every pixel's sums with the Whitted integrator `w`.
fn render_whitted(
    scene: &Scene,
    settings: &RenderSettings,
    camera: &Camera,
    samples: Range<u32>,
    on_tile: &(dyn Fn() + Sync),
    w: WhittedIntegrator,
) -> (FilmSums, RayCounts) {
    render_samples(
        settings,
        camera,
        samples,
        on_tile,
        || (),
        |_, rays, rngs, out, counts| {
            for ((ray, rng), out) in rays.iter().zip(rngs).zip(out) {
                *out = w.compute_color(scene, ray, rng, counts);
            }
        },
    )
}

/// The particle tracer's sums of the settings' window for the sample indices `samples`
/// (each splat carries 1/spp: [`FilmSums::develop`] scales a part of the samples up), with the
/// rays it traced. The caller has checked the scene with [`ParticleSettings::check`];
/// emitters it does not support start no paths.
fn render_particles(
    scene: &Scene,
    settings: &RenderSettings,
    camera: &Camera,
    samples: Range<u32>,
    on_tile: &(dyn Fn() + Sync),
    pt: ParticleSettings,
) -> (FilmSums, RayCounts) {
    let image = &settings.image;
    let [(kind, [x, y, w, h])] = layer_kinds(settings)[..] else {
        unreachable!("one layer")
    };
    let mut film = FilmSums::new(kind, x as i32, y as i32, w, h, image.filter);
    let mut rays = RayCounts::default();
    let per_sample = particles_per_sample(settings);
    if scene.emitters.is_empty() || per_sample == 0 || samples.is_empty() {
        return (film, rays);
    }
    let tracer = ParticleTracer {
        settings: pt,
        scene,
        camera,
        scale: 1.0 / image.spp as f32,
    };
    let chunks_per_sample = per_sample.div_ceil(PARTICLE_CHUNK);
    let chunks: Vec<(u32, u64)> = samples
        .flat_map(|s| (0..chunks_per_sample).map(move |j| (s, j)))
        .collect();
    let seed = image.seed ^ PARTICLE_STREAMS;
    for group in chunks.chunks(PARTICLE_CHUNKS_AT_ONCE) {
        let recorded: Vec<(Vec<Splat>, RayCounts)> = group
            .par_iter()
            .map(|&(s, chunk)| {
                let mut rng = SampleRng::new(seed, chunk as u32, s, (chunk >> 32) as u32);
                let mut splats = Vec::new();
                let mut counts = RayCounts::default();
                let begin = chunk * PARTICLE_CHUNK;
                for _ in begin..(begin + PARTICLE_CHUNK).min(per_sample) {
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
                if value.is_finite() {
                    film.splat_total(pos, value);
                } else {
                    rays.dropped += 1;
                }
            }
            rays.add(counts);
        }
    }
    (film, rays)
}

/// A connection of the particle tracer to the camera: where it lands and its value.
type Splat = ((f32, f32), Vec3);

/// Every pixel's sums with the path tracer of `settings`, its samples traced together
/// (`PathIntegrator::radiance_batch`).
fn render_paths(
    scene: &Scene,
    settings: &RenderSettings,
    camera: &Camera,
    samples: Range<u32>,
    on_tile: &(dyn Fn() + Sync),
    path: PathSettings,
) -> (FilmSums, RayCounts) {
    let p = PathIntegrator::new(path);
    render_samples(
        settings,
        camera,
        samples,
        on_tile,
        PathBatch::new,
        |paths, rays, rngs, out, counts| p.radiance_batch(scene, paths, rays, rngs, out, counts),
    )
}

/// The tiles of the settings' window, each `[x0, y0, width, height]` in image pixels: the
/// image's grid of [`TILE_SIZE`] squares, cut to the window. On the image's grid, not the
/// window's, so that a crop on that grid has the same tiles as the whole image (the unit of
/// a splatted render's `f32` sums: [`crate::film::SplatScratch`]).
fn tiles(settings: &RenderSettings) -> Vec<[u32; 4]> {
    let [wx, wy, w, h] = settings.image.window();
    let cuts = |start: u32, len: u32| {
        let mut v = Vec::new();
        let mut a = start;
        while a < start + len {
            let b = ((a / TILE_SIZE + 1) * TILE_SIZE).min(start + len);
            v.push((a, b - a));
            a = b;
        }
        v
    };
    let columns = cuts(wx, w);
    cuts(wy, h)
        .into_iter()
        .flat_map(|(y, th)| columns.iter().map(move |&(x, tw)| [x, y, tw, th]))
        .collect()
}

/// Whether the crop `[x, y, w, h]` of the window `window` lies on the image's grid of tiles
/// (each edge a multiple of [`TILE_SIZE`], or the window's edge, or the image's): the crops
/// whose parts merge exactly into the whole image when the samples are splatted.
pub fn crop_on_tile_grid(crop: [u32; 4], window: [u32; 4]) -> bool {
    let [x, y, w, h] = crop;
    let [wx, wy, ww, wh] = window;
    let ok =
        |edge: u32, lo: u32, hi: u32| edge.is_multiple_of(TILE_SIZE) || edge == lo || edge == hi;
    ok(x, wx, wx + ww) && ok(x + w, wx, wx + ww) && ok(y, wy, wy + wh) && ok(y + h, wy, wy + wh)
}

/// How many tiles are rendered in parallel before their sums are added into the film:
/// bounds the memory the tiles' sums take.
const TILES_AT_ONCE: usize = 256;

/// Every pixel's sums for the sample indices `samples`, the radiance of up to [`BATCH`]
/// samples at once from `radiance` (with integrator working memory made by `scratch`, one per
/// tile): splatted through the filter when the settings splat it (as Mitsuba renders: every
/// sample uniform over its pixel, weighted into every pixel the filter reaches), or each sample
/// in its own pixel (the box filter, or filter importance sampling). Each tile sums into its
/// own [`FilmSums`] (the tile and, splatting, a border of the filter's reach), added into the
/// layer's afterwards.
fn render_samples<S, R>(
    settings: &RenderSettings,
    camera: &Camera,
    samples: Range<u32>,
    on_tile: &(dyn Fn() + Sync),
    scratch: impl Fn() -> S + Sync,
    radiance: R,
) -> (FilmSums, RayCounts)
where
    R: Fn(&mut S, &[Ray], &mut [Sampler], &mut [Vec3], &mut RayCounts) + Sync,
{
    let image = &settings.image;
    let (kind, [lx, ly, lw, lh]) = layer_kinds(settings)[0];
    let filter = image.filter;
    let border = if kind == SumKind::Weighted {
        FilmSums::border(filter)
    } else {
        0
    };
    let mut film = FilmSums::new(kind, lx as i32, ly as i32, lw, lh, filter);
    let mut rays = RayCounts::default();
    for chunk in tiles(settings).chunks(TILES_AT_ONCE) {
        let tiles: Vec<(FilmSums, RayCounts)> = chunk
            .par_iter()
            // the working memory is made once per worker, not per tile: made afresh for each
            // tile of each pass, zeroing it took 1.3% of a Cornell box render (cachegrind)
            .map_init(
                || (SampleBatch::new(), scratch()),
                |(batch, memory), &[x0, y0, tw, th]| {
                    let (sx, sy) = (x0 as i32 - border as i32, y0 as i32 - border as i32);
                    let (sw, sh) = (tw + 2 * border, th + 2 * border);
                    let mut sums = FilmSums::new(kind, sx, sy, sw, sh, filter);
                    let mut counts = RayCounts::default();
                    sample_tile(
                        settings,
                        camera,
                        batch,
                        [x0, y0, tw, th],
                        samples.clone(),
                        &mut sums,
                        &mut counts,
                        |rays, rngs, out, counts| radiance(memory, rays, rngs, out, counts),
                    );
                    on_tile();
                    (sums, counts)
                },
            )
            .collect();
        for (sums, counts) in &tiles {
            film.add(sums);
            rays.add(counts);
        }
    }
    (film, rays)
}

/// Traces the samples `samples` of every pixel of the tile `[x0, y0, width, height]` and
/// adds them to `sums`. Each sample's position comes from the sampler: uniform over the pixel
/// when it is splatted (as Mitsuba places them), placed by the pixel filter when it stays in
/// its pixel, and the pixel centre for one stratified sample; its radiance from `radiance`,
/// which takes up to [`BATCH`] samples at once (their camera rays and random numbers, and
/// where to write their radiance), with `batch` to keep them in. The batches are the samples
/// in pixel order, each pixel's in sample order, cut every [`BATCH`]: a pixel's samples
/// together, and the pixels that follow when a pass has fewer samples than a batch (so the
/// path tracer's packets stay full). A sample that is NaN or infinite is dropped (in its own
/// pixel it counts as zero) and counted in `counts.dropped`.
#[allow(clippy::too_many_arguments)]
fn sample_tile(
    settings: &RenderSettings,
    camera: &Camera,
    batch: &mut SampleBatch,
    [x0, y0, tw, th]: [u32; 4],
    samples: Range<u32>,
    sums: &mut FilmSums,
    counts: &mut RayCounts,
    mut radiance: impl FnMut(&[Ray], &mut [Sampler], &mut [Vec3], &mut RayCounts),
) {
    let image = &settings.image;
    let spp = image.spp;
    let centre_only = spp == 1 && image.sampler == SamplerKind::Stratified;
    let splat = sums.kind == SumKind::Weighted;
    let mut flush = |batch: &mut SampleBatch, n: usize, counts: &mut RayCounts| {
        let SampleBatch {
            rays,
            rngs,
            radiance: l,
            pixels,
            ..
        } = batch;
        counts.camera += n as u64;
        radiance(&rays[..n], &mut rngs[..n], &mut l[..n], counts);
        for (l, &(x, y)) in l[..n].iter().zip(&pixels[..n]) {
            if l.is_finite() {
                sums.put_mean(x, y, *l);
            } else {
                counts.dropped += 1;
                sums.put_dropped(x, y);
            }
        }
    };
    // where in its pixel a sample goes: one stratified sample through the pixel centre,
    // whatever the filter; uniform when splatted; by the filter when it stays in its pixel
    let place = |u: (f32, f32)| {
        if centre_only {
            (0.5, 0.5)
        } else if splat {
            u
        } else {
            image.filter.place(u)
        }
    };
    let mut n = 0;
    if splat {
        // sample-major: a sample index of every pixel of the tile splats into `scratch` in
        // f32, which goes into the sums once per pixel (see `SplatScratch`)
        batch
            .scratch
            .get_or_insert_with(|| SplatScratch::new(0, 0, 0, 0, image.filter))
            .reset(sums.x0, sums.y0, sums.width, sums.height);
        let pixel_samplers: Vec<PixelSampler> = (y0..y0 + th)
            .flat_map(|y| (x0..x0 + tw).map(move |x| (x, y)))
            .map(|(x, y)| PixelSampler::new(image.sampler, image.seed, x, y, spp))
            .collect();
        for index in samples {
            let mut p = 0;
            for y in y0..y0 + th {
                for x in x0..x0 + tw {
                    batch.queue(n, &pixel_samplers[p], index, (x, y), &place, camera);
                    p += 1;
                    n += 1;
                    if n == BATCH {
                        trace_splats(batch, n, counts, &mut radiance);
                        n = 0;
                    }
                }
            }
            if n > 0 {
                trace_splats(batch, n, counts, &mut radiance);
                n = 0;
            }
            sums.add_scratch(batch.scratch.as_mut().expect("the scratch block"));
        }
        return;
    }
    for y in y0..y0 + th {
        for x in x0..x0 + tw {
            let pixel = PixelSampler::new(image.sampler, image.seed, x, y, spp);
            for index in samples.clone() {
                batch.queue(n, &pixel, index, (x, y), &place, camera);
                n += 1;
                if n == BATCH {
                    flush(batch, n, counts);
                    n = 0;
                }
            }
        }
    }
    if n > 0 {
        flush(batch, n, counts);
    }
}

/// Traces the `n` samples of `batch` and splats their radiance into `scratch` in their
/// order; a sample that is NaN or infinite is dropped and counted in `counts.dropped`.
fn trace_splats(
    batch: &mut SampleBatch,
    n: usize,
    counts: &mut RayCounts,
    radiance: &mut impl FnMut(&[Ray], &mut [Sampler], &mut [Vec3], &mut RayCounts),
) {
    counts.camera += n as u64;
    radiance(
        &batch.rays[..n],
        &mut batch.rngs[..n],
        &mut batch.radiance[..n],
        counts,
    );
    let scratch = batch.scratch.as_mut().expect("the scratch block");
    for (l, &pos) in batch.radiance[..n].iter().zip(&batch.positions[..n]) {
        if l.is_finite() {
            scratch.splat(pos, *l);
        } else {
            counts.dropped += 1;
        }
    }
}

/// The samples traced together: their camera rays, random numbers and radiance. Working
/// memory that a worker's tiles share, as `PathBatch` is: made afresh for each pixel, the two
/// took 5% of the dragon's render at 16 samples a pixel (`bench/ab.py render 4`).
struct SampleBatch {
    rays: [Ray; BATCH],
    rngs: [Sampler; BATCH],
    radiance: [Vec3; BATCH],
    /// The film positions of the samples.
    positions: [(f32, f32); BATCH],
    /// The pixel of each sample.
    pixels: [(u32, u32); BATCH],
    /// The splats of a tile's sample index, when they are splatted.
    scratch: Option<SplatScratch>,
}

impl SampleBatch {
    /// Makes entry `n` sample `index` of the pixel (x, y): its random numbers, its film
    /// position (`place` of the first two numbers) and its camera ray (a lens draws its
    /// numbers after the film position's; the other cameras draw none).
    #[inline]
    fn queue(
        &mut self,
        n: usize,
        pixel: &PixelSampler,
        index: u32,
        (x, y): (u32, u32),
        place: &impl Fn((f32, f32)) -> (f32, f32),
        camera: &Camera,
    ) {
        let rng = &mut self.rngs[n];
        *rng = pixel.sample(index);
        let (dx, dy) = place(rng.next_2d());
        let position = (x as f32 + dx, y as f32 + dy);
        let lens = if camera.needs_lens_sample() {
            rng.next_2d()
        } else {
            (0.5, 0.5)
        };
        self.rays[n] = camera.sample_ray(position.0, position.1, lens);
        self.positions[n] = position;
        self.pixels[n] = (x, y);
    }

    fn new() -> Box<Self> {
        Box::new(SampleBatch {
            rays: [Ray::new(Vec3::ZERO, Vec3::Z); BATCH],
            rngs: [Sampler::new(SamplerKind::Independent, 0, 0, 0, 0, 1); BATCH],
            radiance: [Vec3::ZERO; BATCH],
            positions: [(0.0, 0.0); BATCH],
            pixels: [(0, 0); BATCH],
            scratch: None,
        })
    }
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
    let [wx, wy, w, h] = settings.image.window();
    let rows: Vec<Vec<Vec3>> = (0..h)
        .into_par_iter()
        .map(|y| {
            (0..w)
                .map(|x| {
                    let (x, y) = (wx + x, wy + y);
                    let ray = camera.ray(x as f32 + 0.5, y as f32 + 0.5);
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
                            let (bsdf, _, _) = scene.materials[hit.material as usize].at(
                                &hit,
                                &scene.shapes,
                                front,
                                wo,
                            );
                            bsdf.diffuse_reflectance()
                        }
                    }
                })
                .collect()
        })
        .collect();
    Image {
        width: w,
        height: h,
        pixels: rows.into_iter().flatten().collect(),
    }
}
