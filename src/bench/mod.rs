//! Benchmarks of the acceleration structure on the shared ray files, measured the way the
//! Embree runner measures (`shared/bench/embree/bench.cpp`), so both can be compared in one
//! run on one machine.
//!
//! Timing: wall clock (`std::time::Instant`) per pass, median of `passes` passes after one
//! warm-up pass. CPU time: the process's user + system time from `/proc/self/stat` (fields
//! 14 and 15, in USER_HZ = 100 ticks a second as Linux always reports there) summed over the
//! timed passes, and Mrays per CPU-second = all rays of those passes / that time; where
//! `/proc` is not available, wall time x threads. Mrays per CPU-second is robust
//! to other load on the machine, wall Mrays/s is not.

pub mod floor;
pub mod rays;

use crate::accel::{Accel, PACKET};
use crate::geometry::Ray;
use crate::shapes::{PrimitiveHit, PrimitiveId, Shapes};
use rayon::prelude::*;
use rays::{classify, closest_mismatch, Mismatch, RefHit};
use std::time::Instant;

/// Rays a rayon task traces.
const CHUNK: usize = 4096;

/// The query measured.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Query {
    Closest,
    Any,
}

impl Query {
    pub fn name(self) -> &'static str {
        match self {
            Query::Closest => "closest",
            Query::Any => "any",
        }
    }
}

/// One measurement.
#[derive(Clone, Debug)]
pub struct Report {
    pub rays_name: String,
    pub order: &'static str,
    pub query: Query,
    pub threads: usize,
    pub rays: usize,
    pub mrays_per_s: f64,
    pub mrays_per_s_min: f64,
    pub mrays_per_s_max: f64,
    pub mrays_per_cpu_s: f64,
    pub hit_fraction: f64,
    /// Disagreements with the reference hits (`None` without a reference).
    pub mismatches: Option<usize>,
    /// The mismatches by kind (see [`Mismatch`]): ties, reference wrong, near the origin,
    /// unexplained.
    pub mismatch_kinds: [usize; 4],
    pub build_ms: f64,
    pub build_ms_min: f64,
    pub bvh_bytes_per_triangle: f64,
    pub mesh_bytes_per_triangle: f64,
    /// The most memory the process's first build held at once (on the pool of the first
    /// thread count), as resident bytes a triangle: the peak resident size during it, less
    /// that before it; `None` where it cannot be read. Pages are counted whole, huge pages
    /// too. Later builds reuse memory the allocator kept, which this cannot see, so every
    /// report carries the first build's figure.
    pub build_peak_bytes_per_triangle: Option<f64>,
}

impl Report {
    /// One JSON object (no external dependency: the fields are numbers and fixed strings).
    pub fn to_json(&self) -> String {
        format!(
            concat!(
                "{{\"rays\":\"{}\",\"order\":\"{}\",\"query\":\"{}\",\"threads\":{},\"nrays\":{},",
                "\"mrays_per_s\":{:.4},\"mrays_per_s_min\":{:.4},\"mrays_per_s_max\":{:.4},",
                "\"mrays_per_cpu_s\":{:.4},\"hit_fraction\":{:.6},\"mismatches\":{},",
                "\"mismatch_ties\":{},\"mismatch_reference_wrong\":{},\"mismatch_near_origin\":{},",
                "\"mismatch_unexplained\":{},",
                "\"build_ms\":{:.3},\"build_ms_min\":{:.3},\"bvh_bytes_per_triangle\":{:.2},\"mesh_bytes_per_triangle\":{:.2},",
                "\"build_peak_bytes_per_triangle\":{}}}"
            ),
            self.rays_name.replace(['"', '\\'], "_"),
            self.order,
            self.query.name(),
            self.threads,
            self.rays,
            self.mrays_per_s,
            self.mrays_per_s_min,
            self.mrays_per_s_max,
            self.mrays_per_cpu_s,
            self.hit_fraction,
            self.mismatches
                .map_or("null".to_string(), |m| m.to_string()),
            self.mismatch_kinds[0],
            self.mismatch_kinds[1],
            self.mismatch_kinds[2],
            self.mismatch_kinds[3],
            self.build_ms,
            self.build_ms_min,
            self.bvh_bytes_per_triangle,
            self.mesh_bytes_per_triangle,
            self.build_peak_bytes_per_triangle
                .map_or("null".to_string(), |b| format!("{b:.1}")),
        )
    }

    /// One human-readable line.
    pub fn to_text(&self) -> String {
        format!(
            "{:<12} {:<6} {:<7} threads {:>2}: {:>8.3} Mrays/s (min {:.3} max {:.3}), {:>7.3} Mrays/CPU-s, hits {:.4}, mismatches {}, build {:.1} ms (min {:.1}), BVH {:.1} B/tri ({:.1} with mesh, {} at the build's peak)",
            self.rays_name,
            self.order,
            self.query.name(),
            self.threads,
            self.mrays_per_s,
            self.mrays_per_s_min,
            self.mrays_per_s_max,
            self.mrays_per_cpu_s,
            self.hit_fraction,
            match self.mismatches {
                None => "-".to_string(),
                Some(0) => "0".to_string(),
                Some(m) => {
                    let [tie, wrong, origin, other] = self.mismatch_kinds;
                    format!(
                        "{m} (in f64: {tie} ties, {wrong} where the reference is wrong, \
                         {origin} at the origin, {other} unexplained)"
                    )
                }
            },
            self.build_ms,
            self.build_ms_min,
            self.bvh_bytes_per_triangle,
            self.mesh_bytes_per_triangle,
            self.build_peak_bytes_per_triangle
                .map_or("-".to_string(), |b| format!("{b:.0}")),
        )
    }
}

/// The process's CPU time in seconds (user + system), if `/proc/self/stat` is readable.
pub fn process_cpu_seconds() -> Option<f64> {
    let stat = std::fs::read_to_string("/proc/self/stat").ok()?;
    // the command name (field 2) is in parentheses and may contain spaces
    let rest = &stat[stat.rfind(')')? + 2..];
    let f: Vec<&str> = rest.split_whitespace().collect();
    // rest starts at field 3; utime and stime are fields 14 and 15
    let utime: f64 = f.get(11)?.parse().ok()?;
    let stime: f64 = f.get(12)?.parse().ok()?;
    Some((utime + stime) / 100.0)
}

/// The index of a hit primitive among those of its kind (a triangle's within its mesh: the
/// benchmark has one).
#[inline]
fn primitive_index(prim: PrimitiveId) -> u32 {
    match prim {
        PrimitiveId::Triangle { index, .. } => index,
        PrimitiveId::Shape(i) => i,
        PrimitiveId::Instanced { prim, .. } => prim,
    }
}

fn median(v: &mut [f64]) -> f64 {
    v.sort_by(|a, b| a.total_cmp(b));
    v[v.len() / 2]
}

/// What the benchmark runs on.
pub struct Setup<'a> {
    pub shapes: &'a Shapes,
    /// For each triangle of mesh 0, the file's primitive index (what the reference hits name).
    pub source_face: &'a [u32],
    pub rays: &'a [Ray],
    pub rays_name: String,
    pub reference: Option<&'a [RefHit]>,
    pub builds: usize,
    pub passes: usize,
}

impl Setup<'_> {
    /// The vertices of the file's primitive `face` (mesh 0), if there is one.
    fn triangle_of_face(&self, face: u32) -> Option<[glam::Vec3; 3]> {
        let mesh = self.shapes.meshes.first()?;
        // mismatches are few: a search per one is cheap
        let index = if self.source_face.is_empty() {
            face as usize
        } else {
            self.source_face.iter().position(|&f| f == face)?
        };
        (index < mesh.len()).then(|| {
            let t = mesh.triangle(index);
            [t.a, t.b, t.c]
        })
    }
}

/// Build time (median and minimum ms) and the structure built on the current rayon pool.
pub fn time_builds(shapes: &Shapes, builds: usize) -> (f64, f64, Accel, Option<usize>) {
    let mut times = Vec::with_capacity(builds);
    // the peak is measured at the process's first build only: later builds reuse memory the
    // allocator kept from earlier ones, which the resident size does not see again
    static FIRST_PEAK: std::sync::OnceLock<Option<usize>> = std::sync::OnceLock::new();
    let measuring = FIRST_PEAK.get().is_none();
    let before = if measuring { rss_peak_reset() } else { None };
    let mut accel = Accel::build(shapes);
    if measuring {
        let peak = before.and_then(|b| Some(rss_kib("VmHWM")?.saturating_sub(b) * 1024));
        let _ = FIRST_PEAK.set(peak);
    }
    let peak = FIRST_PEAK.get().copied().flatten();
    for _ in 0..builds {
        drop(accel);
        let start = Instant::now();
        accel = Accel::build(shapes);
        times.push(start.elapsed().as_secs_f64() * 1e3);
    }
    let min = times.iter().cloned().fold(f64::INFINITY, f64::min);
    (median(&mut times), min, accel, peak)
}

/// A field of /proc/self/status in KiB (`VmRSS`, `VmHWM`), on Linux.
fn rss_kib(field: &str) -> Option<usize> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with(field))?;
    line.split_whitespace().nth(1)?.parse().ok()
}

/// Resets the process's peak resident size to its current one (writing 5 to
/// /proc/self/clear_refs, Linux 4.0+) and returns that size in KiB, so that the peak after a
/// build, less this, is what the build needed at its most: the measure Embree's runner
/// reports as `PEAK_BYTES`. `None` where that is not possible.
fn rss_peak_reset() -> Option<usize> {
    std::fs::write("/proc/self/clear_refs", "5").ok()?;
    let rss = rss_kib("VmRSS")?;
    // the peak must have been reset to the current size, or the difference means nothing
    (rss_kib("VmHWM")? <= rss + 64).then_some(rss)
}

/// Up to eight rays as a packet and the mask of its lanes in use.
fn packet_of(rays: &[Ray]) -> ([Ray; PACKET], u32) {
    let mut packet = [rays[0]; PACKET];
    packet[..rays.len()].copy_from_slice(rays);
    (packet, (1u32 << rays.len()) - 1)
}

/// Traces the rays in the order `order` (indices into `setup.rays`), both queries, on a pool of
/// `threads` threads: one at a time, or eight consecutive rays at a time as a packet
/// (`packets`, [`Accel::intersect8`]).
pub fn run(
    setup: &Setup,
    threads: usize,
    order: Option<&[u32]>,
    order_name: &'static str,
    packets: bool,
) -> Result<Vec<Report>, String> {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| e.to_string())?;
    let (build_ms, build_ms_min, accel, build_peak) =
        pool.install(|| time_builds(setup.shapes, setup.builds));
    let n_tri: usize = setup.shapes.meshes.iter().map(|m| m.len()).sum();
    let (bvh_bytes, bvh_triangles) = match &accel {
        Accel::Bvh(b) => (b.bytes(), b.triangles.max(1)),
        Accel::Linear | Accel::Recording(_) | Accel::TwoLevel(_) => (0, n_tri.max(1)),
    };
    let mesh_bytes: usize = setup
        .shapes
        .meshes
        .iter()
        .map(|m| m.positions.len() * 12 + m.indices.len() * 12 + m.normals.len() * 12)
        .sum();
    let ordered: Vec<Ray> = match order {
        Some(o) => o.iter().map(|&i| setup.rays[i as usize]).collect(),
        None => setup.rays.to_vec(),
    };
    let n = ordered.len();
    let mut reports = Vec::new();
    // the closest hits stay for classifying the any-hit query's mismatches; the timed loop
    // stores each ray's primitive index and distance (8 bytes, as Embree's runner stores
    // primID and tfar), which are named as the file names them after the timing
    let mut closest: Vec<RefHit> = vec![None; n];
    let mut raw: Vec<(u32, f32)> = vec![(u32::MAX, 0.0); n];
    for query in [Query::Closest, Query::Any] {
        let mut any = vec![false; n];
        let mut walls = Vec::new();
        let mut cpu_total = 0.0;
        let mut wall_total = 0.0;
        for pass in 0..=setup.passes {
            let cpu0 = process_cpu_seconds();
            let start = Instant::now();
            pool.install(|| match query {
                Query::Closest => raw
                    .par_chunks_mut(CHUNK)
                    .zip(ordered.par_chunks(CHUNK))
                    .for_each(|(out, rays)| {
                        let index_and_t = |h: Option<PrimitiveHit>| match h {
                            Some(h) => (primitive_index(h.prim), h.t),
                            None => (u32::MAX, 0.0),
                        };
                        if packets {
                            for (o, r) in out.chunks_mut(PACKET).zip(rays.chunks(PACKET)) {
                                let (packet, active) = packet_of(r);
                                let hits = accel.intersect8(setup.shapes, &packet, active);
                                for (o, h) in o.iter_mut().zip(hits) {
                                    *o = index_and_t(h);
                                }
                            }
                        } else {
                            for (o, r) in out.iter_mut().zip(rays) {
                                *o = index_and_t(accel.intersect(setup.shapes, r));
                            }
                        }
                    }),
                Query::Any => any
                    .par_chunks_mut(CHUNK)
                    .zip(ordered.par_chunks(CHUNK))
                    .for_each(|(out, rays)| {
                        if packets {
                            for (o, r) in out.chunks_mut(PACKET).zip(rays.chunks(PACKET)) {
                                let (packet, active) = packet_of(r);
                                let blocked = accel.occluded8(setup.shapes, &packet, active);
                                for (l, o) in o.iter_mut().enumerate() {
                                    *o = blocked & (1 << l) != 0;
                                }
                            }
                        } else {
                            for (o, r) in out.iter_mut().zip(rays) {
                                *o = accel.occluded(setup.shapes, r);
                            }
                        }
                    }),
            });
            let wall = start.elapsed().as_secs_f64();
            let cpu = match (cpu0, process_cpu_seconds()) {
                (Some(a), Some(b)) => Some(b - a),
                _ => None,
            };
            if pass > 0 {
                walls.push(n as f64 / wall / 1e6);
                // without /proc: wall time x threads (an upper bound of the CPU time)
                cpu_total += cpu.unwrap_or(wall * threads as f64);
                wall_total += wall;
            }
        }
        if query == Query::Closest {
            for (c, &(index, t)) in closest.iter_mut().zip(&raw) {
                *c = (index != u32::MAX).then(|| {
                    let face = setup.source_face.get(index as usize).copied();
                    (face.unwrap_or(index), t)
                });
            }
        }
        let hits = match query {
            Query::Closest => closest.iter().filter(|h| h.is_some()).count(),
            Query::Any => any.iter().filter(|&&h| h).count(),
        };
        let mut mismatch_kinds = [0usize; 4];
        let mismatches = setup.reference.map(|reference| {
            let refs = |i: usize| reference[order.map_or(i, |o| o[i] as usize)];
            let wrong: Vec<usize> = match query {
                Query::Closest => (0..n)
                    .filter(|&i| closest_mismatch(closest[i], refs(i)))
                    .collect(),
                Query::Any => (0..n).filter(|&i| any[i] != refs(i).is_some()).collect(),
            };
            for &i in &wrong {
                let ours = match query {
                    Query::Closest => closest[i],
                    Query::Any => closest[i].filter(|_| any[i]),
                };
                let kind = classify(&ordered[i], ours, refs(i), |face| {
                    setup.triangle_of_face(face)
                });
                mismatch_kinds[match kind {
                    Mismatch::Tie => 0,
                    Mismatch::ReferenceWrong => 1,
                    Mismatch::NearOrigin => 2,
                    Mismatch::Unexplained => 3,
                }] += 1;
            }
            wrong.len()
        });
        let min = walls.iter().cloned().fold(f64::INFINITY, f64::min);
        let max = walls.iter().cloned().fold(0.0, f64::max);
        reports.push(Report {
            rays_name: setup.rays_name.clone(),
            order: order_name,
            query,
            threads,
            rays: n,
            mrays_per_s: median(&mut walls),
            mrays_per_s_min: min,
            mrays_per_s_max: max,
            // over all timed passes together: /proc counts CPU time in 10 ms ticks
            // (under 5 ticks is too coarse: then wall x threads)
            mrays_per_cpu_s: (setup.passes * n) as f64
                / if cpu_total >= 0.05 {
                    cpu_total
                } else {
                    wall_total * threads as f64
                }
                / 1e6,
            hit_fraction: hits as f64 / n.max(1) as f64,
            mismatches,
            mismatch_kinds,
            build_ms,
            build_ms_min,
            bvh_bytes_per_triangle: bvh_bytes as f64 / bvh_triangles as f64,
            mesh_bytes_per_triangle: (bvh_bytes + mesh_bytes) as f64 / bvh_triangles as f64,
            build_peak_bytes_per_triangle: build_peak.map(|b| b as f64 / bvh_triangles as f64),
        });
    }
    Ok(reports)
}
