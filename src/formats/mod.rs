//! Scene formats: Snell's TOML format ([`toml`], documented in `docs/scene-format.md`) and
//! Mitsuba 3 XML ([`mitsuba`]). Each reads its own syntax and returns a [`LoadedScene`]: the
//! scene, the render settings the file asks for, and the warnings to show. Errors name the
//! file, line and column (`params::error`).

pub mod mitsuba;
pub mod toml;

pub use crate::params::{Diagnostic, SceneError};
pub use mitsuba::{load_mitsuba, MitsubaOptions};
pub use toml::{load_toml_scene, parse_scene};

use crate::scene::Scene;
use crate::settings::RenderSettings;
use std::path::Path;

/// What a scene file holds: the scene, how it asks to be rendered, and the warnings to show
/// the user.
#[derive(Clone, Debug)]
pub struct LoadedScene {
    pub scene: Scene,
    pub settings: RenderSettings,
    pub warnings: Vec<String>,
}

/// Loads the scene at `path` by its extension: `.toml` (Snell's format) or `.xml` (Mitsuba 3,
/// with `options`).
pub fn load_scene_with(path: &Path, options: &MitsubaOptions) -> Result<LoadedScene, SceneError> {
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    match ext.as_deref() {
        // `-D` sets `$name`s, which only Mitsuba's format has: ignoring it would render
        // something else than asked for
        Some("toml") if !options.defines.is_empty() => Err(SceneError::Unsupported {
            path: path.to_owned(),
            message: format!(
                "-D {}=...: a TOML scene has no $parameters to set (-D is for Mitsuba XML scenes)",
                options.defines[0].0
            ),
        }),
        Some("toml") => load_toml_scene(path),
        Some("xml") => load_mitsuba(path, options),
        _ => Err(SceneError::UnknownFormat {
            path: path.to_owned(),
        }),
    }
}

/// Loads the scene at `path` (`.toml` or `.xml`) with default options, dropping warnings.
pub fn load_scene(path: &Path) -> Result<LoadedScene, SceneError> {
    load_scene_with(path, &MitsubaOptions::default())
}
