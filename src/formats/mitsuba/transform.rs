//! `<transform>`: translate, rotate, scale, matrix and lookat, applied in document order (the
//! first element is applied to the object first: `<scale/><rotate/><translate/>` is T R S).
//!
//! Composed in f64 and rounded to f32 once at the end, as Mitsuba does: a rotation by 90
//! degrees then has entries like cos = 6e-17 that vanish in the sum, so a rotated rectangle's
//! corners land exactly where they should and two walls meet without a gap.

use super::document::{Document, Element};
use super::properties::{split_list, xyz};
use crate::formats::SceneError;
use glam::{DMat4, DVec3, DVec4, Mat4};

/// The matrix of a `<transform>` element.
pub fn parse_transform(doc: &Document, t: &Element) -> Result<Mat4, SceneError> {
    let mut m = DMat4::IDENTITY;
    for op in &t.children {
        let step = match op.tag.as_str() {
            "translate" => DMat4::from_translation(xyz(doc, op, 0.0)?.as_dvec3()),
            "scale" => DMat4::from_scale(xyz(doc, op, 1.0)?.as_dvec3()),
            "rotate" => {
                let angle = op
                    .attr("angle")
                    .ok_or_else(|| doc.sources.error(&op.loc, "<rotate> needs an angle (degrees)"))?;
                let degrees = angle.value.trim().parse::<f64>().ok().ok_or_else(|| {
                    doc.sources
                        .error(&angle.loc, format!("the angle must be a number, not `{}`", angle.value))
                })?;
                let axis = xyz(doc, op, 0.0)?.as_dvec3();
                if axis.length_squared() == 0.0 {
                    return Err(doc.sources.error(&op.loc, "<rotate> needs a non-zero axis (x, y, z or value)"));
                }
                // glam's rotation is right-handed: counter-clockwise looking down the axis
                DMat4::from_axis_angle(axis.normalize(), degrees.to_radians())
            }
            "matrix" => {
                let a = op
                    .attr("value")
                    .ok_or_else(|| doc.sources.error(&op.loc, "<matrix> needs a value with 16 numbers"))?;
                let v: Option<Vec<f64>> = split_list(&a.value).map(|s| s.parse::<f64>().ok()).collect();
                match v.as_deref() {
                    // row-major in the file
                    Some(v) if v.len() == 16 => DMat4::from_cols_slice(v).transpose(),
                    Some(v) if v.len() == 9 => DMat4::from_cols(
                        DVec4::new(v[0], v[3], v[6], 0.0),
                        DVec4::new(v[1], v[4], v[7], 0.0),
                        DVec4::new(v[2], v[5], v[8], 0.0),
                        DVec4::W,
                    ),
                    _ => {
                        return Err(doc.sources.error(
                            &a.loc,
                            format!("a matrix needs 16 (or 9) numbers, row by row, not `{}`", a.value),
                        ))
                    }
                }
            }
            "lookat" => {
                let get = |name: &str, default: Option<DVec3>| -> Result<DVec3, SceneError> {
                    match op.attr(name) {
                        Some(a) => {
                            let v: Option<Vec<f64>> = split_list(&a.value).map(|s| s.parse::<f64>().ok()).collect();
                            match v.as_deref() {
                                Some([x, y, z]) => Ok(DVec3::new(*x, *y, *z)),
                                _ => Err(doc.sources.error(&a.loc, format!("`{name}` needs three numbers, not `{}`", a.value))),
                            }
                        }
                        None => default.ok_or_else(|| doc.sources.error(&op.loc, format!("<lookat> needs `{name}`"))),
                    }
                };
                let origin = get("origin", None)?;
                let target = get("target", None)?;
                let up = get("up", Some(DVec3::Y))?;
                look_at(origin, target, up).ok_or_else(|| {
                    doc.sources.error(&op.loc, "<lookat>: target must differ from origin, and up must not be parallel to the view")
                })?
            }
            other => {
                return Err(doc.sources.error(
                    &op.loc,
                    format!("unsupported transform operation <{other}> (supported: translate, rotate, scale, matrix, lookat)"),
                ))
            }
        };
        m = step * m;
    }
    if !m.is_finite() {
        return Err(doc
            .sources
            .error(&t.loc, "the transform has non-finite entries"));
    }
    Ok(m.as_mat4())
}

/// Mitsuba's look-at matrix: columns left = normalize(up x dir), up' = dir x left, dir,
/// origin (camera space: +x left, +y up, +z forward).
pub fn look_at(origin: DVec3, target: DVec3, up: DVec3) -> Option<DMat4> {
    let dir = (target - origin).try_normalize()?;
    let left = up.cross(dir).try_normalize()?;
    let new_up = dir.cross(left);
    Some(DMat4::from_cols(
        left.extend(0.0),
        new_up.extend(0.0),
        dir.extend(0.0),
        origin.extend(1.0),
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rotate_x_90_maps_z_to_minus_y_exactly() {
        // the cbox ceiling: rotate x 90, translate y 1; composed in f64 its corners are exact
        let m = (DMat4::from_translation(DVec3::Y)
            * DMat4::from_axis_angle(DVec3::X, 90f64.to_radians()))
        .as_mat4();
        assert_eq!(
            m.transform_point3(glam::Vec3::new(1.0, -1.0, 0.0)),
            glam::Vec3::new(1.0, 1.0, -1.0)
        );
        let v = m.transform_vector3(glam::Vec3::Z);
        assert!((v + glam::Vec3::Y).length() < 1e-7);
    }

    #[test]
    fn look_at_columns() {
        let m = look_at(DVec3::new(0.0, 0.0, 5.0), DVec3::ZERO, DVec3::Y).unwrap();
        // Mitsuba: left = up x dir
        assert!((m.x_axis.truncate() - DVec3::Y.cross(-DVec3::Z)).length() < 1e-12);
        assert!((m.z_axis.truncate() + DVec3::Z).length() < 1e-12);
        assert_eq!(m.w_axis.truncate(), DVec3::new(0.0, 0.0, 5.0));
        assert!(look_at(DVec3::ZERO, DVec3::ZERO, DVec3::Y).is_none());
    }
}
