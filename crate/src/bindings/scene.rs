//! JS binding for the scene the Workspace owns: loading, copies, attributes, tombstones, the
//! recipe and its replay, the arrays a mesh is drawn from, picking and export.

use super::{or_default, to_js, with_progress, Arg, JsResult, Workspace};
use crate::schema::{
    BoxStats, CopyOptions, LoadOptions, ModelInfo, Pick, Placement, ReplayReport, SceneInfo, ScenePatch, SceneRecipe,
};
use crate::workspace::recipe::ReplaySources as CoreSources;
use glam::DVec3;
use js_sys::Function;
use wasm_bindgen::prelude::*;

/// The bytes a replay reads: each loaded entry's file by id, the material libraries in the
/// order they were registered.
#[wasm_bindgen]
#[derive(Default)]
pub struct ReplaySources {
    inner: CoreSources,
}

#[wasm_bindgen]
impl ReplaySources {
    #[wasm_bindgen(constructor)]
    pub fn new() -> ReplaySources {
        ReplaySources::default()
    }

    #[wasm_bindgen(js_name = addFile)]
    pub fn add_file(&mut self, id: u32, bytes: &[u8]) {
        self.inner.files.insert(id, bytes.to_vec());
    }

    #[wasm_bindgen(js_name = addLibrary)]
    pub fn add_library(&mut self, name: &str, bytes: &[u8]) {
        self.inner.libraries.push((name.to_string(), bytes.to_vec()));
    }
}

#[wasm_bindgen(js_class = Workspace)]
impl Workspace {
    #[wasm_bindgen(js_name = addMaterialLibrary)]
    pub fn add_material_library(&mut self, name: &str, bytes: &[u8]) {
        self.inner.add_material_library(name, bytes.to_vec());
    }

    /// Loads an OBJ named after its file (numbered when the name is taken). `progress(stage,
    /// fraction)` is called as the load advances; returning `false` cancels (code `cancelled`,
    /// nothing added).
    #[wasm_bindgen(js_name = loadObj)]
    pub fn load_obj(
        &mut self,
        file: &str,
        bytes: &[u8],
        options: Option<Arg<LoadOptions>>,
        progress: Option<Function>,
    ) -> JsResult<ModelInfo> {
        let options = or_default(options)?;
        let id = with_progress(progress, |p| self.inner.load(file, bytes, &options, p))?;
        Ok(self.inner.info(id)?)
    }

    /// `loadObj` for the viewer: `{ info, draw }`, the entry and the arrays it is drawn from
    /// (made on the pool while the stats are measured). Takes the bytes: they are freed as
    /// soon as they are parsed.
    #[wasm_bindgen(js_name = loadDrawn, unchecked_return_type = "{ info: ModelInfo; draw: DrawArrays }")]
    pub fn load_drawn(
        &mut self,
        file: &str,
        bytes: Vec<u8>,
        options: Option<Arg<LoadOptions>>,
        progress: Option<Function>,
    ) -> JsResult<JsValue> {
        let options = or_default(options)?;
        let (id, draw) = with_progress(progress, |p| self.inner.load_drawn(file, bytes, &options, p))?;
        let out = js_sys::Object::new();
        super::formats::set(&out, "info", &to_js(&self.inner.info(id)?)?)?;
        super::formats::set(&out, "draw", &super::formats::draw_object(&draw)?.into())?;
        Ok(out.into())
    }

    /// Readies WASM memory for a file of `bytes` bytes about to be loaded (sent while the page
    /// reads it); `false` when nothing was done (a size the load would refuse, or not a size).
    #[wasm_bindgen(js_name = prepareLoad)]
    pub fn prepare_load(&self, bytes: f64) -> bool {
        bytes >= 0.0 && bytes <= usize::MAX as f64 && crate::prefault::prefault(bytes as usize)
    }

    /// A new entry over the same (immutable) mesh: beside its source, in its colour, unless
    /// `options` say otherwise.
    pub fn copy(&mut self, id: u32, options: Option<Arg<CopyOptions>>) -> JsResult<ModelInfo> {
        let id = self.inner.copy(id, &or_default(options)?)?;
        Ok(self.inner.info(id)?)
    }

    /// Sets the attributes `patch` gives (name, placement, visible, color, up).
    pub fn update(&mut self, id: u32, patch: Arg<ScenePatch>) -> JsResult<ModelInfo> {
        Ok(self.inner.update(id, &patch.get()?)?)
    }

    /// A tombstone: out of the scene, kept for `restore`.
    pub fn delete(&mut self, id: u32) -> JsResult<ModelInfo> {
        Ok(self.inner.delete(id)?)
    }

    pub fn restore(&mut self, id: u32) -> JsResult<ModelInfo> {
        Ok(self.inner.restore(id)?)
    }

    /// Frees an entry; `false` when there was none to free.
    pub fn purge(&mut self, id: u32) -> bool {
        self.inner.purge(id)
    }

    /// The live entries in id order.
    pub fn scene(&self) -> SceneInfo {
        self.inner.scene()
    }

    /// A live or deleted entry.
    pub fn info(&self, id: u32) -> JsResult<ModelInfo> {
        Ok(self.inner.info(id)?)
    }

    /// What rebuilds this scene in a fresh instance (see `replay`).
    #[wasm_bindgen(js_name = sceneRecipe)]
    pub fn scene_recipe(&self) -> SceneRecipe {
        self.inner.scene_recipe()
    }

    /// Rebuilds `recipe` in this empty workspace, every entry under its id.
    pub fn replay(&mut self, recipe: Arg<SceneRecipe>, sources: &ReplaySources) -> JsResult<ReplayReport> {
        Ok(self.inner.replay(&recipe.get()?, &sources.inner)?)
    }

    /// xyz per vertex.
    pub fn positions(&self, id: u32) -> JsResult<Vec<f32>> {
        Ok(self.inner.get(id)?.mesh().positions().iter().flat_map(|p| p.to_array()).collect())
    }

    /// Three vertex indices per triangle, in triangle-id order.
    pub fn indices(&self, id: u32) -> JsResult<Vec<u32>> {
        Ok(self.inner.get(id)?.mesh().triangles().iter().flatten().copied().collect())
    }

    /// Unit normal per vertex, xyz.
    pub fn normals(&self, id: u32) -> JsResult<Vec<f32>> {
        Ok(self.inner.get(id)?.mesh().vertex_normals().iter().flat_map(|n| n.to_array()).collect())
    }

    /// Part index per triangle.
    #[wasm_bindgen(js_name = triangleParts)]
    pub fn triangle_parts(&self, id: u32) -> JsResult<Vec<u32>> {
        Ok(self.inner.get(id)?.mesh().triangle_parts().to_vec())
    }

    /// Material index per triangle (into `stats.materials`).
    #[wasm_bindgen(js_name = triangleMaterials)]
    pub fn triangle_materials(&self, id: u32) -> JsResult<Vec<u32>> {
        Ok(self.inner.get(id)?.mesh().triangle_materials().to_vec())
    }

    /// The nearest of `candidates` under a scene-space ray (origin, direction: 3 numbers each).
    pub fn pick(&self, candidates: &[u32], origin: &[f64], dir: &[f64]) -> JsResult<Option<Pick>> {
        let v = |a: &[f64]| -> crate::Result<DVec3> {
            let a: [f64; 3] =
                a.try_into().map_err(|_| crate::Error::InvalidArgument("a ray needs 3 numbers per point".into()))?;
            Ok(DVec3::from_array(a))
        };
        Ok(self.inner.pick(candidates, v(origin)?, v(dir)?))
    }

    /// The box around the model as placed; with `placement`, the box it would have placed so
    /// (nothing moves).
    #[wasm_bindgen(js_name = placedBox)]
    pub fn placed_box(&self, id: u32, placement: Option<Arg<Placement>>) -> JsResult<BoxStats> {
        Ok(match placement {
            Some(p) => self.inner.placed_box_at(id, &p.get()?)?,
            None => self.inner.placed_box(id)?,
        })
    }

    /// The placement that puts the model on its principal axes (scale and centroid kept).
    #[wasm_bindgen(js_name = alignedPlacement)]
    pub fn aligned_placement(&self, id: u32) -> JsResult<Placement> {
        Ok(self.inner.aligned_placement(id)?)
    }

    /// OBJ text as UTF-8 bytes, in file coordinates or (`placed`) as the model stands.
    #[wasm_bindgen(js_name = exportObj)]
    pub fn export_obj(&self, id: u32, placed: bool) -> JsResult<Vec<u8>> {
        Ok(self.inner.export_obj(id, placed)?.into_bytes())
    }
}
