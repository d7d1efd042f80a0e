//! Rough and thin glass against Mitsuba 3.9.1 (issue #17): `tests/refs/roughdielectric.xml`,
//! a GGX 0.1 roughdielectric of bk7 in air, a Beckmann 0.35 one of index 1.33 and a
//! thindielectric, on a diffuse floor under a constant environment, rendered by Snell and
//! compared with Mitsuba's own image of it (`tests/refs/render_reference.py`, 16384 spp),
//! sphere by sphere.

mod common;

use common::region_mean;
use snell::film::{compare, read_exr};
use snell::formats::load_scene;
use std::path::Path;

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
        let (a, b) = (region_mean(&ours, xs, ys), region_mean(&reference, xs, ys));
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

fn rough_glass_feature_scene() {
    common::check_feature_scene("rough_glass");
}

const SENSOR: &str = r#"<sensor type="perspective"><transform name="to_world"><lookat origin="0, 0, 5" target="0, 0, 0" up="0, 1, 0"/></transform></sensor>"#;

/// A Mitsuba scene with one sphere of the BSDF `bsdf`, loaded.
fn load_xml(name: &str, bsdf: &str) -> Result<snell::formats::LoadedScene, String> {
    let d = std::env::temp_dir().join(format!("snell-glass-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    let path = d.join("s.xml");
    let text = format!(
        "<scene version=\"3.0.0\">\n<shape type=\"sphere\">\n    {bsdf}\n</shape>\n{SENSOR}\n</scene>\n"
    );
    std::fs::write(&path, text).unwrap();
    load_scene(&path).map_err(|e| e.to_string().replace(&format!("{}/", d.display()), ""))
}

/// Bad values are errors at their place in the file, in both formats; alpha 0 is allowed
/// (Mitsuba keeps it at 1e-4).
#[test]
fn rough_glass_parameters_are_checked() {
    let e = load_xml(
        "negative",
        r#"<bsdf type="roughdielectric"><float name="alpha" value="-0.1"/></bsdf>"#,
    )
    .unwrap_err();
    assert!(
        e.starts_with("s.xml:3:") && e.contains("alpha must not be negative, not -0.1"),
        "{e}"
    );
    let e = load_xml(
        "distribution",
        r#"<bsdf type="roughdielectric"><string name="distribution" value="phong"/></bsdf>"#,
    )
    .unwrap_err();
    assert!(
        e.contains("unknown distribution `phong` (supported: beckmann, ggx)"),
        "{e}"
    );
    let e = load_xml(
        "ior",
        r#"<bsdf type="thindielectric"><string name="int_ior" value="glass?"/></bsdf>"#,
    )
    .unwrap_err();
    assert!(
        e.starts_with("s.xml:3:") && e.contains("`int_ior` must be"),
        "{e}"
    );
    let e = load_xml(
        "same",
        r#"<bsdf type="roughdielectric"><float name="int_ior" value="1.2"/><float name="ext_ior" value="1.2"/></bsdf>"#,
    )
    .unwrap_err();
    assert!(e.contains("must differ"), "{e}");
    let s = load_xml(
        "zero",
        r#"<bsdf type="roughdielectric"><float name="alpha" value="0"/><string name="distribution" value="ggx"/></bsdf>"#,
    )
    .unwrap();
    let m = s.scene.shapes.analytic[0].material as usize;
    let snell::materials::Bsdf::RoughDielectric(g) = s.scene.materials[m].bsdf else {
        panic!("not a rough dielectric")
    };
    assert_eq!(g.distribution.alpha_u, 1e-4);
    assert!((g.eta - 1.5046 / 1.000277).abs() < 1e-6);
    assert!(s.scene.materials[m].two_sided);
    let toml = "[camera]\neye = [0, 0, 5]\nlook_at = [0, 0, 0]\nfov = 40\n[materials.m]\ntype = \"roughdielectric\"\nalpha = -1\n[[shapes]]\ntype = \"sphere\"\nmaterial = \"m\"\n";
    let e = snell::formats::parse_scene(Path::new("s.toml"), toml)
        .unwrap_err()
        .to_string();
    assert!(
        e.starts_with("s.toml:7:") && e.contains("alpha must not be negative, not -1"),
        "{e}"
    );
}
