//! PLY meshes (G. Turk, "The PLY Polygon File Format", 1994), read with `ply-rs-bw`: ascii,
//! binary little and big endian.
//!
//! Read: `element vertex` with `x, y, z` (any numeric type), optional normals `nx, ny, nz`
//! and texture coordinates (`u, v`, `s, t` or `texture_u, texture_v`); `element face` with a
//! list `vertex_indices` or `vertex_index` of any integer types; colours of vertices and of
//! faces (`r, g, b` or `red, green, blue`), Mitsuba's `vertex_color` and `face_color`
//! attributes. Other elements and properties are skipped.

use super::{FaceSink, Loaded, MeshError};
use crate::params::Diagnostic;
use glam::{Vec2, Vec3};
use ply_rs_bw::parser::{Parser, Reader};
use ply_rs_bw::ply::{
    ElementDef, Encoding, Header, PropertyAccess, PropertyAccessResult, PropertyType, ScalarType,
};
use std::path::Path;

/// A vertex as the parser fills it: the properties this loader reads, by name, whatever their
/// numeric type. Filling plain structs instead of ply-rs-bw's `DefaultElement` (a map from
/// property names to values, allocated per vertex and per face) reads sphere_4m's 76 MB
/// about 6x faster.
#[derive(Clone, Copy, Default)]
struct PlyVertex {
    p: [f64; 3],
    n: [f64; 3],
    /// (u, v), (s, t) and (texture_u, texture_v), whichever the file has.
    uv: [[f64; 2]; 3],
    color: [f64; 3],
}

/// The slot of a colour property (`r`/`red`, `g`/`green`, `b`/`blue`), if `name` is one.
fn color_channel(name: &str) -> Option<usize> {
    match name {
        "r" | "red" => Some(0),
        "g" | "green" => Some(1),
        "b" | "blue" => Some(2),
        _ => None,
    }
}

impl PlyVertex {
    fn set(&mut self, name: &str, x: f64) -> PropertyAccessResult {
        let slot = match name {
            "x" => &mut self.p[0],
            "y" => &mut self.p[1],
            "z" => &mut self.p[2],
            "nx" => &mut self.n[0],
            "ny" => &mut self.n[1],
            "nz" => &mut self.n[2],
            "u" => &mut self.uv[0][0],
            "v" => &mut self.uv[0][1],
            "s" => &mut self.uv[1][0],
            "t" => &mut self.uv[1][1],
            "texture_u" => &mut self.uv[2][0],
            "texture_v" => &mut self.uv[2][1],
            _ => match color_channel(name) {
                Some(c) => &mut self.color[c],
                None => return PropertyAccessResult::Ignored,
            },
        };
        *slot = x;
        PropertyAccessResult::Set
    }
}

/// The typed setters of every numeric type through one conversion to f64.
macro_rules! scalar_setters {
    ($($name:ident: $t:ty),*) => {
        $(fn $name(&mut self, property: &str, value: $t) -> PropertyAccessResult {
            self.set(property, value as f64)
        })*
    };
}

impl PropertyAccess for PlyVertex {
    fn new() -> Self {
        Self::default()
    }
    scalar_setters!(set_char: i8, set_uchar: u8, set_short: i16, set_ushort: u16,
        set_int: i32, set_uint: u32, set_float: f32, set_double: f64);
}

/// A face as the parser fills it: its vertex index list (`vertex_indices` or
/// `vertex_index`, any integer type), widened to i64 so that negative indices can be
/// reported. The first three indices are kept inline (most faces are triangles).
#[derive(Clone, Default)]
struct PlyFace {
    first: [i64; 3],
    rest: Vec<i64>,
    len: usize,
    color: [f64; 3],
}

impl PlyFace {
    fn set_list<T: Copy + Into<i64>>(&mut self, name: &str, list: &[T]) -> PropertyAccessResult {
        if name != "vertex_indices" && name != "vertex_index" {
            return PropertyAccessResult::Ignored;
        }
        self.len = list.len();
        for (slot, &x) in self.first.iter_mut().zip(list) {
            *slot = x.into();
        }
        self.rest = list.iter().skip(3).map(|&x| x.into()).collect();
        PropertyAccessResult::Set
    }

    fn set(&mut self, name: &str, x: f64) -> PropertyAccessResult {
        match color_channel(name) {
            Some(c) => {
                self.color[c] = x;
                PropertyAccessResult::Set
            }
            None => PropertyAccessResult::Ignored,
        }
    }

    fn indices(&self) -> impl Iterator<Item = i64> + '_ {
        self.first[..self.len.min(3)]
            .iter()
            .copied()
            .chain(self.rest.iter().copied())
    }
}

/// The typed list setters of every integer type.
macro_rules! list_setters {
    ($($name:ident: $t:ty),*) => {
        $(fn $name(&mut self, property: &str, value: Vec<$t>) -> PropertyAccessResult {
            self.set_list(property, &value)
        })*
    };
}

impl PropertyAccess for PlyFace {
    fn new() -> Self {
        Self::default()
    }
    list_setters!(set_list_char: i8, set_list_uchar: u8, set_list_short: i16,
        set_list_ushort: u16, set_list_int: i32, set_list_uint: u32);
    scalar_setters!(set_char: i8, set_uchar: u8, set_short: i16, set_ushort: u16,
        set_int: i32, set_uint: u32, set_float: f32, set_double: f64);
}

/// Any other element: read past, property by property, and dropped.
struct Skipped;

impl PropertyAccess for Skipped {
    fn new() -> Self {
        Skipped
    }
}

fn is_int(t: &ScalarType) -> bool {
    !matches!(t, ScalarType::Float | ScalarType::Double)
}

/// Checks that property `name` of `el`, if present, is a scalar.
fn check_scalar(file: &Path, el: &ElementDef, name: &str) -> Result<bool, MeshError> {
    match el.properties.get(name) {
        None => Ok(false),
        Some(p) => match &p.data_type {
            PropertyType::Scalar(_) => Ok(true),
            t => Err(MeshError::UnsupportedType {
                file: file.to_path_buf(),
                element: el.name.clone(),
                property: name.to_string(),
                ty: format!("{t:?}"),
            }),
        },
    }
}

/// Whether `el` has a colour (all three of `r, g, b` or of `red, green, blue`, scalars), and
/// whether any of its channels is an integer type.
fn color_properties(file: &Path, el: &ElementDef) -> Result<(bool, bool), MeshError> {
    for names in [["r", "g", "b"], ["red", "green", "blue"]] {
        let mut all = true;
        for n in names {
            all &= check_scalar(file, el, n)?;
        }
        if all {
            let integer = names.iter().any(
                |n| matches!(&el.properties[*n].data_type, PropertyType::Scalar(t) if is_int(t)),
            );
            return Ok((true, integer));
        }
    }
    Ok((false, false))
}

/// The longest PLY header read.
const MAX_HEADER_BYTES: u64 = 1 << 20;

/// The fewest bytes one item of `el` takes in a file of `encoding`: binary scalars their
/// size, a list at least its count; in ASCII each value at least a digit and a separator.
fn min_item_bytes(el: &ElementDef, encoding: Encoding) -> u64 {
    let size = |t: &ScalarType| match t {
        ScalarType::Char | ScalarType::UChar => 1,
        ScalarType::Short | ScalarType::UShort => 2,
        ScalarType::Int | ScalarType::UInt | ScalarType::Float => 4,
        ScalarType::Double => 8,
    };
    el.properties
        .values()
        .map(|p| match (encoding, &p.data_type) {
            (Encoding::Ascii, _) => 2,
            (_, PropertyType::Scalar(t)) => size(t),
            (_, PropertyType::List(count, _)) => size(count),
        })
        .sum()
}

/// Refuses a header whose elements cannot fit in the `payload` bytes after it, before
/// anything is allocated for them (issue #19: a header that declares 4 billion vertices).
fn check_declared_sizes(path: &Path, header: &Header, payload: u64) -> Result<(), MeshError> {
    let mut needed: u64 = 0;
    for (name, el) in &header.elements {
        let bytes = (el.count as u64).saturating_mul(min_item_bytes(el, header.encoding));
        needed = needed.saturating_add(bytes);
        if needed > payload {
            return Err(MeshError::Truncated {
                file: path.to_path_buf(),
                detail: format!(
                    "the header declares {} {name} elements, which take at least {bytes} bytes, but the file has {payload} bytes after its header",
                    el.count
                ),
            });
        }
    }
    Ok(())
}

/// Checks every line of an ASCII PLY's elements before ply-rs-bw reads them, which would
/// ignore values beyond an element's properties and report a bad number as a truncated file
/// with a dump of its parser's state: each line must hold exactly the element's values
/// (a list's count, then that many), each a number of the property's type, finite.
/// The header takes the first `header_len` bytes.
fn check_ascii_payload(path: &Path, header: &Header, header_len: u64) -> Result<(), MeshError> {
    use std::io::{BufRead, Read};
    let io = |source| MeshError::Io {
        file: path.to_path_buf(),
        source,
    };
    let file = crate::params::limits::open_regular(path).map_err(io)?;
    let mut lines = std::io::BufReader::new(file);
    let mut head = Vec::new();
    (&mut lines)
        .take(header_len)
        .read_to_end(&mut head)
        .map_err(io)?;
    check_header_lines(path, header, &String::from_utf8_lossy(&head))?;
    let vertices = header.elements.get("vertex").map_or(0, |v| v.count);
    let mut line = String::new();
    let mut number = head.iter().filter(|&&b| b == b'\n').count();
    for (name, el) in &header.elements {
        for item in 0..el.count {
            line.clear();
            number += 1;
            if lines.read_line(&mut line).map_err(io)? == 0 {
                return Err(MeshError::Truncated {
                    file: path.to_path_buf(),
                    detail: format!("{item} of {} {name} elements", el.count),
                });
            }
            let quoted = line.trim_end_matches(['\n', '\r']);
            let error = |column: usize, width: usize, message: String| {
                MeshError::Located(Box::new(Diagnostic {
                    file: path.to_path_buf(),
                    line: number,
                    column,
                    message,
                    source_line: quoted.to_owned(),
                    width,
                }))
            };
            let (mut normal_parts, mut normal_nonzero) = (0, false);
            let mut values = quoted.split_ascii_whitespace().map(|w| {
                let column = quoted[..w.as_ptr() as usize - quoted.as_ptr() as usize]
                    .chars()
                    .count()
                    + 1;
                (w, column)
            });
            for (prop, def) in &el.properties {
                let (count_type, item_type) = match &def.data_type {
                    PropertyType::Scalar(t) => (None, t),
                    PropertyType::List(c, t) => (Some(c), t),
                };
                // a value and its column
                let mut read = |t: &ScalarType, what: &str| -> Result<(f64, usize), MeshError> {
                    let Some((w, column)) = values.next() else {
                        return Err(error(
                            quoted.chars().count() + 1,
                            1,
                            format!("{name} {item}: the line ends before its {what}"),
                        ));
                    };
                    let ok = if is_int(t) {
                        // within the type's range: ply-rs-bw fails on `300` for a uchar
                        // with "Couldn't read element line" and no column
                        w.parse::<i64>()
                            .ok()
                            .filter(|x| int_range(t).contains(x))
                            .map(|x| x as f64)
                    } else {
                        w.parse::<f64>().ok().filter(|x| x.is_finite())
                    };
                    ok.map(|x| (x, column)).ok_or_else(|| {
                        let range = int_range(t);
                        let kind = if is_int(t) {
                            format!(
                                "an integer of its type ({t:?}: {} to {})",
                                range.start(),
                                range.end()
                            )
                        } else {
                            "a finite number".to_owned()
                        };
                        error(
                            column,
                            w.chars().count(),
                            format!("{name} {item}: {what} `{w}` is not {kind}"),
                        )
                    })
                };
                match count_type {
                    None => {
                        let (x, _) = read(item_type, &format!("property `{prop}`"))?;
                        if ["nx", "ny", "nz"].contains(&prop.as_str()) {
                            normal_nonzero |= x != 0.0;
                            normal_parts += 1;
                        }
                    }
                    Some(c) => {
                        let (n, count_column) = read(c, &format!("list `{prop}`'s length"))?;
                        let is_face =
                            name == "face" && (prop == "vertex_indices" || prop == "vertex_index");
                        if is_face && n < 3.0 {
                            return Err(error(
                                count_column,
                                1,
                                format!("face {item}: a face needs at least 3 vertices, not {n}"),
                            ));
                        }
                        for k in 0..n.max(0.0) as u64 {
                            let (index, column) = read(item_type, &format!("`{prop}` value {k}"))?;
                            if is_face && !(0.0..vertices as f64).contains(&index) {
                                return Err(error(
                                    column,
                                    1,
                                    format!(
                                        "face {item}: vertex index {index} does not exist: the file has {vertices} vertices"
                                    ),
                                ));
                            }
                        }
                    }
                }
            }
            if normal_parts == 3 && !normal_nonzero {
                return Err(error(
                    1,
                    quoted.chars().count().max(1),
                    format!("{name} {item}: its normal (nx, ny, nz) is the zero vector"),
                ));
            }
            if let Some((w, column)) = values.next() {
                return Err(error(
                    column,
                    w.chars().count(),
                    format!(
                        "{name} {item}: a value after the element's {} properties",
                        el.properties.len()
                    ),
                ));
            }
        }
    }
    Ok(())
}

/// The values an integer property of type `t` may take.
fn int_range(t: &ScalarType) -> std::ops::RangeInclusive<i64> {
    match t {
        ScalarType::Char => i8::MIN as i64..=i8::MAX as i64,
        ScalarType::UChar => 0..=u8::MAX as i64,
        ScalarType::Short => i16::MIN as i64..=i16::MAX as i64,
        ScalarType::UShort => 0..=u16::MAX as i64,
        ScalarType::Int => i32::MIN as i64..=i32::MAX as i64,
        ScalarType::UInt => 0..=u32::MAX as i64,
        ScalarType::Float | ScalarType::Double => i64::MIN..=i64::MAX,
    }
}

/// What ply-rs-bw reads from a header but takes without complaint: a format version other
/// than 1.0 (the only one there is), a list whose length is not an integer type. Each is an
/// error at its line of `head`, the header's text.
fn check_header_lines(path: &Path, header: &Header, head: &str) -> Result<(), MeshError> {
    let at_line = |pred: &dyn Fn(&[&str]) -> bool, message: String| {
        let found = head.lines().enumerate().find(|(_, l)| {
            let words: Vec<&str> = l.split_ascii_whitespace().collect();
            pred(&words)
        });
        match found {
            Some((i, l)) => MeshError::Located(Box::new(Diagnostic {
                file: path.to_path_buf(),
                line: i + 1,
                column: 1,
                width: l.chars().count().max(1),
                source_line: l.trim_end_matches('\r').to_owned(),
                message,
            })),
            None => MeshError::Malformed {
                file: path.to_path_buf(),
                format: "PLY",
                detail: message,
            },
        }
    };
    let v = &header.version;
    if (v.major, v.minor) != (1, 0) {
        return Err(at_line(
            &|w| w.first() == Some(&"format"),
            format!(
                "PLY version {}.{}: the only version is 1.0",
                v.major, v.minor
            ),
        ));
    }
    for el in header.elements.values() {
        for (prop, def) in &el.properties {
            if let PropertyType::List(count, _) = &def.data_type {
                if !is_int(count) {
                    return Err(at_line(
                        &|w| w.len() == 5 && w[0] == "property" && w[1] == "list" && w[4] == prop,
                        format!(
                            "list `{prop}`: its length must be of an integer type, not {count:?}"
                        ),
                    ));
                }
            }
        }
    }
    Ok(())
}

/// A header line ply-rs-bw cannot read, quoted, with what a header line may be.
fn header_error(path: &Path, e: ply_rs_bw::parser::ParseError) -> MeshError {
    use std::io::BufRead;
    let Some(number) = e.line() else {
        return read_error(path, std::io::Error::from(e));
    };
    let quoted = crate::params::limits::open_regular(path)
        .ok()
        .and_then(|f| {
            std::io::BufReader::new(std::io::Read::take(f, MAX_HEADER_BYTES))
                .lines()
                .nth(number.saturating_sub(1))
        })
        .and_then(Result::ok)
        .unwrap_or_default();
    let message = if number == 1 {
        "a PLY file starts with the line `ply`".to_owned()
    } else {
        "not a PLY header line: expected `format ascii|binary_little_endian|binary_big_endian 1.0`, `element NAME COUNT`, `property TYPE NAME`, `property list TYPE TYPE NAME`, `comment ...`, `obj_info ...` or `end_header`".to_owned()
    };
    MeshError::Located(Box::new(Diagnostic {
        file: path.to_path_buf(),
        line: number,
        column: 1,
        width: quoted.chars().count().max(1),
        source_line: quoted,
        message,
    }))
}

fn read_error(file: &Path, e: std::io::Error) -> MeshError {
    let detail = e.to_string();
    let lower = detail.to_ascii_lowercase();
    if e.kind() == std::io::ErrorKind::UnexpectedEof
        || lower.contains("eof")
        || lower.contains("end of file")
        || lower.contains("unexpected end")
        || lower.contains("missing")
    {
        MeshError::Truncated {
            file: file.to_path_buf(),
            detail,
        }
    } else {
        MeshError::Malformed {
            file: file.to_path_buf(),
            format: "PLY",
            detail,
        }
    }
}

/// Reads the PLY file at `path` as one mesh with `material`.
pub fn load_ply(path: &Path, material: u32) -> Result<Loaded, MeshError> {
    crate::params::inputs::record(path);
    let io = |source| MeshError::Io {
        file: path.to_path_buf(),
        source,
    };
    let file = crate::params::limits::open_regular(path).map_err(io)?;
    let file_len =
        crate::params::limits::regular_file_len(&file, crate::params::limits::MAX_MESH_FILE_BYTES)
            .map_err(io)?;
    // the header is read through a window of MAX_HEADER_BYTES, so that a file without an
    // `end_header` (or `/dev/zero` through a link) cannot make a line without end
    let buffered = std::io::BufReader::with_capacity(1 << 20, file);
    let mut reader = Reader::new(std::io::Read::take(buffered, MAX_HEADER_BYTES));
    let header = Parser::<Skipped>::new()
        .read_header(&mut reader)
        .map_err(|e| {
            if reader.get_ref().limit() == 0 {
                MeshError::Malformed {
                    file: path.to_path_buf(),
                    format: "PLY",
                    detail: format!("no `end_header` in the first {MAX_HEADER_BYTES} bytes"),
                }
            } else {
                header_error(path, e)
            }
        })?;
    let header_len = MAX_HEADER_BYTES - reader.get_ref().limit();
    check_declared_sizes(path, &header, file_len.saturating_sub(header_len))?;
    if header.encoding == Encoding::Ascii {
        check_ascii_payload(path, &header, header_len)?;
    }
    reader.get_mut().set_limit(u64::MAX);
    let missing = |what: &str| MeshError::Missing {
        file: path.to_path_buf(),
        what: what.to_string(),
    };

    let vdef = header
        .elements
        .get("vertex")
        .ok_or_else(|| missing("element 'vertex'"))?;
    for c in ["x", "y", "z"] {
        if !check_scalar(path, vdef, c)? {
            return Err(missing(&format!("vertex property '{c}'")));
        }
    }
    let has_normals = ["nx", "ny", "nz"]
        .iter()
        .map(|c| check_scalar(path, vdef, c))
        .collect::<Result<Vec<_>, _>>()?
        .into_iter()
        .all(|b| b);
    let mut uv_slot = None;
    for (k, (u, v)) in [("u", "v"), ("s", "t"), ("texture_u", "texture_v")]
        .into_iter()
        .enumerate()
    {
        if check_scalar(path, vdef, u)? && check_scalar(path, vdef, v)? {
            uv_slot = Some(k);
            break;
        }
    }
    let (vertex_colors, mut integer_colors) = color_properties(path, vdef)?;
    let face_colors = match header.elements.get("face") {
        Some(fdef) => {
            let (has, integer) = color_properties(path, fdef)?;
            integer_colors |= has && integer;
            has
        }
        None => false,
    };
    let face_key = match header.elements.get("face") {
        None => None,
        Some(fdef) => {
            let key = ["vertex_indices", "vertex_index"]
                .into_iter()
                .find(|k| fdef.properties.contains_key(*k))
                .ok_or_else(|| missing("face property 'vertex_indices'"))?;
            match &fdef.properties[key].data_type {
                PropertyType::List(_, item) if is_int(item) => {}
                t => {
                    return Err(MeshError::UnsupportedType {
                        file: path.to_path_buf(),
                        element: "face".into(),
                        property: key.into(),
                        ty: format!("{t:?}"),
                    })
                }
            }
            Some(key)
        }
    };

    // the elements in the file's order, each read by the parser for its kind
    let mut verts: Vec<PlyVertex> = Vec::new();
    let mut faces_read: Vec<PlyFace> = Vec::new();
    for (name, def) in &header.elements {
        let r = match name.as_str() {
            "vertex" => Parser::<PlyVertex>::new()
                .read_payload_for_element(&mut reader, def, &header)
                .map(|v| verts = v),
            "face" => Parser::<PlyFace>::new()
                .read_payload_for_element(&mut reader, def, &header)
                .map(|f| faces_read = f),
            _ => Parser::<Skipped>::new()
                .read_payload_for_element(&mut reader, def, &header)
                .map(|_| ()),
        };
        r.map_err(|e| read_error(path, std::io::Error::from(e)))?;
    }
    if verts.len() != vdef.count {
        return Err(MeshError::Truncated {
            file: path.to_path_buf(),
            detail: format!("{} of {} vertices", verts.len(), vdef.count),
        });
    }
    let mut positions = Vec::with_capacity(verts.len());
    let mut normals = Vec::new();
    let mut uvs = Vec::new();
    let mut colors = Vec::new();
    let f = |x: [f64; 3]| Vec3::new(x[0] as f32, x[1] as f32, x[2] as f32);
    for (i, el) in verts.iter().enumerate() {
        let p = f(el.p);
        if !p.is_finite() {
            return Err(MeshError::NanCoordinate {
                file: path.to_path_buf(),
                element: "vertex".into(),
                item: i,
            });
        }
        positions.push(p);
        if has_normals {
            normals.push(f(el.n).normalize_or_zero());
        }
        if let Some(k) = uv_slot {
            uvs.push(Vec2::new(el.uv[k][0] as f32, el.uv[k][1] as f32));
        }
        if vertex_colors {
            colors.push(f(el.color));
        }
    }
    drop(verts);

    let mut sink = FaceSink::new(&positions);
    if let (Some(fdef), Some(_)) = (header.elements.get("face"), face_key) {
        if faces_read.len() != fdef.count {
            return Err(MeshError::Truncated {
                file: path.to_path_buf(),
                detail: format!("{} of {} faces", faces_read.len(), fdef.count),
            });
        }
        let mut poly = Vec::new();
        for (i, face) in faces_read.iter().enumerate() {
            if face.len < 3 {
                return Err(MeshError::ShortFace {
                    file: path.to_path_buf(),
                    element: "face".into(),
                    item: i,
                    count: face.len,
                });
            }
            poly.clear();
            for ix in face.indices() {
                if ix < 0 || ix as usize >= positions.len() {
                    return Err(MeshError::IndexOutOfRange {
                        file: path.to_path_buf(),
                        element: "face".into(),
                        item: i,
                        index: ix,
                        count: positions.len(),
                    });
                }
                poly.push(ix as u32);
            }
            sink.polygon(&poly);
        }
    }
    let faces = sink.finish();
    let face_color: Vec<Vec3> = if face_colors {
        faces
            .source_face
            .iter()
            .map(|&k| f(faces_read[k as usize].color))
            .collect()
    } else {
        Vec::new()
    };
    let mut loaded = Loaded::one_mesh(positions, normals, uvs, material, faces);
    let mesh = &mut loaded.meshes[0].mesh;
    mesh.vertex_colors = colors;
    mesh.face_colors = face_color;
    if integer_colors {
        // as Mitsuba 3.9.1 (src/shapes/ply.cpp) the values are kept as they are, not scaled
        // to [0, 1], and it warns
        loaded.warnings.push(format!(
            "warning: {}: colours of integer type are used as they are (Mitsuba does not scale them to [0, 1])",
            path.display()
        ));
    }
    Ok(loaded)
}
