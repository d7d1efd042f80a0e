//! Rough and thin glass against Mitsuba 3.9.1 (issue #17): `tests/refs/roughdielectric.xml`,
//! a GGX 0.1 roughdielectric of bk7 in air, a Beckmann 0.35 one of index 1.33 and a
//! thindielectric, on a diffuse floor under a constant environment, rendered by Snell and
//! compared with Mitsuba's own image of it (`tests/refs/render_reference.py`, 16384 spp),
//! sphere by sphere.

mod common;

use snell::film::{compare, read_exr, Image};
use snell::formats::load_scene;
use std::path::Path;

/// The mean of the pixels in [x0, x1) x [y0, y1).
fn mean(image: &Image, (x0, x1): (u32, u32), (y0, y1): (u32, u32)) -> snell::Vec3 {
    let mut sum = glam::DVec3::ZERO;
    for y in y0..y1 {
        for x in x0..x1 {
            sum += image.get(x, y).as_dvec3();
        }
    }
    (sum / ((x1 - x0) * (y1 - y0)) as f64).as_vec3()
}

#[test]
fn rough_glass_agrees_with_mitsuba() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/refs");
    let mut s = load_scene(&dir.join("roughdielectric.xml")).unwrap();
    s.settings.image.spp = 256;
    let ours = snell::render::render(&s.scene, &s.settings, &|| {}).image;
    let reference = read_exr(&dir.join("roughdielectric.exr")).unwrap();
    // each sphere's pixels and the floor: Snell's mean within 1% of Mitsuba's
    for (name, xs, ys) in [
        ("GGX 0.1 bk7", (12, 26), (24, 40)),
        ("Beckmann 0.35 water", (42, 56), (24, 40)),
        ("thin bk7", (70, 84), (24, 40)),
        ("floor", (0, 96), (56, 64)),
    ] {
        let (a, b) = (mean(&ours, xs, ys), mean(&reference, xs, ys));
        println!("{name}: {a} against Mitsuba's {b}");
        for c in 0..3 {
            assert!(
                (a[c] / b[c] - 1.0).abs() < 0.01,
                "{name}: {a} against Mitsuba's {b}"
            );
        }
    }
    let c = compare(&ours, &reference, 16);
    println!("relative MSE {}", c.relative_mse);
    assert!(c.relative_mse < 5e-3, "relative MSE {}", c.relative_mse);
}

#[test]
#[ignore = "needs the checkerboard texture"]
fn rough_glass_feature_scene() {
    common::check_feature_scene("rough_glass");
}
