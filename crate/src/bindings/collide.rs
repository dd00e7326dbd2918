//! JS binding for the collide operations of the Workspace: type conversion only.
//!
//! A pair list leaves as a `Uint32Array` (two ids per pair: triangle of `a`, triangle of `b`),
//! never as JSON; the rest of a report is the core's own struct, serialized once.

use super::{js_error, with_progress, Workspace};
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

#[wasm_bindgen(js_class = Workspace)]
impl Workspace {
    /// Every intersecting triangle pair of entries `a` and `b` as they are placed (their
    /// transforms), by `method` (`{ kind: "bvtt" }` or `{ kind: "classic", levels, split }`).
    /// Trees are built on first use and kept; `buildMs` is what this call spent building them.
    /// `progress(stage, fraction)` returning `false` cancels.
    #[wasm_bindgen(unchecked_return_type = "CollideResult")]
    pub fn collide(
        &self,
        a: u32,
        b: u32,
        #[wasm_bindgen(unchecked_param_type = "CollideMethod")] method: JsValue,
        progress: Option<Function>,
    ) -> Result<JsValue, JsError> {
        let method =
            serde_wasm_bindgen::from_value(method).map_err(|e| JsError::new(&format!("collide method: {e}")))?;
        let report = with_progress(progress, |p| self.inner.collide(a, b, method, p))?;
        let out = to_js(&report)?;
        let flat: Vec<u32> = report.pairs.iter().flatten().copied().collect();
        js_sys::Reflect::set(&out, &"pairs".into(), &js_sys::Uint32Array::from(flat.as_slice()))
            .map_err(|_| JsError::new("could not attach the pair list"))?;
        Ok(out)
    }

    /// Which pairs of `ids` collide, with their triangle-pair counts (pairs whose placed boxes
    /// are apart are not queried).
    #[wasm_bindgen(js_name = collidingModels, unchecked_return_type = "ModelPairsReport")]
    pub fn colliding_models(
        &self,
        ids: &[u32],
        #[wasm_bindgen(unchecked_param_type = "CollideMethod")] method: JsValue,
        progress: Option<Function>,
    ) -> Result<JsValue, JsError> {
        let method =
            serde_wasm_bindgen::from_value(method).map_err(|e| JsError::new(&format!("collide method: {e}")))?;
        to_js(&with_progress(progress, |p| self.inner.colliding_models(ids, method, p))?)
    }

    /// Whether the placed boxes of two entries overlap.
    #[wasm_bindgen(js_name = placedBoxesOverlap)]
    pub fn placed_boxes_overlap(&self, a: u32, b: u32) -> Result<bool, JsError> {
        self.inner.placed_boxes_overlap(a, b).map_err(js_error)
    }

    /// The 2012 timing table on one pair: bvtt, then classic fixed and varying at levels
    /// `0..=maxLevels` (default 12). A level whose exact-test estimate passes `limit` (default:
    /// about 2 s of work) is skipped. Cancellable.
    #[wasm_bindgen(js_name = collideLevels, unchecked_return_type = "LevelsReport")]
    pub fn collide_levels(
        &self,
        a: u32,
        b: u32,
        max_levels: Option<u32>,
        limit: Option<f64>,
        progress: Option<Function>,
    ) -> Result<JsValue, JsError> {
        to_js(&with_progress(progress, |p| self.inner.collide_levels(a, b, max_levels.unwrap_or(12), limit, p))?)
    }

    /// Upper bound on the exact tests of a classic query (leaf pairs and their triangle
    /// products), building the level trees if needed.
    #[wasm_bindgen(js_name = classicEstimate)]
    pub fn classic_estimate(&self, a: u32, b: u32, levels: u32, split: &str) -> Result<f64, JsError> {
        let split = split.parse().map_err(js_error)?;
        self.inner.classic_estimate(a, b, levels, split, &mut crate::progress::Progress::none()).map_err(js_error)
    }
}

fn to_js<T: serde::Serialize>(value: &T) -> Result<JsValue, JsError> {
    value.serialize(&serde_wasm_bindgen::Serializer::json_compatible()).map_err(|e| JsError::new(&e.to_string()))
}
