//! Perfect specular refraction by Snell's law (lecture 4, "Snell's Law").
//!
//! ## Erratum in the slides
//! The slide writes Snell's law as sin α / sin β = η_2 / η_1 = η_t and then
//!
//! ω_t = -ω_i η_t + n (η_t cos α - cos β),  cos β = sqrt(1 + η_t^2 (cos^2 α - 1)).
//!
//! That direction formula is right only for η = η_1 / η_2 (incident medium over transmitted
//! medium), the *inverse* of the slide's η_t: from Snell's law η_1 sin α = η_2 sin β, the
//! tangential part of ω_t is -(η_1/η_2) times that of ω_i, and cos^2 β = 1 - (η_1/η_2)^2 sin^2 α.
//! With the slide's η_t = η_2/η_1 a ray entering glass would bend *away* from the normal.
//! We implement Snell's law, so `eta` below is always η_1 / η_2; tests check both the law
//! and the angles it gives.

use glam::Vec3;

/// The slide's refraction formula with η = η_1 / η_2 (see the erratum above):
///
/// ω_t = -ω_i η + n (η cos α - cos β),  cos α = ω_i . n,  cos β = sqrt(1 + η^2 (cos^2 α - 1)).
///
/// `wi` is the unit direction back towards where the light comes from, `n` the unit normal on
/// the same side as `wi` (cos α >= 0), `eta` = η_1 / η_2 with η_1 the index on `wi`'s side.
/// Returns `None` when the radicand is negative: total internal reflection, where "the
/// incident light is reflected along ω_r" (use `reflect`).
#[inline]
pub fn refract(wi: Vec3, n: Vec3, eta: f32) -> Option<Vec3> {
    let cos_alpha = wi.dot(n);
    let radicand = 1.0 + eta * eta * (cos_alpha * cos_alpha - 1.0);
    if radicand < 0.0 {
        return None;
    }
    let cos_beta = radicand.sqrt();
    Some(-wi * eta + n * (eta * cos_alpha - cos_beta))
}

/// What happens to light crossing a surface between the outside (where the geometric normal
/// points) and an inside of index `ior` relative to the outside.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Refraction {
    /// The light passes: the transmitted direction, and η = η_1 / η_2 of the crossing.
    Transmitted { dir: Vec3, eta: f32 },
    /// The radicand is negative: all light is reflected along the mirror direction.
    TotalInternalReflection { dir: Vec3 },
}

/// Refraction at an interface whose normal `n_out` points to the outside, for either direction
/// of crossing: entering (ω_i on the normal's side) uses n and η = 1 / ior; leaving (ω_i inside)
/// flips the normal and inverts the ratio, η = ior (lecture 4: "flip the normal, invert the
/// ratio"). On total internal reflection the mirror direction is returned, as the slides say.
pub fn refract_at_interface(wi: Vec3, n_out: Vec3, ior: f32) -> Refraction {
    let entering = wi.dot(n_out) >= 0.0;
    let (n, eta) = if entering {
        (n_out, 1.0 / ior)
    } else {
        (-n_out, ior)
    };
    match refract(wi, n, eta) {
        Some(dir) => Refraction::Transmitted { dir, eta },
        None => Refraction::TotalInternalReflection {
            dir: super::reflect(wi, n),
        },
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    /// ω_i at `deg` degrees from the normal +y, in the xy plane, on the +x side.
    fn incident(deg: f64) -> Vec3 {
        let a = deg.to_radians();
        Vec3::new(a.sin() as f32, a.cos() as f32, 0.0)
    }

    fn angle_from(v: Vec3, axis: Vec3) -> f64 {
        (v.dot(axis) as f64 / v.length() as f64)
            .clamp(-1.0, 1.0)
            .acos()
            .to_degrees()
    }

    #[test]
    fn air_into_glass_at_60_degrees_refracts_to_35_264() {
        // Snell: sin β = sin 60 / 1.5 = 0.57735, β = 35.264 degrees (issue #2's erratum check)
        let t = refract(incident(60.0), Vec3::Y, 1.0 / 1.5).expect("never total reflection");
        assert!((angle_from(t, -Vec3::Y) - 35.2644).abs() < 1e-3);
        assert!(t.x < 0.0, "continues to the other side of the normal");
        assert_relative_eq!(t.length(), 1.0, max_relative = 1e-6);
    }

    #[test]
    fn the_slides_eta_would_bend_the_wrong_way() {
        // with η_t = η_2/η_1 = 1.5 the formula gives total reflection at 60 degrees, which cannot
        // happen when entering the denser medium: the erratum
        assert!(refract(incident(60.0), Vec3::Y, 1.5).is_none());
        assert!(refract(incident(60.0), Vec3::Y, 1.0 / 1.5).is_some());
    }

    #[test]
    fn snells_law_holds_over_a_sweep() {
        for &(n1, n2) in &[
            (1.0f64, 1.5f64),
            (1.5, 1.0),
            (1.0, 2.4),
            (1.33, 1.0),
            (1.0, 1.0),
        ] {
            for step in 0..=89 {
                let deg = step as f64;
                let eta = (n1 / n2) as f32;
                let Some(t) = refract(incident(deg), Vec3::Y, eta) else {
                    assert!(
                        n1 * deg.to_radians().sin() > n2 * (1.0 - 1e-6),
                        "TIR only beyond critical"
                    );
                    continue;
                };
                let sin_beta = (t.x as f64).abs() / t.length() as f64;
                let lhs = n1 * deg.to_radians().sin();
                assert!(
                    (lhs - n2 * sin_beta).abs() < 1e-5,
                    "{n1}->{n2} at {deg}: {lhs} vs {}",
                    n2 * sin_beta
                );
                // coplanar and on the far side
                assert!(t.z.abs() < 1e-6 && t.y <= 0.0);
            }
        }
    }

    #[test]
    fn normal_incidence_goes_straight_through() {
        let t = refract(Vec3::Y, Vec3::Y, 1.0 / 1.5).unwrap();
        assert_eq!(t, -Vec3::Y);
    }

    #[test]
    fn total_internal_reflection_exactly_past_the_critical_angle() {
        // from glass into air: critical angle asin(1/1.5) = 41.8103 degrees (peer-tests.md)
        let critical = (1.0f64 / 1.5).asin().to_degrees();
        assert!((critical - 41.8103).abs() < 1e-4);
        assert!(refract(incident(critical - 0.01), Vec3::Y, 1.5).is_some());
        assert!(refract(incident(critical + 0.01), Vec3::Y, 1.5).is_none());
        assert!(refract(incident(41.80), Vec3::Y, 1.5).is_some());
        assert!(refract(incident(41.82), Vec3::Y, 1.5).is_none());
    }

    #[test]
    fn interface_flips_normal_and_inverts_ratio_when_leaving() {
        let n_out = Vec3::Y;
        // entering from above at 45: peer-tests.md refraction angle 28.1255057 degrees
        let Refraction::Transmitted { dir, eta } = refract_at_interface(incident(45.0), n_out, 1.5)
        else {
            panic!("entering glass never reflects totally")
        };
        assert_relative_eq!(eta, 1.0 / 1.5);
        assert!((angle_from(dir, -Vec3::Y) - 28.1255057020557).abs() < 1e-4);
        // leaving: ω_i below the surface, 10 degrees -> 15.0980866 degrees (peer-tests.md)
        let from_inside = Vec3::new(incident(10.0).x, -incident(10.0).y, 0.0);
        let Refraction::Transmitted { dir, eta } = refract_at_interface(from_inside, n_out, 1.5)
        else {
            panic!("10 degrees from inside is below the critical angle")
        };
        assert_eq!(eta, 1.5);
        assert!((angle_from(dir, Vec3::Y) - 15.098086605159006).abs() < 1e-4);
        // leaving at 45 degrees: total internal reflection, mirror direction inside
        let from_inside = Vec3::new(incident(45.0).x, -incident(45.0).y, 0.0);
        match refract_at_interface(from_inside, n_out, 1.5) {
            Refraction::TotalInternalReflection { dir } => {
                assert!(dir.y < 0.0, "stays inside");
                assert_relative_eq!(dir.y, from_inside.y);
                assert_relative_eq!(dir.x, -from_inside.x);
            }
            other => panic!("expected TIR, got {other:?}"),
        }
    }

    #[test]
    fn refracting_back_reproduces_the_incident_direction() {
        // peer-tests.md: 80 degrees from outside refracts to 41.0364105 degrees and back
        let wi = incident(80.0);
        let Refraction::Transmitted { dir, .. } = refract_at_interface(wi, Vec3::Y, 1.5) else {
            panic!()
        };
        assert!((angle_from(dir, -Vec3::Y) - 41.03641052520335).abs() < 1e-4);
        // light coming back up along -dir: ω_i (towards where it comes from) is dir itself
        let Refraction::Transmitted { dir: back, .. } = refract_at_interface(dir, Vec3::Y, 1.5)
        else {
            panic!()
        };
        assert!(
            (back - wi).length() < 1e-5,
            "leaves along the original incident direction: {back:?} vs {wi:?}"
        );
    }
}
