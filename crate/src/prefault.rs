//! Memory for a file's bytes made ready while the page is still reading the file. The first
//! copy of a large file into WASM memory pays for fresh pages (the 1M torus's 37 MB: 40–60 ms
//! of a 5–6 ms copy, the rest page faults); touched ahead of time, off the pick's critical path,
//! the copy finds them mapped. The block is freed at once and sits at the top of the heap, so
//! the bytes' own allocation (the same size) takes it: the peak memory of a load is unchanged.

use crate::schema::LIMITS;

/// Room beyond the file's bytes: the small allocations made before the bytes' own (the file's
/// name) are cut from the top of the heap too, and must not leave the block a little short.
const SLACK: usize = 64 << 10;

/// Allocates, writes and frees `bytes` (and [`SLACK`]) bytes; `false` (nothing done) when the
/// file would be refused anyway (over the byte limit) or the memory cannot grow that far.
pub fn prefault(bytes: usize) -> bool {
    if bytes > LIMITS.max_file_bytes {
        return false;
    }
    let bytes = bytes + SLACK;
    let mut block: Vec<u8> = Vec::new();
    if block.try_reserve_exact(bytes).is_err() {
        return false;
    }
    // One byte per (4 KiB) page: the kernel maps and zeroes the page, a fill would only add
    // memory traffic beside the page's read of the same file.
    for b in block.spare_capacity_mut().iter_mut().step_by(4096) {
        b.write(0);
    }
    // The block is freed below: without this the fill is a dead store and may be dropped.
    std::hint::black_box(&mut block);
    true
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_file_under_the_limit_is_touched() {
        assert!(prefault(0));
        assert!(prefault(1 << 20));
    }

    #[test]
    fn a_file_the_load_would_refuse_allocates_nothing() {
        assert!(!prefault(LIMITS.max_file_bytes + 1));
        assert!(!prefault(usize::MAX));
    }
}
