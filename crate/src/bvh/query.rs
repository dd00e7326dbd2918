//! Queries on one tree: closest point, the picking ray, and every crossing of a line.
//!
//! **Exactness.** `line_crossings` decides every triangle with exact orient3d / orient2d signs
//! and a symbolic perturbation of the line (see [`edge_sign`]), so a line through an edge or a
//! vertex of a closed mesh crosses it an even number of times. The box culls in front of it are
//! padded so they never drop a triangle the exact test would keep.

use super::{Bvh, Node, MAX_DEPTH};
use crate::geom::{box_dist2, closest_on_triangle, edge_sign, line_meets_box, orient3d_sign, ray_box, ray_triangle};
use crate::mesh::Mesh;
use glam::{DVec3, Vec3};

impl Bvh {
    /// Closest point on the surface to p: (triangle id, point, squared distance). None for an
    /// empty mesh. Ties keep the lowest leaf-order triangle met first.
    pub fn closest_point(&self, mesh: &Mesh, p: Vec3) -> Option<(u32, Vec3, f32)> {
        self.check_mesh(mesh);
        if self.nodes.is_empty() {
            return None;
        }
        let pd = p.as_dvec3();
        let mut best_d = f64::INFINITY;
        let mut best: Option<(u32, DVec3)> = None;
        let mut stack = [0u32; MAX_DEPTH + 2];
        let mut sp = 0usize;
        let mut node = 0usize;
        loop {
            let n = &self.nodes[node];
            if n.is_leaf() {
                for slot in n.tri_range() {
                    let [a, b, c] = self.corners[slot];
                    let q = closest_on_triangle(pd, a.as_dvec3(), b.as_dvec3(), c.as_dvec3());
                    let d = (q - pd).length_squared();
                    if d < best_d {
                        best_d = d;
                        best = Some((self.tri_ids[slot], q));
                    }
                }
            } else {
                let l = n.index as usize;
                let dl = node_dist2(&self.nodes[l], pd);
                let dr = node_dist2(&self.nodes[l + 1], pd);
                let (near, dn, far, df) = if dl <= dr { (l, dl, l + 1, dr) } else { (l + 1, dr, l, dl) };
                if dn <= best_d {
                    if df <= best_d {
                        stack[sp] = far as u32;
                        sp += 1;
                    }
                    node = near;
                    continue;
                }
            }
            // Pop the next node still worth visiting (its distance is re-checked cheaply).
            loop {
                if sp == 0 {
                    return best.map(|(t, q)| (t, q.as_vec3(), best_d as f32));
                }
                sp -= 1;
                let cand = stack[sp] as usize;
                if node_dist2(&self.nodes[cand], pd) <= best_d {
                    node = cand;
                    break;
                }
            }
        }
    }

    /// Every crossing of the line origin + t·dir (t over ALL reals, i.e. both directions) with
    /// the surface: pushes (t, triangle id) into `out` unsorted (nothing is cleared).
    ///
    /// The line is the one through `P = origin` and `Q = origin + dir` (that sum rounded in
    /// f64). A triangle counts iff the three exact, symbolically perturbed signs
    /// [`edge_sign`]`(P, Q, u, v)` of its edges are equal: the crossing test of a line moved by
    /// an infinitesimal, fixed amount. So a line through a shared edge counts exactly one of its
    /// two triangles, a line through a vertex an odd/even number consistent with a nearby
    /// generic line, and a closed (watertight, consistently oriented or not) mesh is always
    /// crossed an even number of times. `t` is the plane crossing in f64 (approximate; the
    /// decision is not). A line lying in a triangle's plane is tilted out of it by the
    /// perturbation, pivoting about Q (P's terms dominate): it counts the triangle when Q is in
    /// it, at `t = 1`.
    pub fn line_crossings(&self, mesh: &Mesh, origin: DVec3, dir: DVec3, out: &mut Vec<(f64, u32)>) {
        self.check_mesh(mesh);
        if self.nodes.is_empty() || dir == DVec3::ZERO || !origin.is_finite() || !dir.is_finite() {
            return;
        }
        let p = origin;
        let q = origin + dir;
        if p == q {
            return;
        }
        let inv = DVec3::ONE / dir;
        let mut stack = [0u32; MAX_DEPTH + 2];
        let mut sp = 1usize;
        while sp > 0 {
            sp -= 1;
            let n = &self.nodes[stack[sp] as usize];
            if !line_meets_box(n.min, n.max, origin, dir, inv) {
                continue;
            }
            if n.is_leaf() {
                for slot in n.tri_range() {
                    let [a, b, c] = self.corners[slot].map(|v| v.as_dvec3());
                    let s1 = edge_sign(p, q, a, b);
                    if s1 == 0 {
                        continue;
                    }
                    if edge_sign(p, q, b, c) != s1 || edge_sign(p, q, c, a) != s1 {
                        continue;
                    }
                    out.push((crossing_t(p, q, dir, [a, b, c]), self.tri_ids[slot]));
                }
            } else {
                stack[sp] = n.index;
                stack[sp + 1] = n.index + 1;
                sp += 2;
            }
        }
    }

    /// Nearest hit of a ray (t >= 0): (t, triangle id). For picking: Möller–Trumbore in f32,
    /// both faces, edges inclusive; `dir` need not be unit (t is in units of `dir`).
    pub fn ray_first_hit(&self, mesh: &Mesh, origin: Vec3, dir: Vec3) -> Option<(f32, u32)> {
        self.check_mesh(mesh);
        if self.nodes.is_empty() || dir == Vec3::ZERO {
            return None;
        }
        let inv = Vec3::ONE / dir;
        let mut best_t = f32::INFINITY;
        let mut best: Option<u32> = None;
        let mut stack = [(0u32, 0f32); MAX_DEPTH + 2];
        let mut sp = 0usize;
        if let Some(t0) = node_ray(&self.nodes[0], origin, inv, best_t) {
            stack[0] = (0, t0);
            sp = 1;
        }
        while sp > 0 {
            sp -= 1;
            let (ni, tn) = stack[sp];
            if tn > best_t {
                continue;
            }
            let n = &self.nodes[ni as usize];
            if n.is_leaf() {
                for slot in n.tri_range() {
                    let [a, b, c] = self.corners[slot];
                    if let Some(t) = ray_triangle(origin, dir, a, b, c) {
                        if t < best_t || (t == best_t && best.is_some_and(|id| self.tri_ids[slot] < id)) {
                            best_t = t;
                            best = Some(self.tri_ids[slot]);
                        }
                    }
                }
            } else {
                let l = n.index;
                let hl = node_ray(&self.nodes[l as usize], origin, inv, best_t);
                let hr = node_ray(&self.nodes[l as usize + 1], origin, inv, best_t);
                match (hl, hr) {
                    (Some(a), Some(b)) => {
                        // Far first, so the near one is popped next.
                        if a <= b {
                            stack[sp] = (l + 1, b);
                            stack[sp + 1] = (l, a);
                        } else {
                            stack[sp] = (l, a);
                            stack[sp + 1] = (l + 1, b);
                        }
                        sp += 2;
                    }
                    (Some(a), None) => {
                        stack[sp] = (l, a);
                        sp += 1;
                    }
                    (None, Some(b)) => {
                        stack[sp] = (l + 1, b);
                        sp += 1;
                    }
                    (None, None) => {}
                }
            }
        }
        best.map(|id| (best_t, id))
    }
}

/// Where the line P + t·dir (Q = P + dir) crosses the plane of triangle `t`: the f64 plane
/// crossing, or 1 (Q, where the perturbed line crosses) when the line lies in the plane.
fn crossing_t(p: DVec3, q: DVec3, dir: DVec3, t: [DVec3; 3]) -> f64 {
    let [a, b, c] = t;
    let nrm = (b - a).cross(c - a);
    let den = nrm.dot(dir);
    let in_plane = || orient3d_sign(a, b, c, p) == 0 && orient3d_sign(a, b, c, q) == 0;
    if den == 0.0 || in_plane() {
        1.0
    } else {
        nrm.dot(a - p) / den
    }
}

#[inline]
fn node_dist2(n: &Node, p: DVec3) -> f64 {
    box_dist2(n.min, n.max, p)
}

#[inline]
fn node_ray(n: &Node, o: Vec3, inv: Vec3, tmax: f32) -> Option<f32> {
    ray_box(n.min, n.max, o, inv, tmax)
}

#[cfg(test)]
mod tests {
    use super::super::testutil::*;
    use super::*;

    fn brute_closest(m: &Mesh, p: Vec3) -> f64 {
        let pd = p.as_dvec3();
        (0..m.triangles().len())
            .map(|t| {
                let [a, b, c] = m.corners(t).map(|v| v.as_dvec3());
                (closest_on_triangle(pd, a, b, c) - pd).length_squared()
            })
            .fold(f64::INFINITY, f64::min)
    }

    fn brute_crossings(m: &Mesh, o: DVec3, d: DVec3) -> Vec<u32> {
        let q = o + d;
        let mut v: Vec<u32> = (0..m.triangles().len())
            .filter(|&t| {
                let [a, b, c] = m.corners(t).map(|v| v.as_dvec3());
                let s = edge_sign(o, q, a, b);
                s != 0 && edge_sign(o, q, b, c) == s && edge_sign(o, q, c, a) == s
            })
            .map(|t| t as u32)
            .collect();
        v.sort();
        v
    }

    #[test]
    fn empty_mesh_answers_nothing() {
        let m = mesh(vec![], vec![]);
        let bvh = Bvh::build(&m);
        assert!(bvh.closest_point(&m, Vec3::ZERO).is_none());
        assert!(bvh.ray_first_hit(&m, Vec3::ZERO, Vec3::X).is_none());
        let mut out = vec![];
        bvh.line_crossings(&m, DVec3::ZERO, DVec3::X, &mut out);
        assert!(out.is_empty());
        assert!(bvh.root_box().is_empty());
    }

    #[test]
    fn closest_point_matches_brute_force() {
        let mut rng = Rng(12345);
        for (n, size) in [(1, 1.0), (50, 2.0), (800, 0.7), (3000, 0.2)] {
            let m = random_soup(&mut rng, n, size);
            let bvh = Bvh::build(&m);
            for _ in 0..200 {
                let p = rng.v() * 14.0 - 2.0;
                let (t, q, d) = bvh.closest_point(&m, p).unwrap();
                let want = brute_closest(&m, p);
                assert!((d as f64 - want).abs() <= 1e-6 * want.max(1e-6), "{d} vs {want}");
                let [a, b, c] = m.corners(t as usize).map(|v| v.as_dvec3());
                let mine = (closest_on_triangle(p.as_dvec3(), a, b, c) - p.as_dvec3()).length_squared();
                assert!((mine - want).abs() <= 1e-9 * want.max(1e-9));
                assert!(((q - p).length_squared() - d).abs() <= 1e-4 * d.max(1e-4));
            }
        }
    }

    #[test]
    fn ray_first_hit_matches_brute_force() {
        let mut rng = Rng(777);
        for n in [1, 60, 1500] {
            let m = random_soup(&mut rng, n, 1.5);
            let bvh = Bvh::build(&m);
            for _ in 0..300 {
                let o = rng.v() * 14.0 - 2.0;
                let d = rng.v() - 0.5;
                let want = (0..n)
                    .filter_map(|t| {
                        let [a, b, c] = m.corners(t);
                        ray_triangle(o, d, a, b, c).map(|h| (h, t as u32))
                    })
                    .min_by(|x, y| x.0.total_cmp(&y.0).then(x.1.cmp(&y.1)));
                let got = bvh.ray_first_hit(&m, o, d);
                assert_eq!(got, want);
            }
        }
    }

    #[test]
    fn line_crossings_match_brute_force() {
        let mut rng = Rng(4242);
        for n in [1, 100, 2000] {
            let m = random_soup(&mut rng, n, 1.5);
            let bvh = Bvh::build(&m);
            for i in 0..300 {
                let o = (rng.v() * 14.0 - 2.0).as_dvec3();
                let mut d = (rng.v() - 0.5).as_dvec3();
                if i % 3 == 0 {
                    d = DVec3::new(0.0, 0.0, 1.0); // axis-aligned, as the volume grid casts
                }
                let mut out = vec![];
                bvh.line_crossings(&m, o, d, &mut out);
                let mut got: Vec<u32> = out.iter().map(|x| x.1).collect();
                got.sort();
                assert_eq!(got, brute_crossings(&m, o, d));
            }
        }
    }

    /// strictly inside has an odd number of crossings at t > 0.
    #[test]
    fn closed_mesh_parity_through_edges_and_vertices() {
        let n = 4;
        let m = grid_cube(n);
        let bvh = Bvh::build(&m);
        let mut out = vec![];
        let dirs = [
            DVec3::X,
            DVec3::Y,
            DVec3::Z,
            DVec3::new(1.0, 1.0, 0.0),
            DVec3::new(1.0, -1.0, 0.0),
            DVec3::new(0.0, 1.0, 1.0),
            DVec3::new(1.0, 1.0, 1.0),
            DVec3::new(1.0, 2.0, 0.0),
        ];
        let mut through_vertex = 0;
        for d in dirs {
            for a in -1..=2 * n as i32 + 1 {
                for b in -1..=2 * n as i32 + 1 {
                    for c in [0.5f64, 1.0, 1.5, 2.0] {
                        // Origins on the half-integer lattice: many lines pass exactly through
                        // grid vertices and along or across triangle edges.
                        let o = DVec3::new(a as f64 * 0.5, b as f64 * 0.5, c);
                        out.clear();
                        bvh.line_crossings(&m, o, d, &mut out);
                        assert_eq!(out.len() % 2, 0, "odd crossings {} for o={o} d={d}", out.len());
                        let inside = o.cmpgt(DVec3::ZERO).all() && o.cmplt(DVec3::splat(n as f64)).all();
                        if inside {
                            let ahead = out.iter().filter(|x| x.0 > 0.0).count();
                            assert_eq!(ahead % 2, 1, "o={o} d={d}");
                        }
                        if a % 2 == 0 && b % 2 == 0 {
                            through_vertex += 1;
                        }
                    }
                }
            }
        }
        assert!(through_vertex > 100);
        // One explicit case: the line x = 1, y = 0 (along z) lies in the face y = 0, starting on
        // the bottom edge. The perturbed line pivots about Q = (1, 0, 1), a vertex of that face,
        // leaning into the cube below it: it crosses the bottom (z = 0) at t = 0 and leaves
        // through the face y = 0 at Q (t = 1) — two crossings, nothing above z = 1.
        out.clear();
        bvh.line_crossings(&m, DVec3::new(1.0, 0.0, 0.0), DVec3::Z, &mut out);
        out.sort_by(|x, y| x.0.total_cmp(&y.0));
        assert_eq!(out.len(), 2, "{out:?}");
        let [c0, c1] = [0, 1].map(|i| m.corners(out[i].1 as usize));
        assert!(out[0].0 == 0.0 && c0.iter().all(|v| v.z == 0.0), "{out:?}");
        assert!(out[1].0 == 1.0 && c1.iter().all(|v| v.y == 0.0), "{out:?}");
        // The main diagonal through two cube corners (shared vertices of several triangles).
        out.clear();
        bvh.line_crossings(&m, DVec3::ZERO, DVec3::ONE, &mut out);
        assert_eq!(out.len(), 2, "{out:?}");
    }

    /// An octahedron: a line through two opposite vertices (each shared by four triangles) and a
    /// line through the midpoints of two opposite edges (each shared by two).
    #[test]
    fn octahedron_vertex_and_edge_lines() {
        let pos = vec![Vec3::X, -Vec3::X, Vec3::Y, -Vec3::Y, Vec3::Z, -Vec3::Z];
        let tris = vec![[0, 2, 4], [2, 1, 4], [1, 3, 4], [3, 0, 4], [2, 0, 5], [1, 2, 5], [3, 1, 5], [0, 3, 5]];
        let m = mesh(pos, tris);
        let bvh = Bvh::build(&m);
        for (o, d) in [
            (DVec3::ZERO, DVec3::Z),
            (DVec3::ZERO, DVec3::X),
            (DVec3::new(0.25, 0.25, 0.0), DVec3::new(-1.0, -1.0, 0.0)),
            (DVec3::new(0.25, 0.0, 0.25), DVec3::new(1.0, 0.0, 1.0)),
            (DVec3::new(0.0, 0.0, 0.0), DVec3::new(1.0, 1.0, 0.0)),
        ] {
            let mut out = vec![];
            bvh.line_crossings(&m, o, d, &mut out);
            assert_eq!(out.len(), 2, "o={o} d={d}: {out:?}");
            let ahead = out.iter().filter(|x| x.0 > 0.0).count();
            assert_eq!(ahead, 1);
        }
    }
}
