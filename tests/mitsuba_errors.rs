//! Mitsuba XML mechanics and malformed scenes (issue #4, items 1, 3 and 8): each bad file gives
//! its exact message with file, line and column.

use snell::formats::{load_scene_with, LoadedScene, MitsubaOptions};
use std::path::{Path, PathBuf};
use std::process::Command;

fn dir(name: &str) -> PathBuf {
    let d = dir_path(name);
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

const SENSOR: &str = r#"<sensor type="perspective">
        <float name="fov" value="40"/>
        <transform name="to_world"><lookat origin="0, 0, 5" target="0, 0, 0" up="0, 1, 0"/></transform>
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="6"/></film>
    </sensor>"#;

/// Writes `files` (name, text) into a fresh folder and loads the first.
fn load(
    name: &str,
    files: &[(&str, &str)],
    options: &MitsubaOptions,
) -> Result<(LoadedScene, Vec<String>), String> {
    let d = dir(name);
    for (file, text) in files {
        std::fs::write(d.join(file), text.replace("SENSOR", SENSOR)).unwrap();
    }
    load_scene_with(&d.join(files[0].0), options)
        .map(|l| {
            let w = l.warnings.clone();
            (l, w)
        })
        .map_err(|e| e.to_string())
}

/// The error's first line, with the temporary folder taken out of paths.
fn error(name: &str, files: &[(&str, &str)]) -> String {
    let e = load(name, files, &MitsubaOptions::default()).expect_err("an error");
    let folder = format!("{}/", dir_path(name).display());
    e.lines().next().unwrap().replace(&folder, "")
}

fn dir_path(name: &str) -> PathBuf {
    std::env::temp_dir().join(format!("snell-xml-{}-{name}", std::process::id()))
}

#[test]
fn unclosed_tag() {
    let xml = "<scene version=\"3.0.0\">\n    <shape type=\"sphere\">\n</scene>\n";
    assert_eq!(
        error("unclosed", &[("s.xml", xml)]),
        "s.xml:3:1: malformed XML: expected 'shape' tag, not 'scene' at 3:1"
    );
}

#[test]
fn bad_number() {
    let xml = "<scene version=\"3.0.0\">\n    SENSOR\n    <shape type=\"sphere\">\n        <float name=\"radius\" value=\"1.O\"/>\n    </shape>\n</scene>\n";
    assert_eq!(
        error("number", &[("s.xml", xml)]),
        "s.xml:8:37: `radius` must be a number, not `1.O`"
    );
}

#[test]
fn missing_mesh() {
    let xml = "<scene version=\"3.0.0\">\n    SENSOR\n    <shape type=\"obj\">\n        <string name=\"filename\" value=\"meshes/nope.obj\"/>\n    </shape>\n</scene>\n";
    // looked for in the scene's folder and then the current directory, as Mitsuba does
    let cwd = std::env::current_dir().unwrap();
    assert_eq!(
        error("mesh", &[("s.xml", xml)]),
        format!(
            "s.xml:8:40: cannot find `meshes/nope.obj` (looked for meshes/nope.obj, {}/meshes/nope.obj)",
            cwd.display()
        )
    );
}

#[test]
fn unknown_plugin() {
    let xml = "<scene version=\"3.0.0\">\n    SENSOR\n    <shape type=\"torus\"/>\n</scene>\n";
    assert_eq!(
        error("plugin", &[("s.xml", xml)]),
        "s.xml:7:18: unknown shape plugin `torus` (supported: sphere, plane, disk, rectangle, cube, triangle, quad, box, mesh, obj, ply, serialized, cylinder, shapegroup, instance)"
    );
}

/// Mitsuba's `ldsampler` loads as the Owen-scrambled Sobol sampler; an unknown sampler names
/// the ones there are.
#[test]
fn samplers() {
    let with = |sampler: &str| {
        format!(
            "<scene version=\"3.0.0\">\n    <sensor type=\"perspective\">\n        <sampler type=\"{sampler}\"><integer name=\"sample_count\" value=\"16\"/></sampler>\n    </sensor>\n</scene>\n"
        )
    };
    let (scene, _) = load(
        "ldsampler",
        &[("s.xml", &with("ldsampler"))],
        &MitsubaOptions::default(),
    )
    .unwrap();
    assert_eq!(
        scene.settings.image.sampler,
        snell::sampling::SamplerKind::Sobol
    );
    assert_eq!(scene.settings.image.spp, 16);
    assert_eq!(
        error("halton", &[("s.xml", &with("halton"))]),
        "s.xml:3:24: unknown sampler plugin `halton` (supported: independent, stratified, ldsampler)"
    );
}

#[test]
fn unknown_parameter_is_an_error_unless_lenient() {
    let xml = "<scene version=\"3.0.0\">\n    SENSOR\n    <shape type=\"sphere\">\n        <float name=\"radiu\" value=\"1\"/>\n    </shape>\n</scene>\n";
    assert_eq!(
        error("param", &[("s.xml", xml)]),
        "s.xml:8:9: unsupported parameter `radiu` of the shape plugin `sphere` (supported: <bsdf>, <emitter>, center, radius, to_world (or transform), flip_normals)"
    );
    let lenient = MitsubaOptions {
        lenient: true,
        ..Default::default()
    };
    let (scene, warnings) = load("param-lenient", &[("s.xml", xml)], &lenient).unwrap();
    assert_eq!(scene.scene.shapes.analytic.len(), 1);
    assert_eq!(warnings.len(), 1);
    assert!(
        warnings[0].contains("unsupported parameter `radiu`"),
        "{warnings:?}"
    );
}

#[test]
fn cyclic_include() {
    let a = "<scene version=\"3.0.0\">\n    <include filename=\"b.xml\"/>\n</scene>\n";
    let b = "<scene version=\"3.0.0\">\n    <include filename=\"a.xml\"/>\n</scene>\n";
    assert_eq!(
        error("cycle", &[("a.xml", a), ("b.xml", b)]),
        "b.xml:2:24: cyclic include: a.xml includes itself"
    );
}

#[test]
fn dangling_ref() {
    let xml = "<scene version=\"3.0.0\">\n    SENSOR\n    <shape type=\"sphere\">\n        <ref id=\"glass\"/>\n    </shape>\n</scene>\n";
    assert_eq!(
        error("ref", &[("s.xml", xml)]),
        "s.xml:8:18: <ref id=\"glass\"> refers to no element with that id"
    );
}

#[test]
fn missing_version_and_unknown_default() {
    assert_eq!(
        error("version", &[("s.xml", "<scene>\n</scene>\n")]),
        "s.xml:1:1: <scene> needs a version attribute, e.g. version=\"3.0.0\""
    );
    let xml = "<scene version=\"3.0.0\">\n    <integer name=\"x\" value=\"$spp\"/>\n</scene>\n";
    assert_eq!(
        error("default", &[("s.xml", xml)]),
        "s.xml:2:30: `$spp` has no value: add <default name=\"spp\" value=\"...\"/> or -D spp=..."
    );
}

/// Defaults, `-D`, includes, named references, camelCase names, spectra.
#[test]
fn xml_mechanics() {
    let main = r#"<scene version="0.6.0">
    <default name="spp" value="16"/>
    <default name="r" value="0.25"/>
    <include filename="parts/materials.xml"/>
    <sensor type="perspective">
        <float name="fov" value="40"/>
        <transform name="toWorld"><lookat origin="0, 0, 5" target="0, 0, 0"/></transform>
        <sampler type="independent"><integer name="sampleCount" value="$spp"/></sampler>
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="6"/></film>
    </sensor>
    <shape type="sphere">
        <float name="radius" value="$r"/>
        <transform name="toWorld"><scale value="2"/><translate x="1"/></transform>
        <ref id="glass"/>
    </shape>
    <shape type="rectangle">
        <bsdf type="diffuse"><spectrum name="reflectance" value="300:0.5, 900:0.5"/></bsdf>
    </shape>
</scene>
"#;
    let materials = r#"<scene version="0.6.0">
    <bsdf type="dielectric" id="glass">
        <float name="intIOR" value="1.5"/>
        <string name="extIOR" value="water"/>
    </bsdf>
</scene>
"#;
    let d = dir("mechanics");
    std::fs::create_dir_all(d.join("parts")).unwrap();
    std::fs::write(d.join("s.xml"), main).unwrap();
    std::fs::write(d.join("parts/materials.xml"), materials).unwrap();
    let scene = load_scene_with(&d.join("s.xml"), &MitsubaOptions::default()).unwrap();
    assert!(scene.warnings.is_empty());
    assert_eq!(scene.settings.image.spp, 16);
    let sphere = scene.scene.shapes.analytic[0];
    let snell::shapes::Shape::Sphere(shape) = sphere.shape else {
        panic!("not a sphere: {sphere:?}");
    };
    // scale 2 then translate 1: radius 0.5 at x = 1
    assert_eq!(shape.radius, 0.5);
    assert_eq!(shape.center, snell::Vec3::new(1.0, 0.0, 0.0));
    let glass = scene.scene.materials[sphere.material as usize]
        .bsdf
        .transmission()
        .unwrap();
    assert!((glass.ior - 1.5 / 1.333).abs() < 1e-6);
    let grey = scene.scene.materials[scene.scene.shapes.meshes[0].material as usize]
        .bsdf
        .diffuse_reflectance();
    assert!(
        (grey - snell::Vec3::splat(0.5)).abs().max_element() < 1e-4,
        "{grey:?}"
    );
    // -D wins over the file's default
    let options = MitsubaOptions {
        defines: vec![("spp".into(), "3".into())],
        lenient: false,
    };
    let scene = load_scene_with(&d.join("s.xml"), &options).unwrap();
    assert_eq!(scene.settings.image.spp, 3);
}

#[test]
fn command_line_exit_status_and_no_output() {
    let d = dir("cli");
    let xml = "<scene version=\"3.0.0\">\n    SENSOR\n    <shape type=\"torus\"/>\n</scene>\n"
        .replace("SENSOR", SENSOR);
    std::fs::write(d.join("s.xml"), xml).unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_snell"))
        .args(["render", "--quiet"])
        .arg(d.join("s.xml"))
        .arg("-o")
        .arg(d.join("out.exr"))
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.contains("s.xml:7:18: unknown shape plugin `torus`"),
        "{stderr}"
    );
    assert!(
        stderr.contains("^^^^^"),
        "a caret under the value: {stderr}"
    );
    assert!(!Path::new(&d.join("out.exr")).exists());
}

/// Whole numbers are checked against their range before they are cut to 32 bits: a film 2^32
/// wide and a sample count of 2^32 are errors, not a film 0 wide and no samples.
#[test]
fn integers_beyond_32_bits() {
    let with = |film: &str, sampler: &str| {
        format!(
            "<scene version=\"3.0.0\">\n    <sensor type=\"perspective\">\n        <film type=\"hdrfilm\">{film}</film>\n        <sampler type=\"independent\">{sampler}</sampler>\n    </sensor>\n</scene>\n"
        )
    };
    assert_eq!(
        error(
            "wide",
            &[(
                "s.xml",
                &with(r#"<integer name="width" value="4294967296"/>"#, "")
            )]
        ),
        "s.xml:3:59: width must lie between 0 and 4294967295, not 4294967296"
    );
    assert_eq!(
        error(
            "spp",
            &[(
                "s.xml",
                &with("", r#"<integer name="sample_count" value="4294967296"/>"#)
            )]
        ),
        "s.xml:4:73: sample_count must lie between 1 and 4294967295, not 4294967296"
    );
    assert_eq!(
        error(
            "seed",
            &[("s.xml", &with("", r#"<integer name="seed" value="-1"/>"#))]
        ),
        "s.xml:4:65: seed must lie between 0 and 9223372036854775807, not -1"
    );
}

/// The rough kinds read their microfacet distribution as Mitsuba 3.9.1 does (one reader,
/// `Microfacet::from_params`): `alpha` or both `alpha_u` and `alpha_v`, each error where it
/// is written; roughplastic takes both only if equal.
#[test]
fn rough_kinds_read_their_distribution_as_mitsuba() {
    let scene = |bsdf: &str| {
        format!("<scene version=\"3.0.0\">\n<shape type=\"sphere\">\n{bsdf}\n</shape>\nSENSOR\n</scene>\n")
    };
    let cases = [
        (
            r#"<bsdf type="roughconductor"><float name="alpha_u" value="0.2"/></bsdf>"#,
            "s.xml:3:13: give both `alpha_u` and `alpha_v`, or `alpha`",
        ),
        (
            r#"<bsdf type="roughconductor"><float name="alpha" value="0.2"/><float name="alpha_u" value="0.2"/><float name="alpha_v" value="0.2"/></bsdf>"#,
            "s.xml:3:56: give either `alpha` or `alpha_u` and `alpha_v`",
        ),
        (
            r#"<bsdf type="roughconductor"><string name="distribution" value="phong"/></bsdf>"#,
            "s.xml:3:64: unknown distribution `phong` (supported: beckmann, ggx)",
        ),
        (
            r#"<bsdf type="roughplastic"><float name="alpha_u" value="0.2"/><float name="alpha_v" value="0.3"/></bsdf>"#,
            "s.xml:3:91: roughplastic does not support anisotropic roughness (as Mitsuba 3)",
        ),
        (
            r#"<bsdf type="roughplastic"><float name="alpha" value="-0.1"/></bsdf>"#,
            "s.xml:3:54: alpha must not be negative, not -0.1",
        ),
    ];
    for (i, (bsdf, expected)) in cases.iter().enumerate() {
        let name = format!("rough{i}");
        assert_eq!(
            error(&name, &[("s.xml", &scene(bsdf))]),
            *expected,
            "{bsdf}"
        );
    }
    // equal roughnesses, and roughness 0 (kept at Mitsuba's 1e-4), are fine
    for bsdf in [
        r#"<bsdf type="roughplastic"><float name="alpha_u" value="0.2"/><float name="alpha_v" value="0.2"/></bsdf>"#,
        r#"<bsdf type="roughconductor"><string name="distribution" value="GGX"/><float name="alpha" value="0"/></bsdf>"#,
    ] {
        if let Err(e) = load(
            "rough_ok",
            &[("s.xml", &scene(bsdf))],
            &MitsubaOptions::default(),
        ) {
            panic!("{bsdf}: {e}");
        }
    }
}
