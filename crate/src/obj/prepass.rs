//! The one pass over the OBJ text: validation with line numbers, and the parse itself.
//!
//! It used to clean the text and re-serialise it for tobj, which then parsed it again; now it
//! parses `v` and `f` straight into arrays (tobj only reads the `.mtl`), with tobj's semantics:
//! polygons fan from their first corner in file order, negative indices count back from the
//! last `v` before the face, `o`/`g` name parts, `usemtl` switches the material of the
//! following faces (across `o`/`g`). Errors: NaN/Inf or coordinates overflowing f32, `w = 0`,
//! vertex indices out of range or forward, faces over [`MAX_FACE_VERTICES`]. Skipped and
//! counted: faces under 3 corners, `l`, `p`, free-form and unknown directives, `vt`/`vn`
//! references to records that do not exist. `vt`/`vn` records and `v x y z r g b` colours are
//! kept ([`super::attributes`]); a malformed one is an error with its line, like a `v`.

use super::attributes::{Colors, Stream};
use super::lines::{read_lines, LineReader};
use super::mtl::{file_key, MaterialLibraries};
use super::number::{fast_f32, fast_index};
use super::MAX_FACE_VERTICES;
use crate::error::{Error, Result};
use crate::mesh::{CornerAttribute, Material, Part};
use crate::progress::{Progress, ProgressStage};
use crate::weld::Welder;
use ahash::AHashMap as HashMap;
use glam::Vec3;
use std::fmt::Write as _;

/// What the pass read: welded geometry, parts and material runs, and what it skipped.
pub(crate) struct Parsed {
    pub positions: Vec<Vec3>,
    pub triangles: Vec<[u32; 3]>,
    pub triangle_parts: Vec<u32>,
    pub parts: Vec<Part>,
    pub triangle_materials: Vec<u32>,
    /// Names only; colours are filled in from the libraries afterwards.
    pub materials: Vec<Material>,
    /// `(part, material)` at each change, in file order: a part's colour is that of its first
    /// coloured material.
    pub runs: Vec<(u32, u32)>,
    /// Libraries named by `mtllib` and supplied, in order, without repeats.
    pub libraries: Vec<String>,
    pub warnings: Vec<String>,
    /// Per corner, with [`crate::mesh::MISSING`] where a face had none.
    pub uvs: Option<CornerAttribute<2>>,
    pub normals: Option<CornerAttribute<3>>,
    /// Per welded position.
    pub colors: Option<Vec<[f32; 3]>>,
}

/// A kind of skipped line: how many, and where the first one was.
#[derive(Default, Clone)]
pub(crate) struct Tally {
    count: usize,
    first_line: usize,
}

impl Tally {
    pub(crate) fn add(&mut self, line: usize) {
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
pub(crate) struct Skipped {
    pub(crate) short_faces: Tally,
    polylines: Tally,
    points: Tally,
    empty_usemtl: Tally,
    free_form: Tally,
    unknown: Tally,
    unknown_names: Vec<String>,
    missing_libraries: Vec<(String, usize)>,
    dangling_vt: Tally,
    dangling_vn: Tally,
}

impl Skipped {
    /// A directive that adds no geometry: counted (or ignored) by kind. Returns whether it
    /// was an unknown keyword the warning will name.
    pub(crate) fn other(&mut self, keyword: &str, line_no: usize) -> bool {
        match keyword {
            "l" => self.polylines.add(line_no),
            "p" => self.points.add(line_no),
            // File normals are not used (normals are recomputed from the welded surface);
            // smoothing and merging groups and the display directives change no geometry.
            "vp" | "s" | "mg" | "lod" | "usemap" | "maplib" | "bevel" | "c_interp" | "d_interp" | "shadow_obj"
            | "trace_obj" | "ctech" | "stech" => {}
            "cstype" | "deg" | "bmat" | "step" | "curv" | "curv2" | "surf" | "parm" | "trim" | "hole" | "scrv"
            | "sp" | "end" | "con" => self.free_form.add(line_no),
            other => {
                self.unknown.add(line_no);
                return self.note_unknown(other);
            }
        }
        false
    }

    /// Keeps the first five unknown keywords (shortened), as the warning names them; returns
    /// whether `name` was kept.
    pub(crate) fn note_unknown(&mut self, name: &str) -> bool {
        let kept = self.unknown_names.len() < 5 && !self.unknown_names.iter().any(|n| n == name);
        if kept {
            self.unknown_names.push(name.chars().take(24).collect());
        }
        kept
    }

    /// Adds a later piece's tallies (its lines count from `line_base + 1`); `unknown` are the
    /// keywords that piece kept, in full.
    pub(crate) fn merge(&mut self, later: Skipped, unknown: &[String], line_base: usize) {
        for (mine, theirs) in [
            (&mut self.short_faces, &later.short_faces),
            (&mut self.polylines, &later.polylines),
            (&mut self.points, &later.points),
            (&mut self.empty_usemtl, &later.empty_usemtl),
            (&mut self.free_form, &later.free_form),
            (&mut self.unknown, &later.unknown),
            (&mut self.dangling_vt, &later.dangling_vt),
            (&mut self.dangling_vn, &later.dangling_vn),
        ] {
            mine.merge(theirs, line_base);
        }
        // The first five of the whole file are among the first five each piece kept.
        for name in unknown {
            self.note_unknown(name);
        }
        self.missing_libraries.extend(later.missing_libraries.into_iter().map(|(n, l)| (n, l + line_base)));
    }

    /// A `usemtl` line's name: empty ones are counted, others returned.
    pub(crate) fn usemtl<'a>(&mut self, rest: &'a str, line_no: usize) -> Option<&'a str> {
        let name = rest.trim();
        if name.is_empty() {
            self.empty_usemtl.add(line_no);
            return None;
        }
        Some(name)
    }

    /// An `mtllib` line: each library named is found among the supplied ones (its key kept
    /// once, in order) or recorded as missing.
    pub(crate) fn mtllib(
        &mut self,
        rest: &str,
        line_no: usize,
        libraries: &MaterialLibraries,
        found: &mut Vec<String>,
    ) {
        let rest = rest.trim();
        // A name may hold spaces, and several names may share a line: try the whole
        // rest first, then its words.
        let names: Vec<&str> =
            if libraries.get(rest).is_some() { vec![rest] } else { rest.split_whitespace().collect() };
        for name in names {
            if libraries.get(name).is_some() {
                let key = file_key(name);
                if !found.contains(&key) {
                    found.push(key);
                }
            } else {
                self.missing_libraries.push((name.to_string(), line_no));
            }
        }
    }
}

/// A logical line's keyword and the rest after it, or `None` for a blank or comment line. A
/// trailing `# comment` ends a data line, but names keep their `#`.
#[inline]
pub(crate) fn directive(raw: &str) -> Option<(&str, &str)> {
    let trimmed = raw.trim_start();
    let keyword = trimmed.split(|c: char| c.is_whitespace()).next().unwrap_or("");
    if keyword.is_empty() || keyword.starts_with('#') {
        return None;
    }
    let (line, keyword) = if keeps_hash(keyword) {
        (trimmed, keyword)
    } else {
        // A byte scan: `split('#')`'s searcher costs more than these short lines.
        let line = match trimmed.bytes().position(|b| b == b'#') {
            Some(at) => &trimmed[..at],
            None => trimmed,
        };
        (line, line.split(|c: char| c.is_whitespace()).next().unwrap_or(""))
    };
    Some((keyword, &line[keyword.len()..]))
}

/// A face corner's slots: `v`, `v/vt`, `v//vn`, `v/vt/vn` (the common `v` alone skips the
/// splitter).
#[inline]
pub(crate) fn split_corner(corner: &str) -> (&str, Option<&str>, Option<&str>) {
    match corner.bytes().position(|b| b == b'/') {
        None => (corner, None, None),
        Some(at) => {
            let mut slots = corner[at + 1..].split('/');
            let vt = slots.next();
            (&corner[..at], vt, slots.next())
        }
    }
}

impl Tally {
    /// Adds a later piece's tally, whose lines count from `line_base + 1`.
    pub(crate) fn merge(&mut self, later: &Tally, line_base: usize) {
        if later.count > 0 {
            self.add_many(later.first_line + line_base, later.count);
        }
    }

    /// `n` more on `line` (nothing when `n` is 0).
    pub(crate) fn add_many(&mut self, line: usize, n: usize) {
        if n > 0 {
            if self.count == 0 {
                self.first_line = line;
            }
            self.count += n;
        }
    }
}

/// Keywords whose line is a name, so a `#` in it is text, not a comment.
pub(crate) fn keeps_hash(keyword: &str) -> bool {
    matches!(keyword, "o" | "g" | "usemtl" | "mtllib")
}

/// What the parse builds, line after line (the one pass here, or the pieces joined in order,
/// [`super::chunked`]).
pub(crate) struct State {
    pub welder: Welder,
    pub uvs: Stream<2>,
    pub normals: Stream<3>,
    pub colors: Colors,
    triangles: Vec<[u32; 3]>,
    triangle_parts: Vec<u32>,
    triangle_materials: Vec<u32>,
    parts: Vec<Part>,
    part_ids: HashMap<Option<String>, u32>,
    materials: Vec<Material>,
    material_ids: HashMap<Option<String>, u32>,
    /// The current `o`/`g` name and `usemtl` name; their ids are made at the first face.
    part_name: Option<String>,
    part: Option<u32>,
    material_name: Option<String>,
    material: Option<u32>,
    runs: Vec<(u32, u32)>,
    last_run: (u32, u32),
    /// Raw position indices of the face being read.
    pub corners: Vec<usize>,
    faces: usize,
    /// Triangles keep raw position indices, welded all at once at the end
    /// ([`State::weld_deferred`]): the pieces' join, whose weld runs on the pool.
    pub deferred: bool,
}

impl State {
    /// Empty, with room for about `triangles` triangles and `raw` raw positions.
    pub fn new(triangles: usize, raw: usize) -> State {
        State {
            welder: Welder::with_capacity(raw),
            uvs: Stream::new(),
            normals: Stream::new(),
            colors: Colors::default(),
            triangles: Vec::with_capacity(triangles),
            triangle_parts: Vec::with_capacity(triangles),
            triangle_materials: Vec::with_capacity(triangles),
            parts: Vec::new(),
            part_ids: HashMap::new(),
            materials: Vec::new(),
            material_ids: HashMap::new(),
            part_name: None,
            part: None,
            material_name: None,
            material: None,
            runs: Vec::new(),
            last_run: (u32::MAX, u32::MAX),
            corners: Vec::new(),
            faces: 0,
            deferred: false,
        }
    }

    /// An `o`/`g` line.
    pub fn set_part(&mut self, name: Option<String>) {
        self.part_name = name;
        self.part = None;
    }

    /// A `usemtl` line with a name.
    pub fn set_material(&mut self, name: &str) {
        if self.material_name.as_deref() != Some(name) {
            self.material_name = Some(name.to_string());
            self.material = None;
        }
    }

    /// Ends a face of `count` corners read on `line_no`, whose raw positions are in
    /// `self.corners` and whose stream corners were given: its tallies, part and material, the
    /// streams' index and the fan.
    #[inline]
    pub fn add_face(&mut self, line_no: usize, count: usize, missing: (usize, usize), skipped: &mut Skipped) {
        skipped.dangling_vt.add_many(line_no, missing.0);
        skipped.dangling_vn.add_many(line_no, missing.1);
        let part = self.part();
        let material = self.material();
        if (part, material) != self.last_run {
            self.runs.push((part, material));
            self.last_run = (part, material);
        }
        self.uvs.end_face(line_no, self.triangles.len(), count);
        self.normals.end_face(line_no, self.triangles.len(), count);
        let (deferred, welder) = (self.deferred, &mut self.welder);
        let mut id = |raw: usize| if deferred { raw as u32 } else { welder.id(raw) };
        let first = id(self.corners[0]);
        let mut prev = id(self.corners[1]);
        for k in 2..self.corners.len() {
            let next = id(self.corners[k]);
            self.triangles.push([first, prev, next]);
            prev = next;
        }
        let n = count - 2;
        // Nearly every face is a triangle: a push, not an `extend`'s reserve and loop.
        if n == 1 {
            self.triangle_parts.push(part);
            self.triangle_materials.push(material);
        } else {
            self.triangle_parts.extend(std::iter::repeat_n(part, n));
            self.triangle_materials.extend(std::iter::repeat_n(material, n));
        }
        self.faces += 1;
    }

    /// A run of faces from one piece, the first on `line_no`, whose corners (ending at `ends`,
    /// counted from `base`) are all positive indices of raw positions defined before them and
    /// which name no `vt`/`vn`: [`State::add_face`] for each, in bulk (a deferred state only:
    /// the triangles keep raw indices).
    pub fn add_run(&mut self, line_no: usize, corners: &[i32], ends: &[u32], base: usize) {
        debug_assert!(self.deferred);
        let faces = ends.len();
        let part = self.part();
        let material = self.material();
        if (part, material) != self.last_run {
            self.runs.push((part, material));
            self.last_run = (part, material);
        }
        let first_triangle = self.triangles.len();
        let raw = |c: i32| c as u32 - 1;
        if corners.len() == 3 * faces {
            self.triangles.extend(corners.chunks_exact(3).map(|c| [raw(c[0]), raw(c[1]), raw(c[2])]));
        } else {
            let mut start = 0usize;
            for &end in ends {
                let end = end as usize - base;
                let f = &corners[start..end];
                for k in 2..f.len() {
                    self.triangles.push([raw(f[0]), raw(f[k - 1]), raw(f[k])]);
                }
                start = end;
            }
        }
        let n = self.triangles.len() - first_triangle;
        self.uvs.skip_faces(line_no, faces, n);
        self.normals.skip_faces(line_no, faces, n);
        self.triangle_parts.extend(std::iter::repeat_n(part, n));
        self.triangle_materials.extend(std::iter::repeat_n(material, n));
        self.faces += faces;
    }

    /// Welds a deferred state's triangles on the pool, numbering as the one pass does; false
    /// when they are too many for it.
    pub fn weld_deferred(&mut self) -> bool {
        let remap = self.colors.any();
        self.welder.weld_all(self.triangles.as_flattened_mut(), remap)
    }

    /// A deferred state's raw positions and corners (the native profile's peer weld).
    #[cfg(not(target_arch = "wasm32"))]
    pub fn deferred_corners(&self) -> (&[Vec3], &[u32]) {
        (self.welder.raw(), self.triangles.as_flattened())
    }

    fn part(&mut self) -> u32 {
        if let Some(p) = self.part {
            return p;
        }
        let name = self.part_name.clone();
        let parts = &mut self.parts;
        let id = *self.part_ids.entry(name.clone()).or_insert_with(|| {
            parts.push(Part { name, color: None });
            parts.len() as u32 - 1
        });
        self.part = Some(id);
        id
    }

    fn material(&mut self) -> u32 {
        if let Some(m) = self.material {
            return m;
        }
        let name = self.material_name.clone();
        let materials = &mut self.materials;
        let id = *self.material_ids.entry(name.clone()).or_insert_with(|| {
            materials.push(Material { name, ..Material::default() });
            materials.len() as u32 - 1
        });
        self.material = Some(id);
        id
    }
}

pub(crate) fn parse(
    text: &str,
    libraries: &MaterialLibraries,
    progress: &mut Progress,
    piece: usize,
) -> Result<Parsed> {
    // On the pool the text is read in pieces of `piece` bytes (same result, bit for bit).
    if crate::par::threads() > 1 {
        if let Some(parsed) = super::chunked::parse(text, libraries, progress, piece)? {
            return Ok(parsed);
        }
    }
    one_pass(text, libraries, progress)
}

/// The parse in one pass over the text, in order: the reference the pieces are joined to.
pub(crate) fn one_pass(text: &str, libraries: &MaterialLibraries, progress: &mut Progress) -> Result<Parsed> {
    one_pass_with(text, libraries, progress, true)
}

/// [`one_pass`], with plain `v`/`f` lines read from their bytes ([`super::quick`]) or, with
/// `quick` false, every line through the general path (what the tests compare it to).
pub(crate) fn one_pass_with(
    text: &str,
    libraries: &MaterialLibraries,
    progress: &mut Progress,
    quick: bool,
) -> Result<Parsed> {
    // Rough sizes from the text length (a triangle's `f` line and half a `v` line take about
    // 30 bytes in typical files), so the big arrays rarely reallocate; about half as many `v`
    // lines as triangles, ~30 bytes each: text/64 covers the usual file, and one with more `v`
    // lines grows past it as before.
    let mut pass = OnePass {
        s: State::new(text.len() / 32, text.len() / 64),
        skipped: Skipped::default(),
        found_libraries: Vec::new(),
        next_report: 0,
        text_len: text.len(),
        libraries,
        progress,
        quick,
    };
    read_lines(text, keeps_hash, &mut pass)?;
    pass.progress.report(ProgressStage::Parsing, 1.0)?;
    finish(pass.s, pass.skipped, pass.found_libraries)
}

/// The one pass's state while it reads the lines.
struct OnePass<'a, 'p> {
    s: State,
    skipped: Skipped,
    found_libraries: Vec<String>,
    next_report: usize,
    text_len: usize,
    libraries: &'a MaterialLibraries,
    progress: &'a mut Progress<'p>,
    quick: bool,
}

impl OnePass<'_, '_> {
    #[inline]
    fn report(&mut self, byte_pos: usize) -> Result<()> {
        if byte_pos >= self.next_report {
            self.progress.report(ProgressStage::Parsing, byte_pos as f64 / self.text_len.max(1) as f64)?;
            self.next_report = byte_pos + (1 << 20);
        }
        Ok(())
    }
}

impl LineReader for OnePass<'_, '_> {
    #[inline]
    fn quick(&mut self, line_no: usize, byte_pos: usize, rest: &[u8]) -> Result<Option<usize>> {
        if !self.quick {
            return Ok(None);
        }
        self.report(byte_pos)?;
        let s = &mut self.s;
        let len = match rest.first() {
            Some(b'v') => {
                let Some((p, len)) = super::quick::vertex(rest) else { return Ok(None) };
                s.colors.push(s.welder.raw_len(), None, line_no);
                s.welder.push(p);
                len
            }
            Some(b'f') => {
                let defined = s.welder.raw_len() as u64;
                s.corners.clear();
                let corners = &mut s.corners;
                let Some((count, len)) = super::quick::face(rest, |i| {
                    corners.push(i as usize - 1);
                    i <= defined
                }) else {
                    return Ok(None);
                };
                s.uvs.begin_face();
                s.normals.begin_face();
                s.add_face(line_no, count, (0, 0), &mut self.skipped);
                len
            }
            _ => return Ok(None),
        };
        Ok(Some(len))
    }

    fn line(&mut self, line_no: usize, byte_pos: usize, raw: &str) -> Result<()> {
        self.report(byte_pos)?;
        let Some((keyword, rest)) = directive(raw) else { return Ok(()) };
        let (s, skipped) = (&mut self.s, &mut self.skipped);
        match keyword {
            "v" => {
                let (p, color) = parse_vertex(rest, line_no)?;
                s.colors.push(s.welder.raw_len(), color, line_no);
                s.welder.push(p);
            }
            "vt" => s.uvs.values.push(parse_texcoord(rest, line_no)?),
            "vn" => s.normals.values.push(parse_normal(rest, line_no)?),
            "f" | "fo" => {
                let defined = s.welder.raw_len();
                s.corners.clear();
                let mut count = 0usize;
                // The first bad corner; reported only for a face that is neither too short
                // (skipped, whatever it holds) nor too long (refused for its size).
                let mut bad: Option<Error> = None;
                let (mut missing_vt, mut missing_vn) = (0usize, 0usize);
                s.uvs.begin_face();
                s.normals.begin_face();
                for corner in rest.split_whitespace() {
                    count += 1;
                    if count > MAX_FACE_VERTICES || bad.is_some() {
                        continue;
                    }
                    let (v, vt, vn) = split_corner(corner);
                    match position_index(v, corner, defined, line_no) {
                        Ok(raw_index) => s.corners.push(raw_index),
                        Err(e) => bad = Some(e),
                    }
                    missing_vt += s.uvs.corner(count - 1, vt) as usize;
                    missing_vn += s.normals.corner(count - 1, vn) as usize;
                }
                if count > MAX_FACE_VERTICES {
                    return Err(too_many_corners(line_no, count));
                }
                if count < 3 {
                    skipped.short_faces.add(line_no);
                    return Ok(());
                }
                if let Some(e) = bad {
                    return Err(e);
                }
                s.add_face(line_no, count, (missing_vt, missing_vn), skipped);
            }
            "o" | "g" => {
                let name = rest.trim();
                s.set_part((!name.is_empty()).then(|| name.to_string()));
            }
            "usemtl" => {
                if let Some(name) = skipped.usemtl(rest, line_no) {
                    s.set_material(name);
                }
            }
            "mtllib" => skipped.mtllib(rest, line_no, self.libraries, &mut self.found_libraries),
            other => {
                skipped.other(other, line_no);
            }
        }
        Ok(())
    }
}

pub(crate) fn too_many_corners(line_no: usize, count: usize) -> Error {
    Error::at(line_no, format!("face has {count} vertices; faces over {MAX_FACE_VERTICES} are refused"))
}

/// The parse's end: refuses a file without faces, else the arrays, streams and warnings.
pub(crate) fn finish(mut s: State, skipped: Skipped, found_libraries: Vec<String>) -> Result<Parsed> {
    if s.faces == 0 {
        let mut detail = format!("{} vertices and no polygon of 3 or more vertices", s.welder.raw_len());
        let mut extra = Vec::new();
        skipped.short_faces.describe("faces with fewer than 3 vertices", &mut extra);
        skipped.polylines.describe("polylines", &mut extra);
        skipped.points.describe("point elements", &mut extra);
        if !extra.is_empty() {
            let _ = write!(detail, "; skipped {}", extra.join(", "));
        }
        return Err(Error::NoFaces { detail });
    }
    s.triangles.shrink_to_fit();
    s.triangle_parts.shrink_to_fit();
    s.triangle_materials.shrink_to_fit();
    let mut warnings = skipped.into_warnings();
    let triangles = s.triangles.len();
    let uvs_without = std::mem::take(&mut s.uvs.faces_without);
    let uvs = uvs_without.partial(
        s.uvs.finish(triangles),
        "faces without texture coordinates (vt) in a file whose other faces have them",
        "their corners get UV (0, 0)",
        &mut warnings,
    );
    let normals_without = std::mem::take(&mut s.normals.faces_without);
    let normals = normals_without.partial(
        s.normals.finish(triangles),
        "faces without normals (vn) in a file whose other faces have them",
        "their corners get computed normals",
        &mut warnings,
    );
    let colorless = std::mem::take(&mut s.colors.colorless);
    let colors = s.colors.finish(s.welder.remap(), s.welder.positions().len()).map(|(colors, conflicts)| {
        colorless.describe_into(
            "vertices without a colour in a file whose other vertices have one",
            "shown white",
            &mut warnings,
        );
        if conflicts > 0 {
            warnings.push(format!(
                "vertices at one position with different colours: {conflicts}; merged, the first colour kept"
            ));
        }
        colors
    });
    Ok(Parsed {
        positions: s.welder.into_positions(),
        triangles: s.triangles,
        triangle_parts: s.triangle_parts,
        parts: s.parts,
        triangle_materials: s.triangle_materials,
        materials: s.materials,
        runs: s.runs,
        libraries: found_libraries,
        warnings,
        uvs,
        normals,
        colors,
    })
}

impl Tally {
    /// "what: N (first at line L); then" when there are any.
    fn describe_into(&self, what: &str, then: &str, out: &mut Vec<String>) {
        let mut one = Vec::new();
        self.describe(what, &mut one);
        out.extend(one.into_iter().map(|s| format!("{s}; {then}")));
    }

    /// The stream's attribute, warning about these faces when it exists (a file without any
    /// is simply without the attribute).
    fn partial<A>(&self, attribute: Option<A>, what: &str, then: &str, out: &mut Vec<String>) -> Option<A> {
        if attribute.is_some() {
            self.describe_into(what, then, out);
        }
        attribute
    }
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
        self.dangling_vt.describe("ignored face references to missing texture coordinates (vt)", &mut w);
        self.dangling_vn.describe("ignored face references to missing normals (vn)", &mut w);
        for (name, line) in self.missing_libraries {
            w.push(format!(
                "material library '{name}' (line {line}) was not given: open it together with the .obj to see its colours"
            ));
        }
        w
    }
}

fn shorten(token: &str) -> String {
    let mut s: String = token.chars().take(32).collect();
    if s.len() < token.len() {
        s.push('…');
    }
    s
}

pub(crate) fn parse_number(token: &str, line: usize, what: &str) -> Result<f32> {
    if let Some(value) = fast_f32(token) {
        return Ok(value);
    }
    let value: f32 =
        token.parse().map_err(|_| Error::at(line, format!("{what} '{}' is not a number", shorten(token))))?;
    if value.is_finite() {
        return Ok(value);
    }
    let word = token.trim_start_matches(['+', '-']).to_ascii_lowercase();
    if value.is_infinite() && word != "inf" && word != "infinity" {
        // A finite decimal beyond f32's range (`1e39`, `1e308`): finite, just too big.
        return Err(Error::at(line, format!("{what} '{}' overflows 32-bit floats (largest ±3.4e38)", shorten(token))));
    }
    Err(Error::at(line, format!("{what} '{}' is not finite", shorten(token))))
}

/// `vt u [v [w]]` (v defaults to 0; w is dropped).
pub(crate) fn parse_texcoord(rest: &str, line: usize) -> Result<[f32; 2]> {
    let mut uv = [0.0f32; 2];
    let mut n = 0;
    for (k, t) in rest.split_whitespace().enumerate() {
        if k < 3 {
            let what = ["texture coordinate u", "texture coordinate v", "texture coordinate w"][k];
            let value = parse_number(t, line, what)?;
            if k < 2 {
                uv[k] = value;
            }
        }
        n += 1;
    }
    if !(1..=3).contains(&n) {
        return Err(Error::at(line, format!("texture coordinate has {n} numbers; expected 1 to 3 (u [v [w]])")));
    }
    Ok(uv)
}

/// `vn x y z`, kept as written (not renormalised).
pub(crate) fn parse_normal(rest: &str, line: usize) -> Result<[f32; 3]> {
    let mut n = [0.0f32; 3];
    let mut count = 0;
    for (k, t) in rest.split_whitespace().enumerate() {
        if k < 3 {
            n[k] = parse_number(t, line, ["normal x", "normal y", "normal z"][k])?;
        }
        count += 1;
    }
    if count != 3 {
        return Err(Error::at(line, format!("normal has {count} numbers; expected 3 (x y z)")));
    }
    Ok(n)
}

/// `v x y z [w]` or `v x y z r g b [a]` (the colour is kept, the alpha checked and dropped).
pub(crate) fn parse_vertex(rest: &str, line: usize) -> Result<(Vec3, Option<[f32; 3]>)> {
    let mut tokens = [""; 8];
    let mut n = 0;
    for t in rest.split_whitespace() {
        if n < tokens.len() {
            tokens[n] = t;
        }
        n += 1;
    }
    if n < 3 {
        return Err(Error::at(line, format!("vertex needs 3 coordinates, found {n}")));
    }
    let mut p = [0.0f32; 3];
    for (k, axis) in ["x", "y", "z"].iter().enumerate() {
        p[k] = match fast_f32(tokens[k]) {
            Some(v) => v,
            None => parse_number(tokens[k], line, &format!("vertex {axis} coordinate"))?,
        };
    }
    let mut color = None;
    match n {
        3 => {}
        4 => {
            let w = parse_number(tokens[3], line, "vertex weight w")?;
            if w == 0.0 {
                return Err(Error::at(line, "vertex weight w is 0"));
            }
            p = p.map(|c| c / w);
            if p.iter().any(|c| !c.is_finite()) {
                return Err(Error::at(line, "vertex coordinate divided by w overflows 32-bit floats"));
            }
        }
        6 | 7 => {
            let mut c = [0.0f32; 3];
            for (k, t) in tokens[3..n].iter().enumerate() {
                let value = parse_number(t, line, "vertex colour")?;
                if k < 3 {
                    c[k] = value;
                }
            }
            color = Some(c);
        }
        n => {
            return Err(Error::at(
                line,
                format!("vertex has {n} numbers; expected 3 (x y z), 4 (x y z w) or 6 (x y z r g b)"),
            ))
        }
    }
    Ok((Vec3::from_array(p), color))
}

/// The 0-based raw position index of a face corner's `v` slot, checked against the `defined`
/// vertices before this line.
fn position_index(slot: &str, corner: &str, defined: usize, line: usize) -> Result<usize> {
    let index: i64 = match fast_index(slot) {
        Some(i) => i,
        None => slot
            .parse()
            .map_err(|_| Error::at(line, format!("face corner '{}' has no valid vertex index", shorten(corner))))?,
    };
    if index == 0 {
        return Err(Error::at(line, "face refers to vertex 0; OBJ indices start at 1"));
    }
    resolve_index(index, defined).ok_or_else(|| {
        Error::at(line, format!("face refers to vertex {index}, but {defined} vertices are defined before this line"))
    })
}

/// The 0-based raw position a nonzero index names among the `defined` before its line
/// (negative: counted back from the last), if there is one.
#[inline]
pub(crate) fn resolve_index(index: i64, defined: usize) -> Option<usize> {
    let resolved = if index < 0 { defined as i64 + index + 1 } else { index };
    (resolved >= 1 && resolved <= defined as i64).then(|| resolved as usize - 1)
}
