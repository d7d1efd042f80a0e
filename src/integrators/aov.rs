//! Arbitrary output variables: Mitsuba's `aov` integrator (Mitsuba 3.9.1
//! src/integrators/aov.cpp), which writes quantities of the surface each camera sample sees
//! first, and the images of its nested integrators, as named channels of one EXR.
//!
//! The `aovs` string lists `name:type` pairs separated by commas or spaces (Mitsuba tokenises
//! it on both), e.g. `"dd.y:depth, nn:sh_normal"`. Each type gives channels named
//! `name.SUFFIX`:
//!
//! | type | channels | value |
//! | --- | --- | --- |
//! | `albedo` | `.R .G .B` | the diffuse reflectance of the material there (textures evaluated; see [`diffuse_albedo`]) |
//! | `depth` | `.T` | the distance along the camera ray from where it crosses the near clip plane (Mitsuba's `si.t`: its cameras start their rays there, with unit directions): the distance from the pinhole less `near_clip / cos θ`, not the z-depth |
//! | `position` | `.X .Y .Z` | the world-space point |
//! | `uv` | `.U .V` | the texture coordinates |
//! | `geo_normal` | `.X .Y .Z` | the geometric normal, not turned towards the camera |
//! | `sh_normal` | `.X .Y .Z` | the shading normal (interpolated vertex normals), not turned |
//! | `prim_index` | `.I` | the triangle's index in its mesh (0 for other shapes) |
//! | `shape_index` | `.I` | Snell's index of the shape (see [`AovKind::ShapeIndex`]) |
//!
//! A sample that sees nothing gives 0 in every AOV channel (Mitsuba zeroes the interaction of
//! a miss). The samples go through the film like radiance: the same sample positions, spp and
//! reconstruction filter, so each pixel holds the filtered mean of its samples' values (and an
//! index AOV is fractional where a pixel sees several primitives, as Mitsuba warns).
//!
//! Each nested `<integrator name="NAME">` (Mitsuba names an unnamed one `_arg_N`) is rendered
//! as it would be alone, and gives channels `NAME.R .G .B .A`, before the AOVs, in the order
//! they are written; `.A` is 1 where the camera sample sees a surface, or an environment the
//! integrator shows (Mitsuba's path tracer's `valid_ray`). The file begins with `R .G .B`: the
//! first nested integrator's image, black when there is none, as Mitsuba's film writes them.

use super::Integrator;
use crate::geometry::Ray;
use crate::materials::Bsdf;
use crate::params::{Loc, Params, SceneError};
use crate::scene::Scene;
use crate::shapes::{PrimitiveId, SurfaceHit};

/// The types of AOV.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum AovKind {
    Albedo,
    Depth,
    Position,
    Uv,
    GeoNormal,
    ShNormal,
    PrimIndex,
    /// The shape's number in Snell's order: the analytic shapes (spheres, disks, cylinders,
    /// planes) in the scene's order, then the meshes in theirs, then the instances. Mitsuba
    /// writes the bits of its shape pointer (scalar variants) or registry id (JIT variants)
    /// instead, a number that only tells shapes apart within one run.
    ShapeIndex,
}

impl AovKind {
    /// The type names of the `aovs` string, as Mitsuba spells them.
    pub const NAMES: &'static [&'static str] = &[
        "albedo",
        "depth",
        "position",
        "uv",
        "geo_normal",
        "sh_normal",
        "prim_index",
        "shape_index",
    ];

    pub fn by_name(name: &str) -> Option<Self> {
        Some(match name {
            "albedo" => AovKind::Albedo,
            "depth" => AovKind::Depth,
            "position" => AovKind::Position,
            "uv" => AovKind::Uv,
            "geo_normal" => AovKind::GeoNormal,
            "sh_normal" => AovKind::ShNormal,
            "prim_index" => AovKind::PrimIndex,
            "shape_index" => AovKind::ShapeIndex,
            _ => return None,
        })
    }

    /// The suffixes of its channels, as Mitsuba 3.9.1 names them (aov.cpp's constructor).
    pub fn channel_suffixes(self) -> &'static [&'static str] {
        match self {
            AovKind::Albedo => &["R", "G", "B"],
            AovKind::Depth => &["T"],
            AovKind::Position | AovKind::GeoNormal | AovKind::ShNormal => &["X", "Y", "Z"],
            AovKind::Uv => &["U", "V"],
            AovKind::PrimIndex | AovKind::ShapeIndex => &["I"],
        }
    }
}

/// One AOV the integrator writes: its name and type.
#[derive(Clone, Debug, PartialEq)]
pub struct AovOutput {
    pub name: String,
    pub kind: AovKind,
}

/// A nested integrator and the name of its channels.
#[derive(Clone, Debug, PartialEq)]
pub struct NestedIntegrator {
    pub name: String,
    pub integrator: Integrator,
}

/// One channel that the first-hit pass computes for each camera sample.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum FirstHitChannel {
    /// Component `component` of an AOV.
    Aov { kind: AovKind, component: u8 },
    /// A nested integrator's alpha: 1 on a hit; on a miss, 1 if it shows an environment.
    Alpha { sees_environment: bool },
}

/// Mitsuba's `aov` integrator: the AOVs in the order the `aovs` string lists them, and the
/// nested integrators in the order they are written.
#[derive(Clone, Debug, PartialEq)]
pub struct AovIntegrator {
    pub aovs: Vec<AovOutput>,
    pub nested: Vec<NestedIntegrator>,
}

impl AovIntegrator {
    /// The integrator of `p`'s `aovs` string (required, as in Mitsuba) and the `nested`
    /// integrators (read by the scene format). A token that is not `name:type`, an unknown
    /// type, or a channel name given twice is an error at the token.
    pub fn from_params(p: &mut Params, nested: Vec<NestedIntegrator>) -> Result<Self, SceneError> {
        let Some((text, loc)) = p.string(&["aovs"])? else {
            return Err(p.error_at_kind(format!(
                "the aov integrator needs an `aovs` string of name:type pairs (types: {})",
                AovKind::NAMES.join(", ")
            )));
        };
        let mut aovs = Vec::new();
        let mut written: Vec<String> = AovIntegrator {
            aovs: Vec::new(),
            nested: nested.clone(),
        }
        .channel_names();
        for (start, token) in tokens(&text) {
            let at = token_loc(&loc, &text, start, token.len());
            let mut parts = token.split(':');
            let (name, kind) = match (parts.next(), parts.next(), parts.next()) {
                (Some(n), Some(k), None) if !n.is_empty() && !k.is_empty() => (n, k),
                _ => {
                    return Err(p.error(
                        &at,
                        format!("invalid AOV `{token}`: expected a name:type pair"),
                    ))
                }
            };
            let Some(kind) = AovKind::by_name(kind) else {
                return Err(p.error(
                    &at,
                    format!(
                        "unknown AOV type `{kind}` (expected one of: {})",
                        AovKind::NAMES.join(", ")
                    ),
                ));
            };
            // an EXR file holds one channel of a name
            for suffix in kind.channel_suffixes() {
                let channel = format!("{name}.{suffix}");
                if written.contains(&channel) {
                    return Err(p.error(&at, format!("the channel `{channel}` is written twice")));
                }
                written.push(channel);
            }
            aovs.push(AovOutput {
                name: name.to_owned(),
                kind,
            });
        }
        if aovs.is_empty() && nested.is_empty() {
            return Err(p.error(&loc, "the aovs string names no AOV"));
        }
        Ok(AovIntegrator { aovs, nested })
    }

    /// The channels of the output, in Mitsuba's order: `R G B` (the first nested integrator's
    /// image, black without one), each nested integrator's `.R .G .B .A`, then the AOVs'.
    pub fn channel_names(&self) -> Vec<String> {
        let mut names: Vec<String> = ["R", "G", "B"].map(String::from).into();
        for n in &self.nested {
            for c in ["R", "G", "B", "A"] {
                names.push(format!("{}.{c}", n.name));
            }
        }
        for a in &self.aovs {
            for c in a.kind.channel_suffixes() {
                names.push(format!("{}.{c}", a.name));
            }
        }
        names
    }

    /// How many channels the first-hit pass computes: one alpha per nested integrator, and
    /// every AOV component.
    pub fn first_hit_channel_count(&self) -> usize {
        self.nested.len()
            + self
                .aovs
                .iter()
                .map(|a| a.kind.channel_suffixes().len())
                .sum::<usize>()
    }

    /// The channels of the first-hit pass, in output order: the nested integrators' alphas,
    /// then every component of the AOVs (all the channels but the nested integrators' colours).
    pub fn first_hit_channels(&self, scene: &Scene) -> Vec<FirstHitChannel> {
        let environment =
            scene.background != glam::Vec3::ZERO || !scene.environment_maps.is_empty();
        let mut channels: Vec<FirstHitChannel> = self
            .nested
            .iter()
            .map(|n| FirstHitChannel::Alpha {
                sees_environment: environment && !n.integrator.hides_emitters(),
            })
            .collect();
        for a in &self.aovs {
            for component in 0..a.kind.channel_suffixes().len() {
                channels.push(FirstHitChannel::Aov {
                    kind: a.kind,
                    component: component as u8,
                });
            }
        }
        channels
    }
}

/// The tokens of an `aovs` string with their byte offsets: split at commas and white space,
/// empty ones dropped (Mitsuba's `string::tokenize` with its default delimiters).
fn tokens(text: &str) -> impl Iterator<Item = (usize, &str)> {
    text.split(|c: char| c == ',' || c.is_whitespace())
        .filter(|t| !t.is_empty())
        .map(move |t| (t.as_ptr() as usize - text.as_ptr() as usize, t))
}

/// Where a token of the string written at `loc` is: its own bytes when the string is written
/// as it reads (no entities or `$` substitutions), else the whole string.
fn token_loc(loc: &Loc, text: &str, start: usize, len: usize) -> Loc {
    if loc.span.len() == text.len() {
        Loc {
            file: loc.file,
            span: loc.span.start + start..loc.span.start + start + len,
        }
    } else {
        loc.clone()
    }
}

/// The values of `channels` for the camera ray `ray` (each lane of `out`, in order; 0 past the
/// end of `channels`): the first-hit quantities of Mitsuba's aov.cpp `sample`, 0 on a miss.
#[inline]
pub fn first_hit_values(scene: &Scene, ray: &Ray, channels: &[FirstHitChannel], out: &mut [f32]) {
    out.fill(0.0);
    let hit = scene.intersect_with_uv(ray);
    // the material is evaluated (textures and all) at most once, when an albedo channel asks
    let mut albedo = None;
    for (o, c) in out.iter_mut().zip(channels) {
        *o = match (*c, &hit) {
            (FirstHitChannel::Alpha { sees_environment }, None) => {
                if sees_environment {
                    1.0
                } else {
                    0.0
                }
            }
            (FirstHitChannel::Alpha { .. }, Some(_)) => 1.0,
            (FirstHitChannel::Aov { .. }, None) => 0.0,
            (FirstHitChannel::Aov { kind, component }, Some(hit)) => {
                let i = component as usize;
                match kind {
                    AovKind::Albedo => {
                        albedo.get_or_insert_with(|| diffuse_albedo(scene, hit, ray))[i]
                    }
                    AovKind::Depth => depth(hit, ray),
                    AovKind::Position => hit.point[i],
                    AovKind::Uv => hit.uv[i],
                    AovKind::GeoNormal => hit.geo_normal[i],
                    AovKind::ShNormal => hit.shading_normal[i],
                    AovKind::PrimIndex => prim_index(scene, hit.prim) as f32,
                    AovKind::ShapeIndex => shape_index(scene, hit.prim) as f32,
                }
            }
        };
    }
}

/// The distance along the camera ray `ray` from the near clip plane to `hit`: Mitsuba 3.9.1's
/// cameras (src/sensors/perspective.cpp, thinlens.cpp, orthographic.cpp `sample_ray`) start
/// their unit-direction rays on the near clip plane, and its `si.t` counts from there. Snell's
/// camera rays begin there too, at `t_min` (0 for the orthographic camera, whose origins lie
/// on the plane).
#[inline]
fn depth(hit: &SurfaceHit, ray: &Ray) -> f32 {
    (hit.t - ray.t_min) * ray.dir.length()
}

/// The diffuse reflectance of the material at `hit`, as Mitsuba 3.9.1's
/// `BSDF::eval_diffuse_reflectance`: the diffuse colour of the BSDFs that override it (diffuse,
/// plastics, principled: [`Bsdf::diffuse_reflectance`], as `snell render --aov albedo`), and
/// for the others its default (include/mitsuba/render/bsdf.h), π times the BSDF evaluated from
/// the camera direction into the shading normal: 0 for the smooth (delta) BSDFs, and the
/// glossy peak of rough conductors and dielectrics.
pub fn diffuse_albedo(scene: &Scene, hit: &SurfaceHit, ray: &Ray) -> glam::Vec3 {
    let front = hit.front_facing(ray.dir);
    let wo = -ray.dir.normalize();
    let (bsdf, frame, _) = scene.materials[hit.material as usize].at(hit, &scene.shapes, front, wo);
    match bsdf {
        Bsdf::RoughConductor(_) | Bsdf::RoughDielectric(_) => {
            std::f32::consts::PI * bsdf.eval(&frame, wo, frame.n, front)
        }
        _ => bsdf.diffuse_reflectance(),
    }
}

/// The triangle's index in its mesh; 0 for analytic shapes (Mitsuba's `si.prim_index`).
fn prim_index(scene: &Scene, prim: PrimitiveId) -> u32 {
    match prim {
        PrimitiveId::Shape(_) => 0,
        PrimitiveId::Triangle { index, .. } => index,
        PrimitiveId::Instanced { instance, prim } => {
            let group = scene.shapes.instances[instance as usize].group;
            match scene.shapes.groups[group as usize].decode(prim) {
                PrimitiveId::Triangle { index, .. } => index,
                _ => 0,
            }
        }
    }
}

/// The shape's number: see [`AovKind::ShapeIndex`].
fn shape_index(scene: &Scene, prim: PrimitiveId) -> u32 {
    let shapes = &scene.shapes;
    match prim {
        PrimitiveId::Shape(i) => i,
        PrimitiveId::Triangle { mesh, .. } => shapes.analytic.len() as u32 + mesh,
        PrimitiveId::Instanced { instance, .. } => {
            (shapes.analytic.len() + shapes.meshes.len()) as u32 + instance
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::params::{Param, Value};

    /// `f` of the parameters of an aov integrator whose `aovs` string is the whole of a file
    /// `s.xml`.
    fn with_params<T>(aovs: &str, f: impl FnOnce(&mut Params) -> T) -> T {
        let sources = crate::params::Sources::one(std::path::Path::new("s.xml"), aovs);
        let loc = Loc {
            file: 0,
            span: 0..aovs.len(),
        };
        let param = Param {
            name: "aovs".into(),
            value: Value::String(aovs.into()),
            loc: loc.clone(),
            name_loc: loc.clone(),
        };
        let mut p = Params::new(
            &sources,
            "integrator",
            "plugin",
            "aov".into(),
            loc,
            vec![param],
        );
        f(&mut p)
    }

    fn parse(aovs: &str) -> Result<AovIntegrator, String> {
        with_params(aovs, |p| {
            AovIntegrator::from_params(p, Vec::new()).map_err(|e| e.to_string())
        })
    }

    /// Mitsuba's channel names and order (aov.cpp's constructor; checked against Mitsuba 3.9.1's
    /// film in tests/aov.rs).
    #[test]
    fn channel_names_follow_mitsuba() {
        let a = parse("dd.y:depth, nn:sh_normal,uv:uv  alb:albedo,pi:prim_index").unwrap();
        assert_eq!(
            a.channel_names(),
            [
                "R", "G", "B", "dd.y.T", "nn.X", "nn.Y", "nn.Z", "uv.U", "uv.V", "alb.R", "alb.G",
                "alb.B", "pi.I"
            ]
        );
    }

    /// The error names the token's own line and column.
    #[test]
    fn errors_point_at_the_token() {
        let e = parse("dd:depth,\n  nn:normal").unwrap_err();
        assert!(e.starts_with("s.xml:2:3: unknown AOV type `normal`"), "{e}");
    }

    #[test]
    fn malformed_tokens_are_errors() {
        for (aovs, message) in [
            (
                "dd:depth, nn",
                "invalid AOV `nn`: expected a name:type pair",
            ),
            ("dd:depth,:uv", "invalid AOV `:uv`"),
            ("a:b:c", "invalid AOV `a:b:c`"),
            ("dd:distance", "unknown AOV type `distance`"),
            (
                "p:position,p:geo_normal",
                "the channel `p.X` is written twice",
            ),
            (" , ", "the aovs string names no AOV"),
        ] {
            let e = parse(aovs).expect_err(aovs);
            assert!(e.contains(message), "{aovs}: {e}");
        }
    }
}
