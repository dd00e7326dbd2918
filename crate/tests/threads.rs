//! The `threads` build gives the same results, bit for bit, as one thread: every call site of
//! `par` on real models, run on one thread and on four (`cargo test --features threads --test
//! threads`; without the feature there is nothing to compare and the file is empty).
#![cfg(feature = "threads")]

use glam::DVec3;
use meshscope::bvh::Bvh;
use meshscope::collide;
use meshscope::par::with_threads;
use meshscope::progress::{Progress, ProgressStage};
use meshscope::schema::{BoundsOptions, CollideMethod};
use meshscope::testing::{load_model, models_dir};
use meshscope::volume::sampled;
use meshscope::workspace::Placement;
use meshscope::Workspace;

/// A tree as plain data: every node field, the triangle order, the leaf corners.
fn tree(b: &Bvh) -> (Vec<[u32; 8]>, Vec<u32>, Vec<[u32; 9]>) {
    let nodes = b
        .nodes()
        .iter()
        .map(|n| {
            [
                n.min.x.to_bits(),
                n.min.y.to_bits(),
                n.min.z.to_bits(),
                n.index,
                n.max.x.to_bits(),
                n.max.y.to_bits(),
                n.max.z.to_bits(),
                n.count,
            ]
        })
        .collect();
    let corners = b.leaf_corners().iter().map(|c| std::array::from_fn(|i| c[i / 3][i % 3].to_bits())).collect();
    (nodes, b.tri_ids().to_vec(), corners)
}

#[test]
fn trees_are_the_same_on_one_thread_and_on_four() {
    let Some(_) = models_dir() else { return };
    for file in ["armadillo.obj", "car.obj", "armadillo-100k.obj", "stanford-bunny.obj"] {
        let Some(mesh) = load_model(file) else { continue };
        let one = with_threads(1, || tree(&Bvh::build(&mesh)));
        let four = with_threads(4, || tree(&Bvh::build(&mesh)));
        assert!(one == four, "{file}: the tree differs");
        assert_eq!(one.1.len(), mesh.triangles().len());
    }
}

/// A scene's answers as plain numbers (floats by their bits).
#[derive(PartialEq, Debug)]
struct Answers {
    pairs: Vec<[u32; 2]>,
    counters: [u64; 3],
    built: u32,
    volume: Vec<u64>,
    levels: Vec<u64>,
}

/// Collide (both trees built at once, the pairs), the sampled volume and the bounds levels of a
/// scene.
fn scene(fa: &str, fb: &str, scale: f64, shift: DVec3) -> Answers {
    let dir = models_dir().unwrap();
    let mut ws = Workspace::new();
    let none = || Progress::none();
    let a = ws.load_obj(fa, &std::fs::read(dir.join(fa)).unwrap(), &mut none()).unwrap();
    let b = ws.load_obj(fb, &std::fs::read(dir.join(fb)).unwrap(), &mut none()).unwrap();
    ws.place(b, Placement::from_matrix(&collide::pose(scale, DVec3::ZERO, shift))).unwrap();
    let r = ws.collide(a, b, CollideMethod::Bvtt, &mut none()).unwrap();
    let stats = [r.stats.box_tests, r.stats.triangle_box_tests, r.stats.exact_tests];
    let mesh = ws.get(a).unwrap().mesh().clone();
    let bvh = Bvh::build(&mesh);
    let side = mesh.bbox().size().max_element();
    let v = sampled::sampled_volume(&mesh, &bvh, side / 64.0, &mut none()).unwrap();
    let volume = vec![v.points_inside, v.union_points_inside, v.odd_rows, v.line_queries, v.volume.to_bits()];
    let report = ws.bounds_report(a, &BoundsOptions { levels: 8, ..Default::default() }, &mut none()).unwrap();
    let levels = report
        .levels
        .iter()
        .flat_map(|l| {
            [
                l.box_volume.to_bits(),
                l.sphere_volume.to_bits(),
                l.boxes as u64,
                l.spheres as u64,
                l.duplication.to_bits(),
            ]
        })
        .collect();
    Answers { pairs: r.pairs, counters: stats, built: r.built, volume, levels }
}

#[test]
fn collide_volume_and_coverage_are_the_same_on_one_thread_and_on_four() {
    let Some(_) = models_dir() else { return };
    for (fa, fb, scale, shift, want) in [
        ("armadillo.obj", "car.obj", 0.02, DVec3::new(0.0, -0.3, 0.0), 1220),
        ("armadillo-100k.obj", "stanford-bunny.obj", 400.0, DVec3::new(0.0, 20.0, 0.0), 2548),
    ] {
        let one = with_threads(1, || scene(fa, fb, scale, shift));
        let four = with_threads(4, || scene(fa, fb, scale, shift));
        assert_eq!(one.pairs.len(), want, "{fa} x {fb}");
        assert_eq!(one.built, 2, "both trees built by the query");
        assert!(one == four, "{fa} x {fb}: a result differs between one thread and four");
    }
}

/// A load as plain data: the mesh (floats by their bits), its warnings, stats and edge table.
fn loaded(bytes: &[u8]) -> String {
    loaded_in_pieces(bytes, 1 << 20)
}

/// [`loaded`] with the parse's pieces of `piece` bytes on the pool (an error as its text).
fn loaded_in_pieces(bytes: &[u8], piece: usize) -> String {
    use meshscope::obj::MaterialLibraries;
    let o = match meshscope::obj::load_in_pieces(bytes, &MaterialLibraries::default(), &mut Progress::none(), piece) {
        Ok(o) => o,
        Err(e) => return format!("error {e} at {:?}", e.line()),
    };
    let m = &o.mesh;
    let positions: Vec<[u32; 3]> = m.positions().iter().map(|p| p.to_array().map(f32::to_bits)).collect();
    let stats = meshscope::stats::MeshStats::of(m);
    let edges = meshscope::topology::EdgeTable::of(m);
    let edges: Vec<_> = edges.iter().map(|(lo, e)| (lo, e.hi, e.forward, e.backward)).collect();
    // Debug prints every f64 in its shortest round-tripping form: equal text, equal bits.
    format!("{positions:?} {:?} {:?} {stats:?} {edges:?}", m.triangles(), o.warnings)
}

/// Every shared OBJ, in name order (`None` without the shared models).
fn shared_objs() -> Option<Vec<std::path::PathBuf>> {
    let dir = models_dir()?;
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "obj"))
        .collect();
    files.sort();
    assert!(files.len() >= 10, "the shared models");
    Some(files)
}

/// The load path's pieces on the pool (the ASCII check, the limit's counts, the stats' box and
/// degenerate count): the same mesh, warnings, stats and edge table on
/// one thread and on four, for every shared OBJ.
#[test]
fn loads_are_the_same_on_one_thread_and_on_four() {
    let Some(files) = shared_objs() else { return };
    for path in files {
        let bytes = std::fs::read(&path).unwrap();
        let one = with_threads(1, || (meshscope::limits::check_before_parse("m.obj", &bytes).is_ok(), loaded(&bytes)));
        for n in [2, 4] {
            let many =
                with_threads(n, || (meshscope::limits::check_before_parse("m.obj", &bytes).is_ok(), loaded(&bytes)));
            assert!(one == many, "{}: the load differs on {n} threads", path.display());
        }
        // Pieces of 64 KiB: every shared model is cut, most many times.
        let small = with_threads(2, || loaded_in_pieces(&bytes, 1 << 16));
        assert!(one.1 == small, "{}: the load in 64 KiB pieces differs", path.display());
    }
}

/// The parse in pieces on the pool joins to the one pass's result with borders in awkward
/// places: on a `\` continuation, inside CRLF files, between a `usemtl` or `g` and its faces,
/// with negative position / vt / vn indices reaching back across borders, colours starting
/// late, and errors (the one pass's error and line); at 1, 2 and 4 threads and piece sizes
/// from one byte up.
#[test]
fn parses_in_pieces_are_the_one_pass_on_generated_files() {
    use std::fmt::Write as _;
    let mut big = String::from("mtllib none.mtl\n");
    for i in 0..400 {
        let x = i as f32 * 0.25;
        let _ = write!(big, "v {x} {} 0\r\nv {x} \\\r\n 1 1\r\nvt {x} 0\nvn 0 0 1\n", x * x);
        if i % 7 == 3 {
            let _ = writeln!(big, "usemtl m{}", i % 3);
        }
        if i % 11 == 5 {
            let _ = writeln!(big, "g part{}", i % 4);
        }
        if i > 0 {
            let _ =
                write!(big, "f -1/-1/-1 -2/-2/-2 -3/-1 -4//-2\nf {} {} {}\nt crease\n", 2 * i, 2 * i + 1, 2 * i - 1);
        }
        if i == 200 {
            big.push_str("v 1 2 3 0.5 0.5 0.5\nf 1 2 -1\nf 1 2\n");
        }
    }
    let bad = format!("{big}f 1 2 {}\n", 10_000);
    let files = [big.clone(), bad, big.replace("\r\n", "\n")];
    for text in &files {
        let bytes = text.as_bytes();
        let one = with_threads(1, || loaded(bytes));
        for n in [1, 2, 4] {
            for piece in [1, 7, 100, 1000, 4096, 1 << 20] {
                let many = with_threads(n, || loaded_in_pieces(bytes, piece));
                assert!(one == many, "{n} threads, pieces of {piece}: the load differs");
            }
        }
    }
    assert!(with_threads(1, || loaded(files[1].as_bytes())).starts_with("error"), "the bad file is refused");
    assert!(!with_threads(1, || loaded(files[0].as_bytes())).starts_with("error"), "the generated file loads");
}

/// The weld on the pool numbers points as the one pass does when the same point is written
/// many times: a point first used in a late piece through its late copy while an early piece
/// defined it too (and uses it only afterwards), copies differing only in the sign of zero
/// (the first used copy's bits are kept), points repeated in every piece, unused copies,
/// quads through the join's bulk path and negative indices through its face-by-face one,
/// and colours (the remap picks each point's first used copy), at pieces of 1 byte to 1 MiB.
#[test]
fn points_repeated_across_pieces_weld_as_in_one_pass() {
    use std::fmt::Write as _;
    let mut text = String::new();
    // Early copies of points 0..40, none used before the end.
    for i in 0..40 {
        let _ = writeln!(text, "v {i} 0 {}", if i % 2 == 0 { "0" } else { "-0" });
    }
    let mut v = 40;
    for round in 0..120 {
        // Fresh copies of a few early points (the other sign of zero for some), used at once.
        for k in 0..3 {
            let i = (round * 7 + k * 13) % 40;
            let z = if (round + k) % 3 == 0 { "-0" } else { "0" };
            let _ = writeln!(text, "v {i} 0 {z}");
        }
        // A point repeated in every round, and a new one of this round.
        let _ = writeln!(text, "v 0.5 0.5 0.5\nv {round} 1 0");
        v += 5;
        let _ = writeln!(text, "f {} {} {}", v - 4, v - 3, v - 2);
        let _ = writeln!(text, "f -1 -2 -5 -4");
        let _ = writeln!(text, "f {} {} {} {v}", v - 4, v - 3, v - 1);
        if round % 10 == 9 {
            // The early copies, used late.
            let _ = writeln!(text, "f {} {} {}", round % 40 + 1, (round + 11) % 40 + 1, (round + 23) % 40 + 1);
        }
    }
    let colored = text.replace("v 0.5 0.5 0.5", "v 0.5 0.5 0.5 1 0 0");
    for file in [&text, &colored] {
        let bytes = file.as_bytes();
        let one = with_threads(1, || loaded(bytes));
        assert!(!one.starts_with("error"), "{one}");
        for n in [2, 4] {
            for piece in [1, 5, 64, 300, 4096, 1 << 20] {
                let many = with_threads(n, || loaded_in_pieces(bytes, piece));
                assert!(one == many, "{n} threads, pieces of {piece}: the load differs");
            }
        }
    }
}

/// A cancel while both trees build at once stops both: A's (this thread) at its next report,
/// B's (alongside, deaf to the page) at its next wave once A's side raised the halt. Cancelled
/// at A's first report, and after A's tree is done while B's (the larger) still builds: neither
/// tree is kept (B's finished and kept would make the next query build one), and the next
/// query answers as usual.
#[test]
fn a_cancel_stops_both_trees_building_at_once() {
    let Some(dir) = models_dir() else { return };
    let read = |f: &str| std::fs::read(dir.join(f)).unwrap();
    let none = || Progress::none();
    for (fa, fb, after_a) in
        [("armadillo-100k.obj", "stanford-bunny.obj", false), ("suzanne.obj", "armadillo-100k.obj", true)]
    {
        with_threads(2, || {
            let mut ws = Workspace::new();
            let a = ws.load_obj(fa, &read(fa), &mut none()).unwrap();
            let b = ws.load_obj(fb, &read(fb), &mut none()).unwrap();
            let mut a_done = false;
            let mut stop = |stage: ProgressStage, x: f64| {
                a_done |= stage == ProgressStage::BuildingTree && x >= 1.0;
                match after_a {
                    false => stage != ProgressStage::BuildingTree,
                    true => !(a_done && stage == ProgressStage::BuildingTrees),
                }
            };
            let r = ws.collide(a, b, CollideMethod::Bvtt, &mut Progress::new(&mut stop));
            assert_eq!(r.err(), Some(meshscope::Error::Cancelled), "{fa} x {fb}");
            let again = ws.collide(a, b, CollideMethod::Bvtt, &mut none()).unwrap();
            assert_eq!(again.built, 2, "{fa} x {fb}: a tree of the cancelled query was kept");
        });
    }
}

/// The fuzz corpus through the parse in pieces: never a panic, and the one pass's result or
/// error (with its line), at 1-byte to 64-byte pieces on two threads.
#[test]
fn the_fuzz_corpus_parses_in_pieces_as_in_one_pass() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("fuzz/corpus");
    let mut seen = 0;
    for target in ["obj_stats", "obj_simplify"] {
        let Ok(entries) = std::fs::read_dir(dir.join(target)) else { continue };
        for e in entries.filter_map(|e| e.ok()) {
            let bytes = std::fs::read(e.path()).unwrap();
            let one = with_threads(1, || loaded(&bytes));
            for piece in [1, 13, 64] {
                let many = with_threads(2, || loaded_in_pieces(&bytes, piece));
                assert!(one == many, "{}: pieces of {piece} differ", e.path().display());
            }
            seen += 1;
        }
    }
    assert!(seen >= 100, "the corpus is there: {seen} files");
}

/// The viewer's load (`Workspace::load_drawn`: stats with the edge table beside the per-triangle
/// sums, the draw arrays beside the stats) is the plain load and `DrawArrays::of` after it, bit
/// for bit, on one thread and on four, for every shared OBJ.
#[test]
fn the_viewers_load_is_the_plain_load_on_one_thread_and_on_four() {
    use meshscope::formats::split::DrawArrays;
    use meshscope::workspace::LoadOptions;
    let Some(files) = shared_objs() else { return };
    let bits = |v: &[f32]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    let drawn = |d: &DrawArrays| {
        (
            bits(&d.positions),
            bits(&d.normals),
            d.indices.clone(),
            d.vertex_map.clone(),
            d.uvs.as_deref().map(bits),
            d.colors.as_deref().map(bits),
            d.groups.clone(),
            d.bounds.to_array().map(f64::to_bits),
        )
    };
    for path in files {
        let bytes = std::fs::read(&path).unwrap();
        let plain = with_threads(1, || {
            let mut ws = Workspace::new();
            let id = ws.load("m.obj", &bytes, &LoadOptions::default(), &mut Progress::none()).unwrap();
            let e = ws.get(id).unwrap();
            (format!("{:?}", e.stats()), drawn(&DrawArrays::of(e.mesh())))
        });
        for n in [1, 4] {
            let viewer = with_threads(n, || {
                let mut ws = Workspace::new();
                let (id, d) =
                    ws.load_drawn("m.obj", bytes.clone(), &LoadOptions::default(), &mut Progress::none()).unwrap();
                (format!("{:?}", ws.get(id).unwrap().stats()), drawn(&d))
            });
            assert!(plain == viewer, "{}: the viewer's load differs on {n} threads", path.display());
        }
    }
}
