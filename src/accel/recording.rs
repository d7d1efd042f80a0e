//! An acceleration structure that writes down every query it answers: the rays a render
//! traces, in the order and the packets in which it traces them, to be traced again alone
//! (`snell bench render --floor`). Timing them alone tells how much of a render's time the
//! traversal takes without a profiler's sampling, and lets another ray tracer (Embree) trace
//! exactly the render's rays.

use super::{Accel, PACKET};
use crate::geometry::Ray;
use crate::shapes::{PrimitiveHit, Shapes};
use std::sync::Mutex;

/// One query as the integrator asked it: a packet of rays with its active lanes, or a single
/// ray (`active` 1, in lane 0) traced by the one-ray query.
#[derive(Clone, Copy, Debug)]
pub struct Query {
    pub rays: [Ray; PACKET],
    pub active: u32,
    pub single: bool,
}

/// The queries of a render: closest-hit queries and occlusion (shadow) queries, each in the
/// order they were asked (on one thread, the render's order).
#[derive(Clone, Debug, Default)]
pub struct RayLog {
    pub closest: Vec<Query>,
    pub occlusion: Vec<Query>,
}

impl RayLog {
    /// The number of rays in `queries`.
    pub fn rays(queries: &[Query]) -> usize {
        queries.iter().map(|q| q.active.count_ones() as usize).sum()
    }

    /// Traces every query again through `accel`, as the query it was (packet or single
    /// ray), and returns how many rays hit something: a result, so that the work cannot be
    /// optimised away.
    pub fn replay(accel: &Accel, shapes: &Shapes, queries: &[Query], occlusion: bool) -> usize {
        let mut hits = 0;
        for q in queries {
            hits += match (occlusion, q.single) {
                (false, false) => {
                    let h = accel.intersect8(shapes, &q.rays, q.active);
                    h.iter().filter(|h| h.is_some()).count()
                }
                (false, true) => accel.intersect(shapes, &q.rays[0]).is_some() as usize,
                (true, false) => accel.occluded8(shapes, &q.rays, q.active).count_ones() as usize,
                (true, true) => accel.occluded(shapes, &q.rays[0]) as usize,
            };
        }
        hits
    }
}

/// The structure that answers the queries, and the log they are written to.
#[derive(Debug)]
pub struct Recording {
    pub inner: Accel,
    pub log: Mutex<RayLog>,
}

impl Recording {
    fn single(ray: &Ray) -> Query {
        Query {
            rays: [*ray; PACKET],
            active: 1,
            single: true,
        }
    }

    fn packet(rays: &[Ray; PACKET], active: u32) -> Query {
        Query {
            rays: *rays,
            active: active & 0xff,
            single: false,
        }
    }

    fn push(&self, occlusion: bool, q: Query) {
        // a poisoned log only means another thread panicked while writing: keep recording
        let mut log = self.log.lock().unwrap_or_else(|e| e.into_inner());
        if occlusion {
            log.occlusion.push(q);
        } else {
            log.closest.push(q);
        }
    }

    pub(super) fn intersect(&self, shapes: &Shapes, ray: &Ray) -> Option<PrimitiveHit> {
        self.push(false, Self::single(ray));
        self.inner.intersect(shapes, ray)
    }

    pub(super) fn occluded(&self, shapes: &Shapes, ray: &Ray) -> bool {
        self.push(true, Self::single(ray));
        self.inner.occluded(shapes, ray)
    }

    pub(super) fn intersect8(
        &self,
        shapes: &Shapes,
        rays: &[Ray; PACKET],
        active: u32,
    ) -> [Option<PrimitiveHit>; PACKET] {
        if active & 0xff != 0 {
            self.push(false, Self::packet(rays, active));
        }
        self.inner.intersect8(shapes, rays, active)
    }

    pub(super) fn occluded8(&self, shapes: &Shapes, rays: &[Ray; PACKET], active: u32) -> u32 {
        if active & 0xff != 0 {
            self.push(true, Self::packet(rays, active));
        }
        self.inner.occluded8(shapes, rays, active)
    }
}
