//! Data parallelism behind one small API, so the rest of the core calls the same functions
//! whether it runs on one thread or many.
//!
//! - Without the `threads` feature (the plain WASM build, the CLI, `cargo test`) every call
//!   runs its work in order on the calling thread.
//! - With it, the work runs on rayon's pool: natively the default pool, in the threaded WASM
//!   build the Web Workers that wasm-bindgen-rayon's `initThreadPool` started (which must have
//!   resolved before the first call: a pool that is not there cannot be made in WASM).
//!
//! Results never depend on the thread count: callers cut their work into pieces by a fixed rule
//! (sizes, never `threads()`), and [`map`] returns the pieces' results in the pieces' order, so
//! what is merged from them is the same value, bit for bit, in both builds.
//!
//! Only the calling thread may touch JavaScript (a progress callback is a JS function, and JS
//! values live in one thread's instance): [`join`] runs its first closure on the calling
//! thread, so that one may report progress; [`map`]'s closure and [`join`]'s second run
//! anywhere and get no progress.

/// Whether the pool is there: natively rayon makes its own, in WASM only `initThreadPool` does
/// (`pool_started`). Until then everything runs in order here (the instance's start-up warms the
/// kernels before the pool exists, and touching rayon then would claim its global pool).
#[cfg(feature = "threads")]
static POOL: std::sync::atomic::AtomicBool = std::sync::atomic::AtomicBool::new(!cfg!(target_arch = "wasm32"));

/// Called once `initThreadPool` has resolved: from now on the work goes to the pool.
#[cfg(feature = "threads")]
pub fn pool_started() {
    POOL.store(true, std::sync::atomic::Ordering::Release);
}

#[cfg(feature = "threads")]
fn pooled() -> bool {
    POOL.load(std::sync::atomic::Ordering::Acquire)
}

/// Threads the work may run on (1 without the feature, or before the pool started).
pub fn threads() -> usize {
    #[cfg(feature = "threads")]
    if pooled() {
        return rayon::current_num_threads();
    }
    1
}

/// Runs `a` on the calling thread and `b` alongside it (after it, without the feature), and
/// returns both results.
pub fn join<A, B, RA, RB>(a: A, b: B) -> (RA, RB)
where
    A: FnOnce() -> RA,
    B: FnOnce() -> RB + Send,
    RB: Send,
{
    #[cfg(feature = "threads")]
    if pooled() {
        // `in_place_scope` keeps its body on this thread (rayon's `join` would move both
        // closures into the pool when called from outside it), and waits for `b` at its end.
        let mut rb = None;
        let ra = rayon::in_place_scope(|s| {
            let slot = &mut rb;
            s.spawn(move |_| *slot = Some(b()));
            a()
        });
        return (ra, rb.expect("a scope waits for its spawned work"));
    }
    let ra = a();
    (ra, b())
}

/// `f` over every item, the results in the items' order.
pub fn map<T, R, F>(items: Vec<T>, f: F) -> Vec<R>
where
    T: Send,
    R: Send,
    F: Fn(T) -> R + Sync + Send,
{
    #[cfg(feature = "threads")]
    if pooled() {
        use rayon::prelude::*;
        // One task per item: callers already cut their work into pieces worth a task.
        return items.into_par_iter().with_max_len(1).map(f).collect();
    }
    items.into_iter().map(f).collect()
}

/// A flag for work running alongside the calling thread, which cannot hear the page's cancel
/// (only the calling thread may call the JS progress callback): the calling thread raises it
/// when its call is cancelled, the work polls it at its own progress points (`raised`) and
/// says when it is over (`finish`), so a cancel never waits for work nobody will keep.
#[derive(Default)]
pub struct Halt {
    raised: std::sync::atomic::AtomicBool,
    finished: std::sync::atomic::AtomicBool,
}

impl Halt {
    pub fn raise(&self) {
        self.raised.store(true, std::sync::atomic::Ordering::Release);
    }

    pub fn raised(&self) -> bool {
        self.raised.load(std::sync::atomic::Ordering::Acquire)
    }

    /// Called by the work when it is over (done or stopped).
    pub fn finish(&self) {
        self.finished.store(true, std::sync::atomic::Ordering::Release);
    }

    /// On the calling thread, until the work finished: asks `go_on` every millisecond (a
    /// timed atomic wait in WASM, so the thread sleeps rather than spins) and raises the flag,
    /// returning false, when it says stop. Only inside [`join`]'s first closure, with the work
    /// in its second, on a pool of two threads or more (it must run elsewhere meanwhile).
    pub fn watch(&self, mut go_on: impl FnMut() -> bool) -> bool {
        while !self.finished.load(std::sync::atomic::Ordering::Acquire) {
            if !go_on() {
                self.raise();
                return false;
            }
            std::thread::sleep(std::time::Duration::from_millis(1));
        }
        true
    }
}

/// Whether this thread is one of the pool's workers (not the thread that called into the
/// core): a panic here cannot reach the caller, which is blocked waiting for the work.
pub fn in_pool() -> bool {
    #[cfg(feature = "threads")]
    if pooled() {
        return rayon::current_thread_index().is_some();
    }
    false
}

/// `0..len` cut into consecutive ranges of `piece` (the last may be shorter): the fixed rule
/// by which callers cut work for [`map`].
pub fn ranges(len: usize, piece: usize) -> Vec<std::ops::Range<usize>> {
    let piece = piece.max(1);
    (0..len.div_ceil(piece)).map(|i| i * piece..((i + 1) * piece).min(len)).collect()
}

/// Runs `f` with the work of `par` on a pool of `n` threads (1: one after the other): the
/// tests and native benches compare thread counts with it. Natively only (a WASM pool is the
/// one `initThreadPool` made).
#[cfg(all(feature = "threads", not(target_arch = "wasm32")))]
pub fn with_threads<R: Send>(n: usize, f: impl FnOnce() -> R + Send) -> R {
    rayon::ThreadPoolBuilder::new().num_threads(n.max(1)).build().expect("a native thread pool").install(f)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn map_keeps_the_order_of_its_items() {
        let out = map((0..1000u64).collect(), |i| i * i);
        assert_eq!(out, (0..1000u64).map(|i| i * i).collect::<Vec<_>>());
    }

    #[test]
    fn join_returns_both_results_and_runs_the_first_here() {
        let here = std::thread::current().id();
        let (a, b) = join(|| (std::thread::current().id(), 7), || (0..100u32).sum::<u32>());
        assert_eq!(a, (here, 7));
        assert_eq!(b, 4950);
    }

    #[test]
    fn a_watch_that_is_told_to_stop_halts_the_work_alongside() {
        let halt = Halt::default();
        let mut asked = 0;
        // The work runs until halted (after it, without the feature: then halted at once by
        // the flag raised here, never by a watch that would wait for it forever).
        let (watched, stopped) = join(
            || {
                if threads() < 2 {
                    halt.raise();
                    return false;
                }
                halt.watch(|| {
                    asked += 1;
                    asked < 3
                })
            },
            || {
                let mut spins = 0u64;
                while !halt.raised() && spins < 1 << 40 {
                    spins += 1;
                    std::hint::spin_loop();
                }
                halt.finish();
                halt.raised()
            },
        );
        assert!(!watched, "the watch reports that it stopped the work");
        assert!(stopped, "the work saw the flag");
        assert!(threads() < 2 || asked == 3, "asked {asked} times");
    }

    #[test]
    fn ranges_cover_everything_once_in_order() {
        assert_eq!(ranges(10, 4), vec![0..4, 4..8, 8..10]);
        assert_eq!(ranges(8, 4), vec![0..4, 4..8]);
        assert!(ranges(0, 4).is_empty());
        assert_eq!(ranges(3, 0), vec![0..1, 1..2, 2..3]);
    }
}
