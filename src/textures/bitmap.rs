//! Mitsuba's `bitmap`: an image over the unit square of (u, v), read from PNG or JPEG (through
//! the `image` crate), OpenEXR (the `exr` crate) or Radiance HDR (`image`).
//!
//! Parameters (Mitsuba 3.9.1 `src/textures/bitmap.cpp`): `filename`; `raw` (default false:
//! 8- and 16-bit images are sRGB-encoded and decoded to linear values by the standard's
//! formula, IEC 61966-2-1; float images are linear either way; `raw` keeps the stored
//! numbers, for roughness, opacity and normal maps); `filter_type` `bilinear` (default) or
//! `nearest`; `wrap_mode` `repeat` (default), `mirror` or `clamp`; `to_uv`.
//!
//! Texel centres: texel (i, j), counted from the image's top-left corner, is centred at
//! u = (i + 1/2) / width, v = (j + 1/2) / height (v runs down the image, as Mitsuba's; an
//! OBJ's v runs up and the mesh readers flip it, Mitsuba's `flip_tex_coords`). Bilinear
//! filtering weighs the four texels around (u width - 1/2, v height - 1/2), each index
//! wrapped by `wrap_mode`; nearest takes the texel (floor(u width), floor(v height)).
//!
//! One- and three-channel images are kept as such (a two-channel grey+alpha image as grey, a
//! four-channel one as RGB: alpha is not a colour; an opacity map is given as its own
//! texture). [`TextureCache`] reads each file (with its `raw`) once per scene.

use super::UvTransform;
use crate::params::{Params, SceneError};
use glam::{Vec2, Vec3};
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// The largest image side accepted (a hostile header cannot make Snell allocate more than
/// 4 x 3 x 32768^2 bytes).
const MAX_SIDE: u32 = 32768;

/// The most memory an image decoder may allocate for one PNG, JPEG or HDR file (before its
/// texels are converted to floats): 2 GiB.
#[cfg(not(fuzzing))]
const MAX_DECODE_BYTES: u64 = 2 << 30;

/// Under the fuzzer (fuzz/), 4 MiB (and 16 MiB of float texels): a few hundred bytes of
/// image that decode to 2 GiB are valid input, and legitimately slow, and libFuzzer keeps
/// such inputs for their coverage, which slowed the image target from 7,000 to 430 inputs a
/// second (at 64 MiB, half its time went to the kernel's zeroing of fresh pages). The code
/// that applies the limits is the same.
#[cfg(fuzzing)]
const MAX_DECODE_BYTES: u64 = 4 << 20;

/// The texels of an image, linear, row by row from the top, `channels` (1 or 3) numbers each.
#[derive(Debug, PartialEq)]
pub struct Texels {
    pub width: u32,
    pub height: u32,
    pub channels: u32,
    pub values: Vec<f32>,
}

/// How texels are filtered.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FilterType {
    Bilinear,
    Nearest,
}

/// How coordinates outside [0, 1) find a texel.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum WrapMode {
    Repeat,
    Mirror,
    Clamp,
}

impl WrapMode {
    /// The texel index for index `i` of a side of `n` texels.
    #[inline]
    pub fn wrap(self, i: i64, n: i64) -> i64 {
        match self {
            WrapMode::Repeat => i.rem_euclid(n),
            WrapMode::Clamp => i.clamp(0, n - 1),
            WrapMode::Mirror => {
                let k = i.rem_euclid(2 * n);
                if k >= n {
                    2 * n - 1 - k
                } else {
                    k
                }
            }
        }
    }
}

/// An image texture.
#[derive(Clone, Debug, PartialEq)]
pub struct Bitmap {
    pub texels: Arc<Texels>,
    pub filter: FilterType,
    pub wrap: WrapMode,
    pub to_uv: UvTransform,
}

/// The images a scene's textures have read, by file and `raw`: each is read once.
#[derive(Debug, Default)]
pub struct TextureCache {
    loaded: HashMap<(PathBuf, bool), Arc<Texels>>,
}

impl TextureCache {
    /// The texels of the image at `path`, read now or before.
    pub fn load(&mut self, path: &Path, raw: bool) -> Result<Arc<Texels>, String> {
        let key = (path.to_path_buf(), raw);
        if let Some(t) = self.loaded.get(&key) {
            return Ok(t.clone());
        }
        let t = Arc::new(read_image(path, raw)?);
        self.loaded.insert(key, t.clone());
        Ok(t)
    }

    /// How many images have been read.
    pub fn len(&self) -> usize {
        self.loaded.len()
    }

    pub fn is_empty(&self) -> bool {
        self.loaded.is_empty()
    }
}

/// The sRGB decoding of IEC 61966-2-1: linear value of the encoded value `c` in [0, 1].
#[inline]
pub fn srgb_to_linear(c: f32) -> f32 {
    if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

/// Reads an image file into linear texels.
pub fn read_image(path: &Path, raw: bool) -> Result<Texels, String> {
    let texels = decode_image(path, raw)?;
    check_finite(path, &texels)?;
    Ok(texels)
}

/// An OpenEXR (half or float) texel may be infinite or NaN, which no texture, environment map
/// or emission profile can use: a NaN radiance spreads to every pixel it lights, and an
/// infinite roughness or a NaN weight once reached a panic in the BSDFs' sampling. Mitsuba
/// reads them as they are; Snell names the first one (and its texel) instead.
fn check_finite(path: &Path, texels: &Texels) -> Result<(), String> {
    let Some(index) = texels.values.iter().position(|v| !v.is_finite()) else {
        return Ok(());
    };
    let texel = index / texels.channels as usize;
    let (x, y) = (texel % texels.width as usize, texel / texels.width as usize);
    Err(format!(
        "{}: texel ({x}, {y}) (from the top left) holds {}: an image texture must hold finite numbers",
        path.display(),
        texels.values[index]
    ))
}

fn decode_image(path: &Path, raw: bool) -> Result<Texels, String> {
    crate::params::inputs::record(path);
    crate::params::limits::check_regular(path)
        .map_err(|e| format!("{}: cannot read the image: {e}", path.display()))?;
    let is_exr = path
        .extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| e.eq_ignore_ascii_case("exr"));
    if is_exr {
        return read_exr_texels(path);
    }
    let fail = |e: &dyn std::fmt::Display| {
        format!(
            "{}: cannot read the image: {}",
            path.display(),
            tidy_decoder_message(&e.to_string())
        )
    };
    let reader = image::ImageReader::open(path)
        .map_err(|e| fail(&e))?
        .with_guessed_format()
        .map_err(|e| fail(&e))?;
    let (width, height) = reader.into_dimensions().map_err(|e| fail(&e))?;
    check_size(path, width, height)?;
    // the float texels (up to 3 channels) beside the decoded image
    check_texel_memory(path, width, height, 3 * 4 + 4)?;
    let mut reader = image::ImageReader::open(path)
        .map_err(|e| fail(&e))?
        .with_guessed_format()
        .map_err(|e| fail(&e))?;
    // the decoder's own limit: the image crate's default of 512 MiB refuses a 16k x 8k HDR
    // environment map (1.5 GiB of float texels); 2 GiB takes it, and bounds what a small
    // hostile file declaring a huge image (within MAX_SIDE) can make the decoder allocate
    // (with half the available memory, 11 GiB here, the image fuzz target's memory grew
    // past 2.6 GB within 90,000 inputs)
    let budget = crate::params::limits::available_memory()
        .map_or(MAX_DECODE_BYTES, |m| (m / 2).min(MAX_DECODE_BYTES));
    let mut limits = image::Limits::default();
    limits.max_alloc = Some(budget);
    reader.limits(limits);
    let img = reader.decode().map_err(|e| match e {
        image::ImageError::Limits(_) => format!(
            "{}: cannot read the image: decoding its {width} x {height} texels needs more than the {} Snell gives an image decoder",
            path.display(),
            crate::params::limits::gib(budget)
        ),
        e => fail(&e),
    })?;
    let float = matches!(
        img.color(),
        image::ColorType::Rgb32F | image::ColorType::Rgba32F
    );
    let grey = matches!(
        img.color(),
        image::ColorType::L8
            | image::ColorType::L16
            | image::ColorType::La8
            | image::ColorType::La16
    );
    // float images (Radiance HDR) are linear; integer ones sRGB unless raw
    let decode = |v: f32| if float || raw { v } else { srgb_to_linear(v) };
    let values: Vec<f32> = if grey {
        img.to_luma32f()
            .into_raw()
            .into_iter()
            .map(decode)
            .collect()
    } else {
        img.to_rgb32f().into_raw().into_iter().map(decode).collect()
    };
    Ok(Texels {
        width,
        height,
        channels: if grey { 1 } else { 3 },
        values,
    })
}

/// A decoder's message without the Rust structure some print (the `png` crate says `while
/// decoding ChunkType { type: IHDR, critical: true, ... } chunk`): the chunk's name stays.
fn tidy_decoder_message(message: &str) -> String {
    let mut out = message.to_owned();
    while let Some(start) = out.find("ChunkType {") {
        let end = out[start..].find('}').map_or(out.len(), |e| start + e + 1);
        let name = out[start..end]
            .split("type: ")
            .nth(1)
            .and_then(|t| t.split([',', ' ', '}']).next())
            .unwrap_or("")
            .to_owned();
        out.replace_range(start..end, &format!("the {name}"));
    }
    out
}

/// Fails if `bytes_per_texel` for each of `width` x `height` texels is more memory than the
/// machine has available.
fn check_texel_memory(
    path: &Path,
    width: u32,
    height: u32,
    bytes_per_texel: u64,
) -> Result<(), String> {
    let bytes = width as u64 * height as u64 * bytes_per_texel;
    // under the fuzzer, as for MAX_DECODE_BYTES: a header of a few bytes may declare an
    // image of gigabytes, which is valid, and which the readers allocate and fill
    #[cfg(fuzzing)]
    if bytes > 4 * MAX_DECODE_BYTES {
        return Err(format!(
            "{}: over the fuzzing build's limit",
            path.display()
        ));
    }
    crate::params::limits::check_memory(
        bytes,
        &format!("{}: an image of {width} x {height} texels", path.display()),
        "use a smaller image",
    )
}

fn check_size(path: &Path, width: u32, height: u32) -> Result<(), String> {
    if width == 0 || height == 0 || width > MAX_SIDE || height > MAX_SIDE {
        return Err(format!(
            "{}: an image of {width} x {height} texels (each side must be within 1..={MAX_SIDE})",
            path.display()
        ));
    }
    Ok(())
}

/// An OpenEXR image's R, G, B channels, or its one Y (or other single) channel.
fn read_exr_texels(path: &Path) -> Result<Texels, String> {
    use exr::prelude::*;
    let fail =
        |e: &dyn std::fmt::Display| format!("{}: cannot read the EXR image: {e}", path.display());
    let meta = MetaData::read_from_file(path, false).map_err(|e| fail(&e))?;
    let header = meta.headers.first().ok_or_else(|| fail(&"no layer"))?;
    let size = header.layer_size;
    check_size(path, size.width() as u32, size.height() as u32)?;
    // every channel as 32-bit floats while reading, then up to 3 of them
    let channels = header.channels.list.len() as u64;
    check_texel_memory(
        path,
        size.width() as u32,
        size.height() as u32,
        (channels + 3) * 4,
    )?;
    let image = read()
        .no_deep_data()
        .largest_resolution_level()
        .all_channels()
        .first_valid_layer()
        .all_attributes()
        .from_file(path)
        .map_err(|e| fail(&e))?;
    let layer = &image.layer_data;
    let (w, h) = (layer.size.width(), layer.size.height());
    let channels = &layer.channel_data.list;
    let find = |name: &str| {
        channels
            .iter()
            .position(|c| c.name.to_string().eq_ignore_ascii_case(name))
    };
    let picked: Vec<usize> = match (find("R"), find("G"), find("B")) {
        (Some(r), Some(g), Some(b)) => vec![r, g, b],
        _ => match find("Y").or(if channels.len() == 1 { Some(0) } else { None }) {
            Some(y) => vec![y],
            None => return Err(fail(&"expected R, G, B channels or one Y channel")),
        },
    };
    let n = w * h;
    let mut values = vec![0.0f32; n * picked.len()];
    for (k, &c) in picked.iter().enumerate() {
        let samples = &channels[c].sample_data;
        for i in 0..n {
            values[i * picked.len() + k] = samples.value_by_flat_index(i).to_f32();
        }
    }
    Ok(Texels {
        width: w as u32,
        height: h as u32,
        channels: picked.len() as u32,
        values,
    })
}

impl Bitmap {
    pub fn from_params(p: &mut Params, cache: &mut TextureCache) -> Result<Self, SceneError> {
        let (name, loc) = match p.string(&["filename"])? {
            Some(f) => f,
            None => return Err(p.error_at_kind("a bitmap needs the parameter `filename`")),
        };
        let raw = p.boolean_or(&["raw"], false)?;
        let filter = match p.string(&["filter_type"])? {
            None => FilterType::Bilinear,
            Some((f, at)) => match f.as_str() {
                "bilinear" => FilterType::Bilinear,
                "nearest" => FilterType::Nearest,
                other => {
                    return Err(p.error(
                        &at,
                        format!("unknown filter_type `{other}` (supported: bilinear, nearest)"),
                    ))
                }
            },
        };
        let wrap = match p.string(&["wrap_mode"])? {
            None => WrapMode::Repeat,
            Some((w, at)) => match w.as_str() {
                "repeat" => WrapMode::Repeat,
                "mirror" => WrapMode::Mirror,
                "clamp" => WrapMode::Clamp,
                other => {
                    return Err(p.error(
                        &at,
                        format!("unknown wrap_mode `{other}` (supported: repeat, mirror, clamp)"),
                    ))
                }
            },
        };
        let to_uv = UvTransform::from_params(p)?;
        let path = p.sources.resolve(&loc, &name)?;
        let texels = cache.load(&path, raw).map_err(|e| p.error(&loc, e))?;
        Ok(Bitmap {
            texels,
            filter,
            wrap,
            to_uv,
        })
    }

    /// The texel (i, j), wrapped.
    #[inline]
    fn texel(&self, i: i64, j: i64) -> Vec3 {
        let t = &*self.texels;
        let x = self.wrap.wrap(i, t.width as i64) as usize;
        let y = self.wrap.wrap(j, t.height as i64) as usize;
        let k = (y * t.width as usize + x) * t.channels as usize;
        if t.channels == 1 {
            Vec3::splat(t.values[k])
        } else {
            Vec3::new(t.values[k], t.values[k + 1], t.values[k + 2])
        }
    }

    /// The four texels around `st` (texel units) and the fractional position among them.
    #[inline]
    fn corners(&self, st: Vec2) -> ([Vec3; 4], Vec2) {
        let base = st.floor();
        let f = st - base;
        let (i, j) = (base.x as i64, base.y as i64);
        (
            [
                self.texel(i, j),
                self.texel(i + 1, j),
                self.texel(i, j + 1),
                self.texel(i + 1, j + 1),
            ],
            f,
        )
    }

    /// (u, v) in texel units, for bilinear filtering: texel centres at integers.
    #[inline]
    fn texel_position(&self, uv: Vec2) -> Vec2 {
        let t = &*self.texels;
        self.to_uv.apply(uv) * Vec2::new(t.width as f32, t.height as f32) - 0.5
    }

    #[inline]
    pub fn eval(&self, uv: Vec2) -> Vec3 {
        if !uv.is_finite() {
            return Vec3::ZERO;
        }
        match self.filter {
            FilterType::Nearest => {
                let t = &*self.texels;
                let st = self.to_uv.apply(uv) * Vec2::new(t.width as f32, t.height as f32);
                self.texel(st.x.floor() as i64, st.y.floor() as i64)
            }
            FilterType::Bilinear => {
                let ([a, b, c, d], f) = self.corners(self.texel_position(uv));
                a.lerp(b, f.x).lerp(c.lerp(d, f.x), f.y)
            }
        }
    }

    #[inline]
    pub fn eval_1(&self, uv: Vec2) -> f32 {
        let c = self.eval(uv);
        if self.texels.channels == 1 {
            c.x
        } else {
            super::luminance(c)
        }
    }

    /// The gradient of [`Bitmap::eval_1`] in (u, v): that of the bilinear interpolant (zero for
    /// nearest filtering, whose value is flat within each texel).
    #[inline]
    pub fn eval_1_grad(&self, uv: Vec2) -> Vec2 {
        if self.filter == FilterType::Nearest || !uv.is_finite() {
            return Vec2::ZERO;
        }
        let one = |c: Vec3| {
            if self.texels.channels == 1 {
                c.x
            } else {
                super::luminance(c)
            }
        };
        let ([a, b, c, d], f) = self.corners(self.texel_position(uv));
        let (a, b, c, d) = (one(a), one(b), one(c), one(d));
        let t = &*self.texels;
        // d/ds and d/dt of the interpolant, in texel units, then by the chain rule to (u, v)
        let ds = ((b - a) * (1.0 - f.y) + (d - c) * f.y) * t.width as f32;
        let dt = ((c - a) * (1.0 - f.x) + (d - b) * f.x) * t.height as f32;
        let [[su, sv], [tu, tv]] = self.to_uv.jacobian();
        Vec2::new(ds * su + dt * tu, ds * sv + dt * tv)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A 2 x 2 one-channel image: 0 1 / 2 3.
    fn small(filter: FilterType, wrap: WrapMode) -> Bitmap {
        Bitmap {
            texels: Arc::new(Texels {
                width: 2,
                height: 2,
                channels: 1,
                values: vec![0.0, 1.0, 2.0, 3.0],
            }),
            filter,
            wrap,
            to_uv: UvTransform::IDENTITY,
        }
    }

    #[test]
    fn texel_centres_give_texels_exactly() {
        for wrap in [WrapMode::Repeat, WrapMode::Mirror, WrapMode::Clamp] {
            for filter in [FilterType::Bilinear, FilterType::Nearest] {
                let b = small(filter, wrap);
                for (uv, v) in [
                    ((0.25, 0.25), 0.0),
                    ((0.75, 0.25), 1.0),
                    ((0.25, 0.75), 2.0),
                    ((0.75, 0.75), 3.0),
                ] {
                    assert_eq!(
                        b.eval_1(Vec2::new(uv.0, uv.1)),
                        v,
                        "{filter:?} {wrap:?} {uv:?}"
                    );
                }
            }
        }
    }

    /// Between texel centres, bilinear weights; across the edge, each wrap mode's neighbour.
    #[test]
    fn bilinear_weights_and_wrap_modes() {
        let b = small(FilterType::Bilinear, WrapMode::Clamp);
        assert!((b.eval_1(Vec2::new(0.5, 0.5)) - 1.5).abs() < 1e-6);
        assert!((b.eval_1(Vec2::new(0.375, 0.25)) - 0.25).abs() < 1e-6);
        // u = 0: halfway between texel -1 and texel 0 of the top row
        let at_edge = |wrap| small(FilterType::Bilinear, wrap).eval_1(Vec2::new(0.0, 0.25));
        assert!((at_edge(WrapMode::Clamp) - 0.0).abs() < 1e-6); // texel -1 = texel 0
        assert!((at_edge(WrapMode::Repeat) - 0.5).abs() < 1e-6); // texel -1 = texel 1
        assert!((at_edge(WrapMode::Mirror) - 0.0).abs() < 1e-6); // texel -1 = texel 0
                                                                 // nearest, beyond the image: u = 1.25 is texel 2
        let far = |wrap| small(FilterType::Nearest, wrap).eval_1(Vec2::new(1.25, 0.25));
        assert_eq!(far(WrapMode::Repeat), 0.0);
        assert_eq!(far(WrapMode::Mirror), 1.0);
        assert_eq!(far(WrapMode::Clamp), 1.0);
        assert_eq!(
            small(FilterType::Nearest, WrapMode::Mirror).eval_1(Vec2::new(1.75, 0.25)),
            0.0
        );
    }

    #[test]
    fn wrap_indices() {
        let n = 4;
        let got: Vec<i64> = (-5..9).map(|i| WrapMode::Mirror.wrap(i, n)).collect();
        assert_eq!(got, vec![3, 3, 2, 1, 0, 0, 1, 2, 3, 3, 2, 1, 0, 0]);
        let got: Vec<i64> = (-5..9).map(|i| WrapMode::Repeat.wrap(i, n)).collect();
        assert_eq!(got, vec![3, 0, 1, 2, 3, 0, 1, 2, 3, 0, 1, 2, 3, 0]);
    }

    /// An OpenEXR texel that is infinite or NaN is refused, naming the file and the texel; a
    /// finite one (negative and huge included, as Mitsuba reads them) is kept.
    #[test]
    fn non_finite_texels_are_refused() {
        let dir = std::env::temp_dir().join(format!("snell-bitmap-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        for (name, bad, expected) in [
            (
                "inf.exr",
                f32::INFINITY,
                Some("texel (1, 2) (from the top left) holds inf"),
            ),
            (
                "nan.exr",
                f32::NAN,
                Some("texel (1, 2) (from the top left) holds NaN"),
            ),
            ("finite.exr", -3.0e38, None),
        ] {
            let path = dir.join(name);
            exr::prelude::write_rgb_file(&path, 3, 4, |x, y| {
                let v = if (x, y) == (1, 2) { bad } else { 0.5 };
                (0.5f32, v, 0.5f32)
            })
            .unwrap();
            let got = read_image(&path, false);
            match expected {
                Some(message) => {
                    let e = got.unwrap_err();
                    assert!(
                        e.starts_with(&path.display().to_string()) && e.contains(message),
                        "{e}"
                    );
                }
                None => assert_eq!(got.unwrap().values[(2 * 3 + 1) * 3 + 1], -3.0e38),
            }
        }
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn decoder_messages_lose_their_debug_dumps() {
        let png = "Format error decoding Png: CRC error: expected 0x0 have 0x26930929 while decoding ChunkType { type: IHDR, critical: true, private: false, reserved: false, safecopy: false } chunk.";
        assert_eq!(
            tidy_decoder_message(png),
            "Format error decoding Png: CRC error: expected 0x0 have 0x26930929 while decoding the IHDR chunk."
        );
        assert_eq!(tidy_decoder_message("plain"), "plain");
        assert_eq!(tidy_decoder_message("a ChunkType { type: "), "a the ");
    }

    /// The sRGB decoding against the standard's formula at its break point and a few values.
    #[test]
    fn srgb_decoding_is_the_standards() {
        assert_eq!(srgb_to_linear(0.0), 0.0);
        assert!((srgb_to_linear(1.0) - 1.0).abs() < 1e-6);
        assert!((srgb_to_linear(0.04045) - 0.04045 / 12.92).abs() < 1e-9);
        // 128/255 encodes 0.2158605 (IEC 61966-2-1)
        assert!((srgb_to_linear(128.0 / 255.0) - 0.215_860_5).abs() < 1e-6);
        assert!((srgb_to_linear(0.5) - 0.214_041_14).abs() < 1e-6);
    }

    /// The gradient of the bilinear interpolant: d/du of 0 1 / 2 3 is 1 per texel, 2 per
    /// unit of u; d/dv is 4.
    #[test]
    fn gradient_of_the_interpolant() {
        let b = small(FilterType::Bilinear, WrapMode::Clamp);
        let g = b.eval_1_grad(Vec2::new(0.5, 0.5));
        assert!((g - Vec2::new(2.0, 4.0)).length() < 1e-5, "{g}");
    }
}
