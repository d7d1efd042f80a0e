//! `snell render SCENE -o OUT`.

use clap::Args;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use snell::film::part::{Job, Part};
use snell::film::{ImageFormat, OutputFile, CHANNELS_NEED_EXR};
use snell::formats::{load_scene_with, LoadedScene, MitsubaOptions};
use snell::integrators::Integrator;
use snell::render::{output_channels, render_aov, render_passes, tile_count, Accumulation, Aov};
use snell::sampling::{FilterMode, SamplerKind};
use std::path::{Path, PathBuf};
use std::time::Instant;

#[derive(Args)]
pub struct RenderArgs {
    /// The scene file: Snell's TOML (see docs/scene-format.md) or a Mitsuba 3 XML scene.
    scene: PathBuf,
    /// The image to write; the format follows the extension: .png or .exr (an aov integrator's
    /// channels need .exr).
    #[arg(short, long)]
    output: PathBuf,
    /// Samples per pixel (overrides the scene's).
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..))]
    spp: Option<u32>,
    /// Worker threads (default: one per core; at most 1024).
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=snell::params::limits::MAX_THREADS as i64))]
    threads: Option<u32>,
    /// Random seed (overrides the scene's).
    #[arg(long)]
    seed: Option<u64>,
    /// Image width in pixels (overrides the scene's, and drops its crop window).
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..))]
    width: Option<u32>,
    /// Image height in pixels (overrides the scene's, and drops its crop window).
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..))]
    height: Option<u32>,
    /// Replace the scene's integrator: whitted, path or direct (with their defaults).
    #[arg(long)]
    integrator: Option<String>,
    /// The integrator's maximum depth (Mitsuba's max_depth for path; recursion depth for whitted).
    #[arg(long, allow_hyphen_values = true, value_parser = clap::value_parser!(i32).range(-1..))]
    max_depth: Option<i32>,
    /// How samples are placed: stratified (padded jittered strata in every dimension), sobol
    /// (padded Owen-scrambled Sobol points) or independent (overrides the scene's).
    #[arg(long)]
    sampler: Option<String>,
    /// How the pixel filter is applied: splat (each sample weighted into every pixel the
    /// filter covers, as Mitsuba does; the default) or importance (filter importance sampling:
    /// each sample in one pixel) (overrides the scene's).
    #[arg(long)]
    filter_mode: Option<String>,
    /// Write a first-hit quantity instead of rendering: position, normal, distance, depth, albedo
    /// (one ray through each pixel centre; use an .exr output).
    #[arg(long)]
    aov: Option<String>,
    /// Mitsuba scenes: set a $name parameter, overriding the file's <default> (repeatable).
    #[arg(short = 'D', value_name = "NAME=VALUE")]
    define: Vec<String>,
    /// Mitsuba scenes: unsupported parameters and elements are warnings, not errors.
    #[arg(long)]
    lenient: bool,
    /// Print statistics: samples and rays per second (camera, bounce, shadow), dropped
    /// samples, and the time spent loading, building and rendering.
    #[arg(long)]
    stats: bool,
    /// No progress bar and no summary.
    #[arg(short, long)]
    quiet: bool,
    /// Render the K-th (0 <= K < N) of N disjoint ranges of every pixel's samples, to a part
    /// file (`-o part_K.exr`) that `snell merge` adds up with the others, bit-exactly
    /// (docs/render-farm.md).
    #[arg(long, value_name = "K/N", value_parser = parse_shard)]
    shard: Option<(u32, u32)>,
    /// Render only the pixels x0 <= x < x1, y0 <= y < y1 of the image (a tile of a render
    /// farm: the parts of crops that tile the image merge into the whole image).
    #[arg(long, value_name = "x0,y0,x1,y1", value_parser = parse_crop)]
    crop: Option<[u32; 4]>,
    /// Stop after this many seconds, as Ctrl-C does: the pass in flight finishes and the
    /// image of the passes done is written (fewer samples per pixel, said in the summary and
    /// the EXR header).
    #[arg(long, value_name = "SECONDS", value_parser = parse_seconds)]
    time_limit: Option<f64>,
    /// Save the render's sums to this part file every --checkpoint-every seconds (and when
    /// it stops), atomically, so that --resume can continue it.
    #[arg(long, value_name = "FILE.exr")]
    checkpoint: Option<PathBuf>,
    /// Seconds between checkpoints.
    #[arg(long, value_name = "SECONDS", default_value_t = 60.0, value_parser = parse_seconds)]
    checkpoint_every: f64,
    /// Samples per pixel of each pass (default: the first pass one, the next sized to take
    /// about two seconds each). The image does not depend on it.
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u32).range(1..))]
    pass_samples: Option<u32>,
    /// Continue the render saved in this part file (a checkpoint, or a shard's part): its
    /// samples are kept and only the rest are rendered; the image is the same bits as a render
    /// of all of them at once. With the independent or sobol sampler, --spp may be raised.
    #[arg(long, value_name = "PART.exr")]
    resume: Option<PathBuf>,
}

/// `K/N` with 0 <= K < N.
fn parse_shard(s: &str) -> Result<(u32, u32), String> {
    let (k, n) = s
        .split_once('/')
        .ok_or_else(|| format!("`{s}`: expected K/N, as 0/4 (the first of four)"))?;
    let k: u32 = k
        .trim()
        .parse()
        .map_err(|_| format!("`{s}`: K is not a whole number"))?;
    let n: u32 = n
        .trim()
        .parse()
        .map_err(|_| format!("`{s}`: N is not a whole number"))?;
    if n == 0 || k >= n {
        return Err(format!(
            "`{s}`: expected 0 <= K < N (shards are numbered from 0)"
        ));
    }
    Ok((k, n))
}

/// `x0,y0,x1,y1` with x0 < x1 and y0 < y1.
fn parse_crop(s: &str) -> Result<[u32; 4], String> {
    let v: Vec<u32> = s
        .split(',')
        .map(|t| t.trim().parse())
        .collect::<Result<_, _>>()
        .map_err(|_| format!("`{s}`: expected four whole numbers x0,y0,x1,y1"))?;
    match v[..] {
        [x0, y0, x1, y1] if x0 < x1 && y0 < y1 => Ok([x0, y0, x1 - x0, y1 - y0]),
        [_, _, _, _] => Err(format!("`{s}`: expected x0 < x1 and y0 < y1")),
        _ => Err(format!("`{s}`: expected four whole numbers x0,y0,x1,y1")),
    }
}

/// A positive, finite number of seconds.
fn parse_seconds(s: &str) -> Result<f64, String> {
    match s.parse::<f64>() {
        Ok(v) if v.is_finite() && v > 0.0 && v < 1e9 => Ok(v),
        _ => Err(format!("`{s}`: expected a positive number of seconds")),
    }
}

/// The samples `floor(K spp / N)..floor((K + 1) spp / N)` of shard K of N.
pub fn shard_range(spp: u32, (k, n): (u32, u32)) -> std::ops::Range<u32> {
    let at = |k: u32| (k as u64 * spp as u64 / n as u64) as u32;
    at(k)..at(k + 1)
}

pub fn run(args: RenderArgs) -> Result<u8, String> {
    super::interrupt::install();
    let mut defines = Vec::new();
    for d in &args.define {
        let (name, value) = d
            .split_once('=')
            .ok_or_else(|| format!("-D {d}: expected NAME=VALUE"))?;
        // a name `$name` can reach in the scene: letters, digits and `_` (what the XML
        // reader's substitution reads as a name); another could never be used
        if name.is_empty() || !name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_') {
            return Err(format!(
                "-D {d}: `{name}` is not a parameter name (letters, digits and _, as $name in the scene)"
            ));
        }
        defines.push((name.to_owned(), value.to_owned()));
    }
    let aov = match &args.aov {
        None => None,
        Some(name) => Some(
            Aov::by_name(name)
                .ok_or_else(|| format!("unknown AOV `{name}` (expected one of: {})", Aov::NAMES))?,
        ),
    };
    let farm = args.shard.is_some() || args.checkpoint.is_some() || args.resume.is_some();
    if aov.is_some() && (farm || args.crop.is_some()) {
        return Err("--aov writes one ray per pixel centre: it has no samples to shard, crop, checkpoint or resume".to_owned());
    }
    if args.shard.is_some() && ImageFormat::from_path(&args.output) != Some(ImageFormat::Exr) {
        return Err(format!(
            "{}: a shard writes a part file, an OpenEXR file: use an .exr name (then `snell merge` the parts)",
            args.output.display()
        ));
    }
    if let Some(c) = &args.checkpoint {
        check_checkpoint_path(c, &args.output)?;
    }
    let options = MitsubaOptions {
        defines,
        lenient: args.lenient,
    };
    snell::params::inputs::take();
    let load_start = Instant::now();
    let LoadedScene {
        scene,
        mut settings,
        warnings,
    } = load_scene_with(&args.scene, &options).map_err(|e| e.to_string())?;
    let load_seconds = load_start.elapsed().as_secs_f64();
    let inputs = snell::params::inputs::take();
    for w in &warnings {
        eprintln!("{w}");
    }
    if let Some(spp) = args.spp {
        settings.image.spp = spp;
    }
    if let Some(seed) = args.seed {
        settings.image.seed = seed;
    }
    if let Some(w) = args.width {
        settings.image.width = w;
        settings.image.crop = None;
    }
    if let Some(h) = args.height {
        settings.image.height = h;
        settings.image.crop = None;
    }
    if let Some(name) = &args.sampler {
        settings.image.sampler = SamplerKind::from_name(name)?;
    }
    if let Some(name) = &args.filter_mode {
        settings.image.filter_mode = FilterMode::from_name(name)?;
    }
    if let Some(name) = &args.integrator {
        settings.integrator = Integrator::by_name(name, args.max_depth).ok_or_else(|| {
            format!(
                "unknown integrator `{name}` (expected one of: {})",
                Integrator::NAMES
            )
        })?;
    } else if let Some(d) = args.max_depth {
        settings.integrator = settings.integrator.with_max_depth(d);
    }
    if let Some(message) = settings.image.size_error() {
        return Err(format!("{}: {message}", args.scene.display()));
    }
    // the job: what every shard, crop and resumed render of this render shares
    let job_window = settings.image.window();
    if let Some(crop) = args.crop {
        let [jx, jy, jw, jh] = job_window;
        let [x, y, w, h] = crop;
        if x < jx
            || y < jy
            || x as u64 + w as u64 > (jx + jw) as u64
            || y as u64 + h as u64 > (jy + jh) as u64
        {
            return Err(format!(
                "--crop {},{},{},{}: outside the rendered window x {}..{}, y {}..{}",
                x,
                y,
                x + w,
                y + h,
                jx,
                jx + jw,
                jy,
                jy + jh
            ));
        }
        let splats = settings.image.filter.splats(settings.image.filter_mode);
        if splats && !snell::render::crop_on_tile_grid(crop, job_window) {
            return Err(format!(
                "--crop {},{},{},{}: with a splatted filter ({:?}) a crop's edges must lie on the image's grid of {t}-pixel tiles (multiples of {t}) or on the image's edges, for its part to merge exactly (docs/render-farm.md)",
                x,
                y,
                x + w,
                y + h,
                settings.image.filter,
                t = snell::render::TILE_SIZE
            ));
        }
        settings.image.crop = Some(crop);
    }
    settings.integrator.check()?;
    snell::render::check(&scene, &settings)
        .map_err(|why| format!("{}: {why}", args.scene.display()))?;
    let channels = aov.is_none() && matches!(settings.integrator, Integrator::Aov(_));
    if channels
        && args.shard.is_none()
        && ImageFormat::from_path(&args.output) == Some(ImageFormat::Png)
    {
        return Err(format!("{}: {CHANNELS_NEED_EXR}", args.output.display()));
    }
    let spp = settings.image.spp;
    let range = match args.shard {
        Some(shard) => shard_range(spp, shard),
        None => 0..spp,
    };
    let job = farm
        .then(|| -> Result<Job, String> {
            let mut files = vec![args.scene.clone()];
            files.extend(inputs.iter().cloned());
            Ok(Job {
                version: env!("CARGO_PKG_VERSION").to_owned(),
                scene: snell::params::inputs::hash_files(&files)?,
                settings: job_settings(&settings),
                seed: settings.image.seed,
                spp,
                width: settings.image.width,
                height: settings.image.height,
                window: job_window,
            })
        })
        .transpose()?;
    let mut acc = Accumulation::empty(&settings, range.start);
    if let (Some(path), Some(job)) = (&args.resume, &job) {
        let part = Part::read(path)?;
        check_resume(path, &part, job, &settings, &range)?;
        acc.layers = part.layers;
        acc.samples = part.samples;
    }
    // reserve the outputs before spending time on the render
    let mut output = OutputFile::create(&args.output).map_err(|e| e.to_string())?;
    output
        .check_space(settings.image.width, settings.image.height)
        .map_err(|e| e.to_string())?;
    if args.shard.is_some() {
        // a part holds 128-bit sums, uncompressed at most
        let bytes: u64 = acc
            .layers
            .iter()
            .map(|l| l.values().len() as u64 * 16)
            .sum();
        output
            .check_bytes(bytes + (64 << 10))
            .map_err(|e| e.to_string())?;
    }
    let checkpoint_temp = args
        .checkpoint
        .as_ref()
        .map(|c| c.with_file_name(format!(".snell-{}-checkpoint.tmp", std::process::id())));
    let mut temporaries = vec![output.temporary_path()];
    temporaries.extend(checkpoint_temp.as_deref());
    super::interrupt::remove_on_second_signal(&temporaries);

    let mut pool = rayon::ThreadPoolBuilder::new();
    if let Some(t) = args.threads {
        pool = pool.num_threads(t as usize);
    }
    let pool = pool.build().map_err(|e| e.to_string())?;

    if let Some(aov) = aov {
        let image = pool.install(|| render_aov(&scene, &settings, aov));
        return output.commit(&image).map(|()| 0).map_err(|e| e.to_string());
    }

    let bar = if args.quiet {
        ProgressBar::hidden()
    } else {
        let todo = range.end - acc.samples.end;
        let bar = ProgressBar::with_draw_target(
            Some(tile_count(&settings) * todo as u64),
            ProgressDrawTarget::stderr(),
        );
        bar.set_style(
            ProgressStyle::with_template(
                "{spinner} [{elapsed_precise}] {wide_bar} {percent:>3}% samples, ETA {eta}",
            )
            .expect("a valid template"),
        );
        bar
    };
    let start = Instant::now();
    let already = acc.samples.clone();
    // the part of the samples summed so far (a checkpoint, or a shard's output)
    let part_of = |acc: &Accumulation| Part {
        job: job.clone().expect("a job for a part"),
        samples: acc.samples.clone(),
        window: settings.image.window(),
        channels: output_channels(&scene, &settings),
        layers: acc.layers.clone(),
    };
    // a checkpoint goes to its own temporary file, which a second Ctrl-C removes, then takes
    // the checkpoint's name
    let write_checkpoint = |acc: &Accumulation, target: &std::path::Path| -> Result<(), String> {
        let temp = checkpoint_temp
            .as_deref()
            .expect("a checkpoint's temporary file");
        let written = part_of(acc)
            .write(temp)
            .map_err(|e| {
                let why = e
                    .strip_prefix(&format!("{}: ", temp.display()))
                    .unwrap_or(&e);
                format!("{}: cannot write the checkpoint: {why}", target.display())
            })
            .and_then(|()| {
                std::fs::rename(temp, target)
                    .map_err(|e| format!("{}: cannot write the checkpoint: {e}", target.display()))
            });
        if written.is_err() {
            let _ = std::fs::remove_file(temp);
        }
        written
    };
    let mut last_checkpoint = Instant::now();
    let mut checkpoint_error = None;
    let time_limit = args.time_limit;
    pool.install(|| {
        render_passes(
            &scene,
            &settings,
            &mut acc,
            range.end,
            args.pass_samples,
            &|| {
                super::interrupt::requested().is_some()
                    || time_limit.is_some_and(|t| start.elapsed().as_secs_f64() >= t)
            },
            &|n| bar.inc(n as u64),
            &mut |acc| {
                if let Some(c) = &args.checkpoint {
                    if last_checkpoint.elapsed().as_secs_f64() >= args.checkpoint_every {
                        if let Err(e) = write_checkpoint(acc, c) {
                            checkpoint_error.get_or_insert(e);
                        }
                        last_checkpoint = Instant::now();
                    }
                }
            },
        )
    });
    bar.finish_and_clear();
    if let Some(e) = checkpoint_error {
        return Err(e);
    }
    let seconds = start.elapsed().as_secs_f64();
    let signal = super::interrupt::requested();
    let stopped = acc.samples.end < range.end;
    let status = signal.map_or(0, |s| (128 + s) as u8);
    if acc.samples.is_empty() && !range.is_empty() {
        // not one pass finished: there is no image to write
        drop(output);
        return match signal {
            Some(_) => {
                eprintln!("stopped before the first pass finished: nothing was written");
                Ok(status)
            }
            None => Err(
                "the time limit came before the first pass finished: nothing was written"
                    .to_owned(),
            ),
        };
    }
    if let Some(c) = &args.checkpoint {
        write_checkpoint(&acc, c)?;
    }
    let done = acc.samples.len() as u32;
    if args.shard.is_some() {
        output
            .commit_part(&part_of(&acc))
            .map_err(|e| e.to_string())?;
    } else {
        // one attribute: the crate writes them in a hash map's order, which varies
        output.set_attribute(
            "snell.render",
            &format!(
                "spp={done} samples={}..{}",
                acc.samples.start, acc.samples.end
            ),
        );
        if channels {
            let [_, _, w, h] = settings.image.window();
            let images: Vec<_> = acc.develop(&settings).into_iter().map(|(i, _)| i).collect();
            let image = output_channels(&scene, &settings).assemble(&images, w, h);
            output.commit_channels(&image).map_err(|e| e.to_string())?;
        } else {
            let out = acc.output(&settings);
            output.commit(&out.image).map_err(|e| e.to_string())?;
        }
    }
    let rays = acc.rays;
    if rays.budget_cut > 0 {
        eprintln!(
            "warning: {} camera rays reached the Whitted integrator's budget of {} rays each (glass splits every ray in two: 2^max_depth rays) and were cut; a lower max_depth avoids it",
            rays.budget_cut,
            snell::integrators::whitted::RAY_BUDGET
        );
    }
    if args.quiet && rays.dropped > 0 {
        eprintln!(
            "warning: {} samples were NaN or infinite and dropped",
            rays.dropped
        );
    }
    if stopped {
        let why = match signal {
            Some(s) if s == libc::SIGTERM => "SIGTERM",
            Some(_) => "Ctrl-C",
            None => "the time limit",
        };
        eprintln!(
            "{}: stopped by {why} after samples {}..{} of {}..{}: the image has {done} samples per pixel{}",
            args.output.display(),
            acc.samples.start,
            acc.samples.end,
            range.start,
            range.end,
            match &args.checkpoint {
                Some(c) => format!("; continue with --resume {}", c.display()),
                None => String::new(),
            }
        );
    }
    let rendered = (acc.samples.end - already.end) as f64;
    if args.stats {
        let [_, _, w, h] = settings.image.window();
        let samples = w as f64 * h as f64 * rendered;
        let r = &rays;
        eprintln!(
            "loading     {:>10.3} s (of which building the BVH {:.3} s)",
            load_seconds, scene.build_seconds
        );
        if let snell::accel::Accel::Bvh(bvh) = scene.accel() {
            eprintln!("BVH         {}", bvh.statistics());
        }
        if let snell::accel::Accel::TwoLevel(_) = scene.accel() {
            eprintln!(
                "instances   {} of {} groups, {} bytes of BVHs (each group's once)",
                scene.shapes.instances.len(),
                scene.shapes.groups.len(),
                scene.accel().bytes(&scene.shapes)
            );
        }
        eprintln!(
            "rendering   {:>10.3} s on {} threads",
            seconds,
            pool.current_num_threads()
        );
        eprintln!(
            "samples     {:>10.3} M/s ({} in all)",
            samples / seconds / 1e6,
            samples
        );
        eprintln!(
            "rays        {:>10.3} M/s ({} in all)",
            r.total() as f64 / seconds / 1e6,
            r.total()
        );
        eprintln!("  camera    {:>10.3} M/s", r.camera as f64 / seconds / 1e6);
        eprintln!(
            "  bounce    {:>10.3} M/s (reflected, refracted, sampled)",
            r.secondary as f64 / seconds / 1e6
        );
        eprintln!("  shadow    {:>10.3} M/s", r.shadow as f64 / seconds / 1e6);
        eprintln!("dropped     {:>10} samples (NaN or infinite)", r.dropped);
    }
    if !args.quiet {
        let total = rays.total() as f64;
        let [_, _, w, h] = settings.image.window();
        let of = if done != spp {
            format!("{done} of {spp} spp")
        } else {
            format!("{spp} spp")
        };
        eprintln!(
            "{}: {}x{} at {of} ({}) in {:.2} s (+{:.2} s loading), {:.2} M rays ({:.2} M camera, {:.2} M reflected/refracted, {:.2} M shadow), {:.2} M rays/s on {} threads, {} samples dropped (NaN or infinite)",
            args.output.display(),
            w,
            h,
            settings.integrator.name(),
            seconds,
            load_seconds,
            total / 1e6,
            rays.camera as f64 / 1e6,
            rays.secondary as f64 / 1e6,
            rays.shadow as f64 / 1e6,
            total / seconds / 1e6,
            pool.current_num_threads(),
            rays.dropped,
        );
    }
    Ok(status)
}

/// The render settings as a job names them: all of them but the samples per pixel, the seed
/// and the window (the job's own fields), and the crop of a shard.
fn job_settings(settings: &snell::settings::RenderSettings) -> String {
    let mut s = settings.clone();
    s.image.spp = 0;
    s.image.seed = 0;
    s.image.crop = None;
    format!("{s:?}")
}

/// Whether the sample values of a render do not depend on its samples per pixel, so that a
/// render can grow to more: not with the stratified sampler (its strata are 1/spp of the
/// pixel) nor the particle tracer (each splat carries 1/spp).
fn can_grow(settings: &snell::settings::RenderSettings) -> bool {
    settings.image.sampler != SamplerKind::Stratified
        && !matches!(settings.integrator, Integrator::ParticleTracer(_))
}

/// Why the part at `path` cannot be continued as the render of `job` over `range`.
fn check_resume(
    path: &std::path::Path,
    part: &Part,
    job: &Job,
    settings: &snell::settings::RenderSettings,
    range: &std::ops::Range<u32>,
) -> Result<(), String> {
    let refuse = |why: String| Err(format!("--resume {}: {why}", path.display()));
    let mut same = part.job.clone();
    if part.job.spp != job.spp {
        if !can_grow(settings) {
            return refuse(format!(
                "it was rendered at {} spp, not {}: the stratified sampler and the particle tracer place or weight their samples by the total count, so only the independent and sobol samplers can grow a render",
                part.job.spp, job.spp
            ));
        }
        same.spp = job.spp;
    }
    if let Some(d) = same.difference(job) {
        return refuse(format!("it is a part of another render ({d})"));
    }
    if part.window != settings.image.window() {
        return refuse(format!(
            "it holds the window {:?}, this render {:?}",
            part.window,
            settings.image.window()
        ));
    }
    let expected = Accumulation::empty(settings, 0);
    let kinds = |l: &[snell::film::FilmSums]| {
        l.iter()
            .map(|s| (s.kind, s.x0, s.y0, s.width, s.height))
            .collect::<Vec<_>>()
    };
    if kinds(&part.layers) != kinds(&expected.layers) {
        return refuse("its layers are not this render's".to_owned());
    }
    if part.samples.start != range.start || part.samples.end > range.end {
        return refuse(format!(
            "it holds samples {}..{}, which do not start this render's {}..{}",
            part.samples.start, part.samples.end, range.start, range.end
        ));
    }
    Ok(())
}

/// Refuses, before the scene is read, a checkpoint that could not be resumed: one not named
/// `.exr` (it is a part file, an OpenEXR file), one at the output's path (the finished image
/// would replace it), and one whose folder does not take a new file.
fn check_checkpoint_path(checkpoint: &Path, output: &Path) -> Result<(), String> {
    let fail = |why: String| format!("--checkpoint {}: {why}", checkpoint.display());
    if ImageFormat::from_path(checkpoint) != Some(ImageFormat::Exr) {
        return Err(fail(
            "a checkpoint is a part file, an OpenEXR file: use an .exr name".to_owned(),
        ));
    }
    let same = checkpoint == output
        || matches!(
            (checkpoint.canonicalize(), output.canonicalize()),
            (Ok(a), Ok(b)) if a == b
        );
    if same {
        return Err(fail(
            "it is the output's path: the finished image would replace the checkpoint".to_owned(),
        ));
    }
    let probe = checkpoint.with_file_name(format!(".snell-{}-probe.tmp", std::process::id()));
    std::fs::File::create(&probe).map_err(|e| fail(format!("cannot write there: {e}")))?;
    let _ = std::fs::remove_file(&probe);
    Ok(())
}
