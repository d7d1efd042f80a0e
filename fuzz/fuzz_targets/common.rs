//! What the targets share: a private folder in which each input is written as a file, since
//! Snell's readers take paths (a Mitsuba scene includes files by name, meshes and textures are
//! found from the scene's folder).

use std::path::PathBuf;

/// This process's folder for inputs (one per fuzzing process: `-jobs` runs several).
pub fn scratch() -> PathBuf {
    let dir = std::env::temp_dir().join(format!("snell-fuzz-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("a scratch folder");
    dir
}

/// Writes `data` as the file `name` in [`scratch`] and returns its path.
pub fn as_file(name: &str, data: &[u8]) -> PathBuf {
    let path = scratch().join(name);
    std::fs::write(&path, data).expect("the input written");
    path
}
