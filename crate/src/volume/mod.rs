//! Enclosed volume. This module holds the exact one (divergence theorem over the triangles);
//! the sampled estimate for surfaces that enclose none lives beside it.
//!
//! When is there a volume? The divergence theorem needs a surface whose boundary, as a chain of
//! directed edges, cancels: every undirected edge must be walked equally often in each
//! direction. Two-manifoldness is not needed, so a quad mesh whose fan triangulation puts four
//! triangles on one edge (two each way) has a well-defined volume; a surface with a boundary
//! edge, or with an edge walked twice the same way (a flipped neighbour), has none.

pub mod sampled;

use crate::mesh::Mesh;
use crate::topology::Topology;
use glam::DVec3;

/// Coverage: the volume of a set of bounds (Σ box volumes, a sphere union) over the model's
/// |volume|; `None` when the model has none (a flat sheet), never an infinity. The one place
/// coverage is computed, for the report, the CLI and the tests alike.
pub fn coverage(covered: f64, model_volume: f64) -> Option<f64> {
    let v = model_volume.abs();
    (v > 0.0 && v.is_finite()).then(|| covered / v)
}

/// Signed enclosed volume (negative: the faces point inward), or why there is none.
pub fn enclosed_volume(mesh: &Mesh, topology: &Topology) -> Result<f64, String> {
    enclosed_volume_in(mesh, topology, &mesh.bbox())
}

/// [`enclosed_volume`] for a caller that has the mesh's box already (a scan of every corner).
pub fn enclosed_volume_in(mesh: &Mesh, topology: &Topology, bbox: &crate::bounds::Aabb) -> Result<f64, String> {
    enclosed_volume_with(mesh, topology, || signed_volume(mesh, bbox.center()))
}

/// [`enclosed_volume_in`] for a caller that may have summed `signed_volume` already (the load's
/// stats sum it beside the edge table, before knowing whether it counts).
pub fn enclosed_volume_with(mesh: &Mesh, topology: &Topology, signed: impl FnOnce() -> f64) -> Result<f64, String> {
    let count = |n: usize, noun: &str| if n == 1 { format!("1 {noun}") } else { format!("{n} {noun}s") };
    if topology.edges == 0 {
        return Err(if mesh.triangles().is_empty() {
            "no triangles".into()
        } else {
            "no surface: every triangle is collapsed (a repeated vertex)".into()
        });
    }
    if topology.boundary_edges > 0 {
        return Err(format!("open surface: {}", count(topology.boundary_edges, "boundary edge")));
    }
    if topology.inconsistent_edges > 0 {
        return Err(format!(
            "inconsistent orientation: {} not walked equally often in each direction",
            count(topology.inconsistent_edges, "edge")
        ));
    }
    let v = signed();
    if v.is_finite() {
        Ok(v)
    } else {
        // Corners are finite f32 and the sum is f64, so this needs coordinates the loader
        // refuses; a mesh built in code could still get here.
        Err("volume overflows: coordinates too large".into())
    }
}

/// Divergence theorem: Σ det(a, b, c) / 6 over the triangles. Taking the corners relative to
/// `origin` (the box centre) keeps the terms small, so a model far from the origin loses no
/// digits to cancellation; for a closed surface the result does not depend on `origin`.
/// Everything is f64: corners near ±3.4e38 give differences near 7e38 and determinants near
/// 3e116, far inside f64. Collapsed triangles (a repeated index) add exactly nothing and are
/// skipped, so rounding cannot make them add noise.
pub fn signed_volume(mesh: &Mesh, origin: DVec3) -> f64 {
    // In pieces, one call each (V8 tiers a WASM function up only between calls), added in
    // triangle order: the one loop's sum.
    let sum = mesh
        .triangles()
        .chunks(VOLUME_PIECE)
        .fold(0.0f64, |sum, tris| add_volumes(tris, mesh.positions(), origin, sum));
    sum / 6.0
}

/// Triangles per call of [`add_volumes`].
const VOLUME_PIECE: usize = 1 << 15;

#[inline(never)]
fn add_volumes(tris: &[[u32; 3]], p: &[glam::Vec3], o: DVec3, mut sum: f64) -> f64 {
    for &[i, j, k] in tris {
        if i == j || j == k || k == i {
            continue;
        }
        let [a, b, c] = [i, j, k].map(|v| p[v as usize].as_dvec3() - o);
        sum += a.dot(b.cross(c));
    }
    sum
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::Part;
    use glam::Vec3;

    /// Collapsed triangles (a repeated index, in any position) add exactly nothing: a mesh of
    /// nothing else has a signed volume of exactly 0, whatever the rounding of its corners.
    #[test]
    fn collapsed_triangles_add_exactly_nothing() {
        let cube = crate::testing::cube(1.3, Vec3::new(0.1, 0.37, 0.71));
        let p = cube.positions().to_vec();
        let n = p.len() as u32;
        let mut t = Vec::new();
        for a in 0..n {
            for b in 0..n {
                if a != b {
                    t.extend([[a, b, a], [a, a, b], [b, a, a]]);
                }
            }
        }
        let m = Mesh::new(p, t.clone(), vec![0; t.len()], vec![Part { name: None, color: None }]).unwrap();
        assert_eq!(signed_volume(&m, m.bbox().center()), 0.0);
        assert_eq!(signed_volume(&m, DVec3::new(-3.1, 2.9, 0.3)), 0.0);
    }

    /// Corners are taken relative to the origin given (the box centre), so a model far from the
    /// world origin keeps its digits: a cube 2e6 away (its f32 corners 1/8 apart there) has the
    /// volume of the same cube moved next to the origin (an exact f32 shift). Taken about the
    /// origin's mirror image instead (p + o, twice as far), the products pass 2^53 and the
    /// volume is off by 3e-3.
    #[test]
    fn far_from_the_origin_loses_no_digits() {
        let shift = Vec3::new(0.0, -2.7e6, 1.9e6);
        let far = crate::testing::cube(0.7, Vec3::new(0.3, 0.0, 0.0) + shift);
        let near = far.positions().iter().map(|&p| p - shift).collect();
        let near = Mesh::new(near, far.triangles().to_vec(), vec![0; 12], far.parts().to_vec()).unwrap();
        let (v_far, v_near) = (signed_volume(&far, far.bbox().center()), signed_volume(&near, near.bbox().center()));
        assert!(v_near > 0.39 && v_near < 0.4, "{v_near}");
        assert!((v_far - v_near).abs() <= 1e-12 * v_near, "{v_far} vs {v_near}");
        assert_eq!(enclosed_volume(&far, &Topology::of(&far)), Ok(v_far));
    }
}
