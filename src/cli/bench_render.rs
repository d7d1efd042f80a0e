//! `snell bench render [SCENE.xml ...] [--spp 64] [--threads 2] [--mitsuba VARIANT]`: render
//! times and samples per second of Snell, and of Mitsuba 3 on the same scene files in the same
//! run, with each image's relative MSE against a reference so that speed is compared at known
//! quality.

use clap::Args;
use snell::accel::recording::{Query, RayLog};
use snell::bench::floor;
use snell::film::{compare, read_exr, write_image, Image};
use snell::formats::{load_scene, LoadedScene};
use snell::integrators::{Integrator, RayCounts};
use snell::render::render;
use snell::sampling::SamplerKind;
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
    /// Also trace the render's rays alone, with Snell and with Embree (through
    /// bench/embree_bounded.sh, which installs Embree with apt if it is missing): what
    /// the traversal alone costs, and so the most a renderer tracing at that speed could
    /// reach (`snell::bench::floor`). Scenes of triangle meshes only.
    #[arg(long)]
    floor: bool,
    /// Samples per pixel of the render whose rays `--floor` records (the times are scaled to
    /// `--spp` by the ray counts).
    #[arg(long, default_value_t = 8)]
    floor_spp: u32,
    /// With `--floor`: Snell's times only, without Embree (for comparing builds of Snell).
    #[arg(long)]
    floor_snell_only: bool,
}

/// The standard output of `command` (named `what` in errors), or why there is none: it
/// could not start, or it failed (with its standard error).
fn stdout_of(command: &mut Command, what: &str) -> Result<String, String> {
    let out = command
        .output()
        .map_err(|e| format!("cannot run {what}: {e}"))?;
    if !out.status.success() {
        return Err(format!(
            "{what} failed:\n{}",
            String::from_utf8_lossy(&out.stderr)
        ));
    }
    Ok(String::from_utf8_lossy(&out.stdout).into_owned())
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
        let LoadedScene {
            scene,
            mut settings,
            ..
        } = pool
            .install(|| load_scene(path))
            .map_err(|e| e.to_string())?;
        let load_s = load_start.elapsed().as_secs_f64();
        settings.image.spp = args.spp;
        settings.image.sampler = sampler;
        let [_, _, w, h] = settings.image.window();
        let samples = w as f64 * h as f64 * args.spp as f64;
        let mut image = Image::new(1, 1);
        let mut rays = RayCounts::default();
        let mut times = Vec::new();
        for i in 0..=args.repeats {
            let start = Instant::now();
            let out = pool.install(|| render(&scene, &settings, &|| {}));
            if i > 0 {
                times.push(start.elapsed().as_secs_f64());
            }
            rays = out.rays;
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
            let mut high = settings.clone();
            high.image.spp = args.reference_spp;
            high.image.seed = settings.image.seed + 1;
            eprintln!(
                "{name}: no refs/{name}.exr, rendering a {} spp Snell reference",
                args.reference_spp
            );
            let r = pool.install(|| render(&scene, &high, &|| {})).image;
            write_image(&r, &out_dir.join(format!("{name}_reference.exr")))
                .map_err(|e| e.to_string())?;
            r
        };
        let relmse = compare(&image, &reference, 16).relative_mse;
        let integrator = match &settings.integrator {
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
            rays.total() as f64 / render_s / 1e6,
            relmse
        );
        let mut mitsuba_s = None;
        if let Some(variant) = &args.mitsuba {
            let exr = out_dir.join(format!("{name}_mitsuba.exr"));
            let script = here.join("bench/mitsuba_render.py");
            let line = stdout_of(
                Command::new("python3")
                    .arg(&script)
                    .arg(path)
                    .arg(args.spp.to_string())
                    .arg(args.threads.to_string())
                    .arg(&exr)
                    .arg(variant)
                    .arg(args.repeats.to_string()),
                &format!("Mitsuba ({}) on {}", script.display(), path.display()),
            )?;
            let seconds: f64 = line
                .split("\"seconds\": ")
                .nth(1)
                .and_then(|s| s.split([',', '}']).next())
                .and_then(|s| s.trim().parse().ok())
                .ok_or_else(|| format!("unexpected output of {}: {line}", script.display()))?;
            mitsuba_s = Some(seconds);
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
        if args.floor {
            let prefix = out_dir.join(&name);
            let floor = Floor::measure(&scene, &settings, &args, &pool, &prefix, &rays, samples)?;
            floor.print(&name, &args, render_s, mitsuba_s)?;
        }
    }
    Ok(())
}

/// The traversal floor of one scene (`--floor`): seconds to trace the rays of a render at
/// `--spp` alone.
struct Floor {
    /// Rays a sample: closest-hit (camera and bounces) and shadow rays.
    closest_per_sample: f64,
    shadow_per_sample: f64,
    /// Snell's seconds for the rays as the render traced them, and as written for Embree.
    snell_closest: f64,
    snell_shadow: f64,
    snell_closest_written: f64,
    snell_shadow_written: f64,
    /// The rays as written that hit something (closest-hit rays) and that are blocked
    /// (shadow rays), by Snell.
    snell_hits: (usize, usize),
    embree: Option<EmbreeFloor>,
}

/// Embree's part of a [`Floor`].
struct EmbreeFloor {
    /// As [`Floor::snell_hits`]: nearly equal to Snell's, unless a tracer finds the surfaces
    /// the rays leave.
    hits: (usize, usize),
    /// Embree's fastest API (one-ray or packets of 4, 8 or 16, on BVHs of medium and of high
    /// build quality) and its rate (Mrays/s), for the closest-hit rays and for the shadow
    /// rays, and the seconds they make.
    closest: (String, f64),
    shadow: (String, f64),
    seconds: f64,
}

impl Floor {
    fn measure(
        scene: &snell::scene::Scene,
        settings: &snell::settings::RenderSettings,
        args: &RenderBenchArgs,
        pool: &rayon::ThreadPool,
        prefix: &Path,
        full: &RayCounts,
        samples: f64,
    ) -> Result<Floor, String> {
        let log = floor::record(scene, settings, args.floor_spp)?;
        let (closest, shadow) = (RayLog::rays(&log.closest), RayLog::rays(&log.occlusion));
        // the recorded render's times, scaled to the full render's rays
        let closest_scale = (full.camera + full.secondary) as f64 / closest.max(1) as f64;
        let shadow_scale = full.shadow as f64 / shadow.max(1) as f64;
        let time = |queries: &[Query], occlusion| {
            pool.install(|| floor::time_replay(scene, queries, occlusion, args.repeats))
        };
        let eps = floor::written_offset(scene);
        let (closest_w, shadow_w) = (
            floor::as_written(&log.closest, eps),
            floor::as_written(&log.occlusion, eps),
        );
        let snell_closest = time(&log.closest, false) * closest_scale;
        let snell_shadow = time(&log.occlusion, true) * shadow_scale;
        let snell_closest_written = time(&closest_w, false) * closest_scale;
        let snell_shadow_written = time(&shadow_w, true) * shadow_scale;
        let snell_hits = pool.install(|| {
            (
                RayLog::replay(scene.accel(), &scene.shapes, &closest_w, false),
                RayLog::replay(scene.accel(), &scene.shapes, &shadow_w, true),
            )
        });
        let mut floor = Floor {
            closest_per_sample: (full.camera + full.secondary) as f64 / samples,
            shadow_per_sample: full.shadow as f64 / samples,
            snell_closest,
            snell_shadow,
            snell_closest_written,
            snell_shadow_written,
            snell_hits,
            embree: None,
        };
        if args.floor_snell_only {
            return Ok(floor);
        }
        floor::write_for_embree(scene, &closest_w, &shadow_w, prefix)?;
        let runner = Path::new(env!("CARGO_MANIFEST_DIR")).join("bench/embree_bounded.sh");
        let embree_best = |ext: &str, apis: [&str; 4]| -> Result<(String, f64, usize), String> {
            let mut text = String::new();
            for quality in ["medium", "high"] {
                text += &stdout_of(
                    Command::new(&runner)
                        .arg(floor::with_extension(prefix, ".ply"))
                        .arg(floor::with_extension(prefix, ext))
                        .arg(args.threads.to_string())
                        .arg(args.repeats.max(1).to_string())
                        .arg(quality)
                        .args(apis),
                    &runner.display().to_string(),
                )?;
            }
            floor::best_embree_rate(&text)
                .ok_or_else(|| format!("no rates in the output of {}:\n{text}", runner.display()))
        };
        let (ac, rc, hc) = embree_best(".closest.rays8", ["i1", "i4", "i8", "i16"])?;
        let (ashadow, rs, hs) = embree_best(".shadow.rays8", ["o1", "o4", "o8", "o16"])?;
        let seconds =
            (closest as f64 * closest_scale / rc + shadow as f64 * shadow_scale / rs) / 1e6;
        floor.embree = Some(EmbreeFloor {
            hits: (hc, hs),
            closest: (ac, rc),
            shadow: (ashadow, rs),
            seconds,
        });
        Ok(floor)
    }

    fn print(
        &self,
        name: &str,
        args: &RenderBenchArgs,
        render_s: f64,
        mitsuba_s: Option<f64>,
    ) -> Result<(), String> {
        let snell = self.snell_closest + self.snell_shadow;
        let written = self.snell_closest_written + self.snell_shadow_written;
        out!(
            "FLOOR {name} {} spp threads {}: {:.2} closest-hit and {:.2} shadow rays a sample \
             (recorded at {} spp); the render's rays alone: Snell {:.3} s (closest {:.3}, shadow \
             {:.3}), {:.0}% of its render",
            args.spp,
            args.threads,
            self.closest_per_sample,
            self.shadow_per_sample,
            args.floor_spp,
            snell,
            self.snell_closest,
            self.snell_shadow,
            100.0 * snell / render_s,
        );
        let Some(e) = &self.embree else {
            return Ok(());
        };
        out!(
            "FLOOR {name}: as written for Embree (origins moved off their surfaces): Snell \
             {:.3} s (closest {:.3}, shadow {:.3}), Embree {:.3} s (closest {} {:.2} Mrays/s, \
             shadow {} {:.2} Mrays/s); hits of the recorded closest-hit rays: Snell {}, Embree \
             {}; blocked shadow rays: Snell {}, Embree {}",
            written,
            self.snell_closest_written,
            self.snell_shadow_written,
            e.seconds,
            e.closest.0,
            e.closest.1,
            e.shadow.0,
            e.shadow.1,
            self.snell_hits.0,
            e.hits.0,
            self.snell_hits.1,
            e.hits.1,
        );
        if let Some(m) = mitsuba_s {
            // with shading free, a renderer can go no faster than its rays alone
            out!(
                "FLOOR {name}: with shading free, tracing at Embree's speed allows at most {:.2}x \
                 Mitsuba's samples/s (Snell's speed on the same rays {:.2}x; on the render's own \
                 {:.2}x)",
                m / e.seconds,
                m / written,
                m / snell
            );
        }
        Ok(())
    }
}
