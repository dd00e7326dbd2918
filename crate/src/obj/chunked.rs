//! The threaded core's OBJ parse: the text cut after line ends into pieces of about [`PIECE`]
//! bytes (never inside a `\` continuation), each piece read on the pool into its own arrays —
//! the tokens and numbers, most of the work, which needs nothing from the pieces before it —
//! then joined in file order on the calling thread through the one pass's own face logic
//! ([`State`]): position, `vt` and `vn` indices resolved against the counts at their line
//! (negative ones counted back across borders), welding in order of first use, the current
//! part and material carried across borders, tallies renumbered to file lines. So the result
//! is the one pass's, bit for bit. A file with any error is read again in one pass, which
//! reports it: errors are rare, and the first in file order then needs no bookkeeping here.
//! Each batch of pieces is joined while the pool reads the next one.

use super::attributes::{slot_index, Colors};
use super::lines::{cut_text, read_lines_of_piece, LineReader};
use super::mtl::MaterialLibraries;
use super::number::fast_index;
use super::prepass::{
    directive, finish, keeps_hash, parse_normal, parse_texcoord, parse_vertex, resolve_index, split_corner, Parsed,
    Skipped, State,
};
use super::MAX_FACE_VERTICES;
use crate::error::{Error, Result};
use crate::progress::{Progress, ProgressStage};
use glam::Vec3;

/// Bytes per piece: large enough that a piece's arrays are few allocations, small enough that
/// a 35 MB file keeps every thread busy to the end.
pub(crate) const PIECE: usize = 1 << 20;

/// Pieces read at once, between progress reports.
const BATCH: usize = 8;

/// `vt`/`vn` slot codes besides an index: no slot (or an empty one), and one that names no
/// record whatever the count (not a number, or beyond i32).
const NO_SLOT: i32 = i32::MIN;
const BAD_SLOT: i32 = i32::MIN + 1;

#[derive(Clone, Copy, PartialEq, Eq)]
enum Kind {
    Vertex,
    Texcoord,
    Normal,
    Face,
}

/// The piece's lines in order, as runs of one kind and the state changes between them.
enum Op {
    Run(Kind, u32),
    Part(Option<String>),
    Material(String),
}

/// One piece as read, before the pieces before it are known.
#[derive(Default)]
struct Piece {
    lines: usize,
    positions: Vec<Vec3>,
    colors: Colors,
    uvs: Vec<[f32; 2]>,
    normals: Vec<[f32; 3]>,
    ops: Vec<Op>,
    /// Per face of 3 or more corners: its line in the piece, and where its corners end.
    face_lines: Vec<u32>,
    face_ends: Vec<u32>,
    /// Each corner's position index as written (nonzero).
    corners: Vec<i32>,
    /// Each corner's `vt` / `vn` slot code, from the piece's first corner with one on (empty
    /// before: a `v`-only file stores none).
    vt: Vec<i32>,
    vn: Vec<i32>,
    skipped: Skipped,
    /// The unknown keywords `skipped` names, in full.
    unknown: Vec<String>,
    libraries: Vec<String>,
    /// A line the one pass refuses.
    failed: bool,
}

impl Piece {
    fn run(&mut self, kind: Kind) {
        match self.ops.last_mut() {
            Some(Op::Run(k, n)) if *k == kind => *n += 1,
            _ => self.ops.push(Op::Run(kind, 1)),
        }
    }

    /// An `f` line; `Err` when the one pass would refuse it whatever came before.
    fn face(&mut self, rest: &str, line_no: usize) -> std::result::Result<(), ()> {
        let start = self.corners.len();
        let mut count = 0usize;
        let mut bad = false;
        for corner in rest.split_whitespace() {
            count += 1;
            if count > MAX_FACE_VERTICES {
                return Err(());
            }
            if bad {
                continue;
            }
            let (v, vt, vn) = split_corner(corner);
            let index =
                fast_index(v).or_else(|| v.parse().ok()).filter(|&i| i != 0).and_then(|i| i32::try_from(i).ok());
            let Some(index) = index else {
                bad = true;
                continue;
            };
            self.corners.push(index);
            for (slot, codes) in [(vt, &mut self.vt), (vn, &mut self.vn)] {
                let code = slot_code(slot);
                if code != NO_SLOT || !codes.is_empty() {
                    codes.resize(self.corners.len() - 1, NO_SLOT);
                    codes.push(code);
                }
            }
        }
        if count < 3 {
            self.corners.truncate(start);
            self.vt.truncate(start);
            self.vn.truncate(start);
            self.skipped.short_faces.add(line_no);
            return Ok(());
        }
        if bad {
            return Err(());
        }
        self.face_lines.push(line_no as u32);
        self.face_ends.push(self.corners.len() as u32);
        self.run(Kind::Face);
        Ok(())
    }
}

fn slot_code(slot: Option<&str>) -> i32 {
    match slot.filter(|s| !s.is_empty()) {
        None => NO_SLOT,
        Some(s) => slot_index(s).and_then(|i| i32::try_from(i).ok()).filter(|&i| i > BAD_SLOT).unwrap_or(BAD_SLOT),
    }
}

/// What a slot code names: the index written (`None`: no record can match).
fn slot_value(code: i32) -> Option<i64> {
    (code != BAD_SLOT).then_some(i64::from(code))
}

/// A piece's lines read into it.
struct PieceReader<'a> {
    p: Piece,
    libraries: &'a MaterialLibraries,
}

impl LineReader for PieceReader<'_> {
    #[inline]
    fn quick(&mut self, line_no: usize, _: usize, rest: &[u8]) -> Result<Option<usize>> {
        let p = &mut self.p;
        match rest.first() {
            Some(b'v') => {
                let Some((position, len)) = super::quick::vertex(rest) else { return Ok(None) };
                p.colors.push(p.positions.len(), None, line_no);
                p.positions.push(position);
                p.run(Kind::Vertex);
                Ok(Some(len))
            }
            // Once a corner in the piece had a slot, every corner stores its codes: the
            // general path keeps them.
            Some(b'f') if p.vt.is_empty() && p.vn.is_empty() => {
                let start = p.corners.len();
                let corners = &mut p.corners;
                let Some((_, len)) = super::quick::face(rest, |i| match i32::try_from(i) {
                    Ok(i) => {
                        corners.push(i);
                        true
                    }
                    Err(_) => false,
                }) else {
                    p.corners.truncate(start);
                    return Ok(None);
                };
                p.face_lines.push(line_no as u32);
                p.face_ends.push(p.corners.len() as u32);
                p.run(Kind::Face);
                Ok(Some(len))
            }
            _ => Ok(None),
        }
    }

    fn line(&mut self, line_no: usize, _: usize, raw: &str) -> Result<()> {
        let p = &mut self.p;
        // Never shown: the one pass words the error.
        let refused = |line: usize| Error::at(line, "refused");
        let Some((keyword, rest)) = directive(raw) else { return Ok(()) };
        match keyword {
            "v" => {
                let (position, color) = parse_vertex(rest, line_no)?;
                p.colors.push(p.positions.len(), color, line_no);
                p.positions.push(position);
                p.run(Kind::Vertex);
            }
            "vt" => {
                p.uvs.push(parse_texcoord(rest, line_no)?);
                p.run(Kind::Texcoord);
            }
            "vn" => {
                p.normals.push(parse_normal(rest, line_no)?);
                p.run(Kind::Normal);
            }
            "f" | "fo" => p.face(rest, line_no).map_err(|()| refused(line_no))?,
            "o" | "g" => {
                let name = rest.trim();
                p.ops.push(Op::Part((!name.is_empty()).then(|| name.to_string())));
            }
            "usemtl" => {
                if let Some(name) = p.skipped.usemtl(rest, line_no) {
                    p.ops.push(Op::Material(name.to_string()));
                }
            }
            "mtllib" => p.skipped.mtllib(rest, line_no, self.libraries, &mut p.libraries),
            other => {
                if p.skipped.other(other, line_no) {
                    p.unknown.push(other.to_string());
                }
            }
        }
        Ok(())
    }
}

fn read_piece(text: &str, libraries: &MaterialLibraries) -> Piece {
    let mut reader = PieceReader { p: Piece::default(), libraries };
    let lines = read_lines_of_piece(text, keeps_hash, &mut reader);
    let mut p = reader.p;
    match lines {
        Ok(n) => p.lines = n,
        Err(_) => p.failed = true,
    }
    let corners = p.corners.len();
    for codes in [&mut p.vt, &mut p.vn] {
        if !codes.is_empty() {
            codes.resize(corners, NO_SLOT);
        }
    }
    p
}

/// The pieces joined so far, and the counts at the end of the last.
struct Joined {
    s: State,
    skipped: Skipped,
    libraries: Vec<String>,
    lines: usize,
}

impl Joined {
    fn new(text: &str) -> Joined {
        let mut s = State::new(text.len() / 32, text.len() / 64);
        s.deferred = true;
        Joined { s, skipped: Skipped::default(), libraries: Vec::new(), lines: 0 }
    }

    /// Appends the next piece; false when a face refers to a record not defined before it.
    fn add(&mut self, p: Piece) -> bool {
        if p.failed {
            return false;
        }
        let s = &mut self.s;
        let base = self.lines;
        let (mut v, mut vt, mut vn) = (s.welder.raw_len(), s.uvs.values.len(), s.normals.values.len());
        s.colors.merge(p.colors, v, p.positions.len(), base);
        s.welder.extend(&p.positions);
        s.uvs.values.extend_from_slice(&p.uvs);
        s.normals.values.extend_from_slice(&p.normals);
        let mut face = 0usize;
        let mut start = 0usize;
        for op in p.ops {
            match op {
                Op::Run(Kind::Vertex, n) => v += n as usize,
                Op::Run(Kind::Texcoord, n) => vt += n as usize,
                Op::Run(Kind::Normal, n) => vn += n as usize,
                Op::Part(name) => s.set_part(name),
                Op::Material(name) => s.set_material(&name),
                Op::Run(Kind::Face, n) => {
                    let ends = &p.face_ends[face..face + n as usize];
                    let corners = &p.corners[start..*ends.last().expect("a run has a face") as usize];
                    // Nearly every run: plain positive indices of points already defined, no
                    // vt/vn; then no corner needs more than its fan.
                    let (lo, hi) = corners.iter().fold((i32::MAX, 0), |(lo, hi), &c| (lo.min(c), hi.max(c)));
                    if p.vt.is_empty() && p.vn.is_empty() && lo > 0 && hi as usize <= v {
                        s.add_run(p.face_lines[face] as usize + base, corners, ends, start);
                        start += corners.len();
                        face += n as usize;
                        continue;
                    }
                    for _ in 0..n {
                        let end = p.face_ends[face] as usize;
                        let line = p.face_lines[face] as usize + base;
                        s.corners.clear();
                        s.uvs.begin_face();
                        s.normals.begin_face();
                        let mut missing = (0usize, 0usize);
                        for (k, c) in (start..end).enumerate() {
                            let Some(raw) = resolve_index(i64::from(p.corners[c]), v) else { return false };
                            s.corners.push(raw);
                            if let Some(&code) = p.vt.get(c).filter(|&&c| c != NO_SLOT) {
                                missing.0 += s.uvs.corner_at(k, slot_value(code), vt) as usize;
                            }
                            if let Some(&code) = p.vn.get(c).filter(|&&c| c != NO_SLOT) {
                                missing.1 += s.normals.corner_at(k, slot_value(code), vn) as usize;
                            }
                        }
                        s.add_face(line, end - start, missing, &mut self.skipped);
                        start = end;
                        face += 1;
                    }
                }
            }
        }
        self.skipped.merge(p.skipped, &p.unknown, base);
        for key in p.libraries {
            if !self.libraries.contains(&key) {
                self.libraries.push(key);
            }
        }
        self.lines += p.lines;
        true
    }
}

/// The parse in pieces of about `piece` bytes; `None` when the one pass must read the file
/// (an error somewhere, whose wording and line it gives).
pub(crate) fn parse(
    text: &str,
    libraries: &MaterialLibraries,
    progress: &mut Progress,
    piece: usize,
) -> Result<Option<Parsed>> {
    let pieces = cut_text(text, piece);
    let mut joined = Joined::new(text);
    let mut read: Vec<Piece> = Vec::new();
    let mut batches = pieces.chunks(BATCH);
    loop {
        let batch = batches.next();
        if let Some(b) = batch {
            progress.report(ProgressStage::Parsing, b[0].start as f64 / text.len().max(1) as f64)?;
        }
        // The batch read on the pool while the one before is joined here.
        let ready = std::mem::take(&mut read);
        let (ok, next) = crate::par::join(
            || ready.into_iter().all(|p| joined.add(p)),
            || batch.map_or_else(Vec::new, |b| crate::par::map(b.to_vec(), |r| read_piece(&text[r], libraries))),
        );
        if !ok {
            return Ok(None);
        }
        if batch.is_none() {
            break;
        }
        read = next;
    }
    if !joined.s.weld_deferred() {
        return Ok(None);
    }
    progress.report(ProgressStage::Parsing, 1.0)?;
    finish(joined.s, joined.skipped, joined.libraries).map(Some)
}

/// The parse's phases on this pool, in ms (native profiles only): every piece read, the
/// join, the weld.
#[cfg(not(target_arch = "wasm32"))]
#[doc(hidden)]
pub fn phases(text: &str, libraries: &MaterialLibraries) -> Vec<(&'static str, f64)> {
    let t0 = std::time::Instant::now();
    let pieces = cut_text(text, PIECE);
    let read = crate::par::map(pieces, |r| read_piece(&text[r], libraries));
    let t1 = std::time::Instant::now();
    let mut joined = Joined::new(text);
    assert!(read.into_iter().all(|p| joined.add(p)));
    let t2 = std::time::Instant::now();
    // The peer in the same run, outside the phases (it once sat inside "join" and made the
    // join look four times its size): the lazy weld of the one pass over the same corners.
    let (raw, corners) = joined.s.deferred_corners();
    let t = std::time::Instant::now();
    let mut w = crate::weld::Welder::with_capacity(raw.len());
    w.extend(raw);
    let lazy: u32 = corners.iter().map(|&c| w.id(c as usize)).fold(0, u32::wrapping_add);
    let lazy_ms = t.elapsed().as_secs_f64() * 1e3;
    assert!(lazy != 1);
    drop(w);
    let t3 = std::time::Instant::now();
    assert!(joined.s.weld_deferred());
    let t4 = std::time::Instant::now();
    let parsed = finish(joined.s, joined.skipped, joined.libraries).unwrap();
    let t5 = std::time::Instant::now();
    assert!(!parsed.triangles.is_empty());
    let ms = |a: std::time::Instant, b: std::time::Instant| (b - a).as_secs_f64() * 1e3;
    let total = ms(t0, t2) + ms(t3, t5);
    vec![
        ("read", ms(t0, t1)),
        ("join", ms(t1, t2)),
        ("weld", ms(t3, t4)),
        ("lazy weld (peer)", lazy_ms),
        ("finish", ms(t4, t5)),
        ("total", total),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::obj::prepass::{one_pass, one_pass_with};

    /// Everything a parse gives, as text (floats by their bits through Debug's round trip).
    fn summary(r: Result<Parsed>) -> String {
        match r {
            Err(e) => format!("error {e}"),
            Ok(p) => format!(
                "{:?} {:?} {:?} {:?} {:?} {:?} {:?} {:?} {:?} {:?} {:?} {:?}",
                p.positions.iter().map(|v| v.to_array().map(f32::to_bits)).collect::<Vec<_>>(),
                p.triangles,
                p.triangle_parts,
                p.parts,
                p.triangle_materials,
                p.materials,
                p.runs,
                p.libraries,
                p.warnings,
                p.uvs,
                p.normals,
                p.colors,
            ),
        }
    }

    fn pieces(text: &str, piece: usize) -> Result<Parsed> {
        let libs = MaterialLibraries::default();
        match parse(text, &libs, &mut Progress::none(), piece)? {
            Some(p) => Ok(p),
            None => one_pass(text, &libs, &mut Progress::none()),
        }
    }

    /// Every piece size, from one byte (a border after every line) to the whole file, gives
    /// the one pass's result.
    fn same_at_every_piece_size(text: &str) {
        let whole = general(text);
        assert_eq!(summary(one_pass(text, &MaterialLibraries::default(), &mut Progress::none())), whole, "{text:?}");
        for piece in 1..text.len() + 2 {
            assert_eq!(summary(pieces(text, piece)), whole, "piece {piece} of {text:?}");
            // Only a file with an error goes back to the one pass.
            let joined = parse(text, &MaterialLibraries::default(), &mut Progress::none(), piece);
            assert_eq!(matches!(joined, Ok(Some(_))), !whole.starts_with("error"), "piece {piece}");
        }
    }

    /// The one pass with every line through the general path: the reference for the quick lines.
    fn general(text: &str) -> String {
        summary(one_pass_with(text, &MaterialLibraries::default(), &mut Progress::none(), false))
    }

    /// Plain `v`/`f` lines read from their bytes give what the general path gives: every shared
    /// model, in one pass and in pieces.
    #[test]
    fn quick_lines_are_the_general_path_on_the_shared_models() {
        let Some(dir) = crate::testing::models_dir() else { return };
        let mut files: Vec<_> = std::fs::read_dir(&dir).unwrap().map(|e| e.unwrap().path()).collect();
        files.retain(|f| f.extension().is_some_and(|e| e == "obj"));
        files.sort();
        assert!(files.len() >= 15, "{files:?}");
        for f in files {
            let bytes = std::fs::read(&f).unwrap();
            let text = crate::obj::lines::decode(&bytes).unwrap();
            let want = general(&text);
            assert_eq!(summary(one_pass(&text, &MaterialLibraries::default(), &mut Progress::none())), want, "{f:?}");
            assert_eq!(summary(pieces(&text, 1 << 12)), want, "{f:?} in pieces");
        }
    }

    proptest::proptest! {
        #![proptest_config(proptest::prelude::ProptestConfig::with_cases(300))]

        /// Lines near the quick forms (and just outside them), in any order: the quick reader
        /// declines exactly what it cannot read, and the rest is the general path's.
        #[test]
        fn quick_lines_are_the_general_path(lines in proptest::collection::vec(proptest::sample::select(vec![
            "v 1.5 -2.25 0.000000", "v -0.0 0 1", "v\t0.1\t0.2\t0.3 ", "v 1 2 3 4", "v 1 2 3 1 0 0", "v 1e3 2 3",
            "v 1 2", "v 1 2 3 # c", "v 123456789012345678901 0 0", "v 0.1 0.2 0.3\r", "f 1 2 3", "f 1 2 3 4 5",
            "f -1 -2 -3", "f 1 2", "f 1/1 2/1 3/1", "f 3 2 1 \\", "f 1 2 99", "f 0 1 2", "f 1 2 3 # q", "vt 0 0",
            "vn 0 0 1", "g a", "usemtl m", "# c", "", "  f 1 2 3", "f 1 2 3\r", "fo 1 2 3",
        ]), 0..24)) {
            let text = lines.join("\n");
            let want = general(&text);
            proptest::prop_assert_eq!(summary(one_pass(&text, &MaterialLibraries::default(), &mut Progress::none())), want.clone(), "{:?}", text);
            proptest::prop_assert_eq!(summary(pieces(&text, 7)), want, "{:?} in pieces", text);
        }
    }

    #[test]
    fn borders_anywhere_change_nothing() {
        // A continuation across a line end, CRLF and a lone CR, negative indices reaching back
        // over borders, usemtl and g just before faces, vt/vn streams starting mid-file,
        // colours starting late, short faces, unknown directives, dangling references.
        same_at_every_piece_size(concat!(
            "v 0 0 0\r\nv 1 0 0\r\nv 0 1 \\\r\n0\nv 0 0 1\rvt 0 0\n",
            "g a\nusemtl red\nf 1 2 3\nf -4 -3 -1\nusemtl blue\nf 1/1 2/1 3/1\n",
            "o b\nvn 0 0 1\nf 2//1 3//1 4//-1\nf 1 2\nl 1 2\nt x\nzz\nt y\n",
            "v 1 1 1 1 0 0\nf -1 -2 -3 -4\nf 1/9 2/1/1 3/x/2\nusemtl\ng\nusemtl blue\nf 5 4 3\n",
        ));
    }

    #[test]
    fn unknown_names_are_the_first_five_of_the_file() {
        let long = "x".repeat(30);
        same_at_every_piece_size(&format!(
            "v 0 0 0\nv 1 0 0\nv 0 1 0\na1\na2\n{long}\na1\n{long}\na3\na4\na5\nf 1 2 3\n"
        ));
    }

    #[test]
    fn errors_are_the_one_pass_errors() {
        for text in [
            "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\nv 0 0 1\n",
            "v 0 0 0\nv 1 0 0\nv 0 1 0\nf -4 1 2\n",
            "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 0 2\n",
            "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 x\nv nan 0 0\n",
            "v 0 0 0\nv 1 nan 0\nf 1 2 3\n",
            "v 0 0 0\nf 1 99\nv 1 0 0\n",
            "# nothing\n",
        ] {
            same_at_every_piece_size(text);
        }
    }
}
