//! What both strategies share: the edge table, unit normals, and compaction of the result
//! (deleted triangles out, unreferenced vertices out, part of every triangle kept).

use crate::mesh::Mesh;
use glam::{DVec3, Vec3};

/// Undirected edge key: `lo << 32 | hi`.
#[cfg(test)]
pub(crate) fn edge_key(a: u32, b: u32) -> u64 {
    let (lo, hi) = if a < b { (a, b) } else { (b, a) };
    (lo as u64) << 32 | hi as u64
}

/// Every (edge key, triangle) pair of the given triangles, sorted by key: equal keys are
/// consecutive, so a run of length 1 is a boundary edge, 2 an ordinary one, 3+ non-manifold.
/// Triangles with a repeated index are left out. (QEM groups edges per vertex instead, in the
/// same order, without this global sort; this stays as the reference for tests.)
#[cfg(test)]
pub(crate) fn edge_table(triangles: &[[u32; 3]], keep: impl Fn(usize) -> bool) -> Vec<(u64, u32)> {
    let mut keys = Vec::with_capacity(triangles.len() * 3);
    for (t, tri) in triangles.iter().enumerate() {
        if !keep(t) || has_repeat(tri) {
            continue;
        }
        for (a, b) in [(tri[0], tri[1]), (tri[1], tri[2]), (tri[2], tri[0])] {
            keys.push((edge_key(a, b), t as u32));
        }
    }
    keys.sort_unstable();
    keys
}

/// Sorts `keys` by their bits from `lowest` up, stably (LSD radix, 11-bit digits): `32` sorts
/// by the whole high half.
pub(crate) fn radix_sort_high(keys: &mut Vec<u64>, scratch: &mut Vec<u64>, lowest: u32) {
    scratch.clear();
    scratch.resize(keys.len(), 0);
    let mut shift = lowest;
    while shift < 64 {
        let mut hist = [0usize; 2048];
        for &k in keys.iter() {
            hist[((k >> shift) & 0x7ff) as usize] += 1;
        }
        let mut acc = 0;
        for h in hist.iter_mut() {
            let c = *h;
            *h = acc;
            acc += c;
        }
        for &k in keys.iter() {
            let d = ((k >> shift) & 0x7ff) as usize;
            scratch[hist[d]] = k;
            hist[d] += 1;
        }
        std::mem::swap(keys, scratch);
        shift += 11;
    }
}

pub(crate) fn has_repeat(t: &[u32; 3]) -> bool {
    t[0] == t[1] || t[1] == t[2] || t[2] == t[0]
}

/// Twice-the-area normal in f64.
pub(crate) fn cross(a: DVec3, b: DVec3, c: DVec3) -> DVec3 {
    (b - a).cross(c - a)
}

pub(crate) fn unit_normal(p: [Vec3; 3]) -> DVec3 {
    let [a, b, c] = p.map(|v| v.as_dvec3());
    cross(a, b, c).normalize_or_zero()
}

/// The mesh of the live triangles (`alive[t]`), in their order, over the vertices they use
/// (in their order), with `parts` as given.
pub(crate) fn compact(mesh: &Mesh, positions: &[Vec3], triangles: &[[u32; 3]], alive: &[bool]) -> Mesh {
    const NONE: u32 = u32::MAX;
    let mut remap = vec![NONE; positions.len()];
    let mut used: Vec<u32> = Vec::new();
    for (t, tri) in triangles.iter().enumerate() {
        if alive[t] {
            for &v in tri {
                if remap[v as usize] == NONE {
                    remap[v as usize] = 0;
                }
            }
        }
    }
    let mut out_pos = Vec::new();
    for (v, r) in remap.iter_mut().enumerate() {
        if *r != NONE {
            *r = out_pos.len() as u32;
            out_pos.push(positions[v]);
            used.push(v as u32);
        }
    }
    let mut out_tris = Vec::new();
    let mut out_parts = Vec::new();
    let mut kept = Vec::new();
    for (t, tri) in triangles.iter().enumerate() {
        if alive[t] {
            out_tris.push(tri.map(|v| remap[v as usize]));
            out_parts.push(mesh.triangle_parts()[t]);
            kept.push(t as u32);
        }
    }
    let out = Mesh::new(out_pos, out_tris, out_parts, mesh.parts().to_vec())
        .expect("compaction keeps indices, part ids and finite positions valid");
    super::attributes::carry_all(mesh, out, &kept, &used, positions)
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::mesh::Part;

    /// A flat `w`×`h`-vertex grid in the z = 0 plane, each square split along the same diagonal.
    pub(crate) fn grid(w: u32, h: u32) -> Mesh {
        let mut p = Vec::new();
        for y in 0..h {
            for x in 0..w {
                p.push(Vec3::new(x as f32, y as f32, 0.0));
            }
        }
        let mut t = Vec::new();
        for y in 0..h - 1 {
            for x in 0..w - 1 {
                let i = y * w + x;
                t.push([i, i + 1, i + w]);
                t.push([i + 1, i + w + 1, i + w]);
            }
        }
        let n = t.len();
        Mesh::new(p, t, vec![0; n], vec![Part { name: None, color: None }]).unwrap()
    }

    #[test]
    fn compaction_drops_dead_triangles_and_unused_vertices() {
        let m = grid(3, 2);
        let alive = [false, true, true, false];
        let out = compact(&m, m.positions(), m.triangles(), &alive);
        // triangles 1 = [1,4,3] and 2 = [1,2,4]: vertices 1,2,3,4 → 0,1,2,3
        assert_eq!(out.triangles(), &[[0, 3, 2], [0, 1, 3]]);
        assert_eq!(out.positions().len(), 4);
        assert_eq!(out.positions()[0], Vec3::new(1.0, 0.0, 0.0));
    }

    #[test]
    fn radix_sort_orders_by_the_high_half_stably() {
        let mut keys: Vec<u64> =
            (0..5000u64).map(|i| (u64::from((((i * 2_654_435_761) % 100_003) as f32).to_bits()) << 32) | i).collect();
        let mut want = keys.clone();
        want.sort_by_key(|k| (k >> 32, *k as u32));
        radix_sort_high(&mut keys, &mut Vec::new(), 32);
        assert_eq!(keys, want);
        // From bit 41 up: keys equal above it keep their input order.
        let mut coarse: Vec<u64> = (0..3000u64).map(|i| ((i * 7919) % 1000) << 39 | i).collect();
        let mut want = coarse.clone();
        want.sort_by_key(|k| k >> 41);
        radix_sort_high(&mut coarse, &mut Vec::new(), 41);
        assert_eq!(coarse, want);
    }

    #[test]
    fn edge_table_groups_shared_edges() {
        let m = grid(3, 2);
        let e = edge_table(m.triangles(), |_| true);
        assert_eq!(e.len(), 12);
        let shared = e.windows(2).filter(|w| w[0].0 == w[1].0).count();
        assert_eq!(shared, 3, "the two diagonals and the middle vertical edge");
    }
}
