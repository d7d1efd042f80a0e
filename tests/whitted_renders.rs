//! Small renders checked against values computed by hand from the formulas (issue #2).

mod common;

use approx::assert_relative_eq;
use common::{bits, render_on_threads};
use snell::formats::{parse_scene, LoadedScene};
use snell::render::render;
use snell::Vec3;
use std::f32::consts::PI;
use std::path::Path;

fn scene(toml: &str) -> LoadedScene {
    parse_scene(Path::new("test.toml"), toml).unwrap_or_else(|e| panic!("{e}"))
}

fn render_image(s: &LoadedScene) -> snell::film::Image {
    render(&s.scene, &s.settings, &|| {}).image
}

/// A camera 5 above the origin looking straight down: with 1 spp and an odd image size the
/// centre pixel's ray goes exactly through the origin.
const LOOK_DOWN: &str = r#"
[camera]
eye = [0, 5, 0]
look_at = [0, 0, 0]
up = [0, 0, -1]
fov = 30
[image]
width = 11
height = 11
spp = 1
"#;

#[test]
fn diffuse_plane_under_a_point_light() {
    let s = scene(&format!(
        r#"{LOOK_DOWN}
[materials.grey]
type = "diffuse"
reflectance = [0.6, 0.5, 0.4]
[[shapes]]
type = "plane"
point = [0, 0, 0]
normal = [0, 1, 0]
material = "grey"
[[lights]]
type = "point"
position = [1, 2, 0.5]
intensity = [10, 20, 30]
"#
    ));
    let img = render_image(&s);
    // r^2 = 1 + 4 + 0.25, cos θ = 2 / r: L = R / π * I cos θ / r^2
    let r2: f32 = 5.25;
    let cos = 2.0 / r2.sqrt();
    let expected = Vec3::new(0.6, 0.5, 0.4) / PI * Vec3::new(10.0, 20.0, 30.0) * cos / r2;
    let got = img.get(5, 5);
    assert_relative_eq!(got.x, expected.x, max_relative = 1e-5);
    assert_relative_eq!(got.y, expected.y, max_relative = 1e-5);
    assert_relative_eq!(got.z, expected.z, max_relative = 1e-5);
}

#[test]
fn mirror_shows_what_it_reflects() {
    // camera ray (0,-1,-1) hits the mirror floor at (0,0,-1), reflects along (0,1,-1) to the
    // wall z = -2 at (0,1,-2), lit head-on by a light 0.5 in front of it: E = I / 0.25
    let s = scene(
        r#"
[camera]
eye = [0, 1, 0]
look_at = [0, 0, -1]
up = [0, 1, 0]
fov = 20
[image]
width = 9
height = 9
[materials.mirror]
type = "mirror"
reflectance = [0.8, 0.7, 0.6]
[materials.wall]
type = "diffuse"
reflectance = [0.5, 0.5, 0.5]
[[shapes]]
type = "plane"
point = [0, 0, 0]
normal = [0, 1, 0]
material = "mirror"
[[shapes]]
type = "plane"
point = [0, 0, -2]
normal = [0, 0, 1]
material = "wall"
[[lights]]
type = "point"
position = [0, 1, -1.5]
intensity = [1, 1, 1]
"#,
    );
    let got = render_image(&s).get(4, 4);
    let wall = 0.5 / PI * 1.0 / 0.25;
    assert_relative_eq!(got.x, 0.8 * wall, max_relative = 1e-4);
    assert_relative_eq!(got.y, 0.7 * wall, max_relative = 1e-4);
    assert_relative_eq!(got.z, 0.6 * wall, max_relative = 1e-4);
}

#[test]
fn shadowed_pixel_shows_only_the_ambient_term() {
    let s = scene(&format!(
        r#"{LOOK_DOWN}
[integrator]
type = "whitted"
ambient = [0.1, 0.2, 0.3]
[materials.grey]
type = "diffuse"
reflectance = [0.5, 0.5, 0.5]
[[shapes]]
type = "plane"
point = [0, 0, 0]
normal = [0, 1, 0]
material = "grey"
# a small triangle between the light and the origin, outside the camera's view of the origin
[[shapes]]
type = "triangle"
vertices = [[0.9, 2.9, -0.2], [1.1, 2.9, -0.2], [1.0, 2.9, 0.2]]
material = "grey"
[[lights]]
type = "point"
position = [1, 3, 0]
intensity = [5, 5, 5]
"#
    ));
    let img = render_image(&s);
    let got = img.get(5, 5);
    assert_relative_eq!(got.x, 0.05, max_relative = 1e-6);
    assert_relative_eq!(got.y, 0.10, max_relative = 1e-6);
    assert_relative_eq!(got.z, 0.15, max_relative = 1e-6);
    // a lit pixel nearby is brighter than the ambient term
    assert!(img.get(0, 5).x > 0.06);
}

/// pbrt-v4 `integrators_test.cpp` (peer-tests.md): a camera inside a sphere of albedo 0.5
/// around point lights of total intensity π. A direct-lighting integrator reads 0.5 in every
/// pixel: E = π / 1^2 at normal incidence, L = (0.5 / π) E.
#[test]
fn pbrt_camera_inside_a_sphere_reads_one_half() {
    for lights in [1, 4] {
        let mut toml = String::from(
            r#"
[camera]
eye = [0, 0, 0]
look_at = [0, 0, 1]
up = [0, 1, 0]
fov = 90
[image]
width = 10
height = 10
spp = 4
[materials.half]
type = "diffuse"
reflectance = [0.5, 0.5, 0.5]
[[shapes]]
type = "sphere"
center = [0, 0, 0]
radius = 1
material = "half"
"#,
        );
        for _ in 0..lights {
            let i = PI / lights as f32;
            toml += &format!(
                "[[lights]]\ntype = \"point\"\nposition = [0, 0, 0]\nintensity = [{i}, {i}, {i}]\n"
            );
        }
        let img = render_image(&scene(&toml));
        for p in &img.pixels {
            for c in p.to_array() {
                assert_relative_eq!(c, 0.5, max_relative = 1e-5);
            }
        }
    }
}

/// Entering and leaving a glass slab at normal incidence: the lecture's perfect glass lets all
/// light through and the (η_1/η_2)^2 factors cancel; the dielectric loses F = 0.04 at each face
/// and gains it back only through inter-reflections (which reach the black background here).
#[test]
fn glass_slab_transmits_the_background() {
    let slab = |kind: &str| {
        scene(&format!(
            r#"
background = [1, 1, 1]
[camera]
eye = [0, 0, 5]
look_at = [0, 0, 0]
fov = 10
[image]
width = 3
height = 3
[integrator]
type = "whitted"
max_depth = 2
[materials.g]
type = "{kind}"
ior = 1.5
[[shapes]]
type = "box"
min = [-10, -10, -1]
max = [10, 10, 1]
material = "g"
"#
        ))
    };
    let perfect = render_image(&slab("glass")).get(1, 1);
    assert_relative_eq!(perfect.x, 1.0, max_relative = 1e-5);
    // depth 2: camera ray, refracted ray inside, refracted ray out; the two reflected rays are
    // the only others: F (background) + (1-F) [F * (inner reflection, cut at depth 2) + (1-F) 1]
    let d = render_image(&slab("dielectric")).get(1, 1);
    let f = 0.04f32;
    assert_relative_eq!(d.x, f + (1.0 - f) * (1.0 - f), max_relative = 1e-4);
}

#[test]
fn recursion_stops_at_max_depth() {
    // a mirror in front of the camera and, optionally, one behind it facing it
    let s = |depth: u32, mirror_behind: bool| {
        let behind = if mirror_behind {
            "[[shapes]]\ntype = \"plane\"\npoint = [0, 0, 1]\nnormal = [0, 0, -1]\nmaterial = \"m\"\n"
        } else {
            ""
        };
        scene(&format!(
            r#"
background = [1, 1, 1]
[camera]
eye = [0, 0, 0]
look_at = [0, 0, -1]
fov = 1
[image]
width = 1
height = 1
[integrator]
type = "whitted"
max_depth = {depth}
[materials.m]
type = "mirror"
reflectance = [0.5, 0.5, 0.5]
[[shapes]]
type = "plane"
point = [0, 0, -1]
normal = [0, 0, 1]
material = "m"
{behind}"#
        ))
    };
    // between two mirrors every ray hits a mirror; the deepest ray is shaded without recursion
    // and returns 0 (and the recursion ends: no stack overflow)
    for depth in [0u32, 1, 3, 50] {
        assert_eq!(
            render_image(&s(depth, true)).get(0, 0),
            Vec3::ZERO,
            "depth {depth}"
        );
    }
    // with one mirror the reflection escapes to the background: max_depth 0 shades the camera
    // ray's hit without recursing, max_depth 1 sees 0.5 x 1
    assert_eq!(render_image(&s(0, false)).get(0, 0), Vec3::ZERO);
    assert_eq!(render_image(&s(1, false)).get(0, 0), Vec3::splat(0.5));
}

#[test]
fn same_image_on_one_and_two_threads() {
    let mut s = snell::formats::load_scene(Path::new("scenes/lecture.toml")).unwrap();
    s.settings.image.width = 48;
    s.settings.image.height = 36;
    s.settings.image.spp = 5;
    let two = render_on_threads(&s, 2);
    assert_eq!(bits(&render_on_threads(&s, 1)), bits(&two));
    // and the seed matters
    s.settings.image.seed += 1;
    assert_ne!(bits(&render_on_threads(&s, 2)), bits(&two));
}
