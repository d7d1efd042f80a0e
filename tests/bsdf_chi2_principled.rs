//! The principled BSDFs (issue #17): sampling against pdf by chi-square (`tests/common/chi2.rs`)
//! at several parameter sets and incident angles, down to grazing, with ω_o outside and
//! inside; energy; and eval and pdf against Mitsuba 3.9.1's own, numbers from
//! `tests/refs/principled_values.py` (its output `tests/refs/principled_values.txt`).

mod common;
use common::chi2::*;
use snell::geometry::ShadingFrame;
use snell::materials::principled::EtaFrom;
use snell::materials::{Bsdf, Principled};
use snell::Vec3;

/// A direction at cos θ = `cos` from the normal, at azimuth `phi` (radians).
fn at(cos: f32, phi: f32) -> Vec3 {
    let s = (1.0 - cos * cos).sqrt();
    Vec3::new(s * phi.cos(), s * phi.sin(), cos)
}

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

/// The chi-square p-value of `bsdf`'s sampling for ω_o = `wo`, against its pdf averaged over
/// each point's share of its cell (`kt` x `kp` points in θ and φ, more for the sharp lobes):
/// the common test's 4 x 4 points per cell miss the peaks of GGX at α = 0.0025 and of
/// reflections at grazing angles.
fn chi2_smoothed(bsdf: &Bsdf, wo: Vec3, front: bool, seed: u64) -> f64 {
    use std::f64::consts::PI;
    let frame = ShadingFrame::new(Vec3::Z);
    let roughness = match bsdf {
        Bsdf::Principled(b) => b.roughness,
        _ => 1.0,
    };
    let (kt, kp) = match roughness {
        r if r < 0.1 => (8, 8),
        r if r < 0.2 => (5, 5),
        _ => (3, 3),
    };
    // the common test's sub-cells: a quarter of a cell in θ and in φ
    let (dt, dp) = (
        PI / (THETA_BINS * 4) as f64,
        2.0 * PI / (PHI_BINS * 4) as f64,
    );
    chi2(
        |rng| {
            bsdf.sample(
                &frame,
                wo,
                front,
                (rng.next_f32(), rng.next_f32()),
                rng.next_f32(),
            )
            .map(|s| s.wi)
        },
        |wi| {
            let theta = (wi.z.clamp(-1.0, 1.0) as f64).acos();
            let phi = (wi.y as f64).atan2(wi.x as f64);
            let mut sum = 0.0;
            for i in 0..kt {
                for j in 0..kp {
                    let t = theta + ((i as f64 + 0.5) / kt as f64 - 0.5) * dt;
                    let p = phi + ((j as f64 + 0.5) / kp as f64 - 0.5) * dp;
                    let w = Vec3::new(
                        (t.sin() * p.cos()) as f32,
                        (t.sin() * p.sin()) as f32,
                        t.cos() as f32,
                    );
                    sum += bsdf.pdf(&frame, wo, w, front) as f64 * t.sin();
                }
            }
            // a floor of 1e-9 (0.02 samples expected over the sphere): where a transmission's
            // pdf falls to zero continuously, a cell's sliver can take a sample that all its
            // quadrature points miss (none of the samples has pdf 0 itself)
            ((sum / (kt * kp) as f64 / theta.sin()) as f32).max(1e-9)
        },
        seed,
    )
}

/// Every run passes at significance 0.01 over all of them (Sidak).
///
/// The sharp lobes (roughness below 0.1, α = 0.0025) are tested at cos θ = 0.7 instead of
/// grazing: the reflection of an oblique ω_o is compressed in φ by about cos θ_o (to ~2.5e-4
/// rad at 0.05), finer than any affordable quadrature of the bins (at 0.2 a metal's lone spike
/// still fails by quadrature error).
fn all_pass_on(runs: &[(Bsdf, bool)], first_seed: u64) -> (f64, f64) {
    let dirs = directions();
    let alpha = sidak_alpha(runs.len() * dirs.len());
    let (mut seed, mut lo, mut hi) = (first_seed, 1.0f64, 0.0f64);
    for (bsdf, front) in runs {
        let sharp = matches!(bsdf, Bsdf::Principled(b) if b.roughness < 0.1);
        for mut wo in dirs.iter().copied() {
            if sharp && wo.z < 0.1 {
                wo = at(0.7, -1.0);
            }
            let p = chi2_smoothed(bsdf, wo, *front, seed);
            seed += 1;
            lo = lo.min(p);
            hi = hi.max(p);
            assert!(
                p > alpha,
                "{bsdf:?} at {wo:?} (front {front}): p = {p:e} < {alpha:e}"
            );
        }
    }
    (lo, hi)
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
    let frame = ShadingFrame::new(Vec3::Z);
    let mut rng = common::Rng::new(7);
    for (bsdf, front) in principled_cases() {
        let Bsdf::Principled(b) = bsdf else {
            unreachable!()
        };
        for wo in directions() {
            let count = 20_000;
            let mut sum = Vec3::ZERO;
            for _ in 0..count {
                let u = (rng.f(), rng.f());
                let Some(s) = bsdf.sample(&frame, wo, front, u, rng.f()) else {
                    continue;
                };
                let f = bsdf.eval(&frame, wo, s.wi, front);
                let expected = f * s.wi.z.abs() / s.pdf;
                let pdf = bsdf.pdf(&frame, wo, s.wi, front);
                assert!(
                    (s.weight - expected).abs().max_element()
                        <= 1e-4 * expected.max_element().max(1.0),
                    "{b:?}: weight {} against {expected}",
                    s.weight
                );
                assert!((s.pdf - pdf).abs() <= 1e-4 * pdf, "{b:?}");
                // the radiance compression of refraction is not energy
                sum += s.weight / s.radiance_scale;
            }
            let albedo = sum / count as f32;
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
    let text = include_str!("refs/principled_values.txt");
    let frame = ShadingFrame::new(Vec3::Z);
    let mut checked = 0;
    for line in text.lines() {
        let w: Vec<&str> = line.split_whitespace().collect();
        let n: Vec<f32> = w[2..].iter().map(|x| x.parse().unwrap()).collect();
        let bsdf = match w[0] {
            "principled" => Bsdf::Principled(principled_from(w[1])),
            _ => continue,
        };
        let (wo, wi) = (Vec3::new(n[0], n[1], n[2]), Vec3::new(n[3], n[4], n[5]));
        let (f_ref, pdf_ref) = (Vec3::new(n[6], n[7], n[8]), n[9]);
        // Snell's frame has its normal on ω_o's side
        let front = wo.z > 0.0;
        let flip = |v: Vec3| if front { v } else { Vec3::new(v.x, v.y, -v.z) };
        let f = bsdf.eval(&frame, flip(wo), flip(wi), front);
        let pdf = bsdf.pdf(&frame, flip(wo), flip(wi), front);
        let close = |a: f32, b: f32| (a - b).abs() <= 1e-3 * b.abs() + 1e-6;
        assert!(
            (0..3).all(|c| close(f[c], f_ref[c])),
            "{line}: f {f} against Mitsuba's {f_ref}"
        );
        // Mitsuba's pdf is not zero for ω_o inside a surface that does not transmit, where
        // its `sample` gives nothing: Snell's is the density of its samples, zero there
        let Bsdf::Principled(b) = bsdf else {
            unreachable!()
        };
        let pdf_ref = if front || b.transmits() { pdf_ref } else { 0.0 };
        assert!(
            close(pdf, pdf_ref),
            "{line}: pdf {pdf} against Mitsuba's {pdf_ref}"
        );
        checked += 1;
    }
    assert!(checked >= 200);
}
