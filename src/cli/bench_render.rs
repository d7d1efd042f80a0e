//! `snell bench render [SCENE.xml ...] [--spp 64] [--threads 2] [--mitsuba VARIANT]`: render
//! times and samples per second of Snell, and of Mitsuba 3 on the same scene files in the same
//! run, with each image's relative MSE against a reference so that speed is compared at known
//! quality.

use clap::Args;
use snell::film::{compare, read_exr, write_image, Image};
use snell::integrators::Integrator;
use snell::render::render;
use snell::sampling::SamplerKind;
use snell::scene::load_scene;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

#[derive(Args)]
pub struct RenderBenchArgs {
    /// Scenes (Mitsuba XML or TOML); default: the Cornell box of ../shared and
    /// scenes/bench/dragon_area.xml.
    scenes: Vec<PathBuf>,
    /// Samples per pixel.
    #[arg(long, default_value_t = 64)]
    spp: u32,
    /// Worker threads, for Snell and for Mitsuba.
    #[arg(long, default_value_t = 2)]
    threads: usize,
    /// Timed renders per scene, for Snell and for Mitsuba (the median is reported), after one
    /// untimed warm-up.
    #[arg(long, default_value_t = 3)]
    repeats: usize,
    /// Also render with Mitsuba 3 (pip install mitsuba==3.9.1) in this variant, e.g.
    /// llvm_ad_rgb or scalar_rgb, through bench/mitsuba_render.py.
    #[arg(long)]
    mitsuba: Option<String>,
    /// Snell's sampler: sobol (Owen-scrambled Sobol points: the lowest error, at 10-20% more
    /// time a sample than independent), stratified or independent (the scenes' own, as
    /// Mitsuba renders them).
    #[arg(long, default_value = "sobol")]
    sampler: String,
    /// Samples per pixel of the Snell reference rendered for scenes without refs/NAME.exr.
    #[arg(long, default_value_t = 1024)]
    reference_spp: u32,
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(|a, b| a.partial_cmp(b).unwrap());
    v[v.len() / 2]
}

pub fn run(args: RenderBenchArgs) -> Result<(), String> {
    let here = Path::new(env!("CARGO_MANIFEST_DIR"));
    let scenes = if args.scenes.is_empty() {
        vec![
            here.join("../shared/scenes/mitsuba/cbox.xml"),
            here.join("scenes/bench/dragon_area.xml"),
        ]
    } else {
        args.scenes.clone()
    };
    let sampler = SamplerKind::from_name(&args.sampler)?;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(args.threads)
        .build()
        .map_err(|e| e.to_string())?;
    let out_dir = std::env::temp_dir().join(format!("snell-bench-render-{}", std::process::id()));
    std::fs::create_dir_all(&out_dir).map_err(|e| e.to_string())?;
    for path in &scenes {
        let name = path
            .file_stem()
            .map_or("scene".into(), |s| s.to_string_lossy().into_owned());
        let load_start = Instant::now();
        let mut scene = pool
            .install(|| load_scene(path))
            .map_err(|e| e.to_string())?;
        let load_s = load_start.elapsed().as_secs_f64();
        scene.image.spp = args.spp;
        scene.image.sampler = sampler;
        let [_, _, w, h] = scene.image.window();
        let samples = w as f64 * h as f64 * args.spp as f64;
        let mut image = Image::new(1, 1);
        let mut rays = 0;
        let mut times = Vec::new();
        for i in 0..=args.repeats {
            let start = Instant::now();
            let out = pool.install(|| render(&scene, &|| {}));
            if i > 0 {
                times.push(start.elapsed().as_secs_f64());
            }
            rays = out.rays.total();
            image = out.image;
        }
        let render_s = median(times);
        // the reference: Mitsuba's, or a high-sample Snell render made now
        let reference_path = path
            .parent()
            .unwrap_or(Path::new("."))
            .join("refs")
            .join(format!("{name}.exr"));
        let reference = if reference_path.exists() {
            read_exr(&reference_path)?
        } else {
            let mut high = scene.clone();
            high.image.spp = args.reference_spp;
            high.image.seed = scene.image.seed + 1;
            eprintln!(
                "{name}: no refs/{name}.exr, rendering a {} spp Snell reference",
                args.reference_spp
            );
            let r = pool.install(|| render(&high, &|| {})).image;
            write_image(&r, &out_dir.join(format!("{name}_reference.exr")))
                .map_err(|e| e.to_string())?;
            r
        };
        let relmse = compare(&image, &reference, 16).relative_mse;
        let integrator = match scene.integrator {
            Integrator::Path(p) => format!("path max_depth {}", p.max_depth),
            other => other.name().to_owned(),
        };
        out!(
            "RENDER snell {name} {w}x{h} {} spp {} sampler {integrator} threads {}: load+build {:.3} s (build {:.3} s), render {:.3} s, {:.3} M samples/s, {:.2} M rays/s, relative MSE {:.3e}",
            args.spp,
            args.sampler,
            args.threads,
            load_s,
            scene.build_seconds,
            render_s,
            samples / render_s / 1e6,
            rays as f64 / render_s / 1e6,
            relmse
        );
        if let Some(variant) = &args.mitsuba {
            let exr = out_dir.join(format!("{name}_mitsuba.exr"));
            let script = here.join("bench/mitsuba_render.py");
            let out = Command::new("python3")
                .arg(&script)
                .arg(path)
                .arg(args.spp.to_string())
                .arg(args.threads.to_string())
                .arg(&exr)
                .arg(variant)
                .arg(args.repeats.to_string())
                .output()
                .map_err(|e| format!("cannot run {}: {e}", script.display()))?;
            if !out.status.success() {
                return Err(format!(
                    "Mitsuba failed on {}:\n{}",
                    path.display(),
                    String::from_utf8_lossy(&out.stderr)
                ));
            }
            let line = String::from_utf8_lossy(&out.stdout);
            let seconds: f64 = line
                .split("\"seconds\": ")
                .nth(1)
                .and_then(|s| s.split([',', '}']).next())
                .and_then(|s| s.trim().parse().ok())
                .ok_or_else(|| format!("unexpected output of {}: {line}", script.display()))?;
            let mi_relmse = compare(&read_exr(&exr)?, &reference, 16).relative_mse;
            out!(
                "RENDER mitsuba-{variant} {name} {w}x{h} {} spp threads {}: render {:.3} s, {:.3} M samples/s, relative MSE {:.3e}",
                args.spp,
                args.threads,
                seconds,
                samples / seconds / 1e6,
                mi_relmse
            );
            // at equal quality: time to reach the other's relative MSE (error ~ 1 / samples)
            out!(
                "RATIO {name}: samples/s snell/mitsuba {:.2}; time to equal relative MSE mitsuba/snell {:.2}",
                seconds / render_s,
                (seconds * mi_relmse) / (render_s * relmse)
            );
        }
    }
    Ok(())
}
