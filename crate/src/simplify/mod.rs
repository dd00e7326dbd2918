//! Edge-collapse simplification: one engine, two cost strategies.
//!
//! - [`Method::Qem`] (the default): Garland–Heckbert quadrics in f64, area weighted, optimal
//!   placement with a small regulariser, a binary heap with lazy invalidation, and the guards
//!   that keep the surface valid (link condition, no flip, a normal-deviation limit, no zero-area
//!   or duplicate triangle, boundaries held by penalty planes, parts never merged). See `qem.rs`.
//! - [`Method::Classic`]: the 2012 project's flatness-ordered midpoint pass, reproduced
//!   faithfully, without guards; it only counts what it breaks. See `classic.rs`.
//!
//! Both return a new, compacted [`Mesh`] (unreferenced vertices dropped, the part and material
//! of every triangle kept, the same `parts()`, UVs / normals / colours carried over and
//! interpolated where vertices moved: `attributes.rs`), so the caller keeps the original. qem
//! holds UV seams, normal creases and material borders like part borders unless `permissive`.
//!
//! Targets (`Target`): `ratio` of the input triangles, an absolute `triangles` count, and
//! `max_error` (relative to the bbox diagonal) or `max_error_absolute` (model units): a bound on
//! the two-sided sampled distance to the input, held by measurement (`bound.rs`); when several
//! are given, the first reached stops. Arguments that make no sense (a ratio outside [0, 1] or not finite,
//! a negative or non-finite `max_error`, no target at all) are `Error::InvalidArgument`. Targets
//! that cannot be reached are not errors: a target of 0 triangles runs until the guards stop,
//! a target at or above the input returns the input (compacted) unchanged; `stop` says which.

mod attribute_cost;
mod attributes;
mod batched;
mod bound;
pub(crate) mod classic;
mod collapse;
mod curve;
pub use curve::CurvePoint;
mod fast;
mod heap;
mod prune;
pub use prune::Pruned;
mod qem;
mod quadric;
mod relax;
mod state;

pub use classic::{classic_pass, flatness};

use crate::error::{Error, Result};
use crate::mesh::Mesh;
use crate::progress::Progress;
use serde::{Deserialize, Serialize};
use tsify_next::Tsify;

/// Why a simplification stopped (the report's `stop`; its sentence is `Display`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Tsify)]
#[serde(rename_all = "kebab-case")]
#[tsify(missing_as_null)]
pub enum StopReason {
    TargetReached,
    MaxErrorReached,
    /// The guards allow no further collapse.
    Guards,
    /// The target is at or above the input: nothing to do.
    AtOrAboveInput,
    PassesDone,
    PassRemovedNothing,
}

impl std::fmt::Display for StopReason {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            StopReason::TargetReached => "target reached",
            StopReason::MaxErrorReached => "max error reached",
            StopReason::Guards => "the guards allow no further collapse",
            StopReason::AtOrAboveInput => "the target is at or above the input: nothing to do",
            StopReason::PassesDone => "passes done",
            StopReason::PassRemovedNothing => "a pass removed nothing",
        })
    }
}

impl StopReason {
    /// Whether the call did what it was asked (a target, a max error or its passes).
    pub fn reached(self) -> bool {
        matches!(self, StopReason::TargetReached | StopReason::MaxErrorReached | StopReason::PassesDone)
    }
}

/// The stop reasons under their old names, for the engines.
pub mod stop {
    use super::StopReason;
    pub const TARGET_REACHED: StopReason = StopReason::TargetReached;
    pub const MAX_ERROR_REACHED: StopReason = StopReason::MaxErrorReached;
    pub const GUARDS: StopReason = StopReason::Guards;
    pub const AT_OR_ABOVE_INPUT: StopReason = StopReason::AtOrAboveInput;
    pub const PASSES_DONE: StopReason = StopReason::PassesDone;
    pub const PASS_REMOVED_NOTHING: StopReason = StopReason::PassRemovedNothing;
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, Tsify)]
#[tsify(missing_as_null)]
#[serde(rename_all = "lowercase")]
pub enum SimplifyMethod {
    /// Quadric error metrics with guards (the default).
    #[default]
    Qem,
    /// The 2012 flatness + midpoint pass, no guards.
    Classic,
}

/// The engines' name for [`SimplifyMethod`].
pub type Method = SimplifyMethod;

/// Which qem engine runs: `Best` (the guarded heap/batched engine, `qem.rs`) or `Fast`
/// (meshoptimizer's structure: f32 quadrics, sorted passes, one collapse per vertex per pass,
/// `fast/`). A max-error target always runs `Best` (the bound is measured on its state).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Tsify)]
#[tsify(missing_as_null)]
#[serde(rename_all = "lowercase")]
pub enum SimplifyQuality {
    Fast,
    Best,
}

impl Default for SimplifyQuality {
    fn default() -> Self {
        crate::schema::DEFAULTS.simplify.quality
    }
}

/// When to stop. Every field is optional; the first one reached stops. `{}` (and
/// `Target::default()`) is no target at all, which `simplify` refuses; the default *options*
/// carry `schema::DEFAULTS.simplify.target`.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize, Tsify)]
#[tsify(missing_as_null)]
#[serde(rename_all = "camelCase", default)]
pub struct Target {
    /// Fraction of the input triangles to keep, in [0, 1].
    pub ratio: Option<f64>,
    /// Triangle count to reach.
    pub triangles: Option<usize>,
    /// Largest allowed error, relative to the bbox diagonal (qem only): the result's
    /// two-sided sampled distance to the input (the report's measure) stays at or under it.
    pub max_error: Option<f64>,
    /// The same in model units (qem only); with both, the smaller bound holds.
    pub max_error_absolute: Option<f64>,
}

impl Target {
    pub const NONE: Target = Target { ratio: None, triangles: None, max_error: None, max_error_absolute: None };

    pub const fn ratio(r: f64) -> Target {
        Target { ratio: Some(r), ..Target::NONE }
    }
}

/// How much attribute error weighs against position error in a collapse's cost (qem).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Tsify)]
#[tsify(missing_as_null)]
#[serde(rename_all = "camelCase", default)]
pub struct AttributeWeights {
    pub uv: f64,
    pub normal: f64,
}

impl Default for AttributeWeights {
    fn default() -> Self {
        crate::schema::DEFAULTS.simplify.attribute_weights
    }
}

/// Every field may be left out: `{}` is [`crate::schema::DEFAULTS`]`.simplify`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Tsify)]
#[serde(rename_all = "camelCase", default)]
#[tsify(missing_as_null)]
pub struct SimplifyOptions {
    pub method: SimplifyMethod,
    /// qem only: the engine (see [`SimplifyQuality`]).
    pub quality: SimplifyQuality,
    pub target: Target,
    /// Freeze boundary and part-border vertices: they neither move nor go (qem).
    pub lock_border: bool,
    /// Classic only: run exactly this many passes (fewer if a pass removes nothing), ignoring
    /// `target`. Without it, classic runs passes until the ratio/count target is reached.
    pub passes: Option<u32>,
    /// QEM: the largest angle, in degrees, a triangle's normal may turn in one collapse.
    pub max_normal_change_deg: f64,
    /// Drop small disconnected parts (qem).
    pub prune: bool,
    /// Collapse across UV seams and material borders (qem).
    pub permissive: bool,
    pub attribute_weights: AttributeWeights,
    /// Vertices (mesh indices) that neither move nor go (qem; from the API only).
    pub locked_vertices: Option<Vec<u32>>,
}

/// The engines' name for [`SimplifyOptions`].
pub type Options = SimplifyOptions;

impl Default for SimplifyOptions {
    fn default() -> Self {
        crate::schema::DEFAULTS.simplify
    }
}

/// One classic pass, as the stage table shows it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Stage {
    /// 1-based pass number.
    pub pass: u32,
    /// Triangles after the pass.
    pub triangles: usize,
    /// Edges collapsed in the pass.
    pub collapses: usize,
    /// Surviving triangles whose normal points against their normal before the pass.
    pub folds: usize,
    /// Edges with more than two triangles after the pass, beyond those before it.
    pub non_manifold_created: usize,
}

/// A simplified level: the new mesh and what the engine says about it.
#[derive(Debug, Clone)]
pub struct Simplified {
    pub mesh: Mesh,
    pub method: Method,
    pub triangles_in: usize,
    pub triangles_out: usize,
    pub vertices_out: usize,
    /// Edge collapses performed.
    pub collapses: usize,
    pub stop: StopReason,
    /// QEM's own estimate: sqrt(largest area-normalised quadric error of a collapse) / bbox
    /// diagonal. 0 for classic (measure with a surface distance instead).
    pub max_error_estimate: f64,
    /// With a max-error target (qem): the two-sided sampled distance to the input, relative to
    /// its bbox diagonal, as the engine measured it to hold the bound (`bound.rs`; the report's
    /// own measure, so `max` ≤ the bound asked). `None` without one: then only the estimate.
    pub measured_error: Option<crate::distance::Distance>,
    /// One per classic pass (empty for qem).
    pub stages: Vec<Stage>,
    /// qem: the error-vs-triangles curve of the run (empty for classic).
    pub curve: Vec<CurvePoint>,
    /// qem with `prune`: the small disconnected pieces removed (`prune.rs`).
    pub pruned: Pruned,
}

impl Simplified {
    /// A qem result (either engine) before any measured error: `out` from `triangles_in`.
    pub(crate) fn qem(
        out: Mesh,
        triangles_in: usize,
        stop: StopReason,
        collapses: usize,
        max_error_estimate: f64,
        curve: Vec<CurvePoint>,
    ) -> Simplified {
        Simplified {
            method: Method::Qem,
            triangles_in,
            triangles_out: out.triangles().len(),
            vertices_out: out.positions().len(),
            mesh: out,
            collapses,
            stop,
            max_error_estimate,
            measured_error: None,
            stages: Vec::new(),
            curve,
            pruned: Pruned::default(),
        }
    }
}

/// The triangle count `target` asks for on a mesh of `n` triangles (`None`: no count target):
/// the larger of the ratio's and the count's, so the first reached stops.
pub(crate) fn count_target(target: &Target, n: usize) -> Result<Option<usize>> {
    let mut count: Option<usize> = None;
    if let Some(r) = target.ratio {
        if !r.is_finite() || !(0.0..=1.0).contains(&r) {
            return Err(Error::InvalidArgument(format!("ratio {r} is not between 0 and 1")));
        }
        count = Some((r * n as f64).round() as usize);
    }
    if let Some(t) = target.triangles {
        count = Some(count.map_or(t, |c| c.max(t)));
    }
    Ok(count)
}

fn non_negative(what: &str, v: Option<f64>) -> Result<()> {
    match v {
        Some(e) if !e.is_finite() || e < 0.0 => {
            Err(Error::InvalidArgument(format!("{what} {e} is not a finite number ≥ 0")))
        }
        _ => Ok(()),
    }
}

/// Checks what no engine can work with, before any work.
fn check(mesh: &Mesh, options: &Options) -> Result<()> {
    non_negative("max error", options.target.max_error)?;
    non_negative("absolute max error", options.target.max_error_absolute)?;
    non_negative("UV weight", Some(options.attribute_weights.uv))?;
    non_negative("normal weight", Some(options.attribute_weights.normal))?;
    if let Some(v) =
        options.locked_vertices.as_ref().and_then(|l| l.iter().find(|&&v| v as usize >= mesh.positions().len()))
    {
        return Err(Error::InvalidArgument(format!(
            "locked vertex {v} is not a vertex of the mesh ({} vertices)",
            mesh.positions().len()
        )));
    }
    Ok(())
}

/// The relative bound the engine stops at: `max_error`, or the absolute one over the bbox
/// diagonal, whichever is smaller.
pub(crate) fn relative_max_error(mesh: &Mesh, target: &Target) -> Option<f64> {
    // The bbox only when asked for: it is a scan of every corner.
    let absolute = target.max_error_absolute.map(|e| {
        let diag = mesh.bbox().diagonal();
        if diag > 0.0 {
            e / diag
        } else {
            0.0
        }
    });
    match (target.max_error, absolute) {
        (Some(a), Some(b)) => Some(a.min(b)),
        (a, b) => a.or(b),
    }
}

/// Simplifies `mesh` as `options` say. The input is not changed.
pub fn simplify(mesh: &Mesh, options: &Options, progress: &mut Progress) -> Result<Simplified> {
    let n = mesh.triangles().len();
    check(mesh, options)?;
    let count = count_target(&options.target, n)?;
    match options.method {
        Method::Qem => {
            let max_error = relative_max_error(mesh, &options.target);
            if count.is_none() && max_error.is_none() {
                return Err(Error::InvalidArgument("no target: give a ratio, a triangle count or a max error".into()));
            }
            if !(options.max_normal_change_deg > 0.0 && options.max_normal_change_deg <= 180.0) {
                return Err(Error::InvalidArgument(format!(
                    "max normal change {}° is not in (0, 180]",
                    options.max_normal_change_deg
                )));
            }
            let mut engine = |m: &Mesh, o: &Options, p: &mut Progress| {
                let count = count_target(&o.target, m.triangles().len())?;
                if o.quality == SimplifyQuality::Fast && max_error.is_none() {
                    if let Some(count) = count {
                        return fast::simplify(m, count, o, p);
                    }
                }
                if max_error == o.target.max_error {
                    qem::simplify(m, count, o, p)
                } else {
                    let target = Target { max_error, ..o.target };
                    qem::simplify(m, count, &Options { target, ..o.clone() }, p)
                }
            };
            prune::run(mesh, count, options, progress, &mut engine)
        }
        Method::Classic => classic::simplify(mesh, count, options.passes, progress),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bad_arguments_are_invalid() {
        let m = collapse::tests::grid(4, 4);
        let mut p = Progress::none();
        for target in [
            Target::ratio(1.5),
            Target::ratio(-0.1),
            Target::ratio(f64::NAN),
            Target { max_error: Some(-1.0), ..Target::NONE },
            Target { max_error_absolute: Some(f64::INFINITY), ..Target::NONE },
            Target::NONE,
        ] {
            let o = Options { target, ..Options::default() };
            assert!(matches!(simplify(&m, &o, &mut p), Err(Error::InvalidArgument(_))), "{target:?}");
        }
        for o in [
            Options { max_normal_change_deg: 0.0, ..Options::default() },
            Options { attribute_weights: AttributeWeights { uv: -1.0, normal: 1.0 }, ..Options::default() },
            Options { locked_vertices: Some(vec![0, 10_000]), ..Options::default() },
        ] {
            assert!(matches!(simplify(&m, &o, &mut p), Err(Error::InvalidArgument(_))), "{o:?}");
        }
    }

    #[test]
    fn an_absolute_max_error_is_the_relative_one_times_the_diagonal() {
        let m = collapse::tests::grid(12, 12);
        let diag = m.bbox().diagonal();
        let rel =
            |t: Target| simplify(&m, &Options { target: t, ..Options::default() }, &mut Progress::none()).unwrap();
        let a = rel(Target { max_error: Some(0.01), ..Target::NONE });
        let b = rel(Target { max_error_absolute: Some(0.01 * diag), ..Target::NONE });
        assert_eq!(a.triangles_out, b.triangles_out);
        let both = rel(Target { max_error: Some(0.5), max_error_absolute: Some(0.01 * diag), ..Target::NONE });
        assert_eq!(both.triangles_out, a.triangles_out, "the smaller bound holds");
    }

    #[test]
    fn cancel_stops_qem() {
        let m = collapse::tests::grid(120, 120);
        let mut f = |_: crate::progress::ProgressStage, _: f64| false;
        let mut p = Progress::new(&mut f);
        let o = Options { target: Target::ratio(0.01), ..Options::default() };
        assert_eq!(simplify(&m, &o, &mut p).unwrap_err(), Error::Cancelled);
    }
}
