//! Exact orientation signs: one filtered `orient3d` for every caller (collision, the line
//! queries), `orient2d` on coordinate projections, and the symbolically perturbed sign of a
//! line against a directed edge ([`edge_sign`]). Every sign is the true one for the given f64
//! coordinates: the float determinant when Shewchuk's static error bound certifies it, else
//! the adaptive exact evaluation of crate `robust`.

use glam::DVec3;

#[inline]
fn c3(p: DVec3) -> robust::Coord3D<f64> {
    robust::Coord3D { x: p.x, y: p.y, z: p.z }
}

/// -1, 0 or 1.
#[inline]
pub fn sgn(x: f64) -> i8 {
    (x > 0.0) as i8 - (x < 0.0) as i8
}

/// Shewchuk's first error bound for orient3d: `(7 + 56ε)ε`, ε = 2⁻⁵³.
pub const O3D_BOUND: f64 = (7.0 + 56.0 * f64::EPSILON / 2.0) * (f64::EPSILON / 2.0);

/// Whether a float determinant `det` with permanent `perm` (the sum of the absolute values of
/// its terms) has a certain sign: above the error bound, with `perm` clear of the underflow
/// range (where the bound means nothing); NaN and infinities fall through.
#[inline(always)]
pub fn o3d_certain(det: f64, perm: f64) -> bool {
    let bound = O3D_BOUND * perm;
    // `&`, not `&&`: three comparisons and no branch, where the callers test several at once.
    (det.abs() > bound) & (perm > 1e-250) & (perm < 1e300)
}

/// Sign of orient3d(a, b, c, d) = det[a − d, b − d, c − d], exactly (the float determinant when
/// the static bound certifies it, inlined: the common case).
#[inline(always)]
pub fn orient3d_sign(a: DVec3, b: DVec3, c: DVec3, d: DVec3) -> i8 {
    let ad = a - d;
    let bd = b - d;
    let cd = c - d;
    let bxcy = bd.x * cd.y;
    let cxby = cd.x * bd.y;
    let cxay = cd.x * ad.y;
    let axcy = ad.x * cd.y;
    let axby = ad.x * bd.y;
    let bxay = bd.x * ad.y;
    let det = ad.z * (bxcy - cxby) + bd.z * (cxay - axcy) + cd.z * (axby - bxay);
    let perm = (bxcy.abs() + cxby.abs()) * ad.z.abs()
        + (cxay.abs() + axcy.abs()) * bd.z.abs()
        + (axby.abs() + bxay.abs()) * cd.z.abs();
    if o3d_certain(det, perm) {
        return sgn(det);
    }
    orient3d_exact(a, b, c, d)
}

/// The slow path, kept out of line so the filter above stays small where it is inlined.
#[inline(never)]
fn orient3d_exact(a: DVec3, b: DVec3, c: DVec3, d: DVec3) -> i8 {
    sgn(robust::orient3d(c3(a), c3(b), c3(c), c3(d)))
}

/// Sign of the 2D orientation of (a, b, c), exactly.
#[inline]
pub fn orient2d_sign(a: [f64; 2], b: [f64; 2], c: [f64; 2]) -> i8 {
    sgn(robust::orient2d(
        robust::Coord { x: a[0], y: a[1] },
        robust::Coord { x: b[0], y: b[1] },
        robust::Coord { x: c[0], y: c[1] },
    ))
}

/// The projection dropping axis `k` (0: (y, z), 1: (z, x), 2: (x, y)): cyclic, so it keeps the
/// 3D handedness.
#[inline]
pub fn proj(p: DVec3, k: usize) -> [f64; 2] {
    match k {
        0 => [p.y, p.z],
        1 => [p.z, p.x],
        _ => [p.x, p.y],
    }
}

/// Sign of orient2d of the projections dropping axis `k`: equals the sign of
/// det[e_k, a − c, b − c] exactly.
#[inline]
pub fn orient2d_drop(k: usize, a: DVec3, b: DVec3, c: DVec3) -> i8 {
    orient2d_sign(proj(a, k), proj(b, k), proj(c, k))
}

#[inline]
fn cmp_sign(a: f64, b: f64) -> i8 {
    (a > b) as i8 - (a < b) as i8
}

/// Exact, symbolically perturbed sign of orient3d(P, Q, u, v) = det[P − v, Q − v, u − v]: which
/// side of the line PQ the directed edge uv passes. The line is perturbed as
/// `P + (ε, ε², ε³)`, `Q + (ε⁵, ε¹⁰, ε¹⁵)` (ε → 0⁺); the sign is that of the first non-zero
/// coefficient of the resulting polynomial in ε, each one an exact orient3d, orient2d or
/// coordinate comparison. It is antisymmetric (`edge_sign(P,Q,u,v) = −edge_sign(P,Q,v,u)`), so
/// the two triangles on an edge see opposite signs, and it is 0 only when `u == v`.
pub fn edge_sign(p: DVec3, q: DVec3, u: DVec3, v: DVec3) -> i8 {
    let s = orient3d_sign(p, q, u, v);
    if s != 0 {
        return s;
    }
    edge_sign_perturbed(p, q, u, v)
}

/// The perturbation terms of [`edge_sign`] (rare: the line meets the edge's line).
#[inline(never)]
fn edge_sign_perturbed(p: DVec3, q: DVec3, u: DVec3, v: DVec3) -> i8 {
    // Degrees 1, 2, 3: det[e_k, Q − v, u − v].
    for k in 0..3 {
        let s = orient2d_drop(k, q, u, v);
        if s != 0 {
            return s;
        }
    }
    // w = u − v; sign(w_k) exactly.
    let w = |k: usize| cmp_sign(u[k], v[k]);
    // Degree 5: Q_x term −det[e_x, P − v, u − v]; 7: (P_y, Q_x) = −w_z; 8: (P_z, Q_x) = w_y.
    let s = -orient2d_drop(0, p, u, v);
    if s != 0 {
        return s;
    }
    if w(2) != 0 {
        return -w(2);
    }
    if w(1) != 0 {
        return w(1);
    }
    // Degree 10: Q_y; 11: (P_x, Q_y) = w_z; 13: (P_z, Q_y) = −w_x.
    let s = -orient2d_drop(1, p, u, v);
    if s != 0 {
        return s;
    }
    if w(2) != 0 {
        return w(2);
    }
    if w(0) != 0 {
        return -w(0);
    }
    // Degree 15: Q_z; 16: (P_x, Q_z) = −w_y; 17: (P_y, Q_z) = w_x.
    let s = -orient2d_drop(2, p, u, v);
    if s != 0 {
        return s;
    }
    if w(1) != 0 {
        return -w(1);
    }
    w(0)
}

#[cfg(test)]
mod tests {
    use super::*;

    use crate::testing::Rng;

    /// `robust`'s adaptive orient3d alone: the reference the filter must agree with.
    fn exact_orient3d(a: DVec3, b: DVec3, c: DVec3, d: DVec3) -> i8 {
        sgn(robust::orient3d(c3(a), c3(b), c3(c), c3(d)))
    }

    /// The filter never disagrees with the exact predicate: on random points, on nearly
    /// coplanar ones (a fourth point in the plane of three, rounded), on integer grids (exact
    /// zeros), at extreme scales where the float determinant underflows or overflows, and at
    /// scales where the coordinates are far from 1 (so a permanent with a sum for a product
    /// is far too small a bound).
    #[test]
    fn filtered_orient3d_equals_exact() {
        let mut r = Rng(0x2545f4914f6cdd1d);
        let mut zeros = 0;
        for i in 0..100_000 {
            let scale = [1.0, 1e-160, 1e150, 3e-300, 1.0, 1e4, 3e-4][i % 7];
            let p = |r: &mut Rng| DVec3::new(r.unit(), r.unit(), r.unit()) * scale;
            let (a, b, c) = (p(&mut r), p(&mut r), p(&mut r));
            let d = match i % 3 {
                0 => p(&mut r),
                // In the plane of a, b, c up to rounding.
                1 => a + (b - a) * r.unit() + (c - a) * r.unit(),
                _ => DVec3::new(r.small(), r.small(), r.small()),
            };
            let (a, b, c) = if i % 3 == 2 {
                let mut g = || DVec3::new(r.small(), r.small(), r.small());
                (g(), g(), g())
            } else {
                (a, b, c)
            };
            let s = orient3d_sign(a, b, c, d);
            assert_eq!(s, exact_orient3d(a, b, c, d), "{a} {b} {c} {d}");
            zeros += (s == 0) as usize;
        }
        assert!(zeros > 1000, "{zeros}");
    }

    /// With a, b and d at one height only the third term of the permanent is non-zero, so it
    /// alone must bound the error: a, b, d nearly collinear (d on the segment ab, rounded) and
    /// c off their plane, at scales where a product of coordinates is far from their sum.
    #[test]
    fn filtered_orient3d_equals_exact_when_one_term_carries_the_permanent() {
        let mut r = Rng(0x9e3779b97f4a7c15);
        let mut float_wrong = 0;
        for i in 0..60_000 {
            let scale = [1e4, 3e7, 1e-3][i % 3];
            let z = r.unit() * scale;
            let a = DVec3::new(r.unit() * scale, r.unit() * scale, z);
            let b = DVec3::new(r.unit() * scale, r.unit() * scale, z);
            let mut d = a + (b - a) * r.unit();
            d.z = z;
            let c = DVec3::new(r.unit(), r.unit(), 1.0 + r.unit()) * scale;
            let want = exact_orient3d(a, b, c, d);
            assert_eq!(orient3d_sign(a, b, c, d), want, "{a} {b} {c} {d}");
            float_wrong += (sgn((a - d).dot((b - d).cross(c - d))) != want) as usize;
        }
        assert!(float_wrong > 100, "the float determinant is not fooled: {float_wrong}");
    }

    /// The filter is Shewchuk's bound, not a looser one (every sign it could certify would go
    /// the slow way: right, but the exact path on every call) nor a tighter one (unproven):
    /// (7 + 56ε)ε with ε = 2⁻⁵³ is 7·2⁻⁵³ + 7·2⁻¹⁰³, exact in f64; past it either sign is
    /// certain, at it neither, and never where `perm` is in the underflow or overflow range.
    #[test]
    fn the_filter_certifies_every_sign_past_shewchuks_bound() {
        assert_eq!(O3D_BOUND, 7.0 * 2f64.powi(-53) + 7.0 * 2f64.powi(-103));
        for perm in [1e-200, 1e-3, 1.0, 3.5e7, 1e290] {
            let at = O3D_BOUND * perm;
            for det in [at, -at] {
                assert!(o3d_certain(det * (1.0 + 1e-12), perm), "{det} {perm}");
                assert!(!o3d_certain(det, perm) && !o3d_certain(det * (1.0 - 1e-12), perm), "{det} {perm}");
            }
        }
        for perm in [1e-260, 1e305, f64::INFINITY, f64::NAN] {
            assert!(!o3d_certain(perm, perm) && !o3d_certain(-perm, perm), "{perm}");
        }
    }

    #[test]
    fn edge_sign_is_antisymmetric_and_only_zero_on_a_point_edge() {
        let mut rng = Rng(99);
        for _ in 0..20000 {
            let mut pick = || DVec3::new(rng.small(), rng.small(), rng.small());
            let (p, q, u, v) = (pick(), pick(), pick(), pick());
            if p == q {
                continue;
            }
            let s = edge_sign(p, q, u, v);
            assert_eq!(s, -edge_sign(p, q, v, u));
            assert_eq!(s == 0, u == v);
        }
    }

    /// The perturbed det[P′ − v, Q′ − v, u − v] expanded by multilinearity, each coefficient a
    /// plain 3×3 determinant of small integers (exact in f64), in the order of its degree in ε:
    /// an oracle written apart from `edge_sign_perturbed`'s hand-derived chain of signs.
    fn expanded_perturbed_sign(p: DVec3, q: DVec3, u: DVec3, v: DVec3) -> (i8, Option<usize>) {
        let e = [DVec3::X, DVec3::Y, DVec3::Z];
        let det = |a: DVec3, b: DVec3, c: DVec3| a.dot(b.cross(c));
        let (pv, qv, w) = (p - v, q - v, u - v);
        // P + Σ ε^(k+1) e_k and Q + Σ ε^(5(m+1)) e_m: every product has its own degree.
        let mut terms = vec![(0, det(pv, qv, w))];
        for k in 0..3 {
            terms.push((k + 1, det(e[k], qv, w)));
            terms.push((5 * (k + 1), det(pv, e[k], w)));
            for m in 0..3 {
                terms.push((k + 1 + 5 * (m + 1), det(e[k], e[m], w)));
            }
        }
        terms.sort_by_key(|t| t.0);
        terms.iter().find(|t| t.1 != 0.0).map_or((0, None), |t| (sgn(t.1), Some(t.0)))
    }

    /// Antisymmetry alone holds for a wrong order or sign of the terms too; this pins each one.
    #[test]
    fn edge_sign_is_the_first_nonzero_term_of_the_perturbed_determinant() {
        let mut rng = Rng(0x5eed);
        // How often each degree decided: every one that can. 6, 12 and 18 are det[e_k, e_k, w];
        // 7, 8 and 13 are −w_z, w_y, −w_x, so once they are zero w is, and 11 and 15–17 with it.
        let mut decided = [0usize; 19];
        for i in 0..60_000 {
            let c = |r: &mut Rng| (r.next() % 5) as f64 - 2.0;
            let pick = |r: &mut Rng| match i % 3 {
                0 => DVec3::new(r.small(), r.small(), r.small()),
                _ => DVec3::new(c(r), c(r), c(r)),
            };
            let (mut p, mut q, mut u, v) = (pick(&mut rng), pick(&mut rng), pick(&mut rng), pick(&mut rng));
            if i % 3 == 2 {
                // All four on one lattice line: the terms past Q's first.
                let d = DVec3::new(rng.small(), rng.small(), rng.small()) - 1.0;
                (p, q, u) = (v + d * c(&mut rng), v + d * c(&mut rng), v + d * c(&mut rng));
            }
            if p == q {
                continue;
            }
            let (want, degree) = expanded_perturbed_sign(p, q, u, v);
            assert_eq!(edge_sign(p, q, u, v), want, "{p} {q} {u} {v}");
            if let Some(d) = degree {
                decided[d] += 1;
            }
        }
        for d in [0, 1, 2, 3, 5, 7, 8, 10, 13] {
            assert!(decided[d] >= 20, "degree {d}: {decided:?}");
        }
    }
}
