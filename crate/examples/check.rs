//! Native timing driver for the self-intersection check on the shared models: the tree build,
//! the first query and the warm query (the best of `--reps` runs, tree cached), with the
//! work counters.
//!
//! ```sh
//! cargo run --release --example check [-- MODELS_DIR] [--reps N] [--brute] [--only NAME_PREFIX]
//! ```
//! MODELS_DIR defaults to `$MESHSCOPE_MODELS` or `../../shared/models`. `--brute` also runs
//! the O(n²) reference on the models under 30k triangles and checks the pair sets agree.

use meshscope::bvh::Bvh;
use meshscope::collide::self_intersect::{brute_force_self, self_intersections, self_intersections_prepared, SelfPrep};
use meshscope::{MaterialLibraries, Mesh, Progress};
use std::path::PathBuf;
use std::time::Instant;

const MODELS: [&str; 6] =
    ["armadillo.obj", "armadillo-100k.obj", "stanford-bunny.obj", "fandisk.obj", "spot.obj", "car-infiniti-q50.obj"];

/// With `--all`: every shared model (the timing table is for the six above).
const ALL: [&str; 19] = [
    "armadillo-100k.obj",
    "armadillo.obj",
    "car-infiniti-q50.obj",
    "car-relative-indices.obj",
    "car.obj",
    "catmark_torus_creases0.obj",
    "concave_polygon.obj",
    "cornell_box.obj",
    "fandisk.obj",
    "groups.obj",
    "issue-319-002.obj",
    "reference.obj",
    "regr01.obj",
    "spider.obj",
    "spot.obj",
    "stanford-bunny.obj",
    "suzanne.obj",
    "teapot.obj",
    "wallhole.obj",
];

fn load(dir: &std::path::Path, name: &str) -> Mesh {
    let bytes = std::fs::read(dir.join(name)).unwrap_or_else(|e| panic!("{name}: {e}"));
    meshscope::obj::load(&bytes, &MaterialLibraries::default(), &mut Progress::none()).expect(name).mesh
}

#[repr(C)]
struct Timespec {
    sec: i64,
    nsec: i64,
}

extern "C" {
    fn clock_gettime(clock: i32, ts: *mut Timespec) -> i32;
}

/// This thread's CPU time in ms (`CLOCK_THREAD_CPUTIME_ID`, nanosecond resolution), so figures
/// stay meaningful on a loaded machine; wall time since the first call where that clock is
/// missing.
fn clock_ms() -> f64 {
    static START: std::sync::OnceLock<Instant> = std::sync::OnceLock::new();
    let mut ts = Timespec { sec: 0, nsec: 0 };
    // SAFETY: a valid out-pointer; clock 3 is CLOCK_THREAD_CPUTIME_ID on Linux.
    if cfg!(target_os = "linux") && unsafe { clock_gettime(3, &mut ts) } == 0 {
        return ts.sec as f64 * 1e3 + ts.nsec as f64 / 1e6;
    }
    START.get_or_init(Instant::now).elapsed().as_secs_f64() * 1e3
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let reps: usize = args
        .iter()
        .position(|a| a == "--reps")
        .and_then(|i| args.get(i + 1))
        .and_then(|s| s.parse().ok())
        .unwrap_or(30);
    let brute = args.iter().any(|a| a == "--brute");
    let reps = if args.iter().any(|a| a == "--all") { reps.min(2) } else { reps };
    let dir = args
        .iter()
        .enumerate()
        .find(|&(i, a)| !a.starts_with("--") && a.parse::<usize>().is_err() && (i == 0 || args[i - 1] != "--only"))
        .map(|(_, a)| a)
        .map(PathBuf::from)
        .or_else(|| std::env::var_os("MESHSCOPE_MODELS").map(PathBuf::from))
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../shared/models"));
    let only = args.iter().position(|a| a == "--only").and_then(|i| args.get(i + 1)).cloned();
    let models: &[&str] = if args.iter().any(|a| a == "--all") { &ALL } else { &MODELS };
    println!("model | triangles | pairs | build ms | first query ms | prep ms | warm ms (best of {reps}) | stats");
    for &name in models.iter().filter(|m| only.as_ref().is_none_or(|o| m.starts_with(o.as_str()))) {
        let mesh = load(&dir, name);
        let t = clock_ms();
        let bvh = Bvh::build(&mesh);
        let build = clock_ms() - t;
        let t = clock_ms();
        let first = self_intersections(&mesh, &bvh);
        let first_ms = clock_ms() - t;
        // Blocks of queries lasting about 20 ms each; the best block's mean per query.
        let per_block = (20.0 / first_ms.max(0.05)).ceil() as usize;
        // Warm: the tree and the walk's per-mesh arrays cached, as the workspace keeps them.
        let mut prep_ms = f64::INFINITY;
        let mut best = f64::INFINITY;
        for _ in 0..reps {
            let t = clock_ms();
            let prep = std::hint::black_box(SelfPrep::new(&mesh, &bvh));
            prep_ms = prep_ms.min(clock_ms() - t);
            let t = clock_ms();
            for _ in 0..per_block {
                let r = std::hint::black_box(self_intersections_prepared(&bvh, &prep));
                assert_eq!(r.pairs.len(), first.pairs.len());
            }
            best = best.min((clock_ms() - t) / per_block as f64);
        }
        println!(
            "{name} | {} | {} | {build:.2} | {first_ms:.2} | {prep_ms:.2} | {best:.3} | {:?}",
            mesh.triangles().len(),
            first.pairs.len(),
            first.stats
        );
        if brute && mesh.triangles().len() < 30_000 {
            let t = clock_ms();
            let b = brute_force_self(&mesh);
            println!(
                "  brute force: {} pairs in {:.0} ms, equal: {}",
                b.pairs.len(),
                (clock_ms() - t),
                b.pairs == first.pairs
            );
        }
    }
}
