//! Secondary rays that do not hit the surface they leave.
//!
//! A hit point computed in floating point lies a little off the true surface, on either side.
//! A reflected, refracted or shadow ray started exactly there may hit the same surface again at
//! t ~ 0 ("shadow acne"). A fixed epsilon on `t` fails both for large coordinates (the error
//! grows with |p|) and for small scenes (the epsilon swallows real geometry). Instead we move the
//! origin along the geometric normal, to the side the new ray travels, by a number of units in
//! the last place of each coordinate, so the offset scales with the magnitude of the hit point.
//!
//! Method: C. Wächter and N. Binder, "A Fast and Robust Method for Avoiding Self-Intersection",
//! Ray Tracing Gems, ch. 6 (2019): 256 ulps per unit of normal, and a fixed 1/65536 per unit of
//! normal for coordinates closer to 0 than 1/32, where ulps become too small to matter.
//! Shapes must supply a hit point that is already as accurate as they can make it (barycentric
//! interpolation for triangles, re-projection onto spheres and planes): see `SurfaceHit`.

use super::Ray;
use glam::Vec3;

/// Below this magnitude a coordinate is offset by a fixed amount instead of in ulps.
const ORIGIN: f32 = 1.0 / 32.0;
/// The fixed offset per unit normal for coordinates near 0.
const FLOAT_SCALE: f32 = 1.0 / 65536.0;
/// The offset in ulps per unit normal.
const INT_SCALE: f32 = 256.0;

/// Moves `p` off the surface with geometric normal `n_geo`, to the side that `dir` points to.
#[inline(always)]
pub fn offset_ray_origin(p: Vec3, n_geo: Vec3, dir: Vec3) -> Vec3 {
    let n = if n_geo.dot(dir) < 0.0 { -n_geo } else { n_geo };
    let offset = |p: f32, n: f32| -> f32 {
        if p.abs() < ORIGIN {
            return p + FLOAT_SCALE * n;
        }
        let ulps = (INT_SCALE * n) as i32;
        // Moving the bit pattern of a float by k moves it by k ulps; towards larger magnitude for
        // a positive k. So a negative coordinate moves by -k to move in the +n direction.
        let bits = p.to_bits() as i32;
        let moved = if p < 0.0 { bits - ulps } else { bits + ulps };
        f32::from_bits(moved as u32)
    };
    Vec3::new(offset(p.x, n.x), offset(p.y, n.y), offset(p.z, n.z))
}

/// A ray leaving the surface at `p` (geometric normal `n_geo`) in direction `dir`, one level
/// deeper in the recursion than `depth`.
#[inline]
pub fn spawn_ray(p: Vec3, n_geo: Vec3, dir: Vec3, depth: u32) -> Ray {
    Ray {
        origin: offset_ray_origin(p, n_geo, dir),
        dir,
        t_min: 0.0,
        t_max: f32::INFINITY,
        depth: depth + 1,
    }
}

/// A shadow ray from the surface at `p` towards the point `target` (a light): direction is the
/// unnormalised vector to the target and the ray ends at t = 1 - 1e-4, just short of the light.
#[inline]
pub fn spawn_ray_to(p: Vec3, n_geo: Vec3, target: Vec3) -> Ray {
    let origin = offset_ray_origin(p, n_geo, target - p);
    Ray {
        origin,
        dir: target - origin,
        t_min: 0.0,
        t_max: 1.0 - 1e-4,
        depth: 0,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn offset_moves_to_the_side_of_the_direction() {
        let n = Vec3::Y;
        for p in [
            Vec3::new(3.0, 100.0, -7.0),
            Vec3::new(0.0, -1e6, 2.0),
            Vec3::ZERO,
        ] {
            let up = offset_ray_origin(p, n, Vec3::new(0.3, 1.0, 0.0));
            let down = offset_ray_origin(p, n, Vec3::new(0.3, -1.0, 0.0));
            assert!(up.y > p.y, "{p:?}");
            assert!(down.y < p.y, "{p:?}");
            // components along which the normal has no extent do not move
            assert_eq!(up.x, p.x);
            assert_eq!(up.z, p.z);
        }
    }

    #[test]
    fn offset_scales_with_magnitude() {
        let small = offset_ray_origin(Vec3::splat(1.0), Vec3::Y, Vec3::Y).y - 1.0;
        let large = offset_ray_origin(Vec3::splat(1e6), Vec3::Y, Vec3::Y).y - 1e6;
        // 256 ulps at 1.0 is 256 * 2^-23; at 1e6 it is 256 * 2^-4
        assert_eq!(small, 256.0 * f32::EPSILON);
        assert_eq!(large, 256.0 * 0.0625);
        let tiny = offset_ray_origin(Vec3::splat(1e-3), Vec3::Y, Vec3::Y).y - 1e-3;
        assert!((tiny - FLOAT_SCALE).abs() < 1e-9);
    }

    #[test]
    fn shadow_ray_stops_short_of_the_target() {
        let r = spawn_ray_to(Vec3::ZERO, Vec3::Y, Vec3::new(0.0, 10.0, 0.0));
        assert!(r.at(r.t_max).y < 10.0);
        assert!(r.at(r.t_max).y > 9.99);
    }
}
