//! The build: above `MORTON_ABOVE` (64) triangles a node is cut on the Morton code of the
//! centroids (one radix sort, then the highest differing code bit: no per-level pass over the
//! triangles; boxes filled bottom-up). Below, binned SAH: up to 16 centroid bins on each of the
//! three axes (one bin per triangle in small nodes), the cheapest cut (traversal cost 1,
//! triangle cost 1), children's boxes taken from the bins and centroid boxes from the in-place
//! partition, so no node re-scans its triangles; a node becomes a leaf when it has one
//! triangle, or at most [`MAX_LEAF`] and splitting would not pay. When the bins cannot separate
//! the centroids (all in one bin) or the tree is already [`SAH_DEPTH`] deep, the node is cut at
//! the centroid median instead, so the depth stays below [`MAX_DEPTH`] whatever the input and
//! the query stacks can be fixed arrays.

use super::{Bvh, Node, MAX_DEPTH, MAX_LEAF, SAH_DEPTH};
use crate::mesh::Mesh;
use glam::Vec3;

const BINS: usize = 16;
/// Nodes with more triangles than this are split on Morton bits, smaller ones by binned SAH.
const MORTON_ABOVE: usize = 64;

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

#[cfg(test)]
mod tests {
    use super::super::testutil::*;
    use super::*;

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
}
