//! The JavaScript boundary: converts types, nothing else. Bulk data leaves as typed arrays
//! copied out of WASM memory (a later allocation may grow and move it); small results leave as
//! plain objects that `postMessage` can clone, serialized from the core's own result structs
//! (their TypeScript types are generated from the same structs by tsify, into the .d.ts).
//!
//! One file per feature, each adding methods to the one `Workspace` class.

// One file per feature, each adding methods to the `Workspace` class in its own block.
mod bounds;
mod check;
mod collide;
mod simplify;

use crate::error::Error;
use crate::stats::BoxStats;
use crate::workspace::{Entry, ModelInfo, Pick, Workspace as CoreWorkspace};
use glam::DVec3;
use js_sys::Function;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Mutex;
use wasm_bindgen::prelude::*;

static LAST_PANIC: Mutex<Option<String>> = Mutex::new(None);
static PANIC_LOGGING: AtomicBool = AtomicBool::new(true);

#[wasm_bindgen(start)]
pub fn start() {
    std::panic::set_hook(Box::new(|info| {
        if PANIC_LOGGING.load(Ordering::Relaxed) {
            console_error_panic_hook::hook(info);
        }
        if let Ok(mut last) = LAST_PANIC.lock() {
            *last = Some(info.to_string().replace('\n', " "));
        }
    }));
}

/// The message of the last panic (a panic aborts into a `RuntimeError: unreachable` that
/// carries no text). Reading it clears it.
#[wasm_bindgen(js_name = takePanicMessage)]
pub fn take_panic_message() -> Option<String> {
    LAST_PANIC.lock().ok().and_then(|mut last| last.take())
}

/// The CLI turns console logging of panics off: it reports one line itself.
#[wasm_bindgen(js_name = setPanicLogging)]
pub fn set_panic_logging(on: bool) {
    PANIC_LOGGING.store(on, Ordering::Relaxed);
}

/// Panics on purpose, so the tests can prove a panic surfaces as a JS error and that the worker
/// recovers from it.
#[wasm_bindgen(js_name = debugPanic)]
pub fn debug_panic(message: &str) {
    panic!("debugPanic: {message}");
}

pub(crate) fn js_error(e: Error) -> JsError {
    JsError::new(&e.to_string())
}

#[wasm_bindgen(js_name = Workspace)]
pub struct Workspace {
    inner: CoreWorkspace,
}

impl Default for Workspace {
    fn default() -> Self {
        Self::new()
    }
}

#[wasm_bindgen(js_class = Workspace)]
impl Workspace {
    #[wasm_bindgen(constructor)]
    pub fn new() -> Workspace {
        Workspace { inner: CoreWorkspace::new() }
    }

    #[wasm_bindgen(js_name = addMaterialLibrary)]
    pub fn add_material_library(&mut self, name: &str, bytes: &[u8]) {
        self.inner.add_material_library(name, bytes.to_vec());
    }

    /// Returns the new mesh id. `progress(stage, fraction)` is called as the load advances;
    /// returning `false` from it cancels the load ("cancelled" error, nothing added).
    #[wasm_bindgen(js_name = loadObj)]
    pub fn load_obj(&mut self, name: &str, bytes: &[u8], progress: Option<Function>) -> Result<u32, JsError> {
        with_progress(progress, |p| self.inner.load_obj(name, bytes, p))
    }

    pub fn remove(&mut self, id: u32) -> Result<(), JsError> {
        self.inner.remove(id).map_err(js_error)
    }

    /// A new entry sharing the (immutable) mesh of `id`; returns its id.
    pub fn copy(&mut self, id: u32, name: &str) -> Result<u32, JsError> {
        self.inner.copy(id, name).map_err(js_error)
    }

    pub fn rename(&mut self, id: u32, name: &str) -> Result<(), JsError> {
        self.inner.rename(id, name).map_err(js_error)
    }

    /// Column-major 4×4 (three.js `Matrix4.elements`): rotation, translation, uniform scale.
    #[wasm_bindgen(js_name = setTransform)]
    pub fn set_transform(&mut self, id: u32, columns: &[f64]) -> Result<(), JsError> {
        self.inner.set_transform(id, columns).map_err(js_error)
    }

    /// The id the next entry gets (rebuilding after a trap with the ids the UI holds).
    #[wasm_bindgen(js_name = restoreNextId)]
    pub fn restore_next_id(&mut self, id: u32) -> Result<(), JsError> {
        self.inner.restore_next_id(id).map_err(js_error)
    }

    /// xyz per vertex.
    pub fn positions(&self, id: u32) -> Result<Vec<f32>, JsError> {
        let entry = self.entry(id)?;
        Ok(entry.mesh().positions().iter().flat_map(|p| p.to_array()).collect())
    }

    /// Three vertex indices per triangle, in triangle-id order.
    pub fn indices(&self, id: u32) -> Result<Vec<u32>, JsError> {
        Ok(self.entry(id)?.mesh().triangles().iter().flatten().copied().collect())
    }

    /// Unit normal per vertex, xyz.
    pub fn normals(&self, id: u32) -> Result<Vec<f32>, JsError> {
        Ok(self.entry(id)?.mesh().vertex_normals().iter().flat_map(|n| n.to_array()).collect())
    }

    /// Part index per triangle.
    #[wasm_bindgen(js_name = triangleParts)]
    pub fn triangle_parts(&self, id: u32) -> Result<Vec<u32>, JsError> {
        Ok(self.entry(id)?.mesh().triangle_parts().to_vec())
    }

    /// Material index per triangle (into `stats.materials`).
    #[wasm_bindgen(js_name = triangleMaterials)]
    pub fn triangle_materials(&self, id: u32) -> Result<Vec<u32>, JsError> {
        Ok(self.entry(id)?.mesh().triangle_materials().to_vec())
    }

    /// Spins for `ms` milliseconds reporting progress, so tests can cancel a running call.
    #[wasm_bindgen(js_name = debugBusy)]
    pub fn debug_busy(&self, ms: f64, progress: Option<Function>) -> Result<(), JsError> {
        with_progress(progress, |p| {
            let start = js_sys::Date::now();
            loop {
                let elapsed = js_sys::Date::now() - start;
                if elapsed >= ms {
                    return Ok(());
                }
                p.report("busy", elapsed / ms)?;
            }
        })
    }

    /// The nearest of `candidates` under a scene-space ray (origin, direction: 3 numbers each).
    pub fn pick(&self, candidates: &[u32], origin: &[f64], dir: &[f64]) -> Result<Option<Pick>, JsError> {
        let v = |a: &[f64]| -> Result<DVec3, JsError> {
            let a: [f64; 3] = a.try_into().map_err(|_| JsError::new("a ray needs 3 numbers per point"))?;
            Ok(DVec3::from_array(a))
        };
        Ok(self.inner.pick(candidates, v(origin)?, v(dir)?))
    }

    /// The box around the model as placed (its transform applied).
    #[wasm_bindgen(js_name = placedBox)]
    /// With `matrix` (column-major 4×4), the box the model would have placed so, without
    /// moving it.
    pub fn placed_box(&self, id: u32, matrix: Option<Vec<f64>>) -> Result<BoxStats, JsError> {
        match matrix {
            Some(m) => {
                let m = crate::workspace::rigid_with_scale(&m).map_err(js_error)?;
                self.inner.placed_box_as(id, m).map_err(js_error)
            }
            None => self.inner.placed_box(id).map_err(js_error),
        }
    }

    /// Column-major 4×4 putting the model on its principal axes (scale and centroid kept).
    #[wasm_bindgen(js_name = alignedTransform)]
    pub fn aligned_transform(&self, id: u32) -> Result<Vec<f64>, JsError> {
        Ok(self.inner.aligned_transform(id).map_err(js_error)?.to_cols_array().to_vec())
    }

    /// OBJ text as UTF-8 bytes, in file coordinates or (`placed`) as the model stands.
    #[wasm_bindgen(js_name = exportObj)]
    pub fn export_obj(&self, id: u32, placed: bool) -> Result<Vec<u8>, JsError> {
        Ok(self.inner.export_obj(id, placed).map_err(js_error)?.into_bytes())
    }

    /// Name, origin, stats and warnings of an entry.
    pub fn info(&self, id: u32) -> Result<ModelInfo, JsError> {
        self.inner.info(id).map_err(js_error)
    }
}

impl Workspace {
    fn entry(&self, id: u32) -> Result<&Entry, JsError> {
        self.inner.get(id).map_err(js_error)
    }
}

/// Runs `f` with a core `Progress` that calls the JS callback. A throwing callback must not
/// abort the work; only a `false` return cancels.
pub(crate) fn with_progress<T>(
    callback: Option<Function>,
    f: impl FnOnce(&mut crate::progress::Progress) -> crate::Result<T>,
) -> Result<T, JsError> {
    let mut report = |stage: &str, fraction: f64| match &callback {
        Some(cb) => cb
            .call2(&JsValue::NULL, &JsValue::from_str(stage), &JsValue::from_f64(fraction))
            .map_or(true, |v| v != JsValue::FALSE),
        None => true,
    };
    f(&mut crate::progress::Progress::new(&mut report)).map_err(js_error)
}
