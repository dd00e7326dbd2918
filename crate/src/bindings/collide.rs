//! JS binding for the collide operations of the Workspace: type conversion only.
//!
//! A pair list leaves as a `Uint32Array` (two ids per pair: triangle of `a`, triangle of `b`),
//! never as JSON; the rest of a report is the core's own struct, serialized once.

use super::{to_js, with_progress, Arg, JsResult, Workspace};
use crate::schema::{CollideMethod, LevelsReport, ModelPairsReport, Split};
use js_sys::Function;
use wasm_bindgen::prelude::*;

#[wasm_bindgen(typescript_custom_section)]
const TS: &'static str = r#"
/** `Workspace.collide`: the core's `CollideReport` plus its pairs, 2 per pair (triangle of a,
 * triangle of b), sorted, no duplicates. */
export interface CollideResult extends CollideReport {
    pairs: Uint32Array;
}
"#;

/// `object.pairs = Uint32Array(pairs)`, the one way a pair list leaves.
fn attach_pairs(object: &JsValue, pairs: &[[u32; 2]]) -> JsResult<()> {
    let flat: Vec<u32> = pairs.iter().flatten().copied().collect();
    js_sys::Reflect::set(object, &"pairs".into(), &js_sys::Uint32Array::from(flat.as_slice()))
        .map(|_| ())
        .map_err(|_| crate::Error::Internal("could not attach a pair list".into()).into())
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

    /// The 2012 timing table on one pair: bvtt, then classic fixed and varying at levels
    /// `0..=maxLevels` (default 12). A level whose exact-test estimate passes `limit` (default:
    /// about 2 s of work) is skipped. Cancellable.
    #[wasm_bindgen(js_name = collideLevels)]
    pub fn collide_levels(
        &self,
        a: u32,
        b: u32,
        max_levels: Option<u32>,
        limit: Option<f64>,
        progress: Option<Function>,
    ) -> JsResult<LevelsReport> {
        let max = max_levels.unwrap_or(crate::schema::DEFAULTS.experiments.max_levels);
        with_progress(progress, |p| self.inner.collide_levels(a, b, max, limit, p))
    }

    /// Upper bound on the exact tests of a classic query (leaf pairs and their triangle
    /// products), building the level trees if needed.
    #[wasm_bindgen(js_name = classicEstimate)]
    pub fn classic_estimate(&self, a: u32, b: u32, levels: u32, split: Arg<Split>) -> JsResult<f64> {
        let split = split.get()?;
        Ok(self.inner.classic_estimate(a, b, levels, split, &mut crate::progress::Progress::none())?)
    }
}
