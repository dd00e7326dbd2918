//! Workspace operations for simplify (see the module of the same name).
//!
//! A simplified level is a new derived entry (`Origin::SimplifiedFrom`), placed where its source
//! stands; the source is never changed, so the user can compare and go back. Every level carries
//! its error: the sampled two-sided surface distance (`crate::distance`) to the **original** mesh,
//! the one the chain of levels (and copies) started from, relative to that mesh's bbox diagonal.
//! So a level made from a level reports its distance to what was loaded, not to its parent.
//!
//! `ms` in the report is the simplification alone: no error measurement, no stats, no copy.

use super::{Entry, MeshId, Origin, Shared, Workspace};
use crate::bvh::Bvh;
use crate::clock::now_ms;
use crate::distance::{surface_distance, Distance};
use crate::error::{Error, Result};
use crate::mesh::Mesh;
use crate::progress::{Progress, ProgressStage};
use crate::schema::{DEFAULTS, LIMITS};
use crate::simplify::{self, CurvePoint, Method, Options, StopReason};
use serde::Serialize;
use std::rc::Rc;
use tsify_next::Tsify;

/// Area samples per surface for a level's error: the larger triangle count, clamped to
/// `DEFAULTS.sampling` (every vertex is measured as well, so the max never misses a corner). On
/// `armadillo-100k.obj` the mean moves by under 1% between 20k and 200k samples.
pub fn distance_samples(a: &Mesh, b: &Mesh) -> usize {
    let s = DEFAULTS.sampling;
    a.triangles().len().max(b.triangles().len()).clamp(s.distance_samples_min, s.distance_samples_max)
}

/// One classic pass as the stage table and `--json` show it: the engine's stage plus the
/// distance of that stage's mesh to the original.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Tsify)]
#[serde(rename_all = "camelCase")]
#[tsify(missing_as_null)]
pub struct StageReport {
    /// 1-based, counted within this call.
    pub pass: u32,
    pub triangles: usize,
    /// Edges collapsed in the pass.
    pub collapses: usize,
    pub error: Distance,
    /// Surviving triangles whose normal turned over in the pass.
    pub folds: usize,
    /// Edges with more than two triangles after the pass, beyond those before it.
    pub non_manifold_created: usize,
}

/// What a simplify call made and how good it is.
#[derive(Debug, Clone, PartialEq, Serialize, Tsify)]
#[serde(rename_all = "camelCase")]
#[tsify(into_wasm_abi, missing_as_null)]
pub struct SimplifyReport {
    /// The new entry.
    pub id: MeshId,
    /// The entry that was simplified.
    pub source: MeshId,
    /// The entry the error is measured against (the lineage root).
    pub original: MeshId,
    pub method: Method,
    /// Triangles of the source.
    pub triangles_in: usize,
    pub triangles_out: usize,
    pub vertices_out: usize,
    /// Triangles of the original (for "% of original").
    pub original_triangles: usize,
    /// Edge collapses performed.
    pub collapses: usize,
    pub stop: StopReason,
    /// `stop` as a sentence.
    pub stop_note: String,
    /// QEM's own error estimate (relative to the bbox diagonal); 0 for classic.
    pub max_error_estimate: f64,
    /// Two-sided sampled distance to the original, relative to its bbox diagonal.
    pub error: Distance,
    /// With a max-error target (qem): the bound asked, relative to the bbox diagonal of the
    /// mesh simplified (the absolute one converted). `null` without one.
    pub max_error_bound: Option<f64>,
    /// Whether the bound only estimates `error`: true when the level was made from another
    /// level (the engine held the bound against that level, and `error` is measured to the
    /// original); false when the engine measured exactly what `error` measures, so
    /// `error.max ≤ maxErrorBound`.
    pub bound_is_estimate: bool,
    /// Milliseconds spent simplifying (not measuring).
    pub ms: f64,
    /// One per classic pass (empty for qem).
    pub stages: Vec<StageReport>,
    /// qem: the run's error-vs-triangles curve (triangles left, QEM's own estimate relative to
    /// the source's bbox diagonal), thinned to a few dozen points; empty for classic.
    pub curve: Vec<CurvePoint>,
    /// qem with prune (the default): the small disconnected pieces removed and their triangles.
    pub pruned: simplify::Pruned,
}

/// Simplifies `mesh`; classic runs the engine's pass loop here so that, with `keep_stages`,
/// each stage's mesh is kept for its error. Returns the result, the stage meshes and the
/// milliseconds of the simplification alone.
pub(super) fn simplify_mesh(
    mesh: &Mesh,
    options: &Options,
    keep_stages: bool,
    progress: &mut Progress,
) -> Result<(simplify::Simplified, Vec<Mesh>, f64)> {
    // The simplifiers keep positions and parts; UVs, normals, colours and materials are
    // carried over from `mesh` (formats::transfer), so a textured level stays textured.
    let carried = |(mut r, stages, ms): (simplify::Simplified, Vec<Mesh>, f64)| {
        if let Some(level) = crate::formats::transfer::carry(mesh, &r.mesh) {
            r.mesh = level;
        }
        (r, stages, ms)
    };
    match options.method {
        Method::Qem => {
            let t0 = now_ms();
            let r = simplify::simplify(mesh, options, progress)?;
            Ok(carried((r, Vec::new(), now_ms() - t0)))
        }
        Method::Classic => {
            let count = simplify::count_target(&options.target, mesh.triangles().len())?;
            let mut stages = Vec::new();
            let (r, ms) = simplify::classic::run_passes(mesh, count, options.passes, progress, |m| {
                if keep_stages {
                    stages.push(m.clone());
                }
            })?;
            Ok(carried((r, stages, ms)))
        }
    }
}

impl Workspace {
    /// Simplifies entry `id` into a new entry (see the module comment) and reports what it did.
    /// A cancelled or failed call adds nothing.
    ///
    /// Classic without `passes` runs passes until the ratio/count target, as the engine does;
    /// each pass becomes a row of `stages` with its error to the original.
    pub fn simplify(
        &mut self,
        id: MeshId,
        options: &Options,
        progress: &mut Progress,
    ) -> Result<(MeshId, SimplifyReport)> {
        let original = self.original_of(id)?;
        let source = self.get(id)?;
        let source_triangles = source.mesh().triangles().len();
        let (result, stage_meshes, ms) = simplify_mesh(source.mesh(), options, true, progress)?;

        // Every error is measured before the level is added, with a progress report after each
        // measurement, so a Cancel pressed while measuring still leaves the workspace as it was.
        let reference = self.any(original)?;
        let ref_mesh = reference.mesh();
        let ref_bvh = reference.cache().bvh(ref_mesh);
        let original_triangles = ref_mesh.triangles().len();
        let last = stage_meshes.len();
        let mut stage_errors = Vec::with_capacity(last);
        progress.report(ProgressStage::MeasuringError, 0.0)?;
        for (k, mesh) in stage_meshes.iter().enumerate().take(last.saturating_sub(1)) {
            let bvh = Bvh::build(mesh);
            stage_errors.push(surface_distance(ref_mesh, &ref_bvh, mesh, &bvh, distance_samples(ref_mesh, mesh)));
            progress.report(ProgressStage::MeasuringError, (k + 1) as f64 / last as f64)?;
        }
        let mesh = &result.mesh;
        // A bound held against the original was measured exactly so (the same meshes, samples
        // and seeds): that figure is the level's error.
        let error = match result.measured_error {
            Some(d) if original == id => d,
            _ => surface_distance(ref_mesh, &ref_bvh, mesh, &Bvh::build(mesh), distance_samples(ref_mesh, mesh)),
        };
        progress.report(ProgressStage::MeasuringError, 1.0)?;
        drop(ref_bvh);

        let stages = result
            .stages
            .iter()
            .enumerate()
            .map(|(k, s)| StageReport {
                pass: s.pass,
                triangles: s.triangles,
                collapses: s.collapses,
                error: stage_errors.get(k).copied().unwrap_or(error),
                folds: s.folds,
                non_manifold_created: s.non_manifold_created,
            })
            .collect();
        let max_error_bound = match result.method {
            Method::Qem => simplify::relative_max_error(source.mesh(), &options.target),
            Method::Classic => None,
        };
        let name = self.level_name(id, result.method, result.triangles_out)?;
        let report = SimplifyReport {
            id: 0,
            source: id,
            original,
            method: result.method,
            triangles_in: source_triangles,
            triangles_out: result.triangles_out,
            vertices_out: result.vertices_out,
            original_triangles,
            collapses: result.collapses,
            stop: result.stop,
            stop_note: result.stop.to_string(),
            max_error_estimate: result.max_error_estimate,
            error,
            max_error_bound,
            bound_is_estimate: max_error_bound.is_some() && original != id,
            ms,
            stages,
            curve: result.curve.clone(),
            pruned: result.pruned,
        };
        let level = (result.method, result.stages.len() as u32);
        let new = self.add_level(id, name, options, result.mesh, level)?;
        Ok((new, SimplifyReport { id: new, ..report }))
    }

    /// Keeps a level made from `source`: where the source stands, in its colour and up axis.
    fn add_level(
        &mut self,
        source: MeshId,
        name: String,
        options: &Options,
        mesh: Mesh,
        level: super::LevelStep,
    ) -> Result<MeshId> {
        let s = self.get(source)?;
        let origin = Origin::SimplifiedFrom { source, options: options.clone() };
        let mut e =
            Entry::new(self.unique_name(&name, None), origin, Rc::new(Shared::new(mesh, Vec::new())), s.placement);
        e.color = s.color;
        e.up = s.up;
        e.level = Some(level);
        Ok(self.insert(e))
    }

    /// The two-sided sampled distance between two entries' meshes (file coordinates, transforms
    /// ignored), relative to `a`'s bbox diagonal. `samples`: area samples per surface (default:
    /// [`distance_samples`], what simplify reports use).
    pub fn surface_distance(&self, a: MeshId, b: MeshId, samples: Option<usize>) -> Result<Distance> {
        let (ea, eb) = (self.get(a)?, self.get(b)?);
        let (ma, mb) = (ea.mesh(), eb.mesh());
        let samples = samples.unwrap_or_else(|| distance_samples(ma, mb));
        if samples > LIMITS.max_samples {
            return Err(Error::Limit(format!("{samples} samples is more than the limit of {}", LIMITS.max_samples)));
        }
        Ok(surface_distance(ma, &ea.cache().bvh(ma), mb, &eb.cache().bvh(mb), samples))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::simplify::{stop, Target};

    fn load(ws: &mut Workspace, nu: usize, nv: usize) -> MeshId {
        ws.load_obj("ball.obj", crate::testing::uv_sphere_obj(nu, nv).as_bytes(), &mut Progress::none()).unwrap()
    }

    fn ratio(r: f64) -> Options {
        Options { target: Target::ratio(r), ..Options::default() }
    }

    #[test]
    fn qem_level_is_a_new_entry_with_its_error_and_curve() {
        let mut ws = Workspace::new();
        let a = load(&mut ws, 48, 24);
        let n = ws.get(a).unwrap().stats().triangles;
        let (id, r) = ws.simplify(a, &ratio(0.1), &mut Progress::none()).unwrap();
        assert_ne!(id, a);
        assert_eq!(r.id, id);
        assert_eq!((r.source, r.original, r.triangles_in, r.original_triangles), (a, a, n, n));
        assert_eq!(ws.get(a).unwrap().stats().triangles, n, "the source is unchanged");
        let e = ws.get(id).unwrap();
        assert_eq!(e.origin, Origin::SimplifiedFrom { source: a, options: ratio(0.1) });
        assert_eq!(e.stats().triangles, r.triangles_out);
        let want = (0.1 * n as f64).round();
        assert!((r.triangles_out as f64 - want).abs() <= want * 0.01 + 1.0, "{} vs {want}", r.triangles_out);
        assert!(r.error.max > 0.0 && r.error.max < 0.05, "{:?}", r.error);
        assert!(r.error.mean > 0.0 && r.error.mean < r.error.max, "{:?}", r.error);
        assert!(r.ms >= 0.0);
        assert!(r.stages.is_empty());
        assert!(e.name.starts_with("ball.obj · qem "), "{}", e.name);
        // The run's whole error-vs-triangles curve comes with it.
        let c = &r.curve;
        // From the input with no error down to the result at the run's own estimate, in a few
        // dozen points, falling in triangles and never falling in error.
        assert!(c.len() > 20 && c.len() < 80, "{} points", c.len());
        assert_eq!((c[0].triangles, c[0].error), (n, 0.0));
        let last = c.last().unwrap();
        assert_eq!(last.triangles, r.triangles_out);
        assert!((last.error - r.max_error_estimate).abs() <= 1e-12 * r.max_error_estimate.max(1.0));
        assert!(c.windows(2).all(|w| w[1].triangles < w[0].triangles && w[1].error >= w[0].error), "{c:?}");
        assert!(last.error > 0.0);
        // Classic has stages instead.
        let classic = Options { method: Method::Classic, passes: Some(1), ..Options::default() };
        assert!(ws.simplify(a, &classic, &mut Progress::none()).unwrap().1.curve.is_empty());
    }

    #[test]
    fn the_error_is_to_the_original_and_grows_level_by_level() {
        let mut ws = Workspace::new();
        let a = load(&mut ws, 48, 24);
        let (l1, r1) = ws.simplify(a, &ratio(0.5), &mut Progress::none()).unwrap();
        let (l2, r2) = ws.simplify(l1, &ratio(0.2), &mut Progress::none()).unwrap();
        assert_eq!((r2.source, r2.original), (l1, a));
        assert_eq!(r2.triangles_in, r1.triangles_out);
        assert!(r2.error.max > r1.error.max, "{:?} then {:?}", r1.error, r2.error);
        // The reported error equals the distance measured afresh between the entries.
        let d = ws.surface_distance(a, l2, None).unwrap();
        assert_eq!(d, r2.error);
        // With the original purged, it is still the reference (retained for its levels).
        ws.purge(a);
        assert_eq!(ws.original_of(l2).unwrap(), a);
        let (_, r3) = ws.simplify(l2, &ratio(0.5), &mut Progress::none()).unwrap();
        assert_eq!((r3.original, r3.original_triangles), (a, r1.triangles_in));
    }

    #[test]
    fn a_max_error_level_reports_its_bound_and_whether_it_is_held_or_estimated() {
        let mut ws = Workspace::new();
        let a = load(&mut ws, 48, 24);
        let bound = |e: f64| Options { target: Target { max_error: Some(e), ..Target::NONE }, ..Options::default() };
        let (l1, r1) = ws.simplify(a, &bound(0.004), &mut Progress::none()).unwrap();
        assert_eq!((r1.max_error_bound, r1.bound_is_estimate), (Some(0.004), false));
        assert!(r1.error.max <= 0.004 && r1.triangles_out < r1.triangles_in, "{r1:?}");
        assert_eq!(ws.surface_distance(a, l1, None).unwrap(), r1.error, "the engine's figure is the report's measure");
        // From a level, the bound is held against that level: to the original it is an estimate.
        let (_, r2) = ws.simplify(l1, &bound(0.004), &mut Progress::none()).unwrap();
        assert_eq!((r2.max_error_bound, r2.bound_is_estimate), (Some(0.004), true));
        let (_, r3) = ws.simplify(a, &ratio(0.5), &mut Progress::none()).unwrap();
        assert_eq!((r3.max_error_bound, r3.bound_is_estimate), (None, false));
    }

    #[test]
    fn classic_passes_fill_stages_with_falling_counts_and_rising_error() {
        let mut ws = Workspace::new();
        let a = load(&mut ws, 48, 24);
        let o = Options { method: Method::Classic, passes: Some(3), ..Options::default() };
        let (id, r) = ws.simplify(a, &o, &mut Progress::none()).unwrap();
        assert_eq!(r.stages.len(), 3);
        assert_eq!(r.stop, stop::PASSES_DONE);
        assert_eq!(r.stages.iter().map(|s| s.pass).collect::<Vec<_>>(), vec![1, 2, 3]);
        for w in r.stages.windows(2) {
            assert!(w[1].triangles < w[0].triangles, "{:?}", r.stages);
            assert!(w[1].error.max >= w[0].error.max, "{:?}", r.stages);
        }
        assert_eq!(r.stages[2].triangles, r.triangles_out);
        assert_eq!(r.stages[2].error, r.error);
        assert_eq!(ws.get(id).unwrap().stats().triangles, r.triangles_out);
        // The same as the core's own classic run.
        let core = simplify::simplify(ws.get(a).unwrap().mesh(), &o, &mut Progress::none()).unwrap();
        assert_eq!(core.triangles_out, r.triangles_out);
        assert_eq!(
            core.stages.iter().map(|s| s.triangles).collect::<Vec<_>>(),
            r.stages.iter().map(|s| s.triangles).collect::<Vec<_>>()
        );
        // One pass at a time from each level gives the same counts as three in one call.
        let one = Options { passes: Some(1), ..o.clone() };
        let mut level = a;
        for s in &r.stages {
            let (next, rr) = ws.simplify(level, &one, &mut Progress::none()).unwrap();
            assert_eq!(rr.triangles_out, s.triangles);
            assert_eq!(rr.stages.len(), 1);
            assert!((rr.error.max - s.error.max).abs() < 1e-12);
            level = next;
        }
    }

    #[test]
    fn classic_without_passes_runs_until_the_target() {
        let mut ws = Workspace::new();
        let a = load(&mut ws, 48, 24);
        let n = ws.get(a).unwrap().stats().triangles;
        let o = Options { method: Method::Classic, ..ratio(0.2) };
        let (_, r) = ws.simplify(a, &o, &mut Progress::none()).unwrap();
        assert_eq!(r.stop, stop::TARGET_REACHED);
        assert!(r.triangles_out as f64 <= 0.2 * n as f64);
        assert!(r.stages.len() >= 2);
        assert!(
            r.stages[r.stages.len() - 2].triangles as f64 > 0.2 * n as f64,
            "stops at the first pass under the target"
        );
    }

    #[test]
    fn bad_arguments_and_cancel_add_nothing() {
        let mut ws = Workspace::new();
        let a = load(&mut ws, 24, 12);
        for o in [ratio(2.0), Options { method: Method::Classic, ..ratio(-1.0) }] {
            assert!(matches!(ws.simplify(a, &o, &mut Progress::none()), Err(Error::InvalidArgument(_))));
        }
        let mut no = |_: ProgressStage, _: f64| false;
        assert_eq!(ws.simplify(a, &ratio(0.1), &mut Progress::new(&mut no)).unwrap_err(), Error::Cancelled);
        let o = Options { method: Method::Classic, passes: Some(2), ..Options::default() };
        assert_eq!(ws.simplify(a, &o, &mut Progress::new(&mut no)).unwrap_err(), Error::Cancelled);
        // A cancel that arrives while the error is being measured still adds nothing.
        let mut at_last = |stage: ProgressStage, f: f64| !(stage == ProgressStage::MeasuringError && f >= 1.0);
        assert_eq!(ws.simplify(a, &ratio(0.1), &mut Progress::new(&mut at_last)).unwrap_err(), Error::Cancelled);
        assert_eq!(ws.simplify(99, &ratio(0.1), &mut Progress::none()).unwrap_err(), Error::UnknownMesh(99));
        assert_eq!(ws.ids().collect::<Vec<_>>(), vec![a]);
    }

    #[test]
    fn distance_to_itself_is_zero() {
        let mut ws = Workspace::new();
        let a = load(&mut ws, 24, 12);
        let b = ws.copy(a, &Default::default()).unwrap();
        let d = ws.surface_distance(a, b, Some(5000)).unwrap();
        assert!(d.max < 1e-6 && d.mean < 1e-6, "{d:?} (f32 rounding only)");
        assert!(ws.surface_distance(a, 42, None).is_err());
        assert_eq!(
            ws.surface_distance(a, b, Some(LIMITS.max_samples + 1)).unwrap_err().code(),
            crate::error::ErrorCode::Limit
        );
    }
}
