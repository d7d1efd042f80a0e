//! Helpers shared by the tests: a seeded generator, random directions and points.
#![allow(dead_code)]

pub mod bsdf;
pub mod chi2;

use snell::sampling::SampleRng;
use snell::shapes::TriangleMesh;
use snell::Vec3;

/// A seeded stream of uniform numbers.
pub struct Rng(SampleRng);

impl Rng {
    pub fn new(seed: u64) -> Self {
        Rng(SampleRng::new(seed, 0, 0, 0))
    }

    /// Uniform in [0, 1).
    pub fn f(&mut self) -> f32 {
        self.0.next_f32()
    }

    /// Uniform in [lo, hi).
    pub fn range(&mut self, lo: f32, hi: f32) -> f32 {
        lo + (hi - lo) * self.f()
    }

    /// A uniform direction on the unit sphere.
    pub fn dir(&mut self) -> Vec3 {
        let z = self.range(-1.0, 1.0);
        let phi = self.range(0.0, std::f32::consts::TAU);
        let s = (1.0 - z * z).max(0.0).sqrt();
        Vec3::new(s * phi.cos(), s * phi.sin(), z)
    }

    /// 10^U(lo, hi).
    pub fn log_uniform(&mut self, lo: f32, hi: f32) -> f32 {
        10f32.powf(self.range(lo, hi))
    }

    /// A uniform point of the cube [-scale, scale]^3.
    pub fn in_cube(&mut self, scale: f32) -> Vec3 {
        Vec3::new(
            self.range(-1.0, 1.0),
            self.range(-1.0, 1.0),
            self.range(-1.0, 1.0),
        ) * scale
    }

    /// A uniform point in the ball of radius `r`.
    pub fn in_ball(&mut self, r: f32) -> Vec3 {
        loop {
            let p = Vec3::new(
                self.range(-1.0, 1.0),
                self.range(-1.0, 1.0),
                self.range(-1.0, 1.0),
            );
            if p.length_squared() <= 1.0 {
                return r * p;
            }
        }
    }
}

/// A single mesh from a list of triangles (unshared vertices).
pub fn soup(tris: &[[Vec3; 3]], material: u32) -> TriangleMesh {
    TriangleMesh::soup(tris.iter().flatten().copied().collect(), material)
}

/// `loaded` rendered with its settings on a pool of `threads` threads.
pub fn render_on_threads(
    loaded: &snell::formats::LoadedScene,
    threads: usize,
) -> snell::film::Image {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap()
        .install(|| snell::render::render(&loaded.scene, &loaded.settings, &|| {}).image)
}

/// The bit patterns of every channel of every pixel, to compare images exactly.
pub fn bits(image: &snell::film::Image) -> Vec<u32> {
    image
        .pixels
        .iter()
        .flat_map(|p| p.to_array().map(f32::to_bits))
        .collect()
}

/// The mean of `image`'s pixels in [x0, x1) x [y0, y1), summed in f64.
pub fn region_mean(image: &snell::film::Image, (x0, x1): (u32, u32), (y0, y1): (u32, u32)) -> Vec3 {
    let mut sum = glam::DVec3::ZERO;
    for y in y0..y1 {
        for x in x0..x1 {
            sum += image.get(x, y).as_dvec3();
        }
    }
    (sum / ((x1 - x0) * (y1 - y0)) as f64).as_vec3()
}

/// How far above Mitsuba's own 64 spp relative MSE Snell's may be. That figure is one render
/// (one seed) of Mitsuba's `llvm_ad_rgb`; Mitsuba 3.9.1's `scalar_rgb`, rendering the same
/// scene with four other seeds, lands 3-6% above it (`smooth_meshes`: 0.0265-0.0272 against
/// 0.0257), so the figure itself is only known to within about that. Snell's images at 64 spp
/// are at most 7% above it (four of the eight scenes are above it at all).
pub const RELMSE_NOISE_MARGIN: f64 = 1.10;

/// The agreement check of issue #17 for one of `../shared/scenes/mitsuba/features/`: Snell
/// renders the scene at 64 spp (two independent halves of 32, seeds 1 and 2) and, against
/// Mitsuba 3.9.1's reference (`refs/<name>.exr`, its halves for its own noise):
/// * no sample is NaN or infinite;
/// * every channel mean is within 1% of the reference's;
/// * no 16x16 tile's channel mean is off by more than 5 standard errors, the standard error
///   estimated per tile from the differences of the two halves (ours and the reference's),
///   pixel by pixel;
/// * the relative MSE is no larger than `mitsuba_64spp_relmse` in `refs/<name>.json` times
///   [`RELMSE_NOISE_MARGIN`].
///
/// Returns the figures, for the closing note: (mean ratio per channel, worst tile in
/// standard errors, relative MSE, Mitsuba's relative MSE).
pub fn check_feature_scene(name: &str) -> (Vec3, f64, f64, f64) {
    check_feature_scene_by(name, false)
}

/// [`check_feature_scene`] for a scene whose light comes partly along heavy-tailed paths that
/// both renderers can only find by BSDF sampling (a caustic: a small bright sun seen in a
/// mirror from a rough metal, `envmap`): two halves of 32 spp mostly miss them, so their
/// differences underestimate the noise of a tile and the tile test fails for Mitsuba's own
/// 64 spp images too (scalar_rgb, seeds 1 and 2: 11.2 standard errors on `envmap`'s worst
/// tile). There each pixel's variance at 64 spp is taken as the larger of ours and the
/// reference's halves' scaled to 64 spp (each half of `spp` / 2 samples: (A - B)^2 spp / 256,
/// `spp` from `refs/<name>.json`), which the reference's thousands of samples estimate well;
/// and a tile's standard error is at least 1e-4 of the image's mean (not 1e-6), above the
/// rounding of the reference in tiles without noise.
pub fn check_feature_scene_heavy_tailed(name: &str) -> (Vec3, f64, f64, f64) {
    check_feature_scene_by(name, true)
}

fn check_feature_scene_by(name: &str, heavy_tailed: bool) -> (Vec3, f64, f64, f64) {
    use snell::film::{compare, read_exr};
    let dir =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/scenes/mitsuba/features");
    let json = std::fs::read_to_string(dir.join(format!("refs/{name}.json"))).unwrap();
    let key = "\"mitsuba_64spp_relmse\":";
    let at = json.find(key).expect("mitsuba_64spp_relmse") + key.len();
    let limit: f64 = json[at..]
        .trim_start()
        .split([',', '\n', '}'])
        .next()
        .unwrap()
        .trim()
        .parse()
        .unwrap();
    let reference_spp: f64 = {
        let key = "\"spp\":";
        let at = json.find(key).expect("spp") + key.len();
        json[at..]
            .trim_start()
            .split([',', '\n', '}'])
            .next()
            .unwrap()
            .trim()
            .parse()
            .unwrap()
    };
    let loaded = snell::formats::load_scene(&dir.join(format!("{name}.xml"))).unwrap();
    let half = |seed: u64| {
        let mut settings = loaded.settings.clone();
        settings.image.spp = 32;
        settings.image.seed = seed;
        snell::render::render(&loaded.scene, &settings, &|| {}).image
    };
    let (a, b) = (half(1), half(2));
    let reference = read_exr(&dir.join(format!("refs/{name}.exr"))).unwrap();
    let ref_a = read_exr(&dir.join(format!("refs/{name}_halfA.exr"))).unwrap();
    let ref_b = read_exr(&dir.join(format!("refs/{name}_halfB.exr"))).unwrap();
    let mut ours = a.clone();
    for (o, (&x, &y)) in ours.pixels.iter_mut().zip(a.pixels.iter().zip(&b.pixels)) {
        assert!(
            x.is_finite() && y.is_finite(),
            "{name}: a NaN or infinite pixel"
        );
        *o = (x + y) * 0.5;
    }
    let c = compare(&ours, &reference, 16);
    let ratio = (c.mean / c.reference_mean).as_vec3();
    // the worst tile, in standard errors
    let mut worst = 0.0f64;
    let tile = 16;
    for ty in 0..ours.height.div_ceil(tile) {
        for tx in 0..ours.width.div_ceil(tile) {
            let (mut d, mut var, mut n) = (glam::DVec3::ZERO, glam::DVec3::ZERO, 0.0);
            for y in ty * tile..((ty + 1) * tile).min(ours.height) {
                for x in tx * tile..((tx + 1) * tile).min(ours.width) {
                    d += (ours.get(x, y) - reference.get(x, y)).as_dvec3();
                    // the mean of two halves has variance (A - B)^2 / 4, per pixel
                    let h = (a.get(x, y) - b.get(x, y)).as_dvec3();
                    let r = (ref_a.get(x, y) - ref_b.get(x, y)).as_dvec3();
                    let ours = if heavy_tailed {
                        (h * h / 4.0).max(r * r * (reference_spp / 256.0))
                    } else {
                        h * h / 4.0
                    };
                    var += ours + r * r / 4.0;
                    n += 1.0;
                }
            }
            let (d, se) = (d / n, (var / (n * n)).powf(0.5));
            // a tile without noise (the sky seen directly, where the map is constant) is
            // still off by the rounding of the reference's sum of 4096 samples in f32: on
            // `envmap`'s sky 1.3e-5 of the image's mean, for Mitsuba's own scalar_rgb too
            let floor = if heavy_tailed { 1e-4 } else { 1e-6 };
            for k in 0..3 {
                let z = d[k].abs() / se[k].max(floor * reference.mean().max_element() as f64);
                worst = worst.max(z);
            }
        }
    }
    eprintln!(
        "{name}: means {ratio} of Mitsuba's, worst tile {worst:.2} SE, relative MSE {:.4} (Mitsuba's own at 64 spp: {limit:.4})",
        c.relative_mse
    );
    for k in 0..3 {
        assert!(
            (ratio[k] - 1.0).abs() <= 0.01,
            "{name}: channel means {ratio} of the reference's"
        );
    }
    assert!(
        worst <= 5.0,
        "{name}: a tile {worst:.2} standard errors off"
    );
    assert!(
        c.relative_mse <= limit * RELMSE_NOISE_MARGIN,
        "{name}: relative MSE {} above Mitsuba's {limit} (x {RELMSE_NOISE_MARGIN})",
        c.relative_mse
    );
    (ratio, worst, c.relative_mse, limit)
}
