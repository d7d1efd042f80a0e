//! The BVH answers as the brute-force reference (`accel::linear`) does: random scenes of
//! triangle meshes, spheres and planes (proptest, seeded), and the edge cases: an empty scene,
//! a single triangle, a mesh of only degenerate triangles, coordinates around 1e6 and 1e-6.

mod common;

use common::{soup, Rng};
use proptest::prelude::*;
use proptest::test_runner::{Config as ProptestConfig, RngSeed};
use snell::accel::Accel;
use snell::geometry::Ray;
use snell::shapes::{Plane, PrimitiveHit, PrimitiveId, Shapes, Sphere, TriangleMesh};
use snell::Vec3;

/// Whether a hit is a triangle hit within 1e-3 (barycentric) of an edge, where the
/// lecture's test (absolute coordinates) and the watertight test may round differently.
fn near_edge(h: &Option<PrimitiveHit>) -> bool {
    matches!(h, Some(h) if matches!(h.prim, PrimitiveId::Triangle { .. })
        && h.u.min(h.v).min(1.0 - h.u - h.v) < 1e-3)
}

/// Compares the two answers for one ray: same hit or miss, same distance to a tolerance and
/// the same primitive unless the distances tie (a ray through a shared edge, or a triangle
/// and a sphere touching). `Ok(false)`: they differ, but only at a triangle edge.
fn same(bvh: Option<PrimitiveHit>, lin: Option<PrimitiveHit>, ray: &Ray) -> Result<bool, String> {
    let edge = near_edge(&bvh) || near_edge(&lin);
    let differ = |what: &str| {
        if edge {
            Ok(false)
        } else {
            Err(format!(
                "{what} differs: bvh {bvh:?} linear {lin:?} for {ray:?}"
            ))
        }
    };
    match (bvh, lin) {
        (None, None) => Ok(true),
        (Some(a), Some(b)) => {
            let tol = 1e-4 * a.t.abs().max(b.t.abs()).max(1e-30);
            if (a.t - b.t).abs() > tol {
                return differ("t");
            }
            if a.prim != b.prim && (a.t - b.t).abs() > 1e-6 * a.t.abs() {
                return differ("primitive");
            }
            Ok(true)
        }
        _ => differ("hit/miss"),
    }
}

/// A random scene in a box of size `scale` around `center`.
fn random_scene(
    rng: &mut Rng,
    center: Vec3,
    scale: f32,
    tris: usize,
    spheres: usize,
    planes: usize,
) -> Shapes {
    let p = |rng: &mut Rng| {
        center
            + scale
                * Vec3::new(
                    rng.range(-1.0, 1.0),
                    rng.range(-1.0, 1.0),
                    rng.range(-1.0, 1.0),
                )
    };
    let mut meshes = Vec::new();
    let mut left = tris;
    while left > 0 {
        let n = left.min(1 + (rng.f() * 200.0) as usize);
        left -= n;
        let tri: Vec<[Vec3; 3]> = (0..n)
            .map(|_| {
                let a = p(rng);
                let s = 0.2 * scale * rng.f();
                let mut q = || {
                    a + s * Vec3::new(
                        rng.range(-1.0, 1.0),
                        rng.range(-1.0, 1.0),
                        rng.range(-1.0, 1.0),
                    )
                };
                [a, q(), q()]
            })
            .collect();
        meshes.push(soup(&tri, meshes.len() as u32));
    }
    let mut shapes = Shapes {
        meshes,
        ..Shapes::default()
    };
    for _ in 0..spheres {
        shapes.push(Sphere::new(p(rng), 0.1 * scale * rng.f() + 1e-3 * scale), 0);
    }
    for _ in 0..planes {
        shapes.push(Plane::new(p(rng), rng.dir()), 0);
    }
    shapes
}

fn check_rays(
    shapes: &Shapes,
    rng: &mut Rng,
    center: Vec3,
    scale: f32,
    rays: usize,
) -> Result<(), String> {
    let bvh = Accel::build(shapes);
    let lin = Accel::build_linear(shapes);
    let mut at_edges = 0;
    for _ in 0..rays {
        let o = center
            + 2.0
                * scale
                * Vec3::new(
                    rng.range(-1.0, 1.0),
                    rng.range(-1.0, 1.0),
                    rng.range(-1.0, 1.0),
                );
        let mut ray = Ray::new(o, rng.dir() * rng.range(0.5, 2.0));
        if rng.f() < 0.3 {
            ray.t_max = rng.f() * 3.0 * scale;
        }
        let (hb, hl) = (bvh.intersect(shapes, &ray), lin.intersect(shapes, &ray));
        if !same(hb, hl, &ray)? {
            at_edges += 1;
            continue;
        }
        let (a, b) = (bvh.occluded(shapes, &ray), lin.occluded(shapes, &ray));
        if a != b {
            return Err(format!("occluded differs: bvh {a} linear {b} for {ray:?}"));
        }
    }
    // disagreements at edges are rounding, and rare
    if at_edges * 100 > rays {
        return Err(format!(
            "{at_edges} of {rays} rays disagree at triangle edges"
        ));
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 48,
        rng_seed: RngSeed::Fixed(0xb7e5_0001),
        ..ProptestConfig::default()
    })]

    #[test]
    fn bvh_agrees_with_brute_force(
        seed in any::<u64>(),
        tris in 0usize..600,
        spheres in 0usize..20,
        planes in 0usize..3,
    ) {
        let mut rng = Rng::new(seed);
        let shapes = random_scene(&mut rng, Vec3::ZERO, 1.0, tris, spheres, planes);
        if let Err(e) = check_rays(&shapes, &mut rng, Vec3::ZERO, 1.0, 300) {
            return Err(TestCaseError::fail(e));
        }
    }
}

#[test]
fn empty_scene_has_no_hits() {
    let shapes = Shapes::default();
    let accel = Accel::build(&shapes);
    let ray = Ray::new(Vec3::ZERO, Vec3::X);
    assert!(accel.intersect(&shapes, &ray).is_none());
    assert!(!accel.occluded(&shapes, &ray));
    // an empty mesh too
    let shapes = Shapes {
        meshes: vec![soup(&[], 0)],
        ..Shapes::default()
    };
    let accel = Accel::build(&shapes);
    assert!(accel.intersect(&shapes, &ray).is_none());
}

#[test]
fn single_triangle_names_its_mesh_and_index() {
    let shapes = Shapes {
        meshes: vec![
            soup(&[], 0),
            soup(
                &[[
                    Vec3::new(0.0, 0.0, 1.0),
                    Vec3::new(1.0, 0.0, 1.0),
                    Vec3::new(0.0, 1.0, 1.0),
                ]],
                3,
            ),
        ],
        ..Shapes::default()
    };
    let accel = Accel::build(&shapes);
    let h = accel
        .intersect(&shapes, &Ray::new(Vec3::new(0.25, 0.5, 0.0), Vec3::Z))
        .unwrap();
    assert_eq!(h.prim, PrimitiveId::Triangle { mesh: 1, index: 0 });
    assert_eq!(h.t, 1.0);
    assert!((h.u - 0.25).abs() < 1e-6 && (h.v - 0.5).abs() < 1e-6);
    assert!(accel
        .intersect(&shapes, &Ray::new(Vec3::new(0.75, 0.5, 0.0), Vec3::Z))
        .is_none());
}

/// The BVH of `shapes`, checked to hold `triangles` triangles and to have left out `skipped`.
fn build_counting(shapes: &Shapes, triangles: usize, skipped: usize) -> Accel {
    let accel = Accel::build(shapes);
    match &accel {
        Accel::Bvh(b) => assert_eq!((b.triangles, b.skipped), (triangles, skipped)),
        _ => panic!("expected a BVH"),
    }
    accel
}

/// The hit of the ray straight up through (0.25, 0.25) from `below` under the plane z = `z`.
fn hit_from_below(accel: &Accel, shapes: &Shapes, z: f32, below: f32) -> PrimitiveHit {
    let ray = Ray::new(Vec3::new(0.25, 0.25, z - below), Vec3::Z);
    accel.intersect(shapes, &ray).expect("a hit")
}

/// Hits name their mesh and triangle across meshes, empty meshes among them, with few meshes
/// and with many (the tree looks the mesh up two ways).
#[test]
fn hits_name_their_mesh_among_empty_ones() {
    for n_meshes in [5usize, 50] {
        // mesh k: empty where k % 3 == 1, else k % 4 + 1 unit triangles in the planes z = k + j / 8
        let mut meshes = Vec::new();
        let mut expect = Vec::new();
        for k in 0..n_meshes {
            let count = if k % 3 == 1 { 0 } else { k % 4 + 1 };
            let mut tris = Vec::new();
            for j in 0..count {
                let z = k as f32 + j as f32 / 8.0;
                tris.push([
                    Vec3::new(0.0, 0.0, z),
                    Vec3::new(1.0, 0.0, z),
                    Vec3::new(0.0, 1.0, z),
                ]);
                expect.push((z, k as u32, j as u32));
            }
            meshes.push(soup(&tris, 0));
        }
        let shapes = Shapes {
            meshes,
            ..Shapes::default()
        };
        let accel = Accel::build(&shapes);
        for (z, mesh, index) in expect {
            let h = hit_from_below(&accel, &shapes, z, 0.01);
            let what = format!("{n_meshes} meshes, z = {z}");
            assert_eq!(h.prim, PrimitiveId::Triangle { mesh, index }, "{what}");
        }
    }
}

/// Degenerate and non-finite triangles between good ones, in two meshes: the good ones keep
/// their mesh and index, the others are counted as skipped and never hit.
#[test]
fn skipped_triangles_among_good_ones_keep_every_index() {
    let line = [Vec3::ZERO, Vec3::X, 2.0 * Vec3::X];
    let nan = [Vec3::new(f32::NAN, 0.0, 0.0), Vec3::Y, Vec3::Z];
    // a unit triangle in the plane z = k, its corner at (0, 0, k)
    let at = |k: f32| {
        [
            Vec3::new(0.0, 0.0, k),
            Vec3::new(1.0, 0.0, k),
            Vec3::new(0.0, 1.0, k),
        ]
    };
    let first = [at(1.0), line, at(2.0), nan, nan, at(3.0)];
    let second = [line, at(4.0), at(5.0), line];
    let shapes = Shapes {
        meshes: vec![soup(&first, 0), soup(&second, 0)],
        ..Shapes::default()
    };
    let accel = build_counting(&shapes, 5, 5);
    // from below each plane, just under it: the hit is that plane's triangle
    let expect = [
        (1.0, 0, 0),
        (2.0, 0, 2),
        (3.0, 0, 5),
        (4.0, 1, 1),
        (5.0, 1, 2),
    ];
    for (k, mesh, index) in expect {
        let h = hit_from_below(&accel, &shapes, k, 0.5);
        assert_eq!(
            h.prim,
            PrimitiveId::Triangle { mesh, index },
            "plane z = {k}"
        );
        assert!((h.t - 0.5).abs() < 1e-6);
    }
}

#[test]
fn only_degenerate_triangles_are_never_hit() {
    let line = [Vec3::ZERO, Vec3::X, 2.0 * Vec3::X];
    let point = [Vec3::ONE; 3];
    let shapes = Shapes {
        meshes: vec![soup(&[line, point, line], 0)],
        ..Shapes::default()
    };
    let accel = build_counting(&shapes, 0, 3);
    for r in [
        Ray::new(Vec3::new(0.5, 0.0, 1.0), -Vec3::Z),
        Ray::new(Vec3::new(1.0, 1.0, 0.0), Vec3::Z),
        Ray::new(Vec3::new(-1.0, 0.0, 0.0), Vec3::X),
    ] {
        assert!(accel.intersect(&shapes, &r).is_none());
        assert!(!accel.occluded(&shapes, &r));
    }
}

#[test]
fn large_and_small_coordinates() {
    for (center, scale) in [
        // far from the origin the lecture's test (absolute coordinates) loses precision
        // below ~1e-4 relative, so the geometry there is compared at a resolvable scale
        (Vec3::splat(1e6), 1e3f32),
        (Vec3::new(1e6, -1e6, 3e6), 1e4),
        (Vec3::ZERO, 1e-6),
        (Vec3::splat(1e-6), 1e-6),
    ] {
        let mut rng = Rng::new(center.x.to_bits() as u64 ^ scale.to_bits() as u64);
        let shapes = random_scene(&mut rng, center, scale, 400, 10, 1);
        check_rays(&shapes, &mut rng, center, scale, 2000)
            .unwrap_or_else(|e| panic!("center {center:?} scale {scale}: {e}"));
    }
}

#[test]
fn mesh_with_shared_vertices_and_a_quad_box() {
    let shapes = Shapes {
        meshes: vec![
            TriangleMesh::aabox(Vec3::splat(-1.0), Vec3::splat(1.0), 0),
            TriangleMesh::quad(Vec3::new(-3.0, -3.0, -2.0), Vec3::X * 6.0, Vec3::Y * 6.0, 1),
        ],
        ..Shapes::default()
    };
    let mut rng = Rng::new(7);
    check_rays(&shapes, &mut rng, Vec3::ZERO, 2.0, 5000).unwrap();
}

/// Around 1e6 with unit size (coordinates 1/16 apart in f32) the BVH stays watertight: a
/// closed box is hit by every ray from inside, whatever the reference test would say.
#[test]
fn closed_box_at_1e6_is_hit_from_inside() {
    let c = Vec3::new(1e6, -2e6, 1e6);
    let shapes = Shapes {
        meshes: vec![TriangleMesh::aabox(
            c - Vec3::splat(1.0),
            c + Vec3::splat(1.0),
            0,
        )],
        ..Shapes::default()
    };
    let accel = Accel::build(&shapes);
    let mut rng = Rng::new(11);
    for _ in 0..20_000 {
        let o = c + Vec3::new(
            rng.range(-0.9, 0.9),
            rng.range(-0.9, 0.9),
            rng.range(-0.9, 0.9),
        );
        let ray = Ray::new(o, rng.dir());
        assert!(accel.intersect(&shapes, &ray).is_some(), "{ray:?} escaped");
        assert!(accel.occluded(&shapes, &ray));
    }
}

/// Triangles at geometrically shrinking scales (each half the size and distance of the one
/// before) are the worst case for SAH depth; the build switches to median splits deep down so
/// the tree, and with it the traversal stack, stays within `MAX_DEPTH`.
#[test]
fn pathological_scales_keep_the_depth_bounded() {
    // scales 2^-24 .. 2^34: as wide as f32 normals (|n|^2 ~ size^4) stay finite and non-zero
    let tris: Vec<[Vec3; 3]> = (0..3000)
        .map(|i| {
            let s = 2f32.powi(i % 59 - 24) * (1.0 + (i / 59) as f32 * 1e-3);
            let o = Vec3::splat(s);
            [o, o + s * 0.1 * Vec3::X, o + s * 0.1 * Vec3::Y]
        })
        .collect();
    let shapes = Shapes {
        meshes: vec![soup(&tris, 0)],
        ..Shapes::default()
    };
    let accel = Accel::build(&shapes);
    match &accel {
        Accel::Bvh(b) => assert!(b.depth() <= snell::accel::MAX_DEPTH, "depth {}", b.depth()),
        _ => panic!("expected a BVH"),
    }
    let mut rng = Rng::new(5);
    let lin = Accel::build_linear(&shapes);
    let mut hits = 0;
    for _ in 0..2000 {
        let s = 2f32.powi((rng.f() * 59.0) as i32 - 24);
        let o = Vec3::new(
            s * (1.0 + 0.1 * rng.f()),
            s * (1.0 + 0.1 * rng.f()),
            3.0 * s,
        );
        let ray = Ray::new(o, -Vec3::Z + 0.05 * rng.dir());
        let (a, b) = (accel.intersect(&shapes, &ray), lin.intersect(&shapes, &ray));
        same(a, b, &ray).unwrap();
        hits += a.is_some() as usize;
    }
    assert!(
        hits > 100,
        "the rays should find the triangles: {hits} hits"
    );
}

/// Rays straight down onto the border of a unit square (two triangles at z = 0): their
/// direction has zero x and y, and they run exactly along the planes of the flat leaf box's
/// faces. The watertight test counts a point on an edge as a hit, so the tree must too: the
/// slab test may not drop a box whose face the ray lies in (with d = 0 clamped to 1e-18, the
/// distance to that face is 0 * 1e18, rounding-sensitive, and covered by the slab test's
/// conservative widening).
#[test]
fn rays_along_the_faces_of_a_flat_box() {
    let (a, b, c, d) = (Vec3::ZERO, Vec3::X, Vec3::new(1.0, 1.0, 0.0), Vec3::Y);
    // and small triangles far off, so that the square sits in a leaf of its own below nodes
    let mut tris = vec![[a, b, c], [a, c, d]];
    for i in 0..64 {
        let p = Vec3::new(10.0 + (i % 8) as f32, (i / 8) as f32, -3.0);
        tris.push([p, p + 0.5 * Vec3::X, p + 0.5 * Vec3::Y]);
    }
    let shapes = Shapes {
        meshes: vec![soup(&tris, 0)],
        ..Shapes::default()
    };
    match &Accel::build(&shapes) {
        Accel::Bvh(t) => assert!(t.depth() >= 1, "the test needs inner nodes"),
        _ => panic!("expected a BVH"),
    }
    let bvh = Accel::build(&shapes);
    let linear = Accel::build_linear(&shapes);
    let mut checked = 0;
    for k in 0..=8 {
        let s = k as f32 / 8.0;
        for (x, y) in [(s, 0.0), (s, 1.0), (0.0, s), (1.0, s)] {
            for dir in [-Vec3::Z, Vec3::new(0.0, 0.0, -2.0)] {
                let ray = Ray::new(Vec3::new(x, y, 1.0), dir);
                let l = linear.intersect(&shapes, &ray);
                assert!(l.is_some(), "the watertight test hits ({x}, {y})");
                let h = bvh.intersect(&shapes, &ray);
                assert!(
                    h.is_some(),
                    "the tree misses ({x}, {y}), which the test hits"
                );
                assert!(bvh.occluded(&shapes, &ray));
                checked += 1;
            }
        }
    }
    assert_eq!(checked, 72);
}
