//! Bounding volume test tree: both SAH trees descended together.
//!
//! The traversal runs in A's frame. A stack item is a pair (node of A, node of B) whose boxes
//! overlap, with B's box already mapped into A's frame (so each B box is mapped once, when its
//! pair is made, however deep A is then descended). Rule: **descend the larger** — the node
//! with the larger half-area (A's box vs B's mapped box) is split, a leaf never is; a child pair
//! is pushed only if its boxes overlap. At two leaves, each of B's triangles is mapped into A's
//! frame and culled against A's leaf box, then each (A triangle, B triangle) pair against each
//! other's boxes, and only the survivors reach the exact test (in the world frame, see
//! `collide`). The stack is a fixed array (tree depth is bounded by `bvh::MAX_DEPTH`), so a
//! descent allocates nothing but its output; the query cuts the tree into independent tasks
//! first (see [`collide`]).

use super::predicates::triangles_intersect_f32;
use super::{widen, CollideStats, Collision, Frames};
use crate::bvh::{Bvh, Node, MAX_DEPTH, MAX_LEAF};
use crate::mesh::Mesh;
use crate::par;
use glam::{DMat4, Vec3, Vec3A};
use std::mem::MaybeUninit;

const STACK: usize = 2 * MAX_DEPTH + 8;
/// Entries of the per-query cache of B's world triangles.
const CACHE: usize = 256;
const _: () = assert!((1u64 << 32).is_multiple_of(CACHE as u64));

#[derive(Clone, Copy)]
struct Item {
    /// B's node box in A's frame.
    bmin: Vec3A,
    bmax: Vec3A,
    a: u32,
    b: u32,
}

/// Closed boxes overlap (touching counts), in SIMD lanes.
#[inline(always)]
fn overlap(amin: Vec3A, amax: Vec3A, bmin: Vec3A, bmax: Vec3A) -> bool {
    (amin.cmple(bmax) & bmin.cmple(amax)).all()
}

#[inline(always)]
fn half_area(min: Vec3A, max: Vec3A) -> f32 {
    let s = max - min;
    s.x * s.y + s.y * s.z + s.z * s.x
}

#[inline(always)]
fn node_box(n: &Node) -> (Vec3A, Vec3A) {
    (n.min.into(), n.max.into())
}

#[inline(always)]
fn tri_box(t: &[Vec3; 3]) -> (Vec3A, Vec3A) {
    let (p0, p1, p2) = (Vec3A::from(t[0]), Vec3A::from(t[1]), Vec3A::from(t[2]));
    (p0.min(p1).min(p2), p0.max(p1).max(p2))
}

/// Pairs of the test tree expanded before the descent is shared out: enough tasks for 16
/// threads several times over, few enough that expanding them costs nothing against a query.
const FRONTIER: usize = 64;

/// What every task of one query reads.
struct Query<'a> {
    na: &'a [Node],
    nb: &'a [Node],
    frames: Frames,
    ca: &'a [[Vec3; 3]],
    cb: &'a [[Vec3; 3]],
    ida: &'a [u32],
    idb: &'a [u32],
}

/// One task's scratch and output.
struct Local {
    /// World corners of B's triangles, cached by leaf slot (direct-mapped): a B triangle meets
    /// many A leaves in a row, and its world corners cost three f64 affine maps (rounded to
    /// f32, as the exact test sees them: see `collide::world_point`). Keys are kept apart from
    /// the corners, and corners stay unwritten until first use: each of the 64 tasks makes its
    /// own cache, and filling 256 (key, corners) pairs one by one was 256 `memory.copy` calls
    /// per task in WASM (16k per query), plus a 20 KB move.
    keys: [u32; CACHE],
    /// Written whenever its key is set ([`Local::world_b`]).
    corners: [MaybeUninit<[Vec3A; 3]>; CACHE],
    /// A leaf's triangle boxes, computed once per leaf pair.
    boxes_a: [(Vec3A, Vec3A); MAX_LEAF],
    pairs: Vec<[u32; 2]>,
    stats: CollideStats,
}

impl Local {
    fn new() -> Local {
        Local {
            // A key no slot of its entry can have: slot sb lives at sb % CACHE, and CACHE
            // divides 2^32, so `sb as u32` keeps that residue and never equals k + 1.
            keys: std::array::from_fn(|k| k as u32 + 1),
            corners: [MaybeUninit::uninit(); CACHE],
            boxes_a: [(Vec3A::ZERO, Vec3A::ZERO); MAX_LEAF],
            pairs: Vec::new(),
            stats: CollideStats::default(),
        }
    }
}

impl Local {
    /// B's triangle at leaf slot `sb` in the world frame, from the cache or mapped now.
    #[inline(always)]
    fn world_b(&mut self, frames: &Frames, sb: usize, tb: &[Vec3; 3]) -> [Vec3A; 3] {
        let k = sb % CACHE;
        if self.keys[k] != sb as u32 {
            self.corners[k] = MaybeUninit::new(frames.world_b(tb));
            self.keys[k] = sb as u32;
        }
        // SAFETY: a key starts as no slot's (`Local::new`) and is set only after its corners
        // are written.
        unsafe { self.corners[k].assume_init() }
    }
}

impl Query<'_> {
    /// The child pairs of an inner pair whose boxes overlap (B's mapped into A's frame),
    /// second child first (so a stack pops the first).
    #[inline(always)]
    fn split(&self, it: Item, box_tests: &mut u64, mut push: impl FnMut(Item)) {
        let x: &Node = &self.na[it.a as usize];
        let y: &Node = &self.nb[it.b as usize];
        let (xmin, xmax) = node_box(x);
        let split_a = y.is_leaf() || (!x.is_leaf() && half_area(xmin, xmax) >= half_area(it.bmin, it.bmax));
        if split_a {
            let l = x.index as usize;
            for c in [l + 1, l] {
                let (cmin, cmax) = node_box(&self.na[c]);
                *box_tests += 1;
                if overlap(cmin, cmax, it.bmin, it.bmax) {
                    push(Item { a: c as u32, ..it });
                }
            }
        } else {
            let l = y.index as usize;
            for c in [l + 1, l] {
                let (cmin, cmax) = node_box(&self.nb[c]);
                let (bmin, bmax) = self.frames.map_box_simd(cmin, cmax);
                *box_tests += 1;
                if overlap(xmin, xmax, bmin, bmax) {
                    push(Item { bmin, bmax, a: it.a, b: c as u32 });
                }
            }
        }
    }

    #[inline(always)]
    fn is_leaf_pair(&self, it: &Item) -> bool {
        self.na[it.a as usize].is_leaf() && self.nb[it.b as usize].is_leaf()
    }

    /// Two leaves: B's triangles culled against A's leaf box, then each pair against each
    /// other's boxes, the survivors to the exact test.
    #[inline(always)]
    fn leaves(&self, it: Item, l: &mut Local) {
        let x: &Node = &self.na[it.a as usize];
        let y: &Node = &self.nb[it.b as usize];
        let (xmin, xmax) = node_box(x);
        let ra = x.tri_range();
        for (k, sa) in ra.clone().enumerate() {
            l.boxes_a[k] = tri_box(&self.ca[sa]);
        }
        for sb in y.tri_range() {
            let tb = &self.cb[sb];
            let (bmin, bmax) = self.frames.map_triangle_box(tb);
            l.stats.triangle_box_tests += 1;
            if !overlap(xmin, xmax, bmin, bmax) {
                continue;
            }
            let mut wb: Option<[Vec3A; 3]> = None;
            for (k, sa) in ra.clone().enumerate() {
                let (amin, amax) = l.boxes_a[k];
                l.stats.triangle_box_tests += 1;
                if !overlap(amin, amax, bmin, bmax) {
                    continue;
                }
                l.stats.exact_tests += 1;
                let wb = match wb {
                    Some(w) => w,
                    None => *wb.insert(l.world_b(&self.frames, sb, tb)),
                };
                let wa = self.frames.world_a(&self.ca[sa]);
                if triangles_intersect_f32(&widen(&wa), &widen(&wb)) {
                    l.pairs.push([self.ida[sa], self.idb[sb]]);
                }
            }
        }
    }

    /// Depth first from `seed` (an overlapping pair) with a fixed stack.
    fn descend(&self, seed: Item, l: &mut Local) {
        let mut stack = [seed; STACK];
        let mut sp = 1usize;
        let mut box_tests = 0u64;
        while sp > 0 {
            sp -= 1;
            let it = stack[sp];
            if self.is_leaf_pair(&it) {
                self.leaves(it, l);
            } else {
                self.split(it, &mut box_tests, |c| {
                    stack[sp] = c;
                    sp += 1;
                });
            }
        }
        l.stats.box_tests += box_tests;
    }
}

/// All intersecting triangle pairs of A (posed by `pose_a`) and B (posed by `pose_b`).
///
/// The test tree is expanded breadth first to about [`FRONTIER`] pairs, and each is descended
/// by its own task (`par::map`, in parallel with the `threads` feature). The tasks meet the same
/// node pairs as one depth-first descent would, so the counters are the same, and the pairs
/// are sorted at the end: the result does not depend on how the tasks ran.
pub fn collide(a: &Mesh, bvh_a: &Bvh, pose_a: DMat4, b: &Mesh, bvh_b: &Bvh, pose_b: DMat4) -> Collision {
    debug_assert_eq!(a.triangles().len(), bvh_a.tri_ids().len());
    debug_assert_eq!(b.triangles().len(), bvh_b.tri_ids().len());
    let mut stats = CollideStats::default();
    let (na, nb) = (bvh_a.nodes(), bvh_b.nodes());
    if na.is_empty() || nb.is_empty() {
        return Collision::finish(Vec::new(), stats);
    }
    let frames = Frames::new(pose_a, pose_b, &bvh_a.root_box(), &bvh_b.root_box());
    let (ca, cb, ida, idb) = (bvh_a.leaf_corners(), bvh_b.leaf_corners(), bvh_a.tri_ids(), bvh_b.tri_ids());
    let q = Query { na, nb, frames, ca, cb, ida, idb };

    let (rmin, rmax) = node_box(&nb[0]);
    let (root_min, root_max) = q.frames.map_box_simd(rmin, rmax);
    stats.box_tests += 1;
    let (amin, amax) = node_box(&na[0]);
    if !overlap(amin, amax, root_min, root_max) {
        return Collision::finish(Vec::new(), stats);
    }
    let mut frontier = vec![Item { bmin: root_min, bmax: root_max, a: 0, b: 0 }];
    let mut next = Vec::with_capacity(2 * FRONTIER);
    while frontier.len() < FRONTIER && frontier.iter().any(|it| !q.is_leaf_pair(it)) {
        next.clear();
        for &it in &frontier {
            if q.is_leaf_pair(&it) {
                next.push(it);
            } else {
                q.split(it, &mut stats.box_tests, |c| next.push(c));
            }
        }
        std::mem::swap(&mut frontier, &mut next);
    }
    // A task hands back only its output: its scratch (~20 KB, the cache) stays on its stack.
    // Returning the whole `Local` made the results one 1.3 MB block (64 tasks) per query
    // whatever the meshes, and a block that large, made and freed again at every collide,
    // sometimes found the heap's free space cut by smaller blocks and grew the WASM memory by
    // 21 pages long after the first query (issue 16, tests/memory.spec.ts).
    let done = par::map(frontier, |seed| {
        let mut l = Local::new();
        q.descend(seed, &mut l);
        (l.pairs, l.stats)
    });
    let mut pairs = Vec::with_capacity(done.iter().map(|(p, _)| p.len()).sum());
    for (p, s) in done {
        pairs.extend_from_slice(&p);
        stats.box_tests += s.box_tests;
        stats.triangle_box_tests += s.triangle_box_tests;
        stats.exact_tests += s.exact_tests;
    }
    Collision::finish(pairs, stats)
}
