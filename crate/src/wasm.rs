//! The JavaScript boundary: converts types, nothing else. Bulk data leaves as typed arrays
//! copied out of WASM memory (a later allocation may grow and move it); small results leave as
//! plain objects that `postMessage` can clone.

use crate::error::Error;
use crate::stats::MeshStats;
use crate::workspace::{Entry, Workspace as CoreWorkspace};
use js_sys::{Array, Function, Object, Reflect};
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

fn js_error(e: Error) -> JsError {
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

    /// Returns the new mesh id. `progress(stage, fraction)` is called as the load advances.
    #[wasm_bindgen(js_name = loadObj)]
    pub fn load_obj(&mut self, name: &str, bytes: &[u8], progress: Option<Function>) -> Result<u32, JsError> {
        let mut report = |stage: &str, fraction: f64| match &progress {
            // A throwing progress callback must not abort the load; only `false` cancels.
            Some(f) => f.call2(&JsValue::NULL, &JsValue::from_str(stage), &JsValue::from_f64(fraction))
                .map_or(true, |v| v != JsValue::FALSE),
            None => true,
        };
        self.inner.load_obj(name, bytes, &mut crate::progress::Progress::new(&mut report)).map_err(js_error)
    }

    pub fn remove(&mut self, id: u32) -> Result<(), JsError> {
        self.inner.remove(id).map_err(js_error)
    }

    /// xyz per vertex.
    pub fn positions(&self, id: u32) -> Result<Vec<f32>, JsError> {
        let entry = self.entry(id)?;
        Ok(entry.mesh.positions().iter().flat_map(|p| p.to_array()).collect())
    }

    /// Three vertex indices per triangle, in triangle-id order.
    pub fn indices(&self, id: u32) -> Result<Vec<u32>, JsError> {
        Ok(self.entry(id)?.mesh.triangles().iter().flatten().copied().collect())
    }

    /// Unit normal per vertex, xyz.
    pub fn normals(&self, id: u32) -> Result<Vec<f32>, JsError> {
        Ok(self.entry(id)?.mesh.vertex_normals().iter().flat_map(|n| n.to_array()).collect())
    }

    /// Part index per triangle.
    #[wasm_bindgen(js_name = triangleParts)]
    pub fn triangle_parts(&self, id: u32) -> Result<Vec<u32>, JsError> {
        Ok(self.entry(id)?.mesh.triangle_parts().to_vec())
    }

    /// Counts, box, area, volume (or the reason there is none), warnings and parts.
    pub fn stats(&self, id: u32) -> Result<Object, JsError> {
        let entry = self.entry(id)?;
        Ok(stats_object(entry, &entry.stats))
    }
}

impl Workspace {
    fn entry(&self, id: u32) -> Result<&Entry, JsError> {
        self.inner.get(id).map_err(js_error)
    }
}

fn set(obj: &Object, key: &str, value: impl Into<JsValue>) {
    // Reflect::set only fails on frozen objects or proxies; this one is fresh.
    let _ = Reflect::set(obj, &JsValue::from_str(key), &value.into());
}

/// f32 values as the shortest decimals that read back to the same f32 (what the file said,
/// usually), not their binary expansion: -0.471552, not -0.4715520143508911.
fn numbers(values: impl IntoIterator<Item = f32>) -> Array {
    values.into_iter().map(|v| JsValue::from_f64(v.to_string().parse().unwrap_or(v as f64))).collect()
}

fn stats_object(entry: &Entry, s: &MeshStats) -> Object {
    let o = Object::new();
    set(&o, "name", entry.name.as_str());
    set(&o, "vertices", s.vertices as f64);
    set(&o, "triangles", s.triangles as f64);
    set(&o, "parts", s.parts as f64);
    let bbox = Object::new();
    set(&bbox, "min", numbers(s.bbox.min.to_array()));
    set(&bbox, "max", numbers(s.bbox.max.to_array()));
    set(&o, "bbox", bbox);
    set(&o, "area", s.area);
    match &s.volume {
        Ok(v) => {
            set(&o, "volume", *v);
            set(&o, "volumeReason", JsValue::NULL);
        }
        Err(reason) => {
            set(&o, "volume", JsValue::NULL);
            set(&o, "volumeReason", reason.as_str());
        }
    }
    set(&o, "closed", s.closed());
    set(&o, "boundaryEdges", s.topology.boundary_edges as f64);
    set(&o, "nonManifoldEdges", s.topology.non_manifold_edges as f64);
    set(&o, "inconsistentEdges", s.topology.inconsistent_edges as f64);
    set(&o, "degenerateTriangles", s.degenerate_triangles as f64);
    let warnings: Array = entry.warnings.iter().map(|w| JsValue::from_str(w)).collect();
    set(&o, "warnings", warnings);
    let mut per_part = vec![0u32; entry.mesh.parts().len()];
    for &p in entry.mesh.triangle_parts() {
        per_part[p as usize] += 1;
    }
    let parts: Array = entry
        .mesh
        .parts()
        .iter()
        .zip(per_part)
        .map(|(part, triangles)| {
            let p = Object::new();
            set(&p, "name", part.name.as_deref().map_or(JsValue::NULL, JsValue::from_str));
            set(&p, "color", part.color.map_or(JsValue::NULL, |c| numbers(c).into()));
            set(&p, "triangles", triangles as f64);
            JsValue::from(p)
        })
        .collect();
    set(&o, "partList", parts);
    o
}
