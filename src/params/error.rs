//! Errors in scene files: where (file, line, column) and what was expected, with the line
//! quoted and a caret under the offending value, in the style of rustc; and the sources they
//! quote.

use std::fmt;
use std::ops::Range;
use std::path::{Path, PathBuf};

/// A located message about a scene file.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Diagnostic {
    pub file: PathBuf,
    /// 1-based line.
    pub line: usize,
    /// 1-based column, in characters.
    pub column: usize,
    pub message: String,
    /// The quoted line of the file.
    pub source_line: String,
    /// How many characters the caret underlines.
    pub width: usize,
}

impl Diagnostic {
    /// A message about the bytes `span` of `source`, the text of `file`.
    pub fn at(file: &Path, source: &str, span: Range<usize>, message: impl Into<String>) -> Self {
        let start = span.start.min(source.len());
        let line_start = source[..start].rfind('\n').map_or(0, |i| i + 1);
        let line_end = source[start..]
            .find('\n')
            .map_or(source.len(), |i| start + i);
        let line = source[..start].matches('\n').count() + 1;
        let column = source[line_start..start].chars().count() + 1;
        let end = span.end.clamp(start, line_end);
        let width = source[start..end].chars().count().max(1);
        Diagnostic {
            file: file.to_owned(),
            line,
            column,
            message: message.into(),
            source_line: source[line_start..line_end]
                .trim_end_matches('\r')
                .to_owned(),
            width,
        }
    }
}

impl fmt::Display for Diagnostic {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let number = self.line.to_string();
        let pad = " ".repeat(number.len());
        writeln!(
            f,
            "{}:{}:{}: {}",
            self.file.display(),
            self.line,
            self.column,
            self.message
        )?;
        writeln!(f, "{pad} |")?;
        writeln!(f, "{number} | {}", self.source_line)?;
        write!(
            f,
            "{pad} | {}{}",
            " ".repeat(self.column - 1),
            "^".repeat(self.width)
        )
    }
}

/// Where something is written: bytes `span` of file `file` of the [`Sources`].
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Loc {
    pub file: usize,
    pub span: Range<usize>,
}

/// The text of every file a scene was read from, for error messages; and the folders in which
/// the files a scene names are looked for.
#[derive(Debug, Default)]
pub struct Sources {
    /// The main scene file first, then every file it includes.
    pub files: Vec<(PathBuf, String)>,
    /// Mitsuba's `<path value="..."/>` folders, in the order they are written.
    pub search: Vec<PathBuf>,
}

impl Sources {
    /// The sources of one file.
    pub fn one(path: &Path, text: &str) -> Self {
        Sources {
            files: vec![(path.to_owned(), text.to_owned())],
            search: Vec::new(),
        }
    }

    /// A located error.
    pub fn error(&self, loc: &Loc, message: impl Into<String>) -> SceneError {
        let (path, text) = &self.files[loc.file];
        SceneError::Invalid(Box::new(Diagnostic::at(
            path,
            text,
            loc.span.clone(),
            message,
        )))
    }

    /// The folder of the file `loc` is in.
    pub fn dir_of(&self, loc: &Loc) -> PathBuf {
        parent(&self.files[loc.file].0)
    }

    /// Where a file named `name` is looked for, in order, as Mitsuba 3.9.1's `FileResolver`
    /// does (src/core/fresolver.cpp, and src/core/parser.cpp, which prepends the main scene's
    /// folder and then each `<path>` to it): `first` if given, then the `<path>` folders, the
    /// last written first, then the main scene file's folder, then the current directory. An
    /// absolute `name` is only itself.
    pub fn search_order(&self, first: Option<PathBuf>, name: &str) -> Vec<PathBuf> {
        let name = Path::new(name);
        if name.is_absolute() {
            return vec![name.to_owned()];
        }
        let main = self
            .files
            .first()
            .map(|(p, _)| parent(p))
            .unwrap_or_default();
        let cwd = std::env::current_dir().unwrap_or_default();
        let mut folders: Vec<PathBuf> = first.into_iter().collect();
        folders.extend(self.search.iter().rev().cloned());
        folders.push(main);
        folders.push(cwd);
        let mut candidates: Vec<PathBuf> = Vec::with_capacity(folders.len());
        for folder in folders {
            let candidate = folder.join(name);
            if !candidates.contains(&candidate) {
                candidates.push(candidate);
            }
        }
        candidates
    }

    /// The first of `candidates` that exists, or the error at `loc` that names `name` and
    /// every place it was looked for.
    pub fn first_existing(
        &self,
        loc: &Loc,
        name: &str,
        candidates: Vec<PathBuf>,
    ) -> Result<PathBuf, SceneError> {
        if let Some(found) = candidates.iter().find(|c| c.exists()) {
            return Ok(found.clone());
        }
        let searched: Vec<String> = candidates.iter().map(|c| c.display().to_string()).collect();
        Err(self.error(
            loc,
            format!("cannot find `{name}` (looked for {})", searched.join(", ")),
        ))
    }

    /// The file a scene names as `name` at `loc` (a mesh, a texture): looked for as Mitsuba
    /// does (see [`Sources::search_order`]); a file found nowhere is an error at `loc` that
    /// names every place it was looked for.
    pub fn resolve(&self, loc: &Loc, name: &str) -> Result<PathBuf, SceneError> {
        self.first_existing(loc, name, self.search_order(None, name))
    }
}

/// The folder of `path` ("" for a bare file name: the current directory).
fn parent(path: &Path) -> PathBuf {
    path.parent().map(Path::to_path_buf).unwrap_or_default()
}

/// Why a scene could not be loaded.
#[derive(Debug, thiserror::Error)]
pub enum SceneError {
    #[error("{}: cannot read the scene file: {source}", path.display())]
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error("{}: unsupported scene format (expected a .toml or a Mitsuba .xml file)", path.display())]
    UnknownFormat { path: PathBuf },
    #[error("{0}")]
    Invalid(Box<Diagnostic>),
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn line_column_and_caret() {
        let src = "a = 1\nradius = -1.5\n";
        let at = src.find("-1.5").unwrap();
        let d = Diagnostic::at(Path::new("s.toml"), src, at..at + 4, "radius must be > 0");
        assert_eq!((d.line, d.column, d.width), (2, 10, 4));
        assert_eq!(
            d.to_string(),
            "s.toml:2:10: radius must be > 0\n  |\n2 | radius = -1.5\n  |          ^^^^"
        );
    }
}
