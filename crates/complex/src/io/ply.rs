//! Stanford PLY: `ascii 1.0`, `binary_little_endian 1.0` and `binary_big_endian 1.0`.
//!
//! **Header.** The magic line `ply`, a `format` line, `element NAME COUNT` lines each followed
//! by its `property TYPE NAME` and `property list COUNT_TYPE ITEM_TYPE NAME` lines, and
//! `end_header`. `comment` and `obj_info` lines are skipped; lines may end in `\r\n`. Both
//! spellings of every type are accepted: `char`/`int8`, `uchar`/`uint8`, `short`/`int16`,
//! `ushort`/`uint16`, `int`/`int32`, `uint`/`uint32`, `float`/`float32`, `double`/`float64`;
//! another type is [`IoError::Unsupported`], and so is a list whose count type is a float.
//!
//! **Elements.** The first element called `vertex` gives the positions (properties `x`, `y`,
//! `z`, of any scalar type, required) and, when all three are present, the vertex colours
//! `red`, `green`, `blue` (or `diffuse_red`, …): a `uchar` is taken as is, another integer
//! type is clamped to 0..255, a float is read as 0..1 and scaled by 255. Every other scalar
//! property of the vertex (normals `nx`, `ny`, `nz`, `alpha`, `quality`, …) becomes a vertex
//! [`Attribute`] of the same name, as `f64`. The first element called `face`
//! gives the faces from its list property `vertex_indices` (or `vertex_index`), with integer
//! count and index types, and face colours and face attributes as for the vertex. All other
//! elements (`edge`, `material`, `tristrips`, a second `vertex`, …) and list properties are
//! read and skipped.
//!
//! **Checks.** A count is compared with the bytes that remain before anything is reserved or
//! looped over: an element needs at least one byte per scalar and per list count in binary,
//! and two bytes (a digit and a separator) per property in ascii. Ascii integers must fit
//! their declared type. A face needs at least 3 vertices; an index must be non-negative (and
//! in range, checked by [`MeshData::validate`]). After the last element only whitespace may
//! follow (in binary, also NUL bytes). Errors in ascii data give the line; in binary data,
//! line 0 and the byte offset.
//!
//! **Write.** Vertex `x`, `y`, `z` as `double`, colours as `uchar` `red`, `green`, `blue`,
//! vertex attributes as `double`; faces as `property list uchar int vertex_indices` (the count
//! is `int` when a face has more than 255 vertices, the index `uint` beyond `i32::MAX`), then
//! face colours and face attributes. Binary stores `f64` bit-exactly; ascii prints the
//! shortest round-trip form. Tetrahedra and tetrahedron attributes are not written.

use super::text::{Tokens, bounded, parse_u64, show, words};
use super::{Attribute, IoError, MeshData, index_u32, write_err};
use std::io::{BufWriter, Write};

const FORMAT: &str = "PLY";

/// The encoding of a PLY file to write.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum PlyFormat {
    /// `format ascii 1.0`.
    Ascii,
    /// `format binary_little_endian 1.0`, the default.
    #[default]
    BinaryLittleEndian,
    /// `format binary_big_endian 1.0`.
    BinaryBigEndian,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Scalar {
    I8,
    U8,
    I16,
    U16,
    I32,
    U32,
    F32,
    F64,
}

impl Scalar {
    fn parse(name: &[u8]) -> Option<Scalar> {
        Some(match name {
            b"char" | b"int8" => Scalar::I8,
            b"uchar" | b"uint8" => Scalar::U8,
            b"short" | b"int16" => Scalar::I16,
            b"ushort" | b"uint16" => Scalar::U16,
            b"int" | b"int32" => Scalar::I32,
            b"uint" | b"uint32" => Scalar::U32,
            b"float" | b"float32" => Scalar::F32,
            b"double" | b"float64" => Scalar::F64,
            _ => return None,
        })
    }

    fn size(self) -> usize {
        match self {
            Scalar::I8 | Scalar::U8 => 1,
            Scalar::I16 | Scalar::U16 => 2,
            Scalar::I32 | Scalar::U32 | Scalar::F32 => 4,
            Scalar::F64 => 8,
        }
    }

    fn is_float(self) -> bool {
        matches!(self, Scalar::F32 | Scalar::F64)
    }

    fn int_range(self) -> (i64, i64) {
        match self {
            Scalar::I8 => (i8::MIN as i64, i8::MAX as i64),
            Scalar::U8 => (0, u8::MAX as i64),
            Scalar::I16 => (i16::MIN as i64, i16::MAX as i64),
            Scalar::U16 => (0, u16::MAX as i64),
            Scalar::I32 => (i32::MIN as i64, i32::MAX as i64),
            Scalar::U32 => (0, u32::MAX as i64),
            Scalar::F32 | Scalar::F64 => (i64::MIN, i64::MAX),
        }
    }

    fn name(self) -> &'static str {
        match self {
            Scalar::I8 => "char",
            Scalar::U8 => "uchar",
            Scalar::I16 => "short",
            Scalar::U16 => "ushort",
            Scalar::I32 => "int",
            Scalar::U32 => "uint",
            Scalar::F32 => "float",
            Scalar::F64 => "double",
        }
    }
}

#[derive(Clone, Copy, Debug)]
enum Kind {
    Scalar(Scalar),
    List { count: Scalar, item: Scalar },
}

#[derive(Debug)]
struct Property {
    name: String,
    kind: Kind,
}

#[derive(Debug)]
struct Element {
    name: String,
    count: u64,
    props: Vec<Property>,
    line: usize,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Encoding {
    Ascii,
    Binary { big: bool },
}

struct Header {
    encoding: Encoding,
    elements: Vec<Element>,
    body_start: usize,
    body_line: usize,
}

fn parse_error(line: usize, message: String) -> IoError {
    IoError::Parse {
        format: FORMAT,
        line,
        message,
    }
}

fn unsupported(message: String) -> IoError {
    IoError::Unsupported {
        format: FORMAT,
        message,
    }
}

fn parse_header(bytes: &[u8]) -> Result<Header, IoError> {
    let mut pos = 0usize;
    let mut line_no = 0usize;
    let mut encoding = None;
    let mut elements: Vec<Element> = Vec::new();
    loop {
        if pos >= bytes.len() {
            return Err(IoError::Truncated {
                format: FORMAT,
                message: if line_no == 0 {
                    "empty file".into()
                } else {
                    "the header has no end_header line".into()
                },
            });
        }
        line_no += 1;
        let (line, next) = match bytes[pos..].iter().position(|&b| b == b'\n') {
            Some(i) => (&bytes[pos..pos + i], pos + i + 1),
            None => (&bytes[pos..], bytes.len()),
        };
        pos = next;
        let line = line.strip_suffix(b"\r").unwrap_or(line);
        if line_no == 1 {
            if line != b"ply" {
                return Err(parse_error(
                    1,
                    "not a PLY file: the first line is not `ply`".into(),
                ));
            }
            continue;
        }
        let mut ws = words(line);
        let Some(keyword) = ws.next() else { continue };
        match keyword {
            b"comment" | b"obj_info" => {}
            b"format" => {
                let enc = match ws.next() {
                    Some(b"ascii") => Encoding::Ascii,
                    Some(b"binary_little_endian") => Encoding::Binary { big: false },
                    Some(b"binary_big_endian") => Encoding::Binary { big: true },
                    Some(other) => return Err(unsupported(format!("format `{}`", show(other)))),
                    None => {
                        return Err(parse_error(
                            line_no,
                            "the format line names no format".into(),
                        ));
                    }
                };
                match ws.next() {
                    Some(b"1.0") | Some(b"1") => {}
                    Some(v) => return Err(unsupported(format!("format version `{}`", show(v)))),
                    None => {
                        return Err(parse_error(
                            line_no,
                            "the format line has no version".into(),
                        ));
                    }
                }
                encoding = Some(enc);
            }
            b"element" => {
                let (Some(name), Some(count)) = (ws.next(), ws.next()) else {
                    return Err(parse_error(line_no, "expected `element NAME COUNT`".into()));
                };
                let count = parse_u64(count).ok_or_else(|| {
                    parse_error(
                        line_no,
                        format!(
                            "element count `{}` is not a non-negative integer",
                            show(count)
                        ),
                    )
                })?;
                elements.push(Element {
                    name: String::from_utf8_lossy(name).into_owned(),
                    count,
                    props: Vec::new(),
                    line: line_no,
                });
            }
            b"property" => {
                let Some(el) = elements.last_mut() else {
                    return Err(parse_error(line_no, "a property before any element".into()));
                };
                let ty = |w: Option<&[u8]>| -> Result<Scalar, IoError> {
                    let w =
                        w.ok_or_else(|| parse_error(line_no, "incomplete property line".into()))?;
                    Scalar::parse(w).ok_or_else(|| {
                        unsupported(format!("property type `{}` (line {line_no})", show(w)))
                    })
                };
                let first = ws.next();
                let kind = if first == Some(b"list") {
                    let count = ty(ws.next())?;
                    let item = ty(ws.next())?;
                    if count.is_float() {
                        return Err(unsupported(format!(
                            "a list with a {} count (line {line_no})",
                            count.name()
                        )));
                    }
                    Kind::List { count, item }
                } else {
                    Kind::Scalar(ty(first)?)
                };
                let name = ws
                    .next()
                    .ok_or_else(|| parse_error(line_no, "the property has no name".into()))?;
                el.props.push(Property {
                    name: String::from_utf8_lossy(name).into_owned(),
                    kind,
                });
            }
            b"end_header" => {
                let encoding = encoding
                    .ok_or_else(|| parse_error(line_no, "the header has no format line".into()))?;
                return Ok(Header {
                    encoding,
                    elements,
                    body_start: pos,
                    body_line: line_no + 1,
                });
            }
            other => {
                return Err(parse_error(
                    line_no,
                    format!("unknown header keyword `{}`", show(other)),
                ));
            }
        }
    }
}

/// A value as read: integers exactly, floats as `f64`.
#[derive(Clone, Copy, Debug)]
enum Num {
    I(i64),
    F(f64),
}

impl Num {
    fn f64(self) -> f64 {
        match self {
            Num::I(i) => i as f64,
            Num::F(x) => x,
        }
    }
}

/// Where the element data comes from: ascii tokens or binary bytes.
trait Source {
    /// The next scalar of type `ty`.
    fn scalar(&mut self, ty: Scalar) -> Result<Num, IoError>;
    /// Skips `n` scalars of type `ty` (checking that they are there).
    fn skip(&mut self, ty: Scalar, n: u64) -> Result<(), IoError>;
    /// Fails unless `n` scalars of type `ty` can still follow.
    fn room(&self, ty: Scalar, n: u64) -> Result<(), IoError>;
    /// A parse error at the current place.
    fn error(&self, message: String) -> IoError;
    /// Bytes left.
    fn remaining(&self) -> usize;
    /// The least number of bytes one item of `el` takes.
    fn min_bytes(&self, el: &Element) -> usize;
}

struct Ascii<'a> {
    tokens: Tokens<'a>,
    line: usize,
}

impl Source for Ascii<'_> {
    fn scalar(&mut self, ty: Scalar) -> Result<Num, IoError> {
        let (tok, line) = self.tokens.expect("a property value")?;
        self.line = line;
        if ty.is_float() {
            super::text::parse_f64(tok)
                .map(Num::F)
                .ok_or_else(|| self.error(format!("expected a number, found `{}`", show(tok))))
        } else {
            let v = super::text::parse_i64(tok).ok_or_else(|| {
                self.error(format!(
                    "expected an integer ({}), found `{}`",
                    ty.name(),
                    show(tok)
                ))
            })?;
            let (lo, hi) = ty.int_range();
            if v < lo || v > hi {
                return Err(self.error(format!("{v} does not fit in a {}", ty.name())));
            }
            Ok(Num::I(v))
        }
    }

    fn skip(&mut self, ty: Scalar, n: u64) -> Result<(), IoError> {
        self.room(ty, n)?;
        for _ in 0..n {
            self.scalar(ty)?;
        }
        Ok(())
    }

    fn room(&self, _ty: Scalar, n: u64) -> Result<(), IoError> {
        // n tokens need at least 2n - 1 bytes
        if n.saturating_mul(2) > self.remaining() as u64 + 1 {
            return Err(IoError::Truncated {
                format: FORMAT,
                message: format!(
                    "line {}: a list of {n} values does not fit in the {} bytes that remain",
                    self.line,
                    self.remaining()
                ),
            });
        }
        Ok(())
    }

    fn error(&self, message: String) -> IoError {
        parse_error(self.line, message)
    }

    fn remaining(&self) -> usize {
        self.tokens.remaining()
    }

    fn min_bytes(&self, el: &Element) -> usize {
        2 * el.props.len()
    }
}

struct Binary<'a> {
    bytes: &'a [u8],
    pos: usize,
    /// Offset of `bytes[0]` in the file, for messages.
    base: usize,
    big: bool,
}

impl Binary<'_> {
    fn truncated(&self, what: String) -> IoError {
        IoError::Truncated {
            format: FORMAT,
            message: format!("{what} at byte offset {}", self.base + self.pos),
        }
    }
}

impl Source for Binary<'_> {
    fn scalar(&mut self, ty: Scalar) -> Result<Num, IoError> {
        let n = ty.size();
        let big = self.big;
        let Some(b) = self.bytes.get(self.pos..self.pos + n) else {
            return Err(self.truncated(format!("the data ends inside a {}", ty.name())));
        };
        self.pos += n;
        macro_rules! get {
            ($t:ty) => {{
                let a = b.try_into().expect("slice of the type's size");
                if big {
                    <$t>::from_be_bytes(a)
                } else {
                    <$t>::from_le_bytes(a)
                }
            }};
        }
        Ok(match ty {
            Scalar::I8 => Num::I(b[0] as i8 as i64),
            Scalar::U8 => Num::I(b[0] as i64),
            Scalar::I16 => Num::I(get!(i16) as i64),
            Scalar::U16 => Num::I(get!(u16) as i64),
            Scalar::I32 => Num::I(get!(i32) as i64),
            Scalar::U32 => Num::I(get!(u32) as i64),
            Scalar::F32 => Num::F(get!(f32) as f64),
            Scalar::F64 => Num::F(get!(f64)),
        })
    }

    fn skip(&mut self, ty: Scalar, n: u64) -> Result<(), IoError> {
        self.room(ty, n)?;
        self.pos += n as usize * ty.size();
        Ok(())
    }

    fn room(&self, ty: Scalar, n: u64) -> Result<(), IoError> {
        match n.checked_mul(ty.size() as u64) {
            Some(b) if b <= self.remaining() as u64 => Ok(()),
            _ => Err(self.truncated(format!(
                "a list of {n} {} values does not fit in the {} bytes that remain",
                ty.name(),
                self.remaining()
            ))),
        }
    }

    fn error(&self, message: String) -> IoError {
        parse_error(
            0,
            format!("{message} (at byte offset {})", self.base + self.pos),
        )
    }

    fn remaining(&self) -> usize {
        self.bytes.len() - self.pos
    }

    fn min_bytes(&self, el: &Element) -> usize {
        el.props
            .iter()
            .map(|p| match p.kind {
                Kind::Scalar(t) => t.size(),
                Kind::List { count, .. } => count.size(),
            })
            .sum()
    }
}

/// What a property feeds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Role {
    Coord(usize),
    Color(usize),
    Attr(usize),
    Indices,
    Skip,
}

fn color_channel(name: &str) -> Option<usize> {
    match name {
        "red" | "diffuse_red" => Some(0),
        "green" | "diffuse_green" => Some(1),
        "blue" | "diffuse_blue" => Some(2),
        _ => None,
    }
}

/// Assigns roles; `vertex` says whether this is the vertex element (else the face element).
fn roles(el: &Element, vertex: bool) -> (Vec<Role>, Vec<Attribute>) {
    let mut roles = Vec::with_capacity(el.props.len());
    let mut attrs = Vec::new();
    let mut seen_coord = [false; 3];
    let mut seen_color = [false; 3];
    let mut seen_indices = false;
    for p in &el.props {
        let role = match p.kind {
            Kind::List { .. } => {
                if !vertex
                    && !seen_indices
                    && (p.name == "vertex_indices" || p.name == "vertex_index")
                {
                    seen_indices = true;
                    Role::Indices
                } else {
                    Role::Skip
                }
            }
            Kind::Scalar(_) => {
                let coord = match p.name.as_str() {
                    "x" if vertex => Some(0),
                    "y" if vertex => Some(1),
                    "z" if vertex => Some(2),
                    _ => None,
                };
                match (coord, color_channel(&p.name)) {
                    (Some(c), _) if !seen_coord[c] => {
                        seen_coord[c] = true;
                        Role::Coord(c)
                    }
                    (_, Some(c)) if !seen_color[c] => {
                        seen_color[c] = true;
                        Role::Color(c)
                    }
                    _ => {
                        attrs.push(Attribute::new(p.name.clone(), Vec::new()));
                        Role::Attr(attrs.len() - 1)
                    }
                }
            }
        };
        roles.push(role);
    }
    // colours only when all three channels are present; otherwise they are attributes
    if seen_color != [true; 3] {
        for (r, p) in roles.iter_mut().zip(&el.props) {
            if let Role::Color(_) = r {
                attrs.push(Attribute::new(p.name.clone(), Vec::new()));
                *r = Role::Attr(attrs.len() - 1);
            }
        }
    }
    (roles, attrs)
}

fn color_u8(ty: Scalar, v: Num) -> u8 {
    match v {
        Num::I(i) => i.clamp(0, 255) as u8,
        Num::F(x) if ty.is_float() => (x.clamp(0.0, 1.0) * 255.0).round() as u8,
        Num::F(x) => x.clamp(0.0, 255.0) as u8,
    }
}

fn read_count<S: Source>(src: &mut S, ty: Scalar) -> Result<u64, IoError> {
    match src.scalar(ty)? {
        Num::I(n) if n >= 0 => Ok(n as u64),
        Num::I(n) => Err(src.error(format!("negative list length {n}"))),
        Num::F(_) => Err(src.error("a list length must be an integer".into())),
    }
}

fn read_body<S: Source>(src: &mut S, header: &Header) -> Result<MeshData, IoError> {
    let mut mesh = MeshData::empty();
    let mut have_vertex = false;
    let mut have_face = false;
    let n_declared = header
        .elements
        .iter()
        .find(|e| e.name == "vertex")
        .map_or(0, |e| usize::try_from(e.count).unwrap_or(usize::MAX));
    let mut corners = Vec::new();
    for el in &header.elements {
        let is_vertex = el.name == "vertex" && !have_vertex;
        let is_face = el.name == "face" && !have_face;
        let (roles, mut attrs) = roles(el, is_vertex);
        if is_vertex {
            for (c, axis) in ["x", "y", "z"].iter().enumerate() {
                if !roles.contains(&Role::Coord(c)) {
                    return Err(parse_error(
                        el.line,
                        format!("the vertex element has no property {axis}"),
                    ));
                }
            }
        }
        if is_face {
            if !roles.contains(&Role::Indices) {
                return Err(parse_error(
                    el.line,
                    "the face element has no list vertex_indices".into(),
                ));
            }
            for (prop, &role) in el.props.iter().zip(&roles) {
                if let (Role::Indices, Kind::List { item, .. }) = (role, prop.kind) {
                    if item.is_float() {
                        return Err(unsupported(format!("{} vertex indices", item.name())));
                    }
                }
            }
        }
        if el.props.is_empty() || el.count == 0 {
            // nothing to read (and no loop over a count without input)
            continue;
        }
        let min = src.min_bytes(el).max(1);
        let fits = match el.count.checked_mul(min as u64) {
            Some(need) => need <= src.remaining() as u64 + 1,
            None => false,
        };
        if !fits {
            return Err(IoError::Truncated {
                format: FORMAT,
                message: format!(
                    "element `{}` declares {} items of at least {min} bytes each, but only {} bytes remain",
                    el.name,
                    el.count,
                    src.remaining()
                ),
            });
        }
        let reserve = bounded(el.count, src.remaining(), min);
        if is_vertex {
            have_vertex = true;
            let has_color = roles.iter().any(|r| matches!(r, Role::Color(_)));
            let mut colors = Vec::new();
            mesh.positions.reserve(reserve);
            if has_color {
                colors.reserve(reserve);
            }
            for a in &mut attrs {
                a.values.reserve(reserve);
            }
            for _ in 0..el.count {
                let mut p = [0.0; 3];
                let mut c = [0u8; 3];
                for (prop, &role) in el.props.iter().zip(&roles) {
                    read_property(src, prop, role, &mut p, &mut c, &mut attrs, None)?;
                }
                mesh.positions.push(p);
                if has_color {
                    colors.push(c);
                }
            }
            if has_color {
                mesh.vertex_colors = Some(colors);
            }
            mesh.vertex_attributes = attrs;
        } else if is_face {
            have_face = true;
            let has_color = roles.iter().any(|r| matches!(r, Role::Color(_)));
            let mut colors = Vec::new();
            mesh.faces = crate::FaceList::with_capacity(
                reserve,
                bounded(el.count.saturating_mul(3), src.remaining(), 1),
            );
            if has_color {
                colors.reserve(reserve);
            }
            for a in &mut attrs {
                a.values.reserve(reserve);
            }
            for f in 0..el.count {
                let mut c = [0u8; 3];
                corners.clear();
                let mut face = FaceCtx {
                    face: f as usize,
                    n_vertices: n_declared,
                    corners: &mut corners,
                };
                for (prop, &role) in el.props.iter().zip(&roles) {
                    read_property(
                        src,
                        prop,
                        role,
                        &mut [0.0; 3],
                        &mut c,
                        &mut attrs,
                        Some(&mut face),
                    )?;
                }
                mesh.faces.push(&corners);
                if has_color {
                    colors.push(c);
                }
            }
            if has_color {
                mesh.face_colors = Some(colors);
            }
            mesh.face_attributes = attrs;
        } else {
            for _ in 0..el.count {
                for prop in &el.props {
                    match prop.kind {
                        Kind::Scalar(t) => src.skip(t, 1)?,
                        Kind::List { count, item } => {
                            let n = read_count(src, count)?;
                            src.skip(item, n)?;
                        }
                    }
                }
            }
        }
    }
    Ok(mesh)
}

struct FaceCtx<'a> {
    face: usize,
    n_vertices: usize,
    corners: &'a mut Vec<u32>,
}

fn read_property<S: Source>(
    src: &mut S,
    prop: &Property,
    role: Role,
    p: &mut [f64; 3],
    c: &mut [u8; 3],
    attrs: &mut [Attribute],
    face: Option<&mut FaceCtx<'_>>,
) -> Result<(), IoError> {
    match (prop.kind, role) {
        (Kind::Scalar(t), Role::Coord(k)) => p[k] = src.scalar(t)?.f64(),
        (Kind::Scalar(t), Role::Color(k)) => c[k] = color_u8(t, src.scalar(t)?),
        (Kind::Scalar(t), Role::Attr(k)) => attrs[k].values.push(src.scalar(t)?.f64()),
        (Kind::Scalar(t), _) => src.skip(t, 1)?,
        (Kind::List { count, item }, Role::Indices) => {
            let n = read_count(src, count)?;
            let Some(fc) = face else {
                return src.skip(item, n);
            };
            if n < 3 {
                return Err(src.error(format!(
                    "face {} has {n} vertices; at least 3 are needed",
                    fc.face
                )));
            }
            src.room(item, n)?;
            for _ in 0..n {
                let v = match src.scalar(item)? {
                    Num::I(v) if v >= 0 => v as u64,
                    Num::I(v) => {
                        return Err(
                            src.error(format!("face {} has the negative index {v}", fc.face))
                        );
                    }
                    Num::F(_) => return Err(src.error("a vertex index must be an integer".into())),
                };
                fc.corners.push(index_u32(fc.face, v, fc.n_vertices)?);
            }
        }
        (Kind::List { count, item }, _) => {
            let n = read_count(src, count)?;
            src.skip(item, n)?;
        }
    }
    Ok(())
}

/// Parses a PLY file (see the [module documentation](self)).
///
/// # Errors
/// [`IoError::Parse`] for a malformed header or value (with its line; line 0 and the byte
/// offset in binary data), a face of fewer than 3 vertices, a negative index, content after
/// the last element; [`IoError::Truncated`] when the data is shorter than the header
/// declares; [`IoError::Unsupported`] for an unknown type or format; [`IoError::Complex`]
/// from [`MeshData::validate`].
pub fn read(bytes: &[u8]) -> Result<MeshData, IoError> {
    let header = parse_header(bytes)?;
    let body = &bytes[header.body_start..];
    let mesh = match header.encoding {
        Encoding::Ascii => {
            let mut src = Ascii {
                tokens: Tokens::new(body, header.body_line, None, FORMAT),
                line: header.body_line,
            };
            let mesh = read_body(&mut src, &header)?;
            if !src.tokens.at_end() {
                let line = src.tokens.peek_line();
                return Err(parse_error(line, "content after the last element".into()));
            }
            mesh
        }
        Encoding::Binary { big } => {
            let mut src = Binary {
                bytes: body,
                pos: 0,
                base: header.body_start,
                big,
            };
            let mesh = read_body(&mut src, &header)?;
            let rest = &body[src.pos..];
            if !rest.iter().all(|&b| b == 0 || super::text::is_space(b)) {
                return Err(parse_error(
                    0,
                    format!(
                        "{} bytes after the last element (at byte offset {})",
                        rest.len(),
                        header.body_start + src.pos
                    ),
                ));
            }
            mesh
        }
    };
    mesh.validate()?;
    Ok(mesh)
}

fn check_names(attrs: &[Attribute], reserved: &[&str], what: &str) -> Result<(), IoError> {
    for (i, a) in attrs.iter().enumerate() {
        let bad = if a.name.is_empty() || a.name.bytes().any(|b| !b.is_ascii_graphic()) {
            Some("must be a non-empty word of printable ASCII")
        } else if reserved.contains(&a.name.as_str()) || color_channel(&a.name).is_some() {
            Some("is reserved")
        } else if attrs[..i].iter().any(|b| b.name == a.name) {
            Some("is repeated")
        } else {
            None
        };
        if let Some(why) = bad {
            return Err(unsupported(format!(
                "{what} attribute name {:?} {why}",
                a.name
            )));
        }
    }
    Ok(())
}

/// Writes `mesh` as PLY in the given encoding (see the [module documentation](self)).
///
/// # Errors
/// [`MeshData::validate`]'s errors; [`IoError::Unsupported`] for an attribute name that is
/// empty, contains whitespace or non-ASCII, is repeated, or is reserved (`x`, `y`, `z`,
/// `red`, `green`, `blue`, `diffuse_*`, `vertex_indices`, `vertex_index`); [`IoError::Io`]
/// (with an empty path) when writing fails.
pub fn write(w: &mut dyn Write, mesh: &MeshData, format: PlyFormat) -> Result<(), IoError> {
    mesh.validate()?;
    check_names(&mesh.vertex_attributes, &["x", "y", "z"], "vertex")?;
    check_names(
        &mesh.face_attributes,
        &["vertex_indices", "vertex_index"],
        "face",
    )?;
    write_inner(w, mesh, format).map_err(write_err)
}

fn write_inner(w: &mut dyn Write, mesh: &MeshData, format: PlyFormat) -> std::io::Result<()> {
    let mut w = BufWriter::new(w);
    let max_len = mesh.faces.iter().map(|f| f.len()).max().unwrap_or(0);
    let count_ty = if max_len <= 255 { "uchar" } else { "int" };
    let index_ty = if mesh.faces.max_vertex_bound() <= i32::MAX as usize {
        "int"
    } else {
        "uint"
    };
    let fmt = match format {
        PlyFormat::Ascii => "ascii",
        PlyFormat::BinaryLittleEndian => "binary_little_endian",
        PlyFormat::BinaryBigEndian => "binary_big_endian",
    };
    writeln!(
        w,
        "ply\nformat {fmt} 1.0\ncomment written by stokes-complex"
    )?;
    writeln!(w, "element vertex {}", mesh.positions.len())?;
    writeln!(w, "property double x\nproperty double y\nproperty double z")?;
    if mesh.vertex_colors.is_some() {
        writeln!(
            w,
            "property uchar red\nproperty uchar green\nproperty uchar blue"
        )?;
    }
    for a in &mesh.vertex_attributes {
        writeln!(w, "property double {}", a.name)?;
    }
    writeln!(w, "element face {}", mesh.faces.len())?;
    writeln!(w, "property list {count_ty} {index_ty} vertex_indices")?;
    if mesh.face_colors.is_some() {
        writeln!(
            w,
            "property uchar red\nproperty uchar green\nproperty uchar blue"
        )?;
    }
    for a in &mesh.face_attributes {
        writeln!(w, "property double {}", a.name)?;
    }
    writeln!(w, "end_header")?;
    match format {
        PlyFormat::Ascii => {
            for (i, p) in mesh.positions.iter().enumerate() {
                write!(w, "{:?} {:?} {:?}", p[0], p[1], p[2])?;
                if let Some(c) = &mesh.vertex_colors {
                    write!(w, " {} {} {}", c[i][0], c[i][1], c[i][2])?;
                }
                for a in &mesh.vertex_attributes {
                    write!(w, " {:?}", a.values[i])?;
                }
                writeln!(w)?;
            }
            for (f, face) in mesh.faces.iter().enumerate() {
                let color = mesh.face_colors.as_ref().map(|c| c[f]);
                super::text::write_face_record(&mut w, face, color)?;
                for a in &mesh.face_attributes {
                    write!(w, " {:?}", a.values[f])?;
                }
                writeln!(w)?;
            }
        }
        PlyFormat::BinaryLittleEndian | PlyFormat::BinaryBigEndian => {
            let big = format == PlyFormat::BinaryBigEndian;
            let f64b = |x: f64| {
                if big {
                    x.to_be_bytes()
                } else {
                    x.to_le_bytes()
                }
            };
            let u32b = |x: u32| {
                if big {
                    x.to_be_bytes()
                } else {
                    x.to_le_bytes()
                }
            };
            for (i, p) in mesh.positions.iter().enumerate() {
                for x in p {
                    w.write_all(&f64b(*x))?;
                }
                if let Some(c) = &mesh.vertex_colors {
                    w.write_all(&c[i])?;
                }
                for a in &mesh.vertex_attributes {
                    w.write_all(&f64b(a.values[i]))?;
                }
            }
            for (f, face) in mesh.faces.iter().enumerate() {
                if max_len <= 255 {
                    w.write_all(&[face.len() as u8])?;
                } else {
                    w.write_all(&u32b(face.len() as u32))?;
                }
                for &v in face {
                    w.write_all(&u32b(v))?;
                }
                if let Some(c) = &mesh.face_colors {
                    w.write_all(&c[f])?;
                }
                for a in &mesh.face_attributes {
                    w.write_all(&f64b(a.values[f]))?;
                }
            }
        }
    }
    w.flush()
}

#[cfg(test)]
mod tests {
    use super::super::testutil::*;
    use super::*;
    use crate::{ComplexError, FaceList};
    use proptest::prelude::*;

    fn written(m: &MeshData, f: PlyFormat) -> Vec<u8> {
        let mut out = Vec::new();
        write(&mut out, m, f).unwrap();
        out
    }

    const ALL: [PlyFormat; 3] = [
        PlyFormat::Ascii,
        PlyFormat::BinaryLittleEndian,
        PlyFormat::BinaryBigEndian,
    ];

    #[test]
    fn round_trip_is_bit_exact() {
        for f in ALL {
            for m in [sample(), sample_decorated()] {
                let back = read(&written(&m, f)).unwrap();
                assert_same(&back, &m);
                assert_eq!(back.unreferenced_vertices(), vec![4]);
            }
        }
        // a face with more than 255 vertices, and special attribute values
        let n = 300;
        let positions: Vec<[f64; 3]> = (0..n)
            .map(|i| {
                let t = i as f64 / n as f64 * std::f64::consts::TAU;
                [t.cos(), t.sin(), 0.0]
            })
            .collect();
        let mut m = MeshData::new(
            positions,
            FaceList::from_polygons(&[(0..n as u32).collect::<Vec<_>>()]),
        );
        m.face_attributes.push(Attribute::new("w", vec![f64::NAN]));
        m.vertex_attributes.push(Attribute::new(
            "q",
            (0..n)
                .map(|i| if i % 2 == 0 { f64::INFINITY } else { -1e-310 })
                .collect(),
        ));
        for f in ALL {
            let bytes = written(&m, f);
            assert!(
                String::from_utf8_lossy(&bytes).contains("property list int int vertex_indices")
            );
            let back = read(&bytes).unwrap();
            assert_positions(&back, &m);
            assert_faces(&back, &m);
            assert!(back.face_attributes[0].values[0].is_nan());
            assert_eq!(back.vertex_attributes, m.vertex_attributes);
        }
    }

    #[test]
    fn writer_refuses_bad_attribute_names() {
        for name in ["", "a b", "x", "red", "vertex_indices", "é"] {
            let mut m = sample();
            m.vertex_attributes.push(Attribute::new(name, vec![0.0; 7]));
            m.face_attributes.push(Attribute::new(name, vec![0.0; 4]));
            assert!(
                matches!(
                    write(&mut Vec::new(), &m, PlyFormat::Ascii),
                    Err(IoError::Unsupported { .. })
                ),
                "{name:?}"
            );
        }
        let mut m = sample();
        m.vertex_attributes.push(Attribute::new("q", vec![0.0; 7]));
        m.vertex_attributes.push(Attribute::new("q", vec![0.0; 7]));
        assert!(matches!(
            write(&mut Vec::new(), &m, PlyFormat::Ascii),
            Err(IoError::Unsupported { .. })
        ));
    }

    const HAND_ASCII: &str = "ply\r\n\
        format ascii 1.0\r\n\
        comment made by hand\r\n\
        obj_info some info\r\n\
        element vertex 4\r\n\
        property float32 x\r\n\
        property float y\r\n\
        property double z\r\n\
        property uint8 red\r\n\
        property uchar green\r\n\
        property uchar blue\r\n\
        property float nx\r\n\
        property list uchar float texcoord\r\n\
        element material 2\r\n\
        property list int int names\r\n\
        property short id\r\n\
        element face 2\r\n\
        property list uint8 int32 vertex_index\r\n\
        property int16 quality\r\n\
        element edge 1\r\n\
        property int vertex1\r\n\
        property int32 vertex2\r\n\
        end_header\r\n\
        0 0 0.1 255 0 0 1.5 2 0.5 0.5\r\n\
        1 0 0 0 255 0 -1 0\r\n\
        1 1 0 0 0 255 0 1 7\r\n\
        0 1 0 10 20 30 0 0\r\n\
        3 1 2 3 -4\r\n\
        0 9\r\n\
        3 0 1 2 -7\r\n\
        4 0 2 3 1 12\r\n\
        0 3\r\n";

    #[test]
    fn reads_hand_written_ascii() {
        let m = read(HAND_ASCII.as_bytes()).unwrap();
        assert_eq!(
            m.positions,
            vec![
                [0.0, 0.0, 0.1],
                [1.0, 0.0, 0.0],
                [1.0, 1.0, 0.0],
                [0.0, 1.0, 0.0]
            ]
        );
        assert_eq!(
            m.vertex_colors,
            Some(vec![[255, 0, 0], [0, 255, 0], [0, 0, 255], [10, 20, 30]])
        );
        assert_eq!(
            m.vertex_attributes,
            vec![Attribute::new("nx", vec![1.5, -1.0, 0.0, 0.0])]
        );
        let f: Vec<&[u32]> = m.faces.iter().collect();
        assert_eq!(f, vec![&[0u32, 1, 2][..], &[0, 2, 3, 1]]);
        assert_eq!(
            m.face_attributes,
            vec![Attribute::new("quality", vec![-7.0, 12.0])]
        );
        assert_eq!(m.face_colors, None);
        check_cuts(read, HAND_ASCII.as_bytes(), true);
    }

    /// A binary file with uncommon types: int16 and float32 coordinates, float colours, a
    /// uint16/uint32 face list, an extra element with a list.
    fn hand_binary(big: bool) -> Vec<u8> {
        let enc = if big {
            "binary_big_endian"
        } else {
            "binary_little_endian"
        };
        let mut b = format!(
            "ply\nformat {enc} 1.0\ncomment x\nelement vertex 3\nproperty int16 x\n\
             property float32 y\nproperty char z\nproperty float red\nproperty float green\n\
             property float blue\nproperty uint confidence\nelement extra 2\n\
             property list ushort double stuff\nelement face 1\n\
             property list ushort uint vertex_indices\nproperty uchar red\n\
             property uchar green\nproperty uchar blue\nend_header\n"
        )
        .into_bytes();
        macro_rules! put {
            ($v:expr) => {
                if big {
                    b.extend_from_slice(&$v.to_be_bytes())
                } else {
                    b.extend_from_slice(&$v.to_le_bytes())
                }
            };
        }
        for (i, (x, y, z)) in [(-3i16, 0.25f32, -1i8), (7, 1.5, 0), (0, -2.0, 127)]
            .into_iter()
            .enumerate()
        {
            put!(x);
            put!(y);
            put!(z);
            put!(1.0f32);
            put!(0.5f32);
            put!(0.0f32);
            put!(i as u32 * 1000);
        }
        put!(2u16);
        put!(1.0f64);
        put!(2.0f64);
        put!(0u16);
        put!(3u16);
        for v in [2u32, 0, 1] {
            put!(v);
        }
        b.extend_from_slice(&[9, 8, 7]);
        b
    }

    #[test]
    fn reads_hand_written_binary() {
        for big in [false, true] {
            let bytes = hand_binary(big);
            let m = read(&bytes).unwrap();
            assert_eq!(
                m.positions,
                vec![[-3.0, 0.25, -1.0], [7.0, 1.5, 0.0], [0.0, -2.0, 127.0]]
            );
            assert_eq!(m.vertex_colors, Some(vec![[255, 128, 0]; 3]));
            assert_eq!(
                m.vertex_attributes,
                vec![Attribute::new("confidence", vec![0.0, 1000.0, 2000.0])]
            );
            assert_eq!(m.faces.face(0), &[2, 0, 1]);
            assert_eq!(m.face_colors, Some(vec![[9, 8, 7]]));
            check_cuts(read, &bytes, true);
            // trailing NUL or newline bytes are tolerated, anything else is not
            let mut t = bytes.clone();
            t.extend_from_slice(b"\0\n");
            assert!(read(&t).is_ok());
            t.push(b'x');
            assert!(matches!(read(&t), Err(IoError::Parse { line: 0, .. })));
        }
    }

    fn err(bytes: &[u8]) -> IoError {
        match read(bytes) {
            Ok(m) => panic!("accepted: {m:?}"),
            Err(e) => e,
        }
    }

    fn ascii_file(body: &str) -> String {
        format!(
            "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n\
             property float z\nelement face 1\nproperty list uchar int vertex_indices\n\
             end_header\n{body}"
        )
    }

    #[test]
    fn rejects_malformed_input() {
        let ok = ascii_file("0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
        assert!(read(ok.as_bytes()).is_ok());
        let line = |e: IoError| match e {
            IoError::Parse { line, .. } => line,
            e => panic!("expected a parse error, got {e:?}"),
        };
        assert_eq!(
            line(err(
                ascii_file("0 0 0\n1 zero 0\n0 1 0\n3 0 1 2\n").as_bytes()
            )),
            11
        );
        assert_eq!(
            line(err(ascii_file("0 0 0\n1 0 0\n0 1 0\n2 0 1\n").as_bytes())),
            13
        );
        assert_eq!(
            line(err(ascii_file("0 0 0\n1 0 0\n0 1 0\n3 0 -1 2\n").as_bytes())),
            13
        );
        assert_eq!(
            line(err(
                ascii_file("0 0 0\n1 0 0\n0 1 0\n300 0 1 2\n").as_bytes()
            )),
            13
        );
        assert_eq!(
            line(err(
                ascii_file("0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n5\n").as_bytes()
            )),
            14
        );
        assert_eq!(
            line(err(
                b"ply\nformat ascii 1.0\nelement vertex x\nend_header\n"
            )),
            3
        );
        assert_eq!(
            line(err(
                b"ply\nformat ascii 1.0\nproperty float x\nend_header\n"
            )),
            3
        );
        assert_eq!(line(err(b"ply\nformat ascii 1.0\nbogus\nend_header\n")), 3);
        assert_eq!(line(err(b"ply\nelement vertex 0\nend_header\n")), 3);
        assert_eq!(line(err(b"PLY\nformat ascii 1.0\nend_header\n")), 1);
        assert_eq!(
            line(err(
                b"ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nend_header\n1\n"
            )),
            3
        );
        assert!(matches!(err(b""), IoError::Truncated { .. }));
        assert!(matches!(
            err(b"ply\nformat ascii 1.0\nelement vertex 3\n"),
            IoError::Truncated { .. }
        ));
        assert!(matches!(
            err(ascii_file("0 0 0\n1 0 0\n0 1 0\n3 0 1").as_bytes()),
            IoError::Truncated { .. }
        ));
        for bad in ["format binary_middle_endian 1.0", "format ascii 2.0"] {
            let f = format!("ply\n{bad}\nend_header\n");
            assert!(
                matches!(err(f.as_bytes()), IoError::Unsupported { .. }),
                "{bad}"
            );
        }
        for bad in [
            "property int64 x",
            "property list float int vertex_indices",
            "property half x",
        ] {
            let f = format!("ply\nformat ascii 1.0\nelement vertex 1\n{bad}\nend_header\n");
            assert!(
                matches!(err(f.as_bytes()), IoError::Unsupported { .. }),
                "{bad}"
            );
        }
        let f = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n\
             property float z\nelement face 1\nproperty list uchar float vertex_indices\n\
             end_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
        assert!(matches!(err(f.as_bytes()), IoError::Unsupported { .. }));
        // validation
        assert_eq!(
            match err(ascii_file("0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n").as_bytes()) {
                IoError::Complex(e) => e,
                e => panic!("{e:?}"),
            },
            ComplexError::IndexOutOfRange {
                cell: 0,
                vertex: 3,
                n_vertices: 3
            }
        );
        assert!(matches!(
            err(ascii_file("0 0 0\n1 nan 0\n0 1 0\n3 0 1 2\n").as_bytes()),
            IoError::Complex(ComplexError::NonFiniteCoordinate { vertex: 1 })
        ));
        let mut nan = written(&sample(), PlyFormat::BinaryLittleEndian);
        let at = nan.windows(10).position(|w| w == b"end_header").unwrap() + 11 + 8 * 4;
        nan[at..at + 8].copy_from_slice(&f64::NAN.to_le_bytes());
        assert!(matches!(
            err(&nan),
            IoError::Complex(ComplexError::NonFiniteCoordinate { vertex: 1 })
        ));
        assert!(matches!(
            err(b"ply\nformat ascii 1.0\nelement vertex 0\nproperty float x\nproperty float y\nproperty float z\nend_header\n"),
            IoError::Complex(ComplexError::Empty)
        ));
        // binary: a face with too few vertices names the face and the byte offset
        let mut b = written(&sample(), PlyFormat::BinaryLittleEndian);
        let at = b.windows(10).position(|w| w == b"end_header").unwrap() + 11 + 7 * 24;
        b[at] = 2;
        match err(&b) {
            IoError::Parse {
                line: 0, message, ..
            } => {
                assert!(
                    message.contains("face 0") && message.contains("byte offset"),
                    "{message}"
                )
            }
            e => panic!("{e:?}"),
        }
    }

    #[test]
    fn huge_counts_fail_fast() {
        let headers = [
            "format ascii 1.0\nelement vertex 1000000000000\nproperty float x\nproperty float y\nproperty float z",
            "format binary_little_endian 1.0\nelement vertex 1000000000000\nproperty float x\nproperty float y\nproperty float z",
            "format binary_little_endian 1.0\nelement vertex 18446744073709551615\nproperty double x\nproperty double y\nproperty double z",
            "format binary_big_endian 1.0\nelement stuff 1000000000000\nproperty list uint uchar a",
            "format ascii 1.0\nelement stuff 1000000000000\nproperty list uint uchar a",
            "format ascii 1.0\nelement empty 1000000000000000\nelement vertex 1000000000\nproperty float x\nproperty float y\nproperty float z",
        ];
        for h in headers {
            let mut f = format!("ply\n{h}\nend_header\n").into_bytes();
            f.resize(200, b'1');
            let start = std::time::Instant::now();
            let e = err(&f);
            assert!(matches!(e, IoError::Truncated { .. }), "{h}: {e:?}");
            assert!(start.elapsed().as_secs() < 1);
        }
        // a list length far beyond the data, in binary and ascii
        let mut f = b"ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nelement face 1\nproperty list uint int vertex_indices\nend_header\n".to_vec();
        f.extend_from_slice(&[0u8; 36]);
        f.extend_from_slice(&u32::MAX.to_le_bytes());
        f.extend_from_slice(&[0u8; 12]);
        assert!(matches!(err(&f), IoError::Truncated { .. }));
        let f = ascii_file("0 0 0\n1 0 0\n0 1 0\n255 0 1 2\n");
        assert!(matches!(err(f.as_bytes()), IoError::Truncated { .. }));
    }

    const VOCAB: &[&str] = &[
        "0",
        "1",
        "2",
        "3",
        "-1",
        "255",
        "256",
        "4294967295",
        "1e400",
        "nan",
        "0.5",
        "x",
        "\n",
        "99999999999999999999",
    ];

    fn header_for_soup() -> Vec<u8> {
        let mut f = ascii_file("").into_bytes();
        let at = f.windows(10).position(|w| w == b"end_header").unwrap();
        f.splice(
            at..at,
            b"element edge 2\nproperty list uchar int v\n"
                .iter()
                .copied(),
        );
        f
    }

    proptest! {
        #![proptest_config(fuzz_config(3000))]

        #[test]
        fn random_bytes_never_panic(bytes in proptest::collection::vec(any::<u8>(), 0..400)) {
            let _ = read(&bytes);
        }

        #[test]
        fn random_binary_bodies_never_panic(body in proptest::collection::vec(any::<u8>(), 0..200)) {
            let mut f = hand_binary(false);
            let at = f.windows(10).position(|w| w == b"end_header").unwrap() + 11;
            f.truncate(at);
            f.extend_from_slice(&body);
            let _ = read(&f);
        }

        #[test]
        fn random_ascii_bodies_never_panic(body in token_soup(VOCAB, 40)) {
            let mut f = header_for_soup();
            f.extend_from_slice(&body);
            let _ = read(&f);
        }

        #[test]
        fn mutated_binary_never_panics(bytes in mutations(hand_binary(true), 6)) {
            let _ = read(&bytes);
        }

        #[test]
        fn mutated_ascii_never_panics(bytes in mutations(HAND_ASCII.as_bytes().to_vec(), 6)) {
            let _ = read(&bytes);
        }
    }
}
