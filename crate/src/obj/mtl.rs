//! Material libraries: the `.mtl` files the user supplied, looked up by file name only, so
//! `mtllib ../../etc/passwd` reads nothing. tobj parses them; we keep each material's name
//! and diffuse colour.

use super::lines::{decode, for_each_logical_line};
use ahash::AHashMap as HashMap;
use std::io::Cursor;

/// Material libraries the user supplied, keyed by lower-case file name.
#[derive(Debug, Default, Clone)]
pub struct MaterialLibraries {
    files: HashMap<String, Vec<u8>>,
}

impl MaterialLibraries {
    pub fn insert(&mut self, name: &str, bytes: Vec<u8>) {
        self.files.insert(file_key(name), bytes);
    }

    pub(crate) fn get(&self, name: &str) -> Option<&[u8]> {
        self.files.get(&file_key(name)).map(Vec::as_slice)
    }
}

/// The last path component, lower-cased: `mtllib` paths are written on one OS and read on
/// another, so directories and case are not reliable, the file name is.
pub(crate) fn file_key(path: &str) -> String {
    path.rsplit(['/', '\\']).next().unwrap_or(path).to_lowercase()
}

/// Material name → diffuse colour (`None`: defined without `Kd`), from one library.
pub(crate) fn read_library(name: &str, bytes: &[u8], warnings: &mut Vec<String>) -> Vec<(String, Option<[f32; 3]>)> {
    let text = match decode(bytes) {
        Ok(t) => t,
        Err(e) => {
            warnings.push(format!("material library '{name}' could not be read ({e}); its colours are not shown"));
            return Vec::new();
        }
    };
    let text = sanitize(&text, name, warnings);
    match tobj::load_mtl_buf(&mut Cursor::new(text.as_bytes())) {
        Ok((materials, _)) => materials.into_iter().map(|m| (m.name, m.diffuse)).collect(),
        Err(e) => {
            warnings.push(format!("material library '{name}' could not be read ({e}); its colours are not shown"));
            Vec::new()
        }
    }
}

/// tobj panics (an `unwrap` in its `parse_float3`) on a colour line with fewer than three
/// numbers, so such lines are dropped, with a warning, before it sees them.
fn sanitize(text: &str, name: &str, warnings: &mut Vec<String>) -> String {
    let mut out = String::with_capacity(text.len());
    let _ = for_each_logical_line(
        text,
        |k| k == "newmtl",
        |line_no, _, line| {
            let mut words = line.split_whitespace();
            if let Some(key @ ("Ka" | "Kd" | "Ks" | "Ke")) = words.next() {
                if words.take(3).filter(|w| w.parse::<f32>().is_ok_and(f32::is_finite)).count() < 3 {
                    warnings
                        .push(format!("material library '{name}' line {line_no}: '{key}' needs 3 numbers; ignored"));
                    return Ok(());
                }
            }
            out.push_str(line);
            out.push('\n');
            Ok(())
        },
    );
    out
}
