//! Issue #17, meshes: the feature scene `smooth_meshes` (OBJ with vertex normals, OBJ without
//! them, whose normals are computed as Mitsuba computes them, `face_normals`, PLY with normals
//! and texture coordinates) agrees with Mitsuba 3.9.1's reference.

mod common;

#[test]
fn smooth_meshes_agree_with_mitsuba() {
    common::check_feature_scene("smooth_meshes");
}
