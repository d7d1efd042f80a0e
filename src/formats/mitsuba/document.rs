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
    check_refs(&root, &ids, &reader.sources)?;
    Ok(Document {
        sources: reader.sources,
        root,
        ids,
    })
}

/// Refuses `<ref>`s that would make the scene's objects endless or too deep, before they are
/// built (the builder follows a `<ref>` into the element it names, recursively): an element
/// that refers to itself, through any chain of `<ref>`s, and objects nested more than
/// [`MAX_NESTING`] deep counting the levels `<ref>`s add. Mitsuba 3 refuses a cycle too.
fn check_refs(
    root: &Element,
    ids: &HashMap<String, Element>,
    sources: &Sources,
) -> Result<(), SceneError> {
    let mut heights = HashMap::new();
    let mut path = Vec::new();
    // the root's own refs, and every element with an id (a cycle that nothing uses included)
    ref_height(root, ids, sources, &mut heights, &mut path)?;
    let mut names: Vec<&String> = ids.keys().collect();
    names.sort();
    for name in names {
        id_height(name, ids, sources, &mut heights, &mut path, None)?;
    }
    Ok(())
}

/// How many levels the `<ref>`s inside `e` add below it: the most, over its `<ref>`s, of the
/// ref's depth in `e` and the height of the element it names.
fn ref_height<'a>(
    e: &'a Element,
    ids: &'a HashMap<String, Element>,
    sources: &Sources,
    heights: &mut HashMap<&'a str, usize>,
    path: &mut Vec<&'a str>,
) -> Result<usize, SceneError> {
    // the elements of one file nest at most MAX_NESTING deep: this walk is bounded
    let mut highest = 0;
    let mut todo = vec![(e, 0usize)];
    while let Some((node, depth)) = todo.pop() {
        for c in &node.children {
            if c.tag == "ref" {
                if let Some(id) = c.attr("id") {
                    let below = id_height(&id.value, ids, sources, heights, path, Some(&id.loc))?;
                    highest = highest.max(depth + 1 + below);
                }
            } else {
                todo.push((c, depth + 1));
            }
        }
    }
    Ok(highest)
}

/// The height of the element named `name` (0 for a name that names nothing: the builder
/// reports that where it reads the `<ref>`), `from` being the `<ref>` that names it.
fn id_height<'a>(
    name: &'a str,
    ids: &'a HashMap<String, Element>,
    sources: &Sources,
    heights: &mut HashMap<&'a str, usize>,
    path: &mut Vec<&'a str>,
    from: Option<&Loc>,
) -> Result<usize, SceneError> {
    let Some((key, target)) = ids.get_key_value(name) else {
        return Ok(0);
    };
    if let Some(&h) = heights.get(key.as_str()) {
        return Ok(h);
    }
    let at = from.unwrap_or(&target.loc);
    if let Some(start) = path.iter().position(|p| *p == name) {
        let mut chain: Vec<&str> = path[start..].to_vec();
        chain.push(name);
        return Err(sources.error(
            at,
            format!(
                "the <ref>s make a cycle: {} (an object cannot contain itself)",
                chain.join(" -> ")
            ),
        ));
    }
    if path.len() >= MAX_NESTING {
        return Err(sources.error(
            at,
            format!("objects nested more than {MAX_NESTING} deep through <ref>s"),
        ));
    }
    path.push(key.as_str());
    let h = ref_height(target, ids, sources, heights, path)?;
    path.pop();
    if h + 1 > MAX_NESTING {
        return Err(sources.error(
            at,
            format!("objects nested more than {MAX_NESTING} deep through <ref>s"),
        ));
    }
    heights.insert(key.as_str(), h);
    Ok(h)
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
        // roxmltree's parser recurses once an element: a file nested deeper than the limit
        // is refused before it is parsed (100,000 levels overflowed the stack in it)
        if let Some(offset) = too_deep(&text, MAX_NESTING.saturating_sub(self.nesting)) {
            let name_len = text[offset + 1..]
                .find(|c: char| c.is_whitespace() || c == '>' || c == '/')
                .unwrap_or(0);
            return Err(self.nesting_error(&Loc {
                file,
                span: offset..offset + 1 + name_len,
            }));
        }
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
            return Err(self.nesting_error(&loc));
        }
        self.nesting += 1;
        let e = self.element_body(node, file, depth, loc);
        self.nesting -= 1;
        e
    }

    /// The error of an element at `loc` nested deeper than [`MAX_NESTING`], saying how many
    /// of the levels are files including files.
    fn nesting_error(&self, loc: &Loc) -> SceneError {
        let includes = self.stack.len();
        let through = match includes {
            0 => String::new(),
            1 => " (counted through 1 <include>)".to_owned(),
            n => format!(" (counted through {n} nested <include>s)"),
        };
        self.sources.error(
            loc,
            format!("elements nested more than {MAX_NESTING} deep{through}"),
        )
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

/// The offset of the first element of the XML `text` nested more than `limit` deep (the root
/// is 1 deep), if one is: a scan of the tags alone, skipping comments, processing
/// instructions, CDATA sections, declarations and quoted attribute values. It needs no
/// well-formed input: roxmltree reports what is malformed once the depth is known to be safe.
fn too_deep(text: &str, limit: usize) -> Option<usize> {
    let bytes = text.as_bytes();
    let skip_past = |from: usize, end: &str| {
        text[from..]
            .find(end)
            .map_or(bytes.len(), |i| from + i + end.len())
    };
    let (mut depth, mut i) = (0usize, 0usize);
    while let Some(lt) = text[i..].find('<').map(|k| i + k) {
        let rest = &text[lt..];
        if rest.starts_with("<!--") {
            i = skip_past(lt + 4, "-->");
        } else if rest.starts_with("<![CDATA[") {
            i = skip_past(lt + 9, "]]>");
        } else if rest.starts_with("<?") {
            i = skip_past(lt + 2, "?>");
        } else if rest.starts_with("<!") {
            i = skip_past(lt + 2, ">");
        } else if rest.starts_with("</") {
            depth = depth.saturating_sub(1);
            i = skip_past(lt + 2, ">");
        } else {
            // a start tag: to its `>` outside quotes; `/>` closes it at once
            let (mut j, mut quote, mut empty) = (lt + 1, None, false);
            while j < bytes.len() {
                match (quote, bytes[j]) {
                    (Some(q), b) if b == q => quote = None,
                    (Some(_), _) => {}
                    (None, b'"' | b'\'') => quote = Some(bytes[j]),
                    (None, b'>') => {
                        empty = j > lt + 1 && bytes[j - 1] == b'/';
                        break;
                    }
                    (None, _) => {}
                }
                j += 1;
            }
            if !empty {
                depth += 1;
                if depth > limit {
                    return Some(lt);
                }
            }
            i = (j + 1).min(bytes.len());
        }
        if i >= bytes.len() {
            break;
        }
    }
    None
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

#[cfg(test)]
mod tests {
    use super::*;

    /// The tag scan counts as an XML parser nests: comments, CDATA, processing instructions,
    /// quoted `>` and `/>`, and empty elements do not open a level.
    #[test]
    fn nesting_scan() {
        let flat = r#"<?xml version="1.0"?><!-- <a><b> --><scene v="a>b/>"><x/><y a='>'/>
            <![CDATA[<c><d><e>]]><z></z></scene>"#;
        assert_eq!(too_deep(flat, 2), None);
        assert_eq!(too_deep(flat, 1), Some(flat.find("<z>").unwrap()));
        let deep = "<a>".repeat(100_000);
        assert_eq!(too_deep(&deep, 128), Some(128 * 3));
        assert_eq!(too_deep("<a><b></b><b><c/></b></a>", 2), None);
        assert_eq!(too_deep("<a><b></b><b><c></c></b></a>", 2), Some(13));
        // unterminated constructs end the scan without a panic
        for text in ["<a", "<!--", "<a b=\"", "<![CDATA[", "<?", "</", "<"] {
            assert_eq!(
                too_deep(text, 0).is_some(),
                text == "<a" || text == "<a b=\"" || text == "<"
            );
        }
    }
}
