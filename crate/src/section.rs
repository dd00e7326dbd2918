//! Section planes: a plane ∩ a mesh, through its tree (only the nodes the plane crosses).
//!
//! - **Sides.** A vertex is on the plane's positive side when `n·p − d ≥ 0` (a vertex exactly
//!   on the plane counts as positive: the plane moved by an infinitesimal, so every triangle
//!   is cut along exactly two edges or not at all). The value is computed from the vertex's
//!   position alone, the same way for every triangle that uses it, so the triangles sharing an
//!   edge always agree on whether it is cut: a closed mesh gives closed loops, whatever the
//!   rounding. An axis plane (`n` a unit axis) compares coordinates exactly. So a plane lying
//!   on a face cuts along that face's rim when the solid is on its negative side (the top of
//!   a cube at z = 1) and nothing when it is on the positive side (the bottom at z = 0).
//! - **Points.** The cut point of edge a–b is computed from its lower vertex index, so both
//!   triangles on the edge produce the same point bit for bit; segments are chained by edge
//!   (vertex indices), never by comparing coordinates.
//! - **Direction.** Each triangle's segment runs along `n × N` (N its normal): around material
//!   counter-clockwise seen from +n when the faces point outward, so outer rims have positive
//!   area and holes negative ([`Section::signed_area`]). [`Section::area`] instead takes the
//!   loops' nesting (a loop inside an even number of others adds its area, inside an odd
//!   number subtracts it), so it does not depend on the faces' orientation.
//! - **Polylines.** Closed loops for a closed mesh; open polylines end at the cut boundary
//!   edges of an open one. Where more than two segments meet at one edge (non-manifold), the
//!   lowest unused one is taken.
//! - **Cap.** The region the closed loops enclose, triangulated by ear clipping with holes
//!   (crate `earcut`, the port of Mapbox's earcut) in the plane's 2D frame: each loop at even
//!   depth with the loops directly inside it as holes. Triangles face +n.

use crate::bvh::Bvh;
use crate::mesh::Mesh;
use glam::{DVec3, Vec3};
use serde::{Deserialize, Serialize};
use tsify_next::Tsify;

/// The plane `normal · x = offset` (`normal` of unit length).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Tsify)]
#[serde(rename_all = "camelCase")]
#[tsify(missing_as_null, from_wasm_abi, into_wasm_abi)]
pub struct Plane {
    pub normal: [f64; 3],
    pub offset: f64,
}

impl Plane {
    /// The plane through `point` with normal `normal` (any length but zero); `None` for a zero
    /// or non-finite normal or point.
    pub fn through(point: DVec3, normal: DVec3) -> Option<Plane> {
        let n = normal.try_normalize()?;
        let offset = n.dot(point);
        (point.is_finite() && offset.is_finite()).then_some(Plane { normal: n.to_array(), offset })
    }

    /// The axis plane `x[axis] = value`.
    pub fn axis(axis: usize, value: f64) -> Plane {
        let mut normal = [0.0; 3];
        normal[axis] = 1.0;
        Plane { normal, offset: value }
    }

    fn n(&self) -> DVec3 {
        DVec3::from_array(self.normal)
    }

    /// Signed distance (for a unit normal) of `p` from the plane.
    #[inline]
    fn dist(&self, p: Vec3) -> f64 {
        let n = self.normal;
        // An axis plane is an exact coordinate comparison.
        match (n[0] == 0.0, n[1] == 0.0, n[2] == 0.0) {
            (false, true, true) => (p.x as f64 - self.offset) * n[0],
            (true, false, true) => (p.y as f64 - self.offset) * n[1],
            (true, true, false) => (p.z as f64 - self.offset) * n[2],
            _ => n[0] * p.x as f64 + n[1] * p.y as f64 + n[2] * p.z as f64 - self.offset,
        }
    }

    /// Two unit axes spanning the plane, with (u, v, n) right-handed.
    fn frame(&self) -> (DVec3, DVec3) {
        let n = self.n();
        let u = n.any_orthonormal_vector();
        (u, n.cross(u))
    }
}

/// One polyline of the cut.
#[derive(Debug, Clone, PartialEq, Serialize, Tsify)]
#[serde(rename_all = "camelCase")]
#[tsify(missing_as_null)]
pub struct Polyline {
    /// Points in order; a closed loop does not repeat its first point.
    pub points: Vec<[f64; 3]>,
    pub closed: bool,
    /// The triangle each segment lies in (`triangles[i]`: from `points[i]` to the next).
    pub triangles: Vec<u32>,
}

/// What a plane cuts out of a mesh.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Tsify)]
#[serde(rename_all = "camelCase")]
#[tsify(missing_as_null, into_wasm_abi)]
pub struct Section {
    pub polylines: Vec<Polyline>,
    /// Total length of every polyline.
    pub length: f64,
    /// Enclosed area of the closed loops by nesting (holes subtracted), whatever the faces'
    /// orientation.
    pub area: f64,
    /// Σ of the closed loops' areas signed by their direction about +n: equals `area` for a
    /// closed, outward-facing mesh, its negative for an inward-facing one.
    pub signed_area: f64,
    /// The cap: triangles over `cap_points` (indices), facing +n.
    pub cap_points: Vec<[f64; 3]>,
    pub cap_triangles: Vec<[u32; 3]>,
    /// Triangles the plane cut, and tree nodes visited.
    pub cut_triangles: usize,
    pub nodes_visited: usize,
}

/// One triangle's piece of the cut: from the point on edge `from` to the point on edge `to`
/// (edges as (lower, higher) vertex index).
#[derive(Clone, Copy)]
struct Segment {
    from: (u32, u32),
    to: (u32, u32),
    p: DVec3,
    q: DVec3,
    triangle: u32,
}

/// The section of `mesh` (in its own frame) by `plane`.
pub fn section(mesh: &Mesh, bvh: &Bvh, plane: &Plane) -> Section {
    let mut out = Section::default();
    let segments = cut_segments(mesh, bvh, plane, &mut out);
    finish(segments, plane, out)
}

/// Polylines, length, areas and cap from the cut segments.
fn finish(mut segments: Vec<Segment>, plane: &Plane, mut out: Section) -> Section {
    // In triangle order, so the chaining (which picks the lowest unused segment where several
    // meet) depends on the mesh alone, not on the tree's order.
    segments.sort_unstable_by_key(|s| s.triangle);
    out.cut_triangles = segments.len();
    out.polylines = chain(&segments);
    for l in &out.polylines {
        let n = l.points.len();
        let steps = if l.closed { n } else { n.saturating_sub(1) };
        out.length += (0..steps)
            .map(|i| (DVec3::from_array(l.points[(i + 1) % n]) - DVec3::from_array(l.points[i])).length())
            .sum::<f64>();
    }
    let (u, v) = plane.frame();
    let flat: Vec<Vec<[f64; 2]>> = out
        .polylines
        .iter()
        .filter(|l| l.closed && l.points.len() >= 3)
        .map(|l| l.points.iter().map(|&p| [DVec3::from_array(p).dot(u), DVec3::from_array(p).dot(v)]).collect())
        .collect();
    let areas: Vec<f64> = flat.iter().map(|l| shoelace(l)).collect();
    out.signed_area = areas.iter().sum();
    let depth = nesting(&flat, &areas);
    out.area = areas.iter().zip(&depth).map(|(a, &d)| if d % 2 == 0 { a.abs() } else { -a.abs() }).sum();
    cap(&flat, &areas, &depth, plane, u, v, &mut out);
    out
}

/// Every cut triangle's segment, through the nodes whose boxes the plane crosses.
fn cut_segments(mesh: &Mesh, bvh: &Bvh, plane: &Plane, out: &mut Section) -> Vec<Segment> {
    let nodes = bvh.nodes();
    let mut segments = Vec::new();
    if nodes.is_empty() {
        return segments;
    }
    let n = plane.n();
    let na = n.abs();
    let mut stack = vec![0u32];
    while let Some(i) = stack.pop() {
        let node = &nodes[i as usize];
        out.nodes_visited += 1;
        // The box's extent along n, padded so rounding never drops a node holding a vertex
        // the per-vertex test puts on the other side.
        let (lo, hi) = (node.min.as_dvec3(), node.max.as_dvec3());
        let c = (lo + hi) * 0.5;
        let e = (hi - lo) * 0.5;
        let mid = n.dot(c) - plane.offset;
        let reach = na.dot(e);
        let pad = 1e-12 * (na.dot(c.abs()) + reach + plane.offset.abs());
        if mid - reach > pad || mid + reach < -pad {
            continue;
        }
        if !node.is_leaf() {
            stack.push(node.index);
            stack.push(node.index + 1);
            continue;
        }
        for &t in &bvh.tri_ids()[node.tri_range()] {
            segments.extend(triangle_segment(mesh, plane, t));
        }
    }
    segments
}

/// Triangle `t`'s piece of the cut, if the plane cuts it.
fn triangle_segment(mesh: &Mesh, plane: &Plane, t: u32) -> Option<Segment> {
    let pos = mesh.positions();
    let ids = mesh.triangles()[t as usize];
    if ids[0] == ids[1] || ids[1] == ids[2] || ids[2] == ids[0] {
        return None;
    }
    let d = ids.map(|v| plane.dist(pos[v as usize]));
    let s = d.map(|x| x >= 0.0);
    if s[0] == s[1] && s[1] == s[2] {
        return None;
    }
    // Walking the triangle, the edge leaving the positive side and the edge coming back to it.
    let mut down = (0, 0);
    let mut up = (0, 0);
    for k in 0..3 {
        let (a, b) = (k, (k + 1) % 3);
        if s[a] && !s[b] {
            down = (a, b);
        } else if !s[a] && s[b] {
            up = (a, b);
        }
    }
    let point = |(a, b): (usize, usize)| {
        let (i, j) = if ids[a] < ids[b] { (a, b) } else { (b, a) };
        let (pi, pj) = (pos[ids[i] as usize].as_dvec3(), pos[ids[j] as usize].as_dvec3());
        let t = d[i] / (d[i] - d[j]);
        (pi + (pj - pi) * t, (ids[i], ids[j]))
    };
    let (p, from) = point(down);
    let (q, to) = point(up);
    // From where the walk leaves the positive side to where it comes back: along n × N
    // (triangle v0 v1 v2 counter-clockwise about N), material on the left seen from +n when N
    // points out.
    Some(Segment { from, to, p, q, triangle: t })
}

/// The section by every triangle, no tree: the reference [`section`] is tested against.
pub fn section_brute_force(mesh: &Mesh, plane: &Plane) -> Section {
    let segments: Vec<Segment> =
        (0..mesh.triangles().len() as u32).filter_map(|t| triangle_segment(mesh, plane, t)).collect();
    finish(segments, plane, Section::default())
}

/// Segments chained by the edges they share: open polylines from the ends first, then loops.
fn chain(segments: &[Segment]) -> Vec<Polyline> {
    use std::collections::HashMap;
    // Edge → the segment ends on it (segment, 0 = its start, 1 = its end), in segment order.
    let mut at: HashMap<(u32, u32), Vec<(u32, u8)>> = HashMap::with_capacity(segments.len());
    for (i, s) in segments.iter().enumerate() {
        at.entry(s.from).or_default().push((i as u32, 0));
        at.entry(s.to).or_default().push((i as u32, 1));
    }
    let mut used = vec![false; segments.len()];
    let mut lines = Vec::new();
    // Follow from segment `first`, entered at its end `enter` (0: walk it forwards).
    let walk = |first: usize, enter: u8, used: &mut [bool]| -> Polyline {
        let mut points = Vec::new();
        let mut triangles = Vec::new();
        let (mut cur, mut dir) = (first, enter);
        let start_edge = if enter == 0 { segments[first].from } else { segments[first].to };
        let closed;
        loop {
            used[cur] = true;
            let s = &segments[cur];
            let (p, exit) = if dir == 0 { (s.p, s.to) } else { (s.q, s.from) };
            points.push(p.to_array());
            triangles.push(s.triangle);
            if exit == start_edge {
                closed = true;
                break;
            }
            let next = at[&exit].iter().find(|&&(j, _)| !used[j as usize]).copied();
            match next {
                Some((j, end)) => {
                    cur = j as usize;
                    dir = end;
                }
                None => {
                    let last = if dir == 0 { s.q } else { s.p };
                    points.push(last.to_array());
                    closed = false;
                    break;
                }
            }
        }
        dedup_points(&mut points, &mut triangles, closed);
        Polyline { points, closed, triangles }
    };
    // Open ends: an edge with a single segment end.
    for i in 0..segments.len() {
        if used[i] {
            continue;
        }
        if at[&segments[i].from].len() == 1 {
            lines.push(walk(i, 0, &mut used));
        } else if at[&segments[i].to].len() == 1 {
            lines.push(walk(i, 1, &mut used));
        }
    }
    for i in 0..segments.len() {
        if !used[i] {
            lines.push(walk(i, 0, &mut used));
        }
    }
    lines
}

/// Drops repeated points (a vertex on the plane is the cut point of several edges), keeping
/// one triangle per remaining segment.
fn dedup_points(points: &mut Vec<[f64; 3]>, triangles: &mut Vec<u32>, closed: bool) {
    let mut p = Vec::with_capacity(points.len());
    let mut t = Vec::with_capacity(triangles.len());
    for (i, &pt) in points.iter().enumerate() {
        if p.last() == Some(&pt) {
            if let (Some(last), Some(&ti)) = (t.last_mut(), triangles.get(i)) {
                *last = ti;
            }
            continue;
        }
        p.push(pt);
        if let Some(&ti) = triangles.get(i) {
            t.push(ti);
        }
    }
    if closed {
        while p.len() > 1 && p.first() == p.last() {
            p.pop();
            t.pop();
        }
    }
    t.truncate(if closed { p.len() } else { p.len().saturating_sub(1) });
    *points = p;
    *triangles = t;
}

/// Twice-signed area over two: the shoelace sum of a closed 2D loop.
fn shoelace(l: &[[f64; 2]]) -> f64 {
    let n = l.len();
    0.5 * (0..n).map(|i| l[i][0] * l[(i + 1) % n][1] - l[(i + 1) % n][0] * l[i][1]).sum::<f64>()
}

/// For each loop, how many other loops contain it (tested at a point of its first edge's
/// midpoint, by ray parity; loops of a valid section do not cross).
fn nesting(loops: &[Vec<[f64; 2]>], areas: &[f64]) -> Vec<usize> {
    let boxes: Vec<([f64; 2], [f64; 2])> = loops
        .iter()
        .map(|l| {
            l.iter().fold(([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]), |(lo, hi), p| {
                ([lo[0].min(p[0]), lo[1].min(p[1])], [hi[0].max(p[0]), hi[1].max(p[1])])
            })
        })
        .collect();
    (0..loops.len())
        .map(|i| {
            let l = &loops[i];
            let p = [(l[0][0] + l[1][0]) * 0.5, (l[0][1] + l[1][1]) * 0.5];
            (0..loops.len())
                .filter(|&j| {
                    j != i
                        && areas[j].abs() > areas[i].abs()
                        && p[0] >= boxes[j].0[0]
                        && p[0] <= boxes[j].1[0]
                        && p[1] >= boxes[j].0[1]
                        && p[1] <= boxes[j].1[1]
                        && inside(&loops[j], p)
                })
                .count()
        })
        .collect()
}

/// Ray parity: is p inside the closed loop?
fn inside(l: &[[f64; 2]], p: [f64; 2]) -> bool {
    let mut c = false;
    let n = l.len();
    for i in 0..n {
        let (a, b) = (l[i], l[(i + 1) % n]);
        if (a[1] > p[1]) != (b[1] > p[1]) {
            let x = a[0] + (p[1] - a[1]) / (b[1] - a[1]) * (b[0] - a[0]);
            if p[0] < x {
                c = !c;
            }
        }
    }
    c
}

/// Triangulates each loop at even depth with the loops directly inside it as holes.
#[allow(clippy::too_many_arguments)]
fn cap(loops: &[Vec<[f64; 2]>], areas: &[f64], depth: &[usize], plane: &Plane, u: DVec3, v: DVec3, out: &mut Section) {
    let n = plane.n();
    let origin = n * plane.offset;
    let lift = |p: [f64; 2]| (origin + u * p[0] + v * p[1]).to_array();
    let mut earcut = earcut::Earcut::new();
    let mut tris: Vec<u32> = Vec::new();
    for (i, outer) in loops.iter().enumerate() {
        if depth[i] % 2 == 1 {
            continue;
        }
        // Outer ring counter-clockwise, holes clockwise (earcut's convention, and the cap
        // then faces +n).
        let mut data: Vec<[f64; 2]> = oriented(outer, areas[i] > 0.0, true);
        let mut holes: Vec<u32> = Vec::new();
        for (j, inner) in loops.iter().enumerate() {
            if depth[j] == depth[i] + 1 && areas[j].abs() < areas[i].abs() {
                let p = [(inner[0][0] + inner[1][0]) * 0.5, (inner[0][1] + inner[1][1]) * 0.5];
                if inside(outer, p) {
                    holes.push(data.len() as u32);
                    data.extend(oriented(inner, areas[j] > 0.0, false));
                }
            }
        }
        earcut.earcut(data.iter().copied(), &holes, &mut tris);
        let base = out.cap_points.len() as u32;
        out.cap_points.extend(data.iter().map(|&p| lift(p)));
        out.cap_triangles.extend(tris.chunks_exact(3).map(|t| {
            // Earcut's triangles follow the outer ring's turn; make each face +n.
            let [a, b, c] = [t[0], t[1], t[2]];
            let cross = {
                let (pa, pb, pc) = (data[a as usize], data[b as usize], data[c as usize]);
                (pb[0] - pa[0]) * (pc[1] - pa[1]) - (pb[1] - pa[1]) * (pc[0] - pa[0])
            };
            if cross >= 0.0 {
                [base + a, base + b, base + c]
            } else {
                [base + a, base + c, base + b]
            }
        }));
    }
}

/// A loop's points counter-clockwise (`ccw`) or clockwise, given whether it is now.
fn oriented(l: &[[f64; 2]], is_ccw: bool, ccw: bool) -> Vec<[f64; 2]> {
    if is_ccw == ccw {
        l.to_vec()
    } else {
        l.iter().rev().copied().collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testing::{cube, single_part};

    fn cut(mesh: &Mesh, plane: Plane) -> Section {
        section(mesh, &Bvh::build(mesh), &plane)
    }

    fn close(a: f64, b: f64) -> bool {
        (a - b).abs() <= 1e-9 * (1.0 + b.abs())
    }

    fn cap_area(s: &Section) -> f64 {
        s.cap_triangles
            .iter()
            .map(|t| {
                let [a, b, c] = t.map(|i| DVec3::from_array(s.cap_points[i as usize]));
                (b - a).cross(c - a).length() * 0.5
            })
            .sum()
    }

    #[test]
    fn the_unit_cube_at_every_axis_plane() {
        let c = cube(1.0, Vec3::ZERO);
        for axis in 0..3 {
            for value in [0.25, 0.5, 0.75] {
                let s = cut(&c, Plane::axis(axis, value));
                assert_eq!(s.polylines.len(), 1, "axis {axis} at {value}");
                assert!(s.polylines[0].closed);
                assert!(close(s.length, 4.0), "length {}", s.length);
                assert!(close(s.area, 1.0) && close(s.signed_area, 1.0), "area {} {}", s.area, s.signed_area);
                assert!(close(cap_area(&s), 1.0));
                // The cap faces +n.
                for t in &s.cap_triangles {
                    let [a, b, cc] = t.map(|i| DVec3::from_array(s.cap_points[i as usize]));
                    assert!((b - a).cross(cc - a)[axis] > 0.0);
                }
            }
        }
    }

    #[test]
    fn through_vertices_and_faces_of_the_cube() {
        // At z = 0 and z = 1 the plane holds a face: vertices on the plane count as positive,
        // so z = 1 cuts along the top rim (the sides end there) and z = 0 cuts nothing.
        let c = cube(1.0, Vec3::ZERO);
        let s = cut(&c, Plane::axis(2, 1.0));
        assert_eq!(s.polylines.len(), 1);
        assert!(close(s.length, 4.0) && close(s.area, 1.0));
        assert_eq!(s.polylines[0].points.len(), 4, "cut points at the corners, merged");
        assert_eq!(cut(&c, Plane::axis(2, 0.0)).polylines.len(), 0);
        // A diagonal plane through two opposite edges: a 1 × √2 rectangle.
        let p = Plane::through(DVec3::ZERO, DVec3::new(1.0, -1.0, 0.0)).unwrap();
        let s = cut(&c, p);
        assert!(close(s.length, 2.0 + 2.0 * 2f64.sqrt()), "{}", s.length);
        assert!(close(s.area, 2f64.sqrt()));
    }

    #[test]
    fn an_inside_out_cube_has_negative_signed_area() {
        let c = cube(1.0, Vec3::ZERO);
        let flipped = single_part(c.positions().to_vec(), c.triangles().iter().map(|t| [t[0], t[2], t[1]]).collect());
        let s = cut(&flipped, Plane::axis(1, 0.5));
        assert!(close(s.area, 1.0) && close(s.signed_area, -1.0));
    }

    #[test]
    fn a_box_with_a_tunnel_has_its_hole_subtracted() {
        // Two nested cubes, the inner one inside out: a hollow box. Cut through both.
        let outer = cube(3.0, Vec3::ZERO);
        let inner = cube(1.0, Vec3::ONE);
        let mut p = outer.positions().to_vec();
        p.extend_from_slice(inner.positions());
        let mut t = outer.triangles().to_vec();
        t.extend(inner.triangles().iter().map(|t| [t[0] + 8, t[2] + 8, t[1] + 8]));
        let m = single_part(p, t);
        let s = cut(&m, Plane::axis(2, 1.5));
        assert_eq!(s.polylines.len(), 2);
        assert!(close(s.length, 12.0 + 4.0));
        assert!(close(s.area, 8.0) && close(s.signed_area, 8.0));
        assert!(close(cap_area(&s), 8.0));
    }

    #[test]
    fn an_open_mesh_gives_open_polylines() {
        // The cube without its top: a cut at z = 0.5 is still closed; a cut across x at 0.5
        // runs up the sides and stops at the open rim.
        let c = cube(1.0, Vec3::ZERO);
        let t: Vec<[u32; 3]> = c.triangles().iter().copied().filter(|t| !t.iter().all(|&v| v >= 4)).collect();
        let m = single_part(c.positions().to_vec(), t);
        let s = cut(&m, Plane::axis(0, 0.5));
        assert_eq!(s.polylines.len(), 1);
        assert!(!s.polylines[0].closed);
        assert!(close(s.length, 3.0));
        assert_eq!(s.area, 0.0);
        assert!(s.cap_triangles.is_empty());
    }

    #[test]
    fn only_the_nodes_the_plane_crosses() {
        let s = crate::testing::single_part(vec![], vec![]);
        assert_eq!(cut(&s, Plane::axis(0, 0.0)), Section::default());
        // Two cubes far apart: a plane through one never visits the other's leaves.
        let a = cube(1.0, Vec3::ZERO);
        let b = cube(1.0, Vec3::splat(10.0));
        let mut p = a.positions().to_vec();
        p.extend_from_slice(b.positions());
        let mut t = a.triangles().to_vec();
        t.extend(b.triangles().iter().map(|t| t.map(|v| v + 8)));
        let m = single_part(p, t);
        let bvh = Bvh::build(&m);
        let s = section(&m, &bvh, &Plane::axis(0, 0.5));
        assert!(close(s.area, 1.0));
        assert!(s.nodes_visited < bvh.node_count());
        assert_eq!(s.cut_triangles, 8);
    }
}
