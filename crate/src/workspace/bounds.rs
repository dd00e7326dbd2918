//! Workspace operations for bounds (see the module of the same name): the 2012 box and sphere
//! hierarchies of an entry level by level with their coverage, Ritter's and the exact bounding
//! sphere, and the exact volume beside the grid-sampled one.
//!
//! - **Trees** come from the entry's cache ([`crate::cache::Cache::levels_at_least`],
//!   [`crate::cache::Cache::sphere_tree`]): built once per mesh and settings, shared by copies,
//!   and a deeper cached tree serves a shallower request (its first levels are the same).
//! - **Coverage** of a level = Σ box volumes (or the union volume of the level's spheres, on a
//!   grid) / the model's volume: the exact volume when the surface encloses one, otherwise the
//!   sampled volume at the report's step ([`CoverageBasis`] says which, `coverage_note` why).
//!   When that volume is zero there is no coverage (`null`), never an infinity.
//! - **Sampled volume** at a step `h` in model units (default: the bbox's longest side / 128):
//!   one BVH line query per grid row. On an open surface parity is meaningless: the number is
//!   still given, with `parity_valid = false` and the core's warning.
//!
//! Everything heavy takes `&mut Progress` (stages "box levels", "sphere levels", "sampled
//! volume", "sphere coverage") and stops with `Error::Cancelled`; a cancelled call caches no
//! tree and changes nothing.

use super::{MeshId, Workspace};
use crate::bvh::levels::{level_range, Fit, LevelTree, Split, MAX_LEVELS};
use crate::error::{Error, Result};
use crate::progress::{Progress, ProgressStage};
use crate::schema::{DEFAULTS, LIMITS};
use crate::sphere::{union_volume, BoundingSpheres, Sphere, SphereFit, SphereTree};
use crate::volume::coverage;
use crate::volume::sampled::{self, SampledVolume};
use serde::{Deserialize, Serialize};
use tsify_next::Tsify;

/// What a bounds report is computed with.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Tsify)]
#[serde(rename_all = "camelCase", default)]
#[tsify(missing_as_null)]
pub struct BoundsOptions {
    /// Deepest level, 0…12 (the report has one row per level 0…levels).
    pub levels: u32,
    pub split: Split,
    pub fit: Fit,
    /// How each node sphere of the hierarchy is fitted to its triangles' vertices.
    pub sphere_fit: SphereFit,
    /// Sampling step in model units; default: the bbox's longest side / 128.
    pub step: Option<f64>,
    /// Sphere-union grid resolution (1…4096); default 128.
    pub sphere_grid: Option<u32>,
}

impl Default for BoundsOptions {
    fn default() -> Self {
        DEFAULTS.bounds
    }
}

/// Which volume the coverage numbers divide by.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Tsify)]
#[serde(rename_all = "camelCase")]
#[tsify(missing_as_null)]
pub enum CoverageBasis {
    /// The exact (divergence theorem) volume of a closed, consistently oriented surface.
    Exact,
    /// The grid-sampled volume at the report's step (the surface encloses no exact volume).
    Sampled,
}

/// One level of both hierarchies.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Tsify)]
#[serde(rename_all = "camelCase")]
#[tsify(missing_as_null)]
pub struct LevelBounds {
    pub level: u32,
    /// Non-empty boxes of the level.
    pub boxes: usize,
    /// Σ box volumes (model units³).
    pub box_volume: f64,
    /// Σ box volumes / model volume; `null` when the model volume is zero.
    pub coverage: Option<f64>,
    /// Σ triangles held by the level's boxes / triangles (1: no triangle straddles a cut).
    pub duplication: f64,
    /// Non-empty spheres of the level.
    pub spheres: usize,
    /// Volume of the union of the level's spheres (grid estimate).
    pub sphere_volume: f64,
    /// Union volume / model volume; `null` when the model volume is zero.
    pub sphere_coverage: Option<f64>,
}

/// Exact and sampled volume of an entry.
#[derive(Debug, Clone, PartialEq, Serialize, Tsify)]
#[serde(rename_all = "camelCase")]
#[tsify(missing_as_null)]
pub struct VolumeReport {
    /// Signed exact volume (negative: faces point inward), `null` when there is none.
    pub exact: Option<f64>,
    /// Why there is no exact volume (open, inconsistently oriented…).
    pub exact_reason: Option<String>,
    /// The sampled volume at `sampled.step` (with `parityValid` and a warning on open surfaces).
    pub sampled: SampledVolume,
}

/// Everything the bounds panel and `meshscope bounds` show for one entry.
#[derive(Debug, Clone, PartialEq, Serialize, Tsify)]
#[serde(rename_all = "camelCase")]
#[tsify(missing_as_null, into_wasm_abi)]
pub struct BoundsReport {
    pub id: MeshId,
    pub options: BoundsOptions,
    /// One per level 0…levels.
    pub levels: Vec<LevelBounds>,
    /// Ritter's and the exact minimal sphere of the whole mesh, and Ritter's excess in %.
    pub spheres: BoundingSpheres,
    pub volume: VolumeReport,
    /// What coverage divides by, its value (absolute, model units³) and a sentence saying so.
    pub coverage_basis: CoverageBasis,
    pub model_volume: f64,
    pub coverage_note: String,
    /// Grid resolution used for the sphere unions.
    pub sphere_grid: u32,
}

/// One point of the convergence series.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Tsify)]
#[serde(rename_all = "camelCase")]
#[tsify(missing_as_null)]
pub struct ConvergencePoint {
    pub step: f64,
    /// The bbox's longest side / step: grid points along it.
    pub divisor: f64,
    pub volume: f64,
    pub union_volume: f64,
    pub rows: u64,
    pub points: u64,
    /// (sampled − |exact|) / |exact| in %, `null` without an exact volume.
    pub error_percent: Option<f64>,
}

/// Sampled volume as the step falls, beside the exact one.
#[derive(Debug, Clone, PartialEq, Serialize, Tsify)]
#[serde(rename_all = "camelCase")]
#[tsify(missing_as_null, into_wasm_abi)]
pub struct ConvergenceReport {
    pub id: MeshId,
    pub exact: Option<f64>,
    pub exact_reason: Option<String>,
    /// Coarse to fine as the steps were given.
    pub points: Vec<ConvergencePoint>,
    pub parity_valid: bool,
    pub warning: Option<String>,
}

impl Workspace {
    /// The default sampling step of an entry: its bbox's longest side / 128.
    pub fn default_step(&self, id: MeshId) -> Result<f64> {
        let side = self.get(id)?.mesh().bbox().size().max_element();
        Ok(if side > 0.0 { side / DEFAULTS.sampling.step_divisor } else { 1.0 })
    }

    fn box_tree(&self, id: MeshId, o: &BoundsOptions, progress: &mut Progress) -> Result<std::rc::Rc<LevelTree>> {
        check_levels(o.levels)?;
        let e = self.get(id)?;
        e.cache().levels_at_least(e.mesh(), o.levels, o.split, o.fit, progress)
    }

    fn sphere_hierarchy(
        &self,
        id: MeshId,
        o: &BoundsOptions,
        progress: &mut Progress,
    ) -> Result<std::rc::Rc<SphereTree>> {
        check_levels(o.levels)?;
        let e = self.get(id)?;
        e.cache().sphere_tree(e.mesh(), o.levels, o.sphere_fit, progress)
    }

    /// Levels 0…`options.levels` of both hierarchies with their coverage, the two bounding
    /// spheres, and the exact and sampled volume (see the module comment).
    pub fn bounds_report(&self, id: MeshId, options: &BoundsOptions, progress: &mut Progress) -> Result<BoundsReport> {
        check_levels(options.levels)?;
        let grid = options.sphere_grid.unwrap_or(DEFAULTS.sampling.sphere_grid);
        if !(1..=LIMITS.max_sphere_grid).contains(&grid) {
            return Err(Error::InvalidArgument(format!(
                "sphere grid {grid}: expected 1 to {}",
                LIMITS.max_sphere_grid
            )));
        }
        let step = match options.step {
            Some(h) => h,
            None => self.default_step(id)?,
        };
        let e = self.get(id)?;
        // The sampled volume first: it validates the step before any tree is built.
        let bvh = e.cache().bvh(e.mesh());
        let sampled = sampled::sampled_volume(e.mesh(), bvh.as_ref(), step, progress)?;
        let boxes = self.box_tree(id, options, progress)?;
        let spheres = self.sphere_hierarchy(id, options, progress)?;
        let (exact, exact_reason) = match e.stats().volume_result() {
            Ok(v) => (Some(v), None),
            Err(why) => (None, Some(why.to_string())),
        };
        let (basis, model_volume) = match exact {
            Some(v) => (CoverageBasis::Exact, v.abs()),
            None => (CoverageBasis::Sampled, sampled.volume.abs()),
        };
        let coverage_note = match (basis, exact_reason.as_deref()) {
            (CoverageBasis::Exact, _) => "coverage is relative to the exact volume (closed surface)".to_string(),
            (CoverageBasis::Sampled, why) => {
                let why = why.unwrap_or("no exact volume");
                if model_volume == 0.0 {
                    format!("no coverage: there is no exact volume ({why}) and the sampled volume is 0")
                } else if sampled.parity_valid {
                    format!("coverage is relative to the sampled volume at step {step:.4} ({why})")
                } else {
                    format!(
                        "coverage is relative to the sampled volume at step {step:.4} ({why}); on an open surface ray parity does not tell inside from outside, so that volume (and the coverage) is only indicative"
                    )
                }
            }
        };
        let ratio = |v: f64| coverage(v, model_volume);
        let triangles = e.mesh().triangles().len().max(1) as f64;
        progress.report(ProgressStage::SphereCoverage, 0.0)?;
        // Levels are independent (the deepest cost most): one `par::map` item each, so the
        // stage reports only its start and end.
        let (box_tree, sphere_tree): (&LevelTree, &SphereTree) = (&boxes, &spheres);
        let measured = crate::par::map((0..=options.levels).collect(), |level| -> Result<LevelBounds> {
            let box_volume = box_tree.level_volume(level);
            let held: usize = level_range(level).map(|i| box_tree.node_triangles(i).len()).sum();
            let level_spheres: Vec<Sphere> = sphere_tree.level_spheres(level).map(|(_, s)| s).collect();
            let sphere_volume = union_volume(&level_spheres, grid)?.volume;
            Ok(LevelBounds {
                level,
                boxes: box_tree.level_boxes(level).count(),
                box_volume,
                coverage: ratio(box_volume),
                duplication: held as f64 / triangles,
                spheres: level_spheres.len(),
                sphere_volume,
                sphere_coverage: ratio(sphere_volume),
            })
        });
        let levels = measured.into_iter().collect::<Result<Vec<_>>>()?;
        progress.report(ProgressStage::SphereCoverage, 1.0)?;
        Ok(BoundsReport {
            id,
            options: BoundsOptions { step: Some(step), sphere_grid: Some(grid), ..*options },
            levels,
            spheres: e
                .cache()
                .bounding_spheres(e.mesh())
                .ok_or_else(|| Error::InvalidArgument("the model has no points to bound".into()))?,
            volume: VolumeReport { exact, exact_reason, sampled },
            coverage_basis: basis,
            model_volume,
            coverage_note,
            sphere_grid: grid,
        })
    }

    /// The non-empty boxes of `level` (≤ `options.levels`) as 6 floats each (min xyz, max xyz),
    /// in model coordinates.
    pub fn bounds_boxes(
        &self,
        id: MeshId,
        options: &BoundsOptions,
        level: u32,
        progress: &mut Progress,
    ) -> Result<Vec<f32>> {
        check_level(level, options.levels)?;
        Ok(self.box_tree(id, options, progress)?.level_box_array(level))
    }

    /// The spheres of `level` (≤ `options.levels`) as 4 floats each (centre xyz, radius).
    pub fn bounds_spheres(
        &self,
        id: MeshId,
        options: &BoundsOptions,
        level: u32,
        progress: &mut Progress,
    ) -> Result<Vec<f32>> {
        check_level(level, options.levels)?;
        Ok(self.sphere_hierarchy(id, options, progress)?.level_sphere_array(level))
    }

    /// Boxes of every level 0…`options.levels`, concatenated, and how many each level has.
    pub fn bounds_all_boxes(
        &self,
        id: MeshId,
        options: &BoundsOptions,
        progress: &mut Progress,
    ) -> Result<(Vec<f32>, Vec<u32>)> {
        let tree = self.box_tree(id, options, progress)?;
        Ok(concat_levels(options.levels, 6, |l| tree.level_box_array(l)))
    }

    /// Spheres of every level 0…`options.levels`, concatenated, and how many each level has.
    pub fn bounds_all_spheres(
        &self,
        id: MeshId,
        options: &BoundsOptions,
        progress: &mut Progress,
    ) -> Result<(Vec<f32>, Vec<u32>)> {
        let tree = self.sphere_hierarchy(id, options, progress)?;
        Ok(concat_levels(options.levels, 4, |l| tree.level_sphere_array(l)))
    }

    /// The sampled volume at each step (model units; default: the bbox's longest side / 16,
    /// 32, 64, 128, 256), beside the exact volume. Stage "sampled volume" per step.
    pub fn bounds_convergence(
        &self,
        id: MeshId,
        steps: Option<&[f64]>,
        progress: &mut Progress,
    ) -> Result<ConvergenceReport> {
        let e = self.get(id)?;
        let steps = match steps {
            Some(s) if !s.is_empty() => s.to_vec(),
            Some(_) => return Err(Error::InvalidArgument("convergence needs at least one step".into())),
            None => sampled::default_steps(e.mesh()),
        };
        let bvh = e.cache().bvh(e.mesh());
        let series = sampled::convergence(e.mesh(), bvh.as_ref(), &steps, progress)?;
        let (exact, exact_reason) = match e.stats().volume_result() {
            Ok(v) => (Some(v), None),
            Err(why) => (None, Some(why.to_string())),
        };
        let side = e.mesh().bbox().size().max_element();
        let points = series
            .iter()
            .map(|s| ConvergencePoint {
                step: s.step,
                divisor: side / s.step,
                volume: s.volume,
                union_volume: s.union_volume,
                rows: s.rows,
                points: s.points,
                error_percent: exact.filter(|v| *v != 0.0).map(|v| (s.volume / v.abs() - 1.0) * 100.0),
            })
            .collect();
        let first = series.first();
        Ok(ConvergenceReport {
            id,
            exact,
            exact_reason,
            points,
            parity_valid: first.is_none_or(|s| s.parity_valid),
            warning: first.and_then(|s| s.warning.clone()),
        })
    }
}

fn check_levels(levels: u32) -> Result<()> {
    if levels > MAX_LEVELS {
        return Err(Error::InvalidArgument(format!("levels {levels}: expected 0 to {MAX_LEVELS}")));
    }
    Ok(())
}

fn check_level(level: u32, levels: u32) -> Result<()> {
    check_levels(levels)?;
    if level > levels {
        return Err(Error::InvalidArgument(format!("level {level}: the tree has levels 0 to {levels}")));
    }
    Ok(())
}

/// Levels 0…`levels` of per-level float arrays (`stride` floats per item) end to end, with
/// the item count of each level.
fn concat_levels(levels: u32, stride: usize, level: impl Fn(u32) -> Vec<f32>) -> (Vec<f32>, Vec<u32>) {
    let mut all = Vec::new();
    let mut counts = Vec::new();
    for l in 0..=levels {
        let a = level(l);
        counts.push((a.len() / stride) as u32);
        all.extend_from_slice(&a);
    }
    (all, counts)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::error::Error;

    fn none() -> Progress<'static> {
        Progress::none()
    }

    /// A closed axis-aligned cube of side 2 at the origin corner, as OBJ (quads, outward).
    const CUBE: &[u8] = b"v 0 0 0\nv 2 0 0\nv 2 2 0\nv 0 2 0\nv 0 0 2\nv 2 0 2\nv 2 2 2\nv 0 2 2\n\
f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n";

    /// The cube without its top: open.
    const OPEN_BOX: &[u8] = b"v 0 0 0\nv 2 0 0\nv 2 2 0\nv 0 2 0\nv 0 0 2\nv 2 0 2\nv 2 2 2\nv 0 2 2\n\
f 1 4 3 2\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n";

    fn cube_ws() -> (Workspace, MeshId) {
        let mut ws = Workspace::new();
        let id = ws.load_obj("cube.obj", CUBE, &mut none()).unwrap();
        (ws, id)
    }

    fn opts(levels: u32) -> BoundsOptions {
        BoundsOptions { levels, ..Default::default() }
    }

    #[test]
    fn cube_report_has_closed_form_numbers() {
        let (ws, id) = cube_ws();
        let r = ws.bounds_report(id, &BoundsOptions { step: Some(0.25), ..opts(3) }, &mut none()).unwrap();
        assert_eq!(r.levels.len(), 4);
        assert_eq!(r.coverage_basis, CoverageBasis::Exact);
        assert_eq!(r.model_volume, 8.0);
        assert_eq!(r.volume.exact, Some(8.0));
        assert!(r.volume.exact_reason.is_none());
        // Step 0.25 on a side of 2: 8 points per axis, every one inside.
        assert_eq!(r.volume.sampled.volume, 8.0);
        assert!(r.volume.sampled.parity_valid);
        // Level 0 is the cube itself; the half boxes of a cube tile it, so shrunk boxes that
        // still reach across the cube at levels 1–3 cover it exactly too.
        for l in &r.levels {
            assert_eq!(l.boxes, 1 << l.level, "level {}", l.level);
            assert_eq!(l.coverage, Some(1.0), "level {}", l.level);
            assert!(l.duplication >= 1.0);
        }
        // Both spheres of a cube: half the diagonal, √3, centred at (1, 1, 1).
        let want = 3f64.sqrt();
        assert!((r.spheres.exact.radius - want).abs() < 1e-9);
        assert!((r.spheres.ritter.radius - want).abs() < 1e-9);
        assert!(r.spheres.ritter_excess_percent.abs() < 1e-6);
        // Level 0's sphere union is that ball: 4/3 π √3³ / 8 ≈ 2.72, within the grid's error.
        let ball = 4.0 / 3.0 * std::f64::consts::PI * want.powi(3) / 8.0;
        let c = r.levels[0].sphere_coverage.unwrap();
        assert!((c / ball - 1.0).abs() < 0.02, "{c} vs {ball}");
        assert_eq!(r.levels[0].spheres, 1);
        assert!(r.coverage_note.contains("exact"));
        assert_eq!(r.options.step, Some(0.25));
        assert_eq!(r.sphere_grid, DEFAULTS.sampling.sphere_grid);
    }

    #[test]
    fn default_step_is_side_over_128() {
        let (ws, id) = cube_ws();
        assert_eq!(ws.default_step(id).unwrap(), 2.0 / 128.0);
        let r = ws.bounds_report(id, &opts(1), &mut none()).unwrap();
        assert_eq!(r.volume.sampled.step, 2.0 / 128.0);
        assert_eq!(r.options.step, Some(2.0 / 128.0));
    }

    #[test]
    fn open_surface_uses_the_sampled_volume_and_says_so() {
        let mut ws = Workspace::new();
        let id = ws.load_obj("open.obj", OPEN_BOX, &mut none()).unwrap();
        let r = ws.bounds_report(id, &BoundsOptions { step: Some(0.25), ..opts(2) }, &mut none()).unwrap();
        assert_eq!(r.volume.exact, None);
        assert!(r.volume.exact_reason.as_deref().unwrap().contains("open surface"), "{:?}", r.volume.exact_reason);
        assert_eq!(r.coverage_basis, CoverageBasis::Sampled);
        assert!(!r.volume.sampled.parity_valid);
        assert!(r.volume.sampled.warning.as_deref().unwrap().contains("parity"));
        assert!(r.coverage_note.contains("sampled") && r.coverage_note.contains("parity"), "{}", r.coverage_note);
        assert_eq!(r.model_volume, r.volume.sampled.volume.abs());
        if r.model_volume > 0.0 {
            let want = r.levels[0].box_volume / r.model_volume;
            assert_eq!(r.levels[0].coverage, Some(want));
        } else {
            assert_eq!(r.levels[0].coverage, None);
        }
    }

    #[test]
    fn a_flat_sheet_has_no_coverage_rather_than_infinity() {
        let mut ws = Workspace::new();
        let id = ws.load_obj("tri.obj", b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", &mut none()).unwrap();
        let r = ws.bounds_report(id, &opts(2), &mut none()).unwrap();
        assert_eq!(r.model_volume, 0.0);
        assert!(r.levels.iter().all(|l| l.coverage.is_none() && l.sphere_coverage.is_none()));
        assert!(r.coverage_note.starts_with("no coverage"), "{}", r.coverage_note);
    }

    #[test]
    fn arrays_match_the_report_counts() {
        let mut ws = Workspace::new();
        // Two unit cubes far apart on x: from level 1 on, the varying rule separates them.
        let mut obj = String::from_utf8(CUBE.to_vec()).unwrap();
        obj.push_str("v 10 0 0\nv 12 0 0\nv 12 2 0\nv 10 2 0\nv 10 0 2\nv 12 0 2\nv 12 2 2\nv 10 2 2\n");
        obj.push_str("f 9 12 11 10\nf 13 14 15 16\nf 9 10 14 13\nf 10 11 15 14\nf 11 12 16 15\nf 12 9 13 16\n");
        let id = ws.load_obj("two.obj", obj.as_bytes(), &mut none()).unwrap();
        let o = opts(4);
        let r = ws.bounds_report(id, &o, &mut none()).unwrap();
        // The counts of the report must match the arrays at every level.
        let (all, counts) = ws.bounds_all_boxes(id, &o, &mut none()).unwrap();
        let (all_s, counts_s) = ws.bounds_all_spheres(id, &o, &mut none()).unwrap();
        assert_eq!(counts.len(), 5);
        for l in &r.levels {
            let b = ws.bounds_boxes(id, &o, l.level, &mut none()).unwrap();
            assert_eq!(b.len(), 6 * l.boxes, "level {}", l.level);
            assert_eq!(counts[l.level as usize] as usize, l.boxes);
            let s = ws.bounds_spheres(id, &o, l.level, &mut none()).unwrap();
            assert_eq!(s.len(), 4 * l.spheres);
            assert_eq!(counts_s[l.level as usize] as usize, l.spheres);
            assert!(l.boxes <= 1 << l.level && l.spheres <= 1 << l.level);
        }
        assert_eq!(all.len(), 6 * r.levels.iter().map(|l| l.boxes).sum::<usize>());
        assert_eq!(all_s.len(), 4 * r.levels.iter().map(|l| l.spheres).sum::<usize>());
        // Level 1 boxes: one around each cube (shrunk), so coverage 1 (Σ 8 + 8 over 16).
        assert_eq!(r.levels[1].boxes, 2);
        assert_eq!(r.levels[1].coverage, Some(1.0));
        assert_eq!(r.levels[0].coverage, Some(12.0 * 2.0 * 2.0 / 16.0));
        // Every box lies in the root box.
        for b in all.chunks(6) {
            assert!(b[0] >= 0.0 && b[3] <= 12.0 && b[0] <= b[3] && b[1] <= b[4] && b[2] <= b[5]);
        }
        // A level past the tree is an error, not an empty array.
        assert!(matches!(ws.bounds_boxes(id, &o, 5, &mut none()), Err(Error::InvalidArgument(_))));
    }

    #[test]
    fn trees_are_cached_and_a_deeper_one_serves_a_shallower_request() {
        let (ws, id) = cube_ws();
        let deep = ws.bounds_report(id, &opts(6), &mut none()).unwrap();
        let cache = ws.get(id).unwrap().cache();
        let (boxes, spheres) = (cache.builds(), cache.sphere_builds());
        let shallow = ws.bounds_report(id, &opts(3), &mut none()).unwrap();
        assert_eq!(cache.builds(), boxes, "no new box tree");
        assert_eq!(cache.sphere_builds(), spheres, "no new sphere tree");
        assert_eq!(&deep.levels[..4], &shallow.levels[..]);
        // The same numbers as a tree built for exactly 3 levels.
        let exact3 = LevelTree::build(ws.get(id).unwrap().mesh(), 3, Split::Varying, Fit::Shrunk).unwrap();
        for l in 0..=3 {
            assert_eq!(exact3.level_box_array(l), ws.bounds_boxes(id, &opts(3), l, &mut none()).unwrap());
        }
        // Other settings are other trees.
        ws.bounds_report(id, &BoundsOptions { split: Split::Fixed, fit: Fit::Half, ..opts(3) }, &mut none()).unwrap();
        assert_eq!(cache.builds(), boxes + 1);
        ws.bounds_report(id, &BoundsOptions { sphere_fit: SphereFit::Ritter, ..opts(3) }, &mut none()).unwrap();
        assert_eq!(cache.sphere_builds(), spheres + 1);
    }

    #[test]
    fn bad_arguments_are_errors() {
        let (ws, id) = cube_ws();
        for o in [
            opts(13),
            BoundsOptions { step: Some(0.0), ..opts(2) },
            BoundsOptions { step: Some(-1.0), ..opts(2) },
            BoundsOptions { step: Some(f64::NAN), ..opts(2) },
            BoundsOptions { sphere_grid: Some(0), ..opts(2) },
        ] {
            assert!(matches!(ws.bounds_report(id, &o, &mut none()), Err(Error::InvalidArgument(_))), "{o:?}");
        }
        assert_eq!(ws.bounds_report(99, &opts(1), &mut none()), Err(Error::UnknownMesh(99)));
        assert!(ws.bounds_convergence(id, Some(&[]), &mut none()).is_err());
    }

    #[test]
    fn a_cancelled_report_caches_no_tree() {
        let (ws, id) = cube_ws();
        // Cancel at the first report of the box tree.
        let mut stop = |stage: ProgressStage, _: f64| stage != ProgressStage::BoxLevels;
        let r = ws.bounds_report(id, &opts(4), &mut Progress::new(&mut stop));
        assert_eq!(r, Err(Error::Cancelled));
        let cache = ws.get(id).unwrap().cache();
        assert_eq!(cache.builds(), 1, "only the BVH of the sampled volume was built");
        assert_eq!(cache.sphere_builds(), 0);
        // Cancel during the sphere coverage: the trees are cached, the report is not returned.
        let mut stop = |stage: ProgressStage, f: f64| !(stage == ProgressStage::SphereCoverage && f > 0.3);
        assert_eq!(ws.bounds_report(id, &opts(4), &mut Progress::new(&mut stop)), Err(Error::Cancelled));
        assert!(ws.bounds_report(id, &opts(4), &mut none()).is_ok());
    }

    #[test]
    fn progress_names_every_stage() {
        let (ws, id) = cube_ws();
        let mut stages: Vec<ProgressStage> = Vec::new();
        let mut f = |s: ProgressStage, _: f64| {
            if stages.last() != Some(&s) {
                stages.push(s);
            }
            true
        };
        ws.bounds_report(id, &opts(3), &mut Progress::new(&mut f)).unwrap();
        use ProgressStage::*;
        assert_eq!(stages, [SampledVolume, BoxLevels, SphereLevels, SphereCoverage]);
    }

    #[test]
    fn convergence_approaches_the_exact_volume() {
        // A sphere-like mesh (a subdivided octahedron pushed onto the unit sphere) is closed;
        // its sampled volume converges to its exact volume as the step falls.
        let mut ws = Workspace::new();
        let id = ws.load_obj("ball.obj", crate::testing::octa_ball_obj(4).as_bytes(), &mut none()).unwrap();
        let exact = ws.get(id).unwrap().stats().volume.unwrap();
        let c = ws.bounds_convergence(id, None, &mut none()).unwrap();
        assert_eq!(c.points.len(), 5);
        assert_eq!(c.exact, Some(exact));
        assert!(c.parity_valid && c.warning.is_none());
        let errors: Vec<f64> = c.points.iter().map(|p| p.error_percent.unwrap().abs()).collect();
        assert!(errors[4] < 1.0, "{errors:?}");
        assert!(errors[4] < errors[0], "{errors:?}");
        assert!((c.points[0].divisor - 16.0).abs() < 1e-9 && (c.points[4].divisor - 256.0).abs() < 1e-9);
        for p in &c.points {
            assert!(((p.volume - exact).abs() / exact * 100.0 - p.error_percent.unwrap().abs()).abs() < 1e-9);
        }
        // Given steps are used as given.
        let c = ws.bounds_convergence(id, Some(&[0.5, 0.1]), &mut none()).unwrap();
        assert_eq!(c.points.iter().map(|p| p.step).collect::<Vec<_>>(), [0.5, 0.1]);
        // The exact sphere of points on the unit sphere has radius ~1.
        let r = ws.bounds_report(id, &opts(2), &mut none()).unwrap();
        assert!((r.spheres.exact.radius - 1.0).abs() < 1e-6);
        assert!(r.spheres.ritter.radius >= r.spheres.exact.radius);
        assert!(r.levels[0].sphere_coverage.unwrap() > 1.0);
    }
}
