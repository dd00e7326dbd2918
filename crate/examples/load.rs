//! Native load profile: generates a closed torus OBJ of about N triangles (default 1M; pass
//! `4000000` for 4M) and times bytes → mesh and mesh → stats, with MB/s, the mesh's bytes per
//! triangle and the peak RSS. `cargo run --release --example load -- 4000000`; a second
//! argument sets the runs (default 3: `-- 1000000 1` under `valgrind --tool=callgrind`).
//! `-- digest FILE…`: per file, a hash of everything the load and the stats give (floats by
//! their bits), to compare two builds' results.

use meshscope::obj::{load, torus_text as torus, MaterialLibraries};
use meshscope::{MeshStats, Progress};
use std::time::Instant;

fn peak_rss_mb() -> f64 {
    let status = std::fs::read_to_string("/proc/self/status").unwrap_or_default();
    status
        .lines()
        .find(|l| l.starts_with("VmHWM:"))
        .and_then(|l| l.split_whitespace().nth(1)?.parse::<f64>().ok())
        .map_or(f64::NAN, |kb| kb / 1024.0)
}

/// A hash of the loaded mesh, its warnings and stats (`Debug` prints every float so that it
/// reads back to the same bits).
fn digest(path: &str) -> String {
    use std::hash::{Hash, Hasher};
    // `torus:N`: the generated torus of about N triangles.
    let bytes = match path.strip_prefix("torus:") {
        Some(n) => torus(n.parse().unwrap()).into_bytes(),
        None => std::fs::read(path).unwrap(),
    };
    let loaded = match load(&bytes, &MaterialLibraries::default(), &mut Progress::none()) {
        Ok(l) => l,
        Err(e) => return format!("error {e}"),
    };
    let stats = MeshStats::of(&loaded.mesh);
    let mut h = std::collections::hash_map::DefaultHasher::new();
    format!("{loaded:?} {stats:?}").hash(&mut h);
    format!("{:016x} ({} triangles, volume {:?})", h.finish(), stats.triangles, stats.volume)
}

fn main() {
    if std::env::args().nth(1).as_deref() == Some("digest") {
        for path in std::env::args().skip(2) {
            println!("{path}: {}", digest(&path));
        }
        return;
    }
    let n: usize = std::env::args().nth(1).and_then(|a| a.parse().ok()).unwrap_or(1_000_000);
    let runs: usize = std::env::args().nth(2).and_then(|a| a.parse().ok()).unwrap_or(3);
    let text = torus(n);
    let mb = text.len() as f64 / 1e6;
    let rss_before = peak_rss_mb();
    let mut best = (f64::MAX, f64::MAX);
    let mut triangles = 0;
    let mut mesh_bytes = 0;
    for _ in 0..runs {
        let t0 = Instant::now();
        let loaded = load(text.as_bytes(), &MaterialLibraries::default(), &mut Progress::none()).unwrap();
        let t1 = Instant::now();
        let stats = MeshStats::of(&loaded.mesh);
        let t2 = Instant::now();
        assert!(stats.closed && stats.volume.is_some(), "{:?}", stats.volume_reason);
        triangles = stats.triangles;
        let m = &loaded.mesh;
        mesh_bytes = m.positions().len() * 12
            + m.triangles().len() * 12
            + m.triangle_parts().len() * 4
            + m.triangle_materials().len() * 4;
        best.0 = best.0.min((t1 - t0).as_secs_f64());
        best.1 = best.1.min((t2 - t1).as_secs_f64());
    }
    println!(
        "{triangles} triangles, {mb:.1} MB of OBJ: load {:.0} ms ({:.0} MB/s), stats {:.0} ms, total {:.0} ms ({:.0} MB/s); mesh {:.1} B/triangle; peak RSS {:.0} MB (text alone {:.0} MB)",
        best.0 * 1e3,
        mb / best.0,
        best.1 * 1e3,
        (best.0 + best.1) * 1e3,
        mb / (best.0 + best.1),
        mesh_bytes as f64 / triangles as f64,
        peak_rss_mb(),
        rss_before,
    );
}
