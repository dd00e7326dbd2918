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
    (det > bound || -det > bound) && perm > 1e-250 && perm < 1e300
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

    struct Rng(u64);
    impl Rng {
        fn next(&mut self) -> u64 {
            self.0 ^= self.0 << 13;
            self.0 ^= self.0 >> 7;
            self.0 ^= self.0 << 17;
            self.0
        }
        fn small(&mut self) -> f64 {
            (self.next() % 3) as f64
        }
        fn unit(&mut self) -> f64 {
            (self.next() >> 11) as f64 / (1u64 << 53) as f64
        }
    }

    /// The filter never disagrees with the exact predicate: on random points, on nearly
    /// coplanar ones (a fourth point in the plane of three, rounded), on integer grids (exact
    /// zeros) and at extreme scales where the float determinant underflows or overflows.
    #[test]
    fn filtered_orient3d_equals_exact() {
        let mut r = Rng(0x2545f4914f6cdd1d);
        let exact = |a, b, c, d| sgn(robust::orient3d(c3(a), c3(b), c3(c), c3(d)));
        let mut zeros = 0;
        for i in 0..100_000 {
            let scale = [1.0, 1e-160, 1e150, 3e-300, 1.0][i % 5];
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
            assert_eq!(s, exact(a, b, c, d), "{a} {b} {c} {d}");
            zeros += (s == 0) as usize;
        }
        assert!(zeros > 1000, "{zeros}");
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
}
