//! Quadric error metrics (Garland–Heckbert) with the guards that keep the surface valid: the
//! driver. The mesh's state (quadrics, classes, lists, guards) is `state.rs`; the two ways of
//! ordering collapses over it are `batched.rs` (passes: plan every edge, sort, collapse the
//! cheapest ones whose endpoints the pass has not touched) and `heap.rs` (one at a time,
//! always the cheapest). The default runs the passes all the way (`batched::HEAP_BELOW`); the
//! heap finishes what a stalled pass leaves.

use super::collapse::{compact, has_repeat};
use super::curve::{CurvePoint, ErrorCurve};
use super::state::{Run, State};
use super::{attributes, batched, bound, heap, relax, stop, Options, Simplified, StopReason};
use crate::error::Result;
use crate::mesh::Mesh;
use crate::progress::{Progress, ProgressStage};

pub(crate) fn simplify(
    mesh: &Mesh,
    count: Option<usize>,
    options: &Options,
    progress: &mut Progress,
) -> Result<Simplified> {
    simplify_with(mesh, count, options, progress, batched::HEAP_BELOW, relax::ROUNDS)
}

/// `simplify`, with batched passes (`batched.rs`) down to `heap_below` × the count target,
/// then the exact heap for the rest. `1.0`: passes all the way (the heap only finishes what a
/// stalled pass leaves); `f64::INFINITY`: the heap alone. No passes run when the target is
/// already that close; a max-error-only target runs the passes until they stall. Then
/// `fit_rounds` rounds of the fit to the input surface (`relax.rs`; not with a max-error target).
pub(super) fn simplify_with(
    mesh: &Mesh,
    count: Option<usize>,
    options: &Options,
    progress: &mut Progress,
    heap_below: f64,
    fit_rounds: u32,
) -> Result<Simplified> {
    let n_in = mesh.triangles().len();
    let bbox = mesh.bbox();
    let diag = bbox.diagonal();
    let target = count.unwrap_or(0);
    let live = mesh.triangles().iter().filter(|t| !has_repeat(t)).count();
    let finish = |out: Mesh, reason: StopReason, collapses: usize, max_err: f64, curve: Vec<CurvePoint>| {
        Simplified::qem(out, n_in, reason, collapses, max_err, curve)
    };
    if count.is_some_and(|c| c >= live) && options.target.max_error.is_none() {
        let alive: Vec<bool> = mesh.triangles().iter().map(|t| !has_repeat(t)).collect();
        let out = compact(mesh, mesh.positions(), mesh.triangles(), &alive);
        return Ok(finish(out, stop::AT_OR_ABOVE_INPUT, 0, 0.0, Vec::new()));
    }
    progress.report(ProgressStage::Quadrics, 0.0)?;
    let locked = options.locked_vertices.as_deref().unwrap_or(&[]);
    // Seams, creases and material borders held like part borders unless `permissive`.
    let regions = attributes::regions(mesh, options.permissive);
    let mut st =
        State::new(mesh, &bbox, options.lock_border, locked, regions.as_deref(), options.max_normal_change_deg);
    st.weigh_attributes(mesh, &options.attribute_weights);
    // Errors inside are in the state's units: relative ones scale by its diagonal.
    let diag_in = st.frame.length_in(diag);
    let max_error = options.target.max_error.map(|e| e * diag_in);
    // A max-error target is held by measurement (`bound.rs`): log the run, keep its start.
    let fresh = max_error.map(|_| {
        st.log = Some(Vec::new());
        st.clone()
    });
    let mut run =
        Run { collapses: 0, max_err: 0.0, skipped_for_error: false, live_in: live, curve: ErrorCurve::new(live) };
    if heap_below.is_finite() && count.is_none_or(|_| (target as f64 * heap_below) < live as f64) {
        // Batched passes down to `heap_below` × the count target (or until they stall), then
        // the exact heap for the rest.
        let switch = count.map_or(0, |_| (target as f64 * heap_below) as usize);
        batched::passes(&mut st, switch, target, max_error, progress, &mut run)?;
    }
    let reason = heap::run(&mut st, count.map(|_| target), max_error, progress, &mut run)?;
    if let (Some(fresh), Some(limit)) = (fresh, options.target.max_error) {
        // The whole run's curve, cut where the held prefix ends.
        let mut curve = std::mem::take(&mut run.curve).finish(st.live, run.max_err, diag_in);
        let held = bound::hold(mesh, fresh, st, limit, diag_in, progress)?;
        let reason = if held.collapses < run.collapses { stop::MAX_ERROR_REACHED } else { reason };
        let max_err = if diag_in > 0.0 { held.max_err / diag_in } else { 0.0 };
        let kept = held.mesh.triangles().len();
        curve.retain(|p| p.triangles > kept);
        curve.push(CurvePoint { triangles: kept, error: max_err });
        let mut r = finish(held.mesh, reason, held.collapses, max_err, curve);
        r.measured_error = Some(held.distance);
        return Ok(r);
    }
    // The fit to the input (`relax.rs`) only here: a max-error bound is held on the collapses.
    relax::fit(&mut st, mesh, fit_rounds, run.max_err);
    progress.report(ProgressStage::Compacting, 1.0)?;
    let curve = std::mem::take(&mut run.curve).finish(st.live, run.max_err, diag_in);
    let max_err = if diag_in > 0.0 { run.max_err / diag_in } else { 0.0 };
    Ok(finish(st.to_mesh(mesh), reason, run.collapses, max_err, curve))
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec3;

    /// A closed torus of `nu`×`nv` quads with deterministic radial noise.
    fn bumpy_torus(nu: u32, nv: u32) -> Mesh {
        let mut p = Vec::new();
        let mut seed = 12345u64;
        for i in 0..nu {
            for j in 0..nv {
                seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
                let noise = ((seed >> 40) as f32 / (1u64 << 24) as f32 - 0.5) * 0.05;
                let (u, v) =
                    (i as f32 / nu as f32 * std::f32::consts::TAU, j as f32 / nv as f32 * std::f32::consts::TAU);
                let r = 1.0 + noise + 0.2 * (3.0 * u).sin();
                p.push(Vec3::new((3.0 + r * v.cos()) * u.cos(), (3.0 + r * v.cos()) * u.sin(), r * v.sin()));
            }
        }
        let id = |i: u32, j: u32| (i % nu) * nv + (j % nv);
        let mut t = Vec::new();
        for i in 0..nu {
            for j in 0..nv {
                t.push([id(i, j), id(i + 1, j), id(i + 1, j + 1)]);
                t.push([id(i, j), id(i + 1, j + 1), id(i, j + 1)]);
            }
        }
        let n = t.len();
        Mesh::new(p, t, vec![0; n], vec![crate::mesh::Part { name: None, color: None }]).unwrap()
    }

    fn run_with(m: &Mesh, ratio: f64, heap_below: f64) -> Simplified {
        let o =
            Options { target: super::super::Target { ratio: Some(ratio), ..Default::default() }, ..Options::default() };
        let count = Some((ratio * m.triangles().len() as f64).round() as usize);
        simplify_with(m, count, &o, &mut Progress::none(), heap_below, relax::ROUNDS).unwrap()
    }

    fn euler(m: &Mesh) -> i64 {
        let mut edges: Vec<(u32, u32)> = m
            .triangles()
            .iter()
            .flat_map(|t| [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])])
            .map(|(a, b)| (a.min(b), a.max(b)))
            .collect();
        edges.sort_unstable();
        let closed = edges.chunks(2).all(|c| c.len() == 2 && c[0] == c[1]);
        assert!(closed, "every edge has exactly two triangles");
        edges.dedup();
        m.positions().len() as i64 - edges.len() as i64 + m.triangles().len() as i64
    }

    #[test]
    fn batched_passes_alone_reach_the_target_and_keep_the_torus() {
        let m = bumpy_torus(120, 60);
        for ratio in [0.2, 0.05, 0.01] {
            let want = (ratio * m.triangles().len() as f64).round() as usize;
            let r = run_with(&m, ratio, 1.0);
            assert_eq!(r.stop, stop::TARGET_REACHED);
            assert!(
                r.triangles_out <= want && r.triangles_out + (want / 100).max(2) >= want,
                "{} for {want}",
                r.triangles_out
            );
            assert!(r.mesh.triangles().iter().all(|t| !has_repeat(t)));
            assert_eq!(euler(&r.mesh), 0, "genus 1 kept at {ratio}");
            // Deterministic.
            let again = run_with(&m, ratio, 1.0);
            assert_eq!(r.mesh.triangles(), again.mesh.triangles());
            assert_eq!(r.mesh.positions(), again.mesh.positions());
        }
    }

    #[test]
    fn the_fit_to_the_input_lowers_the_mean_distance_and_keeps_the_torus() {
        use crate::bvh::Bvh;
        use crate::distance::surface_distance;
        let m = bumpy_torus(120, 60);
        let bvh = Bvh::build(&m);
        let o = Options { target: super::super::Target::ratio(0.05), ..Options::default() };
        let count = Some((0.05 * m.triangles().len() as f64).round() as usize);
        let run = |rounds| simplify_with(&m, count, &o, &mut Progress::none(), 1.0, rounds).unwrap();
        let (plain, fitted) = (run(0), run(relax::ROUNDS));
        assert_eq!(plain.mesh.triangles(), fitted.mesh.triangles(), "the fit moves, never reconnects");
        assert_ne!(plain.mesh.positions(), fitted.mesh.positions());
        assert_eq!(euler(&fitted.mesh), 0);
        let d = |r: &Simplified| surface_distance(&m, &bvh, &r.mesh, &Bvh::build(&r.mesh), 50_000);
        let (a, b) = (d(&plain), d(&fitted));
        assert!(b.mean < 0.97 * a.mean, "mean {} → {}", a.mean, b.mean);
        assert!(b.max <= 1.05 * a.max, "max {} → {}", a.max, b.max);
        // No triangle turned over.
        for (s, t) in plain.mesh.triangles().iter().zip(fitted.mesh.triangles()) {
            assert_eq!(s, t);
            let n = |p: &Mesh| {
                let [a, b, c] = t.map(|v| p.positions()[v as usize].as_dvec3());
                (b - a).cross(c - a)
            };
            assert!(n(&plain.mesh).dot(n(&fitted.mesh)) > 0.0);
        }
    }

    #[test]
    fn hybrid_error_stays_close_to_the_exact_heap() {
        let m = bumpy_torus(120, 60);
        for ratio in [0.1, 0.02] {
            let heap = run_with(&m, ratio, f64::INFINITY);
            let hybrid = run_with(&m, ratio, 2.0);
            let batched = run_with(&m, ratio, 1.0);
            assert_eq!(hybrid.triangles_out, heap.triangles_out);
            assert_eq!(euler(&hybrid.mesh), 0);
            for (name, r) in [("hybrid", &hybrid), ("batched", &batched)] {
                assert!(
                    r.max_error_estimate <= 1.5 * heap.max_error_estimate,
                    "{name} at {ratio}: {} vs the heap's {}",
                    r.max_error_estimate,
                    heap.max_error_estimate
                );
            }
        }
    }
}
