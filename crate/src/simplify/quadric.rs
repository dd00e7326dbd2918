//! Garland–Heckbert quadrics: the squared distance to a weighted set of planes, as one symmetric
//! 4×4 form, with the placement that minimises it.
//!
//! f64 throughout: errors a thousandth of the model apart must order correctly, and the
//! expanded form xᵀAx + 2bᵀx + c cancels about as many digits as the squared ratio of the
//! model's size to the error (in f32 that leaves noise below about 0.04% of the extent, where
//! fandisk's whole 10% run lives).

use glam::DVec3;

/// λ = REGULARIZE · trace(A) in the placement system. Measured: 1e-3 and above cost up to
/// 40% of max error on fandisk (it pulls vertices off creases); this small a λ only settles
/// the singular directions, and flat regions fall back to the best endpoint/midpoint.
const REGULARIZE: f64 = 1e-6;

/// Symmetric 4×4 quadric (upper triangle, row major) and the weight behind it (what the error
/// estimate divides by: the area of the planes, plus the border penalties' weights).
#[derive(Clone, Copy, Default, Debug)]
pub(crate) struct Quadric {
    q: [f64; 10],
    pub(crate) area: f64,
}

impl Quadric {
    /// `weight`·(n·x + d)² for a unit `n`; `area` is what the error estimate divides by.
    pub(crate) fn plane(n: DVec3, d: f64, weight: f64, area: f64) -> Quadric {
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

    pub(crate) fn add(&mut self, o: &Quadric) {
        for i in 0..10 {
            self.q[i] += o.q[i];
        }
        self.area += o.area;
    }

    pub(crate) fn sum(&self, o: &Quadric) -> Quadric {
        let mut s = *self;
        s.add(o);
        s
    }

    pub(crate) fn eval(&self, p: DVec3) -> f64 {
        let q = &self.q;
        let (x, y, z) = (p.x, p.y, p.z);
        let v = x * (x * q[0] + 2.0 * (y * q[1] + z * q[2] + q[3]))
            + y * (y * q[4] + 2.0 * (z * q[5] + q[6]))
            + z * (z * q[7] + 2.0 * q[8])
            + q[9];
        // Not `f64::max`: in WASM that is a call to libm's `fmax` (NaN rules), in the hottest
        // function of the simplifier. NaN still gives 0, as with `max`.
        if v > 0.0 {
            v
        } else {
            0.0
        }
    }

    /// The minimiser of Q(x) + λ|x − midpoint|² (well posed on flat and crease regions, where
    /// plain Q is singular, and it keeps vertices from sliding far along flat directions), or
    /// the best of `a`, `b` and their midpoint when even that system is singular.
    pub(crate) fn minimize(&self, a: DVec3, b: DVec3) -> DVec3 {
        let q = &self.q;
        let mid = (a + b) * 0.5;
        let tr = q[0] + q[4] + q[7];
        let lam = REGULARIZE * tr;
        let (m00, m01, m02, m11, m12, m22) = (q[0] + lam, q[1], q[2], q[4] + lam, q[5], q[7] + lam);
        // The symmetric system by its cofactors: one division, half the products of a general
        // inverse (this runs for every edge of every pass).
        let c00 = m11 * m22 - m12 * m12;
        let c01 = m02 * m12 - m01 * m22;
        let c02 = m01 * m12 - m02 * m11;
        let det = m00 * c00 + m01 * c01 + m02 * c02;
        if tr > 0.0 && det.abs() > 1e-12 * tr * tr * tr {
            let c11 = m00 * m22 - m02 * m02;
            let c12 = m01 * m02 - m00 * m12;
            let c22 = m00 * m11 - m01 * m01;
            let r = DVec3::new(lam * mid.x - q[3], lam * mid.y - q[6], lam * mid.z - q[8]);
            let inv = 1.0 / det;
            let x = DVec3::new(
                (c00 * r.x + c01 * r.y + c02 * r.z) * inv,
                (c01 * r.x + c11 * r.y + c12 * r.z) * inv,
                (c02 * r.x + c12 * r.y + c22 * r.z) * inv,
            );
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
    fn placement_solves_a_general_system_like_an_inverse() {
        // Three skew planes: the cofactor solve must agree with glam's inverse.
        let mut q = Quadric::default();
        for (n, d) in
            [(DVec3::new(1.0, 2.0, 0.5), -1.0), (DVec3::new(-0.3, 1.0, 2.0), 0.7), (DVec3::new(2.0, -1.0, 1.0), 0.2)]
        {
            q.add(&Quadric::plane(n.normalize(), d / n.length(), 1.5, 1.5));
        }
        let x = q.minimize(DVec3::ZERO, DVec3::ONE);
        let lam = REGULARIZE * (q.q[0] + q.q[4] + q.q[7]);
        let m = glam::DMat3::from_cols(
            DVec3::new(q.q[0] + lam, q.q[1], q.q[2]),
            DVec3::new(q.q[1], q.q[4] + lam, q.q[5]),
            DVec3::new(q.q[2], q.q[5], q.q[7] + lam),
        );
        let want = m.inverse() * (DVec3::new(-q.q[3], -q.q[6], -q.q[8]) + lam * DVec3::splat(0.5));
        assert!((x - want).length() < 1e-12 * want.length().max(1.0), "{x} vs {want}");
    }

    #[test]
    fn empty_quadric_falls_back_to_the_midpoint() {
        let p = Quadric::default().minimize(DVec3::ZERO, DVec3::X);
        assert_eq!(p, DVec3::new(0.5, 0.0, 0.0));
    }
}
