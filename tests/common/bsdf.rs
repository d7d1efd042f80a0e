//! Checks of a BSDF's values and samples shared by the BSDF tests: Mitsuba's values from a
//! reference file, sample weights and albedo.
#![allow(dead_code)]

use super::Rng;
use snell::geometry::ShadingFrame;
use snell::materials::Bsdf;
use snell::Vec3;

/// A direction at cos θ = `cos` from the normal, at azimuth `phi` (radians).
pub fn at(cos: f32, phi: f32) -> Vec3 {
    let s = (1.0 - cos * cos).sqrt();
    Vec3::new(s * phi.cos(), s * phi.sin(), cos)
}

/// Checks eval and pdf against the lines of `text` (`tests/refs/principled_values.py`'s
/// format: kind, parameters, ω_o, ω_i, f, pdf; ω_o below z = 0 is the inside) of the kind
/// `kind`, within 1e-3 relative, for the BSDF `make` builds from the parameters; `pdf_ref`
/// may adjust Mitsuba's pdf (bsdf, front, Mitsuba's). Returns the number of lines checked.
pub fn check_mitsuba_values(
    text: &str,
    kind: &str,
    make: impl Fn(&str) -> Bsdf,
    pdf_ref: impl Fn(&Bsdf, bool, f32) -> f32,
) -> usize {
    let frame = ShadingFrame::new(Vec3::Z);
    let mut checked = 0;
    for line in text.lines() {
        let w: Vec<&str> = line.split_whitespace().collect();
        if w[0] != kind {
            continue;
        }
        let n: Vec<f32> = w[2..].iter().map(|x| x.parse().unwrap()).collect();
        let bsdf = make(w[1]);
        let (wo, wi) = (Vec3::new(n[0], n[1], n[2]), Vec3::new(n[3], n[4], n[5]));
        let (f_ref, pdf_mitsuba) = (Vec3::new(n[6], n[7], n[8]), n[9]);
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
        let pdf_ref = pdf_ref(&bsdf, front, pdf_mitsuba);
        assert!(
            close(pdf, pdf_ref),
            "{line}: pdf {pdf} against Mitsuba's {pdf_ref}"
        );
        checked += 1;
    }
    checked
}

/// The mean of the sample weights over `count` samples for ω_o = `wo` (the albedo; the
/// radiance compression of refraction divided out), checking that each sample's weight is
/// f |cos| / pdf and its pdf the BSDF's.
pub fn sample_albedo(bsdf: &Bsdf, wo: Vec3, front: bool, rng: &mut Rng, count: usize) -> Vec3 {
    let frame = ShadingFrame::new(Vec3::Z);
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
            (s.weight - expected).abs().max_element() <= 1e-4 * expected.max_element().max(1.0),
            "{bsdf:?}: weight {} against {expected}",
            s.weight
        );
        assert!((s.pdf - pdf).abs() <= 1e-4 * pdf, "{bsdf:?}");
        sum += s.weight / s.radiance_scale;
    }
    sum / count as f32
}
