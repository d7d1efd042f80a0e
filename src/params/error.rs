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
        // a span that does not fall on character boundaries (a parser's byte position inside
        // a multi-byte character) is widened to the characters it touches
        let start = char_boundary_at_or_before(source, span.start);
        let line_start = source[..start].rfind('\n').map_or(0, |i| i + 1);
        let line_end = source[start..]
            .find('\n')
            .map_or(source.len(), |i| start + i);
        let line = source[..start].matches('\n').count() + 1;
        let column = source[line_start..start].chars().count() + 1;
        let end = char_boundary_at_or_after(source, span.end.clamp(start, line_end));
        let width = source[start..end].chars().count().max(1);
        Diagnostic {
            file: file.to_owned(),
            line,
            column,
            message: message.into(),
            // a CRLF line ends in `\r`, which is not quoted
            source_line: (source[line_start..line_end].strip_suffix('\r'))
                .unwrap_or(&source[line_start..line_end])
                .to_owned(),
            width,
        }
    }
}

/// The last character boundary of `s` at or before byte `i` (clamped to the text).
fn char_boundary_at_or_before(s: &str, i: usize) -> usize {
    let mut i = i.min(s.len());
    while !s.is_char_boundary(i) {
        i -= 1;
    }
    i
}

/// The first character boundary of `s` at or after byte `i` (clamped to the text).
fn char_boundary_at_or_after(s: &str, i: usize) -> usize {
    let mut i = i.min(s.len());
    while !s.is_char_boundary(i) {
        i += 1;
    }
    i
}

/// The most characters of a line an error quotes: a longer line (a whole scene on one line)
/// is quoted around the caret, its cut ends marked `...`.
const QUOTE_CHARS: usize = 160;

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
        let chars = self.source_line.chars().count();
        let caret = self.column - 1;
        let width = self.width.min(QUOTE_CHARS / 2);
        // the window of the line that is quoted: all of it if it fits, else a stretch that
        // starts a little before the caret
        let first = if chars <= QUOTE_CHARS {
            0
        } else {
            caret
                .saturating_sub(QUOTE_CHARS / 4)
                .min(chars - QUOTE_CHARS)
        };
        let last = (first + QUOTE_CHARS).min(chars);
        let quoted: String = self
            .source_line
            .chars()
            .skip(first)
            .take(last - first)
            .collect();
        let (before, after) = (
            if first > 0 { "..." } else { "" },
            if last < chars { "..." } else { "" },
        );
        writeln!(f, "{pad} |")?;
        writeln!(f, "{number} | {before}{quoted}{after}")?;
        write!(
            f,
            "{pad} | {}{}",
            " ".repeat(before.len() + caret - first),
            "^".repeat(width)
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

/// Reads the scene file `path` (TOML or XML, an included file too), at most
/// [`MAX_SCENE_FILE_BYTES`](super::limits::MAX_SCENE_FILE_BYTES): a file that cannot be read
/// is [`SceneError::Io`], one that is not UTF-8 an error at its first invalid byte.
pub fn read_scene_text(path: &Path) -> Result<String, SceneError> {
    use super::limits::{read_text_bounded, TextError, MAX_SCENE_FILE_BYTES};
    match read_text_bounded(path, MAX_SCENE_FILE_BYTES) {
        Ok(text) => Ok(text),
        Err(TextError::Io(source)) => Err(SceneError::Io {
            path: path.to_path_buf(),
            source,
        }),
        Err(TextError::InvalidUtf8 { text, at }) => {
            Err(SceneError::Invalid(Box::new(Diagnostic::at(
                path,
                &text,
                at..at + 1,
                "invalid UTF-8: a scene file is UTF-8 text",
            ))))
        }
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
    /// An option that does not apply to this scene.
    #[error("{}: {message}", path.display())]
    Unsupported { path: PathBuf, message: String },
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

    /// Issue #19: a parser's byte position inside a multi-byte character (18 bytes of XML
    /// that roxmltree reports at the `é`) names that character, and does not panic.
    #[test]
    fn span_inside_a_multibyte_character() {
        let src = "<scen v=\"\"><e e=\u{e9}";
        let d = Diagnostic::at(Path::new("s.xml"), src, 17..17, "expected a quote");
        assert_eq!((d.line, d.column, d.width), (1, 17, 1));
        let d = Diagnostic::at(Path::new("s.xml"), src, 12..17, "bad");
        assert_eq!((d.column, d.width), (13, 5));
    }

    /// A line too long to quote whole (a scene on one line) is quoted around the caret.
    #[test]
    fn a_long_line_is_quoted_around_the_caret() {
        let src = format!("{}<bad/>{}", "x".repeat(5000), "y".repeat(5000));
        let d = Diagnostic::at(Path::new("s.xml"), &src, 5000..5006, "unknown element");
        let text = d.to_string();
        let lines: Vec<&str> = text.lines().collect();
        assert!(lines[0].starts_with("s.xml:1:5001: "), "{text}");
        assert!(
            lines[2].len() < 200 && lines[2].contains("<bad/>"),
            "{text}"
        );
        // the caret stands under `<bad/>`
        let at = lines[2].find("<bad/>").unwrap();
        assert_eq!(lines[3].find('^'), Some(at), "{text}");
    }

    proptest::proptest! {
        /// Any span of any text (out of range, reversed, inside characters) gives a
        /// diagnostic whose caret lies within the quoted line or just past its end (past a
        /// trimmed `\r`).
        #[test]
        fn any_span_of_any_text(src in "[a\u{e9}\u{20ac}\u{1f600}\n\r ]{0,40}", a in 0usize..200, b in 0usize..200) {
            let d = Diagnostic::at(Path::new("s"), &src, a..b, "m");
            proptest::prop_assert!(d.column >= 1 && d.width >= 1);
            proptest::prop_assert!(d.column - 1 <= d.source_line.chars().count() + 1);
            let _ = d.to_string();
        }
    }
}
