//! Issue 18, item 2: the `directional`, `spot` and `projector` lights against Mitsuba 3.9.1
//! (its feature scene, and `sample_direction` values printed by tests/refs/light_values.py),
//! the choice of a light by power (unbiased, consistent with the MIS density, and the noise it
//! saves), and the errors of bad lights.

mod common;

use glam::Vec3;
use snell::formats::{load_scene, LoadedScene};
use snell::lights::Emitter;
use std::path::{Path, PathBuf};

const SENSOR: &str = r#"<sensor type="perspective">
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="6"/></film>
    </sensor>"#;

fn temp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("snell-lights-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// A scene of `body` (Mitsuba XML inside `<scene>`, or a whole TOML file), loaded.
fn load(name: &str, body: &str) -> Result<LoadedScene, String> {
    let d = temp(name);
    let file = if name.ends_with(".toml") {
        std::fs::write(d.join(name), body).unwrap();
        d.join(name)
    } else {
        let xml = format!("<scene version=\"3.0.0\">\n{SENSOR}\n{body}\n</scene>\n");
        std::fs::write(d.join("s.xml"), xml).unwrap();
        d.join("s.xml")
    };
    load_scene(&file).map_err(|e| {
        e.to_string()
            .lines()
            .next()
            .unwrap()
            .replace(&format!("{}/", d.display()), "")
    })
}

fn features() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/scenes/mitsuba/features")
}

#[test]
fn spot_directional_agrees_with_mitsuba() {
    common::check_feature_scene("spot_directional");
}

/// The Mitsuba emitters of tests/refs/light_values.py, in its order.
fn mitsuba_cases() -> Vec<String> {
    let tex = features().join("textures");
    let spot_frame = r#"<transform name="to_world"><lookat origin="-1, 3, 1.5" target="-0.3, 0, 0" up="0, 1, 0"/></transform>"#;
    vec![
        format!(r#"<emitter type="spot">{spot_frame}<float name="cutoff_angle" value="25"/><float name="beam_width" value="15"/><rgb name="intensity" value="40, 35, 30"/></emitter>"#),
        format!(r#"<emitter type="spot">{spot_frame}</emitter>"#),
        format!(r#"<emitter type="spot">{spot_frame}<float name="cutoff_angle" value="30"/><rgb name="intensity" value="2, 3, 4"/><texture type="bitmap" name="texture"><string name="filename" value="{}"/></texture></emitter>"#, tex.join("tiles.png").display()),
        r#"<emitter type="directional"><vector name="direction" value="0.6, -1, -0.4"/><rgb name="irradiance" value="0.6, 0.7, 1.0"/></emitter>"#.to_string(),
        r#"<emitter type="directional"><transform name="to_world"><lookat origin="0, 0, 0" target="0.2, -1, 0.1" up="0, 0, 1"/></transform></emitter>"#.to_string(),
        format!(r#"<emitter type="projector">{spot_frame}<float name="fov" value="40"/><float name="scale" value="2"/><texture type="bitmap" name="irradiance"><string name="filename" value="{}"/></texture></emitter>"#, tex.join("tiles.png").display()),
        format!(r#"<emitter type="projector"><transform name="to_world"><lookat origin="0, 3, 0" target="0, 0, 0" up="0, 0, 1"/></transform><texture type="bitmap" name="irradiance"><string name="filename" value="{}"/></texture></emitter>"#, tex.join("stripes.png").display()),
    ]
}

/// `sample_direction` of each light from eight points: the direction (1e-5), what arrives
/// (relative 1e-4, or 1e-6 absolute), as Mitsuba 3.9.1 gives them.
#[test]
fn lights_match_mitsuba_values() {
    let text = include_str!("refs/light_values.txt");
    let mut blocks: Vec<Vec<[f32; 10]>> = Vec::new();
    for line in text.lines() {
        if line.starts_with("//") {
            blocks.push(Vec::new());
            continue;
        }
        let nums: Vec<f32> = line
            .trim_matches(|c| c == '[' || c == ']' || c == ',')
            .split(',')
            .map(|s| s.trim().parse().unwrap())
            .collect();
        blocks.last_mut().unwrap().push(nums.try_into().unwrap());
    }
    let cases = mitsuba_cases();
    assert_eq!(blocks.len(), cases.len());
    for (i, (case, rows)) in cases.iter().zip(&blocks).enumerate() {
        let loaded = load(&format!("values{i}"), case).unwrap();
        let scene = &loaded.scene;
        let light = &scene.emitters.list[0];
        assert!(light.is_delta());
        for row in rows {
            let p = Vec3::new(row[0], row[1], row[2]);
            let s = light
                .sample(1.0, &scene.shapes, &scene.materials, p, 0.5, (0.5, 0.5))
                .unwrap();
            let (wi, value) = (
                Vec3::new(row[3], row[4], row[5]),
                Vec3::new(row[7], row[8], row[9]),
            );
            let close = |a: f32, b: f32| (a - b).abs() <= 1e-4 * b.abs().max(1e-2);
            assert!(
                (0..3).all(|k| close(s.radiance[k], value[k])),
                "case {i} at {p}: {} against Mitsuba's {value}",
                s.radiance
            );
            if value != Vec3::ZERO {
                assert!(
                    (s.wi - wi).abs().max_element() < 1e-5,
                    "case {i} at {p}: direction {} against {wi}",
                    s.wi
                );
            }
            match light {
                // an unbounded shadow ray (Mitsuba: a point twice the scene's radius away)
                Emitter::Directional(_) => assert_eq!(s.target, None),
                _ => assert!((s.target.unwrap() - p).length() - row[6] < 1e-4),
            }
        }
    }
}

/// The TOML format reads the same lights (the spot of the feature scene).
#[test]
fn toml_lights() {
    let toml = r#"
[camera]
eye = [0, 1, 5]
look_at = [0, 0, 0]
fov = 40

[[lights]]
type = "spot"
# Mitsuba's lookat origin (-1, 3, 1.5), target (-0.3, 0, 0), up (0, 1, 0), as its rows
transform = [{ matrix = [[-0.906183, 0.370263, 0.204298, -1], [0, 0.483105, -0.875563, 3], [-0.422885, -0.79342, -0.437781, 1.5], [0, 0, 0, 1]] }]
intensity = [40, 35, 30]
cutoff_angle = 25
beam_width = 15

[[lights]]
type = "directional"
direction = [0.6, -1, -0.4]
irradiance = [0.6, 0.7, 1.0]
"#;
    let loaded = load("lights.toml", toml).unwrap();
    let scene = &loaded.scene;
    let at = |i: usize, p: Vec3| {
        scene.emitters.list[i]
            .sample(1.0, &scene.shapes, &scene.materials, p, 0.5, (0.5, 0.5))
            .unwrap()
    };
    // the first rows of tests/refs/light_values.txt
    let s = at(0, Vec3::new(-0.3, 0.0, 0.0));
    assert!(
        (s.radiance - Vec3::new(3.407155, 2.981261, 2.555366))
            .abs()
            .max_element()
            < 1e-4
    );
    let s = at(1, Vec3::ZERO);
    assert_eq!(s.radiance, Vec3::new(0.6, 0.7, 1.0));
    assert!(
        (s.wi - Vec3::new(-0.4866643, 0.811107, 0.3244428))
            .abs()
            .max_element()
            < 1e-6
    );
}

fn many_lights() -> LoadedScene {
    load_scene(&Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/bench/many_lights.toml"))
        .unwrap()
}

fn render(
    loaded: &LoadedScene,
    scene: &snell::scene::Scene,
    spp: u32,
    seed: u64,
) -> snell::film::Image {
    let mut settings = loaded.settings.clone();
    settings.image.spp = spp;
    settings.image.seed = seed;
    snell::render::render(scene, &settings, &|| {}).image
}

/// The probabilities of the choice: the sphere (2 π L A, 184 W: TOML's emission leaves both
/// sides) gets nearly all, the 32 point lights (4π I, 0.063 W each) the rest in proportion;
/// uniform when switched.
#[test]
fn choice_follows_power() {
    let loaded = many_lights();
    let e = &loaded.scene.emitters;
    assert_eq!(e.list.len(), 33);
    let area = e.list.iter().position(|l| l.is_area()).unwrap();
    let total: f32 = (0..33).map(|i| e.choice_pmf(i)).sum();
    assert!((total - 1.0).abs() < 1e-6);
    let point = 4.0 * std::f32::consts::PI * 0.005;
    let sphere =
        2.0 * std::f32::consts::PI * 4.0 * std::f32::consts::PI * 0.0625 * (40.0 + 38.0 + 34.0)
            / 3.0;
    let expected = sphere / (sphere + 32.0 * point);
    assert!(
        (e.choice_pmf(area) - expected).abs() < 1e-5,
        "{}",
        e.choice_pmf(area)
    );
    let mut uniform = loaded.scene.emitters.clone();
    uniform.pick_uniformly();
    assert_eq!(uniform.choice_pmf(area), 1.0 / 33.0);
}

/// What `sample` reports as the density of a point of the area light, the choice included, is
/// what `pdf` gives for the same point found by a ray (the MIS weights use both).
#[test]
fn sample_and_pdf_agree() {
    let loaded = many_lights();
    let scene = &loaded.scene;
    let p = Vec3::new(0.1, 0.001, 0.7);
    let mut checked = 0;
    for k in 0..200 {
        let u_choice = (k as f32 + 0.5) / 200.0;
        let u = (
            (k * 7 % 13) as f32 / 13.0 + 0.03,
            (k * 5 % 11) as f32 / 11.0 + 0.04,
        );
        let Some(s) = scene
            .emitters
            .sample(&scene.shapes, &scene.materials, p, u_choice, u)
        else {
            continue;
        };
        if s.pdf == 0.0 {
            continue;
        }
        let ray = snell::geometry::Ray::new(p, s.wi);
        let hit = scene.intersect(&ray).unwrap();
        let pdf = scene.emitters.pdf(&scene.shapes, p, s.wi, &hit);
        assert!((pdf / s.pdf - 1.0).abs() < 1e-3, "{pdf} against {}", s.pdf);
        checked += 1;
    }
    assert!(checked > 150, "{checked}");
}

/// The mean of an image and its standard error, from two renders of independent seeds.
fn mean_and_error(a: &snell::film::Image, b: &snell::film::Image) -> (glam::DVec3, glam::DVec3) {
    let n = a.pixels.len() as f64;
    let (mut sum, mut var) = (glam::DVec3::ZERO, glam::DVec3::ZERO);
    for (x, y) in a.pixels.iter().zip(&b.pixels) {
        let (x, y) = (x.as_dvec3(), y.as_dvec3());
        sum += (x + y) / 2.0;
        // the variance of the mean of two: (x - y)^2 / 4
        var += (x - y) * (x - y) / 4.0;
    }
    (sum / n, (var / (n * n)).powf(0.5))
}

/// Picking by power and picking uniformly give the same image mean, within 4 standard errors.
#[test]
fn power_choice_is_unbiased() {
    let loaded = many_lights();
    let mut uniform = loaded.scene.clone();
    uniform.emitters.pick_uniformly();
    let (pm, pe) = mean_and_error(
        &render(&loaded, &loaded.scene, 16, 1),
        &render(&loaded, &loaded.scene, 16, 2),
    );
    let (um, ue) = mean_and_error(
        &render(&loaded, &uniform, 16, 3),
        &render(&loaded, &uniform, 16, 4),
    );
    let z = (pm - um).abs() / (pe * pe + ue * ue).powf(0.5);
    eprintln!("power {pm} ± {pe}, uniform {um} ± {ue}: {z} standard errors");
    assert!(z.max_element() < 4.0, "{z}");
}

/// The noise picking by power saves on `scenes/bench/many_lights.toml`: relative MSE at 16
/// spp against a 1024 spp reference, by power and uniformly (printed for the issue's note).
#[test]
fn power_choice_saves_noise() {
    use snell::film::compare;
    let loaded = many_lights();
    let mut uniform = loaded.scene.clone();
    uniform.emitters.pick_uniformly();
    let reference = render(&loaded, &loaded.scene, 1024, 9);
    let by_power = compare(&render(&loaded, &loaded.scene, 16, 1), &reference, 16).relative_mse;
    let by_count = compare(&render(&loaded, &uniform, 16, 1), &reference, 16).relative_mse;
    eprintln!(
        "many_lights at 16 spp: relative MSE {by_power:.5} by power, {by_count:.5} uniformly ({:.1}x)",
        by_count / by_power
    );
    assert!(by_power * 3.0 < by_count);
}

/// Bad lights: file:line:col errors, in both formats (a beam wider than the cutoff is not one:
/// Mitsuba 3.9.1 takes it, and the spot then has a hard edge at the cutoff).
#[test]
fn bad_lights() {
    let cases = [
        (
            r#"<emitter type="spot"><float name="cutoff_angle" value="0"/></emitter>"#,
            "s.xml:5:56: cutoff_angle must be in (0, 180] degrees, not 0",
        ),
        (
            r#"<emitter type="spot"><float name="cutoff_angle" value="-10"/></emitter>"#,
            "s.xml:5:56: cutoff_angle must be in (0, 180] degrees, not -10",
        ),
        (
            r#"<emitter type="spot"><float name="beam_width" value="-1"/></emitter>"#,
            "s.xml:5:54: beam_width must not be negative, not -1",
        ),
        (
            r#"<emitter type="directional"><rgb name="irradiance" value="1, -1, 1"/></emitter>"#,
            "s.xml:5:59: irradiance must be finite and not negative, not [1.0, -1.0, 1.0]",
        ),
        (
            r#"<emitter type="directional"><vector name="direction" value="0, 0, 0"/></emitter>"#,
            "s.xml:5:29: direction must not be the zero vector",
        ),
        (
            r#"<emitter type="projector"><float name="fov" value="30"/></emitter>"#,
            "s.xml:5:16: a projector needs the parameter `irradiance`",
        ),
        (
            r#"<emitter type="projector"><rgb name="irradiance" value="1"/><float name="fov" value="180"/></emitter>"#,
            "s.xml:5:86: fov must be between 0 and 180 degrees, not 180",
        ),
    ];
    for (xml, expected) in cases {
        assert_eq!(load("bad", xml).err().unwrap(), expected);
    }
    let toml = "[camera]\neye = [0, 1, 5]\nlook_at = [0, 0, 0]\nfov = 40\n\n[[lights]]\ntype = \"spot\"\ncutoff_angle = 0.0\n";
    assert_eq!(
        load("bad.toml", toml).err().unwrap(),
        "bad.toml:8:16: cutoff_angle must be in (0, 180] degrees, not 0"
    );
    let wide = r#"<emitter type="spot"><float name="cutoff_angle" value="10"/><float name="beam_width" value="30"/></emitter>"#;
    let loaded = load("wide", wide).unwrap();
    let s = &loaded.scene;
    let at = |deg: f32| {
        let d = Vec3::new(deg.to_radians().sin(), 0.0, deg.to_radians().cos());
        s.emitters.list[0]
            .sample(1.0, &s.shapes, &s.materials, d, 0.5, (0.5, 0.5))
            .unwrap()
            .radiance
            .x
    };
    assert_eq!((at(9.0), at(11.0)), (1.0, 0.0));
}

/// An area light whose `radiance` is a bitmap (tests/scenes/textured_area.xml, seen directly
/// and lighting a floor and a sphere) against Mitsuba 3.9.1's 1024 spp image: channel means
/// within 1%, and at 64 spp a relative MSE no larger than Mitsuba's own at 64 spp (0.00122,
/// its scalar_rgb render with seed 7 against the same reference) with 10% for noise.
#[test]
fn textured_area_light_agrees_with_mitsuba() {
    use snell::film::{compare, read_exr};
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let loaded = load_scene(&root.join("tests/scenes/textured_area.xml")).unwrap();
    let image = render(&loaded, &loaded.scene, 64, 1);
    let reference = read_exr(&root.join("tests/refs/textured_area.exr")).unwrap();
    let c = compare(&image, &reference, 16);
    let ratio = c.mean / c.reference_mean;
    eprintln!(
        "textured_area: means {ratio} of Mitsuba's, relative MSE {:.5}",
        c.relative_mse
    );
    assert!(
        (ratio - glam::DVec3::ONE).abs().max_element() < 0.01,
        "{ratio}"
    );
    assert!(c.relative_mse < 0.00122 * 1.1, "{}", c.relative_mse);
}

/// The TOML format's textured `emission`: a material whose emission is a texture table.
#[test]
fn toml_textured_emission() {
    let tiles = features().join("textures/tiles.png");
    let toml = format!(
        r#"
[camera]
eye = [0, 0, 3]
look_at = [0, 0, 0]
fov = 40

[image]
width = 16
height = 12
spp = 4

[materials.lamp]
type = "diffuse"
reflectance = [0, 0, 0]
emission = {{ texture = "bitmap", filename = "{}" }}

[[shapes]]
type = "rectangle"
material = "lamp"
"#,
        tiles.display()
    );
    let loaded = load("emission.toml", &toml).unwrap();
    let scene = &loaded.scene;
    assert!(scene.materials.iter().any(|m| m.emission_texture.is_some()));
    assert!(scene.needs_uv);
    assert_eq!(scene.emitters.list.len(), 1);
    // the rectangle fills the middle of the image: its pixels differ, as the texture does
    let image = render(&loaded, scene, 4, 1);
    let centre = image.get(8, 6);
    assert!(centre.max_element() > 0.0);
    assert!((0..16).any(|x| image.get(x, 6) != centre));
}
