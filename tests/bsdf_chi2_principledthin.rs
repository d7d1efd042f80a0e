//! The thin principled BSDF (issue #17): eval and pdf against Mitsuba 3.9.1's own (numbers
//! from `tests/refs/principled_values.py`, its output `tests/refs/principled_values.txt`);
//! sampling against pdf by chi-square (`tests/common/chi2.rs`) at several parameter sets and
//! incident angles, down to grazing, from either side; sample weights and energy; a Mitsuba
//! scene with `<bsdf type="principledthin">`.

mod common;
use common::bsdf::{at, check_mitsuba_values, sample_albedo};
use common::chi2::*;
use snell::materials::{Bsdf, PrincipledThin};
use snell::Vec3;

/// The incident angles of every chi-square run: near normal, oblique, grazing (cos θ = 0.05).
fn directions() -> Vec<Vec3> {
    vec![at(0.95, 0.3), at(0.5, 2.0), at(0.05, -1.0)]
}

fn thin(f: impl FnOnce(&mut PrincipledThin)) -> PrincipledThin {
    let mut b = PrincipledThin::new();
    f(&mut b);
    b
}

/// A PrincipledThin from the script's `name=value;...` (Mitsuba's names).
fn thin_from(params: &str) -> PrincipledThin {
    let mut b = PrincipledThin::new();
    for kv in params.split(';').filter(|s| *s != "-") {
        let (k, v) = kv.split_once('=').unwrap();
        let x: Vec<f32> = v.split(',').map(|x| x.parse().unwrap()).collect();
        match k {
            "base_color" => b.base_color = Vec3::new(x[0], x[1], x[2]),
            "roughness" => b.roughness = x[0],
            "anisotropic" => b.anisotropic = x[0],
            "spec_trans" => b.spec_trans = x[0],
            "eta" => b.eta = x[0],
            "spec_tint" => b.spec_tint = x[0],
            "sheen" => b.sheen = x[0],
            "sheen_tint" => b.sheen_tint = x[0],
            "flatness" => b.flatness = x[0],
            "diff_trans" => b.diff_trans = x[0],
            "diffuse_reflectance_sampling_rate" => b.diffuse_reflectance_rate = x[0],
            "specular_reflectance_sampling_rate" => b.specular_reflectance_rate = x[0],
            "specular_transmittance_sampling_rate" => b.specular_transmittance_rate = x[0],
            "diffuse_transmittance_sampling_rate" => b.diffuse_transmittance_rate = x[0],
            _ => panic!("unknown parameter {k}"),
        }
    }
    b
}

/// The parameter sets of the chi-square and energy runs.
fn cases() -> Vec<PrincipledThin> {
    vec![
        // the defaults: diffuse reflection only
        PrincipledThin::new(),
        // every lobe
        thin(|b| {
            b.base_color = Vec3::new(0.8, 0.3, 0.2);
            b.roughness = 0.4;
            b.spec_trans = 0.6;
            b.eta = 1.4;
            b.diff_trans = 0.8;
            b.sheen = 0.4;
            b.sheen_tint = 0.3;
            b.spec_tint = 0.5;
            b.flatness = 0.4;
        }),
        // anisotropic
        thin(|b| {
            b.base_color = Vec3::new(0.5, 0.7, 0.9);
            b.roughness = 0.25;
            b.anisotropic = 0.6;
            b.spec_trans = 0.3;
            b.eta = 1.6;
            b.diff_trans = 0.5;
        }),
        // only the specular lobes, sharp (the transmission's α = 0.0156)
        thin(|b| {
            b.base_color = Vec3::splat(0.9);
            b.roughness = 0.2;
            b.spec_trans = 1.0;
            b.eta = 1.5;
        }),
        // an index below 1, rough
        thin(|b| {
            b.roughness = 0.7;
            b.spec_trans = 1.0;
            b.eta = 0.8;
            b.spec_tint = 1.0;
        }),
        // only the diffuse transmission
        thin(|b| {
            b.base_color = Vec3::new(0.6, 0.8, 0.4);
            b.roughness = 0.1;
            b.diff_trans = 2.0;
        }),
        // skewed sampling rates
        thin(|b| {
            b.roughness = 0.3;
            b.spec_trans = 0.4;
            b.diff_trans = 1.0;
            b.diffuse_reflectance_rate = 0.5;
            b.specular_reflectance_rate = 2.0;
            b.specular_transmittance_rate = 0.3;
            b.diffuse_transmittance_rate = 1.5;
        }),
    ]
}

/// The points per cell of the pdf's integration: more for a sharp lobe (the reflection's
/// roughness, or the transmission's scaled by 0.65 η - 0.35, below 0.2), whose grazing peak
/// the common 4 x 4 points miss (at roughness 0.2, η 1.5 and cos θ_o = 0.05, 5 x 5 points give
/// p = 1e-4, 8 x 8 and 12 x 12 the same 5e-3).
fn refine(b: &PrincipledThin) -> (usize, usize) {
    let r = if b.spec_trans > 0.0 {
        b.roughness.min((0.65 * b.eta - 0.35) * b.roughness)
    } else {
        1.0
    };
    if r < 0.2 {
        (8, 8)
    } else {
        (3, 3)
    }
}

/// Every run of `runs` (cases, sides) passes at significance 0.01 over all of them (Sidak);
/// returns the range of the p-values.
fn all_pass_on(runs: &[(PrincipledThin, bool)], first_seed: u64) -> (f64, f64) {
    let runs: Vec<(Bsdf, bool)> = runs
        .iter()
        .map(|(b, front)| (Bsdf::PrincipledThin(*b), *front))
        .collect();
    all_pass_by(&runs, &directions(), first_seed, |bsdf, wo, front, seed| {
        let Bsdf::PrincipledThin(b) = bsdf else {
            unreachable!("principledthin runs")
        };
        chi2_p_value_refined(bsdf, wo, front, seed, refine(b))
    })
}

/// ω_o outside (`front` true) and inside: the sheet is the same from both sides.
#[test]
fn principledthin_sampling_matches_its_pdf_outside() {
    let runs: Vec<_> = cases().into_iter().map(|b| (b, true)).collect();
    let (lo, hi) = all_pass_on(&runs, 300);
    eprintln!("principledthin, outside: p-values in [{lo:.3e}, {hi:.3}]");
}

#[test]
fn principledthin_sampling_matches_its_pdf_inside() {
    let runs: Vec<_> = cases().into_iter().map(|b| (b, false)).collect();
    let (lo, hi) = all_pass_on(&runs, 400);
    eprintln!("principledthin, inside: p-values in [{lo:.3e}, {hi:.3}]");
}

/// Each sample's weight is f |cos| / pdf, and the albedo stays below 1 (+ noise) where the
/// model conserves energy (no retro-reflection at high roughness, no sheen, not grazing).
#[test]
fn principledthin_weights_and_energy() {
    let mut rng = common::Rng::new(11);
    let mut highest: f32 = 0.0;
    for b in cases() {
        for front in [true, false] {
            for wo in directions() {
                let albedo = sample_albedo(&Bsdf::PrincipledThin(b), wo, front, &mut rng, 20_000);
                let conserving = b.roughness <= 0.3 && b.sheen == 0.0 && wo.z > 0.1;
                if conserving {
                    highest = highest.max(albedo.max_element());
                    assert!(
                        albedo.max_element() < 1.01,
                        "{b:?} at {wo}: albedo {albedo}"
                    );
                }
            }
        }
    }
    eprintln!("principledthin: highest conserving albedo {highest}");
}

/// Snell's eval and pdf equal Mitsuba 3.9.1's (`tests/refs/principled_values.py`) within
/// 1e-3 relative, with ω_o on either side.
#[test]
fn principledthin_values_are_mitsubas() {
    let checked = check_mitsuba_values(
        include_str!("refs/principled_values.txt"),
        "principledthin",
        |params| Bsdf::PrincipledThin(thin_from(params)),
        |_, _, pdf| pdf,
    );
    assert!(checked >= 300, "{checked}");
}

const SENSOR: &str = r#"<sensor type="perspective"><transform name="to_world"><lookat origin="0, 0, 5" target="0, 0, 0" up="0, 1, 0"/></transform></sensor>"#;

/// A Mitsuba scene with one sphere of the BSDF `bsdf`, loaded.
fn load_xml(name: &str, bsdf: &str) -> Result<snell::formats::LoadedScene, String> {
    let d = std::env::temp_dir().join(format!("snell-thin-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    let path = d.join("s.xml");
    let text = format!(
        "<scene version=\"3.0.0\">\n<shape type=\"sphere\">\n    {bsdf}\n</shape>\n{SENSOR}\n</scene>\n"
    );
    std::fs::write(&path, text).unwrap();
    snell::formats::load_scene(&path)
        .map_err(|e| e.to_string().replace(&format!("{}/", d.display()), ""))
}

/// Mitsuba's example of the plugin's documentation loads with its values; the surface is
/// two-sided; bad values are errors at their place in the file.
#[test]
fn principledthin_loads_from_mitsuba_xml() {
    let s = load_xml(
        "example",
        r#"<bsdf type="principledthin">
        <rgb name="base_color" value="0.7,0.1,0.1"/>
        <float name="roughness" value="0.15"/>
        <float name="spec_tint" value="0.1"/>
        <float name="anisotropic" value="0.5"/>
        <float name="spec_trans" value="0.8"/>
        <float name="diff_trans" value="0.3"/>
        <float name="eta" value="1.33"/>
        <float name="specular_transmittance_sampling_rate" value="2"/>
    </bsdf>"#,
    )
    .unwrap();
    let m = &s.scene.materials[s.scene.shapes.analytic[0].material as usize];
    let Bsdf::PrincipledThin(b) = m.bsdf else {
        panic!("not principledthin: {:?}", m.bsdf)
    };
    let expected = PrincipledThin {
        base_color: Vec3::new(0.7, 0.1, 0.1),
        roughness: 0.15,
        spec_tint: 0.1,
        anisotropic: 0.5,
        spec_trans: 0.8,
        diff_trans: 0.3,
        eta: 1.33,
        specular_transmittance_rate: 2.0,
        ..PrincipledThin::new()
    };
    assert_eq!(b, expected);
    assert!(m.two_sided && m.bsdf.transmits() && m.needs_uv());
    let textured = load_xml(
        "texture",
        r#"<bsdf type="principledthin"><texture type="checkerboard" name="diff_trans"/></bsdf>"#,
    )
    .unwrap();
    let m = &textured.scene.materials[textured.scene.shapes.analytic[0].material as usize];
    assert!(m.surface.is_some() && m.needs_uv());
    let e = load_xml(
        "range",
        r#"<bsdf type="principledthin"><float name="diff_trans" value="2.5"/></bsdf>"#,
    )
    .unwrap_err();
    assert!(
        e.starts_with("s.xml:3:") && e.contains("diff_trans must be within [0, 2], not 2.5"),
        "{e}"
    );
    // Snell's TOML format reads the same names
    let toml = "[camera]\neye = [0, 0, 5]\nlook_at = [0, 0, 0]\nfov = 40\n[materials.m]\ntype = \"principledthin\"\nspec_trans = 0.5\nroughness = -1\n[[shapes]]\ntype = \"sphere\"\nmaterial = \"m\"\n";
    let e = snell::formats::parse_scene(std::path::Path::new("s.toml"), toml)
        .unwrap_err()
        .to_string();
    assert!(
        e.starts_with("s.toml:8:") && e.contains("roughness must be within [0, 1], not -1"),
        "{e}"
    );
}
