//! Textures against Mitsuba 3.9.1 (issue #17): the `bitmap` texture's values at chosen (u, v)
//! for every filter and wrap mode, sRGB-decoded and raw, on the feature scenes' images, as
//! Mitsuba's own `bitmap` gives them (`tests/refs/texture_values.py` printed the numbers); and
//! the bad-input errors of textures.

use snell::params::{Param, Params, Sources, Value};
use snell::textures::{Texture, TextureCache, TexturePoint};
use snell::Vec3;
use std::path::Path;

/// (file, raw, filter_type, wrap_mode, [u, v, r, g, b] lookups).
type Case = (
    &'static str,
    bool,
    &'static str,
    &'static str,
    &'static [[f32; 5]],
);

const MITSUBA: &[Case] = &[
    (
        "tiles.png",
        false,
        "bilinear",
        "repeat",
        &[
            [0.1, 0.2, 0.7835377, 0.09828084, 0.4227295],
            [0.5, 0.5, 0.4083212, 0.2602167, 0.2176933],
            [0.93, 0.07, 0.7835376, 0.5428521, 0.5366265],
            [-0.3, 1.4, 0.03310473, 0.3767685, 0.2759423],
            [1.7, -0.6, 0.03310473, 0.3767685, 0.2759423],
            [0.0, 0.0, 0.4083212, 0.3357078, 0.3190837],
            [2.51, 3.49, 0.7835376, 0.2654524, 0.2224135],
        ],
    ),
    (
        "tiles.png",
        false,
        "nearest",
        "mirror",
        &[
            [0.1, 0.2, 0.7835376, 0.09758743, 0.4232678],
            [0.5, 0.5, 0.03310473, 0.2622506, 0.2158604],
            [0.93, 0.07, 0.7835376, 0.5457248, 0.5394799],
            [-0.3, 1.4, 0.03310473, 0.1682694, 0.1651322],
            [1.7, -0.6, 0.03310473, 0.1682694, 0.1651322],
            [0.0, 0.0, 0.03310473, 0.07421361, 0.6038277],
            [2.51, 3.49, 0.03310473, 0.2663555, 0.2086368],
        ],
    ),
    (
        "stripes.png",
        false,
        "bilinear",
        "mirror",
        &[
            [0.1, 0.2, 0.03901284, 0.02940597, 0.3335947],
            [0.5, 0.5, 0.7361698, 0.1576293, 0.08588219],
            [0.93, 0.07, 0.04513796, 0.5421034, 0.08587258],
            [-0.3, 1.4, 0.03457072, 0.7415683, 0.01284209],
            [1.7, -0.6, 0.03457054, 0.7415683, 0.01284214],
            [0.0, 0.0, 0.2158604, 0.7454042, 0.8879229],
            [2.51, 3.49, 0.8701092, 0.2458759, 0.1871513],
        ],
    ),
    (
        "stripes.png",
        true,
        "bilinear",
        "clamp",
        &[
            [0.1, 0.2, 0.212549, 0.1866667, 0.6116471],
            [0.5, 0.5, 0.8725491, 0.4313726, 0.3215687],
            [0.93, 0.07, 0.2279217, 0.7614902, 0.3215687],
            [-0.3, 1.4, 0.5019608, 0.06666667, 0.3215686],
            [1.7, -0.6, 0.9098039, 0.8784314, 0.3215686],
            [0.0, 0.0, 0.5019608, 0.8784314, 0.9490197],
            [2.51, 3.49, 0.909804, 0.06666667, 0.1921569],
        ],
    ),
    (
        "tiles.png",
        false,
        "nearest",
        "clamp",
        &[
            [0.1, 0.2, 0.7835376, 0.09758743, 0.4232678],
            [0.5, 0.5, 0.03310473, 0.2622506, 0.2158604],
            [0.93, 0.07, 0.7835376, 0.5457248, 0.5394799],
            [-0.3, 1.4, 0.7835376, 0.07421361, 0.03433977],
            [1.7, -0.6, 0.7835376, 0.5972021, 0.6038277],
            [0.0, 0.0, 0.03310473, 0.07421361, 0.6038277],
            [2.51, 3.49, 0.03310473, 0.5972021, 0.03433977],
        ],
    ),
    (
        "roughness.exr",
        true,
        "bilinear",
        "repeat",
        &[
            [0.1, 0.2, 0.0584375, 0.0584375, 0.0584375],
            [0.5, 0.5, 0.2184375, 0.2184375, 0.2184375],
            [0.93, 0.07, 0.3904375, 0.3904375, 0.3904375],
            [-0.3, 1.4, 0.2984375, 0.2984375, 0.2984375],
            [1.7, -0.6, 0.2984375, 0.2984375, 0.2984375],
            [0.0, 0.0, 0.2184375, 0.2184375, 0.2184375],
            [2.51, 3.49, 0.2224375, 0.2224375, 0.2224375],
        ],
    ),
];

fn features() -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/scenes/mitsuba/features/textures")
}

fn bitmap(file: &str, raw: bool, filter: &str, wrap: &str, cache: &mut TextureCache) -> Texture {
    let sources = Sources::one(&features().join("scene.xml"), "");
    let param = |name: &str, value: Value| Param {
        name: name.to_string(),
        value,
        loc: Default::default(),
        name_loc: Default::default(),
    };
    let mut p = Params::new(
        &sources,
        "texture",
        "plugin",
        "bitmap".to_string(),
        Default::default(),
        vec![
            param("filename", Value::String(file.to_string())),
            param("raw", Value::Bool(raw)),
            param("filter_type", Value::String(filter.to_string())),
            param("wrap_mode", Value::String(wrap.to_string())),
        ],
    );
    Texture::from_params(&mut p, cache).unwrap()
}

#[test]
fn bitmap_values_are_mitsubas() {
    let mut cache = TextureCache::default();
    for &(file, raw, filter, wrap, lookups) in MITSUBA {
        let t = bitmap(file, raw, filter, wrap, &mut cache);
        for &[u, v, r, g, b] in lookups {
            let got = t.eval(&TexturePoint::uv(glam::Vec2::new(u, v)));
            let want = Vec3::new(r, g, b);
            assert!(
                (got - want).abs().max_element() <= 2e-4,
                "{file} raw={raw} {filter} {wrap} at ({u}, {v}): {got} against Mitsuba's {want}"
            );
        }
    }
    // each file with its `raw` read once: tiles (sRGB), stripes (sRGB and raw), roughness
    assert_eq!(cache.len(), 4);
}

/// Snell's TOML format takes the same textures (`scenes/materials.toml`): the floor's bitmap
/// and the small sphere's checkerboard make two textured materials, and hits then carry
/// texture coordinates.
#[test]
fn toml_scenes_take_textures() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/materials.toml");
    let s = snell::formats::load_scene(&path).unwrap();
    assert!(s.scene.needs_uv);
    let textured = s
        .scene
        .materials
        .iter()
        .filter(|m| m.surface.is_some())
        .count();
    assert_eq!(textured, 2);
}

/// Bad textures are located errors: a missing image, an unreadable one, an unknown wrap
/// mode, a negative roughness beside a texture, an unknown named material.
#[test]
fn bad_textures_are_located_errors() {
    let dir = std::env::temp_dir().join(format!("snell_bad_textures_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("broken.png"), b"not a png at all").unwrap();
    let scene = |bsdf: &str| {
        format!(
            "<scene version=\"3.0.0\">\n<sensor type=\"perspective\"/>\n<shape type=\"sphere\">\n{bsdf}\n</shape>\n</scene>\n"
        )
    };
    let cases = [
        (
            r#"<bsdf type="diffuse"><texture name="reflectance" type="bitmap"><string name="filename" value="missing.png"/></texture></bsdf>"#,
            "missing.png",
        ),
        (
            r#"<bsdf type="diffuse"><texture name="reflectance" type="bitmap"><string name="filename" value="broken.png"/></texture></bsdf>"#,
            "cannot read the image",
        ),
        (
            r#"<bsdf type="diffuse"><texture name="reflectance" type="bitmap"><string name="filename" value="broken.png"/><string name="wrap_mode" value="wobble"/></texture></bsdf>"#,
            "unknown wrap_mode `wobble`",
        ),
        (
            r#"<bsdf type="roughconductor"><float name="alpha" value="-0.1"/></bsdf>"#,
            "alpha",
        ),
        (
            r#"<bsdf type="roughconductor"><string name="material" value="Unobtainium"/></bsdf>"#,
            "Unobtainium",
        ),
    ];
    for (i, (bsdf, expected)) in cases.iter().enumerate() {
        let path = dir.join(format!("scene{i}.xml"));
        std::fs::write(&path, scene(bsdf)).unwrap();
        let Err(err) = snell::formats::load_scene(&path) else {
            panic!("case {i} loads")
        };
        let err = err.to_string();
        let located = format!("{}:4:", path.display());
        assert!(err.contains(&located), "{err}");
        assert!(err.contains(expected), "{err}");
    }
    std::fs::remove_dir_all(&dir).ok();
}

/// The height gradient a bump map reads equals Mitsuba 3.9.1's `eval_1_grad` of the same
/// bitmap (values printed by Mitsuba's scalar_rgb for `bumps_height.png`, raw, bilinear).
#[test]
fn bitmap_gradient_is_mitsubas() {
    let mut cache = TextureCache::default();
    let t = bitmap("bumps_height.png", true, "bilinear", "repeat", &mut cache);
    for (u, v, h, du, dv) in [
        (0.3, 0.4, 0.15949030, 0.65255, 12.0973),
        (0.52, 0.61, 0.28872952, -10.491, -7.17803),
        (0.1, 0.9, 0.34180379, -11.4447, 5.92314),
    ] {
        let uv = glam::Vec2::new(u, v);
        assert!(
            (t.eval_1(&TexturePoint::uv(uv)) - h).abs() < 1e-5,
            "{} against {h}",
            t.eval_1(&TexturePoint::uv(uv))
        );
        let g = t.eval_1_grad(&TexturePoint::uv(uv));
        assert!(
            (g - glam::Vec2::new(du, dv)).length() < 2e-3 * (du * du + dv * dv).sqrt(),
            "{g} against ({du}, {dv})"
        );
    }
}

/// Mitsuba's wrappers in Snell's TOML format: a material names the ones it wraps
/// (`bsdf = "..."`, `bsdfs = [...]`), built through the same layer as Mitsuba's nested
/// `<bsdf>`s; a wrapper that wraps itself, or names no material, is a located error.
#[test]
fn toml_wrappers_name_the_materials_they_wrap() {
    let head = "[camera]\neye = [0, 0, 5]\nlook_at = [0, 0, 0]\nfov = 40\n\n";
    let scene = format!(
        "{head}[materials.red]\ntype = \"diffuse\"\nreflectance = [0.8, 0.1, 0.1]\n\n\
         [materials.gold]\ntype = \"roughconductor\"\nmaterial = \"Au\"\n\n\
         [materials.mix]\ntype = \"blendbsdf\"\nweight = {{ texture = \"checkerboard\" }}\nbsdfs = [\"red\", \"gold\"]\n\n\
         [materials.holes]\ntype = \"mask\"\nopacity = 0.5\nbsdf = \"mix\"\n\n\
         [[shapes]]\ntype = \"sphere\"\ncenter = [0, 0, 0]\nradius = 1\nmaterial = \"holes\"\n"
    );
    let s = snell::formats::parse_scene(Path::new("wrappers.toml"), &scene).unwrap();
    // materials in the order of their names: 0 the default, gold, holes, mix, red
    let holes = &s.scene.materials[2];
    assert!(holes.opacity.is_some() && holes.surface.is_some());
    assert!(s.scene.has_masks);
    for (bad, expected, line) in [
        ("[materials.a]\ntype = \"mask\"\nbsdf = \"a\"\n", "wraps itself", 8),
        ("[materials.a]\ntype = \"mask\"\nbsdf = \"nothing\"\n", "no material is called `nothing`", 8),
        ("[materials.a]\ntype = \"blendbsdf\"\nbsdf = \"a2\"\n[materials.a2]\ntype = \"diffuse\"\n", "exactly two", 7),
    ] {
        let Err(err) = snell::formats::parse_scene(Path::new("w.toml"), &format!("{head}{bad}")) else {
            panic!("{bad} loads")
        };
        let err = err.to_string();
        assert!(err.contains(expected) && err.contains(&format!("w.toml:{line}:")), "{err}");
    }
}
