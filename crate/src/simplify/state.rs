//! The mesh as the QEM strategies see it while they collapse edges: built once, changed only
//! through [`State::apply`], read through the guards and the plans.
//!
//! - Quadrics (`quadric.rs`), each triangle's plane weighted by its area. Boundary edges (one
//!   triangle) and part-border edges (two triangles of different parts) add a penalty plane
//!   through the edge, perpendicular to its triangle, weighted by `BORDER_WEIGHT`·|edge|².
//!   The reported error divides a cost by the total weight (area plus penalty weights): a
//!   weighted RMS distance to the merged planes.
//! - Vertex classes: *free* (interior of one part), *border* (on exactly two boundary or
//!   part-border edges and nothing else), *fixed* (border corners, vertices on non-manifold
//!   edges, vertices where parts meet at a point, and every border vertex with `lock_border`).
//!   A free vertex may go into anything; a border vertex only into a border or fixed neighbour
//!   along a border edge (so borders and part borders keep their shape and parts never merge);
//!   a fixed vertex never moves or goes; a collapse into a border/fixed vertex keeps its position.
//! - Placement: the quadric's regularised minimiser, rounded to f32 (the output's precision)
//!   before any guard looks at it, so the guards hold for the output exactly.
//! - Guards ([`State::allowed`]): the link condition (the common neighbours of the two vertices
//!   are exactly the edge's opposite vertices: no edge gets a third triangle), no triangle turns
//!   more than `max_normal_change_deg` (so none flips), no new triangle has (near) zero area, no
//!   duplicate triangle, no component vanishes.
//! - Flat arrays throughout: per-vertex triangle lists live in one `refs` array (a vertex's
//!   merged list is appended at its end), marks are stamped, not cleared: no allocation per
//!   collapse beyond the amortised growth of `refs`.

use super::collapse::{compact, cross, has_repeat, radix_sort_high};
use super::quadric::Quadric;
use crate::mesh::Mesh;
use glam::DVec3;

/// Penalty-plane weight for boundary and part-border edges (times |edge|²).
const BORDER_WEIGHT: f64 = 10.0;

pub(super) const FREE: u8 = 0;
pub(super) const BORDER: u8 = 1;
pub(super) const FIXED: u8 = 2;

/// What a collapse of an edge would do: `remove` goes into `keep`, which moves to `pos`.
#[derive(Clone, Copy, Debug)]
pub(super) struct Plan {
    pub(super) keep: u32,
    pub(super) remove: u32,
    pub(super) pos: DVec3,
    pub(super) cost: f64,
    /// QEM's error estimate: sqrt(cost / the merged quadric's total weight).
    pub(super) err: f64,
}

fn round_f32(p: DVec3) -> DVec3 {
    p.as_vec3().as_dvec3()
}

pub(super) struct State {
    pub(super) pos: Vec<DVec3>,
    quad: Vec<Quadric>,
    class: Vec<u8>,
    /// Bumped by every collapse that moves or removes the vertex (the heap's staleness test).
    pub(super) version: Vec<u32>,
    pub(super) tris: Vec<[u32; 3]>,
    part: Vec<u32>,
    pub(super) alive: Vec<bool>,
    start: Vec<u32>,
    /// Entries of the vertex's list in `refs` (dead triangles included until compaction);
    /// 0 once the vertex is gone.
    pub(super) count: Vec<u32>,
    pub(super) refs: Vec<u32>,
    mark: Vec<u32>,
    stamp: u32,
    /// Live triangles.
    pub(super) live: usize,
    cos_limit: f64,
    order: Renumbering,
}

impl State {
    /// The state of `mesh` before any collapse: lists, quadrics, classes.
    pub(super) fn new(mesh: &Mesh, lock_border: bool, max_normal_change_deg: f64) -> State {
        let nv = mesh.positions().len();
        let order = Renumbering::spatial(mesh);
        let tris: Vec<[u32; 3]> = order
            .tri_orig
            .iter()
            .map(|&t| mesh.triangles()[t as usize].map(|v| order.vertex_new[v as usize]))
            .collect();
        let part: Vec<u32> = order.tri_orig.iter().map(|&t| mesh.triangle_parts()[t as usize]).collect();
        let alive: Vec<bool> = tris.iter().map(|t| !has_repeat(t)).collect();
        let live = alive.iter().filter(|&&a| a).count();

        // Per-vertex triangle lists (CSR, as the start of `refs`).
        let mut count = vec![0u32; nv];
        for (t, tri) in tris.iter().enumerate() {
            if alive[t] {
                for &v in tri {
                    count[v as usize] += 1;
                }
            }
        }
        let mut start = vec![0u32; nv];
        let mut acc = 0u32;
        for v in 0..nv {
            start[v] = acc;
            acc += count[v];
        }
        let mut refs = vec![0u32; acc as usize];
        refs.reserve(acc as usize * 2);
        let mut fill = start.clone();
        for (t, tri) in tris.iter().enumerate() {
            if alive[t] {
                for &v in tri {
                    refs[fill[v as usize] as usize] = t as u32;
                    fill[v as usize] += 1;
                }
            }
        }
        drop(fill);

        let pos: Vec<DVec3> = order.vertex_old.iter().map(|&v| mesh.positions()[v as usize].as_dvec3()).collect();
        let mut quad = vec![Quadric::default(); nv];
        for (t, tri) in tris.iter().enumerate() {
            if !alive[t] {
                continue;
            }
            let [a, b, c] = tri.map(|v| pos[v as usize]);
            let n = cross(a, b, c);
            let len = n.length();
            if len > 0.0 {
                let u = n / len;
                let q = Quadric::plane(u, -u.dot(a), len * 0.5, len * 0.5);
                for &v in tri {
                    quad[v as usize].add(&q);
                }
            }
        }
        let cos_limit = max_normal_change_deg.to_radians().cos().min(1.0 - 1e-9);
        let mut st = State {
            pos,
            quad,
            class: vec![FREE; nv],
            version: vec![0; nv],
            tris,
            part,
            alive,
            start,
            count,
            refs,
            mark: vec![0; nv],
            stamp: 0,
            live,
            cos_limit,
            order,
        };
        st.classify(lock_border);
        st
    }

    /// Vertex classes (see the module comment) and the border penalty planes.
    fn classify(&mut self, lock_border: bool) {
        let nv = self.pos.len();
        let mut border_edges = vec![0u8; nv];
        let mut fixed = vec![false; nv];
        // Parts meeting at a vertex without sharing an edge there: fixed.
        let mut vpart = vec![u32::MAX; nv];
        for (t, tri) in self.tris.iter().enumerate() {
            if self.alive[t] {
                for &v in tri {
                    let p = &mut vpart[v as usize];
                    if *p == u32::MAX {
                        *p = self.part[t];
                    } else if *p != self.part[t] {
                        *p = u32::MAX - 1;
                    }
                }
            }
        }
        let mut lower = Vec::with_capacity(16);
        let mut on_edge = Vec::with_capacity(4);
        for a in 0..nv as u32 {
            self.lower_neighbours(a, &mut lower);
            for &b in &lower {
                self.edge_triangles(a, b, &mut on_edge);
                let border = match on_edge.len() {
                    1 => true,
                    2 => self.part[on_edge[0] as usize] != self.part[on_edge[1] as usize],
                    _ => {
                        fixed[a as usize] = true;
                        fixed[b as usize] = true;
                        false
                    }
                };
                if border {
                    for &t in &on_edge {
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
                    border_edges[a as usize] = border_edges[a as usize].saturating_add(1);
                    border_edges[b as usize] = border_edges[b as usize].saturating_add(1);
                }
            }
        }
        for v in 0..nv {
            let multi_part = vpart[v] == u32::MAX - 1;
            self.class[v] = if fixed[v] {
                FIXED
            } else if border_edges[v] == 0 {
                if multi_part {
                    FIXED
                } else {
                    FREE
                }
            } else if border_edges[v] == 2 && !lock_border {
                BORDER
            } else {
                FIXED
            };
        }
    }

    pub(super) fn list(&self, v: u32) -> std::ops::Range<usize> {
        let s = self.start[v as usize] as usize;
        s..s + self.count[v as usize] as usize
    }

    /// Vertices of the vertex array (live or gone).
    pub(super) fn vertices(&self) -> u32 {
        self.pos.len() as u32
    }

    fn next_stamp(&mut self, n: u32) -> u32 {
        if self.stamp > u32::MAX - 8 {
            self.mark.fill(0);
            self.stamp = 0;
        }
        let s = self.stamp + 1;
        self.stamp += n;
        s
    }

    /// The neighbours `u < v` of `v` over its live triangles, each once, in the order its list
    /// meets them: every edge once when `v` runs over all vertices. This is the one loop that
    /// enumerates edges (classification, the batched plans, the heap). From the higher end:
    /// walking `v` upwards, the lower neighbours' quadrics and triangles were just visited, so
    /// they are still in the cache (in the spatial order, neighbours are close by).
    pub(super) fn lower_neighbours(&mut self, v: u32, out: &mut Vec<u32>) {
        out.clear();
        if self.count[v as usize] == 0 {
            return;
        }
        let s = self.next_stamp(1);
        for i in self.list(v) {
            let t = self.refs[i] as usize;
            if !self.alive[t] {
                continue;
            }
            for u in self.tris[t] {
                if u < v && self.mark[u as usize] != s {
                    self.mark[u as usize] = s;
                    out.push(u);
                }
            }
        }
    }

    /// Every neighbour of `v` (any index), each once.
    pub(super) fn neighbours(&mut self, v: u32, out: &mut Vec<u32>) {
        out.clear();
        let s = self.next_stamp(1);
        self.mark[v as usize] = s;
        for i in self.list(v) {
            let t = self.refs[i] as usize;
            if !self.alive[t] {
                continue;
            }
            for u in self.tris[t] {
                if self.mark[u as usize] != s {
                    self.mark[u as usize] = s;
                    out.push(u);
                }
            }
        }
    }

    /// The live triangles holding both `a` and `b`, in list order.
    fn edge_triangles(&self, a: u32, b: u32, out: &mut Vec<u32>) {
        out.clear();
        for i in self.list(a) {
            let t = self.refs[i];
            if self.alive[t as usize] && self.tris[t as usize].contains(&b) {
                out.push(t);
            }
        }
    }

    /// Whether the edge `a`–`b` is a boundary or part-border edge.
    fn is_border_edge(&self, a: u32, b: u32) -> bool {
        let mut n = 0;
        let mut first_part = u32::MAX;
        let mut mixed = false;
        for i in self.list(a) {
            let t = self.refs[i] as usize;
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

    /// The collapse of edge `a`–`b` the classes allow, with its placement and cost; `None` if
    /// they allow none.
    pub(super) fn plan(&self, a: u32, b: u32) -> Option<Plan> {
        let (ca, cb) = (self.class[a as usize], self.class[b as usize]);
        let (keep, remove, placed) = match (ca, cb) {
            (FREE, FREE) => (a, b, true),
            (FREE, _) => (b, a, false),
            (_, FREE) => (a, b, false),
            (FIXED, FIXED) => return None,
            (BORDER, BORDER) | (BORDER, FIXED) | (FIXED, BORDER) => {
                if !self.is_border_edge(a, b) {
                    return None;
                }
                match (ca, cb) {
                    (BORDER, BORDER) => (a, b, true),
                    (FIXED, _) => (a, b, false),
                    _ => (b, a, false),
                }
            }
            _ => return None,
        };
        let q = self.quad[keep as usize].sum(&self.quad[remove as usize]);
        let pos = if placed {
            round_f32(q.minimize(self.pos[keep as usize], self.pos[remove as usize]))
        } else {
            self.pos[keep as usize]
        };
        let cost = q.eval(pos);
        let err = if q.area > 0.0 { (cost / q.area).sqrt() } else { 0.0 };
        Some(Plan { keep, remove, pos, cost, err })
    }

    /// May triangle `t` have its vertex `v` moved to `p`?
    fn move_ok(&self, t: usize, v: u32, p: DVec3) -> bool {
        let tri = self.tris[t];
        let c = tri.map(|i| self.pos[i as usize]);
        let n_old = cross(c[0], c[1], c[2]);
        let moved = tri.map(|i| if i == v { p } else { self.pos[i as usize] });
        let n_new = cross(moved[0], moved[1], moved[2]);
        let e = [moved[1] - moved[0], moved[2] - moved[1], moved[0] - moved[2]];
        let longest = e.iter().map(|e| e.length_squared()).fold(0.0, f64::max);
        let nn = n_new.length_squared();
        // Zero (or f32-noise) area: |n| = |e1||e2| sin θ, demand sin θ above 1e-6.
        if nn.is_nan() || nn <= 1e-12 * longest * longest {
            return false;
        }
        let no = n_old.length_squared();
        if no == 0.0 {
            return true;
        }
        n_old.dot(n_new) >= self.cos_limit * (no * nn).sqrt()
    }

    /// All the guards for collapsing `plan.remove` into `plan.keep` at `plan.pos`.
    pub(super) fn allowed(&mut self, plan: &Plan) -> bool {
        let (k, r) = (plan.keep, plan.remove);
        let s = self.next_stamp(3);
        // Neighbours of r.
        for i in self.list(r) {
            let t = self.refs[i] as usize;
            if self.alive[t] {
                for v in self.tris[t] {
                    self.mark[v as usize] = s;
                }
            }
        }
        // Common neighbours (other than k, r themselves).
        let mut common = 0;
        let mut shared = 0;
        let mut live_k = 0;
        for i in self.list(k) {
            let t = self.refs[i] as usize;
            if !self.alive[t] {
                continue;
            }
            live_k += 1;
            let tri = self.tris[t];
            if tri.contains(&r) {
                shared += 1;
            }
            for v in tri {
                if v != k && v != r && self.mark[v as usize] == s {
                    self.mark[v as usize] = s + 1;
                    common += 1;
                }
            }
        }
        if shared == 0 {
            return false;
        }
        // Opposite vertices of the edge's triangles, distinct.
        let mut opposite = 0;
        let mut opp = [u32::MAX; 2];
        for i in self.list(k) {
            let t = self.refs[i] as usize;
            if self.alive[t] && self.tris[t].contains(&r) {
                for v in self.tris[t] {
                    if v != k && v != r && self.mark[v as usize] == s + 1 {
                        self.mark[v as usize] = s + 2;
                        if opposite < 2 {
                            opp[opposite] = v;
                        }
                        opposite += 1;
                    }
                }
            }
        }
        if common != opposite {
            return false;
        }
        // Nothing would be left of this piece of surface.
        let live_r = self.list(r).filter(|&i| self.alive[self.refs[i] as usize]).count();
        if live_k + live_r - shared == shared {
            return false;
        }
        // Geometry of the triangles that move; and duplicates of [k, o1, o2] / [r, o1, o2].
        let mut r_has_opp_pair = false;
        for i in self.list(r) {
            let t = self.refs[i] as usize;
            if !self.alive[t] || self.tris[t].contains(&k) {
                continue;
            }
            if opposite == 2 && self.tris[t].contains(&opp[0]) && self.tris[t].contains(&opp[1]) {
                r_has_opp_pair = true;
            }
            if !self.move_ok(t, r, plan.pos) {
                return false;
            }
        }
        let k_moves = plan.pos != self.pos[k as usize];
        for i in self.list(k) {
            let t = self.refs[i] as usize;
            if !self.alive[t] || self.tris[t].contains(&r) {
                continue;
            }
            if r_has_opp_pair && self.tris[t].contains(&opp[0]) && self.tris[t].contains(&opp[1]) {
                return false;
            }
            if k_moves && !self.move_ok(t, k, plan.pos) {
                return false;
            }
        }
        true
    }

    /// Collapses `plan.remove` into `plan.keep` (the guards are the caller's to check first).
    pub(super) fn apply(&mut self, plan: &Plan) {
        let (k, r) = (plan.keep, plan.remove);
        let start = self.refs.len() as u32;
        for i in self.list(k) {
            let t = self.refs[i] as usize;
            if self.alive[t] && self.tris[t].contains(&r) {
                self.alive[t] = false;
                self.live -= 1;
            }
        }
        for i in self.list(k) {
            let t = self.refs[i];
            if self.alive[t as usize] {
                self.refs.push(t);
            }
        }
        for i in self.list(r) {
            let t = self.refs[i];
            if self.alive[t as usize] {
                for v in &mut self.tris[t as usize] {
                    if *v == r {
                        *v = k;
                    }
                }
                self.refs.push(t);
            }
        }
        self.start[k as usize] = start;
        self.count[k as usize] = self.refs.len() as u32 - start;
        self.count[r as usize] = 0;
        self.pos[k as usize] = plan.pos;
        let qr = self.quad[r as usize];
        self.quad[k as usize].add(&qr);
        self.version[k as usize] = self.version[k as usize].wrapping_add(1);
        self.version[r as usize] = self.version[r as usize].wrapping_add(1);
    }

    /// Rewrites the lists compactly when the appended garbage outweighs the live entries.
    pub(super) fn maybe_compact_refs(&mut self, live_refs_hint: usize) {
        if self.refs.len() >= 4 * live_refs_hint.max(1024) {
            self.compact_refs();
        }
    }

    /// Rewrites the per-vertex lists with their live triangles only, in vertex order.
    pub(super) fn compact_refs(&mut self) {
        let mut fresh = Vec::with_capacity(self.refs.len() / 2 + 1024);
        for v in 0..self.start.len() {
            let s = fresh.len() as u32;
            for i in self.list(v as u32) {
                let t = self.refs[i];
                if self.alive[t as usize] {
                    fresh.push(t);
                }
            }
            self.start[v] = s;
            self.count[v] = fresh.len() as u32 - s;
        }
        self.refs = fresh;
    }

    /// The simplified mesh: live triangles in the input's order, over the vertices they use (in
    /// the input's order).
    pub(super) fn into_mesh(self, mesh: &Mesh) -> Mesh {
        let mut pos = mesh.positions().to_vec();
        for (new, &old) in self.order.vertex_old.iter().enumerate() {
            pos[old as usize] = self.pos[new].as_vec3();
        }
        let n = self.tris.len();
        let mut tris = vec![[0u32; 3]; n];
        let mut alive = vec![false; n];
        for (t, &orig) in self.order.tri_orig.iter().enumerate() {
            tris[orig as usize] = self.tris[t].map(|v| self.order.vertex_old[v as usize]);
            alive[orig as usize] = self.alive[t];
        }
        compact(mesh, &pos, &tris, &alive)
    }
}

/// The order the state keeps vertices and triangles in: vertices along a Morton curve of their
/// positions, triangles by their lowest vertex. Scanned meshes come in no useful order (a third
/// of the armadillo's and the bunny's edges join vertices over a thousand apart in the file), so
/// each step of a walk over the surface missed the cache; in this order a vertex's neighbours,
/// their quadrics and their triangles mostly sit a few cache lines away. Invisible outside:
/// the output is in the input's order.
struct Renumbering {
    /// Internal vertex id → the mesh's.
    vertex_old: Vec<u32>,
    /// The mesh's vertex id → internal.
    vertex_new: Vec<u32>,
    /// Internal triangle id → the mesh's.
    tri_orig: Vec<u32>,
}

impl Renumbering {
    fn spatial(mesh: &Mesh) -> Renumbering {
        let p = mesh.positions();
        let nv = p.len();
        let bbox = mesh.bbox();
        let (lo, size) = (bbox.min.as_dvec3(), (bbox.max - bbox.min).as_dvec3());
        let scale = DVec3::select(size.cmpgt(DVec3::ZERO), 1023.0 / size, DVec3::ZERO);
        let mut keys: Vec<u64> = p
            .iter()
            .enumerate()
            .map(|(v, q)| {
                let c = ((q.as_dvec3() - lo) * scale).clamp(DVec3::ZERO, DVec3::splat(1023.0));
                let m = spread(c.x as u32) | spread(c.y as u32) << 1 | spread(c.z as u32) << 2;
                u64::from(m) << 32 | v as u64
            })
            .collect();
        radix_sort_high(&mut keys, &mut Vec::new());
        let vertex_old: Vec<u32> = keys.iter().map(|&k| k as u32).collect();
        let mut vertex_new = vec![0u32; nv];
        for (new, &old) in vertex_old.iter().enumerate() {
            vertex_new[old as usize] = new as u32;
        }
        // Triangles by their lowest new vertex (a counting sort, stable: file order within).
        let low: Vec<u32> =
            mesh.triangles().iter().map(|t| t.map(|v| vertex_new[v as usize]).into_iter().min().unwrap_or(0)).collect();
        let mut first = vec![0u32; nv + 1];
        for &l in &low {
            first[l as usize + 1] += 1;
        }
        for v in 0..nv {
            first[v + 1] += first[v];
        }
        let mut tri_orig = vec![0u32; low.len()];
        for (t, &l) in low.iter().enumerate() {
            tri_orig[first[l as usize] as usize] = t as u32;
            first[l as usize] += 1;
        }
        Renumbering { vertex_old, vertex_new, tri_orig }
    }
}

/// The low 10 bits of `x` spread to every third bit (a Morton code's one axis).
fn spread(x: u32) -> u32 {
    let mut x = x & 0x3ff;
    x = (x | x << 16) & 0x0300_00ff;
    x = (x | x << 8) & 0x0300_f00f;
    x = (x | x << 4) & 0x030c_30c3;
    (x | x << 2) & 0x0924_9249
}

/// The running totals of one simplification, shared by the batched passes and the heap.
pub(super) struct Run {
    pub(super) collapses: usize,
    pub(super) max_err: f64,
    /// Some collapse was passed over because its error exceeded `max_error`.
    pub(super) skipped_for_error: bool,
    /// Live triangles at the start (for progress).
    pub(super) live_in: usize,
    /// The error-vs-triangles curve so far.
    pub(super) curve: super::curve::ErrorCurve,
}

#[cfg(test)]
mod tests {
    use super::super::collapse::tests::grid;
    use super::*;

    #[test]
    fn morton_spreads_every_bit_to_every_third() {
        assert_eq!(spread(0), 0);
        assert_eq!(spread(1), 1);
        assert_eq!(spread(2), 8);
        assert_eq!(spread(1023), 0x0924_9249);
        assert_eq!(spread(1024), 0, "only 10 bits");
    }

    #[test]
    fn renumbering_is_a_permutation_with_triangles_by_their_lowest_vertex() {
        let m = grid(7, 5);
        let o = Renumbering::spatial(&m);
        let mut seen = vec![false; m.positions().len()];
        for (new, &old) in o.vertex_old.iter().enumerate() {
            assert!(!seen[old as usize]);
            seen[old as usize] = true;
            assert_eq!(o.vertex_new[old as usize], new as u32);
        }
        let mut tris: Vec<u32> = o.tri_orig.clone();
        tris.sort_unstable();
        assert_eq!(tris, (0..m.triangles().len() as u32).collect::<Vec<_>>());
        let low = |t: u32| m.triangles()[t as usize].map(|v| o.vertex_new[v as usize]).into_iter().min().unwrap();
        assert!(o.tri_orig.windows(2).all(|w| low(w[0]) <= low(w[1])));
        // Morton order: the corner vertex (0, 0) comes first.
        assert_eq!(o.vertex_old[0], 0);
    }
}
