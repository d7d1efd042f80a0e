//! Part files: the exact sums of a range of samples of a render, in a multi-layer OpenEXR
//! file, with what identifies the render in its header. A render farm's shards write them
//! (`snell render --shard K/N`), `snell merge` adds them up, and a checkpoint is one
//! (`--checkpoint`, `--resume`): one format for both (issues #19 and #20).
//!
//! Layout: one EXR layer per layer of the render (`sums0`, `sums1`, ...: one, or an `aov`
//! integrator's several), placed at its region of the image (its data window: the rendered
//! window and, for splatted samples, a border), each 128-bit sum of a pixel stored as four
//! 32-bit unsigned channels `NAME.0` (lowest bits) to `NAME.3` ([`SumKind::names`]), ZIP
//! compressed. The header's attributes (the file's shared attributes, named `snell.*`) hold
//! the [`Job`], the sample range, the rendered window and the output channels.
//!
//! Reading checks everything before it allocates: the file is a regular file, its header is
//! read first, and the pixels it declares must fit in the image it names and in what the file's
//! size can hold (deflate expands at most 1032 to 1, so the declared samples are at most 1100
//! times the file's bytes); a truncated file or one that is not a part is an error naming it.

use super::{FilmSums, OutputChannels, SumKind};
use crate::sampling::PixelFilter;
use std::ops::Range;
use std::path::{Path, PathBuf};

/// What identifies a render: parts of the same job merge; any difference is refused.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Job {
    /// Snell's version (`CARGO_PKG_VERSION`): parts of different builds do not merge.
    pub version: String,
    /// The hash of the scene file and of every file it reads
    /// ([`crate::params::inputs::hash_files`]).
    pub scene: String,
    /// The render settings, but for the samples per pixel and the crop of a shard.
    pub settings: String,
    pub seed: u64,
    /// Samples per pixel of the whole render.
    pub spp: u32,
    /// The image's size.
    pub width: u32,
    pub height: u32,
    /// The rendered window of the image (the scene's crop window, or all of it), which the
    /// parts' windows must tile.
    pub window: [u32; 4],
}

impl Job {
    /// The first field in which two jobs differ, with both values, if they do.
    pub fn difference(&self, other: &Job) -> Option<String> {
        let fields: [(&str, String, String); 8] = [
            ("Snell version", self.version.clone(), other.version.clone()),
            (
                "scene files (hash)",
                self.scene.clone(),
                other.scene.clone(),
            ),
            (
                "render settings",
                self.settings.clone(),
                other.settings.clone(),
            ),
            ("seed", self.seed.to_string(), other.seed.to_string()),
            (
                "samples per pixel",
                self.spp.to_string(),
                other.spp.to_string(),
            ),
            (
                "image width",
                self.width.to_string(),
                other.width.to_string(),
            ),
            (
                "image height",
                self.height.to_string(),
                other.height.to_string(),
            ),
            (
                "rendered window",
                format!("{:?}", self.window),
                format!("{:?}", other.window),
            ),
        ];
        fields
            .into_iter()
            .find(|(_, a, b)| a != b)
            .map(|(name, a, b)| match name {
                "render settings" => format!("render settings: {}", first_difference(&a, &b)),
                _ => format!("{name}: {a} against {b}"),
            })
    }
}

/// Where two descriptions of render settings first differ, as `name: value against value`
/// (the descriptions are long lists of `name: value` fields, and only one may differ).
fn first_difference(a: &str, b: &str) -> String {
    let fields = |s: &str| -> Vec<String> {
        s.split([',', '{', '}'])
            .map(|f| f.trim().to_owned())
            .filter(|f| !f.is_empty())
            .collect()
    };
    let (fa, fb) = (fields(a), fields(b));
    let at = (0..fa.len().max(fb.len()))
        .find(|&i| fa.get(i) != fb.get(i))
        .unwrap_or(0);
    let (x, y) = (
        fa.get(at).map_or("nothing", |s| s),
        fb.get(at).map_or("nothing", |s| s),
    );
    // the field's name from the first one, the other's value alone
    let value_b = y.split_once(": ").map_or(y, |(_, v)| v);
    format!("{x} against {value_b}")
}

/// A range of samples of a window of a render: its sums and what they belong to.
#[derive(Clone, Debug, PartialEq)]
pub struct Part {
    pub job: Job,
    /// The sample indices summed (of every pixel of the window).
    pub samples: Range<u32>,
    /// The window whose pixels' samples these are (a crop of the job's window, or all of it).
    pub window: [u32; 4],
    pub channels: OutputChannels,
    pub layers: Vec<FilmSums>,
}

/// Channels of a part layer: four 32-bit words per sum.
const WORDS: usize = 4;

fn attr(name: &str) -> exr::prelude::Text {
    exr::prelude::Text::new_or_panic(name)
}

fn text(value: &str) -> Result<exr::meta::attribute::AttributeValue, String> {
    exr::prelude::Text::new_or_none(value)
        .map(exr::meta::attribute::AttributeValue::Text)
        .ok_or_else(|| format!("`{value}` is not Latin-1 text, which an EXR attribute holds"))
}

impl Part {
    /// Writes the part to `path` (any file name; the caller makes it atomic).
    pub fn write(&self, path: &Path) -> Result<(), String> {
        use exr::meta::attribute::AttributeValue;
        use exr::prelude::{
            AnyChannel, AnyChannels, Blocks, Compression, Encoding, FlatSamples, Image as ExrImage,
            ImageAttributes, IntegerBounds, Layer, LayerAttributes, LineOrder, SmallVec, Vec2,
            WritableImage,
        };
        let j = &self.job;
        let mut attributes = ImageAttributes::new(IntegerBounds::new(
            Vec2(0, 0),
            Vec2(j.width as usize, j.height as usize),
        ));
        let join = |v: &[u32]| v.iter().map(u32::to_string).collect::<Vec<_>>().join(" ");
        for (name, value) in [
            ("snell.part", "1".to_owned()),
            ("snell.version", j.version.clone()),
            ("snell.scene", j.scene.clone()),
            ("snell.settings", j.settings.clone()),
            ("snell.seed", j.seed.to_string()),
            ("snell.spp", j.spp.to_string()),
            ("snell.image", join(&[j.width, j.height])),
            ("snell.job_window", join(&j.window)),
            ("snell.window", join(&self.window)),
            (
                "snell.samples",
                join(&[self.samples.start, self.samples.end]),
            ),
        ] {
            attributes.other.insert(attr(name), text(&value)?);
        }
        let lines = self
            .channels
            .to_lines()
            .iter()
            .map(|l| exr::prelude::Text::new_or_none(l).ok_or_else(|| format!("channel `{l}`")))
            .collect::<Result<Vec<_>, _>>()?;
        attributes
            .other
            .insert(attr("snell.channels"), AttributeValue::TextVector(lines));
        let encoding = Encoding {
            compression: Compression::ZIP16,
            blocks: Blocks::ScanLines,
            line_order: LineOrder::Increasing,
        };
        let mut layers = Vec::with_capacity(self.layers.len());
        for (i, sums) in self.layers.iter().enumerate() {
            let q = sums.kind.quantities();
            let pixels = sums.width as usize * sums.height as usize;
            let mut list: SmallVec<[AnyChannel<FlatSamples>; 4]> = SmallVec::new();
            for (k, name) in sums.kind.names().iter().enumerate() {
                for word in 0..WORDS {
                    let values: Vec<u32> = (0..pixels)
                        .map(|p| (sums.values()[p * q + k] >> (32 * word)) as u32)
                        .collect();
                    list.push(AnyChannel::new(
                        format!("{name}.{word}").as_str(),
                        FlatSamples::U32(values),
                    ));
                }
            }
            let mut la = LayerAttributes::named(format!("sums{i}").as_str());
            la.layer_position = Vec2(sums.x0, sums.y0);
            la.other.insert(attr("snell.kind"), text(sums.kind.name())?);
            layers.push(Layer::new(
                (sums.width as usize, sums.height as usize),
                la,
                encoding,
                AnyChannels::sort(list),
            ));
        }
        ExrImage::from_layers(attributes, layers)
            .write()
            .to_file(path)
            .map_err(|e| format!("{}: cannot write the part: {e}", path.display()))
    }

    /// Reads the part at `path`, checking its header before reading its pixels.
    pub fn read(path: &Path) -> Result<Part, String> {
        use exr::meta::attribute::AttributeValue;
        use exr::prelude::{FlatSamples, ReadChannels, ReadLayers};
        let fail = |why: String| format!("{}: {why}", path.display());
        let not_part = |why: &str| fail(format!("not a Snell part file ({why})"));
        let file = crate::params::limits::open_regular(path)
            .map_err(|e| fail(format!("cannot read it: {e}")))?;
        let len = crate::params::limits::regular_file_len(&file, u64::MAX)
            .map_err(|e| fail(format!("cannot read it: {e}")))?;
        drop(file);
        let meta = exr::meta::MetaData::read_from_file(path, false)
            .map_err(|e| fail(format!("not a readable OpenEXR file: {e}")))?;
        let Some(first) = meta.headers.first() else {
            return Err(not_part("no layers"));
        };
        // custom attributes written as the file's come back as the first layer's own
        let find = |name: &str| {
            first
                .shared_attributes
                .other
                .get(&attr(name))
                .or_else(|| first.own_attributes.other.get(&attr(name)))
        };
        let get = |name: &str| -> Result<String, String> {
            match find(name) {
                Some(AttributeValue::Text(t)) => Ok(t.to_string()),
                _ => Err(not_part(&format!("no `{name}` attribute"))),
            }
        };
        let numbers = |name: &str, n: usize| -> Result<Vec<u64>, String> {
            let v: Vec<u64> = get(name)?
                .split(' ')
                .map(str::parse)
                .collect::<Result<_, _>>()
                .map_err(|_| not_part(&format!("`{name}` is not {n} numbers")))?;
            if v.len() != n {
                return Err(not_part(&format!("`{name}` is not {n} numbers")));
            }
            Ok(v)
        };
        if get("snell.part")? != "1" {
            return Err(not_part("an unknown part format version"));
        }
        let u32s = |name: &str, n: usize| -> Result<Vec<u32>, String> {
            numbers(name, n)?
                .into_iter()
                .map(|v| u32::try_from(v).map_err(|_| not_part(&format!("`{name}` out of range"))))
                .collect()
        };
        let image = u32s("snell.image", 2)?;
        let job_window = u32s("snell.job_window", 4)?;
        let window = u32s("snell.window", 4)?;
        let samples = u32s("snell.samples", 2)?;
        let job = Job {
            version: get("snell.version")?,
            scene: get("snell.scene")?,
            settings: get("snell.settings")?,
            seed: get("snell.seed")?
                .parse()
                .map_err(|_| not_part("`snell.seed` is not a number"))?,
            spp: u32s("snell.spp", 1)?[0],
            width: image[0],
            height: image[1],
            window: [job_window[0], job_window[1], job_window[2], job_window[3]],
        };
        let inside = |w: &[u32], outer: [u32; 4]| {
            w[2] > 0
                && w[3] > 0
                && w[0] >= outer[0]
                && w[1] >= outer[1]
                && w[0] as u64 + w[2] as u64 <= outer[0] as u64 + outer[2] as u64
                && w[1] as u64 + w[3] as u64 <= outer[1] as u64 + outer[3] as u64
        };
        use crate::params::limits::{MAX_IMAGE_PIXELS, MAX_IMAGE_SIDE};
        if job.width == 0
            || job.height == 0
            || job.width > MAX_IMAGE_SIDE
            || job.height > MAX_IMAGE_SIDE
            || job.width as u64 * job.height as u64 > MAX_IMAGE_PIXELS
            || !inside(&job_window, [0, 0, job.width, job.height])
            || !inside(&window, job.window)
            || samples[0] > samples[1]
            || samples[1] > job.spp
        {
            return Err(not_part(
                "its image, windows or sample range do not fit together",
            ));
        }
        // every layer inside the image, and no more samples than the file can hold
        let mut declared = 0u64;
        for h in meta.headers.iter() {
            let (x, y) = (
                h.own_attributes.layer_position.0,
                h.own_attributes.layer_position.1,
            );
            let (w, hh) = (h.layer_size.0 as u64, h.layer_size.1 as u64);
            if x < 0
                || y < 0
                || x as u64 + w > job.width as u64
                || y as u64 + hh > job.height as u64
            {
                return Err(not_part("a layer lies outside the image"));
            }
            declared = declared.saturating_add(w * hh * h.channels.list.len() as u64 * 4);
        }
        if declared > len.saturating_mul(1100) {
            return Err(fail(format!(
                "truncated or corrupt: it declares {declared} bytes of sums in a file of {len} bytes"
            )));
        }
        let lines = match find("snell.channels") {
            Some(AttributeValue::TextVector(v)) => {
                v.iter().map(|t| t.to_string()).collect::<Vec<_>>()
            }
            _ => return Err(not_part("no `snell.channels` attribute")),
        };
        let channels = OutputChannels::from_lines(&lines, meta.headers.len())
            .ok_or_else(|| not_part("its `snell.channels` attribute is malformed"))?;
        let exr_image = exr::prelude::read()
            .no_deep_data()
            .largest_resolution_level()
            .all_channels()
            .all_layers()
            .all_attributes()
            .from_file(path)
            .map_err(|e| fail(format!("truncated or corrupt part: {e}")))?;
        let mut layers = Vec::new();
        for (i, layer) in exr_image.layer_data.iter().enumerate() {
            let name = layer.attributes.layer_name.as_ref().map(|t| t.to_string());
            if name.as_deref() != Some(format!("sums{i}").as_str()) {
                return Err(not_part(&format!("layer {i} is not `sums{i}`")));
            }
            let kind = match layer.attributes.other.get(&attr("snell.kind")) {
                Some(AttributeValue::Text(t)) => SumKind::from_name(&t.to_string()),
                _ => None,
            }
            .ok_or_else(|| not_part(&format!("layer {i} has no known `snell.kind`")))?;
            let (w, h) = (layer.size.0, layer.size.1);
            let pixels = w * h;
            let q = kind.quantities();
            let mut values = vec![0i128; pixels * q];
            for (k, qname) in kind.names().iter().enumerate() {
                for word in 0..WORDS {
                    let cname = format!("{qname}.{word}");
                    let channel = layer
                        .channel_data
                        .list
                        .iter()
                        .find(|c| c.name.to_string() == cname)
                        .ok_or_else(|| not_part(&format!("layer {i} has no channel {cname}")))?;
                    let FlatSamples::U32(data) = &channel.sample_data else {
                        return Err(not_part(&format!("channel {cname} is not 32-bit integers")));
                    };
                    if data.len() != pixels {
                        return Err(not_part(&format!("channel {cname} has the wrong size")));
                    }
                    for (p, &v) in data.iter().enumerate() {
                        values[p * q + k] |= ((v as u128) << (32 * word)) as i128;
                    }
                }
            }
            let position = layer.attributes.layer_position;
            // the filter is not needed to add or develop sums; a resumed render splats into
            // sums of its own and adds these
            let sums = FilmSums::from_values(
                kind,
                [position.0, position.1],
                [w as u32, h as u32],
                PixelFilter::Box,
                values,
            )
            .ok_or_else(|| not_part("a layer of the wrong size"))?;
            layers.push(sums);
        }
        Ok(Part {
            job,
            samples: samples[0]..samples[1],
            window: [window[0], window[1], window[2], window[3]],
            channels,
            layers,
        })
    }
}

/// The sums of a whole render merged from parts: every window's samples `0..spp` exactly
/// once, and the windows tiling the job's window.
#[derive(Debug)]
pub struct Merged {
    pub job: Job,
    pub channels: OutputChannels,
    /// One per layer, over the whole image.
    pub layers: Vec<FilmSums>,
}

/// Merges `parts` (each with the path it was read from, for messages), refusing parts of
/// different jobs or layouts, a window whose samples are missing or held twice, and windows
/// that overlap or leave part of the job's window out.
pub fn merge(parts: &[(PathBuf, Part)]) -> Result<Merged, String> {
    let mut merger = Merger::default();
    for (path, part) in parts {
        merger.add(path, part)?;
    }
    merger.finish()
}

/// Reads and merges the part files at `paths` one at a time, so that memory holds the running
/// sums and one part, whatever their number (as [`merge`]).
pub fn merge_files(paths: &[PathBuf]) -> Result<Merged, String> {
    let mut merger = Merger::default();
    for path in paths {
        let part = Part::read(path)?;
        merger.add(path, &part)?;
    }
    merger.finish()
}

/// The running sums of a merge, and what each part held (for the checks at the end).
#[derive(Default)]
struct Merger {
    /// The first part, without its sums.
    first: Option<(PathBuf, Part)>,
    /// Each part's path, window and samples.
    seen: Vec<(PathBuf, [u32; 4], Range<u32>)>,
    /// One per layer, over the whole image (every part's sums lie in it).
    layers: Vec<FilmSums>,
}

impl Merger {
    fn add(&mut self, path: &Path, part: &Part) -> Result<(), String> {
        let layout = |p: &Part| p.layers.iter().map(|l| l.kind).collect::<Vec<_>>();
        match &self.first {
            Some((first_path, first)) => {
                if let Some(d) = first.job.difference(&part.job) {
                    return Err(format!(
                        "{} and {} are parts of different jobs ({d})",
                        first_path.display(),
                        path.display()
                    ));
                }
                if part.channels != first.channels || layout(part) != layout(first) {
                    return Err(format!(
                        "{} and {} have different layers",
                        first_path.display(),
                        path.display()
                    ));
                }
            }
            None => {
                let (w, h) = (part.job.width, part.job.height);
                self.layers = part
                    .layers
                    .iter()
                    .map(|l| FilmSums::new(l.kind, 0, 0, w, h, PixelFilter::Box))
                    .collect();
                // the first part's description, with its sums' kinds (empty sums) for the
                // layout check, but none of its sums
                let first = Part {
                    layers: part
                        .layers
                        .iter()
                        .map(|l| FilmSums::new(l.kind, 0, 0, 0, 0, PixelFilter::Box))
                        .collect(),
                    job: part.job.clone(),
                    samples: part.samples.clone(),
                    window: part.window,
                    channels: part.channels.clone(),
                };
                self.first = Some((path.to_owned(), first));
            }
        }
        for (sums, layer) in self.layers.iter_mut().zip(&part.layers) {
            sums.add(layer);
        }
        self.seen
            .push((path.to_owned(), part.window, part.samples.clone()));
        Ok(())
    }

    fn finish(self) -> Result<Merged, String> {
        let Some((_, first)) = self.first else {
            return Err("no parts to merge".to_owned());
        };
        // each window's ranges, in order, must be 0..spp exactly
        let mut windows: Vec<[u32; 4]> = self.seen.iter().map(|(_, w, _)| *w).collect();
        windows.sort_unstable();
        windows.dedup();
        let spp = first.job.spp;
        for w in &windows {
            let mut ranges: Vec<(&Path, &Range<u32>)> = self
                .seen
                .iter()
                .filter(|(_, pw, _)| pw == w)
                .map(|(path, _, r)| (path.as_path(), r))
                .filter(|(_, r)| !r.is_empty())
                .collect();
            ranges.sort_by_key(|(_, r)| (r.start, r.end));
            let mut next = 0u32;
            let mut previous: Option<&Path> = None;
            for (path, r) in ranges {
                if r.start < next {
                    return Err(format!(
                        "{} and {} both hold samples {}..{} of window {w:?}",
                        previous
                            .map(|p| p.display().to_string())
                            .unwrap_or_default(),
                        path.display(),
                        r.start,
                        next.min(r.end)
                    ));
                }
                if r.start > next {
                    return Err(format!(
                        "samples {next}..{} of window {w:?} are in no part (a shard is missing)",
                        r.start
                    ));
                }
                next = r.end;
                previous = Some(path);
            }
            if next < spp {
                return Err(format!(
                    "samples {next}..{spp} of window {w:?} are in no part (a shard is missing, or a render was interrupted: resume it)"
                ));
            }
        }
        // the windows tile the job's window: disjoint, and as many pixels
        let area = |w: &[u32; 4]| w[2] as u64 * w[3] as u64;
        for (i, a) in windows.iter().enumerate() {
            for b in &windows[i + 1..] {
                let apart = a[0] + a[2] <= b[0]
                    || b[0] + b[2] <= a[0]
                    || a[1] + a[3] <= b[1]
                    || b[1] + b[3] <= a[1];
                if !apart {
                    return Err(format!("the crop windows {a:?} and {b:?} overlap"));
                }
            }
        }
        let covered: u64 = windows.iter().map(area).sum();
        if covered != area(&first.job.window) {
            return Err(format!(
                "the parts' windows cover {covered} of the {} pixels of the window {:?}: a crop is missing",
                area(&first.job.window),
                first.job.window
            ));
        }
        Ok(Merged {
            job: first.job.clone(),
            channels: first.channels.clone(),
            layers: self.layers,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec3;

    /// Render settings that differ are named by their first differing field, not dumped.
    #[test]
    fn settings_differences_name_the_field() {
        let a = "RenderSettings { image: ImageSettings { width: 8, height: 4, spp: 2 }, max_depth: Some(5) }";
        let b = "RenderSettings { image: ImageSettings { width: 16, height: 4, spp: 2 }, max_depth: Some(5) }";
        assert_eq!(first_difference(a, b), "width: 8 against 16");
        let c = "RenderSettings { image: ImageSettings { width: 8, height: 4, spp: 2 }, max_depth: Some(6) }";
        assert_eq!(first_difference(a, c), "max_depth: Some(5) against Some(6)");
        let (mut ja, mut jb) = (job(), job());
        (ja.settings, jb.settings) = (a.into(), b.into());
        assert_eq!(
            ja.difference(&jb).unwrap(),
            "render settings: width: 8 against 16"
        );
    }

    fn job() -> Job {
        Job {
            version: "0.1.0".into(),
            scene: "0123456789abcdef".into(),
            settings: "settings".into(),
            seed: 7,
            spp: 8,
            width: 6,
            height: 4,
            window: [0, 0, 6, 4],
        }
    }

    fn part(samples: Range<u32>, window: [u32; 4]) -> Part {
        let mut sums = FilmSums::new(
            SumKind::Weighted,
            window[0] as i32,
            window[1] as i32,
            window[2],
            window[3],
            PixelFilter::Gaussian { stddev: 0.5 },
        );
        for s in samples.clone() {
            sums.splat(
                (window[0] as f32 + 0.3 * s as f32, 1.5),
                Vec3::new(s as f32, -1e-9, 1e12),
            );
        }
        Part {
            job: job(),
            samples,
            window,
            channels: OutputChannels::rgb(),
            layers: vec![sums],
        }
    }

    fn dir() -> PathBuf {
        let d = std::env::temp_dir().join(format!("snell-part-test-{}", std::process::id()));
        std::fs::create_dir_all(&d).unwrap();
        d
    }

    /// A part comes back from its file exactly, negative and huge sums included.
    #[test]
    fn round_trip() {
        let p = part(0..8, [0, 0, 6, 4]);
        let path = dir().join("round.exr");
        p.write(&path).unwrap();
        let back = Part::read(&path).unwrap();
        assert_eq!(back.layers[0].values(), p.layers[0].values());
        assert_eq!(back.job, p.job);
        assert_eq!(back.samples, p.samples);
        assert_eq!(back.channels, p.channels);
        // truncated: an error, not a panic
        let bytes = std::fs::read(&path).unwrap();
        for cut in [bytes.len() / 2, bytes.len() - 1, 10] {
            let t = dir().join("truncated.exr");
            std::fs::write(&t, &bytes[..cut]).unwrap();
            let e = Part::read(&t).unwrap_err();
            assert!(e.contains("truncated.exr"), "{e}");
        }
    }

    /// Merging needs every sample of every window once, and one job.
    #[test]
    fn merge_refuses_what_does_not_add_up() {
        let named = |ps: Vec<Part>| -> Vec<(PathBuf, Part)> {
            ps.into_iter()
                .enumerate()
                .map(|(i, p)| (PathBuf::from(format!("part_{i}.exr")), p))
                .collect()
        };
        let whole = part(0..8, [0, 0, 6, 4]);
        let two = named(vec![part(0..3, [0, 0, 6, 4]), part(3..8, [0, 0, 6, 4])]);
        let merged = merge(&two).unwrap();
        assert_eq!(merged.layers[0].values(), whole.layers[0].values());
        let e = merge(&named(vec![part(0..3, [0, 0, 6, 4])])).unwrap_err();
        assert!(e.contains("samples 3..8"), "{e}");
        let e = merge(&named(vec![
            part(0..5, [0, 0, 6, 4]),
            part(3..8, [0, 0, 6, 4]),
        ]))
        .unwrap_err();
        assert!(e.contains("both hold samples 3..5"), "{e}");
        let e = merge(&named(vec![
            part(0..3, [0, 0, 6, 4]),
            part(4..8, [0, 0, 6, 4]),
        ]))
        .unwrap_err();
        assert!(
            e.contains("samples 3..4") && e.contains("in no part"),
            "{e}"
        );
        let mut other = part(3..8, [0, 0, 6, 4]);
        other.job.seed = 8;
        let e = merge(&named(vec![part(0..3, [0, 0, 6, 4]), other])).unwrap_err();
        assert!(
            e.contains("different jobs") && e.contains("seed: 7 against 8"),
            "{e}"
        );
        let e = merge(&named(vec![part(0..8, [0, 0, 3, 4])])).unwrap_err();
        assert!(e.contains("a crop is missing"), "{e}");
        let e = merge(&named(vec![
            part(0..8, [0, 0, 4, 4]),
            part(0..8, [3, 0, 3, 4]),
        ]))
        .unwrap_err();
        assert!(e.contains("overlap"), "{e}");
        assert!(merge(&named(vec![
            part(0..8, [0, 0, 3, 4]),
            part(0..8, [3, 0, 3, 4])
        ]))
        .is_ok());
    }
}
