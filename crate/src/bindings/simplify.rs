//! JS binding for the simplify operations of the Workspace: type conversion only.

use super::{with_progress, Arg, JsResult, Workspace};
use crate::schema::{Distance, SimplifyOptions, SimplifyReport};
use js_sys::Function;
use wasm_bindgen::prelude::*;

#[wasm_bindgen(js_class = Workspace)]
impl Workspace {
    /// Simplifies entry `id` into a new entry (its id is `report.id`); the source is unchanged.
    /// `progress(stage, fraction)` returning `false` cancels (code `cancelled`, nothing added).
    pub fn simplify(
        &mut self,
        id: u32,
        options: Arg<SimplifyOptions>,
        progress: Option<Function>,
    ) -> JsResult<SimplifyReport> {
        let options = options.get()?;
        Ok(with_progress(progress, |p| self.inner.simplify(id, &options, p))?.1)
    }

    /// Two-sided sampled surface distance between two entries (file coordinates), relative to
    /// `a`'s bbox diagonal; `samples` per surface (default: what simplify reports use).
    #[wasm_bindgen(js_name = surfaceDistance)]
    pub fn surface_distance(&self, a: u32, b: u32, samples: Option<u32>) -> JsResult<Distance> {
        Ok(self.inner.surface_distance(a, b, samples.map(|s| s as usize))?)
    }
}
