//! JS binding for the inspection and measuring operations of the Workspace: type conversion
//! only. Pair lists leave as a `Uint32Array` (two triangle ids per pair), per-vertex distances
//! as a `Float32Array`; the rest is the core's own reports.

use super::collide::attach_pairs;
use super::{to_js, with_progress, Arg, JsResult, Workspace};
use crate::schema::{CheckReport, ClearanceReport, Plane, SectionReport};
use js_sys::Function;
use wasm_bindgen::prelude::*;

#[wasm_bindgen(typescript_custom_section)]
const TS: &'static str = r#"
/** `Workspace.selfIntersections`: the core's `SelfIntersectReport` plus its pairs, 2 per pair
 * (file-order triangle ids, a < b), sorted. */
export interface SelfIntersectResult extends SelfIntersectReport {
    pairs: Uint32Array;
}
/** `Workspace.vertexDistances`: the core's `VertexDistanceReport` plus one distance per vertex
 * of `a` (scene units). */
export interface VertexDistanceResult extends VertexDistanceReport {
    distances: Float32Array;
}
"#;

#[wasm_bindgen(js_class = Workspace)]
impl Workspace {
    /// Every self-intersecting triangle pair of entry `id` (exact; see the core's rule). The
    /// tree is built on first use and kept; `buildMs` is what this call spent building it.
    /// `progress(stage, fraction)` returning `false` cancels.
    #[wasm_bindgen(js_name = selfIntersections, unchecked_return_type = "SelfIntersectResult")]
    pub fn self_intersections(&self, id: u32, progress: Option<Function>) -> JsResult<JsValue> {
        let report = with_progress(progress, |p| self.inner.self_intersections(id, p))?;
        let out = to_js(&report)?;
        attach_pairs(&out, &report.pairs)?;
        Ok(out)
    }

    /// Every defect of entry `id`, counted and by location, and what prevents a volume.
    /// `progress(stage, fraction)` returning `false` cancels.
    pub fn check(&self, id: u32, progress: Option<Function>) -> JsResult<CheckReport> {
        with_progress(progress, |p| self.inner.check(id, p))
    }

    /// The section of entry `id` as placed by a scene-space plane (`normal · x = offset`):
    /// polylines, length, areas and cap, in scene coordinates.
    pub fn section(&self, id: u32, plane: Arg<Plane>) -> JsResult<SectionReport> {
        let plane = plane.get()?;
        Ok(self.inner.section(id, &plane)?)
    }

    /// The minimum distance between entries `a` and `b` as placed, the closest point on each.
    pub fn clearance(&self, a: u32, b: u32) -> JsResult<ClearanceReport> {
        Ok(self.inner.clearance(a, b)?)
    }

    /// The distance of each vertex of `a` to `b`'s surface, both as placed (the A/B ramp).
    #[wasm_bindgen(js_name = vertexDistances, unchecked_return_type = "VertexDistanceResult")]
    pub fn vertex_distances(&self, a: u32, b: u32) -> JsResult<JsValue> {
        let report = self.inner.vertex_distances(a, b)?;
        let out = to_js(&report)?;
        js_sys::Reflect::set(&out, &"distances".into(), &js_sys::Float32Array::from(report.distances.as_slice()))
            .map_err(|_| crate::Error::Internal("could not attach the distances".into()))?;
        Ok(out)
    }
}
