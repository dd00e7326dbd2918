//! STL, binary and ASCII. Written here rather than with `stl_io` 0.11.0, measured on the
//! bunny (69k triangles, native release, min of 7): as fast on binary (27.5 vs 26.2 ms), 0.67×
//! its time on ASCII, no panics in either on 4,000 damaged files each; but it reads only the
//! first `solid` of an ASCII file (a two-solid file gave one triangle of two) and its errors
//! say no place ("failed to fill whole buffer", "invalid float literal").
//!
//! Binary: an 80-byte header, a little-endian triangle count, then 50 bytes per triangle
//! (facet normal, three corners, a 16-bit attribute). A file is binary when its size is exactly
//! what its count says, whatever the header holds: many binary headers begin with `solid`.
//! ASCII: `solid name`, then `facet normal … / outer loop / vertex x y z ×3 / endloop /
//! endfacet`, `endsolid`; several solids are several parts. Facet normals are not kept (they
//! are per face, often zero, and the computed normals say the same); corners are welded by
//! value, since STL repeats every position for each triangle that uses it.

use super::builder::Builder;
use super::{mirrors, placed_positions, text_lines, truncated};
use crate::error::{Error, Result};
use crate::mesh::Mesh;
use crate::obj::lines::decode;
use crate::obj::prepass::parse_number;
use crate::progress::{Progress, ProgressStage};
use glam::{DMat4, DVec3, Vec3};

const HEADER: usize = 84;
const RECORD: usize = 50;

/// Exactly the size a binary header's triangle count says.
pub fn is_binary(bytes: &[u8]) -> bool {
    bytes.len() >= HEADER && HEADER as u64 + RECORD as u64 * count(bytes) as u64 == bytes.len() as u64
}

fn count(bytes: &[u8]) -> u32 {
    u32::from_le_bytes([bytes[80], bytes[81], bytes[82], bytes[83]])
}

/// `solid` followed, within the first kilobyte, by `facet` (or `endsolid` for an empty one),
/// with no zero byte: text, not a binary header that happens to say `solid`.
pub fn looks_ascii(bytes: &[u8]) -> bool {
    let head = &bytes[..bytes.len().min(1024)];
    let text = String::from_utf8_lossy(head);
    let t = text.trim_start_matches('\u{feff}').trim_start();
    let solid = t.as_bytes().get(..5).is_some_and(|w| w.eq_ignore_ascii_case(b"solid"));
    solid && !head.contains(&0) && (t.contains("facet") || t.contains("endsolid"))
}

pub fn read_binary(bytes: &[u8], progress: &mut Progress) -> Result<(Mesh, Vec<String>)> {
    if bytes.len() < HEADER {
        return Err(truncated(bytes.len(), "the 84-byte binary STL header"));
    }
    let n = count(bytes) as usize;
    let needed = HEADER as u64 + RECORD as u64 * n as u64;
    let mut warnings = Vec::new();
    if needed > bytes.len() as u64 {
        let whole = (bytes.len() - HEADER) / RECORD;
        return Err(Error::at_offset(
            HEADER + whole * RECORD,
            format!(
                "binary STL header says {n} triangles ({needed} bytes) but the file has {} bytes: it ends after triangle {whole}",
                bytes.len()
            ),
        ));
    }
    if needed < bytes.len() as u64 {
        warnings.push(format!(
            "{} bytes after the {n} triangles the header announces were ignored",
            bytes.len() as u64 - needed
        ));
    }
    let mut b = Builder::with_capacity(n * 3, n);
    for t in 0..n {
        if t % 65536 == 0 {
            progress.report(ProgressStage::Parsing, t as f64 / n.max(1) as f64)?;
        }
        let at = HEADER + t * RECORD;
        for k in 0..3 {
            let p = at + 12 + 12 * k;
            let c = [0, 4, 8].map(|o| f32::from_le_bytes(bytes[p + o..p + o + 4].try_into().unwrap_or_default()));
            if let Some(i) = c.iter().position(|x| !x.is_finite()) {
                return Err(Error::at_offset(
                    p + 4 * i,
                    format!("triangle {t} corner {} has a non-finite coordinate ({})", k + 1, c[i]),
                ));
            }
            b.vertex(Vec3::from_array(c), None);
        }
        let r = (3 * t) as u32;
        b.triangle([r, r + 1, r + 2], None, None).map_err(|_| Error::at_offset(at, "corner index"))?;
    }
    progress.report(ProgressStage::Parsing, 1.0)?;
    let (mesh, mut w) = b.finish("binary STL")?;
    warnings.append(&mut w);
    Ok((mesh, warnings))
}

pub fn read_ascii(bytes: &[u8], progress: &mut Progress) -> Result<(Mesh, Vec<String>)> {
    let text = decode(bytes)?;
    let mut b = Builder::with_capacity(text.len() / 80, text.len() / 250);
    let mut corners: Vec<u32> = Vec::with_capacity(3);
    // Line of the open `outer loop`, and whether a `solid` is open.
    let mut open_loop: Option<usize> = None;
    let mut solids = 0usize;
    let mut open_solid = false;
    let mut unknown = (0usize, 0usize);
    let mut next_report = 0usize;
    for (line, at, raw) in text_lines(&text) {
        if at >= next_report {
            progress.report(ProgressStage::Parsing, at as f64 / text.len().max(1) as f64)?;
            next_report = at + (1 << 20);
        }
        let mut words = raw.split_whitespace();
        let Some(keyword) = words.next() else { continue };
        match keyword.to_ascii_lowercase().as_str() {
            "solid" => {
                let name = raw.trim_start()[keyword.len()..].trim();
                b.part((!name.is_empty()).then(|| name.to_string()));
                solids += 1;
                open_solid = true;
            }
            "endsolid" => open_solid = false,
            "facet" | "endfacet" => {}
            "outer" => {
                if let Some(l) = open_loop {
                    return Err(Error::at(line, format!("'outer loop' inside the loop opened at line {l}")));
                }
                open_loop = Some(line);
                corners.clear();
            }
            "vertex" => {
                if open_loop.is_none() {
                    return Err(Error::at(line, "'vertex' outside an 'outer loop'"));
                }
                let mut p = [0.0f32; 3];
                let mut k = 0;
                for w in words.by_ref() {
                    if k < 3 {
                        p[k] = parse_number(w, line, ["vertex x", "vertex y", "vertex z"][k])?;
                    }
                    k += 1;
                }
                if k != 3 {
                    return Err(Error::at(line, format!("vertex needs 3 coordinates, found {k}")));
                }
                corners.push(b.raw_vertices() as u32);
                b.vertex(Vec3::from_array(p), None);
            }
            "endloop" => {
                let Some(_) = open_loop.take() else {
                    return Err(Error::at(line, "'endloop' without an 'outer loop'"));
                };
                if corners.len() < 3 {
                    return Err(Error::at(line, format!("a facet needs 3 vertices, this one has {}", corners.len())));
                }
                // Polygons (some writers emit them) fan like OBJ faces.
                for k in 2..corners.len() {
                    let _ = b.triangle([corners[0], corners[k - 1], corners[k]], None, None);
                }
            }
            _ => {
                if unknown.0 == 0 {
                    unknown.1 = line;
                }
                unknown.0 += 1;
            }
        }
    }
    if let Some(l) = open_loop {
        return Err(Error::at(l, "the file ends inside this 'outer loop'"));
    }
    if solids == 0 {
        return Err(Error::at(1, "not an ASCII STL: no 'solid' line"));
    }
    progress.report(ProgressStage::Parsing, 1.0)?;
    let (mesh, mut warnings) = b.finish("ASCII STL")?;
    if unknown.0 > 0 {
        warnings.insert(0, format!("skipped lines with unknown keywords: {} (first at line {})", unknown.0, unknown.1));
    }
    if open_solid {
        warnings.push("the file ends without 'endsolid': it may be truncated".to_string());
    }
    Ok((mesh, warnings))
}

/// Binary STL of the mesh (positions as placed under `transform`, or the file's), one facet per
/// triangle in id order, with its normal from the corners.
pub fn write(mesh: &Mesh, name: &str, transform: Option<DMat4>) -> Vec<u8> {
    let p = placed_positions(mesh, transform);
    let flip = mirrors(transform);
    let mut out = Vec::with_capacity(HEADER + RECORD * mesh.triangles().len());
    let mut header = format!("Meshscope binary STL: {}", name.replace(['\n', '\r'], " ")).into_bytes();
    header.resize(80, b' ');
    out.extend_from_slice(&header[..80]);
    out.extend_from_slice(&(mesh.triangles().len() as u32).to_le_bytes());
    for &[a, b, c] in mesh.triangles() {
        let t = if flip { [a, c, b] } else { [a, b, c] };
        let [pa, pb, pc] = t.map(|v| p[v as usize]);
        let n = (pb.as_dvec3() - pa.as_dvec3()).cross(pc.as_dvec3() - pa.as_dvec3());
        let n = n.try_normalize().unwrap_or(DVec3::ZERO).as_vec3();
        for v in [n, pa, pb, pc] {
            for c in v.to_array() {
                out.extend_from_slice(&c.to_le_bytes());
            }
        }
        out.extend_from_slice(&[0, 0]);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testing::cube;

    fn none() -> Progress<'static> {
        Progress::none()
    }

    #[test]
    fn binary_round_trip_welds_back_to_the_same_mesh() {
        let m = cube(2.0, Vec3::new(1.0, -3.0, 0.5));
        let bytes = write(&m, "cube", None);
        assert_eq!(bytes.len(), 84 + 50 * 12);
        assert!(is_binary(&bytes) && !looks_ascii(&bytes));
        let (back, w) = read_binary(&bytes, &mut none()).unwrap();
        assert!(w.is_empty(), "{w:?}");
        assert_eq!(back.positions().len(), 8);
        assert_eq!(
            (0..12).map(|t| back.corners(t)).collect::<Vec<_>>(),
            (0..12).map(|t| m.corners(t)).collect::<Vec<_>>()
        );
    }

    #[test]
    fn a_mirroring_transform_keeps_the_outside_out() {
        let m = cube(1.0, Vec3::ZERO);
        let mirror = DMat4::from_scale(DVec3::new(-1.0, 1.0, 1.0));
        let (back, _) = read_binary(&write(&m, "c", Some(mirror)), &mut none()).unwrap();
        let v = crate::MeshStats::of(&back).volume.unwrap();
        assert!((v - 1.0).abs() < 1e-12, "{v}");
    }

    #[test]
    fn ascii_solids_are_parts_and_polygons_fan() {
        let s = "solid one\n facet normal 0 0 1\n  outer loop\n   vertex 0 0 0\n   vertex 1 0 0\n   vertex 1 1 0\n   vertex 0 1 0\n  endloop\n endfacet\nendsolid one\nsolid\nfacet normal 0 0 0\nouter loop\nvertex 0 0 0\nvertex 0 1 0\nvertex 0 0 1\nendloop\nendfacet\nendsolid\n";
        let (m, w) = read_ascii(s.as_bytes(), &mut none()).unwrap();
        assert!(w.is_empty(), "{w:?}");
        assert_eq!(m.triangles().len(), 3);
        assert_eq!(m.positions().len(), 5);
        assert_eq!(m.parts().len(), 2);
        assert_eq!(m.parts()[0].name.as_deref(), Some("one"));
        assert_eq!(m.triangle_parts(), &[0, 0, 1]);
    }

    #[test]
    fn bad_files_say_where() {
        let m = cube(1.0, Vec3::ZERO);
        let bytes = write(&m, "c", None);
        let err = read_binary(&bytes[..84 + 50 * 5 + 7], &mut none()).unwrap_err();
        assert_eq!(err.offset(), Some(84 + 50 * 5));
        assert!(err.to_string().contains("says 12 triangles"), "{err}");
        let mut nan = bytes.clone();
        nan[84 + 50 * 2 + 12 + 4..84 + 50 * 2 + 12 + 8].copy_from_slice(&f32::NAN.to_le_bytes());
        let err = read_binary(&nan, &mut none()).unwrap_err();
        assert_eq!(err.offset(), Some(84 + 50 * 2 + 16));
        assert!(read_binary(&bytes[..40], &mut none()).unwrap_err().to_string().contains("84-byte"));
        let err = read_ascii(b"solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 nan\n", &mut none()).unwrap_err();
        assert_eq!(err.line(), Some(4));
        let err = read_ascii(b"solid x\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nendloop\n", &mut none()).unwrap_err();
        assert_eq!((err.line(), err.to_string().contains("3 vertices")), (Some(5), true));
        let (_, w) =
            read_ascii(b"solid x\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\n", &mut none())
                .unwrap();
        assert_eq!(w, vec!["the file ends without 'endsolid': it may be truncated".to_string()]);
        let err = read_ascii(b"solid x\nouter loop\nvertex 0 0 0\n", &mut none()).unwrap_err();
        assert_eq!(err.line(), Some(2));
        assert!(matches!(read_ascii(b"solid x\nendsolid x\n", &mut none()), Err(Error::NoFaces { .. })));
    }

    /// Regression (found by formats_fuzz): a multi-byte character in the first five bytes
    /// panicked on slicing.
    #[test]
    fn a_header_with_multibyte_text_is_not_ascii_stl() {
        assert!(!looks_ascii("Meshé scope facet".as_bytes()));
        assert!(!looks_ascii("sol".as_bytes()));
        assert!(looks_ascii(b"  SOLID x\nfacet"));
    }

    #[test]
    fn trailing_bytes_are_a_warning() {
        let mut bytes = write(&cube(1.0, Vec3::ZERO), "c", None);
        bytes.extend_from_slice(&[0; 3]);
        let (m, w) = read_binary(&bytes, &mut none()).unwrap();
        assert_eq!(m.triangles().len(), 12);
        assert!(w[0].contains("3 bytes after the 12 triangles"), "{w:?}");
    }
}
