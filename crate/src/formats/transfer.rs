//! A simplified level's attributes, carried over from the mesh it was made from: the
//! simplifiers keep positions and parts only, so a textured model's level would lose its UVs,
//! file normals, vertex colours and materials (and with them its texture and MTL colours).
//!
//! Attribute transfer by closest point (as in MeshLab's "vertex attribute transfer"): each
//! level triangle takes the material of the source triangle nearest its centroid, and each of
//! its corners the source attributes interpolated (barycentric) at the corner's closest point
//! on the source triangle nearest a point just inside the level triangle from that corner — so
//! a corner on a UV seam takes the value of its own triangle's side of the seam. A corner whose
//! value matches its vertex's own (taken from the source triangle nearest the vertex) shares
//! that value, so only real seams split.

use crate::bvh::Bvh;
use crate::geom::closest_on_triangle;
use crate::mesh::{CornerAttribute, Mesh};
use glam::Vec3;

/// UV or normal components closer than this are the same value (a seam is far above it).
const SAME: f32 = 1e-4;

/// `level` with `source`'s UVs, file normals, colours and materials where `source` has them;
/// `None` when it has none of them (or `level` already has its own): keep `level` as it is.
pub fn carry(source: &Mesh, level: &Mesh) -> Option<Mesh> {
    let materials = source.materials().iter().any(|m| m.name.is_some() || m.color.is_some() || !m.maps.is_empty());
    // Only what the simplifier did not keep itself (qem and classic carry materials and
    // attributes through their collapses; transfer is for a level made without them).
    let missing = (source.uvs().is_some() && level.uvs().is_none())
        || (source.file_normals().is_some() && level.file_normals().is_none())
        || (source.vertex_colors().is_some() && level.vertex_colors().is_none())
        || (materials && level.materials() != source.materials());
    if !missing || level.triangles().is_empty() || level.uvs().is_some() || level.file_normals().is_some() {
        return None;
    }
    let bvh = Bvh::build(source);
    let nearest = |p: Vec3| bvh.closest_point(source, p).map_or(0, |(t, _, _)| t as usize);
    let (positions, triangles) = (level.positions(), level.triangles());
    let tri_of: Vec<usize> = triangles
        .iter()
        .map(|t| nearest((positions[t[0] as usize] + positions[t[1] as usize] + positions[t[2] as usize]) / 3.0))
        .collect();
    // A hundredth of the way from each corner to its triangle's centroid.
    let corner_tri: Vec<[usize; 3]> = triangles
        .iter()
        .map(|t| {
            let p = t.map(|v| positions[v as usize]);
            let c = (p[0] + p[1] + p[2]) / 3.0;
            p.map(|q| nearest(q + 0.01 * (c - q)))
        })
        .collect();
    let vertex_tri: Vec<usize> = positions.iter().map(|&p| nearest(p)).collect();
    let weights = |st: usize, p: Vec3| barycentric(source, st, p);

    let mut out = level.clone();
    if let Some(uvs) = source.uvs() {
        out = match out.with_uvs(corner_values(uvs, &corner_tri, &vertex_tri, triangles, positions, &weights, |v| v)) {
            Ok(m) => m,
            Err(_) => return None,
        };
    }
    if let Some(normals) = source.file_normals() {
        let unit = |n: [f32; 3]| Vec3::from_array(n).try_normalize().unwrap_or(Vec3::Z).to_array();
        out = match out.with_normals(corner_values(
            normals,
            &corner_tri,
            &vertex_tri,
            triangles,
            positions,
            &weights,
            unit,
        )) {
            Ok(m) => m,
            Err(_) => return None,
        };
    }
    if let Some(colors) = source.vertex_colors() {
        let per_vertex = positions
            .iter()
            .zip(&vertex_tri)
            .map(|(&p, &st)| {
                let w = weights(st, p);
                let t = source.triangles()[st];
                let mut c = [0.0f32; 3];
                for k in 0..3 {
                    for (ch, &x) in c.iter_mut().zip(&colors[t[k] as usize]) {
                        *ch += w[k] * x;
                    }
                }
                c
            })
            .collect();
        out = match out.with_colors(per_vertex) {
            Ok(m) => m,
            Err(_) => return None,
        };
    }
    if materials {
        let tm = tri_of.iter().map(|&st| source.triangle_materials()[st]).collect();
        out = match out.with_materials(tm, source.materials().to_vec()) {
            Ok(m) => m,
            Err(_) => return None,
        };
    }
    Some(out)
}

/// Per-corner values of `attr` at the level's corners: interpolated on each corner's source
/// triangle, shared with the vertex's own value where they agree.
fn corner_values<const N: usize>(
    attr: &CornerAttribute<N>,
    corner_tri: &[[usize; 3]],
    vertex_tri: &[usize],
    triangles: &[[u32; 3]],
    positions: &[Vec3],
    weights: &dyn Fn(usize, Vec3) -> [f32; 3],
    finish: impl Fn([f32; N]) -> [f32; N],
) -> CornerAttribute<N> {
    let at = |st: usize, p: Vec3| {
        let w = weights(st, p);
        let corners = attr.index[st];
        let mut v = [0.0f32; N];
        for k in 0..3 {
            for (x, &y) in v.iter_mut().zip(&attr.values[corners[k] as usize]) {
                *x += w[k] * y;
            }
        }
        finish(v)
    };
    let mut values: Vec<[f32; N]> = positions.iter().zip(vertex_tri).map(|(&p, &st)| at(st, p)).collect();
    let index = triangles
        .iter()
        .zip(corner_tri)
        .map(|(tri, st)| {
            let mut k = 0;
            tri.map(|v| {
                let value = at(st[k], positions[v as usize]);
                k += 1;
                let own = values[v as usize];
                if value.iter().zip(&own).all(|(a, b)| (a - b).abs() <= SAME) {
                    v
                } else {
                    values.push(value);
                    (values.len() - 1) as u32
                }
            })
        })
        .collect();
    CornerAttribute::new(values, index)
}

/// Barycentric weights of p's closest point on source triangle `t` (non-negative, sum 1; a
/// degenerate triangle weighs its first corner).
fn barycentric(mesh: &Mesh, t: usize, p: Vec3) -> [f32; 3] {
    let tri = mesh.triangles()[t];
    let [a, b, c] = tri.map(|v| mesh.positions()[v as usize].as_dvec3());
    let q = closest_on_triangle(p.as_dvec3(), a, b, c);
    let (v0, v1, v2) = (b - a, c - a, q - a);
    let (d00, d01, d11, d20, d21) = (v0.dot(v0), v0.dot(v1), v1.dot(v1), v2.dot(v0), v2.dot(v1));
    let denom = d00 * d11 - d01 * d01;
    if denom.is_nan() || denom <= 1e-24 * (d00 * d11).max(f64::MIN_POSITIVE) {
        return [1.0, 0.0, 0.0];
    }
    let v = ((d11 * d20 - d01 * d21) / denom).clamp(0.0, 1.0);
    let w = ((d00 * d21 - d01 * d20) / denom).clamp(0.0, 1.0 - v);
    [(1.0 - v - w) as f32, v as f32, w as f32]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testing::cube;

    /// A 1×1 grid of n×n quads in z = 0 with u = x, v = y and two materials (left / right half).
    fn textured_grid(n: u32) -> Mesh {
        let mut p = Vec::new();
        for j in 0..=n {
            for i in 0..=n {
                p.push(Vec3::new(i as f32 / n as f32, j as f32 / n as f32, 0.0));
            }
        }
        let at = |i: u32, j: u32| j * (n + 1) + i;
        let mut t = Vec::new();
        let mut tm = Vec::new();
        for j in 0..n {
            for i in 0..n {
                t.push([at(i, j), at(i + 1, j), at(i + 1, j + 1)]);
                t.push([at(i, j), at(i + 1, j + 1), at(i, j + 1)]);
                tm.extend([u32::from(i >= n / 2); 2]);
            }
        }
        let uv: Vec<[f32; 2]> = p.iter().map(|q| [q.x, q.y]).collect();
        let parts = vec![0; t.len()];
        let mats = vec![
            crate::mesh::Material { name: Some("left".into()), ..Default::default() },
            crate::mesh::Material { name: Some("right".into()), ..Default::default() },
        ];
        Mesh::new(p, t.clone(), parts, vec![crate::mesh::Part { name: None, color: None }])
            .unwrap()
            .with_uvs(CornerAttribute::per_vertex(uv, &t))
            .unwrap()
            .with_materials(tm, mats)
            .unwrap()
    }

    #[test]
    fn a_level_gets_the_uvs_and_materials_of_the_surface_under_it() {
        let source = textured_grid(8);
        // A coarser grid over the same square: what a simplifier might leave.
        let coarse = textured_grid(2);
        let level =
            Mesh::new(coarse.positions().to_vec(), coarse.triangles().to_vec(), vec![0; 8], coarse.parts().to_vec())
                .unwrap();
        let out = carry(&source, &level).expect("attributes to carry");
        let uvs = out.uvs().expect("UVs carried");
        for (t, tri) in out.triangles().iter().enumerate() {
            for (k, &v) in tri.iter().enumerate() {
                let p = out.positions()[v as usize];
                let uv = uvs.triangle(t)[k];
                assert!((uv[0] - p.x).abs() < 1e-5 && (uv[1] - p.y).abs() < 1e-5, "u = x, v = y at {p:?}: {uv:?}");
            }
        }
        assert_eq!(uvs.values.len(), out.positions().len(), "no seam in the source, none made");
        assert_eq!(out.materials().len(), 2);
        for (t, tri) in out.triangles().iter().enumerate() {
            let cx = tri.iter().map(|&v| out.positions()[v as usize].x).sum::<f32>() / 3.0;
            assert_eq!(out.triangle_materials()[t], u32::from(cx >= 0.5), "triangle {t}");
        }
    }

    #[test]
    fn a_plain_source_leaves_the_level_as_it_is() {
        let m = cube(1.0, Vec3::ZERO);
        assert!(carry(&m, &m).is_none());
    }
}
