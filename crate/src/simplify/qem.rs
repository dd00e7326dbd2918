//! Quadric error metrics (Garland–Heckbert) with the guards that keep the surface valid.
//!
//! - Quadrics in f64, each triangle's plane weighted by its area. Boundary edges (one triangle)
//!   and part-border edges (two triangles of different parts) add a penalty plane through the
//!   edge, perpendicular to its triangle, weighted by `BORDER_WEIGHT`·|edge|². The heap is
//!   ordered by the raw (area-weighted) cost; the reported error divides it by the total
//!   weight (area plus penalty weights): a weighted RMS distance to the merged planes.
//! - Placement: the minimiser of Q(x) + λ|x − midpoint|² with λ a small fraction of the
//!   quadric's trace (well posed on flat and crease regions, where plain Q is singular, and it
//!   keeps vertices from sliding far along flat directions); the best of the endpoints and the
//!   midpoint if even that system is singular. Positions are rounded to f32 (the output's
//!   precision) before any guard looks at them, so the guards hold for the output exactly.
//! - Vertex classes: *free* (interior of one part), *border* (on exactly two boundary or
//!   part-border edges and nothing else), *fixed* (border corners, vertices on non-manifold
//!   edges, vertices where parts meet at a point, and every border vertex with `lock_border`).
//!   A free vertex may go into anything; a border vertex only into a border or fixed neighbour
//!   along a border edge (so borders and part borders keep their shape and parts never merge);
//!   a fixed vertex never moves or goes; a collapse into a border/fixed vertex keeps its position.
//! - Guards, checked when an edge leaves the heap: the link condition (the common neighbours
//!   of the two vertices are exactly the edge's opposite vertices: no edge gets a third
//!   triangle), no triangle turns more than `max_normal_change_deg` (so none flips), no new
//!   triangle has (near) zero area, no duplicate triangle, no component vanishes.
//! - A 4-ary heap of edges with lazy invalidation: an entry carries the sum of both vertices'
//!   version stamps; a collapse bumps both stamps and pushes the survivor's edges anew; stale
//!   entries are purged when they outnumber the live edges several times over.
//! - Flat arrays throughout: per-vertex triangle lists live in one `refs` array (a vertex's
//!   merged list is appended at its end), marks are stamped, not cleared: no allocation per
//!   collapse beyond the amortised growth of `refs` and the heap.

use super::collapse::{compact, cross, edge_table, has_repeat};
use super::{stop, Method, Options, Simplified};
use crate::error::Result;
use crate::mesh::Mesh;
use crate::progress::Progress;
use glam::{DMat3, DVec3, Vec3};

/// Penalty-plane weight for boundary and part-border edges (times |edge|²).
const BORDER_WEIGHT: f64 = 10.0;
/// λ = REGULARIZE · trace(A) in the placement system. Measured: 1e-3 and above cost up to
/// 40% of max error on fandisk (it pulls vertices off creases); this small a λ only settles
/// the singular directions, and flat regions fall back to the best endpoint/midpoint.
const REGULARIZE: f64 = 1e-6;

const FREE: u8 = 0;
const BORDER: u8 = 1;
const FIXED: u8 = 2;

/// Symmetric 4×4 quadric (upper triangle, row major) and the triangle area behind it.
#[derive(Clone, Copy, Default, Debug)]
pub(crate) struct Quadric {
    q: [f64; 10],
    area: f64,
}

impl Quadric {
    /// `weight`·(n·x + d)² for a unit `n`; `area` is what the error estimate divides by.
    fn plane(n: DVec3, d: f64, weight: f64, area: f64) -> Quadric {
        let (a, b, c) = (n.x, n.y, n.z);
        let w = weight;
        Quadric {
            q: [a * a * w, a * b * w, a * c * w, a * d * w, b * b * w, b * c * w, b * d * w, c * c * w, c * d * w, d * d * w],
            area,
        }
    }

    fn add(&mut self, o: &Quadric) {
        for i in 0..10 {
            self.q[i] += o.q[i];
        }
        self.area += o.area;
    }

    fn sum(&self, o: &Quadric) -> Quadric {
        let mut s = *self;
        s.add(o);
        s
    }

    fn eval(&self, p: DVec3) -> f64 {
        let q = &self.q;
        let (x, y, z) = (p.x, p.y, p.z);
        let v = x * (x * q[0] + 2.0 * (y * q[1] + z * q[2] + q[3]))
            + y * (y * q[4] + 2.0 * (z * q[5] + q[6]))
            + z * (z * q[7] + 2.0 * q[8])
            + q[9];
        v.max(0.0)
    }

    /// The regularised minimiser (see the module comment), or the best of `a`, `b` and their
    /// midpoint when the system is singular.
    fn minimize(&self, a: DVec3, b: DVec3) -> DVec3 {
        let q = &self.q;
        let mid = (a + b) * 0.5;
        let tr = q[0] + q[4] + q[7];
        let lam = REGULARIZE * tr;
        let m = DMat3::from_cols(
            DVec3::new(q[0] + lam, q[1], q[2]),
            DVec3::new(q[1], q[4] + lam, q[5]),
            DVec3::new(q[2], q[5], q[7] + lam),
        );
        let rhs = DVec3::new(-q[3], -q[6], -q[8]) + lam * mid;
        let det = m.determinant();
        if tr > 0.0 && det.abs() > 1e-12 * tr * tr * tr {
            let x = m.inverse() * rhs;
            if x.is_finite() {
                return x;
            }
        }
        let mut best = mid;
        let mut cost = self.eval(mid);
        for p in [a, b] {
            let c = self.eval(p);
            if c < cost {
                best = p;
                cost = c;
            }
        }
        best
    }
}

/// An indexed 4-ary min-heap of vertices keyed by the cost of their cheapest collapse: one
/// entry per vertex (8 bytes), updated in place, so nothing goes stale and the whole heap
/// (a few hundred KB for 100k triangles) stays in cache. `at[v]` is v's slot or `NONE`.
struct VertexHeap {
    items: Vec<(f32, u32)>,
    at: Vec<u32>,
}

const NONE: u32 = u32::MAX;

impl VertexHeap {
    fn new(nv: usize) -> VertexHeap {
        VertexHeap { items: Vec::with_capacity(nv), at: vec![NONE; nv] }
    }

    /// Builds the heap from (cost, vertex) pairs at once.
    fn build(&mut self, items: Vec<(f32, u32)>) {
        self.items = items;
        for (i, &(_, v)) in self.items.iter().enumerate() {
            self.at[v as usize] = i as u32;
        }
        let n = self.items.len();
        if n > 1 {
            for i in (0..=(n - 2) / 4).rev() {
                self.sift_down(i);
            }
        }
    }

    fn peek(&self) -> Option<(f32, u32)> {
        self.items.first().copied()
    }

    #[cfg(test)]
    fn contains(&self, v: u32) -> bool {
        self.at[v as usize] != NONE
    }

    /// Inserts `v` with `cost`, or moves it to `cost`.
    fn set(&mut self, v: u32, cost: f32) {
        let i = self.at[v as usize];
        if i == NONE {
            let i = self.items.len();
            self.items.push((cost, v));
            self.at[v as usize] = i as u32;
            self.sift_up(i);
        } else {
            let i = i as usize;
            let old = self.items[i].0;
            self.items[i].0 = cost;
            if cost < old {
                self.sift_up(i);
            } else {
                self.sift_down(i);
            }
        }
    }

    fn remove(&mut self, v: u32) {
        let i = self.at[v as usize];
        if i == NONE {
            return;
        }
        let i = i as usize;
        self.at[v as usize] = NONE;
        let last = self.items.pop().expect("v is in the heap");
        if i < self.items.len() {
            let old = self.items[i].0;
            self.items[i] = last;
            self.at[last.1 as usize] = i as u32;
            if last.0 < old {
                self.sift_up(i);
            } else {
                self.sift_down(i);
            }
        }
    }

    fn sift_up(&mut self, mut i: usize) {
        let e = self.items[i];
        while i > 0 {
            let p = (i - 1) / 4;
            let pe = self.items[p];
            if pe.0 <= e.0 {
                break;
            }
            self.items[i] = pe;
            self.at[pe.1 as usize] = i as u32;
            i = p;
        }
        self.items[i] = e;
        self.at[e.1 as usize] = i as u32;
    }

    fn sift_down(&mut self, mut i: usize) {
        let n = self.items.len();
        let e = self.items[i];
        loop {
            let c = 4 * i + 1;
            if c >= n {
                break;
            }
            let mut m = c;
            let mut mc = self.items[c].0;
            for j in c + 1..(c + 4).min(n) {
                let cj = self.items[j].0;
                if cj < mc {
                    m = j;
                    mc = cj;
                }
            }
            if mc >= e.0 {
                break;
            }
            self.items[i] = self.items[m];
            self.at[self.items[i].1 as usize] = i as u32;
            i = m;
        }
        self.items[i] = e;
        self.at[e.1 as usize] = i as u32;
    }
}

/// Every vertex's neighbours with the cached cost of the edge to each: one flat pool, a
/// vertex's list at `start..start+len` in a slot of `cap` entries (vertex order, with slack).
/// A collapse only changes the survivor's edges, so the survivor's list is written anew (in
/// its slot if it fits, else in a new slot at the end) and each neighbour's entry for the removed
/// vertex becomes its entry for the survivor in place: the cheapest edge of any vertex is a
/// scan of a few cached floats, and costs are computed once per changed edge.
/// Where a vertex's ring lives in the pool (one 12-byte record: one cache line per lookup).
#[derive(Clone, Copy, Default)]
struct Slot {
    start: u32,
    len: u32,
    cap: u32,
}

struct Rings {
    meta: Vec<Slot>,
    items: Vec<(u32, f32)>,
    initial: usize,
}

/// Free entries left in every ring slot (a survivor's ring grows by about one per collapse).
const RING_SLACK: u32 = 4;

impl Rings {
    fn of(&self, v: u32) -> &[(u32, f32)] {
        let s = self.meta[v as usize].start as usize;
        &self.items[s..s + self.meta[v as usize].len as usize]
    }

    /// v's cheapest edge (cost, other end) strictly after `floor` in (cost, vertex) order.
    fn best(&self, v: u32, floor: (f32, u32)) -> Option<(f32, u32)> {
        let mut best: Option<(f32, u32)> = None;
        for &(w, c) in self.of(v) {
            if c.is_finite() && after((c, w), floor) && best.is_none_or(|b| before((c, w), b)) {
                best = Some((c, w));
            }
        }
        best
    }

    fn set(&mut self, v: u32, ring: &[(u32, f32)]) {
        let vi = v as usize;
        let n = ring.len() as u32;
        if n > self.meta[vi].cap {
            self.meta[vi].start = self.items.len() as u32;
            self.meta[vi].cap = n + RING_SLACK;
            self.items.resize(self.items.len() + self.meta[vi].cap as usize, (NONE, 0.0));
        }
        let s = self.meta[vi].start as usize;
        self.items[s..s + ring.len()].copy_from_slice(ring);
        self.meta[vi].len = n;
    }

    /// In u's list, the entries for `r` and `k` become one entry (k, c); false if u had
    /// neither.
    fn merge(&mut self, u: u32, k: u32, r: u32, c: f32) -> bool {
        let s = self.meta[u as usize].start as usize;
        let mut n = self.meta[u as usize].len as usize;
        let mut found = false;
        let mut i = 0;
        while i < n {
            let w = self.items[s + i].0;
            if w == k || w == r {
                if found {
                    n -= 1;
                    self.items[s + i] = self.items[s + n];
                    continue;
                }
                self.items[s + i] = (k, c);
                found = true;
            }
            i += 1;
        }
        self.meta[u as usize].len = n as u32;
        found
    }

    fn remove(&mut self, v: u32, w: u32) {
        let s = self.meta[v as usize].start as usize;
        let n = self.meta[v as usize].len as usize;
        if let Some(i) = self.items[s..s + n].iter().position(|e| e.0 == w) {
            self.items[s + i] = self.items[s + n - 1];
            self.meta[v as usize].len -= 1;
        }
    }

    fn maybe_compact(&mut self) {
        if self.items.len() < 3 * self.initial.max(1024) {
            return;
        }
        let mut fresh = Vec::with_capacity(self.items.len() / 2);
        for v in 0..self.meta.len() {
            let s = self.meta[v].start as usize;
            let n = self.meta[v].len as usize;
            self.meta[v].start = fresh.len() as u32;
            fresh.extend_from_slice(&self.items[s..s + n]);
            self.meta[v].cap = if n == 0 { 0 } else { n as u32 + RING_SLACK };
            fresh.resize(self.meta[v].start as usize + self.meta[v].cap as usize, (NONE, 0.0));
        }
        self.items = fresh;
        self.initial = self.items.len();
    }
}

/// What a collapse of an edge would do.
#[derive(Clone, Copy, Debug)]
struct Plan {
    keep: u32,
    remove: u32,
    pos: DVec3,
    cost: f64,
}

/// (cost, vertex) order: cost first, ties by vertex id.
fn before(a: (f32, u32), b: (f32, u32)) -> bool {
    a.0 < b.0 || (a.0 == b.0 && a.1 < b.1)
}

fn after(a: (f32, u32), floor: (f32, u32)) -> bool {
    floor.1 == NONE || before(floor, a)
}

fn round_f32(p: DVec3) -> DVec3 {
    p.as_vec3().as_dvec3()
}

struct State {
    pos: Vec<DVec3>,
    quad: Vec<Quadric>,
    class: Vec<u8>,
    tris: Vec<[u32; 3]>,
    part: Vec<u32>,
    alive: Vec<bool>,
    start: Vec<u32>,
    count: Vec<u32>,
    refs: Vec<u32>,
    mark: Vec<u32>,
    stamp: u32,
    live: usize,
    cos_limit: f64,
}

impl State {
    fn list(&self, v: u32) -> std::ops::Range<usize> {
        let s = self.start[v as usize] as usize;
        s..s + self.count[v as usize] as usize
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

    /// Triangles holding both `a` and `b`: (count, whether they make a border edge).
    fn edge_kind(&self, a: u32, b: u32) -> (usize, bool) {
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
        (n, n == 1 || (n == 2 && mixed))
    }

    fn plan(&self, a: u32, b: u32) -> Option<Plan> {
        let (ca, cb) = (self.class[a as usize], self.class[b as usize]);
        let (keep, remove, placed) = match (ca, cb) {
            (FREE, FREE) => (a, b, true),
            (FREE, _) => (b, a, false),
            (_, FREE) => (a, b, false),
            (FIXED, FIXED) => return None,
            (BORDER, BORDER) | (BORDER, FIXED) | (FIXED, BORDER) => {
                if !self.edge_kind(a, b).1 {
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
        Some(Plan { keep, remove, pos, cost: q.eval(pos) })
    }

    /// The cost of collapsing edge (a, b) as the heap sees it (`INFINITY`: not allowed).
    fn edge_cost(&self, a: u32, b: u32) -> f32 {
        self.plan(a, b).map_or(f32::INFINITY, |p| p.cost as f32)
    }

    /// v's cheapest collapse (cost, other end) strictly after `floor` in (cost, vertex) order;
    /// every neighbour's (vertex, cost) goes to `ring` when given.
    fn best_of(&mut self, v: u32, floor: (f32, u32), mut ring: Option<&mut Vec<(u32, f32)>>) -> Option<(f32, u32)> {
        let s = self.next_stamp(1);
        let mut best: Option<(f32, u32)> = None;
        for i in self.list(v) {
            let t = self.refs[i] as usize;
            if !self.alive[t] {
                continue;
            }
            for w in self.tris[t] {
                if w == v || self.mark[w as usize] == s {
                    continue;
                }
                self.mark[w as usize] = s;
                let c = self.edge_cost(v, w);
                if let Some(r) = ring.as_deref_mut() {
                    r.push((w, c));
                }
                if c.is_finite() && after((c, w), floor) && best.is_none_or(|b| before((c, w), b)) {
                    best = Some((c, w));
                }
            }
        }
        best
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
    fn allowed(&mut self, plan: &Plan) -> bool {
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

    fn apply(&mut self, plan: &Plan) {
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
    }

    /// Rewrites the lists compactly when the appended garbage outweighs the live entries.
    fn maybe_compact_refs(&mut self, live_refs_hint: usize) {
        if self.refs.len() < 4 * live_refs_hint.max(1024) {
            return;
        }
        let mut fresh = Vec::with_capacity(self.refs.len() / 2);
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
}

pub(crate) fn simplify(
    mesh: &Mesh,
    count: Option<usize>,
    options: &Options,
    progress: &mut Progress,
) -> Result<Simplified> {
    let n_in = mesh.triangles().len();
    let nv = mesh.positions().len();
    let diag = mesh.bbox().diagonal();
    let target = count.unwrap_or(0);
    let max_error = options.target.max_error.map(|e| e * diag);

    let tris: Vec<[u32; 3]> = mesh.triangles().to_vec();
    let alive: Vec<bool> = tris.iter().map(|t| !has_repeat(t)).collect();
    let live = alive.iter().filter(|&&a| a).count();
    let finish = |out: Mesh, reason: &str, collapses: usize, max_err: f64| Simplified {
        method: Method::Qem,
        triangles_in: n_in,
        triangles_out: out.triangles().len(),
        vertices_out: out.positions().len(),
        mesh: out,
        collapses,
        stop: reason.to_string(),
        max_error_estimate: if diag > 0.0 { max_err / diag } else { 0.0 },
        stages: Vec::new(),
    };
    if count.is_some_and(|c| c >= live) && options.target.max_error.is_none() {
        return Ok(finish(compact(mesh, mesh.positions(), &tris, &alive), stop::AT_OR_ABOVE_INPUT, 0, 0.0));
    }
    progress.report("quadrics", 0.0)?;

    // Per-vertex triangle lists (CSR, as the start of `refs`).
    let mut count_v = vec![0u32; nv];
    for (t, tri) in tris.iter().enumerate() {
        if alive[t] {
            for &v in tri {
                count_v[v as usize] += 1;
            }
        }
    }
    let mut start = vec![0u32; nv];
    let mut acc = 0u32;
    for v in 0..nv {
        start[v] = acc;
        acc += count_v[v];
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

    // Quadrics, vertex classes.
    let pos: Vec<DVec3> = mesh.positions().iter().map(|p| p.as_dvec3()).collect();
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
    let parts = mesh.triangle_parts();
    let mut border_edges = vec![0u8; nv];
    let mut fixed = vec![false; nv];
    // Parts meeting at a vertex without sharing an edge there: fixed.
    let mut vpart = vec![u32::MAX; nv];
    for (t, tri) in tris.iter().enumerate() {
        if alive[t] {
            for &v in tri {
                let p = &mut vpart[v as usize];
                if *p == u32::MAX {
                    *p = parts[t];
                } else if *p != parts[t] {
                    *p = u32::MAX - 1;
                }
            }
        }
    }
    let edges = edge_table(&tris, |t| alive[t]);
    let mut unique: Vec<(u32, u32)> = Vec::with_capacity(edges.len() / 2 + 8);
    let mut i = 0;
    while i < edges.len() {
        let mut j = i;
        while j < edges.len() && edges[j].0 == edges[i].0 {
            j += 1;
        }
        let key = edges[i].0;
        let (a, b) = ((key >> 32) as u32, key as u32);
        unique.push((a, b));
        let first_part = parts[edges[i].1 as usize];
        let border = match j - i {
            1 => true,
            2 => parts[edges[i + 1].1 as usize] != first_part,
            _ => {
                fixed[a as usize] = true;
                fixed[b as usize] = true;
                false
            }
        };
        if border {
            for e in &edges[i..j] {
                let t = e.1 as usize;
                let c = tris[t].map(|v| pos[v as usize]);
                let n = cross(c[0], c[1], c[2]);
                let (pa, pb) = (pos[a as usize], pos[b as usize]);
                let dir = pb - pa;
                let m = dir.cross(n).normalize_or_zero();
                if m != DVec3::ZERO {
                    let w = BORDER_WEIGHT * dir.length_squared();
                    let q = Quadric::plane(m, -m.dot(pa), w, w);
                    quad[a as usize].add(&q);
                    quad[b as usize].add(&q);
                }
            }
            border_edges[a as usize] = border_edges[a as usize].saturating_add(1);
            border_edges[b as usize] = border_edges[b as usize].saturating_add(1);
        }
        i = j;
    }
    drop(edges);
    let class: Vec<u8> = (0..nv)
        .map(|v| {
            let multi_part = vpart[v] == u32::MAX - 1;
            if fixed[v] {
                FIXED
            } else if border_edges[v] == 0 {
                if multi_part {
                    FIXED
                } else {
                    FREE
                }
            } else if border_edges[v] == 2 && !options.lock_border {
                BORDER
            } else {
                FIXED
            }
        })
        .collect();

    let cos_limit = options.max_normal_change_deg.to_radians().cos().min(1.0 - 1e-9);
    let mut st = State {
        pos,
        quad,
        class,
        tris,
        part: parts.to_vec(),
        alive,
        start,
        count: count_v,
        mark: vec![0; nv],
        refs,
        stamp: 0,
        live,
        cos_limit,
    };
    let initial_refs = st.refs.len();

    progress.report("edge heap", 0.0)?;
    // Each edge's cost once, into both ends' rings.
    let mut degree = vec![0u32; nv];
    for &(a, b) in &unique {
        degree[a as usize] += 1;
        degree[b as usize] += 1;
    }
    let mut rings = Rings { meta: vec![Slot::default(); nv], items: Vec::new(), initial: 0 };
    let mut acc = 0u32;
    for v in 0..nv {
        rings.meta[v].start = acc;
        rings.meta[v].cap = if degree[v] == 0 { 0 } else { degree[v] + RING_SLACK };
        acc += rings.meta[v].cap;
    }
    rings.items = vec![(NONE, 0.0); acc as usize];
    rings.items.reserve(acc as usize / 2);
    rings.initial = acc as usize;
    drop(degree);
    for &(a, b) in &unique {
        let c = st.edge_cost(a, b);
        for (x, y) in [(a, b), (b, a)] {
            let i = (rings.meta[x as usize].start + rings.meta[x as usize].len) as usize;
            rings.items[i] = (y, c);
            rings.meta[x as usize].len += 1;
        }
    }
    drop(unique);
    // Per vertex: its cheapest collapse's other end (`NONE`: none, and not in the heap) and
    // the floor below which its candidates failed the guards (`NONE`: no floor).
    const NO_FLOOR: (f32, u32) = (f32::INFINITY, NONE);
    let mut best_to = vec![NONE; nv];
    let mut floor = vec![NO_FLOOR; nv];
    let mut heap = VertexHeap::new(nv);
    let initial: Vec<(f32, u32)> = (0..nv as u32)
        .filter_map(|v| {
            let (c, w) = rings.best(v, NO_FLOOR)?;
            best_to[v as usize] = w;
            Some((c, v))
        })
        .collect();
    heap.build(initial);

    let mut collapses = 0usize;
    let mut max_err = 0.0f64;
    let mut skipped_for_error = false;
    let mut ring: Vec<(u32, f32)> = Vec::with_capacity(64);
    let span = (live.saturating_sub(target)).max(1) as f64;
    // Re-ranks v from its ring above `fl` (kept as v's floor).
    let rerank = |rings: &Rings, heap: &mut VertexHeap, best_to: &mut [u32], floor: &mut [(f32, u32)], v: u32, fl: (f32, u32)| {
        floor[v as usize] = fl;
        match rings.best(v, fl) {
            Some((c, w)) => {
                best_to[v as usize] = w;
                heap.set(v, c);
            }
            None => {
                best_to[v as usize] = NONE;
                heap.remove(v);
            }
        }
    };
    let reason = loop {
        if count.is_some() && st.live <= target {
            break stop::TARGET_REACHED;
        }
        let Some((cost, v)) = heap.peek() else {
            break if skipped_for_error { stop::MAX_ERROR_REACHED } else { stop::GUARDS };
        };
        let w = best_to[v as usize];
        if st.count[w as usize] == 0 {
            // An edge to a vertex that went without v being its survivor's neighbour.
            rings.remove(v, w);
            let fl = floor[v as usize];
            rerank(&rings, &mut heap, &mut best_to, &mut floor, v, fl);
            continue;
        }
        let Some(plan) = st.plan(v, w) else {
            rerank(&rings, &mut heap, &mut best_to, &mut floor, v, (cost, w));
            continue;
        };
        let q = st.quad[plan.keep as usize].sum(&st.quad[plan.remove as usize]);
        let err = if q.area > 0.0 { (plan.cost / q.area).sqrt() } else { 0.0 };
        if let Some(limit) = max_error {
            if err > limit {
                skipped_for_error = true;
                rerank(&rings, &mut heap, &mut best_to, &mut floor, v, (cost, w));
                continue;
            }
        }
        if !st.allowed(&plan) {
            rerank(&rings, &mut heap, &mut best_to, &mut floor, v, (cost, w));
            continue;
        }
        st.apply(&plan);
        collapses += 1;
        max_err = max_err.max(err);
        let (k, r) = (plan.keep, plan.remove);
        heap.remove(r);
        best_to[r as usize] = NONE;
        rings.meta[r as usize].len = 0;
        rings.meta[r as usize].cap = 0;
        // The survivor: every edge changed.
        ring.clear();
        st.best_of(k, NO_FLOOR, Some(&mut ring));
        rings.set(k, &ring);
        rerank(&rings, &mut heap, &mut best_to, &mut floor, k, NO_FLOOR);
        // Its neighbours: only their edge to k changed (their edge to r became it).
        for &(u, c) in &ring {
            let ui = u as usize;
            if !rings.merge(u, k, r, c) {
                // Not in its ring (cannot happen on a consistent ring): rebuild it.
                let mut fresh = Vec::new();
                st.best_of(u, NO_FLOOR, Some(&mut fresh));
                rings.set(u, &fresh);
            }
            let b = best_to[ui];
            if b == NONE || b == k || b == r || floor[ui].1 != NONE {
                rerank(&rings, &mut heap, &mut best_to, &mut floor, u, NO_FLOOR);
            } else if c.is_finite() && before((c, k), (heap.items[heap.at[ui] as usize].0, b)) {
                best_to[ui] = k;
                heap.set(u, c);
            }
        }
        if collapses.is_multiple_of(4096) {
            progress.report("collapsing", (live - st.live) as f64 / span)?;
            st.maybe_compact_refs(initial_refs);
            rings.maybe_compact();
        }
    };
    progress.report("compacting", 1.0)?;
    let pos: Vec<Vec3> = st.pos.iter().map(|p| p.as_vec3()).collect();
    Ok(finish(compact(mesh, &pos, &st.tris, &st.alive), reason, collapses, max_err))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quadric_of_planes_is_zero_on_them_and_grows_off_them() {
        let q = Quadric::plane(DVec3::Z, -1.0, 2.0, 2.0);
        assert_eq!(q.eval(DVec3::new(5.0, -3.0, 1.0)), 0.0);
        assert!((q.eval(DVec3::new(0.0, 0.0, 3.0)) - 8.0).abs() < 1e-12);
    }

    #[test]
    fn placement_finds_the_corner_of_three_planes() {
        let mut q = Quadric::plane(DVec3::X, -1.0, 1.0, 1.0);
        q.add(&Quadric::plane(DVec3::Y, -2.0, 1.0, 1.0));
        q.add(&Quadric::plane(DVec3::Z, -3.0, 1.0, 1.0));
        let p = q.minimize(DVec3::ZERO, DVec3::splat(4.0));
        assert!((p - DVec3::new(1.0, 2.0, 3.0)).length() < 1e-2, "{p}");
    }

    #[test]
    fn placement_on_one_plane_stays_near_the_midpoint() {
        let q = Quadric::plane(DVec3::Z, 0.0, 1.0, 1.0);
        let p = q.minimize(DVec3::new(0.0, 0.0, 0.0), DVec3::new(2.0, 0.0, 0.0));
        assert!((p - DVec3::new(1.0, 0.0, 0.0)).length() < 1e-9, "{p}");
    }

    #[test]
    fn empty_quadric_falls_back_to_the_midpoint() {
        let p = Quadric::default().minimize(DVec3::ZERO, DVec3::X);
        assert_eq!(p, DVec3::new(0.5, 0.0, 0.0));
    }

    #[test]
    fn vertex_heap_pops_in_cost_order_after_updates_and_removals() {
        // A deterministic shuffle of costs with repeats; half built at once, half set one by one,
        // then some moved up, some down and some removed.
        let n = 1000u32;
        let mut cost: Vec<f32> = (0..n).map(|i| ((i * 7919) % 613) as f32).collect();
        let mut h = VertexHeap::new(n as usize);
        h.build((0..n / 2).map(|v| (cost[v as usize], v)).collect());
        for v in n / 2..n {
            h.set(v, cost[v as usize]);
        }
        for v in (0..n).step_by(7) {
            cost[v as usize] = ((v * 31) % 97) as f32 - 50.0;
            h.set(v, cost[v as usize]);
        }
        let mut gone = vec![false; n as usize];
        for v in (3..n).step_by(11) {
            h.remove(v);
            h.remove(v);
            gone[v as usize] = true;
        }
        assert!(!h.contains(3) && h.contains(0));
        let mut want: Vec<f32> = (0..n as usize).filter(|&v| !gone[v]).map(|v| cost[v]).collect();
        want.sort_by(f32::total_cmp);
        let mut popped = Vec::new();
        while let Some((c, v)) = h.peek() {
            assert_eq!(c, cost[v as usize]);
            popped.push(c);
            h.remove(v);
        }
        assert_eq!(popped, want);
    }
}
