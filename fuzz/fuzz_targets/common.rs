//! What the targets share: a private folder in which each input is written as a file, since
//! Snell's readers take paths (a Mitsuba scene includes files by name, meshes and textures are
//! found from the scene's folder).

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
        dir
    })
}

/// Writes `data` as the file `name` in [`scratch`] and returns its path.
pub fn as_file(name: &str, data: &[u8]) -> PathBuf {
    let path = scratch().join(name);
    std::fs::write(&path, data).expect("the input written");
    path
}
