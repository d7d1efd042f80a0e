//! The principled BSDF against Mitsuba 3.9.1 in the feature scene
//! `../shared/scenes/mitsuba/features/principled.xml` (issue #17): a dielectric with
//! clearcoat, an anisotropic metal, a rough transmitting sphere with sheen.

mod common;

use snell::film::{read_exr, Image};
use snell::formats::load_scene;

#[test]
fn principled_feature_scene_agrees_with_mitsuba() {
    common::check_feature_scene("principled");
}

/// The mean of the pixels in [x0, x1) x [y0, y1).
fn mean(image: &Image, (x0, x1): (u32, u32), (y0, y1): (u32, u32)) -> glam::DVec3 {
    let mut sum = glam::DVec3::ZERO;
    for y in y0..y1 {
        for x in x0..x1 {
            sum += image.get(x, y).as_dvec3();
        }
    }
    sum / ((x1 - x0) * (y1 - y0)) as f64
}

/// The two isotropic spheres (the clearcoated dielectric on the left, the transmitting one on
/// the right), region by region, against Mitsuba's 4096 spp reference: Snell at 128 spp within
/// 3% (its own noise there is below 1%).
#[test]
fn principled_isotropic_spheres_agree_with_mitsuba() {
    let dir =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/scenes/mitsuba/features");
    let mut s = load_scene(&dir.join("principled.xml")).unwrap();
    s.settings.image.spp = 128;
    let ours = snell::render::render(&s.scene, &s.settings, &|| {}).image;
    let reference = read_exr(&dir.join("refs/principled.exr")).unwrap();
    for (name, xs, ys) in REGIONS.iter().copied().chain([METAL]) {
        let (a, b) = (mean(&ours, xs, ys), mean(&reference, xs, ys));
        eprintln!("{name}: {a} against Mitsuba's {b} ({})", a / b);
    }
    for (name, xs, ys) in REGIONS {
        let (a, b) = (mean(&ours, xs, ys), mean(&reference, xs, ys));
        for c in 0..3 {
            assert!(
                (a[c] / b[c] - 1.0).abs() < 0.03,
                "{name}: {a} against Mitsuba's {b}"
            );
        }
    }
}

/// A named region of the image: [x0, x1) x [y0, y1).
type Region = (&'static str, (u32, u32), (u32, u32));

/// The spheres' pixels in the 160 x 120 image (each sphere's inner square).
const REGIONS: [Region; 2] = [
    ("left, clearcoated dielectric", (10, 32), (52, 74)),
    ("right, transmitting", (128, 150), (52, 74)),
];

/// The anisotropic metal in the middle, for the figures (its tangents are the lead's).
const METAL: Region = ("middle, anisotropic metal", (69, 91), (52, 74));
