//! OBJ bytes → [`Mesh`].
//!
//! tobj does the OBJ semantics (fan triangulation, relative indices, `o`/`g`/`usemtl` splitting,
//! MTL parsing). In front of it runs a pre-pass for what tobj lacks: lossy decoding (tobj
//! rejects a file with one Latin-1 byte), `\` line continuation, trailing `#` comments, and
//! validation with line numbers (tobj reports none, accepts NaN, and silently drops short faces).
//! The pre-pass hands tobj a cleaned text holding only what the core uses (positions, faces by
//! position index, names, materials), so tobj cannot fail on anything the pre-pass let through.
//! Material libraries are looked up by file name among the ones the user supplied; nothing is
//! ever opened by path, so `mtllib ../../etc/passwd` reads nothing.
//!
//! After tobj, identical positions are merged across all parts ("merge identical points"): tobj
//! numbers vertices per part, and exporters duplicate positions at UV seams, so without it every
//! part border and seam would count as a boundary.

use crate::error::{Error, Result};
use crate::mesh::{Mesh, Part};
use glam::Vec3;
use std::borrow::Cow;
use std::cell::RefCell;
// aHash: tobj's own map type (its MTL results use it), and several times faster than SipHash
// for the vertex-merging table.
use ahash::AHashMap as HashMap;
use std::fmt::Write as _;
use std::io::Cursor;
use std::path::Path;

/// Larger polygons are refused: a fan over a million-vertex outline is a million slivers, and
/// no mesh format in use writes such faces.
pub const MAX_FACE_VERTICES: usize = 65_536;

/// Material libraries the user supplied, keyed by lower-case file name.
#[derive(Debug, Default, Clone)]
pub struct MaterialLibraries {
    files: HashMap<String, Vec<u8>>,
}

impl MaterialLibraries {
    pub fn insert(&mut self, name: &str, bytes: Vec<u8>) {
        self.files.insert(file_key(name), bytes);
    }

    fn get(&self, name: &str) -> Option<&[u8]> {
        self.files.get(&file_key(name)).map(Vec::as_slice)
    }
}

/// The last path component, lower-cased: `mtllib` paths are written on one OS and read on
/// another, so directories and case are not reliable, the file name is.
fn file_key(path: &str) -> String {
    path.rsplit(['/', '\\']).next().unwrap_or(path).to_lowercase()
}

#[derive(Debug, Clone)]
pub struct LoadedObj {
    pub mesh: Mesh,
    /// What was skipped or could not be honoured; the model still loaded.
    pub warnings: Vec<String>,
}

pub use crate::progress::Progress;

pub fn load(bytes: &[u8], libraries: &MaterialLibraries, progress: &mut Progress) -> Result<LoadedObj> {
    if let Some(offset) = bytes.iter().position(|&b| b == 0) {
        return Err(Error::NotText { offset });
    }
    let text = String::from_utf8_lossy(bytes);
    let pre = prepass(&text, libraries, progress)?;
    progress.report("indexing", 0.0)?;
    let warnings = RefCell::new(pre.warnings);
    let options = tobj::LoadOptions { triangulate: true, single_index: false, ignore_points: true, ignore_lines: true };
    let (models, materials) = tobj::load_obj_buf(&mut Cursor::new(pre.text.as_bytes()), &options, |path| {
        Ok(load_library(path, libraries, &mut warnings.borrow_mut()))
    })
    .map_err(|e| Error::Obj(e.to_string()))?;
    let materials = materials.unwrap_or_default();
    progress.report("indexing", 0.5)?;
    let mesh = assemble(&models, &materials)?;
    if mesh.triangles().len() != pre.triangles {
        return Err(Error::Obj(format!(
            "tobj produced {} triangles where the file has {}",
            mesh.triangles().len(),
            pre.triangles
        )));
    }
    progress.report("indexing", 1.0)?;
    Ok(LoadedObj { mesh, warnings: warnings.into_inner() })
}

fn load_library(
    path: &Path,
    libraries: &MaterialLibraries,
    warnings: &mut Vec<String>,
) -> (Vec<tobj::Material>, HashMap<String, usize>) {
    let name = path.to_string_lossy();
    let Some(bytes) = libraries.get(&name) else {
        // The pre-pass only emits `mtllib` lines for libraries it found.
        return Default::default();
    };
    let text = sanitize_mtl(&String::from_utf8_lossy(bytes), &name, warnings);
    match tobj::load_mtl_buf(&mut Cursor::new(text.as_bytes())) {
        Ok(lib) => lib,
        Err(e) => {
            warnings.push(format!("material library '{name}' could not be read ({e}); its colours are not shown"));
            Default::default()
        }
    }
}

/// tobj panics (an `unwrap` in its `parse_float3`) on a colour line with fewer than three
/// numbers, so such lines are dropped, with a warning, before it sees them.
fn sanitize_mtl(text: &str, name: &str, warnings: &mut Vec<String>) -> String {
    let mut out = String::with_capacity(text.len());
    let _ = for_each_logical_line(text, |line_no, _, line| {
        let mut words = line.split_whitespace();
        if let Some(key @ ("Ka" | "Kd" | "Ks" | "Ke")) = words.next() {
            if words.take(3).filter(|w| w.parse::<f32>().is_ok()).count() < 3 {
                warnings.push(format!("material library '{name}' line {line_no}: '{key}' needs 3 numbers; ignored"));
                return Ok(());
            }
        }
        out.push_str(line);
        out.push('\n');
        Ok(())
    });
    out
}

/// Cleaned text for tobj plus what the pre-pass learned.
struct Prepassed {
    text: String,
    triangles: usize,
    warnings: Vec<String>,
}

/// A kind of skipped line: how many, and where the first one was.
#[derive(Default)]
struct Tally {
    count: usize,
    first_line: usize,
}

impl Tally {
    fn add(&mut self, line: usize) {
        if self.count == 0 {
            self.first_line = line;
        }
        self.count += 1;
    }

    fn describe(&self, what: &str, out: &mut Vec<String>) {
        if self.count > 0 {
            let first = if self.count == 1 { "at" } else { "first at" };
            out.push(format!("{what}: {} ({first} line {})", self.count, self.first_line));
        }
    }
}

#[derive(Default)]
struct Skipped {
    short_faces: Tally,
    polylines: Tally,
    points: Tally,
    empty_usemtl: Tally,
    free_form: Tally,
    unknown: Tally,
    unknown_names: Vec<String>,
    missing_libraries: Vec<(String, usize)>,
}

fn prepass(text: &str, libraries: &MaterialLibraries, progress: &mut Progress) -> Result<Prepassed> {
    let mut out = String::with_capacity(text.len());
    let mut positions = 0usize;
    let mut faces = 0usize;
    let mut triangles = 0usize;
    let mut skipped = Skipped::default();
    let mut next_report = 0usize;

    for_each_logical_line(text, |line_no, byte_pos, raw| {
        if byte_pos >= next_report {
            progress.report("parsing", byte_pos as f64 / text.len().max(1) as f64)?;
            next_report = byte_pos + (1 << 20);
        }
        let Some(first) = raw.split_whitespace().next() else { return Ok(()) };
        // A trailing `# comment` ends a data line, but names keep their `#`: 3ds Max calls its
        // materials "Material #25", and `newmtl` in the library keeps the whole name.
        let line = match (first, raw.find('#')) {
            ("o" | "g" | "usemtl" | "mtllib", _) | (_, None) => raw,
            (_, Some(i)) => &raw[..i],
        };
        let mut tokens = line.split_whitespace();
        let Some(keyword) = tokens.next() else { return Ok(()) };
        match keyword {
            "v" => {
                let tokens: Vec<&str> = tokens.collect();
                let p = parse_vertex(&tokens, line_no)?;
                positions += 1;
                if tokens.len() == 3 {
                    // Validated as finite f32, and tobj parses them the same way.
                    let _ = writeln!(out, "v {} {} {}", tokens[0], tokens[1], tokens[2]);
                } else {
                    // Weighted or coloured: hand tobj plain xyz. Debug formatting round-trips
                    // f32 exactly and stays short for tiny or huge values.
                    let _ = writeln!(out, "v {:?} {:?} {:?}", p.x, p.y, p.z);
                }
            }
            "f" | "fo" => {
                let refs: Vec<&str> = tokens.collect();
                if refs.len() < 3 {
                    skipped.short_faces.add(line_no);
                    return Ok(());
                }
                if refs.len() > MAX_FACE_VERTICES {
                    return Err(Error::at(
                        line_no,
                        format!("face has {} vertices; faces over {MAX_FACE_VERTICES} are refused", refs.len()),
                    ));
                }
                out.push('f');
                for r in &refs {
                    let slot = position_slot(r, positions, line_no)?;
                    out.push(' ');
                    out.push_str(slot);
                }
                out.push('\n');
                faces += 1;
                triangles += refs.len() - 2;
            }
            "l" => skipped.polylines.add(line_no),
            "p" => skipped.points.add(line_no),
            "o" | "g" => {
                let name = line.trim_start()[keyword.len()..].trim();
                let _ = writeln!(out, "{keyword} {name}");
            }
            "usemtl" => {
                let name = line.trim_start()["usemtl".len()..].trim();
                if name.is_empty() {
                    skipped.empty_usemtl.add(line_no);
                } else {
                    let _ = writeln!(out, "usemtl {name}");
                }
            }
            "mtllib" => {
                let rest = line.trim_start()["mtllib".len()..].trim();
                // A name may hold spaces, and several names may share a line: try the whole
                // rest first, then its words.
                let names: Vec<&str> =
                    if libraries.get(rest).is_some() { vec![rest] } else { rest.split_whitespace().collect() };
                for name in names {
                    if libraries.get(name).is_some() {
                        let _ = writeln!(out, "mtllib {}", file_key(name));
                    } else {
                        skipped.missing_libraries.push((name.to_string(), line_no));
                    }
                }
            }
            // Texture coordinates and file normals are not used (normals are recomputed from
            // the welded surface); smoothing and merging groups and the display directives
            // change no geometry.
            "vt" | "vn" | "vp" | "s" | "mg" | "lod" | "usemap" | "maplib" | "bevel" | "c_interp" | "d_interp"
            | "shadow_obj" | "trace_obj" | "ctech" | "stech" => {}
            "cstype" | "deg" | "bmat" | "step" | "curv" | "curv2" | "surf" | "parm" | "trim" | "hole" | "scrv"
            | "sp" | "end" | "con" => skipped.free_form.add(line_no),
            other => {
                skipped.unknown.add(line_no);
                if skipped.unknown_names.len() < 5 && !skipped.unknown_names.iter().any(|n| n == other) {
                    skipped.unknown_names.push(other.chars().take(24).collect());
                }
            }
        }
        Ok(())
    })?;
    progress.report("parsing", 1.0)?;

    if faces == 0 {
        let mut detail = format!("{positions} vertices and no polygon of 3 or more vertices");
        let mut extra = Vec::new();
        skipped.short_faces.describe("faces with fewer than 3 vertices", &mut extra);
        skipped.polylines.describe("polylines", &mut extra);
        skipped.points.describe("point elements", &mut extra);
        if !extra.is_empty() {
            let _ = write!(detail, "; skipped {}", extra.join(", "));
        }
        return Err(Error::NoFaces { detail });
    }
    Ok(Prepassed { text: out, triangles, warnings: skipped.into_warnings() })
}

impl Skipped {
    fn into_warnings(self) -> Vec<String> {
        let mut w = Vec::new();
        let mut ignored = Vec::new();
        self.short_faces.describe("faces with fewer than 3 vertices", &mut ignored);
        self.polylines.describe("polylines (l)", &mut ignored);
        self.points.describe("point elements (p)", &mut ignored);
        self.empty_usemtl.describe("'usemtl' lines without a material name", &mut ignored);
        self.free_form.describe("free-form curve/surface lines (not supported)", &mut ignored);
        let unknown = format!("lines with unknown directives ({})", self.unknown_names.join(", "));
        self.unknown.describe(&unknown, &mut ignored);
        w.extend(ignored.into_iter().map(|s| format!("skipped {s}")));
        for (name, line) in self.missing_libraries {
            w.push(format!(
                "material library '{name}' (line {line}) was not given: open it together with the .obj to see its colours"
            ));
        }
        w
    }
}

/// Calls `f(line number, byte offset, text)` for each logical line: physical lines end at
/// `\n`, `\r\n` or a lone `\r`, and a line ending in `\` continues on the next one (joined by a
/// space, numbered by its first physical line).
fn for_each_logical_line(text: &str, mut f: impl FnMut(usize, usize, &str) -> Result<()>) -> Result<()> {
    let bytes = text.as_bytes();
    let mut line_no = 1usize;
    let mut start = 0usize;
    let mut pending: Option<(usize, usize, String)> = None;
    let mut i = 0usize;
    while start < bytes.len() || pending.is_some() {
        // Find the end of this physical line.
        while i < bytes.len() && bytes[i] != b'\n' && bytes[i] != b'\r' {
            i += 1;
        }
        let physical = &text[start..i];
        let next = if i + 1 < bytes.len() && bytes[i] == b'\r' && bytes[i + 1] == b'\n' { i + 2 } else { i + 1 };
        let trimmed = physical.trim_end();
        if let Some(body) = trimmed.strip_suffix('\\') {
            let entry = pending.get_or_insert_with(|| (line_no, start, String::new()));
            entry.2.push_str(body);
            entry.2.push(' ');
        } else {
            let (first_line, first_byte, joined): (usize, usize, Cow<str>) = match pending.take() {
                Some((l, b, mut s)) => {
                    s.push_str(physical);
                    (l, b, Cow::Owned(s))
                }
                None => (line_no, start, Cow::Borrowed(physical)),
            };
            f(first_line, first_byte, &joined)?;
        }
        line_no += 1;
        start = next.min(bytes.len());
        i = start;
        if start >= bytes.len() {
            if let Some((l, b, s)) = pending.take() {
                f(l, b, &s)?;
            }
            break;
        }
    }
    Ok(())
}

fn parse_number(token: &str, line: usize, what: &str) -> Result<f32> {
    let value: f32 =
        token.parse().map_err(|_| Error::at(line, format!("{what} '{}' is not a number", shorten(token))))?;
    if !value.is_finite() {
        return Err(Error::at(line, format!("{what} '{}' is not finite", shorten(token))));
    }
    Ok(value)
}

fn shorten(token: &str) -> String {
    let mut s: String = token.chars().take(32).collect();
    if s.len() < token.len() {
        s.push('…');
    }
    s
}

/// `v x y z [w]` or `v x y z r g b`; colours are accepted and dropped.
fn parse_vertex(tokens: &[&str], line: usize) -> Result<Vec3> {
    if tokens.len() < 3 {
        return Err(Error::at(line, format!("vertex needs 3 coordinates, found {}", tokens.len())));
    }
    let mut p = [0.0f32; 3];
    for (k, axis) in ["x", "y", "z"].iter().enumerate() {
        p[k] = parse_number(tokens[k], line, &format!("vertex {axis} coordinate"))?;
    }
    match tokens.len() {
        3 => {}
        4 => {
            let w = parse_number(tokens[3], line, "vertex weight w")?;
            if w == 0.0 {
                return Err(Error::at(line, "vertex weight w is 0"));
            }
            p = p.map(|c| c / w);
            if p.iter().any(|c| !c.is_finite()) {
                return Err(Error::at(line, "vertex coordinate divided by w is not finite"));
            }
        }
        6 | 7 => {
            for c in &tokens[3..6] {
                parse_number(c, line, "vertex colour")?;
            }
        }
        n => {
            return Err(Error::at(
                line,
                format!("vertex has {n} numbers; expected 3 (x y z), 4 (x y z w) or 6 (x y z r g b)"),
            ))
        }
    }
    Ok(Vec3::from_array(p))
}

/// The position index of a face corner (`v`, `v/vt`, `v//vn`, `v/vt/vn`), checked against the
/// `defined` vertices before this line. Returned as written, so tobj resolves negative indices.
fn position_slot(corner: &str, defined: usize, line: usize) -> Result<&str> {
    let slot = corner.split('/').next().unwrap_or("");
    let index: i64 = slot
        .parse()
        .map_err(|_| Error::at(line, format!("face corner '{}' has no valid vertex index", shorten(corner))))?;
    let resolved = if index < 0 { defined as i64 + index + 1 } else { index };
    if index == 0 {
        return Err(Error::at(line, "face refers to vertex 0; OBJ indices start at 1"));
    }
    if resolved < 1 || resolved > defined as i64 {
        return Err(Error::at(
            line,
            format!("face refers to vertex {index}, but {defined} vertices are defined before this line"),
        ));
    }
    Ok(slot)
}

/// tobj's parts (numbered per part) → one welded mesh with a part id per triangle, parts being
/// distinct `o`/`g` names in order of first appearance.
fn assemble(models: &[tobj::Model], materials: &[tobj::Material]) -> Result<Mesh> {
    let total: usize = models.iter().map(|m| m.mesh.indices.len() / 3).sum();
    let mut weld: HashMap<[u32; 3], u32> = HashMap::with_capacity(total * 3 / 4);
    let mut positions = Vec::new();
    let mut triangles = Vec::with_capacity(total);
    let mut triangle_parts = Vec::with_capacity(total);
    let mut parts: Vec<Part> = Vec::new();
    let mut part_ids: HashMap<Option<&str>, u32> = HashMap::new();

    for model in models.iter().filter(|m| !m.mesh.indices.is_empty()) {
        let name = (model.name != "unnamed_object").then_some(model.name.as_str());
        let color = model.mesh.material_id.and_then(|i| materials.get(i)).and_then(|m| m.diffuse);
        let part = *part_ids.entry(name).or_insert_with(|| {
            parts.push(Part { name: name.map(str::to_string), color: None });
            parts.len() as u32 - 1
        });
        let slot = &mut parts[part as usize].color;
        if slot.is_none() {
            *slot = color;
        }
        let local: Vec<u32> = model
            .mesh
            .positions
            .chunks_exact(3)
            .map(|c| {
                // `+ 0.0` folds -0.0 into 0.0, which compare equal but differ in bits.
                let key = [c[0], c[1], c[2]].map(|x| (x + 0.0).to_bits());
                *weld.entry(key).or_insert_with(|| {
                    positions.push(Vec3::new(c[0], c[1], c[2]));
                    positions.len() as u32 - 1
                })
            })
            .collect();
        for t in model.mesh.indices.chunks_exact(3) {
            let corner = |k: usize| local.get(t[k] as usize).copied();
            match (corner(0), corner(1), corner(2)) {
                (Some(a), Some(b), Some(c)) => triangles.push([a, b, c]),
                _ => return Err(Error::Obj("tobj returned an index outside its part".into())),
            }
            triangle_parts.push(part);
        }
    }
    Mesh::new(positions, triangles, triangle_parts, parts)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn load_str(s: &str) -> Result<LoadedObj> {
        load(s.as_bytes(), &MaterialLibraries::default(), &mut Progress::none())
    }

    /// Loads `obj` with one material library supplied, as when both files are opened together.
    fn load_with_library(name: &str, mtl: &[u8], obj: &str) -> LoadedObj {
        let mut libs = MaterialLibraries::default();
        libs.insert(name, mtl.to_vec());
        load(obj.as_bytes(), &libs, &mut Progress::none()).unwrap()
    }

    fn line_of(r: Result<LoadedObj>) -> Option<usize> {
        r.expect_err("should fail").line()
    }

    #[test]
    fn quad_is_fan_triangulated_in_file_order() {
        let m = load_str("v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\nf 1 3 2\n").unwrap().mesh;
        assert_eq!(m.triangles(), &[[0, 1, 2], [0, 2, 3], [0, 2, 1]]);
    }

    #[test]
    fn negative_indices_are_relative() {
        let m = load_str("v 0 0 0\nv 1 0 0\nv 0 1 0\nf -3 -2 -1\nv 0 0 1\nf 1 -2 -1\n").unwrap().mesh;
        assert_eq!(m.triangles().len(), 2);
        assert_eq!(m.corners(1)[2], Vec3::Z);
        assert_eq!(m.corners(1)[1], Vec3::Y);
    }

    #[test]
    fn crlf_lone_cr_and_continuation() {
        let m = load_str("v 0 0 0\r\nv 1 0 0\rv 0 1 0\r\nv 0 0 1\nf 1 \\\r\n 2 \\\n3\nf 1 2 4").unwrap().mesh;
        assert_eq!(m.triangles().len(), 2);
        assert_eq!(m.positions().len(), 4);
    }

    #[test]
    fn continuation_keeps_first_line_number() {
        let r = load_str("v 0 0 0\nv 1 \\\n0 \\\nnan\nf 1 2 3\n");
        assert_eq!(line_of(r), Some(2));
    }

    #[test]
    fn trailing_comments_are_ignored() {
        let m = load_str("v 0 0 0 # origin\nv 1 0 0\nv 0 1 0\nf 1 2 3 # the face\n").unwrap();
        assert_eq!(m.mesh.triangles().len(), 1);
        assert!(m.warnings.is_empty(), "{:?}", m.warnings);
    }

    #[test]
    fn names_keep_their_hash() {
        let s = "mtllib max.mtl\nv 0 0 0 #a\nv 1 0 0\nv 0 1 0\ng Box#1\nusemtl Material #25\nf 1 2 3 # x\n";
        let m = load_with_library("max.mtl", b"newmtl Material #25\nKd 0 0 1\n", s);
        assert!(m.warnings.is_empty(), "{:?}", m.warnings);
        assert_eq!(m.mesh.parts()[0].name.as_deref(), Some("Box#1"));
        assert_eq!(m.mesh.parts()[0].color, Some([0.0, 0.0, 1.0]));
    }

    #[test]
    fn latin1_bytes_decode_lossily() {
        let mut bytes = b"# caf\xe9\ng gr\xfcn\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n".to_vec();
        bytes.extend_from_slice(b"\n");
        let m = load(&bytes, &MaterialLibraries::default(), &mut Progress::none()).unwrap();
        assert_eq!(m.mesh.parts()[0].name.as_deref(), Some("gr\u{fffd}n"));
    }

    #[test]
    fn empty_and_comment_only_files_have_no_faces() {
        assert!(matches!(load_str(""), Err(Error::NoFaces { .. })));
        assert!(matches!(load_str("# nothing\n\n   \n"), Err(Error::NoFaces { .. })));
        assert!(matches!(load_str("v 0 0 0\nv 1 1 1\n"), Err(Error::NoFaces { .. })));
    }

    #[test]
    fn only_short_faces_is_no_faces_and_says_so() {
        let err = load_str("v 0 0 0\nv 1 0 0\nf 1 2\n").unwrap_err();
        assert!(err.to_string().contains("faces with fewer than 3 vertices: 1 (at line 3)"), "{err}");
    }

    #[test]
    fn short_faces_lines_and_points_are_counted() {
        let m = load_str("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2\nl 1 2\np 1\nf 1 2 3\nf 3\n").unwrap();
        assert_eq!(m.mesh.triangles().len(), 1);
        let w = m.warnings.join("\n");
        assert!(w.contains("skipped faces with fewer than 3 vertices: 2 (first at line 4)"), "{w}");
        assert!(w.contains("skipped polylines (l): 1 (at line 5)"), "{w}");
        assert!(w.contains("skipped point elements (p): 1 (at line 6)"), "{w}");
    }

    #[test]
    fn binary_junk_is_refused() {
        let junk: Vec<u8> = (0..4096u32).map(|i| (i.wrapping_mul(2654435761) >> 13) as u8).collect();
        let err = load(&junk, &MaterialLibraries::default(), &mut Progress::none()).unwrap_err();
        assert!(matches!(err, Error::NotText { .. } | Error::NoFaces { .. } | Error::Line { .. }), "{err}");
        // Junk without zero bytes still fails cleanly.
        let junk: Vec<u8> = junk.into_iter().map(|b| b.max(1)).collect();
        assert!(load(&junk, &MaterialLibraries::default(), &mut Progress::none()).is_err());
    }

    #[test]
    fn non_finite_coordinates_are_refused_with_line() {
        assert_eq!(line_of(load_str("v 0 0 0\nv 1 nan 0\nv 0 1 0\nf 1 2 3\n")), Some(2));
        assert_eq!(line_of(load_str("v 0 0 0\nv 1 0 0\nv inf 1 0\nf 1 2 3\n")), Some(3));
        assert_eq!(line_of(load_str("v 1e39 0 0\n")), Some(1), "overflows f32");
        assert_eq!(line_of(load_str("v 1 1 1 0\n")), Some(1), "w = 0");
        assert_eq!(line_of(load_str("v 1e30 1 1 1e-30\n")), Some(1), "x / w overflows");
    }

    #[test]
    fn truncated_and_malformed_lines_are_refused_with_line() {
        assert_eq!(line_of(load_str("v 0 0 0\nv 1 0\n")), Some(2));
        assert_eq!(line_of(load_str("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 x\n")), Some(4));
        assert_eq!(line_of(load_str("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 /3\n")), Some(4));
        assert_eq!(line_of(load_str("v 0 0 0 1 1\n")), Some(1));
        let err = load_str("v 0 0 0\nv 1 0 abc\n").unwrap_err();
        assert_eq!(err.to_string(), "line 2: vertex z coordinate 'abc' is not a number");
    }

    #[test]
    fn out_of_range_indices_are_refused_with_line() {
        let base = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
        assert_eq!(line_of(load_str(&format!("{base}f 1 2 4\n"))), Some(4));
        assert_eq!(line_of(load_str(&format!("{base}f 1 2 0\n"))), Some(4));
        assert_eq!(line_of(load_str(&format!("{base}f -1 -2 -4\n"))), Some(4));
        assert_eq!(line_of(load_str(&format!("{base}f 1 2 99999999999999999999\n"))), Some(4));
        let err = load_str(&format!("{base}f 1 2 4\n")).unwrap_err();
        assert_eq!(err.to_string(), "line 4: face refers to vertex 4, but 3 vertices are defined before this line");
    }

    /// An n-gon over n points on the unit circle.
    fn polygon(n: usize) -> String {
        let mut s = String::with_capacity(n * 24);
        for i in 0..n {
            let a = i as f32 / n as f32 * std::f32::consts::TAU;
            let _ = writeln!(s, "v {} {} 0", a.cos(), a.sin());
        }
        s.push('f');
        for i in 1..=n {
            let _ = write!(s, " {i}");
        }
        s.push('\n');
        s
    }

    #[test]
    fn a_million_gon_is_refused_without_panic() {
        let n = 1_000_000;
        let err = load_str(&polygon(n)).unwrap_err();
        assert_eq!(err.line(), Some(n + 1));
        assert!(err.to_string().contains("1000000 vertices"), "{err}");
    }

    #[test]
    fn largest_allowed_polygon_loads() {
        let n = MAX_FACE_VERTICES;
        assert_eq!(load_str(&polygon(n)).unwrap().mesh.triangles().len(), n - 2);
    }

    #[test]
    fn identical_points_merge_across_parts() {
        let s = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv -0 0 0\nv 1 1 0\ng a\nf 1 2 3\ng b\nf 4 5 3\ng a\nf 2 5 3\n";
        let m = load_str(s).unwrap().mesh;
        assert_eq!(m.positions().len(), 4, "vertex 4 (-0,0,0) is vertex 1");
        assert_eq!(m.parts().len(), 2, "a, b, a is two parts");
        assert_eq!(m.triangle_parts(), &[0, 1, 0]);
        assert_eq!(m.triangles()[1][0], m.triangles()[0][0]);
    }

    #[test]
    fn faces_before_any_group_have_an_unnamed_part() {
        let m = load_str("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\no named\nf 1 3 2\n").unwrap().mesh;
        assert_eq!(m.parts()[0].name, None);
        assert_eq!(m.parts()[1].name.as_deref(), Some("named"));
    }

    #[test]
    fn empty_usemtl_and_missing_library_warn() {
        let s = "mtllib 00.mtl\nusemtl \nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
        let m = load_str(s).unwrap();
        let w = m.warnings.join("\n");
        assert!(w.contains("'00.mtl' (line 1) was not given"), "{w}");
        assert!(w.contains("'usemtl' lines without a material name: 1 (at line 2)"), "{w}");
    }

    #[test]
    fn mtllib_never_reads_a_path() {
        let s = "mtllib ../../../../etc/passwd\nusemtl root\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
        let m = load_str(s).unwrap();
        assert!(m.warnings.iter().any(|w| w.contains("'../../../../etc/passwd'")));
        assert_eq!(m.mesh.parts()[0].color, None);
    }

    #[test]
    fn supplied_library_colours_parts_by_file_name() {
        let s = "mtllib some/dir/paint.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\ng body\nusemtl red\nf 1 2 3\ng wheel\nusemtl blue\nf 1 3 2\n";
        let m = load_with_library("Paint.MTL", b"newmtl red\nKd 1 0 0\nnewmtl blue\nKd 0 0 1\n", s);
        assert!(m.warnings.is_empty(), "{:?}", m.warnings);
        assert_eq!(m.mesh.parts()[0].color, Some([1.0, 0.0, 0.0]));
        assert_eq!(m.mesh.parts()[1].color, Some([0.0, 0.0, 1.0]));
    }

    #[test]
    fn broken_library_is_a_warning_not_an_error() {
        let s = "mtllib bad.mtl\nusemtl a\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
        let m = load_with_library("bad.mtl", b"newmtl \nKd x y z\n", s);
        assert!(m.warnings.iter().any(|w| w.contains("'bad.mtl' could not be read")), "{:?}", m.warnings);
    }

    #[test]
    fn short_colour_lines_in_a_library_are_dropped_not_fatal() {
        let s = "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\ng x\nusemtl a\nf 1 2 3\ng y\nusemtl b\nf 1 3 2\n";
        let m = load_with_library("m.mtl", b"newmtl a\r\nKd 1 0\r\nKa\nKs 0.5 0.5 0.5\nnewmtl b\nKd 0 1 0\n", s);
        let w = m.warnings.join("\n");
        assert!(w.contains("'m.mtl' line 2: 'Kd' needs 3 numbers; ignored"), "{w}");
        assert!(w.contains("'m.mtl' line 3: 'Ka' needs 3 numbers"), "{w}");
        assert_eq!(m.mesh.parts()[0].color, None);
        assert_eq!(m.mesh.parts()[1].color, Some([0.0, 1.0, 0.0]));
    }

    #[test]
    fn vertex_colours_and_weights() {
        let m = load_str("v 0 0 0 1 0 0\nv 2 0 0 2\nv 0 1 0 0.5 0.5 0.5\nf 1 2 3\n").unwrap().mesh;
        assert_eq!(m.corners(0)[1], Vec3::X);
    }

    #[test]
    fn unknown_and_free_form_directives_warn() {
        let s = "v 0 0 0\nv 1 0 0\nv 0 1 0\nt crease 2 1 0 1\nt crease\ncstype bspline\nf 1 2 3\n";
        let w = load_str(s).unwrap().warnings.join("\n");
        assert!(w.contains("lines with unknown directives (t): 2 (first at line 4)"), "{w}");
        assert!(w.contains("free-form curve/surface lines (not supported): 1 (at line 6)"), "{w}");
    }

    #[test]
    fn progress_reaches_the_end() {
        let mut seen = Vec::new();
        let mut record = |s: &str, f: f64| {
            seen.push((s.to_string(), f));
            true
        };
        load("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n".as_bytes(), &MaterialLibraries::default(), &mut Progress::new(&mut record))
            .unwrap();
        assert_eq!(seen.first().map(|s| s.0.as_str()), Some("parsing"));
        assert_eq!(seen.last(), Some(&("indexing".to_string(), 1.0)));
    }
}
