//! Textured BSDF parameters at extreme values (issue #19): a texture's texels are any finite
//! numbers (an OpenEXR may hold -1e30 or 1e30 where a scene value would be checked against
//! its range), and every BSDF must then still scatter without a panic. A roughness texture of
//! 1e30 once panicked in Beckmann's visible-normal sampling (found by the `mitsuba_xml` fuzz
//! target, `fuzz/fuzz_targets/common.rs`'s assets).
//!
//! Each case is a sphere of one BSDF kind with one of its textured parameters (the kind's
//! `TEXTURED`) given as a 2 x 2 OpenEXR of one value, under a constant environment, rendered
//! by the path tracer at 8 x 8 and 4 samples per pixel.

use snell::formats::{load_scene_with, MitsubaOptions};
use snell::materials::Bsdf;
use std::path::Path;

/// The texel values tried: beyond every parameter's range on both sides, its bounds, inside.
const VALUES: [f32; 7] = [-1e30, -1.0, 0.0, 1e-30, 0.5, 2.0, 1e30];

fn write_constant_exr(path: &Path, value: f32) {
    exr::prelude::write_rgb_file(path, 2, 2, |_, _| (value, value, value)).unwrap();
}

fn scene_xml(kind: &str, param: &str, texture: &str) -> String {
    format!(
        r#"<scene version="3.0.0">
    <integrator type="path"><integer name="max_depth" value="6"/></integrator>
    <sensor type="perspective">
        <float name="fov" value="40"/>
        <transform name="to_world"><lookat origin="0, 0, 4" target="0, 0, 0" up="0, 1, 0"/></transform>
        <sampler type="independent"><integer name="sample_count" value="4"/></sampler>
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="8"/></film>
    </sensor>
    <shape type="sphere">
        <bsdf type="{kind}">
            <texture type="bitmap" name="{param}">
                <string name="filename" value="{texture}"/>
                <boolean name="raw" value="true"/>
            </texture>
        </bsdf>
    </shape>
    <emitter type="constant"><rgb name="radiance" value="1"/></emitter>
</scene>
"#
    )
}

/// Every textured parameter of every kind at every value of [`VALUES`]: the scene loads and
/// renders (a pixel may be dropped as NaN or infinite, as with any sample; none may panic),
/// and an in-range value gives finite pixels.
#[test]
fn extreme_texels_never_panic() {
    let dir = std::env::temp_dir().join(format!("snell-extreme-textures-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for (i, value) in VALUES.iter().enumerate() {
        write_constant_exr(&dir.join(format!("v{i}.exr")), *value);
    }
    let mut cases = 0;
    for kind in Bsdf::KINDS {
        for param in Bsdf::textured_params(kind) {
            for (i, value) in VALUES.iter().enumerate() {
                let path = dir.join(format!("{kind}_{param}_{i}.xml"));
                std::fs::write(&path, scene_xml(kind, param, &format!("v{i}.exr"))).unwrap();
                let loaded = load_scene_with(&path, &MitsubaOptions::default())
                    .unwrap_or_else(|e| panic!("{kind} {param} = {value}: {e}"));
                let out = snell::render::render(&loaded.scene, &loaded.settings, &|| {});
                if (0.0..=1.0).contains(value) {
                    let finite = out.image.pixels.iter().all(|p| p.is_finite());
                    assert!(finite, "{kind} {param} = {value}: a pixel is not finite");
                }
                cases += 1;
            }
        }
    }
    // every kind's `textured_params` is reached: 39 parameters of 10 kinds, 7 values each
    assert_eq!(cases, 39 * VALUES.len(), "cases");
    std::fs::remove_dir_all(&dir).unwrap();
}
