//! The chi-square test of a BSDF's sampling routine against its density (pbrt-v4
//! `bsdfs_test.cpp`, Mitsuba `chi2.py`; peer-tests.md): 80 (θ) x 160 (φ) bins over the whole
//! sphere, 1e6 samples, expected counts by integrating the pdf over each cell, cells expecting
//! fewer than 5 pooled, significance 0.01 Sidak-corrected over the runs.
#![allow(dead_code)]

use snell::geometry::ShadingFrame;
use snell::materials::Bsdf;
use snell::sampling::SampleRng;
use snell::Vec3;
use std::f64::consts::PI;

pub const THETA_BINS: usize = 80;
pub const PHI_BINS: usize = 160;
pub const SAMPLES: usize = 1_000_000;

pub fn cell(wi: Vec3) -> usize {
    let theta = (wi.z.clamp(-1.0, 1.0) as f64).acos();
    let mut phi = (wi.y as f64).atan2(wi.x as f64);
    if phi < 0.0 {
        phi += 2.0 * PI;
    }
    let t = ((theta / PI * THETA_BINS as f64) as usize).min(THETA_BINS - 1);
    let p = ((phi / (2.0 * PI) * PHI_BINS as f64) as usize).min(PHI_BINS - 1);
    t * PHI_BINS + p
}

/// The regularised upper incomplete gamma function Q(a, x) = P(χ² with 2a dof > 2x), by its
/// series or continued fraction (Numerical Recipes, 6.2).
pub fn gamma_q(a: f64, x: f64) -> f64 {
    let ln_gamma_a = ln_gamma(a);
    if x < a + 1.0 {
        let (mut sum, mut term, mut n) = (1.0 / a, 1.0 / a, a);
        for _ in 0..10_000 {
            n += 1.0;
            term *= x / n;
            sum += term;
            if term.abs() < sum.abs() * 1e-15 {
                break;
            }
        }
        1.0 - sum * (-x + a * x.ln() - ln_gamma_a).exp()
    } else {
        let mut b = x + 1.0 - a;
        let mut c = 1.0 / 1e-300;
        let mut d = 1.0 / b;
        let mut h = d;
        for i in 1..10_000 {
            let an = -(i as f64) * (i as f64 - a);
            b += 2.0;
            d = an * d + b;
            d = if d.abs() < 1e-300 { 1e-300 } else { d };
            c = b + an / c;
            c = if c.abs() < 1e-300 { 1e-300 } else { c };
            d = 1.0 / d;
            let delta = d * c;
            h *= delta;
            if (delta - 1.0).abs() < 1e-15 {
                break;
            }
        }
        (-x + a * x.ln() - ln_gamma_a).exp() * h
    }
}

/// ln Γ(x), Lanczos approximation (Numerical Recipes, 6.1).
pub fn ln_gamma(x: f64) -> f64 {
    let c = [
        76.18009172947146,
        -86.50532032941677,
        24.01409824083091,
        -1.231739572450155,
        0.1208650973866179e-2,
        -0.5395239384953e-5,
    ];
    let mut y = x;
    let tmp = x + 5.5;
    let tmp = tmp - (x + 0.5) * tmp.ln();
    let mut ser = 1.000000000190015;
    for c in c {
        y += 1.0;
        ser += c / y;
    }
    -tmp + (2.5066282746310005 * ser / x).ln()
}

/// The p-value of the chi-square test of `bsdf`'s sampling for the outgoing direction `wo`.
pub fn chi2_p_value(bsdf: &Bsdf, wo: Vec3, seed: u64) -> f64 {
    chi2_p_value_against(bsdf, bsdf, wo, true, seed)
}

/// The same for ω_o on the inside (`front` false) or outside of a transparent surface (the
/// frame's normal is always on ω_o's side, +z).
pub fn chi2_p_value_on(bsdf: &Bsdf, wo: Vec3, front: bool, seed: u64) -> f64 {
    chi2_p_value_against(bsdf, bsdf, wo, front, seed)
}

/// The p-value of the chi-square test of `sampled`'s sampling against `claimed`'s pdf.
pub fn chi2_p_value_against(
    sampled: &Bsdf,
    claimed: &Bsdf,
    wo: Vec3,
    front: bool,
    seed: u64,
) -> f64 {
    chi2(
        |rng| {
            sampled
                .sample(
                    &ShadingFrame::new(Vec3::Z),
                    wo,
                    front,
                    (rng.next_f32(), rng.next_f32()),
                    rng.next_f32(),
                )
                .map(|s| s.wi)
        },
        |wi| claimed.pdf(&ShadingFrame::new(Vec3::Z), wo, wi, front),
        seed,
    )
}

/// The p-value of the hypothesis that directions drawn by `sample` have the density `pdf`.
pub fn chi2(
    mut sample: impl FnMut(&mut SampleRng) -> Option<Vec3>,
    pdf: impl Fn(Vec3) -> f32,
    seed: u64,
) -> f64 {
    let mut observed = vec![0u64; THETA_BINS * PHI_BINS];
    let mut rng = SampleRng::new(seed, 0, 0, 0);
    for _ in 0..SAMPLES {
        if let Some(wi) = sample(&mut rng) {
            observed[cell(wi)] += 1;
        }
    }
    // expected counts: the pdf integrated over each cell (4 x 4 midpoint rule in θ and φ)
    let mut expected = vec![0f64; THETA_BINS * PHI_BINS];
    let sub = 4;
    for t in 0..THETA_BINS {
        for p in 0..PHI_BINS {
            let mut integral = 0.0;
            for i in 0..sub {
                for j in 0..sub {
                    let theta = (t as f64 + (i as f64 + 0.5) / sub as f64) * PI / THETA_BINS as f64;
                    let phi =
                        (p as f64 + (j as f64 + 0.5) / sub as f64) * 2.0 * PI / PHI_BINS as f64;
                    let wi = Vec3::new(
                        (theta.sin() * phi.cos()) as f32,
                        (theta.sin() * phi.sin()) as f32,
                        theta.cos() as f32,
                    );
                    integral += pdf(wi) as f64 * theta.sin();
                }
            }
            let cell_area =
                (PI / THETA_BINS as f64) * (2.0 * PI / PHI_BINS as f64) / (sub * sub) as f64;
            expected[t * PHI_BINS + p] = integral * cell_area * SAMPLES as f64;
        }
    }
    // pool the cells that expect fewer than 5
    let mut order: Vec<usize> = (0..expected.len()).collect();
    order.sort_by(|&a, &b| expected[a].partial_cmp(&expected[b]).unwrap());
    let (mut chi2, mut dof, mut pooled_e, mut pooled_o) = (0.0, 0usize, 0.0, 0.0);
    for i in order {
        if expected[i] == 0.0 {
            assert_eq!(observed[i], 0, "a sample where the pdf is zero");
            continue;
        }
        if expected[i] < 5.0 {
            pooled_e += expected[i];
            pooled_o += observed[i] as f64;
        } else {
            let d = observed[i] as f64 - expected[i];
            chi2 += d * d / expected[i];
            dof += 1;
        }
    }
    if pooled_e > 0.0 {
        let d = pooled_o - pooled_e;
        chi2 += d * d / pooled_e;
        dof += 1;
    }
    gamma_q((dof - 1) as f64 / 2.0, chi2 / 2.0)
}

/// The significance of each of `runs` tests for 0.01 over all of them (Sidak correction:
/// 1 - (1 - 0.01)^(1/runs)).
pub fn sidak_alpha(runs: usize) -> f64 {
    1.0 - (1.0f64 - 0.01).powf(1.0 / runs as f64)
}

/// Every BSDF of `bsdfs` passes the test for every outgoing direction of `directions`, with
/// seeds from `first_seed` on.
pub fn all_pass(bsdfs: &[Bsdf], directions: &[Vec3], first_seed: u64) {
    let runs: Vec<(Bsdf, bool)> = bsdfs.iter().map(|b| (*b, true)).collect();
    all_pass_by(&runs, directions, first_seed, |b, wo, _, seed| {
        chi2_p_value(b, wo, seed)
    });
}

/// Every run of `runs` (a BSDF and the side of ω_o) passes for every direction of
/// `directions` at significance 0.01 over all of them (Sidak), each p-value given by
/// `p_value(bsdf, wo, front, seed)` with seeds from `first_seed` on; returns the range of the
/// p-values.
pub fn all_pass_by(
    runs: &[(Bsdf, bool)],
    directions: &[Vec3],
    first_seed: u64,
    p_value: impl Fn(&Bsdf, Vec3, bool, u64) -> f64,
) -> (f64, f64) {
    let alpha = sidak_alpha(runs.len() * directions.len());
    let (mut seed, mut lo, mut hi) = (first_seed, 1.0f64, 0.0f64);
    for (bsdf, front) in runs {
        for &wo in directions {
            let p = p_value(bsdf, wo, *front, seed);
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

/// The p-value of `bsdf`'s sampling for ω_o = `wo`, against its pdf averaged over each point's
/// share of its cell (`kt` x `kp` points in θ and φ, `refine`, around each of the common test's
/// 4 x 4 points): more for the sharp lobes, whose peaks (GGX at α = 0.0025, reflections at
/// grazing angles) the 4 x 4 points per cell miss.
pub fn chi2_p_value_refined(
    bsdf: &Bsdf,
    wo: Vec3,
    front: bool,
    seed: u64,
    refine: (usize, usize),
) -> f64 {
    let frame = ShadingFrame::new(Vec3::Z);
    let (kt, kp) = refine;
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
