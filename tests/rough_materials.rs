//! Rough materials against Mitsuba 3.9.1 (issue #17): `tests/refs/roughconductor.xml`, three
//! rough conductors (GGX and Beckmann, with and without eta and k) under a constant
//! environment, rendered by Snell and compared with Mitsuba's own image of it
//! (`tests/refs/render_reference.py`, 8192 spp), sphere by sphere.

mod common;

use common::region_mean;
use snell::film::{compare, read_exr};
use snell::formats::load_scene;
use std::path::Path;

#[test]
fn rough_conductors_agree_with_mitsuba() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/refs");
    let mut s = load_scene(&dir.join("roughconductor.xml")).unwrap();
    s.settings.image.spp = 256;
    let ours = snell::render::render(&s.scene, &s.settings, &|| {}).image;
    let reference = read_exr(&dir.join("roughconductor.exr")).unwrap();
    // each sphere's pixels (GGX gold, Beckmann copper, GGX without Fresnel) and the floor:
    // Snell's mean within 1% of Mitsuba's (at 2048 spp they agree within 0.1%)
    for (name, xs, ys) in [
        ("GGX 0.2 gold", (12, 26), (24, 40)),
        ("Beckmann 0.4 copper", (42, 56), (24, 40)),
        ("GGX 0.3 none", (70, 84), (24, 40)),
        ("floor", (0, 96), (56, 64)),
    ] {
        let (a, b) = (region_mean(&ours, xs, ys), region_mean(&reference, xs, ys));
        for c in 0..3 {
            assert!(
                (a[c] / b[c] - 1.0).abs() < 0.01,
                "{name}: {a} against Mitsuba's {b}"
            );
        }
    }
    let c = compare(&ours, &reference, 16);
    assert!(c.relative_mse < 5e-3, "relative MSE {}", c.relative_mse);
}
