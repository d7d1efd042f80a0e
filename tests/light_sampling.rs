//! Issue #18, area lights sampled by solid angle: a triangle of an emissive mesh is chosen by
//! area and then sampled uniformly in the solid angle it subtends (Arvo 1995) where that is
//! neither tiny nor nearly a hemisphere. Checked here on Mitsuba's Cornell box light and on a
//! large light close to its receivers (`scenes/bench/near_light.xml`): every sample's density
//! is the one `Emitters::pdf` gives for the point a ray in its direction finds (what MIS
//! needs), the directions have that density (a chi-square over sub-triangles whose exact
//! solid angles give the expected counts), and, measured by the ignored test, what it saves
//! against area sampling at equal samples per pixel.

use snell::film::{compare, read_exr};
use snell::formats::{load_scene, LoadedScene};
use snell::geometry::Ray;
use snell::lights::{AreaSource, Emitter};
use snell::sampling::spherical_triangle::solid_angle;
use snell::sampling::SampleRng;
use snell::Vec3;
use std::path::{Path, PathBuf};

fn root(rel: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(rel)
}

/// The scene's emissive mesh: its index and triangles.
fn light_mesh(s: &LoadedScene) -> (u32, Vec<[Vec3; 3]>) {
    let mesh = s
        .scene
        .emitters
        .list
        .iter()
        .find_map(|e| match e {
            Emitter::Area(l) => match &l.source {
                AreaSource::Mesh { mesh, .. } => Some(*mesh),
                _ => None,
            },
            _ => None,
        })
        .expect("an emissive mesh");
    let m = &s.scene.shapes.meshes[mesh as usize];
    let tris = (0..m.len())
        .map(|i| {
            let t = m.triangle(i);
            [t.a, t.b, t.c]
        })
        .collect();
    (mesh, tris)
}

/// Receivers below the light's centre, straight below and off to the side.
fn receivers(tris: &[[Vec3; 3]], at: &[(f32, f32)]) -> Vec<Vec3> {
    let centre = tris.iter().flatten().fold(Vec3::ZERO, |s, &v| s + v) / (3 * tris.len()) as f32;
    let t = tris[0];
    let n = (t[1] - t[0]).cross(t[2] - t[0]).normalize();
    let side = (t[1] - t[0]).normalize();
    let edge = (t[1] - t[0])
        .length()
        .max((t[2] - t[1]).length())
        .max((t[0] - t[2]).length());
    // the light emits along n: receivers on that side, `at` (distance, offset to the side)
    // in units of its triangles' longest edge
    at.iter()
        .map(|&(d, s)| centre + edge * (d * n + s * side))
        .collect()
}

#[test]
fn sampled_densities_are_those_mis_finds() {
    for scene in [
        root("../shared/scenes/mitsuba/cbox.xml"),
        root("scenes/bench/near_light.xml"),
    ] {
        let s = load_scene(&scene).unwrap();
        let (mesh, tris) = light_mesh(&s);
        let mut rng = SampleRng::new(0x11, 0, 0, 0);
        let (mut by_solid_angle, mut checked) = (0, 0);
        // far (sampling it by area), near and very near, and to the side (grazing)
        let at = [(3.0, 0.0), (0.4, 0.0), (0.04, 0.0), (0.3, 0.6), (0.05, 1.0)];
        for p in receivers(&tris, &at) {
            for _ in 0..2000 {
                let Some(ls) = s.scene.emitters.sample(
                    &s.scene.shapes,
                    &s.scene.materials,
                    p,
                    rng.next_f32(),
                    (rng.next_f32(), rng.next_f32()),
                ) else {
                    continue;
                };
                let hit = s
                    .scene
                    .intersect(&Ray::new(p, ls.wi))
                    .expect("the light is hit");
                // skip where another surface is in front of the light
                let snell::shapes::PrimitiveId::Triangle { mesh: m, .. } = hit.prim else {
                    continue;
                };
                if m != mesh {
                    continue;
                }
                let target = ls.target.unwrap();
                assert!(
                    (hit.point - target).length() < 1e-3 * (1.0 + (target - p).length()),
                    "{}: the sample's point {target} is not where its direction hits, {}",
                    scene.display(),
                    hit.point
                );
                let pdf = s.scene.emitters.pdf(&s.scene.shapes, p, ls.wi, &hit);
                assert!(
                    (pdf - ls.pdf).abs() <= 2e-3 * ls.pdf,
                    "{}: at {p} sampled with density {}, MIS finds {pdf}",
                    scene.display(),
                    ls.pdf
                );
                checked += 1;
                // a solid-angle sample's density does not depend on where in its triangle
                let d2 = (hit.point - p).length_squared();
                let area_pdf = d2 / (hit.geo_normal.dot(ls.wi).abs() * area(&tris));
                if (area_pdf - pdf).abs() > 1e-3 * pdf {
                    by_solid_angle += 1;
                }
            }
        }
        assert!(checked > 5000, "{checked}");
        // both ways are checked: receivers near the light sample it by solid angle, far ones
        // by area
        assert!(
            by_solid_angle > checked / 5 && by_solid_angle < checked * 4 / 5,
            "{by_solid_angle} of {checked} by solid angle"
        );
    }
}

fn area(tris: &[[Vec3; 3]]) -> f32 {
    tris.iter()
        .map(|t| 0.5 * (t[1] - t[0]).cross(t[2] - t[0]).length())
        .sum()
}

/// The four spherical triangles of `t` split at its edges' midpoints.
fn split([a, b, c]: [Vec3; 3]) -> [[Vec3; 3]; 4] {
    let m = |x: Vec3, y: Vec3| (x + y).normalize();
    let (ab, bc, ca) = (m(a, b), m(b, c), m(c, a));
    [[a, ab, ca], [ab, b, bc], [ca, bc, c], [ab, bc, ca]]
}

fn inside(w: Vec3, [a, b, c]: [Vec3; 3]) -> bool {
    let s = a.dot(b.cross(c)).signum();
    [a.cross(b), b.cross(c), c.cross(a)]
        .iter()
        .all(|n| n.dot(w) * s >= -2e-6)
}

/// Chi-square of the light's sampled directions over 64 spherical sub-triangles of each of
/// its triangles, expecting P(triangle) Ω_sub / Ω_triangle in each (exact: the triangle is
/// chosen by area, the direction uniform in its solid angle), from receivers near the light.
#[test]
fn directions_follow_the_solid_angle_density() {
    let s = load_scene(&root("scenes/bench/near_light.xml")).unwrap();
    let (_, tris) = light_mesh(&s);
    let total = area(&tris);
    let n = 400_000;
    // all near enough for both triangles to be sampled by solid angle
    let at = [(0.4, 0.0), (0.04, 0.0), (0.2, 0.3), (0.02, 0.45)];
    for (k, p) in receivers(&tris, &at).into_iter().enumerate() {
        let mut bins: Vec<([Vec3; 3], f64)> = Vec::new();
        for t in &tris {
            let sph = t.map(|v| (v - p).normalize());
            let omega = solid_angle(sph[0], sph[1], sph[2]) as f64;
            let choice = (0.5 * (t[1] - t[0]).cross(t[2] - t[0]).length() / total) as f64;
            let mut parts = vec![sph];
            for _ in 0..3 {
                parts = parts.iter().flat_map(|t| split(*t)).collect();
            }
            for b in parts {
                let e = choice * solid_angle(b[0], b[1], b[2]) as f64 / omega;
                bins.push((b, e * n as f64));
            }
        }
        let mut counts = vec![0u32; bins.len()];
        let mut rng = SampleRng::new(0x5eed + k as u64, 0, 0, 0);
        for _ in 0..n {
            let ls = s
                .scene
                .emitters
                .sample(
                    &s.scene.shapes,
                    &s.scene.materials,
                    p,
                    rng.next_f32(),
                    (rng.next_f32(), rng.next_f32()),
                )
                .expect("a sample");
            // the sub-triangle it falls in (the first, on a shared edge)
            let i = bins
                .iter()
                .position(|(b, _)| inside(ls.wi, *b))
                .expect("inside the light");
            counts[i] += 1;
        }
        let chi2: f64 = bins
            .iter()
            .zip(&counts)
            .map(|((_, e), &o)| (o as f64 - e).powi(2) / e)
            .sum();
        // 127 degrees of freedom: P(chi2 > 185.4) = 5e-4
        assert!(chi2 < 185.4, "receiver {k} at {p}: chi2 {chi2}");
    }
}

/// What sampling by solid angle saves: relative MSE at equal spp against area sampling (as
/// Mitsuba samples triangles), on Mitsuba's Cornell box (against its reference) and on
/// `near_light.xml` (against a 2048 spp render of Snell's own). Prints the figures:
/// `cargo test --release --test light_sampling -- --ignored --nocapture`.
#[test]
#[ignore]
fn solid_angle_sampling_saves_noise() {
    for (scene, reference, spp) in [
        (
            "../shared/scenes/mitsuba/cbox.xml",
            Some("../shared/scenes/mitsuba/refs/cbox.exr"),
            64,
        ),
        ("scenes/bench/near_light.xml", None, 64),
    ] {
        let s = load_scene(&root(scene)).unwrap();
        let mut by_area = load_scene(&root(scene)).unwrap();
        by_area.scene.emitters.sample_triangles_by_area();
        let render = |l: &LoadedScene, spp: u32, seed: u64| {
            let mut settings = l.settings.clone();
            settings.image.spp = spp;
            settings.image.seed = seed;
            snell::render::render(&l.scene, &settings, &|| {}).image
        };
        let reference = match reference {
            Some(r) => read_exr(&root(r)).unwrap(),
            None => render(&s, 2048, 99),
        };
        let (mut sa, mut ar) = (0.0, 0.0);
        let seeds = [1, 2, 3, 4];
        for seed in seeds {
            let start = std::time::Instant::now();
            sa += compare(&render(&s, spp, seed), &reference, 16).relative_mse;
            let t_sa = start.elapsed().as_secs_f64();
            let start = std::time::Instant::now();
            ar += compare(&render(&by_area, spp, seed), &reference, 16).relative_mse;
            let t_ar = start.elapsed().as_secs_f64();
            eprintln!("{scene} seed {seed}: {t_sa:.2} s by solid angle, {t_ar:.2} s by area");
        }
        let n = seeds.len() as f64;
        eprintln!(
            "{scene}, {spp} spp: relative MSE {:.5} by solid angle, {:.5} by area (ratio {:.3})",
            sa / n,
            ar / n,
            sa / ar
        );
    }
}
