//! Triangle meshes with shared, indexed vertices: the shape kinds `obj`, `ply` and `mesh`
//! (a file, or positions and indices written in the scene), Mitsuba's `rectangle` and `cube`,
//! and Snell's `quad` and `box` ([`meshes_from_params`]); their surface at a hit, and their
//! sampling by area as area lights ([`MeshSampler`]).

use super::{PrimitiveId, ShapeSample, SurfaceHit, Triangle};
use crate::geometry::Aabb;
use crate::params::{Loc, Params, SceneError};
use crate::sampling::spherical_rectangle::{self, Rectangle, View};
use crate::sampling::spherical_triangle;
use crate::sampling::warp::uniform_triangle;
use glam::{Mat3, Mat4, Vec2, Vec3};

type Result<T> = std::result::Result<T, SceneError>;

/// The shape kinds whose geometry is a triangle mesh, of `material`: `rectangle` ([-1, 1]^2 in
/// z = 0, normal +z) and `cube` ([-1, 1]^3, outward faces) as Mitsuba has them; `quad`
/// (`corner`, `edge1`, `edge2`) and `box` (`min`, `max`); `obj`, `ply` and `mesh` (a
/// `filename`, or for `mesh` `positions`, `indices` and optional `normals`). Every one is
/// placed by `to_world` and turned inside out by `flip_normals`; mesh files take
/// `face_normals`, `flip_tex_coords` (default true, as Mitsuba: v becomes 1 - v) and
/// Snell's `shading` (`file`, `flat` or `smooth`). Degenerate triangles of files are skipped
/// with a warning added to `warnings`.
pub fn meshes_from_params(
    p: &mut Params,
    material: u32,
    warnings: &mut Vec<String>,
) -> Result<Vec<TriangleMesh>> {
    let mut meshes = match p.kind.as_str() {
        "rectangle" => vec![TriangleMesh::quad(
            Vec3::new(-1.0, -1.0, 0.0),
            2.0 * Vec3::X,
            2.0 * Vec3::Y,
            material,
        )],
        "cube" => vec![TriangleMesh::aabox(Vec3::splat(-1.0), Vec3::ONE, material)],
        "quad" => {
            let corner = p.vector(&["corner"])?;
            let corner = p.required(corner, "corner")?;
            let e1 = p.direction(&["edge1"])?;
            let e1 = p.required(e1, "edge1")?;
            let e2_loc = p.loc_of(&["edge2"]);
            let e2 = p.direction(&["edge2"])?;
            let e2 = p.required(e2, "edge2")?;
            if e1.cross(e2).length_squared() == 0.0 {
                return Err(p.error(
                    &e2_loc.expect("given"),
                    "degenerate quad: edge2 is parallel to edge1",
                ));
            }
            vec![TriangleMesh::quad(corner, e1, e2, material)]
        }
        "box" => {
            let min = p.vector(&["min"])?;
            let min = p.required(min, "min")?;
            let max_loc = p.loc_of(&["max"]);
            let max = p.vector(&["max"])?;
            let max = p.required(max, "max")?;
            if !max.cmpgt(min).all() {
                return Err(p.error(
                    &max_loc.expect("given"),
                    "every coordinate of max must be greater than min's",
                ));
            }
            vec![TriangleMesh::aabox(min, max, material)]
        }
        "triangle" => vec![Triangle::mesh_from_params(p, material)?],
        "obj" | "ply" | "serialized" | "mesh" => mesh_files_from_params(p, material, warnings)?,
        _ => return Err(p.unknown_kind(super::KINDS)),
    };
    let to_world = p.to_world()?;
    let flip = p.boolean_or(&["flip_normals"], false)?;
    for mesh in &mut meshes {
        mesh.place(&to_world, flip);
        if mesh.positions.iter().any(|v| !v.is_finite()) {
            return Err(p.error_at_kind("the shape's vertices are not finite after its to_world"));
        }
    }
    // after the placement: smooth normals are those of the placed mesh
    if matches!(p.kind.as_str(), "obj" | "ply" | "serialized" | "mesh") {
        shading_from_params(p, &mut meshes)?;
    }
    Ok(meshes)
}

/// The meshes of a file, or of positions and indices written in the scene (`mesh` only).
fn mesh_files_from_params(
    p: &mut Params,
    material: u32,
    warnings: &mut Vec<String>,
) -> Result<Vec<TriangleMesh>> {
    let flip_v = p.boolean(&["flip_tex_coords"])?;
    // Mitsuba 3.9.1 flips v by default for OBJ files only (src/shapes/obj.cpp; its ply and
    // serialized plugins keep the file's v)
    let mut flip_v_default = false;
    let mut meshes = match p.string(&["filename", "file"])? {
        Some((name, loc)) => {
            for inline in ["positions", "indices", "normals"] {
                if let Some(at) = p.loc_of(&[inline]) {
                    return Err(p.error(
                        &at,
                        format!("`{inline}` cannot be given with a file: a mesh is read from its file, or written as positions and indices"),
                    ));
                }
            }
            let path = p.sources.resolve(&loc, &name)?;
            // the plugin names the format, as in Mitsuba (its `ply` plugin reads a file of
            // any name as PLY); the generic `mesh` goes by the file's extension
            let loaded = match p.kind.as_str() {
                "serialized" => {
                    let index = shape_index(p)?;
                    super::meshio::serialized::load_serialized(&path, index, material)
                }
                "obj" => {
                    flip_v_default = true;
                    super::meshio::obj::load_obj(&path, material)
                }
                "ply" => super::meshio::ply::load_ply(&path, material),
                _ => {
                    flip_v_default = super::meshio::is_obj(&path);
                    super::meshio::load_mesh(&path, material)
                }
            }
            .map_err(|err| p.error(&loc, err.to_string()))?;
            warnings.extend(loaded.warnings);
            if loaded.degenerate > 0 {
                warnings.push(format!(
                    "warning: {}: skipped {} degenerate triangles",
                    path.display(),
                    loaded.degenerate
                ));
            }
            loaded.meshes.into_iter().map(|m| m.mesh).collect()
        }
        None if p.kind == "mesh" => vec![inline_mesh_from_params(p, material)?],
        None => return Err(p.error_at_kind(format!("a {} shape needs a filename", p.kind))),
    };
    if flip_v.unwrap_or(flip_v_default) {
        for uv in meshes.iter_mut().flat_map(|m| &mut m.uvs) {
            uv.y = 1.0 - uv.y;
        }
    }
    Ok(meshes)
}

/// `face_normals` (Mitsuba) and `shading` (Snell's: `file`, the file's normals; `flat`, none;
/// `smooth`, computed from the placed triangles). Where neither is given, a Mitsuba scene does
/// as Mitsuba 3.9.1 does (src/shapes/obj.cpp, ply.cpp, serialized.cpp): a mesh whose file has
/// no normals gets computed ones; a TOML scene keeps such a mesh flat.
fn shading_from_params(p: &mut Params, meshes: &mut [TriangleMesh]) -> Result<()> {
    let face_normals = p.boolean_or(&["face_normals"], false)?;
    let shading = p.string(&["shading"])?;
    match shading.as_ref().map(|(s, loc)| (s.as_str(), loc)) {
        None if p.kind_word == "plugin" && p.kind != "mesh" => {
            for m in meshes.iter_mut().filter(|m| m.normals.is_empty()) {
                m.compute_smooth_normals();
            }
        }
        None | Some(("file", _)) => {}
        Some(("flat", _)) => meshes.iter_mut().for_each(|m| m.normals.clear()),
        Some(("smooth", _)) => meshes.iter_mut().for_each(|m| m.compute_smooth_normals()),
        Some((other, loc)) => {
            return Err(p.error(
                loc,
                format!("unknown shading `{other}` (expected \"file\", \"flat\" or \"smooth\")"),
            ))
        }
    }
    if face_normals {
        meshes.iter_mut().for_each(|m| m.normals.clear());
    }
    Ok(())
}

/// `shape_index` of a `serialized` shape: which of the file's meshes (default 0, the first).
fn shape_index(p: &mut Params) -> Result<u32> {
    let loc = p.loc_of(&["shape_index"]);
    match p.integer(&["shape_index"])? {
        None => Ok(0),
        Some(i) if (0..=u32::MAX as i64).contains(&i) => Ok(i as u32),
        Some(i) => Err(p.error(
            &loc.expect("given"),
            format!("shape_index must be 0 or more, not {i}"),
        )),
    }
}

/// Rows of three numbers as points, or the error at `loc` naming the first that is not
/// finite.
fn points(p: &Params, rows: &[Vec<f64>], loc: &Loc, what: &str) -> Result<Vec<Vec3>> {
    let v: Vec<Vec3> = rows
        .iter()
        .map(|r| Vec3::new(r[0] as f32, r[1] as f32, r[2] as f32))
        .collect();
    if let Some(i) = v.iter().position(|q| !q.is_finite()) {
        return Err(p.error(
            loc,
            format!("{what} {i} is not finite: {:?}", v[i].to_array()),
        ));
    }
    Ok(v)
}

/// A mesh written in the scene: `positions`, `indices` (three a triangle, anticlockwise
/// seen from the front) and optional unit `normals`, one a position.
fn inline_mesh_from_params(p: &mut Params, material: u32) -> Result<TriangleMesh> {
    let ps = p.rows(&["positions"], 3)?;
    let (ps, ps_loc) = p.required(ps, "positions")?;
    let positions = points(p, &ps, &ps_loc, "position")?;
    let is = p.rows(&["indices"], 3)?;
    let (is, is_loc) = p.required(is, "indices")?;
    let mut indices = Vec::with_capacity(is.len());
    for (t, row) in is.iter().enumerate() {
        let mut tri = [0u32; 3];
        for (k, &i) in row.iter().enumerate() {
            if !(i >= 0.0 && i.fract() == 0.0 && i <= u32::MAX as f64) {
                return Err(p.error(
                    &is_loc,
                    format!("triangle {t}: vertex indices must be whole numbers from 0, not {i}"),
                ));
            }
            tri[k] = i as u32;
        }
        if let Some(&bad) = tri.iter().find(|&&i| i as usize >= positions.len()) {
            return Err(p.error(
                &is_loc,
                format!(
                    "triangle {t} uses vertex {bad}, but there are only {} positions",
                    positions.len()
                ),
            ));
        }
        let [a, b, c] = tri.map(|i| positions[i as usize]);
        if Triangle::new(a, b, c).is_degenerate() {
            return Err(p.error(
                &is_loc,
                format!(
                    "triangle {t} ({tri:?}) is degenerate: its vertices are collinear or coincide"
                ),
            ));
        }
        indices.push(tri);
    }
    let normals = match p.rows(&["normals"], 3)? {
        None => Vec::new(),
        Some((ns, loc)) => {
            if ns.len() != positions.len() {
                return Err(p.error(
                    &loc,
                    format!(
                        "normals must have one entry per position ({}), not {}",
                        positions.len(),
                        ns.len()
                    ),
                ));
            }
            let normals: Vec<Vec3> = ns
                .iter()
                .map(|r| Vec3::new(r[0] as f32, r[1] as f32, r[2] as f32).normalize_or_zero())
                .collect();
            if normals.iter().any(|n| *n == Vec3::ZERO || !n.is_finite()) {
                return Err(p.error(&loc, "normals must be finite, non-zero vectors"));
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

/// A mesh of triangles over shared vertices, with one material.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct TriangleMesh {
    pub positions: Vec<Vec3>,
    /// Vertex indices of each triangle, anticlockwise seen from the front (see `triangle`).
    pub indices: Vec<[u32; 3]>,
    /// Per-vertex unit normals for smooth shading, or empty for flat shading.
    pub normals: Vec<Vec3>,
    /// Per-vertex texture coordinates, or empty: then a triangle's texture coordinates are
    /// its barycentrics (u of p_B, v of p_C), as in Mitsuba.
    pub uvs: Vec<Vec2>,
    /// Mitsuba's `vertex_color` attribute: an RGB colour per vertex (a PLY file's `r, g, b`
    /// or `red, green, blue`), or empty.
    pub vertex_colors: Vec<Vec3>,
    /// Mitsuba's `face_color` attribute: an RGB colour per triangle (that of the file's face
    /// it comes from), or empty.
    pub face_colors: Vec<Vec3>,
    pub material: u32,
}

/// A colour attribute of a mesh, as Mitsuba names them for its `mesh_attribute` texture.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ColorAttribute {
    /// `vertex_color`: interpolated over a triangle with the hit's barycentrics.
    Vertex,
    /// `face_color`: constant over each triangle.
    Face,
}

impl ColorAttribute {
    /// Mitsuba's name of the attribute.
    pub fn name(self) -> &'static str {
        match self {
            ColorAttribute::Vertex => "vertex_color",
            ColorAttribute::Face => "face_color",
        }
    }
}

impl TriangleMesh {
    #[inline]
    pub fn triangle(&self, i: usize) -> Triangle {
        let [a, b, c] = self.indices[i];
        Triangle::new(
            self.positions[a as usize],
            self.positions[b as usize],
            self.positions[c as usize],
        )
    }

    pub fn len(&self) -> usize {
        self.indices.len()
    }

    /// Whether the mesh has the colour attribute `a`.
    pub fn has_color(&self, a: ColorAttribute) -> bool {
        match a {
            ColorAttribute::Vertex => !self.vertex_colors.is_empty(),
            ColorAttribute::Face => !self.face_colors.is_empty(),
        }
    }

    /// The colour attribute `a` at `point` on triangle `i` (zero if the mesh has none): a
    /// vertex colour interpolated as Mitsuba's `Mesh::eval_attribute` does,
    /// (1 - b1 - b2) c_A + b1 c_B + b2 c_C, with the barycentrics (b1, b2) of the point (recomputed here, so
    /// that hits need not carry them: only this texture reads them).
    pub fn color_at(&self, a: ColorAttribute, i: usize, point: Vec3) -> Vec3 {
        match a {
            ColorAttribute::Face => self.face_colors.get(i).copied().unwrap_or(Vec3::ZERO),
            ColorAttribute::Vertex if self.vertex_colors.is_empty() => Vec3::ZERO,
            ColorAttribute::Vertex => {
                let (b1, b2) = self.triangle(i).barycentrics(point);
                let [a, b, c] = self.indices[i].map(|k| self.vertex_colors[k as usize]);
                (1.0 - b1 - b2) * a + b1 * b + b2 * c
            }
        }
    }

    pub fn is_empty(&self) -> bool {
        self.indices.is_empty()
    }

    pub fn bounds(&self) -> Aabb {
        Aabb::from_points(&self.positions)
    }

    /// The shading normal at barycentrics (u, v) of triangle `i`: interpolated vertex normals
    /// where the mesh has them, else `geo_normal`. It is turned to the side of `geo_normal`
    /// (vertex normals may disagree with the winding).
    #[inline]
    pub fn shading_normal(&self, i: usize, u: f32, v: f32, geo_normal: Vec3) -> Vec3 {
        if self.normals.is_empty() {
            return geo_normal;
        }
        let [a, b, c] = self.indices[i];
        let n = (1.0 - u - v) * self.normals[a as usize]
            + u * self.normals[b as usize]
            + v * self.normals[c as usize];
        let n = n.normalize_or_zero();
        if n == Vec3::ZERO {
            geo_normal
        } else if n.dot(geo_normal) < 0.0 {
            -n
        } else {
            n
        }
    }

    /// The surface at the hit (t, barycentrics u, v) of triangle `i` of this mesh, which is
    /// mesh `mesh` of the scene; its texture coordinates and their derivatives if `with_uv`.
    #[inline(always)]
    pub fn surface(
        &self,
        i: usize,
        t: f32,
        u: f32,
        v: f32,
        mesh: u32,
        with_uv: bool,
    ) -> SurfaceHit {
        let tri = self.triangle(i);
        let n = tri.normal().normalize();
        let (uv, dpdu, dpdv) = if with_uv {
            self.parametrisation(i, &tri, u, v)
        } else {
            (Vec2::ZERO, Vec3::ZERO, Vec3::ZERO)
        };
        SurfaceHit {
            t,
            point: tri.point_at(u, v),
            geo_normal: n,
            shading_normal: self.shading_normal(i, u, v, n),
            uv,
            dpdu,
            dpdv,
            material: self.material,
            prim: PrimitiveId::Triangle {
                mesh,
                index: i as u32,
            },
        }
    }

    /// The texture coordinates at barycentrics (u, v) of triangle `i`, and dp/du, dp/dv: from
    /// the vertices' texture coordinates by solving the 2 x 2 system of the edges (pbrt-v4,
    /// section 6.5.3), or the edges p_B - p_A and p_C - p_A themselves where the mesh has
    /// none or they are degenerate.
    #[inline(always)]
    fn parametrisation(&self, i: usize, tri: &Triangle, u: f32, v: f32) -> (Vec2, Vec3, Vec3) {
        let (e1, e2) = (tri.b - tri.a, tri.c - tri.a);
        if self.uvs.is_empty() {
            return (Vec2::new(u, v), e1, e2);
        }
        let [a, b, c] = self.indices[i].map(|k| self.uvs[k as usize]);
        let uv = (1.0 - u - v) * a + u * b + v * c;
        let (d1, d2) = (b - a, c - a);
        let det = d1.x * d2.y - d1.y * d2.x;
        if det.abs() < 1e-12 || !det.is_finite() {
            return (uv, e1, e2);
        }
        let inv = 1.0 / det;
        let dpdu = (d2.y * e1 - d1.y * e2) * inv;
        let dpdv = (d1.x * e2 - d2.x * e1) * inv;
        (uv, dpdu, dpdv)
    }

    /// Moves the mesh by `to_world` (normals by its inverse transpose), and turns it inside
    /// out if `flip` (the winding reversed, the normals negated).
    pub fn place(&mut self, to_world: &Mat4, flip: bool) {
        let normal_matrix = Mat3::from_mat4(*to_world).inverse().transpose();
        for v in &mut self.positions {
            *v = to_world.transform_point3(*v);
        }
        for n in &mut self.normals {
            *n = (normal_matrix * *n).normalize_or_zero();
        }
        if flip {
            for t in &mut self.indices {
                t.swap(1, 2);
            }
            for n in &mut self.normals {
                *n = -*n;
            }
        }
    }

    /// Replaces the vertex normals by smooth ones, as Mitsuba 3.9.1 computes them
    /// (`Mesh::recompute_vertex_normals`, src/render/mesh.cpp, after G. Thürmer and
    /// C. A. Wüthrich, "Computing Vertex Normals from Polygonal Facets", JGT 3(1), 1998): each
    /// vertex gets the sum of the unit normals of the triangles around it, each weighted by the
    /// triangle's angle at that vertex, normalised. Unlike area weighting this does not depend
    /// on how the faces around a vertex happen to be triangulated.
    pub fn compute_smooth_normals(&mut self) {
        let mut normals = vec![Vec3::ZERO; self.positions.len()];
        for i in 0..self.len() {
            let t = self.triangle(i);
            let n = t.normal().normalize_or_zero();
            if n == Vec3::ZERO {
                continue;
            }
            let corners = [(t.a, t.b, t.c), (t.b, t.c, t.a), (t.c, t.a, t.b)];
            for (&v, (at, next, prev)) in self.indices[i].iter().zip(corners) {
                let angle = unit_angle((next - at).normalize(), (prev - at).normalize());
                normals[v as usize] += angle * n;
            }
        }
        for n in &mut normals {
            *n = n.normalize_or_zero();
        }
        self.normals = normals;
    }

    /// Unshared vertices: every three consecutive positions are a triangle (a "soup").
    pub fn soup(positions: Vec<Vec3>, material: u32) -> Self {
        let n = (positions.len() / 3) as u32;
        TriangleMesh {
            positions,
            indices: (0..n).map(|i| [3 * i, 3 * i + 1, 3 * i + 2]).collect(),
            material,
            ..TriangleMesh::default()
        }
    }

    /// A parallelogram with corners `corner`, `corner + e1`, `corner + e1 + e2`, `corner + e2`:
    /// two triangles whose front side is e1 x e2.
    pub fn quad(corner: Vec3, e1: Vec3, e2: Vec3, material: u32) -> Self {
        TriangleMesh {
            positions: vec![corner, corner + e1, corner + e1 + e2, corner + e2],
            indices: vec![[0, 1, 2], [0, 2, 3]],
            // u along e1, v along e2: Mitsuba's rectangle, uv = ((x + 1) / 2, (y + 1) / 2)
            // (Mitsuba 3.9.1 src/shapes/rectangle.cpp)
            uvs: vec![
                Vec2::new(0.0, 0.0),
                Vec2::new(1.0, 0.0),
                Vec2::new(1.0, 1.0),
                Vec2::new(0.0, 1.0),
            ],
            material,
            ..TriangleMesh::default()
        }
    }

    /// The axis-aligned box [min, max]: 12 triangles with outward front faces.
    pub fn aabox(min: Vec3, max: Vec3, material: u32) -> Self {
        let p = |x: bool, y: bool, z: bool| {
            Vec3::new(
                if x { max.x } else { min.x },
                if y { max.y } else { min.y },
                if z { max.z } else { min.z },
            )
        };
        // vertex i has x = bit 0, y = bit 1, z = bit 2
        let positions = (0..8)
            .map(|i| p(i & 1 != 0, i & 2 != 0, i & 4 != 0))
            .collect();
        // each face anticlockwise seen from outside
        let faces: [[u32; 4]; 6] = [
            [0, 4, 6, 2], // -x
            [1, 3, 7, 5], // +x
            [0, 1, 5, 4], // -y
            [2, 6, 7, 3], // +y
            [0, 2, 3, 1], // -z
            [4, 5, 7, 6], // +z
        ];
        let indices = faces
            .iter()
            .flat_map(|&[a, b, c, d]| [[a, b, c], [a, c, d]])
            .collect();
        TriangleMesh {
            positions,
            indices,
            material,
            ..TriangleMesh::default()
        }
    }
}

/// The angle between unit vectors `a` and `b`, accurate also near 0 and π (Dr.Jit's
/// `unit_angle`, which Mitsuba's vertex normals use): 2 asin(|a - b| / 2), or
/// π - 2 asin(|a + b| / 2) for obtuse angles.
#[inline]
fn unit_angle(a: Vec3, b: Vec3) -> f32 {
    if a.dot(b) >= 0.0 {
        2.0 * (0.5 * (a - b).length()).min(1.0).asin()
    } else {
        std::f32::consts::PI - 2.0 * (0.5 * (a + b).length()).min(1.0).asin()
    }
}

/// A mesh's triangles as an area light samples them: a triangle chosen in proportion to its
/// area (by the cumulative areas `cdf`), then a point of it: by the solid angle it subtends
/// from the receiver (J. Arvo 1995, [`spherical_triangle`]) where that is in
/// [`spherical_triangle::MIN_SOLID_ANGLE`, `MAX_SOLID_ANGLE`], the receiver is near the
/// triangle (nearer than its longest edge) and `by_solid_angle` is set, else uniformly by
/// area. `normals` are the triangles' unit geometric normals (0 for a degenerate one),
/// computed once rather than for every sample.
///
/// A mesh that is one rectangle (two triangles, as Mitsuba's `rectangle` and Snell's `quad`
/// are, found by [`Rectangle::from_triangles`]) is sampled as a whole by the solid angle it
/// subtends (Ureña et al. 2013, [`spherical_rectangle`]) under the same conditions
/// (`NEAR_RECTANGLE` from its centre), and by area elsewhere.
///
/// Mitsuba samples triangles and rectangles by area only; by solid angle the estimator loses
/// the factor distance^2 / cos that makes receivers near a large light noisy.
#[derive(Clone, Debug, PartialEq)]
pub struct MeshSampler {
    cdf: Vec<f32>,
    normals: Vec<Vec3>,
    /// The total area.
    pub area: f32,
    /// The squared length of each triangle's longest edge.
    extents: Vec<f32>,
    /// Whether triangles are sampled by solid angle where it fits (else always by area).
    pub by_solid_angle: bool,
    /// The mesh as one rectangle, if it is one.
    pub rectangle: Option<RectangleSampler>,
}

/// An emissive rectangle as [`MeshSampler`] samples it by solid angle.
#[derive(Clone, Debug, PartialEq)]
pub struct RectangleSampler {
    pub rectangle: Rectangle,
    centre: Vec3,
    /// The squared diagonal times `near`.
    near_diagonal_squared: f32,
    /// The front's unit normal.
    normal: Vec3,
}

impl RectangleSampler {
    /// The rectangle's view from `p` and its solid angle, if it is sampled that way from
    /// `p`: nearer than `NEAR_RECTANGLE` diagonals to its centre, and a solid angle in
    /// [`spherical_rectangle::MIN_SOLID_ANGLE`, `MAX_SOLID_ANGLE`].
    #[inline]
    fn solid_angle_at(&self, p: Vec3) -> Option<(View, f64)> {
        if !self.is_near(p) {
            return None;
        }
        let view = self.rectangle.view(p);
        let omega = view.solid_angle();
        let range = spherical_rectangle::MIN_SOLID_ANGLE as f64
            ..=spherical_rectangle::MAX_SOLID_ANGLE as f64;
        range.contains(&omega).then_some((view, omega))
    }

    /// Whether `p` is near enough to the rectangle to sample it by solid angle: tested at
    /// the caller, before the call to [`RectangleSampler::sample`] (the call from every
    /// receiver of the Cornell box, which is far from its light, cost 1% of its render).
    #[inline(always)]
    fn is_near(&self, p: Vec3) -> bool {
        (self.centre - p).length_squared() <= self.near_diagonal_squared
    }

    /// The direction from `p` uniform in the rectangle's solid angle, if it is sampled that
    /// way from `p`.
    #[inline(never)]
    fn sample(&self, p: Vec3, u: (f32, f32)) -> Option<ShapeSample> {
        let (view, omega) = self.solid_angle_at(p)?;
        let (wi, point) = self.rectangle.sample(p, &view, omega, u);
        Some(ShapeSample::SolidAngle {
            wi,
            point,
            normal: self.normal,
            pdf: (1.0 / omega) as f32,
        })
    }

    /// The solid-angle density 1 / Ω with which [`RectangleSampler::sample`] picks its
    /// directions from `p`, if it samples that way from `p`.
    #[inline(never)]
    fn solid_angle_pdf(&self, p: Vec3) -> Option<f32> {
        let (_, omega) = self.solid_angle_at(p)?;
        Some((1.0 / omega) as f32)
    }

    /// Samples by solid angle from receivers nearer to the centre than `near` diagonals.
    pub fn set_near(&mut self, near: f32) {
        self.near_diagonal_squared = near * near * self.rectangle.diagonal_squared();
    }
}

/// A triangle is sampled by solid angle from receivers closer to its first vertex than its
/// longest edge: the squared distance times `NEAR` is below the squared edge. Sampling by
/// solid angle costs about six times as much as by area (two thirds of it in dependent
/// square roots and divisions), which pays only where the factor distance^2 / cos varies
/// much over the triangle. (Measured on `scenes/bench/near_light.xml` and Mitsuba's Cornell
/// box, tests/light_sampling.rs: from twice the edge, `NEAR` 0.25, the Cornell box rendered
/// 1.2 times slower for 2.5% less noise.)
const NEAR: f32 = 1.0;

/// A rectangle is sampled by solid angle from receivers nearer to its centre than this many
/// diagonals. Its spherical sample costs about 3.7 times one by area (a pair of spherical
/// triangles 4.5), so that it pays only near. Measured (tests/light_sampling.rs, relative MSE
/// at 64 spp against area sampling, and CPU time): within 1 diagonal, Mitsuba's Cornell box
/// 1.00 (its light is far from nearly everything) for 1.04 times the time, `wall_light.xml`
/// 0.875 for 1.18, `near_light.xml` 0.453 for 1.38; within 2, 0.971, 0.857 and 0.453 for
/// 1.24, 1.35 and 1.45 times the time: worse at equal time.
pub const NEAR_RECTANGLE: f32 = 1.0;

impl MeshSampler {
    /// The table of `mesh`, which must not be empty.
    pub fn new(mesh: &TriangleMesh) -> Self {
        let mut cdf = Vec::with_capacity(mesh.len());
        let mut normals = Vec::with_capacity(mesh.len());
        let mut extents = Vec::with_capacity(mesh.len());
        let mut total = 0.0f32;
        for t in 0..mesh.len() {
            let tri = mesh.triangle(t);
            let n = tri.normal();
            total += 0.5 * n.length();
            cdf.push(total);
            normals.push(n.normalize_or_zero());
            extents.push(
                (tri.b - tri.a)
                    .length_squared()
                    .max((tri.c - tri.b).length_squared())
                    .max((tri.a - tri.c).length_squared()),
            );
        }
        let rectangle = match mesh.len() {
            2 => {
                let [a, b] = [0, 1].map(|t| {
                    let tri = mesh.triangle(t);
                    [tri.a, tri.b, tri.c]
                });
                Rectangle::from_triangles(a, b).map(|rectangle| {
                    let mut r = RectangleSampler {
                        rectangle,
                        centre: rectangle.centre(),
                        near_diagonal_squared: 0.0,
                        normal: rectangle.z.as_vec3(),
                    };
                    r.set_near(NEAR_RECTANGLE);
                    r
                })
            }
            _ => None,
        };
        MeshSampler {
            cdf,
            normals,
            extents,
            area: total,
            by_solid_angle: true,
            rectangle,
        }
    }

    /// Whether triangle `t` may be sampled by solid angle from `p` (`by_solid_angle` set and
    /// `p` near it, `NEAR`): tested at the callers, before the call to the solid-angle code,
    /// as [`RectangleSampler::is_near`].
    // negated, so that a NaN distance goes on to the solid angle's own tests as before
    #[allow(clippy::neg_cmp_op_on_partial_ord)]
    #[inline(always)]
    fn is_near_triangle(&self, mesh: &TriangleMesh, t: usize, p: Vec3) -> bool {
        let a = mesh.positions[mesh.indices[t][0] as usize];
        self.by_solid_angle && !((a - p).length_squared() * NEAR > self.extents[t])
    }

    /// The area of triangle `t`.
    #[inline]
    fn triangle_area(&self, mesh: &TriangleMesh, t: usize) -> f32 {
        0.5 * mesh.triangle(t).normal().length()
    }

    /// The directions from `p` to the vertices of triangle `t` and the solid angle they
    /// span, if the triangle is sampled that way from `p`: where the receiver is close
    /// enough for the factor distance^2 / cos of area sampling to vary much over the
    /// triangle (`NEAR`; further away area sampling is nearly as good and cheaper), and
    /// the solid angle is in
    /// [`spherical_triangle::MIN_SOLID_ANGLE`, `MAX_SOLID_ANGLE`].
    #[inline]
    fn solid_angle_at(&self, mesh: &TriangleMesh, t: usize, p: Vec3) -> Option<([Vec3; 3], f32)> {
        if !self.is_near_triangle(mesh, t, p) {
            return None;
        }
        let tri = mesh.triangle(t);
        let dirs = spherical_triangle::directions_from(p, [tri.a, tri.b, tri.c])?;
        let omega = spherical_triangle::solid_angle(dirs[0], dirs[1], dirs[2]);
        (spherical_triangle::MIN_SOLID_ANGLE..=spherical_triangle::MAX_SOLID_ANGLE)
            .contains(&omega)
            .then_some((dirs, omega))
    }

    /// A point of `mesh` for a receiver at `p`: `u_choice` picks the triangle (in proportion
    /// to its area), `u` the point on it, by solid angle or by area (see the type's notes).
    #[inline(always)]
    pub fn sample(
        &self,
        mesh: &TriangleMesh,
        p: Vec3,
        u_choice: f32,
        u: (f32, f32),
    ) -> ShapeSample {
        let target = u_choice * self.area;
        let t = self
            .cdf
            .partition_point(|&c| c < target)
            .min(self.cdf.len() - 1);
        if self.by_solid_angle {
            // a rectangle, by its solid angle or else by area (never as two triangles)
            match &self.rectangle {
                Some(r) => {
                    if r.is_near(p) {
                        if let Some(s) = r.sample(p, u) {
                            return s;
                        }
                    }
                }
                None => {
                    if self.is_near_triangle(mesh, t, p) {
                        if let Some(s) = self.sample_solid_angle(mesh, t, p, u) {
                            return s;
                        }
                    }
                }
            }
        }
        let (b1, b2) = uniform_triangle(u);
        ShapeSample::Area {
            point: mesh.triangle(t).point_at(b1, b2),
            normal: self.normals[t],
            pdf: 1.0 / self.area,
        }
    }

    /// The solid-angle sample of triangle `t` (chosen with probability area_t / area), if
    /// it is sampled that way from `p`.
    #[inline(never)]
    fn sample_solid_angle(
        &self,
        mesh: &TriangleMesh,
        t: usize,
        p: Vec3,
        u: (f32, f32),
    ) -> Option<ShapeSample> {
        let ([a, b, c], omega) = self.solid_angle_at(mesh, t, p)?;
        let wi = spherical_triangle::sample(a, b, c, omega, u)?;
        // where the direction meets the triangle's plane
        let tri = mesh.triangle(t);
        let n = self.normals[t];
        let along = n.dot(wi);
        if along == 0.0 {
            return None;
        }
        let distance = n.dot(tri.a - p) / along;
        if distance.partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater) {
            return None;
        }
        let choice = self.triangle_area(mesh, t) / self.area;
        Some(ShapeSample::SolidAngle {
            wi,
            point: p + distance * wi,
            normal: n,
            pdf: choice / omega,
        })
    }

    /// The solid-angle density with which [`MeshSampler::sample`] for a receiver at `p`
    /// reaches the point `q` of triangle `t` in the unit direction `wi` with the unit
    /// geometric normal `n`.
    ///
    /// The near tests come first, inline; the solid angle's density is computed out of line
    /// (the Cornell box's receivers are nearly all far from its light).
    #[inline]
    pub fn pdf(&self, mesh: &TriangleMesh, t: usize, p: Vec3, q: Vec3, wi: Vec3, n: Vec3) -> f32 {
        if self.by_solid_angle {
            let by_solid_angle = match &self.rectangle {
                Some(r) if r.is_near(p) => r.solid_angle_pdf(p),
                Some(_) => None,
                None if self.is_near_triangle(mesh, t, p) => {
                    self.triangle_solid_angle_pdf(mesh, t, p)
                }
                None => None,
            };
            if let Some(pdf) = by_solid_angle {
                return pdf;
            }
        }
        let cos = n.dot(wi).abs();
        if cos == 0.0 {
            return 0.0;
        }
        (q - p).length_squared() / (cos * self.area)
    }

    /// The solid-angle density of triangle `t` seen from `p` (chosen with probability
    /// area_t / area), if it is sampled that way from `p`.
    #[inline(never)]
    fn triangle_solid_angle_pdf(&self, mesh: &TriangleMesh, t: usize, p: Vec3) -> Option<f32> {
        let (_, omega) = self.solid_angle_at(mesh, t, p)?;
        Some(self.triangle_area(mesh, t) / self.area / omega)
    }

    /// The triangle and barycentrics of the point `sample` picks with the same numbers (for
    /// area lights that need more of the surface there: a textured emission's uv).
    pub fn sample_triangle(&self, u_choice: f32, u: (f32, f32)) -> (usize, f32, f32) {
        let target = u_choice * self.area;
        let t = self
            .cdf
            .partition_point(|&c| c < target)
            .min(self.cdf.len() - 1);
        let (b1, b2) = uniform_triangle(u);
        (t, b1, b2)
    }

    /// The unit geometric normal of triangle `t`.
    pub fn normal(&self, t: usize) -> Vec3 {
        self.normals[t]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn box_faces_point_outwards() {
        let m = TriangleMesh::aabox(Vec3::splat(-1.0), Vec3::new(1.0, 2.0, 3.0), 0);
        assert_eq!(m.len(), 12);
        let centre = Vec3::new(0.0, 0.5, 1.0);
        for i in 0..m.len() {
            let t = m.triangle(i);
            let n = t.normal();
            let face_centre = (t.a + t.b + t.c) / 3.0;
            assert!(
                n.dot(face_centre - centre) > 0.0,
                "triangle {i} faces inwards"
            );
        }
    }

    #[test]
    fn a_soup_takes_its_positions_three_at_a_time() {
        let p: Vec<Vec3> = (0..6).map(|i| Vec3::splat(i as f32)).collect();
        let m = TriangleMesh::soup(p, 7);
        assert_eq!(m.indices, vec![[0, 1, 2], [3, 4, 5]]);
        assert_eq!(
            (m.triangle(1).a, m.triangle(1).c),
            (Vec3::splat(3.0), Vec3::splat(5.0))
        );
        assert_eq!(m.material, 7);
    }

    /// Without texture coordinates a triangle's are its barycentrics and dp/du, dp/dv its
    /// edges; with them, dp/du and dp/dv are the derivatives of the linear map they define.
    #[test]
    fn texture_coordinates_and_their_derivatives() {
        let mut m = TriangleMesh::quad(Vec3::ZERO, 2.0 * Vec3::X, 3.0 * Vec3::Y, 0);
        // a quad's own: (u, v) along its edges, as Mitsuba's rectangle
        assert_eq!(m.uvs.len(), 4);
        m.uvs.clear();
        let h = m.surface(0, 1.0, 0.25, 0.5, 0, true);
        assert_eq!(h.uv, Vec2::new(0.25, 0.5));
        assert_eq!((h.dpdu, h.dpdv), (2.0 * Vec3::X, Vec3::new(2.0, 3.0, 0.0)));
        m = TriangleMesh::quad(Vec3::ZERO, 2.0 * Vec3::X, 3.0 * Vec3::Y, 0);
        for i in 0..2 {
            let h = m.surface(i, 1.0, 0.2, 0.3, 0, true);
            assert!((h.dpdu - 2.0 * Vec3::X).length() < 1e-6, "{}", h.dpdu);
            assert!((h.dpdv - 3.0 * Vec3::Y).length() < 1e-6, "{}", h.dpdv);
            assert!((h.point - Vec3::new(2.0 * h.uv.x, 3.0 * h.uv.y, 0.0)).length() < 1e-6);
        }
    }

    /// At a cube's corner the angle-weighted normal is the diagonal whatever the triangulation
    /// (Thürmer and Wüthrich's point): with the -z face cut by the diagonal that misses the
    /// corner, only one of its triangles touches it, which area weighting would tilt.
    #[test]
    fn smooth_normals_are_angle_weighted() {
        let mut m = TriangleMesh::aabox(Vec3::ZERO, Vec3::ONE, 0);
        // the -z face (0, 2, 3, 1 anticlockwise seen from below) as (0, 2, 1), (2, 3, 1)
        let minus_z = m.indices.iter().position(|t| t == &[0, 2, 3]).unwrap();
        m.indices[minus_z] = [0, 2, 1];
        m.indices[minus_z + 1] = [2, 3, 1];
        m.compute_smooth_normals();
        let diagonal = Vec3::splat(-1.0).normalize();
        assert!(
            (m.normals[0] - diagonal).length() < 1e-6,
            "{}",
            m.normals[0]
        );
    }

    /// [`MeshSampler::pdf`] as it reads most plainly: the solid angle's density where
    /// [`MeshSampler::sample`] samples by solid angle (each `solid_angle_at` makes its own
    /// near test), else the area's. The fast one tests nearness first, inline.
    fn pdf_readable(
        s: &MeshSampler,
        mesh: &TriangleMesh,
        t: usize,
        p: Vec3,
        q: Vec3,
        wi: Vec3,
        n: Vec3,
    ) -> f32 {
        match (&s.rectangle, s.by_solid_angle) {
            (Some(r), true) => {
                if let Some((_, omega)) = r.solid_angle_at(p) {
                    return (1.0 / omega) as f32;
                }
            }
            (None, true) => {
                if let Some((_, omega)) = s.solid_angle_at(mesh, t, p) {
                    return s.triangle_area(mesh, t) / s.area / omega;
                }
            }
            (_, false) => {}
        }
        let cos = n.dot(wi).abs();
        if cos == 0.0 {
            return 0.0;
        }
        (q - p).length_squared() / (cos * s.area)
    }

    /// [`MeshSampler::sample`] as it reads most plainly: the near tests left to the
    /// solid-angle samplers.
    fn sample_readable(
        s: &MeshSampler,
        mesh: &TriangleMesh,
        p: Vec3,
        u_choice: f32,
        u: (f32, f32),
    ) -> ShapeSample {
        let t = s.sample_triangle(u_choice, u).0;
        let by_solid_angle = match (&s.rectangle, s.by_solid_angle) {
            (Some(r), true) => r.sample(p, u),
            (None, true) => s.sample_solid_angle(mesh, t, p, u),
            (_, false) => None,
        };
        by_solid_angle.unwrap_or_else(|| {
            let (b1, b2) = uniform_triangle(u);
            ShapeSample::Area {
                point: mesh.triangle(t).point_at(b1, b2),
                normal: s.normals[t],
                pdf: 1.0 / s.area,
            }
        })
    }

    /// The fast `pdf` and `sample` give what the readable ones give, bit for bit, for a
    /// rectangle, a box and a triangle, sampled by solid angle or not, from receivers near
    /// and far (the near tests moved, the arithmetic did not).
    #[test]
    fn near_tests_first_change_no_value() {
        let mut state = 0x2545_f491_4f6c_dd1d_u64;
        let mut next = move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 40) as f32 / (1u64 << 24) as f32
        };
        let triangle = TriangleMesh::soup(
            vec![
                Vec3::ZERO,
                Vec3::new(1.0, 0.0, 0.2),
                Vec3::new(0.3, 0.9, 0.0),
            ],
            0,
        );
        let meshes = [
            TriangleMesh::quad(Vec3::new(-0.5, 1.0, -0.5), Vec3::X, Vec3::Z, 0),
            TriangleMesh::aabox(Vec3::splat(-0.3), Vec3::new(0.4, 0.2, 0.6), 0),
            triangle,
        ];
        let (mut near, mut far) = (0, 0);
        for mesh in &meshes {
            for by_solid_angle in [true, false] {
                let mut s = MeshSampler::new(mesh);
                s.by_solid_angle = by_solid_angle;
                for _ in 0..4000 {
                    // receivers from on the light to six times its size away
                    let scale = 6.0 * next() * next();
                    let p = (Vec3::new(next(), next(), next()) * 2.0 - 1.0) * scale;
                    let (u_choice, u) = (next(), (next(), next()));
                    let fast = format!("{:?}", s.sample(mesh, p, u_choice, u));
                    let readable = format!("{:?}", sample_readable(&s, mesh, p, u_choice, u));
                    assert_eq!(fast, readable, "sample from {p}");
                    let (t, b1, b2) = s.sample_triangle(next(), (next(), next()));
                    let q = mesh.triangle(t).point_at(b1, b2);
                    let wi = (q - p).normalize_or_zero();
                    let n = s.normals[t];
                    let (a, b) = (
                        s.pdf(mesh, t, p, q, wi, n),
                        pdf_readable(&s, mesh, t, p, q, wi, n),
                    );
                    assert_eq!(a.to_bits(), b.to_bits(), "pdf from {p}: {a} vs {b}");
                    let by_area = (q - p).length_squared() / (n.dot(wi).abs() * s.area);
                    if a.to_bits() == by_area.to_bits() {
                        far += 1;
                    } else {
                        near += 1;
                    }
                }
            }
        }
        assert!(near > 1000 && far > 10_000, "{near} near, {far} far");
    }

    #[test]
    fn quad_front_is_e1_cross_e2() {
        let m = TriangleMesh::quad(Vec3::ZERO, Vec3::X, Vec3::Y, 0);
        for i in 0..2 {
            assert_eq!(m.triangle(i).normal().normalize(), Vec3::Z);
        }
    }
}
