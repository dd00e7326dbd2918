//! Exact collision predicates: triangle–triangle on segment–triangle (the 2012 construction),
//! box–box (six inequalities), triangle–box (separating axes).
//!
//! # The rule
//! [`triangles_intersect`] answers whether the two **closed** triangles (as point sets, edges
//! and vertices included) share at least one point. So:
//! - pairs whose interiors properly cross are reported;
//! - disjoint pairs are never reported;
//! - coplanar overlapping pairs are reported;
//! - **pairs that merely touch are reported**: a shared vertex, a vertex on the other's edge
//!   or face, a shared or overlapping edge, coplanar triangles meeting along a side;
//! - a zero-area triangle (collinear corners, repeated or identical corners) is the segment or
//!   point it spans, and is reported when that set meets the other triangle.
//!
//! Every sign comes from exact predicates (`geom::predicates`: the filtered orient3d, and
//! orient2d on coordinate projections) or exact coordinate comparisons on the f64 corners, so
//! the answer is the true one for the given coordinates whatever their size (tested near 1e30
//! and 1e-30): never a rounding accident. Every method (bvtt, classic, brute force) calls this one function.
//!
//! # Construction
//! Two closed triangles meet iff an edge of one meets the other (closed) triangle: their common
//! part is convex, and its extreme points lie on edges (non-coplanar: the ends of the common
//! segment on the planes' line; coplanar: edge crossings or a contained corner; degenerate: the
//! edges cover the triangle). Segment pq against triangle abc:
//! - the plane signs `orient3d(a, b, c, p)`, `orient3d(a, b, c, q)` equal and non-zero → apart;
//! - one or both ends off the plane: the segment meets the plane in one point, inside the closed
//!   triangle iff the line pq passes on the same (non-strict) side of the three directed edges:
//!   the signs of `orient3d(p, q, a, b)`, `(p, q, b, c)`, `(p, q, c, a)` are not of both kinds
//!   (the exact form of "inside the three planes through the edges, perpendicular to the
//!   triangle");
//! - both ends on the plane (coplanar): a 2D test in each of the three coordinate projections;
//!   the sets meet iff they meet in all three (one projection is one-to-one on the plane);
//! - a zero-area triangle has no plane: the segment against each of its three sides
//!   (segment–segment: coplanar by orient3d, then the three projections).
//!
//! Before the edges, the six corner-versus-plane signs reject the pairs with one triangle
//! strictly on one side of the other's plane (the common case), and they are reused as the
//! edges' plane signs.

#[cfg(test)]
use crate::bounds::Aabb;
use crate::geom::predicates::{o3d_certain, orient2d_sign as o2, orient3d_sign, proj, O3D_BOUND};
use glam::DVec3;

/// 2D point (one coordinate projection).
type P2 = [f64; 2];

/// r within the bounding box of segment pq (for points already known collinear with it).
#[inline]
fn within(p: P2, q: P2, r: P2) -> bool {
    r[0] >= p[0].min(q[0]) && r[0] <= p[0].max(q[0]) && r[1] >= p[1].min(q[1]) && r[1] <= p[1].max(q[1])
}

/// Closed segments pq and rs meet (2D, exact; degenerate segments allowed).
fn seg_seg_2d(p: P2, q: P2, r: P2, s: P2) -> bool {
    let d1 = o2(p, q, r);
    let d2 = o2(p, q, s);
    let d3 = o2(r, s, p);
    let d4 = o2(r, s, q);
    if d1 * d2 < 0 && d3 * d4 < 0 {
        return true;
    }
    (d1 == 0 && within(p, q, r))
        || (d2 == 0 && within(p, q, s))
        || (d3 == 0 && within(r, s, p))
        || (d4 == 0 && within(r, s, q))
}

/// Closed point-in-triangle for a non-degenerate 2D triangle.
#[inline]
fn point_in_tri_2d(p: P2, t: &[P2; 3]) -> bool {
    let a = o2(t[0], t[1], p);
    let b = o2(t[1], t[2], p);
    let c = o2(t[2], t[0], p);
    !((a < 0 || b < 0 || c < 0) && (a > 0 || b > 0 || c > 0))
}

/// Closed segment pq meets the closed (possibly degenerate) 2D triangle t.
fn seg_tri_2d(p: P2, q: P2, t: &[P2; 3]) -> bool {
    if o2(t[0], t[1], t[2]) != 0 && (point_in_tri_2d(p, t) || point_in_tri_2d(q, t)) {
        return true;
    }
    (0..3).any(|i| seg_seg_2d(p, q, t[i], t[(i + 1) % 3]))
}

/// Closed segments pq and rs meet (3D, exact).
pub fn segments_meet(p: DVec3, q: DVec3, r: DVec3, s: DVec3) -> bool {
    orient3d_sign(p, q, r, s) == 0 && (0..3).all(|k| seg_seg_2d(proj(p, k), proj(q, k), proj(r, k), proj(s, k)))
}

/// Whether a, b, c are collinear (or coincide), exactly.
#[inline]
pub fn collinear(a: DVec3, b: DVec3, c: DVec3) -> bool {
    (0..3).all(|k| o2(proj(a, k), proj(b, k), proj(c, k)) == 0)
}

/// Closed segment pq against closed triangle t, given the plane signs of p and q
/// (`orient3d(t0, t1, t2, ·)`) and whether t is degenerate (collinear corners).
#[inline]
fn seg_tri_signed(p: DVec3, q: DVec3, sp: i8, sq: i8, t: &[DVec3; 3], degenerate: bool) -> bool {
    if sp == sq && sp != 0 {
        return false;
    }
    if degenerate {
        return (0..3).any(|i| segments_meet(p, q, t[i], t[(i + 1) % 3]));
    }
    if sp == 0 && sq == 0 {
        return (0..3).all(|k| seg_tri_2d(proj(p, k), proj(q, k), &[proj(t[0], k), proj(t[1], k), proj(t[2], k)]));
    }
    let s1 = orient3d_sign(p, q, t[0], t[1]);
    let s2 = orient3d_sign(p, q, t[1], t[2]);
    let s3 = orient3d_sign(p, q, t[2], t[0]);
    !((s1 < 0 || s2 < 0 || s3 < 0) && (s1 > 0 || s2 > 0 || s3 > 0))
}

/// Closed segment pq meets closed triangle t (exact; any degeneracy).
pub fn segment_triangle(p: DVec3, q: DVec3, t: &[DVec3; 3]) -> bool {
    let sp = orient3d_sign(t[0], t[1], t[2], p);
    let sq = orient3d_sign(t[0], t[1], t[2], q);
    seg_tri_signed(p, q, sp, sq, t, collinear(t[0], t[1], t[2]))
}

/// The signs of `orient3d_sign(t0, t1, t2, p)` for the three points `p` as two bit masks
/// (bit k of the first: corner k positive, of the second: negative; neither: on the plane),
/// sharing the triangle's cross product: orient3d(t0, t1, t2, p) = −(p − t0)·((t1 − t0) ×
/// (t2 − t0)), the same expression shape as Shewchuk's orient3d, so his static bound certifies
/// the float sign. One branch for the three: the exact predicate runs only when a sign is
/// uncertain (never on the shared models' queries), and the masks come from comparisons, so
/// the hot path has no branch per corner for WASM to mispredict.
#[inline(always)]
fn plane_masks<const F32: bool>(t: &[DVec3; 3], p: &[DVec3; 3]) -> (u32, u32) {
    let e1 = t[1] - t[0];
    let e2 = t[2] - t[0];
    let (px, qx) = (e1.y * e2.z, e1.z * e2.y);
    let (py, qy) = (e1.z * e2.x, e1.x * e2.z);
    let (pz, qz) = (e1.x * e2.y, e1.y * e2.x);
    let n = DVec3::new(px - qx, py - qy, pz - qz);
    let na = DVec3::new(px.abs() + qx.abs(), py.abs() + qy.abs(), pz.abs() + qz.abs());
    let (d0, c0) = plane_det::<F32>(t[0], n, na, p[0]);
    let (d1, c1) = plane_det::<F32>(t[0], n, na, p[1]);
    let (d2, c2) = plane_det::<F32>(t[0], n, na, p[2]);
    if !(c0 & c1 & c2) {
        return exact_plane_masks(t, p);
    }
    // orient3d is −d: positive below.
    let pos = (d0 < 0.0) as u32 | ((d1 < 0.0) as u32) << 1 | ((d2 < 0.0) as u32) << 2;
    let neg = (d0 > 0.0) as u32 | ((d1 > 0.0) as u32) << 1 | ((d2 > 0.0) as u32) << 2;
    (pos, neg)
}

/// The float determinant of q against the plane through t0 with normal n (absolute terms na),
/// and whether its sign is certain.
#[inline(always)]
fn plane_det<const F32: bool>(t0: DVec3, n: DVec3, na: DVec3, q: DVec3) -> (f64, bool) {
    let v = q - t0;
    let d = v.x * n.x + v.y * n.y + v.z * n.z;
    let perm = v.x.abs() * na.x + v.y.abs() * na.y + v.z.abs() * na.z;
    (d, certain::<F32>(d, perm))
}

#[cold]
#[inline(never)]
fn exact_plane_masks(t: &[DVec3; 3], p: &[DVec3; 3]) -> (u32, u32) {
    let s = p.map(|q| orient3d_sign(t[0], t[1], t[2], q));
    (0..3).fold((0, 0), |(pos, neg), k| (pos | ((s[k] > 0) as u32) << k, neg | ((s[k] < 0) as u32) << k))
}

/// Sign arrays from [`plane_masks`]'s masks.
#[inline]
fn mask_signs(pos: u32, neg: u32) -> [i8; 3] {
    std::array::from_fn(|k| ((pos >> k) & 1) as i8 - ((neg >> k) & 1) as i8)
}

#[cfg(test)]
fn plane_signs(t: &[DVec3; 3], p: &[DVec3; 3]) -> [i8; 3] {
    let (pos, neg) = plane_masks::<false>(t, p);
    mask_signs(pos, neg)
}

/// Cyclic successor of a corner index.
const NEXT: [usize; 4] = [1, 2, 0, 1];

/// Two triangles that each cross the other's plane strictly (every plane sign non-zero, one
/// corner of each alone on its side): Guigue and Devillers' interval test on the planes' line
/// (JGT 8(1), 2003) in two exact orient3d, instead of up to nine for the edges. `pa`: the mask
/// of a's corners positive against b's plane, `pb`: of b's against a's (`orient3d_sign(t0, t1,
/// t2, ·)`; no corner on a plane, so the negative masks are the complements).
///
/// Each triangle meets the other's plane in a segment of the line where the planes meet; the
/// closed triangles meet iff those segments overlap. With a's lone corner p1 first and on the
/// positive side of b (b's orientation reversed if not: that only negates a's signs), and b's
/// lone corner p2 likewise for a (a's reversed if not), the segments overlap iff neither
/// orient3d(q1, p2, p1, q2) nor orient3d(p1, p2, r1, r2) is negative; zero is an end touching,
/// reported (closed triangles). Both are written on coordinates translated to p1, sharing
/// u = p2 − p1: orient3d(q1, p2, p1, q2) = det[u, q1 − p1, q2 − p1] and orient3d(p1, p2, r1,
/// r2) = −det[u, r1 − p1, r2 − p1] (even and odd permutations of the four points).
#[inline(always)]
fn strictly_crossing_meet<const F32: bool>(a: &[DVec3; 3], b: &[DVec3; 3], pa: u32, pb: u32) -> bool {
    // Guigue–Devillers' signs are the opposite of orient3d's: positive above the plane. A lone
    // positive corner is a mask with one bit; else the lone corner is the negative one.
    let a_up = pa & (pa - 1) == 0;
    let b_up = pb & (pb - 1) == 0;
    let i = (if a_up { pa } else { 7 ^ pa }).trailing_zeros() as usize;
    let j = (if b_up { pb } else { 7 ^ pb }).trailing_zeros() as usize;
    let (i1, i2) = (NEXT[i], NEXT[i + 1]);
    let (j1, j2) = (NEXT[j], NEXT[j + 1]);
    let (qi, ri) = if b_up { (i2, i1) } else { (i1, i2) };
    let (qj, rj) = if a_up { (j2, j1) } else { (j1, j2) };
    let (p1, q1, r1) = (a[i], a[qi], a[ri]);
    let (p2, q2, r2) = (b[j], b[qj], b[rj]);
    let u = p2 - p1;
    let ua = u.abs();
    let (d1, m1) = det_perm(u, ua, q1 - p1, q2 - p1);
    let (d2, m2) = det_perm(u, ua, r1 - p1, r2 - p1);
    if !(certain::<F32>(d1, m1) & certain::<F32>(d2, m2)) {
        return exact_crossing_meet(p1, q1, r1, p2, q2, r2);
    }
    (d1 > 0.0) & (d2 < 0.0)
}

/// det[u, v, w] in Shewchuk's orient3d shape (u's components times the 2×2 minors of v, w),
/// and its permanent; `ua` is |u|.
#[inline(always)]
fn det_perm(u: DVec3, ua: DVec3, v: DVec3, w: DVec3) -> (f64, f64) {
    let (vxwy, wxvy) = (v.x * w.y, w.x * v.y);
    let (wxuy, uxwy) = (w.x * u.y, u.x * w.y);
    let (uxvy, vxuy) = (u.x * v.y, v.x * u.y);
    let det = u.z * (vxwy - wxvy) + v.z * (wxuy - uxwy) + w.z * (uxvy - vxuy);
    let perm = (vxwy.abs() + wxvy.abs()) * ua.z
        + (wxuy.abs() + uxwy.abs()) * v.z.abs()
        + (uxvy.abs() + vxuy.abs()) * w.z.abs();
    (det, perm)
}

#[cold]
#[inline(never)]
fn exact_crossing_meet(p1: DVec3, q1: DVec3, r1: DVec3, p2: DVec3, q2: DVec3, r2: DVec3) -> bool {
    orient3d_sign(q1, p2, p1, q2) >= 0 && orient3d_sign(p1, p2, r1, r2) >= 0
}

/// The closed triangles share at least one point (the module's rule), exactly.
#[inline(always)]
pub fn triangles_intersect(a: &[DVec3; 3], b: &[DVec3; 3]) -> bool {
    triangles_intersect_in::<false>(a, b)
}

/// [`triangles_intersect`] for corners that are f32 values (widened, exactly): bvtt's.
///
/// Then no float determinant of the test can leave the range where Shewchuk's bound holds:
/// every non-zero difference of two f32 coordinates is at least 2⁻¹⁴⁹ in magnitude and at most
/// 2¹²⁹, so each non-zero term of a permanent lies between 2⁻⁴⁴⁷ and 2³⁸⁸, far from underflow
/// and overflow, and the range check of [`o3d_certain`] can be left out (a zero permanent
/// still certifies nothing; infinities and NaN still fall through).
#[inline(always)]
pub(crate) fn triangles_intersect_f32(a: &[DVec3; 3], b: &[DVec3; 3]) -> bool {
    debug_assert!(a.iter().chain(b).all(|p| p.as_vec3().as_dvec3() == *p || p.is_nan()));
    triangles_intersect_in::<true>(a, b)
}

/// [`o3d_certain`], without its range check when every coordinate is an f32 value
/// ([`triangles_intersect_f32`]).
#[inline(always)]
fn certain<const F32: bool>(det: f64, perm: f64) -> bool {
    if F32 {
        det.abs() > O3D_BOUND * perm
    } else {
        o3d_certain(det, perm)
    }
}

/// Inlined into its callers (bvtt's leaf loop above all): LLVM kept it a call, and in WASM the
/// inlined test ran the armadillo × car query 1–5% faster (9 KB more code).
#[inline(always)]
fn triangles_intersect_in<const F32: bool>(a: &[DVec3; 3], b: &[DVec3; 3]) -> bool {
    // Signs of b's corners against a's plane, then a's against b's; all of one triangle
    // strictly on one side is the common rejection.
    let (pb, nb) = plane_masks::<F32>(a, b);
    if (pb == 7) | (nb == 7) {
        return false;
    }
    let (pa, na) = plane_masks::<F32>(b, a);
    if (pa == 7) | (na == 7) {
        return false;
    }
    if (pa | na) & (pb | nb) == 7 {
        return strictly_crossing_meet::<F32>(a, b, pa, pb);
    }
    touching(a, b, &mask_signs(pa, na), &mask_signs(pb, nb))
}

/// [`triangles_intersect`] once a corner lies on the other's plane (or a triangle has none):
/// kept out of line, so the common path stays small where it is inlined.
#[inline(never)]
fn touching(a: &[DVec3; 3], b: &[DVec3; 3], sa: &[i8; 3], sb: &[i8; 3]) -> bool {
    // All of b on a's plane: coplanar, or a is degenerate (it has no plane); likewise for a.
    if *sb == [0, 0, 0] || *sa == [0, 0, 0] {
        let deg_a = *sb == [0, 0, 0] && collinear(a[0], a[1], a[2]);
        let deg_b = *sa == [0, 0, 0] && collinear(b[0], b[1], b[2]);
        return (0..3).any(|i| seg_tri_signed(a[i], a[(i + 1) % 3], sa[i], sa[(i + 1) % 3], b, deg_b))
            || (0..3).any(|i| seg_tri_signed(b[i], b[(i + 1) % 3], sb[i], sb[(i + 1) % 3], a, deg_a));
    }
    // Two proper planes, a corner on the other's plane. The line tests of the edges share their signs: the sign for edge i of
    // a against edge j of b is orient3d(a_i, a_i+1, b_j, b_j+1) = orient3d(b_j, b_j+1, a_i, a_i+1)
    // (an even permutation), so the six segment–triangle tests need at most nine orient3d.
    let mut cache = [2i8; 9];
    let mut plk = |i: usize, j: usize| -> i8 {
        let c = &mut cache[3 * i + j];
        if *c == 2 {
            *c = orient3d_sign(a[i], a[(i + 1) % 3], b[j], b[(j + 1) % 3]);
        }
        *c
    };
    let mixed = |s: [i8; 3]| (s[0] < 0 || s[1] < 0 || s[2] < 0) && (s[0] > 0 || s[1] > 0 || s[2] > 0);
    for i in 0..3 {
        let (sp, sq) = (sa[i], sa[(i + 1) % 3]);
        if sp == sq && sp != 0 {
            continue;
        }
        if sp == 0 && sq == 0 {
            // Edge of a lying in b's plane: the coplanar segment test.
            if seg_tri_signed(a[i], a[(i + 1) % 3], 0, 0, b, false) {
                return true;
            }
            continue;
        }
        // Line of a's edge against b's edges: signs orient3d(p, q, b_j, b_j+1).
        if !mixed([plk(i, 0), plk(i, 1), plk(i, 2)]) {
            return true;
        }
    }
    for j in 0..3 {
        let (sp, sq) = (sb[j], sb[(j + 1) % 3]);
        if sp == sq && sp != 0 {
            continue;
        }
        if sp == 0 && sq == 0 {
            if seg_tri_signed(b[j], b[(j + 1) % 3], 0, 0, a, false) {
                return true;
            }
            continue;
        }
        if !mixed([plk(0, j), plk(1, j), plk(2, j)]) {
            return true;
        }
    }
    false
}

#[cfg(test)]
/// The plain construction (every edge of each against the other, no shared signs): the
/// reference [`triangles_intersect`] is tested against.
pub fn triangles_intersect_reference(a: &[DVec3; 3], b: &[DVec3; 3]) -> bool {
    let sb = [0, 1, 2].map(|i| orient3d_sign(a[0], a[1], a[2], b[i]));
    let sa = [0, 1, 2].map(|i| orient3d_sign(b[0], b[1], b[2], a[i]));
    let deg_a = collinear(a[0], a[1], a[2]);
    let deg_b = collinear(b[0], b[1], b[2]);
    (0..3).any(|i| seg_tri_signed(a[i], a[(i + 1) % 3], sa[i], sa[(i + 1) % 3], b, deg_b))
        || (0..3).any(|i| seg_tri_signed(b[i], b[(i + 1) % 3], sb[i], sb[(i + 1) % 3], a, deg_a))
}

#[cfg(test)]
/// Box–box by the six inequalities of 2012 (closed boxes: touching faces overlap).
#[inline]
pub fn boxes_overlap(a: &Aabb, b: &Aabb) -> bool {
    a.min.x <= b.max.x
        && b.min.x <= a.max.x
        && a.min.y <= b.max.y
        && b.min.y <= a.max.y
        && a.min.z <= b.max.z
        && b.min.z <= a.max.z
}

#[cfg(test)]
/// Triangle–box separating-axis test (Akenine-Möller's 13 axes) in f64, closed sets. Rounding
/// can only add overlaps: each axis test allows a relative slack of 1e-12 of the magnitudes
/// involved, so a filter built on it never drops a touching triangle.
pub fn triangle_box_overlap(t: &[DVec3; 3], b: &Aabb) -> bool {
    if b.is_empty() {
        return false;
    }
    let c = b.center();
    let h = b.size() * 0.5;
    let v = t.map(|p| p - c);
    let scale = v.iter().fold(h.max_element(), |m, p| m.max(p.abs().max_element()));
    // Dot products with an axis are sums of three terms of at most scale·|axis|.
    let tol = |axis: DVec3| 3e-12 * scale * axis.abs().max_element() + f64::MIN_POSITIVE;
    // The box's face normals.
    for k in 0..3 {
        let lo = v[0][k].min(v[1][k]).min(v[2][k]);
        let hi = v[0][k].max(v[1][k]).max(v[2][k]);
        if lo > h[k] + 1e-12 * scale || hi < -h[k] - 1e-12 * scale {
            return false;
        }
    }
    let e = [v[1] - v[0], v[2] - v[1], v[0] - v[2]];
    // The triangle's normal.
    let n = e[0].cross(e[1]);
    if n != DVec3::ZERO {
        let d = n.dot(v[0]);
        let r = h.dot(n.abs());
        if d.abs() > r + tol(n) {
            return false;
        }
    }
    // Edge × box axis.
    for edge in e {
        for k in 0..3 {
            let mut axis = DVec3::ZERO;
            axis[(k + 1) % 3] = -edge[(k + 2) % 3];
            axis[(k + 2) % 3] = edge[(k + 1) % 3];
            // axis = e_k × edge
            if axis == DVec3::ZERO {
                continue;
            }
            let p = v.map(|x| x.dot(axis));
            let r = h.dot(axis.abs());
            let lo = p[0].min(p[1]).min(p[2]);
            let hi = p[0].max(p[1]).max(p[2]);
            let tol = tol(axis);
            if lo > r + tol || hi < -r - tol {
                return false;
            }
        }
    }
    true
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bvh::testutil::Rng;
    use crate::geom::predicates::sgn;
    use glam::Vec3;

    fn t(a: [f64; 3], b: [f64; 3], c: [f64; 3]) -> [DVec3; 3] {
        [DVec3::from(a), DVec3::from(b), DVec3::from(c)]
    }

    fn both(a: &[DVec3; 3], b: &[DVec3; 3]) -> bool {
        let r = triangles_intersect(a, b);
        // Symmetric, and independent of corner order.
        assert_eq!(r, triangles_intersect(b, a));
        assert_eq!(r, triangles_intersect(&[a[1], a[2], a[0]], &[b[2], b[0], b[1]]));
        assert_eq!(r, triangles_intersect(&[a[0], a[2], a[1]], b));
        r
    }

    fn scaled(x: &[DVec3; 3], s: f64, d: DVec3) -> [DVec3; 3] {
        x.map(|p| p * s + d)
    }

    #[test]
    fn crossing() {
        let a = t([0., 0., 0.], [2., 0., 0.], [0., 2., 0.]);
        let b = t([0.5, 0.5, -1.], [0.5, 0.5, 1.], [1.5, -1., 0.2]);
        assert!(both(&a, &b));
        // Piercing through the middle, no edge of a meets b but b's edge meets a.
        let c = t([0.3, 0.3, -1.], [0.4, 0.3, 1.], [0.35, 0.4, 1.]);
        assert!(both(&a, &c));
    }

    #[test]
    fn disjoint() {
        let a = t([0., 0., 0.], [1., 0., 0.], [0., 1., 0.]);
        assert!(!both(&a, &t([0., 0., 1.], [1., 0., 1.], [0., 1., 1.])));
        // Crosses a's plane but outside a.
        assert!(!both(&a, &t([0.6, 0.6, -1.], [0.6, 0.6, 1.], [2., 2., 0.])));
        // Just past the hypotenuse: 1e-16 apart in exact arithmetic.
        let e = 1e-15;
        assert!(!both(&a, &t([0.5 + e, 0.5 + e, -1.], [0.5 + e, 0.5 + e, 1.], [2., 2., 0.])));
    }

    #[test]
    fn touching_at_a_vertex_is_reported() {
        let a = t([0., 0., 0.], [1., 0., 0.], [0., 1., 0.]);
        // Shared corner, otherwise apart.
        assert!(both(&a, &t([0., 0., 0.], [-1., 0., 1.], [0., -1., 1.])));
        // b's corner on a's interior.
        assert!(both(&a, &t([0.25, 0.25, 0.], [0.25, 0.25, 1.], [0.5, 0.1, 1.])));
        // b's corner on a's edge (exactly: 0.5 is representable).
        assert!(both(&a, &t([0.5, 0.5, 0.], [0.5, 0.5, 1.], [1., 1., 1.])));
        // ... and a hair away.
        assert!(!both(&a, &t([0.5, 0.5 + 1e-16 * 8.0, 0.], [0.5, 0.6, 1.], [1., 1., 1.])));
    }

    #[test]
    fn touching_along_an_edge_is_reported() {
        let a = t([0., 0., 0.], [1., 0., 0.], [0., 1., 0.]);
        // Shared edge, folded up (neighbours on a mesh).
        assert!(both(&a, &t([0., 0., 0.], [1., 0., 0.], [0.5, 0., 1.])));
        // Shared edge, coplanar, on the other side.
        assert!(both(&a, &t([0., 0., 0.], [1., 0., 0.], [0.5, -1., 0.])));
        // Part of an edge in common, coplanar.
        assert!(both(&a, &t([0.5, 0., 0.], [3., 0., 0.], [2., -1., 0.])));
        // Edge lying on a's face, off the plane elsewhere.
        assert!(both(&a, &t([0.1, 0.1, 0.], [0.3, 0.1, 0.], [0.2, 0.2, 1.])));
    }

    #[test]
    fn coplanar() {
        let a = t([0., 0., 0.], [4., 0., 0.], [0., 4., 0.]);
        // Overlapping.
        assert!(both(&a, &t([1., 1., 0.], [5., 1., 0.], [1., -3., 0.])));
        // One inside the other (no edges crossing).
        assert!(both(&a, &t([0.5, 0.5, 0.], [1., 0.5, 0.], [0.5, 1., 0.])));
        // Disjoint.
        assert!(!both(&a, &t([3., 3., 0.], [5., 3., 0.], [3., 5., 0.])));
        // Coplanar in a tilted plane (x + y + z = 1), overlapping and disjoint.
        let p = t([1., 0., 0.], [0., 1., 0.], [0., 0., 1.]);
        assert!(both(&p, &t([0.5, 0.5, 0.], [0.5, 0., 0.5], [0., 0.5, 0.5])));
        assert!(!both(&p, &t([2., 0., -1.], [2., -1., 0.], [3., -1., -1.])));
    }

    /// Coplanar pairs that meet only where edges cross: no corner of either lies in the other
    /// (a hexagram), and two needles crossing away from all their corners. Only the proper
    /// crossings of the 2D segment test find these.
    #[test]
    fn coplanar_pairs_meeting_only_where_edges_cross() {
        let up = t([0., 0., 0.], [6., 0., 0.], [3., 6., 0.]);
        let down = t([0., 4., 0.], [3., -2., 0.], [6., 4., 0.]);
        assert!(both(&up, &down));
        // The same hexagram in the tilted plane z = x + y (every projection a proper triangle).
        let tilt = |x: &[DVec3; 3]| x.map(|p| DVec3::new(p.x, p.y, p.x + p.y));
        assert!(both(&tilt(&up), &tilt(&down)));
        // Moved apart within the plane: disjoint.
        assert!(!both(&up, &scaled(&down, 1.0, DVec3::new(9., 0., 0.))));
        let n1 = t([-1., 0., 0.], [1., 0., 0.], [0.5, 0., 0.]);
        let n2 = t([0.25, -1., 0.], [0.25, 1., 0.], [0.25, 0.5, 0.]);
        assert!(both(&n1, &n2));
        assert!(!both(&n1, &scaled(&n2, 1.0, DVec3::new(0., 1.5, 0.))));
    }

    /// A segment against a zero-area triangle (a needle on the y axis from 0 to 2): the closed
    /// sets meet when either one's end lies on the other, or they cross.
    #[test]
    fn segment_against_a_needle() {
        let needle = t([0., 0., 0.], [0., 1., 0.], [0., 2., 0.]);
        let v = DVec3::new;
        let meets = |p: DVec3, q: DVec3| {
            let r = segment_triangle(p, q, &needle);
            assert_eq!(r, segment_triangle(q, p, &needle), "{p} {q}");
            r
        };
        // The needle's end on the segment's interior, at either end of the needle.
        assert!(meets(v(-1., 0., 0.), v(1., 0., 0.)));
        assert!(meets(v(-1., 2., 0.), v(1., 2., 0.)));
        // Crossing its interior, and passing beyond its end.
        assert!(meets(v(-1., 1.5, 0.), v(1., 1.5, 0.)));
        assert!(!meets(v(-1., 2.5, 0.), v(1., 2.5, 0.)));
        // The segment's end on the needle's interior, and a hair short of it.
        assert!(meets(v(0., 0.5, 0.), v(1., 0.5, 0.)));
        assert!(!meets(v(1e-9, 0.5, 0.), v(1., 0.5, 0.)));
        // Skew: the lines pass at distance 1.
        assert!(!meets(v(-1., 1., 1.), v(1., 1., 1.)));
        // Along the needle's line, overlapping it and beyond it.
        assert!(meets(v(0., 1.5, 0.), v(0., 3., 0.)));
        assert!(!meets(v(0., 2.5, 0.), v(0., 3., 0.)));
    }

    #[test]
    fn zero_area_triangles() {
        let a = t([0., 0., 0.], [1., 0., 0.], [0., 1., 0.]);
        // A needle through a.
        let needle = t([0.2, 0.2, -1.], [0.2, 0.2, 1.], [0.2, 0.2, 0.5]);
        assert!(both(&a, &needle));
        // A needle beside it.
        assert!(!both(&a, &t([2., 2., -1.], [2., 2., 1.], [2., 2., 0.])));
        // A point triangle on a's face, and above it.
        assert!(both(&a, &t([0.2, 0.2, 0.], [0.2, 0.2, 0.], [0.2, 0.2, 0.])));
        assert!(!both(&a, &t([0.2, 0.2, 0.1], [0.2, 0.2, 0.1], [0.2, 0.2, 0.1])));
        // Two collinear segments on one line, overlapping and apart.
        let s1 = t([0., 0., 0.], [2., 2., 2.], [1., 1., 1.]);
        assert!(both(&s1, &t([1.5, 1.5, 1.5], [3., 3., 3.], [4., 4., 4.])));
        assert!(!both(&s1, &t([2.5, 2.5, 2.5], [3., 3., 3.], [4., 4., 4.])));
        // Two skew needles, crossing and not.
        assert!(both(&t([-1., 0., 0.], [1., 0., 0.], [0., 0., 0.]), &t([0., -1., 0.], [0., 1., 0.], [0., 1., 0.])));
        assert!(!both(&t([-1., 0., 0.], [1., 0., 0.], [0., 0., 0.]), &t([0., -1., 0.1], [0., 1., 0.1], [0., 1., 0.1])));
        // A needle lying in a's plane, crossing a's edge.
        assert!(both(&a, &t([-1., 0.5, 0.], [0.5, 0.5, 0.], [0., 0.5, 0.])));
    }

    #[test]
    fn huge_and_tiny_coordinates() {
        let cases: Vec<([DVec3; 3], [DVec3; 3], bool)> = vec![
            (t([0., 0., 0.], [2., 0., 0.], [0., 2., 0.]), t([0.5, 0.5, -1.], [0.5, 0.5, 1.], [1.5, -1., 0.2]), true),
            (t([0., 0., 0.], [1., 0., 0.], [0., 1., 0.]), t([0., 0., 0.], [-1., 0., 1.], [0., -1., 1.]), true),
            (t([0., 0., 0.], [1., 0., 0.], [0., 1., 0.]), t([0.6, 0.6, -1.], [0.6, 0.6, 1.], [2., 2., 0.]), false),
            (t([0., 0., 0.], [4., 0., 0.], [0., 4., 0.]), t([3., 3., 0.], [5., 3., 0.], [3., 5., 0.]), false),
        ];
        for s in [1e30, 1e-30, 3.0e38 / 8.0] {
            for (a, b, want) in &cases {
                let d = DVec3::new(s * 0.25, -s, s * 0.5);
                assert_eq!(both(&scaled(a, s, d), &scaled(b, s, d)), *want, "scale {s}");
            }
        }
        // A 1e-30 triangle touching a 1e30 one at the origin.
        let big = t([0., 0., 0.], [1e30, 0., 0.], [0., 1e30, 0.]);
        assert!(both(&big, &t([0., 0., 0.], [-1e-30, 0., 1e-30], [0., -1e-30, 1e-30])));
        assert!(!both(&big, &t([0., 0., 1e-30], [-1e-30, 0., 1e-30], [0., -1e-30, 1e-30])));
        assert!(both(&big, &t([1e-30, 1e-30, -1e-30], [1e-30, 1e-30, 1e-30], [2e-30, 1e-30, 1e-30])));
    }

    /// Small-integer corners: full of shared points, collinear and coplanar cases. The fast
    /// path must agree with the plain construction, be symmetric, and be order-independent.
    #[test]
    fn fast_path_equals_reference_on_degenerate_soup() {
        let mut rng = Rng(0x2545f4914f6cdd1d);
        let mut r = || (rng.next() % 4) as f64;
        let mut hits = 0;
        for _ in 0..200_000 {
            let mut p = || DVec3::new(r(), r(), r());
            let a = [p(), p(), p()];
            let b = [p(), p(), p()];
            let want = triangles_intersect_reference(&a, &b);
            assert_eq!(triangles_intersect(&a, &b), want, "{a:?} {b:?}");
            assert_eq!(triangles_intersect(&b, &a), want, "{a:?} {b:?}");
            assert_eq!(triangles_intersect(&[a[2], a[0], a[1]], &[b[0], b[2], b[1]]), want);
            for i in 0..3 {
                assert_eq!(plane_signs(&a, &b)[i], orient3d_sign(a[0], a[1], a[2], b[i]));
            }
            hits += want as usize;
        }
        assert!(hits > 10_000 && hits < 190_000, "{hits}");
    }

    /// The strict crossing case (both triangles cut by the other's plane, no corner on it),
    /// where `strictly_crossing_meet` answers alone: equal to the plain construction on
    /// small-integer corners (segments whose ends touch: orient3d zero) and on random ones
    /// (crossing and passing by), in every corner order.
    #[test]
    fn strict_crossings_equal_reference() {
        let mut rng = Rng(0x853c_49e6_748f_ea9b);
        let mut next = move || rng.next();
        let (mut strict, mut hits) = (0, 0);
        for k in 0..400_000 {
            let mut r = || if k % 2 == 0 { (next() % 7) as f64 } else { (next() % 1_000_003) as f64 * 1e-6 * 3.0 };
            let mut p = || DVec3::new(r(), r(), r());
            let a = [p(), p(), p()];
            let b = [p(), p(), p()];
            let (sa, sb) = (plane_signs(&b, &a), plane_signs(&a, &b));
            let crossing = |s: &[i8; 3]| s[0] * s[1] * s[2] != 0 && s[0] + s[1] + s[2] != 3 * s[0];
            if !(crossing(&sa) && crossing(&sb)) {
                continue;
            }
            strict += 1;
            let want = triangles_intersect_reference(&a, &b);
            hits += want as usize;
            let pos = |s: [i8; 3]| (0..3).fold(0, |m, k| m | ((s[k] > 0) as u32) << k);
            assert_eq!(strictly_crossing_meet::<false>(&a, &b, pos(sa), pos(sb)), want, "{a:?} {b:?}");
            for (a, b) in
                [(a, b), (b, a), ([a[1], a[2], a[0]], [b[0], b[2], b[1]]), ([a[0], a[2], a[1]], [b[2], b[1], b[0]])]
            {
                assert_eq!(triangles_intersect(&a, &b), want, "{a:?} {b:?}");
            }
        }
        // Both outcomes, many times each.
        assert!(strict > 20_000 && hits > 5_000 && strict - hits > 5_000, "{strict} {hits}");
    }

    /// The float filter of `plane_signs` never certifies a wrong sign: corners in the
    /// triangle's plane up to rounding, far from the origin and at scales from 1e-20 to 1e20,
    /// where the float determinant is mostly noise. The oracle is `robust` itself.
    #[test]
    fn plane_signs_equal_exact_signs_near_the_plane() {
        let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
        let mut u = move || (rng.next() >> 11) as f64 / (1u64 << 53) as f64;
        let c = |p: DVec3| robust::Coord3D { x: p.x, y: p.y, z: p.z };
        let mut uncertain = 0;
        for i in 0..60_000 {
            let s = [1.0, 1e-20, 1e20, 3.0][i % 4];
            let off = DVec3::splat([0.0, 1e3, -7e5][i % 3] * s);
            let r: [f64; 16] = std::array::from_fn(|_| u());
            let p = |k: usize| DVec3::new(r[k], r[k + 1], r[k + 2]) * s + off;
            let t = [p(0), p(3), p(6)];
            let q = |k: usize| t[0] + (t[1] - t[0]) * r[k] + (t[2] - t[0]) * r[k + 1];
            let b = [q(9), q(11), p(13)];
            let got = plane_signs(&t, &b);
            for k in 0..3 {
                let want = sgn(robust::orient3d(c(t[0]), c(t[1]), c(t[2]), c(b[k])));
                assert_eq!(got[k], want, "{t:?} {:?}", b[k]);
                let d = (b[k] - t[0]).dot((t[1] - t[0]).cross(t[2] - t[0]));
                uncertain += (-sgn(d) != want) as usize;
            }
        }
        // The float determinant alone gets many of these wrong: the filter had work to do.
        assert!(uncertain > 1000, "{uncertain}");
        // The worst case for one term of the bound: a plane that nearly contains an axis (the
        // normal's component on it is a cancellation, off by ε of its terms) and points far
        // along that axis, so that component's rounding dominates the determinant's error.
        for i in 0..60_000 {
            let k = i % 3;
            let s = [1e20, 1e-20, 1e10][i / 3 % 3];
            let r: [f64; 8] = std::array::from_fn(|_| u());
            let ulp = |x: f64| (x * 8.0).round() * f64::EPSILON;
            // An edge (a, m, m(1 + b)) in the axis order k, k + 1, k + 2: two such edges span
            // a plane whose normal's k component is m·m′(b′ − b), a few ulps of its terms.
            let e = |a: f64, m: f64, b: f64| {
                let mut v = DVec3::ZERO;
                v[k] = a;
                v[(k + 1) % 3] = m;
                v[(k + 2) % 3] = m * (1.0 + b);
                v
            };
            let t0 = DVec3::new(r[0], r[1], r[2]) * s;
            let t = [t0, t0 + e(r[3], 1.0, ulp(r[4] - 0.5)) * s, t0 + e(r[5], 1.0 + r[2], ulp(r[6] - 0.5)) * s];
            let mut far = DVec3::ZERO;
            far[k] = 1e3 * (1.0 + r[7]) * s;
            let b = [t0 + far, t0 - far, t[1] + far];
            let got = plane_signs(&t, &b);
            for j in 0..3 {
                let want = sgn(robust::orient3d(c(t[0]), c(t[1]), c(t[2]), c(b[j])));
                assert_eq!(got[j], want, "{t:?} {:?}", b[j]);
            }
        }
    }

    #[test]
    fn segment_and_box_helpers() {
        let tri = t([0., 0., 0.], [1., 0., 0.], [0., 1., 0.]);
        assert!(segment_triangle(DVec3::new(0.2, 0.2, -1.), DVec3::new(0.2, 0.2, 1.), &tri));
        assert!(segment_triangle(DVec3::new(0.2, 0.2, 0.), DVec3::new(0.2, 0.2, 1.), &tri));
        assert!(!segment_triangle(DVec3::new(0.2, 0.2, 0.1), DVec3::new(0.2, 0.2, 1.), &tri));
        let b = Aabb::new(Vec3::ZERO, Vec3::ONE);
        assert!(boxes_overlap(&b, &Aabb::new(Vec3::ONE, Vec3::splat(2.0))));
        assert!(!boxes_overlap(&b, &Aabb::new(Vec3::splat(1.01), Vec3::splat(2.0))));
        // Triangle whose bbox overlaps the box but which passes beside its corner.
        let diag = t([1.5, 0., 0.5], [0., 1.5, 0.5], [1.5, 1.5, 0.5]);
        assert!(triangle_box_overlap(&diag, &b));
        let diag = t([2.1, 0., 0.5], [0., 2.1, 0.5], [2.1, 2.1, 0.5]);
        assert!(!triangle_box_overlap(&diag, &b));
        // Touching the box's corner exactly.
        let touch = t([2.0, 0., 0.5], [0., 2.0, 0.5], [2.0, 2.0, 0.5]);
        assert!(triangle_box_overlap(&touch, &b));
        // Tilted plane passing beside the box.
        let tilt = t([3.1, 0., 0.], [0., 3.1, 0.], [0., 0., 3.1]);
        assert!(!triangle_box_overlap(&tilt, &b));
        assert!(triangle_box_overlap(&t([3., 0., 0.], [0., 3., 0.], [0., 0., 3.]), &b));
    }
}
