//! The principled BSDFs (issue #17): sampling against pdf by chi-square (`tests/common/chi2.rs`)
//! at several parameter sets and incident angles, down to grazing, with ω_o outside and
//! inside; energy; and eval and pdf against Mitsuba 3.9.1's own, numbers from
//! `tests/refs/principled_values.py` (its output `tests/refs/principled_values.txt`).

mod common;
use common::bsdf::{at, check_mitsuba_values, sample_albedo};
use common::chi2::*;
use snell::materials::principled::EtaFrom;
use snell::materials::{Bsdf, Principled};
use snell::Vec3;

/// The incident angles of every chi-square run: near normal, oblique, grazing (cos θ = 0.05).
fn directions() -> Vec<Vec3> {
    vec![at(0.95, 0.3), at(0.5, 2.0), at(0.05, -1.0)]
}

fn principled(f: impl FnOnce(&mut Principled)) -> Principled {
    let mut b = Principled::new();
    f(&mut b);
    let from = b.eta_from;
    b.with_eta(from)
}

/// A Principled from the script's `name=value;...` (Mitsuba's names).
fn principled_from(params: &str) -> Principled {
    let mut b = Principled::new();
    let mut eta = EtaFrom::Specular(0.5);
    for kv in params.split(';').filter(|s| *s != "-") {
        let (k, v) = kv.split_once('=').unwrap();
        let x: Vec<f32> = v.split(',').map(|x| x.parse().unwrap()).collect();
        match k {
            "base_color" => b.base_color = Vec3::new(x[0], x[1], x[2]),
            "roughness" => b.roughness = x[0],
            "anisotropic" => b.anisotropic = x[0],
            "metallic" => b.metallic = x[0],
            "spec_trans" => b.spec_trans = x[0],
            "spec_tint" => b.spec_tint = x[0],
            "sheen" => b.sheen = x[0],
            "sheen_tint" => b.sheen_tint = x[0],
            "flatness" => b.flatness = x[0],
            "clearcoat" => b.clearcoat = x[0],
            "clearcoat_gloss" => b.clearcoat_gloss = x[0],
            "eta" => eta = EtaFrom::Eta(x[0]),
            "specular" => eta = EtaFrom::Specular(x[0]),
            _ => panic!("unknown parameter {k}"),
        }
    }
    b.with_eta(eta)
}

/// The chi-square runs of `principled` (ω_o outside, and inside where it transmits).
fn principled_cases() -> Vec<(Bsdf, bool)> {
    let mut cases = Vec::new();
    for roughness in [0.05, 0.3, 1.0] {
        for metallic in [0.0, 1.0] {
            cases.push(principled(|b| {
                b.roughness = roughness;
                b.metallic = metallic;
                b.base_color = Vec3::new(0.8, 0.5, 0.3);
            }));
        }
    }
    cases.push(principled(|b| {
        b.roughness = 0.3;
        b.clearcoat = 1.0;
        b.clearcoat_gloss = 0.5;
        b.sheen = 0.5;
        b.spec_tint = 0.5;
        b.flatness = 0.5;
    }));
    cases.push(principled(|b| {
        b.roughness = 0.4;
        b.anisotropic = 0.5;
        b.metallic = 0.5;
    }));
    let transmitting = [
        principled(|b| {
            b.roughness = 0.3;
            b.spec_trans = 0.9;
            b.eta_from = EtaFrom::Eta(1.45);
        }),
        // rougher than the reflecting runs' 0.05: a refracted spike of α = 0.0025 is
        // narrower still (by (η - 1) / η), beyond the quadrature of the bins
        principled(|b| {
            b.roughness = 0.15;
            b.spec_trans = 0.9;
            b.clearcoat = 0.5;
            b.eta_from = EtaFrom::Eta(1.5);
        }),
        principled(|b| {
            b.roughness = 0.6;
            b.spec_trans = 0.9;
            b.anisotropic = 0.5;
            b.sheen = 0.3;
        }),
    ];
    let mut runs: Vec<(Bsdf, bool)> = cases
        .into_iter()
        .map(|b| (Bsdf::Principled(b), true))
        .collect();
    for b in transmitting {
        runs.push((Bsdf::Principled(b), true));
        runs.push((Bsdf::Principled(b), false));
    }
    runs
}

/// The chi-square p-value of `bsdf`'s sampling for ω_o = `wo`, against its pdf refined in
/// each cell ([`chi2_p_value_refined`]), more for the sharp lobes: the common test's 4 x 4
/// points per cell miss the peaks of GGX at α = 0.0025 and of reflections at grazing angles.
fn chi2_smoothed(bsdf: &Bsdf, wo: Vec3, front: bool, seed: u64) -> f64 {
    let roughness = match bsdf {
        Bsdf::Principled(b) => b.roughness,
        _ => 1.0,
    };
    let refine = match roughness {
        r if r < 0.1 => (8, 8),
        r if r < 0.2 => (5, 5),
        _ => (3, 3),
    };
    chi2_p_value_refined(bsdf, wo, front, seed, refine)
}

/// Every run passes at significance 0.01 over all of them (Sidak).
///
/// The sharp lobes (roughness below 0.1, α = 0.0025) are tested at cos θ = 0.7 instead of
/// grazing: the reflection of an oblique ω_o is compressed in φ by about cos θ_o (to ~2.5e-4
/// rad at 0.05), finer than any affordable quadrature of the bins (at 0.2 a metal's lone spike
/// still fails by quadrature error).
fn all_pass_on(runs: &[(Bsdf, bool)], first_seed: u64) -> (f64, f64) {
    all_pass_by(runs, &directions(), first_seed, |bsdf, wo, front, seed| {
        let sharp = matches!(bsdf, Bsdf::Principled(b) if b.roughness < 0.1);
        let wo = if sharp && wo.z < 0.1 {
            at(0.7, -1.0)
        } else {
            wo
        };
        chi2_smoothed(bsdf, wo, front, seed)
    })
}

#[test]
fn principled_reflection_sampling_matches_its_pdf() {
    let runs: Vec<_> = principled_cases()
        .into_iter()
        .filter(|(b, _)| !transmits(b))
        .collect();
    let (lo, hi) = all_pass_on(&runs, 100);
    eprintln!("principled, reflecting: p-values in [{lo:.3e}, {hi:.3}]");
}

#[test]
fn principled_transmission_sampling_matches_its_pdf() {
    let runs: Vec<_> = principled_cases()
        .into_iter()
        .filter(|(b, _)| transmits(b))
        .collect();
    let (lo, hi) = all_pass_on(&runs, 200);
    eprintln!("principled, transmitting: p-values in [{lo:.3e}, {hi:.3}]");
}

fn transmits(b: &Bsdf) -> bool {
    matches!(b, Bsdf::Principled(b) if b.transmits())
}

/// For each run, the mean of f |cos| / pdf over samples (the albedo) stays below 1 where the
/// model conserves energy (no retro-reflection at high roughness), and each sample's weight
/// is f |cos| / pdf.
#[test]
fn principled_weights_and_energy() {
    let mut rng = common::Rng::new(7);
    for (bsdf, front) in principled_cases() {
        let Bsdf::Principled(b) = bsdf else {
            unreachable!()
        };
        for wo in directions() {
            let albedo = sample_albedo(&bsdf, wo, front, &mut rng, 20_000);
            // Burley's retro-reflection and the sheen add energy at grazing angles
            let conserving = b.roughness <= 0.3 && b.sheen == 0.0 && wo.z > 0.1;
            if conserving {
                assert!(
                    albedo.max_element() < 1.01,
                    "{b:?} at {wo}: albedo {albedo}"
                );
            }
        }
    }
}

/// Snell's eval and pdf equal Mitsuba 3.9.1's (`tests/refs/principled_values.py`) within
/// 1e-3 relative.
#[test]
fn principled_values_are_mitsubas() {
    let checked = check_mitsuba_values(
        include_str!("refs/principled_values.txt"),
        "principled",
        |params| Bsdf::Principled(principled_from(params)),
        // Mitsuba's pdf is not zero for ω_o inside a surface that does not transmit, where
        // its `sample` gives nothing: Snell's is the density of its samples, zero there
        |bsdf, front, pdf| match bsdf {
            Bsdf::Principled(b) if !front && !b.transmits() => 0.0,
            _ => pdf,
        },
    );
    assert!(checked >= 200);
}
