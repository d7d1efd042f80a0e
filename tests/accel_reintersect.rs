//! pbrt-v4's re-intersection test (`shapes_test.cpp`, see shared/reference/peer-tests.md):
//! 1000 random triangles with coordinates +-10^U(-8, 8); from a point on a triangle, rays
//! spawned with `geometry::spawn_ray` (random directions) and `spawn_ray_to` (random targets
//! off the surface)
//! must never hit that triangle again, for closest-hit and any-hit queries, through the BVH.

mod common;

use common::Rng;
use snell::accel::Accel;
use snell::geometry::{spawn_ray, spawn_ray_to};
use snell::shapes::{Shapes, Triangle};
use snell::Vec3;

#[test]
fn spawned_rays_never_rehit_their_triangle() {
    let mut rng = Rng::new(0x5e1f_0001);
    let coord = |rng: &mut Rng| {
        let m = 10f32.powf(rng.range(-8.0, 8.0));
        if rng.f() < 0.5 {
            -m
        } else {
            m
        }
    };
    let mut done = 0;
    while done < 1000 {
        let mut v = || Vec3::new(coord(&mut rng), coord(&mut rng), coord(&mut rng));
        let tri = Triangle::new(v(), v(), v());
        if tri.is_degenerate() || !tri.normal().normalize().is_finite() {
            continue;
        }
        done += 1;
        let shapes = Shapes {
            meshes: vec![common::soup(&[[tri.a, tri.b, tri.c]], 0)],
            ..Shapes::default()
        };
        let accel = Accel::build(&shapes);
        let n = tri.normal().normalize();
        for _ in 0..200 {
            let r1 = rng.f().sqrt();
            let r2 = rng.f();
            let (u, v) = (r1 * (1.0 - r2), r1 * r2);
            let p = tri.point_at(u, v);
            let ray = spawn_ray(p, n, rng.dir(), 0);
            assert!(
                accel.intersect(&shapes, &ray).is_none(),
                "re-hit {tri:?} by {ray:?}"
            );
            assert!(
                !accel.occluded(&shapes, &ray),
                "re-hit (any) {tri:?} by {ray:?}"
            );
            // a target point distinct from p in f32: at 10^U(-4, 4) times p's magnitude
            // (a target within rounding distance of p is p itself, on the surface)
            let scale = 10f32.powf(rng.range(-4.0, 4.0)) * p.abs().max_element().max(1e-30);
            let target = p + scale * rng.dir();
            let shadow = spawn_ray_to(p, n, target);
            assert!(
                accel.intersect(&shapes, &shadow).is_none(),
                "re-hit {tri:?} by {shadow:?}"
            );
            assert!(
                !accel.occluded(&shapes, &shadow),
                "re-hit (any) {tri:?} by {shadow:?}"
            );
        }
    }
}
