//! Bytes → text → logical lines.
//!
//! Decoding: a UTF-8 BOM is stripped; UTF-16 (LE or BE) with its BOM is decoded; anything else
//! is read as UTF-8, lossily (tobj rejected a whole file for one Latin-1 byte), and a zero byte
//! outside UTF-16 means binary data.
//!
//! Lines: physical lines end at `\n`, `\r\n` or a lone `\r`; a line ending in `\` continues on
//! the next one (joined by a space, numbered by its first physical line). A comment never
//! continues: neither a line starting with `#` nor the trailing `# …` of a data line, so
//! `# exported to C:\models\` does not swallow the `v` after it. Lines whose keyword takes a
//! name (`keeps_hash`) have no trailing comment: 3ds Max calls materials "Material #25".

use crate::error::{Error, Result};
use std::borrow::Cow;

/// The file's text, or why it is not one.
pub fn decode(bytes: &[u8]) -> Result<Cow<'_, str>> {
    let utf16 = |be: bool| {
        let units: Vec<u16> = bytes[2..]
            .chunks(2)
            .map(|c| match c {
                [a, b] if be => u16::from_be_bytes([*a, *b]),
                [a, b] => u16::from_le_bytes([*a, *b]),
                // A dangling odd byte: not a code unit.
                _ => 0xfffd,
            })
            .collect();
        Cow::Owned(String::from_utf16_lossy(&units))
    };
    let text: Cow<str> = match bytes {
        [0xff, 0xfe, ..] => utf16(false),
        [0xfe, 0xff, ..] => utf16(true),
        [0xef, 0xbb, 0xbf, rest @ ..] => return utf8(rest, 3),
        _ => return utf8(bytes, 0),
    };
    if let Some(offset) = text.as_bytes().iter().position(|&b| b == 0) {
        return Err(Error::NotText { offset });
    }
    Ok(text)
}

/// Eight bytes at a time: whether all are ASCII and none is zero.
fn ascii_without_zero(word: u64) -> bool {
    const LOW: u64 = 0x0101_0101_0101_0101;
    const HIGH: u64 = 0x8080_8080_8080_8080;
    // A byte is zero iff subtracting 1 borrows into its high bit while its own high bit was clear.
    word & HIGH == 0 && word.wrapping_sub(LOW) & !word & HIGH == 0
}

/// Whether every byte is ASCII and none is zero, eight at a time.
#[inline(never)]
fn clean_ascii(bytes: &[u8]) -> bool {
    let mut words = bytes.chunks_exact(8);
    for w in words.by_ref() {
        if !ascii_without_zero(u64::from_le_bytes(w.try_into().unwrap_or_default())) {
            return false;
        }
    }
    words.remainder().iter().all(|&b| b != 0 && b < 0x80)
}

/// UTF-8 text after a BOM of `skipped` bytes. Nearly every OBJ is ASCII: one word-at-a-time
/// pass proves that (no byte over 0x7f, no zero) and borrows the bytes as they are; anything
/// else is decoded lossily and scanned for a zero byte (offsets count from the file's start).
fn utf8(bytes: &[u8], skipped: usize) -> Result<Cow<'_, str>> {
    // In pieces: one call over a whole file would run in baseline code (see [`CHUNK`]), and
    // the threaded core checks the pieces at once.
    let clean =
        crate::par::map(crate::par::ranges(bytes.len(), CHUNK), |r| clean_ascii(&bytes[r])).into_iter().all(|c| c);
    if clean {
        // SAFETY: every byte was checked to be below 0x80, and ASCII is valid UTF-8.
        return Ok(Cow::Borrowed(unsafe { std::str::from_utf8_unchecked(bytes) }));
    }
    let text = String::from_utf8_lossy(bytes);
    if let Some(offset) = text.as_bytes().iter().position(|&b| b == 0) {
        let offset = if matches!(text, Cow::Borrowed(_)) { offset + skipped } else { offset };
        return Err(Error::NotText { offset });
    }
    Ok(text)
}

/// What reads a file's lines: first a chance to take a physical line straight from its bytes
/// (the big files' `v` and `f` lines, [`super::quick`]), else the logical line.
pub(crate) trait LineReader {
    /// A physical line that does not continue an earlier one, at byte `byte_pos` on line
    /// `line_no`; `rest` is the text from its start to its piece's end. `Some(n)` when read
    /// here, `n` the bytes through its line end (it is then a line that neither continues nor
    /// has a comment, so the logical line would have been these bytes); `None`: read it as a
    /// logical line.
    fn quick(&mut self, line_no: usize, byte_pos: usize, rest: &[u8]) -> Result<Option<usize>>;

    /// A logical line (see the module comment).
    fn line(&mut self, line_no: usize, byte_pos: usize, text: &str) -> Result<()>;
}

/// A reader of logical lines only.
struct Logical<F>(F);

impl<F: FnMut(usize, usize, &str) -> Result<()>> LineReader for Logical<F> {
    fn quick(&mut self, _: usize, _: usize, _: &[u8]) -> Result<Option<usize>> {
        Ok(None)
    }

    fn line(&mut self, line_no: usize, byte_pos: usize, text: &str) -> Result<()> {
        (self.0)(line_no, byte_pos, text)
    }
}

/// Calls `f(line number, byte offset, text)` for each logical line (see the module comment).
/// `keeps_hash(keyword)` says whether a keyword's line keeps its `#` (a name) rather than
/// ending at it (a comment).
pub fn for_each_logical_line(
    text: &str,
    keeps_hash: impl Fn(&str) -> bool,
    f: impl FnMut(usize, usize, &str) -> Result<()>,
) -> Result<()> {
    in_chunks(text, CHUNK, &keeps_hash, &mut Logical(f)).map(|_| ())
}

/// [`for_each_logical_line`] with a [`LineReader`].
pub(crate) fn read_lines(text: &str, keeps_hash: impl Fn(&str) -> bool, reader: &mut impl LineReader) -> Result<()> {
    in_chunks(text, CHUNK, &keeps_hash, reader).map(|_| ())
}

/// [`read_lines`] over a piece of a file cut after a line end that does not continue
/// ([`cut_after_lines`]), its lines numbered from 1 and its bytes from 0; returns how many
/// physical lines it holds (what the lines after it are numbered past).
pub(crate) fn read_lines_of_piece(
    text: &str,
    keeps_hash: impl Fn(&str) -> bool,
    reader: &mut impl LineReader,
) -> Result<usize> {
    in_chunks(text, CHUNK, &keeps_hash, reader)
}

/// Bytes per call of [`lines_of`]. V8 moves a WASM function to optimised code only between
/// calls (no on-stack replacement), so one call over a whole file ran it all in baseline code
/// in a fresh instance; chunks let every later one run optimised.
const CHUNK: usize = 1 << 16;

/// Splits `text` after a `\n` past every `chunk` bytes whose line does not continue, so no
/// logical line spans two chunks, and numbers lines and bytes from the file's start; returns
/// the number of physical lines.
fn in_chunks(
    text: &str,
    chunk: usize,
    keeps_hash: &impl Fn(&str) -> bool,
    reader: &mut impl LineReader,
) -> Result<usize> {
    let mut line_no = 1usize;
    for range in cut_text(text, chunk) {
        line_no = lines_of(&text[range.clone()], range.start, line_no, keeps_hash, reader)?;
    }
    Ok(line_no - 1)
}

/// `text` cut by [`cut_after_lines`] into pieces of whole logical lines.
pub(crate) fn cut_text(text: &str, piece: usize) -> Vec<std::ops::Range<usize>> {
    // A cut is at a `\n`, a char boundary.
    cut_after_lines(text.as_bytes(), piece, |r| text[r].trim_end().ends_with('\\'))
}

/// `bytes` cut into consecutive ranges, each ending after the first `\n` at or past `piece`
/// bytes from its start whose text since the range's start (`continues(start..newline)`) does
/// not continue; the last range ends at the end. Pieces of whole lines, for work done line by
/// line in pieces (in order, or on the pool).
pub(crate) fn cut_after_lines(
    bytes: &[u8],
    piece: usize,
    continues: impl Fn(std::ops::Range<usize>) -> bool,
) -> Vec<std::ops::Range<usize>> {
    let mut out = Vec::with_capacity(bytes.len() / piece.max(1) + 1);
    let mut start = 0usize;
    while start < bytes.len() {
        let mut end = start.saturating_add(piece.max(1)).min(bytes.len());
        while end < bytes.len() {
            match bytes[end..].iter().position(|&b| b == b'\n') {
                None => end = bytes.len(),
                Some(i) => {
                    let newline = end + i;
                    end = newline + 1;
                    if !continues(start..newline) {
                        break;
                    }
                }
            }
        }
        out.push(start..end);
        start = end;
    }
    out
}

/// The logical lines of `text`, which starts at byte `base` of the file on line `first_line`;
/// returns the number of the line after it.
#[inline(never)]
fn lines_of(
    text: &str,
    base: usize,
    first_line: usize,
    keeps_hash: &impl Fn(&str) -> bool,
    reader: &mut impl LineReader,
) -> Result<usize> {
    let bytes = text.as_bytes();
    let mut line_no = first_line;
    let mut start = 0usize;
    // A logical line being joined: (first line number, first byte, text so far, keyword keeps '#').
    let mut pending: Option<(usize, usize, String, bool)> = None;
    while start < bytes.len() {
        if pending.is_none() {
            if let Some(n) = reader.quick(line_no, base + start, &bytes[start..])? {
                line_no += 1;
                start += n;
                continue;
            }
        }
        let end = bytes[start..].iter().position(|&b| b == b'\n' || b == b'\r').map_or(bytes.len(), |i| start + i);
        let physical = &text[start..end];
        let next = if bytes.get(end) == Some(&b'\r') && bytes.get(end + 1) == Some(&b'\n') { end + 2 } else { end + 1 };
        let keyword = || physical.split_whitespace().next().unwrap_or("");
        let continues = physical.trim_end().ends_with('\\')
            && match &pending {
                // In a data line a `#` starts a comment that runs to the end: its `\` is text.
                Some(p) => p.3 || !physical.contains('#'),
                // A comment line never continues.
                None if keyword().starts_with('#') => false,
                None => keeps_hash(keyword()) || !physical.contains('#'),
            };
        if continues {
            let body = physical.trim_end();
            let body = &body[..body.len() - 1];
            match &mut pending {
                Some(p) => {
                    p.2.push_str(body);
                    p.2.push(' ');
                }
                None => {
                    let keeps = keeps_hash(keyword());
                    let mut s = String::with_capacity(body.len() + 64);
                    s.push_str(body);
                    s.push(' ');
                    pending = Some((line_no, base + start, s, keeps));
                }
            }
        } else {
            match pending.take() {
                Some((l, b, mut s, _)) => {
                    s.push_str(physical);
                    reader.line(l, b, &s)?;
                }
                None => reader.line(line_no, base + start, physical)?,
            }
        }
        line_no += 1;
        start = next;
    }
    if let Some((l, b, s, _)) = pending {
        reader.line(l, b, &s)?;
    }
    Ok(line_no)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn lines(text: &str) -> Vec<(usize, String)> {
        let mut out = Vec::new();
        for_each_logical_line(
            text,
            |k| k == "g",
            |n, _, l| {
                out.push((n, l.to_string()));
                Ok(())
            },
        )
        .unwrap();
        out
    }

    #[test]
    fn line_ends_and_continuations() {
        assert_eq!(
            lines("a\r\nb\rc\nd \\\r\ne\\\nf\n"),
            vec![(1, "a".into()), (2, "b".into()), (3, "c".into()), (4, "d  e f".into())]
        );
        assert_eq!(lines("x \\"), vec![(1, "x  ".into())]);
    }

    /// Chunks change nothing: every chunk size gives the lines, numbers and offsets of one pass.
    #[test]
    fn chunks_are_invisible() {
        let text = "v 1\r\nv 2 \\\r\n 3\n# c:\\\nf 1 2 3\rg a \\\n\\\nb\n\nv 4\n";
        let all = |chunk: usize| {
            let mut out = Vec::new();
            in_chunks(
                text,
                chunk,
                &|k: &str| k == "g",
                &mut Logical(|n, b, l: &str| {
                    out.push((n, b, l.to_string()));
                    Ok(())
                }),
            )
            .unwrap();
            out
        };
        let whole = all(usize::MAX / 2);
        assert_eq!(whole.len(), 7);
        for chunk in 1..text.len() + 2 {
            assert_eq!(all(chunk), whole, "chunk {chunk}");
        }
    }

    /// Lines a quick reader takes leave the other lines' numbers and offsets as they were, and
    /// a line continuing an earlier one is never offered to it.
    #[test]
    fn quick_lines_keep_the_numbering() {
        struct Q(Vec<(usize, usize, String)>);
        impl LineReader for Q {
            fn quick(&mut self, n: usize, b: usize, rest: &[u8]) -> Result<Option<usize>> {
                if rest.first() != Some(&b'q') {
                    return Ok(None);
                }
                let len = rest.iter().position(|&c| c == b'\n').map_or(rest.len(), |i| i + 1);
                self.0.push((n, b, format!("quick {}", String::from_utf8_lossy(&rest[..len]).trim_end())));
                Ok(Some(len))
            }
            fn line(&mut self, n: usize, b: usize, t: &str) -> Result<()> {
                self.0.push((n, b, t.to_string()));
                Ok(())
            }
        }
        let mut q = Q(Vec::new());
        read_lines("a \\\nq 1\nq 2\nb\r\nq 3", |_| false, &mut q).unwrap();
        let want = [(1, 0, "a  q 1"), (3, 8, "quick q 2"), (4, 12, "b"), (5, 15, "quick q 3")];
        assert_eq!(q.0, want.map(|(n, b, t)| (n, b, t.to_string())));
    }

    /// Regression (issue 5, defect 3): a comment ending in `\` swallowed the next line.
    #[test]
    fn comments_never_continue() {
        assert_eq!(lines("# exported to C:\\models\\\nv 0 0 0\n")[1], (2, "v 0 0 0".into()));
        assert_eq!(lines("  #x\\\nv 1\n")[1], (2, "v 1".into()));
        assert_eq!(lines("v 1 2 3 # C:\\dir\\\nv 4\n")[1], (2, "v 4".into()));
        // A name keeps its '#', so its '\' still continues.
        assert_eq!(lines("g Box#1 \\\nlid\n"), vec![(1, "g Box#1  lid".into())]);
    }

    #[test]
    fn boms_and_utf16_decode() {
        assert_eq!(decode(b"\xef\xbb\xbfv 1").unwrap(), "v 1");
        let le: Vec<u8> = [0xff, 0xfe].into_iter().chain("v 1\n".encode_utf16().flat_map(u16::to_le_bytes)).collect();
        assert_eq!(decode(&le).unwrap(), "v 1\n");
        let be: Vec<u8> = [0xfe, 0xff].into_iter().chain("g é".encode_utf16().flat_map(u16::to_be_bytes)).collect();
        assert_eq!(decode(&be).unwrap(), "g é");
        assert_eq!(decode(b"v 1\0"), Err(Error::NotText { offset: 3 }));
        assert_eq!(decode(b"\xef\xbb\xbfv\0"), Err(Error::NotText { offset: 4 }));
        // The word-at-a-time check, at every position of a word and in the tail.
        for n in 1..20 {
            for at in 0..n {
                let mut b = vec![b'v'; n];
                b[at] = 0;
                assert_eq!(decode(&b), Err(Error::NotText { offset: at }), "{n} {at}");
                b[at] = 0xe9;
                assert_eq!(decode(&b).unwrap().chars().nth(at), Some('\u{fffd}'), "{n} {at}");
            }
        }
        let long = "g caf\u{e9} \u{2014} ok\nv 1 2 3\n".repeat(3);
        assert_eq!(decode(long.as_bytes()).unwrap(), long.as_str());
        assert!(matches!(decode(b"v 1 2 3\nv 4 5 6\n").unwrap(), Cow::Borrowed(_)));
    }
}
