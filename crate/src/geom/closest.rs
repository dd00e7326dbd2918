//! Closest points, in f64 (the corners are f32, so their differences are exact in f64 and the
//! only rounding is in the final products).

use glam::{DVec3, Vec3};

/// Closest point of triangle abc to p (Ericson, Real-Time Collision Detection 5.1.5). A
/// zero-area triangle is treated as the best of its three sides.
pub fn closest_on_triangle(p: DVec3, a: DVec3, b: DVec3, c: DVec3) -> DVec3 {
    closest_feature_on_triangle(p, a, b, c).0
}

/// Where on a triangle its closest point lies: a corner (0, 1, 2 for a, b, c), an edge (k from
/// corner k to corner k + 1 mod 3), or the open face.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Feature {
    Corner(u8),
    Edge(u8),
    Face,
}

/// [`closest_on_triangle`] and the feature the point is on, from the same Voronoi-region tests
/// (a corner is returned as the corner itself, bit for bit).
pub fn closest_feature_on_triangle(p: DVec3, a: DVec3, b: DVec3, c: DVec3) -> (DVec3, Feature) {
    let ab = b - a;
    let ac = c - a;
    let ap = p - a;
    let d1 = ab.dot(ap);
    let d2 = ac.dot(ap);
    if d1 <= 0.0 && d2 <= 0.0 {
        return (a, Feature::Corner(0));
    }
    let bp = p - b;
    let d3 = ab.dot(bp);
    let d4 = ac.dot(bp);
    if d3 >= 0.0 && d4 <= d3 {
        return (b, Feature::Corner(1));
    }
    let vc = d1 * d4 - d3 * d2;
    if vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 {
        let den = d1 - d3;
        let v = if den != 0.0 { d1 / den } else { 0.0 };
        return (a + ab * v, Feature::Edge(0));
    }
    let cp = p - c;
    let d5 = ab.dot(cp);
    let d6 = ac.dot(cp);
    if d6 >= 0.0 && d5 <= d6 {
        return (c, Feature::Corner(2));
    }
    let vb = d5 * d2 - d1 * d6;
    if vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 {
        let den = d2 - d6;
        let w = if den != 0.0 { d2 / den } else { 0.0 };
        return (a + ac * w, Feature::Edge(2));
    }
    let va = d3 * d6 - d5 * d4;
    if va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0 {
        let den = (d4 - d3) + (d5 - d6);
        let w = if den != 0.0 { (d4 - d3) / den } else { 0.0 };
        return (b + (c - b) * w, Feature::Edge(1));
    }
    let den = va + vb + vc;
    if den == 0.0 || !den.is_finite() {
        // Degenerate (zero-area) triangle: the best of its three edges.
        let cands = [closest_on_segment(p, a, b), closest_on_segment(p, b, c), closest_on_segment(p, c, a)];
        let k = (0..3).min_by(|&x, &y| (cands[x] - p).length_squared().total_cmp(&(cands[y] - p).length_squared()));
        let k = k.unwrap_or(0);
        return (cands[k], Feature::Edge(k as u8));
    }
    let inv = 1.0 / den;
    let v = vb * inv;
    let w = vc * inv;
    (a + ab * v + ac * w, Feature::Face)
}

/// Closest point of segment ab to p.
pub fn closest_on_segment(p: DVec3, a: DVec3, b: DVec3) -> DVec3 {
    let ab = b - a;
    let l = ab.length_squared();
    if l == 0.0 {
        return a;
    }
    a + ab * ((p - a).dot(ab) / l).clamp(0.0, 1.0)
}

/// Squared distance from p to the box [min, max] (0 inside).
#[inline]
pub fn box_dist2(min: Vec3, max: Vec3, p: DVec3) -> f64 {
    let d = (min.as_dvec3() - p).max(DVec3::ZERO).max(p - max.as_dvec3());
    d.length_squared()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn regions_of_a_triangle() {
        let (a, b, c) = (DVec3::ZERO, DVec3::X, DVec3::Y);
        // Interior, each vertex region, each edge region.
        assert_eq!(closest_on_triangle(DVec3::new(0.25, 0.25, 1.0), a, b, c), DVec3::new(0.25, 0.25, 0.0));
        assert_eq!(closest_on_triangle(DVec3::new(-1.0, -1.0, 0.0), a, b, c), a);
        assert_eq!(closest_on_triangle(DVec3::new(2.0, -0.5, 0.0), a, b, c), b);
        assert_eq!(closest_on_triangle(DVec3::new(-0.5, 2.0, 0.0), a, b, c), c);
        assert_eq!(closest_on_triangle(DVec3::new(0.5, -1.0, 0.0), a, b, c), DVec3::new(0.5, 0.0, 0.0));
        assert_eq!(closest_on_triangle(DVec3::new(-1.0, 0.5, 0.0), a, b, c), DVec3::new(0.0, 0.5, 0.0));
        assert_eq!(closest_on_triangle(DVec3::new(1.0, 1.0, 0.0), a, b, c), DVec3::new(0.5, 0.5, 0.0));
        let f = |q: DVec3| closest_feature_on_triangle(q, a, b, c).1;
        assert_eq!(f(DVec3::new(0.25, 0.25, 1.0)), Feature::Face);
        assert_eq!(f(DVec3::new(2.0, -0.5, 0.0)), Feature::Corner(1));
        assert_eq!(f(DVec3::new(-0.5, 2.0, 0.0)), Feature::Corner(2));
        assert_eq!(f(DVec3::new(0.5, -1.0, 0.0)), Feature::Edge(0));
        assert_eq!(f(DVec3::new(1.0, 1.0, 0.0)), Feature::Edge(1));
        assert_eq!(f(DVec3::new(-1.0, 0.5, 0.0)), Feature::Edge(2));
        // A zero-area triangle is its longest side.
        let q = closest_on_triangle(DVec3::new(1.0, 1.0, 0.0), a, DVec3::new(2.0, 0.0, 0.0), b);
        assert_eq!(q, DVec3::new(1.0, 0.0, 0.0));
    }

    #[test]
    fn box_distance() {
        let (lo, hi) = (Vec3::ZERO, Vec3::ONE);
        assert_eq!(box_dist2(lo, hi, DVec3::splat(0.5)), 0.0);
        assert_eq!(box_dist2(lo, hi, DVec3::new(3.0, 0.5, -1.0)), 5.0);
    }
}
