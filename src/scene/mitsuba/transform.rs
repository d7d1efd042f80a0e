//! `<transform>`: translate, rotate, scale, matrix and lookat, applied in document order (the
//! first element is applied to the object first: `<scale/><rotate/><translate/>` is T R S).

use super::document::{Document, Element};
use super::properties::{parse_number, split_list, xyz};
use crate::scene::SceneError;
use glam::{Mat4, Vec3, Vec4};

/// The matrix of a `<transform>` element.
pub fn parse_transform(doc: &Document, t: &Element) -> Result<Mat4, SceneError> {
    let mut m = Mat4::IDENTITY;
    for op in &t.children {
        let step = match op.tag.as_str() {
            "translate" => Mat4::from_translation(xyz(doc, op, 0.0)?),
            "scale" => Mat4::from_scale(xyz(doc, op, 1.0)?),
            "rotate" => {
                let angle = op
                    .attr("angle")
                    .ok_or_else(|| doc.sources.error(&op.loc, "<rotate> needs an angle (degrees)"))?;
                let degrees = parse_number(&angle.value).ok_or_else(|| {
                    doc.sources
                        .error(&angle.loc, format!("the angle must be a number, not `{}`", angle.value))
                })?;
                let axis = xyz(doc, op, 0.0)?;
                if axis.length_squared() == 0.0 {
                    return Err(doc.sources.error(&op.loc, "<rotate> needs a non-zero axis (x, y, z or value)"));
                }
                // glam's rotation is right-handed: counter-clockwise looking down the axis
                Mat4::from_axis_angle(axis.normalize(), degrees.to_radians())
            }
            "matrix" => {
                let a = op
                    .attr("value")
                    .ok_or_else(|| doc.sources.error(&op.loc, "<matrix> needs a value with 16 numbers"))?;
                let v: Option<Vec<f32>> = split_list(&a.value).map(parse_number).collect();
                match v.as_deref() {
                    // row-major in the file
                    Some(v) if v.len() == 16 => Mat4::from_cols_slice(v).transpose(),
                    Some(v) if v.len() == 9 => Mat4::from_cols(
                        Vec4::new(v[0], v[3], v[6], 0.0),
                        Vec4::new(v[1], v[4], v[7], 0.0),
                        Vec4::new(v[2], v[5], v[8], 0.0),
                        Vec4::W,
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
                let get = |name: &str, default: Option<Vec3>| -> Result<Vec3, SceneError> {
                    match op.attr(name) {
                        Some(a) => {
                            let v: Option<Vec<f32>> = split_list(&a.value).map(parse_number).collect();
                            match v.as_deref() {
                                Some([x, y, z]) => Ok(Vec3::new(*x, *y, *z)),
                                _ => Err(doc.sources.error(&a.loc, format!("`{name}` needs three numbers, not `{}`", a.value))),
                            }
                        }
                        None => default.ok_or_else(|| doc.sources.error(&op.loc, format!("<lookat> needs `{name}`"))),
                    }
                };
                let origin = get("origin", None)?;
                let target = get("target", None)?;
                let up = get("up", Some(Vec3::Y))?;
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
        return Err(doc.sources.error(&t.loc, "the transform has non-finite entries"));
    }
    Ok(m)
}

/// Mitsuba's look-at matrix: columns left = normalize(up x dir), up' = dir x left, dir,
/// origin (camera space: +x left, +y up, +z forward).
pub fn look_at(origin: Vec3, target: Vec3, up: Vec3) -> Option<Mat4> {
    let dir = (target - origin).try_normalize()?;
    let left = up.cross(dir).try_normalize()?;
    let new_up = dir.cross(left);
    Some(Mat4::from_cols(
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
    fn rotate_x_90_maps_z_to_minus_y() {
        let m = Mat4::from_axis_angle(Vec3::X, 90f32.to_radians());
        let v = m.transform_vector3(Vec3::Z);
        assert!((v - -Vec3::Y).length() < 1e-6);
        let w = m.transform_vector3(Vec3::Y);
        assert!((w - Vec3::Z).length() < 1e-6);
    }

    #[test]
    fn look_at_columns() {
        let m = look_at(Vec3::new(0.0, 0.0, 5.0), Vec3::ZERO, Vec3::Y).unwrap();
        // looking down -z with +y up: camera left is world -x... Mitsuba: left = up x dir
        assert!((m.x_axis.truncate() - Vec3::Y.cross(-Vec3::Z)).length() < 1e-6);
        assert!((m.z_axis.truncate() - -Vec3::Z).length() < 1e-6);
        assert_eq!(m.w_axis.truncate(), Vec3::new(0.0, 0.0, 5.0));
        assert!(look_at(Vec3::ZERO, Vec3::ZERO, Vec3::Y).is_none());
    }
}
