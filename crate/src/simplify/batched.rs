//! Batched QEM passes, in meshoptimizer's manner, ahead of the exact heap.
//!
//! One pass: plan every live edge once (one linear sweep over the vertices, each edge from its
//! higher endpoint) and keep its cost and placement; radix-sort the plans by cost; walk them in
//! order and collapse each whose two endpoints no earlier collapse of this pass has touched,
//! then lock both. A plan whose endpoints are untouched is exact (its cost and placement only
//! depend on their quadrics and positions), and every guard is checked on the live mesh at the
//! moment of the collapse, so a pass keeps all of them; what it gives up is only the order:
//! an edge made cheaper by a collapse of this pass waits for the next pass. To keep that
//! close to the exact order, a pass stops after a share of the remaining reduction and at an
//! error threshold (a factor over the cost of the goal-th cheapest plan), so the cheapest edges
//! go first. Passes run down to `HEAP_BELOW` × the count target, or until one stalls; the
//! heap (`heap.rs`) does the rest exactly.
//!
//! Why it is faster: the plans are computed in memory order rather than one neighbourhood at a
//! time as collapses scatter over the mesh, there is no heap to sift, and the walk touches the
//! candidates in cost order but the mesh only where it collapses.

use super::collapse::radix_sort_high;
use super::state::{Plan, Run, State};
use crate::error::Result;
use crate::progress::{Progress, ProgressStage};
use glam::DVec3;

/// The batched passes hand over to the exact heap at this many times the count target.
pub(super) const HEAP_BELOW: f64 = 2.0;
/// A pass aims at this share of the triangles still to remove (down to the hand-over point).
const PASS_SHARE: f64 = 0.5;
/// A pass stops at this factor over the cost of its goal-th cheapest plan.
const ERROR_FACTOR: f64 = 1.1;
/// A pass that removes less than this share of the live triangles ends the passes.
const STALL_SHARE: f64 = 0.01;

/// One planned collapse: `remove` into `keep` at `pos` (exact in f32: placements are rounded
/// to f32, and kept positions came from f32 input or earlier placements).
#[derive(Clone, Copy, Debug)]
struct Candidate {
    cost: f64,
    err: f64,
    keep: u32,
    remove: u32,
    pos: [f32; 3],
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
    let mut lock = vec![0u32; nv];
    let mut cands: Vec<Candidate> = Vec::new();
    let mut prev: Vec<Candidate> = Vec::new();
    let mut cstart = vec![0u32; nv + 1];
    let mut prev_start = vec![0u32; nv + 1];
    let mut walk: Vec<Candidate> = Vec::new();
    let mut keys: Vec<u64> = Vec::new();
    let mut scratch: Vec<u64> = Vec::new();
    let mut lower: Vec<u32> = Vec::with_capacity(64);
    let span = run.live_in.saturating_sub(target).max(1) as f64;
    let mut pass = 0u32;
    while st.live > stop_at {
        pass += 1;
        progress.report(ProgressStage::Collapsing, (run.live_in - st.live) as f64 / span)?;
        st.compact_refs();

        // Plan every edge once, from its lower endpoint. A plan of the previous pass whose two
        // endpoints that pass left alone still holds: reuse it (found among the previous
        // plans of the higher endpoint, which sit together).
        cands.clear();
        for v in 0..nv as u32 {
            cstart[v as usize] = cands.len() as u32;
            st.lower_neighbours(v, &mut lower);
            let v_same = pass > 1 && lock[v as usize] != pass - 1;
            let old = prev_start[v as usize] as usize..prev_start[v as usize + 1] as usize;
            for &u in &lower {
                if v_same && lock[u as usize] != pass - 1 {
                    // Not found: it had no plan then (the classes and the edge's triangles are
                    // the same), and has none now.
                    if let Some(c) = prev[old.clone()].iter().find(|c| c.keep == u || c.remove == u) {
                        cands.push(*c);
                    }
                } else if let Some(p) = st.plan(v, u) {
                    cands.push(Candidate {
                        cost: p.cost,
                        err: p.err,
                        keep: p.keep,
                        remove: p.remove,
                        pos: p.pos.as_vec3().to_array(),
                    });
                }
            }
        }
        cstart[nv] = cands.len() as u32;
        if cands.is_empty() {
            return Ok(());
        }

        // Cheapest first: f32 bits of a non-negative cost order like the cost; the index in
        // the low half makes the order total and deterministic.
        keys.clear();
        keys.extend(cands.iter().enumerate().map(|(i, c)| (u64::from((c.cost as f32).to_bits()) << 32) | i as u64));
        radix_sort_high(&mut keys, &mut scratch);

        let live0 = st.live;
        let goal = (((live0 - target) as f64 * PASS_SHARE).ceil() as usize).clamp(1, live0 - stop_at);
        // Most collapses remove two triangles.
        let goal_edges = goal / 2;
        let threshold = if goal_edges < keys.len() {
            cands[keys[goal_edges] as u32 as usize].cost * ERROR_FACTOR
        } else {
            f64::INFINITY
        };
        // Gather the plans under the threshold in order first (independent loads overlap).
        walk.clear();
        for &key in &keys {
            let c = cands[key as u32 as usize];
            if c.cost > threshold {
                break;
            }
            walk.push(c);
        }
        for c in &walk {
            if live0 - st.live >= goal || st.live <= stop_at {
                break;
            }
            if lock[c.keep as usize] == pass || lock[c.remove as usize] == pass {
                continue;
            }
            let plan = Plan {
                keep: c.keep,
                remove: c.remove,
                pos: DVec3::from(c.pos.map(f64::from)),
                cost: c.cost,
                err: c.err,
            };
            let err = c.err;
            if max_error.is_some_and(|limit| err > limit) {
                run.skipped_for_error = true;
                continue;
            }
            if !st.allowed(&plan) {
                continue;
            }
            st.apply(&plan);
            lock[c.keep as usize] = pass;
            lock[c.remove as usize] = pass;
            run.collapses += 1;
            run.max_err = run.max_err.max(err);
            run.curve.sample(st.live, run.max_err);
        }
        std::mem::swap(&mut cands, &mut prev);
        std::mem::swap(&mut cstart, &mut prev_start);
        if ((live0 - st.live) as f64) < STALL_SHARE * live0 as f64 {
            return Ok(());
        }
    }
    Ok(())
}
