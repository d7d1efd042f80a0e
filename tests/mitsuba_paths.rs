//! Issue #17: where a Mitsuba scene's files are looked for, as Mitsuba 3.9.1 looks for them:
//! `<path value="..."/>` folders (the last written first), then the main scene's folder, then
//! the current directory; an `<include>` first in the including file's folder. A file found
//! nowhere is an error at its name that says where it was looked for. And the `moment`
//! integrator, which renders its nested one.

use snell::formats::{load_scene_with, LoadedScene, MitsubaOptions};
use std::path::{Path, PathBuf};

const SENSOR: &str = r#"<sensor type="perspective">
        <transform name="to_world"><lookat origin="0, 0, 5" target="0, 0, 0" up="0, 1, 0"/></transform>
        <sampler type="independent"><integer name="sample_count" value="4"/></sampler>
        <film type="hdrfilm"><integer name="width" value="16"/><integer name="height" value="12"/></film>
    </sensor>"#;

/// A fresh folder with `files` (name, text) written in it (subfolders made).
fn folder(name: &str, files: &[(&str, String)]) -> PathBuf {
    let d = std::env::temp_dir().join(format!("snell-paths-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    for (file, text) in files {
        let path = d.join(file);
        std::fs::create_dir_all(path.parent().unwrap()).unwrap();
        std::fs::write(path, text.replace("SENSOR", SENSOR)).unwrap();
    }
    d
}

/// An OBJ of `n` separate triangles: which file was read shows in the triangle count.
fn obj(n: usize) -> String {
    let mut s = String::new();
    for i in 0..n {
        s += &format!("v {i} 0 0\nv {i} 1 0\nv {i} 0 1\n");
    }
    for i in 0..n {
        s += &format!("f {} {} {}\n", 3 * i + 1, 3 * i + 2, 3 * i + 3);
    }
    s
}

fn load(path: &Path) -> Result<LoadedScene, String> {
    load_scene_with(path, &MitsubaOptions::default()).map_err(|e| e.to_string())
}

/// The triangle count of each mesh of the scene, in order.
fn triangles(scene: &LoadedScene) -> Vec<usize> {
    scene.scene.shapes.meshes.iter().map(|m| m.len()).collect()
}

#[test]
fn includes_and_meshes_found_through_path() {
    let shape = |file: &str| {
        format!(r#"<shape type="obj"><string name="filename" value="{file}"/></shape>"#)
    };
    let main = format!(
        r#"<scene version="3.0.0">
    SENSOR
    <path value="p1"/>
    <include filename="parts/inc.xml"/>
    <include filename="only_in_p1.xml"/>
    {}
    {}
    <path value="p2"/>
</scene>"#,
        shape("m.obj"),
        shape("only_in_p1.obj")
    );
    let d = folder(
        "found",
        &[
            ("s.xml", main),
            // includes of an included file: its own folder first
            (
                "parts/inc.xml",
                r#"<scene version="3.0.0"><include filename="inc2.xml"/></scene>"#.into(),
            ),
            (
                "parts/inc2.xml",
                format!(r#"<scene version="3.0.0">{}</scene>"#, shape("m.obj")),
            ),
            (
                "inc2.xml",
                r#"<scene version="3.0.0"><shape type="sphere"/></scene>"#.into(),
            ),
            (
                "p1/only_in_p1.xml",
                format!(
                    r#"<scene version="3.0.0">{}</scene>"#,
                    shape("only_in_p1.obj")
                ),
            ),
            // m.obj: in the main folder (1), p1 (2), p2 (3) and parts (4)
            ("m.obj", obj(1)),
            ("p1/m.obj", obj(2)),
            ("p2/m.obj", obj(3)),
            ("parts/m.obj", obj(4)),
            ("p1/only_in_p1.obj", obj(5)),
        ],
    );
    let scene = load(&d.join("s.xml")).unwrap();
    // every `m.obj` is p2's, the last <path> (even one written after the shape), also for
    // the shape of parts/inc2.xml (Mitsuba does not look in an included file's folder for
    // the files it names); parts/inc2.xml, not inc2.xml, was included (no sphere)
    assert_eq!(triangles(&scene), vec![3, 5, 3, 5]);
    assert!(scene.scene.shapes.analytic.is_empty());
    // without the <path> folders' copies: the main folder's, before the include's folder
    std::fs::remove_file(d.join("p2/m.obj")).unwrap();
    std::fs::remove_file(d.join("p1/m.obj")).unwrap();
    assert_eq!(
        triangles(&load(&d.join("s.xml")).unwrap()),
        vec![1, 5, 1, 5]
    );
}

#[test]
fn missing_files_say_where_they_were_looked_for() {
    let main = r#"<scene version="3.0.0">
    SENSOR
    <path value="p1"/>
    <shape type="obj"><string name="filename" value="nope.obj"/></shape>
</scene>"#;
    let d = folder("missing", &[("s.xml", main.into()), ("p1/x.obj", obj(1))]);
    let e = load(&d.join("s.xml")).unwrap_err();
    let cwd = std::env::current_dir().unwrap();
    let first = e.lines().next().unwrap();
    assert_eq!(
        first,
        format!(
            "{}:8:54: cannot find `nope.obj` (looked for {}, {}, {})",
            d.join("s.xml").display(),
            d.join("p1/nope.obj").display(),
            d.join("nope.obj").display(),
            cwd.join("nope.obj").display()
        )
    );
    // a missing include, and a <path> that is not a folder or not at the top
    let d = folder(
        "missing-include",
        &[(
            "s.xml",
            r#"<scene version="3.0.0"><include filename="parts/none.xml"/></scene>"#.into(),
        )],
    );
    let e = load(&d.join("s.xml")).unwrap_err();
    assert!(
        e.contains("s.xml:1:43: cannot find `parts/none.xml` (looked for "),
        "{e}"
    );
    let d = folder(
        "bad-path",
        &[(
            "s.xml",
            r#"<scene version="3.0.0"><path value="nowhere"/></scene>"#.into(),
        )],
    );
    let e = load(&d.join("s.xml")).unwrap_err();
    assert!(
        e.contains("s.xml:1:37: <path>: the folder `nowhere` does not exist"),
        "{e}"
    );
    let d = folder(
        "nested-path",
        &[(
            "s.xml",
            r#"<scene version="3.0.0"><shape type="sphere"><path value="."/></shape></scene>"#
                .into(),
        )],
    );
    let e = load(&d.join("s.xml")).unwrap_err();
    assert!(e.contains("<path> can only be a child of <scene>"), "{e}");
}

#[test]
fn moment_renders_its_nested_integrator() {
    let scene = |integrator: &str| {
        format!(
            r#"<scene version="3.0.0">
    {integrator}
    SENSOR
    <shape type="sphere"><bsdf type="diffuse"/></shape>
    <emitter type="constant"/>
</scene>"#
        )
    };
    let path = r#"<integrator type="path"><integer name="max_depth" value="3"/></integrator>"#;
    let d = folder(
        "moment",
        &[
            ("plain.xml", scene(path)),
            (
                "moment.xml",
                scene(&format!(r#"<integrator type="moment">{path}</integrator>"#)),
            ),
        ],
    );
    let plain = load(&d.join("plain.xml")).unwrap();
    let moment = load(&d.join("moment.xml")).unwrap();
    assert_eq!(plain.settings.integrator, moment.settings.integrator);
    assert!(plain.warnings.is_empty());
    assert_eq!(moment.warnings.len(), 1);
    assert!(
        moment.warnings[0].contains("second moment"),
        "{:?}",
        moment.warnings
    );
    let render = |s: &LoadedScene| snell::render::render(&s.scene, &s.settings, &|| {}).image;
    let (a, b) = (render(&plain), render(&moment));
    assert_eq!(a.pixels, b.pixels, "the same image, sample for sample");
    let d = folder(
        "moment-empty",
        &[("s.xml", scene(r#"<integrator type="moment"/>"#))],
    );
    let e = load(&d.join("s.xml")).unwrap_err();
    assert!(e.contains("moment needs a nested <integrator>"), "{e}");
}
