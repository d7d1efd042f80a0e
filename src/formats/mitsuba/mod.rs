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
//! | element | plugins |
//! | --- | --- |
//! | `<shape>` | `obj`, `ply`, `rectangle`, `cube`, `sphere`, `disk` |
//! | `<bsdf>` | `diffuse`, `twosided`, `conductor`, `dielectric`, `phong` (extension) |
//! | `<emitter>` | `point`, `area` (inside a shape), `constant` |
//! | `<sensor>` | `perspective`, with `<film type="hdrfilm">`, `<rfilter>` `box`/`tent`/`gaussian`, `<sampler>` `independent`/`stratified`/`ldsampler` (as `sobol`) |
//! | `<integrator>` | `path`, `direct`, `whitted` (extension) |

mod document;
mod ior;
mod properties;
mod spectrum;
mod transform;

pub use spectrum::spectrum_to_rgb;

use self::document::{read_document, Document, Element};
use self::properties::Props;
use crate::camera::{CameraFrame, FovAxis};
use crate::formats::{LoadedScene, SceneError};
use crate::integrators::{Integrator, PathSettings, WhittedIntegrator};
use crate::lights::PointLight;
use crate::materials::{Bsdf, Conductor, Dielectric, Diffuse, Material, Mirror, Phong};
use crate::sampling::{PixelFilter, SamplerKind};
use crate::scene::Scene;
use crate::settings::{ImageSettings, RenderSettings};
use crate::shapes::{Disk, Shapes, Sphere, TriangleMesh};
use glam::{Mat3, Mat4, Vec3};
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
        lenient: options.lenient,
        warnings: Vec::new(),
        materials: Vec::new(),
        material_of: HashMap::new(),
        shapes: Shapes::default(),
        lights: Vec::new(),
        environment: Vec3::ZERO,
    };
    let mut camera = None;
    let mut image = ImageSettings {
        filter: PixelFilter::Box,
        sampler: SamplerKind::Independent,
        ..ImageSettings::default()
    };
    let mut integrator = Integrator::Path(PathSettings::default());
    for e in &doc.root.children {
        match e.tag.as_str() {
            "integrator" => integrator = b.integrator(e)?,
            "sensor" => {
                if camera.is_some() {
                    return Err(doc.sources.error(&e.loc, "only one <sensor> is supported"));
                }
                camera = Some(b.sensor(e, &mut image)?);
            }
            "shape" => b.shape(e)?,
            "emitter" => b.emitter(e)?,
            // named BSDFs are built where a shape refers to them
            "bsdf" if e.attr("id").is_some() => {}
            other => {
                let err = doc.sources.error(
                    &e.loc,
                    format!("unsupported element <{other}> in <scene> (supported: integrator, sensor, shape, bsdf, emitter, default, include)"),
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
    let scene = Scene::new(camera, b.environment, b.materials, b.lights, b.shapes);
    Ok(LoadedScene {
        scene,
        settings: RenderSettings { image, integrator },
        warnings: b.warnings,
    })
}

struct Builder<'a> {
    doc: &'a Document,
    lenient: bool,
    warnings: Vec<String>,
    materials: Vec<Material>,
    /// Material index of each BSDF element already built, by its position.
    material_of: HashMap<(usize, usize), u32>,
    shapes: Shapes,
    lights: Vec<PointLight>,
    environment: Vec3,
}

impl<'a> Builder<'a> {
    fn props(&self, e: &'a Element) -> Props<'a> {
        Props::new(self.doc, e, self.lenient)
    }

    fn unknown_plugin(&self, p: &Props, kind: &str, supported: &str) -> SceneError {
        let loc = p.elem.attr("type").map_or(&p.elem.loc, |a| &a.loc);
        p.error(
            loc,
            format!(
                "unknown {} plugin `{kind}` (supported: {supported})",
                p.elem.tag
            ),
        )
    }

    fn integrator(&mut self, e: &'a Element) -> Result<Integrator> {
        let mut p = self.props(e);
        let kind = p.plugin_type()?;
        let integrator = match kind {
            "path" => {
                let max_depth = p.integer("max_depth")?.unwrap_or(-1);
                let rr_depth = p.integer("rr_depth")?.unwrap_or(5);
                if max_depth < -1 || rr_depth < 0 {
                    return Err(p.error(
                        &e.loc,
                        "max_depth must be -1 or more and rr_depth 0 or more",
                    ));
                }
                let hide_emitters = p.boolean("hide_emitters")?.unwrap_or(false);
                p.finish(
                    &["max_depth", "rr_depth", "hide_emitters"],
                    &mut self.warnings,
                )?;
                Integrator::Path(PathSettings {
                    max_depth: max_depth as i32,
                    rr_depth: rr_depth as u32,
                    hide_emitters,
                })
            }
            "direct" => {
                for name in ["emitter_samples", "bsdf_samples", "shading_samples"] {
                    if let Some(n) = p.integer(name)? {
                        if n != 1 {
                            return Err(p.error(&e.loc, format!("{name} = {n} is not supported: Snell's direct integrator takes one emitter and one BSDF sample")));
                        }
                    }
                }
                let hide_emitters = p.boolean("hide_emitters")?.unwrap_or(false);
                p.finish(
                    &[
                        "emitter_samples",
                        "bsdf_samples",
                        "shading_samples",
                        "hide_emitters",
                    ],
                    &mut self.warnings,
                )?;
                Integrator::Direct { hide_emitters }
            }
            "whitted" => {
                let mut w = WhittedIntegrator::default();
                if let Some(d) = p.integer("max_depth")? {
                    w.max_depth = d.max(0) as u32;
                }
                if let Some(a) = p.color("ambient")? {
                    w.ambient = a;
                }
                p.finish(&["max_depth", "ambient"], &mut self.warnings)?;
                Integrator::Whitted(w)
            }
            other => return Err(self.unknown_plugin(&p, other, "path, direct, whitted")),
        };
        Ok(integrator)
    }

    fn sensor(&mut self, e: &'a Element, image: &mut ImageSettings) -> Result<CameraFrame> {
        let mut p = self.props(e);
        let kind = p.plugin_type()?;
        if kind != "perspective" {
            return Err(self.unknown_plugin(&p, kind, "perspective"));
        }
        // Mitsuba's default: a 50 mm lens on a 36 mm wide film
        let fov = p.float("fov")?.unwrap_or(39.597755);
        if !(fov > 0.0 && fov < 180.0) {
            return Err(p.error(
                &e.loc,
                format!("fov must be between 0 and 180 degrees, not {fov}"),
            ));
        }
        let fov_axis = match p.string("fov_axis")? {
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
        let near_clip = p.float_or("near_clip", 0.01)?;
        let far_clip = p.float_or("far_clip", 1e4)?;
        if !(near_clip >= 0.0 && far_clip > near_clip) {
            return Err(p.error(&e.loc, "the clip planes need 0 <= near_clip < far_clip"));
        }
        let m = p.transform("to_world")?.unwrap_or(Mat4::IDENTITY);
        let left = m.x_axis.truncate().normalize_or_zero();
        let up = m.y_axis.truncate().normalize_or_zero();
        let forward = m.z_axis.truncate().normalize_or_zero();
        if left == Vec3::ZERO || up == Vec3::ZERO || forward == Vec3::ZERO {
            return Err(p.error(&e.loc, "the sensor's to_world is degenerate"));
        }
        if let Some(film) = p.object("film")? {
            self.film(film, image)?;
        }
        if let Some(sampler) = p.object("sampler")? {
            self.sampler(sampler, image)?;
        }
        p.finish(
            &[
                "fov",
                "fov_axis",
                "near_clip",
                "far_clip",
                "to_world",
                "<film>",
                "<sampler>",
            ],
            &mut self.warnings,
        )?;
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
        })
    }

    fn film(&mut self, e: &'a Element, image: &mut ImageSettings) -> Result<()> {
        let mut p = self.props(e);
        let kind = p.plugin_type()?;
        if kind != "hdrfilm" {
            return Err(self.unknown_plugin(&p, kind, "hdrfilm"));
        }
        let dim = |p: &mut Props, name: &str, default: i64| -> Result<i64> {
            let v = p.integer(name)?.unwrap_or(default);
            if v < 0 {
                return Err(p.error(&e.loc, format!("{name} must not be negative, not {v}")));
            }
            Ok(v)
        };
        let width = dim(&mut p, "width", 768)?;
        let height = dim(&mut p, "height", 576)?;
        if width == 0 || height == 0 {
            return Err(p.error(&e.loc, "the film needs a width and height of at least 1"));
        }
        image.width = width as u32;
        image.height = height as u32;
        let cx = dim(&mut p, "crop_offset_x", 0)?;
        let cy = dim(&mut p, "crop_offset_y", 0)?;
        let cw = dim(&mut p, "crop_width", width - cx)?;
        let ch = dim(&mut p, "crop_height", height - cy)?;
        if cw == 0 || ch == 0 || cx + cw > width || cy + ch > height {
            return Err(p.error(
                &e.loc,
                "the crop window must lie inside the film and not be empty",
            ));
        }
        image.crop = ((cx, cy, cw, ch) != (0, 0, width, height))
            .then_some([cx as u32, cy as u32, cw as u32, ch as u32]);
        // The output format is chosen by the output file's extension; these describe Mitsuba's
        // own file and change no pixel value.
        for name in ["pixel_format", "component_format", "file_format"] {
            p.string(name)?;
        }
        image.filter = PixelFilter::Gaussian { stddev: 0.5 };
        if let Some(f) = p.object("rfilter")? {
            image.filter = self.rfilter(f)?;
        }
        p.finish(
            &[
                "width",
                "height",
                "crop_offset_x",
                "crop_offset_y",
                "crop_width",
                "crop_height",
                "pixel_format",
                "component_format",
                "file_format",
                "<rfilter>",
            ],
            &mut self.warnings,
        )
    }

    fn rfilter(&mut self, e: &'a Element) -> Result<PixelFilter> {
        let mut p = self.props(e);
        let filter = match p.plugin_type()? {
            "box" => PixelFilter::Box,
            "tent" => PixelFilter::Tent {
                radius: p.float_or("radius", 1.0)?,
            },
            "gaussian" => PixelFilter::Gaussian {
                stddev: p.float_or("stddev", 0.5)?,
            },
            other => return Err(self.unknown_plugin(&p, other, "box, tent, gaussian")),
        };
        let ok = match filter {
            PixelFilter::Box => true,
            PixelFilter::Tent { radius } => radius > 0.0,
            PixelFilter::Gaussian { stddev } => stddev > 0.0,
        };
        if !ok {
            return Err(p.error(&e.loc, "the filter's size must be greater than 0"));
        }
        p.finish(&["radius (tent)", "stddev (gaussian)"], &mut self.warnings)?;
        Ok(filter)
    }

    fn sampler(&mut self, e: &'a Element, image: &mut ImageSettings) -> Result<()> {
        let mut p = self.props(e);
        image.sampler = match p.plugin_type()? {
            "independent" => SamplerKind::Independent,
            "stratified" => {
                if p.boolean("jitter")? == Some(false) {
                    return Err(p.error(
                        &e.loc,
                        "stratified sampling without jitter is not supported",
                    ));
                }
                SamplerKind::Stratified
            }
            // a scrambled (0,2)-sequence, as Mitsuba's own is
            "ldsampler" => SamplerKind::Sobol,
            other => {
                return Err(self.unknown_plugin(&p, other, "independent, stratified, ldsampler"))
            }
        };
        let spp = p.integer("sample_count")?.unwrap_or(4);
        if spp < 1 {
            return Err(p.error(
                &e.loc,
                format!("sample_count must be at least 1, not {spp}"),
            ));
        }
        image.spp = spp as u32;
        image.seed = p.integer("seed")?.unwrap_or(0) as u64;
        p.finish(
            &["sample_count", "seed", "jitter (stratified)"],
            &mut self.warnings,
        )
    }

    /// The material of a BSDF element (cached, so shapes that share a BSDF share it).
    fn material(&mut self, e: &'a Element) -> Result<u32> {
        let key = (e.loc.file, e.loc.span.start);
        if let Some(&m) = self.material_of.get(&key) {
            return Ok(m);
        }
        let (bsdf, two_sided) = self.bsdf(e)?;
        let m = self.add_material(Material {
            bsdf,
            two_sided,
            emission: Vec3::ZERO,
            emission_two_sided: false,
        });
        self.material_of.insert(key, m);
        Ok(m)
    }

    fn add_material(&mut self, m: Material) -> u32 {
        self.materials.push(m);
        (self.materials.len() - 1) as u32
    }

    fn bsdf(&mut self, e: &'a Element) -> Result<(Bsdf, bool)> {
        let mut p = self.props(e);
        let kind = p.plugin_type()?;
        let out = match kind {
            "diffuse" => {
                let reflectance = p.color("reflectance")?.unwrap_or(Vec3::splat(0.5));
                self.check_fraction(&p, reflectance, "reflectance")?;
                p.finish(&["reflectance"], &mut self.warnings)?;
                (Bsdf::Diffuse(Diffuse { reflectance }), false)
            }
            "twosided" => {
                let inner = p.objects("bsdf")?;
                if inner.len() != 1 {
                    return Err(p.error(&e.loc, "twosided needs exactly one nested <bsdf> (different front and back BSDFs are not supported)"));
                }
                let (bsdf, _) = self.bsdf(inner[0])?;
                if bsdf.transmission().is_some() {
                    return Err(p.error(&inner[0].loc, "twosided cannot wrap a transmissive BSDF"));
                }
                p.finish(&["<bsdf>"], &mut self.warnings)?;
                (bsdf, true)
            }
            "conductor" => {
                let material = p.string("material")?;
                let eta = p.color("eta")?;
                let k = p.color("k")?;
                let specular = p.color("specular_reflectance")?.unwrap_or(Vec3::ONE);
                let bsdf = match (eta, k) {
                    (Some(eta), Some(k)) => Bsdf::Conductor(Conductor { eta, k, specular }),
                    (None, None) => match material {
                        None => Bsdf::Mirror(Mirror { reflectance: specular }),
                        Some((m, _)) if m == "none" => Bsdf::Mirror(Mirror { reflectance: specular }),
                        Some((m, loc)) => {
                            return Err(p.error(&loc, format!("named conductor `{m}` is not supported yet: give `eta` and `k` (or material=\"none\" for a perfect mirror)")))
                        }
                    },
                    _ => return Err(p.error(&e.loc, "a conductor needs both `eta` and `k`, or neither")),
                };
                p.finish(
                    &["material (\"none\")", "eta", "k", "specular_reflectance"],
                    &mut self.warnings,
                )?;
                (bsdf, false)
            }
            "dielectric" => {
                let int_ior = self.ior(&mut p, "int_ior", 1.5046)?;
                let ext_ior = self.ior(&mut p, "ext_ior", 1.000277)?;
                if let Some(r) = p.color("specular_reflectance")? {
                    if r != Vec3::ONE {
                        return Err(p.error(
                            &e.loc,
                            "specular_reflectance other than 1 is not supported on dielectrics",
                        ));
                    }
                }
                let tint = p.color("specular_transmittance")?.unwrap_or(Vec3::ONE);
                p.finish(
                    &["int_ior", "ext_ior", "specular_transmittance"],
                    &mut self.warnings,
                )?;
                (
                    Bsdf::Dielectric(Dielectric {
                        ior: int_ior / ext_ior,
                        tint,
                        fresnel: true,
                    }),
                    true,
                )
            }
            "phong" => {
                let diffuse = p.color("diffuse_reflectance")?.unwrap_or(Vec3::splat(0.5));
                let specular = p.color("specular_reflectance")?.unwrap_or(Vec3::splat(0.2));
                let exponent = p.float_or("exponent", 30.0)?;
                self.check_fraction(&p, diffuse, "diffuse_reflectance")?;
                self.check_fraction(&p, specular, "specular_reflectance")?;
                p.finish(
                    &["diffuse_reflectance", "specular_reflectance", "exponent"],
                    &mut self.warnings,
                )?;
                (
                    Bsdf::Phong(Phong {
                        diffuse,
                        specular,
                        exponent,
                        mirror: Vec3::ZERO,
                    }),
                    false,
                )
            }
            other => {
                return Err(self.unknown_plugin(
                    &p,
                    other,
                    "diffuse, twosided, conductor, dielectric, phong",
                ))
            }
        };
        Ok(out)
    }

    fn check_fraction(&self, p: &Props, c: Vec3, name: &str) -> Result<()> {
        if !c.is_finite() || c.min_element() < 0.0 || c.max_element() > 1.0 {
            return Err(p.error(
                &p.elem.loc,
                format!("{name} must lie in [0, 1], not {:?}", c.to_array()),
            ));
        }
        Ok(())
    }

    /// An index of refraction: a number or a name from Mitsuba's table.
    fn ior(&self, p: &mut Props, name: &str, default: f32) -> Result<f32> {
        let Some(e) = p.find(name) else {
            return Ok(default);
        };
        let a = e
            .attr("value")
            .ok_or_else(|| p.error(&e.loc, format!("`{name}` needs a value")))?;
        let v = match e.tag.as_str() {
            "float" => properties::parse_number(&a.value),
            "string" => ior::named_ior(&a.value.to_ascii_lowercase()),
            _ => None,
        };
        match v {
            Some(v) if v > 0.0 && v.is_finite() => Ok(v),
            _ => Err(p.error(
                &a.loc,
                format!(
                    "`{name}` must be a positive number or one of: {}; not `{}`",
                    ior::NAMED_IORS,
                    a.value
                ),
            )),
        }
    }

    fn shape(&mut self, e: &'a Element) -> Result<()> {
        let mut p = self.props(e);
        let kind = p.plugin_type()?;
        let to_world = p.transform("to_world")?.unwrap_or(Mat4::IDENTITY);
        let flip = p.boolean("flip_normals")?.unwrap_or(false);
        let mut material = match p.object("bsdf")? {
            Some(b) => self.material(b)?,
            None => {
                // Mitsuba: a shape without a BSDF is diffuse with reflectance 0.5
                self.add_material(Material::one_sided(Bsdf::Diffuse(Diffuse {
                    reflectance: Vec3::splat(0.5),
                })))
            }
        };
        if let Some(em) = p.object("emitter")? {
            let mut ep = self.props(em);
            let ekind = ep.plugin_type()?;
            if ekind != "area" {
                return Err(self.unknown_plugin(&ep, ekind, "area (inside a shape)"));
            }
            let radiance = ep.color("radiance")?.unwrap_or(Vec3::ONE);
            if !radiance.is_finite() || radiance.min_element() < 0.0 {
                return Err(ep.error(&em.loc, "radiance must be finite and not negative"));
            }
            ep.finish(&["radiance"], &mut self.warnings)?;
            let mut m = self.materials[material as usize];
            m.emission = radiance;
            material = self.add_material(m);
        }
        let common = ["to_world", "flip_normals", "<bsdf>", "<emitter>"];
        let mut meshes: Vec<TriangleMesh> = Vec::new();
        match kind {
            "obj" | "ply" => {
                let (file, loc) = p
                    .string("filename")?
                    .ok_or_else(|| p.error(&e.loc, format!("a {kind} shape needs a filename")))?;
                let face_normals = p.boolean("face_normals")?.unwrap_or(false);
                // texture coordinates are read by no supported plugin: flipping them changes nothing
                p.boolean("flip_tex_coords")?;
                let path = self.doc.sources.dir_of(&e.loc).join(&file);
                let loaded = crate::meshio::load_mesh(&path, material)
                    .map_err(|err| p.error(&loc, err.to_string()))?;
                if loaded.degenerate > 0 {
                    self.warnings.push(format!(
                        "warning: {}: skipped {} degenerate triangles",
                        path.display(),
                        loaded.degenerate
                    ));
                }
                for m in loaded.meshes {
                    let mut mesh = m.mesh;
                    if face_normals {
                        mesh.normals.clear();
                    }
                    meshes.push(mesh);
                }
                p.finish(
                    &[
                        &common[..],
                        &["filename", "face_normals", "flip_tex_coords"],
                    ]
                    .concat(),
                    &mut self.warnings,
                )?;
            }
            "rectangle" => {
                p.finish(&common, &mut self.warnings)?;
                meshes.push(TriangleMesh::quad(
                    Vec3::new(-1.0, -1.0, 0.0),
                    2.0 * Vec3::X,
                    2.0 * Vec3::Y,
                    material,
                ));
            }
            "cube" => {
                p.finish(&common, &mut self.warnings)?;
                meshes.push(TriangleMesh::aabox(Vec3::splat(-1.0), Vec3::ONE, material));
            }
            "sphere" => {
                let center = p.point("center")?.unwrap_or(Vec3::ZERO);
                let radius = p.float_or("radius", 1.0)?;
                if radius.is_nan() || radius <= 0.0 || !radius.is_finite() {
                    return Err(p.error(
                        &e.loc,
                        format!("radius must be greater than 0, not {radius}"),
                    ));
                }
                if flip {
                    return Err(p.error(&e.loc, "flip_normals is not supported on spheres"));
                }
                p.finish(
                    &[&common[..], &["center", "radius"]].concat(),
                    &mut self.warnings,
                )?;
                // Mitsuba: to_world * translate(center) * scale(radius); only similarity
                // transforms keep a sphere a sphere
                let lin = Mat3::from_mat4(to_world);
                let scale = lin.x_axis.length();
                let similar = (lin.transpose() * lin
                    - Mat3::from_diagonal(Vec3::splat(scale * scale)))
                .to_cols_array()
                .iter()
                .all(|v| v.abs() <= 1e-4 * scale * scale);
                if !similar {
                    return Err(p_error(
                        self.doc,
                        e,
                        "a sphere's to_world must be a rotation, uniform scale and translation",
                    ));
                }
                self.shapes.push(
                    Sphere::new(to_world.transform_point3(center), radius * scale),
                    material,
                );
                return Ok(());
            }
            "disk" => {
                p.finish(&common, &mut self.warnings)?;
                let disk = Disk::new(&to_world, flip)
                    .ok_or_else(|| p_error(self.doc, e, "the disk's to_world flattens it"))?;
                self.shapes.push(disk, material);
                return Ok(());
            }
            other => {
                return Err(self.unknown_plugin(
                    &p,
                    other,
                    "obj, ply, rectangle, cube, sphere, disk",
                ))
            }
        }
        let normal_matrix = Mat3::from_mat4(to_world).inverse().transpose();
        for mut mesh in meshes {
            for v in &mut mesh.positions {
                *v = to_world.transform_point3(*v);
            }
            for n in &mut mesh.normals {
                *n = (normal_matrix * *n).normalize_or_zero();
            }
            if flip {
                for t in &mut mesh.indices {
                    t.swap(1, 2);
                }
                for n in &mut mesh.normals {
                    *n = -*n;
                }
            }
            if mesh.positions.iter().any(|v| !v.is_finite()) {
                return Err(p_error(
                    self.doc,
                    e,
                    "the shape's vertices are not finite after its to_world",
                ));
            }
            self.shapes.meshes.push(mesh);
        }
        Ok(())
    }

    fn emitter(&mut self, e: &'a Element) -> Result<()> {
        let mut p = self.props(e);
        match p.plugin_type()? {
            "point" => {
                let position = match (p.point("position")?, p.transform("to_world")?) {
                    (Some(pos), None) => pos,
                    (None, Some(m)) => m.transform_point3(Vec3::ZERO),
                    (None, None) => Vec3::ZERO,
                    (Some(_), Some(_)) => {
                        return Err(p.error(
                            &e.loc,
                            "give a point light either a position or a to_world, not both",
                        ))
                    }
                };
                let intensity = p.color("intensity")?.unwrap_or(Vec3::ONE);
                if !intensity.is_finite() || intensity.min_element() < 0.0 {
                    return Err(p.error(&e.loc, "intensity must be finite and not negative"));
                }
                p.finish(&["position", "to_world", "intensity"], &mut self.warnings)?;
                self.lights.push(PointLight {
                    position,
                    intensity,
                });
            }
            "constant" => {
                let radiance = p.color("radiance")?.unwrap_or(Vec3::ONE);
                if !radiance.is_finite() || radiance.min_element() < 0.0 {
                    return Err(p.error(&e.loc, "radiance must be finite and not negative"));
                }
                p.finish(&["radiance"], &mut self.warnings)?;
                self.environment += radiance;
            }
            "area" => {
                return Err(p.error(
                    &e.loc,
                    "an area emitter must be inside the <shape> that emits",
                ))
            }
            other => {
                return Err(self.unknown_plugin(
                    &p,
                    other,
                    "point, constant, area (inside a shape)",
                ))
            }
        }
        Ok(())
    }
}

fn p_error(doc: &Document, e: &Element, message: &str) -> SceneError {
    doc.sources.error(&e.loc, message)
}
