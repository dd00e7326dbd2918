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
    let at_least = triangles_at_least(detect(name, bytes), bytes);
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
        return Err(Error::Limit(format!("the model has {triangles} triangles; the limit is {}", LIMITS.max_triangles)));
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
        Format::StlBinary if stl::is_binary(bytes) => u32::from_le_bytes([bytes[80], bytes[81], bytes[82], bytes[83]]) as usize,
        Format::Obj if !matches!(bytes, [0xff, 0xfe, ..] | [0xfe, 0xff, ..]) => obj_faces(bytes),
        _ => 0,
    }
}

fn obj_faces(bytes: &[u8]) -> usize {
    let mut total = 0usize;
    let mut continued = false;
    for line in bytes.split(|&b| b == b'\n' || b == b'\r') {
        let body = line.trim_ascii_end();
        let continues = body.last() == Some(&b'\\');
        if !continued && !continues {
            total += face_triangles(body);
        }
        // A `\r\n` gives an empty piece between the two: it ends nothing.
        if !line.is_empty() {
            continued = continues;
        }
    }
    total
}

/// k − 2 for a line `f c1 … ck` (k ≥ 3, up to a `#` comment), else 0.
fn face_triangles(line: &[u8]) -> usize {
    let line = line.split(|&b| b == b'#').next().unwrap_or_default();
    let mut tokens = line.split(|b| b.is_ascii_whitespace()).filter(|t| !t.is_empty());
    if tokens.next() != Some(b"f".as_slice()) {
        return 0;
    }
    tokens.count().saturating_sub(2)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::error::ErrorCode;
    use crate::progress::Progress;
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
        assert_eq!(ws.load_obj("many.obj", obj.as_bytes(), &mut Progress::none()).unwrap_err().code(), ErrorCode::BadInput);
    }
}
