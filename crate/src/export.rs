//! Mesh → OBJ text: what "Download OBJ" writes and `meshscope simplify -o` saves. One `o` per
//! part and a `usemtl` at every material change, so a file read back has the same triangles in
//! the same order (triangle ids survive a round trip), the same parts and the same material runs.

use crate::mesh::Mesh;
use glam::{DMat4, DVec3};
use std::fmt::Write as _;

/// `transform`: written positions are `transform · p` (the model as placed in the scene), or
/// the file's own coordinates when `None`. Coordinates print as the shortest decimal that
/// reads back to the same f32.
pub fn to_obj(mesh: &Mesh, name: &str, transform: Option<DMat4>) -> String {
    let mut out = String::with_capacity(mesh.positions().len() * 36 + mesh.triangles().len() * 24);
    let _ = writeln!(out, "# {} — written by Meshscope", name.replace(['\n', '\r'], " "));
    let _ = writeln!(out, "# {} vertices, {} triangles", mesh.positions().len(), mesh.triangles().len());
    for p in mesh.positions() {
        let q = match transform {
            Some(m) => {
                let v = m.transform_point3(DVec3::new(p.x as f64, p.y as f64, p.z as f64));
                [v.x as f32, v.y as f32, v.z as f32]
            }
            None => p.to_array(),
        };
        let _ = writeln!(out, "v {} {} {}", q[0], q[1], q[2]);
    }
    let parts = mesh.parts();
    let materials = mesh.materials();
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
            if let Some(n) = &materials[m as usize].name {
                let _ = writeln!(out, "usemtl {n}");
            }
        }
        let _ = writeln!(out, "f {} {} {}", tri[0] + 1, tri[1] + 1, tri[2] + 1);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::obj::load;
    use crate::progress::Progress;
    use crate::MaterialLibraries;

    #[test]
    fn round_trip_keeps_triangles_parts_and_coordinates() {
        let src = "v 0.1 0 0\nv 1 0 0\nv 0 1 -3.5e-7\nv 0 0 1\ng a\nusemtl red\nf 1 3 2\nusemtl blue\nf 1 2 4\no b\nf 2 3 4\n";
        let m = load(src.as_bytes(), &MaterialLibraries::default(), &mut Progress::none()).unwrap().mesh;
        let text = to_obj(&m, "t.obj", None);
        let back = load(text.as_bytes(), &MaterialLibraries::default(), &mut Progress::none()).unwrap().mesh;
        assert_eq!(back.triangles(), m.triangles());
        assert_eq!(back.positions(), m.positions(), "f32 coordinates survive exactly");
        assert_eq!(back.triangle_parts(), m.triangle_parts());
        assert_eq!(
            back.parts().iter().map(|p| p.name.clone()).collect::<Vec<_>>(),
            vec![Some("a".into()), Some("b".into())]
        );
        assert_eq!(back.triangle_materials(), m.triangle_materials());
    }

    #[test]
    fn transform_is_applied_when_asked() {
        let m = load(b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", &MaterialLibraries::default(), &mut Progress::none())
            .unwrap()
            .mesh;
        let t =
            DMat4::from_scale_rotation_translation(DVec3::splat(2.0), glam::DQuat::IDENTITY, DVec3::new(0.0, 5.0, 0.0));
        let text = to_obj(&m, "t", Some(t));
        assert!(text.contains("v 2 5 0\n"), "{text}");
        assert!(text.contains("v 0 7 0\n"), "{text}");
    }
}
