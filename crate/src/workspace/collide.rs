//! Workspace operations for collide (see `crate::collide`).
//!
//! Each entry's placement is its pose; each mesh's trees come from its cache (built on first
//! use, shared by copies, never rebuilt for a new placement). A report keeps the query time
//! (`ms`) apart from the time spent building trees in this call (`build_ms`, 0 once cached), so
//! a drag shows what a query costs.
//!
//! - [`Workspace::collide`]: every intersecting triangle pair of two entries.
//! - [`Workspace::collide_scene`]: the selected model against every other, with their pairs for
//!   the highlight, and the scene's list of colliding model pairs.
//! - [`Workspace::colliding_models`]: which pairs of entries among several collide, each pair
//!   first checked by the boxes of the placed models.
//!
//! Everything runs on [`Instance`]s (a mesh with its caches, and a pose), so the 2012
//! experiments (`experiments.rs`) query meshes and poses that are not entries the same way.

use super::{MeshId, Shared, Workspace};
use crate::bvh::levels::{Fit, LevelTree, Split, MAX_LEVELS};
use crate::bvh::Bvh;
use crate::clock::now_ms;
use crate::collide::{self, classic, CollideStats};
use crate::error::{Error, Result};
use crate::progress::{Progress, ProgressStage};
use glam::{DMat4, DVec3};
use serde::{Deserialize, Serialize};
use std::rc::Rc;
use tsify_next::Tsify;

/// Which traversal answers a query. Every method returns the same pairs.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize, Tsify)]
#[serde(tag = "kind", rename_all = "camelCase")]
#[tsify(missing_as_null, from_wasm_abi, into_wasm_abi)]
pub enum CollideMethod {
    /// Both SAH trees descended together (the default).
    #[default]
    Bvtt,
    /// The 2012 leaf-box walk over level trees (shrunk boxes, as the app shows them).
    Classic { levels: u32, split: Split },
}

/// What one query between two entries found and what it cost.
#[derive(Debug, Clone, PartialEq, Serialize, Tsify)]
#[serde(rename_all = "camelCase")]
#[tsify(missing_as_null, into_wasm_abi)]
pub struct CollideReport {
    /// `[triangle of a, triangle of b]`, sorted, no duplicates. Not serialized: the binding
    /// hands it over as a typed array.
    #[serde(skip)]
    pub pairs: Vec<[u32; 2]>,
    /// Where the pairs cross, world coordinates, 6 per segment (see `collide::segments` for
    /// which pairs have one). Not serialized: the binding hands it over as a `Float32Array`.
    #[serde(skip)]
    pub segments: Vec<f32>,
    pub a: MeshId,
    pub b: MeshId,
    /// Number of pairs.
    pub count: usize,
    pub method: CollideMethod,
    /// The query alone, milliseconds.
    pub ms: f64,
    /// Trees built by this call (both models), milliseconds; 0 when both were cached.
    pub build_ms: f64,
    /// Trees built by this call (0, 1 or 2).
    pub built: u32,
    pub stats: CollideStats,
}

/// Two entries that collide, and how many triangle pairs they share.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Tsify)]
#[serde(rename_all = "camelCase")]
#[tsify(missing_as_null)]
pub struct ModelPair {
    pub a: MeshId,
    pub b: MeshId,
    pub count: usize,
}

/// Every colliding pair of entries among a set.
#[derive(Debug, Clone, PartialEq, Serialize, Tsify)]
#[serde(rename_all = "camelCase")]
#[tsify(missing_as_null, into_wasm_abi)]
pub struct ModelPairsReport {
    /// Colliding pairs only, `a < b`, in id order.
    pub pairs: Vec<ModelPair>,
    /// Model pairs whose placed boxes overlapped, so their triangles were queried.
    pub queried: usize,
    /// Model pairs in the set.
    pub candidates: usize,
    /// All queries, milliseconds (not the tree builds).
    pub ms: f64,
    pub build_ms: f64,
}

/// The focus model against one other whose placed box meets its own.
#[derive(Debug, Clone, PartialEq, Serialize, Tsify)]
#[serde(rename_all = "camelCase")]
#[tsify(missing_as_null)]
pub struct SceneHit {
    pub id: MeshId,
    pub count: usize,
    pub ms: f64,
    /// `[triangle of the focus, triangle of id]`; the binding hands it over as a typed array.
    #[serde(skip)]
    pub pairs: Vec<[u32; 2]>,
    /// Where those pairs cross (world, 6 floats per segment); handed over as a typed array.
    #[serde(skip)]
    pub segments: Vec<f32>,
}

/// What the collide panel shows for the scene.
#[derive(Debug, Clone, PartialEq, Serialize, Tsify)]
#[serde(rename_all = "camelCase")]
#[tsify(missing_as_null, into_wasm_abi)]
pub struct SceneCollision {
    pub focus: MeshId,
    /// One per other model whose placed box meets the focus model's (colliding or not).
    pub hits: Vec<SceneHit>,
    /// Triangle pairs of the focus model against all the others.
    pub total: usize,
    /// Query time of all the calls, ms (not the tree builds).
    pub ms: f64,
    /// Tree building done by this call, ms (0 once every tree is cached).
    pub build_ms: f64,
    /// Constructing the intersection segments of every hit, ms.
    pub segments_ms: f64,
    /// Every colliding pair of models among the ids (when asked for the list), else `null`.
    pub models: Option<Vec<ModelPair>>,
}

/// A mesh (with its cached trees) where it stands: what a query is between.
#[derive(Clone, Copy)]
pub(super) struct Instance<'a> {
    pub shared: &'a Shared,
    pub pose: DMat4,
}

impl<'a> Instance<'a> {
    /// The box of its (cached) local box as placed, padded because the exact test rounds world
    /// points to f32.
    fn placed_box(&self) -> Option<(DVec3, DVec3)> {
        let (min, max) = self.shared.stats.aabb.transformed(&self.pose)?;
        let pad = (max - min).max_element().max(max.abs().max_element()) * 1e-6;
        Some((min - DVec3::splat(pad), max + DVec3::splat(pad)))
    }

    /// Where `pairs` (triangle of self, triangle of other) cross, in world coordinates.
    fn segments(&self, other: &Instance, pairs: &[[u32; 2]]) -> Vec<f32> {
        collide::segments::segments(&self.shared.mesh, self.pose, &other.shared.mesh, other.pose, pairs)
    }

    fn boxes_overlap(&self, other: &Instance) -> bool {
        match (self.placed_box(), other.placed_box()) {
            (Some((la, ha)), Some((lb, hb))) => !(la.cmpgt(hb).any() || lb.cmpgt(ha).any()),
            _ => false,
        }
    }
}

/// The trees one method needs.
pub(super) enum Trees {
    Bvh(Rc<Bvh>),
    Levels(Rc<LevelTree>),
}

/// The trees `method` needs for `x`, built now if missing: (trees, ms spent building, trees
/// built). Classic reads its level from the cached tree of its split (the deepest kept).
pub(super) fn trees_for(x: &Shared, method: CollideMethod, progress: &mut Progress) -> Result<(Trees, f64, u32)> {
    let before = x.cache.builds();
    let t0 = now_ms();
    let trees = match method {
        CollideMethod::Bvtt => Trees::Bvh(x.cache.bvh_with_progress(&x.mesh, progress)?),
        CollideMethod::Classic { levels, split } => {
            if levels > MAX_LEVELS {
                return Err(Error::InvalidArgument(format!("levels {levels}: expected 0 to {MAX_LEVELS}")));
            }
            Trees::Levels(x.cache.levels_at_least(&x.mesh, levels, split, Fit::Shrunk, progress)?)
        }
    };
    let built = (x.cache.builds() - before) as u32;
    let ms = if built > 0 { now_ms() - t0 } else { 0.0 };
    Ok((trees, ms, built))
}

/// Both BVHs at once when a query needs two that are missing and there are threads to build
/// them on: A's on this thread (it reports progress and can be cancelled), B's alongside (it
/// cannot hear the page: it stops within a subtree task when this thread raises the `Halt`, on a
/// cancel of A's build or, once A's is done, while this thread watches for B's end). The same
/// trees as two builds one after the other; a cancelled pair keeps neither. (ms, trees built).
fn build_both(a: &Shared, b: &Shared, method: CollideMethod, progress: &mut Progress) -> Result<(f64, u32)> {
    let same = std::ptr::eq(&a.mesh, &b.mesh);
    if method != CollideMethod::Bvtt || same || a.cache.has_bvh() || b.cache.has_bvh() || crate::par::threads() < 2 {
        return Ok((0.0, 0));
    }
    let t0 = now_ms();
    let mesh_b = &b.mesh;
    let halt = crate::par::Halt::default();
    let (ta, tb) = crate::par::join(
        || {
            let ta = Bvh::build_with_progress(&a.mesh, progress).and_then(|t| {
                let go_on = halt.watch(|| progress.report(ProgressStage::BuildingTrees, 0.25).is_ok());
                if go_on {
                    Ok(t)
                } else {
                    Err(Error::Cancelled)
                }
            });
            if ta.is_err() {
                halt.raise();
            }
            ta
        },
        || {
            let tb = Bvh::build_unless_halted(mesh_b, &halt);
            halt.finish();
            tb
        },
    );
    let (ta, tb) = (ta?, tb?);
    b.cache.put_bvh(tb);
    a.cache.put_bvh(ta);
    Ok((now_ms() - t0, 2))
}

/// One query between two instances: the pairs, the query ms, the build ms and trees built.
pub(super) fn query(
    a: Instance,
    b: Instance,
    method: CollideMethod,
    progress: &mut Progress,
) -> Result<(collide::Collision, f64, f64, u32)> {
    progress.report(ProgressStage::BuildingTrees, 0.0)?;
    let (ms_both, built_both) = build_both(a.shared, b.shared, method, &mut progress.reborrow())?;
    let (ta, ms_a, built_a) = trees_for(a.shared, method, &mut progress.reborrow())?;
    progress.report(ProgressStage::BuildingTrees, 0.5)?;
    let (tb, ms_b, built_b) = trees_for(b.shared, method, &mut progress.reborrow())?;
    progress.report(ProgressStage::Colliding, 0.0)?;
    let t0 = now_ms();
    let c = match (&ta, &tb, method) {
        (Trees::Bvh(x), Trees::Bvh(y), _) => collide::collide(&a.shared.mesh, x, a.pose, &b.shared.mesh, y, b.pose),
        (Trees::Levels(x), Trees::Levels(y), CollideMethod::Classic { levels, .. }) => {
            let p = &mut progress.reborrow();
            classic::collide_with_progress(&a.shared.mesh, x, a.pose, &b.shared.mesh, y, b.pose, levels, p)?
        }
        _ => return Err(Error::Internal("both trees come from the same method".into())),
    };
    let ms = now_ms() - t0;
    progress.report(ProgressStage::Colliding, 1.0)?;
    Ok((c, ms, ms_both + ms_a + ms_b, built_both + built_a + built_b))
}

/// Every colliding pair among `items` (id, instance), pairs whose placed boxes are apart not
/// queried. The one loop behind the scene list and the experiments' N copies.
pub(super) fn colliding_pairs(
    items: &[(MeshId, Instance)],
    method: CollideMethod,
    progress: &mut Progress,
) -> Result<ModelPairsReport> {
    let n = items.len();
    let mut report =
        ModelPairsReport { pairs: vec![], queried: 0, candidates: n * n.saturating_sub(1) / 2, ms: 0.0, build_ms: 0.0 };
    let mut done = 0usize;
    for i in 0..n {
        for j in i + 1..n {
            done += 1;
            let ((a, x), (b, y)) = (items[i], items[j]);
            if !x.boxes_overlap(&y) {
                continue;
            }
            report.queried += 1;
            let (c, ms, build_ms, _) = query(x, y, method, &mut progress.reborrow())?;
            report.ms += ms;
            report.build_ms += build_ms;
            if !c.pairs.is_empty() {
                report.pairs.push(ModelPair { a, b, count: c.pairs.len() });
            }
            progress.report(ProgressStage::CollidingModels, done as f64 / report.candidates.max(1) as f64)?;
        }
    }
    Ok(report)
}

impl Workspace {
    pub(super) fn instance(&self, id: MeshId) -> Result<Instance<'_>> {
        let e = self.get(id)?;
        Ok(Instance { shared: e.shared(), pose: e.transform() })
    }

    /// Every intersecting triangle pair of entries `a` and `b`, each where it stands, through
    /// the cached trees (built here on first use; a cancelled build caches nothing). `a == b`
    /// is allowed (a model against itself at its own pose: every triangle touches itself).
    pub fn collide(
        &self,
        a: MeshId,
        b: MeshId,
        method: CollideMethod,
        progress: &mut Progress,
    ) -> Result<CollideReport> {
        let (x, y) = (self.instance(a)?, self.instance(b)?);
        let (c, ms, build_ms, built) = query(x, y, method, progress)?;
        let segments = x.segments(&y, &c.pairs);
        Ok(CollideReport {
            count: c.pairs.len(),
            pairs: c.pairs,
            segments,
            a,
            b,
            method,
            ms,
            build_ms,
            built,
            stats: c.stats,
        })
    }

    /// Whether the placed boxes of two entries overlap (a cheap test before a query).
    pub fn placed_boxes_overlap(&self, a: MeshId, b: MeshId) -> Result<bool> {
        Ok(self.instance(a)?.boxes_overlap(&self.instance(b)?))
    }

    /// Every colliding pair of distinct entries among `ids` (duplicates ignored), each with its
    /// triangle-pair count. Pairs whose placed boxes do not overlap are not queried.
    pub fn colliding_models(
        &self,
        ids: &[MeshId],
        method: CollideMethod,
        progress: &mut Progress,
    ) -> Result<ModelPairsReport> {
        let mut ids = ids.to_vec();
        ids.sort_unstable();
        ids.dedup();
        let items = ids.iter().map(|&id| Ok((id, self.instance(id)?))).collect::<Result<Vec<_>>>()?;
        colliding_pairs(&items, method, progress)
    }

    /// The focus model against every other of `ids` whose placed box meets its own (their
    /// pairs, for the highlight), and with `list` every colliding pair of models among `ids`
    /// (the scene list; the focus model's pairs are not queried twice).
    pub fn collide_scene(
        &self,
        focus: MeshId,
        ids: &[MeshId],
        method: CollideMethod,
        list: bool,
        progress: &mut Progress,
    ) -> Result<SceneCollision> {
        let f = self.instance(focus)?;
        let mut others: Vec<MeshId> = ids.iter().copied().filter(|&id| id != focus).collect();
        others.sort_unstable();
        others.dedup();
        let mut r =
            SceneCollision { focus, hits: vec![], total: 0, ms: 0.0, build_ms: 0.0, segments_ms: 0.0, models: None };
        for &id in &others {
            let x = self.instance(id)?;
            if !f.boxes_overlap(&x) {
                continue;
            }
            let (c, ms, build_ms, _) = query(f, x, method, &mut progress.reborrow())?;
            r.ms += ms;
            r.build_ms += build_ms;
            r.total += c.pairs.len();
            let t0 = now_ms();
            let segments = f.segments(&x, &c.pairs);
            r.segments_ms += now_ms() - t0;
            r.hits.push(SceneHit { id, count: c.pairs.len(), ms, pairs: c.pairs, segments });
        }
        if list {
            let rest = self.colliding_models(&others, method, progress)?;
            r.ms += rest.ms;
            r.build_ms += rest.build_ms;
            let mine = r.hits.iter().filter(|h| h.count > 0).map(|h| ModelPair {
                a: focus.min(h.id),
                b: focus.max(h.id),
                count: h.count,
            });
            let mut models: Vec<ModelPair> = mine.chain(rest.pairs).collect();
            models.sort_by_key(|p| (p.a, p.b));
            r.models = Some(models);
        }
        Ok(r)
    }

    /// An upper bound on the exact tests of a classic query at these settings (see
    /// [`classic::estimate`]). Builds the level trees if needed.
    pub fn classic_estimate(
        &self,
        a: MeshId,
        b: MeshId,
        levels: u32,
        split: Split,
        progress: &mut Progress,
    ) -> Result<f64> {
        estimate(self.instance(a)?, self.instance(b)?, levels, split, progress).map(|(e, _)| e)
    }
}

/// [`classic::estimate`] between two instances, and the ms spent building their trees.
pub(super) fn estimate(
    a: Instance,
    b: Instance,
    levels: u32,
    split: Split,
    progress: &mut Progress,
) -> Result<(f64, f64)> {
    let method = CollideMethod::Classic { levels, split };
    let (Trees::Levels(ta), ms_a, _) = trees_for(a.shared, method, &mut progress.reborrow())? else {
        return Err(Error::Internal("classic needs level trees".into()));
    };
    let (Trees::Levels(tb), ms_b, _) = trees_for(b.shared, method, &mut progress.reborrow())? else {
        return Err(Error::Internal("classic needs level trees".into()));
    };
    Ok((classic::estimate(&ta, a.pose, &tb, b.pose, levels), ms_a + ms_b))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::collide::{brute_force, transformed_copy};
    use crate::mesh::{Mesh, Part};
    use glam::Vec3;

    fn none() -> Progress<'static> {
        Progress::none()
    }

    /// A closed octahedron of radius 1 around the origin, as OBJ text.
    const OCTA: &str = "v 1 0 0\nv -1 0 0\nv 0 1 0\nv 0 -1 0\nv 0 0 1\nv 0 0 -1\n\
        f 1 3 5\nf 3 2 5\nf 2 4 5\nf 4 1 5\nf 3 1 6\nf 2 3 6\nf 4 2 6\nf 1 4 6\n";

    fn ws_with_two() -> (Workspace, MeshId, MeshId) {
        let mut ws = Workspace::new();
        let a = ws.load_obj("a.obj", OCTA.as_bytes(), &mut none()).unwrap();
        let b = ws.load_obj("b.obj", OCTA.as_bytes(), &mut none()).unwrap();
        (ws, a, b)
    }

    /// Places `id` at `m` and returns the matrix it stands at (the placement's, equal to `m`
    /// up to rounding).
    fn set(ws: &mut Workspace, id: MeshId, m: DMat4) -> DMat4 {
        ws.place(id, crate::workspace::Placement::from_matrix(&m)).unwrap();
        ws.get(id).unwrap().transform()
    }

    fn classic(levels: u32, split: Split) -> CollideMethod {
        CollideMethod::Classic { levels, split }
    }

    /// Two unit balls (b moved and turned): their segments, in world coordinates, lie on both
    /// spheres and close into a loop of about the length of the circle where the spheres meet,
    /// as `collide_scene` hands them out too.
    #[test]
    fn two_balls_cross_in_a_closed_loop_in_world_coordinates() {
        let (mut ws, ids) = crate::testing::balls(&["a.obj", "b.obj"]);
        let (a, b) = (ids[0], ids[1]);
        let shift = DVec3::new(0.9, 0.13, 0.07);
        set(&mut ws, b, collide::pose(1.0, DVec3::new(3.0, 5.0, 17.0), shift));
        let r = ws.collide(a, b, CollideMethod::Bvtt, &mut none()).unwrap();
        assert!(r.count > 20 && r.segments.len() % 6 == 0);
        assert!(r.segments.len() / 6 <= r.count);
        let ends: Vec<DVec3> = r.segments.chunks(3).map(|c| glam::Vec3::from_slice(c).as_dvec3()).collect();
        let length: f64 = ends.chunks(2).map(|s| s[0].distance(s[1])).sum();
        let want = 2.0 * std::f64::consts::PI * (1.0 - shift.length_squared() / 4.0).sqrt();
        // A 528-triangle ball: chords inside the sphere, a few per cent short.
        assert!(length < want && length > 0.95 * want, "{length} vs {want}");
        for e in &ends {
            assert!((e.length() - 1.0).abs() < 0.05 && (e.distance(shift) - 1.0).abs() < 0.05, "{e}");
            assert_eq!(ends.iter().filter(|f| f.distance(*e) < 1e-5).count(), 2, "closed at {e}");
        }
        let scene = ws.collide_scene(a, &[a, b], CollideMethod::Bvtt, false, &mut none()).unwrap();
        assert_eq!(scene.hits[0].segments, r.segments);
    }

    #[test]
    fn transforms_move_the_models_and_never_rebuild_the_trees() {
        let (mut ws, a, b) = ws_with_two();
        // Far apart: nothing.
        set(&mut ws, b, DMat4::from_translation(DVec3::new(5.0, 0.0, 0.0)));
        let far = ws.collide(a, b, CollideMethod::Bvtt, &mut none()).unwrap();
        assert_eq!(far.count, 0);
        assert_eq!(far.built, 2, "the first query builds both BVHs");
        // Overlapping by half: some pairs, no new build.
        set(&mut ws, b, DMat4::from_translation(DVec3::new(1.0, 0.2, 0.1)));
        let near = ws.collide(a, b, CollideMethod::Bvtt, &mut none()).unwrap();
        assert!(near.count > 0);
        assert_eq!((near.built, near.build_ms), (0, 0.0));
        for k in 0..20 {
            let m = collide::pose(
                1.0 + k as f64 * 0.05,
                DVec3::new(k as f64 * 7.0, 13.0, -k as f64),
                DVec3::new(0.1 * k as f64, 0.0, 0.0),
            );
            set(&mut ws, b, m);
            ws.collide(a, b, CollideMethod::Bvtt, &mut none()).unwrap();
            ws.collide(a, b, classic(4, Split::Varying), &mut none()).unwrap();
        }
        assert_eq!(ws.get(a).unwrap().cache().builds(), 2, "one BVH and one level tree for a, whatever the poses");
        assert_eq!(ws.get(b).unwrap().cache().builds(), 2);
    }

    #[test]
    fn a_copy_reuses_its_source_trees() {
        let mut ws = Workspace::new();
        let a = ws.load_obj("a.obj", OCTA.as_bytes(), &mut none()).unwrap();
        let b = ws.copy(a, &Default::default()).unwrap();
        set(&mut ws, b, DMat4::from_translation(DVec3::new(0.5, 0.0, 0.0)));
        let r = ws.collide(a, b, CollideMethod::Bvtt, &mut none()).unwrap();
        assert_eq!(r.built, 1);
        assert!(r.count > 0);
        assert_eq!(ws.get(b).unwrap().cache().builds(), 1);
    }

    /// A posed query through the workspace equals brute force on transformed copies, for both
    /// methods and both orders, under rotation, translation and scale of both models.
    #[test]
    fn posed_queries_equal_queries_on_transformed_copies() {
        let (mut ws, a, b) = ws_with_two();
        let pa = set(&mut ws, a, collide::pose(1.3, DVec3::new(10.0, 20.0, 30.0), DVec3::new(0.2, -0.1, 0.3)));
        let pb = set(&mut ws, b, collide::pose(0.8, DVec3::new(-35.0, 5.0, 60.0), DVec3::new(1.0, 0.3, 0.1)));
        let ma = transformed_copy(ws.get(a).unwrap().mesh(), &pa);
        let mb = transformed_copy(ws.get(b).unwrap().mesh(), &pb);
        let want = brute_force(&ma, DMat4::IDENTITY, &mb, DMat4::IDENTITY).pairs;
        assert!(!want.is_empty(), "the poses must make the models overlap");
        for method in
            [CollideMethod::Bvtt, classic(0, Split::Fixed), classic(3, Split::Varying), classic(7, Split::Fixed)]
        {
            let r = ws.collide(a, b, method, &mut none()).unwrap();
            assert_eq!(r.pairs, want, "{method:?}");
            let mut back: Vec<[u32; 2]> =
                ws.collide(b, a, method, &mut none()).unwrap().pairs.iter().map(|p| [p[1], p[0]]).collect();
            back.sort_unstable();
            assert_eq!(back, want, "{method:?} swapped");
        }
    }

    #[test]
    fn colliding_models_lists_only_the_pairs_that_touch() {
        let mut ws = Workspace::new();
        let ids: Vec<MeshId> =
            (0..4).map(|i| ws.load_obj(&format!("{i}.obj"), OCTA.as_bytes(), &mut none()).unwrap()).collect();
        // 0 and 1 overlap, 2 and 3 overlap, the two groups are far apart.
        for (k, x) in [0.0, 1.0, 10.0, 11.5].iter().enumerate() {
            set(&mut ws, ids[k], DMat4::from_translation(DVec3::new(*x, 0.0, 0.0)));
        }
        let r = ws.colliding_models(&ids, CollideMethod::Bvtt, &mut none()).unwrap();
        let got: Vec<(MeshId, MeshId)> = r.pairs.iter().map(|p| (p.a, p.b)).collect();
        assert_eq!(got, vec![(ids[0], ids[1]), (ids[2], ids[3])]);
        for p in &r.pairs {
            assert_eq!(p.count, ws.collide(p.a, p.b, CollideMethod::Bvtt, &mut none()).unwrap().count);
        }
        assert_eq!(r.candidates, 6);
        assert_eq!(r.queried, 2, "the far pairs are rejected by their placed boxes");
        assert!(ws.colliding_models(&[ids[0], 99], CollideMethod::Bvtt, &mut none()).is_err());
    }

    #[test]
    fn bad_arguments_and_cancel_are_errors() {
        let (ws, a, b) = ws_with_two();
        assert_eq!(ws.collide(a, 99, CollideMethod::Bvtt, &mut none()).unwrap_err(), Error::UnknownMesh(99));
        assert!(matches!(ws.collide(a, b, classic(13, Split::Fixed), &mut none()), Err(Error::InvalidArgument(_))));
        let mut stop = |_: ProgressStage, _: f64| false;
        assert_eq!(ws.collide(a, b, CollideMethod::Bvtt, &mut Progress::new(&mut stop)).unwrap_err(), Error::Cancelled);
    }

    #[test]
    fn the_scene_collision_is_the_focus_against_the_others_and_the_list() {
        let mut ws = Workspace::new();
        let ids: Vec<MeshId> =
            (0..4).map(|i| ws.load_obj(&format!("{i}.obj"), OCTA.as_bytes(), &mut none()).unwrap()).collect();
        for (k, x) in [0.0, 1.0, 10.0, 11.5].iter().enumerate() {
            set(&mut ws, ids[k], DMat4::from_translation(DVec3::new(*x, 0.0, 0.0)));
        }
        let r = ws.collide_scene(ids[0], &ids, CollideMethod::Bvtt, true, &mut none()).unwrap();
        assert_eq!(r.hits.iter().map(|h| h.id).collect::<Vec<_>>(), [ids[1]], "only boxes that meet are queried");
        let direct = ws.collide(ids[0], ids[1], CollideMethod::Bvtt, &mut none()).unwrap();
        assert_eq!((r.hits[0].count, &r.hits[0].pairs, r.total), (direct.count, &direct.pairs, direct.count));
        let list: Vec<(MeshId, MeshId)> = r.models.unwrap().iter().map(|p| (p.a, p.b)).collect();
        assert_eq!(list, [(ids[0], ids[1]), (ids[2], ids[3])]);
        assert!(ws.collide_scene(ids[0], &ids, CollideMethod::Bvtt, false, &mut none()).unwrap().models.is_none());
        assert!(ws.collide_scene(99, &ids, CollideMethod::Bvtt, false, &mut none()).is_err());
    }

    /// The smell: every placed-box cull scanned both meshes (`Mesh::bbox`, O(n)) on every drag
    /// frame. The cached box serves every query.
    #[test]
    fn placed_box_culls_never_scan_the_mesh() {
        let (mut ws, a, b) = ws_with_two();
        ws.collide(a, b, classic(3, Split::Varying), &mut none()).unwrap();
        crate::mesh::BBOX_SCANS.with(|n| n.set(0));
        for k in 0..50 {
            set(&mut ws, b, DMat4::from_translation(DVec3::new(0.05 * k as f64, 0.0, 0.0)));
            ws.placed_boxes_overlap(a, b).unwrap();
            ws.collide(a, b, CollideMethod::Bvtt, &mut none()).unwrap();
            ws.collide(a, b, classic(3, Split::Varying), &mut none()).unwrap();
            ws.collide_scene(a, &[a, b], CollideMethod::Bvtt, true, &mut none()).unwrap();
        }
        assert_eq!(crate::mesh::BBOX_SCANS.with(|n| n.get()), 0);
    }

    /// The smell: `u32` work counters wrap past 4.3e9 (a classic level 0 of two 100k meshes is
    /// 1e10 exact tests); they are `u64` and reach JSON as numbers.
    #[test]
    fn work_counters_hold_more_than_u32() {
        let big = CollideStats { box_tests: 1, triangle_box_tests: 2, exact_tests: 10_000_000_000 };
        assert_eq!(serde_json::to_value(big).unwrap()["exactTests"], 10_000_000_000u64);
    }

    #[test]
    fn soups_through_the_workspace_match_brute_force() {
        // Random soups, placed with random poses: bvtt and classic through the workspace match
        // brute force on the transformed copies.
        let mut seed = 0x2545F4914F6CDD1Du64;
        let mut rnd = move || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        for _ in 0..6 {
            let mut ws = Workspace::new();
            let mut ids = vec![];
            for _ in 0..2 {
                let mut pos = vec![];
                let mut tris = vec![];
                for t in 0..60u32 {
                    let c = Vec3::new(rnd() as f32, rnd() as f32, rnd() as f32) * 2.0;
                    for _ in 0..3 {
                        pos.push(c + Vec3::new(rnd() as f32 - 0.5, rnd() as f32 - 0.5, rnd() as f32 - 0.5) * 0.6);
                    }
                    tris.push([3 * t, 3 * t + 1, 3 * t + 2]);
                }
                let mesh = Mesh::new(pos, tris, vec![0; 60], vec![Part { name: None, color: None }]).unwrap();
                let mut obj = String::new();
                for p in mesh.positions() {
                    obj += &format!("v {} {} {}\n", p.x, p.y, p.z);
                }
                for t in mesh.triangles() {
                    obj += &format!("f {} {} {}\n", t[0] + 1, t[1] + 1, t[2] + 1);
                }
                ids.push(ws.load_obj("soup.obj", obj.as_bytes(), &mut none()).unwrap());
            }
            let pose = collide::pose(
                0.5 + rnd(),
                DVec3::new(rnd() * 360.0, rnd() * 360.0, rnd() * 360.0),
                DVec3::new(rnd(), rnd(), rnd()),
            );
            let pose = set(&mut ws, ids[1], pose);
            let ma = ws.get(ids[0]).unwrap().mesh().clone();
            let mb = transformed_copy(ws.get(ids[1]).unwrap().mesh(), &pose);
            let want = brute_force(&ma, DMat4::IDENTITY, &mb, DMat4::IDENTITY).pairs;
            for method in [CollideMethod::Bvtt, classic(2, Split::Varying), classic(5, Split::Fixed)] {
                assert_eq!(ws.collide(ids[0], ids[1], method, &mut none()).unwrap().pairs, want, "{method:?}");
            }
        }
    }

    // --- the reference scenes through the Workspace -------------------------------------

    use crate::testing::models_dir;

    fn scene(fa: &str, fb: &str, scale: f64, shift: DVec3, want: usize) {
        let Some(dir) = models_dir() else { return };
        let mut ws = Workspace::new();
        let a = ws.load_obj(fa, &std::fs::read(dir.join(fa)).unwrap(), &mut none()).unwrap();
        let b = ws.load_obj(fb, &std::fs::read(dir.join(fb)).unwrap(), &mut none()).unwrap();
        // The CLI's pose: scale about B's origin, rotate (none), translate.
        set(&mut ws, b, collide::pose(scale, DVec3::ZERO, shift));
        let r = ws.collide(a, b, CollideMethod::Bvtt, &mut none()).unwrap();
        assert_eq!(r.count, want, "{fa} x {fb}");
        assert_eq!(r.built, 2);
        let c = ws.collide(a, b, classic(8, Split::Varying), &mut none()).unwrap();
        assert_eq!(c.pairs, r.pairs, "classic L8");
        // Moved away and back: no pairs, then the same pairs, the same two BVHs.
        set(&mut ws, b, collide::pose(scale, DVec3::ZERO, shift + DVec3::new(1e3, 0.0, 0.0)));
        assert_eq!(ws.collide(a, b, CollideMethod::Bvtt, &mut none()).unwrap().count, 0);
        set(&mut ws, b, collide::pose(scale, DVec3::ZERO, shift));
        let again = ws.collide(a, b, CollideMethod::Bvtt, &mut none()).unwrap();
        assert_eq!((again.pairs == r.pairs, again.built), (true, 0));
        assert_eq!(
            ws.get(a).unwrap().cache().builds() + ws.get(b).unwrap().cache().builds(),
            4,
            "2 BVHs + 2 level trees"
        );
        // The whole-scene list: the same count.
        let list = ws.colliding_models(&[a, b], CollideMethod::Bvtt, &mut none()).unwrap();
        assert_eq!(list.pairs, vec![ModelPair { a, b, count: want }]);
    }

    #[test]
    fn armadillo_car_through_the_workspace_has_1220_pairs() {
        scene("armadillo.obj", "car.obj", 0.02, DVec3::new(0.0, -0.3, 0.0), 1220);
    }

    #[test]
    fn armadillo100k_bunny_through_the_workspace_has_2548_pairs() {
        scene("armadillo-100k.obj", "stanford-bunny.obj", 400.0, DVec3::new(0.0, 20.0, 0.0), 2548);
    }
}
