//! Reading images back: OpenEXR files (ours, and Mitsuba's references), as RGB or as all
//! their channels.

use super::{ChannelImage, Image};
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

/// Reads every channel of the first layer of the EXR file at `path`, as 32-bit floats, in the
/// file's order (OpenEXR keeps channels sorted by name).
pub fn read_exr_channels(path: &Path) -> Result<ChannelImage, String> {
    use exr::prelude::{read, ReadChannels, ReadLayers};
    let image = read()
        .no_deep_data()
        .largest_resolution_level()
        .all_channels()
        .first_valid_layer()
        .all_attributes()
        .from_file(path)
        .map_err(|e| format!("{}: cannot read the EXR image: {e}", path.display()))?;
    let layer = image.layer_data;
    let mut out = ChannelImage::new(layer.size.width() as u32, layer.size.height() as u32);
    for c in &layer.channel_data.list {
        let values = c.sample_data.values_as_f32().collect();
        out.push(c.name.to_string(), values);
    }
    Ok(out)
}
