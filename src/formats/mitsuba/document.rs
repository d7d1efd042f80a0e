//! The mechanics of Mitsuba 3's XML: files and `<include>`, `<path>` (the folders in which
//! included and named files are looked for, [`Sources::search_order`]), `<default>` and
//! `$name` substitution, `id` and `<ref>`. The result is one tree of [`Element`]s that remembers, for
//! every element and attribute, the file and byte range it came from, so that every later error
//! can name file, line and column.

use crate::params::SceneError;
pub use crate::params::{Loc, Sources};
use std::collections::HashMap;
use std::path::{Path, PathBuf};

/// An attribute with its (substituted) value and where the value is written.
#[derive(Clone, Debug)]
pub struct Attr {
    pub name: String,
    pub value: String,
    pub loc: Loc,
}

/// An XML element after includes and substitution.
#[derive(Clone, Debug)]
pub struct Element {
    pub tag: String,
    pub attrs: Vec<Attr>,
    pub children: Vec<Element>,
    /// The element's start tag.
    pub loc: Loc,
}

impl Element {
    pub fn attr(&self, name: &str) -> Option<&Attr> {
        self.attrs.iter().find(|a| a.name == name)
    }
}

/// A parsed scene document.
pub struct Document {
    pub sources: Sources,
    pub root: Element,
    /// Every element with an `id`, for `<ref>`.
    pub ids: HashMap<String, Element>,
}

/// Reads `path` with the `-D name=value` overrides `defines`.
pub fn read_document(path: &Path, defines: &[(String, String)]) -> Result<Document, SceneError> {
    let mut reader = Reader {
        sources: Sources::default(),
        params: defines.iter().cloned().collect(),
        stack: Vec::new(),
        nesting: 0,
    };
    let root = reader.file(path, None, 0)?;
    if root.tag != "scene" {
        return Err(reader.sources.error(
            &root.loc,
            format!("the root element must be <scene>, not <{}>", root.tag),
        ));
    }
    let Some(version) = root.attr("version") else {
        return Err(reader.sources.error(
            &root.loc,
            "<scene> needs a version attribute, e.g. version=\"3.0.0\"",
        ));
    };
    // Mitsuba 3.9.1 reads it as major.minor.patch and refuses anything else
    // (src/core/parser.cpp, `util::Version`)
    let numbers: Vec<&str> = version.value.split('.').collect();
    if numbers.len() != 3
        || numbers
            .iter()
            .any(|n| n.is_empty() || !n.bytes().all(|b| b.is_ascii_digit()))
    {
        return Err(reader.sources.error(
            &version.loc,
            format!(
                "the scene's version must be major.minor.patch, e.g. \"3.0.0\", not `{}`",
                version.value
            ),
        ));
    }
    let mut ids = HashMap::new();
    collect_ids(&root, &mut ids, &reader.sources)?;
    Ok(Document {
        sources: reader.sources,
        root,
        ids,
    })
}

fn collect_ids(
    e: &Element,
    ids: &mut HashMap<String, Element>,
    sources: &Sources,
) -> Result<(), SceneError> {
    for c in &e.children {
        if c.tag != "ref" {
            if let Some(id) = c.attr("id") {
                if ids.insert(id.value.clone(), c.clone()).is_some() {
                    return Err(
                        sources.error(&id.loc, format!("the id `{}` is used twice", id.value))
                    );
                }
            }
        }
        collect_ids(c, ids, sources)?;
    }
    Ok(())
}

struct Reader {
    sources: Sources,
    /// `<default>` values and `-D` overrides (which win).
    params: HashMap<String, String>,
    /// The files being read, to detect cyclic includes.
    stack: Vec<PathBuf>,
    /// How many elements enclose the one being read, counted through includes.
    nesting: usize,
}

/// The deepest nesting of elements a scene may have, through includes. Real scenes nest a
/// handful of levels (a shape, its BSDF wrappers, their textures); the reader, the loader and
/// dropping the tree recurse once a level, so a limit keeps a hostile file from overflowing
/// the stack (issue #19: 10,000 nested elements did).
pub const MAX_NESTING: usize = 128;

/// The most files one scene may read through `<include>`: a tree of includes of 1 KB
/// otherwise expands to millions of shapes (issue #19).
pub const MAX_INCLUDES: usize = 4096;

impl Reader {
    /// Reads one file; `from` is the `<include>` that asked for it.
    fn file(
        &mut self,
        path: &Path,
        from: Option<&Loc>,
        depth: usize,
    ) -> Result<Element, SceneError> {
        let canonical = path.canonicalize().unwrap_or_else(|_| path.to_path_buf());
        if self.stack.contains(&canonical) {
            let loc = from.expect("only includes can cycle");
            return Err(self.sources.error(
                loc,
                format!("cyclic include: {} includes itself", path.display()),
            ));
        }
        if let (Some(loc), true) = (from, self.sources.files.len() > MAX_INCLUDES) {
            return Err(self.sources.error(
                loc,
                format!("more than {MAX_INCLUDES} files included: does an include tree multiply the scene?"),
            ));
        }
        let text = crate::params::read_scene_text(path).map_err(|e| match (e, from) {
            (SceneError::Io { source, .. }, Some(loc)) => self
                .sources
                .error(loc, format!("cannot read {}: {source}", path.display())),
            (e, _) => e,
        })?;
        let file = self.sources.files.len();
        self.sources.files.push((path.to_path_buf(), text));
        let text = self.sources.files[file].1.clone();
        let doc = roxmltree::Document::parse(&text).map_err(|e| {
            let offset = match e {
                // errors roxmltree places nowhere (at 1:1): at the DOCTYPE, at the end
                roxmltree::Error::DtdDetected => text.find("<!DOCTYPE").unwrap_or(0),
                roxmltree::Error::UnclosedRootNode | roxmltree::Error::NoRootNode => {
                    text.trim_end().len()
                }
                _ => {
                    let pos = e.pos();
                    offset_of(&text, pos.row as usize, pos.col as usize)
                }
            };
            self.sources.error(
                &Loc {
                    file,
                    span: offset..offset + 1,
                },
                format!("malformed XML: {e}"),
            )
        })?;
        self.stack.push(canonical);
        let root = self.element(doc.root_element(), file, depth)?;
        self.stack.pop();
        Ok(root)
    }

    /// Element `node` of file `file`, `depth` levels below that file's root.
    fn element(
        &mut self,
        node: roxmltree::Node,
        file: usize,
        depth: usize,
    ) -> Result<Element, SceneError> {
        let loc = Loc {
            file,
            span: node.range().start..node.range().start + 1 + node.tag_name().name().len(),
        };
        if self.nesting >= MAX_NESTING {
            return Err(self.sources.error(
                &loc,
                format!("elements nested more than {MAX_NESTING} deep"),
            ));
        }
        self.nesting += 1;
        let e = self.element_body(node, file, depth, loc);
        self.nesting -= 1;
        e
    }

    /// [`Reader::element`] once its nesting is checked.
    fn element_body(
        &mut self,
        node: roxmltree::Node,
        file: usize,
        depth: usize,
        loc: Loc,
    ) -> Result<Element, SceneError> {
        let mut attrs = Vec::new();
        for a in node.attributes() {
            let aloc = Loc {
                file,
                span: a.range_value(),
            };
            let value = self.substitute(a.value(), &aloc)?;
            attrs.push(Attr {
                name: a.name().to_owned(),
                value,
                loc: aloc,
            });
        }
        let mut e = Element {
            tag: node.tag_name().name().to_owned(),
            attrs,
            children: Vec::new(),
            loc,
        };
        // text between elements would be ignored: Mitsuba has none (issue #19)
        if let Some(t) = node
            .children()
            .find(|c| c.is_text() && !c.text().unwrap_or("").trim().is_empty())
        {
            let text = t.text().unwrap_or("");
            let start = t.range().start + (text.len() - text.trim_start().len());
            return Err(self.sources.error(
                &Loc {
                    file,
                    span: start..start + text.trim().len(),
                },
                format!(
                    "text in <{}>: a scene holds elements, not text",
                    node.tag_name().name()
                ),
            ));
        }
        for child in node.children().filter(|c| c.is_element()) {
            match child.tag_name().name() {
                "default" => {
                    let d = self.element(child, file, depth + 1)?;
                    let (Some(name), Some(value)) = (d.attr("name"), d.attr("value")) else {
                        return Err(self
                            .sources
                            .error(&d.loc, "<default> needs name and value attributes"));
                    };
                    // `-D` on the command line wins over the file's default
                    self.params
                        .entry(name.value.clone())
                        .or_insert(value.value.clone());
                }
                "path" => {
                    let p = self.element(child, file, depth + 1)?;
                    self.search_path(&p, depth)?;
                }
                "include" => {
                    let inc = self.element(child, file, depth + 1)?;
                    let Some(name) = inc.attr("filename") else {
                        return Err(self
                            .sources
                            .error(&inc.loc, "<include> needs a filename attribute"));
                    };
                    // Mitsuba 3.9.1 (src/core/parser.cpp): the including file's folder first,
                    // then its file resolver (the <path>s read so far, the main folder, the
                    // current directory)
                    let here = self.sources.dir_of(&inc.loc);
                    let candidates = self.sources.search_order(Some(here), &name.value);
                    let path = self
                        .sources
                        .first_existing(&name.loc, &name.value, candidates)?;
                    let included = self.file(&path, Some(&name.loc), 0)?;
                    if included.tag == "scene" {
                        e.children.extend(included.children);
                    } else {
                        e.children.push(included);
                    }
                }
                _ => {
                    let c = self.element(child, file, depth + 1)?;
                    e.children.push(c);
                }
            }
        }
        Ok(e)
    }

    /// `<path value="..."/>`, a child of `<scene>` (`depth` 0): a folder in which the files a
    /// scene names are looked for, before those found earlier. As in Mitsuba 3.9.1
    /// (src/core/parser.cpp), a relative folder is taken from the folder of the file it is
    /// written in, else looked for as a file is; it must exist.
    fn search_path(&mut self, p: &Element, depth: usize) -> Result<(), SceneError> {
        if depth != 0 {
            return Err(self
                .sources
                .error(&p.loc, "<path> can only be a child of <scene>"));
        }
        let Some(value) = p.attr("value") else {
            return Err(self.sources.error(&p.loc, "<path> needs a value attribute"));
        };
        let here = self.sources.dir_of(&value.loc);
        let candidates = self.sources.search_order(Some(here), &value.value);
        match candidates.into_iter().find(|c| c.is_dir()) {
            Some(folder) => {
                self.sources.search.push(folder);
                Ok(())
            }
            None => Err(self.sources.error(
                &value.loc,
                format!("<path>: the folder `{}` does not exist", value.value),
            )),
        }
    }

    /// Replaces every `$name` by its parameter's value.
    fn substitute(&self, value: &str, loc: &Loc) -> Result<String, SceneError> {
        if !value.contains('$') {
            return Ok(value.to_owned());
        }
        let mut out = String::new();
        let mut rest = value;
        while let Some(i) = rest.find('$') {
            out.push_str(&rest[..i]);
            let after = &rest[i + 1..];
            let len = after
                .find(|c: char| !(c.is_ascii_alphanumeric() || c == '_'))
                .unwrap_or(after.len());
            let name = &after[..len];
            match self.params.get(name) {
                Some(v) => out.push_str(v),
                None => {
                    return Err(self.sources.error(
                        loc,
                        format!("`${name}` has no value: add <default name=\"{name}\" value=\"...\"/> or -D {name}=..."),
                    ))
                }
            }
            rest = &after[len..];
        }
        out.push_str(rest);
        Ok(out)
    }
}

/// The byte offset of 1-based (row, column in characters).
fn offset_of(text: &str, row: usize, col: usize) -> usize {
    let line_start: usize = text
        .split_inclusive('\n')
        .take(row.saturating_sub(1))
        .map(str::len)
        .sum();
    let line = &text[line_start.min(text.len())..];
    line_start
        + line
            .char_indices()
            .nth(col.saturating_sub(1))
            .map_or(line.len(), |(i, _)| i)
}
