//! Triangle meshes with shared, indexed vertices. Quads, boxes and inline meshes of the scene
//! file are all stored this way.

use super::{Aabb, Triangle};
use glam::Vec3;

/// A mesh of triangles over shared vertices, with one material.
#[derive(Clone, Debug, PartialEq)]
pub struct TriangleMesh {
    pub positions: Vec<Vec3>,
    /// Vertex indices of each triangle, anticlockwise seen from the front (see `triangle`).
    pub indices: Vec<[u32; 3]>,
    /// Per-vertex unit normals for smooth shading, or empty for flat shading.
    pub normals: Vec<Vec3>,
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
            normals: Vec::new(),
            material,
        }
    }

    /// A parallelogram with corners `corner`, `corner + e1`, `corner + e1 + e2`, `corner + e2`:
    /// two triangles whose front side is e1 x e2.
    pub fn quad(corner: Vec3, e1: Vec3, e2: Vec3, material: u32) -> Self {
        TriangleMesh {
            positions: vec![corner, corner + e1, corner + e1 + e2, corner + e2],
            indices: vec![[0, 1, 2], [0, 2, 3]],
            normals: Vec::new(),
            material,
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
            normals: Vec::new(),
            material,
        }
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

    #[test]
    fn quad_front_is_e1_cross_e2() {
        let m = TriangleMesh::quad(Vec3::ZERO, Vec3::X, Vec3::Y, 0);
        for i in 0..2 {
            assert_eq!(m.triangle(i).normal().normalize(), Vec3::Z);
        }
    }
}
