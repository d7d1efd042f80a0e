//! Mitsuba's `envmap`: an environment map, the radiance arriving from every direction that
//! leaves the scene, read from an equirectangular (latitude-longitude) image, EXR, HDR, PNG or
//! JPEG, through the texture layer ([`TextureCache`], decoded as a `bitmap` texture decodes
//! it: 8-bit images from sRGB to linear).
//!
//! Parameters (Mitsuba 3.9.1 `src/emitters/envmap.cpp`): `filename`; `scale` (default 1), a
//! factor on the image's values; `to_world`, the map's orientation (a rotation).
//!
//! **Mapping** (Mitsuba 3.9.1 `envmap.cpp`, `uv_to_direction` and `direction_to_uv`): in the
//! map's own frame, the image's (u, v) is the direction of polar angle θ = π v from +y (the
//! image's top row is straight up) and azimuth φ = 2π u,
//! d = (sin φ sin θ, cos θ, -cos φ sin θ): u = 0 looks along -z, u = 1/4 along +x. A ray
//! leaving the scene along the world direction ω sees the map at `to_world`^-1 ω.
//!
//! **Lookup** (Mitsuba's `eval_spectrum`): bilinear between texel centres, which lie at
//! u = (i + 1/2) / width (periodic in u: the last column is interpolated with the first) and
//! at v = j / (height - 1) (the first row on the upward pole, the last on the downward one,
//! none beyond them): position (u width - 1/2, v (height - 1)) in texels. Mitsuba needs at
//! least 2 x 3 texels, and so does Snell.
//!
//! **Sampling**: in proportion to luminance times sin θ, in two steps. A cell of the
//! (width) x (height - 1) bilinear patches (cell (i, j) between texel columns i, i + 1 and rows
//! j, j + 1) is chosen by a piecewise-constant density ([`Distribution2D`]), each cell's value
//! the integral of the luminance's interpolant over it (the mean of its four corners) times
//! the solid angle of its band of latitude, cos θ_j - cos θ_(j+1); the point within the cell
//! then follows the interpolant of the corners' luminances ([`warp::bilinear`]), which is the
//! luminance of the lookup itself (luminance is linear). So a small bright sun is sampled as
//! its texels spread it, as Mitsuba's bilinear warp (`Hierarchical2D`) samples it. The density
//! in solid angle is p(u, v) / (2π² sin θ).

use super::EmitterSample;
use crate::params::{Params, SceneError};
use crate::sampling::distribution2d::Distribution2D;
use crate::sampling::sincos::sin_cos_turns;
use crate::sampling::warp;
use crate::textures::bitmap::Texels;
use crate::textures::TextureCache;
use glam::{Mat3, Mat4, Vec2, Vec3};
use rayon::prelude::*;
use std::f32::consts::PI;
use std::sync::Arc;

/// Mitsuba's luminance of linear sRGB (`src/render/srgb.h`... `luminance`: the Y row of the
/// sRGB to XYZ matrix).
const LUMINANCE: Vec3 = Vec3::new(0.212_671, 0.715_160, 0.072_169);

/// 1 / (2π²): from a density in (u, v) to one in solid angle, times 1 / sin θ.
const UV_TO_SOLID_ANGLE: f32 = 1.0 / (2.0 * PI * PI);

/// An environment map.
#[derive(Clone, Debug, PartialEq)]
pub struct EnvironmentMap {
    /// Shared: the emitter is small to copy whatever the size of its image and table.
    map: Arc<Map>,
}

#[derive(Debug, PartialEq)]
struct Map {
    texels: Arc<Texels>,
    scale: f32,
    to_world: Mat3,
    to_local: Mat3,
    /// Over the cells between texel centres: `width` x (`height` - 1).
    distribution: Distribution2D,
}

impl EnvironmentMap {
    /// The map of the image `texels` (at least 2 x 3 texels, 1 or 3 channels), its values
    /// times `scale`, oriented by the linear part of `to_world`; builds its sampling table.
    pub fn new(texels: Arc<Texels>, scale: f32, to_world: Mat4) -> Self {
        let (w, h) = (texels.width as usize, texels.height as usize);
        assert!(w >= 2 && h >= 3, "an environment map of {w} x {h} texels");
        let to_world = Mat3::from_mat4(to_world);
        let distribution = Distribution2D::new(w, h - 1, cell_values(&texels));
        EnvironmentMap {
            map: Arc::new(Map {
                texels,
                scale,
                to_local: to_world.inverse(),
                to_world,
                distribution,
            }),
        }
    }

    /// `filename` (required), `scale` (default 1), `to_world` (default none).
    pub fn from_params(p: &mut Params, cache: &mut TextureCache) -> Result<Self, SceneError> {
        let (name, loc) = match p.string(&["filename"])? {
            Some(f) => f,
            None => return Err(p.error_at_kind("an envmap needs the parameter `filename`")),
        };
        let scale = p.non_negative_or(&["scale"], 1.0)?;
        let to_world = p.to_world()?;
        let path = p.sources.resolve(&loc, &name)?;
        let texels = cache.load(&path, false).map_err(|e| p.error(&loc, e))?;
        if texels.width < 2 || texels.height < 3 {
            return Err(p.error(
                &loc,
                format!(
                    "{}: an environment map {} texels wide and {} high (it needs at least 2 wide and 3 high, as in Mitsuba)",
                    path.display(),
                    texels.width,
                    texels.height
                ),
            ));
        }
        Ok(EnvironmentMap::new(texels, scale, to_world))
    }

    /// The texel (i, j) as RGB, `i` taken around the map.
    #[inline]
    fn texel(t: &Texels, i: usize, j: usize) -> Vec3 {
        let i = if i >= t.width as usize { 0 } else { i };
        let k = (j * t.width as usize + i) * t.channels as usize;
        if t.channels == 1 {
            Vec3::splat(t.values[k])
        } else {
            Vec3::new(t.values[k], t.values[k + 1], t.values[k + 2])
        }
    }

    /// The bilinear lookup at `st` in texels (x in [0, width), y in [0, height - 1]), times the
    /// scale.
    #[inline]
    fn lookup(&self, st: Vec2) -> Vec3 {
        let t = &*self.map.texels;
        let (w, h) = (t.width as usize, t.height as usize);
        let i = (st.x.max(0.0) as usize).min(w - 1);
        let j = (st.y.max(0.0) as usize).min(h - 2);
        let (fx, fy) = (st.x - i as f32, st.y - j as f32);
        let top = Self::texel(t, i, j).lerp(Self::texel(t, i + 1, j), fx);
        let bottom = Self::texel(t, i, j + 1).lerp(Self::texel(t, i + 1, j + 1), fx);
        top.lerp(bottom, fy) * self.map.scale
    }

    /// The map's (u, v) of the unit direction `d` of its own frame (Mitsuba's
    /// `direction_to_uv`).
    #[inline]
    fn direction_to_uv(d: Vec3) -> Vec2 {
        Vec2::new(
            d.x.atan2(-d.z) * (0.5 / PI),
            d.y.clamp(-1.0, 1.0).acos() * (1.0 / PI),
        )
    }

    /// The position in texels of (u, v) for the lookup: half a texel back in u, taken into
    /// [0, 1) (as Mitsuba's `uv -= floor(uv)`); v in [0, 1] as it is (straight down is the
    /// last row, as Mitsuba gives it).
    #[inline]
    fn texel_position(&self, uv: Vec2) -> Vec2 {
        let t = &*self.map.texels;
        let u = uv.x - 0.5 / t.width as f32;
        Vec2::new(
            (u - u.floor()) * t.width as f32,
            uv.y * (t.height - 1) as f32,
        )
    }

    /// The direction in the map's frame of the unit world direction `w`.
    #[inline]
    fn to_local(&self, w: Vec3) -> Vec3 {
        (self.map.to_local * w).normalize()
    }

    /// The radiance arriving along -`dir`, from the map, for a ray that leaves the scene
    /// along `dir` (any length).
    #[inline]
    pub fn eval(&self, dir: Vec3) -> Vec3 {
        let d = self.to_local(dir.normalize());
        if !d.is_finite() {
            return Vec3::ZERO;
        }
        self.lookup(self.texel_position(Self::direction_to_uv(d)))
    }

    /// The solid-angle density with which [`EnvironmentMap::sample`] (with `choice` 1) picks
    /// the world direction `dir`.
    #[inline]
    pub fn pdf(&self, dir: Vec3) -> f32 {
        let d = self.to_local(dir.normalize());
        let sin_theta = (d.x * d.x + d.z * d.z).sqrt();
        if sin_theta.is_nan() || sin_theta <= 0.0 {
            return 0.0;
        }
        let st = self.texel_position(Self::direction_to_uv(d));
        let t = &*self.map.texels;
        let (w, h) = (t.width as usize, t.height as usize);
        let column = (st.x as usize).min(w - 1);
        let row = (st.y as usize).min(h - 2);
        let cell = self.map.distribution.cell_pdf(column, row);
        if cell == 0.0 {
            return 0.0;
        }
        let corners = self.corner_luminances(column, row);
        let within = (st.x - column as f32, st.y - row as f32);
        cell * warp::bilinear_pdf(within, corners) * UV_TO_SOLID_ANGLE / sin_theta
    }

    /// The luminances (at least 0) of the corners of cell (i, j): texels (i, j), (i + 1, j),
    /// (i, j + 1), (i + 1, j + 1).
    #[inline]
    fn corner_luminances(&self, i: usize, j: usize) -> [f32; 4] {
        let t = &*self.map.texels;
        let l = |i, j| Self::texel(t, i, j).dot(LUMINANCE).max(0.0);
        [l(i, j), l(i + 1, j), l(i, j + 1), l(i + 1, j + 1)]
    }

    /// A direction drawn in proportion to luminance times sin θ, with `u`; the shadow ray
    /// towards it is unbounded. `None` where the map is black.
    ///
    /// Always inlined into `Emitter::sample`: called there, it returned its sample through
    /// memory, where LLVM then put the results of all kinds of emitters, which the path
    /// tracer read back (see `Emitter::sample`).
    #[inline(always)]
    pub fn sample(&self, choice: f32, u: (f32, f32)) -> Option<EmitterSample> {
        let (p, (column, row), cell_pdf) = self.map.distribution.sample(u)?;
        let t = &*self.map.texels;
        let (w, h) = (t.width as f32, (t.height - 1) as f32);
        // the uniform position within the cell, warped to the luminance's interpolant
        let corners = self.corner_luminances(column, row);
        let uniform = (p.x * w - column as f32, p.y * h - row as f32);
        let within = warp::bilinear(uniform, corners);
        let pdf_uv = cell_pdf * warp::bilinear_pdf(within, corners);
        // the point in texels is the lookup's position; (u, v) is half a texel on in u
        let st = Vec2::new(column as f32 + within.0, row as f32 + within.1);
        let p = st / Vec2::new(w, h);
        let mut u_map = p.x + 0.5 / w;
        if u_map >= 1.0 {
            u_map -= 1.0;
        }
        let (sin_theta, cos_theta) = sin_cos_turns(p.y * 0.5);
        if sin_theta.is_nan() || sin_theta <= 0.0 {
            return None;
        }
        let (sin_phi, cos_phi) = sin_cos_turns(u_map);
        let local = Vec3::new(sin_phi * sin_theta, cos_theta, -cos_phi * sin_theta);
        let wi = (self.map.to_world * local).normalize();
        let pdf = pdf_uv * UV_TO_SOLID_ANGLE / sin_theta;
        Some(EmitterSample {
            wi,
            target: None,
            radiance: self.lookup(st),
            pdf: choice * pdf,
            choice,
        })
    }
}

/// The value of each sampling cell, row by row: the mean luminance of its four texels (at
/// least 0) times cos θ_j - cos θ_(j+1), the solid angle of its band over 2π.
fn cell_values(t: &Texels) -> Vec<f32> {
    let (w, h) = (t.width as usize, t.height as usize);
    let luminance = |i: usize, j: usize| EnvironmentMap::texel(t, i, j).dot(LUMINANCE).max(0.0);
    let band = |j: usize| (j as f64 * std::f64::consts::PI / (h - 1) as f64).cos();
    let mut values = vec![0.0f32; w * (h - 1)];
    // row by row in parallel (a 4096 x 2048 map: 8 million cells)
    values
        .par_chunks_exact_mut(w)
        .enumerate()
        .for_each(|(j, row)| {
            let solid_angle = (band(j) - band(j + 1)) as f32;
            let corners = |i: usize| luminance(i, j) + luminance(i, j + 1);
            let mut left = corners(0);
            for (i, v) in row.iter_mut().enumerate() {
                let right = corners(i + 1);
                *v = 0.25 * (left + right) * solid_angle;
                left = right;
            }
        });
    values
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sampling::SampleRng;

    /// A small map of varied values: some black texels, one bright.
    fn varied(width: u32, height: u32) -> Arc<Texels> {
        let mut values = Vec::new();
        for j in 0..height {
            for i in 0..width {
                let k = (i * 7 + j * 13) % 5;
                let bright = if (i, j) == (3, 2) { 50.0 } else { 1.0 };
                values.extend([k as f32 * 0.3 * bright, (4 - k) as f32 * 0.1, 0.2 * bright]);
            }
        }
        Arc::new(Texels {
            width,
            height,
            channels: 3,
            values,
        })
    }

    /// Texel centres give the texels themselves: the top row straight up, column i at
    /// φ = 2π (i + 1/2) / width.
    #[test]
    fn texel_centres_are_where_mitsuba_puts_them() {
        let t = varied(8, 5);
        let map = EnvironmentMap::new(t.clone(), 2.0, Mat4::IDENTITY);
        for j in 0..5usize {
            for i in 0..8usize {
                let theta = PI * j as f32 / 4.0;
                let phi = 2.0 * PI * (i as f32 + 0.5) / 8.0;
                let d = Vec3::new(
                    phi.sin() * theta.sin(),
                    theta.cos(),
                    -phi.cos() * theta.sin(),
                );
                let expected = EnvironmentMap::texel(&t, i, j) * 2.0;
                if j == 0 || j == 4 {
                    // at the poles every column meets: only the row matters for a uniform row
                    continue;
                }
                let got = map.eval(d);
                assert!(
                    (got - expected).abs().max_element() < 1e-4,
                    "({i}, {j}): {got} vs {expected}"
                );
            }
        }
    }

    /// The density a sample reports is the density of its direction, and the radiance the
    /// map's there.
    #[test]
    fn sample_agrees_with_pdf_and_eval() {
        let rotation = Mat4::from_rotation_y(0.7) * Mat4::from_rotation_x(-0.4);
        let map = EnvironmentMap::new(varied(16, 9), 1.5, rotation);
        let mut rng = SampleRng::new(3, 0, 0, 0);
        for _ in 0..2000 {
            let Some(s) = map.sample(0.5, (rng.next_f32(), rng.next_f32())) else {
                continue;
            };
            let pdf = map.pdf(s.wi) * 0.5;
            assert!((s.pdf - pdf).abs() <= 2e-3 * pdf, "{} vs {pdf}", s.pdf);
            let l = map.eval(s.wi);
            assert!(
                (s.radiance - l).abs().max_element() <= 1e-3 * (1.0 + l.max_element()),
                "{} vs {l}",
                s.radiance
            );
        }
    }

    /// The solid-angle density integrates to 1 over the sphere (midpoint rule).
    #[test]
    fn density_integrates_to_one() {
        let map = EnvironmentMap::new(varied(16, 9), 1.0, Mat4::from_rotation_z(0.3));
        let (nt, np) = (400, 800);
        let mut sum = 0.0f64;
        for a in 0..nt {
            let theta = (a as f64 + 0.5) / nt as f64 * std::f64::consts::PI;
            for b in 0..np {
                let phi = (b as f64 + 0.5) / np as f64 * 2.0 * std::f64::consts::PI;
                let d = Vec3::new(
                    (theta.sin() * phi.cos()) as f32,
                    (theta.sin() * phi.sin()) as f32,
                    theta.cos() as f32,
                );
                sum += map.pdf(d) as f64 * theta.sin();
            }
        }
        let integral =
            sum * std::f64::consts::PI / nt as f64 * 2.0 * std::f64::consts::PI / np as f64;
        assert!((integral - 1.0).abs() < 0.01, "{integral}");
    }

    /// A black map samples nothing.
    #[test]
    fn black_map_has_no_samples() {
        let t = Arc::new(Texels {
            width: 4,
            height: 3,
            channels: 1,
            values: vec![0.0; 12],
        });
        let map = EnvironmentMap::new(t, 1.0, Mat4::IDENTITY);
        assert!(map.sample(1.0, (0.3, 0.6)).is_none());
        assert_eq!(map.pdf(Vec3::X), 0.0);
    }
}
