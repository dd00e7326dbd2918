//! Self-intersections: every pair of one mesh's triangles that intersect, exactly.
//!
//! # The rule
//! Triangles are closed point sets (edges and vertices included), as in `predicates`. For two
//! distinct triangles T and U (by id) let K be the vertex **indices** both use and C the convex
//! hull of K's positions (nothing, a point, or a segment). The pair is reported iff **T and U
//! have a common point outside C**:
//! - |K| = 0: any common point, touching included (the collide rule: a vertex of one on the
//!   other's face, an edge lying on the other, coplanar overlap);
//! - |K| = 1 (a shared vertex v): a common point other than v. Neighbours around a vertex that
//!   only meet at it are skipped; a fan folded onto itself, an edge of one lying on the other's
//!   face, or one piercing the other is reported;
//! - |K| = 2 (a shared edge vw): a common point off the segment vw. Neighbours hinged on their
//!   edge are skipped at any dihedral angle but one: coplanar and folded onto the same side
//!   (they overlap in area), which is reported;
//! - |K| = 3 (the same three vertices: a duplicate face, in either orientation): reported,
//!   always — it shares a face, not a vertex or an edge;
//! - a zero-area triangle is the segment or point its corners span (a collapsed one, with a
//!   repeated index, uses its distinct indices for K): a sliver lying along its neighbour's edge
//!   is skipped, one sticking out beyond the shared part across another triangle is reported;
//! - sharing is by index: two vertices at one position are two vertices (the loader merges
//!   identical positions, so loaded meshes never have them), so triangles meeting only there
//!   touch and are reported, as by collide.
//!
//! Every sign is exact (`orient3d_sign`, `robust::orient2d` on coordinate projections, exact
//! coordinate comparisons), so the answer is the true one for the stored coordinates.
//!
//! # Deciding a pair
//! C lies in both triangles and T ∩ U is convex, so T ∩ U has a point outside C iff one of its
//! extreme points is outside C, and every extreme point lies on an edge of T or of U. So
//! [`pair_intersects_general`] splits each edge e of either triangle into its pieces outside C:
//! a closed piece apart from C meets the other triangle or not (`segment_triangle`); a piece
//! (z, r] starting at a shared corner z meets it iff the direction r − z enters the other
//! triangle at z (its tangent cone there: a wedge, a ray, a line or nothing). The fast path for
//! two proper triangles is the same construction with cheap exact rejections in front:
//! - shared vertex v (T = v a b, U = v c d): c and d strictly on one side of T's plane (or a and
//!   b of U's) puts U∖{v} off T: skipped after two orient3d — almost every fan pair;
//! - shared edge vw (T = v w a, U = v w b): `orient3d(v, w, a, b) ≠ 0` (not coplanar) skips;
//!   coplanar pairs are reported iff a and b are strictly on the same side of vw.
//!
//! Most neighbour pairs never get that far: [`embedded_fans`] certifies, per vertex, that its
//! whole fan is embedded around it, and every pair sharing a certified vertex is skipped. A fan
//! is certified when its triangles, ordered around v (one cycle, or one chain at a boundary),
//! all keep one non-zero orientation in one coordinate projection and their directions from v
//! wind once (a chain: less than once) around it. Then the projection is one-to-one on each
//! triangle and the projected triangles lie in sectors around v that meet only along the
//! shared edges, so two of the fan's triangles meet only in what they share. All of it is
//! `orient2d` on stored coordinates: flat CAD fans cost no orient3d at all.
//!
//! # Traversal
//! The SAH tree against itself: a node pair (i, i) pushes its children's two self pairs and,
//! when their boxes overlap, the pair (left, right); a pair of distinct nodes descends the
//! larger, as `bvtt`. Each unordered leaf pair is met once (at its lowest common ancestor), so
//! no pair is tested twice and nothing is deduplicated. Subtrees of up to 16 triangles are
//! walked as one leaf (their slots are one contiguous range of the tree's leaf order), where
//! one triangle's box is tested against four others at once (`Vec4`: SSE2 natively, simd128
//! in WASM); a pair whose boxes overlap is then skipped if it shares a certified vertex, and
//! only the rest reach a predicate: the neighbour rule, or the exact triangle test.

//!
//! The fan certification is in `self_fans`, the pair decision in `self_pair`.

pub use super::self_fans::embedded_fans;
use super::self_pair::{d3, decide};
pub use super::self_pair::{pair_intersects, pair_intersects_general};
use crate::bvh::{Bvh, Node};
use crate::mesh::Mesh;
use glam::{Vec3, Vec4};
use serde::Serialize;
use tsify_next::Tsify;

/// What a self-intersection query found, and how much work it did.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct SelfIntersections {
    /// `[a, b]` triangle ids with `a < b`, sorted, no duplicates.
    pub pairs: Vec<[u32; 2]>,
    pub stats: SelfStats,
}

#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Tsify)]
#[serde(rename_all = "camelCase")]
#[tsify(missing_as_null)]
pub struct SelfStats {
    /// Node pairs whose boxes were compared.
    pub box_tests: u32,
    /// Triangle-box comparisons at the leaves.
    pub triangle_box_tests: u32,
    /// Pairs sharing a vertex whose fan is certified embedded: skipped without a predicate.
    pub fan_skips: u32,
    /// Other pairs sharing a vertex or an edge, decided by the neighbour rule.
    pub neighbour_pairs: u32,
    /// Pairs sharing nothing, given to the exact triangle–triangle test.
    pub exact_tests: u32,
}

#[inline(always)]
fn overlap(amin: Vec3, amax: Vec3, bmin: Vec3, bmax: Vec3) -> bool {
    amin.x <= bmax.x && bmin.x <= amax.x && amin.y <= bmax.y && bmin.y <= amax.y && amin.z <= bmax.z && bmin.z <= amax.z
}

/// Some entry of `a` is an entry of `b` (no early exit: nine compares, one branch).
#[inline(always)]
fn meet(a: &[u32; 3], b: &[u32; 3]) -> bool {
    let m = |x: u32| (x == b[0]) | (x == b[1]) | (x == b[2]);
    m(a[0]) | m(a[1]) | m(a[2])
}

/// Bit i: `meet(a, &b[i])`, for the first four of `b`, with no branch.
#[inline(always)]
fn meet4(a: &[u32; 3], b: &[[u32; 3]]) -> u32 {
    let b = &b[..4];
    (meet(a, &b[0]) as u32) | (meet(a, &b[1]) as u32) << 1 | (meet(a, &b[2]) as u32) << 2 | (meet(a, &b[3]) as u32) << 3
}

#[inline(always)]
fn half_area(min: Vec3, max: Vec3) -> f32 {
    let s = max - min;
    s.x * s.y + s.y * s.z + s.z * s.x
}

/// Every self-intersecting pair of `mesh` (the module's rule), through its tree.
pub fn self_intersections(mesh: &Mesh, bvh: &Bvh) -> SelfIntersections {
    self_intersections_prepared(bvh, &SelfPrep::new(mesh, bvh))
}

/// Subtrees of at most this many triangles are walked as one leaf: the four-wide box test
/// makes a leaf's triangles cheaper to scan than more node pairs (measured: 4 → 16 saves 6%
/// of the instructions on armadillo-100k, 32 gains nothing more).
const LEAF_MAX: usize = 16;

/// A node of the walk: the tree's node with small subtrees collapsed into one leaf (`count`
/// slots from `first`); inner nodes (`count == 0`) have their children at `first`, `first + 1`.
#[derive(Debug, Clone, Copy)]
struct WalkNode {
    min: Vec3,
    first: u32,
    max: Vec3,
    count: u32,
}

/// Branch-free box overlap (closed boxes).
#[inline(always)]
fn overlap_nb(amin: Vec3, amax: Vec3, bmin: Vec3, bmax: Vec3) -> bool {
    (amin.x <= bmax.x)
        & (bmin.x <= amax.x)
        & (amin.y <= bmax.y)
        & (bmin.y <= amax.y)
        & (amin.z <= bmax.z)
        & (bmin.z <= amax.z)
}

/// What the leaf loops read per slot, in leaf order.
struct Slots<'a> {
    ids: &'a [u32],
    corners: &'a [[Vec3; 3]],
    boxes: &'a [[Vec3; 2]],
    rows: &'a [Vec<f32>; 6],
    idx: &'a [[u32; 3]],
    cert: &'a [[u32; 3]],
}

/// Local tallies (kept in registers by the hot loops, added to the stats once).
#[derive(Default)]
struct Tally {
    tri_box: u32,
    skips: u32,
}

impl Slots<'_> {
    fn rows_of(boxes: &[[Vec3; 2]]) -> [Vec<f32>; 6] {
        std::array::from_fn(|r| {
            let (side, k) = (r / 3, r % 3);
            let pad = if side == 0 { f32::INFINITY } else { f32::NEG_INFINITY };
            boxes.iter().map(|b| b[side][k]).chain([pad; 3]).collect()
        })
    }

    /// Bit i: slot t + i's box overlaps [amin, amax] (four at once).
    #[inline(always)]
    fn overlap4(&self, t: usize, amin: Vec4, amax: Vec4) -> u32 {
        let r = |k: usize| Vec4::from_slice(&self.rows[k][t..t + 4]);
        let x = r(0).cmple(Vec4::splat(amax.x)) & r(3).cmpge(Vec4::splat(amin.x));
        let y = r(1).cmple(Vec4::splat(amax.y)) & r(4).cmpge(Vec4::splat(amin.y));
        let z = r(2).cmple(Vec4::splat(amax.z)) & r(5).cmpge(Vec4::splat(amin.z));
        (x & y & z).bitmask()
    }

    /// Slot `s` against slots `ts`.
    #[inline(always)]
    fn one_against(&self, s: usize, ts: std::ops::Range<usize>, tally: &mut Tally, out: &mut Found) {
        let [amin, amax] = self.boxes[s];
        let (amin, amax) = (amin.extend(0.0), amax.extend(0.0));
        let cs = self.cert[s];
        let mut t = ts.start;
        while t < ts.end {
            let left = ts.end - t;
            let mut m = self.overlap4(t, amin, amax) & (0xf >> (4 - left.min(4)));
            tally.tri_box += left.min(4) as u32;
            // Neighbours through a certified vertex, four at once and with no branch: almost
            // every overlapping pair is one, so a branch per pair (or per group) mispredicts.
            let skip = m & meet4(&cs, &self.idx[t..t + 4]);
            tally.skips += skip.count_ones();
            m &= !skip;
            while m != 0 {
                let u = t + m.trailing_zeros() as usize;
                m &= m - 1;
                self.decide_slots(s, u, out);
            }
            t += 4;
        }
    }

    /// The rare path, out of line so the loops above stay small.
    #[inline(never)]
    fn decide_slots(&self, s: usize, t: usize, out: &mut Found) {
        if decide(&self.idx[s], &self.corners[s], &self.idx[t], &self.corners[t], &mut out.stats) {
            let (a, b) = (self.ids[s], self.ids[t]);
            out.pairs.push(if a < b { [a, b] } else { [b, a] });
        }
    }
}

/// One leaf's triangles that reach another leaf's box, gathered (at most [`LEAF_MAX`]): their
/// slots, their boxes as six padded rows for the four-wide test, and their joint box.
struct Near {
    slot: [u32; LEAF_MAX],
    idx: [[u32; 3]; LEAF_MAX + 3],
    rows: [[f32; LEAF_MAX + 3]; 6],
    n: usize,
    min: Vec3,
    max: Vec3,
}

impl Default for Near {
    fn default() -> Near {
        Near {
            slot: [0; LEAF_MAX],
            idx: [[0; 3]; LEAF_MAX + 3],
            rows: [[0.0; LEAF_MAX + 3]; 6],
            n: 0,
            min: Vec3::ZERO,
            max: Vec3::ZERO,
        }
    }
}

impl Near {
    /// Gathers the slots `ts` (at most `LEAF_MAX`) whose boxes overlap [bmin, bmax]; false when
    /// none does.
    #[inline(always)]
    fn gather(&mut self, slots: &Slots, ts: std::ops::Range<usize>, bmin: Vec4, bmax: Vec4, tally: &mut Tally) -> bool {
        let mut n = 0;
        let (mut lo, mut hi) = (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY));
        let mut t = ts.start;
        while t < ts.end {
            let left = ts.end - t;
            let mut m = slots.overlap4(t, bmin, bmax);
            if left < 4 {
                m &= (1 << left) - 1;
            }
            tally.tri_box += left.min(4) as u32;
            while m != 0 {
                let u = t + m.trailing_zeros() as usize;
                m &= m - 1;
                let [umin, umax] = slots.boxes[u];
                self.slot[n] = u as u32;
                self.idx[n] = slots.idx[u];
                for k in 0..3 {
                    self.rows[k][n] = umin[k];
                    self.rows[3 + k][n] = umax[k];
                }
                lo = lo.min(umin);
                hi = hi.max(umax);
                n += 1;
            }
            t += 4;
        }
        // Pad to a whole group of four with empty boxes.
        for i in n..n + 3 {
            for k in 0..3 {
                self.rows[k][i] = f32::INFINITY;
                self.rows[3 + k][i] = f32::NEG_INFINITY;
            }
        }
        self.n = n;
        self.min = lo;
        self.max = hi;
        n != 0
    }

    /// Slot `s` against the gathered slots.
    #[inline(always)]
    fn one_against(&self, slots: &Slots, s: usize, tally: &mut Tally, out: &mut Found) {
        let [amin, amax] = slots.boxes[s];
        let cs = slots.cert[s];
        let mut i = 0;
        while i < self.n {
            let r = |k: usize| Vec4::from_slice(&self.rows[k][i..i + 4]);
            let x = r(0).cmple(Vec4::splat(amax.x)) & r(3).cmpge(Vec4::splat(amin.x));
            let y = r(1).cmple(Vec4::splat(amax.y)) & r(4).cmpge(Vec4::splat(amin.y));
            let z = r(2).cmple(Vec4::splat(amax.z)) & r(5).cmpge(Vec4::splat(amin.z));
            let mut m = (x & y & z).bitmask();
            tally.tri_box += (self.n - i).min(4) as u32;
            let skip = m & meet4(&cs, &self.idx[i..i + 4]);
            tally.skips += skip.count_ones();
            m &= !skip;
            while m != 0 {
                let u = self.slot[i + m.trailing_zeros() as usize] as usize;
                m &= m - 1;
                slots.decide_slots(s, u, out);
            }
            i += 4;
        }
    }
}

struct Found {
    pairs: Vec<[u32; 2]>,
    stats: SelfStats,
}

/// What the walk reads besides the tree, made once per mesh and tree (the workspace caches it
/// beside the tree): a warm query allocates nothing but its answer.
#[derive(Debug)]
pub struct SelfPrep {
    /// Vertex indices in leaf order, beside the tree's corners (and three entries of padding).
    idx: Vec<[u32; 3]>,
    /// The same with every vertex whose fan is not certified replaced by a value no index
    /// has: a pair is skipped when any entry of one's `cert` is an index of the other.
    cert: Vec<[u32; 3]>,
    /// Triangle boxes in leaf order (the tree keeps corners only; the walk tests each box many
    /// times).
    boxes: Vec<[Vec3; 2]>,
    /// The boxes again as six coordinate rows (min x, y, z, max x, y, z), each padded by three
    /// empty boxes, for the four-wide test.
    rows: [Vec<f32>; 6],
    walk: Vec<WalkNode>,
}

impl SelfPrep {
    pub fn new(mesh: &Mesh, bvh: &Bvh) -> SelfPrep {
        debug_assert_eq!(mesh.triangles().len(), bvh.tri_ids().len());
        let tris = mesh.triangles();
        let embedded = embedded_fans(mesh);
        // Padded by three entries for the four-wide loads (their boxes are never hit).
        let idx: Vec<[u32; 3]> = bvh.tri_ids().iter().map(|&t| tris[t as usize]).chain([[0; 3]; 3]).collect();
        let cert =
            idx[..tris.len()].iter().map(|t| t.map(|v| if embedded[v as usize] { v } else { u32::MAX })).collect();
        let boxes: Vec<[Vec3; 2]> =
            bvh.leaf_corners().iter().map(|&[a, b, c]| [a.min(b).min(c), a.max(b).max(c)]).collect();
        let rows = Slots::rows_of(&boxes);
        let walk = walk_nodes(bvh.nodes(), LEAF_MAX as u32);
        SelfPrep { idx, cert, boxes, rows, walk }
    }

    /// Heap bytes (the cache's ledger).
    pub fn heap_bytes(&self) -> usize {
        (self.idx.len() + self.cert.len()) * 12
            + self.boxes.len() * 24
            + self.rows.iter().map(|r| r.len() * 4).sum::<usize>()
            + self.walk.len() * std::mem::size_of::<WalkNode>()
    }
}

/// [`self_intersections`] with the per-mesh part made already (`prep` from this mesh and tree).
pub fn self_intersections_prepared(bvh: &Bvh, prep: &SelfPrep) -> SelfIntersections {
    let nodes = bvh.nodes();
    let mut out = Found { pairs: Vec::new(), stats: SelfStats::default() };
    if nodes.is_empty() {
        return SelfIntersections::default();
    }
    let slots = Slots {
        ids: bvh.tri_ids(),
        corners: bvh.leaf_corners(),
        boxes: &prep.boxes,
        rows: &prep.rows,
        idx: &prep.idx,
        cert: &prep.cert,
    };
    let walk = &prep.walk;
    let mut near = Near::default();
    let mut tally = Tally::default();
    let mut box_tests = 0u32;
    let mut stack: Vec<(u32, u32)> = Vec::with_capacity(256);
    stack.push((0, 0));
    while let Some((i, j)) = stack.pop() {
        let (x, y) = (walk[i as usize], walk[j as usize]);
        if i == j {
            if x.count != 0 {
                let end = (x.first + x.count) as usize;
                for s in x.first as usize..end {
                    slots.one_against(s, s + 1..end, &mut tally, &mut out);
                }
            } else {
                let l = x.first;
                let (p, q) = (walk[l as usize], walk[l as usize + 1]);
                box_tests += 1;
                if overlap_nb(p.min, p.max, q.min, q.max) {
                    stack.push((l, l + 1));
                }
                stack.push((l + 1, l + 1));
                stack.push((l, l));
            }
            continue;
        }
        match (x.count != 0, y.count != 0) {
            (true, true) if y.count as usize <= LEAF_MAX => {
                // Only y's triangles reaching x's box can meet any of x's: gathered once, they
                // are what each of x's triangles is tested against, and their joint box is a
                // tighter cull for x's than y's box.
                let ys = y.first as usize..(y.first + y.count) as usize;
                if !near.gather(&slots, ys, x.min.extend(0.0), x.max.extend(0.0), &mut tally) {
                    continue;
                }
                for s in x.first as usize..(x.first + x.count) as usize {
                    let [amin, amax] = slots.boxes[s];
                    tally.tri_box += 1;
                    if overlap_nb(amin, amax, near.min, near.max) {
                        near.one_against(&slots, s, &mut tally, &mut out);
                    }
                }
            }
            (true, true) => {
                let ys = y.first as usize..(y.first + y.count) as usize;
                for s in x.first as usize..(x.first + x.count) as usize {
                    let [amin, amax] = slots.boxes[s];
                    tally.tri_box += 1;
                    if overlap_nb(amin, amax, y.min, y.max) {
                        slots.one_against(s, ys.clone(), &mut tally, &mut out);
                    }
                }
            }
            (x_leaf, y_leaf) => {
                // Descend the larger node (a leaf never).
                let split_x = y_leaf || (!x_leaf && half_area(x.min, x.max) >= half_area(y.min, y.max));
                let (keep, k, split) = if split_x { (j, y, x) } else { (i, x, y) };
                let l = split.first;
                for c in [l + 1, l] {
                    let n = walk[c as usize];
                    box_tests += 1;
                    if overlap_nb(n.min, n.max, k.min, k.max) {
                        stack.push((c, keep));
                    }
                }
            }
        }
    }
    let mut stats = out.stats;
    stats.box_tests = box_tests;
    stats.triangle_box_tests = tally.tri_box;
    stats.fan_skips = tally.skips;
    let mut pairs = out.pairs;
    pairs.sort_unstable();
    SelfIntersections { pairs, stats }
}

/// The tree's nodes for the walk, subtrees of at most `leaf_max` slots as one leaf. Each
/// subtree's slots are one range (the build partitions in place), filled bottom-up: children
/// follow their parent.
fn walk_nodes(nodes: &[Node], leaf_max: u32) -> Vec<WalkNode> {
    let mut range: Vec<(u32, u32)> = nodes.iter().map(|n| (n.index, n.count)).collect();
    for i in (0..nodes.len()).rev() {
        if !nodes[i].is_leaf() {
            let l = nodes[i].index as usize;
            range[i] = (range[l].0, range[l].1 + range[l + 1].1);
        }
    }
    nodes
        .iter()
        .zip(&range)
        .map(|(n, &(first, count))| {
            if n.is_leaf() || count <= leaf_max {
                WalkNode { min: n.min, first, max: n.max, count }
            } else {
                WalkNode { min: n.min, first: n.index, max: n.max, count: 0 }
            }
        })
        .collect()
}

/// Every pair of `mesh`'s triangles by [`pair_intersects_general`], with no tree and no fast
/// path: the reference [`self_intersections`] is tested against (O(n²) box tests).
pub fn brute_force_self(mesh: &Mesh) -> SelfIntersections {
    let n = mesh.triangles().len();
    let corners: Vec<[Vec3; 3]> = (0..n).map(|t| mesh.corners(t)).collect();
    let boxes: Vec<(Vec3, Vec3)> =
        corners.iter().map(|c| (c[0].min(c[1]).min(c[2]), c[0].max(c[1]).max(c[2]))).collect();
    let tris = mesh.triangles();
    let mut stats = SelfStats::default();
    let mut pairs = Vec::new();
    for s in 0..n {
        for t in s + 1..n {
            // Disjoint boxes: disjoint triangles, whatever they share.
            if !overlap(boxes[s].0, boxes[s].1, boxes[t].0, boxes[t].1) {
                continue;
            }
            stats.exact_tests += 1;
            if pair_intersects_general(&tris[s], &d3(&corners[s]), &tris[t], &d3(&corners[t])) {
                pairs.push([s as u32, t as u32]);
            }
        }
    }
    SelfIntersections { pairs, stats }
}
