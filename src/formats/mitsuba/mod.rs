//! Mitsuba 3 XML scenes, read as they are into the same [`Scene`] as the TOML format.
//!
//! The conventions followed are those of `../shared/reference/mitsuba-semantics.md`: the
//! camera's x axis points left, `diffuse` and area lights are one-sided, `rectangle` is
//! [-1, 1]^2 in z = 0 with normal +z, `cube` is [-1, 1]^3 with outward faces, transforms apply
//! in document order, `max_depth` counts path segments.
//!
//! Nothing is ignored silently: an unknown plugin, an unknown parameter or one that Snell does
//! not implement is an error with file, line and column that names what is supported, unless
//! `lenient` turns it into a warning.
//!
//! Shapes, BSDFs, emitters and integrators are read into the parameters of [`crate::params`]
//! (`properties::plugin_params`) and build themselves from them, as from a TOML scene; what is
//! read here is Mitsuba's own: the nesting of `<bsdf>` and `<emitter>` in `<shape>`, `<ref>`,
//! the `twosided` wrapper, and the sensor with its film, filter and sampler.
//!
//! | element | plugins |
//! | --- | --- |
//! | `<shape>` | `obj`, `ply`, `serialized`, `rectangle`, `cube`, `sphere`, `disk`, `cylinder`, `shapegroup`, `instance`; Snell's `plane`, `triangle`, `quad`, `box`, `mesh` |
//! | `<bsdf>` | `diffuse`, `twosided`, `conductor`, `dielectric`; Snell's `phong`, `mirror`, `glass` |
//! | `<emitter>` | `point`, `area` (inside a shape), `constant`, `directional`, `spot`, `projector`, `envmap` |
//! | `<sensor>` | `perspective`, `orthographic`, `thinlens`, with `<film type="hdrfilm">`, `<rfilter>` `box`/`tent`/`gaussian`/`mitchell`/`catmullrom`/`lanczos` (splatted as Mitsuba's), `<sampler>` `independent`/`stratified`/`ldsampler` (as `sobol`) |
//! | `<integrator>` | `path`, `direct`, `ptracer`, `aov` (with nested integrators), `moment` (its nested integrator's image); Snell's `whitted` |

mod document;
mod properties;
mod spectrum;
mod transform;

pub use spectrum::spectrum_to_rgb;

use self::document::{read_document, Document, Element};
use self::properties::{canonical_name, plugin_params};
use crate::camera::{CameraFrame, FovAxis, Projection};
use crate::formats::{LoadedScene, SceneError};
use crate::integrators::aov::NestedIntegrator;
use crate::integrators::{AovIntegrator, Integrator, PathSettings};
use crate::lights::{light_from_params, AreaLight, Emitter};
use crate::materials::composite::{self, Built};
use crate::materials::{Bsdf, Diffuse, Material};
use crate::params::limits::MAX_FILTER_RADIUS;
use crate::params::{Param, Params, Value};
use crate::sampling::{PixelFilter, SamplerKind};
use crate::scene::Scene;
use crate::settings::{ImageSettings, RenderSettings};
use crate::shapes::{Instance, ShapeGroup, Shapes, INSTANCING_KINDS};
use crate::textures::{Texture, TextureCache};
use glam::{Mat4, Vec3};
use std::collections::HashMap;
use std::path::Path;

type Result<T> = std::result::Result<T, SceneError>;

/// How to read a Mitsuba scene.
#[derive(Clone, Debug, Default)]
pub struct MitsubaOptions {
    /// `-D name=value`: values for `$name`, winning over the file's `<default>`s.
    pub defines: Vec<(String, String)>,
    /// Unsupported parameters become warnings instead of errors.
    pub lenient: bool,
}

/// Reads the Mitsuba 3 scene at `path`; returns it with the warnings to show.
pub fn load_mitsuba(path: &Path, options: &MitsubaOptions) -> Result<LoadedScene> {
    let doc = read_document(path, &options.defines)?;
    let mut b = Builder {
        doc: &doc,
        textures: TextureCache::default(),
        lenient: options.lenient,
        warnings: Vec::new(),
        materials: Vec::new(),
        material_of: HashMap::new(),
        shapes: Shapes::default(),
        lights: Vec::new(),
        group_of: HashMap::new(),
        in_group: false,
    };
    let mut camera = None;
    let mut image = ImageSettings {
        filter: PixelFilter::Box,
        sampler: SamplerKind::Independent,
        ..ImageSettings::default()
    };
    let mut integrator = Integrator::Path(PathSettings::default());
    let mut integrator_loc = None;
    for e in &doc.root.children {
        match e.tag.as_str() {
            "integrator" => {
                integrator = b.integrator(e)?;
                integrator_loc = Some(&e.loc);
            }
            "sensor" => {
                if camera.is_some() {
                    // Mitsuba loads every sensor and renders the first by default
                    // (`mi.render(scene, sensor=0)`): this one is checked, then set aside
                    let mut unused = image;
                    b.sensor(e, &mut unused)?;
                    let note = doc.sources.error(
                        &e.loc,
                        "a second <sensor>: Snell renders the first, as Mitsuba renders sensor 0 by default",
                    );
                    b.warnings.push(format!("warning: {note}"));
                    continue;
                }
                camera = Some(b.sensor(e, &mut image)?);
            }
            "shape" => b.shape(e)?,
            "emitter" => b.emitter(e)?,
            // named BSDFs and textures are built where they are referred to
            "bsdf" | "texture" if e.attr("id").is_some() => {}
            other => {
                let err = doc.sources.error(
                    &e.loc,
                    format!("unsupported element <{other}> in <scene> (supported: integrator, sensor, shape, bsdf, texture, emitter, default, include, path)"),
                );
                if b.lenient {
                    b.warnings
                        .push(format!("warning: {err} (ignored: --lenient)"));
                } else {
                    return Err(err);
                }
            }
        }
    }
    let camera = camera.ok_or_else(|| {
        doc.sources
            .error(&doc.root.loc, "the scene needs a <sensor>")
    })?;
    crate::textures::mesh_attribute::check_shapes(&b.materials, &b.shapes, &doc.sources)?;
    let scene = Scene::new(camera, b.materials, b.lights, b.shapes);
    let settings = RenderSettings { image, integrator };
    if let (Some(loc), Err(why)) = (integrator_loc, crate::render::check(&scene, &settings)) {
        return Err(doc.sources.error(loc, why));
    }
    Ok(LoadedScene {
        scene,
        settings,
        warnings: b.warnings,
    })
}

struct Builder<'a> {
    doc: &'a Document,
    /// The images the scene's textures have read.
    textures: TextureCache,
    lenient: bool,
    warnings: Vec<String>,
    materials: Vec<Material>,
    /// Material index of each BSDF element already built, by its position.
    material_of: HashMap<(usize, usize), u32>,
    shapes: Shapes,
    /// The lights that are not shapes, in the document's order.
    lights: Vec<Emitter>,
    /// Index in `shapes.groups` of each shapegroup element already built, by its position.
    group_of: HashMap<(usize, usize), u32>,
    /// Whether the shapes being read belong to a shapegroup.
    in_group: bool,
}

impl<'a> Builder<'a> {
    /// The parameters of the plugin `e` of `family`, one of `kinds`, with no nested objects
    /// allowed.
    fn plugin(
        &mut self,
        e: &'a Element,
        family: &'static str,
        kinds: &[&str],
    ) -> Result<Params<'a>> {
        let (p, objects) = plugin_params(self.doc, e, family)?;
        if !kinds.contains(&p.kind.as_str()) {
            return Err(p.unknown_kind(kinds));
        }
        for o in objects {
            self.unsupported_object(e, o)?;
        }
        Ok(p)
    }

    /// A nested object that `e` does not take: an error, or a warning when lenient.
    fn unsupported_object(&mut self, e: &Element, o: &Element) -> Result<()> {
        let kind = e.attr("type").map_or("", |a| a.value.as_str());
        let err = self.doc.sources.error(
            &o.loc,
            format!("unsupported <{}> in <{} type=\"{kind}\">", o.tag, e.tag),
        );
        if self.lenient {
            self.warnings
                .push(format!("warning: {err} (ignored: --lenient)"));
            Ok(())
        } else {
            Err(err)
        }
    }

    fn integrator(&mut self, e: &'a Element) -> Result<Integrator> {
        match e.attr("type").map(|t| t.value.as_str()) {
            Some("moment") => return self.moment(e),
            Some("aov") => return self.aov(e),
            _ => {}
        }
        let mut p = self.plugin(e, "integrator", &[Integrator::KINDS, &["moment"]].concat())?;
        let integrator = Integrator::from_params(&mut p)?;
        p.finish(self.lenient, &mut self.warnings)?;
        Ok(integrator)
    }

    /// Mitsuba's `aov` integrator (src/integrators/aov.cpp) with its nested integrators, each
    /// named by its `name` attribute or, unnamed, `_arg_N` (N counting the unnamed children,
    /// as Mitsuba 3.9.1 names them: path, direct name="dd", direct gave `_arg_0`, `dd`, `_arg_1`).
    /// A nested `aov` is not supported.
    fn aov(&mut self, e: &'a Element) -> Result<Integrator> {
        let (mut p, objects) = plugin_params(self.doc, e, "integrator")?;
        p.also_takes("<integrator>");
        let mut nested = Vec::new();
        let mut unnamed = 0;
        for o in objects {
            if o.tag != "integrator" {
                self.unsupported_object(e, o)?;
                continue;
            }
            if o.attr("type").is_some_and(|t| t.value == "aov") {
                return Err(p.error(
                    &o.loc,
                    "an aov integrator cannot nest another aov integrator",
                ));
            }
            let name = match o.attr("name") {
                Some(a) => a.value.clone(),
                None => {
                    unnamed += 1;
                    format!("_arg_{}", unnamed - 1)
                }
            };
            if nested.iter().any(|n: &NestedIntegrator| n.name == name) {
                return Err(p.error(
                    &o.loc,
                    format!("a nested integrator called `{name}` is written twice"),
                ));
            }
            let integrator = self.integrator(o)?;
            nested.push(NestedIntegrator { name, integrator });
        }
        let aov = AovIntegrator::from_params(&mut p, nested)?;
        p.finish(self.lenient, &mut self.warnings)?;
        Ok(Integrator::Aov(Box::new(aov)))
    }

    /// Mitsuba's `moment` wrapper (src/integrators/moment.cpp): the image of its one nested
    /// integrator. Mitsuba also writes each nested integrator's second moment as extra
    /// channels (`m2_*`); Snell does not, and says so.
    fn moment(&mut self, e: &'a Element) -> Result<Integrator> {
        let (mut p, objects) = plugin_params(self.doc, e, "integrator")?;
        let nested = self.nested(e, &mut p, objects, &["integrator"])?;
        let Some(inner) = nested.get("integrator") else {
            return Err(p.error_at_kind("moment needs a nested <integrator>"));
        };
        let integrator = self.integrator(inner)?;
        p.finish(self.lenient, &mut self.warnings)?;
        let note = self.doc.sources.error(
            &e.loc,
            "the moment integrator renders its nested integrator; the second moment (Mitsuba's m2_* channels) is not written",
        );
        self.warnings.push(format!("warning: {note}"));
        Ok(integrator)
    }

    /// The nested objects of `e` by tag: at most one of each of `tags` (the others are not
    /// taken).
    fn nested(
        &mut self,
        e: &'a Element,
        p: &mut Params,
        objects: Vec<&'a Element>,
        tags: &[&str],
    ) -> Result<HashMap<String, &'a Element>> {
        let mut found = HashMap::new();
        for tag in tags {
            p.also_takes(&format!("<{tag}>"));
        }
        for o in objects {
            if !tags.contains(&o.tag.as_str()) {
                self.unsupported_object(e, o)?;
                continue;
            }
            if found.insert(o.tag.clone(), o).is_some() {
                return Err(p.error(&o.loc, format!("only one <{}> is allowed here", o.tag)));
            }
        }
        Ok(found)
    }

    /// A whole number of `p` in [0, max], `default` if not given.
    fn count(p: &mut Params, name: &str, default: i64, max: i64) -> Result<i64> {
        let loc = p.loc_of(&[name]);
        let v = p.integer(&[name])?.unwrap_or(default);
        if v < 0 || v > max {
            return Err(p.error(
                &loc.unwrap_or_else(|| p.kind_loc.clone()),
                format!("{name} must lie between 0 and {max}, not {v}"),
            ));
        }
        Ok(v)
    }

    fn sensor(&mut self, e: &'a Element, image: &mut ImageSettings) -> Result<CameraFrame> {
        let (mut p, objects) = plugin_params(self.doc, e, "sensor")?;
        let kinds = ["perspective", "orthographic", "thinlens"];
        if !kinds.contains(&p.kind.as_str()) {
            return Err(p.unknown_kind(&kinds));
        }
        let nested = self.nested(e, &mut p, objects, &["film", "sampler"])?;
        // the film first: the field of view of a focal length depends on its aspect
        if let Some(film) = nested.get("film") {
            self.film(film, image)?;
        }
        if let Some(sampler) = nested.get("sampler") {
            self.sampler(sampler, image)?;
        }
        let orthographic = p.kind == "orthographic";
        let (fov, fov_axis) = if orthographic {
            (90.0, FovAxis::X)
        } else {
            Self::field_of_view(&mut p, e)?
        };
        let near_clip = p.float_or(&["near_clip"], 0.01)?;
        let far_clip = p.float_or(&["far_clip"], 1e4)?;
        if !(near_clip >= 0.0 && far_clip > near_clip) {
            return Err(p.error(&e.loc, "the clip planes need 0 <= near_clip < far_clip"));
        }
        let projection = match p.kind.as_str() {
            "thinlens" => {
                let radius_loc = p.loc_of(&["aperture_radius"]);
                let aperture_radius = p.non_negative_or(&["aperture_radius"], 0.0)?;
                if radius_loc.is_none() {
                    return Err(p.error_at_kind("a thinlens sensor needs an aperture_radius"));
                }
                // Mitsuba's default: the far clip plane
                let focus_distance = p.positive_or(&["focus_distance"], far_clip)?;
                Projection::ThinLens {
                    aperture_radius,
                    focus_distance,
                }
            }
            _ => Projection::Perspective,
        };
        let principal_point_offset = if p.kind == "perspective" {
            (
                p.float_or(&["principal_point_offset_x"], 0.0)?,
                p.float_or(&["principal_point_offset_y"], 0.0)?,
            )
        } else {
            (0.0, 0.0)
        };
        let m = p.transform(&["to_world"])?.unwrap_or(Mat4::IDENTITY);
        let axes = [m.x_axis, m.y_axis, m.z_axis].map(|a| a.truncate());
        let [left, up, forward] = axes.map(|a| a.normalize_or_zero());
        if left == Vec3::ZERO || up == Vec3::ZERO || forward == Vec3::ZERO {
            return Err(p.error(&e.loc, "the sensor's to_world is degenerate"));
        }
        // the orthographic film's extent is the transform's scale (Mitsuba 3.9.1
        // src/sensors/orthographic.cpp: the film is [-1, 1] x [-1/aspect, 1/aspect] in camera
        // space)
        let projection = if orthographic {
            Projection::Orthographic {
                scale: Vec3::from(axes.map(|a| a.length())),
            }
        } else {
            projection
        };
        p.finish(self.lenient, &mut self.warnings)?;
        Ok(CameraFrame {
            eye: m.w_axis.truncate(),
            forward,
            // Mitsuba's camera +x points left: the image's right is -x
            right: -left,
            up,
            fov,
            fov_axis,
            near_clip,
            far_clip,
            projection,
            principal_point_offset,
        })
    }

    /// The field of view of a perspective or thin lens sensor: `fov` along `fov_axis`, or
    /// `focal_length` (default `50mm`) on a 36 x 24 mm film, which Mitsuba turns into a
    /// diagonal field of view (Mitsuba 3.9.1 src/render/sensor.cpp `parse_fov`).
    fn field_of_view(p: &mut Params, e: &Element) -> Result<(f32, FovAxis)> {
        if p.has(&["fov"]) && p.has(&["focal_length"]) {
            return Err(p.error(
                &e.loc,
                "give either a field of view (fov) or a focal length (focal_length), not both",
            ));
        }
        if let Some(loc) = p.loc_of(&["focal_length"]) {
            if p.has(&["fov_axis"]) {
                return Err(p.error(&loc, "fov_axis applies to fov only, not to focal_length"));
            }
        }
        if !p.has(&["fov"]) {
            let (text, loc) = match p.string(&["focal_length"])? {
                Some((t, loc)) => (t, Some(loc)),
                None => ("50mm".to_string(), None),
            };
            let number = text.trim().strip_suffix("mm").unwrap_or(text.trim());
            let f = match number.trim().parse::<f32>() {
                Ok(f) if f > 0.0 && f.is_finite() => f,
                _ => {
                    return Err(p.error(
                        &loc.unwrap_or_else(|| e.loc.clone()),
                        format!("focal_length must be a length in mm greater than 0, like \"50mm\", not `{text}`"),
                    ))
                }
            };
            let diagonal = (36.0f32 * 36.0 + 24.0 * 24.0).sqrt();
            let fov = 2.0 * (diagonal / (2.0 * f)).atan().to_degrees();
            return Ok((fov, FovAxis::Diagonal));
        }
        let fov = p.float_or(&["fov"], 39.597755)?;
        if !(fov > 0.0 && fov < 180.0) {
            return Err(p.error(
                &p.loc_of(&["fov"]).unwrap_or_else(|| e.loc.clone()),
                format!("fov must be between 0 and 180 degrees, not {fov}"),
            ));
        }
        let fov_axis = match p.string(&["fov_axis"])? {
            None => FovAxis::X,
            Some((axis, loc)) => match axis.as_str() {
                "x" => FovAxis::X,
                "y" => FovAxis::Y,
                "diagonal" => FovAxis::Diagonal,
                "smaller" => FovAxis::Smaller,
                "larger" => FovAxis::Larger,
                other => {
                    return Err(p.error(
                        &loc,
                        format!(
                        "unknown fov_axis `{other}` (supported: x, y, diagonal, smaller, larger)"
                    ),
                    ))
                }
            },
        };
        Ok((fov, fov_axis))
    }

    fn film(&mut self, e: &'a Element, image: &mut ImageSettings) -> Result<()> {
        let (mut p, objects) = plugin_params(self.doc, e, "film")?;
        if p.kind != "hdrfilm" {
            return Err(p.unknown_kind(&["hdrfilm"]));
        }
        let nested = self.nested(e, &mut p, objects, &["rfilter"])?;
        let max = u32::MAX as i64;
        let width = Self::count(&mut p, "width", 768, max)?;
        let height = Self::count(&mut p, "height", 576, max)?;
        if width == 0 || height == 0 {
            return Err(p.error(&e.loc, "the film needs a width and height of at least 1"));
        }
        image.width = width as u32;
        image.height = height as u32;
        let cx = Self::count(&mut p, "crop_offset_x", 0, max)?;
        let cy = Self::count(&mut p, "crop_offset_y", 0, max)?;
        let cw = Self::count(&mut p, "crop_width", (width - cx).max(0), max)?;
        let ch = Self::count(&mut p, "crop_height", (height - cy).max(0), max)?;
        if cw == 0 || ch == 0 || cx + cw > width || cy + ch > height {
            return Err(p.error(
                &e.loc,
                "the crop window must lie inside the film and not be empty",
            ));
        }
        image.crop = ((cx, cy, cw, ch) != (0, 0, width, height))
            .then_some([cx as u32, cy as u32, cw as u32, ch as u32]);
        if let Some(message) = image.size_error() {
            return Err(p.error(&e.loc, message));
        }
        // The output format is chosen by the output file's extension; these describe Mitsuba's
        // own file and change no pixel value; a value Mitsuba 3.9.1's hdrfilm refuses is an
        // error here too (src/films/hdrfilm.cpp, compared in lower case)
        for (name, allowed) in [
            (
                "pixel_format",
                &["luminance", "luminance_alpha", "rgb", "rgba", "xyz", "xyza"][..],
            ),
            ("component_format", &["float16", "float32", "uint32"][..]),
            ("file_format", &["openexr", "exr", "rgbe", "pfm"][..]),
        ] {
            if let Some((value, loc)) = p.string(&[name])? {
                if !allowed.contains(&value.to_ascii_lowercase().as_str()) {
                    return Err(p.error(
                        &loc,
                        format!(
                            "unknown {name} `{value}` (supported: {})",
                            allowed.join(", ")
                        ),
                    ));
                }
            }
        }
        image.filter = match nested.get("rfilter") {
            Some(f) => self.rfilter(f)?,
            None => PixelFilter::Gaussian { stddev: 0.5 },
        };
        p.finish(self.lenient, &mut self.warnings)
    }

    fn rfilter(&mut self, e: &'a Element) -> Result<PixelFilter> {
        let kinds = [
            "box",
            "tent",
            "gaussian",
            "mitchell",
            "catmullrom",
            "lanczos",
        ];
        let mut p = self.plugin(e, "rfilter", &kinds)?;
        let filter = match p.kind.as_str() {
            "tent" => PixelFilter::Tent {
                radius: p.positive_at_most_or(
                    &["radius"],
                    1.0,
                    MAX_FILTER_RADIUS,
                    "pixels: Snell's widest filter",
                )?,
            },
            // the Gaussian reaches 4 stddev
            "gaussian" => PixelFilter::Gaussian {
                stddev: p.positive_at_most_or(
                    &["stddev"],
                    0.5,
                    MAX_FILTER_RADIUS / 4.0,
                    "pixels: the filter reaches 4 stddev, and Snell's widest is 16",
                )?,
            },
            // Mitsuba 3.9.1 src/rfilters/mitchell.cpp and catmullrom.cpp
            "mitchell" => PixelFilter::Mitchell {
                b: p.float_or(&["B", "b"], 1.0 / 3.0)?,
                c: p.float_or(&["C", "c"], 1.0 / 3.0)?,
            },
            "catmullrom" => PixelFilter::Mitchell { b: 0.0, c: 0.5 },
            "lanczos" => {
                let loc = p.loc_of(&["lobes"]);
                let lobes = p.integer(&["lobes"])?.unwrap_or(3);
                if !(1..=16).contains(&lobes) {
                    return Err(p.error(
                        &loc.unwrap_or_else(|| e.loc.clone()),
                        format!("lobes must lie between 1 and 16, not {lobes}"),
                    ));
                }
                PixelFilter::Lanczos {
                    lobes: lobes as u32,
                }
            }
            _ => PixelFilter::Box,
        };
        p.finish(self.lenient, &mut self.warnings)?;
        Ok(filter)
    }

    fn sampler(&mut self, e: &'a Element, image: &mut ImageSettings) -> Result<()> {
        let mut p = self.plugin(e, "sampler", &["independent", "stratified", "ldsampler"])?;
        image.sampler = match p.kind.as_str() {
            "stratified" => {
                if p.boolean(&["jitter"])? == Some(false) {
                    return Err(p.error(
                        &e.loc,
                        "stratified sampling without jitter is not supported",
                    ));
                }
                SamplerKind::Stratified
            }
            // a scrambled (0,2)-sequence, as Mitsuba's own is
            "ldsampler" => SamplerKind::Sobol,
            _ => SamplerKind::Independent,
        };
        let loc = p.loc_of(&["sample_count"]);
        let spp = p.integer(&["sample_count"])?.unwrap_or(4);
        if !(1..=u32::MAX as i64).contains(&spp) {
            return Err(p.error(
                &loc.unwrap_or_else(|| e.loc.clone()),
                format!(
                    "sample_count must lie between 1 and {}, not {spp}",
                    u32::MAX
                ),
            ));
        }
        image.spp = spp as u32;
        image.seed = Self::count(&mut p, "seed", 0, i64::MAX)? as u64;
        p.finish(self.lenient, &mut self.warnings)
    }

    /// The material of a BSDF element (cached, so shapes that share a BSDF share it).
    fn material(&mut self, e: &'a Element) -> Result<u32> {
        let key = (e.loc.file, e.loc.span.start);
        if let Some(&m) = self.material_of.get(&key) {
            return Ok(m);
        }
        let built = self.bsdf(e)?;
        let two_sided = built.two_sided;
        let m = self.add_material(Material {
            emission_two_sided: false,
            ..Material::made_of(built, two_sided)
        });
        self.material_of.insert(key, m);
        Ok(m)
    }

    fn add_material(&mut self, m: Material) -> u32 {
        self.materials.push(m);
        (self.materials.len() - 1) as u32
    }

    /// The name a nested object is given in `e`: its own `name`, or that of the `<ref>` that
    /// brought it.
    fn nested_name(e: &Element, o: &Element) -> Option<String> {
        if let Some(n) = o.attr("name") {
            return Some(canonical_name(&n.value));
        }
        let id = o.attr("id")?;
        e.children
            .iter()
            .filter(|c| c.tag == "ref")
            .find(|c| c.attr("id").is_some_and(|i| i.value == id.value))
            .and_then(|c| c.attr("name"))
            .map(|n| canonical_name(&n.value))
    }

    /// The texture element `o`.
    fn texture(&mut self, o: &'a Element) -> Result<Texture> {
        let (mut p, objects) = plugin_params(self.doc, o, "texture")?;
        if !Texture::KINDS.contains(&p.kind.as_str()) {
            return Err(p.unknown_kind(Texture::KINDS));
        }
        for n in objects {
            self.unsupported_object(o, n)?;
        }
        let t = Texture::from_params(&mut p, &mut self.textures)?;
        p.finish(self.lenient, &mut self.warnings)?;
        Ok(t)
    }

    /// The nested `<texture>`s of `e` as texture-valued parameters of `p` (by the name each
    /// is given), and its other nested objects.
    fn textures_as_params(
        &mut self,
        e: &'a Element,
        p: &mut Params<'a>,
        objects: Vec<&'a Element>,
    ) -> Result<Vec<&'a Element>> {
        let mut rest = Vec::new();
        for o in objects {
            if o.tag != "texture" {
                rest.push(o);
                continue;
            }
            let Some(name) = Self::nested_name(e, o) else {
                return Err(p.error(
                    &o.loc,
                    "a nested <texture> needs a name attribute (the parameter it gives)",
                ));
            };
            let t = self.texture(o)?;
            p.push(Param {
                name,
                value: Value::Texture(t),
                loc: o.loc.clone(),
                name_loc: o.loc.clone(),
            });
        }
        Ok(rest)
    }

    /// A BSDF element: the kinds of [`Bsdf`], with textures, and Mitsuba's wrappers
    /// (`twosided`, `mask`, `blendbsdf`, `normalmap`, `bumpmap`: [`crate::materials::composite`]).
    fn bsdf(&mut self, e: &'a Element) -> Result<Built> {
        let (mut p, objects) = plugin_params(self.doc, e, "bsdf")?;
        let objects = self.textures_as_params(e, &mut p, objects)?;
        use composite::WRAPPERS;
        if !Bsdf::KINDS.contains(&p.kind.as_str()) && !WRAPPERS.contains(&p.kind.as_str()) {
            return Err(p.unknown_kind(&[Bsdf::KINDS, WRAPPERS].concat()));
        }
        let mut inner = Vec::new();
        for o in objects {
            if o.tag == "bsdf" && WRAPPERS.contains(&p.kind.as_str()) {
                inner.push(o);
            } else {
                self.unsupported_object(e, o)?;
            }
        }
        let wanted = composite::inner_count(&p.kind, inner.len());
        if inner.len() != wanted {
            return Err(p.error_at_kind(composite::inner_count_message(&p.kind, "nested <bsdf>")));
        }
        let mut built = Vec::new();
        for o in &inner {
            built.push((self.bsdf(o)?, o.loc.clone()));
        }
        let result = Built::from_params(&mut p, built)?;
        p.finish(self.lenient, &mut self.warnings)?;
        Ok(result)
    }

    fn shape(&mut self, e: &'a Element) -> Result<()> {
        let (mut p, objects) = plugin_params(self.doc, e, "shape")?;
        if INSTANCING_KINDS.contains(&p.kind.as_str()) {
            if self.in_group {
                // Mitsuba 3.9.1 src/render/shapegroup.cpp: "Nested instancing is not permitted"
                return Err(p.error_at_kind(format!(
                    "a shapegroup cannot hold a {} (nested instancing is not permitted)",
                    p.kind
                )));
            }
            if p.kind == "shapegroup" {
                return self.group(e).map(|_| ());
            }
            return self.instance(p, objects);
        }
        if !crate::shapes::KINDS.contains(&p.kind.as_str()) {
            return Err(p.unknown_kind(&[crate::shapes::KINDS, INSTANCING_KINDS].concat()));
        }
        p.also_takes("<bsdf>");
        p.also_takes("<emitter>");
        let (mut bsdf, mut emitter) = (None, None);
        for o in objects {
            let slot = match o.tag.as_str() {
                "bsdf" => &mut bsdf,
                "emitter" => &mut emitter,
                _ => {
                    self.unsupported_object(e, o)?;
                    continue;
                }
            };
            if slot.is_some() {
                return Err(p.error(&o.loc, format!("only one <{}> is allowed here", o.tag)));
            }
            *slot = Some(o);
        }
        let mut material = match bsdf {
            Some(b) => self.material(b)?,
            // Mitsuba: a shape without a BSDF is diffuse with reflectance 0.5, but black if
            // it is an emitter (Mitsuba 3.9.1 src/render/shape.cpp, the Shape constructor;
            // measured: a Mitsuba render of a scene whose light has an explicit black BSDF
            // equals the one without, to 0.01%, and a grey light surface made Snell 0.6%
            // brighter than Mitsuba in rough_metals.xml)
            None => {
                let reflectance = if emitter.is_some() { 0.0 } else { 0.5 };
                self.add_material(Material::one_sided(Bsdf::Diffuse(Diffuse {
                    reflectance: Vec3::splat(reflectance),
                })))
            }
        };
        if let Some(em) = emitter {
            if self.in_group {
                // Mitsuba 3.9.1 src/render/shapegroup.cpp: "Instancing of emitters is not
                // supported"
                return Err(self.doc.sources.error(
                    &em.loc,
                    "a shape in a shapegroup cannot be an emitter (instancing of emitters is not supported)",
                ));
            }
            let (mut ep, objects) = plugin_params(self.doc, em, "emitter")?;
            if ep.kind != "area" {
                return Err(ep.unknown_kind(&["area"]));
            }
            for o in self.textures_as_params(em, &mut ep, objects)? {
                self.unsupported_object(em, o)?;
            }
            let (radiance, texture) = AreaLight::radiance_from_params(&mut ep)?;
            ep.finish(self.lenient, &mut self.warnings)?;
            let mut m = self.materials[material as usize].clone();
            m.emission = radiance;
            m.emission_texture = texture;
            material = self.add_material(m);
        }
        self.shapes
            .add_from_params(&mut p, material, &mut self.warnings)?;
        p.finish(self.lenient, &mut self.warnings)
    }

    /// The shapegroup element `e`, built the first time it is met (where it is written, or
    /// where an instance refers to it first): its index in `shapes.groups`.
    fn group(&mut self, e: &'a Element) -> Result<u32> {
        let key = (e.loc.file, e.loc.span.start);
        if let Some(&g) = self.group_of.get(&key) {
            return Ok(g);
        }
        let (mut p, objects) = plugin_params(self.doc, e, "shape")?;
        p.also_takes("<shape>");
        let outer = std::mem::take(&mut self.shapes);
        self.in_group = true;
        let mut read = Ok(());
        for o in objects {
            read = if o.tag == "shape" {
                self.shape(o)
            } else {
                self.unsupported_object(e, o)
            };
            if read.is_err() {
                break;
            }
        }
        self.in_group = false;
        let inner = std::mem::replace(&mut self.shapes, outer);
        read?;
        let name = e.attr("id").map_or_else(String::new, |a| a.value.clone());
        let group = ShapeGroup::new(name, inner).map_err(|m| p.error_at_kind(m))?;
        p.finish(self.lenient, &mut self.warnings)?;
        self.shapes.groups.push(group);
        let g = (self.shapes.groups.len() - 1) as u32;
        self.group_of.insert(key, g);
        Ok(g)
    }

    /// Mitsuba's `instance`: the shapegroup it refers to, placed by its `to_world`, which
    /// must be invertible.
    fn instance(&mut self, mut p: Params<'a>, objects: Vec<&'a Element>) -> Result<()> {
        p.also_takes("<ref> to a shapegroup");
        let mut group = None;
        for o in objects {
            let is_group =
                o.tag == "shape" && o.attr("type").is_some_and(|t| t.value == "shapegroup");
            if !is_group {
                return Err(p.error(
                    &o.loc,
                    format!(
                        "an instance takes a <ref> to a shapegroup, not a <{}>",
                        o.tag
                    ),
                ));
            }
            if group.is_some() {
                return Err(p.error(&o.loc, "an instance refers to one shapegroup only"));
            }
            group = Some(self.group(o)?);
        }
        let Some(group) = group else {
            return Err(p.error_at_kind("an instance needs a <ref id=\"...\"/> to a shapegroup"));
        };
        let loc = p
            .loc_of(&["to_world"])
            .unwrap_or_else(|| p.kind_loc.clone());
        let to_world = p.to_world()?;
        let instance = Instance::new(group, &to_world).ok_or_else(|| {
            p.error(
                &loc,
                "the instance's to_world is singular (not invertible): rays cannot be carried into its shapegroup",
            )
        })?;
        p.finish(self.lenient, &mut self.warnings)?;
        self.shapes.instances.push(instance);
        Ok(())
    }

    fn emitter(&mut self, e: &'a Element) -> Result<()> {
        let (mut p, objects) = plugin_params(self.doc, e, "emitter")?;
        if !crate::lights::KINDS.contains(&p.kind.as_str()) {
            return Err(p.unknown_kind(crate::lights::KINDS));
        }
        // the spot's `texture` and the projector's `irradiance`
        for o in self.textures_as_params(e, &mut p, objects)? {
            self.unsupported_object(e, o)?;
        }
        let light = light_from_params(&mut p, &mut self.textures)?;
        self.lights.push(light);
        p.finish(self.lenient, &mut self.warnings)
    }
}
