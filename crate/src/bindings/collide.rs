//! JS binding for the collide operations of the Workspace: type conversion only.
//!
//! A pair list leaves as a `Uint32Array` (two ids per pair: triangle of `a`, triangle of `b`),
//! never as JSON; the rest of a report is the core's own struct, serialized once.

use super::{or_default, to_js, with_progress, Arg, JsResult, Workspace};
use crate::schema::{
    CollideMethod, ExperimentsOptions, ExperimentsReport, LevelsOptions, LevelsReport, ModelPairsReport, Split,
};
use js_sys::Function;
use wasm_bindgen::prelude::*;

#[wasm_bindgen(typescript_custom_section)]
const TS: &'static str = r#"
/** `Workspace.collide`: the core's `CollideReport` plus its pairs, 2 per pair (triangle of a,
 * triangle of b), sorted, no duplicates, and where they cross: 6 floats per segment (two world
 * points), pairs that only touch or are coplanar have none. */
export interface CollideResult extends CollideReport {
    pairs: Uint32Array;
    segments: Float32Array;
}
/** One hit of `Workspace.collideScene`, with its pairs (triangle of the focus, triangle of `id`)
 * and their intersection segments (6 floats each, world coordinates). */
export interface SceneHitResult extends SceneHit {
    pairs: Uint32Array;
    segments: Float32Array;
}
/** `Workspace.collideScene`: the core's `SceneCollision` with each hit's pairs. */
export interface SceneCollisionResult extends Omit<SceneCollision, "hits"> {
    hits: SceneHitResult[];
}
"#;

/// `object.pairs = Uint32Array(pairs)`, the one way a pair list leaves.
pub(super) fn attach_pairs(object: &JsValue, pairs: &[[u32; 2]]) -> JsResult<()> {
    let flat: Vec<u32> = pairs.iter().flatten().copied().collect();
    js_sys::Reflect::set(object, &"pairs".into(), &js_sys::Uint32Array::from(flat.as_slice()))
        .map(|_| ())
        .map_err(|_| crate::Error::Internal("could not attach a pair list".into()).into())
}

/// `object.segments = Float32Array(segments)`.
fn attach_segments(object: &JsValue, segments: &[f32]) -> JsResult<()> {
    js_sys::Reflect::set(object, &"segments".into(), &js_sys::Float32Array::from(segments))
        .map(|_| ())
        .map_err(|_| crate::Error::Internal("could not attach the segments".into()).into())
}

#[wasm_bindgen(js_class = Workspace)]
impl Workspace {
    /// Every intersecting triangle pair of entries `a` and `b` as they are placed, by `method`
    /// (`{ kind: "bvtt" }` or `{ kind: "classic", levels, split }`). Trees are built on first
    /// use and kept; `buildMs` is what this call spent building them. `progress(stage,
    /// fraction)` returning `false` cancels.
    #[wasm_bindgen(unchecked_return_type = "CollideResult")]
    pub fn collide(&self, a: u32, b: u32, method: Arg<CollideMethod>, progress: Option<Function>) -> JsResult<JsValue> {
        let method = method.get()?;
        let report = with_progress(progress, |p| self.inner.collide(a, b, method, p))?;
        let out = to_js(&report)?;
        attach_pairs(&out, &report.pairs)?;
        attach_segments(&out, &report.segments)?;
        Ok(out)
    }

    /// Which pairs of `ids` collide, with their triangle-pair counts (pairs whose placed boxes
    /// are apart are not queried).
    #[wasm_bindgen(js_name = collidingModels)]
    pub fn colliding_models(
        &self,
        ids: &[u32],
        method: Arg<CollideMethod>,
        progress: Option<Function>,
    ) -> JsResult<ModelPairsReport> {
        let method = method.get()?;
        with_progress(progress, |p| self.inner.colliding_models(ids, method, p))
    }

    /// Whether the placed boxes of two entries overlap.
    #[wasm_bindgen(js_name = placedBoxesOverlap)]
    pub fn placed_boxes_overlap(&self, a: u32, b: u32) -> JsResult<bool> {
        Ok(self.inner.placed_boxes_overlap(a, b)?)
    }

    /// The focus model against every other of `ids` whose placed box meets its own (each hit
    /// with its pairs, for the highlight), and with `list` every colliding pair of models.
    #[wasm_bindgen(js_name = collideScene, unchecked_return_type = "SceneCollisionResult")]
    pub fn collide_scene(
        &self,
        focus: u32,
        ids: &[u32],
        method: Arg<CollideMethod>,
        list: bool,
        progress: Option<Function>,
    ) -> JsResult<JsValue> {
        let method = method.get()?;
        let report = with_progress(progress, |p| self.inner.collide_scene(focus, ids, method, list, p))?;
        let out = to_js(&report)?;
        let hits = js_sys::Reflect::get(&out, &"hits".into()).map_err(|_| crate::Error::Internal("no hits".into()))?;
        for (k, hit) in report.hits.iter().enumerate() {
            let object = js_sys::Reflect::get_u32(&hits, k as u32).unwrap_or(JsValue::UNDEFINED);
            attach_pairs(&object, &hit.pairs)?;
            attach_segments(&object, &hit.segments)?;
        }
        Ok(out)
    }

    /// The 2012 timing table on one pair: bvtt, then classic fixed and varying at levels
    /// `0..=maxLevels`; a level whose exact-test estimate passes `limit` is skipped.
    /// Cancellable.
    #[wasm_bindgen(js_name = collideLevels)]
    pub fn collide_levels(
        &self,
        a: u32,
        b: u32,
        options: Option<Arg<LevelsOptions>>,
        progress: Option<Function>,
    ) -> JsResult<LevelsReport> {
        let options = or_default(options)?;
        with_progress(progress, |p| self.inner.collide_levels(a, b, &options, p))
    }

    /// The 2012 LoD × N table on one pair (levels of detail by qem, N copies side by side);
    /// nothing is added to the scene. Cancellable.
    pub fn experiments(
        &self,
        a: u32,
        b: u32,
        options: Option<Arg<ExperimentsOptions>>,
        progress: Option<Function>,
    ) -> JsResult<ExperimentsReport> {
        let options = or_default(options)?;
        with_progress(progress, |p| self.inner.experiments(a, b, &options, p))
    }

    /// Upper bound on the exact tests of a classic query (leaf pairs and their triangle
    /// products), building the level trees if needed.
    #[wasm_bindgen(js_name = classicEstimate)]
    pub fn classic_estimate(&self, a: u32, b: u32, levels: u32, split: Arg<Split>) -> JsResult<f64> {
        let split = split.get()?;
        Ok(self.inner.classic_estimate(a, b, levels, split, &mut crate::progress::Progress::none())?)
    }
}
