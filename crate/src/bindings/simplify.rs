//! JS binding for the simplify operations of the Workspace: type conversion only.

use super::{js_error, with_progress, Workspace};
use crate::distance::Distance;
use crate::simplify::Options;
use js_sys::Function;
use wasm_bindgen::prelude::*;

#[wasm_bindgen(js_class = Workspace)]
impl Workspace {
    /// Simplifies entry `id` into a new entry (its id is `report.id`); the source is unchanged.
    /// `progress(stage, fraction)` returning `false` cancels ("cancelled", nothing added).
    ///
    /// The report is the core's `SimplifyReport` (its TypeScript type is generated from the
    /// struct); it is serialized here because the struct lives in the workspace's own module.
    #[wasm_bindgen(unchecked_return_type = "SimplifyReport")]
    pub fn simplify(&mut self, id: u32, options: Options, progress: Option<Function>) -> Result<JsValue, JsError> {
        let (_, report) = with_progress(progress, |p| self.inner.simplify(id, &options, p))?;
        to_js(&report)
    }

    /// Two-sided sampled surface distance between two entries (file coordinates), relative to
    /// `a`'s bbox diagonal; `samples` per surface (default: what simplify reports use).
    #[wasm_bindgen(js_name = surfaceDistance, unchecked_return_type = "Distance")]
    pub fn surface_distance(&self, a: u32, b: u32, samples: Option<u32>) -> Result<JsValue, JsError> {
        let d: Distance = self.inner.surface_distance(a, b, samples.map(|s| s as usize)).map_err(js_error)?;
        to_js(&d)
    }
}

fn to_js<T: serde::Serialize>(value: &T) -> Result<JsValue, JsError> {
    value.serialize(&serde_wasm_bindgen::Serializer::json_compatible()).map_err(|e| JsError::new(&e.to_string()))
}
