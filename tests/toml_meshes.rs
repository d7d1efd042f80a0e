//! Mesh files in TOML scenes (issue #3, item 1): placement by a transform, flat or smooth
//! shading, and errors that name the place in the scene file.

use snell::formats::{load_scene_with, LoadedScene, MitsubaOptions};
use std::path::PathBuf;

fn dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("snell-meshes-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(d.join("m")).unwrap();
    d
}

const CAMERA: &str = "[camera]\neye = [0, 0, 5]\nlook_at = [0, 0, 0]\nfov = 40\n";

/// A unit square in z = 0 as an OBJ quad (fan-triangulated into two triangles) and a degenerate
/// triangle.
const OBJ: &str = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 2 2 2\nf 1 2 3 4\nf 5 5 5\n";

fn load(name: &str, shape: &str) -> Result<(LoadedScene, Vec<String>), String> {
    let d = dir(name);
    std::fs::write(d.join("m/square.obj"), OBJ).unwrap();
    std::fs::write(d.join("s.toml"), format!("{CAMERA}[[shapes]]\n{shape}")).unwrap();
    load_scene_with(&d.join("s.toml"), &MitsubaOptions::default())
        .map(|l| {
            let w = l.warnings.clone();
            (l, w)
        })
        .map_err(|e| e.to_string())
}

#[test]
fn placed_by_transform_in_order() {
    let (scene, warnings) = load(
        "transform",
        "type = \"mesh\"\nfile = \"m/square.obj\"\ntransform = [{ scale = [2, 2, 2] }, { rotate = [0, 0, 1, 90] }, { translate = [10, 0, 0] }]\n",
    )
    .unwrap();
    let m = &scene.scene.shapes.meshes[0];
    assert_eq!(
        m.len(),
        2,
        "the quad becomes two triangles, the degenerate one is skipped"
    );
    assert_eq!(warnings.len(), 1);
    assert!(
        warnings[0].contains("skipped 1 degenerate triangles"),
        "{warnings:?}"
    );
    // (1, 0, 0): scaled to (2, 0, 0), rotated to (0, 2, 0), moved to (10, 2, 0)
    let p = m.positions[1];
    assert!(
        (p - snell::Vec3::new(10.0, 2.0, 0.0)).length() < 1e-5,
        "{p:?}"
    );
    assert!(m.normals.is_empty(), "flat unless the file has normals");
}

#[test]
fn smooth_shading_computes_vertex_normals() {
    let (scene, _) = load(
        "smooth",
        "type = \"mesh\"\nfile = \"m/square.obj\"\nshading = \"smooth\"\n",
    )
    .unwrap();
    let m = &scene.scene.shapes.meshes[0];
    assert_eq!(m.normals.len(), m.positions.len());
    assert!((m.normals[0] - snell::Vec3::Z).length() < 1e-6);
}

#[test]
fn bad_mesh_shapes() {
    let e = load("missing", "type = \"mesh\"\nfile = \"m/nope.ply\"\n").unwrap_err();
    assert!(e.contains("s.toml:7:8: "), "{e}");
    assert!(e.contains("nope.ply"), "{e}");
    let e = load(
        "shading",
        "type = \"mesh\"\nfile = \"m/square.obj\"\nshading = \"phong\"\n",
    )
    .unwrap_err();
    assert!(e.contains("s.toml:8:11: unknown shading `phong`"), "{e}");
    let e = load("two-ops", "type = \"mesh\"\nfile = \"m/square.obj\"\ntransform = [{ scale = [1, 1, 1], translate = [0, 0, 0] }]\n").unwrap_err();
    assert!(
        e.contains("s.toml:8:14: each transform step names exactly one"),
        "{e}"
    );
    let e = load(
        "both",
        "type = \"mesh\"\nfile = \"m/square.obj\"\nindices = [[0, 1, 2]]\n",
    )
    .unwrap_err();
    assert!(
        e.contains("s.toml:8:11: `indices` cannot be given with a file"),
        "{e}"
    );
    let e = load("sphere-shading", "type = \"sphere\"\nshading = \"flat\"\n").unwrap_err();
    assert!(
        e.contains("s.toml:7:1: unsupported parameter `shading` of the shape type `sphere` (supported: center, radius, to_world (or transform), flip_normals)"),
        "{e}"
    );
}
