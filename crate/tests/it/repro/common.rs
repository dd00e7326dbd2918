use meshscope::stats::MeshStats;
use meshscope::{Progress, Workspace};

/// Stats and warnings of `obj` loaded as the CLI loads it, with `libraries` supplied.
pub fn stats_with(obj: &[u8], libraries: &[(&str, &[u8])]) -> (MeshStats, Vec<String>) {
    let mut ws = Workspace::new();
    for (name, bytes) in libraries {
        ws.add_material_library(name, bytes.to_vec());
    }
    let id = ws.load_obj("repro.obj", obj, &mut Progress::none()).unwrap_or_else(|e| panic!("{e}"));
    let e = ws.get(id).unwrap();
    (e.stats().clone(), e.warnings().to_vec())
}

pub fn stats(obj: &str) -> MeshStats {
    stats_with(obj.as_bytes(), &[]).0
}

pub const TETRA: &str = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 2 3 4\nf 1 4 3\n";
