//! What the fast engine works on: positions rescaled into [-1, 1]³ about the bbox centre (a
//! power-of-two scale, so the output keeps every unmoved vertex bit for bit), f32 quadrics,
//! kinds, and the index buffer of the live triangles, with each slot's original triangle and
//! region. Passes read it through `candidates.rs`, change it through `collapse.rs`, and
//! `compact` folds each pass's remap into the buffer.

use super::adjacency::Adjacency;
use super::flips::Flips;
use super::kinds::{classify, face_quadrics};
use super::quadric::Quadric;
use crate::mesh::{Aabb, Mesh};
use crate::simplify::attribute_cost::AttributeCost;
use crate::simplify::collapse::{compact, has_repeat};
use glam::{DVec3, Vec3};

/// Model units ↔ the engine's: `(p − centre) · scale`.
#[derive(Clone, Copy, Debug)]
pub(super) struct Frame {
    centre: DVec3,
    pub(super) scale: f64,
}

impl Frame {
    pub(super) fn of(bbox: &Aabb) -> Frame {
        if bbox.is_empty() {
            return Frame { centre: DVec3::ZERO, scale: 1.0 };
        }
        let half = (bbox.max.as_dvec3() - bbox.min.as_dvec3()).max_element() * 0.5;
        let scale = if half > 0.0 { (-half.log2().ceil()).exp2() } else { 1.0 };
        Frame { centre: bbox.center(), scale }
    }

    pub(super) fn inward(&self, p: Vec3) -> Vec3 {
        ((p.as_dvec3() - self.centre) * self.scale).as_vec3()
    }

    pub(super) fn outward(&self, x: Vec3) -> Vec3 {
        (x.as_dvec3() / self.scale + self.centre).as_vec3()
    }
}

pub(super) struct Work {
    pub(super) frame: Frame,
    /// The input's bbox diagonal, in the engine's units.
    pub(super) diag_in: f64,
    pub(super) pos: Vec<Vec3>,
    /// Positions in model units, as the output will have them (vertices keep the mesh's ids).
    pub(super) out: Vec<Vec3>,
    pub(super) quad: Vec<Quadric>,
    /// Each vertex's `candidates::own`, kept as collapses change it.
    pub(super) own: Vec<[f32; 2]>,
    pub(super) kind: Vec<u8>,
    /// The live triangles (slots), their original ids and regions.
    pub(super) tris: Vec<[u32; 3]>,
    pub(super) tri_id: Vec<u32>,
    pub(super) region: Vec<u32>,
    /// More than one region: the passes' adjacency needs its slots.
    pub(super) regions: bool,
    pub(super) adj: Adjacency,
    /// Where a pass sent each vertex (itself if nowhere).
    pub(super) remap: Vec<u32>,
    /// Vertices a collapse of this pass moved, removed or collapsed into.
    pub(super) locked: Vec<bool>,
    pub(super) mark: Vec<u32>,
    pub(super) stamp: u32,
    /// The triangles a collapse moves, for its flip check.
    pub(super) flips: Flips,
    /// cos of the largest turn a triangle's normal may take in one collapse.
    pub(super) cos_limit: f32,
    /// Attribute error added to each side's rank (`attribute_cost.rs`); `None`: positions only.
    pub(super) attr: Option<AttributeCost<f32>>,
    /// With `attr`: the largest positions-only error of a collapse made (the estimate).
    pub(super) geo_max: f32,
}

impl Work {
    /// `region` per triangle (parts, or finer: `attributes::regions`); `locked` vertex ids.
    #[inline(never)]
    pub(super) fn new(
        mesh: &Mesh,
        region: &[u32],
        lock_border: bool,
        locked: &[u32],
        max_normal_change_deg: f64,
    ) -> Work {
        let nv = mesh.positions().len();
        // The file's order, vertices and triangles (the best engine's Morton `Renumbering` was
        // 12.9M of armadillo-100k's 261M instructions, and its cache gain did not show at
        // these sizes: native CPU time alike within noise, session 8).
        let mut used = vec![false; nv];
        let (tris, tri_id, reg) = live_triangles(mesh, region, &mut used);
        let bbox = used_bbox(mesh.positions(), &used);
        let frame = Frame::of(&bbox);
        let out = mesh.positions().to_vec();
        let pos: Vec<Vec3> = out.iter().map(|&p| frame.inward(p)).collect();
        let regions = reg.windows(2).any(|w| w[0] != w[1]);
        let mut adj = Adjacency::default();
        // With slots: a border edge's plane is its triangle's, as the index buffer has it.
        adj.rebuild(nv, &tris, true);
        let mut quad = face_quadrics(&pos, &tris);
        let mut kind = classify(&pos, &tris, regions.then_some(&reg[..]), &adj, &mut quad, lock_border);
        for &v in locked {
            kind[v as usize] = super::kinds::LOCKED;
        }
        Work {
            diag_in: bbox.diagonal() * frame.scale,
            frame,
            pos,
            out,
            quad,
            own: Vec::new(),
            kind,
            tris,
            tri_id,
            regions,
            region: reg,
            adj,
            remap: (0..nv as u32).collect(),
            locked: vec![false; nv],
            mark: vec![0; nv],
            stamp: 0,
            flips: Flips::default(),
            cos_limit: max_normal_change_deg.to_radians().cos().min(1.0 - 1e-6) as f32,
            attr: None,
            geo_max: 0.0,
        }
    }

    /// Live triangles.
    pub(super) fn live(&self) -> usize {
        self.tris.len()
    }

    /// Folds the pass's remap into the index buffer: triangles that lost a corner go, the
    /// rest keep their order.
    #[inline(never)]
    pub(super) fn compact(&mut self) {
        let mut w = 0;
        for i in 0..self.tris.len() {
            let tri = self.tris[i].map(|v| self.remap[v as usize]);
            if has_repeat(&tri) {
                continue;
            }
            self.tris[w] = tri;
            self.tri_id[w] = self.tri_id[i];
            if self.regions {
                self.region[w] = self.region[i];
            }
            w += 1;
        }
        self.tris.truncate(w);
        self.tri_id.truncate(w);
        // One region: nothing reads `region` after the first pass (only through slots, which
        // the later passes' adjacency does not have), so it is left as it was.
        if self.regions {
            self.region.truncate(w);
        }
    }

    /// The simplified mesh: live triangles in the input's order, compacted.
    #[inline(never)]
    pub(super) fn to_mesh(&self, mesh: &Mesh) -> Mesh {
        // `compact` reads only the live triangles: the rest stay zero (fresh pages, where a
        // copy of the input's wrote them all).
        let mut tris = vec![[0u32; 3]; mesh.triangles().len()];
        let mut alive = vec![false; tris.len()];
        for (slot, &t) in self.tri_id.iter().enumerate() {
            tris[t as usize] = self.tris[slot];
            alive[t as usize] = true;
        }
        compact(mesh, &self.out, &tris, &alive)
    }
}

/// The mesh's triangles less the repeats, in its order, with their ids and regions; `used`
/// marks every triangle's corners, the repeats' too (as `mesh.bbox()` counts them), in the
/// same walk.
fn live_triangles(mesh: &Mesh, region: &[u32], used: &mut [bool]) -> (Vec<[u32; 3]>, Vec<u32>, Vec<u32>) {
    let n = mesh.triangles().len();
    let (mut tris, mut tri_id, mut reg) = (Vec::with_capacity(n), Vec::with_capacity(n), Vec::with_capacity(n));
    for (t, tri) in mesh.triangles().iter().enumerate() {
        for &v in tri {
            used[v as usize] = true;
        }
        if !has_repeat(tri) {
            tris.push(*tri);
            tri_id.push(t as u32);
            reg.push(region[t]);
        }
    }
    (tris, tri_id, reg)
}

/// The bbox of the `used` positions (`mesh.bbox()` with `live_triangles`'s marks) by
/// comparisons: `f32::min` is a libm call in WASM, and the corner-by-corner scan was 3% of a
/// fandisk run there.
fn used_bbox(positions: &[Vec3], used: &[bool]) -> Aabb {
    let (mut lo, mut hi) = (Aabb::EMPTY.min.to_array(), Aabb::EMPTY.max.to_array());
    for (p, _) in positions.iter().zip(used).filter(|(_, &u)| u) {
        for (k, x) in p.to_array().into_iter().enumerate() {
            if x < lo[k] {
                lo[k] = x;
            }
            if x > hi[k] {
                hi[k] = x;
            }
        }
    }
    Aabb { min: Vec3::from(lo), max: Vec3::from(hi) }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_bbox_is_the_meshs() {
        let bbox_of = |m: &Mesh| {
            let mut used = vec![false; m.positions().len()];
            live_triangles(m, m.triangle_parts(), &mut used);
            used_bbox(m.positions(), &used)
        };
        let m = crate::simplify::collapse::tests::grid(4, 3);
        let b = bbox_of(&m);
        assert_eq!((b.min, b.max), (m.bbox().min, m.bbox().max));
        let part = crate::mesh::Part { name: None, color: None };
        let lone =
            Mesh::new(vec![Vec3::ZERO, Vec3::X, Vec3::Y, Vec3::splat(9.0)], vec![[0, 1, 2]], vec![0], vec![part])
                .unwrap();
        assert_eq!(bbox_of(&lone).max, Vec3::new(1.0, 1.0, 0.0), "an unused vertex is not in it");
    }

    #[test]
    fn the_frame_is_a_power_of_two_about_the_centre_and_round_trips() {
        let b = Aabb::new(Vec3::new(1e9, -3e9, 5.0), Vec3::new(3e9, 1e9, 7.0));
        let f = Frame::of(&b);
        assert_eq!(f.scale.log2().fract(), 0.0);
        assert!(f.scale * 2e9 <= 1.0 && f.scale * 2e9 > 0.5, "{}", f.scale);
        for p in [b.min, b.max] {
            assert!(f.inward(p).abs().max_element() <= 1.0);
            assert_eq!(f.outward(f.inward(p)), p);
        }
    }
}
