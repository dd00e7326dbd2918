//! Every real model in `../shared/models` against PROVENANCE.md, whose numbers come from an
//! independent script. Skips (and says so) when the shared folder is absent, so the crate still
//! builds and tests on its own.

use meshscope::Workspace;
use std::collections::HashMap;
use std::fs;
use std::path::PathBuf;

fn models_dir() -> Option<PathBuf> {
    let dir = match std::env::var_os("MESHSCOPE_MODELS") {
        Some(d) => PathBuf::from(d),
        None => PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../shared/models"),
    };
    dir.join("PROVENANCE.md").is_file().then_some(dir)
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

fn provenance(dir: &std::path::Path) -> (Vec<Row>, HashMap<String, Reference>) {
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

#[test]
fn every_shared_model_matches_provenance() {
    let Some(dir) = models_dir() else {
        eprintln!("skipped: ../shared/models not found (set MESHSCOPE_MODELS)");
        return;
    };
    let (rows, reference) = provenance(&dir);
    let obj_files = fs::read_dir(&dir)
        .unwrap()
        .filter(|e| e.as_ref().unwrap().path().extension().is_some_and(|x| x == "obj"))
        .count();
    assert_eq!(rows.len(), obj_files, "PROVENANCE.md lists every .obj");
    assert!(reference.len() >= 8, "reference table parsed: {}", reference.len());

    let (mut compared, mut closed) = (0, 0);
    let mut ws = Workspace::new();
    for e in fs::read_dir(&dir).unwrap() {
        let p = e.unwrap().path();
        if p.extension().is_some_and(|x| x == "mtl") {
            ws.add_material_library(&p.file_name().unwrap().to_string_lossy(), fs::read(&p).unwrap());
        }
    }
    for row in &rows {
        let bytes = fs::read(dir.join(&row.file)).unwrap();
        let id = ws.load_obj(&row.file, &bytes, &mut meshscope::Progress::none()).unwrap_or_else(|e| panic!("{}: {e}", row.file));
        let entry = ws.get(id).unwrap();
        let s = &entry.stats;
        println!(
            "{:28} v={:6} (prov {:6}) t={:6} parts={:3} closed={:5} (prov {:5}) boundary={:5} nonmanifold={:3} inconsistent={:3} degenerate={:3} vol={:?} warnings={:?}",
            row.file, s.vertices, row.vertices, s.triangles, s.parts, s.closed(), row.closed, s.topology.boundary_edges,
            s.topology.non_manifold_edges, s.topology.inconsistent_edges, s.degenerate_triangles, s.volume, entry.warnings
        );
        assert_eq!(s.triangles, row.triangles, "{}: triangles", row.file);
        assert!(s.vertices <= row.vertices, "{}: merging never adds vertices", row.file);
        if row.topology_comparable {
            assert_eq!(s.vertices, row.vertices, "{}: vertices", row.file);
            assert_eq!(s.closed(), row.closed, "{}: closed", row.file);
            assert_eq!(s.topology.boundary_edges, row.boundary_edges.unwrap_or(0), "{}: boundary edges", row.file);
            assert_eq!(s.topology.non_manifold_edges, row.non_manifold_edges, "{}: non-manifold edges", row.file);
            compared += 1;
        }
        if row.closed {
            closed += 1;
            assert!(s.closed(), "{}: closed by index, so closed after merging too", row.file);
        }
        if let Some(Reference { volume, min, max }) = reference.get(&row.file) {
            for k in 0..3 {
                let tol = 1e-5 * (max[k] - min[k]).abs().max(1e-3);
                assert!(
                    (s.bbox.min[k] as f64 - min[k]).abs() <= tol.max(1e-5 * min[k].abs()),
                    "{}: bbox min",
                    row.file
                );
                assert!(
                    (s.bbox.max[k] as f64 - max[k]).abs() <= tol.max(1e-5 * max[k].abs()),
                    "{}: bbox max",
                    row.file
                );
            }
            let ours = s.volume.clone().unwrap_or_else(|why| panic!("{}: closed but no volume: {why}", row.file));
            let theirs = independent_volume(&bytes);
            assert!(((ours - theirs) / theirs).abs() < 1e-9, "{}: {ours} vs independent {theirs}", row.file);
            assert!(((ours - volume) / volume).abs() < 1e-5, "{}: {ours} vs PROVENANCE {volume}", row.file);
        }
    }
    assert!(compared >= 9, "topology compared on {compared} files");
    assert_eq!(closed, reference.len(), "every closed file has reference numbers");
}
