//! Bad input never panics, and every outcome is a valid one: OBJ-shaped token soup, raw bytes,
//! wide coordinate ranges (1e-30…1e38) and broken material libraries end either in `Ok` with a
//! mesh whose invariants hold and whose stats are finite, or in an `Err` whose line number (when
//! it has one) is a line of the file.

use meshscope::obj::{lines::decode, load, MaterialLibraries};
use meshscope::weld;
use meshscope::MeshStats;
use proptest::prelude::*;

fn token() -> impl Strategy<Value = String> {
    prop_oneof![
        4 => prop::sample::select(vec!["v", "f", "g", "o", "usemtl", "mtllib", "l", "p", "vt", "vn", "s", "#", "\\", "fo"])
            .prop_map(str::to_string),
        4 => (-12i64..12).prop_map(|i| i.to_string()),
        3 => any::<f32>().prop_map(|f| f.to_string()),
        2 => prop::sample::select(vec![
            "nan", "inf", "-inf", "1e39", "-0", "0", "1/2/3", "1//2", "/", "//", "-1/-1", "99999999999999999999",
            "m.mtl", "a", "Kd", "\u{fffd}", "é", "\t", "\0",
        ])
        .prop_map(str::to_string),
    ]
}

/// Well-formed vertex, face and name lines (faces may still point out of range or at too few
/// vertices), with `garbage` in 10 lines token soup.
fn obj_text(garbage: u32) -> impl Strategy<Value = String> {
    let coord = prop_oneof![
        3 => (-4.0f32..4.0).prop_map(|f| f.to_string()),
        // Wide: mantissa × 10^e for e in -30..=38, both signs, up to the f32 limit.
        2 => (-3.4f64..3.4, -30i32..=38).prop_map(|(m, e)| format!("{m}e{e}")),
    ];
    let index = prop_oneof![8 => 1i64..5, 2 => -4i64..0, 1 => 0i64..12].prop_map(|i| i.to_string());
    let line = prop_oneof![
        4 => prop::collection::vec(coord, 3..5).prop_map(|c| format!("v {}", c.join(" "))),
        3 => prop::collection::vec(index, 2..6).prop_map(|i| format!("f {}", i.join(" "))),
        1 => prop::sample::select(vec!["g a", "o b", "usemtl m", "s 1", "# c", "", "l 1 2", "p 1"]).prop_map(str::to_string),
        garbage => prop::collection::vec(token(), 0..9).prop_map(|t| t.join(" ")),
    ];
    let sep = prop_oneof![12 => Just("\n"), 1 => Just("\r\n"), 1 => Just("\r"), 1 => Just(" \\\n")];
    // Four vertices up front, so faces over 1..4 are in range and many cases load.
    prop::collection::vec((line, sep), 0..40).prop_map(|lines| {
        lines.into_iter().fold("v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\n".to_string(), |s, (l, e)| s + &l + e)
    })
}

fn mtl_text() -> impl Strategy<Value = String> {
    let key = prop::sample::select(vec!["newmtl", "Kd", "Ka", "Ks", "Ke", "Ns", "d", "illum", "map_Kd", "Tf", "#"]);
    let line = (key, prop::collection::vec(token(), 0..5)).prop_map(|(k, t)| format!("{k} {}", t.join(" ")));
    prop::collection::vec(line, 0..16).prop_map(|l| l.join("\n"))
}

/// Physical lines of the file as the loader decodes it (`\n`, `\r\n`, lone `\r`).
fn line_count(bytes: &[u8]) -> usize {
    let Ok(text) = decode(bytes) else { return 0 };
    text.replace("\r\n", "\n").split(['\n', '\r']).count()
}

fn check(bytes: &[u8], libs: &MaterialLibraries) {
    match load(bytes, libs, &mut meshscope::progress::Progress::none()) {
        Ok(loaded) => {
            let m = &loaded.mesh;
            let t = m.triangles().len();
            assert!(t > 0, "Ok means at least one triangle");
            let n = m.positions().len() as u32;
            assert!(m.triangles().iter().flatten().all(|&v| v < n), "indices in range");
            assert!(m.positions().iter().all(|p| p.is_finite()), "finite positions");
            let mut used = vec![false; n as usize];
            m.triangles().iter().flatten().for_each(|&v| used[v as usize] = true);
            assert!(used.iter().all(|&u| u), "every position is used");
            assert_eq!(weld::weld(m.positions()).0.len(), n as usize, "no two positions are identical");
            assert_eq!(m.triangle_parts().len(), t);
            assert_eq!(m.triangle_materials().len(), t);
            assert!(m.triangle_parts().iter().all(|&p| (p as usize) < m.parts().len()));
            assert!(m.triangle_materials().iter().all(|&i| (i as usize) < m.materials().len()));
            let s = MeshStats::of(m);
            assert!(s.area.is_finite() && s.area >= 0.0, "area {}", s.area);
            assert!(s.bbox.min.iter().chain(&s.bbox.max).all(|c| c.is_finite()));
            match (s.volume, &s.volume_reason) {
                (Some(v), None) => {
                    assert!(v.is_finite(), "volume {v}");
                    assert!(s.closed && s.boundary_edges == 0 && s.inconsistent_edges == 0);
                }
                (None, Some(reason)) => assert!(!reason.is_empty()),
                other => panic!("volume and reason {other:?}"),
            }
            assert_eq!(s.closed, s.boundary_edges == 0 && s.topology.edges > 0);
            assert!(s.collapsed_triangles <= s.degenerate_triangles && s.degenerate_triangles <= t);
            assert_eq!(s.part_list.iter().map(|p| p.triangles).sum::<usize>(), t);
            assert_eq!(s.materials.iter().map(|p| p.triangles).sum::<usize>(), t);
            for w in &loaded.warnings {
                assert!(!w.is_empty() && !w.contains('\n'), "one-line warning {w:?}");
            }
        }
        Err(e) => {
            let msg = e.to_string();
            assert!(!msg.contains('\n') && !msg.contains("NaN"), "one clean line: {msg:?}");
            if let Some(line) = e.line() {
                let lines = line_count(bytes);
                assert!(line >= 1 && line <= lines, "line {line} of a {lines}-line file: {msg}");
                assert!(msg.starts_with(&format!("line {line}: ")), "{msg}");
            }
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 768, ..ProptestConfig::default() })]

    #[test]
    fn obj_lines_never_panic(text in obj_text(0)) {
        check(text.as_bytes(), &MaterialLibraries::default());
    }

    #[test]
    fn obj_token_soup_never_panics(text in obj_text(10)) {
        check(text.as_bytes(), &MaterialLibraries::default());
    }

    /// Wide ranges as closed tetrahedra: always a finite volume, never a NaN.
    #[test]
    fn wide_coordinate_tetrahedra_have_finite_volumes(
        base in prop::collection::vec((-3.4f64..3.4, -30i32..=37), 3),
        scale in (1.0f64..9.0, -30i32..=37),
    ) {
        let o: Vec<f64> = base.iter().map(|(m, e)| m * 10f64.powi(*e)).collect();
        let h = scale.0 * 10f64.powi(scale.1);
        let c = |x: f64| format!("{:e}", (x as f32).clamp(-3.0e38, 3.0e38));
        let mut text = String::new();
        for d in [[0.0, 0.0, 0.0], [h, 0.0, 0.0], [0.0, h, 0.0], [0.0, 0.0, h]] {
            text.push_str(&format!("v {} {} {}\n", c(o[0] + d[0]), c(o[1] + d[1]), c(o[2] + d[2])));
        }
        text.push_str("f 1 3 2\nf 1 2 4\nf 2 3 4\nf 1 4 3\n");
        check(text.as_bytes(), &MaterialLibraries::default());
    }

    #[test]
    fn raw_bytes_never_panic(bytes in prop::collection::vec(any::<u8>(), 0..600)) {
        check(&bytes, &MaterialLibraries::default());
    }

    #[test]
    fn broken_material_libraries_never_panic(mtl in mtl_text(), names in prop::collection::vec(token(), 0..3)) {
        let mut libs = MaterialLibraries::default();
        libs.insert("m.mtl", mtl.into_bytes());
        let obj = format!("mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl {}\nf 1 2 3\n", names.join(" "));
        check(obj.as_bytes(), &libs);
    }
}
