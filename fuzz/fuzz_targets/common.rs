//! What the targets share: a private folder in which each input is written as a file, since
//! Snell's readers take paths (a Mitsuba scene includes files by name, meshes and textures are
//! found from the scene's folder), with a few meshes, images and a scene part beside it.

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

/// This process's folder for inputs (one per fuzzing process: `-jobs` runs several), in
/// memory (`/dev/shm`) where there is one: on a disk file system each input costs a write to
/// the disk (ext4 flushes a file truncated and rewritten when it is closed), which made the
/// Mitsuba target 10 times slower.
pub fn scratch() -> &'static Path {
    static DIR: OnceLock<PathBuf> = OnceLock::new();
    DIR.get_or_init(|| {
        let shm = Path::new("/dev/shm");
        let base = if shm.is_dir() {
            shm.to_path_buf()
        } else {
            std::env::temp_dir()
        };
        let dir = base.join(format!("snell-fuzz-{}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("a scratch folder");
        for (name, bytes) in ASSETS {
            std::fs::write(dir.join(name), bytes).expect("an asset written");
        }
        dir
    })
}

/// Files a scene input may name, written once beside it (the seed `seeds/mitsuba_xml/assets.xml`
/// names each), so that the Mitsuba target reaches the mesh and image readers, the textures
/// and the include path, not only their "file not found" errors. They are the mesh and image
/// targets' seeds; an image seed's first byte is that target's format pick, not the file's.
const ASSETS: [(&str, &[u8]); 7] = [
    ("quad.obj", include_bytes!("../seeds/obj_mesh/quad.obj")),
    ("fan.obj", include_bytes!("../seeds/obj_mesh/fan.obj")),
    ("quad.ply", include_bytes!("../seeds/ply_mesh/colored_quad.ply")),
    ("binary.ply", include_bytes!("../seeds/ply_mesh/quad_binary.ply")),
    ("tiles.png", include_bytes!("../seeds/image_texture/tiles_png").split_at(1).1),
    ("sky.exr", include_bytes!("../seeds/image_texture/tiny_exr").split_at(1).1),
    ("part.xml", PART_XML.as_bytes()),
];

/// The scene part `assets.xml` includes.
const PART_XML: &str = r#"<scene version="3.0.0">
    <bsdf type="diffuse" id="grey"><rgb name="reflectance" value="0.5"/></bsdf>
</scene>
"#;

/// Writes `data` as the file `name` in [`scratch`] and returns its path.
pub fn as_file(name: &str, data: &[u8]) -> PathBuf {
    let path = scratch().join(name);
    std::fs::write(&path, data).expect("the input written");
    path
}
