//! Intersection segments: for an intersecting triangle pair, the segment where the two triangles
//! cross, so the curve where two surfaces meet can be drawn.
//!
//! # The rule
//! A pair gets a segment iff both triangles have a plane (three non-collinear corners), the
//! planes differ, and the common set of the two closed triangles has positive length. So, of the
//! pairs [`super::triangles_intersect`] reports:
//! - properly crossing pairs get one segment each;
//! - pairs meeting along a piece of line (an edge lying on the other's face, a shared edge of
//!   two non-coplanar triangles) get that piece: it is a contact line;
//! - **touching-only pairs** (the common set is one point: a shared corner, a corner on the
//!   other's face or edge, two edges crossing) get none: there is nothing to draw;
//! - **coplanar pairs** get none: their common set is an area, which the triangle highlight
//!   shows (a documented choice, not the overlap polygon's boundary);
//! - pairs with a zero-area triangle get none (its "plane" is undefined; it is a needle or a
//!   point, and the highlight shows it).
//!
//! So segments = pairs − touching-only − coplanar − zero-area pairs.
//!
//! # Exact classification, f64 construction
//! Which pairs get a segment, and which corner or edge crossing each end is, are decided by the
//! exact predicates alone (`geom::predicates::orient3d_sign`, the signs
//! [`super::triangles_intersect`] uses): no tolerance anywhere. Each triangle meets the other's
//! plane in an interval of the planes' common line L, whose ends are corners on that plane or
//! crossings of edges whose ends lie strictly on opposite sides. Two such points, X on a line
//! pq of A (p strictly off B's plane) and Y on a line rs of B (r strictly off A's plane), are
//! ordered along D = n_A × n_B (n the normals the orient3d signs are taken against) by
//!
//! `sign((X − Y)·D) = orient3d(p, q, r, s) · σ_B(p) · σ_A(r)`
//!
//! (expand det[p − s, q − s, r − s] with p − q ∥ X − p and r − s ∥ Y − r; the terms left are
//! (X − Y) against n_B·(p − X) and n_A·(r − Y)). The common set's ends are the ends of either
//! interval lying in the other (closed), found by those exact signs; two ends at one point are
//! one. Only then are the points **constructed, in f64**: an edge crossing is
//! `p + (q − p)·d_p / (d_p − d_q)` with the plane distances d in f64, its corners taken in a
//! fixed order so an edge shared by two triangles gives the same point bit for bit; a corner
//! on the plane is the corner itself. The ends are therefore within rounding of the true ones
//! (a few ulps of the coordinates), and a segment's two ends are always distinct points of L as
//! the exact order says, even where rounding brings them together.
//!
//! Corners are the world points of the exact test ([`super::world_point`]: `pose · v` in f64,
//! rounded to f32), so a segment is where the drawn, transformed triangles cross.

use super::world_point;
use crate::geom::predicates::orient3d_sign;
use crate::mesh::Mesh;
use glam::{DMat4, DVec3};

/// A point of L given by the exact predicates: the crossing of line `p`–`q` with the other
/// triangle's plane, `p` strictly off it (`q` may lie on it: then the point is `q`).
#[derive(Clone, Copy)]
struct OnLine {
    p: DVec3,
    q: DVec3,
    /// σ(p) against the other plane: −1 or 1.
    sp: i8,
    /// `q` lies on the other plane: the point is `q` itself.
    corner: bool,
}

/// The interval in which triangle `t` (plane signs `s` against the other triangle's plane, not
/// all zero, not all of one strict sign) meets the other plane: its two ends (equal for a
/// single corner on the plane).
fn interval(t: &[DVec3; 3], s: &[i8; 3]) -> [OnLine; 2] {
    // A corner strictly off the plane, to put on the line through an on-plane corner.
    let off = (0..3).find(|&i| s[i] != 0).expect("not all corners on the plane");
    let mut ends = Vec::with_capacity(3);
    for i in 0..3 {
        if s[i] == 0 {
            ends.push(OnLine { p: t[off], q: t[i], sp: s[off], corner: true });
        }
    }
    for i in 0..3 {
        let j = (i + 1) % 3;
        if s[i] * s[j] < 0 {
            ends.push(OnLine { p: t[i], q: t[j], sp: s[i], corner: false });
        }
    }
    // Two ends exactly (one corner on the plane and the opposite edge crossing; two crossings;
    // two corners on the plane), or one corner touching the plane with the others on one side.
    match ends[..] {
        [x] => [x, x],
        [x, y] => [x, y],
        _ => unreachable!("a triangle meets a plane it does not lie in at most twice"),
    }
}

/// sign((X − Y)·D) for X of A's interval and Y of B's (see the module doc).
#[inline]
fn order(x: &OnLine, y: &OnLine) -> i8 {
    orient3d_sign(x.p, x.q, y.p, y.q) * x.sp * y.sp
}

/// The f64 point of an interval end on the plane `(origin, n)` (`n` unnormalized).
fn construct(x: &OnLine, origin: DVec3, n: DVec3) -> DVec3 {
    if x.corner {
        return x.q;
    }
    // A fixed corner order: the same edge seen from both its triangles gives the same point.
    let (p, q) = if x.p.to_array() <= x.q.to_array() { (x.p, x.q) } else { (x.q, x.p) };
    let dp = n.dot(p - origin);
    let dq = n.dot(q - origin);
    let t = dp / (dp - dq);
    // The exact signs say the crossing is inside the edge; keep rounding from leaving it.
    p + (q - p) * t.clamp(0.0, 1.0)
}

/// `orient3d(t0, t1, t2, x)` for the corners of `x`.
fn signs(t: &[DVec3; 3], x: &[DVec3; 3]) -> [i8; 3] {
    [0, 1, 2].map(|i| orient3d_sign(t[0], t[1], t[2], x[i]))
}

fn one_side(s: &[i8; 3]) -> bool {
    (s[0] > 0 && s[1] > 0 && s[2] > 0) || (s[0] < 0 && s[1] < 0 && s[2] < 0)
}

/// The segment where closed triangles `a` and `b` cross, under the module's rule (`None`:
/// apart, touching at one point, coplanar, or a zero-area triangle). The ends are in no
/// particular order.
pub fn segment(a: &[DVec3; 3], b: &[DVec3; 3]) -> Option<[DVec3; 2]> {
    let sb = signs(a, b);
    let sa = signs(b, a);
    // All corners of one on the other's plane: coplanar, or the other has no plane.
    if one_side(&sa) || one_side(&sb) || sa == [0, 0, 0] || sb == [0, 0, 0] {
        return None;
    }
    let ia = interval(a, &sa);
    let ib = interval(b, &sb);
    // Ends of A's interval inside B's (closed), and of B's inside A's: the common set's ends.
    let mut ends: Vec<(bool, usize)> = Vec::with_capacity(4);
    for (k, x) in ia.iter().enumerate() {
        let (o0, o1) = (order(x, &ib[0]), order(x, &ib[1]));
        if o0 * o1 <= 0 {
            ends.push((true, k));
        }
    }
    for (k, y) in ib.iter().enumerate() {
        let (o0, o1) = (-order(&ia[0], y), -order(&ia[1], y));
        if o0 * o1 <= 0 {
            ends.push((false, k));
        }
    }
    // Two ends at one point of L are one; the common set has positive length iff two distinct
    // ends remain.
    let same = |u: (bool, usize), v: (bool, usize)| -> bool {
        match (u.0, v.0) {
            (true, false) => order(&ia[u.1], &ib[v.1]) == 0,
            (false, true) => order(&ia[v.1], &ib[u.1]) == 0,
            // Two ends of one interval: the same end, or the single-corner interval (the other
            // intervals' two ends are distinct points: the triangle has a plane).
            (true, true) => u.1 == v.1 || single(&ia),
            (false, false) => u.1 == v.1 || single(&ib),
        }
    };
    let first = *ends.first()?;
    let second = *ends.iter().find(|&&e| !same(first, e))?;
    let na = (a[1] - a[0]).cross(a[2] - a[0]);
    let nb = (b[1] - b[0]).cross(b[2] - b[0]);
    let point = |e: (bool, usize)| if e.0 { construct(&ia[e.1], b[0], nb) } else { construct(&ib[e.1], a[0], na) };
    Some([point(first), point(second)])
}

/// Both ends of an interval are one point (a single corner on the plane).
fn single(i: &[OnLine; 2]) -> bool {
    i[0].corner && i[1].corner && i[0].q == i[1].q
}

/// The segments of `pairs` (triangle of `a`, triangle of `b`) with both meshes at their poses,
/// in world coordinates: 6 floats per segment (two ends), in pair order, pairs without a
/// segment skipped.
pub fn segments(a: &Mesh, pose_a: DMat4, b: &Mesh, pose_b: DMat4, pairs: &[[u32; 2]]) -> Vec<f32> {
    let world = |m: &Mesh, pose: &DMat4, t: u32| m.corners(t as usize).map(|v| world_point(pose, v));
    let mut out = Vec::with_capacity(pairs.len() * 6);
    for &[ta, tb] in pairs {
        if let Some([p, q]) = segment(&world(a, &pose_a, ta), &world(b, &pose_b, tb)) {
            out.extend_from_slice(&[p.x as f32, p.y as f32, p.z as f32, q.x as f32, q.y as f32, q.z as f32]);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::collide::{brute_force, triangles_intersect};
    use crate::testing::{cube, single_part};
    use glam::Vec3;

    fn t(a: [f64; 3], b: [f64; 3], c: [f64; 3]) -> [DVec3; 3] {
        [DVec3::from(a), DVec3::from(b), DVec3::from(c)]
    }

    /// The segment as (lower end, upper end) lexicographically, checked symmetric and
    /// independent of corner order.
    fn seg(a: &[DVec3; 3], b: &[DVec3; 3]) -> Option<[DVec3; 2]> {
        let sort = |s: Option<[DVec3; 2]>| s.map(|[p, q]| if p.to_array() <= q.to_array() { [p, q] } else { [q, p] });
        let r = sort(segment(a, b));
        for other in [segment(b, a), segment(&[a[1], a[2], a[0]], &[b[0], b[2], b[1]]), segment(&[a[0], a[2], a[1]], b)]
        {
            let o = sort(other);
            assert_eq!(r.is_some(), o.is_some(), "{a:?} {b:?}");
            if let (Some(r), Some(o)) = (r, o) {
                let near = |x: [DVec3; 2], y: [DVec3; 2]| x[0].distance(y[0]) < 1e-12 && x[1].distance(y[1]) < 1e-12;
                assert!(near(r, o) || near(r, [o[1], o[0]]), "{r:?} {o:?}");
            }
        }
        r
    }

    fn close(p: DVec3, want: [f64; 3]) -> bool {
        p.distance(DVec3::from(want)) < 1e-12
    }

    #[test]
    fn two_crossing_unit_triangles_give_the_analytic_segment() {
        // a in z = 0; b in the plane x = 0.25, reaching from z = −1 to z = 1 over y ∈ [−1, 2].
        let a = t([0., 0., 0.], [1., 0., 0.], [0., 1., 0.]);
        let b = t([0.25, -1., -1.], [0.25, 2., -1.], [0.25, 0.5, 1.]);
        // L: x = 0.25, z = 0; a spans y ∈ [0, 0.75] there; b at z = 0 spans y ∈ [−0.25, 1.25].
        let [p, q] = seg(&a, &b).expect("crossing");
        assert!(close(p, [0.25, 0., 0.]) && close(q, [0.25, 0.75, 0.]), "{p} {q}");
        // b narrower than a along L: b's own interval.
        let b = t([0.25, 0.1, -1.], [0.25, 0.3, -1.], [0.25, 0.2, 1.]);
        let [p, q] = seg(&a, &b).unwrap();
        assert!(close(p, [0.25, 0.15, 0.]) && close(q, [0.25, 0.25, 0.]), "{p} {q}");
        // Tilted: b through the origin in the plane x = z, crossing a along y ∈ [0, 1] at x = 0.
        let b = t([-1., -1., -1.], [1., -1., 1.], [0., 3., 0.]);
        let [p, q] = seg(&a, &b).unwrap();
        assert!(close(p, [0., 0., 0.]) && close(q, [0., 1., 0.]), "{p} {q}");
    }

    #[test]
    fn touching_coplanar_and_zero_area_pairs_get_none() {
        let a = t([0., 0., 0.], [1., 0., 0.], [0., 1., 0.]);
        let cases = [
            // Shared corner.
            t([0., 0., 0.], [-1., 0., 1.], [0., -1., 1.]),
            // A corner on a's face.
            t([0.25, 0.25, 0.], [0.25, 0.25, 1.], [0.5, 0.1, 1.]),
            // A corner on a's edge.
            t([0.5, 0.5, 0.], [0.5, 0.5, 1.], [1., 1., 1.]),
            // An edge crossing a's edge at one point (b stands on the far side of the hypotenuse).
            t([0.5, 0.5, -1.], [0.5, 0.5, 1.], [2., 2., 0.]),
            // Coplanar overlap.
            t([0.2, 0.2, 0.], [2., 0.2, 0.], [0.2, 2., 0.]),
            // A needle through a.
            t([0.2, 0.2, -1.], [0.2, 0.2, 1.], [0.2, 0.2, 0.5]),
        ];
        for b in &cases {
            assert!(triangles_intersect(&a, b), "{b:?} is reported");
            assert!(seg(&a, b).is_none(), "{b:?} has no segment");
        }
    }

    #[test]
    fn contact_lines_are_segments() {
        let a = t([0., 0., 0.], [1., 0., 0.], [0., 1., 0.]);
        // An edge of b lying on a's face: that edge.
        let b = t([0.1, 0.1, 0.], [0.3, 0.1, 0.], [0.2, 0.2, 1.]);
        let [p, q] = seg(&a, &b).unwrap();
        assert!(close(p, [0.1, 0.1, 0.]) && close(q, [0.3, 0.1, 0.]), "{p} {q}");
        // A shared edge, folded (neighbours across a seam).
        let b = t([0., 0., 0.], [1., 0., 0.], [0.5, 0., 1.]);
        let [p, q] = seg(&a, &b).unwrap();
        assert!(close(p, [0., 0., 0.]) && close(q, [1., 0., 0.]), "{p} {q}");
        // b's edge on a's plane, partly over a: clipped to a.
        let b = t([-1., 0.5, 0.], [0.25, 0.5, 0.], [0., 0.5, 1.]);
        let [p, q] = seg(&a, &b).unwrap();
        assert!(close(p, [0., 0.5, 0.]) && close(q, [0.25, 0.5, 0.]), "{p} {q}");
    }

    use crate::testing::Rng;

    /// Distance of p from the closed triangle t (brute force over its plane and edges).
    fn distance_to_triangle(p: DVec3, t: &[DVec3; 3]) -> f64 {
        let c = crate::geom::closest::closest_on_triangle(p, t[0], t[1], t[2]);
        p.distance(c)
    }

    /// Generic random triangles: a segment exactly when they intersect (no touching or coplanar
    /// pairs occur), with both ends on both triangles.
    #[test]
    fn random_pairs_segment_iff_intersecting_and_ends_on_both() {
        let mut r = Rng(0x9e3779b97f4a7c15);
        let mut hits = 0;
        for _ in 0..50_000 {
            let mut p = || DVec3::new(r.unit(), r.unit(), r.unit());
            let a = [p(), p(), p()];
            let b = [p(), p(), p()];
            let s = segment(&a, &b);
            assert_eq!(s.is_some(), triangles_intersect(&a, &b), "{a:?} {b:?}");
            if let Some([p, q]) = s {
                hits += 1;
                for e in [p, q] {
                    assert!(
                        distance_to_triangle(e, &a) < 1e-9 && distance_to_triangle(e, &b) < 1e-9,
                        "{a:?} {b:?} {e}"
                    );
                }
            }
        }
        assert!(hits > 1000, "{hits}");
    }

    /// Small-integer corners (full of touching, coplanar and degenerate cases): a segment only
    /// for intersecting pairs, with ends on both triangles and apart.
    #[test]
    fn degenerate_soup_segments_are_on_both_triangles() {
        let mut r = Rng(0x2545f4914f6cdd1d);
        let (mut with, mut without) = (0, 0);
        for _ in 0..100_000 {
            let mut p = || DVec3::new((r.next() % 4) as f64, (r.next() % 4) as f64, (r.next() % 4) as f64);
            let a = [p(), p(), p()];
            let b = [p(), p(), p()];
            let hit = triangles_intersect(&a, &b);
            match seg(&a, &b) {
                Some([p, q]) => {
                    assert!(hit, "{a:?} {b:?}");
                    assert!(p != q, "{a:?} {b:?}");
                    for e in [p, q, (p + q) * 0.5] {
                        assert!(
                            distance_to_triangle(e, &a) < 1e-12 && distance_to_triangle(e, &b) < 1e-12,
                            "{a:?} {b:?} {e}"
                        );
                    }
                    with += 1;
                }
                None => without += hit as usize,
            }
        }
        assert!(with > 1000 && without > 1000, "{with} {without}");
    }

    /// Sphere radius 1 through the plane y = h: one closed loop of length ≈ 2π·√(1 − h²), one
    /// segment per pair (no vertex lies on the plane).
    #[test]
    fn a_sphere_through_a_plane_is_a_closed_loop_of_length_two_pi_r() {
        let text = crate::testing::uv_sphere_obj(96, 48);
        let sphere =
            crate::obj::load(text.as_bytes(), &crate::MaterialLibraries::default(), &mut crate::Progress::none())
                .unwrap()
                .mesh;
        let h = 0.3f32;
        let plane = single_part(
            // (Its diagonal off the sphere's meridians: a meridian on it would give touching pairs.)
            vec![Vec3::new(-2., h, -2.3), Vec3::new(2.1, h, -2.), Vec3::new(2., h, 2.2), Vec3::new(-2.2, h, 2.)],
            vec![[0, 1, 2], [0, 2, 3]],
        );
        let pairs = brute_force(&sphere, DMat4::IDENTITY, &plane, DMat4::IDENTITY).pairs;
        let flat = segments(&sphere, DMat4::IDENTITY, &plane, DMat4::IDENTITY, &pairs);
        assert_eq!(flat.len(), pairs.len() * 6, "one segment per pair");
        let ends: Vec<DVec3> = flat.chunks(3).map(|c| Vec3::from_slice(c).as_dvec3()).collect();
        let length: f64 = ends.chunks(2).map(|s| s[0].distance(s[1])).sum();
        let r = (1.0 - (h as f64).powi(2)).sqrt();
        let want = 2.0 * std::f64::consts::PI * r;
        assert!((length / want - 1.0).abs() < 2e-3, "length {length} vs {want}");
        // Closed: every end meets exactly one other end (the neighbour's), up to f32 rounding.
        for (i, e) in ends.iter().enumerate() {
            let near = ends.iter().enumerate().filter(|&(j, f)| j != i && e.distance(*f) < 1e-6).count();
            assert_eq!(near, 1, "end {i} at {e}");
            assert!(((e.x * e.x + e.z * e.z).sqrt() - r).abs() < 1e-2 && (e.y - h as f64).abs() < 1e-6);
        }
    }

    /// A cube resting on a plane and a cube dipped into it: the resting one's pairs are all
    /// coplanar or touching (no segment), the dipped one's crossing pairs each get one.
    #[test]
    fn segment_count_is_pairs_minus_touching_and_coplanar() {
        let plane = single_part(
            vec![Vec3::new(-3., 0., -3.), Vec3::new(3., 0., -3.), Vec3::new(3., 0., 3.), Vec3::new(-3., 0., 3.)],
            vec![[0, 2, 1], [0, 3, 2]],
        );
        // [0, 1]³ standing on y = 0: its bottom face is coplanar, its side faces meet the plane
        // along their bottom edges (contact lines: one segment per side triangle that owns such
        // an edge).
        // (Off the plane's diagonal x = z, so one plane triangle holds it all.)
        let resting = cube(1.0, Vec3::new(0.5, 0.0, -2.0));
        let pairs = brute_force(&resting, DMat4::IDENTITY, &plane, DMat4::IDENTITY).pairs;
        let wa: Vec<_> = (0..12).map(|t| resting.corners(t).map(|v| v.as_dvec3())).collect();
        let mut coplanar = 0;
        let mut touching = 0;
        for &[i, _] in &pairs {
            let ys = wa[i as usize].map(|p| p.y);
            if ys == [0.0; 3] {
                coplanar += 1;
            } else if ys.iter().filter(|&&y| y == 0.0).count() == 1 {
                touching += 1;
            }
        }
        let flat = segments(&resting, DMat4::IDENTITY, &plane, DMat4::IDENTITY, &pairs);
        assert!(coplanar > 0 && touching > 0);
        assert_eq!(flat.len() / 6, pairs.len() - coplanar - touching);
        // The contact lines are the four bottom edges, once each.
        assert_eq!(flat.len() / 6, 4);
        let mut length = 0.0;
        for s in flat.chunks(6) {
            assert_eq!((s[1], s[4]), (0.0, 0.0));
            length += Vec3::from_slice(&s[0..3]).distance(Vec3::from_slice(&s[3..6]));
        }
        assert!((length - 4.0).abs() < 1e-6, "{length}");

        // Dipped 0.25 deep, moved off every plane vertex and edge: every pair crosses.
        let dipped = DMat4::from_translation(DVec3::new(0.3, -0.25, 0.4));
        let c = brute_force(&resting, dipped, &plane, DMat4::IDENTITY);
        let flat = segments(&resting, dipped, &plane, DMat4::IDENTITY, &c.pairs);
        assert_eq!(flat.len() / 6, c.pairs.len());
        let length: f32 = flat.chunks(6).map(|s| Vec3::from_slice(&s[0..3]).distance(Vec3::from_slice(&s[3..6]))).sum();
        // The square outline at y = 0, split where the plane's diagonal crosses it: 4 units.
        assert!((length - 4.0).abs() < 1e-5, "{length}");
    }
}
