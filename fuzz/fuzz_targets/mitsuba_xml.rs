//! The Mitsuba 3 XML reader on any bytes (read from a file, as `snell render` reads it, with
//! the bounded, UTF-8-checked reader): an error or a scene, never a panic, hang or abort.
#![no_main]

use libfuzzer_sys::fuzz_target;

#[path = "common.rs"]
mod common;

fuzz_target!(|data: &[u8]| {
    let path = common::as_file("fuzz.xml", data);
    let _ = snell::formats::load_mitsuba(&path, &snell::formats::MitsubaOptions::default());
});
