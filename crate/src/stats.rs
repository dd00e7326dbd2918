//! Whole-mesh measurements: counts, bounding box, area, enclosed volume.

use crate::mesh::{Aabb, Mesh};
use crate::topology::Topology;
use glam::{DVec3, Vec3};
use robust::{orient2d, Coord};

#[derive(Debug, Clone, PartialEq)]
pub struct MeshStats {
    pub vertices: usize,
    pub triangles: usize,
    pub parts: usize,
    pub bbox: Aabb,
    pub area: f64,
    /// Signed enclosed volume (negative: the faces point inward), or why there is none.
    pub volume: Result<f64, String>,
    pub topology: Topology,
    pub degenerate_triangles: usize,
}

impl MeshStats {
    pub fn of(mesh: &Mesh) -> MeshStats {
        let topology = Topology::of(mesh);
        let bbox = mesh.bbox();
        MeshStats {
            vertices: mesh.positions().len(),
            triangles: mesh.triangles().len(),
            parts: mesh.parts().len(),
            bbox,
            area: area(mesh),
            volume: volume_if_closed(mesh, &topology, bbox),
            topology,
            degenerate_triangles: (0..mesh.triangles().len()).filter(|&t| is_degenerate(mesh, t)).count(),
        }
    }

    pub fn closed(&self) -> bool {
        self.topology.is_closed()
    }
}

pub fn area(mesh: &Mesh) -> f64 {
    (0..mesh.triangles().len())
        .map(|t| {
            let [a, b, c] = mesh.corners(t).map(|p| p.as_dvec3());
            (b - a).cross(c - a).length() * 0.5
        })
        .sum()
}

fn volume_if_closed(mesh: &Mesh, topo: &Topology, bbox: Aabb) -> Result<f64, String> {
    if mesh.triangles().is_empty() {
        return Err("no triangles".into());
    }
    let count = |n: usize, noun: &str| if n == 1 { format!("1 {noun}") } else { format!("{n} {noun}s") };
    if topo.boundary_edges > 0 {
        return Err(format!("open surface: {}", count(topo.boundary_edges, "boundary edge")));
    }
    if topo.non_manifold_edges > 0 {
        return Err(format!(
            "non-manifold: {} shared by more than two triangles",
            count(topo.non_manifold_edges, "edge")
        ));
    }
    if topo.inconsistent_edges > 0 {
        return Err(format!(
            "inconsistent orientation: {} where neighbouring triangles disagree",
            count(topo.inconsistent_edges, "edge")
        ));
    }
    Ok(signed_volume(mesh, bbox.center()))
}

/// Divergence theorem: Σ det(a, b, c) / 6 over the triangles. Taking the corners relative to
/// `origin` (the box centre) keeps the terms small, so a model far from the origin loses no
/// digits to cancellation; for a closed surface the result does not depend on `origin`.
pub fn signed_volume(mesh: &Mesh, origin: DVec3) -> f64 {
    let o = origin;
    let mut sum = 0.0f64;
    for t in 0..mesh.triangles().len() {
        let [a, b, c]: [DVec3; 3] = mesh.corners(t).map(|p| p.as_dvec3() - o);
        sum += a.dot(b.cross(c));
    }
    sum / 6.0
}

/// Exactly zero area: a repeated index, or three collinear corners. Collinear in 3D means
/// collinear in all three axis projections, and `orient2d` decides each one exactly, so
/// near-degenerate slivers are not miscounted either way.
pub fn is_degenerate(mesh: &Mesh, t: usize) -> bool {
    let [i, j, k] = mesh.triangles()[t];
    if i == j || j == k || k == i {
        return true;
    }
    let [a, b, c] = mesh.corners(t);
    let proj = |p: Vec3, u: usize, v: usize| Coord { x: p[u], y: p[v] };
    [(0, 1), (1, 2), (2, 0)].iter().all(|&(u, v)| orient2d(proj(a, u, v), proj(b, u, v), proj(c, u, v)) == 0.0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::Part;

    fn unit_cube(offset: Vec3) -> Mesh {
        let p: Vec<Vec3> =
            (0..8).map(|i| Vec3::new((i & 1) as f32, ((i >> 1) & 1) as f32, ((i >> 2) & 1) as f32) + offset).collect();
        #[rustfmt::skip]
        let t = vec![
            [0, 2, 1], [1, 2, 3], [4, 5, 6], [5, 7, 6], [0, 1, 4], [1, 5, 4],
            [2, 6, 3], [3, 6, 7], [0, 4, 2], [2, 4, 6], [1, 3, 5], [3, 7, 5],
        ];
        Mesh::new(p, t, vec![0; 12], vec![Part { name: None, color: None }]).unwrap()
    }

    #[test]
    fn unit_cube_measures() {
        let s = MeshStats::of(&unit_cube(Vec3::ZERO));
        assert_eq!((s.vertices, s.triangles, s.parts), (8, 12, 1));
        assert!(s.closed());
        assert!((s.area - 6.0).abs() < 1e-12);
        assert!((s.volume.clone().unwrap() - 1.0).abs() < 1e-12);
        assert_eq!(s.degenerate_triangles, 0);
    }

    #[test]
    fn volume_survives_a_far_translation() {
        let s = MeshStats::of(&unit_cube(Vec3::splat(1.0e4)));
        assert!((s.volume.unwrap() - 1.0).abs() < 1e-9);
    }

    #[test]
    fn inverted_cube_has_negative_volume() {
        let m = unit_cube(Vec3::ZERO);
        let flipped: Vec<[u32; 3]> = m.triangles().iter().map(|&[a, b, c]| [a, c, b]).collect();
        let m = Mesh::new(m.positions().to_vec(), flipped, vec![0; 12], m.parts().to_vec()).unwrap();
        assert!((MeshStats::of(&m).volume.unwrap() + 1.0).abs() < 1e-12);
    }

    #[test]
    fn open_mesh_has_no_volume_and_says_why() {
        let m = unit_cube(Vec3::ZERO);
        let t = m.triangles()[1..].to_vec();
        let m = Mesh::new(m.positions().to_vec(), t, vec![0; 11], m.parts().to_vec()).unwrap();
        let s = MeshStats::of(&m);
        assert_eq!(s.volume, Err("open surface: 3 boundary edges".to_string()));
    }

    #[test]
    fn one_non_manifold_edge_is_named_in_the_singular() {
        // Two tetrahedra hinged on the edge 0–1: four triangles meet there, none is open.
        let p = vec![Vec3::ZERO, Vec3::X, Vec3::Y, Vec3::Z, Vec3::NEG_Y, Vec3::NEG_Z];
        let tetra = |a: u32, b: u32, c: u32, d: u32| [[a, c, b], [a, b, d], [b, c, d], [a, d, c]];
        let t: Vec<[u32; 3]> = tetra(0, 1, 2, 3).into_iter().chain(tetra(0, 1, 5, 4)).collect();
        let m = Mesh::new(p, t, vec![0; 8], vec![Part { name: None, color: None }]).unwrap();
        let s = MeshStats::of(&m);
        assert_eq!(s.volume, Err("non-manifold: 1 edge shared by more than two triangles".to_string()));
        assert!(!s.closed());
    }

    #[test]
    fn degenerate_triangles_are_exact() {
        let p = vec![Vec3::ZERO, Vec3::X, Vec3::new(2.0, 0.0, 0.0), Vec3::new(1.0, 1e-30, 0.0)];
        let t = vec![[0, 1, 2], [0, 0, 1], [0, 2, 3]];
        let m = Mesh::new(p, t, vec![0; 3], vec![Part { name: None, color: None }]).unwrap();
        assert!(is_degenerate(&m, 0), "collinear corners");
        assert!(is_degenerate(&m, 1), "repeated index");
        assert!(!is_degenerate(&m, 2), "a 1e-30 sliver still has area");
        assert_eq!(MeshStats::of(&m).degenerate_triangles, 2);
    }
}
