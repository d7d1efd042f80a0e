//! The traversal floor of a render: the rays a render traces, traced again alone, by Snell
//! and by Embree. What the rays alone cost bounds how fast any renderer that traces them at
//! that speed can render the scene, however cheap its shading: `snell bench render --floor`.
//!
//! The rays are recorded from a render on one thread (`accel::recording`), in the packets
//! the path tracer made. Snell traces them again in those packets. Embree gets them as ray
//! files with their intervals (`bench/embree_bounded.cpp`: the ray files of
//! `../shared/bench` have no ray ends, and a render's shadow rays end at the light), each
//! origin moved a little along its ray ([`as_written`]); Snell traces the rays so written
//! too, so that both are timed on the same rays and find the same hits.

use crate::accel::lanes;
use crate::accel::recording::{Query, RayLog};
use crate::render::render;
use crate::scene::Scene;
use crate::settings::RenderSettings;
use crate::shapes::Shapes;
use glam::Vec3;
use rayon::prelude::*;
use std::io::Write;
use std::path::Path;
use std::time::Instant;

/// Queries a rayon task traces again.
const CHUNK: usize = 256;

/// The rays of a render of `scene` at `spp` samples a pixel, recorded on one thread.
pub fn record(scene: &Scene, settings: &RenderSettings, spp: u32) -> Result<RayLog, String> {
    let mut scene = scene.clone();
    let mut settings = settings.clone();
    settings.image.spp = spp;
    let recording = scene.record_rays();
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .map_err(|e| e.to_string())?;
    pool.install(|| render(&scene, &settings, &|| {}));
    drop(scene);
    let mut log = recording.log.lock().unwrap_or_else(|e| e.into_inner());
    Ok(std::mem::take(&mut *log))
}

/// The queries as the ray files give them to Embree: each origin moved `eps` along its ray,
/// to the same end point. Snell moves a ray's origin off its surface by a few ulps and
/// rejects hits within that rounding error (`accel::watertight`); Embree, from t = 0, may
/// find the surface a ray leaves and stop there. `eps` of 1e-5 times the scene's diagonal
/// is the offset the shared ray files use.
pub fn as_written(queries: &[Query], eps: f32) -> Vec<Query> {
    queries
        .iter()
        .map(|q| {
            let mut q = *q;
            for r in &mut q.rays {
                let step = eps / r.dir.length();
                if step.is_finite() {
                    r.origin += r.dir * step;
                    r.t_max -= step;
                }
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
/// `shadow` to `prefix.closest.rays8` and `prefix.shadow.rays8` (float32 origin, direction,
/// t_min, t_max: the files of `bench/embree_bounded.cpp`). Only scenes of triangle meshes.
pub fn write_for_embree(
    scene: &Scene,
    closest: &[Query],
    shadow: &[Query],
    prefix: &Path,
) -> Result<(), String> {
    let s = &scene.shapes;
    if !s.analytic.is_empty() {
        return Err("the traversal floor takes scenes of triangle meshes only".into());
    }
    let io = |p: &Path, e: std::io::Error| format!("{}: {e}", p.display());
    // binary little-endian PLY: float x, y, z vertices and list uchar int faces
    let ply = with_extension(prefix, ".ply");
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
    for p in s.meshes.iter().flat_map(|m| &m.positions) {
        for c in p.to_array() {
            out.extend(c.to_le_bytes());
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
    for (ext, queries) in [(".closest.rays8", closest), (".shadow.rays8", shadow)] {
        let path = with_extension(prefix, ext);
        let mut out = Vec::with_capacity(RayLog::rays(queries) * 32);
        for q in queries {
            for r in lanes(q.active).map(|l| &q.rays[l]) {
                let o = r.origin.to_array().into_iter();
                for c in o.chain(r.dir.to_array()).chain([r.t_min, r.t_max]) {
                    out.extend(c.to_le_bytes());
                }
            }
        }
        std::fs::write(&path, out).map_err(|e| io(&path, e))?;
    }
    Ok(())
}

/// `prefix` with `ext` appended.
pub fn with_extension(prefix: &Path, ext: &str) -> std::path::PathBuf {
    let mut p = prefix.as_os_str().to_owned();
    p.push(ext);
    p.into()
}

/// The API and the rate (Mrays/s) of the fastest of the lines `BOUNDED API THREADS NRAYS
/// MRAYS HITS` of `bench/embree_bounded.cpp`'s output, with the hits it found.
pub fn best_embree_rate(output: &str) -> Option<(String, f64, usize)> {
    output
        .lines()
        .filter_map(|line| {
            let f: Vec<&str> = line.split('\t').collect();
            (f.len() == 6 && f[0] == "BOUNDED")
                .then(|| {
                    Some((
                        f[1].to_owned(),
                        f[4].parse::<f64>().ok()?,
                        f[5].parse().ok()?,
                    ))
                })
                .flatten()
        })
        .max_by(|a, b| a.1.total_cmp(&b.1))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::Ray;

    #[test]
    fn the_best_embree_rate_is_read_from_the_runner_lines() {
        let out = "BOUNDED\ti1\t2\t100\t26.1\t90\n\
            BOUNDED\ti8\t2\t100\t65.4\t90\n\
            skip this\n\
            BOUNDED\ti16\t2\t100\tnan?\t90\n";
        assert_eq!(best_embree_rate(out), Some(("i8".to_owned(), 65.4, 90)));
        assert_eq!(best_embree_rate("nothing"), None);
    }

    #[test]
    fn written_rays_end_where_they_ended() {
        let q = Query {
            rays: [Ray {
                origin: Vec3::new(1.0, 2.0, 3.0),
                dir: Vec3::new(0.0, 4.0, 0.0),
                t_min: 0.0,
                t_max: 1.0,
                depth: 0,
            }; crate::accel::PACKET],
            active: 1,
            single: true,
        };
        let w = as_written(&[q], 0.5)[0].rays[0];
        assert_eq!(w.origin, Vec3::new(1.0, 2.5, 3.0));
        assert_eq!(w.origin + w.dir * w.t_max, Vec3::new(1.0, 6.0, 3.0));
        let mut unbounded = q;
        unbounded.rays[0].t_max = f32::INFINITY;
        assert_eq!(
            as_written(&[unbounded], 0.5)[0].rays[0].t_max,
            f32::INFINITY
        );
    }
}
