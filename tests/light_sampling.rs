//! Issue #18, area lights sampled by solid angle: a triangle of an emissive mesh is chosen by
//! area and then sampled uniformly in the solid angle it subtends (Arvo 1995), and a mesh that
//! is one rectangle is sampled uniformly in its solid angle as a whole (Ureña et al. 2013),
//! where that is neither tiny nor nearly a hemisphere and the receiver is near. Checked here
//! on Mitsuba's Cornell box light and on large lights close to their receivers
//! (`scenes/bench/near_light.xml`, `wall_light.xml`), all rectangles: every sample's density
//! is the one `Emitters::pdf` gives for the point a ray in its direction finds (what MIS
//! needs), that density integrates to 1 over the light, the directions have that density (a
//! chi-square over sub-triangles whose exact solid angles give the expected counts), as
//! rectangles and as two triangles; and, measured by the ignored test, what it saves against
//! area sampling at equal samples per pixel.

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
    for (scene, as_triangles) in [
        (root("../shared/scenes/mitsuba/cbox.xml"), false),
        (root("scenes/bench/near_light.xml"), false),
        (root("scenes/bench/wall_light.xml"), false),
        (root("../shared/scenes/mitsuba/cbox.xml"), true),
        (root("scenes/bench/near_light.xml"), true),
    ] {
        let mut s = load_scene(&scene).unwrap();
        for sampler in s.scene.emitters.mesh_samplers_mut() {
            assert!(
                sampler.rectangle.is_some(),
                "{}: a rectangle",
                scene.display()
            );
            if as_triangles {
                sampler.rectangle = None;
            }
        }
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
/// chosen by area, the direction uniform in its solid angle), from receivers near the light;
/// sampled as a rectangle, Ω_sub / Ω_rectangle.
#[test]
fn directions_follow_the_solid_angle_density() {
    for as_triangles in [true, false] {
        directions_follow_the_solid_angle_density_of("scenes/bench/near_light.xml", as_triangles);
    }
    directions_follow_the_solid_angle_density_of("scenes/bench/wall_light.xml", false);
}

fn directions_follow_the_solid_angle_density_of(scene: &str, as_triangles: bool) {
    let mut s = load_scene(&root(scene)).unwrap();
    if as_triangles {
        s.scene
            .emitters
            .mesh_samplers_mut()
            .for_each(|m| m.rectangle = None);
    }
    let (_, tris) = light_mesh(&s);
    let total = area(&tris);
    let rectangle_omega = |p: Vec3| -> f64 {
        tris.iter()
            .map(|t| {
                let sph = t.map(|v| (v - p).normalize());
                solid_angle(sph[0], sph[1], sph[2]) as f64
            })
            .sum()
    };
    let n = 400_000;
    // all near enough for both triangles to be sampled by solid angle
    let at = [(0.4, 0.0), (0.04, 0.0), (0.2, 0.3), (0.02, 0.45)];
    for (k, p) in receivers(&tris, &at).into_iter().enumerate() {
        let mut bins: Vec<([Vec3; 3], f64)> = Vec::new();
        for t in &tris {
            let sph = t.map(|v| (v - p).normalize());
            let (omega, choice) = if as_triangles {
                (
                    solid_angle(sph[0], sph[1], sph[2]) as f64,
                    (0.5 * (t[1] - t[0]).cross(t[2] - t[0]).length() / total) as f64,
                )
            } else {
                (rectangle_omega(p), 1.0)
            };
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
        assert!(
            chi2 < 185.4,
            "{scene} (as triangles: {as_triangles}), receiver {k} at {p}: chi2 {chi2}"
        );
    }
}

/// The density MIS finds integrates to 1 over the light: Σ pdf(q) cos_q / |q - p|² dA over the
/// midpoints of a 300 x 300 grid of each triangle's parallelogram (the half inside it, those
/// on its diagonal counted half), from receivers far, near, grazing and beside, whether the
/// light is sampled by area, by solid angle or, at the edge of `NEAR_RECTANGLE`, either way.
#[test]
fn the_density_integrates_to_one() {
    let s = load_scene(&root("scenes/bench/near_light.xml")).unwrap();
    let (mesh, tris) = light_mesh(&s);
    let m = &s.scene.shapes.meshes[mesh as usize];
    let at = [
        (3.0, 0.0),
        (0.4, 0.0),
        (0.1, 0.2),
        (0.3, 0.6),
        (0.05, 1.0),
        (0.02, 0.6),
        (
            snell::shapes::NEAR_RECTANGLE * 0.6,
            snell::shapes::NEAR_RECTANGLE * 0.79,
        ),
    ];
    const N: usize = 300;
    for p in receivers(&tris, &at) {
        let mut integral = 0.0f64;
        for (t, tri) in tris.iter().enumerate() {
            let cell = (tri[1] - tri[0]).cross(tri[2] - tri[0]).length() as f64 / (N * N) as f64;
            for i in 0..N {
                for j in 0..N - i {
                    let (b1, b2) = ((i as f32 + 0.5) / N as f32, (j as f32 + 0.5) / N as f32);
                    let weight = if i + j == N - 1 { 0.5 } else { 1.0 };
                    let d = m.triangle(t).point_at(b1, b2) - p;
                    let hit = m.surface(t, d.length(), b1, b2, mesh, false);
                    let wi = (hit.point - p).normalize();
                    let pdf = s.scene.emitters.pdf(&s.scene.shapes, p, wi, &hit) as f64;
                    let cos = hit.geo_normal.dot(wi).abs() as f64;
                    let d2 = (hit.point - p).length_squared() as f64;
                    integral += weight * pdf * cos / d2 * cell;
                }
            }
        }
        assert!((integral - 1.0).abs() < 3e-3, "at {p}: {integral}");
    }
}

/// Receivers in the light's plane (inside and outside it), on its edge and very far away get
/// finite samples and densities from the rectangle's sampler.
#[test]
fn degenerate_receivers_give_no_nan() {
    let s = load_scene(&root("scenes/bench/near_light.xml")).unwrap();
    let (_, tris) = light_mesh(&s);
    let [a, b, c] = tris[0];
    let centre = tris.iter().flatten().fold(Vec3::ZERO, |s, &v| s + v) / 6.0;
    let n = (b - a).cross(c - a).normalize();
    let receivers = [
        centre,
        a,
        0.5 * (a + b),
        a + 1.5 * (b - a),
        a + 1.0001 * (b - a) + 1e-6 * n,
        centre + 1e-7 * n,
        centre - 1e-7 * n,
        centre + 1e7 * n,
        centre + 1e6 * (b - a),
    ];
    let mut rng = SampleRng::new(0xdead, 0, 0, 0);
    for p in receivers {
        for _ in 0..2000 {
            let u = (rng.next_f32(), rng.next_f32());
            if let Some(ls) =
                s.scene
                    .emitters
                    .sample(&s.scene.shapes, &s.scene.materials, p, rng.next_f32(), u)
            {
                assert!(
                    ls.wi.is_finite() && ls.pdf.is_finite() && ls.radiance.is_finite(),
                    "at {p}: {ls:?}"
                );
            }
        }
    }
}

/// What sampling by solid angle saves: relative MSE at equal spp against area sampling (as
/// Mitsuba samples triangles and rectangles), on Mitsuba's Cornell box (against its
/// reference), `wall_light.xml` (against Mitsuba's, tests/refs/wall_light.py) and
/// `near_light.xml` (against a 2048 spp render of Snell's own), with the rectangles sampled as
/// such from receivers within `near` diagonals of their centres (∞: always), or as two
/// spherical triangles; and the render times, in rounds that alternate the ways (the machine's
/// speed drifts; the time is the process's CPU time, which other processes' load does not
/// lengthen as it does the wall-clock time, though they still slow it some). Prints the
/// figures:
/// `cargo test --release --test light_sampling -- --ignored --nocapture`.
#[test]
#[ignore]
fn solid_angle_sampling_saves_noise() {
    #[derive(Clone, Copy, Debug)]
    enum Way {
        Area,
        Triangles,
        Rectangle(f32),
    }
    let ways = [
        Way::Area,
        Way::Triangles,
        Way::Rectangle(0.5),
        Way::Rectangle(1.0),
        Way::Rectangle(2.0),
        Way::Rectangle(f32::INFINITY),
    ];
    for (scene, reference, spp) in [
        (
            "../shared/scenes/mitsuba/cbox.xml",
            Some("../shared/scenes/mitsuba/refs/cbox.exr"),
            64,
        ),
        (
            "scenes/bench/wall_light.xml",
            Some("tests/refs/wall_light.exr"),
            64,
        ),
        ("scenes/bench/near_light.xml", None, 64),
    ] {
        let scenes: Vec<LoadedScene> = ways
            .iter()
            .map(|way| {
                let mut s = load_scene(&root(scene)).unwrap();
                match *way {
                    Way::Area => s.scene.emitters.sample_triangles_by_area(),
                    Way::Triangles => s
                        .scene
                        .emitters
                        .mesh_samplers_mut()
                        .for_each(|m| m.rectangle = None),
                    Way::Rectangle(near) => s
                        .scene
                        .emitters
                        .mesh_samplers_mut()
                        .for_each(|m| m.rectangle.as_mut().unwrap().set_near(near)),
                }
                s
            })
            .collect();
        let render = |l: &LoadedScene, spp: u32, seed: u64| {
            let mut settings = l.settings.clone();
            settings.image.spp = spp;
            settings.image.seed = seed;
            snell::render::render(&l.scene, &settings, &|| {}).image
        };
        let reference = match reference {
            Some(r) => read_exr(&root(r)).unwrap(),
            None => render(&scenes[3], 2048, 99),
        };
        let mut mse = vec![0.0; ways.len()];
        let mut time = vec![0.0; ways.len()];
        let seeds = [1, 2, 3, 4, 5, 6];
        for seed in seeds {
            // alternate the order from round to round
            for k in 0..ways.len() {
                let w = if seed % 2 == 0 { k } else { ways.len() - 1 - k };
                let start = cpu_seconds();
                let image = render(&scenes[w], spp, seed);
                time[w] += cpu_seconds() - start;
                mse[w] += compare(&image, &reference, 16).relative_mse;
            }
        }
        eprintln!("{scene}, {spp} spp, {} seeds:", seeds.len());
        for (w, way) in ways.iter().enumerate() {
            let relative = mse[w] / mse[0];
            let speed = time[w] / time[0];
            eprintln!(
                "  {way:<16?} relMSE {:.5}  vs area {relative:.3}  time {speed:.3}  relMSE x time {:.3}",
                mse[w] / seeds.len() as f64,
                relative * speed
            );
        }
    }
}

/// The CPU time the process has used, all threads (utime + stime of /proc/self/stat, in
/// clock ticks of 1/100 s).
fn cpu_seconds() -> f64 {
    let stat = std::fs::read_to_string("/proc/self/stat").unwrap();
    // the fields after the command's closing parenthesis: state is field 3, utime 14
    let rest = &stat[stat.rfind(')').unwrap() + 2..];
    let fields: Vec<&str> = rest.split_whitespace().collect();
    let ticks: f64 = fields[11].parse::<f64>().unwrap() + fields[12].parse::<f64>().unwrap();
    ticks / 100.0
}

/// What a light sample costs, by area, as two spherical triangles and as a spherical
/// rectangle, from receivers near `near_light.xml`'s light (all sampled by solid angle):
/// the best of 7 rounds of 10^6 samples each, the ways alternating. Prints the figures:
/// `cargo test --release --test light_sampling -- --ignored --nocapture sample_cost`.
#[test]
#[ignore]
fn light_sample_cost() {
    let mut ways: Vec<(&str, LoadedScene)> = ["area", "triangles", "rectangle"]
        .into_iter()
        .map(|w| (w, load_scene(&root("scenes/bench/near_light.xml")).unwrap()))
        .collect();
    ways[0].1.scene.emitters.sample_triangles_by_area();
    ways[1]
        .1
        .scene
        .emitters
        .mesh_samplers_mut()
        .for_each(|m| m.rectangle = None);
    let (_, tris) = light_mesh(&ways[2].1);
    let ps = receivers(&tris, &[(0.1, 0.0), (0.3, 0.2), (0.05, 0.4), (0.5, 0.1)]);
    let mut best = [f64::INFINITY; 3];
    let n = 1_000_000;
    for round in 0..7 {
        for k in 0..3 {
            let w = if round % 2 == 0 { k } else { 2 - k };
            let s = &ways[w].1;
            let mut rng = SampleRng::new(round, 0, 0, 0);
            let mut sum = 0.0f32;
            let start = std::time::Instant::now();
            for i in 0..n {
                let p = ps[i % ps.len()];
                let u = (rng.next_f32(), rng.next_f32());
                if let Some(ls) = s.scene.emitters.sample(
                    &s.scene.shapes,
                    &s.scene.materials,
                    p,
                    rng.next_f32(),
                    u,
                ) {
                    sum += ls.pdf + ls.wi.x;
                }
            }
            let t = start.elapsed().as_secs_f64() * 1e9 / n as f64;
            std::hint::black_box(sum);
            best[w] = best[w].min(t);
        }
    }
    for (w, (name, _)) in ways.iter().enumerate() {
        eprintln!(
            "{name:<10} {:.1} ns a sample ({:.2} x by area)",
            best[w],
            best[w] / best[0]
        );
    }
}
