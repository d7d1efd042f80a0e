//! The Wavefront OBJ reader on any bytes: an error or meshes, never a panic, hang or abort.
#![no_main]

use libfuzzer_sys::fuzz_target;

#[path = "common.rs"]
mod common;

fuzz_target!(|data: &[u8]| {
    let path = common::as_file("fuzz.obj", data);
    let _ = snell::shapes::meshio::load_mesh(&path, 0);
});
