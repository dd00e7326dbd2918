//! What a simplified mesh keeps besides positions: materials, per-corner UVs and normals,
//! per-vertex colours.
//!
//! Both engines remove vertices by collapsing them into a neighbour and keep every surviving
//! triangle's id, so a surviving corner either still sits on its own vertex, unmoved, or on a
//! vertex that moved or that a collapse re-pointed it to. An unmoved corner on its own vertex
//! keeps its value exactly. Any other corner takes its vertex's value in the triangle's *chart*
//! (the triangles reachable across edges whose two ends carry the same values on both sides):
//! the original value of that wedge where the vertex did not move, else the value interpolated
//! at the closest point of the original surface, when that point lies in the same chart (a
//! point across a seam would bring another chart's coordinates), else the wedge's original.
//! Seams and material borders survive because, unless `permissive`, the engine holds them as it
//! holds part borders ([`regions`]); with `permissive` the rule above still gives each corner
//! a value from its own chart.

use crate::bvh::Bvh;
use crate::geom::closest::closest_on_triangle;
use crate::mesh::{CornerAttribute, Mesh};
use crate::union_find::UnionFind;
use glam::{DVec3, Vec3};
use std::collections::HashMap;

/// Per triangle, the region the engine must keep borders between (its `part` classes): the
/// part, the material, the UV chart and the normal chart together, so UV seams, creases and
/// material borders are held like part borders (their vertices slide only along them, their
/// corners stay). `None` when `permissive` or when the mesh has nothing beyond its parts.
pub(super) fn regions(mesh: &Mesh, permissive: bool) -> Option<Vec<u32>> {
    let tris = mesh.triangles();
    // Folded word by word, not `!=`: slices of u32 compare with memcmp, a byte loop in WASM
    // (0.5% of the fast engine's time on fandisk and the bunny).
    let (m, p) = (mesh.triangle_materials(), mesh.triangle_parts());
    let materials_differ = m.len() != p.len() || m.iter().zip(p).fold(0, |d, (a, b)| d | (a ^ b)) != 0;
    if permissive || (mesh.uvs().is_none() && mesh.file_normals().is_none() && !materials_differ) {
        return None;
    }
    let uv = mesh.uvs().map(|a| charts(a, tris));
    let nr = mesh.file_normals().map(|a| charts(a, tris));
    let mut ids: HashMap<[u32; 4], u32> = HashMap::new();
    let region = (0..tris.len())
        .map(|t| {
            let k = [
                mesh.triangle_parts()[t],
                mesh.triangle_materials()[t],
                uv.as_ref().map_or(0, |c| c[t]),
                nr.as_ref().map_or(0, |c| c[t]),
            ];
            let next = ids.len() as u32;
            *ids.entry(k).or_insert(next)
        })
        .collect();
    Some(region)
}

/// A value compared as bits, with -0.0 equal to 0.0 (a file repeating a value under two
/// indices makes no seam).
fn key<const N: usize>(a: &CornerAttribute<N>, i: u32) -> [u32; N] {
    a.values[i as usize].map(|c| (c + 0.0).to_bits())
}

/// Chart id per triangle: union–find over the edges whose two ends carry equal values in both
/// triangles.
fn charts<const N: usize>(a: &CornerAttribute<N>, tris: &[[u32; 3]]) -> Vec<u32> {
    let mut sets = UnionFind::new(tris.len());
    // (low, high, triangle, corner of low, corner of high), sorted so an edge's sides meet.
    let mut edges: Vec<(u32, u32, u32, u8, u8)> = Vec::with_capacity(tris.len() * 3);
    for (t, tri) in tris.iter().enumerate() {
        for k in 0..3 {
            let (i, j) = (k, (k + 1) % 3);
            let (a0, b0) = (tri[i], tri[j]);
            if a0 == b0 {
                continue;
            }
            let (lo, hi, cl, ch) = if a0 < b0 { (a0, b0, i, j) } else { (b0, a0, j, i) };
            edges.push((lo, hi, t as u32, cl as u8, ch as u8));
        }
    }
    edges.sort_unstable();
    for run in edges.chunk_by(|x, y| (x.0, x.1) == (y.0, y.1)) {
        let (_, _, t0, l0, h0) = run[0];
        for &(_, _, t, l, h) in &run[1..] {
            let same = key(a, a.index[t0 as usize][l0 as usize]) == key(a, a.index[t as usize][l as usize])
                && key(a, a.index[t0 as usize][h0 as usize]) == key(a, a.index[t as usize][h as usize]);
            if same {
                sets.union(t0, t);
            }
        }
    }
    (0..tris.len() as u32).map(|t| sets.find(t)).collect()
}

/// What the run left: see [`carry`].
#[derive(Clone, Copy)]
struct Survivors<'a> {
    kept: &'a [u32],
    out_tris: &'a [[u32; 3]],
    moved: &'a [bool],
    positions: &'a [Vec3],
}

/// The surviving triangles' attribute, per the module comment. `kept[t']` is the original id
/// of output triangle t', `out_tris` its vertices in the original numbering, `moved[v]` whether
/// vertex v left its original position, `closest(v)` the original triangle and barycentric
/// weights nearest v's new position. `normalise` for unit vectors.
fn carry<const N: usize>(
    a: &CornerAttribute<N>,
    mesh: &Mesh,
    s: &Survivors,
    closest: &mut dyn FnMut(u32) -> Option<(u32, Vec3)>,
    normalise: bool,
) -> CornerAttribute<N> {
    let Survivors { kept, out_tris, moved, positions } = *s;
    let tris = mesh.triangles();
    let chart = charts(a, tris);
    let vt = mesh.vertex_triangles();
    let mut values: Vec<[f32; N]> = Vec::new();
    let mut made: HashMap<(u32, u32), u32> = HashMap::new();
    let mut old_to_new: HashMap<u32, u32> = HashMap::new();
    let mut keep_old = |i: u32, values: &mut Vec<[f32; N]>| {
        *old_to_new.entry(i).or_insert_with(|| {
            values.push(a.values[i as usize]);
            values.len() as u32 - 1
        })
    };
    // Vertex v's original value in chart c (its corner in a triangle of c), if it has one.
    let wedge = |v: u32, c: u32| {
        vt.row(v as usize).iter().find(|&&t| chart[t as usize] == c).map(|&t| {
            let k = tris[t as usize].iter().position(|&x| x == v).expect("a vertex's triangle holds it");
            a.index[t as usize][k]
        })
    };
    let mut index = Vec::with_capacity(kept.len());
    for (&t, out) in kept.iter().zip(out_tris) {
        let c = chart[t as usize];
        let mut idx = [0u32; 3];
        for k in 0..3 {
            let v = out[k];
            if tris[t as usize][k] == v && !moved[v as usize] {
                idx[k] = keep_old(a.index[t as usize][k], &mut values);
                continue;
            }
            if !moved[v as usize] {
                if let Some(i) = wedge(v, c) {
                    idx[k] = keep_old(i, &mut values);
                    continue;
                }
            }
            idx[k] = match made.get(&(v, c)) {
                Some(&i) => i,
                None => {
                    // The hit, or across a seam the nearest triangle of this chart around it.
                    let hit = closest(v).and_then(|(h, w)| {
                        if chart[h as usize] == c {
                            return Some((h, w));
                        }
                        let p = positions[v as usize].as_dvec3();
                        let mut best: Option<(f64, u32, DVec3)> = None;
                        for &x in &tris[h as usize] {
                            for &t2 in vt.row(x as usize).iter().filter(|&&t2| chart[t2 as usize] == c) {
                                let [a0, b0, c0] = mesh.corners(t2 as usize).map(|q| q.as_dvec3());
                                let q = closest_on_triangle(p, a0, b0, c0);
                                let d = q.distance_squared(p);
                                if best.is_none_or(|(bd, _, _)| d < bd) {
                                    best = Some((d, t2, q));
                                }
                            }
                        }
                        best.map(|(_, t2, q)| (t2, barycentric(q.as_vec3(), mesh.corners(t2 as usize))))
                    });
                    let value = match hit {
                        Some((h, w)) => {
                            let tv = a.triangle(h as usize);
                            let mut x = [0f32; N];
                            for (j, xj) in x.iter_mut().enumerate() {
                                *xj = w.x * tv[0][j] + w.y * tv[1][j] + w.z * tv[2][j];
                            }
                            if normalise {
                                let len = x.iter().map(|c| c * c).sum::<f32>().sqrt();
                                if len > 0.0 {
                                    x.iter_mut().for_each(|c| *c /= len);
                                }
                            }
                            x
                        }
                        // No triangle of the chart near: the wedge's own value, else the
                        // corner's original one.
                        None => a.values[wedge(v, c).unwrap_or(a.index[t as usize][k]) as usize],
                    };
                    values.push(value);
                    let i = values.len() as u32 - 1;
                    made.insert((v, c), i);
                    i
                }
            };
        }
        index.push(idx);
    }
    CornerAttribute::new(values, index)
}

/// Barycentric weights of `p` (on or near triangle `abc`) in it.
fn barycentric(p: Vec3, [a, b, c]: [Vec3; 3]) -> Vec3 {
    let (e0, e1, e2) = (b - a, c - a, p - a);
    let (d00, d01, d11) = (e0.dot(e0), e0.dot(e1), e1.dot(e1));
    let (d20, d21) = (e2.dot(e0), e2.dot(e1));
    let den = d00 * d11 - d01 * d01;
    if den.abs() <= f32::MIN_POSITIVE {
        return Vec3::new(1.0, 0.0, 0.0);
    }
    let v = ((d11 * d20 - d01 * d21) / den).clamp(0.0, 1.0);
    let w = ((d00 * d21 - d01 * d20) / den).clamp(0.0, 1.0 - v);
    Vec3::new(1.0 - v - w, v, w)
}

/// `out` (the compacted surviving triangles, `kept` their original ids, `used` the original id
/// of each output vertex, `positions` every vertex's position after the run in the original
/// numbering) with the materials, UVs, normals and colours of `mesh` carried over.
pub(super) fn carry_all(mesh: &Mesh, out: Mesh, kept: &[u32], used: &[u32], positions: &[Vec3]) -> Mesh {
    let mats: Vec<u32> = kept.iter().map(|&t| mesh.triangle_materials()[t as usize]).collect();
    let mut out = out.with_materials(mats, mesh.materials().to_vec()).expect("the input's material ids");
    if mesh.uvs().is_none() && mesh.file_normals().is_none() && mesh.vertex_colors().is_none() {
        return out;
    }
    let moved: Vec<bool> = positions
        .iter()
        .zip(mesh.positions())
        .map(|(p, q)| p.to_array().map(f32::to_bits) != q.to_array().map(f32::to_bits))
        .collect();
    let out_tris: Vec<[u32; 3]> = out.triangles().iter().map(|t| t.map(|v| used[v as usize])).collect();
    let bvh = moved.iter().any(|&m| m).then(|| Bvh::build(mesh));
    let mut cache: HashMap<u32, Option<(u32, Vec3)>> = HashMap::new();
    let mut closest = |v: u32| {
        *cache.entry(v).or_insert_with(|| {
            let p = positions[v as usize];
            let (t, q, _) = bvh.as_ref()?.closest_point(mesh, p)?;
            Some((t, barycentric(q, mesh.corners(t as usize))))
        })
    };
    let survivors = Survivors { kept, out_tris: &out_tris, moved: &moved, positions };
    if let Some(uv) = mesh.uvs() {
        let a = carry(uv, mesh, &survivors, &mut closest, false);
        out = out.with_uvs(a).expect("carried UVs index their values");
    }
    if let Some(nr) = mesh.file_normals() {
        let a = carry(nr, mesh, &survivors, &mut closest, true);
        out = out.with_normals(a).expect("carried normals index their values");
    }
    if let Some(colors) = mesh.vertex_colors() {
        let c = used.iter().map(|&v| colors[v as usize]).collect();
        out = out.with_colors(c).expect("one colour per kept vertex");
    }
    out
}
