//! Bad files never panic: every reader, fed truncations and bit flips of real files and of our
//! writers' output, ends in `Ok` with a mesh whose stats are finite, or in an `Err` located
//! inside the file (a line of it, or a byte offset within it).

use meshscope::formats::{self, gltf, obj_out, ply, stl};
use meshscope::mesh::{CornerAttribute, Material, TextureMaps};
use meshscope::{MaterialLibraries, MeshStats, Progress};
use proptest::prelude::*;
use std::path::PathBuf;

fn data(file: &str) -> Vec<u8> {
    std::fs::read(PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data/formats").join(file)).unwrap()
}

/// A cube with everything a writer can write: UVs with a seam, normals, colours, a material
/// with a texture.
fn rich_cube() -> meshscope::Mesh {
    let m = meshscope::testing::cube(1.0, glam::Vec3::new(0.25, -1.0, 3.0));
    let uv =
        CornerAttribute::new(vec![[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]], (0..12).map(|t| [0, 1 + t % 2, 2]).collect());
    let n = CornerAttribute::new(vec![[0.0, 0.0, 1.0], [1.0, 0.0, 0.0]], (0..12).map(|t| [t % 2; 3]).collect());
    let mat = Material {
        name: Some("skin".into()),
        color: Some([1.0, 0.5, 0.25]),
        maps: TextureMaps { diffuse: Some("skin.png".into()), ..TextureMaps::default() },
    };
    m.with_uvs(uv)
        .unwrap()
        .with_normals(n)
        .unwrap()
        .with_colors(vec![[0.5, 0.25, 1.0]; 8])
        .unwrap()
        .with_materials(vec![0; 12], vec![mat])
        .unwrap()
}

fn ascii_stl() -> Vec<u8> {
    let m = rich_cube();
    let mut s = String::from("solid cube\n");
    for t in 0..12 {
        s.push_str(" facet normal 0 0 0\n  outer loop\n");
        for p in m.corners(t) {
            s.push_str(&format!("   vertex {} {} {}\n", p.x, p.y, p.z));
        }
        s.push_str("  endloop\n endfacet\n");
    }
    s.push_str("endsolid cube\n");
    s.into_bytes()
}

fn ascii_ply() -> Vec<u8> {
    let b = ply::write(&rich_cube(), "c", None);
    // The same content in ASCII: header rewritten, values printed.
    let m = meshscope::formats::load("c.ply", &b, &MaterialLibraries::default(), &mut Progress::none()).unwrap().mesh;
    let mut s = format!("ply\nformat ascii 1.0\nelement vertex {}\nproperty float x\nproperty float y\nproperty float z\nproperty uchar red\nproperty uchar green\nproperty uchar blue\nelement face {}\nproperty list uchar int vertex_indices\nend_header\n", m.positions().len(), m.triangles().len());
    for p in m.positions() {
        s.push_str(&format!("{} {} {} 10 20 30\n", p.x, p.y, p.z));
    }
    for t in m.triangles() {
        s.push_str(&format!("3 {} {} {}\n", t[0], t[1], t[2]));
    }
    s.into_bytes()
}

/// (name the loader sees, bytes) seeds.
fn seeds() -> Vec<(&'static str, Vec<u8>)> {
    let m = rich_cube();
    let png = formats::Image {
        name: "skin.png".into(),
        mime: Some("image/png".into()),
        bytes: b"\x89PNG\r\n\x1a\n not really".to_vec(),
    };
    vec![
        ("cube.stl", stl::write(&m, "c", None)),
        ("cube.stl", ascii_stl()),
        ("cube.ply", ply::write(&m, "c", None)),
        ("cube.ply", ascii_ply()),
        ("cube.glb", gltf::write_glb(&m, "c", None, &[png])),
        ("cube.obj", obj_out::write(&m, "c", None, None).obj.into_bytes()),
        ("cornell.stl", data("cornell_box-meshlab-ascii.stl")),
        ("groups.gltf", data("groups-trimesh.gltf")),
        ("reference.ply", data("reference-meshlab-ascii.ply")),
        ("car.3mf", data("car-trimesh.3mf")),
        ("tiny.3mf", meshscope::formats::zip::write(&[("3D/3dmodel.model", br#"<model><resources><object id="1"><mesh><vertices><vertex x="0" y="0" z="0"/><vertex x="1" y="0" z="0"/><vertex x="0" y="1" z="0"/></vertices><triangles><triangle v1="0" v2="1" v3="2"/></triangles></mesh></object></resources><build><item objectid="1" transform="1 0 0 0 1 0 0 0 1 0 0 0"/></build></model>"#)], true)),
    ]
}

fn libraries() -> MaterialLibraries {
    let mut libs = MaterialLibraries::default();
    for i in 0..3 {
        let name = format!("groups-trimesh-gltf_buffer_{i}.bin");
        libs.insert(&name, data(&name));
    }
    libs
}

fn lines(bytes: &[u8]) -> usize {
    let t = String::from_utf8_lossy(bytes);
    t.replace("\r\n", "\n").split(['\n', '\r']).count()
}

fn check(name: &str, bytes: &[u8], libs: &MaterialLibraries) {
    match formats::load(name, bytes, libs, &mut Progress::none()) {
        Ok(l) => {
            let s = MeshStats::of(&l.mesh);
            assert!(s.area.is_finite() && s.bbox.min.iter().chain(&s.bbox.max).all(|c| c.is_finite()), "{name}: {s:?}");
            assert_eq!(s.triangles, l.mesh.triangles().len());
        }
        Err(e) => {
            if let Some(line) = e.line() {
                assert!(line >= 1 && line <= lines(bytes) + 1, "{name}: line {line} of {}: {e}", lines(bytes));
            }
            if let Some(offset) = e.offset() {
                assert!(offset <= bytes.len(), "{name}: offset {offset} of {}: {e}", bytes.len());
            }
            assert!(!e.to_string().is_empty());
        }
    }
}

#[test]
fn every_seed_loads() {
    let libs = libraries();
    for (name, bytes) in seeds() {
        formats::load(name, &bytes, &libs, &mut Progress::none()).unwrap_or_else(|e| panic!("{name}: {e}"));
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 1000, ..ProptestConfig::default() })]

    #[test]
    fn truncations_are_errors_or_meshes(seed in 0usize..11, cut in 0.0f64..1.0) {
        let (name, bytes) = seeds().swap_remove(seed);
        let n = (bytes.len() as f64 * cut) as usize;
        check(name, &bytes[..n], &libraries());
    }

    #[test]
    fn bit_flips_are_errors_or_meshes(seed in 0usize..11, flips in prop::collection::vec((0.0f64..1.0, 0u8..8), 1..12), cut in prop::option::of(0.5f64..1.0)) {
        let (name, mut bytes) = seeds().swap_remove(seed);
        for (at, bit) in flips {
            let i = ((bytes.len() as f64 * at) as usize).min(bytes.len() - 1);
            bytes[i] ^= 1 << bit;
        }
        if let Some(cut) = cut {
            bytes.truncate((bytes.len() as f64 * cut) as usize);
        }
        check(name, &bytes, &libraries());
    }

    /// Flips inside the JSON and the binary chunk headers of a GLB, where the crate parses.
    #[test]
    fn glb_header_and_json_damage(at in 0usize..400, byte in any::<u8>()) {
        let (_, mut bytes) = seeds().swap_remove(4);
        let i = at.min(bytes.len() - 1);
        bytes[i] = byte;
        check("cube.glb", &bytes, &MaterialLibraries::default());
    }
}
