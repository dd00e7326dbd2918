//! The 2012 method over the 2012 level trees (`bvh::levels`), at a level `L` of each tree (its
//! leaf level, or a shallower one of a deeper tree: the first levels of a tree do not depend on
//! its depth, so the answer is the same): for every level-`L` box of A and every one of B that
//! overlap (B's leaf boxes mapped into A's frame as the box of the mapped box,
//! padded like bvtt's), each triangle of A's leaf whose box overlaps B's leaf box is tested
//! exactly against each triangle of B's leaf. Straddling triangles sit in several leaves, so the
//! pairs are de-duplicated at the end. Quadratic in the number of non-empty leaves, as in 2012:
//! the cost of the leaf-pair loop against the cost of the triangle loops is the U-shaped curve
//! over levels 0–12.
//!
//! That quadratic loop is the one long call of a live drag (a level-0 query of two 100k meshes
//! is 1e10 exact tests), so [`collide_with_progress`] reports every few thousand tests and stops
//! when told to; it keeps no state, so a cancelled query leaves nothing behind.

use super::predicates::triangles_intersect;
use super::{triangle_box, world_point, CollideStats, Collision, Frames};
use crate::bounds::Aabb;
use crate::bvh::levels::LevelTree;
use crate::error::Result;
use crate::mesh::Mesh;
use crate::progress::{Progress, ProgressStage};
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

/// An upper bound on the exact tests of [`collide_with_progress`] at `level`: the leaf-pair loop without its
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

/// Tests (box, triangle–box, exact) between two progress reports: a few ms of the inner loop.
const REPORT_EVERY: u64 = 1 << 16;

/// All intersecting triangle pairs, by the 2012 leaf-box walk over the nodes of `level` (at
/// most the shallower tree's depth), reporting [`ProgressStage::Colliding`] (the share of A's leaves done, and of the
/// current leaf's triangles) every [`REPORT_EVERY`] tests; `Err(Cancelled)` when the callback
/// says stop.
#[allow(clippy::too_many_arguments)]
pub fn collide_with_progress(
    a: &Mesh,
    tree_a: &LevelTree,
    pose_a: DMat4,
    b: &Mesh,
    tree_b: &LevelTree,
    pose_b: DMat4,
    level: u32,
    progress: &mut Progress,
) -> Result<Collision> {
    let mut stats = CollideStats::default();
    let mut pairs = Vec::new();
    if a.triangles().is_empty() || b.triangles().is_empty() {
        return Ok(Collision::finish(pairs, stats));
    }
    let (leaves_a, leaves_b) = setup(tree_a, pose_a, tree_b, pose_b, level);
    let boxes_a: Vec<Aabb> = (0..a.triangles().len()).map(|t| triangle_box(&a.corners(t))).collect();
    let world =
        |m: &Mesh, pose: &DMat4| -> Vec<DVec3> { m.positions().iter().map(|&v| world_point(pose, v)).collect() };
    let (wa, wb) = (world(a, &pose_a), world(b, &pose_b));
    let tri = |w: &[DVec3], t: [u32; 3]| t.map(|v| w[v as usize]);
    let (ta, tb) = (a.triangles(), b.triangles());
    let work = |s: &CollideStats| s.box_tests + s.triangle_box_tests + s.exact_tests;
    let mut next_report = REPORT_EVERY;
    let n_leaves = leaves_a.len() as f64;
    for (k, &(la, box_a)) in leaves_a.iter().enumerate() {
        let tris_a = tree_a.node_triangles(la);
        for &(lb, box_b) in &leaves_b {
            stats.box_tests += 1;
            if !box_a.overlaps(&box_b) {
                continue;
            }
            let tris_b = tree_b.node_triangles(lb);
            for (n, &i) in tris_a.iter().enumerate() {
                if work(&stats) >= next_report {
                    next_report = work(&stats) + REPORT_EVERY;
                    let within = n as f64 / tris_a.len() as f64;
                    progress.report(ProgressStage::Colliding, (k as f64 + within) / n_leaves)?;
                }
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
        if work(&stats) >= next_report {
            next_report = work(&stats) + REPORT_EVERY;
            progress.report(ProgressStage::Colliding, (k + 1) as f64 / n_leaves)?;
        }
    }
    Ok(Collision::finish(pairs, stats))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bvh::levels::{Fit, Split};
    use crate::error::Error;
    use crate::testing::uv_sphere_obj;
    use glam::DVec3;

    /// Two 528-triangle balls, the second moved half a radius along x: at level 0 the loop is
    /// 528 × 528 exact tests, several reports' worth.
    fn pair() -> (Mesh, LevelTree, DMat4) {
        let obj = uv_sphere_obj(24, 12);
        let m = crate::obj::load(obj.as_bytes(), &Default::default(), &mut Progress::none()).unwrap().mesh;
        let tree = LevelTree::build(&m, 4, Split::Varying, Fit::Shrunk).unwrap();
        (m, tree, DMat4::from_translation(DVec3::new(0.5, 0.0, 0.0)))
    }

    #[test]
    fn reports_rising_fractions_and_answers_as_without_progress() {
        let (m, tree, pose) = pair();
        for level in [0, 2, 4] {
            let mut seen = Vec::new();
            let mut f = |stage: ProgressStage, x: f64| {
                assert_eq!(stage, ProgressStage::Colliding);
                seen.push(x);
                true
            };
            let got =
                collide_with_progress(&m, &tree, DMat4::IDENTITY, &m, &tree, pose, level, &mut Progress::new(&mut f));
            let none = &mut Progress::none();
            let want = collide_with_progress(&m, &tree, DMat4::IDENTITY, &m, &tree, pose, level, none).unwrap();
            assert!(!want.pairs.is_empty());
            assert_eq!(got.unwrap(), want);
            let work = want.stats.box_tests + want.stats.triangle_box_tests + want.stats.exact_tests;
            // A report every REPORT_EVERY tests, late by at most one row of B (528 tests and a
            // triangle–box test) or one leaf's box tests (16 at level 4).
            let (most, least) = (work / REPORT_EVERY, (work / (REPORT_EVERY + 545)).saturating_sub(1));
            let n = seen.len() as u64;
            assert!((least..=most).contains(&n), "level {level}: {n} reports for {work} tests");
            // Level 0 is one leaf pair: the reports come from inside it.
            assert!(level > 0 || n >= 2, "{n}");
            assert!(seen.windows(2).all(|w| w[0] <= w[1]) && seen.iter().all(|x| (0.0..=1.0).contains(x)), "{seen:?}");
        }
    }

    #[test]
    fn stops_at_the_report_that_says_stop() {
        let (m, tree, pose) = pair();
        let mut calls = 0;
        let mut f = |_: ProgressStage, _: f64| {
            calls += 1;
            calls < 2
        };
        let r = collide_with_progress(&m, &tree, DMat4::IDENTITY, &m, &tree, pose, 0, &mut Progress::new(&mut f));
        assert_eq!(r, Err(Error::Cancelled));
        assert_eq!(calls, 2);
    }
}
