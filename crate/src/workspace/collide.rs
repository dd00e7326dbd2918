//! Workspace operations for collide (see `crate::collide`).
//!
//! Each entry's transform is its pose; each mesh's trees come from its cache (built on first
//! use, shared by copies, never rebuilt for a new transform). A report keeps the query time
//! (`ms`) apart from the time spent building trees in this call (`build_ms`, 0 once cached), so
//! a drag shows what a query costs.
//!
//! - [`Workspace::collide`]: every intersecting triangle pair of two entries.
//! - [`Workspace::colliding_models`]: which pairs of entries among several collide (the scene
//!   list), each pair first checked by the boxes of the placed models.
//! - [`Workspace::collide_levels`]: the 2012 experiment, classic at levels 0–12 for both split
//!   rules beside bvtt, skipping a level whose work would be too large.

use super::{MeshId, Workspace};
use crate::bounds::Aabb;
use crate::bvh::levels::{Fit, LevelTree, Split, MAX_LEVELS};
use crate::clock::now_ms;
use crate::collide::{self, classic, CollideStats, Frames};
use crate::error::{Error, Result};
use crate::progress::Progress;
use crate::schema::DEFAULTS;
use glam::{DMat4, DVec3};
use serde::{Deserialize, Serialize};
use std::rc::Rc;
use tsify_next::Tsify;

/// Which traversal answers a query. Every method returns the same pairs.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize, Tsify)]
#[serde(tag = "kind", rename_all = "camelCase")]
#[tsify(missing_as_null, from_wasm_abi, into_wasm_abi)]
pub enum CollideMethod {
    /// Both SAH trees descended together (the default).
    #[default]
    Bvtt,
    /// The 2012 leaf-box walk over level trees (shrunk boxes, as the app shows them).
    Classic { levels: u32, split: Split },
}

/// What one query between two entries found and what it cost.
#[derive(Debug, Clone, PartialEq, Serialize, Tsify)]
#[serde(rename_all = "camelCase")]
#[tsify(missing_as_null, into_wasm_abi)]
pub struct CollideReport {
    /// `[triangle of a, triangle of b]`, sorted, no duplicates. Not serialized: the binding
    /// hands it over as a typed array.
    #[serde(skip)]
    pub pairs: Vec<[u32; 2]>,
    pub a: MeshId,
    pub b: MeshId,
    /// Number of pairs.
    pub count: usize,
    pub method: CollideMethod,
    /// The query alone, milliseconds.
    pub ms: f64,
    /// Trees built by this call (both models), milliseconds; 0 when both were cached.
    pub build_ms: f64,
    /// Trees built by this call (0, 1 or 2).
    pub built: u32,
    pub stats: CollideStats,
}

/// Two entries that collide, and how many triangle pairs they share.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Tsify)]
#[serde(rename_all = "camelCase")]
#[tsify(missing_as_null)]
pub struct ModelPair {
    pub a: MeshId,
    pub b: MeshId,
    pub count: usize,
}

/// Every colliding pair of entries among a set.
#[derive(Debug, Clone, PartialEq, Serialize, Tsify)]
#[serde(rename_all = "camelCase")]
#[tsify(missing_as_null, into_wasm_abi)]
pub struct ModelPairsReport {
    /// Colliding pairs only, `a < b`, in id order.
    pub pairs: Vec<ModelPair>,
    /// Model pairs whose placed boxes overlapped, so their triangles were queried.
    pub queried: usize,
    /// Model pairs in the set.
    pub candidates: usize,
    /// All queries, milliseconds (not the tree builds).
    pub ms: f64,
    pub build_ms: f64,
}

/// One row of the levels experiment.
#[derive(Debug, Clone, PartialEq, Serialize, Tsify)]
#[serde(rename_all = "camelCase")]
#[tsify(missing_as_null)]
pub struct LevelTiming {
    /// `None` for the bvtt row.
    pub levels: Option<u32>,
    /// `None` for the bvtt row.
    pub split: Option<Split>,
    /// `None` when skipped.
    pub count: Option<usize>,
    /// Best query time of the repeats, milliseconds; `None` when skipped.
    pub ms: Option<f64>,
    pub build_ms: f64,
    /// Upper bound on the exact tests (leaf pairs × triangles); bvtt: 0.
    pub estimate: f64,
    pub skipped: bool,
}

/// The levels experiment on one pair of entries.
#[derive(Debug, Clone, PartialEq, Serialize, Tsify)]
#[serde(rename_all = "camelCase")]
#[tsify(missing_as_null, into_wasm_abi)]
pub struct LevelsReport {
    pub a: MeshId,
    pub b: MeshId,
    /// The bvtt row first, then classic fixed and varying, levels ascending.
    pub rows: Vec<LevelTiming>,
    /// A level was skipped when its estimate passed this.
    pub limit: f64,
}

/// The box of a model's local box under its transform (loose for rotations, never too small),
/// padded because the exact test rounds world points to f32.
fn placed_box_loose(local: &Aabb, m: &DMat4) -> Option<(DVec3, DVec3)> {
    let (min, max) = local.transformed(m)?;
    let pad = (max - min).max_element().max(max.abs().max_element()) * 1e-6;
    Some((min - DVec3::splat(pad), max + DVec3::splat(pad)))
}

impl Workspace {
    /// The trees `method` needs for entry `id`, built now if missing: (tree, ms spent building,
    /// trees built).
    fn trees_for(&self, id: MeshId, method: CollideMethod, progress: &mut Progress) -> Result<(Trees, f64, u32)> {
        let e = self.get(id)?;
        let before = e.cache().builds();
        let t0 = now_ms();
        let trees = match method {
            CollideMethod::Bvtt => Trees::Bvh(e.cache().bvh(e.mesh())),
            CollideMethod::Classic { levels, split } => {
                if levels > MAX_LEVELS {
                    return Err(Error::InvalidArgument(format!("levels {levels}: expected 0 to {MAX_LEVELS}")));
                }
                Trees::Levels(e.cache().levels(e.mesh(), levels, split, Fit::Shrunk, progress)?)
            }
        };
        let built = (e.cache().builds() - before) as u32;
        let ms = if built > 0 { now_ms() - t0 } else { 0.0 };
        Ok((trees, ms, built))
    }

    /// Every intersecting triangle pair of entries `a` and `b`, each posed by its transform,
    /// through the cached trees (built here on first use; a cancelled build caches nothing).
    /// `a == b` is allowed (a model against itself at its own pose: every triangle touches
    /// itself).
    pub fn collide(
        &self,
        a: MeshId,
        b: MeshId,
        method: CollideMethod,
        progress: &mut Progress,
    ) -> Result<CollideReport> {
        let (ea, eb) = (self.get(a)?, self.get(b)?);
        progress.report("building trees", 0.0)?;
        let (ta, ms_a, built_a) = self.trees_for(a, method, &mut progress.reborrow())?;
        progress.report("building trees", 0.5)?;
        let (tb, ms_b, built_b) = self.trees_for(b, method, &mut progress.reborrow())?;
        progress.report("colliding", 0.0)?;
        let t0 = now_ms();
        let c = match (&ta, &tb) {
            (Trees::Bvh(x), Trees::Bvh(y)) => {
                collide::collide(ea.mesh(), x, ea.transform(), eb.mesh(), y, eb.transform())
            }
            (Trees::Levels(x), Trees::Levels(y)) => {
                classic::collide(ea.mesh(), x, ea.transform(), eb.mesh(), y, eb.transform())
            }
            _ => unreachable!("both trees come from the same method"),
        };
        let ms = now_ms() - t0;
        progress.report("colliding", 1.0)?;
        Ok(CollideReport {
            count: c.pairs.len(),
            pairs: c.pairs,
            a,
            b,
            method,
            ms,
            build_ms: ms_a + ms_b,
            built: built_a + built_b,
            stats: c.stats,
        })
    }

    /// Whether the placed boxes of two entries overlap (a cheap test before a query).
    pub fn placed_boxes_overlap(&self, a: MeshId, b: MeshId) -> Result<bool> {
        let (ea, eb) = (self.get(a)?, self.get(b)?);
        let (Some((la, ha)), Some((lb, hb))) =
            (placed_box_loose(&ea.stats().aabb, &ea.transform()), placed_box_loose(&eb.stats().aabb, &eb.transform()))
        else {
            return Ok(false);
        };
        Ok(!(la.cmpgt(hb).any() || lb.cmpgt(ha).any()))
    }

    /// Every colliding pair of distinct entries among `ids` (duplicates ignored), each with its
    /// triangle-pair count. Pairs whose placed boxes do not overlap are not queried.
    pub fn colliding_models(
        &self,
        ids: &[MeshId],
        method: CollideMethod,
        progress: &mut Progress,
    ) -> Result<ModelPairsReport> {
        let mut ids = ids.to_vec();
        ids.sort_unstable();
        ids.dedup();
        for &id in &ids {
            self.get(id)?;
        }
        let mut report = ModelPairsReport { pairs: vec![], queried: 0, candidates: 0, ms: 0.0, build_ms: 0.0 };
        let n = ids.len();
        report.candidates = n * n.saturating_sub(1) / 2;
        let mut done = 0usize;
        for i in 0..n {
            for j in i + 1..n {
                done += 1;
                let (a, b) = (ids[i], ids[j]);
                if !self.placed_boxes_overlap(a, b)? {
                    continue;
                }
                report.queried += 1;
                let r = self.collide(a, b, method, &mut progress.reborrow())?;
                report.ms += r.ms;
                report.build_ms += r.build_ms;
                if r.count > 0 {
                    report.pairs.push(ModelPair { a, b, count: r.count });
                }
                progress.report("colliding models", done as f64 / report.candidates.max(1) as f64)?;
            }
        }
        Ok(report)
    }

    /// An upper bound on the exact tests of a classic query at these settings: Σ over
    /// overlapping leaf pairs of (triangles of A's leaf × triangles of B's leaf), plus the leaf
    /// pairs themselves. Builds the level trees if needed.
    pub fn classic_estimate(
        &self,
        a: MeshId,
        b: MeshId,
        levels: u32,
        split: Split,
        progress: &mut Progress,
    ) -> Result<f64> {
        let method = CollideMethod::Classic { levels, split };
        let (Trees::Levels(ta), _, _) = self.trees_for(a, method, &mut progress.reborrow())? else { unreachable!() };
        let (Trees::Levels(tb), _, _) = self.trees_for(b, method, &mut progress.reborrow())? else { unreachable!() };
        let (ea, eb) = (self.get(a)?, self.get(b)?);
        Ok(estimate(&ta, ea.transform(), &ea.stats().aabb, &tb, eb.transform(), &eb.stats().aabb))
    }

    /// The 2012 timing table on one pair: bvtt, then classic at levels `0..=max_levels` with the
    /// fixed and the varying split. Each query is repeated (best of up to 5 runs, while the
    /// repeats stay under ~150 ms) so short times are not a clock tick. A classic level whose
    /// [`Workspace::classic_estimate`] passes `limit` (default `DEFAULTS.experiments.work_limit`) is skipped (its trees are still built: the
    /// estimate needs them). Cancellable between queries.
    pub fn collide_levels(
        &self,
        a: MeshId,
        b: MeshId,
        max_levels: u32,
        limit: Option<f64>,
        progress: &mut Progress,
    ) -> Result<LevelsReport> {
        let limit = limit.unwrap_or(DEFAULTS.experiments.work_limit);
        if max_levels > MAX_LEVELS {
            return Err(Error::InvalidArgument(format!("levels {max_levels}: expected 0 to {MAX_LEVELS}")));
        }
        let total = 1 + 2 * (max_levels as usize + 1);
        let mut rows = Vec::with_capacity(total);
        let mut step = 0usize;
        let timed = |ws: &Workspace,
                     method: CollideMethod,
                     step: usize,
                     progress: &mut Progress|
         -> Result<(usize, f64, f64)> {
            let first = ws.collide(a, b, method, &mut progress.reborrow())?;
            let mut best = first.ms;
            let mut spent = first.ms;
            for _ in 0..4 {
                if spent > 150.0 {
                    break;
                }
                progress.report("timing", step as f64 / total as f64)?;
                let r = ws.collide(a, b, method, &mut Progress::none())?;
                best = best.min(r.ms);
                spent += r.ms;
            }
            Ok((first.count, best, first.build_ms))
        };
        progress.report("timing", 0.0)?;
        let (count, ms, build_ms) = timed(self, CollideMethod::Bvtt, step, progress)?;
        rows.push(LevelTiming {
            levels: None,
            split: None,
            count: Some(count),
            ms: Some(ms),
            build_ms,
            estimate: 0.0,
            skipped: false,
        });
        for split in [Split::Fixed, Split::Varying] {
            for levels in 0..=max_levels {
                step += 1;
                progress.report("timing", step as f64 / total as f64)?;
                let t0 = now_ms();
                let est = self.classic_estimate(a, b, levels, split, &mut progress.reborrow())?;
                let estimate_ms = now_ms() - t0;
                let row = if est > limit {
                    LevelTiming {
                        levels: Some(levels),
                        split: Some(split),
                        count: None,
                        ms: None,
                        build_ms: estimate_ms,
                        estimate: est,
                        skipped: true,
                    }
                } else {
                    let (count, ms, _) = timed(self, CollideMethod::Classic { levels, split }, step, progress)?;
                    LevelTiming {
                        levels: Some(levels),
                        split: Some(split),
                        count: Some(count),
                        ms: Some(ms),
                        build_ms: estimate_ms,
                        estimate: est,
                        skipped: false,
                    }
                };
                rows.push(row);
            }
        }
        progress.report("timing", 1.0)?;
        Ok(LevelsReport { a, b, rows, limit })
    }
}

enum Trees {
    Bvh(Rc<crate::bvh::sah::Bvh>),
    Levels(Rc<LevelTree>),
}

/// See [`Workspace::classic_estimate`]: the classic walk's leaf loop without its triangle loops.
fn estimate(ta: &LevelTree, pose_a: DMat4, box_a: &Aabb, tb: &LevelTree, pose_b: DMat4, box_b: &Aabb) -> f64 {
    let frames = Frames::new(pose_a, pose_b, box_a, box_b);
    let leaves = |t: &LevelTree| -> Vec<(usize, Aabb)> {
        t.leaves()
            .filter(|&i| !t.node_triangles(i).is_empty() && !t.node_box(i).is_empty())
            .map(|i| (i, t.node_box(i)))
            .collect()
    };
    let la = leaves(ta);
    let lb: Vec<(usize, Aabb)> = leaves(tb).into_iter().map(|(i, b)| (i, frames.map_box(&b))).collect();
    let mut sum = (la.len() * lb.len()) as f64;
    for &(i, ba) in &la {
        let na = ta.node_triangles(i).len() as f64;
        for &(j, bb) in &lb {
            if ba.overlaps(&bb) {
                sum += na * tb.node_triangles(j).len() as f64;
            }
        }
    }
    sum
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::collide::{brute_force, transformed_copy};
    use crate::mesh::{Mesh, Part};
    use glam::Vec3;

    fn none() -> Progress<'static> {
        Progress::none()
    }

    /// A closed octahedron of radius 1 around the origin, as OBJ text.
    const OCTA: &str = "v 1 0 0\nv -1 0 0\nv 0 1 0\nv 0 -1 0\nv 0 0 1\nv 0 0 -1\n\
        f 1 3 5\nf 3 2 5\nf 2 4 5\nf 4 1 5\nf 3 1 6\nf 2 3 6\nf 4 2 6\nf 1 4 6\n";

    fn ws_with_two() -> (Workspace, MeshId, MeshId) {
        let mut ws = Workspace::new();
        let a = ws.load_obj("a.obj", OCTA.as_bytes(), &mut none()).unwrap();
        let b = ws.load_obj("b.obj", OCTA.as_bytes(), &mut none()).unwrap();
        (ws, a, b)
    }

    /// Places `id` at `m` and returns the matrix it stands at (the placement's, equal to `m`
    /// up to rounding).
    fn set(ws: &mut Workspace, id: MeshId, m: DMat4) -> DMat4 {
        ws.place(id, crate::workspace::Placement::from_matrix(&m)).unwrap();
        ws.get(id).unwrap().transform()
    }

    fn classic(levels: u32, split: Split) -> CollideMethod {
        CollideMethod::Classic { levels, split }
    }

    #[test]
    fn transforms_move_the_models_and_never_rebuild_the_trees() {
        let (mut ws, a, b) = ws_with_two();
        // Far apart: nothing.
        set(&mut ws, b, DMat4::from_translation(DVec3::new(5.0, 0.0, 0.0)));
        let far = ws.collide(a, b, CollideMethod::Bvtt, &mut none()).unwrap();
        assert_eq!(far.count, 0);
        assert_eq!(far.built, 2, "the first query builds both BVHs");
        // Overlapping by half: some pairs, no new build.
        set(&mut ws, b, DMat4::from_translation(DVec3::new(1.0, 0.2, 0.1)));
        let near = ws.collide(a, b, CollideMethod::Bvtt, &mut none()).unwrap();
        assert!(near.count > 0);
        assert_eq!((near.built, near.build_ms), (0, 0.0));
        for k in 0..20 {
            let m = collide::pose(
                1.0 + k as f64 * 0.05,
                DVec3::new(k as f64 * 7.0, 13.0, -k as f64),
                DVec3::new(0.1 * k as f64, 0.0, 0.0),
            );
            set(&mut ws, b, m);
            ws.collide(a, b, CollideMethod::Bvtt, &mut none()).unwrap();
            ws.collide(a, b, classic(4, Split::Varying), &mut none()).unwrap();
        }
        assert_eq!(ws.get(a).unwrap().cache().builds(), 2, "one BVH and one level tree for a, whatever the poses");
        assert_eq!(ws.get(b).unwrap().cache().builds(), 2);
    }

    #[test]
    fn a_copy_reuses_its_source_trees() {
        let mut ws = Workspace::new();
        let a = ws.load_obj("a.obj", OCTA.as_bytes(), &mut none()).unwrap();
        let b = ws.copy(a, &Default::default()).unwrap();
        set(&mut ws, b, DMat4::from_translation(DVec3::new(0.5, 0.0, 0.0)));
        let r = ws.collide(a, b, CollideMethod::Bvtt, &mut none()).unwrap();
        assert_eq!(r.built, 1);
        assert!(r.count > 0);
        assert_eq!(ws.get(b).unwrap().cache().builds(), 1);
    }

    /// A posed query through the workspace equals brute force on transformed copies, for both
    /// methods and both orders, under rotation, translation and scale of both models.
    #[test]
    fn posed_queries_equal_queries_on_transformed_copies() {
        let (mut ws, a, b) = ws_with_two();
        let pa = set(&mut ws, a, collide::pose(1.3, DVec3::new(10.0, 20.0, 30.0), DVec3::new(0.2, -0.1, 0.3)));
        let pb = set(&mut ws, b, collide::pose(0.8, DVec3::new(-35.0, 5.0, 60.0), DVec3::new(1.0, 0.3, 0.1)));
        let ma = transformed_copy(ws.get(a).unwrap().mesh(), &pa);
        let mb = transformed_copy(ws.get(b).unwrap().mesh(), &pb);
        let want = brute_force(&ma, DMat4::IDENTITY, &mb, DMat4::IDENTITY).pairs;
        assert!(!want.is_empty(), "the poses must make the models overlap");
        for method in
            [CollideMethod::Bvtt, classic(0, Split::Fixed), classic(3, Split::Varying), classic(7, Split::Fixed)]
        {
            let r = ws.collide(a, b, method, &mut none()).unwrap();
            assert_eq!(r.pairs, want, "{method:?}");
            let mut back: Vec<[u32; 2]> =
                ws.collide(b, a, method, &mut none()).unwrap().pairs.iter().map(|p| [p[1], p[0]]).collect();
            back.sort_unstable();
            assert_eq!(back, want, "{method:?} swapped");
        }
    }

    #[test]
    fn colliding_models_lists_only_the_pairs_that_touch() {
        let mut ws = Workspace::new();
        let ids: Vec<MeshId> =
            (0..4).map(|i| ws.load_obj(&format!("{i}.obj"), OCTA.as_bytes(), &mut none()).unwrap()).collect();
        // 0 and 1 overlap, 2 and 3 overlap, the two groups are far apart.
        for (k, x) in [0.0, 1.0, 10.0, 11.5].iter().enumerate() {
            set(&mut ws, ids[k], DMat4::from_translation(DVec3::new(*x, 0.0, 0.0)));
        }
        let r = ws.colliding_models(&ids, CollideMethod::Bvtt, &mut none()).unwrap();
        let got: Vec<(MeshId, MeshId)> = r.pairs.iter().map(|p| (p.a, p.b)).collect();
        assert_eq!(got, vec![(ids[0], ids[1]), (ids[2], ids[3])]);
        for p in &r.pairs {
            assert_eq!(p.count, ws.collide(p.a, p.b, CollideMethod::Bvtt, &mut none()).unwrap().count);
        }
        assert_eq!(r.candidates, 6);
        assert_eq!(r.queried, 2, "the far pairs are rejected by their placed boxes");
        assert!(ws.colliding_models(&[ids[0], 99], CollideMethod::Bvtt, &mut none()).is_err());
    }

    #[test]
    fn bad_arguments_and_cancel_are_errors() {
        let (ws, a, b) = ws_with_two();
        assert_eq!(ws.collide(a, 99, CollideMethod::Bvtt, &mut none()).unwrap_err(), Error::UnknownMesh(99));
        assert!(matches!(ws.collide(a, b, classic(13, Split::Fixed), &mut none()), Err(Error::InvalidArgument(_))));
        let mut stop = |_: &str, _: f64| false;
        assert_eq!(ws.collide(a, b, CollideMethod::Bvtt, &mut Progress::new(&mut stop)).unwrap_err(), Error::Cancelled);
        let mut stop = |s: &str, _: f64| s != "timing";
        assert_eq!(ws.collide_levels(a, b, 3, None, &mut Progress::new(&mut stop)).unwrap_err(), Error::Cancelled);
    }

    #[test]
    fn the_levels_experiment_agrees_with_bvtt_and_skips_by_its_estimate() {
        let (mut ws, a, b) = ws_with_two();
        set(&mut ws, b, DMat4::from_translation(DVec3::new(0.7, 0.1, 0.0)));
        let r = ws.collide_levels(a, b, 4, None, &mut none()).unwrap();
        assert_eq!(r.rows.len(), 1 + 2 * 5);
        let bvtt = r.rows[0].count.unwrap();
        assert!(bvtt > 0);
        assert!(r.rows.iter().all(|row| row.count == Some(bvtt) && !row.skipped));
        // Level 0 of two 8-triangle models: at most 1 leaf pair + 8 × 8 tests.
        assert_eq!(r.rows[1].estimate, 65.0);
        let tight = ws.collide_levels(a, b, 2, Some(10.0), &mut none()).unwrap();
        assert!(tight.rows[1..].iter().all(|row| row.skipped && row.ms.is_none()));
        assert!(!tight.rows[0].skipped);
    }

    #[test]
    fn soups_through_the_workspace_match_brute_force() {
        // Random soups, placed with random poses: bvtt and classic through the workspace match
        // brute force on the transformed copies.
        let mut seed = 0x2545F4914F6CDD1Du64;
        let mut rnd = move || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        for _ in 0..6 {
            let mut ws = Workspace::new();
            let mut ids = vec![];
            for _ in 0..2 {
                let mut pos = vec![];
                let mut tris = vec![];
                for t in 0..60u32 {
                    let c = Vec3::new(rnd() as f32, rnd() as f32, rnd() as f32) * 2.0;
                    for _ in 0..3 {
                        pos.push(c + Vec3::new(rnd() as f32 - 0.5, rnd() as f32 - 0.5, rnd() as f32 - 0.5) * 0.6);
                    }
                    tris.push([3 * t, 3 * t + 1, 3 * t + 2]);
                }
                let mesh = Mesh::new(pos, tris, vec![0; 60], vec![Part { name: None, color: None }]).unwrap();
                let mut obj = String::new();
                for p in mesh.positions() {
                    obj += &format!("v {} {} {}\n", p.x, p.y, p.z);
                }
                for t in mesh.triangles() {
                    obj += &format!("f {} {} {}\n", t[0] + 1, t[1] + 1, t[2] + 1);
                }
                ids.push(ws.load_obj("soup.obj", obj.as_bytes(), &mut none()).unwrap());
            }
            let pose = collide::pose(
                0.5 + rnd(),
                DVec3::new(rnd() * 360.0, rnd() * 360.0, rnd() * 360.0),
                DVec3::new(rnd(), rnd(), rnd()),
            );
            let pose = set(&mut ws, ids[1], pose);
            let ma = ws.get(ids[0]).unwrap().mesh().clone();
            let mb = transformed_copy(ws.get(ids[1]).unwrap().mesh(), &pose);
            let want = brute_force(&ma, DMat4::IDENTITY, &mb, DMat4::IDENTITY).pairs;
            for method in [CollideMethod::Bvtt, classic(2, Split::Varying), classic(5, Split::Fixed)] {
                assert_eq!(ws.collide(ids[0], ids[1], method, &mut none()).unwrap().pairs, want, "{method:?}");
            }
        }
    }

    // --- the reference scenes through the Workspace -------------------------------------

    use crate::testing::models_dir;

    fn scene(fa: &str, fb: &str, scale: f64, shift: DVec3, want: usize) {
        let Some(dir) = models_dir() else { return };
        let mut ws = Workspace::new();
        let a = ws.load_obj(fa, &std::fs::read(dir.join(fa)).unwrap(), &mut none()).unwrap();
        let b = ws.load_obj(fb, &std::fs::read(dir.join(fb)).unwrap(), &mut none()).unwrap();
        // The CLI's pose: scale about B's origin, rotate (none), translate.
        set(&mut ws, b, collide::pose(scale, DVec3::ZERO, shift));
        let r = ws.collide(a, b, CollideMethod::Bvtt, &mut none()).unwrap();
        assert_eq!(r.count, want, "{fa} x {fb}");
        assert_eq!(r.built, 2);
        let c = ws.collide(a, b, classic(8, Split::Varying), &mut none()).unwrap();
        assert_eq!(c.pairs, r.pairs, "classic L8");
        // Moved away and back: no pairs, then the same pairs, the same two BVHs.
        set(&mut ws, b, collide::pose(scale, DVec3::ZERO, shift + DVec3::new(1e3, 0.0, 0.0)));
        assert_eq!(ws.collide(a, b, CollideMethod::Bvtt, &mut none()).unwrap().count, 0);
        set(&mut ws, b, collide::pose(scale, DVec3::ZERO, shift));
        let again = ws.collide(a, b, CollideMethod::Bvtt, &mut none()).unwrap();
        assert_eq!((again.pairs == r.pairs, again.built), (true, 0));
        assert_eq!(
            ws.get(a).unwrap().cache().builds() + ws.get(b).unwrap().cache().builds(),
            4,
            "2 BVHs + 2 level trees"
        );
        // The whole-scene list: the same count.
        let list = ws.colliding_models(&[a, b], CollideMethod::Bvtt, &mut none()).unwrap();
        assert_eq!(list.pairs, vec![ModelPair { a, b, count: want }]);
    }

    #[test]
    fn armadillo_car_through_the_workspace_has_1220_pairs() {
        scene("armadillo.obj", "car.obj", 0.02, DVec3::new(0.0, -0.3, 0.0), 1220);
    }

    #[test]
    fn armadillo100k_bunny_through_the_workspace_has_2548_pairs() {
        scene("armadillo-100k.obj", "stanford-bunny.obj", 400.0, DVec3::new(0.0, 20.0, 0.0), 2548);
    }
}
