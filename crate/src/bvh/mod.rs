//! Bounding volume hierarchies over a mesh's triangles.
//!
//! - [`Bvh`] (this file: layout and accessors; [`build`]: the binned-SAH build; [`query`]:
//!   closest point, picking ray, exact line crossings; pair queries in `collide::bvtt`).
//! - [`levels`]: the 2012 implicit AABB level tree.
//!
//! **Layout.** Nodes are 32 bytes (box, `index`, `count`) in one `Vec`, the root at 0. An inner
//! node has `count == 0` and its two children at `index` and `index + 1`; a leaf holds the
//! triangles `tri_ids[index..index + count]`. The triangles' corners are also kept in that leaf
//! order (`leaf_corners`), so a leaf's geometry is one contiguous read; triangle ids stay the
//! mesh's file-order ids.

pub mod build;
pub mod levels;
pub mod query;

use crate::bounds::Aabb;
use crate::mesh::Mesh;
use glam::Vec3;

/// The old path of this module's items (the tree was one file, `sah.rs`), kept so code that
/// names `bvh::sah::Bvh` still compiles; new code uses `bvh::Bvh`.
pub mod sah {
    pub use super::{Bvh, Node, MAX_DEPTH, MAX_LEAF, SAH_DEPTH};
    pub use crate::geom::{closest_on_triangle, edge_sign};
}

/// Leaves hold at most this many triangles (except below [`MAX_DEPTH`] pathologies: never).
pub const MAX_LEAF: usize = 4;
/// Below this depth the build stops trying SAH cuts and cuts at the centroid median.
pub const SAH_DEPTH: usize = 40;
/// Upper bound on the depth of any tree (root = depth 0): `SAH_DEPTH` + 32 median levels.
pub const MAX_DEPTH: usize = SAH_DEPTH + 33;

/// One 32-byte node: an inner node when `count == 0` (children `index`, `index + 1`), else a
/// leaf of `count` triangles starting at `index` in the leaf order.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Node {
    pub min: Vec3,
    pub index: u32,
    pub max: Vec3,
    pub count: u32,
}

impl Node {
    #[inline]
    pub fn bbox(&self) -> Aabb {
        Aabb { min: self.min, max: self.max }
    }

    #[inline]
    pub fn is_leaf(&self) -> bool {
        self.count != 0
    }

    /// Leaf-order range of a leaf's triangles.
    #[inline]
    pub fn tri_range(&self) -> std::ops::Range<usize> {
        self.index as usize..(self.index + self.count) as usize
    }
}

#[derive(Debug, Clone, Default)]
pub struct Bvh {
    pub(super) nodes: Vec<Node>,
    /// Mesh triangle id of each leaf-order slot.
    pub(super) tri_ids: Vec<u32>,
    /// Corners of each leaf-order slot (a copy of the mesh's, for locality).
    pub(super) corners: Vec<[Vec3; 3]>,
}

impl Bvh {
    /// The whole mesh's box (empty for an empty mesh).
    pub fn root_box(&self) -> Aabb {
        self.nodes.first().map_or(Aabb::EMPTY, Node::bbox)
    }

    pub fn node_count(&self) -> usize {
        self.nodes.len()
    }

    /// All nodes, root first.
    pub fn nodes(&self) -> &[Node] {
        &self.nodes
    }

    /// Mesh triangle id of each leaf-order slot.
    pub fn tri_ids(&self) -> &[u32] {
        &self.tri_ids
    }

    /// Corners of each leaf-order slot.
    pub fn leaf_corners(&self) -> &[[Vec3; 3]] {
        &self.corners
    }

    /// Bytes the tree holds: nodes, leaf-order ids and corners (about 24 + 4 + 36 per triangle
    /// with the default costs).
    pub fn heap_bytes(&self) -> usize {
        self.nodes.capacity() * std::mem::size_of::<Node>()
            + self.tri_ids.capacity() * 4
            + self.corners.capacity() * std::mem::size_of::<[Vec3; 3]>()
    }

    /// Depth of the deepest leaf (root = 0).
    pub fn depth(&self) -> usize {
        if self.nodes.is_empty() {
            return 0;
        }
        let mut best = 0;
        let mut stack = vec![(0usize, 0usize)];
        while let Some((i, d)) = stack.pop() {
            best = best.max(d);
            let n = &self.nodes[i];
            if !n.is_leaf() {
                stack.push((n.index as usize, d + 1));
                stack.push((n.index as usize + 1, d + 1));
            }
        }
        best
    }

    pub(super) fn check_mesh(&self, mesh: &Mesh) {
        debug_assert_eq!(mesh.triangles().len(), self.tri_ids.len(), "BVH queried with another mesh");
    }
}

#[cfg(test)]
pub(crate) mod testutil {
    use crate::mesh::{Mesh, Part};
    use glam::Vec3;

    pub fn mesh(positions: Vec<Vec3>, triangles: Vec<[u32; 3]>) -> Mesh {
        let n = triangles.len();
        Mesh::new(positions, triangles, vec![0; n], vec![Part { name: None, color: None }]).unwrap()
    }

    pub use crate::testing::Rng;

    pub fn random_soup(rng: &mut Rng, n: usize, size: f32) -> Mesh {
        let mut pos = Vec::new();
        let mut tris = Vec::new();
        for i in 0..n {
            let c = rng.v() * 10.0;
            for _ in 0..3 {
                pos.push(c + (rng.v() - 0.5) * size);
            }
            tris.push([3 * i as u32, 3 * i as u32 + 1, 3 * i as u32 + 2]);
        }
        mesh(pos, tris)
    }

    /// A closed cube [0, n]³ with integer grid vertices, each unit square split along a
    /// diagonal (alternating direction), outward-oriented.
    pub fn grid_cube(n: u32) -> Mesh {
        let mut pos = Vec::new();
        let mut tris = Vec::new();
        let mut index = std::collections::HashMap::new();
        let mut vid = |p: [i32; 3], pos: &mut Vec<Vec3>| -> u32 {
            *index.entry(p).or_insert_with(|| {
                pos.push(Vec3::new(p[0] as f32, p[1] as f32, p[2] as f32));
                pos.len() as u32 - 1
            })
        };
        let n = n as i32;
        for axis in 0..3 {
            for side in [0, n] {
                for i in 0..n {
                    for j in 0..n {
                        let (u, v) = ((axis + 1) % 3, (axis + 2) % 3);
                        let corner = |di: i32, dj: i32| {
                            let mut p = [0; 3];
                            p[axis] = side;
                            p[u] = i + di;
                            p[v] = j + dj;
                            p
                        };
                        let q = [corner(0, 0), corner(1, 0), corner(1, 1), corner(0, 1)];
                        let q: Vec<u32> = q.iter().map(|&c| vid(c, &mut pos)).collect();
                        // (u, v, axis) is right-handed: ccw in (u, v) faces +axis.
                        let (a, b, c, d) = if side == n { (q[0], q[1], q[2], q[3]) } else { (q[0], q[3], q[2], q[1]) };
                        if (i + j) % 2 == 0 {
                            tris.push([a, b, c]);
                            tris.push([a, c, d]);
                        } else {
                            tris.push([a, b, d]);
                            tris.push([b, c, d]);
                        }
                    }
                }
            }
        }
        mesh(pos, tris)
    }
}
