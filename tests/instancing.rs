//! Instancing and cylinders (issue #18, item 5): Mitsuba's `shapegroup` and `instance` through
//! the two-level BVH (`accel::two_level`), and its `cylinder`.

mod common;

#[test]
fn instancing_agrees_with_mitsuba() {
    common::check_feature_scene("instancing");
}
