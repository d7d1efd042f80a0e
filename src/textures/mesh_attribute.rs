//! Mitsuba's `mesh_attribute` texture: the colour a mesh carries per vertex or per face
//! (Mitsuba 3.9.1 `src/textures/mesh_attribute.cpp`, evaluated by its `Mesh::eval_attribute`).
//!
//! Parameters: `name`, `vertex_color` or `face_color` (Mitsuba's names: a PLY file's
//! `r, g, b` or `red, green, blue` colours of its vertices or faces, see
//! [`crate::shapes::meshio::ply`]), and `scale` (default 1), a factor on the value. A vertex
//! colour is interpolated over the triangle with the hit's barycentrics; a face colour is
//! that of the triangle's face. The values are used as the file has them, without sRGB
//! decoding (as Mitsuba does; integer colours are not scaled to [0, 1] either, as Mitsuba
//! warns).
//!
//! Where Mitsuba fails at render time (a shape without the attribute, or not a mesh), Snell
//! refuses the scene when it is loaded ([`check_shapes`]).
//! Mitsuba's other attributes (`vertex_*` and `face_*` of one or three fields from PLY
//! properties with postfixes) are not read.

use crate::materials::Material;
use crate::params::{Loc, Params, SceneError, Sources};
use crate::shapes::{ColorAttribute, Shapes, TriangleMesh};
use glam::Vec3;

/// A mesh's colour attribute as a texture.
#[derive(Clone, Debug, PartialEq)]
pub struct MeshAttribute {
    pub attribute: ColorAttribute,
    pub scale: f32,
    /// Where the texture was declared, for the error of a shape that lacks the attribute.
    pub loc: Loc,
}

impl MeshAttribute {
    pub fn from_params(p: &mut Params) -> Result<Self, SceneError> {
        let name = p.string(&["name"])?;
        let (name, loc) = p.required(name, "name")?;
        let attribute = match name.as_str() {
            "vertex_color" => ColorAttribute::Vertex,
            "face_color" => ColorAttribute::Face,
            other => {
                return Err(p.error(
                    &loc,
                    format!(
                    "unsupported mesh attribute `{other}`: expected `vertex_color` or `face_color`"
                ),
                ))
            }
        };
        Ok(MeshAttribute {
            attribute,
            scale: p.float_or(&["scale"], 1.0)?,
            loc: p.kind_loc.clone(),
        })
    }

    /// The value at `point` on triangle `triangle` of `mesh`.
    #[inline]
    pub fn eval(&self, mesh: &TriangleMesh, triangle: u32, point: Vec3) -> Vec3 {
        self.scale * mesh.color_at(self.attribute, triangle as usize, point)
    }
}

/// Refuses a scene in which a material reads a mesh attribute on a shape that lacks it (an
/// analytic shape, or a mesh without those colours), with an error at the texture.
pub fn check_shapes(
    materials: &[Material],
    shapes: &Shapes,
    sources: &Sources,
) -> Result<(), SceneError> {
    let attributes_of = |m: u32| -> Vec<&MeshAttribute> {
        materials[m as usize]
            .textures()
            .into_iter()
            .filter_map(|t| t.mesh_attribute())
            .collect()
    };
    let groups = shapes.groups.iter().map(|g| &g.shapes);
    let meshes = shapes
        .meshes
        .iter()
        .chain(groups.clone().flat_map(|s| &s.meshes));
    let analytic = shapes
        .analytic
        .iter()
        .chain(groups.flat_map(|s| &s.analytic));
    for mesh in meshes {
        if let Some(a) = attributes_of(mesh.material)
            .into_iter()
            .find(|a| !mesh.has_color(a.attribute))
        {
            return Err(sources.error(
                &a.loc,
                format!(
                    "mesh_attribute `{}`: a mesh of this material ({} triangles) has no such attribute (a PLY file's {} colours, `r, g, b` or `red, green, blue`)",
                    a.attribute.name(),
                    mesh.len(),
                    match a.attribute {
                        ColorAttribute::Vertex => "vertex",
                        ColorAttribute::Face => "face",
                    }
                ),
            ));
        }
    }
    for s in analytic {
        if let Some(a) = attributes_of(s.material).first() {
            return Err(sources.error(
                &a.loc,
                format!(
                    "mesh_attribute `{}`: a shape of this material is not a mesh",
                    a.attribute.name()
                ),
            ));
        }
    }
    Ok(())
}
