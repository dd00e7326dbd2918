//! Edge table: how many triangles share each undirected edge, and whether they agree on its
//! direction. Sorting packed edge keys beats a hash map here and needs no extra crate.

use crate::mesh::Mesh;

#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Topology {
    /// Distinct undirected edges (collapsed edges of degenerate triangles excluded).
    pub edges: usize,
    /// Edges with exactly one incident triangle.
    pub boundary_edges: usize,
    /// Edges with more than two incident triangles.
    pub non_manifold_edges: usize,
    /// Two-triangle edges that both triangles walk in the same direction: the orientation
    /// flips there, so an enclosed volume is meaningless even if no edge is open.
    pub inconsistent_edges: usize,
}

impl Topology {
    pub fn of(mesh: &Mesh) -> Topology {
        // Key: (lo << 32 | hi) with the direction bit kept beside it.
        let mut keys: Vec<(u64, bool)> = Vec::with_capacity(mesh.triangles().len() * 3);
        for t in mesh.triangles() {
            for (a, b) in [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])] {
                if a != b {
                    let forward = a < b;
                    let (lo, hi) = if forward { (a, b) } else { (b, a) };
                    keys.push(((lo as u64) << 32 | hi as u64, forward));
                }
            }
        }
        keys.sort_unstable();
        let mut topo = Topology::default();
        let mut i = 0;
        while i < keys.len() {
            let mut j = i;
            let mut forward = 0;
            while j < keys.len() && keys[j].0 == keys[i].0 {
                forward += keys[j].1 as usize;
                j += 1;
            }
            topo.edges += 1;
            match j - i {
                1 => topo.boundary_edges += 1,
                2 => topo.inconsistent_edges += (forward != 1) as usize,
                _ => topo.non_manifold_edges += 1,
            }
            i = j;
        }
        topo
    }

    /// Every edge shared by exactly two triangles: the surface encloses space.
    pub fn is_closed(&self) -> bool {
        self.edges > 0 && self.boundary_edges == 0 && self.non_manifold_edges == 0
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::Part;
    use glam::Vec3;

    fn mesh(tris: Vec<[u32; 3]>) -> Mesh {
        let n = tris.iter().flatten().copied().max().map_or(0, |m| m + 1);
        let positions = (0..n).map(|i| Vec3::new(i as f32, (i * i) as f32, (i % 3) as f32)).collect();
        let parts = vec![0; tris.len()];
        Mesh::new(positions, tris, parts, vec![Part { name: None, color: None }]).unwrap()
    }

    #[test]
    fn closed_tetrahedron() {
        let t = Topology::of(&mesh(vec![[0, 2, 1], [0, 1, 3], [1, 2, 3], [0, 3, 2]]));
        assert_eq!(t, Topology { edges: 6, boundary_edges: 0, non_manifold_edges: 0, inconsistent_edges: 0 });
        assert!(t.is_closed());
    }

    #[test]
    fn single_triangle_is_all_boundary() {
        let t = Topology::of(&mesh(vec![[0, 1, 2]]));
        assert_eq!(t.boundary_edges, 3);
        assert!(!t.is_closed());
    }

    #[test]
    fn three_triangles_on_one_edge_are_non_manifold() {
        let t = Topology::of(&mesh(vec![[0, 1, 2], [1, 0, 3], [0, 1, 4]]));
        assert_eq!(t.non_manifold_edges, 1);
        assert_eq!(t.boundary_edges, 6);
    }

    #[test]
    fn flipped_neighbour_is_inconsistent() {
        let t = Topology::of(&mesh(vec![[0, 1, 2], [0, 1, 3]]));
        assert_eq!(t.inconsistent_edges, 1);
        let t = Topology::of(&mesh(vec![[0, 1, 2], [1, 0, 3]]));
        assert_eq!(t.inconsistent_edges, 0);
    }

    #[test]
    fn collapsed_edges_are_not_counted() {
        let t = Topology::of(&mesh(vec![[0, 0, 1]]));
        assert_eq!(t.edges, 1);
        assert_eq!(t.boundary_edges, 0, "a→b and b→a of one folded triangle pair up");
    }

    #[test]
    fn empty_mesh_is_not_closed() {
        assert!(!Topology::of(&mesh(vec![])).is_closed());
    }
}
