//! Integrators: the colour a ray brings back (the lecture's COMPUTECOLOR).

pub mod whitted;

pub use whitted::WhittedIntegrator;

/// How many rays of each kind a render traced.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct RayCounts {
    pub camera: u64,
    /// Reflected and refracted rays.
    pub secondary: u64,
    pub shadow: u64,
}

impl RayCounts {
    pub fn total(&self) -> u64 {
        self.camera + self.secondary + self.shadow
    }

    pub fn add(&mut self, o: &RayCounts) {
        self.camera += o.camera;
        self.secondary += o.secondary;
        self.shadow += o.shadow;
    }
}

/// The integrator a scene asks for.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Integrator {
    Whitted(WhittedIntegrator),
}

impl Default for Integrator {
    fn default() -> Self {
        Integrator::Whitted(WhittedIntegrator::default())
    }
}
