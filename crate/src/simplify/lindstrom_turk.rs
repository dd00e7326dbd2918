//! Lindström–Turk memoryless placement and cost (Lindstrom & Turk 1998, "Fast and memory
//! efficient polygonal simplification"), for an interior edge (both endpoints free).
//!
//! Everything comes from the current mesh: the star of the edge (every live triangle around
//! either endpoint, each once) with each triangle's twice-area normal `n` and `d = n·p₀`. The
//! tetrahedron a triangle sweeps when its moving corner goes to `x` has volume (n·x − d)/6:
//! - *volume preservation*: Σn·x = Σd (the signed volume swept cancels);
//! - *volume optimisation*: minimise Σ(n·x − d)² (each triangle's unsigned volume);
//! - *shape optimisation*: minimise Σ|x − v|² over the ring, only to fill what is left.
//!
//! The conditions are linear constraints on `x`, added in that order, each only where its
//! direction is at least `ALPHA` away from the span of those already kept and its size is not
//! rounding noise (on a flat star the optimisation's Hessian has rank one): three independent
//! ones fix `x`. The cost is the volume term at `x`, expressed like the quadric's (an area
//! times a squared distance: Σ(n·x − d)² / Σ|n|² is the area-weighted mean squared distance the
//! star's planes move by), so LT plans and quadric plans sort on one scale.
//! Borders are not handled here (no boundary terms): a plan with a border or fixed endpoint
//! stays the quadric's.
//!
//! Measured against the quadric engine (hausdorff.py, 10%): LT's placement lowers the mean
//! 5–15% but raises the max up to 27× on fandisk's creases; the cost alone, or max(quadric,
//! 3 × LT), lowers the mean and moves the max both ways; every variant costs about twice the
//! run (a star gathered per plan). So it is compiled into test builds only (`State::lt`), as the
//! measured reference for the next attempt; the shipped engine is the quadric's alone.

use glam::DVec3;

/// Which of LT's parts a run uses for its free–free edges: its `placement` instead of the
/// quadric's minimiser, and/or its cost, as max(quadric cost, `cost_factor` · LT cost) (0: the
/// quadric's alone). The max keeps the quadric's memory of every plane merged (what holds
/// the max error down) and adds LT's where the current star says a collapse sweeps more.
#[derive(Clone, Copy, Debug)]
pub(super) struct Lt {
    pub(super) placement: bool,
    pub(super) cost_factor: f64,
    /// LT plans only while more than this many triangles are live (0: throughout).
    pub(super) above: usize,
}

impl Lt {
    pub(super) const OFF: Lt = Lt { placement: false, cost_factor: 0.0, above: 0 };

    pub(super) fn is_on(&self) -> bool {
        self.placement || self.cost_factor > 0.0
    }
}

/// sin² of the smallest angle (LT's α, 1°) a new constraint keeps from those already kept.
const SIN2_ALPHA: f64 = 3.046e-4;
/// A constraint from an optimisation's Hessian is kept only above this share of its trace:
/// below it, it is the rounding of a rank-deficient sum.
const RELATIVE_SIZE: f64 = 1e-6;

/// What the star of an edge gives LT, summed over its triangles.
#[derive(Clone, Copy, Default, Debug)]
pub(super) struct Star {
    /// Σn (volume preservation) and Σd.
    sum_n: DVec3,
    sum_d: f64,
    /// Σ n nᵀ (upper triangle: xx, xy, xz, yy, yz, zz), Σ n d, Σ d² (volume optimisation).
    h: [f64; 6],
    c: DVec3,
    dd: f64,
    /// Σ|n|² (the weight the volume cost divides by) and Σ|n|/2 (the star's area).
    nn: f64,
    pub(super) area: f64,
    /// Σ of the ring's corners (shape optimisation) and how many.
    ring: DVec3,
    ring_n: f64,
}

impl Star {
    /// Adds the triangle `p` (corners in orientation order); `moving` says which corners are
    /// an endpoint of the edge (the others are ring vertices).
    #[inline]
    pub(super) fn add(&mut self, p: [DVec3; 3], moving: [bool; 3]) {
        let n = (p[1] - p[0]).cross(p[2] - p[0]);
        let d = n.dot(p[0]);
        self.sum_n += n;
        self.sum_d += d;
        self.h[0] += n.x * n.x;
        self.h[1] += n.x * n.y;
        self.h[2] += n.x * n.z;
        self.h[3] += n.y * n.y;
        self.h[4] += n.y * n.z;
        self.h[5] += n.z * n.z;
        self.c += n * d;
        self.dd += d * d;
        let l2 = n.length_squared();
        self.nn += l2;
        self.area += 0.5 * l2.sqrt();
        for k in 0..3 {
            if !moving[k] {
                self.ring += p[k];
                self.ring_n += 1.0;
            }
        }
    }

    /// `self += s · o`, every term (the ring's too).
    fn add_scaled(&mut self, o: &Star, s: f64) {
        self.sum_n += o.sum_n * s;
        self.sum_d += o.sum_d * s;
        for (h, oh) in self.h.iter_mut().zip(&o.h) {
            *h += oh * s;
        }
        self.c += o.c * s;
        self.dd += o.dd * s;
        self.nn += o.nn * s;
        self.area += o.area * s;
        self.ring += o.ring * s;
        self.ring_n += o.ring_n * s;
    }

    /// The edge's star from its two ends' running sums: `keep`'s and `remove`'s, less the edge's
    /// own triangles (`shared`), which each sum holds once and whose ring corners must be the
    /// opposite vertex only (each end's sum counts the other end and it: k + r + 2·o → o).
    pub(super) fn of_edge(keep: &Star, remove: &Star, shared: impl Iterator<Item = [DVec3; 3]>) -> Star {
        let mut s = *keep;
        s.add_scaled(remove, 1.0);
        for p in shared {
            let mut t = Star::default();
            t.add(p, [true; 3]);
            s.add_scaled(&t, -1.0);
            s.ring -= p[0] + p[1] + p[2];
            s.ring_n -= 3.0;
        }
        s
    }

    fn h_times(&self, v: DVec3) -> DVec3 {
        let h = &self.h;
        DVec3::new(
            h[0] * v.x + h[1] * v.y + h[2] * v.z,
            h[1] * v.x + h[3] * v.y + h[4] * v.z,
            h[2] * v.x + h[4] * v.y + h[5] * v.z,
        )
    }

    /// Σ(n·x − d)², the volume term (≥ 0).
    pub(super) fn volume_cost(&self, x: DVec3) -> f64 {
        let v = x.dot(self.h_times(x)) - 2.0 * self.c.dot(x) + self.dd;
        if v > 0.0 {
            v
        } else {
            0.0
        }
    }

    /// The volume cost on the quadric's scale (see the module comment) at `x`.
    pub(super) fn cost(&self, x: DVec3) -> f64 {
        if self.nn > 0.0 {
            self.area * self.volume_cost(x) / self.nn
        } else {
            0.0
        }
    }

    /// LT's placement, or `None` where even the shape term leaves it undetermined.
    pub(super) fn place(&self) -> Option<DVec3> {
        let mut k = Constraints::default();
        k.add(self.sum_n, self.sum_d, 0.0);
        let tr = self.h[0] + self.h[3] + self.h[5];
        let rows = [
            DVec3::new(self.h[0], self.h[1], self.h[2]),
            DVec3::new(self.h[1], self.h[3], self.h[4]),
            DVec3::new(self.h[2], self.h[4], self.h[5]),
        ];
        k.add_quadratic(&rows, self.c, tr);
        if self.ring_n > 0.0 {
            let s = self.ring_n;
            k.add_quadratic(&[DVec3::X * s, DVec3::Y * s, DVec3::Z * s], self.ring, s);
        }
        k.solve()
    }
}

/// Every vertex's star (its live triangles, its ring the other corners of each), kept as
/// running sums: a collapse or a move takes the triangles it changes out of their corners'
/// sums and puts them back as they are after it. An edge's star is then two sums and its two
/// triangles ([`Star::of_edge`]) instead of a walk over both ends' triangles per plan.
#[derive(Clone, Debug, Default)]
pub(super) struct RunningStars {
    of: Vec<Star>,
}

impl RunningStars {
    /// The sums of the live triangles `tris` over positions `pos`.
    pub(super) fn new(pos: &[DVec3], tris: &[[u32; 3]], alive: &[bool]) -> RunningStars {
        let mut r = RunningStars { of: vec![Star::default(); pos.len()] };
        for (tri, _) in tris.iter().zip(alive).filter(|(_, &a)| a) {
            r.change(tri, pos, 1.0);
        }
        r
    }

    pub(super) fn of(&self, v: u32) -> &Star {
        &self.of[v as usize]
    }

    /// Adds (`sign` 1) or takes out (−1) triangle `tri` at positions `pos` from its corners' sums.
    pub(super) fn change(&mut self, tri: &[u32; 3], pos: &[DVec3], sign: f64) {
        let p = tri.map(|v| pos[v as usize]);
        let mut t = Star::default();
        t.add(p, [true; 3]);
        for k in 0..3 {
            let s = &mut self.of[tri[k] as usize];
            s.add_scaled(&t, sign);
            s.ring += (p[(k + 1) % 3] + p[(k + 2) % 3]) * sign;
            s.ring_n += 2.0 * sign;
        }
    }
}

/// Up to three linear constraints a·x = b.
#[derive(Default)]
struct Constraints {
    a: [DVec3; 3],
    b: [f64; 3],
    n: usize,
}

impl Constraints {
    /// Keeps a·x = b if `a` is larger than `min_len` and at least α from the kept span.
    fn add(&mut self, a: DVec3, b: f64, min_len: f64) {
        let l2 = a.length_squared();
        if self.n == 3 || !l2.is_finite() || !b.is_finite() || l2 <= min_len * min_len || l2 == 0.0 {
            return;
        }
        let ok = match self.n {
            0 => true,
            1 => {
                let a0 = self.a[0];
                a0.cross(a).length_squared() > SIN2_ALPHA * a0.length_squared() * l2
            }
            _ => {
                // The angle to the plane of the two kept is 90° minus the angle to its normal.
                let q = self.a[0].cross(self.a[1]);
                let d = q.dot(a);
                d * d > SIN2_ALPHA * q.length_squared() * l2
            }
        };
        if ok {
            self.a[self.n] = a;
            self.b[self.n] = b;
            self.n += 1;
        }
    }

    /// The minimum of xᵀHx − 2cᵀx (H's rows `h`, trace `tr`) within what the kept constraints
    /// leave free: H x = c projected on the free directions, each a constraint of its own.
    fn add_quadratic(&mut self, h: &[DVec3; 3], c: DVec3, tr: f64) {
        let hq = |q: DVec3| h[0] * q.x + h[1] * q.y + h[2] * q.z;
        match self.n {
            0 => {
                for i in 0..3 {
                    self.add(h[i], c[i], RELATIVE_SIZE * tr);
                }
            }
            1 => {
                // Two directions across the kept one: the axis least along it, crossed.
                let a0 = self.a[0];
                let abs = a0.abs();
                let axis = if abs.x <= abs.y && abs.x <= abs.z {
                    DVec3::X
                } else if abs.y <= abs.z {
                    DVec3::Y
                } else {
                    DVec3::Z
                };
                let q0 = a0.cross(axis).normalize_or_zero();
                let q1 = a0.cross(q0).normalize_or_zero();
                for q in [q0, q1] {
                    self.add(hq(q), q.dot(c), RELATIVE_SIZE * tr);
                }
            }
            2 => {
                let q = self.a[0].cross(self.a[1]).normalize_or_zero();
                self.add(hq(q), q.dot(c), RELATIVE_SIZE * tr);
            }
            _ => {}
        }
    }

    fn solve(&self) -> Option<DVec3> {
        if self.n < 3 {
            return None;
        }
        let [r0, r1, r2] = self.a;
        // Cramer with the rows' cross products (the inverse's columns).
        let (c0, c1, c2) = (r1.cross(r2), r2.cross(r0), r0.cross(r1));
        let det = r0.dot(c0);
        if det == 0.0 || !det.is_finite() {
            return None;
        }
        let x = (c0 * self.b[0] + c1 * self.b[1] + c2 * self.b[2]) / det;
        x.is_finite().then_some(x)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The star of a vertex at `apex` over a regular `k`-gon ring of radius 1 in z = 0.
    fn cone(apex: DVec3, k: usize) -> Star {
        let mut s = Star::default();
        let ring: Vec<DVec3> = (0..k)
            .map(|i| {
                let a = i as f64 / k as f64 * std::f64::consts::TAU;
                DVec3::new(a.cos(), a.sin(), 0.0)
            })
            .collect();
        for i in 0..k {
            s.add([apex, ring[i], ring[(i + 1) % k]], [true, false, false]);
        }
        s
    }

    #[test]
    fn a_flat_star_places_at_its_ring_centroid_on_the_plane_at_no_cost() {
        let s = cone(DVec3::new(0.3, -0.2, 0.0), 6);
        let x = s.place().unwrap();
        assert!(x.length() < 1e-12, "{x}");
        assert!(s.cost(x) < 1e-24);
        assert!((s.area - 6.0 * 0.5 * (std::f64::consts::TAU / 6.0).sin()).abs() < 1e-12);
    }

    #[test]
    fn a_cone_keeps_its_volume() {
        // The apex goes where the swept volume cancels: on the axis, at its own height.
        let s = cone(DVec3::new(0.0, 0.0, 0.5), 8);
        let x = s.place().unwrap();
        assert!((x - DVec3::new(0.0, 0.0, 0.5)).length() < 1e-9, "{x}");
        assert!(s.cost(x) < 1e-18);
        // Elsewhere costs more.
        assert!(s.cost(DVec3::new(0.0, 0.0, 0.4)) > 1e-4);
    }

    #[test]
    fn an_edge_star_from_running_sums_is_the_star_walked_afresh() {
        // A hexagon fan around 0 with vertex 1 its neighbour on the ring, lifted off the plane.
        let mut pos = vec![DVec3::new(0.0, 0.0, 0.3)];
        for i in 0..6 {
            let a = i as f64 / 6.0 * std::f64::consts::TAU;
            pos.push(DVec3::new(a.cos(), a.sin(), 0.1 * i as f64));
        }
        pos.push(DVec3::new(1.5, -0.8, 0.2));
        let mut tris: Vec<[u32; 3]> = (0..6).map(|i| [0, 1 + i, 1 + (i + 1) % 6]).collect();
        tris.push([1, 7, 2]);
        tris.push([1, 6, 7]);
        let alive = vec![true; tris.len()];
        let mut sums = RunningStars::new(&pos, &tris, &alive);
        let (k, r) = (0u32, 1u32);
        let edge = |sums: &RunningStars, pos: &[DVec3]| {
            let shared = tris.iter().filter(|t| t.contains(&k) && t.contains(&r)).map(|t| t.map(|v| pos[v as usize]));
            Star::of_edge(sums.of(k), sums.of(r), shared)
        };
        let fresh = |pos: &[DVec3]| {
            let mut s = Star::default();
            for t in tris.iter().filter(|t| t.contains(&k) || t.contains(&r)) {
                s.add(t.map(|v| pos[v as usize]), t.map(|v| v == k || v == r));
            }
            s
        };
        let close = |a: &Star, b: &Star| {
            let x = DVec3::new(0.2, -0.1, 0.25);
            (a.cost(x) - b.cost(x)).abs() < 1e-12
                && (a.ring - b.ring).length() < 1e-12
                && a.ring_n == b.ring_n
                && (a.area - b.area).abs() < 1e-12
                && match (a.place(), b.place()) {
                    (Some(p), Some(q)) => (p - q).length() < 1e-9,
                    (p, q) => p == q,
                }
        };
        assert!(close(&edge(&sums, &pos), &fresh(&pos)));
        // A move of the ring vertex 2, kept as a change of its triangles.
        for t in tris.iter().filter(|t| t.contains(&2)) {
            sums.change(t, &pos, -1.0);
        }
        pos[2] += DVec3::new(0.05, 0.1, -0.2);
        for t in tris.iter().filter(|t| t.contains(&2)) {
            sums.change(t, &pos, 1.0);
        }
        assert!(close(&edge(&sums, &pos), &fresh(&pos)));
        assert!(!close(&edge(&sums, &pos), &{
            let mut p = pos.clone();
            p[2] = DVec3::ZERO;
            fresh(&p)
        }));
    }

    #[test]
    fn constraints_too_close_in_angle_or_too_small_are_dropped() {
        let mut k = Constraints::default();
        k.add(DVec3::X, 1.0, 0.0);
        k.add(DVec3::new(1.0, 1e-3, 0.0), 1.0, 0.0);
        assert_eq!(k.n, 1, "0.06° from the first");
        k.add(DVec3::Y * 1e-9, 1.0, 1e-6);
        assert_eq!(k.n, 1, "rounding noise");
        k.add(DVec3::new(1.0, 1.0, 0.0), 3.0, 0.0);
        k.add(DVec3::new(1.0, 2.0, 1e-3), 1.0, 0.0);
        assert_eq!(k.n, 2, "in the plane of the two kept, within α");
        k.add(DVec3::Z, 2.0, 0.0);
        assert_eq!(k.solve().unwrap(), DVec3::new(1.0, 2.0, 2.0));
    }
}
