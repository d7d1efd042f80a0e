//! Reading images back: OpenEXR files (ours, and Mitsuba's references).

use super::Image;
use glam::Vec3;
use std::path::Path;

/// Reads the RGB channels of the first layer of the EXR file at `path` (alpha is dropped).
pub fn read_exr(path: &Path) -> Result<Image, String> {
    use exr::prelude::{read_first_rgba_layer_from_file, Vec2};
    let image = read_first_rgba_layer_from_file(
        path,
        |resolution: Vec2<usize>, _| {
            Image::new(resolution.width() as u32, resolution.height() as u32)
        },
        |img: &mut Image, pos: Vec2<usize>, (r, g, b, _a): (f32, f32, f32, f32)| {
            img.set(pos.x() as u32, pos.y() as u32, Vec3::new(r, g, b))
        },
    )
    .map_err(|e| format!("{}: cannot read the EXR image: {e}", path.display()))?;
    Ok(image.layer_data.channel_data.pixels)
}
