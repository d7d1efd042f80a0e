//! Brute force: test the ray against every primitive (an instance's primitives with the ray
//! carried into its group's space).

use crate::geometry::Ray;
use crate::shapes::{PrimitiveHit, PrimitiveId, Shapes};

/// The closest hit of `ray` among all primitives. Each hit found shortens the ray's interval
/// (t_max = t) so that later primitives must be closer to count.
pub fn intersect(shapes: &Shapes, ray: &Ray) -> Option<PrimitiveHit> {
    let mut ray = *ray;
    let mut best = None;
    for (i, s) in shapes.analytic.iter().enumerate() {
        if let Some(t) = s.shape.intersect(&ray) {
            ray.t_max = t;
            best = Some(PrimitiveHit {
                t,
                u: 0.0,
                v: 0.0,
                prim: PrimitiveId::Shape(i as u32),
            });
        }
    }
    for (m, mesh) in shapes.meshes.iter().enumerate() {
        for i in 0..mesh.len() {
            if let Some(h) = mesh.triangle(i).intersect(&ray) {
                ray.t_max = h.t;
                best = Some(PrimitiveHit {
                    t: h.t,
                    u: h.u,
                    v: h.v,
                    prim: PrimitiveId::Triangle {
                        mesh: m as u32,
                        index: i as u32,
                    },
                });
            }
        }
    }
    for (i, inst) in shapes.instances.iter().enumerate() {
        let group = &shapes.groups[inst.group as usize];
        if let Some(h) = intersect(&group.shapes, &inst.ray_to_object(&ray)) {
            ray.t_max = h.t;
            best = Some(PrimitiveHit {
                prim: PrimitiveId::Instanced {
                    instance: i as u32,
                    prim: group.encode(h.prim),
                },
                ..h
            });
        }
    }
    best
}

/// Whether any primitive lies in the ray's interval; stops at the first one found.
pub fn occluded(shapes: &Shapes, ray: &Ray) -> bool {
    shapes
        .analytic
        .iter()
        .any(|s| s.shape.intersect(ray).is_some())
        || shapes
            .meshes
            .iter()
            .any(|m| (0..m.len()).any(|i| m.triangle(i).intersect(ray).is_some()))
        || shapes.instances.iter().any(|inst| {
            occluded(
                &shapes.groups[inst.group as usize].shapes,
                &inst.ray_to_object(ray),
            )
        })
}
