//! Secondary rays never hit the surface they leave (issue #2, item 5), for spheres, planes and
//! triangles: the re-intersection checks of pbrt-v4's `shapes_test.cpp` (peer-tests.md).

mod common;

use common::Rng;
use snell::geometry::{spawn_ray, spawn_ray_to, Ray};
use snell::shapes::{Plane, Sphere, Triangle};

/// 1000 random triangles with coordinates of magnitude 10^U(-8, 8); from a hit point, 1000 rays
/// in random directions and 1000 rays to random points (t_max = 1) never hit the triangle.
#[test]
fn triangles_are_never_reintersected() {
    let mut rng = Rng::new(2);
    let mut tested = 0;
    for _ in 0..1000 {
        let scale = rng.log_uniform(-8.0, 8.0);
        let tri = Triangle::new(rng.in_cube(scale), rng.in_cube(scale), rng.in_cube(scale));
        if tri.is_degenerate() {
            continue;
        }
        // a ray from a random point towards a random point of the triangle finds the hit point
        let (u, v) = {
            let (a, b) = (rng.f(), rng.f());
            if a + b > 1.0 {
                (1.0 - a, 1.0 - b)
            } else {
                (a, b)
            }
        };
        let target = tri.point_at(u, v);
        let from = target + rng.dir() * scale * 2.0;
        let Some(hit) = tri.intersect(&Ray::new(from, target - from)) else {
            continue; // grazing: nothing to re-intersect
        };
        let p = tri.point_at(hit.u, hit.v);
        let n = tri.normal().normalize();
        for _ in 0..1000 {
            let dir = rng.dir();
            let r = spawn_ray(p, n, dir, 0);
            assert!(
                tri.intersect(&r).is_none(),
                "re-hit: {tri:?} from {p:?} along {dir:?}"
            );
            let to = spawn_ray_to(p, n, rng.in_cube(scale * 4.0));
            assert!(
                tri.intersect(&to).is_none(),
                "re-hit towards a point: {tri:?} from {p:?}"
            );
        }
        tested += 1;
    }
    assert!(tested > 900, "only {tested} triangles tested");
}

/// Spheres of radius 10^U(-4, 4) at random places: rays leaving a hit point into the normal
/// hemisphere (outwards) never hit the sphere again.
#[test]
fn spheres_are_never_reintersected_leaving_outwards() {
    let mut rng = Rng::new(3);
    for _ in 0..1000 {
        let radius = rng.log_uniform(-4.0, 4.0);
        let offset = rng.log_uniform(-4.0, 4.0);
        let center = rng.in_cube(offset);
        let s = Sphere::new(center, radius);
        let aim = center + radius * rng.dir();
        let from = center + (aim - center) * 3.0 + rng.dir() * radius;
        let ray = Ray::new(from, aim - from);
        let Some(t) = s.intersect(&ray) else { continue };
        let (p, n) = s.hit_point_and_normal(&ray, t);
        for _ in 0..200 {
            let mut dir = rng.dir();
            if dir.dot(n) < 0.0 {
                dir = -dir;
            }
            let r = spawn_ray(p, n, dir, 0);
            assert_eq!(
                s.intersect(&r),
                None,
                "re-hit: {s:?} from {p:?} along {dir:?}"
            );
        }
    }
}

/// Planes through points of magnitude 10^U(-4, 4): rays leaving a hit point to either side never
/// hit the plane again.
#[test]
fn planes_are_never_reintersected() {
    let mut rng = Rng::new(4);
    for _ in 0..1000 {
        let offset = rng.log_uniform(-4.0, 4.0);
        let plane = Plane::new(rng.in_cube(offset), rng.dir());
        let from = plane.point + rng.dir() * rng.log_uniform(-2.0, 3.0);
        let ray = Ray::new(from, plane.point + rng.in_cube(1.0) - from);
        let Some(t) = plane.intersect(&ray) else {
            continue;
        };
        let p = plane.hit_point(&ray, t);
        for _ in 0..200 {
            let dir = rng.dir();
            let r = spawn_ray(p, plane.normal, dir, 0);
            assert_eq!(
                plane.intersect(&r),
                None,
                "re-hit: {plane:?} from {p:?} along {dir:?}"
            );
        }
    }
}
