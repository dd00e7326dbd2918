//! The exact strategy: one collapse at a time, always the cheapest edge of the whole mesh.
//!
//! A 4-ary heap of edges with lazy invalidation: an entry carries the sum of both vertices'
//! version stamps; a collapse bumps both stamps and pushes the survivor's edges anew; stale
//! entries are purged when they outnumber the live edges several times over. Slower per
//! collapse than the batched passes (`batched.rs`: a heap sift per push and pop, and the
//! collapses scatter over the mesh), so it runs where the order matters most, or alone when
//! asked to.

use super::state::{Run, State};
use super::{stop, StopReason};
use crate::error::Result;
use crate::progress::{Progress, ProgressStage};

/// A heap entry, 16 bytes (the heap is the hot, cache-missing structure): smallest cost
/// first. `stamp` is the sum of both vertices' versions when pushed: versions only grow, so
/// the entry is current exactly when the sum still matches.
#[derive(Clone, Copy, Debug)]
struct Entry {
    cost: f32,
    a: u32,
    b: u32,
    stamp: u32,
}

/// A 4-ary min-heap on `cost`: half the depth of a binary heap, and the four children of a
/// node are 64 contiguous bytes, so a pop misses the cache about half as often.
#[derive(Default)]
struct Heap {
    items: Vec<Entry>,
}

impl Heap {
    fn from(items: Vec<Entry>) -> Heap {
        let mut h = Heap { items };
        h.heapify();
        h
    }

    fn len(&self) -> usize {
        self.items.len()
    }

    fn heapify(&mut self) {
        let n = self.items.len();
        if n > 1 {
            for i in (0..=(n - 2) / 4).rev() {
                self.sift_down(i);
            }
        }
    }

    fn push(&mut self, e: Entry) {
        let mut i = self.items.len();
        self.items.push(e);
        while i > 0 {
            let p = (i - 1) / 4;
            if self.items[p].cost <= e.cost {
                break;
            }
            self.items[i] = self.items[p];
            i = p;
        }
        self.items[i] = e;
    }

    fn pop(&mut self) -> Option<Entry> {
        let last = self.items.pop()?;
        if self.items.is_empty() {
            return Some(last);
        }
        let top = std::mem::replace(&mut self.items[0], last);
        self.sift_down(0);
        Some(top)
    }

    fn sift_down(&mut self, mut i: usize) {
        let n = self.items.len();
        let e = self.items[i];
        loop {
            let c = 4 * i + 1;
            if c >= n {
                break;
            }
            let mut m = c;
            let mut mc = self.items[c].cost;
            for j in c + 1..(c + 4).min(n) {
                let cj = self.items[j].cost;
                if cj < mc {
                    m = j;
                    mc = cj;
                }
            }
            if mc >= e.cost {
                break;
            }
            self.items[i] = self.items[m];
            i = m;
        }
        self.items[i] = e;
    }

    fn retain(&mut self, keep: impl Fn(&Entry) -> bool) {
        self.items.retain(keep);
        self.heapify();
    }
}

fn stamp_of(st: &State, a: u32, b: u32) -> u32 {
    st.version[a as usize].wrapping_add(st.version[b as usize])
}

fn entry(st: &State, a: u32, b: u32) -> Option<Entry> {
    st.plan(a, b).map(|(p, _)| Entry { cost: p.cost as f32, a, b, stamp: stamp_of(st, a, b) })
}

/// The exact, one-collapse-at-a-time loop: a heap of every live edge, cheapest first, with lazy
/// invalidation. Runs until `target` live triangles (if any), the guards or `max_error` stop it.
pub(super) fn run(
    st: &mut State,
    target: Option<usize>,
    max_error: Option<f64>,
    progress: &mut Progress,
    run: &mut Run,
) -> Result<StopReason> {
    if target.is_some_and(|t| st.live <= t) {
        return Ok(stop::TARGET_REACHED);
    }
    st.compact_refs();
    progress.report(ProgressStage::EdgeHeap, 0.0)?;
    let mut entries: Vec<Entry> = Vec::with_capacity(st.live * 3 / 2 + 8);
    let mut neighbours: Vec<u32> = Vec::with_capacity(64);
    for v in 0..st.vertices() {
        st.neighbours_where(v, &mut neighbours, |u| u < v);
        entries.extend(neighbours.iter().filter_map(|&u| entry(st, v, u)));
    }
    let mut heap = Heap::from(entries);
    let mut skipped_for_error = run.skipped_for_error;
    let target_n = target.unwrap_or(0);
    let span = (run.live_in.saturating_sub(target_n)).max(1) as f64;
    let mut local = 0usize;
    let reason = loop {
        if target.is_some() && st.live <= target_n {
            break stop::TARGET_REACHED;
        }
        let Some(e) = heap.pop() else {
            break if skipped_for_error { stop::MAX_ERROR_REACHED } else { stop::GUARDS };
        };
        if stamp_of(st, e.a, e.b) != e.stamp {
            continue;
        }
        if !st.is_live(e.a) || !st.is_live(e.b) {
            continue;
        }
        let Some((plan, _)) = st.plan(e.a, e.b) else { continue };
        let err = plan.err();
        if let Some(limit) = max_error {
            if err > limit {
                skipped_for_error = true;
                continue;
            }
        }
        if !st.try_collapse(&plan) {
            continue;
        }
        run.collapses += 1;
        local += 1;
        run.max_err = run.max_err.max(err);
        run.curve.sample(st.live, run.max_err);
        // Push the survivor's edges anew.
        let k = plan.keep;
        st.neighbours_where(k, &mut neighbours, |_| true);
        for &v in &neighbours {
            if let Some(e) = entry(st, k, v) {
                heap.push(e);
            }
        }
        if local.is_multiple_of(4096) {
            progress.report(ProgressStage::Collapsing, (run.live_in - st.live) as f64 / span)?;
            st.maybe_compact_refs();
        }
        // Drop stale entries when they outnumber the live edges (about 1.5 per triangle):
        // a smaller heap misses the cache less.
        if heap.len() > 6 * st.live + 4096 {
            heap.retain(|e| stamp_of(st, e.a, e.b) == e.stamp);
        }
    };
    run.skipped_for_error = skipped_for_error;
    Ok(reason)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn heap_pops_in_cost_order() {
        // A deterministic shuffle of 0..1000 with repeats, pushed and heapified.
        let costs: Vec<f32> = (0..1000u32).map(|i| ((i * 7919) % 613) as f32).collect();
        let mut h = Heap::from(costs[..500].iter().map(|&c| Entry { cost: c, a: 0, b: 0, stamp: 0 }).collect());
        for &c in &costs[500..] {
            h.push(Entry { cost: c, a: 0, b: 0, stamp: 0 });
        }
        let mut sorted = costs.clone();
        sorted.sort_by(f32::total_cmp);
        let popped: Vec<f32> = std::iter::from_fn(|| h.pop().map(|e| e.cost)).collect();
        assert_eq!(popped, sorted);
        h.push(Entry { cost: 1.0, a: 1, b: 0, stamp: 0 });
        h.push(Entry { cost: 2.0, a: 2, b: 0, stamp: 0 });
        h.retain(|e| e.a == 2);
        assert_eq!(h.len(), 1);
        assert_eq!(h.pop().unwrap().a, 2);
    }
}
