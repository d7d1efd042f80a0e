//! The feature scenes of `../shared/scenes/mitsuba/features/` that Snell renders, each against
//! Mitsuba 3.9.1's reference by `common::check_feature_scene` (issue #17's agreement check).

mod common;

#[test]
#[ignore = "anisotropic tangents are not yet dp/du (#17)"]
fn rough_metals_agree_with_mitsuba() {
    common::check_feature_scene("rough_metals");
}
