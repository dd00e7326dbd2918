//! Which vertices' fans are embedded around them, so the self-intersection walk can skip every
//! pair of triangles sharing such a vertex (the certification is described in
//! `self_intersect`'s module doc: one projection, one orientation, one winding; all `orient2d`).

use crate::geom::predicates::{orient2d_sign as o2, proj};
use crate::mesh::Mesh;
use glam::Vec3;

/// 2D point (one coordinate projection).
type P2 = [f64; 2];

/// Per vertex: whether its fan is certified embedded (see the module doc), so that no two
/// triangles around it meet beyond what they share. A vertex with fewer than two triangles is
/// trivially so. Non-manifold, inconsistently oriented, pinched or zero-area fans are not
/// certified; their pairs go to the pairwise rule.
pub fn embedded_fans(mesh: &Mesh) -> Vec<bool> {
    let pos = mesh.positions();
    let tris = mesh.triangles();
    let fans = mesh.vertex_triangles();
    let mut out = vec![false; pos.len()];
    let mut links: Vec<(u32, u32)> = Vec::new();
    let mut ring: Vec<P2> = Vec::new();
    let mut ids: Vec<u32> = Vec::new();
    for (v, ok) in out.iter_mut().enumerate() {
        let fan = fans.row(v);
        if fan.len() < 2 {
            *ok = true;
            continue;
        }
        *ok = certify_fan(v as u32, fan, tris, pos, &mut links, &mut ring, &mut ids);
    }
    out
}

/// Fans above this many triangles (polygon fans) are left to the pairwise rule: finding a
/// chain's start is a quadratic scan.
const MAX_FAN: usize = 64;

/// The coordinate axis along which `n` is largest, and the sign of that component (0 for a
/// zero vector).
#[inline]
fn dominant_axis(n: Vec3) -> (usize, i8) {
    let a = n.abs();
    let axis = if a.x >= a.y && a.x >= a.z {
        0
    } else if a.y >= a.z {
        1
    } else {
        2
    };
    (axis, (n[axis] > 0.0) as i8 - (n[axis] < 0.0) as i8)
}

/// The fan test for one vertex; `links`, `ring` and `ids` are scratch.
fn certify_fan(
    v: u32,
    fan: &[u32],
    tris: &[[u32; 3]],
    pos: &[Vec3],
    links: &mut Vec<(u32, u32)>,
    ring: &mut Vec<P2>,
    ids: &mut Vec<u32>,
) -> bool {
    if fan.len() > MAX_FAN {
        return false;
    }
    links.clear();
    // Each triangle as its link edge a → b (v a b in its own orientation).
    for &t in fan {
        let [i, j, k] = tris[t as usize];
        let (a, b) = if i == v {
            (j, k)
        } else if j == v {
            (k, i)
        } else {
            (i, j)
        };
        if a == v || b == v || a == b {
            return false;
        }
        links.push((a, b));
    }
    let pv = pos[v as usize];
    let normal_of = |(a, b): (u32, u32)| (pos[a as usize] - pv).cross(pos[b as usize] - pv);
    // Walk the links from the first: one cycle through all of them returns to its start after
    // exactly k steps and not before (each step takes the first link leaving the current
    // vertex, so k distinct vertices mean k distinct links).
    let k = links.len();
    let first = links[0].0;
    ids.clear();
    let mut cur = first;
    for step in 0..k {
        match links.iter().find(|l| l.0 == cur) {
            Some(&(_, b)) if b != first || step == k - 1 => {
                ids.push(cur);
                cur = b;
            }
            _ => break,
        }
    }
    if ids.len() < k || cur != first {
        // A chain (boundary vertex) or worse. The normal only picks the projection: f32 is
        // plenty.
        let (axis, sigma) = dominant_axis(links.iter().map(|&l| normal_of(l)).sum());
        if sigma == 0 {
            return false;
        }
        let c = proj(pv.as_dvec3(), axis);
        let at = |u: u32| proj(pos[u as usize].as_dvec3(), axis);
        if links.iter().any(|&(a, b)| o2(c, at(a), at(b)) != sigma) {
            return false;
        }
        return certify_chain(links, ring, c, &at, sigma);
    }
    // A cycle (of three or more: two triangles on the same two edges turn opposite ways, so
    // they fail below). Project along the first triangle's dominant axis (the fan is usually
    // flat enough), else along the summed normal's.
    let try_axis = |(axis, sigma): (usize, i8), ring: &mut Vec<P2>| {
        if sigma == 0 {
            return false;
        }
        ring.clear();
        ring.extend(ids.iter().map(|&u| proj(pos[u as usize].as_dvec3(), axis)));
        cycle_winds_once(proj(pv.as_dvec3(), axis), ring, sigma)
    };
    let first_axis = dominant_axis(normal_of(links[0]));
    if try_axis(first_axis, ring) {
        return true;
    }
    let summed = dominant_axis(links.iter().map(|&l| normal_of(l)).sum());
    summed != first_axis && try_axis(summed, ring)
}

/// The projected link cycle `d` around `c`: every step turns the same way (`sigma`, so under
/// 180°), and the turns wind once. The winding counts the steps crossing the ray from c along
/// the projection's first axis (half-open: a step ending on it counts, one starting on it does
/// not) in the frame where the turns are counter-clockwise (mirrored for sigma < 0): exact
/// coordinate comparisons.
#[inline]
fn cycle_winds_once(c: P2, d: &[P2], sigma: i8) -> bool {
    let below = |p: P2| if sigma > 0 { p[1] < c[1] } else { p[1] > c[1] };
    let mut crossings = 0;
    let mut prev = d[d.len() - 1];
    for &p in d {
        if o2(c, prev, p) != sigma {
            return false;
        }
        crossings += (below(prev) && !below(p)) as u32;
        prev = p;
    }
    crossings == 1
}

/// A boundary vertex: the links must form one chain whose directions from v sweep less than
/// a full turn. `links` already passed the orientation test.
fn certify_chain(links: &[(u32, u32)], ring: &mut Vec<P2>, c: P2, at: &impl Fn(u32) -> P2, sigma: i8) -> bool {
    let k = links.len();
    if links.iter().enumerate().any(|(i, l)| links[..i].iter().any(|m| m.0 == l.0 || m.1 == l.1)) {
        return false;
    }
    // The chain starts at the one link vertex no link ends at.
    let mut starts = links.iter().filter(|l| !links.iter().any(|m| m.1 == l.0));
    let (Some(&(first, _)), None) = (starts.next(), starts.next()) else { return false };
    ring.clear();
    let mut cur = first;
    for _ in 0..k {
        let Some(&(_, b)) = links.iter().find(|l| l.0 == cur) else { return false };
        ring.push(at(cur));
        cur = b;
    }
    if links.iter().any(|l| l.0 == cur) {
        return false;
    }
    ring.push(at(cur));
    // No step after the first passes the first direction: the sweep stays under a full turn.
    let d = &ring[..];
    !(1..k).any(|i| o2(c, d[i], d[0]) == sigma && o2(c, d[0], d[i + 1]) != -sigma)
}
