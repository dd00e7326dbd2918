//! A final fit of the simplified vertices to the input surface: the fit step of Hoppe et al.
//! 1993 ("Mesh optimization") with the connectivity fixed, one damped Jacobi round.
//!
//! Each input vertex is a sample, weighted by its area (the sum of its triangles' areas: on a
//! CAD tessellation vertex density says nothing about surface, and the measure samples by
//! area). Its closest point on the simplified surface, searched among the triangles around the
//! vertex it collapsed into, gives barycentric weights; each free vertex moves half way to the
//! least-squares position that brings its samples' closest points onto them. QEM places a
//! vertex on the planes it merged, which on a curved surface sit off the surface between
//! them; this pulls the faces back onto the samples they stand for (the mean distance).
//!
//! Guards, each measured: a vertex moves only where its ring is smooth (every triangle within
//! `SMOOTH_DEG` of the ring's normal: on creases the samples across the crease pull it off the
//! crease, fandisk's max went 0.038 → 0.8% without the guard, 0.035 → 0.087% at 65° and 75°); only
//! where its quadric error stays within the run's largest collapse error or does not grow (the
//! few samples a vertex has may be the wrong ones); and under the collapse's own normal and
//! area guards (`State::try_move`).
//! More rounds or a full step: lower mean on the scans but fandisk's mean rose (at 30°, three
//! rounds left armadillo's mean alike and raised bunny's, fandisk's and spot's). Not kept either,
//! measured at 10%: the other direction (points of the output's faces onto the input through its
//! BVH) lowered means by 0.1–2.3% at 30° for a BVH build of the input, and broke fandisk's max
//! at 60°; the search widened to the ring's neighbours' triangles changed no mean by 0.1%
//! (three rounds, 30°).

use super::state::State;
use crate::geom::closest::closest_on_triangle;
use crate::mesh::Mesh;
use glam::DVec3;

/// Fit rounds the simplifier runs (without a max-error target, whose bound is measured on the
/// collapses alone).
pub(super) const ROUNDS: u32 = 1;
/// The share of each step taken.
const DAMPING: f64 = 0.5;
/// A vertex moves only if every triangle around it is within this of the ring's normal. From
/// 30° (a guess at why it helps: rings of a coarse level span more) to 60° took
/// hausdorff.py's means at 10% / 1% from 0.0802 / 0.472 to 0.0774 / 0.442 on armadillo and left
/// fandisk's max alike (0.0352); 65° lets fandisk's crease vertices go (max 0.087).
const SMOOTH_DEG: f64 = 60.0;

/// Barycentric coordinates of `q` (a point of triangle abc) in it, clamped to the triangle.
fn barycentric(q: DVec3, a: DVec3, b: DVec3, c: DVec3) -> [f64; 3] {
    let (e0, e1, e2) = (b - a, c - a, q - a);
    let (d00, d01, d11) = (e0.dot(e0), e0.dot(e1), e1.dot(e1));
    let (d20, d21) = (e2.dot(e0), e2.dot(e1));
    let den = d00 * d11 - d01 * d01;
    if den.abs() <= 1e-300 {
        return [1.0, 0.0, 0.0];
    }
    let v = ((d11 * d20 - d01 * d21) / den).clamp(0.0, 1.0);
    let w = ((d00 * d21 - d01 * d20) / den).clamp(0.0, 1.0 - v);
    [1.0 - v - w, v, w]
}

/// `rounds` rounds of the fit on `st` (simplified from `mesh`); `max_err` is the run's largest
/// collapse error (the state's units). Returns the vertices moved.
pub(super) fn fit(st: &mut State, mesh: &Mesh, rounds: u32, max_err: f64) -> usize {
    if rounds == 0 {
        return 0;
    }
    // Dead triangles out of the lists: every list is read once per round.
    st.compact_refs();
    let nv = st.vertices();
    // The input vertices each live vertex stands for, grouped by it (a counting sort), so the
    // triangles around it are gathered once for all of them.
    let mut first = vec![0u32; nv as usize + 1];
    let roots: Vec<u32> = (0..nv).map(|v| st.root(v)).collect();
    for &r in &roots {
        first[r as usize + 1] += 1;
    }
    for v in 0..nv as usize {
        first[v + 1] += first[v];
    }
    let mut own = vec![0u32; nv as usize];
    let mut fill = first.clone();
    for (v, &r) in roots.iter().enumerate() {
        own[fill[r as usize] as usize] = v as u32;
        fill[r as usize] += 1;
    }
    let input: Vec<DVec3> = (0..nv).map(|v| st.input_position(mesh, v)).collect();
    // Twice each input vertex's triangles' area (a common factor does not matter).
    let mut area = vec![0f64; mesh.positions().len()];
    for t in mesh.triangles() {
        let [a, b, c] = t.map(|v| mesh.positions()[v as usize].as_dvec3());
        let l = (b - a).cross(c - a).length();
        for &v in t {
            area[v as usize] += l;
        }
    }
    let area: Vec<f64> = (0..nv).map(|v| area[st.input_id(v) as usize]).collect();
    let smooth = SMOOTH_DEG.to_radians().cos();
    let limit = max_err * max_err;
    let mut weight = vec![0f64; nv as usize];
    let mut rhs = vec![DVec3::ZERO; nv as usize];
    let mut tris: Vec<[u32; 3]> = Vec::with_capacity(32);
    let mut moved = 0;
    for _ in 0..rounds {
        // The normal equations of Σ area·|Σ b_k x_k − p|², one vertex at a time (the others
        // where they are).
        weight.fill(0.0);
        rhs.fill(DVec3::ZERO);
        for r in 0..nv {
            let samples = &own[first[r as usize] as usize..first[r as usize + 1] as usize];
            if samples.is_empty() || !st.is_live(r) {
                continue;
            }
            st.triangles_of(r, &mut tris);
            for &v in samples {
                let p = input[v as usize];
                let mut best: Option<(f64, [u32; 3], DVec3)> = None;
                for &tri in &tris {
                    let [a, b, c] = tri.map(|u| st.position(u));
                    let q = closest_on_triangle(p, a, b, c);
                    let d = (q - p).length_squared();
                    if best.is_none_or(|(bd, _, _)| d < bd) {
                        best = Some((d, tri, q));
                    }
                }
                let Some((_, tri, q)) = best else { continue };
                let x = tri.map(|u| st.position(u));
                let bw = barycentric(q, x[0], x[1], x[2]);
                let fitted = x[0] * bw[0] + x[1] * bw[1] + x[2] * bw[2];
                let s = area[v as usize];
                for k in 0..3 {
                    let (j, b) = (tri[k] as usize, bw[k]);
                    rhs[j] += s * b * (p - (fitted - b * x[k]));
                    weight[j] += s * b * b;
                }
            }
        }
        for i in 0..nv {
            let w = weight[i as usize];
            if w <= 0.0 || !st.is_live(i) || !st.is_free(i) {
                continue;
            }
            let cur = st.position(i);
            let target = cur + (rhs[i as usize] / w - cur) * DAMPING;
            st.triangles_of(i, &mut tris);
            if !smooth_ring(st, &tris, smooth) {
                continue;
            }
            let q = st.quadric(i);
            let err = |x: DVec3| if q.area > 0.0 { q.eval(x) / q.area } else { 0.0 };
            let (now, new) = (err(cur), err(target));
            if new > now && new > limit {
                continue;
            }
            moved += usize::from(st.try_move(i, target, &tris));
        }
    }
    moved
}

/// Whether every triangle of `tris` is within acos(`cos`) of their area-weighted normal.
fn smooth_ring(st: &State, tris: &[[u32; 3]], cos: f64) -> bool {
    let normal = |t: &[u32; 3]| {
        let [a, b, c] = t.map(|u| st.position(u));
        (b - a).cross(c - a)
    };
    let n = tris.iter().map(normal).sum::<DVec3>().normalize_or_zero();
    tris.iter().all(|t| normal(t).normalize_or_zero().dot(n) >= cos)
}
