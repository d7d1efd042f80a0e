//! Issue #17, meshes: vertex normals computed as Mitsuba 3.9.1 computes them where a mesh file
//! has none, texture coordinates as it reads them, `face_normals`; and the feature scene
//! `smooth_meshes` (OBJ with vertex normals, OBJ without, `face_normals`, PLY with normals and
//! texture coordinates) against Mitsuba's reference.

mod common;

use glam::Vec2;
use snell::formats::{load_scene_with, MitsubaOptions};
use snell::shapes::TriangleMesh;
use snell::Vec3;
use std::path::{Path, PathBuf};

fn meshes_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/scenes/mitsuba/features/meshes")
}

/// The meshes of a Mitsuba scene holding one shape `shape` (XML), written to a fresh folder.
fn load(name: &str, shape: &str) -> Vec<TriangleMesh> {
    let d = std::env::temp_dir().join(format!("snell-smooth-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    let xml = format!(
        r#"<scene version="3.0.0">
    <sensor type="perspective"><film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="6"/></film></sensor>
    {shape}
</scene>"#
    );
    std::fs::write(d.join("s.xml"), xml).unwrap();
    let loaded = load_scene_with(&d.join("s.xml"), &MitsubaOptions::default()).unwrap();
    loaded.scene.shapes.meshes
}

/// Mitsuba 3.9.1's vertices of a mesh: (position, normal, uv), by tests/refs/mitsuba_mesh_vertices.py.
fn mitsuba_vertices(file: &str) -> Vec<(Vec3, Vec3, Vec2)> {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/refs")
        .join(file);
    std::fs::read_to_string(path)
        .unwrap()
        .lines()
        .map(|l| {
            let x: Vec<f32> = l.split(' ').map(|w| w.parse().unwrap()).collect();
            (
                Vec3::new(x[0], x[1], x[2]),
                Vec3::new(x[3], x[4], x[5]),
                Vec2::new(x[6], x[7]),
            )
        })
        .collect()
}

/// Every vertex of Mitsuba's is one of Snell's (same position and texture coordinates) with
/// the same normal, and there are as many.
fn assert_same_vertices(m: &TriangleMesh, reference: &[(Vec3, Vec3, Vec2)]) {
    assert_eq!(m.positions.len(), reference.len(), "vertex count");
    assert_eq!(m.normals.len(), m.positions.len());
    assert_eq!(m.uvs.len(), m.positions.len());
    for (i, &(p, n, uv)) in reference.iter().enumerate() {
        let k = (0..m.positions.len())
            .find(|&k| (m.positions[k] - p).length() < 1e-5 && (m.uvs[k] - uv).length() < 1e-5)
            .unwrap_or_else(|| panic!("Mitsuba's vertex {i} ({p}, uv {uv}) is not Snell's"));
        assert!(
            (m.normals[k] - n).length() < 2e-5,
            "vertex {i} at {p}: normal {} where Mitsuba's is {n}",
            m.normals[k]
        );
    }
}

/// An OBJ without normals: Mitsuba computes angle-weighted vertex normals (and splits
/// vertices where the texture coordinates do), and flips v.
#[test]
fn obj_without_normals_gets_mitsubas_vertex_normals() {
    let file = meshes_dir().join("uvsphere_flat.obj");
    let shape = format!(
        r#"<shape type="obj"><string name="filename" value="{}"/></shape>"#,
        file.display()
    );
    let meshes = load("obj", &shape);
    assert_eq!(meshes.len(), 1);
    assert_same_vertices(
        &meshes[0],
        &mitsuba_vertices("uvsphere_flat_obj_mitsuba.txt"),
    );
}

/// A PLY's normals and texture coordinates are read as they are (Mitsuba does not flip a
/// PLY's v).
#[test]
fn ply_normals_and_uvs_as_mitsuba_reads_them() {
    let file = meshes_dir().join("torus.ply");
    let shape = format!(
        r#"<shape type="ply"><string name="filename" value="{}"/></shape>"#,
        file.display()
    );
    let meshes = load("ply", &shape);
    assert_same_vertices(&meshes[0], &mitsuba_vertices("torus_ply_mitsuba.txt"));
}

/// `face_normals`: no vertex normals, flat shading; `flip_tex_coords` overrides the default.
#[test]
fn face_normals_and_flip_tex_coords() {
    let file = meshes_dir().join("uvsphere.obj");
    let shape = format!(
        r#"<shape type="obj"><string name="filename" value="{}"/><boolean name="face_normals" value="true"/><boolean name="flip_tex_coords" value="false"/></shape>"#,
        file.display()
    );
    let flat = load("face", &shape);
    assert!(flat[0].normals.is_empty());
    let plain = load(
        "plain",
        &format!(
            r#"<shape type="obj"><string name="filename" value="{}"/></shape>"#,
            file.display()
        ),
    );
    assert_eq!(plain[0].normals.len(), plain[0].positions.len());
    for (a, b) in flat[0].uvs.iter().zip(&plain[0].uvs) {
        assert!((a.y - (1.0 - b.y)).abs() < 1e-6 && a.x == b.x);
    }
}

/// Means within 0.4% of the reference's and the worst tile 3.0 standard errors off, but the
/// relative MSE at 64 spp (0.0274) is above the limit of `refs/smooth_meshes.json` (0.0257, one
/// 64 spp render of Mitsuba's `llvm_ad_rgb`), which Mitsuba 3.9.1's `scalar_rgb` exceeds too
/// (0.0265 to 0.0272 over four seeds, measured against the same reference).
#[test]
fn smooth_meshes_agree_with_mitsuba() {
    common::check_feature_scene("smooth_meshes");
}
