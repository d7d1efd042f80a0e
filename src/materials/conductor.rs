//! The smooth conductor (Mitsuba's `conductor` with `eta` and `k`): a mirror whose reflectance
//! is the complex Fresnel reflectance of the metal (`optics::fresnel_conductor`).

use super::{Bsdf, BsdfSample, Mirror};
use crate::geometry::ShadingFrame;
use crate::optics::metals::{named_metal, NAMED_METALS};
use crate::optics::{fresnel_conductor, reflect};
use crate::params::{Params, SceneError};

/// A conductor's complex index of refraction from its parameters, as Mitsuba reads them:
/// `eta` and `k` (both or neither), or `material`, one of Mitsuba's named metals (`Au`,
/// `Cu`, ...: `optics::metals`) or `"none"` (the default: `None`, a perfect reflector).
pub(crate) fn eta_k_from_params(p: &mut Params) -> Result<Option<(Vec3, Vec3)>, SceneError> {
    let material = p.string(&["material"])?;
    let eta = p.color(&["eta"])?;
    let k = p.color(&["k"])?;
    match (eta, k, material) {
        (Some(eta), Some(k), None) => Ok(Some((eta, k))),
        (Some(_), Some(_), Some((_, loc))) => Err(p.error(
            &loc,
            "give a conductor either a `material` or `eta` and `k`, not both",
        )),
        (None, None, None) => Ok(None),
        (None, None, Some((m, _))) if m == "none" => Ok(None),
        (None, None, Some((m, loc))) => named_metal(&m).map(Some).ok_or_else(|| {
            let names: Vec<&str> = NAMED_METALS.iter().map(|(n, _, _)| *n).collect();
            p.error(
                &loc,
                format!(
                    "unknown conductor material `{m}` (supported: none, {})",
                    names.join(", ")
                ),
            )
        }),
        _ => Err(p.error_at_kind("a conductor needs both `eta` and `k`, or neither")),
    }
}
use glam::Vec3;

/// A smooth metal: the complex Fresnel reflectance of index `eta` + i `k` (per channel,
/// relative to the outside), times `specular`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Conductor {
    pub eta: Vec3,
    pub k: Vec3,
    pub specular: Vec3,
}

impl Conductor {
    /// The parameters a scene may texture (slots of [`Conductor::set_textured`]).
    pub const TEXTURED: &'static [&'static str] = &["specular_reflectance"];

    /// Sets textured parameter `slot` to its value at a hit.
    #[inline]
    pub fn set_textured(&mut self, slot: usize, value: Vec3) {
        if slot == 0 {
            self.specular = value;
        }
    }

    /// Mitsuba's `conductor`: `eta` and `k`, or a named `material` (see
    /// `eta_k_from_params`), and `specular_reflectance` (default 1). Without either it is
    /// a perfect mirror.
    pub fn bsdf_from_params(p: &mut Params) -> Result<Bsdf, SceneError> {
        let eta_k = eta_k_from_params(p)?;
        let specular = p.fraction_or(&["specular_reflectance"], Vec3::ONE)?;
        Ok(match eta_k {
            Some((eta, k)) => Bsdf::Conductor(Conductor { eta, k, specular }),
            None => Bsdf::Mirror(Mirror {
                reflectance: specular,
            }),
        })
    }

    /// The fraction reflected for light arriving at cos θ = `cos_theta`.
    #[inline]
    pub fn reflectance(&self, cos_theta: f32) -> Vec3 {
        self.specular * fresnel_conductor(cos_theta, self.eta, self.k)
    }

    #[inline(always)]
    pub fn sample(&self, frame: &ShadingFrame, wo: Vec3) -> Option<BsdfSample> {
        BsdfSample::delta(reflect(wo, frame.n), self.reflectance(wo.dot(frame.n)), 1.0)
    }
}

#[cfg(test)]
mod tests {
    use crate::optics::metals::{named_metal, NAMED_METALS};
    use glam::Vec3;

    /// The table is Mitsuba's own reduction: gold as Mitsuba 3.9.1's scalar_rgb `conductor`
    /// with `material="Au"` reports it (`mi.traverse(bsdf)`: eta 0.143036, 0.375307, 1.44205;
    /// k 3.983, 2.38556, 1.60336), and every name is found by the search of the sorted table.
    #[test]
    fn named_metals_are_mitsubas() {
        let (eta, k) = named_metal("Au").unwrap();
        assert!(
            (eta - Vec3::new(0.143036, 0.375307, 1.44205))
                .abs()
                .max_element()
                < 1e-5
        );
        assert!((k - Vec3::new(3.983, 2.38556, 1.60336)).abs().max_element() < 1e-5);
        for (name, eta, _) in NAMED_METALS {
            assert_eq!(named_metal(name).unwrap().0, Vec3::from(*eta), "{name}");
        }
        assert!(NAMED_METALS.len() > 60 && named_metal("Unobtainium").is_none());
    }
}
