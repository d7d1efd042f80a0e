//! Helpers shared by the tests: a seeded generator, random directions and points.
#![allow(dead_code)]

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
