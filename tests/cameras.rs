//! Cameras and film reconstruction (issue #18, item 4): the orthographic and thin lens
//! sensors against Mitsuba 3.9.1's references, the perspective camera's parameters as Mitsuba
//! reads them, both scene formats, and the errors of bad camera parameters.

mod common;

use snell::camera::{Camera, FovAxis, Projection};
use snell::formats::{parse_scene, LoadedScene};
use snell::Vec3;
use std::path::{Path, PathBuf};

fn dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("snell-cameras-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// A Mitsuba scene of one sphere seen by `sensor` (its body: parameters and transform).
fn xml(name: &str, kind: &str, sensor: &str) -> Result<LoadedScene, String> {
    let path = dir(name).join("s.xml");
    let text = format!(
        "<scene version=\"3.0.0\">\n    <sensor type=\"{kind}\">\n        {sensor}\n        <film type=\"hdrfilm\"><integer name=\"width\" value=\"200\"/><integer name=\"height\" value=\"100\"/></film>\n    </sensor>\n    <shape type=\"sphere\"/>\n</scene>\n"
    );
    std::fs::write(&path, text).unwrap();
    snell::formats::load_scene(&path).map_err(|e| e.to_string())
}

/// The error's first line, the temporary folder taken out.
fn xml_error(name: &str, kind: &str, sensor: &str) -> String {
    let e = xml(name, kind, sensor).expect_err("an error");
    let folder = format!("{}/", dir(name).display());
    e.lines().next().unwrap().replace(&folder, "")
}

/// A TOML scene of one sphere with the camera lines `camera`.
fn toml(camera: &str) -> Result<LoadedScene, String> {
    let text = format!(
        "[camera]\neye = [0, 0, 5]\nlook_at = [0, 0, 0]\n{camera}\n[image]\nwidth = 200\nheight = 100\n[materials.m]\ntype = \"diffuse\"\n[[shapes]]\ntype = \"sphere\"\nmaterial = \"m\"\n"
    );
    parse_scene(Path::new("s.toml"), &text).map_err(|e| e.to_string())
}

fn toml_error(camera: &str) -> String {
    toml(camera)
        .expect_err("an error")
        .lines()
        .next()
        .unwrap()
        .to_string()
}

#[test]
fn orthographic_agrees_with_mitsuba() {
    common::check_feature_scene("cameras_ortho");
}

#[test]
fn thinlens_agrees_with_mitsuba() {
    common::check_feature_scene("cameras_thinlens");
}

/// Mitsuba's `orthographic` film is [-1, 1] x [-1/aspect, 1/aspect] scaled by `to_world`:
/// a scale of 2 x 3 before the look-at makes the 200 x 100 image 4 units wide and 3 high,
/// with every ray along the viewing direction, from the near clip plane.
#[test]
fn orthographic_extent_follows_the_to_world_scale() {
    let s = xml(
        "ortho",
        "orthographic",
        r#"<transform name="to_world"><scale x="2" y="3"/><lookat origin="0, 0, 5" target="0, 0, 0" up="0, 1, 0"/></transform>"#,
    )
    .unwrap();
    let c = s.settings.camera(&s.scene);
    assert!(matches!(c, Camera::Orthographic(_)));
    for (x, y, wx, wy) in [
        (0.0, 0.0, -2.0, 1.5),
        (200.0, 100.0, 2.0, -1.5),
        (100.0, 50.0, 0.0, 0.0),
    ] {
        let r = c.ray(x, y);
        assert_eq!(r.dir, -Vec3::Z);
        assert!(
            (r.origin - Vec3::new(wx, wy, 4.99)).length() < 1e-5,
            "{r:?}"
        );
        assert_eq!(r.t_max, 1e4 - 0.01);
    }
    // the TOML camera: `width` in scene units, the height from the aspect
    let t = toml("type = \"orthographic\"\nwidth = 4").unwrap();
    let r = t.settings.camera(&t.scene).ray(0.0, 0.0);
    assert!(
        (r.origin - Vec3::new(-2.0, 1.0, 5.0)).length() < 1e-6,
        "{r:?}"
    );
}

/// The thin lens rays of a pixel all pass through its point on the focal plane (a plane at
/// `focus_distance` along the viewing direction), both formats reading the same camera.
#[test]
fn thinlens_rays_meet_on_the_focal_plane() {
    let s = xml(
        "thinlens",
        "thinlens",
        r#"<float name="fov" value="40"/><float name="aperture_radius" value="0.25"/><float name="focus_distance" value="3"/>
        <transform name="to_world"><lookat origin="0, 0, 5" target="0, 0, 0" up="0, 1, 0"/></transform>"#,
    )
    .unwrap();
    assert_eq!(
        s.scene.camera.projection,
        Projection::ThinLens {
            aperture_radius: 0.25,
            focus_distance: 3.0
        }
    );
    let c = s.settings.camera(&s.scene);
    assert!(c.needs_lens_sample());
    let mut rng = common::Rng::new(4);
    for (x, y) in [(100.0, 50.0), (12.5, 90.0)] {
        let centre = c.ray(x, y);
        let focus = centre.at((3.0 - 0.0) / -centre.dir.z);
        assert!((focus.z - 2.0).abs() < 1e-5);
        for _ in 0..50 {
            let r = c.sample_ray(x, y, (rng.f(), rng.f()));
            assert!((r.origin.z - 5.0).abs() < 1e-6);
            assert!(r.origin.truncate().length() <= 0.25 + 1e-6);
            let t = (focus.z - r.origin.z) / r.dir.z;
            assert!(
                (r.at(t) - focus).length() < 1e-4,
                "{:?} vs {focus}",
                r.at(t)
            );
        }
    }
    let t = toml("type = \"thinlens\"\nfov = 40\nfov_axis = \"x\"\naperture_radius = 0.25\nfocus_distance = 3").unwrap();
    assert_eq!(t.scene.camera.projection, s.scene.camera.projection);
    let (a, b) = (t.settings.camera(&t.scene), c);
    for (x, y) in [(0.0, 0.0), (150.0, 20.0)] {
        let (ra, rb) = (
            a.sample_ray(x, y, (0.2, 0.7)),
            b.sample_ray(x, y, (0.2, 0.7)),
        );
        assert!((ra.dir - rb.dir).length() < 1e-6 && (ra.origin - rb.origin).length() < 1e-6);
    }
}

/// Mitsuba's default field of view is a 50 mm lens on 36 x 24 mm film taken along the
/// diagonal: 38.1848 degrees along x on a 768 x 576 film (Mitsuba 3.9.1 prints `x_fov =
/// 38.1848` for `{'type': 'perspective'}`); `focal_length` reads "35mm" the same way.
#[test]
fn focal_length_as_mitsuba() {
    let s = xml("focal", "perspective", "").unwrap();
    assert_eq!(s.scene.camera.fov_axis, FovAxis::Diagonal);
    let (tx, _) = FovAxis::Diagonal.half_tangents(s.scene.camera.fov, 768, 576);
    assert!((2.0 * tx.atan().to_degrees() - 38.1848).abs() < 1e-3);
    let s = xml(
        "focal35",
        "perspective",
        r#"<string name="focal_length" value="35mm"/>"#,
    )
    .unwrap();
    let expected = 2.0 * (43.26662f32 / 70.0).atan().to_degrees();
    assert!((s.scene.camera.fov - expected).abs() < 1e-4);
}

/// `principal_point_offset_x/y` shift the image as Mitsuba's do (values from Mitsuba 3.9.1's
/// `sample_ray` on a 200 x 100 film with fov 90: offset x 0.1 turns the centre ray to camera
/// (-0.2, 0, 1), offset y 0.2 to (0, -0.2, 1); camera +x is the image's left), and the clip
/// planes bound the ray by distance along the viewing direction.
#[test]
fn perspective_parameters_as_mitsuba() {
    let s = xml(
        "ppo",
        "perspective",
        r#"<float name="fov" value="90"/><float name="principal_point_offset_x" value="0.1"/><float name="principal_point_offset_y" value="0.2"/>
        <float name="near_clip" value="1"/><float name="far_clip" value="20"/>"#,
    )
    .unwrap();
    let r = s.settings.camera(&s.scene).ray(100.0, 50.0);
    // Mitsuba's camera space looks along +z with +x left: world = camera here
    let d = r.dir / r.dir.z;
    assert!((d - Vec3::new(-0.2, -0.2, 1.0)).length() < 1e-5, "{d}");
    assert!((r.at(r.t_min).z - 1.0).abs() < 1e-5 && (r.at(r.t_max).z - 20.0).abs() < 1e-4);
}

/// The TOML camera's clip planes and principal point offset are Mitsuba's (the case above, in
/// a camera looking down -z with +x to the right).
#[test]
fn toml_clip_planes_and_principal_point() {
    let s = toml("fov = 90\nfov_axis = \"x\"\nprincipal_point_offset = [0.1, 0.2]\nnear_clip = 1\nfar_clip = 20").unwrap();
    let r = s.settings.camera(&s.scene).ray(100.0, 50.0);
    let d = r.dir / -r.dir.z;
    assert!((d - Vec3::new(0.2, -0.2, -1.0)).length() < 1e-5, "{d}");
    assert!((r.at(r.t_min).z - 4.0).abs() < 1e-5 && (r.at(r.t_max).z + 15.0).abs() < 1e-4);
    // the defaults keep the TOML scenes as they were: rays from the eye, without end
    let s = toml("fov = 90").unwrap();
    let r = s.settings.camera(&s.scene).ray(100.0, 50.0);
    assert_eq!((r.t_min, r.t_max), (0.0, f32::INFINITY));
    for (camera, message) in [
        ("fov = 40\nnear_clip = 2\nfar_clip = 1", "s.toml:5:13: the clip planes need 0 <= near_clip < far_clip"),
        ("fov = 40\nnear_clip = -1", "s.toml:5:13: the clip planes need"),
        ("type = \"thinlens\"\nfov = 40\naperture_radius = 0.1\nfocus_distance = 3\nprincipal_point_offset = [0.1, 0]", "a thinlens camera takes no `principal_point_offset`"),
    ] {
        let e = toml_error(camera);
        assert!(e.contains(message), "{e}");
    }
}

#[test]
fn bad_camera_parameters() {
    let cases: [(String, &str); 10] = [
        (
            xml_error(
            "neg",
            "thinlens",
            r#"<float name="aperture_radius" value="-0.1"/>"#
        ),
            "s.xml:3:46: aperture_radius must not be negative, not -0.1",
        ),
        (
            xml_error(
            "focus0",
            "thinlens",
            r#"<float name="aperture_radius" value="0.1"/><float name="focus_distance" value="0"/>"#
        ),
            "s.xml:3:88: focus_distance must be greater than 0, not 0",
        ),
        (
            xml_error("noaperture", "thinlens", ""),
            "s.xml:2:19: a thinlens sensor needs an aperture_radius",
        ),
        (
            xml_error(
            "both",
            "perspective",
            r#"<float name="fov" value="40"/><string name="focal_length" value="20mm"/>"#
        ),
            "s.xml:2:5: give either a field of view (fov) or a focal length (focal_length), not both",
        ),
        (
            xml_error(
            "badfocal",
            "perspective",
            r#"<string name="focal_length" value="long"/>"#
        ),
            "s.xml:3:44: focal_length must be a length in mm greater than 0, like \"50mm\", not `long`",
        ),
        (
            xml_error(
            "flat",
            "orthographic",
            r#"<transform name="to_world"><scale x="0" y="1"/></transform>"#
        ),
            "s.xml:2:5: the sensor's to_world is degenerate",
        ),
        (
            toml_error("type = \"thinlens\"\nfov = 40\naperture_radius = -1\nfocus_distance = 2"),
            "s.toml:6:19: aperture_radius must be at least 0, not -1",
        ),
        (
            toml_error("type = \"thinlens\"\nfov = 40\naperture_radius = 0.1\nfocus_distance = 0"),
            "s.toml:7:18: focus_distance must be greater than 0, not 0",
        ),
        (
            toml_error("type = \"orthographic\"\nfov = 40\nwidth = 2"),
            "s.toml:4:8: a orthographic camera takes no `fov` (it is for perspective, thinlens)",
        ),
        (
            toml_error("type = \"fisheye\""),
            "s.toml:4:8: unknown camera type `fisheye` (expected \"perspective\", \"orthographic\" or \"thinlens\")",
        ),
    ];
    let wrong: Vec<String> = cases
        .iter()
        .filter(|(got, expected)| got != expected)
        .map(|(got, expected)| format!("got      {got}\nexpected {expected}"))
        .collect();
    assert!(wrong.is_empty(), "{}", wrong.join("\n"));
}

/// The figure `tests/refs/filter_refs.py` wrote for `scene`: Mitsuba's own relative MSE at
/// 64 spp against its reference (the mean over four seeds).
fn mitsuba_relmse(scene: &str) -> f64 {
    let json = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("tests/refs/{scene}.json")),
    )
    .unwrap();
    let key = "\"mitsuba_64spp_relmse\":";
    let at = json.find(key).unwrap() + key.len();
    json[at..]
        .trim_start()
        .split([',', '\n'])
        .next()
        .unwrap()
        .trim()
        .parse()
        .unwrap()
}

/// Splatting as Mitsuba does (issue #18, item 4): on the Cornell box with a tent and with a
/// Gaussian filter, Snell's relative MSE at 64 spp (the mean over seeds 1-4, as Mitsuba's
/// figure) is no larger than Mitsuba 3.9.1's own, and the channel means agree within 1%;
/// filter importance sampling, kept as an option, is the noisier (each sample lands in one
/// pixel only).
#[test]
fn splatted_filters_are_as_noisy_as_mitsuba() {
    use snell::film::{compare, read_exr};
    use snell::sampling::FilterMode;
    let refs = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/refs");
    for scene in ["cbox_tent", "cbox_gaussian"] {
        let loaded = snell::formats::load_scene(&refs.join(format!("{scene}.xml"))).unwrap();
        let reference = read_exr(&refs.join(format!("{scene}.exr"))).unwrap();
        let relmse = |mode: FilterMode, seed: u64| {
            let mut settings = loaded.settings.clone();
            settings.image.spp = 64;
            settings.image.seed = seed;
            settings.image.filter_mode = mode;
            let image = snell::render::render(&loaded.scene, &settings, &|| {}).image;
            let c = compare(&image, &reference, 16);
            assert!(
                c.mean_deviation <= 0.01,
                "{scene}: means {} vs {}",
                c.mean,
                c.reference_mean
            );
            c.relative_mse
        };
        let splat = (1..=4).map(|s| relmse(FilterMode::Splat, s)).sum::<f64>() / 4.0;
        let importance = relmse(FilterMode::Importance, 1);
        let mitsuba = mitsuba_relmse(scene);
        eprintln!(
            "{scene}: relative MSE at 64 spp {splat:.4e} splatted, {importance:.4e} by filter importance sampling (seed 1); Mitsuba's {mitsuba:.4e} ({:.3}x and {:.2}x)",
            splat / mitsuba,
            importance / mitsuba
        );
        assert!(
            splat <= mitsuba,
            "{scene}: {splat} above Mitsuba's {mitsuba}"
        );
        assert!(importance > 1.5 * mitsuba);
    }
}

/// Splatted images are bit-identical on 1 and 2 threads (the tiles' blocks are added in tile
/// order), also for a crop window, a sample count that is not a multiple of the batch and a
/// thin lens camera.
#[test]
fn splatting_is_deterministic_across_threads() {
    let refs = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/refs");
    let mut loaded = snell::formats::load_scene(&refs.join("cbox_gaussian.xml")).unwrap();
    loaded.settings.image.spp = 7;
    let a = common::bits(&common::render_on_threads(&loaded, 1));
    assert_eq!(a, common::bits(&common::render_on_threads(&loaded, 2)));
    loaded.settings.image.crop = Some([5, 37, 50, 41]);
    loaded.settings.image.filter = snell::sampling::PixelFilter::Lanczos { lobes: 3 };
    loaded.scene.camera.projection = Projection::ThinLens {
        aperture_radius: 0.1,
        focus_distance: 3.0,
    };
    let a = common::bits(&common::render_on_threads(&loaded, 1));
    assert_eq!(a, common::bits(&common::render_on_threads(&loaded, 2)));
}

/// The filters' parameters from Mitsuba XML (Mitsuba's names and defaults), and the errors of
/// bad ones in both formats.
#[test]
fn filter_parameters_and_errors() {
    use snell::sampling::{FilterMode, PixelFilter};
    let load = |name: &str, rfilter: &str| {
        let path = dir(name).join("s.xml");
        let text = format!(
            "<scene version=\"3.0.0\">\n    <sensor type=\"perspective\">\n        <film type=\"hdrfilm\">\n            {rfilter}\n        </film>\n    </sensor>\n</scene>\n"
        );
        std::fs::write(&path, text).unwrap();
        snell::formats::load_scene(&path)
            .map(|l| l.settings.image.filter)
            .map_err(|e| {
                let folder = format!("{}/", dir(name).display());
                e.to_string().lines().next().unwrap().replace(&folder, "")
            })
    };
    assert_eq!(
        load("mitchell", r#"<rfilter type="mitchell"/>"#),
        Ok(PixelFilter::Mitchell {
            b: 1.0 / 3.0,
            c: 1.0 / 3.0
        })
    );
    assert_eq!(
        load(
            "mitchellbc",
            r#"<rfilter type="mitchell"><float name="B" value="0.5"/><float name="C" value="0.25"/></rfilter>"#
        ),
        Ok(PixelFilter::Mitchell { b: 0.5, c: 0.25 })
    );
    assert_eq!(
        load("catmullrom", r#"<rfilter type="catmullrom"/>"#),
        Ok(PixelFilter::Mitchell { b: 0.0, c: 0.5 })
    );
    assert_eq!(
        load(
            "lanczos",
            r#"<rfilter type="lanczos"><integer name="lobes" value="2"/></rfilter>"#
        ),
        Ok(PixelFilter::Lanczos { lobes: 2 })
    );
    // no rfilter: Mitsuba's default Gaussian
    assert_eq!(
        load("default", ""),
        Ok(PixelFilter::Gaussian { stddev: 0.5 })
    );
    assert_eq!(
        load(
            "lobes0",
            r#"<rfilter type="lanczos"><integer name="lobes" value="0"/></rfilter>"#
        ),
        Err("s.xml:4:66: lobes must lie between 1 and 16, not 0".to_string())
    );
    assert_eq!(
        load(
            "stddev",
            r#"<rfilter type="gaussian"><float name="stddev" value="-1"/></rfilter>"#
        ),
        Err("s.xml:4:66: stddev must be greater than 0, not -1".to_string())
    );
    let text = "[camera]\neye = [0, 0, 5]\nlook_at = [0, 0, 0]\nfov = 40\n[image]\nfilter = \"catmullrom\"\nfilter_mode = \"importance\"\n";
    let s = parse_scene(Path::new("s.toml"), text).unwrap();
    assert_eq!(
        s.settings.image.filter,
        PixelFilter::Mitchell { b: 0.0, c: 0.5 }
    );
    assert_eq!(s.settings.image.filter_mode, FilterMode::Importance);
    let bad = "[camera]\neye = [0, 0, 5]\nlook_at = [0, 0, 0]\nfov = 40\n[image]\nfilter_mode = \"scatter\"\n";
    let e = parse_scene(Path::new("s.toml"), bad)
        .unwrap_err()
        .to_string();
    assert_eq!(
        e.lines().next().unwrap(),
        "s.toml:6:15: unknown filter mode `scatter` (expected splat or importance)"
    );
}
