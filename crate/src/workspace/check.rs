//! Workspace operations for inspection (see `crate::collide::self_intersect` and
//! `crate::check`): the self-intersections of one entry through its cached tree, and every
//! defect by location.
//!
//! As for collide, a report keeps the query time (`ms`) apart from the time this call spent
//! building the tree (`build_ms`, 0 once cached).

use super::collide::now_ms;
use super::{MeshId, Workspace};
use crate::check::{defects, DefectCounts, Defects};
use crate::collide::self_intersect::{self_intersections, SelfStats};
use crate::error::Result;
use crate::progress::Progress;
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

impl Workspace {
    /// The self-intersecting triangle pairs of entry `id` (its own frame: a transform moves
    /// every triangle together and changes nothing), through its cached tree.
    pub fn self_intersections(&self, id: MeshId, progress: &mut Progress) -> Result<SelfIntersectReport> {
        let e = self.get(id)?;
        progress.report("building tree", 0.0)?;
        let t0 = now_ms();
        let built = !e.cache().has_bvh();
        let bvh = e.cache().bvh(e.mesh());
        let build_ms = if built { now_ms() - t0 } else { 0.0 };
        progress.report("self-intersections", 0.0)?;
        let t1 = now_ms();
        let r = self_intersections(e.mesh(), &bvh);
        let ms = now_ms() - t1;
        progress.report("self-intersections", 1.0)?;
        Ok(SelfIntersectReport { count: r.pairs.len(), pairs: r.pairs, id, ms, build_ms, stats: r.stats })
    }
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

impl Workspace {
    /// Every defect of entry `id` (boundary loops, non-manifold edges and vertices,
    /// inconsistent edges, degenerate triangles, self-intersections), each with its triangles,
    /// vertices and box, and what prevents a volume.
    pub fn check(&self, id: MeshId, progress: &mut Progress) -> Result<CheckReport> {
        let si = self.self_intersections(id, &mut progress.reborrow())?;
        progress.report("defects", 0.0)?;
        let t0 = now_ms();
        let d = defects(self.get(id)?.mesh(), &si.pairs);
        let defects_ms = now_ms() - t0;
        progress.report("defects", 1.0)?;
        Ok(CheckReport { id, counts: d.counts(), defects: d, ms: si.ms, build_ms: si.build_ms, defects_ms })
    }
}
