//! The 2012 project's simplification, reproduced faithfully.
//!
//! One pass: every live triangle gets a flatness, the mean of the dot products between its unit
//! normal and the unit normals of the triangles around its **first** vertex (itself included, as
//! in 2012); the list is sorted flattest (closest to 1) first, ties by triangle id. Walking it,
//! each triangle not yet touched in this pass collapses its edge first→second vertex: both
//! become one vertex (the first's id) at the midpoint; the triangles holding both vertices (the
//! intersection of the two vertices' triangle lists: the edge's one or two triangles) are
//! deleted, those of the second vertex are rewired to the first, and every triangle of both
//! lists is marked touched, so it neither collapses nor moves again... except through its other
//! vertices, as in 2012. Deleted triangles are compacted away at the end of the pass.
//!
//! Nothing guards the surface, so a pass can fold it (a triangle's normal turning over) or pinch
//! it (an edge shared by more than two triangles). Both are counted in the [`Stage`].
//!
//! Why one CSR built at the start of a pass is enough: a triangle that holds a merged vertex is
//! touched, so a later collapse never involves a merged vertex; the triangles around any vertex
//! it does involve are therefore still its first triangles (minus deleted ones).

use super::collapse::{compact, has_repeat, unit_normal};
use super::{stop, Simplified, Stage, StopReason};
use crate::clock::now_ms;
use crate::error::Result;
use crate::mesh::Mesh;
use crate::progress::{Progress, ProgressStage};
use crate::topology::Topology;

/// Flatness of every triangle (see the module comment); a triangle with no area scores 0.
pub fn flatness(mesh: &Mesh) -> Vec<f64> {
    let normals: Vec<_> = (0..mesh.triangles().len()).map(|t| unit_normal(mesh.corners(t))).collect();
    let csr = mesh.vertex_triangles();
    mesh.triangles()
        .iter()
        .enumerate()
        .map(|(t, tri)| {
            let around = csr.row(tri[0] as usize);
            let sum: f64 = around.iter().map(|&s| normals[t].dot(normals[s as usize])).sum();
            sum / around.len() as f64
        })
        .collect()
}

/// Exactly one 2012 pass. `Stage::pass` is 1; [`super::simplify`] numbers its passes.
/// Triangles with a repeated vertex in the input are dropped (they have no edge to collapse).
pub fn classic_pass(mesh: &Mesh) -> (Mesh, Stage) {
    let n = mesh.triangles().len();
    let mut pos = mesh.positions().to_vec();
    let mut tris = mesh.triangles().to_vec();
    let csr = mesh.vertex_triangles();
    let before: Vec<_> = (0..n).map(|t| unit_normal(mesh.corners(t))).collect();
    let flat = flatness(mesh);
    let mut order: Vec<u32> = (0..n as u32).collect();
    // Stable: equal flatness keeps triangle order.
    order.sort_by(|&x, &y| flat[y as usize].total_cmp(&flat[x as usize]));

    let mut alive: Vec<bool> = tris.iter().map(|t| !has_repeat(t)).collect();
    let mut touched: Vec<bool> = alive.iter().map(|a| !a).collect();
    let mut collapses = 0;
    for &t in &order {
        let t = t as usize;
        if touched[t] {
            continue;
        }
        collapses += 1;
        let [a, b, _] = tris[t];
        for &s in csr.row(a as usize) {
            let s = s as usize;
            if alive[s] && tris[s].contains(&b) {
                alive[s] = false;
            }
            touched[s] = true;
        }
        for &s in csr.row(b as usize) {
            let s = s as usize;
            if alive[s] {
                for v in &mut tris[s] {
                    if *v == b {
                        *v = a;
                    }
                }
            }
            touched[s] = true;
        }
        // Halved before the sum: `(a + b) * 0.5` overflows f32 near its limit (±3e38 → ∞).
        // Halving is exact, so elsewhere this is the same f32 as before, and the 2012 stage
        // counts are unchanged.
        pos[a as usize] = pos[a as usize] * 0.5 + pos[b as usize] * 0.5;
    }

    let folds = (0..n)
        .filter(|&t| alive[t] && before[t] != glam::DVec3::ZERO)
        .filter(|&t| before[t].dot(unit_normal(tris[t].map(|v| pos[v as usize]))) < 0.0)
        .count();
    let out = compact(mesh, &pos, &tris, &alive);
    let nm_before = Topology::of(mesh).non_manifold_edges;
    let nm_after = Topology::of(&out).non_manifold_edges;
    let stage = Stage {
        pass: 1,
        triangles: out.triangles().len(),
        collapses,
        folds,
        non_manifold_created: nm_after.saturating_sub(nm_before),
    };
    (out, stage)
}

/// Passes until `count` is reached (or exactly `passes` passes, ignoring `count`; a pass that
/// removes nothing ends it). The one pass loop: `simplify` and the workspace (which keeps each
/// stage's mesh for its error, through `after_pass`) both run it. Returns the result and the
/// milliseconds spent in the passes themselves (`after_pass` not counted).
pub(crate) fn run_passes(
    mesh: &Mesh,
    count: Option<usize>,
    passes: Option<u32>,
    progress: &mut Progress,
    mut after_pass: impl FnMut(&Mesh),
) -> Result<(Simplified, f64)> {
    let n = mesh.triangles().len();
    let t0 = now_ms();
    let mut current = compact(mesh, mesh.positions(), mesh.triangles(), &vec![true; n]);
    let mut ms = now_ms() - t0;
    let mut stages: Vec<Stage> = Vec::new();
    let reason: StopReason = loop {
        match passes {
            Some(k) if stages.len() as u32 >= k => break stop::PASSES_DONE,
            None if count.is_some_and(|c| current.triangles().len() <= c) => {
                break if stages.is_empty() { stop::AT_OR_ABOVE_INPUT } else { stop::TARGET_REACHED };
            }
            None if count.is_none() => break stop::AT_OR_ABOVE_INPUT,
            _ => {}
        }
        let frac = match passes {
            Some(k) => stages.len() as f64 / k as f64,
            None => stages.len() as f64 / (stages.len() + 1) as f64,
        };
        progress.report(ProgressStage::ClassicPass, frac)?;
        let t0 = now_ms();
        let (next, mut stage) = classic_pass(&current);
        ms += now_ms() - t0;
        if next.triangles().len() == current.triangles().len() {
            break stop::PASS_REMOVED_NOTHING;
        }
        stage.pass = stages.len() as u32 + 1;
        stages.push(stage);
        after_pass(&next);
        current = next;
    };
    let simplified = Simplified {
        triangles_in: n,
        triangles_out: current.triangles().len(),
        vertices_out: current.positions().len(),
        mesh: current,
        method: super::Method::Classic,
        collapses: stages.iter().map(|s| s.collapses).sum(),
        stop: reason,
        max_error_estimate: 0.0,
        curve: Vec::new(),
        measured_error: None,
        stages,
        pruned: Default::default(),
    };
    Ok((simplified, ms))
}

/// [`run_passes`] without a hook.
pub(crate) fn simplify(
    mesh: &Mesh,
    count: Option<usize>,
    passes: Option<u32>,
    progress: &mut Progress,
) -> Result<Simplified> {
    Ok(run_passes(mesh, count, passes, progress, |_| {})?.0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::Part;
    use glam::Vec3;

    /// The grid of the test below (z = 0, every square cut by a `\` diagonal):
    ///
    /// ```text
    ///  6---7---8      T0 = [0,1,3]  T1 = [1,4,3]  T2 = [1,2,4]  T3 = [2,5,4]
    ///  | \ | \ |      T4 = [3,4,6]  T5 = [4,7,6]  T6 = [4,5,7]  T7 = [5,8,7]
    ///  3---4---5
    ///  | \ | \ |      all flat: flatness 1 everywhere, so the walk is T0..T7
    ///  0---1---2
    /// ```
    ///
    /// By hand: T0 collapses 0←1 at (0.5,0); T0 goes, T1 → [0,4,3], T2 → [0,2,4]; T0-T2 touched.
    /// T3 collapses 2←5 at (2,0.5); T3 goes, T6 → [4,2,7], T7 → [2,8,7]; T2,T3,T6,T7 touched.
    /// T4 collapses 3←4 at (0.5,1); T1 and T4 go (both hold 3 and 4), T2 → [0,2,3],
    /// T5 → [3,7,6], T6 → [3,2,7]. T5-T7 are touched: the pass ends with T2, T5, T6, T7 over the
    /// vertices 0,2,3,6,7,8, renumbered 0..5.
    fn grid3() -> Mesh {
        let mut p = Vec::new();
        for y in 0..3 {
            for x in 0..3 {
                p.push(Vec3::new(x as f32, y as f32, 0.0));
            }
        }
        let t = vec![[0, 1, 3], [1, 4, 3], [1, 2, 4], [2, 5, 4], [3, 4, 6], [4, 7, 6], [4, 5, 7], [5, 8, 7]];
        let parts = vec![0, 0, 0, 0, 1, 1, 1, 1];
        let names = ["bottom", "top"].map(|n| Part { name: Some(n.into()), color: None });
        Mesh::new(p, t, parts, names.to_vec()).unwrap()
    }

    #[test]
    fn one_pass_on_the_ascii_grid_matches_the_hand_result() {
        let (out, stage) = classic_pass(&grid3());
        assert_eq!(out.triangles(), &[[0, 1, 2], [2, 4, 3], [2, 1, 4], [1, 5, 4]]);
        assert_eq!(
            out.positions(),
            &[
                Vec3::new(0.5, 0.0, 0.0),
                Vec3::new(2.0, 0.5, 0.0),
                Vec3::new(0.5, 1.0, 0.0),
                Vec3::new(0.0, 2.0, 0.0),
                Vec3::new(1.0, 2.0, 0.0),
                Vec3::new(2.0, 2.0, 0.0),
            ]
        );
        assert_eq!(out.triangle_parts(), &[0, 1, 1, 1], "T2 was in the bottom part, T5-T7 in the top");
        assert_eq!(out.parts().len(), 2);
        assert_eq!(stage, Stage { pass: 1, triangles: 4, collapses: 3, folds: 0, non_manifold_created: 0 });
    }

    /// The smell: `collapses` of a classic run counted its passes. The hand-worked pass above
    /// collapses three edges (T0, T3, T4); a run's total is its stages' sum.
    #[test]
    fn collapses_count_edges_not_passes() {
        let r = simplify(&grid3(), None, Some(2), &mut Progress::none()).unwrap();
        assert_eq!(r.stages[0].collapses, 3);
        assert!(r.stages.len() == 2 && r.stages[1].collapses >= 1, "{:?}", r.stages);
        assert_eq!(r.collapses, r.stages.iter().map(|s| s.collapses).sum::<usize>());
    }

    #[test]
    fn flattest_triangle_goes_first() {
        // Lift the centre: only T0 (vertex 0 sees only T0) stays perfectly flat.
        let m = grid3();
        let mut p = m.positions().to_vec();
        p[4].z = 1.0;
        let m = Mesh::new(p, m.triangles().to_vec(), m.triangle_parts().to_vec(), m.parts().to_vec()).unwrap();
        let f = flatness(&m);
        assert_eq!(f[0], 1.0, "vertex 0 has only T0 around it");
        assert!(f.iter().skip(1).all(|&x| x < 1.0), "{f:?}");
    }

    #[test]
    fn folds_are_counted() {
        // A thin spike: collapsing 0→1 drags vertex 0 past the far side of triangle [0,2,3].
        //   3
        //   |\
        //   | \ 2 is at (1,0); 0 at (0.2, 0.1) collapses toward 1 at (4,0): midpoint (2.1, 0.05),
        //   0--2    which lies beyond the edge 2-3, so [0,2,3] turns over.
        let p = vec![
            Vec3::new(0.2, 0.1, 0.0),
            Vec3::new(4.0, 0.0, 0.0),
            Vec3::new(1.0, 0.0, 0.0),
            Vec3::new(0.0, 1.0, 0.0),
        ];
        let t = vec![[0, 1, 2], [0, 2, 3]];
        // Both have flatness 0 (opposite normals around vertex 0), so T0 goes first.
        let m = Mesh::new(p, t, vec![0, 0], vec![Part { name: None, color: None }]).unwrap();
        let (out, stage) = classic_pass(&m);
        assert_eq!(out.triangles().len(), 1);
        assert_eq!(stage.folds, 1);
    }

    #[test]
    fn pinches_are_counted() {
        // T0 = [0,1,5] and everything around vertex 0 face -z, so T0 (id 0 among the ties at
        // flatness 1) goes first: 1 merges into 0 and T3 = [1,3,2] becomes [0,3,2], the third
        // triangle on edge 0-2 (with T1 and T2).
        let p = vec![
            Vec3::new(0.0, 0.0, 0.0),
            Vec3::new(1.0, 0.0, 0.0),
            Vec3::new(0.5, 1.0, 0.0),
            Vec3::new(1.0, 1.0, 0.0),
            Vec3::new(-0.5, 0.5, 0.0),
            Vec3::new(0.5, -1.0, 0.0),
        ];
        let t = vec![[0, 1, 5], [0, 2, 3], [0, 4, 2], [1, 3, 2]];
        let m = Mesh::new(p, t, vec![0; 4], vec![Part { name: None, color: None }]).unwrap();
        assert_eq!(Topology::of(&m).non_manifold_edges, 0);
        let (out, stage) = classic_pass(&m);
        assert_eq!(out.triangles().len(), 3);
        assert_eq!(stage.non_manifold_created, 1, "{:?}", out.triangles());
    }
}
