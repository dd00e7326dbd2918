//! What a collide query allocates is sized by its job, and all of it is given back: issue 16's
//! WASM growth came from a 1.3 MB block every bvtt query made whatever the meshes (its tasks'
//! scratch returned with their output), which now and then found no free run that large in a
//! heap cut by smaller blocks and grew the memory long after the first query. A counting
//! allocator sees every request here (one test at a time: the counters are global).

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering::Relaxed};
use std::sync::Mutex;

use glam::{DMat4, DVec3};
use meshscope::bvh::Bvh;
use meshscope::collide::bvtt;
use meshscope::testing::uv_sphere_obj;
use meshscope::{MaterialLibraries, Mesh, Progress};

struct Counting;

static ON: AtomicBool = AtomicBool::new(false);
static LIVE: AtomicUsize = AtomicUsize::new(0);
static LARGEST: AtomicUsize = AtomicUsize::new(0);
static ONE_AT_A_TIME: Mutex<()> = Mutex::new(());

impl Counting {
    fn count(size: usize) {
        if ON.load(Relaxed) {
            LIVE.fetch_add(size, Relaxed);
            LARGEST.fetch_max(size, Relaxed);
        }
    }
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, l: Layout) -> *mut u8 {
        Counting::count(l.size());
        System.alloc(l)
    }
    unsafe fn dealloc(&self, p: *mut u8, l: Layout) {
        if ON.load(Relaxed) {
            LIVE.fetch_sub(l.size(), Relaxed);
        }
        System.dealloc(p, l)
    }
    unsafe fn realloc(&self, p: *mut u8, l: Layout, n: usize) -> *mut u8 {
        if ON.load(Relaxed) {
            LIVE.fetch_sub(l.size(), Relaxed);
        }
        Counting::count(n);
        System.realloc(p, l, n)
    }
}

#[global_allocator]
static COUNTING: Counting = Counting;

/// Runs `f` counting: its result and the largest single request it made (what it still holds
/// is `LIVE`, reset by the caller).
fn counted<R>(f: impl FnOnce() -> R) -> (R, usize) {
    LARGEST.store(0, Relaxed);
    ON.store(true, Relaxed);
    let r = f();
    ON.store(false, Relaxed);
    (r, LARGEST.load(Relaxed))
}

fn ball(shift: f64) -> (Mesh, Bvh, DMat4) {
    let obj = uv_sphere_obj(48, 24);
    let mesh = meshscope::obj::load(obj.as_bytes(), &MaterialLibraries::default(), &mut Progress::none()).unwrap().mesh;
    let bvh = Bvh::build(&mesh);
    (mesh, bvh, DMat4::from_translation(DVec3::new(shift, 0.1, 0.05)))
}

#[test]
fn a_bvtt_query_allocates_by_its_output_and_keeps_nothing() {
    let _one = ONE_AT_A_TIME.lock().unwrap_or_else(|e| e.into_inner());
    let (a, ta, pa) = ball(0.0);
    let (b, tb, pb) = ball(1.0);
    assert!(a.triangles().len() > 2000);
    let mut seen = Vec::new();
    for _ in 0..5 {
        LIVE.store(0, Relaxed);
        let (hit, largest) = counted(|| bvtt::collide(&a, &ta, pa, &b, &tb, pb));
        let pairs = hit.pairs.len();
        assert!(pairs > 100, "the balls cross along a circle: {pairs} pairs");
        // The output's own block (and a doubling task vector of at most the same size), or the
        // query's fixed bookkeeping (the frontier of 64 pairs, the tasks' results): never a
        // block that does not scale with the answer.
        let out = pairs * std::mem::size_of::<[u32; 2]>();
        assert!(largest <= 2 * out + 8192, "largest request {largest} bytes for {pairs} pairs ({out} bytes of output)");
        // Everything but the result's pairs was given back. On one thread only: rayon's pool
        // frees its own bookkeeping (injector blocks made before the count began) meanwhile.
        let held = LIVE.load(Relaxed);
        ON.store(true, Relaxed);
        drop(hit);
        ON.store(false, Relaxed);
        if cfg!(not(feature = "threads")) {
            assert_eq!(LIVE.load(Relaxed), 0, "held {held} bytes with {out} bytes of pairs");
        }
        seen.push((pairs, largest));
    }
    // Each query of the same job asks for the same blocks.
    assert!(seen.windows(2).all(|w| w[0] == w[1]), "{seen:?}");
}
