//! Mitsuba's `aov` integrator (issue #18 item 6), against Mitsuba 3.9.1 itself: the scene
//! tests/refs/aov.xml (a checkered sphere, a curved uv-mapped OBJ patch with vertex normals, a
//! tilted rectangle, a nested `path` and an unnamed nested `direct`) rendered by
//! tests/refs/aov_reference.py into aov_centre.exr (1 sample at each pixel centre), aov_box.exr
//! and aov_gaussian.exr (64 independent samples a pixel), with the film's channel order in
//! aov_channels.txt.

use snell::film::{read_exr_channels, ChannelImage};
use snell::formats::{load_scene_with, LoadedScene, MitsubaOptions};
use snell::integrators::Integrator;
use snell::render::{render, render_channels};
use std::path::{Path, PathBuf};
use std::process::Command;

fn refs() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/refs")
}

/// The test scene with `$name` values `defines`.
fn scene(defines: &[(&str, &str)]) -> LoadedScene {
    let options = MitsubaOptions {
        defines: defines
            .iter()
            .map(|(n, v)| (n.to_string(), v.to_string()))
            .collect(),
        lenient: false,
    };
    load_scene_with(&refs().join("aov.xml"), &options).unwrap()
}

fn reference(name: &str) -> ChannelImage {
    read_exr_channels(&refs().join(name)).unwrap()
}

fn rendered(s: &LoadedScene) -> ChannelImage {
    render_channels(&s.scene, &s.settings, &|| {}).0
}

/// The AOV channel groups compared with Mitsuba, by name (`dd.y` is a name with a dot).
const AOVS: [&str; 6] = ["dd.y", "nn", "pp", "uv", "gn", "alb"];

/// The channels of `image` whose name is `group` and a one-letter suffix.
fn group<'a>(image: &'a ChannelImage, group: &str) -> Vec<(&'a str, &'a [f32])> {
    image
        .channels
        .iter()
        .filter(|(n, _)| {
            n.strip_prefix(group)
                .and_then(|s| s.strip_prefix('.'))
                .is_some_and(|s| s.len() == 1)
        })
        .map(|(n, v)| (n.as_str(), v.as_slice()))
        .collect()
}

/// The channel names and their order are Mitsuba's film's (R G B, each nested integrator's
/// RGBA in document order, an unnamed one called `_arg_0`, then the AOVs in the order of the
/// `aovs` string with Mitsuba's suffixes), and the EXR the command line writes holds exactly
/// the channels of Mitsuba's file.
#[test]
fn channel_names_and_order_are_mitsubas() {
    let s = scene(&[]);
    let mitsuba: Vec<String> = std::fs::read_to_string(refs().join("aov_channels.txt"))
        .unwrap()
        .lines()
        .map(String::from)
        .collect();
    let Integrator::Aov(aov) = &s.settings.integrator else {
        panic!("an aov integrator");
    };
    assert_eq!(aov.channel_names(), mitsuba);
    assert_eq!(rendered(&s).names(), mitsuba);

    let out = std::env::temp_dir().join(format!("snell-aov-{}.exr", std::process::id()));
    let status = Command::new(env!("CARGO_BIN_EXE_snell"))
        .args(["render", "--quiet"])
        .arg(refs().join("aov.xml"))
        .arg("-o")
        .arg(&out)
        .status()
        .unwrap();
    assert!(status.success());
    let written = read_exr_channels(&out).unwrap();
    std::fs::remove_file(&out).unwrap();
    assert_eq!((written.width, written.height), (64, 48));
    // OpenEXR sorts channels by name, in Mitsuba's file as in ours
    assert_eq!(written.names(), reference("aov_centre.exr").names());
    // and the values are those rendered
    assert_eq!(written.channel("pp.X"), rendered(&s).channel("pp.X"));
}

/// Without nested integrators the file still begins with R G B, black, as Mitsuba's film
/// writes it (checked with Mitsuba 3.9.1: `R G B dd.T ...`, R = G = B = 0).
#[test]
fn without_nested_integrators_rgb_is_black() {
    let d = std::env::temp_dir().join(format!("snell-aov-plain-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    let xml = std::fs::read_to_string(refs().join("aov.xml"))
        .unwrap()
        .replace(
            "../meshes/",
            &format!("{}/", refs().join("../meshes").display()),
        );
    let start = xml.find("<integrator type=\"path\"").unwrap();
    let end = xml.find("<integrator type=\"direct\"/>").unwrap() + 27;
    let plain = format!("{}{}", &xml[..start], &xml[end..]);
    std::fs::write(d.join("plain.xml"), plain).unwrap();
    let s = load_scene_with(&d.join("plain.xml"), &MitsubaOptions::default()).unwrap();
    let image = rendered(&s);
    assert_eq!(
        image.names()[..5],
        ["R", "G", "B", "dd.y.T", "nn.X"],
        "{:?}",
        image.names()
    );
    for c in ["R", "G", "B"] {
        assert!(image.channel(c).unwrap().iter().all(|&v| v == 0.0));
    }
    // the AOVs do not depend on the nested integrators
    let full = rendered(&scene(&[]));
    for name in &image.names()[3..] {
        assert_eq!(image.channel(name), full.channel(name), "{name}");
    }
}

/// One sample through each pixel centre: every AOV is that of one ray, and Snell's equals
/// Mitsuba's to float precision in every pixel (depth counted from the near clip plane, as
/// Mitsuba's cameras start their rays there; misses 0). The nested `direct` integrator (a
/// point light: no random choice reaches the image) and the alphas agree as well.
#[test]
fn pixel_centre_aovs_equal_mitsubas() {
    let s = scene(&[]);
    assert_eq!(s.settings.image.spp, 1);
    let ours = rendered(&s);
    let theirs = reference("aov_centre.exr");
    let close = |a: f32, b: f32, tol: f32| (a - b).abs() <= tol * b.abs().max(1.0);
    for g in AOVS {
        for (name, mine) in group(&ours, g) {
            let m = theirs.channel(name).unwrap();
            let worst = mine
                .iter()
                .zip(m)
                .map(|(a, b)| (a - b).abs() / b.abs().max(1.0))
                .fold(0.0f32, f32::max);
            assert!(worst < 2e-5, "{name}: largest difference {worst}");
        }
    }
    // a sample that sees nothing is 0 (a third of the image is sky)
    let sky = theirs
        .channel("dd.y.T")
        .unwrap()
        .iter()
        .filter(|&&d| d == 0.0)
        .count();
    assert!(sky > 500, "{sky}");
    for name in ["my_image.A", "_arg_0.A"] {
        assert_eq!(ours.channel(name), theirs.channel(name), "{name}");
    }
    let mut off = 0;
    for c in ["_arg_0.R", "_arg_0.G", "_arg_0.B"] {
        let (a, b) = (ours.channel(c).unwrap(), theirs.channel(c).unwrap());
        off += a
            .iter()
            .zip(b)
            .filter(|(a, b)| !close(**a, **b, 1e-3))
            .count();
    }
    assert!(off <= 3, "{off} values of the direct image differ");
    // the triangle index: equal on the sphere (0) and the OBJ patch; Mitsuba splits the
    // rectangle along the other diagonal than Snell's two triangles, so the floor (its
    // albedo 0.7, 0.6, 0.5) is left out
    let floor: Vec<bool> = theirs
        .channel("alb.R")
        .unwrap()
        .iter()
        .map(|&r| (r - 0.7).abs() < 1e-4)
        .collect();
    let (a, b) = (
        ours.channel("pi.I").unwrap(),
        theirs.channel("pi.I").unwrap(),
    );
    let patch = b.iter().filter(|&&i| i > 0.0).count();
    assert!(patch > 200, "{patch}");
    for (i, (a, b)) in a.iter().zip(b).enumerate() {
        if !floor[i] {
            assert_eq!(a, b, "pixel {i}");
        }
    }
}

/// sum (a - b)^2 over a group's channels and pixels.
fn squared_difference(a: &ChannelImage, b: &ChannelImage, g: &str) -> f64 {
    group(a, g)
        .into_iter()
        .map(|(name, x)| {
            let y = b.channel(name).unwrap();
            x.iter()
                .zip(y)
                .map(|(x, y)| ((x - y) as f64).powi(2))
                .sum::<f64>()
        })
        .sum()
}

/// For each AOV group, the squared difference from Mitsuba's 64 spp image over the squared
/// difference between two Snell images of different seeds. Both differences are of two
/// independent estimates of the same filtered pixel: if Snell's estimate has Mitsuba's mean
/// (and about its variance) the ratio is near 1; a systematic difference (another filter,
/// another footprint, a wrong value) makes it larger.
fn noise_ratios(filter: &str, reference_file: &str) -> Vec<(&'static str, f64)> {
    let defines = [
        ("spp", "64"),
        ("sampler", "independent"),
        ("filter", filter),
    ];
    let a = scene(&defines);
    let mut b = scene(&defines);
    b.settings.image.seed = a.settings.image.seed + 1;
    let (x, y) = (rendered(&a), rendered(&b));
    let m = reference(reference_file);
    AOVS.iter()
        .map(|&g| {
            (
                g,
                squared_difference(&x, &m, g) / squared_difference(&x, &y, g),
            )
        })
        .collect()
}

/// 64 samples a pixel through the box filter, and through Mitsuba's Gaussian (splatted):
/// the AOVs are filtered means of the samples as Mitsuba's film makes them. Measured ratios
/// (fixed seeds): 0.83 .. 1.09 with the box filter, 0.87 .. 1.27 with the Gaussian; against
/// the other filter's reference 2.0 .. 2.9 (the box filter's AOVs against Mitsuba's Gaussian
/// image, the control below) and 7.7 .. 10.6 (Gaussian against box), so the bound 1.5 tells
/// the filters apart. The index AOV is left out: the rectangle's halves differ (see
/// `pixel_centre_aovs_equal_mitsubas`).
#[test]
fn filtered_aovs_match_mitsuba() {
    for (filter, file) in [("box", "aov_box.exr"), ("gaussian", "aov_gaussian.exr")] {
        for (g, r) in noise_ratios(filter, file) {
            eprintln!("{filter} {g}: ratio {r:.3}");
            assert!(r < 1.5, "{filter} {g}: ratio {r}");
        }
    }
    // control: the box filter's AOVs against Mitsuba's Gaussian image
    for (g, r) in noise_ratios("box", "aov_gaussian.exr") {
        eprintln!("box against gaussian {g}: ratio {r:.3}");
        assert!(r > 1.8, "box against gaussian {g}: ratio {r}");
    }
}

/// Each nested integrator's channels are its own render, bit for bit (R G B being the first
/// one's), and the whole output is the same for any number of threads.
#[test]
fn nested_integrators_render_as_alone_and_deterministically() {
    let s = scene(&[
        ("spp", "4"),
        ("sampler", "independent"),
        ("filter", "gaussian"),
    ]);
    let Integrator::Aov(aov) = &s.settings.integrator else {
        panic!("an aov integrator");
    };
    let image = rendered(&s);
    for (i, nested) in aov.nested.iter().enumerate() {
        let alone = render(
            &s.scene,
            &s.settings.with_integrator(&nested.integrator),
            &|| {},
        );
        for (c, suffix) in ["R", "G", "B"].into_iter().enumerate() {
            let plane: Vec<f32> = alone.image.pixels.iter().map(|p| p[c]).collect();
            let name = format!("{}.{suffix}", nested.name);
            assert_eq!(image.channel(&name).unwrap(), plane, "{name}");
            if i == 0 {
                assert_eq!(image.channel(suffix).unwrap(), plane, "{suffix}");
            }
        }
    }
    assert_eq!(aov.nested[0].name, "my_image");
    assert!(matches!(aov.nested[0].integrator, Integrator::Path(p) if p.max_depth == 3));
    assert_eq!(aov.nested[1].name, "_arg_0");
    for threads in [1, 3] {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        assert_eq!(pool.install(|| rendered(&s)), image, "{threads} threads");
    }
}

/// Writes `xml` (the test scene's sensor, `INTEGRATOR` replaced) and runs `snell render` on
/// it into `out`: the exit code and standard error.
fn run(name: &str, integrator: &str, out: &str) -> (Option<i32>, String, bool) {
    let d = std::env::temp_dir().join(format!("snell-aov-cli-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    let xml = format!(
        "<scene version=\"3.0.0\">\n    {integrator}\n    <sensor type=\"perspective\">\n        <film type=\"hdrfilm\"><integer name=\"width\" value=\"8\"/><integer name=\"height\" value=\"6\"/></film>\n    </sensor>\n    <shape type=\"sphere\"/>\n</scene>\n"
    );
    std::fs::write(d.join("s.xml"), xml).unwrap();
    let output = Command::new(env!("CARGO_BIN_EXE_snell"))
        .args(["render", "--quiet"])
        .arg(d.join("s.xml"))
        .arg("-o")
        .arg(d.join(out))
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&output.stderr).replace(&format!("{}/", d.display()), "");
    let written = std::fs::read_dir(&d).unwrap().count() > 1;
    (output.status.code(), stderr, written)
}

/// Bad `aovs` strings and nesting are errors at the token, with exit status 2 and no file.
#[test]
fn malformed_aovs_are_located_errors() {
    for (name, integrator, message) in [
        (
            "unknown",
            r#"<integrator type="aov"><string name="aovs" value="dd:depth, nn:normal"/></integrator>"#,
            "s.xml:2:65: unknown AOV type `normal` (expected one of: albedo, depth, position, uv, geo_normal, sh_normal, prim_index, shape_index)",
        ),
        (
            "pair",
            r#"<integrator type="aov"><string name="aovs" value="dd:depth,nn"/></integrator>"#,
            "s.xml:2:64: invalid AOV `nn`: expected a name:type pair",
        ),
        (
            "empty_name",
            r#"<integrator type="aov"><string name="aovs" value=":depth"/></integrator>"#,
            "s.xml:2:55: invalid AOV `:depth`: expected a name:type pair",
        ),
        (
            "twice",
            r#"<integrator type="aov"><string name="aovs" value="a:uv,a:uv"/></integrator>"#,
            "s.xml:2:60: the channel `a.U` is written twice",
        ),
        (
            "missing",
            r#"<integrator type="aov"/>"#,
            "s.xml:2:23: the aov integrator needs an `aovs` string",
        ),
        (
            "nested_aov",
            r#"<integrator type="aov"><string name="aovs" value="d:depth"/><integrator type="aov"/></integrator>"#,
            "s.xml:2:65: an aov integrator cannot nest another aov integrator",
        ),
        (
            "nested_twice",
            r#"<integrator type="aov"><string name="aovs" value="d:depth"/><integrator type="path" name="a"/><integrator type="direct" name="a"/></integrator>"#,
            "s.xml:2:99: a nested integrator called `a` is written twice",
        ),
        (
            "nested_shape",
            r#"<integrator type="aov"><string name="aovs" value="d:depth"/><shape type="sphere"/></integrator>"#,
            "s.xml:2:65: unsupported <shape> in <integrator type=\"aov\">",
        ),
    ] {
        let (code, stderr, written) = run(name, integrator, "out.exr");
        assert_eq!(code, Some(2), "{name}: {stderr}");
        assert!(stderr.contains(message), "{name}: {stderr}");
        assert!(!written, "{name}: an output was written");
    }
}

/// A PNG holds no named channels (and Mitsuba's hdrfilm writes no PNG): an aov render to a
/// .png is an error before rendering, exit status 2, no file.
#[test]
fn png_output_is_an_error() {
    let (code, stderr, written) = run(
        "png",
        r#"<integrator type="aov"><string name="aovs" value="d:depth"/><integrator type="path" name="img"/></integrator>"#,
        "out.png",
    );
    assert_eq!(code, Some(2), "{stderr}");
    assert!(
        stderr.contains("out.png: an aov render writes named channels, which only OpenEXR holds"),
        "{stderr}"
    );
    assert!(!written);
}

/// The TOML format takes the integrator too (without nested integrators); at one stratified
/// sample a pixel the new channels are the older `--aov` images (`render_aov`, one ray through
/// each pixel centre) bit for bit: position, geometric normal, albedo.
#[test]
fn toml_aov_equals_the_older_first_hit_images() {
    use snell::render::{render_aov, Aov};
    let text =
        std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/lecture.toml"))
            .unwrap()
            .replace(
                "type = \"whitted\"\nmax_depth = 8\nambient = [0.03, 0.03, 0.03]",
                "type = \"aov\"\naovs = \"p:position, n:geo_normal, a:albedo\"",
            )
            .replace("spp = 16", "spp = 1\nsampler = \"stratified\"");
    let d = std::env::temp_dir().join(format!("snell-aov-toml-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    std::fs::write(d.join("lecture.toml"), text).unwrap();
    let mut s = load_scene_with(&d.join("lecture.toml"), &MitsubaOptions::default()).unwrap();
    s.settings.image.width = 64;
    s.settings.image.height = 48;
    let image = rendered(&s);
    assert_eq!(
        image.names(),
        ["R", "G", "B", "p.X", "p.Y", "p.Z", "n.X", "n.Y", "n.Z", "a.R", "a.G", "a.B"]
    );
    for (aov, prefix) in [(Aov::Position, "p"), (Aov::Normal, "n"), (Aov::Albedo, "a")] {
        let old = render_aov(&s.scene, &s.settings, aov);
        for (c, suffix) in group(&image, prefix).into_iter().enumerate() {
            let plane: Vec<f32> = old.pixels.iter().map(|p| p[c]).collect();
            assert_eq!(suffix.1, plane, "{}", suffix.0);
        }
    }
}

/// BSDFs without a diffuse colour: Mitsuba's albedo is its default π f(wi, n) (the glossy
/// peak of a rough gold conductor and of a rough dielectric, aov_albedo.xml), which Snell's
/// equals at the pixel centres: to 1e-4 but for the pixels at the spheres' rims (measured:
/// 18 of 384 values, up to 0.3%, where the value falls steeply with the normal); where the
/// camera sees nothing it is 0.
#[test]
fn albedo_of_rough_bsdfs_is_mitsubas_default() {
    let s = load_scene_with(&refs().join("aov_albedo.xml"), &MitsubaOptions::default()).unwrap();
    let ours = rendered(&s);
    let theirs = reference("aov_albedo.exr");
    let (mut lit, mut rim) = (0, 0);
    for name in ["alb.R", "alb.G", "alb.B"] {
        let (a, b) = (ours.channel(name).unwrap(), theirs.channel(name).unwrap());
        for (i, (a, b)) in a.iter().zip(b).enumerate() {
            let relative = (a - b).abs() / b.abs().max(1e-3);
            assert!(relative < 5e-3, "{name} pixel {i}: {a} vs Mitsuba's {b}");
            rim += (relative > 1e-4) as usize;
            lit += (*b > 0.05) as usize;
            assert_eq!(
                *a == 0.0,
                *b == 0.0,
                "{name} pixel {i}: {a} vs Mitsuba's {b}"
            );
        }
    }
    eprintln!(
        "{rim} of {} values differ by more than 1e-4, {lit} above 0.05",
        3 * 128
    );
    assert!(rim <= 36, "{rim} values differ by more than 1e-4");
    assert!(lit > 30, "{lit}");
}
