//! Vertices split where corners differ: a GPU vertex (and a glTF vertex) carries one position,
//! one UV and one normal, so a position whose corners carry several (a UV seam, a crease) is
//! drawn as several vertices. [`Split`] finds the unique (position, UV, normal) tuples of the
//! corners and keeps, for each drawn vertex, the core vertex it came from: picks, highlights
//! and anything else keyed by core ids still work, and triangle ids are unchanged (drawn
//! triangle t is core triangle t).
//!
//! [`DrawArrays`] is what the viewer uploads: positions, normals (the file's where it has them,
//! else the computed area-weighted ones, so a UV seam does not show as a shading seam), UVs,
//! vertex colours and indices over the split vertices.

use super::view_bounds::ViewBounds;
use crate::mesh::{CornerAttribute, Mesh};

const NONE: u32 = u32::MAX;

/// Drawn vertices as (core vertex, UV index, normal index), and the drawn vertex of each corner.
#[derive(Debug, Clone, PartialEq)]
pub struct Split {
    /// The core vertex of each drawn vertex.
    pub vertex: Vec<u32>,
    /// The UV value index of each drawn vertex (when the mesh has UVs).
    pub uv: Option<Vec<u32>>,
    /// The normal value index of each drawn vertex (when the mesh has file normals).
    pub normal: Option<Vec<u32>>,
    /// Three drawn vertices per triangle, in triangle order.
    pub corners: Vec<u32>,
}

impl Split {
    /// Corners share a drawn vertex when their position is the same and their UVs and normals
    /// are the same value (not only the same index: files repeat values under new indices).
    /// A mesh with neither UVs nor normals is not split: drawn vertex v is core vertex v.
    pub fn of(mesh: &Mesh) -> Split {
        let (uvs, normals) = (mesh.uvs(), mesh.file_normals());
        let triangles = mesh.triangles();
        if uvs.is_none() && normals.is_none() {
            return Split {
                vertex: (0..mesh.positions().len() as u32).collect(),
                uv: None,
                normal: None,
                corners: triangles.as_flattened().to_vec(),
            };
        }
        // A list per core vertex of its drawn vertices (head, then `next`): nearly every vertex
        // has one or two, so a short walk beats hashing every corner.
        let mut head = vec![NONE; mesh.positions().len()];
        let mut next: Vec<u32> = Vec::with_capacity(mesh.positions().len());
        let mut vertex = Vec::with_capacity(mesh.positions().len());
        let mut uv = uvs.map(|_| Vec::with_capacity(mesh.positions().len()));
        let mut normal = normals.map(|_| Vec::with_capacity(mesh.positions().len()));
        let mut corners = Vec::with_capacity(triangles.len() * 3);
        for (t, tri) in triangles.iter().enumerate() {
            for (k, &v) in tri.iter().enumerate() {
                let u = uvs.map_or(0, |a| a.index[t][k]);
                let n = normals.map_or(0, |a| a.index[t][k]);
                let mut d = head[v as usize];
                while d != NONE {
                    let same_uv = uv.as_ref().is_none_or(|l| same(uvs, l[d as usize], u));
                    let same_normal = normal.as_ref().is_none_or(|l| same(normals, l[d as usize], n));
                    if same_uv && same_normal {
                        break;
                    }
                    d = next[d as usize];
                }
                if d == NONE {
                    d = vertex.len() as u32;
                    vertex.push(v);
                    next.push(head[v as usize]);
                    head[v as usize] = d;
                    if let Some(l) = &mut uv {
                        l.push(u);
                    }
                    if let Some(l) = &mut normal {
                        l.push(n);
                    }
                }
                corners.push(d);
            }
        }
        Split { vertex, uv, normal, corners }
    }

    /// Whether drawn vertex v is core vertex v for every v (nothing was split).
    pub fn is_identity(&self) -> bool {
        self.vertex.iter().enumerate().all(|(i, &v)| i as u32 == v)
    }
}

/// Two value indices of an attribute hold the same value (bitwise, with -0.0 equal to 0.0).
fn same<const N: usize>(a: Option<&CornerAttribute<N>>, i: u32, j: u32) -> bool {
    i == j
        || a.is_some_and(|a| {
            a.values[i as usize].map(|c| (c + 0.0).to_bits()) == a.values[j as usize].map(|c| (c + 0.0).to_bits())
        })
}

/// The arrays a mesh is drawn from, over its split vertices.
#[derive(Debug, Clone, PartialEq)]
pub struct DrawArrays {
    /// xyz per drawn vertex.
    pub positions: Vec<f32>,
    /// Unit normal per drawn vertex, xyz: the file's, or the computed one of its core vertex.
    pub normals: Vec<f32>,
    /// uv per drawn vertex (OBJ convention: v up), when the mesh has UVs.
    pub uvs: Option<Vec<f32>>,
    /// rgb per drawn vertex, when the mesh has vertex colours.
    pub colors: Option<Vec<f32>>,
    /// Three drawn vertices per triangle, in triangle-id order.
    pub indices: Vec<u32>,
    /// The core vertex of each drawn vertex; `None` when nothing was split (the identity).
    pub vertex_map: Option<Vec<u32>>,
    /// The geometry groups: (first index, index count, material) per run of triangles with
    /// the same material, in triangle order.
    pub groups: Vec<u32>,
    /// The box and sphere three.js would compute over `positions`.
    pub bounds: ViewBounds,
}

impl DrawArrays {
    pub fn of(mesh: &Mesh) -> DrawArrays {
        let split = Split::of(mesh);
        let p = mesh.positions();
        let positions = flat(split.vertex.iter().map(|&v| p[v as usize].to_array()), split.vertex.len());
        let normals = match (mesh.file_normals(), &split.normal) {
            (Some(a), Some(index)) => flat(index.iter().map(|&i| unit(a.values[i as usize])), index.len()),
            _ => {
                let computed = mesh.vertex_normals();
                flat(split.vertex.iter().map(|&v| computed[v as usize].to_array()), split.vertex.len())
            }
        };
        let uvs = mesh
            .uvs()
            .zip(split.uv.as_ref())
            .map(|(a, index)| index.iter().flat_map(|&i| a.values[i as usize]).collect());
        let colors = mesh.vertex_colors().map(|c| split.vertex.iter().flat_map(|&v| c[v as usize]).collect());
        let vertex_map = (!split.is_identity()).then_some(split.vertex);
        let bounds = ViewBounds::of(&positions);
        DrawArrays {
            positions,
            normals,
            uvs,
            colors,
            indices: split.corners,
            vertex_map,
            groups: groups(mesh.triangle_materials()),
            bounds,
        }
    }
}

/// Runs of equal material ids as (first index, index count, material), three indices per
/// triangle.
fn groups(materials: &[u32]) -> Vec<u32> {
    let mut out = Vec::new();
    let mut start = 0;
    for t in 1..=materials.len() {
        if t == materials.len() || materials[t] != materials[start] {
            out.extend_from_slice(&[3 * start as u32, 3 * (t - start) as u32, materials[start]]);
            start = t;
        }
    }
    out
}

/// `n` triples into one array: sized once (a `flat_map` collect cannot know its length and
/// grows its vector several times over a big mesh).
fn flat(items: impl Iterator<Item = [f32; 3]>, n: usize) -> Vec<f32> {
    let mut out = Vec::with_capacity(3 * n);
    for x in items {
        out.extend_from_slice(&x);
    }
    out
}

/// A file normal as the shader wants it: unit length (files store unnormalised ones too); a
/// zero normal becomes +Z rather than NaN.
fn unit(n: [f32; 3]) -> [f32; 3] {
    glam::Vec3::from_array(n).try_normalize().unwrap_or(glam::Vec3::Z).to_array()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testing::cube;

    /// The unit cube with a UV per face corner (every cube edge a seam) and one normal per face.
    fn textured_cube() -> Mesh {
        let m = cube(1.0, glam::Vec3::ZERO);
        let uvs: Vec<[f32; 2]> = (0..12).flat_map(|t| [[t as f32, 0.0], [t as f32, 1.0], [t as f32, 2.0]]).collect();
        let index = (0..12u32).map(|t| [3 * t, 3 * t + 1, 3 * t + 2]).collect();
        let normals = (0..6).map(|f| [f as f32, 0.0, 1.0]).collect();
        let n_index = (0..12u32).map(|t| [t / 2; 3]).collect();
        m.with_uvs(CornerAttribute::new(uvs, index))
            .unwrap()
            .with_normals(CornerAttribute::new(normals, n_index))
            .unwrap()
    }

    #[test]
    fn a_plain_mesh_is_not_split() {
        let m = cube(1.0, glam::Vec3::ZERO);
        let d = DrawArrays::of(&m);
        assert_eq!(d.vertex_map, None);
        assert_eq!(d.indices, m.triangles().iter().flatten().copied().collect::<Vec<_>>());
        assert_eq!(d.positions.len(), 8 * 3);
        assert!(d.uvs.is_none() && d.colors.is_none());
    }

    #[test]
    fn every_distinct_corner_is_a_drawn_vertex_over_its_core_vertex() {
        let m = textured_cube();
        let s = Split::of(&m);
        assert_eq!(s.vertex.len(), 36, "every corner has its own UV");
        for (t, tri) in m.triangles().iter().enumerate() {
            for (k, &v) in tri.iter().enumerate() {
                let d = s.corners[3 * t + k] as usize;
                assert_eq!(s.vertex[d], v, "drawn triangle {t} is core triangle {t}");
                assert_eq!(
                    m.uvs().unwrap().values[s.uv.as_ref().unwrap()[d] as usize],
                    m.uvs().unwrap().triangle(t)[k]
                );
            }
        }
        let d = DrawArrays::of(&m);
        assert_eq!(d.vertex_map.as_deref(), Some(s.vertex.as_slice()));
        assert_eq!(d.uvs.as_ref().unwrap().len(), 72);
        let n = &d.normals[0..3];
        assert!((n.iter().map(|c| c * c).sum::<f32>() - 1.0).abs() < 1e-6, "file normals drawn unit: {n:?}");
    }

    #[test]
    fn corners_with_equal_values_share_a_vertex_whatever_their_indices() {
        let m = cube(1.0, glam::Vec3::ZERO);
        // Every corner its own UV index, but only one value per position (and -0.0 = 0.0).
        let values: Vec<[f32; 2]> =
            m.triangles().iter().flatten().map(|&v| [v as f32, if v == 0 { -0.0 } else { 0.0 }]).collect();
        let index = (0..12u32).map(|t| [3 * t, 3 * t + 1, 3 * t + 2]).collect();
        let m = m.with_uvs(CornerAttribute::new(values, index)).unwrap();
        let s = Split::of(&m);
        assert_eq!(s.vertex.len(), 8);
        let d = DrawArrays::of(&m);
        let computed = m.vertex_normals();
        for (i, &v) in s.vertex.iter().enumerate() {
            assert_eq!(
                d.normals[3 * i..3 * i + 3],
                computed[v as usize].to_array(),
                "computed normals where the file has none"
            );
        }
    }

    #[test]
    fn groups_are_the_material_runs() {
        assert_eq!(groups(&[]), Vec::<u32>::new());
        assert_eq!(groups(&[4]), [0, 3, 4]);
        assert_eq!(groups(&[0, 0, 1, 1, 1, 0]), [0, 6, 0, 6, 9, 1, 15, 3, 0]);
    }
}
