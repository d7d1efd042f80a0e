//! Issue #17: Mitsuba's `.serialized` meshes (`shape type="serialized"`). The file
//! tests/meshes/two_meshes.serialized is written by tests/meshes/make_serialized.py, which also
//! records what Mitsuba 3.9.1 reads from it (tests/meshes/two_meshes_mitsuba.txt); Snell must read
//! the same. Truncated, corrupt and lying files give errors, never panics or huge allocations.

use flate2::write::ZlibEncoder;
use snell::formats::{load_scene_with, MitsubaOptions};
use snell::shapes::meshio::serialized::parse;
use snell::shapes::TriangleMesh;
use std::io::Write;
use std::path::{Path, PathBuf};

fn file() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/meshes/two_meshes.serialized")
}

/// The mesh of a Mitsuba scene with one `serialized` shape.
fn load(name: &str, params: &str) -> Result<TriangleMesh, String> {
    let d = std::env::temp_dir().join(format!("snell-serialized-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    let xml = format!(
        r#"<scene version="3.0.0">
    <sensor type="perspective"><film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="6"/></film></sensor>
    <shape type="serialized"><string name="filename" value="{}"/>{params}</shape>
</scene>"#,
        file().display()
    );
    std::fs::write(d.join("s.xml"), xml).unwrap();
    load_scene_with(&d.join("s.xml"), &MitsubaOptions::default())
        .map(|l| l.scene.shapes.meshes[0].clone())
        .map_err(|e| e.to_string())
}

/// Mitsuba's reading of mesh `index`: rows of vertex numbers, and triangles.
fn mitsuba(index: usize) -> (Vec<Vec<f32>>, Vec<[u32; 3]>) {
    let text = std::fs::read_to_string(file().with_file_name("two_meshes_mitsuba.txt")).unwrap();
    let block = text.split("mesh ").nth(index + 1).unwrap();
    let mut v = Vec::new();
    let mut f = Vec::new();
    for line in block.lines().skip(1) {
        let mut w = line.split(' ');
        match w.next() {
            Some("v") => v.push(w.map(|x| x.parse().unwrap()).collect()),
            Some("f") => {
                let i: Vec<u32> = w.map(|x| x.parse().unwrap()).collect();
                f.push([i[0], i[1], i[2]]);
            }
            _ => {}
        }
    }
    (v, f)
}

#[test]
fn reads_what_mitsuba_reads() {
    for index in 0..2 {
        let m = load(
            &format!("m{index}"),
            &format!(r#"<integer name="shape_index" value="{index}"/>"#),
        )
        .unwrap();
        let (rows, faces) = mitsuba(index);
        assert_eq!(m.indices, faces, "mesh {index}");
        assert_eq!(m.positions.len(), rows.len());
        for (k, row) in rows.iter().enumerate() {
            let ours: Vec<f32> = [m.positions[k].to_array(), m.normals[k].to_array()]
                .concat()
                .into_iter()
                .chain(m.uvs[k].to_array())
                .collect();
            for (a, b) in ours.iter().zip(row) {
                assert!(
                    (a - b).abs() < 1e-5,
                    "mesh {index} vertex {k}: {ours:?} vs Mitsuba's {row:?}"
                );
            }
        }
    }
    // the default is the first mesh; face_normals drops the normals
    assert_eq!(load("default", "").unwrap().indices.len(), 2);
    let flat = load("flat", r#"<boolean name="face_normals" value="true"/>"#).unwrap();
    assert!(flat.normals.is_empty());
}

#[test]
fn bad_shape_index() {
    let e = load("idx2", r#"<integer name="shape_index" value="2"/>"#).unwrap_err();
    assert!(
        e.contains("shape_index 2 is out of range: the file has 2 meshes (0 to 1)"),
        "{e}"
    );
    assert!(e.contains("s.xml:3:"), "{e}");
    let e = load("neg", r#"<integer name="shape_index" value="-1"/>"#).unwrap_err();
    assert!(e.contains("shape_index must be 0 or more, not -1"), "{e}");
}

/// Every prefix of the file is an error for both meshes (the table at the end goes first), and
/// every single corrupted byte gives an error or some mesh, never a panic.
#[test]
fn truncated_and_corrupt_files() {
    let bytes = std::fs::read(file()).unwrap();
    let p = Path::new("t.serialized");
    for len in 0..bytes.len() {
        for index in 0..2 {
            if let Ok(l) = parse(p, &bytes[..len], index, 0) {
                // a prefix can only be read whole if it holds mesh 0 complete
                assert_eq!(
                    (index, l.meshes[0].mesh.indices.len()),
                    (0, 2),
                    "prefix {len}"
                );
            }
        }
    }
    for at in 0..bytes.len() {
        for bit in [0x01u8, 0x80] {
            let mut b = bytes.clone();
            b[at] ^= bit;
            for index in 0..2 {
                let _ = parse(p, &b, index, 0);
            }
        }
    }
    let mut b = bytes.clone();
    b[0] = 0;
    let e = parse(p, &b, 0, 0).unwrap_err().to_string();
    assert!(e.contains("bad magic number"), "{e}");
    let e = parse(p, &bytes[..30], 0, 0).unwrap_err().to_string();
    assert!(e.contains("truncated"), "{e}");
}

/// A header that claims more than the file could hold is refused before anything is allocated.
#[test]
fn lying_counts_are_refused() {
    let body = |vertices: u64, triangles: u64| {
        let mut raw = 0x1000u32.to_le_bytes().to_vec();
        raw.push(0);
        raw.extend(vertices.to_le_bytes());
        raw.extend(triangles.to_le_bytes());
        raw.extend([0u8; 64]);
        let mut z = ZlibEncoder::new(Vec::new(), flate2::Compression::default());
        z.write_all(&raw).unwrap();
        let mut file = vec![0x1C, 0x04, 4, 0];
        file.extend(z.finish().unwrap());
        file
    };
    let p = Path::new("lie.serialized");
    for (v, t) in [
        (u64::MAX, 1),
        (1 << 40, 0),
        (3, u64::MAX / 4),
        (1 << 20, 1 << 20),
    ] {
        let e = parse(p, &body(v, t), 0, 0).unwrap_err().to_string();
        assert!(e.contains("cannot fit in a file of"), "{v} {t}: {e}");
    }
    // counts that fit but data that is not there: truncated
    let e = parse(p, &body(100, 0), 0, 0).unwrap_err().to_string();
    assert!(e.contains("truncated") && e.contains("positions"), "{e}");
    // an index beyond the vertices
    let mut raw = 0x1000u32.to_le_bytes().to_vec();
    raw.push(0);
    raw.extend(3u64.to_le_bytes());
    raw.extend(1u64.to_le_bytes());
    for x in [0.0f32, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0] {
        raw.extend(x.to_le_bytes());
    }
    for i in [0u32, 1, 7] {
        raw.extend(i.to_le_bytes());
    }
    let mut z = ZlibEncoder::new(vec![0x1C, 0x04, 4, 0], flate2::Compression::default());
    z.write_all(&raw).unwrap();
    let file = z.finish().unwrap();
    let e = parse(p, &file, 0, 0).unwrap_err().to_string();
    assert!(e.contains("vertex index 7 out of range"), "{e}");
}
