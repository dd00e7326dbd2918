//! Workspace operations for simplify (see the module of the same name).
//!
//! A simplified level is a new derived entry (`Origin::SimplifiedFrom`), placed where its source
//! stands; the source is never changed, so the user can compare and go back. Every level carries
//! its error: the sampled two-sided surface distance (`crate::distance`) to the **original** mesh,
//! the one the chain of levels (and copies) started from, relative to that mesh's bbox diagonal.
//! So a level made from a level reports its distance to what was loaded, not to its parent.
//!
//! `ms` in the report is the simplification alone: no error measurement, no stats, no copy.

use super::{MeshId, Origin, Workspace};
use crate::bvh::sah::Bvh;
use crate::distance::{surface_distance, Distance};
use crate::error::{Error, Result};
use crate::mesh::Mesh;
use crate::progress::Progress;
use crate::simplify::{self, classic_pass, stop, Method, Options, Stage};
use serde::Serialize;
use tsify_next::Tsify;

/// Area samples per surface for a level's error: the larger triangle count, between 20k and
/// 100k (every vertex is measured as well, so the max never misses a corner). On
/// `armadillo-100k.obj` the mean moves by under 1% between 20k and 200k samples.
pub fn distance_samples(a: &Mesh, b: &Mesh) -> usize {
    a.triangles().len().max(b.triangles().len()).clamp(20_000, 100_000)
}

/// One classic pass as the stage table and `--json` show it: the core's [`Stage`] plus the
/// distance of that stage's mesh to the original.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Tsify)]
#[serde(rename_all = "camelCase")]
#[tsify(missing_as_null)]
pub struct StageReport {
    /// 1-based, counted within this call.
    pub pass: u32,
    pub triangles: usize,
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
    /// The entry the error is measured against (the start of the chain of levels and copies).
    pub original: MeshId,
    pub method: Method,
    /// Triangles of the source.
    pub triangles_in: usize,
    pub triangles_out: usize,
    pub vertices_out: usize,
    /// Triangles of the original (for "% of original").
    pub original_triangles: usize,
    pub collapses: usize,
    /// Why it stopped: one of `simplify::stop`.
    pub stop: String,
    /// QEM's own error estimate (relative to the bbox diagonal); 0 for classic.
    pub max_error_estimate: f64,
    /// Two-sided sampled distance to the original, relative to its bbox diagonal.
    pub error: Distance,
    /// Milliseconds spent simplifying (not measuring).
    pub ms: f64,
    /// One per classic pass (empty for qem).
    pub stages: Vec<StageReport>,
}

/// Milliseconds from an arbitrary origin, with sub-millisecond resolution where there is one.
fn now_ms() -> f64 {
    #[cfg(target_arch = "wasm32")]
    {
        use wasm_bindgen::JsCast;
        let perf = js_sys::Reflect::get(&js_sys::global(), &"performance".into()).ok();
        if let Some(now) = perf
            .as_ref()
            .and_then(|p| js_sys::Reflect::get(p, &"now".into()).ok())
            .and_then(|f| f.dyn_into::<js_sys::Function>().ok())
        {
            if let Some(t) = now.call0(perf.as_ref().unwrap()).ok().and_then(|v| v.as_f64()) {
                return t;
            }
        }
        js_sys::Date::now()
    }
    #[cfg(not(target_arch = "wasm32"))]
    {
        use std::sync::OnceLock;
        use std::time::Instant;
        static START: OnceLock<Instant> = OnceLock::new();
        START.get_or_init(Instant::now).elapsed().as_secs_f64() * 1e3
    }
}

impl Workspace {
    /// The entry a chain of levels and copies started from (the first one whose source is gone
    /// counts as the start).
    pub fn original_of(&self, id: MeshId) -> Result<MeshId> {
        let mut current = id;
        // Ids only grow along a chain, so this ends; the bound guards against a bad entry.
        for _ in 0..=self.entries.len() {
            let source = match self.get(current)?.origin {
                Origin::Loaded => return Ok(current),
                Origin::CopyOf { source } | Origin::SimplifiedFrom { source } => source,
            };
            if self.get(source).is_err() {
                return Ok(current);
            }
            current = source;
        }
        Ok(current)
    }

    /// Simplifies entry `id` into a new entry (see the module comment) and reports what it did.
    /// A cancelled or failed call adds nothing.
    ///
    /// Classic without `passes` runs passes until the ratio/count target, as the core does; each
    /// pass becomes a row of `stages` with its error to the original.
    pub fn simplify(
        &mut self,
        id: MeshId,
        options: &Options,
        progress: &mut Progress,
    ) -> Result<(MeshId, SimplifyReport)> {
        let original = self.original_of(id)?;
        let source = self.get(id)?;
        let source_name = source.name.clone();
        let source_triangles = source.mesh().triangles().len();

        let (result, ms, stage_meshes) = match options.method {
            Method::Qem => {
                let t0 = now_ms();
                let r = simplify::simplify(source.mesh(), options, progress)?;
                (r, now_ms() - t0, Vec::new())
            }
            Method::Classic => {
                let t0 = now_ms();
                let r = simplify::simplify(source.mesh(), &Options { passes: Some(0), ..*options }, progress)?;
                // Validates the arguments exactly as the core does, then runs the passes here so
                // each stage's mesh is kept for its error.
                let mut ms = now_ms() - t0;
                let (r, stage_meshes, pass_ms) = classic_passes(source.mesh(), r, options, progress)?;
                ms += pass_ms;
                (r, ms, stage_meshes)
            }
        };

        // Every error is measured before the level is added, with a progress report after each
        // measurement, so a Cancel pressed while measuring still leaves the workspace as it was.
        let reference = self.get(original)?;
        let ref_mesh = reference.mesh();
        let ref_bvh = reference.cache().bvh(ref_mesh);
        let original_triangles = ref_mesh.triangles().len();
        let last = stage_meshes.len();
        let mut stage_errors = Vec::with_capacity(last);
        progress.report("measuring error", 0.0)?;
        for (k, mesh) in stage_meshes.iter().enumerate().take(last.saturating_sub(1)) {
            let bvh = Bvh::build(mesh);
            stage_errors.push(surface_distance(ref_mesh, &ref_bvh, mesh, &bvh, distance_samples(ref_mesh, mesh)));
            progress.report("measuring error", (k + 1) as f64 / last as f64)?;
        }
        let mesh = &result.mesh;
        let error = surface_distance(ref_mesh, &ref_bvh, mesh, &Bvh::build(mesh), distance_samples(ref_mesh, mesh));
        progress.report("measuring error", 1.0)?;
        drop(ref_bvh);

        let name = level_name(&source_name, &result, original_triangles);
        let core_stages = result.stages.clone();
        let summary = (
            result.method,
            result.triangles_out,
            result.vertices_out,
            result.collapses,
            result.stop.clone(),
            result.max_error_estimate,
        );
        let new = self.add_derived(id, &name, Origin::SimplifiedFrom { source: id }, result.mesh, Vec::new())?;
        let stages = core_stages
            .iter()
            .enumerate()
            .map(|(k, s)| StageReport {
                pass: s.pass,
                triangles: s.triangles,
                error: stage_errors.get(k).copied().unwrap_or(error),
                folds: s.folds,
                non_manifold_created: s.non_manifold_created,
            })
            .collect();
        let (method, triangles_out, vertices_out, collapses, stop, max_error_estimate) = summary;
        let report = SimplifyReport {
            id: new,
            source: id,
            original,
            method,
            triangles_in: source_triangles,
            triangles_out,
            vertices_out,
            original_triangles,
            collapses,
            stop,
            max_error_estimate,
            error,
            ms,
            stages,
        };
        Ok((new, report))
    }

    /// The two-sided sampled distance between two entries' meshes (file coordinates, transforms
    /// ignored), relative to `a`'s bbox diagonal. `samples`: area samples per surface (default:
    /// [`distance_samples`], what simplify reports use).
    pub fn surface_distance(&self, a: MeshId, b: MeshId, samples: Option<usize>) -> Result<Distance> {
        let (ea, eb) = (self.get(a)?, self.get(b)?);
        let (ma, mb) = (ea.mesh(), eb.mesh());
        let samples = samples.unwrap_or_else(|| distance_samples(ma, mb));
        if samples > 10_000_000 {
            return Err(Error::InvalidArgument(format!("{samples} samples is more than 10,000,000")));
        }
        Ok(surface_distance(ma, &ea.cache().bvh(ma), mb, &eb.cache().bvh(mb), samples))
    }
}

/// Classic passes on `mesh` with the core's `classic_pass`, numbered from 1, stopping as
/// `simplify::simplify` does (exactly `passes`, or until the ratio/count target; a pass that
/// removes nothing ends it). `checked` is the core's answer for zero passes: the arguments are
/// valid and the input is compacted. Returns the result, each stage's mesh, and the pass time.
fn classic_passes(
    mesh: &Mesh,
    checked: simplify::Simplified,
    options: &Options,
    progress: &mut Progress,
) -> Result<(simplify::Simplified, Vec<Mesh>, f64)> {
    let n = mesh.triangles().len();
    let count = count_target(options, n);
    let mut current = checked.mesh;
    let mut stages: Vec<Stage> = Vec::new();
    let mut meshes: Vec<Mesh> = Vec::new();
    let mut ms = 0.0;
    let reason = loop {
        match options.passes {
            Some(k) if stages.len() as u32 >= k => break stop::PASSES_DONE,
            None if count.is_some_and(|c| current.triangles().len() <= c) => {
                break if stages.is_empty() { stop::AT_OR_ABOVE_INPUT } else { stop::TARGET_REACHED };
            }
            None if count.is_none() => break stop::AT_OR_ABOVE_INPUT,
            _ => {}
        }
        let frac = match options.passes {
            Some(k) => stages.len() as f64 / k as f64,
            None => stages.len() as f64 / (stages.len() + 1) as f64,
        };
        progress.report("classic pass", frac)?;
        let t0 = now_ms();
        let (next, mut stage) = classic_pass(&current);
        ms += now_ms() - t0;
        if next.triangles().len() == current.triangles().len() {
            break stop::PASS_REMOVED_NOTHING;
        }
        stage.pass = stages.len() as u32 + 1;
        stages.push(stage);
        meshes.push(next.clone());
        current = next;
    };
    let r = simplify::Simplified {
        triangles_in: n,
        triangles_out: current.triangles().len(),
        vertices_out: current.positions().len(),
        mesh: current,
        method: Method::Classic,
        collapses: stages.len(),
        stop: reason.to_string(),
        max_error_estimate: 0.0,
        stages,
    };
    Ok((r, meshes, ms))
}

/// The count the ratio/triangles target asks for (arguments already checked by the core).
fn count_target(options: &Options, n: usize) -> Option<usize> {
    let t = &options.target;
    let from_ratio = t.ratio.map(|r| (r * n as f64).round() as usize);
    match (from_ratio, t.triangles) {
        (Some(a), Some(b)) => Some(a.max(b)),
        (a, b) => a.or(b),
    }
}

/// "spot.obj · qem 10%", "spot.obj · classic 43%" (of the original's triangles).
fn level_name(source: &str, r: &simplify::Simplified, original_triangles: usize) -> String {
    let base = source.split(" · ").next().unwrap_or(source);
    let pct = if original_triangles > 0 { 100.0 * r.triangles_out as f64 / original_triangles as f64 } else { 0.0 };
    let pct = if pct >= 10.0 || pct == 0.0 { format!("{pct:.0}%") } else { format!("{pct:.2}%") };
    match r.method {
        Method::Qem => format!("{base} · qem {pct}"),
        Method::Classic => format!("{base} · classic {pct}"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::simplify::Target;
    use std::fmt::Write;

    /// A closed, finely tessellated sphere (UV grid), as OBJ text.
    fn sphere_obj(nu: usize, nv: usize) -> String {
        let mut s = String::new();
        writeln!(s, "v 0 1 0").unwrap();
        for i in 1..nv {
            let th = std::f64::consts::PI * i as f64 / nv as f64;
            for j in 0..nu {
                let ph = 2.0 * std::f64::consts::PI * j as f64 / nu as f64;
                writeln!(s, "v {} {} {}", th.sin() * ph.cos(), th.cos(), th.sin() * ph.sin()).unwrap();
            }
        }
        writeln!(s, "v 0 -1 0").unwrap();
        let ring = |i: usize, j: usize| 2 + (i - 1) * nu + j % nu;
        for j in 0..nu {
            writeln!(s, "f 1 {} {}", ring(1, j + 1), ring(1, j)).unwrap();
        }
        for i in 1..nv - 1 {
            for j in 0..nu {
                let (a, b, c, d) = (ring(i, j), ring(i, j + 1), ring(i + 1, j + 1), ring(i + 1, j));
                writeln!(s, "f {a} {b} {c}\nf {a} {c} {d}").unwrap();
            }
        }
        let south = 2 + (nv - 1) * nu;
        for j in 0..nu {
            writeln!(s, "f {south} {} {}", ring(nv - 1, j), ring(nv - 1, j + 1)).unwrap();
        }
        s
    }

    fn load(ws: &mut Workspace, nu: usize, nv: usize) -> MeshId {
        ws.load_obj("ball.obj", sphere_obj(nu, nv).as_bytes(), &mut Progress::none()).unwrap()
    }

    fn ratio(r: f64) -> Options {
        Options { target: Target { ratio: Some(r), triangles: None, max_error: None }, ..Options::default() }
    }

    #[test]
    fn qem_level_is_a_new_entry_with_its_error() {
        let mut ws = Workspace::new();
        let a = load(&mut ws, 48, 24);
        let n = ws.get(a).unwrap().stats().triangles;
        let (id, r) = ws.simplify(a, &ratio(0.1), &mut Progress::none()).unwrap();
        assert_ne!(id, a);
        assert_eq!(r.id, id);
        assert_eq!((r.source, r.original, r.triangles_in, r.original_triangles), (a, a, n, n));
        assert_eq!(ws.get(a).unwrap().stats().triangles, n, "the source is unchanged");
        let e = ws.get(id).unwrap();
        assert_eq!(e.origin, Origin::SimplifiedFrom { source: a });
        assert_eq!(e.stats().triangles, r.triangles_out);
        let want = (0.1 * n as f64).round();
        assert!((r.triangles_out as f64 - want).abs() <= want * 0.01 + 1.0, "{} vs {want}", r.triangles_out);
        assert!(r.error.max > 0.0 && r.error.max < 0.05, "{:?}", r.error);
        assert!(r.error.mean > 0.0 && r.error.mean < r.error.max, "{:?}", r.error);
        assert!(r.ms >= 0.0);
        assert!(r.stages.is_empty());
        assert!(e.name.starts_with("ball.obj · qem "), "{}", e.name);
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
        // With the original gone, the level's own source is the reference.
        ws.remove(a).unwrap();
        assert_eq!(ws.original_of(l2).unwrap(), l1);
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
        let one = Options { passes: Some(1), ..o };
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
        let mut no = |_: &str, _: f64| false;
        assert_eq!(ws.simplify(a, &ratio(0.1), &mut Progress::new(&mut no)).unwrap_err(), Error::Cancelled);
        let o = Options { method: Method::Classic, passes: Some(2), ..Options::default() };
        assert_eq!(ws.simplify(a, &o, &mut Progress::new(&mut no)).unwrap_err(), Error::Cancelled);
        // A cancel that arrives while the error is being measured still adds nothing.
        let mut at_last = |stage: &str, f: f64| !(stage == "measuring error" && f >= 1.0);
        assert_eq!(ws.simplify(a, &ratio(0.1), &mut Progress::new(&mut at_last)).unwrap_err(), Error::Cancelled);
        assert_eq!(ws.simplify(99, &ratio(0.1), &mut Progress::none()).unwrap_err(), Error::UnknownMesh(99));
        assert_eq!(ws.ids().collect::<Vec<_>>(), vec![a]);
    }

    #[test]
    fn a_level_stands_where_its_source_stands() {
        let mut ws = Workspace::new();
        let a = load(&mut ws, 24, 12);
        let t = glam::DMat4::from_translation(glam::DVec3::new(3.0, 0.0, 0.0));
        ws.set_transform(a, &t.to_cols_array()).unwrap();
        let (id, _) = ws.simplify(a, &ratio(0.5), &mut Progress::none()).unwrap();
        assert_eq!(ws.get(id).unwrap().transform(), t);
    }

    #[test]
    fn distance_to_itself_is_zero() {
        let mut ws = Workspace::new();
        let a = load(&mut ws, 24, 12);
        let b = ws.copy(a, "copy").unwrap();
        let d = ws.surface_distance(a, b, Some(5000)).unwrap();
        assert!(d.max < 1e-6 && d.mean < 1e-6, "{d:?} (f32 rounding only)");
        assert!(ws.surface_distance(a, 42, None).is_err());
    }
}
