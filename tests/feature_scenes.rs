//! The feature scenes of `../shared/scenes/mitsuba/features/` that Snell renders, each against
//! Mitsuba 3.9.1's reference by `common::check_feature_scene` (issue #17's agreement check).

mod common;

#[test]
fn rough_metals_agree_with_mitsuba() {
    common::check_feature_scene("rough_metals");
}

#[test]
fn textures_agree_with_mitsuba() {
    common::check_feature_scene("textures");
}

#[test]
fn mask_blend_agree_with_mitsuba() {
    common::check_feature_scene("mask_blend");
}

#[test]
fn normal_bump_agree_with_mitsuba() {
    common::check_feature_scene("normal_bump");
}
