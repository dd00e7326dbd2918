//! Workspace operations for inspection and measuring (see `crate::collide::self_intersect`,
//! `crate::check`, `crate::section`, `crate::measure`).
//!
//! - [`Workspace::self_intersections`], [`Workspace::check`]: one entry in its own frame (a
//!   placement moves every triangle together and changes nothing).
//! - [`Workspace::section`]: a scene-space plane through an entry as placed: the plane goes into
//!   the model's frame, the cut comes back out, lengths and areas in scene units.
//! - [`Workspace::clearance`], [`Workspace::vertex_distances`], [`Workspace::flipped_faces`]:
//!   two entries as placed.
//!
//! As for collide, a report keeps the query time (`ms`) apart from the time this call spent
//! building trees (`build_ms`, 0 once cached).

use super::{MeshId, Workspace};
use crate::check::{defects, DefectCounts, Defects};
use crate::clock::now_ms;
use crate::collide::self_intersect::{self_intersections_prepared, SelfStats};
use crate::error::{Error, Result};
use crate::measure::{clearance, flipped_faces, vertex_distances, Clearance};
use crate::progress::Progress;
use crate::section::{section, Plane, Section};
use glam::{DMat3, DVec3};
use serde::Serialize;
use tsify_next::Tsify;

/// Every self-intersecting pair of one entry and what the query cost.
#[derive(Debug, Clone, PartialEq, Serialize, Tsify)]
#[serde(rename_all = "camelCase")]
#[tsify(missing_as_null, into_wasm_abi)]
pub struct SelfIntersectReport {
    /// `[a, b]` file-order triangle ids, `a < b`, sorted. Not serialized: the binding hands it
    /// over as a typed array.
    #[serde(skip)]
    pub pairs: Vec<[u32; 2]>,
    pub id: MeshId,
    pub count: usize,
    /// The query alone, milliseconds.
    pub ms: f64,
    /// The tree built by this call, milliseconds; 0 when it was cached.
    pub build_ms: f64,
    pub stats: SelfStats,
}

/// Every defect of one entry, counted and by location.
#[derive(Debug, Clone, PartialEq, Serialize, Tsify)]
#[serde(rename_all = "camelCase")]
#[tsify(missing_as_null, into_wasm_abi)]
pub struct CheckReport {
    pub id: MeshId,
    pub counts: DefectCounts,
    pub defects: Defects,
    /// The self-intersection query alone, milliseconds.
    pub ms: f64,
    /// The tree built by this call, milliseconds; 0 when it was cached.
    pub build_ms: f64,
    /// The other defects (edge table, loops, fans), milliseconds.
    pub defects_ms: f64,
}

/// A section of one entry as placed, in scene coordinates and units.
#[derive(Debug, Clone, PartialEq, Serialize, Tsify)]
#[serde(rename_all = "camelCase")]
#[tsify(missing_as_null, into_wasm_abi)]
pub struct SectionReport {
    pub id: MeshId,
    pub plane: Plane,
    pub section: Section,
    pub ms: f64,
    pub build_ms: f64,
}

/// The clearance of two entries as placed (scene units).
#[derive(Debug, Clone, PartialEq, Serialize, Tsify)]
#[serde(rename_all = "camelCase")]
#[tsify(missing_as_null, into_wasm_abi)]
pub struct ClearanceReport {
    pub a: MeshId,
    pub b: MeshId,
    /// `None` when either model has no triangles.
    pub clearance: Option<Clearance>,
    pub ms: f64,
    pub build_ms: f64,
}

/// How far each vertex of `a` (as placed) is from `b`'s surface (as placed), scene units.
#[derive(Debug, Clone, PartialEq, Serialize, Tsify)]
#[serde(rename_all = "camelCase")]
#[tsify(missing_as_null, into_wasm_abi)]
pub struct VertexDistanceReport {
    /// One per vertex of `a`. Not serialized: the binding hands it over as a typed array.
    #[serde(skip)]
    pub distances: Vec<f32>,
    pub a: MeshId,
    pub b: MeshId,
    pub max: f64,
    pub mean: f64,
    /// The diagonal of `b`'s placed box, for a legend in % of it.
    pub diagonal: f64,
    pub ms: f64,
    pub build_ms: f64,
}

/// How many triangles of `a` are turned over against `b`'s surface, both as placed.
#[derive(Debug, Clone, PartialEq, Serialize, Tsify)]
#[serde(rename_all = "camelCase")]
#[tsify(missing_as_null, into_wasm_abi)]
pub struct FlippedReport {
    pub a: MeshId,
    pub b: MeshId,
    pub count: usize,
    /// Triangles of `a`.
    pub triangles: usize,
    pub ms: f64,
    pub build_ms: f64,
}

impl Workspace {
    /// An entry's tree, built now if missing, and the ms that took (0 when cached).
    fn tree(&self, id: MeshId) -> Result<(std::rc::Rc<crate::bvh::Bvh>, f64)> {
        let e = self.get(id)?;
        let built = !e.cache().has_bvh();
        let t0 = now_ms();
        let bvh = e.cache().bvh(e.mesh());
        Ok((bvh, if built { now_ms() - t0 } else { 0.0 }))
    }

    /// The self-intersecting triangle pairs of entry `id`, through its cached tree.
    pub fn self_intersections(&self, id: MeshId, progress: &mut Progress) -> Result<SelfIntersectReport> {
        progress.report(crate::progress::ProgressStage::BuildingTree, 0.0)?;
        let (bvh, build_ms) = self.tree(id)?;
        progress.report(crate::progress::ProgressStage::SelfIntersections, 0.0)?;
        // The walk's arrays are cached beside the tree: made in the first query's time.
        let t0 = now_ms();
        let e = self.get(id)?;
        let r = self_intersections_prepared(&bvh, &e.cache().self_prep(e.mesh(), &bvh));
        let ms = now_ms() - t0;
        progress.report(crate::progress::ProgressStage::SelfIntersections, 1.0)?;
        Ok(SelfIntersectReport { count: r.pairs.len(), pairs: r.pairs, id, ms, build_ms, stats: r.stats })
    }

    /// Every defect of entry `id` (boundary loops, non-manifold edges and vertices,
    /// inconsistent edges, degenerate triangles, self-intersections), each with its triangles,
    /// vertices and box, and what prevents a volume.
    pub fn check(&self, id: MeshId, progress: &mut Progress) -> Result<CheckReport> {
        let si = self.self_intersections(id, &mut progress.reborrow())?;
        progress.report(crate::progress::ProgressStage::Defects, 0.0)?;
        let t0 = now_ms();
        let d = defects(self.get(id)?.mesh(), &si.pairs);
        let defects_ms = now_ms() - t0;
        progress.report(crate::progress::ProgressStage::Defects, 1.0)?;
        Ok(CheckReport { id, counts: d.counts(), defects: d, ms: si.ms, build_ms: si.build_ms, defects_ms })
    }

    /// The section of entry `id` as placed by the scene-space `plane`.
    pub fn section(&self, id: MeshId, plane: &Plane) -> Result<SectionReport> {
        let e = self.get(id)?;
        let n = DVec3::from_array(plane.normal);
        if !n.is_finite() || !plane.offset.is_finite() || n.length_squared() == 0.0 {
            return Err(Error::InvalidArgument("section plane: a finite, non-zero normal and a finite offset".into()));
        }
        let n = n.normalize();
        // x = s·R·y + t: n·x = d ⇔ (Rᵀn)·y = (d − n·t) / s.
        let m = e.transform();
        let (scale, rotation, shift) = m.to_scale_rotation_translation();
        let s = scale.x;
        let local = Plane {
            normal: (rotation.inverse() * n).normalize().to_array(),
            offset: (plane.offset - n.dot(shift)) / s,
        };
        let (bvh, build_ms) = self.tree(id)?;
        let t0 = now_ms();
        let mut cut = section(e.mesh(), &bvh, &local);
        let ms = now_ms() - t0;
        let out = |p: &mut [f64; 3]| *p = m.transform_point3(DVec3::from_array(*p)).to_array();
        for l in &mut cut.polylines {
            l.points.iter_mut().for_each(out);
        }
        cut.cap_points.iter_mut().for_each(out);
        cut.length *= s;
        cut.area *= s * s;
        cut.signed_area *= s * s;
        Ok(SectionReport {
            id,
            plane: Plane { normal: n.to_array(), offset: plane.offset },
            section: cut,
            ms,
            build_ms,
        })
    }

    /// The minimum distance between entries `a` and `b` as placed, and where it is.
    pub fn clearance(&self, a: MeshId, b: MeshId) -> Result<ClearanceReport> {
        let (ea, eb) = (self.get(a)?, self.get(b)?);
        let (ta, ma) = self.tree(a)?;
        let (tb, mb) = self.tree(b)?;
        let t0 = now_ms();
        let c = clearance(ea.mesh(), &ta, ea.transform(), eb.mesh(), &tb, eb.transform());
        Ok(ClearanceReport { a, b, clearance: c, ms: now_ms() - t0, build_ms: ma + mb })
    }

    /// The triangles of `a` turned over against `b` (a level against its original), as placed.
    pub fn flipped_faces(&self, a: MeshId, b: MeshId) -> Result<FlippedReport> {
        let (ea, eb) = (self.get(a)?, self.get(b)?);
        let (tb, build_ms) = self.tree(b)?;
        let t0 = now_ms();
        let count = flipped_faces(ea.mesh(), ea.transform(), eb.mesh(), &tb, eb.transform());
        Ok(FlippedReport { a, b, count, triangles: ea.mesh().triangles().len(), ms: now_ms() - t0, build_ms })
    }

    /// The distance of each vertex of `a` to `b`'s surface, both as placed.
    pub fn vertex_distances(&self, a: MeshId, b: MeshId) -> Result<VertexDistanceReport> {
        let (ea, eb) = (self.get(a)?, self.get(b)?);
        let (tb, build_ms) = self.tree(b)?;
        let t0 = now_ms();
        let d = vertex_distances(ea.mesh(), ea.transform(), eb.mesh(), &tb, eb.transform());
        let ms = now_ms() - t0;
        let max = d.iter().fold(0.0f64, |m, &x| m.max(x as f64));
        let mean = if d.is_empty() { 0.0 } else { d.iter().map(|&x| x as f64).sum::<f64>() / d.len() as f64 };
        let s = DMat3::from_mat4(eb.transform()).x_axis.length();
        let diagonal = eb.mesh().bbox().size().length() * s;
        Ok(VertexDistanceReport { distances: d, a, b, max, mean, diagonal, ms, build_ms })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::workspace::{LoadOptions, Placement};

    const CUBE: &str = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nv 0 0 1\nv 1 0 1\nv 0 1 1\nv 1 1 1\n\
        f 1 3 2\nf 2 3 4\nf 5 6 7\nf 6 8 7\nf 1 2 5\nf 2 6 5\nf 3 7 4\nf 4 7 8\nf 1 5 3\nf 3 5 7\nf 2 4 6\nf 4 8 6\n";

    fn two_cubes() -> (Workspace, MeshId, MeshId) {
        let mut ws = Workspace::new();
        let a = ws.load("a.obj", CUBE.as_bytes(), &LoadOptions::default(), &mut Progress::none()).unwrap();
        let b = ws.load("b.obj", CUBE.as_bytes(), &LoadOptions::default(), &mut Progress::none()).unwrap();
        ws.place(a, Placement { position: [0.0; 3], rotation: [0.0; 3], scale: 1.0 }).unwrap();
        ws.place(b, Placement { position: [4.0, 0.0, 0.0], rotation: [0.0, 0.0, 0.3], scale: 2.0 }).unwrap();
        (ws, a, b)
    }

    #[test]
    fn the_walks_arrays_are_cached_beside_the_tree() {
        let (ws, a, _) = two_cubes();
        let before = crate::cache::usage().trees;
        let first = ws.self_intersections(a, &mut Progress::none()).unwrap();
        // The tree and the walk's arrays, entered in the ledger once.
        let cached = crate::cache::usage();
        assert_eq!(cached.trees, before + 2);
        let again = ws.self_intersections(a, &mut Progress::none()).unwrap();
        assert_eq!((again.pairs, again.build_ms), (first.pairs, 0.0));
        assert_eq!(crate::cache::usage().trees, cached.trees);
        assert_eq!(crate::cache::usage().bytes, cached.bytes);
    }

    #[test]
    fn a_placed_section_is_in_scene_units() {
        let (ws, _, b) = two_cubes();
        // B is the unit cube scaled by 2, turned about z, standing at x = 4: cut at mid height.
        let r = ws.section(b, &Plane { normal: [0.0, 0.0, 1.0], offset: 1.0 }).unwrap();
        assert!((r.section.length - 8.0).abs() < 1e-9 && (r.section.area - 4.0).abs() < 1e-9);
        assert!(r.section.polylines[0].points.iter().all(|p| (p[2] - 1.0).abs() < 1e-12));
        assert!(ws.section(b, &Plane { normal: [0.0; 3], offset: 1.0 }).is_err());
    }

    #[test]
    fn clearance_and_distances_between_placed_entries() {
        let (ws, a, b) = two_cubes();
        let c = ws.clearance(a, b).unwrap().clearance.unwrap();
        assert!(c.distance > 2.0 && c.distance < 3.0 && !c.touching);
        assert_eq!(ws.flipped_faces(a, a).unwrap().count, 0);
        let d = ws.vertex_distances(a, a).unwrap();
        assert_eq!(d.distances, vec![0.0; 8]);
        let d = ws.vertex_distances(a, b).unwrap();
        assert!(d.distances.iter().all(|&x| x as f64 >= c.distance - 1e-6));
        assert!((d.diagonal - 2.0 * 3f64.sqrt()).abs() < 1e-9);
        let r = ws.check(a, &mut Progress::none()).unwrap();
        assert_eq!(r.counts, DefectCounts::default());
    }
}
