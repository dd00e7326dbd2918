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
use crate::simplify::attributes::carry_all;
use crate::simplify::collapse::has_repeat;
use crate::simplify::state::{lowest, morton_order, prefix_sums};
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
    /// Positions in model units, as the output will have them.
    pub(super) out: Vec<Vec3>,
    /// The mesh's id of each vertex (the engine keeps them in Morton order).
    old: Vec<u32>,
    /// The engine's id of each of the mesh's vertices.
    new: Vec<u32>,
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
        let bbox = used_bbox(mesh);
        let frame = Frame::of(&bbox);
        let nv = mesh.positions().len();
        // The best engine's order (`Renumbering`): vertices along a Morton curve, triangles by
        // their lowest vertex (scans come in no useful order; in this one a pass's walks stay
        // in cache).
        let (old, new) = morton_order(mesh.positions(), &bbox);
        let out: Vec<Vec3> = old.iter().map(|&v| mesh.positions()[v as usize]).collect();
        let pos: Vec<Vec3> = out.iter().map(|&p| frame.inward(p)).collect();
        let (tris, tri_id, reg) = live_by_lowest(mesh, &new, region);
        let regions = reg.windows(2).any(|w| w[0] != w[1]);
        let mut adj = Adjacency::default();
        // With slots: a border edge's plane is its triangle's, as the index buffer has it.
        adj.rebuild(nv, &tris, true);
        let mut quad = face_quadrics(&pos, &tris);
        let mut kind = classify(&pos, &tris, regions.then_some(&reg[..]), &adj, &mut quad, lock_border);
        for &v in locked {
            kind[new[v as usize] as usize] = super::kinds::LOCKED;
        }
        Work {
            diag_in: bbox.diagonal() * frame.scale,
            frame,
            pos,
            out,
            old,
            new,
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

    /// The simplified mesh: live triangles in the input's order, over the vertices they use in
    /// the input's order, as `collapse::compact` makes it, from the live slots alone: compact
    /// walks every input triangle twice, and the input-sized arrays that fed it were zeroed
    /// each call (three quarters of this on fandisk), where at 10% the slots are a tenth.
    #[inline(never)]
    pub(super) fn to_mesh(&self, mesh: &Mesh) -> Mesh {
        const NONE: u32 = u32::MAX;
        // Original id above, slot below: sorted, the slots in the input's triangle order.
        let mut order: Vec<u64> =
            self.tri_id.iter().enumerate().map(|(slot, &t)| u64::from(t) << 32 | slot as u64).collect();
        order.sort_unstable();
        let slot = |k: u64| (k & u64::from(NONE)) as usize;
        let id = |k: u64| (k >> 32) as usize;
        // Positions in the input's numbering (`carry_all` reads them so).
        let positions: Vec<Vec3> = self.new.iter().map(|&v| self.out[v as usize]).collect();
        let mut number = vec![NONE; positions.len()];
        for &k in &order {
            for v in self.tris[slot(k)] {
                number[self.old[v as usize] as usize] = 0;
            }
        }
        let (mut out_pos, mut used) = (Vec::new(), Vec::new());
        for (v, n) in number.iter_mut().enumerate().filter(|(_, n)| **n != NONE) {
            *n = used.len() as u32;
            used.push(v as u32);
            out_pos.push(positions[v]);
        }
        let tris = order.iter().map(|&k| self.tris[slot(k)].map(|v| number[self.old[v as usize] as usize])).collect();
        let parts = order.iter().map(|&k| mesh.triangle_parts()[id(k)]).collect();
        let kept: Vec<u32> = order.iter().map(|&k| id(k) as u32).collect();
        let out = Mesh::new(out_pos, tris, parts, mesh.parts().to_vec())
            .expect("the live slots keep indices, part ids and finite positions valid");
        carry_all(mesh, out, &kept, &used, &positions)
    }
}

/// The live triangles in the new numbering (`new`: the mesh's vertex id → the engine's), in
/// `Renumbering`'s order less the repeats, with their ids and regions: each corner mapped
/// once, where that order's sort and the filter after it mapped every corner twice.
fn live_by_lowest(mesh: &Mesh, new: &[u32], region: &[u32]) -> (Vec<[u32; 3]>, Vec<u32>, Vec<u32>) {
    let mut first = vec![0u32; new.len() + 1];
    let mut mapped: Vec<([u32; 3], u32)> = Vec::with_capacity(mesh.triangles().len());
    for (t, tri) in mesh.triangles().iter().enumerate() {
        if !has_repeat(tri) {
            let m = tri.map(|v| new[v as usize]);
            first[lowest(m) as usize + 1] += 1;
            mapped.push((m, t as u32));
        }
    }
    prefix_sums(&mut first);
    // Zeroed (fresh pages, no fill): every entry is written below.
    let n = mapped.len();
    let (mut tris, mut tri_id, mut reg) = (vec![[0u32; 3]; n], vec![0u32; n], vec![0u32; n]);
    for &(m, t) in &mapped {
        let at = &mut first[lowest(m) as usize];
        let i = *at as usize;
        *at += 1;
        tris[i] = m;
        tri_id[i] = t;
        reg[i] = region[t as usize];
    }
    (tris, tri_id, reg)
}

/// `mesh.bbox()` (the vertices its triangles use) by comparisons: `f32::min` is a libm call
/// in WASM, and the corner-by-corner scan was 3% of a fandisk run there.
fn used_bbox(mesh: &Mesh) -> Aabb {
    let mut used = vec![false; mesh.positions().len()];
    for t in mesh.triangles() {
        for &v in t {
            used[v as usize] = true;
        }
    }
    let (mut lo, mut hi) = (Aabb::EMPTY.min.to_array(), Aabb::EMPTY.max.to_array());
    for (p, _) in mesh.positions().iter().zip(&used).filter(|(_, &u)| u) {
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
    use crate::simplify::collapse::compact;

    #[test]
    fn the_bbox_is_the_meshs() {
        let m = crate::simplify::collapse::tests::grid(4, 3);
        let b = used_bbox(&m);
        assert_eq!((b.min, b.max), (m.bbox().min, m.bbox().max));
        let part = crate::mesh::Part { name: None, color: None };
        let lone =
            Mesh::new(vec![Vec3::ZERO, Vec3::X, Vec3::Y, Vec3::splat(9.0)], vec![[0, 1, 2]], vec![0], vec![part])
                .unwrap();
        assert_eq!(used_bbox(&lone).max, Vec3::new(1.0, 1.0, 0.0), "an unused vertex is not in it");
    }

    #[test]
    fn the_output_from_the_slots_is_what_compact_makes_of_the_input_order() {
        // Two parts, a vertex moved, and slots dropped (a whole fan among them, so a vertex
        // goes): the slots are in the engine's order, the output in the input's.
        let g = crate::simplify::collapse::tests::grid(6, 5);
        let part = |n: &str| crate::mesh::Part { name: Some(n.into()), color: None };
        let parts: Vec<u32> = (0..g.triangles().len() as u32).map(|t| t % 3 / 2).collect();
        let m = Mesh::new(g.positions().to_vec(), g.triangles().to_vec(), parts, vec![part("a"), part("b")]).unwrap();
        let mut w = Work::new(&m, m.triangle_parts(), false, &[], 60.0);
        let gone = w.new[8];
        let keep: Vec<bool> = (0..w.live()).map(|s| s % 3 != 1 && !w.tris[s].contains(&gone)).collect();
        let mut k = keep.iter();
        w.tri_id.retain(|_| *k.next().unwrap());
        let mut k = keep.iter();
        w.tris.retain(|_| *k.next().unwrap());
        let moved = w.tris[0][1];
        w.out[moved as usize] += Vec3::splat(0.25);
        let got = w.to_mesh(&m);
        let mut tris = vec![[0u32; 3]; m.triangles().len()];
        let mut alive = vec![false; tris.len()];
        for (slot, &t) in w.tri_id.iter().enumerate() {
            tris[t as usize] = w.tris[slot].map(|v| w.old[v as usize]);
            alive[t as usize] = true;
        }
        let out: Vec<Vec3> = w.new.iter().map(|&v| w.out[v as usize]).collect();
        let want = compact(&m, &out, &tris, &alive);
        assert!(got.triangles().len() < m.triangles().len() * 2 / 3 && got.positions().len() < m.positions().len());
        assert_eq!(got.positions(), want.positions());
        assert_eq!(got.triangles(), want.triangles());
        assert_eq!(got.triangle_parts(), want.triangle_parts());
        assert_eq!(got.parts(), want.parts());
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
