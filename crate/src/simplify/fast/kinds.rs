//! Vertex kinds, classified once before the first pass, and the quadrics they start with.
//!
//! - *Manifold*: inside one region (every edge has two triangles of the same region). It may
//!   go into any neighbour.
//! - *Border*: on exactly two border edges (a boundary edge: one triangle; or a region border:
//!   two triangles of different regions, where regions are parts, or finer ones holding UV
//!   seams, normal creases and material borders: `attributes::regions`) and nothing else. It
//!   goes only along a border edge, into a border or locked vertex, so borders keep their line
//!   and regions never merge (meshoptimizer's border and seam kinds in one: our positions are
//!   welded, the seam is a region border).
//! - *Locked*: border corners, non-manifold vertices, vertices where regions meet at a point,
//!   every border vertex with `lock_border`, the vertices the caller locks. Never moves or goes.
//!
//! A collapse never changes a vertex's kind: what it could change (a border's line, a region's
//! extent) the rules above keep.

use super::adjacency::Adjacency;
use super::quadric::Quadric;
use glam::Vec3;

pub(super) const MANIFOLD: u8 = 0;
pub(super) const BORDER: u8 = 1;
pub(super) const LOCKED: u8 = 2;

/// Penalty-plane weight for border edges, times |edge|² (an area, as the faces' weights).
const BORDER_WEIGHT: f32 = 10.0;

/// Each vertex's quadric: the planes of its triangles, weighted by area (Garland–Heckbert's
/// choice, not meshoptimizer's √area). One run's max swings with the last bit of the weights
/// (a 1e-6 relative change took fandisk 1% from 2.19% to 7.75% of the diagonal), so the two
/// were compared over fifteen such perturbations (±1e-6 … 7e-6) of the eight bench rows: with
/// √area 90 of the 120 maxima were at or under meshoptimizer's and the bunny's median at 1%
/// above it (1.74 vs 1.32); with area, and the border weight an area too, 104 of 120 and no
/// row's median above. Means the same either way.
#[inline(never)]
pub(super) fn face_quadrics(pos: &[Vec3], tris: &[[u32; 3]]) -> Vec<Quadric> {
    let mut quad = vec![Quadric::default(); pos.len()];
    for tri in tris {
        let [a, b, c] = tri.map(|v| pos[v as usize]);
        let n = (b - a).cross(c - a);
        let len = n.length();
        if len > 0.0 {
            let u = n / len;
            let q = Quadric::plane(u, -u.dot(a), len * 0.5);
            for &v in tri {
                quad[v as usize].add(&q);
            }
        }
    }
    quad
}

/// Kinds (see the module comment) of every vertex, and the border penalty planes added to
/// `quad`: through each border edge, perpendicular to its triangle. `region` per slot, `None`
/// for a mesh of one region (then no region is read).
#[inline(never)]
pub(super) fn classify(
    pos: &[Vec3],
    tris: &[[u32; 3]],
    region: Option<&[u32]>,
    adj: &Adjacency,
    quad: &mut [Quadric],
    lock_border: bool,
) -> Vec<u8> {
    match region {
        Some(r) => classify_with::<true>(pos, tris, r, adj, quad, lock_border),
        None => classify_with::<false>(pos, tris, &[], adj, quad, lock_border),
    }
}

/// Per neighbour of the vertex at hand (valid where `mark` is that vertex): triangles
/// shared, the first and the second of them as indices into the vertex's ring; one record
/// each, so a neighbour costs one cache line (four arrays were four misses).
#[derive(Clone, Copy)]
struct Seen {
    mark: u32,
    tally: u32,
    first: u32,
    second: u32,
}

#[inline(always)]
fn classify_with<const REGIONS: bool>(
    pos: &[Vec3],
    tris: &[[u32; 3]],
    region: &[u32],
    adj: &Adjacency,
    quad: &mut [Quadric],
    lock_border: bool,
) -> Vec<u8> {
    let nv = pos.len();
    let mut kind = vec![MANIFOLD; nv];
    let mut seen = vec![Seen { mark: u32::MAX, tally: 0, first: 0, second: 0 }; nv];
    let mut ring: Vec<u32> = Vec::with_capacity(32);
    for a in 0..nv as u32 {
        let slots = adj.slots(a);
        let region_of = |k: u32| if REGIONS { region[slots[k as usize] as usize] } else { 0 };
        match closed_fan::<REGIONS>(a, adj.ring(a), &mut seen, region_of) {
            Some(multi) => {
                if multi {
                    kind[a as usize] = LOCKED;
                }
                continue;
            }
            // Whatever the walk marked, unmarked, for the full count.
            None => {
                for pair in adj.ring(a) {
                    for &v in pair {
                        seen[v as usize].mark = u32::MAX;
                    }
                }
            }
        }
        ring.clear();
        let mut reg = u32::MAX;
        let mut multi = false;
        for (k, &pair) in adj.ring(a).iter().enumerate() {
            let k = k as u32;
            if REGIONS {
                let r = region_of(k);
                multi |= reg != u32::MAX && r != reg;
                reg = r;
            }
            for v in pair {
                let s = &mut seen[v as usize];
                if s.mark != a {
                    *s = Seen { mark: a, tally: 1, first: k, second: 0 };
                    ring.push(v);
                } else {
                    s.tally += 1;
                    s.second = k;
                }
            }
        }
        let mut complex = false;
        let mut borders = 0;
        for &b in &ring {
            let Seen { tally, first, second, .. } = seen[b as usize];
            let border = match tally {
                1 => true,
                2 => REGIONS && region_of(first) != region_of(second),
                _ => {
                    complex = true;
                    false
                }
            };
            if border {
                borders += 1;
                // Each border edge's planes once, from its higher end.
                if b < a {
                    border_plane(pos, tris, quad, a, b, slots[first as usize]);
                    if tally == 2 {
                        border_plane(pos, tris, quad, a, b, slots[second as usize]);
                    }
                }
            }
        }
        kind[a as usize] = if complex || (borders == 0 && multi) {
            LOCKED
        } else if borders == 0 {
            MANIFOLD
        } else if borders == 2 && !lock_border {
            BORDER
        } else {
            LOCKED
        };
    }
    kind
}

/// `Some(multi)` if every edge at `a` has two triangles of one region, i.e. no border and
/// nothing complex (the full count of `classify_with` would find the same; `multi`: the ring
/// holds more than one region), `None` if that is not shown, and then `seen` holds marks of
/// `a`. Shown when the triangles' first corners (the edges `a → x`) are distinct, their last
/// ones (`y → a`) too, and every last one is a first one: then the two sets are equal and each
/// neighbour is on exactly two triangles. Most vertices pass with one mark per triangle and
/// one look, where the full count takes two marks and a second walk (a third of the
/// classification's instructions).
#[inline(always)]
fn closed_fan<const REGIONS: bool>(
    a: u32,
    ring: &[[u32; 2]],
    seen: &mut [Seen],
    region_of: impl Fn(u32) -> u32,
) -> Option<bool> {
    for (k, &[x, _]) in ring.iter().enumerate() {
        let s = &mut seen[x as usize];
        if s.mark == a {
            return None;
        }
        *s = Seen { mark: a, tally: 0, first: k as u32, second: 0 };
    }
    let mut multi = false;
    let reg0 = if REGIONS && !ring.is_empty() { region_of(0) } else { 0 };
    for (k, &[_, y]) in ring.iter().enumerate() {
        let s = &mut seen[y as usize];
        if s.mark != a || s.tally != 0 {
            return None;
        }
        s.tally = 1;
        if REGIONS {
            let r = region_of(k as u32);
            if region_of(s.first) != r {
                return None;
            }
            multi |= r != reg0;
        }
    }
    Some(multi)
}

fn border_plane(pos: &[Vec3], tris: &[[u32; 3]], quad: &mut [Quadric], a: u32, b: u32, t: u32) {
    let [p, q, r] = tris[t as usize].map(|v| pos[v as usize]);
    let n = (q - p).cross(r - p);
    let (pa, pb) = (pos[a as usize], pos[b as usize]);
    let dir = pb - pa;
    let m = dir.cross(n).normalize_or_zero();
    if m != Vec3::ZERO {
        let wt = BORDER_WEIGHT * dir.length_squared();
        let mut plane = Quadric::plane(m, -m.dot(pa), wt);
        // The triangle's own plane at the same weight, adding error but no weight: the penalty
        // weight alone divided a border vertex's face error down ~20×, and a bunny hole's rim
        // left its surface by 0.37% of the diagonal at 10% (0.16% with this; meshoptimizer
        // mixes the same way).
        let u = n.normalize_or_zero();
        let mut face = Quadric::plane(u, -u.dot(pa), wt);
        face.w = 0.0;
        plane.add(&face);
        quad[a as usize].add(&plane);
        quad[b as usize].add(&plane);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A 3×3-vertex grid: two triangles per square.
    fn grid3() -> (Vec<Vec3>, Vec<[u32; 3]>) {
        let pos = (0..9).map(|i| Vec3::new((i % 3) as f32, (i / 3) as f32, 0.0)).collect();
        let mut tris = Vec::new();
        for y in 0..2 {
            for x in 0..2 {
                let v = y * 3 + x;
                tris.push([v, v + 1, v + 4]);
                tris.push([v, v + 4, v + 3]);
            }
        }
        (pos, tris)
    }

    #[test]
    fn the_centre_is_manifold_the_sides_border_the_corners_too_and_regions_hold() {
        let (pos, tris) = grid3();
        let mut adj = Adjacency::default();
        adj.rebuild(pos.len(), &tris, true);
        let mut quad = face_quadrics(&pos, &tris);
        let one = vec![0; tris.len()];
        let k = classify(&pos, &tris, None, &adj, &mut quad, false);
        // Every grid corner is on two boundary edges: a border vertex that slides.
        assert_eq!(k, vec![BORDER, BORDER, BORDER, BORDER, MANIFOLD, BORDER, BORDER, BORDER, BORDER]);
        assert!(quad[1].eval(Vec3::new(1.0, 0.5, 0.0)) > 0.0, "the penalty plane holds the boundary");
        assert_eq!(quad[4].eval(Vec3::new(1.3, 0.7, 0.0)), 0.0, "inside: only the face planes");
        let mut quad = face_quadrics(&pos, &tris);
        let locked = classify(&pos, &tris, Some(&one), &adj, &mut quad, true);
        assert_eq!(locked.iter().filter(|&&k| k == LOCKED).count(), 8);
        // The left column of squares another region: the middle column's vertices turn border,
        // the centre included, and where the seam meets the boundary is a corner.
        let halves: Vec<u32> = (0..tris.len()).map(|t| u32::from((t / 2) % 2 == 1)).collect();
        let mut quad = face_quadrics(&pos, &tris);
        let k = classify(&pos, &tris, Some(&halves), &adj, &mut quad, false);
        assert_eq!((k[1], k[4], k[7]), (LOCKED, BORDER, LOCKED));
        assert_eq!((k[3], k[5]), (BORDER, BORDER));
    }

    #[test]
    fn a_flipped_triangle_or_a_third_one_on_an_edge_takes_the_full_count_and_agrees_with_it() {
        // An octahedron: every vertex a closed fan of four.
        let pos = vec![Vec3::X, -Vec3::X, Vec3::Y, -Vec3::Y, Vec3::Z, -Vec3::Z];
        let mut tris = vec![[0, 2, 4], [2, 1, 4], [1, 3, 4], [3, 0, 4], [2, 0, 5], [1, 2, 5], [3, 1, 5], [0, 3, 5]];
        let kinds = |tris: &[[u32; 3]]| {
            let mut adj = Adjacency::default();
            adj.rebuild(pos.len(), tris, true);
            let mut quad = face_quadrics(&pos, tris);
            classify(&pos, tris, None, &adj, &mut quad, false)
        };
        assert_eq!(kinds(&tris), vec![MANIFOLD; 6]);
        // One triangle the other way round: its corners' fans are no longer closed by
        // orientation, but every edge still has two triangles.
        tris[0] = [0, 4, 2];
        assert_eq!(kinds(&tris), vec![MANIFOLD; 6]);
        // A third triangle on the edge 0–2: its ends complex, the new corner on two boundary
        // edges.
        let mut more = tris.clone();
        more.push([0, 2, 3]);
        let k = kinds(&more);
        assert_eq!((k[0], k[2]), (LOCKED, LOCKED));
        // Regions: a fan of one region is manifold, a seam through it makes a border.
        let mut adj = Adjacency::default();
        adj.rebuild(pos.len(), &tris, true);
        let mut quad = face_quadrics(&pos, &tris);
        let one = vec![7; tris.len()];
        assert_eq!(classify(&pos, &tris, Some(&one), &adj, &mut quad, false), vec![MANIFOLD; 6]);
        let upper: Vec<u32> = (0..tris.len() as u32).map(|t| t / 4).collect();
        let k = classify(&pos, &tris, Some(&upper), &adj, &mut quad, false);
        assert_eq!(k, vec![BORDER, BORDER, BORDER, BORDER, MANIFOLD, MANIFOLD]);
    }
}
