//! Snell's own scene format: TOML, documented with an example of every element in
//! `docs/scene-format.md`.
//!
//! What is the TOML format's own is read here: the camera (`eye`, `look_at`, `up`, `fov`), the
//! `[image]` settings, the `background`, materials named by their table's key and referred to
//! by a shape's `material`, a material's `emission` (its surfaces are area lights), the list
//! form of a shape's or light's `transform`, and that every surface is two-sided. Each
//! `[integrator]`, `[materials.NAME]`, `[[shapes]]` and `[[lights]]` table is turned into the
//! parameters of [`crate::params`] (its `type` and its keys, each with its position), from
//! which the kind builds itself, exactly as from a Mitsuba scene.
//!
//! Every problem is reported at the value it is about: unknown keys, wrong types and missing
//! fields of the camera and image by the TOML reader, everything else by the kinds.

use super::{Diagnostic, LoadedScene, SceneError};
use crate::camera::{CameraFrame, FovAxis, Projection};
use crate::integrators::Integrator;
use crate::lights::{light_from_params, ConstantEnvironment, Emitter};
use crate::materials::composite::{self, Built};
use crate::materials::{Bsdf, Diffuse, Material};
use crate::params::{Loc, Param, Params, Sources, Value};
use crate::sampling::{FilterMode, PixelFilter, SamplerKind};
use crate::scene::Scene;
use crate::settings::{ImageSettings, RenderSettings};
use crate::shapes::{Instance, ShapeGroup, Shapes};
use crate::textures::{Texture, TextureCache};
use glam::{Mat4, Vec3};
use serde::Deserialize;
use std::collections::BTreeMap;
use std::ops::Range;
use std::path::Path;
use toml::Spanned;

type S<T> = Spanned<T>;

/// Exactly `N` values: serde reads an array `[T; N]` from the first `N` elements of a longer
/// TOML array and drops the rest silently (issue #19: an `eye` of 4 numbers, or of 10,000, was
/// accepted), so the length is checked here.
#[derive(Clone, Copy, Debug)]
struct Exact<T, const N: usize>([T; N]);

impl<'de, T: Deserialize<'de>, const N: usize> Deserialize<'de> for Exact<T, N> {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let items = Vec::<T>::deserialize(d)?;
        let len = items.len();
        <[T; N]>::try_from(items).map(Exact).map_err(|_| {
            serde::de::Error::invalid_length(len, &format!("an array of length {N}").as_str())
        })
    }
}

/// A table of parameters, each key and value with its position.
type Table = BTreeMap<S<String>, S<toml::Value>>;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct SceneFile {
    camera: S<CameraFile>,
    image: Option<ImageFile>,
    integrator: Option<S<Table>>,
    background: Option<S<Exact<f32, 3>>>,
    #[serde(default)]
    materials: BTreeMap<S<String>, S<Table>>,
    #[serde(default)]
    shapes: Vec<S<Table>>,
    #[serde(default)]
    lights: Vec<S<Table>>,
    /// Shape groups, placed by `type = "instance"` shapes.
    #[serde(default)]
    groups: Vec<S<GroupFile>>,
}

/// A shape group: its name and its shapes, seen only through instances.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct GroupFile {
    id: S<String>,
    #[serde(default)]
    shapes: Vec<S<Table>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct CameraFile {
    eye: S<Exact<f32, 3>>,
    look_at: S<Exact<f32, 3>>,
    up: Option<S<Exact<f32, 3>>>,
    #[serde(rename = "type")]
    kind: Option<S<String>>,
    fov: Option<S<f32>>,
    fov_axis: Option<S<String>>,
    /// The orthographic camera's view width in scene units.
    width: Option<S<f32>>,
    aperture_radius: Option<S<f32>>,
    focus_distance: Option<S<f32>>,
    /// Mitsuba's clip planes: rays start and end at these distances along the view.
    near_clip: Option<S<f32>>,
    far_clip: Option<S<f32>>,
    /// Mitsuba's `principal_point_offset_x/y` (perspective only): the image centre's shift
    /// in fractions of the image width and height.
    principal_point_offset: Option<S<[f32; 2]>>,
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
    filter_mode: Option<S<String>>,
}

/// The shapes and lights again, for their `transform` lists alone: read with the positions of
/// each step (a generic value has none inside it).
#[derive(Deserialize)]
struct TransformsFile {
    #[serde(default)]
    shapes: Vec<ShapeTransform>,
    #[serde(default)]
    groups: Vec<GroupTransforms>,
    #[serde(default)]
    lights: Vec<ShapeTransform>,
}

#[derive(Deserialize)]
struct GroupTransforms {
    #[serde(default)]
    shapes: Vec<ShapeTransform>,
}

#[derive(Deserialize)]
struct ShapeTransform {
    transform: Option<S<Vec<S<TransformOp>>>>,
}

/// One step of a shape's transform; each table names exactly one operation.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct TransformOp {
    scale: Option<Exact<f32, 3>>,
    /// Axis x, y, z and the angle in degrees (right-handed: anticlockwise looking down the
    /// axis towards the origin).
    rotate: Option<Exact<f32, 4>>,
    translate: Option<Exact<f32, 3>>,
    /// Rows of a 4 x 4 affine matrix.
    matrix: Option<Exact<Exact<f32, 4>, 4>>,
}

/// Reads and loads the TOML scene file at `path`, with the warnings to show (degenerate
/// triangles skipped in mesh files).
pub fn load_toml_scene(path: &Path) -> Result<LoadedScene, SceneError> {
    let source = crate::params::read_scene_text(path)?;
    parse_scene(path, &source)
}

/// Loads a scene from the TOML text `source`; `path` names it in error messages and mesh
/// files are found from its folder.
pub fn parse_scene(path: &Path, source: &str) -> Result<LoadedScene, SceneError> {
    let checker = Checker {
        path,
        source,
        sources: Sources::one(path, source),
        warnings: Vec::new(),
        textures: std::cell::RefCell::new(TextureCache::default()),
    };
    let syntax = |e: toml::de::Error| {
        let span = e.span().unwrap_or(0..0);
        checker.error(span, e.message().trim_end().to_owned())
    };
    let file: SceneFile = toml::from_str(source).map_err(syntax)?;
    let transforms: TransformsFile = toml::from_str(source).map_err(syntax)?;
    checker.scene(file, transforms)
}

/// Turns a parsed file into a scene, checking every value.
struct Checker<'a> {
    path: &'a Path,
    source: &'a str,
    sources: Sources,
    warnings: Vec<String>,
    /// The images the scene's textures have read.
    textures: std::cell::RefCell<TextureCache>,
}

type Result2<T> = Result<T, SceneError>;

fn loc(span: Range<usize>) -> Loc {
    Loc { file: 0, span }
}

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

    fn vec3(&self, v: &S<Exact<f32, 3>>, what: &str) -> Result2<Vec3> {
        let a = v.get_ref().0;
        if a.iter().any(|x| !x.is_finite()) {
            return Err(self.error(
                v.span(),
                format!("{what} must have 3 finite numbers, not {a:?}"),
            ));
        }
        Ok(Vec3::from(a))
    }

    fn direction(&self, v: &S<Exact<f32, 3>>, what: &str) -> Result2<Vec3> {
        let d = self.vec3(v, what)?;
        if d.length_squared() == 0.0 || !d.length_squared().is_finite() {
            return Err(self.error(v.span(), format!("{what} must not be the zero vector")));
        }
        Ok(d)
    }

    /// A TOML value as a parameter value.
    fn value(&self, name: &str, v: &S<toml::Value>) -> Result2<Value> {
        let number = |v: &toml::Value| match v {
            toml::Value::Integer(i) => Some(*i as f64),
            toml::Value::Float(f) => Some(*f),
            _ => None,
        };
        let unsupported = || {
            self.error(
                v.span(),
                format!("`{name}` must be a number, a string, a boolean or a list of numbers"),
            )
        };
        Ok(match v.get_ref() {
            toml::Value::String(s) => Value::String(s.clone()),
            toml::Value::Integer(i) => Value::Integer(*i),
            toml::Value::Float(f) => Value::Float(*f as f32),
            toml::Value::Boolean(b) => Value::Bool(*b),
            toml::Value::Array(a) => {
                if let Some(nums) = a.iter().map(number).collect::<Option<Vec<f64>>>() {
                    if let [x, y, z] = nums[..] {
                        // as serde reads [f32; 3]: each number to the nearest f32
                        Value::Vector(Vec3::new(x as f32, y as f32, z as f32))
                    } else {
                        Value::Rows(vec![nums])
                    }
                } else {
                    let rows = a.iter().map(|row| match row {
                        toml::Value::Array(r) => r.iter().map(number).collect::<Option<Vec<f64>>>(),
                        _ => None,
                    });
                    Value::Rows(rows.collect::<Option<Vec<_>>>().ok_or_else(unsupported)?)
                }
            }
            toml::Value::Table(t) if t.contains_key("texture") => {
                Value::Texture(self.texture(name, t, v.span())?)
            }
            toml::Value::Table(_) | toml::Value::Datetime(_) => return Err(unsupported()),
        })
    }

    /// A texture written as a table, `{ texture = "bitmap", filename = "wood.png" }`: its
    /// kind and parameters (each located at the table, whose inner values TOML does not
    /// place).
    fn texture(&self, name: &str, t: &toml::Table, span: Range<usize>) -> Result2<Texture> {
        let toml::Value::String(kind) = &t["texture"] else {
            return Err(self.error(span, format!("`{name}`: `texture` must be a kind's name")));
        };
        let mut params = Vec::new();
        for (k, v) in t {
            if k == "texture" {
                continue;
            }
            let spanned = S::new(span.clone(), v.clone());
            let value = match (k.as_str(), v) {
                ("to_uv", toml::Value::Array(_)) => match self.value(k, &spanned)? {
                    // [su, sv]: a scale of the coordinates, as Mitsuba's <scale x y>
                    Value::Rows(r) if r.len() == 1 && r[0].len() == 2 => Value::Transform(
                        Mat4::from_scale(Vec3::new(r[0][0] as f32, r[0][1] as f32, 1.0)),
                    ),
                    _ => {
                        return Err(
                            self.error(span, "`to_uv` must be two numbers, the scales of u and v")
                        )
                    }
                },
                _ => self.value(k, &spanned)?,
            };
            params.push(Param {
                name: k.clone(),
                value,
                loc: loc(span.clone()),
                name_loc: loc(span.clone()),
            });
        }
        let mut p = Params::new(
            &self.sources,
            "texture",
            "texture",
            kind.clone(),
            loc(span.clone()),
            params,
        );
        let texture = Texture::from_params(&mut p, &mut self.textures.borrow_mut())?;
        let mut warnings = Vec::new();
        p.finish(false, &mut warnings)?;
        Ok(texture)
    }

    /// The parameters of `table` for a thing of `family`: its `type` and every other key but
    /// those of `own` (the format's own, which the caller reads), and `transform` if given.
    fn params<'t>(
        &'t self,
        family: &'static str,
        table: &S<Table>,
        own: &[&str],
        transform: Option<Mat4>,
    ) -> Result2<Params<'t>> {
        let kind = table
            .get_ref()
            .iter()
            .find(|(k, _)| k.get_ref() == "type")
            .map(|(_, v)| v)
            .ok_or_else(|| self.error(table.span(), "missing field `type`"))?;
        let toml::Value::String(kind_name) = kind.get_ref() else {
            return Err(self.error(kind.span(), "`type` must be a string"));
        };
        let mut params = Vec::new();
        for (k, v) in table.get_ref() {
            let name = k.get_ref().as_str();
            if name == "type" || own.contains(&name) {
                continue;
            }
            let value = match (name, transform) {
                ("transform", Some(m)) => Value::Transform(m),
                _ => self.value(name, v)?,
            };
            params.push(Param {
                name: name.to_owned(),
                value,
                loc: loc(v.span()),
                name_loc: loc(k.span()),
            });
        }
        Ok(Params::new(
            &self.sources,
            family,
            "type",
            kind_name.clone(),
            loc(kind.span()),
            params,
        ))
    }

    fn scene(mut self, file: SceneFile, transforms: TransformsFile) -> Result2<LoadedScene> {
        let image = self.image(file.image)?;
        let camera = self.camera(&file.camera)?;
        let mut warnings = Vec::new();
        let integrator = match &file.integrator {
            Some(table) => {
                let mut p = self.params("integrator", table, &[], None)?;
                let integrator = Integrator::from_params(&mut p)?;
                p.finish(false, &mut warnings)?;
                integrator
            }
            None => Integrator::default(),
        };
        // the background is a constant environment light
        let mut lights = Vec::new();
        if let Some(b) = &file.background {
            let c = self.vec3(b, "background")?;
            if c.min_element() < 0.0 {
                return Err(self.error(
                    b.span(),
                    format!("background must not be negative, not {:?}", c.to_array()),
                ));
            }
            lights.push(Emitter::Environment(ConstantEnvironment::new(c)));
        }

        // material 0: what shapes without a material get
        let mut materials = vec![Material::two_sided(Bsdf::Diffuse(Diffuse {
            reflectance: Vec3::splat(0.5),
        }))];
        let mut names = BTreeMap::new();
        let mut built = BTreeMap::new();
        for (name, table) in &file.materials {
            names.insert(name.get_ref().clone(), materials.len() as u32);
            let b = self.built(
                name.get_ref(),
                &file.materials,
                &mut built,
                &mut Vec::new(),
                &mut warnings,
            )?;
            let mut material = Material::made_of(b, true);
            if let Some((_, e)) = table
                .get_ref()
                .iter()
                .find(|(k, _)| k.get_ref() == "emission")
            {
                (material.emission, material.emission_texture) = self.emission(e)?;
            }
            materials.push(material);
        }

        let mut shapes = Shapes::default();
        let mut group_names = BTreeMap::new();
        for (g, group) in file.groups.iter().enumerate() {
            let id = &group.get_ref().id;
            if group_names.insert(id.get_ref().clone(), g as u32).is_some() {
                return Err(self.error(id.span(), format!("a second group `{}`", id.get_ref())));
            }
            let ops = transforms.groups.get(g).map_or(&[][..], |t| &t.shapes[..]);
            let mut inner = Shapes::default();
            for (i, table) in group.get_ref().shapes.iter().enumerate() {
                let ops = ops.get(i).and_then(|s| s.transform.as_ref());
                let transform = ops.map(|ops| self.transform(ops)).transpose()?;
                let mut p = self.params("shape", table, &["material"], transform)?;
                if p.kind == "instance" {
                    return Err(p.error_at_kind(
                        "a group cannot hold an instance (nested instancing is not permitted)",
                    ));
                }
                let material = self.material_of(table, &names)?;
                if materials[material as usize].emission != Vec3::ZERO {
                    // as Mitsuba's shapegroup: "Instancing of emitters is not supported"
                    return Err(p.error_at_kind(
                        "a shape in a group cannot emit light (instancing of emitters is not supported)",
                    ));
                }
                inner.add_from_params(&mut p, material, &mut warnings)?;
                p.finish(false, &mut warnings)?;
            }
            let group = ShapeGroup::new(id.get_ref().clone(), inner)
                .map_err(|m| self.error(id.span(), m))?;
            shapes.groups.push(group);
        }
        for (i, table) in file.shapes.iter().enumerate() {
            let ops = transforms.shapes.get(i).and_then(|s| s.transform.as_ref());
            let transform = ops.map(|ops| self.transform(ops)).transpose()?;
            let is_instance = table
                .get_ref()
                .iter()
                .any(|(k, v)| k.get_ref() == "type" && v.get_ref().as_str() == Some("instance"));
            let own: &[&str] = if is_instance {
                &["group"]
            } else {
                &["material"]
            };
            let mut p = self.params("shape", table, own, transform)?;
            if is_instance {
                let instance = self.instance(&mut p, table, &group_names)?;
                shapes.instances.push(instance);
                p.finish(false, &mut warnings)?;
                continue;
            }
            if !crate::shapes::KINDS.contains(&p.kind.as_str()) {
                return Err(p.unknown_kind(&[crate::shapes::KINDS, &["instance"]].concat()));
            }
            let material = self.material_of(table, &names)?;
            shapes.add_from_params(&mut p, material, &mut warnings)?;
            p.finish(false, &mut warnings)?;
        }
        for (i, table) in file.lights.iter().enumerate() {
            let ops = transforms.lights.get(i).and_then(|l| l.transform.as_ref());
            let transform = ops.map(|ops| self.transform(ops)).transpose()?;
            let mut p = self.params("light", table, &[], transform)?;
            lights.push(light_from_params(&mut p, &mut self.textures.borrow_mut())?);
            p.finish(false, &mut warnings)?;
        }
        self.warnings.extend(warnings);
        crate::textures::mesh_attribute::check_shapes(&materials, &shapes, &self.sources)?;
        let scene = Scene::new(camera, materials, lights, shapes);
        let settings = RenderSettings { image, integrator };
        if let (Some(table), Err(why)) = (&file.integrator, crate::render::check(&scene, &settings))
        {
            return Err(self.error(table.span(), why));
        }
        Ok(LoadedScene {
            scene,
            settings,
            warnings: self.warnings,
        })
    }

    /// The BSDF of the material `name`: a plain kind, or a wrapper (`type = "mask"`,
    /// `"blendbsdf"`, ...) around the materials it names, `bsdf = "other"` or
    /// `bsdfs = ["front", "back"]`, built first (`done` keeps what is built; `open`, the
    /// wrappers being built, finds a cycle).
    fn built(
        &self,
        name: &str,
        tables: &BTreeMap<S<String>, S<Table>>,
        done: &mut BTreeMap<String, Built>,
        open: &mut Vec<String>,
        warnings: &mut Vec<String>,
    ) -> Result2<Built> {
        if let Some(b) = done.get(name) {
            return Ok(b.clone());
        }
        let (_, table) = tables
            .iter()
            .find(|(k, _)| k.get_ref() == name)
            .expect("a material of the file");
        let mut p = self.params("material", table, &["emission", "bsdf", "bsdfs"], None)?;
        let mut inner_names = Vec::new();
        for (k, v) in table.get_ref() {
            let listed: Vec<&toml::Value> = match (k.get_ref().as_str(), v.get_ref()) {
                ("bsdf", one) => vec![one],
                ("bsdfs", toml::Value::Array(many)) => many.iter().collect(),
                ("bsdfs", _) => {
                    return Err(self.error(v.span(), "`bsdfs` must be a list of material names"))
                }
                _ => continue,
            };
            for n in listed {
                let toml::Value::String(n) = n else {
                    return Err(
                        self.error(v.span(), format!("`{}` must name materials", k.get_ref()))
                    );
                };
                if !tables.keys().any(|t| t.get_ref() == n) {
                    return Err(self.error(v.span(), format!("no material is called `{n}`")));
                }
                if open.iter().any(|o| o == n) || n == name {
                    return Err(self.error(v.span(), format!("material `{n}` wraps itself")));
                }
                inner_names.push((n.clone(), loc(v.span())));
            }
        }
        let wanted = composite::inner_count(&p.kind, inner_names.len());
        if inner_names.len() != wanted {
            return Err(p.error_at_kind(composite::inner_count_message(
                &p.kind,
                "material (`bsdf` / `bsdfs`)",
            )));
        }
        open.push(name.to_owned());
        let mut inner = Vec::new();
        for (n, at) in inner_names {
            inner.push((self.built(&n, tables, done, open, warnings)?, at));
        }
        open.pop();
        let b = Built::from_params(&mut p, inner)?;
        p.finish(false, warnings)?;
        done.insert(name.to_owned(), b.clone());
        Ok(b)
    }

    /// A material's `emission`: three numbers, not negative, or a texture (then the colour
    /// is 1 and the texture gives the radiance).
    fn emission(&self, e: &S<toml::Value>) -> Result2<(Vec3, Option<Texture>)> {
        let c = match self.value("emission", e)? {
            Value::Vector(c) => c,
            Value::Texture(t) => return Ok((Vec3::ONE, Some(t))),
            _ => {
                return Err(self.error(
                    e.span(),
                    "emission must be three numbers [r, g, b] or a texture",
                ))
            }
        };
        if !c.is_finite() || c.min_element() < 0.0 {
            return Err(self.error(
                e.span(),
                format!(
                    "emission must be finite and not negative, not {:?}",
                    c.to_array()
                ),
            ));
        }
        Ok((c, None))
    }

    /// A `type = "instance"` shape: the group its `group` names, placed by its `transform`,
    /// which must be invertible.
    fn instance(
        &self,
        p: &mut Params,
        table: &S<Table>,
        groups: &BTreeMap<String, u32>,
    ) -> Result2<Instance> {
        let find = |key: &str| {
            table
                .get_ref()
                .iter()
                .find(|(k, _)| k.get_ref() == key)
                .map(|(_, v)| v)
        };
        if let Some(m) = find("material") {
            return Err(self.error(
                m.span(),
                "an instance has no material of its own: its group's shapes have theirs",
            ));
        }
        let Some(name) = find("group") else {
            return Err(p.error_at_kind("an instance needs `group`, the id of a [[groups]] entry"));
        };
        let toml::Value::String(n) = name.get_ref() else {
            return Err(self.error(name.span(), "`group` must be the id of a group"));
        };
        let group = groups.get(n).copied().ok_or_else(|| {
            let known: Vec<&str> = groups.keys().map(String::as_str).collect();
            self.error(
                name.span(),
                format!(
                    "unknown group `{n}` (the file defines: {})",
                    if known.is_empty() {
                        "none".to_owned()
                    } else {
                        known.join(", ")
                    }
                ),
            )
        })?;
        let at = p
            .loc_of(&["to_world"])
            .unwrap_or_else(|| p.kind_loc.clone());
        let to_world = p.to_world()?;
        Instance::new(group, &to_world).ok_or_else(|| {
            p.error(
                &at,
                "the instance's transform is singular (not invertible): rays cannot be carried into its group",
            )
        })
    }

    /// The index of the material a shape's `material` names (0, the default grey, without).
    fn material_of(&self, table: &S<Table>, names: &BTreeMap<String, u32>) -> Result2<u32> {
        let Some((_, name)) = table
            .get_ref()
            .iter()
            .find(|(k, _)| k.get_ref() == "material")
        else {
            return Ok(0);
        };
        let toml::Value::String(n) = name.get_ref() else {
            return Err(self.error(name.span(), "`material` must be the name of a material"));
        };
        names.get(n).copied().ok_or_else(|| {
            let known: Vec<&str> = names.keys().map(String::as_str).collect();
            self.error(
                name.span(),
                format!(
                    "unknown material `{n}` (the file defines: {})",
                    if known.is_empty() {
                        "none".to_owned()
                    } else {
                        known.join(", ")
                    }
                ),
            )
        })
    }

    /// A shape's `transform`: its steps applied in order.
    fn transform(&self, ops: &S<Vec<S<TransformOp>>>) -> Result2<Mat4> {
        let mut m = Mat4::IDENTITY;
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
            let step = if let Some(Exact(sc)) = o.scale {
                Mat4::from_scale(Vec3::from(sc))
            } else if let Some(Exact([x, y, z, deg])) = o.rotate {
                let axis = Vec3::new(x, y, z);
                if axis.length_squared() == 0.0 || !axis.is_finite() || !deg.is_finite() {
                    return Err(self.error(
                        op.span(),
                        "rotate needs a non-zero axis and a finite angle: [x, y, z, degrees]",
                    ));
                }
                Mat4::from_axis_angle(axis.normalize(), deg.to_radians())
            } else if let Some(Exact(t)) = o.translate {
                Mat4::from_translation(Vec3::from(t))
            } else {
                let Exact(rows) = o.matrix.expect("counted");
                Mat4::from_cols_array_2d(&rows.map(|r| r.0)).transpose()
            };
            m = step * m;
        }
        Ok(m)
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
                "mitchell" => PixelFilter::Mitchell {
                    b: 1.0 / 3.0,
                    c: 1.0 / 3.0,
                },
                "catmullrom" => PixelFilter::Mitchell { b: 0.0, c: 0.5 },
                "lanczos" => PixelFilter::Lanczos { lobes: 3 },
                other => {
                    return Err(self.error(
                        fl.span(),
                        format!(
                            "unknown filter `{other}` (expected \"box\", \"tent\", \"gaussian\", \"mitchell\", \"catmullrom\" or \"lanczos\")"
                        ),
                    ))
                }
            };
        }
        if let Some(m) = &f.filter_mode {
            image.filter_mode =
                FilterMode::from_name(m.get_ref()).map_err(|e| self.error(m.span(), e))?;
        }
        if let Some(message) = image.size_error() {
            // at the side that is too large, else at the width
            let side = (f.height.as_ref())
                .filter(|h| *h.get_ref() > image.width)
                .or(f.width.as_ref())
                .or(f.height.as_ref());
            if let Some(side) = side {
                return Err(self.error(side.span(), message));
            }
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
        let kind = f
            .kind
            .as_ref()
            .map_or("perspective", |k| k.get_ref().as_str());
        let kinds = ["perspective", "orthographic", "thinlens"];
        if !kinds.contains(&kind) {
            return Err(self.error(
                f.kind.as_ref().unwrap().span(),
                format!("unknown camera type `{kind}` (expected \"perspective\", \"orthographic\" or \"thinlens\")"),
            ));
        }
        // the parameters of the other kinds are errors, not silently ignored
        let foreign: [(&str, bool, &[&str]); 5] = [
            ("fov", f.fov.is_some(), &["perspective", "thinlens"]),
            ("width", f.width.is_some(), &["orthographic"]),
            (
                "aperture_radius",
                f.aperture_radius.is_some(),
                &["thinlens"],
            ),
            ("focus_distance", f.focus_distance.is_some(), &["thinlens"]),
            (
                "principal_point_offset",
                f.principal_point_offset.is_some(),
                &["perspective"],
            ),
        ];
        for (name, given, of) in foreign {
            if given && !of.contains(&kind) {
                let at = f.kind.as_ref().map_or(c.span(), |k| k.span());
                return Err(self.error(
                    at,
                    format!(
                        "a {kind} camera takes no `{name}` (it is for {})",
                        of.join(", ")
                    ),
                ));
            }
        }
        let positive = |v: &Option<S<f32>>, name: &str, zero_ok: bool| -> Result2<f32> {
            let Some(v) = v else {
                return Err(self.error(c.span(), format!("a {kind} camera needs `{name}`")));
            };
            let x = self.finite(v, name)?;
            if x < 0.0 || (x == 0.0 && !zero_ok) {
                let bound = if zero_ok {
                    "at least 0"
                } else {
                    "greater than 0"
                };
                return Err(self.error(v.span(), format!("{name} must be {bound}, not {x}")));
            }
            Ok(x)
        };
        let (fov, projection) = match kind {
            "orthographic" => {
                let half = 0.5 * positive(&f.width, "width", false)?;
                // the view's height follows the image's aspect, as Mitsuba's does
                (
                    90.0,
                    Projection::Orthographic {
                        scale: Vec3::new(half, half, 1.0),
                    },
                )
            }
            _ => {
                let Some(fov_value) = &f.fov else {
                    return Err(self.error(c.span(), format!("a {kind} camera needs `fov`")));
                };
                let fov = self.finite(fov_value, "fov")?;
                if !(fov > 0.0 && fov < 180.0) {
                    return Err(self.error(
                        fov_value.span(),
                        format!("fov must be an angle in degrees between 0 and 180 (exclusive), not {fov}"),
                    ));
                }
                let projection = if kind == "thinlens" {
                    Projection::ThinLens {
                        aperture_radius: positive(&f.aperture_radius, "aperture_radius", true)?,
                        focus_distance: positive(&f.focus_distance, "focus_distance", false)?,
                    }
                } else {
                    Projection::Perspective
                };
                (fov, projection)
            }
        };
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
        // the TOML format's defaults (0 and infinity) keep its scenes as they were; Mitsuba's
        // are 0.01 and 10000
        let near_clip = match &f.near_clip {
            Some(v) => self.finite(v, "near_clip")?,
            None => 0.0,
        };
        let far_clip = match &f.far_clip {
            Some(v) => self.finite(v, "far_clip")?,
            None => f32::INFINITY,
        };
        if !(near_clip >= 0.0 && far_clip > near_clip) {
            let at = f
                .near_clip
                .as_ref()
                .or(f.far_clip.as_ref())
                .map_or(c.span(), |v| v.span());
            return Err(self.error(
                at,
                format!("the clip planes need 0 <= near_clip < far_clip, not {near_clip} and {far_clip}"),
            ));
        }
        let principal_point_offset = match &f.principal_point_offset {
            Some(v) => {
                let [x, y] = *v.get_ref();
                if !(x.is_finite() && y.is_finite()) {
                    return Err(self.error(
                        v.span(),
                        "principal_point_offset must be two finite numbers",
                    ));
                }
                (x, y)
            }
            None => (0.0, 0.0),
        };
        Ok(CameraFrame {
            projection,
            near_clip,
            far_clip,
            principal_point_offset,
            ..CameraFrame::look_at(eye, look_at, up, fov, fov_axis)
        })
    }
}
