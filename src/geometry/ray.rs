//! The ray, r(t) = o + t d (lecture 4, "Ray-Plane Intersection": "recall the expression of a ray").

use glam::Vec3;

/// A ray r(t) = o + t d, valid for t in the open-closed interval (`t_min`, `t_max`].
///
/// `depth` is the recursion depth of COMPUTECOLOR: camera rays have depth 0 and every reflected
/// or refracted ray has its parent's depth + 1 (lecture 4, Algorithms 1 and 2).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ray {
    pub origin: Vec3,
    /// Not necessarily unit length: shadow rays use the unnormalised vector to the light with
    /// `t_max` = 1. Every intersection routine works with any non-zero length.
    pub dir: Vec3,
    pub t_min: f32,
    pub t_max: f32,
    pub depth: u32,
}

impl Ray {
    /// A ray from `origin` along `dir` for every t > 0.
    pub fn new(origin: Vec3, dir: Vec3) -> Self {
        Ray {
            origin,
            dir,
            t_min: 0.0,
            t_max: f32::INFINITY,
            depth: 0,
        }
    }

    /// The point r(t) = o + t d.
    #[inline]
    pub fn at(&self, t: f32) -> Vec3 {
        self.origin + t * self.dir
    }

    /// Whether `t` lies in the ray's valid interval.
    #[inline]
    pub fn contains(&self, t: f32) -> bool {
        t > self.t_min && t <= self.t_max
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn at_walks_along_the_direction() {
        let r = Ray::new(Vec3::new(1.0, 2.0, 3.0), Vec3::new(0.0, 0.0, -2.0));
        assert_eq!(r.at(0.0), Vec3::new(1.0, 2.0, 3.0));
        assert_eq!(r.at(1.5), Vec3::new(1.0, 2.0, 0.0));
    }

    #[test]
    fn interval_excludes_t_min_and_includes_t_max() {
        let mut r = Ray::new(Vec3::ZERO, Vec3::X);
        r.t_max = 2.0;
        assert!(!r.contains(0.0));
        assert!(r.contains(1e-30));
        assert!(r.contains(2.0));
        assert!(!r.contains(2.0001));
        assert!(!r.contains(f32::NAN));
    }
}
