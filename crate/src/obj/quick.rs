//! The two lines that make up nearly every big OBJ, read straight from their bytes: `v x y z`
//! with plain decimals and `f a b c …` with plain positive indices, separated by spaces or
//! tabs. A line of any other shape (a comment, a `\`, colours, `w`, slots, negative indices,
//! exponents, other whitespace) is declined and read as a logical line by the general path
//! ([`super::prepass`]), which gives these lines the same values: the fast path only skips the
//! splitting into tokens, one pass over the bytes instead of four.

use super::number::scan_f32;
use super::MAX_FACE_VERTICES;
use glam::Vec3;

#[inline]
fn separator(b: &[u8], i: usize) -> bool {
    matches!(b.get(i), Some(b' ' | b'\t'))
}

#[inline]
fn skip_separators(b: &[u8], mut i: usize) -> usize {
    while separator(b, i) {
        i += 1;
    }
    i
}

/// After the last token at `i`: the bytes through the line end (`\n`, `\r\n`, a lone `\r` or
/// the end of `b`) when only separators are left before it.
#[inline]
fn line_end(b: &[u8], i: usize) -> Option<usize> {
    let i = skip_separators(b, i);
    match b.get(i) {
        None => Some(i),
        Some(b'\n') => Some(i + 1),
        Some(b'\r') => Some(if b.get(i + 1) == Some(&b'\n') { i + 2 } else { i + 1 }),
        Some(_) => None,
    }
}

/// `b` from a line's start: a `v` line of three plain decimals, and its length through the
/// line end.
#[inline]
pub(crate) fn vertex(b: &[u8]) -> Option<(Vec3, usize)> {
    if b.first() != Some(&b'v') {
        return None;
    }
    let mut i = 1;
    let mut p = [0.0f32; 3];
    for c in &mut p {
        if !separator(b, i) {
            return None;
        }
        i = skip_separators(b, i);
        *c = scan_f32(b, &mut i)?;
    }
    Some((Vec3::from_array(p), line_end(b, i)?))
}

/// `b` from a line's start: an `f` line of 3 to [`MAX_FACE_VERTICES`] plain positive indices
/// (at most 10 digits), each handed to `corner` (which may refuse it); its corner count and
/// length through the line end. On `None` some corners may have been handed over already.
#[inline]
pub(crate) fn face(b: &[u8], mut corner: impl FnMut(u64) -> bool) -> Option<(usize, usize)> {
    if b.first() != Some(&b'f') || !separator(b, 1) {
        return None;
    }
    let mut i = skip_separators(b, 1);
    let mut count = 0usize;
    loop {
        let start = i;
        let mut n: u64 = 0;
        while let Some(d) = b.get(i).map(|c| c.wrapping_sub(b'0')).filter(|&d| d < 10) {
            n = n * 10 + u64::from(d);
            i += 1;
            if i - start > 10 {
                return None;
            }
        }
        if i == start || n == 0 || !corner(n) {
            return None;
        }
        count += 1;
        if count > MAX_FACE_VERTICES {
            return None;
        }
        let after = i;
        i = skip_separators(b, i);
        if i == after || !b.get(i).is_some_and(u8::is_ascii_digit) {
            // No separator, or none followed by an index: the line must end here.
            if count < 3 {
                return None;
            }
            return line_end(b, after).map(|len| (count, len));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn corners(line: &str) -> Option<(Vec<u64>, usize)> {
        let mut out = Vec::new();
        face(line.as_bytes(), |n| {
            out.push(n);
            true
        })
        .map(|(count, len)| {
            assert_eq!(count, out.len());
            (out, len)
        })
    }

    #[test]
    fn plain_vertices_are_read_to_their_line_end() {
        assert_eq!(vertex(b"v 1.5 -2.25 0.000000\nv"), Some((Vec3::new(1.5, -2.25, 0.0), 21)));
        assert_eq!(vertex(b"v\t1 2 3  \r\nx"), Some((Vec3::new(1.0, 2.0, 3.0), 11)));
        assert_eq!(vertex(b"v 1 2 3\rv"), Some((Vec3::new(1.0, 2.0, 3.0), 8)));
        assert_eq!(vertex(b"v 1 2 3"), Some((Vec3::new(1.0, 2.0, 3.0), 7)));
        assert_eq!(vertex(b"v -0.0 0 0\n").unwrap().0.x.to_bits(), (-0.0f32).to_bits());
        for declined in [
            "v 1 2\n",
            "v 1 2 3 4\n",
            "v 1 2 3 1 0 0\n",
            "v 1 2 3 # c\n",
            "v 1 2 3\\\n",
            "v 1e3 2 3\n",
            "vt 1 2 3\n",
            " v 1 2 3\n",
            "v 1 2 3\x0b\n",
            "v 1,2 2 3\n",
            "v +1 2 3\n",
            "v .5 2 3\n",
            "v1 2 3 4\n",
            "v 1 2 3x\n",
        ] {
            assert_eq!(vertex(declined.as_bytes()), None, "{declined:?}");
        }
    }

    #[test]
    fn plain_faces_are_read_to_their_line_end() {
        assert_eq!(corners("f 1 2 3\nf"), Some((vec![1, 2, 3], 8)));
        assert_eq!(corners("f  10\t20 30 40 \r\n"), Some((vec![10, 20, 30, 40], 17)));
        assert_eq!(corners("f 1 2 3"), Some((vec![1, 2, 3], 7)));
        assert_eq!(corners("f 007 8 9\n"), Some((vec![7, 8, 9], 10)));
        for declined in [
            "f 1 2\n",
            "f 1\n",
            "f\n",
            "f 1 2 3 # c\n",
            "f 1 2 3 \\\n",
            "f 1/1 2/2 3/3\n",
            "f -1 -2 -3\n",
            "f 0 1 2\n",
            "f 1 2 3x\n",
            "fo 1 2 3\n",
            "f 1 2 +3\n",
            "f 1 2 12345678901\n",
            "f 1 2 3\x0c\n",
        ] {
            assert_eq!(corners(declined), None, "{declined:?}");
        }
        assert_eq!(face(b"f 1 2 3\n", |n| n < 3), None, "a refused corner declines the line");
    }
}
