//! Native load profile: generates a closed torus OBJ of about N triangles (default 1M; pass
//! `4000000` for 4M) and times bytes → mesh and mesh → stats, with MB/s, the mesh's bytes per
//! triangle and the peak RSS. `cargo run --release --example load -- 4000000`.

use meshscope::obj::{load, MaterialLibraries};
use meshscope::{MeshStats, Progress};
use std::fmt::Write as _;
use std::time::Instant;

/// A closed torus, `nu × nv` quads each split into two triangles, as an exporter writes it.
fn torus(triangles: usize) -> String {
    let nv = ((triangles as f64 / 4.0).sqrt().round() as usize).max(3);
    let nu = (triangles / (2 * nv)).max(3);
    let mut s = String::with_capacity(nu * nv * 80);
    for i in 0..nu {
        let u = i as f64 / nu as f64 * std::f64::consts::TAU;
        for j in 0..nv {
            let v = j as f64 / nv as f64 * std::f64::consts::TAU;
            let (x, y, z) = ((2.0 + 0.6 * v.cos()) * u.cos(), (2.0 + 0.6 * v.cos()) * u.sin(), 0.6 * v.sin());
            let _ = writeln!(s, "v {x:.6} {y:.6} {z:.6}");
        }
    }
    let id = |i: usize, j: usize| (i % nu) * nv + (j % nv) + 1;
    for i in 0..nu {
        for j in 0..nv {
            let (a, b, c, d) = (id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1));
            let _ = writeln!(s, "f {a} {b} {c}\nf {a} {c} {d}");
        }
    }
    s
}

fn peak_rss_mb() -> f64 {
    let status = std::fs::read_to_string("/proc/self/status").unwrap_or_default();
    status
        .lines()
        .find(|l| l.starts_with("VmHWM:"))
        .and_then(|l| l.split_whitespace().nth(1)?.parse::<f64>().ok())
        .map_or(f64::NAN, |kb| kb / 1024.0)
}

fn main() {
    let n: usize = std::env::args().nth(1).and_then(|a| a.parse().ok()).unwrap_or(1_000_000);
    let text = torus(n);
    let mb = text.len() as f64 / 1e6;
    let rss_before = peak_rss_mb();
    let mut best = (f64::MAX, f64::MAX);
    let mut triangles = 0;
    let mut mesh_bytes = 0;
    for _ in 0..3 {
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
