//! Boundary loops: the boundary edges (one use, see `topology`) chained into vertex chains.
//!
//! A walk follows, from its current vertex, an unused boundary edge in the direction its
//! triangle walks it (so a consistently oriented surface's holes come out as directed loops),
//! else one against it. When the walk comes back to a vertex already on its path, the part of
//! the path from there is a closed loop and is cut off, so every closed loop is a simple cycle
//! (two holes touching at a vertex are two loops). A walk that gets stuck is an open chain:
//! that happens only at a vertex where an odd number of boundary edges meet, which takes a
//! non-manifold edge of odd use there (three triangles on an edge leave it off the boundary
//! but unbalance the count). Walks start at the lowest unused edge: the result depends on the
//! mesh alone.

use crate::mesh::Mesh;
use crate::topology::EdgeTable;

/// One hole's rim (or an open chain of boundary edges).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Chain {
    /// The vertices in walking order; a closed loop does not repeat its first vertex.
    pub vertices: Vec<u32>,
    /// The triangle on each edge: `triangles[i]` owns the edge from `vertices[i]` to the next.
    pub triangles: Vec<u32>,
    pub closed: bool,
}

/// A boundary edge: its ends in the direction its triangle walks it, and that triangle.
#[derive(Clone, Copy)]
struct Half {
    from: u32,
    to: u32,
    triangle: u32,
}

/// Every boundary edge of `mesh`, chained.
pub fn boundary_chains(mesh: &Mesh, edges: &EdgeTable) -> Vec<Chain> {
    let halves = boundary_halves(mesh, edges);
    if halves.is_empty() {
        return Vec::new();
    }
    // Incidence lists: for each vertex, the boundary edges leaving it (as walked) and arriving.
    let n = mesh.positions().len();
    let mut out_start = vec![0u32; n + 1];
    let mut in_start = vec![0u32; n + 1];
    for h in &halves {
        out_start[h.from as usize + 1] += 1;
        in_start[h.to as usize + 1] += 1;
    }
    for i in 0..n {
        out_start[i + 1] += out_start[i];
        in_start[i + 1] += in_start[i];
    }
    let (mut out_fill, mut in_fill) = (out_start.clone(), in_start.clone());
    let mut outs = vec![0u32; halves.len()];
    let mut ins = vec![0u32; halves.len()];
    for (i, h) in halves.iter().enumerate() {
        outs[out_fill[h.from as usize] as usize] = i as u32;
        out_fill[h.from as usize] += 1;
        ins[in_fill[h.to as usize] as usize] = i as u32;
        in_fill[h.to as usize] += 1;
    }
    let mut used = vec![false; halves.len()];
    // Where each vertex sits on the current path (u32::MAX: not on it).
    let mut on_path = vec![u32::MAX; n];
    let mut chains = Vec::new();
    // The next unused edge at `v`: along its direction first, else against it (then walked
    // from its `to` end).
    let next_edge = |v: u32, used: &[bool]| -> Option<(usize, u32)> {
        let v = v as usize;
        let fwd = outs[out_start[v] as usize..out_start[v + 1] as usize].iter().find(|&&e| !used[e as usize]);
        if let Some(&e) = fwd {
            return Some((e as usize, halves[e as usize].to));
        }
        let back = ins[in_start[v] as usize..in_start[v + 1] as usize].iter().find(|&&e| !used[e as usize]);
        back.map(|&e| (e as usize, halves[e as usize].from))
    };
    for start in 0..halves.len() {
        if used[start] {
            continue;
        }
        used[start] = true;
        let mut verts = vec![halves[start].from];
        let mut tris = vec![halves[start].triangle];
        on_path[halves[start].from as usize] = 0;
        let mut cur = halves[start].to;
        loop {
            let at = on_path[cur as usize];
            if at != u32::MAX {
                // Back on the path: cut the loop from there.
                let at = at as usize;
                let vertices: Vec<u32> = verts.drain(at..).collect();
                let triangles: Vec<u32> = tris.drain(at..).collect();
                for &v in &vertices {
                    on_path[v as usize] = u32::MAX;
                }
                chains.push(Chain { vertices, triangles, closed: true });
                if verts.is_empty() {
                    break;
                }
            }
            on_path[cur as usize] = verts.len() as u32;
            verts.push(cur);
            match next_edge(cur, &used) {
                Some((e, to)) => {
                    used[e] = true;
                    tris.push(halves[e].triangle);
                    cur = to;
                }
                None => {
                    // Stuck: what is left is an open chain ending at `cur`.
                    for &v in &verts {
                        on_path[v as usize] = u32::MAX;
                    }
                    chains.push(Chain { vertices: verts, triangles: tris, closed: false });
                    break;
                }
            }
        }
    }
    chains
}

/// The boundary edges with the triangle that uses each, in the direction it walks it, ordered
/// by (lower vertex, higher vertex).
fn boundary_halves(mesh: &Mesh, edges: &EdgeTable) -> Vec<Half> {
    let fans = mesh.vertex_triangles();
    let tris = mesh.triangles();
    let mut out = Vec::new();
    for (lo, e) in edges.iter() {
        if e.uses() != 1 {
            continue;
        }
        let hi = e.hi;
        // The one non-collapsed triangle holding both ends.
        let t = fans.row(lo as usize).iter().copied().find(|&t| {
            let [a, b, c] = tris[t as usize];
            a != b && b != c && c != a && tris[t as usize].contains(&hi)
        });
        let Some(t) = t else { continue };
        let from_lo = e.forward == 1;
        let (from, to) = if from_lo { (lo, hi) } else { (hi, lo) };
        out.push(Half { from, to, triangle: t });
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testing::single_part;
    use glam::Vec3;

    fn grid(n: u32) -> (Vec<Vec3>, Vec<[u32; 3]>) {
        let p = (0..(n + 1) * (n + 1)).map(|i| Vec3::new((i % (n + 1)) as f32, (i / (n + 1)) as f32, 0.0)).collect();
        let mut t = Vec::new();
        for y in 0..n {
            for x in 0..n {
                let v = y * (n + 1) + x;
                t.push([v, v + 1, v + n + 2]);
                t.push([v, v + n + 2, v + n + 1]);
            }
        }
        (p, t)
    }

    fn chains(p: Vec<Vec3>, t: Vec<[u32; 3]>) -> Vec<Chain> {
        let m = single_part(p, t);
        boundary_chains(&m, &EdgeTable::of(&m))
    }

    #[test]
    fn a_square_patch_has_one_loop_round_its_rim() {
        let (p, t) = grid(3);
        let c = chains(p, t);
        assert_eq!(c.len(), 1);
        assert!(c[0].closed);
        assert_eq!(c[0].vertices.len(), 12);
        assert_eq!(c[0].triangles.len(), 12);
        // Consecutive vertices are boundary edges walked as their triangles walk them.
        let m = single_part(grid(3).0, grid(3).1);
        for (i, &v) in c[0].vertices.iter().enumerate() {
            let w = c[0].vertices[(i + 1) % 12];
            let t = m.triangles()[c[0].triangles[i] as usize];
            assert!((0..3).any(|k| t[k] == v && t[(k + 1) % 3] == w), "edge {v}→{w} in {t:?}");
        }
    }

    #[test]
    fn a_hole_is_a_second_loop() {
        let (p, mut t) = grid(3);
        // Remove the middle square (triangles 8 and 9: cell (1, 1)).
        t.drain(8..10);
        let c = chains(p, t);
        assert_eq!(c.len(), 2);
        let mut sizes: Vec<usize> = c.iter().map(|c| c.vertices.len()).collect();
        sizes.sort();
        assert_eq!(sizes, vec![4, 12]);
        assert!(c.iter().all(|c| c.closed));
    }

    #[test]
    fn two_holes_touching_at_a_vertex_are_two_loops() {
        let (p, mut t) = grid(4);
        // Cells (1, 1) and (2, 2) share the corner vertex 12.
        let cell = |x: usize, y: usize| 2 * (y * 4 + x);
        let (a, b) = (cell(1, 1), cell(2, 2));
        t.drain(b..b + 2);
        t.drain(a..a + 2);
        let c = chains(p, t);
        assert_eq!(c.iter().filter(|c| c.vertices.len() == 4).count(), 2, "{c:?}");
        assert!(c.iter().all(|c| c.closed));
        assert_eq!(c.len(), 3);
    }

    #[test]
    fn a_closed_surface_has_none_and_a_lone_triangle_one() {
        let cube = crate::testing::cube(1.0, Vec3::ZERO);
        assert!(boundary_chains(&cube, &EdgeTable::of(&cube)).is_empty());
        let c = chains(vec![Vec3::ZERO, Vec3::X, Vec3::Y], vec![[0, 1, 2]]);
        assert_eq!(c, vec![Chain { vertices: vec![0, 1, 2], triangles: vec![0, 0, 0], closed: true }]);
    }

    #[test]
    fn an_odd_vertex_leaves_an_open_chain() {
        // Three triangles on the edge 0–1 (non-manifold, odd): each has two boundary edges,
        // meeting at 0 and 1 three times each.
        let p = vec![Vec3::ZERO, Vec3::X, Vec3::Y, Vec3::Z, Vec3::NEG_Y];
        let c = chains(p, vec![[0, 1, 2], [1, 0, 3], [0, 1, 4]]);
        let edges: usize = c.iter().map(|c| c.triangles.len()).sum();
        assert_eq!(edges, 6, "every boundary edge once");
        assert!(c.iter().any(|c| !c.closed));
    }
}
