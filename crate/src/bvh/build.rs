//! The build: a Morton top, SAH subtrees, SIMD boxes (`Vec3A`: simd128 in WASM, SSE2
//! natively), no allocation per node.
//!
//! - **Primitives.** A 32-byte box per triangle (`Vec3A` min/max), its centroid recomputed
//!   when needed (halves first: the sum of two values near `f32::MAX` would overflow). Boxes
//!   exist only for the subtree being built (a scratch run, filled from the mesh); the
//!   triangle ids move through the sort and every partition.
//! - **Top.** Above [`MORTON_ABOVE`] triangles the tree is cut on the 30-bit Morton code of the
//!   centroids: one LSD radix sort, then each range splits at its highest differing code bit
//!   (a binary search, no pass over the triangles); the top's boxes are filled bottom-up at the
//!   end. Ranges of at most `MORTON_ABOVE` triangles, or of one code, become subtree tasks that
//!   share nothing but the slices they own: pieces of them run through `par::map` (on
//!   separate threads in the threaded build) and are merged in task order, so the tree is
//!   the same in every build.
//! - **Subtrees of a Morton range** ([`sweep_subtree`]): the triangles stay in Morton order
//!   and each node is cut where the order's prefix and suffix boxes give the cheapest SAH
//!   (exact boxes, no bins, nothing moved). On the reference scenes this tests about 15% more
//!   box pairs per query than binned SAH with axis partitions, for half the build time, and the
//!   query (dominated by the exact triangle tests, which no tree changes) is as fast.
//! - **Other subtrees** (a mesh of at most `MORTON_ABOVE` triangles, a range of one Morton code,
//!   whose order says nothing): binned SAH, up to [`BINS`] centroid bins per axis filled in one
//!   pass, children's boxes from the bins and centroid boxes from the in-place partition. When
//!   the bins cannot separate the centroids (all in one bin) or the tree is already
//!   [`SAH_DEPTH`] deep, the node is cut at the centroid median, so the depth stays below
//!   [`MAX_DEPTH`] whatever the input and the query stacks can be fixed arrays.
//! - **Cost model.** Visiting a node costs [`C_TRAV`] triangle tests: 2 keeps the query as fast
//!   as 1 did and has 0.75 nodes per triangle instead of 1.2 (24 instead of 40 bytes). A node
//!   becomes a leaf when it has one triangle, or at most [`MAX_LEAF`] and splitting would not pay.
//! - **Leaves.** The corners are copied in leaf order (`Bvh::leaf_corners`): a leaf is one
//!   contiguous read for every query.
//! - **WASM tiering.** V8 runs a WASM function's first calls in its baseline compiler and never
//!   replaces a running call (no on-stack replacement), so one long call would stay slow for
//!   its whole length. The linear passes therefore run in chunks of [`CHUNK`] triangles and the
//!   subtrees one call each: after a few calls each kernel runs optimised.

use super::{Bvh, Node, MAX_DEPTH, MAX_LEAF, SAH_DEPTH};
use crate::error::{Error, Result};
use crate::mesh::Mesh;
use crate::par;
use crate::progress::{Progress, ProgressStage};
use glam::{Vec3, Vec3A};

/// Bins per axis for a node's SAH cut.
pub const BINS: usize = 8;
/// Nodes with more triangles than this are split on Morton bits, smaller ones by SAH.
pub const MORTON_ABOVE: usize = 64;
/// Cost of visiting a node, in units of one triangle test.
pub const C_TRAV: f32 = 2.0;
/// Triangles per call of the linear passes (see the module's note on tiering), and between
/// progress reports.
const CHUNK: usize = 4096;
/// Triangles per piece of subtree tasks (one `par::map` item), and pieces per wave (between
/// progress reports): fixed, so the tree never depends on the thread count.
const PIECE: usize = 8192;
const WAVE: usize = 8;
/// The progress stage of a build.
pub const STAGE: ProgressStage = ProgressStage::BuildingTree;

#[derive(Clone, Copy)]
#[repr(C)]
struct Prim {
    min: Vec3A,
    max: Vec3A,
}

impl Prim {
    #[inline(always)]
    fn cent(&self) -> Vec3A {
        self.min * 0.5 + self.max * 0.5
    }
}

/// A box in SIMD lanes; `EMPTY` grows into anything.
#[derive(Clone, Copy)]
struct BoxA {
    min: Vec3A,
    max: Vec3A,
}

impl BoxA {
    const EMPTY: BoxA = BoxA { min: Vec3A::splat(f32::INFINITY), max: Vec3A::splat(f32::NEG_INFINITY) };

    #[inline(always)]
    fn grow(&mut self, min: Vec3A, max: Vec3A) {
        self.min = self.min.min(min);
        self.max = self.max.max(max);
    }

    #[inline(always)]
    fn grow_point(&mut self, p: Vec3A) {
        self.grow(p, p);
    }

    /// Half the surface area, in f32 (an empty box has 0). Only compared, never accumulated.
    #[inline(always)]
    fn half_area(&self) -> f32 {
        let s = (self.max - self.min).max(Vec3A::ZERO);
        s.x * s.y + s.y * s.z + s.z * s.x
    }

    /// The box of some primitives.
    #[inline]
    fn hull(prims: &[Prim]) -> BoxA {
        let mut bb = BoxA::EMPTY;
        for p in prims {
            bb.grow(p.min, p.max);
        }
        bb
    }

    /// The box and the centroid box of some primitives.
    #[inline]
    fn of(prims: &[Prim]) -> (BoxA, BoxA) {
        let mut bb = BoxA::EMPTY;
        let mut cb = BoxA::EMPTY;
        for p in prims {
            bb.grow(p.min, p.max);
            cb.grow_point(p.cent());
        }
        (bb, cb)
    }
}

/// A subtree still to be built: its node slot, its primitive range, depth, box, centroid box.
#[derive(Clone, Copy)]
struct Task {
    node: u32,
    start: u32,
    end: u32,
    depth: u32,
    bb: BoxA,
    cb: BoxA,
}

/// The bins of one node, all three axes.
struct Bins {
    boxes: [[BoxA; BINS]; 3],
    counts: [[u32; BINS]; 3],
}

impl Bvh {
    /// Builds the tree over every triangle of `mesh` (degenerate ones included: they still
    /// have a point box and can still touch).
    pub fn build(mesh: &Mesh) -> Bvh {
        // Nothing cancels without a callback, so this is never the default.
        Self::build_with_progress(mesh, &mut Progress::none()).unwrap_or_default()
    }

    /// [`Bvh::build`], reporting stage [`STAGE`] and honouring cancellation (a cancelled build
    /// returns `Error::Cancelled` and keeps nothing). The callback is asked between passes and
    /// waves (a wave's pieces run on the pool, which cannot call it).
    pub fn build_with_progress(mesh: &Mesh, progress: &mut Progress) -> Result<Bvh> {
        Self::build_stoppable(mesh, progress, None)
    }

    /// [`Bvh::build`] on a thread that cannot hear the page (alongside another build): stops
    /// with `Error::Cancelled` once `halt` is raised, within a subtree task of every piece.
    pub fn build_unless_halted(mesh: &Mesh, halt: &par::Halt) -> Result<Bvh> {
        let mut go_on = |_: ProgressStage, _: f64| !halt.raised();
        Self::build_stoppable(mesh, &mut Progress::new(&mut go_on), Some(halt))
    }

    fn build_stoppable(mesh: &Mesh, progress: &mut Progress, halt: Option<&par::Halt>) -> Result<Bvh> {
        let n = mesh.triangles().len();
        if n == 0 {
            return Ok(Bvh::default());
        }
        progress.report(STAGE, 0.0)?;
        // Work units for the progress fraction, per triangle: 1 for each linear pass (bounds,
        // codes, three radix passes), 6 for the subtrees with their boxes and corners.
        let total = 11.0 * n as f64;
        let mut done = 0.0;
        let mut report = |progress: &mut Progress, work: f64| {
            done += work;
            progress.report(STAGE, done / total)
        };

        // Peak memory matters (WASM memory never shrinks, and fresh pages cost a fault each on
        // first touch): the triangle boxes are recomputed from the mesh in each pass rather
        // than kept, and the sort's arrays are gone before the tree's are made.
        let (pos, tris) = (mesh.positions(), mesh.triangles());
        let (mut bb, mut cb) = (BoxA::EMPTY, BoxA::EMPTY);
        for chunk in tris.chunks(CHUNK) {
            bounds(pos, chunk, &mut bb, &mut cb);
            report(progress, chunk.len() as f64)?;
        }
        let morton = n > MORTON_ABOVE;
        let (mut ids, codes) = if morton {
            let (ids, codes) = morton_order(pos, tris, &cb, progress, &mut report)?;
            (ids, Some(codes))
        } else {
            ((0..n as u32).collect(), None)
        };
        // Nodes: about 0.75 per triangle with the default costs (trimmed at the end).
        let mut nodes: Vec<Node> = Vec::with_capacity(n);
        nodes.push(node(bb, 0, 0));
        let mut tasks: Vec<Task> = Vec::with_capacity(if morton { 2 * n / MORTON_ABOVE + 1 } else { 1 });
        match codes {
            Some(codes) => top(&codes, &mut nodes, &mut tasks),
            None => tasks.push(Task { node: 0, start: 0, end: n as u32, depth: 0, bb, cb }),
        }
        // The top's nodes come first; the subtrees append theirs in task order. The tasks
        // are cut into pieces of about `PIECE` triangles (a fixed rule, so the tree is the
        // same whatever runs them), a wave of pieces at a time through `par::map`; each piece
        // builds into its own nodes, merged in order here (so the tree is the one a single
        // loop over the tasks builds), and writes its corners into its own part of `corners`.
        let top_nodes = nodes.len();
        let mut corners: Vec<[Vec3; 3]> = vec![[Vec3::ZERO; 3]; n];
        let pieces = pieces(&tasks);
        let (mut ids_rest, mut corners_rest) = (&mut ids[..], &mut corners[..]);
        for wave in pieces.chunks(WAVE) {
            let mut work = Vec::with_capacity(wave.len());
            for range in wave {
                let (first, last) = (&tasks[range.start], &tasks[range.end - 1]);
                let len = (last.end - first.start) as usize;
                let (ids_piece, rest) = std::mem::take(&mut ids_rest).split_at_mut(len);
                let (corners_piece, crest) = std::mem::take(&mut corners_rest).split_at_mut(len);
                (ids_rest, corners_rest) = (rest, crest);
                work.push((&tasks[range.clone()], ids_piece, corners_piece));
            }
            let built = par::map(work, |(tasks, ids, corners)| build_piece(mesh, morton, tasks, ids, corners, halt));
            // A halted piece stopped part-way: never merged.
            if halt.is_some_and(par::Halt::raised) {
                return Err(Error::Cancelled);
            }
            let mut triangles = 0;
            for piece in built {
                piece.merge_into(&mut nodes);
                triangles += piece.triangles;
            }
            report(progress, 6.0 * triangles as f64)?;
        }
        if morton {
            // Children always follow their parent: one backward pass fills the top's boxes.
            for i in (0..top_nodes).rev() {
                if nodes[i].count == 0 {
                    let l = nodes[i].index as usize;
                    let (x, y) = (nodes[l], nodes[l + 1]);
                    nodes[i].min = x.min.min(y.min);
                    nodes[i].max = x.max.max(y.max);
                }
            }
        }
        nodes.shrink_to_fit();
        progress.report(STAGE, 1.0)?;
        Ok(Bvh { nodes, tri_ids: ids, corners })
    }
}

/// Consecutive tasks of at least `PIECE` triangles (the last piece may hold fewer).
fn pieces(tasks: &[Task]) -> Vec<std::ops::Range<usize>> {
    let mut out = Vec::new();
    let (mut first, mut size) = (0, 0);
    for (i, t) in tasks.iter().enumerate() {
        size += (t.end - t.start) as usize;
        if size >= PIECE {
            out.push(first..i + 1);
            (first, size) = (i + 1, 0);
        }
    }
    if first < tasks.len() {
        out.push(first..tasks.len());
    }
    out
}

/// One piece's subtrees: their nodes (each task's root first, then its descendants) and,
/// per task, the top node it fills and where its nodes lie in `nodes`.
struct Piece {
    nodes: Vec<Node>,
    roots: Vec<(u32, std::ops::Range<usize>)>,
    triangles: usize,
}

impl Piece {
    /// Appends the subtrees after `nodes` (the top, and the pieces before), task by task, as
    /// one loop over the tasks would have: each root into its top node, its descendants after.
    fn merge_into(&self, nodes: &mut Vec<Node>) {
        for (top, range) in &self.roots {
            let local_first = range.start + 1;
            let global_first = nodes.len();
            let place = |mut x: Node| {
                if !x.is_leaf() {
                    x.index = (x.index as usize - local_first + global_first) as u32;
                }
                x
            };
            nodes[*top as usize] = place(self.nodes[range.start]);
            nodes.extend(self.nodes[local_first..range.end].iter().map(|&x| place(x)));
        }
    }
}

/// Builds the subtrees of some consecutive tasks (`ids` and `corners` are their triangles'
/// part of the order): nothing shared with other pieces but the mesh. Stops before its next
/// task once `halt` is raised (the piece is then incomplete: the caller drops it).
fn build_piece(
    mesh: &Mesh,
    morton: bool,
    tasks: &[Task],
    ids: &mut [u32],
    corners: &mut [[Vec3; 3]],
    halt: Option<&par::Halt>,
) -> Piece {
    let (pos, tris) = (mesh.positions(), mesh.triangles());
    let offset = tasks[0].start as usize;
    let triangles = ids.len();
    let mut piece = Piece { nodes: Vec::with_capacity(triangles), roots: Vec::with_capacity(tasks.len()), triangles };
    let mut run: Vec<Prim> = Vec::with_capacity(MORTON_ABOVE.min(triangles));
    let mut stack: Vec<Task> = Vec::with_capacity(2 * MAX_DEPTH + 2);
    let mut sweep = Sweep::new();
    for task in tasks {
        if halt.is_some_and(par::Halt::raised) {
            break;
        }
        let (s, e) = (task.start as usize - offset, task.end as usize - offset);
        run.clear();
        // A sweep moves nothing: the corners go into leaf order now and the boxes are made
        // from them (one gather from the mesh, not two). The binned build reorders its ids,
        // so its corners follow it.
        let swept = morton && e - s <= MORTON_ABOVE;
        let (bb, cb) = if swept {
            gather_corners(mesh, &ids[s..e], &mut corners[s..e]);
            run.extend(corners[s..e].iter().map(prim_of));
            (BoxA::hull(&run), BoxA::EMPTY)
        } else {
            make_prims(pos, tris, &ids[s..e], &mut run);
            BoxA::of(&run)
        };
        // The task's root is the piece's next node; the top node gets it at the merge.
        let (top, root) = (task.node, piece.nodes.len());
        piece.nodes.push(node(bb, 0, 0));
        let task = Task { node: root as u32, bb, cb, ..*task };
        if swept {
            sweep_subtree(task, &run, &mut piece.nodes, &mut sweep);
        } else {
            subtree(task, &mut run, &mut ids[s..e], &mut piece.nodes, &mut stack);
            gather_corners(mesh, &ids[s..e], &mut corners[s..e]);
        }
        piece.roots.push((top, root..piece.nodes.len()));
    }
    piece
}

#[inline(always)]
fn node(b: BoxA, index: u32, count: u32) -> Node {
    Node { min: b.min.into(), index, max: b.max.into(), count }
}

#[inline(always)]
fn prim(pos: &[Vec3], t: &[u32; 3]) -> Prim {
    prim_of(&[pos[t[0] as usize], pos[t[1] as usize], pos[t[2] as usize]])
}

#[inline(always)]
fn prim_of(c: &[Vec3; 3]) -> Prim {
    let [p0, p1, p2] = c.map(Vec3A::from);
    Prim { min: p0.min(p1).min(p2), max: p0.max(p1).max(p2) }
}

/// Grows the box and the centroid box by some triangles.
#[inline(never)]
fn bounds(pos: &[Vec3], tris: &[[u32; 3]], bb: &mut BoxA, cb: &mut BoxA) {
    let (mut b, mut c) = (*bb, *cb);
    for t in tris {
        let p = prim(pos, t);
        b.grow(p.min, p.max);
        c.grow_point(p.cent());
    }
    (*bb, *cb) = (b, c);
}

/// The boxes of some triangles (by id), appended.
#[inline(never)]
fn make_prims(pos: &[Vec3], tris: &[[u32; 3]], ids: &[u32], out: &mut Vec<Prim>) {
    out.extend(ids.iter().map(|&t| prim(pos, &tris[t as usize])));
}

#[inline(never)]
fn gather_corners(mesh: &Mesh, ids: &[u32], out: &mut [[Vec3; 3]]) {
    let (pos, tris) = (mesh.positions(), mesh.triangles());
    for (o, &t) in out.iter_mut().zip(ids) {
        let [a, b, c] = tris[t as usize];
        *o = [pos[a as usize], pos[b as usize], pos[c as usize]];
    }
}

/// Bit `i` of a byte moved to bit `3i`.
const SPREAD: [u32; 256] = {
    let mut t = [0u32; 256];
    let mut v = 0;
    while v < 256 {
        let mut i = 0;
        while i < 8 {
            t[v] |= ((v as u32 >> i) & 1) << (3 * i);
            i += 1;
        }
        v += 1;
    }
    t
};

/// Spreads the low 10 bits of `v` to every third bit (two table reads).
#[inline(always)]
fn spread(v: u32) -> u32 {
    SPREAD[(v & 0xff) as usize] | (SPREAD[((v >> 8) & 3) as usize] << 24)
}

/// Morton codes of some triangles' centroids in the centroid box (an axis of zero or
/// overflowing extent contributes 0 bits), as `code << 32 | id` keys.
#[inline(never)]
fn morton_keys(pos: &[Vec3], tris: &[[u32; 3]], first: u32, lo: Vec3A, scale: Vec3A, out: &mut Vec<u64>) {
    let top = Vec3A::splat(1023.0);
    // `extend` over a slice's exact length: one capacity check per chunk, not one per key.
    out.extend(tris.iter().enumerate().map(|(i, t)| {
        let q = ((prim(pos, t).cent() - lo) * scale).clamp(Vec3A::ZERO, top);
        let code = (spread(q.x as u32) << 2) | (spread(q.y as u32) << 1) | spread(q.z as u32);
        ((code as u64) << 32) | (first as u64 + i as u64)
    }));
}

/// One LSD radix pass over 10 bits of the code (`hist` holds the pass's exclusive prefix sums).
#[inline(never)]
fn radix_pass(src: &[u64], dst: &mut [u64], shift: u32, hist: &mut [u32; 1024]) {
    for &k in src {
        let b = ((k >> (32 + shift)) & 0x3ff) as usize;
        dst[hist[b] as usize] = k;
        hist[b] += 1;
    }
}

/// The triangle ids sorted by the 30-bit Morton code of their centroid in `cb`, and the
/// sorted codes.
fn morton_order(
    pos: &[Vec3],
    tris: &[[u32; 3]],
    cb: &BoxA,
    progress: &mut Progress,
    report: &mut impl FnMut(&mut Progress, f64) -> Result<()>,
) -> Result<(Vec<u32>, Vec<u32>)> {
    let n = tris.len();
    let ext = cb.max - cb.min;
    let scale = Vec3A::select(ext.cmpgt(Vec3A::ZERO), Vec3A::splat(1024.0) / ext, Vec3A::ZERO);
    let scale = Vec3A::select(scale.is_finite_mask(), scale, Vec3A::ZERO);
    let mut keys: Vec<u64> = Vec::with_capacity(n);
    for (c, chunk) in tris.chunks(CHUNK).enumerate() {
        morton_keys(pos, chunk, (c * CHUNK) as u32, cb.min, scale, &mut keys);
        report(progress, chunk.len() as f64)?;
    }
    // All three histograms in one pass, then three scatters.
    let mut hist = [[0u32; 1024]; 3];
    for &k in &keys {
        let code = (k >> 32) as u32;
        for (pass, h) in hist.iter_mut().enumerate() {
            h[((code >> (10 * pass)) & 0x3ff) as usize] += 1;
        }
    }
    let mut tmp = vec![0u64; n];
    for (pass, h) in hist.iter_mut().enumerate() {
        if h.iter().any(|&c| c as usize == n) {
            continue; // every key has the same digit: the pass would not move anything
        }
        let mut sum = 0;
        for c in h.iter_mut() {
            (*c, sum) = (sum, sum + *c);
        }
        for chunk in keys.chunks(CHUNK) {
            radix_pass(chunk, &mut tmp, 10 * pass as u32, h);
        }
        std::mem::swap(&mut keys, &mut tmp);
        report(progress, n as f64)?;
    }
    drop(tmp);
    let ids = keys.iter().map(|&k| k as u32).collect();
    let codes = keys.iter().map(|&k| (k >> 32) as u32).collect();
    Ok((ids, codes))
}

/// The Morton top: splits ranges of more than `MORTON_ABOVE` primitives at their highest
/// differing code bit, and lists the remaining ranges as subtree tasks in depth-first order,
/// left to right (so every subtree's nodes are contiguous, and its corners follow the last's).
fn top(codes: &[u32], nodes: &mut Vec<Node>, tasks: &mut Vec<Task>) {
    let mut todo: Vec<(u32, usize, usize, u32)> = Vec::with_capacity(64);
    todo.push((0, 0, codes.len(), 0));
    while let Some((ni, start, end, depth)) = todo.pop() {
        if end - start <= MORTON_ABOVE || codes[start] == codes[end - 1] {
            // Its boxes come when the subtree is built.
            let e = BoxA::EMPTY;
            tasks.push(Task { node: ni, start: start as u32, end: end as u32, depth, bb: e, cb: e });
            continue;
        }
        // Codes in the range agree above their highest differing bit.
        let mask = 1u32 << (31 - (codes[start] ^ codes[end - 1]).leading_zeros());
        let mid = start + codes[start..end].partition_point(|&c| c & mask == 0);
        let left = nodes.len() as u32;
        nodes.push(node(BoxA::EMPTY, 0, 0));
        nodes.push(node(BoxA::EMPTY, 0, 0));
        nodes[ni as usize].index = left;
        todo.push((left + 1, mid, end, depth + 1));
        todo.push((left, start, mid, depth + 1));
    }
}

/// Scratch of [`sweep_subtree`], indexed by position in the run: `pre[i]` is the box from the
/// current node's start through `i`, `suf[i]` the box from `i` to its end, each with its half
/// area. A left child starts where its parent starts and a right child ends where its parent
/// ends, so each child inherits one side from its parent's sweep and sweeps only the other:
/// one pass per node instead of two, the same boxes and costs to the bit (min and max are
/// exact, and every cost is the same two products summed in the same order).
struct Sweep {
    stack: Vec<Task>,
    pre: [BoxA; MORTON_ABOVE],
    pre_area: [f32; MORTON_ABOVE],
    suf: [BoxA; MORTON_ABOVE],
    suf_area: [f32; MORTON_ABOVE],
}

impl Sweep {
    fn new() -> Sweep {
        Sweep {
            stack: Vec::with_capacity(2 * MORTON_ABOVE),
            pre: [BoxA::EMPTY; MORTON_ABOVE],
            pre_area: [0.0; MORTON_ABOVE],
            suf: [BoxA::EMPTY; MORTON_ABOVE],
            suf_area: [0.0; MORTON_ABOVE],
        }
    }

    /// Fills `suf` over `s + 1..e` (the suffixes of `[s, e)` a cut can leave) and, when the
    /// prefixes of `[s, e)` are already in `pre`, returns the cheapest cut as it goes.
    #[inline(always)]
    fn suffixes(&mut self, run: &[Prim], s: usize, e: usize, eval: bool) -> Option<(f32, usize)> {
        let mut acc = BoxA::EMPTY;
        // Downwards with `<=`: the lowest cut among equal costs, as the forward sweep picks.
        let mut best = (f32::INFINITY, 0);
        for (i, p) in run[s + 1..e].iter().enumerate().rev() {
            let i = s + 1 + i;
            acc.grow(p.min, p.max);
            let area = acc.half_area();
            (self.suf[i], self.suf_area[i]) = (acc, area);
            if eval {
                let k = i - s;
                let cost = self.pre_area[i - 1] * k as f32 + area * (e - i) as f32;
                if cost <= best.0 {
                    best = (cost, k);
                }
            }
        }
        (best.0 < f32::INFINITY).then_some(best)
    }

    /// Fills `pre` over `s..e - 1` (the prefixes of `[s, e)` a cut can leave) and returns the
    /// cheapest cut against the suffixes already in `suf`: (unnormalised cost, left count).
    /// None when every cost overflows.
    #[inline(always)]
    fn prefixes(&mut self, run: &[Prim], s: usize, e: usize) -> Option<(f32, usize)> {
        let mut acc = BoxA::EMPTY;
        let mut best = (f32::INFINITY, 0);
        for (i, p) in run[s..e - 1].iter().enumerate() {
            let i = s + i;
            acc.grow(p.min, p.max);
            let area = acc.half_area();
            (self.pre[i], self.pre_area[i]) = (acc, area);
            let k = i - s + 1;
            let cost = area * k as f32 + self.suf_area[i + 1] * (e - i - 1) as f32;
            if cost < best.0 {
                best = (cost, k);
            }
        }
        (best.1 > 0).then_some(best)
    }
}

/// Builds one subtree over a range of at most `MORTON_ABOVE` primitives in Morton order without
/// moving them: each node is cut at the position of the order with the cheapest SAH (exact
/// prefix and suffix boxes, no bins, no partition). Below `SAH_DEPTH` it cuts at the middle.
#[inline(never)]
fn sweep_subtree(root: Task, prims: &[Prim], nodes: &mut Vec<Node>, sc: &mut Sweep) {
    let base = root.start;
    sc.stack.clear();
    sc.stack.push(Task { start: 0, end: root.end - base, cb: BoxA::EMPTY, ..root });
    while let Some(t) = sc.stack.pop() {
        let Some((s, e)) = open_node(nodes, &t, base) else { continue };
        let count = e - s;
        let (depth, bb) = (t.depth, t.bb);
        // A node below SAH_DEPTH has a parent that swept (or is the root), so its inherited
        // side is in `sc`. Children come in pairs after the root (`split_node`), the left one
        // at an odd offset from it.
        let cut = if (depth as usize) < SAH_DEPTH {
            match t.node - root.node {
                0 => {
                    sc.suffixes(prims, s, e, false);
                    sc.prefixes(prims, s, e)
                }
                d if d % 2 == 1 => sc.suffixes(prims, s, e, true),
                _ => sc.prefixes(prims, s, e),
            }
        } else {
            None
        };
        let (mid, lb, rb) = match cut {
            Some((cost, m)) => {
                // Only a node of at most MAX_LEAF can stay a leaf: the division (the longest
                // latency on a node's path) is for those alone.
                if count <= MAX_LEAF {
                    let parent = bb.half_area();
                    let cost = if parent > 0.0 { C_TRAV + cost / parent } else { f32::INFINITY };
                    if count as f32 <= cost {
                        continue;
                    }
                }
                (s + m, sc.pre[s + m - 1], sc.suf[s + m])
            }
            // Too deep, or areas overflowing f32: the middle of the order.
            None if count <= MAX_LEAF => continue,
            None => {
                let m = s + count / 2;
                (m, BoxA::hull(&prims[s..m]), BoxA::hull(&prims[m..e]))
            }
        };
        split_node(nodes, &mut sc.stack, base, &t, mid - s, (lb, BoxA::EMPTY), (rb, BoxA::EMPTY));
    }
}

/// Writes task `t`'s node as a leaf over its range (a split overwrites it): the range, or None
/// when it is one triangle (a leaf for good).
#[inline(always)]
fn open_node(nodes: &mut [Node], t: &Task, base: u32) -> Option<(usize, usize)> {
    nodes[t.node as usize] = node(t.bb, base + t.start, t.end - t.start);
    (t.end - t.start > 1).then_some((t.start as usize, t.end as usize))
}

/// A node of at most this many primitives is a leaf in the swept and the binned subtrees
/// alike: its one cut costs `C_TRAV` plus a term that is never negative, so at least its count
/// (the binned build then stops before its partition moves anything), and without a cut a
/// node of at most `MAX_LEAF` stays a leaf.
const ALWAYS_LEAF: u32 = 2;
const _: () = assert!(C_TRAV >= ALWAYS_LEAF as f32 && MAX_LEAF >= ALWAYS_LEAF as usize);

/// Makes task `t`'s node an inner node over two new children, the first `mid` primitives of
/// its range and the rest, with their boxes and centroid boxes. Each child is written as the
/// leaf `open_node` would make of it, and queued (left on top) only if it might split: a
/// quarter of the swept nodes are pairs, whose pass and pop would change nothing.
#[inline(always)]
fn split_node(
    nodes: &mut Vec<Node>,
    stack: &mut Vec<Task>,
    base: u32,
    t: &Task,
    mid: usize,
    l: (BoxA, BoxA),
    r: (BoxA, BoxA),
) {
    let left = nodes.len() as u32;
    let (mid, depth) = (t.start + mid as u32, t.depth + 1);
    nodes.push(node(l.0, base + t.start, mid - t.start));
    nodes.push(node(r.0, base + mid, t.end - mid));
    nodes[t.node as usize] = node(t.bb, left, 0);
    if t.end - mid > ALWAYS_LEAF {
        stack.push(Task { node: left + 1, start: mid, end: t.end, depth, bb: r.0, cb: r.1 });
    }
    if mid - t.start > ALWAYS_LEAF {
        stack.push(Task { node: left, start: t.start, end: mid, depth, bb: l.0, cb: l.1 });
    }
}

/// Builds one subtree over `prims` (the task's range; `ids` move with them) into `nodes`.
#[inline(never)]
fn subtree(root: Task, prims: &mut [Prim], ids: &mut [u32], nodes: &mut Vec<Node>, stack: &mut Vec<Task>) {
    let base = root.start;
    let mut bins = Bins { boxes: [[BoxA::EMPTY; BINS]; 3], counts: [[0; BINS]; 3] };
    stack.clear();
    stack.push(Task { start: 0, end: root.end - base, ..root });
    while let Some(t) = stack.pop() {
        let Some((s, e)) = open_node(nodes, &t, base) else { continue };
        let (count, depth, bb, cb) = (e - s, t.depth, t.bb, t.cb);
        let slice = &mut prims[s..e];
        let mut split = None;
        if (depth as usize) < SAH_DEPTH {
            if let Some(cut) = best_cut(slice, &cb, &bb, &mut bins) {
                if count <= MAX_LEAF && count as f32 <= cut.cost {
                    continue;
                }
                let (m, lc, rc) = partition(slice, &mut ids[s..e], &cut);
                if m > 0 && m < count {
                    split = Some((m, cut.left, lc, cut.right, rc));
                }
            }
        }
        let (mid, lb, lc, rb, rc) = match split {
            Some(x) => x,
            None if count <= MAX_LEAF => continue,
            None => median_split(slice, &mut ids[s..e], &cb),
        };
        split_node(nodes, stack, base, &t, mid, (lb, lc), (rb, rc));
    }
}

/// The chosen cut of a node: axis, first bin of the right side, the bin mapping, its cost (in
/// units of the parent's area) and the children's boxes.
struct Cut {
    axis: usize,
    bin: usize,
    map: BinMap,
    cost: f32,
    left: BoxA,
    right: BoxA,
}

/// Centroid → bin, all three axes: binning and partition both call it, so they agree to the
/// bit (and the children's boxes, taken from the bins, hold what the partition moved).
#[derive(Clone, Copy)]
struct BinMap {
    lo: Vec3A,
    scale: Vec3A,
    top: Vec3A,
}

impl BinMap {
    /// Bin coordinates (`as usize` of each lane; an unusable axis, scale 0, maps to bin 0).
    #[inline(always)]
    fn of(&self, c: Vec3A) -> Vec3A {
        ((c - self.lo) * self.scale).clamp(Vec3A::ZERO, self.top)
    }
}

/// The cheapest binned SAH cut over the three centroid axes, or None when no axis can
/// separate centroids. Small nodes use as many bins as triangles.
fn best_cut(prims: &[Prim], cb: &BoxA, bb: &BoxA, bins: &mut Bins) -> Option<Cut> {
    let nb = prims.len().clamp(2, BINS);
    let ext = cb.max - cb.min;
    let scale = ext.to_array().map(|e| {
        let s = nb as f32 / e;
        if e > 0.0 && s.is_finite() && s > 0.0 {
            s
        } else {
            0.0
        }
    });
    if scale == [0.0; 3] {
        return None;
    }
    for k in 0..3 {
        bins.boxes[k][..nb].fill(BoxA::EMPTY);
        bins.counts[k][..nb].fill(0);
    }
    let map = BinMap { lo: cb.min, scale: Vec3A::from(scale), top: Vec3A::splat((nb - 1) as f32) };
    // One pass fills the bins of all three axes.
    for p in prims {
        let f = map.of(p.cent());
        for (k, i) in [f.x as usize, f.y as usize, f.z as usize].into_iter().enumerate() {
            bins.boxes[k][i].grow(p.min, p.max);
            bins.counts[k][i] += 1;
        }
    }
    // Sweeps compare left·n + right·n (areas unnormalised); the winner's boxes are kept.
    let mut best = (usize::MAX, 0usize, f32::INFINITY);
    for (k, (boxes, counts)) in bins.boxes.iter().zip(&bins.counts).enumerate() {
        if scale[k] == 0.0 {
            continue;
        }
        let mut right_cost = [0f32; BINS];
        let mut acc = BoxA::EMPTY;
        let mut cnt = 0;
        for i in (1..nb).rev() {
            acc.grow(boxes[i].min, boxes[i].max);
            cnt += counts[i];
            right_cost[i] = if cnt == 0 { f32::NAN } else { acc.half_area() * cnt as f32 };
        }
        let mut acc = BoxA::EMPTY;
        let mut cnt = 0;
        for i in 0..nb - 1 {
            acc.grow(boxes[i].min, boxes[i].max);
            cnt += counts[i];
            // NaN (an empty right side) never wins.
            let cost = acc.half_area() * cnt as f32 + right_cost[i + 1];
            if cnt > 0 && cost < best.2 {
                best = (k, i + 1, cost);
            }
        }
    }
    let (axis, bin, raw) = best;
    if axis == usize::MAX {
        return None;
    }
    let (mut left, mut right) = (BoxA::EMPTY, BoxA::EMPTY);
    let mut n_left = 0;
    for i in 0..nb {
        let b = bins.boxes[axis][i];
        if i < bin {
            left.grow(b.min, b.max);
            n_left += bins.counts[axis][i] as usize;
        } else {
            right.grow(b.min, b.max);
        }
    }
    let parent = bb.half_area();
    let cost = if parent > 0.0 && raw.is_finite() {
        C_TRAV + raw / parent
    } else {
        C_TRAV + n_left.max(prims.len() - n_left) as f32
    };
    Some(Cut { axis, bin, map, cost, left, right })
}

/// Moves the primitives left of the cut to the front (ids alongside); returns their count and
/// both sides' centroid boxes.
fn partition(prims: &mut [Prim], ids: &mut [u32], cut: &Cut) -> (usize, BoxA, BoxA) {
    let (axis, bin) = (cut.axis, cut.bin);
    let (mut lc, mut rc) = (BoxA::EMPTY, BoxA::EMPTY);
    let mut i = 0;
    let mut j = prims.len();
    while i < j {
        let c = prims[i].cent();
        if (cut.map.of(c)[axis] as usize) < bin {
            lc.grow_point(c);
            i += 1;
        } else {
            j -= 1;
            prims.swap(i, j);
            ids.swap(i, j);
            rc.grow_point(c);
        }
    }
    (i, lc, rc)
}

/// Cut at the centroid median on the widest centroid axis (or any halves when all centroids
/// coincide): guarantees progress and log depth. Returns the left count and both sides'
/// boxes and centroid boxes.
#[cold]
fn median_split(prims: &mut [Prim], ids: &mut [u32], cb: &BoxA) -> (usize, BoxA, BoxA, BoxA, BoxA) {
    let ext = cb.max - cb.min;
    let axis = if ext.x >= ext.y && ext.x >= ext.z {
        0
    } else if ext.y >= ext.z {
        1
    } else {
        2
    };
    let m = prims.len() / 2;
    select_nth(prims, ids, m, axis);
    let (lb, lc) = BoxA::of(&prims[..m]);
    let (rb, rc) = BoxA::of(&prims[m..]);
    (m, lb, lc, rb, rc)
}

/// Quickselect on the centroid coordinate `axis`, in place, ids alongside: afterwards no
/// centroid before `m` is above the one at `m`, none after it below. Three-way partitions, so
/// equal keys (the case that sends a node here) cost one pass.
fn select_nth(prims: &mut [Prim], ids: &mut [u32], m: usize, axis: usize) {
    let key = |p: &Prim| p.cent()[axis];
    let (mut lo, mut hi) = (0, prims.len());
    while hi - lo > 1 {
        // Median of three as the pivot.
        let (a, b, c) = (key(&prims[lo]), key(&prims[(lo + hi) / 2]), key(&prims[hi - 1]));
        let pivot = a.max(b.min(c)).min(b.max(c));
        // [lo, lt) < pivot, [lt, i) == pivot, [gt, hi) > pivot.
        let (mut lt, mut i, mut gt) = (lo, lo, hi);
        while i < gt {
            let k = key(&prims[i]);
            if k < pivot {
                prims.swap(lt, i);
                ids.swap(lt, i);
                lt += 1;
                i += 1;
            } else if k > pivot {
                gt -= 1;
                prims.swap(i, gt);
                ids.swap(i, gt);
            } else {
                i += 1;
            }
        }
        if m < lt {
            hi = lt;
        } else if m >= gt {
            lo = gt;
        } else {
            return;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::testutil::*;
    use super::*;
    use crate::error::Error;

    #[test]
    fn structure_is_sound() {
        let mut rng = Rng(0x9e3779b97f4a7c15);
        for n in [0, 1, 2, 5, 17, 300, 2000, 20000] {
            let m = random_soup(&mut rng, n, 1.0);
            let bvh = Bvh::build(&m);
            assert_eq!(std::mem::size_of::<Node>(), 32);
            let mut seen = vec![false; n];
            for node in bvh.nodes() {
                if node.is_leaf() {
                    assert!(node.count as usize <= MAX_LEAF);
                    for s in node.tri_range() {
                        let t = bvh.tri_ids()[s] as usize;
                        assert!(!seen[t]);
                        seen[t] = true;
                        for c in m.corners(t) {
                            assert!(node.bbox().contains_point(c));
                        }
                        assert_eq!(bvh.leaf_corners()[s], m.corners(t));
                    }
                } else {
                    let l = &bvh.nodes()[node.index as usize];
                    let r = &bvh.nodes()[node.index as usize + 1];
                    assert_eq!(l.bbox().union(&r.bbox()), node.bbox());
                }
            }
            assert!(seen.iter().all(|&s| s));
            if n > 0 {
                assert_eq!(bvh.root_box(), m.bbox());
            }
            assert!(bvh.depth() <= MAX_DEPTH);
        }
    }

    /// The cut of `run` by two full passes (suffix boxes, then prefixes against them), as each
    /// node was cut before it inherited one side from its parent: (cost, left count, boxes).
    fn two_pass_cut(run: &[Prim]) -> Option<(f32, usize, BoxA, BoxA)> {
        let c = run.len();
        let (mut right, mut right_cost) = (vec![BoxA::EMPTY; c], vec![0f32; c]);
        let mut acc = BoxA::EMPTY;
        for i in (1..c).rev() {
            acc.grow(run[i].min, run[i].max);
            (right[i], right_cost[i]) = (acc, acc.half_area() * (c - i) as f32);
        }
        let mut acc = BoxA::EMPTY;
        let mut best = None::<(f32, usize, BoxA, BoxA)>;
        for i in 0..c - 1 {
            acc.grow(run[i].min, run[i].max);
            let cost = acc.half_area() * (i + 1) as f32 + right_cost[i + 1];
            if cost < best.map_or(f32::INFINITY, |b| b.0) {
                best = Some((cost, i + 1, acc, right[i + 1]));
            }
        }
        best
    }

    /// Every node of a sweep (depth first, left child first, as `sweep_subtree` pops them)
    /// gets the cut and boxes the two full passes give, to the bit; ties and overflowing
    /// areas included.
    #[test]
    fn one_pass_sweep_cuts_as_two_passes() {
        let mut rng = Rng(0x51ee9);
        let mut sc = Sweep::new();
        let mut nodes_checked = 0;
        for trial in 0..300 {
            let mut run = trial_run(&mut rng, trial, 1.0, 5);
            let n = run.len();
            let scale = [1.0, 1e19, 3.3e38][trial % 3];
            run.iter_mut().for_each(|p| (p.min, p.max) = (p.min * scale, p.max * scale));
            // (start, end, side): 0 the root, 1 a left child, 2 a right one.
            let mut stack = vec![(0usize, n, 0u8)];
            while let Some((s, e, side)) = stack.pop() {
                let want = two_pass_cut(&run[s..e]);
                let got = match side {
                    0 => {
                        sc.suffixes(&run, s, e, false);
                        sc.prefixes(&run, s, e)
                    }
                    1 => sc.suffixes(&run, s, e, true),
                    _ => sc.prefixes(&run, s, e),
                };
                let got = got.map(|(cost, k)| (cost, k, sc.pre[s + k - 1], sc.suf[s + k]));
                let bits = |x: Option<(f32, usize, BoxA, BoxA)>| {
                    x.map(|(c, k, l, r)| {
                        (c.to_bits(), k, [l.min, l.max, r.min, r.max].map(|v| v.to_array().map(f32::to_bits)))
                    })
                };
                assert_eq!(bits(got), bits(want), "trial {trial}, node {s}..{e}");
                nodes_checked += 1;
                // Where the two passes cut, or the middle when they cannot.
                let k = want.map_or((e - s) / 2, |w| w.1);
                if e - s > 2 {
                    if e - (s + k) > 1 {
                        stack.push((s + k, e, 2));
                    }
                    if k > 1 {
                        stack.push((s, s + k, 1));
                    }
                }
            }
        }
        assert!(nodes_checked > 3000, "{nodes_checked}");
    }

    /// A sweep's nodes as a plain recursion would make them: every node cut by the two full
    /// passes, leaves by the cost rule, children appended in pairs, left subtree first.
    fn reference_sweep(run: &[Prim], at: usize, (s, e): (usize, usize), depth: usize, bb: BoxA, nodes: &mut Vec<Node>) {
        let count = e - s;
        nodes[at] = node(bb, s as u32, count as u32);
        if count == 1 {
            return;
        }
        let cut = if depth < SAH_DEPTH { two_pass_cut(&run[s..e]) } else { None };
        let (k, lb, rb) = match cut {
            Some((cost, k, lb, rb)) => {
                let parent = bb.half_area();
                let cost = if parent > 0.0 { C_TRAV + cost / parent } else { f32::INFINITY };
                if count <= MAX_LEAF && count as f32 <= cost {
                    return;
                }
                (k, lb, rb)
            }
            None if count <= MAX_LEAF => return,
            None => (count / 2, BoxA::hull(&run[s..s + count / 2]), BoxA::hull(&run[s + count / 2..e])),
        };
        let left = nodes.len();
        nodes.extend([node(lb, 0, 0), node(rb, 0, 0)]);
        nodes[at] = node(bb, left as u32, 0);
        reference_sweep(run, left, (s, s + k), depth + 1, lb, nodes);
        reference_sweep(run, left + 1, (s + k, e), depth + 1, rb, nodes);
    }

    /// A whole swept subtree is the reference's to the bit, so no node the sweep leaves
    /// unqueued (pairs, `ALWAYS_LEAF`) would have split.
    #[test]
    fn sweep_subtree_is_the_reference_tree() {
        let mut rng = Rng(0x5eed);
        let mut sc = Sweep::new();
        let mut splits_of_small = 0;
        for trial in 0..400 {
            let mut run = trial_run(&mut rng, trial, [1.0, 0.05, 20.0][trial % 3], 7);
            let n = run.len();
            if trial % 2 == 1 {
                run.sort_by(|a, b| a.cent().x.total_cmp(&b.cent().x)); // neighbours in order, as Morton's
            }
            let bb = BoxA::hull(&run);
            let mut want = vec![node(bb, 0, 0)];
            reference_sweep(&run, 0, (0, n), 0, bb, &mut want);
            let mut got = vec![node(bb, 0, 0)];
            sweep_subtree(
                Task { node: 0, start: 0, end: n as u32, depth: 0, bb, cb: BoxA::EMPTY },
                &run,
                &mut got,
                &mut sc,
            );
            let bits = |v: &[Node]| {
                v.iter()
                    .map(|x| (x.min.to_array().map(f32::to_bits), x.max.to_array().map(f32::to_bits), x.index, x.count))
                    .collect::<Vec<_>>()
            };
            assert_eq!(bits(&got), bits(&want), "trial {trial}");
            // Inner nodes over 3 or 4 primitives: the rule above ALWAYS_LEAF is exercised.
            splits_of_small += want
                .iter()
                .filter(|x| {
                    x.count == 0 && {
                        let (l, r) = (&want[x.index as usize], &want[x.index as usize + 1]);
                        l.count > 0 && r.count > 0 && l.count + r.count <= 4
                    }
                })
                .count();
        }
        assert!(splits_of_small > 50, "{splits_of_small}");
    }

    /// The boxes of a random soup of 2 to `MORTON_ABOVE` triangles (by trial), every `ties`-th
    /// trial's on a grid of shared boxes (equal costs at many cuts).
    fn trial_run(rng: &mut Rng, trial: usize, size: f32, ties: usize) -> Vec<Prim> {
        let m = random_soup(rng, 2 + trial % (MORTON_ABOVE - 1), size);
        let mut run: Vec<Prim> = m.triangles().iter().map(|t| prim(m.positions(), t)).collect();
        if trial.is_multiple_of(ties) {
            run.iter_mut().for_each(|p| *p = run_first(p));
        }
        run
    }

    /// A box that many primitives share (equal costs at many cuts).
    fn run_first(p: &Prim) -> Prim {
        Prim { min: p.min.floor(), max: p.min.floor() + Vec3A::ONE }
    }

    #[test]
    fn spread_table_moves_bit_i_to_3i() {
        for v in 0..1024u32 {
            let want: u32 = (0..10).map(|i| ((v >> i) & 1) << (3 * i)).sum();
            assert_eq!(spread(v), want, "{v}");
        }
    }

    #[test]
    fn identical_triangles_stay_shallow() {
        let n = 5000;
        let pos = vec![Vec3::ZERO, Vec3::X, Vec3::Y];
        let m = mesh(pos, vec![[0, 1, 2]; n]);
        let bvh = Bvh::build(&m);
        assert!(bvh.depth() <= 16, "depth {}", bvh.depth());
        assert_eq!(bvh.closest_point(&m, Vec3::new(0.0, 0.0, 2.0)).unwrap().2, 4.0);
    }

    /// Coordinates near the f32 limit (extents overflow to infinity) and large ones (box areas
    /// overflow while extents do not): the tree is complete and its boxes hold their triangles.
    #[test]
    fn huge_coordinates_build_a_sound_tree() {
        let mut rng = Rng(5);
        let big = random_soup(&mut rng, 3000, 1.0);
        let unit = |p: Vec3| ((p / 10.0 - 0.5) * 2.0).clamp(-Vec3::ONE, Vec3::ONE);
        for scale in [3.3e38, 1e25] {
            check_complete(&mesh(big.positions().iter().map(|&p| unit(p) * scale).collect(), big.triangles().to_vec()));
        }
    }

    fn check_complete(m: &Mesh) {
        let bvh = Bvh::build(m);
        let mut ids: Vec<u32> = bvh.tri_ids().to_vec();
        ids.sort();
        assert_eq!(ids, (0..m.triangles().len() as u32).collect::<Vec<_>>());
        for node in bvh.nodes().iter().filter(|n| n.is_leaf()) {
            for s in node.tri_range() {
                assert!(bvh.leaf_corners()[s].iter().all(|&c| node.bbox().contains_point(c)));
            }
        }
        assert!(bvh.depth() <= MAX_DEPTH);
    }

    #[test]
    fn progress_reports_and_cancels() {
        let mut rng = Rng(11);
        let m = random_soup(&mut rng, 50_000, 0.5);
        let mut seen = vec![];
        let mut f = |stage: ProgressStage, x: f64| {
            assert_eq!(stage, STAGE);
            seen.push(x);
            true
        };
        let bvh = Bvh::build_with_progress(&m, &mut Progress::new(&mut f)).unwrap();
        assert_eq!(bvh.nodes(), Bvh::build(&m).nodes());
        assert!(seen.len() > 10, "{}", seen.len());
        assert!(seen.windows(2).all(|w| w[0] <= w[1]) && seen[0] == 0.0 && *seen.last().unwrap() == 1.0);
        // Cancelled half way: an error, not a tree.
        let mut calls = 0;
        let mut stop = |_: ProgressStage, x: f64| {
            calls += 1;
            x < 0.5
        };
        let r = Bvh::build_with_progress(&m, &mut Progress::new(&mut stop));
        assert!(matches!(r, Err(Error::Cancelled)));
        assert!(calls > 2);
    }

    #[test]
    fn a_raised_halt_stops_a_build_and_its_pieces() {
        let mut rng = Rng(12);
        let m = random_soup(&mut rng, 20_000, 0.5);
        let halt = par::Halt::default();
        assert_eq!(Bvh::build_unless_halted(&m, &halt).unwrap().nodes(), Bvh::build(&m).nodes());
        halt.raise();
        assert!(matches!(Bvh::build_unless_halted(&m, &halt), Err(Error::Cancelled)));
        // A piece stops before its next task: nothing built.
        let tasks = [Task { node: 0, start: 0, end: 3, depth: 0, bb: BoxA::EMPTY, cb: BoxA::EMPTY }];
        let (mut ids, mut corners) = ((0..3).collect::<Vec<u32>>(), vec![[Vec3::ZERO; 3]; 3]);
        let piece = build_piece(&m, false, &tasks, &mut ids, &mut corners, Some(&halt));
        assert!(piece.roots.is_empty() && piece.nodes.is_empty());
        let piece = build_piece(&m, false, &tasks, &mut ids, &mut corners, None);
        assert_eq!(piece.roots.len(), 1);
    }
}
