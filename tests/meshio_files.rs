//! Mesh files: PLY (ascii, binary little and big endian) and OBJ, the good cases and every
//! bad one, each from a small file written here into a temporary directory.

use snell::shapes::meshio::{load_mesh, MeshError};
use snell::Vec3;
use std::path::PathBuf;

/// A fresh file `name` with `bytes` in this test process's temporary directory.
fn write(name: &str, bytes: &[u8]) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("snell-meshio-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(name);
    std::fs::write(&path, bytes).unwrap();
    path
}

const ASCII_QUAD: &str = "ply
format ascii 1.0
comment a unit quad and a triangle, with normals and texture coordinates
element vertex 5
property float x
property float y
property float z
property float nx
property float ny
property float nz
property float u
property float v
element face 2
property list uchar int vertex_indices
end_header
0 0 0 0 0 2 0 0
1 0 0 0 0 1 1 0
1 1 0 0 0 1 1 1
0 1 0 0 0 1 0 1
0 0 1 0 0 1 0.5 0.5
4 0 1 2 3
3 0 1 4
";

#[test]
fn ascii_ply_with_normals_uvs_and_a_quad() {
    let l = load_mesh(&write("quad.ply", ASCII_QUAD.as_bytes()), 7).unwrap();
    assert_eq!(l.degenerate, 0);
    assert_eq!(l.meshes.len(), 1);
    let m = &l.meshes[0];
    assert_eq!(m.mesh.indices, vec![[0, 1, 2], [0, 2, 3], [0, 1, 4]]);
    assert_eq!(m.source_face, vec![0, 0, 1]);
    assert_eq!(m.mesh.material, 7);
    assert_eq!(m.mesh.normals[0], Vec3::Z, "normals are normalised");
    assert_eq!(m.mesh.uvs[2].to_array(), [1.0, 1.0]);
    assert_eq!(m.mesh.positions[4], Vec3::Z);
}

/// A binary PLY of a tetrahedron-ish mesh: 4 vertices, faces (0 1 2), (0 1 3), plus an extra
/// vertex property and an extra element that must be skipped; one degenerate face (0 0 1).
fn binary_ply(big_endian: bool, index_type: &str, coord_nan: bool) -> Vec<u8> {
    let fmt = if big_endian {
        "binary_big_endian"
    } else {
        "binary_little_endian"
    };
    let mut out = format!(
        "ply\nformat {fmt} 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n\
         property uchar confidence\nproperty float s\nproperty float t\n\
         element face 3\nproperty list ushort {index_type} vertex_index\n\
         element edge 1\nproperty int vertex1\nproperty int vertex2\nend_header\n"
    )
    .into_bytes();
    let f = |out: &mut Vec<u8>, x: f32| {
        out.extend(if big_endian {
            x.to_be_bytes()
        } else {
            x.to_le_bytes()
        })
    };
    let verts = [
        [0.0, 0.0, 0.0],
        [1.0, 0.0, 0.0],
        [0.0, 1.0, 0.0],
        [0.0, 0.0, 1.0],
    ];
    for (i, v) in verts.iter().enumerate() {
        for (k, &c) in v.iter().enumerate() {
            f(
                &mut out,
                if coord_nan && i == 2 && k == 1 {
                    f32::NAN
                } else {
                    c
                },
            );
        }
        out.push(200); // confidence, skipped
        f(&mut out, i as f32 * 0.25);
        f(&mut out, 1.0);
    }
    let int = |out: &mut Vec<u8>, x: u32| match (index_type, big_endian) {
        ("int" | "uint", false) => out.extend(x.to_le_bytes()),
        ("int" | "uint", true) => out.extend(x.to_be_bytes()),
        ("short" | "ushort", false) => out.extend((x as u16).to_le_bytes()),
        ("short" | "ushort", true) => out.extend((x as u16).to_be_bytes()),
        ("char" | "uchar", _) => out.push(x as u8),
        ("float", false) => out.extend((x as f32).to_le_bytes()),
        ("float", true) => out.extend((x as f32).to_be_bytes()),
        _ => unreachable!(),
    };
    for face in [[0u32, 1, 2], [0, 1, 3], [0, 0, 1]] {
        if big_endian {
            out.extend(3u16.to_be_bytes());
        } else {
            out.extend(3u16.to_le_bytes());
        }
        for i in face {
            int(&mut out, i);
        }
    }
    for x in [0u32, 1] {
        if big_endian {
            out.extend((x as i32).to_be_bytes());
        } else {
            out.extend((x as i32).to_le_bytes());
        }
    }
    out
}

#[test]
fn binary_ply_both_endians_and_index_types() {
    for big in [false, true] {
        for ty in ["uchar", "short", "uint"] {
            let name = format!("bin-{big}-{ty}.ply");
            let l = load_mesh(&write(&name, &binary_ply(big, ty, false)), 0).unwrap();
            let m = &l.meshes[0];
            assert_eq!(m.mesh.indices, vec![[0, 1, 2], [0, 1, 3]], "{name}");
            assert_eq!(l.degenerate, 1, "{name}");
            assert_eq!(m.source_face, vec![0, 1]);
            assert_eq!(
                m.mesh.uvs[1].to_array(),
                [0.25, 1.0],
                "{name}: s, t read as texture coordinates"
            );
            assert!(m.mesh.normals.is_empty());
            assert_eq!(m.mesh.positions[3], Vec3::Z);
        }
    }
}

#[test]
fn ply_texture_u_v_names() {
    let text = "ply\nformat ascii 1.0\nelement vertex 3\nproperty double x\nproperty double y\n\
                property double z\nproperty float texture_u\nproperty float texture_v\n\
                element face 1\nproperty list uchar uint vertex_indices\nend_header\n\
                0 0 0 0 0\n1 0 0 1 0\n0 1 0 0 1\n3 0 1 2\n";
    let l = load_mesh(&write("texuv.ply", text.as_bytes()), 0).unwrap();
    let uvs: Vec<[f32; 2]> = l.meshes[0].mesh.uvs.iter().map(|t| t.to_array()).collect();
    assert_eq!(uvs, vec![[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]]);
}

#[test]
fn ply_truncated() {
    let full = binary_ply(false, "int", false);
    let path = write("truncated.ply", &full[..full.len() - 20]);
    let e = load_mesh(&path, 0).unwrap_err();
    assert!(matches!(e, MeshError::Truncated { .. }), "{e}");
    assert!(e.to_string().contains("truncated.ply"), "{e}");
    // ascii: the last face line missing
    let text = ASCII_QUAD.replace("3 0 1 4\n", "");
    let e = load_mesh(&write("truncated-ascii.ply", text.as_bytes()), 0).unwrap_err();
    assert!(matches!(e, MeshError::Truncated { .. }), "{e}");
}

/// An ASCII face's index that does not exist is an error at its line and column (issue #19).
#[test]
fn ply_index_out_of_range() {
    let text = ASCII_QUAD.replace("3 0 1 4\n", "3 0 1 5\n");
    let e = load_mesh(&write("range.ply", text.as_bytes()), 0).unwrap_err();
    match &e {
        MeshError::Located(d) => {
            assert_eq!((d.source_line.as_str(), d.column), ("3 0 1 5", 7), "{e}")
        }
        other => panic!("{other}"),
    }
    assert!(
        e.to_string().contains("range.ply")
            && e.to_string()
                .contains("face 1: vertex index 5 does not exist"),
        "{e}"
    );
}

#[test]
fn ply_nan_coordinate() {
    let e = load_mesh(&write("nan.ply", &binary_ply(false, "int", true)), 0).unwrap_err();
    match &e {
        MeshError::NanCoordinate { item, .. } => assert_eq!(*item, 2),
        other => panic!("{other}"),
    }
    assert!(e.to_string().contains("vertex 2"), "{e}");
}

/// An ASCII face of two vertices is an error at its line (issue #19).
#[test]
fn ply_face_with_two_vertices() {
    let text = ASCII_QUAD.replace("3 0 1 4\n", "2 0 1\n");
    let e = load_mesh(&write("short.ply", text.as_bytes()), 0).unwrap_err();
    match &e {
        MeshError::Located(d) => assert_eq!((d.source_line.as_str(), d.column), ("2 0 1", 1)),
        other => panic!("{other}"),
    }
    assert!(
        e.to_string()
            .contains("face 1: a face needs at least 3 vertices, not 2"),
        "{e}"
    );
}

#[test]
fn ply_unsupported_index_type() {
    let e = load_mesh(
        &write("float-index.ply", &binary_ply(false, "float", false)),
        0,
    )
    .unwrap_err();
    assert!(matches!(e, MeshError::UnsupportedType { .. }), "{e}");
    assert!(e.to_string().contains("vertex_index"), "{e}");
}

#[test]
fn missing_file_and_unknown_format() {
    let dir = std::env::temp_dir();
    let e = load_mesh(&dir.join("snell-does-not-exist.ply"), 0).unwrap_err();
    assert!(matches!(e, MeshError::Io { .. }), "{e}");
    let e = load_mesh(&write("mesh.stl", b"solid"), 0).unwrap_err();
    assert!(matches!(e, MeshError::UnknownFormat { .. }), "{e}");
}

const OBJ: &str = "# two objects
o first
v 0 0 0
v 1 0 0
v 1 1 0
v 0 1 0
vt 0 0
vt 1 0
vt 1 1
vt 0 1
vn 0 0 1
f 1/1/1 2/2/1 3/3/1 4/4/1
o second
v 0 0 1
v 1 0 1
v 0 1 1
g part
f -3 -2 -1
f 5 5 6
";

#[test]
fn obj_objects_polygons_and_degenerate() {
    let l = load_mesh(&write("two.obj", OBJ.as_bytes()), 2).unwrap();
    assert_eq!(l.meshes.len(), 2);
    let first = &l.meshes[0].mesh;
    assert_eq!(first.len(), 2, "the quad is two triangles");
    assert_eq!(first.normals.len(), first.positions.len());
    assert_eq!(l.meshes[0].mesh.uvs.len(), first.positions.len());
    assert_eq!(first.material, 2);
    assert_eq!(l.triangles(), 3);
    assert_eq!(l.degenerate, 1, "f 5 5 6 is degenerate");
    let second = &l.meshes[1].mesh;
    let t = second.triangle(0);
    assert_eq!(t.normal().normalize(), Vec3::Z);
    assert_eq!(t.a.z, 1.0);
}

/// Bad OBJ lines are errors at their line and column (issue #19), found before `tobj`
/// reads the file.
#[test]
fn obj_bad_cases() {
    let located = |name: &str, text: &[u8]| match load_mesh(&write(name, text), 0) {
        Err(MeshError::Located(d)) => (d.line, d.column, d.message),
        other => panic!("{name}: {other:?}"),
    };
    let (line, column, message) = located("short.obj", b"v 0 0 0\nv 1 0 0\nf 1 2\n");
    assert_eq!((line, column), (3, 1));
    assert!(message.contains("at least 3 vertices, not 2"), "{message}");
    let (line, column, message) = located("range.obj", b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n");
    assert_eq!((line, column), (4, 7));
    assert!(
        message.contains("position index 4 does not exist: 3 positions"),
        "{message}"
    );
    let (line, column, message) = located("zero.obj", b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n");
    assert_eq!((line, column), (4, 3));
    assert!(
        message.contains("position index 0 does not exist"),
        "{message}"
    );
    let (line, column, message) = located("nan.obj", b"v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n");
    assert_eq!((line, column), (2, 3));
    assert!(
        message.contains("`nan` is not a finite number"),
        "{message}"
    );
}

/// Elements and properties the loader does not use are read past wherever they stand: a
/// list property among the vertex's, an element between the vertices and the faces, a
/// scalar after the face's index list (named `vertex_index` here), and an element at the end.
#[test]
fn ply_skips_what_it_does_not_use() {
    let text = "ply
format ascii 1.0
element vertex 3
property float x
property list uchar float weights
property float y
property double z
element material 2
property list uchar uchar name
property float shininess
element face 1
property list uchar uint vertex_index
property uchar flags
element edge 1
property int vertex1
property int vertex2
end_header
0 2 0.5 0.5 0 0
1 0 0 0
0 3 1 1 1 1 2
3 97 98 99 10
1 100 20
3 2 1 0 255
0 1
";
    let l = load_mesh(&write("skips.ply", text.as_bytes()), 0).unwrap();
    let m = &l.meshes[0].mesh;
    assert_eq!(
        m.positions,
        vec![Vec3::ZERO, Vec3::X, Vec3::new(0.0, 1.0, 2.0)]
    );
    assert_eq!(m.indices, vec![[2, 1, 0]]);
}
