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
//! - Order: batched passes (`batched.rs`: plan every edge, sort, collapse the cheapest ones
//!   whose endpoints the pass has not touched) down to `HEAP_BELOW` × the count target, then
//!   the exact heap for the last collapses, where the order matters most.
//! - A 4-ary heap of edges with lazy invalidation: an entry carries the sum of both vertices'
//!   version stamps; a collapse bumps both stamps and pushes the survivor's edges anew; stale
//!   entries are purged when they outnumber the live edges several times over.
//! - Flat arrays throughout: per-vertex triangle lists live in one `refs` array (a vertex's
//!   merged list is appended at its end), marks are stamped, not cleared: no allocation per
//!   collapse beyond the amortised growth of `refs` and the heap.

use super::batched;
use super::collapse::{compact, cross, has_repeat};
use super::{stop, Method, Options, Simplified, StopReason};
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
            q: [
                a * a * w,
                a * b * w,
                a * c * w,
                a * d * w,
                b * b * w,
                b * c * w,
                b * d * w,
                c * c * w,
                c * d * w,
                d * d * w,
            ],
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

/// A heap entry, 16 bytes (the heap is the hot, cache-missing structure): smallest cost
/// first. `stamp` is the sum of both vertices' versions when pushed: versions only grow, so
/// the entry is current exactly when the sum still matches.
#[derive(Clone, Copy, Debug)]
struct Entry {
    cost: f32,
    a: u32,
    b: u32,
    stamp: u32,
}

/// A 4-ary min-heap on `cost`: half the depth of a binary heap, and the four children of a
/// node are 64 contiguous bytes, so a pop misses the cache about half as often.
#[derive(Default)]
struct Heap {
    items: Vec<Entry>,
}

impl Heap {
    fn from(items: Vec<Entry>) -> Heap {
        let mut h = Heap { items };
        h.heapify();
        h
    }

    fn len(&self) -> usize {
        self.items.len()
    }

    fn heapify(&mut self) {
        let n = self.items.len();
        if n > 1 {
            for i in (0..=(n - 2) / 4).rev() {
                self.sift_down(i);
            }
        }
    }

    fn push(&mut self, e: Entry) {
        let mut i = self.items.len();
        self.items.push(e);
        while i > 0 {
            let p = (i - 1) / 4;
            if self.items[p].cost <= e.cost {
                break;
            }
            self.items[i] = self.items[p];
            i = p;
        }
        self.items[i] = e;
    }

    fn pop(&mut self) -> Option<Entry> {
        let last = self.items.pop()?;
        if self.items.is_empty() {
            return Some(last);
        }
        let top = std::mem::replace(&mut self.items[0], last);
        self.sift_down(0);
        Some(top)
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
            let mut mc = self.items[c].cost;
            for j in c + 1..(c + 4).min(n) {
                let cj = self.items[j].cost;
                if cj < mc {
                    m = j;
                    mc = cj;
                }
            }
            if mc >= e.cost {
                break;
            }
            self.items[i] = self.items[m];
            i = m;
        }
        self.items[i] = e;
    }

    fn retain(&mut self, keep: impl Fn(&Entry) -> bool) {
        self.items.retain(keep);
        self.heapify();
    }
}

/// What a collapse of an edge would do.
#[derive(Clone, Copy, Debug)]
pub(super) struct Plan {
    pub(super) keep: u32,
    pub(super) remove: u32,
    pub(super) pos: DVec3,
    pub(super) cost: f64,
}

fn round_f32(p: DVec3) -> DVec3 {
    p.as_vec3().as_dvec3()
}

pub(super) struct State {
    pub(super) pos: Vec<DVec3>,
    pub(super) quad: Vec<Quadric>,
    pub(super) class: Vec<u8>,
    pub(super) version: Vec<u32>,
    pub(super) tris: Vec<[u32; 3]>,
    pub(super) part: Vec<u32>,
    pub(super) alive: Vec<bool>,
    pub(super) start: Vec<u32>,
    pub(super) count: Vec<u32>,
    pub(super) refs: Vec<u32>,
    pub(super) mark: Vec<u32>,
    pub(super) stamp: u32,
    pub(super) live: usize,
    pub(super) cos_limit: f64,
}

impl State {
    pub(super) fn list(&self, v: u32) -> std::ops::Range<usize> {
        let s = self.start[v as usize] as usize;
        s..s + self.count[v as usize] as usize
    }

    pub(super) fn next_stamp(&mut self, n: u32) -> u32 {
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

    pub(super) fn plan(&self, a: u32, b: u32) -> Option<Plan> {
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

    fn entry(&self, a: u32, b: u32) -> Option<Entry> {
        self.plan(a, b).map(|p| Entry { cost: p.cost as f32, a, b, stamp: self.stamp_of(a, b) })
    }

    fn stamp_of(&self, a: u32, b: u32) -> u32 {
        self.version[a as usize].wrapping_add(self.version[b as usize])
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

    /// QEM's error estimate of a plan: sqrt(cost / the merged quadric's total weight).
    pub(super) fn error_of(&self, plan: &Plan) -> f64 {
        let area = self.quad[plan.keep as usize].area + self.quad[plan.remove as usize].area;
        if area > 0.0 {
            (plan.cost / area).sqrt()
        } else {
            0.0
        }
    }
}

/// The running totals of one simplification, shared by the batched passes and the heap.
pub(super) struct Run {
    pub(super) collapses: usize,
    pub(super) max_err: f64,
    /// Some collapse was passed over because its error exceeded `max_error`.
    pub(super) skipped_for_error: bool,
    /// Live triangles at the start (for progress).
    pub(super) live_in: usize,
}

pub(crate) fn simplify(
    mesh: &Mesh,
    count: Option<usize>,
    options: &Options,
    progress: &mut Progress,
) -> Result<Simplified> {
    simplify_with(mesh, count, options, progress, batched::HEAP_BELOW)
}

/// `simplify`, with batched passes (`batched.rs`) down to `heap_below` × the count target,
/// then the exact heap for the rest. `1.0`: passes all the way (the heap only finishes what a
/// stalled pass leaves); `f64::INFINITY`: the heap alone. No passes run when the target is
/// already that close; a max-error-only target runs the passes until they stall.
pub(super) fn simplify_with(
    mesh: &Mesh,
    count: Option<usize>,
    options: &Options,
    progress: &mut Progress,
    heap_below: f64,
) -> Result<Simplified> {
    let n_in = mesh.triangles().len();
    let nv = mesh.positions().len();
    let diag = mesh.bbox().diagonal();
    let target = count.unwrap_or(0);
    let max_error = options.target.max_error.map(|e| e * diag);

    let tris: Vec<[u32; 3]> = mesh.triangles().to_vec();
    let alive: Vec<bool> = tris.iter().map(|t| !has_repeat(t)).collect();
    let live = alive.iter().filter(|&&a| a).count();
    let finish = |out: Mesh, reason: StopReason, collapses: usize, max_err: f64| Simplified {
        method: Method::Qem,
        triangles_in: n_in,
        triangles_out: out.triangles().len(),
        vertices_out: out.positions().len(),
        mesh: out,
        collapses,
        stop: reason,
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
    // Every edge once, from its lower endpoint `a`: the (b, triangle) pairs of `a`'s list, sorted,
    // make each run of equal `b` one edge, its triangles in index order.
    let mut local: Vec<(u32, u32)> = Vec::with_capacity(64);
    for a in 0..nv as u32 {
        local.clear();
        let s = start[a as usize] as usize;
        for &t in &refs[s..s + count_v[a as usize] as usize] {
            for b in tris[t as usize] {
                if b > a {
                    local.push((b, t));
                }
            }
        }
        local.sort_unstable();
        let mut i = 0;
        while i < local.len() {
            let b = local[i].0;
            let mut j = i;
            while j < local.len() && local[j].0 == b {
                j += 1;
            }
            let first_part = parts[local[i].1 as usize];
            let border = match j - i {
                1 => true,
                2 => parts[local[i + 1].1 as usize] != first_part,
                _ => {
                    fixed[a as usize] = true;
                    fixed[b as usize] = true;
                    false
                }
            };
            if border {
                for &(_, t) in &local[i..j] {
                    let c = tris[t as usize].map(|v| pos[v as usize]);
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
    }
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
        version: vec![0; nv],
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
    let mut run = Run { collapses: 0, max_err: 0.0, skipped_for_error: false, live_in: live };
    if heap_below.is_finite() && count.is_none_or(|_| (target as f64 * heap_below) < live as f64) {
        // Batched passes down to HEAP_BELOW × the count target (or until they stall), then
        // the exact heap for the rest.
        let switch = count.map_or(0, |_| (target as f64 * heap_below) as usize);
        batched::passes(&mut st, switch, target, max_error, progress, &mut run)?;
    }
    let reason = heap_phase(&mut st, count.map(|_| target), max_error, progress, &mut run)?;
    progress.report("compacting", 1.0)?;
    let pos: Vec<Vec3> = st.pos.iter().map(|p| p.as_vec3()).collect();
    Ok(finish(compact(mesh, &pos, &st.tris, &st.alive), reason, run.collapses, run.max_err))
}

/// The exact, one-collapse-at-a-time loop: a heap of every live edge, cheapest first, with lazy
/// invalidation. Runs until `target` live triangles (if any), the guards or `max_error` stop it.
fn heap_phase(
    st: &mut State,
    target: Option<usize>,
    max_error: Option<f64>,
    progress: &mut Progress,
    run: &mut Run,
) -> Result<StopReason> {
    if target.is_some_and(|t| st.live <= t) {
        return Ok(stop::TARGET_REACHED);
    }
    st.compact_refs();
    let initial_refs = st.refs.len();
    progress.report("edge heap", 0.0)?;
    let mut entries: Vec<Entry> = Vec::with_capacity(initial_refs / 2 + 8);
    for v in 0..st.start.len() as u32 {
        if st.count[v as usize] == 0 {
            continue;
        }
        let s = st.next_stamp(1);
        for i in st.list(v) {
            let t = st.refs[i] as usize;
            for u in st.tris[t] {
                if u > v && st.mark[u as usize] != s {
                    st.mark[u as usize] = s;
                    if let Some(e) = st.entry(v, u) {
                        entries.push(e);
                    }
                }
            }
        }
    }
    let mut heap = Heap::from(entries);
    let mut skipped_for_error = run.skipped_for_error;
    let mut neighbours: Vec<u32> = Vec::with_capacity(64);
    let target_n = target.unwrap_or(0);
    let span = (run.live_in.saturating_sub(target_n)).max(1) as f64;
    let mut local = 0usize;
    let reason = loop {
        if target.is_some() && st.live <= target_n {
            break stop::TARGET_REACHED;
        }
        let Some(e) = heap.pop() else {
            break if skipped_for_error { stop::MAX_ERROR_REACHED } else { stop::GUARDS };
        };
        if st.stamp_of(e.a, e.b) != e.stamp {
            continue;
        }
        if st.count[e.a as usize] == 0 || st.count[e.b as usize] == 0 {
            continue;
        }
        let Some(plan) = st.plan(e.a, e.b) else { continue };
        let err = st.error_of(&plan);
        if let Some(limit) = max_error {
            if err > limit {
                skipped_for_error = true;
                continue;
            }
        }
        if !st.allowed(&plan) {
            continue;
        }
        st.apply(&plan);
        run.collapses += 1;
        local += 1;
        run.max_err = run.max_err.max(err);
        // Push the survivor's edges anew.
        let k = plan.keep;
        let s = st.next_stamp(1);
        neighbours.clear();
        for i in st.list(k) {
            let t = st.refs[i] as usize;
            for v in st.tris[t] {
                if v != k && st.mark[v as usize] != s {
                    st.mark[v as usize] = s;
                    neighbours.push(v);
                }
            }
        }
        for &v in &neighbours {
            if let Some(e) = st.entry(k, v) {
                heap.push(e);
            }
        }
        if local.is_multiple_of(4096) {
            progress.report("collapsing", (run.live_in - st.live) as f64 / span)?;
            st.maybe_compact_refs(initial_refs);
        }
        // Drop stale entries when they outnumber the live edges (about 1.5 per triangle):
        // a smaller heap misses the cache less.
        if heap.len() > 6 * st.live + 4096 {
            heap.retain(|e| st.stamp_of(e.a, e.b) == e.stamp);
        }
    };
    run.skipped_for_error = skipped_for_error;
    Ok(reason)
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

    /// A closed torus of `nu`×`nv` quads with deterministic radial noise.
    fn bumpy_torus(nu: u32, nv: u32) -> Mesh {
        let mut p = Vec::new();
        let mut seed = 12345u64;
        for i in 0..nu {
            for j in 0..nv {
                seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
                let noise = ((seed >> 40) as f32 / (1u64 << 24) as f32 - 0.5) * 0.05;
                let (u, v) =
                    (i as f32 / nu as f32 * std::f32::consts::TAU, j as f32 / nv as f32 * std::f32::consts::TAU);
                let r = 1.0 + noise + 0.2 * (3.0 * u).sin();
                p.push(Vec3::new((3.0 + r * v.cos()) * u.cos(), (3.0 + r * v.cos()) * u.sin(), r * v.sin()));
            }
        }
        let id = |i: u32, j: u32| (i % nu) * nv + (j % nv);
        let mut t = Vec::new();
        for i in 0..nu {
            for j in 0..nv {
                t.push([id(i, j), id(i + 1, j), id(i + 1, j + 1)]);
                t.push([id(i, j), id(i + 1, j + 1), id(i, j + 1)]);
            }
        }
        let n = t.len();
        Mesh::new(p, t, vec![0; n], vec![crate::mesh::Part { name: None, color: None }]).unwrap()
    }

    fn run_with(m: &Mesh, ratio: f64, heap_below: f64) -> Simplified {
        let o =
            Options { target: super::super::Target { ratio: Some(ratio), ..Default::default() }, ..Options::default() };
        let count = Some((ratio * m.triangles().len() as f64).round() as usize);
        simplify_with(m, count, &o, &mut Progress::none(), heap_below).unwrap()
    }

    fn euler(m: &Mesh) -> i64 {
        let mut edges: Vec<(u32, u32)> = m
            .triangles()
            .iter()
            .flat_map(|t| [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])])
            .map(|(a, b)| (a.min(b), a.max(b)))
            .collect();
        edges.sort_unstable();
        let closed = edges.chunks(2).all(|c| c.len() == 2 && c[0] == c[1]);
        assert!(closed, "every edge has exactly two triangles");
        edges.dedup();
        m.positions().len() as i64 - edges.len() as i64 + m.triangles().len() as i64
    }

    #[test]
    fn batched_passes_alone_reach_the_target_and_keep_the_torus() {
        let m = bumpy_torus(120, 60);
        for ratio in [0.2, 0.05, 0.01] {
            let want = (ratio * m.triangles().len() as f64).round() as usize;
            let r = run_with(&m, ratio, 1.0);
            assert_eq!(r.stop, stop::TARGET_REACHED);
            assert!(
                r.triangles_out <= want && r.triangles_out + (want / 100).max(2) >= want,
                "{} for {want}",
                r.triangles_out
            );
            assert!(r.mesh.triangles().iter().all(|t| !has_repeat(t)));
            assert_eq!(euler(&r.mesh), 0, "genus 1 kept at {ratio}");
            // Deterministic.
            let again = run_with(&m, ratio, 1.0);
            assert_eq!(r.mesh.triangles(), again.mesh.triangles());
            assert_eq!(r.mesh.positions(), again.mesh.positions());
        }
    }

    #[test]
    fn hybrid_error_stays_close_to_the_exact_heap() {
        let m = bumpy_torus(120, 60);
        for ratio in [0.1, 0.02] {
            let heap = run_with(&m, ratio, f64::INFINITY);
            let hybrid = run_with(&m, ratio, batched::HEAP_BELOW);
            let batched = run_with(&m, ratio, 1.0);
            assert_eq!(hybrid.triangles_out, heap.triangles_out);
            assert_eq!(euler(&hybrid.mesh), 0);
            for (name, r) in [("hybrid", &hybrid), ("batched", &batched)] {
                assert!(
                    r.max_error_estimate <= 1.5 * heap.max_error_estimate,
                    "{name} at {ratio}: {} vs the heap's {}",
                    r.max_error_estimate,
                    heap.max_error_estimate
                );
            }
        }
    }

    #[test]
    fn heap_pops_in_cost_order() {
        // A deterministic shuffle of 0..1000 with repeats, pushed and heapified.
        let costs: Vec<f32> = (0..1000u32).map(|i| ((i * 7919) % 613) as f32).collect();
        let mut h = Heap::from(costs[..500].iter().map(|&c| Entry { cost: c, a: 0, b: 0, stamp: 0 }).collect());
        for &c in &costs[500..] {
            h.push(Entry { cost: c, a: 0, b: 0, stamp: 0 });
        }
        let mut sorted = costs.clone();
        sorted.sort_by(f32::total_cmp);
        let popped: Vec<f32> = std::iter::from_fn(|| h.pop().map(|e| e.cost)).collect();
        assert_eq!(popped, sorted);
        h.push(Entry { cost: 1.0, a: 1, b: 0, stamp: 0 });
        h.push(Entry { cost: 2.0, a: 2, b: 0, stamp: 0 });
        h.retain(|e| e.a == 2);
        assert_eq!(h.len(), 1);
        assert_eq!(h.pop().unwrap().a, 2);
    }
}
