//! Just enough zip to read a 3MF: the end-of-central-directory record, the central directory,
//! and each entry's local header, stored (method 0) or deflated (method 8, by `miniz_oxide`),
//! checked against its CRC-32. Every size and offset is checked against the bytes there are,
//! so a truncated or flipped file is an error at a byte offset, and an entry can never inflate
//! past the size its directory states (a zip bomb stops there).

use crate::error::{Error, Result};

const EOCD: u32 = 0x0605_4b50;
const CENTRAL: u32 = 0x0201_4b50;
const LOCAL: u32 = 0x0403_4b50;

#[derive(Debug, Clone, PartialEq)]
pub struct Entry {
    pub name: String,
    method: u16,
    crc: u32,
    compressed: usize,
    pub size: usize,
    /// Offset of the entry's local header.
    local: usize,
}

fn u16_at(b: &[u8], at: usize) -> Result<u16> {
    b.get(at..at + 2).map(|s| u16::from_le_bytes([s[0], s[1]])).ok_or_else(|| end(b, at))
}

fn u32_at(b: &[u8], at: usize) -> Result<u32> {
    b.get(at..at + 4).map(|s| u32::from_le_bytes([s[0], s[1], s[2], s[3]])).ok_or_else(|| end(b, at))
}

fn end(b: &[u8], at: usize) -> Error {
    Error::at_offset(at.min(b.len()), "the zip archive ends early (truncated?)")
}

/// The entries of the archive, in central directory order.
pub fn entries(b: &[u8]) -> Result<Vec<Entry>> {
    // The record is 22 bytes plus a comment of at most 65,535: search back that far.
    let lowest = b.len().saturating_sub(22 + 65_535);
    let eocd = (lowest..=b.len().saturating_sub(22))
        .rev()
        .find(|&i| u32_at(b, i).ok() == Some(EOCD))
        .ok_or_else(|| Error::at_offset(b.len(), "not a zip archive: no end-of-central-directory record"))?;
    let count = u16_at(b, eocd + 10)? as usize;
    let size = u32_at(b, eocd + 12)? as usize;
    let start = u32_at(b, eocd + 16)? as usize;
    if count == 0xffff || start == 0xffff_ffff {
        return Err(Error::at_offset(eocd, "zip64 archives are not supported"));
    }
    if start.checked_add(size).is_none_or(|e| e > eocd) {
        return Err(Error::at_offset(eocd + 16, "the zip central directory lies outside the file"));
    }
    let mut out = Vec::with_capacity(count.min(4096));
    let mut at = start;
    for _ in 0..count {
        if u32_at(b, at)? != CENTRAL {
            return Err(Error::at_offset(at, "expected a zip central directory entry"));
        }
        let method = u16_at(b, at + 10)?;
        let crc = u32_at(b, at + 16)?;
        let compressed = u32_at(b, at + 20)? as usize;
        let size = u32_at(b, at + 24)? as usize;
        let name_len = u16_at(b, at + 28)? as usize;
        let extra = u16_at(b, at + 30)? as usize;
        let comment = u16_at(b, at + 32)? as usize;
        let local = u32_at(b, at + 42)? as usize;
        let name = b.get(at + 46..at + 46 + name_len).ok_or_else(|| end(b, at + 46))?;
        out.push(Entry { name: String::from_utf8_lossy(name).into_owned(), method, crc, compressed, size, local });
        at += 46 + name_len + extra + comment;
    }
    Ok(out)
}

/// The entry's bytes, inflated and checked. `limit`: the largest size accepted.
pub fn read(b: &[u8], e: &Entry, limit: usize) -> Result<Vec<u8>> {
    if e.size > limit {
        return Err(Error::at_offset(
            e.local,
            format!("zip entry '{}' is {} bytes, over the {limit} accepted", e.name, e.size),
        ));
    }
    if u32_at(b, e.local)? != LOCAL {
        return Err(Error::at_offset(e.local, format!("zip entry '{}' has no local header", e.name)));
    }
    let data = e.local + 30 + u16_at(b, e.local + 26)? as usize + u16_at(b, e.local + 28)? as usize;
    let raw = data.checked_add(e.compressed).and_then(|end| b.get(data..end)).ok_or_else(|| end(b, data))?;
    let bytes = match e.method {
        0 => raw.to_vec(),
        8 => miniz_oxide::inflate::decompress_to_vec_with_limit(raw, e.size).map_err(|err| {
            Error::at_offset(data, format!("zip entry '{}' does not inflate: {:?}", e.name, err.status))
        })?,
        m => {
            return Err(Error::at_offset(
                e.local + 8,
                format!("zip entry '{}' uses compression method {m}; only stored and deflate are read", e.name),
            ))
        }
    };
    if bytes.len() != e.size || crc32(&bytes) != e.crc {
        return Err(Error::at_offset(
            data,
            format!("zip entry '{}' is corrupt (its size or CRC-32 does not match)", e.name),
        ));
    }
    Ok(bytes)
}

/// CRC-32 (IEEE 802.3, reflected), table-driven.
pub fn crc32(data: &[u8]) -> u32 {
    const TABLE: [u32; 256] = {
        let mut t = [0u32; 256];
        let mut i = 0;
        while i < 256 {
            let mut c = i as u32;
            let mut k = 0;
            while k < 8 {
                c = if c & 1 != 0 { 0xedb8_8320 ^ (c >> 1) } else { c >> 1 };
                k += 1;
            }
            t[i] = c;
            i += 1;
        }
        t
    };
    !data.iter().fold(!0u32, |c, &b| TABLE[((c ^ b as u32) & 0xff) as usize] ^ (c >> 8))
}

/// A zip of `files` (stored, or deflated when `deflate`), for tests and writers.
pub fn write(files: &[(&str, &[u8])], deflate: bool) -> Vec<u8> {
    let mut out = Vec::new();
    let mut central = Vec::new();
    for (name, data) in files {
        let packed = if deflate { miniz_oxide::deflate::compress_to_vec(data, 6) } else { data.to_vec() };
        let method: u16 = if deflate { 8 } else { 0 };
        let header = |sig: u32| {
            let mut h = Vec::new();
            h.extend_from_slice(&sig.to_le_bytes());
            if sig == CENTRAL {
                h.extend_from_slice(&20u16.to_le_bytes());
            }
            h.extend_from_slice(&20u16.to_le_bytes());
            h.extend_from_slice(&0u16.to_le_bytes());
            h.extend_from_slice(&method.to_le_bytes());
            h.extend_from_slice(&[0; 4]);
            h.extend_from_slice(&crc32(data).to_le_bytes());
            h.extend_from_slice(&(packed.len() as u32).to_le_bytes());
            h.extend_from_slice(&(data.len() as u32).to_le_bytes());
            h.extend_from_slice(&(name.len() as u16).to_le_bytes());
            h.extend_from_slice(&0u16.to_le_bytes());
            h
        };
        let local = out.len() as u32;
        out.extend(header(LOCAL));
        out.extend_from_slice(name.as_bytes());
        out.extend_from_slice(&packed);
        central.extend(header(CENTRAL));
        central.extend_from_slice(&[0; 10]);
        central.extend_from_slice(&local.to_le_bytes());
        central.extend_from_slice(name.as_bytes());
    }
    let start = out.len() as u32;
    out.extend_from_slice(&central);
    out.extend_from_slice(&EOCD.to_le_bytes());
    out.extend_from_slice(&[0; 4]);
    out.extend_from_slice(&(files.len() as u16).to_le_bytes());
    out.extend_from_slice(&(files.len() as u16).to_le_bytes());
    out.extend_from_slice(&(central.len() as u32).to_le_bytes());
    out.extend_from_slice(&start.to_le_bytes());
    out.extend_from_slice(&0u16.to_le_bytes());
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn crc_of_the_check_string() {
        assert_eq!(crc32(b"123456789"), 0xcbf4_3926);
    }

    #[test]
    fn round_trip_stored_and_deflated() {
        let text = "hello ".repeat(100);
        for deflate in [false, true] {
            let z = write(&[("a.txt", b"abc"), ("dir/b.txt", text.as_bytes())], deflate);
            let e = entries(&z).unwrap();
            assert_eq!(e.iter().map(|e| e.name.as_str()).collect::<Vec<_>>(), vec!["a.txt", "dir/b.txt"]);
            assert_eq!(read(&z, &e[1], 1 << 20).unwrap(), text.as_bytes());
            assert!(read(&z, &e[1], 10).is_err(), "over the limit");
        }
    }

    #[test]
    fn damage_is_an_error_at_an_offset() {
        let text = "hello ".repeat(100);
        let z = write(&[("b.txt", text.as_bytes())], true);
        let e = entries(&z).unwrap();
        let mut flipped = z.clone();
        flipped[40] ^= 0x10;
        assert!(read(&flipped, &e[0], 1 << 20).unwrap_err().offset().is_some());
        assert!(entries(&z[..z.len() - 3]).unwrap_err().offset().is_some());
        assert!(entries(b"PK\x03\x04 not much").is_err());
    }
}
