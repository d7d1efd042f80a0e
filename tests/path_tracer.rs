//! The path tracer against Mitsuba 3 and against analytic scenes (issue #5, items 4, 6, 7).
//! Release mode, seeded; each scene takes a few seconds.

mod common;

use common::{bits, render_on_threads};
use snell::film::{compare, read_exr, Image};
use snell::formats::{load_scene, parse_scene, LoadedScene};
use snell::render::{render, RenderOutput};
use snell::sampling::SamplerKind;
use snell::Vec3;
use std::path::{Path, PathBuf};

fn shared(rel: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../shared/scenes/mitsuba")
        .join(rel)
}

fn run(s: &LoadedScene) -> RenderOutput {
    render(&s.scene, &s.settings, &|| {})
}

/// Mitsuba 3.9.1's own relative MSE at 64 spp against these references (issue #5).
const MITSUBA_RELMSE_64SPP: [(&str, f64); 4] = [
    ("cbox", 0.0044),
    ("whitted", 0.0011),
    ("furnace", 0.00021),
    ("point_light", 0.000067),
];

/// The largest deviation of a 16 x 16 tile's mean from the reference's, in standard errors of
/// the difference (ours from the per-pixel variances, the reference's scaled by its 4096 spp).
fn worst_tile_z(
    ours: &Image,
    variance: &Image,
    reference: &Image,
    ref_spp: f32,
    spp: f32,
) -> (f64, u32, u32) {
    let mut worst = (0.0, 0, 0);
    for ty in 0..ours.height / 16 {
        for tx in 0..ours.width / 16 {
            let (mut a, mut r, mut v) = (glam::DVec3::ZERO, glam::DVec3::ZERO, glam::DVec3::ZERO);
            for y in ty * 16..ty * 16 + 16 {
                for x in tx * 16..tx * 16 + 16 {
                    a += ours.get(x, y).as_dvec3();
                    r += reference.get(x, y).as_dvec3();
                    v += variance.get(x, y).as_dvec3();
                }
            }
            let n = 256.0;
            let var = v / (n * n) * (1.0 + (spp / ref_spp) as f64);
            let z = ((a - r) / n).abs() / var.max(glam::DVec3::splat(1e-12)).powf(0.5);
            if z.max_element() > worst.0 {
                worst = (z.max_element(), tx, ty);
            }
        }
    }
    worst
}

#[test]
fn agrees_with_mitsuba_on_every_reference_scene() {
    for (name, mitsuba_relmse) in MITSUBA_RELMSE_64SPP {
        agrees_with_mitsuba(name, mitsuba_relmse, SamplerKind::Stratified);
    }
}

/// The same criteria with Owen-scrambled Sobol points (issue #5, item 3's `sobol_burley`).
#[test]
fn agrees_with_mitsuba_with_sobol_points() {
    for (name, mitsuba_relmse) in MITSUBA_RELMSE_64SPP {
        agrees_with_mitsuba(name, mitsuba_relmse, SamplerKind::Sobol);
    }
}

/// Channel means within 1%, no 16x16 tile off by 5 standard errors, relative MSE at most
/// Mitsuba's own at 64 spp, and no dropped samples.
fn agrees_with_mitsuba(name: &str, mitsuba_relmse: f64, sampler: SamplerKind) {
    let mut s = load_scene(&shared(&format!("{name}.xml"))).unwrap();
    assert_eq!(s.settings.image.spp, 64);
    s.settings.image.sampler = sampler;
    let out = run(&s);
    let reference = read_exr(&shared(&format!("refs/{name}.exr"))).unwrap();
    let c = compare(&out.image, &reference, 16);
    let (z, tx, ty) = worst_tile_z(&out.image, &out.variance, &reference, 4096.0, 64.0);
    eprintln!(
        "{name}, {sampler:?}: relative MSE {:.3e} (Mitsuba {mitsuba_relmse:e}), mean deviation {:.3}%, worst tile ({tx}, {ty}) at {z:.2} standard errors, {} samples dropped",
        c.relative_mse,
        100.0 * c.mean_deviation,
        out.rays.dropped
    );
    assert_eq!(out.rays.dropped, 0, "{name}: NaN or infinite samples");
    assert!(
        c.mean_deviation < 0.01,
        "{name}: channel means {:?} vs {:?}",
        c.mean,
        c.reference_mean
    );
    assert!(
        z < 5.0,
        "{name}: tile ({tx}, {ty}) is {z:.2} standard errors off"
    );
    assert!(
        c.relative_mse <= mitsuba_relmse,
        "{name}: relative MSE {} > Mitsuba's {mitsuba_relmse}",
        c.relative_mse
    );
}

/// The independent sampler (what the XML files name) is unbiased too: channel means within 1%.
#[test]
fn independent_sampler_agrees_in_the_mean() {
    for name in ["cbox", "whitted"] {
        let mut s = load_scene(&shared(&format!("{name}.xml"))).unwrap();
        s.settings.image.sampler = SamplerKind::Independent;
        let out = run(&s);
        let reference = read_exr(&shared(&format!("refs/{name}.exr"))).unwrap();
        let c = compare(&out.image, &reference, 16);
        assert!(
            c.mean_deviation < 0.01,
            "{name}: {:?} vs {:?}",
            c.mean,
            c.reference_mean
        );
    }
}

/// Mitsuba 3's `test_integrators.py` (peer-tests.md): with max_depth 1, the pixel that sees the
/// Cornell box light reads its radiance [18.387, 13.9873, 6.75357].
#[test]
fn cbox_light_pixel_at_depth_one() {
    let mut s = load_scene(&shared("cbox.xml")).unwrap();
    s.settings.integrator = s.settings.integrator.with_max_depth(1);
    s.settings.image.spp = 4;
    let img = run(&s).image;
    // the light spans rows 32 to 41 of the image around the centre column
    let light = img.get(128, 36);
    assert!(
        (light - Vec3::new(18.387, 13.9873, 6.75357))
            .abs()
            .max_element()
            < 1e-3,
        "{light:?}"
    );
    // nothing else is lit at depth 1
    assert_eq!(img.get(128, 200), Vec3::ZERO);
}

fn analytic(toml: &str) -> Image {
    run(&parse_scene(Path::new("analytic.toml"), toml).unwrap_or_else(|e| panic!("{e}"))).image
}

fn assert_all(img: &Image, expected: f32, tolerance: f32, what: &str) {
    let mean = img.mean();
    for c in mean.to_array() {
        assert!(
            (c - expected).abs() <= tolerance,
            "{what}: mean {mean:?}, expected {expected} +- {tolerance}"
        );
    }
}

const INSIDE_SPHERE: &str = r#"
[camera]
eye = [0, 0, 0]
look_at = [0, 0, 1]
fov = 60
[image]
width = 10
height = 10
spp = 256
[integrator]
type = "path"
max_depth = 8
"#;

/// pbrt-v4 `integrators_test.cpp` (peer-tests.md): the camera at the centre of a unit sphere
/// of albedo 0.5, depth 8, 10 x 10 pixels, 256 spp: 1 +- 0.025 for a point light of π, four of
/// π/4, or the sphere itself emitting 0.5.
#[test]
fn pbrt_camera_inside_a_diffuse_sphere() {
    let sphere = "[materials.half]\ntype = \"diffuse\"\nreflectance = [0.5, 0.5, 0.5]\n[[shapes]]\ntype = \"sphere\"\ncenter = [0, 0, 0]\nradius = 1\nmaterial = \"half\"\n";
    let light = |i: f32| {
        format!("[[lights]]\ntype = \"point\"\nposition = [0, 0, 0]\nintensity = [{i}, {i}, {i}]\n")
    };
    let pi = std::f32::consts::PI;
    assert_all(
        &analytic(&format!("{INSIDE_SPHERE}{sphere}{}", light(pi))),
        1.0,
        0.025,
        "one point light",
    );
    assert_all(
        &analytic(&format!(
            "{INSIDE_SPHERE}{sphere}{}",
            light(pi / 4.0).repeat(4)
        )),
        1.0,
        0.025,
        "four point lights",
    );
    let emitting = sphere.replace(
        "reflectance = [0.5, 0.5, 0.5]\n",
        "reflectance = [0.5, 0.5, 0.5]\nemission = [0.5, 0.5, 0.5]\n",
    );
    assert_all(
        &analytic(&format!("{INSIDE_SPHERE}{emitting}")),
        1.0,
        0.025,
        "emitting sphere",
    );
}

/// Nori's furnace (peer-tests.md): the camera inside a closed cube that emits L = 1 and has
/// albedo a: the path tracer gives 1 / (1 - a), the Whitted integrator (the emission counted
/// as a light once) 1 + a.
#[test]
fn nori_furnace_cube() {
    for (a, path_expected, whitted_expected) in [(0.5f32, 2.0f32, 1.5f32), (0.8, 5.0, 1.8)] {
        let scene = |integrator: &str| {
            format!(
                r#"
[camera]
eye = [0, 0, 0]
look_at = [0, 0, 1]
fov = 60
[image]
width = 8
height = 8
spp = 64
[integrator]
{integrator}
[materials.wall]
type = "diffuse"
reflectance = [{a}, {a}, {a}]
emission = [1, 1, 1]
[[shapes]]
type = "box"
min = [-1, -1, -1]
max = [1, 1, 1]
material = "wall"
"#
            )
        };
        let path = analytic(&scene("type = \"path\"\nmax_depth = -1"));
        assert_all(
            &path,
            path_expected,
            0.02 * path_expected,
            &format!("path, albedo {a}"),
        );
        let whitted = analytic(&scene("type = \"whitted\""));
        assert_all(
            &whitted,
            whitted_expected,
            0.01 * whitted_expected,
            &format!("whitted, albedo {a}"),
        );
    }
}

/// pbrt-v4's triangle light over a floor (peer-tests.md): (albedo / π) E = 0.0898394 for the
/// closed-form irradiance E of the triangle at the origin.
#[test]
fn pbrt_triangle_light_over_a_floor() {
    let img = analytic(
        r#"
[camera]
eye = [0, 0.01, 0]
look_at = [0, 0, 0]
up = [0, 0, 1]
fov = 1e-4
[image]
width = 1
height = 1
spp = 16384
[integrator]
type = "path"
max_depth = 8
[materials.floor]
type = "diffuse"
reflectance = [0.5, 0.5, 0.5]
[materials.light]
type = "diffuse"
reflectance = [0, 0, 0]
emission = [1, 1, 1]
[[shapes]]
type = "quad"
corner = [-10, 0, -10]
edge1 = [0, 0, 20]
edge2 = [20, 0, 0]
material = "floor"
[[shapes]]
type = "triangle"
vertices = [[-0.443432, 0.596366, 0.495985], [-0.320397, 0.0677699, -0.229359], [0.0341197, 0.11415, -0.343049]]
material = "light"
"#,
    );
    let v = img.get(0, 0).x;
    assert!((v - 0.0898394).abs() < 0.0898394 * 0.005, "{v}");
}

/// A lone convex diffuse sphere of albedo a in a constant environment of radiance 1 reads a
/// everywhere on it, and the background reads 1 (peer-tests.md).
#[test]
fn lone_sphere_in_a_constant_environment() {
    let img = analytic(
        r#"
background = [1, 1, 1]
[camera]
eye = [0, 0, 4]
look_at = [0, 0, 0]
fov = 40
[image]
width = 16
height = 16
spp = 1024
[integrator]
type = "path"
[materials.grey]
type = "diffuse"
reflectance = [0.7, 0.7, 0.7]
[[shapes]]
type = "sphere"
center = [0, 0, 0]
radius = 1
material = "grey"
"#,
    );
    // the centre 4 x 4 pixels see the sphere, the corners the environment
    for (x, y) in [(7, 7), (8, 8), (7, 8), (8, 7)] {
        assert!(
            (img.get(x, y).x - 0.7).abs() < 0.01,
            "({x}, {y}): {:?}",
            img.get(x, y)
        );
    }
    assert_eq!(img.get(0, 0), Vec3::ONE);
}

/// The path tracer's image does not depend on the number of threads (issue #5, item 3).
#[test]
fn path_tracer_is_bit_identical_on_one_and_two_threads() {
    let mut s = load_scene(&shared("cbox.xml")).unwrap();
    s.settings.image.width = 40;
    s.settings.image.height = 40;
    s.settings.image.spp = 8;
    for sampler in [
        SamplerKind::Stratified,
        SamplerKind::Independent,
        SamplerKind::Sobol,
    ] {
        s.settings.image.sampler = sampler;
        assert_eq!(
            bits(&render_on_threads(&s, 1)),
            bits(&render_on_threads(&s, 2)),
            "{sampler:?}"
        );
    }
}

/// The paths of a pixel's samples traced together, in batches with packets of rays
/// (`PathIntegrator::radiance_batch`, what renders use), give each sample exactly the
/// radiance that `PathIntegrator::radiance` gives it alone: the Cornell box and the dragon
/// mesh under an area light; a full batch and a partly filled one (77 = 64 + 13 samples), in
/// working memory reused from batch to batch and from pixel to pixel.
#[test]
fn paths_traced_together_equal_one_path_at_a_time() {
    use snell::integrators::path::{PathBatch, BATCH};
    use snell::integrators::{Integrator, PathIntegrator, RayCounts};
    use snell::sampling::PixelSampler;
    let dragon = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/bench/dragon_area.xml");
    let mut compared = 0;
    for scene in [shared("cbox.xml"), dragon] {
        let s = load_scene(&scene).unwrap();
        let Integrator::Path(settings) = s.settings.integrator else {
            panic!("{}: not the path tracer", scene.display());
        };
        let p = PathIntegrator::new(settings);
        let camera = s.settings.camera(&s.scene);
        let spp = 77;
        let mut batch = PathBatch::new();
        for (x, y) in [(128, 128), (40, 200), (200, 30), (130, 160), (10, 10)] {
            let pixel =
                PixelSampler::new(s.settings.image.sampler, s.settings.image.seed, x, y, spp);
            let ray = |rng: &mut snell::sampling::Sampler| {
                let (dx, dy) = s.settings.image.filter.place(rng.next_2d());
                camera.ray(x as f32 + dx, y as f32 + dy)
            };
            let mut counts = RayCounts::default();
            let alone: Vec<Vec3> = (0..spp)
                .map(|i| {
                    let mut rng = pixel.sample(i);
                    let r = ray(&mut rng);
                    p.radiance(&s.scene, &r, &mut rng, &mut counts)
                })
                .collect();
            for first in (0..spp).step_by(BATCH) {
                let n = (spp - first).min(BATCH as u32);
                let mut rngs: Vec<_> = (first..first + n).map(|i| pixel.sample(i)).collect();
                let rays: Vec<_> = rngs.iter_mut().map(ray).collect();
                let mut together = vec![Vec3::NAN; n as usize];
                p.radiance_batch(
                    &s.scene,
                    &mut batch,
                    &rays,
                    &mut rngs,
                    &mut together,
                    &mut counts,
                );
                for (l, t) in together.iter().enumerate() {
                    let a = alone[first as usize + l];
                    let b = |v: Vec3| v.to_array().map(f32::to_bits);
                    assert_eq!(b(*t), b(a), "{} pixel {x},{y}", scene.display());
                    compared += (a != Vec3::ZERO) as usize;
                }
            }
        }
    }
    assert!(compared > 400, "only {compared} lit samples compared");
}

/// A render's rays written down (`accel::recording`, for `bench render --floor`) are all
/// the rays it counts, recording leaves its image bit for bit as it was, and the rays traced
/// again in their packets find what each finds alone: in the Cornell box most closest-hit
/// rays a surface (some camera rays and bounces leave by the open front) and some shadow
/// rays blocked by the boxes; and as written for Embree, nearly the same.
#[test]
fn recorded_rays_are_the_rays_of_the_render() {
    use snell::accel::recording::RayLog;
    let mut s = load_scene(&shared("cbox.xml")).unwrap();
    s.settings.image.width = 24;
    s.settings.image.height = 24;
    s.settings.image.spp = 8;
    let one = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    let plain = one.install(|| run(&s));
    let mut recorded = s.clone();
    let recording = recorded.scene.record_rays();
    let out = one.install(|| run(&recorded));
    assert_eq!(
        bits(&plain.image),
        bits(&out.image),
        "recording changed the image"
    );
    let log = recording.log.lock().unwrap().clone();
    let counts = out.rays;
    let (closest, shadow) = (RayLog::rays(&log.closest), RayLog::rays(&log.occlusion));
    assert_eq!(closest as u64, counts.camera + counts.secondary);
    assert_eq!(shadow as u64, counts.shadow);
    assert!(shadow > 1000, "{counts:?}");
    // `floor::record` makes the same recording
    let again = snell::bench::floor::record(&s.scene, &s.settings, 8).unwrap();
    assert_eq!(RayLog::rays(&again.closest), closest);
    assert_eq!(RayLog::rays(&again.occlusion), shadow);
    // traced again in their packets, they find what each finds alone
    let one_by_one = |queries: &[snell::accel::recording::Query], occlusion: bool| {
        let mut n = 0;
        for q in queries {
            for l in (0..8).filter(|l| q.active & (1 << l) != 0) {
                n += if occlusion {
                    s.scene.occluded(&q.rays[l]) as usize
                } else {
                    s.scene.intersect(&q.rays[l]).is_some() as usize
                };
            }
        }
        n
    };
    let hits = RayLog::replay(s.scene.accel(), &s.scene.shapes, &log.closest, false);
    assert_eq!(hits, one_by_one(&log.closest, false));
    assert!(hits > closest / 2 && hits < closest, "{hits} of {closest}");
    let blocked = RayLog::replay(s.scene.accel(), &s.scene.shapes, &log.occlusion, true);
    assert_eq!(blocked, one_by_one(&log.occlusion, true));
    assert!(blocked > 0 && blocked < shadow / 2, "{blocked} of {shadow}");
    // as written for Embree, the origins moved 1e-5 of the diagonal of the box (which spans
    // a little more than [-1, 1]^3) along the rays: the same hits but for a few at edges
    let eps = snell::bench::floor::written_offset(&s.scene);
    assert!(eps > 1e-5 * 12f32.sqrt() && eps < 1e-5 * 3.5, "{eps}");
    let written = snell::bench::floor::as_written(&log.occlusion, eps);
    let blocked_written = RayLog::replay(s.scene.accel(), &s.scene.shapes, &written, true);
    assert!(
        blocked_written.abs_diff(blocked) * 1000 <= shadow,
        "{blocked_written} {blocked}"
    );
    let written = snell::bench::floor::as_written(&log.closest, eps);
    let hits_written = RayLog::replay(s.scene.accel(), &s.scene.shapes, &written, false);
    assert!(
        hits_written.abs_diff(hits) * 1000 <= closest,
        "{hits_written} {hits}"
    );
}

/// `bench render --floor` writes only scenes of triangle meshes for Embree, and says so for
/// others (a sphere here); for the Cornell box it writes its 36 triangles and 32 bytes a ray.
#[test]
fn floor_files_for_embree() {
    use snell::accel::recording::RayLog;
    use snell::bench::floor::{record, with_extension, write_for_embree};
    let dir = std::env::temp_dir().join(format!("snell-floor-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let sphere = "[materials.half]\ntype = \"diffuse\"\nreflectance = [0.5, 0.5, 0.5]\n[[shapes]]\ntype = \"sphere\"\ncenter = [0, 0, 0]\nradius = 1\nmaterial = \"half\"\n";
    let s = parse_scene(
        Path::new("sphere.toml"),
        &format!("{INSIDE_SPHERE}{sphere}"),
    )
    .unwrap();
    let err = write_for_embree(&s.scene, &[], &[], &dir.join("sphere")).unwrap_err();
    assert!(err.contains("triangle meshes only"), "{err}");
    let mut s = load_scene(&shared("cbox.xml")).unwrap();
    (s.settings.image.width, s.settings.image.height) = (8, 8);
    let log = record(&s.scene, &s.settings, 2).unwrap();
    let prefix = dir.join("cbox");
    write_for_embree(&s.scene, &log.closest, &log.occlusion, &prefix).unwrap();
    let ply = std::fs::read(with_extension(&prefix, ".ply")).unwrap();
    let header = String::from_utf8_lossy(&ply[..200]).into_owned();
    assert!(header.contains("element face 36\n"), "{header}");
    let len = |ext| {
        std::fs::metadata(with_extension(&prefix, ext))
            .unwrap()
            .len() as usize
    };
    assert_eq!(len(".closest.rays8"), 32 * RayLog::rays(&log.closest));
    assert_eq!(len(".shadow.rays8"), 32 * RayLog::rays(&log.occlusion));
    std::fs::remove_dir_all(&dir).unwrap();
}
