//! Snell's own scene format: TOML, documented with an example of every element in
//! `docs/scene-format.md`.
//!
//! The file is read by serde into plain structs that keep the position of every value
//! (`toml::Spanned`), then checked and turned into a [`Scene`]. Every problem is reported at
//! the value it is about: unknown keys, wrong types and missing fields by the TOML reader,
//! invalid values (a radius <= 0, a NaN, an unknown material name, ...) by `Checker`.

use super::{Diagnostic, LoadedScene, SceneError};
use crate::camera::{CameraFrame, FovAxis};
use crate::integrators::{Integrator, PathSettings, WhittedIntegrator};
use crate::lights::PointLight;
use crate::materials::{Bsdf, Dielectric, Diffuse, Material, Mirror, Phong};
use crate::sampling::{PixelFilter, SamplerKind};
use crate::scene::Scene;
use crate::settings::{ImageSettings, RenderSettings};
use crate::shapes::{Plane, Shapes, Sphere, Triangle, TriangleMesh};
use glam::Vec3;
use serde::Deserialize;
use std::collections::BTreeMap;
use std::ops::Range;
use std::path::Path;
use toml::Spanned;

type S<T> = Spanned<T>;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct SceneFile {
    camera: S<CameraFile>,
    image: Option<ImageFile>,
    integrator: Option<S<IntegratorFile>>,
    background: Option<S<[f32; 3]>>,
    #[serde(default)]
    materials: BTreeMap<S<String>, S<MaterialFile>>,
    #[serde(default)]
    shapes: Vec<S<ShapeFile>>,
    #[serde(default)]
    lights: Vec<S<LightFile>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct CameraFile {
    eye: S<[f32; 3]>,
    look_at: S<[f32; 3]>,
    up: Option<S<[f32; 3]>>,
    fov: S<f32>,
    fov_axis: Option<S<String>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ImageFile {
    width: Option<S<u32>>,
    height: Option<S<u32>>,
    spp: Option<S<u32>>,
    seed: Option<u64>,
    sampler: Option<S<String>>,
    filter: Option<S<String>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct IntegratorFile {
    #[serde(rename = "type")]
    kind: S<String>,
    max_depth: Option<S<i64>>,
    ambient: Option<S<[f32; 3]>>,
    rr_depth: Option<S<u32>>,
    hide_emitters: Option<bool>,
}

/// Every material parameter; which ones a type takes is checked by `Checker::material`.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct MaterialFile {
    #[serde(rename = "type")]
    kind: S<String>,
    reflectance: Option<S<[f32; 3]>>,
    diffuse: Option<S<[f32; 3]>>,
    specular: Option<S<[f32; 3]>>,
    exponent: Option<S<f32>>,
    mirror: Option<S<[f32; 3]>>,
    ior: Option<S<f32>>,
    tint: Option<S<[f32; 3]>>,
    emission: Option<S<[f32; 3]>>,
}

/// Every shape parameter; which ones a type takes is checked by `Checker::shape`.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ShapeFile {
    #[serde(rename = "type")]
    kind: S<String>,
    material: Option<S<String>>,
    center: Option<S<[f32; 3]>>,
    radius: Option<S<f32>>,
    point: Option<S<[f32; 3]>>,
    normal: Option<S<[f32; 3]>>,
    vertices: Option<S<[[f32; 3]; 3]>>,
    corner: Option<S<[f32; 3]>>,
    edge1: Option<S<[f32; 3]>>,
    edge2: Option<S<[f32; 3]>>,
    min: Option<S<[f32; 3]>>,
    max: Option<S<[f32; 3]>>,
    positions: Option<S<Vec<[f32; 3]>>>,
    indices: Option<S<Vec<[u32; 3]>>>,
    normals: Option<S<Vec<[f32; 3]>>>,
    file: Option<S<String>>,
    transform: Option<S<Vec<S<TransformOp>>>>,
    shading: Option<S<String>>,
}

/// One step of a mesh's transform; each table names exactly one operation.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct TransformOp {
    scale: Option<[f32; 3]>,
    /// Axis x, y, z and the angle in degrees (right-handed: anticlockwise looking down the
    /// axis towards the origin).
    rotate: Option<[f32; 4]>,
    translate: Option<[f32; 3]>,
    /// Rows of a 4 x 4 affine matrix.
    matrix: Option<[[f32; 4]; 4]>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct LightFile {
    #[serde(rename = "type")]
    kind: S<String>,
    position: S<[f32; 3]>,
    intensity: S<[f32; 3]>,
}

/// Reads and loads the TOML scene file at `path`, with the warnings to show (degenerate
/// triangles skipped in mesh files).
pub fn load_toml_scene(path: &Path) -> Result<LoadedScene, SceneError> {
    let source = std::fs::read_to_string(path).map_err(|source| SceneError::Io {
        path: path.to_owned(),
        source,
    })?;
    parse_scene_with_warnings(path, &source)
}

/// Loads a scene from the TOML text `source`; `path` names it in error messages.
pub fn parse_scene(path: &Path, source: &str) -> Result<LoadedScene, SceneError> {
    parse_scene_with_warnings(path, source)
}

fn parse_scene_with_warnings(path: &Path, source: &str) -> Result<LoadedScene, SceneError> {
    let checker = Checker {
        path,
        source,
        warnings: Default::default(),
    };
    let file: SceneFile = toml::from_str(source).map_err(|e| {
        let span = e.span().unwrap_or(0..0);
        checker.error(span, e.message().trim_end().to_owned())
    })?;
    let (scene, settings) = checker.scene(file)?;
    Ok(LoadedScene {
        scene,
        settings,
        warnings: checker.warnings.into_inner(),
    })
}

/// Turns a parsed file into a scene, checking every value.
struct Checker<'a> {
    path: &'a Path,
    source: &'a str,
    warnings: std::cell::RefCell<Vec<String>>,
}

type Result2<T> = Result<T, SceneError>;

const MATERIAL_TYPES: &str = "diffuse, phong, mirror, glass, dielectric";
const SHAPE_TYPES: &str = "sphere, plane, triangle, quad, box, mesh";

impl Checker<'_> {
    fn error(&self, span: Range<usize>, message: impl Into<String>) -> SceneError {
        SceneError::Invalid(Box::new(Diagnostic::at(
            self.path,
            self.source,
            span,
            message,
        )))
    }

    fn finite(&self, v: &S<f32>, what: &str) -> Result2<f32> {
        let x = *v.get_ref();
        if !x.is_finite() {
            return Err(self.error(v.span(), format!("{what} must be a finite number, not {x}")));
        }
        Ok(x)
    }

    fn positive(&self, v: &S<f32>, what: &str) -> Result2<f32> {
        let x = self.finite(v, what)?;
        if x <= 0.0 {
            return Err(self.error(v.span(), format!("{what} must be greater than 0, not {x}")));
        }
        Ok(x)
    }

    fn vec3(&self, v: &S<[f32; 3]>, what: &str) -> Result2<Vec3> {
        let a = *v.get_ref();
        if a.iter().any(|x| !x.is_finite()) {
            return Err(self.error(
                v.span(),
                format!("{what} must have 3 finite numbers, not {a:?}"),
            ));
        }
        Ok(Vec3::from(a))
    }

    fn direction(&self, v: &S<[f32; 3]>, what: &str) -> Result2<Vec3> {
        let d = self.vec3(v, what)?;
        if d.length_squared() == 0.0 || !d.length_squared().is_finite() {
            return Err(self.error(v.span(), format!("{what} must not be the zero vector")));
        }
        Ok(d)
    }

    /// A reflectance or filter: each channel in [0, 1], so that no surface creates energy.
    fn fraction3(&self, v: &S<[f32; 3]>, what: &str) -> Result2<Vec3> {
        let c = self.vec3(v, what)?;
        if c.min_element() < 0.0 || c.max_element() > 1.0 {
            return Err(self.error(
                v.span(),
                format!(
                    "{what} must have each channel within [0, 1], not {:?}",
                    c.to_array()
                ),
            ));
        }
        Ok(c)
    }

    fn non_negative3(&self, v: &S<[f32; 3]>, what: &str) -> Result2<Vec3> {
        let c = self.vec3(v, what)?;
        if c.min_element() < 0.0 {
            return Err(self.error(
                v.span(),
                format!("{what} must not be negative, not {:?}", c.to_array()),
            ));
        }
        Ok(c)
    }

    fn required<'v, T>(
        &self,
        v: &'v Option<S<T>>,
        key: &str,
        owner: &S<String>,
    ) -> Result2<&'v S<T>> {
        v.as_ref().ok_or_else(|| {
            self.error(
                owner.span(),
                format!("a {} needs the parameter `{key}`", owner.get_ref()),
            )
        })
    }

    /// Rejects parameters that the type does not take: they would be silently ignored.
    fn only(
        &self,
        kind: &S<String>,
        given: &[(&str, Option<Range<usize>>)],
        allowed: &[&str],
    ) -> Result2<()> {
        for (key, span) in given {
            if let Some(span) = span {
                if !allowed.contains(key) {
                    return Err(self.error(
                        span.clone(),
                        format!(
                            "`{key}` is not a parameter of a {} (it takes: {})",
                            kind.get_ref(),
                            allowed.join(", ")
                        ),
                    ));
                }
            }
        }
        Ok(())
    }

    fn scene(&self, file: SceneFile) -> Result2<(Scene, RenderSettings)> {
        let image = self.image(file.image)?;
        let camera = self.camera(&file.camera)?;
        let integrator = match &file.integrator {
            Some(i) => self.integrator(i)?,
            None => Integrator::default(),
        };
        let background = match &file.background {
            Some(b) => self.non_negative3(b, "background")?,
            None => Vec3::ZERO,
        };

        let mut materials = vec![Material::two_sided(Bsdf::Diffuse(Diffuse {
            reflectance: Vec3::splat(0.5),
        }))];
        let mut names = BTreeMap::new();
        for (name, m) in &file.materials {
            names.insert(name.get_ref().clone(), materials.len() as u32);
            let mut material = Material::two_sided(self.material(m.get_ref())?);
            if let Some(e) = &m.get_ref().emission {
                material.emission = self.non_negative3(e, "emission")?;
            }
            materials.push(material);
        }

        let mut shapes = Shapes::default();
        for s in &file.shapes {
            self.shape(s.get_ref(), &names, &mut shapes)?;
        }
        let lights = file
            .lights
            .iter()
            .map(|l| self.light(l.get_ref()))
            .collect::<Result2<Vec<_>>>()?;
        Ok((
            Scene::new(camera, background, materials, lights, shapes),
            RenderSettings { image, integrator },
        ))
    }

    fn image(&self, file: Option<ImageFile>) -> Result2<ImageSettings> {
        let mut image = ImageSettings::default();
        let Some(f) = file else { return Ok(image) };
        let at_least_one = |v: &S<u32>, what: &str| -> Result2<u32> {
            if *v.get_ref() == 0 {
                return Err(self.error(v.span(), format!("{what} must be at least 1")));
            }
            Ok(*v.get_ref())
        };
        if let Some(w) = &f.width {
            image.width = at_least_one(w, "width")?;
        }
        if let Some(h) = &f.height {
            image.height = at_least_one(h, "height")?;
        }
        if let Some(s) = &f.spp {
            image.spp = at_least_one(s, "spp")?;
        }
        if let Some(seed) = f.seed {
            image.seed = seed;
        }
        if let Some(s) = &f.sampler {
            image.sampler =
                SamplerKind::from_name(s.get_ref()).map_err(|m| self.error(s.span(), m))?;
        }
        if let Some(fl) = &f.filter {
            image.filter = match fl.get_ref().as_str() {
                "box" => PixelFilter::Box,
                "tent" => PixelFilter::Tent { radius: 1.0 },
                "gaussian" => PixelFilter::Gaussian { stddev: 0.5 },
                other => {
                    return Err(self.error(
                        fl.span(),
                        format!(
                            "unknown filter `{other}` (expected \"box\", \"tent\" or \"gaussian\")"
                        ),
                    ))
                }
            };
        }
        Ok(image)
    }

    fn camera(&self, c: &S<CameraFile>) -> Result2<CameraFrame> {
        let f = c.get_ref();
        let eye = self.vec3(&f.eye, "eye")?;
        let look_at = self.vec3(&f.look_at, "look_at")?;
        if eye == look_at {
            return Err(self.error(f.look_at.span(), "look_at must differ from eye"));
        }
        let up = match &f.up {
            Some(u) => {
                let up = self.direction(u, "up")?;
                if (look_at - eye).normalize().cross(up.normalize()).length() < 1e-6 {
                    return Err(self.error(
                        u.span(),
                        "up must not be parallel to the viewing direction (look_at - eye)",
                    ));
                }
                up
            }
            None => Vec3::Y,
        };
        let fov = self.finite(&f.fov, "fov")?;
        if !(fov > 0.0 && fov < 180.0) {
            return Err(self.error(
                f.fov.span(),
                format!("fov must be an angle in degrees between 0 and 180 (exclusive), not {fov}"),
            ));
        }
        let fov_axis = match &f.fov_axis {
            None => FovAxis::Y,
            Some(a) => match a.get_ref().as_str() {
                "x" => FovAxis::X,
                "y" => FovAxis::Y,
                other => {
                    return Err(self.error(
                        a.span(),
                        format!("unknown fov_axis `{other}` (expected \"x\" or \"y\")"),
                    ))
                }
            },
        };
        Ok(CameraFrame::look_at(eye, look_at, up, fov, fov_axis))
    }

    fn integrator(&self, i: &S<IntegratorFile>) -> Result2<Integrator> {
        let f = i.get_ref();
        let kind = f.kind.get_ref().as_str();
        let only = |allowed: &[&str]| -> Result2<()> {
            let given = [
                ("max_depth", f.max_depth.as_ref().map(|v| v.span())),
                ("ambient", f.ambient.as_ref().map(|v| v.span())),
                ("rr_depth", f.rr_depth.as_ref().map(|v| v.span())),
            ];
            self.only(&f.kind, &given, allowed)?;
            if f.hide_emitters.is_some() && !allowed.contains(&"hide_emitters") {
                return Err(self.error(
                    f.kind.span(),
                    format!("`hide_emitters` is not a parameter of a {kind} integrator"),
                ));
            }
            Ok(())
        };
        let depth = |min: i64| -> Result2<Option<i64>> {
            match &f.max_depth {
                Some(d) if *d.get_ref() < min => {
                    Err(self.error(d.span(), format!("max_depth must be at least {min}")))
                }
                Some(d) => Ok(Some(*d.get_ref())),
                None => Ok(None),
            }
        };
        match kind {
            "whitted" => {
                only(&["max_depth", "ambient"])?;
                let mut w = WhittedIntegrator::default();
                if let Some(d) = depth(0)? {
                    w.max_depth = d.min(u32::MAX as i64) as u32;
                }
                if let Some(a) = &f.ambient {
                    w.ambient = self.non_negative3(a, "ambient")?;
                }
                Ok(Integrator::Whitted(w))
            }
            "path" => {
                only(&["max_depth", "rr_depth", "hide_emitters"])?;
                let mut p = PathSettings::default();
                if let Some(d) = depth(-1)? {
                    p.max_depth = d.min(i32::MAX as i64) as i32;
                }
                if let Some(r) = &f.rr_depth {
                    p.rr_depth = *r.get_ref();
                }
                p.hide_emitters = f.hide_emitters.unwrap_or(false);
                Ok(Integrator::Path(p))
            }
            "direct" => {
                only(&["hide_emitters"])?;
                Ok(Integrator::Direct {
                    hide_emitters: f.hide_emitters.unwrap_or(false),
                })
            }
            other => Err(self.error(
                f.kind.span(),
                format!("unknown integrator `{other}` (expected one of: whitted, path, direct)"),
            )),
        }
    }

    fn material(&self, m: &MaterialFile) -> Result2<Bsdf> {
        let span = |v: &Option<S<[f32; 3]>>| v.as_ref().map(|v| v.span());
        let given = [
            ("reflectance", span(&m.reflectance)),
            ("diffuse", span(&m.diffuse)),
            ("specular", span(&m.specular)),
            ("exponent", m.exponent.as_ref().map(|v| v.span())),
            ("mirror", span(&m.mirror)),
            ("ior", m.ior.as_ref().map(|v| v.span())),
            ("tint", span(&m.tint)),
        ];
        let or = |v: &Option<S<[f32; 3]>>, what: &str, default: Vec3| -> Result2<Vec3> {
            v.as_ref().map_or(Ok(default), |v| self.fraction3(v, what))
        };
        let kind = &m.kind;
        match kind.get_ref().as_str() {
            "diffuse" => {
                self.only(kind, &given, &["reflectance"])?;
                Ok(Bsdf::Diffuse(Diffuse {
                    reflectance: or(&m.reflectance, "reflectance", Vec3::splat(0.5))?,
                }))
            }
            "phong" => {
                self.only(kind, &given, &["diffuse", "specular", "exponent", "mirror"])?;
                let diffuse = or(&m.diffuse, "diffuse", Vec3::splat(0.5))?;
                let specular = or(&m.specular, "specular", Vec3::ZERO)?;
                let mirror = or(&m.mirror, "mirror", Vec3::ZERO)?;
                let exponent = match &m.exponent {
                    Some(e) => {
                        let x = self.finite(e, "exponent")?;
                        if x < 0.0 {
                            return Err(self.error(
                                e.span(),
                                format!("exponent must not be negative, not {x}"),
                            ));
                        }
                        x
                    }
                    None => 20.0,
                };
                Ok(Bsdf::Phong(Phong {
                    diffuse,
                    specular,
                    exponent,
                    mirror,
                }))
            }
            "mirror" => {
                self.only(kind, &given, &["reflectance"])?;
                Ok(Bsdf::Mirror(Mirror {
                    reflectance: or(&m.reflectance, "reflectance", Vec3::ONE)?,
                }))
            }
            "glass" | "dielectric" => {
                self.only(kind, &given, &["ior", "tint"])?;
                let ior = match &m.ior {
                    Some(i) => self.positive(i, "ior")?,
                    None => 1.5,
                };
                Ok(Bsdf::Dielectric(Dielectric {
                    ior,
                    tint: or(&m.tint, "tint", Vec3::ONE)?,
                    fresnel: kind.get_ref() == "dielectric",
                }))
            }
            other => Err(self.error(
                kind.span(),
                format!("unknown material type `{other}` (expected one of: {MATERIAL_TYPES})"),
            )),
        }
    }

    fn shape(
        &self,
        s: &ShapeFile,
        names: &BTreeMap<String, u32>,
        shapes: &mut Shapes,
    ) -> Result2<()> {
        let v3 = |v: &Option<S<[f32; 3]>>| v.as_ref().map(|v| v.span());
        let given = [
            ("center", v3(&s.center)),
            ("radius", s.radius.as_ref().map(|v| v.span())),
            ("point", v3(&s.point)),
            ("normal", v3(&s.normal)),
            ("vertices", s.vertices.as_ref().map(|v| v.span())),
            ("corner", v3(&s.corner)),
            ("edge1", v3(&s.edge1)),
            ("edge2", v3(&s.edge2)),
            ("min", v3(&s.min)),
            ("max", v3(&s.max)),
            ("positions", s.positions.as_ref().map(|v| v.span())),
            ("indices", s.indices.as_ref().map(|v| v.span())),
            ("normals", s.normals.as_ref().map(|v| v.span())),
            ("file", s.file.as_ref().map(|v| v.span())),
            ("transform", s.transform.as_ref().map(|v| v.span())),
            ("shading", s.shading.as_ref().map(|v| v.span())),
        ];
        let material = match &s.material {
            None => 0,
            Some(name) => *names.get(name.get_ref()).ok_or_else(|| {
                let known: Vec<&str> = names.keys().map(String::as_str).collect();
                self.error(
                    name.span(),
                    format!(
                        "unknown material `{}` (the file defines: {})",
                        name.get_ref(),
                        if known.is_empty() {
                            "none".to_owned()
                        } else {
                            known.join(", ")
                        }
                    ),
                )
            })?,
        };
        let kind = &s.kind;
        match kind.get_ref().as_str() {
            "sphere" => {
                self.only(kind, &given, &["center", "radius"])?;
                let center = self.vec3(self.required(&s.center, "center", kind)?, "center")?;
                let radius = self.positive(self.required(&s.radius, "radius", kind)?, "radius")?;
                shapes.push(Sphere::new(center, radius), material);
            }
            "plane" => {
                self.only(kind, &given, &["point", "normal"])?;
                let point = self.vec3(self.required(&s.point, "point", kind)?, "point")?;
                let normal = self.direction(self.required(&s.normal, "normal", kind)?, "normal")?;
                shapes.push(Plane::new(point, normal), material);
            }
            "triangle" => {
                self.only(kind, &given, &["vertices"])?;
                let v = self.required(&s.vertices, "vertices", kind)?;
                let [a, b, c] = v.get_ref().map(Vec3::from);
                if [a, b, c].iter().any(|p| !p.is_finite()) {
                    return Err(self.error(v.span(), "vertices must be finite numbers"));
                }
                if Triangle::new(a, b, c).is_degenerate() {
                    return Err(self.error(
                        v.span(),
                        "degenerate triangle: its vertices are collinear or coincide",
                    ));
                }
                shapes.meshes.push(TriangleMesh {
                    positions: vec![a, b, c],
                    indices: vec![[0, 1, 2]],
                    material,
                    ..TriangleMesh::default()
                });
            }
            "quad" => {
                self.only(kind, &given, &["corner", "edge1", "edge2"])?;
                let corner = self.vec3(self.required(&s.corner, "corner", kind)?, "corner")?;
                let e1 = self.direction(self.required(&s.edge1, "edge1", kind)?, "edge1")?;
                let e2s = self.required(&s.edge2, "edge2", kind)?;
                let e2 = self.direction(e2s, "edge2")?;
                if e1.cross(e2).length_squared() == 0.0 {
                    return Err(
                        self.error(e2s.span(), "degenerate quad: edge2 is parallel to edge1")
                    );
                }
                shapes
                    .meshes
                    .push(TriangleMesh::quad(corner, e1, e2, material));
            }
            "box" => {
                self.only(kind, &given, &["min", "max"])?;
                let min = self.vec3(self.required(&s.min, "min", kind)?, "min")?;
                let maxs = self.required(&s.max, "max", kind)?;
                let max = self.vec3(maxs, "max")?;
                if !(max.cmpgt(min).all()) {
                    return Err(self.error(
                        maxs.span(),
                        "every coordinate of max must be greater than min's",
                    ));
                }
                shapes.meshes.push(TriangleMesh::aabox(min, max, material));
            }
            "mesh" if s.file.is_some() => {
                self.only(kind, &given, &["file", "transform", "shading"])?;
                self.mesh_file(s, material, shapes)?;
            }
            "mesh" => {
                self.only(
                    kind,
                    &given,
                    &["positions", "indices", "normals", "transform", "shading"],
                )?;
                let mut mesh = self.inline_mesh(s, kind, material)?;
                self.place_mesh(s, &mut mesh)?;
                shapes.meshes.push(mesh);
            }
            other => {
                return Err(self.error(
                    kind.span(),
                    format!("unknown shape type `{other}` (expected one of: {SHAPE_TYPES})"),
                ))
            }
        }
        Ok(())
    }

    /// A mesh from an OBJ or PLY file, relative to the scene file.
    fn mesh_file(&self, s: &ShapeFile, material: u32, shapes: &mut Shapes) -> Result2<()> {
        let file = s.file.as_ref().expect("checked by the caller");
        let path = self
            .path
            .parent()
            .unwrap_or(Path::new(""))
            .join(file.get_ref());
        let loaded = crate::meshio::load_mesh(&path, material)
            .map_err(|e| self.error(file.span(), e.to_string()))?;
        if loaded.degenerate > 0 {
            self.warnings.borrow_mut().push(format!(
                "warning: {}: skipped {} degenerate triangles",
                path.display(),
                loaded.degenerate
            ));
        }
        for m in loaded.meshes {
            let mut mesh = m.mesh;
            self.place_mesh(s, &mut mesh)?;
            shapes.meshes.push(mesh);
        }
        Ok(())
    }

    /// Applies a mesh's `transform` (in order) and `shading`.
    fn place_mesh(&self, s: &ShapeFile, mesh: &mut TriangleMesh) -> Result2<()> {
        if let Some(ops) = &s.transform {
            let mut m = glam::Mat4::IDENTITY;
            for op in ops.get_ref() {
                let o = op.get_ref();
                let count = [
                    o.scale.is_some(),
                    o.rotate.is_some(),
                    o.translate.is_some(),
                    o.matrix.is_some(),
                ]
                .iter()
                .filter(|&&b| b)
                .count();
                if count != 1 {
                    return Err(self.error(
                        op.span(),
                        "each transform step names exactly one of scale, rotate, translate, matrix",
                    ));
                }
                let step = if let Some(sc) = o.scale {
                    glam::Mat4::from_scale(Vec3::from(sc))
                } else if let Some([x, y, z, deg]) = o.rotate {
                    let axis = Vec3::new(x, y, z);
                    if axis.length_squared() == 0.0 || !axis.is_finite() || !deg.is_finite() {
                        return Err(self.error(
                            op.span(),
                            "rotate needs a non-zero axis and a finite angle: [x, y, z, degrees]",
                        ));
                    }
                    glam::Mat4::from_axis_angle(axis.normalize(), deg.to_radians())
                } else if let Some(t) = o.translate {
                    glam::Mat4::from_translation(Vec3::from(t))
                } else {
                    glam::Mat4::from_cols_array_2d(&o.matrix.expect("counted")).transpose()
                };
                m = step * m;
            }
            if !m.is_finite() || m.determinant() == 0.0 {
                return Err(self.error(ops.span(), "the transform must be finite and invertible"));
            }
            let normal_matrix = glam::Mat3::from_mat4(m).inverse().transpose();
            for p in &mut mesh.positions {
                *p = m.transform_point3(*p);
            }
            for n in &mut mesh.normals {
                *n = (normal_matrix * *n).normalize_or_zero();
            }
        }
        match s.shading.as_ref().map(|v| (v.get_ref().as_str(), v.span())) {
            None | Some(("file", _)) => {}
            Some(("flat", _)) => mesh.normals.clear(),
            Some(("smooth", _)) => mesh.compute_smooth_normals(),
            Some((other, span)) => {
                return Err(self.error(
                    span,
                    format!(
                        "unknown shading `{other}` (expected \"file\", \"flat\" or \"smooth\")"
                    ),
                ))
            }
        }
        Ok(())
    }

    fn inline_mesh(&self, s: &ShapeFile, kind: &S<String>, material: u32) -> Result2<TriangleMesh> {
        let ps = self.required(&s.positions, "positions", kind)?;
        let is = self.required(&s.indices, "indices", kind)?;
        let positions: Vec<Vec3> = ps.get_ref().iter().map(|&p| Vec3::from(p)).collect();
        if let Some(i) = positions.iter().position(|p| !p.is_finite()) {
            return Err(self.error(
                ps.span(),
                format!("position {i} is not finite: {:?}", positions[i].to_array()),
            ));
        }
        let indices = is.get_ref().clone();
        for (t, tri) in indices.iter().enumerate() {
            if let Some(&bad) = tri.iter().find(|&&i| i as usize >= positions.len()) {
                return Err(self.error(
                    is.span(),
                    format!(
                        "triangle {t} uses vertex {bad}, but there are only {} positions",
                        positions.len()
                    ),
                ));
            }
            let [a, b, c] = tri.map(|i| positions[i as usize]);
            if Triangle::new(a, b, c).is_degenerate() {
                return Err(self.error(
                    is.span(),
                    format!("triangle {t} ({tri:?}) is degenerate: its vertices are collinear or coincide"),
                ));
            }
        }
        let normals = match &s.normals {
            None => Vec::new(),
            Some(ns) => {
                if ns.get_ref().len() != positions.len() {
                    return Err(self.error(
                        ns.span(),
                        format!(
                            "normals must have one entry per position ({}), not {}",
                            positions.len(),
                            ns.get_ref().len()
                        ),
                    ));
                }
                let normals: Vec<Vec3> = ns
                    .get_ref()
                    .iter()
                    .map(|&n| Vec3::from(n).normalize_or_zero())
                    .collect();
                if normals.iter().any(|n| *n == Vec3::ZERO || !n.is_finite()) {
                    return Err(self.error(ns.span(), "normals must be finite, non-zero vectors"));
                }
                normals
            }
        };
        Ok(TriangleMesh {
            positions,
            indices,
            normals,
            material,
            ..TriangleMesh::default()
        })
    }

    fn light(&self, l: &LightFile) -> Result2<PointLight> {
        if l.kind.get_ref() != "point" {
            return Err(self.error(
                l.kind.span(),
                format!(
                    "unknown light type `{}` (expected: point)",
                    l.kind.get_ref()
                ),
            ));
        }
        Ok(PointLight {
            position: self.vec3(&l.position, "position")?,
            intensity: self.non_negative3(&l.intensity, "intensity")?,
        })
    }
}
