//! Mesh files in and out, one module per format: [`stl`], [`ply`], [`gltf`] (glTF 2.0 and
//! GLB), [`threemf`] (3MF, over [`zip`]) read; OBJ is read by [`crate::obj`]. Writers:
//! [`obj_out`] (OBJ + MTL), [`stl::write`], [`ply::write`], [`gltf::write_glb`].
//!
//! [`load`] is the one entry point: it picks the reader by extension and, where the extension
//! lies or is missing, by content (a GLB's magic, a PLY's `ply` line, a 3MF's zip signature,
//! binary STL's size rule, ASCII STL's `solid … facet`). Every reader ends in the same checked
//! [`Mesh`] (positions welded by value, triangle ids in file order) so stats, simplify, bounds
//! and collide see no difference between formats. Bad input is an error with a line (text) or a
//! byte offset (binary), never a panic.

pub(crate) mod builder;
pub mod gltf;
pub mod obj_out;
pub mod ply;
pub mod split;
pub mod stl;
pub mod threemf;
pub mod transfer;
pub mod view_bounds;
pub mod zip;

use crate::error::{Error, Result};
use crate::mesh::Mesh;
use crate::obj::MaterialLibraries;
use crate::progress::Progress;
use glam::{DMat4, DVec3, Vec3};

/// A file's bytes that a model refers to (an image, a glTF `.bin`), by the name it used.
#[derive(Debug, Clone, PartialEq)]
pub struct Image {
    /// The name the model gives it (a texture map name of a [`crate::mesh::Material`]).
    pub name: String,
    /// `image/png`, `image/jpeg`, … when the file says.
    pub mime: Option<String>,
    pub bytes: Vec<u8>,
}

#[derive(Debug, Clone)]
pub struct Loaded {
    pub mesh: Mesh,
    /// What was skipped or could not be honoured; the model still loaded.
    pub warnings: Vec<String>,
    /// Images the file carries inside it (a GLB's textures), for the viewer.
    pub images: Vec<Image>,
    pub format: Format,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    Obj,
    StlBinary,
    StlAscii,
    Ply,
    Gltf,
    Glb,
    ThreeMf,
}

impl Format {
    pub fn name(self) -> &'static str {
        match self {
            Format::Obj => "OBJ",
            Format::StlBinary => "binary STL",
            Format::StlAscii => "ASCII STL",
            Format::Ply => "PLY",
            Format::Gltf => "glTF",
            Format::Glb => "GLB",
            Format::ThreeMf => "3MF",
        }
    }
}

/// The format of `bytes` named `name`: the content decides when it is unambiguous (magic
/// numbers), the extension otherwise, and OBJ is the fallback for text.
pub fn detect(name: &str, bytes: &[u8]) -> Format {
    let ext = name.rsplit_once('.').map(|(_, e)| e.to_ascii_lowercase()).unwrap_or_default();
    if bytes.starts_with(b"glTF") {
        return Format::Glb;
    }
    if bytes.starts_with(b"ply") && matches!(bytes.get(3), Some(b'\n' | b'\r' | b' ')) {
        return Format::Ply;
    }
    if bytes.starts_with(b"PK\x03\x04") {
        return Format::ThreeMf;
    }
    if stl::is_binary(bytes) {
        return Format::StlBinary;
    }
    match ext.as_str() {
        "stl" if stl::looks_ascii(bytes) => Format::StlAscii,
        "stl" => Format::StlBinary,
        "gltf" => Format::Gltf,
        "glb" => Format::Glb,
        "3mf" => Format::ThreeMf,
        "ply" => Format::Ply,
        "obj" => Format::Obj,
        _ if stl::looks_ascii(bytes) => Format::StlAscii,
        _ if first_text(bytes).starts_with('{') => Format::Gltf,
        _ => Format::Obj,
    }
}

fn first_text(bytes: &[u8]) -> String {
    let head = &bytes[..bytes.len().min(64)];
    String::from_utf8_lossy(head).trim_start_matches('\u{feff}').trim_start().to_string()
}

/// Reads a mesh file of any supported format. `libraries`: the other files the user opened
/// with it, by name (OBJ material libraries, glTF `.bin` buffers and images).
pub fn load(name: &str, bytes: &[u8], libraries: &MaterialLibraries, progress: &mut Progress) -> Result<Loaded> {
    let format = detect(name, bytes);
    let (mesh, warnings, images) = match format {
        Format::Obj => {
            let o = crate::obj::load(bytes, libraries, progress)?;
            (o.mesh, o.warnings, Vec::new())
        }
        Format::StlBinary => no_images(stl::read_binary(bytes, progress)?),
        Format::StlAscii => no_images(stl::read_ascii(bytes, progress)?),
        Format::Ply => no_images(ply::read(bytes, progress)?),
        Format::Gltf | Format::Glb => gltf::read(bytes, libraries, progress)?,
        Format::ThreeMf => no_images(threemf::read(bytes, progress)?),
    };
    let mut warnings = warnings;
    let (_, missing) = textures(&mesh, &images, libraries);
    warnings.extend(missing);
    Ok(Loaded { mesh, warnings, images, format })
}

/// The MIME type an image's file name implies (PNG when it implies none).
pub fn mime_of_name(name: &str) -> &'static str {
    let lower = name.to_ascii_lowercase();
    if lower.ends_with(".jpg") || lower.ends_with(".jpeg") {
        "image/jpeg"
    } else if lower.ends_with(".webp") {
        "image/webp"
    } else {
        "image/png"
    }
}

/// The images the mesh's materials name (every map slot), each once, by the name the material
/// gives it: from `embedded` (the file's own, a GLB's) or else from `companions` (the files
/// opened with it, matched by file name). The second list is the warning for those found in
/// neither: the model is drawn without them.
pub fn textures(mesh: &Mesh, embedded: &[Image], companions: &MaterialLibraries) -> (Vec<Image>, Vec<String>) {
    let mut found: Vec<Image> = Vec::new();
    let mut missing: Vec<String> = Vec::new();
    for m in mesh.materials() {
        for (_, file) in m.maps.iter() {
            if found.iter().any(|i| i.name == file) || missing.iter().any(|n| n == file) {
                continue;
            }
            if let Some(i) = embedded.iter().find(|i| i.name == file) {
                found.push(i.clone());
            } else if let Some(bytes) = companions.get(file) {
                found.push(Image {
                    name: file.to_string(),
                    mime: Some(mime_of_name(file).into()),
                    bytes: bytes.to_vec(),
                });
            } else {
                missing.push(file.to_string());
            }
        }
    }
    let warning = (!missing.is_empty()).then(|| {
        let list: Vec<String> = missing.iter().take(5).map(|n| format!("'{n}'")).collect();
        let more = if missing.len() > 5 { format!(" and {} more", missing.len() - 5) } else { String::new() };
        format!("texture images not given, drawn without them: {}{more} (open them with the model)", list.join(", "))
    });
    (found, warning.into_iter().collect())
}

fn no_images((mesh, warnings): (Mesh, Vec<String>)) -> (Mesh, Vec<String>, Vec<Image>) {
    (mesh, warnings, Vec::new())
}

/// Positions as written: `transform · p` rounded to f32, or the file's own.
pub(crate) fn placed_positions(mesh: &Mesh, transform: Option<DMat4>) -> Vec<Vec3> {
    match transform {
        Some(m) => mesh.positions().iter().map(|p| m.transform_point3(p.as_dvec3()).as_vec3()).collect(),
        None => mesh.positions().to_vec(),
    }
}

/// A file normal as written under `transform`: by the inverse transpose, renormalised (a
/// zero normal stays zero).
pub(crate) fn placed_normal(n: [f32; 3], inverse_transpose: Option<DMat4>) -> [f32; 3] {
    match inverse_transpose {
        Some(m) => {
            let v = m.transform_vector3(DVec3::from_array(n.map(f64::from)));
            v.try_normalize().unwrap_or(DVec3::ZERO).as_vec3().to_array()
        }
        None => n,
    }
}

/// Whether `transform` mirrors (negative determinant): then every triangle's winding is
/// reversed on writing, so the outside stays outside.
pub(crate) fn mirrors(transform: Option<DMat4>) -> bool {
    transform.is_some_and(|m| m.determinant() < 0.0)
}

/// Physical lines of a text (`\n`, `\r\n`, lone `\r`), numbered from 1, with their byte offset.
pub(crate) fn text_lines(text: &str) -> impl Iterator<Item = (usize, usize, &str)> {
    let bytes = text.as_bytes();
    let mut start = 0usize;
    let mut line = 0usize;
    std::iter::from_fn(move || {
        if start >= bytes.len() {
            return None;
        }
        let end = bytes[start..].iter().position(|&b| b == b'\n' || b == b'\r').map_or(bytes.len(), |i| start + i);
        let item = (line + 1, start, &text[start..end]);
        start = if bytes.get(end) == Some(&b'\r') && bytes.get(end + 1) == Some(&b'\n') { end + 2 } else { end + 1 };
        line += 1;
        Some(item)
    })
}

/// An error for bytes that end before what a header promised.
pub(crate) fn truncated(offset: usize, what: &str) -> Error {
    Error::at_offset(offset, format!("the file ends inside {what}"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn detection_trusts_content_over_names() {
        assert_eq!(detect("a.stl", b"glTF\x02\0\0\0"), Format::Glb);
        assert_eq!(detect("a.obj", b"ply\nformat ascii 1.0\n"), Format::Ply);
        assert_eq!(detect("a.ply", b"PK\x03\x04rest"), Format::ThreeMf);
        assert_eq!(detect("a.txt", b"solid x\n facet normal 0 0 1\n"), Format::StlAscii);
        assert_eq!(detect("a.gltf", b"{\"asset\":{}}"), Format::Gltf);
        assert_eq!(detect("noext", b" {\"asset\":{}}"), Format::Gltf);
        assert_eq!(detect("a.OBJ", b"v 0 0 0\n"), Format::Obj);
        assert_eq!(detect("unknown", b"v 0 0 0\n"), Format::Obj);
        let mut binary = vec![0u8; 84 + 50];
        binary[..5].copy_from_slice(b"solid");
        binary[80] = 1;
        assert_eq!(detect("a.obj", &binary), Format::StlBinary, "binary STL whose header starts with 'solid'");
    }

    #[test]
    fn lines_number_every_ending() {
        let l: Vec<_> = text_lines("a\r\nb\rc\n\nd").collect();
        assert_eq!(l, vec![(1, 0, "a"), (2, 3, "b"), (3, 5, "c"), (4, 7, ""), (5, 8, "d")]);
    }
}
