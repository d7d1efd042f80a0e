//! The parameters of one plugin (`<float name=... value=.../>` and friends) as the values of
//! the parameter layer, [`crate::params`] ([`plugin_params`]): names in snake_case, each value
//! typed by its tag, each with its place in the file. Whatever a plugin does not read is
//! reported by `Params::finish`, so that nothing in a scene is ignored silently.

use super::document::{Document, Element, Loc};
use super::spectrum::spectrum_to_rgb;
use super::transform::parse_transform;
use crate::formats::SceneError;
use crate::params::{Param, Params, Value};
use glam::Vec3;

type Result<T> = std::result::Result<T, SceneError>;

/// Mitsuba 0.x scenes write parameter names in camelCase (`toWorld`, `intIOR`): the same name
/// in Mitsuba 3's snake_case.
pub fn canonical_name(name: &str) -> String {
    let mut out = String::with_capacity(name.len() + 4);
    let mut prev_lower = false;
    for c in name.chars() {
        if c.is_ascii_uppercase() && prev_lower {
            out.push('_');
        }
        prev_lower = c.is_ascii_lowercase() || c.is_ascii_digit();
        out.push(c.to_ascii_lowercase());
    }
    out
}

/// The property tags and what they hold.
const PROPERTY_TAGS: &[&str] = &[
    "float",
    "integer",
    "boolean",
    "string",
    "point",
    "vector",
    "rgb",
    "spectrum",
    "transform",
];

/// The property children of the plugin element `e` as the parameters of the parameter layer
/// (names in snake_case, each value typed by its tag), and its other children: nested objects,
/// with `<ref>`s resolved to the elements they name.
pub fn plugin_params<'a>(
    doc: &'a Document,
    e: &'a Element,
    family: &'static str,
) -> Result<(Params<'a>, Vec<&'a Element>)> {
    let kind = e.attr("type").ok_or_else(|| {
        doc.sources
            .error(&e.loc, format!("<{}> needs a type attribute", e.tag))
    })?;
    let mut params = Vec::new();
    let mut objects = Vec::new();
    for c in &e.children {
        if c.tag == "ref" {
            let id = c
                .attr("id")
                .ok_or_else(|| doc.sources.error(&c.loc, "<ref> needs an id attribute"))?;
            let target = doc.ids.get(&id.value).ok_or_else(|| {
                doc.sources.error(
                    &id.loc,
                    format!(
                        "<ref id=\"{}\"> refers to no element with that id",
                        id.value
                    ),
                )
            })?;
            objects.push(target);
            continue;
        }
        if !PROPERTY_TAGS.contains(&c.tag.as_str()) {
            objects.push(c);
            continue;
        }
        let name = c.attr("name").ok_or_else(|| {
            doc.sources
                .error(&c.loc, format!("<{}> needs a name attribute", c.tag))
        })?;
        let name = canonical_name(&name.value);
        let (value, loc) = property_value(doc, c, &name)?;
        params.push(Param {
            name,
            value,
            loc,
            name_loc: c.loc.clone(),
        });
    }
    let p = Params::new(
        &doc.sources,
        family,
        "plugin",
        kind.value.clone(),
        kind.loc.clone(),
        params,
    );
    Ok((p, objects))
}

/// The value of the property element `e` (called `name`), typed by its tag, and where it is
/// written.
fn property_value(doc: &Document, e: &Element, name: &str) -> Result<(Value, Loc)> {
    let value_attr = || {
        e.attr("value").ok_or_else(|| {
            doc.sources
                .error(&e.loc, format!("<{}> needs a value attribute", e.tag))
        })
    };
    let bad = |a: &super::document::Attr, what: &str| {
        doc.sources.error(
            &a.loc,
            format!("`{name}` must be {what}, not `{}`", a.value),
        )
    };
    let value = match e.tag.as_str() {
        "point" | "vector" => return Ok((Value::Vector(xyz(doc, e, 0.0)?), e.loc.clone())),
        "transform" => return Ok((Value::Transform(parse_transform(doc, e)?), e.loc.clone())),
        "float" => {
            let a = value_attr()?;
            let v = parse_number(&a.value).ok_or_else(|| bad(a, "a number"))?;
            (Value::Float(v), a.loc.clone())
        }
        "integer" => {
            let a = value_attr()?;
            let v = a
                .value
                .trim()
                .parse::<i64>()
                .map_err(|_| bad(a, "a whole number"))?;
            (Value::Integer(v), a.loc.clone())
        }
        "boolean" => {
            let a = value_attr()?;
            let v = match a.value.trim() {
                "true" => true,
                "false" => false,
                _ => return Err(bad(a, "true or false")),
            };
            (Value::Bool(v), a.loc.clone())
        }
        "string" => {
            let a = value_attr()?;
            (Value::String(a.value.clone()), a.loc.clone())
        }
        "rgb" | "spectrum" => {
            let a = value_attr()?;
            (Value::Color(color_value(doc, e, a, name)?), a.loc.clone())
        }
        other => unreachable!("not a property tag: {other}"),
    };
    Ok(value)
}

/// An `<rgb>` (one number for grey, or three) or `<spectrum>` (one number, or
/// wavelength:value pairs) as RGB.
fn color_value(doc: &Document, e: &Element, a: &super::document::Attr, name: &str) -> Result<Vec3> {
    let bad = || {
        doc.sources.error(
            &a.loc,
            format!("`{name}` must be a colour, not `{}`", a.value),
        )
    };
    if e.tag == "spectrum" && a.value.contains(':') {
        let mut pairs = Vec::new();
        for item in split_list(&a.value) {
            let (l, v) = item.split_once(':').ok_or_else(bad)?;
            let (l, v) = (
                parse_number(l).ok_or_else(bad)?,
                parse_number(v).ok_or_else(bad)?,
            );
            pairs.push((l, v));
        }
        if pairs.len() < 2 || pairs.windows(2).any(|w| w[1].0 <= w[0].0) {
            return Err(doc.sources.error(
                &a.loc,
                "a spectrum needs at least two wavelength:value pairs in increasing wavelength",
            ));
        }
        // wavelengths are lengths, in nanometres (`-500:1` was taken, and extended the
        // spectrum over the whole visible range)
        if let Some((l, _)) = pairs
            .iter()
            .find(|(l, v)| !(l.is_finite() && *l > 0.0 && v.is_finite()))
        {
            return Err(doc.sources.error(
                &a.loc,
                format!("a spectrum's wavelengths must be positive nanometres and its values finite (at {l})"),
            ));
        }
        return Ok(spectrum_to_rgb(&pairs));
    }
    let v: Option<Vec<f32>> = split_list(&a.value).map(parse_number).collect();
    match v.as_deref() {
        Some([g]) => Ok(Vec3::splat(*g)),
        Some([r, g, b]) if e.tag == "rgb" => Ok(Vec3::new(*r, *g, *b)),
        _ => Err(bad()),
    }
}

/// Splits "1, 2 3" into its numbers' texts.
pub fn split_list(s: &str) -> impl Iterator<Item = &str> {
    s.split(|c: char| c == ',' || c.is_whitespace())
        .filter(|t| !t.is_empty())
}

pub fn parse_number(s: &str) -> Option<f32> {
    s.trim().parse::<f32>().ok()
}

/// `value="x, y, z"` (one number: all three) or x, y, z attributes (missing ones `default`).
pub fn xyz(doc: &Document, e: &Element, default: f32) -> Result<Vec3> {
    if let Some(a) = e.attr("value") {
        let v: Option<Vec<f32>> = split_list(&a.value).map(parse_number).collect();
        return match v.as_deref() {
            Some([x]) => Ok(Vec3::splat(*x)),
            Some([x, y, z]) => Ok(Vec3::new(*x, *y, *z)),
            _ => Err(doc.sources.error(
                &a.loc,
                format!("expected three numbers \"x, y, z\", not `{}`", a.value),
            )),
        };
    }
    let mut v = Vec3::splat(default);
    for (i, axis) in ["x", "y", "z"].iter().enumerate() {
        if let Some(a) = e.attr(axis) {
            v[i] = parse_number(&a.value).ok_or_else(|| {
                doc.sources.error(
                    &a.loc,
                    format!("`{axis}` must be a number, not `{}`", a.value),
                )
            })?;
        }
    }
    Ok(v)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn camel_case_names() {
        assert_eq!(canonical_name("toWorld"), "to_world");
        assert_eq!(canonical_name("intIOR"), "int_ior");
        assert_eq!(canonical_name("sampleCount"), "sample_count");
        assert_eq!(canonical_name("max_depth"), "max_depth");
        assert_eq!(canonical_name("maxDepth"), "max_depth");
    }
}
