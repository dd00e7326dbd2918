//! Every format against files made by other tools (tests/data/formats, see its README) and
//! against the shared model each was converted from; round trips of our writers through our
//! readers with the counts that must survive.

use meshscope::formats::{self, Format, Loaded};
use meshscope::mesh::Mesh;
use meshscope::{MaterialLibraries, MeshStats, Progress};
use std::path::PathBuf;

fn data(file: &str) -> Vec<u8> {
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data/formats").join(file);
    std::fs::read(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

fn load_with(file: &str, companions: &[&str]) -> Loaded {
    let mut libs = MaterialLibraries::default();
    for c in companions {
        libs.insert(c, data(c));
    }
    formats::load(file, &data(file), &libs, &mut Progress::none()).unwrap_or_else(|e| panic!("{file}: {e}"))
}

fn load(file: &str) -> Loaded {
    load_with(file, &[])
}

/// "none", "per vertex" (no seams) or "seams": what kind of UVs a mesh has.
fn uv_class(m: &Mesh) -> &'static str {
    match m.uvs() {
        None => "none",
        Some(uv) if uv.seam_vertices(m.triangles(), m.positions().len()) == 0 => "per vertex",
        Some(_) => "seams",
    }
}

/// The counts a conversion must keep, from the shared source model (as the app loads it).
fn same_as_source(loaded: &Loaded, source: &str, copies: usize) {
    let Some(src) = meshscope::testing::load_model(source) else { return };
    let (m, s) = (&loaded.mesh, MeshStats::of(&loaded.mesh));
    let want = MeshStats::of(&src);
    assert_eq!(s.triangles, want.triangles * copies, "{source}: triangles");
    assert_eq!(s.vertices, want.vertices * copies, "{source}: welded vertices");
    assert_eq!(s.boundary_edges, want.boundary_edges * copies, "{source}: boundary edges");
    if copies == 1 {
        for k in 0..3 {
            let tol = 1e-5 * (want.bbox.max[k] - want.bbox.min[k]).max(1.0);
            assert!(
                (s.bbox.min[k] - want.bbox.min[k]).abs() <= tol,
                "{source}: bbox min {:?} vs {:?}",
                s.bbox.min,
                want.bbox.min
            );
            assert!(
                (s.bbox.max[k] - want.bbox.max[k]).abs() <= tol,
                "{source}: bbox max {:?} vs {:?}",
                s.bbox.max,
                want.bbox.max
            );
        }
    }
    assert!(m.triangles().len() == s.triangles);
}

/// A converted file that must load as `format` without warnings and match its source.
fn clean(file: &str, format: Format, source: &str) -> Loaded {
    let l = load(file);
    assert_eq!(l.format, format, "{file}");
    assert!(l.warnings.is_empty(), "{file}: {:?}", l.warnings);
    same_as_source(&l, source, 1);
    l
}

#[test]
fn meshlab_stl_binary_and_ascii() {
    clean("suzanne-meshlab.stl", Format::StlBinary, "suzanne.obj");
    clean("cornell_box-meshlab-ascii.stl", Format::StlAscii, "cornell_box.obj");
}

#[test]
fn meshlab_binary_ply_with_corner_uvs_and_normals() {
    let l = load("spider-meshlab.ply");
    assert_eq!(l.format, Format::Ply);
    same_as_source(&l, "spider.obj", 1);
    assert_eq!(uv_class(&l.mesh), "seams");
    assert!(l.mesh.file_normals().is_some());
    assert!(l.warnings.iter().all(|w| w.starts_with("ignored PLY data: face texnumber")), "{:?}", l.warnings);
    // MeshLab writes the OBJ's corner UVs as they were: the same seams.
    if let Some(src) = meshscope::testing::load_model("spider.obj") {
        let a = MeshStats::of(&l.mesh).attributes;
        assert_eq!(a.uv_seam_vertices, MeshStats::of(&src).attributes.uv_seam_vertices);
    }
}

#[test]
fn meshlab_ascii_ply_with_colours() {
    let l = load("reference-meshlab-ascii.ply");
    same_as_source(&l, "reference.obj", 1);
    let colors = l.mesh.vertex_colors().expect("colours kept");
    let src = meshscope::testing::load_model("reference.obj");
    if let Some(src) = src {
        // Bytes in the file: MeshLab truncates, so each channel within one step of the OBJ's value.
        let by_position: std::collections::HashMap<[u32; 3], [f32; 3]> = src
            .positions()
            .iter()
            .zip(src.vertex_colors().unwrap())
            .map(|(p, c)| (p.to_array().map(f32::to_bits), *c))
            .collect();
        for (p, c) in l.mesh.positions().iter().zip(colors) {
            let want = by_position[&p.to_array().map(f32::to_bits)];
            assert!(c.iter().zip(want).all(|(a, b)| (a - b).abs() <= 1.0 / 255.0 + 1e-6), "{c:?} vs {want:?}");
        }
    }
}

#[test]
fn plyfile_big_endian_ply() {
    let l = clean("suzanne-plyfile-be.ply", Format::Ply, "suzanne.obj");
    assert!(l.mesh.file_normals().is_some());
}

#[test]
fn trimesh_glb_with_texture_and_node_transforms() {
    let l = load("spot-trimesh.glb");
    assert_eq!(l.format, Format::Glb);
    assert!(l.warnings.is_empty(), "{:?}", l.warnings);
    same_as_source(&l, "spot.obj", 2);
    assert_eq!(l.mesh.parts().len(), 2, "two nodes");
    assert_ne!(uv_class(&l.mesh), "none");
    let map = l.mesh.materials()[0].maps.diffuse.clone().expect("base colour texture named");
    assert_eq!(l.images.len(), 1);
    assert_eq!(l.images[0].name, map);
    assert!(l.images[0].bytes.starts_with(b"\x89PNG"));
    // The second node: rotated 90° about y and moved +3 in x, so its x range is the first
    // one's z range, moved.
    let (s, _) = (MeshStats::of(&l.mesh), ());
    if let Some(src) = meshscope::testing::load_model("spot.obj") {
        let b = MeshStats::of(&src).bbox;
        assert!((s.bbox.max[0] - (3.0 + b.max[2])).abs() < 1e-5, "{:?} vs {:?}", s.bbox, b);
        let v = s.volume.unwrap();
        let want = 2.0 * MeshStats::of(&src).volume.unwrap();
        assert!((v / want - 1.0).abs() < 1e-6, "{v} vs {want}");
    }
}

#[test]
fn trimesh_gltf_with_separate_buffers() {
    let bins: Vec<String> = (0..3).map(|i| format!("groups-trimesh-gltf_buffer_{i}.bin")).collect();
    let names: Vec<&str> = bins.iter().map(String::as_str).collect();
    let l = load_with("groups-trimesh.gltf", &names);
    assert_eq!(l.format, Format::Gltf);
    assert!(l.warnings.is_empty(), "{:?}", l.warnings);
    same_as_source(&l, "groups.obj", 1);
    assert!(l.mesh.file_normals().is_some());
    let e = formats::load(
        "groups-trimesh.gltf",
        &data("groups-trimesh.gltf"),
        &MaterialLibraries::default(),
        &mut Progress::none(),
    )
    .unwrap_err();
    assert!(e.to_string().contains("was not given: open it together with the .gltf"), "{e}");
}

#[test]
fn trimesh_3mf() {
    let l = clean("car-trimesh.3mf", Format::ThreeMf, "car.obj");
    let v = MeshStats::of(&l.mesh).volume.unwrap();
    assert!((v / 25200.9 - 1.0).abs() < 1e-5, "{v}");
}

/// Our writers through our readers: every count that the format can carry survives.
#[test]
fn round_trips_of_every_writer() {
    for source in ["spot.obj", "car.obj", "reference.obj"] {
        let Some(m) = meshscope::testing::load_model(source) else { return };
        let s = MeshStats::of(&m);
        let obj = formats::obj_out::write(&m, source, None, Some("out.mtl"));
        let mut libs = MaterialLibraries::default();
        if let Some(mtl) = &obj.mtl {
            libs.insert("out.mtl", mtl.clone().into_bytes());
        }
        let outputs: Vec<(&str, Vec<u8>, bool, bool)> = vec![
            // (name, bytes, keeps UVs, keeps per-corner normals)
            ("a.obj", obj.obj.into_bytes(), true, true),
            ("a.stl", formats::stl::write(&m, source, None), false, false),
            ("a.ply", formats::ply::write(&m, source, None), true, false),
            ("a.glb", formats::gltf::write_glb(&m, source, None, &[]), true, true),
        ];
        for (name, bytes, uvs, normals) in outputs {
            let back = formats::load(name, &bytes, &libs, &mut Progress::none())
                .unwrap_or_else(|e| panic!("{source} → {name}: {e}"));
            let b = MeshStats::of(&back.mesh);
            assert_eq!((b.triangles, b.vertices), (s.triangles, s.vertices), "{source} → {name}");
            assert_eq!(b.volume.is_some(), s.volume.is_some(), "{source} → {name}");
            assert_eq!(back.mesh.triangles(), m.triangles(), "{source} → {name}: triangle ids and corners");
            let want = if uvs { uv_class(&m) } else { "none" };
            assert_eq!(uv_class(&back.mesh), want, "{source} → {name}: UVs");
            if uvs && m.uvs().is_some() {
                // glTF's v runs the other way: 1 - (1 - v) in f32 is v within an ulp of 1, not
                // always bit for bit; the other writers keep the bits.
                let tol = if name.ends_with(".glb") { f32::EPSILON } else { 0.0 };
                for t in 0..m.triangles().len() {
                    let (got, want) = (back.mesh.uvs().unwrap().triangle(t), m.uvs().unwrap().triangle(t));
                    let close =
                        got.iter().zip(&want).all(|(g, w)| (g[0] - w[0]).abs() <= tol && (g[1] - w[1]).abs() <= tol);
                    assert!(close, "{source} → {name}: UVs of {t}: {got:?} vs {want:?}");
                }
            }
            if normals {
                assert_eq!(
                    back.mesh.file_normals().is_some(),
                    m.file_normals().is_some(),
                    "{source} → {name}: normals"
                );
            }
            assert_eq!(
                back.mesh.vertex_colors().is_some(),
                m.vertex_colors().is_some() && name != "a.stl",
                "{source} → {name}: colours"
            );
        }
    }
}
