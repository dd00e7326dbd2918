//! The 2012 method over the 2012 level trees (`bvh::levels`), at a level `L` of each tree (its
//! leaf level, or a shallower one of a deeper tree: the first levels of a tree do not depend on
//! its depth, so the answer is the same): for every level-`L` box of A and every one of B that
//! overlap (B's leaf boxes mapped into A's frame as the box of the mapped box,
//! padded like bvtt's), each triangle of A's leaf whose box overlaps B's leaf box is tested
//! exactly against each triangle of B's leaf. Straddling triangles sit in several leaves, so the
//! pairs are de-duplicated at the end. Quadratic in the number of non-empty leaves, as in 2012:
//! the cost of the leaf-pair loop against the cost of the triangle loops is the U-shaped curve
//! over levels 0–12.

use super::predicates::triangles_intersect;
use super::{triangle_box, world_point, CollideStats, Collision, Frames};
use crate::bounds::Aabb;
use crate::bvh::levels::LevelTree;
use crate::mesh::Mesh;
use glam::{DMat4, DVec3};

/// The nodes of `level` that hold triangles, with their boxes.
fn leaves(tree: &LevelTree, level: u32) -> impl Iterator<Item = (usize, Aabb)> + '_ {
    tree.level_boxes(level).filter(|&(i, _)| !tree.node_triangles(i).is_empty())
}

type Leaves = Vec<(usize, Aabb)>;

/// Both leaf lists, B's mapped into A's frame (the trees' root boxes are the meshes' boxes,
/// kept: no O(n) scan of the mesh per query).
fn setup(tree_a: &LevelTree, pose_a: DMat4, tree_b: &LevelTree, pose_b: DMat4, level: u32) -> (Leaves, Leaves) {
    let frames = Frames::new(pose_a, pose_b, &tree_a.node_box(0), &tree_b.node_box(0));
    let la = leaves(tree_a, level).collect();
    let lb = leaves(tree_b, level).map(|(i, b)| (i, frames.map_box(&b))).collect();
    (la, lb)
}

/// An upper bound on the exact tests of [`collide`] at `level`: the leaf-pair loop without its
/// triangle loops, Σ over overlapping leaf pairs of (A's triangles × B's), plus the leaf pairs.
pub fn estimate(tree_a: &LevelTree, pose_a: DMat4, tree_b: &LevelTree, pose_b: DMat4, level: u32) -> f64 {
    let (la, lb) = setup(tree_a, pose_a, tree_b, pose_b, level);
    let mut sum = (la.len() * lb.len()) as f64;
    for &(i, ba) in &la {
        let na = tree_a.node_triangles(i).len() as f64;
        for &(j, bb) in &lb {
            if ba.overlaps(&bb) {
                sum += na * tree_b.node_triangles(j).len() as f64;
            }
        }
    }
    sum
}

/// All intersecting triangle pairs, by the 2012 leaf-box walk over the nodes of `level` (at
/// most the shallower tree's depth).
pub fn collide(
    a: &Mesh,
    tree_a: &LevelTree,
    pose_a: DMat4,
    b: &Mesh,
    tree_b: &LevelTree,
    pose_b: DMat4,
    level: u32,
) -> Collision {
    let mut stats = CollideStats::default();
    let mut pairs = Vec::new();
    if a.triangles().is_empty() || b.triangles().is_empty() {
        return Collision::finish(pairs, stats);
    }
    let (leaves_a, leaves_b) = setup(tree_a, pose_a, tree_b, pose_b, level);
    let boxes_a: Vec<Aabb> = (0..a.triangles().len()).map(|t| triangle_box(&a.corners(t))).collect();
    let world =
        |m: &Mesh, pose: &DMat4| -> Vec<DVec3> { m.positions().iter().map(|&v| world_point(pose, v)).collect() };
    let (wa, wb) = (world(a, &pose_a), world(b, &pose_b));
    let tri = |w: &[DVec3], t: [u32; 3]| t.map(|v| w[v as usize]);
    let (ta, tb) = (a.triangles(), b.triangles());
    for &(la, box_a) in &leaves_a {
        let tris_a = tree_a.node_triangles(la);
        for &(lb, box_b) in &leaves_b {
            stats.box_tests += 1;
            if !box_a.overlaps(&box_b) {
                continue;
            }
            let tris_b = tree_b.node_triangles(lb);
            for &i in tris_a {
                stats.triangle_box_tests += 1;
                if !boxes_a[i as usize].overlaps(&box_b) {
                    continue;
                }
                let t1 = tri(&wa, ta[i as usize]);
                for &j in tris_b {
                    stats.exact_tests += 1;
                    if triangles_intersect(&t1, &tri(&wb, tb[j as usize])) {
                        pairs.push([i, j]);
                    }
                }
            }
        }
    }
    Collision::finish(pairs, stats)
}
