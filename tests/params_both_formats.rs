//! One parameter layer (issue #16): a kind read from a TOML scene and from a Mitsuba XML scene
//! is the same kind with the same defaults, and the same bad value gets the same message in
//! both, at its own place in each file.

use snell::formats::{parse_scene, LoadedScene};
use snell::materials::Bsdf;
use snell::shapes::{Shape, Shapes};
use std::path::{Path, PathBuf};

fn dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("snell-params-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

const CAMERA: &str = "[camera]\neye = [0, 0, 5]\nlook_at = [0, 0, 0]\nfov = 40\n";
const SENSOR: &str = r#"<sensor type="perspective">
        <transform name="to_world"><lookat origin="0, 0, 5" target="0, 0, 0" up="0, 1, 0"/></transform>
    </sensor>"#;

/// A TOML scene with one material `m` of `kind` and the lines `params`, on a sphere.
fn toml_material(kind: &str, params: &str) -> Result<LoadedScene, String> {
    let text = format!(
        "{CAMERA}[materials.m]\ntype = \"{kind}\"\n{params}\n[[shapes]]\ntype = \"sphere\"\nmaterial = \"m\"\n"
    );
    parse_scene(Path::new("s.toml"), &text).map_err(|e| e.to_string())
}

/// A Mitsuba scene with `xml` (shapes, emitters) after the sensor.
fn xml(name: &str, body: &str) -> Result<LoadedScene, String> {
    let d = dir(name);
    let path = d.join("s.xml");
    std::fs::write(
        &path,
        format!("<scene version=\"3.0.0\">\n    {SENSOR}\n{body}\n</scene>\n"),
    )
    .unwrap();
    snell::formats::load_scene(&path).map_err(|e| e.to_string())
}

/// A Mitsuba scene whose sphere has the BSDF `bsdf`.
fn xml_material(name: &str, bsdf: &str) -> Result<LoadedScene, String> {
    xml(name, &format!("<shape type=\"sphere\">{bsdf}</shape>"))
}

/// The BSDF of the first analytic shape.
fn bsdf_of(s: &LoadedScene) -> Bsdf {
    let m = s.scene.shapes.analytic[0].material;
    s.scene.materials[m as usize].bsdf
}

/// The message after the location ("file:line:col: ").
fn message(err: &str) -> &str {
    let first = err.lines().next().unwrap();
    &first[first.find(": ").unwrap() + 2..]
}

#[test]
fn the_same_material_from_both_formats() {
    let cases = [
        (
            ("diffuse", "reflectance = [0.2, 0.4, 0.6]"),
            r#"<bsdf type="diffuse"><rgb name="reflectance" value="0.2, 0.4, 0.6"/></bsdf>"#,
        ),
        // the defaults: reflectance 0.5
        (("diffuse", ""), r#"<bsdf type="diffuse"/>"#),
        (
            (
                "phong",
                "diffuse = [0.3, 0.3, 0.3]\nspecular = [0.4, 0.4, 0.4]\nexponent = 12",
            ),
            r#"<bsdf type="phong"><rgb name="diffuse_reflectance" value="0.3"/><rgb name="specular_reflectance" value="0.4"/><float name="exponent" value="12"/></bsdf>"#,
        ),
        (("phong", ""), r#"<bsdf type="phong"/>"#),
        (
            ("conductor", "eta = [0.2, 0.9, 1.1]\nk = [3.9, 2.4, 2.2]"),
            r#"<bsdf type="conductor"><rgb name="eta" value="0.2, 0.9, 1.1"/><rgb name="k" value="3.9, 2.4, 2.2"/></bsdf>"#,
        ),
        (("conductor", ""), r#"<bsdf type="conductor"/>"#),
        (
            ("mirror", "reflectance = [0.9, 0.9, 0.9]"),
            r#"<bsdf type="mirror"><rgb name="reflectance" value="0.9"/></bsdf>"#,
        ),
        (
            ("dielectric", "int_ior = \"water\"\ntint = [0.9, 1.0, 1.0]"),
            r#"<bsdf type="dielectric"><string name="int_ior" value="water"/><rgb name="specular_transmittance" value="0.9, 1, 1"/></bsdf>"#,
        ),
        (("dielectric", ""), r#"<bsdf type="dielectric"/>"#),
        (
            ("glass", "ior = 1.33"),
            r#"<bsdf type="glass"><float name="ior" value="1.33"/></bsdf>"#,
        ),
        (
            (
                "roughconductor",
                "distribution = \"ggx\"\nalpha_u = 0.1\nalpha_v = 0.3\neta = [0.2, 0.9, 1.1]\nk = [3.9, 2.4, 2.2]",
            ),
            r#"<bsdf type="roughconductor"><string name="distribution" value="ggx"/><float name="alpha_u" value="0.1"/><float name="alpha_v" value="0.3"/><rgb name="eta" value="0.2, 0.9, 1.1"/><rgb name="k" value="3.9, 2.4, 2.2"/></bsdf>"#,
        ),
        (("roughconductor", ""), r#"<bsdf type="roughconductor"/>"#),
        // Mitsuba's named metals, in both
        (
            ("conductor", "material = \"Cu\""),
            r#"<bsdf type="conductor"><string name="material" value="Cu"/></bsdf>"#,
        ),
        (
            ("roughconductor", "material = \"Au\"\nalpha = 0.05"),
            r#"<bsdf type="roughconductor"><string name="material" value="Au"/><float name="alpha" value="0.05"/></bsdf>"#,
        ),
    ];
    for (i, ((kind, toml), xml_bsdf)) in cases.iter().enumerate() {
        let from_toml = bsdf_of(&toml_material(kind, toml).unwrap_or_else(|e| panic!("{e}")));
        let from_xml =
            bsdf_of(&xml_material(&format!("m{i}"), xml_bsdf).unwrap_or_else(|e| panic!("{e}")));
        assert_eq!(from_toml, from_xml, "{kind} {toml}");
    }
    // the defaults are the kinds' own: Mitsuba's where Mitsuba has the kind
    let Bsdf::Diffuse(d) = bsdf_of(&toml_material("diffuse", "").unwrap()) else {
        panic!("not diffuse")
    };
    assert_eq!(d.reflectance, snell::Vec3::splat(0.5));
    let Bsdf::Dielectric(g) = bsdf_of(&toml_material("dielectric", "").unwrap()) else {
        panic!("not a dielectric")
    };
    assert_eq!(g.ior, 1.5046 / 1.000277);
    assert!(matches!(
        bsdf_of(&toml_material("conductor", "").unwrap()),
        Bsdf::Mirror(_)
    ));
}

/// The same bad value, the same message (after the location, which is each file's own).
#[test]
fn the_same_errors_from_both_formats() {
    let cases = [
        (
            ("diffuse", "reflectance = [0.5, 1.5, 0.5]"),
            r#"<bsdf type="diffuse"><rgb name="reflectance" value="0.5, 1.5, 0.5"/></bsdf>"#,
            "reflectance must have each channel within [0, 1], not [0.5, 1.5, 0.5]",
        ),
        (
            ("phong", "exponent = -2"),
            r#"<bsdf type="phong"><float name="exponent" value="-2"/></bsdf>"#,
            "exponent must not be negative, not -2",
        ),
        (
            ("dielectric", "int_ior = \"unobtainium\""),
            r#"<bsdf type="dielectric"><string name="int_ior" value="unobtainium"/></bsdf>"#,
            "`int_ior` must be a positive number or one of: vacuum,",
        ),
        (
            ("conductor", "eta = [1, 1, 1]"),
            r#"<bsdf type="conductor"><rgb name="eta" value="1"/></bsdf>"#,
            "a conductor needs both `eta` and `k`, or neither",
        ),
        (
            ("diffuse", "roughness = 0.5"),
            r#"<bsdf type="diffuse"><float name="roughness" value="0.5"/></bsdf>"#,
            "unsupported parameter `roughness` of the material ",
        ),
        (("velvet", ""), r#"<bsdf type="velvet"/>"#, "unknown "),
    ];
    for (i, ((kind, toml), xml_bsdf, expected)) in cases.iter().enumerate() {
        let t = toml_material(kind, toml).unwrap_err();
        let x = xml_material(&format!("e{i}"), xml_bsdf).unwrap_err();
        assert!(
            t.starts_with("s.toml:6:") || t.starts_with("s.toml:7:"),
            "{t}"
        );
        assert!(x.contains("s.xml:5:"), "{x}");
        let (mt, mx) = (message(&t), message(&x));
        if expected.starts_with("unsupported") || expected.starts_with("unknown") {
            // the family and the word for a kind are each format's: "material type" in
            // TOML, "bsdf plugin" in XML; the rest is the same
            let tail = |m: &str| m[m.find('`').unwrap()..].to_owned();
            assert!(
                mt.starts_with(expected.trim_end_matches("of the material ")),
                "{mt}"
            );
            // (Mitsuba's `twosided` wrapper is the XML reader's own: its list has it too)
            let (tt, tx) = (tail(mt), tail(mx));
            let (tt, tx) = (tt.split(" of the").next(), tx.split(" of the").next());
            assert!(
                tx.unwrap().starts_with(tt.unwrap().trim_end_matches(')')),
                "{mt} | {mx}"
            );
        } else {
            assert!(mt.starts_with(expected), "{mt}");
            assert_eq!(mt, mx);
        }
    }
}

#[test]
fn the_same_shapes_from_both_formats() {
    let toml = |shape: &str| -> Shapes {
        let text = format!("{CAMERA}[[shapes]]\n{shape}\n");
        parse_scene(Path::new("s.toml"), &text)
            .unwrap_or_else(|e| panic!("{e}"))
            .scene
            .shapes
    };
    let xml_shapes = |name: &str, shape: &str| xml(name, shape).unwrap().scene.shapes;
    // a sphere, its defaults (the unit sphere), and one placed by a transform
    assert_eq!(
        toml("type = \"sphere\"\ncenter = [1, 2, 3]\nradius = 0.5"),
        xml_shapes(
            "sphere",
            r#"<shape type="sphere"><point name="center" value="1, 2, 3"/><float name="radius" value="0.5"/></shape>"#
        )
    );
    let unit = toml("type = \"sphere\"");
    assert_eq!(
        unit.analytic[0].shape,
        Shape::Sphere(snell::shapes::Sphere::new(snell::Vec3::ZERO, 1.0))
    );
    assert_eq!(
        toml("type = \"sphere\"\ntransform = [{ scale = [2, 2, 2] }, { translate = [0, 1, 0] }]").analytic,
        xml_shapes(
            "moved",
            r#"<shape type="sphere"><transform name="to_world"><scale value="2"/><translate y="1"/></transform></shape>"#
        )
        .analytic
    );
    // Mitsuba's rectangle and cube are in TOML too, and Snell's quad in XML
    for kind in ["rectangle", "cube", "disk"] {
        assert_eq!(
            toml(&format!("type = \"{kind}\"")),
            xml_shapes(kind, &format!("<shape type=\"{kind}\"/>")),
            "{kind}"
        );
    }
    assert_eq!(
        toml("type = \"quad\"\ncorner = [0, 0, 0]\nedge1 = [1, 0, 0]\nedge2 = [0, 1, 0]"),
        xml_shapes(
            "quad",
            r#"<shape type="quad"><point name="corner" value="0"/><vector name="edge1" x="1"/><vector name="edge2" y="1"/></shape>"#
        )
    );
    // the same error for the same bad radius
    let t = parse_scene(
        Path::new("s.toml"),
        &format!("{CAMERA}[[shapes]]\ntype = \"sphere\"\nradius = -1\n"),
    )
    .unwrap_err()
    .to_string();
    let x = xml(
        "bad-radius",
        r#"<shape type="sphere"><float name="radius" value="-1"/></shape>"#,
    )
    .unwrap_err();
    assert_eq!(message(&t), "radius must be greater than 0, not -1");
    assert_eq!(message(&t), message(&x));
}
