//! Rays and lines against boxes and triangles. The picking ray is f32 (Möller–Trumbore); the
//! volume sampler's lines are decided exactly elsewhere (`predicates::edge_sign`), so their box
//! test here only has to be conservative.

use glam::{DVec3, Vec3};

/// Ray slab test against the box [min, max], t in [0, tmax]; returns the entry t.
#[inline]
pub fn ray_box(min: Vec3, max: Vec3, o: Vec3, inv: Vec3, tmax: f32) -> Option<f32> {
    let t1 = (min - o) * inv;
    let t2 = (max - o) * inv;
    // NaN (0 * inf on a face) is dropped by min/max in favour of the other operand.
    let tn = t1.min(t2);
    let tf = t1.max(t2);
    let enter = tn.max_element().max(0.0);
    let exit = tf.min_element().min(tmax);
    // A little slack: Möller–Trumbore's edge-inclusive hits must not be culled by rounding.
    (enter <= exit * (1.0 + 4.0 * f32::EPSILON) + f32::MIN_POSITIVE).then_some(enter)
}

/// Whether the line o + t·d (all t) meets the box [min, max], padded so that rounding never
/// drops a box the exact line touches.
#[inline]
pub fn line_meets_box(min: Vec3, max: Vec3, o: DVec3, d: DVec3, inv: DVec3) -> bool {
    let mut lo = f64::NEG_INFINITY;
    let mut hi = f64::INFINITY;
    for k in 0..3 {
        let bmin = min[k] as f64;
        let bmax = max[k] as f64;
        let pad = 1e-9 * (bmin.abs() + bmax.abs() + o[k].abs()) + 1e-300;
        let (bmin, bmax) = (bmin - pad, bmax + pad);
        if d[k] == 0.0 {
            if o[k] < bmin || o[k] > bmax {
                return false;
            }
        } else {
            let t1 = (bmin - o[k]) * inv[k];
            let t2 = (bmax - o[k]) * inv[k];
            let (a, b) = if t1 <= t2 { (t1, t2) } else { (t2, t1) };
            lo = lo.max(a);
            hi = hi.min(b);
        }
    }
    lo <= hi + 1e-9 * (lo.abs() + hi.abs())
}

/// Möller–Trumbore, both faces, t >= 0, inclusive edges; `d` need not be unit.
#[inline]
pub fn ray_triangle(o: Vec3, d: Vec3, a: Vec3, b: Vec3, c: Vec3) -> Option<f32> {
    let e1 = b - a;
    let e2 = c - a;
    let pv = d.cross(e2);
    let det = e1.dot(pv);
    if det == 0.0 || !det.is_finite() {
        return None;
    }
    let inv = 1.0 / det;
    let tv = o - a;
    let u = tv.dot(pv) * inv;
    if !(0.0..=1.0).contains(&u) {
        return None;
    }
    let qv = tv.cross(e1);
    let v = d.dot(qv) * inv;
    if v < 0.0 || u + v > 1.0 {
        return None;
    }
    let t = e2.dot(qv) * inv;
    (t >= 0.0).then_some(t)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ray_hits_inside_edges_and_misses_outside() {
        let (a, b, c) = (Vec3::ZERO, Vec3::X, Vec3::Y);
        let o = Vec3::new(0.25, 0.25, 2.0);
        assert_eq!(ray_triangle(o, -Vec3::Z, a, b, c), Some(2.0));
        // From behind (both faces), on an edge, and pointing away.
        assert_eq!(ray_triangle(Vec3::new(0.25, 0.25, -1.0), Vec3::Z, a, b, c), Some(1.0));
        assert_eq!(ray_triangle(Vec3::new(0.5, 0.0, 1.0), -Vec3::Z, a, b, c), Some(1.0));
        assert_eq!(ray_triangle(o, Vec3::Z, a, b, c), None);
        assert_eq!(ray_triangle(Vec3::new(0.6, 0.6, 1.0), -Vec3::Z, a, b, c), None);
    }

    #[test]
    fn box_slabs() {
        let (lo, hi) = (Vec3::ZERO, Vec3::ONE);
        let o = Vec3::new(-1.0, 0.5, 0.5);
        assert_eq!(ray_box(lo, hi, o, Vec3::ONE / Vec3::X, f32::INFINITY), Some(1.0));
        assert_eq!(ray_box(lo, hi, o, Vec3::ONE / -Vec3::X, f32::INFINITY), None);
        assert_eq!(ray_box(lo, hi, o, Vec3::ONE / Vec3::X, 0.5), None);
        // A line meets the box in both directions; one on a face counts.
        let od = o.as_dvec3();
        assert!(line_meets_box(lo, hi, od, -DVec3::X, DVec3::ONE / -DVec3::X));
        assert!(line_meets_box(lo, hi, DVec3::new(0.5, 1.0, -3.0), DVec3::Z, DVec3::ONE / DVec3::Z));
        assert!(!line_meets_box(lo, hi, DVec3::new(0.5, 1.1, -3.0), DVec3::Z, DVec3::ONE / DVec3::Z));
    }
}
