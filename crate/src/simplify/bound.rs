//! Holding a max-error target the way the report measures it.
//!
//! QEM's estimate (the root of a quadric's error over its weight) is a weighted RMS distance to
//! the planes merged into a vertex, not a distance between surfaces, and it runs low: on a 100k
//! scan 0.1% / 0.3% of the diagonal asked gave 0.29% / 0.96% measured, on a 20k CAD part up to
//! 5.8×. So a max-error target first runs as far as the estimate allows, logging every
//! collapse; then prefixes of that log are replayed and measured with the report's own
//! two-sided sampled distance (`distance.rs`, with the samples the report takes, so the same
//! numbers), and the longest prefix measured within the bound is kept. A prefix of a valid
//! collapse sequence is a valid mesh, and the empty prefix (the input) is at distance 0, so the
//! bound always holds for that measure. What sampling cannot promise is a peak narrower than
//! the samples' spacing: a denser or otherwise placed sampler (hausdorff.py) agrees within
//! that noise.
//!
//! The search: the measured error follows the running maximum of the logged estimates roughly
//! in proportion, so each measurement's ratio to it predicts where the bound falls; bisection
//! takes over when a prediction lands on the side it already stands on; at most `PROBES`
//! measurements in all.

use super::state::{Logged, State};
use crate::bvh::Bvh;
use crate::distance::{surface_distance, Distance};
use crate::error::Result;
use crate::mesh::Mesh;
use crate::progress::{Progress, ProgressStage};
use crate::workspace::simplify::distance_samples;

/// Measurements at most (each one a replay, a BVH of the result and two sampled directions).
const PROBES: usize = 8;
/// A prediction aims this far under the bound (the ratio it rests on is rough).
const AIM: f64 = 0.92;

/// The longest measured prefix within the bound.
pub(super) struct Held {
    pub(super) mesh: Mesh,
    /// Collapses kept (a prefix of the log).
    pub(super) collapses: usize,
    pub(super) distance: Distance,
    /// The largest logged estimate among them (the state's units).
    pub(super) max_err: f64,
}

/// `done` is the state after the logged run from `fresh`; `limit` is relative to the bbox
/// diagonal of `mesh`, `diag_in` that diagonal in the state's units.
pub(super) fn hold(
    mesh: &Mesh,
    fresh: State,
    done: State,
    limit: f64,
    diag_in: f64,
    progress: &mut Progress,
) -> Result<Held> {
    let log: Vec<Logged> = done.log.clone().unwrap_or_default();
    // Running maximum of the estimates, relative to the diagonal: what the measurement tracks.
    let mut top = 0f64;
    let estimate: Vec<f64> = log
        .iter()
        .map(|c| {
            top = top.max(f64::from(c.err));
            if diag_in > 0.0 {
                top / diag_in
            } else {
                0.0
            }
        })
        .collect();
    let bvh = Bvh::build(mesh);
    let measure = |st: &State| {
        let out = st.to_mesh(mesh);
        let d = surface_distance(mesh, &bvh, &out, &Bvh::build(&out), distance_samples(mesh, &out));
        (out, d)
    };
    let held = |mesh: Mesh, n: usize, distance: Distance| Held {
        mesh,
        collapses: n,
        distance,
        max_err: if n > 0 { estimate[n - 1] * diag_in } else { 0.0 },
    };

    progress.report(ProgressStage::MeasuringError, 0.0)?;
    let (out, d) = measure(&done);
    if d.max <= limit {
        return Ok(held(out, log.len(), d));
    }
    // The best prefix so far (`lo`, measured within), the shortest known over (`hi`).
    let (mut lo, mut hi) = (0usize, log.len());
    let mut lo_state = fresh;
    let mut best: Option<(Mesh, Distance)> = None;
    let mut ratio = ratio_at(&d, &estimate, hi);
    let mut last_side: Option<bool> = None;
    for probe in 1..PROBES {
        if hi - lo <= 1 {
            break;
        }
        progress.report(ProgressStage::MeasuringError, probe as f64 / PROBES as f64)?;
        let mid = lo + (hi - lo) / 2;
        let predicted = ratio.map(|r| estimate.partition_point(|&e| e * r <= limit * AIM));
        // A prediction that would repeat the last side's move is not trusted twice in a row.
        let n = match (predicted, last_side) {
            (Some(p), None) | (Some(p), Some(false)) => p.clamp(lo + 1, hi - 1),
            _ => mid,
        };
        let mut st = lo_state.clone();
        for c in &log[lo..n] {
            st.replay(c);
        }
        let (out, d) = measure(&st);
        if let Some(r) = ratio_at(&d, &estimate, n) {
            ratio = Some(r);
        }
        if d.max <= limit {
            lo = n;
            lo_state = st;
            best = Some((out, d));
            last_side = Some(true);
        } else {
            hi = n;
            last_side = Some(false);
        }
    }
    progress.report(ProgressStage::MeasuringError, 1.0)?;
    Ok(match best {
        Some((out, d)) => held(out, lo, d),
        None => held(lo_state.to_mesh(mesh), 0, Distance { max: 0.0, mean: 0.0 }),
    })
}

/// Measured max over the estimate after `n` collapses, when both are positive.
fn ratio_at(d: &Distance, estimate: &[f64], n: usize) -> Option<f64> {
    let e = *estimate.get(n.checked_sub(1)?)?;
    (e > 0.0 && d.max > 0.0).then(|| d.max / e)
}
