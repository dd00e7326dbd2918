//! The load limits ([`LIMITS`]: file bytes, triangles) checked **before** a parse allocates, so
//! an over-limit file answers `limit` at once instead of building most of a mesh first (a
//! 64 MB OBJ of 8M one-line faces used to parse to ~200 MB of arrays before being refused).
//!
//! Before the parse: the byte count, and [`triangles_at_least`], a cheap lower bound on the
//! triangles the parse would make (one pass over the bytes, no allocation). After it, the exact
//! count ([`check_mesh`]) for what the bound cannot see.

use crate::error::{Error, Result};
use crate::formats::{detect, stl, Format};
use crate::schema::LIMITS;

/// `limit` when the file is over the byte limit or surely over the triangle limit.
pub fn check_before_parse(name: &str, bytes: &[u8]) -> Result<()> {
    if bytes.len() > LIMITS.max_file_bytes {
        return Err(Error::Limit(format!(
            "the file has {} bytes; the limit is {} bytes",
            bytes.len(),
            LIMITS.max_file_bytes
        )));
    }
    let format = detect(name, bytes);
    // The lower bound reads every line; an upper bound that is one word-at-a-time count spares
    // that for every OBJ under the limit (a 1M-triangle file's 37 MB took longer to count than
    // to copy in).
    if format == Format::Obj && obj_triangles_at_most(bytes) <= LIMITS.max_triangles {
        return Ok(());
    }
    let at_least = triangles_at_least(format, bytes);
    if at_least > LIMITS.max_triangles {
        return Err(Error::Limit(format!(
            "the file has at least {at_least} triangles; the limit is {}",
            LIMITS.max_triangles
        )));
    }
    Ok(())
}

/// `limit` when a parsed mesh is over the triangle limit.
pub fn check_mesh(triangles: usize) -> Result<()> {
    if triangles > LIMITS.max_triangles {
        return Err(Error::Limit(format!(
            "the model has {triangles} triangles; the limit is {}",
            LIMITS.max_triangles
        )));
    }
    Ok(())
}

/// Never more than the parse makes: a binary STL's record count (each record is a triangle);
/// for OBJ (UTF-8) Σ (corners − 2) over the `f` lines that are whole physical lines (the parse
/// fans each `f` of k ≥ 3 corners into k − 2 triangles; a line continued with `\`, or continuing
/// one, is left out rather than guessed). 0 for the other formats: their exact count is checked
/// after the parse.
pub fn triangles_at_least(format: Format, bytes: &[u8]) -> usize {
    match format {
        Format::StlBinary if stl::is_binary(bytes) => {
            u32::from_le_bytes([bytes[80], bytes[81], bytes[82], bytes[83]]) as usize
        }
        Format::Obj if !matches!(bytes, [0xff, 0xfe, ..] | [0xfe, 0xff, ..]) => obj_faces(bytes),
        _ => 0,
    }
}

/// Bytes per piece of the count: small enough that the pieces tier up in V8 (as the parse's
/// chunks, `obj::lines`) and share out on the pool.
const PIECE: usize = 1 << 16;

fn obj_faces(bytes: &[u8]) -> usize {
    obj_faces_by(bytes, PIECE)
}

fn obj_faces_by(bytes: &[u8], piece: usize) -> usize {
    // Cut after lines that do not continue (by this count's own rule below), so a piece
    // starts as the file does: not inside a continued line.
    let continues = |r: std::ops::Range<usize>| bytes[r].trim_ascii_end().ends_with(b"\\");
    let pieces = crate::obj::lines::cut_after_lines(bytes, piece, continues);
    crate::par::map(pieces, |r| obj_faces_in(&bytes[r])).into_iter().sum()
}

/// Never fewer than the triangles the parse makes of an OBJ: its blanks (space, tab, form
/// feed) and backslashes. A face of k corners makes k − 2 triangles from k + 1 tokens (`f` and
/// the corners), and each of the k gaps between them is a blank or a `\` continuation (the
/// join adds a space); no other line makes any.
fn obj_triangles_at_most(bytes: &[u8]) -> usize {
    crate::par::map(crate::par::ranges(bytes.len(), PIECE), |r| blanks(&bytes[r])).into_iter().sum()
}

/// Bytes that are space, tab, form feed or `\\`, eight at a time.
#[inline(never)]
fn blanks(bytes: &[u8]) -> usize {
    const LOW: u64 = 0x0101_0101_0101_0101;
    const HIGH: u64 = 0x8080_8080_8080_8080;
    // Per byte, the high bit set iff the byte is not zero (no carry crosses a byte).
    let nonzero = |v: u64| ((v & !HIGH) + !HIGH) | v;
    let mut words = bytes.chunks_exact(8);
    let mut n = 0usize;
    for w in words.by_ref() {
        let v = u64::from_le_bytes(w.try_into().unwrap_or_default());
        let other = nonzero(v ^ (LOW * 0x20))
            & nonzero(v ^ (LOW * 0x09))
            & nonzero(v ^ (LOW * 0x0c))
            & nonzero(v ^ (LOW * 0x5c));
        n += (!other & HIGH).count_ones() as usize;
    }
    n + words.remainder().iter().filter(|&&b| matches!(b, b' ' | b'\t' | 0x0c | b'\\')).count()
}

/// The count over whole lines (split at `\n` and `\r`), a line ending in `\` continuing on
/// the next: only a line that neither continues nor is continued counts.
#[inline(never)]
fn obj_faces_in(bytes: &[u8]) -> usize {
    let mut total = 0usize;
    let mut continued = false;
    let mut start = 0usize;
    loop {
        let end = bytes[start..].iter().position(|&b| b == b'\n' || b == b'\r').map_or(bytes.len(), |i| start + i);
        let line = &bytes[start..end];
        // A `\r\n` gives an empty line between the two: it ends nothing.
        if !line.is_empty() {
            let body = line.trim_ascii_end();
            let continues = body.last() == Some(&b'\\');
            if !continued && !continues {
                total += face_triangles(body);
            }
            continued = continues;
        }
        if end >= bytes.len() {
            return total;
        }
        start = end + 1;
    }
}

/// k − 2 for a line `f c1 … ck` (k ≥ 3, up to a `#` comment), else 0.
fn face_triangles(line: &[u8]) -> usize {
    // Most lines are not faces: one look at the keyword.
    let line = line.trim_ascii_start();
    if line.first() != Some(&b'f') || !line.get(1).is_none_or(|b| b.is_ascii_whitespace()) {
        return 0;
    }
    let mut tokens = 0usize;
    let mut in_token = false;
    for &b in line {
        if b == b'#' {
            break;
        }
        let space = b.is_ascii_whitespace();
        tokens += usize::from(!space && !in_token);
        in_token = !space;
    }
    // The first token is the `f`.
    tokens.saturating_sub(3)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::error::ErrorCode;
    use crate::progress::Progress;

    /// The blanks bound what the parse makes, whatever the line ends, continuations and
    /// comments, and count every blank once at any alignment.
    #[test]
    fn blanks_bound_the_triangles() {
        let cases: [&[u8]; 7] = [
            b"f 1 2 3",
            b"f\\\n1\\\n2\\\n3\n",
            b"f\t1\t2\t3\t4\t5\r\nf 1 2 \\\n3 4 5 6\n",
            b"v 0 0 0\nf 1 2 3 # c\n\x0cf 1 2 3\n",
            b"f 1 2 3\\\n 4\n",
            b"",
            b"f 1/1 2/2 3/3 4/4 5/5 6/6 7/7 8/8 9/9",
        ];
        for text in cases {
            let parsed = crate::obj::load(text, &Default::default(), &mut Progress::none())
                .map_or(0, |o| o.mesh.triangles().len());
            assert!(obj_triangles_at_most(text) >= parsed.max(obj_faces(text)), "{}", String::from_utf8_lossy(text));
        }
        for pad in 0..17 {
            let mut text = vec![b'x'; pad];
            text.extend_from_slice(b" a\tb\x0cc\x0bd\\ ");
            assert_eq!(blanks(&text), 5, "pad {pad}");
        }
    }

    /// Pieces change nothing: every piece size counts what one pass over the file counts.
    #[test]
    fn the_count_in_pieces_is_the_count_in_one_pass() {
        let text = b"f 1 2 3\r\nf 1 2 \\\r\n 3 4\nf 1 2 3 \\\n  \nf 1 2 3 4 5\rf 1 2 3\n# f 1 2 3 \\\nf 1 2 3\n\nf 1 2\nf 1 2 3";
        let whole = obj_faces_in(text);
        assert_eq!(whole, 6);
        for piece in 1..text.len() + 2 {
            assert_eq!(obj_faces_by(text, piece), whole, "piece {piece}");
        }
    }
    use crate::workspace::Workspace;

    const TETRA: &str = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 2 3 4\nf 1 4 3\n";

    /// The bound against the parse's own count on files where they differ in every way the
    /// bound allows: quads and pentagons, short faces, comments, CRLF, continued lines.
    #[test]
    fn the_bound_is_the_parse_count_or_below() {
        let cases: &[(&str, usize)] = &[
            (TETRA, 4),
            ("v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 2 0 0\nf 1 2 3 4\n  f\t1 2 3 4 5 # five\nf 1 2\n", 5),
            ("v 0 0 0\r\nv 1 0 0\r\nv 0 1 0\r\nf 1 2 3\r\nf 1 2 3\r\n# f 1 2 3\r\nfo 1 2 3\r\n", 2),
            // A continued face is not counted (its 3 triangles are real), nor the line continuing
            // it; the next face is.
            ("v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf 1 2 \\\n 3 4 1\nf 1 2 3\n", 1),
        ];
        for (obj, want) in cases {
            let got = triangles_at_least(Format::Obj, obj.as_bytes());
            let parsed = crate::obj::load(obj.as_bytes(), &Default::default(), &mut Progress::none()).unwrap().mesh;
            assert_eq!(got, *want, "{obj:?}");
            assert!(got <= parsed.triangles().len(), "{obj:?}: {got} > {}", parsed.triangles().len());
        }
    }

    #[test]
    fn a_binary_stl_counts_its_records() {
        let mut stl = vec![0u8; 84 + 50 * 3];
        stl[80] = 3;
        assert_eq!(triangles_at_least(Format::StlBinary, &stl), 3);
        // A header that does not match the length says nothing.
        stl[80] = 4;
        assert_eq!(triangles_at_least(Format::StlBinary, &stl), 0);
    }

    /// The byte limit is the largest file taken: one byte more answers `limit` and says both
    /// counts; at the limit the check passes (blanks only: no triangle to count).
    #[test]
    fn a_file_at_the_byte_limit_passes_and_one_byte_more_is_refused() {
        let mut bytes = vec![b' '; LIMITS.max_file_bytes];
        assert_eq!(check_before_parse("big.obj", &bytes), Ok(()));
        bytes.push(b' ');
        let e = check_before_parse("big.obj", &bytes).unwrap_err();
        assert_eq!(e.code(), ErrorCode::Limit, "{e}");
        let counts = format!("{} bytes; the limit is {} bytes", LIMITS.max_file_bytes + 1, LIMITS.max_file_bytes);
        assert!(e.to_string().contains(&counts), "{e}");
    }

    /// Faces past the limit that point at no vertex: a parse would fail at line 1 with
    /// `bad-input`, so `limit` proves the check ran first.
    #[test]
    fn too_many_faces_answer_limit_before_the_parse() {
        let obj = "f 1 2 3\n".repeat(LIMITS.max_triangles + 1);
        let mut ws = Workspace::new();
        let e = ws.load_obj("many.obj", obj.as_bytes(), &mut Progress::none()).unwrap_err();
        assert_eq!(e.code(), ErrorCode::Limit, "{e}");
        assert!(e.to_string().contains(&format!("at least {}", LIMITS.max_triangles + 1)), "{e}");
        assert_eq!(ws.ids().count(), 0);
        // At the limit it goes to the parse (and fails there, on the missing vertex).
        let obj = "f 1 2 3\n".repeat(LIMITS.max_triangles);
        assert_eq!(
            ws.load_obj("many.obj", obj.as_bytes(), &mut Progress::none()).unwrap_err().code(),
            ErrorCode::BadInput
        );
    }
}
