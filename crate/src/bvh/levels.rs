//! The 2012 implicit AABB level tree: levels 0…12, one array of 2^(L+1) − 1 boxes, the children
//! of box `i` at `2i + 1` and `2i + 2`.
//!
//! - **Split rule.** [`Split::Varying`] cuts a box at the middle of its longest side (the first
//!   of equal sides); [`Split::Fixed`] cycles x → y → z by level (level 0 cuts on x).
//! - **Cut from the node's own box.** The two children are the two halves of the parent node's
//!   box (the half box for [`Fit::Half`], the shrunk box for [`Fit::Shrunk`]) on either side of
//!   one plane, so the children of a node never overlap: they can only touch on the cut plane.
//! - **Fit.** [`Fit::Half`] keeps the half box itself (the classic octree-like picture);
//!   [`Fit::Shrunk`] shrinks the half to the extent of its triangles' parts inside the half
//!   (each triangle clipped to the half, then the bbox of the clipped polygons), which is never
//!   larger than the triangles' bbox clipped to the half. An empty half stays empty
//!   ([`Aabb::EMPTY`], no triangles), and so do all its descendants.
//! - **Straddling.** A triangle goes into every child whose (closed) half box it really
//!   overlaps: the triangle itself is clipped against the half box (Sutherland–Hodgman in f64,
//!   only against the planes its bbox crosses), not just its bbox, so a long diagonal sliver is
//!   not dragged into a half it merely boxes. A triangle touching the cut plane goes into both.
//!   If rounding ever loses a triangle from both halves, it is kept in the half holding the
//!   centre of its part in the node, so every triangle of a node is in at least one child.
//! - **Storage.** The triangle lists of a level's nodes are one index array of exactly that
//!   level's length, plus one offset per node counted over all levels (node `i` of level `l`
//!   holds `items[l][offsets[i] - offsets[first of l]..offsets[i + 1] - …]`), built level by
//!   level in node order. One array for all levels, grown as the levels came, was reallocated
//!   to twice its size when the guess was short: on the threaded core that request sometimes
//!   found no free run and grew the WASM memory by 2 pages after cycle 1 (issue 16,
//!   `tests/memory.spec.ts`).
//!
//! **Default for the app: [`Fit::Shrunk`] with [`Split::Varying`].** The shrunk boxes are what
//! a bounding-volume hierarchy is for: they hug the surface, so the coverage falls level by level
//! towards the thin shell the surface really occupies (on `armadillo.obj` the leaf boxes at level
//! 12 cover less than the model's volume), and the classic collision walk tests fewer false
//! box pairs. The half boxes only show the spatial subdivision: past a few levels they are just
//! the occupied cells of a grid, whose coverage stalls near the volume of a voxelised shell.
//! `Half` stays available to reproduce the 2012 pictures.
//!
//! Cost: each level clips every (node, triangle) entry against at most the planes its bbox
//! crosses; a 12-level tree of `armadillo-100k.obj` builds in well under a second natively
//! (`examples/bounds.rs` prints the time).

use crate::bounds::Aabb;
use crate::error::{Error, Result};
use crate::mesh::Mesh;
use crate::progress::{Progress, ProgressStage};
use glam::{DVec3, Vec3};
use serde::{Deserialize, Serialize};
use tsify_next::Tsify;

/// Deepest level the tree accepts (4,096 leaves): `schema::LIMITS.max_levels`.
pub const MAX_LEVELS: u32 = crate::schema::LIMITS.max_levels;

/// How a box is cut in two.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize, Tsify)]
#[tsify(missing_as_null)]
#[serde(rename_all = "camelCase")]
pub enum Split {
    /// At the middle of the box's longest side.
    Varying,
    /// On x, y, z in turn by level (level 0 on x).
    Fixed,
}

/// What a child box is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize, Tsify)]
#[tsify(missing_as_null)]
#[serde(rename_all = "camelCase")]
pub enum Fit {
    /// The half of the parent's box.
    Half,
    /// That half shrunk to the extent of its triangles' parts inside it.
    Shrunk,
}

/// The implicit tree: boxes, cut planes and triangle lists of every node.
#[derive(Debug, Clone)]
pub struct LevelTree {
    levels: u32,
    split: Split,
    fit: Fit,
    boxes: Vec<Aabb>,
    /// Per internal node: the cut axis (0, 1, 2) and plane; axis 3 for an empty node.
    cuts: Vec<(u8, f32)>,
    offsets: Vec<u32>,
    /// Per level, its nodes' triangles.
    items: Vec<Box<[u32]>>,
}

/// Number of nodes of a tree with `levels` levels below the root.
pub fn node_count(levels: u32) -> usize {
    (1usize << (levels + 1)) - 1
}

/// Node indices of one level.
pub fn level_range(level: u32) -> std::ops::Range<usize> {
    ((1usize << level) - 1)..((1usize << (level + 1)) - 1)
}

impl LevelTree {
    /// Builds the tree; an error for `levels > MAX_LEVELS`.
    pub fn build(mesh: &Mesh, levels: u32, split: Split, fit: Fit) -> Result<LevelTree> {
        Self::build_with_progress(mesh, levels, split, fit, &mut Progress::none())
    }

    /// Builds the tree, reporting stage "box levels" and honouring cancellation.
    ///
    /// Each (node, triangle) entry carries the box of the triangle's part inside the node's
    /// region (rounded outward to f32). A child's part is its parent's part whenever that part
    /// lies strictly on one side of the cut, so only the entries whose part straddles (or
    /// touches) the cut plane are clipped again; the rest cost one comparison per level. The
    /// boxes are the same as clipping every entry from scratch, because rounding outward is
    /// monotone (the rounded union is the union of the rounded parts).
    pub fn build_with_progress(
        mesh: &Mesh,
        levels: u32,
        split: Split,
        fit: Fit,
        progress: &mut Progress,
    ) -> Result<LevelTree> {
        if levels > MAX_LEVELS {
            return Err(Error::InvalidArgument(format!("box levels {levels}: expected 0 to {MAX_LEVELS}")));
        }
        let n = node_count(levels);
        let nt = mesh.triangles().len();
        let mut boxes = vec![Aabb::EMPTY; n];
        let mut cuts = vec![(3u8, 0f32); n - (1usize << levels)];
        let mut offsets = Vec::with_capacity(n + 1);
        let mut items: Vec<Box<[u32]>> = Vec::with_capacity(levels as usize + 1);
        boxes[0] = if nt == 0 { Aabb::EMPTY } else { mesh.bbox() };
        offsets.push(0u32);
        // The current level's entries (triangle, box of its part in the node) in node order,
        // and the next level's.
        let mut entries: Vec<(u32, Aabb)> = Vec::new();
        if !boxes[0].is_empty() {
            entries.extend((0..nt).map(|t| (t as u32, Aabb::of_points(mesh.corners(t)))));
        }
        items.push(entries.iter().map(|e| e.0).collect());
        let mut held = entries.len();
        offsets.push(held as u32);
        let mut next: Vec<(u32, Aabb)> = Vec::new();
        let total = (nt.max(1) * levels.max(1) as usize) as f64;
        let mut done = 0usize;
        let mut next_report = 0usize;
        progress.report(ProgressStage::BoxLevels, 0.0)?;
        let mut sides: [Vec<(u32, Aabb)>; 2] = [Vec::new(), Vec::new()];
        for level in 0..levels {
            let first = offsets[level_range(level).start] as usize;
            let node = |i: usize| offsets[i] as usize - first..offsets[i + 1] as usize - first;
            // The cuts first: an entry whose part touches its node's cut may go to both halves,
            // every other one goes to one, so the next level's entries are sized from them.
            let mut touching = 0;
            for i in level_range(level) {
                let (parent, r) = (boxes[i], node(i));
                if parent.is_empty() || r.is_empty() {
                    continue;
                }
                let axis = match split {
                    Split::Varying => parent.longest_axis(),
                    Split::Fixed => (level % 3) as usize,
                };
                let (lo, hi) = (parent.min[axis], parent.max[axis]);
                let cut = ((((lo as f64) + (hi as f64)) * 0.5) as f32).clamp(lo, hi);
                cuts[i] = (axis as u8, cut);
                touching += entries[r].iter().filter(|(_, p)| p.min[axis] <= cut && p.max[axis] >= cut).count();
            }
            next.clear();
            next.reserve_exact(entries.len() + touching);
            for i in level_range(level) {
                let parent = boxes[i];
                let (start, end) = (offsets[i] as usize - first, offsets[i + 1] as usize - first);
                sides[0].clear();
                sides[1].clear();
                let mut halves = [Aabb::EMPTY; 2];
                if let Some((axis, cut)) = cuts.get(i).filter(|c| c.0 < 3).map(|&(a, c)| (a as usize, c)) {
                    let (mut a, mut b) = (parent, parent);
                    a.max[axis] = cut;
                    b.min[axis] = cut;
                    halves = [a, b];
                    split_entries(mesh, &entries[start..end], axis, cut, &halves, &mut sides);
                    done += end - start;
                    if done >= next_report {
                        progress.report(ProgressStage::BoxLevels, done as f64 / total)?;
                        next_report = done + 8192;
                    }
                }
                for (side, list) in sides.iter().enumerate() {
                    let c = 2 * i + 1 + side;
                    boxes[c] = if list.is_empty() {
                        Aabb::EMPTY
                    } else {
                        match fit {
                            Fit::Half => halves[side],
                            Fit::Shrunk => {
                                let mut u = Aabb::EMPTY;
                                for (_, p) in list {
                                    u.grow_box(p);
                                }
                                u.intersection(&halves[side])
                            }
                        }
                    };
                    next.extend_from_slice(list);
                    offsets.push((held + next.len()) as u32);
                }
            }
            items.push(next.iter().map(|e| e.0).collect());
            held += next.len();
            std::mem::swap(&mut entries, &mut next);
        }
        progress.report(ProgressStage::BoxLevels, 1.0)?;
        Ok(LevelTree { levels, split, fit, boxes, cuts, offsets, items })
    }

    pub fn levels(&self) -> u32 {
        self.levels
    }

    /// Bytes the tree holds: boxes, cuts, offsets and the triangle lists of every level.
    pub fn heap_bytes(&self) -> usize {
        self.boxes.capacity() * std::mem::size_of::<Aabb>()
            + self.cuts.capacity() * std::mem::size_of::<(u8, f32)>()
            + self.items.capacity() * std::mem::size_of::<Box<[u32]>>()
            + (self.offsets.capacity() + self.items.iter().map(|l| l.len()).sum::<usize>()) * 4
    }

    pub fn split(&self) -> Split {
        self.split
    }

    pub fn fit(&self) -> Fit {
        self.fit
    }

    /// All `2^(levels+1) − 1` nodes.
    pub fn node_count(&self) -> usize {
        self.boxes.len()
    }

    /// The box of node `i`; [`Aabb::EMPTY`] for an empty node.
    pub fn node_box(&self, i: usize) -> Aabb {
        self.boxes[i]
    }

    /// The triangles node `i` holds (a triangle straddling a cut is in both children).
    pub fn node_triangles(&self, i: usize) -> &[u32] {
        let level = (i + 1).ilog2();
        let first = self.offsets[level_range(level).start] as usize;
        &self.items[level as usize][self.offsets[i] as usize - first..self.offsets[i + 1] as usize - first]
    }

    /// The plane node `i` was cut by: (axis 0/1/2, coordinate); `None` for a leaf or an empty node.
    pub fn node_cut(&self, i: usize) -> Option<(usize, f32)> {
        self.cuts.get(i).filter(|c| c.0 < 3).map(|&(a, c)| (a as usize, c))
    }

    /// Node indices of the deepest level.
    pub fn leaves(&self) -> std::ops::Range<usize> {
        level_range(self.levels)
    }

    /// The non-empty boxes of a level with their node index.
    pub fn level_boxes(&self, level: u32) -> impl Iterator<Item = (usize, Aabb)> + '_ {
        let range = if level <= self.levels { level_range(level) } else { 0..0 };
        range.map(move |i| (i, self.boxes[i])).filter(|(_, b)| !b.is_empty())
    }

    /// The non-empty boxes of a level as `[minx, miny, minz, maxx, maxy, maxz]` per box, for the
    /// viewer.
    pub fn level_box_array(&self, level: u32) -> Vec<f32> {
        let mut out = Vec::new();
        for (_, b) in self.level_boxes(level) {
            out.extend_from_slice(&[b.min.x, b.min.y, b.min.z, b.max.x, b.max.y, b.max.z]);
        }
        out
    }

    /// Σ volumes of the non-empty boxes of a level (what coverage divides by the model's).
    pub fn level_volume(&self, level: u32) -> f64 {
        self.level_boxes(level).map(|(_, b)| b.volume()).sum()
    }
}

/// Sends each entry of a node (triangle id, the box of its part in the node) to the halves
/// its part meets, with its part's box there: unchanged when the part lies strictly on one
/// side of the cut, clipped again from the triangle otherwise. A triangle that rounding loses
/// from both halves is kept in the half holding its part's centre.
fn split_entries(
    mesh: &Mesh,
    entries: &[(u32, Aabb)],
    axis: usize,
    cut: f32,
    halves: &[Aabb; 2],
    sides: &mut [Vec<(u32, Aabb)>; 2],
) {
    let regions = halves.map(to_d);
    for (t, part) in entries {
        let t = *t;
        if part.max[axis] < cut {
            sides[0].push((t, *part));
            continue;
        }
        if part.min[axis] > cut {
            sides[1].push((t, *part));
            continue;
        }
        let tri = mesh.corners(t as usize).map(|p| p.as_dvec3());
        let mut placed = false;
        for (side, (lo, hi)) in regions.iter().enumerate() {
            if let Some((mn, mx)) = clip_extent(&tri, *lo, *hi) {
                sides[side].push((t, Aabb::new(round_down(mn), round_up(mx))));
                placed = true;
            }
        }
        if !placed {
            // Rounding lost a measure-zero contact: keep it where its part in this node is (the
            // side of the part box's centre), with that part's box clamped to the half. Not by
            // the triangle's centroid, with its whole bbox: that can lie in the other half, far
            // from any point the node holds, and every descendant would list a triangle its box
            // does not meet (`tests/it/repro/level_tree_far_triangle.rs`).
            let side = if (part.min[axis] as f64 + part.max[axis] as f64) * 0.5 <= cut as f64 { 0 } else { 1 };
            let kept = part.intersection(&halves[side]);
            sides[side].push((t, if kept.is_empty() { *part } else { kept }));
        }
    }
}

fn to_d(b: Aabb) -> (DVec3, DVec3) {
    (b.min.as_dvec3(), b.max.as_dvec3())
}

fn round_down(p: DVec3) -> Vec3 {
    let f = |x: f64| {
        let y = x as f32;
        if y as f64 > x {
            y.next_down()
        } else {
            y
        }
    };
    Vec3::new(f(p.x), f(p.y), f(p.z))
}

fn round_up(p: DVec3) -> Vec3 {
    let f = |x: f64| {
        let y = x as f32;
        if (y as f64) < x {
            y.next_up()
        } else {
            y
        }
    };
    Vec3::new(f(p.x), f(p.y), f(p.z))
}

/// The bbox of the part of triangle `tri` inside the closed box `[lo, hi]`, or `None` when they
/// do not meet. Clips only against the planes the triangle's bbox crosses.
pub(crate) fn clip_extent(tri: &[DVec3; 3], lo: DVec3, hi: DVec3) -> Option<(DVec3, DVec3)> {
    let tmin = tri[0].min(tri[1]).min(tri[2]);
    let tmax = tri[0].max(tri[1]).max(tri[2]);
    if tmin.cmpgt(hi).any() || tmax.cmplt(lo).any() {
        return None;
    }
    if tmin.cmpge(lo).all() && tmax.cmple(hi).all() {
        return Some((tmin, tmax));
    }
    let mut poly = [DVec3::ZERO; 9];
    let mut n = 3;
    poly[..3].copy_from_slice(tri);
    let mut tmp = [DVec3::ZERO; 9];
    for axis in 0..3 {
        if tmin[axis] < lo[axis] {
            n = clip_plane(&poly[..n], &mut tmp, axis, lo[axis], true);
            std::mem::swap(&mut poly, &mut tmp);
            if n == 0 {
                return None;
            }
        }
        if tmax[axis] > hi[axis] {
            n = clip_plane(&poly[..n], &mut tmp, axis, hi[axis], false);
            std::mem::swap(&mut poly, &mut tmp);
            if n == 0 {
                return None;
            }
        }
    }
    let mut mn = poly[0];
    let mut mx = poly[0];
    for p in &poly[1..n] {
        mn = mn.min(*p);
        mx = mx.max(*p);
    }
    Some((mn.max(lo), mx.min(hi)))
}

/// One Sutherland–Hodgman step: keeps `p[axis] >= c` (`keep_above`) or `p[axis] <= c`.
fn clip_plane(poly: &[DVec3], out: &mut [DVec3; 9], axis: usize, c: f64, keep_above: bool) -> usize {
    let inside = |p: &DVec3| if keep_above { p[axis] >= c } else { p[axis] <= c };
    let mut n = 0;
    for k in 0..poly.len() {
        let cur = poly[k];
        let next = poly[(k + 1) % poly.len()];
        let (ci, ni) = (inside(&cur), inside(&next));
        if ci && n < 9 {
            out[n] = cur;
            n += 1;
        }
        if ci != ni && n < 9 {
            let t = (c - cur[axis]) / (next[axis] - cur[axis]);
            let mut p = cur + (next - cur) * t;
            p[axis] = c;
            out[n] = p;
            n += 1;
        }
    }
    n
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::volume::coverage;

    fn cube() -> Mesh {
        crate::testing::cube(1.0, Vec3::ZERO)
    }

    #[test]
    fn layout_indices() {
        assert_eq!(node_count(0), 1);
        assert_eq!(node_count(12), 8191);
        assert_eq!(level_range(0), 0..1);
        assert_eq!(level_range(3), 7..15);
        let t = LevelTree::build(&cube(), 3, Split::Varying, Fit::Half).unwrap();
        assert_eq!(t.node_count(), 15);
        assert_eq!(t.leaves(), 7..15);
        // Every child box lies in its parent at 2i+1 / 2i+2, on its side of the cut.
        for i in 0..7 {
            let (axis, cut) = t.node_cut(i).unwrap();
            let (a, b) = (t.node_box(2 * i + 1), t.node_box(2 * i + 2));
            assert_eq!(a.max[axis], cut);
            assert_eq!(b.min[axis], cut);
            assert_eq!(a.union(&b), t.node_box(i));
        }
    }

    #[test]
    fn cube_coverage_is_closed_form() {
        // The varying rule on a cube cuts x, y, z in turn: the same cells as the fixed one.
        for split in [Split::Varying, Split::Fixed] {
            let half = LevelTree::build(&cube(), 6, split, Fit::Half).unwrap();
            let shrunk = LevelTree::build(&cube(), 6, split, Fit::Shrunk).unwrap();
            for level in 0..=3 {
                assert_eq!(coverage(half.level_volume(level), 1.0), Some(1.0));
                assert_eq!(coverage(shrunk.level_volume(level), 1.0), Some(1.0));
            }
            // 4×4×4 cells: the 8 inner ones are empty.
            assert_eq!(half.level_boxes(6).count(), 56);
            assert!((half.level_volume(6) - 56.0 / 64.0).abs() < 1e-12);
            // Shrunk: a cell touching one face is flat; only edge and corner cells keep volume.
            assert!((shrunk.level_volume(6) - 32.0 / 64.0).abs() < 1e-12, "{split:?}");
        }
    }

    #[test]
    fn clipping_rejects_a_sliver_whose_bbox_overlaps() {
        // A thin diagonal triangle from (0,0,0) to (4,4,0): its bbox covers [0,4]², the box
        // [3,4]×[0,1] does not meet it.
        let tri = [DVec3::ZERO, DVec3::new(4.0, 4.0, 0.0), DVec3::new(4.0, 4.1, 0.0)];
        assert!(clip_extent(&tri, DVec3::new(3.0, 0.0, -1.0), DVec3::new(4.0, 1.0, 1.0)).is_none());
        let (mn, mx) = clip_extent(&tri, DVec3::new(1.0, 0.0, -1.0), DVec3::new(2.0, 5.0, 1.0)).unwrap();
        assert!((mn.x - 1.0).abs() < 1e-12 && (mx.x - 2.0).abs() < 1e-12);
        assert!(mn.y >= 1.0 - 1e-12 && mx.y <= 2.0 * 4.1 / 4.0 + 1e-12);
    }

    #[test]
    fn bad_input_is_an_error_not_a_panic() {
        for levels in [13, 63, 64, u32::MAX] {
            let e = LevelTree::build(&cube(), levels, Split::Fixed, Fit::Half);
            assert!(matches!(e, Err(Error::InvalidArgument(_))), "{levels}");
        }
        // Coordinates near the f32 limit (extents overflow in f32): a tree, every box finite.
        let p = [Vec3::splat(-3.3e38), Vec3::new(3.3e38, -3.3e38, 0.0), Vec3::new(0.0, 3.3e38, 3.3e38)];
        let m = Mesh::new(p.to_vec(), vec![[0, 1, 2]], vec![0], vec![crate::mesh::Part { name: None, color: None }])
            .unwrap();
        for fit in [Fit::Half, Fit::Shrunk] {
            let t = LevelTree::build(&m, 12, Split::Varying, fit).unwrap();
            assert!(t.level_boxes(12).all(|(_, b)| b.min.is_finite() && b.max.is_finite()));
            assert!(t.level_boxes(12).count() > 0);
        }
    }

    #[test]
    fn each_node_lists_its_parents_triangles_that_reach_it_and_levels_are_stored_exactly() {
        let t = LevelTree::build(&cube(), 5, Split::Varying, Fit::Shrunk).unwrap();
        assert_eq!(t.node_triangles(0), (0..12).collect::<Vec<u32>>());
        let mut listed = 12;
        for i in 1..t.node_count() {
            let (own, parent) = (t.node_triangles(i), t.node_triangles((i - 1) / 2));
            assert!(own.iter().all(|x| parent.contains(x)), "{i}");
            assert!(own.windows(2).all(|w| w[0] < w[1]), "{i}");
            listed += own.len();
        }
        for i in 0..t.node_count() - t.leaves().len() {
            let kids = [t.node_triangles(2 * i + 1), t.node_triangles(2 * i + 2)].concat();
            assert!(t.node_triangles(i).iter().all(|x| kids.contains(x)), "{i}");
        }
        // The lists and nothing more: no level's array is larger than its entries.
        let n = t.node_count();
        let fixed =
            n * std::mem::size_of::<Aabb>() + (n - t.leaves().len()) * 8 + 6 * std::mem::size_of::<Box<[u32]>>();
        assert_eq!(t.heap_bytes(), fixed + (n + 1 + listed) * 4);
    }

    #[test]
    fn empty_mesh_gives_empty_boxes() {
        let m = Mesh::new(vec![], vec![], vec![], vec![]).unwrap();
        let t = LevelTree::build(&m, 2, Split::Varying, Fit::Shrunk).unwrap();
        assert!(t.node_box(0).is_empty());
        assert_eq!(t.level_boxes(0).count(), 0);
    }
}
