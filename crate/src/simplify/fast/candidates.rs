//! One pass's edge candidates: picked from the index buffer into a flat array, ranked by the
//! quadric error of keeping one end (`rank`), and ordered by a counting sort on the error's top bits (no heap:
//! the order only has to be about right, the pass's error goal does the rest).

use super::adjacency::Adjacency;
use super::kinds::{BORDER, LOCKED, MANIFOLD};
use super::quadric::Quadric;
use crate::simplify::attribute_cost::AttributeCost;
use glam::Vec3;

/// `from` goes into `to`; which of the two ways a picked edge goes is decided by [`rank`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Candidate {
    pub(super) from: u32,
    pub(super) to: u32,
    pub(super) err: f32,
    pub(super) way: Way,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Way {
    /// `to` stays where it is (a half-edge collapse).
    Onto,
    /// Either end may stay: `rank` picks the cheaper (border edges).
    Either,
    /// Two manifold ends: `rank` puts the cheaper end in `to`, and the collapse moves `to` to
    /// the merged quadric's minimiser where that is cheaper still (`placement`).
    Placed,
}

/// Whether `a`–`b` is a border edge (one triangle, or two of different regions) and, if so,
/// how many triangles it has. Without slots in `adj`, the mesh is one region.
fn border_edge(adj: &Adjacency, region: &[u32], a: u32, b: u32) -> Option<u32> {
    let (mut n, mut reg, mut mixed) = (0, u32::MAX, false);
    let slots = adj.slots(a);
    for (k, pair) in adj.ring(a).iter().enumerate() {
        if pair.contains(&b) {
            let r = slots.get(k).map_or(0, |&t| region[t as usize]);
            mixed |= n > 0 && r != reg;
            reg = r;
            n += 1;
        }
    }
    (n == 1 || (n == 2 && mixed)).then_some(n)
}

/// Where `pick` puts a candidate. A trait, not a closure: its method is inlined at each of
/// `pick`'s five sites (a closure was not, and cost a call per candidate).
trait Sink {
    fn take(&mut self, c: Candidate);
}

impl Sink for Vec<Candidate> {
    #[inline(always)]
    fn take(&mut self, c: Candidate) {
        self.push(c);
    }
}

/// Every edge the kinds let collapse, once: an interior edge (two triangles) from the
/// direction with the lower vertex first; a border edge of one triangle as it comes.
#[inline(always)]
fn pick(tris: &[[u32; 3]], region: &[u32], kind: &[u8], adj: &Adjacency, sink: &mut impl Sink) {
    for tri in tris {
        let k = tri.map(|v| kind[v as usize]);
        if k == [MANIFOLD; 3] {
            // Most triangles: three interior edges, each taken from its lower end. Written out,
            // not a loop over `e`: LLVM kept that loop (wasm32 and x86-64 alike), so the
            // corners went to the stack and were read back by index, and in WASM V8 checked for
            // an interrupt on every edge.
            let [x, y, z] = *tri;
            interior(x, y, sink);
            interior(y, z, sink);
            interior(z, x, sink);
            continue;
        }
        mixed(*tri, k, region, adj, sink);
    }
}

/// The edges of a triangle with a corner that is not manifold (borders, locked vertices).
/// Out of line: indexed by edge, its corners live in memory, and inlined that kept the
/// manifold triangles' corners there too (a store and a reload a triangle).
#[inline(never)]
fn mixed(tri: [u32; 3], k: [u8; 3], region: &[u32], adj: &Adjacency, sink: &mut impl Sink) {
    for e in 0..3 {
        let (a, b) = (tri[e], tri[(e + 1) % 3]);
        let (ka, kb) = (k[e], k[(e + 1) % 3]);
        if ka == LOCKED && kb == LOCKED {
            continue;
        }
        if ka == MANIFOLD || kb == MANIFOLD {
            // A manifold vertex's edges all have two triangles: each seen twice.
            if a > b {
                continue;
            }
            let c = match (ka, kb) {
                (MANIFOLD, MANIFOLD) => Candidate { from: a, to: b, err: 0.0, way: Way::Placed },
                (MANIFOLD, _) => Candidate { from: a, to: b, err: 0.0, way: Way::Onto },
                _ => Candidate { from: b, to: a, err: 0.0, way: Way::Onto },
            };
            sink.take(c);
            continue;
        }
        // Border or locked ends: only along a border edge.
        match border_edge(adj, region, a, b) {
            Some(2) if a > b => continue,
            Some(_) => {}
            None => continue,
        }
        let c = match (ka, kb) {
            (BORDER, BORDER) => Candidate { from: a, to: b, err: 0.0, way: Way::Either },
            (BORDER, _) => Candidate { from: a, to: b, err: 0.0, way: Way::Onto },
            _ => Candidate { from: b, to: a, err: 0.0, way: Way::Onto },
        };
        sink.take(c);
    }
}

/// The interior edge `a`–`b` of a triangle of manifold corners, if `a` is its lower end (the
/// other triangle of the edge has it the other way round).
#[inline(always)]
fn interior(a: u32, b: u32, sink: &mut impl Sink) {
    if a < b {
        sink.take(Candidate { from: a, to: b, err: 0.0, way: Way::Placed });
    }
}

/// Where `c` puts `to`: for `Placed`, the merged quadric's minimiser when it is cheaper than
/// `to`'s own position (and then `true`), else `to`'s position.
#[inline]
pub(super) fn placement(c: &Candidate, pos: &[Vec3], quad: &[Quadric]) -> (Vec3, bool) {
    let pb = pos[c.to as usize];
    if c.way == Way::Placed {
        let q = quad[c.from as usize].sum(&quad[c.to as usize]);
        if let Some(p) = q.minimize((pos[c.from as usize] + pb) * 0.5) {
            if q.eval(p) < q.eval(pb) {
                return (p, true);
            }
        }
    }
    (pb, false)
}

/// One pass's candidates (`pick`) into `out`, each with its error as it is picked (`ranked`),
/// and `hist` the count of each bin of `sort`: one walk of the index buffer where picking,
/// ranking and counting were three walks (two of them over the candidates).
#[allow(clippy::too_many_arguments)]
#[inline(never)]
pub(super) fn pick_ranked(
    out: &mut Vec<Candidate>,
    hist: &mut [u32; BINS],
    tris: &[[u32; 3]],
    region: &[u32],
    kind: &[u8],
    adj: &Adjacency,
    pos: &[Vec3],
    quad: &[Quadric],
    attr: Option<&AttributeCost<f32>>,
    own: &[[f32; 2]],
) {
    out.clear();
    hist.fill(0);
    // The per-vertex arrays at one length (they have it): then a corner's `kind` check
    // bounds its `pos`, `own` and `quad` reads too, and the compiler drops their checks.
    let n = kind.len().min(pos.len()).min(own.len()).min(quad.len());
    let (kind, pos, own, quad) = (&kind[..n], &pos[..n], &own[..n], &quad[..n]);
    let cx = (tris, region, kind, adj, pos, own);
    // A vertex's quadric at a point, with its attribute error there when weighed; one
    // monomorphic loop each (one closure with the match inside was not inlined: +35% time).
    match attr {
        None => pick_ranked_with(out, hist, cx, |v, p| quad[v].eval(p)),
        Some(a) => pick_ranked_with(out, hist, cx, |v, p| quad[v].eval(p) + a.error(v as u32, p.to_array())),
    }
}

type PickInput<'a> = (&'a [[u32; 3]], &'a [u32], &'a [u8], &'a Adjacency, &'a [Vec3], &'a [[f32; 2]]);

/// `pick`'s candidates ranked, counted into `hist` and kept in `out`.
struct Ranker<'a, F> {
    out: &'a mut Vec<Candidate>,
    hist: &'a mut [u32; BINS],
    pos: &'a [Vec3],
    own: &'a [[f32; 2]],
    at: F,
}

impl<F: Fn(usize, Vec3) -> f32> Sink for Ranker<'_, F> {
    #[inline(always)]
    fn take(&mut self, c: Candidate) {
        let c = ranked(c, self.pos, self.own, &self.at);
        self.hist[key(&c)] += 1;
        self.out.push(c);
    }
}

#[inline(always)]
fn pick_ranked_with(
    out: &mut Vec<Candidate>,
    hist: &mut [u32; BINS],
    (tris, region, kind, adj, pos, own): PickInput,
    at: impl Fn(usize, Vec3) -> f32,
) {
    pick(tris, region, kind, adj, &mut Ranker { out, hist, pos, own, at });
}

/// `v`'s own error at its position over its weight, and the inverse of its weight (0 without
/// weight), side by side, so a way costs one evaluation and a product (a division per way was
/// a tenth of the rank).
#[inline(always)]
pub(super) fn own(v: usize, pos: &[Vec3], quad: &[Quadric], attr: Option<&AttributeCost<f32>>) -> [f32; 2] {
    let q = &quad[v];
    let inv = if q.w > 0.0 { 1.0 / q.w } else { 0.0 };
    let at = q.eval(pos[v]) + attr.map_or(0.0, |a| a.error(v as u32, pos[v].to_array()));
    [at * inv, inv]
}

/// `c` with its error with `to` kept where it is: `from`'s quadric there and `to`'s at its
/// own position, each over its own weight (mean squared distances to each side's planes), and
/// for `Either` and `Placed` the cheaper way round. (Placement is left to the collapse: far
/// fewer are made than ranked, and the minimiser only lowers an error the order already
/// accepted.) `own` is each vertex's [`own`] entry, kept by the collapses: a vertex's own error
/// changes only when something collapses into it (recomputing all of them every pass was a
/// fifth of the rank on fandisk).
#[inline(always)]
fn ranked(mut c: Candidate, pos: &[Vec3], own: &[[f32; 2]], at: &impl Fn(usize, Vec3) -> f32) -> Candidate {
    let (f, t) = (c.from as usize, c.to as usize);
    let (of, ot) = (own[f], own[t]);
    let onto = at(f, pos[t]) * of[1] + ot[0];
    if c.way == Way::Onto {
        c.err = onto;
        return c;
    }
    let back = at(t, pos[f]) * ot[1] + of[0];
    if back < onto {
        std::mem::swap(&mut c.from, &mut c.to);
        c.err = back;
    } else {
        c.err = onto;
    }
    if c.way == Way::Either {
        c.way = Way::Onto;
    }
    c
}

/// Bins of the counting sort: the error's top 12 bits after the sign (8 of exponent, 4 of
/// mantissa), errors at or above 2^32 in the last bin.
pub(super) const BINS: usize = 2048 + 512;

#[inline(always)]
fn key(c: &Candidate) -> usize {
    ((c.err.to_bits() << 1) >> 20).min(BINS as u32 - 1) as usize
}

/// `sorted`: `cands` by rising error (to 4 bits of mantissa; stable within a bin), `hist` the
/// count of each bin (`pick_ranked`'s; left as the bins' ends). A copy, not an index order:
/// the pass then reads its candidates in sequence instead of one cache miss each.
#[inline(never)]
pub(super) fn sort(sorted: &mut Vec<Candidate>, cands: &[Candidate], hist: &mut [u32; BINS]) {
    let mut acc = 0;
    for h in hist.iter_mut() {
        let n = *h;
        *h = acc;
        acc += n;
    }
    // Every slot is written below: only grown, never refilled (a pass has fewer than the last).
    sized(sorted, cands.len(), Candidate { from: 0, to: 0, err: 0.0, way: Way::Onto });
    for c in cands {
        let k = key(c);
        sorted[hist[k] as usize] = *c;
        hist[k] += 1;
    }
}

/// `v` at length `n`, growing with `fill`, else truncated: for arrays a pass overwrites whole
/// (clearing and refilling them was a memset per pass). Past its capacity a new array: of a
/// zero `fill`, fresh zeroed pages where a resize wrote every entry (the first adjacency's
/// 3.6 MB on armadillo-100k).
#[inline]
pub(super) fn sized<T: Copy>(v: &mut Vec<T>, n: usize, fill: T) {
    if v.capacity() < n {
        *v = vec![fill; n];
    } else if v.len() < n {
        v.resize(n, fill);
    } else {
        v.truncate(n);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_sort_orders_by_error_and_keeps_ties_in_order() {
        let c = |err| Candidate { from: 0, to: 1, err, way: Way::Onto };
        let mut cands = vec![c(3.0), c(0.0), c(1e-9), c(2.0), c(1e-9), c(f32::MAX), c(0.5)];
        cands[4].from = 7;
        let mut sorted = Vec::new();
        let mut hist = [0; BINS];
        cands.iter().for_each(|c| hist[key(c)] += 1);
        sort(&mut sorted, &cands, &mut hist);
        let want: Vec<Candidate> = [1, 2, 4, 6, 3, 0, 5].iter().map(|&i| cands[i]).collect();
        assert_eq!(sorted, want);
    }

    #[test]
    fn picks_each_edge_once_and_only_along_borders_between_border_vertices() {
        // A square of two triangles plus its centre fan: 0..4 corners, 4 the centre.
        let pos = vec![Vec3::new(0.0, 0.0, 0.0), Vec3::X, Vec3::new(1.0, 1.0, 0.0), Vec3::Y, Vec3::new(0.5, 0.5, 0.0)];
        let tris = vec![[0, 1, 4], [1, 2, 4], [2, 3, 4], [3, 0, 4]];
        let region = vec![0; 4];
        let mut adj = Adjacency::default();
        adj.rebuild(5, &tris, true);
        let kind = vec![BORDER, BORDER, BORDER, BORDER, MANIFOLD];
        let mut out = Vec::new();
        pick(&tris, &region, &kind, &adj, &mut out);
        // Four boundary edges (either way) and four spokes (the centre goes onto a corner).
        assert_eq!(out.len(), 8);
        assert_eq!(out.iter().filter(|c| c.way == Way::Either).count(), 4);
        assert!(out.iter().filter(|c| c.way == Way::Onto).all(|c| c.from == 4));
        let quad = super::super::kinds::face_quadrics(&pos, &tris);
        let own: Vec<[f32; 2]> = (0..pos.len()).map(|v| own(v, &pos, &quad, None)).collect();
        let mut hist = [0; BINS];
        let mut ranked = Vec::new();
        pick_ranked(&mut ranked, &mut hist, &tris, &region, &kind, &adj, &pos, &quad, None, &own);
        assert_eq!(ranked.len(), 8);
        assert!(ranked.iter().all(|c| c.way == Way::Onto && c.err == 0.0), "flat: every collapse is free");
        assert_eq!(hist[0], 8, "every one counted in the lowest bin");
    }
}
