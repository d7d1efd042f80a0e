//! Reading images back: OpenEXR files (ours, and Mitsuba's references), as RGB or as all
//! their channels.

use super::{ChannelImage, Image};
use glam::Vec3;
use std::path::Path;

/// Checks, before an image of it is allocated, that `path` is a regular file and an OpenEXR
/// image within Snell's image limits, and says what a Snell part file (which holds sums,
/// not pixels) needs instead.
fn check_exr(path: &Path) -> Result<(), String> {
    use crate::params::limits::{check_regular, MAX_IMAGE_PIXELS, MAX_IMAGE_SIDE};
    let fail = |why: String| format!("{}: cannot read the EXR image: {why}", path.display());
    check_regular(path).map_err(|e| fail(e.to_string()))?;
    let meta = exr::meta::MetaData::read_from_file(path, false).map_err(|e| fail(e.to_string()))?;
    for header in &meta.headers {
        let (w, h) = (header.layer_size.width(), header.layer_size.height());
        if w > MAX_IMAGE_SIDE as usize
            || h > MAX_IMAGE_SIDE as usize
            || (w as u64) * (h as u64) > MAX_IMAGE_PIXELS
        {
            return Err(fail(format!(
                "it declares {w} x {h} pixels, more than an image may have \
                 ({MAX_IMAGE_SIDE} a side, {MAX_IMAGE_PIXELS} in all)"
            )));
        }
        let mut names =
            (header.shared_attributes.other.keys()).chain(header.own_attributes.other.keys());
        if names.any(|k| k == "snell.part") {
            return Err(fail(
                "it is a Snell part file (sums of samples, not an image): \
                 `snell merge` it into an image first"
                    .into(),
            ));
        }
    }
    Ok(())
}

/// Reads the RGB channels of the first layer of the EXR file at `path` (alpha is dropped).
pub fn read_exr(path: &Path) -> Result<Image, String> {
    use exr::prelude::{read_first_rgba_layer_from_file, Vec2};
    check_exr(path)?;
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
    check_exr(path)?;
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
