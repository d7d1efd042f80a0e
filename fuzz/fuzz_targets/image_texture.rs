//! The image readers of bitmap textures and environment maps, as Snell calls them (the
//! `image` crate for PNG, JPEG and Radiance HDR, the `exr` crate for OpenEXR): the first byte
//! picks the file's extension, the rest is the file. An error or texels, never a panic, hang
//! or abort.
#![no_main]

use libfuzzer_sys::fuzz_target;

#[path = "common.rs"]
mod common;

const EXTENSIONS: [&str; 4] = ["png", "exr", "hdr", "jpg"];

fuzz_target!(|data: &[u8]| {
    let Some((&pick, bytes)) = data.split_first() else {
        return;
    };
    let ext = EXTENSIONS[pick as usize % EXTENSIONS.len()];
    let path = common::as_file(&format!("fuzz.{ext}"), bytes);
    let _ = snell::textures::bitmap::read_image(&path, pick & 0x80 != 0);
});
