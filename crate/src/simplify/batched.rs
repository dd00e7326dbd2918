//! Batched QEM passes, in meshoptimizer's manner, ahead of the exact heap.
//!
//! One pass walks the plans of every live edge in cost order and collapses each whose two
//! endpoints no earlier collapse of this pass has touched, then locks both. A plan whose
//! endpoints are untouched is exact (its cost and placement only depend on their quadrics and
//! positions), and every guard is checked on the live mesh at the moment of the collapse, so a
//! pass keeps all of them; what it gives up is only the order: an edge made cheaper by a
//! collapse of this pass waits for the next pass. To keep that close to the exact order, a pass
//! stops after a share of the remaining reduction and at an error threshold (a factor over the
//! cost of the goal-th cheapest plan), so the cheapest edges go first. Passes run down to
//! `HEAP_BELOW` × the count target, or until one stalls; the heap (`heap.rs`) does the rest.
//!
//! The sorted plans persist from pass to pass: the first pass plans every edge (one linear
//! sweep over the vertices, each edge from its higher end); each later one drops the plans its
//! predecessor touched, plans the edges of the vertices it changed (about seven per collapse),
//! radix-sorts those and merges them in. So a pass costs a linear filter and merge plus work
//! in proportion to its collapses, and many small passes (each close to the exact order) cost
//! little more than a few big ones.
//!
//! Why it is faster than the heap: the first plans are made in memory order rather than one
//! neighbourhood at a time as collapses scatter over the mesh, there is no heap to sift, and
//! the walk touches the candidates in cost order but the mesh only where it collapses.

use super::collapse::radix_sort_high;
use super::state::{Plan, Run, State};
use crate::error::Result;
use crate::progress::{Progress, ProgressStage};

/// The batched passes hand over to the exact heap at this many times the count target: 1, the
/// passes run all the way and the heap only finishes what a stalled pass leaves. Measured with
/// hausdorff.py at 10% on armadillo, armadillo-100k, bunny and fandisk, handing over at 2×
/// changed no max or mean by more than 0.5% (and the heap alone no more either), while the
/// heap's build and sifts cost about a tenth of the run.
pub(super) const HEAP_BELOW: f64 = 1.0;
/// A pass aims at this share of the triangles still to remove (down to the hand-over point).
const PASS_SHARE: f64 = 0.5;
/// A pass stops at this factor over the cost of its goal-th cheapest plan.
const ERROR_FACTOR: f32 = 1.1;
/// A pass that removes less than this share of the live triangles ends the passes.
const STALL_SHARE: f64 = 0.01;

/// One planned collapse: `remove` into `keep`, at the quadric's placement when `PLACED` is set,
/// else at keep's own position (so an unmoved keep stays exactly in place). 12 bytes, not the
/// 28 with the placement and the weight: every pass merges the whole sorted array and the walk
/// reads it in cost order, while only the few plans tried need their placement, which is
/// planned again then (exactly the same: neither endpoint changed since, or it is not tried).
#[derive(Clone, Copy, Debug)]
struct Candidate {
    cost: f32,
    keep: u32,
    /// Remove's id, with `PLACED` set when keep moves.
    remove: u32,
}

const PLACED: u32 = 1 << 31;

impl Candidate {
    fn of(p: &Plan, placed: bool) -> Candidate {
        Candidate { cost: p.cost as f32, keep: p.keep, remove: p.remove | if placed { PLACED } else { 0 } }
    }

    fn remove(&self) -> u32 {
        self.remove & !PLACED
    }

    /// The sort key: the cost's f32 bits without the sign (costs are ≥ 0) and the 9 lowest
    /// mantissa bits (costs within 1e-4 of each other tie), so two radix digits sort it.
    fn key(&self) -> u32 {
        self.cost.to_bits() >> 9
    }

    /// The plan again, with the placement in f32 (snapped to the output grid only when it is
    /// tried) and the cost and weight in f32, as they were sorted.
    fn plan(&self, st: &State) -> Plan {
        let placed = self.remove & PLACED != 0;
        let p = st.plan_as(self.keep, self.remove(), placed);
        let pos = if placed { p.pos.as_vec3().as_dvec3() } else { p.pos };
        Plan { pos, cost: f64::from(self.cost), weight: f64::from(p.weight as f32), ..p }
    }
}

/// Runs passes until at most `stop_at` live triangles remain, a pass stalls, or no edge can be
/// planned. `target` is the final count target (for progress only).
pub(super) fn passes(
    st: &mut State,
    stop_at: usize,
    target: usize,
    max_error: Option<f64>,
    progress: &mut Progress,
    run: &mut Run,
) -> Result<()> {
    let nv = st.vertices() as usize;
    // The vertices this pass's collapses touched, and the previous pass's: bit sets, not a
    // pass stamp per vertex, because the merge tests both endpoints of every plan and the walk
    // of every candidate it passes, in cost order (random vertices): 6 KB per 50k vertices
    // stays in L1 where a u32 per vertex (200 KB) missed it about once per test.
    let mut touched = Bits::new(nv);
    // Before the first pass every vertex counts as changed: its edges are planned from their
    // higher end only.
    let mut touched_before = Bits::new(nv);
    touched_before.0.fill(u64::MAX);
    // Every live edge's plan, cheapest first (ties in the order they were made).
    let mut sorted: Vec<Candidate> = Vec::new();
    let mut merged: Vec<Candidate> = Vec::new();
    // The first pass plans every edge: a closed mesh's count, so the largest fill is made once
    // rather than doubled up to it (WASM memory never shrinks: issue 16).
    let mut fresh: Vec<Candidate> = Vec::with_capacity(st.live * 3 / 2 + 8);
    let mut changed: Vec<u32> = (0..nv as u32).collect();
    let mut keys: Vec<u64> = Vec::new();
    let mut scratch: Vec<u64> = Vec::new();
    let mut lower: Vec<u32> = Vec::with_capacity(64);
    let span = run.live_in.saturating_sub(target).max(1) as f64;
    while st.live > stop_at {
        progress.report(ProgressStage::Collapsing, (run.live_in - st.live) as f64 / span)?;
        st.maybe_compact_refs();

        // The plans of the previous pass whose endpoints it left alone still hold (a plan only
        // depends on its two vertices' quadrics and positions); the edges of the vertices it
        // changed are planned anew (an edge of two changed vertices from its higher end).
        fresh.clear();
        // In vertex order, not the walk's: neighbouring vertices' quadrics share cache lines.
        changed.sort_unstable();
        for &v in &changed {
            st.neighbours_where(v, &mut lower, |u| !touched_before.has(u) || u < v);
            for &u in &lower {
                if let Some((p, placed)) = st.plan(v, u) {
                    fresh.push(Candidate::of(&p, placed));
                }
            }
        }
        // Cheapest first by `Candidate::key` (22 bits, on top); the index below makes the order
        // total and deterministic.
        keys.clear();
        keys.extend(fresh.iter().enumerate().map(|(i, c)| (u64::from(c.key()) << 42) | i as u64));
        radix_sort_high(&mut keys, &mut scratch, 42);
        let stale = |c: &Candidate| touched_before.has(c.keep) || touched_before.has(c.remove());
        merge(&sorted, stale, keys.iter().map(|&k| fresh[k as u32 as usize]), &mut merged);
        std::mem::swap(&mut sorted, &mut merged);
        changed.clear();
        if sorted.is_empty() {
            return Ok(());
        }

        let live0 = st.live;
        let goal = (((live0 - target) as f64 * PASS_SHARE).ceil() as usize).clamp(1, live0 - stop_at);
        // Most collapses remove two triangles.
        let goal_edges = goal / 2;
        let threshold = sorted.get(goal_edges).map_or(f32::INFINITY, |c| c.cost * ERROR_FACTOR);
        for c in &sorted {
            if c.cost > threshold || live0 - st.live >= goal || st.live <= stop_at {
                break;
            }
            if touched.has(c.keep) || touched.has(c.remove()) {
                continue;
            }
            let plan = c.plan(st);
            let err = plan.err();
            if max_error.is_some_and(|limit| err > limit) {
                run.skipped_for_error = true;
                continue;
            }
            if !st.try_collapse(&plan) {
                continue;
            }
            touched.set(c.keep);
            touched.set(c.remove());
            changed.push(c.keep);
            run.collapses += 1;
            run.max_err = run.max_err.max(err);
            run.curve.sample(st.live, run.max_err);
        }
        std::mem::swap(&mut touched, &mut touched_before);
        touched.clear();
        if ((live0 - st.live) as f64) < STALL_SHARE * live0 as f64 {
            return Ok(());
        }
    }
    Ok(())
}

/// A set of vertex ids, one bit each.
struct Bits(Vec<u64>);

impl Bits {
    fn new(n: usize) -> Bits {
        Bits(vec![0; n.div_ceil(64)])
    }

    #[inline]
    fn has(&self, v: u32) -> bool {
        self.0[(v >> 6) as usize] & (1 << (v & 63)) != 0
    }

    #[inline]
    fn set(&mut self, v: u32) {
        self.0[(v >> 6) as usize] |= 1 << (v & 63);
    }

    fn clear(&mut self) {
        self.0.fill(0);
    }
}

/// `out` = the key-ordered runs `a` (less what `drop` rejects) and `b` merged, `a`'s first on
/// ties (stable, deterministic).
fn merge(
    a: &[Candidate],
    drop: impl Fn(&Candidate) -> bool,
    b: impl Iterator<Item = Candidate>,
    out: &mut Vec<Candidate>,
) {
    out.clear();
    // Exactly the merged length, counted first: `reserve` doubles a buffer one plan short
    // (41,472 → 82,944 bytes on memory.spec's torus, the threaded core's last growth of its first
    // cycle, issue 16), while the plans only shrink in number from pass to pass.
    let kept = a.iter().filter(|c| !drop(c)).count();
    out.reserve_exact(kept + b.size_hint().0);
    let mut i = 0;
    for c in b {
        let key = c.key();
        while i < a.len() && a[i].key() <= key {
            if !drop(&a[i]) {
                out.push(a[i]);
            }
            i += 1;
        }
        out.push(c);
    }
    out.extend(a[i..].iter().filter(|c| !drop(c)));
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cand(cost: f32, keep: u32) -> Candidate {
        Candidate { cost, keep, remove: 0 }
    }

    #[test]
    fn bits_hold_exactly_what_was_set() {
        let mut b = Bits::new(130);
        for v in [0, 63, 64, 129] {
            b.set(v);
        }
        assert_eq!((0..130).filter(|&v| b.has(v)).collect::<Vec<_>>(), vec![0, 63, 64, 129]);
        b.clear();
        assert!((0..130).all(|v| !b.has(v)));
    }

    #[test]
    fn merge_grows_its_buffer_to_the_merged_plans_exactly() {
        let a: Vec<Candidate> = (0..100).map(|i| cand(i as f32, i)).collect();
        let b: Vec<Candidate> = (0..30).map(|i| cand(i as f32 + 0.5, 1000 + i)).collect();
        let mut out = Vec::new();
        merge(&a, |c| c.keep % 2 == 0, b.iter().copied(), &mut out);
        assert_eq!((out.len(), out.capacity()), (80, 80));
        // One short: grown to the length (`reserve` would double it to 160).
        merge(&a, |_| false, b.iter().copied(), &mut out);
        assert_eq!((out.len(), out.capacity()), (130, 130));
        // Stale plans are not counted: 50 kept and 40 new fit (`reserve(100 + 40)` would regrow).
        let b: Vec<Candidate> = (0..40).map(|i| cand(i as f32 + 0.5, 1000 + i)).collect();
        merge(&a, |c| c.keep % 2 == 0, b.iter().copied(), &mut out);
        assert_eq!((out.len(), out.capacity()), (90, 130));
    }

    #[test]
    fn merge_keeps_cost_order_and_the_first_run_first_on_ties() {
        let a = [cand(1.0, 0), cand(2.0, 1), cand(2.0, 2), cand(3.0, 4), cand(5.0, 3)];
        let b = [cand(0.5, 10), cand(2.0, 11), cand(6.0, 12)];
        let mut out = Vec::new();
        merge(&a, |c| c.keep == 4, b.iter().copied(), &mut out);
        let keeps: Vec<u32> = out.iter().map(|c| c.keep).collect();
        assert_eq!(keeps, vec![10, 0, 1, 2, 11, 3, 12]);
        // Costs a few ulps apart share a key: they keep their run order.
        let (x, y) = (cand(1.0, 0), cand(f32::from_bits(1.0f32.to_bits() + 3), 1));
        assert_eq!(x.key(), y.key());
        merge(&[y], |_| false, [x].into_iter(), &mut out);
        assert_eq!(out.iter().map(|c| c.keep).collect::<Vec<_>>(), vec![1, 0]);
    }
}
