//! JS binding for the bounds operations of the Workspace: type conversion only. Reports leave
//! as the core's structs, boxes and spheres as `Float32Array`s (6 floats per box: min xyz, max
//! xyz; 4 per sphere: centre xyz, radius), in model coordinates.

use super::{with_progress, Arg, JsResult, Workspace};
use crate::schema::{BoundsOptions, BoundsReport, ColliderProxies, ConvergenceReport};
use js_sys::Function;
use wasm_bindgen::prelude::*;

/// Every level's boxes or spheres in one array, with how many each level has.
#[wasm_bindgen]
pub struct LevelArrays {
    data: Vec<f32>,
    counts: Vec<u32>,
}

#[wasm_bindgen]
impl LevelArrays {
    /// All levels 0…L concatenated, level 0 first.
    #[wasm_bindgen(getter)]
    pub fn data(&self) -> Vec<f32> {
        self.data.clone()
    }

    /// Boxes (or spheres) per level.
    #[wasm_bindgen(getter)]
    pub fn counts(&self) -> Vec<u32> {
        self.counts.clone()
    }
}

impl From<(Vec<f32>, Vec<u32>)> for LevelArrays {
    fn from((data, counts): (Vec<f32>, Vec<u32>)) -> Self {
        LevelArrays { data, counts }
    }
}

#[wasm_bindgen(js_class = Workspace)]
impl Workspace {
    /// Levels 0…`options.levels` of the box and sphere hierarchies with their coverage, the
    /// Ritter and exact spheres, the exact and sampled volume. Stages "sampled volume", "box
    /// levels", "sphere levels", "sphere coverage"; `progress` returning `false` cancels.
    #[wasm_bindgen(js_name = boundsReport)]
    pub fn bounds_report(
        &self,
        id: u32,
        options: Arg<BoundsOptions>,
        progress: Option<Function>,
    ) -> JsResult<BoundsReport> {
        let options = options.get()?;
        with_progress(progress, |p| self.inner.bounds_report(id, &options, p))
    }

    /// The non-empty boxes of one level (≤ `options.levels`), 6 floats each.
    #[wasm_bindgen(js_name = boundsBoxes)]
    pub fn bounds_boxes(
        &self,
        id: u32,
        options: Arg<BoundsOptions>,
        level: u32,
        progress: Option<Function>,
    ) -> JsResult<Vec<f32>> {
        let options = options.get()?;
        with_progress(progress, |p| self.inner.bounds_boxes(id, &options, level, p))
    }

    /// The spheres of one level (≤ `options.levels`), 4 floats each.
    #[wasm_bindgen(js_name = boundsSpheres)]
    pub fn bounds_spheres(
        &self,
        id: u32,
        options: Arg<BoundsOptions>,
        level: u32,
        progress: Option<Function>,
    ) -> JsResult<Vec<f32>> {
        let options = options.get()?;
        with_progress(progress, |p| self.inner.bounds_spheres(id, &options, level, p))
    }

    /// The boxes of every level 0…`options.levels`.
    #[wasm_bindgen(js_name = boundsAllBoxes)]
    pub fn bounds_all_boxes(
        &self,
        id: u32,
        options: Arg<BoundsOptions>,
        progress: Option<Function>,
    ) -> JsResult<LevelArrays> {
        let options = options.get()?;
        Ok(with_progress(progress, |p| self.inner.bounds_all_boxes(id, &options, p))?.into())
    }

    /// The spheres of every level 0…`options.levels`.
    #[wasm_bindgen(js_name = boundsAllSpheres)]
    pub fn bounds_all_spheres(
        &self,
        id: u32,
        options: Arg<BoundsOptions>,
        progress: Option<Function>,
    ) -> JsResult<LevelArrays> {
        let options = options.get()?;
        Ok(with_progress(progress, |p| self.inner.bounds_all_spheres(id, &options, p))?.into())
    }

    /// Every level's boxes and spheres as collider proxies (the bounds download, `meshscope
    /// bounds --proxies`).
    #[wasm_bindgen(js_name = colliderProxies)]
    pub fn collider_proxies(
        &self,
        id: u32,
        options: Arg<BoundsOptions>,
        progress: Option<Function>,
    ) -> JsResult<ColliderProxies> {
        let options = options.get()?;
        with_progress(progress, |p| self.inner.collider_proxies(id, &options, p))
    }

    /// The sampled volume at each step (model units; default: longest side / 16 … 256) beside
    /// the exact one.
    #[wasm_bindgen(js_name = boundsConvergence)]
    pub fn bounds_convergence(
        &self,
        id: u32,
        steps: Option<Vec<f64>>,
        progress: Option<Function>,
    ) -> JsResult<ConvergenceReport> {
        with_progress(progress, |p| self.inner.bounds_convergence(id, steps.as_deref(), p))
    }

    /// The default sampling step of an entry (its bbox's longest side / 128).
    #[wasm_bindgen(js_name = boundsDefaultStep)]
    pub fn bounds_default_step(&self, id: u32) -> JsResult<f64> {
        Ok(self.inner.default_step(id)?)
    }
}
