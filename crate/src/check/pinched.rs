//! Pinched (non-manifold) vertices: a vertex whose triangles do not form one fan.
//!
//! The triangles around v (collapsed ones left out: they have no edges) fall into fans: two
//! are in one fan when a chain of them links them, each sharing an edge v–a with the next. A
//! manifold vertex has one fan (a disk inside the surface, a half-disk on its boundary); a
//! vertex with two or more is pinched — two cones touching at their tips, two sheets meeting
//! at a point. This is the count `../shared/models/PROVENANCE.md` gives ("non-manifold
//! (pinched) vertices"). A vertex on a non-manifold edge (three or more triangles on one edge)
//! can still be one fan: that edge is reported as a non-manifold edge, not here.

use crate::mesh::Mesh;
use crate::union_find::UnionFind;

/// A pinched vertex and its fans.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Pinch {
    pub vertex: u32,
    /// The vertex's triangles, fan by fan (fans in order of their lowest triangle id).
    pub triangles: Vec<u32>,
    /// Where each fan starts in `triangles` (the first is 0).
    pub fan_starts: Vec<u32>,
}

impl Pinch {
    pub fn fans(&self) -> usize {
        self.fan_starts.len()
    }
}

/// Every pinched vertex of `mesh`, by increasing vertex id.
pub fn pinched_vertices(mesh: &Mesh) -> Vec<Pinch> {
    let fans = mesh.vertex_triangles();
    let tris = mesh.triangles();
    let mut out = Vec::new();
    // Scratch: (link vertex, slot) pairs and a union-find over the slots of one vertex's fan.
    let mut links: Vec<(u32, u32)> = Vec::new();
    let mut sets = UnionFind::default();
    let mut fan: Vec<u32> = Vec::new();
    for v in 0..mesh.positions().len() as u32 {
        fan.clear();
        fan.extend(fans.row(v as usize).iter().copied().filter(|&t| {
            let [a, b, c] = tris[t as usize];
            a != b && b != c && c != a
        }));
        if fan.len() < 2 {
            continue;
        }
        links.clear();
        for (slot, &t) in fan.iter().enumerate() {
            for &u in &tris[t as usize] {
                if u != v {
                    links.push((u, slot as u32));
                }
            }
        }
        links.sort_unstable();
        sets.reset(fan.len());
        for w in links.windows(2) {
            if w[0].0 == w[1].0 {
                sets.union(w[0].1, w[1].1);
            }
        }
        let root0 = sets.find(0);
        if (1..fan.len() as u32).all(|s| sets.find(s) == root0) {
            continue;
        }
        // Group by fan; fans ordered by their first (lowest id) triangle, as `fan` is sorted.
        let roots: Vec<u32> = (0..fan.len() as u32).map(|s| sets.find(s)).collect();
        let mut order: Vec<u32> = Vec::new();
        for &r in &roots {
            if !order.contains(&r) {
                order.push(r);
            }
        }
        let mut triangles = Vec::with_capacity(fan.len());
        let mut fan_starts = Vec::with_capacity(order.len());
        for r in order {
            fan_starts.push(triangles.len() as u32);
            triangles.extend(fan.iter().zip(&roots).filter(|&(_, &x)| x == r).map(|(&t, _)| t));
        }
        out.push(Pinch { vertex: v, triangles, fan_starts });
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testing::single_part;
    use glam::Vec3;

    #[test]
    fn two_cones_touching_at_a_tip() {
        // Two fans around vertex 0 (above and below), sharing no edge.
        let p = vec![
            Vec3::ZERO,
            Vec3::new(1., 0., 1.),
            Vec3::new(0., 1., 1.),
            Vec3::new(-1., -1., 1.),
            Vec3::new(1., 0., -1.),
            Vec3::new(0., 1., -1.),
            Vec3::new(-1., -1., -1.),
        ];
        let t = vec![[0, 1, 2], [0, 2, 3], [0, 3, 1], [0, 5, 4], [0, 6, 5], [0, 4, 6]];
        let m = single_part(p, t);
        let pinched = pinched_vertices(&m);
        assert_eq!(pinched.len(), 1);
        assert_eq!(pinched[0].vertex, 0);
        assert_eq!(pinched[0].fans(), 2);
        assert_eq!(pinched[0].triangles, vec![0, 1, 2, 3, 4, 5]);
        assert_eq!(pinched[0].fan_starts, vec![0, 3]);
    }

    #[test]
    fn manifold_surfaces_have_none() {
        let cube = crate::testing::cube(1.0, Vec3::ZERO);
        assert!(pinched_vertices(&cube).is_empty());
        // A half-disk (boundary vertex) is one fan; a non-manifold edge is one fan too.
        let p = vec![Vec3::ZERO, Vec3::X, Vec3::Y, Vec3::Z, Vec3::NEG_Y];
        let m = single_part(p, vec![[0, 1, 2], [1, 0, 3], [0, 1, 4]]);
        assert!(pinched_vertices(&m).is_empty());
    }

    #[test]
    fn collapsed_triangles_do_not_join_fans() {
        // Two triangles meeting only at vertex 0, plus a collapsed triangle (0, 1, 1).
        let p = vec![Vec3::ZERO, Vec3::X, Vec3::Y, Vec3::NEG_X, Vec3::NEG_Y];
        let m = single_part(p, vec![[0, 1, 2], [0, 3, 4], [0, 1, 1]]);
        let pinched = pinched_vertices(&m);
        assert_eq!(pinched.len(), 1);
        assert_eq!(pinched[0].triangles, vec![0, 1]);
    }
}
