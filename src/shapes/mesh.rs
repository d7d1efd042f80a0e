//! Triangle meshes with shared, indexed vertices (OBJ and PLY files, Mitsuba's `rectangle`
//! and `cube`, the TOML format's triangles, quads, boxes and inline meshes): their surface
//! at a hit, and their sampling by area as area lights ([`MeshSampler`]).

use super::{PrimitiveId, SurfaceHit, Triangle};
use crate::geometry::Aabb;
use crate::sampling::warp::uniform_triangle;
use glam::{Vec2, Vec3};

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
    pub material: u32,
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
    /// mesh `mesh` of the scene.
    #[inline(always)]
    pub fn surface(&self, i: usize, t: f32, u: f32, v: f32, mesh: u32) -> SurfaceHit {
        let tri = self.triangle(i);
        let n = tri.normal().normalize();
        let (uv, dpdu, dpdv) = self.parametrisation(i, &tri, u, v);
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

    /// Replaces the vertex normals by smooth ones: each vertex gets the sum of the (area
    /// weighted) geometric normals of the triangles around it, normalised.
    pub fn compute_smooth_normals(&mut self) {
        let mut normals = vec![Vec3::ZERO; self.positions.len()];
        for i in 0..self.len() {
            // the cross product's length is twice the area: area weighting for free
            let n = self.triangle(i).normal();
            for &v in &self.indices[i] {
                normals[v as usize] += n;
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

/// A mesh's triangles as an area light samples them: uniformly by area, a triangle by the
/// cumulative areas `cdf`, then a point on it. `normals` are the triangles' unit geometric
/// normals (0 for a degenerate one), computed once rather than for every sample.
#[derive(Clone, Debug, PartialEq)]
pub struct MeshSampler {
    cdf: Vec<f32>,
    normals: Vec<Vec3>,
    /// The total area.
    pub area: f32,
}

impl MeshSampler {
    /// The table of `mesh`, which must not be empty.
    pub fn new(mesh: &TriangleMesh) -> Self {
        let mut cdf = Vec::with_capacity(mesh.len());
        let mut normals = Vec::with_capacity(mesh.len());
        let mut total = 0.0f32;
        for t in 0..mesh.len() {
            let n = mesh.triangle(t).normal();
            total += 0.5 * n.length();
            cdf.push(total);
            normals.push(n.normalize_or_zero());
        }
        MeshSampler {
            cdf,
            normals,
            area: total,
        }
    }

    /// A point of `mesh` uniform by area, its normal, and the density 1 / area: `u_choice`
    /// picks the triangle, `u` the point on it.
    #[inline(always)]
    pub fn sample(&self, mesh: &TriangleMesh, u_choice: f32, u: (f32, f32)) -> (Vec3, Vec3, f32) {
        let target = u_choice * self.area;
        let t = self
            .cdf
            .partition_point(|&c| c < target)
            .min(self.cdf.len() - 1);
        let (b1, b2) = uniform_triangle(u);
        let q = mesh.triangle(t).point_at(b1, b2);
        (q, self.normals[t], 1.0 / self.area)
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
        let h = m.surface(0, 1.0, 0.25, 0.5, 0);
        assert_eq!(h.uv, Vec2::new(0.25, 0.5));
        assert_eq!((h.dpdu, h.dpdv), (2.0 * Vec3::X, Vec3::new(2.0, 3.0, 0.0)));
        m.uvs = vec![
            Vec2::new(0.0, 0.0),
            Vec2::new(1.0, 0.0),
            Vec2::new(1.0, 1.0),
            Vec2::new(0.0, 1.0),
        ];
        for i in 0..2 {
            let h = m.surface(i, 1.0, 0.2, 0.3, 0);
            assert!((h.dpdu - 2.0 * Vec3::X).length() < 1e-6, "{}", h.dpdu);
            assert!((h.dpdv - 3.0 * Vec3::Y).length() < 1e-6, "{}", h.dpdv);
            assert!((h.point - Vec3::new(2.0 * h.uv.x, 3.0 * h.uv.y, 0.0)).length() < 1e-6);
        }
    }

    #[test]
    fn quad_front_is_e1_cross_e2() {
        let m = TriangleMesh::quad(Vec3::ZERO, Vec3::X, Vec3::Y, 0);
        for i in 0..2 {
            assert_eq!(m.triangle(i).normal().normalize(), Vec3::Z);
        }
    }
}
