//! Mitsuba 3 scenes as they are (issue #4): every reference scene loads, its first-hit images
//! (AOVs) equal Mitsuba's, and direct lighting matches Mitsuba's render.

use snell::film::{compare, read_exr, Image};
use snell::formats::{load_scene, LoadedScene};
use snell::integrators::{Integrator, WhittedIntegrator};
use snell::render::{render, render_aov, Aov};
use snell::Vec3;
use std::path::{Path, PathBuf};

const SCENES: [&str; 4] = ["point_light", "whitted", "cbox", "furnace"];

fn shared(rel: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../shared/scenes/mitsuba")
        .join(rel)
}

fn scene(name: &str) -> LoadedScene {
    load_scene(&shared(&format!("{name}.xml"))).unwrap_or_else(|e| panic!("{name}: {e}"))
}

#[test]
fn every_reference_scene_loads() {
    for name in SCENES {
        let s = scene(name);
        assert_eq!(
            (
                s.settings.image.width,
                s.settings.image.height,
                s.settings.image.spp
            ),
            (256, 256, 64),
            "{name}"
        );
    }
    let cbox = scene("cbox");
    assert_eq!(
        cbox.scene.shapes.meshes.len(),
        8,
        "6 rectangles (light included) and 2 cubes"
    );
    assert_eq!(
        cbox.scene
            .materials
            .iter()
            .filter(|m| m.emission != Vec3::ZERO)
            .count(),
        1
    );
    assert!(
        matches!(cbox.settings.integrator, Integrator::Path(p) if p.max_depth == 8 && p.rr_depth == 5)
    );
    assert_eq!(scene("furnace").scene.background, Vec3::ONE);
    assert_eq!(scene("whitted").scene.shapes.analytic.len(), 3);
}

/// The pixels of our first-hit image that differ from Mitsuba's by more than 1e-4 relative,
/// among those where both hit the same surface (same geometric normal), split into those the
/// camera ray meets at grazing incidence (|cos| < 0.1, where a rounding difference in the ray
/// moves the hit point along the surface by 1/cos as much) and the others; and how many pixels
/// hit a different surface (or only one of the two hit) at a different distance: a ray that
/// meets two surfaces exactly where they join (a box's corner edge) may be given to either.
fn aov_mismatches(s: &LoadedScene, name: &str) -> (Vec<String>, Vec<String>, usize) {
    let camera = s.settings.camera(&s.scene);
    let ours_n = render_aov(&s.scene, &s.settings, Aov::Normal);
    let ours_d = render_aov(&s.scene, &s.settings, Aov::Distance);
    let ref_d = read_exr(&shared(&format!("aov/{name}_dist.exr"))).unwrap();
    let mut grazing = Vec::new();
    let ref_n = read_exr(&shared(&format!("aov/{name}_ng.exr"))).unwrap();
    let mut bad = Vec::new();
    let mut other_surface = 0;
    for (aov, file) in [
        (Aov::Position, "pos"),
        (Aov::Distance, "dist"),
        (Aov::Normal, "ng"),
    ] {
        let ours: Image = render_aov(&s.scene, &s.settings, aov);
        let reference = read_exr(&shared(&format!("aov/{name}_{file}.exr"))).unwrap();
        assert_eq!(
            (ours.width, ours.height),
            (reference.width, reference.height)
        );
        for y in 0..ours.height {
            for x in 0..ours.width {
                let (n_ours, n_ref) = (ours_n.get(x, y), ref_n.get(x, y));
                let same_surface =
                    n_ours != Vec3::ZERO && n_ref != Vec3::ZERO && n_ours.dot(n_ref) > 0.999;
                if !same_surface {
                    let (d_ours, d_ref) = (ours_d.get(x, y).x, ref_d.get(x, y).x);
                    let tie = (d_ours - d_ref).abs() <= 1e-4 * d_ref.max(1.0);
                    if aov == Aov::Normal && (n_ours - n_ref).length() > 1e-3 && !tie {
                        if other_surface < 10 {
                            eprintln!("{name} ({x}, {y}) hits another surface: normal {n_ours:?}, Mitsuba {n_ref:?}");
                        }
                        other_surface += 1;
                    }
                    continue;
                }
                let (a, r) = (ours.get(x, y), reference.get(x, y));
                let scale = r.abs().max_element().max(1.0);
                if (a - r).abs().max_element() > 1e-4 * scale {
                    let cos = camera
                        .ray(x as f32 + 0.5, y as f32 + 0.5)
                        .dir
                        .dot(n_ref)
                        .abs();
                    let line =
                        format!("{name} {file} ({x}, {y}) cos {cos:.3}: ours {a:?}, Mitsuba {r:?}");
                    if cos < 0.1 {
                        grazing.push(line);
                    } else {
                        bad.push(line);
                    }
                }
            }
        }
    }
    (bad, grazing, other_surface)
}

#[test]
fn first_hit_images_equal_mitsubas() {
    for name in SCENES {
        let s = scene(name);
        let (bad, grazing, other_surface) = aov_mismatches(&s, name);
        for line in bad.iter().chain(&grazing).take(20) {
            eprintln!("{line}");
        }
        assert!(
            grazing.len() <= 10,
            "{name}: {} grazing pixels differ",
            grazing.len()
        );
        assert!(
            bad.is_empty(),
            "{name}: {} pixels differ by more than 1e-4 relative",
            bad.len()
        );
        // rays that graze an edge may hit the neighbouring surface in one renderer and not the
        // other: a handful of pixels out of 65536
        eprintln!("{name}: {other_surface} pixels hit another surface than in Mitsuba");
        assert!(
            other_surface <= 10,
            "{name}: {other_surface} pixels hit another surface"
        );
    }
}

/// point_light.xml is direct light only (path tracer at max_depth 2). The Whitted integrator
/// computes exactly that for diffuse surfaces under a point light, so it must match Mitsuba's
/// 1024 spp reference at 64 spp: relative MSE below 1e-4 and every channel mean within 0.5%.
#[test]
fn direct_lighting_matches_mitsuba() {
    for integrator in [
        Integrator::Whitted(WhittedIntegrator::default()),
        Integrator::Direct {
            hide_emitters: false,
        },
    ] {
        let mut s = scene("point_light");
        s.settings.integrator = integrator.clone();
        assert_eq!(s.settings.image.spp, 64);
        let ours = render(&s.scene, &s.settings, &|| {}).image;
        let reference = read_exr(&shared("refs/point_light.exr")).unwrap();
        let c = compare(&ours, &reference, 16);
        let name = integrator.name();
        eprintln!(
            "point_light, {name}: relative MSE {:e}, mean deviation {:e}",
            c.relative_mse, c.mean_deviation
        );
        assert!(
            c.relative_mse < 1e-4,
            "{name}: relative MSE {}",
            c.relative_mse
        );
        assert!(
            c.mean_deviation < 0.005,
            "{name}: channel means {:?} vs {:?}",
            c.mean,
            c.reference_mean
        );
    }
}
