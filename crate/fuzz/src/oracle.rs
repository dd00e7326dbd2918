//! An oracle for "do two closed triangles share a point" that shares nothing with
//! `collide::predicates`: separating axes on integer coordinates, exact in i128.
//!
//! Why it is complete. The triangles A, B are convex and compact, so they are disjoint iff 0 is
//! not in D = A − B = conv{aᵢ − bⱼ}, iff some axis s separates the projections of A and B.
//! Let V be A's edges, B's edges and the nine differences aᵢ − bⱼ, N the cross products of two
//! members of V, and W the cross products n × v (n in N, v in V). The axis needed is:
//! - D a point (both triangles points): that point w = a − b, in V;
//! - D on a line not through 0 (direction d, an edge): (d × w) × d, in W; on a line through 0
//!   but missing it: d, in V;
//! - D in a plane (normal m = u × v for two edges spanning it, in N) not through 0: m; through
//!   0 but missing it: an edge normal of the polygon D, m × e with e an edge of A or B (the
//!   edges of a Minkowski sum of coplanar polygons are translates of theirs), in W;
//! - D full-dimensional: a facet normal, A's or B's normal or eA × eB, in N.
//!
//! Any axis that separates proves disjointness, so testing V ∪ N ∪ W (1,725 axes) is exact.
//! Coordinates must be integers of magnitude at most 2^29: then V fits 2^30, N 2^61, W 2^92
//! and each projection 2^123, inside i128 with no overflow. [`to_lattice`] finds such integers
//! for f64 coordinates that are all multiples of one power of two, or says they do not exist.

/// Integer corners of a triangle.
pub type Tri = [[i128; 3]; 3];

const LIMIT_BITS: i32 = 29;

fn sub(a: [i128; 3], b: [i128; 3]) -> [i128; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

fn cross(a: [i128; 3], b: [i128; 3]) -> [i128; 3] {
    [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
}

fn dot(a: [i128; 3], b: [i128; 3]) -> i128 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn separates(s: [i128; 3], a: &Tri, b: &Tri) -> bool {
    let pa = a.map(|p| dot(p, s));
    let pb = b.map(|p| dot(p, s));
    let (lo_a, hi_a) = (pa.iter().min().unwrap(), pa.iter().max().unwrap());
    let (lo_b, hi_b) = (pb.iter().min().unwrap(), pb.iter().max().unwrap());
    hi_a < lo_b || hi_b < lo_a
}

/// Whether the closed triangles (zero-area ones as the segment or point they span) meet.
/// Coordinates must satisfy |x| ≤ 2^29 (what [`to_lattice`] returns).
pub fn triangles_meet(a: &Tri, b: &Tri) -> bool {
    let mut v = Vec::with_capacity(15);
    for i in 0..3 {
        v.push(sub(a[(i + 1) % 3], a[i]));
        v.push(sub(b[(i + 1) % 3], b[i]));
        for &bj in b {
            v.push(sub(a[i], bj));
        }
    }
    if v.iter().any(|&s| separates(s, a, b)) {
        return false;
    }
    for i in 0..v.len() {
        for j in i + 1..v.len() {
            let n = cross(v[i], v[j]);
            if n == [0; 3] {
                continue;
            }
            if separates(n, a, b) || v.iter().any(|&e| separates(cross(n, e), a, b)) {
                return false;
            }
        }
    }
    true
}

/// The exponent of the lowest set bit of a finite, non-zero f64, and its odd mantissa.
fn odd_parts(x: f64) -> (i64, i32) {
    let bits = x.to_bits();
    let exp = ((bits >> 52) & 0x7ff) as i32;
    let frac = (bits & ((1u64 << 52) - 1)) as i64;
    let (mut m, mut e) = if exp == 0 { (frac, -1074) } else { (frac | (1i64 << 52), exp - 1075) };
    let tz = m.trailing_zeros() as i32;
    m >>= tz;
    e += tz;
    (if x < 0.0 { -m } else { m }, e)
}

/// The coordinates scaled by one power of two to integers of magnitude ≤ 2^29, or `None` when
/// their binary digits span more than that (or one is not finite).
pub fn to_lattice(coords: &[f64]) -> Option<Vec<i128>> {
    let parts: Vec<Option<(i64, i32)>> =
        coords.iter().map(|&x| if x == 0.0 { None } else { Some(odd_parts(x)) }).collect();
    if coords.iter().any(|x| !x.is_finite()) {
        return None;
    }
    let Some(low) = parts.iter().flatten().map(|&(_, e)| e).min() else {
        return Some(vec![0; coords.len()]);
    };
    let mut out = Vec::with_capacity(coords.len());
    for p in &parts {
        let Some((m, e)) = *p else {
            out.push(0);
            continue;
        };
        let shift = e - low;
        let bits = 64 - m.unsigned_abs().leading_zeros() as i32 + shift;
        if bits > LIMIT_BITS {
            return None;
        }
        out.push((m as i128) << shift);
    }
    Some(out)
}

/// Two triangles of f64 corners as integer triangles on one common lattice, when one exists.
pub fn lattice_pair(a: &[[f64; 3]; 3], b: &[[f64; 3]; 3]) -> Option<(Tri, Tri)> {
    let flat: Vec<f64> = a.iter().chain(b).flatten().copied().collect();
    let l = to_lattice(&flat)?;
    let tri = |o: usize| -> Tri { [0, 1, 2].map(|i| [l[o + 3 * i], l[o + 3 * i + 1], l[o + 3 * i + 2]]) };
    Some((tri(0), tri(9)))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn t(p: [[i128; 3]; 3]) -> Tri {
        p
    }

    #[test]
    fn closed_form_cases() {
        let base = t([[0, 0, 0], [4, 0, 0], [0, 4, 0]]);
        // Crossing, touching at a vertex, on an edge, coplanar overlap, apart, parallel planes.
        assert!(triangles_meet(&base, &t([[1, 1, -1], [1, 1, 1], [2, 2, 5]])));
        assert!(triangles_meet(&base, &t([[4, 0, 0], [5, 0, 1], [5, 1, 1]])));
        assert!(triangles_meet(&base, &t([[2, 0, 0], [2, -1, 1], [2, -1, -1]])));
        assert!(triangles_meet(&base, &t([[1, 1, 0], [5, 1, 0], [1, 5, 0]])));
        assert!(!triangles_meet(&base, &t([[3, 3, 0], [5, 3, 0], [3, 5, 0]])));
        assert!(!triangles_meet(&base, &t([[0, 0, 1], [4, 0, 1], [0, 4, 1]])));
        // Degenerate: a segment through the face, a point on it, a point beside it, parallel
        // segments on one line apart and touching.
        assert!(triangles_meet(&base, &t([[1, 1, -1], [1, 1, 1], [1, 1, 1]])));
        assert!(triangles_meet(&base, &t([[1, 1, 0], [1, 1, 0], [1, 1, 0]])));
        assert!(!triangles_meet(&base, &t([[3, 3, 0], [3, 3, 0], [3, 3, 0]])));
        let seg = |x0: i128, x1: i128| t([[x0, 9, 9], [x1, 9, 9], [x1, 9, 9]]);
        assert!(!triangles_meet(&seg(0, 1), &seg(2, 3)));
        assert!(triangles_meet(&seg(0, 2), &seg(2, 3)));
        // Parallel segments on two lines, and skew segments passing apart.
        assert!(!triangles_meet(&seg(0, 3), &t([[0, 9, 10], [3, 9, 10], [3, 9, 10]])));
        assert!(!triangles_meet(&t([[0, 0, 0], [2, 0, 0], [2, 0, 0]]), &t([[1, 1, 1], [1, -1, 1], [1, -1, 1]])));
    }

    #[test]
    fn lattice_scales_by_one_power_of_two() {
        assert_eq!(to_lattice(&[0.5, -1.25, 0.0, 3.0]), Some(vec![2, -5, 0, 12]));
        assert_eq!(to_lattice(&[1e-30, 1.0]), None);
        assert_eq!(to_lattice(&[f64::NAN]), None);
        assert_eq!(to_lattice(&[0.0, -0.0]), Some(vec![0, 0]));
        assert_eq!(to_lattice(&[(1u64 << 29) as f64]), Some(vec![1]));
        assert_eq!(to_lattice(&[(1u64 << 29) as f64, 1.0]), None);
    }
}
