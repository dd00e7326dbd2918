//! PLY (Stanford polygon files): ASCII, binary little and big endian. Written here rather than
//! with `ply-rs` 0.1.3: it reads into a map per element instance, 21× our time on a binary
//! bunny (248.5 vs 11.5 ms to our welded mesh) and 3.5× on ASCII, and its errors say no place
//! ("Couldn't find a list element at index 1 … failed to fill whole buffer").
//!
//! Read: the `vertex` element's `x y z`, normals (`nx ny nz`), colours (`red green blue`, as
//! bytes, shorts or floats) and UVs (`u v`, `s t`, `texture_u texture_v`…); the `face`
//! element's `vertex_indices` (or `vertex_index`) lists, fanned like OBJ polygons, and MeshLab's
//! per-corner `texcoord` lists; other elements and properties are skipped (with a warning).
//! Errors: header lines by line number; ASCII data by line; binary data by byte offset.

use super::builder::Builder;
use super::{mirrors, placed_normal, placed_positions, text_lines, truncated};
use crate::error::{Error, Result};
use crate::mesh::Mesh;
use crate::progress::{Progress, ProgressStage};
use glam::{DMat4, Vec3};
use std::fmt::Write as _;

#[derive(Debug, Clone, Copy, PartialEq)]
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
    fn parse(name: &str) -> Option<Scalar> {
        Some(match name {
            "char" | "int8" => Scalar::I8,
            "uchar" | "uint8" => Scalar::U8,
            "short" | "int16" => Scalar::I16,
            "ushort" | "uint16" => Scalar::U16,
            "int" | "int32" => Scalar::I32,
            "uint" | "uint32" => Scalar::U32,
            "float" | "float32" => Scalar::F32,
            "double" | "float64" => Scalar::F64,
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

    /// The value as a colour channel in 0..1: integers by their type's full range.
    fn unit(self, v: f64) -> f64 {
        match self {
            Scalar::U8 => v / 255.0,
            Scalar::U16 => v / 65535.0,
            Scalar::I8 => v / 127.0,
            Scalar::I16 => v / 32767.0,
            _ => v,
        }
    }
}

#[derive(Debug, Clone)]
struct Property {
    name: String,
    /// `Some(count type)` for a list.
    list: Option<Scalar>,
    item: Scalar,
}

#[derive(Debug, Clone)]
struct Element {
    name: String,
    count: usize,
    properties: Vec<Property>,
    line: usize,
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Encoding {
    Ascii,
    Little,
    Big,
}

struct Header {
    encoding: Encoding,
    elements: Vec<Element>,
    /// Byte offset of the data.
    body: usize,
    /// Line number of the first data line (ASCII).
    body_line: usize,
}

fn header(bytes: &[u8]) -> Result<Header> {
    // The header is ASCII text ending in `end_header`; binary data follows it directly.
    let end = find(bytes, b"end_header").ok_or_else(|| Error::at(1, "PLY header has no 'end_header' line"))?;
    let mut body = end + "end_header".len();
    match bytes.get(body..) {
        Some([b'\r', b'\n', ..]) => body += 2,
        Some([b'\n' | b'\r', ..]) => body += 1,
        _ => {}
    }
    let text = String::from_utf8_lossy(&bytes[..end]);
    let mut encoding = None;
    let mut elements: Vec<Element> = Vec::new();
    let mut last_line = 1;
    for (line, _, raw) in text_lines(&text) {
        last_line = line;
        let words: Vec<&str> = raw.split_whitespace().collect();
        match words.as_slice() {
            [] => {}
            ["ply"] if line == 1 => {}
            _ if line == 1 => return Err(Error::at(1, "not a PLY file: the first line is not 'ply'")),
            ["format", kind, _version] => {
                encoding = Some(match *kind {
                    "ascii" => Encoding::Ascii,
                    "binary_little_endian" => Encoding::Little,
                    "binary_big_endian" => Encoding::Big,
                    other => return Err(Error::at(line, format!("unknown PLY format '{}'", short(other)))),
                })
            }
            ["comment", ..] | ["obj_info", ..] => {}
            ["element", name, count] => {
                let count = count
                    .parse::<usize>()
                    .map_err(|_| Error::at(line, format!("element count '{}' is not a number", short(count))))?;
                elements.push(Element { name: name.to_string(), count, properties: Vec::new(), line });
            }
            ["property", rest @ ..] => {
                let Some(element) = elements.last_mut() else {
                    return Err(Error::at(line, "'property' before any 'element'"));
                };
                let ty = |t: &str| {
                    Scalar::parse(t).ok_or_else(|| Error::at(line, format!("unknown property type '{}'", short(t))))
                };
                let p = match rest {
                    ["list", count, item, name] => {
                        let count = ty(count)?;
                        if matches!(count, Scalar::F32 | Scalar::F64) {
                            return Err(Error::at(line, "a list count must be an integer type"));
                        }
                        Property { name: name.to_string(), list: Some(count), item: ty(item)? }
                    }
                    [item, name] => Property { name: name.to_string(), list: None, item: ty(item)? },
                    _ => {
                        return Err(Error::at(line, "expected 'property TYPE NAME' or 'property list COUNT ITEM NAME'"))
                    }
                };
                element.properties.push(p);
            }
            _ => return Err(Error::at(line, format!("unexpected PLY header line '{}'", short(raw.trim())))),
        }
    }
    let encoding = encoding.ok_or_else(|| Error::at(last_line, "PLY header has no 'format' line"))?;
    Ok(Header { encoding, elements, body, body_line: last_line + 2 })
}

fn find(hay: &[u8], needle: &[u8]) -> Option<usize> {
    hay.windows(needle.len()).position(|w| w == needle)
}

fn short(s: &str) -> String {
    s.chars().take(32).collect()
}

/// Where a value came from, for errors: a line (ASCII) or a byte offset (binary).
#[derive(Clone, Copy)]
enum At {
    Line(usize),
    Offset(usize),
}

impl At {
    fn error(self, message: impl Into<String>) -> Error {
        match self {
            At::Line(l) => Error::at(l, message),
            At::Offset(o) => Error::at_offset(o, message),
        }
    }
}

/// The data values, one element instance at a time, whatever the encoding.
enum Reader<'a> {
    Ascii {
        lines: Box<dyn Iterator<Item = (usize, usize, &'a str)> + 'a>,
        words: Vec<&'a str>,
        next: usize,
        line: usize,
    },
    Binary {
        bytes: &'a [u8],
        at: usize,
        big: bool,
    },
}

impl<'a> Reader<'a> {
    /// Starts the next element instance (an ASCII line); `what` names it for errors.
    fn begin(&mut self, what: &dyn Fn() -> String) -> Result<()> {
        if let Reader::Ascii { lines, words, next, line } = self {
            loop {
                let Some((l, _, text)) = lines.next() else {
                    return Err(Error::at(*line + 1, format!("the file ends before {}", what())));
                };
                *line = l;
                words.clear();
                words.extend(text.split_whitespace());
                *next = 0;
                if !words.is_empty() {
                    break;
                }
            }
        }
        Ok(())
    }

    fn at(&self) -> At {
        match self {
            Reader::Ascii { line, .. } => At::Line(*line),
            Reader::Binary { at, .. } => At::Offset(*at),
        }
    }

    fn value(&mut self, ty: Scalar, what: &dyn Fn() -> String) -> Result<f64> {
        match self {
            Reader::Ascii { words, next, line, .. } => {
                let Some(word) = words.get(*next) else {
                    return Err(Error::at(
                        *line,
                        format!("{} is missing: the line has {} values", what(), words.len()),
                    ));
                };
                *next += 1;
                let v: f64 = word
                    .parse()
                    .map_err(|_| Error::at(*line, format!("{} '{}' is not a number", what(), short(word))))?;
                let integer = !matches!(ty, Scalar::F32 | Scalar::F64);
                if !v.is_finite() || (integer && v.fract() != 0.0) {
                    return Err(Error::at(*line, format!("{} '{}' is not a valid {ty:?}", what(), short(word))));
                }
                Ok(v)
            }
            Reader::Binary { bytes, at, big } => {
                let n = ty.size();
                let Some(b) = bytes.get(*at..*at + n) else {
                    return Err(truncated(bytes.len(), &what()));
                };
                let mut buf = [0u8; 8];
                buf[..n].copy_from_slice(b);
                if *big {
                    buf[..n].reverse();
                }
                *at += n;
                Ok(match ty {
                    Scalar::I8 => buf[0] as i8 as f64,
                    Scalar::U8 => buf[0] as f64,
                    Scalar::I16 => i16::from_le_bytes([buf[0], buf[1]]) as f64,
                    Scalar::U16 => u16::from_le_bytes([buf[0], buf[1]]) as f64,
                    Scalar::I32 => i32::from_le_bytes([buf[0], buf[1], buf[2], buf[3]]) as f64,
                    Scalar::U32 => u32::from_le_bytes([buf[0], buf[1], buf[2], buf[3]]) as f64,
                    Scalar::F32 => f32::from_le_bytes([buf[0], buf[1], buf[2], buf[3]]) as f64,
                    Scalar::F64 => f64::from_le_bytes(buf),
                })
            }
        }
    }

    /// Ends an element instance: an ASCII line must hold nothing more.
    fn end(&mut self, what: &dyn Fn() -> String) -> Result<()> {
        if let Reader::Ascii { words, next, line, .. } = self {
            if *next < words.len() {
                return Err(Error::at(
                    *line,
                    format!("{} has {} values more than its properties", what(), words.len() - *next),
                ));
            }
        }
        Ok(())
    }
}

/// Counts one element instance, reporting every 65,536.
fn tick(progress: &mut Progress, done: &mut usize, total: f64) -> Result<()> {
    if (*done).is_multiple_of(65536) {
        progress.report(ProgressStage::Parsing, *done as f64 / total)?;
    }
    *done += 1;
    Ok(())
}

/// What a vertex property means to us.
#[derive(Clone, Copy, PartialEq)]
enum Role {
    Position(usize),
    Normal(usize),
    Color(usize),
    Uv(usize),
    Skip,
}

fn role(name: &str) -> Role {
    match name {
        "x" => Role::Position(0),
        "y" => Role::Position(1),
        "z" => Role::Position(2),
        "nx" | "normal_x" => Role::Normal(0),
        "ny" | "normal_y" => Role::Normal(1),
        "nz" | "normal_z" => Role::Normal(2),
        "red" | "r" | "diffuse_red" => Role::Color(0),
        "green" | "g" | "diffuse_green" => Role::Color(1),
        "blue" | "b" | "diffuse_blue" => Role::Color(2),
        "u" | "s" | "texture_u" | "texture_s" => Role::Uv(0),
        "v" | "t" | "texture_v" | "texture_t" => Role::Uv(1),
        _ => Role::Skip,
    }
}

pub fn read(bytes: &[u8], progress: &mut Progress) -> Result<(Mesh, Vec<String>)> {
    let h = header(bytes)?;
    let mut r = match h.encoding {
        Encoding::Ascii => {
            let text = std::str::from_utf8(&bytes[h.body..]).map_err(|e| {
                Error::at_offset(h.body + e.valid_up_to(), "ASCII PLY data is not text (invalid UTF-8)")
            })?;
            let first = h.body_line;
            let lines = text_lines(text).map(move |(l, at, s)| (l + first - 1, at, s));
            Reader::Ascii { lines: Box::new(lines), words: Vec::new(), next: 0, line: first - 1 }
        }
        Encoding::Little | Encoding::Big => Reader::Binary { bytes, at: h.body, big: h.encoding == Encoding::Big },
    };
    // Counts are the header's word: reserve no more than the bytes could hold.
    let cap = |n: usize| n.min(bytes.len() / 3);
    let vertices = h.elements.iter().find(|e| e.name == "vertex").map_or(0, |e| e.count);
    let faces = h.elements.iter().find(|e| e.name == "face").map_or(0, |e| e.count);
    let mut b = Builder::with_capacity(cap(vertices), cap(faces));
    let mut warnings = Vec::new();
    let mut skipped: Vec<String> = Vec::new();
    let mut short_faces = 0usize;
    let (mut has_normals, mut has_uvs) = (false, false);
    let total = (vertices + faces).max(1) as f64;
    let mut done = 0usize;
    for e in &h.elements {
        match e.name.as_str() {
            "vertex" => {
                let roles: Vec<Role> = e.properties.iter().map(|p| role(&p.name)).collect();
                for axis in 0..3 {
                    if !roles.contains(&Role::Position(axis)) {
                        return Err(Error::at(
                            e.line,
                            format!("vertex element has no '{}' property", ["x", "y", "z"][axis]),
                        ));
                    }
                }
                has_normals = (0..3).all(|k| roles.contains(&Role::Normal(k)));
                has_uvs = (0..2).all(|k| roles.contains(&Role::Uv(k)));
                let has_colors = (0..3).all(|k| roles.contains(&Role::Color(k)));
                for p in e.properties.iter().filter(|p| role(&p.name) == Role::Skip) {
                    skipped.push(format!("vertex {}", p.name));
                }
                for i in 0..e.count {
                    let what = || format!("vertex {i}");
                    tick(progress, &mut done, total)?;
                    r.begin(&what)?;
                    let (mut p, mut n, mut c, mut uv) = ([0f32; 3], [0f32; 3], [0f32; 3], [0f32; 2]);
                    for (prop, &role) in e.properties.iter().zip(&roles) {
                        let at = r.at();
                        let what = || format!("vertex {i} property '{}'", prop.name);
                        if let Some(count) = prop.list {
                            let k = r.value(count, &what)? as usize;
                            for _ in 0..k {
                                r.value(prop.item, &what)?;
                            }
                            continue;
                        }
                        let v = r.value(prop.item, &what)?;
                        let f = v as f32;
                        if !f.is_finite() && role != Role::Skip {
                            return Err(at.error(format!("{} is not a finite 32-bit number ({v})", what())));
                        }
                        match role {
                            Role::Position(k) => p[k] = f,
                            Role::Normal(k) => n[k] = f,
                            Role::Color(k) => c[k] = prop.item.unit(v) as f32,
                            Role::Uv(k) => uv[k] = f,
                            Role::Skip => {}
                        }
                    }
                    r.end(&what)?;
                    b.vertex(Vec3::from_array(p), has_colors.then_some(c));
                    if has_normals {
                        b.normal(n);
                    }
                    if has_uvs {
                        b.uv(uv);
                    }
                }
            }
            "face" => {
                let indices = e.properties.iter().position(|p| p.name == "vertex_indices" || p.name == "vertex_index");
                let Some(indices) = indices.filter(|&k| e.properties[k].list.is_some()) else {
                    return Err(Error::at(e.line, "face element has no 'vertex_indices' list"));
                };
                let texcoord = e.properties.iter().position(|p| p.name == "texcoord" && p.list.is_some());
                let wedge = texcoord.is_some();
                for p in e.properties.iter().enumerate().filter(|(k, _)| *k != indices && Some(*k) != texcoord) {
                    skipped.push(format!("face {}", p.1.name));
                }
                let mut corners: Vec<u32> = Vec::new();
                let mut uvs: Vec<u32> = Vec::new();
                for i in 0..e.count {
                    let what = || format!("face {i}");
                    tick(progress, &mut done, total)?;
                    r.begin(&what)?;
                    corners.clear();
                    uvs.clear();
                    let mut at = r.at();
                    for (k, prop) in e.properties.iter().enumerate() {
                        let what = || format!("face {i} property '{}'", prop.name);
                        let Some(count_type) = prop.list else {
                            r.value(prop.item, &what)?;
                            continue;
                        };
                        if k == indices {
                            at = r.at();
                        }
                        let count = r.value(count_type, &what)?;
                        if count < 0.0 {
                            return Err(r.at().error(format!("{} has a negative length", what())));
                        }
                        for _ in 0..count as usize {
                            let v = r.value(prop.item, &what)?;
                            if k == indices {
                                if v < 0.0 || v > u32::MAX as f64 {
                                    return Err(at.error(format!("face {i} refers to vertex {v}")));
                                }
                                corners.push(v as u32);
                            } else if Some(k) == texcoord {
                                uvs.push((v as f32).to_bits());
                            }
                        }
                    }
                    r.end(&what)?;
                    if corners.len() < 3 {
                        short_faces += 1;
                        continue;
                    }
                    let wedge_uvs = if texcoord.is_some() && uvs.len() == 2 * corners.len() {
                        let mut ids = Vec::with_capacity(corners.len());
                        for c in uvs.chunks(2) {
                            let uv = [f32::from_bits(c[0]), f32::from_bits(c[1])];
                            if !uv.iter().all(|x| x.is_finite()) {
                                return Err(at.error(format!("face {i} has a non-finite texture coordinate")));
                            }
                            ids.push(b.uv(uv));
                        }
                        Some(ids)
                    } else {
                        None
                    };
                    for k in 2..corners.len() {
                        let tri = [corners[0], corners[k - 1], corners[k]];
                        let pick = |ids: &[u32]| [ids[0], ids[k - 1], ids[k]];
                        let uv = match &wedge_uvs {
                            Some(ids) => Some(pick(ids)),
                            None if has_uvs && !wedge => Some(tri),
                            None => None,
                        };
                        let normal = has_normals.then_some(tri);
                        b.triangle(tri, uv, normal).map_err(|bad| {
                            at.error(format!(
                                "face {i} refers to vertex {bad}, but there are {} vertices",
                                b.raw_vertices()
                            ))
                        })?;
                    }
                }
            }
            _ => {
                skipped.push(format!("element {} ({})", e.name, e.count));
                for i in 0..e.count {
                    let what = || format!("{} {i}", e.name);
                    r.begin(&what)?;
                    for prop in &e.properties {
                        match prop.list {
                            Some(count) => {
                                let n = r.value(count, &what)?;
                                for _ in 0..n.max(0.0) as usize {
                                    r.value(prop.item, &what)?;
                                }
                            }
                            None => {
                                r.value(prop.item, &what)?;
                            }
                        }
                    }
                    r.end(&what)?;
                }
            }
        }
    }
    progress.report(ProgressStage::Parsing, 1.0)?;
    if short_faces > 0 {
        warnings.push(format!("skipped faces with fewer than 3 vertices: {short_faces}"));
    }
    if !skipped.is_empty() {
        let more = if skipped.len() > 6 { format!(" and {} more", skipped.len() - 6) } else { String::new() };
        warnings
            .push(format!("ignored PLY data: {}{more}", skipped.into_iter().take(6).collect::<Vec<_>>().join(", ")));
    }
    let (mesh, mut w) = b.finish("PLY")?;
    warnings.append(&mut w);
    Ok((mesh, warnings))
}

/// Binary little-endian PLY: float positions (as placed under `transform`, or the file's), the
/// vertex colours as bytes when the mesh has them, per-vertex normals when it keeps the file's
/// (the first corner's value at each vertex: PLY has no per-corner normals), and per-corner UVs
/// as MeshLab's `texcoord` face lists.
pub fn write(mesh: &Mesh, name: &str, transform: Option<DMat4>) -> Vec<u8> {
    let p = placed_positions(mesh, transform);
    let flip = mirrors(transform);
    let inverse_transpose = transform.map(|m| m.inverse().transpose());
    let colors = mesh.vertex_colors();
    let normals = mesh.file_normals().map(|n| {
        let mut per_vertex = vec![[0f32; 3]; p.len()];
        let mut seen = vec![false; p.len()];
        for (t, idx) in mesh.triangles().iter().zip(&n.index) {
            for (&v, &i) in t.iter().zip(idx) {
                if !seen[v as usize] {
                    seen[v as usize] = true;
                    per_vertex[v as usize] = placed_normal(n.values[i as usize], inverse_transpose);
                }
            }
        }
        per_vertex
    });
    let uvs = mesh.uvs();
    let mut h = String::from("ply\nformat binary_little_endian 1.0\n");
    let _ = writeln!(h, "comment written by Meshscope: {}", name.replace(['\n', '\r'], " "));
    let _ = writeln!(h, "element vertex {}", p.len());
    h.push_str("property float x\nproperty float y\nproperty float z\n");
    if normals.is_some() {
        h.push_str("property float nx\nproperty float ny\nproperty float nz\n");
    }
    if colors.is_some() {
        h.push_str("property uchar red\nproperty uchar green\nproperty uchar blue\n");
    }
    let _ = writeln!(h, "element face {}", mesh.triangles().len());
    h.push_str("property list uchar int vertex_indices\n");
    if uvs.is_some() {
        h.push_str("property list uchar float texcoord\n");
    }
    h.push_str("end_header\n");
    let per_vertex = 12 + if normals.is_some() { 12 } else { 0 } + if colors.is_some() { 3 } else { 0 };
    let per_face = 13 + if uvs.is_some() { 25 } else { 0 };
    let mut out = Vec::with_capacity(h.len() + per_vertex * p.len() + per_face * mesh.triangles().len());
    out.extend_from_slice(h.as_bytes());
    for (v, q) in p.iter().enumerate() {
        for c in q.to_array() {
            out.extend_from_slice(&c.to_le_bytes());
        }
        if let Some(n) = &normals {
            for c in n[v] {
                out.extend_from_slice(&c.to_le_bytes());
            }
        }
        if let Some(colors) = colors {
            out.extend(colors[v].map(|c| (c.clamp(0.0, 1.0) * 255.0).round() as u8));
        }
    }
    for (t, &[a, b, c]) in mesh.triangles().iter().enumerate() {
        let order = if flip { [0, 2, 1] } else { [0, 1, 2] };
        let tri = [a, b, c];
        out.push(3);
        for k in order {
            out.extend_from_slice(&(tri[k] as i32).to_le_bytes());
        }
        if let Some(uv) = uvs {
            let values = uv.triangle(t);
            out.push(6);
            for k in order {
                for x in values[k] {
                    out.extend_from_slice(&x.to_le_bytes());
                }
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::CornerAttribute;
    use crate::testing::cube;

    fn read_str(s: &str) -> Result<(Mesh, Vec<String>)> {
        read(s.as_bytes(), &mut Progress::none())
    }

    const SQUARE: &str = "ply\nformat ascii 1.0\ncomment a unit square\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\nproperty uchar red\nproperty uchar green\nproperty uchar blue\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0 255 0 0\n1 0 0 0 255 0\n1 1 0 0 0 255\n0 1 0 255 255 255\n4 0 1 2 3\n";

    #[test]
    fn ascii_with_colours_fans_polygons() {
        let (m, w) = read_str(SQUARE).unwrap();
        assert!(w.is_empty(), "{w:?}");
        assert_eq!(m.triangles(), &[[0, 1, 2], [0, 2, 3]]);
        assert_eq!(m.vertex_colors().unwrap()[1], [0.0, 1.0, 0.0]);
    }

    #[test]
    fn binary_round_trip_in_both_byte_orders() {
        let m = cube(1.0, Vec3::new(0.5, 0.0, -2.0));
        let uv = CornerAttribute::new(vec![[0.0, 0.0], [1.0, 0.5]], (0..12).map(|t| [t % 2, 1, 0]).collect());
        let m = m.with_uvs(uv).unwrap().with_colors(vec![[1.0, 0.5, 0.0]; 8]).unwrap();
        let bytes = write(&m, "cube", None);
        let (back, w) = read(&bytes, &mut Progress::none()).unwrap();
        assert!(w.is_empty(), "{w:?}");
        let corners = |m: &Mesh| (0..12).map(|t| m.corners(t)).collect::<Vec<_>>();
        assert_eq!(corners(&back), corners(&m));
        assert_eq!(
            (0..12).map(|t| back.uvs().unwrap().triangle(t)).collect::<Vec<_>>(),
            (0..12).map(|t| m.uvs().unwrap().triangle(t)).collect::<Vec<_>>()
        );
        assert_eq!(back.vertex_colors().unwrap()[0], [1.0, 128.0 / 255.0, 0.0]);
        // The same file big-endian: swap every value after the header.
        let body = find(&bytes, b"end_header\n").unwrap() + 11;
        let mut big = bytes[..body].to_vec();
        let text = String::from_utf8(big.clone()).unwrap().replace("binary_little_endian", "binary_big_endian");
        big = text.into_bytes();
        let mut at = body;
        let swap = |out: &mut Vec<u8>, at: &mut usize, n: usize| {
            out.extend(bytes[*at..*at + n].iter().rev());
            *at += n;
        };
        for _ in 0..8 {
            for _ in 0..3 {
                swap(&mut big, &mut at, 4);
            }
            swap(&mut big, &mut at, 3); // three bytes, reversed: byte values are not swapped,
            let l = big.len();
            big[l - 3..].reverse(); // so put them back in order.
        }
        for _ in 0..12 {
            swap(&mut big, &mut at, 1);
            for _ in 0..3 {
                swap(&mut big, &mut at, 4);
            }
            swap(&mut big, &mut at, 1);
            for _ in 0..6 {
                swap(&mut big, &mut at, 4);
            }
        }
        let (be, _) = read(&big, &mut Progress::none()).unwrap();
        assert_eq!(corners(&be), corners(&m));
    }

    #[test]
    fn bad_files_say_where() {
        let e = read_str("plx\n").unwrap_err();
        assert!(e.to_string().contains("no 'end_header'"), "{e}");
        let e = read_str("plx\nend_header\n").unwrap_err();
        assert_eq!(e.line(), Some(1));
        let e = read_str("ply\nformat ascii 1.0\nelement vertex 1\nproperty flot x\nend_header\n").unwrap_err();
        assert_eq!(e.line(), Some(4));
        let bad_value = SQUARE.replace("1 1 0 0 0 255", "1 nan 0 0 0 255");
        assert_eq!(read_str(&bad_value).unwrap_err().line(), Some(16));
        let bad_index = SQUARE.replace("4 0 1 2 3", "4 0 1 2 9");
        let e = read_str(&bad_index).unwrap_err();
        assert_eq!(e.line(), Some(18));
        assert!(e.to_string().contains("vertex 9"), "{e}");
        let short = SQUARE.replace("4 0 1 2 3\n", "");
        assert_eq!(read_str(&short).unwrap_err().line(), Some(18));
        let extra = SQUARE.replace("0 1 0 255 255 255", "0 1 0 255 255 255 7");
        assert_eq!(read_str(&extra).unwrap_err().line(), Some(17));
        let bytes = write(&cube(1.0, Vec3::ZERO), "c", None);
        let e = read(&bytes[..bytes.len() - 5], &mut Progress::none()).unwrap_err();
        assert_eq!(e.offset(), Some(bytes.len() - 5));
        let huge = "ply\nformat binary_little_endian 1.0\nelement vertex 4000000000\nproperty float x\nproperty float y\nproperty float z\nend_header\n";
        assert!(read_str(huge).unwrap_err().offset().is_some(), "a huge count is a truncation, not an allocation");
    }

    #[test]
    fn unknown_elements_and_properties_are_skipped_with_a_warning() {
        let s = SQUARE
            .replace(
                "element face 1\n",
                "element edge 1\nproperty int a\nproperty list uchar int b\nelement face 1\nproperty float quality\n",
            )
            .replace("4 0 1 2 3\n", "7 2 5 6\n0.5 4 0 1 2 3\n");
        let (m, w) = read_str(&s).unwrap();
        assert_eq!(m.triangles().len(), 2);
        assert!(w[0].contains("element edge (1)") && w[0].contains("face quality"), "{w:?}");
    }
}
