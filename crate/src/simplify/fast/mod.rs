//! The fast engine (`quality: "fast"`): edge collapse structured the way meshoptimizer's
//! simplifier is, our own code.
//!
//! Once: positions rescaled into [-1, 1]³, f32 area-weighted quadrics with border penalty
//! planes, vertex kinds (`kinds.rs`). Then passes, each over flat arrays with nothing
//! allocated once the first has sized them: the vertex → triangle CSR rebuilt from the index
//! buffer (`adjacency.rs`), every collapsible edge picked into one array, ranked by its merged
//! quadric and counting-sorted by error (`candidates.rs`), then collapsed greedily, one per
//! vertex per pass, behind exact guards (`collapse.rs`, the flip check `flips.rs`; a later
//! candidate's memory read early, `ahead.rs`); a remap folds the pass into the index buffer
//! (`work.rs`). Compaction, attributes and materials at the end as in the best engine
//! (`collapse::compact`, `attributes.rs`).
//!
//! What differs from meshoptimizer: the rank adds the kept end's own error to the removed end's
//! there (each over its own weight: over the merged weight, a big neighbour hid a small
//! vertex's error, and armadillo's and the bunny's max rose by 11% and 39%), a collapse of two manifold ends places the kept one at the merged
//! quadric's minimiser when that is cheaper (meshoptimizer keeps the end), the link condition and the
//! duplicate guard (a closed mesh stays closed and manifold), and the normal limit is the
//! caller's. A max-error target is not held here: `simplify` runs the best engine for it.

mod adjacency;
mod ahead;
mod candidates;
mod collapse;
mod flips;
mod kinds;
mod quadric;
mod work;

use super::attribute_cost::AttributeCost;
use super::attributes;
use super::collapse::{compact, has_repeat};
use super::curve::ErrorCurve;
use super::{stop, Options, Simplified, StopReason};
use crate::error::Result;
use crate::mesh::Mesh;
use crate::progress::{Progress, ProgressStage};
use candidates::Candidate;
use work::Work;

/// Simplifies `mesh` to `count` triangles (the count target; `simplify` sends max-error
/// targets to the best engine).
pub(crate) fn simplify(mesh: &Mesh, count: usize, options: &Options, progress: &mut Progress) -> Result<Simplified> {
    let n_in = mesh.triangles().len();
    let finish = |out: Mesh, stop: StopReason, collapses: usize, max_err: f64, curve| {
        Simplified::qem(out, n_in, stop, collapses, max_err, curve)
    };
    let as_is = || {
        let alive: Vec<bool> = mesh.triangles().iter().map(|t| !has_repeat(t)).collect();
        let out = compact(mesh, mesh.positions(), mesh.triangles(), &alive);
        Ok(finish(out, stop::AT_OR_ABOVE_INPUT, 0, 0.0, Vec::new()))
    };
    if count >= n_in {
        return as_is();
    }
    progress.report(ProgressStage::Quadrics, 0.0)?;
    let regions = attributes::regions(mesh, options.permissive);
    let region = regions.as_deref().unwrap_or(mesh.triangle_parts());
    let locked = options.locked_vertices.as_deref().unwrap_or(&[]);
    let mut w = Work::new(mesh, region, options.lock_border, locked, options.max_normal_change_deg);
    // The live input triangles, as the work's index buffer holds them (a count of its own was
    // a pass over the input).
    let live_in = w.live();
    if count >= live_in {
        return as_is();
    }
    let pos = &w.pos;
    w.attr = AttributeCost::build(mesh, &options.attribute_weights, pos.len(), &w.tris, &w.tri_id, &w.region, |v| {
        pos[v as usize].as_dvec3()
    });
    w.own = (0..w.pos.len()).map(|v| candidates::own(v, &w.pos, &w.quad, w.attr.as_ref())).collect();
    let diag_in = w.diag_in;
    let nv = mesh.positions().len();
    let mut curve = ErrorCurve::new(live_in);
    // The first pass's candidates, about one per edge (1.5 a triangle on a closed mesh), so
    // the array is not grown by copies (17 of them on armadillo-100k: 1.3M instructions).
    let mut cands: Vec<Candidate> = Vec::with_capacity(live_in + live_in / 2 + live_in / 8);
    let mut sorted: Vec<Candidate> = Vec::new();
    let mut hist = Box::new([0u32; candidates::BINS]);
    let (mut max_err, mut collapses) = (0f32, 0usize);
    let span = (live_in - count) as f64;
    let mut first = true;
    let reason = loop {
        let live = w.live();
        if live <= count {
            break stop::TARGET_REACHED;
        }
        progress.report(ProgressStage::Collapsing, (live_in - live) as f64 / span)?;
        if !first {
            w.adj.rebuild(nv, &w.tris, w.regions);
        }
        first = false;
        candidates::pick_ranked(
            &mut cands,
            &mut hist,
            &w.tris,
            &w.region,
            &w.kind,
            &w.adj,
            &w.pos,
            &w.quad,
            w.attr.as_ref(),
            &w.own,
        );
        if cands.is_empty() {
            break stop::GUARDS;
        }
        candidates::sort(&mut sorted, &cands, &mut hist);
        let done = w.perform(&sorted, live - count, &mut max_err, &mut curve);
        if done.collapses == 0 {
            break stop::GUARDS;
        }
        collapses += done.collapses;
        w.compact();
        debug_assert_eq!(w.live(), live - done.removed);
    };
    progress.report(ProgressStage::Compacting, 1.0)?;
    let err = f64::from(if w.attr.is_some() { w.geo_max } else { max_err }.sqrt());
    let curve = curve.finish(w.live(), err, diag_in);
    let estimate = if diag_in > 0.0 { err / diag_in } else { 0.0 };
    Ok(finish(w.to_mesh(mesh), reason, collapses, estimate, curve))
}
