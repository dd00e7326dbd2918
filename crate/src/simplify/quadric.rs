//! Garland–Heckbert quadrics: the squared distance to a weighted set of planes, as one symmetric
//! 4×4 form, with the placement that minimises it.
//!
//! f64 throughout: errors a thousandth of the model apart must order correctly, and the
//! expanded form xᵀAx + 2bᵀx + c cancels about as many digits as the squared ratio of the
//! model's size to the error (in f32 that leaves noise below about 0.04% of the extent, where
//! fandisk's whole 10% run lives).

use glam::{DMat3, DVec3};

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
        v.max(0.0)
    }

    /// The minimiser of Q(x) + λ|x − midpoint|² (well posed on flat and crease regions, where
    /// plain Q is singular, and it keeps vertices from sliding far along flat directions), or
    /// the best of `a`, `b` and their midpoint when even that system is singular.
    pub(crate) fn minimize(&self, a: DVec3, b: DVec3) -> DVec3 {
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
}
