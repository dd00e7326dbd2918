//! Mesh → OBJ text (+ its MTL). One `o` per part and a `usemtl` at every material change, so a
//! file read back has the same triangles in the same order (triangle ids survive a round trip),
//! the same parts and the same material runs; `vt`/`vn` as the mesh keeps them (seams stay
//! seams), vertex colours as `v x y z r g b`, and an MTL naming each material's colour and
//! texture maps, so a textured model re-opens textured when both files are opened together.

use super::placed_positions;
use crate::mesh::{Material, Mesh};
use glam::DMat4;
use std::fmt::Write as _;

pub struct ObjFiles {
    pub obj: String,
    /// The material library, when a name for it was asked for and some material has a name,
    /// a colour or a map.
    pub mtl: Option<String>,
}

/// `transform`: written positions are `transform · p` (the model as placed), normals by its
/// inverse transpose, or the file's own coordinates when `None`. Coordinates print as the
/// shortest decimal that reads back to the same f32. `mtl_name`: the library's file name, for
/// the `mtllib` line; `None` writes no library.
pub fn write(mesh: &Mesh, name: &str, transform: Option<DMat4>, mtl_name: Option<&str>) -> ObjFiles {
    let positions = placed_positions(mesh, transform);
    let flip = super::mirrors(transform);
    let inverse_transpose = transform.map(|m| m.inverse().transpose());
    let uvs = mesh.uvs();
    let normals = mesh.file_normals();
    let colors = mesh.vertex_colors();
    let per_triangle = 24 + if uvs.is_some() { 24 } else { 0 } + if normals.is_some() { 24 } else { 0 };
    let mut out = String::with_capacity(positions.len() * 36 + mesh.triangles().len() * per_triangle);
    let _ = writeln!(out, "# {} — written by Meshscope", name.replace(['\n', '\r'], " "));
    let _ = writeln!(out, "# {} vertices, {} triangles", positions.len(), mesh.triangles().len());
    let names = material_names(mesh.materials());
    let library = mtl_name.filter(|_| names.iter().any(Option::is_some));
    if let Some(lib) = library {
        let _ = writeln!(out, "mtllib {lib}");
    }
    for (v, q) in positions.iter().enumerate() {
        match colors {
            Some(c) => {
                let [r, g, b] = c[v];
                let _ = writeln!(out, "v {} {} {} {r} {g} {b}", q.x, q.y, q.z);
            }
            None => {
                let _ = writeln!(out, "v {} {} {}", q.x, q.y, q.z);
            }
        }
    }
    for [u, v] in uvs.iter().flat_map(|a| &a.values) {
        let _ = writeln!(out, "vt {u} {v}");
    }
    for n in normals.iter().flat_map(|a| &a.values) {
        let [x, y, z] = super::placed_normal(*n, inverse_transpose);
        let _ = writeln!(out, "vn {x} {y} {z}");
    }
    let parts = mesh.parts();
    let mut part = u32::MAX;
    let mut material = u32::MAX;
    for (t, tri) in mesh.triangles().iter().enumerate() {
        let p = mesh.triangle_parts()[t];
        if p != part {
            part = p;
            // A part without a name still needs its own `o`, or it would merge into the last one.
            let label = parts[p as usize].name.clone().unwrap_or_else(|| format!("part{p}"));
            let _ = writeln!(out, "o {label}");
        }
        let m = mesh.triangle_materials()[t];
        if m != material {
            material = m;
            if let Some(n) = &names[m as usize] {
                let _ = writeln!(out, "usemtl {n}");
            }
        }
        let order = if flip { [0, 2, 1] } else { [0, 1, 2] };
        out.push('f');
        for k in order {
            let _ = write!(out, " {}", tri[k] + 1);
            match (uvs, normals) {
                (Some(u), Some(n)) => {
                    let _ = write!(out, "/{}/{}", u.index[t][k] + 1, n.index[t][k] + 1);
                }
                (Some(u), None) => {
                    let _ = write!(out, "/{}", u.index[t][k] + 1);
                }
                (None, Some(n)) => {
                    let _ = write!(out, "//{}", n.index[t][k] + 1);
                }
                (None, None) => {}
            }
        }
        out.push('\n');
    }
    let mtl = library.map(|_| mtl_text(mesh.materials(), &names));
    ObjFiles { obj: out, mtl }
}

/// The `usemtl` name of each material: its own, or `material{i}` for one without a name that
/// has something to say (a colour, a map) or follows a named one (else it would inherit the
/// previous `usemtl` on reading); `None` for a plain unnamed material before any name.
fn material_names(materials: &[Material]) -> Vec<Option<String>> {
    let any_named = materials.iter().any(|m| m.name.is_some());
    materials
        .iter()
        .enumerate()
        .map(|(i, m)| match &m.name {
            Some(n) => Some(n.clone()),
            None if m.color.is_some() || !m.maps.is_empty() || (any_named && i > 0) => Some(format!("material{i}")),
            None => None,
        })
        .collect()
}

/// The file name a texture is written under beside the OBJ (and named by in its MTL): the
/// last component of the name its material gives, since a download has no folders.
pub fn map_file_name(map: &str) -> String {
    map.rsplit(['/', '\\']).next().unwrap_or(map).to_string()
}

fn mtl_text(materials: &[Material], names: &[Option<String>]) -> String {
    let mut out = String::from("# written by Meshscope\n");
    let mut written: Vec<&str> = Vec::new();
    for (m, name) in materials.iter().zip(names) {
        let Some(name) = name else { continue };
        if written.contains(&name.as_str()) {
            continue;
        }
        written.push(name);
        let _ = writeln!(out, "\nnewmtl {name}");
        if let Some([r, g, b]) = m.color {
            let _ = writeln!(out, "Kd {r} {g} {b}");
        }
        for (_, key, file) in m.maps.slots() {
            if let Some(file) = file {
                let _ = writeln!(out, "{key} {}", map_file_name(file));
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::obj::{load, MaterialLibraries};
    use crate::progress::Progress;

    fn read(obj: &str, mtl: Option<&str>) -> crate::obj::LoadedObj {
        let mut libs = MaterialLibraries::default();
        if let Some(m) = mtl {
            libs.insert("out.mtl", m.as_bytes().to_vec());
        }
        load(obj.as_bytes(), &libs, &mut Progress::none()).unwrap()
    }

    #[test]
    fn textured_round_trip_keeps_uvs_normals_and_maps() {
        let src = "mtllib in.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nvt 0.5 0.5\nvn 0 0 1\nvn 0 1 0\no quad\nusemtl skin\nf 1/1/1 2/2/1 3/3/1\nf 1/5/1 3/3/1 4/4/2\n";
        let mut libs = MaterialLibraries::default();
        libs.insert("in.mtl", b"newmtl skin\nKd 1 0.5 0\nmap_Kd -s 1 1 1 skin.png\nmap_Bump b.png\n".to_vec());
        let m = load(src.as_bytes(), &libs, &mut Progress::none()).unwrap().mesh;
        let files = write(&m, "q", None, Some("out.mtl"));
        let mtl = files.mtl.unwrap();
        assert!(mtl.contains("newmtl skin\nKd 1 0.5 0\nmap_Kd skin.png\nmap_Bump b.png\n"), "{mtl}");
        let back = read(&files.obj, Some(&mtl));
        assert!(back.warnings.is_empty(), "{:?}", back.warnings);
        let b = back.mesh;
        assert_eq!(b.triangles(), m.triangles());
        assert_eq!(b.uvs(), m.uvs());
        assert_eq!(b.file_normals(), m.file_normals());
        assert_eq!(b.materials(), m.materials());
    }

    #[test]
    fn round_trip_keeps_triangles_parts_and_coordinates() {
        let src = "v 0.1 0 0\nv 1 0 0\nv 0 1 -3.5e-7\nv 0 0 1\ng a\nusemtl red\nf 1 3 2\nusemtl blue\nf 1 2 4\no b\nf 2 3 4\n";
        let m = read(src, None).mesh;
        let back = read(&write(&m, "t.obj", None, None).obj, None).mesh;
        assert_eq!(back.triangles(), m.triangles());
        assert_eq!(back.positions(), m.positions(), "f32 coordinates survive exactly");
        assert_eq!(back.triangle_parts(), m.triangle_parts());
        assert_eq!(back.triangle_materials(), m.triangle_materials());
    }

    #[test]
    fn an_unnamed_material_after_a_named_one_gets_a_name() {
        let src = "v 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl red\nf 1 2 3\n";
        let m = read(src, None).mesh;
        let m = m.clone().with_materials(vec![1], vec![m.materials()[0].clone(), Material::default()]).unwrap();
        let text = write(&m, "t", None, None).obj;
        assert!(text.contains("usemtl material1\n"), "{text}");
    }

    #[test]
    fn colours_and_placement() {
        let m = read("v 0 0 0 1 0 0\nv 1 0 0 0 1 0\nv 0 1 0 0 0 1\nvn 0 0 1\nf 1//1 2//1 3//1\n", None).mesh;
        let t = DMat4::from_scale_rotation_translation(
            glam::DVec3::splat(2.0),
            glam::DQuat::from_rotation_x(std::f64::consts::FRAC_PI_2),
            glam::DVec3::new(0.0, 5.0, 0.0),
        );
        let text = write(&m, "t", Some(t), None).obj;
        assert!(text.contains("v 2 5 0 0 1 0\n"), "{text}");
        let back = read(&text, None).mesh;
        assert_eq!(back.vertex_colors(), m.vertex_colors());
        let n = back.file_normals().unwrap().values[0];
        assert!((n[1] + 1.0).abs() < 1e-6, "the normal turns with the model: {n:?}");
    }
}
