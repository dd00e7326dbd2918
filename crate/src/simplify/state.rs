//! The mesh as the QEM strategies see it while they collapse edges: built once, changed only
//! through [`State::try_collapse`], read through the plans.
//!
//! - Coordinates: the bbox centre moved to the origin and the longest side scaled to about 1 (by
//!   a power of two). Quadric costs then stay far from f32's range whatever the model's units
//!   (a model at 1e9 scale ordered its costs as infinities once), and a model far from the
//!   origin keeps its digits. The output keeps each unmoved vertex's input position bit for bit
//!   and gives each placed one the f32 nearest its placement in model units.
//! - Quadrics (`quadric.rs`), each triangle's plane weighted by its area. Boundary edges (one
//!   triangle) and part-border edges (two triangles of different parts) add a penalty plane
//!   through the edge, perpendicular to its triangle, weighted by `BORDER_WEIGHT`·|edge|².
//!   The reported error divides a cost by the total weight (area plus penalty weights): a
//!   weighted RMS distance to the merged planes.
//! - Vertex classes: *free* (interior of one part), *border* (on exactly two boundary or
//!   part-border edges and nothing else), *fixed* (border corners, vertices on non-manifold
//!   edges, vertices where parts meet at a point, every border vertex with `lock_border`, and
//!   the vertices the caller locks). A free vertex may go into anything; a border vertex only
//!   into a border or fixed neighbour along a border edge (so borders and part borders keep
//!   their shape and parts never merge); a fixed vertex never moves or goes; a collapse into a
//!   border/fixed vertex keeps its position.
//! - Placement: the quadric's regularised minimiser, snapped to the output's f32 grid before
//!   any guard looks at it, so the guards hold for the output exactly.
//! - Guards ([`State::try_collapse`]): the link condition (the common neighbours of the two
//!   vertices are exactly the edge's opposite vertices: no edge gets a third triangle), no
//!   triangle turns more than `max_normal_change_deg` (so none flips), no new triangle has
//!   (near) zero area, no duplicate triangle, no component vanishes.
//! - Flat arrays throughout: per-vertex triangle lists live in one `refs` array (a vertex's
//!   merged list is appended at its end), marks are stamped, not cleared: no allocation per
//!   collapse beyond the amortised growth of `refs`.
//! - Internal order: vertices along a Morton curve, triangles by their lowest vertex (see
//!   [`Renumbering`]); invisible outside.

use super::collapse::{compact, cross, has_repeat, radix_sort_high};
use super::attribute_cost::AttributeCost;
use super::quadric::Quadric;
use crate::mesh::{Aabb, Mesh};
use glam::{DVec3, Vec3};

/// Penalty-plane weight for boundary and part-border edges (times |edge|²).
const BORDER_WEIGHT: f64 = 10.0;

pub(super) const FREE: u8 = 0;
pub(super) const BORDER: u8 = 1;
pub(super) const FIXED: u8 = 2;

/// What a collapse of an edge would do: `remove` goes into `keep`, which moves to `pos`
/// (normalised coordinates).
#[derive(Clone, Copy, Debug)]
pub(super) struct Plan {
    pub(super) keep: u32,
    pub(super) remove: u32,
    pub(super) pos: DVec3,
    pub(super) cost: f64,
    /// The merged quadric's total weight (area and border penalties).
    pub(super) weight: f64,
    /// The part of `cost` that is attribute error (`attribute_cost.rs`): it orders, it is
    /// no distance.
    pub(super) attr: f64,
}

impl Plan {
    /// QEM's error estimate in normalised units: sqrt(cost / weight), a weighted RMS distance
    /// to the merged planes. Computed on demand: far fewer plans are applied than made.
    pub(super) fn err(&self) -> f64 {
        // (A batched plan's cost is rounded to f32: never below its attribute part.)
        let geometric = self.cost - self.attr;
        if self.weight > 0.0 && geometric > 0.0 {
            (geometric / self.weight).sqrt()
        } else {
            0.0
        }
    }
}

/// A live triangle of a vertex's list, with its corners (the guards and the collapse read
/// each list once).
type Corner = (u32, [u32; 3]);

/// Model units ↔ the state's coordinates: `(p − centre) · scale`, `scale` a power of two.
#[derive(Clone, Copy, Debug)]
pub(super) struct Frame {
    centre: DVec3,
    scale: f64,
}

impl Frame {
    fn of(bbox: &Aabb) -> Frame {
        if bbox.is_empty() {
            return Frame { centre: DVec3::ZERO, scale: 1.0 };
        }
        let half = (bbox.max.as_dvec3() - bbox.min.as_dvec3()).max_element() * 0.5;
        let scale = if half > 0.0 { (-half.log2().ceil()).exp2() } else { 1.0 };
        Frame { centre: bbox.center(), scale }
    }

    pub(super) fn inward(&self, p: Vec3) -> DVec3 {
        (p.as_dvec3() - self.centre) * self.scale
    }

    pub(super) fn outward(&self, x: DVec3) -> Vec3 {
        (x / self.scale + self.centre).as_vec3()
    }

    /// A length in model units, in the state's.
    pub(super) fn length_in(&self, l: f64) -> f64 {
        l * self.scale
    }
}

/// One collapse as applied, for a replay: `remove` into `keep`, which moved to `out` (model
/// units), with its error estimate (the state's units).
#[derive(Clone, Copy, Debug)]
pub(super) struct Logged {
    pub(super) keep: u32,
    pub(super) remove: u32,
    pub(super) out: Vec3,
    pub(super) err: f32,
}

#[derive(Clone)]
pub(super) struct State {
    /// Positions, normalised; each the image of `out`'s f32 position.
    pos: Vec<DVec3>,
    /// Positions in model units, as the output will have them.
    out: Vec<Vec3>,
    quad: Vec<Quadric>,
    class: Vec<u8>,
    /// Bumped by every collapse that moves or removes the vertex (the heap's staleness test).
    pub(super) version: Vec<u32>,
    tris: Vec<[u32; 3]>,
    part: Vec<u32>,
    alive: Vec<bool>,
    start: Vec<u32>,
    /// Entries of the vertex's list in `refs` (dead triangles included until compaction);
    /// 0 once the vertex is gone.
    count: Vec<u32>,
    refs: Vec<u32>,
    /// Live entries of `refs` when it was last compacted.
    compacted_refs: usize,
    mark: Vec<u32>,
    stamp: u32,
    /// Live triangles.
    pub(super) live: usize,
    cos_limit: f64,
    pub(super) frame: Frame,
    order: Renumbering,
    /// Scratch for [`State::try_collapse`]: the live triangles of keep and remove.
    keep_tris: Vec<Corner>,
    remove_tris: Vec<Corner>,
    /// Every collapse applied, in order, when asked for (`bound.rs` replays prefixes of it).
    pub(super) log: Option<Vec<Logged>>,
    /// The vertex each removed vertex went into (itself while live): with [`State::root`],
    /// which output vertex an input vertex became (`relax.rs`).
    parent: Vec<u32>,
    /// Attribute error added to every plan's cost (`attribute_cost.rs`); `None`: positions only.
    attr: Option<AttributeCost<f64>>,
}

impl State {
    /// The state of `mesh` (whose bbox is `bbox`) before any collapse: lists, quadrics,
    /// classes. `locked` are vertex ids of `mesh` that must neither move nor go.
    pub(super) fn new(
        mesh: &Mesh,
        bbox: &Aabb,
        lock_border: bool,
        locked: &[u32],
        region: Option<&[u32]>,
        max_normal_change_deg: f64,
    ) -> State {
        let nv = mesh.positions().len();
        let frame = Frame::of(bbox);
        let order = Renumbering::spatial(mesh, bbox);
        let tris: Vec<[u32; 3]> = order
            .tri_orig
            .iter()
            .map(|&t| mesh.triangles()[t as usize].map(|v| order.vertex_new[v as usize]))
            .collect();
        // Borders are kept between regions: the parts, or finer ones (`attributes::regions`).
        let region = region.unwrap_or(mesh.triangle_parts());
        let part: Vec<u32> = order.tri_orig.iter().map(|&t| region[t as usize]).collect();
        let alive: Vec<bool> = tris.iter().map(|t| !has_repeat(t)).collect();
        let live = alive.iter().filter(|&&a| a).count();

        let (start, count, refs) = vertex_lists(&tris, &alive, nv);
        let out: Vec<Vec3> = order.vertex_old.iter().map(|&v| mesh.positions()[v as usize]).collect();
        let pos: Vec<DVec3> = out.iter().map(|&p| frame.inward(p)).collect();
        let quad = face_quadrics(&pos, &tris, &alive);
        let cos_limit = max_normal_change_deg.to_radians().cos().min(1.0 - 1e-9);
        let compacted_refs = refs.len();
        let mut st = State {
            pos,
            out,
            quad,
            class: vec![FREE; nv],
            version: vec![0; nv],
            tris,
            part,
            alive,
            start,
            count,
            refs,
            compacted_refs,
            mark: vec![0; nv],
            stamp: 0,
            live,
            cos_limit,
            frame,
            order,
            keep_tris: Vec::with_capacity(32),
            remove_tris: Vec::with_capacity(32),
            log: None,
            parent: (0..nv as u32).collect(),
            attr: None,
        };
        st.classify(lock_border);
        for &v in locked {
            if let Some(&new) = st.order.vertex_new.get(v as usize) {
                st.class[new as usize] = FIXED;
            }
        }
        st
    }

    /// Vertex classes (see the module comment) and the border penalty planes: each vertex
    /// tallies, for every neighbour, the live triangles they share (one: a boundary edge; two
    /// of different parts: a part border; three or more: non-manifold).
    #[inline(never)]
    fn classify(&mut self, lock_border: bool) {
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

    fn list(&self, v: u32) -> std::ops::Range<usize> {
        let s = self.start[v as usize] as usize;
        s..s + self.count[v as usize] as usize
    }

    /// Vertices of the vertex array (live or gone).
    pub(super) fn vertices(&self) -> u32 {
        self.pos.len() as u32
    }

    /// Whether `v` is still in the mesh.
    pub(super) fn is_live(&self, v: u32) -> bool {
        self.count[v as usize] != 0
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

    /// The neighbours `u` of `v` over its live triangles that `keep(u)` accepts, each once, in
    /// the order its list meets them. This is the one loop that enumerates edges: with `u < v`
    /// as `v` runs over all vertices, every edge once (the first batched pass, the heap), from
    /// its higher end, so walking `v` upwards the lower neighbours' quadrics and triangles were
    /// just visited and are still in the cache (in the spatial order, neighbours are close by);
    /// around a changed vertex, the edges to plan anew.
    pub(super) fn neighbours_where(&mut self, v: u32, out: &mut Vec<u32>, keep: impl Fn(u32) -> bool) {
        out.clear();
        if self.count[v as usize] == 0 {
            return;
        }
        let s = self.next_stamp(1);
        self.mark[v as usize] = s;
        let (refs, tris, alive, mark) = (&self.refs, &self.tris, &self.alive, &mut self.mark);
        for &t in &refs[self.start[v as usize] as usize..][..self.count[v as usize] as usize] {
            if !alive[t as usize] {
                continue;
            }
            for u in tris[t as usize] {
                if mark[u as usize] != s {
                    mark[u as usize] = s;
                    if keep(u) {
                        out.push(u);
                    }
                }
            }
        }
    }

    /// Whether the edge `a`–`b` is a boundary or part-border edge.
    fn is_border_edge(&self, a: u32, b: u32) -> bool {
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

    /// The collapse of edge `a`–`b` the classes allow, with its placement and cost, and whether
    /// keep moves (is placed) in it; `None` if they allow none.
    #[inline]
    pub(super) fn plan(&self, a: u32, b: u32) -> Option<(Plan, bool)> {
        let (ca, cb) = (self.class[a as usize], self.class[b as usize]);
        if ca == FREE && cb == FREE {
            return Some((self.plan_as(a, b, true), true));
        }
        self.plan_constrained(a, b, ca, cb)
    }


    #[inline]
    pub(super) fn plan_as(&self, keep: u32, remove: u32, placed: bool) -> Plan {
        let q = self.quad[keep as usize].sum(&self.quad[remove as usize]);
        let pos = if placed {
            q.minimize(self.pos[keep as usize], self.pos[remove as usize])
        } else {
            self.pos[keep as usize]
        };
        let (mut cost, mut attr) = (q.eval(pos), 0.0);
        if let Some(a) = &self.attr {
            attr = a.merged_error(keep, remove, pos.to_array());
            cost += attr;
        }
        Plan { keep, remove, pos, cost, weight: q.area, attr }
    }

    /// Weighs `mesh`'s UVs and normals into every later plan's cost (before any collapse).
    pub(super) fn weigh_attributes(&mut self, mesh: &Mesh, weights: &super::AttributeWeights) {
        let pos = &self.pos;
        self.attr = AttributeCost::build(mesh, weights, pos.len(), &self.tris, &self.order.tri_orig, &self.part, |v| {
            pos[v as usize]
        });
    }

    /// [`State::plan`] when a border or fixed vertex is involved.
    #[inline(never)]
    fn plan_constrained(&self, a: u32, b: u32, ca: u8, cb: u8) -> Option<(Plan, bool)> {
        let (keep, remove, placed) = match (ca, cb) {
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
        Some((self.plan_as(keep, remove, placed), placed))
    }

    /// The plan with its placement snapped to the output's f32 grid (model units), in the
    /// state's coordinates; an unmoved keep stays exactly where it is.
    pub(super) fn snapped(&self, plan: &Plan) -> (Plan, Vec3) {
        let k = plan.keep as usize;
        if plan.pos == self.pos[k] {
            return (*plan, self.out[k]);
        }
        let out = self.frame.outward(plan.pos);
        (Plan { pos: self.frame.inward(out), ..*plan }, out)
    }

    /// May triangle `tri` have its vertex `v` moved to `p`?
    #[inline]
    fn move_ok(&self, tri: [u32; 3], v: u32, p: DVec3) -> bool {
        // The other two corners in the triangle's cyclic order: [v, a, b] keeps its normal.
        let (a, b) = if tri[0] == v {
            (tri[1], tri[2])
        } else if tri[1] == v {
            (tri[2], tri[0])
        } else {
            (tri[0], tri[1])
        };
        let (a, b, o) = (self.pos[a as usize], self.pos[b as usize], self.pos[v as usize]);
        let (pa, pb) = (a - p, b - p);
        let n_new = pa.cross(pb);
        let n_old = (a - o).cross(b - o);
        let nn = n_new.length_squared();
        // Comparisons, not `f64::max` (a libm call in WASM).
        let (la, lb, lab) = (pa.length_squared(), pb.length_squared(), (b - a).length_squared());
        let l = if la > lb { la } else { lb };
        let longest = if l > lab { l } else { lab };
        // Zero (or f32-noise) area: |n| = |e1||e2| sin θ, demand sin θ above 1e-6.
        if nn.is_nan() || nn <= 1e-12 * longest * longest {
            return false;
        }
        let no = n_old.length_squared();
        if no == 0.0 {
            return true;
        }
        // n_old·n_new ≥ cos·|n_old||n_new|, squared (no root; cos > 0 below 90°).
        let d = n_old.dot(n_new);
        let c2 = self.cos_limit * self.cos_limit * no * nn;
        if self.cos_limit >= 0.0 {
            d >= 0.0 && d * d >= c2
        } else {
            d >= 0.0 || d * d <= c2
        }
    }

    /// The live triangles of `v`'s list.
    fn gather(&self, v: u32, out: &mut Vec<Corner>) {
        out.clear();
        let (tris, alive) = (&self.tris[..], &self.alive[..]);
        for &t in &self.refs[self.list(v)] {
            if alive[t as usize] {
                out.push((t, tris[t as usize]));
            }
        }
    }

    /// Collapses `plan.remove` into `plan.keep` at `plan.pos` (snapped to the output grid
    /// first) if every guard allows it.
    pub(super) fn try_collapse(&mut self, plan: &Plan) -> bool {
        let (plan, out) = self.snapped(plan);
        let mut kt = std::mem::take(&mut self.keep_tris);
        let mut rt = std::mem::take(&mut self.remove_tris);
        self.gather(plan.keep, &mut kt);
        self.gather(plan.remove, &mut rt);
        let ok = self.allowed(&plan, &kt, &rt);
        if ok {
            self.apply(&plan, out, &kt, &rt);
            if let Some(log) = &mut self.log {
                log.push(Logged { keep: plan.keep, remove: plan.remove, out, err: plan.err() as f32 });
            }
        }
        self.keep_tris = kt;
        self.remove_tris = rt;
        ok
    }

    /// Applies a collapse this state's log recorded (on a state where the same collapses led up
    /// to it): the guards held then, on the same mesh, so they are not checked again.
    pub(super) fn replay(&mut self, c: &Logged) {
        let plan = Plan { keep: c.keep, remove: c.remove, pos: self.frame.inward(c.out), cost: 0.0, weight: 0.0, attr: 0.0 };
        let mut kt = std::mem::take(&mut self.keep_tris);
        let mut rt = std::mem::take(&mut self.remove_tris);
        self.gather(plan.keep, &mut kt);
        self.gather(plan.remove, &mut rt);
        self.apply(&plan, c.out, &kt, &rt);
        self.keep_tris = kt;
        self.remove_tris = rt;
    }

    /// All the guards (see the module comment); `kt` and `rt` are the live triangles of keep
    /// and remove.
    fn allowed(&mut self, plan: &Plan, kt: &[Corner], rt: &[Corner]) -> bool {
        let (k, r) = (plan.keep, plan.remove);
        let s = self.next_stamp(3);
        let mark = &mut self.mark[..];
        // Neighbours of r.
        for (_, tri) in rt {
            for &v in tri {
                mark[v as usize] = s;
            }
        }
        // Common neighbours (other than k, r themselves).
        let mut common = 0;
        let mut shared = 0;
        for (_, tri) in kt {
            if tri.contains(&r) {
                shared += 1;
            }
            for &v in tri {
                if v != k && v != r && mark[v as usize] == s {
                    mark[v as usize] = s + 1;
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
        for (_, tri) in kt.iter().filter(|(_, tri)| tri.contains(&r)) {
            for &v in tri {
                if v != k && v != r && mark[v as usize] == s + 1 {
                    mark[v as usize] = s + 2;
                    if opposite < 2 {
                        opp[opposite] = v;
                    }
                    opposite += 1;
                }
            }
        }
        if common != opposite {
            return false;
        }
        // Nothing would be left of this piece of surface.
        if kt.len() + rt.len() - shared == shared {
            return false;
        }
        // Geometry of the triangles that move; and duplicates of [k, o1, o2] / [r, o1, o2].
        let has_opp_pair = |tri: &[u32; 3]| opposite == 2 && tri.contains(&opp[0]) && tri.contains(&opp[1]);
        let mut r_has_opp_pair = false;
        for &(_, tri) in rt.iter().filter(|(_, tri)| !tri.contains(&k)) {
            r_has_opp_pair |= has_opp_pair(&tri);
            if !self.move_ok(tri, r, plan.pos) {
                return false;
            }
        }
        let k_moves = plan.pos != self.pos[k as usize];
        for &(_, tri) in kt.iter().filter(|(_, tri)| !tri.contains(&r)) {
            if r_has_opp_pair && has_opp_pair(&tri) {
                return false;
            }
            if k_moves && !self.move_ok(tri, k, plan.pos) {
                return false;
            }
        }
        true
    }

    /// The collapse itself: the edge's triangles die, remove's others are rewired to keep, and
    /// keep's merged list is appended to `refs`.
    fn apply(&mut self, plan: &Plan, out: Vec3, kt: &[Corner], rt: &[Corner]) {
        let (k, r) = (plan.keep, plan.remove);
        let start = self.refs.len() as u32;
        let (refs, tris, alive) = (&mut self.refs, &mut self.tris[..], &mut self.alive[..]);
        let mut died = 0;
        for &(t, tri) in kt {
            if tri.contains(&r) {
                alive[t as usize] = false;
                died += 1;
            } else {
                refs.push(t);
            }
        }
        for &(t, tri) in rt {
            if !tri.contains(&k) {
                tris[t as usize] = tri.map(|v| if v == r { k } else { v });
                refs.push(t);
            }
        }
        self.live -= died;
        self.start[k as usize] = start;
        self.count[k as usize] = self.refs.len() as u32 - start;
        self.count[r as usize] = 0;
        self.parent[r as usize] = k;
        self.pos[k as usize] = plan.pos;
        self.out[k as usize] = out;
        let qr = self.quad[r as usize];
        self.quad[k as usize].add(&qr);
        if let Some(a) = &mut self.attr {
            a.merge(k, r);
        }
        self.version[k as usize] = self.version[k as usize].wrapping_add(1);
        self.version[r as usize] = self.version[r as usize].wrapping_add(1);
    }

    /// Rewrites the lists compactly when the appended lists outgrow the live ones.
    pub(super) fn maybe_compact_refs(&mut self) {
        if self.refs.len() >= 3 * self.compacted_refs.max(1024) {
            self.compact_refs();
        }
    }

    /// Rewrites the per-vertex lists with their live triangles only, in vertex order.
    pub(super) fn compact_refs(&mut self) {
        let mut fresh = Vec::with_capacity(self.refs.len() / 2 + 1024);
        for v in 0..self.start.len() {
            let s = fresh.len() as u32;
            for &t in &self.refs[self.list(v as u32)] {
                if self.alive[t as usize] {
                    fresh.push(t);
                }
            }
            self.start[v] = s;
            self.count[v] = fresh.len() as u32 - s;
        }
        self.compacted_refs = fresh.len();
        self.refs = fresh;
    }

    /// The live vertex input vertex `v` went into (path-halving as it walks).
    pub(super) fn root(&mut self, mut v: u32) -> u32 {
        while self.parent[v as usize] != v {
            let up = self.parent[self.parent[v as usize] as usize];
            self.parent[v as usize] = up;
            v = up;
        }
        v
    }

    /// The mesh's id of vertex `v`.
    pub(super) fn input_id(&self, v: u32) -> u32 {
        self.order.vertex_old[v as usize]
    }

    /// Input vertex `v`'s position (the state's coordinates; `v` in its numbering).
    pub(super) fn input_position(&self, mesh: &Mesh, v: u32) -> DVec3 {
        self.frame.inward(mesh.positions()[self.input_id(v) as usize])
    }

    pub(super) fn quadric(&self, v: u32) -> &Quadric {
        &self.quad[v as usize]
    }

    pub(super) fn position(&self, v: u32) -> DVec3 {
        self.pos[v as usize]
    }

    /// Whether `v` may move (neither border nor fixed).
    pub(super) fn is_free(&self, v: u32) -> bool {
        self.class[v as usize] == FREE
    }

    /// The live triangles around `v` (corners only).
    pub(super) fn triangles_of(&self, v: u32, out: &mut Vec<[u32; 3]>) {
        out.clear();
        for &t in &self.refs[self.list(v)] {
            if self.alive[t as usize] {
                out.push(self.tris[t as usize]);
            }
        }
    }

    /// Moves free vertex `v` to `p` (snapped to the output grid) if no triangle around it
    /// turns more than the normal limit or loses its area; whether it moved.
    pub(super) fn try_move(&mut self, v: u32, p: DVec3, around: &[[u32; 3]]) -> bool {
        let out = self.frame.outward(p);
        let p = self.frame.inward(out);
        if !p.is_finite() || !around.iter().all(|&tri| self.move_ok(tri, v, p)) {
            return false;
        }
        self.pos[v as usize] = p;
        self.out[v as usize] = out;
        self.version[v as usize] = self.version[v as usize].wrapping_add(1);
        true
    }

    /// The simplified mesh: live triangles in the input's order, over the vertices they use (in
    /// the input's order).
    pub(super) fn to_mesh(&self, mesh: &Mesh) -> Mesh {
        let mut pos = mesh.positions().to_vec();
        for (new, &old) in self.order.vertex_old.iter().enumerate() {
            pos[old as usize] = self.out[new];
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

/// Per-vertex lists of the live triangles (CSR: `refs[start[v]..][..count[v]]`), with room for
/// as much again to append merged lists.
#[inline(never)]
fn vertex_lists(tris: &[[u32; 3]], alive: &[bool], nv: usize) -> (Vec<u32>, Vec<u32>, Vec<u32>) {
    let mut count = vec![0u32; nv];
    for (tri, _) in tris.iter().zip(alive).filter(|(_, &a)| a) {
        for &v in tri {
            count[v as usize] += 1;
        }
    }
    let mut start = vec![0u32; nv];
    let mut acc = 0u32;
    for (s, &c) in start.iter_mut().zip(&count) {
        *s = acc;
        acc += c;
    }
    let mut refs = vec![0u32; acc as usize];
    refs.reserve(acc as usize);
    let mut fill = start.clone();
    for (t, tri) in tris.iter().enumerate().filter(|&(t, _)| alive[t]) {
        for &v in tri {
            refs[fill[v as usize] as usize] = t as u32;
            fill[v as usize] += 1;
        }
    }
    (start, count, refs)
}

/// Each vertex's quadric: the planes of its live triangles, weighted by their areas.
#[inline(never)]
fn face_quadrics(pos: &[DVec3], tris: &[[u32; 3]], alive: &[bool]) -> Vec<Quadric> {
    let mut quad = vec![Quadric::default(); pos.len()];
    for (tri, _) in tris.iter().zip(alive).filter(|(_, &a)| a) {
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
    quad
}

/// The order the state keeps vertices and triangles in: vertices along a Morton curve of their
/// positions, triangles by their lowest vertex. Scanned meshes come in no useful order (a third
/// of the armadillo's and the bunny's edges join vertices over a thousand apart in the file), so
/// each step of a walk over the surface missed the cache; in this order a vertex's neighbours,
/// their quadrics and their triangles mostly sit a few cache lines away. Invisible outside:
/// the output is in the input's order.
#[derive(Clone)]
pub(super) struct Renumbering {
    /// Internal vertex id → the mesh's.
    pub(super) vertex_old: Vec<u32>,
    /// The mesh's vertex id → internal.
    pub(super) vertex_new: Vec<u32>,
    /// Internal triangle id → the mesh's.
    pub(super) tri_orig: Vec<u32>,
}

impl Renumbering {
    #[inline(never)]
    pub(super) fn spatial(mesh: &Mesh, bbox: &Aabb) -> Renumbering {
        let p = mesh.positions();
        let nv = p.len();
        let (lo, size) = (bbox.min.as_dvec3(), (bbox.max - bbox.min).as_dvec3());
        let scale = DVec3::select(size.cmpgt(DVec3::ZERO), 1023.0 / size, DVec3::ZERO);
        let mut keys: Vec<u64> = p
            .iter()
            .enumerate()
            .map(|(v, q)| {
                // Unreferenced vertices may lie outside the bbox (or make NaN of an empty one):
                // clamped, or 0.
                let c = ((q.as_dvec3() - lo) * scale).clamp(DVec3::ZERO, DVec3::splat(1023.0));
                let m = spread(c.x as u32) | spread(c.y as u32) << 1 | spread(c.z as u32) << 2;
                u64::from(m) << 32 | v as u64
            })
            .collect();
        radix_sort_high(&mut keys, &mut Vec::new(), 32);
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
    /// Largest error estimate of a collapse made, normalised units.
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
        let o = Renumbering::spatial(&m, &m.bbox());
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

    #[test]
    fn the_frame_is_a_power_of_two_about_the_centre_and_round_trips() {
        let b = Aabb::new(Vec3::new(1e9, -3e9, 5.0), Vec3::new(3e9, 1e9, 7.0));
        let f = Frame::of(&b);
        assert_eq!(f.scale.log2().fract(), 0.0);
        assert!(f.scale * 2e9 <= 1.0 && f.scale * 2e9 > 0.5, "{}", f.scale);
        for p in [b.min, b.max, Vec3::new(2e9 + 128.0, 0.0, 6.0)] {
            assert_eq!(f.outward(f.inward(p)), p);
        }
        assert_eq!(Frame::of(&Aabb::EMPTY).scale, 1.0);
    }
}
