//! f32 quadrics for the fast engine, over positions rescaled so the model fits [-1, 1]³ about
//! its bbox centre (the rescale is what keeps f32's digits where the errors are: the constant
//! term stays under 3 and the errors that order collapses sit far above its rounding).
//! Half the memory of the f64 form (`super::super::quadric`), which is what a pass streams.

use glam::Vec3;

/// λ = REGULARIZE · trace(A) in the placement system, as in the f64 form: it settles the
/// singular directions of flat and crease regions without pulling vertices off creases.
const REGULARIZE: f32 = 1e-5;

/// Symmetric 4×4 quadric (upper triangle, row major) and the weight behind it (area plus
/// border penalties: what an error divides by).
#[derive(Clone, Copy, Default, Debug, PartialEq)]
pub(super) struct Quadric {
    q: [f32; 10],
    pub(super) w: f32,
}

impl Quadric {
    /// `weight`·(n·x + d)² for a unit `n`.
    pub(super) fn plane(n: Vec3, d: f32, weight: f32) -> Quadric {
        let (a, b, c, w) = (n.x, n.y, n.z, weight);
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
            w,
        }
    }

    #[inline]
    pub(super) fn add(&mut self, o: &Quadric) {
        for i in 0..10 {
            self.q[i] += o.q[i];
        }
        self.w += o.w;
    }

    #[inline]
    pub(super) fn sum(&self, o: &Quadric) -> Quadric {
        let mut s = *self;
        s.add(o);
        s
    }

    /// The first coefficient's bits (`ahead.rs` loads the quadric's first line with it).
    #[inline]
    pub(super) fn first_bits(&self) -> u32 {
        self.q[0].to_bits()
    }

    /// Q(p), never negative (the expanded form's rounding can dip below 0 on a plane).
    #[inline]
    pub(super) fn eval(&self, p: Vec3) -> f32 {
        let q = &self.q;
        let (x, y, z) = (p.x, p.y, p.z);
        let v = x * (x * q[0] + 2.0 * (y * q[1] + z * q[2] + q[3]))
            + y * (y * q[4] + 2.0 * (z * q[5] + q[6]))
            + z * (z * q[7] + 2.0 * q[8])
            + q[9];
        // Comparisons, not `f32::max` (a libm call in WASM).
        if v > 0.0 {
            v
        } else {
            0.0
        }
    }

    /// Q(p) over the weight: a weighted mean squared distance to the merged planes.
    #[inline]
    #[cfg(test)]
    pub(super) fn error(&self, p: Vec3) -> f32 {
        if self.w > 0.0 {
            self.eval(p) / self.w
        } else {
            0.0
        }
    }

    /// The minimiser of Q(x) + λ|x − mid|², or `None` when even that system is singular.
    #[inline]
    pub(super) fn minimize(&self, mid: Vec3) -> Option<Vec3> {
        let q = &self.q;
        let tr = q[0] + q[4] + q[7];
        let lam = REGULARIZE * tr;
        let (m00, m01, m02, m11, m12, m22) = (q[0] + lam, q[1], q[2], q[4] + lam, q[5], q[7] + lam);
        let c00 = m11 * m22 - m12 * m12;
        let c01 = m02 * m12 - m01 * m22;
        let c02 = m01 * m12 - m02 * m11;
        let det = m00 * c00 + m01 * c01 + m02 * c02;
        if !(tr > 0.0 && det.abs() > 1e-9 * tr * tr * tr) {
            return None;
        }
        let c11 = m00 * m22 - m02 * m02;
        let c12 = m01 * m02 - m00 * m12;
        let c22 = m00 * m11 - m01 * m01;
        let r = Vec3::new(lam * mid.x - q[3], lam * mid.y - q[6], lam * mid.z - q[8]);
        let inv = 1.0 / det;
        let x = Vec3::new(
            (c00 * r.x + c01 * r.y + c02 * r.z) * inv,
            (c01 * r.x + c11 * r.y + c12 * r.z) * inv,
            (c02 * r.x + c12 * r.y + c22 * r.z) * inv,
        );
        x.is_finite().then_some(x)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn zero_on_its_planes_and_the_squared_distance_off_them() {
        let q = Quadric::plane(Vec3::Z, -0.5, 2.0);
        assert_eq!(q.eval(Vec3::new(0.3, -0.2, 0.5)), 0.0);
        assert!((q.eval(Vec3::new(0.0, 0.0, 1.0)) - 0.5).abs() < 1e-6);
        assert!((q.error(Vec3::new(0.0, 0.0, 1.0)) - 0.25).abs() < 1e-6);
        assert_eq!(Quadric::default().error(Vec3::ONE), 0.0, "no weight, no error");
    }

    #[test]
    fn placement_finds_the_corner_of_three_planes_and_none_on_nothing() {
        let mut q = Quadric::plane(Vec3::X, -0.1, 1.0);
        q.add(&Quadric::plane(Vec3::Y, -0.2, 1.0));
        let two = q;
        q.add(&Quadric::plane(Vec3::Z, 0.3, 1.0));
        let p = q.minimize(Vec3::ZERO).unwrap();
        assert!((p - Vec3::new(0.1, 0.2, -0.3)).length() < 1e-4, "{p}");
        assert_eq!(two.sum(&Quadric::default()), two);
        assert_eq!(Quadric::default().minimize(Vec3::ZERO), None);
    }
}
