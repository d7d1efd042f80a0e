//! `snell render SCENE -o OUT`.

use clap::Args;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use snell::film::{ImageFormat, OutputFile, CHANNELS_NEED_EXR};
use snell::formats::{load_scene_with, LoadedScene, MitsubaOptions};
use snell::integrators::Integrator;
use snell::render::{render, render_aov, render_channels, tile_count, Aov};
use snell::sampling::{FilterMode, SamplerKind};
use std::path::PathBuf;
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
}

pub fn run(args: RenderArgs) -> Result<(), String> {
    let mut defines = Vec::new();
    for d in &args.define {
        let (name, value) = d
            .split_once('=')
            .ok_or_else(|| format!("-D {d}: expected NAME=VALUE"))?;
        defines.push((name.to_owned(), value.to_owned()));
    }
    let aov = match &args.aov {
        None => None,
        Some(name) => Some(
            Aov::by_name(name)
                .ok_or_else(|| format!("unknown AOV `{name}` (expected one of: {})", Aov::NAMES))?,
        ),
    };
    let options = MitsubaOptions {
        defines,
        lenient: args.lenient,
    };
    let load_start = Instant::now();
    let LoadedScene {
        scene,
        mut settings,
        warnings,
    } = load_scene_with(&args.scene, &options).map_err(|e| e.to_string())?;
    let load_seconds = load_start.elapsed().as_secs_f64();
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
    settings.integrator.check()?;
    snell::render::check(&scene, &settings)
        .map_err(|why| format!("{}: {why}", args.scene.display()))?;
    let channels = aov.is_none() && matches!(settings.integrator, Integrator::Aov(_));
    if channels && ImageFormat::from_path(&args.output) == Some(ImageFormat::Png) {
        return Err(format!("{}: {CHANNELS_NEED_EXR}", args.output.display()));
    }
    // reserve the output before spending time on the render
    let output = OutputFile::create(&args.output).map_err(|e| e.to_string())?;
    output
        .check_space(settings.image.width, settings.image.height)
        .map_err(|e| e.to_string())?;
    super::interrupt::remove_on_signal(output.temporary_path());

    let mut pool = rayon::ThreadPoolBuilder::new();
    if let Some(t) = args.threads {
        pool = pool.num_threads(t as usize);
    }
    let pool = pool.build().map_err(|e| e.to_string())?;

    if let Some(aov) = aov {
        let image = pool.install(|| render_aov(&scene, &settings, aov));
        return output.commit(&image).map_err(|e| e.to_string());
    }

    let bar = if args.quiet {
        ProgressBar::hidden()
    } else {
        let bar = ProgressBar::with_draw_target(
            Some(tile_count(&settings)),
            ProgressDrawTarget::stderr(),
        );
        bar.set_style(
            ProgressStyle::with_template(
                "{spinner} [{elapsed_precise}] {wide_bar} {percent:>3}% tiles, ETA {eta}",
            )
            .expect("a valid template"),
        );
        bar
    };
    let start = Instant::now();
    let rays = if channels {
        let (image, rays) = pool.install(|| render_channels(&scene, &settings, &|| bar.inc(1)));
        bar.finish_and_clear();
        output.commit_channels(&image).map_err(|e| e.to_string())?;
        rays
    } else {
        let out = pool.install(|| render(&scene, &settings, &|| bar.inc(1)));
        bar.finish_and_clear();
        output.commit(&out.image).map_err(|e| e.to_string())?;
        out.rays
    };
    let seconds = start.elapsed().as_secs_f64();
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
    if args.stats {
        let [_, _, w, h] = settings.image.window();
        let samples = w as f64 * h as f64 * settings.image.spp as f64;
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
        eprintln!(
            "{}: {}x{} at {} spp ({}) in {:.2} s (+{:.2} s loading), {:.2} M rays ({:.2} M camera, {:.2} M reflected/refracted, {:.2} M shadow), {:.2} M rays/s on {} threads, {} samples dropped (NaN or infinite)",
            args.output.display(),
            w,
            h,
            settings.image.spp,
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
    Ok(())
}
