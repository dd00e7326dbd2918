//! Material libraries: the `.mtl` files the user supplied, looked up by file name only, so
//! `mtllib ../../etc/passwd` reads nothing. tobj parses them; we keep each material's name,
//! diffuse colour and texture map names (without their `-o`/`-s`… options).

use super::lines::{decode, for_each_logical_line};
use crate::mesh::TextureMaps;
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

/// What a library says about one material.
pub(crate) struct Definition {
    pub name: String,
    /// `None`: defined without `Kd`.
    pub color: Option<[f32; 3]>,
    pub maps: TextureMaps,
}

/// The materials one library defines.
pub(crate) fn read_library(name: &str, bytes: &[u8], warnings: &mut Vec<String>) -> Vec<Definition> {
    let text = match decode(bytes) {
        Ok(t) => t,
        Err(e) => {
            warnings.push(format!("material library '{name}' could not be read ({e}); its colours are not shown"));
            return Vec::new();
        }
    };
    let text = sanitize(&text, name, warnings);
    match tobj::load_mtl_buf(&mut Cursor::new(text.as_bytes())) {
        Ok((materials, _)) => materials.into_iter().map(definition).collect(),
        Err(e) => {
            warnings.push(format!("material library '{name}' could not be read ({e}); its colours are not shown"));
            Vec::new()
        }
    }
}

fn definition(m: tobj::Material) -> Definition {
    // tobj knows the spec's spelling of some maps; the rest (and other spellings: three.js
    // lower-cases keys) arrive as unknown parameters.
    let other = |keys: &[&str]| {
        m.unknown_param.iter().find(|(k, _)| keys.iter().any(|w| k.eq_ignore_ascii_case(w))).map(|(_, v)| v.as_str())
    };
    let pick = |known: &Option<String>, keys: &[&str]| {
        known.as_deref().or_else(|| other(keys)).and_then(map_file).map(str::to_string)
    };
    let maps = TextureMaps {
        diffuse: pick(&m.diffuse_texture, &["map_Kd"]),
        specular: pick(&m.specular_texture, &["map_Ks"]),
        emissive: pick(&None, &["map_Ke"]),
        normal: pick(&None, &["norm", "map_Kn"]),
        bump: pick(&m.normal_texture, &["map_Bump", "bump"]),
        alpha: pick(&m.dissolve_texture, &["map_d"]),
        displacement: pick(&None, &["disp", "map_disp"]),
    };
    Definition { name: m.name, color: m.diffuse, maps }
}

/// The file name of a map statement's arguments: the MTL options before it (`-s 1 1 1`,
/// `-bm 0.5`, `-clamp on`…) skipped by their arity; what remains is the name, spaces and all.
pub(crate) fn map_file(args: &str) -> Option<&str> {
    let mut rest = args.trim();
    while rest.starts_with('-') {
        let (option, after) = rest.split_once(char::is_whitespace).unwrap_or((rest, ""));
        let (min, max) = match option {
            "-o" | "-s" | "-t" => (1, 3),
            "-mm" => (2, 2),
            "-blendu" | "-blendv" | "-bm" | "-boost" | "-cc" | "-clamp" | "-imfchan" | "-texres" | "-type" => (1, 1),
            // An unknown option: the rest cannot be trusted to be a name.
            _ => return None,
        };
        rest = after.trim_start();
        for k in 0..max {
            let (word, after) = rest.split_once(char::is_whitespace).unwrap_or((rest, ""));
            // Optional numeric arguments end at the first word that is not a number.
            if k >= min && word.parse::<f64>().is_err() {
                break;
            }
            rest = after.trim_start();
        }
    }
    (!rest.is_empty()).then_some(rest)
}

/// tobj panics (an `unwrap` in its `parse_float3`) on a colour line with fewer than three
/// numbers, so such lines are dropped, with a warning, before it sees them. It also fails the
/// whole library on a map statement without a name, so those are dropped too.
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
            } else if let Some(key) = line.split_whitespace().next().filter(|k| is_map_key(k)) {
                let args = line.trim_start()[key.len()..].trim();
                if map_file(args).is_none() {
                    warnings.push(format!("material library '{name}' line {line_no}: '{key}' names no file; ignored"));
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

fn is_map_key(key: &str) -> bool {
    let k = key.to_ascii_lowercase();
    k.starts_with("map_") || matches!(k.as_str(), "bump" | "norm" | "disp" | "decal" | "refl")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn map_names_lose_their_options() {
        assert_eq!(map_file("wood.png"), Some("wood.png"));
        assert_eq!(map_file("-s 2 2 1 -o 0.5 tex/my wood.png"), Some("tex/my wood.png"));
        assert_eq!(map_file("-bm 0.3 -clamp on n.tga"), Some("n.tga"));
        assert_eq!(map_file("-s 2 b.png"), Some("b.png"), "optional scale arguments end at a name");
        assert_eq!(map_file("-mm 0 1 c.png"), Some("c.png"));
        assert_eq!(map_file("-zz 1 c.png"), None);
        assert_eq!(map_file("-bm 1"), None);
        assert_eq!(map_file("  "), None);
    }

    #[test]
    fn libraries_give_maps_by_three_js_slot() {
        let mtl = b"newmtl a\nKd 1 0 0\nmap_Kd -s 1 1 1 diffuse.png\nmap_bump bump.png\nnorm n.png\nmap_ke glow.png\nmap_d\nnewmtl b\nmap_kd B.JPG\n";
        let mut w = Vec::new();
        let defs = read_library("m.mtl", mtl, &mut w);
        assert_eq!(w, vec!["material library 'm.mtl' line 7: 'map_d' names no file; ignored".to_string()]);
        assert_eq!(defs.len(), 2);
        let a = &defs[0].maps;
        assert_eq!(defs[0].color, Some([1.0, 0.0, 0.0]));
        assert_eq!(a.diffuse.as_deref(), Some("diffuse.png"));
        assert_eq!(a.bump.as_deref(), Some("bump.png"));
        assert_eq!(a.normal.as_deref(), Some("n.png"));
        assert_eq!(a.emissive.as_deref(), Some("glow.png"));
        assert_eq!(a.alpha, None);
        assert_eq!(defs[1].maps.diffuse.as_deref(), Some("B.JPG"), "lower-case keys as three.js reads them");
    }
}
