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
use crate::bounds::Aabb;
use crate::bvh::{Bvh, Node, MAX_DEPTH};
use crate::mesh::Mesh;
use glam::{DMat4, DVec3, Vec3};

const STACK: usize = 2 * MAX_DEPTH + 8;
/// Entries of the per-query cache of B's world triangles.
const CACHE: usize = 256;

#[derive(Clone, Copy)]
struct Item {
    a: u32,
    b: u32,
    /// B's node box in A's frame.
    bmin: Vec3,
    bmax: Vec3,
}

#[inline(always)]
fn overlap(amin: Vec3, amax: Vec3, bmin: Vec3, bmax: Vec3) -> bool {
    amin.x <= bmax.x && bmin.x <= amax.x && amin.y <= bmax.y && bmin.y <= amax.y && amin.z <= bmax.z && bmin.z <= amax.z
}

#[inline(always)]
fn half_area(min: Vec3, max: Vec3) -> f32 {
    let s = max - min;
    s.x * s.y + s.y * s.z + s.z * s.x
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
    let boxes_a = bvh_a.leaf_boxes();
    // World corners of B's triangles, cached by leaf slot (direct-mapped): a B triangle meets
    // many A leaves in a row, and its world corners cost three f64 affine maps.
    let mut cache = [(u32::MAX, [DVec3::ZERO; 3]); CACHE];

    let mut stack = [Item { a: 0, b: 0, bmin: Vec3::ZERO, bmax: Vec3::ZERO }; STACK];
    let root_b = frames.map_box(&nb[0].bbox());
    stats.box_tests += 1;
    if !overlap(na[0].min, na[0].max, root_b.min, root_b.max) {
        return Collision::finish(pairs, stats);
    }
    stack[0] = Item { a: 0, b: 0, bmin: root_b.min, bmax: root_b.max };
    let mut sp = 1usize;
    let mut box_tests = 1u32;
    let mut tri_box_tests = 0u32;
    let mut exact_tests = 0u32;
    while sp > 0 {
        sp -= 1;
        let it = stack[sp];
        let x: &Node = &na[it.a as usize];
        let y: &Node = &nb[it.b as usize];
        match (x.is_leaf(), y.is_leaf()) {
            (true, true) => {
                for sb in y.tri_range() {
                    let tb = &cb[sb];
                    let bb = frames.map_triangle_box(tb);
                    tri_box_tests += 1;
                    if !overlap(x.min, x.max, bb.min, bb.max) {
                        continue;
                    }
                    let mut wb: Option<[DVec3; 3]> = None;
                    for sa in x.tri_range() {
                        let [amin, amax] = boxes_a[sa];
                        tri_box_tests += 1;
                        if !overlap(amin, amax, bb.min, bb.max) {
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
                let split_a = b_leaf || (!a_leaf && half_area(x.min, x.max) >= half_area(it.bmin, it.bmax));
                if split_a {
                    let l = x.index as usize;
                    for c in [l + 1, l] {
                        let n = &na[c];
                        box_tests += 1;
                        if overlap(n.min, n.max, it.bmin, it.bmax) {
                            stack[sp] = Item { a: c as u32, ..it };
                            sp += 1;
                        }
                    }
                } else {
                    let l = y.index as usize;
                    for c in [l + 1, l] {
                        let m: Aabb = frames.map_box(&nb[c].bbox());
                        box_tests += 1;
                        if overlap(x.min, x.max, m.min, m.max) {
                            stack[sp] = Item { a: it.a, b: c as u32, bmin: m.min, bmax: m.max };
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
