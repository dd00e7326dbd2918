//! Edge-collapse simplification: one engine, two cost strategies.
//!
//! - [`Method::Qem`] (the default): Garland–Heckbert quadrics in f64, area weighted, optimal
//!   placement with a small regulariser, a binary heap with lazy invalidation, and the guards
//!   that keep the surface valid (link condition, no flip, a normal-deviation limit, no zero-area
//!   or duplicate triangle, boundaries held by penalty planes, parts never merged). See `qem.rs`.
//! - [`Method::Classic`]: the 2012 project's flatness-ordered midpoint pass, reproduced
//!   faithfully, without guards; it only counts what it breaks. See `classic.rs`.
//!
//! Both return a new, compacted [`Mesh`] (unreferenced vertices dropped, the part of every
//! triangle kept, the same `parts()`), so the caller keeps the original.
//!
//! Targets (`Target`): `ratio` of the input triangles, an absolute `triangles` count, and
//! `max_error` (QEM's own error estimate relative to the bbox diagonal); when several are given,
//! the first reached stops. Arguments that make no sense (a ratio outside [0, 1] or not finite,
//! a negative or non-finite `max_error`, no target at all) are `Error::InvalidArgument`. Targets
//! that cannot be reached are not errors: a target of 0 triangles runs until the guards stop,
//! a target at or above the input returns the input (compacted) unchanged; `stop` says which.

mod batched;
mod classic;
mod collapse;
mod heap;
mod qem;
mod quadric;
mod state;

pub use classic::{classic_pass, flatness};

use crate::error::{Error, Result};
use crate::mesh::Mesh;
use crate::progress::Progress;
use serde::{Deserialize, Serialize};
use tsify_next::Tsify;

/// Why a simplification stopped (the `stop` field).
pub mod stop {
    pub const TARGET_REACHED: &str = "target reached";
    pub const MAX_ERROR_REACHED: &str = "max error reached";
    pub const GUARDS: &str = "the guards allow no further collapse";
    pub const AT_OR_ABOVE_INPUT: &str = "the target is at or above the input: nothing to do";
    pub const PASSES_DONE: &str = "passes done";
    pub const PASS_REMOVED_NOTHING: &str = "a pass removed nothing";
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, Tsify)]
#[tsify(missing_as_null)]
#[serde(rename_all = "lowercase")]
pub enum Method {
    /// Quadric error metrics with guards (the default).
    #[default]
    Qem,
    /// The 2012 flatness + midpoint pass, no guards.
    Classic,
}

impl std::str::FromStr for Method {
    type Err = Error;
    fn from_str(s: &str) -> Result<Method> {
        match s {
            "qem" => Ok(Method::Qem),
            "classic" => Ok(Method::Classic),
            _ => Err(Error::InvalidArgument(format!("unknown simplification method '{s}' (qem or classic)"))),
        }
    }
}

/// When to stop. Every field is optional; the first one reached stops.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Tsify)]
#[tsify(missing_as_null)]
#[serde(rename_all = "camelCase")]
pub struct Target {
    /// Fraction of the input triangles to keep, in [0, 1].
    #[serde(default)]
    #[tsify(optional)]
    pub ratio: Option<f64>,
    /// Triangle count to reach.
    #[serde(default)]
    #[tsify(optional)]
    pub triangles: Option<usize>,
    /// Largest allowed QEM error estimate, relative to the bbox diagonal (qem only).
    #[serde(default)]
    #[tsify(optional)]
    pub max_error: Option<f64>,
}

impl Default for Target {
    fn default() -> Self {
        Target { ratio: Some(0.5), triangles: None, max_error: None }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Tsify)]
#[serde(rename_all = "camelCase", default)]
#[tsify(missing_as_null, from_wasm_abi)]
pub struct Options {
    pub method: Method,
    pub target: Target,
    /// Freeze boundary and part-border vertices: they neither move nor go (qem).
    pub lock_border: bool,
    /// Classic only: run exactly this many passes (fewer if a pass removes nothing), ignoring
    /// `target`. Without it, classic runs passes until the ratio/count target is reached.
    #[tsify(optional)]
    pub passes: Option<u32>,
    /// QEM: the largest angle, in degrees, a triangle's normal may turn in one collapse.
    pub max_normal_change_deg: f64,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            method: Method::Qem,
            target: Target::default(),
            lock_border: false,
            passes: None,
            max_normal_change_deg: 75.0,
        }
    }
}

/// One classic pass, as the stage table shows it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Tsify)]
#[tsify(missing_as_null)]
#[serde(rename_all = "camelCase")]
pub struct Stage {
    /// 1-based pass number.
    pub pass: u32,
    /// Triangles after the pass.
    pub triangles: usize,
    /// Surviving triangles whose normal points against their normal before the pass.
    pub folds: usize,
    /// Edges with more than two triangles after the pass, beyond those before it.
    pub non_manifold_created: usize,
}

/// A simplified level. `mesh` is skipped in the serialised form: the binding hands the
/// geometry over as typed arrays and this object as the summary.
#[derive(Debug, Clone, Serialize, Tsify)]
#[serde(rename_all = "camelCase")]
#[tsify(missing_as_null, into_wasm_abi)]
pub struct Simplified {
    #[serde(skip)]
    pub mesh: Mesh,
    pub method: Method,
    pub triangles_in: usize,
    pub triangles_out: usize,
    pub vertices_out: usize,
    /// Edge collapses performed.
    pub collapses: usize,
    /// Why it stopped: one of the [`stop`] strings.
    pub stop: String,
    /// QEM's own estimate: sqrt(largest area-normalised quadric error of a collapse) / bbox
    /// diagonal. 0 for classic (measure with a surface distance instead).
    pub max_error_estimate: f64,
    /// One per classic pass (empty for qem).
    pub stages: Vec<Stage>,
}

/// The triangle count `target` asks for on a mesh of `n` triangles (`None`: no count target).
fn count_target(target: &Target, n: usize) -> Result<Option<usize>> {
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

fn check_max_error(target: &Target) -> Result<()> {
    match target.max_error {
        Some(e) if !e.is_finite() || e < 0.0 => {
            Err(Error::InvalidArgument(format!("max error {e} is not a finite number ≥ 0")))
        }
        _ => Ok(()),
    }
}

/// Simplifies `mesh` as `options` say. The input is not changed.
pub fn simplify(mesh: &Mesh, options: &Options, progress: &mut Progress) -> Result<Simplified> {
    let n = mesh.triangles().len();
    check_max_error(&options.target)?;
    let count = count_target(&options.target, n)?;
    match options.method {
        Method::Qem => {
            if count.is_none() && options.target.max_error.is_none() {
                return Err(Error::InvalidArgument("no target: give a ratio, a triangle count or a max error".into()));
            }
            if !(options.max_normal_change_deg > 0.0 && options.max_normal_change_deg <= 180.0) {
                return Err(Error::InvalidArgument(format!(
                    "max normal change {}° is not in (0, 180]",
                    options.max_normal_change_deg
                )));
            }
            qem::simplify(mesh, count, options, progress)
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
            Target { ratio: Some(1.5), triangles: None, max_error: None },
            Target { ratio: Some(-0.1), triangles: None, max_error: None },
            Target { ratio: Some(f64::NAN), triangles: None, max_error: None },
            Target { ratio: None, triangles: None, max_error: Some(-1.0) },
            Target { ratio: None, triangles: None, max_error: None },
        ] {
            let o = Options { target, ..Options::default() };
            assert!(matches!(simplify(&m, &o, &mut p), Err(Error::InvalidArgument(_))), "{target:?}");
        }
        let o = Options { max_normal_change_deg: 0.0, ..Options::default() };
        assert!(matches!(simplify(&m, &o, &mut p), Err(Error::InvalidArgument(_))));
    }

    #[test]
    fn method_parses_and_serialises_lowercase() {
        assert_eq!("qem".parse::<Method>().unwrap(), Method::Qem);
        assert_eq!("classic".parse::<Method>().unwrap(), Method::Classic);
        assert!("fast".parse::<Method>().is_err());
    }

    #[test]
    fn cancel_stops_qem() {
        let m = collapse::tests::grid(120, 120);
        let mut f = |_: &str, _: f64| false;
        let mut p = Progress::new(&mut f);
        let o = Options { target: Target { ratio: Some(0.01), ..Target::default() }, ..Options::default() };
        assert_eq!(simplify(&m, &o, &mut p).unwrap_err(), Error::Cancelled);
    }
}
