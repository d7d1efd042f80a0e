//! `snell bench rays --mesh M.ply --rays R.rays [--hits H.hits] [--threads 1,2] [--packets] [--json]`:
//! the ray-casting benchmark of `snell::bench` on the shared benchmark files.

use clap::{Args, Subcommand, ValueEnum};
use snell::bench::{self, rays, Setup};
use snell::shapes::meshio::load_mesh;
use snell::shapes::Shapes;
use std::path::PathBuf;

#[derive(Args)]
pub struct BenchArgs {
    #[command(subcommand)]
    command: BenchCommand,
}

#[derive(Subcommand)]
enum BenchCommand {
    /// Trace a ray file against a mesh: build time, memory, Mrays/s (closest and any hit).
    Rays(RaysArgs),
    /// Render scenes and measure samples per second, beside Mitsuba 3 if asked.
    Render(super::bench_render::RenderBenchArgs),
}

#[derive(Clone, Copy, PartialEq, Eq, ValueEnum)]
enum Order {
    /// The order of the file.
    File,
    /// Sorted by the Morton code of the origins (reported beside the file order).
    Morton,
}

#[derive(Args)]
struct RaysArgs {
    /// The mesh (.ply or .obj).
    #[arg(long)]
    mesh: PathBuf,
    /// The rays: raw f32 [ox, oy, oz, dx, dy, dz] records.
    #[arg(long)]
    rays: PathBuf,
    /// Reference closest hits (u32 primitive, f32 t) to count mismatches against.
    #[arg(long)]
    hits: Option<PathBuf>,
    /// Thread counts to measure, comma separated.
    #[arg(long, value_delimiter = ',', default_value = "1")]
    threads: Vec<usize>,
    /// Timed passes (median reported) after one warm-up pass.
    #[arg(long, default_value_t = 5)]
    passes: usize,
    /// Builds timed (median reported).
    #[arg(long, default_value_t = 5)]
    builds: usize,
    /// Also trace the rays in this order.
    #[arg(long)]
    order: Option<Order>,
    /// Also trace each order eight consecutive rays at a time, as packets (reported as
    /// `file+packets`, `morton+packets`).
    #[arg(long)]
    packets: bool,
    /// One JSON object per line instead of text.
    #[arg(long)]
    json: bool,
}

pub fn run(args: BenchArgs) -> Result<(), String> {
    match args.command {
        BenchCommand::Rays(a) => run_rays(a),
        BenchCommand::Render(a) => super::bench_render::run(a),
    }
}

fn run_rays(a: RaysArgs) -> Result<(), String> {
    let start = std::time::Instant::now();
    let loaded = load_mesh(&a.mesh, 0).map_err(|e| e.to_string())?;
    // on standard error, so that `--json` output stays one object a line
    eprintln!(
        "loaded {}: {} triangles in {:.2} s",
        a.mesh.display(),
        loaded.meshes.iter().map(|m| m.mesh.len()).sum::<usize>(),
        start.elapsed().as_secs_f64()
    );
    if loaded.degenerate > 0 {
        eprintln!(
            "warning: {}: {} degenerate triangles skipped",
            a.mesh.display(),
            loaded.degenerate
        );
    }
    let mut meshes = loaded.meshes;
    if meshes.len() != 1 {
        return Err(format!(
            "{}: {} meshes; the benchmark needs exactly one",
            a.mesh.display(),
            meshes.len()
        ));
    }
    let m = meshes.remove(0);
    let source_face = m.source_face;
    let shapes = Shapes {
        meshes: vec![m.mesh],
        ..Shapes::default()
    };
    let ray_list = rays::read_rays(&a.rays)?;
    let reference = a.hits.as_deref().map(rays::read_hits).transpose()?;
    if let Some(r) = &reference {
        if r.len() != ray_list.len() {
            return Err(format!(
                "{} rays but {} reference hits",
                ray_list.len(),
                r.len()
            ));
        }
    }
    let setup = Setup {
        shapes: &shapes,
        source_face: &source_face,
        rays: &ray_list,
        rays_name: a
            .rays
            .file_name()
            .map(|f| f.to_string_lossy().into_owned())
            .unwrap_or_default(),
        reference: reference.as_deref(),
        builds: a.builds.max(1),
        passes: a.passes.max(1),
    };
    let morton = (a.order == Some(Order::Morton)).then(|| rays::morton_order(&ray_list));
    for &threads in &a.threads {
        let t = threads.max(1);
        let mut reports = bench::run(&setup, t, None, "file", false)?;
        if a.packets {
            reports.extend(bench::run(&setup, t, None, "file+packets", true)?);
        }
        if let Some(o) = &morton {
            reports.extend(bench::run(&setup, t, Some(o), "morton", false)?);
            if a.packets {
                reports.extend(bench::run(&setup, t, Some(o), "morton+packets", true)?);
            }
        }
        for r in reports {
            out!("{}", if a.json { r.to_json() } else { r.to_text() });
        }
    }
    // after the timed builds, whose first one measures the peak memory; on standard error
    // like the load time, in the terms of Embree's `verbose=2` to compare the trees
    eprintln!(
        "tree: {}",
        snell::accel::bvh::Bvh::build(&shapes).statistics()
    );
    Ok(())
}
