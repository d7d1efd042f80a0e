//! Perfect specular reflection (lecture 4, "Perfect Specular Reflection").

use glam::Vec3;

/// The mirror direction of the slides:
///
/// ω_r = 2 (ω_o . n) n - ω_o,  so that ω_o . n = ω_r . n.
///
/// `wo` points away from the surface, towards the viewer; `n` is a unit normal (either side:
/// the formula is the same for -n). The result has the length of `wo`.
#[inline]
pub fn reflect(wo: Vec3, n: Vec3) -> Vec3 {
    2.0 * wo.dot(n) * n - wo
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;
    use proptest::prelude::*;

    #[test]
    fn hand_computed_mirror_direction() {
        // 45 degrees onto the floor: (-1, 1, 0)/sqrt2 leaves as (1, 1, 0)/sqrt2
        let wo = Vec3::new(-1.0, 1.0, 0.0).normalize();
        let wr = reflect(wo, Vec3::Y);
        assert_relative_eq!(wr.x, 1.0 / 2f32.sqrt());
        assert_relative_eq!(wr.y, 1.0 / 2f32.sqrt());
        assert_eq!(wr.z, 0.0);
        // normal incidence comes straight back
        assert_eq!(reflect(Vec3::Y, Vec3::Y), Vec3::Y);
    }

    fn unit(v: [f32; 3]) -> Option<Vec3> {
        let v = Vec3::from(v);
        (v.length() > 1e-3).then(|| v.normalize())
    }

    proptest! {
        #![proptest_config(ProptestConfig { cases: 500, rng_seed: proptest::test_runner::RngSeed::Fixed(1), ..ProptestConfig::default() })]
        /// Angle in = angle out, in the plane of incidence, unit length kept.
        #[test]
        fn reflection_laws(wo in prop::array::uniform3(-1f32..1.0), n in prop::array::uniform3(-1f32..1.0)) {
            let (Some(wo), Some(n)) = (unit(wo), unit(n)) else { return Ok(()) };
            let wr = reflect(wo, n);
            prop_assert!((wr.dot(n) - wo.dot(n)).abs() < 1e-5, "ω_r . n = ω_o . n");
            prop_assert!((wr.length() - 1.0).abs() < 1e-5);
            // coplanar: ω_r lies in the plane spanned by ω_o and n
            prop_assert!(wr.dot(wo.cross(n)).abs() < 1e-5);
            // the tangential part flips: ω_r + ω_o is along n
            prop_assert!((wr + wo).cross(n).length() < 1e-5);
        }
    }
}
