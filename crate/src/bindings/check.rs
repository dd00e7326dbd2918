//! JS binding for the inspection operations of the Workspace: type conversion only.
//!
//! A pair list leaves as a `Uint32Array` (two triangle ids per pair, `a < b`), never as JSON.

use super::{with_progress, Workspace};
use serde::Serialize;
use js_sys::Function;
use wasm_bindgen::prelude::*;

#[wasm_bindgen(typescript_custom_section)]
const TS: &'static str = r#"
/** `Workspace.selfIntersections`: the core's `SelfIntersectReport` plus its pairs, 2 per pair
 * (file-order triangle ids, a < b), sorted. */
export interface SelfIntersectResult extends SelfIntersectReport {
    pairs: Uint32Array;
}
"#;

#[wasm_bindgen(js_class = Workspace)]
impl Workspace {
    /// Every self-intersecting triangle pair of entry `id` (exact; see the core's rule). The
    /// tree is built on first use and kept; `buildMs` is what this call spent building it.
    /// `progress(stage, fraction)` returning `false` cancels.
    #[wasm_bindgen(js_name = selfIntersections, unchecked_return_type = "SelfIntersectResult")]
    pub fn self_intersections(&self, id: u32, progress: Option<Function>) -> Result<JsValue, JsError> {
        let report = with_progress(progress, |p| self.inner.self_intersections(id, p))?;
        let out = report
            .serialize(&serde_wasm_bindgen::Serializer::json_compatible())
            .map_err(|e| JsError::new(&e.to_string()))?;
        let flat: Vec<u32> = report.pairs.iter().flatten().copied().collect();
        js_sys::Reflect::set(&out, &"pairs".into(), &js_sys::Uint32Array::from(flat.as_slice()))
            .map_err(|_| JsError::new("could not attach the pair list"))?;
        Ok(out)
    }

    /// Every defect of entry `id`, counted and by location (see the core's `check`): the
    /// core's `CheckReport`. `progress(stage, fraction)` returning `false` cancels.
    #[wasm_bindgen(unchecked_return_type = "CheckReport")]
    pub fn check(&self, id: u32, progress: Option<Function>) -> Result<JsValue, JsError> {
        let report = with_progress(progress, |p| self.inner.check(id, p))?;
        report
            .serialize(&serde_wasm_bindgen::Serializer::json_compatible())
            .map_err(|e| JsError::new(&e.to_string()))
    }
}
