//! The `plastics` feature scene of issue #17 (`../shared/scenes/mitsuba/features/plastics.xml`:
//! `plastic` at ior 1.9, `roughplastic` GGX 0.1 and Beckmann 0.3 with `nonlinear`) against
//! Mitsuba 3.9.1's reference.

mod common;

#[test]
fn plastics_agree_with_mitsuba() {
    common::check_feature_scene("plastics");
}
