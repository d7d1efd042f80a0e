//! The chi-square test of each BSDF's sampling routine against its density (pbrt-v4
//! `bsdfs_test.cpp`, Mitsuba `chi2.py`; peer-tests.md): 80 (θ) x 160 (φ) bins, 1e6 samples,
//! expected counts by integrating the pdf over each cell, cells expecting fewer than 5 pooled,
//! significance 0.01 Sidak-corrected over the runs. Snell has no microfacet BSDFs yet: the
//! cases are the Lambertian and normalised Phong lobes, and the microfacet distributions'
//! sampling of normals at the peer list's GGX roughnesses.

mod common;

use common::chi2::*;
use snell::materials::{Bsdf, Diffuse, Phong};
use snell::Vec3;

#[test]
fn bsdf_sampling_matches_its_pdf() {
    let bsdfs = [
        Bsdf::Diffuse(Diffuse {
            reflectance: Vec3::splat(0.5),
        }),
        Bsdf::Phong(Phong {
            diffuse: Vec3::splat(0.4),
            specular: Vec3::splat(0.5),
            exponent: 20.0,
            mirror: Vec3::ZERO,
        }),
        Bsdf::Phong(Phong {
            diffuse: Vec3::ZERO,
            specular: Vec3::splat(0.8),
            exponent: 5.0,
            mirror: Vec3::ZERO,
        }),
    ];
    let directions = [
        Vec3::Z,
        Vec3::new(0.6, 0.0, 0.8),
        Vec3::new(-0.3, 0.9, 0.3).normalize(),
    ];
    all_pass(&bsdfs, &directions, 1);
}

/// The rough conductor of peer-tests.md: GGX, eta 2, k 4, roughness (0.5, 0.5) and
/// (0.3, 0.15), sampling visible normals and the whole distribution; and Beckmann.
#[test]
fn rough_conductor_sampling_matches_its_pdf() {
    use snell::materials::microfacet::{Microfacet, MicrofacetKind::*};
    use snell::materials::RoughConductor;
    let rough = |kind, au, av, visible| {
        Bsdf::RoughConductor(RoughConductor {
            distribution: Microfacet::new(kind, au, av, visible),
            eta_k: Some((Vec3::splat(2.0), Vec3::splat(4.0))),
            specular: Vec3::ONE,
        })
    };
    let bsdfs = [
        rough(Ggx, 0.5, 0.5, true),
        rough(Ggx, 0.3, 0.15, true),
        rough(Ggx, 0.3, 0.15, false),
        rough(Beckmann, 0.4, 0.4, false),
    ];
    all_pass(
        &bsdfs,
        &[Vec3::new(0.0, 0.0, 1.0), Vec3::new(0.6, 0.0, 0.8)],
        200,
    );
}

/// The microfacet normals (issue #17's distributions, before any rough BSDF uses them): the
/// peer list's GGX roughnesses (0.5, 0.5) and (0.3, 0.15), visible normals and the whole
/// distribution, and Beckmann's whole distribution, each against its density.
#[test]
fn microfacet_sampling_matches_its_pdf() {
    use snell::materials::microfacet::{Microfacet, MicrofacetKind::*};
    let cases = [
        Microfacet::new(Ggx, 0.5, 0.5, true),
        Microfacet::new(Ggx, 0.3, 0.15, true),
        Microfacet::new(Ggx, 0.3, 0.15, false),
        Microfacet::new(Beckmann, 0.5, 0.5, false),
        Microfacet::new(Beckmann, 0.3, 0.15, false),
    ];
    let directions = [Vec3::new(0.0, 0.0, 1.0), Vec3::new(0.8, 0.0, 0.6)];
    let alpha = sidak_alpha(cases.len() * directions.len());
    let mut seed = 100;
    for d in &cases {
        for wi in directions {
            let p = chi2(
                |rng| Some(d.sample(wi, (rng.next_f32(), rng.next_f32())).0),
                |m| d.pdf(wi, m),
                seed,
            );
            seed += 1;
            assert!(p > alpha, "{d:?} at {wi:?}: p = {p:e} < {alpha:e}");
        }
    }
    // and it can fail: GGX's visible normals against the whole distribution's density
    let (visible, full) = (cases[1], cases[2]);
    let wi = directions[1];
    let p = chi2(
        |rng| Some(visible.sample(wi, (rng.next_f32(), rng.next_f32())).0),
        |m| full.pdf(wi, m),
        7,
    );
    assert!(p < 1e-6, "p = {p}");
}

/// The test can fail: sampling a Phong lobe of exponent 20 against the density of exponent 25
/// is rejected.
#[test]
fn chi2_rejects_a_wrong_pdf() {
    let phong = |exponent| {
        Bsdf::Phong(Phong {
            diffuse: Vec3::ZERO,
            specular: Vec3::splat(0.8),
            exponent,
            mirror: Vec3::ZERO,
        })
    };
    let (sampled, claimed) = (phong(20.0), phong(25.0));
    let wo = Vec3::new(0.6, 0.0, 0.8);
    let p = chi2_p_value_against(&sampled, &claimed, wo, true, 7);
    assert!(p < 1e-6, "p = {p}");
}
