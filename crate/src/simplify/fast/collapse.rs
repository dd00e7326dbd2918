//! One pass's collapses, cheapest first, each behind the guards. A collapse locks both its
//! ends for the rest of the pass (one collapse per vertex per pass, as meshoptimizer), so a
//! vertex's triangles now are its pass-start list through the pass's remap (`allowed`, `live_ring`): the
//! guards are exact without rewriting any list, and the collapse itself is a remap entry, a
//! position and a quadric.
//!
//! Guards: the link condition (the ends' common neighbours are exactly the edge's opposite
//! vertices: no edge gets a third triangle), no triangle left with nothing around it, no
//! duplicate triangle, and no moved triangle turning more than the normal limit or left with
//! (near) zero area (meshoptimizer's flip check, with the best engine's limit).
//!
//! The pass stops at its triangle goal, or once the error passes 1.5× the error of the
//! collapse the goal would need if none were locked (meshoptimizer's pass error bound: many
//! cheap collapses are locked by their neighbours, later passes take them in order).

use super::ahead::{Lines, FAR, MIN_VERTICES, NEAR};
use super::candidates::{placement, Candidate};
use super::work::Work;
use crate::simplify::curve::ErrorCurve;
use glam::Vec3;

/// What a pass did.
pub(super) struct PassDone {
    pub(super) collapses: usize,
    pub(super) removed: usize,
}

impl Work {
    fn next_stamp(&mut self) -> u32 {
        if self.stamp > u32::MAX - 4 {
            self.mark.fill(0);
            self.stamp = 0;
        }
        self.stamp += 2;
        self.stamp - 1
    }

    /// Collapses in `sorted` (rising error) until `goal` triangles are gone or the pass's error bound; every
    /// collapse's error (a squared distance) raises `max_err` and samples `curve`.
    #[inline(never)]
    pub(super) fn perform(
        &mut self,
        sorted: &[Candidate],
        goal: usize,
        max_err: &mut f32,
        curve: &mut ErrorCurve,
    ) -> PassDone {
        self.locked.fill(false);
        let mut edge_goal = goal / 2;
        let (mut removed, mut collapses) = (0, 0);
        let live0 = self.live();
        let goal_err = |edge_goal: usize| sorted.get(edge_goal).map_or(f32::MAX, |c| 1.5 * c.err);
        let mut error_goal = goal_err(edge_goal);
        let mut early = 0u32;
        let ahead = self.pos.len() >= MIN_VERTICES;
        for (i, c) in sorted.iter().enumerate() {
            if ahead {
                let lines = Lines { locked: &self.locked, quad: &self.quad, pos: &self.pos, adj: &self.adj };
                early ^= sorted.get(i + FAR).map_or(0, |n| lines.far(n));
                early ^= sorted.get(i + NEAR).map_or(0, |n| lines.near(n));
            }
            if removed >= goal {
                break;
            }
            if c.err > error_goal && c.err > *max_err && removed > goal / 6 {
                break;
            }
            if self.locked[c.from as usize] || self.locked[c.to as usize] {
                continue;
            }
            let (mut p, moves) = placement(c, &self.pos, &self.quad);
            // An end that stays keeps its output position: only a move writes one (reading
            // `out` for every candidate tried was one more miss each).
            let mut out = None;
            if moves {
                // Snapped to the output's grid first, so the guards judge what is written.
                let o = self.frame.outward(p);
                p = self.frame.inward(o);
                out = Some(o);
            }
            // With attributes weighed, `c.err` orders; the estimate is the positions' part.
            let geometric = self.attr.as_ref().map(|_| {
                let (qf, qt) = (&self.quad[c.from as usize], &self.quad[c.to as usize]);
                (qf.eval(p) / qf.w.max(f32::MIN_POSITIVE)) + qt.eval(p) / qt.w.max(f32::MIN_POSITIVE)
            });
            match self.try_collapse(c.from, c.to, p, moves) {
                Some(died) => {
                    if let Some(o) = out {
                        self.out[c.to as usize] = o;
                    }
                    removed += died;
                    collapses += 1;
                    if c.err > *max_err {
                        *max_err = c.err;
                    }
                    let shown = match geometric {
                        None => *max_err,
                        Some(g) => {
                            self.geo_max = self.geo_max.max(g);
                            self.geo_max
                        }
                    };
                    curve.sample(live0 - removed, f64::from(shown.sqrt()));
                }
                // Not a collapse the goal can count on.
                None => {
                    edge_goal += 1;
                    error_goal = goal_err(edge_goal);
                }
            }
        }
        std::hint::black_box(early);
        PassDone { collapses, removed }
    }

    /// `v`'s live triangles now, each as its other two corners in cyclic order: its
    /// pass-start ring with this pass's remap applied (one level: a vertex collapsed into is
    /// locked, so never collapses itself), dead ones left out. Complete, because a vertex
    /// something collapsed into is locked: an unlocked one gained no triangle.
    #[inline(always)]
    fn live_ring(&self, v: u32) -> impl Iterator<Item = [u32; 2]> + '_ {
        let remap = &self.remap[..];
        self.adj.ring(v).iter().filter_map(move |&[a, b]| {
            let (a, b) = (remap[a as usize], remap[b as usize]);
            (a != b && a != v && b != v).then_some([a, b])
        })
    }

    /// `f` into `t`, which moves to `p` if `moves`: the triangles that die, or `None` if a
    /// guard refuses.
    fn try_collapse(&mut self, f: u32, t: u32, p: Vec3, moves: bool) -> Option<usize> {
        let s = self.next_stamp();
        let died = self.allowed(f, t, p, moves, s);
        if died.is_some() {
            self.locked[f as usize] = true;
            self.locked[t as usize] = true;
            self.remap[f as usize] = t;
            self.pos[t as usize] = p;
            let qf = self.quad[f as usize];
            self.quad[t as usize].add(&qf);
            if let Some(a) = &mut self.attr {
                a.merge(t, f);
            }
            self.own[t as usize] = super::candidates::own(t as usize, &self.pos, &self.quad, self.attr.as_ref());
        }
        died
    }

    /// Every guard (see the module comment), in one walk of each end's live ring: `f`'s marks
    /// its neighbours with `s`, finds the edge's triangles and judges the others, which move,
    /// four at a time as they are gathered (`flips.rs`); `t`'s, which runs only if they all
    /// pass, counts the neighbours both have and, if `t` moves, judges its own. Any refusal is
    /// a refusal, so the guards may refuse in any order: a walk's refusal ends it. The flip
    /// check refuses nearly every refused try (fandisk 10%: all 2,415 of 2,415, 387 of them
    /// with the link condition too; the bunny 581 of 584), and `f`'s triangles are the ones
    /// that move (fandisk's kept end seldom does): judged first, a refusal skips `t`'s walk.
    /// (Judged once after `f`'s walk instead, `allowed` took 4–7% more instructions on fandisk,
    /// the bunny and armadillo; with the last block's check inlined, 2–3% more.)
    // Out of line: inlined into `perform`'s loop, its walks left TurboFan too few registers and
    // the loop's state was reloaded from the stack among the hot loads (+0.5% instructions
    // natively for the call; in WASM a gain of a few % on the bunny, noise elsewhere).
    #[inline(never)]
    fn allowed(&mut self, f: u32, t: u32, p: Vec3, moves: bool, s: u32) -> Option<usize> {
        // The per-vertex arrays at one length (they have it), so one check of a remapped
        // corner bounds both its mark and its position.
        let n = self.pos.len().min(self.remap.len()).min(self.mark.len());
        let (pos, cos) = (&self.pos[..n], self.cos_limit);
        let remap = &self.remap[..n];
        let mark = &mut self.mark[..n];
        let flips = &mut self.flips;
        flips.clear();
        let (mut shared, mut live_f) = (0, 0);
        let mut opp = [u32::MAX; 2];
        let mut nopp = 0;
        let of = pos[f as usize];
        for &[a, b] in self.adj.ring(f) {
            let (a, b) = (remap[a as usize], remap[b as usize]);
            if a == b || a == f || b == f {
                continue;
            }
            live_f += 1;
            mark[a as usize] = s;
            mark[b as usize] = s;
            if a == t || b == t {
                shared += 1;
                let o = a ^ b ^ t;
                if !opp[..nopp.min(2)].contains(&o) {
                    if nopp < 2 {
                        opp[nopp] = o;
                    }
                    nopp += 1;
                }
            } else if !flips.push_ok(of, pos[a as usize], pos[b as usize], p, cos) {
                return None;
            }
        }
        if shared == 0 || (!moves && !flips.rest_ok(p, cos)) {
            return None;
        }
        // The link condition: the ends' common neighbours are exactly the edge's opposite
        // vertices (`t` is not its own neighbour, so `f`'s mark on it is never counted).
        // [f, o1, o2] and [t, o1, o2] would become the same triangle: looked for in `t`'s ring
        // on this walk, in `f`'s after it only when found (rare).
        // Without two opposite vertices there is no such pair: none matches (no id is
        // u32::MAX), and the test is two compares without a branch on `nopp`.
        if nopp != 2 {
            opp = [u32::MAX; 2];
        }
        let [o0, o1] = opp;
        let pair = |a: u32, b: u32| (a ^ o0 | b ^ o1) == 0 || (a ^ o1 | b ^ o0) == 0;
        let (mut common, mut live_t, mut in_t) = (0, 0, false);
        let ot = pos[t as usize];
        for &[a, b] in self.adj.ring(t) {
            let (a, b) = (remap[a as usize], remap[b as usize]);
            if a == b || a == t || b == t {
                continue;
            }
            live_t += 1;
            for v in [a, b] {
                if mark[v as usize] == s {
                    mark[v as usize] = s + 1;
                    common += 1;
                }
            }
            if a != f && b != f {
                in_t |= pair(a, b);
                if moves && !flips.push_ok(ot, pos[a as usize], pos[b as usize], p, cos) {
                    return None;
                }
            }
        }
        if common != nopp || live_f + live_t == 2 * shared || (moves && !flips.rest_ok(p, cos)) {
            return None;
        }
        if in_t && self.live_ring(f).any(|[a, b]| pair(a, b)) {
            return None;
        }
        Some(shared)
    }
}
