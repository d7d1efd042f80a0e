//! The particle tracer (issue #18, item 6): against Snell's own path tracer on a diffuse
//! scene, against Mitsuba 3.9.1's `ptracer` on a scene of its own (tests/refs/ptracer.xml),
//! its determinism over thread counts, and the scenes it refuses.

mod common;

use glam::{DVec3, Vec3};
use snell::film::{compare, read_exr, Image};
use snell::formats::{load_scene, LoadedScene};
use snell::integrators::{Integrator, ParticleSettings, PathSettings};
use snell::render::render;
use std::path::{Path, PathBuf};
use std::process::Command;

fn shared(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../shared/scenes/mitsuba")
        .join(name)
}

fn refs(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/refs")
        .join(name)
}

/// `loaded` rendered with `integrator` at `spp` and `seed`, at its own size unless `size`.
fn render_with(
    loaded: &LoadedScene,
    integrator: Integrator,
    spp: u32,
    seed: u64,
    size: Option<(u32, u32)>,
) -> Image {
    let mut settings = loaded.settings.clone();
    settings.integrator = integrator;
    settings.image.spp = spp;
    settings.image.seed = seed;
    // the path tracer's pixels stratified: at the light's edges, where it covers part of a
    // pixel, independent samples made its image mean vary by 1.5% from seed to seed at 64
    // spp (the light is most of the Cornell box's mean); the particle tracer draws its own
    settings.image.sampler = snell::sampling::SamplerKind::Stratified;
    if let Some((w, h)) = size {
        (settings.image.width, settings.image.height) = (w, h);
        settings.image.crop = None;
    }
    snell::render::check(&loaded.scene, &settings).unwrap();
    render(&loaded.scene, &settings, &|| {}).image
}

/// Two images, each the mean of two independent halves (`a`, `b` and `c`, `d`): the ratio of
/// their channel means and the worst `tile` x `tile` tile's difference in standard errors, the
/// standard error estimated per pixel from the halves' differences ((A - B)^2 / 4 for the
/// variance of their mean).
fn halves_agree(a: &Image, b: &Image, c: &Image, d: &Image, tile: u32) -> (Vec3, f64) {
    let mean = |x: &Image, y: &Image| {
        let mut m = x.clone();
        for (o, (&p, &q)) in m.pixels.iter_mut().zip(x.pixels.iter().zip(&y.pixels)) {
            *o = (p + q) * 0.5;
        }
        m
    };
    let (ours, theirs) = (mean(a, b), mean(c, d));
    let cmp = compare(&ours, &theirs, 16);
    let ratio = (cmp.mean / cmp.reference_mean).as_vec3();
    let mut worst = 0.0f64;
    for ty in 0..ours.height.div_ceil(tile) {
        for tx in 0..ours.width.div_ceil(tile) {
            let (mut diff, mut var, mut n) = (DVec3::ZERO, DVec3::ZERO, 0.0);
            for y in ty * tile..((ty + 1) * tile).min(ours.height) {
                for x in tx * tile..((tx + 1) * tile).min(ours.width) {
                    diff += (ours.get(x, y) - theirs.get(x, y)).as_dvec3();
                    let h = (a.get(x, y) - b.get(x, y)).as_dvec3();
                    let r = (c.get(x, y) - d.get(x, y)).as_dvec3();
                    var += h * h / 4.0 + r * r / 4.0;
                    n += 1.0;
                }
            }
            let (diff, se) = (diff / n, (var / (n * n)).powf(0.5));
            for k in 0..3 {
                let floor = 1e-6 * theirs.mean().max_element() as f64;
                worst = worst.max(diff[k].abs() / se[k].max(floor));
            }
        }
    }
    (ratio, worst)
}

fn ptracer(max_depth: i32) -> Integrator {
    Integrator::ParticleTracer(ParticleSettings {
        max_depth,
        ..ParticleSettings::default()
    })
}

/// The Cornell box (diffuse, one area light) at 64 x 64: the particle tracer at 256 spp
/// (64 x 64 x 256 particles, two halves) against the path tracer at 128 spp (two halves,
/// stratified), at
/// the scene's depth 8 and at depth 2 (direct light: the emitter's point connected through
/// one diffuse bounce) and 1 (the emitter only, through `sample_point`): every channel mean
/// within 1% and no tile beyond 5 standard errors.
#[test]
fn agrees_with_the_path_tracer_on_the_cornell_box() {
    let loaded = load_scene(&shared("cbox.xml")).unwrap();
    let size = Some((64, 64));
    for depth in [8, 2, 1] {
        let path = Integrator::Path(PathSettings {
            max_depth: depth,
            ..PathSettings::default()
        });
        let a = render_with(&loaded, ptracer(depth), 128, 1, size);
        let b = render_with(&loaded, ptracer(depth), 128, 2, size);
        let c = render_with(&loaded, path.clone(), 64, 1, size);
        let d = render_with(&loaded, path, 64, 2, size);
        let (ratio, worst) = halves_agree(&a, &b, &c, &d, 16);
        eprintln!("cbox max_depth {depth}: ptracer/path means {ratio}, worst tile {worst:.2} SE");
        for k in 0..3 {
            assert!(
                (ratio[k] - 1.0).abs() <= 0.01,
                "depth {depth}: means {ratio} of the path tracer's"
            );
        }
        assert!(worst <= 5.0, "depth {depth}: a tile {worst:.2} SE off");
    }
}

/// Every light kind the particle tracer starts paths on, and light through a transmitting
/// BSDF (tests/scenes/ptracer_lights.toml: a thin lens camera; a two-sided emissive quad, an
/// emissive sphere with a checkerboard emission, a point and a spot light; a rough glass and a rough gold sphere): at
/// 48 x 36, the particle tracer at 512 spp against the path tracer at 256 spp (two halves
/// each), every channel mean within 1% and no 8 x 8 tile beyond 5 standard errors. Had the
/// glass's transmission been scaled as radiance is, its pixels would be off by η^2 = 2.25.
#[test]
fn light_kinds_and_transmission_agree_with_the_path_tracer() {
    let scene = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/scenes/ptracer_lights.toml");
    let loaded = load_scene(&scene).unwrap();
    let path = Integrator::Path(PathSettings {
        max_depth: 6,
        ..PathSettings::default()
    });
    let a = render_with(&loaded, ptracer(6), 256, 1, None);
    let b = render_with(&loaded, ptracer(6), 256, 2, None);
    let c = render_with(&loaded, path.clone(), 128, 1, None);
    let d = render_with(&loaded, path, 128, 2, None);
    let (ratio, worst) = halves_agree(&a, &b, &c, &d, 8);
    eprintln!("ptracer_lights: ptracer/path means {ratio}, worst tile {worst:.2} SE");
    for k in 0..3 {
        assert!((ratio[k] - 1.0).abs() <= 0.01, "means {ratio}");
    }
    assert!(worst <= 5.0, "a tile {worst:.2} SE off");
}

/// The lights at infinity, against Mitsuba 3.9.1's path tracer references of
/// ../shared/scenes/mitsuba/features (the light there is all connectable: no delta BSDF):
/// a constant environment through a thin lens (`cameras_thinlens`), a directional and a spot
/// light (`spot_directional`): the particle tracer at the scene's depth, two halves of 256
/// spp, against the reference and its halves, every channel mean within 1% and no tile
/// beyond 5 standard errors.
#[test]
fn lights_at_infinity_agree_with_mitsuba_path_references() {
    let dir = shared("features");
    for name in ["cameras_thinlens", "spot_directional"] {
        let loaded = load_scene(&dir.join(format!("{name}.xml"))).unwrap();
        let Integrator::Path(path) = loaded.settings.integrator else {
            panic!("{name}: not a path tracer scene")
        };
        let a = render_with(&loaded, ptracer(path.max_depth), 256, 1, None);
        let b = render_with(&loaded, ptracer(path.max_depth), 256, 2, None);
        let ref_a = read_exr(&dir.join(format!("refs/{name}_halfA.exr"))).unwrap();
        let ref_b = read_exr(&dir.join(format!("refs/{name}_halfB.exr"))).unwrap();
        let (ratio, worst) = halves_agree(&a, &b, &ref_a, &ref_b, 16);
        eprintln!("{name}: ptracer/Mitsuba's path means {ratio}, worst tile {worst:.2} SE");
        for k in 0..3 {
            assert!((ratio[k] - 1.0).abs() <= 0.01, "{name}: means {ratio}");
        }
        assert!(worst <= 5.0, "{name}: a tile {worst:.2} SE off");
    }
}

/// An environment map (`features/envmap.xml`, a small bright sun): where the camera sees
/// diffuse surfaces (the floor at the bottom of the image, the diffuse sphere) the particle
/// tracer's light (sun and sky, also by way of the mirror sphere: a caustic the particle
/// tracer finds well) is the path tracer's: the region means within 1.5% of Mitsuba's path
/// reference at 512 spp. Elsewhere the mirror sphere shows nothing (a delta BSDF seen
/// directly) and the whole image's mean is 16% lower than the path tracer's.
/// (Mitsuba 3.9.1's own ptracer comes out 7% above its path tracer on those regions at
/// 1024 spp, which Snell does not follow.)
#[test]
fn envmap_light_on_diffuse_surfaces_agrees_with_mitsuba_path_reference() {
    let dir = shared("features");
    let loaded = load_scene(&dir.join("envmap.xml")).unwrap();
    let ours = render_with(&loaded, ptracer(8), 512, 1, None);
    let reference = read_exr(&dir.join("refs/envmap.exr")).unwrap();
    for (what, x, y) in [
        ("the floor", (0, 160), (100, 120)),
        ("the diffuse sphere", (0, 40), (40, 100)),
    ] {
        let (o, r) = (
            common::region_mean(&ours, x, y),
            common::region_mean(&reference, x, y),
        );
        let ratio = o / r;
        eprintln!("envmap, {what}: ptracer/Mitsuba's path means {ratio}");
        for k in 0..3 {
            assert!((ratio[k] - 1.0).abs() <= 0.015, "{what}: {ratio}");
        }
    }
}

/// `hide_emitters` removes exactly the direct view of the light: the light's pixels are
/// black, and max_depth 0 renders nothing.
#[test]
fn hide_emitters_and_depth_zero() {
    let loaded = load_scene(&shared("cbox.xml")).unwrap();
    let hidden = Integrator::ParticleTracer(ParticleSettings {
        max_depth: 1,
        hide_emitters: true,
        ..ParticleSettings::default()
    });
    let img = render_with(&loaded, hidden, 4, 1, Some((32, 32)));
    assert!(img.pixels.iter().all(|p| *p == Vec3::ZERO));
    let shown = render_with(&loaded, ptracer(1), 4, 1, Some((32, 32)));
    assert!(shown.mean().max_element() > 0.0);
    let none = render_with(&loaded, ptracer(0), 4, 1, Some((32, 32)));
    assert!(none.pixels.iter().all(|p| *p == Vec3::ZERO));
}

/// Against Mitsuba 3.9.1's own `ptracer` (tests/refs/ptracer.xml: an area and a spot light, a
/// rough gold sphere, a glass sphere, diffuse walls and a box): at 64 spp, two halves of 32
/// (seeds 1 and 2), every channel mean within 1% of the 4096 spp reference, and the relative
/// MSE within 10% of Mitsuba's own at 64 spp (ptracer.json, seed 1).
#[test]
fn agrees_with_mitsuba_ptracer() {
    let loaded = load_scene(&refs("ptracer.xml")).unwrap();
    assert_eq!(loaded.settings.integrator.name(), "ptracer");
    let reference = read_exr(&refs("ptracer.exr")).unwrap();
    let json = std::fs::read_to_string(refs("ptracer.json")).unwrap();
    let key = "\"mitsuba_64spp_relmse\":";
    let at = json.find(key).unwrap() + key.len();
    let limit: f64 = json[at..]
        .trim_start()
        .split([',', '\n', '}'])
        .next()
        .unwrap()
        .trim()
        .parse()
        .unwrap();
    let integrator = loaded.settings.integrator.clone();
    let a = render_with(&loaded, integrator.clone(), 32, 1, None);
    let b = render_with(&loaded, integrator, 32, 2, None);
    let mut ours = a.clone();
    for (o, (&x, &y)) in ours.pixels.iter_mut().zip(a.pixels.iter().zip(&b.pixels)) {
        assert!(x.is_finite() && y.is_finite());
        *o = (x + y) * 0.5;
    }
    let c = compare(&ours, &reference, 16);
    let ratio = (c.mean / c.reference_mean).as_vec3();
    eprintln!(
        "ptracer.xml: means {ratio} of Mitsuba's, relative MSE {:.4} (Mitsuba's own at 64 spp: {limit:.4})",
        c.relative_mse
    );
    for k in 0..3 {
        assert!((ratio[k] - 1.0).abs() <= 0.01, "means {ratio} of Mitsuba's");
    }
    assert!(
        c.relative_mse <= limit * 1.1,
        "relative MSE {} above Mitsuba's {limit}",
        c.relative_mse
    );
}

/// The image is bit for bit the same on one thread and on two, with a filter wider than a
/// pixel (the splats of different chunks meet in the same pixels) and a crop window.
#[test]
fn same_image_on_any_number_of_threads() {
    let mut loaded = load_scene(&refs("ptracer.xml")).unwrap();
    loaded.settings.image.spp = 8;
    loaded.settings.image.filter = snell::sampling::PixelFilter::Gaussian { stddev: 0.5 };
    let one = common::render_on_threads(&loaded, 1);
    let two = common::render_on_threads(&loaded, 2);
    assert_eq!(common::bits(&one), common::bits(&two));
    assert!(one.mean().max_element() > 0.0);
    loaded.settings.image.crop = Some([10, 5, 30, 20]);
    let one = common::render_on_threads(&loaded, 1);
    let two = common::render_on_threads(&loaded, 3);
    assert_eq!((one.width, one.height), (30, 20));
    assert_eq!(common::bits(&one), common::bits(&two));
}

/// A crop window receives its share of the whole image's particles: its pixels are those of
/// the full render's window, up to noise (the same particles land there).
#[test]
fn crop_window_is_a_window_of_the_image() {
    let mut loaded = load_scene(&shared("cbox.xml")).unwrap();
    loaded.settings.integrator = ptracer(8);
    (loaded.settings.image.width, loaded.settings.image.height) = (48, 48);
    loaded.settings.image.spp = 16;
    let full = render(&loaded.scene, &loaded.settings, &|| {}).image;
    loaded.settings.image.crop = Some([8, 16, 24, 16]);
    let crop = render(&loaded.scene, &loaded.settings, &|| {}).image;
    // the same seed traces the same particles: with the box filter the window's pixels are
    // the full image's, bit for bit
    for y in 0..16 {
        for x in 0..24 {
            assert_eq!(crop.get(x, y), full.get(x + 8, y + 16));
        }
    }
}

/// Scene files the particle tracer refuses, each with an error naming the integrator's line,
/// exit status 2 and no output: an orthographic camera, an emitter it cannot start paths on (a
/// projector),
/// a sample count that is not a multiple of `samples_per_pass`, a bad `rr_depth`; and
/// `--integrator ptracer` on such a scene.
#[test]
fn unsupported_combinations_are_errors() {
    const SNELL: &str = env!("CARGO_BIN_EXE_snell");
    let dir = std::env::temp_dir().join(format!("snell_ptracer_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let scene = |integrator: &str, sensor: &str, emitter: &str| {
        format!(
            r#"<scene version="3.0.0">
    {integrator}
    <sensor type="{sensor}">
        <transform name="to_world"><lookat origin="0, 0, 4" target="0, 0, 0" up="0, 1, 0"/></transform>
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="6"/></film>
        <sampler type="independent"><integer name="sample_count" value="4"/></sampler>
    </sensor>
    <shape type="sphere"><bsdf type="diffuse"/></shape>
    {emitter}
</scene>
"#
        )
    };
    let ptracer = r#"<integrator type="ptracer"/>"#;
    let point = r#"<emitter type="point"><point name="position" value="0, 3, 3"/></emitter>"#;
    let cases = [
        (
            scene(ptracer, "orthographic", point),
            "needs a perspective or thinlens sensor",
        ),
        (
            scene(
                ptracer,
                "perspective",
                r#"<emitter type="projector"><rgb name="irradiance" value="1, 1, 1"/></emitter>"#,
            ),
            "a projector emitter",
        ),
        (
            scene(
                r#"<integrator type="ptracer"><integer name="samples_per_pass" value="3"/></integrator>"#,
                "perspective",
                point,
            ),
            "must be a multiple of samples_per_pass (3)",
        ),
        (
            scene(
                r#"<integrator type="ptracer"><integer name="rr_depth" value="0"/></integrator>"#,
                "perspective",
                point,
            ),
            "rr_depth must lie between 1",
        ),
    ];
    for (i, (text, message)) in cases.iter().enumerate() {
        let path = dir.join(format!("case{i}.xml"));
        std::fs::write(&path, text).unwrap();
        let out_png = dir.join(format!("case{i}.png"));
        let out = Command::new(SNELL)
            .args(["render", "-q"])
            .arg(&path)
            .arg("-o")
            .arg(&out_png)
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "case {i}: {stderr}");
        assert!(stderr.contains(message), "case {i}: {stderr}");
        // the integrator's line
        assert!(
            stderr.contains(&format!("case{i}.xml:2:")),
            "case {i}: {stderr}"
        );
        assert!(!out_png.exists(), "case {i}: wrote an image");
    }
    // the path tracer renders the projector scene; ptracer on the command line refuses it
    let path = dir.join("projector.xml");
    std::fs::write(
        &path,
        scene(
            "",
            "perspective",
            r#"<emitter type="projector"><rgb name="irradiance" value="1, 1, 1"/></emitter>"#,
        ),
    )
    .unwrap();
    let out_png = dir.join("projector.png");
    let ok = Command::new(SNELL)
        .args(["render", "-q"])
        .arg(&path)
        .arg("-o")
        .arg(&out_png)
        .output()
        .unwrap();
    assert!(
        ok.status.success(),
        "{}",
        String::from_utf8_lossy(&ok.stderr)
    );
    std::fs::remove_file(&out_png).unwrap();
    let out = Command::new(SNELL)
        .args(["render", "-q", "--integrator", "ptracer"])
        .arg(&path)
        .arg("-o")
        .arg(&out_png)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("a projector emitter"), "{stderr}");
    assert!(!out_png.exists());
    std::fs::remove_dir_all(&dir).ok();
}
