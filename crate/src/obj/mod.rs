//! OBJ bytes → [`Mesh`], by concept:
//! - [`lines`]: decoding (BOMs, UTF-16, lossy UTF-8) and logical lines (`\` continuation,
//!   CRLF and lone CR, comments that never continue);
//! - [`prepass`]: the one pass that validates with line numbers and parses `v`/`f` straight
//!   into arrays, welding identical positions as faces use them ([`crate::weld`]);
//! - [`number`]: exact fast paths for decimals and indices (`str::parse` outside them);
//! - [`mtl`]: the material libraries the user supplied (parsed by tobj), by file name only.
//!
//! The mesh keeps parts (`o`/`g` names) and, separately, a material per triangle: colours
//! follow `usemtl` runs, which may change inside one part.

pub mod attributes;
pub(crate) mod chunked;
pub mod lines;
pub mod mtl;
pub mod number;
pub mod prepass;
pub(crate) mod quick;

use crate::error::Result;
use crate::mesh::Mesh;
use ahash::AHashMap as HashMap;

pub use crate::progress::{Progress, ProgressStage};
#[cfg(not(target_arch = "wasm32"))]
#[doc(hidden)]
pub use chunked::phases as chunked_phases;
pub use mtl::MaterialLibraries;

/// A closed torus of about `triangles` triangles, `nu × nv` quads each split into two
/// triangles, as an exporter writes it: the native load profiles' file.
#[doc(hidden)]
pub fn torus_text(triangles: usize) -> String {
    use std::fmt::Write as _;
    let nv = ((triangles as f64 / 4.0).sqrt().round() as usize).max(3);
    let nu = (triangles / (2 * nv)).max(3);
    let mut s = String::with_capacity(nu * nv * 80);
    for i in 0..nu {
        let u = i as f64 / nu as f64 * std::f64::consts::TAU;
        for j in 0..nv {
            let v = j as f64 / nv as f64 * std::f64::consts::TAU;
            let (x, y, z) = ((2.0 + 0.6 * v.cos()) * u.cos(), (2.0 + 0.6 * v.cos()) * u.sin(), 0.6 * v.sin());
            let _ = writeln!(s, "v {x:.6} {y:.6} {z:.6}");
        }
    }
    let id = |i: usize, j: usize| (i % nu) * nv + (j % nv) + 1;
    for i in 0..nu {
        for j in 0..nv {
            let (a, b, c, d) = (id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1));
            let _ = writeln!(s, "f {a} {b} {c}\nf {a} {c} {d}");
        }
    }
    s
}

/// Larger polygons are refused: a fan over a million-vertex outline is a million slivers, and
/// no mesh format in use writes such faces.
pub const MAX_FACE_VERTICES: usize = 65_536;

#[derive(Debug, Clone)]
pub struct LoadedObj {
    pub mesh: Mesh,
    /// What was skipped or could not be honoured; the model still loaded.
    pub warnings: Vec<String>,
}

pub fn load(bytes: &[u8], libraries: &MaterialLibraries, progress: &mut Progress) -> Result<LoadedObj> {
    load_in_pieces(bytes, libraries, progress, chunked::PIECE)
}

/// [`load`] with the threaded core's pieces of `piece` bytes (tests put borders everywhere).
#[doc(hidden)]
pub fn load_in_pieces(
    bytes: &[u8],
    libraries: &MaterialLibraries,
    progress: &mut Progress,
    piece: usize,
) -> Result<LoadedObj> {
    let text = lines::decode(bytes)?;
    let parsed = prepass::parse(&text, libraries, progress, piece)?;
    drop(text);
    progress.report(ProgressStage::Indexing, 0.0)?;
    let mut warnings = parsed.warnings;

    // Colours: every supplied library `mtllib` named, later definitions winning (as in tobj).
    let mut definitions: HashMap<String, mtl::Definition> = HashMap::new();
    for name in &parsed.libraries {
        if let Some(bytes) = libraries.get(name) {
            definitions.extend(mtl::read_library(name, bytes, &mut warnings).into_iter().map(|d| (d.name.clone(), d)));
        }
    }
    let mut materials = parsed.materials;
    let mut undefined = Vec::new();
    for m in &mut materials {
        if let Some(name) = &m.name {
            match definitions.get(name) {
                Some(d) => {
                    m.color = d.color;
                    m.maps = d.maps.clone();
                }
                None => undefined.push(name.as_str()),
            }
        }
    }
    if !parsed.libraries.is_empty() && !undefined.is_empty() {
        let more = if undefined.len() > 5 { format!(" and {} more", undefined.len() - 5) } else { String::new() };
        let list: Vec<String> = undefined.iter().take(5).map(|n| format!("'{n}'")).collect();
        warnings
            .push(format!("materials not defined in the given libraries, shown uncoloured: {}{more}", list.join(", ")));
    }
    let mut parts = parsed.parts;
    for &(part, material) in &parsed.runs {
        let slot = &mut parts[part as usize].color;
        if slot.is_none() {
            *slot = materials[material as usize].color;
        }
    }
    progress.report(ProgressStage::Indexing, 0.5)?;
    let mut mesh = Mesh::new(parsed.positions, parsed.triangles, parsed.triangle_parts, parts)?
        .with_materials(parsed.triangle_materials, materials)?;
    if let Some(uvs) = parsed.uvs {
        mesh = mesh.with_partial_uvs(uvs)?;
    }
    if let Some(normals) = parsed.normals {
        mesh = mesh.with_partial_normals(normals)?;
    }
    if let Some(colors) = parsed.colors {
        mesh = mesh.with_colors(colors)?;
    }
    progress.report(ProgressStage::Indexing, 1.0)?;
    Ok(LoadedObj { mesh, warnings })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::error::Error;
    use glam::Vec3;
    use std::fmt::Write as _;

    fn load_str(s: &str) -> Result<LoadedObj> {
        load(s.as_bytes(), &MaterialLibraries::default(), &mut Progress::none())
    }

    /// Loads `obj` with one material library supplied, as when both files are opened together.
    fn load_with_library(name: &str, mtl: &[u8], obj: &str) -> LoadedObj {
        let mut libs = MaterialLibraries::default();
        libs.insert(name, mtl.to_vec());
        load(obj.as_bytes(), &libs, &mut Progress::none()).unwrap()
    }

    fn line_of(r: Result<LoadedObj>) -> Option<usize> {
        r.expect_err("should fail").line()
    }

    #[test]
    fn quad_is_fan_triangulated_in_file_order() {
        let m = load_str("v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\nf 1 3 2\n").unwrap().mesh;
        assert_eq!(m.triangles(), &[[0, 1, 2], [0, 2, 3], [0, 2, 1]]);
    }

    #[test]
    fn negative_indices_are_relative() {
        let m = load_str("v 0 0 0\nv 1 0 0\nv 0 1 0\nf -3 -2 -1\nv 0 0 1\nf 1 -2 -1\n").unwrap().mesh;
        assert_eq!(m.triangles().len(), 2);
        assert_eq!(m.corners(1)[2], Vec3::Z);
        assert_eq!(m.corners(1)[1], Vec3::Y);
    }

    #[test]
    fn crlf_lone_cr_and_continuation() {
        let m = load_str("v 0 0 0\r\nv 1 0 0\rv 0 1 0\r\nv 0 0 1\nf 1 \\\r\n 2 \\\n3\nf 1 2 4").unwrap().mesh;
        assert_eq!(m.triangles().len(), 2);
        assert_eq!(m.positions().len(), 4);
    }

    #[test]
    fn continuation_keeps_first_line_number() {
        let r = load_str("v 0 0 0\nv 1 \\\n0 \\\nnan\nf 1 2 3\n");
        assert_eq!(line_of(r), Some(2));
    }

    #[test]
    fn trailing_comments_are_ignored() {
        let m = load_str("v 0 0 0 # origin\nv 1 0 0\nv 0 1 0\nf 1 2 3 # the face\n").unwrap();
        assert_eq!(m.mesh.triangles().len(), 1);
        assert!(m.warnings.is_empty(), "{:?}", m.warnings);
    }

    #[test]
    fn names_keep_their_hash() {
        let s = "mtllib max.mtl\nv 0 0 0 #a\nv 1 0 0\nv 0 1 0\ng Box#1\nusemtl Material #25\nf 1 2 3 # x\n";
        let m = load_with_library("max.mtl", b"newmtl Material #25\nKd 0 0 1\n", s);
        assert!(m.warnings.is_empty(), "{:?}", m.warnings);
        assert_eq!(m.mesh.parts()[0].name.as_deref(), Some("Box#1"));
        assert_eq!(m.mesh.parts()[0].color, Some([0.0, 0.0, 1.0]));
    }

    #[test]
    fn latin1_bytes_decode_lossily() {
        let mut bytes = b"# caf\xe9\ng gr\xfcn\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n".to_vec();
        bytes.extend_from_slice(b"\n");
        let m = load(&bytes, &MaterialLibraries::default(), &mut Progress::none()).unwrap();
        assert_eq!(m.mesh.parts()[0].name.as_deref(), Some("gr\u{fffd}n"));
    }

    #[test]
    fn empty_and_comment_only_files_have_no_faces() {
        assert!(matches!(load_str(""), Err(Error::NoFaces { .. })));
        assert!(matches!(load_str("# nothing\n\n   \n"), Err(Error::NoFaces { .. })));
        assert!(matches!(load_str("v 0 0 0\nv 1 1 1\n"), Err(Error::NoFaces { .. })));
    }

    #[test]
    fn only_short_faces_is_no_faces_and_says_so() {
        let err = load_str("v 0 0 0\nv 1 0 0\nf 1 2\n").unwrap_err();
        assert!(err.to_string().contains("faces with fewer than 3 vertices: 1 (at line 3)"), "{err}");
    }

    #[test]
    fn short_faces_lines_and_points_are_counted() {
        let m = load_str("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2\nl 1 2\np 1\nf 1 2 3\nf 3\n").unwrap();
        assert_eq!(m.mesh.triangles().len(), 1);
        let w = m.warnings.join("\n");
        assert!(w.contains("skipped faces with fewer than 3 vertices: 2 (first at line 4)"), "{w}");
        assert!(w.contains("skipped polylines (l): 1 (at line 5)"), "{w}");
        assert!(w.contains("skipped point elements (p): 1 (at line 6)"), "{w}");
    }

    /// Regression (issue 5, defect 5): this used to accept any of three errors.
    #[test]
    fn binary_junk_is_refused() {
        let junk: Vec<u8> = (0..4096u32).map(|i| (i.wrapping_mul(2654435761) >> 13) as u8).collect();
        let first_zero = junk.iter().position(|&b| b == 0).unwrap();
        let err = load(&junk, &MaterialLibraries::default(), &mut Progress::none()).unwrap_err();
        assert_eq!(err, Error::NotText { offset: first_zero });
        // Junk without zero bytes is text to the decoder; its first line names no directive
        // we know, so nothing forms a face.
        let junk: Vec<u8> = junk.into_iter().map(|b| b.max(1)).collect();
        let err = load(&junk, &MaterialLibraries::default(), &mut Progress::none()).unwrap_err();
        assert!(matches!(err, Error::NoFaces { .. }), "{err}");
    }

    /// Regression (issue 5, defect 6): UTF-16 with a BOM was "binary data".
    #[test]
    fn utf16_with_bom_loads() {
        let text = "g caf\u{e9}\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
        for be in [false, true] {
            let mut bytes = if be { vec![0xfe, 0xff] } else { vec![0xff, 0xfe] };
            for u in text.encode_utf16() {
                bytes.extend(if be { u.to_be_bytes() } else { u.to_le_bytes() });
            }
            let m = load(&bytes, &MaterialLibraries::default(), &mut Progress::none()).unwrap().mesh;
            assert_eq!(m.triangles().len(), 1);
            assert_eq!(m.parts()[0].name.as_deref(), Some("caf\u{e9}"));
        }
    }

    #[test]
    fn utf8_bom_is_stripped() {
        // Without stripping, the first keyword is "\u{feff}v" and vertex 1 is missing.
        let m = load(
            b"\xef\xbb\xbfv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n",
            &MaterialLibraries::default(),
            &mut Progress::none(),
        )
        .unwrap();
        assert!(m.warnings.is_empty(), "{:?}", m.warnings);
        assert_eq!(m.mesh.positions().len(), 3);
    }

    /// Regression (issue 5, defect 3): `# exported to C:\models\` swallowed the next `v`,
    /// shifting every later index.
    #[test]
    fn a_comment_ending_in_backslash_does_not_swallow_the_next_line() {
        let m =
            load_str("# exported to C:\\models\\\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3 # C:\\x\\\nf 3 2 1\n").unwrap();
        assert_eq!(m.mesh.positions().len(), 3);
        assert_eq!(m.mesh.triangles().len(), 2);
        assert_eq!(m.mesh.corners(0), [Vec3::ZERO, Vec3::X, Vec3::Y]);
    }

    /// Regression (issue 5, defect 6): 1e308 is a finite number; the message said otherwise.
    #[test]
    fn overflowing_coordinates_say_so() {
        let err = load_str("v 0 1e308 0\n").unwrap_err();
        assert_eq!(err.to_string(), "line 1: vertex y coordinate '1e308' overflows 32-bit floats (largest ±3.4e38)");
        let err = load_str("v 0 0 -1e39\n").unwrap_err();
        assert!(err.to_string().contains("'-1e39' overflows 32-bit floats"), "{err}");
        let err = load_str("v 0 0 -inf\n").unwrap_err();
        assert_eq!(err.to_string(), "line 1: vertex z coordinate '-inf' is not finite");
        let err = load_str("v 1e30 1 1 1e-30\n").unwrap_err();
        assert_eq!(err.to_string(), "line 1: vertex coordinate divided by w overflows 32-bit floats");
    }

    /// Regression (issue 5, defect 6): references to missing `vt`/`vn` were accepted silently.
    #[test]
    fn dangling_texture_and_normal_references_warn() {
        let s = "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1/1 2/2 3/1\nvn 0 0 1\nf 1//1 2//2 3//-2\nf 1/-1/1 2/1/1 3/1/1\nf 1/9\n";
        let m = load_str(s).unwrap();
        assert_eq!(m.mesh.triangles().len(), 3);
        let w = m.warnings.join("\n");
        assert!(w.contains("ignored face references to missing texture coordinates (vt): 1 (at line 5)"), "{w}");
        assert!(w.contains("ignored face references to missing normals (vn): 2 (first at line 7)"), "{w}");
        assert!(!w.contains("line 9: "), "a skipped short face's references are not counted: {w}");
        let clean = load_str("v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvn 0 0 1\nf 1/1/1 2/1/1 3/-1/-1\n").unwrap();
        assert!(clean.warnings.is_empty(), "{:?}", clean.warnings);
    }

    /// Regression (issue 5, defect 6): colours followed parts, so one `o` with several `usemtl`
    /// runs showed one colour.
    #[test]
    fn materials_follow_usemtl_runs_inside_one_part() {
        let s = "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\no thing\nf 1 2 3\nusemtl orange\nf 1 2 3\nf 1 3 2\nusemtl grey\nf 2 1 3\nusemtl orange\nf 3 2 1\ng other\nf 1 2 3\nusemtl nowhere\nf 1 2 3\n";
        let m = load_with_library("m.mtl", b"newmtl orange\nKd 1 0.5 0\nnewmtl grey\nKd 0.5 0.5 0.5\n", s);
        let mesh = &m.mesh;
        assert_eq!(mesh.parts().len(), 2, "parts are still the o/g names");
        assert_eq!(mesh.triangle_parts(), &[0, 0, 0, 0, 0, 1, 1]);
        let names: Vec<Option<&str>> = mesh.materials().iter().map(|m| m.name.as_deref()).collect();
        assert_eq!(names, vec![None, Some("orange"), Some("grey"), Some("nowhere")]);
        assert_eq!(mesh.triangle_materials(), &[0, 1, 1, 2, 1, 1, 3]);
        assert_eq!(mesh.materials()[1].color, Some([1.0, 0.5, 0.0]));
        assert_eq!(mesh.materials()[2].color, Some([0.5, 0.5, 0.5]));
        assert_eq!(mesh.materials()[0].color, None);
        assert_eq!(mesh.parts()[0].color, Some([1.0, 0.5, 0.0]), "a part shows its first coloured material");
        assert_eq!(mesh.parts()[1].color, Some([1.0, 0.5, 0.0]), "usemtl carries across g");
        assert!(m.warnings.iter().any(|w| w.contains("'nowhere'")), "{:?}", m.warnings);
    }

    #[test]
    fn short_faces_are_skipped_before_their_indices_are_checked() {
        let m = load_str("v 0 0 0\nv 1 0 0\nv 0 1 0\nv 5 5 5\nf 1 99\nf 4 4\nf 1 2 3\n").unwrap();
        assert_eq!(m.mesh.positions().len(), 3, "vertex 4 is used only by a skipped face");
        assert!(m.warnings[0].contains("faces with fewer than 3 vertices: 2"), "{:?}", m.warnings);
    }

    #[test]
    fn non_finite_coordinates_are_refused_with_line() {
        assert_eq!(line_of(load_str("v 0 0 0\nv 1 nan 0\nv 0 1 0\nf 1 2 3\n")), Some(2));
        assert_eq!(line_of(load_str("v 0 0 0\nv 1 0 0\nv inf 1 0\nf 1 2 3\n")), Some(3));
        assert_eq!(line_of(load_str("v 1e39 0 0\n")), Some(1), "overflows f32");
        assert_eq!(line_of(load_str("v 0 0 0\nv 0 0 0\nv 1e400 0 0\n")), Some(3), "overflows f64 too");
        assert_eq!(line_of(load_str("v 1 1 1 0\n")), Some(1), "w = 0");
        assert_eq!(line_of(load_str("v 1e30 1 1 1e-30\n")), Some(1), "x / w overflows");
    }

    #[test]
    fn truncated_and_malformed_lines_are_refused_with_line() {
        assert_eq!(line_of(load_str("v 0 0 0\nv 1 0\n")), Some(2));
        assert_eq!(line_of(load_str("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 x\n")), Some(4));
        assert_eq!(line_of(load_str("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 /3\n")), Some(4));
        assert_eq!(line_of(load_str("v 0 0 0 1 1\n")), Some(1));
        let err = load_str("v 0 0 0\nv 1 0 abc\n").unwrap_err();
        assert_eq!(err.to_string(), "line 2: vertex z coordinate 'abc' is not a number");
    }

    #[test]
    fn out_of_range_indices_are_refused_with_line() {
        let base = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
        assert_eq!(line_of(load_str(&format!("{base}f 1 2 4\n"))), Some(4));
        assert_eq!(line_of(load_str(&format!("{base}f 1 2 0\n"))), Some(4));
        assert_eq!(line_of(load_str(&format!("{base}f -1 -2 -4\n"))), Some(4));
        assert_eq!(line_of(load_str(&format!("{base}f 1 2 99999999999999999999\n"))), Some(4));
        let err = load_str(&format!("{base}f 1 2 4\n")).unwrap_err();
        assert_eq!(err.to_string(), "line 4: face refers to vertex 4, but 3 vertices are defined before this line");
    }

    /// An n-gon over n points on the unit circle.
    fn polygon(n: usize) -> String {
        let mut s = String::with_capacity(n * 24);
        for i in 0..n {
            let a = i as f32 / n as f32 * std::f32::consts::TAU;
            let _ = writeln!(s, "v {} {} 0", a.cos(), a.sin());
        }
        s.push('f');
        for i in 1..=n {
            let _ = write!(s, " {i}");
        }
        s.push('\n');
        s
    }

    #[test]
    fn a_million_gon_is_refused_without_panic() {
        let n = 1_000_000;
        let err = load_str(&polygon(n)).unwrap_err();
        assert_eq!(err.line(), Some(n + 1));
        assert!(err.to_string().contains("1000000 vertices"), "{err}");
    }

    #[test]
    fn largest_allowed_polygon_loads() {
        let n = MAX_FACE_VERTICES;
        assert_eq!(load_str(&polygon(n)).unwrap().mesh.triangles().len(), n - 2);
    }

    #[test]
    fn identical_points_merge_across_parts() {
        let s = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv -0 0 0\nv 1 1 0\ng a\nf 1 2 3\ng b\nf 4 5 3\ng a\nf 2 5 3\n";
        let m = load_str(s).unwrap().mesh;
        assert_eq!(m.positions().len(), 4, "vertex 4 (-0,0,0) is vertex 1");
        assert_eq!(m.parts().len(), 2, "a, b, a is two parts");
        assert_eq!(m.triangle_parts(), &[0, 1, 0]);
        assert_eq!(m.triangles()[1][0], m.triangles()[0][0]);
    }

    #[test]
    fn faces_before_any_group_have_an_unnamed_part() {
        let m = load_str("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\no named\nf 1 3 2\n").unwrap().mesh;
        assert_eq!(m.parts()[0].name, None);
        assert_eq!(m.parts()[1].name.as_deref(), Some("named"));
    }

    #[test]
    fn empty_usemtl_and_missing_library_warn() {
        let s = "mtllib 00.mtl\nusemtl \nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
        let m = load_str(s).unwrap();
        let w = m.warnings.join("\n");
        assert!(w.contains("'00.mtl' (line 1) was not given"), "{w}");
        assert!(w.contains("'usemtl' lines without a material name: 1 (at line 2)"), "{w}");
    }

    #[test]
    fn mtllib_never_reads_a_path() {
        let s = "mtllib ../../../../etc/passwd\nusemtl root\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
        let m = load_str(s).unwrap();
        assert!(m.warnings.iter().any(|w| w.contains("'../../../../etc/passwd'")));
        assert_eq!(m.mesh.parts()[0].color, None);
    }

    #[test]
    fn supplied_library_colours_parts_by_file_name() {
        let s = "mtllib some/dir/paint.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\ng body\nusemtl red\nf 1 2 3\ng wheel\nusemtl blue\nf 1 3 2\n";
        let m = load_with_library("Paint.MTL", b"newmtl red\nKd 1 0 0\nnewmtl blue\nKd 0 0 1\n", s);
        assert!(m.warnings.is_empty(), "{:?}", m.warnings);
        assert_eq!(m.mesh.parts()[0].color, Some([1.0, 0.0, 0.0]));
        assert_eq!(m.mesh.parts()[1].color, Some([0.0, 0.0, 1.0]));
    }

    #[test]
    fn broken_library_is_a_warning_not_an_error() {
        let s = "mtllib bad.mtl\nusemtl a\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
        let m = load_with_library("bad.mtl", b"newmtl \nKd x y z\n", s);
        assert!(m.warnings.iter().any(|w| w.contains("'bad.mtl' could not be read")), "{:?}", m.warnings);
    }

    #[test]
    fn short_colour_lines_in_a_library_are_dropped_not_fatal() {
        let s = "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\ng x\nusemtl a\nf 1 2 3\ng y\nusemtl b\nf 1 3 2\n";
        let m = load_with_library("m.mtl", b"newmtl a\r\nKd 1 0\r\nKa\nKs 0.5 0.5 0.5\nnewmtl b\nKd 0 1 0\n", s);
        let w = m.warnings.join("\n");
        assert!(w.contains("'m.mtl' line 2: 'Kd' needs 3 numbers; ignored"), "{w}");
        assert!(w.contains("'m.mtl' line 3: 'Ka' needs 3 numbers"), "{w}");
        assert_eq!(m.mesh.parts()[0].color, None);
        assert_eq!(m.mesh.parts()[1].color, Some([0.0, 1.0, 0.0]));
    }

    /// Regression (issue 5, defect 5): the coloured vertices were never checked.
    #[test]
    fn vertex_colours_and_weights() {
        let m = load_str("v 0.25 0 0 1 0 0\nv 2 0 0 2\nv 0 1 0.5 0.5 0.5 0.5\nf 1 2 3\n").unwrap();
        assert_eq!(
            m.warnings,
            vec!["vertices without a colour in a file whose other vertices have one: 1 (at line 2); shown white"]
        );
        assert_eq!(m.mesh.vertex_colors(), Some(&[[1.0, 0.0, 0.0], [1.0, 1.0, 1.0], [0.5, 0.5, 0.5]][..]));
        let c = m.mesh.corners(0);
        assert_eq!(c[0], Vec3::new(0.25, 0.0, 0.0), "x y z r g b: the colour is dropped, not read as xyz");
        assert_eq!(c[1], Vec3::X, "x y z w: divided by w");
        assert_eq!(c[2], Vec3::new(0.0, 1.0, 0.5));
        assert_eq!(line_of(load_str("v 0 0 0 1 nan 0\n")), Some(1), "colours are checked");
    }

    #[test]
    fn texture_coordinates_and_normals_are_kept_per_corner() {
        // A quad split along its diagonal whose second triangle has its own UV at vertex 1:
        // a seam there; normals are shared except one crease at vertex 3.
        let s = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nvt 0.5 0.5\nvn 0 0 1\nvn 0 1 0\n\
                 f 1/1/1 2/2/1 3/3/1\nf 1/5/1 3/3/1 4/4/2\n";
        let m = load_str(s).unwrap();
        assert!(m.warnings.is_empty(), "{:?}", m.warnings);
        let uv = m.mesh.uvs().unwrap();
        assert_eq!(uv.index, vec![[0, 1, 2], [4, 2, 3]]);
        assert_eq!(uv.triangle(1), [[0.5, 0.5], [1.0, 1.0], [0.0, 1.0]]);
        let n = m.mesh.file_normals().unwrap();
        assert_eq!(n.triangle(1), [[0.0, 0.0, 1.0], [0.0, 0.0, 1.0], [0.0, 1.0, 0.0]]);
        let a = crate::stats::AttributeStats::of(&m.mesh);
        assert_eq!((a.uv_seam_vertices, a.normal_crease_vertices), (1, 0));
        assert!(a.uvs && a.normals && !a.vertex_colors);
    }

    #[test]
    fn relative_and_quad_texture_references_follow_the_fan() {
        let s = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1 0\nf -4/-4 -3/-3 -2/-2 -1/-1\n";
        let m = load_str(s).unwrap().mesh;
        assert_eq!(m.uvs().unwrap().index, vec![[0, 1, 2], [0, 2, 3]]);
        assert!(m.file_normals().is_none());
    }

    #[test]
    fn faces_without_vt_keep_the_others_uvs_and_say_how_many() {
        let s =
            "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0.25 0.75\nvn 1 0 0\nf 1 2 3\nf 1/1 2/1 3/1\nf 1//1 2//1 3//1\nf 3 2 1\n";
        let m = load_str(s).unwrap();
        let w = m.warnings.join("\n");
        assert!(
            w.contains("faces without texture coordinates (vt) in a file whose other faces have them: 3 (first at line 6); their corners get UV (0, 0)"),
            "{w}"
        );
        assert!(
            w.contains("faces without normals (vn) in a file whose other faces have them: 3 (first at line 6)"),
            "{w}"
        );
        let uv = m.mesh.uvs().unwrap();
        assert_eq!(uv.triangle(0), [[0.0, 0.0]; 3]);
        assert_eq!(uv.triangle(1), [[0.25, 0.75]; 3]);
        let n = m.mesh.file_normals().unwrap();
        assert_eq!(n.triangle(2), [[1.0, 0.0, 0.0]; 3]);
        assert_eq!(n.triangle(0)[0], m.mesh.vertex_normals()[0].to_array(), "computed where the file has none");
    }

    #[test]
    fn files_without_attributes_have_none() {
        // vt records that no face uses, and faces whose every vn reference dangles, add nothing.
        let m = load_str("v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1 2 3\nf 1//4 2//4 3//4\n").unwrap();
        assert!(m.mesh.uvs().is_none() && m.mesh.file_normals().is_none() && m.mesh.vertex_colors().is_none());
        assert_eq!(m.warnings.len(), 1, "only the dangling references: {:?}", m.warnings);
    }

    #[test]
    fn bad_texture_coordinates_and_normals_are_refused_with_line() {
        assert_eq!(line_of(load_str("v 0 0 0\nvt 0 nan\n")), Some(2));
        assert_eq!(line_of(load_str("v 0 0 0\nvt\n")), Some(2));
        assert_eq!(line_of(load_str("vt 0 0 0 0\n")), Some(1));
        assert_eq!(line_of(load_str("vn 0 1\n")), Some(1));
        let err = load_str("vn 0 1 x\n").unwrap_err();
        assert_eq!(err.to_string(), "line 1: normal z 'x' is not a number");
        let err = load_str("v 0 0 0\nvt 1e39\n").unwrap_err();
        assert!(err.to_string().contains("texture coordinate u '1e39' overflows"), "{err}");
        assert!(load_str("v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0.5\nf 1/1 2/1 3/1\n").unwrap().mesh.uvs().is_some());
    }

    #[test]
    fn materials_carry_their_texture_maps() {
        let s = "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nusemtl skin\nf 1/1 2/1 3/1\n";
        let m = load_with_library("m.mtl", b"newmtl skin\nKd 1 1 1\nmap_Kd -s 1 1 1 spot texture.png\n", s);
        assert!(m.warnings.is_empty(), "{:?}", m.warnings);
        let skin = &m.mesh.materials()[0];
        assert_eq!(skin.maps.diffuse.as_deref(), Some("spot texture.png"));
        let stats = crate::MeshStats::of(&m.mesh);
        assert_eq!(stats.materials[0].maps[0].slot, "map");
    }

    #[test]
    fn unknown_and_free_form_directives_warn() {
        let s = "v 0 0 0\nv 1 0 0\nv 0 1 0\nt crease 2 1 0 1\nt crease\ncstype bspline\nf 1 2 3\n";
        let w = load_str(s).unwrap().warnings.join("\n");
        assert!(w.contains("lines with unknown directives (t): 2 (first at line 4)"), "{w}");
        assert!(w.contains("free-form curve/surface lines (not supported): 1 (at line 6)"), "{w}");
    }

    #[test]
    fn progress_reaches_the_end() {
        let mut seen = Vec::new();
        let mut record = |s: ProgressStage, f: f64| {
            seen.push((s.label().to_string(), f));
            true
        };
        load(
            "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n".as_bytes(),
            &MaterialLibraries::default(),
            &mut Progress::new(&mut record),
        )
        .unwrap();
        assert_eq!(seen.first().map(|s| s.0.as_str()), Some("parsing"));
        assert_eq!(seen.last(), Some(&("indexing".to_string(), 1.0)));
    }
}
