//! Bad input never panics: OBJ-shaped token soup, raw bytes and broken material libraries all
//! end in `Ok` with a valid mesh or in an `Err` with a message.

use meshscope::obj::{load, MaterialLibraries};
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
    let coord = (-4.0f32..4.0).prop_map(|f| f.to_string());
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

fn check(bytes: &[u8], libs: &MaterialLibraries) {
    match load(bytes, libs, &mut meshscope::progress::Progress::none()) {
        Ok(loaded) => {
            let m = &loaded.mesh;
            assert!(!m.triangles().is_empty(), "Ok means at least one triangle");
            let n = m.positions().len() as u32;
            assert!(m.triangles().iter().flatten().all(|&v| v < n));
            assert!(m.positions().iter().all(|p| p.is_finite()));
            let s = MeshStats::of(m);
            assert!(s.area.is_finite());
            if let Ok(v) = s.volume {
                assert!(v.is_finite());
            }
        }
        Err(e) => assert!(!e.to_string().is_empty()),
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
