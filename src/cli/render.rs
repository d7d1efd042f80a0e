//! `snell render SCENE -o OUT`.

use clap::Args;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use snell::film::OutputFile;
use snell::render::{render, tile_count};
use snell::scene::load_scene;
use std::path::PathBuf;
use std::time::Instant;

#[derive(Args)]
pub struct RenderArgs {
    /// The scene file (.toml, see docs/scene-format.md).
    scene: PathBuf,
    /// The image to write; the format follows the extension: .png or .exr.
    #[arg(short, long)]
    output: PathBuf,
    /// Samples per pixel (overrides the scene's).
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..))]
    spp: Option<u32>,
    /// Worker threads (default: one per core).
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..))]
    threads: Option<u32>,
    /// Random seed (overrides the scene's).
    #[arg(long)]
    seed: Option<u64>,
    /// Image width in pixels (overrides the scene's).
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..))]
    width: Option<u32>,
    /// Image height in pixels (overrides the scene's).
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..))]
    height: Option<u32>,
    /// No progress bar and no summary.
    #[arg(short, long)]
    quiet: bool,
}

pub fn run(args: RenderArgs) -> Result<(), String> {
    let mut scene = load_scene(&args.scene).map_err(|e| e.to_string())?;
    if let Some(spp) = args.spp {
        scene.image.spp = spp;
    }
    if let Some(seed) = args.seed {
        scene.image.seed = seed;
    }
    if let Some(w) = args.width {
        scene.image.width = w;
    }
    if let Some(h) = args.height {
        scene.image.height = h;
    }
    // reserve the output before spending time on the render
    let output = OutputFile::create(&args.output).map_err(|e| e.to_string())?;

    let mut pool = rayon::ThreadPoolBuilder::new();
    if let Some(t) = args.threads {
        pool = pool.num_threads(t as usize);
    }
    let pool = pool.build().map_err(|e| e.to_string())?;

    let bar = if args.quiet {
        ProgressBar::hidden()
    } else {
        let bar =
            ProgressBar::with_draw_target(Some(tile_count(&scene)), ProgressDrawTarget::stderr());
        bar.set_style(
            ProgressStyle::with_template(
                "{spinner} [{elapsed_precise}] {wide_bar} {percent:>3}% tiles, ETA {eta}",
            )
            .expect("a valid template"),
        );
        bar
    };
    let start = Instant::now();
    let out = pool
        .install(|| render(&scene, &|| bar.inc(1)))
        .map_err(|e| e.to_string())?;
    let seconds = start.elapsed().as_secs_f64();
    bar.finish_and_clear();
    output.commit(&out.image).map_err(|e| e.to_string())?;
    if !args.quiet {
        let rays = out.rays.total() as f64;
        eprintln!(
            "{}: {}x{} at {} spp in {:.2} s, {:.2} M rays ({:.2} M camera, {:.2} M reflected/refracted, {:.2} M shadow), {:.2} M rays/s on {} threads",
            args.output.display(),
            scene.image.width,
            scene.image.height,
            scene.image.spp,
            seconds,
            rays / 1e6,
            out.rays.camera as f64 / 1e6,
            out.rays.secondary as f64 / 1e6,
            out.rays.shadow as f64 / 1e6,
            rays / seconds / 1e6,
            pool.current_num_threads(),
        );
    }
    Ok(())
}
