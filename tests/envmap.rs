//! Mitsuba's `envmap` emitter (issue #18): its values against Mitsuba 3.9.1's own
//! (`tests/refs/envmap_values.py` printed `tests/refs/envmap_values.txt`), the feature scene
//! against Mitsuba's reference, a chi-square test of its sampling against its density, a
//! furnace test, the TOML form, and bad input on the command line.

mod common;

use snell::lights::EnvironmentMap;
use snell::textures::bitmap::{read_image, Texels};
use snell::Vec3;
use std::f32::consts::PI;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::Arc;

const SNELL: &str = env!("CARGO_BIN_EXE_snell");

fn features() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/scenes/mitsuba/features")
}

fn temp_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("snell-envmap-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// The map's radiance in every direction Mitsuba was asked about, for the feature scene's sky
/// (EXR, scale 1.5, 30 degrees about y) and an sRGB PNG turned 50 degrees about x.
#[test]
fn envmap_values_are_mitsubas() {
    let text = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/refs/envmap_values.txt"),
    )
    .unwrap();
    let cases = [
        (
            "sky.exr",
            1.5,
            glam::Mat4::from_rotation_y(30f32.to_radians()),
        ),
        (
            "tiles.png",
            1.0,
            glam::Mat4::from_rotation_x(50f32.to_radians()),
        ),
    ];
    let mut map = None;
    let mut checked = 0;
    for line in text.lines() {
        if let Some(header) = line.strip_prefix("// ") {
            let name = header.split(' ').next().unwrap();
            let (file, scale, to_world) = cases.iter().find(|c| c.0 == name).unwrap();
            let texels = read_image(&features().join("textures").join(file), false).unwrap();
            map = Some(EnvironmentMap::new(Arc::new(texels), *scale, *to_world));
            continue;
        }
        let v: Vec<f32> = line
            .trim_matches(|c| c == '[' || c == ']' || c == ',')
            .split(',')
            .map(|x| x.trim().parse().unwrap())
            .collect();
        let (dir, expected) = (Vec3::new(v[0], v[1], v[2]), Vec3::new(v[3], v[4], v[5]));
        let got = map.as_ref().unwrap().eval(dir);
        assert!(
            (got - expected).abs().max_element() <= 2e-4 * (1.0 + expected.max_element()),
            "{line}: {got}"
        );
        checked += 1;
    }
    assert_eq!(checked, 28);
}

/// The feature scene (a sky with a small bright sun, rotated and scaled, over diffuse, rough
/// gold and mirror spheres) agrees with Mitsuba's reference. The sun seen in the mirror sphere
/// from the rough gold one is a caustic, found by BSDF sampling alone, in Mitsuba as here:
/// the tile test takes its noise from the reference where ours misses it
/// (`common::check_feature_scene_heavy_tailed`).
#[test]
fn feature_scene_envmap() {
    common::check_feature_scene_heavy_tailed("envmap");
}

/// A map of varied values (some black, one texel 200 times brighter) of 16 x 9 texels: its
/// sampling cells are 16 x 8, whose edges fall on the edges of the test's 160 x 80 bins once
/// the map's up (+y) is turned to the test's pole (+z) and its u = 0 to the test's φ = 0.
/// Within a cell the density times sin θ is bilinear in (θ, φ), which the test's midpoint
/// rule integrates exactly.
#[test]
fn sampling_matches_the_density_chi_square() {
    let (w, h) = (16u32, 9u32);
    let mut values = Vec::new();
    for j in 0..h {
        for i in 0..w {
            let k = (i * 7 + j * 13) % 5;
            let bright = if (i, j) == (5, 3) { 200.0 } else { 1.0 };
            values.extend([
                k as f32 * 0.3 * bright,
                (4 - k) as f32 * 0.1,
                0.05 * bright * (j % 3) as f32,
            ]);
        }
    }
    let texels = Arc::new(Texels {
        width: w,
        height: h,
        channels: 3,
        values,
    });
    // local (x, y, z) = (sin φ sin θ, cos θ, -cos φ sin θ) to the test's
    // (sin θ cos φ', sin θ sin φ', cos θ) with φ' = -φ: a rotation
    let to_world = glam::Mat4::from_cols(
        glam::Vec4::new(0.0, -1.0, 0.0, 0.0),
        glam::Vec4::new(0.0, 0.0, 1.0, 0.0),
        glam::Vec4::new(-1.0, 0.0, 0.0, 0.0),
        glam::Vec4::W,
    );
    assert!((to_world.determinant() - 1.0).abs() < 1e-6);
    let map = EnvironmentMap::new(texels, 1.0, to_world);
    let p = common::chi2::chi2(
        |rng| {
            map.sample(1.0, (rng.next_f32(), rng.next_f32()))
                .map(|s| s.wi)
        },
        |wi| map.pdf(wi),
        18,
    );
    eprintln!("envmap chi-square p = {p:.4}");
    assert!(p > 0.01, "p = {p:e}");
}

/// A uniform 8-bit white PNG (linear 1 exactly) of `w` x `h` texels.
fn white_png(path: &Path, w: u32, h: u32) {
    let img = image::RgbImage::from_pixel(w, h, image::Rgb([255, 255, 255]));
    img.save(path).unwrap();
}

/// The furnace: a diffuse sphere of albedo 1 under a uniform environment of radiance 0.7,
/// given as an envmap, reads 0.7 wherever it is seen (a convex sphere: next event estimation
/// and the BSDF's samples, combined by MIS, see the map alone), and so does the background;
/// the Whitted integrator sees the map along its rays too.
#[test]
fn furnace_under_a_uniform_envmap() {
    let dir = temp_dir("furnace");
    white_png(&dir.join("white.png"), 32, 16);
    let scene = |integrator: &str| {
        format!(
            r#"<scene version="3.0.0">
    <integrator type="{integrator}"/>
    <sensor type="perspective">
        <float name="fov" value="40"/>
        <transform name="to_world"><lookat origin="0, 0, 4" target="0, 0, 0" up="0, 1, 0"/></transform>
        <sampler type="independent"><integer name="sample_count" value="32"/></sampler>
        <film type="hdrfilm"><integer name="width" value="48"/><integer name="height" value="48"/><rfilter type="box"/></film>
    </sensor>
    <emitter type="envmap">
        <string name="filename" value="white.png"/>
        <float name="scale" value="0.7"/>
        <transform name="to_world"><rotate x="1" angle="20"/></transform>
    </emitter>
    <shape type="sphere">
        <float name="radius" value="1"/>
        <bsdf type="diffuse"><rgb name="reflectance" value="1, 1, 1"/></bsdf>
    </shape>
</scene>
"#
        )
    };
    let path = dir.join("furnace.xml");
    std::fs::write(&path, scene("path")).unwrap();
    let loaded = snell::formats::load_scene(&path).unwrap();
    let image = snell::render::render(&loaded.scene, &loaded.settings, &|| {}).image;
    // the sphere's pixels: within 0.9 of its radius on the image (its half-angle is
    // asin(1/4) = 14.5 degrees of the 20 of the half field of view)
    let (mut sum, mut sum2, mut n) = (0.0f64, 0.0f64, 0.0f64);
    let half = (14.48f32.to_radians().tan() / 20f32.to_radians().tan()) * 24.0;
    for y in 0..48 {
        for x in 0..48 {
            let (dx, dy) = (x as f32 + 0.5 - 24.0, y as f32 + 0.5 - 24.0);
            let v = image.get(x, y);
            if (dx * dx + dy * dy).sqrt() < 0.9 * half {
                let m = v.x as f64;
                (sum, sum2, n) = (sum + m, sum2 + m * m, n + 1.0);
                // grey: the map and the sphere are
                assert!((v.x - v.y).abs() < 1e-5 && (v.x - v.z).abs() < 1e-5);
            } else if (dx * dx + dy * dy).sqrt() > 1.1 * half {
                // the background is the map itself
                assert!((v - Vec3::splat(0.7)).abs().max_element() < 1e-5, "{v}");
            }
        }
    }
    let mean = sum / n;
    let se = ((sum2 / n - mean * mean).max(0.0) / n).sqrt();
    eprintln!("furnace: the sphere reads {mean:.5} (standard error {se:.5}, {n} pixels) of 0.7");
    assert!(n > 300.0);
    assert!((mean - 0.7).abs() < 4.0 * se + 1e-4, "{mean} ± {se}");
    assert!((mean - 0.7).abs() < 0.007);

    std::fs::write(&path, scene("whitted")).unwrap();
    let loaded = snell::formats::load_scene(&path).unwrap();
    let image = snell::render::render(&loaded.scene, &loaded.settings, &|| {}).image;
    assert!((image.get(0, 0) - Vec3::splat(0.7)).abs().max_element() < 1e-5);
    std::fs::remove_dir_all(&dir).ok();
}

/// The envmap in Snell's TOML format, `transform` in the list form, is the map the Mitsuba
/// scene describes.
#[test]
fn toml_envmap_is_the_xml_one() {
    let sky = features().join("textures/sky.exr");
    let toml = format!(
        r#"[camera]
eye = [0, 0, 5]
look_at = [0, 0, 0]
fov = 40

[[lights]]
type = "envmap"
filename = "{}"
scale = 1.5
transform = [{{ rotate = [0, 1, 0, 30] }}]
"#,
        sky.display()
    );
    let s = snell::formats::parse_scene(Path::new("sky.toml"), &toml).unwrap();
    let x = snell::formats::load_scene(&features().join("envmap.xml")).unwrap();
    assert_eq!(s.scene.environment_maps.len(), 1);
    assert_eq!(s.scene.emitters.list.len(), 1);
    for k in 0..50 {
        let (theta, phi) = (k as f32 * 0.37 % PI, k as f32 * 1.91);
        let d = Vec3::new(
            theta.sin() * phi.cos(),
            theta.cos(),
            theta.sin() * phi.sin(),
        );
        let (a, b) = (
            s.scene.environment_map_radiance(d),
            x.scene.environment_map_radiance(d),
        );
        assert!((a - b).abs().max_element() <= 1e-5 * (1.0 + b.max_element()));
    }
}

/// A missing, an unreadable or a too small envmap file: an error at the file's name
/// (file:line:col), exit status 2, and no output image.
#[test]
fn bad_envmap_files_are_located_errors() {
    let dir = temp_dir("bad");
    std::fs::write(dir.join("broken.exr"), b"not an exr at all").unwrap();
    std::fs::write(dir.join("broken.hdr"), b"#?RADIANCE\ngarbage").unwrap();
    white_png(&dir.join("tiny.png"), 4, 2);
    for (file, message) in [
        ("missing.exr", "cannot find `missing.exr`"),
        ("broken.exr", "cannot read the EXR image"),
        ("broken.hdr", "cannot read the image"),
        (
            "tiny.png",
            "4 texels wide and 2 high (it needs at least 2 wide and 3 high",
        ),
    ] {
        let scene = format!(
            "<scene version=\"3.0.0\">\n<sensor type=\"perspective\"/>\n<emitter type=\"envmap\">\n    <string name=\"filename\" value=\"{file}\"/>\n</emitter>\n</scene>\n"
        );
        let path = dir.join("scene.xml");
        std::fs::write(&path, scene).unwrap();
        let out_path = dir.join("out.exr");
        let out = Command::new(SNELL)
            .args(["render", "--quiet"])
            .arg(&path)
            .arg("-o")
            .arg(&out_path)
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{file}: {stderr}");
        assert!(stderr.contains("scene.xml:4:36: "), "{file}: {stderr}");
        assert!(stderr.contains(message), "{file}: {stderr}");
        assert!(!stderr.contains("panicked"), "{file}: {stderr}");
        assert!(!out_path.exists(), "{file}: an output file appeared");
    }
    std::fs::remove_dir_all(&dir).ok();
}

/// How long the sampling table of a 4k map (4096 x 2048) takes to build: printed, not
/// asserted (`cargo test --release --test envmap -- --ignored --nocapture`).
#[test]
#[ignore]
fn build_time_of_a_4k_map() {
    let (w, h) = (4096u32, 2048u32);
    let values: Vec<f32> = (0..w * h * 3)
        .map(|k| ((k.wrapping_mul(2_654_435_761) >> 8) % 1000) as f32 * 0.01)
        .collect();
    let texels = Arc::new(Texels {
        width: w,
        height: h,
        channels: 3,
        values,
    });
    let mut best = f64::INFINITY;
    for _ in 0..3 {
        let start = std::time::Instant::now();
        let map = EnvironmentMap::new(texels.clone(), 1.0, glam::Mat4::IDENTITY);
        best = best.min(start.elapsed().as_secs_f64());
        assert!(map.pdf(Vec3::X) > 0.0);
    }
    eprintln!(
        "the sampling table of a {w} x {h} envmap: built in {:.1} ms (best of 3)",
        best * 1e3
    );
}
