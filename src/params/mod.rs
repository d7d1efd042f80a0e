//! The one parameter layer between the scene formats and the things they describe.
//!
//! Each format's reader (`formats::toml`, `formats::mitsuba`) turns its own syntax into a
//! [`Params`]: the kind that is asked for (`type = "diffuse"`, `<bsdf type="diffuse">`) and its
//! named, typed [`Value`]s, each with the place it is written. Each kind then builds itself
//! from it (`Diffuse::from_params`, `Sphere::from_params`, ...), through the accessors here,
//! which check types and ranges and say what is wrong where. So the list of kinds, their
//! parameters, defaults and errors exist once, whichever format a scene is in.
//!
//! Every accessor records the name it is asked for; [`Params::finish`] reports every parameter
//! that nothing asked for (an error, or a warning when lenient) with the list of those the kind
//! takes, so that nothing in a scene is ignored silently.
//!
//! A parameter may have aliases: `&["diffuse_reflectance", "diffuse"]` reads Mitsuba's name or
//! the TOML format's short one (giving both is an error).

pub(crate) mod error;
pub mod inputs;
pub mod limits;

pub use error::{read_scene_text, Diagnostic, Loc, SceneError, Sources};

use glam::{Mat4, Vec3};

type Result<T> = std::result::Result<T, SceneError>;

/// A parameter's value, as the formats write them.
#[derive(Clone, Debug, PartialEq)]
pub enum Value {
    Bool(bool),
    Integer(i64),
    Float(f32),
    String(String),
    /// Three numbers: a TOML array, Mitsuba's `<point>` and `<vector>`.
    Vector(Vec3),
    /// A colour: Mitsuba's `<rgb>` and `<spectrum>` (as RGB).
    Color(Vec3),
    Transform(Mat4),
    /// Rows of numbers: a TOML array of arrays (a mesh's positions, a triangle's vertices).
    Rows(Vec<Vec<f64>>),
    /// A texture: Mitsuba's nested `<texture name=...>`, a TOML table with a `texture` kind.
    Texture(crate::textures::Texture),
}

impl Value {
    /// What it is, for messages.
    fn describe(&self) -> String {
        match self {
            Value::Bool(_) => "a boolean".into(),
            Value::Integer(_) => "a whole number".into(),
            // `max_depth` given as <float> or 3.0: "a whole number, not a floating-point one"
            Value::Float(_) => "a floating-point number".into(),
            Value::String(_) => "a string".into(),
            Value::Vector(_) => "three numbers".into(),
            Value::Color(_) => "a colour".into(),
            Value::Transform(_) => "a transform".into(),
            // a TOML list that is no vector or colour: say how long it is
            Value::Rows(r) if r.len() == 1 => match r[0].len() {
                1 => "a list of 1 number".into(),
                n => format!("a list of {n} numbers"),
            },
            Value::Rows(r) => format!("a list of {} lists", r.len()),
            Value::Texture(_) => "a texture".into(),
        }
    }
}

/// One named value and where it is written.
#[derive(Clone, Debug)]
pub struct Param {
    pub name: String,
    pub value: Value,
    /// The value.
    pub loc: Loc,
    /// The name (the key in TOML, the element in XML): where an unknown parameter is shown.
    pub name_loc: Loc,
}

/// The parameters of one thing to build: its family ("shape", "material", ...), its kind, and
/// its values.
pub struct Params<'a> {
    pub sources: &'a Sources,
    /// The family, for messages: "shape", "bsdf", "emitter", "integrator", ...
    pub family: &'static str,
    /// How the format calls a kind: "type" (TOML) or "plugin" (Mitsuba).
    pub kind_word: &'static str,
    pub kind: String,
    /// Where the kind is named.
    pub kind_loc: Loc,
    params: Vec<Param>,
    used: Vec<bool>,
    /// The names asked for, in order: what the kind takes.
    asked: Vec<String>,
}

impl<'a> Params<'a> {
    pub fn new(
        sources: &'a Sources,
        family: &'static str,
        kind_word: &'static str,
        kind: String,
        kind_loc: Loc,
        params: Vec<Param>,
    ) -> Self {
        let used = vec![false; params.len()];
        Params {
            sources,
            family,
            kind_word,
            kind,
            kind_loc,
            params,
            used,
            asked: Vec::new(),
        }
    }

    /// An error at `loc`.
    pub fn error(&self, loc: &Loc, message: impl Into<String>) -> SceneError {
        self.sources.error(loc, message)
    }

    /// An error at the place the kind is named.
    pub fn error_at_kind(&self, message: impl Into<String>) -> SceneError {
        self.sources.error(&self.kind_loc, message)
    }

    /// The error for a kind the family does not know, listing those it does.
    pub fn unknown_kind(&self, supported: &[&str]) -> SceneError {
        self.error_at_kind(format!(
            "unknown {} {} `{}` (supported: {})",
            self.family,
            self.kind_word,
            self.kind,
            supported.join(", ")
        ))
    }

    /// The parameter called by one of `names` (the first is its own name, the others
    /// aliases), marked as read.
    pub fn take(&mut self, names: &[&str]) -> Result<Option<Param>> {
        Ok(self.take_index(names)?.map(|i| self.params[i].clone()))
    }

    /// The index of the parameter called by one of `names`, marked as read.
    fn take_index(&mut self, names: &[&str]) -> Result<Option<usize>> {
        let canonical = names[0].to_owned();
        let listed = match names {
            [_] => canonical.clone(),
            [first, rest @ ..] => format!("{first} (or {})", rest.join(", ")),
            [] => unreachable!("a parameter needs a name"),
        };
        if !self.asked.contains(&listed) {
            self.asked.push(listed);
        }
        let mut found: Option<usize> = None;
        for (i, p) in self.params.iter().enumerate() {
            if names.contains(&p.name.as_str()) {
                if let Some(first) = found {
                    return Err(self.error(
                        &p.name_loc,
                        format!(
                            "`{}` is given twice (as `{}` and `{}`)",
                            canonical, self.params[first].name, p.name
                        ),
                    ));
                }
                found = Some(i);
            }
        }
        if let Some(i) = found {
            self.used[i] = true;
        }
        Ok(found)
    }

    /// The parameter called by one of `names` if it is a texture (marked as read); a plain
    /// value stays for the kind's own accessor to read.
    pub fn take_texture(
        &mut self,
        names: &[&str],
    ) -> Result<Option<(crate::textures::Texture, Loc)>> {
        let is_texture = self
            .params
            .iter()
            .any(|p| names.contains(&p.name.as_str()) && matches!(p.value, Value::Texture(_)));
        if !is_texture {
            return Ok(None);
        }
        let i = self.take_index(names)?.expect("found above");
        // taken out, so that the kind's own accessor for the name finds no value
        let param = self.params.remove(i);
        self.used.remove(i);
        match param.value {
            Value::Texture(t) => Ok(Some((t, param.loc))),
            _ => unreachable!("checked above"),
        }
    }

    /// The names of the texture-valued parameters.
    pub fn texture_names(&self) -> Vec<String> {
        self.params
            .iter()
            .filter(|p| matches!(p.value, Value::Texture(_)))
            .map(|p| p.name.clone())
            .collect()
    }

    /// Adds a parameter (a nested texture, which a format reads apart from its plain values).
    pub fn push(&mut self, param: Param) {
        self.params.push(param);
        self.used.push(false);
    }

    /// `value`, which the kind cannot do without: an error naming `name` if it is missing.
    pub fn required<T>(&self, value: Option<T>, name: &str) -> Result<T> {
        value.ok_or_else(|| {
            self.error_at_kind(format!("a {} needs the parameter `{name}`", self.kind))
        })
    }

    /// A transform that is finite and invertible (`to_world`, or the TOML format's
    /// `transform`), the identity if not given.
    pub fn to_world(&mut self) -> Result<Mat4> {
        let names = ["to_world", "transform"];
        let loc = self.loc_of(&names);
        let Some(m) = self.transform(&names)? else {
            return Ok(Mat4::IDENTITY);
        };
        if !m.is_finite() || m.determinant() == 0.0 || !m.determinant().is_finite() {
            return Err(self.error(
                &loc.expect("given"),
                "the transform must be finite and invertible",
            ));
        }
        // shapes, lights and cameras map points affinely (glam's `transform_point3` drops the
        // last row): a projective matrix would be rendered as another transform (issue #19)
        if m.row(3) != glam::Vec4::W {
            return Err(self.error(
                &loc.expect("given"),
                format!(
                    "the transform must be affine: its last row must be 0 0 0 1, not {}",
                    m.row(3).to_array().map(|x| x.to_string()).join(" ")
                ),
            ));
        }
        Ok(m)
    }

    /// Adds `what` (a nested object the format's reader takes, such as Mitsuba's `<bsdf>`) to
    /// the list of what the kind takes.
    pub fn also_takes(&mut self, what: &str) {
        self.asked.push(what.to_owned());
    }

    /// Whether a parameter of one of `names` is given (without reading it).
    pub fn has(&self, names: &[&str]) -> bool {
        self.params.iter().any(|p| names.contains(&p.name.as_str()))
    }

    fn wrong_type(&self, p: &Param, expected: &str) -> SceneError {
        self.error(
            &p.loc,
            format!(
                "`{}` must be {expected}, not {}",
                p.name,
                p.value.describe()
            ),
        )
    }

    /// A finite number.
    pub fn float(&mut self, names: &[&str]) -> Result<Option<f32>> {
        let Some(i) = self.take_index(names)? else {
            return Ok(None);
        };
        let p = &self.params[i];
        let x = match p.value {
            Value::Float(x) => x,
            Value::Integer(i) => i as f32,
            _ => return Err(self.wrong_type(p, "a number")),
        };
        if !x.is_finite() {
            return Err(self.error(
                &p.loc,
                format!("{} must be a finite number, not {x}", p.name),
            ));
        }
        Ok(Some(x))
    }

    /// A finite number, `default` if not given.
    pub fn float_or(&mut self, names: &[&str], default: f32) -> Result<f32> {
        Ok(self.float(names)?.unwrap_or(default))
    }

    /// A number greater than 0, `default` if not given.
    pub fn positive_or(&mut self, names: &[&str], default: f32) -> Result<f32> {
        let loc = self.loc_of(names);
        let x = self.float_or(names, default)?;
        if x <= 0.0 {
            return Err(self.error(
                &loc.unwrap_or_else(|| self.kind_loc.clone()),
                format!("{} must be greater than 0, not {x}", names[0]),
            ));
        }
        Ok(x)
    }

    /// A number greater than 0 and at most `max` (a limit the message names as `what`),
    /// `default` if not given.
    pub fn positive_at_most_or(
        &mut self,
        names: &[&str],
        default: f32,
        max: f32,
        what: &str,
    ) -> Result<f32> {
        let loc = self.loc_of(names);
        let x = self.positive_or(names, default)?;
        if x > max {
            return Err(self.error(
                &loc.unwrap_or_else(|| self.kind_loc.clone()),
                format!("{} must be at most {max} ({what}), not {x}", names[0]),
            ));
        }
        Ok(x)
    }

    /// A number of at least 0, `default` if not given.
    pub fn non_negative_or(&mut self, names: &[&str], default: f32) -> Result<f32> {
        let loc = self.loc_of(names);
        let x = self.float_or(names, default)?;
        if x < 0.0 {
            return Err(self.error(
                &loc.unwrap_or_else(|| self.kind_loc.clone()),
                format!("{} must not be negative, not {x}", names[0]),
            ));
        }
        Ok(x)
    }

    /// Where the parameter of `names` is written, if given.
    pub fn loc_of(&self, names: &[&str]) -> Option<Loc> {
        self.params
            .iter()
            .find(|p| names.contains(&p.name.as_str()))
            .map(|p| p.loc.clone())
    }

    /// A whole number.
    pub fn integer(&mut self, names: &[&str]) -> Result<Option<i64>> {
        let Some(i) = self.take_index(names)? else {
            return Ok(None);
        };
        let p = &self.params[i];
        match p.value {
            Value::Integer(i) => Ok(Some(i)),
            _ => Err(self.wrong_type(p, "a whole number")),
        }
    }

    pub fn boolean(&mut self, names: &[&str]) -> Result<Option<bool>> {
        let Some(i) = self.take_index(names)? else {
            return Ok(None);
        };
        let p = &self.params[i];
        match p.value {
            Value::Bool(b) => Ok(Some(b)),
            _ => Err(self.wrong_type(p, "true or false")),
        }
    }

    pub fn boolean_or(&mut self, names: &[&str], default: bool) -> Result<bool> {
        Ok(self.boolean(names)?.unwrap_or(default))
    }

    /// A string and where it is written.
    pub fn string(&mut self, names: &[&str]) -> Result<Option<(String, Loc)>> {
        let Some(i) = self.take_index(names)? else {
            return Ok(None);
        };
        let p = &self.params[i];
        match &p.value {
            Value::String(s) => Ok(Some((s.clone(), p.loc.clone()))),
            _ => Err(self.wrong_type(p, "a string")),
        }
    }

    /// Three finite numbers (a point or a vector).
    pub fn vector(&mut self, names: &[&str]) -> Result<Option<Vec3>> {
        let Some(i) = self.take_index(names)? else {
            return Ok(None);
        };
        let p = &self.params[i];
        let v = match &p.value {
            Value::Vector(v) => *v,
            Value::Rows(rows) if rows.len() == 1 => {
                return Err(self.error(
                    &p.loc,
                    format!(
                        "`{}` must be three numbers [x, y, z], not {}",
                        p.name,
                        rows[0].len()
                    ),
                ))
            }
            _ => return Err(self.wrong_type(p, "three numbers")),
        };
        if !v.is_finite() {
            return Err(self.error(
                &p.loc,
                format!(
                    "{} must have 3 finite numbers, not {:?}",
                    p.name,
                    v.to_array()
                ),
            ));
        }
        Ok(Some(v))
    }

    /// Three finite numbers that are not all zero (a direction).
    pub fn direction(&mut self, names: &[&str]) -> Result<Option<Vec3>> {
        let loc = self.loc_of(names);
        let Some(d) = self.vector(names)? else {
            return Ok(None);
        };
        if d.length_squared() == 0.0 || !d.length_squared().is_finite() {
            return Err(self.error(
                &loc.expect("given"),
                format!("{} must not be the zero vector", names[0]),
            ));
        }
        Ok(Some(d))
    }

    /// A colour: three numbers, an RGB colour or spectrum, or one number for grey; finite and
    /// not negative.
    pub fn color(&mut self, names: &[&str]) -> Result<Option<Vec3>> {
        let Some(i) = self.take_index(names)? else {
            return Ok(None);
        };
        let p = &self.params[i];
        let c = match p.value {
            Value::Color(c) | Value::Vector(c) => c,
            Value::Float(g) => Vec3::splat(g),
            Value::Integer(g) => Vec3::splat(g as f32),
            _ => return Err(self.wrong_type(p, "a colour")),
        };
        if !c.is_finite() || c.min_element() < 0.0 {
            return Err(self.error(
                &p.loc,
                format!(
                    "{} must be finite and not negative, not {:?}",
                    p.name,
                    c.to_array()
                ),
            ));
        }
        Ok(Some(c))
    }

    /// A colour, `default` if not given.
    pub fn color_or(&mut self, names: &[&str], default: Vec3) -> Result<Vec3> {
        Ok(self.color(names)?.unwrap_or(default))
    }

    /// A reflectance or filter: each channel in [0, 1], so that no surface creates energy;
    /// `default` if not given.
    pub fn fraction_or(&mut self, names: &[&str], default: Vec3) -> Result<Vec3> {
        let loc = self.loc_of(names);
        let c = self.color_or(names, default)?;
        if c.max_element() > 1.0 {
            return Err(self.error(
                &loc.unwrap_or_else(|| self.kind_loc.clone()),
                format!(
                    "{} must have each channel within [0, 1], not {:?}",
                    names[0],
                    c.to_array()
                ),
            ));
        }
        Ok(c)
    }

    /// A transform.
    pub fn transform(&mut self, names: &[&str]) -> Result<Option<Mat4>> {
        let Some(i) = self.take_index(names)? else {
            return Ok(None);
        };
        let p = &self.params[i];
        match p.value {
            Value::Transform(m) => Ok(Some(m)),
            _ => Err(self.wrong_type(p, "a transform")),
        }
    }

    /// Rows of `width` finite numbers each, and where they are written.
    pub fn rows(&mut self, names: &[&str], width: usize) -> Result<Option<(Vec<Vec<f64>>, Loc)>> {
        let Some(i) = self.take_index(names)? else {
            return Ok(None);
        };
        let p = &self.params[i];
        let Value::Rows(rows) = &p.value else {
            return Err(self.wrong_type(p, &format!("a list of lists of {width} numbers")));
        };
        if let Some((i, r)) = rows.iter().enumerate().find(|(_, r)| r.len() != width) {
            return Err(self.error(
                &p.loc,
                format!(
                    "`{}` must be a list of lists of {width} numbers; entry {i} has {}",
                    p.name,
                    r.len()
                ),
            ));
        }
        Ok(Some((rows.clone(), p.loc.clone())))
    }

    /// Every parameter that nothing asked for is an error (or, `lenient`, a warning added to
    /// `warnings`) that lists what the kind takes.
    pub fn finish(self, lenient: bool, warnings: &mut Vec<String>) -> Result<()> {
        for (p, used) in self.params.iter().zip(&self.used) {
            if *used {
                continue;
            }
            let err = self.error(
                &p.name_loc,
                format!(
                    "unsupported parameter `{}` of the {} {} `{}` (supported: {})",
                    p.name,
                    self.family,
                    self.kind_word,
                    self.kind,
                    if self.asked.is_empty() {
                        "none".to_owned()
                    } else {
                        self.asked.join(", ")
                    }
                ),
            );
            if lenient {
                warnings.push(format!("warning: {err} (ignored: --lenient)"));
            } else {
                return Err(err);
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::Path;

    /// A source file whose every parameter is one line "name value".
    fn params<'a>(sources: &'a Sources, values: &[(&str, Value)]) -> Params<'a> {
        let text = &sources.files[0].1;
        let loc = |needle: &str| {
            let start = text.find(needle).unwrap();
            Loc {
                file: 0,
                span: start..start + needle.len(),
            }
        };
        let ps = values
            .iter()
            .map(|(n, v)| Param {
                name: n.to_string(),
                value: v.clone(),
                loc: loc(n),
                name_loc: loc(n),
            })
            .collect();
        Params::new(sources, "shape", "type", "sphere".into(), loc("sphere"), ps)
    }

    #[test]
    fn typed_checked_and_every_parameter_read() {
        let sources = Sources::one(Path::new("s.toml"), "sphere\nradius\ncentre\nflag\n");
        let mut p = params(
            &sources,
            &[
                ("radius", Value::Integer(2)),
                ("centre", Value::Vector(Vec3::ONE)),
            ],
        );
        assert_eq!(p.positive_or(&["radius"], 1.0).unwrap(), 2.0);
        assert_eq!(p.vector(&["center"]).unwrap(), None);
        let err = p.finish(false, &mut Vec::new()).unwrap_err().to_string();
        assert!(
            err.starts_with("s.toml:3:1: unsupported parameter `centre` of the shape type `sphere` (supported: radius, center)"),
            "{err}"
        );
        // lenient: a warning instead
        let mut p = params(&sources, &[("centre", Value::Vector(Vec3::ONE))]);
        let mut warnings = Vec::new();
        p.vector(&["center"]).unwrap();
        p.finish(true, &mut warnings).unwrap();
        assert_eq!(warnings.len(), 1);
    }

    #[test]
    fn ranges_types_and_aliases() {
        let sources = Sources::one(Path::new("s.toml"), "sphere\nradius\ncentre\nflag\n");
        let mut p = params(&sources, &[("radius", Value::Float(-1.0))]);
        let err = p.positive_or(&["radius"], 1.0).unwrap_err().to_string();
        assert!(
            err.contains("2:1: radius must be greater than 0, not -1"),
            "{err}"
        );
        let mut p = params(&sources, &[("radius", Value::String("big".into()))]);
        let err = p.float(&["radius"]).unwrap_err().to_string();
        assert!(
            err.contains("`radius` must be a number, not a string"),
            "{err}"
        );
        let mut p = params(&sources, &[("radius", Value::Float(f32::NAN))]);
        assert!(p.float(&["radius"]).is_err());
        let mut p = params(
            &sources,
            &[("flag", Value::Color(Vec3::new(0.5, 1.5, 0.0)))],
        );
        let err = p
            .fraction_or(&["reflectance", "flag"], Vec3::ONE)
            .unwrap_err();
        assert!(err.to_string().contains("within [0, 1]"), "{err}");
        // an alias reads the same parameter; both given is an error
        let mut p = params(&sources, &[("flag", Value::Float(0.25))]);
        assert_eq!(
            p.color(&["reflectance", "flag"]).unwrap(),
            Some(Vec3::splat(0.25))
        );
        let mut p = params(
            &sources,
            &[("radius", Value::Float(1.0)), ("flag", Value::Float(2.0))],
        );
        let err = p.float(&["radius", "flag"]).unwrap_err().to_string();
        assert!(err.contains("given twice"), "{err}");
    }
}
