//! Sampled two-sided surface distance (symmetric Hausdorff max and mean), relative to the bbox
//! diagonal of the first mesh, the way Metro reports it.
//!
//! One direction, A → B: points on A (`samples` of them, stratified by area: the k-th sample
//! falls in the triangle holding the cumulative area (k + u)/samples, at a uniform point of it;
//! fixed seeds, so the same meshes give the same numbers) plus every vertex A's triangles use;
//! for each, the closest point of B through B's BVH. The one-way max is taken over samples and
//! vertices, the one-way mean over the area samples only (vertices are not area-distributed and
//! would bias it). Two-sided: max = the larger one-way max, mean = the mean of the two one-way
//! means.
//!
//! Edge cases: two empty meshes are 0 apart; an empty and a non-empty one are infinitely far.
//! If A's diagonal is 0 (a single point), the distances are absolute.

use crate::bvh::Bvh;
use crate::mesh::Mesh;
use glam::{DVec3, Vec3};
use serde::Serialize;
use tsify_next::Tsify;

/// Hausdorff distance, as fractions of the first mesh's bbox diagonal.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Tsify)]
#[tsify(missing_as_null, into_wasm_abi)]
#[serde(rename_all = "camelCase")]
pub struct Distance {
    pub max: f64,
    pub mean: f64,
}

/// One direction's distances, absolute (model units).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OneWay {
    pub max: f64,
    pub mean: f64,
    pub points: usize,
}

/// Two-sided distance between the surfaces of `a` and `b`, `samples` area samples on each.
pub fn surface_distance(a: &Mesh, bvh_a: &Bvh, b: &Mesh, bvh_b: &Bvh, samples: usize) -> Distance {
    let diag = a.bbox().diagonal();
    let scale = if diag > 0.0 { diag } else { 1.0 };
    match (a.triangles().is_empty(), b.triangles().is_empty()) {
        (true, true) => return Distance { max: 0.0, mean: 0.0 },
        (true, false) | (false, true) => return Distance { max: f64::INFINITY, mean: f64::INFINITY },
        _ => {}
    }
    let ab = one_way(a, b, bvh_b, samples, 0x5EED_0A0B);
    let ba = one_way(b, a, bvh_a, samples, 0x5EED_0B0A);
    Distance { max: ab.max.max(ba.max) / scale, mean: (ab.mean + ba.mean) * 0.5 / scale }
}

/// Distances from points of `from` to the surface of `to` (absolute).
pub fn one_way(from: &Mesh, to: &Mesh, bvh_to: &Bvh, samples: usize, seed: u64) -> OneWay {
    let dist = |p: Vec3| bvh_to.closest_point(to, p).map_or(f64::INFINITY, |(_, _, d2)| (d2 as f64).sqrt());
    let mut max = 0f64;
    let mut used = vec![false; from.positions().len()];
    for t in from.triangles() {
        for &v in t {
            used[v as usize] = true;
        }
    }
    let mut points = 0;
    for (p, _) in from.positions().iter().zip(&used).filter(|(_, &u)| u) {
        max = max.max(dist(*p));
        points += 1;
    }
    let (mut sum, mut n) = (0f64, 0usize);
    for p in area_samples(from, samples, seed) {
        let d = dist(p);
        max = max.max(d);
        sum += d;
        n += 1;
    }
    points += n;
    OneWay { max, mean: if n > 0 { sum / n as f64 } else { 0.0 }, points }
}

/// `count` points on the surface, stratified by area, deterministic for a seed. A mesh whose
/// triangles all have zero area is sampled by triangle index instead.
pub fn area_samples(mesh: &Mesh, count: usize, seed: u64) -> Vec<Vec3> {
    let tris = mesh.triangles().len();
    if tris == 0 || count == 0 {
        return Vec::new();
    }
    let mut cumulative = Vec::with_capacity(tris);
    let mut total = 0f64;
    for t in 0..tris {
        let [a, b, c] = mesh.corners(t).map(|p| p.as_dvec3());
        total += (b - a).cross(c - a).length() * 0.5;
        cumulative.push(total);
    }
    let mut state = seed;
    let mut next = move || {
        state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    };
    (0..count)
        .map(|k| {
            let u = (k as f64 + next()) / count as f64;
            let t = if total > 0.0 {
                cumulative.partition_point(|&c| c < u * total).min(tris - 1)
            } else {
                ((u * tris as f64) as usize).min(tris - 1)
            };
            let [a, b, c] = mesh.corners(t).map(|p| p.as_dvec3());
            let (r1, r2) = (next().sqrt(), next());
            let p: DVec3 = a * (1.0 - r1) + b * (r1 * (1.0 - r2)) + c * (r1 * r2);
            p.as_vec3()
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::Part;

    /// An n×n grid of the unit square at height z (and offset by `dx` along x).
    fn plane(n: u32, z: f32, dx: f32) -> Mesh {
        let mut p = Vec::new();
        for j in 0..=n {
            for i in 0..=n {
                p.push(Vec3::new(i as f32 / n as f32 + dx, j as f32 / n as f32, z));
            }
        }
        let mut t = Vec::new();
        let id = |i: u32, j: u32| j * (n + 1) + i;
        for j in 0..n {
            for i in 0..n {
                t.push([id(i, j), id(i + 1, j), id(i + 1, j + 1)]);
                t.push([id(i, j), id(i + 1, j + 1), id(i, j + 1)]);
            }
        }
        let k = t.len();
        Mesh::new(p, t, vec![0; k], vec![Part { name: None, color: None }]).unwrap()
    }

    #[test]
    fn a_mesh_is_at_zero_from_itself() {
        let m = plane(10, 0.3, 0.0);
        let bvh = Bvh::build(&m);
        let d = surface_distance(&m, &bvh, &m, &bvh, 5000);
        assert!(d.max < 1e-6 && d.mean < 1e-7, "{d:?}");
    }

    #[test]
    fn an_offset_plane_is_at_the_offset() {
        let a = plane(10, 0.0, 0.0);
        let b = plane(7, 0.05, 0.0);
        let (ba, bb) = (Bvh::build(&a), Bvh::build(&b));
        let d = surface_distance(&a, &ba, &b, &bb, 5000);
        let diag = a.bbox().diagonal(); // √2: a is flat
        assert!((d.max * diag - 0.05).abs() < 1e-6, "{d:?}");
        assert!((d.mean * diag - 0.05).abs() < 1e-6, "{d:?}");
    }

    #[test]
    fn a_shifted_plane_has_a_larger_max_than_mean() {
        // b is a moved by 0.1 along x: points of a within 0.1 of its left edge are 0.1 ≥ d > 0
        // from b, the rest 0 — max 0.1, mean (both ways) 0.1 × area fraction / 2 = 0.005.
        let a = plane(10, 0.0, 0.0);
        let b = plane(10, 0.0, 0.1);
        let (ba, bb) = (Bvh::build(&a), Bvh::build(&b));
        let d = surface_distance(&a, &ba, &b, &bb, 20000);
        let diag = a.bbox().diagonal();
        assert!((d.max * diag - 0.1).abs() < 1e-6, "{d:?}");
        assert!((d.mean * diag - 0.005).abs() < 3e-4, "{}", d.mean * diag);
    }

    #[test]
    fn samples_are_deterministic_and_area_weighted() {
        let m = plane(4, 0.0, 0.0);
        assert_eq!(area_samples(&m, 100, 1), area_samples(&m, 100, 1));
        let s = area_samples(&m, 8000, 2);
        let left = s.iter().filter(|p| p.x < 0.25).count();
        assert!((left as f64 / 8000.0 - 0.25).abs() < 0.01);
    }
}
