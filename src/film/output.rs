//! Writing images: the format follows the extension, and a file appears only when complete.
//!
//! [`OutputFile::create`] runs *before* rendering: it checks the extension and creates (and
//! at once removes) a temporary file beside the target, so a missing folder or a read-only
//! location is an error before any time is spent. [`OutputFile::commit`] writes the image
//! into the temporary file and renames it over the target, so a reader never sees a
//! half-written image. The temporary file exists only while the image is written: a render
//! killed (SIGKILL, an abort) leaves nothing behind, and one that fails while writing removes
//! it (on drop).

use super::image::to_srgb8;
use super::{ChannelImage, Image};
use std::path::{Path, PathBuf};

/// The image formats Snell writes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ImageFormat {
    /// 8-bit sRGB, clamped to [0, 1].
    Png,
    /// Linear float32 RGB (OpenEXR).
    Exr,
}

impl ImageFormat {
    pub fn from_path(path: &Path) -> Option<Self> {
        let ext = path.extension()?.to_str()?.to_ascii_lowercase();
        match ext.as_str() {
            "png" => Some(ImageFormat::Png),
            "exr" => Some(ImageFormat::Exr),
            _ => None,
        }
    }
}

#[derive(Debug, thiserror::Error)]
pub enum OutputError {
    #[error("{path}: unsupported output format (expected a file name ending in .png or .exr)")]
    UnknownFormat { path: PathBuf },
    #[error("{path}: cannot write the output file: {source}")]
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error("{path}: cannot encode the image: {message}")]
    Encode { path: PathBuf, message: String },
}

/// An output file reserved before rendering and written atomically after.
#[derive(Debug)]
pub struct OutputFile {
    target: PathBuf,
    temp: PathBuf,
    format: ImageFormat,
    committed: bool,
    /// Text attributes an EXR's header gets (`snell.spp`, ...).
    attributes: Vec<(String, String)>,
}

impl OutputFile {
    /// Checks the format and that the target's folder accepts a new file.
    pub fn create(target: &Path) -> Result<Self, OutputError> {
        let format = ImageFormat::from_path(target).ok_or_else(|| OutputError::UnknownFormat {
            path: target.to_owned(),
        })?;
        if target.is_dir() {
            return Err(OutputError::Io {
                path: target.to_owned(),
                source: std::io::Error::new(
                    std::io::ErrorKind::IsADirectory,
                    "a folder is at that path",
                ),
            });
        }
        // a name of its own length, whatever the target's: a target name of 245 to 255
        // bytes (the most a file system allows) made `.NAME.PID.tmp` too long
        static COUNTER: std::sync::atomic::AtomicU32 = std::sync::atomic::AtomicU32::new(0);
        let n = COUNTER.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        let temp = target.with_file_name(format!(".snell-{}-{n}.tmp", std::process::id()));
        std::fs::File::create(&temp).map_err(|source| OutputError::Io {
            path: target.to_owned(),
            source,
        })?;
        // the folder takes a new file; it is made again when the image is written, so that
        // a process killed while rendering leaves no empty file
        let _ = std::fs::remove_file(&temp);
        Ok(OutputFile {
            target: target.to_owned(),
            temp,
            format,
            committed: false,
            attributes: Vec::new(),
        })
    }

    pub fn path(&self) -> &Path {
        &self.target
    }

    /// The temporary file the image is written to before it takes the target's name (to
    /// remove if the process is stopped).
    pub fn temporary_path(&self) -> &Path {
        &self.temp
    }

    /// Checks, before rendering, that the target's file system has room for an image of
    /// `width` x `height` pixels as this format stores it at most (uncompressed), so that a
    /// full disk is not found only once the render is done.
    pub fn check_space(&self, width: u32, height: u32) -> Result<(), OutputError> {
        let per_pixel = match self.format {
            ImageFormat::Png => 3,
            ImageFormat::Exr => 12,
        };
        self.check_bytes(width as u64 * height as u64 * per_pixel + (64 << 10))
    }

    /// Checks, before rendering, that the target's file system has `needed` bytes free (a
    /// part file's size is known only from its sums: see `snell render --shard`).
    pub fn check_bytes(&self, needed: u64) -> Result<(), OutputError> {
        let folder = match self.temp.parent() {
            Some(p) if !p.as_os_str().is_empty() => p,
            _ => Path::new("."),
        };
        match free_bytes(folder) {
            Some(free) if free < needed => Err(OutputError::Io {
                path: self.target.clone(),
                source: std::io::Error::new(
                    std::io::ErrorKind::StorageFull,
                    format!(
                        "the image needs up to {needed} bytes, and its file system has {free} free"
                    ),
                ),
            }),
            _ => Ok(()),
        }
    }

    /// The format the extension names.
    pub fn format(&self) -> ImageFormat {
        self.format
    }

    /// Gives an EXR output the text attribute `name` = `value` in its header (a PNG gets
    /// none). Latin-1 text only; other characters are replaced by `?`.
    pub fn set_attribute(&mut self, name: &str, value: &str) {
        self.attributes.push((name.to_owned(), value.to_owned()));
    }

    /// The attributes as the EXR header holds them.
    fn exr_attributes(
        &self,
    ) -> impl Iterator<Item = (exr::prelude::Text, exr::meta::attribute::AttributeValue)> + '_ {
        let latin1 = |s: &str| {
            let clean: String = s
                .chars()
                .map(|c| if (c as u32) < 256 { c } else { '?' })
                .collect();
            exr::prelude::Text::new_or_panic(clean)
        };
        self.attributes.iter().map(move |(n, v)| {
            (
                latin1(n),
                exr::meta::attribute::AttributeValue::Text(latin1(v)),
            )
        })
    }

    /// Writes `part` (a render farm part, or a checkpoint) into the temporary file and renames
    /// it to the target, which must be an `.exr`.
    pub fn commit_part(mut self, part: &super::part::Part) -> Result<(), OutputError> {
        if self.format != ImageFormat::Exr {
            return Err(OutputError::Encode {
                path: self.target.clone(),
                message: "a part file is an OpenEXR file: use an .exr name".to_owned(),
            });
        }
        part.write(&self.temp)
            .map_err(|message| OutputError::Encode {
                path: self.target.clone(),
                message,
            })?;
        self.rename_to_target()
    }

    /// Encodes `image` into the temporary file and renames it to the target.
    pub fn commit(mut self, image: &Image) -> Result<(), OutputError> {
        let encode_err = |message: String| OutputError::Encode {
            path: self.target.clone(),
            message,
        };
        match self.format {
            ImageFormat::Png => {
                let bytes: Vec<u8> = image
                    .pixels
                    .iter()
                    .flat_map(|p| [to_srgb8(p.x), to_srgb8(p.y), to_srgb8(p.z)])
                    .collect();
                image::save_buffer_with_format(
                    &self.temp,
                    &bytes,
                    image.width,
                    image.height,
                    image::ColorType::Rgb8,
                    image::ImageFormat::Png,
                )
                .map_err(|e| encode_err(e.to_string()))?;
            }
            ImageFormat::Exr => {
                use exr::prelude::{
                    Blocks, Compression, Encoding, Image as ExrImage, LineOrder, SpecificChannels,
                    Vec2, WritableImage,
                };
                let channels = SpecificChannels::rgb(|Vec2(x, y)| {
                    let p = image.get(x as u32, y as u32);
                    (p.x, p.y, p.z)
                });
                // the crate's default encoding (RLE in 64x64 tiles), but with the tiles in
                // increasing order, compressed by one thread: the default lets parallel
                // workers write tiles as they finish, so the same pixels gave files that
                // differed from run to run
                let encoding = Encoding {
                    compression: Compression::RLE,
                    blocks: Blocks::Tiles(Vec2(64, 64)),
                    line_order: LineOrder::Increasing,
                };
                let mut exr_image = ExrImage::from_encoded_channels(
                    (image.width as usize, image.height as usize),
                    encoding,
                    channels,
                );
                exr_image.attributes.other.extend(self.exr_attributes());
                exr_image
                    .write()
                    .non_parallel()
                    .to_file(&self.temp)
                    .map_err(|e| encode_err(e.to_string()))?;
            }
        }
        self.rename_to_target()
    }
}

impl OutputFile {
    /// The last step of a commit: the complete temporary file takes the target's name.
    fn rename_to_target(&mut self) -> Result<(), OutputError> {
        std::fs::rename(&self.temp, &self.target).map_err(|source| OutputError::Io {
            path: self.target.clone(),
            source,
        })?;
        self.committed = true;
        Ok(())
    }
}

impl Drop for OutputFile {
    fn drop(&mut self) {
        if !self.committed {
            let _ = std::fs::remove_file(&self.temp);
        }
    }
}

/// The bytes an unprivileged process may still write to the file system of `path`, if the
/// system says.
fn free_bytes(path: &Path) -> Option<u64> {
    use std::os::unix::ffi::OsStrExt;
    let c_path = std::ffi::CString::new(path.as_os_str().as_bytes()).ok()?;
    let mut stat = std::mem::MaybeUninit::<libc::statvfs>::uninit();
    // SAFETY: `c_path` is a NUL-terminated string that outlives the call, and `stat` points
    // to writable memory of the size statvfs fills; it is read only if the call succeeded.
    let ok = unsafe { libc::statvfs(c_path.as_ptr(), stat.as_mut_ptr()) } == 0;
    if !ok {
        return None;
    }
    // SAFETY: statvfs returned 0, so it filled `stat`.
    let stat = unsafe { stat.assume_init() };
    Some(stat.f_bavail.saturating_mul(stat.f_frsize))
}

impl OutputFile {
    /// Encodes the named channels of `image` as one OpenEXR layer (float32, the encoding of
    /// [`OutputFile::commit`]) into the temporary file and renames it to the target. OpenEXR
    /// stores the channels sorted by name, as Mitsuba's files have them. Only an `.exr`
    /// target takes channels: a PNG is an error (Mitsuba's `hdrfilm` writes no PNG either).
    pub fn commit_channels(mut self, image: &ChannelImage) -> Result<(), OutputError> {
        use exr::prelude::{
            AnyChannel, AnyChannels, Blocks, Compression, Encoding, FlatSamples, Image as ExrImage,
            Layer, LayerAttributes, LineOrder, SmallVec, WritableImage,
        };
        if self.format != ImageFormat::Exr {
            return Err(OutputError::Encode {
                path: self.target.clone(),
                message: CHANNELS_NEED_EXR.to_owned(),
            });
        }
        let list: SmallVec<[AnyChannel<FlatSamples>; 4]> = image
            .channels
            .iter()
            .map(|(name, values)| AnyChannel::new(name.as_str(), FlatSamples::F32(values.clone())))
            .collect();
        let encoding = Encoding {
            compression: Compression::RLE,
            blocks: Blocks::Tiles(exr::prelude::Vec2(64, 64)),
            line_order: LineOrder::Increasing,
        };
        let layer = Layer::new(
            (image.width as usize, image.height as usize),
            LayerAttributes::default(),
            encoding,
            AnyChannels::sort(list),
        );
        let mut exr_image = ExrImage::from_layer(layer);
        exr_image.attributes.other.extend(self.exr_attributes());
        exr_image
            .write()
            .non_parallel()
            .to_file(&self.temp)
            .map_err(|e| OutputError::Encode {
                path: self.target.clone(),
                message: e.to_string(),
            })?;
        self.rename_to_target()
    }
}

/// Why a multi-channel image cannot go to a PNG.
pub const CHANNELS_NEED_EXR: &str =
    "an aov render writes named channels, which only OpenEXR holds: use an .exr output (Mitsuba's hdrfilm writes no PNG either)";

/// Writes `image` to `path` in the format its extension names, atomically.
pub fn write_image(image: &Image, path: &Path) -> Result<(), OutputError> {
    OutputFile::create(path)?.commit(image)
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec3;

    fn dir() -> PathBuf {
        let d = std::env::temp_dir().join(format!("snell-output-test-{}", std::process::id()));
        std::fs::create_dir_all(&d).unwrap();
        d
    }

    #[test]
    fn png_and_exr_round_trip() {
        let mut img = Image::new(3, 2);
        img.set(2, 1, Vec3::new(0.25, 1.5, 0.0));
        let png = dir().join("a.png");
        write_image(&img, &png).unwrap();
        let back = image::open(&png).unwrap().to_rgb8();
        assert_eq!(back.get_pixel(2, 1).0, [to_srgb8(0.25), 255, 0]);
        let exr_path = dir().join("a.exr");
        write_image(&img, &exr_path).unwrap();
        let read = exr::prelude::read_first_rgba_layer_from_file(
            &exr_path,
            |res: exr::prelude::Vec2<usize>, _| {
                vec![vec![(0f32, 0f32, 0f32); res.width()]; res.height()]
            },
            |px: &mut Vec<Vec<(f32, f32, f32)>>,
             pos: exr::prelude::Vec2<usize>,
             (r, g, b, _a): (f32, f32, f32, f32)| px[pos.y()][pos.x()] = (r, g, b),
        )
        .unwrap();
        assert_eq!(read.layer_data.channel_data.pixels[1][2], (0.25, 1.5, 0.0));
        // no temporary files left behind
        let leftovers: Vec<_> = std::fs::read_dir(dir())
            .unwrap()
            .filter_map(|e| e.ok())
            .filter(|e| e.file_name().to_string_lossy().ends_with(".tmp"))
            .collect();
        assert!(leftovers.is_empty());
    }

    /// The same pixels give the same file, byte for byte (the EXR writer's parallel workers
    /// once wrote the tiles of a large image in the order they finished).
    #[test]
    fn the_same_image_gives_the_same_file() {
        let mut img = Image::new(700, 500);
        let mut state = 0x2545_f491_4f6c_dd1du64;
        for y in 0..500 {
            for x in 0..700 {
                state ^= state << 13;
                state ^= state >> 7;
                state ^= state << 17;
                let v = (state >> 40) as f32 / (1u64 << 24) as f32;
                img.set(x, y, Vec3::new(v, v * 0.5, 1.0 - v));
            }
        }
        let files: Vec<Vec<u8>> = (0..4)
            .map(|i| {
                let path = dir().join(format!("same-{i}.exr"));
                write_image(&img, &path).unwrap();
                std::fs::read(&path).unwrap()
            })
            .collect();
        assert!(files.iter().all(|f| f == &files[0]));
    }

    /// Named channels go to one EXR layer and come back by name (sorted, as OpenEXR keeps
    /// them); a PNG target refuses them and leaves nothing.
    #[test]
    fn channels_round_trip_through_exr() {
        let mut img = ChannelImage::new(3, 2);
        img.push("R", vec![0.0, 1.0, 2.0, 3.0, 4.0, 5.0]);
        img.push("dd.y.T", vec![4.5, 0.0, -1.0, 7.25, 1e-3, 2.0]);
        img.push("my_image.A", vec![1.0, 0.0, 1.0, 1.0, 0.5, 0.0]);
        let path = dir().join("channels.exr");
        OutputFile::create(&path)
            .unwrap()
            .commit_channels(&img)
            .unwrap();
        let back = crate::film::read_exr_channels(&path).unwrap();
        assert_eq!(back.names(), ["R", "dd.y.T", "my_image.A"]);
        for (name, values) in &img.channels {
            assert_eq!(back.channel(name).unwrap(), values.as_slice(), "{name}");
        }
        let png = dir().join("channels.png");
        let e = OutputFile::create(&png)
            .unwrap()
            .commit_channels(&img)
            .unwrap_err();
        assert!(e.to_string().contains(CHANNELS_NEED_EXR));
        assert!(!png.exists());
    }

    #[test]
    fn bad_targets_fail_before_rendering() {
        assert!(matches!(
            OutputFile::create(&dir().join("a.jpg")),
            Err(OutputError::UnknownFormat { .. })
        ));
        assert!(matches!(
            OutputFile::create(&dir().join("no/such/folder/a.png")),
            Err(OutputError::Io { .. })
        ));
    }

    /// Between `create` and `commit` (while rendering) no file is in the target's folder: a
    /// process killed then leaves nothing; `commit` writes the image whole.
    #[test]
    fn a_reserved_output_holds_no_file() {
        let folder = dir().join("reserved");
        std::fs::create_dir_all(&folder).unwrap();
        let target = folder.join("out.exr");
        let output = OutputFile::create(&target).unwrap();
        assert_eq!(std::fs::read_dir(&folder).unwrap().count(), 0);
        output.commit(&Image::new(2, 2)).unwrap();
        let names: Vec<_> = std::fs::read_dir(&folder)
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        assert_eq!(names, ["out.exr"]);
    }

    #[test]
    fn dropped_output_leaves_nothing() {
        let target = dir().join("dropped.png");
        drop(OutputFile::create(&target).unwrap());
        assert!(!target.exists());
        let n = std::fs::read_dir(dir())
            .unwrap()
            .filter(|e| {
                e.as_ref()
                    .unwrap()
                    .file_name()
                    .to_string_lossy()
                    .contains("dropped")
            })
            .count();
        assert_eq!(n, 0);
    }
}
