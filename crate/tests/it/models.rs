//! Every real model in `../shared/models` against PROVENANCE.md, whose numbers come from an
//! independent script, and against welded topology counts pinned below. One `#[test]` per
//! model, so one failing file does not hide the others. Without the shared folder the tests
//! skip and say so, unless `CI` is set (`CI=true`, as `.ci/run` does): then a missing folder
//! fails, so CI cannot pass without the model tests.

use meshscope::stats::MeshStats;
use meshscope::Workspace;
use std::collections::HashMap;
use std::fs;
use std::path::{Path, PathBuf};

/// Under CI a missing folder is a failure; elsewhere a skip that says so.
fn require_models() -> Option<PathBuf> {
    meshscope::testing::models_dir()
}

struct Row {
    file: String,
    vertices: usize,
    triangles: usize,
    closed: bool,
    /// From "open (N boundary edges)".
    boundary_edges: Option<usize>,
    /// From "non-manifold (N edges with >2 faces)".
    non_manifold_edges: usize,
    /// The "Messy features" cell (face reference kinds, colours, dangling references).
    features: String,
    /// Only triangles, no duplicated or unreferenced positions: merging identical points and
    /// fan triangulation change nothing, so our topology must equal the unwelded, polygon-based
    /// numbers of PROVENANCE.md exactly.
    topology_comparable: bool,
}

/// The number right before `marker` in `text`, e.g. 818 in "open (818 boundary edges)".
fn number_before(text: &str, marker: &str) -> Option<usize> {
    let head = &text[..text.find(marker)?];
    let digits: String = head.chars().rev().take_while(char::is_ascii_digit).collect();
    digits.chars().rev().collect::<String>().parse().ok()
}

/// Rows of a markdown table whose first cell starts with a back-quoted file name ending in
/// `suffix` (possibly followed by a remark such as "(**derived**)"); the first cell is replaced
/// by the bare name.
fn table_rows<'a>(md: &'a str, suffix: &str) -> Vec<Vec<&'a str>> {
    md.lines()
        .filter(|l| l.starts_with("| `"))
        .map(|l| l.trim_matches('|').split(" | ").map(str::trim).collect::<Vec<_>>())
        .filter_map(|mut cells| {
            let name = cells[0].split('`').nth(1)?;
            cells[0] = name;
            name.ends_with(suffix).then_some(cells)
        })
        .collect()
}

/// "Reference numbers for the closed meshes": signed volume, bbox min, bbox max.
struct Reference {
    volume: f64,
    min: [f64; 3],
    max: [f64; 3],
}

fn provenance(dir: &Path) -> (Vec<Row>, HashMap<String, Reference>) {
    let md = fs::read_to_string(dir.join("PROVENANCE.md")).unwrap();
    let files: Vec<Row> = table_rows(&md, ".obj")
        .into_iter()
        .filter(|c| c.len() >= 14)
        .map(|c| Row {
            file: c[0].to_string(),
            vertices: c[7].parse().unwrap(),
            triangles: c[9].parse().unwrap(),
            closed: c[11].starts_with("closed"),
            boundary_edges: number_before(c[11], " boundary edges"),
            non_manifold_edges: number_before(c[11], " edges with >2 faces").unwrap_or(0),
            features: c[12].to_string(),
            topology_comparable: c[10] == "triangles"
                && !c[12].contains("duplicate vertex positions")
                && !c[12].contains("unreferenced vertices"),
        })
        .collect();
    let triple = |s: &str| -> [f64; 3] {
        let v: Vec<f64> =
            s.trim_matches(|c| c == '(' || c == ')').split(',').map(|x| x.trim().parse().unwrap()).collect();
        [v[0], v[1], v[2]]
    };
    let reference = table_rows(&md, ".obj")
        .into_iter()
        .filter(|c| c.len() == 4)
        .map(|c| (c[0].to_string(), Reference { volume: c[1].parse().unwrap(), min: triple(c[2]), max: triple(c[3]) }))
        .collect();
    (files, reference)
}

/// A second, deliberately naive reading of an OBJ: positions parsed as f32 (the core's storage
/// precision), faces fanned from their first corner, volume summed about the origin.
fn independent_volume(bytes: &[u8]) -> f64 {
    let text = String::from_utf8_lossy(bytes).replace("\\\r\n", " ").replace("\\\n", " ");
    let mut v: Vec<[f64; 3]> = Vec::new();
    let mut vol = 0.0;
    for line in text.lines() {
        let mut it = line.split_whitespace();
        match it.next() {
            Some("v") => {
                let c: Vec<f64> = it.take(3).map(|x| x.parse::<f32>().unwrap() as f64).collect();
                v.push([c[0], c[1], c[2]]);
            }
            Some("f") => {
                let idx: Vec<usize> = it
                    .map(|r| {
                        let i: i64 = r.split('/').next().unwrap().parse().unwrap();
                        if i < 0 {
                            (v.len() as i64 + i) as usize
                        } else {
                            i as usize - 1
                        }
                    })
                    .collect();
                for k in 1..idx.len() - 1 {
                    let (a, b, c) = (v[idx[0]], v[idx[k]], v[idx[k + 1]]);
                    vol += a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0])
                        + a[2] * (b[0] * c[1] - b[1] * c[0]);
                }
            }
            _ => {}
        }
    }
    vol / 6.0
}

/// Welded topology of every model, pinned. Derived independently of this crate by a small
/// Python script (no numpy): positions rounded to f32 with struct.pack('f'), welded by value
/// (-0.0 == 0.0), unreferenced positions dropped, `\` continuations joined (never after a
/// comment), faces fanned from their first corner; triangles with a repeated welded index
/// left out of the edge table ("collapsed"); collinearity decided exactly with fractions.Fraction
/// ("slivers", kept in the edge table); per undirected edge the uses in each direction:
/// boundary = 1 use, non-manifold = more than 2, inconsistent = 2 or more uses not split
/// equally between the two directions.
/// Columns: file, vertices, boundary, non-manifold, inconsistent, collapsed, slivers.
const PINNED: &[(&str, usize, usize, usize, usize, usize, usize)] = &[
    ("armadillo-100k.obj", 49990, 0, 0, 0, 0, 0),
    ("armadillo.obj", 12502, 0, 0, 0, 0, 0),
    ("car-infiniti-q50.obj", 1728, 818, 54, 46, 0, 0),
    ("car-relative-indices.obj", 4163, 0, 0, 0, 0, 0),
    ("car.obj", 4163, 0, 0, 0, 0, 0),
    ("catmark_torus_creases0.obj", 32, 0, 0, 0, 0, 0),
    ("concave_polygon.obj", 64, 63, 2, 1, 0, 0),
    ("cornell_box.obj", 28, 8, 0, 0, 0, 0),
    ("fandisk.obj", 6475, 0, 0, 0, 0, 0),
    ("groups.obj", 1156, 0, 0, 0, 0, 0),
    ("issue-319-002.obj", 19, 19, 0, 0, 1, 0),
    ("reference.obj", 845, 80, 0, 0, 0, 0),
    ("regr01.obj", 1271, 50, 35, 0, 0, 4),
    // All 16 "non-manifold" edges it used to show came from its 56 collapsed triangles.
    ("spider.obj", 722, 72, 0, 10, 56, 0),
    ("spot.obj", 2930, 0, 0, 0, 0, 0),
    ("stanford-bunny.obj", 34834, 223, 0, 0, 0, 0),
    ("suzanne.obj", 505, 42, 1, 0, 0, 0),
    ("teapot.obj", 3241, 160, 0, 0, 0, 0),
    // Watertight through its 11 collinear slivers (they join T-junctions around the tunnel;
    // dropping them opens 27 edges), with one edge used 4 times, balanced.
    ("wallhole.obj", 35, 0, 1, 0, 0, 11),
];

/// Volumes the same script computed (about the box centre) for surfaces that are closed after
/// welding but not by index, so PROVENANCE.md has no reference for them.
const PINNED_VOLUMES: &[(&str, f64)] = &[
    // A 10×10×10 box with a pyramid roof of height 5 (1166.67) and a 10×5×2 tunnel (100).
    ("wallhole.obj", 1066.6666666666667),
];

/// UV seam and normal crease vertices (welded positions whose corners carry more than one
/// distinct value), from a separate Python script: positions and values rounded to f32 and
/// compared by value, references resolved as written (negative ones counted back).
/// Columns: file, UV seam vertices, normal crease vertices.
const PINNED_SEAMS: &[(&str, usize, usize)] =
    &[("spot.obj", 277, 0), ("car.obj", 640, 435), ("spider.obj", 164, 156), ("suzanne.obj", 0, 2)];

struct Fixture {
    dir: PathBuf,
    rows: Vec<Row>,
    reference: HashMap<String, Reference>,
}

fn fixture() -> Option<Fixture> {
    let dir = require_models()?;
    let (rows, reference) = provenance(&dir);
    Some(Fixture { dir, rows, reference })
}

fn workspace(dir: &Path) -> Workspace {
    let mut ws = Workspace::new();
    for e in fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        if p.extension().is_some_and(|x| x == "mtl") {
            ws.add_material_library(&p.file_name().unwrap().to_string_lossy(), fs::read(&p).unwrap());
        }
    }
    ws
}

fn load(dir: &Path, file: &str) -> (MeshStats, Vec<String>, Vec<u8>) {
    let mut ws = workspace(dir);
    let bytes = fs::read(dir.join(file)).unwrap();
    let id = ws.load_obj(file, &bytes, &mut meshscope::Progress::none()).unwrap_or_else(|e| panic!("{file}: {e}"));
    let entry = ws.get(id).unwrap();
    (entry.stats().clone(), entry.warnings().to_vec(), bytes)
}

/// Every check for one model; all failures are collected, so one run lists them all.
fn check_model(file: &str) {
    let Some(fx) = fixture() else { return };
    let row = fx.rows.iter().find(|r| r.file == file).unwrap_or_else(|| panic!("{file} is not in PROVENANCE.md"));
    let (s, warnings, bytes) = load(&fx.dir, file);
    println!(
        "{file}: v={} t={} parts={} closed={} boundary={} nonmanifold={} inconsistent={} degenerate={} collapsed={} vol={:?} ({:?}) warnings={warnings:?}",
        s.vertices, s.triangles, s.parts, s.closed, s.boundary_edges, s.non_manifold_edges, s.inconsistent_edges,
        s.degenerate_triangles, s.collapsed_triangles, s.volume, s.volume_reason
    );
    let mut failures: Vec<String> = Vec::new();
    let mut check = |ok: bool, what: String| {
        if !ok {
            failures.push(what);
        }
    };
    check(s.triangles == row.triangles, format!("triangles {} vs PROVENANCE {}", s.triangles, row.triangles));
    check(s.vertices <= row.vertices, "merging never adds vertices".into());
    check(s.part_list.iter().map(|p| p.triangles).sum::<usize>() == s.triangles, "part triangle counts add up".into());
    check(
        s.materials.iter().map(|m| m.triangles).sum::<usize>() == s.triangles,
        "material triangle counts add up".into(),
    );
    check(s.area.is_finite() && s.area > 0.0, format!("area {}", s.area));
    check(s.volume.is_some() != s.volume_reason.is_some(), "a volume or a reason, never both or neither".into());
    if row.topology_comparable {
        check(s.vertices == row.vertices, format!("vertices {} vs PROVENANCE {}", s.vertices, row.vertices));
        check(s.closed == row.closed, format!("closed {} vs PROVENANCE {}", s.closed, row.closed));
        let b = row.boundary_edges.unwrap_or(0);
        check(s.boundary_edges == b, format!("boundary edges {} vs PROVENANCE {b}", s.boundary_edges));
        check(
            s.non_manifold_edges == row.non_manifold_edges,
            format!("non-manifold edges {} vs PROVENANCE {}", s.non_manifold_edges, row.non_manifold_edges),
        );
    }
    if row.closed {
        check(s.closed, "closed by index, so closed after merging too".into());
    }
    let pinned = PINNED.iter().find(|p| p.0 == file).unwrap_or_else(|| panic!("{file} has no PINNED row"));
    let ours = (
        s.vertices,
        s.boundary_edges,
        s.non_manifold_edges,
        s.inconsistent_edges,
        s.collapsed_triangles,
        s.degenerate_triangles - s.collapsed_triangles,
    );
    let want = (pinned.1, pinned.2, pinned.3, pinned.4, pinned.5, pinned.6);
    check(
        ours == want,
        format!("(vertices, boundary, non-manifold, inconsistent, collapsed, slivers) {ours:?} vs pinned {want:?}"),
    );
    check(s.closed == (pinned.2 == 0), format!("closed {} with {} boundary edges pinned", s.closed, pinned.2));
    check(
        s.volume.is_some() == (pinned.2 == 0 && pinned.4 == 0),
        format!(
            "volume {:?} ({:?}) with pinned boundary {} and inconsistent {}",
            s.volume, s.volume_reason, pinned.2, pinned.4
        ),
    );
    if let Some(Reference { volume, min, max }) = fx.reference.get(file) {
        for k in 0..3 {
            let tol = 1e-5 * (max[k] - min[k]).abs().max(1e-3);
            check((s.bbox.min[k] - min[k]).abs() <= tol.max(1e-5 * min[k].abs()), format!("bbox min[{k}]"));
            check((s.bbox.max[k] - max[k]).abs() <= tol.max(1e-5 * max[k].abs()), format!("bbox max[{k}]"));
        }
        match s.volume {
            Some(ours) => {
                let theirs = independent_volume(&bytes);
                check(((ours - theirs) / theirs).abs() < 1e-9, format!("volume {ours} vs independent {theirs}"));
                check(((ours - volume) / volume).abs() < 1e-5, format!("volume {ours} vs PROVENANCE {volume}"));
            }
            None => check(false, format!("closed but no volume: {:?}", s.volume_reason)),
        }
    }
    if let Some((_, volume)) = PINNED_VOLUMES.iter().find(|p| p.0 == file) {
        let ours = s.volume.unwrap_or(f64::NAN);
        check(((ours - volume) / volume).abs() < 1e-9, format!("volume {ours} vs pinned {volume}"));
    }
    // Attributes follow the face references PROVENANCE.md lists: `vt` slots give UVs, `vn`
    // slots normals unless every one dangles, `v x y z r g b` colours.
    let a = &s.attributes;
    println!("{file}: attributes {a:?}");
    let refs = row.features.split(";").find(|f| f.contains("face refs") || f.contains("face syntax")).unwrap_or("");
    check(a.uvs == refs.contains("/vt"), format!("UVs {} for {refs}", a.uvs));
    let vn = refs.contains("vn") && !row.features.contains("dangling vn");
    check(a.normals == vn, format!("normals {} for {refs}", a.normals));
    check(a.vertex_colors == row.features.contains("per-vertex colours"), format!("colours {}", a.vertex_colors));
    if let Some(&(_, seams, creases)) = PINNED_SEAMS.iter().find(|p| p.0 == file) {
        let ours = (a.uv_seam_vertices, a.normal_crease_vertices);
        check(
            ours == (seams, creases),
            format!("(UV seams, normal creases) {ours:?} vs pinned {:?}", (seams, creases)),
        );
    }
    if a.uvs && refs.contains("mixed") {
        check(
            warnings.iter().any(|w| w.starts_with("faces without texture coordinates (vt)")),
            format!("mixed faces are counted: {warnings:?}"),
        );
    }
    if file == "catmark_torus_creases0.obj" {
        check(
            warnings.iter().any(|w| w.contains("missing normals (vn): 128 (first at line")),
            format!("128 dangling vn refs are reported: {warnings:?}"),
        );
    }
    assert!(failures.is_empty(), "{file}:\n  {}", failures.join("\n  "));
}

macro_rules! model_tests {
    ($($name:ident => $file:literal,)*) => {
        $(#[test] fn $name() { check_model($file); })*
        const TESTED: &[&str] = &[$($file),*];
    };
}

model_tests! {
    armadillo_100k => "armadillo-100k.obj",
    armadillo => "armadillo.obj",
    car_infiniti_q50 => "car-infiniti-q50.obj",
    car_relative_indices => "car-relative-indices.obj",
    car => "car.obj",
    catmark_torus_creases0 => "catmark_torus_creases0.obj",
    concave_polygon => "concave_polygon.obj",
    cornell_box => "cornell_box.obj",
    fandisk => "fandisk.obj",
    groups => "groups.obj",
    issue_319_002 => "issue-319-002.obj",
    reference => "reference.obj",
    regr01 => "regr01.obj",
    spider => "spider.obj",
    spot => "spot.obj",
    stanford_bunny => "stanford-bunny.obj",
    suzanne => "suzanne.obj",
    teapot => "teapot.obj",
    wallhole => "wallhole.obj",
}

/// PROVENANCE.md, the folder, the per-model tests and the pinned table cover the same files.
#[test]
fn every_shared_model_has_a_test() {
    let Some(fx) = fixture() else { return };
    let mut on_disk: Vec<String> = fs::read_dir(&fx.dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "obj"))
        .map(|p| p.file_name().unwrap().to_string_lossy().into_owned())
        .collect();
    on_disk.sort();
    let mut listed: Vec<String> = fx.rows.iter().map(|r| r.file.clone()).collect();
    listed.sort();
    let mut tested: Vec<String> = TESTED.iter().map(|s| s.to_string()).collect();
    tested.sort();
    let mut pinned: Vec<String> = PINNED.iter().map(|p| p.0.to_string()).collect();
    pinned.sort();
    assert_eq!(listed, on_disk, "PROVENANCE.md lists every .obj");
    assert_eq!(tested, on_disk, "every .obj has a test");
    assert_eq!(pinned, on_disk, "every .obj has pinned counts");
    assert!(fx.reference.len() >= 8, "reference table parsed: {}", fx.reference.len());
    let closed = fx.rows.iter().filter(|r| r.closed).count();
    assert_eq!(closed, fx.reference.len(), "every closed file has reference numbers");
    assert!(fx.rows.iter().filter(|r| r.topology_comparable).count() >= 9);
}
