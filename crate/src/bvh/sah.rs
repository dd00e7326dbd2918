//! Binned-SAH bounding volume hierarchy over a mesh's triangles: closest point, ray and line
//! queries here, pair queries in `collide::bvtt`.
//!
//! - **Layout.** Nodes are 32 bytes (box, `index`, `count`) in one `Vec`, the root at 0. An inner
//!   node has `count == 0` and its two children at `index` and `index + 1`; a leaf holds the
//!   triangles `tri_ids[index..index + count]`. The triangles' corners are also kept in that leaf
//!   order (`leaf_corners`), so a leaf's geometry is one contiguous read; triangle ids stay the
//!   mesh's file-order ids.
//! - **Build.** Above `MORTON_ABOVE` (64) triangles a node is cut on the Morton code of the
//!   centroids (one radix sort, then the highest differing code bit: no per-level pass over the
//!   triangles; boxes filled bottom-up). Below, binned SAH: up to 16 centroid bins on each of the
//!   three axes (one bin per triangle in small nodes), the cheapest cut (traversal cost 1,
//!   triangle cost 1), children's boxes taken from the bins and centroid boxes from the in-place
//!   partition, so no node re-scans its triangles; a node becomes a leaf when it has one triangle, or at most
//!   [`MAX_LEAF`] and splitting would not pay. When the bins cannot separate the centroids (all
//!   in one bin) or the tree is already [`SAH_DEPTH`] deep, the node is cut at the centroid
//!   median instead, so the depth stays below [`MAX_DEPTH`] whatever the input and the query
//!   stacks can be fixed arrays.
//! - **Exactness.** `line_crossings` decides every triangle with exact orient3d / orient2d signs
//!   (crate `robust`) and a symbolic perturbation of the line (see [`edge_sign`]), so a line
//!   through an edge or a vertex of a closed mesh crosses it an even number of times. The box
//!   culls in front of it are padded so they never drop a triangle the exact test would keep.

use crate::bounds::Aabb;
use crate::mesh::Mesh;
use glam::{DVec3, Vec3};

/// Leaves hold at most this many triangles (except below [`MAX_DEPTH`] pathologies: never).
pub const MAX_LEAF: usize = 4;
/// Below this depth the build stops trying SAH cuts and cuts at the centroid median.
pub const SAH_DEPTH: usize = 40;
/// Upper bound on the depth of any tree (root = depth 0): `SAH_DEPTH` + 32 median levels.
pub const MAX_DEPTH: usize = SAH_DEPTH + 33;

const BINS: usize = 16;
/// Nodes with more triangles than this are split on Morton bits, smaller ones by binned SAH.
const MORTON_ABOVE: usize = 64;

/// One 32-byte node: an inner node when `count == 0` (children `index`, `index + 1`), else a
/// leaf of `count` triangles starting at `index` in the leaf order.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Node {
    pub min: Vec3,
    pub index: u32,
    pub max: Vec3,
    pub count: u32,
}

impl Node {
    #[inline]
    pub fn bbox(&self) -> Aabb {
        Aabb { min: self.min, max: self.max }
    }

    #[inline]
    pub fn is_leaf(&self) -> bool {
        self.count != 0
    }

    /// Leaf-order range of a leaf's triangles.
    #[inline]
    pub fn tri_range(&self) -> std::ops::Range<usize> {
        self.index as usize..(self.index + self.count) as usize
    }
}

#[derive(Debug, Clone, Default)]
pub struct Bvh {
    nodes: Vec<Node>,
    /// Mesh triangle id of each leaf-order slot.
    tri_ids: Vec<u32>,
    /// Corners of each leaf-order slot (a copy of the mesh's, for locality).
    corners: Vec<[Vec3; 3]>,
    /// Box (min, max) of each leaf-order slot's triangle, for the per-triangle culls.
    tri_boxes: Vec<[Vec3; 2]>,
}

/// A triangle during the build: its box and its id (32 bytes; the centroid is recomputed).
#[derive(Clone, Copy)]
struct Prim {
    min: Vec3,
    id: u32,
    max: Vec3,
}

impl Prim {
    /// Halves first: the sum of two values near f32::MAX would overflow.
    #[inline(always)]
    fn cent(&self) -> Vec3 {
        self.min * 0.5 + self.max * 0.5
    }
}

#[derive(Clone, Copy, Default)]
struct Bin {
    bbox: BoxF,
    count: u32,
}

/// Box without the `Aabb` methods, for the build's hot loops.
#[derive(Clone, Copy)]
struct BoxF {
    min: Vec3,
    max: Vec3,
}

impl Default for BoxF {
    fn default() -> Self {
        BoxF { min: Vec3::splat(f32::INFINITY), max: Vec3::splat(f32::NEG_INFINITY) }
    }
}

impl BoxF {
    #[inline(always)]
    fn grow(&mut self, o: &BoxF) {
        self.min = self.min.min(o.min);
        self.max = self.max.max(o.max);
    }
    #[inline(always)]
    fn grow_point(&mut self, p: Vec3) {
        self.min = self.min.min(p);
        self.max = self.max.max(p);
    }
    /// Half the surface area, in f32 (an empty box has 0). Only compared, never accumulated.
    #[inline(always)]
    fn half_area(&self) -> f32 {
        let s = (self.max - self.min).max(Vec3::ZERO);
        s.x * s.y + s.y * s.z + s.z * s.x
    }
    #[inline]
    fn of(slice: &[Prim]) -> (BoxF, BoxF) {
        let mut bb = BoxF::default();
        let mut cb = BoxF::default();
        for p in slice {
            bb.min = bb.min.min(p.min);
            bb.max = bb.max.max(p.max);
            cb.grow_point(p.cent());
        }
        (bb, cb)
    }
}

/// A node still to be built: its slot, its primitive range, depth, box and centroid box.
struct Task {
    node: usize,
    start: usize,
    end: usize,
    depth: usize,
    bb: BoxF,
    cb: BoxF,
}

/// The chosen cut of a node: axis, first bin of the right side, the bin mapping, the
/// children's boxes and the left count.
struct Cut {
    axis: usize,
    bin: usize,
    lo: f32,
    scale: f32,
    /// Highest bin index (the binning's clamp bound).
    top: i32,
    cost: f32,
    left: BoxF,
    right: BoxF,
    n_left: usize,
}

impl Bvh {
    /// Builds the tree over every triangle of `mesh` (degenerate ones included: they still
    /// have a point box and can still touch).
    pub fn build(mesh: &Mesh) -> Bvh {
        let n = mesh.triangles().len();
        if n == 0 {
            return Bvh::default();
        }
        let pos = mesh.positions();
        // Primitives move with the partition (sequential reads), not just their ids.
        let mut prims: Vec<Prim> = mesh
            .triangles()
            .iter()
            .enumerate()
            .map(|(i, t)| {
                let [a, b, c] = t.map(|v| pos[v as usize]);
                Prim { min: a.min(b).min(c), id: i as u32, max: a.max(b).max(c) }
            })
            .collect();
        let mut nodes: Vec<Node> = Vec::with_capacity(2 * n);
        let (bb, cb) = BoxF::of(&prims);
        nodes.push(Node { min: bb.min, index: 0, max: bb.max, count: 0 });
        let mut stack: Vec<Task> = Vec::with_capacity(2 * MAX_DEPTH + 2);
        let morton = n > MORTON_ABOVE;
        if morton {
            // The top: split on Morton bits (the octree cells of the centroids), no per-level
            // pass over the triangles; ranges of at most MORTON_ABOVE triangles (or of one
            // code) go to the SAH stage below. Inner boxes are filled bottom-up at the end.
            let codes = morton_sort(&mut prims, &cb);
            let mut top: Vec<(usize, usize, usize, usize)> = vec![(0, 0, n, 0)];
            while let Some((ni, start, end, depth)) = top.pop() {
                if end - start <= MORTON_ABOVE || codes[start] == codes[end - 1] {
                    let (bb, cb) = BoxF::of(&prims[start..end]);
                    nodes[ni].min = bb.min;
                    nodes[ni].max = bb.max;
                    stack.push(Task { node: ni, start, end, depth, bb, cb });
                    continue;
                }
                // Codes in the range agree above their highest differing bit.
                let mask = 1u32 << (31 - (codes[start] ^ codes[end - 1]).leading_zeros());
                let mid = start + codes[start..end].partition_point(|&c| c & mask == 0);
                let left = nodes.len();
                nodes.push(Node { min: Vec3::ZERO, index: 0, max: Vec3::ZERO, count: 0 });
                nodes.push(Node { min: Vec3::ZERO, index: 0, max: Vec3::ZERO, count: 0 });
                nodes[ni].index = left as u32;
                top.push((left + 1, mid, end, depth + 1));
                top.push((left, start, mid, depth + 1));
            }
            stack.reverse();
        } else {
            stack.push(Task { node: 0, start: 0, end: n, depth: 0, bb, cb });
        }
        let mut scratch = [[Bin::default(); BINS]; 3];
        while let Some(task) = stack.pop() {
            let Task { node: ni, start, end, depth, bb, cb } = task;
            let count = end - start;
            let leaf = |nodes: &mut Vec<Node>| {
                nodes[ni].index = start as u32;
                nodes[ni].count = count as u32;
            };
            if count == 1 {
                leaf(&mut nodes);
                continue;
            }
            let slice = &mut prims[start..end];
            let mut split: Option<(usize, BoxF, BoxF, BoxF, BoxF)> = None;
            if depth < SAH_DEPTH {
                if let Some(cut) = best_bin_split(slice, &cb, &bb, &mut scratch) {
                    if count <= MAX_LEAF && count as f32 <= cut.cost {
                        leaf(&mut nodes);
                        continue;
                    }
                    let (m, lc, rc) = partition(slice, &cut);
                    debug_assert_eq!(m, cut.n_left);
                    if m > 0 && m < count {
                        split = Some((m, cut.left, lc, cut.right, rc));
                    }
                }
            }
            let (mid, lb, lc, rb, rc) = match split {
                Some(s) => s,
                None => {
                    if count <= MAX_LEAF {
                        leaf(&mut nodes);
                        continue;
                    }
                    // Centroid median on the widest centroid axis (or any halves when all
                    // centroids coincide): guarantees progress and log depth.
                    let ext = cb.max - cb.min;
                    let axis = if ext.x >= ext.y && ext.x >= ext.z {
                        0
                    } else if ext.y >= ext.z {
                        1
                    } else {
                        2
                    };
                    let m = count / 2;
                    slice.select_nth_unstable_by(m, |p, q| p.cent()[axis].total_cmp(&q.cent()[axis]));
                    let (lb, lc) = BoxF::of(&slice[..m]);
                    let (rb, rc) = BoxF::of(&slice[m..]);
                    (m, lb, lc, rb, rc)
                }
            };
            let left = nodes.len();
            nodes.push(Node { min: lb.min, index: 0, max: lb.max, count: 0 });
            nodes.push(Node { min: rb.min, index: 0, max: rb.max, count: 0 });
            nodes[ni].index = left as u32;
            nodes[ni].count = 0;
            stack.push(Task { node: left + 1, start: start + mid, end, depth: depth + 1, bb: rb, cb: rc });
            stack.push(Task { node: left, start, end: start + mid, depth: depth + 1, bb: lb, cb: lc });
        }
        if morton {
            // Children always follow their parent: one backward pass fills the top's boxes.
            for i in (0..nodes.len()).rev() {
                if nodes[i].count == 0 {
                    let l = nodes[i].index as usize;
                    let (x, y) = (nodes[l], nodes[l + 1]);
                    nodes[i].min = x.min.min(y.min);
                    nodes[i].max = x.max.max(y.max);
                }
            }
        }
        let tri_ids: Vec<u32> = prims.iter().map(|p| p.id).collect();
        let corners = tri_ids.iter().map(|&t| mesh.corners(t as usize)).collect();
        let tri_boxes = prims.iter().map(|p| [p.min, p.max]).collect();
        Bvh { nodes, tri_ids, corners, tri_boxes }
    }

    /// The whole mesh's box (empty for an empty mesh).
    pub fn root_box(&self) -> Aabb {
        self.nodes.first().map_or(Aabb::EMPTY, Node::bbox)
    }

    pub fn node_count(&self) -> usize {
        self.nodes.len()
    }

    /// All nodes, root first.
    pub fn nodes(&self) -> &[Node] {
        &self.nodes
    }

    /// Mesh triangle id of each leaf-order slot.
    pub fn tri_ids(&self) -> &[u32] {
        &self.tri_ids
    }

    /// Corners of each leaf-order slot.
    pub fn leaf_corners(&self) -> &[[Vec3; 3]] {
        &self.corners
    }

    /// Box `[min, max]` of each leaf-order slot's triangle.
    pub fn leaf_boxes(&self) -> &[[Vec3; 2]] {
        &self.tri_boxes
    }

    /// Depth of the deepest leaf (root = 0).
    pub fn depth(&self) -> usize {
        if self.nodes.is_empty() {
            return 0;
        }
        let mut best = 0;
        let mut stack = vec![(0usize, 0usize)];
        while let Some((i, d)) = stack.pop() {
            best = best.max(d);
            let n = &self.nodes[i];
            if !n.is_leaf() {
                stack.push((n.index as usize, d + 1));
                stack.push((n.index as usize + 1, d + 1));
            }
        }
        best
    }

    fn check_mesh(&self, mesh: &Mesh) {
        debug_assert_eq!(mesh.triangles().len(), self.tri_ids.len(), "BVH queried with another mesh");
    }

    /// Closest point on the surface to p: (triangle id, point, squared distance). None for an
    /// empty mesh. Ties keep the lowest leaf-order triangle met first.
    pub fn closest_point(&self, mesh: &Mesh, p: Vec3) -> Option<(u32, Vec3, f32)> {
        self.check_mesh(mesh);
        if self.nodes.is_empty() {
            return None;
        }
        let pd = p.as_dvec3();
        let mut best_d = f64::INFINITY;
        let mut best: Option<(u32, DVec3)> = None;
        let mut stack = [0u32; MAX_DEPTH + 2];
        let mut sp = 0usize;
        let mut node = 0usize;
        loop {
            let n = &self.nodes[node];
            if n.is_leaf() {
                for slot in n.tri_range() {
                    let [a, b, c] = self.corners[slot];
                    let q = closest_on_triangle(pd, a.as_dvec3(), b.as_dvec3(), c.as_dvec3());
                    let d = (q - pd).length_squared();
                    if d < best_d {
                        best_d = d;
                        best = Some((self.tri_ids[slot], q));
                    }
                }
            } else {
                let l = n.index as usize;
                let dl = box_dist2(&self.nodes[l], pd);
                let dr = box_dist2(&self.nodes[l + 1], pd);
                let (near, dn, far, df) = if dl <= dr { (l, dl, l + 1, dr) } else { (l + 1, dr, l, dl) };
                if dn <= best_d {
                    if df <= best_d {
                        stack[sp] = far as u32;
                        sp += 1;
                    }
                    node = near;
                    continue;
                }
            }
            // Pop the next node still worth visiting (its distance is re-checked cheaply).
            loop {
                if sp == 0 {
                    return best.map(|(t, q)| (t, q.as_vec3(), best_d as f32));
                }
                sp -= 1;
                let cand = stack[sp] as usize;
                if box_dist2(&self.nodes[cand], pd) <= best_d {
                    node = cand;
                    break;
                }
            }
        }
    }

    /// Every crossing of the line origin + t·dir (t over ALL reals, i.e. both directions) with
    /// the surface: pushes (t, triangle id) into `out` unsorted (nothing is cleared).
    ///
    /// The line is the one through `P = origin` and `Q = origin + dir` (that sum rounded in
    /// f64). A triangle counts iff the three exact, symbolically perturbed signs
    /// [`edge_sign`]`(P, Q, u, v)` of its edges are equal: the crossing test of a line moved by
    /// an infinitesimal, fixed amount. So a line through a shared edge counts exactly one of its
    /// two triangles, a line through a vertex an odd/even number consistent with a nearby
    /// generic line, a line in a triangle's plane never counts it, and a closed (watertight,
    /// consistently oriented or not) mesh is always crossed an even number of times. `t` is
    /// the plane crossing in f64 (approximate; the decision is not).
    pub fn line_crossings(&self, mesh: &Mesh, origin: DVec3, dir: DVec3, out: &mut Vec<(f64, u32)>) {
        self.check_mesh(mesh);
        if self.nodes.is_empty() || dir == DVec3::ZERO || !origin.is_finite() || !dir.is_finite() {
            return;
        }
        let p = origin;
        let q = origin + dir;
        if p == q {
            return;
        }
        let inv = DVec3::ONE / dir;
        let mut stack = [0u32; MAX_DEPTH + 2];
        let mut sp = 1usize;
        while sp > 0 {
            sp -= 1;
            let n = &self.nodes[stack[sp] as usize];
            if !line_meets_box(n, origin, dir, inv) {
                continue;
            }
            if n.is_leaf() {
                for slot in n.tri_range() {
                    let [a, b, c] = self.corners[slot].map(|v| v.as_dvec3());
                    let s1 = edge_sign(p, q, a, b);
                    if s1 == 0 {
                        continue;
                    }
                    if edge_sign(p, q, b, c) != s1 || edge_sign(p, q, c, a) != s1 {
                        continue;
                    }
                    let nrm = (b - a).cross(c - a);
                    let den = nrm.dot(dir);
                    let t = if den != 0.0 { nrm.dot(a - origin) / den } else { 0.0 };
                    out.push((t, self.tri_ids[slot]));
                }
            } else {
                stack[sp] = n.index;
                stack[sp + 1] = n.index + 1;
                sp += 2;
            }
        }
    }

    /// Nearest hit of a ray (t >= 0): (t, triangle id). For picking: Möller–Trumbore in f32,
    /// both faces, edges inclusive; `dir` need not be unit (t is in units of `dir`).
    pub fn ray_first_hit(&self, mesh: &Mesh, origin: Vec3, dir: Vec3) -> Option<(f32, u32)> {
        self.check_mesh(mesh);
        if self.nodes.is_empty() || dir == Vec3::ZERO {
            return None;
        }
        let inv = Vec3::ONE / dir;
        let mut best_t = f32::INFINITY;
        let mut best: Option<u32> = None;
        let mut stack = [(0u32, 0f32); MAX_DEPTH + 2];
        let mut sp = 0usize;
        if let Some(t0) = ray_box(&self.nodes[0], origin, inv, best_t) {
            stack[0] = (0, t0);
            sp = 1;
        }
        while sp > 0 {
            sp -= 1;
            let (ni, tn) = stack[sp];
            if tn > best_t {
                continue;
            }
            let n = &self.nodes[ni as usize];
            if n.is_leaf() {
                for slot in n.tri_range() {
                    let [a, b, c] = self.corners[slot];
                    if let Some(t) = ray_triangle(origin, dir, a, b, c) {
                        if t < best_t || (t == best_t && best.is_some_and(|id| self.tri_ids[slot] < id)) {
                            best_t = t;
                            best = Some(self.tri_ids[slot]);
                        }
                    }
                }
            } else {
                let l = n.index;
                let hl = ray_box(&self.nodes[l as usize], origin, inv, best_t);
                let hr = ray_box(&self.nodes[l as usize + 1], origin, inv, best_t);
                match (hl, hr) {
                    (Some(a), Some(b)) => {
                        // Far first, so the near one is popped next.
                        if a <= b {
                            stack[sp] = (l + 1, b);
                            stack[sp + 1] = (l, a);
                        } else {
                            stack[sp] = (l, a);
                            stack[sp + 1] = (l + 1, b);
                        }
                        sp += 2;
                    }
                    (Some(a), None) => {
                        stack[sp] = (l, a);
                        sp += 1;
                    }
                    (None, Some(b)) => {
                        stack[sp] = (l + 1, b);
                        sp += 1;
                    }
                    (None, None) => {}
                }
            }
        }
        best.map(|id| (best_t, id))
    }
}

/// The cheapest binned SAH cut over the three centroid axes (traversal cost 1, triangle cost
/// 1; `cost` is in units of the parent's area), or None when no axis can separate centroids.
/// Small nodes use as many bins as triangles. `all` is scratch (reset here, as far as used).
fn best_bin_split(slice: &[Prim], cb: &BoxF, bb: &BoxF, all: &mut [[Bin; BINS]; 3]) -> Option<Cut> {
    let nbins = slice.len().clamp(2, BINS);
    let ext = cb.max - cb.min;
    let mut scale = [0f32; 3];
    let mut usable = [false; 3];
    for k in 0..3 {
        let s = (nbins as f64 / ext[k] as f64) as f32;
        if ext[k] > 0.0 && s.is_finite() && s > 0.0 {
            scale[k] = s;
            usable[k] = true;
        }
    }
    if !usable.iter().any(|&u| u) {
        return None;
    }
    for bins in all.iter_mut() {
        bins[..nbins].fill(Bin::default());
    }
    let lo = cb.min;
    let sc = Vec3::from(scale);
    let top = (nbins - 1) as i32;
    // One pass over the primitives fills the bins of all three axes.
    for p in slice {
        let bx = BoxF { min: p.min, max: p.max };
        let f = (p.cent() - lo) * sc;
        for k in 0..3 {
            // `as` saturates and maps NaN to 0; an unusable axis (scale 0) lands in bin 0.
            let b = (f[k] as i32).clamp(0, top) as usize;
            let bin = &mut all[k][b];
            bin.count += 1;
            bin.bbox.grow(&bx);
        }
    }
    // Sweeps compare left·n + right·n (areas unnormalized); the winner is rebuilt after.
    let mut best = (usize::MAX, 0usize, f32::INFINITY);
    for axis in 0..3 {
        if !usable[axis] {
            continue;
        }
        let bins = &all[axis];
        let mut right_area = [0f32; BINS];
        let mut right_count = [0u32; BINS];
        let mut acc = BoxF::default();
        let mut cnt = 0;
        for i in (1..nbins).rev() {
            acc.grow(&bins[i].bbox);
            cnt += bins[i].count;
            right_area[i] = acc.half_area();
            right_count[i] = cnt;
        }
        let mut acc = BoxF::default();
        let mut cnt = 0;
        for i in 0..nbins - 1 {
            acc.grow(&bins[i].bbox);
            cnt += bins[i].count;
            let rc = right_count[i + 1];
            if cnt == 0 || rc == 0 {
                continue;
            }
            let cost = acc.half_area() * cnt as f32 + right_area[i + 1] * rc as f32;
            if cost < best.2 {
                best = (axis, i + 1, cost);
            }
        }
    }
    let (axis, bin, raw) = best;
    if axis == usize::MAX {
        return None;
    }
    let bins = &all[axis];
    let mut left = BoxF::default();
    let mut right = BoxF::default();
    let mut n_left = 0;
    for (i, b) in bins[..nbins].iter().enumerate() {
        if i < bin {
            left.grow(&b.bbox);
            n_left += b.count as usize;
        } else {
            right.grow(&b.bbox);
        }
    }
    let parent = bb.half_area();
    let cost = if parent > 0.0 && raw.is_finite() {
        1.0 + raw / parent
    } else {
        1.0 + n_left.max(slice.len() - n_left) as f32
    };
    Some(Cut { axis, bin, lo: lo[axis], scale: scale[axis], top, cost, left, right, n_left })
}

/// Sorts the primitives by the 30-bit Morton code of their centroid in `cb` (stable LSD radix
/// sort, three 10-bit passes); returns the sorted codes.
fn morton_sort(prims: &mut Vec<Prim>, cb: &BoxF) -> Vec<u32> {
    let ext = cb.max - cb.min;
    let scale = Vec3::select(ext.cmpgt(Vec3::ZERO), Vec3::splat(1024.0) / ext, Vec3::ZERO);
    let spread = |v: u32| -> u32 {
        let mut x = v & 0x3ff;
        x = (x | (x << 16)) & 0x030000ff;
        x = (x | (x << 8)) & 0x0300f00f;
        x = (x | (x << 4)) & 0x030c30c3;
        x = (x | (x << 2)) & 0x09249249;
        x
    };
    let n = prims.len();
    let mut keys: Vec<(u32, u32)> = prims
        .iter()
        .enumerate()
        .map(|(i, p)| {
            let q = ((p.cent() - cb.min) * scale).clamp(Vec3::ZERO, Vec3::splat(1023.0));
            let code = (spread(q.x as u32) << 2) | (spread(q.y as u32) << 1) | spread(q.z as u32);
            (code, i as u32)
        })
        .collect();
    let mut tmp = vec![(0u32, 0u32); n];
    for pass in 0..3 {
        let shift = 10 * pass;
        let mut hist = [0u32; 1025];
        for k in &keys {
            hist[((k.0 >> shift) & 0x3ff) as usize + 1] += 1;
        }
        for i in 1..1025 {
            hist[i] += hist[i - 1];
        }
        for k in &keys {
            let b = ((k.0 >> shift) & 0x3ff) as usize;
            tmp[hist[b] as usize] = *k;
            hist[b] += 1;
        }
        std::mem::swap(&mut keys, &mut tmp);
    }
    *prims = keys.iter().map(|k| prims[k.1 as usize]).collect();
    keys.into_iter().map(|k| k.0).collect()
}

/// Moves the primitives left of the cut to the front (the same bin expression as the
/// binning); returns their count and both sides' centroid boxes.
fn partition(s: &mut [Prim], cut: &Cut) -> (usize, BoxF, BoxF) {
    let (axis, bin, top) = (cut.axis, cut.bin as i32, cut.top);
    let is_left = |p: &Prim| -> bool { ((((p.cent()[axis] - cut.lo) * cut.scale) as i32).clamp(0, top)) < bin };
    let mut lc = BoxF::default();
    let mut rc = BoxF::default();
    let mut i = 0;
    let mut j = s.len();
    while i < j {
        if is_left(&s[i]) {
            lc.grow_point(s[i].cent());
            i += 1;
        } else {
            j -= 1;
            s.swap(i, j);
            rc.grow_point(s[j].cent());
        }
    }
    (i, lc, rc)
}

#[inline]
fn box_dist2(n: &Node, p: DVec3) -> f64 {
    let lo = n.min.as_dvec3();
    let hi = n.max.as_dvec3();
    let d = (lo - p).max(DVec3::ZERO).max(p - hi);
    d.length_squared()
}

/// Ray slab test, t in [0, tmax]; returns the entry t.
#[inline]
fn ray_box(n: &Node, o: Vec3, inv: Vec3, tmax: f32) -> Option<f32> {
    let t1 = (n.min - o) * inv;
    let t2 = (n.max - o) * inv;
    // NaN (0 * inf on a face) is dropped by min/max in favour of the other operand.
    let tn = t1.min(t2);
    let tf = t1.max(t2);
    let enter = tn.max_element().max(0.0);
    let exit = tf.min_element().min(tmax);
    // A little slack: Möller–Trumbore's edge-inclusive hits must not be culled by rounding.
    (enter <= exit * (1.0 + 4.0 * f32::EPSILON) + f32::MIN_POSITIVE).then_some(enter)
}

/// Whether the line o + t·d (all t) meets the node's box, padded so that rounding never drops
/// a box the exact line touches.
#[inline]
fn line_meets_box(n: &Node, o: DVec3, d: DVec3, inv: DVec3) -> bool {
    let mut lo = f64::NEG_INFINITY;
    let mut hi = f64::INFINITY;
    for k in 0..3 {
        let bmin = n.min[k] as f64;
        let bmax = n.max[k] as f64;
        let pad = 1e-9 * (bmin.abs() + bmax.abs() + o[k].abs()) + 1e-300;
        let (bmin, bmax) = (bmin - pad, bmax + pad);
        if d[k] == 0.0 {
            if o[k] < bmin || o[k] > bmax {
                return false;
            }
        } else {
            let t1 = (bmin - o[k]) * inv[k];
            let t2 = (bmax - o[k]) * inv[k];
            let (a, b) = if t1 <= t2 { (t1, t2) } else { (t2, t1) };
            lo = lo.max(a);
            hi = hi.min(b);
        }
    }
    lo <= hi + 1e-9 * (lo.abs() + hi.abs())
}

/// Möller–Trumbore, both faces, t >= 0, inclusive edges.
#[inline]
fn ray_triangle(o: Vec3, d: Vec3, a: Vec3, b: Vec3, c: Vec3) -> Option<f32> {
    let e1 = b - a;
    let e2 = c - a;
    let pv = d.cross(e2);
    let det = e1.dot(pv);
    if det == 0.0 || !det.is_finite() {
        return None;
    }
    let inv = 1.0 / det;
    let tv = o - a;
    let u = tv.dot(pv) * inv;
    if !(0.0..=1.0).contains(&u) {
        return None;
    }
    let qv = tv.cross(e1);
    let v = d.dot(qv) * inv;
    if v < 0.0 || u + v > 1.0 {
        return None;
    }
    let t = e2.dot(qv) * inv;
    (t >= 0.0).then_some(t)
}

/// Closest point of triangle abc to p (Ericson, Real-Time Collision Detection 5.1.5), in f64.
pub fn closest_on_triangle(p: DVec3, a: DVec3, b: DVec3, c: DVec3) -> DVec3 {
    let ab = b - a;
    let ac = c - a;
    let ap = p - a;
    let d1 = ab.dot(ap);
    let d2 = ac.dot(ap);
    if d1 <= 0.0 && d2 <= 0.0 {
        return a;
    }
    let bp = p - b;
    let d3 = ab.dot(bp);
    let d4 = ac.dot(bp);
    if d3 >= 0.0 && d4 <= d3 {
        return b;
    }
    let vc = d1 * d4 - d3 * d2;
    if vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 {
        let den = d1 - d3;
        let v = if den != 0.0 { d1 / den } else { 0.0 };
        return a + ab * v;
    }
    let cp = p - c;
    let d5 = ab.dot(cp);
    let d6 = ac.dot(cp);
    if d6 >= 0.0 && d5 <= d6 {
        return c;
    }
    let vb = d5 * d2 - d1 * d6;
    if vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 {
        let den = d2 - d6;
        let w = if den != 0.0 { d2 / den } else { 0.0 };
        return a + ac * w;
    }
    let va = d3 * d6 - d5 * d4;
    if va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0 {
        let den = (d4 - d3) + (d5 - d6);
        let w = if den != 0.0 { (d4 - d3) / den } else { 0.0 };
        return b + (c - b) * w;
    }
    let den = va + vb + vc;
    if den == 0.0 || !den.is_finite() {
        // Degenerate (zero-area) triangle: the best of its three edges.
        let cands = [closest_on_segment(p, a, b), closest_on_segment(p, b, c), closest_on_segment(p, c, a)];
        return cands
            .into_iter()
            .min_by(|x, y| (*x - p).length_squared().total_cmp(&(*y - p).length_squared()))
            .unwrap_or(a);
    }
    let inv = 1.0 / den;
    let v = vb * inv;
    let w = vc * inv;
    a + ab * v + ac * w
}

fn closest_on_segment(p: DVec3, a: DVec3, b: DVec3) -> DVec3 {
    let ab = b - a;
    let l = ab.length_squared();
    if l == 0.0 {
        return a;
    }
    a + ab * ((p - a).dot(ab) / l).clamp(0.0, 1.0)
}

#[inline]
fn c3(p: DVec3) -> robust::Coord3D<f64> {
    robust::Coord3D { x: p.x, y: p.y, z: p.z }
}

/// orient2d of the projections dropping axis `k` (k = 0: (y, z), 1: (z, x), 2: (x, y)): equals
/// det[e_k, a − c, b − c] exactly, i.e. the cyclic projection keeps the 3D handedness.
#[inline]
fn orient2d_drop(k: usize, a: DVec3, b: DVec3, c: DVec3) -> f64 {
    let (i, j) = [(1, 2), (2, 0), (0, 1)][k];
    robust::orient2d(
        robust::Coord { x: a[i], y: a[j] },
        robust::Coord { x: b[i], y: b[j] },
        robust::Coord { x: c[i], y: c[j] },
    )
}

#[inline]
fn sgn(x: f64) -> i8 {
    if x > 0.0 {
        1
    } else if x < 0.0 {
        -1
    } else {
        0
    }
}

#[inline]
fn cmp_sign(a: f64, b: f64) -> i8 {
    if a > b {
        1
    } else if a < b {
        -1
    } else {
        0
    }
}

/// Exact, symbolically perturbed sign of orient3d(P, Q, u, v) = det[P − v, Q − v, u − v]: which
/// side of the line PQ the directed edge uv passes. The line is perturbed as
/// `P + (ε, ε², ε³)`, `Q + (ε⁵, ε¹⁰, ε¹⁵)` (ε → 0⁺); the sign is that of the first non-zero
/// coefficient of the resulting polynomial in ε, each one an exact orient3d, orient2d or
/// coordinate comparison. It is antisymmetric (`edge_sign(P,Q,u,v) = −edge_sign(P,Q,v,u)`), so
/// the two triangles on an edge see opposite signs, and it is 0 only when `u == v`.
pub fn edge_sign(p: DVec3, q: DVec3, u: DVec3, v: DVec3) -> i8 {
    let s = sgn(robust::orient3d(c3(p), c3(q), c3(u), c3(v)));
    if s != 0 {
        return s;
    }
    // Degrees 1, 2, 3: det[e_k, Q − v, u − v].
    for k in 0..3 {
        let s = sgn(orient2d_drop(k, q, u, v));
        if s != 0 {
            return s;
        }
    }
    // w = u − v; sign(w_k) exactly.
    let w = |k: usize| cmp_sign(u[k], v[k]);
    // Degree 5: Q_x term −det[e_x, P − v, u − v]; 7: (P_y, Q_x) = −w_z; 8: (P_z, Q_x) = w_y.
    let s = -sgn(orient2d_drop(0, p, u, v));
    if s != 0 {
        return s;
    }
    if w(2) != 0 {
        return -w(2);
    }
    if w(1) != 0 {
        return w(1);
    }
    // Degree 10: Q_y; 11: (P_x, Q_y) = w_z; 13: (P_z, Q_y) = −w_x.
    let s = -sgn(orient2d_drop(1, p, u, v));
    if s != 0 {
        return s;
    }
    if w(2) != 0 {
        return w(2);
    }
    if w(0) != 0 {
        return -w(0);
    }
    // Degree 15: Q_z; 16: (P_x, Q_z) = −w_y; 17: (P_y, Q_z) = w_x.
    let s = -sgn(orient2d_drop(2, p, u, v));
    if s != 0 {
        return s;
    }
    if w(1) != 0 {
        return -w(1);
    }
    w(0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::Part;

    fn mesh(positions: Vec<Vec3>, triangles: Vec<[u32; 3]>) -> Mesh {
        let n = triangles.len();
        Mesh::new(positions, triangles, vec![0; n], vec![Part { name: None, color: None }]).unwrap()
    }

    /// Tiny deterministic generator (xorshift), so the tests need no dependency.
    struct Rng(u64);
    impl Rng {
        fn next(&mut self) -> u64 {
            self.0 ^= self.0 << 13;
            self.0 ^= self.0 >> 7;
            self.0 ^= self.0 << 17;
            self.0
        }
        fn f(&mut self) -> f32 {
            (self.next() >> 40) as f32 / (1u64 << 24) as f32
        }
        fn v(&mut self) -> Vec3 {
            Vec3::new(self.f(), self.f(), self.f())
        }
    }

    fn random_soup(rng: &mut Rng, n: usize, size: f32) -> Mesh {
        let mut pos = Vec::new();
        let mut tris = Vec::new();
        for i in 0..n {
            let c = rng.v() * 10.0;
            for _ in 0..3 {
                pos.push(c + (rng.v() - 0.5) * size);
            }
            tris.push([3 * i as u32, 3 * i as u32 + 1, 3 * i as u32 + 2]);
        }
        mesh(pos, tris)
    }

    /// A closed cube [0, n]³ with integer grid vertices, each unit square split along a
    /// diagonal (alternating direction), outward-oriented.
    fn grid_cube(n: u32) -> Mesh {
        let mut pos = Vec::new();
        let mut tris = Vec::new();
        let mut index = std::collections::HashMap::new();
        let mut vid = |p: [i32; 3], pos: &mut Vec<Vec3>| -> u32 {
            *index.entry(p).or_insert_with(|| {
                pos.push(Vec3::new(p[0] as f32, p[1] as f32, p[2] as f32));
                pos.len() as u32 - 1
            })
        };
        let n = n as i32;
        for axis in 0..3 {
            for side in [0, n] {
                for i in 0..n {
                    for j in 0..n {
                        let (u, v) = ((axis + 1) % 3, (axis + 2) % 3);
                        let corner = |di: i32, dj: i32| {
                            let mut p = [0; 3];
                            p[axis] = side;
                            p[u] = i + di;
                            p[v] = j + dj;
                            p
                        };
                        let q = [corner(0, 0), corner(1, 0), corner(1, 1), corner(0, 1)];
                        let q: Vec<u32> = q.iter().map(|&c| vid(c, &mut pos)).collect();
                        // (u, v, axis) is right-handed: ccw in (u, v) faces +axis.
                        let (a, b, c, d) = if side == n { (q[0], q[1], q[2], q[3]) } else { (q[0], q[3], q[2], q[1]) };
                        if (i + j) % 2 == 0 {
                            tris.push([a, b, c]);
                            tris.push([a, c, d]);
                        } else {
                            tris.push([a, b, d]);
                            tris.push([b, c, d]);
                        }
                    }
                }
            }
        }
        mesh(pos, tris)
    }

    fn brute_closest(m: &Mesh, p: Vec3) -> f64 {
        let pd = p.as_dvec3();
        (0..m.triangles().len())
            .map(|t| {
                let [a, b, c] = m.corners(t).map(|v| v.as_dvec3());
                (closest_on_triangle(pd, a, b, c) - pd).length_squared()
            })
            .fold(f64::INFINITY, f64::min)
    }

    fn brute_crossings(m: &Mesh, o: DVec3, d: DVec3) -> Vec<u32> {
        let q = o + d;
        let mut v: Vec<u32> = (0..m.triangles().len())
            .filter(|&t| {
                let [a, b, c] = m.corners(t).map(|v| v.as_dvec3());
                let s = edge_sign(o, q, a, b);
                s != 0 && edge_sign(o, q, b, c) == s && edge_sign(o, q, c, a) == s
            })
            .map(|t| t as u32)
            .collect();
        v.sort();
        v
    }

    #[test]
    fn structure_is_sound() {
        let mut rng = Rng(0x9e3779b97f4a7c15);
        for n in [0, 1, 2, 5, 17, 300, 2000] {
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

    #[test]
    fn identical_triangles_stay_shallow() {
        let n = 5000;
        let pos = vec![Vec3::ZERO, Vec3::X, Vec3::Y];
        let m = mesh(pos, vec![[0, 1, 2]; n]);
        let bvh = Bvh::build(&m);
        assert!(bvh.depth() <= 16, "depth {}", bvh.depth());
        assert_eq!(bvh.closest_point(&m, Vec3::new(0.0, 0.0, 2.0)).unwrap().2, 4.0);
    }

    #[test]
    fn empty_mesh_answers_nothing() {
        let m = mesh(vec![], vec![]);
        let bvh = Bvh::build(&m);
        assert!(bvh.closest_point(&m, Vec3::ZERO).is_none());
        assert!(bvh.ray_first_hit(&m, Vec3::ZERO, Vec3::X).is_none());
        let mut out = vec![];
        bvh.line_crossings(&m, DVec3::ZERO, DVec3::X, &mut out);
        assert!(out.is_empty());
        assert!(bvh.root_box().is_empty());
    }

    #[test]
    fn closest_point_matches_brute_force() {
        let mut rng = Rng(12345);
        for (n, size) in [(1, 1.0), (50, 2.0), (800, 0.7), (3000, 0.2)] {
            let m = random_soup(&mut rng, n, size);
            let bvh = Bvh::build(&m);
            for _ in 0..200 {
                let p = rng.v() * 14.0 - 2.0;
                let (t, q, d) = bvh.closest_point(&m, p).unwrap();
                let want = brute_closest(&m, p);
                assert!((d as f64 - want).abs() <= 1e-6 * want.max(1e-6), "{d} vs {want}");
                let [a, b, c] = m.corners(t as usize).map(|v| v.as_dvec3());
                let mine = (closest_on_triangle(p.as_dvec3(), a, b, c) - p.as_dvec3()).length_squared();
                assert!((mine - want).abs() <= 1e-9 * want.max(1e-9));
                assert!(((q - p).length_squared() - d).abs() <= 1e-4 * d.max(1e-4));
            }
        }
    }

    #[test]
    fn ray_first_hit_matches_brute_force() {
        let mut rng = Rng(777);
        for n in [1, 60, 1500] {
            let m = random_soup(&mut rng, n, 1.5);
            let bvh = Bvh::build(&m);
            for _ in 0..300 {
                let o = rng.v() * 14.0 - 2.0;
                let d = rng.v() - 0.5;
                let want = (0..n)
                    .filter_map(|t| {
                        let [a, b, c] = m.corners(t);
                        ray_triangle(o, d, a, b, c).map(|h| (h, t as u32))
                    })
                    .min_by(|x, y| x.0.total_cmp(&y.0).then(x.1.cmp(&y.1)));
                let got = bvh.ray_first_hit(&m, o, d);
                assert_eq!(got, want);
            }
        }
    }

    #[test]
    fn line_crossings_match_brute_force() {
        let mut rng = Rng(4242);
        for n in [1, 100, 2000] {
            let m = random_soup(&mut rng, n, 1.5);
            let bvh = Bvh::build(&m);
            for i in 0..300 {
                let o = (rng.v() * 14.0 - 2.0).as_dvec3();
                let mut d = (rng.v() - 0.5).as_dvec3();
                if i % 3 == 0 {
                    d = DVec3::new(0.0, 0.0, 1.0); // axis-aligned, as the volume grid casts
                }
                let mut out = vec![];
                bvh.line_crossings(&m, o, d, &mut out);
                let mut got: Vec<u32> = out.iter().map(|x| x.1).collect();
                got.sort();
                assert_eq!(got, brute_crossings(&m, o, d));
            }
        }
    }

    #[test]
    fn edge_sign_is_antisymmetric_and_only_zero_on_a_point_edge() {
        let mut rng = Rng(99);
        let pick =
            |rng: &mut Rng| DVec3::new((rng.next() % 3) as f64, (rng.next() % 3) as f64, (rng.next() % 3) as f64);
        for _ in 0..20000 {
            let (p, q, u, v) = (pick(&mut rng), pick(&mut rng), pick(&mut rng), pick(&mut rng));
            if p == q {
                continue;
            }
            let s = edge_sign(p, q, u, v);
            assert_eq!(s, -edge_sign(p, q, v, u));
            assert_eq!(s == 0, u == v);
        }
    }

    /// Lines through shared edges and shared vertices of a closed mesh (integer grid lines of
    /// a grid cube, many diagonals): every line crosses an even number of times, and a point
    /// strictly inside has an odd number of crossings at t > 0.
    #[test]
    fn closed_mesh_parity_through_edges_and_vertices() {
        let n = 4;
        let m = grid_cube(n);
        let bvh = Bvh::build(&m);
        let mut out = vec![];
        let dirs = [
            DVec3::X,
            DVec3::Y,
            DVec3::Z,
            DVec3::new(1.0, 1.0, 0.0),
            DVec3::new(1.0, -1.0, 0.0),
            DVec3::new(0.0, 1.0, 1.0),
            DVec3::new(1.0, 1.0, 1.0),
            DVec3::new(1.0, 2.0, 0.0),
        ];
        let mut through_vertex = 0;
        for d in dirs {
            for a in -1..=2 * n as i32 + 1 {
                for b in -1..=2 * n as i32 + 1 {
                    for c in [0.5f64, 1.0, 1.5, 2.0] {
                        // Origins on the half-integer lattice: many lines pass exactly through
                        // grid vertices and along or across triangle edges.
                        let o = DVec3::new(a as f64 * 0.5, b as f64 * 0.5, c);
                        out.clear();
                        bvh.line_crossings(&m, o, d, &mut out);
                        assert_eq!(out.len() % 2, 0, "odd crossings {} for o={o} d={d}", out.len());
                        let inside = o.cmpgt(DVec3::ZERO).all() && o.cmplt(DVec3::splat(n as f64)).all();
                        if inside {
                            let ahead = out.iter().filter(|x| x.0 > 0.0).count();
                            assert_eq!(ahead % 2, 1, "o={o} d={d}");
                        }
                        if a % 2 == 0 && b % 2 == 0 {
                            through_vertex += 1;
                        }
                    }
                }
            }
        }
        assert!(through_vertex > 100);
        // One explicit case: the line x = 1, y = 0 (a cube edge direction along z) lies in the face
        // y = 0 and must cross nothing.
        out.clear();
        bvh.line_crossings(&m, DVec3::new(1.0, 0.0, 0.0), DVec3::Z, &mut out);
        assert_eq!(out.len() % 2, 0);
        // The main diagonal through two cube corners (shared vertices of several triangles).
        out.clear();
        bvh.line_crossings(&m, DVec3::ZERO, DVec3::ONE, &mut out);
        assert_eq!(out.len(), 2, "{out:?}");
    }

    /// An octahedron: a line through two opposite vertices (each shared by four triangles) and a
    /// line through the midpoints of two opposite edges (each shared by two).
    #[test]
    fn octahedron_vertex_and_edge_lines() {
        let pos = vec![Vec3::X, -Vec3::X, Vec3::Y, -Vec3::Y, Vec3::Z, -Vec3::Z];
        let tris = vec![[0, 2, 4], [2, 1, 4], [1, 3, 4], [3, 0, 4], [2, 0, 5], [1, 2, 5], [3, 1, 5], [0, 3, 5]];
        let m = mesh(pos, tris);
        let bvh = Bvh::build(&m);
        for (o, d) in [
            (DVec3::ZERO, DVec3::Z),
            (DVec3::ZERO, DVec3::X),
            (DVec3::new(0.25, 0.25, 0.0), DVec3::new(-1.0, -1.0, 0.0)),
            (DVec3::new(0.25, 0.0, 0.25), DVec3::new(1.0, 0.0, 1.0)),
            (DVec3::new(0.0, 0.0, 0.0), DVec3::new(1.0, 1.0, 0.0)),
        ] {
            let mut out = vec![];
            bvh.line_crossings(&m, o, d, &mut out);
            assert_eq!(out.len(), 2, "o={o} d={d}: {out:?}");
            let ahead = out.iter().filter(|x| x.0 > 0.0).count();
            assert_eq!(ahead, 1);
        }
    }
}
