//! JS binding for the bounds operations of the Workspace: type conversion only. Reports leave
//! as plain objects (their TypeScript types are generated from the core's structs), boxes and
//! spheres as `Float32Array`s (6 floats per box: min xyz, max xyz; 4 per sphere: centre xyz,
//! radius), in model coordinates.
//!
//! The option and report structs live in the workspace's own (private) module, so they are
//! converted here through serde by inference, as the simplify binding does; their TypeScript
//! declarations come from the same structs (tsify), named in `unchecked_*_type`.

use super::{js_error, with_progress, Workspace};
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

#[wasm_bindgen(js_class = Workspace)]
impl Workspace {
    /// Levels 0…`options.levels` of the box and sphere hierarchies with their coverage, the
    /// Ritter and exact spheres, the exact and sampled volume. Stages "sampled volume", "box
    /// levels", "sphere levels", "sphere coverage"; `progress` returning `false` cancels.
    #[wasm_bindgen(js_name = boundsReport, unchecked_return_type = "BoundsReport")]
    pub fn bounds_report(
        &self,
        id: u32,
        #[wasm_bindgen(unchecked_param_type = "BoundsOptions")] options: JsValue,
        progress: Option<Function>,
    ) -> Result<JsValue, JsError> {
        let options = from_js(options)?;
        to_js(&with_progress(progress, |p| self.inner.bounds_report(id, &options, p))?)
    }

    /// The non-empty boxes of one level (≤ `options.levels`), 6 floats each.
    #[wasm_bindgen(js_name = boundsBoxes)]
    pub fn bounds_boxes(
        &self,
        id: u32,
        #[wasm_bindgen(unchecked_param_type = "BoundsOptions")] options: JsValue,
        level: u32,
        progress: Option<Function>,
    ) -> Result<Vec<f32>, JsError> {
        let options = from_js(options)?;
        with_progress(progress, |p| self.inner.bounds_boxes(id, &options, level, p))
    }

    /// The spheres of one level (≤ `options.levels`), 4 floats each.
    #[wasm_bindgen(js_name = boundsSpheres)]
    pub fn bounds_spheres(
        &self,
        id: u32,
        #[wasm_bindgen(unchecked_param_type = "BoundsOptions")] options: JsValue,
        level: u32,
        progress: Option<Function>,
    ) -> Result<Vec<f32>, JsError> {
        let options = from_js(options)?;
        with_progress(progress, |p| self.inner.bounds_spheres(id, &options, level, p))
    }

    /// The boxes of every level 0…`options.levels`.
    #[wasm_bindgen(js_name = boundsAllBoxes)]
    pub fn bounds_all_boxes(
        &self,
        id: u32,
        #[wasm_bindgen(unchecked_param_type = "BoundsOptions")] options: JsValue,
        progress: Option<Function>,
    ) -> Result<LevelArrays, JsError> {
        let options = from_js(options)?;
        let (data, counts) = with_progress(progress, |p| self.inner.bounds_all_boxes(id, &options, p))?;
        Ok(LevelArrays { data, counts })
    }

    /// The spheres of every level 0…`options.levels`.
    #[wasm_bindgen(js_name = boundsAllSpheres)]
    pub fn bounds_all_spheres(
        &self,
        id: u32,
        #[wasm_bindgen(unchecked_param_type = "BoundsOptions")] options: JsValue,
        progress: Option<Function>,
    ) -> Result<LevelArrays, JsError> {
        let options = from_js(options)?;
        let (data, counts) = with_progress(progress, |p| self.inner.bounds_all_spheres(id, &options, p))?;
        Ok(LevelArrays { data, counts })
    }

    /// The sampled volume at each step (model units; default: longest side / 16 … 256) beside
    /// the exact one.
    #[wasm_bindgen(js_name = boundsConvergence, unchecked_return_type = "ConvergenceReport")]
    pub fn bounds_convergence(
        &self,
        id: u32,
        steps: Option<Vec<f64>>,
        progress: Option<Function>,
    ) -> Result<JsValue, JsError> {
        to_js(&with_progress(progress, |p| self.inner.bounds_convergence(id, steps.as_deref(), p))?)
    }

    /// The default sampling step of an entry (its bbox's longest side / 128).
    #[wasm_bindgen(js_name = boundsDefaultStep)]
    pub fn bounds_default_step(&self, id: u32) -> Result<f64, JsError> {
        self.inner.default_step(id).map_err(js_error)
    }
}

fn from_js<T: serde::de::DeserializeOwned>(value: JsValue) -> Result<T, JsError> {
    serde_wasm_bindgen::from_value(value).map_err(|e| JsError::new(&format!("bounds options: {e}")))
}

fn to_js<T: serde::Serialize>(value: &T) -> Result<JsValue, JsError> {
    value.serialize(&serde_wasm_bindgen::Serializer::json_compatible()).map_err(|e| JsError::new(&e.to_string()))
}
