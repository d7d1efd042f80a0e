//! The PLY reader (ASCII and binary) on any bytes: an error or a mesh, never a panic, hang or
//! abort.
#![no_main]

use libfuzzer_sys::fuzz_target;

#[path = "common.rs"]
mod common;

fuzz_target!(|data: &[u8]| {
    let path = common::as_file("fuzz.ply", data);
    let _ = snell::shapes::meshio::load_mesh(&path, 0);
});
