//! Native timing driver for collision: both reference scenes, bvtt and the 2012 classic method.
//!
//! ```sh
//! cargo run --release --example collide [-- MODELS_DIR] [--classic] [--reps N]
//! ```
//! MODELS_DIR defaults to `$MESHSCOPE_MODELS` or `../../shared/models`.

use glam::{DMat4, DVec3};
use meshscope::bvh::levels::{Fit, LevelTree, Split};
use meshscope::bvh::Bvh;
use meshscope::collide::{self, bvtt, classic};
use meshscope::{MaterialLibraries, Mesh, Progress};
use std::path::PathBuf;
use std::time::Instant;

fn load(dir: &std::path::Path, name: &str) -> Mesh {
    let bytes = std::fs::read(dir.join(name)).unwrap_or_else(|e| panic!("{name}: {e}"));
    meshscope::obj::load(&bytes, &MaterialLibraries::default(), &mut Progress::none()).expect(name).mesh
}

/// A timer on this thread's CPU time (Linux `/proc/thread-self/schedstat`), so figures stay
/// meaningful on a loaded machine; falls back to wall time elsewhere.
#[derive(Clone, Copy)]
struct Timer(Instant, Option<u64>);

fn cpu_ns() -> Option<u64> {
    let s = std::fs::read_to_string("/proc/thread-self/schedstat").ok()?;
    s.split_whitespace().next()?.parse().ok()
}

impl Timer {
    fn now() -> Timer {
        Timer(Instant::now(), cpu_ns())
    }
}

fn ms(t: Timer) -> f64 {
    match (t.1, cpu_ns()) {
        (Some(a), Some(b)) => (b - a) as f64 / 1e6,
        _ => t.0.elapsed().as_secs_f64() * 1e3,
    }
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// Exact tests the classic walk would run (B's leaf boxes mapped by the box of the scaled and
/// shifted box, which is exact for a pose without rotation).
fn estimate(a: &Mesh, la: &LevelTree, b: &Mesh, lb: &LevelTree, pose_b: DMat4) -> f64 {
    let map = |bx: meshscope::Aabb| {
        let p = [bx.min, bx.max].map(|v| pose_b.transform_point3(v.as_dvec3()).as_vec3());
        meshscope::Aabb::new(p[0].min(p[1]), p[0].max(p[1]))
    };
    let lbs: Vec<_> = lb
        .leaves()
        .filter(|&i| !lb.node_triangles(i).is_empty())
        .map(|i| (map(lb.node_box(i)), lb.node_triangles(i).len()))
        .collect();
    let mut work = 0.0;
    for i in la.leaves() {
        let tris = la.node_triangles(i);
        if tris.is_empty() {
            continue;
        }
        let boxes: Vec<_> = tris.iter().map(|&t| meshscope::Aabb::of_points(a.corners(t as usize))).collect();
        for (bb, n) in &lbs {
            if la.node_box(i).overlaps(bb) {
                work += boxes.iter().filter(|x| x.overlaps(bb)).count() as f64 * *n as f64;
            }
        }
    }
    let _ = b;
    work
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let with_classic = args.iter().any(|a| a == "--classic");
    let reps: usize = args
        .iter()
        .position(|a| a == "--reps")
        .and_then(|i| args.get(i + 1))
        .and_then(|s| s.parse().ok())
        .unwrap_or(50);
    let dir = args
        .iter()
        .find(|a| !a.starts_with("--") && a.parse::<usize>().is_err())
        .map(PathBuf::from)
        .or_else(|| std::env::var_os("MESHSCOPE_MODELS").map(PathBuf::from))
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../shared/models"));
    let scenes = [
        ("armadillo.obj", "car.obj", 0.02, DVec3::new(0.0, -0.3, 0.0), 1220usize),
        ("armadillo-100k.obj", "stanford-bunny.obj", 400.0, DVec3::new(0.0, 20.0, 0.0), 2548),
    ];
    for (fa, fb, scale, shift, want) in scenes {
        let a = load(&dir, fa);
        let b = load(&dir, fb);
        let pose_b = DMat4::from_translation(shift) * DMat4::from_scale(DVec3::splat(scale));
        let mut builds = vec![];
        let mut trees = None;
        for _ in 0..5 {
            let t = Timer::now();
            let ta = Bvh::build(&a);
            let tb = Bvh::build(&b);
            builds.push(ms(t));
            if std::env::var_os("BUILD_ONLY").is_some() {
                for _ in 0..20 {
                    std::hint::black_box((Bvh::build(&a), Bvh::build(&b)));
                }
            }
            trees = Some((ta, tb));
        }
        let (ta, tb) = trees.unwrap();
        // Resident bytes per triangle: the mesh's arrays (positions, triangles, part and
        // material ids), the SAH tree, a 12-level 2012 tree.
        for (name, m, t) in [(fa, &a, &ta), (fb, &b, &tb)] {
            let n = m.triangles().len() as f64;
            let mesh = (m.positions().len() * 12
                + m.triangles().len() * 12
                + m.triangle_parts().len() * 4
                + m.triangle_materials().len() * 4) as f64;
            let levels =
                LevelTree::build(m, 12, Split::Varying, Fit::Shrunk).expect("at most 12 levels").heap_bytes() as f64;
            println!(
                "  {name}: bytes per triangle: mesh {:.1} (positions {:.1}), SAH tree {:.1} (nodes {:.1}, ids 4, corners 36), 12-level tree {:.1}",
                mesh / n,
                m.positions().len() as f64 * 12.0 / n,
                t.heap_bytes() as f64 / n,
                t.node_count() as f64 * 32.0 / n,
                levels / n
            );
        }
        // The 2012 level trees (12 levels, shrunk boxes), both models, best of three.
        for split in [Split::Varying, Split::Fixed] {
            let mut best = f64::INFINITY;
            for _ in 0..3 {
                let t = Timer::now();
                let la = LevelTree::build(&a, 12, split, Fit::Shrunk).expect("at most 12 levels");
                let lb = LevelTree::build(&b, 12, split, Fit::Shrunk).expect("at most 12 levels");
                best = best.min(ms(t));
                std::hint::black_box((la, lb));
            }
            println!("  level trees (12 levels, {split:?}, shrunk), both: {best:.1} ms");
        }
        // Blocks of 10 queries timed together (CPU time is coarse per call); the best block.
        // The thread CPU clock advances in scheduler ticks, so the mean over all blocks is the
        // precise figure; the fastest block by wall time is printed beside it.
        let mut times = vec![];
        let mut walls = vec![];
        let mut result = None;
        for _ in 0..reps.div_ceil(10) {
            let t = Timer::now();
            for _ in 0..10 {
                result = Some(bvtt::collide(&a, &ta, DMat4::IDENTITY, &b, &tb, pose_b));
            }
            times.push(ms(t) / 10.0);
            walls.push(t.0.elapsed().as_secs_f64() * 1e3 / 10.0);
        }
        let mean_cpu = times.iter().sum::<f64>() / times.len() as f64;
        let best_wall = walls.iter().cloned().fold(f64::INFINITY, f64::min);
        let r = result.unwrap();
        println!(
            "{fa} ({} tris) x {fb} ({} tris): bvtt {} pairs (want {want}) | build {:.2} ms (both trees, {} + {} nodes) | query per call: median block {:.3} ms, best block {:.3}, mean CPU {mean_cpu:.3}, best wall {best_wall:.3} | {:?}",
            a.triangles().len(),
            b.triangles().len(),
            r.pairs.len(),
            median(builds),
            ta.node_count(),
            tb.node_count(),
            median(times.clone()),
            times.iter().cloned().fold(f64::INFINITY, f64::min),
            r.stats
        );
        // The same with the pose on A instead (B identity, A the inverse): same pairs expected
        // only up to rounding, so just report.
        let r2 = collide::collide(&b, &tb, pose_b, &a, &ta, DMat4::IDENTITY);
        println!("  swapped (B as first model): {} pairs", r2.pairs.len());
        if with_classic {
            for split in [Split::Fixed, Split::Varying] {
                for levels in 0..=12u32 {
                    let t = Timer::now();
                    let la = LevelTree::build(&a, levels, split, Fit::Shrunk).expect("at most 12 levels");
                    let lb = LevelTree::build(&b, levels, split, Fit::Shrunk).expect("at most 12 levels");
                    let build = ms(t);
                    let work = estimate(&a, &la, &b, &lb, pose_b);
                    if work > 4e8 {
                        println!("  classic {split:?} L{levels:2}: skipped (~{work:.1e} exact tests)");
                        continue;
                    }
                    let n = if levels < 4 { 1 } else { 3 };
                    let mut qt = vec![];
                    let mut c = None;
                    for _ in 0..n {
                        let t = Timer::now();
                        c = Some(
                            classic::collide_with_progress(
                                &a,
                                &la,
                                DMat4::IDENTITY,
                                &b,
                                &lb,
                                pose_b,
                                levels,
                                &mut Progress::none(),
                            )
                            .unwrap(),
                        );
                        qt.push(ms(t));
                    }
                    let c = c.unwrap();
                    println!(
                        "  classic {split:?} L{levels:2}: {} pairs{} | build {:8.1} ms | query {:9.2} ms | leaf box tests {}, exact {}",
                        c.pairs.len(),
                        if c.pairs == r.pairs { "" } else { " MISMATCH" },
                        build,
                        median(qt),
                        c.stats.box_tests,
                        c.stats.exact_tests
                    );
                }
            }
        }
    }
}
