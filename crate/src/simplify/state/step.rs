//! One collapse: the guards that may refuse it, the change to the lists, quadrics and
//! attributes, its log entry and its replay; and the single-vertex move the relaxation makes.

use super::plan::Plan;
use super::{Corner, State};
use glam::{DVec3, Vec3};

/// One collapse as applied, for a replay: `remove` into `keep`, which moved to `out` (model
/// units), with its error estimate (the state's units).
#[derive(Clone, Copy, Debug)]
pub(in crate::simplify) struct Logged {
    pub(in crate::simplify) keep: u32,
    pub(in crate::simplify) remove: u32,
    pub(in crate::simplify) out: Vec3,
    pub(in crate::simplify) err: f32,
}
impl State {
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

    /// Collapses `plan.remove` into `plan.keep` at `plan.pos` (snapped to the output grid
    /// first) if every guard allows it.
    pub(in crate::simplify) fn try_collapse(&mut self, plan: &Plan) -> bool {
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
    pub(in crate::simplify) fn replay(&mut self, c: &Logged) {
        let plan =
            Plan { keep: c.keep, remove: c.remove, pos: self.frame.inward(c.out), cost: 0.0, weight: 0.0, attr: 0.0 };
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

    /// The live vertex input vertex `v` went into (path-halving as it walks).
    pub(in crate::simplify) fn root(&mut self, mut v: u32) -> u32 {
        while self.parent[v as usize] != v {
            let up = self.parent[self.parent[v as usize] as usize];
            self.parent[v as usize] = up;
            v = up;
        }
        v
    }

    /// Moves free vertex `v` to `p` (snapped to the output grid) if no triangle around it
    /// turns more than the normal limit or loses its area; whether it moved.
    pub(in crate::simplify) fn try_move(&mut self, v: u32, p: DVec3, around: &[[u32; 3]]) -> bool {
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
}
