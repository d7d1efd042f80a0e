//! The traversal floor of a render: the rays a render traces, traced again alone, by Snell
//! and (through the shared Embree runner) by Embree. What the rays alone cost bounds how fast
//! any renderer that traces them at that speed can render the scene, however cheap its
//! shading: `snell bench render --floor`.
//!
//! The rays are recorded from a render on one thread (`accel::recording`), in the packets
//! the path tracer made. Snell traces them again in those packets; Embree gets them as ray
//! files (closest-hit rays, then shadow rays) in the format of `../shared/bench/README.md`,
//! which has no ray ends: shadow rays reach Embree unbounded, and every origin moved a little
//! along its ray ([`as_written`]). Snell traces the rays so written too, so that the two are
//! compared on the same rays, and its time for the rays as the render traced them says how
//! far that moves the cost.

use crate::accel::lanes;
use crate::accel::recording::{Query, RayLog};
use crate::geometry::{Ray, Shapes};
use crate::render::render;
use crate::scene::Scene;
use glam::Vec3;
use rayon::prelude::*;
use std::io::Write;
use std::path::Path;
use std::time::Instant;

/// Queries a rayon task traces again.
const CHUNK: usize = 256;

/// The rays of a render of `scene` at `spp` samples a pixel, recorded on one thread.
pub fn record(scene: &Scene, spp: u32) -> Result<RayLog, String> {
    let mut scene = scene.clone();
    scene.image.spp = spp;
    let recording = scene.record_rays();
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .map_err(|e| e.to_string())?;
    pool.install(|| render(&scene, &|| {}));
    drop(scene);
    let log = recording.log.lock().unwrap_or_else(|e| e.into_inner());
    Ok(log.clone())
}

/// The queries as a ray file gives them (`../shared/bench/README.md`: origins and
/// directions, traced with t_min = 0 and t_max = +inf): unit directions, no end, and each
/// origin moved `eps` along its direction. Snell moves a ray's origin off its surface by a
/// few ulps and rejects hits within that rounding error (`accel::watertight`); a tracer
/// that starts at t = 0 may find the surface the ray leaves, and stop there. `eps` of
/// 1e-5 times the scene's diagonal is the offset the shared ray files use.
pub fn as_written(queries: &[Query], eps: f32) -> Vec<Query> {
    queries
        .iter()
        .map(|q| {
            let mut q = *q;
            for r in &mut q.rays {
                let d = r.dir.normalize_or_zero();
                *r = Ray::new(r.origin + d * eps, d);
            }
            q
        })
        .collect()
}

/// 1e-5 times the diagonal of the scene's meshes' bounds: the `eps` of [`as_written`].
pub fn written_offset(scene: &Scene) -> f32 {
    let (mut lo, mut hi) = (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY));
    for p in scene.shapes.meshes.iter().flat_map(|m| &m.positions) {
        (lo, hi) = (lo.min(*p), hi.max(*p));
    }
    1e-5 * (hi - lo).length()
}

/// Seconds to trace `queries` again on the current rayon pool: the median of `repeats`
/// passes after one warm-up pass.
pub fn time_replay(scene: &Scene, queries: &[Query], occlusion: bool, repeats: usize) -> f64 {
    let (accel, shapes): (_, &Shapes) = (scene.accel(), &scene.shapes);
    let mut times = Vec::new();
    for pass in 0..=repeats.max(1) {
        let start = Instant::now();
        let hits: usize = queries
            .par_chunks(CHUNK)
            .map(|c| RayLog::replay(accel, shapes, c, occlusion))
            .sum();
        std::hint::black_box(hits);
        if pass > 0 {
            times.push(start.elapsed().as_secs_f64());
        }
    }
    times.sort_by(f64::total_cmp);
    times[times.len() / 2]
}

/// Writes the scene's triangles (world space) to `prefix.ply` and the rays of `closest` and
/// `shadow` (queries [`as_written`]) to `prefix.coh.rays` and `prefix.inc.rays`, the files
/// `../shared/bench/embree/run.sh PREFIX` traces. Only scenes of triangle meshes.
pub fn write_for_embree(
    scene: &Scene,
    closest: &[Query],
    shadow: &[Query],
    prefix: &Path,
) -> Result<(), String> {
    let s = &scene.shapes;
    if !(s.spheres.is_empty() && s.planes.is_empty() && s.disks.is_empty()) {
        return Err("the traversal floor takes scenes of triangle meshes only".into());
    }
    let with_ext = |ext: &str| {
        let mut p = prefix.as_os_str().to_owned();
        p.push(ext);
        std::path::PathBuf::from(p)
    };
    let io = |p: &Path, e: std::io::Error| format!("{}: {e}", p.display());
    // binary little-endian PLY: float x, y, z vertices and list uchar int faces
    let ply = with_ext(".ply");
    let vertices: usize = s.meshes.iter().map(|m| m.positions.len()).sum();
    let faces: usize = s.meshes.iter().map(|m| m.len()).sum();
    let mut out = Vec::new();
    write!(
        out,
        "ply\nformat binary_little_endian 1.0\nelement vertex {vertices}\nproperty float x\n\
         property float y\nproperty float z\nelement face {faces}\n\
         property list uchar int vertex_indices\nend_header\n"
    )
    .map_err(|e| io(&ply, e))?;
    for m in &s.meshes {
        for p in &m.positions {
            for c in p.to_array() {
                out.extend(c.to_le_bytes());
            }
        }
    }
    let mut base = 0u32;
    for m in &s.meshes {
        for t in &m.indices {
            out.push(3);
            for i in t {
                out.extend((base + i).to_le_bytes());
            }
        }
        base += m.positions.len() as u32;
    }
    std::fs::write(&ply, out).map_err(|e| io(&ply, e))?;
    for (ext, queries) in [(".coh.rays", closest), (".inc.rays", shadow)] {
        let path = with_ext(ext);
        let mut out = Vec::with_capacity(RayLog::rays(queries) * 24);
        for q in queries {
            for r in lanes(q.active).map(|l| &q.rays[l]) {
                for c in r.origin.to_array().into_iter().chain(r.dir.to_array()) {
                    out.extend(c.to_le_bytes());
                }
            }
        }
        std::fs::write(&path, out).map_err(|e| io(&path, e))?;
    }
    Ok(())
}

/// The best wall-clock rate, in Mrays/s, among the lines of the Embree runner's output for
/// ray set `set` ("coherent" or "incoherent"), `threads` and an API that starts with
/// `query` ('i' closest hit, 'o' occlusion); with the API's name.
pub fn best_embree_rate(
    output: &str,
    set: &str,
    query: char,
    threads: usize,
) -> Option<(String, f64)> {
    // TRACE embree3 MESH medium RAYSET API THREADS NRAYS WALL_MRAYS_MED ...
    output
        .lines()
        .filter_map(|line| {
            let f: Vec<&str> = line.split('\t').collect();
            (f.len() > 8
                && f[0] == "TRACE"
                && f[4] == set
                && f[5].starts_with(query)
                && f[6].parse() == Ok(threads))
            .then(|| Some((f[5].to_owned(), f[8].parse::<f64>().ok()?)))
            .flatten()
        })
        .max_by(|a, b| a.1.total_cmp(&b.1))
}

/// The hit fraction the Embree runner reports for ray set `set` (the same on all its lines
/// of the set: that of its one-ray closest-hit reference).
pub fn embree_hit_fraction(output: &str, set: &str) -> Option<f64> {
    output.lines().find_map(|line| {
        let f: Vec<&str> = line.split('\t').collect();
        (f.len() > 12 && f[0] == "TRACE" && f[4] == set)
            .then(|| f[12].parse().ok())
            .flatten()
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_best_embree_rate_is_read_from_the_runner_lines() {
        let out = "BUILD\tembree3\tx\n\
            TRACE\tembree3\tcbox\tmedium\tcoherent\ti1\t2\t100\t26.1\t24\t30\t15\t0.9\t0\n\
            TRACE\tembree3\tcbox\tmedium\tcoherent\ti8\t2\t100\t65.4\t61\t67\t54\t0.9\t0\n\
            TRACE\tembree3\tcbox\tmedium\tcoherent\ti16\t1\t100\t99.0\t61\t67\t54\t0.9\t0\n\
            TRACE\tembree3\tcbox\tmedium\tcoherent\to8\t2\t100\t80.0\t61\t67\t54\t0.9\t0\n\
            TRACE\tembree3\tcbox\tmedium\tincoherent\ti8\t2\t100\t90.0\t61\t67\t54\t0.9\t0\n";
        // the 1-thread i16, the occlusion o8 and the other ray set are not candidates
        assert_eq!(
            best_embree_rate(out, "coherent", 'i', 2),
            Some(("i8".to_owned(), 65.4))
        );
        assert_eq!(
            best_embree_rate(out, "coherent", 'o', 2),
            Some(("o8".to_owned(), 80.0))
        );
        assert_eq!(best_embree_rate(out, "incoherent", 'o', 2), None);
        assert_eq!(embree_hit_fraction(out, "coherent"), Some(0.9));
        assert_eq!(embree_hit_fraction(out, "elsewhere"), None);
    }
}
