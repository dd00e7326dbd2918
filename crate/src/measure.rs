//! Measuring between models: the clearance of two posed models (their minimum distance and
//! the closest point on each) and the distance of each vertex of one mesh to another's surface
//! (the A/B colour ramp).
//!
//! # Clearance
//! Both trees descended together, as `collide::bvtt`, in A's frame (B's node boxes mapped by
//! `pose_a⁻¹ · pose_b`, in f64, into boxes containing them), but pruned by distance instead of
//! overlap: a node pair is opened only while the distance between its boxes (a lower bound on
//! the distance of any two triangles in them) is below the best triangle distance found so far,
//! and the nearer child pair is opened first so that bound tightens early. The larger node
//! (half-area) is split, a leaf never is.
//!
//! Triangle distances are measured in the world frame on `pose · v` (f64), so the answer is the
//! one over every pair of triangles ([`clearance_brute_force`] computes exactly that): for two
//! triangles that do not meet, the minimum over the 6 vertex–triangle and 9 edge–edge distances
//! (the closest pair of points of two disjoint triangles lies on one of those feature pairs);
//! for two that meet (`collide::triangles_intersect`, exact), zero, at a point they share.
//! Models that touch have clearance 0 and say so ([`Clearance::touching`]).
//!
//! # Per-vertex distance
//! Each vertex of A as placed, taken into B's frame, then `Bvh::closest_point` on B; the
//! distance is scaled back to world units by B's scale.
//!
//! # Flipped faces
//! A triangle t of A (as placed) is flipped against B when its normal makes more than 90° with
//! B's surface normal at the point q of B nearest to t's centroid c (B as placed; c rounded to
//! f32, the tree's query point): `n_t · N(q) < 0`. N is the angle-weighted pseudo-normal
//! (Bærentzen and Aanæs 2005) of the feature q lies on: the face's unit normal inside a face,
//! the sum of the unit normals of every triangle on the edge for a point on an edge, the sum of
//! the unit normals weighted by their angle at the vertex for a vertex. So the count does not
//! depend on which of several triangles meeting at q the search returns (the nearest triangle
//! alone would: at a crease its neighbours disagree), and [`flipped_faces_brute_force`], which
//! takes the nearest triangle by a scan over all of them, gives the same number. Zero-area
//! triangles of A, and points where N is zero, count as not flipped. Where B is thinner than
//! A's triangles (a sheet folded within a triangle's reach) the nearest point can be on the far
//! side: the count is of faces turned against the surface nearest them, not a proof of damage.

use crate::bvh::{Bvh, Node};
use crate::collide::predicates::{segment_triangle, triangles_intersect};
use crate::geom::{closest_feature_on_triangle, closest_on_segment, closest_on_triangle, Feature};
use crate::mesh::{Csr, Mesh};
use glam::{DMat3, DMat4, DVec3};
use serde::Serialize;
use tsify_next::Tsify;

/// The minimum distance between two posed models and where it is.
#[derive(Debug, Clone, PartialEq, Serialize, Tsify)]
#[serde(rename_all = "camelCase")]
#[tsify(missing_as_null, into_wasm_abi)]
pub struct Clearance {
    /// World units.
    pub distance: f64,
    /// The closest point on A and on B, world frame.
    pub point_a: [f64; 3],
    pub point_b: [f64; 3],
    /// The triangles they lie on (file-order ids).
    pub triangle_a: u32,
    pub triangle_b: u32,
    /// The models touch or cross (distance 0).
    pub touching: bool,
    /// Node pairs opened and triangle pairs measured.
    pub node_pairs: u32,
    pub triangle_pairs: u32,
}

/// Squared distance between two triangles and the closest point on each (zero, at a common
/// point, when they meet).
pub fn triangle_distance(t: &[DVec3; 3], u: &[DVec3; 3]) -> (f64, DVec3, DVec3) {
    if triangles_intersect(t, u) {
        let p = common_point(t, u);
        return (0.0, p, p);
    }
    let mut best = (f64::INFINITY, t[0], u[0]);
    let mut take = |p: DVec3, q: DVec3| {
        let d = (p - q).length_squared();
        if d < best.0 {
            best = (d, p, q);
        }
    };
    for &p in t {
        take(p, closest_on_triangle(p, u[0], u[1], u[2]));
    }
    for &q in u {
        take(closest_on_triangle(q, t[0], t[1], t[2]), q);
    }
    for i in 0..3 {
        for j in 0..3 {
            let (p, q) = closest_segments(t[i], t[(i + 1) % 3], u[j], u[(j + 1) % 3]);
            take(p, q);
        }
    }
    best
}

/// A point two meeting triangles share (approximately, in f64): where an edge of one crosses
/// the other's plane inside it, else a corner of one in the other, else the closest corners.
fn common_point(t: &[DVec3; 3], u: &[DVec3; 3]) -> DVec3 {
    for (x, y) in [(t, u), (u, t)] {
        let n = (y[1] - y[0]).cross(y[2] - y[0]);
        for i in 0..3 {
            let (a, b) = (x[i], x[(i + 1) % 3]);
            if !segment_triangle(a, b, y) {
                continue;
            }
            let (da, db) = (n.dot(a - y[0]), n.dot(b - y[0]));
            if da != db {
                return a + (b - a) * (da / (da - db)).clamp(0.0, 1.0);
            }
            return closest_on_triangle(a, y[0], y[1], y[2]);
        }
    }
    t[0]
}

/// Closest points of segments p1q1 and p2q2 (Ericson, Real-Time Collision Detection 5.1.9).
pub fn closest_segments(p1: DVec3, q1: DVec3, p2: DVec3, q2: DVec3) -> (DVec3, DVec3) {
    let d1 = q1 - p1;
    let d2 = q2 - p2;
    let r = p1 - p2;
    let (a, e, f) = (d1.length_squared(), d2.length_squared(), d2.dot(r));
    if a == 0.0 && e == 0.0 {
        return (p1, p2);
    }
    if a == 0.0 {
        return (p1, closest_on_segment(p1, p2, q2));
    }
    let c = d1.dot(r);
    if e == 0.0 {
        return (closest_on_segment(p2, p1, q1), p2);
    }
    let b = d1.dot(d2);
    let denom = a * e - b * b;
    let mut s = if denom > 0.0 { ((b * f - c * e) / denom).clamp(0.0, 1.0) } else { 0.0 };
    let mut t = (b * s + f) / e;
    if t < 0.0 {
        t = 0.0;
        s = (-c / a).clamp(0.0, 1.0);
    } else if t > 1.0 {
        t = 1.0;
        s = ((b - c) / a).clamp(0.0, 1.0);
    }
    (p1 + d1 * s, p2 + d2 * t)
}

/// A node box of B in A's frame: a box containing the mapped box.
struct Map {
    m: DMat3,
    m_abs: DMat3,
    t: DVec3,
}

impl Map {
    fn new(pose_a: DMat4, pose_b: DMat4) -> Map {
        let rel = pose_a.inverse() * pose_b;
        let m = DMat3::from_mat4(rel);
        let m_abs = DMat3::from_cols(m.x_axis.abs(), m.y_axis.abs(), m.z_axis.abs());
        Map { m, m_abs, t: rel.w_axis.truncate() }
    }

    fn node(&self, n: &Node) -> (DVec3, DVec3) {
        let (lo, hi) = (n.min.as_dvec3(), n.max.as_dvec3());
        let c = self.m * ((lo + hi) * 0.5) + self.t;
        let h = self.m_abs * ((hi - lo) * 0.5);
        // Rounding of the map: widen by a relative hair so the box still contains the node.
        let pad = DVec3::splat(1e-12 * (c.abs().max_element() + h.max_element()));
        (c - h - pad, c + h + pad)
    }
}

/// Squared distance between two boxes.
#[inline]
fn box_gap2(alo: DVec3, ahi: DVec3, blo: DVec3, bhi: DVec3) -> f64 {
    (blo - ahi).max(alo - bhi).max(DVec3::ZERO).length_squared()
}

#[inline]
fn half_area(lo: DVec3, hi: DVec3) -> f64 {
    let s = hi - lo;
    s.x * s.y + s.y * s.z + s.z * s.x
}

/// The world corners of every leaf slot.
fn world_corners(bvh: &Bvh, pose: &DMat4) -> Vec<[DVec3; 3]> {
    bvh.leaf_corners().iter().map(|c| c.map(|v| pose.transform_point3(v.as_dvec3()))).collect()
}

/// The clearance of A (posed by `pose_a`) and B (posed by `pose_b`); `None` when either has
/// no triangles. Poses are rotation, translation and uniform scale (the workspace checks).
pub fn clearance(a: &Mesh, bvh_a: &Bvh, pose_a: DMat4, b: &Mesh, bvh_b: &Bvh, pose_b: DMat4) -> Option<Clearance> {
    debug_assert_eq!(a.triangles().len(), bvh_a.tri_ids().len());
    debug_assert_eq!(b.triangles().len(), bvh_b.tri_ids().len());
    let (na, nb) = (bvh_a.nodes(), bvh_b.nodes());
    if na.is_empty() || nb.is_empty() {
        return None;
    }
    let map = Map::new(pose_a, pose_b);
    // A-frame distances to world: A's scale (uniform).
    let scale2 = DMat3::from_mat4(pose_a).x_axis.length_squared();
    let (wa, wb) = (world_corners(bvh_a, &pose_a), world_corners(bvh_b, &pose_b));
    let mut best = (f64::INFINITY, DVec3::ZERO, DVec3::ZERO, 0u32, 0u32);
    let (mut node_pairs, mut triangle_pairs) = (0u32, 0u32);
    // (node of A, node of B, B's box in A's frame, squared world gap of the boxes).
    let b0 = map.node(&nb[0]);
    let mut stack = vec![(0u32, 0u32, b0, box_gap2(na[0].min.as_dvec3(), na[0].max.as_dvec3(), b0.0, b0.1) * scale2)];
    // Prune only what is surely farther: the gap is rounded, the triangle distance too.
    let farther = |gap2: f64, best: f64| gap2 * (1.0 - 1e-9) > best;
    while let Some((i, j, (blo, bhi), gap2)) = stack.pop() {
        if farther(gap2, best.0) {
            continue;
        }
        node_pairs += 1;
        let (x, y) = (&na[i as usize], &nb[j as usize]);
        let (alo, ahi) = (x.min.as_dvec3(), x.max.as_dvec3());
        if x.is_leaf() && y.is_leaf() {
            for sa in x.tri_range() {
                for sb in y.tri_range() {
                    triangle_pairs += 1;
                    let (d, p, q) = triangle_distance(&wa[sa], &wb[sb]);
                    let (ta, tb) = (bvh_a.tri_ids()[sa], bvh_b.tri_ids()[sb]);
                    // Ties keep the lowest (triangle of A, triangle of B), as the brute force.
                    if d < best.0 || (d == best.0 && (ta, tb) < (best.3, best.4)) {
                        best = (d, p, q, ta, tb);
                    }
                }
            }
            continue;
        }
        let split_a = y.is_leaf() || (!x.is_leaf() && half_area(alo, ahi) >= half_area(blo, bhi));
        let mut kids: [(u32, u32, (DVec3, DVec3), f64); 2] = [(0, 0, (blo, bhi), 0.0); 2];
        for (k, c) in [0u32, 1].into_iter().enumerate() {
            kids[k] = if split_a {
                let n = &na[(x.index + c) as usize];
                let g = box_gap2(n.min.as_dvec3(), n.max.as_dvec3(), blo, bhi) * scale2;
                (x.index + c, j, (blo, bhi), g)
            } else {
                let n = &nb[(y.index + c) as usize];
                let m = map.node(n);
                (i, y.index + c, m, box_gap2(alo, ahi, m.0, m.1) * scale2)
            };
        }
        // Nearer pair on top of the stack.
        if kids[0].3 < kids[1].3 {
            kids.swap(0, 1);
        }
        stack.extend(kids.into_iter().filter(|k| !farther(k.3, best.0)));
    }
    Some(finish(best, node_pairs, triangle_pairs))
}

fn finish(best: (f64, DVec3, DVec3, u32, u32), node_pairs: u32, triangle_pairs: u32) -> Clearance {
    let (d, p, q, ta, tb) = best;
    Clearance {
        distance: d.sqrt(),
        point_a: p.to_array(),
        point_b: q.to_array(),
        triangle_a: ta,
        triangle_b: tb,
        touching: d == 0.0,
        node_pairs,
        triangle_pairs,
    }
}

/// The clearance over every pair of triangles: the reference [`clearance`] is tested against.
pub fn clearance_brute_force(a: &Mesh, pose_a: DMat4, b: &Mesh, pose_b: DMat4) -> Option<Clearance> {
    let world = |m: &Mesh, pose: &DMat4| -> Vec<[DVec3; 3]> {
        (0..m.triangles().len()).map(|t| m.corners(t).map(|v| pose.transform_point3(v.as_dvec3()))).collect()
    };
    let (wa, wb) = (world(a, &pose_a), world(b, &pose_b));
    if wa.is_empty() || wb.is_empty() {
        return None;
    }
    let mut best = (f64::INFINITY, DVec3::ZERO, DVec3::ZERO, 0u32, 0u32);
    for (i, t) in wa.iter().enumerate() {
        for (j, u) in wb.iter().enumerate() {
            let (d, p, q) = triangle_distance(t, u);
            if d < best.0 {
                best = (d, p, q, i as u32, j as u32);
            }
        }
    }
    Some(finish(best, 0, (wa.len() * wb.len()) as u32))
}

/// Distance (world units) from each vertex of A, as placed, to B's surface as placed: `None`
/// entries never occur for a B with triangles; an empty B gives infinity everywhere.
pub fn vertex_distances(a: &Mesh, pose_a: DMat4, b: &Mesh, bvh_b: &Bvh, pose_b: DMat4) -> Vec<f32> {
    let to_b = pose_b.inverse() * pose_a;
    let scale_b = DMat3::from_mat4(pose_b).x_axis.length();
    a.positions()
        .iter()
        .map(|&v| {
            let p = to_b.transform_point3(v.as_dvec3()).as_vec3();
            bvh_b.closest_point(b, p).map_or(f32::INFINITY, |(_, _, d2)| ((d2 as f64).sqrt() * scale_b) as f32)
        })
        .collect()
}

/// The triangles of A turned over against B (see the module comment), both as placed.
pub fn flipped_faces(a: &Mesh, pose_a: DMat4, b: &Mesh, bvh_b: &Bvh, pose_b: DMat4) -> usize {
    let to_b = pose_b.inverse() * pose_a;
    let fans = b.vertex_triangles();
    (0..a.triangles().len())
        .filter(|&t| {
            let (n, c) = normal_and_centroid(a, t, to_b);
            let c = c.as_vec3();
            n != DVec3::ZERO
                && bvh_b.closest_point(b, c).is_some_and(|(u, _, _)| flipped(n, b, &fans, u as usize, c.as_dvec3()))
        })
        .count()
}

/// [`flipped_faces`] with the nearest triangle of B found over all of them: its reference.
pub fn flipped_faces_brute_force(a: &Mesh, pose_a: DMat4, b: &Mesh, pose_b: DMat4) -> usize {
    let to_b = pose_b.inverse() * pose_a;
    let fans = b.vertex_triangles();
    let tris: Vec<[DVec3; 3]> = (0..b.triangles().len()).map(|t| b.corners(t).map(|v| v.as_dvec3())).collect();
    (0..a.triangles().len())
        .filter(|&t| {
            let (n, c) = normal_and_centroid(a, t, to_b);
            let c = c.as_vec3().as_dvec3();
            let near = (0..tris.len()).min_by(|&i, &j| {
                let d = |k: usize| (closest_on_triangle(c, tris[k][0], tris[k][1], tris[k][2]) - c).length_squared();
                d(i).total_cmp(&d(j))
            });
            n != DVec3::ZERO && near.is_some_and(|u| flipped(n, b, &fans, u, c))
        })
        .count()
}

/// Triangle `t` of `a` taken into B's frame by `to_b`: its (unnormalised) normal and centroid.
fn normal_and_centroid(a: &Mesh, t: usize, to_b: DMat4) -> (DVec3, DVec3) {
    let [p, q, r] = a.corners(t).map(|v| to_b.transform_point3(v.as_dvec3()));
    ((q - p).cross(r - p), (p + q + r) / 3.0)
}

/// `n` against B's pseudo-normal at the point of its triangle `u` nearest to `c`.
fn flipped(n: DVec3, b: &Mesh, fans: &Csr, u: usize, c: DVec3) -> bool {
    let [x, y, z] = b.corners(u).map(|v| v.as_dvec3());
    let (_, feature) = closest_feature_on_triangle(c, x, y, z);
    n.dot(pseudo_normal(b, fans, u, feature)) < 0.0
}

fn unit_normal(b: &Mesh, t: usize) -> DVec3 {
    let [x, y, z] = b.corners(t).map(|v| v.as_dvec3());
    (y - x).cross(z - x).normalize_or_zero()
}

/// The angle-weighted pseudo-normal of B at `feature` of its triangle `u` (unnormalised).
fn pseudo_normal(b: &Mesh, fans: &Csr, u: usize, feature: Feature) -> DVec3 {
    let tri = b.triangles()[u];
    match feature {
        Feature::Face => unit_normal(b, u),
        Feature::Edge(k) => {
            let (i, j) = (tri[k as usize], tri[(k as usize + 1) % 3]);
            fans.row(i as usize)
                .iter()
                .filter(|&&t| b.triangles()[t as usize].contains(&j))
                .map(|&t| unit_normal(b, t as usize))
                .sum()
        }
        Feature::Corner(k) => {
            let v = tri[k as usize];
            let pv = b.positions()[v as usize].as_dvec3();
            fans.row(v as usize)
                .iter()
                .map(|&t| {
                    let c = b.triangles()[t as usize];
                    let at = c.iter().position(|&w| w == v).unwrap_or(0);
                    let p = |o: usize| b.positions()[c[(at + o) % 3] as usize].as_dvec3() - pv;
                    p(1).angle_between(p(2)) * unit_normal(b, t as usize)
                })
                .filter(|w| w.is_finite())
                .sum()
        }
    }
}

/// [`vertex_distances`] over every triangle of B: its reference.
pub fn vertex_distances_brute_force(a: &Mesh, pose_a: DMat4, b: &Mesh, pose_b: DMat4) -> Vec<f32> {
    let to_b = pose_b.inverse() * pose_a;
    let scale_b = DMat3::from_mat4(pose_b).x_axis.length();
    let tris: Vec<[DVec3; 3]> = (0..b.triangles().len()).map(|t| b.corners(t).map(|v| v.as_dvec3())).collect();
    a.positions()
        .iter()
        .map(|&v| {
            let p = to_b.transform_point3(v.as_dvec3()).as_vec3().as_dvec3();
            let d2 = tris
                .iter()
                .map(|t| (closest_on_triangle(p, t[0], t[1], t[2]) - p).length_squared())
                .fold(f64::INFINITY, f64::min);
            (((d2 as f32) as f64).sqrt() * scale_b) as f32
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testing::cube;
    use glam::Vec3;

    fn t(a: [f64; 3], b: [f64; 3], c: [f64; 3]) -> [DVec3; 3] {
        [DVec3::from(a), DVec3::from(b), DVec3::from(c)]
    }

    #[test]
    fn triangle_distances() {
        let a = t([0., 0., 0.], [1., 0., 0.], [0., 1., 0.]);
        // Parallel, one above: vertex–face.
        let (d, p, q) = triangle_distance(&a, &t([0.2, 0.2, 2.], [0.3, 0.2, 2.], [0.2, 0.3, 2.]));
        assert_eq!((d, q), (4.0, DVec3::new(0.2, 0.2, 2.)));
        assert!((p - DVec3::new(0.2, 0.2, 0.)).length() < 1e-15);
        // Crossed edges above each other: edge–edge.
        let b = t([0.5, -1., 1.], [0.5, 2., 1.], [0.5, 2., 3.]);
        let (d, p, _) = triangle_distance(&t([-1., 0.25, 0.], [2., 0.25, 0.], [2., 0.25, -1.]), &b);
        assert!((d - 1.0).abs() < 1e-12 && (p - DVec3::new(0.5, 0.25, 0.)).length() < 1e-12);
        // Crossing: zero, at a common point.
        let (d, p, q) = triangle_distance(&a, &t([0.25, 0.25, -1.], [0.25, 0.25, 1.], [0.5, 0.1, 1.]));
        assert_eq!(d, 0.0);
        assert_eq!(p, q);
        assert!((p - DVec3::new(0.25, 0.25, 0.)).length() < 1e-12);
    }

    #[test]
    fn two_cubes_side_by_side() {
        let c = cube(1.0, Vec3::ZERO);
        let bvh = Bvh::build(&c);
        let pose_b = DMat4::from_translation(DVec3::new(3.0, 0.5, 0.0));
        let r = clearance(&c, &bvh, DMat4::IDENTITY, &c, &bvh, pose_b).unwrap();
        assert!((r.distance - 2.0).abs() < 1e-12);
        assert!(!r.touching);
        assert_eq!(r.point_a[0], 1.0);
        assert_eq!(r.point_b[0], 3.0);
        assert_eq!(r.distance, clearance_brute_force(&c, DMat4::IDENTITY, &c, pose_b).unwrap().distance);
        // Scaled by 2 about its origin, rotated 90° about z: B now spans x ∈ [1, 3] from the
        // pose's translation; A scaled by 0.5 spans [0, 0.5]: 0.5 apart.
        let pose_b = DMat4::from_translation(DVec3::new(3.0, 0.0, 0.0))
            * DMat4::from_rotation_z(std::f64::consts::FRAC_PI_2)
            * DMat4::from_scale(DVec3::splat(2.0));
        let pose_a = DMat4::from_scale(DVec3::splat(0.5));
        let r = clearance(&c, &bvh, pose_a, &c, &bvh, pose_b).unwrap();
        assert!((r.distance - 0.5).abs() < 1e-12, "{}", r.distance);
        // Overlapping: touching, 0.
        let r = clearance(&c, &bvh, DMat4::IDENTITY, &c, &bvh, DMat4::from_translation(DVec3::splat(0.5))).unwrap();
        assert!(r.touching && r.distance == 0.0);
    }

    #[test]
    fn flipped_faces_of_a_cube() {
        let c = cube(1.0, Vec3::ZERO);
        let bvh = Bvh::build(&c);
        assert_eq!(flipped_faces(&c, DMat4::IDENTITY, &c, &bvh, DMat4::IDENTITY), 0);
        // Two triangles turned over; placed the same, scaled and turned together: still two.
        let mut t = c.triangles().to_vec();
        for k in [0, 7] {
            t[k] = [t[k][0], t[k][2], t[k][1]];
        }
        let bad = crate::testing::single_part(c.positions().to_vec(), t);
        let pose = DMat4::from_translation(DVec3::new(1.0, 2.0, 3.0))
            * DMat4::from_rotation_y(0.7)
            * DMat4::from_scale(DVec3::splat(2.5));
        for p in [DMat4::IDENTITY, pose] {
            assert_eq!(flipped_faces(&bad, p, &c, &bvh, p), 2);
            assert_eq!(flipped_faces_brute_force(&bad, p, &c, p), 2);
        }
        // A cube turned inside out against the cube: every face.
        let inside_out = crate::testing::single_part(
            c.positions().to_vec(),
            c.triangles().iter().map(|&[x, y, z]| [x, z, y]).collect(),
        );
        assert_eq!(flipped_faces(&inside_out, DMat4::IDENTITY, &c, &bvh, DMat4::IDENTITY), 12);
    }

    #[test]
    fn flipped_faces_at_a_crease_use_the_pseudo_normal() {
        // Small triangles of A just outside the cube's edge x = y = max, so the nearest point is
        // on that edge, where the two faces' normals (+x, +y) disagree about a normal like
        // (1, -0.2, 0). The edge's pseudo-normal (+x +y) decides, whichever face the search
        // returns: the cube's triangles in two orders give one count.
        let c = cube(1.0, Vec3::ZERO);
        let m = c.positions().iter().fold(Vec3::NEG_INFINITY, |m, &p| m.max(p));
        let mid_z = c.positions().iter().map(|p| p.z).sum::<f32>() / c.positions().len() as f32;
        let at = Vec3::new(m.x + 0.05, m.y + 0.05, mid_z);
        // A triangle at `at` with normal `n` (its corners in the plane through `at`).
        let tri = |n: Vec3| {
            let u = n.any_orthonormal_vector() * 0.01;
            let w = n.normalize().cross(u);
            [at + u, at + w - u * 0.5, at - w - u * 0.5]
        };
        let normals = [
            Vec3::new(1.0, -0.2, 0.0),
            Vec3::new(-0.2, 1.0, 0.0),
            Vec3::new(0.3, -1.0, 0.0),
            Vec3::new(-1.0, 0.3, 0.0),
        ];
        let mut p = Vec::new();
        let mut t = Vec::new();
        for n in normals {
            let k = p.len() as u32;
            p.extend(tri(n));
            t.push([k, k + 1, k + 2]);
        }
        let a = crate::testing::single_part(p, t);
        let reversed =
            crate::testing::single_part(c.positions().to_vec(), c.triangles().iter().rev().copied().collect());
        for b in [&c, &reversed] {
            let bvh = Bvh::build(b);
            // The last two point away from the edge's outward pseudo-normal.
            assert_eq!(flipped_faces(&a, DMat4::IDENTITY, b, &bvh, DMat4::IDENTITY), 2);
            assert_eq!(flipped_faces_brute_force(&a, DMat4::IDENTITY, b, DMat4::IDENTITY), 2);
        }
    }

    #[test]
    fn vertex_distances_to_a_cube() {
        let c = cube(2.0, Vec3::ZERO);
        let bvh = Bvh::build(&c);
        let p = crate::testing::single_part(vec![Vec3::new(1., 1., 5.), Vec3::new(1., 1., 1.), Vec3::ZERO], vec![]);
        let d = vertex_distances(&p, DMat4::IDENTITY, &c, &bvh, DMat4::IDENTITY);
        assert_eq!(d, vec![3.0, 1.0, 0.0]);
        // B scaled by 3: distances in world units.
        let d = vertex_distances(&p, DMat4::IDENTITY, &c, &bvh, DMat4::from_scale(DVec3::splat(3.0)));
        assert_eq!(d, vec![1.0, 1.0, 0.0]);
    }
}
