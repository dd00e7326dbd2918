//! The 2012 report's collision experiments, run by the core for the collide panel, the CLI
//! (`meshscope experiments`) and `bench/experiments.mjs` alike:
//!
//! - [`Workspace::collide_levels`]: query time of one pair vs tree levels 0…12, classic with the
//!   fixed and the varying split beside bvtt; a level whose exact-test estimate passes the work
//!   limit is skipped (its trees are still built: the estimate needs them). Each split's
//!   deepest tree is built once and every level is read from it.
//! - [`Workspace::experiments`]: the pair at levels of detail (both models simplified by qem to
//!   each ratio; nothing is added to the scene) and as N copies of the pair side by side (copies
//!   share the meshes and trees; only poses differ), triangle pairs and query time of all N.
//!
//! Times are the best of a few runs (`DEFAULTS.experiments.repeats`, while the runs stay under
//! `repeat_budget_ms`) so short queries are not a clock tick; tree builds are never in them.

use super::collide::{colliding_pairs, estimate, query, trees_for, CollideMethod, Instance};
use super::{MeshId, Shared, Workspace};
use crate::bvh::levels::{Split, MAX_LEVELS};
use crate::error::{Error, Result};
use crate::progress::{Progress, ProgressStage};
use crate::schema::DEFAULTS;
use crate::simplify::{SimplifyOptions, Target};
use glam::{DMat4, DVec3};
use serde::{Deserialize, Serialize};
use tsify_next::Tsify;

/// What the levels experiment runs.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Tsify)]
#[serde(rename_all = "camelCase", default)]
#[tsify(from_wasm_abi, missing_as_null)]
pub struct LevelsOptions {
    /// Levels 0…this (at most `LIMITS.max_levels`).
    pub max_levels: u32,
    /// A classic level whose exact-test estimate passes this is skipped.
    pub limit: f64,
}

impl Default for LevelsOptions {
    fn default() -> Self {
        LevelsOptions { max_levels: DEFAULTS.experiments.max_levels, limit: DEFAULTS.experiments.work_limit }
    }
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
    /// Trees built for this row, milliseconds: a split's deepest tree at its first row, 0 for
    /// the rows that read it.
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

/// What the LoD × N table runs.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Tsify)]
#[serde(rename_all = "camelCase", default)]
#[tsify(from_wasm_abi, missing_as_null)]
pub struct ExperimentsOptions {
    pub method: CollideMethod,
    /// Levels of detail: both models simplified (qem) to these ratios (1: as they are).
    pub lod_ratios: Vec<f64>,
    /// Copies of the pair side by side.
    pub copies: Vec<u32>,
    /// Copies stand this many pair widths apart.
    pub spacing: f64,
}

impl Default for ExperimentsOptions {
    fn default() -> Self {
        let e = DEFAULTS.experiments;
        ExperimentsOptions {
            method: DEFAULTS.collide.method,
            lod_ratios: e.lod_ratios.to_vec(),
            copies: e.copies.to_vec(),
            spacing: e.spacing,
        }
    }
}

/// N copies of one level of detail.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Tsify)]
#[serde(rename_all = "camelCase")]
#[tsify(missing_as_null)]
pub struct CopiesCell {
    pub copies: u32,
    /// Triangle pairs of all N pairs.
    pub pairs: usize,
    /// Best query time of all N pairs, milliseconds.
    pub ms: f64,
}

/// One level of detail.
#[derive(Debug, Clone, PartialEq, Serialize, Tsify)]
#[serde(rename_all = "camelCase")]
#[tsify(missing_as_null)]
pub struct LodRow {
    /// 0, 1, 2… in the order of the ratios.
    pub lod: u32,
    pub ratio: f64,
    pub triangles_a: usize,
    pub triangles_b: usize,
    pub cells: Vec<CopiesCell>,
}

/// The LoD × N table on one pair of entries.
#[derive(Debug, Clone, PartialEq, Serialize, Tsify)]
#[serde(rename_all = "camelCase")]
#[tsify(missing_as_null, into_wasm_abi)]
pub struct ExperimentsReport {
    pub a: MeshId,
    pub b: MeshId,
    pub method: CollideMethod,
    /// How far apart the copies stand along x, scene units.
    pub step: f64,
    pub rows: Vec<LodRow>,
}

/// Runs `run` (which returns its query ms) until `DEFAULTS.experiments.repeats` runs or the
/// budget is spent; the best time. The first run is kept apart: it may build trees.
fn best_of<T>(mut run: impl FnMut(&mut Progress) -> Result<(T, f64)>, progress: &mut Progress) -> Result<(T, f64)> {
    let e = DEFAULTS.experiments;
    let (first, mut best) = run(&mut progress.reborrow())?;
    let mut spent = best;
    for _ in 1..e.repeats {
        if spent > e.repeat_budget_ms {
            break;
        }
        let (_, ms) = run(&mut Progress::none())?;
        best = best.min(ms);
        spent += ms;
    }
    Ok((first, best))
}

impl Workspace {
    /// The 2012 timing table on one pair (see the module comment). Cancellable between queries.
    pub fn collide_levels(
        &self,
        a: MeshId,
        b: MeshId,
        options: &LevelsOptions,
        progress: &mut Progress,
    ) -> Result<LevelsReport> {
        let max = options.max_levels;
        if max > MAX_LEVELS {
            return Err(Error::InvalidArgument(format!("levels {max}: expected 0 to {MAX_LEVELS}")));
        }
        let (x, y) = (self.instance(a)?, self.instance(b)?);
        let total = (1 + 2 * (max as usize + 1)) as f64;
        let mut rows = Vec::with_capacity(total as usize);
        progress.report(ProgressStage::Timing, 0.0)?;
        let timed = |method: CollideMethod, progress: &mut Progress| {
            best_of(|p| query(x, y, method, p).map(|(c, ms, build_ms, _)| ((c.pairs.len(), build_ms), ms)), progress)
        };
        let ((count, build_ms), ms) = timed(CollideMethod::Bvtt, progress)?;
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
            // The split's deepest tree, once: every level below reads it.
            let deepest = CollideMethod::Classic { levels: max, split };
            let mut build_ms = trees_for(x.shared, deepest, &mut progress.reborrow())?.1;
            build_ms += trees_for(y.shared, deepest, &mut progress.reborrow())?.1;
            for levels in 0..=max {
                progress.report(ProgressStage::Timing, rows.len() as f64 / total)?;
                let (est, _) = estimate(x, y, levels, split, progress)?;
                let mut row = LevelTiming {
                    levels: Some(levels),
                    split: Some(split),
                    count: None,
                    ms: None,
                    build_ms: std::mem::take(&mut build_ms),
                    estimate: est,
                    skipped: est > options.limit,
                };
                if !row.skipped {
                    let ((count, _), ms) = timed(CollideMethod::Classic { levels, split }, progress)?;
                    (row.count, row.ms) = (Some(count), Some(ms));
                }
                rows.push(row);
            }
        }
        progress.report(ProgressStage::Timing, 1.0)?;
        Ok(LevelsReport { a, b, rows, limit: options.limit })
    }

    /// The LoD × N table on one pair (see the module comment). Nothing is added to the scene;
    /// cancellable.
    pub fn experiments(
        &self,
        a: MeshId,
        b: MeshId,
        options: &ExperimentsOptions,
        progress: &mut Progress,
    ) -> Result<ExperimentsReport> {
        if !(options.spacing.is_finite() && options.spacing >= 1.0) {
            return Err(Error::InvalidArgument(format!(
                "spacing {}: copies must stand at least one pair width apart",
                options.spacing
            )));
        }
        if options.copies.iter().any(|&n| n == 0 || n > 1000) {
            return Err(Error::InvalidArgument("copies: each count must be 1 to 1000".into()));
        }
        let (x, y) = (self.instance(a)?, self.instance(b)?);
        let (ba, bb) = (self.placed_box(a)?, self.placed_box(b)?);
        let step = (ba.max[0].max(bb.max[0]) - ba.min[0].min(bb.min[0])) * options.spacing + 1e-6;

        // The levels of detail first (a bad ratio fails before any timing).
        let mut lods: Vec<(f64, Option<(Shared, Shared)>)> = Vec::new();
        for (k, &ratio) in options.lod_ratios.iter().enumerate() {
            progress.report(ProgressStage::Simplifying, k as f64 / options.lod_ratios.len() as f64)?;
            if ratio == 1.0 {
                lods.push((ratio, None));
                continue;
            }
            let o = SimplifyOptions { target: Target::ratio(ratio), ..SimplifyOptions::default() };
            let level = |s: &Shared, p: &mut Progress| -> Result<Shared> {
                Ok(Shared::new(crate::simplify::simplify(&s.mesh, &o, p)?.mesh, Vec::new()))
            };
            let pair = (level(x.shared, &mut progress.reborrow())?, level(y.shared, &mut progress.reborrow())?);
            lods.push((ratio, Some(pair)));
        }

        let cells = lods.len() * options.copies.len();
        let mut rows = Vec::with_capacity(lods.len());
        for (lod, (ratio, meshes)) in lods.iter().enumerate() {
            let (sa, sb) = meshes.as_ref().map_or((x.shared, y.shared), |(p, q)| (p, q));
            let mut row = LodRow {
                lod: lod as u32,
                ratio: *ratio,
                triangles_a: sa.stats.triangles,
                triangles_b: sb.stats.triangles,
                cells: Vec::new(),
            };
            for &n in &options.copies {
                progress.report(
                    ProgressStage::Timing,
                    (lod * options.copies.len() + row.cells.len()) as f64 / cells as f64,
                )?;
                let moved = |pose: DMat4, k: u32| DMat4::from_translation(DVec3::X * (k as f64 * step)) * pose;
                let items: Vec<(MeshId, Instance)> = (0..n)
                    .flat_map(|k| {
                        [
                            (2 * k, Instance { shared: sa, pose: moved(x.pose, k) }),
                            (2 * k + 1, Instance { shared: sb, pose: moved(y.pose, k) }),
                        ]
                    })
                    .collect();
                let (pairs, ms) = best_of(
                    |p| {
                        colliding_pairs(&items, options.method, p)
                            .map(|r| (r.pairs.iter().map(|m| m.count).sum::<usize>(), r.ms))
                    },
                    progress,
                )?;
                row.cells.push(CopiesCell { copies: n, pairs, ms });
            }
            rows.push(row);
        }
        progress.report(ProgressStage::Timing, 1.0)?;
        Ok(ExperimentsReport { a, b, method: options.method, step, rows })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::workspace::Placement;

    fn none() -> Progress<'static> {
        Progress::none()
    }

    /// Two closed balls, b moved so they overlap.
    fn pair() -> (Workspace, MeshId, MeshId) {
        let mut ws = Workspace::new();
        let ball = crate::testing::uv_sphere_obj(24, 12);
        let a = ws.load_obj("a.obj", ball.as_bytes(), &mut none()).unwrap();
        let b = ws.load_obj("b.obj", ball.as_bytes(), &mut none()).unwrap();
        ws.place(b, Placement { position: [1.3, 0.1, 0.0], ..Placement::IDENTITY }).unwrap();
        (ws, a, b)
    }

    fn levels(max: u32, limit: f64) -> LevelsOptions {
        LevelsOptions { max_levels: max, limit }
    }

    #[test]
    fn the_levels_experiment_agrees_with_bvtt_and_skips_by_its_estimate() {
        let (ws, a, b) = pair();
        let r = ws.collide_levels(a, b, &levels(4, 1e12), &mut none()).unwrap();
        assert_eq!(r.rows.len(), 1 + 2 * 5);
        let bvtt = r.rows[0].count.unwrap();
        assert!(bvtt > 0);
        assert!(r.rows.iter().all(|row| row.count == Some(bvtt) && !row.skipped));
        // Level 0: one leaf pair + 528 × 528 triangle products.
        assert_eq!(r.rows[1].estimate, 1.0 + 528.0 * 528.0);
        let tight = ws.collide_levels(a, b, &levels(2, 10.0), &mut none()).unwrap();
        assert!(tight.rows[1..].iter().all(|row| row.skipped && row.ms.is_none()));
        assert!(!tight.rows[0].skipped);
        assert!(ws.collide_levels(a, b, &levels(13, 1e12), &mut none()).is_err());
        let mut stop = |s: ProgressStage, _: f64| s != ProgressStage::Timing;
        assert_eq!(
            ws.collide_levels(a, b, &levels(3, 1e12), &mut Progress::new(&mut stop)).unwrap_err(),
            Error::Cancelled
        );
    }

    /// The smells: the cache kept a level tree per depth forever (26 per model after the
    /// experiment), and a row's `build_ms` was the time of its estimate.
    #[test]
    fn the_levels_experiment_keeps_one_tree_per_split_and_times_builds_only() {
        let (ws, a, b) = pair();
        let first = ws.collide_levels(a, b, &levels(6, 1e12), &mut none()).unwrap();
        for id in [a, b] {
            let cache = ws.get(id).unwrap().cache();
            assert_eq!(cache.builds(), 1 + 2, "one BVH and one tree per split, whatever the levels");
            assert_eq!(cache.kept_trees(), 2);
        }
        assert!(first.rows[1].build_ms > 0.0 && first.rows[2..8].iter().all(|r| r.build_ms == 0.0), "{:?}", first.rows);
        let again = ws.collide_levels(a, b, &levels(6, 1e12), &mut none()).unwrap();
        assert!(again.rows.iter().all(|r| r.build_ms == 0.0), "everything cached: nothing built: {:?}", again.rows);
        // A classic query at a level reads the deeper tree: the same pairs as bvtt.
        let c = ws.collide(a, b, CollideMethod::Classic { levels: 3, split: Split::Fixed }, &mut none()).unwrap();
        assert_eq!((c.built, c.count), (0, first.rows[0].count.unwrap()));
    }

    #[test]
    fn the_lod_table_multiplies_by_the_copies_and_adds_nothing() {
        let (ws, a, b) = pair();
        let options =
            ExperimentsOptions { lod_ratios: vec![1.0, 0.5], copies: vec![1, 3], ..ExperimentsOptions::default() };
        let r = ws.experiments(a, b, &options, &mut none()).unwrap();
        assert_eq!(r.rows.len(), 2);
        let one = ws.collide(a, b, CollideMethod::Bvtt, &mut none()).unwrap().count;
        assert_eq!(r.rows[0].cells[0].pairs, one);
        assert_eq!((r.rows[0].triangles_a, r.rows[0].triangles_b), (528, 528));
        assert_eq!((r.rows[1].triangles_a, r.rows[1].triangles_b), (264, 264));
        for row in &r.rows {
            assert_eq!(row.cells[1].pairs, 3 * row.cells[0].pairs, "three copies far apart: three times the pairs");
            assert!(row.cells.iter().all(|c| c.ms >= 0.0));
        }
        assert_eq!(ws.ids().collect::<Vec<_>>(), [a, b], "nothing added to the scene");
        assert!(r.step > 2.3 * 1.25, "copies a pair width apart: {}", r.step);
        let bad = ExperimentsOptions { copies: vec![0], ..ExperimentsOptions::default() };
        assert!(matches!(ws.experiments(a, b, &bad, &mut none()), Err(Error::InvalidArgument(_))));
        let bad = ExperimentsOptions { lod_ratios: vec![2.0], ..ExperimentsOptions::default() };
        assert!(matches!(ws.experiments(a, b, &bad, &mut none()), Err(Error::InvalidArgument(_))));
    }
}
