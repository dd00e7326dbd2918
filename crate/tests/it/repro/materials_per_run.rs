//! One `o` with several `usemtl` showed one colour: colours followed parts.
use super::common::stats_with;

#[test]
fn material_runs_inside_one_object_keep_their_colours() {
    let mut obj =
        String::from("mtllib paint.mtl\no body\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl grey\nf 1 2 3\nusemtl orange\n");
    obj.push_str(&"f 1 2 3\n".repeat(3));
    let mtl: &[u8] = b"newmtl grey\nKd 0.5 0.5 0.5\nnewmtl orange\nKd 1 0.5 0\n";
    let (s, warnings) = stats_with(obj.as_bytes(), &[("paint.mtl", mtl)]);
    assert!(warnings.is_empty(), "{warnings:?}");
    assert_eq!(s.parts, 1);
    assert_eq!(s.part_list[0].triangles, 4);
    type Row<'a> = (Option<&'a str>, Option<[f64; 3]>, usize);
    let m: Vec<Row> = s.materials.iter().map(|m| (m.name.as_deref(), m.color, m.triangles)).collect();
    assert_eq!(m, vec![(Some("grey"), Some([0.5, 0.5, 0.5]), 1), (Some("orange"), Some([1.0, 0.5, 0.0]), 3)]);
}
