//! pbrt-v4's watertightness test (`shapes_test.cpp`, "Watertight", see
//! shared/reference/peer-tests.md), run through the BVH: a closed 16 x 16 latitude-longitude
//! sphere mesh with random vertex radii 1 + 5U (poles and seam vertices shared exactly) must be
//! hit by every ray from inside radius 0.5, including rays aimed exactly at a vertex.

mod common;

use common::Rng;
use snell::accel::Accel;
use snell::geometry::Ray;
use snell::shapes::{Shapes, TriangleMesh};
use snell::Vec3;

fn lat_long_sphere(rng: &mut Rng, n_theta: u32, n_phi: u32) -> TriangleMesh {
    let mut positions = Vec::new();
    let mut radius = || 1.0 + 5.0 * rng.f();
    positions.push(radius() * Vec3::Z); // north pole: index 0
    for i in 1..n_theta {
        let theta = std::f32::consts::PI * i as f32 / n_theta as f32;
        for j in 0..n_phi {
            let phi = std::f32::consts::TAU * j as f32 / n_phi as f32;
            let d = Vec3::new(
                theta.sin() * phi.cos(),
                theta.sin() * phi.sin(),
                theta.cos(),
            );
            positions.push(radius() * d);
        }
    }
    let south = positions.len() as u32;
    positions.push(-radius() * Vec3::Z);
    let ring = |i: u32, j: u32| 1 + (i - 1) * n_phi + j % n_phi;
    let mut indices = Vec::new();
    for j in 0..n_phi {
        indices.push([0, ring(1, j), ring(1, j + 1)]);
        indices.push([south, ring(n_theta - 1, j + 1), ring(n_theta - 1, j)]);
    }
    for i in 1..n_theta - 1 {
        for j in 0..n_phi {
            let (a, b, c, d) = (
                ring(i, j),
                ring(i + 1, j),
                ring(i + 1, j + 1),
                ring(i, j + 1),
            );
            indices.push([a, b, c]);
            indices.push([a, c, d]);
        }
    }
    TriangleMesh {
        positions,
        indices,
        ..TriangleMesh::default()
    }
}

#[test]
fn closed_sphere_mesh_is_hit_from_inside() {
    let mut rng = Rng::new(0x3a7e_471e);
    for _ in 0..5 {
        let mesh = lat_long_sphere(&mut rng, 16, 16);
        assert_eq!(mesh.len(), 2 * 16 + 2 * 16 * 14);
        let shapes = Shapes {
            meshes: vec![mesh],
            ..Shapes::default()
        };
        let accel = Accel::build(&shapes);
        assert!(matches!(accel, Accel::Bvh(_)));
        for k in 0..20_000 {
            let ray = Ray::new(rng.in_ball(0.5), rng.dir());
            assert!(
                accel.intersect(&shapes, &ray).is_some(),
                "ray {k} escaped: {ray:?}"
            );
            assert!(
                accel.occluded(&shapes, &ray),
                "ray {k} not occluded: {ray:?}"
            );
        }
    }
}

#[test]
fn rays_at_vertices_hit() {
    let mut rng = Rng::new(0x7e47_1ce5);
    for _ in 0..5 {
        let mesh = lat_long_sphere(&mut rng, 16, 16);
        let positions = mesh.positions.clone();
        let shapes = Shapes {
            meshes: vec![mesh],
            ..Shapes::default()
        };
        let accel = Accel::build(&shapes);
        for _ in 0..2_000 {
            let v = positions[(rng.f() * positions.len() as f32) as usize % positions.len()];
            let o = rng.in_ball(0.5);
            let ray = Ray::new(o, v - o);
            assert!(
                accel.intersect(&shapes, &ray).is_some(),
                "missed vertex {v:?} from {o:?}"
            );
            assert!(accel.occluded(&shapes, &ray));
        }
    }
}
