//! Diagnostic only (the `alloc-trace` feature, never in a shipped build): wraps the global
//! allocator and logs to the console every request of 64 KiB or more, every call after which
//! the WASM memory is larger, and every request from a pool thread, with the JS stack (wasm
//! function names) for growths, requests of 256 KiB or more and the first 300 pool requests.
//! Issue 16's growth hunt: build the threaded core as scripts/build-wasm.mjs does with
//! `--features threads,alloc-trace`, then read the page's console (Playwright's `page.on('console')`
//! sees the pool workers' lines too).

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::fmt::Write;
use std::sync::atomic::{AtomicU32, Ordering};

use wasm_bindgen::prelude::*;

#[wasm_bindgen(
    inline_js = "export function trace_line(s, stack) { console.log(stack ? s + '\\n' + new Error().stack : s); }"
)]
extern "C" {
    fn trace_line(s: &str, stack: bool);
}

static NEXT: AtomicU32 = AtomicU32::new(1);
static POOL_TRACED: AtomicU32 = AtomicU32::new(0);
thread_local! {
    static TID: Cell<u32> = const { Cell::new(0) };
    static BUSY: Cell<bool> = const { Cell::new(false) };
}

struct Buf([u8; 200], usize);
impl Write for Buf {
    fn write_str(&mut self, s: &str) -> std::fmt::Result {
        let n = s.len().min(self.0.len() - self.1);
        self.0[self.1..self.1 + n].copy_from_slice(&s.as_bytes()[..n]);
        self.1 += n;
        Ok(())
    }
}

fn note(what: &str, size: usize, old: usize, before: usize, ptr: *mut u8) {
    let after = core::arch::wasm32::memory_size(0);
    let tid = TID.with(|t| {
        if t.get() == 0 {
            t.set(NEXT.fetch_add(1, Ordering::Relaxed));
        }
        t.get()
    });
    if size < 65536 && after == before && tid < 3 {
        return;
    }
    if BUSY.with(|b| b.replace(true)) {
        return;
    }
    let small = POOL_TRACED.fetch_add(1, Ordering::Relaxed) < 300;
    let mut b = Buf([0; 200], 0);
    let _ = write!(b, "[alloc] t{tid} {what} {size} (from {old}) at {} pages {before}->{after}", ptr as usize);
    trace_line(
        std::str::from_utf8(&b.0[..b.1]).unwrap_or("?"),
        after != before || size >= 262144 || (tid >= 3 && small),
    );
    BUSY.with(|b| b.set(false));
}

pub struct Trace;

unsafe impl GlobalAlloc for Trace {
    unsafe fn alloc(&self, l: Layout) -> *mut u8 {
        let before = core::arch::wasm32::memory_size(0);
        let p = System.alloc(l);
        note("alloc", l.size(), 0, before, p);
        p
    }
    unsafe fn alloc_zeroed(&self, l: Layout) -> *mut u8 {
        let before = core::arch::wasm32::memory_size(0);
        let p = System.alloc_zeroed(l);
        note("zalloc", l.size(), 0, before, p);
        p
    }
    unsafe fn dealloc(&self, p: *mut u8, l: Layout) {
        System.dealloc(p, l)
    }
    unsafe fn realloc(&self, p: *mut u8, l: Layout, n: usize) -> *mut u8 {
        let before = core::arch::wasm32::memory_size(0);
        let q = System.realloc(p, l, n);
        note("realloc", n, l.size(), before, q);
        q
    }
}

#[global_allocator]
static TRACE: Trace = Trace;
