//! Issue #17, the `mesh_attribute` texture: a PLY mesh's vertex and face colours as BSDF
//! parameters, with the values Mitsuba 3.9.1 gives at the same points
//! (`tests/refs/mesh_attribute_values.py` printed them), in both scene formats; and its errors.

use snell::formats::load_scene;
use snell::Vec3;
use std::path::{Path, PathBuf};

/// One value of Mitsuba's: (file, attribute, scale, x, y, r, g, b) at the point (x, y, 0) of
/// the mesh, hit from above.
type Value = (&'static str, &'static str, f32, f32, f32, f32, f32, f32);

const MITSUBA: &[Value] = &[
    (
        "colored_quad.ply",
        "vertex_color",
        1.0,
        0.25,
        0.25,
        0.775,
        0.04999999,
        0.2,
    ),
    (
        "colored_quad.ply",
        "vertex_color",
        1.0,
        1.5,
        0.5,
        0.2500001,
        0.2499999,
        0.5,
    ),
    (
        "colored_quad.ply",
        "vertex_color",
        1.0,
        0.6,
        0.9,
        0.2200002,
        0.2399999,
        0.6599999,
    ),
    (
        "colored_quad.ply",
        "vertex_color",
        1.0,
        1.9,
        0.1,
        0.05000007,
        0.85,
        0.0999999,
    ),
    (
        "colored_quad.ply",
        "vertex_color",
        1.0,
        2.6,
        0.3,
        0.3,
        0.4000001,
        0.5999999,
    ),
    (
        "colored_quad.ply",
        "vertex_color",
        1.0,
        2.1,
        0.45,
        0.04999995,
        0.5000001,
        0.4999999,
    ),
    (
        "colored_quad.ply",
        "vertex_color",
        0.5,
        0.25,
        0.25,
        0.3875,
        0.025,
        0.09999999,
    ),
    (
        "colored_quad.ply",
        "vertex_color",
        0.5,
        1.5,
        0.5,
        0.125,
        0.125,
        0.25,
    ),
    (
        "colored_quad.ply",
        "vertex_color",
        0.5,
        0.6,
        0.9,
        0.1100001,
        0.12,
        0.33,
    ),
    (
        "colored_quad.ply",
        "vertex_color",
        0.5,
        1.9,
        0.1,
        0.02500004,
        0.425,
        0.04999995,
    ),
    (
        "colored_quad.ply",
        "vertex_color",
        0.5,
        2.6,
        0.3,
        0.15,
        0.2,
        0.3,
    ),
    (
        "colored_quad.ply",
        "vertex_color",
        0.5,
        2.1,
        0.45,
        0.02499998,
        0.2500001,
        0.25,
    ),
    (
        "colored_quad.ply",
        "face_color",
        1.0,
        0.25,
        0.25,
        0.1,
        0.8,
        0.2,
    ),
    (
        "colored_quad.ply",
        "face_color",
        1.0,
        1.5,
        0.5,
        0.9,
        0.1,
        0.3,
    ),
    (
        "colored_quad.ply",
        "face_color",
        1.0,
        0.6,
        0.9,
        0.1,
        0.8,
        0.2,
    ),
    (
        "colored_quad.ply",
        "face_color",
        1.0,
        1.9,
        0.1,
        0.9,
        0.1,
        0.3,
    ),
    (
        "colored_quad.ply",
        "face_color",
        1.0,
        2.6,
        0.3,
        0.25,
        0.5,
        0.75,
    ),
    (
        "colored_quad.ply",
        "face_color",
        1.0,
        2.1,
        0.45,
        0.25,
        0.5,
        0.75,
    ),
    (
        "colored_quad.ply",
        "face_color",
        0.5,
        0.25,
        0.25,
        0.05,
        0.4,
        0.1,
    ),
    (
        "colored_quad.ply",
        "face_color",
        0.5,
        1.5,
        0.5,
        0.45,
        0.05,
        0.15,
    ),
    (
        "colored_quad.ply",
        "face_color",
        0.5,
        0.6,
        0.9,
        0.05,
        0.4,
        0.1,
    ),
    (
        "colored_quad.ply",
        "face_color",
        0.5,
        1.9,
        0.1,
        0.45,
        0.05,
        0.15,
    ),
    (
        "colored_quad.ply",
        "face_color",
        0.5,
        2.6,
        0.3,
        0.125,
        0.25,
        0.375,
    ),
    (
        "colored_quad.ply",
        "face_color",
        0.5,
        2.1,
        0.45,
        0.125,
        0.25,
        0.375,
    ),
    (
        "colored_uchar.ply",
        "vertex_color",
        1.0,
        0.2,
        0.3,
        127.5,
        51.0,
        38.4,
    ),
    (
        "colored_uchar.ply",
        "vertex_color",
        1.0,
        0.05,
        0.9,
        12.75002,
        12.75,
        115.2,
    ),
    (
        "colored_uchar.ply",
        "vertex_color",
        0.5,
        0.2,
        0.3,
        63.75,
        25.5,
        19.2,
    ),
    (
        "colored_uchar.ply",
        "vertex_color",
        0.5,
        0.05,
        0.9,
        6.375009,
        6.375,
        57.59999,
    ),
];

fn meshes() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/meshes")
}

/// A fresh folder for scene files of test `name`.
fn folder(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("snell-mesh-attr-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// The diffuse reflectance the renderer's material gives at the point (x, y) of the scene's
/// mesh, hit straight down.
fn reflectance_at(s: &snell::formats::LoadedScene, x: f32, y: f32) -> Vec3 {
    let ray = snell::geometry::Ray::new(Vec3::new(x, y, 1.0), -Vec3::Z);
    let hit = s.scene.intersect(&ray).expect("the ray hits the mesh");
    let m = &s.scene.materials[hit.material as usize];
    let (bsdf, _, _) = m.at(&hit, &s.scene.shapes, true, Vec3::Z);
    bsdf.diffuse_reflectance()
}

fn mitsuba_scene(file: &str, attribute: &str, scale: f32) -> String {
    format!(
        r#"<scene version="3.0.0">
<sensor type="perspective"/>
<shape type="ply">
    <string name="filename" value="{}"/>
    <bsdf type="diffuse">
        <texture type="mesh_attribute" name="reflectance">
            <string name="name" value="{attribute}"/>
            <float name="scale" value="{scale}"/>
        </texture>
    </bsdf>
</shape>
</scene>
"#,
        meshes().join(file).display()
    )
}

#[test]
fn mesh_colours_are_mitsubas() {
    let d = folder("mitsuba");
    for &(file, attribute, scale, x, y, r, g, b) in MITSUBA {
        let path = d.join("s.xml");
        std::fs::write(&path, mitsuba_scene(file, attribute, scale)).unwrap();
        let s = load_scene(&path).unwrap();
        let got = reflectance_at(&s, x, y);
        let want = Vec3::new(r, g, b);
        assert!(
            (got - want).abs().max_element() <= 2e-6 * want.abs().max_element().max(1.0),
            "{file} {attribute} x {scale} at ({x}, {y}): {got}, Mitsuba {want}"
        );
        // integer colours are kept as they are, as Mitsuba does, and the loader says so
        let warns = s.warnings.iter().any(|w| w.contains("integer type"));
        assert_eq!(warns, file.contains("uchar"), "{:?}", s.warnings);
    }
    std::fs::remove_dir_all(&d).ok();
}

/// The same texture in Snell's TOML format.
#[test]
fn toml_scenes_take_mesh_colours() {
    let d = folder("toml");
    let path = d.join("s.toml");
    std::fs::write(
        &path,
        format!(
            r#"[camera]
eye = [1, 0.5, 3]
look_at = [1, 0.5, 0]
fov = 40

[materials.painted]
type = "diffuse"
reflectance = {{ texture = "mesh_attribute", name = "face_color", scale = 0.5 }}

[[shapes]]
type = "ply"
file = "{}"
material = "painted"
"#,
            meshes().join("colored_quad.ply").display()
        ),
    )
    .unwrap();
    let s = load_scene(&path).unwrap();
    for &(file, attribute, scale, x, y, r, g, b) in MITSUBA {
        if file == "colored_quad.ply" && attribute == "face_color" && scale == 0.5 {
            assert_eq!(reflectance_at(&s, x, y), Vec3::new(r, g, b));
        }
    }
    std::fs::remove_dir_all(&d).ok();
}

/// A mesh without the attribute, a shape that is not a mesh and an unknown attribute name are
/// errors at the texture (Mitsuba fails on the first two only when it renders).
#[test]
fn missing_attributes_are_located_errors() {
    let d = folder("errors");
    let sphere = r#"<scene version="3.0.0">
<sensor type="perspective"/>
<shape type="sphere">
    <bsdf type="diffuse">
        <texture type="mesh_attribute" name="reflectance">
            <string name="name" value="vertex_color"/>
        </texture>
    </bsdf>
</shape>
</scene>
"#;
    let cases = [
        (
            mitsuba_scene("colored_uchar.ply", "face_color", 1.0),
            6,
            "mesh_attribute `face_color`: a mesh of this material (1 triangles) has no such attribute",
        ),
        (sphere.to_string(), 5, "a shape of this material is not a mesh"),
        (
            mitsuba_scene("colored_quad.ply", "vertex_colour", 1.0),
            7,
            "unsupported mesh attribute `vertex_colour`: expected `vertex_color` or `face_color`",
        ),
    ];
    for (i, (xml, line, expected)) in cases.iter().enumerate() {
        let path = d.join(format!("s{i}.xml"));
        std::fs::write(&path, xml).unwrap();
        let Err(err) = load_scene(&path) else {
            panic!("case {i} loads")
        };
        let err = err.to_string();
        assert!(
            err.contains(&format!("{}:{line}:", path.display())),
            "{err}"
        );
        assert!(err.contains(expected), "{err}");
    }
    std::fs::remove_dir_all(&d).ok();
}
