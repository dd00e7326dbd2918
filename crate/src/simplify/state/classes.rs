//! Vertex classes (free, border, fixed: see the state's module comment) and the border
//! penalty planes, found once from the lists; and the border test a constrained plan asks.

use super::super::collapse::cross;
use super::super::quadric::Quadric;
use super::{State, BORDER, FIXED, FREE};
use glam::DVec3;

/// Penalty-plane weight for boundary and part-border edges (times |edge|²).
const BORDER_WEIGHT: f64 = 10.0;
impl State {
    /// Vertex classes (see the module comment) and the border penalty planes: each vertex
    /// tallies, for every neighbour, the live triangles they share (one: a boundary edge; two
    /// of different parts: a part border; three or more: non-manifold).
    #[inline(never)]
    pub(super) fn classify(&mut self, lock_border: bool) {
        let nv = self.pos.len();
        // Per neighbour of the vertex at hand (valid where `mark` has its stamp): the shared
        // triangles' count, the first and the second of them.
        let mut tally = vec![0u32; nv];
        let mut first = vec![0u32; nv];
        let mut second = vec![0u32; nv];
        let mut ring: Vec<u32> = Vec::with_capacity(32);
        let mut borders: Vec<(u32, u32)> = Vec::with_capacity(8);
        // Stamps of its own (the vertex id: it runs once).
        let mut mark = vec![u32::MAX; nv];
        for a in 0..nv as u32 {
            let s = a;
            ring.clear();
            let mut parts = u32::MAX;
            let mut multi_part = false;
            let (refs, tris, part) = (&self.refs[..], &self.tris[..], &self.part[..]);
            for &t in &refs[self.start[a as usize] as usize..][..self.count[a as usize] as usize] {
                let p = part[t as usize];
                multi_part |= parts != u32::MAX && p != parts;
                parts = p;
                for v in tris[t as usize] {
                    if v == a {
                        continue;
                    }
                    let u = v as usize;
                    if mark[u] != s {
                        mark[u] = s;
                        tally[u] = 1;
                        first[u] = t;
                        ring.push(v);
                    } else {
                        tally[u] += 1;
                        second[u] = t;
                    }
                }
            }
            let mut fixed = false;
            let mut border_edges = 0u32;
            borders.clear();
            for &b in &ring {
                let u = b as usize;
                let border = match tally[u] {
                    1 => true,
                    2 => part[first[u] as usize] != part[second[u] as usize],
                    _ => {
                        fixed = true;
                        false
                    }
                };
                if border {
                    border_edges += 1;
                    // Each border edge's planes once, from its higher end.
                    if b < a {
                        borders.push((b, first[u]));
                        if tally[u] == 2 {
                            borders.push((b, second[u]));
                        }
                    }
                }
            }
            for &(b, t) in &borders {
                self.add_border_plane(a, b, t);
            }
            self.class[a as usize] = if fixed || (border_edges == 0 && multi_part) {
                FIXED
            } else if border_edges == 0 {
                FREE
            } else if border_edges == 2 && !lock_border {
                BORDER
            } else {
                FIXED
            };
        }
    }

    /// The penalty plane through the border edge `a`–`b`, perpendicular to its triangle `t`,
    /// into both endpoints' quadrics.
    fn add_border_plane(&mut self, a: u32, b: u32, t: u32) {
        let c = self.tris[t as usize].map(|v| self.pos[v as usize]);
        let n = cross(c[0], c[1], c[2]);
        let (pa, pb) = (self.pos[a as usize], self.pos[b as usize]);
        let dir = pb - pa;
        let m = dir.cross(n).normalize_or_zero();
        if m != DVec3::ZERO {
            let w = BORDER_WEIGHT * dir.length_squared();
            let q = Quadric::plane(m, -m.dot(pa), w, w);
            self.quad[a as usize].add(&q);
            self.quad[b as usize].add(&q);
        }
    }

    /// Whether the edge `a`–`b` is a boundary or part-border edge.
    pub(super) fn is_border_edge(&self, a: u32, b: u32) -> bool {
        let mut n = 0;
        let mut first_part = u32::MAX;
        let mut mixed = false;
        for &t in &self.refs[self.list(a)] {
            let t = t as usize;
            if self.alive[t] && self.tris[t].contains(&b) {
                n += 1;
                if first_part == u32::MAX {
                    first_part = self.part[t];
                } else if self.part[t] != first_part {
                    mixed = true;
                }
            }
        }
        n == 1 || (n == 2 && mixed)
    }
}
