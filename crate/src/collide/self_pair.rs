//! One pair of a mesh's own triangles decided by `self_intersect`'s rule (see its module doc):
//! the fast path by what the two share, and the general construction (each edge split at the
//! shared part, against the other triangle) that it falls back to and is tested against.

use super::predicates::{collinear, segment_triangle, triangles_intersect};
use super::self_intersect::SelfStats;
use crate::geom::predicates::{orient2d_sign as o2, orient3d_sign, proj};
use crate::mesh::Mesh;
use glam::{DVec3, Vec3};

#[inline(always)]
pub(super) fn d3(t: &[Vec3; 3]) -> [DVec3; 3] {
    [t[0].as_dvec3(), t[1].as_dvec3(), t[2].as_dvec3()]
}

/// Whether triangles `s` and `t` of `mesh` are a self-intersecting pair (the module's rule).
pub fn pair_intersects(mesh: &Mesh, s: usize, t: usize) -> bool {
    s != t
        && decide(
            &mesh.triangles()[s],
            &mesh.corners(s),
            &mesh.triangles()[t],
            &mesh.corners(t),
            &mut SelfStats::default(),
        )
}

/// The fast path: classifies the pair by shared indices and decides it, falling back to the
/// general construction for zero-area triangles and collapsed ones.
#[inline]
pub(super) fn decide(ti: &[u32; 3], tc: &[Vec3; 3], ui: &[u32; 3], uc: &[Vec3; 3], stats: &mut SelfStats) -> bool {
    // Bit i: T's corner i is one of U's, `at[i]` the matching corner of U.
    let mut mask = 0u32;
    let mut at = [0usize; 3];
    for (i, v) in ti.iter().enumerate() {
        for (j, u) in ui.iter().enumerate() {
            if v == u {
                mask |= 1 << i;
                at[i] = j;
            }
        }
    }
    if mask == 0 {
        stats.exact_tests += 1;
        return triangles_intersect(&d3(tc), &d3(uc));
    }
    stats.neighbour_pairs += 1;
    let collapsed = |x: &[u32; 3]| x[0] == x[1] || x[1] == x[2] || x[2] == x[0];
    if collapsed(ti) || collapsed(ui) {
        return pair_intersects_general(ti, &d3(tc), ui, &d3(uc));
    }
    let (t, u) = (d3(tc), d3(uc));
    match mask.count_ones() {
        1 => {
            let i = mask.trailing_zeros() as usize;
            let j = at[i];
            let v = t[i];
            let (a, b) = (t[(i + 1) % 3], t[(i + 2) % 3]);
            let (c, d) = (u[(j + 1) % 3], u[(j + 2) % 3]);
            let sc = orient3d_sign(v, a, b, c);
            let sd = orient3d_sign(v, a, b, d);
            if sc == sd && sc != 0 {
                return false;
            }
            let sa = orient3d_sign(v, c, d, a);
            let sb = orient3d_sign(v, c, d, b);
            if sa == sb && sa != 0 {
                return false;
            }
            if sa == 0 && sb == 0 || sc == 0 && sd == 0 {
                // Coplanar, or one of them has no plane: the general construction.
                return pair_intersects_general(ti, &t, ui, &u);
            }
            // Both proper (a non-zero sign on each plane). Pieces of the edges outside v: the
            // far edges whole, the edges from v by their direction at v.
            segment_triangle(a, b, &u)
                || segment_triangle(c, d, &t)
                || (sa == 0 && in_cone(&u, v, a))
                || (sb == 0 && in_cone(&u, v, b))
                || (sc == 0 && in_cone(&t, v, c))
                || (sd == 0 && in_cone(&t, v, d))
        }
        2 => {
            let k = (!mask & 7).trailing_zeros() as usize;
            let a = t[k];
            let (v, w) = (t[(k + 1) % 3], t[(k + 2) % 3]);
            let b = u[3 - at[(k + 1) % 3] - at[(k + 2) % 3]];
            if orient3d_sign(v, w, a, b) != 0 {
                // Not coplanar, so both are proper and meet only on the line vw, which each
                // meets in the shared edge.
                return false;
            }
            match proper_projection(v, w, a) {
                // Coplanar: overlapping in area iff a and b are on the same side of vw.
                Some((k, s)) => {
                    let sb = o2(proj(v, k), proj(w, k), proj(b, k));
                    if sb == 0 {
                        pair_intersects_general(ti, &t, ui, &u)
                    } else {
                        sb == s
                    }
                }
                None => pair_intersects_general(ti, &t, ui, &u),
            }
        }
        _ => true,
    }
}

/// A coordinate projection in which triangle abc keeps a non-zero area, and its orientation
/// sign there; `None` for collinear corners.
#[inline]
fn proper_projection(a: DVec3, b: DVec3, c: DVec3) -> Option<(usize, i8)> {
    (0..3).find_map(|k| {
        let s = o2(proj(a, k), proj(b, k), proj(c, k));
        (s != 0).then_some((k, s))
    })
}

/// r on the closed segment pq, exactly (p = q allowed).
fn on_segment(r: DVec3, p: DVec3, q: DVec3) -> bool {
    r.cmpge(p.min(q)).all() && r.cmple(p.max(q)).all() && collinear(p, q, r)
}

/// For r on the line through z and c (both ≠ z): r on c's side of z. The line varies in some
/// coordinate where c differs from z, and there the sides are exact comparisons.
fn same_side(z: DVec3, c: DVec3, r: DVec3) -> bool {
    let k = (0..3).find(|&k| c[k] != z[k]).expect("c differs from z");
    (c[k] > z[k]) == (r[k] > z[k])
}

/// Whether the direction r − z (r ≠ z) enters the closed triangle `tri` at its corner z: lies
/// in its tangent cone there, spanned by the directions to its other corners (a wedge, a ray,
/// a line for a sliver with z inside it, or nothing for a point triangle).
fn in_cone(tri: &[DVec3; 3], z: DVec3, r: DVec3) -> bool {
    debug_assert!(tri.contains(&z) && r != z);
    let mut g = [DVec3::ZERO; 2];
    let mut n = 0;
    for &c in tri {
        if c != z && n < 2 {
            g[n] = c;
            n += 1;
        }
    }
    let ray = |c: DVec3| collinear(z, c, r) && same_side(z, c, r);
    match n {
        0 => false,
        1 => ray(g[0]),
        _ => {
            let (c, d) = (g[0], g[1]);
            if collinear(z, c, d) {
                if same_side(z, c, d) {
                    ray(c)
                } else {
                    collinear(z, c, r)
                }
            } else {
                if orient3d_sign(z, c, d, r) != 0 {
                    return false;
                }
                let (k, s) = proper_projection(z, c, d).expect("not collinear");
                let (zp, cp, dp, rp) = (proj(z, k), proj(c, k), proj(d, k), proj(r, k));
                o2(zp, cp, rp) * s >= 0 && o2(zp, rp, dp) * s >= 0
            }
        }
    }
}

/// The hull of the shared corners' positions.
#[derive(Clone, Copy)]
enum Hull {
    Point(DVec3),
    Segment(DVec3, DVec3),
}

/// Whether the closed segment pq (an edge of one triangle, C inside that triangle) has a point
/// outside C in the closed triangle `other` (which has C's corners among its own).
fn edge_meets_beyond(p: DVec3, q: DVec3, c: Hull, other: &[DVec3; 3]) -> bool {
    // Pieces starting at a corner z of C: (z, r] for each end r other than z.
    let from = |z: DVec3| (p != z && in_cone(other, z, p)) || (q != z && in_cone(other, z, q));
    match c {
        Hull::Point(z) => {
            if on_segment(z, p, q) {
                from(z)
            } else {
                segment_triangle(p, q, other)
            }
        }
        Hull::Segment(c0, c1) => {
            if collinear(c0, c1, p) && collinear(c0, c1, q) {
                // One line: order along a coordinate in which it varies.
                let k = (0..3).find(|&k| c0[k] != c1[k]).expect("a segment");
                let (cl, ch) = if c0[k] < c1[k] { (c0, c1) } else { (c1, c0) };
                let (el, eh) = if p[k] <= q[k] { (p, q) } else { (q, p) };
                let below = el[k] < cl[k]
                    && if eh[k] < cl[k] { segment_triangle(el, eh, other) } else { in_cone(other, cl, el) };
                let above = eh[k] > ch[k]
                    && if el[k] > ch[k] { segment_triangle(el, eh, other) } else { in_cone(other, ch, eh) };
                below || above
            } else if on_segment(c0, p, q) {
                // Not along C: the edge meets C at most at one of its corners (both lie in one
                // triangle, whose edges meet only at corners).
                from(c0)
            } else if on_segment(c1, p, q) {
                from(c1)
            } else {
                segment_triangle(p, q, other)
            }
        }
    }
}

/// The module's rule by the plain construction, for any pair (zero-area, collapsed, repeated
/// positions): every edge of each triangle, split at C, against the other triangle.
pub fn pair_intersects_general(ti: &[u32; 3], t: &[DVec3; 3], ui: &[u32; 3], u: &[DVec3; 3]) -> bool {
    // Distinct shared indices and their positions.
    let mut shared: [Option<(u32, DVec3)>; 3] = [None; 3];
    let mut n = 0;
    for i in 0..3 {
        if ui.contains(&ti[i]) && !shared[..n].iter().any(|s| s.is_some_and(|(k, _)| k == ti[i])) {
            shared[n] = Some((ti[i], t[i]));
            n += 1;
        }
    }
    let hull = match n {
        0 => return triangles_intersect(t, u),
        3 => return true,
        1 => Hull::Point(shared[0].unwrap().1),
        _ => {
            let (p, q) = (shared[0].unwrap().1, shared[1].unwrap().1);
            if p == q {
                Hull::Point(p)
            } else {
                Hull::Segment(p, q)
            }
        }
    };
    (0..3).any(|i| edge_meets_beyond(t[i], t[(i + 1) % 3], hull, u))
        || (0..3).any(|i| edge_meets_beyond(u[i], u[(i + 1) % 3], hull, t))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testing::single_part;

    fn v(x: f32, y: f32, z: f32) -> Vec3 {
        Vec3::new(x, y, z)
    }

    /// The pair (0, 1) of a two-triangle mesh, both ways round.
    fn pair(p: Vec<Vec3>, t0: [u32; 3], t1: [u32; 3]) -> bool {
        let m = single_part(p.clone(), vec![t0, t1]);
        let r = pair_intersects(&m, 0, 1);
        assert_eq!(r, pair_intersects(&m, 1, 0), "symmetric");
        let m2 = single_part(p, vec![[t0[1], t0[2], t0[0]], [t1[2], t1[1], t1[0]]]);
        assert_eq!(r, pair_intersects(&m2, 0, 1), "corner order");
        let g = pair_intersects_general(&m.triangles()[0], &d3(&m.corners(0)), &m.triangles()[1], &d3(&m.corners(1)));
        assert_eq!(r, g, "fast path equals the general construction");
        r
    }

    #[test]
    fn edge_neighbours() {
        let p = vec![v(0., 0., 0.), v(1., 0., 0.), v(0., 1., 0.), v(0.5, -1., 0.), v(0.5, 0.5, 1.), v(0.2, 0.2, 0.)];
        // Flat, folded up, folded down: skipped.
        assert!(!pair(p.clone(), [0, 1, 2], [1, 0, 3]));
        assert!(!pair(p.clone(), [0, 1, 2], [1, 0, 4]));
        // Folded flat onto the same side: they overlap in area.
        assert!(pair(p.clone(), [0, 1, 2], [1, 0, 5]));
        // Same orientation walk (inconsistent neighbours) changes nothing.
        assert!(!pair(p.clone(), [0, 1, 2], [0, 1, 3]));
        assert!(pair(p, [0, 1, 2], [0, 1, 5]));
    }

    #[test]
    fn vertex_neighbours() {
        let p = vec![
            v(0., 0., 0.),
            v(1., 0., 0.),
            v(0., 1., 0.),
            v(-1., 0., 0.5),
            v(0., -1., 0.5),
            v(0.5, 0.25, 0.), // 5: on T's face
            v(0.3, 0.3, -1.), // 6
            v(0.3, 0.3, 1.),  // 7
            v(-1., -1., 0.),  // 8: coplanar, on the other side
            v(1., 1., 0.),    // 9
            v(0.25, 0.5, 0.), // 10: on T's face
        ];
        // Meeting only at the shared vertex: skipped.
        assert!(!pair(p.clone(), [0, 1, 2], [0, 3, 4]));
        assert!(!pair(p.clone(), [0, 1, 2], [0, 8, 4]));
        // U's edge from v lies on T's face (vertex 5 on T): reported.
        assert!(pair(p.clone(), [0, 1, 2], [0, 5, 4]));
        // U pierces T.
        assert!(pair(p.clone(), [0, 1, 2], [0, 6, 7]));
        // Coplanar and overlapping: a fan folded onto itself.
        assert!(pair(p.clone(), [0, 1, 2], [0, 5, 10]));
        assert!(pair(p.clone(), [0, 1, 2], [0, 9, 8]));
        // Coplanar, touching T only at v from outside its angle.
        assert!(!pair(p, [0, 1, 2], [0, 8, 3]));
    }

    #[test]
    fn duplicates_and_strangers() {
        let p = vec![v(0., 0., 0.), v(1., 0., 0.), v(0., 1., 0.), v(0., 0., 1.), v(1., 1., 1.), v(0.25, 0.25, 0.)];
        assert!(pair(p.clone(), [0, 1, 2], [0, 1, 2]));
        assert!(pair(p.clone(), [0, 1, 2], [2, 1, 0]));
        // Nothing shared: the collide rule (touching counts).
        assert!(pair(p.clone(), [0, 1, 2], [5, 3, 4]));
        assert!(!pair(p, [0, 1, 2], [3, 4, 3]));
    }

    #[test]
    fn zero_area_triangles() {
        let p = vec![
            v(0., 0., 0.),
            v(2., 0., 0.),
            v(0., 2., 0.),
            v(1., 0., 0.),   // 3: middle of edge 0-1
            v(3., 0., 0.),   // 4: beyond 1 on the line
            v(0.5, 0.5, 0.), // 5: in T
            v(2., 0., -1.),  // 6
        ];
        // A sliver along the shared edge (T-junction filler): skipped.
        assert!(!pair(p.clone(), [0, 1, 2], [0, 3, 1]));
        assert!(!pair(p.clone(), [0, 1, 2], [3, 1, 0]));
        // A sliver sharing v and lying along T's edge beyond the shared part: reported.
        assert!(pair(p.clone(), [0, 1, 2], [0, 3, 3]));
        assert!(pair(p.clone(), [0, 1, 2], [0, 5, 5]));
        // Collapsed on the shared edge: its segment is the edge: skipped.
        assert!(!pair(p.clone(), [0, 1, 2], [0, 1, 1]));
        // A collapsed triangle from v: pointing away, skipped; along T's edge 0-1 (and on
        // past it), reported.
        assert!(!pair(p.clone(), [0, 1, 2], [0, 6, 6]));
        assert!(pair(p.clone(), [0, 1, 2], [0, 4, 4]));
        // A sliver 0-3-4 sharing 0 with T: its segment [0, 3] part is on T's edge beyond 0.
        assert!(pair(p.clone(), [0, 1, 2], [0, 3, 4]));
        // A sliver 1-4-3 sharing vertex 1: it covers [1, 3] inside T's edge beyond the shared
        // vertex.
        assert!(pair(p, [0, 1, 2], [1, 4, 3]));
    }

    #[test]
    fn unwelded_touching_is_reported() {
        // Two vertices at one position are two vertices.
        let p = vec![v(0., 0., 0.), v(1., 0., 0.), v(0., 1., 0.), v(0., 0., 0.), v(-1., 0., 1.), v(0., -1., 1.)];
        assert!(pair(p, [0, 1, 2], [3, 4, 5]));
    }
}
