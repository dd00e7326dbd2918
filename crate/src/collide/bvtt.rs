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
//! query allocates nothing but its output.

use super::predicates::triangles_intersect;
use super::{CollideStats, Collision, Frames};
use crate::bvh::{Bvh, Node, MAX_DEPTH, MAX_LEAF};
use crate::mesh::Mesh;
use glam::{DMat4, DVec3, Vec3, Vec3A};

const STACK: usize = 2 * MAX_DEPTH + 8;
/// Entries of the per-query cache of B's world triangles.
const CACHE: usize = 256;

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

/// All intersecting triangle pairs of A (posed by `pose_a`) and B (posed by `pose_b`).
pub fn collide(a: &Mesh, bvh_a: &Bvh, pose_a: DMat4, b: &Mesh, bvh_b: &Bvh, pose_b: DMat4) -> Collision {
    debug_assert_eq!(a.triangles().len(), bvh_a.tri_ids().len());
    debug_assert_eq!(b.triangles().len(), bvh_b.tri_ids().len());
    let mut stats = CollideStats::default();
    let mut pairs = Vec::new();
    let (na, nb) = (bvh_a.nodes(), bvh_b.nodes());
    if na.is_empty() || nb.is_empty() {
        return Collision::finish(pairs, stats);
    }
    let frames = Frames::new(pose_a, pose_b, &bvh_a.root_box(), &bvh_b.root_box());
    let ca = bvh_a.leaf_corners();
    let cb = bvh_b.leaf_corners();
    let (ida, idb) = (bvh_a.tri_ids(), bvh_b.tri_ids());
    // World corners of B's triangles, cached by leaf slot (direct-mapped): a B triangle meets
    // many A leaves in a row, and its world corners cost three f64 affine maps.
    let mut cache = [(u32::MAX, [DVec3::ZERO; 3]); CACHE];

    let mut stack = [Item { bmin: Vec3A::ZERO, bmax: Vec3A::ZERO, a: 0, b: 0 }; STACK];
    let (rmin, rmax) = node_box(&nb[0]);
    let (root_min, root_max) = frames.map_box_simd(rmin, rmax);
    stats.box_tests += 1;
    let (amin, amax) = node_box(&na[0]);
    if !overlap(amin, amax, root_min, root_max) {
        return Collision::finish(pairs, stats);
    }
    stack[0] = Item { bmin: root_min, bmax: root_max, a: 0, b: 0 };
    let mut sp = 1usize;
    let mut box_tests = 1u64;
    let mut tri_box_tests = 0u64;
    let mut exact_tests = 0u64;
    // A leaf's triangle boxes, computed once per leaf pair.
    let mut boxes_a = [(Vec3A::ZERO, Vec3A::ZERO); MAX_LEAF];
    while sp > 0 {
        sp -= 1;
        let it = stack[sp];
        let x: &Node = &na[it.a as usize];
        let y: &Node = &nb[it.b as usize];
        let (xmin, xmax) = node_box(x);
        match (x.is_leaf(), y.is_leaf()) {
            (true, true) => {
                let ra = x.tri_range();
                for (k, sa) in ra.clone().enumerate() {
                    boxes_a[k] = tri_box(&ca[sa]);
                }
                for sb in y.tri_range() {
                    let tb = &cb[sb];
                    let (bmin, bmax) = frames.map_triangle_box(tb);
                    tri_box_tests += 1;
                    if !overlap(xmin, xmax, bmin, bmax) {
                        continue;
                    }
                    let mut wb: Option<[DVec3; 3]> = None;
                    for (k, sa) in ra.clone().enumerate() {
                        let (amin, amax) = boxes_a[k];
                        tri_box_tests += 1;
                        if !overlap(amin, amax, bmin, bmax) {
                            continue;
                        }
                        exact_tests += 1;
                        let wb = *wb.get_or_insert_with(|| {
                            let e = &mut cache[sb % CACHE];
                            if e.0 != sb as u32 {
                                *e = (sb as u32, frames.world_b(tb));
                            }
                            e.1
                        });
                        if triangles_intersect(&frames.world_a(&ca[sa]), &wb) {
                            pairs.push([ida[sa], idb[sb]]);
                        }
                    }
                }
            }
            (a_leaf, b_leaf) => {
                let split_a = b_leaf || (!a_leaf && half_area(xmin, xmax) >= half_area(it.bmin, it.bmax));
                if split_a {
                    let l = x.index as usize;
                    for c in [l + 1, l] {
                        let (cmin, cmax) = node_box(&na[c]);
                        box_tests += 1;
                        if overlap(cmin, cmax, it.bmin, it.bmax) {
                            stack[sp] = Item { a: c as u32, ..it };
                            sp += 1;
                        }
                    }
                } else {
                    let l = y.index as usize;
                    for c in [l + 1, l] {
                        let (cmin, cmax) = node_box(&nb[c]);
                        let (bmin, bmax) = frames.map_box_simd(cmin, cmax);
                        box_tests += 1;
                        if overlap(xmin, xmax, bmin, bmax) {
                            stack[sp] = Item { bmin, bmax, a: it.a, b: c as u32 };
                            sp += 1;
                        }
                    }
                }
            }
        }
    }
    stats.box_tests = box_tests;
    stats.triangle_box_tests = tri_box_tests;
    stats.exact_tests = exact_tests;
    Collision::finish(pairs, stats)
}
