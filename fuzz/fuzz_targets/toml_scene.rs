//! Snell's TOML scene reader on any text: an error or a scene, never a panic, hang or abort.
#![no_main]

use libfuzzer_sys::fuzz_target;
use std::path::Path;

fuzz_target!(|data: &[u8]| {
    if let Ok(text) = std::str::from_utf8(data) {
        // a folder without meshes or textures: named files are not found
        let _ = snell::formats::parse_scene(Path::new("/nonexistent/fuzz.toml"), text);
    }
});
